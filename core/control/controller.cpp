#include "core/control/controller.h"

#include <algorithm>
#include <cmath>

#include "core/control/objectives.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

namespace dal {

namespace {
unsigned bit(TaskType t) { return 1u << static_cast<unsigned>(t); }

void appendRows(MatTN& J, const MatTN& rows) {
  const int r0 = static_cast<int>(J.rows());
  MatTN tmp = J;
  J.resize(r0 + rows.rows(), rows.cols());
  if (r0) J.topRows(r0) = tmp;
  J.bottomRows(rows.rows()) = rows;
}
void appendVec(VecT& x, const VecT& v) {
  const int r0 = static_cast<int>(x.size());
  VecT tmp = x;
  x.resize(r0 + v.size());
  if (r0) x.head(r0) = tmp;
  x.tail(v.size()) = v;
}

// A task's rows go both into the level's velocity rows and its projector rows.
void addTaskRows(TaskLevel& lv, const MatTN& J, const VecT& x) {
  appendRows(lv.J_vel, J);
  appendVec(lv.x_vel, x);
  appendRows(lv.J_proj, J);
}

// Rotation from a rotation vector (axis * angle).
Mat3 fromRotationVector(const Vec3& rv) {
  return rv.norm() > 0 ? Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix()
                       : Mat3::Identity();
}

// Singularity robustness of the pseudo-inverse: below sigma_min = kSigmaDamp the inverse
// is damped with lambda^2 = (1 - (sigma_min / kSigmaDamp)^2) kLambdaMax^2, so the gain
// |J^#| stays below 1 / (2 kLambdaMax) instead of growing as 1 / sigma_min; far from
// singularities the result is the exact pseudo-inverse (3.10).
constexpr double kSigmaDamp = 0.04;   // m (or rad) per rad
constexpr double kLambdaMax = 0.05;

// Generalised inverse chosen by the scene's solver (pinv or DLS). Sets *damped when the
// singularity-robust damping acted.
int inverse(const ControllerSpec& c, const MatTN& J, MatNT& Jinv, bool* damped = nullptr) {
  if (c.solver == Solver::DLS) return dls(J, c.damping, c.rank_tolerance, Jinv);
  const int rank = pinv(J, c.rank_tolerance, Jinv);
  // |J^+|_F >= 1 / sigma_min: a cheap test that rules out a near-singular J.
  if (rank == 0 || Jinv.norm() * kSigmaDamp <= 1.0) return rank;
  Eigen::JacobiSVD<MatTN> svd(J);
  const double smin = svd.singularValues()(std::min(J.rows(), J.cols()) - 1);
  if (smin >= kSigmaDamp) return rank;
  const double r = smin / kSigmaDamp;
  dls(J, kLambdaMax * std::sqrt(1.0 - r * r), c.rank_tolerance, Jinv);
  if (damped) *damped = true;
  return rank;
}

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
      {kFaultClipped, "fault-clipped"}, {kOverspeed, "over-speed"}};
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
      int r = 0;
      const int m = scene.master;
      if (t.type == TaskType::Relative && arms_ == 2) r = poseRows(space_);
      if (t.type == TaskType::Absolute)
        r = (scene.arms[m].orientation_specified ? poseRows(space_) : positionRows(space_)) +
            (arms_ == 2 ? poseRows(space_) : 0);
      if (t.type == TaskType::Orientation) r = orientationRows(space_);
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
        rel_d_.linear() = fromRotationVector(Vec3(v[3], v[4], v[5]));
      }
    }
  }
}

// Rows of arm a's own task (position, plus orientation if asked), embedded in n columns.
void Controller::armTaskRows(int a, bool orientation, MatTN& J) const {
  taskRows(space_, chain_[a].J, orientation, J, a ? nA_ : 0, n_);
}

// Orientation rows of arm a and their desired velocity K e_o toward R_d (4.10, 2.29).
void Controller::orientationTask(int a, const Mat3& R_d, double gain, MatTN& J, VecT& x) const {
  MatTN full;
  armTaskRows(a, true, full);
  J = full.bottomRows(orientationRows(space_));
  Pose D = Pose::Identity(), A = Pose::Identity();
  D.linear() = R_d;
  A.linear() = chain_[a].ee.linear();
  VecT e;
  poseError(space_, D, A, e);
  x = gain * e.tail(orientationRows(space_));
}

