#pragma once
// Reference implementations for checking the tool's SNS, written from the papers and not
// from core/control/sns.cpp: plain dynamic Eigen, an SVD pseudo-inverse, no early exits.
//
// - flaccoSns: Flacco, Siciliano, De Luca's SNS for one task (the algorithm of thesis 3.2.4,
//   3.21) step by step: saturate the most critical joint (smallest S_max,i), keep the best
//   scale seen, and when the reduced Jacobian J W loses rank go back to the best set and
//   scale the task by it.
// - bestScale: the largest s any saturation set reaches with the task met exactly, by
//   exhaustive search over every set of at most n - m joints held at one of their bounds
//   (the optimum of max s s.t. J dq = s xdot, lower <= dq <= upper is reached at such a
//   set: at a vertex of that problem m joints, or m - 1 and s, are determined by the task).
//   3^k sets of k joints: cheap for n <= 7.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dal::testing {

/// Pseudo-inverse by SVD, singular values above tol kept.
inline Eigen::MatrixXd svdPinv(const Eigen::MatrixXd& A, double tol, int* rank = nullptr) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(sv.size());
  int r = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv(i) > tol) {
      inv(i) = 1 / sv(i);
      ++r;
    }
  if (rank) *rank = r;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

/// (J W)^+ for a 0/1 diagonal W: the pseudo-inverse of the free columns, its rows put back
/// in place and zero for the saturated joints (what (J W)^+ is exactly; the SVD of J W
/// itself leaves round-off in those rows, which a nearly singular J W blows up).
inline Eigen::MatrixXd reducedPinv(const Eigen::MatrixXd& J, const Eigen::VectorXd& w, double tol,
                                   int* rank = nullptr) {
  std::vector<int> F;
  for (int i = 0; i < w.size(); ++i)
    if (w(i) != 0) F.push_back(i);
  Eigen::MatrixXd JF(J.rows(), static_cast<int>(F.size()));
  for (size_t c = 0; c < F.size(); ++c) JF.col(static_cast<int>(c)) = J.col(F[c]);
  const Eigen::MatrixXd P = svdPinv(JF, tol, rank);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(J.cols(), J.rows());
  for (size_t c = 0; c < F.size(); ++c) out.row(F[c]) = P.row(static_cast<int>(c));
  return out;
}

/// Flacco's getTaskScalingFactor: S_min,i and S_max,i per joint, s_max = min S_max,i,
/// s_min = max S_min,i; infeasible (returned as -1 here) when s_min > s_max, s_max < 0 or
/// s_min > 1. A joint with a_i = 0 limits nothing when b_i is inside its bounds and makes
/// the set infeasible when it is not.
inline double flaccoScale(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                          const Eigen::VectorXd& hi, int& critical) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double smax = inf, smin = -inf;
  critical = -1;
  bool stuck = false;
  for (int i = 0; i < a.size(); ++i) {
    double Smin, Smax;
    if (std::abs(a(i)) < 1e-12) {
      const bool inside = b(i) >= lo(i) - 1e-12 && b(i) <= hi(i) + 1e-12;
      if (!inside) stuck = true;
      Smin = -inf;
      Smax = inf;
    } else {
      Smin = (lo(i) - b(i)) / a(i);
      Smax = (hi(i) - b(i)) / a(i);
      if (Smin > Smax) std::swap(Smin, Smax);
    }
    if (Smax < smax) {
      smax = Smax;
      critical = i;
    }
    smin = std::max(smin, Smin);
  }
  if (stuck || smin > smax || smax < 0 || smin > 1) return -1;
  return std::min(1.0, smax);
}

struct FlaccoResult {
  Eigen::VectorXd dq;
  double s = 1;
  std::vector<bool> saturated;
  int iterations = 0;
};

inline bool inside(const Eigen::VectorXd& dq, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  for (int i = 0; i < dq.size(); ++i)
    if (dq(i) < lo(i) - 1e-12 || dq(i) > hi(i) + 1e-12) return false;
  return true;
}

/// `keep`: a saturation that leaves sigma_min(J W) at or below it counts as losing rank (the
/// tool's filtered pseudo-inverse damps there, so such a set no longer meets the task exactly);
/// 0 for Flacco's plain rank test.
inline FlaccoResult flaccoSns(const Eigen::MatrixXd& J, const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                              const Eigen::VectorXd& hi, double tol = 1e-10, double keep = 0) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n), dqN = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd w_best = w, dqN_best = dqN;
  double s = 1, s_best = 0;
  FlaccoResult res;
  auto solve = [&](const Eigen::VectorXd& wv, const Eigen::VectorXd& qN, double sc, Eigen::MatrixXd& Jp) {
    Jp = reducedPinv(J, wv, tol);
    return Eigen::VectorXd(qN + Jp * (sc * x - J * qN));
  };
  Eigen::MatrixXd Jp;
  Eigen::VectorXd dq = solve(w, dqN, s, Jp);
  for (int it = 0; it <= n && !inside(dq, lo, hi); ++it) {
    const Eigen::VectorXd a = Jp * x, b = dq - s * a;
    int j = -1;
    const double ts = flaccoScale(a, b, lo, hi, j);
    if (ts > s_best) {
      s_best = ts;
      w_best = w;
      dqN_best = dqN;
    }
    ++res.iterations;
    w(j) = 0;
    dqN(j) = dq(j) > hi(j) ? hi(j) : lo(j);
    int rank = 0;
    reducedPinv(J, w, std::max(tol, keep), &rank);
    if (rank < m) {
      s = s_best;
      w = w_best;
      dqN = dqN_best;
      dq = solve(w, dqN, s, Jp);
      break;
    }
    dq = solve(w, dqN, s, Jp);
  }
  res.dq = dq;
  res.s = s;
  res.saturated.resize(n);
  for (int i = 0; i < n; ++i) res.saturated[i] = w(i) == 0;
  return res;
}

/// The largest s in [0, 1] any saturation set of at most n - m joints reaches with the task
/// met exactly (J_F of full row rank on the free joints F), by exhaustive search.
inline double bestScale(const Eigen::MatrixXd& J, const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi, double tol = 1e-10) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  double best = 0;
  // Each joint: 0 free, 1 at its lower bound, 2 at its upper bound.
  std::vector<int> code(n, 0);
  for (;;) {
    int k = 0;
    for (int c : code) k += c != 0;
    if (k <= n - m) {
      Eigen::VectorXd w = Eigen::VectorXd::Ones(n), qN = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i)
        if (code[i]) {
          w(i) = 0;
          qN(i) = code[i] == 1 ? lo(i) : hi(i);
        }
      int rank = 0;
      const Eigen::MatrixXd Jp = reducedPinv(J, w, tol, &rank);
      if (rank == m) {
        const Eigen::VectorXd a = Jp * x, b = qN - Jp * (J * qN);
        int j;
        best = std::max(best, flaccoScale(a, b, lo, hi, j));
      }
    }
    int i = 0;
    while (i < n && code[i] == 2) code[i++] = 0;
    if (i == n) break;
    ++code[i];
  }
  return best;
}

}  // namespace dal::testing
