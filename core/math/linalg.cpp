#include "core/math/linalg.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace dal {

namespace {
using SVD = Eigen::JacobiSVD<MatTN, Eigen::ColPivHouseholderQRPreconditioner>;

// The SVD of J without its zero columns (saturated joints, the other arm's joints): the
// same singular values and U, V's rows of the dropped columns zero, at a fraction of the
// cost on the SNS's reduced Jacobians. k = min(m, nonzero columns) values, descending.
struct CompactSvd {
  int k = 0;
  VecT S;
  MatTT U;  // m x k
  MatNT V;  // n x k
  void compute(const MatTN& J, bool uv) {
    const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
    std::array<int, kMaxDof> idx;
    int c = 0;
    for (int i = 0; i < n; ++i)
      if (!J.col(i).isZero(0)) idx[c++] = i;
    k = std::min(m, c);
    V.setZero(n, k);
    if (k == 0) {
      S.resize(0);
      U.setZero(m, 0);
      return;
    }
    MatTN Jc(m, c);
    for (int j = 0; j < c; ++j) Jc.col(j) = J.col(idx[j]);
    SVD svd(Jc, uv ? Eigen::ComputeFullU | Eigen::ComputeFullV : 0);
    S = svd.singularValues().head(k);
    if (!uv) return;
    U = svd.matrixU().leftCols(k);
    for (int j = 0; j < c; ++j) V.row(idx[j]) = svd.matrixV().row(j).head(k);
  }
};

// A J with fewer nonzero columns c than rows (a level that lost row rank to saturation):
// the thin QR of those columns, Jc = Q R (m x c), certifies sigma_min > tol like ThinQR.
// Then rank(J) = c, the row space is spanned by the unit vectors of those joints and
// J^+ = R^-1 Q^T on their rows: the truncated-SVD answer (3.10) without the SVD.
struct TallQR {
  ThinQR qr;
  std::array<int, kMaxDof> idx;
  int c = 0;
  bool factor(const MatTN& J, double tol) {
    const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
    c = 0;
    for (int i = 0; i < n; ++i)
      if (!J.col(i).isZero(0)) idx[c++] = i;
    if (c == 0 || c >= m) return false;
    MatTN JcT(c, m);  // ThinQR factors the transpose of what it is given
    for (int j = 0; j < c; ++j) JcT.row(j) = J.col(idx[j]).transpose();
    return qr.factor(JcT) && qr.certifies(tol);
  }
  void basis(int n, MatNT& B) const {
    B.setZero(n, c);
    for (int j = 0; j < c; ++j) B(idx[j], j) = 1;
  }
  /// J^+ (n x m), or with lambda2 > 0 the damped (J^T J + lambda^2 I)^-1 J^T (3.11).
  void inverse(int n, double lambda2, MatNT& J_inv) const {
    const int m = static_cast<int>(qr.Q.rows());
    MatTT X;  // c x m
    if (lambda2 > 0) {
      // Jc = Q R: (R^T R + lambda^2 I)^-1 R^T Q^T.
      MatTT G(c, c);
      G.noalias() = qr.R.transpose() * qr.R;
      G.diagonal().array() += lambda2;
      MatTT Rt = qr.R.transpose();
      Eigen::LLT<MatTT>(G).solveInPlace(Rt);
      X.noalias() = Rt * qr.Q.transpose();
    } else {
      X = qr.Q.transpose();
      qr.R.triangularView<Eigen::Upper>().solveInPlace(X);
    }
    J_inv.setZero(n, m);
    for (int j = 0; j < c; ++j) J_inv.row(idx[j]) = X.row(j);
  }
};
}  // namespace

