#include "core/model/scene.h"

#include "core/model/message_text.h"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace dal {

namespace {

using text::idx;
using text::num;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw Error(path + problem);
}

void requireFinite(double v, const std::string& path) {
  if (!std::isfinite(v)) fail(path, " must be a finite number, got " + num(v));
}
void requirePositive(double v, const std::string& path) {
  requireFinite(v, path);
  if (!(v > 0)) fail(path, " must be > 0, got " + num(v));
}
void requireNonNegative(double v, const std::string& path) {
  requireFinite(v, path);
  if (!(v >= 0)) fail(path, " must be >= 0, got " + num(v));
}
void requireFinite(const Vec3& v, const std::string& path) {
  if (!v.allFinite()) fail(path, " must contain finite numbers");
}

// Planar scenes live in the xy-plane (Box2D world, 3-row tasks): a point off it cannot be
// drawn or simulated and would not survive a save as [x, y].
void requirePlanarPoint(const Vec3& v, Space space, const std::string& path) {
  requireFinite(v, path);
  if (space == Space::Planar && v.z() != 0)
    fail(path, ": z = " + num(v.z()) + " in a planar scene (must be 0)");
}

// An inline planar chain: only link lengths and widths can be written in the file.
void validatePlanarLinks(const ArmSpec& a, const std::string& w) {
  const RobotModel& m = a.model;
  if (m.dh.empty()) fail(w + ".links", ": the arm has no links");
  if (m.link_width.size() != m.dh.size())
    fail(w + ".links", ": " + std::to_string(m.link_width.size()) + " widths for " +
                           std::to_string(m.dh.size()) + " links");
  for (size_t i = 0; i < m.dh.size(); ++i) {
    const std::string l = idx(w + ".links", i);
    requirePositive(m.dh[i].a, l + ".length");
    requirePositive(m.link_width[i], l + ".width");
    const DHRow& r = m.dh[i];
    if (r.alpha != 0 || r.d != 0 || r.theta_offset != 0 || r.sign != 1)
      fail(l, ": an inline planar link has only a length (alpha, d, offset must be 0, sign 1)");
  }
  if (!m.planar) fail(w, ": robot \"planar\" but the model is not planar");
  if (!m.mount.matrix().isIdentity(0) || !m.tool.matrix().isIdentity(0))
    fail(w, ": an inline planar arm has no mount or tool transform");
  if (m.hardware) fail(w, ": an inline planar arm has no hardware map (use a robot file)");
}

void validateArm(const ArmSpec& a, size_t i, Space space) {
  const std::string w = idx("arms", i);
  if (a.name.empty()) fail(w + ".name", " must not be empty");
  if (a.robot.empty()) fail(w + ".robot", " must not be empty");
  const RobotModel& m = a.model;
  const bool inline_planar = a.robot == "planar";
  if (inline_planar) {
    validatePlanarLinks(a, w);
    if (!a.joint_overrides.empty())
      fail(w + ".joints", ": a planar arm keeps its limits in the model, not as overrides");
  } else if (a.joint_overrides.size() > m.joints.size()) {
    fail(w + ".joints", " has " + std::to_string(a.joint_overrides.size()) +
                            " entries, the robot has " + std::to_string(m.joints.size()) +
                            " joints");
  }
  if (m.space() != space)
    fail(w + ".robot", ": a " + std::string(m.planar ? "planar" : "spatial") + " arm in a " +
                           (space == Space::Planar ? "planar" : "spatial") +
                           " scene (all arms must be of one kind)");
  // Joint limits first, with the scene's path; then the model's own checks.
  for (size_t k = 0; k < m.joints.size(); ++k) {
    const JointSpec& j = m.joints[k];
    const std::string p = idx(w + ".joints", k);
    if (std::isnan(j.lower) || std::isnan(j.upper) || std::isnan(j.velocity))
      fail(p, ": limit is NaN");
    if (!j.continuous && j.lower > j.upper)
      fail(p, ": lower " + num(j.lower) + " > upper " + num(j.upper));
    if (!(j.velocity > 0)) fail(p + ".velocity", " must be > 0, got " + num(j.velocity));
  }
  validate(m, w);
  if (!a.base.matrix().allFinite()) fail(w + ".base", " must contain finite numbers");
  if (space == Space::Planar) {
    const Mat3 R = a.base.linear();
    if (a.base.translation().z() != 0 || std::abs(R(2, 2) - 1) > 1e-12)
      fail(w + ".base", ": a planar arm's base must be a rotation about z at z = 0");
  }
  if (a.q0.size() != static_cast<size_t>(m.dof()))
    fail(w + ".q0", " has " + std::to_string(a.q0.size()) + " values, the arm has " +
                        std::to_string(m.dof()) + " joints");
  for (size_t k = 0; k < a.q0.size(); ++k) {
    const std::string p = idx(w + ".q0", k);
    requireFinite(a.q0[k], p);
    const JointSpec& j = m.joints[k];
    if (!j.continuous && (a.q0[k] < j.lower || a.q0[k] > j.upper))
      fail(p, " = " + num(a.q0[k]) + " is outside [" + num(j.lower) + ", " + num(j.upper) + "]");
  }
}

