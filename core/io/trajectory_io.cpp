#include "core/io/trajectory_io.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/json_reader.h"
#include "core/io/nesting.h"
#include "core/model/message_text.h"

namespace dal {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPositionTolerance = 1e-9;  // rad: a joint held exactly at its limit is fine

const std::string kBaxterHeader =
    "time,left_s0,left_s1,left_e0,left_e1,left_w0,left_w1,left_w2,left_gripper,"
    "right_s0,right_s1,right_e0,right_e1,right_w0,right_w1,right_w2,right_gripper";
constexpr const char* kTrajectoryMetaSchema = "dualarm-lab/trajectory-meta/1";

/// Shortest text that reads back to the same double.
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

using text::trim;

/// Strict number: the whole field must be a number (no trailing text).
/// A field as an error message quotes it: long ones are cut (a 400 kB field once filled
/// the message).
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

/// Lines with their 1-based numbers; a trailing '\r' is dropped.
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

/// Robot id from a joint list, for files that do not name the robot.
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

/// Time check shared by the importers: `where` names the line or point.
void requireAfter(const Trajectory& tr, double t, const std::string& where) {
  if (!std::isfinite(t)) throw Error(where + ": time is not a finite number");
  if (!tr.points.empty() && !(t > tr.points.back().t))
    throw Error(where + ": time " + num(t) + " s is not after the previous point's " +
                num(tr.points.back().t) + " s (times must increase strictly)");
}

/// Importers reject absurd magnitudes, so that resampling and finite differences of an
/// accepted file stay finite.
constexpr double kMaxMagnitude = 1e6;  // rad, rad/s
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

}  // namespace


const std::vector<std::string>& baxterJointNames() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const char* side : {"left_", "right_"})
      for (const char* j : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}) v.push_back(std::string(side) + j);
    return v;
  }();
  return n;
}

const std::vector<std::string>& lwrJointNames() {
  static const std::vector<std::string> n{"lwr_a1_joint", "lwr_a2_joint", "lwr_e1_joint", "lwr_a3_joint",
                                          "lwr_a4_joint", "lwr_a5_joint", "lwr_a6_joint"};
  return n;
}

void checkTrajectory(const Trajectory& tr, const std::string& where) {
  if (tr.joint_names.empty()) throw Error(where + ": the trajectory has no joints");
  if (tr.points.empty()) throw Error(where + ": the trajectory has no points");
  const size_t n = tr.joint_names.size();
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const TrajectoryPoint& p = tr.points[k];
    const std::string at = where + ": point " + std::to_string(k) + " (t = " + num(p.t) + " s)";
    if (!std::isfinite(p.t)) throw Error(at + ": time is not finite");
    if (k > 0 && !(p.t > tr.points[k - 1].t))
      throw Error(at + ": time is not after point " + std::to_string(k - 1) + "'s " +
                  num(tr.points[k - 1].t) + " s (times must increase strictly)");
    if (p.q.size() != n)
      throw Error(at + ": " + std::to_string(p.q.size()) + " positions for " + std::to_string(n) + " joints");
    if (!p.dq.empty() && p.dq.size() != n)
      throw Error(at + ": " + std::to_string(p.dq.size()) + " velocities for " + std::to_string(n) + " joints");
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(p.q[i])) throw Error(at + ": position of " + tr.joint_names[i] + " is not finite");
      if (!p.dq.empty() && !std::isfinite(p.dq[i]))
        throw Error(at + ": velocity of " + tr.joint_names[i] + " is not finite");
    }
  }
}

// ------------------------------------------------------------------ Baxter CSV

std::string toBaxterCsv(const Trajectory& tr, double gripper_percent) {
  checkTrajectory(tr, "Baxter CSV export");
  requireNames(tr, baxterJointNames(), "Baxter CSV");
  if (!(gripper_percent >= 0 && gripper_percent <= 100))
    throw Error("Baxter CSV export: gripper " + num(gripper_percent) + " % is outside 0..100");
  std::string out = kBaxterHeader + "\n";
  const double t0 = tr.points.front().t;
  for (const TrajectoryPoint& p : tr.points) {
    out += num(p.t - t0);
    for (int i = 0; i < 7; ++i) out += "," + num(p.q[i]);
    out += "," + num(gripper_percent);
    for (int i = 7; i < 14; ++i) out += "," + num(p.q[i]);
    out += "," + num(gripper_percent) + "\n";
  }
  return out;
}

