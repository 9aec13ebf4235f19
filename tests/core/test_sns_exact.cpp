// The SNS across the hierarchy is exact where it claims to be (issue 12): on every step of
// every preset scene and on random states of the Baxter stack (both hierarchy forms) and
// the planar fault scene, every level with s_k > 0 that keeps full rank meets its scaled
// task to 1e-9 (the strict form on the whole command, the successive form on its own
// nested term, the top level checked independently through J_R), and no commanded rate
// leaves its bound by more than 1e-12. The saturation decision reads the whole command
// (6.16): a command the plain pseudo-inverse keeps within bounds is not saturated.
#include <QtTest>

#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>

#include "core/control/controller.h"
#include "core/control/path.h"
#include "core/io/scene_io.h"
#include "core/kinematics/relative.h"
#include "core/sim/simulation.h"
#include "tests/common/sns_scenes.h"

using namespace dal;

namespace {
struct Worst {
  double task = 0, top = 0, bound = 0;
  long exact = 0, inexact = 0, scaled = 0, steps = 0;
};

// |J_R dq - s_1 K_R e_R| from the controller's own chains, independent of the report.
double topRelativeError(const Scene& s, const Controller& c, const StepReport& r) {
  const TaskSpec* rel = s.findTask(TaskType::Relative);
  if (!rel || !s.dualArm() || r.levels == 0 || r.level[0].tasks != (1u << int(TaskType::Relative))) return 0;
  MatTN J_R;
  relativeJacobian(s.space(), c.chain(s.master), c.chain(1 - s.master), s.controller.wrench, J_R);
  if (s.master == 1) {
    const MatTN tmp = J_R;
    const int nA = s.arms[0].model.dof(), nB = s.arms[1].model.dof();
    J_R.leftCols(nA) = tmp.rightCols(nA);
    J_R.rightCols(nB) = tmp.leftCols(nB);
  }
  return (J_R * r.dq - r.level[0].s * rel->gain * r.e_R).cwiseAbs().maxCoeff();
}

// Checks one step's report; returns an empty string or what is wrong.
QString check(const Scene& s, const Controller& c, const StepReport& r, Worst& w) {
  ++w.steps;
  if (!r.teaching) return "no teaching quantities in the report";
  if (r.degraded & kNonFinite) return "non-finite step";
  if (s.controller.solver == Solver::SNS)
    for (int i = 0; i < r.n; ++i)
      w.bound = std::max({w.bound, r.dq(i) - r.upper(i), r.lower(i) - r.dq(i)});
  bool raised = false;
  for (int i = 0; i < r.n; ++i) raised |= r.raised[i];
  for (int k = 0; k < r.levels; ++k) {
    const LevelReport& L = r.level[k];
    if (L.rows == 0 || L.s <= 0) continue;
    w.scaled += L.s < 1;
    if (L.exact) {
      ++w.exact;
      w.task = std::max(w.task, L.task_error);
      if (L.task_error > 1e-9)
        return QString("t = %1: level %2 (s = %3) off by %4").arg(r.t).arg(k).arg(L.s).arg(L.task_error);
    } else {
      ++w.inexact;  // only allowed for a reason the report states
      const bool reason = L.rank < L.rows || (r.degraded & kDamped) || raised;
      if (!reason) return QString("t = %1: level %2 not exact without a reason").arg(r.t).arg(k);
    }
  }
  if (r.levels && r.level[0].exact) {
    const double e = topRelativeError(s, c, r);
    w.top = std::max(w.top, e);
    if (e > 1e-9) return QString("t = %1: relative task off by %2 (independent check)").arg(r.t).arg(e);
  }
  return {};
}

Scene preset(const std::string& name) {
  return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene;
}
}  // namespace

// Simulated seconds per preset: the whole duration, unless DAL_SNS_EXACT_SECONDS caps it
// (the asan test preset does: under ASan every step of the 110 s joint-limit runs took most
// of half an hour on a loaded machine).
double presetSeconds() {
  const char* e = std::getenv("DAL_SNS_EXACT_SECONDS");
  const double v = e ? std::atof(e) : 0;
  return v > 0 ? v : std::numeric_limits<double>::infinity();
}

