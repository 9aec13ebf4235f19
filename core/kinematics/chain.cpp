#include "core/kinematics/chain.h"

#include <cmath>

namespace dal {

Pose dhTransform(const DHRow& r, double q) {
  const double th = r.sign * q + r.theta_offset;
  const double ct = std::cos(th), st = std::sin(th), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
  Pose T;
  T.matrix() << ct, -st * ca, st * sa, r.a * ct,
                st, ct * ca, -ct * sa, r.a * st,
                0, sa, ca, r.d,
                0, 0, 0, 1;
  return T;
}

Pose jointTransform(const RobotModel& m, int i, double q) {
  const DHRow& r = m.dh[i];
  if (m.link.empty()) return dhTransform(r, q);
  // A URDF joint: the rotation about the (aligned) axis, then the fixed link transform.
  const double th = r.sign * q + r.theta_offset, ct = std::cos(th), st = std::sin(th);
  Pose T = Pose::Identity();
  T.linear() << ct, -st, 0, st, ct, 0, 0, 0, 1;
  return T * m.link[i];
}

void forwardKinematics(const RobotModel& m, const Pose& base, const double* q, ChainData& d) {
  d.n = m.dof();
  d.frames[0] = base * m.mount;
  for (int i = 0; i < d.n; ++i) {
    d.frames[i + 1] = d.frames[i] * jointTransform(m, i, q[i]);
    d.sign[i] = m.dh[i].sign;
  }
  d.ee = d.frames[d.n] * m.tool;
}

void geometricJacobian(ChainData& d) {
  d.J.resize(6, d.n);
  const Vec3 pe = d.ee.translation();
  for (int i = 0; i < d.n; ++i) {
    const Vec3 z = d.frames[i].linear().col(2);
    const double s = d.sign[i];
    d.J.col(i).head<3>() = s * z.cross(pe - d.frames[i].translation());
    d.J.col(i).tail<3>() = s * z;
  }
}

void pointJacobian(const ChainData& d, int link, const Vec3& p,
                   Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmDof>& Jp) {
  Jp.setZero(3, d.n);
  for (int i = 0; i <= link && i < d.n; ++i) {
    const Vec3 z = d.frames[i].linear().col(2);
    Jp.col(i) = d.sign[i] * z.cross(p - d.frames[i].translation());
  }
}

}  // namespace dal
