// The terms of each level's equation as the step reports them (LevelReport::J, xdot_d, Ke,
// q_plus, term; StepReport::q_f), what the Equations dock writes out, and a recorded step
// evaluated again (Simulation::reevaluate), what the dock shows while scrubbing: it must be
// the report the step had.
#include <QtTest>

#include "core/control/controller.h"
#include "core/io/scene_io.h"
#include "core/kinematics/relative.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {
Scene preset(const char* name) { return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene; }

double maxDiff(const VecN& a, const VecN& b) {
  if (a.size() != b.size()) return 1e300;
  return a.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
}

// What one step reported, kept to compare with its re-evaluation.
struct Kept {
  int index = 0;  ///< into samples()
  StepContext context;
  VecN dq, w, q_f;
  MatN P_R;
  std::vector<MatTN> J;
  std::vector<VecT> xdot_d, Ke;
  std::vector<double> s;
  std::vector<VecN> contribution;
  std::array<bool, kMaxDof> saturated{}, raised{};
  unsigned degraded = 0;
};

Kept keep(const Simulation& sim) {
  const StepReport& r = sim.report();
  Kept k;
  k.index = static_cast<int>(sim.samples().size()) - 1;
  k.context = sim.context();
  k.dq = r.dq;
  k.w = r.w;
  k.q_f = r.q_f;
  k.P_R = r.P_R;
  for (int l = 0; l < r.levels; ++l) {
    k.J.push_back(r.level[l].J);
    k.xdot_d.push_back(r.level[l].xdot_d);
    k.Ke.push_back(r.level[l].Ke);
    k.s.push_back(r.level[l].s);
    k.contribution.push_back(r.level[l].contribution);
  }
  k.saturated = r.saturated;
  k.raised = r.raised;
  k.degraded = r.degraded;
  return k;
}

// Runs `steps` steps (every one evaluated with the teaching report), keeping every
// `every`-th; then evaluates each kept step again from its sample and context.
struct Replay {
  int compared = 0, raised_steps = 0, saturated_steps = 0;
  double dq = 0, P_R = 0, J = 0, x = 0, w = 0, s = 0, contribution = 0;
  bool flags_equal = true;
};
Replay replay(Simulation& sim, int steps, int every, const std::function<void(Simulation&, int)>& during = {}) {
  std::vector<Kept> kept;
  for (int i = 0; i < steps; ++i) {
    if (during) during(sim, i);
    sim.step();
    bool held = false;  // raised or saturated joints: kept more often
    for (int j = 0; j < sim.report().n; ++j) held |= sim.report().raised[j] || sim.report().saturated[j];
    if (i % every == 0 || (held && i % 10 == 0)) kept.push_back(keep(sim));
  }
  Replay out;
  for (const Kept& k : kept) {
    const Sample& x = sim.samples()[k.index];
    const StepReport r = sim.reevaluate(x, k.context);
    ++out.compared;
    out.dq = std::max(out.dq, maxDiff(r.dq, k.dq));
    out.dq = std::max(out.dq, maxDiff(r.dq, x.dq));  // the sample's own dq too
    out.w = std::max(out.w, maxDiff(r.w, k.w));
    out.P_R = std::max(out.P_R, (r.P_R - k.P_R).cwiseAbs().maxCoeff());
    out.flags_equal &= r.levels == static_cast<int>(k.J.size()) && r.saturated == k.saturated &&
                       r.raised == k.raised && r.degraded == k.degraded;
    for (int l = 0; l < r.levels && l < static_cast<int>(k.J.size()); ++l) {
      const LevelReport& L = r.level[l];
      out.J = std::max(out.J, L.J.size() == k.J[l].size() && L.J.size() ? (L.J - k.J[l]).cwiseAbs().maxCoeff()
                                                                          : L.J.size() == k.J[l].size() ? 0.0 : 1e300);
      if (L.Ke.size() != k.Ke[l].size() || L.xdot_d.size() != k.xdot_d[l].size()) out.x = 1e300;
      else if (L.Ke.size())
        out.x = std::max({out.x, (L.Ke - k.Ke[l]).cwiseAbs().maxCoeff(), (L.xdot_d - k.xdot_d[l]).cwiseAbs().maxCoeff()});
      out.s = std::max(out.s, std::abs(L.s - k.s[l]));
      out.contribution = std::max(out.contribution, maxDiff(L.contribution, k.contribution[l]));
    }
    bool raised = false, saturated = false;
    for (int i = 0; i < r.n; ++i) raised |= r.raised[i], saturated |= r.saturated[i];
    out.raised_steps += raised;
    out.saturated_steps += saturated;
  }
  return out;
}

