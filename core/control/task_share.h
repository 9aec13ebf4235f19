#pragma once
// How much of the absolute task's velocity (5.2) a command delivers: the position rows ask
// for x = xdot_Ad + K e_A, the joints give J_A dq. In the successive form (3.26, 4.15) the
// absolute level is projected into the null space of the relative one, so it can fall short
// while SNS keeps s = 1: this read-out shows where a path lag comes from. Pure function of
// a scene and one recorded instant (q, dq at t). The simulation records it with every sample
// (Sample::absolute) from the kinematics its step computed; the views read that.
#include "core/kinematics/chain.h"
#include "core/model/scene.h"

namespace dal {

struct AbsoluteTaskShare {
  bool valid = false;      ///< the scene has an enabled absolute task
  double asked = 0;        ///< |xdot_Ad + K e_A|, m/s (position rows)
  double delivered = 0;    ///< |J_A dq|, m/s
  /// Component of J_A dq along x over |x|: 1 = the asked velocity in full, 0 = none of it
  /// (1 by convention when nothing is asked).
  double share = 1;
};

/// q, dq: the equivalent manipulator's joints (arm A then B); t: the path time the sample was
/// commanded at (Sample::tau, which is the clock time t under the clock time law).
/// Recomputes the master's kinematics at q (one chain, no heap).
AbsoluteTaskShare absoluteTaskShare(const Scene& s, double t, const VecN& q, const VecN& dq);
/// The same from the master's kinematics at q (frames and Jacobian), when the caller has them.
AbsoluteTaskShare absoluteTaskShare(const Scene& s, double t, const ChainData& master, const VecN& dq);

}  // namespace dal
