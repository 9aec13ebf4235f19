#include "core/io/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/io/atomic_file.h"
#include "core/io/trajectory_text.h"

// The joint lists, the checks every trajectory passes, the format table (each format's reader
// and writer in its own core/io/trajectory_<format>.cpp) and loading.

namespace dal {

using namespace trajectory_text;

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

}  // namespace dal
