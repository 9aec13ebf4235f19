#pragma once
// Checked claims (issue 22 point 5): a number a lesson or a scene note quotes about a run,
// written with the metric that measures it, so the scene's test can check it and the next
// change to the controller cannot leave a lesson saying what the run no longer does.
//
//   {{raised_steps = 5171}}                      this scene's run
//   {{c2.max_path_error = 1.24e-6}}              the run of the scene's comparison 2
//   {{joint_limits_case_III:raised_steps = 0}}   another preset's run (shared lessons)
//   {{final_r_A1 = 0.407 ~ 0.002}}               an explicit tolerance (absolute, or "5%")
//   {{c1.min_q_B1 > -0.59}}                      a bound ("stays above"): <, <=, >, >=
//   {{path_error@0.5 = 1.0e-5}}                  a measure of the run's samples (core/sim/
//   {{part_t(joint_positions, c2, 1e-3) = 25.7}}   measure.h): an instant, an extreme, when
//                                                  two runs part
//   {{fault_r_B2 - c4.fault_r_B2 = 0.011}}       the difference (or with '/' the ratio) of
//                                                  two terms, each of its own run
//
// Shown as the number as written ("5171"); without an explicit tolerance the number holds
// to the digits it is written with (half a unit of its last digit: 5171 is 5170.5-5171.5,
// 1.24e-6 is 1.235e-6-1.245e-6). Metric names are those of Simulation::metrics().
#include <functional>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "core/sim/measure.h"

namespace dal {

struct Claim {
  std::string scene;     ///< another preset's name, or "" for the text's own scene
  int comparison = 0;    ///< 1-based comparison of that scene, 0 = the scene itself
  std::string metric;    ///< a metric of Simulation::metrics(), or a measure (parseMeasure)
  /// A claim about two terms: '-' their difference, '/' their ratio, the second being
  /// other_metric of comparison other_comparison (0 = the scene); 0 for one term.
  char combine = 0;
  int other_comparison = 0;
  std::string other_metric;
  std::string shown;     ///< the number as written
  double value = 0;
  double tolerance = 0;  ///< absolute (an equality claim)
  std::string op = "=";  ///< "=", "<", "<=", ">", ">="
  std::string text;      ///< the whole {{...}} as written (for messages)
  bool holds(double measured) const;
};

/// One claim's body ("metric op number [~ tol]", the text between {{ and }}) read as findClaims
/// reads it; a malformed one throws dal::Error "<context>: <why>". Exercise goals (core/sim/
/// exercise.h) read their comparisons with it.
Claim parseClaim(const std::string& body, const std::string& context);
/// Where the comparison operator of `body` starts (its first '=', '<' or '>' outside
/// brackets) and its length (1 or 2, for <= and >=); npos when it has none.
std::pair<size_t, size_t> claimOperator(const std::string& body);

/// A finished run a claim is checked against: its scene, samples and metrics.
struct ClaimRun {
  const Scene* scene = nullptr;
  const std::vector<Sample>* samples = nullptr;
  const Metrics* metrics = nullptr;
};

/// The runs of the claim's scene it reads (comparison numbers, 0 = the scene), without
/// repeats: its terms' and those its measures compare with.
std::vector<int> claimRuns(const Claim& c);
/// Whether the claim reads a run's samples (a measure), not only its metrics.
bool claimReadsSamples(const Claim& c);
/// The number the claim is about, from the runs of its scene (`run(k)`: comparison k, 0
/// the scene). Throws dal::Error saying why when the run has none (no such metric, a
/// measure that does not apply).
double claimValue(const Claim& c, const std::function<ClaimRun(int)>& run);

/// Every claim of `text`, in order. Throws dal::Error naming `where` and the claim for a
/// malformed one (no '=', no number, a bad tolerance).
std::vector<Claim> findClaims(const std::string& text, const std::string& where);
/// `text` with each claim replaced by its number as written (what a reader sees).
std::string showClaims(const std::string& text);

}  // namespace dal
