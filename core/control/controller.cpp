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


// ------------------------------------------------------------------ redundancy per arm
// rank(P_X) = n_X - rank(J_X) per arm (5.15): the supervisor's budget and rule (5.14).
void Controller::armRedundancy(StepReport& out, bool rank) const {
  for (int a = 0; a < arms_; ++a) {
    ArmReport& ar = out.arm[a];
    const int na = a ? nB_ : nA_;
    ar.n = na;
    if (!rank) {  // sizes only
      ar.task_rows = (scene_.arms[a].orientation_specified ? poseRows(space_) : positionRows(space_));
      continue;
    }
    MatTN Jt;
    taskRows(space_, chain_[a].J, scene_.arms[a].orientation_specified, Jt, 0, na);
    ar.task_rows = static_cast<int>(Jt.rows());
    MatNT B;  // P_X = I - B B^T, B an orthonormal basis of J_X's row space
    ar.dr = na - rowSpaceBasis(Jt, scene_.controller.rank_tolerance, B);
    ar.P_diag.resize(na);
    for (int j = 0; j < na; ++j) ar.P_diag(j) = 1.0 - B.row(j).squaredNorm();
  }
}

// Coupled redundancy left by the task levels down to the absolute one: n minus the rank of
// their stacked rows, counted level by level on the part each adds (no SVD of P). With
// `levels`, every level's dr as the thesis counts it (5.3, 5.8): a joint-space level takes
// one degree per scalar objective (s*) and per critical joint, whether it pushes now or not.
void Controller::coupledRedundancy(StepReport& out, bool levels) const {
  MatN Q(n_, n_);
  int cols = 0, used = 0;  // rank of the stacked task rows; degrees the joint-space levels take
  MatTN JP;
  MatNT B;
  const int last = levels ? L_ - 1 : std::min(L_ - 1, abs_level_);
  out.dr_coupled = n_;
  for (int k = 0; k <= last; ++k) {
    if (lv_[k].task) {
      JP = lv_[k].J_vel;
      if (cols) JP.noalias() -= (lv_[k].J_vel * Q.leftCols(cols)) * Q.leftCols(cols).transpose();
      const int r = rowSpaceBasis(JP, scene_.controller.rank_tolerance, B);
      if (cols) B.noalias() -= Q.leftCols(cols) * (Q.leftCols(cols).transpose() * B);
      for (int j = 0; j < r && cols < n_; ++j) Q.col(cols++) = B.col(j).normalized();
    }
    if (k == abs_level_) out.dr_coupled = n_ - cols;
    if (!levels) continue;
    for (TaskType t : {TaskType::Obstacle, TaskType::Manipulability, TaskType::MidRange, TaskType::FaultTolerance})
      if (lv_[k].tasks & bit(t)) ++used;
    if (lv_[k].jl)
      for (int i = 0; i < n_; ++i) used += out.critical[i];
    out.level[k].dr = std::max(0, n_ - cols - used);
  }
}

// ------------------------------------------------------------------ the hierarchy
// The level's generalised inverse and row basis, from one factorisation (LevelInverse), in
// the scene's reading of the pseudo-inverse (3.10): filtered below filter_threshold, or
// plain Moore-Penrose at the relative tolerance.
void Controller::factorVelocity(const MatTN& J, LevelFactor& f) const {
  const auto& c = scene_.controller;
  PinvOptions opt;
  opt.reading = c.pseudo_inverse == PseudoInverse::MoorePenrose ? PinvReading::MoorePenrose : PinvReading::Filtered;
  opt.sigma_damp = c.filter_threshold;
  opt.lambda_max = c.filter_damping;
  f.vel.compute(J, c.solver == Solver::DLS, c.damping, c.rank_tolerance, opt);
}

void Controller::velocity(const LevelFactor& f, const VecT& b, VecN& y) const { f.vel.solve(b, y); }

// P_k u = W u - B_k B_k^T u, the successive level's own projector (4.16, 6.19); u must
// already be zero on saturated joints (W u = u).
void Controller::projectSuccessive(int k, VecN& u) const {
  if (!lv_[k].task) return;
  const MatNT& B = F().fa[k].B;
  projectOut(B, static_cast<int>(B.cols()), u.data());
}

