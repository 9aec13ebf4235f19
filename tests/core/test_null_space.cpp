// Self-motion of the grasp (core/control/null_space): null(J_R) basis identities and a
// motion along it that keeps the relative pose (4.9) while q travels.
#include <QtTest>

#include "core/control/null_space.h"
#include "core/io/scene_io.h"
#include "core/kinematics/relative.h"

using namespace dal;

namespace {
Scene testScene() { return loadScene(DAL_TEST_DATA_DIR "/gui/gui_dual.json").scene; }
VecN q0(const Scene& s) {
  VecN q(s.dof());
  int i = 0;
  for (const ArmSpec& a : s.arms)
    for (double v : a.q0) q(i++) = v;
  return q;
}
}  // namespace

class TestNullSpace : public QObject {
  Q_OBJECT
 private slots:
  void basisIsOrthonormalAndNull() {
    const Scene s = testScene();
    const VecN q = q0(s);
    MatTN J;
    relativeJacobianAt(s, q.data(), J);
    QCOMPARE(J.rows(), 3);
    QCOMPARE(J.cols(), 8);
    MatN N;
    const int rank = nullSpaceBasis(J, 1e-9, N);
    QCOMPARE(rank, 3);
    QCOMPARE(static_cast<int>(N.cols()), 5);  // n - rank J_R: redundancy left by the grasp
    QVERIFY((J * N).norm() < 1e-12);
    QVERIFY((N.transpose() * N - MatN::Identity(5, 5)).norm() < 1e-12);
  }

  void basisOfRankDeficientMatrix() {
    // Two equal rows: rank 1, the basis spans the 3-dim complement.
    MatTN J(2, 4);
    J << 1, 2, 3, 4, 1, 2, 3, 4;
    MatN N;
    QCOMPARE(nullSpaceBasis(J, 1e-9, N), 1);
    QCOMPARE(static_cast<int>(N.cols()), 3);
    QVERIFY((J * N).norm() < 1e-12);
  }

  void columnsFollowJointOrderWhenBIsMaster() {
    // With master = 1 the Jacobian is still laid out arm 0 then arm 1: check it against a
    // finite difference of the relative pose.
    Scene s = testScene();
    s.master = 1;
    const VecN q = q0(s);
    MatTN J;
    relativeJacobianAt(s, q.data(), J);
    const Pose T0 = relativePoseAt(s, q.data());
    const double h = 1e-7;
    for (int i = 0; i < s.dof(); ++i) {
      VecN qh = q;
      qh(i) += h;
      const Pose T1 = relativePoseAt(s, qh.data());
      // Relative velocity in the master's end-effector frame (rows x, y, theta).
      const Vec3 dp = (T1.translation() - T0.translation()) / h;  // dP_R/dq_i in A_e
      const double dth = std::remainder(planarAngle(T1) - planarAngle(T0), 2 * M_PI) / h;  // angle near pi wraps
      QVERIFY2(std::abs(dp.x() - J(0, i)) < 1e-5 && std::abs(dp.y() - J(1, i)) < 1e-5 &&
                   std::abs(dth - J(2, i)) < 1e-5,
               qPrintable(QString("column %1").arg(i)));
    }
  }

  void selfMotionKeepsTheGrasp() {
    const Scene s = testScene();
    const VecN q = q0(s);
    const Pose rel = relativePoseAt(s, q.data());
    for (int dir = 0; dir < 5; ++dir)
      for (double amount : {-0.6, 0.3, 0.9}) {
        const SelfMotion m = selfMotion(s, q, rel, dir, amount, 0.02);
        QVERIFY2(m.ok, qPrintable(QString("dir %1 amount %2").arg(dir).arg(amount)));
        QCOMPARE(m.null_dim, 5);
        // q really moved (by about |amount|: unit-speed steps along the null space) ...
        QVERIFY((m.q - q).norm() > 0.5 * std::abs(amount));
        // ... while the relative pose stayed within 1e-6.
        const Pose after = relativePoseAt(s, m.q.data());
        QVERIFY((after.translation() - rel.translation()).norm() < 1e-6);
        QVERIFY(std::abs(planarAngle(after) - planarAngle(rel)) < 1e-6);
        QVERIFY(m.rel_pos_error < 1e-6 && m.rel_ori_error < 1e-6);
      }
  }

  void zeroAmountIsIdentityAndBadDirectionRefused() {
    const Scene s = testScene();
    const VecN q = q0(s);
    const Pose rel = relativePoseAt(s, q.data());
    const SelfMotion z = selfMotion(s, q, rel, 0, 0.0);
    QVERIFY(z.ok);
    QVERIFY((z.q - q).norm() < 1e-9);
    const SelfMotion bad = selfMotion(s, q, rel, 7, 0.5);
    QVERIFY(!bad.ok);
    QVERIFY((bad.q - q).norm() == 0);
  }

  void singleArmSceneThrows() {
    Scene s = testScene();
    s.arms.pop_back();
    MatTN J;
    VecN q = VecN::Zero(4);
    QVERIFY_THROWS_EXCEPTION(Error, relativeJacobianAt(s, q.data(), J));
  }
};

QTEST_APPLESS_MAIN(TestNullSpace)
#include "test_null_space.moc"
