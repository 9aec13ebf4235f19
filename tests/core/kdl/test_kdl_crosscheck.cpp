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

Pose fromKdl(const KDL::Frame& F) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()(r) = F.p(r);
  }
  return T;
}

std::vector<double> randomQ(const RobotModel& m, std::mt19937& rng) {
  std::vector<double> q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const JointSpec& j = m.joints[i];
    const double lo = j.continuous ? -M_PI : j.lower, hi = j.continuous ? M_PI : j.upper;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// Rotation vector of R_a R_b^T (small for nearby rotations).
Vec3 rotationDifference(const Mat3& Ra, const Mat3& Rb) {
  const Eigen::AngleAxisd aa(Ra * Rb.transpose());
  return aa.angle() * aa.axis();
}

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
      KDL::ChainFkSolverPos_recursive fk(chain);
      KDL::ChainJntToJacSolver jac(chain);
      KDL::JntArray q(m.dof());
      KDL::Frame F;
      KDL::Jacobian J(m.dof());
      ChainData d;
      double maxPose = 0, maxJac = 0;
      for (int trial = 0; trial < 200; ++trial) {
        const auto qv = randomQ(m, rng);
        for (int i = 0; i < m.dof(); ++i) q(i) = qv[i];
        QCOMPARE(fk.JntToCart(q, F), 0);
        QCOMPARE(jac.JntToJac(q, J), 0);
        kinematics(m, Pose::Identity(), qv.data(), d);
        maxPose = std::max(maxPose, (fromKdl(F).matrix() - d.ee.matrix()).cwiseAbs().maxCoeff());
        // KDL's twist rows are [v; omega] like ours.
        maxJac = std::max(maxJac, (J.data - Eigen::MatrixXd(d.J)).cwiseAbs().maxCoeff());
      }
      qInfo("%-20s KDL max |dT| %.2e, max |dJ| %.2e", id.c_str(), maxPose, maxJac);
      QVERIFY2(maxPose < 1e-9 && maxJac < 1e-9, id.c_str());
    }
  }

  void jacobianMatchesFiniteDifferences() {
    std::mt19937 rng(5);
    const double h = 1e-6;
    for (const std::string& id : knownRobots()) {
      const RobotModel m = loadRobotModel(id);
      ChainData d, dp, dm;
      double maxErr = 0;
      for (int trial = 0; trial < 200; ++trial) {
        const auto q = randomQ(m, rng);
        kinematics(m, Pose::Identity(), q.data(), d);
        for (int i = 0; i < m.dof(); ++i) {
          auto qp = q, qm = q;
          qp[i] += h;
          qm[i] -= h;
          forwardKinematics(m, Pose::Identity(), qp.data(), dp);
          forwardKinematics(m, Pose::Identity(), qm.data(), dm);
          const Vec3 v = (dp.ee.translation() - dm.ee.translation()) / (2 * h);
          const Vec3 w = rotationDifference(dp.ee.linear(), dm.ee.linear()) / (2 * h);
          maxErr = std::max({maxErr, (v - d.J.col(i).head<3>()).cwiseAbs().maxCoeff(),
                             (w - d.J.col(i).tail<3>()).cwiseAbs().maxCoeff()});
        }
      }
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
