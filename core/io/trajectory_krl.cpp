#include "core/io/trajectory_io.h"

#include <cmath>

#include "core/io/trajectory_text.h"

// KUKA KRL PTP list for the LWR4+: the writer and the reader.

namespace dal {

using namespace trajectory_text;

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

}  // namespace dal
