#pragma once
// Forward kinematics and geometric Jacobian of a serial revolute chain (2.10-2.18).
#include <array>

#include "core/model/robot_model.h"

namespace dal {

/// Workspace filled by the algorithms below (Pinocchio's Data): preallocated, reused.
struct ChainData {
  int n = 0;
  /// frames[i]: world pose of DH frame i; joint i rotates about frames[i].z (i = 0..n-1);
  /// frames[n] is the flange.
  std::array<Pose, kMaxArmDof + 1> frames;
  std::array<double, kMaxArmDof> sign{};  ///< d theta_i / d q_i (DH sign)
  Pose ee = Pose::Identity();  ///< tool point = frames[n] * tool
  Jac6 J;                      ///< 6 x n geometric Jacobian at ee, world frame: [v; omega]
};

/// Forward kinematics of every joint frame: T_0 = base * mount, T_{i+1} = T_i * DH_i(q_i)
/// (or Rz(theta_i) * link_i for general joints, see jointTransform).
void forwardKinematics(const RobotModel& m, const Pose& base, const double* q, ChainData& d);

/// Geometric Jacobian at the end-effector from the frames of forwardKinematics:
/// column i = sign_i [z_i x (p_e - p_i); z_i] (2.11, 2.14).
void geometricJacobian(ChainData& d);

/// Both of the above.
inline void kinematics(const RobotModel& m, const Pose& base, const double* q, ChainData& d) {
  forwardKinematics(m, base, q, d);
  geometricJacobian(d);
}

/// Positional Jacobian (3 x n, 2.19) of a world point p rigidly attached to link `link`
/// (the body moved by joints 0..link); columns of later joints are zero.
void pointJacobian(const ChainData& d, int link, const Vec3& p,
                   Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmDof>& Jp);

/// Planar angle of a pose about world z.
inline double planarAngle(const Pose& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

/// One DH transform Rz(theta) Tz(d) Tx(a) Rx(alpha).
Pose dhTransform(const DHRow& r, double q);

/// Frame i -> frame i+1 of a model: its DH transform, or Rz(theta) * link[i] for a general
/// (URDF) joint.
Pose jointTransform(const RobotModel& m, int i, double q);

}  // namespace dal
