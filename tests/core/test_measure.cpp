// Measures of recorded runs (core/sim/measure.h, issue 22 point 5): each kind read back
// from the samples by its own definition; the series a claim names (the end effector and
// the joint-limit activation among them); claims about two terms and about measures.
#include <QtTest>

#include <cmath>

#include "core/io/claims.h"
#include "core/io/scene_io.h"
#include "core/kinematics/chain.h"
#include "core/sim/measure.h"
#include "core/sim/quantity.h"

using namespace dal;

namespace {
Scene preset(const char* name) { return loadScene(std::string(DAL_SCENES_DIR) + "/" + name + ".json").scene; }

struct Run {
  Scene scene;
  std::vector<Sample> samples;
  Metrics metrics;
  RecordedRun recorded() const { return {&scene, &samples}; }
};

Run run(const Scene& s) {
  Simulation sim(s);
  sim.run();
  return {s, sim.samples(), sim.metrics()};
}

double measure(const std::string& text, const Run& r, const Run* other = nullptr) {
  const auto m = parseMeasure(text, "test");
  if (!m) throw Error(text + ": not a measure");
  const RecordedRun o = other ? other->recorded() : RecordedRun{};
  return evaluateMeasure(*m, r.recorded(), other ? &o : nullptr);
}

bool throws(const std::function<void()>& f, const char* part) {
  try {
    f();
  } catch (const Error& e) {
    return std::string(e.what()).find(part) != std::string::npos;
  }
  return false;
}

// The sns_example run (0.3 s at 1 ms: 301 samples) and its comparison 3 (plain
// Moore-Penrose), which parts from it during the run.
const Run& sns() {
  static const Run r = run(preset("sns_example"));
  return r;
}
const Run& snsPlain() {
  static const Run r = [] {
    const Scene s = preset("sns_example");
    return run(variantOf(s, s.comparisons[2], s.name));
  }();
  return r;
}
}  // namespace

class TestMeasure : public QObject {
  Q_OBJECT
 private slots:
  void sampleNearIsTheNearest() {
    const std::vector<Sample>& S = sns().samples;
    QCOMPARE(sampleNear(S, 0.1), 100);
    QCOMPARE(sampleNear(S, 0.1004), 100);
    QCOMPARE(sampleNear(S, 0.1006), 101);
    QCOMPARE(sampleNear(S, -1), 0);
    QCOMPARE(sampleNear(S, 9), int(S.size()) - 1);
    QCOMPARE(sampleNear({}, 0), -1);
  }

  void seriesByName() {
    const Scene& s = sns().scene;
    std::string why;
    QCOMPARE(findSeries("joint_positions.A2", s, &why).size(), size_t(1));
    QVERIFY(findSeries("joint_positions", s, &why).empty());  // several lines: name one
    QVERIFY(why.find("joint_positions.SERIES") != std::string::npos);
    const auto all = findSeries("joint_positions", s, &why, true);  // every joint, no limit line
    QCOMPARE(all.size(), size_t(4));
    QCOMPARE(all[3].name, std::string("joint_positions.A4"));
    QCOMPARE(findSeries("path_error", s, &why).front().name, std::string("path_error"));
    QVERIFY(findSeries("activation", s, &why, true).empty());  // no joint-limit task
    QVERIFY(why.find("does not apply") != std::string::npos);
    QVERIFY(findSeries("null_diag_critical", s, &why).empty());  // per run only
  }

  // The master's end effector, by the planar chain written out: unit links from the origin,
  // x = sum cos(q1 + .. + qk), angle = q1 + .. + q4; at t = 0 the path starts there.
  void endEffectorIsTheChain() {
    const Run& r = sns();
    std::string why;
    const auto x = findSeries("end_effector.x", r.scene, &why), y = findSeries("end_effector.y", r.scene, &why),
               a = findSeries("end_effector.angle", r.scene, &why);
    QVERIFY2(!x.empty() && !y.empty() && !a.empty(), why.c_str());
    for (size_t k : {size_t(0), size_t(150), r.samples.size() - 1}) {
      const Sample& s = r.samples[k];
      double px = 0, py = 0, th = 0;
      for (int i = 0; i < 4; ++i) {
        th += s.q(i);
        px += std::cos(th);
        py += std::sin(th);
      }
      QVERIFY(std::abs(x[0].value(s) - px) < 1e-12);
      QVERIFY(std::abs(y[0].value(s) - py) < 1e-12);
      QVERIFY(std::abs(std::remainder(a[0].value(s) - th, 2 * M_PI)) < 1e-12);
    }
    const TaskSpec* abs = r.scene.findTask(TaskType::Absolute);
    QVERIFY(std::abs(measure("end_effector.x@0", r) - abs->path.from.x()) < 1e-9);
    QVERIFY(std::abs(measure("end_effector.y@0", r) - abs->path.from.y()) < 1e-9);
    // A spatial arm has x, y, z and no planar angle.
    const Scene b = preset("baxter_circle_case_I");
    QCOMPARE(findSeries("end_effector", b, &why, true).size(), size_t(3));
    QVERIFY(findSeries("end_effector.angle", b, &why).empty());
  }

