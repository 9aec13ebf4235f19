#include "core/control/objectives.h"

#include <Eigen/LU>
#include <cmath>

namespace dal {

namespace {
using MatTT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;
double gramDet(const MatTN& J) {
  MatTT G(J.rows(), J.rows());
  G.noalias() = J * J.transpose();
  return G.rows() == 0 ? 1.0 : G.partialPivLu().determinant();
}
}  // namespace

double manipulability(const MatTN& J) {
  if (J.rows() > J.cols()) return 0;
  return std::sqrt(std::max(0.0, gramDet(J)));
}

void relativeManipulability(const MatTN& J, VecN& r) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  r.setZero(n);
  const double w2 = m <= n ? gramDet(J) : 0.0;
  if (!(w2 > 1e-24)) return;
  MatTN Ji(m, n - 1);
  for (int i = 0; i < n; ++i) {
    Ji.leftCols(i) = J.leftCols(i);
    Ji.rightCols(n - 1 - i) = J.rightCols(n - 1 - i);
    const double wi2 = m <= n - 1 ? gramDet(Ji) : 0.0;
    r(i) = std::sqrt(std::max(0.0, wi2 / w2));
  }
}

void midRangeGradient(const RobotModel& m, const double* q, double* grad) {
  const int n = m.dof();
  for (int i = 0; i < n; ++i) {
    const JointSpec& j = m.joints[i];
    const double range = j.upper - j.lower;
    if (j.continuous || !std::isfinite(range) || range <= 0) {
      grad[i] = 0;
      continue;
    }
    const double qbar = 0.5 * (j.upper + j.lower);
    grad[i] = -(q[i] - qbar) / (n * range * range);
  }
}

double activation(double alpha, double beta) {
  if (alpha <= 0) return 1.0;
  if (alpha >= beta) return 0.0;
  const double x = 1.0 / (1.0 - alpha / beta) - beta / alpha;
  return 0.5 * (1.0 - std::tanh(x));
}

LimitZone limitZone(const CriticalJoint& cj, double q) {
  const double a_lo = q - cj.limit_lower, a_hi = cj.limit_upper - q;
  if (a_lo <= a_hi) return {a_lo, cj.threshold_lower - cj.limit_lower, cj.threshold_lower};
  return {a_hi, cj.limit_upper - cj.threshold_upper, cj.threshold_upper};
}

}  // namespace dal