class TestSnsExact : public QObject {
  Q_OBJECT
 private slots:
  void everyPresetEveryStep() {
    for (const auto& e : std::filesystem::directory_iterator(DAL_SCENES_DIR)) {
      if (e.path().extension() != ".json") continue;
      const Scene s = loadScene(e.path().string()).scene;
      Simulation sim(s);
      Worst w;
      const int steps = static_cast<int>(std::lround(std::min(s.duration, presetSeconds()) / s.dt));
      for (int k = 0; k < steps; ++k) {
        sim.step();
        const QString bad = check(s, sim.controller(), sim.report(), w);
        QVERIFY2(bad.isEmpty(), qPrintable(QString::fromStdString(s.name) + ": " + bad));
      }
      QVERIFY2(w.bound <= 1e-12, qPrintable(QString::fromStdString(s.name) + QString(": bound excess %1").arg(w.bound)));
      qInfo("%-40s steps %6ld  exact levels %7ld  inexact %5ld  scaled %5ld  worst task %.2e  top %.2e  bound %.2e",
            s.name.c_str(), w.steps, w.exact, w.inexact, w.scaled, w.task, w.top, std::max(0.0, w.bound));
    }
  }

  void randomBaxterStates_data() {
    QTest::addColumn<int>("hierarchy");
    QTest::newRow("successive") << int(Hierarchy::Successive);
    QTest::newRow("strict") << int(Hierarchy::Recursive);
  }
  void randomBaxterStates() {
    // The random states of dal_bench's Baxter case (same seed and spread).
    QFETCH(int, hierarchy);
    Scene s = testing::baxterSnsScene();
    s.controller.hierarchy = static_cast<Hierarchy>(hierarchy);
    const testing::RandomStates st = testing::randomStates(s, 3000, 0.2, 0.1, 33);
    Controller c(s, st.q[0].data());
    StepReport r;
    Worst w;
    for (size_t k = 0; k < st.q.size(); ++k) {
      ControlInput in = st.input(k, 1.0);
      c.step(in, r);
      const QString bad = check(s, c, r, w);
      QVERIFY2(bad.isEmpty(), qPrintable(QString("state %1: %2").arg(k).arg(bad)));
      QVERIFY2(r.level[0].exact || r.level[0].s == 0, qPrintable(QString("state %1: top level not exact").arg(k)));
    }
    QVERIFY2(w.bound <= 1e-12, qPrintable(QString("bound excess %1").arg(w.bound)));
    QVERIFY(w.scaled > 100);  // the states really exercise the saturation
    qInfo("baxter %s: exact levels %ld inexact %ld scaled %ld worst task %.2e top %.2e bound %.2e",
          hierarchy == int(Hierarchy::Successive) ? "successive" : "strict", w.exact, w.inexact, w.scaled, w.task,
          w.top, std::max(0.0, w.bound));
  }

  void randomPlanarFaultStates() {
    // The planar fault scene at random states, healthy and with one joint at 20 % of its
    // bound (as a PLJTF leaves it), both forms.
    for (Hierarchy h : {Hierarchy::Successive, Hierarchy::Recursive}) {
      Scene s = preset("fault_tolerance_fast_q1_80_t5");
      s.controller.hierarchy = h;
      const testing::RandomStates st = testing::randomStates(s, 3000, 0.1, 0.05, 32);
      Controller c(s, st.q[0].data());
      StepReport r;
      Worst w;
      std::mt19937 rng(3);
      for (size_t k = 0; k < st.q.size(); ++k) {
        VecN lo(6), hi(6);
        for (int i = 0; i < 6; ++i) hi(i) = s.arms[i / 3].model.joints[i % 3].velocity;
        std::array<bool, kMaxDof> faulty{};
        if (k % 2) {
          const int j = static_cast<int>(rng() % 6);
          hi(j) *= 0.2;
          faulty[j] = true;
        }
        lo = -hi;
        ControlInput in = st.input(k, 1.0);
        in.v_Ad = Vec3(0.1, 0, 0);
        in.lower = &lo;
        in.upper = &hi;
        in.faulty = &faulty;
        c.step(in, r);
        const QString bad = check(s, c, r, w);
        QVERIFY2(bad.isEmpty(), qPrintable(QString("state %1: %2").arg(k).arg(bad)));
      }
      QVERIFY2(w.bound <= 1e-12, qPrintable(QString("bound excess %1").arg(w.bound)));
      QVERIFY(w.scaled > 10);
      qInfo("planar fault %s: exact levels %ld inexact %ld scaled %ld worst task %.2e bound %.2e",
            h == Hierarchy::Successive ? "successive" : "strict", w.exact, w.inexact, w.scaled, w.task,
            std::max(0.0, w.bound));
    }
  }