void Controller::buildLevels(const ControlInput& in, StepReport& out) {
  const int m = scene_.master, sl = 1 - m;
  const bool dual = arms_ == 2;
  // Sorted distinct priorities of enabled tasks.
  std::array<int, kMaxLevels> prio{};
  L_ = 0;
  for (const TaskSpec& t : scene_.tasks) {
    if (!t.enabled) continue;
    if (!dual && t.type == TaskType::Relative) continue;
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

  MatTN rows;
  for (int k = 0; k < L_; ++k) {
    TaskLevel& lv = lv_[k];
    lv.priority = prio[k];
    lv.tasks = 0;
    lv.J_vel.resize(0, n_);
    lv.x_vel.resize(0);
    lv.J_proj.resize(0, n_);
    lv.v_js.setZero(n_);
    lv.v_jl.setZero(n_);
    lv.task = lv.js = lv.jl = false;
    for (const TaskSpec& t : scene_.tasks) {
      if (!t.enabled || t.priority != prio[k]) continue;
      if (!dual && t.type == TaskType::Relative) continue;
      lv.tasks |= bit(t.type);
      switch (t.type) {
        case TaskType::Relative: {
          // xdot_R = 0 (rigid grasp) plus feedback K_R e_R (4.9).
          MatTN J_R;
          relativeJacobian(space_, chain_[m], chain_[sl], scene_.controller.wrench, J_R);
          if (m == 1) {  // columns are ordered (master, slave); store them as (arm0, arm1)
            MatTN tmp = J_R;
            J_R.leftCols(nA_) = tmp.rightCols(nA_);
            J_R.rightCols(nB_) = tmp.leftCols(nB_);
          }
          VecT e;
          poseError(space_, rel_d_, relativePose(chain_[m], chain_[sl]), e);
          out.e_R = e;
          addTaskRows(lv, J_R, VecT(t.gain * e));
          lv.task = true;
          break;
        }
        case TaskType::Absolute: {
          // Master end-effector along the path: ([J_A 0]^+ (xdot_d + K e)) (5.2).
          const bool ori = scene_.arms[m].orientation_specified;
          armTaskRows(m, ori, rows);
          const Vec3 ep = in.p_Ad - chain_[m].ee.translation();
          VecT x(rows.rows());
          const int pr = positionRows(space_);
          for (int i = 0; i < pr; ++i) x(i) = in.v_Ad(i) + t.gain * ep(i);
          if (ori) {
            MatTN o;
            VecT xo;
            orientationTask(m, R0_[m], t.gain, o, xo);
            x.tail(xo.size()) = xo;
          }
          addTaskRows(lv, rows, x);
          if (dual) {
            const bool ori_s = scene_.arms[sl].orientation_specified;
            if (scene_.controller.hierarchy == Hierarchy::Successive) {
              // P_ab = blkdiag(P_A, P_B) (4.16): the slave's specified rows bound lower levels.
              armTaskRows(sl, ori_s, rows);
              appendRows(lv.J_proj, rows);
            } else if (ori_s && !ori) {
              // Strict form: the slave's position follows from the grasp, and so does its
              // orientation when the master's is specified (rows that would only repeat
              // level 1 and 2 numerically). Otherwise its specified orientation is a task
              // row of its own (hold the initial orientation).
              MatTN o;
              VecT xo;
              orientationTask(sl, R0_[sl], t.gain, o, xo);
              addTaskRows(lv, o, xo);
            }
          }
          abs_level_ = k;
          lv.task = true;
          out.path_error = ep.head(positionRows(space_)).norm();
          break;
        }
        case TaskType::Orientation: {
          Mat3 R_d = R0_[m];
          const auto& v = t.orientation_target;
          if (space_ == Space::Planar && v.size() == 1)
            R_d = Eigen::AngleAxisd(v[0], Vec3::UnitZ()).toRotationMatrix();
          else if (space_ == Space::Spatial && v.size() == 3)
            R_d = fromRotationVector(Vec3(v[0], v[1], v[2]));
          MatTN o;
          VecT xo;
          orientationTask(m, R_d, t.gain, o, xo);
          addTaskRows(lv, o, xo);
          lv.task = true;
          break;
        }
        case TaskType::Obstacle: {
          // Closest arm only (5.4, 5.5); gain falls linearly to 0 at d_T (5.6).
          if (!in.world) break;
          const ObstacleDistance& c = in.world->closest();
          out.closest = c;
          if (!c.valid || c.distance >= t.threshold) break;
          const double k_a = (1.0 - c.distance / t.threshold) * t.gain;
          out.k_a = k_a;
          const Vec3 nrm = c.normal;  // d|w|/d(point_axis), valid also when penetrating
          Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmDof> Jp;
          pointJacobian(chain_[c.arm], c.link, c.point_axis, Jp);
          const int off = c.arm ? nA_ : 0;
          lv.v_js.segment(off, Jp.cols()) += k_a * (Jp.transpose() * nrm);  // k_a grad |w|
          lv.js = true;
          break;
        }
        case TaskType::JointLimits: {
          // Repulsive velocity toward the nearest threshold, weighted by (5.11) (5.9, 5.10).
          for (const CriticalJoint& cj : t.joints) {
            const int i = (cj.arm ? nA_ : 0) + cj.joint;
            const double q = in.q[i];
            const double a_lo = q - cj.limit_lower, a_hi = cj.limit_upper - q;
            double w = 0, qT = q, alpha = a_lo, beta = 0;
            if (a_lo <= a_hi) {
              beta = cj.threshold_lower - cj.limit_lower;
              qT = cj.threshold_lower;
            } else {
              alpha = a_hi;
              beta = cj.limit_upper - cj.threshold_upper;
              qT = cj.threshold_upper;
            }
            w = activation(alpha, beta);
            out.w(i) = w;
            // Critical by the definition (alpha < beta, 5.2.1), not by w > 0: just inside
            // the threshold (5.11) rounds to exactly 0 in double precision.
            out.critical[i] = alpha < beta;
            const double v = cj.h * w * (qT - q);
            out.dq_limits(i) += v;
            lv.v_jl(i) += v;
          }
          jl_level_ = k;
          lv.jl = true;
          break;
        }
        case TaskType::Manipulability: {
          // Central differences of (3.18) on each selected arm's task rows.
          for (int a = 0; a < arms_; ++a) {
            if (!t.arms.empty() && std::find(t.arms.begin(), t.arms.end(), a) == t.arms.end()) continue;
            const RobotModel& mdl = scene_.arms[a].model;
            const int na = mdl.dof(), off = a ? nA_ : 0;
            std::array<double, kMaxArmDof> qa;
            for (int j = 0; j < na; ++j) qa[j] = in.q[off + j];
            ChainData cd;
            MatTN Jt;
            for (int j = 0; j < na; ++j) {
              const double h = 1e-6, q0 = qa[j];
              double wpm[2];
              for (int sgn = 0; sgn < 2; ++sgn) {
                qa[j] = q0 + (sgn ? -h : h);
                kinematics(mdl, scene_.arms[a].base, qa.data(), cd);
                taskRows(space_, cd.J, scene_.arms[a].orientation_specified, Jt, 0, na);
                wpm[sgn] = manipulability(Jt);
              }
              qa[j] = q0;
              lv.v_js(off + j) += t.gain * (wpm[0] - wpm[1]) / (2 * h);
            }
          }
          lv.js = true;
          break;
        }
        case TaskType::MidRange: {
          for (int a = 0; a < arms_; ++a) {
            if (!t.arms.empty() && std::find(t.arms.begin(), t.arms.end(), a) == t.arms.end()) continue;
            const int off = a ? nA_ : 0;
            std::array<double, kMaxArmDof> g;
            midRangeGradient(scene_.arms[a].model, in.q + off, g.data());
            for (int j = 0; j < scene_.arms[a].model.dof(); ++j) lv.v_js(off + j) += t.gain * g[j];
          }
          lv.js = true;
          break;
        }
        case TaskType::FaultTolerance: {
          // grad H = -(q - q0) (6.12), toward the fault-tolerant configuration; off once a
          // fault is active if the scene asks (section 6.4).
          bool fault = false;
          if (in.faulty)
            for (int i = 0; i < n_; ++i) fault |= (*in.faulty)[i];
          if (fault && scene_.controller.fault_gain_off) break;
          for (int a = 0; a < arms_; ++a) {
            if (!t.arms.empty() && std::find(t.arms.begin(), t.arms.end(), a) == t.arms.end()) continue;
            const int off = a ? nA_ : 0, na = a ? nB_ : nA_;
            for (int j = 0; j < na; ++j) lv.v_js(off + j) += -t.gain * (in.q[off + j] - q_opt_[a](j));
          }
          lv.js = true;
          break;
        }
      }
    }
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
  for (int a = 0; a < arms_; ++a) {
    const int off = a ? nA_ : 0, na = a ? nB_ : nA_;
    const bool nonredundant = out.arm[a].dr == 0;
    for (int j = 0; j < na; ++j) {
      if (rule == LimitRule::Identity || (rule == LimitRule::Auto && nonredundant))
        limit_raised_[off + j] = true;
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
    if (raised_[i] && out.critical[i]) out.degraded |= kSupervisorRaised;
  }
}

void Controller::solve(int upto, const std::array<bool, kMaxDof>& free, const VecN& dqN,
                       const std::array<double, kMaxLevels>& s, VecN& dq, StepReport* out,
                       std::array<int, kMaxLevels>* ranks) {
  const auto& ctl = scene_.controller;
  MatN W = MatN::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) W(i, i) = free[i] ? 1.0 : 0.0;
  dq = dqN;
  MatN P = W;          // projector onto what the levels so far leave free (recursive)
  MatN Pcum = MatN::Identity(n_, n_);  // product of level projectors (successive)
  MatN P_before = W;   // projector in force before the absolute level
  MatN Pcum_before = Pcum;
  MatN P_abs = W;      // the absolute level's own projector (successive)
  MatNT Jinv;
  MatTN JW;
  MatN Pk;
  VecN c(n_);
  bool damped = false;
  for (int k = 0; k < upto; ++k) {
    const TaskLevel& lv = lv_[k];
    c.setZero(n_);
    int rank = 0;
    if (lv.task) {
      if (k == abs_level_) {
        P_before = P;
        Pcum_before = Pcum;
      }
      if (ctl.hierarchy == Hierarchy::Successive) {
        // v_k = (J_k W)^+ (s_k x_k - J_k dqN);  dq = dqN + v_1 + P_1 (v_2 + P_2 (...)) (3.26)
        JW = lv.J_vel * W;
        rank = inverse(ctl, JW, Jinv, &damped);
        VecT x = s[k] * lv.x_vel;
        x.noalias() -= lv.J_vel * dqN;
        c.noalias() = Pcum * (Jinv * x);
        JW = lv.J_proj * W;
        MatNT Jp;
        pinv(JW, ctl.rank_tolerance, Jp);
        Pk = W;
        Pk.noalias() -= Jp * JW;  // P_k = W - (J W)^+ (J W)
        if (k == abs_level_) P_abs = Pk;
        Pcum = Pcum * Pk;
        P = Pcum;
      } else {
        // dq += (J_k P)^+ (s_k x_k - J_k dq);  P -= (J_k P)^+ (J_k P)  (augmented projector)
        JW = lv.J_vel * P;
        rank = inverse(ctl, JW, Jinv, &damped);
        VecT x = s[k] * lv.x_vel;
        x.noalias() -= lv.J_vel * dq;
        c.noalias() = Jinv * x;
        JW = lv.J_proj * P;
        MatNT Jp;
        pinv(JW, ctl.rank_tolerance, Jp);
        P.noalias() -= Jp * JW;
        Pcum = P;
        if (k == abs_level_) P_abs = P;
      }
      if (rank < lv.J_vel.rows() && out) out->degraded |= kSingular;
      if (damped && out) out->degraded |= kDamped | kSingular;
    }
    if (lv.js || lv.jl) {
      VecN v = W * (s[k] * lv.v_js);
      c.noalias() += Pcum * v;
      if (lv.jl) {
        VecN vjl = W * (s[k] * lv.v_jl);
        if (k == jl_level_ && abs_level_ >= 0 && k == abs_level_ + 1) {
          // P_R (C + B P_AB) v (5.16): the levels above the absolute one still bound the
          // result (P_R, successive; the projector before the absolute level, recursive).
          const bool succ = ctl.hierarchy == Hierarchy::Successive;
          MatN M;
          supervisedProjector(succ ? P_abs : P, W, limit_raised_, raised_now_, ctl.limit_form, M);
          c.noalias() += (succ ? Pcum_before : P_before) * (M * vjl);
        } else {
          c.noalias() += Pcum * vjl;
        }
      }
    }
    dq += c;
    if (ranks) (*ranks)[k] = rank;
    if (out) {
      LevelReport& r = out->level[k];
      r.priority = lv.priority;
      r.tasks = lv.tasks;
      r.rows = static_cast<int>(lv.J_vel.rows());
      r.rank = rank;
      // Successive: the nested product of projectors is not itself a projector; its rank
      // is still the dimension of what passes to the next level.
      r.null_rank = numericalRank(Pcum, 1e-9);
      r.s = s[k];
      r.contribution = c;
      if (k == 0) out->P_R = Pcum;
    }
  }
}

void Controller::step(const ControlInput& in, StepReport& out) {
  out.t = in.t;
  out.n = n_;
  out.arms = arms_;
  out.degraded = kDegradedNone;
  out.dq.setZero(n_);
  out.saturated.fill(false);
  out.raised.fill(false);
  out.s = 1;
  out.sns_iterations = 0;
  out.e_R.setZero(arms_ == 2 ? poseRows(space_) : 0);
  out.rel_pos_error = out.rel_ori_error = 0;
  out.path_error = 0;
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
  // Kinematics of both arms.
  for (int a = 0; a < arms_; ++a)
    kinematics(scene_.arms[a].model, scene_.arms[a].base, in.q + (a ? nA_ : 0), chain_[a]);
  // Per-arm redundancy, manipulability, r_i and ellipses (for the report and rule 5.14).
  for (int a = 0; a < arms_; ++a) {
    ArmReport& ar = out.arm[a];
    const int na = a ? nB_ : nA_;
    MatTN Jt;
    taskRows(space_, chain_[a].J, scene_.arms[a].orientation_specified, Jt, 0, na);
    ar.n = na;
    ar.task_rows = static_cast<int>(Jt.rows());
    MatNT Jp;
    const int rk = pinv(Jt, scene_.controller.rank_tolerance, Jp);
    ar.dr = na - rk;
    ar.P_diag.resize(na);
    for (int j = 0; j < na; ++j) ar.P_diag(j) = 1.0 - Jp.row(j).dot(Jt.col(j));
    ar.manipulability = manipulability(Jt);
    relativeManipulability(Jt, ar.r);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof> Jpos = chain_[a].J.topRows<3>();
    ellipse(Jpos, ar.ellipse_axes, ar.ellipse_dirs, positionRows(space_));
    ar.ee = chain_[a].ee;
  }
  buildLevels(in, out);
  if (arms_ == 2) {
    const int pr = positionRows(space_);
    out.rel_pos_error = out.e_R.head(pr).norm();
    out.rel_ori_error = out.e_R.tail(out.e_R.size() - pr).norm();
    MatTN J_R;
    relativeJacobian(space_, chain_[scene_.master], chain_[1 - scene_.master], scene_.controller.wrench, J_R);
    out.rel_manipulability = manipulability(J_R.topRows(pr));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof> Jpos = J_R.topRows(pr);
    ellipse(Jpos, out.rel_ellipse_axes, out.rel_ellipse_dirs, pr);
  }
  // Coupled redundancy left by the task levels down to the absolute one: rank of the
  // augmented projector, built level by level (no stacked Jacobian needed).
  {
    MatN P = MatN::Identity(n_, n_);
    MatTN JP;
    MatNT JPp;
    for (int k = 0; k < L_ && k <= abs_level_; ++k) {
      if (!lv_[k].task) continue;
      JP = lv_[k].J_vel * P;
      pinv(JP, scene_.controller.rank_tolerance, JPp);
      P.noalias() -= JPp * JP;
    }
    out.dr_coupled = numericalRank(P, 1e-9);
  }
  updateSupervisor(out);
  out.levels = L_;

  std::array<bool, kMaxDof> free;
  free.fill(true);
  VecN dqN = VecN::Zero(n_);
  std::array<double, kMaxLevels> s;
  s.fill(1.0);
  const auto& ctl = scene_.controller;
  if (ctl.solver == Solver::DLS) out.degraded |= kDamped;
  if (ctl.solver != Solver::SNS) {
    solve(L_, free, dqN, s, out.dq, &out, nullptr);
  } else {
    // SNS across the hierarchy: process levels in priority order; saturate the most
    // critical joint while the level's reduced Jacobian keeps its rank, else scale it.
    auto within = [&](const VecN& v) {
      for (int i = 0; i < n_; ++i)
        if (v(i) < out.lower(i) - 1e-12 || v(i) > out.upper(i) + 1e-12) return false;
      return true;
    };
    if (ctl.fault_column_always && in.faulty) {
      // Faulty joints run at their reduced bound in the direction the plain solution asks.
      VecN dq0;
      solve(L_, free, dqN, s, dq0, nullptr, nullptr);
      for (int i = 0; i < n_; ++i)
        if ((*in.faulty)[i]) {
          free[i] = false;
          dqN(i) = std::min(out.upper(i), std::max(out.lower(i), dq0(i)));
        }
    }
    VecN dq, dq0, dq1;
    std::array<int, kMaxLevels> ranks{}, base{};
    for (int k = 0; k < L_; ++k) {
      solve(k + 1, free, dqN, s, dq, nullptr, &base);
      double s_best = -1;
      auto free_best = free;
      VecN dqN_best = dqN;
      for (int iter = 0; iter <= n_; ++iter) {
        if (within(dq)) break;
        ++out.sns_iterations;
        // dq is affine in s_k: dq = b + s_k a.
        auto s0 = s, s1 = s;
        s0[k] = 0;
        s1[k] = 1;
        solve(k + 1, free, dqN, s0, dq0, nullptr, nullptr);
        solve(k + 1, free, dqN, s1, dq1, nullptr, nullptr);
        const VecN a = dq1 - dq0;
        int j = -1;
        const double ts = taskScalingFactor(a, dq0, out.lower, out.upper, free, j);
        if (ts > s_best) {
          s_best = ts;
          free_best = free;
          dqN_best = dqN;
        }
        const bool joint_space = !lv_[k].task;
        bool restore = joint_space || j < 0;
        if (!restore) {
          free[j] = false;
          dqN(j) = dq(j) > out.upper(j) ? out.upper(j) : (dq(j) < out.lower(j) ? out.lower(j) : (a(j) > 0 ? out.upper(j) : out.lower(j)));
          s[k] = 1;
          solve(k + 1, free, dqN, s, dq, nullptr, &ranks);
          for (int l = 0; l <= k; ++l) restore |= lv_[l].task && ranks[l] < base[l];
        }
        if (restore) {
          free = free_best;
          dqN = dqN_best;
          s[k] = std::max(0.0, s_best);
          if (s_best < 0) out.degraded |= kInfeasible;
          solve(k + 1, free, dqN, s, dq, nullptr, nullptr);
          break;
        }
      }
    }
    solve(L_, free, dqN, s, out.dq, &out, nullptr);
    for (int i = 0; i < n_; ++i) {
      out.saturated[i] = !free[i];
      const double c = std::min(out.upper(i), std::max(out.lower(i), out.dq(i)));
      if (std::abs(c - out.dq(i)) > 1e-9) out.degraded |= kInfeasible;
      out.dq(i) = c;
    }
    for (int k = 0; k < L_; ++k) out.s = std::min(out.s, s[k]);
    if (out.s < 1) out.degraded |= kScaled;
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
}

}  // namespace dal
