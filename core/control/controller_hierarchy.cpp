#include <algorithm>
#include <cmath>

#include "core/control/controller.h"
#include "core/control/objectives.h"
#include "core/control/task_table.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

// The controller's hierarchy: each level's factorisation, the successive (5.12) and strict
// (3.13) projections, and the SNS terms of every level (3.21, 6.16-6.19). The step that
// drives them is in controller.cpp; the teaching report that reads them in
// controller_report.cpp.

namespace dal {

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
  t.a_upto.resize(n_, SnsTerms::packed(L_, 0));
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
    for (int j = 0; j <= k; ++j) t.upto(k, j) = D.col(1 + j);
  }
  t.nested = true;
  t.c = D.col(0);
  for (int k = 0; k < L_; ++k) t.a[k] = D.col(1 + k);
  return true;
}

}  // namespace dal
