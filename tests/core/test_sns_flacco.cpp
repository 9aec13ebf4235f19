// The tool's SNS against Flacco's algorithm written independently (tests/common/flacco_sns.h)
// and against the best scale any saturation set reaches (issue 22, points 1 and 1b):
// - the task scaling factor refuses a set only by Flacco's conditions;
// - on seeded random 6 x 7 problems and the LWR4+ the single-task SNS equals Flacco's SNS and
//   is below the exhaustive best s no more often than Flacco's algorithm itself;
// - the whole sns_example run (section 3.2.4) equals Flacco's SNS stepped on its own planar
//   kinematics, with the path evaluated at the clock time t;
// - in the multi-level stack no level's scale falls below what that level reaches alone
//   given the levels above: s_1 is at least the single-task SNS of level 1.
#include <QtTest>

#include <random>

#include "core/control/controller.h"
#include "core/control/path.h"
#include "core/control/sns.h"
#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"
#include "core/sim/simulation.h"
#include "tests/common/flacco_sns.h"
#include "tests/common/sns_scenes.h"

using namespace dal;
using dal::testing::bestScale;
using dal::testing::flaccoSns;

namespace {
Scene preset(const std::string& name) {
  return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene;
}

Eigen::VectorXd toX(const VecN& v) { return Eigen::VectorXd(v); }

struct Tally {
  int problems = 0, below_best = 0, below_best_ref = 0, scaled = 0;
  double worst_dq = 0, worst_s = 0, worst_task = 0, worst_bound = 0;
};

// One single-task problem: the tool, Flacco's algorithm and the exhaustive best.
void compare(const MatTN& J, const VecT& x, const VecN& lo, const VecN& hi, double tol, Tally& t) {
  VecN dq;
  const SnsResult r = snsVelocity(J, x, lo, hi, tol, dq);
  const Eigen::MatrixXd Jx = J;
  const Eigen::VectorXd xx = x, lx = toX(lo), hx = toX(hi);
  const testing::FlaccoResult f = flaccoSns(Jx, xx, lx, hx, tol);
  const double best = bestScale(Jx, xx, lx, hx, tol);
  ++t.problems;
  t.scaled += r.s < 1;
  t.worst_dq = std::max(t.worst_dq, (toX(dq) - f.dq).cwiseAbs().maxCoeff());
  t.worst_s = std::max(t.worst_s, std::abs(r.s - f.s));
  t.worst_task = std::max(t.worst_task, (J * dq - r.s * x).cwiseAbs().maxCoeff());
  t.worst_bound = std::max({t.worst_bound, (dq - hi).maxCoeff(), (lo - dq).maxCoeff()});
  t.below_best += r.s < best - 1e-9;
  t.below_best_ref += f.s < best - 1e-9;
}

QString describe(const char* name, const Tally& t) {
  return QString("%1: %2 problems, %3 scaled; below the best s: tool %4, Flacco %5; |dq - Flacco| %6, "
                 "|s - Flacco| %7, task error %8, bound excess %9")
      .arg(name)
      .arg(t.problems)
      .arg(t.scaled)
      .arg(t.below_best)
      .arg(t.below_best_ref)
      .arg(t.worst_dq, 0, 'g', 3)
      .arg(t.worst_s, 0, 'g', 3)
      .arg(t.worst_task, 0, 'g', 3)
      .arg(std::max(0.0, t.worst_bound), 0, 'g', 3);
}

void checkTally(const char* name, const Tally& t) {
  qInfo("%s", qPrintable(describe(name, t)));
  QVERIFY2(t.worst_dq < 1e-9 && t.worst_s < 1e-9, qPrintable(describe(name, t)));
  QVERIFY2(t.worst_task < 1e-10 && t.worst_bound <= 1e-12, qPrintable(describe(name, t)));
  QVERIFY2(t.below_best <= t.below_best_ref, qPrintable(describe(name, t)));
}
}  // namespace

