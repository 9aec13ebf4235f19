#pragma once
// Bound on how deeply a file's brackets may nest, checked before any parser sees the text.
// The JSON and YAML libraries parse, copy, compare and free documents recursively in
// places; a few hundred kB of '[' (far under the size caps) then overflows the stack.
// Every reader calls these first, so such a file is refused with its line and column.
#include <string>
#include <string_view>

namespace dal {

/// Deepest nesting any reader accepts. A scene nests about 6 levels (tasks, a task, its
/// path, its points, a point), a robot or trajectory file fewer.
constexpr int kMaxNestingDepth = 200;

/// JSON text: counts [ and { outside strings. Throws dal::Error
/// "<source>: line L, column C: nested deeper than 200 levels ..." when it goes deeper.
void checkJsonNesting(std::string_view text, const std::string& source);

/// YAML text: counts flow [ and { outside quotes and comments, plus the block levels a
/// line opens ("- - -", "a: b: " and its indentation). Throws dal::Error as above.
void checkYamlNesting(std::string_view text, const std::string& source);

}  // namespace dal
