#pragma once
// Generalised inverses and null-space projectors (thesis chapter 3).
// All functions take bounded-size types and do not allocate.
#include <Eigen/SVD>

#include "core/model/types.h"

namespace dal {

/// m x m matrices of one task level (triangular factors, Gram matrices).
using MatTT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;

/// Thin Householder QR of the transpose of a wide task Jacobian: J^T = Q R, Q n x m with
/// orthonormal columns (a basis of J's row space), R m x m upper triangular. This is the
/// one orthogonal kernel of the control step: J^+ b = Q R^-T b without forming J J^T (whose
/// condition number is the square of J's), and the projector onto null(J) is I - Q Q^T.
/// Zero columns of J (saturated joints) give zero rows of Q, so W J^T factors as it stands.
struct ThinQR {
  MatNT Q;
  MatTT R;
  int m = 0;
  double rinv_fro2 = 0;  ///< |R^-1|_F^2 = |J^+|_F^2; 1/|R^-1|_F is a lower bound on sigma_min
  /// Factors J^T; false when J is tall, empty, or R has an exact zero on its diagonal.
  bool factor(const MatTN& J);
  /// True when sigma_min(J) > tol is certified: the SVD would then keep every singular
  /// value, so the QR solution equals the truncated-SVD pseudo-inverse (3.10).
  bool certifies(double tol) const { return m > 0 && rinv_fro2 * tol * tol < 1.0; }
  /// y = J^+ b = Q R^-T b (b of size m).
  void solve(const VecT& b, VecN& y) const;
};

/// u -= B (B^T u) for the first `cols` orthonormal columns of B (n rows, column-major with
/// leading dimension ld): the projection onto their orthogonal complement, in place. Plain
/// loops: at these sizes Eigen's dynamic-size kernels spend more on set-up than on flops.
void projectOut(const double* B, int ld, int cols, double* u, int n);
template <class M>
void projectOut(const M& B, int cols, double* u) {
  projectOut(B.data(), static_cast<int>(B.rows()), cols, u, static_cast<int>(B.rows()));
}

/// Orthonormal basis (columns of B, n x rank) of the row space of J, singular values <= tol
/// dropped: from the QR when it certifies full row rank, else from the SVD. Returns rank.
int rowSpaceBasis(const MatTN& J, double tol, MatNT& B);

/// Rank of J at tolerance tol (singular values > tol), by the QR certificate when it holds
/// (almost always in the control loop), else the SVD.
int taskRank(const MatTN& J, double tol);

/// Which reading of "the pseudo-inverse" a task level uses when the solver is not DLS.
/// Filtered (the default): J^+ (3.10) damped below sigma_min = sigma_damp,
///   J^# = J^T (J J^T + lambda^2 I)^-1,  lambda^2 = (1 - (sigma_min / sigma_damp)^2) lambda_max^2,
/// with singular values <= the absolute tolerance `tol` treated as zero. |J^#| then stays at
/// most 1 / sigma_damp instead of growing as 1 / sigma_min (when lambda_max >= sigma_damp, as
/// by default: sigma_i^2 + lambda^2 >= sigma_damp^2 >= sigma_i sigma_damp below the threshold).
/// MoorePenrose: the plain J^+ of (3.10) with the relative rank tolerance numerical libraries
/// use (numpy's matrix_rank, Eigen's CompleteOrthogonalDecomposition): singular values
/// <= max(m, n) eps sigma_max are zero, nothing is damped, and |J^+| = 1 / sigma_min grows
/// without bound near a singularity.
enum class PinvReading { Filtered, MoorePenrose };
constexpr double kSigmaDamp = 0.04;  // m (or rad) per rad: default filter threshold
constexpr double kLambdaMax = 0.05;  // default maximum damping
struct PinvOptions {
  PinvReading reading = PinvReading::Filtered;
  double sigma_damp = kSigmaDamp;  ///< Filtered: damping acts below this sigma_min
  double lambda_max = kLambdaMax;  ///< Filtered: the damping reached at sigma_min = 0
};

/// The relative rank tolerance of PinvReading::MoorePenrose for an m x n matrix whose
/// largest singular value is sigma_max: max(m, n) eps sigma_max.
double relativeRankTolerance(int m, int n, double sigma_max);

/// Generalised inverse of one task level, as the controller uses it (3.10, 3.11), with the
/// orthonormal basis of J's row space that its projector needs, all from one
/// factorisation. With `dls` the damped least-squares inverse with damping k, ranks at
/// `tol`. Otherwise the pseudo-inverse in the reading `opt` names (PinvOptions). The thin
/// QR serves whenever it certifies full row rank (sigma_min from the m x m R when the cheap
/// |R^-1|_F test cannot rule damping out); one SVD serves the rest.
struct LevelInverse {
  ThinQR qr;
  bool exact = false;   ///< J^+ = Q R^-T, undamped: the level is met to round-off
  bool damped = false;  ///< damping acted (always with dls)
  int rank = 0;         ///< rank(J) at tol (Moore-Penrose: at the relative tolerance)
  MatNT J_inv;          ///< the inverse when !exact
  MatNT basis;          ///< orthonormal basis of J's row space at tol (n x rank)
  void compute(const MatTN& J, bool dls, double k, double tol, const PinvOptions& opt = {});
  /// y = J^# b.
  void solve(const VecT& b, VecN& y) const;

 private:
  void moorePenrose(const MatTN& J);
};

/// Moore-Penrose pseudo-inverse J^+ (3.10) via SVD; singular values <= tol are treated as
/// zero, so J^+ stays bounded at singularities. Returns rank(J).
int pinv(const MatTN& J, double tol, MatNT& J_pinv);

/// Damped least-squares inverse J^# = J^T (J J^T + k^2 I)^-1 (3.11). Returns the numerical
/// rank of J (tol), for the report; the inverse itself exists for any k > 0.
int dls(const MatTN& J, double k, double tol, MatNT& J_dls);

/// Weighted pseudo-inverse minimising 1/2 dq^T W dq subject to J dq = x, W = diag(w) > 0:
/// J_W^+ = W^-1 J^T (J W^-1 J^T)^+ . (The thesis's (3.6)-(3.8) print J W J^T; the
/// Lagrange derivation of (3.4) gives W^-1, which is what this computes.)
int weightedPinv(const MatTN& J, const VecN& w, double tol, MatNT& J_pinv);

/// Orthogonal projector onto the null space of J: P = I - J^+ J (3.14).
void nullProjector(const MatTN& J, const MatNT& J_pinv, MatN& P);

/// Numerical rank: number of singular values > tol.
int numericalRank(const MatN& M, double tol);

/// Rank of a square matrix by column-pivoted Householder QR (rank-revealing), pivots
/// <= tol counted as zero: cheaper than the SVD of numericalRank, for the report.
int pivotedQRRank(const MatN& M, double tol);

/// Rank of an orthogonal projector (trace, rounded); exact for P^2 = P = P^T.
int projectorRank(const MatN& P);

/// Velocity (manipulability) ellipse/ellipsoid of J J^T: semi-axes (sqrt of eigenvalues,
/// descending) and their directions as columns.
void ellipse(const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxDof>& Jp,
             Vec3& axes, Mat3& directions, int dim);

/// True when every entry is finite.
template <class M>
bool allFinite(const M& m) {
  return m.allFinite();
}

}  // namespace dal
