// Fuzz target: robot model JSON -> parseRobotModel (+ validate, writer round trip, forward
// kinematics at the zero pose). Only dal::Error and nlohmann's parse errors may escape the
// parser; a model that parses must be accepted again from robotModelToJson and give a
// finite end-effector pose.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/io/robot_io.h"
#include "core/kinematics/chain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 20)) return 0;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  dal::RobotModel m;
  try {
    m = dal::parseRobotModel(j, "fuzz/robot.json");
    dal::validate(m, "fuzz/robot.json");
  } catch (const dal::Error&) {
    return 0;
  }
  try {
    const dal::RobotModel again = dal::parseRobotModel(dal::robotModelToJson(m), "fuzz/again");
    if (!(again == m)) {
      std::fprintf(stderr, "robotModelToJson/parseRobotModel round trip changed the model\n");
      std::abort();
    }
  } catch (const dal::Error& e) {
    std::fprintf(stderr, "parseRobotModel refused robotModelToJson's output: %s\n", e.what());
    std::abort();
  }
  if (m.dof() > 0 && m.dof() <= dal::kMaxArmDof) {
    std::vector<double> q(m.dof(), 0.0);
    dal::ChainData d;
    dal::kinematics(m, dal::Pose::Identity(), q.data(), d);
    if (!d.ee.matrix().allFinite()) {
      std::fprintf(stderr, "non-finite end-effector pose at q = 0\n");
      std::abort();
    }
  }
  return 0;
}