  void wholeCommandDecidesSaturation() {
    // fault_tolerance_fast_q1_80_t5 before its fault: wherever the plain pseudo-inverse
    // command of (6.15) is within every bound, the SNS leaves it alone (no saturation, s = 1).
    const Scene s = preset("fault_tolerance_fast_q1_80_t5");
    Scene sp = s;
    sp.controller.solver = Solver::Pinv;
    Simulation sim(s);
    VecN q = sim.q();
    Controller sns(s, q.data()), plain(sp, q.data());
    StepReport r, p;
    int within = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = k * s.dt;
      ControlInput in;
      in.t = t;
      in.q = q.data();
      evaluatePath(s.findTask(TaskType::Absolute)->path, t, in.p_Ad, in.v_Ad);
      plain.step(in, p);
      sns.step(in, r);
      bool ok = true;
      for (int i = 0; i < r.n; ++i) ok &= p.dq(i) >= r.lower(i) && p.dq(i) <= r.upper(i);
      if (ok) {
        ++within;
        QVERIFY2(r.sns_iterations == 0 && r.s == 1.0, qPrintable(QString("t = %1 saturated").arg(t)));
        QVERIFY((r.dq - p.dq).cwiseAbs().maxCoeff() < 1e-12);
      }
      q += r.dq * s.dt;
    }
    QVERIFY(within > 1000);
  }

  void snsExampleThroughTheStep() {
    // sns_example: the first Controller::step reproduces (3.22)-(3.24) in its SNS trace.
    const Scene s = preset("sns_example");
    std::vector<double> q = s.arms[0].q0;
    Controller c(s, q.data());
    const Path& path = s.findTask(TaskType::Absolute)->path;
    QVERIFY((c.chain(0).ee.translation() - path.from).norm() < 1e-9);  // the path starts at the tip
    ControlInput in;
    in.q = q.data();
    in.p_Ad = path.from;
    in.v_Ad = (path.to - path.from).normalized() * path.speed;  // xdot = [2.5, -1] m/s
    QVERIFY((in.v_Ad - Vec3(2.5, -1, 0)).norm() < 1e-9);
    StepReport r;
    c.step(in, r);
    auto round1 = [](const VecN& v) { return (v * 10).array().round() / 10; };
    const Eigen::Array4d ps(-1.6, 0.4, 1.2, -0.2), s1(-1, -0.5, 2.1, -1.1), s2(-1, 1.2, 1, -3.9);
    QCOMPARE(r.sns.count, 3);
    QVERIFY2((round1(r.sns.dq[0]) - ps).abs().maxCoeff() < 1e-9, "pseudo-inverse (3.22)");
    QCOMPARE(r.sns.saturated_joint[0], 0);
    QVERIFY2((round1(r.sns.dq[1]) - s1).abs().maxCoeff() < 1e-9, "first saturation (3.23)");
    QCOMPARE(r.sns.saturated_joint[1], 2);
    QVERIFY2((round1(r.sns.dq[2]) - s2).abs().maxCoeff() < 1e-9, "second saturation (3.24)");
    QCOMPARE(r.sns.saturated_joint[2], -1);
    QVERIFY((r.dq - r.sns.dq[2]).norm() < 1e-15);
    QCOMPARE(r.level[0].s, 1.0);
    QCOMPARE(r.level[0].sns_first, 0);
    QCOMPARE(r.level[0].sns_count, 3);
    QVERIFY(r.saturated[0] && r.saturated[2] && !r.saturated[1] && !r.saturated[3]);
    QVERIFY(r.level[0].exact && r.level[0].task_error < 1e-12);
  }

  void objectiveSharingATaskLevel();
  void contributionsAddUpUnderSaturation();

  void reportOnDemandGivesTheSameCommand() {
    // The command does not depend on whether the teaching quantities are asked for, and
    // Controller::report() after a step gives what in.report would have.
    const Scene s = testing::baxterSnsScene();
    const testing::RandomStates st = testing::randomStates(s, 200, 0.2, 0.1, 7);
    Controller a(s, st.q[0].data()), b(s, st.q[0].data());
    StepReport ra, rb;
    for (size_t k = 0; k < st.q.size(); ++k) {
      ControlInput in = st.input(k, 0.0);
      a.step(in, ra);
      in.report = false;
      b.step(in, rb);
      QVERIFY(!rb.teaching);
      QCOMPARE((ra.dq - rb.dq).cwiseAbs().maxCoeff(), 0.0);
      b.report(rb);
      QVERIFY(rb.teaching);
      for (int l = 0; l < ra.levels; ++l) {
        QCOMPARE(ra.level[l].null_rank, rb.level[l].null_rank);
        QCOMPARE(ra.level[l].task_error, rb.level[l].task_error);
        QCOMPARE((ra.level[l].contribution - rb.level[l].contribution).cwiseAbs().maxCoeff(), 0.0);
      }
      QCOMPARE(ra.dr_coupled, rb.dr_coupled);
      QCOMPARE(ra.arm[1].manipulability, rb.arm[1].manipulability);
      // Contributions add up to the command (dq_N is zero without saturation).
      if (ra.sns_iterations == 0 && ra.s == 1) {
        VecN sum = VecN::Zero(ra.n);
        for (int l = 0; l < ra.levels; ++l) sum += ra.level[l].contribution;
        QVERIFY((sum - ra.dq).cwiseAbs().maxCoeff() < 1e-12);
      }
    }
  }
};

