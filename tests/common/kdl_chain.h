#pragma once
// The KDL chain of a robot model, built from the same DH rows (shared by the KDL
// cross-check test and the benchmark, so both compare against the same reference).
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>

#include "core/model/robot_model.h"
#include "tests/common/chain_checks.h"

namespace dal::testing {

inline KDL::Frame toKdl(const Pose& T) {
  const Mat3 R = T.linear();
  const Vec3 p = T.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

/// theta = sign q + offset is KDL's Joint(RotZ, scale = sign, offset). KDL's Segment takes
/// the tip frame at q = 0 (it stores joint.pose(0)^-1 * f_tip), so the tip is the whole DH
/// transform at q = 0, Rz(offset) Tz(d) Tx(a) Rx(alpha). Mount and tool are fixed segments.
inline KDL::Chain kdlChain(const RobotModel& m) {
  KDL::Chain c;
  c.addSegment(KDL::Segment("mount", KDL::Joint(KDL::Joint::Fixed), toKdl(m.mount)));
  for (int i = 0; i < m.dof(); ++i) {
    const DHRow& r = m.dh[i];
    c.addSegment(KDL::Segment(m.joints[i].name, KDL::Joint(m.joints[i].name, KDL::Joint::RotZ, r.sign, r.theta_offset),
                              KDL::Frame::DH(r.a, r.alpha, r.d, r.theta_offset)));
  }
  c.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::Fixed), toKdl(m.tool)));
  return c;
}

/// Largest differences of the end-effector pose and Jacobian (KDL's twist rows are
/// [v; omega], as ours) between a model and a KDL chain over random configurations.
struct KdlDifference {
  double pose = 0, jacobian = 0;
};
inline KdlDifference kdlDifference(const RobotModel& m, const KDL::Chain& chain, std::mt19937& rng, int trials) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q(m.dof());
  KDL::Frame F;
  KDL::Jacobian J(m.dof());
  ChainData d;
  KdlDifference out;
  for (int t = 0; t < trials; ++t) {
    const auto qv = randomQ(m, rng);
    for (int i = 0; i < m.dof(); ++i) q(i) = qv[i];
    if (fk.JntToCart(q, F) != 0 || jac.JntToJac(q, J) != 0) return {INFINITY, INFINITY};
    kinematics(m, Pose::Identity(), qv.data(), d);
    for (int r = 0; r < 3; ++r) {
      out.pose = std::max(out.pose, std::abs(F.p(r) - d.ee.translation()(r)));
      for (int c = 0; c < 3; ++c) out.pose = std::max(out.pose, std::abs(F.M(r, c) - d.ee.linear()(r, c)));
    }
    out.jacobian = std::max(out.jacobian, (J.data - Eigen::MatrixXd(d.J)).cwiseAbs().maxCoeff());
  }
  return out;
}

}  // namespace dal::testing
