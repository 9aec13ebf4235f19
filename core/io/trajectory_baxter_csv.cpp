#include "core/io/trajectory_io.h"

#include <cmath>

#include "core/io/trajectory_text.h"

// Baxter SDK joint trajectory playback CSV: the writer and the reader.

namespace dal {

using namespace trajectory_text;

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

}  // namespace dal
