// Two readings the tool used to make silently, now named options (issue 22):
// controller.pseudo_inverse (filtered vs Moore-Penrose, 3.10) and controller.time_law
// (the path at clock time t or at its own time tau with tau' = s, 3.21 / 6.16).
#include <QtTest>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>

#include "core/io/scene_io.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"
#include "core/sim/simulation.h"

using namespace dal;

namespace {
Scene preset(const char* name) { return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene; }

using MatX = Eigen::MatrixXd;

// J = U diag(S) V^T, m x n with the given singular values (descending, m of them), random
// orthogonal U, V; columns listed in `zero` are then set to zero (saturated joints).
MatTN withSpectrum(std::mt19937& rng, int m, int n, const std::vector<double>& S,
                   const std::vector<int>& zero = {}) {
  std::normal_distribution<double> g;
  MatX A = MatX::NullaryExpr(m, m, [&] { return g(rng); });
  MatX B = MatX::NullaryExpr(n, n, [&] { return g(rng); });
  const MatX U = Eigen::HouseholderQR<MatX>(A).householderQ();
  const MatX V = Eigen::HouseholderQR<MatX>(B).householderQ();
  MatX D = MatX::Zero(m, n);
  for (int i = 0; i < m; ++i) D(i, i) = S[i];
  MatTN J = U * D * V.transpose();
  for (int c : zero) J.col(c).setZero();
  return J;
}

// The inverse a LevelInverse applies, column by column through solve().
MatX inverseOf(const LevelInverse& li, int m, int n) {
  MatX X(n, m);
  VecN y;
  for (int i = 0; i < m; ++i) {
    VecT e = VecT::Zero(m);
    e(i) = 1;
    li.solve(e, y);
    X.col(i) = y.head(n);
  }
  return X;
}

double sigmaMin(const MatTN& J) {
  Eigen::JacobiSVD<MatX> svd{MatX(J)};
  return svd.singularValues()(svd.singularValues().size() - 1);
}

// Path-time lag of a run: the samples' tau against the integral of the path level's scale.
struct TimeRun {
  std::vector<Sample> samples;
  Metrics metrics;
  double integral_s = 0;  ///< sum of s_path dt over the steps taken (compensated sum)
  double worst_step = 0;  ///< max over steps of |tau_k+1 - tau_k - s_k dt|
};
TimeRun runWithLaw(Scene s, TimeLaw law) {
  s.controller.time_law = law;
  Simulation sim(s);
  TimeRun out;
  double c = 0;  // Kahan compensation
  const long total = std::lround(s.duration / s.dt);
  for (long k = 0; k < total; ++k) {
    const double tau0 = sim.tau();
    sim.step();
    const double inc = pathLevelScale(sim.report()) * s.dt;
    out.worst_step = std::max(out.worst_step, std::abs(sim.tau() - tau0 - inc));
    const double y = inc - c, t = out.integral_s + y;
    c = (t - out.integral_s) - y;
    out.integral_s = t;
  }
  sim.finish();
  out.samples = sim.samples();
  out.metrics = sim.metrics();
  return out;
}
}  // namespace

