#pragma once
// From a simulated run to the joint trajectories of the real robots the scene's arms stand
// for, and the check of a trajectory file against a robot model (replay). Shared by the
// headless runner and the GUI's export and replay dialogs, so both say the same thing.
#include <optional>
#include <string>
#include <vector>

#include "core/io/trajectory_io.h"
#include "core/io/urdf_io.h"
#include "core/sim/simulation.h"

namespace dal {

/// Models of a robot name: "baxter" is both Baxter arms (left, then right, the order of
/// Baxter's replay CSV); a URDF every arm it has (importUrdfArms); anything else is one
/// model id or model file.
std::vector<RobotModel> modelsForRobot(const std::string& name, const UrdfOptions& urdf = {});

/// The robot a replay is checked against: every arm of `name` (modelsForRobot), then
/// pick() takes those a trajectory drives.
struct ReplayRobot {
  std::vector<RobotModel> arms;        ///< every arm of the robot
  std::vector<RobotModel> models;      ///< after pick(): the arms the replay uses, in file order
  /// After pick(), for a URDF: the chains used (base -> tip, their joints, the arm's other
  /// leaves), arms the file does not drive, joints on no arm (left alone), visuals left out.
  std::vector<std::string> notes;
  /// Of a URDF with several arms, the arms whose joints are all columns of the file, in
  /// the order of their first column (all arms when none is, so the mismatch is reported
  /// against every arm). Any other robot: all its models.
  void pick(const Trajectory& traj);

