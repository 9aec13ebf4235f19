#include "core/io/exercise.h"

// Exercises read from a lesson's text and checked against the scene; how a run is judged
// against them is in exercise_evaluation.cpp.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/io/data_dirs.h"
#include "core/model/message_text.h"
#include "core/model/types.h"
#include "core/sim/quantity.h"

namespace dal {

namespace {

using text::trim;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool isFence(const std::string& line) { return trim(line).rfind("```", 0) == 0; }
bool opensExercise(const std::string& line) { return trim(line) == "```exercise"; }

/// The blocks of `text`: [first body line, closing fence line) per block, and for each the
/// line of its opening fence. Throws for an unclosed block.
struct Block {
  size_t open, begin, end;
};
std::vector<Block> blocks(const std::vector<std::string>& ls, const std::string& where) {
  std::vector<Block> out;
  for (size_t i = 0; i < ls.size(); ++i) {
    if (!opensExercise(ls[i])) continue;
    size_t j = i + 1;
    while (j < ls.size() && !isFence(ls[j])) ++j;
    if (j == ls.size())
      throw Error(where + ": exercise " + std::to_string(out.size() + 1) + ": block opened with ```exercise (line " +
                  std::to_string(i + 1) + ") and never closed");
    out.push_back({i, i + 1, j});
    i = j;
  }
  return out;
}

/// A time of a window: seconds or T.
bool readTime(const std::string& s, double& v, bool& isT) {
  const std::string t = trim(s);
  isT = t == "T";
  if (isT) {
    v = 0;
    return true;
  }
  return text::finiteNumber(t, v);
}

/// Whether `s` reads as a series name (not a number).
bool looksLikeName(const std::string& s) { return !s.empty() && std::isalpha(static_cast<unsigned char>(s[0])); }

GoalClause parseClause(const std::string& written, const std::string& ctx) {
  GoalClause c;
  c.text = written;
  const std::string where = ctx + ": \"" + written + "\"";
  auto fail = [&](const std::string& why) -> GoalClause { throw Error(where + ": " + why); };
  std::string body = written;
  auto starts = [&](const char* w) {
    const size_t n = std::char_traits<char>::length(w);
    return body.size() > n && body.compare(0, n, w) == 0 && std::isspace(static_cast<unsigned char>(body[n]));
  };
  if (starts("all") || starts("any") || starts("at")) {
    const size_t colon = body.find(':');
    if (colon == std::string::npos) return fail("expected ':' after the window (all t in [0, T]: ...)");
    const std::string head = trim(body.substr(0, colon));
    body = trim(body.substr(colon + 1));
    const bool at = head.rfind("at", 0) == 0 && head.rfind("all", 0) != 0 && head.rfind("any", 0) != 0;
    c.kind = at ? GoalClause::Kind::At : head[1] == 'l' ? GoalClause::Kind::All : GoalClause::Kind::Any;
    std::string w = trim(head.substr(at ? 2 : 3));
    if (w.empty() || w[0] != 't') return fail("expected a window over t (t, t in [A, B], t < B, at t = X)");
    w = trim(w.substr(1));
    if (at) {
      if (w.empty() || w[0] != '=' || !readTime(w.substr(1), c.from, c.from_T))
        return fail("expected \"at t = X\" with X in seconds or T");
      c.to = c.from, c.to_T = c.from_T;
      c.bounded_from = c.bounded_to = true;
    } else if (w.rfind("in", 0) == 0) {
      w = trim(w.substr(2));
      const size_t comma = w.find(',');
      if (w.size() < 5 || w.front() != '[' || w.back() != ']' || comma == std::string::npos ||
          !readTime(w.substr(1, comma - 1), c.from, c.from_T) ||
          !readTime(w.substr(comma + 1, w.size() - comma - 2), c.to, c.to_T))
        return fail("expected \"t in [A, B]\" with A, B in seconds or T");
      c.bounded_from = c.bounded_to = true;
      if (!c.from_T && !c.to_T && c.to < c.from) return fail("the window ends before it begins");
    } else if (!w.empty()) {
      const auto [op, len] = claimOperator(w);
      if (op != 0 || w[0] == '=') return fail("expected t, t in [A, B], t < B, t <= B, t > A or t >= A");
      const bool upper = w[0] == '<';
      double v;
      bool isT;
      if (!readTime(w.substr(len), v, isT)) return fail("\"" + trim(w.substr(len)) + "\" is not a time (seconds or T)");
      (upper ? c.to : c.from) = v;
      (upper ? c.to_T : c.from_T) = isT;
      (upper ? c.bounded_to : c.bounded_from) = true;
      (upper ? c.open_to : c.open_from) = len == 1;
    }
  }
  const auto [op, len] = claimOperator(body);
  if (op == std::string::npos) return fail("expected a comparison (<, <=, >, >= or =)");
  const std::string lhs = trim(body.substr(0, op)), rhs = trim(body.substr(op + len));
  if (c.kind != GoalClause::Kind::Metric && looksLikeName(rhs) && rhs.find('~') == std::string::npos) {
    if (body[op] == '=') return fail("two series are compared with <, <=, > or >=, not =");
    c.cmp.metric = lhs;
    c.cmp.op = body.substr(op, len);
    c.cmp.text = body;
    c.rhs_series = rhs;
  } else {
    c.cmp = parseClaim(body, where);
  }
  if (!c.cmp.scene.empty() || c.cmp.comparison != 0 || c.cmp.combine)
    return fail("a goal is about the student's own run: no other scene or comparison");
  if (c.cmp.metric.empty()) return fail("nothing to compare");
  return c;
}

std::vector<GoalClause> parseGoal(const std::string& goal, const std::string& ctx) {
  std::vector<GoalClause> out;
  // Clauses are joined by the word "and".
  std::string rest = goal;
  for (;;) {
    size_t k = std::string::npos;
    for (size_t p = rest.find("and"); p != std::string::npos; p = rest.find("and", p + 3))
      if (p > 0 && std::isspace(static_cast<unsigned char>(rest[p - 1])) &&
          (p + 3 == rest.size() || std::isspace(static_cast<unsigned char>(rest[p + 3])))) {
        k = p;
        break;
      }
    const std::string part = trim(rest.substr(0, k));
    if (part.empty()) throw Error(ctx + ": an empty clause (\"and\" with nothing on one side)");
    out.push_back(parseClause(part, ctx));
    if (k == std::string::npos) break;
    rest = rest.substr(k + 3);
  }
  return out;
}

ExerciseScore parseScore(const std::string& text, const std::string& ctx) {
  ExerciseScore s;
  s.text = text;
  std::istringstream in(text);
  std::string from, to, a, b, extra;
  in >> s.measure >> from >> a >> to >> b;
  if (in >> extra) s.log = extra == "log";
  if (s.measure.empty() || from != "from" || to != "to" || (!extra.empty() && !s.log) || (in >> extra))
    throw Error(ctx + ": expected \"MEASURE from A to B\" or \"... log\"");
  if (!text::finiteNumber(a, s.from) || !text::finiteNumber(b, s.to))
    throw Error(ctx + ": A and B must be numbers");
  if (s.from == s.to) throw Error(ctx + ": A and B must differ");
  if (s.log && (s.from <= 0 || s.to <= 0)) throw Error(ctx + ": a log score needs A and B above 0");
  return s;
}

/// Why `metric` is not a metric a run of `s` can have, or "".
std::string metricProblem(const std::string& metric, const Scene& s) {
  const MetricInfo info = metricInfo(metric);
  if (!info.form) return "unknown metric \"" + metric + "\" (the per-run forms of the quantity catalogue)";
  if (!info.joint.empty()) {
    for (int i = 0; i < s.dof(); ++i)
      if (jointLabel(s, i) == info.joint) return "";
    return "scene " + s.name + " has no joint " + info.joint;
  }
  return "";
}

std::string exerciseContext(const std::string& where, int index, const std::string& label) {
  return where + ": exercise " + std::to_string(index + 1) + (label.empty() ? "" : " (" + label + ")");
}

}  // namespace

std::optional<NamedSeries> goalSeries(const std::string& ref, const Scene& s, std::string* why) {
  std::vector<NamedSeries> one = findSeries(ref, s, why);
  if (one.empty()) return std::nullopt;
  return std::move(one.front());
}

// ---------------------------------------------------------------- parsing

std::vector<Exercise> findExercises(const std::string& text, const std::string& where) {
  const std::vector<std::string> ls = lines(text);
  std::vector<Exercise> out;
  for (const Block& b : blocks(ls, where)) {
    Exercise e;
    const int index = static_cast<int>(out.size());
    std::vector<std::pair<std::string, std::string>> fields;
    for (size_t i = b.begin; i < b.end; ++i) {
      const std::string& l = ls[i];
      if (trim(l).empty()) continue;
      // An indented line continues the field above it.
      if (std::isspace(static_cast<unsigned char>(l[0])) && !fields.empty()) {
        fields.back().second += " " + trim(l);
        continue;
      }
      const size_t colon = l.find(':');
      if (colon == std::string::npos)
        throw Error(exerciseContext(where, index, "") + ": line " + std::to_string(i + 1) + ": expected \"field: value\"");
      fields.push_back({trim(l.substr(0, colon)), trim(l.substr(colon + 1))});
    }
    for (const auto& [k, v] : fields)
      if (k == "label") e.label = v;
    const std::string ctx = exerciseContext(where, index, e.label);
    static const char* kFields[] = {"label", "task", "goal", "score", "hint", "preset", "solution"};
    std::vector<std::string> seen;
    for (const auto& [k, v] : fields) {
      if (std::find(std::begin(kFields), std::end(kFields), k) == std::end(kFields))
        throw Error(ctx + ": unknown field \"" + k + "\" (label, task, goal, score, hint, preset, solution)");
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) throw Error(ctx + ": " + k + ": written twice");
      seen.push_back(k);
      if (v.empty()) throw Error(ctx + ": " + k + ": empty");
      // A number the task quotes about a run is a checked claim (scenes_test_claims checks
      // it with the lesson's others); the reader sees it as written.
      if (k == "task") e.task = showClaims(v);
      else if (k == "hint") e.hint = showClaims(v);
      else if (k == "preset") e.preset = v;
      else if (k == "goal") {
        e.goal_text = v;
        e.goal = parseGoal(v, ctx + ": goal");
      } else if (k == "score") {
        e.score = parseScore(v, ctx + ": score");
      } else if (k == "solution") {
        std::string rest = v;
        // PATH=VALUE; PATH=VALUE (values may hold commas: [0.2, 0.7]).
        for (size_t p; !rest.empty(); rest = p == std::string::npos ? "" : rest.substr(p + 1)) {
          p = rest.find(';');
          const std::string a = trim(rest.substr(0, p));
          const size_t eq = a.find('=');
          if (eq == std::string::npos || eq == 0) throw Error(ctx + ": solution: \"" + a + "\": expected PATH=VALUE");
          e.solution.push_back({trim(a.substr(0, eq)), trim(a.substr(eq + 1))});
        }
      }
    }
    for (const char* k : {"label", "task", "goal", "hint"})
      if (std::find(seen.begin(), seen.end(), k) == seen.end()) throw Error(ctx + ": " + k + ": missing");
    for (const Exercise& x : out)
      if (x.label == e.label) throw Error(ctx + ": label: another exercise of the lesson has it");
    out.push_back(std::move(e));
  }
  return out;
}

