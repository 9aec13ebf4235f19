// URDF import: the shipped Baxter / LWR4+ / JACO2 URDFs give the chains of their JSON files,
// general joints (any axis, fixed joints between) have a Jacobian that matches finite
// differences, the planar sub-chain finder recovers the hand-made planar models, scenes
// name URDF arms, and bad files are refused naming the file, the element and the problem.
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <random>
#include <set>

#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/io/urdf_io.h"
#include "core/io/hardware.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/planar_subchain.h"
#include "core/export/robot_export.h"
#include "tests/common/chain_checks.h"
#include "tests/common/error_text.h"

using namespace dal;
using dal::testing::errorOf;

namespace {

const std::string kRobots = DAL_ROBOTS_DIR;
const std::string kData = DAL_TEST_DATA_DIR;

using dal::testing::randomQ;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// Largest difference of end-effector pose, Jacobian and (with `frames`) joint positions
/// between two models of one arm over random configurations.
double chainDifference(const RobotModel& a, const RobotModel& b, int trials, unsigned seed, bool frames = true) {
  std::mt19937 rng(seed);
  ChainData da, db;
  double worst = 0;
  for (int t = 0; t < trials; ++t) {
    const auto q = randomQ(a, rng);
    kinematics(a, Pose::Identity(), q.data(), da);
    kinematics(b, Pose::Identity(), q.data(), db);
    worst = std::max(worst, (da.ee.matrix() - db.ee.matrix()).cwiseAbs().maxCoeff());
    worst = std::max(worst, (Eigen::MatrixXd(da.J) - Eigen::MatrixXd(db.J)).cwiseAbs().maxCoeff());
    for (int i = 0; frames && i < a.dof(); ++i)  // frames[n]: the flange of a DH model, the tip link of a URDF
      worst = std::max(worst, (da.frames[i].translation() - db.frames[i].translation()).cwiseAbs().maxCoeff());
  }
  return worst;
}

/// The same for the end-effector pose and the Jacobian only.
double endEffectorDifference(const RobotModel& a, const RobotModel& b, int trials, unsigned seed) {
  return chainDifference(a, b, trials, seed, false);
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

  // The makers' Baxter (tests/data/urdf/baxter_description, shaped like Rethink's file: 48
  // joints, 15 movable, five leaves below each wrist): two arms, each joint once.
  void makersBaxterIsTwoArms() {
    const std::string urdf = kData + "/urdf/baxter_description/urdf/baxter.urdf";
    const UrdfSummary sum = summarizeUrdf(urdf);
    QCOMPARE(int(sum.links.size()), 49);
    QCOMPARE(sum.arm_tips, (std::vector<std::string>{"left_gripper", "right_gripper"}));
    QCOMPARE(sum.arm_leaves[0], (std::vector<std::string>{"left_gripper", "left_hand_accelerometer", "left_hand_camera",
                                                          "left_hand_camera_axis", "left_hand_range"}));
    QCOMPARE(int(sum.arm_leaves[1].size()), 5);
    QVERIFY2(has(sum.default_error, "2 arms") && has(sum.default_error, "left_gripper, right_gripper"),
             sum.default_error.c_str());
    UrdfReport report;
    const std::vector<RobotModel> arms = importUrdfArms(urdf, {}, &report);
    QCOMPARE(int(arms.size()), 2);
    std::set<std::string> names;
    for (const RobotModel& m : arms)
      for (const JointSpec& j : m.joints) names.insert(j.name);
    QCOMPARE(int(names.size()), 14);
    QCOMPARE(arms[0].joints.front().name, std::string("left_s0"));
    QCOMPARE(arms[1].joints.back().name, std::string("right_w2"));
    // head_pan (velocity 10000 rad/s in the published file) is on no arm: listed, not checked.
    QCOMPARE(report.off_chain, (std::vector<std::string>{"head_pan (revolute)"}));
    QVERIFY(report.skipped_visuals.empty());
    // The chain to the gripper is the shipped Baxter model's, and the mesh visuals were read.
    for (int a = 0; a < 2; ++a) {
      const RobotModel ref = loadRobotModel(a ? "baxter_right" : "baxter_left");
      // The DH model's frames sit elsewhere on the joint axes than the URDF's origins: only
      // the gripper pose and the Jacobian must agree.
      const double diff = endEffectorDifference(arms[a], ref, 300, 5);
      qInfo("%s fixture chain vs %s.json: max |d| (gripper pose, J) %.2e", sum.arm_tips[a].c_str(), ref.id.c_str(), diff);
      QVERIFY(diff < 1e-9);
      int meshes = 0;
      for (const Visual& v : arms[a].visuals) meshes += !v.mesh.empty();
      QCOMPARE(meshes, 3);  // torso, pedestal, upper shoulder
    }
  }

  // A replay takes the arms whose joints the file has and says which chains it used.
  void replayPicksTheArmsTheFileDrives() {
    const std::string urdf = kData + "/urdf/baxter_description/urdf/baxter.urdf";
    ReplayRobot r = replayRobot(urdf);
    QCOMPARE(int(r.arms.size()), 2);
    Trajectory right;
    for (const JointSpec& j : r.arms[1].joints) right.joint_names.push_back(j.name);
    r.pick(right);
    QCOMPARE(int(r.models.size()), 1);
    QCOMPARE(r.models[0].joints.front().name, std::string("right_s0"));
    std::string notes;
    for (const auto& n : r.notes) notes += n + "\n";
    qInfo("%s", notes.c_str());
    QVERIFY2(has(notes, "chain used: base -> right_gripper (right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, "
                        "right_w2); the arm's other leaves, same joints: right_hand_accelerometer"), notes.c_str());
    QVERIFY2(has(notes, "arm not in the file, left alone: base -> left_gripper"), notes.c_str());
    QVERIFY2(has(notes, "joints on no arm, left alone: head_pan (revolute)"), notes.c_str());
    // Both arms, right columns first: the models follow the file.
    Trajectory both = right;
    for (const JointSpec& j : r.arms[0].joints) both.joint_names.push_back(j.name);
    r.pick(both);
    QCOMPARE(int(r.models.size()), 2);
    QCOMPARE(r.models[0].joints.front().name, std::string("right_s0"));
    // A file with neither arm complete: every arm, so the mismatch names them all.
    Trajectory neither;
    neither.joint_names = {"left_s0", "right_s0"};
    r.pick(neither);
    QCOMPARE(int(r.models.size()), 2);
    QVERIFY(!checkReplay(neither, r.models).joints_match);
  }

  // Panda with the hand: the fingers are prismatic (one mimics the other), off the chain.
  void pandaFingersAreLeftAlone() {
    const std::string urdf = kData + "/urdf/panda_hand.urdf";
    const UrdfSummary sum = summarizeUrdf(urdf);
    QCOMPARE(sum.default_tip, std::string("panda_hand_tcp"));
    QCOMPARE(sum.arm_leaves[0], (std::vector<std::string>{"panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"}));
    UrdfReport report;
    const RobotModel m = importUrdf(urdf, {}, {}, &report);
    QCOMPARE(m.dof(), 7);
    QCOMPARE(report.off_chain, (std::vector<std::string>{"panda_finger_joint1 (prismatic)",
                                                         "panda_finger_joint2 (prismatic, mimics panda_finger_joint1)"}));
    // To panda_link8 it is the shipped Panda; the TCP is 0.1034 m further along joint 7's axis.
    const RobotModel to8 = importUrdf(urdf, {"", "panda_link8"});
    const RobotModel shipped = importUrdf(kRobots + "/panda.urdf");
    QVERIFY(chainDifference(to8, shipped, 200, 9) < 1e-12);
    std::mt19937 rng(11);
    ChainData dt, d8;
    double worst = 0;
    for (int t = 0; t < 200; ++t) {
      const auto q = randomQ(m, rng);
      forwardKinematics(m, Pose::Identity(), q.data(), dt);
      forwardKinematics(to8, Pose::Identity(), q.data(), d8);
      worst = std::max(worst, (dt.ee.translation() - d8.ee * Vec3(0, 0, 0.1034)).norm());
    }
    qInfo("panda_hand_tcp vs panda_link8 + 0.1034 z: max %.2e m", worst);
    QVERIFY(worst < 1e-12);
    // Asked for, a finger's chain is refused by its prismatic joint.
    const std::string e = errorOf([&] { importUrdf(urdf, {"", "panda_leftfinger"}); });
    QVERIFY2(has(e, "panda_finger_joint1") && has(e, "prismatic"), e.c_str());
  }

  void jointsOffTheChainAreListedNotRefused() {
    for (const auto& [file, listed, refused] :
         {std::tuple{"prismatic.urdf", "slide (prismatic)", "prismatic"},
          std::tuple{"mimic.urdf", "follower (revolute, mimics j1)", "mimics joint 'j1'"}}) {
      const std::string path = kData + "/urdf_bad/" + file;
      UrdfReport report;
      const RobotModel m = importUrdf(path, {}, {}, &report);
      QCOMPARE(m.dof(), 1);
      QCOMPARE(report.off_chain, std::vector<std::string>{listed});
      const std::string e = errorOf([&] { importUrdf(path, {"", "c"}); });
      QVERIFY2(has(e, path) && has(e, refused), e.c_str());
    }
  }

  void aModelNeverHoldsAJointTwice() {
    RobotModel m = loadRobotModel("lwr4plus");
    m.joints[3].name = m.joints[1].name;
    const std::string e = errorOf([&] { validate(m, "twice"); });
    QVERIFY2(has(e, "twice.joints[3]") && has(e, m.joints[1].name) && has(e, "joints[1]"), e.c_str());
    // Two arms below one shared waist joint cannot be two models of one robot.
    QTemporaryDir d;
    const std::string path = d.filePath("waist.urdf").toStdString();
    std::ofstream(path) << "<robot name=\"waist\"><link name=\"base\"/><link name=\"w\"/><link name=\"l\"/><link name=\"r\"/>\n"
        "      <joint name=\"waist\" type=\"revolute\"><parent link=\"base\"/><child link=\"w\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n"
        "      <joint name=\"left_1\" type=\"revolute\"><parent link=\"w\"/><child link=\"l\"/><origin xyz=\"0 0.2 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n"
        "      <joint name=\"right_1\" type=\"revolute\"><parent link=\"w\"/><child link=\"r\"/><origin xyz=\"0 -0.2 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>";
    const std::string w = errorOf([&] { importUrdfArms(path); });
    QVERIFY2(has(w, "joint 'waist'") && has(w, "'l'") && has(w, "'r'"), w.c_str());
  }

  // A mesh missing from a package that is there: the file is named, with the path tried.
  void missingMeshInAFoundPackage() {
    const std::string pkg = kData + "/urdf/baxter_description";
    const std::string urdf = pkg + "/urdf/baxter_missing_mesh.urdf";
    const std::string e = errorOf([&] { importUrdf(urdf, {"", "left_gripper"}); });
    qInfo("%s", e.c_str());
    QVERIFY2(has(e, "link 'torso'") && has(e, "file not found: " + pkg + "/meshes/torso/base_link.DAE") &&
                 has(e, "package 'baxter_description' found at " + pkg) && !has(e, "not found at or above"),
             e.c_str());
    // A package that is nowhere is still said to be missing.
    const std::string xml = "<robot name=\"p\"><link name=\"a\"/><link name=\"b\"><visual><geometry>\n"
        "      <mesh filename=\"package://no_such_package/m.obj\"/></geometry></visual></link>\n"
        "      <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>";
    const std::string p = errorOf([&] { parseUrdf(xml, "inline", kData + "/urdf"); });
    QVERIFY2(has(p, "package 'no_such_package' not found at or above"), p.c_str());
  }

  // Going on without unreadable visuals: listed, the body drawn as the chain's cylinder;
  // bad numbers in a visual are refused all the same.
  void goOnWithoutUnreadableVisuals() {
    const std::string urdf = kData + "/urdf/baxter_description/urdf/baxter_missing_mesh.urdf";
    UrdfReport report;
    const RobotModel m = importUrdf(urdf, {"", "left_gripper"}, {.skip_unreadable_visuals = true}, &report);
    QCOMPARE(int(report.skipped_visuals.size()), 1);
    QVERIFY2(has(report.skipped_visuals[0], "meshes/torso/base_link.DAE"), report.skipped_visuals[0].c_str());
    const RobotModel clean = importUrdf(kData + "/urdf/baxter_description/urdf/baxter.urdf", {"", "left_gripper"});
    QCOMPARE(m.visuals.size(), clean.visuals.size());  // the torso mesh's place taken by one cylinder
    QVERIFY(chainDifference(m, clean, 20, 1) == 0);
    const Visual& stand_in = m.visuals.back();
    QVERIFY(stand_in.kind == Visual::Kind::Cylinder && stand_in.body == 0 && stand_in.mesh.empty());
    qInfo("stand-in for the torso: length %.6f m (base -> left_s0), radius %.3f m", stand_in.size.z(), stand_in.size.x());
    QVERIFY(std::abs(stand_in.size.z() - m.mount.translation().norm()) < 1e-12);
    // Its axis runs from frames[0] back to the base origin.
    const Vec3 end = m.mount * (stand_in.pose * Vec3(0, 0, 0.5 * stand_in.size.z()));
    const Vec3 other = m.mount * (stand_in.pose * Vec3(0, 0, -0.5 * stand_in.size.z()));
    QVERIFY(std::min(end.norm(), other.norm()) < 1e-12);
    // garbage.stl: read and refused by Assimp, skipped the same way.
    UrdfReport r2;
    importUrdf(kData + "/urdf_bad/unreadable_mesh.urdf", {}, {.skip_unreadable_visuals = true}, &r2);
    QVERIFY(r2.skipped_visuals.size() == 1 && has(r2.skipped_visuals[0], "garbage.stl") &&
            has(r2.skipped_visuals[0], "cannot be read"));
    const std::string xml = "<robot name=\"p\"><link name=\"a\"/><link name=\"b\"><visual><geometry><box size=\"20 1 1\"/></geometry></visual></link>\n"
        "      <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint></robot>";
    const std::string e = errorOf([&] { parseUrdf(xml, "inline", ".", {}, {.skip_unreadable_visuals = true}); });
    QVERIFY2(has(e, "box size"), e.c_str());
  }

  // A scene's URDF arm says "skip_unreadable_visuals"; it is written back and read again.
  void sceneArmSkipsUnreadableVisuals() {
    const std::string urdf = kData + "/urdf/baxter_description/urdf/baxter_missing_mesh.urdf";
    nlohmann::json j = {{"schema", "dualarm-lab/scene/1"},
                        {"name", "missing_mesh"},
                        {"arms",
                         {{{"name", "A"}, {"robot", urdf}, {"chain", {{"tip", "left_gripper"}}}, {"q0", std::vector<double>(7, 0.0)}},
                          {{"name", "B"}, {"robot", "lwr4plus"}, {"q0", {0, 0.5, 0, -1, 0, 0.5, 0}}}}},
                        {"tasks", {{{"type", "relative"}, {"priority", 1}, {"gain", 10}, {"target", "initial"}}}},
                        {"sim", {{"dt", 0.01}, {"duration", 0.1}}}};
    const std::string e = errorOf([&] { parseSceneJson(j, "missing.json"); });
    QVERIFY2(has(e, "arms[0].robot") && has(e, "base_link.DAE") && has(e, "\"skip_unreadable_visuals\": true"),
             e.c_str());
    dal::skipUnreadableVisuals(j);
    QVERIFY(j["arms"][0].value("skip_unreadable_visuals", false) && !j["arms"][1].contains("skip_unreadable_visuals"));
    const LoadResult lr = parseSceneJson(j, "missing.json");
    QCOMPARE(int(lr.skipped_visuals.size()), 1);
    QVERIFY(std::any_of(lr.warnings.begin(), lr.warnings.end(),
                        [](const std::string& w) { return has(w, "visual left out") && has(w, "base_link.DAE"); }));
    QVERIFY(lr.scene.arms[0].urdf_skip_unreadable_visuals);
    const std::string text = sceneToJson(lr.scene);
    QVERIFY(has(text, "\"skip_unreadable_visuals\": true"));
    QVERIFY(parseScene(text, "again.json").scene.arms[0] == lr.scene.arms[0]);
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
