// Control-loop benchmarks, each over 10 000 seeded random problems (precomputed, cycled),
// every call timed on its own with steady_clock (about 20 ns of clock overhead included)
// so the median and the worst call are reported, ruckig-style, not only the mean. Every
// case also checks its answers and reports the largest error as a counter.
//
// Run it all (Release build, no -march=native: Debian's KDL crashes with it):
//   cmake -S . -B build/bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DDAL_BUILD_GUI=OFF -DDAL_BUILD_BENCH=ON
//   cmake --build build/bench --target dal_bench && build/bench/tests/bench/dal_bench
// A summary table (median / p99 / worst per call, the largest task error per level and the
// bound excess, ratios to KDL and to the targets) is printed at the end. The control steps
// are timed with the teaching report off (what a sweep runs); the report is then asked for
// outside the timing, to read each level's task error against its own equation.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <kdl/frames.hpp>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/control/controller.h"
#include "core/control/path.h"
#include "core/control/sns.h"
#include "core/io/robot_io.h"
#include "core/io/scene_io.h"
#include "core/kinematics/relative.h"
#include "core/math/linalg.h"
#include "core/sim/simulation.h"
#include "tests/common/flacco_sns.h"
#include "tests/common/kdl_chain.h"
#include "tests/common/sns_scenes.h"

using namespace dal;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kProblems = 10000;

// Per-call timings of one benchmark; the summary reads them after the run.
struct Stats {
  double median_us = 0, p99_us = 0, max_us = 0, err = 0, extra = 0;
  int levels = 0;                     ///< step cases: task levels checked
  std::array<double, 4> level_err{};  ///< largest |J_k dq_k - s_k x_k| per level (exact levels)
  double bound = -1;                  ///< largest bound excess (-1: not checked)
  long inexact = 0;                   ///< levels with s > 0 not exact (rank lost), over all calls
  long below_best = -1;  ///< problems whose s is below the exhaustive best s (-1: not checked)
  long below_ref = -1;   ///< the same for Flacco's SNS written independently (tests/common)
  double best_gap = 0;   ///< mean best s - s over the problems below it
  long s1_below_alone = -1;  ///< stack steps whose s_1 is below level 1's own SNS (-1: not checked)
};

// s-optimality (issue 22): how often the SNS scale is below the largest s any saturation set
// reaches (exhaustive, n <= 7), beside Flacco's algorithm on the same problems. Untimed.
void sOptimality(Stats& st, const std::vector<MatTN>& J, const std::vector<VecT>& x, const std::vector<double>& s,
                 const VecN& lo, const VecN& hi, double tol) {
  st.below_best = st.below_ref = 0;
  double gap = 0;
  for (size_t k = 0; k < s.size(); ++k) {
    const Eigen::MatrixXd Jx = J[k];
    const Eigen::VectorXd xx = x[k], l = lo, h = hi;
    const double best = dal::testing::bestScale(Jx, xx, l, h, tol);
    if (s[k] < best - 1e-9) {
      ++st.below_best;
      gap += best - s[k];
    }
    st.below_ref += dal::testing::flaccoSns(Jx, xx, l, h, tol).s < best - 1e-9;
  }
  st.best_gap = st.below_best ? gap / st.below_best : 0;
}
std::map<std::string, Stats>& results() {
  static std::map<std::string, Stats> r;
  return r;
}

struct Timer {
  std::vector<double> ns;
  Clock::time_point t0;
  explicit Timer(size_t n) { ns.reserve(n); }
  void start() { t0 = Clock::now(); }
  void stop() { ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count()); }
};

