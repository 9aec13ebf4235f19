#include "core/control/controller.h"

#include <algorithm>
#include <cmath>

#include "core/control/objectives.h"
#include "core/control/task_table.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

namespace dal {

namespace {
unsigned bit(TaskType t) { return 1u << static_cast<unsigned>(t); }
// The scene's default filter is the one linalg documents (kSigmaDamp, kLambdaMax).
static_assert(ControllerSpec{}.filter_threshold == kSigmaDamp && ControllerSpec{}.filter_damping == kLambdaMax);
}  // namespace

// (5.16)-(5.17): the matrix the joint-limit velocities pass through below the absolute
// level. P_X is that level's projector, I_free the identity on the joints SNS leaves free.
// Joints raised by rule (5.14, whole non-redundant arms: P_IB, P_IA) take I's column; for
// the joints the supervisor raises, B zeroes their part of P_X and C puts I's in its place,
// on rows as printed (C + B P_X) or on columns as the text says (P_X B + C). For the block
// of a whole arm the two coincide; for one joint of a redundant arm they do not.
void supervisedProjector(const MatN& P_X, const MatN& I_free, const std::array<bool, kMaxDof>& by_rule,
                         const std::array<bool, kMaxDof>& by_supervisor, LimitForm form, MatN& M) {
  M = P_X;
  const int n = static_cast<int>(P_X.rows());
  for (int i = 0; i < n; ++i)
    if (by_rule[i]) M.col(i) = I_free.col(i);
  for (int i = 0; i < n; ++i) {
    if (!by_supervisor[i] || by_rule[i]) continue;
    if (form == LimitForm::Rows) M.row(i) = I_free.row(i);
    else M.col(i) = I_free.col(i);
  }
}

const char* raisedByName(RaisedBy r) {
  switch (r) {
    case RaisedBy::Supervisor: return "supervisor";
    case RaisedBy::P_IB: return "P_IB";
    case RaisedBy::P_IA: return "P_IA";
    case RaisedBy::Identity: return "identity";
    case RaisedBy::None: break;
  }
  return "";
}
const char* raisedByEquation(RaisedBy r) {
  return r == RaisedBy::None ? "" : r == RaisedBy::Supervisor ? "(5.17)" : "(5.14)";
}

Controller::Controller(const Scene& scene, const double* q_init) {
  scene_ = scene;
  arms_ = static_cast<int>(scene.arms.size());
  if (arms_ < 1 || arms_ > 2) throw Error("controller: a scene needs one or two arms");
  space_ = scene.space();
  nA_ = scene.arms[0].model.dof();
  nB_ = arms_ == 2 ? scene.arms[1].model.dof() : 0;
  n_ = nA_ + nB_;
  if (n_ > kMaxDof) throw Error("controller: too many joints");
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(q_init[i])) throw Error("controller: initial joint position is not finite");
  for (int a = 0; a < arms_; ++a) {
    kinematics(scene.arms[a].model, scene.arms[a].base, q_init + (a ? nA_ : 0), chain_[a]);
    R0_[a] = chain_[a].ee.linear();
    const int na = a ? nB_ : nA_;
    q_opt_[a] = Eigen::Map<const VecN>(q_init + (a ? nA_ : 0), na);
  }
  if (arms_ == 2) {
    const int m = scene.master, sl = 1 - m;
    rel_d_ = relativePose(chain_[m], chain_[sl]);
  }
  setScene(scene);
  raised_.fill(false);
  detect_order_.fill(0);
}

std::string describeDegraded(unsigned f) {
  static const std::pair<unsigned, const char*> kWords[] = {
      {kSingular, "singular"},  {kDamped, "damped"},         {kScaled, "scaled"},
      {kSupervisorRaised, "raised"}, {kInfeasible, "infeasible"}, {kNonFinite, "non-finite"},
      {kFaultClipped, "fault-clipped"}, {kOverspeed, "over-speed"}, {kGraspLost, "grasp-lost"}};
  std::string s;
  for (const auto& [bit, word] : kWords)
    if (f & bit) s += (s.empty() ? "" : " ") + std::string(word);
  return s;
}

