#pragma once
// Scenes and random states shared by the SNS exactness test and dal_bench, so both check
// the same problems: the Baxter 14-DOF three-level stack (relative, absolute, mid-range)
// and random states around a scene's initial configuration.
#include <random>
#include <vector>

#include "core/control/controller.h"
#include "core/io/robot_io.h"
#include "core/kinematics/chain.h"
#include "core/model/scene.h"

namespace dal::testing {

/// Baxter, both arms with orientation specified: relative (priority 1, K = 10), absolute
/// (priority 2, K = 5, a 0.2 m line up), mid-range (priority 3); SNS, successive form.
inline Scene baxterSnsScene() {
  Scene s;
  s.name = "bench_baxter";
  s.title = "Baxter, relative + absolute + mid-range, SNS";
  const std::vector<double> qL = {0.3, -0.55, -0.2, 1.0, 0.2, 0.9, 0.1};
  const std::vector<double> qR = {-0.3, -0.55, 0.2, 1.0, -0.2, 0.9, -0.1};
  for (int a = 0; a < 2; ++a) {
    ArmSpec arm;
    arm.name = a ? "B" : "A";
    arm.robot = a ? "baxter_right" : "baxter_left";
    arm.model = loadRobotModel(arm.robot);
    arm.q0 = a ? qR : qL;
    arm.orientation_specified = true;
    s.arms.push_back(arm);
  }
  ChainData d;
  kinematics(s.arms[0].model, s.arms[0].base, qL.data(), d);
  TaskSpec rel;
  rel.type = TaskType::Relative;
  rel.priority = 1;
  rel.gain = 10;
  TaskSpec abs;
  abs.type = TaskType::Absolute;
  abs.priority = 2;
  abs.gain = 5;
  abs.path.kind = Path::Kind::Line;
  abs.path.from = d.ee.translation();
  abs.path.to = d.ee.translation() + Vec3(0.0, 0.0, 0.2);
  abs.path.speed = 0.1;
  TaskSpec mid;
  mid.type = TaskType::MidRange;
  mid.priority = 3;
  mid.gain = 1;
  s.tasks = {rel, abs, mid};
  s.controller.solver = Solver::SNS;
  s.dt = 0.001;
  s.duration = 2.0;
  validate(s);
  return s;
}

/// Random joint positions (q0 + dq_spread U(-1, 1) per joint) and targets near the
/// master's initial end-effector (p_spread U(-1, 1) per axis, z fixed for planar scenes).
struct RandomStates {
  std::vector<VecN> q;
  std::vector<Vec3> p;
  /// The controller's input for state k at time t (the path's target p[k], at rest).
  ControlInput input(size_t k, double t) const {
    ControlInput in;
    in.t = t;
    in.q = q[k].data();
    in.p_Ad = p[k];
    return in;
  }
};
inline RandomStates randomStates(const Scene& scene, int count, double dq_spread, double p_spread,
                                 unsigned seed) {
  RandomStates c;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const int n = scene.dof();
  VecN q0(n);
  for (int a = 0, i = 0; a < static_cast<int>(scene.arms.size()); ++a)
    for (double v : scene.arms[a].q0) q0(i++) = v;
  ChainData d;
  kinematics(scene.arms[scene.master].model, scene.arms[scene.master].base,
             q0.data() + (scene.master ? scene.arms[0].model.dof() : 0), d);
  for (int k = 0; k < count; ++k) {
    VecN q = q0;
    for (int i = 0; i < n; ++i) q(i) += dq_spread * U(rng);
    const Vec3 p = d.ee.translation() +
                   p_spread * Vec3(U(rng), U(rng), scene.space() == Space::Planar ? 0 : U(rng));
    c.q.push_back(q);
    c.p.push_back(p);
  }
  return c;
}

}  // namespace dal::testing