void verifyEqual(const Replay& r) {
  QVERIFY(r.compared > 0);
  QVERIFY2(r.dq <= 1e-12, qPrintable(QString("dq differs by %1").arg(r.dq)));
  QVERIFY2(r.P_R <= 1e-12, qPrintable(QString("P_R differs by %1").arg(r.P_R)));
  QVERIFY2(r.J <= 1e-12, qPrintable(QString("J_k differs by %1").arg(r.J)));
  QVERIFY2(r.x <= 1e-12, qPrintable(QString("xdot_d or K e differs by %1").arg(r.x)));
  QVERIFY2(r.w <= 1e-12, qPrintable(QString("w differs by %1").arg(r.w)));
  QVERIFY2(r.s <= 1e-12, qPrintable(QString("s differs by %1").arg(r.s)));
  QVERIFY2(r.contribution <= 1e-12, qPrintable(QString("a contribution differs by %1").arg(r.contribution)));
  QVERIFY(r.flags_equal);
}
}  // namespace

class TestStepTerms : public QObject {
  Q_OBJECT
 private slots:
  // The grasp level's terms are those of (4.9): J_R of relativeJacobian, xdot_R = 0 and
  // K_R e_R = gain e_R; the path level's (5.2): [J_A 0], xdot_d = v_Ad, K e = gain (p_Ad - p_e).
  // The levels' contributions add up to dq; the joint-limit level's q^+ is H W (q_T - q).
  void termsAreTheLevelsEquations() {
    const Scene s = preset("joint_limits_case_II");
    Simulation sim(s);
    const TaskSpec* rel = s.findTask(TaskType::Relative);
    const TaskSpec* abs = s.findTask(TaskType::Absolute);
    QVERIFY(rel && abs);
    double jr = 0, ke = 0, sum = 0, qplus = 0, top = 0;
    for (int i = 0; i < 400; ++i) {
      sim.step();
      const StepReport& r = sim.report();
      QVERIFY(r.teaching);
      QCOMPARE(r.levels, 3);
      MatTN J_R;
      relativeJacobian(s.space(), sim.controller().chain(s.master), sim.controller().chain(1 - s.master),
                       s.controller.wrench, J_R);
      QCOMPARE(s.master, 0);  // columns already (arm 0, arm 1)
      const LevelReport& L0 = r.level[0];
      QCOMPARE(L0.J.rows(), J_R.rows());
      jr = std::max(jr, (L0.J - J_R).cwiseAbs().maxCoeff());
      QVERIFY(L0.xdot_d.isZero(0));
      ke = std::max(ke, (L0.Ke - rel->gain * r.e_R).cwiseAbs().maxCoeff());
      const LevelReport& L1 = r.level[1];
      const int pr = positionRows(s.space());
      const Vec3 p_e = sim.controller().chain(s.master).ee.translation();
      for (int k = 0; k < pr; ++k) {
        ke = std::max(ke, std::abs(L1.xdot_d(k) - r.v_Ad(k)));
        ke = std::max(ke, std::abs(L1.Ke(k) - abs->gain * (r.p_Ad(k) - p_e(k))));
      }
      VecN total = VecN::Zero(r.n);
      for (int k = 0; k < r.levels; ++k) total += r.level[k].contribution;
      sum = std::max(sum, (total - r.dq).cwiseAbs().maxCoeff());
      qplus = std::max(qplus, (r.level[2].q_plus - r.dq_limits).cwiseAbs().maxCoeff());
      // The top level's term has no projector above it: it is its contribution.
      top = std::max(top, (r.level[0].term - r.level[0].contribution).cwiseAbs().maxCoeff());
    }
    QVERIFY2(jr == 0, qPrintable(QString("J_R differs by %1").arg(jr)));
    QVERIFY2(ke < 1e-15, qPrintable(QString("xdot_d or K e differs by %1").arg(ke)));
    QVERIFY2(sum < 1e-12, qPrintable(QString("contributions add to dq within %1").arg(sum)));
    QVERIFY2(qplus == 0, qPrintable(QString("q^+ of the joint-limit level differs by %1").arg(qplus)));
    QVERIFY2(top == 0, qPrintable(QString("top term vs contribution %1").arg(top)));
  }