Trajectory parseBaxterCsv(const std::string& text, const std::string& source) {
  const auto ls = lines(text);
  if (ls.empty()) throw Error(source + ":1: empty file (expected the Baxter CSV header)");
  const std::vector<std::string> expected = split(kBaxterHeader, ',');
  const std::vector<std::string> header = split(ls[0].second, ',');
  if (header != expected) {
    size_t i = 0;
    while (i < header.size() && i < expected.size() && header[i] == expected[i]) ++i;
    const std::string found = i < header.size() ? "'" + header[i] + "'" : "nothing";
    const std::string want = i < expected.size() ? "'" + expected[i] + "'" : "the end of the line";
    throw Error(source + ":1: wrong header: column " + std::to_string(i + 1) + " is " + found +
                ", expected " + want + " (header: " + kBaxterHeader + ")");
  }
  Trajectory tr;
  tr.robot = "baxter";
  tr.joint_names = baxterJointNames();
  for (size_t l = 1; l < ls.size(); ++l) {
    const auto& [line, s] = ls[l];
    if (trim(s).empty()) continue;
    const std::string at = source + ":" + std::to_string(line);
    const auto f = split(s, ',');
    if (f.size() != expected.size())
      throw Error(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(expected.size()));
    std::vector<double> v(f.size());
    for (size_t c = 0; c < f.size(); ++c) {
      if (!parseNumber(f[c], v[c]))
        throw Error(at + ": column " + std::to_string(c + 1) + " (" + expected[c] + ") is not a number: '" + f[c] + "'");
      if (!std::isfinite(v[c]))
        throw Error(at + ": column " + std::to_string(c + 1) + " (" + expected[c] + ") is not a finite number: '" + shown(f[c]) + "'");
    }
    for (size_t c : {size_t(8), size_t(16)})
      if (v[c] < 0 || v[c] > 100)
        throw Error(at + ": " + expected[c] + " " + f[c] + " % is outside 0..100");
    requireAfter(tr, v[0], at);
    TrajectoryPoint p;
    p.t = v[0];
    p.q.assign(v.begin() + 1, v.begin() + 8);
    p.q.insert(p.q.end(), v.begin() + 9, v.begin() + 16);
    requirePlausible(p, tr.joint_names, at);
    tr.points.push_back(std::move(p));
  }
  if (tr.points.empty()) throw Error(source + ": no rows after the header");
  setRateFromTimes(tr);
  return tr;
}

// ------------------------------------------------------------------ ROS YAML

std::string toRosYaml(const Trajectory& tr, const std::vector<RobotModel>& arms) {
  checkTrajectory(tr, "ROS YAML export");
  // Blocks of joints, one document each.
  std::vector<std::pair<size_t, size_t>> blocks;
  if (arms.empty()) {
    blocks.emplace_back(0, tr.joint_names.size());
  } else {
    size_t at = 0;
    for (const RobotModel& m : arms) {
      for (int i = 0; i < m.dof(); ++i)
        if (at + i >= tr.joint_names.size() || tr.joint_names[at + i] != m.joints[i].name)
          throw Error("ROS YAML export: trajectory joint " + std::to_string(at + i) + " is '" +
                      (at + i < tr.joint_names.size() ? tr.joint_names[at + i] : std::string("missing")) +
                      "', robot '" + m.id + "' expects '" + m.joints[i].name + "'");
      blocks.emplace_back(at, m.dof());
      at += m.dof();
    }
    if (at != tr.joint_names.size())
      throw Error("ROS YAML export: the arms have " + std::to_string(at) + " joints, the trajectory " +
                  std::to_string(tr.joint_names.size()));
  }
  // time_from_start has nanosecond resolution: it must still increase strictly.
  const double t0 = tr.points.front().t;
  std::vector<std::pair<long long, long long>> stamps;
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const long long ns = std::llround((tr.points[k].t - t0) * 1e9);
    if (k > 0 && ns <= stamps.back().first * 1000000000LL + stamps.back().second)
      throw Error("ROS YAML export: points " + std::to_string(k - 1) + " and " + std::to_string(k) +
                  " are less than 1 ns apart");
    stamps.emplace_back(ns / 1000000000LL, ns % 1000000000LL);
  }
  const bool vel = allHaveVelocity(tr);
  std::string out;
  for (const auto& [from, count] : blocks) {
    out += "---\n";
    out += "header: {seq: 0, stamp: {secs: 0, nsecs: 0}, frame_id: ''}\n";
    out += "joint_names: [";
    for (size_t i = 0; i < count; ++i) out += (i ? ", " : "") + tr.joint_names[from + i];
    out += "]\npoints:\n";
    for (size_t k = 0; k < tr.points.size(); ++k) {
      const TrajectoryPoint& p = tr.points[k];
      out += "- positions: " + numberList(p.q, from, count) + "\n";
      if (vel) out += "  velocities: " + numberList(p.dq, from, count) + "\n";
      out += "  time_from_start: {secs: " + std::to_string(stamps[k].first) +
             ", nsecs: " + std::to_string(stamps[k].second) + "}\n";
    }
  }
  return out;
}

