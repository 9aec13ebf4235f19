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
#include "core/io/trajectory_io.h"
#include "core/model/message_text.h"
#include "core/sim/quantity.h"
#include "core/sim/simulation.h"
#include "core/sim/sweep.h"
#include "widgets/figures/figures.h"

namespace dal {

namespace cli {

const char* const kUsageTemplate =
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
    "  dualarm-lab --headless SCENE --exercise N|LABEL [--out DIR] [--set PATH=VALUE]...\n"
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
    "@FORMATS@. A trajectory over the limits is refused unless --force.\n"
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
    "--exercise runs the scene (a student's saved file) and grades one exercise of its\n"
    "lesson (the ```exercise blocks of resources/lessons/<lesson>.md), by number (from 1) or\n"
    "label: prints each clause of the goal with the value the run measured, the score where\n"
    "the exercise has one, and the verdict. Exit 0 reached, 1 not reached, 2 a bad file, an\n"
    "unknown exercise (the lesson's are listed) or a bad goal in the lesson.\n"
    "\n"
    "Exit status: 0 every expectation (or check) passed, 1 one failed, 2 bad input or a\n"
    "failed run (the reason is printed on stderr).\n";

bool isNumber(const std::string& s, double& v) { return text::finiteNumber(s, v); }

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

Overrides setOverrides(const Options& o) {
  Overrides sets = o.sets;
  if (o.duration) sets.push_back({"sim.duration", *o.duration});
  return sets;
}

nlohmann::json sceneJsonWithSets(const SceneSource& src, const Options& o) {
  return withOverrides(src, setOverrides(o));
}

LoadResult buildScene(const SceneSource& src, const Options& o, const Overrides& extra) {
  return dal::buildScene(src, setOverrides(o), extra);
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
      o.sweeps.push_back({p, splitSweepValues("--sweep " + p, list)});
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
    else if (s == "--exercise") takeValue(a, i, o.exercise);
    else if (s.rfind("-", 0) == 0)
      throw Error("unknown option " + s + " (see --help)");
    else if (o.scene.empty()) o.scene = s;
    else throw Error("unexpected argument '" + s + "' (one scene file per run; see --help)");
  }
  if (o.skip_unreadable_visuals && o.replay.empty() && o.export_format.empty())
    throw Error("--skip-unreadable-visuals goes with --replay or --export; a scene run says it with "
                "\"skip_unreadable_visuals\": true on its URDF arm");
  if (!o.exercise.empty() && (!o.compares.empty() || !o.comparison.empty() || !o.sweeps.empty() ||
                             !o.export_format.empty() || !o.replay.empty()))
    throw Error("--exercise grades one run of the scene: it goes without --compare, --comparison, --sweep, "
                "--export and --replay");
  return o;
}

std::string fmt(double v) { return text::printed(v); }

}  // namespace