class TestSnsFlacco : public QObject {
  Q_OBJECT
 private slots:
  void scalingFactorRule() {
    // A free joint out of its bounds at s = 0 that scales with s does not refuse the set:
    // b = -1.5, a = 2, |dq| <= 1 is inside for s in [0.25, 1.25].
    std::array<bool, kMaxDof> free;
    free.fill(true);
    VecN a(2), b(2), lo = -VecN::Ones(2), hi = VecN::Ones(2);
    a << 2, 0.5;
    b << -1.5, 0;
    int j = -1;
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), 1.0);
    a << 2, 4;  // joint 1 limits s to 0.25, where joint 0 is at -1
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), 0.25);
    QCOMPARE(j, 1);
    a << 2, 8;  // joint 1 limits s to 0.125 < s_min = 0.25: no s is feasible
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), -1.0);
    a << 0, 1;  // joint 0 does not scale and is out of bounds: refused, and it is the one to saturate
    b << -1.5, 0;
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), -1.0);
    a << 0, 0;
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), -1.0);
    QCOMPARE(j, 0);
    a << -2, 1;  // joint 0 above its bound at s = 0, back inside from s = 0.25
    b << 1.5, 0;
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), 1.0);
    a << 1, 1;  // joint 0 inside only for s in [-2.5, -0.5]: s_max < 0
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), -1.0);
    b << -2.5, 0;  // joint 0 inside only for s in [1.5, 3.5]: s_min > 1
    QCOMPARE(taskScalingFactor(a, b, lo, hi, free, j), -1.0);
  }

  void firstStepsOfSnsExample() {
    // The first control steps of sns_example, each against Flacco's SNS on the same J and
    // xdot. From the third (t = 0.002 s, joint 1 at -1 and joint 3 at +1 already) the rule
    // matters: Flacco's SNS reaches s = 0.997 with joint 4 saturated, where the old rule
    // returned 0.635 with nothing more saturated.
    const Scene s = preset("sns_example");
    const TaskSpec& task = *s.findTask(TaskType::Absolute);
    Simulation sim(s);
    for (int k = 0; k < 40; ++k) {
      ChainData d;
      kinematics(s.arms[0].model, s.arms[0].base, sim.q().data(), d);
      MatTN J;
      taskRows(Space::Planar, d.J, false, J, 0, 4);
      Vec3 pd, vd;
      evaluatePath(task.path, k * s.dt, pd, vd);
      const Eigen::VectorXd x = (vd + task.gain * (pd - d.ee.translation())).head<2>();
      sim.step();
      const StepReport& r = sim.report();
      const testing::FlaccoResult f =
          flaccoSns(Eigen::MatrixXd(J), x, toX(r.lower), toX(r.upper), s.controller.rank_tolerance);
      qInfo("step %d: tool s = %.5f dq = [%.4f %.4f %.4f %.4f]; Flacco s = %.5f", k, r.s, r.dq(0), r.dq(1), r.dq(2),
            r.dq(3), f.s);
      QVERIFY2(std::abs(r.s - f.s) < 1e-9 && (toX(r.dq) - f.dq).cwiseAbs().maxCoeff() < 1e-9,
               qPrintable(QString("step %1 parts from Flacco's SNS").arg(k)));
      if (k == 3) QVERIFY(r.s > 0.99 && r.s < 1 && std::abs(r.dq(3) + 4) < 1e-12);  // joint 4 at its bound
    }
  }

  void random6x7() {
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> U(-1, 1);
    const VecN lo = -VecN::Ones(7), hi = VecN::Ones(7);
    Tally t;
    for (int k = 0; k < 3000; ++k) {
      const MatTN J = MatTN::NullaryExpr(6, 7, [&]() { return U(rng); });
      VecT x = VecT::NullaryExpr(6, [&]() { return U(rng); });
      if (k % 2) x *= 0.2;
      compare(J, x, lo, hi, 1e-10, t);
    }
    QVERIFY(t.scaled > 500);
    checkTally("6x7", t);
  }

  void lwr4plus() {
    // The LWR4+ at random configurations within its joint ranges, a random 6-D twist, its
    // own velocity bounds.
    const RobotModel m = loadRobotModel("lwr4plus");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    VecN lo(7), hi(7);
    for (int j = 0; j < 7; ++j) {
      hi(j) = m.joints[j].velocity;
      lo(j) = -hi(j);
    }
    Tally t;
    ChainData d;
    for (int k = 0; k < 3000; ++k) {
      double q[7];
      for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(m.joints[j].lower, m.joints[j].upper)(rng);
      kinematics(m, Pose::Identity(), q, d);
      MatTN J;
      taskRows(Space::Spatial, d.J, true, J, 0, 7);
      const VecT x = VecT::NullaryExpr(6, [&]() { return U(rng); });
      compare(J, x, lo, hi, 1e-10, t);
    }
    QVERIFY(t.scaled > 100);
    checkTally("lwr4plus", t);
  }

  void snsExampleWholeRun_data() {
    // The controller's pseudo-inverse is filtered below sigma_min = kSigmaDamp (linalg.h):
    // a saturation set that leaves J W there no longer meets the task exactly, so the SNS
    // counts it as losing rank. Flacco's algorithm with that rank test is the reference.
    QTest::addColumn<double>("keep");
    QTest::addColumn<int>("reading");
    QTest::newRow("filtered pseudo-inverse") << kSigmaDamp << int(PseudoInverse::Filtered);
    QTest::newRow("Moore-Penrose (Flacco's rank test)") << 0.0 << int(PseudoInverse::MoorePenrose);
  }
  void snsExampleWholeRun() {
    // sns_example stepped by Flacco's algorithm on its own kinematics: 4 unit links from the
    // origin, the line path at speed v evaluated at t, xdot = v_d + K (p_d - p), Euler.
    QFETCH(double, keep);
    QFETCH(int, reading);
    Scene s = preset("sns_example");
    s.controller.pseudo_inverse = static_cast<PseudoInverse>(reading);
    const Path& path = s.findTask(TaskType::Absolute)->path;
    const double K = s.findTask(TaskType::Absolute)->gain;
    Eigen::Vector4d q(s.arms[0].q0.data());
    Eigen::Vector4d hi;
    for (int j = 0; j < 4; ++j) hi(j) = s.arms[0].model.joints[j].velocity;
    const Eigen::Vector2d from = path.from.head<2>(), to = path.to.head<2>();
    const double L = (to - from).norm();
    Simulation sim(s);
    const int steps = static_cast<int>(std::lround(s.duration / s.dt));
    double worst = 0, s_min = 1;
    int scaled = 0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * s.dt;
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 4);
      double phi = 0;
      for (int j = 0; j < 4; ++j) {
        phi += q(j);
        p += Eigen::Vector2d(std::cos(phi), std::sin(phi));
      }
      phi = 0;
      Eigen::Vector2d tip = p;
      for (int j = 0; j < 4; ++j) {
        // Column j: z x (tip - joint j's position).
        J(0, j) = -tip.y();
        J(1, j) = tip.x();
        phi += q(j);
        tip -= Eigen::Vector2d(std::cos(phi), std::sin(phi));
      }
      const double along = std::min(path.speed * t, L);
      const Eigen::Vector2d pd = from + (to - from) * (along / L);
      const Eigen::Vector2d vd = path.speed * t < L ? Eigen::Vector2d((to - from) * (path.speed / L)) : Eigen::Vector2d::Zero();
      const Eigen::VectorXd x = vd + K * (pd - p);
      const testing::FlaccoResult f = flaccoSns(J, x, -hi, hi, 1e-10, keep);
      q += f.dq * s.dt;
      scaled += f.s < 1;
      s_min = std::min(s_min, f.s);
      sim.step();
      const double e = (Eigen::Vector4d(sim.q().head<4>()) - q).cwiseAbs().maxCoeff();
      if (e > 1e-9 && worst <= 1e-9)  // where a difference starts is what explains it
        qInfo("first parted at step %d (t = %.3f): tool s = %.6f, Flacco s = %.6f", k, t, sim.report().s, f.s);
      worst = std::max(worst, e);
    }
    qInfo("sns_example: %d steps, %d scaled by Flacco's SNS (smallest s %.4f), largest |q - q_Flacco| %.2e rad",
          steps, scaled, s_min, worst);
    QVERIFY(scaled > 10);
    QVERIFY2(worst < 1e-9, qPrintable(QString("q parts from Flacco's SNS by %1 rad").arg(worst)));
  }

  void twoReadingsOf616();

  void levelOneScaleIsWhatLevelOneReaches_data() {
    QTest::addColumn<int>("hierarchy");
    QTest::newRow("successive") << int(Hierarchy::Successive);
    QTest::newRow("strict") << int(Hierarchy::Recursive);
  }
  void levelOneScaleIsWhatLevelOneReaches() {
    // The Baxter 3-level stack (relative, absolute, mid-range) at dal_bench's random states:
    // s_1 is never below the single-task SNS of the relative level alone, J_R dq = K_R e_R
    // (a lower level never lowers a higher level's scale).
    QFETCH(int, hierarchy);
    Scene s = testing::baxterSnsScene();
    s.controller.hierarchy = static_cast<Hierarchy>(hierarchy);
    const testing::RandomStates st = testing::randomStates(s, 3000, 0.2, 0.1, 33);
    Controller c(s, st.q[0].data());
    StepReport r;
    const double K_R = s.findTask(TaskType::Relative)->gain;
    int below = 0, scaled = 0, filtered = 0;
    double gap = 0;
    for (size_t k = 0; k < st.q.size(); ++k) {
      ControlInput in = st.input(k, 1.0);
      c.step(in, r);
      MatTN J_R;
      relativeJacobian(s.space(), c.chain(0), c.chain(1), s.controller.wrench, J_R);
      const Eigen::MatrixXd JR = J_R;
      const Eigen::VectorXd x = K_R * Eigen::VectorXd(r.e_R);
      if (Eigen::JacobiSVD<Eigen::MatrixXd>(JR).singularValues().minCoeff() <= kSigmaDamp) {
        ++filtered;  // level 1 starts damped: the SNS keeps that rank, the reference cannot
        continue;
      }
      // Level 1 alone: Flacco's SNS with the controller's rank test (see snsExampleWholeRun).
      const testing::FlaccoResult alone =
          flaccoSns(JR, x, toX(r.lower), toX(r.upper), s.controller.rank_tolerance, kSigmaDamp);
      scaled += alone.s < 1;
      if (r.level[0].s < alone.s - 1e-9) {
        ++below;
        gap = std::max(gap, alone.s - r.level[0].s);
      }
    }
    qInfo("baxter %s: s_1 below level 1 alone on %d of %zu states (largest gap %.3g); level 1 alone scaled on %d; "
          "%d states start filtered",
          hierarchy == int(Hierarchy::Successive) ? "successive" : "strict", below, st.q.size(), gap, scaled, filtered);
    QVERIFY(scaled > 50);
    QCOMPARE(below, 0);
  }
};

