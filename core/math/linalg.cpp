#include "core/math/linalg.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <limits>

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

namespace {
// Dot product and update of short contiguous columns (n <= kMaxDof), four partial sums:
// at these sizes Eigen's dynamic-size kernels spend more on set-up than on the flops.
inline double dotN(const double* a, const double* b, int n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}
inline void axpyN(double* y, double a, const double* x, int n) {
  for (int i = 0; i < n; ++i) y[i] += a * x[i];
}
}  // namespace

void projectOut(const double* B, int ld, int cols, double* u, int n) {
  std::array<double, kMaxDof> r;
  for (int c = 0; c < cols; ++c) r[c] = dotN(B + c * ld, u, n);
  for (int c = 0; c < cols; ++c) axpyN(u, -r[c], B + c * ld, n);
}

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
  const bool whole = n == nJ;
  MatNT Qbuf;
  MatNT& A = whole ? Q : Qbuf;  // no zero rows to put back: Q is formed in place
  if (whole) A = J.transpose();
  else {
    A.resize(n, m);
    for (int r = 0; r < n; ++r) A.row(r) = J.col(idx[r]).transpose();
  }
  // Classical Gram-Schmidt with one reorthogonalisation (CGS2) on the rows of J: each row
  // loses its components along the earlier q's twice, which keeps Q orthonormal to
  // round-off as Householder does (for any J the certificate below accepts, kappa << 1/eps),
  // at half the flops of Householder plus forming Q, and with Q formed in place.
  R.setZero(m, m);
  std::array<double, kMaxTaskRows> r, dinv;
  for (int i = 0; i < m; ++i) {
    double* v = &A(0, i);
    for (int pass = 0; pass < 2; ++pass) {
      for (int p = 0; p < i; ++p) r[p] = dotN(&A(0, p), v, n);
      for (int p = 0; p < i; ++p) {
        axpyN(v, -r[p], &A(0, p), n);
        R(p, i) += r[p];
      }
    }
    const double norm = std::sqrt(dotN(v, v, n));
    if (!(norm > 0)) {  // dependent rows (or non-finite): no full row rank
      m = 0;
      return false;
    }
    R(i, i) = norm;
    const double inv = dinv[i] = 1.0 / norm;
    for (int k = 0; k < n; ++k) v[k] *= inv;
  }
  // |R^-1|_F^2, column by column of the upper-triangular inverse (R's diagonal is the
  // rows' norms, already inverted above).
  std::array<double, kMaxTaskRows> col;
  for (int c = 0; c < m; ++c)
    for (int i = c; i >= 0; --i) {
      double v = i == c ? 1.0 : 0.0;
      for (int k = i + 1; k <= c; ++k) v -= R(i, k) * col[k];
      col[i] = v * dinv[i];
      rinv_fro2 += col[i] * col[i];
    }
  if (!whole) {
    Q.setZero(nJ, m);
    for (int k = 0; k < n; ++k) Q.row(idx[k]) = Qbuf.row(k);
  }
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
  for (int j = 0; j < m; ++j) axpyN(y.data(), z[j], Q.data() + j * n, n);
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

double relativeRankTolerance(int m, int n, double sigma_max) {
  return std::max(m, n) * std::numeric_limits<double>::epsilon() * sigma_max;
}

void LevelInverse::compute(const MatTN& J, bool use_dls, double k, double tol, const PinvOptions& opt) {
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
  if (opt.reading == PinvReading::MoorePenrose) {
    moorePenrose(J);
    return;
  }
  const double sd = opt.sigma_damp, lm = opt.lambda_max;  // the filter (PinvOptions)
  if (qr.factor(J) && qr.certifies(tol)) {
    rank = m;
    basis = qr.Q;
    // |J^+|_F = |R^-1|_F >= 1 / sigma_min: the cheap test that rules damping out.
    double smin = sd;
    if (qr.rinv_fro2 * sd * sd > 1.0) {
      // |R^-1|_2 <= sqrt(|R^-1|_1 |R^-1|_inf): a second cheap test before the SVD of R.
      MatTT Ri = MatTT::Identity(m, m);
      qr.R.triangularView<Eigen::Upper>().solveInPlace(Ri);
      const double n1 = Ri.cwiseAbs().colwise().sum().maxCoeff(), ninf = Ri.cwiseAbs().rowwise().sum().maxCoeff();
      if (n1 * ninf * sd * sd > 1.0)
        smin = Eigen::JacobiSVD<MatTT>(qr.R).singularValues()(m - 1);  // sigma(J) = sigma(R)
    }
    if (smin >= sd) {
      exact = true;
      return;
    }
    // J = R^T Q^T: J^T (J J^T + lambda^2 I)^-1 = Q R (R^T R + lambda^2 I)^-1.
    const double q = smin / sd, lambda2 = lm * lm * (1.0 - q * q);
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
    const bool undamped = tall.qr.rinv_fro2 * sd * sd <= 1.0;
    tall.inverse(n, undamped ? 0.0 : lm * lm, J_inv);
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
  if (rank == 0 || fro2 * sd * sd <= 1.0 || smin >= sd) {
    for (int i = 0; i < rank; ++i) J_inv.noalias() += (svd.V.col(i) / S(i)) * svd.U.col(i).transpose();
    return;
  }
  const double q = smin / sd, lambda2 = lm * lm * (1.0 - q * q);
  for (int i = 0; i < svd.k; ++i)
    J_inv.noalias() += (svd.V.col(i) * (S(i) / (S(i) * S(i) + lambda2))) * svd.U.col(i).transpose();
  damped = true;
}

// The plain Moore-Penrose J^+ (3.10) at the relative tolerance max(m, n) eps sigma_max.
// |J|_F >= sigma_max, so a QR certificate at the tolerance of |J|_F certifies it at the
// tolerance of sigma_max too; otherwise the SVD gives sigma_max and the truncated J^+.
void LevelInverse::moorePenrose(const MatTN& J) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  const double tol_upper = relativeRankTolerance(m, n, J.norm());
  if (qr.factor(J) && qr.certifies(tol_upper)) {
    rank = m;
    basis = qr.Q;
    exact = true;
    return;
  }
  TallQR tall;
  if (tall.factor(J, tol_upper)) {
    rank = tall.c;
    tall.basis(n, basis);
    tall.inverse(n, 0.0, J_inv);
    return;
  }
  CompactSvd svd;
  svd.compute(J, true);
  const double tol = relativeRankTolerance(m, n, svd.k > 0 ? svd.S(0) : 0.0);
  rank = 0;
  while (rank < svd.k && svd.S(rank) > tol) ++rank;
  basis = svd.V.leftCols(rank);
  J_inv.setZero(n, m);
  for (int i = 0; i < rank; ++i) J_inv.noalias() += (svd.V.col(i) / svd.S(i)) * svd.U.col(i).transpose();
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
