#include "core/io/exercise.h"

// A run judged against an exercise (its clauses, its score), from the run's samples and
// metrics only, for the Exercises dock and the headless grader alike; reading the exercises
// is in exercise.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "core/sim/quantity.h"
#include "core/model/message_text.h"

namespace dal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) { return text::printed(v, "%.4g"); }

}  // namespace

// ---------------------------------------------------------------- scores

std::string ExerciseScore::formula() const {
  const std::string m = measure == "t" ? "the time the goal was reached (s)" : measure;
  const std::string ab = ", A = " + fmt(from) + ", B = " + fmt(to) + ", clamped to 0..100 %, m = " + m;
  return (log ? "score = log(m / A) / log(B / A)" : "score = (m - A) / (B - A)") + ab;
}

std::optional<double> ExerciseScore::of(double m) const {
  if (!std::isfinite(m)) return std::nullopt;
  double f;
  if (log)
    f = m <= 0 ? (to > from ? 0.0 : 1.0) : std::log(m / from) / std::log(to / from);
  else
    f = (m - from) / (to - from);
  return 100 * std::clamp(f, 0.0, 1.0);
}

// ---------------------------------------------------------------- evaluation

std::string ClauseResult::line() const {
  std::string s = state == State::Met ? "met at t = " + fmt(t) + " s" : state == State::Failed ? "not met" : "open";
  s += ": " + text;
  s += " (" + measure + (known ? " = " + fmt(measured) : std::string(": not measured")) +
       (note.empty() ? "" : "; " + note) + ")";
  return s;
}

std::string ExerciseResult::headline() const {
  switch (state) {
    case ExerciseState::NotStarted: return "not started";
    case ExerciseState::Reached: return "reached at t = " + fmt(t_reached) + " s";
    case ExerciseState::NotYet: break;
  }
  return decided ? "not reached in this run (t = " + fmt(t) + " s)" : "not yet (t = " + fmt(t) + " s)";
}

