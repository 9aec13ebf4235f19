// Writes seed inputs for fuzz_trajectory into a directory: the exporters' own output for
// each format, prefixed with the format byte fuzz_trajectory reads (0 baxter-csv,
// 1 ros-yaml, 2 krl, 3 plain csv, 4 plain csv + NUL + metadata JSON).
// Usage: make_trajectory_seeds <dir>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/io/robot_io.h"
#include "core/io/trajectory_io.h"

namespace {
dal::Trajectory make(const std::vector<std::string>& names, int points, bool vel) {
  dal::Trajectory tr;
  tr.joint_names = names;
  tr.rate_hz = 10;
  for (int k = 0; k < points; ++k) {
    dal::TrajectoryPoint p;
    p.t = 0.1 * k;
    for (size_t i = 0; i < names.size(); ++i) {
      p.q.push_back(0.3 * std::sin(0.5 * k + static_cast<double>(i)));
      if (vel) p.dq.push_back(0.15 * std::cos(0.5 * k + static_cast<double>(i)));
    }
    tr.points.push_back(p);
  }
  return tr;
}
void put(const std::string& dir, const std::string& name, char format, const std::string& text) {
  std::ofstream(dir + "/" + name, std::ios::binary) << format << text;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  try {
    const auto baxter = make(dal::baxterJointNames(), 4, false);
    put(dir, "baxter.csv", 0, dal::toBaxterCsv(baxter));
    auto lwr = make(dal::lwrJointNames(), 4, true);
    lwr.robot = "lwr4plus";
    put(dir, "lwr.yaml", 1, dal::toRosYaml(lwr));
    put(dir, "lwr_noarms.yaml", 1, dal::toRosYaml(make({"q1", "q2", "q3"}, 3, false)));
    put(dir, "lwr.src", 2, dal::toKrl(lwr));
    const auto planar = make({"q1", "q2", "q3"}, 5, true);
    put(dir, "planar.csv", 3, dal::toPlainCsv(planar));
    const auto model = dal::RobotModel::planarChain({1, 1, 1});
    put(dir, "planar_meta.csv", 4,
        dal::toPlainCsv(planar) + std::string(1, '\0') + dal::toMetadataJson(planar, {model}, {}, false));
    put(dir, "planar_nodq.csv", 3, dal::toPlainCsv(make({"q1", "q2"}, 3, false)));
  } catch (const dal::Error& e) {
    std::fprintf(stderr, "seed export failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