  bool urdf = false;
  std::string base;                               ///< URDF: the arms' base link
  std::vector<std::string> tips;                  ///< URDF: tip of arms[k]
  std::vector<std::vector<std::string>> leaves;   ///< URDF: leaves of arms[k]
  UrdfReport report;                              ///< URDF: joints on no arm, visuals left out
};
/// Loads `name` as modelsForRobot does (the URDF options for a URDF) and, for a URDF,
/// what pick() needs to say which chains it used. Throws dal::Error as the loaders do.
ReplayRobot replayRobot(const std::string& name, const UrdfOptions& urdf = {});

/// One critical joint of the scene's joint-limit task (Tables 5.1, 5.4, 5.6), named and
/// valued as the real robot's joint (hardware maps applied). These are the scene's limits,
/// usually tighter than the robot's: crossing them is reported, never refused.
struct TaskLimit {
  std::string joint;        ///< robot joint name, e.g. "left_w1"
  std::string scene_joint;  ///< the scene's label, e.g. "A6"
  double lower = 0, upper = 0;
};

/// The task limits of a scene's joint-limit task (empty without one).
std::vector<TaskLimit> sceneTaskLimits(const Scene& sc);

/// Where a trajectory goes past one task limit: how long, how far at worst, and when.
struct TaskLimitCrossing {
  TaskLimit limit;
  int points = 0;             ///< points past the limit
  double first_t = 0, last_t = 0;
  double worst_t = 0, worst_value = 0, worst_excess = 0;
  bool upper = true;          ///< the side of the worst excess
};

/// Task limits of the trajectory's joints (others are ignored), each with its crossing, or
/// points = 0 when it stays inside.
std::vector<TaskLimitCrossing> checkTaskLimits(const Trajectory& traj, const std::vector<TaskLimit>& limits);

/// One line per task limit ("INFO task limit left_w1 (scene A6) [-inf, 0.75]: crossed by
/// 0.0262 rad at t = ...", or "... kept"), headed by a line saying these are the scene's
/// limits, not the robot's. Empty without task limits.
std::string describeTaskLimits(const std::vector<TaskLimitCrossing>& c);

/// One joint of a trajectory against its robot's limits: the range the robot file or URDF
/// gives, the range the trajectory uses and the margin left, and the same for velocity.
struct JointRange {
  std::string joint;
  std::string model;                 ///< the model's id (robot file stem or URDF name)
  std::string source;                ///< RobotModel::source: where its limits come from
  bool continuous = false;           ///< no position limits (margin is +inf)
  double lower = 0, upper = 0;       ///< the robot's position limits, rad
  double min = 0, max = 0;           ///< the trajectory's q range, rad
  double margin = 0;                 ///< min(min - lower, upper - max), rad; < 0: past a limit
  double velocity = 0;               ///< the robot's |dq| bound, rad/s
  double max_speed = 0;              ///< the fastest |dq| (dq, else backward differences of q)
};
/// Per joint of `traj`, in order (its joints must be the models' joints in order, as
/// checkLimits requires; throws dal::Error otherwise).
std::vector<JointRange> jointRanges(const Trajectory& traj, const std::vector<RobotModel>& models);

/// One physical robot a run drives: its full joint trajectory at the simulation's dt and
/// the models whose limits it must respect, in joint order.
struct RobotExport {
  Trajectory traj;
  std::vector<RobotModel> models;
  std::vector<std::string> arm_names;  ///< the scene arms that drive it
  /// "lwr4plus (arm A)": how a menu or message names this robot.
  std::string label() const;
};

/// Every robot a finished run drives. Planar arms with a hardware map become their robot's
/// full joint vector (core/io/hardware.h); robot-file arms give their own joints, and the
/// left and right arm of one robot (baxter_left + baxter_right, or two chains of one URDF)
/// make one trajectory.
/// Velocities are the executed ones, (q[k+1] - q[k]) / dt of the Euler step (2.27), so they
/// agree with q exactly. Throws dal::Error if an arm stands for no real robot, naming it.
std::vector<RobotExport> robotExports(const Simulation& sim);

/// The export named by a robot id or an arm name; with an empty name the only one.
/// Throws dal::Error listing the robots the scene drives when the choice is ambiguous or
/// unknown.
const RobotExport& pickRobotExport(const std::vector<RobotExport>& exports, const std::string& name);

/// A trajectory resampled for one robot at rate_hz, with its limit check (1 % velocity
/// tolerance, as every export uses).
struct PreparedExport {
  Trajectory traj;
  std::vector<RobotModel> models;
  std::vector<LimitViolation> violations;
  std::vector<TaskLimitCrossing> task_limits;  ///< the scene's task limits on this robot
  std::vector<JointRange> ranges;              ///< each joint's robot range, run range and margin
};
/// `task_limits` (sceneTaskLimits of the run's scene) are checked on the resampled
/// trajectory and reported beside the robot's limits.
PreparedExport prepareExport(const RobotExport& e, double rate_hz, const std::string& scene,
                             const std::vector<TaskLimit>& task_limits = {});

/// What replaying a trajectory on a robot would do, checked before anything moves.
struct ReplayCheck {
  bool joints_match = false;            ///< the file's joints are the models' joints, in order
  std::vector<std::string> model_joints;
  std::vector<LimitViolation> violations;  ///< position, and velocity beyond 1 %
  bool has_dq = false;
  /// Fastest joint relative to its bound (file velocities, else finite differences).
  double worst_velocity = 0, worst_velocity_fraction = 0;
  std::string worst_velocity_joint;
  double worst_velocity_bound = 0;
  /// Worst disagreement of dq with the q differences, as a fraction of the joint's bound.
  double dq_mismatch = 0;
  std::string dq_mismatch_joint;
  bool consistent = true;               ///< dq_mismatch <= 0.25 (or no dq)
  std::vector<double> path_length;      ///< end-effector path length per model, m
  /// Two models: the largest change of the relative pose (4.1) from its first value.
  bool has_relative = false;
  double drift_position = 0, drift_rotation = 0;  ///< m, rad
  double duration = 0, rate_hz = 0;     ///< s, points per second
  /// Joints match, no limit violation, consistent velocities (the drift bound is the
  /// caller's, see passes()).
  bool ok() const { return joints_match && violations.empty() && consistent; }
  bool passes(double max_drift) const { return ok() && (!has_relative || drift_position <= max_drift); }
};

/// Checks `traj` against `models` (joint order = models in order). No exception for a
/// failing check; dal::Error only if a point cannot be evaluated (wrong sizes are reported
/// as joints_match = false and nothing else is computed).
ReplayCheck checkReplay(const Trajectory& traj, const std::vector<RobotModel>& models);

/// The check as text, one line per item ("PASS limits: ...", "result: passed"), as the
/// headless replay prints it and the GUI's replay panel shows it. max_drift <= 0: the drift
/// is informative only. `notes` (ReplayRobot::notes) follow the first line, as "INFO" lines.
std::string replayReport(const std::string& file, const std::string& robot, const Trajectory& traj,
                         const std::vector<RobotModel>& models, const ReplayCheck& c, double max_drift = 0,
                         const std::vector<std::string>& notes = {});

/// End-effector poses of every model at one point of a trajectory whose joints match.
std::vector<Pose> replayPoses(const TrajectoryPoint& p, const std::vector<RobotModel>& models);

}  // namespace dal