// P*_k u = u - (J_k W)^+ J_k u (6.18, 6.19), J_k the rows level k protects (J_proj): unlike
// P_k it passes a saturated joint's own velocity (q_f) and makes the free joints compensate
// its effect on J_k. With B the orthonormal basis of the rows of J_k W, J_k W = C B^T for
// C = J_k B, so (J_k W)^+ = B C^+ (C of full column rank), a small least-squares solve.
void Controller::pseudoProject(int k, VecN& u) const {
  if (!lv_[k].task) return;
  const MatNT& B = F().fa[k].B;
  if (B.cols() == 0) return;
  using MatTT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;
  const MatTT C = lv_[k].J_proj * B;
  const VecT b = lv_[k].J_proj * u;
  const Eigen::ColPivHouseholderQR<MatTT> qr(C);
  const VecT w = qr.solve(b);
  u.noalias() -= B * w;
}

// Augmented projector after the rows held in the first `cols` columns of F().Qaug:
// P u = W u - Q Q^T u (u zero on saturated joints).
void Controller::projectStrict(int cols, VecN& u) const { projectOut(F().Qaug, cols, u.data()); }

// (5.16): the joint-limit level right below the absolute level passes the absolute level's
// projector P_X as supervisedProjector combines it with the identity for the raised joints
// (rule 5.14, supervisor 5.17); the levels above still bound the result (the caller applies
// them). The n x n matrices are formed only for this level.
bool Controller::limitBelowAbsolute(int k) const {
  return lv_[k].jl && k == jl_level_ && abs_level_ >= 0 && k == abs_level_ + 1;
}
void Controller::limitCombination(const MatN& P_X, const VecN& v, VecN& out) const {
  const MatN I_free = F().wmask.asDiagonal();
  MatN M;
  supervisedProjector(P_X, I_free, limit_raised_, raised_now_, scene_.controller.limit_form, M);
  out.noalias() = M * v;
}
void Controller::successiveProjector(int k, MatN& P) const {
  P = F().wmask.asDiagonal();
  const MatNT& B = F().fa[k].B;
  if (lv_[k].task && B.cols()) P.noalias() -= B * B.transpose();
}
void Controller::strictProjector(int cols, MatN& P) const {
  P = F().wmask.asDiagonal();
  if (cols) P.noalias() -= F().Qaug.leftCols(cols) * F().Qaug.leftCols(cols).transpose();
}

bool Controller::terms(const std::array<bool, kMaxDof>& free, const VecN& dqN, SnsTerms& t, int upto,
                       const std::array<int, kMaxLevels>* base) {
  if (cur_ == best_) cur_ = 1 - best_;  // never overwrite the kept set's factorisations
  F().wmask.resize(n_);
  for (int i = 0; i < n_; ++i) F().wmask(i) = free[i] ? 1.0 : 0.0;
  if (scene_.controller.hierarchy == Hierarchy::Successive) return termsSuccessive(dqN, t, upto, base);
  return termsStrict(dqN, t, upto, base);
}

// Before factoring level k's reduced rows JW: with fewer nonzero columns than rows a level
// of full row rank has lost it for sure, so when the SNS only needs to know that (a level up
// to `upto`, 6.18), no factorisation (nor the SVD a rank-deficient one would take) is spent.
bool Controller::rankLost(int k, const MatTN& JW, int upto, const std::array<int, kMaxLevels>* base) const {
  const int m = static_cast<int>(JW.rows());
  if (!base || k > upto || (*base)[k] < m) return false;
  int cols = 0;
  for (int i = 0; i < n_ && cols < m; ++i) cols += !JW.col(i).isZero(0);
  return cols < m;
}

// Level k has no factorisation yet for this saturation set.
void Controller::clearLevel(int k, SnsTerms& t) {
  F().fa[k].vel.rank = 0;
  F().fa[k].vel.damped = false;
  t.rank[k] = 0;
}

// Factors level k's reduced rows (W-masked; in the strict form also projected) and records
// the rank the SNS must keep (6.18): a damped inverse no longer meets the level exactly, so
// it counts one less. False when a level up to `upto` lost the rank it has in `base`.
bool Controller::factorLevel(int k, const MatTN& J_reduced, SnsTerms& t, int upto,
                             const std::array<int, kMaxLevels>* base) {
  LevelFactor& f = F().fa[k];
  factorVelocity(J_reduced, f);
  t.rank[k] = f.vel.rank - (f.vel.damped ? 1 : 0);
  return !(base && k <= upto && t.rank[k] < (*base)[k]);
}

