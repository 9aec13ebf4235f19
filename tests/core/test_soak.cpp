// Soak: every preset in scenes/ (planar and spatial) runs under a seeded stream of live
// edits, one every 0.5 s of simulated time: target drags (setTarget every step for 0.5 s,
// toward a point within 0.15 m per axis, as a mouse drag makes them), obstacle moves, task
// priority and enable toggles, supervisor toggles (setScene), fault injections and clears
// (addFault / clearFaults). The seed is fixed per preset (base seed ^ hash of its name), so
// presets see different streams. Checked: no NaN ever reaches q; the relative-task error
// bound (below) holds; the joint-limit bound (below) holds; memory stays flat (VmRSS); two
// runs with the same seed give the same trajectory bit for bit (hash of every q). A second
// stream (supervised(), below) checks the joint limits under the supervisor.
//
// Length: DAL_SOAK_SECONDS simulated seconds per preset (default 20, ~15 s of CTest on a
// loaded 2-core machine). Documented long run, one simulated hour per preset:
//   DAL_SOAK_SECONDS=3600 build/release/tests/core_test_soak
//
// Relative-task bound: tol = 1e-3 m, checked at every step where the relative task is
// enabled, has a priority strictly above every other enabled task, the step is not
// SNS-scaled (s == 1, no kScaled/kInfeasible), is not near a singularity (kSingular: a
// level lost rank or the singularity-robust damping of sigma < 0.04 is on, which trades
// exactness for bounded rates by design; seen 1.02 mm on baxter_planar_box's stretched
// arms), commands no joint past its velocity bound
// (kOverspeed: with pinv nothing bounds the rates, and a joint far past its limit gets a
// repulsive velocity (5.9) of tens of rad/s when the joint-limit task comes back on; the
// equations still hold J_R dq = 0, but the Euler step (2.27) errs by about |dq|^2 dt: seen
// 8.5 mm on Baxter at 50 rad/s; such steps are counted and printed), no fault is active (a
// faulty joint's executed velocity is clipped by the Simulation, which the top level does
// not see until the column is zeroed), and this condition has held for a settling time
// T = 1.5 ln(max(e0, tol) / tol) / K_R + 0.05 s, e0 being the error when it began to hold:
// the top level closes e' = -K_R e exactly (first order), so from e0 it is below tol after
// ln(e0/tol)/K_R; the factor 1.5 and the 50 ms cover the Euler step and the moving target.
// The presets' own expectations bound their fixed runs' grasp error at 3-8 times what those
// runs measure (1e-8 to 2e-5 m; 1e-4 m for the SNS presets, issue 22); under live edits the
// soak allows 1e-3 m. Not asserted for a
// preset with controller.wrench = identity (obstacle_wheelchair_identity_wrench): that
// preset exists to show the thesis's approximation of psi, whose missing S(P_R) term lets
// the grasp drift by millimetres by design (its description); the soak measured 2.9 mm
// there, and prints the figure instead.
//
// Integration step: the bound also needs a small enough dt. The planar presets' arms have no
// velocity bound, so kOverspeed never fires there and the same Euler error reaches the
// check. The top level gives J_R dq = K_R e exactly, so e_{k+1} = (1 - K_R dt) e_k + r_k,
// r_k ~ dt^2 dq^T (d2 x_R / dq2) dq / 2 the step's second-order residual; over a fast
// retreat the residuals add up to a peak proportional to dt |dq|^2. At dt = 10 ms
// joint_limits_case_III and _III_recursive erred 1.24 and 1.38 mm in an hour run (8 steps
// each, flags clear): the joint-limit task came on right below the relative task alone while
// B1 was 0.14-0.15 rad past its limit, so it was repelled at 20 (q_T - q) ~ -7 rad/s, |dq|
// 4.5-5.2 rad/s. Replayed, the two events peak at 1.24/1.38, 0.59/0.66, 0.23/0.26,
// 0.11/0.13 mm at 10, 5, 2, 1 ms. The thesis fixes no sampling time for 5.2.2, so the four
// joint_limits_case_* presets (one series, same arms) run at 2 ms; an hour of each then
// peaks at 0.57-0.60 mm, all of it an error still decaying at the end of the settling time.
// eulerStep() replays both events at the preset's dt and at 10 ms.
//
// Joint-limit bound: 1e-3 rad past a critical joint's limit (Tables 5.1, 5.4, 5.6), for a
// joint that was inside its limits when the check began (a joint caught outside, because
// the supervisor was just switched on, has no way to have stayed in), while the supervisor
// is on, the joint-limit task is enabled on the level right below the absolute task (the
// arrangement (5.16) is written for) and no fault is active.
//  - presets() measures it under the whole stress stream and prints it, without asserting:
//    an hour of it showed that the thesis's supervisor does not promise it there, and why.
//    (a) (5.16) adds a raised joint's repulsive velocity at the absolute task's priority,
//    not above it, so a task that asks for more (a drag at 0.3 m/s under K = 10, or the
//    error built up while a joint was locked, once the fault clears) wins: seen 0.14 rad
//    (Baxter w0). (b) (5.17) counts redundancy by rank(P_X): a critical joint "fits" in
//    a rank-1 null space that can hardly move it, and its projected repulsion vanishes:
//    seen w1 at rest 1.1 rad past its limit beside a raised w0. (c) A joint-limit task
//    toggled above the absolute task does not restrict it at all (its velocities (5.9) are
//    a joint-space objective with no Jacobian): seen 0.031 rad (Jaco joint 3).
//  - supervised() asserts it where "a feasible path exists": the preset's own path (the
//    thesis's, which the supervised case keeps inside the limits), the supervisor forced on
//    and the joint-limit task enabled below the absolute task throughout, with random
//    obstacle moves (the spatial presets have none: an hour of their looped path). The
//    budget is the sticky one and there are no hand-back toggles: the instant reading of
//    (5.17) and hand-back both free w0's place once it leaves its zone, so (b) lets w1
//    pass its limit in Baxter Case III itself (0.026 rad; its lesson says so).
//    No faults: locked joints stall the path, and the
//    error they leave (seen 0.24 m after 5 s of four locked joints) is recovered like a
//    jump once they clear, which is (a) again (seen: Baxter w0 0.175 rad past).
#include <QtTest>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

