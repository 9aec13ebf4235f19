#pragma once
// Self-motion of a cooperative pair: joint motions that leave the grasp unchanged.
// The relative task J_R dq = 0 (4.7) leaves null(J_R) free (dimension n - rank J_R, the
// redundancy left after the grasp, cf. Table 5.2); moving along it keeps the relative pose
// to first order, and a CLIK correction with J_R^+ (3.10, 4.10) removes the drift.
#include <array>

#include "core/kinematics/chain.h"
#include "core/model/scene.h"

namespace dal {

/// Relative Jacobian of a dual-arm scene at q (4.7), master = A (scene.master), columns in
/// q order (arm 0 then arm 1). Fills the chains (index = arm) if given. Throws dal::Error
/// for a single-arm scene.
void relativeJacobianAt(const Scene& s, const double* q, MatTN& J_R,
                        std::array<ChainData, 2>* chains = nullptr);

/// Relative pose (slave end-effector in the master's, 4.9) at q.
Pose relativePoseAt(const Scene& s, const double* q);

/// Orthonormal basis of null(J) from the SVD (right singular vectors of the singular values
/// <= tol, plus the n - m columns a wide J cannot reach): N is n x (n - rank). Returns rank.
int nullSpaceBasis(const MatTN& J, double tol, MatN& N);

struct SelfMotion {
  VecN q;                    ///< end configuration
  double rel_pos_error = 0;  ///< |P_R - P_Rd| at the end, m
  double rel_ori_error = 0;  ///< relative orientation error at the end, rad
  int null_dim = 0;          ///< dim null(J_R) at the start
  bool ok = false;           ///< false if direction >= null_dim or the correction diverged
};

/// Moves q along the `direction`-th basis vector of null(J_R) (in the SVD's order at
/// q_start, sign fixed so its largest entry is positive) by `amount` (joint-space arc
/// length, rad), in steps of at most `h`. Each step follows the direction continuously
/// (the previous direction projected onto the new null space), then corrects the relative
/// pose back to `rel_target` (pose of the slave in the master's end-effector frame) by
/// Gauss-Newton CLIK with J_R^+ until the error is below 1e-12.
SelfMotion selfMotion(const Scene& s, const VecN& q_start, const Pose& rel_target,
                      int direction, double amount, double h = 0.02);

}  // namespace dal
