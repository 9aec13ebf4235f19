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

/// One visual primitive of an imported robot (URDF <visual>), rigidly attached to chain
/// frame `body` (0 = frames[0], the base body after the mount; i + 1 = the body joint i
/// moves, attached to frames[i + 1]). Meshes are kept as their bounding cylinder.
struct Visual {
  enum class Kind { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  int body = 0;
  Pose pose = Pose::Identity();  ///< primitive frame relative to frames[body]; cylinders along z
  Vec3 size = Vec3::Zero();      ///< box: edge lengths; cylinder: (radius, radius, length); sphere: (r, r, r)
  Vec3 rgb = Vec3(0.7, 0.7, 0.7);
  std::string mesh;              ///< the mesh file a bounding cylinder stands for, else empty
  bool operator==(const Visual& o) const {
    return kind == o.kind && body == o.body && pose.matrix() == o.pose.matrix() && size == o.size &&
           rgb == o.rgb && mesh == o.mesh;
  }
};

/// How a planar model maps onto the joints of a real robot (hardware-configured planar
/// scenes): full_q[joint_map[i]] = sign[i] * q[i] + offset[i]; all other joints at fixed.
struct HardwareMap {
  std::string robot;              ///< robot model id, e.g. "lwr4plus", or a URDF file path
  /// URDF robots: the chain's base and tip links (empty: the importer's defaults).
  std::string base_link, tip_link;
  std::string arm_prefix;         ///< e.g. "left_" for Baxter, "" otherwise
  std::vector<int> joint_map;     ///< full-robot index of each planar joint
  std::vector<double> sign, offset;
  std::vector<double> fixed;      ///< full-robot joint values (size = full dof)
  std::string note;               ///< exactness of the planar sub-chain
  /// Full robot's base -> planar frame 0 (the plane of motion; planar z = its normal), so
  /// full FK position = plane * planar FK position.
  Pose plane = Pose::Identity();
  bool operator==(const HardwareMap& o) const {
    return robot == o.robot && base_link == o.base_link && tip_link == o.tip_link &&
           arm_prefix == o.arm_prefix && joint_map == o.joint_map &&
           sign == o.sign && offset == o.offset && fixed == o.fixed && note == o.note &&
           plane.matrix() == o.plane.matrix();
  }
};

struct RobotModel {
  std::string id;        ///< file stem in resources/robots, or "planar" for inline chains
  std::string name;      ///< human-readable
  bool planar = true;    ///< all joint axes parallel to world z (after the base)
  std::vector<DHRow> dh; ///< one row per joint (planar link i: a = L_i)
  /// General joints (URDF): when not empty, one per joint, and joint i's transform is
  /// Rz(theta_i) * link[i] instead of the DH Rz(theta) Tz(d) Tx(a) Rx(alpha) (dh[i] then
  /// only gives theta's sign and offset; a, alpha, d are 0). Frame i's z is joint i's axis
  /// (the importer turns each URDF axis onto z), so the algorithms stay those of (2.10-2.18).
  std::vector<Pose> link;
  std::vector<JointSpec> joints;
  Pose mount = Pose::Identity();  ///< fixed transform base -> frame 0 (e.g. Baxter torso mount)
  Pose tool = Pose::Identity();   ///< flange -> tool point
  std::vector<double> link_width; ///< collision width per link, m (planar Box2D shapes)
  std::optional<HardwareMap> hardware;
  std::vector<Visual> visuals;    ///< imported robots' shapes (3D view), else empty
  std::string source;    ///< where the numbers come from

  int dof() const { return static_cast<int>(dh.size()); }
  bool operator==(const RobotModel& o) const {
    return id == o.id && name == o.name && planar == o.planar && dh == o.dh &&
           joints == o.joints && mount.matrix() == o.mount.matrix() &&
           tool.matrix() == o.tool.matrix() && link_width == o.link_width &&
           hardware == o.hardware && source == o.source && sameLinks(o) && visuals == o.visuals;
  }
  bool sameLinks(const RobotModel& o) const {
    if (link.size() != o.link.size()) return false;
    for (size_t i = 0; i < link.size(); ++i)
      if (link[i].matrix() != o.link[i].matrix()) return false;
    return true;
  }
  /// Fixed offset from joint i's frame to joint i+1's (or the flange), after the rotation.
  Vec3 linkOffset(int i) const;
  /// Upper bound on the distance from the base to the tool point.
  double reach() const;
  Space space() const { return planar ? Space::Planar : Space::Spatial; }

  /// Planar chain with the given link lengths (m) and no limits.
  static RobotModel planarChain(const std::vector<double>& lengths);
};

/// Throws dal::Error naming the problem (empty chain, too many joints, NaN, lower > upper...).
void validate(const RobotModel& m, const std::string& where = "robot");

}  // namespace dal