using namespace dal;
namespace fs = std::filesystem;

namespace {

constexpr double kTol = 1e-3;       // m
constexpr double kLimitTol = 1e-3;  // rad

double soakSeconds() {
  const char* e = std::getenv("DAL_SOAK_SECONDS");
  if (e && *e) return std::atof(e);
  return 20.0;
}

long vmRssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

struct SoakResult {
  uint64_t hash = 1469598103934665603ull;
  int steps = 0, edits = 0, refused = 0;
  bool finite = true;
  double firstNonFiniteT = -1;
  int checkedSteps = 0, violations = 0, overspeedSteps = 0, singularSteps = 0;
  double worstErr = 0, worstT = -1;
  unsigned worstFlags = 0;
  std::string lastEdit;
  double maxErrChecked = 0;
  // Joint limits under the supervisor
  int limitChecked = 0, limitViolations = 0;
  double worstExcess = 0, worstExcessT = -1;
  std::string worstJoint;
};

void hashIn(uint64_t& h, const VecN& q) {
  for (int i = 0; i < q.size(); ++i) {
    uint64_t b;
    const double v = q(i);
    std::memcpy(&b, &v, sizeof b);
    for (int k = 0; k < 8; ++k) {
      h ^= (b >> (8 * k)) & 0xff;
      h *= 1099511628211ull;
    }
  }
}

const TaskSpec* relativeTask(const Scene& s) { return s.findTask(TaskType::Relative); }

bool relativeOnTop(const Scene& s) {
  const TaskSpec* r = relativeTask(s);
  if (!r || !r->enabled) return false;
  for (const TaskSpec& t : s.tasks)
    if (&t != r && t.enabled && t.priority <= r->priority) return false;
  return true;
}

// The arrangement the supervisor (5.16, 5.17) is defined for: the joint-limit task on the
// level right below the (enabled) absolute task.
bool jlBelowAbsolute(const Scene& s) {
  const TaskSpec* jl = s.findTask(TaskType::JointLimits);
  const TaskSpec* ab = s.findTask(TaskType::Absolute);
  if (!jl || !ab || !jl->enabled || !ab->enabled || jl->priority <= ab->priority) return false;
  for (const TaskSpec& t : s.tasks)
    if (t.enabled && t.priority > ab->priority && t.priority < jl->priority) return false;
  return true;
}

/// Base seed ^ FNV-1a of the preset's name: each preset its own stream, the same every run.
uint32_t presetSeed(const std::string& name) {
  uint64_t h = 1469598103934665603ull;
  for (char ch : name) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  return 12345u ^ static_cast<uint32_t>(h);
}

/// Stress: the whole edit stream. Supervised: the supervisor on and the joint-limit task
/// enabled right below the absolute task throughout, the preset's own path (no target
/// drags, no task toggles, no faults), with obstacle moves.
enum class Stream { Stress, Supervised };

SoakResult soak(const Scene& preset, double seconds, uint32_t seed, Stream stream = Stream::Stress) {
  SoakResult res;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Simulation sim(preset);
  sim.setRecordLimit(256);
  const double dt = preset.dt;
  const int steps = static_cast<int>(std::llround(seconds / dt));
  const int every = std::max(1, static_cast<int>(std::llround(0.5 / dt)));
  const double kR = relativeTask(preset) ? relativeTask(preset)->gain : 1.0;
  bool holding = false;
  double holdSince = 0, settle = 0;
  std::vector<bool> armed;
  Vec3 drag_from = Vec3::Zero(), drag_to = Vec3::Zero();
  int drag_k0 = -1;
  for (int k = 0; k < steps; ++k) {
    if (k > 0 && k % every == 0) {
      Scene s = sim.scene();
      const int what = stream == Stream::Stress ? static_cast<int>(rng() % 7) : 1;
      try {
        switch (what) {
          case 0: {  // target drag, as the GUI makes it: over the next 0.5 s to a point
                     // within 0.15 m (per axis) of the master's current position
            drag_from = sim.report().p_Ad;
            drag_to = sim.controller().chain(s.master).ee.translation() + Vec3(0.15 * u(rng), 0.15 * u(rng), 0);
            drag_k0 = k;
            res.lastEdit = "target";
            break;
          }
          case 1:  // obstacle move
            for (Obstacle& o : s.obstacles) o.center += Vec3(0.1 * u(rng), 0.1 * u(rng), 0);
            sim.setScene(s);
            res.lastEdit = "obstacles";
            break;
          case 2: {  // priority toggle of one task: swap 1 <-> its original level
            TaskSpec& t = s.tasks[rng() % s.tasks.size()];
            t.priority = t.priority == 1 ? 1 + static_cast<int>(rng() % 3) + 1 : 1;
            sim.setScene(s);
            res.lastEdit = "priority";
            break;
          }
          case 3: {  // enable toggle
            TaskSpec& t = s.tasks[rng() % s.tasks.size()];
            t.enabled = !t.enabled;
            sim.setScene(s);
            res.lastEdit = "enable";
            break;
          }
          case 4:  // supervisor toggle
            s.controller.supervisor = !s.controller.supervisor;
            sim.setScene(s);
            res.lastEdit = "supervisor";
            break;
          case 5: {  // fault injection
            FaultSpec f;
            f.arm = static_cast<int>(rng() % s.arms.size());
            f.joint = static_cast<int>(rng() % s.arms[f.arm].model.dof());
            f.kind = rng() % 2 ? FaultSpec::Kind::Locked : FaultSpec::Kind::PLJTF;
            f.reduction = 0.5;
            sim.addFault(f);
            res.lastEdit = "fault";
            break;
          }
          default:
            sim.clearFaults();
            res.lastEdit = "clear faults";
        }
        ++res.edits;
      } catch (const Error&) {
        ++res.refused;  // setScene validates; an edit the validator refuses changes nothing
      }
    }
    if (drag_k0 >= 0) {
      const double f = std::min(1.0, double(k - drag_k0 + 1) / every);
      sim.setTarget(drag_from + f * (drag_to - drag_from));
      if (f >= 1) drag_k0 = -1;
    }
    sim.step();
    ++res.steps;
    hashIn(res.hash, sim.q());
    if (!sim.q().allFinite() && res.finite) {
      res.finite = false;
      res.firstNonFiniteT = sim.t();
    }
    const StepReport& r = sim.report();
    const bool faultActive = !sim.scene().faults.empty() &&
                             std::any_of(sim.scene().faults.begin(), sim.scene().faults.end(),
                                         [&](const FaultSpec& f) { return f.time <= r.t + 1e-12; });
    if (r.degraded & kOverspeed) ++res.overspeedSteps;
    if (r.degraded & kSingular) ++res.singularSteps;
    const bool cond = relativeOnTop(sim.scene()) && r.s >= 1 &&
                      !(r.degraded & (kScaled | kInfeasible | kOverspeed | kSingular)) && !faultActive;
    if (cond && !holding) {
      holding = true;
      holdSince = r.t;
      settle = 1.5 * std::log(std::max(r.rel_pos_error, kTol) / kTol) / kR + 0.05;
    } else if (!cond) {
      holding = false;
    }
    // Joint limits: while the supervisor is on, the joint-limit task is enabled and every
    // velocity bound is intact, a critical joint that is inside its limits must stay there
    // (to kLimitTol). A joint caught outside (the supervisor was just switched on, or a
    // fault just cleared) is checked once it is back in: there was no feasible way to be
    // inside before.
    const Scene& cur = sim.scene();
    const TaskSpec* jl = cur.findTask(TaskType::JointLimits);
    const bool jlCond = cur.controller.supervisor && jl && jl->enabled && !faultActive && jlBelowAbsolute(cur);
    if (jl) {
      armed.resize(jl->joints.size(), false);
      for (size_t i = 0; i < jl->joints.size(); ++i) {
        const CriticalJoint& c = jl->joints[i];
        const int k = (c.arm == 0 ? 0 : cur.arms[0].model.dof()) + c.joint;
        const double qk = sim.q()(k);
        const double excess = std::max(c.limit_lower - qk, qk - c.limit_upper);
        if (!jlCond) armed[i] = false;
        else if (!armed[i] && excess <= 0) armed[i] = true;
        if (!armed[i]) continue;
        ++res.limitChecked;
        if (excess > kLimitTol) {
          ++res.limitViolations;
          if (excess > res.worstExcess) {
            res.worstExcess = excess;
            res.worstExcessT = r.t;
            res.worstJoint = cur.arms[c.arm].name + "." + cur.arms[c.arm].model.joints[c.joint].name;
          }
        }
      }
    }
    if (holding && r.t - holdSince >= settle) {
      ++res.checkedSteps;
      res.maxErrChecked = std::max(res.maxErrChecked, r.rel_pos_error);
      if (r.rel_pos_error > kTol) {
        ++res.violations;
        if (r.rel_pos_error > res.worstErr) {
          res.worstErr = r.rel_pos_error;
          res.worstT = r.t;
          res.worstFlags = r.degraded;
        }
      }
    }
  }
  return res;
}

}  // namespace

