// Export -> file -> replay reproduces the simulated end-effector motion (hardware issue):
// a Baxter SDK CSV of the Baxter circle and an LWR4+ ROS YAML of the woodblock scene are
// written, read back, and their forward kinematics compared with the simulation's.
#include <QTemporaryDir>
#include <QtTest>

#include "core/io/atomic_file.h"
#include "core/io/scene_io.h"
#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {
Scene preset(const char* name, double duration) {
  Scene s = loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene;
  s.duration = duration;
  return s;
}

// Trajectory of the given arms (joint offsets into q) with the models' joint names.
Trajectory fromSamples(const Scene& s, const std::vector<Sample>& samples,
                       const std::vector<int>& arms, const std::string& robot) {
  Trajectory tr;
  tr.robot = robot;
  tr.scene = s.name;
  for (int a : arms)
    for (const auto& j : s.arms[a].model.joints) tr.joint_names.push_back(j.name);
  for (const Sample& x : samples) {
    TrajectoryPoint p;
    p.t = x.t;
    for (int a : arms) {
      const int off = a ? s.arms[0].model.dof() : 0;
      for (int j = 0; j < s.arms[a].model.dof(); ++j) {
        p.q.push_back(x.q(off + j));
        p.dq.push_back(x.dq(off + j));
      }
    }
    tr.points.push_back(p);
  }
  return tr;
}

// Largest end-effector distance between the replayed file and the simulation at the
// file's time stamps (which fall on simulation steps).
double eeDeviation(const Scene& s, const std::vector<Sample>& samples, const Trajectory& back,
                   const std::vector<int>& arms) {
  double worst = 0;
  for (const TrajectoryPoint& p : back.points) {
    const size_t k = static_cast<size_t>(std::llround(p.t / s.dt));
    if (k >= samples.size()) continue;
    size_t col = 0;
    for (int a : arms) {
      const int off = a ? s.arms[0].model.dof() : 0;
      ChainData file, sim;
      forwardKinematics(s.arms[a].model, s.arms[a].base, p.q.data() + col, file);
      forwardKinematics(s.arms[a].model, s.arms[a].base, samples[k].q.data() + off, sim);
      worst = std::max(worst, (file.ee.translation() - sim.ee.translation()).norm());
      col += s.arms[a].model.dof();
    }
  }
  return worst;
}
}  // namespace

class TestExportReplay : public QObject {
  Q_OBJECT
 private slots:
  void baxterCsvReproducesTheCircle() {
    const Scene s = preset("baxter_circle_case_III", 6.0);
    Simulation sim(s);
    sim.run();
    const Trajectory tr = resample(fromSamples(s, sim.samples(), {0, 1}, "baxter"), 100);
    QTemporaryDir dir;
    const std::string path = dir.filePath("circle.csv").toStdString();
    std::string report;
    exportTrajectory(tr, "baxter-csv", path, {s.arms[0].model, s.arms[1].model}, false, report);
    const Trajectory back = loadTrajectory(path);
    QCOMPARE(back.joint_names, baxterJointNames());
    QVERIFY(back.points.size() >= 600);
    QCOMPARE(back.points.front().t, 0.0);
    const double dev = eeDeviation(s, sim.samples(), back, {0, 1});
    qInfo("Baxter CSV replay: %zu points, end-effector deviation %.3g m", back.points.size(), dev);
    QVERIFY2(dev < 1e-3, qPrintable(QString::number(dev)));
  }

  void lwrYamlReproducesTheWoodblockCircle() {
    const Scene s = preset("jaco_lwr_woodblock_case_C", 6.0);
    Simulation sim(s);
    sim.run();
    const Trajectory tr = resample(fromSamples(s, sim.samples(), {1}, "lwr4plus"), 100);
    QTemporaryDir dir;
    const std::string path = dir.filePath("lwr.yaml").toStdString();
    std::string report;
    exportTrajectory(tr, "ros-yaml", path, {s.arms[1].model}, false, report);
    const std::string text = readFile(path);
    QVERIFY(text.find("joint_names: [lwr_a1_joint, lwr_a2_joint, lwr_e1_joint") != std::string::npos);
    const Trajectory back = loadTrajectory(path);
    QCOMPARE(back.joint_names, lwrJointNames());
    for (size_t i = 1; i < back.points.size(); ++i) QVERIFY(back.points[i].t > back.points[i - 1].t);
    const double dev = eeDeviation(s, sim.samples(), back, {1});
    qInfo("LWR YAML replay: %zu points, end-effector deviation %.3g m", back.points.size(), dev);
    QVERIFY2(dev < 1e-3, qPrintable(QString::number(dev)));
  }
};

QTEST_GUILESS_MAIN(TestExportReplay)
#include "test_export_replay.moc"