void Controller::setScene(const Scene& scene) {
  if (static_cast<int>(scene.arms.size()) != arms_ || scene.dof() != n_)
    throw Error("controller: a live edit cannot change the arms");
  // Each level's stacked rows must fit the bounded task size (kMaxTaskRows).
  {
    std::array<int, 64> prio{}, rows{};
    int L = 0;
    for (const TaskSpec& t : scene.tasks) {
      if (!t.enabled) continue;
      const int r = taskKind(t.type).rows(scene, t);
      int k = 0;
      while (k < L && prio[k] != t.priority) ++k;
      if (k == L) {
        if (L == 64) throw Error("controller: too many priority levels");
        prio[L++] = t.priority;
      }
      rows[k] += r;
      if (rows[k] > kMaxTaskRows)
        throw Error("controller: priority " + std::to_string(t.priority) + " stacks " +
                    std::to_string(rows[k]) + " task rows, at most " +
                    std::to_string(kMaxTaskRows) + " fit in one level; give the tasks different priorities");
    }
    if (L > kMaxLevels)
      throw Error("controller: " + std::to_string(L) + " priority levels, at most " +
                  std::to_string(kMaxLevels));
  }
  scene_ = scene;
  for (const TaskSpec& t : scene_.tasks) {
    if (t.type == TaskType::FaultTolerance)
      for (int a = 0; a < arms_ && a < static_cast<int>(t.q_opt.size()); ++a)
        if (static_cast<int>(t.q_opt[a].size()) == (a ? nB_ : nA_))
          q_opt_[a] = Eigen::Map<const VecN>(t.q_opt[a].data(), a ? nB_ : nA_);
    if (t.type == TaskType::Relative && !t.relative_from_initial &&
        static_cast<int>(t.relative_target.size()) == poseRows(space_)) {
      const auto& v = t.relative_target;
      if (space_ == Space::Planar) {
        rel_d_ = planarPose(v[0], v[1], v[2]);
      } else {
        rel_d_ = Pose::Identity();
        rel_d_.translation() = Vec3(v[0], v[1], v[2]);
        rel_d_.linear() = rotationFromVector(Vec3(v[3], v[4], v[5]));
      }
    }
  }
}

void Controller::buildLevels(const ControlInput& in, StepReport& out) {
  const bool dual = arms_ == 2;
  // Sorted distinct priorities of enabled tasks.
  std::array<int, kMaxLevels> prio{};
  L_ = 0;
  for (const TaskSpec& t : scene_.tasks) {
    if (!t.enabled) continue;
    if (!dual && taskKind(t.type).two_arms) continue;
    bool seen = false;
    for (int k = 0; k < L_; ++k) seen |= prio[k] == t.priority;
    if (!seen && L_ < kMaxLevels) prio[L_++] = t.priority;
  }
  for (int a = 1; a < L_; ++a)  // insertion sort: at most kMaxLevels entries
    for (int b = a; b > 0 && prio[b - 1] > prio[b]; --b) std::swap(prio[b - 1], prio[b]);
  abs_level_ = jl_level_ = -1;
  out.w.setZero(n_);
  out.dq_limits.setZero(n_);
  out.critical.fill(false);
  out.k_a = 0;
  out.closest = ObstacleDistance{};

  for (int k = 0; k < L_; ++k) {
    TaskLevel& lv = lv_[k];
    TaskBuild b{scene_, space_, arms_, nA_, nB_, n_, chain_, rel_d_, R0_, q_opt_, in, out, lv};
    lv.priority = prio[k];
    lv.tasks = 0;
    lv.J_vel.resize(0, n_);
    lv.x_vel.resize(0);
    lv.xdot_d.resize(0);
    lv.Ke.resize(0);
    lv.J_proj.resize(0, n_);
    lv.v_js.setZero(n_);
    lv.v_jl.setZero(n_);
    lv.task = lv.js = lv.jl = false;
    for (const TaskSpec& t : scene_.tasks) {
      if (!t.enabled || t.priority != prio[k]) continue;
      if (!dual && taskKind(t.type).two_arms) continue;
      lv.tasks |= bit(t.type);
      taskKind(t.type).build(b, t);
    }
    if (lv.tasks & bit(TaskType::Absolute)) abs_level_ = k;
    if (lv.tasks & bit(TaskType::JointLimits)) jl_level_ = k;
  }
}

