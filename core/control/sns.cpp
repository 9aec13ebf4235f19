#include "core/control/sns.h"

#include <cmath>
#include <limits>

#include "core/math/linalg.h"

namespace dal {

double taskScalingFactor(const VecN& a, const VecN& b, const VecN& lower, const VecN& upper,
                         const std::array<bool, kMaxDof>& free, int& critical_joint) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double smax = inf, smin = -inf, worst = 0;
  int limiting = -1, stuck = -1;
  for (int i = 0; i < a.size(); ++i) {
    if (!free[i]) continue;
    if (std::abs(a(i)) < 1e-14) {
      // Does not scale with s: out of bounds here means no s helps (the most violating
      // such joint is the one to saturate when none limits s).
      const double v = std::max(b(i) - upper(i), lower(i) - b(i));
      if (v > 1e-12 && v > worst) {
        worst = v;
        stuck = i;
      }
      continue;
    }
    double lo = (lower(i) - b(i)) / a(i), hi = (upper(i) - b(i)) / a(i);
    if (a(i) < 0) std::swap(lo, hi);
    if (hi < smax) {
      smax = hi;
      limiting = i;
    }
    smin = std::max(smin, lo);
  }
  critical_joint = limiting >= 0 ? limiting : stuck;
  if (stuck >= 0 || smin > smax || smax < 0 || smin > 1) return -1;
  return std::min(1.0, smax);
}

namespace {
bool withinBounds(const VecN& dq, const VecN& lower, const VecN& upper) {
  for (int i = 0; i < dq.size(); ++i)
    if (dq(i) < lower(i) - 1e-12 || dq(i) > upper(i) + 1e-12) return false;
  return true;
}

void record(SnsTrace* tr, int level, const VecN& dq, double s) {
  if (!tr) return;
  if (tr->count == SnsTrace::kMax) {
    tr->truncated = true;
    return;
  }
  tr->dq[tr->count] = dq;
  tr->level[tr->count] = level;
  tr->saturated_joint[tr->count] = -1;
  tr->s[tr->count++] = s;
}

// The terms of the first L levels (the others are unused).
void copyTerms(const SnsTerms& from, int L, SnsTerms& to) {
  to.c = from.c;
  to.nested = from.nested;
  for (int k = 0; k < L; ++k) {
    to.c_upto[k] = from.c_upto[k];
    to.a[k] = from.a[k];
    to.rank[k] = from.rank[k];
  }
  if (from.nested) to.a_upto = from.a_upto.leftCols(SnsTerms::packed(L, 0));
}

// The whole command: dq = c + sum_j s_j a_j.
void compose(const SnsTerms& t, const std::array<double, kMaxLevels>& s, int L, VecN& dq) {
  dq = t.c;
  for (int j = 0; j < L; ++j) dq += s[j] * t.a[j];
}

// What level k is scaled against: the levels up to k with s_k = 0 and the levels above at
// their fixed scales, b = c_upto[k] + sum_{j < k} s_j a_j. Lower levels take no part.
void below(const SnsTerms& t, const std::array<double, kMaxLevels>& s, int k, VecN& b) {
  b = t.c_upto[k];
  if (t.nested)
    for (int j = 0; j < k; ++j) b += s[j] * t.upto(k, j);
  else
    for (int j = 0; j < k; ++j) b += s[j] * t.a[j];
}
// Level k's own column as the levels up to k compose it (in `buf` when nested).
const VecN& own(const SnsTerms& t, int k, VecN& buf) {
  if (!t.nested) return t.a[k];
  buf = t.upto(k, k);
  return buf;
}

// The command of the levels up to k alone at their scales (k = -1: dq_N, nothing but the
// saturated joints).
void prefix(const SnsTerms& t, const std::array<double, kMaxLevels>& s, int k, const VecN& dqN, VecN& dq) {
  if (k < 0) {
    dq = dqN;
    return;
  }
  below(t, s, k, dq);
  if (t.nested) dq += s[k] * t.upto(k, k);
  else dq += s[k] * t.a[k];
}
}  // namespace

