#pragma once
// Pieces of error messages shared by the scene validator (model) and the parser (io), so
// both name numbers and JSON paths the same way ("3.2", "arms[1].links[2]").
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

namespace dal::text {

/// Short, exact-enough number for messages ("3.2", not "3.200000").
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// `v` through a printf format for reports and tables ("%.6g": "0.0123457"; "%.4g").
inline std::string printed(double v, const char* format = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

/// `s` without the white space at either end (scene paths, claims, CSV fields, lesson lines).
inline std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

/// Whether the whole of `s` is a finite number (and which): "1e-3" yes, "1x", "nan", "" no.
inline bool finiteNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

/// JSON path of an array element: idx("arms", 1) = "arms[1]".
inline std::string idx(const std::string& base, size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

}  // namespace dal::text
