// The path time law (issue 13): every path kind moves from its start time on, so the
// velocity commanded at t is the path's velocity at t (its right derivative), including
// t = start_time; and a simulation's record ends with the state reached at t = T.
#include <QtTest>

#include <cmath>

#include "core/control/path.h"
#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {
// Forward difference of p over a short interval starting at t.
Vec3 slope(const Path& path, double t, double h = 1e-6) {
  Vec3 p0, p1, v;
  evaluatePath(path, t, p0, v);
  evaluatePath(path, t + h, p1, v);
  return (p1 - p0) / h;
}
}  // namespace

class TestPath : public QObject {
  Q_OBJECT

 private slots:
  void lineMovesAtItsStartTime() {
    Path l;
    l.kind = Path::Kind::Line;
    l.from = Vec3(0, 1, 0);
    l.to = Vec3(1, 1, 0);
    l.speed = 0.1;
    l.start_time = 0.5;
    Vec3 p, v;
    evaluatePath(l, 0.5, p, v);  // at the start: still at `from`, already moving
    QVERIFY((p - l.from).norm() < 1e-15);
    QVERIFY((v - Vec3(0.1, 0, 0)).norm() < 1e-15);
    QVERIFY((v - slope(l, 0.5)).norm() < 1e-8);
    evaluatePath(l, 0.5 - 1e-9, p, v);  // before it: at rest
    QCOMPARE(v.norm(), 0.0);
    evaluatePath(l, 10.5, p, v);  // 1 m at 0.1 m/s: arrived at 10.5 s, at rest there
    QVERIFY((p - l.to).norm() < 1e-12);
    QCOMPARE(v.norm(), 0.0);
    evaluatePath(l, 5.5, p, v);  // half way
    QVERIFY((p - Vec3(0.5, 1, 0)).norm() < 1e-12);
    QVERIFY((v - slope(l, 5.5)).norm() < 1e-8);
  }

  void waypointsMoveAtTheFirstTime() {
    Path w;
    w.kind = Path::Kind::Waypoints;
    w.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)};
    w.times = {1, 3, 4};
    Vec3 p, v;
    evaluatePath(w, 1, p, v);
    QVERIFY((p - w.points[0]).norm() < 1e-15);
    QVERIFY((v - Vec3(0.5, 0, 0)).norm() < 1e-15);
    evaluatePath(w, 3, p, v);  // segments are [T[k-1], T[k]): at 3 s the second one runs
    QVERIFY((p - w.points[1]).norm() < 1e-15);
    QVERIFY((v - Vec3(0, 2, 0)).norm() < 1e-15);
    for (double t : {1.0, 2.0, 3.0, 3.5}) {
      evaluatePath(w, t, p, v);
      QVERIFY2((v - slope(w, t)).norm() < 1e-6, qPrintable(QString::number(t)));
    }
    evaluatePath(w, 0.999, p, v);
    QCOMPARE(v.norm(), 0.0);
    evaluatePath(w, 4, p, v);
    QVERIFY((p - w.points[2]).norm() < 1e-15);
    QCOMPARE(v.norm(), 0.0);
  }

  void circleMovesAtItsStartTime() {
    Path c;
    c.kind = Path::Kind::Circle;
    c.center = Vec3(0, 0, 0);
    c.radius = 0.13;
    c.period = 35;
    c.start_time = 2;
    Vec3 p, v;
    evaluatePath(c, 2, p, v);
    QVERIFY(std::abs(v.norm() - 0.13 * 2 * M_PI / 35) < 1e-15);
    QVERIFY((v - slope(c, 2)).norm() < 1e-7);
    evaluatePath(c, 1.9, p, v);
    QCOMPARE(v.norm(), 0.0);
  }

  // The closed loop commands the path's velocity from the first step: with the master on
  // the path at t = 0, q moves in the first step (before, dq = 0 in the first row).
  void firstStepCommandsThePathVelocity() {
    Scene s = loadScene(std::string(DAL_SCENES_DIR) + "/hierarchy_example.json").scene;
    s.duration = 0.05;
    Simulation sim(s);
    sim.run();
    const auto& S = sim.samples();
    QVERIFY(S.front().dq.norm() > 0.1);
    // Records t = 0, dt, ..., T: steps + 1 instants, the last at T with final_q_ from it.
    QCOMPARE(static_cast<int>(S.size()), sim.steps() + 1);
    QCOMPARE(S.back().t, sim.t());
    QCOMPARE(S.back().q, sim.q());
    const Metrics m = sim.metrics();
    QCOMPARE(m.at("final_q_A1"), sim.q()(0));
    // Going on after run() does not evaluate the instant T twice.
    sim.step();
    QCOMPARE(static_cast<int>(sim.samples().size()), sim.steps());
  }
};

QTEST_APPLESS_MAIN(TestPath)
#include "test_path.moc"
