// The control step: priorities really protect the higher levels, r_i identities (6.3),
// SNS across the hierarchy, joint-limit rules and the supervisor (5.14-5.17).
#include <QtTest>
#include <random>

#include "core/control/controller.h"
#include "core/control/objectives.h"
#include "core/io/scene_io.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

using namespace dal;

namespace {
Scene preset(const char* name) {
  return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene;
}
std::vector<double> q0Of(const Scene& s) {
  std::vector<double> q;
  for (const auto& a : s.arms) q.insert(q.end(), a.q0.begin(), a.q0.end());
  return q;
}
}  // namespace

class TestController : public QObject {
  Q_OBJECT
 private slots:
  void relativeManipulabilityIdentity() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int k = 0; k < 200; ++k) {
      const int m = 1 + k % 4, n = m + 1 + k % 4;
      MatTN J = MatTN::NullaryExpr(m, n, [&]() { return U(rng); });
      VecN r;
      relativeManipulability(J, r);
      QVERIFY(std::abs(r.squaredNorm() - (n - m)) < 1e-9);  // (6.3)
    }
    // Planar 3R with unit links and q2 + q3 = pi: r_i = 1/sqrt(3) (section 6.5).
    RobotModel arm = RobotModel::planarChain({1, 1, 1});
    const double q[3] = {M_PI / 4, M_PI / 4, 3 * M_PI / 4};
    ChainData d;
    kinematics(arm, Pose::Identity(), q, d);
    MatTN J;
    taskRows(Space::Planar, d.J, false, J, 0, 3);
    VecN r;
    relativeManipulability(J, r);
    for (int i = 0; i < 3; ++i) QVERIFY(std::abs(r(i) - 1 / std::sqrt(3.0)) < 1e-12);
  }

  void higherLevelsAreProtected() {
    // Random configurations of the wheelchair layout, with a joint-space objective below
    // the path: the relative task (level 1) is met exactly in both forms; the path task
    // (level 2) is met exactly by the recursive form, and disturbed by the successive one.
    Scene s = preset("obstacle_wheelchair");
    s.tasks[2].enabled = false;
    TaskSpec mr;
    mr.type = TaskType::MidRange;
    mr.priority = 3;
    mr.gain = 50;
    s.tasks.push_back(mr);
    for (auto& a : s.arms)
      for (auto& j : a.model.joints) j.lower = -3, j.upper = 3;
    std::mt19937 rng(9);
    std::normal_distribution<double> N(0, 0.05);
    double succ_rel = 0, rec_rel = 0, rec_path = 0, succ_path = 0;
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> q = q0Of(s);
      for (double& v : q) v += N(rng);
      for (Hierarchy h : {Hierarchy::Successive, Hierarchy::Recursive}) {
        Scene sh = s;
        sh.controller.hierarchy = h;
        Controller c(sh, q.data());
        ControlInput in;
        in.q = q.data();
        in.p_Ad = c.chain(0).ee.translation() + Vec3(0.01, 0, 0);
        in.v_Ad = Vec3(0.05, 0, 0);
        StepReport r;
        c.step(in, r);
        MatTN J_R;
        relativeJacobian(Space::Planar, c.chain(0), c.chain(1), Wrench::Exact, J_R);
        const double rel = (J_R * r.dq - sh.tasks[0].gain * r.e_R).norm();
        MatTN JA;
        taskRows(Space::Planar, c.chain(0).J, false, JA, 0, 6);
        const Vec3 ep = in.p_Ad - c.chain(0).ee.translation();
        VecT xA(2);
        xA << in.v_Ad.x() + sh.tasks[1].gain * ep.x(), in.v_Ad.y() + sh.tasks[1].gain * ep.y();
        const double path = (JA * r.dq - xA).norm();
        if (h == Hierarchy::Successive) {
          succ_rel = std::max(succ_rel, rel);
          succ_path = std::max(succ_path, path);
        } else {
          rec_rel = std::max(rec_rel, rel);
          rec_path = std::max(rec_path, path);
        }
        QCOMPARE(r.levels, 3);
        QCOMPARE(r.level[0].rank, 3);
        QCOMPARE(r.level[1].rank, 2);
        QCOMPARE(r.dr_coupled, 1);  // 6 - 3 - 2 (5.3)
      }
    }
    QVERIFY2(succ_rel < 1e-9 && rec_rel < 1e-9, qPrintable(QString("%1 %2").arg(succ_rel).arg(rec_rel)));
    QVERIFY2(rec_path < 1e-9, qPrintable(QString("recursive path residual %1").arg(rec_path)));
    QVERIFY2(succ_path > 1e-4, qPrintable(QString("successive path residual %1").arg(succ_path)));
  }

  void snsAcrossTheHierarchy() {
    // Fault scene at 0.1 m/s with joint A1 at 20 % of its bound: every commanded velocity
    // within bounds, and the relative task still exact.
    Scene s = preset("fault_tolerance_fast_q1_80_t5");
    std::vector<double> q = q0Of(s);
    Controller c(s, q.data());
    VecN lo(6), hi(6);
    hi << 0.25 * 0.2, 0.1, 0.1, 0.1, 0.15, 0.1;
    lo = -hi;
    std::array<bool, kMaxDof> faulty{};
    faulty[0] = true;
    ControlInput in;
    in.q = q.data();
    in.p_Ad = c.chain(0).ee.translation() + Vec3(0.02, 0, 0);
    in.v_Ad = Vec3(0.1, 0, 0);
    in.lower = &lo;
    in.upper = &hi;
    in.faulty = &faulty;
    StepReport r;
    c.step(in, r);
    for (int i = 0; i < 6; ++i) QVERIFY(r.dq(i) >= lo(i) - 1e-12 && r.dq(i) <= hi(i) + 1e-12);
    MatTN J_R;
    relativeJacobian(Space::Planar, c.chain(0), c.chain(1), Wrench::Exact, J_R);
    QVERIFY((J_R * r.dq - s.tasks[0].gain * r.e_R).norm() < 1e-9);
    QVERIFY(r.saturated[0] || std::abs(r.dq(0)) < hi(0));
  }

  void supervisorRaisesTheJointThatDoesNotFit() {
    // Arm A (orientation free, dr_A = 1) with two critical joints: the first detected keeps
    // the null space, the second is raised to the path's level (5.16, Fig. 5.21). Without
    // the supervisor neither is raised; with hand-back, a raised joint returns once the
    // other stops being critical.
    Scene s = preset("obstacle_wheelchair");
    s.tasks[2].enabled = false;
    std::vector<double> q = q0Of(s);
    TaskSpec jl;
    jl.type = TaskType::JointLimits;
    jl.priority = 3;
    jl.rule = LimitRule::Auto;
    for (int j : {0, 1}) {
      CriticalJoint c;
      c.arm = 0;
      c.joint = j;
      c.limit_lower = q[j] - 0.05;
      c.threshold_lower = q[j] + 0.05;
      c.limit_upper = q[j] + 2;
      c.threshold_upper = q[j] + 1.9;
      c.h = 10;
      jl.joints.push_back(c);
    }
    s.tasks.push_back(jl);
    for (bool sup : {false, true}) {
      Scene ss = s;
      ss.controller.supervisor = sup;
      Controller c(ss, q.data());
      ControlInput in;
      in.q = q.data();
      in.p_Ad = c.chain(0).ee.translation();
      StepReport r;
      c.step(in, r);
      QVERIFY(r.critical[0] && r.critical[1]);
      QCOMPARE(r.arm[0].dr, 1);
      const int raised = int(r.raised[0]) + int(r.raised[1]);
      QCOMPARE(raised, sup ? 1 : 0);
      if (sup) QVERIFY(r.degraded & kSupervisorRaised);
    }
    // Hand-back: joint 0 leaves its zone, the raised joint 1 returns to the null space.
    Scene hb = s;
    hb.controller.supervisor = true;
    hb.controller.hand_back = true;
    Controller c(hb, q.data());
    ControlInput in;
    in.q = q.data();
    in.p_Ad = c.chain(0).ee.translation();
    StepReport r;
    c.step(in, r);
    QVERIFY(r.raised[0] != r.raised[1]);
    const int was_raised = r.raised[0] ? 0 : 1;
    std::vector<double> q2 = q;
    q2[1 - was_raised] += 0.5;  // the projected joint is no longer critical
    in.q = q2.data();
    c.step(in, r);
    QVERIFY(!r.critical[1 - was_raised]);
    QVERIFY(r.critical[was_raised]);
    QVERIFY(!r.raised[was_raised]);
  }

  void nonFiniteInputGivesZeroVelocity() {
    Scene s = preset("obstacle_wheelchair");
    std::vector<double> q = q0Of(s);
    Controller c(s, q.data());
    q[2] = std::nan("");
    ControlInput in;
    in.q = q.data();
    StepReport r;
    c.step(in, r);
    QVERIFY(r.degraded & kNonFinite);
    QVERIFY(r.dq.allFinite());
    QCOMPARE(r.dq.norm(), 0.0);
  }
};

QTEST_APPLESS_MAIN(TestController)
#include "test_controller.moc"
