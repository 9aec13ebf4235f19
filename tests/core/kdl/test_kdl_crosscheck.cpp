// Every robot model file against Orocos KDL built from the same DH rows: FK pose and the
// end-effector Jacobian (base frame, reference point at the end-effector), plus finite
// differences of FK against the analytic Jacobian (Pinocchio's test idea: two paths agree).
#include <QtTest>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <random>

#include "core/io/robot_io.h"
#include "core/kinematics/chain.h"
#include "tests/common/kdl_chain.h"

using namespace dal;

namespace {
using dal::testing::kdlChain;
using dal::testing::toKdl;
using dal::testing::randomQ;

}  // namespace

class TestKdlCrosscheck : public QObject {
  Q_OBJECT
 private slots:
  void fkAndJacobianMatchKdl() {
    std::mt19937 rng(11);
    for (const std::string& id : knownRobots()) {
      const RobotModel m = loadRobotModel(id);
      const KDL::Chain chain = kdlChain(m);
      QCOMPARE(int(chain.getNrOfJoints()), m.dof());
      const auto [maxPose, maxJac] = dal::testing::kdlDifference(m, chain, rng, 200);
      qInfo("%-20s KDL max |dT| %.2e, max |dJ| %.2e", id.c_str(), maxPose, maxJac);
      QVERIFY2(maxPose < 1e-9 && maxJac < 1e-9, id.c_str());
    }
  }

  void jacobianMatchesFiniteDifferences() {
    std::mt19937 rng(5);
    const double h = 1e-6;
    for (const std::string& id : knownRobots()) {
      const RobotModel m = loadRobotModel(id);
      const double maxErr = dal::testing::finiteDifferenceJacobianError(m, rng, 200, h);
      qInfo("%-20s finite differences max |dJ| %.2e", id.c_str(), maxErr);
      QVERIFY2(maxErr < 1e-6, id.c_str());
    }
  }

  // hardware.md: Baxter's s0 joint sits at (0.0640, +-0.2590, 0.1296) in the torso, rotated
  // Rz(+-pi/4), and the arm's first DH frame is the s0 joint frame.
  void baxterShoulderWhereTheUrdfPutsIt() {
    for (const auto& [id, y, yaw] : {std::tuple{"baxter_left", 0.2590, M_PI / 4},
                                     std::tuple{"baxter_right", -0.2590, -M_PI / 4}}) {
      const RobotModel m = loadRobotModel(id);
      ChainData d;
      const std::vector<double> q(7, 0.3);
      forwardKinematics(m, Pose::Identity(), q.data(), d);
      QVERIFY((d.frames[0].translation() - Vec3(0.0640, y, 0.1296)).norm() < 1e-4);
      QVERIFY(std::abs(planarAngle(d.frames[0]) - yaw) < 1e-4);
      // The same point through KDL: the tip of the mount segment.
      const KDL::Chain chain = kdlChain(m);
      KDL::ChainFkSolverPos_recursive fk(chain);
      KDL::JntArray jq(7);
      KDL::Frame F;
      QCOMPARE(fk.JntToCart(jq, F, 1), 0);
      QVERIFY((Vec3(F.p.x(), F.p.y(), F.p.z()) - Vec3(0.0640, y, 0.1296)).norm() < 1e-4);
      // The s1 axis (frame 1) is 0.069 out and 0.27035 up from s0, whatever s0 is.
      const Vec3 r = d.frames[0].inverse() * d.frames[1].translation();
      QVERIFY(std::abs(std::hypot(r.x(), r.y()) - 0.069) < 1e-12 && std::abs(r.z() - 0.27035) < 1e-12);
    }
  }
};

QTEST_APPLESS_MAIN(TestKdlCrosscheck)
#include "test_kdl_crosscheck.moc"