void TestSnsExact::objectiveSharingATaskLevel() {
  // The mid-range objective at the absolute task's priority: the level's joint-space velocity
  // passes the level's own projector P_k, in the command as in the report, so the per-level
  // contributions add up to the command (pinv: no saturation; SNS: plus dq_N where nothing
  // is left out).
  for (Solver solver : {Solver::Pinv, Solver::SNS}) {
    Scene s = testing::baxterSnsScene();
    s.controller.solver = solver;
    for (TaskSpec& t : s.tasks)
      if (t.type == TaskType::MidRange) t.priority = 2;
    validate(s);
    const testing::RandomStates st = testing::randomStates(s, 300, 0.2, 0.1, 11);
    Controller c(s, st.q[0].data());
    StepReport r;
    int checked = 0;
    for (size_t k = 0; k < st.q.size(); ++k) {
      ControlInput in = st.input(k, 0.0);
      c.step(in, r);
      QCOMPARE(r.levels, 2);
      if (r.sns_iterations > 0 || r.s < 1) continue;
      VecN sum = VecN::Zero(r.n);
      for (int l = 0; l < r.levels; ++l) sum += r.level[l].contribution;
      QVERIFY2((sum - r.dq).cwiseAbs().maxCoeff() < 1e-12,
               qPrintable(QString("state %1: contributions differ from dq by %2").arg(k).arg((sum - r.dq).cwiseAbs().maxCoeff())));
      ++checked;
    }
    qInfo("%s: %d of %zu states unsaturated and checked", solver == Solver::Pinv ? "pinv" : "sns", checked, st.q.size());
    if (solver == Solver::Pinv) QCOMPARE(checked, static_cast<int>(st.q.size()));
  }
}

void TestSnsExact::contributionsAddUpUnderSaturation() {
  // Successive form, exact levels: on the free joints the levels' contributions add up to
  // the command, saturated or not, also where the SNS left a level out as infeasible (it then
  // contributes nothing); on a saturated joint every contribution is zero (W-masked).
  const Scene s = testing::baxterSnsScene();
  const testing::RandomStates st = testing::randomStates(s, 1000, 0.2, 0.1, 33);
  Controller c(s, st.q[0].data());
  StepReport r;
  int saturated = 0, left_out = 0;
  for (size_t k = 0; k < st.q.size(); ++k) {
    ControlInput in = st.input(k, 1.0);
    c.step(in, r);
    VecN sum = VecN::Zero(r.n);
    for (int l = 0; l < r.levels; ++l) sum += r.level[l].contribution;
    bool any = false;
    for (int i = 0; i < r.n; ++i) {
      any |= r.saturated[i];
      const double want = r.saturated[i] ? 0.0 : r.dq(i);
      QVERIFY2(std::abs(sum(i) - want) < 1e-9,
               qPrintable(QString("state %1 joint %2: contributions %3, expected %4").arg(k).arg(i).arg(sum(i)).arg(want)));
    }
    saturated += any;
    left_out += (r.degraded & kInfeasible) != 0;
  }
  qInfo("%d of %zu states saturated, %d with a level left out", saturated, st.q.size(), left_out);
  QVERIFY(saturated > 100 && left_out > 0);
}

QTEST_APPLESS_MAIN(TestSnsExact)
#include "test_sns_exact.moc"
