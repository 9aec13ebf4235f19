#include "core/io/trajectory_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace dal::trajectory_text {

const std::string kBaxterHeader =
    "time,left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,left_gripper,"
    "right_s0,right_s1,right_e0,right_e1,right_w0,right_w1,right_w2,right_gripper";

std::string num(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string s = buf;
  if (s.starts_with("-") && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string shown(const std::string& field) {
  return field.size() <= 40 ? field : field.substr(0, 40) + "... (" + std::to_string(field.size()) + " characters)";
}

bool parseNumber(const std::string& field, double& out) {
  std::string f = trim(field);
  if (f.starts_with("+")) f.erase(0, 1);
  if (f.empty()) return false;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), out);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t k = line.find(sep, start);
    out.push_back(trim(std::string_view(line).substr(start, k == std::string::npos ? std::string::npos : k - start)));
    if (k == std::string::npos) break;
    start = k + 1;
  }
  return out;
}

std::vector<std::pair<int, std::string>> lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  size_t start = 0;
  int n = 1;
  while (start <= text.size()) {
    const size_t k = text.find('\n', start);
    std::string l = text.substr(start, k == std::string::npos ? std::string::npos : k - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (k == std::string::npos) {
      if (!l.empty()) out.emplace_back(n, l);
      break;
    }
    out.emplace_back(n++, l);
    start = k + 1;
  }
  return out;
}

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string robotFromNames(const std::vector<std::string>& names) {
  if (names == baxterJointNames()) return "baxter";
  if (names == lwrJointNames()) return "lwr4plus";
  std::vector<std::string> jaco;
  for (int i = 1; i <= 6; ++i) jaco.push_back("j2n6s300_joint_" + std::to_string(i));
  if (names == jaco) return "jaco2";
  return "";
}

void setRateFromTimes(Trajectory& tr) {
  if (tr.points.size() >= 2) {
    const double span = tr.points.back().t - tr.points.front().t;
    if (span > 0) tr.rate_hz = (tr.points.size() - 1) / span;
  }
}

void requireAfter(const Trajectory& tr, double t, const std::string& where) {
  if (!std::isfinite(t)) throw Error(where + ": time is not a finite number");
  if (!tr.points.empty() && !(t > tr.points.back().t))
    throw Error(where + ": time " + num(t) + " s is not after the previous point's " +
                num(tr.points.back().t) + " s (times must increase strictly)");
}

void requirePlausible(const TrajectoryPoint& p, const std::vector<std::string>& names, const std::string& where) {
  for (size_t i = 0; i < p.q.size(); ++i)
    if (!(std::abs(p.q[i]) <= kMaxMagnitude))
      throw Error(where + ": position of " + names[i] + " (" + num(p.q[i]) + " rad) is not a plausible joint angle");
  for (size_t i = 0; i < p.dq.size(); ++i)
    if (!(std::abs(p.dq[i]) <= kMaxMagnitude))
      throw Error(where + ": velocity of " + names[i] + " (" + num(p.dq[i]) + " rad/s) is not plausible");
  if (!(std::abs(p.t) <= 1e9)) throw Error(where + ": time " + num(p.t) + " s is not plausible");
}

void requireNames(const Trajectory& tr, const std::vector<std::string>& expected,
                  const std::string& format) {
  if (tr.joint_names != expected)
    throw Error(format + " needs the joints " + joinNames(expected) + " in this order; the trajectory has " +
                std::to_string(tr.joint_names.size()) + ": " + joinNames(tr.joint_names));
}

bool allHaveVelocity(const Trajectory& tr) {
  return std::all_of(tr.points.begin(), tr.points.end(), [](const TrajectoryPoint& p) { return !p.dq.empty(); });
}

std::string numberList(const std::vector<double>& v, size_t from, size_t count) {
  std::string s = "[";
  for (size_t i = 0; i < count; ++i) s += (i ? ", " : "") + num(v[from + i]);
  return s + "]";
}

}  // namespace dal::trajectory_text
