// Scenes on imported URDF arms through the built binary: Baxter's planar pair as sub-chains
// of baxter.urdf, and the JACO2 + LWR4+ pair of the wood-block case from their URDFs. Each
// runs, exports in every format that fits the robot, and replays on the URDF; the planar
// Baxter export equals the one of the JSON models. Bad URDFs exit 2 naming the file.
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include "tests/common/run_app.h"

namespace {

using dal::testing::runApp;
const QString kData = QStringLiteral(DAL_HEADLESS_DATA_DIR);
const QString kRobots = QStringLiteral(DAL_ROBOTS_DIR);
const QString kBad = QStringLiteral(DAL_URDF_BAD_DIR);
const QString kUrdf = QDir::cleanPath(QStringLiteral(DAL_URDF_BAD_DIR) + "/../urdf");
const QString kBaxterPkg = kUrdf + "/baxter_description";

/// The tool's Baxter CSV export of baxter_circle_case_I's first `seconds` into `csv`.
bool exportBaxterCsv(const QString& csv, const char* seconds) {
  const auto r = runApp({"--headless", QString(DAL_SCENES_DIR) + "/baxter_circle_case_I.json", "--duration", seconds,
                         "--export", "baxter-csv", "--out", csv});
  if (r.code != 0) qWarning("%s", qPrintable(r.out + r.err));
  return r.code == 0;
}

QStringList csvLines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
}

}  // namespace

