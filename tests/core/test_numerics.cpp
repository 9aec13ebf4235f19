// Numerical faults: scenes built to hit the controller's degenerate cases. Each runs a
// Simulation for a few hundred steps; no NaN may ever reach q or dq, and the StepReport's
// degraded flags (core/control/controller.h) must say what happened.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sim/simulation.h"

using namespace dal;

namespace {

constexpr double kPi = 3.14159265358979323846;

ArmSpec arm(const char* name, double x, double y, double theta, std::vector<double> q0,
            std::vector<double> lengths = {1, 1, 1}) {
  ArmSpec a;
  a.name = name;
  a.robot = "planar";
  a.model = RobotModel::planarChain(lengths);
  for (auto& j : a.model.joints) {
    j.lower = -2 * kPi;
    j.upper = 2 * kPi;
    j.velocity = 1.0;
  }
  a.base = planarPose(x, y, theta);
  a.base_rpy = Vec3(0, 0, theta);
  a.q0 = std::move(q0);
  return a;
}

TaskSpec relative() {
  TaskSpec t;
  t.type = TaskType::Relative;
  t.priority = 1;
  t.gain = 10;
  return t;
}

TaskSpec lineTo(const Vec3& from, const Vec3& to, double speed) {
  TaskSpec t;
  t.type = TaskType::Absolute;
  t.priority = 2;
  t.gain = 5;
  t.path.kind = Path::Kind::Line;
  t.path.from = from;
  t.path.to = to;
  t.path.speed = speed;
  return t;
}

Scene dualScene(ArmSpec a, ArmSpec b, Solver solver) {
  Scene s;
  s.name = "numerics";
  s.arms = {std::move(a), std::move(b)};
  s.master = 0;
  s.controller.solver = solver;
  s.dt = 0.01;
  s.duration = 5;
  return s;
}

struct StepsResult {
  unsigned degraded = 0;  ///< OR of every step's flags
  int steps = 0;
  bool finite = true;
  int firstNonFinite = -1;
  double maxAbsDq = 0;      ///< largest |dq_i| commanded, rad/s
  double maxRelPos = 0;     ///< largest relative position error, m
};

// Runs `steps` steps, checking q and dq after each.
StepsResult run(Simulation& sim, int steps) {
  StepsResult r;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    ++r.steps;
    r.degraded |= sim.report().degraded;
    r.maxAbsDq = std::max(r.maxAbsDq, sim.report().dq.cwiseAbs().maxCoeff());
    r.maxRelPos = std::max(r.maxRelPos, sim.report().rel_pos_error);
    if (!sim.q().allFinite() || !sim.report().dq.allFinite()) {
      r.finite = false;
      if (r.firstNonFinite < 0) r.firstNonFinite = k + 1;
    }
  }
  return r;
}

QString flags(unsigned d) {
  QStringList l;
  if (d & kSingular) l << "singular";
  if (d & kDamped) l << "damped";
  if (d & kScaled) l << "scaled";
  if (d & kSupervisorRaised) l << "raised";
  if (d & kInfeasible) l << "infeasible";
  if (d & kNonFinite) l << "nonfinite";
  return l.isEmpty() ? "none" : l.join('|');
}

}  // namespace

class TestNumerics : public QObject {
  Q_OBJECT
 private slots:
  void stretchedSingular_data();
  void stretchedSingular();
  void coincidentBases();
  void obstacleInsideLink();
  void allJointsLocked();
  void nonFiniteTarget();
};

// Arm A fully stretched along +x (q = 0: the 3 x 3 planar Jacobian has rank 2), and the
// path pulls the master further out, so the arm stays at the singularity.
// "near": bent by 1e-9 rad at the elbow, so that the lost direction keeps a singular value
// of about 1e-9 instead of an exact zero (q = 0 makes J's x row exactly 0, which no inverse
// can amplify): there the rank tolerance is what keeps the rates bounded. DLS has no near
// row: its damped inverse is not truncated, only bounded by 1 / 2k (k = 0.01), and with the
// path pulling metres out of reach it folds the arm at up to 322 rad/s, which loses the
// grasp (3.3 m) at this dt; that is the damping's trade-off (3.11), not a numerical fault.
void TestNumerics::stretchedSingular_data() {
  QTest::addColumn<int>("solver");
  QTest::addColumn<unsigned>("expected");
  QTest::addColumn<double>("bend");
  QTest::newRow("pinv") << int(Solver::Pinv) << unsigned(kSingular) << 0.0;
  QTest::newRow("dls") << int(Solver::DLS) << unsigned(kDamped) << 0.0;
  QTest::newRow("sns") << int(Solver::SNS) << unsigned(kSingular) << 0.0;
  QTest::newRow("pinv near") << int(Solver::Pinv) << unsigned(kSingular) << 1e-9;
  QTest::newRow("sns near") << int(Solver::SNS) << unsigned(kSingular) << 1e-9;
}

