#pragma once
// Saturation in the Null Space (Flacco, Siciliano, De Luca), thesis (3.21) and 3.2.4:
// joints that would exceed their velocity bounds are saturated one at a time (the most
// critical first) and their excess is made up by the remaining joints through the null
// space of the reduced Jacobian J W; when that is no longer possible the task velocity
// is scaled by the largest feasible s in [0, 1].
#include <array>

#include "core/model/types.h"

namespace dal {

struct SnsResult {
  double s = 1;          ///< task scaling factor
  int iterations = 0;    ///< number of saturation steps taken
  int saturated = 0;     ///< joints left at a bound
  bool feasible = true;  ///< false if even s = 0 violates a bound (bounds not containing 0)
};

/// Optional record of each intermediate solution, for teaching (3.22)-(3.24).
struct SnsTrace {
  static constexpr int kMax = kMaxDof + 1;
  int count = 0;
  std::array<VecN, kMax> dq;
  std::array<int, kMax> saturated_joint{};  ///< joint saturated after solution i (-1: none)
};

/// Solves J dq = s xdot with lower <= dq <= upper, maximising s, minimum-norm among the
/// free joints. saturated[i] is set for joints left at a bound. No heap allocation.
SnsResult snsVelocity(const MatTN& J, const VecT& xdot, const VecN& lower, const VecN& upper,
                      double rank_tol, VecN& dq, std::array<bool, kMaxDof>* saturated = nullptr,
                      SnsTrace* trace = nullptr);

/// Largest s in [0, 1] with lower <= b + s a <= upper over the joints in `free`, and the
/// joint that limits it most (-1 if none). Returns -1 for s when no s in [0,1] is feasible.
double taskScalingFactor(const VecN& a, const VecN& b, const VecN& lower, const VecN& upper,
                         const std::array<bool, kMaxDof>& free, int& critical_joint);

}  // namespace dal