// Successive form (3.26, 4.15, 5.12) with the SNS reduction of (6.16)-(6.19):
//   dq = dq_N + v_1 + P_1 (v_2 + P_2 (v_3 + ...)),  v_k = (J_k W)^+ (s_k x_k - J_k dq_N),
//   P_k = W - (J_k' W)^+ (J_k' W), J_k' the rows lower levels must respect (P_ab, 4.16).
// Joint-space velocities (q_H, 6.14) enter W-masked at their level, inside P_k. Composed
// inside-out, one column per scale: dq = c + sum_k s_k a_k.
bool Controller::termsSuccessive(const VecN& dqN, SnsTerms& t, int upto, const std::array<int, kMaxLevels>* base) {
  const double tol = scene_.controller.rank_tolerance;
  MatTN JW;
  for (int k = 0; k < L_; ++k) {
    const TaskLevel& lv = lv_[k];
    LevelFactor& f = F().fa[k];
    clearLevel(k, t);
    if (!lv.task) continue;
    JW = lv.J_vel * F().wmask.asDiagonal();
    if (rankLost(k, JW, upto, base)) return false;
    if (!factorLevel(k, JW, t, upto, base)) return false;
    const int extra = static_cast<int>(lv.J_proj.rows() - lv.J_vel.rows());
    if (extra == 0) {
      f.B = f.vel.basis;  // same rows: the velocity's factorisation already spans them
    } else {
      // J_proj = [J_vel; J_extra] (the slave's rows of P_ab, 4.16): the velocity's basis
      // (rank r) plus a basis of what the extra rows add to it, by QR when that part
      // certifies full rank, else by its own (small) SVD; never the SVD of all the rows.
      const MatNT& Q = f.vel.basis;
      const int r = static_cast<int>(Q.cols());
      JW = lv.J_proj.bottomRows(extra) * F().wmask.asDiagonal();
      if (r) JW.noalias() -= (JW * Q) * Q.transpose();
      if (extra_.factor(JW) && extra_.certifies(tol)) {
        f.B.resize(n_, r + extra);
        f.B.rightCols(extra) = extra_.Q;
      } else {
        MatNT Bx;
        const int add = rowSpaceBasis(JW, tol, Bx);
        f.B.resize(n_, r + add);
        f.B.rightCols(add) = Bx;
      }
      f.B.leftCols(r) = Q;
    }
  }
  // Columns: a_k in column k, level k's share of the saturated joints c_k in column L + k.
  MatNC U = MatNC::Zero(n_, 2 * L_);
  bool moving = false;  // only saturated joints run in dq_N: no share without one
  for (int i = 0; i < n_ && !moving; ++i) moving = dqN(i) != 0;
  const bool shares = moving && !printed();  // the exact-levels reading's per-level shares
  VecN u(n_), y(n_);
  VecT r;
  for (int k = L_ - 1; k >= 0; --k) {
    const TaskLevel& lv = lv_[k];
    if (lv.js) U.col(k) += lv.v_js.cwiseProduct(F().wmask);
    if (lv.jl && !limitBelowAbsolute(k)) U.col(k) += lv.v_jl.cwiseProduct(F().wmask);
    if (lv.task) {
      // P_k applies to the columns of the levels below k and to level k's own joint-space
      // velocity (added just above; its task term y comes after, outside P_k).
      const MatNT& B = F().fa[k].B;
      for (int j = k; j < L_; ++j) {
        projectOut(B, static_cast<int>(B.cols()), &U(0, j));
        if (shares && j > k) projectOut(B, static_cast<int>(B.cols()), &U(0, L_ + j));
      }
      // v_k = (J_k W)^+ (s_k x_k - J_k dq_N): the level's own term of (4.15) / (5.12), with
      // W and dq_N of (6.17)-(6.18); the projections above are P_k of (6.19).
      velocity(F().fa[k], lv.x_vel, y);
      U.col(k) += y;
      if (shares) {
        r.noalias() = -(lv.J_vel * dqN);
        velocity(F().fa[k], r, y);
        U.col(L_ + k) = y;
      }
    }
    if (k == abs_level_ && jl_level_ == k + 1 && limitBelowAbsolute(k + 1)) {
      // (5.17): the supervisor's raised joints enter through B and C here.
      // (5.16) in the successive form: P_R (C + B P_AB) v, P_R applied by the levels above.
      MatN P_abs;
      successiveProjector(k, P_abs);
      limitCombination(P_abs, lv_[k + 1].v_jl.cwiseProduct(F().wmask), u);
      U.col(1 + k) += u;
    }
  }
  t.nested = false;
  if (printed()) {
    // (6.16) as printed: q_f through P*_L ... P*_1, the lower levels unscaled beside it; the
    // top level's column is the only one the SNS scales.
    t.c = dqN;
    if (moving)
      for (int k = L_ - 1; k >= 0; --k) pseudoProject(k, t.c);
    for (int k = 1; k < L_; ++k) {
      t.c += U.col(k);
      t.a[k].setZero(n_);
    }
    if (L_ > 0) {
      t.a[0] = U.col(0);
      t.c_upto[0] = t.c;
    }
    return true;
  }
  // dq_N + the saturated joints' share of (6.16), level by level.
  t.c = dqN;
  for (int k = 0; k < L_; ++k) {
    if (shares) t.c += U.col(L_ + k);
    t.c_upto[k] = t.c;
    t.a[k] = U.col(k);
  }
  return true;
}