namespace {
// Walks the YAML events and builds nothing: lets the parser run without storing documents.
struct YamlEventSink : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// yaml-cpp 0.7's LoadAll never ends when a complete top-level node is followed by ','
// ('"x",' or '{a: 1},': found by fuzz_trajectory, 2.3 GB after 28 s): the parser reports
// an empty document again and again without consuming the comma. Every document after the
// first needs a '---' or '...' line, so a text has at most markers + 1 documents; the
// events are counted first, up to that bound, without storing anything.
void checkDocumentCount(const std::string& text, const std::string& source) {
  size_t markers = 0;
  for (size_t i = 0; i + 2 < text.size(); ++i)
    if ((i == 0 || text[i - 1] == '\n') && (text.compare(i, 3, "---") == 0 || text.compare(i, 3, "...") == 0)) ++markers;
  std::istringstream in(text);
  YAML::Parser parser(in);
  YamlEventSink sink;
  size_t docs = 0;
  while (parser.HandleNextDocument(sink))
    if (++docs > markers + 1)
      throw Error(source + ": invalid YAML: text after the end of a document (a ',' after a top-level value?)");
}
}  // namespace

Trajectory parseRosYaml(const std::string& text, const std::string& source) {
  // yaml-cpp 0.7 (Debian 12) loops forever on some malformed input (found by
  // fuzz_trajectory: a line starting with ',' before a flow indicator; a tag '!' in a flow
  // mapping). A JointTrajectory file needs none of: control characters, tags, anchors,
  // aliases, lines starting with ','; they are refused before yaml-cpp sees the text.
  {
    size_t line = 1;
    bool line_start = true, token_start = true, comment = false;
    char quote = 0;
    for (size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      const std::string at = source + ":" + std::to_string(line) + ": ";
      if (c == '\n') {
        ++line;
        line_start = token_start = true;
        comment = false;
        quote = 0;
        continue;
      }
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(c));
        throw Error(at + "control character " + hex + " is not allowed");
      }
      // In a comment too: yaml-cpp takes a NUL for the end of the text and would drop the rest.
      if (comment) continue;
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == ' ' || c == '\t') {
        token_start = true;
        continue;
      }
      if (c == '#' && token_start) {  // comment: to the end of the line
        comment = true;
        continue;
      }
      if (line_start && c == ',')
        throw Error(at + "a line starting with ',' is not accepted (split flow sequences are not supported)");
      if (token_start && (c == '!' || c == '&' || c == '*'))
        throw Error(at + "YAML tags, anchors and aliases ('" + std::string(1, c) +
                    "') are not used by trajectory files");
      if ((c == '"' || c == '\'') && token_start) quote = c;
      line_start = false;
      token_start = c == '[' || c == '{' || c == ',' || c == ':' || c == '-';
    }
  }
  checkYamlNesting(text, source);
  std::vector<YAML::Node> docs;
  try {
    checkDocumentCount(text, source);
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (docs.empty()) throw Error(source + ": no YAML document");
  Trajectory tr;
  try {  // node conversions throw YAML exceptions too
    std::set<std::string> seen;
    for (size_t d = 0; d < docs.size(); ++d) {
      const YAML::Node& doc = docs[d];
      const std::string atDoc = source + ": document " + std::to_string(d + 1);
      auto lineOf = [](const YAML::Node& n) { return " (line " + std::to_string(n.Mark().line + 1) + ")"; };
      if (!doc.IsMap()) throw Error(atDoc + ": expected a trajectory_msgs/JointTrajectory mapping");
      const YAML::Node names = doc["joint_names"];
      if (!names || !names.IsSequence() || names.size() == 0)
        throw Error(atDoc + ": joint_names is missing or not a list of names");
      const size_t first = tr.joint_names.size();
      for (const auto& n : names) {
        if (!n.IsScalar()) throw Error(atDoc + lineOf(n) + ": joint_names holds a non-name");
        const std::string s = n.as<std::string>();
        if (!seen.insert(s).second) throw Error(atDoc + lineOf(n) + ": joint '" + s + "' appears twice");
        tr.joint_names.push_back(s);
      }
      const size_t count = tr.joint_names.size() - first;
      const YAML::Node pts = doc["points"];
      if (!pts || !pts.IsSequence() || pts.size() == 0) throw Error(atDoc + ": points is missing or empty");
      if (d > 0 && pts.size() != tr.points.size())
        throw Error(atDoc + ": " + std::to_string(pts.size()) + " points, document 1 has " +
                    std::to_string(tr.points.size()) + " (all arms must share the times)");
      for (size_t k = 0; k < pts.size(); ++k) {
        const YAML::Node& p = pts[k];
        const std::string at = atDoc + ", point " + std::to_string(k) + lineOf(p);
        if (!p.IsMap()) throw Error(at + ": expected a mapping with positions and time_from_start");
        auto vector = [&](const char* key, bool required) {
          std::vector<double> v;
          const YAML::Node n = p[key];
          if (!n) {
            if (required) throw Error(at + ": " + key + " is missing");
            return v;
          }
          if (!n.IsSequence()) throw Error(at + ": " + key + " is not a list");
          if (n.size() != count)
            throw Error(at + ": " + key + " has " + std::to_string(n.size()) + " values for " +
                        std::to_string(count) + " joints");
          for (size_t i = 0; i < n.size(); ++i) {
            double x;
            if (!n[i].IsScalar() || !parseNumber(n[i].Scalar(), x) || !std::isfinite(x))
              throw Error(at + ": " + key + "[" + std::to_string(i) + "] (" + tr.joint_names[first + i] +
                          ") is not a finite number: '" + (n[i].IsScalar() ? shown(n[i].Scalar()) : "?") + "'");
            v.push_back(x);
          }
          return v;
        };
        const auto q = vector("positions", true);
        const auto dq = vector("velocities", false);
        const YAML::Node tfs = p["time_from_start"];
        if (!tfs || !tfs.IsMap()) throw Error(at + ": time_from_start {secs, nsecs} is missing");
        auto part = [&](const char* a, const char* b) {  // ROS 1 secs/nsecs or ROS 2 sec/nanosec
          const YAML::Node n = tfs[a] ? tfs[a] : tfs[b];
          double x;
          if (!n || !n.IsScalar() || !parseNumber(n.Scalar(), x) || x != std::floor(x) || x < 0)
            throw Error(at + ": time_from_start." + a + " is missing or not a non-negative integer");
          return x;
        };
        const double secs = part("secs", "sec"), nsecs = part("nsecs", "nanosec");
        if (nsecs >= 1e9) throw Error(at + ": time_from_start.nsecs " + num(nsecs) + " is not below 1e9");
        const double t = secs + nsecs * 1e-9;
        requirePlausible({t, q, dq}, std::vector<std::string>(tr.joint_names.begin() + first, tr.joint_names.end()), at);
        if (d == 0) {
          requireAfter(tr, t, at);
          tr.points.push_back({t, q, dq});
        } else {
          TrajectoryPoint& tp = tr.points[k];
          if (std::abs(tp.t - t) > 5e-10)
            throw Error(at + ": time " + num(t) + " s differs from document 1's " + num(tp.t) +
                        " s at this point (all arms must share the times)");
          if (tp.dq.empty() != dq.empty())
            throw Error(at + ": velocities given in one document and not in the other");
          tp.q.insert(tp.q.end(), q.begin(), q.end());
          tp.dq.insert(tp.dq.end(), dq.begin(), dq.end());
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  tr.robot = robotFromNames(tr.joint_names);
  setRateFromTimes(tr);
  return tr;
}

// ------------------------------------------------------------------ KRL

namespace {
// KRL axis of each LWR joint in physical order A1, A2, E1, A3, A4, A5, A6.
const char* const kKrlAxis[7] = {"A1", "A2", "E1", "A3", "A4", "A5", "A6"};
// Order KRL writes them inside E6AXIS: A1..A6, then E1 (index into the physical order).
const int kKrlWriteOrder[7] = {0, 1, 3, 4, 5, 6, 2};
}  // namespace

std::string toKrl(const Trajectory& tr) {
  checkTrajectory(tr, "KRL export");
  requireNames(tr, lwrJointNames(), "KRL export (KUKA LWR4+)");
  const double t0 = tr.points.front().t;
  std::string out = "DEF replay( )\n";
  out += "  ; DualArmLab export: robot " + (tr.robot.empty() ? std::string("lwr4plus") : tr.robot) +
         (tr.scene.empty() ? "" : ", scene " + tr.scene) + ", " + std::to_string(tr.points.size()) +
         " points, joint angles in degrees\n";
  out += "  ; UNVERIFIED: the E6AXIS target with E1 as the LWR's third joint (lwr_e1_joint) has not\n";
  out += "  ; been checked on a real KUKA controller. Physical order: A1, A2, E1, A3, A4, A5, A6.\n";
  out += "  ; PTP does not keep the recorded timing: each point's time is the '; t' comment.\n";
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const TrajectoryPoint& p = tr.points[k];
    out += "  PTP {E6AXIS: ";
    for (int w = 0; w < 7; ++w) {
      const int i = kKrlWriteOrder[w];
      out += std::string(w ? ", " : "") + kKrlAxis[i] + " " + fixed(p.q[i] * 180.0 / kPi, 6);
    }
    // Approximate all but the last point, so the motion blends and still ends exactly.
    out += "}" + std::string(k + 1 < tr.points.size() ? " C_PTP" : "") + " ; t " + num(p.t - t0) + "\n";
  }
  out += "END\n";
  return out;
}

Trajectory parseKrl(const std::string& text, const std::string& source) {
  const auto ls = lines(text);
  Trajectory tr;
  tr.robot = "lwr4plus";
  tr.joint_names = lwrJointNames();
  bool inDef = false, ended = false;
  int lastLine = 0;
  for (const auto& [line, raw] : ls) {
    lastLine = line;
    const std::string at = source + ":" + std::to_string(line);
    const std::string s = trim(raw);
    if (s.empty() || s.starts_with(";") || s.starts_with("&")) continue;
    std::string upper = s;
    std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
    if (ended) throw Error(at + ": text after END");
    if (!inDef) {
      if (!upper.starts_with("DEF ")) throw Error(at + ": expected 'DEF replay( )' before any statement");
      inDef = true;
      continue;
    }
    if (upper == "END" || upper.starts_with("END ") || upper.starts_with("END;")) {
      ended = true;
      continue;
    }
    if (!upper.starts_with("PTP ")) continue;  // other statements ($VEL_AXIS, BAS...) carry no points
    const auto open = s.find('{'), close = s.find('}');
    if (open == std::string::npos || close == std::string::npos || close < open)
      throw Error(at + ": PTP without a {E6AXIS: ...} target");
    std::string target = s.substr(open + 1, close - open - 1);
    const auto colon = target.find(':');
    if (colon == std::string::npos || trim(target.substr(0, colon)) != "E6AXIS")
      throw Error(at + ": the target must be E6AXIS (7 axes of the LWR, with E1)");
    double deg[7];
    bool have[7] = {};
    for (const std::string& item : split(target.substr(colon + 1), ',')) {
      const auto sp = item.find_first_of(" \t");
      const std::string axis = trim(item.substr(0, sp));
      const std::string value = sp == std::string::npos ? "" : trim(item.substr(sp));
      const auto* it = std::find_if(std::begin(kKrlAxis), std::end(kKrlAxis),
                                    [&](const char* a) { return axis == a; });
      if (it == std::end(kKrlAxis)) throw Error(at + ": unknown axis '" + axis + "' (expected A1..A6, E1)");
      const int i = static_cast<int>(it - std::begin(kKrlAxis));
      if (have[i]) throw Error(at + ": axis " + axis + " given twice");
      if (!parseNumber(value, deg[i]) || !std::isfinite(deg[i]))
        throw Error(at + ": axis " + axis + " value is not a finite number: '" + shown(value) + "'");
      have[i] = true;
    }
    for (int i = 0; i < 7; ++i)
      if (!have[i]) throw Error(at + ": axis " + std::string(kKrlAxis[i]) + " is missing");
    const auto tpos = s.find("; t ", close);
    double t;
    if (tpos == std::string::npos || !parseNumber(s.substr(tpos + 4), t))
      throw Error(at + ": no '; t <seconds>' comment (KRL PTP carries no timing; DualArmLab writes it there)");
    requireAfter(tr, t, at);
    TrajectoryPoint p;
    p.t = t;
    for (int i = 0; i < 7; ++i) p.q.push_back(deg[i] / 180.0 * kPi);
    requirePlausible(p, tr.joint_names, at);
    tr.points.push_back(std::move(p));
  }
  if (!inDef) throw Error(source + ":1: no 'DEF replay( )'");
  if (!ended) throw Error(source + ":" + std::to_string(lastLine) + ": missing END");
  if (tr.points.empty()) throw Error(source + ": no PTP points");
  setRateFromTimes(tr);
  return tr;
}

// ------------------------------------------------------------------ plain CSV + metadata

std::string toPlainCsv(const Trajectory& tr) {
  checkTrajectory(tr, "CSV export");
  const bool vel = allHaveVelocity(tr);
  std::string out = "time";
  for (const auto& n : tr.joint_names) out += "," + n;
  if (vel)
    for (const auto& n : tr.joint_names) out += "," + n + ".dq";
  out += "\n";
  const double t0 = tr.points.front().t;
  for (const TrajectoryPoint& p : tr.points) {
    out += num(p.t - t0);
    for (double x : p.q) out += "," + num(x);
    if (vel)
      for (double x : p.dq) out += "," + num(x);
    out += "\n";
  }
  return out;
}

std::string toMetadataJson(const Trajectory& tr, const std::vector<RobotModel>& arms,
                           const std::vector<LimitViolation>& violations, bool forced) {
  using nlohmann::json;
  json j;
  j["schema"] = kTrajectoryMetaSchema;
  j["robot"] = tr.robot;
  j["scene"] = tr.scene;
  j["joint_names"] = tr.joint_names;
  j["units"] = {{"time", "s"}, {"position", "rad"}, {"velocity", "rad/s"}};
  j["rate_hz"] = tr.rate_hz;
  j["points"] = tr.points.size();
  j["duration"] = tr.points.empty() ? 0.0 : tr.points.back().t - tr.points.front().t;
  json limits = json::array();
  for (const RobotModel& m : arms)
    for (const JointSpec& s : m.joints) {
      json l{{"joint", s.name}, {"robot", m.id}, {"continuous", s.continuous}};
      if (std::isfinite(s.lower)) l["lower"] = s.lower;
      if (std::isfinite(s.upper)) l["upper"] = s.upper;
      if (std::isfinite(s.velocity)) l["velocity"] = s.velocity;
      limits.push_back(l);
    }
  j["limits"] = limits;
  json v = json::array();
  for (size_t i = 0; i < violations.size() && i < 20; ++i) {
    const auto& x = violations[i];
    v.push_back({{"point", x.point}, {"t", x.t}, {"joint", x.joint}, {"kind", x.kind},
                 {"value", x.value}, {"limit", x.limit}, {"excess", x.excess}});
  }
  j["validation"] = {{"ok", violations.empty()}, {"violations", violations.size()},
                     {"forced", forced}, {"first", v}};
  return j.dump(2) + "\n";
}

namespace {

// The sidecar toMetadataJson writes. Written by the program and read by it, so unknown and
// repeated keys are errors, as in robot files; what it writes for people and other tools
// (units, counts, limits, the validation) is not read back.
void readPlainCsvMetadata(const std::string& text, const std::string& where, Trajectory& tr) {
  JsonReader r(where, {"the metadata", KeyPolicy::Fail, KeyPolicy::Fail, {"note", "comment"}});
  const nlohmann::json j = parseJsonText(text, r);
  JsonObject o(r, j, "");
  if (const nlohmann::json* v = o.opt("schema"); v && readString(r, *v, "schema") != kTrajectoryMetaSchema)
    r.fail("schema", ": '" + v->get<std::string>() + "' is not supported (expected '" + kTrajectoryMetaSchema + "')");
  if (const nlohmann::json* v = o.opt("joint_names"); v && readStrings(r, *v, "joint_names") != tr.joint_names)
    r.fail("joint_names", " differ from the CSV header (" + joinNames(tr.joint_names) + ")");
  readString(r, o, "robot", tr.robot);
  readString(r, o, "scene", tr.scene);
  if (const nlohmann::json* v = o.opt("rate_hz")) {
    const double rate = readDouble(r, *v, "rate_hz");
    if (!(rate > 0)) r.fail("rate_hz", " must be > 0, got " + num(rate));
    tr.rate_hz = rate;
  }
  o.skip({"units", "points", "duration", "limits", "validation"});
  o.finish();
}

}  // namespace

Trajectory parsePlainCsv(const std::string& text, const std::string& source, const std::string& metadata_json) {
  const auto ls = lines(text);
  if (ls.empty()) throw Error(source + ":1: empty file (expected a header 'time,<joint>,...')");
  const auto header = split(ls[0].second, ',');
  if (header.empty() || header[0] != "time")
    throw Error(source + ":1: wrong header: the first column must be 'time', found '" + header[0] + "'");
  Trajectory tr;
  std::vector<std::string> vel;
  for (size_t c = 1; c < header.size(); ++c) {
    const std::string& h = header[c];
    if (h.empty()) throw Error(source + ":1: column " + std::to_string(c + 1) + " has no name");
    if (h.ends_with(".dq")) vel.push_back(h.substr(0, h.size() - 3));
    else if (!vel.empty())
      throw Error(source + ":1: column " + std::to_string(c + 1) + " ('" + h + "'): positions must come before the .dq columns");
    else tr.joint_names.push_back(h);
  }
  if (tr.joint_names.empty()) throw Error(source + ":1: wrong header: no joint columns");
  if (!vel.empty() && vel != tr.joint_names)
    throw Error(source + ":1: wrong header: the .dq columns must name the joints in order (" + joinNames(tr.joint_names) + ")");
  if (std::set<std::string>(tr.joint_names.begin(), tr.joint_names.end()).size() != tr.joint_names.size())
    throw Error(source + ":1: wrong header: a joint name appears twice");
  const size_t n = tr.joint_names.size();
  for (size_t l = 1; l < ls.size(); ++l) {
    const auto& [line, s] = ls[l];
    if (trim(s).empty()) continue;
    const std::string at = source + ":" + std::to_string(line);
    const auto f = split(s, ',');
    if (f.size() != header.size())
      throw Error(at + ": " + std::to_string(f.size()) + " columns, expected " + std::to_string(header.size()));
    std::vector<double> v(f.size());
    for (size_t c = 0; c < f.size(); ++c)
      if (!parseNumber(f[c], v[c]) || !std::isfinite(v[c]))
        throw Error(at + ": column " + std::to_string(c + 1) + " (" + header[c] + ") is not a finite number: '" + shown(f[c]) + "'");
    requireAfter(tr, v[0], at);
    TrajectoryPoint p;
    p.t = v[0];
    p.q.assign(v.begin() + 1, v.begin() + 1 + n);
    if (!vel.empty()) p.dq.assign(v.begin() + 1 + n, v.end());
    requirePlausible(p, tr.joint_names, at);
    tr.points.push_back(std::move(p));
  }
  if (tr.points.empty()) throw Error(source + ": no rows after the header");
  tr.robot = robotFromNames(tr.joint_names);
  setRateFromTimes(tr);
  if (!metadata_json.empty()) readPlainCsvMetadata(metadata_json, source + ".json", tr);
  return tr;
}

// ------------------------------------------------------------------ the format table

namespace {
bool anyText(const std::string&) { return true; }
bool baxterHeader(const std::string& text) { return trim(text.substr(0, text.find('\n'))) == kBaxterHeader; }
Trajectory readPlainCsv(const std::string& text, const std::string& path) {
  const std::string meta = path + ".json";
  return parsePlainCsv(text, path, std::filesystem::is_regular_file(meta) ? readFile(meta) : "");
}
}  // namespace

const std::vector<TrajectoryFormat>& trajectoryFormatTable() {
  static const std::vector<TrajectoryFormat> t = {
      {"baxter-csv", "Baxter SDK joint trajectory playback (CSV)", {".csv"},
       "both arms' 14 joints in rad against time from 0, grippers in percent (written constant)", baxterHeader,
       parseBaxterCsv, [](const Trajectory& tr, const std::vector<RobotModel>&) { return toBaxterCsv(tr); }},
      {"ros-yaml", "ROS trajectory_msgs/JointTrajectory (YAML)", {".yaml", ".yml"},
       "one document per arm: joint names, positions, velocities when every point has them, time_from_start",
       anyText, parseRosYaml, toRosYaml},
      {"krl", "KUKA KRL PTP list (LWR4+)", {".src", ".krl"},
       "one PTP {E6AXIS} per point in degrees, E1 the LWR's third joint, times as comments", anyText, parseKrl,
       [](const Trajectory& tr, const std::vector<RobotModel>&) { return toKrl(tr); }},
      {"csv", "Plain CSV with JSON metadata", {".csv"},
       "time and every joint (and its dq when every point has it), metadata (robot, scene, rate) in <file>.json",
       anyText, readPlainCsv, [](const Trajectory& tr, const std::vector<RobotModel>&) { return toPlainCsv(tr); },
       true},
  };
  return t;
}

const TrajectoryFormat* findTrajectoryFormat(const std::string& name) {
  for (const TrajectoryFormat& f : trajectoryFormatTable())
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<std::string>& trajectoryFormats() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const TrajectoryFormat& f : trajectoryFormatTable()) v.push_back(f.name);
    return v;
  }();
  return names;
}

std::string trajectoryFileGlobs() {
  std::vector<std::string> seen;
  std::string out;
  for (const TrajectoryFormat& f : trajectoryFormatTable())
    for (const std::string& e : f.extensions)
      if (std::find(seen.begin(), seen.end(), e) == seen.end()) {
        seen.push_back(e);
        out += (out.empty() ? "*" : " *") + e;
      }
  return out;
}

const TrajectoryFormat& trajectoryFormatOf(const std::string& path, const std::string& text) {
  const std::string ext = std::filesystem::path(path).extension().string();
  for (const TrajectoryFormat& f : trajectoryFormatTable())
    if (std::find(f.extensions.begin(), f.extensions.end(), ext) != f.extensions.end() && f.detect(text)) return f;
  throw Error(path + ": cannot tell the format from the extension '" + ext + "' (use one of " +
              trajectoryFileGlobs() + ", or name one of: " + joinNames(trajectoryFormats()) + ")");
}

// ------------------------------------------------------------------ loading

Trajectory loadTrajectory(const std::string& path, const std::string& format) {
  const TrajectoryFormat* f = format == "auto" ? nullptr : findTrajectoryFormat(format);
  if (format != "auto" && !f)
    throw Error("unknown trajectory format '" + format + "' (valid: auto, " + joinNames(trajectoryFormats()) + ")");
  const std::string text = readFile(path);
  if (!f) f = &trajectoryFormatOf(path, text);
  return f->read(text, path);
}

// ------------------------------------------------------------------ resampling

Trajectory resample(const Trajectory& tr, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw Error("resample: rate " + num(rate_hz) + " Hz must be a positive number");
  checkTrajectory(tr, "resample");
  Trajectory out = tr;
  out.points.clear();
  out.rate_hz = rate_hz;
  const double t0 = tr.points.front().t, T = tr.points.back().t - t0;
  const long long N = static_cast<long long>(std::floor(T * rate_hz + 1e-9));
  if (N > 100000000) throw Error("resample: " + std::to_string(N) + " samples is too many");
  std::vector<double> times;
  for (long long k = 0; k <= N; ++k) times.push_back(k / rate_hz);
  if (T - times.back() > 1e-9) times.push_back(T);  // always end on the last point
  const size_t n = tr.joint_names.size();
  const bool vel = allHaveVelocity(tr);
  size_t seg = 0;
  for (double t : times) {
    while (seg + 2 < tr.points.size() && tr.points[seg + 1].t - t0 <= t) ++seg;
    TrajectoryPoint p;
    p.t = t;
    if (tr.points.size() == 1) {
      p.q = tr.points[0].q;
      p.dq = vel ? tr.points[0].dq : std::vector<double>(n, 0.0);
    } else {
      const TrajectoryPoint &a = tr.points[seg], &b = tr.points[seg + 1];
      const double s = std::clamp((t - (a.t - t0)) / (b.t - a.t), 0.0, 1.0);
      for (size_t i = 0; i < n; ++i) p.q.push_back((1 - s) * a.q[i] + s * b.q[i]);
      if (vel)
        for (size_t i = 0; i < n; ++i) p.dq.push_back((1 - s) * a.dq[i] + s * b.dq[i]);
    }
    out.points.push_back(std::move(p));
  }
  if (!vel && out.points.size() >= 2) {
    const size_t m = out.points.size();
    for (size_t k = 0; k < m; ++k) {
      const size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == m ? k : k + 1;
      const double dt = out.points[hi].t - out.points[lo].t;
      out.points[k].dq.resize(n);
      for (size_t i = 0; i < n; ++i) out.points[k].dq[i] = (out.points[hi].q[i] - out.points[lo].q[i]) / dt;
    }
  }
  return out;
}

// ------------------------------------------------------------------ limits and export

std::vector<LimitViolation> checkLimits(const Trajectory& tr, const std::vector<RobotModel>& arms,
                                        double vel_tolerance) {
  checkTrajectory(tr, "limit check");
  if (!(vel_tolerance >= 0)) throw Error("limit check: velocity tolerance must be >= 0");
  std::vector<JointSpec> specs;
  for (const RobotModel& m : arms) specs.insert(specs.end(), m.joints.begin(), m.joints.end());
  if (specs.size() != tr.joint_names.size())
    throw Error("limit check: the robot models have " + std::to_string(specs.size()) +
                " joints, the trajectory " + std::to_string(tr.joint_names.size()));
  for (size_t i = 0; i < specs.size(); ++i)
    if (specs[i].name != tr.joint_names[i])
      throw Error("limit check: trajectory joint " + std::to_string(i) + " is '" + tr.joint_names[i] +
                  "', the robot model's is '" + specs[i].name + "'");
  std::vector<LimitViolation> out;
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const TrajectoryPoint& p = tr.points[k];
    for (size_t i = 0; i < specs.size(); ++i) {
      const JointSpec& s = specs[i];
      const double q = p.q[i];
      if (!s.continuous) {
        if (q > s.upper + kPositionTolerance)
          out.push_back({int(k), p.t, s.name, "position", q, s.upper, q - s.upper});
        else if (q < s.lower - kPositionTolerance)
          out.push_back({int(k), p.t, s.name, "position", q, s.lower, s.lower - q});
      }
      double v;
      if (!p.dq.empty()) v = p.dq[i];
      else if (k > 0) v = (q - tr.points[k - 1].q[i]) / (p.t - tr.points[k - 1].t);
      else continue;
      if (std::abs(v) > s.velocity * (1 + vel_tolerance))
        out.push_back({int(k), p.t, s.name, "velocity", v, s.velocity, std::abs(v) - s.velocity});
    }
  }
  return out;
}