void finish(benchmark::State& st, const std::string& key, Timer& t, double err, const char* err_name, double extra = 0,
            const char* extra_name = nullptr) {
  std::vector<double> v = t.ns;
  std::sort(v.begin(), v.end());
  Stats s;
  if (!v.empty()) {
    s.median_us = v[v.size() / 2] * 1e-3;
    s.p99_us = v[static_cast<size_t>(0.99 * (v.size() - 1))] * 1e-3;
    s.max_us = v.back() * 1e-3;
  }
  s.err = err;
  s.extra = extra;
  results()[key] = s;
  st.counters["median_us"] = s.median_us;
  st.counters["p99_us"] = s.p99_us;
  st.counters["max_us"] = s.max_us;
  st.counters[err_name] = err;
  if (extra_name) st.counters[extra_name] = extra;
}

// ---------------------------------------------------------------- (1) SNS 6 x 7
struct SnsProblem {
  MatTN J;
  VecT x;
};
const std::vector<SnsProblem>& snsProblems(int n) {
  static std::map<int, std::vector<SnsProblem>> all;
  auto& p = all[n];
  if (p.empty()) {
    std::mt19937 rng(n == 7 ? 2024 : 2024 + n);
    std::uniform_real_distribution<double> U(-1, 1);
    p.resize(kProblems);
    for (auto& q : p) {
      q.J = MatTN::NullaryExpr(6, n, [&]() { return U(rng); });
      q.x = VecT::NullaryExpr(6, [&]() { return U(rng); });
    }
  }
  return p;
}

void BM_Sns6x7(benchmark::State& st) {
  const double scale = st.range(0) == 0 ? 1.0 : 0.2;
  const int n = static_cast<int>(st.range(1));
  const auto& P = snsProblems(n);
  const VecN lo = -VecN::Ones(n), hi = VecN::Ones(n);
  std::vector<VecT> xs(P.size());
  for (size_t i = 0; i < P.size(); ++i) xs[i] = scale * P[i].x;
  Timer t(3 * P.size());
  double task_err = 0, bound_err = 0;
  int scaled = 0, calls = 0;
  size_t i = 0;
  VecN dq;
  std::vector<double> s_of(P.size(), -1);
  for (auto _ : st) {
    t.start();
    const SnsResult r = snsVelocity(P[i].J, xs[i], lo, hi, 1e-10, dq);
    t.stop();
    benchmark::DoNotOptimize(dq.data());
    s_of[i] = r.s;
    task_err = std::max(task_err, (P[i].J * dq - r.s * xs[i]).cwiseAbs().maxCoeff());
    bound_err = std::max(bound_err, (dq.cwiseAbs().array() - 1).maxCoeff());
    scaled += r.s < 1;
    ++calls;
    i = (i + 1) % P.size();
  }
  st.counters["bound_excess"] = std::max(0.0, bound_err);
  st.counters["scaled_frac"] = double(scaled) / std::max(1, calls);
  const std::string key = "1_sns_6x" + std::to_string(n) + (scale == 1.0 ? "/xdot" : "/xdot*0.2");
  finish(st, key, t, task_err, "task_err", std::max(0.0, bound_err), "bound_excess");
  results()[key].levels = 1;
  results()[key].level_err[0] = task_err;
  results()[key].bound = std::max(0.0, bound_err);
  if (n <= 7) {
    std::vector<MatTN> Js;
    for (const auto& p : P) Js.push_back(p.J);
    sOptimality(results()[key], Js, xs, s_of, lo, hi, 1e-10);
  }
}
BENCHMARK(BM_Sns6x7)->Name("1_sns_6x7/xdot")->Args({0, 7})->Iterations(3 * kProblems);
BENCHMARK(BM_Sns6x7)->Name("1_sns_6x7/xdot*0.2")->Args({1, 7})->Iterations(3 * kProblems);
BENCHMARK(BM_Sns6x7)->Name("1_sns_6x14/xdot")->Args({0, 14})->Iterations(3 * kProblems);

// ---------------------------------------------------------------- (2) LWR4+ vs KDL
using dal::testing::kdlChain;
using dal::testing::toKdl;

