#pragma once
// Internal to the headless runner (app/headless*.cpp): parsed options and shared helpers.
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/scene_io.h"
#include "core/io/scene_run.h"
#include "core/io/scene_source.h"
#include "core/sim/simulation.h"

namespace dal::cli {

struct Options {
  bool help = false, quiet = false, force = false;
  std::string scene;
  std::optional<std::string> duration;  ///< seconds, as typed (applied as sim.duration)
  std::string out, figures;
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::pair<std::string, std::string>> compares;  ///< --compare: run B's overrides
  std::string comparison;  ///< --comparison: one of the scene's comparisons, by label or number
  std::vector<SweepAxis> sweeps;
  std::string sweep_metric;
  std::string export_format;
  double rate = 100;                    ///< Hz
  std::string robot;
  std::string replay;
  std::optional<double> max_drift;      ///< m
  bool skip_unreadable_visuals = false;  ///< URDFs: go on without visuals whose meshes cannot be read
  std::string exercise;                  ///< --exercise: one of the lesson's exercises, by number or label
};

/// --set, then --duration (as sim.duration): the overrides every run of this command starts from.
Overrides setOverrides(const Options& o);
/// The scene's JSON after setOverrides(o) (what --compare's variant starts from).
nlohmann::json sceneJsonWithSets(const SceneSource& src, const Options& o);
/// setOverrides(o), then `extra`, applied and parsed, so every error names the JSON path.
LoadResult buildScene(const SceneSource& src, const Options& o, const Overrides& extra = {});
/// Whole string is a finite number.
bool isNumber(const std::string& s, double& v);
/// Creates `dir` (and parents); throws dal::Error naming the option and the directory.
void ensureDir(const std::string& dir, const std::string& option);

/// Progress on a terminal only, and only once a run has taken more than a second.
class Progress {
 public:
  Progress(bool enabled, double total, const char* unit = "s");
  ~Progress() { done(); }
  void operator()(double t);
  /// t of `total` (a run's duration, known once its scene is built).
  void operator()(double t, double total);
  void done();

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  double total_;
  const char* unit_;
  Clock::time_point start_ = Clock::now();
  bool shown_ = false;
};

/// The warnings of a run's scene once built (unless --quiet), its progress on `progress`.
RunListener listen(const Options& o, Progress& progress);
/// "PASS max_path_error = 0.01 (max 0.1)", or the FAIL line naming the known metrics.
std::string expectationLine(const ExpectationResult& e, const Metrics& m);
/// A QGuiApplication on the offscreen platform (figures need fonts, never a display).
void ensureGui();

int runExport(const Options& o);
/// --compare / --comparison (app/compare.cpp).
int runCompare(const Options& o);
int runReplay(const Options& o);
/// --exercise (app/headless_exercise.cpp): runs the scene and grades one of its lesson's exercises.
int runExercise(const Options& o);

/// The headless --help text; its FORMAT list is the trajectory format table's.
std::string usage();

}  // namespace dal::cli