void validateArmList(const std::vector<int>& arms, size_t n_arms, const std::string& w) {
  std::set<int> seen;
  for (size_t i = 0; i < arms.size(); ++i) {
    const std::string p = idx(w, i);
    if (arms[i] < 0 || static_cast<size_t>(arms[i]) >= n_arms)
      fail(p, " = " + std::to_string(arms[i]) + " is not an arm (the scene has " +
                  std::to_string(n_arms) + ")");
    if (!seen.insert(arms[i]).second) fail(p, ": arm " + std::to_string(arms[i]) + " listed twice");
  }
}

void validatePath(const Path& p, Space space, const std::string& w) {
  requireNonNegative(p.start_time, w + ".start_time");
  switch (p.kind) {
    case Path::Kind::Hold:
      requirePlanarPoint(p.to, space, w + ".to");
      break;
    case Path::Kind::Line:
      requirePlanarPoint(p.from, space, w + ".from");
      requirePlanarPoint(p.to, space, w + ".to");
      requirePositive(p.speed, w + ".speed");  // at speed 0 the target never leaves `from`
      break;
    case Path::Kind::Circle:
      requirePlanarPoint(p.center, space, w + ".center");
      requirePositive(p.radius, w + ".radius");
      requirePositive(p.period, w + ".period");
      requireFinite(p.phase, w + ".phase");
      requireFinite(p.normal, w + ".normal");
      if (!(p.normal.norm() > 1e-12)) fail(w + ".normal", " must not be the zero vector");
      if (space == Space::Planar && (p.normal.x() != 0 || p.normal.y() != 0))
        fail(w + ".normal", " must be [0, 0, +-1] in a planar scene");
      break;
    case Path::Kind::Waypoints:
      if (p.points.empty()) fail(w + ".points", " must have at least one point");
      if (p.times.size() != p.points.size())
        fail(w + ".times", " has " + std::to_string(p.times.size()) + " values for " +
                               std::to_string(p.points.size()) + " points");
      for (size_t i = 0; i < p.points.size(); ++i)
        requirePlanarPoint(p.points[i], space, idx(w + ".points", i));
      for (size_t i = 0; i < p.times.size(); ++i) {
        requireNonNegative(p.times[i], idx(w + ".times", i));
        if (i > 0 && !(p.times[i] > p.times[i - 1]))
          fail(idx(w + ".times", i), " = " + num(p.times[i]) +
                                         ": times must be strictly increasing (previous " +
                                         num(p.times[i - 1]) + ")");
      }
      break;
  }
}