struct Lwr {
  RobotModel m = loadRobotModel("lwr4plus");
  KDL::Chain chain = kdlChain(m);
  std::vector<std::array<double, 7>> q;
  std::vector<Eigen::Matrix<double, 6, 1>> v;
  std::vector<KDL::JntArray> kq;
  std::vector<KDL::Twist> kv;
  VecN lower, upper, q_opt, weights;
  double alpha = 0.25;
  Lwr() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    lower.resize(7);
    upper.resize(7);
    q_opt.setZero(7);
    weights.setOnes(7);
    for (int j = 0; j < 7; ++j) {
      upper(j) = m.joints[j].velocity;
      lower(j) = -upper(j);
    }
    for (int k = 0; k < kProblems; ++k) {
      std::array<double, 7> qa;
      KDL::JntArray kqa(7);
      for (int j = 0; j < 7; ++j) {
        const JointSpec& js = m.joints[j];
        qa[j] = std::uniform_real_distribution<double>(js.lower, js.upper)(rng);
        kqa(j) = qa[j];
      }
      Eigen::Matrix<double, 6, 1> t;
      for (int r = 0; r < 6; ++r) t(r) = U(rng);
      q.push_back(qa);
      kq.push_back(kqa);
      v.push_back(t);
      kv.push_back(KDL::Twist(KDL::Vector(t(0), t(1), t(2)), KDL::Vector(t(3), t(4), t(5))));
    }
  }
};
Lwr& lwr() {
  static Lwr l;
  return l;
}

// Project solvers include the Jacobian (FK + J + task rows), as KDL's CartToJnt does.
enum LwrSolver { kPinv, kNso, kDls, kSns };
void BM_LwrProject(benchmark::State& st) {
  Lwr& L = lwr();
  const auto which = static_cast<LwrSolver>(st.range(0));
  Timer t(3 * kProblems);
  ChainData d;
  MatTN J;
  MatNT Ji;
  MatN P;
  VecN dq(7);
  double err = 0;
  size_t i = 0;
  std::vector<MatTN> Js(kProblems);
  std::vector<VecT> xs(kProblems);
  std::vector<double> s_of(kProblems, -1);
  for (auto _ : st) {
    const VecT x = L.v[i];
    t.start();
    kinematics(L.m, Pose::Identity(), L.q[i].data(), d);
    taskRows(Space::Spatial, d.J, true, J, 0, 7);
    if (which == kPinv) {
      pinv(J, 1e-5, Ji);
      dq.noalias() = Ji * x;
    } else if (which == kNso) {
      pinv(J, 1e-5, Ji);
      nullProjector(J, Ji, P);
      VecN v0(7);
      for (int j = 0; j < 7; ++j) v0(j) = L.alpha * L.weights(j) * (L.q_opt(j) - L.q[i][j]);
      dq.noalias() = Ji * x;
      dq.noalias() += P * v0;
    } else if (which == kDls) {
      dls(J, 0.01, 1e-5, Ji);
      dq.noalias() = Ji * x;
    } else {
      s_of[i] = snsVelocity(J, x, L.lower, L.upper, 1e-5, dq).s;
    }
    t.stop();
    if (which == kSns) {
      Js[i] = J;
      xs[i] = x;
    }
    benchmark::DoNotOptimize(dq.data());
    if (which == kPinv || which == kNso) err = std::max(err, (J * dq - x).cwiseAbs().maxCoeff());
    if (which == kSns)
      err = std::max(err, std::max((dq - L.upper).maxCoeff(), (L.lower - dq).maxCoeff()));
    i = (i + 1) % kProblems;
  }
  static const char* keys[] = {"2_lwr4/project_pinv", "2_lwr4/project_pinv_nso", "2_lwr4/project_dls", "2_lwr4/project_sns"};
  finish(st, keys[which], t, std::max(0.0, err), which == kSns ? "bound_excess" : which == kDls ? "unused" : "task_err");
  if (which == kSns) sOptimality(results()[keys[which]], Js, xs, s_of, L.lower, L.upper, 1e-5);
}
BENCHMARK(BM_LwrProject)->Name("2_lwr4/project_pinv")->Arg(kPinv)->Iterations(3 * kProblems);
BENCHMARK(BM_LwrProject)->Name("2_lwr4/project_pinv_nso")->Arg(kNso)->Iterations(3 * kProblems);
BENCHMARK(BM_LwrProject)->Name("2_lwr4/project_dls")->Arg(kDls)->Iterations(3 * kProblems);
BENCHMARK(BM_LwrProject)->Name("2_lwr4/project_sns")->Arg(kSns)->Iterations(3 * kProblems);

