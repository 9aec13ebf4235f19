// Inputs the fuzzers found (tests/fuzz), kept as regression tests.
#include <QElapsedTimer>
#include <QtTest>

#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/io/trajectory_io.h"
#include "core/io/urdf_io.h"

using namespace dal;

namespace {
// The message parseRosYaml refuses `text` with (empty if it is accepted).
QString yamlRefusal(const QByteArray& text) {
  try {
    parseRosYaml(text.toStdString(), "fuzz.yaml");
  } catch (const Error& e) {
    return QString::fromUtf8(e.what());
  }
  return {};
}
}  // namespace

class TestFuzzRegressions : public QObject {
  Q_OBJECT
 private slots:
  // fuzz_scene: a scene whose comparison cannot run read back different, when why it cannot
  // was stored in the scene (read from the JSON as typed, not as written).
  void sceneWithAComparisonThatCannotRunRoundTrips() {
    const LoadResult r = loadScene(std::string(DAL_TEST_DATA_DIR) + "/fuzz/scene_comparison_round_trip.json");
    bool cannot_run = false;
    for (const Comparison& k : r.scene.comparisons) cannot_run |= !comparisonProblem(r.scene, k).empty();
    QVERIFY(cannot_run);
    const LoadResult back = parseScene(sceneToJson(r.scene), "again");
    QVERIFY(back.scene == r.scene);
  }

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

  // fuzz_trajectory (5-minute run): a complete top-level node followed by ',' sent
  // yaml-cpp's LoadAll into an endless stream of empty documents (2.3 GB after 28 s).
  void yamlTextAfterADocumentIsRefused_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("problem");
    QTest::newRow("quoted scalar, comma") << QByteArray("\"\",") << "invalid YAML";
    QTest::newRow("flow mapping, comma") << QByteArray("{joint_names: [a], points: []},") << "invalid YAML";
    QTest::newRow("flow sequence, comma, after a document")
        << QByteArray("---\njoint_names: [a]\n---\n[1], 2") << "invalid YAML";
    // The input as the fuzzer found it (its first byte chose the ROS YAML importer). It also
    // has NUL bytes in a comment, which are refused first now.
    QTest::newRow("fuzzer input")
        << QByteArray::fromBase64("AS0tLQpoZWFkZW8gLTAuMTTOLjA5ODA0NjU0MzEyOTU0MTgsIDAuMDQyNTgyMDcxMzYsIC0wLjE0ODQ5ODg3NDQ5"
                                  "MDA2NjgsICMwLjA5ODA0NjUAAAAANDMxKjk1NDE4LCAwLjAyMzMyqzQKICAgICJxMSIsCiAgICAicTIiLAog"
                                  "ICAgInEzIgogIF0sCiAgImxpbWl0cyI6IFsKICAgIHsKICAgICAgImNvaiw=")
               .mid(1)
        << "control character 0x00";
  }
  void yamlTextAfterADocumentIsRefused() {
    QFETCH(QByteArray, text);
    QFETCH(QString, problem);
    QElapsedTimer clock;
    clock.start();
    const QString why = yamlRefusal(text);
    QVERIFY2(why.startsWith("fuzz.yaml"), qPrintable(why));
    QVERIFY2(why.contains(problem), qPrintable(why));
    QVERIFY(clock.elapsed() < 5000);  // not a timing claim: the old code never returned
  }
  // Several documents, each after its '---' line, still load (one per arm, as exported).
  void yamlDocumentsAfterMarkersStillLoad() {
    const std::string two =
        "---\njoint_names: [a]\npoints:\n- positions: [0.1]\n  time_from_start: {secs: 0, nsecs: 0}\n"
        "- positions: [0.2]\n  time_from_start: {secs: 1, nsecs: 0}\n"
        "---\njoint_names: [b]\npoints:\n- positions: [0.3]\n  time_from_start: {secs: 0, nsecs: 0}\n"
        "- positions: [0.4]\n  time_from_start: {secs: 1, nsecs: 0}\n";
    const Trajectory tr = parseRosYaml(two, "two.yaml");
    QCOMPARE(tr.joint_names.size(), size_t(2));
    QCOMPARE(tr.points.size(), size_t(2));
    QCOMPARE(tr.points[1].q[1], 0.4);
  }

  // fuzz_urdf (1e6-input run, issue 27): text ending in a UTF-8 lead byte (0xdf) made
  // TinyXML read past the end of the buffer (an ASan heap-buffer-overflow); now refused as a
  // URDF like any other broken XML. A NUL byte is refused, not silently cut.
  void urdfEndingInAUtf8LeadByteIsRefused() {
    QFile f(QStringLiteral(DAL_TEST_DATA_DIR) + "/fuzz/urdf_utf8_lead_at_end.urdf");
    QVERIFY(f.open(QIODevice::ReadOnly));
    const std::string text = f.readAll().toStdString();
    QCOMPARE(static_cast<unsigned char>(text.back()), 0xdfu);
    QString why;
    try {
      parseUrdf(text, "fuzz.urdf", "");
    } catch (const Error& e) {
      why = QString::fromUtf8(e.what());
    }
    QVERIFY2(why.startsWith("fuzz.urdf: "), qPrintable(why));
    const std::string ok = "<robot name=\"r\"><link name=\"a\"/></robot>";
    QVERIFY_THROWS_EXCEPTION(Error, parseUrdf(ok + std::string(1, '\0') + "<junk", "nul.urdf", ""));
    try {
      parseUrdf(ok + std::string(1, '\0'), "nul.urdf", "");
    } catch (const Error& e) {
      QVERIFY2(std::string(e.what()).find("NUL byte at offset") != std::string::npos, e.what());
    }
  }

  void yamlInputsThatHangYamlCppAreRefused_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("problem");
    QTest::newRow("line starting with a comma") << QByteArray("  ,x [0]") << "starting with ','";
    QTest::newRow("tag in a flow mapping") << QByteArray("!-ar,#0,:{0secs:r_a,2") << "tags";
    QTest::newRow("NUL byte") << QByteArray("a: [0,\0 1]", 10) << "control character 0x00";
    // yaml-cpp ends the text at a NUL: in a comment it silently dropped what followed.
    QTest::newRow("NUL byte in a comment") << QByteArray("# x\0\njoint_names: [a]", 21) << "control character 0x00";
  }
  void yamlInputsThatHangYamlCppAreRefused() {
    QFETCH(QByteArray, text);
    QFETCH(QString, problem);
    const QString why = yamlRefusal(text);
    QVERIFY2(why.contains("fuzz.yaml:1:"), qPrintable(why));
    QVERIFY2(why.contains(problem), qPrintable(why));
  }
};

QTEST_APPLESS_MAIN(TestFuzzRegressions)
#include "test_fuzz_regressions.moc"
