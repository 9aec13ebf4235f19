// SNS (3.21): the worked example of section 3.2.4 and random-problem guarantees.
#include <QtTest>
#include <random>

#include "core/control/sns.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"

using namespace dal;

class TestSns : public QObject {
  Q_OBJECT
 private slots:
  void thesisExample() {
    // 4 unit links, q = [pi/2, -pi/4, -pi/3, pi/4], xdot = [2.5, -1], V = [1, 4, 1, 4].
    RobotModel m = RobotModel::planarChain({1, 1, 1, 1});
    const double q[4] = {M_PI / 2, -M_PI / 4, -M_PI / 3, M_PI / 4};
    ChainData d;
    kinematics(m, Pose::Identity(), q, d);
    MatTN J;
    taskRows(Space::Planar, d.J, false, J, 0, 4);
    VecT x(2);
    x << 2.5, -1;
    VecN V(4);
    V << 1, 4, 1, 4;
    VecN dq;
    SnsTrace trace;
    std::array<bool, kMaxDof> sat{};
    const SnsResult r = snsVelocity(J, x, -V, V, 1e-9, dq, &sat, &trace);
    QVERIFY(trace.count >= 3);
    auto round1 = [](const VecN& v) { return (v * 10).array().round() / 10; };
    Eigen::Vector4d ps(-1.6, 0.4, 1.2, -0.2), s1(-1, -0.5, 2.1, -1.1), s2(-1, 1.2, 1, -3.9);
    QVERIFY2((round1(trace.dq[0]) - ps.array()).abs().maxCoeff() < 1e-9, "pseudo-inverse (3.22)");
    QCOMPARE(trace.saturated_joint[0], 0);
    QVERIFY2((round1(trace.dq[1]) - s1.array()).abs().maxCoeff() < 1e-9, "first saturation (3.23)");
    QCOMPARE(trace.saturated_joint[1], 2);
    QVERIFY2((round1(trace.dq[2]) - s2.array()).abs().maxCoeff() < 1e-9, "second saturation (3.24)");
    QCOMPARE(r.s, 1.0);
    QVERIFY(sat[0] && sat[2] && !sat[1] && !sat[3]);
    QVERIFY((J * dq - x).norm() < 1e-12);
  }

  void randomProblems() {
    // 6 x 7 Jacobians, |dq_i| <= 1: bounds hold, J dq = s xdot, s = 1 when feasible.
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> U(-1, 1);
    double worst_task = 0, worst_bound = 0;
    int scaled = 0;
    const VecN lo = -VecN::Ones(7), hi = VecN::Ones(7);
    for (int k = 0; k < 2000; ++k) {
      MatTN J = MatTN::NullaryExpr(6, 7, [&]() { return U(rng); });
      VecT x = VecT::NullaryExpr(6, [&]() { return U(rng); });
      if (k % 2) x *= 0.2;
      VecN dq;
      const SnsResult r = snsVelocity(J, x, lo, hi, 1e-10, dq);
      QVERIFY(r.feasible);
      worst_task = std::max(worst_task, (J * dq - r.s * x).cwiseAbs().maxCoeff());
      worst_bound = std::max(worst_bound, (dq.cwiseAbs().array() - 1).maxCoeff());
      MatNT Jp;
      pinv(J, 1e-10, Jp);
      const VecN plain = Jp * x;
      if (plain.cwiseAbs().maxCoeff() <= 1) QCOMPARE(r.s, 1.0);
      scaled += r.s < 1;
      QVERIFY(r.s >= 0 && r.s <= 1);
    }
    QVERIFY2(worst_task < 1e-10, qPrintable(QString("task error %1").arg(worst_task)));
    QVERIFY2(worst_bound <= 1e-12, qPrintable(QString("bound excess %1").arg(worst_bound)));
    QVERIFY(scaled > 100);  // the problem set really exercises scaling
  }
};

QTEST_APPLESS_MAIN(TestSns)
#include "test_sns.moc"