// KDL on the same inputs; "diff" is the largest |dq_KDL - dq_project| (project pinv for
// pinv/wdls: KDL's wdls damps only below eps, so it equals pinv away from singularities;
// project pinv + projector for nso).
void BM_LwrKdl(benchmark::State& st) {
  Lwr& L = lwr();
  const auto which = static_cast<LwrSolver>(st.range(0));
  KDL::JntArray opt(7), w(7), qdot(7);
  for (int j = 0; j < 7; ++j) {
    opt(j) = L.q_opt(j);
    w(j) = L.weights(j);
  }
  KDL::ChainIkSolverVel_pinv pinvS(L.chain, 1e-5, 150);
  KDL::ChainIkSolverVel_pinv_nso nsoS(L.chain, opt, w, 1e-5, 150, L.alpha);
  KDL::ChainIkSolverVel_wdls wdlsS(L.chain, 1e-5, 150);
  wdlsS.setLambda(0.01);
  Timer t(3 * kProblems);
  ChainData d;
  MatTN J;
  MatNT Ji;
  MatN P;
  double diff = 0;
  size_t i = 0;
  for (auto _ : st) {
    t.start();
    if (which == kPinv) pinvS.CartToJnt(L.kq[i], L.kv[i], qdot);
    else if (which == kNso) nsoS.CartToJnt(L.kq[i], L.kv[i], qdot);
    else wdlsS.CartToJnt(L.kq[i], L.kv[i], qdot);
    t.stop();
    benchmark::DoNotOptimize(qdot.data.data());
    kinematics(L.m, Pose::Identity(), L.q[i].data(), d);
    taskRows(Space::Spatial, d.J, true, J, 0, 7);
    pinv(J, 1e-5, Ji);
    const VecT x = L.v[i];
    VecN ref = Ji * x;
    if (which == kNso) {
      nullProjector(J, Ji, P);
      VecN v0(7);
      for (int j = 0; j < 7; ++j) v0(j) = L.alpha * L.weights(j) * (L.q_opt(j) - L.q[i][j]);
      ref += P * v0;
    }
    for (int j = 0; j < 7; ++j) diff = std::max(diff, std::abs(qdot(j) - ref(j)));
    i = (i + 1) % kProblems;
  }
  static const char* keys[] = {"2_lwr4/kdl_pinv", "2_lwr4/kdl_pinv_nso", "2_lwr4/kdl_wdls"};
  finish(st, keys[which == kDls ? 2 : which], t, diff, "diff_vs_project");
}
BENCHMARK(BM_LwrKdl)->Name("2_lwr4/kdl_pinv")->Arg(kPinv)->Iterations(3 * kProblems);
BENCHMARK(BM_LwrKdl)->Name("2_lwr4/kdl_pinv_nso")->Arg(kNso)->Iterations(3 * kProblems);
BENCHMARK(BM_LwrKdl)->Name("2_lwr4/kdl_wdls")->Arg(kDls)->Iterations(3 * kProblems);

// ---------------------------------------------------------------- (3)(4) full steps
// Random states around the scene's initial configuration; the target near the master's
// end-effector (tests/common/sns_scenes.h, the states test_sns_exact checks). Checks:
// bounds, every exact level's own equation (StepReport::level[k].task_error), and the top
// (relative) level J_R dq = s_1 K_R e_R computed independently.
struct StepCase {
  Scene scene;
  std::vector<VecN> q;
  std::vector<Vec3> p;
};