bool ThinQR::factor(const MatTN& J) {
  m = static_cast<int>(J.rows());
  const int nJ = static_cast<int>(J.cols());
  rinv_fro2 = 0;
  // Zero columns of J (saturated joints, the other arm's joints) give zero rows of Q: only
  // the n nonzero ones are factored, then Q's rows are put back in place.
  std::array<int, kMaxDof> idx;
  int n = 0;
  for (int i = 0; i < nJ; ++i)
    if (!J.col(i).isZero(0)) idx[n++] = i;
  if (m == 0 || m > n) {  // fewer nonzero columns than rows: not of full row rank
    m = 0;
    return false;
  }
  MatNT A(n, m);  // J^T without its zero rows: Householder vectors below the diagonal, R above
  for (int r = 0; r < n; ++r) A.row(r) = J.col(idx[r]).transpose();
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
  R.setZero(m, m);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i <= j; ++i) R(i, j) = A(i, j);
  for (int i = 0; i < m; ++i)
    if (R(i, i) == 0) {
      m = 0;
      return false;
    }
  // |R^-1|_F^2, column by column of the upper-triangular inverse.
  std::array<double, kMaxTaskRows> col;
  for (int c = 0; c < m; ++c)
    for (int i = c; i >= 0; --i) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = i + 1; k <= c; ++k) v -= R(i, k) * col[k];
      col[i] = v / R(i, i);
      rinv_fro2 += col[i] * col[i];
    }
  // Q = H_0 ... H_{m-1} [I; 0], accumulated backwards: H_k touches rows k.. and only the
  // columns j >= k are nonzero there at that point.
  MatNT Qc = MatNT::Zero(n, m);
  for (int i = 0; i < m; ++i) Qc(i, i) = 1;
  for (int k = m - 1; k >= 0; --k) {
    if (tau[k] == 0) continue;
    for (int j = k; j < m; ++j) {
      double w = Qc(k, j);
      for (int i = k + 1; i < n; ++i) w += A(i, k) * Qc(i, j);
      w *= tau[k];
      Qc(k, j) -= w;
      for (int i = k + 1; i < n; ++i) Qc(i, j) -= w * A(i, k);
    }
  }
  Q.setZero(nJ, m);
  for (int r = 0; r < n; ++r) Q.row(idx[r]) = Qc.row(r);
  return true;
}

void ThinQR::solve(const VecT& b, VecN& y) const {
  std::array<double, kMaxTaskRows> z;  // R^T z = b, forward substitution
  for (int i = 0; i < m; ++i) {
    double v = b(i);
    for (int k = 0; k < i; ++k) v -= R(k, i) * z[k];
    z[i] = v / R(i, i);
  }
  const int n = static_cast<int>(Q.rows());
  y.setZero(n);
  for (int j = 0; j < m; ++j) y += z[j] * Q.col(j);
}

int rowSpaceBasis(const MatTN& J, double tol, MatNT& B) {
  const int n = static_cast<int>(J.cols());
  ThinQR qr;
  if (qr.factor(J) && qr.certifies(tol)) {
    B = qr.Q;
    return qr.m;
  }
  B.resize(n, 0);
  if (J.rows() == 0) return 0;
  TallQR tall;
  if (tall.factor(J, tol)) {
    tall.basis(n, B);
    return tall.c;
  }
  CompactSvd svd;
  svd.compute(J, true);
  int r = 0;
  while (r < svd.k && svd.S(r) > tol) ++r;
  B = svd.V.leftCols(r);
  return r;
}

int taskRank(const MatTN& J, double tol) {
  if (J.rows() == 0) return 0;
  ThinQR qr;
  if (qr.factor(J) && qr.certifies(tol)) return qr.m;
  TallQR tall;
  if (tall.factor(J, tol)) return tall.c;
  CompactSvd svd;
  svd.compute(J, false);
  int r = 0;
  for (int i = 0; i < svd.k; ++i) r += svd.S(i) > tol;
  return r;
}

