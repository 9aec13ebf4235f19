#pragma once
// Checks of a chain's kinematics shared by the robot-file, URDF and KDL tests: random
// configurations within the joint limits, and the analytic Jacobian against central finite
// differences of FK (two independent paths must agree).
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/kinematics/chain.h"
#include "core/model/robot_model.h"

namespace dal::testing {

/// A configuration drawn uniformly within the limits (a continuous joint over [-pi, pi]).
inline std::vector<double> randomQ(const RobotModel& m, std::mt19937& rng) {
  std::vector<double> q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const JointSpec& j = m.joints[i];
    q[i] = std::uniform_real_distribution<double>(j.continuous ? -M_PI : j.lower, j.continuous ? M_PI : j.upper)(rng);
  }
  return q;
}

/// Largest |J - J_fd| entry over `trials` random configurations, J_fd the central
/// difference of the end-effector position and orientation (rotation vector of
/// R(q + h) R(q - h)^T) with step h.
inline double finiteDifferenceJacobianError(const RobotModel& m, std::mt19937& rng, int trials, double h = 1e-6) {
  ChainData d, dp, dm;
  double worst = 0;
  for (int t = 0; t < trials; ++t) {
    const auto q = randomQ(m, rng);
    kinematics(m, Pose::Identity(), q.data(), d);
    for (int i = 0; i < m.dof(); ++i) {
      auto qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      forwardKinematics(m, Pose::Identity(), qp.data(), dp);
      forwardKinematics(m, Pose::Identity(), qm.data(), dm);
      const Vec3 v = (dp.ee.translation() - dm.ee.translation()) / (2 * h);
      const Eigen::AngleAxisd aa(dp.ee.linear() * dm.ee.linear().transpose());
      const Vec3 w = aa.angle() * aa.axis() / (2 * h);
      worst = std::max({worst, (v - d.J.col(i).head<3>()).cwiseAbs().maxCoeff(),
                        (w - d.J.col(i).tail<3>()).cwiseAbs().maxCoeff()});
    }
  }
  return worst;
}

}  // namespace dal::testing
