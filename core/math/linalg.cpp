#include "core/math/linalg.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace dal {

namespace {
using SVD = Eigen::JacobiSVD<MatTN, Eigen::ColPivHouseholderQRPreconditioner>;

// Fast path for the wide, full-row-rank Jacobians of the control loop: Householder QR
// of J^T = Q R gives J^+ = Q [R^-T; 0], backward stable like the SVD (no squared condition
// number as with J J^T). It is taken only when 1 / |R^-1|_F > tol, which bounds the
// smallest singular value from below, so the SVD would have kept every singular value
// too; everything else (tall, rank-deficient, near tol) goes to the SVD.
bool wideQRPinv(const MatTN& J, double tol, MatNT& J_pinv) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  if (m > n) return false;
  MatNT A = J.transpose();  // n x m; Householder vectors below the diagonal, R above
  std::array<double, kMaxTaskRows> tau;
  for (int k = 0; k < m; ++k) {
    double tail = 0;
    for (int i = k + 1; i < n; ++i) tail += A(i, k) * A(i, k);
    const double c0 = A(k, k);
    if (tail == 0) {  // already triangular in this column
      tau[k] = 0;
      continue;
    }
    const double beta = -std::copysign(std::sqrt(c0 * c0 + tail), c0);
    tau[k] = (beta - c0) / beta;
    const double inv = 1.0 / (c0 - beta);
    for (int i = k + 1; i < n; ++i) A(i, k) *= inv;
    A(k, k) = beta;
    for (int j = k + 1; j < m; ++j) {
      double w = A(k, j);
      for (int i = k + 1; i < n; ++i) w += A(i, k) * A(i, j);
      w *= tau[k];
      A(k, j) -= w;
      for (int i = k + 1; i < n; ++i) A(i, j) -= w * A(i, k);
    }
  }
  // R^-1 (upper triangular), column by column.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows> Ri =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>::Zero(m, m);
  for (int i = 0; i < m; ++i)
    if (A(i, i) == 0) return false;
  double fro2 = 0;
  for (int c = 0; c < m; ++c) {
    for (int i = c; i >= 0; --i) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = i + 1; k <= c; ++k) v -= A(i, k) * Ri(k, c);
      Ri(i, c) = v / A(i, i);
      fro2 += Ri(i, c) * Ri(i, c);
    }
  }
  if (!(fro2 * tol * tol < 1.0)) return false;  // cannot certify sigma_min > tol
  // J^+ = H_0 ... H_{m-1} [R^-T; 0]
  J_pinv.setZero(n, m);
  J_pinv.topRows(m) = Ri.transpose();
  for (int k = m - 1; k >= 0; --k) {
    if (tau[k] == 0) continue;
    for (int j = 0; j < m; ++j) {
      double w = J_pinv(k, j);
      for (int i = k + 1; i < n; ++i) w += A(i, k) * J_pinv(i, j);
      w *= tau[k];
      J_pinv(k, j) -= w;
      for (int i = k + 1; i < n; ++i) J_pinv(i, j) -= w * A(i, k);
    }
  }
  return true;
}
}  // namespace

int pinv(const MatTN& J, double tol, MatNT& J_pinv) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  if (m == 0) {
    J_pinv.setZero(n, m);
    return 0;
  }
  if (wideQRPinv(J, tol, J_pinv)) return m;
  J_pinv.setZero(n, m);
  SVD svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& S = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < S.size(); ++i) {
    if (S(i) <= tol) break;
    J_pinv.noalias() += (svd.matrixV().col(i) / S(i)) * svd.matrixU().col(i).transpose();
    ++rank;
  }
  return rank;
}

int dls(const MatTN& J, double k, double tol, MatNT& J_dls) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  J_dls.setZero(n, m);
  if (m == 0) return 0;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows> A(m, m);
  A.noalias() = J * J.transpose();
  A.diagonal().array() += k * k;
  Eigen::LDLT<decltype(A)> ldlt(A);
  J_dls.noalias() = J.transpose() * ldlt.solve(
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>::Identity(m, m));
  MatNT scratch;  // the QR certificate of full row rank is far cheaper than an SVD
  if (wideQRPinv(J, tol, scratch)) return m;
  SVD svd(J);
  const auto& S = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < S.size(); ++i) rank += S(i) > tol ? 1 : 0;
  return rank;
}

int weightedPinv(const MatTN& J, const VecN& w, double tol, MatNT& J_pinv) {
  // Substitute dq = W^-1/2 y: minimise |y|^2 subject to (J W^-1/2) y = x.
  const VecN s = w.cwiseSqrt().cwiseInverse();
  MatTN Js = J * s.asDiagonal();
  MatNT Jsp;
  const int rank = pinv(Js, tol, Jsp);
  J_pinv.noalias() = s.asDiagonal() * Jsp;
  return rank;
}

void nullProjector(const MatTN& J, const MatNT& J_pinv, MatN& P) {
  const int n = static_cast<int>(J.cols());
  P.setIdentity(n, n);
  P.noalias() -= J_pinv * J;
}

int numericalRank(const MatN& M, double tol) {
  Eigen::JacobiSVD<MatN> svd(M);
  int r = 0;
  for (int i = 0; i < svd.singularValues().size(); ++i) r += svd.singularValues()(i) > tol;
  return r;
}

int projectorRank(const MatN& P) { return static_cast<int>(std::lround(P.trace())); }

void ellipse(const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof>& Jp,
             Vec3& axes, Mat3& directions, int dim) {
  // Pad unused dimensions with -1 so they sort below every real eigenvalue (>= 0).
  Mat3 A = -Mat3::Identity();
  A.topLeftCorner(dim, dim) = Jp.topRows(dim) * Jp.topRows(dim).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(A);
  axes.setZero();
  directions.setIdentity();
  for (int k = 0; k < dim; ++k) {  // Eigen sorts ascending; report descending
    axes(k) = std::sqrt(std::max(0.0, es.eigenvalues()(2 - k)));
    directions.col(k) = es.eigenvectors().col(2 - k);
  }
}

}  // namespace dal