/// `w`.arm and `w`.joint name a joint of the scene (a critical joint's, a fault's).
void requireArmJoint(int arm, int joint, const Scene& s, const std::string& w) {
  if (arm < 0 || static_cast<size_t>(arm) >= s.arms.size())
    fail(w + ".arm", " = " + std::to_string(arm) + " is not an arm (the scene has " +
                         std::to_string(s.arms.size()) + ")");
  const int dof = s.arms[arm].model.dof();
  if (joint < 0 || joint >= dof)
    fail(w + ".joint", " = " + std::to_string(joint) + " is out of range (arm " + std::to_string(arm) +
                           " has joints 0.." + std::to_string(dof - 1) + ")");
}

void validateCriticalJoint(const CriticalJoint& c, const Scene& s, const std::string& w) {
  requireArmJoint(c.arm, c.joint, s, w);
  requireFinite(c.limit_lower, w + ".limit[0]");
  requireFinite(c.limit_upper, w + ".limit[1]");
  requireFinite(c.threshold_lower, w + ".threshold[0]");
  requireFinite(c.threshold_upper, w + ".threshold[1]");
  if (!(c.limit_lower < c.limit_upper))
    fail(w + ".limit", ": lower " + num(c.limit_lower) + " must be < upper " +
                           num(c.limit_upper));
  // q_T lies between the limits: the activation (5.11) needs beta > 0 on each side.
  const std::string interval = "[" + num(c.limit_lower) + ", " + num(c.limit_upper) + "]";
  if (!(c.threshold_lower > c.limit_lower && c.threshold_lower < c.limit_upper))
    fail(w + ".threshold[0]", " = " + num(c.threshold_lower) +
                                  " is not inside the limit interval " + interval);
  if (!(c.threshold_upper > c.limit_lower && c.threshold_upper < c.limit_upper))
    fail(w + ".threshold[1]", " = " + num(c.threshold_upper) +
                                  " is not inside the limit interval " + interval);
  if (!(c.threshold_lower <= c.threshold_upper))
    fail(w + ".threshold", ": lower " + num(c.threshold_lower) + " > upper " +
                               num(c.threshold_upper));
  requirePositive(c.h, w + ".h");
  requireFinite(c.k, w + ".k");
}

void validateTask(const TaskSpec& t, const Scene& s, size_t i) {
  const std::string w = idx("tasks", i);
  const Space space = s.space();
  if (t.priority < 1) fail(w + ".priority", " must be >= 1, got " + std::to_string(t.priority));
  requireNonNegative(t.gain, w + ".gain");
  switch (t.type) {
    case TaskType::Relative:
      if (!s.dualArm()) fail(w + ".type", ": a relative task needs two arms");
      if (!t.relative_from_initial) {
        const size_t rows = static_cast<size_t>(poseRows(space));
        if (t.relative_target.size() != rows)
          fail(w + ".target", " has " + std::to_string(t.relative_target.size()) +
                                  " values, a " + (space == Space::Planar ? "planar" : "spatial") +
                                  " relative pose has " + std::to_string(rows));
        for (size_t k = 0; k < rows; ++k) requireFinite(t.relative_target[k], idx(w + ".target", k));
      }
      break;
    case TaskType::Absolute:
      validatePath(t.path, space, w + ".path");
      break;
    case TaskType::Obstacle:
      requirePositive(t.threshold, w + ".threshold");
      validateArmList(t.arms, s.arms.size(), w + ".arms");
      break;
    case TaskType::JointLimits: {
      std::set<std::pair<int, int>> seen;
      for (size_t k = 0; k < t.joints.size(); ++k) {
        const std::string p = idx(w + ".joints", k);
        validateCriticalJoint(t.joints[k], s, p);
        if (!seen.insert({t.joints[k].arm, t.joints[k].joint}).second)
          fail(p, ": arm " + std::to_string(t.joints[k].arm) + " joint " +
                      std::to_string(t.joints[k].joint) + " is listed twice");
      }
      break;
    }
    case TaskType::Manipulability:
    case TaskType::MidRange:
      validateArmList(t.arms, s.arms.size(), w + ".arms");
      break;
    case TaskType::Orientation: {
      const size_t rows = static_cast<size_t>(orientationRows(space));
      if (!t.orientation_target.empty() && t.orientation_target.size() != rows)
        fail(w + ".target", " has " + std::to_string(t.orientation_target.size()) +
                                " values, a " + (space == Space::Planar ? "planar" : "spatial") +
                                " orientation has " + std::to_string(rows));
      for (size_t k = 0; k < t.orientation_target.size(); ++k)
        requireFinite(t.orientation_target[k], idx(w + ".target", k));
      break;
    }
    case TaskType::FaultTolerance:
      validateArmList(t.arms, s.arms.size(), w + ".arms");
      // One configuration per arm, each either empty (use the initial one) or full length.
      if (!t.q_opt.empty()) {
        if (t.q_opt.size() != s.arms.size())
          fail(w + ".q_opt", " has " + std::to_string(t.q_opt.size()) + " entries, one per arm (" +
                                 std::to_string(s.arms.size()) + ") is needed");
        for (size_t a = 0; a < t.q_opt.size(); ++a) {
          const size_t dof = static_cast<size_t>(s.arms[a].model.dof());
          const std::string p = idx(w + ".q_opt", a);
          if (!t.q_opt[a].empty() && t.q_opt[a].size() != dof)
            fail(p, " has " + std::to_string(t.q_opt[a].size()) + " values, arm " +
                        std::to_string(a) + " has " + std::to_string(dof) + " joints");
          for (size_t k = 0; k < t.q_opt[a].size(); ++k) requireFinite(t.q_opt[a][k], idx(p, k));
        }
      }
      break;
  }
}

