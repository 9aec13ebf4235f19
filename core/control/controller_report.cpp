#include <algorithm>
#include <cmath>

#include "core/control/controller.h"
#include "core/control/objectives.h"
#include "core/control/task_table.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

// What the controller tells about a step beyond its command: the degrees of redundancy per
// arm and coupled (5.3; the supervisor's budget too, so the step computes them when a
// joint-limit task is on), and the teaching report: each level's contribution, task error
// and null rank (3.26), which only the views and the recorder read.

namespace dal {

namespace {
unsigned bit(TaskType t) { return 1u << static_cast<unsigned>(t); }
}  // namespace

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

}  // namespace dal
