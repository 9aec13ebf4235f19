// The supervisor (5.16, 5.17) on a case small enough to work out by hand: one planar 3R
// arm with unit links at q = (0, pi/2, -pi/2), its end-effector position held (2 rows,
// priority 1) and the joint-limit task right below it (priority 2).
//
// Joint positions p0 = (0,0), p1 = (1,0), p2 = (1,1), end-effector p_e = (2,1), so the
// columns z x (p_e - p_i) give J = [-1 -1 0; 2 1 1]. Its null space is n = (1,-1,-1)/sqrt 3
// and P = I - J^+ J = n n^T = (1/3) [1 -1 -1; -1 1 1; -1 1 1]: every joint has (P)_ii = 1/3
// and dr = rank P = 1. With the path at rest (x = 0) the step is dq = M v, M being P
// changed by B and C, v the repulsive velocities h w (q_T - q) (5.9). Joints 0 and 1 sit
// on their lower limits (alpha = 0, w = 1) with thresholds 0.1 and 0.2 rad above, h = 1:
// v = (0.1, 0.2, 0) when both are critical.
#include <QtTest>

#include "core/control/controller.h"
#include "core/control/objectives.h"
#include "core/io/scene_io.h"

using namespace dal;

namespace {
const double kQ[3] = {0, M_PI / 2, -M_PI / 2};
const double kV0 = 0.1, kV1 = 0.2;

// Joint j on its lower limit (critical) or far from both limits (not critical).
CriticalJoint limitOf(int j, double rise, bool critical) {
  CriticalJoint c;
  c.arm = 0;
  c.joint = j;
  c.limit_lower = critical ? kQ[j] : kQ[j] - 2;
  c.threshold_lower = c.limit_lower + rise;
  c.limit_upper = kQ[j] + 3;
  c.threshold_upper = kQ[j] + 2.9;
  c.h = 1;
  return c;
}

Scene arm3(bool crit0, bool crit1, Budget budget, LimitForm form, bool hand_back = false) {
  Scene s;
  ArmSpec a;
  a.model = RobotModel::planarChain({1, 1, 1});
  a.q0.assign(kQ, kQ + 3);
  s.arms.push_back(a);
  TaskSpec path;
  path.type = TaskType::Absolute;
  path.priority = 1;
  path.gain = 1;
  s.tasks.push_back(path);
  TaskSpec jl;
  jl.type = TaskType::JointLimits;
  jl.priority = 2;
  jl.rule = LimitRule::Projected;
  jl.joints = {limitOf(0, kV0, crit0), limitOf(1, kV1, crit1)};
  s.tasks.push_back(jl);
  s.controller.supervisor = true;
  s.controller.budget = budget;
  s.controller.limit_form = form;
  s.controller.hand_back = hand_back;
  return s;
}

StepReport stepAt(Controller& c) {
  ControlInput in;
  in.q = kQ;
  in.p_Ad = c.chain(0).ee.translation();  // path at rest: the task level gives nothing
  StepReport r;
  c.step(in, r);
  return r;
}

void expectDq(const StepReport& r, const Vec3& want, const char* what) {
  const double err = (r.dq.head<3>() - want).norm();
  QVERIFY2(err < 1e-12, qPrintable(QString("%1: dq = (%2, %3, %4), expected (%5, %6, %7)")
                                       .arg(what).arg(r.dq(0)).arg(r.dq(1)).arg(r.dq(2))
                                       .arg(want(0)).arg(want(1)).arg(want(2))));
}
}  // namespace

class TestSupervisor : public QObject {
  Q_OBJECT
 private slots:
  void projectorOfTheHandCase() {
    Controller c(arm3(true, true, Budget::Instant, LimitForm::Rows), kQ);
    const StepReport r = stepAt(c);
    QCOMPARE(r.arm[0].dr, 1);
    for (int j = 0; j < 3; ++j) QVERIFY(std::abs(r.arm[0].P_diag(j) - 1.0 / 3) < 1e-12);
  }

