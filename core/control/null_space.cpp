#include "core/control/null_space.h"

#include <cmath>

#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

namespace dal {

void relativeJacobianAt(const Scene& s, const double* q, MatTN& J_R,
                        std::array<ChainData, 2>* chains) {
  if (!s.dualArm()) throw Error("relative Jacobian needs two arms");
  std::array<ChainData, 2> local;
  std::array<ChainData, 2>& ch = chains ? *chains : local;
  const int nA = s.arms[0].model.dof(), nB = s.arms[1].model.dof();
  for (int a = 0; a < 2; ++a) kinematics(s.arms[a].model, s.arms[a].base, q + (a ? nA : 0), ch[a]);
  const int m = s.master, sl = 1 - m;
  MatTN J;
  relativeJacobian(s.space(), ch[m], ch[sl], s.controller.wrench, J);
  // relativeJacobian orders columns (master, slave); store them in q order.
  if (m == 0) {
    J_R = J;
  } else {
    J_R.resize(J.rows(), nA + nB);
    J_R.leftCols(nA) = J.rightCols(nA);
    J_R.rightCols(nB) = J.leftCols(nB);
  }
}

Pose relativePoseAt(const Scene& s, const double* q) {
  std::array<ChainData, 2> ch;
  const int nA = s.arms[0].model.dof();
  for (int a = 0; a < 2; ++a) forwardKinematics(s.arms[a].model, s.arms[a].base, q + (a ? nA : 0), ch[a]);
  return relativePose(ch[s.master], ch[1 - s.master]);
}

int nullSpaceBasis(const MatTN& J, double tol, MatN& N) {
  const int n = static_cast<int>(J.cols());
  // Full V: a wide J has n - m right singular vectors with no singular value at all.
  Eigen::JacobiSVD<MatTN> svd(J, Eigen::ComputeFullV);
  int rank = 0;
  for (int i = 0; i < svd.singularValues().size(); ++i)
    if (svd.singularValues()(i) > tol) ++rank;
  N = svd.matrixV().rightCols(n - rank);
  return rank;
}

namespace {
// Relative pose error e = x_d - x in the master frame (4.10), rows of the scene's space.
void relError(const Scene& s, const double* q, const Pose& target, VecT& e) {
  poseError(s.space(), target, relativePoseAt(s, q), e);
}
}  // namespace

SelfMotion selfMotion(const Scene& s, const VecN& q_start, const Pose& rel_target,
                      int direction, double amount, double h) {
  SelfMotion out;
  out.q = q_start;
  const double tol = s.controller.rank_tolerance > 0 ? s.controller.rank_tolerance : 1e-9;
  MatTN J;
  MatN N;
  relativeJacobianAt(s, q_start.data(), J);
  nullSpaceBasis(J, tol, N);
  out.null_dim = static_cast<int>(N.cols());
  if (direction < 0 || direction >= out.null_dim) return out;
  VecN d = N.col(direction);
  Eigen::Index imax;
  d.cwiseAbs().maxCoeff(&imax);
  if (d(imax) < 0) d = -d;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(amount) / h)));
  const double dh = amount / steps;
  VecT e;
  MatNT Jp;
  VecN q = q_start;
  for (int k = 0; k < steps; ++k) {
    relativeJacobianAt(s, q.data(), J);
    nullSpaceBasis(J, tol, N);
    VecN dn = N * (N.transpose() * d);  // keep following the same self-motion
    const double len = dn.norm();
    if (len < 1e-9) return out;  // the direction left the null space (singularity)
    d = dn / len;
    q += dh * d;
    // CLIK: q += J_R^+ e until the grasp is back (Gauss-Newton on 4.10).
    for (int it = 0; it < 50; ++it) {
      relError(s, q.data(), rel_target, e);
      if (e.norm() < 1e-12) break;
      relativeJacobianAt(s, q.data(), J);
      pinv(J, tol, Jp);
      q += Jp * e;
    }
  }
  relError(s, q.data(), rel_target, e);
  const int pr = positionRows(s.space());
  out.rel_pos_error = e.head(pr).norm();
  out.rel_ori_error = e.tail(e.size() - pr).norm();
  out.q = q;
  out.ok = std::isfinite(out.rel_pos_error) && out.rel_pos_error < 1e-6 && out.rel_ori_error < 1e-6;
  return out;
}

}  // namespace dal
