#include "core/control/sns.h"

#include <cmath>
#include <limits>

#include "core/math/linalg.h"

namespace dal {

double taskScalingFactor(const VecN& a, const VecN& b, const VecN& lower, const VecN& upper,
                         const std::array<bool, kMaxDof>& free, int& critical_joint) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double smax = inf, smin = -inf;
  critical_joint = -1;
  for (int i = 0; i < a.size(); ++i) {
    if (!free[i]) continue;
    double lo, hi;
    if (std::abs(a(i)) < 1e-14) {
      // This joint does not scale with s: feasible for all s or for none.
      if (b(i) < lower(i) - 1e-12 || b(i) > upper(i) + 1e-12) return -1;
      continue;
    }
    lo = (lower(i) - b(i)) / a(i);
    hi = (upper(i) - b(i)) / a(i);
    if (a(i) < 0) std::swap(lo, hi);
    if (hi < smax) {
      smax = hi;
      critical_joint = i;
    }
    smin = std::max(smin, lo);
  }
  if (smin > smax || smax < 0 || smin > 1) return -1;
  return std::min(1.0, smax);
}

namespace {
using MatFT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxTaskRows>;
using MatTT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;

// Minimum-norm solutions y_a, y_r of J_f y = xdot and J_f y = r, J_f = the free columns of
// J, by Householder QR of J_f^T = Q R: y = Q [R^-T b; 0]. Orthogonal, so the task error
// stays at round-off (normal equations would square cond(J_f)). Only taken when
// 1 / |R^-1|_F > tol, a lower bound on sigma_min: then the SVD would report full row rank
// too. Returns false (caller uses the SVD) otherwise.
bool reducedQR(const MatTN& J, const std::array<bool, kMaxDof>& free, double tol, const VecT& xdot,
               const VecT& r, VecN& ya, VecN& yr, std::array<int, kMaxDof>& idx, int& nf) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  nf = 0;
  for (int i = 0; i < n; ++i)
    if (free[i]) idx[nf++] = i;
  if (m == 0 || nf < m) return false;
  MatFT A(nf, m);
  for (int i = 0; i < nf; ++i)
    for (int c = 0; c < m; ++c) A(i, c) = J(c, idx[i]);
  std::array<double, kMaxTaskRows> tau;
  for (int k = 0; k < m; ++k) {
    double tail = 0;
    for (int i = k + 1; i < nf; ++i) tail += A(i, k) * A(i, k);
    const double c0 = A(k, k);
    if (tail == 0) {
      tau[k] = 0;
      continue;
    }
    const double beta = -std::copysign(std::sqrt(c0 * c0 + tail), c0);
    tau[k] = (beta - c0) / beta;
    const double inv = 1.0 / (c0 - beta);
    for (int i = k + 1; i < nf; ++i) A(i, k) *= inv;
    A(k, k) = beta;
    for (int j = k + 1; j < m; ++j) {
      double w = A(k, j);
      for (int i = k + 1; i < nf; ++i) w += A(i, k) * A(i, j);
      w *= tau[k];
      A(k, j) -= w;
      for (int i = k + 1; i < nf; ++i) A(i, j) -= w * A(i, k);
    }
  }
  for (int i = 0; i < m; ++i)
    if (A(i, i) == 0) return false;
  // |R^-1|_F^2 from the columns of the upper-triangular inverse.
  MatTT Ri(m, m);
  double fro2 = 0;
  for (int c = 0; c < m; ++c)
    for (int i = c; i >= 0; --i) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = i + 1; k <= c; ++k) v -= A(i, k) * Ri(k, c);
      Ri(i, c) = v / A(i, i);
      fro2 += Ri(i, c) * Ri(i, c);
    }
  if (!(fro2 * tol * tol < 1.0)) return false;
  // z = R^-T b (forward substitution), y = H_0 ... H_{m-1} [z; 0].
  ya.setZero(nf);
  yr.setZero(nf);
  for (int i = 0; i < m; ++i) {
    double va = xdot(i), vr = r(i);
    for (int k = 0; k < i; ++k) {
      va -= A(k, i) * ya(k);
      vr -= A(k, i) * yr(k);
    }
    ya(i) = va / A(i, i);
    yr(i) = vr / A(i, i);
  }
  for (int k = m - 1; k >= 0; --k) {
    if (tau[k] == 0) continue;
    double wa = ya(k), wr = yr(k);
    for (int i = k + 1; i < nf; ++i) {
      wa += A(i, k) * ya(i);
      wr += A(i, k) * yr(i);
    }
    wa *= tau[k];
    wr *= tau[k];
    ya(k) -= wa;
    yr(k) -= wr;
    for (int i = k + 1; i < nf; ++i) {
      ya(i) -= wa * A(i, k);
      yr(i) -= wr * A(i, k);
    }
  }
  return true;
}