void TestNumerics::stretchedSingular() {
  QFETCH(int, solver);
  QFETCH(unsigned, expected);
  QFETCH(double, bend);
  // A at the origin stretched to (3, 0); B at (5, 0) facing A, bent, holding A's tip.
  // B's end-effector: base (5,0) theta pi, q = [0.5, -1, 0.5] (ends at x ~ 3.3).
  Scene s = dualScene(arm("A", 0, 0, 0, {0, bend, 0}), arm("B", 5, 0, kPi, {0.5, -1.0, 0.5}),
                      static_cast<Solver>(solver));
  s.tasks = {relative(), lineTo(Vec3(3, 0, 0), Vec3(6, 0, 0), 0.5)};
  Simulation sim(s);
  const StepsResult r = run(sim, 400);
  const Vec3 ee = sim.controller().chain(0).ee.translation();
  qInfo("stretched (%s): flags %s, ee (%.17g, %.17g), max |dq| %.3g rad/s, max rel_pos_error %.3g m",
        QTest::currentDataTag(), qPrintable(flags(r.degraded)), ee.x(), ee.y(), r.maxAbsDq, r.maxRelPos);
  QVERIFY2(r.finite, qPrintable(QString("non-finite at step %1").arg(r.firstNonFinite)));
  QVERIFY2(r.degraded & expected, qPrintable("flags " + flags(r.degraded)));
  QVERIFY(!(r.degraded & kNonFinite));
  // The path pulls along the lost direction (x), which no joint velocity can give: the
  // solver must command (almost) nothing rather than amplify the vanished singular value,
  // so the arm stays stretched at (3, 0) and the grasp holds. Measured: dq = 0 and
  // ee = (3, 0) exactly at q = 0; near it, |dq| <= 4.3e-10 rad/s and ee within 2.3e-10 m.
  // An inverse that keeps the 1e-9 singular value (no rank truncation, no damping) gives
  // 5e8 rad/s and loses the grasp by metres.
  QVERIFY2(r.maxAbsDq <= 2e-9, qPrintable(QString("max |dq| %1 rad/s").arg(r.maxAbsDq)));
  QVERIFY2((ee - Vec3(3, 0, 0)).norm() <= 1e-9, qPrintable(QString("ee (%1, %2)").arg(ee.x()).arg(ee.y())));
  QVERIFY2(r.maxRelPos <= 1e-9, qPrintable(QString("rel_pos_error %1 m").arg(r.maxRelPos)));
}

// Both bases at the same point and the same initial configuration: the end-effectors
// coincide (relative position zero) and every link overlaps its twin.
void TestNumerics::coincidentBases() {
  Scene s = dualScene(arm("A", 0, 0, 0, {0.3, 0.6, -0.4}), arm("B", 0, 0, 0, {0.3, 0.6, -0.4}), Solver::Pinv);
  s.tasks = {relative(), lineTo(Vec3::Zero(), Vec3(1.5, 1.0, 0), 0.2)};
  // Path from the master's actual start.
  {
    Simulation probe(s);
    s.tasks[1].path.from = probe.controller().chain(0).ee.translation();
  }
  Simulation sim(s);
  const StepsResult r = run(sim, 400);
  qInfo("coincident bases: flags %s, rel_pos_error %.3g m", qPrintable(flags(r.degraded)),
        sim.report().rel_pos_error);
  QVERIFY2(r.finite, qPrintable(QString("non-finite at step %1").arg(r.firstNonFinite)));
  QVERIFY(!(r.degraded & kNonFinite));
  QVERIFY(sim.report().rel_pos_error < 1e-3);  // the coincident grasp is held
}

