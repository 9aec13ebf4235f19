#include "core/control/task_share.h"

#include "core/control/path.h"
#include "core/kinematics/chain.h"

namespace dal {

namespace {
const TaskSpec* enabledAbsoluteTask(const Scene& s, const VecN& dq) {
  const TaskSpec* abs = s.findTask(TaskType::Absolute);
  return abs && abs->enabled && !s.arms.empty() && dq.size() >= s.dof() ? abs : nullptr;
}
int masterOffset(const Scene& s) { return s.master ? s.arms[0].model.dof() : 0; }
}  // namespace

AbsoluteTaskShare absoluteTaskShare(const Scene& s, double t, const VecN& q, const VecN& dq) {
  if (!enabledAbsoluteTask(s, dq) || q.size() < s.dof()) return {};
  ChainData c;
  kinematics(s.arms[s.master].model, s.arms[s.master].base, q.data() + masterOffset(s), c);
  return absoluteTaskShare(s, t, c, dq);
}

AbsoluteTaskShare absoluteTaskShare(const Scene& s, double t, const ChainData& c, const VecN& dq) {
  AbsoluteTaskShare out;
  const TaskSpec* abs = enabledAbsoluteTask(s, dq);
  if (!abs) return out;
  const int off = masterOffset(s);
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