StepCase makeStepCase(const Scene& scene, double dq_spread, double p_spread, unsigned seed) {
  const dal::testing::RandomStates st = dal::testing::randomStates(scene, kProblems, dq_spread, p_spread, seed);
  return StepCase{scene, st.q, st.p};
}

void runSteps(benchmark::State& st, const std::string& key, const StepCase& c) {
  const Scene& scene = c.scene;
  const int n = scene.dof();
  VecN q0 = c.q[0];
  Controller ctl(scene, q0.data());
  World world(scene);
  const TaskSpec* rel = scene.findTask(TaskType::Relative);
  Timer t(3 * kProblems);
  StepReport rep;
  double err = 0, bound = 0;
  int scaled = 0, calls = 0, levels = 0;
  long inexact = 0, sns_iterations = 0;
  std::array<double, 4> level_err{};
  size_t i = 0;
  std::array<ChainData, 2> ch;
  long s1_below = 0;
  const bool check_s1 = scene.controller.solver == Solver::SNS && rel && scene.dualArm();
  for (auto _ : st) {
    for (int a = 0; a < static_cast<int>(scene.arms.size()); ++a)
      forwardKinematics(scene.arms[a].model, scene.arms[a].base, c.q[i].data() + (a ? scene.arms[0].model.dof() : 0),
                        ch[a]);
    world.syncArms(ch.data(), static_cast<int>(scene.arms.size()));
    ControlInput in;
    in.t = 1.0;
    in.q = c.q[i].data();
    in.p_Ad = c.p[i];
    in.world = &world;
    in.report = false;
    t.start();
    ctl.step(in, rep);
    t.stop();
    benchmark::DoNotOptimize(rep.dq.data());
    ctl.report(rep);  // untimed: the per-level task errors
    for (int k = 0; k < rep.levels && k < 4; ++k) {
      const LevelReport& L = rep.level[k];
      if (L.rows == 0 || L.s <= 0) continue;
      if (L.exact) level_err[k] = std::max(level_err[k], L.task_error);
      else ++inexact;
    }
    levels = std::max(levels, rep.levels);
    if (scene.controller.solver == Solver::SNS)
      for (int j = 0; j < n; ++j) bound = std::max({bound, rep.dq(j) - rep.upper(j), rep.lower(j) - rep.dq(j)});
    if (rel && scene.dualArm()) {
      MatTN J_R;
      relativeJacobian(scene.space(), ctl.chain(scene.master), ctl.chain(1 - scene.master), scene.controller.wrench,
                       J_R);
      if (scene.master == 1) {
        MatTN tmp = J_R;
        const int nA = scene.arms[0].model.dof(), nB = scene.arms[1].model.dof();
        J_R.leftCols(nA) = tmp.rightCols(nA);
        J_R.rightCols(nB) = tmp.leftCols(nB);
      }
      const VecT x = rep.level[0].s * rel->gain * rep.e_R;
      err = std::max(err, (J_R * rep.dq - x).cwiseAbs().maxCoeff());
      // Lexicographic scales: s_1 is at least what the relative level reaches alone (Flacco's
      // SNS with the controller's rank test, sigma_min > kSigmaDamp), first pass only.
      if (check_s1 && calls < kProblems) {
        const Eigen::MatrixXd JR = J_R;
        const Eigen::VectorXd l = rep.lower, h = rep.upper, xr = rel->gain * Eigen::VectorXd(rep.e_R);
        const double alone = dal::testing::flaccoSns(JR, xr, l, h, scene.controller.rank_tolerance, kSigmaDamp).s;
        s1_below += rep.level[0].s < alone - 1e-9;
      }
    }
    scaled += rep.s < 1;
    sns_iterations += rep.sns_iterations;
    ++calls;
    i = (i + 1) % kProblems;
  }
  st.counters["bound_excess"] = std::max(0.0, bound);
  st.counters["scaled_frac"] = double(scaled) / std::max(1, calls);
  st.counters["sns_iter_mean"] = double(sns_iterations) / std::max(1, calls);  // saturations per step
  st.counters["inexact_levels"] = inexact;
  finish(st, key, t, err, "rel_task_err", std::max(0.0, bound), "bound_excess");
  Stats& r = results()[key];
  r.levels = levels;
  r.level_err = level_err;
  r.bound = scene.controller.solver == Solver::SNS ? std::max(0.0, bound) : -1;
  r.inexact = inexact;
  if (check_s1) r.s1_below_alone = s1_below;
}