// Strict form (Siciliano-Slotine; the recursive reading of 4.15 / 5.12 with augmented
// projectors): dq_k = dq_k-1 + (J_k P_k-1)^+ (s_k x_k - J_k dq_k-1),
//   P_k = W - Q_k Q_k^T,  Q_k an orthonormal basis of the rows of [J_1; ...; J_k] W,
// grown by the part of each level's rows that P_k-1 leaves (J_k P_k-1 = J_k W - J_k Q Q^T).
bool Controller::termsStrict(const VecN& dqN, SnsTerms& t, int upto, const std::array<int, kMaxLevels>* base) {
  const double tol = scene_.controller.rank_tolerance;
  const int C = L_ + 1;
  MatNC D = MatNC::Zero(n_, C);
  D.col(0) = dqN;
  F().Qaug.resize(n_, n_);
  int cols = 0, cols_before_abs = 0;
  MatTN JP;
  MatNT B;
  VecN y(n_), u(n_);
  VecT r;
  for (int k = 0; k < L_; ++k) {
    const TaskLevel& lv = lv_[k];
    LevelFactor& f = F().fa[k];
    clearLevel(k, t);
    if (lv.task) {
      if (k == abs_level_) cols_before_abs = cols;
      JP = lv.J_vel * F().wmask.asDiagonal();
      if (rankLost(k, JP, upto, base)) return false;  // rank(J_k W P_k-1) <= rank(J_k W)
      if (cols) JP.noalias() -= (lv.J_vel * F().Qaug.leftCols(cols)) * F().Qaug.leftCols(cols).transpose();
      if (!factorLevel(k, JP, t, upto, base)) return false;
      // dq_k = dq_k-1 + (J_k P_k-1)^+ (s_k x_k - J_k dq_k-1): the recursive (4.15) / (5.12)
      // per scale column, P_k-1 with the W of (6.17).
      for (int c = 0; c < C; ++c) {
        r.noalias() = -(lv.J_vel * D.col(c));
        if (c == 1 + k) r += lv.x_vel;
        velocity(f, r, y);
        D.col(c) += y;
      }
      int add = 0;
      if (lv.J_proj.rows() == lv.J_vel.rows()) {
        B = f.vel.basis;
        add = f.vel.rank;
      } else {
        JP = lv.J_proj * F().wmask.asDiagonal();
        if (cols) JP.noalias() -= (lv.J_proj * F().Qaug.leftCols(cols)) * F().Qaug.leftCols(cols).transpose();
        add = rowSpaceBasis(JP, tol, B);
      }
      // One reorthogonalisation keeps Q orthonormal to round-off over the levels.
      if (cols) B.noalias() -= F().Qaug.leftCols(cols) * (F().Qaug.leftCols(cols).transpose() * B);
      for (int j = 0; j < add && cols < n_; ++j) F().Qaug.col(cols++) = B.col(j).normalized();
    }
    f.q1 = cols;
    if (lv.js) {
      u = lv.v_js.cwiseProduct(F().wmask);
      projectStrict(cols, u);
      D.col(1 + k) += u;
    }
    if (lv.jl) {
      if (limitBelowAbsolute(k)) {
        // (5.16)-(5.17) in the strict form: M built on the projector after the absolute level,
        // bounded by the projector in force before it.
        MatN P_X;
        strictProjector(cols, P_X);
        limitCombination(P_X, lv.v_jl.cwiseProduct(F().wmask), u);
        projectStrict(cols_before_abs, u);
        D.col(1 + k) += u;
      } else {
        u = lv.v_jl.cwiseProduct(F().wmask);
        projectStrict(cols, u);
        D.col(1 + k) += u;
      }
    }
    // What the levels up to k command alone (lower levels correct these columns later).
    t.c_upto[k] = D.col(0);
    for (int j = 0; j <= k; ++j) t.a_upto[k][j] = D.col(1 + j);
  }
  t.nested = true;
  t.c = D.col(0);
  for (int k = 0; k < L_; ++k) t.a[k] = D.col(1 + k);
  return true;
}

