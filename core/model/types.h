#pragma once
// Bounded-size Eigen types used in the control loop. Max sizes are compile-time, so
// these live on the stack and a control step never touches the heap (design note 9).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dal {

constexpr int kMaxArmDof = 12;            // joints per arm (planar chains up to 12 links)
constexpr int kMaxDof = 2 * kMaxArmDof;   // joints of the equivalent dual-arm manipulator
constexpr int kMaxTaskRows = 12;          // rows of one priority level (e.g. two 6-D absolute tasks)

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

/// Joint-space vector of one arm or of the dual arm (n <= kMaxDof).
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// n x n joint-space matrix (projectors, weights).
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
/// Task-space vector (m <= kMaxTaskRows).
using VecT = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskRows, 1>;
/// m x n task Jacobian.
using MatTN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxDof>;
/// n x m pseudo-inverse of a task Jacobian.
using MatNT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxTaskRows>;
/// 6 x n geometric Jacobian of one arm: rows [v; omega] in the world frame (2.8).
using Jac6 = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxArmDof>;

/// Thrown for bad arguments or bad input; the message names the problem.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Planar chains are spatial chains moving in the xy-plane; their task rows are
/// vx, vy and omega_z (rows 0, 1, 5 of the 6-row twist), so one implementation serves both.
enum class Space { Planar, Spatial };

inline int positionRows(Space s) { return s == Space::Planar ? 2 : 3; }
inline int orientationRows(Space s) { return s == Space::Planar ? 1 : 3; }
inline int poseRows(Space s) { return s == Space::Planar ? 3 : 6; }
/// Index into the 6-row twist of task row r (planar: 0, 1, 5).
inline int twistRow(Space s, int r) { return s == Space::Planar ? (r < 2 ? r : 5) : r; }

inline Pose planarPose(double x, double y, double theta) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(x, y, 0.0);
  T.linear() = Eigen::AngleAxisd(theta, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

/// Roll-pitch-yaw as URDF and the scene and robot files write them: R = Rz(yaw) Ry(pitch)
/// Rx(roll), rpy = (roll, pitch, yaw).
inline Mat3 rotationFromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

/// The inverse of rotationFromRpy, pitch in [-pi/2, pi/2]. At pitch = +-pi/2 (gimbal lock)
/// roll and yaw turn about the same axis: the whole turn is put in yaw.
inline Vec3 rpyFromRotation(const Mat3& R) {
  const double c = std::hypot(R(2, 1), R(2, 2));  // |cos pitch|
  const double pitch = std::atan2(-R(2, 0), c);
  if (c > 1e-12) return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
  return Vec3(0, pitch, std::atan2(-R(0, 1), R(1, 1)));
}

}  // namespace dal
