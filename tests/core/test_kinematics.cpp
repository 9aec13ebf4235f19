// Finite differences against every analytic Jacobian (2.10-2.18, 4.5-4.8); projector
// identities (3.14); the identity approximation of psi versus the master's angular rate.
#include <QtTest>
#include <random>

#include "core/kinematics/relative.h"
#include "core/math/linalg.h"
#include "core/model/scene.h"

using namespace dal;

namespace {
RobotModel spatialTestArm() {
  // A 7-DOF spatial chain with offsets in every parameter and a negative sign joint.
  RobotModel m;
  m.id = "test7";
  m.planar = false;
  const double rows[7][4] = {{0.05, M_PI / 2, 0.31, 0.1}, {0.0, -M_PI / 2, 0.0, -0.2},
                             {0.02, -M_PI / 2, 0.4, 0.0}, {0.0, M_PI / 2, 0.0, 0.3},
                             {0.01, M_PI / 2, 0.39, 0.0}, {0.0, -M_PI / 2, 0.0, 0.0},
                             {0.0, 0.0, 0.078, 0.5}};
  for (int i = 0; i < 7; ++i) {
    m.dh.push_back(DHRow{rows[i][0], rows[i][1], rows[i][2], rows[i][3], i == 2 ? -1.0 : 1.0});
    m.joints.push_back(JointSpec{});
  }
  m.tool.translation() = Vec3(0.01, 0.02, 0.1);
  return m;
}

// Twist error of pose B relative to pose A over h: [dp/h; rotvec(R_B R_A^T)/h].
Eigen::Matrix<double, 6, 1> fdTwist(const Pose& A, const Pose& B, double h) {
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = (B.translation() - A.translation()) / h;
  const Eigen::AngleAxisd aa(B.linear() * A.linear().transpose());
  v.tail<3>() = aa.angle() * aa.axis() / h;
  return v;
}
}  // namespace

class TestKinematics : public QObject {
  Q_OBJECT
 private slots:
  void planarForwardKinematics() {
    RobotModel m = RobotModel::planarChain({1.0, 0.5, 0.25});
    ChainData d;
    const double q[3] = {0.3, -0.4, 1.1};
    kinematics(m, planarPose(0.2, -0.1, 0.5), q, d);
    const double a1 = 0.5 + 0.3, a2 = a1 - 0.4, a3 = a2 + 1.1;
    const Vec3 p(0.2 + cos(a1) + 0.5 * cos(a2) + 0.25 * cos(a3),
                 -0.1 + sin(a1) + 0.5 * sin(a2) + 0.25 * sin(a3), 0);
    QVERIFY((d.ee.translation() - p).norm() < 1e-12);
    QVERIFY(std::abs(planarAngle(d.ee) - a3) < 1e-12);
    // Planar analytic = geometric: rows vx, vy, wz of (2.15).
    QCOMPARE(d.J(5, 0), 1.0);
    QVERIFY(std::abs(d.J(0, 2) + 0.25 * sin(a3)) < 1e-12);
  }

