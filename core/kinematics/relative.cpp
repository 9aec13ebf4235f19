#include "core/kinematics/relative.h"

#include "core/model/scene.h"

namespace dal {

namespace {
Mat3 skew(const Vec3& p) {
  Mat3 S;
  S << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  return S;
}
}  // namespace

Pose relativePose(const ChainData& A, const ChainData& B) { return A.ee.inverse() * B.ee; }

void relativeJacobian(Space space, const ChainData& A, const ChainData& B, Wrench wrench,
                      MatTN& J_R) {
  const Mat3 RT = A.ee.linear().transpose();
  const Vec3 P_R = RT * (B.ee.translation() - A.ee.translation());
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> J6(6, A.n + B.n);
  // Arm A: -psi Omega J_A = [-R^T Jp + S(P_R) R^T Jo ; -R^T Jo]   (4.5)
  J6.block(0, 0, 3, A.n).noalias() = -RT * A.J.topRows<3>();
  J6.block(3, 0, 3, A.n).noalias() = -RT * A.J.bottomRows<3>();
  if (wrench == Wrench::Exact) J6.block(0, 0, 3, A.n).noalias() += skew(P_R) * RT * A.J.bottomRows<3>();
  // Arm B: Omega J_B
  J6.block(0, A.n, 3, B.n).noalias() = RT * B.J.topRows<3>();
  J6.block(3, A.n, 3, B.n).noalias() = RT * B.J.bottomRows<3>();
  const int r = poseRows(space);
  J_R.resize(r, A.n + B.n);
  for (int i = 0; i < r; ++i) J_R.row(i) = J6.row(twistRow(space, i));
}

void poseError(Space space, const Pose& desired, const Pose& actual, VecT& e) {
  const Vec3 dp = desired.translation() - actual.translation();
  const Eigen::AngleAxisd aa(desired.linear() * actual.linear().transpose());
  const Vec3 dphi = aa.angle() * aa.axis();
  e.resize(poseRows(space));
  if (space == Space::Planar) {
    e << dp.x(), dp.y(), dphi.z();
  } else {
    e << dp, dphi;
  }
}

void taskRows(Space space, const Jac6& J, bool orientation, MatTN& out, int col0, int ncols_total) {
  const int r = orientation ? poseRows(space) : positionRows(space);
  out.setZero(r, ncols_total);
  for (int i = 0; i < r; ++i) out.row(i).segment(col0, J.cols()) = J.row(twistRow(space, i));
}

Mat3 rotationFromVector(const Vec3& rv) {
  const double angle = rv.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix() : Mat3::Identity();
}

}  // namespace dal
