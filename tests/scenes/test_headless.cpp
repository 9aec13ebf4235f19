// The headless runner as a user calls it: the built dualarm-lab binary, run with QProcess
// on the test scenes in tests/data/headless, checked through its exit codes and files.
#include <QDir>
#include <QFile>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMap>
#include <QProcess>
#include <QRegularExpression>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/io/trajectory_io.h"
#include "tests/common/run_app.h"

namespace {

const QString kData = QStringLiteral(DAL_HEADLESS_DATA_DIR);
const QString kScene = kData + "/two_arm_line.json";
const QString kBaxter = kData + "/baxter_planar.json";

using Result = dal::testing::AppResult;
Result run(const QStringList& args) { return dal::testing::runApp(args); }

QByteArray readAll(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return f.readAll();
}

QJsonObject readJson(const QString& path) { return QJsonDocument::fromJson(readAll(path)).object(); }

QStringList csvLines(const QString& path) {
  QStringList l = QString::fromUtf8(readAll(path)).split('\n', Qt::SkipEmptyParts);
  return l;
}

// Forward kinematics of a planar arm written out here, from the scene file, so that the
// test checks the runner against a computation that shares none of its code.
struct PlanarArm {
  double x = 0, y = 0, theta = 0;
  std::vector<double> lengths;
  // End-effector position and orientation angle for joint positions q.
  void ee(const std::vector<double>& q, double& px, double& py, double& phi) const {
    px = x;
    py = y;
    phi = theta;
    for (size_t i = 0; i < lengths.size(); ++i) {
      phi += q[i];
      px += lengths[i] * std::cos(phi);
      py += lengths[i] * std::sin(phi);
    }
  }
};

PlanarArm planarArm(const QJsonObject& a) {
  PlanarArm p;
  const QJsonObject b = a["base"].toObject();
  p.x = b["x"].toDouble();
  p.y = b["y"].toDouble();
  p.theta = b["theta"].toDouble();
  for (const auto& l : a["links"].toArray()) p.lengths.push_back(l.toObject()["length"].toDouble());
  return p;
}

// The grasp error of B in A's end-effector frame against the first row's (the relative
// task's target "initial", 4.9), and |p_Ad(t) - p_Ae| of a line path started at
// start_time: what the CSV's rel_pos_error, rel_ori_error and path_error columns hold.
struct Recomputed {
  std::vector<double> rel_pos, rel_ori, path;
};

Recomputed recompute(const QJsonObject& scene, const QStringList& lines) {
  const QJsonArray arms = scene["arms"].toArray();
  const PlanarArm A = planarArm(arms[0].toObject()), B = planarArm(arms[1].toObject());
  const QJsonObject path = scene["tasks"].toArray()[1].toObject()["path"].toObject();
  const QJsonArray from = path["from"].toArray(), to = path["to"].toArray();
  const double fx = from[0].toDouble(), fy = from[1].toDouble();
  const double dx = to[0].toDouble() - fx, dy = to[1].toDouble() - fy, L = std::hypot(dx, dy);
  const double speed = path["speed"].toDouble(), t0 = path["start_time"].toDouble();
  const QStringList head = lines[0].split(',');
  std::vector<int> colA, colB;
  for (size_t j = 0; j < A.lengths.size(); ++j) colA.push_back(int(head.indexOf(QString("q_A%1").arg(j + 1))));
  for (size_t j = 0; j < B.lengths.size(); ++j) colB.push_back(int(head.indexOf(QString("q_B%1").arg(j + 1))));
  Recomputed r;
  double rx0 = 0, ry0 = 0, rphi0 = 0;
  for (int i = 1; i < lines.size(); ++i) {
    const QStringList row = lines[i].split(',');
    std::vector<double> qa, qb;
    for (int c : colA) qa.push_back(row[c].toDouble());
    for (int c : colB) qb.push_back(row[c].toDouble());
    double ax, ay, aphi, bx, by, bphi;
    A.ee(qa, ax, ay, aphi);
    B.ee(qb, bx, by, bphi);
    // B's end-effector in A's: R(-phi_A) (p_B - p_A), phi_B - phi_A.
    const double c = std::cos(aphi), s = std::sin(aphi);
    const double rx = c * (bx - ax) + s * (by - ay), ry = -s * (bx - ax) + c * (by - ay);
    const double rphi = bphi - aphi;
    if (i == 1) {
      rx0 = rx;
      ry0 = ry;
      rphi0 = rphi;
    }
    r.rel_pos.push_back(std::hypot(rx0 - rx, ry0 - ry));
    r.rel_ori.push_back(std::abs(std::remainder(rphi0 - rphi, 2 * M_PI)));
    const double t = row[0].toDouble();
    const double u = t < t0 ? 0.0 : std::min(1.0, speed * (t - t0) / L);
    r.path.push_back(std::hypot(fx + u * dx - ax, fy + u * dy - ay));
  }
  return r;
}

}  // namespace

