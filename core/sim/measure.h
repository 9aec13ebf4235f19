#pragma once
// Measures of recorded runs (issue 22 point 5): what a checked claim (core/io/claims.h)
// quotes about a run that no per-run metric holds, read from the run's samples: a series
// of the quantity catalogue (core/sim/quantity.h) at an instant, its extreme over a window
// and when it is reached, the first or last instant a condition on it holds, and how far
// the run is from another run of the same scene (a comparison) and from when on.
//
//   path_error@0.5                      the series at the sample nearest t = 0.5 s (@T: t = T)
//   max(end_effector.x)                 its largest value over the run; max_t(...) the first
//   max(joint_positions.A2, 50, T)      instant it is reached; A, B: over t in [A, B] only
//   min(...), min_t(...)                the same for the smallest value
//   first_t(scale < 1)                  first instant the condition holds (<, <=, >, >=),
//   last_t(activation.A5 > 0, A, B)     last instant; optionally within [A, B]
//   gap(joint_positions, c2)            largest |x - x'| over the window's samples and the
//   gap(joint_positions, c2, T, T)      series, x' the other run at the same instant
//   gap_t(joint_positions, c2)          the instant of that largest difference
//   part_t(joint_positions, c2, 1e-3)   first instant the two runs differ by more than 1e-3
//
// SERIES is written as exercise goals write it (QUANTITY.SERIES: joint_positions.A2,
// relative_error.position) or as a bare QUANTITY for all its lines but the dashed references
// (an instant's value needs one line). cN is comparison N of the scene, c0 the scene
// itself. Times are seconds or T (the scene's duration); an instant is the nearest sample.
//
// A new kind is one entry of measureKinds(): its name, the shape of its arguments, what it
// is, and its evaluator.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/sim/simulation.h"

namespace dal {

/// A finished run as a measure reads it: the scene it ran and its samples (t = 0 .. T).
struct RecordedRun {
  const Scene* scene = nullptr;
  const std::vector<Sample>* samples = nullptr;
};

/// One written measure, its arguments read.
struct MeasureCall {
  std::string kind;         ///< the entry of measureKinds(): "at", "max", "part_t", ...
  std::string series;       ///< SERIES as written
  std::string op;           ///< a condition's comparison: "<", "<=", ">", ">="
  double value = 0;         ///< a condition's number
  int other = -1;           ///< the other run: comparison number, 0 = the scene (-1: none)
  double tolerance = 0;     ///< part_t's
  bool windowed = false;    ///< from, to given (an instant: from == to)
  double from = 0, to = 0;  ///< seconds, unless *_T
  bool from_T = false, to_T = false;
  std::string text;         ///< as written
};

/// How a kind's arguments are written.
enum class MeasureArgs {
  Instant,    ///< (SERIES, t), or SERIES@t
  Window,     ///< (SERIES[, A, B])
  Condition,  ///< (SERIES op v[, A, B])
  Other,      ///< (SERIES, cN[, A, B])
  Parting,    ///< (SERIES, cN, tolerance)
};

struct MeasureKind {
  std::string name;
  MeasureArgs args;
  std::string meaning;  ///< what it measures, for messages and the README
  /// The value; `other` is the run the call names (null when it names none). Throws
  /// dal::Error saying why when the run has no such value (a series it lacks, a condition
  /// that never holds, two runs that never part).
  std::function<double(const MeasureCall&, const RecordedRun& run, const RecordedRun* other)> evaluate;
};

/// Every kind, in the order the README lists them.
const std::vector<MeasureKind>& measureKinds();

/// `metric` read as a measure; nullopt when it is a plain metric name (no '(' or '@').
/// Throws dal::Error "<context>: <why>" for a malformed one (unknown kind, wrong arguments).
std::optional<MeasureCall> parseMeasure(const std::string& metric, const std::string& context);

/// The measure's value on `run` (and `other`, the run it names). Throws dal::Error naming
/// the measure and why when there is none.
double evaluateMeasure(const MeasureCall& m, const RecordedRun& run, const RecordedRun* other);

}  // namespace dal