// A circular obstacle centred on the middle of arm A's second link, with the obstacle task
// on: distance <= 0 and a gradient direction that is not defined at the centre.
void TestNumerics::obstacleInsideLink() {
  Scene s = dualScene(arm("A", 0, 0, 0, {0.0, 0.0, 0.0}), arm("B", 5, 0, kPi, {0.5, -1.0, 0.5}), Solver::Pinv);
  Obstacle o;
  o.name = "inside";
  o.center = Vec3(1.5, 0, 0);  // on the axis of link 2 (from x = 1 to x = 2)
  o.radius = 0.02;
  s.obstacles = {o};
  TaskSpec ob;
  ob.type = TaskType::Obstacle;
  ob.priority = 3;
  ob.gain = 2;
  ob.threshold = 0.2;
  s.tasks = {relative(), lineTo(Vec3(3, 0, 0), Vec3(2.5, 1.0, 0), 0.1), ob};
  // The master starts stretched at (3, 0); B starts where its own q0 puts it: the
  // relative task holds whatever that grasp is.
  Simulation sim(s);
  sim.step();
  const StepReport first = sim.report();
  qInfo("first step: closest valid %d arm %d link %d distance %.6g normal (%g %g %g) k_a %.6g dq %g %g %g",
        first.closest.valid, first.closest.arm, first.closest.link, first.closest.distance, first.closest.normal.x(),
        first.closest.normal.y(), first.closest.normal.z(), first.k_a, first.dq(0), first.dq(1), first.dq(2));
  const StepsResult r = run(sim, 399);
  qInfo("obstacle inside link: flags %s, closest distance at end %.6g m (arm %d link %d), k_a %.3g, "
        "max rel_pos_error %.3g, path error %.3g, max |dq| %.3g",
        qPrintable(flags(r.degraded)), sim.report().closest.distance, sim.report().closest.arm,
        sim.report().closest.link, sim.report().k_a, r.maxRelPos, sim.report().path_error, r.maxAbsDq);
  QVERIFY2(r.finite, qPrintable(QString("non-finite at step %1").arg(r.firstNonFinite)));
  QVERIFY(!(r.degraded & kNonFinite));
  // The case is reached: at the start the obstacle is inside link 2 (distance -0.04 m:
  // radius 0.02 m plus half the link width), the direction is still a unit vector and the
  // task is on (k_a > 0, 5.6).
  QVERIFY(first.closest.valid);
  QCOMPARE(first.closest.arm, 0);
  QCOMPARE(first.closest.link, 1);
  QVERIFY2(first.closest.distance <= 0, qPrintable(QString::number(first.closest.distance)));
  QVERIFY(std::abs(first.closest.normal.norm() - 1) <= 1e-12);
  QVERIFY(std::isfinite(first.k_a) && first.k_a > 0);
  // And it is left: the obstacle task pushes the link out past its threshold (measured
  // 0.326 m at the end, k_a back to 0) while the grasp holds (largest relative position
  // error 2.7e-4 m) and no joint rate runs away (largest |dq| 1.02 rad/s). A direction
  // that points the wrong way inside the link pulls the link onto the obstacle instead.
  QVERIFY2(sim.report().closest.distance >= ob.threshold,
           qPrintable(QString("distance at the end %1 m").arg(sim.report().closest.distance)));
  QCOMPARE(sim.report().k_a, 0.0);
  QVERIFY2(r.maxRelPos <= 1e-3, qPrintable(QString("rel_pos_error %1 m").arg(r.maxRelPos)));
  QVERIFY2(r.maxAbsDq <= 5, qPrintable(QString("max |dq| %1 rad/s").arg(r.maxAbsDq)));
}

// Every joint of arm A locked at t = 0 (velocity bound 0). A locked joint cannot move, so
// arm A's q must stay exactly at q0; with SNS the bounds make the task infeasible or scaled.
void TestNumerics::allJointsLocked() {
  for (Solver solver : {Solver::Pinv, Solver::SNS}) {
    Scene s = dualScene(arm("A", 0, 0, 0, {0.4, 0.8, -0.6}), arm("B", 3, 0, kPi, {0.4, -0.8, 0.6}), solver);
    Simulation probe(s);
    const Vec3 p0 = probe.controller().chain(0).ee.translation();
    s.tasks = {relative(), lineTo(p0, p0 + Vec3(0.5, 0.3, 0), 0.2)};
    Simulation sim(s);
    for (int j = 0; j < 3; ++j) {
      FaultSpec f;
      f.arm = 0;
      f.joint = j;
      f.kind = FaultSpec::Kind::Locked;
      sim.addFault(f);
    }
    const StepsResult r = run(sim, 400);
    qInfo("all joints of A locked (%s): flags %s, path error %.3g m", solver == Solver::SNS ? "sns" : "pinv",
          qPrintable(flags(r.degraded)), sim.report().path_error);
    QVERIFY2(r.finite, qPrintable(QString("non-finite at step %1").arg(r.firstNonFinite)));
    QVERIFY(!(r.degraded & kNonFinite));
    for (int i = 0; i < 3; ++i) QCOMPARE(sim.q()(i), s.arms[0].q0[i]);
    QVERIFY(sim.report().path_error > 0.1);  // the master cannot follow
    if (solver == Solver::SNS) QVERIFY2(r.degraded & (kInfeasible | kScaled), qPrintable(flags(r.degraded)));
  }
}

// A NaN target (e.g. from a broken GUI edit): the controller must flag kNonFinite and
// command zero velocity, so q does not move and stays finite.
void TestNumerics::nonFiniteTarget() {
  Scene s = dualScene(arm("A", 0, 0, 0, {0.4, 0.8, -0.6}), arm("B", 3, 0, kPi, {0.4, -0.8, 0.6}), Solver::Pinv);
  Simulation probe(s);
  const Vec3 p0 = probe.controller().chain(0).ee.translation();
  s.tasks = {relative(), lineTo(p0, p0 + Vec3(0.5, 0.3, 0), 0.2)};
  Simulation sim(s);
  run(sim, 50);
  const VecN before = sim.q();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  sim.setTarget(Vec3(nan, 1.0, 0));
  const StepsResult r = run(sim, 100);
  qInfo("NaN target: flags %s", qPrintable(flags(r.degraded)));
  QVERIFY(r.finite);
  QVERIFY2(r.degraded & kNonFinite, qPrintable(flags(r.degraded)));
  QVERIFY(sim.report().dq.isZero(0));
  QVERIFY((sim.q() - before).isZero(0));
  // Recovers once the target is finite again.
  sim.setTarget(p0);
  sim.step();
  QVERIFY(!(sim.report().degraded & kNonFinite));
}

QTEST_APPLESS_MAIN(TestNumerics)
#include "test_numerics.moc"