class TestHeadless : public QObject {
  Q_OBJECT

 private slots:
  void helpPrintsUsage() {
    const Result r = run({"--help"});
    QCOMPARE(r.code, 0);
    QVERIFY(r.out.contains("usage:"));
    QVERIFY(r.out.contains("--sweep"));
    // The usage names every format of the trajectory format table.
    for (const std::string& f : dal::trajectoryFormats()) QVERIFY2(r.out.contains(QString::fromStdString(f)), f.c_str());
  }

  void runWritesConsistentSummary() {
    QTemporaryDir dir;
    const Result r = run({"--headless", kScene, "--out", dir.path()});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    // One line per expectation on stdout.
    QCOMPARE(int(r.out.count("PASS ")), 3);

    const QJsonObject s = readJson(dir.filePath("summary.json"));
    for (const char* k : {"passed", "steps", "dt", "max_relative_position_error",
                          "max_relative_orientation_error", "max_path_error",
                          "min_obstacle_distance", "joint_limit_violations",
                          "max_joint_limit_violation", "velocity_bound_violations",
                          "min_task_scaling", "contacts", "wall_time_s", "expectations", "scene",
                          "warnings", "metrics"})
      QVERIFY2(s.contains(k), k);
    QCOMPARE(s["scene"].toString(), QString("headless_two_arm_line"));
    QVERIFY(s["passed"].toBool());
    QCOMPARE(s["dt"].toDouble(), 0.005);
    QCOMPARE(s["steps"].toInt(), 600);  // 3 s at 5 ms
    QVERIFY(s["min_obstacle_distance"].isDouble());
    QVERIFY(s["min_obstacle_distance"].toDouble() > 0);
    QVERIFY(s["min_task_scaling"].toDouble() > 0 && s["min_task_scaling"].toDouble() <= 1);

    // CSV: a header plus one row per instant, from t = 0 to the end state at t = T.
    const QStringList lines = csvLines(dir.filePath("trajectory.csv"));
    QCOMPARE(int(lines.size()), s["steps"].toInt() + 2);

    // The summary against an independent computation: forward kinematics of the recorded
    // q (written out in this test from the scene file) gives every row's grasp and path
    // error, and their largest values are the summary's metrics.
    const QJsonObject scene = QJsonDocument::fromJson(readAll(kScene)).object();
    const Recomputed rc = recompute(scene, lines);
    const QStringList hd = lines[0].split(',');
    const int cPos = int(hd.indexOf("rel_pos_error")), cOri = int(hd.indexOf("rel_ori_error")),
              cPath = int(hd.indexOf("path_error")), cDist = int(hd.indexOf("min_distance")),
              cS = int(hd.indexOf("s"));
    QVERIFY(cPos > 0 && cOri > 0 && cPath > 0 && cDist > 0 && cS > 0);
    // Round-off of two FK evaluations of about 1 m each: far below the errors' size.
    constexpr double kFk = 1e-12;
    double maxPos = 0, maxOri = 0, maxPath = 0, minDist = INFINITY, minS = INFINITY;
    for (int i = 1; i < lines.size(); ++i) {
      const QStringList row = lines[i].split(',');
      const size_t k = size_t(i - 1);
      QVERIFY2(std::abs(row[cPos].toDouble() - rc.rel_pos[k]) <= kFk,
               qPrintable(QString("row %1: rel_pos_error %2, FK gives %3").arg(i).arg(row[cPos]).arg(rc.rel_pos[k])));
      QVERIFY2(std::abs(row[cOri].toDouble() - rc.rel_ori[k]) <= kFk,
               qPrintable(QString("row %1: rel_ori_error %2, FK gives %3").arg(i).arg(row[cOri]).arg(rc.rel_ori[k])));
      QVERIFY2(std::abs(row[cPath].toDouble() - rc.path[k]) <= kFk,
               qPrintable(QString("row %1: path_error %2, FK gives %3").arg(i).arg(row[cPath]).arg(rc.path[k])));
      maxPos = std::max(maxPos, rc.rel_pos[k]);
      maxOri = std::max(maxOri, rc.rel_ori[k]);
      maxPath = std::max(maxPath, rc.path[k]);
      if (!row[cDist].isEmpty()) minDist = std::min(minDist, row[cDist].toDouble());
      minS = std::min(minS, row[cS].toDouble());
    }
    // The run is one that exercises these: the grasp drifts and the path lags measurably.
    QVERIFY2(maxPos > 1e-9 && maxPath > 1e-6, qPrintable(QString("%1 %2").arg(maxPos).arg(maxPath)));
    QVERIFY(std::abs(s["max_relative_position_error"].toDouble() - maxPos) <= kFk);
    QVERIFY(std::abs(s["max_relative_orientation_error"].toDouble() - maxOri) <= kFk);
    QVERIFY(std::abs(s["max_path_error"].toDouble() - maxPath) <= kFk);
    QCOMPARE(s["min_obstacle_distance"].toDouble(), minDist);
    QCOMPARE(s["min_task_scaling"].toDouble(), minS);
    // Each expectation's verdict from the scene file's bounds and the recomputed value.
    const QJsonObject want = scene["expectations"].toObject();
    const QMap<QString, double> recomputed = {{"max_relative_position_error", maxPos},
                                              {"max_path_error", maxPath},
                                              {"min_obstacle_distance", minDist}};
    const QJsonArray ex = s["expectations"].toArray();
    QCOMPARE(int(ex.size()), int(want.size()));
    for (const auto& e : ex) {
      const QJsonObject o = e.toObject();
      const QString metric = o["metric"].toString();
      QVERIFY2(want.contains(metric) && recomputed.contains(metric), qPrintable(metric));
      const QJsonObject b = want[metric].toObject();
      const double v = recomputed[metric];
      QVERIFY2(std::abs(o["value"].toDouble() - v) <= kFk, qPrintable(metric));
      QCOMPARE(o["min"].isNull(), !b.contains("min"));
      QCOMPARE(o["max"].isNull(), !b.contains("max"));
      const bool inside = (!b.contains("min") || v >= b["min"].toDouble()) && (!b.contains("max") || v <= b["max"].toDouble());
      QVERIFY2(inside, qPrintable(metric + QString(" = %1 outside the scene's bounds").arg(v)));
      QCOMPARE(o["passed"].toBool(), inside);
    }
    QVERIFY(lines[0].startsWith("t,q_A1,"));
    QCOMPARE(lines[1].section(',', 0, 0).toDouble(), 0.0);
    QCOMPARE(lines.last().section(',', 0, 0).toDouble(), 3.0);
    // final_q_* is the state at T (the last row), not the one a step before it.
    const QStringList head = lines[0].split(',');
    const QStringList last = lines.last().split(',');
    for (const char* j : {"A1", "A2", "A3", "B1", "B2", "B3"})
      QCOMPARE(last[head.indexOf(QString("q_") + j)].toDouble(),
               s["metrics"].toObject()[QString("final_q_") + j].toDouble());
    // The largest path error in the CSV is the summary's.
    const int col = lines[0].split(',').indexOf("path_error");
    QVERIFY(col > 0);
    double mx = 0;
    for (int i = 1; i < lines.size(); ++i) mx = std::max(mx, lines[i].split(',')[col].toDouble());
    QCOMPARE(mx, s["max_path_error"].toDouble());
  }