// ------------------------------------------------------------------ teaching quantities
// Per-level contributions, task errors and null ranks, numerically with the step's scales.
void Controller::teachSuccessive(StepReport& out) const {
  std::array<VecN, kMaxLevels> w;  // each level's own vector, inside its projector
  VecN y(n_), v_nr;
  VecT r;
  for (int k = 0; k < L_; ++k) {
    const TaskLevel& lv = lv_[k];
    w[k].setZero(n_);
    if (lv.js) w[k] += s_[k] * lv.v_js.cwiseProduct(F().wmask);
    if (lv.jl && !limitBelowAbsolute(k)) w[k] += s_[k] * lv.v_jl.cwiseProduct(F().wmask);
    if (lv.task) {
      projectSuccessive(k, w[k]);
      r = s_[k] * lv.x_vel;
      if (!printed()) r.noalias() -= lv.J_vel * dqN_;  // printed: q_f passes the P*_k instead
      velocity(F().fa[k], r, y);
      w[k] += y;
    }
  }
  // Contribution of level k = P_1 ... P_k-1 w_k; the (5.16) term enters below P_abs.
  for (int k = 0; k < L_; ++k) {
    VecN c = w[k];
    int top = k - 1;
    if (limitBelowAbsolute(k)) {  // k = abs + 1: (5.16) below the absolute level
      MatN P_abs;
      successiveProjector(abs_level_, P_abs);
      limitCombination(P_abs, s_[k] * lv_[k].v_jl.cwiseProduct(F().wmask), v_nr);
      projectSuccessive(abs_level_, c);
      c += v_nr;
      top = abs_level_ - 1;
    }
    for (int j = top; j >= 0; --j) projectSuccessive(j, c);
    out.level[k].contribution = c;
    out.level[k].term = w[k];
  }
  // Own nested terms u_k = w_k + P_k u_k+1, and J_k (dq_N + u_k) against s_k x_k (printed:
  // J_k (P*_k ... P*_L q_f + u_k)).
  VecN u = VecN::Zero(n_), qf = dqN_;
  for (int k = L_ - 1; k >= 0; --k) {
    if (lv_[k].task) projectSuccessive(k, u);
    if (printed()) pseudoProject(k, qf);
    u += w[k];
    if (k == abs_level_ && k + 1 < L_ && limitBelowAbsolute(k + 1)) {
      MatN P_abs;
      successiveProjector(k, P_abs);
      limitCombination(P_abs, s_[k + 1] * lv_[k + 1].v_jl.cwiseProduct(F().wmask), v_nr);
      u += v_nr;
    }
    if (lv_[k].task) {
      const VecN dq_k = (printed() ? qf : dqN_) + u;
      out.level[k].task_error = (lv_[k].J_vel * dq_k - s_[k] * lv_[k].x_vel).cwiseAbs().maxCoeff();
    }
  }
  // Null rank after level k: rank of P_1 ... P_k (not itself a projector), by pivoted QR.
  MatN Pc = MatN::Identity(n_, n_);
  for (int k = 0; k < L_; ++k) {
    if (lv_[k].task) {
      Pc = Pc * F().wmask.asDiagonal();
      const MatNT& B = F().fa[k].B;
      if (B.cols()) Pc.noalias() -= (Pc * B) * B.transpose();
    }
    out.level[k].null_rank = pivotedQRRank(Pc, 1e-9);
    if (k == 0) out.P_R = Pc;
  }
}