  // The activation w_i (5.11) of each joint the joint-limit task watches, as recorded.
  void activationIsTheSamples() {
    Scene s = preset("baxter_circle_case_II");
    s.duration = 25;
    const Run r = run(s);
    std::string why;
    const auto w = findSeries("activation", s, &why, true);
    QCOMPARE(w.size(), s.tasks[2].joints.size());
    QCOMPARE(w[0].name, std::string("activation.A5"));
    double last = -1;
    for (const Sample& x : r.samples) {
      QCOMPARE(w[0].value(x), x.w(4));
      if (x.w(4) > 0) last = x.t;
    }
    QVERIFY(last > 20 && last < 25);  // w0 leaves its zone before 25 s
    QCOMPARE(measure("last_t(activation.A5 > 0)", r), last);
  }

  void instant() {
    const Run& r = sns();
    QCOMPARE(measure("path_error@0.1", r), r.samples[100].path_error);
    QCOMPARE(measure("at(path_error, 0.1004)", r), r.samples[100].path_error);  // nearest sample
    QCOMPARE(measure("joint_velocities.A2@0", r), r.samples[0].dq(1));
    QCOMPARE(measure("scale@T", r), r.samples.back().s);
    QVERIFY(throws([&] { measure("path_error@0.5", r); }, "no sample near t = 0.5"));
    QVERIFY(throws([&] { measure("joint_positions@0.1", r); }, "needs one series"));
  }

  void extremes() {
    const Run& r = sns();
    double hi = -1, hi_t = -1, lo = 1e9, lo_t = -1, wlo = 1e9;
    for (const Sample& x : r.samples) {
      if (x.path_error > hi) hi = x.path_error, hi_t = x.t;
      if (x.s < lo) lo = x.s, lo_t = x.t;
      if (x.t >= 0.1 - 1e-9 && x.t <= 0.2 + 1e-9) wlo = std::min(wlo, x.s);
    }
    QCOMPARE(measure("max(path_error)", r), hi);
    QCOMPARE(measure("max_t(path_error)", r), hi_t);
    QCOMPARE(measure("min(scale)", r), lo);
    QCOMPARE(measure("min(scale)", r), r.metrics.at("min_task_scaling"));
    QCOMPARE(measure("min_t(scale)", r), lo_t);
    QCOMPARE(measure("min(scale, 0.1, 0.2)", r), wlo);
    QVERIFY(wlo > lo);  // the scale keeps falling after 0.2 s
    // Over every joint: the largest |dq| is the largest of the per-joint maxima.
    double most = -1e9;
    for (const Sample& x : r.samples) most = std::max(most, x.dq.maxCoeff());
    QCOMPARE(measure("max(joint_velocities)", r), most);
    QVERIFY(throws([&] { measure("max(path_error, 1, 2)", r); }, "no sample in the window"));
  }

  void conditionTimes() {
    const Run& r = sns();
    double first = -1, last = -1;
    for (const Sample& x : r.samples)
      if (x.s < 0.9) {
        if (first < 0) first = x.t;
        last = x.t;
      }
    QVERIFY(first > 0 && last == r.samples.back().t);
    QCOMPARE(measure("first_t(scale < 0.9)", r), first);
    QCOMPARE(measure("last_t(scale < 0.9)", r), last);
    QCOMPARE(measure("last_t(scale >= 0.9)", r), r.samples[sampleNear(r.samples, first) - 1].t);
    QCOMPARE(measure("first_t(scale < 0.9, 0.2, T)", r), 0.2);
    QVERIFY(throws([&] { measure("first_t(scale > 1)", r); }, "never holds"));
  }

