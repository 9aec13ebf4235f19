#pragma once
// Crash-safe file writing: write a temporary file beside the target, flush it to disk,
// then rename it over the target. An interrupted write never leaves a half file and never
// damages the existing one.
#include <string>

namespace dal {

/// Writes `contents` to `path` atomically. Throws dal::Error naming the path and the reason
/// (directory missing, not writable, disk full...). The old file is untouched on failure.
void writeFileAtomic(const std::string& path, const std::string& contents);

/// Reads a whole file. Throws dal::Error naming the path for: missing, a directory, not
/// readable, larger than max_bytes.
std::string readFile(const std::string& path, size_t max_bytes = 16u << 20);

}  // namespace dal
