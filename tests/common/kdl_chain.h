#pragma once
// The KDL chain of a robot model, built from the same DH rows (shared by the KDL
// cross-check test and the benchmark, so both compare against the same reference).
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

#include "core/model/robot_model.h"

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

}  // namespace dal::testing
