#include "core/io/nesting.h"

#include <vector>

#include "core/model/types.h"

namespace dal {

namespace {
[[noreturn]] void tooDeep(const std::string& source, int line, int column) {
  throw Error(source + ": line " + std::to_string(line) + ", column " + std::to_string(column) +
              ": nested deeper than " + std::to_string(kMaxNestingDepth) +
              " levels (brackets or blocks inside each other); no scene, robot or trajectory "
              "file needs more than about 10");
}
}  // namespace

void checkJsonNesting(std::string_view text, const std::string& source) {
  int depth = 0, line = 1, column = 0;
  bool in_string = false, escaped = false;
  for (const char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line;
      column = 0;
    }
    if (in_string) {
      if (escaped) escaped = false;
      else if (ch == '\\') escaped = true;
      else if (ch == '"') in_string = false;
      continue;
    }
    switch (ch) {
      case '"':
        in_string = true;
        break;
      case '[':
      case '{':
        if (++depth > kMaxNestingDepth) tooDeep(source, line, column);
        break;
      case ']':
      case '}':
        if (depth > 0) --depth;  // unbalanced text is the parser's to report
        break;
      default:
        break;
    }
  }
}

void checkYamlNesting(std::string_view text, const std::string& source) {
  // A conservative count, not a YAML parser: block levels are bounded by the stack of
  // increasing indentations plus the compact "- " / "? " openers at a line's start; flow
  // levels by [ and { outside quoted scalars and comments.
  std::vector<int> indents;
  int flow = 0, line = 0;
  char quote = 0;  // ' or " while inside a quoted scalar (which may span lines)
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view l = text.substr(pos, end - pos);
    ++line;
    size_t k = 0;
    int compact = 0;
    if (!quote && flow == 0) {
      while (k < l.size() && l[k] == ' ') ++k;
      const bool blank = k == l.size() || l[k] == '#' || l[k] == '\r';
      if (!blank) {
        const int indent = static_cast<int>(k);
        while (!indents.empty() && indents.back() >= indent) indents.pop_back();
        indents.push_back(indent);
        while (k + 1 < l.size() && (l[k] == '-' || l[k] == '?') && l[k + 1] == ' ') {
          ++compact;
          k += 2;
          while (k < l.size() && l[k] == ' ') ++k;
        }
        if (static_cast<int>(indents.size()) + compact > kMaxNestingDepth)
          tooDeep(source, line, static_cast<int>(k) + 1);
      }
    }
    const int block = static_cast<int>(indents.size()) + compact;
    bool escaped = false;
    for (; k < l.size(); ++k) {
      const char ch = l[k];
      if (quote) {
        if (quote == '"' && escaped) escaped = false;
        else if (quote == '"' && ch == '\\') escaped = true;
        else if (ch == quote) quote = 0;
        continue;
      }
      const bool after_space = k == 0 || l[k - 1] == ' ' || l[k - 1] == '\t';
      const bool scalar_start = after_space || l[k - 1] == '[' || l[k - 1] == '{' || l[k - 1] == ',';
      if (ch == '#' && after_space) break;  // comment to the end of the line
      if ((ch == '"' || ch == '\'') && scalar_start) {
        quote = ch;
      } else if (ch == '[' || ch == '{') {
        if (block + ++flow > kMaxNestingDepth) tooDeep(source, line, static_cast<int>(k) + 1);
      } else if ((ch == ']' || ch == '}') && flow > 0) {
        --flow;
      }
    }
    pos = end + 1;
  }
}

}  // namespace dal
