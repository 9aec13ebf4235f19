// Robot model files: every shipped file loads and round-trips, bad files give errors that
// name the place, and each hardware-configured planar model reproduces its real robot.
#include <QtTest>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "tests/common/error_text.h"
#include "core/io/hardware.h"
#include "core/io/robot_io.h"
#include "core/kinematics/chain.h"

using namespace dal;
using nlohmann::json;

namespace {

using dal::testing::errorOf;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

json minimalRobot() {
  return json::parse(R"({
    "schema": "dualarm-lab/robot/1", "id": "tiny", "name": "tiny", "planar": false,
    "joints": [
      {"name": "j1", "dh": {"a": 0.1, "alpha": 1.5707963267948966, "d": 0.2}, "lower": -1, "upper": 1, "velocity": 1},
      {"name": "j2", "dh": {"a": 0.3}, "lower": -2, "upper": 2, "velocity": 1}
    ]})");
}

double randomIn(std::mt19937& rng, const JointSpec& j) {
  const double lo = j.continuous ? -M_PI : j.lower, hi = j.continuous ? M_PI : j.upper;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

class TestRobotIo : public QObject {
  Q_OBJECT
 private slots:
  void everyFileLoadsAndRoundTrips() {
    const auto ids = knownRobots();
    for (const char* id : {"jaco2", "lwr4plus", "baxter_left", "baxter_right", "lwr4plus_planar",
                           "baxter_left_planar", "baxter_right_planar", "jaco2_planar"})
      QVERIFY2(std::find(ids.begin(), ids.end(), id) != ids.end(), id);
    for (const std::string& id : ids) {
      const RobotModel m = loadRobotModel(id);
      QCOMPARE(m.id, id);
      QVERIFY2(!m.source.empty(), id.c_str());
      const RobotModel back = parseRobotModel(robotModelToJson(m), id + " (written back)");
      QVERIFY2(back.mount.isApprox(m.mount, 1e-14) && back.tool.isApprox(m.tool, 1e-14), id.c_str());
      RobotModel a = m, b = back;
      a.mount = b.mount = Pose::Identity();
      a.tool = b.tool = Pose::Identity();
      if (a.hardware) {
        QVERIFY(b.hardware);
        QVERIFY(b.hardware->plane.isApprox(a.hardware->plane, 1e-14));
        a.hardware->plane = b.hardware->plane = Pose::Identity();
      }
      QVERIFY2(a == b, id.c_str());
    }
    // By path as well as by id.
    QCOMPARE(loadRobotModel(robotsDir() + "/lwr4plus.json").dof(), 7);
    const RobotModel jaco = loadRobotModel("jaco2");
    QVERIFY(jaco.joints[0].continuous && !jaco.joints[1].continuous && jaco.joints[3].continuous);
    QCOMPARE(jaco.joints[1].velocity, 0.628);
    QCOMPARE(loadRobotModel("baxter_left").joints[4].velocity, 4.0);
  }

  void badFilesNameThePlace() {
    auto parse = [](const json& j) { return errorOf([&] { parseRobotModel(j, "bad.json"); }); };
    json j = minimalRobot();
    QVERIFY(parse(j).empty());

    j = minimalRobot();
    j["joints"][1]["lower"] = 3;
    std::string e = parse(j);
    QVERIFY2(contains(e, "bad.json") && contains(e, "joints[1]") && contains(e, "lower limit 3"), e.c_str());

    j = minimalRobot();
    j["joints"] = json::array();
    e = parse(j);
    QVERIFY2(contains(e, "joints") && contains(e, "no joints"), e.c_str());

    j = minimalRobot();
    j["joints"][0]["dh"]["a"] = "long";
    e = parse(j);
    QVERIFY2(contains(e, "joints[0].dh.a") && contains(e, "number"), e.c_str());

    j = minimalRobot();
    j["joints"][0]["uper"] = 1;
    e = parse(j);
    QVERIFY2(contains(e, "joints[0].uper") && contains(e, "unknown key"), e.c_str());

    j = minimalRobot();
    j["schema"] = "dualarm-lab/robot/9";
    QVERIFY(contains(parse(j), "bad.json: schema"));

    j = minimalRobot();
    j["joints"][1]["velocity"] = 0;
    QVERIFY(contains(parse(j), "joints[1].velocity"));

    j = minimalRobot();
    j["joints"][1]["name"] = "j1";
    QVERIFY(contains(parse(j), "used twice"));

    j = minimalRobot();
    j["hardware"] = {{"robot", "x"}, {"joint_map", {0, 5}}, {"fixed", {0, 0, 0}}};
    e = parse(j);
    QVERIFY2(contains(e, "hardware.joint_map[1]"), e.c_str());

    j = minimalRobot();
    j["planar"] = true;
    QVERIFY(contains(parse(j), "joints[0].dh"));  // alpha, d not zero

    // Robot files refuse keys they do not know (scene files warn): the same reader, another
    // policy. Notes and comments may annotate any object.
    j = minimalRobot();
    j["joints"][0]["comment"] = "shoulder";
    j["joints"][0]["dh"]["note"] = "from the data sheet";
    QVERIFY(parse(j).empty());
    j["joints"][0]["dh"]["alfa"] = 0.1;
    e = parse(j);
    QVERIFY2(contains(e, "bad.json: joints[0].dh.alfa: unknown key (expected one of: a, alpha, d, theta_offset, sign)"),
             e.c_str());

    e = errorOf([] { loadRobotModel("no_such_robot"); });
    QVERIFY2(contains(e, "unknown robot id 'no_such_robot'") && contains(e, "jaco2") && contains(e, "lwr4plus"),
             e.c_str());

    // Malformed JSON: the line of the mistake.
    const std::string path = (std::filesystem::temp_directory_path() / "dal_bad_robot.json").string();
    {
      std::ofstream f(path);
      f << "{\n  \"schema\": \"dualarm-lab/robot/1\",\n  \"id\": \"x\" \"name\": 1\n}\n";
    }
    e = errorOf([&] { loadRobotModel(path); });
    std::filesystem::remove(path);
    QVERIFY2(contains(e, path + ": not valid JSON: parse error at line 3,"), e.c_str());
  }

  // A key written twice is an error in a robot file (a warning in a scene file): the one
  // reader's duplicate policy, by format.
  void duplicateKeyFails() {
    const std::string path = (std::filesystem::temp_directory_path() / "dal_dup_robot.json").string();
    std::string text = minimalRobot().dump(2);
    text.replace(text.find("\"velocity\": 1"), 13, "\"velocity\": 1, \"velocity\": 2");
    { std::ofstream(path) << text; }
    const std::string e = errorOf([&] { loadRobotModel(path); });
    std::filesystem::remove(path);
    QVERIFY2(contains(e, path + ": joints[0].velocity: duplicate key"), e.c_str());
  }

  // One roll-pitch-yaw convention (R = Rz Ry Rx) for scenes and robot files, inverted
  // everywhere, at gimbal lock too.
  void rpyInvertsItsRotation() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-M_PI, M_PI), h(-M_PI / 2, M_PI / 2);
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {
      const Mat3 R = rotationFromRpy(Vec3(u(rng), h(rng), u(rng)));
      worst = std::max(worst, (rotationFromRpy(rpyFromRotation(R)) - R).cwiseAbs().maxCoeff());
    }
    for (double pitch : {M_PI / 2, -M_PI / 2}) {
      const Mat3 R = rotationFromRpy(Vec3(0.4, pitch, -1.1));
      const Vec3 rpy = rpyFromRotation(R);
      QCOMPARE(rpy.x(), 0.0);  // the whole turn about the shared axis is put in yaw
      worst = std::max(worst, (rotationFromRpy(rpy) - R).cwiseAbs().maxCoeff());
    }
    QVERIFY2(worst < 1e-12, std::to_string(worst).c_str());
  }

  // The planar sub-chains: full FK of the mapped configuration against plane * planar FK.
  void planarSubchainsReproduceTheRobot() {
    std::mt19937 rng(7);
    int checked = 0;
    for (const std::string& id : knownRobots()) {
      const RobotModel p = loadRobotModel(id);
      if (!p.hardware) continue;
      ++checked;
      QVERIFY2(p.planar, id.c_str());
      const HardwareMap& h = *p.hardware;
      const RobotModel full = loadRobotModel(h.robot);
      QCOMPARE(int(h.fixed.size()), full.dof());
      for (int k = 0; k < full.dof(); ++k) {  // every fixed value is a valid joint value
        const JointSpec& s = full.joints[k];
        QVERIFY2(s.continuous || (h.fixed[k] >= s.lower && h.fixed[k] <= s.upper), s.name.c_str());
      }
      for (int i = 0; i < p.dof(); ++i) {  // planar limits inside the mapped joint's limits
        const JointSpec& s = full.joints[h.joint_map[i]];
        QCOMPARE(p.joints[i].name, s.name);
        QVERIFY(p.joints[i].velocity <= s.velocity / std::abs(h.sign[i]));
        if (!s.continuous) {
          const double a = h.sign[i] * p.joints[i].lower + h.offset[i], b = h.sign[i] * p.joints[i].upper + h.offset[i];
          QVERIFY(std::min(a, b) >= s.lower - 1e-12 && std::max(a, b) <= s.upper + 1e-12);
        }
      }
      ChainData dp, df;
      double maxPos = 0, maxOut = 0, maxRot = 0;
      Mat3 Rc0 = Mat3::Identity();  // set at trial 0; initialised for GCC 12
      for (int trial = 0; trial < 2000; ++trial) {
        std::vector<double> q(p.dof());
        for (int i = 0; i < p.dof(); ++i) q[i] = randomIn(rng, p.joints[i]);
        const std::vector<double> fq = toHardwareJoints(p, q.data());
        for (int i = 0; i < p.dof(); ++i) QCOMPARE(fq[h.joint_map[i]], h.sign[i] * q[i] + h.offset[i]);
        forwardKinematics(p, Pose::Identity(), q.data(), dp);
        forwardKinematics(full, Pose::Identity(), fq.data(), df);
        const Vec3 inPlane = h.plane.inverse() * df.ee.translation();
        maxPos = std::max(maxPos, (inPlane.head<2>() - dp.ee.translation().head<2>()).norm());
        maxOut = std::max(maxOut, std::abs(inPlane.z()));
        // The tool frames differ by a constant rotation: (plane R_planar)^T R_full.
        const Mat3 Rc = (h.plane.linear() * dp.ee.linear()).transpose() * df.ee.linear();
        if (trial == 0) Rc0 = Rc;
        maxRot = std::max(maxRot, (Rc - Rc0).norm());
      }
      qInfo("%s -> %s: max in-plane deviation %.3g mm, out of plane %.3g mm, tool rotation %.3g",
            id.c_str(), h.robot.c_str(), maxPos * 1e3, maxOut * 1e3, maxRot);
      QVERIFY2(maxPos < 1e-12 && maxOut < 1e-12 && maxRot < 1e-12, id.c_str());
    }
    QCOMPARE(checked, 4);
  }

  // The claims of jaco2_planar's note: no third planar joint exists in the 60-degree wrist.
  void jacoWristHasNoThirdParallelAxis() {
    const RobotModel jaco = loadRobotModel("jaco2");
    const RobotModel planar = loadRobotModel("jaco2_planar");
    const Vec3 n = planar.hardware->plane.linear().col(2);
    std::mt19937 rng(3);
    ChainData d;
    double minAngle5 = M_PI;
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<double> q(6);
      for (int i = 0; i < 6; ++i) q[i] = randomIn(rng, jaco.joints[i]);
      q[0] = 0;  // j1 as in the planar configuration, so j2 and j3 are along n
      forwardKinematics(jaco, Pose::Identity(), q.data(), d);
      QVERIFY(std::abs(std::abs(d.frames[1].linear().col(2).dot(n)) - 1) < 1e-12);
      QVERIFY(std::abs(std::abs(d.frames[2].linear().col(2).dot(n)) - 1) < 1e-12);
      QVERIFY(std::abs(d.frames[3].linear().col(2).dot(n)) < 1e-12);  // j4 axis in the plane
      const double c = std::abs(d.frames[4].linear().col(2).dot(n));
      minAngle5 = std::min(minAngle5, std::acos(std::min(1.0, c)));
      // The end-effector lies on the j6 axis: j6 never moves it.
      const Vec3 r = d.ee.translation() - d.frames[5].translation();
      QVERIFY(r.cross(d.frames[5].linear().col(2)).norm() < 1e-12);
    }
    QVERIFY(minAngle5 >= M_PI / 6 - 1e-9);
  }

  void hardwareTrajectoriesGroupArms() {
    const RobotModel l = loadRobotModel("baxter_left_planar"), r = loadRobotModel("baxter_right_planar");
    const std::vector<double> t{0, 0.01};
    // Right given first: the Baxter trajectory is still left_* then right_*.
    std::vector<PlanarArmHistory> arms{{r, {{0.1, 0.2, 0.3}, {0.2, 0.3, 0.4}}, {}},
                                       {l, {{-0.1, 0.5, 0.6}, {-0.2, 0.6, 0.7}}, {}}};
    auto tr = hardwareTrajectories(t, arms, "test");
    QCOMPARE(int(tr.size()), 1);
    QCOMPARE(tr[0].robot, std::string("baxter"));
    QCOMPARE(int(tr[0].joint_names.size()), 14);
    QCOMPARE(tr[0].joint_names[0], std::string("left_s0"));
    QCOMPARE(tr[0].joint_names[7], std::string("right_s0"));
    QCOMPARE(tr[0].points[1].q[1], -0.2);  // left_s1 = left planar q1
    QCOMPARE(tr[0].points[1].q[0], l.hardware->fixed[0]);
    QCOMPARE(tr[0].points[1].q[7 + 5], 0.4);  // right_w1

    const RobotModel lwr = loadRobotModel("lwr4plus_planar"), jaco = loadRobotModel("jaco2_planar");
    std::vector<PlanarArmHistory> pair{{lwr, {{0, 0.1, 0.2}, {0, 0.2, 0.3}}, {{1, 1, 1}, {1, 2, 3}}},
                                       {jaco, {{3, 2}, {3.1, 2.1}}, {{0.1, 0.2}, {0.1, 0.2}}}};
    tr = hardwareTrajectories(t, pair);
    QCOMPARE(int(tr.size()), 2);
    QCOMPARE(tr[0].robot, std::string("lwr4plus"));
    QCOMPARE(tr[1].robot, std::string("jaco2"));
    QCOMPARE(tr[0].points[1].dq[3], 2.0);  // A3 (4th joint) = planar q2
    QCOMPARE(tr[0].points[1].dq[2], 0.0);  // E1 fixed
    QCOMPARE(tr[1].joint_names[1], std::string("j2n6s300_joint_2"));

    pair[1].q[1] = {1.0};
    const std::string e = errorOf([&] { hardwareTrajectories(t, pair); });
    QVERIFY2(contains(e, "arm 1") && contains(e, "row 1"), e.c_str());
    QVERIFY(contains(errorOf([&] { toHardwareJoints(RobotModel::planarChain({1, 1}), t.data()); }), "no hardware map"));
  }
};

QTEST_APPLESS_MAIN(TestRobotIo)
#include "test_robot_io.moc"