// dq = dqN + (J W)^+ (s xdot - J dqN)   (3.21), W zeroing saturated columns; a = (J W)^+ xdot.
// With need_rank > 0 the caller only wants to know whether rank(J W) < need_rank when
// fewer free joints than that remain, so no solution is computed then.
int reducedSolve(const MatTN& J, const VecT& xdot, const VecN& dqN,
                 const std::array<bool, kMaxDof>& free, double s, double tol, int need_rank,
                 VecN& dq, VecN& a) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  VecT r(m);
  r.noalias() = -J * dqN;
  std::array<int, kMaxDof> idx;
  int nf = 0;
  VecN ya, yr;
  if (reducedQR(J, free, tol, xdot, r, ya, yr, idx, nf)) {
    dq = dqN;
    a.setZero(n);
    for (int i = 0; i < nf; ++i) {
      a(idx[i]) = ya(i);
      dq(idx[i]) += yr(i) + s * ya(i);
    }
    return m;
  }
  if (nf < need_rank) return nf;  // rank <= nf: the caller will discard this solution
  MatTN JW = J;
  for (int i = 0; i < n; ++i)
    if (!free[i]) JW.col(i).setZero();
  MatNT JWp;
  const int rank = pinv(JW, tol, JWp);
  a.noalias() = JWp * xdot;
  dq = dqN;
  dq.noalias() += JWp * r;
  dq.noalias() += s * a;
  return rank;
}

bool withinBounds(const VecN& dq, const VecN& lower, const VecN& upper) {
  for (int i = 0; i < dq.size(); ++i)
    if (dq(i) < lower(i) - 1e-12 || dq(i) > upper(i) + 1e-12) return false;
  return true;
}
}  // namespace

SnsResult snsVelocity(const MatTN& J, const VecT& xdot, const VecN& lower, const VecN& upper,
                      double rank_tol, VecN& dq, std::array<bool, kMaxDof>* saturated,
                      SnsTrace* trace) {
  const int n = static_cast<int>(J.cols());
  SnsResult res;
  std::array<bool, kMaxDof> free;
  free.fill(true);
  VecN dqN = VecN::Zero(n), a(n);
  double s = 1;
  const int full_rank = reducedSolve(J, xdot, dqN, free, s, rank_tol, 0, dq, a);
  if (trace) trace->count = 0;
  double s_best = -1;
  std::array<bool, kMaxDof> free_best = free;
  VecN dqN_best = dqN;
  for (int iter = 0; iter <= n; ++iter) {
    if (trace && trace->count < SnsTrace::kMax) {
      trace->dq[trace->count] = dq;
      trace->saturated_joint[trace->count++] = -1;
    }
    if (withinBounds(dq, lower, upper)) break;
    const VecN b = dq - s * a;
    int j = -1;
    const double ts = taskScalingFactor(a, b, lower, upper, free, j);
    if (ts > s_best) {
      s_best = ts;
      free_best = free;
      dqN_best = dqN;
    }
    if (j < 0) {  // nothing left to saturate
      break;
    }
    free[j] = false;
    dqN(j) = dq(j) > upper(j) ? upper(j) : (dq(j) < lower(j) ? lower(j) : (a(j) > 0 ? upper(j) : lower(j)));
    if (trace) trace->saturated_joint[trace->count - 1] = j;
    ++res.iterations;
    const int rank = reducedSolve(J, xdot, dqN, free, s, rank_tol, full_rank, dq, a);
    if (rank < full_rank) {  // the task can no longer be met exactly: scale it
      free = free_best;
      dqN = dqN_best;
      s = std::max(0.0, s_best);
      reducedSolve(J, xdot, dqN, free, s, rank_tol, 0, dq, a);
      if (s_best < 0) res.feasible = false;
      if (trace && trace->count < SnsTrace::kMax) {
        trace->dq[trace->count] = dq;
        trace->saturated_joint[trace->count++] = -1;
      }
      break;
    }
  }
  if (!withinBounds(dq, lower, upper)) {
    // Only reachable when the last saturation left the rank intact but no joint could be
    // found: fall back to the best scaled solution.
    free = free_best;
    dqN = dqN_best;
    s = std::max(0.0, s_best);
    reducedSolve(J, xdot, dqN, free, s, rank_tol, 0, dq, a);
    if (s_best < 0) res.feasible = false;
  }
  // Round-off can leave a free joint 1e-16 past its bound; clip it (changes J dq by as much).
  for (int i = 0; i < n; ++i) dq(i) = std::min(upper(i), std::max(lower(i), dq(i)));
  res.s = s;
  res.saturated = 0;
  for (int i = 0; i < n; ++i) {
    const bool sat = !free[i];
    if (saturated) (*saturated)[i] = sat;
    res.saturated += sat;
  }
  return res;
}

}  // namespace dal