class TestSoak : public QObject {
  Q_OBJECT
 private slots:
  void presets_data();
  void presets();
  void supervised_data();
  void supervised();
  void eulerStep_data();
  void eulerStep();
};

/// Every scenes/*.json, sorted.
std::vector<std::string> presetFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(DAL_SCENES_DIR))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

void TestSoak::presets_data() {
  QTest::addColumn<QString>("file");
  for (const auto& f : presetFiles()) QTest::newRow(fs::path(f).stem().string().c_str()) << QString::fromStdString(f);
}

void TestSoak::presets() {
  QFETCH(QString, file);
  const Scene preset = loadScene(file.toStdString()).scene;
  const double seconds = soakSeconds();
  const long rss0 = vmRssKb();
  const uint32_t seed = presetSeed(preset.name);
  const SoakResult a = soak(preset, seconds, seed);
  const long rss1 = vmRssKb();
  qInfo("%s: %g s at dt %g: %d steps, %d edits (%d refused), relative bound checked on %d steps, "
        "max checked error %.3g m, %d violations (worst %.3g m at t %.2f s, flags 0x%x), %d steps over a "
        "velocity bound, %d near a singularity; limits under the "
        "supervisor checked on %d joint-steps, %d past by > %g rad (worst %.3g rad, %s at t %.2f s); "
        "VmRSS %ld -> %ld kB",
        QTest::currentDataTag(), seconds, preset.dt, a.steps, a.edits, a.refused, a.checkedSteps,
        a.maxErrChecked, a.violations, a.worstErr, a.worstT, a.worstFlags, a.overspeedSteps, a.singularSteps, a.limitChecked, a.limitViolations,
        kLimitTol, a.worstExcess, a.worstJoint.c_str(), a.worstExcessT, rss0, rss1);
  QVERIFY2(a.finite, qPrintable(QString("non-finite q at t = %1 s").arg(a.firstNonFiniteT)));
  QVERIFY(a.edits > 0);
  if (preset.controller.wrench == Wrench::Identity) {
    qInfo("%s: identity wrench: relative bound not asserted (drift by design), max %.3g m", QTest::currentDataTag(),
          a.maxErrChecked);
  } else
  QVERIFY2(a.violations == 0,
           qPrintable(QString("relative error %1 m > %2 m at t = %3 s (flags 0x%4)")
                          .arg(a.worstErr).arg(kTol).arg(a.worstT).arg(a.worstFlags, 0, 16)));
  // Joint limits are measured here, not asserted: see the header (supervised() asserts them).
  // Flat memory: the recorder is capped, nothing else may grow with the run length.
  QVERIFY2(rss1 - rss0 < 16 * 1024, qPrintable(QString("VmRSS grew by %1 kB").arg(rss1 - rss0)));
  // Same seed, same trajectory, bit for bit.
  const SoakResult b = soak(preset, seconds, seed);
  QCOMPARE(b.hash, a.hash);
  QCOMPARE(b.steps, a.steps);
}

