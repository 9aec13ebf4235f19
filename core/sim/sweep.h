#pragma once
// Parameter sweeps (issue 23): every combination of some scene values, run in parallel, each
// run reduced to the catalogue's per-run quantities. The headless --sweep and the window's
// sweep dialog both run this, so the same values give the same rows bit for bit. The scenes
// come built (core/io/scene_source.h applies the values to the scene's JSON): the runner
// knows nothing of file formats.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/sim/simulation.h"

namespace dal {

// SweepAxis: core/model/scene.h (a scene file suggests sweeps).

/// Index into each axis's values; every combination of them, the first axis slowest and the
/// last fastest (an odometer), as the rows of sweep.csv.
using SweepChoice = std::vector<size_t>;
std::vector<SweepChoice> sweepCombinations(const std::vector<SweepAxis>& axes);

/// "faults[0].time=0.5 faults[0].reduction=0.8": a combination as a label.
std::string sweepLabel(const std::vector<SweepAxis>& axes, const SweepChoice& c);

/// Progress of a running sweep, as the callbacks see it.
struct SweepProgress {
  size_t finished = 0, total = 0;
};

struct SweepOptions {
  unsigned workers = 0;  ///< threads, the caller's included (0: one per core)
  /// Called once per finished run (on a worker thread, one call at a time): its index.
  std::function<void(size_t index, const RunResult& result, SweepProgress)> finished;
  /// Checked by every worker about every 1 % of a run (at most 1000 steps apart); true stops
  /// them all (unfinished runs keep done = false). Read, never written, by the runner.
  const std::atomic<bool>* cancel = nullptr;
  /// Called first on each worker thread (the caller's included), e.g. to lower its priority
  /// so a window drawing beside the sweep keeps its frame rate.
  std::function<void()> worker_start;
};

struct SweepOutcome {
  std::vector<RunResult> runs;  ///< one per scene, in the scenes' order
  std::vector<bool> done;       ///< the run finished (false: cancelled before or during it)
  unsigned workers = 0;
  double wall_s = 0;
  bool cancelled = false;
};

/// Runs every scene to its duration exactly as a single headless run does (the same
/// Simulation, report on: the r_i metrics need it), checked against its expectations. A run
/// that throws keeps its message in RunResult::error.
SweepOutcome runSweep(const std::vector<Scene>& scenes, const SweepOptions& options = {});

/// Metric names a selection picks from m: NAME, or every metric starting with PREFIX for
/// "PREFIX*".
std::vector<std::string> selectMetrics(const std::string& selection, const Metrics& m);
/// Metrics that appear only once something happens (a limit violation, a fault): a selection
/// of them is taken on trust before the runs.
bool metricAppearsLater(const std::string& selection);

/// The columns of sweep.csv after run, the axes and passed: the sweep table's metrics of the
/// catalogue, then `selected`, then every metric of the sweep table's per-joint families the
/// runs have.
std::vector<std::string> sweepColumns(const std::vector<RunResult>& runs, const std::vector<std::string>& selected);
/// sweep.csv: one row per combination (%.17g, empty where a metric is missing or not finite),
/// numbered 1, 2, ... or, given `index`, by index[i] + 1 (the finished runs of a cancelled one).
std::string sweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepChoice>& combos,
                     const std::vector<RunResult>& runs, const std::vector<std::string>& columns,
                     const std::vector<size_t>* index = nullptr);

/// A figure of a sweep: per metric, the value against the first axis, one line per value of
/// the second (with three or more axes, the first value of the others).
struct SweepSeries {
  std::string label;
  std::vector<double> x, y;  ///< same size; NaN y values are gaps
  std::vector<size_t> run;   ///< the combination each point is (index into the runs)
};
struct SweepPanel {
  std::string metric;         ///< as the metrics map spells it
  std::string title, ylabel;  ///< the catalogue's words for it
  std::vector<SweepSeries> series;
};
struct SweepFigure {
  std::string title, xlabel;
  /// Names of the first axis's values when they are not all numbers (x is then 0, 1, ...).
  std::vector<std::string> x_categories;
  std::vector<SweepPanel> panels;
};
/// `done` may be shorter than runs or hold false: those points are left out (a figure that
/// fills in as runs finish).
SweepFigure sweepFigure(const std::string& sceneName, const std::string& selection,
                        const std::vector<SweepAxis>& axes, const std::vector<SweepChoice>& combos,
                        const std::vector<RunResult>& runs, const std::vector<bool>& done,
                        const std::vector<std::string>& metrics);

}  // namespace dal
