// Every shipped URDF (each arm of a multi-arm one) and the general-joint test arm, imported
// by core/io/urdf_io, against Orocos KDL built from the same file by kdl_parser: the tip
// pose and the geometric Jacobian (base frame, reference point at the tip) at random
// configurations, to 1e-12.
#include <QtTest>

#include <filesystem>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <urdf_parser/urdf_parser.h>

#include "core/io/atomic_file.h"
#include "core/io/urdf_io.h"
#include "core/kinematics/chain.h"
#include "tests/common/kdl_chain.h"

using namespace dal;

namespace {

struct Arm {
  std::string file, base, tip;
};

std::vector<Arm> arms() {
  std::vector<Arm> out;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(DAL_ROBOTS_DIR))
    if (isUrdfPath(e.path().string())) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  files.push_back(std::string(DAL_URDF_TEST_DIR) + "/odd_axes.urdf");
  for (const auto& f : files) {
    const UrdfSummary s = summarizeUrdf(f);
    for (const auto& tip : s.arm_tips) out.push_back({f, s.default_base, tip});
  }
  return out;
}

}  // namespace

class TestUrdfKdl : public QObject {
  Q_OBJECT
 private slots:
  void importMatchesKdlParser() {
    std::mt19937 rng(23);
    int n_files = 0;
    for (const Arm& a : arms()) {
      RobotModel m;
      try {
        m = importUrdf(a.file, {a.base, a.tip});
      } catch (const Error& e) {
        QFAIL(e.what());
      }
      const urdf::ModelInterfaceSharedPtr um = urdf::parseURDF(readFile(a.file));
      QVERIFY(um);
      KDL::Tree tree;
      QVERIFY(kdl_parser::treeFromUrdfModel(*um, tree));
      KDL::Chain chain;
      QVERIFY(tree.getChain(a.base, a.tip, chain));
      QCOMPARE(int(chain.getNrOfJoints()), m.dof());
      const auto [maxPose, maxJac] = dal::testing::kdlDifference(m, chain, rng, 300);
      const std::string label = std::filesystem::path(a.file).filename().string() + " " + a.base + " -> " + a.tip;
      qInfo("%-44s %2d joints: kdl_parser max |dT| %.2e, max |dJ| %.2e", label.c_str(), m.dof(), maxPose, maxJac);
      QVERIFY2(maxPose < 1e-12 && maxJac < 1e-12, label.c_str());
      ++n_files;
    }
    QVERIFY(n_files >= 7);  // baxter x2, jaco2, lwr4plus, panda, ur5e, odd_axes
  }
};

QTEST_APPLESS_MAIN(TestUrdfKdl)
#include "test_urdf_kdl.moc"
