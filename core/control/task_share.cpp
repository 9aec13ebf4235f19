#include "core/control/task_share.h"

#include "core/control/path.h"
#include "core/kinematics/chain.h"

namespace dal {

AbsoluteTaskShare absoluteTaskShare(const Scene& s, double t, const VecN& q, const VecN& dq) {
  AbsoluteTaskShare out;
  const TaskSpec* abs = s.findTask(TaskType::Absolute);
  if (!abs || !abs->enabled || s.arms.empty() || q.size() < s.dof() || dq.size() < s.dof()) return out;
  const int m = s.master, off = m ? s.arms[0].model.dof() : 0;
  ChainData c;
  kinematics(s.arms[m].model, s.arms[m].base, q.data() + off, c);
  Vec3 p_Ad, v_Ad;
  evaluatePath(abs->path, t, p_Ad, v_Ad);
  // Position rows only, as the controller builds them (5.2): x, y in the plane, x, y, z in space.
  const int pr = s.space() == Space::Planar ? 2 : 3;
  const Vec3 x = v_Ad + abs->gain * (p_Ad - c.ee.translation());
  const Vec3 Jdq = c.J.topRows<3>() * dq.segment(off, c.n);
  out.valid = true;
  out.asked = x.head(pr).norm();
  out.delivered = Jdq.head(pr).norm();
  out.share = out.asked > 1e-12 ? x.head(pr).dot(Jdq.head(pr)) / (out.asked * out.asked) : 1.0;
  return out;
}

}  // namespace dal
