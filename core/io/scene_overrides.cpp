#include "core/io/scene_format.h"
// Changes to a scene's JSON before it is parsed: the headless `--set PATH=VALUE` (and the
// window's Parameters dock), a comparison's variant, and the URDF arms' visuals left out.
// A path is written as the reader's messages write it (`tasks[2].gain`).

#include <cctype>

#include "core/io/nesting.h"
#include "core/io/urdf_io.h"

namespace dal {
namespace scene_format {
namespace {

struct Step {
  bool is_index = false;
  std::string key;
  size_t index = 0;
};

std::vector<Step> parseOverridePath(const std::string& path, const std::string& option) {
  const auto bad = [&](const std::string& why) -> Error {
    return Error(option + " " + path + ": malformed path (" + why +
                 "; expected e.g. controller.damping or tasks[2].gain)");
  };
  std::vector<Step> steps;
  size_t i = 0;
  const auto isKeyChar = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      if (steps.empty()) throw bad("must start with a key");
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) throw bad("unclosed or empty [ ]");
      const std::string digits = path.substr(i + 1, close - i - 1);
      for (char ch : digits)
        if (!std::isdigit(static_cast<unsigned char>(ch))) throw bad("index must be a number");
      if (digits.size() > 9) throw bad("index too large");
      steps.push_back({true, "", std::stoul(digits)});
      i = close + 1;
    } else {
      if (!steps.empty()) {
        if (path[i] != '.') throw bad("expected . or [ after a key or index");
        ++i;
      }
      const size_t start = i;
      while (i < path.size() && isKeyChar(path[i])) ++i;
      if (i == start) throw bad("empty key");
      steps.push_back({false, path.substr(start, i - start), 0});
    }
  }
  if (steps.empty()) throw bad("empty");
  return steps;
}

// True when `a` is `b` or one of b's ancestors (a JSON path prefix at a step boundary).
bool isPrefixPath(const std::string& a, const std::string& b) {
  if (b.compare(0, a.size(), a) != 0) return false;
  return b.size() == a.size() || b[a.size()] == '.' || b[a.size()] == '[';
}

}  // namespace
}  // namespace scene_format

using namespace scene_format;

void skipUnreadableVisuals(nlohmann::json& j) {
  if (!j.is_object() || !j.contains("arms") || !j["arms"].is_array()) return;
  for (json& a : j["arms"])
    if (a.is_object() && a.contains("robot") && a["robot"].is_string() && isUrdfPath(a["robot"].get<std::string>()))
      a["skip_unreadable_visuals"] = true;
}

void applyOverride(nlohmann::json& sceneJson, const std::string& path, const std::string& value,
                   const std::string& option) {
  const std::vector<Step> steps = parseOverridePath(path, option);
  checkJsonNesting(value, option + " " + path);
  json v = json::parse(value, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) v = value;

  json updated = sceneJson;
  json* cur = &updated;
  std::string at;
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    const bool last = k + 1 == steps.size();
    if (s.is_index) {
      if (!cur->is_array())
        throw Error(option + " " + path + ": " + at + " is " + std::string(cur->type_name()) +
                    ", not an array");
      if (s.index >= cur->size())
        throw Error(option + " " + path + ": " + idx(at, s.index) + " does not exist (" + at +
                    " has " + std::to_string(cur->size()) + " entries)");
      at = idx(at, s.index);
      cur = &(*cur)[s.index];
    } else {
      // Absent or null objects on the way are created: "object.radius=0.1" on "object": null.
      if (cur->is_null()) *cur = json::object();
      if (!cur->is_object())
        throw Error(option + " " + path + ": " + (at.empty() ? "the scene" : at) + " is " +
                    std::string(cur->type_name()) + ", not an object");
      at = member(at, s.key);
      if (!last && !cur->contains(s.key) && steps[k + 1].is_index)
        throw Error(option + " " + path + ": " + at + " does not exist");
      cur = &(*cur)[s.key];
    }
  }
  *cur = v;

  // Whether the format knows the key is decided by the parser itself: a trial parse that
  // warns about (a part of) this path means the override would be silently ignored.
  std::vector<JsonFinding> findings;
  try {
    parseWithFindings(updated, "--set", &findings);
  } catch (const Error&) {
    // Invalid values (or an unrelated problem) are reported by the caller's own parse.
  }
  for (const JsonFinding& f : findings)
    if (isPrefixPath(f.path, at) || isPrefixPath(at, f.path))
      throw Error(option + " " + path + ": " + f.path + f.problem.substr(0, f.problem.find(" (ignored)")));
  sceneJson = std::move(updated);
}

LoadResult parseVariant(const nlohmann::json& sceneJson, const Comparison& k,
                        const std::string& source_name, const std::string& option) {
  json j = sceneJson;
  // A variant is one run: the suggestions belong to the scene it came from.
  if (j.is_object()) {
    j.erase("comparisons");
    j.erase("sweeps");
  }
  for (const auto& [path, value] : k.set) applyOverride(j, path, value, option);
  LoadResult r = parseSceneJson(j, source_name);
  if (k.expectations) r.scene.expectations = *k.expectations;
  return r;
}

Scene variantOf(const Scene& s, const Comparison& k, const std::string& source_name) {
  return parseVariant(json::parse(sceneToJson(s)), k, source_name).scene;
}

std::string comparisonProblem(const Scene& s, const Comparison& k) {
  try {
    variantOf(s, k, s.name);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

std::string overridesLabel(const std::vector<std::pair<std::string, std::string>>& set) {
  std::string out;
  for (const auto& [path, value] : set) {
    // Expectations say what a run should do, not what it does: they name no run.
    if (path == "expectations" || path.rfind("expectations.", 0) == 0) continue;
    out += (out.empty() ? "" : ", ") + path + "=" + value;
  }
  return out;
}

}  // namespace dal