void LevelInverse::compute(const MatTN& J, bool use_dls, double k, double tol) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  exact = damped = false;
  if (use_dls) {
    damped = true;
    rank = rowSpaceBasis(J, tol, basis);
    dls(J, k, tol, J_inv);
    return;
  }
  if (m == 0) {
    rank = 0;
    J_inv.setZero(n, 0);
    basis.resize(n, 0);
    return;
  }
  if (qr.factor(J) && qr.certifies(tol)) {
    rank = m;
    basis = qr.Q;
    // |J^+|_F = |R^-1|_F >= 1 / sigma_min: the cheap test that rules damping out.
    double smin = kSigmaDamp;
    if (qr.rinv_fro2 * kSigmaDamp * kSigmaDamp > 1.0)
      smin = Eigen::JacobiSVD<MatTT>(qr.R).singularValues()(m - 1);  // sigma(J) = sigma(R)
    if (smin >= kSigmaDamp) {
      exact = true;
      return;
    }
    // J = R^T Q^T: J^T (J J^T + lambda^2 I)^-1 = Q R (R^T R + lambda^2 I)^-1.
    const double q = smin / kSigmaDamp, lambda2 = kLambdaMax * kLambdaMax * (1.0 - q * q);
    MatTT G(m, m);
    G.noalias() = qr.R.transpose() * qr.R;
    G.diagonal().array() += lambda2;
    MatTT Xt = qr.R.transpose();
    Eigen::LLT<MatTT>(G).solveInPlace(Xt);  // Xt = G^-1 R^T
    J_inv.noalias() = qr.Q * Xt.transpose();
    damped = true;
    return;
  }
  // Fewer nonzero columns than rows, independent: rank c, and sigma_min counts as 0 below
  // (the dropped singular values), so damping acts unless |J^+|_F rules it out.
  TallQR tall;
  if (tall.factor(J, tol)) {
    rank = tall.c;
    tall.basis(n, basis);
    const bool undamped = tall.qr.rinv_fro2 * kSigmaDamp * kSigmaDamp <= 1.0;
    tall.inverse(n, undamped ? 0.0 : kLambdaMax * kLambdaMax, J_inv);
    damped = !undamped;
    return;
  }
  // Rank-deficient or not certified: one SVD gives the rank, the truncated pseudo-inverse,
  // the basis and sigma_min; the damped inverse V diag(sigma / (sigma^2 + lambda^2)) U^T
  // is the DLS inverse (3.11) written in the same factors.
  CompactSvd svd;
  svd.compute(J, true);
  const VecT& S = svd.S;
  rank = 0;
  while (rank < svd.k && S(rank) > tol) ++rank;
  basis = svd.V.leftCols(rank);
  J_inv.setZero(n, m);
  double fro2 = 0;
  for (int i = 0; i < rank; ++i) fro2 += 1.0 / (S(i) * S(i));
  // Fewer nonzero columns than min(m, n): the dropped singular values are zero.
  const double smin = svd.k < std::min(m, n) ? 0.0 : S(svd.k - 1);
  if (rank == 0 || fro2 * kSigmaDamp * kSigmaDamp <= 1.0 || smin >= kSigmaDamp) {
    for (int i = 0; i < rank; ++i) J_inv.noalias() += (svd.V.col(i) / S(i)) * svd.U.col(i).transpose();
    return;
  }
  const double q = smin / kSigmaDamp, lambda2 = kLambdaMax * kLambdaMax * (1.0 - q * q);
  for (int i = 0; i < svd.k; ++i)
    J_inv.noalias() += (svd.V.col(i) * (S(i) / (S(i) * S(i) + lambda2))) * svd.U.col(i).transpose();
  damped = true;
}

void LevelInverse::solve(const VecT& b, VecN& y) const {
  if (exact) qr.solve(b, y);
  else y.noalias() = J_inv * b;
}

int pinv(const MatTN& J, double tol, MatNT& J_pinv) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  if (m == 0) {
    J_pinv.setZero(n, m);
    return 0;
  }
  // Wide and certified full row rank: J^+ = Q R^-T, backward stable like the SVD.
  ThinQR qr;
  if (qr.factor(J) && qr.certifies(tol)) {
    MatTT Ri = MatTT::Identity(m, m);
    qr.R.triangularView<Eigen::Upper>().solveInPlace(Ri);
    J_pinv.noalias() = qr.Q * Ri.transpose();
    return m;
  }
  TallQR tall;
  if (tall.factor(J, tol)) {
    tall.inverse(n, 0.0, J_pinv);
    return tall.c;
  }
  J_pinv.setZero(n, m);
  CompactSvd svd;
  svd.compute(J, true);
  int rank = 0;
  for (int i = 0; i < svd.k; ++i) {
    if (svd.S(i) <= tol) break;
    J_pinv.noalias() += (svd.V.col(i) / svd.S(i)) * svd.U.col(i).transpose();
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
  return taskRank(J, tol);  // the QR certificate of full row rank is far cheaper than an SVD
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

int pivotedQRRank(const MatN& M, double tol) {
  Eigen::ColPivHouseholderQR<MatN> qr(M);
  const auto& R = qr.matrixQR();
  int r = 0;
  for (int i = 0; i < std::min(R.rows(), R.cols()); ++i) r += std::abs(R(i, i)) > tol;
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