void Controller::updateSupervisor(StepReport& out) {
  // Which critical joints may pass the absolute level at its own priority (identity
  // column) instead of through its null space (5.14, 5.16, 5.17).
  limit_raised_.fill(false);
  raised_now_.fill(false);
  if (jl_level_ < 0) return;
  const TaskSpec* jl = scene_.findTask(TaskType::JointLimits);
  const LimitRule rule = jl ? jl->rule : LimitRule::Auto;
  const bool below_abs = abs_level_ >= 0 && jl_level_ == abs_level_ + 1;
  if (!below_abs) {
    raised_.fill(false);
    return;
  }
  const auto& ctl = scene_.controller;
  // Which matrix of (5.14) takes P_AB's place: I_AB when no arm is redundant (or the rule
  // says identity), else P_IB (A's block I) or P_IA (B's block I) for the one that is not.
  std::array<bool, 2> identity_block{};
  for (int a = 0; a < arms_; ++a)
    identity_block[a] = rule == LimitRule::Identity || (rule == LimitRule::Auto && out.arm[a].dr == 0);
  const bool all = identity_block[0] && (arms_ < 2 || identity_block[1]);
  std::array<RaisedBy, 2> by_rule{};
  for (int a = 0; a < arms_; ++a)
    by_rule[a] = !identity_block[a] ? RaisedBy::None : all ? RaisedBy::Identity : a == 0 ? RaisedBy::P_IB : RaisedBy::P_IA;
  for (int a = 0; a < arms_; ++a) {
    const int off = a ? nA_ : 0, na = a ? nB_ : nA_;
    for (int j = 0; j < na; ++j) {
      limit_raised_[off + j] = identity_block[a];
      if (identity_block[a] && out.critical[off + j]) out.raised_by[off + j] = by_rule[a];
    }
  }
  if (!ctl.supervisor) {
    raised_.fill(false);
    for (int i = 0; i < n_; ++i) out.raised[i] = limit_raised_[i] && out.critical[i];
    return;
  }
  // Detection order of critical joints (Fig. 5.21): the last detected is the one raised.
  // Instant (5.17 as printed): n_X counts the joints critical now, so a joint's place
  // ends with its critical episode. Sticky: the place is kept until hand-back frees it.
  for (int i = 0; i < n_; ++i) {
    if (out.critical[i] && detect_order_[i] == 0) detect_order_[i] = ++detect_counter_;
    if (out.critical[i] || detect_order_[i] == 0) continue;
    if (ctl.budget == Budget::Instant || ctl.hand_back) detect_order_[i] = 0;
    if (ctl.hand_back) raised_[i] = false;  // extension: priority handed back as well
  }
  // Budget of redundancy: rank(P_X) per arm (thesis), or what the levels leave (coupled).
  std::array<int, 2> budget{out.arm[0].dr, arms_ > 1 ? out.arm[1].dr : 0};
  int coupled = out.dr_coupled;
  std::array<int, kMaxDof> order{};
  int cnt = 0;
  for (int i = 0; i < n_; ++i)
    if (detect_order_[i] != 0) order[cnt++] = i;
  std::sort(order.begin(), order.begin() + cnt,
            [&](int x, int y) { return detect_order_[x] < detect_order_[y]; });
  for (int k = 0; k < cnt; ++k) {
    const int i = order[k];
    const int a = i < nA_ ? 0 : 1;
    if (limit_raised_[i]) continue;  // already at the absolute level by rule (5.14)
    // Thesis: once raised, a joint stays raised; with hand-back it is re-assigned each
    // step in detection order, so it returns to the null space when redundancy frees up.
    if (raised_[i] && !ctl.hand_back) continue;
    raised_[i] = false;
    int& left = ctl.redundancy == Redundancy::PerArm ? budget[a] : coupled;
    if (left > 0) --left;
    else raised_[i] = true;
  }
  for (int i = 0; i < n_; ++i) {
    // B and C act on the critical joints' entries only (5.16).
    raised_now_[i] = raised_[i] && !limit_raised_[i] && out.critical[i];
    out.raised[i] = (limit_raised_[i] || raised_[i]) && out.critical[i];
    if (raised_now_[i]) out.raised_by[i] = RaisedBy::Supervisor;
    if (raised_[i] && out.critical[i]) out.degraded |= kSupervisorRaised;
  }
}


