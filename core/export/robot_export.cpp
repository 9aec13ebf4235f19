#include "core/export/robot_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/export/trajectory_export.h"
#include "core/io/hardware.h"
#include "core/io/robot_io.h"
#include "core/io/urdf_io.h"
#include "core/kinematics/chain.h"
#include "core/kinematics/relative.h"
#include "core/model/message_text.h"

namespace dal {

namespace {

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

/// "baxter_left" -> "baxter" with side "left"; ids without a side come back whole.
std::string sideStem(const std::string& id, std::string& side) {
  for (const char* s : {"_left", "_right"})
    if (id.size() > std::strlen(s) && id.ends_with(s)) {
      side = s + 1;
      return id.substr(0, id.size() - std::strlen(s));
    }
  side.clear();
  return id;
}

std::string fmt(double v, const char* f = "%.6g") { return text::printed(v, f); }

std::vector<std::string> jointNames(const std::vector<RobotModel>& models) {
  std::vector<std::string> names;
  for (const auto& m : models)
    for (const auto& j : m.joints) names.push_back(j.name);
  return names;
}

}  // namespace

std::vector<RobotModel> modelsForRobot(const std::string& name, const UrdfOptions& urdf) {
  if (name == "baxter") return {loadRobotModel("baxter_left"), loadRobotModel("baxter_right")};
  if (isUrdfPath(name)) return importUrdfArms(name, urdf);  // a multi-arm URDF: every arm
  return {loadRobotModel(name)};
}

ReplayRobot replayRobot(const std::string& name, const UrdfOptions& urdf) {
  ReplayRobot r;
  r.urdf = isUrdfPath(name);
  if (!r.urdf) {
    r.arms = modelsForRobot(name, urdf);
    return r;
  }
  r.arms = importUrdfArms(name, urdf, &r.report);
  const UrdfSummary sum = summarizeUrdf(name);
  r.base = sum.default_base;
  // importUrdfArms follows arm_tips; a single-arm URDF's one tip is its default.
  r.tips = sum.arm_tips.size() == r.arms.size() ? sum.arm_tips : std::vector<std::string>{sum.default_tip};
  r.leaves = sum.arm_leaves.size() == r.arms.size() ? sum.arm_leaves : std::vector<std::vector<std::string>>(r.arms.size());
  return r;
}

void ReplayRobot::pick(const Trajectory& traj) {
  models.clear();
  notes.clear();
  if (!urdf) {
    models = arms;
    return;
  }
  auto column = [&](const std::string& joint) {
    const auto it = std::find(traj.joint_names.begin(), traj.joint_names.end(), joint);
    return it == traj.joint_names.end() ? -1 : static_cast<int>(it - traj.joint_names.begin());
  };
  std::vector<std::pair<int, size_t>> picked;  // first column, arm
  for (size_t a = 0; a < arms.size(); ++a)
    if (std::all_of(arms[a].joints.begin(), arms[a].joints.end(), [&](const JointSpec& j) { return column(j.name) >= 0; }))
      picked.push_back({column(arms[a].joints.front().name), a});
  if (picked.empty())
    for (size_t a = 0; a < arms.size(); ++a) picked.push_back({static_cast<int>(a), a});
  std::sort(picked.begin(), picked.end());
  std::vector<bool> used(arms.size(), false);
  for (const auto& [col, a] : picked) {
    used[a] = true;
    models.push_back(arms[a]);
    std::vector<std::string> names;
    for (const JointSpec& j : arms[a].joints) names.push_back(j.name);
    std::string line = "chain used: " + base + " -> " + tips[a] + " (" + joinNames(names) + ")";
    std::vector<std::string> others;
    for (const std::string& l : leaves[a])
      if (l != tips[a]) others.push_back(l);
    if (!others.empty()) line += "; the arm's other leaves, same joints: " + joinNames(others);
    notes.push_back(line);
  }
  for (size_t a = 0; a < arms.size(); ++a)
    if (!used[a]) notes.push_back("arm not in the file, left alone: " + base + " -> " + tips[a]);
  if (!report.off_chain.empty()) notes.push_back("joints on no arm, left alone: " + joinNames(report.off_chain));
  for (const std::string& v : report.skipped_visuals) notes.push_back("visual left out: " + v);
}

std::string RobotExport::label() const { return traj.robot + " (arm " + joinNames(arm_names) + ")"; }

std::vector<RobotExport> robotExports(const Simulation& sim) {
  const Scene& sc = sim.scene();
  const auto& S = sim.samples();
  if (S.empty()) throw Error("the run recorded no samples: run the scene first");
  if (S.front().t > 0.5 * sc.dt)
    throw Error("the run's record starts at t = " + std::to_string(S.front().t) +
                " s (older samples were dropped); an export needs the whole run from t = 0");
  const int na = static_cast<int>(sc.arms.size());
  const int off[2] = {0, sc.arms[0].model.dof()};
  std::vector<double> times;
  std::vector<VecN> q;
  for (const Sample& s : S) {
    times.push_back(s.t);
    q.push_back(s.q);
  }
  // After run() the last sample is the state at T; a simulation stopped between steps has
  // integrated one step past its last sample.
  if (sim.t() > times.back() + 0.5 * sc.dt) {
    times.push_back(sim.t());
    q.push_back(sim.q());
  }
  const size_t N = times.size();
  std::vector<VecN> dq(N);
  for (size_t k = 0; k + 1 < N; ++k) dq[k] = (q[k + 1] - q[k]) / (times[k + 1] - times[k]);
  dq[N - 1] = N > 1 ? dq[N - 2] : VecN::Zero(q[0].size());

  auto armRows = [&](int a, const std::vector<VecN>& src) {
    std::vector<std::vector<double>> rows(N);
    for (size_t k = 0; k < N; ++k)
      rows[k].assign(src[k].data() + off[a], src[k].data() + off[a] + sc.arms[a].model.dof());
    return rows;
  };

  std::vector<RobotExport> out;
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
    std::vector<std::vector<size_t>> arms_of;
    std::vector<Trajectory> trajs = hardwareTrajectories(times, planar, sc.name, &arms_of);
    for (size_t k = 0; k < trajs.size(); ++k) {
      Trajectory& t = trajs[k];
      RobotExport e;
      const HardwareMap& h0 = *planar[arms_of[k].front()].model.hardware;
      if (isUrdfPath(h0.robot)) {
        for (size_t p : arms_of[k]) e.models.push_back(hardwareRobotModel(*planar[p].model.hardware));
      } else {
        e.models = modelsForRobot(t.robot);
        if (jointNames(e.models) != t.joint_names) e.models = {loadRobotModel(t.robot)};
      }
      for (size_t p : arms_of[k]) e.arm_names.push_back(sc.arms[planar_arms[p]].name);
      e.traj = std::move(t);
      out.push_back(std::move(e));
    }
  }
  // Robot-file arms: their own joints; X_left + X_right make one robot X (Baxter), and so
  // do two chains of one multi-arm URDF (tips in name order: left_* before right_*).
  std::vector<bool> used(na, false);
  auto urdfArmOf = [&](int x) { return isUrdfPath(sc.arms[x].robot) && !sc.arms[x].urdf_tip.empty(); };
  for (int a : spatial_arms) {
    if (used[a]) continue;
    std::vector<int> group = {a};
    std::string side_a, side_b;
    const std::string stem = sideStem(sc.arms[a].model.id, side_a);
    for (int b : spatial_arms) {
      if (b == a || used[b]) continue;
      const bool sides = !side_a.empty() && sideStem(sc.arms[b].model.id, side_b) == stem && side_b != side_a;
      const bool chains = urdfArmOf(a) && urdfArmOf(b) && sc.arms[b].robot == sc.arms[a].robot &&
                          sc.arms[b].urdf_tip != sc.arms[a].urdf_tip;
      if (sides || chains) group.push_back(b);
    }
    std::sort(group.begin(), group.end(), [&](int x, int y) {
      if (urdfArmOf(x) && urdfArmOf(y)) return sc.arms[x].urdf_tip < sc.arms[y].urdf_tip;
      std::string sx, sy;
      sideStem(sc.arms[x].model.id, sx);
      sideStem(sc.arms[y].model.id, sy);
      return sx < sy;  // left before right
    });
    RobotExport e;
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

const RobotExport& pickRobotExport(const std::vector<RobotExport>& ex, const std::string& name) {
  std::vector<std::string> robots;
  for (const auto& e : ex) robots.push_back(e.label());
  if (ex.empty()) throw Error("the scene drives no robot");
  if (name.empty()) {
    if (ex.size() > 1)
      throw Error("the scene drives " + std::to_string(ex.size()) + " robots (" + joinNames(robots) +
                  "); choose one");
    return ex.front();
  }
  for (const auto& e : ex)
    if (e.traj.robot == name || std::find(e.arm_names.begin(), e.arm_names.end(), name) != e.arm_names.end())
      return e;
  throw Error("robot " + name + ": the scene drives no such robot (it drives " + joinNames(robots) + ")");
}

PreparedExport prepareExport(const RobotExport& e, double rate_hz, const std::string& scene,
                             const std::vector<TaskLimit>& task_limits) {
  PreparedExport p;
  p.traj = resample(e.traj, rate_hz);
  p.traj.scene = scene;
  p.models = e.models;
  p.violations = checkLimits(p.traj, p.models, 0.01);
  p.task_limits = checkTaskLimits(p.traj, task_limits);
  p.ranges = jointRanges(p.traj, p.models);
  return p;
}

std::vector<JointRange> jointRanges(const Trajectory& tr, const std::vector<RobotModel>& models) {
  checkLimits(tr, models, 0);  // the same structural and joint-name checks, same errors
  std::vector<JointRange> out;
  for (const RobotModel& m : models)
    for (const JointSpec& j : m.joints) {
      JointRange r;
      r.joint = j.name;
      r.model = m.id;
      r.source = m.source;
      r.continuous = j.continuous;
      r.lower = j.lower;
      r.upper = j.upper;
      r.velocity = j.velocity;
      r.min = std::numeric_limits<double>::infinity();
      r.max = -r.min;
      out.push_back(r);
    }
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const TrajectoryPoint& p = tr.points[k];
    for (size_t i = 0; i < out.size(); ++i) {
      out[i].min = std::min(out[i].min, p.q[i]);
      out[i].max = std::max(out[i].max, p.q[i]);
      const double v = !p.dq.empty() ? p.dq[i]
                       : k > 0       ? (p.q[i] - tr.points[k - 1].q[i]) / (p.t - tr.points[k - 1].t)
                                     : 0.0;
      out[i].max_speed = std::max(out[i].max_speed, std::abs(v));
    }
  }
  for (JointRange& r : out)
    r.margin = r.continuous ? std::numeric_limits<double>::infinity() : std::min(r.min - r.lower, r.upper - r.max);
  return out;
}

std::vector<TaskLimit> sceneTaskLimits(const Scene& sc) {
  std::vector<TaskLimit> out;
  const TaskSpec* jl = sc.findTask(TaskType::JointLimits);
  if (!jl) return out;
  for (const CriticalJoint& c : jl->joints) {
    if (c.arm < 0 || c.arm >= static_cast<int>(sc.arms.size())) continue;
    const RobotModel& m = sc.arms[c.arm].model;
    if (c.joint < 0 || c.joint >= m.dof()) continue;
    TaskLimit t;
    t.scene_joint = sc.arms[c.arm].name + std::to_string(c.joint + 1);
    t.lower = c.limit_lower;
    t.upper = c.limit_upper;
    t.joint = m.joints[c.joint].name;
    if (m.hardware) {
      // The robot's joint is sign * q + offset of the planar one (hardware.h).
      const HardwareMap& h = *m.hardware;
      const RobotModel full = loadRobotModel(h.robot);
      const int k = h.joint_map[c.joint];
      if (k < 0 || k >= full.dof()) continue;
      t.joint = full.joints[k].name;
      const double a = h.sign[c.joint] * c.limit_lower + h.offset[c.joint];
      const double b = h.sign[c.joint] * c.limit_upper + h.offset[c.joint];
      t.lower = std::min(a, b);
      t.upper = std::max(a, b);
    }
    out.push_back(t);
  }
  return out;
}

std::vector<TaskLimitCrossing> checkTaskLimits(const Trajectory& traj, const std::vector<TaskLimit>& limits) {
  std::vector<TaskLimitCrossing> out;
  for (const TaskLimit& l : limits) {
    const auto it = std::find(traj.joint_names.begin(), traj.joint_names.end(), l.joint);
    if (it == traj.joint_names.end()) continue;
    const size_t j = static_cast<size_t>(it - traj.joint_names.begin());
    TaskLimitCrossing c;
    c.limit = l;
    for (const TrajectoryPoint& p : traj.points) {
      if (j >= p.q.size()) continue;
      const double q = p.q[j];
      const double ex = std::max(l.lower - q, q - l.upper);
      if (!(ex > 1e-9)) continue;
      if (c.points++ == 0) c.first_t = p.t;
      c.last_t = p.t;
      if (ex > c.worst_excess) {
        c.worst_excess = ex;
        c.worst_t = p.t;
        c.worst_value = q;
        c.upper = q > l.upper;
      }
    }
    out.push_back(c);
  }
  return out;
}

std::string describeTaskLimits(const std::vector<TaskLimitCrossing>& cs) {
  if (cs.empty()) return "";
  std::string out =
      "task limits (the scene's joint-limit task, tighter than the robot's; reported, not refused):\n";
  for (const TaskLimitCrossing& c : cs) {
    out += "INFO task limit " + c.limit.joint + " (scene " + c.limit.scene_joint + ") [" + fmt(c.limit.lower, "%.4g") +
           ", " + fmt(c.limit.upper, "%.4g") + "] rad: ";
    if (c.points == 0) {
      out += "kept\n";
      continue;
    }
    out += "crossed, " + std::string(c.upper ? "above the upper" : "below the lower") + " limit by up to " +
           fmt(c.worst_excess, "%.3g") + " rad (" + fmt(c.worst_value, "%.4g") + " at t = " + fmt(c.worst_t, "%.4g") +
           " s), past it from t = " + fmt(c.first_t, "%.4g") + " to " + fmt(c.last_t, "%.4g") + " s (" +
           std::to_string(c.points) + " points)\n";
  }
  return out;
}

std::vector<Pose> replayPoses(const TrajectoryPoint& p, const std::vector<RobotModel>& models) {
  std::vector<Pose> ee;
  ChainData d;
  size_t off = 0;
  for (const RobotModel& m : models) {
    if (off + m.dof() > p.q.size()) throw Error("trajectory point has fewer joints than the robot");
    forwardKinematics(m, Pose::Identity(), p.q.data() + off, d);  // the model carries its mount
    off += m.dof();
    ee.push_back(d.ee);
  }
  return ee;
}

ReplayCheck checkReplay(const Trajectory& traj, const std::vector<RobotModel>& models) {
  ReplayCheck c;
  c.model_joints = jointNames(models);
  const auto& P = traj.points;
  if (!P.empty()) c.duration = P.back().t - P.front().t;
  if (P.size() > 1 && c.duration > 0) c.rate_hz = (P.size() - 1) / c.duration;
  c.joints_match = c.model_joints == traj.joint_names;
  if (!c.joints_match) return c;
  c.violations = checkLimits(traj, models, 0.01);

  std::vector<JointSpec> joints;
  for (const auto& m : models) joints.insert(joints.end(), m.joints.begin(), m.joints.end());
  c.has_dq = !P.empty() && std::all_of(P.begin(), P.end(), [](const TrajectoryPoint& p) { return !p.dq.empty(); });
  for (size_t k = 1; k < P.size(); ++k) {
    const double h = P[k].t - P[k - 1].t;
    for (size_t j = 0; j < joints.size(); ++j) {
      const double fd = (P[k].q[j] - P[k - 1].q[j]) / h;
      const double v = c.has_dq ? std::max(std::abs(P[k].dq[j]), std::abs(P[k - 1].dq[j])) : std::abs(fd);
      const double lim = joints[j].velocity;
      if (!(std::isfinite(lim) && lim > 0)) continue;
      if (v / lim > c.worst_velocity_fraction) {
        c.worst_velocity_fraction = v / lim;
        c.worst_velocity = v;
        c.worst_velocity_joint = joints[j].name;
        c.worst_velocity_bound = lim;
      }
      if (c.has_dq) {
        // q must advance by the velocity at the start, at the end (forward or backward
        // differences) or their mean (smooth motion); wrong units or columns match none.
        const double a = P[k - 1].dq[j], b = P[k].dq[j];
        const double d = std::min({std::abs(fd - a), std::abs(fd - b), std::abs(fd - 0.5 * (a + b))}) / lim;
        if (d > c.dq_mismatch) c.dq_mismatch = d, c.dq_mismatch_joint = joints[j].name;
      }
    }
  }
  // A quarter of the bound: far above interpolation error, far below a wrong column.
  c.consistent = !c.has_dq || c.dq_mismatch <= 0.25;

  // End-effector path per arm (2.10) and the relative pose (4.1) of two arms.
  std::vector<ChainData> d(models.size());
  std::vector<Vec3> prev(models.size());
  c.path_length.assign(models.size(), 0.0);
  c.has_relative = models.size() == 2;
  Pose rel0 = Pose::Identity();
  for (size_t k = 0; k < P.size(); ++k) {
    size_t off = 0;
    for (size_t a = 0; a < models.size(); ++a) {
      forwardKinematics(models[a], Pose::Identity(), P[k].q.data() + off, d[a]);
      off += models[a].dof();
      const Vec3 p = d[a].ee.translation();
      if (k > 0) c.path_length[a] += (p - prev[a]).norm();
      prev[a] = p;
    }
    if (c.has_relative) {
      const Pose rel = relativePose(d[0], d[1]);
      if (k == 0) rel0 = rel;
      c.drift_position = std::max(c.drift_position, (rel.translation() - rel0.translation()).norm());
      c.drift_rotation =
          std::max(c.drift_rotation, Eigen::AngleAxisd(rel0.linear().transpose() * rel.linear()).angle());
    }
  }
  return c;
}

std::string replayReport(const std::string& file, const std::string& robot, const Trajectory& traj,
                         const std::vector<RobotModel>& models, const ReplayCheck& c, double max_drift,
                         const std::vector<std::string>& notes) {
  std::string out = "replay " + file + " on " + robot + ": " + std::to_string(traj.points.size()) + " points, " +
                    fmt(c.duration) + " s";
  if (c.rate_hz > 0) out += ", about " + fmt(c.rate_hz, "%.4g") + " Hz";
  if (!traj.robot.empty() && traj.robot != robot) out += " (file says robot " + traj.robot + ")";
  out += "\n";
  for (const std::string& n : notes) out += "INFO " + n + "\n";
  if (!c.joints_match)
    return out + "FAIL joints: the file has " + std::to_string(traj.joint_names.size()) + " joints (" +
           joinNames(traj.joint_names) + "), " + robot + " has " + std::to_string(c.model_joints.size()) + " (" +
           joinNames(c.model_joints) + ")\nresult: FAILED\n";
  out += c.violations.empty() ? "PASS limits: 0 violations (position; velocity within 1 % tolerance)\n"
                              : "FAIL limits: " + describeViolations(c.violations) + "\n";
  if (!c.worst_velocity_joint.empty())
    out += "velocity: max " + fmt(c.worst_velocity, "%.4g") + " rad/s at " + c.worst_velocity_joint + " = " +
           fmt(100 * c.worst_velocity_fraction, "%.1f") + " % of its " + fmt(c.worst_velocity_bound, "%.4g") +
           " rad/s bound (" + (c.has_dq ? "file velocities" : "finite differences") + ")\n";
  if (c.has_dq && traj.points.size() > 1)
    out += std::string(c.consistent ? "PASS" : "FAIL") + " consistency: dq against the q differences, worst " +
           fmt(100 * c.dq_mismatch, "%.2f") + " % of the bound at " + c.dq_mismatch_joint + "\n";
  std::string lens;
  for (size_t a = 0; a < models.size() && a < c.path_length.size(); ++a)
    lens += (a ? ", " : "") + models[a].id + " " + fmt(c.path_length[a], "%.4f") + " m";
  out += "end-effector path: " + lens + "\n";
  if (c.has_relative)
    out += std::string(max_drift > 0 ? (c.drift_position <= max_drift ? "PASS" : "FAIL") : "INFO") +
           " relative pose drift: " + fmt(1000 * c.drift_position, "%.4g") + " mm, " +
           fmt(c.drift_rotation * 180 / M_PI, "%.4g") + " deg" +
           (max_drift > 0 ? " (max " + fmt(1000 * max_drift, "%.4g") + " mm)" : "") + "\n";
  const bool ok = max_drift > 0 ? c.passes(max_drift) : c.ok();
  return out + "result: " + (ok ? "passed" : "FAILED") + "\n";
}

}  // namespace dal