std::string showExercises(const std::string& text) {
  const std::vector<std::string> ls = lines(text);
  std::vector<Block> bs;
  try {
    bs = blocks(ls, "");
  } catch (const Error&) {
    return text;  // the load reports it; a reader still sees the text
  }
  std::string out;
  size_t next = 0;
  int n = 0;
  for (const Block& b : bs) {
    for (; next < b.open; ++next) out += ls[next] + "\n";
    std::string label, task, goal;
    std::string* last = nullptr;
    for (size_t i = b.begin; i < b.end; ++i) {
      const std::string& l = ls[i];
      if (trim(l).empty()) continue;
      if (std::isspace(static_cast<unsigned char>(l[0])) && last) {
        *last += " " + trim(l);
        continue;
      }
      const size_t colon = l.find(':');
      const std::string k = trim(l.substr(0, colon));
      last = k == "label" ? &label : k == "task" ? &task : k == "goal" ? &goal : nullptr;
      if (last && colon != std::string::npos) *last = trim(l.substr(colon + 1));
    }
    out += "**Exercise " + std::to_string(++n) + ": " + label + ".** " + task + " *Goal:* `" + goal + "`\n";
    next = b.end + 1;
  }
  for (; next < ls.size(); ++next) out += ls[next] + "\n";
  return out;
}