namespace {

/// Worst (All) or best (Any) of the values: the side of the goal's bound it is judged by.
struct Extreme {
  bool worst;
  const Claim& c;
  double v = kNaN;
  void take(double x) {
    if (!std::isfinite(x)) return;
    if (!std::isfinite(v)) {
      v = x;
      return;
    }
    const bool upper = c.op[0] == '<';  // the goal is an upper bound: large is bad
    if (c.op == "=") {
      const bool farther = std::abs(x - c.value) > std::abs(v - c.value);
      if (farther == worst) v = x;
    } else if ((x > v) == (upper == worst)) {
      v = x;
    }
  }
  std::string name() const {
    if (c.op == "=") return worst ? "farthest" : "closest";
    return (c.op[0] == '<') == worst ? "max" : "min";
  }
};

ClauseResult evaluateClause(const GoalClause& g, const Scene& s, const std::vector<Sample>& samples,
                            const Metrics& metrics, bool finished) {
  ClauseResult r;
  r.text = g.text;
  const double t_last = samples.empty() ? 0 : samples.back().t;
  if (g.kind == GoalClause::Kind::Metric) {
    const auto it = metrics.find(g.cmp.metric);
    r.known = it != metrics.end() && std::isfinite(it->second);
    r.measured = r.known ? it->second : kNaN;
    r.measure = g.cmp.metric + (finished ? "" : " so far");
    if (finished) {
      r.state = r.known && g.cmp.holds(r.measured) ? ClauseResult::State::Met : ClauseResult::State::Failed;
      r.t = t_last;
    }
    return r;
  }
  std::string why;
  const std::optional<NamedSeries> lhs = goalSeries(g.cmp.metric, s, &why);
  const std::optional<NamedSeries> rhs = g.rhs_series.empty() ? std::nullopt : goalSeries(g.rhs_series, s, &why);
  if (!lhs || (!g.rhs_series.empty() && !rhs)) {  // checked at load; a live edit can take it away
    r.measure = why;
    if (finished) r.state = ClauseResult::State::Failed;
    return r;
  }
  const double eps = 0.25 * s.dt;
  const double from = g.from_T ? s.duration : g.from, to = g.to_T ? s.duration : g.to;
  auto inWindow = [&](double t) {
    if (g.bounded_from && (g.open_from ? t <= from + eps : t < from - eps)) return false;
    if (g.bounded_to && (g.open_to ? t >= to - eps : t > to + eps)) return false;
    return true;
  };
  // Judged value of a sample: the series, or its margin over the other series.
  auto value = [&](const Sample& x) { return rhs ? lhs->value(x) - rhs->value(x) : lhs->value(x); };
  auto holds = [&](double v) {
    if (!rhs) return g.cmp.holds(v);
    if (!std::isfinite(v)) return false;
    return g.cmp.op == "<" ? v < 0 : g.cmp.op == "<=" ? v <= 0 : g.cmp.op == ">" ? v > 0 : v >= 0;
  };
  const std::string what = rhs ? "(" + lhs->name + " - " + rhs->name + ")" : lhs->name;
  // The window is over once the run is past its end (or the run is over).
  const bool closed = finished || (g.bounded_to && t_last >= to - eps);
  if (g.kind == GoalClause::Kind::At) {
    r.measure = what + " at t = " + fmt(from) + " s";
    for (const Sample& x : samples)
      if (x.t >= from - eps) {
        r.measured = value(x);
        r.known = std::isfinite(r.measured);
        r.t = x.t;
        r.state = holds(r.measured) ? ClauseResult::State::Met : ClauseResult::State::Failed;
        return r;
      }
    if (finished) r.state = ClauseResult::State::Failed;
    return r;
  }
  const bool all = g.kind == GoalClause::Kind::All;
  Extreme ex{all, g.cmp};
  double t0 = kNaN, t1 = kNaN, first_bad = kNaN, first_good = kNaN;
  for (const Sample& x : samples) {
    if (!inWindow(x.t)) continue;
    const double v = value(x);
    if (!std::isfinite(t0)) t0 = x.t;
    t1 = x.t;
    const bool ok = holds(v);
    if (all && !ok && !std::isfinite(first_bad)) first_bad = x.t;
    if (!all && ok) {
      first_good = x.t;
      r.measured = v, r.known = true;
      break;
    }
    ex.take(v);
  }
  if (!all && std::isfinite(first_good)) {
    r.measure = what + " at t = " + fmt(first_good) + " s";
    r.state = ClauseResult::State::Met;
    r.t = first_good;
    return r;
  }
  r.measure = std::isfinite(t0) ? ex.name() + " of " + what + " over t in [" + fmt(t0) + ", " + fmt(t1) + "] s"
                                : what + " (no sample in the window yet)";
  r.measured = ex.v;
  r.known = std::isfinite(ex.v);
  if (all && std::isfinite(first_bad)) {
    r.state = ClauseResult::State::Failed;
    r.t = first_bad;
    r.note = "first broken at t = " + fmt(first_bad) + " s";
  } else if (closed) {
    // All: met over the whole window (a window with no sample is not met); Any: never met.
    r.state = all && std::isfinite(t0) ? ClauseResult::State::Met : ClauseResult::State::Failed;
    r.t = std::isfinite(t1) ? t1 : t_last;
  }
  return r;
}

}  // namespace

ExerciseResult evaluateExercise(const Exercise& e, const Scene& scene, const std::vector<Sample>& samples,
                                const Metrics& metrics, bool finished) {
  ExerciseResult r;
  r.t = samples.empty() ? 0 : samples.back().t;
  bool failed = false, open = false;
  for (const GoalClause& g : e.goal) {
    r.clauses.push_back(evaluateClause(g, scene, samples, metrics, finished && !samples.empty()));
    const ClauseResult& c = r.clauses.back();
    failed |= c.state == ClauseResult::State::Failed;
    open |= c.state == ClauseResult::State::Pending;
    if (c.state == ClauseResult::State::Met) r.t_reached = std::max(r.t_reached, c.t);
  }
  if (samples.empty()) {
    r.state = ExerciseState::NotStarted;
  } else if (!failed && !open) {
    r.state = ExerciseState::Reached;
    r.decided = true;
  } else {
    r.state = ExerciseState::NotYet;
    r.decided = failed;
  }
  if (e.score && !samples.empty()) {
    const ExerciseScore& sc = *e.score;
    std::optional<double> m;
    bool live = !finished;
    if (sc.measure == "t") {
      if (r.state == ExerciseState::Reached) m = r.t_reached, live = false;
      else if (r.decided) r.score = 0;
    } else if (const auto it = metrics.find(sc.measure); it != metrics.end()) {
      m = it->second;
    }
    if (m) r.score = sc.of(*m);
    if (r.score)
      r.score_line = "score " + fmt(std::round(*r.score)) + " %" + (live ? " so far" : "") + " (" + sc.formula() +
                     (m ? " = " + fmt(*m) : std::string(": not reached")) + ")";
  }
  return r;
}

}  // namespace dal