void validateExpectations(const std::vector<Expectation>& ex, const std::string& at) {
  std::set<std::string> metrics;
  for (size_t i = 0; i < ex.size(); ++i) {
    const Expectation& e = ex[i];
    const std::string w = at + "." + e.metric;
    if (e.metric.empty()) fail(idx(at, i), ": metric name is empty");
    // Summary keys are identifiers; a '.' or '[' would make the path above ambiguous.
    for (char ch : e.metric)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'))
        fail(w, ": metric names use letters, digits and _ only");
    if (!metrics.insert(e.metric).second) fail(w, ": metric listed twice");
    if (!e.min && !e.max) fail(w, ": needs \"min\", \"max\" or both");
    if (e.min) requireFinite(*e.min, w + ".min");
    if (e.max) requireFinite(*e.max, w + ".max");
    if (e.min && e.max && *e.min > *e.max)
      fail(w, ": min " + num(*e.min) + " > max " + num(*e.max));
  }
}

}  // namespace

void applyJointOverrides(RobotModel& m, const std::vector<JointOverride>& overrides) {
  for (size_t i = 0; i < overrides.size() && i < m.joints.size(); ++i) {
    const JointOverride& o = overrides[i];
    JointSpec& j = m.joints[i];
    if (o.lower) j.lower = *o.lower;
    if (o.upper) j.upper = *o.upper;
    if (o.lower || o.upper) j.continuous = false;
    if (o.velocity) j.velocity = *o.velocity;
  }
}

