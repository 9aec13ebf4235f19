#include "core/io/scene_source.h"

#include "core/io/atomic_file.h"

namespace dal {

SceneSource readSceneSource(const std::string& path) {
  SceneSource src;
  src.path = path;
  src.json = parseSceneText(readFile(path, kMaxSceneBytes), path, &src.warnings);
  return src;
}

SceneSource sceneSource(const Scene& scene, const std::string& name) {
  return {name, nlohmann::json::parse(sceneToJson(scene)), {}};
}

nlohmann::json withOverrides(const SceneSource& src, const Overrides& sets, const Overrides& extra) {
  nlohmann::json j = src.json;
  for (const auto& [p, v] : sets) applyOverride(j, p, v);
  for (const auto& [p, v] : extra) applyOverride(j, p, v);
  return j;
}

LoadResult buildScene(const SceneSource& src, const Overrides& sets, const Overrides& extra) {
  LoadResult r = parseSceneJson(withOverrides(src, sets, extra), src.path);
  r.warnings.insert(r.warnings.end(), src.warnings.begin(), src.warnings.end());  // after them, as parseScene
  return r;
}

std::vector<Scene> sweepScenes(const SceneSource& src, const Overrides& sets, const std::vector<SweepAxis>& axes,
                               const std::vector<SweepChoice>& combos, std::vector<std::string>* warnings) {
  std::vector<Scene> out;
  out.reserve(combos.size());
  const nlohmann::json base = withOverrides(src, sets);
  for (const SweepChoice& c : combos) {
    Overrides extra;
    for (size_t k = 0; k < axes.size(); ++k) extra.push_back({axes[k].path, axes[k].values[c[k]]});
    LoadResult lr;
    try {
      nlohmann::json j = base;
      for (const auto& [p, v] : extra) applyOverride(j, p, v);
      lr = parseSceneJson(j, src.path);
    } catch (const Error& e) {
      std::string at;
      for (const auto& [p, v] : extra) at += (at.empty() ? "" : ", ") + p + "=" + v;
      throw Error(std::string(e.what()) + " (sweep combination " + at + ")");
    }
    if (out.empty() && warnings) {
      *warnings = lr.warnings;
      warnings->insert(warnings->end(), src.warnings.begin(), src.warnings.end());
    }
    out.push_back(std::move(lr.scene));
  }
  return out;
}

namespace {

struct KeyWords {
  const char* key;
  const char* unit;
  const char* meaning;
  const char* range;  ///< what the reader accepts (it checks; this is for the reader)
};
// Units and meanings of the scene keys, from resources/docs/scene_schema.md. Where a key means
// two things, the entry names both (threshold: d_T of the obstacle task, q_T of a joint).
constexpr KeyWords kKeys[] = {
    {"dt", "s", "control period (Euler step, 2.27)", "> 0"},
    {"duration", "s", "length of the run", "> 0, at most 1e7 steps of dt"},
    {"time", "s", "when the fault starts", ">= 0"},
    {"reduction", "", "fraction of the joint velocity bound a partial torque fault takes away: 0.5 = 50 %", "in [0, 1]"},
    {"arm", "", "arm index", "0 or 1 (an arm of the scene)"},
    {"joint", "", "joint index in the arm", "a joint of the arm"},
    {"gain", "1/s", "task gain: K_R (relative), K (absolute), k_a* (obstacle, 5.6), k_q (fault tolerance, 6.12-6.14)", ">= 0"},
    {"priority", "", "level of the task: 1 = highest (3.26)", "integer >= 1"},
    {"enabled", "", "the task is executed", "true or false"},
    {"threshold", "m or rad", "activation threshold: d_T of the obstacle task (5.6), q_T of a joint (5.9)", "d_T > 0; q_T strictly inside q_L, low <= high"},
    {"limit", "rad", "joint limits q_L the joint-limit task keeps (5.9)", "low < high"},
    {"h", "", "repulsive gain h_i of a joint (H in 5.9)", "> 0"},
    {"k", "", "k_i as the thesis lists it (informative)", "any (informative)"},
    {"speed", "m/s", "path speed", "> 0"},
    {"period", "s", "time of one circle", "> 0"},
    {"phase", "rad", "start angle on the circle", "any"},
    {"radius", "m", "radius", "> 0"},
    {"width", "m", "width", "> 0"},
    {"height", "m", "height", "> 0"},
    {"length", "m", "link length", "> 0"},
    {"x", "m", "base x", "any"},
    {"y", "m", "base y", "any"},
    {"theta", "rad", "base angle", "any"},
    {"angle", "rad", "rotation about z", "any"},
    {"velocity", "rad/s", "joint velocity bound", "> 0"},
    {"density", "kg/m^2", "mass per area of a movable obstacle", "> 0"},
    {"q0", "rad", "initial joint positions", "inside the joint limits"},
    {"damping", "", "DLS damping k (3.11)", ">= 0"},
    {"rank_tolerance", "", "singular values below it count as zero (3.10, 5.15)", "> 0"},
    {"filter_threshold", "", "sigma_0 of the filtered pseudo-inverse (3.10)", ">= 0"},
    {"filter_damping", "", "lambda_max of the filtered pseudo-inverse (3.10)", "> 0"},
    {"solver", "", "pinv, dls (3.11) or sns (3.21)", "\"pinv\", \"dls\" or \"sns\""},
    {"hierarchy", "", "successive (3.26, 4.15) or recursive projection", "\"successive\" or \"recursive\""},
    {"wrench", "", "exact or identity psi term of the relative Jacobian (4.5-4.8)", "\"exact\" or \"identity\""},
    {"supervisor", "", "supervisory priority switching (5.16, 5.17)", "true or false"},
    {"fault_gain_off", "", "k_q = 0 once a fault is active (6.4)", "true or false"},
};

const KeyWords* wordsOf(const std::string& key) {
  for (const KeyWords& k : kKeys)
    if (key == k.key) return &k;
  return nullptr;
}

bool shortNumbers(const nlohmann::json& v) {
  if (!v.is_array() || v.empty() || v.size() > 16) return false;
  for (const auto& e : v)
    if (!e.is_number()) return false;
  return true;
}

void collect(const nlohmann::json& v, const std::string& path, const std::string& key,
             std::vector<SceneParameter>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      collect(*it, path.empty() ? it.key() : path + "." + it.key(), it.key(), out);
  } else if (v.is_array() && !shortNumbers(v)) {
    for (size_t i = 0; i < v.size(); ++i) collect(v[i], path + "[" + std::to_string(i) + "]", key, out);
  } else if (!v.is_null()) {
    SceneParameter p{path, v.dump(), "", "", ""};
    if (const KeyWords* w = wordsOf(key)) {
      p.unit = w->unit;
      p.meaning = w->meaning;
      p.range = w->range;
    }
    out.push_back(std::move(p));
  }
}

}  // namespace

std::vector<SceneParameter> sceneParameters(const SceneSource& src) {
  std::vector<SceneParameter> out;
  if (!src.json.is_object()) return out;
  static const char* kLeftOut[] = {"schema", "name", "title", "description", "notes", "lesson",
                                   "expectations", "comparisons", "sweeps"};
  for (auto it = src.json.begin(); it != src.json.end(); ++it) {
    bool skip = false;
    for (const char* k : kLeftOut) skip |= it.key() == k;
    if (!skip) collect(*it, it.key(), it.key(), out);
  }
  return out;
}

std::vector<SceneParameter> sceneParameters(const Scene& scene) {
  if (scene.arms.empty()) return {};  // the window before its first scene
  return sceneParameters(sceneSource(scene, scene.name));
}

std::vector<std::string> splitSweepValues(const std::string& what, const std::string& list) {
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
    if (v.empty()) throw Error(what + ": empty value in '" + list + "'");
  return out;
}

}  // namespace dal
