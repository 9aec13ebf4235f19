#pragma once
// Inside the scene format (core/io/scene_io.h is its interface). What its four files share:
// the reader (scene_reader.cpp), the writer (scene_writer.cpp), the --set overrides and
// comparison variants (scene_overrides.cpp), and each task type's own fields, read and
// written side by side (scene_task_fields.cpp, kTaskFields).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/json_reader.h"
#include "core/io/scene_io.h"

namespace dal::scene_format {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// Enum spellings: one table per enum serves the reader, the writer and the messages.
constexpr Spelling<Shape> kShapes[] = {{"circle", Shape::Circle}, {"box", Shape::Box}};
constexpr Spelling<Path::Kind> kPathKinds[] = {{"hold", Path::Kind::Hold},
                                               {"line", Path::Kind::Line},
                                               {"circle", Path::Kind::Circle},
                                               {"waypoints", Path::Kind::Waypoints}};
constexpr Spelling<LimitRule> kLimitRules[] = {{"auto", LimitRule::Auto},
                                               {"projected", LimitRule::Projected},
                                               {"identity", LimitRule::Identity}};
constexpr Spelling<Solver> kSolvers[] = {
    {"pinv", Solver::Pinv}, {"dls", Solver::DLS}, {"sns", Solver::SNS}};
constexpr Spelling<Hierarchy> kHierarchies[] = {{"successive", Hierarchy::Successive},
                                                {"recursive", Hierarchy::Recursive}};
constexpr Spelling<Wrench> kWrenches[] = {{"exact", Wrench::Exact},
                                          {"identity", Wrench::Identity}};
constexpr Spelling<Redundancy> kRedundancies[] = {{"per_arm", Redundancy::PerArm},
                                                  {"coupled", Redundancy::Coupled}};
constexpr Spelling<Budget> kBudgets[] = {{"instant", Budget::Instant},
                                         {"sticky", Budget::Sticky}};
constexpr Spelling<LimitForm> kLimitForms[] = {{"rows", LimitForm::Rows},
                                               {"columns", LimitForm::Columns}};
constexpr Spelling<SnsComposition> kCompositions[] = {{"exact_levels", SnsComposition::ExactLevels},
                                                     {"printed", SnsComposition::Printed}};
constexpr Spelling<PseudoInverse> kPseudoInverses[] = {{"filtered", PseudoInverse::Filtered},
                                                      {"moore_penrose", PseudoInverse::MoorePenrose}};
constexpr Spelling<TimeLaw> kTimeLaws[] = {{"clock", TimeLaw::Clock}, {"scaled", TimeLaw::Scaled}};
constexpr Spelling<FaultSpec::Kind> kFaultKinds[] = {{"pljtf", FaultSpec::Kind::PLJTF},
                                                     {"locked", FaultSpec::Kind::Locked}};

/// The reader's context: the scene's JSON reader (unknown and duplicate keys are warnings,
/// so a hand-edited file still opens) and what reading the arms needs.
struct Ctx : JsonReader {
  explicit Ctx(const std::string& source);
  std::string dir;  ///< directory of the source, for relative robot paths
  std::vector<std::string> skipped_visuals;  ///< URDF visuals left out, with their messages
  Space space = Space::Planar;               ///< of the arms read so far (points are 2-D or 3-D)
};
/// The scene format's policy for the one JSON reader.
JsonPolicy scenePolicy();

// Reader pieces the task fields use (scene_reader.cpp).
Vec3 readPoint(Ctx& c, const json& v, const std::string& path);
Path readPath(Ctx& c, const json& j, const std::string& path);
CriticalJoint readCriticalJoint(Ctx& c, const json& j, const std::string& path);

// Writer pieces the task fields use (scene_writer.cpp).
ojson point(const Vec3& v, Space space);
ojson vec3(const Vec3& v);
ojson numbers(const std::vector<double>& v);
ojson writePath(const Path& p, Space space);

/// The fields of a task beyond type, priority, enabled and gain, by its type (kTaskFields).
void readTaskFields(Ctx& c, JsonObject& o, TaskSpec& t);
void writeTaskFields(const TaskSpec& t, Space space, ojson& j);

/// parseSceneJson, handing out the warnings as found (path, problem), also those seen before
/// an error: applyOverride's trial parse decides from them whether a key is known.
LoadResult parseWithFindings(const json& j, const std::string& source, std::vector<JsonFinding>* findings);

}  // namespace dal::scene_format