class TestUrdfHeadless : public QObject {
  Q_OBJECT
 private slots:
  void baxterPlanarPairFromTheUrdf() {
    QTemporaryDir d;
    const QString scene = kData + "/urdf_baxter_planar.json";
    auto r = runApp({"--headless", scene, "--quiet", "--out", d.filePath("run")});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QString csv = d.filePath("baxter.csv");
    r = runApp({"--headless", scene, "--export", "baxter-csv", "--out", csv});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    r = runApp({"--headless", "--replay", csv, "--robot", kRobots + "/baxter.urdf", "--max-drift", "0.001"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY2(r.out.contains("251 points") && r.out.contains("PASS relative pose drift"), qPrintable(r.out));
    // The JSON planar models give the same trajectory.
    const QString ref = d.filePath("ref.csv");
    r = runApp({"--headless", kData + "/baxter_planar.json", "--export", "baxter-csv", "--out", ref});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QStringList a = csvLines(csv), b = csvLines(ref);
    QCOMPARE(a.size(), b.size());
    QCOMPARE(a[0], b[0]);
    double worst = 0;
    for (int k = 1; k < a.size(); ++k) {
      const QStringList fa = a[k].split(','), fb = b[k].split(',');
      QCOMPARE(fa.size(), fb.size());
      for (int c = 0; c < fa.size(); ++c) worst = std::max(worst, std::abs(fa[c].toDouble() - fb[c].toDouble()));
    }
    qInfo("baxter.urdf planar pair vs baxter_*_planar.json: max |d| over the CSV %.2e", worst);
    QVERIFY(worst < 1e-9);
    for (const auto& [format, file] : {std::pair{"ros-yaml", "baxter.yaml"}, std::pair{"csv", "baxter_plain.csv"}}) {
      r = runApp({"--headless", scene, "--export", format, "--out", d.filePath(file)});
      QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
      r = runApp({"--headless", "--replay", d.filePath(file), "--robot", kRobots + "/baxter.urdf"});
      QVERIFY2(r.code == 0, qPrintable(QString(format) + ": " + r.out + r.err));
    }
  }

  void jacoAndLwrFromTheirUrdfs() {
    QTemporaryDir d;
    const QString scene = kData + "/urdf_jaco_lwr.json";
    auto r = runApp({"--headless", scene, "--quiet", "--out", d.filePath("run")});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QString krl = d.filePath("lwr.src"), yaml = d.filePath("jaco.yaml");
    r = runApp({"--headless", scene, "--export", "krl", "--robot", "B", "--out", krl});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    r = runApp({"--headless", "--replay", krl, "--robot", kRobots + "/lwr4plus.urdf"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    r = runApp({"--headless", scene, "--export", "ros-yaml", "--robot", "A", "--out", yaml});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    r = runApp({"--headless", "--replay", yaml, "--robot", kRobots + "/jaco2.urdf"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY(r.out.contains("j2n6s300_joint_1") || r.out.contains("PASS limits"));
    // The JACO2 file on the LWR: the joints do not match.
    r = runApp({"--headless", "--replay", yaml, "--robot", kRobots + "/lwr4plus.urdf"});
    QCOMPARE(r.code, 1);
  }

  // The tool's own Baxter export on the makers'-shaped baxter.urdf (five leaves per wrist,
  // head_pan off the arms): the 14 joints matched by name, the chains named.
  void baxterExportOnTheMakersUrdf() {
    QTemporaryDir d;
    const QString csv = d.filePath("baxter.csv");
    QVERIFY(exportBaxterCsv(csv, "2"));
    auto r = runApp({"--headless", "--replay", csv, "--robot", kBaxterPkg + "/urdf/baxter.urdf", "--max-drift", "0.001"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    for (const char* want : {"201 points", "INFO chain used: base -> left_gripper (left_s0, left_s1, left_e0, left_e1, left_w0, "
                                           "left_w1, left_w2); the arm's other leaves, same joints: left_hand_accelerometer",
                             "INFO chain used: base -> right_gripper (right_s0,", "INFO joints on no arm, left alone: head_pan",
                             "PASS limits", "PASS relative pose drift", "result: passed"})
      QVERIFY2(r.out.contains(want), qPrintable(QString(want) + "\n" + r.out));
  }

  // A Panda trajectory (a scene on the fixture's default chain, exported as ROS YAML)
  // replays on the Panda URDF with the prismatic fingers, and on the shipped Panda.
  void pandaTrajectoryOnPandaWithFingers() {
    QTemporaryDir d;
    const QString scene = d.filePath("panda_pair.json");
    QFile f(scene);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"schema": "dualarm-lab/scene/1", "name": "panda_pair",
      "arms": [{"name": "A", "robot": "%1", "q0": [0, -0.3, 0, -2.0, 0, 1.8, 0.8]},
               {"name": "B", "robot": "%1", "q0": [0, -0.3, 0, -2.0, 0, 1.8, 0.8],
                "base": {"xyz": [1.0, 0, 0], "rpy": [0, 0, 3.141592653589793]}}],
      "tasks": [{"type": "absolute", "priority": 1, "gain": 2, "path": {"kind": "circle", "center": [0.4354, 0, 0.491], "radius": 0.05, "period": 4}},
                {"type": "relative", "priority": 2, "gain": 10, "target": "initial"}],
      "sim": {"dt": 0.01, "duration": 2}})").arg(kUrdf + "/panda_hand.urdf").toUtf8());
    f.close();
    const QString yaml = d.filePath("panda.yaml");
    auto r = runApp({"--headless", scene, "--export", "ros-yaml", "--robot", "A", "--out", yaml});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    r = runApp({"--headless", "--replay", yaml, "--robot", kUrdf + "/panda_hand.urdf"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    for (const char* want : {"INFO chain used: panda_link0 -> panda_hand_tcp (panda_joint1,", "the arm's other leaves, same joints: "
                             "panda_leftfinger, panda_rightfinger", "INFO joints on no arm, left alone: panda_finger_joint1 "
                             "(prismatic), panda_finger_joint2 (prismatic, mimics panda_finger_joint1)", "PASS limits"})
      QVERIFY2(r.out.contains(want), qPrintable(QString(want) + "\n" + r.out));
    r = runApp({"--headless", "--replay", yaml, "--robot", kRobots + "/panda.urdf"});
    QVERIFY2(r.code == 0 && r.out.contains("panda_link0 -> panda_link8"), qPrintable(r.out + r.err));
  }

  // An unreadable visual: refused naming the file and the path tried, and the option that
  // goes on; with --skip-unreadable-visuals the replay runs and lists what was left out.
  void unreadableVisualNeedsTheOption() {
    QTemporaryDir d;
    const QString csv = d.filePath("baxter.csv");
    QVERIFY(exportBaxterCsv(csv, "1"));
    const QString urdf = kBaxterPkg + "/urdf/baxter_missing_mesh.urdf";
    const QString tried = kBaxterPkg + "/meshes/torso/base_link.DAE";
    auto r = runApp({"--headless", "--replay", csv, "--robot", urdf});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("link 'torso'") && r.err.contains("file not found: " + tried) &&
                 r.err.contains("--skip-unreadable-visuals") && !r.err.contains("not found at or above"),
             qPrintable(r.err));
    r = runApp({"--headless", "--replay", csv, "--robot", urdf, "--skip-unreadable-visuals"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY2(r.out.contains("INFO visual left out: ") && r.out.contains(tried) && r.out.contains("result: passed"),
             qPrintable(r.out));
    // An export from a scene on that URDF: refused without, written with the option.
    const QString scene = d.filePath("missing_mesh.json");
    QFile f(scene);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QString(R"({"schema": "dualarm-lab/scene/1", "name": "missing_mesh",
      "arms": [{"name": "A", "robot": "%1", "chain": {"tip": "left_gripper"}, "q0": [0, -0.5, 0, 1.2, 0, 0.8, 0]},
               {"name": "B", "robot": "%1", "chain": {"tip": "right_gripper"}, "q0": [0, -0.5, 0, 1.2, 0, 0.8, 0]}],
      "tasks": [{"type": "relative", "priority": 1, "gain": 10, "target": "initial"}],
      "sim": {"dt": 0.01, "duration": 0.5}})").arg(urdf).toUtf8());
    f.close();
    const QString out = d.filePath("missing.yaml");
    r = runApp({"--headless", scene, "--export", "ros-yaml", "--out", out});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("arms[0].robot") && r.err.contains(tried) && r.err.contains("\"skip_unreadable_visuals\": true"),
             qPrintable(r.err));
    r = runApp({"--headless", scene, "--export", "ros-yaml", "--out", out, "--skip-unreadable-visuals"});
    QVERIFY2(r.code == 0 && QFile::exists(out), qPrintable(r.out + r.err));
    QVERIFY2(r.err.contains("visual left out"), qPrintable(r.err));
    // Both chains of the one URDF are one robot's export, and it replays on that URDF.
    r = runApp({"--headless", "--replay", out, "--robot", urdf, "--skip-unreadable-visuals"});
    QVERIFY2(r.code == 0 && r.out.contains("-> left_gripper") && r.out.contains("-> right_gripper"),
             qPrintable(r.out + r.err));
    // A plain run takes the scene's key, not the option.
    r = runApp({"--headless", scene, "--quiet", "--skip-unreadable-visuals"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--skip-unreadable-visuals goes with --replay or --export"), qPrintable(r.err));
  }

  void badUrdfExits2NamingTheFile() {
    QTemporaryDir d;
    for (const char* bad : {"not_xml.urdf", "loop.urdf", "missing_limit.urdf", "too_many_joints.urdf",
                            "unreadable_mesh.urdf"}) {
      const QString path = kBad + "/" + bad;
      auto r = runApp({"--headless", "--replay", kData + "/../trajectories/none.csv", "--robot", path});
      QCOMPARE(r.code, 2);
      QVERIFY2(r.err.contains(bad), qPrintable(r.err));
      // A scene naming it: exit 2, the scene's arm and the file named.
      const QString scene = d.filePath(QString("scene_%1.json").arg(bad));
      QFile f(scene);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QString(R"({"schema": "dualarm-lab/scene/1", "name": "bad_urdf",
        "arms": [{"name": "A", "robot": "%1", "q0": [0, 0]}, {"name": "B", "robot": "%1", "q0": [0, 0]}],
        "tasks": [{"type": "relative", "priority": 1, "gain": 10, "target": "initial"}],
        "sim": {"dt": 0.01, "duration": 0.1}})").arg(path).toUtf8());
      f.close();
      r = runApp({"--headless", scene, "--quiet", "--out", d.filePath("run")});
      QCOMPARE(r.code, 2);
      QVERIFY2(r.err.contains(bad) && r.err.contains("arms[0].robot"), qPrintable(r.err));
    }
  }
};

QTEST_GUILESS_MAIN(TestUrdfHeadless)
#include "test_urdf_headless.moc"
