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
// dq = dqN + (J W)^+ (s xdot - J dqN)   (3.21), W zeroing saturated columns.
int reducedSolve(const MatTN& J, const VecT& xdot, const VecN& dqN,
                 const std::array<bool, kMaxDof>& free, double s, double tol, VecN& dq, VecN& a) {
  MatTN JW = J;
  for (int i = 0; i < J.cols(); ++i)
    if (!free[i]) JW.col(i).setZero();
  MatNT JWp;
  const int rank = pinv(JW, tol, JWp);
  a.noalias() = JWp * xdot;
  VecT r = -J * dqN;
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
  const int full_rank = reducedSolve(J, xdot, dqN, free, s, rank_tol, dq, a);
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
    const int rank = reducedSolve(J, xdot, dqN, free, s, rank_tol, dq, a);
    if (rank < full_rank) {  // the task can no longer be met exactly: scale it
      free = free_best;
      dqN = dqN_best;
      s = std::max(0.0, s_best);
      reducedSolve(J, xdot, dqN, free, s, rank_tol, dq, a);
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
    reducedSolve(J, xdot, dqN, free, s, rank_tol, dq, a);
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