// ------------------------------------------------------------------ the step
void Controller::step(const ControlInput& in, StepReport& out) {
  out.t = in.t;
  out.n = n_;
  out.arms = arms_;
  out.degraded = kDegradedNone;
  out.teaching = false;
  out.dq.setZero(n_);
  out.saturated.fill(false);
  out.raised.fill(false);
  out.raised_by.fill(RaisedBy::None);
  out.s = 1;
  out.sns_iterations = 0;
  out.sns.count = 0;
  out.sns.truncated = false;
  out.e_R.setZero(arms_ == 2 ? poseRows(space_) : 0);
  out.rel_pos_error = out.rel_ori_error = 0;
  out.path_error = out.orientation_error = 0;
  out.p_Ad = in.p_Ad;
  out.v_Ad = in.v_Ad;
  out.P_R.setIdentity(n_, n_);
  out.levels = 0;
  bool finite = in.q != nullptr && in.p_Ad.allFinite() && in.v_Ad.allFinite();
  for (int i = 0; finite && i < n_; ++i) finite = std::isfinite(in.q[i]);
  // Velocity bounds (faults already applied by the caller).
  out.lower.resize(n_);
  out.upper.resize(n_);
  for (int a = 0, i = 0; a < arms_; ++a)
    for (const JointSpec& j : scene_.arms[a].model.joints) {
      out.lower(i) = -j.velocity;
      out.upper(i) = j.velocity;
      ++i;
    }
  if (in.lower) out.lower = *in.lower;
  if (in.upper) out.upper = *in.upper;
  if (!finite) {
    out.degraded |= kNonFinite;
    return;
  }
  // Kinematics of both arms (the frames from the caller when it has them).
  for (int a = 0; a < arms_; ++a) {
    if (in.frames) {
      chain_[a] = in.frames[a];
      geometricJacobian(chain_[a]);
    } else {
      kinematics(scene_.arms[a].model, scene_.arms[a].base, in.q + (a ? nA_ : 0), chain_[a]);
    }
  }
  buildLevels(in, out);
  armRedundancy(out, jl_level_ >= 0);  // the supervisor's budget; else report() fills dr
  if (arms_ == 2) {
    const int pr = positionRows(space_);
    out.rel_pos_error = out.e_R.head(pr).norm();
    out.rel_ori_error = out.e_R.tail(out.e_R.size() - pr).norm();
    if (out.rel_pos_error > kGraspPosTolerance || out.rel_ori_error > kGraspOriTolerance) out.degraded |= kGraspLost;
  }
  if (jl_level_ >= 0) coupledRedundancy(out);  // the supervisor's coupled budget
  updateSupervisor(out);
  out.levels = L_;

  free_.fill(true);
  dqN_.setZero(n_);
  s_.fill(1.0);
  const auto& ctl = scene_.controller;
  if (ctl.solver == Solver::DLS) out.degraded |= kDamped;
  kept_ = L_;
  if (ctl.solver != Solver::SNS) {
    terms(free_, dqN_, terms_, -1, nullptr);
    out.dq = terms_.c;
    for (int k = 0; k < L_; ++k) out.dq += terms_.a[k];
  } else {
    if (ctl.fault_column_always && in.faulty) {
      // Faulty joints run at their reduced bound in the direction the plain solution asks.
      terms(free_, dqN_, terms_, -1, nullptr);
      VecN dq0 = terms_.c;
      for (int k = 0; k < L_; ++k) dq0 += terms_.a[k];
      for (int i = 0; i < n_; ++i)
        if ((*in.faulty)[i]) {
          free_[i] = false;
          dqN_(i) = std::min(out.upper(i), std::max(out.lower(i), dq0(i)));
        }
    }
    // One SNS over the whole stack (6.16)-(6.19); the trace goes to the report.
    const SnsResult res = snsStack(*this, out.lower, out.upper, free_, dqN_, terms_, out.dq, &out.sns);
    // Levels the SNS left out hold s = 0; (6.16) as printed scales the top level only, and
    // the unscaled levels inside its terms go with it when it is left out.
    kept_ = res.kept < levels() ? res.kept : L_;
    VecN unclipped = terms_.c;
    for (int k = 0; k < L_; ++k) {
      const bool scaled = k < levels();
      s_[k] = k >= kept_ ? 0.0 : scaled ? res.s_level[k] : 1.0;
      unclipped += s_[k] * terms_.a[k];
      out.level[k].infeasible = scaled && res.infeasible[k];
    }
    if ((unclipped - out.dq).cwiseAbs().maxCoeff() > 1e-9 || !res.feasible) out.degraded |= kInfeasible;
    out.sns_iterations = res.iterations;
    out.s = res.s;
    if (out.s < 1) out.degraded |= kScaled;
    for (int i = 0; i < n_; ++i) out.saturated[i] = !free_[i];
  }
  for (int k = 0; k < L_; ++k) {
    LevelReport& r = out.level[k];
    const TaskLevel& lv = lv_[k];
    r.priority = lv.priority;
    r.tasks = lv.tasks;
    r.rows = static_cast<int>(lv.J_vel.rows());
    r.rank = F().fa[k].vel.rank;
    r.s = s_[k];
    if (ctl.solver != Solver::SNS) r.infeasible = false;
    r.sns_first = r.sns_count = 0;
    if (lv.task && r.rank < r.rows) out.degraded |= kSingular;
    if (F().fa[k].vel.damped && ctl.solver != Solver::DLS) out.degraded |= kDamped | kSingular;
  }
  for (int i = 0; i < out.sns.count; ++i) {
    LevelReport& r = out.level[out.sns.level[i]];
    if (r.sns_count == 0) r.sns_first = i;
    ++r.sns_count;
  }
  if (!out.dq.allFinite()) {
    out.dq.setZero(n_);
    out.degraded |= kNonFinite;
  }
  // Pinv and DLS leave the rates unbounded (the repulsive velocity (5.9) of a joint far past
  // its limit can ask for tens of rad/s): the robot could not follow, and the Euler step
  // (2.27) then errs by about |dq|^2 dt even on a task the equations hold exactly.
  for (int i = 0; i < n_; ++i)
    if (out.dq(i) < out.lower(i) - 1e-9 || out.dq(i) > out.upper(i) + 1e-9) {
      out.degraded |= kOverspeed;
      break;
    }
  if (in.report) {
    report(out);
  } else {  // no stale teaching values from an earlier step
    for (int a = 0; a < arms_; ++a) {
      out.arm[a].manipulability = 0;
      out.arm[a].r.setZero(out.arm[a].n);
    }
    out.rel_manipulability = 0;
  }
}

}  // namespace dal