  // SNS: the saturated joints are held at q_f (6.16) inside their bounds, and every
  // saturated joint's column of P_R is zero (P_R = W_R - ..., 6.17-6.18).
  void snsReportsQfAndZeroColumns() {
    Simulation sim(preset("fault_tolerance_fast_q1_80_t5"));
    int saturated_steps = 0;
    for (int i = 0; i < 6000 && saturated_steps < 20; ++i) {
      sim.step();
      const StepReport& r = sim.report();
      QCOMPARE(r.q_f.size(), r.n);
      for (int j = 0; j < r.n; ++j) {
        if (!r.saturated[j]) {
          QCOMPARE(r.q_f(j), 0.0);
          continue;
        }
        QVERIFY(r.q_f(j) >= r.lower(j) - 1e-12 && r.q_f(j) <= r.upper(j) + 1e-12);
        QVERIFY(r.P_R.col(j).isZero(1e-15));
      }
      bool any = false;
      for (int j = 0; j < r.n; ++j) any |= r.saturated[j];
      saturated_steps += any;
    }
    QVERIFY2(saturated_steps > 0, "the fault scene saturates a joint");
  }

  // A recorded step evaluated again from its sample and context is the step's report: on a
  // supervisor scene (its memory of raised joints matters), an SNS fault scene, an obstacle
  // scene, and with a target dragged during the run.
  void reevaluateIsTheRecordedStep_data() {
    QTest::addColumn<QString>("scene");
    QTest::addColumn<int>("steps");
    QTest::newRow("supervisor") << "baxter_circle_case_III_sticky" << 12800;  // w1 raised from 24.66 s
    QTest::newRow("sns fault") << "fault_tolerance_fast_q1_80_t5" << 5500;    // saturating from 3.34 s
    QTest::newRow("obstacle") << "obstacle_wheelchair" << 2000;
    QTest::newRow("joint limits") << "joint_limits_case_II" << 2000;
  }
  void reevaluateIsTheRecordedStep() {
    QFETCH(QString, scene);
    QFETCH(int, steps);
    Simulation sim(preset(scene.toStdString().c_str()));
    const Replay r = replay(sim, steps, 211);
    verifyEqual(r);
    if (scene.startsWith("baxter")) QVERIFY2(r.raised_steps > 0, "the supervisor raises a joint in the run");
    if (scene.startsWith("fault")) QVERIFY2(r.saturated_steps > 0, "SNS saturates a joint in the run");
  }

  // Without the supervisor's memory the re-evaluated step is not the recorded one: the
  // context is needed, not decoration.
  void supervisorMemoryMatters() {
    Simulation sim(preset("baxter_circle_case_III_sticky"));
    double worst = 0;
    for (int i = 0; i < 12800; ++i) {
      sim.step();
      if (!(sim.report().degraded & kSupervisorRaised)) continue;
      StepContext c = sim.context();
      c.supervisor = SupervisorMemory{};
      worst = std::max(worst, maxDiff(sim.reevaluate(sim.samples().back(), c).dq, sim.report().dq));
    }
    QVERIFY2(worst > 1e-6, qPrintable(QString("forgetting the memory changes dq by %1").arg(worst)));
  }

  // A target dragged live (setTarget) and a fault injected live are in the context.
  void reevaluateAfterLiveTargetAndFault() {
    Simulation sim(preset("fault_tolerance_nominal"));
    const Replay r = replay(sim, 1500, 23, [](Simulation& s, int i) {
      if (i == 300) s.setTarget(s.controller().chain(s.scene().master).ee.translation() + Vec3(0.05, -0.03, 0));
      if (i == 600) {
        FaultSpec f;
        f.arm = 0;
        f.joint = 0;
        f.kind = FaultSpec::Kind::Locked;
        s.addFault(f);
      }
    });
    verifyEqual(r);
  }

  // A sample of another scene's arms is refused, naming the problem.
  void reevaluateRefusesAForeignSample() {
    Simulation sim(preset("joint_limits_case_II"));
    sim.step();
    Sample x = sim.samples().back();
    x.q.resize(x.q.size() + 1);
    bool refused = false;
    try {
      sim.reevaluate(x, sim.context());
    } catch (const Error& e) {
      refused = QString(e.what()).contains("arms");
    }
    QVERIFY(refused);
  }
};

QTEST_APPLESS_MAIN(TestStepTerms)
#include "test_step_terms.moc"