void TestSoak::supervised_data() {
  QTest::addColumn<QString>("file");
  for (const auto& f : presetFiles()) {
    Scene s = loadScene(f).scene;
    TaskSpec* jl = nullptr;
    for (TaskSpec& t : s.tasks)
      if (t.type == TaskType::JointLimits) jl = &t;
    if (!jl || jl->joints.empty()) continue;
    jl->enabled = true;
    if (!jlBelowAbsolute(s)) continue;  // the arrangement (5.16) is written for
    // A preset that exists to show a limit being passed (joint_limits_case_III_recursive:
    // the strict form gives the thesis's Case III violation) has no feasible path.
    const bool showsViolation = std::any_of(s.expectations.begin(), s.expectations.end(), [](const Expectation& e) {
      return e.metric.rfind("max_joint_limit_violation", 0) == 0 && e.min && *e.min > 0;
    });
    if (showsViolation) continue;
    QTest::newRow(fs::path(f).stem().string().c_str()) << QString::fromStdString(f);
  }
}

void TestSoak::supervised() {
  QFETCH(QString, file);
  Scene preset = loadScene(file.toStdString()).scene;
  preset.controller.supervisor = true;
  preset.controller.budget = Budget::Sticky;  // see the header: instant frees places like hand-back
  for (TaskSpec& t : preset.tasks)
    if (t.type == TaskType::JointLimits) t.enabled = true;
  const double seconds = soakSeconds();
  const SoakResult a = soak(preset, seconds, presetSeed(preset.name) ^ 0x5u, Stream::Supervised);
  qInfo("%s supervised: %g s, %d edits, limits checked on %d joint-steps, %d past by > %g rad (worst %.3g rad, "
        "%s at t %.2f s); grasp bound checked on %d steps, max %.3g m",
        QTest::currentDataTag(), seconds, a.edits, a.limitChecked, a.limitViolations, kLimitTol, a.worstExcess,
        a.worstJoint.c_str(), a.worstExcessT, a.checkedSteps, a.maxErrChecked);
  QVERIFY2(a.finite, qPrintable(QString("non-finite q at t = %1 s").arg(a.firstNonFiniteT)));
  QVERIFY(a.limitChecked > 0);
  QVERIFY2(a.limitViolations == 0,
           qPrintable(QString("%1 past its limit by %2 rad at t = %3 s with the supervisor on")
                          .arg(QString::fromStdString(a.worstJoint)).arg(a.worstExcess).arg(a.worstExcessT)));
}