  // Two runs of one scene: the largest difference over the joints at the same instant, its
  // instant, and the first instant it passes a tolerance.
  void twoRuns() {
    const Run &a = sns(), &b = snsPlain();
    QCOMPARE(a.samples.size(), b.samples.size());
    double most = -1, most_t = -1, part = -1, end = 0;
    for (size_t k = 0; k < a.samples.size(); ++k) {
      const double d = (a.samples[k].q - b.samples[k].q).cwiseAbs().maxCoeff();
      if (d > most) most = d, most_t = a.samples[k].t;
      if (part < 0 && d > 1e-6) part = a.samples[k].t;
      if (k + 1 == a.samples.size()) end = d;
    }
    QVERIFY(part > 0.05 && most > 1e-3);
    QCOMPARE(measure("gap(joint_positions, c3)", a, &b), most);
    QCOMPARE(measure("gap_t(joint_positions, c3)", a, &b), most_t);
    QCOMPARE(measure("part_t(joint_positions, c3, 1e-6)", a, &b), part);
    QCOMPARE(measure("gap(joint_positions, c3, T, T)", a, &b), end);
    QVERIFY(measure("gap(joint_positions, c3, 0, 0.05)", a, &b) < 1e-12);  // not parted yet
    QCOMPARE(measure("gap(joint_positions, c0)", a, &a), 0.0);
    QVERIFY(throws([&] { measure("part_t(joint_positions, c0, 0)", a, &a); }, "never differ"));
    QVERIFY(throws([&] { measure("gap(joint_positions, c3)", a); }, "no run to compare"));
  }

  void malformed() {
    QVERIFY(!parseMeasure("max_path_error", "x"));  // a plain metric
    for (const char* bad : {"peak(path_error)", "max(path_error", "max(path_error, 1)", "max(path_error, 2, 1)",
                            "at(path_error)", "path_error@soon", "first_t(scale)", "first_t(scale < x)",
                            "gap(joint_positions)", "gap(joint_positions, 3)", "part_t(joint_positions, c1)",
                            "part_t(joint_positions, c1, -1)", "max(1)"})
      QVERIFY2(throws([&] { parseMeasure(bad, "lesson.md"); }, "lesson.md: "), bad);
    const auto m = parseMeasure("part_t(joint_positions.A5, c2, 1e-3)", "x");
    QCOMPARE(m->kind, std::string("part_t"));
    QCOMPARE(m->series, std::string("joint_positions.A5"));
    QCOMPARE(m->other, 2);
    QCOMPARE(m->tolerance, 1e-3);
    const auto w = parseMeasure("max(joint_positions.A2, 50, T)", "x");
    QVERIFY(w->windowed && w->from == 50 && w->to_T);
    // Every kind has a meaning and an evaluator.
    for (const MeasureKind& k : measureKinds()) QVERIFY2(!k.meaning.empty() && k.evaluate, k.name.c_str());
  }

  // Claims about measures and about two terms (core/io/claims.h).
  void claimsReadMeasures() {
    const auto c = findClaims("{{first_t(scale < 0.9) = 0.05}} {{c3.final_path_error - final_path_error = -0.002}} "
                              "{{part_t(joint_positions, c3, 1e-6) = 0.06}} {{final_path_error / c3.final_path_error = 1.0}}",
                              "t");
    QCOMPARE(int(c.size()), 4);
    QCOMPARE(c[0].metric, std::string("first_t(scale < 0.9)"));  // the < inside the brackets is the condition's
    QCOMPARE(c[0].op, std::string("="));
    QCOMPARE(c[1].combine, '-');
    QCOMPARE(c[1].comparison, 3);
    QCOMPARE(c[1].other_comparison, 0);
    QCOMPARE(c[1].other_metric, std::string("final_path_error"));
    QCOMPARE(claimRuns(c[1]), (std::vector<int>{3, 0}));
    QCOMPARE(claimRuns(c[2]), (std::vector<int>{0, 3}));
    QVERIFY(!claimReadsSamples(c[1]) && claimReadsSamples(c[2]));
    auto runs = [&](int k) {
      const Run& r = k ? snsPlain() : sns();
      return ClaimRun{&r.scene, &r.samples, &r.metrics};
    };
    QCOMPARE(claimValue(c[1], runs), snsPlain().metrics.at("final_path_error") - sns().metrics.at("final_path_error"));
    QCOMPARE(claimValue(c[3], runs), sns().metrics.at("final_path_error") / snsPlain().metrics.at("final_path_error"));
    QCOMPARE(claimValue(c[2], runs), measure("part_t(joint_positions, c3, 1e-6)", sns(), &snsPlain()));
    QCOMPARE(showClaims("from {{first_t(scale < 0.9) = 0.05}} s"), std::string("from 0.05 s"));
    QVERIFY(throws([&] { claimValue(findClaims("{{no_such_metric = 1}}", "t")[0], runs); }, "no metric no_such_metric"));
    for (const char* bad : {"{{max(path_error = 1}}", "{{a - b < 1}}", "{{peak(x) = 1}}"})
      QVERIFY2(throws([&] { findClaims(bad, "lesson.md"); }, "lesson.md"), bad);
  }
};

QTEST_GUILESS_MAIN(TestMeasure)
#include "test_measure.moc"
