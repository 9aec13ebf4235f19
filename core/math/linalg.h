#pragma once
// Generalised inverses and null-space projectors (thesis chapter 3).
// All functions take bounded-size types and do not allocate.
#include <Eigen/SVD>

#include "core/model/types.h"

namespace dal {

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