std::string describeViolations(const std::vector<LimitViolation>& v, size_t max_listed) {
  if (v.empty()) return "within all joint limits";
  std::set<int> points;
  for (const auto& x : v) points.insert(x.point);
  std::string s = std::to_string(v.size()) + " limit violation" + (v.size() > 1 ? "s" : "") + " at " +
                  std::to_string(points.size()) + " point" + (points.size() > 1 ? "s" : "") + ":\n";
  auto line = [](const LimitViolation& x) {
    const bool pos = x.kind == "position";
    const std::string unit = pos ? " rad" : " rad/s";
    const std::string side = pos ? (x.value > x.limit ? "above the upper limit " : "below the lower limit ")
                                 : "|velocity| above the bound ";
    return "  point " + std::to_string(x.point) + " (t = " + fixed(x.t, 3) + " s): " + x.joint + " " + x.kind +
           " " + fixed(x.value, 4) + unit + ", " + side + fixed(x.limit, 4) + unit + " by " +
           fixed(x.excess, 4) + unit + (pos ? " (" + fixed(x.excess * 180 / kPi, 2) + " deg)" : "") + "\n";
  };
  for (size_t i = 0; i < v.size() && i < max_listed; ++i) s += line(v[i]);
  if (v.size() > max_listed) {
    // The worst of each kind, in its own unit (a ratio to the limit means nothing for a
    // position limit at or near zero).
    s += "  ... and " + std::to_string(v.size() - max_listed) + " more; the largest:\n";
    for (const char* kind : {"position", "velocity"}) {
      const LimitViolation* worst = nullptr;
      for (const auto& x : v)
        if (x.kind == kind && (!worst || x.excess > worst->excess)) worst = &x;
      if (worst) s += line(*worst);
    }
  }
  return s;
}