  void rowsAndColumnsOfOneRaisedJoint() {
    // Both critical in the same step: joint 0 is detected first and takes dr = 1, joint 1
    // is raised (b_11 = 0, c_11 = 1). Either budget reading gives this.
    // Columns, P B + C: column 1 of P becomes e_1:
    //   M = (1/3) [1 0 -1; -1 3 1; -1 0 1],  M v = (v0/3, v1 - v0/3, -v0/3).
    // Rows, C + B P: row 1 of P becomes e_1^T:
    //   M = (1/3) [1 -1 -1; 0 3 0; -1 1 1],  M v = ((v0 - v1)/3, v1, (v1 - v0)/3).
    const Vec3 cols(kV0 / 3, kV1 - kV0 / 3, -kV0 / 3);
    const Vec3 rows((kV0 - kV1) / 3, kV1, (kV1 - kV0) / 3);
    for (Budget b : {Budget::Instant, Budget::Sticky}) {
      for (LimitForm f : {LimitForm::Rows, LimitForm::Columns}) {
        Controller c(arm3(true, true, b, f), kQ);
        const StepReport r = stepAt(c);
        QVERIFY(r.critical[0] && r.critical[1]);
        QVERIFY(!r.raised[0] && r.raised[1]);
        QVERIFY(r.degraded & kSupervisorRaised);
        expectDq(r, f == LimitForm::Rows ? rows : cols, f == LimitForm::Rows ? "rows" : "columns");
      }
    }
    // Without the supervisor both pass through P: dq = P v = (v0 - v1)/3 (1, -1, -1).
    Scene off = arm3(true, true, Budget::Instant, LimitForm::Rows);
    off.controller.supervisor = false;
    Controller c(off, kQ);
    expectDq(stepAt(c), (kV0 - kV1) / 3 * Vec3(1, -1, -1), "no supervisor");
  }

  void instantAndStickyBudgets() {
    // Step 1: only joint 0 critical; it takes the arm's one redundant motion.
    // Step 2: joint 0 has left its zone, joint 1 becomes critical (the Baxter Case III
    //   sequence). Instant: n_A = 1 <= rank P = 1, joint 1 goes through P:
    //   dq = P (0, v1, 0) = v1/3 (-1, 1, 1). Sticky: joint 0 still holds its place, joint 1
    //   is raised: rows give (-v1/3, v1, v1/3), columns (0, v1, 0).
    // Step 3: joint 0 critical again. Instant: it is now the last detected and is raised,
    //   joint 1 keeps the null space. Sticky: joint 0 is back in its place, joint 1 stays
    //   raised.
    for (LimitForm f : {LimitForm::Rows, LimitForm::Columns}) {
      const bool rows = f == LimitForm::Rows;
      for (Budget b : {Budget::Instant, Budget::Sticky}) {
        const bool sticky = b == Budget::Sticky;
        Controller c(arm3(true, false, b, f), kQ);
        StepReport r = stepAt(c);
        QVERIFY(r.critical[0] && !r.critical[1] && !r.raised[0]);
        expectDq(r, kV0 / 3 * Vec3(1, -1, -1), "step 1");
        c.setScene(arm3(false, true, b, f));
        r = stepAt(c);
        QVERIFY(!r.critical[0] && r.critical[1]);
        QCOMPARE(r.raised[1], sticky);
        if (!sticky) expectDq(r, kV1 / 3 * Vec3(-1, 1, 1), "instant, step 2");
        else expectDq(r, rows ? Vec3(-kV1 / 3, kV1, kV1 / 3) : Vec3(0, kV1, 0), "sticky, step 2");
        c.setScene(arm3(true, true, b, f));
        r = stepAt(c);
        QCOMPARE(r.raised[0], !sticky);
        QCOMPARE(r.raised[1], sticky);
        // Raised joint 0, projected joint 1 (instant): the hand case with the roles swapped.
        const Vec3 inst_rows(kV0, (kV1 - kV0) / 3, (kV1 - kV0) / 3);
        const Vec3 inst_cols(kV0 - kV1 / 3, kV1 / 3, kV1 / 3);
        const Vec3 stk_rows((kV0 - kV1) / 3, kV1, (kV1 - kV0) / 3);
        const Vec3 stk_cols(kV0 / 3, kV1 - kV0 / 3, -kV0 / 3);
        expectDq(r, sticky ? (rows ? stk_rows : stk_cols) : (rows ? inst_rows : inst_cols), "step 3");
      }
    }
  }

  void handBackFreesTheStickyPlace() {
    // Sticky with hand-back: joint 0's place ends when it leaves its zone, so step 2 goes
    // as in the instant reading.
    Controller c(arm3(true, false, Budget::Sticky, LimitForm::Rows, true), kQ);
    stepAt(c);
    c.setScene(arm3(false, true, Budget::Sticky, LimitForm::Rows, true));
    const StepReport r = stepAt(c);
    QVERIFY(!r.raised[1]);
    expectDq(r, kV1 / 3 * Vec3(-1, 1, 1), "hand-back");
  }