// The two hour-run events of the header (Integration step), from the state the stream had
// reached: B1 past its limit, the joint-limit task enabled right below the relative task,
// the absolute task off, no supervisor.
void TestSoak::eulerStep_data() {
  QTest::addColumn<QString>("file");
  QTest::addColumn<QList<double>>("q");
  // What the joint_limits_case_* notes quote of each event, as written there: B1 past its
  // limit (rad), |dq| at the first step (rad/s), the peak grasp error at 2 ms and at 10 ms (m).
  QTest::addColumn<QList<double>>("quoted");
  const QString dir = QStringLiteral(DAL_SCENES_DIR) + "/";
  QTest::newRow("joint_limits_case_III t 1506.50")
      << dir + "joint_limits_case_III.json"
      << QList<double>{3.6287012002087584, -1.5873409817680679, -1.1237534996969778,
                       3.2874571778582675, 2.8683348641318172,  -3.8481853232463727}
      << QList<double>{0.15, 5.2, 0.23e-3, 1.24e-3};
  QTest::newRow("joint_limits_case_III_recursive t 1970.50")
      << dir + "joint_limits_case_III_recursive.json"
      << QList<double>{3.8677230175490238, -1.242705474928484, -1.6947021512296958,
                       3.2799517662784736, 2.2248454425265956, -3.1844818174142255}
      << QList<double>{0.14, 4.5, 0.26e-3, 1.38e-3};
}

