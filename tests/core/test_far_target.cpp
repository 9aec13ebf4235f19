// The sandbox's target thrown far outside the workspace (issue 18, point 5): the grasp
// holds. The mechanism, shown by the unbounded variant: with pinv and no joint-rate bound,
// the absolute task's feedback K e on a metres-long error asks for hundreds of rad/s; the
// relative level still gives J_R dq = K_R e_R, but the Euler step (2.27) leaves a residual of
// order |dq|^2 dt^2 each step, far more than K_R dt e_R takes back, and e_R grows to tens of
// centimetres. With the sandbox's 1 rad/s bounds, SNS (3.21) scales the absolute task
// (flag kScaled, visible in the read-out) and leaves level 1 whole. Where the grasp does
// break, it is never silent: each such step carries kGraspLost ("grasp-lost").
#include <QtTest>

#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {

struct FarRun {
  double max_e_R = 0, max_rate = 0;
  bool scaled = false;
  long over_tolerance = 0, flagged = 0;  // steps with e_R past the grasp tolerance; of them flagged
};

// Settles 0.4 s at the scene's own target, then holds `goal` for `seconds`.
FarRun holdFar(const Scene& s, const Vec3& goal, double seconds) {
  Simulation sim(s);
  while (sim.t() < 0.4) sim.step();
  sim.setTarget(goal);
  FarRun r;
  const double t_end = sim.t() + seconds;
  while (sim.t() < t_end) {
    sim.step();
    r.max_e_R = std::max(r.max_e_R, sim.report().rel_pos_error);
    r.max_rate = std::max(r.max_rate, sim.report().dq.cwiseAbs().maxCoeff());
    r.scaled |= (sim.report().degraded & kScaled) != 0;
    if (sim.report().rel_pos_error > kGraspPosTolerance) {
      ++r.over_tolerance;
      r.flagged += (sim.report().degraded & kGraspLost) != 0;
    }
  }
  return r;
}

Scene sandbox() { return loadScene(std::string(DAL_SCENES_DIR) + "/sandbox.json").scene; }

}  // namespace

class TestFarTarget : public QObject {
  Q_OBJECT
 private slots:
  void graspHolds_data() {
    QTest::addColumn<double>("x");
    QTest::addColumn<double>("y");
    QTest::newRow("3,3") << 3.0 << 3.0;
    QTest::newRow("0,-5") << 0.0 << -5.0;
    QTest::newRow("25,0") << 25.0 << 0.0;
    QTest::newRow("-3,-3") << -3.0 << -3.0;
  }
  void graspHolds() {
    QFETCH(double, x);
    QFETCH(double, y);
    const FarRun r = holdFar(sandbox(), Vec3(x, y, 0), 10.0);
    QVERIFY2(r.max_e_R < 1e-4, qPrintable(QString("e_R reached %1 m").arg(r.max_e_R)));
    QVERIFY(r.max_rate <= 1.0 + 1e-9);
    QVERIFY(r.scaled);  // the absolute task gave way, and says so
    QCOMPARE(r.over_tolerance, 0L);
  }

  // The mechanism: the same scene without rate bounds, solved by pinv.
  void unboundedRatesBreakTheGrasp() {
    Scene s = sandbox();
    s.controller.solver = Solver::Pinv;
    for (ArmSpec& a : s.arms)
      for (int j = 0; j < a.model.dof(); ++j) a.model.joints[j].velocity = std::numeric_limits<double>::infinity();
    const FarRun r = holdFar(s, Vec3(3, 3, 0), 10.0);
    QVERIFY2(r.max_rate > 100, qPrintable(QString("max rate %1 rad/s").arg(r.max_rate)));
    QVERIFY2(r.max_e_R > 0.1, qPrintable(QString("e_R %1 m").arg(r.max_e_R)));
    // Never silently: every step past the grasp tolerance carries kGraspLost, which the
    // read-out prints as "grasp-lost".
    QVERIFY(r.over_tolerance > 0);
    QCOMPARE(r.flagged, r.over_tolerance);
    QVERIFY(describeDegraded(kGraspLost) == "grasp-lost");
  }
};

QTEST_GUILESS_MAIN(TestFarTarget)
#include "test_far_target.moc"