// Shared with app/compare.cpp (declared in headless_cli.h).
namespace cli {

Progress::Progress(bool enabled, double total, const char* unit)
    : on_(enabled && isatty(STDERR_FILENO)), total_(total), unit_(unit) {}

void Progress::operator()(double t, double total) {
  total_ = total;
  (*this)(t);
}

void Progress::operator()(double t) {
  if (!on_) return;
  const double el = std::chrono::duration<double>(Clock::now() - start_).count();
  if (el < 1.0) return;
  std::fprintf(stderr, "\r  %g / %g %s (%3.0f %%)", t, total_, unit_, 100.0 * t / total_);
  std::fflush(stderr);
  shown_ = true;
}

RunListener listen(const Options& o, Progress& progress) {
  RunListener l;
  if (o.quiet) return l;
  l.loaded = [](const LoadResult& lr) {
    for (const auto& w : lr.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  };
  l.progress = [&progress](double t, double T) { progress(t, T); };
  return l;
}

void Progress::done() {
  if (shown_) std::fprintf(stderr, "\r%60s\r", "");
  shown_ = false;
}

std::string expectationLine(const ExpectationResult& e, const Metrics& m) {
  std::string bound;
  if (e.e.min) bound += "min " + fmt(*e.e.min);
  if (e.e.max) bound += std::string(bound.empty() ? "" : ", ") + "max " + fmt(*e.e.max);
  if (!e.known) {
    // Per-joint families are listed by their pattern, not joint by joint.
    const std::vector<std::string> families = jointFamilies();
    std::string known;
    int k = 0;
    for (const auto& [name, v] : m) {
      bool family = false;
      for (const std::string& f : families) family |= name.rfind(f, 0) == 0;
      if (!family) known += (k++ ? ", " : "") + name;
    }
    std::string per;
    for (const std::string& f : families) per += (per.empty() ? "" : ", ") + f + (per.empty() ? "<arm><j>" : "");
    return "FAIL " + e.e.metric + ": unknown metric (known: " + known + ", and per joint " + per + ")";
  }
  return std::string(e.passed ? "PASS " : "FAIL ") + e.e.metric + " = " + fmt(e.value) + " (" +
         bound + ")";
}

}  // namespace cli

namespace {

int runScene(const Options& o) {
  if (!o.out.empty()) ensureDir(o.out, "--out");
  if (!o.figures.empty()) ensureDir(o.figures, "--figures");
  // Into core once for the run, once for its files.
  Progress progress(!o.quiet, 0);
  const SceneRun run = runSceneFile(o.scene, setOverrides(o), listen(o, progress));
  progress.done();
  const Scene& sc = run.loaded.scene;
  const RunResult& r = run.result;
  if (!o.out.empty()) writeRunFiles(run, o.out);
  if (!o.figures.empty()) {
    ensureGui();
    const auto stems = renderRunFigures(sc, run.sim->samples(), o.figures);
    if (!o.quiet)
      std::fprintf(stderr, "figures: %zu written to %s (%s ...)\n", stems.size(),
                   o.figures.c_str(), stems.empty() ? "" : stems.front().c_str());
  }
  if (!o.quiet) {
    for (const auto& e : r.expectations) std::printf("%s\n", expectationLine(e, r.metrics).c_str());
    int passed = 0;
    for (const auto& e : r.expectations) passed += e.known && e.passed;
    std::printf("%s: %s (%d/%zu expectations, %d steps of %g s, %.3f s wall)\n", sc.name.c_str(),
                r.passed ? "passed" : "FAILED", passed, r.expectations.size(), run.sim->steps(), sc.dt,
                run.sim->wallTime());
  }
  return r.passed ? 0 : 1;
}

// ---------------------------------------------------------------------------------------
// Sweeps: scenes built in core/io (scene_source), run by core/sim's runner.

int runSweep(const Options& o) {
  const SceneSource src = readSceneSource(o.scene);
  if (o.out.empty()) throw Error("--sweep needs --out DIR for sweep.csv");
  const std::vector<SweepChoice> combos = sweepCombinations(o.sweeps);
  std::vector<std::string> warnings;
  const std::vector<Scene> scenes = sweepScenes(src, setOverrides(o), o.sweeps, combos, &warnings);
  if (!o.quiet)
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  ensureDir(o.out, "--out");
  if (!o.figures.empty()) ensureDir(o.figures, "--figures");

  // The metric to plot must exist: one step of the first combination names them all.
  const std::string metricSel = o.sweep_metric.empty() ? "final_r_*" : o.sweep_metric;
  {
    Simulation probe(scenes.front());
    probe.step();
    const Metrics pm = probe.metrics();
    // An empty selection of a metric that appears later shows up as a figure with no panels.
    if (selectMetrics(metricSel, pm).empty() && !metricAppearsLater(metricSel)) {
      std::string known;
      for (const auto& [k, v] : pm) known += (known.empty() ? "" : ", ") + k;
      throw Error("--sweep-metric " + metricSel + ": no such metric (known: " + known + ")");
    }
  }

  SweepOptions so;
  Progress progress(!o.quiet, double(scenes.size()), "runs");
  so.finished = [&](size_t, const RunResult&, SweepProgress p) { progress(double(p.finished)); };
  const SweepOutcome out = runSweep(scenes, so);
  progress.done();
  const std::vector<RunResult>& results = out.runs;
  for (size_t i = 0; i < results.size(); ++i)
    if (!results[i].error.empty())
      throw Error(o.scene + ": sweep run " + std::to_string(i + 1) + " (" + sweepLabel(o.sweeps, combos[i]) +
                  ") failed: " + results[i].error);

  std::vector<std::string> selected;
  for (const RunResult& r : results)
    for (const std::string& k : selectMetrics(metricSel, r.metrics))
      if (std::find(selected.begin(), selected.end(), k) == selected.end()) selected.push_back(k);
  std::sort(selected.begin(), selected.end());
  writeFileAtomic(o.out + "/sweep.csv", sweepCsv(o.sweeps, combos, results, sweepColumns(results, selected)));

  if (!o.figures.empty()) {
    ensureGui();
    const SweepFigure fig = sweepFigure(scenes.front().name, metricSel, o.sweeps, combos, results, out.done, selected);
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
    std::string line = "run " + std::to_string(i + 1) + "/" + std::to_string(results.size()) + " " +
                       sweepLabel(o.sweeps, combos[i]) + ": " + (results[i].passed ? "passed" : "FAILED");
    for (const auto& e : results[i].expectations)
      if (!(e.known && e.passed)) line += "; " + expectationLine(e, results[i].metrics);
    std::printf("%s\n", line.c_str());
  }
  if (!o.quiet)
    std::printf("sweep: %zu/%zu runs passed, %u threads, %.2f s wall\n", passed, results.size(), out.workers,
                out.wall_s);
  return passed == results.size() ? 0 : 1;
}

}  // namespace

std::string cli::usage() {
  // The FORMAT list is the trajectory format table's (a new format is one entry there).
  std::string names;
  for (const std::string& f : trajectoryFormats()) names += (names.empty() ? "" : ", ") + f;
  std::string u = kUsageTemplate;
  u.replace(u.find("@FORMATS@"), 9, names);
  return u;
}

int runHeadless(const std::vector<std::string>& args) {
  try {
    const Options o = parseArgs(args);
    if (o.help) {
      std::printf("%s", usage().c_str());
      return 0;
    }
    if (!o.replay.empty()) return cli::runReplay(o);
    if (o.scene.empty()) throw Error("no scene file given (see --help)");
    if (!o.exercise.empty()) return cli::runExercise(o);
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
