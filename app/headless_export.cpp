// Headless export of a run as a real robot's joint trajectory, and the replay check of a
// trajectory file against a robot model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/headless_cli.h"
#include "core/io/hardware.h"
#include "core/io/robot_io.h"
#include "core/io/trajectory_io.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/relative.h"
#include "core/sim/simulation.h"

namespace dal::cli {

namespace {

std::string fmt(double v, const char* f = "%.6g") {
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// Models of a robot name: "baxter" is both Baxter arms (left, then right, as the replay CSV
/// orders them); anything else is one model id or file.
std::vector<RobotModel> modelsForRobot(const std::string& name) {
  if (name == "baxter") return {loadRobotModel("baxter_left"), loadRobotModel("baxter_right")};
  return {loadRobotModel(name)};
}

/// One robot's trajectory and the models whose limits it must respect (joint order).
struct Export {
  Trajectory traj;
  std::vector<RobotModel> models;
  std::vector<std::string> arm_names;  // scene arms that drive it
};

std::string sideStem(const std::string& id, std::string& side) {
  for (const char* s : {"_left", "_right"})
    if (id.size() > std::strlen(s) && id.ends_with(s)) {
      side = s + 1;
      return id.substr(0, id.size() - std::strlen(s));
    }
  side.clear();
  return id;
}

std::vector<Export> buildExports(const Scene& sc, const Simulation& sim) {
  const auto& S = sim.samples();
  if (S.empty()) throw Error("the run recorded no samples");
  const int na = static_cast<int>(sc.arms.size());
  const int off[2] = {0, sc.arms[0].model.dof()};
  // Times and q of every step plus the final state; velocity is the executed one,
  // (q[k+1] - q[k]) / dt of the Euler step (2.27), so it agrees with q exactly.
  std::vector<double> times;
  std::vector<VecN> q;
  for (const Sample& s : S) {
    times.push_back(s.t);
    q.push_back(s.q);
  }
  times.push_back(sim.t());
  q.push_back(sim.q());
  const size_t N = times.size();
  std::vector<VecN> dq(N);
  for (size_t k = 0; k + 1 < N; ++k) dq[k] = (q[k + 1] - q[k]) / (times[k + 1] - times[k]);
  dq[N - 1] = dq[N > 1 ? N - 2 : 0];
  if (N == 1) dq[0] = VecN::Zero(q[0].size());

  auto armRows = [&](int a, const std::vector<VecN>& src) {
    std::vector<std::vector<double>> rows(N);
    for (size_t k = 0; k < N; ++k)
      rows[k].assign(src[k].data() + off[a], src[k].data() + off[a] + sc.arms[a].model.dof());
    return rows;
  };

  std::vector<Export> out;
  std::vector<PlanarArmHistory> planar;
  std::vector<int> planar_arms, spatial_arms;
  for (int a = 0; a < na; ++a) {
    const ArmSpec& arm = sc.arms[a];
    if (arm.model.hardware) {
      planar.push_back({arm.model, armRows(a, q), armRows(a, dq)});
      planar_arms.push_back(a);
    } else if (!arm.model.planar && arm.robot != "planar") {
      spatial_arms.push_back(a);
    } else {
      throw Error("arm '" + arm.name + "' (robot \"" + arm.robot +
                  "\") stands for no real robot: use a robot file (lwr4plus, jaco2, "
                  "baxter_left, ...) or a hardware-configured planar model (lwr4plus_planar, "
                  "jaco2_planar, baxter_left_planar, baxter_right_planar)");
    }
  }
  if (!planar.empty()) {
    for (Trajectory& t : hardwareTrajectories(times, planar, sc.name)) {
      Export e;
      e.models = modelsForRobot(t.robot);
      std::vector<std::string> names;
      for (const auto& m : e.models)
        for (const auto& j : m.joints) names.push_back(j.name);
      if (names != t.joint_names) e.models = {loadRobotModel(t.robot)};
      for (int a : planar_arms) {
        const HardwareMap& h = *sc.arms[a].model.hardware;
        std::string side;
        if (h.robot == t.robot || sideStem(h.robot, side) == t.robot)
          e.arm_names.push_back(sc.arms[a].name);
      }
      e.traj = std::move(t);
      out.push_back(std::move(e));
    }
  }
  // Robot-file arms: their own joints; X_left + X_right make one robot X (Baxter).
  std::vector<bool> used(na, false);
  for (int a : spatial_arms) {
    if (used[a]) continue;
    std::vector<int> group = {a};
    std::string side_a, side_b;
    const std::string stem = sideStem(sc.arms[a].model.id, side_a);
    for (int b : spatial_arms)
      if (b != a && !used[b] && !side_a.empty() &&
          sideStem(sc.arms[b].model.id, side_b) == stem && side_b != side_a)
        group.push_back(b);
    std::sort(group.begin(), group.end(), [&](int x, int y) {
      std::string sx, sy;
      sideStem(sc.arms[x].model.id, sx);
      sideStem(sc.arms[y].model.id, sy);
      return sx < sy;  // left before right
    });
    Export e;
    e.traj.robot = group.size() > 1 ? stem : sc.arms[a].model.id;
    e.traj.scene = sc.name;
    e.traj.rate_hz = 1.0 / sc.dt;
    for (int g : group) {
      used[g] = true;
      e.models.push_back(sc.arms[g].model);
      e.arm_names.push_back(sc.arms[g].name);
      for (const JointSpec& j : sc.arms[g].model.joints) e.traj.joint_names.push_back(j.name);
    }
    for (size_t k = 0; k < N; ++k) {
      TrajectoryPoint p;
      p.t = times[k];
      for (int g : group)
        for (int j = 0; j < sc.arms[g].model.dof(); ++j) {
          p.q.push_back(q[k](off[g] + j));
          p.dq.push_back(dq[k](off[g] + j));
        }
      e.traj.points.push_back(std::move(p));
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

int runExport(const Options& o) {
  const auto& formats = trajectoryFormats();
  if (std::find(formats.begin(), formats.end(), o.export_format) == formats.end())
    throw Error("--export " + o.export_format + ": unknown format (valid: " + joinNames(formats) + ")");
  if (o.out.empty()) throw Error("--export needs --out FILE");
  if (std::filesystem::is_directory(o.out))
    throw Error("--out " + o.out + ": is a directory; --export writes one file");
  const SceneSource src = readSceneSource(o.scene);
  const LoadResult lr = buildScene(src, o);
  const Scene& sc = lr.scene;
  if (!o.quiet)
    for (const auto& w : lr.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());

  Simulation sim(sc);
  try {
    sim.run();
  } catch (const std::exception& e) {
    throw Error(o.scene + ": run failed at t = " + fmt(sim.t()) + " s: " + e.what());
  }
  std::vector<Export> ex = buildExports(sc, sim);
  std::vector<std::string> robots;
  for (const auto& e : ex) robots.push_back(e.traj.robot + " (arm " + joinNames(e.arm_names) + ")");
  const Export* pick = nullptr;
  if (!o.robot.empty()) {
    for (const auto& e : ex)
      if (e.traj.robot == o.robot ||
          std::find(e.arm_names.begin(), e.arm_names.end(), o.robot) != e.arm_names.end())
        pick = &e;
    if (!pick)
      throw Error("--robot " + o.robot + ": the scene drives no such robot (it drives " +
                  joinNames(robots) + ")");
  } else if (ex.size() > 1) {
    throw Error(o.scene + ": the scene drives " + std::to_string(ex.size()) + " robots (" +
                joinNames(robots) + "); choose one with --robot");
  } else {
    pick = &ex.front();
  }

  Trajectory traj = resample(pick->traj, o.rate);
  traj.scene = sc.name;
  const auto violations = checkLimits(traj, pick->models, 0.01);
  if (!violations.empty() && !o.force) {
    std::fprintf(stderr, "dualarm-lab: export refused, %s: the trajectory leaves %s's limits: %s\n"
                 "  (nothing written; --force writes it anyway)\n",
                 o.out.c_str(), traj.robot.c_str(), describeViolations(violations).c_str());
    return 1;
  }
  if (const auto parent = std::filesystem::path(o.out).parent_path(); !parent.empty())
    ensureDir(parent.string(), "--out");
  std::string report;
  exportTrajectory(traj, o.export_format, o.out, pick->models, o.force, report);
  // A forced export says so on stderr even with --quiet: the file is not safe as it is.
  if (!violations.empty()) std::fprintf(stderr, "warning: forced export over the limits: %s\n", report.c_str());
  if (!o.quiet)
    std::printf("%s: %s (%zu joints), %zu points at %g Hz over %s s -> %s%s\n", sc.name.c_str(),
                traj.robot.c_str(), traj.joint_names.size(), traj.points.size(), o.rate,
                fmt(traj.points.back().t).c_str(), o.out.c_str(),
                violations.empty() ? ", within the limits" : ", FORCED over the limits");
  return 0;
}

int runReplay(const Options& o) {
  if (o.robot.empty())
    throw Error("--replay needs --robot NAME (baxter, lwr4plus, jaco2 or a robot model file; known: " +
                joinNames(knownRobots()) + ")");
  const std::vector<RobotModel> models = modelsForRobot(o.robot);
  const Trajectory traj = loadTrajectory(o.replay);
  bool ok = true;
  std::vector<std::string> names;
  for (const auto& m : models)
    for (const auto& j : m.joints) names.push_back(j.name);
  std::printf("replay %s on %s: %zu points, %s s", o.replay.c_str(), o.robot.c_str(),
              traj.points.size(), fmt(traj.points.back().t - traj.points.front().t).c_str());
  if (traj.points.size() > 1)
    std::printf(", about %s Hz", fmt((traj.points.size() - 1) /
                                     (traj.points.back().t - traj.points.front().t), "%.4g").c_str());
  std::printf("%s\n", traj.robot.empty() || traj.robot == o.robot
                          ? ""
                          : (" (file says robot " + traj.robot + ")").c_str());
  if (names != traj.joint_names) {
    std::printf("FAIL joints: the file has %zu joints (%s), %s has %zu (%s)\n",
                traj.joint_names.size(), joinNames(traj.joint_names).c_str(), o.robot.c_str(),
                names.size(), joinNames(names).c_str());
    std::printf("result: FAILED\n");
    return 1;
  }

  const auto violations = checkLimits(traj, models, 0.01);
  std::printf("%s limits: %s\n", violations.empty() ? "PASS" : "FAIL",
              violations.empty() ? "0 violations (position; velocity within 1 % tolerance)"
                                 : describeViolations(violations).c_str());
  ok &= violations.empty();

  // Fastest joint relative to its bound, and whether the file's dq agrees with its q.
  std::vector<JointSpec> joints;
  for (const auto& m : models) joints.insert(joints.end(), m.joints.begin(), m.joints.end());
  const auto& P = traj.points;
  const bool hasDq = std::all_of(P.begin(), P.end(), [](const TrajectoryPoint& p) { return !p.dq.empty(); });
  double worst = 0, worstV = 0, mismatch = 0;
  size_t worstJ = 0, mismatchJ = 0;
  for (size_t k = 1; k < P.size(); ++k) {
    const double h = P[k].t - P[k - 1].t;
    for (size_t j = 0; j < joints.size(); ++j) {
      const double fd = (P[k].q[j] - P[k - 1].q[j]) / h;
      const double v = hasDq ? std::max(std::abs(P[k].dq[j]), std::abs(P[k - 1].dq[j])) : std::abs(fd);
      const double lim = joints[j].velocity;
      if (std::isfinite(lim) && lim > 0 && v / lim > worst) worst = v / lim, worstV = v, worstJ = j;
      if (hasDq && std::isfinite(lim) && lim > 0) {
        // q must advance by the velocity at the start, at the end (forward or backward
        // differences) or their mean (smooth motion); wrong units or columns match none.
        const double a = P[k - 1].dq[j], b = P[k].dq[j];
        const double d = std::min({std::abs(fd - a), std::abs(fd - b), std::abs(fd - 0.5 * (a + b))}) / lim;
        if (d > mismatch) mismatch = d, mismatchJ = j;
      }
    }
  }
  if (P.size() > 1 && !joints.empty())
    std::printf("velocity: max %s rad/s at %s = %s %% of its %s rad/s bound (%s)\n",
                fmt(worstV, "%.4g").c_str(), joints[worstJ].name.c_str(),
                fmt(100 * worst, "%.1f").c_str(), fmt(joints[worstJ].velocity, "%.4g").c_str(),
                hasDq ? "file velocities" : "finite differences");
  if (hasDq && P.size() > 1) {
    // A quarter of the bound: far above interpolation error, far below a wrong column.
    const bool good = mismatch <= 0.25;
    std::printf("%s consistency: dq against the q differences, worst %s %% of the bound at %s\n",
                good ? "PASS" : "FAIL", fmt(100 * mismatch, "%.2f").c_str(),
                joints[mismatchJ].name.c_str());
    ok &= good;
  }

  // End-effector poses along the trajectory (2.10 per arm; relative pose 4.1 for two arms).
  std::vector<ChainData> d(models.size());
  std::vector<double> length(models.size(), 0.0);
  std::vector<Vec3> prev(models.size());
  Pose rel0 = Pose::Identity();
  double driftP = 0, driftR = 0;
  for (size_t k = 0; k < P.size(); ++k) {
    size_t off = 0;
    for (size_t a = 0; a < models.size(); ++a) {
      forwardKinematics(models[a], Pose::Identity(), P[k].q.data() + off, d[a]);
      off += models[a].dof();
      const Vec3 p = d[a].ee.translation();
      if (k > 0) length[a] += (p - prev[a]).norm();
      prev[a] = p;
    }
    if (models.size() == 2) {
      const Pose rel = relativePose(d[0], d[1]);
      if (k == 0) rel0 = rel;
      driftP = std::max(driftP, (rel.translation() - rel0.translation()).norm());
      driftR = std::max(driftR, Eigen::AngleAxisd(rel0.linear().transpose() * rel.linear()).angle());
    }
  }
  std::string lens;
  for (size_t a = 0; a < models.size(); ++a)
    lens += (a ? ", " : "") + models[a].id + " " + fmt(length[a], "%.4f") + " m";
  std::printf("end-effector path: %s\n", lens.c_str());
  if (models.size() == 2) {
    const bool good = !o.max_drift || driftP <= *o.max_drift;
    std::printf("%s relative pose drift: %s mm, %s deg%s\n", o.max_drift ? (good ? "PASS" : "FAIL") : "INFO",
                fmt(1000 * driftP, "%.4g").c_str(), fmt(driftR * 180 / M_PI, "%.4g").c_str(),
                o.max_drift ? (" (max " + fmt(1000 * *o.max_drift, "%.4g") + " mm)").c_str() : "");
    ok &= good;
  }
  std::printf("result: %s\n", ok ? "passed" : "FAILED");
  return ok ? 0 : 1;
}

}  // namespace dal::cli
