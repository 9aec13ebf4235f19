#pragma once
// A joint trajectory of one robot (one or two arms), the unit of export and replay.
#include <string>
#include <vector>

namespace dal {

struct TrajectoryPoint {
  double t = 0;                 ///< s from the start
  std::vector<double> q;        ///< rad, in joint_names order
  std::vector<double> dq;       ///< rad/s (may be empty when a format has no velocities)
};

struct Trajectory {
  std::string robot;                    ///< robot model id ("baxter", "lwr4plus", ...)
  std::vector<std::string> joint_names; ///< as the robot's driver names them
  std::vector<TrajectoryPoint> points;
  double rate_hz = 100;                 ///< sample rate it was resampled to
  std::string scene;                    ///< scene it came from
};

}  // namespace dal
