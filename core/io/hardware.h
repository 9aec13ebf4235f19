#pragma once
// From a hardware-configured planar arm (a planar model with a HardwareMap) to the joints
// of the real robot it stands for, and from recorded planar runs to replayable trajectories.
#include <string>
#include <vector>

#include "core/model/robot_model.h"
#include "core/model/trajectory.h"

namespace dal {

/// Full-robot joint vector of a planar configuration:
/// full_q[joint_map[i]] = sign[i] * q_planar[i] + offset[i], every other joint = fixed.
/// Throws dal::Error if `planar` has no hardware map.
std::vector<double> toHardwareJoints(const RobotModel& planar, const double* q_planar);

/// Joint history of one planar arm: q[k] (and optionally dq[k]) at times[k].
struct PlanarArmHistory {
  RobotModel model;                        ///< planar model with a HardwareMap
  std::vector<std::vector<double>> q;      ///< rad, one row per time
  std::vector<std::vector<double>> dq;     ///< rad/s, empty or one row per time
};

/// Full-robot trajectories of a planar run, one per physical robot. Arms with a non-empty
/// arm_prefix are arms of one robot, whose id is hardware.robot without the "_<side>"
/// suffix (baxter_left + baxter_right -> "baxter"); its joints are those arms' full joints,
/// ordered by prefix (left_* before right_*), as Baxter's replay CSV wants them. Arms
/// without a prefix are robots of their own (planar LWR + planar Jaco -> two trajectories,
/// in the order of `arms`). Joint names come from the full robot model files.
/// Velocities: sign[i] * dq[i] on mapped joints, 0 on fixed ones (left empty without dq).
/// A URDF robot (hardware.robot a .urdf path) is named by the URDF's robot name.
/// Throws dal::Error on size mismatches, naming the arm and the row. arms_of, if given,
/// receives for each trajectory the indices into `arms` it was made from.
std::vector<Trajectory> hardwareTrajectories(const std::vector<double>& times,
                                             const std::vector<PlanarArmHistory>& arms,
                                             const std::string& scene = "",
                                             std::vector<std::vector<size_t>>* arms_of = nullptr);

}  // namespace dal