SnsResult snsStack(SnsStack& h, const VecN& lower, const VecN& upper, std::array<bool, kMaxDof>& free,
                   VecN& dqN, SnsTerms& t, VecN& dq, SnsTrace* trace) {
  const int L = h.levels(), n = static_cast<int>(lower.size());
  SnsResult res;
  res.kept = L;
  std::array<double, kMaxLevels> s;
  s.fill(1.0);
  if (trace) {
    trace->count = 0;
    trace->truncated = false;
  }
  h.terms(free, dqN, t, -1, nullptr);
  const std::array<int, kMaxLevels> base = t.rank;  // ranks before this run saturates anything
  VecN part(n), b(n), dqN_best(n), a_k(n);
  SnsTerms t_best;  // the terms of the best set: restoring it needs no new factorisation
  bool done = false;
  for (int k = 0; k < L && !done; ++k) {
    double s_best = -1;
    std::array<bool, kMaxDof> free_best = free;
    dqN_best = dqN;
    copyTerms(t, L, t_best);
    h.keep();
    for (;;) {
      // (6.16) as printed: the saturation decision reads the whole command.
      compose(t, s, L, dq);
      record(trace, k, dq, s[k]);
      if (withinBounds(dq, lower, upper)) {
        done = true;  // every lower level keeps s = 1
        break;
      }
      below(t, s, k, b);  // levels up to k at s_k = 0, those above at their fixed scales
      const VecN& own_k = own(t, k, a_k);
      part = b + s[k] * own_k;
      if (withinBounds(part, lower, upper)) break;  // the excess comes from lower levels
      int j = -1;
      const double ts = taskScalingFactor(own_k, b, lower, upper, free, j);
      if (ts > s_best) {
        s_best = ts;
        free_best = free;
        dqN_best = dqN;
        copyTerms(t, L, t_best);
        h.keep();
      }
      bool restore = !h.hasTask(k) || j < 0;
      if (!restore) {
        // Saturate the most critical joint at the bound it runs into (3.21: W_jj = 0, q_f).
        free[j] = false;
        // Flacco's rule: the upper bound when the joint is above it now, else the lower.
        dqN(j) = part(j) > upper(j) ? upper(j) : lower(j);
        if (trace && trace->count > 0) trace->saturated_joint[trace->count - 1] = j;
        ++res.iterations;
        // A level up to k that loses rank ends the search: the stack may stop there.
        restore = !h.terms(free, dqN, t, k, &base);
        for (int l = 0; l <= k && !restore; ++l) restore |= h.hasTask(l) && t.rank[l] < base[l];
      }
      if (restore) {  // no further saturation keeps the levels up to k: scale level k
        free = free_best;
        dqN = dqN_best;
        s[k] = std::max(0.0, s_best);
        copyTerms(t_best, L, t);
        h.recall();
        if (s_best < 0) {
          // Not even s_k = 0 holds: level k's own share of the saturated joints (it keeps
          // J_k dq = 0) is out of bounds. Level k and the levels below it are left out and
          // the levels above keep what they had; clipping instead would break them.
          res.infeasible[k] = true;
          res.feasible = false;
          res.kept = k;
          for (int l = k; l < L; ++l) s[l] = 0;
          done = true;
        }
        if (res.kept < L) prefix(t, s, res.kept - 1, dqN, dq);
        else compose(t, s, L, dq);
        record(trace, k, dq, s[k]);
        break;
      }
    }
  }
  if (res.kept < L) prefix(t, s, res.kept - 1, dqN, dq);
  else compose(t, s, L, dq);
  // Round-off can leave a free joint 1e-16 past its bound; clip it (changes J dq by as much).
  for (int i = 0; i < n; ++i) dq(i) = std::min(upper(i), std::max(lower(i), dq(i)));
  res.s = 1;
  for (int k = 0; k < L; ++k) {
    res.s_level[k] = s[k];
    res.s = std::min(res.s, s[k]);
  }
  res.saturated = 0;
  for (int i = 0; i < n; ++i) res.saturated += !free[i];
  return res;
}

namespace {
// One task J dq = s xdot as a one-level stack: dq = dq_N + (J W)^+ (s xdot - J dq_N) (3.21).
class SingleTask final : public SnsStack {
 public:
  SingleTask(const MatTN& J, const VecT& x, double tol) : J_(J), x_(x), tol_(tol) {}
  int levels() const override { return 1; }
  bool hasTask(int) const override { return true; }
  bool terms(const std::array<bool, kMaxDof>& free, const VecN& dqN, SnsTerms& t, int upto,
             const std::array<int, kMaxLevels>* base) override {
    const int n = static_cast<int>(J_.cols()), m = static_cast<int>(J_.rows());
    JW_ = J_;
    int cols = 0;  // nonzero columns of J W: fewer than m rows cannot keep full row rank
    for (int i = 0; i < n; ++i) {
      if (!free[i]) JW_.col(i).setZero();
      else cols += !JW_.col(i).isZero(0);
    }
    if (base && upto >= 0 && (*base)[0] == m && cols < m) {
      t.rank[0] = cols;
      return false;
    }
    // r = -J dq_N: only the saturated joints run (dq_N is zero on the free ones).
    VecT r = VecT::Zero(m);
    bool moving = false;
    for (int i = 0; i < n; ++i)
      if (!free[i] && dqN(i) != 0) {
        r.noalias() -= dqN(i) * J_.col(i);
        moving = true;
      }
    VecN y;
    if (qr_.factor(JW_) && qr_.certifies(tol_)) {
      qr_.solve(x_, t.a[0]);
      if (moving) qr_.solve(r, y);
      else y.setZero(n);
      t.rank[0] = qr_.m;
    } else {
      t.rank[0] = pinv(JW_, tol_, Jp_);
      t.a[0].noalias() = Jp_ * x_;
      y.noalias() = Jp_ * r;
    }
    t.c = dqN + y;
    t.c_upto[0] = t.c;
    return true;
  }

 private:
  const MatTN& J_;
  const VecT& x_;
  double tol_;
  MatTN JW_;
  MatNT Jp_;
  ThinQR qr_;
};
}  // namespace

SnsResult snsVelocity(const MatTN& J, const VecT& xdot, const VecN& lower, const VecN& upper,
                      double rank_tol, VecN& dq, std::array<bool, kMaxDof>* saturated,
                      SnsTrace* trace) {
  const int n = static_cast<int>(J.cols());
  SingleTask task(J, xdot, rank_tol);
  std::array<bool, kMaxDof> free;
  free.fill(true);
  VecN dqN = VecN::Zero(n);
  SnsTerms t;
  const SnsResult r = snsStack(task, lower, upper, free, dqN, t, dq, trace);
  if (saturated)
    for (int i = 0; i < n; ++i) (*saturated)[i] = !free[i];
  return r;
}

}  // namespace dal
