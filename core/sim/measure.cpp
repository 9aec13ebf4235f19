#include "core/sim/measure.h"

#include <cctype>
#include <cmath>
#include <limits>

#include "core/model/message_text.h"
#include "core/sim/quantity.h"

namespace dal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using text::trim;

/// Seconds or T.
bool readTime(const std::string& s, double& v, bool& isT) {
  const std::string t = trim(s);
  isT = t == "T";
  v = 0;
  return isT || text::finiteNumber(t, v);
}

/// "cN": comparison N, c0 the scene itself.
bool readRun(const std::string& s, int& k) {
  const std::string t = trim(s);
  if (t.size() < 2 || t[0] != 'c') return false;
  for (size_t i = 1; i < t.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) return false;
  k = std::atoi(t.c_str() + 1);
  return true;
}

std::string what(const MeasureCall& m) { return m.text; }

double timeOf(const RecordedRun& r, double v, bool isT) { return isT ? r.scene->duration : v; }

/// Half a step: an instant or a window bound matches the samples within it.
double slack(const RecordedRun& r) { return 0.25 * r.scene->dt; }

const std::vector<Sample>& samplesOf(const MeasureCall& m, const RecordedRun& r) {
  if (!r.scene || !r.samples || r.samples->empty()) throw Error(what(m) + ": the run has no samples");
  return *r.samples;
}

std::vector<NamedSeries> seriesOf(const MeasureCall& m, const RecordedRun& r) {
  std::string why;
  std::vector<NamedSeries> s = findSeries(m.series, *r.scene, &why, true);
  if (s.empty()) throw Error(what(m) + ": " + why);
  return s;
}

/// Calls f(sample) for each sample inside the call's window (every sample without one).
template <class F>
void eachInWindow(const MeasureCall& m, const RecordedRun& r, F&& f) {
  const double eps = slack(r);
  const double a = timeOf(r, m.from, m.from_T), b = timeOf(r, m.to, m.to_T);
  bool any = false;
  for (const Sample& x : samplesOf(m, r)) {
    if (m.windowed && (x.t < a - eps || x.t > b + eps)) continue;
    any = true;
    f(x);
  }
  if (!any) throw Error(what(m) + ": no sample in the window");
}

double at(const MeasureCall& m, const RecordedRun& r, const RecordedRun*) {
  const std::vector<NamedSeries> s = seriesOf(m, r);
  if (s.size() != 1) throw Error(what(m) + ": an instant's value needs one series (" + m.series + ".SERIES)");
  const std::vector<Sample>& S = samplesOf(m, r);
  const double t = timeOf(r, m.from, m.from_T);
  const Sample& x = S[static_cast<size_t>(sampleNear(S, t))];
  if (std::abs(x.t - t) > 0.5 * r.scene->dt + slack(r))
    throw Error(what(m) + ": the run has no sample near t = " + text::num(t) + " s");
  return s[0].value(x);
}

/// The largest (smallest) finite value of the series over the window, and the first
/// instant it is reached.
std::pair<double, double> extreme(const MeasureCall& m, const RecordedRun& r, bool largest) {
  const std::vector<NamedSeries> s = seriesOf(m, r);
  double best = kNaN, when = kNaN;
  eachInWindow(m, r, [&](const Sample& x) {
    for (const NamedSeries& k : s) {
      const double v = k.value(x);
      if (std::isfinite(v) && (std::isnan(best) || (largest ? v > best : v < best))) best = v, when = x.t;
    }
  });
  if (std::isnan(best)) throw Error(what(m) + ": the series has no finite value in the window");
  return {best, when};
}

bool holds(const std::string& op, double v, double bound) {
  if (!std::isfinite(v)) return false;
  return op == "<" ? v < bound : op == "<=" ? v <= bound : op == ">" ? v > bound : v >= bound;
}

/// First (last) instant the condition holds for some series.
double conditionTime(const MeasureCall& m, const RecordedRun& r, bool first) {
  const std::vector<NamedSeries> s = seriesOf(m, r);
  double when = kNaN;
  eachInWindow(m, r, [&](const Sample& x) {
    if (first && !std::isnan(when)) return;
    for (const NamedSeries& k : s)
      if (holds(m.op, k.value(x), m.value)) {
        when = x.t;
        break;
      }
  });
  if (std::isnan(when)) throw Error(what(m) + ": the condition never holds");
  return when;
}

