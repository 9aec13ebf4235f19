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
#include "core/model/message_text.h"
#include "core/io/robot_io.h"
#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"
#include "core/export/robot_export.h"

namespace dal::cli {

namespace {

std::string fmt(double v, const char* f = "%.6g") { return text::printed(v, f); }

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
  SceneSource src = readSceneSource(o.scene);
  if (o.skip_unreadable_visuals) skipUnreadableVisuals(src.json);
  // The run as every headless run makes it (core/io/scene_run), from the edited source.
  SceneRun run;
  run.source = o.scene;
  run.sets = setOverrides(o);
  run.loaded = buildScene(src, o);
  Progress progress(!o.quiet, 0);
  runBuilt(run, listen(o, progress));
  progress.done();
  const Scene& sc = run.loaded.scene;
  const std::vector<RobotExport> ex = robotExports(*run.sim);
  const RobotExport* pick = nullptr;
  try {
    pick = &pickRobotExport(ex, o.robot);
  } catch (const Error& e) {
    // Core names the choice "robot X: ..." or "...; choose one": add the option's words.
    throw Error(o.robot.empty() ? o.scene + ": " + e.what() + " with --robot" : "--" + std::string(e.what()));
  }
  PreparedExport px = prepareExport(*pick, o.rate, sc.name, sceneTaskLimits(sc));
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
                violations.empty() ? ", within the robot's limits" : ", FORCED over the robot's limits");
  // The scene's own (tighter) task limits: a student reading "within the robot's limits"
  // beside a lesson saying a joint crosses its limit needs both, each named.
  if (!o.quiet) std::fputs(describeTaskLimits(px.task_limits).c_str(), stdout);
  return 0;
}

int runReplay(const Options& o) {
  if (o.robot.empty())
    throw Error("--replay needs --robot NAME (baxter, lwr4plus, jaco2 or a robot model file; known: " +
                joinNames(knownRobots()) + ")");
  ReplayRobot robot;
  try {
    robot = replayRobot(o.robot, {.skip_unreadable_visuals = o.skip_unreadable_visuals});
  } catch (const UnreadableVisualError& e) {
    throw Error(std::string(e.what()) + " (--skip-unreadable-visuals goes on without it)");
  }
  const Trajectory traj = loadTrajectory(o.replay);
  robot.pick(traj);
  const std::vector<RobotModel>& models = robot.models;
  const ReplayCheck c = checkReplay(traj, models);
  const double max_drift = o.max_drift.value_or(0);
  std::fputs(replayReport(o.replay, o.robot, traj, models, c, max_drift, robot.notes).c_str(), stdout);
  // With a scene (--headless SCENE --replay FILE), its joint-limit task's limits too.
  if (!o.scene.empty() && c.joints_match) {
    SceneSource src = readSceneSource(o.scene);
    if (o.skip_unreadable_visuals) skipUnreadableVisuals(src.json);
    const LoadResult lr = buildScene(src, o);
    std::fputs(describeTaskLimits(checkTaskLimits(traj, sceneTaskLimits(lr.scene))).c_str(), stdout);
  }
  return (max_drift > 0 ? c.passes(max_drift) : c.ok()) ? 0 : 1;
}

}  // namespace dal::cli