const Scene& wheelchair() {
  static Scene s = loadScene(std::string(DAL_SCENES_DIR) + "/obstacle_wheelchair.json").scene;
  return s;
}
const Scene& baxter() {
  static Scene s = dal::testing::baxterSnsScene();
  return s;
}

void BM_StepPlanar(benchmark::State& st) {
  static StepCase c = makeStepCase(wheelchair(), 0.1, 0.05, 31);
  runSteps(st, "3_step_planar_3+3_pinv_obstacle", c);
}
BENCHMARK(BM_StepPlanar)->Name("3_step_planar_3+3_pinv_obstacle")->Iterations(3 * kProblems);

void BM_StepPlanarSns(benchmark::State& st) {
  static StepCase c = [] {
    Scene s = loadScene(std::string(DAL_SCENES_DIR) + "/fault_tolerance_fast_q1_80_t5.json").scene;
    return makeStepCase(s, 0.1, 0.05, 32);
  }();
  runSteps(st, "3b_step_planar_3+3_sns_fault_scene", c);
}
BENCHMARK(BM_StepPlanarSns)->Name("3b_step_planar_3+3_sns_fault_scene")->Iterations(3 * kProblems);

void BM_StepBaxter(benchmark::State& st) {
  static StepCase c = makeStepCase(baxter(), 0.2, 0.1, 33);
  static StepCase strict = [] {
    StepCase s = c;
    s.scene.controller.hierarchy = Hierarchy::Recursive;
    return s;
  }();
  if (st.range(0) == 0) runSteps(st, "4_step_baxter_14dof_sns", c);
  else runSteps(st, "4b_step_baxter_14dof_sns_strict", strict);
}
BENCHMARK(BM_StepBaxter)->Name("4_step_baxter_14dof_sns")->Arg(0)->Iterations(3 * kProblems);
BENCHMARK(BM_StepBaxter)->Name("4b_step_baxter_14dof_sns_strict")->Arg(1)->Iterations(3 * kProblems);

