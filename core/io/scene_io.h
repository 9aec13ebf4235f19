#pragma once
// Scene files (scenes/*.json, schema "dualarm-lab/scene/1", documented with units in
// resources/docs/scene_schema.md): parse and validate (scene_reader.cpp), write
// (scene_writer.cpp), the headless --set overrides and comparison variants
// (scene_overrides.cpp); each task type's own fields are read and written in
// scene_task_fields.cpp. The JSON is read by the one reader (json_reader.h), whose scene
// policy warns about unknown and duplicate keys.
//
// Every error is a dal::Error "<source>: <json path>: <problem>" or
// "<source>: <json path> must be ...", with paths like `arms[1].links[2].length`; the same
// path syntax addresses a value in applyOverride.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model/scene.h"

namespace dal {

inline constexpr const char* kSceneSchema = "dualarm-lab/scene/1";
/// Largest scene file loadScene reads; real scenes are a few kB.
inline constexpr size_t kMaxSceneBytes = 4u << 20;

struct LoadResult {
  Scene scene;
  /// Non-fatal findings, each "<source>: <json path>: <problem>", e.g. unknown keys.
  std::vector<std::string> warnings;
  /// Visuals of URDF arms left out ("skip_unreadable_visuals"), each naming the URDF, the
  /// link, the mesh and the path tried; also among the warnings.
  std::vector<std::string> skipped_visuals;
};

/// Sets "skip_unreadable_visuals": true on every URDF arm of a scene's JSON (arms whose
/// "robot" ends in .urdf): what the headless --skip-unreadable-visuals and the window's
/// offer to go on do before parsing.
void skipUnreadableVisuals(nlohmann::json& sceneJson);

/// Parses scene text; `source_name` (normally the file path) prefixes every message and its
/// directory anchors relative robot file paths. Throws dal::Error on any invalid input.
LoadResult parseScene(const std::string& text, const std::string& source_name);

/// The JSON step alone, for callers that apply overrides before parsing: syntax errors are
/// worded as parseScene words them (line, column, NaN hint) and keys written twice in one
/// object are appended to `warnings` ("<source>: sim.dt: duplicate key ...").
nlohmann::json parseSceneText(const std::string& text, const std::string& source_name,
                              std::vector<std::string>* warnings = nullptr);

/// Same as parseScene, from already-parsed JSON (e.g. after applyOverride).
LoadResult parseSceneJson(const nlohmann::json& j, const std::string& source_name);

/// Reads (at most kMaxSceneBytes) and parses a scene file.
LoadResult loadScene(const std::string& path);

/// Pretty JSON in schema key order. Arms that use a robot file are written as its id plus
/// the scene's overrides, never as an inlined model. parseScene(sceneToJson(s)) == s for
/// every scene that came from parseScene.
std::string sceneToJson(const Scene& s);

/// Validates, then writes sceneToJson(s) with writeFileAtomic.
void saveScene(const Scene& s, const std::string& path);

/// Headless `--set PATH=VALUE`: sets the value at PATH (e.g. `controller.damping`,
/// `tasks[2].gain`, `arms[1].links[2].length`, `faults[0].time`). VALUE is read as JSON if
/// it parses (3, true, [1,2], "x"), else as a plain string. Missing objects on the way
/// are created; array indices must exist. Throws dal::Error naming the path when it is
/// malformed, runs through a non-object or past an array's end, or names a key the
/// scene format does not know (or does not use at that place).
/// `option` starts every message ("--set tasks[9].gain: ...", "--compare ...").
void applyOverride(nlohmann::json& sceneJson, const std::string& path, const std::string& value,
                   const std::string& option = "--set");

/// A comparison's variant of a scene (issue 15): `sceneJson` (the scene's file, after any
/// --set) with the comparison's overrides applied as applyOverride applies them, parsed,
/// then the comparison's own expectations, if it has any, in place of the scene's. The
/// variant has no comparisons of its own. Throws dal::Error as applyOverride and
/// parseSceneJson do, messages starting with `option`.
LoadResult parseVariant(const nlohmann::json& sceneJson, const Comparison& comparison,
                        const std::string& source_name, const std::string& option = "--compare");
/// The same from a scene in memory (the GUI's, edits included), through sceneToJson.
Scene variantOf(const Scene& scene, const Comparison& comparison, const std::string& source_name);
/// Why `comparison` cannot make a variant of `scene` as it stands now, or "" when it can. An
/// edit (a target drag leaves one waypoint) can take away what a comparison sets; the scene
/// still opens and keeps it as written, and this says why it cannot run.
std::string comparisonProblem(const Scene& scene, const Comparison& comparison);

/// "tasks[2].enabled=false, controller.wrench=identity": the overrides that change the run
/// (expectation overrides are left out), for legends and summaries.
std::string overridesLabel(const std::vector<std::pair<std::string, std::string>>& set);

}  // namespace dal