void exportTrajectory(const Trajectory& tr, const std::string& format, const std::string& path,
                      const std::vector<RobotModel>& arms, bool force, std::string& report,
                      double vel_tolerance) {
  const TrajectoryFormat* f = findTrajectoryFormat(format);
  if (!f) throw Error("unknown trajectory format '" + format + "' (valid: " + joinNames(trajectoryFormats()) + ")");
  if (arms.empty()) throw Error(path + ": no robot model to check the limits against");
  const auto violations = checkLimits(tr, arms, vel_tolerance);
  const std::string found = describeViolations(violations);
  if (!violations.empty() && !force)
    throw Error(path + ": export refused, " + found + "(export with force to write it anyway)");
  // Render before writing, so a trajectory that does not fit the format writes nothing.
  const std::string contents = f->write(tr, arms);
  writeFileAtomic(path, contents);
  if (f->sidecar) writeFileAtomic(path + ".json", toMetadataJson(tr, arms, violations, force && !violations.empty()));
  const double duration = tr.points.back().t - tr.points.front().t;
  report = "wrote " + path + " (" + format + ", " + std::to_string(tr.points.size()) + " points, " +
           fixed(duration, 3) + " s)";
  if (!violations.empty()) report += "\nFORCED: exported despite " + found;
}

}  // namespace dal