void validate(const Scene& s) {
  if (s.name.empty()) fail("name", " must not be empty");
  if (s.arms.empty() || s.arms.size() > 2)
    fail("arms", " must have one or two arms, got " + std::to_string(s.arms.size()));
  const Space space = s.arms[0].model.space();
  std::set<std::string> names;
  for (size_t i = 0; i < s.arms.size(); ++i) {
    validateArm(s.arms[i], i, space);
    if (!names.insert(s.arms[i].name).second)
      fail(idx("arms", i) + ".name", ": \"" + s.arms[i].name + "\" is used by another arm");
  }
  if (s.master < 0 || static_cast<size_t>(s.master) >= s.arms.size())
    fail("master", " = " + std::to_string(s.master) + " is not an arm (must be 0" +
                       (s.arms.size() == 2 ? " or 1)" : ", the scene has one arm)"));

  if (s.object) {
    if (s.object->shape == Shape::Circle) {
      requirePositive(s.object->radius, "object.radius");
    } else {
      requirePositive(s.object->width, "object.width");
      requirePositive(s.object->height, "object.height");
    }
  }

  constexpr size_t kMaxObstacles = 64;
  if (s.obstacles.size() > kMaxObstacles)
    fail("obstacles", " has " + std::to_string(s.obstacles.size()) + " entries, at most " +
                          std::to_string(kMaxObstacles) + " are allowed");
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string w = idx("obstacles", i);
    requirePlanarPoint(o.center, space, w + ".center");
    if (o.shape == Shape::Circle) {
      requirePositive(o.radius, w + ".radius");
    } else {
      requirePositive(o.width, w + ".width");
      requirePositive(o.height, w + ".height");
      requireFinite(o.angle, w + ".angle");
    }
    requirePositive(o.density, w + ".density");
  }

  for (size_t i = 0; i < s.tasks.size(); ++i) validateTask(s.tasks[i], s, i);

  const ControllerSpec& c = s.controller;
  requireNonNegative(c.damping, "controller.damping");
  requirePositive(c.rank_tolerance, "controller.rank_tolerance");
  requireNonNegative(c.filter_threshold, "controller.filter_threshold");
  requirePositive(c.filter_damping, "controller.filter_damping");

  for (size_t i = 0; i < s.faults.size(); ++i) {
    const FaultSpec& f = s.faults[i];
    const std::string w = idx("faults", i);
    requireNonNegative(f.time, w + ".time");
    requireArmJoint(f.arm, f.joint, s, w);
    requireFinite(f.reduction, w + ".reduction");
    if (f.reduction < 0 || f.reduction > 1)
      fail(w + ".reduction", " must be in [0, 1], got " + num(f.reduction));
  }

  requirePositive(s.dt, "sim.dt");
  requirePositive(s.duration, "sim.duration");
  if (s.dt > s.duration)
    fail("sim.dt", " = " + num(s.dt) + " is longer than sim.duration = " + num(s.duration));
  constexpr double kMaxSteps = 1e7;  // a run this long is a typo, not an experiment
  if (s.duration / s.dt > kMaxSteps)
    fail("sim", ": duration / dt = " + num(s.duration / s.dt) + " steps, at most " +
                    num(kMaxSteps) + " are allowed");

  validateExpectations(s.expectations, "expectations");
  std::set<std::string> labels;
  for (size_t i = 0; i < s.comparisons.size(); ++i) {
    const Comparison& c = s.comparisons[i];
    const std::string w = idx("comparisons", i);
    if (c.label.empty()) fail(w + ".label", " must not be empty");
    if (!labels.insert(c.label).second) fail(w + ".label", ": \"" + c.label + "\" is used twice");
    if (c.set.empty()) fail(w + ".set", ": a comparison needs at least one PATH=VALUE");
    if (c.expectations) validateExpectations(*c.expectations, w + ".expectations");
  }
  labels.clear();
  for (size_t i = 0; i < s.sweeps.size(); ++i) {
    const SweepSuggestion& k = s.sweeps[i];
    const std::string w = idx("sweeps", i);
    if (k.label.empty()) fail(w + ".label", " must not be empty");
    if (!labels.insert(k.label).second) fail(w + ".label", ": \"" + k.label + "\" is used twice");
    if (k.axes.empty() || k.axes.size() > 3) fail(w + ".vary", ": a sweep varies one to three values");
    if (k.metric.empty()) fail(w + ".metric", " must not be empty");
    size_t runs = 1;
    for (size_t a = 0; a < k.axes.size(); ++a) {
      if (k.axes[a].values.empty()) fail(idx(w + ".vary", a), ": no values");
      runs *= k.axes[a].values.size();
    }
    if (runs > kMaxSweepRuns) fail(w + ".vary", ": " + num(double(runs)) + " runs, at most " + num(kMaxSweepRuns) + " are allowed");
  }
}

}  // namespace dal