  void jacobiansMatchFiniteDifferences_data() {
    QTest::addColumn<bool>("planar");
    QTest::newRow("planar 5R") << true;
    QTest::newRow("spatial 7R DH") << false;
  }
  void jacobiansMatchFiniteDifferences() {
    QFETCH(bool, planar);
    RobotModel m = planar ? RobotModel::planarChain({0.7, 0.5, 0.4, 0.3, 0.2}) : spatialTestArm();
    const Pose base = planar ? planarPose(0.3, 0.1, 0.4) : Pose(Eigen::Translation3d(0.1, 0.2, 0.3));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-M_PI, M_PI);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> q(m.dof());
      for (double& v : q) v = U(rng);
      ChainData d, dp;
      kinematics(m, base, q.data(), d);
      const double h = 1e-7;
      for (int i = 0; i < m.dof(); ++i) {
        std::vector<double> qp = q;
        qp[i] += h;
        forwardKinematics(m, base, qp.data(), dp);
        worst = std::max(worst, (fdTwist(d.ee, dp.ee, h) - d.J.col(i)).cwiseAbs().maxCoeff());
      }
    }
    QVERIFY2(worst < 1e-6, qPrintable(QString("max |J - FD| = %1").arg(worst)));
  }

  void relativeJacobianMatchesFiniteDifferences_data() {
    QTest::addColumn<bool>("planar");
    QTest::newRow("planar 3+3") << true;
    QTest::newRow("spatial 7+7") << false;
  }
  void relativeJacobianMatchesFiniteDifferences() {
    // J_R with the exact psi (4.7, 4.8) is the derivative of the relative pose (P_R, R_R)
    // expressed in A_e.
    QFETCH(bool, planar);
    RobotModel A = planar ? RobotModel::planarChain({1, 1, 1}) : spatialTestArm();
    RobotModel B = planar ? RobotModel::planarChain({0.8, 0.9, 0.5}) : spatialTestArm();
    const Space sp = planar ? Space::Planar : Space::Spatial;
    const Pose bA = planar ? planarPose(0, 0, 0) : Pose::Identity();
    const Pose bB = planar ? planarPose(0.5, 0, 0.2) : Pose(Eigen::Translation3d(0, 1.48, 0));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-M_PI, M_PI);
    double worst = 0;
    const int nA = A.dof(), nB = B.dof();
    for (int trial = 0; trial < 100; ++trial) {
      std::vector<double> q(nA + nB);
      for (double& v : q) v = U(rng);
      ChainData a, b;
      kinematics(A, bA, q.data(), a);
      kinematics(B, bB, q.data() + nA, b);
      MatTN J_R;
      relativeJacobian(sp, a, b, Wrench::Exact, J_R);
      QCOMPARE(int(J_R.rows()), poseRows(sp));
      QCOMPARE(int(J_R.cols()), nA + nB);
      const Pose rel = relativePose(a, b);
      const double h = 1e-7;
      for (int i = 0; i < nA + nB; ++i) {
        std::vector<double> qp = q;
        qp[i] += h;
        ChainData ap, bp;
        forwardKinematics(A, bA, qp.data(), ap);
        forwardKinematics(B, bB, qp.data() + nA, bp);
        const Pose relp = relativePose(ap, bp);
        Eigen::Matrix<double, 6, 1> tw = fdTwist(rel, relp, h);
        for (int r = 0; r < J_R.rows(); ++r)
          worst = std::max(worst, std::abs(tw(twistRow(sp, r)) - J_R(r, i)));
      }
    }
    QVERIFY2(worst < 1e-6, qPrintable(QString("max |J_R - FD| = %1").arg(worst)));
  }

  void identityApproximationErrorGrowsWithMasterRotation() {
    // With psi = I the relative velocity misses S(P_R) R^T omega_A: the error is
    // |P_R| |omega_A| for a planar pair, so it grows linearly with the master's rotation rate.
    RobotModel A = RobotModel::planarChain({1, 1, 1});
    ChainData a, b;
    const double q[6] = {1.2, -0.6, 0.9, 1.9, 0.6, -0.9};
    kinematics(A, planarPose(0, 0, 0), q, a);
    kinematics(A, planarPose(0.5, 0, 0), q + 3, b);
    MatTN Je, Ji;
    relativeJacobian(Space::Planar, a, b, Wrench::Exact, Je);
    relativeJacobian(Space::Planar, a, b, Wrench::Identity, Ji);
    const double PR = relativePose(a, b).translation().norm();
    double prev = 0;
    for (double om : {0.01, 0.1, 1.0}) {
      // Joint velocity that rotates A's end-effector at rate om without translating it.
      MatTN JA;
      taskRows(Space::Planar, a.J, true, JA, 0, 3);
      VecT xd(3);
      xd << 0, 0, om;
      MatNT JAi;
      pinv(JA, 1e-9, JAi);
      VecN dq = VecN::Zero(6);
      dq.head(3) = JAi * xd;
      const double err = ((Je - Ji) * dq).head(2).norm();
      QVERIFY(std::abs(err - PR * om) < 1e-9);
      QVERIFY(err > prev);
      prev = err;
    }
  }

  void projectorIdentities() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int trial = 0; trial < 100; ++trial) {
      const int m = 1 + trial % 6, n = m + 1 + trial % 5;
      MatTN J = MatTN::NullaryExpr(m, n, [&]() { return U(rng); });
      if (trial % 10 == 0) J.row(m - 1) = J.row(0);  // rank-deficient case
      MatNT Jp;
      const int rank = pinv(J, 1e-9, Jp);
      MatN P;
      nullProjector(J, Jp, P);
      QVERIFY((J * P).cwiseAbs().maxCoeff() < 1e-12);
      QVERIFY((P * P - P).cwiseAbs().maxCoeff() < 1e-12);
      QVERIFY((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-12);
      QCOMPARE(projectorRank(P), n - rank);
      QCOMPARE(numericalRank(P, 1e-9), n - rank);
      QCOMPARE(rank, (trial % 10 == 0 && m > 1) ? m - 1 : m);
    }
  }

  void dampedAndWeightedInverses() {
    MatTN J(2, 3);
    J << 1, 2, 0, 0, 1, 1;
    MatNT Jd, Jp, Jw;
    pinv(J, 1e-12, Jp);
    dls(J, 0.0, 1e-12, Jd);
    QVERIFY((Jd - Jp).cwiseAbs().maxCoeff() < 1e-12);  // k = 0 gives the pseudo-inverse
    dls(J, 0.5, 1e-12, Jd);
    QVERIFY((Jd * VecT::Ones(2)).norm() < (Jp * VecT::Ones(2)).norm());  // damping shrinks dq
    VecN w(3);
    w << 1, 10, 1;
    weightedPinv(J, w, 1e-12, Jw);
    VecT x(2);
    x << 0.3, -0.7;
    const VecN dq = Jw * x;
    QVERIFY((J * dq - x).norm() < 1e-12);  // still solves the task
    QVERIFY(std::abs(dq(1)) < std::abs((Jp * x)(1)));  // the heavy joint moves less
  }

  void badArgumentsGiveErrors() {
    RobotModel m = RobotModel::planarChain({1, 0, 1});
    QVERIFY_THROWS_EXCEPTION(Error, validate(m));
    RobotModel e;
    QVERIFY_THROWS_EXCEPTION(Error, validate(e));
    RobotModel big = RobotModel::planarChain(std::vector<double>(kMaxArmDof + 1, 0.1));
    QVERIFY_THROWS_EXCEPTION(Error, validate(big));
    RobotModel nan = RobotModel::planarChain({1, 1});
    nan.dh[1].a = std::nan("");
    QVERIFY_THROWS_EXCEPTION(Error, validate(nan));
    RobotModel lim = RobotModel::planarChain({1, 1});
    lim.joints[0].lower = 1;
    lim.joints[0].upper = -1;
    try {
      validate(lim, "arms[0]");
      QFAIL("expected an error");
    } catch (const Error& err) {
      QVERIFY(QString(err.what()).contains("arms[0].joints[0]"));
      QVERIFY(QString(err.what()).contains("lower limit"));
    }
  }
};

QTEST_APPLESS_MAIN(TestKinematics)
#include "test_kinematics.moc"