namespace {
/// Whether `measured` reads as `quoted` to the digits it is written with (5.2: 5.15..5.25).
bool readsAs(double measured, double quoted) {
  const double digit = std::pow(10.0, std::floor(std::log10(std::abs(quoted))) - 1);  // two significant digits
  const double half = (std::abs(quoted / digit - std::round(quoted / digit)) < 1e-6 ? digit : digit / 10) / 2;
  return std::abs(measured - quoted) <= half * (1 + 1e-9);
}
}  // namespace

void TestSoak::eulerStep() {
  QFETCH(QString, file);
  QFETCH(QList<double>, q);
  QFETCH(QList<double>, quoted);
  Scene s = loadScene(file.toStdString()).scene;
  qsizetype i = 0;
  for (ArmSpec& a : s.arms)
    for (double& v : a.q0) v = q[i++];
  QCOMPARE(i, q.size());
  for (TaskSpec& t : s.tasks) {
    if (t.type == TaskType::Relative) t.priority = 1;
    if (t.type == TaskType::Absolute) t.enabled = false;
    if (t.type == TaskType::JointLimits) {
      t.priority = 2;
      t.enabled = true;
    }
  }
  s.controller.supervisor = false;
  // Peak grasp error over 1 s; every step must be one the soak checks (exact, flags clear).
  int flagged = 0;
  auto peak = [&](double dt, double& dq0) {
    Scene x = s;
    x.dt = dt;
    Simulation sim(x);
    double e = 0;
    for (long k = 0; k < std::lround(1.0 / dt); ++k) {
      sim.step();
      const StepReport& r = sim.report();
      if (k == 0) dq0 = r.dq.norm();
      if (r.degraded != 0) ++flagged;
      e = std::max(e, r.rel_pos_error);
    }
    return e;
  };
  double dq0 = 0, dq10 = 0;
  const double e = peak(s.dt, dq0), e10 = peak(0.01, dq10);
  QCOMPARE(flagged, 0);
  qInfo("%s: |dq| %.2f rad/s at the first step; peak grasp error %.3g m at dt %g, %.3g m at 10 ms",
        QTest::currentDataTag(), dq0, e, s.dt, e10);
  // B1 (arm B's first joint) past its critical limit where the replay starts.
  double past = 0;
  for (const TaskSpec& t : s.tasks)
    if (t.type == TaskType::JointLimits)
      for (const CriticalJoint& c : t.joints)
        if (c.arm == 1 && c.joint == 0) {
          const double qb1 = s.arms[1].q0[0];
          past = std::max(qb1 - c.limit_upper, c.limit_lower - qb1);
        }
  const double measured[] = {past, dq0, e, e10};
  const char* what[] = {"B1 past its limit", "|dq| at the first step", "peak grasp error at 2 ms", "at 10 ms"};
  QCOMPARE(s.dt, 0.002);  // the notes' "at 2 ms" is the presets' dt
  for (int k = 0; k < 4; ++k)
    QVERIFY2(readsAs(measured[k], quoted[k]),
             qPrintable(QString("%1: %2, the notes quote %3").arg(what[k]).arg(measured[k]).arg(quoted[k])));
  QVERIFY2(e10 > kTol, "the replay no longer shows the 10 ms failure: revisit the header");
  QVERIFY2(e <= kTol, qPrintable(QString("peak grasp error %1 m > %2 m at dt %3").arg(e).arg(kTol).arg(s.dt)));
}

// The hour-long run takes minutes per preset: lift QtTest's 5-minute watchdog unless the
// caller set one (CTest's own timeout still guards the short default run).
int main(int argc, char** argv) {
  if (!qEnvironmentVariableIsSet("QTEST_FUNCTION_TIMEOUT")) qputenv("QTEST_FUNCTION_TIMEOUT", "86400000");
  TestSoak t;
  return QTest::qExec(&t, argc, argv);
}
#include "test_soak.moc"
