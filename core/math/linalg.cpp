#include "core/math/linalg.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace dal {

namespace {
using SVD = Eigen::JacobiSVD<MatTN, Eigen::ColPivHouseholderQRPreconditioner>;
}

int pinv(const MatTN& J, double tol, MatNT& J_pinv) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  J_pinv.setZero(n, m);
  if (m == 0) return 0;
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
