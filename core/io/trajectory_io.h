#pragma once
// Trajectory files the real robots' replay tools read: the format table, each format's
// writer and reader (core/io/trajectory_<format>.cpp) and loading. Resampling, the limit
// check and the export it guards are the hardware pipeline's (core/export/trajectory_export.h).
//
// Formats (names as exportTrajectory and loadTrajectory take them):
//   baxter-csv  Baxter SDK joint_trajectory_file_playback CSV: header `time,left_s0,...,
//               left_gripper,right_s0,...,right_gripper`, time in s from 0, rad, grippers in
//               percent (0 closed, 100 open; written as a constant, read and range-checked
//               but not kept, since a Trajectory has no gripper channel).
//   ros-yaml    trajectory_msgs/JointTrajectory; one YAML document (`---`) per arm, each with
//               header, joint_names, points {positions, velocities, time_from_start {secs,
//               nsecs}}. Velocities are written when every point has them.
//   krl         KUKA KRL `DEF replay( )` with one `PTP {E6AXIS: A1.., A6.., E1..}` per point,
//               degrees, for the LWR4+: its third joint (lwr_e1_joint) is E1, A3..A6 are the
//               physical joints 4..7. Each line ends in a `; t <s>` comment, read back on import.
//   csv         plain CSV `time,<joint>...[,<joint>.dq...]` plus a metadata file <path>.json.
#include <string>
#include <vector>

#include "core/model/robot_model.h"
#include "core/model/trajectory.h"

namespace dal {

/// One trajectory format (issue 25 point 3): the table below is the one place that knows
/// them; the export dialog, the replay panel, the headless mode and the tests read it. A
/// new format is one entry (and its reader and writer).
struct TrajectoryFormat {
  std::string name;                     ///< as --export and loadTrajectory take it: "ros-yaml"
  std::string label;                    ///< for menus: "ROS trajectory_msgs/JointTrajectory (YAML)"
  std::vector<std::string> extensions;  ///< the first is written: {".yaml", ".yml"}
  std::string carries;                  ///< what the file holds, for tooltips and the README
  /// Whether `text` (a file with one of `extensions`) is this format; formats sharing an
  /// extension are tried in table order, the last of them taking what the others refuse.
  bool (*detect)(const std::string& text);
  Trajectory (*read)(const std::string& text, const std::string& path);
  std::string (*write)(const Trajectory& traj, const std::vector<RobotModel>& arms);
  bool sidecar = false;                 ///< a <path>.json metadata file goes with it
};
const std::vector<TrajectoryFormat>& trajectoryFormatTable();
/// The entry named `name`, or nullptr.
const TrajectoryFormat* findTrajectoryFormat(const std::string& name);
/// The entry a file of this path and text is in (by extension, then detect); throws
/// dal::Error naming the path and the extensions that are read when none is.
const TrajectoryFormat& trajectoryFormatOf(const std::string& path, const std::string& text);
/// "*.csv *.yaml *.yml *.src *.krl": every extension the table reads, for file dialogs.
std::string trajectoryFileGlobs();

/// The format names accepted by exportTrajectory / loadTrajectory (besides "auto").
const std::vector<std::string>& trajectoryFormats();

/// Baxter's 14 arm joints in the CSV's order: left_s0..left_w2, right_s0..right_w2.
const std::vector<std::string>& baxterJointNames();
/// LWR4+ joints in physical order A1, A2, E1, A3, A4, A5, A6.
const std::vector<std::string>& lwrJointNames();

// ---- exporters: throw dal::Error if the trajectory does not fit the format ----

/// `gripper_percent` is written in both gripper columns (default 100: open, so the replay
/// never closes a gripper the planar run knows nothing about).
std::string toBaxterCsv(const Trajectory& left_and_right, double gripper_percent = 100);
/// `arms` splits the joints into one document per arm, in order, and checks the names;
/// empty: one document with all joints.
std::string toRosYaml(const Trajectory& traj, const std::vector<RobotModel>& arms = {});
/// Angles printed with 6 decimals of a degree.
std::string toKrl(const Trajectory& traj);
std::string toPlainCsv(const Trajectory& traj);

struct LimitViolation {
  int point = 0;        ///< index into Trajectory::points
  double t = 0;         ///< s
  std::string joint;
  std::string kind;     ///< "position" or "velocity"
  double value = 0;     ///< rad or rad/s
  double limit = 0;     ///< the bound that was crossed
  double excess = 0;    ///< how far past it (> 0)
};

/// Metadata of a plain CSV export: robot, joint names, units, rate, scene, point count,
/// duration, the limits used and the validation result.
std::string toMetadataJson(const Trajectory& traj, const std::vector<RobotModel>& arms,
                           const std::vector<LimitViolation>& violations, bool forced);

// ---- importers: errors name `source`, the line (or document and point) and the problem ----

Trajectory parseBaxterCsv(const std::string& text, const std::string& source);
Trajectory parseRosYaml(const std::string& text, const std::string& source);
Trajectory parseKrl(const std::string& text, const std::string& source);
/// `metadata_json` (may be empty) sets robot, scene and rate; its joint names must match.
Trajectory parsePlainCsv(const std::string& text, const std::string& source,
                         const std::string& metadata_json = "");

/// Loads a file; format "auto" picks by extension (.csv: Baxter if the header is Baxter's,
/// else plain with <path>.json metadata if present; .yaml/.yml; .src/.krl).
Trajectory loadTrajectory(const std::string& path, const std::string& format = "auto");

/// Structural check every exporter and importer applies: at least one point, times finite
/// and strictly increasing, q (and dq when present) of size joint_names and finite.
void checkTrajectory(const Trajectory& traj, const std::string& where);

}  // namespace dal
