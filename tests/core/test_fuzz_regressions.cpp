// Inputs the fuzzers found (tests/fuzz), kept as regression tests.
#include <QtTest>

#include "core/io/robot_io.h"
#include "core/io/trajectory_io.h"

using namespace dal;

class TestFuzzRegressions : public QObject {
  Q_OBJECT
 private slots:
  void robotFrameRoundTripsExactly() {
    // fuzz_robot: a mount whose roll-pitch-yaw does not rebuild the matrix bit for bit.
    RobotModel m = RobotModel::planarChain({0.5, 0.4});
    m.mount.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    m.mount.translation() = Vec3(0.1, -0.2, 0.3);
    m.planar = false;
    const RobotModel back = parseRobotModel(robotModelToJson(m), "again");
    QVERIFY(back.mount.matrix() == m.mount.matrix());
    QVERIFY(back == m);
  }

  void yamlInputsThatHangYamlCppAreRefused_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("problem");
    QTest::newRow("line starting with a comma") << QByteArray("  ,x [0]") << "starting with ','";
    QTest::newRow("tag in a flow mapping") << QByteArray("!-ar,#0,:{0secs:r_a,2") << "tags";
    QTest::newRow("NUL byte") << QByteArray("a: [0,\0 1]", 10) << "control character 0x00";
  }
  void yamlInputsThatHangYamlCppAreRefused() {
    QFETCH(QByteArray, text);
    QFETCH(QString, problem);
    try {
      parseRosYaml(text.toStdString(), "fuzz.yaml");
      QFAIL("expected an error");
    } catch (const Error& e) {
      QVERIFY2(QString(e.what()).contains("fuzz.yaml:1:"), e.what());
      QVERIFY2(QString(e.what()).contains(problem), e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TestFuzzRegressions)
#include "test_fuzz_regressions.moc"