class TestReadings : public QObject {
  Q_OBJECT
 private slots:
  // ---- pseudo_inverse = moore_penrose is the library pseudo-inverse
  void moorePenroseEqualsReference_data() {
    QTest::addColumn<int>("m");
    QTest::addColumn<int>("n");
    QTest::addColumn<double>("smin");  // smallest singular value (0: rank deficient)
    QTest::addColumn<int>("zeros");    // zero columns (saturated joints)
    QTest::newRow("3x4 well conditioned") << 3 << 4 << 0.5 << 0;
    QTest::newRow("3x4 sigma_min 1e-3") << 3 << 4 << 1e-3 << 0;
    QTest::newRow("6x7 sigma_min 1e-6") << 6 << 7 << 1e-6 << 0;
    QTest::newRow("6x7 sigma_min 1e-9") << 6 << 7 << 1e-9 << 0;
    QTest::newRow("6x14 sigma_min 0.039") << 6 << 14 << 0.039 << 0;
    QTest::newRow("3x6 rank 2") << 3 << 6 << 0.0 << 0;
    QTest::newRow("6x7 rank 5, 2 saturated") << 6 << 7 << 0.0 << 2;
    QTest::newRow("3x6 sigma_min 1e-4, 3 saturated") << 3 << 6 << 1e-4 << 3;
    QTest::newRow("4x6, 3 saturated: tall") << 4 << 6 << 0.3 << 3;
  }
  void moorePenroseEqualsReference() {
    QFETCH(int, m);
    QFETCH(int, n);
    QFETCH(double, smin);
    QFETCH(int, zeros);
    std::mt19937 rng(20240 + m * 31 + n);
    PinvOptions mp;
    mp.reading = PinvReading::MoorePenrose;
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> S(m);
      for (int i = 0; i < m; ++i) S[i] = std::pow(10.0, -0.3 * i) * (1 + 0.1 * trial);  // 1 .. 0.03
      S[m - 1] = smin;
      std::vector<int> zero;
      for (int z = 0; z < zeros; ++z) zero.push_back((trial + 2 * z) % n);
      const MatTN J = withSpectrum(rng, m, n, S, zero);
      LevelInverse li;
      li.compute(J, false, 0.0, 1e-6, mp);
      const MatX X = inverseOf(li, m, n);
      // Independent references: Eigen's complete orthogonal decomposition (its default
      // threshold is the same relative one) and the SVD's truncated inverse.
      const Eigen::CompleteOrthogonalDecomposition<MatX> cod{MatX(J)};
      const MatX ref = cod.pseudoInverse();
      Eigen::JacobiSVD<MatX> svd(MatX(J), Eigen::ComputeThinU | Eigen::ComputeThinV);
      const auto& sv = svd.singularValues();
      const double tol = relativeRankTolerance(m, n, sv(0));
      int rank = 0;
      MatX ref_svd = MatX::Zero(n, m);
      for (int i = 0; i < sv.size(); ++i)
        if (sv(i) > tol) {
          ref_svd += svd.matrixV().col(i) * (1.0 / sv(i)) * svd.matrixU().col(i).transpose();
          ++rank;
        }
      QCOMPARE(li.rank, rank);
      QCOMPARE(static_cast<int>(cod.rank()), rank);
      QVERIFY(!li.damped);
      // Forward error of a pseudo-inverse: about eps kappa |J^+|.
      const double kappa = sv(0) / sv(rank - 1);
      const double err = (X - ref).norm() / ref.norm(), err_svd = (X - ref_svd).norm() / ref_svd.norm();
      QVERIFY2(err < 1e-13 * kappa + 1e-14 && err_svd < 1e-13 * kappa + 1e-14,
               qPrintable(QString("trial %1: |X - COD^+| / |COD^+| = %2, vs SVD %3, kappa %4")
                              .arg(trial).arg(err).arg(err_svd).arg(kappa)));
      // And its basis spans J's row space: P = I - B B^T annihilates J^T.
      QCOMPARE(static_cast<int>(li.basis.cols()), rank);
      const MatX P = MatX::Identity(n, n) - li.basis * li.basis.transpose();
      QVERIFY((MatX(J) * P).norm() < 1e-12 * MatX(J).norm());
    }
  }

  // Near a singularity the plain J^+ grows as 1 / sigma_min; the filtered one does not.
  void moorePenroseIsUnboundedFilteredIsNot() {
    std::mt19937 rng(7);
    PinvOptions mp;
    mp.reading = PinvReading::MoorePenrose;
    for (double smin : {1e-2, 1e-4, 1e-6}) {
      const MatTN J = withSpectrum(rng, 3, 4, {1.0, 0.5, smin});
      LevelInverse a, b;
      a.compute(J, false, 0.0, 1e-9, mp);
      b.compute(J, false, 0.0, 1e-9, PinvOptions{});
      const double na = Eigen::JacobiSVD<MatX>(inverseOf(a, 3, 4)).singularValues()(0);
      const double nb = Eigen::JacobiSVD<MatX>(inverseOf(b, 3, 4)).singularValues()(0);
      QVERIFY2(std::abs(na * smin - 1) < 1e-8, qPrintable(QString("|J^+| = %1 at sigma_min %2").arg(na).arg(smin)));
      QVERIFY2(nb <= 1 / kSigmaDamp + 1e-9, qPrintable(QString("|J^#| = %1 at sigma_min %2").arg(nb).arg(smin)));
    }
  }

  // ---- pseudo_inverse = filtered is damped exactly below its threshold
  void filteredIsDampedExactlyBelowThreshold_data() {
    QTest::addColumn<double>("sigma0");
    QTest::addColumn<double>("lambda");
    QTest::newRow("defaults 0.04, 0.05") << kSigmaDamp << kLambdaMax;
    QTest::newRow("0.1, 0.2") << 0.1 << 0.2;
    QTest::newRow("0.01, 0.03") << 0.01 << 0.03;
  }
  void filteredIsDampedExactlyBelowThreshold() {
    QFETCH(double, sigma0);
    QFETCH(double, lambda);
    PinvOptions f;
    f.sigma_damp = sigma0;
    f.lambda_max = lambda;
    std::mt19937 rng(11);
    for (int m : {2, 3, 6}) {
      const int n = m + 2;
      for (double ratio : {1e-6, 0.2, 0.9, 0.999, 0.99999, 1.00001, 1.001, 1.5, 10.0}) {
        std::vector<double> S(m);
        for (int i = 0; i < m; ++i) S[i] = 2.0 - 0.1 * i;
        S[m - 1] = ratio * sigma0;
        const MatTN J = withSpectrum(rng, m, n, S);
        const double smin = sigmaMin(J);
        LevelInverse li;
        li.compute(J, false, 0.0, 1e-12, f);
        const MatX X = inverseOf(li, m, n);
        const MatX Jx = J;
        MatX ref;
        const bool below = smin < sigma0;
        if (below) {  // J^T (J J^T + lambda^2 I)^-1, lambda^2 = (1 - (sigma_min / sigma_0)^2) lambda_max^2
          const double q = smin / sigma0, l2 = lambda * lambda * (1 - q * q);
          ref = Jx.transpose() * (Jx * Jx.transpose() + l2 * MatX::Identity(m, m)).inverse();
        } else {
          ref = Jx.completeOrthogonalDecomposition().pseudoInverse();
        }
        const QString what = QString("m %1, sigma_min / sigma_0 = %2").arg(m).arg(smin / sigma0, 0, 'g', 8);
        QVERIFY2(li.damped == below && li.exact == !below, qPrintable(what));
        const double err = (X - ref).norm() / ref.norm();
        QVERIFY2(err < 1e-9, qPrintable(what + QString(": relative error %1").arg(err)));
        // lambda_max >= sigma_0 here: |J^#| <= 1 / sigma_0 however small sigma_min gets.
        const double nrm = Eigen::JacobiSVD<MatX>(X).singularValues()(0);
        QVERIFY2(nrm <= 1 / sigma0 * (1 + 1e-9), qPrintable(what + QString(": |J^#| = %1").arg(nrm)));
      }
    }
  }

  // A singular value at or below rank_tolerance is dropped, not damped, when the kept ones
  // leave |J^+|_F <= 1 / sigma_0: the filtered inverse is then the truncated J^+.
  void filteredTruncatesBelowRankTolerance() {
    std::mt19937 rng(5);
    const MatTN J = withSpectrum(rng, 3, 5, {1.5, 0.9, 1e-14});
    LevelInverse li;
    li.compute(J, false, 0.0, 1e-6, PinvOptions{});
    QCOMPARE(li.rank, 2);
    QVERIFY(!li.damped);
    Eigen::JacobiSVD<MatX> svd(MatX(J), Eigen::ComputeThinU | Eigen::ComputeThinV);
    MatX ref = MatX::Zero(5, 3);
    for (int i = 0; i < 2; ++i)
      ref += svd.matrixV().col(i) * (1.0 / svd.singularValues()(i)) * svd.matrixU().col(i).transpose();
    QVERIFY((inverseOf(li, 3, 5) - ref).norm() < 1e-13 * ref.norm());
  }

  // The filter and the plain pseudo-inverse coincide above the threshold (same factors).
  void readingsAgreeAboveThreshold() {
    std::mt19937 rng(3);
    PinvOptions mp;
    mp.reading = PinvReading::MoorePenrose;
    for (int trial = 0; trial < 20; ++trial) {
      const MatTN J = withSpectrum(rng, 3, 5, {1.5, 0.7, 0.05 + 0.01 * trial});
      LevelInverse a, b;
      a.compute(J, false, 0.0, 1e-6, mp);
      b.compute(J, false, 0.0, 1e-6, PinvOptions{});
      QVERIFY(a.exact && b.exact);
      QCOMPARE(inverseOf(a, 3, 5), inverseOf(b, 3, 5));  // bit for bit: both Q R^-T
    }
  }

  // ---- the scene whose run the reading changes (scenes/hierarchy_example_no_priority.json)
  void noPriorityPartsWhereSigmaMinPassesTheThreshold() {
    const std::string file = std::string(DAL_SCENES_DIR) + "/hierarchy_example_no_priority.json";
    const Scene s = loadScene(file).scene;
    const Comparison* mp = nullptr;
    for (const Comparison& k : s.comparisons)
      for (const auto& [path, value] : k.set)
        if (path == "controller.pseudo_inverse" && value == "moore_penrose") mp = &k;
    QVERIFY2(mp, "the scene offers the Moore-Penrose reading as a comparison");
    const Scene v = variantOf(s, *mp, file);
    QCOMPARE(v.controller.pseudo_inverse, PseudoInverse::MoorePenrose);
    Simulation a(s), b(v);
    a.run();
    b.run();
    const auto &A = a.samples(), &B = b.samples();
    QCOMPARE(A.size(), B.size());
    // The first instant whose command differs, and sigma_min of the stacked 3 x 3 level
    // [J_A position rows; orientation row] (3.26 with both tasks on one level) there.
    size_t k = 0;
    while (k < A.size() && A[k].dq == B[k].dq) ++k;
    QVERIFY(k < A.size());
    for (size_t i = 0; i < k; ++i) QVERIFY(A[i].q == B[i].q);
    const auto sigmaAt = [&](const VecN& q) {
      ChainData c;
      kinematics(s.arms[0].model, s.arms[0].base, q.data(), c);
      MatTN J;
      taskRows(Space::Planar, c.J, true, J, 0, 3);
      return sigmaMin(J);
    };
    const double before = sigmaAt(A[k - 1].q), at = sigmaAt(A[k].q);
    qInfo("parted at t = %.3f s: sigma_min %.5f (%.5f at the step before)", A[k].t, at, before);
    QVERIFY2(std::abs(A[k].t - 7.04) < 1e-9, qPrintable(QString("parted at t = %1").arg(A[k].t)));
    QVERIFY(before >= kSigmaDamp && at < kSigmaDamp);
    QVERIFY(std::abs(at - 0.03989) < 5e-6 && std::abs(before - 0.0428) < 5e-5);
    QVERIFY(A[k].degraded & kDamped);
    QVERIFY(!(B[k].degraded & kDamped));
    // What the notes and the lesson say: filtered rates stay below 2.07 rad/s and the
    // arm ends 0.398 m off the path; Moore-Penrose commands 21584 rad/s and ends 4.37 m off.
    const Metrics ma = a.metrics(), mb = b.metrics();
    qInfo("filtered: max |dq| %.4g rad/s, final path error %.4g m, max %.4g m; Moore-Penrose: %.6g rad/s, %.4g m, %.4g m",
          ma.at("max_abs_dq_A2"), ma.at("final_path_error"), ma.at("max_path_error"), mb.at("max_abs_dq_A2"),
          mb.at("final_path_error"), mb.at("max_path_error"));
    QVERIFY(ma.at("max_abs_dq_A2") < 2.07 && ma.at("max_abs_dq_A2") > 2.06);
    QVERIFY(std::abs(ma.at("final_path_error") - 0.398) < 0.0005);
    QVERIFY(std::abs(mb.at("max_abs_dq_A2") - 21584) < 1);
    QVERIFY(std::abs(mb.at("final_path_error") - 4.37) < 0.005);
    QVERIFY(std::abs(mb.at("max_path_error") - 4.61) < 0.005);
    // Both meet the expectations the scene writes for them.
    for (const auto& e : checkExpectations(s, ma)) QVERIFY2(e.known && e.passed, e.e.metric.c_str());
    for (const auto& e : checkExpectations(v, mb)) QVERIFY2(e.known && e.passed, e.e.metric.c_str());
  }

  // ---- controller.time_law
  // Under the scaled law tau is the integral of the path level's s over the run, to
  // round-off; the duration stays in clock time.
  void scaledTauIsTheIntegralOfS_data() {
    QTest::addColumn<QString>("scene");
    QTest::newRow("sns_example") << "sns_example";
    QTest::newRow("fault_tolerance_fast_q3_50_t5") << "fault_tolerance_fast_q3_50_t5";
  }
  void scaledTauIsTheIntegralOfS() {
    QFETCH(QString, scene);
    const Scene s = preset(scene.toUtf8().constData());
    const TimeRun r = runWithLaw(s, TimeLaw::Scaled);
    const Sample& last = r.samples.back();
    QCOMPARE(last.t, s.duration);
    QVERIFY2(std::abs(last.tau - r.integral_s) < 1e-12 * s.duration,
             qPrintable(QString("tau %1, integral of s dt %2").arg(last.tau, 0, 'g', 17).arg(r.integral_s, 0, 'g', 17)));
    QVERIFY(r.worst_step < 4 * std::numeric_limits<double>::epsilon() * s.duration);
    QVERIFY(last.tau < last.t - 0.05);  // the path was scaled: its own time fell behind
    QCOMPARE(r.metrics.at("final_tau"), last.tau);
    for (size_t i = 1; i < r.samples.size(); ++i) QVERIFY(r.samples[i].tau >= r.samples[i - 1].tau);
  }

  // With s = 1 at every step (the pseudo-inverse; SNS that never scales the path) the
  // scaled law is the clock law, bit for bit.
  void scaledEqualsClockWhenSStaysOne_data() {
    QTest::addColumn<QString>("scene");
    QTest::newRow("sns_example_pinv") << "sns_example_pinv";
    QTest::newRow("fault_tolerance_fast_q1_80_t5") << "fault_tolerance_fast_q1_80_t5";
  }
  void scaledEqualsClockWhenSStaysOne() {
    QFETCH(QString, scene);
    const Scene s = preset(scene.toUtf8().constData());
    const TimeRun c = runWithLaw(s, TimeLaw::Clock), t = runWithLaw(s, TimeLaw::Scaled);
    QCOMPARE(c.samples.size(), t.samples.size());
    for (size_t i = 0; i < c.samples.size(); ++i) {
      QCOMPARE(t.samples[i].tau, t.samples[i].t);
      QCOMPARE(c.samples[i].tau, c.samples[i].t);
      QVERIFY(t.samples[i].q == c.samples[i].q && t.samples[i].dq == c.samples[i].dq);
    }
    QVERIFY(!c.metrics.count("final_tau"));  // a clock run's summary is as before
    QCOMPARE(t.metrics.at("final_tau"), s.duration);
  }

  // sns_example: SNS scales the task (s down to 0.374 with the clock law). With the clock
  // law the path runs ahead and the arm ends 0.263 m behind; with tau' = s the path waits:
  // 0.0003 m at the end, with tau = 0.202 s of the 0.3 s run.
  void snsExampleEndsOnThePathWithTau() {
    const Scene s = preset("sns_example");
    const TimeRun c = runWithLaw(s, TimeLaw::Clock), t = runWithLaw(s, TimeLaw::Scaled);
    const double ec = c.metrics.at("final_path_error"), et = t.metrics.at("final_path_error");
    qInfo("final path error: clock %.5g m, scaled %.5g m; final tau %.5g s; min s %.4g / %.4g; max |q diff| %.3g",
          ec, et, t.samples.back().tau, c.metrics.at("min_task_scaling"), t.metrics.at("min_task_scaling"),
          (c.samples.back().q - t.samples.back().q).cwiseAbs().maxCoeff());
    QVERIFY(std::abs(ec - 0.263) < 0.0005);
    QVERIFY(et < 0.00035 && et > 0.00025);
    QVERIFY(std::abs(t.samples.back().tau - 0.202) < 0.0005);
    QVERIFY(std::abs(c.metrics.at("min_task_scaling") - 0.374) < 0.0005);
    QVERIFY(std::abs(t.metrics.at("min_task_scaling") - 0.556) < 0.0005);
    QCOMPARE(t.metrics.at("velocity_bound_violations"), 0.0);
    // Only the reference differs: the saturated arm moves almost as with the clock law.
    const double dq_end = (c.samples.back().q - t.samples.back().q).cwiseAbs().maxCoeff();
    QVERIFY(dq_end > 1.0e-5 && dq_end < 1.2e-5);
  }

  // The fault scene where SNS scales the path: the lag shrinks, tau ends near 8.08 s.
  void faultSceneLagsLessWithTau() {
    const Scene s = preset("fault_tolerance_fast_q3_50_t5");
    const TimeRun c = runWithLaw(s, TimeLaw::Clock), t = runWithLaw(s, TimeLaw::Scaled);
    qInfo("final path error: clock %.5g m, scaled %.5g m; final tau %.5g s; min s %.4g / %.4g",
          c.metrics.at("final_path_error"), t.metrics.at("final_path_error"), t.samples.back().tau,
          c.metrics.at("min_task_scaling"), t.metrics.at("min_task_scaling"));
    QVERIFY(std::abs(c.metrics.at("final_path_error") - 0.439) < 0.0005);
    QVERIFY(std::abs(t.metrics.at("final_path_error") - 0.261) < 0.0005);
    QVERIFY(std::abs(t.samples.back().tau - 8.08) < 0.005);
    QVERIFY(std::abs(t.metrics.at("min_task_scaling") - 0.278) < 0.0005);
    // Before the fault (t < 5 s) the path is never scaled: both laws give the same run.
    size_t k = 0;
    while (k < c.samples.size() && c.samples[k].q == t.samples[k].q) ++k;
    QVERIFY2(c.samples[k].t > 5.0 && c.samples[k].t < 5.01, qPrintable(QString("parted at %1").arg(c.samples[k].t)));
    QVERIFY(t.metrics.at("max_relative_position_error") < 1e-4 && t.metrics.at("velocity_bound_violations") == 0);
  }

  // The headless trajectory has a tau column only under the scaled law.
  void trajectoryCsvNamesTau() {
    Scene s = preset("sns_example");
    s.duration = 0.01;
    for (TimeLaw law : {TimeLaw::Clock, TimeLaw::Scaled}) {
      s.controller.time_law = law;
      Simulation sim(s);
      sim.run();
      const std::string csv = trajectoryCsv(s, sim.samples());
      const std::string head = csv.substr(0, csv.find('\n'));
      QCOMPARE(head.rfind(law == TimeLaw::Scaled ? "t,tau,q_A1," : "t,q_A1,", 0), size_t(0));
    }
  }
};

QTEST_GUILESS_MAIN(TestReadings)
#include "test_readings.moc"
