#pragma once
// Scenes built with overrides (issue 25 point 4): a scene's JSON, then `--set` values, then
// a sweep's or a comparison's, parsed once at the end so every error names the path the file
// uses. The headless mode and the window's sweep both build their scenes here.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/io/scene_io.h"
#include "core/sim/sweep.h"

namespace dal {

/// PATH=VALUE pairs, in the order they are applied (as applyOverride reads them).
using Overrides = std::vector<std::pair<std::string, std::string>>;

/// A scene as JSON, before any override.
struct SceneSource {
  std::string path;  ///< the file, or the name errors start with
  nlohmann::json json;
  /// What the text parse found (keys written twice), worded as parseScene words them;
  /// buildScene and sweepScenes add them to the scene's own warnings.
  std::vector<std::string> warnings;
};

/// Reads a scene file (at most kMaxSceneBytes) through the one JSON reader
/// (parseSceneText): syntax errors as parseScene words them (line, column, NaN hints), keys
/// written twice in `warnings`, as in the window.
SceneSource readSceneSource(const std::string& path);
/// The scene in memory (the window's, edits included), through sceneToJson.
SceneSource sceneSource(const Scene& scene, const std::string& name);

/// `src` with `sets`, then `extra`, applied (throws dal::Error naming the path).
nlohmann::json withOverrides(const SceneSource& src, const Overrides& sets, const Overrides& extra = {});
/// The same, parsed.
LoadResult buildScene(const SceneSource& src, const Overrides& sets, const Overrides& extra = {});

/// The scenes of a sweep, one per combination (sweepCombinations order), every one built
/// before any runs so a bad value stops the sweep at once; the error names the combination.
/// `warnings` receives the first combination's load warnings.
std::vector<Scene> sweepScenes(const SceneSource& src, const Overrides& sets, const std::vector<SweepAxis>& axes,
                               const std::vector<SweepChoice>& combos, std::vector<std::string>* warnings = nullptr);

/// A value of a scene a sweep (or --set) can change: its path, its current value as JSON
/// text, and its unit, meaning (with the equation) and accepted range from the schema (empty
/// when the schema gives none; the scene reader is what checks the range).
struct SceneParameter {
  std::string path, value, unit, meaning, range;
};
/// Every scalar (and short numeric list, as one value) of the scene's JSON, in file order;
/// names, titles, notes, lessons, expectations and suggestions are left out.
std::vector<SceneParameter> sceneParameters(const SceneSource& src);
/// The same of a scene in memory; none for a scene that cannot be written (no arms yet).
std::vector<SceneParameter> sceneParameters(const Scene& scene);

/// Splits a sweep's value list at commas outside brackets and quotes ([1,2] stays one
/// value); throws dal::Error starting with `what` on an empty value.
std::vector<std::string> splitSweepValues(const std::string& what, const std::string& list);

}  // namespace dal
