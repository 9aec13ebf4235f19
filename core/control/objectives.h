#pragma once
// Objective functions and their gradients for the gradient projection method (3.16), and
// the joint-limit repulsive velocity with smooth activation (5.9-5.11).
#include "core/kinematics/chain.h"
#include "core/model/scene.h"

namespace dal {

/// Manipulability sqrt(det(J J^T)) (3.18) of an m x n Jacobian (m <= n); 0 if rank-deficient.
double manipulability(const MatTN& J);

/// Relative manipulability indices r_i = w_i / w (6.2), w_i = manipulability of J without
/// column i; for m = n - 1 this equals |n_i| of the unit null vector (6.11). Sum r_i^2 = n - m
/// (6.3). r is zero where w = 0.
void relativeManipulability(const MatTN& J, VecN& r);

/// Gradient of the mid-range joint-limit objective (3.19):
/// w = -1/(2n) sum ((q_i - qbar_i)/(qM_i - qm_i))^2; joints without finite limits contribute 0.
void midRangeGradient(const RobotModel& m, const double* q, double* grad);

/// Smooth activation (5.11): w(alpha) = 1/2 [1 - tanh(1/(1 - alpha/beta) - beta/alpha)]
/// for alpha in (0, beta), 1 at alpha <= 0, 0 at alpha >= beta.
double activation(double alpha, double beta);

/// Where a watched joint stands against its nearer limit (5.2.1): alpha its distance to that
/// limit, beta the width of that side's threshold zone |q_T - q_L|, q_T that threshold.
/// The joint is critical when alpha < beta.
struct LimitZone {
  double alpha = 0, beta = 0, q_T = 0;
  bool critical() const { return alpha < beta; }
};
LimitZone limitZone(const CriticalJoint& cj, double q);

}  // namespace dal
