// Headless command line: scene runs with summary and figures, parameter sweeps, and
// (in headless_export.cpp) hardware trajectory export and replay checks.
#include "app/headless.h"

#include <unistd.h>

#include <QByteArray>
#include <QGuiApplication>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/headless_cli.h"
#include "core/io/atomic_file.h"
#include "core/io/nesting.h"
#include "core/io/scene_io.h"
#include "core/sim/simulation.h"
#include "widgets/figures/figures.h"

namespace dal {

namespace cli {

const char* const kUsage =
    "usage:\n"
    "  dualarm-lab --headless SCENE [--duration S] [--out DIR] [--figures DIR]\n"
    "              [--set PATH=VALUE]... [--sweep PATH=v1,v2,...]... [--sweep-metric NAME]\n"
    "              [--quiet]\n"
    "  dualarm-lab --headless SCENE (--compare PATH=VALUE... | --comparison LABEL|N)\n"
    "              [--out DIR] [--figures DIR] [--set PATH=VALUE]... [--duration S]\n"
    "  dualarm-lab --headless SCENE --export FORMAT --out FILE [--rate HZ] [--force]\n"
    "              [--robot NAME] [--set PATH=VALUE]... [--duration S]\n"
    "              [--skip-unreadable-visuals]\n"
    "  dualarm-lab --headless [SCENE] --replay FILE --robot NAME [--max-drift M]\n"
    "              [--skip-unreadable-visuals]\n"
    "  dualarm-lab --help\n"
    "\n"
    "Run a scene without a window. --out DIR receives trajectory.csv and summary.json;\n"
    "--figures DIR the figures as PNG and SVG. --set changes one scene value before the\n"
    "scene is read (paths as in error messages: controller.damping, tasks[1].gain,\n"
    "faults[0].time, sim.dt); --duration S is --set sim.duration=S.\n"
    "\n"
    "--sweep runs every combination of the listed values (several --sweep: the cartesian\n"
    "product) in parallel, writes DIR/sweep.csv, and with --figures a figure of\n"
    "--sweep-metric (default final_r_*: r_i of every joint at the end, t = T; fault_r_*:\n"
    "r_i at the first fault's instant; NAME* selects all\n"
    "metrics with that prefix) against the first swept value, one line per value of the\n"
    "second.\n"
    "\n"
    "--compare runs the scene (A) and a variant of it (B: the same scene with the\n"
    "--compare overrides, same paths as --set, applied after --set) and prints both runs'\n"
    "expectations and a table of A, B and B - A. --comparison picks one of the scene's own\n"
    "suggested comparisons (its \"comparisons\" list: a label, overrides and B's own\n"
    "expectations) by label or number; further --compare values are added to it. --out DIR\n"
    "receives DIR/a and DIR/b (trajectory.csv, summary.json) and DIR/comparison.json (both\n"
    "metrics and B - A); --figures DIR the paired figures compare_*.png/.svg. Each run is\n"
    "checked against its own expectations: exit 0 when both pass, 1 when one fails.\n"
    "\n"
    "--export runs the scene and writes the joint trajectory of the real robot (robot-file\n"
    "arms directly, hardware-configured planar arms through their hardware map), resampled\n"
    "to --rate (default 100 Hz) and checked against the robot's limits; FORMAT is one of\n"
    "baxter-csv, ros-yaml, krl, csv. A trajectory over the limits is refused unless --force.\n"
    "--robot picks one robot when the scene drives two.\n"
    "\n"
    "--replay loads a trajectory file (format from its extension) and checks it against a\n"
    "robot: baxter (both arms, 14 joints), lwr4plus, jaco2, or a robot model file; prints\n"
    "limits, velocities, end-effector path and, for two arms, the relative pose drift\n"
    "(a failure above --max-drift metres when given). With a SCENE, also where the file\n"
    "crosses the scene's joint-limit task limits (reported, not a failure); --export\n"
    "reports them too. On a URDF with several arms (leaves that share their movable joints,\n"
    "such as the sensor frames below one wrist, are one arm) the replay takes the arms\n"
    "whose joints are all in the file and names the chains it used; joints on no arm\n"
    "(a head, fingers, mimic joints) are listed and left alone.\n"
    "\n"
    "--skip-unreadable-visuals (with --replay or --export): a URDF visual whose mesh cannot\n"
    "be read (file or package missing, not a mesh) is left out and listed instead of\n"
    "refusing the file; its link is drawn as a plain cylinder. A scene run says the same\n"
    "with \"skip_unreadable_visuals\": true on its URDF arm.\n"
    "\n"
    "Exit status: 0 every expectation (or check) passed, 1 one failed, 2 bad input or a\n"
    "failed run (the reason is printed on stderr).\n";

bool isNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

void ensureDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error(option + " " + dir + ": cannot create the directory" +
                (ec ? " (" + ec.message() + ")" : std::string(" (a file of that name exists)")));
}

void ensureGui() {
  if (QGuiApplication::instance()) return;
  // Figures need fonts, hence a QGuiApplication, but never a display.
  if (!qEnvironmentVariableIsSet("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "dualarm-lab";
  static char* argv[] = {name, nullptr};
  // Qt's note about XDG_RUNTIME_DIR (unset in CI and containers) is noise for a batch run.
  static const QtMessageHandler previous = qInstallMessageHandler(
      [](QtMsgType t, const QMessageLogContext& c, const QString& m) {
        if (t == QtWarningMsg && m.startsWith("QStandardPaths:")) return;
        if (previous) previous(t, c, m);
      });
  static QGuiApplication app(argc, argv);
}

SceneSource readSceneSource(const std::string& path) {
  SceneSource src;
  src.path = path;
  const std::string text = readFile(path, kMaxSceneBytes);
  checkJsonNesting(text, path);  // before the parse: copying a deep document overflows the stack
  src.json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  // parseScene words JSON syntax errors well (line, column, NaN hints): let it report.
  if (src.json.is_discarded()) parseScene(text, path);
  return src;
}

nlohmann::json sceneJsonWithSets(const SceneSource& src, const Options& o) {
  nlohmann::json j = src.json;
  for (const auto& [p, v] : o.sets) applyOverride(j, p, v);
  if (o.duration) applyOverride(j, "sim.duration", *o.duration);
  return j;
}

LoadResult buildScene(const SceneSource& src, const Options& o,
                      const std::vector<std::pair<std::string, std::string>>& extra) {
  nlohmann::json j = sceneJsonWithSets(src, o);
  for (const auto& [p, v] : extra) applyOverride(j, p, v);
  return parseSceneJson(j, src.path);
}

nlohmann::ordered_json jsonNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace cli

namespace {

using namespace cli;
using ojson = nlohmann::ordered_json;

bool takeValue(const std::vector<std::string>& a, size_t& i, std::string& out) {
  if (i + 1 >= a.size() || a[i + 1].rfind("--", 0) == 0) {
    throw Error(a[i] + " needs a value (see --help)");
  }
  out = a[++i];
  return true;
}

std::pair<std::string, std::string> splitAssign(const std::string& opt, const std::string& s) {
  const size_t eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(opt + " " + s + ": expected PATH=VALUE");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

/// Splits a sweep's value list at commas outside brackets and quotes ([1,2] stays one value).
std::vector<std::string> splitValues(const std::string& opt, const std::string& list) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (char c : list) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  for (const std::string& v : out)
    if (v.empty()) throw Error(opt + ": empty value in '" + list + "'");
  return out;
}

Options parseArgs(const std::vector<std::string>& a) {
  Options o;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& s = a[i];
    std::string v;
    if (s == "--headless") continue;
    if (s == "--help" || s == "-h") o.help = true;
    else if (s == "--quiet" || s == "-q") o.quiet = true;
    else if (s == "--force") o.force = true;
    else if (s == "--duration") {
      takeValue(a, i, v);
      double d;
      if (!isNumber(v, d) || d <= 0)
        throw Error("--duration " + v + ": must be a positive number of seconds");
      o.duration = v;
    } else if (s == "--out") takeValue(a, i, o.out);
    else if (s == "--figures") takeValue(a, i, o.figures);
    else if (s == "--set") o.sets.push_back(splitAssign(s, (takeValue(a, i, v), v)));
    else if (s == "--compare") o.compares.push_back(splitAssign(s, (takeValue(a, i, v), v)));
    else if (s == "--comparison") takeValue(a, i, o.comparison);
    else if (s == "--sweep") {
      takeValue(a, i, v);
      auto [p, list] = splitAssign(s, v);
      o.sweeps.push_back({p, splitValues("--sweep " + p, list)});
    } else if (s == "--sweep-metric") takeValue(a, i, o.sweep_metric);
    else if (s == "--export") takeValue(a, i, o.export_format);
    else if (s == "--rate") {
      takeValue(a, i, v);
      double r;
      if (!isNumber(v, r) || r <= 0 || r > 10000)
        throw Error("--rate " + v + ": must be a sample rate in Hz, above 0 and at most 10000");
      o.rate = r;
    } else if (s == "--robot") takeValue(a, i, o.robot);
    else if (s == "--replay") takeValue(a, i, o.replay);
    else if (s == "--max-drift") {
      takeValue(a, i, v);
      double d;
      if (!isNumber(v, d) || d <= 0) throw Error("--max-drift " + v + ": must be metres above 0");
      o.max_drift = d;
    } else if (s == "--skip-unreadable-visuals") o.skip_unreadable_visuals = true;
    else if (s.rfind("-", 0) == 0)
      throw Error("unknown option " + s + " (see --help)");
    else if (o.scene.empty()) o.scene = s;
    else throw Error("unexpected argument '" + s + "' (one scene file per run; see --help)");
  }
  if (o.skip_unreadable_visuals && o.replay.empty() && o.export_format.empty())
    throw Error("--skip-unreadable-visuals goes with --replay or --export; a scene run says it with "
                "\"skip_unreadable_visuals\": true on its URDF arm");
  return o;
}

std::string fmt(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

// Shared with app/compare.cpp (declared in headless_cli.h).
namespace cli {

Progress::Progress(bool enabled, double total, const char* unit)
    : on_(enabled && isatty(STDERR_FILENO)), total_(total), unit_(unit) {}

void Progress::operator()(double t) {
  if (!on_) return;
  const double el = std::chrono::duration<double>(Clock::now() - start_).count();
  if (el < 1.0) return;
  std::fprintf(stderr, "\r  %g / %g %s (%3.0f %%)", t, total_, unit_, 100.0 * t / total_);
  std::fflush(stderr);
  shown_ = true;
}

void Progress::done() {
  if (shown_) std::fprintf(stderr, "\r%60s\r", "");
  shown_ = false;
}

RunResult evaluate(const Scene& sc, const Simulation& sim) {
  RunResult r;
  r.metrics = sim.metrics();
  // A scene without obstacles has no distance: +inf stays in the map, null in the summary.
  r.expectations = checkExpectations(sc, r.metrics);
  for (const auto& e : r.expectations) r.passed &= e.known && e.passed;
  return r;
}

std::string expectationLine(const ExpectationResult& e, const Metrics& m) {
  std::string bound;
  if (e.e.min) bound += "min " + fmt(*e.e.min);
  if (e.e.max) bound += std::string(bound.empty() ? "" : ", ") + "max " + fmt(*e.e.max);
  if (!e.known) {
    std::string known;
    int k = 0;
    for (const auto& [name, v] : m) {
      if (name.rfind("max_q_", 0) == 0 || name.rfind("min_q_", 0) == 0 ||
          name.rfind("final_q_", 0) == 0 || name.rfind("max_abs_dq_", 0) == 0 ||
          name.rfind("max_null_diag_critical_", 0) == 0)
        continue;  // per-joint families are listed by their pattern below
      known += (k++ ? ", " : "") + name;
    }
    return "FAIL " + e.e.metric + ": unknown metric (known: " + known +
           ", and per joint max_q_<arm><j>, min_q_, final_q_, max_abs_dq_, final_r_, fault_r_, "
           "max_null_diag_critical_)";
  }
  return std::string(e.passed ? "PASS " : "FAIL ") + e.e.metric + " = " + fmt(e.value) + " (" +
         bound + ")";
}

ojson summaryJson(const Scene& sc, const std::string& source, const Options& o,
                  const std::vector<std::string>& warnings, const RunResult& r) {
  const Metrics& m = r.metrics;
  auto get = [&](const char* k) -> ojson {
    auto it = m.find(k);
    return it == m.end() ? ojson(nullptr) : jsonNumber(it->second);
  };
  ojson j;
  j["scene"] = sc.name;
  j["title"] = sc.title;
  j["source"] = source;
  ojson sets = ojson::array();
  for (const auto& [p, v] : o.sets) sets.push_back(p + "=" + v);
  if (o.duration) sets.push_back("sim.duration=" + *o.duration);
  j["overrides"] = sets;
  j["passed"] = r.passed;
  j["steps"] = m.count("steps") ? static_cast<long>(m.at("steps")) : 0;
  j["dt"] = sc.dt;
  j["duration"] = sc.duration;
  for (const char* k : {"max_relative_position_error", "max_relative_orientation_error",
                        "max_path_error", "mean_path_error", "final_path_error"})
    j[k] = get(k);
  j["min_obstacle_distance"] = sc.obstacles.empty() ? ojson(nullptr) : get("min_obstacle_distance");
  j["joint_limit_violations"] = static_cast<long>(m.count("joint_limit_violations") ? m.at("joint_limit_violations") : 0);
  j["max_joint_limit_violation"] = get("max_joint_limit_violation");
  j["velocity_bound_violations"] = static_cast<long>(m.count("velocity_bound_violations") ? m.at("velocity_bound_violations") : 0);
  j["max_velocity_bound_excess"] = get("max_velocity_bound_excess");
  j["min_task_scaling"] = get("min_task_scaling");
  j["contacts"] = static_cast<long>(m.count("contacts") ? m.at("contacts") : 0);
  j["degraded_steps"] = static_cast<long>(m.count("degraded_steps") ? m.at("degraded_steps") : 0);
  j["raised_steps"] = static_cast<long>(m.count("raised_steps") ? m.at("raised_steps") : 0);
  j["wall_time_s"] = get("wall_time_s");
  ojson ex = ojson::array();
  for (const auto& e : r.expectations) {
    ojson x;
    x["metric"] = e.e.metric;
    x["value"] = e.known ? jsonNumber(e.value) : ojson(nullptr);
    x["min"] = e.e.min ? ojson(*e.e.min) : ojson(nullptr);
    x["max"] = e.e.max ? ojson(*e.e.max) : ojson(nullptr);
    x["passed"] = e.known && e.passed;
    if (!e.known) x["problem"] = "unknown metric";
    ex.push_back(x);
  }
  j["expectations"] = ex;
  j["warnings"] = warnings;
  ojson mm = ojson::object();
  for (const auto& [k, v] : m) mm[k] = jsonNumber(v);
  j["metrics"] = mm;
  return j;
}

}  // namespace cli

namespace {

int runScene(const Options& o) {
  const SceneSource src = readSceneSource(o.scene);
  const LoadResult lr = buildScene(src, o);
  const Scene& sc = lr.scene;
  if (!o.quiet)
    for (const auto& w : lr.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!o.out.empty()) ensureDir(o.out, "--out");
  if (!o.figures.empty()) ensureDir(o.figures, "--figures");

  Simulation sim(sc);
  {
    Progress progress(!o.quiet, sc.duration);
    try {
      sim.run(-1, [&](double t) { progress(t); });
    } catch (const std::exception& e) {
      throw Error(o.scene + ": run failed at t = " + fmt(sim.t()) + " s: " + e.what());
    }
  }
  const RunResult r = evaluate(sc, sim);

  if (!o.out.empty()) {
    writeFileAtomic(o.out + "/trajectory.csv", trajectoryCsv(sc, sim.samples()));
    writeFileAtomic(o.out + "/summary.json",
                    summaryJson(sc, o.scene, o, lr.warnings, r).dump(2) + "\n");
  }
  if (!o.figures.empty()) {
    ensureGui();
    const auto stems = renderRunFigures(sc, sim.samples(), o.figures);
    if (!o.quiet)
      std::fprintf(stderr, "figures: %zu written to %s (%s ...)\n", stems.size(),
                   o.figures.c_str(), stems.empty() ? "" : stems.front().c_str());
  }
  if (!o.quiet) {
    for (const auto& e : r.expectations) std::printf("%s\n", expectationLine(e, r.metrics).c_str());
    int passed = 0;
    for (const auto& e : r.expectations) passed += e.known && e.passed;
    std::printf("%s: %s (%d/%zu expectations, %d steps of %g s, %.3f s wall)\n", sc.name.c_str(),
                r.passed ? "passed" : "FAILED", passed, r.expectations.size(), sim.steps(), sc.dt,
                sim.wallTime());
  }
  return r.passed ? 0 : 1;
}

// ---------------------------------------------------------------------------------------
// Sweeps

struct Combo {
  std::vector<size_t> choice;  // index into each sweep's values
  Scene scene;
};

std::vector<std::string> metricColumns(const std::vector<RunResult>& runs,
                                       const std::vector<std::string>& selected) {
  std::vector<std::string> cols = {"max_relative_position_error", "max_relative_orientation_error",
                                   "max_path_error", "min_obstacle_distance",
                                   "joint_limit_violations", "max_joint_limit_violation",
                                   "velocity_bound_violations", "min_task_scaling", "contacts",
                                   "steps"};
  std::vector<std::string> extra = selected;
  for (const RunResult& r : runs)
    for (const auto& [k, v] : r.metrics)
      if (k.rfind("final_r_", 0) == 0 || k.rfind("fault_r_", 0) == 0) extra.push_back(k);
  for (const std::string& k : extra)
    if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  return cols;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Metric names a --sweep-metric selects: NAME, or every metric starting with PREFIX for
/// "PREFIX*".
std::vector<std::string> selectMetrics(const std::string& sel, const Metrics& m) {
  std::vector<std::string> out;
  if (!sel.empty() && sel.back() == '*') {
    const std::string pre = sel.substr(0, sel.size() - 1);
    for (const auto& [k, v] : m)
      if (k.rfind(pre, 0) == 0) out.push_back(k);
  } else if (m.count(sel)) {
    out.push_back(sel);
  }
  return out;
}

int runSweep(const Options& o) {
  const SceneSource src = readSceneSource(o.scene);
  if (o.out.empty()) throw Error("--sweep needs --out DIR for sweep.csv");
  // Every combination is read up front, so a bad value stops the sweep before any run.
  std::vector<Combo> combos;
  std::vector<size_t> choice(o.sweeps.size(), 0);
  std::vector<std::string> warnings;
  for (;;) {
    std::vector<std::pair<std::string, std::string>> extra;
    for (size_t k = 0; k < o.sweeps.size(); ++k)
      extra.push_back({o.sweeps[k].path, o.sweeps[k].values[choice[k]]});
    LoadResult lr;
    try {
      lr = buildScene(src, o, extra);
    } catch (const Error& e) {
      std::string at;
      for (const auto& [p, v] : extra) at += (at.empty() ? "" : ", ") + p + "=" + v;
      throw Error(std::string(e.what()) + " (sweep combination " + at + ")");
    }
    if (combos.empty()) warnings = lr.warnings;
    combos.push_back({choice, std::move(lr.scene)});
    // Odometer over the sweeps, the last one fastest.
    size_t k = o.sweeps.size();
    while (k > 0 && ++choice[k - 1] == o.sweeps[k - 1].values.size()) choice[--k] = 0;
    if (k == 0) break;
  }
  if (!o.quiet)
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  ensureDir(o.out, "--out");
  if (!o.figures.empty()) ensureDir(o.figures, "--figures");

  // The metric to plot must exist: one step of the first combination names them all.
  const std::string metricSel = o.sweep_metric.empty() ? "final_r_*" : o.sweep_metric;
  {
    Simulation probe(combos.front().scene);
    probe.step();
    const Metrics pm = probe.metrics();
    // Metrics that only appear once something happens (a violation, a fault) are taken
    // on trust here; an empty selection then shows up as a figure with no panels.
    const bool later = metricSel.rfind("max_joint_limit_violation_", 0) == 0 || metricSel.rfind("fault_r_", 0) == 0;
    if (selectMetrics(metricSel, pm).empty() && !later) {
      std::string known;
      for (const auto& [k, v] : pm) known += (known.empty() ? "" : ", ") + k;
      throw Error("--sweep-metric " + metricSel + ": no such metric (known: " + known + ")");
    }
  }

  std::vector<RunResult> results(combos.size());
  std::atomic<size_t> next{0}, finished{0};
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t workers = std::min<size_t>(cores, combos.size());
  auto runOne = [&](size_t i) {
    try {
      Simulation sim(combos[i].scene);
      sim.run();
      results[i] = evaluate(combos[i].scene, sim);
    } catch (const std::exception& e) {
      results[i].error = e.what();
      results[i].passed = false;
    }
    ++finished;
  };
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < combos.size();) runOne(i);
  };
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::vector<std::thread> pool;
    for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    Progress progress(!o.quiet, double(combos.size()), "runs");
    // The main thread works too and reports progress between its runs.
    for (size_t i; (i = next.fetch_add(1)) < combos.size();) {
      runOne(i);
      progress(double(finished.load()));
    }
    for (auto& t : pool) t.join();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  auto comboLabel = [&](size_t i) {
    std::string s;
    for (size_t k = 0; k < o.sweeps.size(); ++k)
      s += (k ? " " : "") + o.sweeps[k].path + "=" + o.sweeps[k].values[combos[i].choice[k]];
    return s;
  };
  for (size_t i = 0; i < results.size(); ++i)
    if (!results[i].error.empty())
      throw Error(o.scene + ": sweep run " + std::to_string(i + 1) + " (" + comboLabel(i) +
                  ") failed: " + results[i].error);

  std::vector<std::string> selected;
  for (const RunResult& r : results)
    for (const std::string& k : selectMetrics(metricSel, r.metrics))
      if (std::find(selected.begin(), selected.end(), k) == selected.end()) selected.push_back(k);
  std::sort(selected.begin(), selected.end());
  const auto cols = metricColumns(results, selected);

  std::string csv = "run";
  for (const auto& s : o.sweeps) csv += "," + csvField(s.path);
  csv += ",passed";
  for (const auto& c : cols) csv += "," + c;
  csv += "\n";
  char buf[40];
  for (size_t i = 0; i < results.size(); ++i) {
    csv += std::to_string(i + 1);
    for (size_t k = 0; k < o.sweeps.size(); ++k)
      csv += "," + csvField(o.sweeps[k].values[combos[i].choice[k]]);
    csv += results[i].passed ? ",1" : ",0";
    for (const auto& c : cols) {
      auto it = results[i].metrics.find(c);
      if (it == results[i].metrics.end() || !std::isfinite(it->second)) {
        csv += ",";
      } else {
        std::snprintf(buf, sizeof buf, ",%.17g", it->second);
        csv += buf;
      }
    }
    csv += "\n";
  }
  writeFileAtomic(o.out + "/sweep.csv", csv);

  if (!o.figures.empty()) {
    ensureGui();
    SweepFigure fig;
    const Scene& s0 = combos.front().scene;
    fig.title = (s0.name.empty() ? std::string("sweep") : s0.name) + ": " + metricSel + " against " +
                o.sweeps[0].path;
    fig.xlabel = o.sweeps[0].path;
    const auto& xs = o.sweeps[0].values;
    std::vector<double> xv(xs.size());
    bool numeric = true;
    for (size_t i = 0; i < xs.size(); ++i) numeric &= isNumber(xs[i], xv[i]);
    if (!numeric) {
      fig.x_categories = xs;
      for (size_t i = 0; i < xs.size(); ++i) xv[i] = double(i);
    }
    const size_t groups = o.sweeps.size() > 1 ? o.sweeps[1].values.size() : 1;
    for (const std::string& metric : selected) {
      SweepPanel p;
      p.title = metric;
      p.ylabel = metric;
      for (size_t g = 0; g < groups; ++g) {
        SweepSeries ser;
        if (o.sweeps.size() > 1) ser.label = o.sweeps[1].path + " = " + o.sweeps[1].values[g];
        // With three or more sweeps, the first value of the others is shown.
        for (size_t i = 0; i < combos.size(); ++i) {
          const auto& c = combos[i].choice;
          bool match = o.sweeps.size() < 2 || c[1] == g;
          for (size_t k = 2; k < c.size(); ++k) match &= c[k] == 0;
          if (!match) continue;
          auto it = results[i].metrics.find(metric);
          ser.x.push_back(xv[c[0]]);
          ser.y.push_back(it != results[i].metrics.end() && std::isfinite(it->second)
                              ? it->second
                              : std::numeric_limits<double>::quiet_NaN());
        }
        p.series.push_back(std::move(ser));
      }
      fig.panels.push_back(std::move(p));
    }
    std::string stem = metricSel;
    std::replace(stem.begin(), stem.end(), '*', 'X');
    for (char& ch : stem)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') ch = '_';
    renderSweepFigure(fig, o.figures + "/sweep_" + stem);
    if (o.sweeps.size() > 2 && !o.quiet)
      std::fprintf(stderr, "note: the sweep figure shows the first value of the 3rd and later sweeps\n");
  }

  size_t passed = 0;
  for (size_t i = 0; i < results.size(); ++i) {
    passed += results[i].passed;
    if (o.quiet) continue;
    std::string line = "run " + std::to_string(i + 1) + "/" + std::to_string(results.size()) +
                       " " + comboLabel(i) + ": " + (results[i].passed ? "passed" : "FAILED");
    for (const auto& e : results[i].expectations)
      if (!(e.known && e.passed)) line += "; " + expectationLine(e, results[i].metrics);
    std::printf("%s\n", line.c_str());
  }
  if (!o.quiet)
    std::printf("sweep: %zu/%zu runs passed, %zu threads, %.2f s wall\n", passed, results.size(),
                workers, wall);
  return passed == results.size() ? 0 : 1;
}

}  // namespace

int runHeadless(const std::vector<std::string>& args) {
  try {
    const Options o = parseArgs(args);
    if (o.help) {
      std::printf("%s", kUsage);
      return 0;
    }
    if (!o.replay.empty()) return cli::runReplay(o);
    if (o.scene.empty()) throw Error("no scene file given (see --help)");
    if (!o.export_format.empty()) return cli::runExport(o);
    if (!o.compares.empty() || !o.comparison.empty()) return cli::runCompare(o);
    if (!o.sweeps.empty()) return runSweep(o);
    return runScene(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dualarm-lab: %s\n", e.what());
    return 2;
  }
}

}  // namespace dal