void Controller::teachStrict(StepReport& out) const {
  VecN dq = dqN_, y(n_), u(n_);
  VecT r;
  int free_count = 0;
  for (int i = 0; i < n_; ++i) free_count += free_[i];
  int cols_before_abs = 0;
  for (int k = 0; k < L_; ++k) {
    const TaskLevel& lv = lv_[k];
    const int cols = F().fa[k].q1, cols_prev = k ? F().fa[k - 1].q1 : 0;
    if (k == abs_level_) cols_before_abs = cols_prev;
    VecN c = VecN::Zero(n_);
    if (lv.task) {
      r = s_[k] * lv.x_vel;
      r.noalias() -= lv.J_vel * dq;
      velocity(F().fa[k], r, c);
    }
    if (lv.js) {
      u = s_[k] * lv.v_js.cwiseProduct(F().wmask);
      projectStrict(cols, u);
      c += u;
    }
    if (lv.jl) {
      if (limitBelowAbsolute(k)) {
        MatN P_X;
        strictProjector(cols, P_X);
        limitCombination(P_X, s_[k] * lv.v_jl.cwiseProduct(F().wmask), u);
        projectStrict(cols_before_abs, u);
        c += u;
      } else {
        u = s_[k] * lv.v_jl.cwiseProduct(F().wmask);
        projectStrict(cols, u);
        c += u;
      }
    }
    dq += c;
    out.level[k].contribution = c;
    out.level[k].term = c;
    out.level[k].null_rank = free_count - cols;  // P_k = W - Q_k Q_k^T exactly
    if (k == 0) {
      out.P_R = F().wmask.asDiagonal();
      if (cols) out.P_R.noalias() -= F().Qaug.leftCols(cols) * F().Qaug.leftCols(cols).transpose();
    }
  }
  for (int k = 0; k < L_; ++k)
    if (lv_[k].task)
      out.level[k].task_error = (lv_[k].J_vel * out.dq - s_[k] * lv_[k].x_vel).cwiseAbs().maxCoeff();
}

void Controller::report(StepReport& out) const {
  out.teaching = true;
  if (out.degraded & kNonFinite) return;
  for (int a = 0; a < arms_; ++a) {
    ArmReport& ar = out.arm[a];
    const int na = a ? nB_ : nA_;
    MatTN Jt;
    taskRows(space_, chain_[a].J, scene_.arms[a].orientation_specified, Jt, 0, na);
    ar.manipulability = manipulability(Jt);
    relativeManipulability(Jt, ar.r);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof> Jpos = chain_[a].J.topRows<3>();
    ellipse(Jpos, ar.ellipse_axes, ar.ellipse_dirs, positionRows(space_));
    ar.ee = chain_[a].ee;
  }
  if (arms_ == 2) {
    const int pr = positionRows(space_);
    MatTN J_R;
    relativeJacobian(space_, chain_[scene_.master], chain_[1 - scene_.master], scene_.controller.wrench, J_R);
    out.rel_manipulability = manipulability(J_R.topRows(pr));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof> Jpos = J_R.topRows(pr);
    ellipse(Jpos, out.rel_ellipse_axes, out.rel_ellipse_dirs, pr);
  }
  if (jl_level_ < 0) armRedundancy(out, true);  // else the step computed them for the supervisor
  coupledRedundancy(out, true);  // and every level's dr (5.3, 5.8)
  if (scene_.controller.hierarchy == Hierarchy::Successive) teachSuccessive(out);
  else teachStrict(out);
  // The terms as the levels were built (the Equations dock writes them out).
  out.q_f = dqN_;
  for (int k = 0; k < L_; ++k) {
    LevelReport& r = out.level[k];
    const TaskLevel& lv = lv_[k];
    r.J = lv.J_vel;
    // Split by the builders only for a step that asked for the report (in.report).
    const bool split = lv.xdot_d.size() == lv.x_vel.size();
    r.xdot_d = split ? lv.xdot_d : VecT();
    r.Ke = split ? lv.Ke : VecT();
    r.q_plus = lv.v_js + lv.v_jl;
  }
  // A level the SNS left out (infeasible even at s = 0, with those below it) adds nothing.
  for (int k = kept_; k < L_; ++k) {
    out.level[k].contribution.setZero(n_);
    out.level[k].term.setZero(n_);
  }
  bool shared = false;  // (5.16): raised joints share the absolute level's priority
  if (abs_level_ >= 0 && abs_level_ + 1 < L_ && limitBelowAbsolute(abs_level_ + 1))
    for (int i = 0; i < n_; ++i)
      shared |= (limit_raised_[i] || raised_now_[i]) && lv_[abs_level_ + 1].v_jl(i) != 0;
  bool saturating = false;  // printed (6.16): the levels below the top do not compensate q_f
  for (int i = 0; i < n_; ++i) saturating |= !free_[i];
  for (int k = 0; k < L_; ++k) {
    LevelReport& r = out.level[k];
    r.exact = lv_[k].task && s_[k] > 0 && F().fa[k].vel.rank == r.rows && F().fa[k].vel.exact &&
              !(shared && k == abs_level_) && !(printed() && k > 0 && saturating);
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