/// |x - x'| of the two runs at each shared instant of the window, the largest over the
/// series (a value finite in one run and not in the other differs without bound).
/// f(t, d) for each; stops when f returns false.
template <class F>
void eachDifference(const MeasureCall& m, const RecordedRun& r, const RecordedRun* o, F&& f) {
  if (!o) throw Error(what(m) + ": no run to compare with");
  const std::vector<NamedSeries> a = seriesOf(m, r), b = seriesOf(m, *o);
  bool same = a.size() == b.size();
  for (size_t k = 0; same && k < a.size(); ++k) same = a[k].name == b[k].name;
  if (!same) throw Error(what(m) + ": the two runs do not have the same series " + m.series);
  const std::vector<Sample>& B = samplesOf(m, *o);
  const double eps = std::max(slack(r), slack(*o));
  bool shared = false, go = true;
  eachInWindow(m, r, [&](const Sample& x) {
    if (!go) return;
    const Sample& y = B[static_cast<size_t>(sampleNear(B, x.t))];
    if (std::abs(y.t - x.t) > eps) return;  // the other run has no sample at this instant
    shared = true;
    double d = 0;
    for (size_t k = 0; k < a.size(); ++k) {
      const double u = a[k].value(x), v = b[k].value(y);
      if (std::isfinite(u) != std::isfinite(v)) d = std::numeric_limits<double>::infinity();
      else if (std::isfinite(u)) d = std::max(d, std::abs(u - v));
    }
    go = f(x.t, d);
  });
  if (!shared) throw Error(what(m) + ": the two runs share no instant in the window");
}

std::pair<double, double> gap(const MeasureCall& m, const RecordedRun& r, const RecordedRun* o) {
  double most = -1, when = kNaN;
  eachDifference(m, r, o, [&](double t, double d) {
    if (d > most) most = d, when = t;
    return true;
  });
  return {most, when};
}

std::vector<MeasureKind> build() {
  using A = MeasureArgs;
  return {
      {"at", A::Instant, "the series at the sample nearest the instant", at},
      {"max", A::Window, "the largest value of the series over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return extreme(m, r, true).first; }},
      {"max_t", A::Window, "the first instant the series reaches its largest value over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return extreme(m, r, true).second; }},
      {"min", A::Window, "the smallest value of the series over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return extreme(m, r, false).first; }},
      {"min_t", A::Window, "the first instant the series reaches its smallest value over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return extreme(m, r, false).second; }},
      {"first_t", A::Condition, "the first instant the condition holds (for some series)",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return conditionTime(m, r, true); }},
      {"last_t", A::Condition, "the last instant the condition holds (for some series)",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun*) { return conditionTime(m, r, false); }},
      {"gap", A::Other, "the largest difference |x - x'| of the two runs at the same instant over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun* o) { return gap(m, r, o).first; }},
      {"gap_t", A::Other, "the instant of the largest difference of the two runs over the window",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun* o) { return gap(m, r, o).second; }},
      {"part_t", A::Parting, "the first instant the two runs differ by more than the tolerance",
       [](const MeasureCall& m, const RecordedRun& r, const RecordedRun* o) {
         double when = kNaN;
         eachDifference(m, r, o, [&](double t, double d) {
           if (d > m.tolerance) when = t;
           return std::isnan(when);
         });
         if (std::isnan(when)) throw Error(what(m) + ": the runs never differ by more than " + text::num(m.tolerance));
         return when;
       }},
  };
}

/// Splits at the commas outside brackets.
std::vector<std::string> splitArgs(const std::string& s) {
  std::vector<std::string> out;
  int depth = 0;
  size_t from = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '(' || s[i] == '[') ++depth;
    if (s[i] == ')' || s[i] == ']') --depth;
    if (s[i] == ',' && depth == 0) {
      out.push_back(trim(s.substr(from, i - from)));
      from = i + 1;
    }
  }
  out.push_back(trim(s.substr(from)));
  return out;
}

bool isSeriesName(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.') return false;
  return true;
}

}  // namespace

const std::vector<MeasureKind>& measureKinds() {
  static const std::vector<MeasureKind> table = build();
  return table;
}