// ---------------------------------------------------------------- (5) relativeJacobian
void BM_RelJ(benchmark::State& st) {
  const Scene& s = st.range(0) == 0 ? wheelchair() : baxter();
  static std::map<int, StepCase> cases;
  if (!cases.count(st.range(0))) cases[st.range(0)] = makeStepCase(s, 0.5, 0, 40 + st.range(0));
  const StepCase& c = cases[st.range(0)];
  Timer t(3 * kProblems);
  std::array<ChainData, 2> ch;
  MatTN J_R;
  double err = 0;
  size_t i = 0;
  const int nA = s.arms[0].model.dof(), nB = s.arms[1].model.dof();
  for (auto _ : st) {
    kinematics(s.arms[0].model, s.arms[0].base, c.q[i].data(), ch[0]);
    kinematics(s.arms[1].model, s.arms[1].base, c.q[i].data() + nA, ch[1]);
    t.start();
    relativeJacobian(s.space(), ch[0], ch[1], Wrench::Exact, J_R);
    t.stop();
    benchmark::DoNotOptimize(J_R.data());
    if (i % 100 == 0) {
      // Identity check: J_R dq = finite-difference rate of the relative pose (position rows).
      VecN dq = VecN::Ones(nA + nB) * 0.3;
      const double h = 1e-7;
      VecN q2 = c.q[i] + h * dq;
      std::array<ChainData, 2> c2;
      kinematics(s.arms[0].model, s.arms[0].base, q2.data(), c2[0]);
      kinematics(s.arms[1].model, s.arms[1].base, q2.data() + nA, c2[1]);
      const Vec3 dp = (relativePose(c2[0], c2[1]).translation() - relativePose(ch[0], ch[1]).translation()) / h;
      const VecT v = J_R * dq;
      const int pr = positionRows(s.space());
      for (int r = 0; r < pr; ++r) err = std::max(err, std::abs(v(r) - dp(r)));
    }
    i = (i + 1) % kProblems;
  }
  (void)nB;
  finish(st, st.range(0) == 0 ? "5_relativeJacobian/planar_3+3" : "5_relativeJacobian/spatial_7+7", t, err, "fd_err");
}
BENCHMARK(BM_RelJ)->Name("5_relativeJacobian/planar_3+3")->Arg(0)->Iterations(3 * kProblems);
BENCHMARK(BM_RelJ)->Name("5_relativeJacobian/spatial_7+7")->Arg(1)->Iterations(3 * kProblems);

// ---------------------------------------------------------------- (6) throughput
void BM_Run(benchmark::State& st) {
  const Scene s = st.range(0) == 0
                      ? loadScene(std::string(DAL_SCENES_DIR) + "/fault_tolerance_fast_q1_80_t5.json").scene
                      : baxter();
  double best = 0, worst = 1e300;
  long steps = 0;
  double bound = 0;
  for (auto _ : st) {
    st.PauseTiming();
    Simulation sim(s);
    sim.setReport(false);  // what a sweep runs: the command without the teaching quantities
    st.ResumeTiming();
    const auto t0 = Clock::now();
    sim.run();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    st.PauseTiming();
    steps = sim.steps();
    best = std::max(best, steps / wall);
    worst = std::min(worst, steps / wall);
    for (const Sample& sm : sim.samples())
      for (int j = 0; j < sm.dq.size(); ++j)
        bound = std::max({bound, sm.dq(j) - sm.upper(j), sm.lower(j) - sm.dq(j)});
    st.ResumeTiming();
  }
  Stats r;
  r.median_us = 1e6 / worst;  // per step, slowest run
  r.extra = worst;
  r.err = bound;
  results()[st.range(0) == 0 ? "6_run/fault_tolerance_fast_q1_80_t5" : "6_run/baxter_sns"] = r;
  st.counters["steps"] = steps;
  st.counters["steps_per_s_min"] = worst;
  st.counters["steps_per_s_max"] = best;
  st.counters["bound_excess"] = std::max(0.0, bound);
}
BENCHMARK(BM_Run)->Name("6_run/fault_tolerance_fast_q1_80_t5")->Arg(0)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Run)->Name("6_run/baxter_sns")->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