  // Issue 13: the path moves from its start time on, so the first control step of the
  // section 3.2.4 example commands the path velocity and SNS gives (3.24),
  // dq = [-1, 1.2, 1, -3.9] rad/s, printed to one decimal. Before, the first row was 0.
  void firstRowOfSnsExampleReproduces324() {
    QTemporaryDir dir;
    const Result r = run({"--headless", QStringLiteral(DAL_SCENES_DIR) + "/sns_example.json", "--out",
                          dir.path(), "--quiet"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QStringList lines = csvLines(dir.filePath("trajectory.csv"));
    QVERIFY(lines.size() > 2);
    const QStringList head = lines[0].split(',');
    const QStringList row = lines[1].split(',');
    QCOMPARE(row[0].toDouble(), 0.0);
    const double expected[4] = {-1, 1.2, 1, -3.9};
    for (int j = 0; j < 4; ++j) {
      const double dq = row[head.indexOf(QString("dq_A%1").arg(j + 1))].toDouble();
      QVERIFY2(std::abs(dq - expected[j]) <= 0.05 + 1e-12,
               qPrintable(QString("dq_A%1 = %2, (3.24) gives %3").arg(j + 1).arg(dq).arg(expected[j])));
    }
  }

  void runsAreDeterministic() {
    QTemporaryDir a, b;
    QCOMPARE(run({"--headless", kScene, "--out", a.path(), "--quiet"}).code, 0);
    QCOMPARE(run({"--headless", kScene, "--out", b.path(), "--quiet"}).code, 0);
    const QByteArray x = readAll(a.filePath("trajectory.csv"));
    QVERIFY(x.size() > 1000);
    QCOMPARE(x, readAll(b.filePath("trajectory.csv")));
  }

  void setChangesTheRun() {
    QTemporaryDir a, b;
    QCOMPARE(run({"--headless", kScene, "--out", a.path(), "--quiet"}).code, 0);
    const Result r = run({"--headless", kScene, "--out", b.path(), "--quiet", "--set",
                          "tasks[1].path.speed=0.3", "--duration", "1.5"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    const QJsonObject sa = readJson(a.filePath("summary.json"));
    const QJsonObject sb = readJson(b.filePath("summary.json"));
    QCOMPARE(sb["steps"].toInt(), 300);
    QVERIFY(sb["overrides"].toArray().contains(QJsonValue("tasks[1].path.speed=0.3")));
    // Three times the speed needs more than the 1 rad/s bounds: SNS scales the path
    // (s < 1, 3.21) and the master falls behind it.
    QCOMPARE(sa["min_task_scaling"].toDouble(), 1.0);
    QVERIFY(sb["min_task_scaling"].toDouble() < 0.9);
    QVERIFY(sb["max_path_error"].toDouble() > 2 * sa["max_path_error"].toDouble());
    QCOMPARE(sb["velocity_bound_violations"].toInt(), 0);
  }

  void badSetPathExits2NamingThePath() {
    QTemporaryDir d;
    Result r = run({"--headless", kScene, "--out", d.path(), "--set", "tasks[1].gian=2"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("tasks[1].gian"), qPrintable(r.err));
    r = run({"--headless", kScene, "--set", "arms[4].q0=[0,0,0]"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("arms[4]"), qPrintable(r.err));
    // A value the scene format rejects names the same path the file uses.
    r = run({"--headless", kScene, "--set", "sim.dt=-1"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("sim.dt"), qPrintable(r.err));
    QVERIFY(!QFile::exists(d.filePath("summary.json")));
  }

  void malformedSceneExits2NamingTheFile() {
    QTemporaryDir d;
    const QString bad = d.filePath("broken.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(readAll(kScene).left(400));  // cut in the middle of the arms
    f.close();
    Result r = run({"--headless", bad, "--out", d.path()});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains(bad), qPrintable(r.err));
    QVERIFY(!QFile::exists(d.filePath("trajectory.csv")));
    r = run({"--headless", d.filePath("missing.json")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("missing.json"), qPrintable(r.err));
    r = run({"--headless", kScene, "--no-such-option"});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("--no-such-option"));
  }

  void failingExpectationExits1() {
    QTemporaryDir d;
    Result r = run({"--headless", kScene, "--out", d.path(), "--set",
                    "expectations.max_path_error.max=1e-9"});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.out.contains("FAIL max_path_error"), qPrintable(r.out));
    QVERIFY(!readJson(d.filePath("summary.json"))["passed"].toBool());
    // An expectation on a metric that does not exist fails and says so.
    r = run({"--headless", kScene, "--set", "expectations.max_wobble.max=1"});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.out.contains("max_wobble: unknown metric"), qPrintable(r.out));
  }

  void figuresArePngAndSvgAndNotBlank() {
    QTemporaryDir d;
    const QString figs = d.filePath("figs");  // created by the runner
    const Result r = run({"--headless", kScene, "--figures", figs, "--quiet"});
    QVERIFY2(r.code == 0, qPrintable(r.err));
    for (const char* stem : {"configuration", "joint_positions", "joint_velocities", "errors",
                             "obstacle_distance", "relative_manipulability", "scale_factor"}) {
      const QString png = figs + "/" + stem + ".png", svg = figs + "/" + stem + ".svg";
      QImage img(png);
      QVERIFY2(!img.isNull(), qPrintable(png));
      QVERIFY(img.width() >= 800 && img.height() >= 300);
      QSet<QRgb> colours;
      for (int y = 0; y < img.height() && colours.size() < 10; y += 7)
        for (int x = 0; x < img.width(); x += 7) colours.insert(img.pixel(x, y));
      QVERIFY2(colours.size() > 2, qPrintable(png + " is blank"));
      const QByteArray s = readAll(svg);
      QVERIFY2(s.contains("<svg") && s.contains("</svg>"), qPrintable(svg));
      QVERIFY(s.size() > 2000);
    }
  }

  void sweepWritesOneRowPerCombination() {
    QTemporaryDir d;
    const Result r = run({"--headless", kScene, "--out", d.path(), "--figures", d.path(),
                          "--duration", "1", "--sweep", "faults[0].time=0.2,0.5,0.8", "--sweep",
                          "faults[0].reduction=0.5,0.8"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QStringList lines = csvLines(d.filePath("sweep.csv"));
    QCOMPARE(int(lines.size()), 1 + 3 * 2);
    QVERIFY(lines[0].startsWith("run,faults[0].time,faults[0].reduction,passed,"));
    QVERIFY(lines[0].contains("final_r_A1"));
    // Deterministic order: first sweep slowest, values as given.
    QCOMPARE(lines[1].section(',', 1, 2), QString("0.2,0.5"));
    QCOMPARE(lines[2].section(',', 1, 2), QString("0.2,0.8"));
    QCOMPARE(lines[6].section(',', 1, 2), QString("0.8,0.8"));
    QCOMPARE(int(r.out.count("\nrun ")) + (r.out.startsWith("run ") ? 1 : 0), 6);
    QVERIFY(!QImage(d.filePath("sweep_final_r_X.png")).isNull());
    // The same combination alone gives the same numbers as in the sweep.
    QTemporaryDir one;
    QCOMPARE(run({"--headless", kScene, "--out", one.path(), "--quiet", "--duration", "1", "--set",
                  "faults[0].time=0.8", "--set", "faults[0].reduction=0.8"})
                 .code,
             0);
    const QJsonObject s = readJson(one.filePath("summary.json"));
    const QStringList head = lines[0].split(',');
    const QStringList row = lines[6].split(',');
    QCOMPARE(row[head.indexOf("max_path_error")].toDouble(), s["max_path_error"].toDouble());
    // A bad sweep path stops before any run.
    const Result bad = run({"--headless", kScene, "--out", d.path(), "--sweep", "faults[3].time=1,2"});
    QCOMPARE(bad.code, 2);
    QVERIFY(bad.err.contains("faults[3]"));
  }

  void compareRunsEqualSeparateRunsBitForBit() {
    // B (three times the path speed) against A (the scene): each trajectory is the one a
    // run of its own gives, and comparison.json's differences are B - A of those runs.
    QTemporaryDir d, a, b;
    const QString speed = "tasks[1].path.speed=0.3";
    // B is held to 2 mm of path error, which the faster path exceeds (A keeps 0.5 mm).
    const QString tight = "expectations.max_path_error.max=0.002";
    const Result r = run({"--headless", kScene, "--out", d.path(), "--compare", speed, "--compare", tight});
    QCOMPARE(run({"--headless", kScene, "--out", a.path(), "--quiet"}).code, 0);
    const int codeB = run({"--headless", kScene, "--out", b.path(), "--quiet", "--set", speed, "--set", tight}).code;
    QCOMPARE(codeB, 1);
    QVERIFY2(r.code == 1, qPrintable(r.out + r.err));
    const QByteArray ta = readAll(d.filePath("a/trajectory.csv"));
    QVERIFY(ta.size() > 1000);
    QCOMPARE(ta, readAll(a.filePath("trajectory.csv")));
    QCOMPARE(readAll(d.filePath("b/trajectory.csv")), readAll(b.filePath("trajectory.csv")));
    QVERIFY(ta != readAll(d.filePath("b/trajectory.csv")));

    const QJsonObject sa = readJson(a.filePath("summary.json"));
    const QJsonObject sb = readJson(b.filePath("summary.json"));
    const QJsonObject c = readJson(d.filePath("comparison.json"));
    QVERIFY(!c["passed"].toBool());
    QVERIFY(c["a"].toObject()["passed"].toBool());
    QVERIFY(!c["b"].toObject()["passed"].toBool());
    QVERIFY(c["b"].toObject()["failed_expectations"].toArray().contains(QJsonValue("max_path_error")));
    QVERIFY(c["b"].toObject()["overrides"].toArray().contains(QJsonValue(speed)));
    // The label names the run by what changes it, not by its expectations.
    QCOMPARE(c["b"].toObject()["label"].toString(), "B: " + speed);
    const QJsonObject m = c["metrics"].toObject();
    for (const char* k : {"max_path_error", "min_task_scaling", "max_relative_position_error",
                          "mean_path_error", "steps"}) {
      const QJsonObject x = m[k].toObject();
      const double va = sa["metrics"].toObject()[k].toDouble(), vb = sb["metrics"].toObject()[k].toDouble();
      QCOMPARE(x["a"].toDouble(), va);
      QCOMPARE(x["b"].toDouble(), vb);
      QCOMPARE(x["b_minus_a"].toDouble(), vb - va);
    }
    QVERIFY(m["max_path_error"].toObject()["b_minus_a"].toDouble() > 0.003);  // 0.5 mm -> 4.3 mm
    // The per-run summaries are the separate runs' (but for the wall time).
    const QJsonObject da = readJson(d.filePath("a/summary.json"));
    QCOMPARE(da["max_path_error"].toDouble(), sa["max_path_error"].toDouble());
    QCOMPARE(readJson(d.filePath("b/summary.json"))["max_path_error"].toDouble(),
             sb["max_path_error"].toDouble());
    // Stdout: each run's expectations, then A, B and B - A.
    QVERIFY2(r.out.contains("B FAIL max_path_error"), qPrintable(r.out));
    QVERIFY(r.out.contains("B - A"));
    QVERIFY(r.out.contains("compare: A passed, B FAILED"));
  }

  void compareExits0WhenBothPass() {
    QTemporaryDir d;
    const Result r = run({"--headless", kScene, "--quiet", "--out", d.path(), "--compare",
                          "faults[0].reduction=0.8", "--compare", "tasks[0].gain=25"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QJsonObject c = readJson(d.filePath("comparison.json"));
    QVERIFY(c["passed"].toBool());
    QCOMPARE(int(c["b"].toObject()["overrides"].toArray().size()), 2);
    // --set applies to both runs, --compare to B alone; --duration too.
    const Result s = run({"--headless", kScene, "--quiet", "--out", d.path(), "--duration", "1",
                          "--set", "tasks[1].path.speed=0.12", "--compare", "tasks[0].gain=25"});
    QVERIFY2(s.code == 0, qPrintable(s.err));
    QCOMPARE(readJson(d.filePath("a/summary.json"))["steps"].toInt(), 200);
    QCOMPARE(readJson(d.filePath("b/summary.json"))["steps"].toInt(), 200);
    const QJsonArray ob = readJson(d.filePath("b/summary.json"))["overrides"].toArray();
    QVERIFY(ob.contains(QJsonValue("tasks[1].path.speed=0.12")) && ob.contains(QJsonValue("tasks[0].gain=25")));
    QVERIFY(!readJson(d.filePath("a/summary.json"))["overrides"].toArray().contains(QJsonValue("tasks[0].gain=25")));
  }

  void compareBadInputExits2NamingIt() {
    QTemporaryDir d;
    Result r = run({"--headless", kScene, "--out", d.path(), "--compare", "tasks[1].gian=2"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("--compare tasks[1].gian"), qPrintable(r.err));
    QVERIFY(!QFile::exists(d.filePath("comparison.json")));
    QVERIFY(!QFile::exists(d.filePath("a/trajectory.csv")));
    r = run({"--headless", kScene, "--out", d.path(), "--compare", "faults[4].time=1"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("faults[4]"), qPrintable(r.err));
    r = run({"--headless", kScene, "--compare", "controller.solver=fastest"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("controller.solver"), qPrintable(r.err));
    r = run({"--headless", kScene, "--compare", "novalue"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("PATH=VALUE"), qPrintable(r.err));
    r = run({"--headless", kScene, "--comparison", "obstacle task off"});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("suggests no comparisons"), qPrintable(r.err));
    r = run({"--headless", kScene, "--compare", "tasks[0].gain=25", "--sweep", "tasks[1].gain=1,2",
             "--out", d.path()});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("--sweep"));
    QVERIFY(!QFile::exists(d.filePath("sweep.csv")));
  }

  void compareFiguresArePairedPngAndSvg() {
    QTemporaryDir d;
    const QString figs = d.filePath("figs");
    const Result r = run({"--headless", kScene, "--quiet", "--figures", figs, "--duration", "1",
                          "--compare", "tasks[2].enabled=false"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    for (const char* stem : {"compare_configuration", "compare_errors", "compare_joint_positions",
                             "compare_joint_velocities", "compare_relative_manipulability",
                             "compare_scale_factor"}) {
      const QString png = figs + "/" + stem + ".png";
      QImage img(png);
      QVERIFY2(!img.isNull(), qPrintable(png));
      QSet<QRgb> colours;
      for (int y = 0; y < img.height() && colours.size() < 10; y += 7)
        for (int x = 0; x < img.width(); x += 7) colours.insert(img.pixel(x, y));
      QVERIFY2(colours.size() > 2, qPrintable(png + " is blank"));
      const QByteArray svg = readAll(figs + "/" + stem + ".svg");
      QVERIFY2(svg.contains("</svg>"), stem);
      // The legend names both runs.
      QVERIFY2(svg.contains("A: sim.duration=1"), stem);
      QVERIFY2(svg.contains("B: tasks[2].enabled=false"), stem);
    }
  }

  void exportAndReplayBaxter() {
    QTemporaryDir d;
    const QString csv = d.filePath("baxter.csv");
    Result r = run({"--headless", kBaxter, "--export", "baxter-csv", "--out", csv});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    const QStringList lines = csvLines(csv);
    QVERIFY(lines[0].startsWith("time,left_s0,left_s1,"));
    QCOMPARE(int(lines.size()), 1 + 251);  // 2.5 s at 100 Hz, both ends
    r = run({"--headless", "--replay", csv, "--robot", "baxter", "--max-drift", "0.001"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY(r.out.contains("251 points"));
    QVERIFY2(r.out.contains("PASS relative pose drift"), qPrintable(r.out));
    // Wrong robot for the file: a consistency failure.
    r = run({"--headless", "--replay", csv, "--robot", "lwr4plus"});
    QCOMPARE(r.code, 1);
    r = run({"--headless", "--replay", csv, "--robot", "no_such_robot"});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("no_such_robot"));
    r = run({"--headless", "--replay", d.filePath("none.csv"), "--robot", "baxter"});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("none.csv"));
  }

  // Issue 13: Baxter Case II's lesson says w1 crosses its limit while its export said
  // "within the limits". Both are true of different limits; export and replay now name
  // both: the robot's (a violation refuses, not here) and the scene's task limits (w1, the
  // scene's A6, crossed by about 0.026 rad; w0, A5, kept).
  void exportAndReplayReportTaskLimits() {
    QTemporaryDir d;
    const QString scene = QStringLiteral(DAL_SCENES_DIR) + "/baxter_circle_case_II.json";
    const QString csv = d.filePath("case_II.csv");
    Result r = run({"--headless", scene, "--export", "baxter-csv", "--out", csv});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY2(r.out.contains("within the robot's limits"), qPrintable(r.out));
    QVERIFY2(r.out.contains("task limits (the scene's joint-limit task"), qPrintable(r.out));
    QVERIFY2(r.out.contains("INFO task limit left_w0 (scene A5) [") && r.out.contains("rad: kept"), qPrintable(r.out));
    const QRegularExpression w1("INFO task limit left_w1 \\(scene A6\\) \\[[^]]*, 0\\.75\\] rad: crossed, above the "
                                "upper limit by up to (0\\.0[0-9]+) rad");
    const QRegularExpressionMatch m = w1.match(r.out);
    QVERIFY2(m.hasMatch(), qPrintable(r.out));
    QVERIFY2(std::abs(m.captured(1).toDouble() - 0.026) < 0.002, qPrintable(m.captured(1)));
    // Replay with the scene: the robot's check as before, plus the same task-limit lines.
    r = run({"--headless", scene, "--replay", csv, "--robot", "baxter"});
    QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
    QVERIFY(r.out.contains("PASS limits"));
    QVERIFY2(w1.match(r.out).hasMatch(), qPrintable(r.out));
    // Without a scene the replay knows no task limits and says nothing of them.
    r = run({"--headless", "--replay", csv, "--robot", "baxter"});
    QVERIFY(!r.out.contains("task limit"));
  }

  void exportRefusesAndValidates() {
    QTemporaryDir d;
    Result r = run({"--headless", kBaxter, "--export", "pdf", "--out", d.filePath("x")});
    QCOMPARE(r.code, 2);
    QVERIFY(r.err.contains("baxter-csv") && r.err.contains("ros-yaml") && r.err.contains("krl"));
    // Inline planar chains stand for no robot.
    r = run({"--headless", kScene, "--export", "csv", "--out", d.filePath("x.csv")});
    QCOMPARE(r.code, 2);
    QVERIFY2(r.err.contains("stands for no real robot"), qPrintable(r.err));
    // Past the velocity limit (joints overridden faster than Baxter's 1.5 rad/s, path sped
    // up): refused and nothing written; --force writes and says so.
    const QStringList fast = {"--headless", kBaxter, "--export", "baxter-csv", "--out",
                              d.filePath("fast.csv"),
                              "--set", "arms[0].joints=[{\"velocity\":10},{\"velocity\":10},{\"velocity\":10}]",
                              "--set", "arms[1].joints=[{\"velocity\":10},{\"velocity\":10},{\"velocity\":10}]",
                              "--set", "tasks[1].path.speed=1.5", "--set", "tasks[1].path.to=[0.5647,0.3]"};
    r = run(fast);
    QCOMPARE(r.code, 1);
    QVERIFY2(r.err.contains("refused"), qPrintable(r.err));
    QVERIFY(!QFile::exists(d.filePath("fast.csv")));
    r = run(QStringList(fast) << "--force");
    QCOMPARE(r.code, 0);
    QVERIFY(r.err.contains("forced"));
    QVERIFY(QFile::exists(d.filePath("fast.csv")));
  }
};

QTEST_GUILESS_MAIN(TestHeadless)
#include "test_headless.moc"
