#pragma once
// Pieces of error messages shared by the scene validator (model) and the parser (io), so
// both name numbers and JSON paths the same way ("3.2", "arms[1].links[2]").
#include <sstream>
#include <string>

namespace dal::text {

/// Short, exact-enough number for messages ("3.2", not "3.200000").
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// JSON path of an array element: idx("arms", 1) = "arms[1]".
inline std::string idx(const std::string& base, size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

}  // namespace dal::text
