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
