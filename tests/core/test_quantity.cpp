// The catalogue of quantities and the sweep runner (issue 23): every metric a run produces
// is one form of one catalogue quantity and every form is produced; the tables read it in
// order; a sweep in core equals the same runs one by one, bit for bit, and cancels promptly.
#include <QtTest>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "core/control/task_share.h"
#include "core/io/scene_io.h"
#include "core/kinematics/chain.h"
#include "core/io/scene_source.h"
#include "core/sim/quantity.h"
#include "core/sim/sweep.h"

using namespace dal;

namespace {
std::string presetPath(const char* name) { return std::string(DAL_SCENES_DIR) + "/" + name + ".json"; }
Scene preset(const char* name) { return loadScene(presetPath(name)).scene; }

Metrics runFor(Scene s, double duration) {
  s.duration = duration;
  Simulation sim(s);
  sim.run();
  return sim.metrics();
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

class TestQuantity : public QObject {
  Q_OBJECT
 private slots:
  void jointLabels() {
    const Scene s = preset("obstacle_wheelchair");
    QCOMPARE(jointLabel(s, 0), std::string("A1"));
    const int na = s.arms[0].model.dof();
    QCOMPARE(jointLabel(s, na), std::string("B1"));
    QCOMPARE(jointLabel(s, 1, 2), std::string("B3"));
    QCOMPARE(jointLabel(s, na + 2), jointLabel(s, 1, 2));
  }

  void catalogueIsInOrderAndNamed() {
    const auto& q = quantities();
    QCOMPARE(int(q.size()), kQuantities);
    std::set<std::string> names;
    for (int i = 0; i < kQuantities; ++i) {
      QCOMPARE(int(q[i].id), i);
      QVERIFY2(!q[i].name.empty() && !q[i].label.empty() && !q[i].equation.empty(), q[i].name.c_str());
      QVERIFY2(names.insert(q[i].name).second, q[i].name.c_str());
      QCOMPARE(q[i].plotted(), i < kPlottedQuantities);
      QCOMPARE(findQuantity(q[i].name), &q[i]);
    }
    QVERIFY(findQuantity("no_such_quantity") == nullptr);
  }

  // Every metric of runs that make every kind happen (faults, joint limits with violations,
  // obstacles, the scaled time law) is a form of one quantity, and every form shows up.
  void everyMetricIsACatalogueForm() {
    std::set<std::string> seen;
    std::vector<std::pair<const char*, double>> runs = {{"fault_tolerance_q1_50_t5", 6},
                                                        {"obstacle_wheelchair", 3},
                                                        {"joint_limits_case_I", 3},
                                                        {"sns_example", 2},
                                                        {"hierarchy_example_no_priority", 7.1},  // damped from 7.04 s
                                                        {"obstacle_wheelchair_no_obstacle", 5},  // links touch the bottle
                                                        {"joint_limits_case_II", 38}};  // raised (orientations below)
    runs.push_back({"joint_limits_case_I", 1});  // again, with q0 below a q_L: a violation
    for (size_t k = 0; k < runs.size(); ++k) {
      const auto& [name, T] = runs[k];
      Scene s = preset(name);
      if (std::string(name) == "sns_example") s.controller.time_law = TimeLaw::Scaled;
      if (std::string(name) == "joint_limits_case_II")
        for (ArmSpec& a : s.arms) a.orientation_specified = true;
      if (k + 1 == runs.size()) {
        CriticalJoint& cj = s.tasks[2].joints[0];  // A2 starts at -1.01 rad
        cj.limit_lower = -0.9;
        cj.threshold_lower = -0.8;
      }
      for (const auto& [metric, v] : runFor(s, T)) {
        const MetricInfo info = metricInfo(metric);
        QVERIFY2(info.quantity && info.form, (std::string(name) + ": " + metric + " has no catalogue entry").c_str());
        QCOMPARE(info.form->per_joint, !info.joint.empty());
        if (info.form->per_joint) QCOMPARE(info.form->metric + info.joint, metric);
        seen.insert(info.form->metric);
      }
    }
    for (const Quantity& q : quantities())
      for (const RunForm& f : q.runs)
        QVERIFY2(seen.count(f.metric), (f.metric + " is in the catalogue but no run produced it").c_str());
    // The longest family wins: a per-joint violation is not a max_q_.
    QCOMPARE(metricInfo("max_joint_limit_violation_A2").form->metric, std::string("max_joint_limit_violation_"));
    QCOMPARE(metricInfo("max_joint_limit_violation").form->per_joint, false);
    QVERIFY(metricInfo("max_q_").form == nullptr);  // a family needs a joint
    QCOMPARE(metricInfo("final_r_B3").describe("final_r_B3"),
             std::string("Relative manipulability r_i (6.2), joint B3, at t = T"));
    QCOMPARE(metricInfo("max_path_error").describe("max_path_error"),
             std::string("Path error |p_Ad - p_Ae|, max over the run [m]"));
  }

  // The event times, contact pairs and the orientation error (issue 22 point 5) read back
  // from the recorded samples, each by its own definition.
  void eventMetricsAreTheSamples() {
    auto firstT = [](const Simulation& sim, auto pred) {
      for (const Sample& x : sim.samples())
        if (pred(x)) return x.t;
      return -1.0;
    };
    {  // Orientation task of 3.2.5: the third link's angle q1 + q2 + q3 from horizontal.
      Simulation sim(preset("hierarchy_example"));
      sim.run();
      double worst = 0, last = 0;
      for (const Sample& x : sim.samples()) {
        last = std::abs(std::remainder(x.q.sum(), 2 * M_PI));
        worst = std::max(worst, last);
      }
      const Metrics m = sim.metrics();
      QVERIFY(worst > 0.5);  // the link cannot stay horizontal late in the path
      QVERIFY(std::abs(m.at("max_orientation_error") - worst) < 1e-12);
      QVERIFY(std::abs(m.at("final_orientation_error") - last) < 1e-12);
      QVERIFY(!runFor(preset("sns_example"), 0.01).count("max_orientation_error"));  // no orientation task
    }
    {  // Critical (alpha < beta, 5.2.1) and raised: q_A2 enters its zone, the supervisor raises it.
      Scene s = preset("joint_limits_case_II");
      for (ArmSpec& a : s.arms) a.orientation_specified = true;
      s.duration = 40;
      Simulation sim(s);
      sim.run();
      const CriticalJoint cj = s.tasks[2].joints[0];
      QCOMPARE(cj.arm, 0);
      const int col = cj.joint;
      const double tc = firstT(sim, [&](const Sample& x) {
        const double q = x.q(col), lo = q - cj.limit_lower, hi = cj.limit_upper - q;
        return lo <= hi ? lo < cj.threshold_lower - cj.limit_lower : hi < cj.limit_upper - cj.threshold_upper;
      });
      const double tr = firstT(sim, [](const Sample& x) {
        return std::any_of(x.raised.begin(), x.raised.end(), [](bool b) { return b; });
      });
      const Metrics m = sim.metrics();
      const std::string lab = jointLabel(s, col);
      QVERIFY(tc > 30 && tr >= tc);
      QCOMPARE(m.at("first_critical_t_" + lab), tc);
      QCOMPARE(m.at("first_raised_t"), tr);
      QCOMPARE(m.at("last_critical_t_" + lab), 40.0);  // critical to the end
      // The same instants with the joint-limit task off: read from the zone, not the task.
      s.tasks[2].enabled = false;
      Simulation off(s);
      off.run();
      const Metrics mo = off.metrics();
      QVERIFY(mo.count("first_critical_t_" + lab));
      QVERIFY(!mo.count("first_raised_t") && !mo.count("null_diag_first_critical_" + lab));
    }
    {  // Contacts: which links, when.
      Simulation sim(preset("obstacle_wheelchair_no_obstacle"));
      sim.run();
      const Metrics m = sim.metrics();
      QCOMPARE(m.at("first_contact_t"), firstT(sim, [](const Sample& x) { return x.contacts > 0; }));
      double links = 0;
      for (const auto& [k, v] : m)
        if (k.rfind("contacts_link_", 0) == 0) links += v;
      QCOMPARE(links + m.at("contacts_object"), m.at("contacts"));  // no link-link pair here
      QCOMPARE(m.at("contacts_link_A3"), 1.0);
    }
    {  // Saturated by SNS (the zero columns of W, 3.22).
      Simulation sim(preset("sns_example"));
      sim.run();
      const Metrics m = sim.metrics();
      for (int i = 0; i < 4; ++i) {
        const double t = firstT(sim, [i](const Sample& x) { return x.saturated[i]; });
        const std::string k = "first_saturated_t_" + jointLabel(sim.scene(), i);
        QCOMPARE(m.count(k) ? m.at(k) : -1.0, t);
      }
      QCOMPARE(m.at("first_saturated_t_A1"), 0.0);  // row 0 of the worked example saturates joint 1
    }
  }

  // Kinematics the views read (issue 25 point 7), recorded once per sample: the master's
  // end-effector pose (its plot, the 3D view's trail) and the absolute task's share (its plot,
  // the Null space dock) equal a fresh computation from the sample's q and dq, with the master
  // either arm, planar and spatial, under the clock and the scaled time law (tau != t).
  void recordedKinematicsEqualAFreshComputation_data() {
    QTest::addColumn<QString>("scene");
    QTest::addColumn<int>("master");
    QTest::addColumn<bool>("scaled");
    QTest::newRow("planar, master A") << "obstacle_wheelchair" << 0 << false;
    QTest::newRow("planar, master B, scaled") << "obstacle_wheelchair" << 1 << true;
    QTest::newRow("spatial, master B") << "baxter_circle_case_III" << 1 << false;
    QTest::newRow("sns, scaled") << "sns_example" << 0 << true;
  }
  void recordedKinematicsEqualAFreshComputation() {
    QFETCH(QString, scene);
    QFETCH(int, master);
    QFETCH(bool, scaled);
    Scene s = preset(scene.toStdString().c_str());
    s.master = std::min<int>(master, static_cast<int>(s.arms.size()) - 1);
    if (scaled) s.controller.time_law = TimeLaw::Scaled;
    s.duration = 1.5;
    Simulation sim(s);
    sim.run();
    const auto share = quantity(QuantityId::AbsoluteShare).series(s);
    const auto ee = quantity(QuantityId::EndEffector).series(s);
    const int off = s.master ? s.arms[0].model.dof() : 0;
    double worst_p = 0, worst_share = 0, worst_tau = 0;
    int valid = 0;
    ChainData d;
    for (const Sample& x : sim.samples()) {
      forwardKinematics(s.arms[s.master].model, s.arms[s.master].base, x.q.data() + off, d);
      worst_p = std::max(worst_p, (x.T_Ae.matrix() - d.ee.matrix()).cwiseAbs().maxCoeff());
      const AbsoluteTaskShare a = absoluteTaskShare(s, x.tau, x.q, x.dq);
      QCOMPARE(x.absolute.valid, a.valid);
      valid += a.valid;
      for (double e : {x.absolute.share - a.share, x.absolute.asked - a.asked, x.absolute.delivered - a.delivered})
        worst_share = std::max(worst_share, std::abs(e));
      QCOMPARE(share[0].value(x), x.absolute.share);  // the plots read the recorded values
      for (int k = 0; k < (s.space() == Space::Planar ? 2 : 3); ++k) QCOMPARE(ee[k].value(x), x.T_Ae.translation()(k));
      if (s.space() == Space::Planar) QCOMPARE(ee[2].value(x), planarAngle(x.T_Ae));
      worst_tau = std::max(worst_tau, std::abs(x.tau - x.t));
    }
    QVERIFY(sim.samples().size() > 100);
    QCOMPARE(valid, int(sim.samples().size()));  // every preset here has an absolute task
    QVERIFY2(worst_p < 1e-12 && worst_share < 1e-9,
             (std::to_string(worst_p) + " m, share " + std::to_string(worst_share)).c_str());
    if (scaled && scene == "sns_example") QVERIFY2(worst_tau > 1e-6, "the scaled law lets tau lag t");
  }

  void tablesFollowTheCatalogue() {
    // The columns headless has always written, in its order (summary.json, sweep.csv).
    const std::vector<std::string> sweep = {"max_relative_position_error", "max_relative_orientation_error",
                                            "max_path_error", "min_obstacle_distance", "joint_limit_violations",
                                            "max_joint_limit_violation", "velocity_bound_violations",
                                            "min_task_scaling", "contacts", "steps"};
    QCOMPARE(tableMetrics(kSweepTable), sweep);
    QCOMPARE(tableFamilies(kSweepTable), (std::vector<std::string>{"final_r_", "fault_r_"}));
    const std::vector<std::string> summary = tableMetrics(kSummaryTable);
    QCOMPARE(summary.front(), std::string("max_relative_position_error"));
    QCOMPARE(summary.back(), std::string("wall_time_s"));
    QVERIFY(std::find(summary.begin(), summary.end(), "steps") == summary.end());
    // Compare rows of a one-arm scene without obstacles name no grasp error and no distance.
    const Scene one = preset("sns_example");
    const auto rows = tableMetrics(kCompareTable, &one);
    QVERIFY(std::find(rows.begin(), rows.end(), "max_relative_position_error") == rows.end());
    QVERIFY(std::find(rows.begin(), rows.end(), "min_obstacle_distance") == rows.end());
    QVERIFY(std::find(rows.begin(), rows.end(), "max_path_error") != rows.end());
  }

  void combinationsAreAnOdometer() {
    const std::vector<SweepAxis> axes = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
    const auto c = sweepCombinations(axes);
    QCOMPARE(int(c.size()), 6);
    QCOMPARE(c[0], (SweepChoice{0, 0}));
    QCOMPARE(c[1], (SweepChoice{0, 1}));
    QCOMPARE(c[3], (SweepChoice{1, 0}));
    QCOMPARE(sweepLabel(axes, c[5]), std::string("a=2 b=z"));
    QVERIFY_THROWS_EXCEPTION(Error, sweepCombinations({{"a", {}}}));
    QCOMPARE(splitSweepValues("v", "1,[2,3],\"a,b\""), (std::vector<std::string>{"1", "[2,3]", "\"a,b\""}));
    QVERIFY_THROWS_EXCEPTION(Error, splitSweepValues("v", "1,,2"));
  }

  // Two workers give, per combination, the metrics of the same scene run alone.
  void sweepEqualsRunsOneByOne() {
    const SceneSource src = readSceneSource(presetPath("fault_tolerance_q1_50_t5"));
    const std::vector<SweepAxis> axes = {{"faults[0].time", {"0.5", "1.5"}}, {"faults[0].reduction", {"0.5", "0.8"}}};
    const auto combos = sweepCombinations(axes);
    const auto scenes = sweepScenes(src, {{"sim.duration", "2"}}, axes, combos);
    QCOMPARE(scenes.size(), combos.size());
    QCOMPARE(scenes[3].faults[0].time, 1.5);
    std::atomic<int> calls{0};
    SweepOptions o;
    o.workers = 2;
    o.finished = [&](size_t, const RunResult&, SweepProgress p) {
      ++calls;
      QVERIFY(p.finished <= p.total);
    };
    const SweepOutcome out = runSweep(scenes, o);
    QCOMPARE(calls.load(), 4);
    QVERIFY(!out.cancelled);
    for (size_t i = 0; i < scenes.size(); ++i) {
      QVERIFY(out.done[i]);
      const Metrics alone = runFor(scenes[i], scenes[i].duration);
      for (const auto& [k, v] : alone) {
        if (k == "wall_time_s") continue;
        QVERIFY2(out.runs[i].metrics.count(k) && sameBits(out.runs[i].metrics.at(k), v), k.c_str());
      }
    }
    // The reduction changes r_i at the fault: the rows differ.
    QVERIFY(out.runs[0].metrics.at("fault_r_A1") != out.runs[2].metrics.at("fault_r_A1") ||
            out.runs[0].metrics.at("min_task_scaling") != out.runs[1].metrics.at("min_task_scaling"));
    const std::string csv = sweepCsv(axes, combos, out.runs, sweepColumns(out.runs, {}));
    QCOMPARE(QString::fromStdString(csv).count('\n'), 5);
    QVERIFY(csv.rfind("run,faults[0].time,faults[0].reduction,passed,max_relative_position_error,", 0) == 0);
  }

  // A sweep's worker hands each run the last one's record buffer (Simulation::recordInto):
  // the next run records into that same memory, and its samples are a fresh run's, bit for bit.
  void aRunRecordsIntoTheLastRunsBuffer() {
    Scene s = preset("sns_example");
    Simulation first(s);
    first.run();
    const size_t n = first.samples().size();
    std::vector<Sample> buffer = first.takeSampleBuffer();
    QVERIFY(buffer.size() == n && n > 10);
    const Sample* memory = buffer.data();
    Simulation second(s);
    second.recordInto(std::move(buffer));
    second.run();
    QCOMPARE(second.samples().data(), memory);
    Simulation fresh(s);
    fresh.run();
    QCOMPARE(second.samples().size(), fresh.samples().size());
    for (size_t i = 0; i < n; ++i) {
      const Sample &a = second.samples()[i], &b = fresh.samples()[i];
      QVERIFY(sameBits(a.t, b.t) && sameBits(a.s, b.s) && sameBits(a.path_error, b.path_error));
      for (int j = 0; j < a.q.size(); ++j) QVERIFY(sameBits(a.q(j), b.q(j)) && sameBits(a.dq(j), b.dq(j)));
    }
    // A buffer smaller than the run's reservation is not taken: the run keeps its own.
    std::vector<Sample> small(3);
    Simulation third(s);
    third.recordInto(std::move(small));
    third.run();
    QCOMPARE(third.samples().size(), n);
  }

  void sweepFigureFillsInAsRunsFinish() {
    const std::vector<SweepAxis> axes = {{"x", {"1", "2", "3"}}, {"g", {"a", "b"}}};
    const auto combos = sweepCombinations(axes);
    std::vector<RunResult> runs(combos.size());
    for (size_t i = 0; i < runs.size(); ++i) runs[i].metrics["max_path_error"] = double(i);
    std::vector<bool> done(runs.size(), false);
    done[0] = done[3] = true;  // x = 1 of g = a; x = 2 of g = b
    const SweepFigure f = sweepFigure("s", "max_path_error", axes, combos, runs, done, {"max_path_error"});
    QCOMPARE(int(f.panels.size()), 1);
    QCOMPARE(int(f.panels[0].series.size()), 2);
    QCOMPARE(f.panels[0].series[0].x, std::vector<double>{1.0});
    QCOMPARE(f.panels[0].series[1].x, std::vector<double>{2.0});
    QCOMPARE(f.panels[0].series[1].run, std::vector<size_t>{3});
    QCOMPARE(f.panels[0].series[1].label, std::string("g = b"));
    QVERIFY(f.panels[0].title.find("Path error") != std::string::npos);
  }

  // Cancel stops every worker within about a second, mid-run, and nothing unfinished is
  // reported done.
  void cancelStopsEveryWorkerPromptly() {
    Scene s = preset("fault_tolerance_q1_50_t5");
    s.duration = 400;  // a long run: far more than a second each
    const std::vector<Scene> scenes(4, s);
    std::atomic<bool> cancel{false};
    SweepOptions o;
    o.workers = 2;
    o.cancel = &cancel;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      cancel = true;
    });
    const auto t0 = std::chrono::steady_clock::now();
    const SweepOutcome out = runSweep(scenes, o);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stopper.join();
    QVERIFY(out.cancelled);
    for (bool d : out.done) QVERIFY(!d);
    QVERIFY2(took < 0.3 + 1.0, QByteArray::number(took));
  }

  void aFailingRunKeepsItsError() {
    const SceneSource src = readSceneSource(presetPath("sns_example"));
    QVERIFY_THROWS_EXCEPTION(Error, sweepScenes(src, {}, {{"tasks[9].gain", {"1"}}}, {{0}}));
    try {
      sweepScenes(src, {}, {{"sim.dt", {"0.001", "-1"}}}, {{0}, {1}});
      QFAIL("a negative dt was accepted");
    } catch (const Error& e) {
      QVERIFY2(std::string(e.what()).find("sweep combination sim.dt=-1") != std::string::npos, e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TestQuantity)
#include "test_quantity.moc"
