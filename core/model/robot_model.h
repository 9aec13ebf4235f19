#pragma once
// Immutable description of one serial arm (the Model of Pinocchio's Model/Data split).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/model/types.h"

namespace dal {

/// One revolute joint's limits. Angles in rad, velocities in rad/s.
struct JointSpec {
  std::string name;  ///< as the robot's ROS driver publishes it (planar: "q1", ...)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();  ///< |dq| bound, rad/s
  bool continuous = false;  ///< no position limits (Jaco j1, j4-j6)
  bool operator==(const JointSpec&) const = default;
};

/// Standard (distal) DH row: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), theta = sign*q + offset.
struct DHRow {
  double a = 0, alpha = 0, d = 0, theta_offset = 0, sign = 1;
  bool operator==(const DHRow&) const = default;
};

/// How a planar model maps onto the joints of a real robot (hardware-configured planar
/// scenes): full_q[joint_map[i]] = sign[i] * q[i] + offset[i]; all other joints at fixed.
struct HardwareMap {
  std::string robot;              ///< robot model id, e.g. "lwr4plus"
  std::string arm_prefix;         ///< e.g. "left_" for Baxter, "" otherwise
  std::vector<int> joint_map;     ///< full-robot index of each planar joint
  std::vector<double> sign, offset;
  std::vector<double> fixed;      ///< full-robot joint values (size = full dof)
  std::string note;               ///< exactness of the planar sub-chain
  /// Full robot's base -> planar frame 0 (the plane of motion; planar z = its normal), so
  /// full FK position = plane * planar FK position.
  Pose plane = Pose::Identity();
  bool operator==(const HardwareMap& o) const {
    return robot == o.robot && arm_prefix == o.arm_prefix && joint_map == o.joint_map &&
           sign == o.sign && offset == o.offset && fixed == o.fixed && note == o.note &&
           plane.matrix() == o.plane.matrix();
  }
};

struct RobotModel {
  std::string id;        ///< file stem in resources/robots, or "planar" for inline chains
  std::string name;      ///< human-readable
  bool planar = true;    ///< all joint axes parallel to world z (after the base)
  std::vector<DHRow> dh; ///< one row per joint (planar link i: a = L_i)
  std::vector<JointSpec> joints;
  Pose mount = Pose::Identity();  ///< fixed transform base -> frame 0 (e.g. Baxter torso mount)
  Pose tool = Pose::Identity();   ///< flange -> tool point
  std::vector<double> link_width; ///< collision width per link, m (planar Box2D shapes)
  std::optional<HardwareMap> hardware;
  std::string source;    ///< where the numbers come from

  int dof() const { return static_cast<int>(dh.size()); }
  bool operator==(const RobotModel& o) const {
    return id == o.id && name == o.name && planar == o.planar && dh == o.dh &&
           joints == o.joints && mount.matrix() == o.mount.matrix() &&
           tool.matrix() == o.tool.matrix() && link_width == o.link_width &&
           hardware == o.hardware && source == o.source;
  }
  Space space() const { return planar ? Space::Planar : Space::Spatial; }

  /// Planar chain with the given link lengths (m) and no limits.
  static RobotModel planarChain(const std::vector<double>& lengths);
};

/// Throws dal::Error naming the problem (empty chain, too many joints, NaN, lower > upper...).
void validate(const RobotModel& m, const std::string& where = "robot");

}  // namespace dal
