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
#include "core/io/robot_io.h"
#include "core/io/trajectory_io.h"
#include "core/sim/robot_export.h"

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
  const std::vector<RobotExport> ex = robotExports(sim);
  const RobotExport* pick = nullptr;
  try {
    pick = &pickRobotExport(ex, o.robot);
  } catch (const Error& e) {
    // Core names the choice "robot X: ..." or "...; choose one": add the option's words.
    throw Error(o.robot.empty() ? o.scene + ": " + e.what() + " with --robot" : "--" + std::string(e.what()));
  }
  PreparedExport px = prepareExport(*pick, o.rate, sc.name);
  const Trajectory& traj = px.traj;
  const auto& violations = px.violations;
  if (!violations.empty() && !o.force) {
    std::fprintf(stderr, "dualarm-lab: export refused, %s: the trajectory leaves %s's limits: %s\n"
                 "  (nothing written; --force writes it anyway)\n",
                 o.out.c_str(), traj.robot.c_str(), describeViolations(violations).c_str());
    return 1;
  }
  if (const auto parent = std::filesystem::path(o.out).parent_path(); !parent.empty())
    ensureDir(parent.string(), "--out");
  std::string report;
  exportTrajectory(traj, o.export_format, o.out, px.models, o.force, report);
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
  const ReplayCheck c = checkReplay(traj, models);
  std::printf("replay %s on %s: %zu points, %s s", o.replay.c_str(), o.robot.c_str(), traj.points.size(),
              fmt(c.duration).c_str());
  if (c.rate_hz > 0) std::printf(", about %s Hz", fmt(c.rate_hz, "%.4g").c_str());
  std::printf("%s\n", traj.robot.empty() || traj.robot == o.robot ? ""
                                                                  : (" (file says robot " + traj.robot + ")").c_str());
  if (!c.joints_match) {
    std::printf("FAIL joints: the file has %zu joints (%s), %s has %zu (%s)\n", traj.joint_names.size(),
                joinNames(traj.joint_names).c_str(), o.robot.c_str(), c.model_joints.size(),
                joinNames(c.model_joints).c_str());
    std::printf("result: FAILED\n");
    return 1;
  }
  std::printf("%s limits: %s\n", c.violations.empty() ? "PASS" : "FAIL",
              c.violations.empty() ? "0 violations (position; velocity within 1 % tolerance)"
                                   : describeViolations(c.violations).c_str());
  if (!c.worst_velocity_joint.empty())
    std::printf("velocity: max %s rad/s at %s = %s %% of its %s rad/s bound (%s)\n",
                fmt(c.worst_velocity, "%.4g").c_str(), c.worst_velocity_joint.c_str(),
                fmt(100 * c.worst_velocity_fraction, "%.1f").c_str(), fmt(c.worst_velocity_bound, "%.4g").c_str(),
                c.has_dq ? "file velocities" : "finite differences");
  if (c.has_dq && traj.points.size() > 1)
    std::printf("%s consistency: dq against the q differences, worst %s %% of the bound at %s\n",
                c.consistent ? "PASS" : "FAIL", fmt(100 * c.dq_mismatch, "%.2f").c_str(),
                c.dq_mismatch_joint.c_str());
  std::string lens;
  for (size_t a = 0; a < models.size(); ++a)
    lens += (a ? ", " : "") + models[a].id + " " + fmt(c.path_length[a], "%.4f") + " m";
  std::printf("end-effector path: %s\n", lens.c_str());
  bool ok = c.ok();
  if (c.has_relative) {
    const bool good = !o.max_drift || c.drift_position <= *o.max_drift;
    std::printf("%s relative pose drift: %s mm, %s deg%s\n", o.max_drift ? (good ? "PASS" : "FAIL") : "INFO",
                fmt(1000 * c.drift_position, "%.4g").c_str(), fmt(c.drift_rotation * 180 / M_PI, "%.4g").c_str(),
                o.max_drift ? (" (max " + fmt(1000 * *o.max_drift, "%.4g") + " mm)").c_str() : "");
    ok &= good;
  }
  std::printf("result: %s\n", ok ? "passed" : "FAILED");
  return ok ? 0 : 1;
}

}  // namespace dal::cli