void checkExercise(const Exercise& e, int index, const Scene& scene, const std::string& where) {
  const std::string ctx = exerciseContext(where, index, e.label);
  std::string why;
  for (const GoalClause& c : e.goal) {
    const std::string at = ctx + ": goal: \"" + c.text + "\": ";
    if (c.kind == GoalClause::Kind::Metric) {
      if (const std::string p = metricProblem(c.cmp.metric, scene); !p.empty()) throw Error(at + p);
      continue;
    }
    if (!goalSeries(c.cmp.metric, scene, &why)) throw Error(at + why);
    if (!c.rhs_series.empty() && !goalSeries(c.rhs_series, scene, &why)) throw Error(at + why);
  }
  if (e.score && e.score->measure != "t")
    if (const std::string p = metricProblem(e.score->measure, scene); !p.empty())
      throw Error(ctx + ": score: " + p + " (or t, the time the goal was reached)");
}

std::string lessonPath(const Scene& scene) {
  namespace fs = std::filesystem;
  const std::string dir = lessonsDir();
  for (const std::string& id : {scene.name, scene.lesson}) {
    if (id.empty()) continue;
    for (const char* ext : {".md", ".html"}) {
      const std::string f = dir + "/" + id + ext;
      std::error_code ec;
      if (fs::is_regular_file(f, ec)) return f;
    }
  }
  return "";
}

std::vector<Exercise> loadExercises(const Scene& scene) {
  const std::string path = lessonPath(scene);
  if (path.empty()) return {};
  std::vector<Exercise> list = findExercises(readFile(path), path);
  for (size_t i = 0; i < list.size(); ++i) checkExercise(list[i], static_cast<int>(i), scene, path);
  return list;
}

int findExercise(const std::vector<Exercise>& list, const std::string& key) {
  double v;
  if (text::finiteNumber(key, v) && v == std::floor(v)) return v >= 1 && v <= double(list.size()) ? int(v) - 1 : -1;
  auto lower = [](std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  for (size_t i = 0; i < list.size(); ++i)
    if (lower(list[i].label) == lower(trim(key))) return static_cast<int>(i);
  return -1;
}


}  // namespace dal
