#include "core/io/urdf_io.h"

// A scene around an arm imported from a URDF (File > Import robot): a new pair of it, or it
// as arm B of the current scene; reading the URDF itself is urdf_io.cpp's.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/kinematics/planar_subchain.h"

namespace dal {

namespace fs = std::filesystem;

Scene sceneWithUrdfArm(const Scene& current, const std::string& urdf, const UrdfChain& chain, bool new_pair,
                       const UrdfOptions& options, UrdfReport* report) {
  using nlohmann::json;
  const std::string file = fs::absolute(urdf).lexically_normal().string();
  const RobotModel full = importUrdf(file, chain, options, report);
  json arm = {{"robot", file}};
  if (options.skip_unreadable_visuals) arm["skip_unreadable_visuals"] = true;
  if (!chain.base.empty() || !chain.tip.empty()) {
    arm["chain"] = json::object();
    if (!chain.base.empty()) arm["chain"]["base"] = chain.base;
    if (!chain.tip.empty()) arm["chain"]["tip"] = chain.tip;
  }
  const std::vector<double> hold = defaultHold(full);
  if (new_pair) {
    json a = arm, b = arm;
    a["name"] = "A";
    b["name"] = "B";
    a["q0"] = b["q0"] = hold;
    a["base"] = {{"xyz", {0, 0, 0}}, {"rpy", {0, 0, 0}}};
    b["base"] = {{"xyz", {1.0, 0, 0}}, {"rpy", {0, 0, M_PI}}};
    const json sc = {{"schema", "dualarm-lab/scene/1"},
                     {"name", full.id + "_pair"},
                     {"title", "Two " + full.id + " arms imported from " + fs::path(file).filename().string()},
                     {"arms", {a, b}},
                     {"tasks", {{{"type", "relative"}, {"priority", 1}, {"gain", 10}, {"target", "initial"}}}},
                     {"sim", {{"dt", 0.01}, {"duration", 10}}}};
    return parseScene(sc.dump(), file + " (new pair)").scene;
  }
  json sc = json::parse(sceneToJson(current));
  if (!sc.contains("arms") || !sc["arms"].is_array() || sc["arms"].empty())
    throw Error("the current scene has no arm to pair the imported one with");
  json& arms = sc["arms"];
  json b = arm;
  b["name"] = arms.size() > 1 ? arms[1].value("name", std::string("B")) : std::string("B");
  if (arms.size() > 1 && arms[1].contains("base")) b["base"] = arms[1]["base"];
  if (current.space() == Space::Planar) {
    const auto found = findPlanarSubchains(full, hold, file);
    if (found.empty())
      throw Error(file + ": no two joints of " + full.id + " have parallel axes at the held configuration, "
                  "so it has no planar sub-chain for a planar scene");
    const PlanarCandidate& best = found.front();
    json joints = json::array(), q0 = json::array();
    for (int j : best.joints) {
      joints.push_back(full.joints[j].name);
      q0.push_back(hold[j]);
    }
    b["planar"] = {{"joints", joints}};
    b["q0"] = q0;
  } else {
    b["q0"] = hold;
  }
  if (arms.size() > 1) arms[1] = b;
  else arms.push_back(b);
  return parseScene(sc.dump(), file + " (imported into " + current.name + ")").scene;
}

}  // namespace dal
