#pragma once
// One headless run of a scene file (issue 25 point 4): built with its overrides, run to its
// duration, judged against its expectations, and written out as trajectory.csv and
// summary.json. The app parses the command line and hands the run here once, then the
// files once; a comparison's two runs and an exercise's run are SceneRuns too.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/scene_source.h"
#include "core/sim/simulation.h"

namespace dal {

struct SceneRun {
  std::string source;  ///< the scene file
  std::string name = "run";  ///< how an error names the run ("run B (pinv)")
  Overrides sets;      ///< applied to it, in order (--set, then --duration as sim.duration)
  LoadResult loaded;   ///< the scene built with them, and the load warnings
  std::unique_ptr<Simulation> sim;
  RunResult result;
};

/// What a caller hears of a run while it goes: the scene once built (its warnings shown
/// before a long run, not after), then the simulated time t of duration T now and then.
struct RunListener {
  std::function<void(const LoadResult&)> loaded;
  std::function<void(double t, double T)> progress;
};

/// Reads `source`, applies `sets` and runs the scene to its duration. Throws dal::Error
/// naming the file (and, for a step that fails, the time it failed at).
SceneRun runSceneFile(const std::string& source, const Overrides& sets, const RunListener& listener = {});
/// Runs an already built scene (a comparison's variant): `run.source`, `run.sets` and
/// `run.loaded` set.
void runBuilt(SceneRun& run, const RunListener& listener = {});

/// summary.json of a run: the scene, its overrides, the catalogue's summary table, the
/// expectations and every metric; non-finite numbers are null.
nlohmann::ordered_json runSummaryJson(const SceneRun& run);
/// trajectory.csv and summary.json (`summary`, else runSummaryJson) in `dir`, each atomically.
void writeRunFiles(const SceneRun& run, const std::string& dir, const nlohmann::ordered_json* summary = nullptr);

/// A number for JSON output: null when it is not finite.
nlohmann::ordered_json jsonNumber(double v);

}  // namespace dal
