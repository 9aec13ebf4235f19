// Fuzz target: URDF text -> parseUrdf (urdfdom, then the chain import), with the default
// chain and no mesh directory. Only dal::Error may escape; an imported model must pass
// validate and give a finite tip pose and Jacobian at q = 0.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/io/urdf_io.h"
#include "core/kinematics/chain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 20)) return 0;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  dal::RobotModel m;
  try {
    m = dal::parseUrdf(xml, "fuzz/robot.urdf", "");
    dal::validate(m, "fuzz/robot.urdf");
  } catch (const dal::Error&) {
    return 0;
  }
  std::vector<double> q(m.dof(), 0.0);
  dal::ChainData d;
  dal::kinematics(m, dal::Pose::Identity(), q.data(), d);
  if (!d.ee.matrix().allFinite() || !Eigen::MatrixXd(d.J).allFinite()) {
    std::fprintf(stderr, "non-finite tip pose or Jacobian at q = 0\n");
    std::abort();
  }
  return 0;
}