void TestSnsFlacco::twoReadingsOf616() {
  // fault_tolerance_fast_q1_80_t5 at t = 3.341 s, where B1 reaches its -0.1 rad/s bound:
  // (6.16) as printed saturates B1 only, the exact-levels reading B1 and A2. The numbers are
  // those of an implementation of each reading written outside the project (issue 22).
  struct Reading {
    SnsComposition c;
    std::array<double, 6> dq;
  };
  const Reading readings[] = {{SnsComposition::Printed, {0.0110, -0.0812, 0.0198, -0.1, 0.0969, -0.0473}},
                              {SnsComposition::ExactLevels, {0.0036, -0.1, 0.0509, -0.1, 0.0657, -0.0112}}};
  for (const Reading& rd : readings) {
    Scene s = preset("fault_tolerance_fast_q1_80_t5");
    s.controller.sns_composition = rd.c;
    Simulation sim(s);
    const int k_end = static_cast<int>(std::lround(3.341 / s.dt));
    double top = 0;
    for (int k = 0; k <= k_end; ++k) {
      sim.step();
      const StepReport& r = sim.report();
      // Both readings keep the relative level exact and every rate within its bound.
      if (r.levels && r.level[0].exact) top = std::max(top, r.level[0].task_error);
      for (int i = 0; i < r.n; ++i) QVERIFY(r.dq(i) >= r.lower(i) - 1e-12 && r.dq(i) <= r.upper(i) + 1e-12);
    }
    const StepReport& r = sim.report();
    QVERIFY(std::abs(r.t - 3.341) < 1e-9);
    qInfo("%s at t = %.3f: dq = [%.4f %.4f %.4f %.4f %.4f %.4f], s = %.4f, saturated %d%d%d %d%d%d, top level error %.1e",
          rd.c == SnsComposition::Printed ? "printed" : "exact levels", r.t, r.dq(0), r.dq(1), r.dq(2), r.dq(3),
          r.dq(4), r.dq(5), r.s, r.saturated[0], r.saturated[1], r.saturated[2], r.saturated[3], r.saturated[4],
          r.saturated[5], top);
    for (int i = 0; i < 6; ++i)
      QVERIFY2(std::abs(r.dq(i) - rd.dq[i]) < 5e-5, qPrintable(QString("dq(%1) = %2, expected %3").arg(i).arg(r.dq(i)).arg(rd.dq[i])));
    QVERIFY(r.saturated[3]);                                              // B1 in both
    QCOMPARE(bool(r.saturated[1]), rd.c == SnsComposition::ExactLevels);  // A2 only in exact levels
    QVERIFY(top < 1e-9);
    if (rd.c == SnsComposition::Printed) {
      // After the 80 % fault at 5 s the printed form finds no command within the bounds: it is
      // left out whole, so every level reads s = 0 and contributes nothing.
      while (sim.report().s > 0 && sim.report().t < 6.0) sim.step();
      const StepReport& q = sim.report();
      QVERIFY2(q.s == 0 && q.t > 5.0 && q.t < 5.2, qPrintable(QString("s = %1 at t = %2").arg(q.s).arg(q.t)));
      QVERIFY(q.degraded & kInfeasible);
      for (int l = 0; l < q.levels; ++l) {
        QCOMPARE(q.level[l].s, 0.0);
        QCOMPARE(q.level[l].contribution.cwiseAbs().maxCoeff(), 0.0);
      }
      QCOMPARE(q.dq.cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

QTEST_APPLESS_MAIN(TestSnsFlacco)
#include "test_sns_flacco.moc"