std::optional<MeasureCall> parseMeasure(const std::string& written, const std::string& context) {
  const std::string w = trim(written);
  const size_t open = w.find('('), atSign = w.find('@');
  if (open == std::string::npos && atSign == std::string::npos) return std::nullopt;
  MeasureCall m;
  m.text = w;
  auto fail = [&](const std::string& why) -> MeasureCall { throw Error(context + ": " + why); };
  std::vector<std::string> args;
  if (open == std::string::npos) {  // SERIES@t
    m.kind = "at";
    args = {trim(w.substr(0, atSign)), trim(w.substr(atSign + 1))};
  } else {
    if (w.back() != ')') return fail("\"" + w + "\": expected KIND(ARGUMENTS)");
    m.kind = trim(w.substr(0, open));
    args = splitArgs(w.substr(open + 1, w.size() - open - 2));
  }
  const MeasureKind* kind = nullptr;
  for (const MeasureKind& k : measureKinds())
    if (k.name == m.kind) kind = &k;
  if (!kind) {
    std::string known;
    for (const MeasureKind& k : measureKinds()) known += (known.empty() ? "" : ", ") + k.name;
    return fail("no measure \"" + m.kind + "\" (known: " + known + ")");
  }
  auto time = [&](const std::string& s, double& v, bool& isT) {
    if (!readTime(s, v, isT)) fail("\"" + s + "\" is not a time (seconds or T)");
  };
  auto window = [&](size_t first) {
    if (args.size() == first) return;
    if (args.size() != first + 2) fail(m.kind + ": a window is two times, A and B");
    time(args[first], m.from, m.from_T);
    time(args[first + 1], m.to, m.to_T);
    m.windowed = true;
    if (!m.from_T && !m.to_T && m.to < m.from) fail(m.kind + ": the window ends before it begins");
  };
  auto run = [&](const std::string& s) {
    if (!readRun(s, m.other)) fail(m.kind + ": \"" + s + "\" is not a run (cN: comparison N, c0 the scene)");
  };
  const std::string usage = kind->args == MeasureArgs::Instant     ? "(SERIES, t) or SERIES@t"
                            : kind->args == MeasureArgs::Window    ? "(SERIES[, A, B])"
                            : kind->args == MeasureArgs::Condition ? "(SERIES op v[, A, B])"
                            : kind->args == MeasureArgs::Other     ? "(SERIES, cN[, A, B])"
                                                                   : "(SERIES, cN, tolerance)";
  if (args.empty() || args[0].empty()) return fail(m.kind + usage + ": no series");
  switch (kind->args) {
    case MeasureArgs::Instant:
      if (args.size() != 2) return fail("expected " + m.kind + usage);
      time(args[1], m.from, m.from_T);
      m.to = m.from, m.to_T = m.from_T;
      break;
    case MeasureArgs::Window:
      window(1);
      break;
    case MeasureArgs::Condition: {
      const size_t op = args[0].find_first_of("<>");
      if (op == std::string::npos) return fail(m.kind + usage + ": expected a condition with <, <=, > or >=");
      m.op = args[0].substr(op, op + 1 < args[0].size() && args[0][op + 1] == '=' ? 2 : 1);
      if (!text::finiteNumber(trim(args[0].substr(op + m.op.size())), m.value))
        return fail(m.kind + ": \"" + trim(args[0].substr(op + m.op.size())) + "\" is not a number");
      args[0] = trim(args[0].substr(0, op));
      window(1);
      break;
    }
    case MeasureArgs::Other:
      if (args.size() < 2) return fail("expected " + m.kind + usage);
      run(args[1]);
      window(2);
      break;
    case MeasureArgs::Parting:
      if (args.size() != 3) return fail("expected " + m.kind + usage);
      run(args[1]);
      if (!text::finiteNumber(args[2], m.tolerance) || m.tolerance < 0)
        return fail(m.kind + ": \"" + args[2] + "\" is not a tolerance (a number >= 0)");
      break;
  }
  m.series = args[0];
  if (!isSeriesName(m.series)) return fail(m.kind + ": \"" + m.series + "\" is not a series name (QUANTITY or QUANTITY.SERIES)");
  return m;
}

double evaluateMeasure(const MeasureCall& m, const RecordedRun& run, const RecordedRun* other) {
  for (const MeasureKind& k : measureKinds())
    if (k.name == m.kind) return k.evaluate(m, run, other);
  throw Error(m.text + ": no measure \"" + m.kind + "\"");
}

}  // namespace dal