  void criticalByTheThreshold() {
    // alpha = 0.099 with beta = 0.1: inside the zone, but (5.11) rounds to exactly 0
    // (1/(1 - 0.99) - 1/0.99 ~ 99, tanh = 1 in double). The joint is critical all the same;
    // on the threshold itself (alpha = beta) it is not.
    QCOMPARE(activation(0.099, 0.1), 0.0);
    for (double alpha : {0.099, 0.1}) {
      Scene s = arm3(false, false, Budget::Instant, LimitForm::Rows);
      CriticalJoint& cj = s.tasks[1].joints[0];
      cj.limit_lower = kQ[0] - alpha;
      cj.threshold_lower = cj.limit_lower + 0.1;
      Controller c(s, kQ);
      const StepReport r = stepAt(c);
      QCOMPARE(r.w(0), 0.0);
      QCOMPARE(r.critical[0], alpha < 0.1);
    }
  }

  void wholeArmBlocksAgreeInBothForms() {
    // On a block-diagonal P_AB = blkdiag(P_A, P_B), putting the identity in place of all
    // of arm A's rows or of all its columns gives the same P_IA (5.14), whether the rule or
    // the supervisor raised them; for one joint of the arm the two forms differ.
    MatN P = MatN::Zero(4, 4);
    P.topLeftCorner(2, 2) << 0.5, 0.5, 0.5, 0.5;
    P.bottomRightCorner(2, 2) << 0.5, -0.5, -0.5, 0.5;
    const MatN I = MatN::Identity(4, 4);
    std::array<bool, kMaxDof> none{}, armA{}, one{};
    armA[0] = armA[1] = true;
    one[0] = true;
    MatN R, C, Rule;
    supervisedProjector(P, I, none, armA, LimitForm::Rows, R);
    supervisedProjector(P, I, none, armA, LimitForm::Columns, C);
    supervisedProjector(P, I, armA, none, LimitForm::Rows, Rule);
    MatN want = P;
    want.topLeftCorner(2, 2).setIdentity();
    QVERIFY(R.isApprox(want) && C.isApprox(want) && Rule.isApprox(want));
    supervisedProjector(P, I, none, one, LimitForm::Rows, R);
    supervisedProjector(P, I, none, one, LimitForm::Columns, C);
    QCOMPARE(R(0, 1), 0.0);  // row 0 is e_0^T
    QCOMPARE(R(1, 0), 0.5);
    QCOMPARE(C(0, 1), 0.5);  // column 0 is e_0
    QCOMPARE(C(1, 0), 0.0);
  }

  void sceneFilesNameTheReading() {
    // Absent keys give the printed forms; the words round-trip; a wrong word is refused
    // with the key and the choices.
    Scene s = loadScene(std::string(DAL_SCENES_DIR) + "/baxter_circle_case_I.json").scene;
    QCOMPARE(s.controller.budget, Budget::Instant);
    QCOMPARE(s.controller.limit_form, LimitForm::Rows);
    s.controller.budget = Budget::Sticky;
    s.controller.limit_form = LimitForm::Columns;
    const std::string text = sceneToJson(s);
    QVERIFY(text.find("\"budget\": \"sticky\"") != std::string::npos);
    QVERIFY(text.find("\"supervisor_form\": \"columns\"") != std::string::npos);
    const Scene back = parseScene(text, "round trip").scene;
    QCOMPARE(back.controller.budget, Budget::Sticky);
    QCOMPARE(back.controller.limit_form, LimitForm::Columns);
    for (const auto& [key, word, want] :
         {std::tuple{"budget", "always", "controller.budget: \"always\" is not one of instant, sticky"},
          std::tuple{"supervisor_form", "diagonal",
                     "controller.supervisor_form: \"diagonal\" is not one of rows, columns"}}) {
      nlohmann::json j = nlohmann::json::parse(text);
      j["controller"][key] = word;
      std::string msg;
      try {
        parseSceneJson(j, "bad");
      } catch (const Error& e) {
        msg = e.what();
      }
      QVERIFY2(msg.find(want) != std::string::npos, msg.c_str());
    }
  }
};

QTEST_GUILESS_MAIN(TestSupervisor)
#include "test_supervisor.moc"
