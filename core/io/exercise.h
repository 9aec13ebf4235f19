#pragma once
// Exercises (issue 26): a goal a lesson sets over the quantities of a run, which the
// Exercises dock checks live and `--headless SCENE --exercise N|LABEL` grades. A goal is
// data, written in the lesson file (resources/lessons/<id>.md) as a fenced block:
//
//   ```exercise
//   label: clear of the bottle
//   task: Give the arms their third priority back so that no link comes near the bottle.
//   goal: min_obstacle_distance > 0.05 and all t: contacts = 0
//   score: min_obstacle_distance from -0.04 to 0.05
//   hint: The variant switched level 3 off; the Tasks panel turns it on.
//   preset: obstacle_wheelchair_no_obstacle
//   solution: tasks[2].enabled=true
//   ```
//
// A goal is clauses joined by "and"; each clause is one of
//   METRIC op NUMBER                  a per-run metric of Simulation::metrics() (as a checked
//                                     claim, core/io/claims.h: "= v ~ tol" too), decided at T
//   all WINDOW: SERIES op VALUE       every sample of the window; decided at its end
//   any WINDOW: SERIES op VALUE       some sample of the window; reached at that sample
//   at t = X: SERIES op VALUE         the sample at instant X
// WINDOW is "t" (the whole run), "t in [A, B]", "t < B", "t <= B", "t > A" or "t >= A"; a time
// is seconds or T (the scene's duration). SERIES names a per-sample series of the quantity
// catalogue (core/sim/quantity.h) as QUANTITY or QUANTITY.SERIES (the series' legend name
// without its unit, spaces as '_': relative_error.position, joint_positions.A2,
// min_distance.d_T); VALUE is a number or another series (min_distance < min_distance.d_T:
// the obstacle task is active, 5.5).
//
// The score (optional) is the degree of a goal: "score: MEASURE from A to B [log]" gives
// 0 % at A, 100 % at B, linear (or linear in log m) between, clamped; MEASURE is a metric
// or "t", the time the goal was reached (how fast; 0 % when not reached).
//
// Evaluation reads only a run's samples and metrics, so the dock (a run in progress or done)
// and the headless grader (a finished run) give the same verdict from the same function.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/claims.h"
#include "core/sim/quantity.h"
#include "core/sim/simulation.h"

namespace dal {

struct GoalClause {
  enum class Kind { Metric, All, Any, At };
  Kind kind = Kind::Metric;
  /// Window (All, Any) or instant (At: from == to), s; a bound written "T" is the duration.
  double from = 0, to = 0;
  bool from_T = false, to_T = false;
  bool open_from = false, open_to = false;  ///< "t > A", "t < B": the bound itself left out
  bool bounded_from = false, bounded_to = false;
  Claim cmp;               ///< cmp.metric: the metric or the series; cmp.op, value, tolerance
  std::string rhs_series;  ///< non-empty: compared with this series instead of cmp.value
  std::string text;        ///< the clause as written
};

struct ExerciseScore {
  std::string measure;  ///< a metric, or "t" (time the goal was reached)
  double from = 0, to = 1;
  bool log = false;
  std::string text;
  /// "score = (m - A) / (B - A), A = 0.4, B = 0.001, clamped to 0..100 %, m = max_path_error".
  std::string formula() const;
  /// 0..100, or nullopt when m is not known.
  std::optional<double> of(double m) const;
};

struct Exercise {
  std::string label, task, hint;
  std::string goal_text;
  std::vector<GoalClause> goal;
  std::optional<ExerciseScore> score;
  std::string preset;  ///< the preset the exercise is posed on ("" = any scene of the lesson)
  std::vector<std::pair<std::string, std::string>> solution;  ///< --set PATH=VALUE, for the tests
};

/// Every ```exercise block of a lesson's text, in order. Throws dal::Error
/// "<where>: exercise N (label): <field>: <problem>" for a malformed one.
std::vector<Exercise> findExercises(const std::string& text, const std::string& where);
/// `text` with each exercise block written out for a reader (label, task, goal; no hint).
std::string showExercises(const std::string& text);

/// Throws dal::Error "<where>: exercise N (label): goal|score: <problem>" when a name of
/// `e` is not in the catalogue or not in `scene` (a series of a quantity that does not
/// apply, a joint it does not have).
void checkExercise(const Exercise& e, int index, const Scene& scene, const std::string& where);

/// The lesson file a scene shows (resources/lessons/<name>.md, else <lesson>.md, .html
/// likewise), "" when none.
std::string lessonPath(const Scene& scene);
/// The exercises of the scene's lesson, each checked against the scene; none without a
/// lesson file. Throws dal::Error naming the file, the exercise and the field.
std::vector<Exercise> loadExercises(const Scene& scene);
/// Index of the exercise "N" (from 1) or of that label; -1 when none.
int findExercise(const std::vector<Exercise>& list, const std::string& numberOrLabel);
/// The one series of the quantity catalogue a goal names (core/sim/quantity.h), or nullopt
/// with `why` saying why not.
std::optional<NamedSeries> goalSeries(const std::string& ref, const Scene& s, std::string* why);

enum class ExerciseState { NotStarted, NotYet, Reached };

struct ClauseResult {
  enum class State { Pending, Met, Failed };
  State state = State::Pending;
  double measured = 0;   ///< the value set against the goal (NaN: not measured)
  bool known = false;    ///< measured is a value of this run
  std::string measure;   ///< what `measured` is: "max over t in [0, 6] s", "at t = 2 s", ...
  std::string note;      ///< e.g. "first broken at t = 0.4 s"
  double t = 0;          ///< Met: when; Failed: the instant that broke it (All, At, Any: end)
  std::string text;      ///< the clause as written
  /// "met at t = 1.2 s: any t < 2: ... (min over t in [0, 1.2] s = 0.19)".
  std::string line() const;
};

struct ExerciseResult {
  ExerciseState state = ExerciseState::NotStarted;
  bool decided = false;  ///< reached, or not reachable any more in this run
  double t_reached = 0;  ///< Reached: the instant the last clause was met
  double t = 0;          ///< time of the run's last sample
  std::vector<ClauseResult> clauses;
  std::optional<double> score;  ///< 0..100 where the exercise has a score and m is known
  std::string score_line;       ///< "score 73 % = (m - A) / (B - A) ..., m = 0.0021" or ""
  /// "reached at t = 4.2 s", "not yet (t = 1.3 s of 6 s)", "not reached in this run".
  std::string headline() const;
};

/// The verdict on a run so far: its samples (t = 0 first) and metrics; `finished`: the run
/// reached its duration (its last sample is t = T, as Simulation::run leaves it).
ExerciseResult evaluateExercise(const Exercise& e, const Scene& scene, const std::vector<Sample>& samples,
                                const Metrics& metrics, bool finished);

}  // namespace dal