void summary() {
  auto& R = results();
  auto get = [&](const std::string& k) { return R.count(k) ? R[k] : Stats{}; };
  std::printf("\n%-40s %9s %9s %9s %11s %9s %9s %9s %9s %8s\n", "case", "median_us", "p99_us", "max_us", "check",
              "err_L1", "err_L2", "err_L3", "bound_exc", "inexact");
  for (auto& [k, s] : R) {
    std::printf("%-40s %9.3f %9.3f %9.3f %11.3g", k.c_str(), s.median_us, s.p99_us, s.max_us, s.err);
    for (int l = 0; l < 3; ++l) {
      if (l < s.levels) std::printf(" %9.2g", s.level_err[l]);
      else std::printf(" %9s", "-");
    }
    if (s.bound >= 0) std::printf(" %9.2g", s.bound);
    else std::printf(" %9s", "-");
    if (s.levels > 1) std::printf(" %8ld", s.inexact);
    std::printf("\n");
  }
  std::printf("(err_Lk: largest |J_k dq_k - s_k x_k| over the calls where level k is exact (s_k > 0, full rank);\n"
              " inexact: level-calls with s_k > 0 that lost rank; check: the case's own counter, see its row)\n");
  std::printf("\ns-optimality over the %d problems (issue 22): below best = problems whose s is below the largest s\n"
              "any saturation set reaches (exhaustive, n <= 7); Flacco = the same count for Flacco's SNS written\n"
              "independently (tests/common/flacco_sns.h); s_1 below alone = stack steps whose top scale is below\n"
              "the relative level's own SNS:\n", kProblems);
  std::printf("%-40s %12s %12s %10s %16s\n", "case", "below best", "Flacco", "mean gap", "s_1 below alone");
  for (auto& [k, s] : R) {
    if (s.below_best < 0 && s.s1_below_alone < 0) continue;
    std::printf("%-40s", k.c_str());
    if (s.below_best >= 0) std::printf(" %12ld %12ld %10.3g", s.below_best, s.below_ref, s.best_gap);
    else std::printf(" %12s %12s %10s", "-", "-", "-");
    if (s.s1_below_alone >= 0) std::printf(" %16ld\n", s.s1_below_alone);
    else std::printf(" %16s\n", "-");
  }
  std::printf("\nproject / KDL (median):\n");
  const char* pairs[][2] = {{"2_lwr4/project_pinv", "2_lwr4/kdl_pinv"},
                            {"2_lwr4/project_pinv_nso", "2_lwr4/kdl_pinv_nso"},
                            {"2_lwr4/project_dls", "2_lwr4/kdl_wdls"},
                            {"2_lwr4/project_sns", "2_lwr4/kdl_pinv"}};
  for (auto& p : pairs) {
    const double a = get(p[0]).median_us, b = get(p[1]).median_us;
    if (a > 0 && b > 0) std::printf("  %-26s / %-22s = %.3f\n", p[0], p[1], a / b);
  }
  std::printf("\ntargets (issue 12; median per call; throughput = slowest of 3 runs):\n");
  auto target = [&](const char* name, const std::string& k, double v, double lim, bool le, const char* unit) {
    if (!R.count(k)) return;
    std::printf("  %-40s %12.3f %-8s target %s %g  -> %s (ratio %.2f)\n", name, v, unit, le ? "<=" : ">=", lim,
                (le ? v <= lim : v >= lim) ? "MET" : "NOT MET", v / lim);
  };
  target("SNS 6x7 (xdot)", "1_sns_6x7/xdot", get("1_sns_6x7/xdot").median_us, 1.0, true, "us");
  target("SNS 6x7 (0.2 xdot)", "1_sns_6x7/xdot*0.2", get("1_sns_6x7/xdot*0.2").median_us, 1.0, true, "us");
  target("planar 3+3 step, pinv + obstacle", "3_step_planar_3+3_pinv_obstacle",
         get("3_step_planar_3+3_pinv_obstacle").median_us, 2.0, true, "us");
  target("planar 3+3 step, SNS fault scene", "3b_step_planar_3+3_sns_fault_scene",
         get("3b_step_planar_3+3_sns_fault_scene").median_us, 4.0, true, "us");
  target("Baxter 14-DOF 3-level SNS step", "4_step_baxter_14dof_sns", get("4_step_baxter_14dof_sns").median_us, 10.0,
         true, "us");
  target("headless Baxter run (report off)", "6_run/baxter_sns", get("6_run/baxter_sns").extra, 1e5, false, "steps/s");
  target("headless fault scene run (report off)", "6_run/fault_tolerance_fast_q1_80_t5",
         get("6_run/fault_tolerance_fast_q1_80_t5").extra, 2e5, false, "steps/s");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  summary();
  return 0;
}
