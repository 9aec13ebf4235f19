#pragma once
// Saturation in the Null Space (Flacco, Siciliano, De Luca), thesis (3.21) and 3.2.4,
// extended to a stack of priority levels as in (6.16)-(6.19): joints that would exceed
// their velocity bounds are saturated one at a time (the most critical first), their
// excess is made up by the remaining joints through the null space of the reduced
// Jacobians (one W and one q_f for the whole stack), and when that no longer keeps a
// level's rank the level's velocity is scaled by the largest feasible s in [0, 1].
//
// One solver serves the single task of (3.22)-(3.24) (snsVelocity) and the controller's
// hierarchy (snsStack): the controller only supplies how its levels compose a command.
#include <array>

#include "core/model/types.h"

namespace dal {

constexpr int kMaxLevels = 8;

/// The whole command of a stack for one saturation set (joints in `free` move, the others
/// run at dq_N): it is affine in every level's scale, dq = c + sum_k s_k a_k.
/// c = dq_N + sum_k c_k, where c_k is level k's share of the saturated joints (the part of
/// v_k = (J_k W)^+ (s_k x_k - J_k dq_N) that s_k does not scale, as it reaches dq through
/// the projectors above k). c_upto[k] = dq_N + c_0 + ... + c_k is what the levels up to k
/// command at s = 0, so scaling level k reads only levels up to k: a lower level's share
/// never lowers a higher level's scale (the lexicographic order of Flacco's multi-task SNS).
/// In the strict form a lower level also corrects the columns of the levels above it (its
/// -J_k dq_k-1 term), so the levels up to k alone have columns of their own: with `nested`,
/// upto(k, j) (j <= k) is level j's column as the levels up to k compose it; without,
/// a_upto is unused and a[j] serves (the successive form never changes a higher column).
struct SnsTerms {
  /// The columns upto(k, j), j <= k, packed row by row of the triangle: one matrix rather
  /// than 64 vectors, whose size fields alone made two SnsTerms per SNS call touch 128
  /// cache lines (a tenth of a 6x7 solve).
  using Triangle = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxLevels*(kMaxLevels + 1) / 2>;
  static int packed(int k, int j) { return k * (k + 1) / 2 + j; }

  VecN c;
  std::array<VecN, kMaxLevels> c_upto;
  std::array<VecN, kMaxLevels> a;
  Triangle a_upto;
  bool nested = false;
  std::array<int, kMaxLevels> rank{};  ///< rank of each task level's reduced Jacobian

  auto upto(int k, int j) { return a_upto.col(packed(k, j)); }
  auto upto(int k, int j) const { return a_upto.col(packed(k, j)); }
};

/// A stack of priority levels as the SNS sees it (level 0 = highest priority).
class SnsStack {
 public:
  virtual ~SnsStack() = default;
  virtual int levels() const = 0;
  /// True for a level with task rows (joints are saturated to keep it exact); false for a
  /// joint-space velocity (objectives, repulsive joint-limit velocity), which is only scaled.
  virtual bool hasTask(int k) const = 0;
  /// The terms for this saturation set. A task level whose rank is kept must meet its
  /// scaled task exactly for every s, and no level may move a joint outside `free`.
  /// With `base`, the stack may stop as soon as a task level l <= upto has rank[l] < base[l]
  /// (the SNS then restores the best set without reading t): it returns false, t unfinished.
  virtual bool terms(const std::array<bool, kMaxDof>& free, const VecN& dqN, SnsTerms& t, int upto,
                     const std::array<int, kMaxLevels>* base) = 0;
  /// The SNS remembers the set of the last complete terms() call as the best so far (keep)
  /// and returns to it (recall) instead of computing its terms again: a stack that holds
  /// factorisations of the set (for its report) keeps them too, e.g. in a second buffer.
  virtual void keep() {}
  virtual void recall() {}
};

/// Every intermediate solution of one SNS run, for teaching: entry i is the whole command
/// (all levels) while level `level[i]` was being saturated, then the joint saturated next
/// (-1: none; the level was done, or this is its scaled solution). For one task this is
/// the sequence (3.22), (3.23), (3.24) of section 3.2.4. Fixed size, no heap.
struct SnsTrace {
  static constexpr int kMax = kMaxDof + 2 * kMaxLevels + 1;
  int count = 0;
  bool truncated = false;                   ///< more iterations than kMax (not recorded)
  std::array<VecN, kMax> dq;                ///< whole command of iteration i, rad/s
  std::array<int, kMax> level{};            ///< level being saturated
  std::array<int, kMax> saturated_joint{};  ///< joint saturated after solution i (-1: none)
  std::array<double, kMax> s{};             ///< that level's scale in solution i
};

struct SnsResult {
  double s = 1;          ///< smallest scale over the levels (the task's, for one task)
  std::array<double, kMaxLevels> s_level{};  ///< scale of each level
  std::array<bool, kMaxLevels> infeasible{};  ///< even s_k = 0 left a joint out of bounds
  int iterations = 0;    ///< number of saturation steps taken
  int saturated = 0;     ///< joints left at a bound
  bool feasible = true;  ///< false if some level was infeasible (bounds cannot hold it)
  int kept = kMaxLevels;  ///< levels composed: an infeasible level and those below it are left out
};

/// Multi-level SNS. Level by level, from the highest: the whole command (lower levels at
/// their tentative scale 1) is checked; within the bounds, the search ends. Otherwise, if
/// the command of the levels up to k is within bounds, the excess comes from lower levels
/// and the next level is taken. Else the joint that limits s_k most is saturated (it stays
/// saturated for every lower level; Flacco's rule picks it and its bound) and the stack
/// re-composed; when that would cost a task level up to k its rank, the best saturation set
/// seen is restored and s_k set to the largest value that keeps levels up to k within
/// bounds. Scaling level k reads only the levels up to k (SnsTerms::c_upto), so the scales
/// are lexicographic: s_1 is what level 1 alone reaches, s_2 the most given level 1, and so
/// on. A level that not even s_k = 0 keeps within bounds is infeasible: it and the levels
/// below it are left out (SnsResult::kept), the levels above keep their scales exactly. On
/// return `free` / `dqN` hold the saturation set, `t` its terms (the stack's last terms()
/// call is for this set) and dq the command. No heap.
SnsResult snsStack(SnsStack& stack, const VecN& lower, const VecN& upper,
                   std::array<bool, kMaxDof>& free, VecN& dqN, SnsTerms& t, VecN& dq,
                   SnsTrace* trace = nullptr);

/// Solves J dq = s xdot with lower <= dq <= upper, maximising s, minimum-norm among the
/// free joints (3.21): snsStack on a one-level stack. saturated[i] is set for joints left
/// at a bound. No heap allocation.
SnsResult snsVelocity(const MatTN& J, const VecT& xdot, const VecN& lower, const VecN& upper,
                      double rank_tol, VecN& dq, std::array<bool, kMaxDof>* saturated = nullptr,
                      SnsTrace* trace = nullptr);

/// Largest s in [0, 1] with lower <= b + s a <= upper over the joints in `free`, and the
/// joint that limits it most (-1 if none): Flacco's getTaskScalingFactor. A joint out of its
/// bounds at s = 0 is fine while a_i != 0 (scaling can bring it inside: its interval
/// [S_min,i, S_max,i] says how far); the set is refused (-1) only when such a joint has
/// a_i = 0, or when s_min > s_max, s_max < 0 or s_min > 1.
double taskScalingFactor(const VecN& a, const VecN& b, const VecN& lower, const VecN& upper,
                         const std::array<bool, kMaxDof>& free, int& critical_joint);

}  // namespace dal
