// URDF import: the shipped Baxter / LWR4+ / JACO2 URDFs give the chains of their JSON files,
// general joints (any axis, fixed joints between) have a Jacobian that matches finite
// differences, the planar sub-chain finder recovers the hand-made planar models, scenes
// name URDF arms, and bad files are refused naming the file, the element and the problem.
#include <QtTest>

#include <random>

#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/io/urdf_io.h"
#include "core/io/hardware.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/planar_subchain.h"
#include "tests/common/chain_checks.h"
#include "tests/common/error_text.h"

using namespace dal;
using dal::testing::errorOf;

namespace {

const std::string kRobots = DAL_ROBOTS_DIR;
const std::string kData = DAL_TEST_DATA_DIR;

using dal::testing::randomQ;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Largest difference of end-effector pose, joint positions and Jacobian between two
/// models of one arm over random configurations.
double chainDifference(const RobotModel& a, const RobotModel& b, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  ChainData da, db;
  double worst = 0;
  for (int t = 0; t < trials; ++t) {
    const auto q = randomQ(a, rng);
    kinematics(a, Pose::Identity(), q.data(), da);
    kinematics(b, Pose::Identity(), q.data(), db);
    worst = std::max(worst, (da.ee.matrix() - db.ee.matrix()).cwiseAbs().maxCoeff());
    worst = std::max(worst, (Eigen::MatrixXd(da.J) - Eigen::MatrixXd(db.J)).cwiseAbs().maxCoeff());
    for (int i = 0; i < a.dof(); ++i)  // frames[n]: the flange of a DH model, the tip link of a URDF
      worst = std::max(worst, (da.frames[i].translation() - db.frames[i].translation()).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

class TestUrdf : public QObject {
  Q_OBJECT
 private slots:
  void shippedUrdfsGiveTheJsonChains() {
    for (const auto& [urdf, tip, json] : {std::tuple{"lwr4plus.urdf", "", "lwr4plus"},
                                          std::tuple{"jaco2.urdf", "", "jaco2"},
                                          std::tuple{"baxter.urdf", "left_gripper", "baxter_left"},
                                          std::tuple{"baxter.urdf", "right_gripper", "baxter_right"}}) {
      const RobotModel u = importUrdf(kRobots + "/" + urdf, {"", tip});
      const RobotModel j = loadRobotModel(json);
      QCOMPARE(u.dof(), j.dof());
      for (int i = 0; i < j.dof(); ++i) {
        QCOMPARE(u.joints[i].name, j.joints[i].name);
        QCOMPARE(u.joints[i].continuous, j.joints[i].continuous);
        QCOMPARE(u.joints[i].velocity, j.joints[i].velocity);
        if (!j.joints[i].continuous) {
          QCOMPARE(u.joints[i].lower, j.joints[i].lower);
          QCOMPARE(u.joints[i].upper, j.joints[i].upper);
        }
      }
      const double diff = chainDifference(u, j, 500, 3);
      qInfo("%-14s %-14s vs %-13s max |d| (pose, frames, J) %.2e", urdf, tip, json, diff);
      QVERIFY2(diff < 1e-12, json);
      QVERIFY(!u.visuals.empty());
    }
  }

  void multiArmUrdfNeedsATip() {
    const std::string e = errorOf([] { importUrdf(kRobots + "/baxter.urdf"); });
    QVERIFY2(has(e, "baxter.urdf") && has(e, "left_gripper, right_gripper") && has(e, "choose the tip"), e.c_str());
    const auto arms = importUrdfArms(kRobots + "/baxter.urdf");
    QCOMPARE(int(arms.size()), 2);
    QCOMPARE(arms[0].joints[0].name, std::string("left_s0"));
    QCOMPARE(arms[1].joints[0].name, std::string("right_s0"));
  }

  void generalJointsMatchFiniteDifferences() {
    const RobotModel m = importUrdf(kData + "/urdf/odd_axes.urdf", {"", "tool"});
    QCOMPARE(m.dof(), 5);
    QVERIFY(m.joints[2].continuous && std::isinf(m.joints[2].lower));
    QCOMPARE(m.joints[2].velocity, 3.0);
    // The default tip is the longer branch's leaf (5 movable joints against 1).
    QCOMPARE(importUrdf(kData + "/urdf/odd_axes.urdf").dof(), 5);
    std::mt19937 rng(7);
    const double worst = dal::testing::finiteDifferenceJacobianError(m, rng, 200);
    qInfo("odd_axes: finite differences max |dJ| %.2e", worst);
    QVERIFY(worst < 1e-6);
    // Visuals: base box, l1 cylinder, the mesh as its bounding cylinder (0.6 long after the
    // z scale 2, radius half the 0.1 x 0.06 diagonal), l3 sphere, the camera box on l3's body.
    QCOMPARE(int(m.visuals.size()), 5);
    const Visual& mesh = m.visuals[2];
    qInfo("mesh cylinder r %.6f length %.6f", mesh.size.x(), mesh.size.z());
    QVERIFY(mesh.kind == Visual::Kind::Cylinder && has(mesh.mesh, "block.obj"));
    // Assimp keeps vertices in floats.
    QVERIFY(std::abs(mesh.size.z() - 0.6) < 1e-6 && std::abs(mesh.size.x() - 0.5 * std::hypot(0.1, 0.06)) < 1e-6);
    QCOMPARE(mesh.body, 2);
    QCOMPARE(m.visuals[4].body, 3);
  }

  void jsonRoundTripOfGeneralJoints() {
    const RobotModel m = importUrdf(kData + "/urdf/odd_axes.urdf");
    RobotModel back = parseRobotModel(robotModelToJson(m), "back");
    QVERIFY(chainDifference(m, back, 50, 1) < 1e-12);
  }

  void planarFinderRecoversTheHandMadeModels() {
    struct Case {
      const char* urdf;
      const char* tip;
      const char* planar;
    };
    for (const Case& c : {Case{"lwr4plus.urdf", "", "lwr4plus_planar"}, Case{"baxter.urdf", "left_gripper", "baxter_left_planar"},
                          Case{"baxter.urdf", "right_gripper", "baxter_right_planar"}}) {
      const RobotModel full = importUrdf(kRobots + "/" + c.urdf, {"", c.tip});
      const RobotModel ref = loadRobotModel(c.planar);
      const auto found = findPlanarSubchains(full, ref.hardware->fixed, c.urdf);
      QVERIFY2(!found.empty(), c.planar);
      const PlanarCandidate& best = found.front();
      QVERIFY2(best.one_plane, c.planar);
      QCOMPARE(best.joints, ref.hardware->joint_map);
      QCOMPARE(best.model.hardware->joint_map, ref.hardware->joint_map);
      for (int i = 0; i < ref.dof(); ++i) QVERIFY(std::abs(best.model.dh[i].a - ref.dh[i].a) < 1e-12);
      // Full FK of the hardware joints = plane * planar FK, at random planar q.
      std::mt19937 rng(17);
      ChainData dp, df;
      double worst = 0;
      for (int t = 0; t < 500; ++t) {
        const auto q = randomQ(best.model, rng);
        forwardKinematics(best.model, Pose::Identity(), q.data(), dp);
        const auto qf = toHardwareJoints(best.model, q.data());
        forwardKinematics(full, Pose::Identity(), qf.data(), df);
        worst = std::max(worst, (best.model.hardware->plane * dp.ee.translation() - df.ee.translation()).norm());
      }
      qInfo("%-20s finder joints %d %d %d, full FK vs plane * planar FK max %.2e m", c.planar, best.joints[0],
            best.joints[1], best.joints[2], worst);
      QVERIFY(worst < 1e-12);
      QVERIFY(best.model.hardware->plane.isApprox(ref.hardware->plane, 1e-9));
    }
  }

  void planarFinderOnPublishedArms() {
    // UR5e: shoulder_lift, elbow and wrist_1 are parallel at any configuration; their links
    // move in planes 0.1333 m apart (d4), so the set comes as a parallel-plane candidate.
    auto logCandidates = [](const char* robot, const RobotModel& m, const auto& found) {
      for (const auto& k : found) {
        std::string names;
        for (int j : k.joints) names += m.joints[j].name + " ";
        qInfo("%s: %s one plane %d offset %.4f", robot, names.c_str(), int(k.one_plane), k.plane_offset);
      }
    };
    const RobotModel ur = importUrdf(kRobots + "/ur5e.urdf");
    const auto c = findPlanarSubchains(ur, defaultHold(ur), "ur5e.urdf");
    QVERIFY(!c.empty());
    logCandidates("ur5e", ur, c);
    bool found = false;
    for (const auto& k : c)
      if (k.joints == std::vector<int>{1, 2, 3}) {
        found = true;
        qInfo("ur5e 2/3/4: one plane %d, offset %.4f m", int(k.one_plane), k.plane_offset);
        QVERIFY(!k.one_plane && k.plane_offset > 0.03);
      }
    QVERIFY(found);
    const RobotModel panda = importUrdf(kRobots + "/panda.urdf");
    const auto p = findPlanarSubchains(panda, defaultHold(panda), "panda.urdf");
    QVERIFY(!p.empty());
    logCandidates("panda", panda, p);
    // Axes that are not parallel are refused by name.
    const std::string e = errorOf([&] { planarSubchain(panda, {0, 1}, defaultHold(panda), "panda.urdf"); });
    QVERIFY2(has(e, "panda_joint2") && has(e, "not parallel"), e.c_str());
  }

  void sceneNamesAUrdfArm() {
    const std::string scene = kData + "/headless/urdf_baxter_planar.json";
    const LoadResult lr = loadScene(scene);
    const Scene& s = lr.scene;
    QCOMPARE(int(s.arms.size()), 2);
    QVERIFY(s.arms[0].model.hardware && s.arms[0].model.planar);
    QCOMPARE(s.arms[0].planar_joints, (std::vector<std::string>{"left_s1", "left_e1", "left_w1"}));
    QVERIFY(isUrdfPath(s.arms[0].model.hardware->robot));
    // The same planar models as the hand-made files.
    const RobotModel ref = loadRobotModel("baxter_left_planar");
    for (int i = 0; i < 3; ++i) QVERIFY(std::abs(s.arms[0].model.dh[i].a - ref.dh[i].a) < 1e-12);
    // Written back, it reads the same.
    const LoadResult again = parseScene(sceneToJson(s), scene);
    QVERIFY(again.scene.arms[0] == s.arms[0]);
    QVERIFY(again.scene.arms[1] == s.arms[1]);
  }

  void importIntoAScene() {
    // A new pair of UR5e arms: spatial, both arms the URDF's chain, joint names the URDF's.
    const Scene cur = loadScene(kData + "/headless/two_arm_line.json").scene;
    const Scene pair = sceneWithUrdfArm(cur, kRobots + "/ur5e.urdf", {}, true);
    QCOMPARE(int(pair.arms.size()), 2);
    QVERIFY(pair.space() == Space::Spatial);
    QCOMPARE(pair.arms[1].model.joints[0].name, std::string("shoulder_pan_joint"));
    // Into a planar scene: arm B becomes the Panda's best planar sub-chain (joints 2, 4, 6).
    const Scene mixed = sceneWithUrdfArm(cur, kRobots + "/panda.urdf", {}, false);
    QVERIFY(mixed.space() == Space::Planar && mixed.arms[1].model.hardware);
    QCOMPARE(mixed.arms[1].planar_joints, (std::vector<std::string>{"panda_joint2", "panda_joint4", "panda_joint6"}));
    QVERIFY(mixed.arms[0] == cur.arms[0]);
    const std::string e = errorOf([&] { sceneWithUrdfArm(cur, kData + "/urdf_bad/loop.urdf", {}, false); });
    QVERIFY2(has(e, "loop.urdf") && has(e, "loop"), e.c_str());
  }

  void badFilesNameFileElementAndProblem() {
    struct Bad {
      const char* file;
      std::vector<const char*> words;
    };
    const std::vector<Bad> cases = {
        {"not_xml.urdf", {"not a valid URDF"}},
        {"no_robot.urdf", {"not a valid URDF", "robot"}},
        {"loop.urdf", {"link 'a'", "two joints", "loop"}},
        {"missing_limit.urdf", {"not a valid URDF", "elbow"}},
        {"nan_origin.urdf", {"elbow", "nan", "origin"}},
        {"absurd_offset.urdf", {"elbow", "origin", "absurd"}},
        {"absurd_limit.urdf", {"elbow", "<limit>", "absurd"}},
        {"zero_velocity.urdf", {"elbow", "velocity"}},
        {"prismatic.urdf", {"slide", "prismatic"}},
        {"mimic.urdf", {"follower", "mimics"}},
        {"too_many_joints.urdf", {"more than 12 movable joints"}},
        {"missing_mesh.urdf", {"link 'b'", "none.stl", "not found"}},
        {"unreadable_mesh.urdf", {"link 'b'", "garbage.stl", "cannot be read"}},
    };
    for (const Bad& b : cases) {
      const std::string path = kData + "/urdf_bad/" + b.file;
      const std::string e = errorOf([&] { importUrdf(path); });
      qInfo("%s", e.c_str());
      QVERIFY2(has(e, path), b.file);
      for (const char* w : b.words) QVERIFY2(has(e, w), (std::string(b.file) + ": " + e).c_str());
    }
    const std::string odd = kData + "/urdf/odd_axes.urdf";
    std::string e = errorOf([&] { importUrdf(odd, {"l3", "side"}); });
    QVERIFY2(has(e, "no chain from base link 'l3' to tip link 'side'"), e.c_str());
    e = errorOf([&] { importUrdf(odd, {"", "nowhere"}); });
    QVERIFY2(has(e, "tip link 'nowhere'") && has(e, "no such"), e.c_str());
    e = errorOf([&] { importUrdf(kData + "/urdf_bad/missing.urdf"); });
    QVERIFY2(has(e, "missing.urdf"), e.c_str());
  }
};

QTEST_APPLESS_MAIN(TestUrdf)
#include "test_urdf.moc"
