#include "core/io/scene_format.h"
// The scene writer: Scene -> pretty JSON in schema key order, and the atomic save.

#include <cmath>

#include "core/control/task_table.h"
#include "core/io/atomic_file.h"

namespace dal {
namespace scene_format {

ojson point(const Vec3& v, Space space) {
  if (space == Space::Planar && v.z() == 0) return ojson::array({v.x(), v.y()});
  return ojson::array({v.x(), v.y(), v.z()});
}
ojson vec3(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

ojson numbers(const std::vector<double>& v) {
  ojson a = ojson::array();
  for (double x : v) a.push_back(x);
  return a;
}

ojson writePath(const Path& p, Space space) {
  ojson j = ojson::object();
  j["kind"] = wordOf(kPathKinds, p.kind);
  switch (p.kind) {
    case Path::Kind::Hold:
      j["to"] = point(p.to, space);
      break;
    case Path::Kind::Line:
      j["from"] = point(p.from, space);
      j["to"] = point(p.to, space);
      j["speed"] = p.speed;
      j["start_time"] = p.start_time;
      break;
    case Path::Kind::Circle:
      j["center"] = point(p.center, space);
      j["radius"] = p.radius;
      j["period"] = p.period;
      j["phase"] = p.phase;
      j["normal"] = vec3(p.normal);
      j["start_time"] = p.start_time;
      break;
    case Path::Kind::Waypoints: {
      ojson pts = ojson::array();
      for (const Vec3& v : p.points) pts.push_back(point(v, space));
      j["points"] = pts;
      j["times"] = numbers(p.times);
      break;
    }
  }
  return j;
}

namespace {

bool sameRotation(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff() <= 1e-12; }

ojson writeBase(const ArmSpec& a) {
  const Mat3 R = a.base.linear();
  const Vec3 t = a.base.translation();
  ojson b = ojson::object();
  if (a.model.planar) {
    double theta = a.base_rpy.z();
    if (!sameRotation(planarPose(0, 0, theta).linear(), R)) theta = std::atan2(R(1, 0), R(0, 0));
    b["x"] = t.x();
    b["y"] = t.y();
    b["theta"] = theta;
  } else {
    Vec3 rpy = a.base_rpy;
    if (!sameRotation(rotationFromRpy(rpy), R)) rpy = rpyFromRotation(R);
    b["xyz"] = vec3(t);
    b["rpy"] = vec3(rpy);
  }
  return b;
}

ojson writeJoints(const std::vector<JointOverride>& overrides) {
  size_t n = overrides.size();
  while (n > 0 && overrides[n - 1].empty()) --n;  // trailing "no change" entries say nothing
  ojson a = ojson::array();
  for (size_t i = 0; i < n; ++i) {
    const JointOverride& o = overrides[i];
    if (o.empty()) {
      a.push_back(nullptr);
      continue;
    }
    ojson e = ojson::object();
    if (o.lower) e["lower"] = *o.lower;
    if (o.upper) e["upper"] = *o.upper;
    if (o.velocity) e["velocity"] = *o.velocity;
    a.push_back(e);
  }
  return a;
}

ojson writeArm(const ArmSpec& a) {
  ojson j = ojson::object();
  j["name"] = a.name;
  j["robot"] = a.robot;
  std::vector<JointOverride> joints = a.joint_overrides;
  if (a.robot == "planar") {
    ojson links = ojson::array();
    for (int i = 0; i < a.model.dof(); ++i)
      links.push_back({{"length", a.model.dh[i].a},
                       {"width", i < static_cast<int>(a.model.link_width.size())
                                     ? a.model.link_width[i]
                                     : 0.04}});
    j["links"] = links;
    // An inline chain's limits are its model's finite limits.
    joints.clear();
    for (const JointSpec& s : a.model.joints) {
      JointOverride o;
      if (std::isfinite(s.lower)) o.lower = s.lower;
      if (std::isfinite(s.upper)) o.upper = s.upper;
      if (std::isfinite(s.velocity)) o.velocity = s.velocity;
      joints.push_back(o);
    }
  }
  if (!a.urdf_base.empty() || !a.urdf_tip.empty()) {
    ojson ch = ojson::object();
    if (!a.urdf_base.empty()) ch["base"] = a.urdf_base;
    if (!a.urdf_tip.empty()) ch["tip"] = a.urdf_tip;
    j["chain"] = ch;
  }
  if (a.urdf_skip_unreadable_visuals) j["skip_unreadable_visuals"] = true;
  if (!a.planar_joints.empty()) {
    ojson pl = ojson::object();
    pl["joints"] = a.planar_joints;
    ojson hold = ojson::object();
    for (const auto& [name, q] : a.planar_hold) hold[name] = q;
    if (!hold.empty()) pl["hold"] = hold;
    j["planar"] = pl;
  }
  j["base"] = writeBase(a);
  j["q0"] = numbers(a.q0);
  j["orientation"] = a.orientation_specified ? "specified" : "free";
  const ojson jj = writeJoints(joints);
  if (!jj.empty()) j["joints"] = jj;
  return j;
}

ojson writeTask(const TaskSpec& t, Space space) {
  ojson j = ojson::object();
  j["type"] = std::string(taskKind(t.type).word);
  j["priority"] = t.priority;
  j["enabled"] = t.enabled;
  j["gain"] = t.gain;
  writeTaskFields(t, space, j);
  return j;
}

ojson writeExpectations(const std::vector<Expectation>& ex) {
  ojson o = ojson::object();
  for (const Expectation& e : ex) {
    ojson b = ojson::object();
    if (e.min) b["min"] = *e.min;
    if (e.max) b["max"] = *e.max;
    o[e.metric] = b;
  }
  return o;
}

ojson writeScene(const Scene& s) {
  const Space space = s.space();
  ojson j = ojson::object();
  j["schema"] = kSceneSchema;
  j["name"] = s.name;
  if (!s.title.empty()) j["title"] = s.title;
  if (!s.description.empty()) j["description"] = s.description;
  if (!s.notes.empty()) j["notes"] = s.notes;
  if (!s.lesson.empty()) j["lesson"] = s.lesson;
  ojson arms = ojson::array();
  for (const ArmSpec& a : s.arms) arms.push_back(writeArm(a));
  j["arms"] = arms;
  j["master"] = s.master;
  if (s.object) {
    ojson o = ojson::object();
    o["shape"] = wordOf(kShapes, s.object->shape);
    if (s.object->shape == Shape::Circle) {
      o["radius"] = s.object->radius;
    } else {
      o["width"] = s.object->width;
      o["height"] = s.object->height;
    }
    j["object"] = o;
  } else {
    j["object"] = nullptr;
  }
  if (!s.obstacles.empty()) {
    ojson obs = ojson::array();
    for (const Obstacle& ob : s.obstacles) {
      ojson o = ojson::object();
      if (!ob.name.empty()) o["name"] = ob.name;
      o["shape"] = wordOf(kShapes, ob.shape);
      o["center"] = point(ob.center, space);
      if (ob.shape == Shape::Circle) {
        o["radius"] = ob.radius;
      } else {
        o["width"] = ob.width;
        o["height"] = ob.height;
        o["angle"] = ob.angle;
      }
      o["movable"] = ob.movable;
      if (ob.movable || ob.density != 1.0) o["density"] = ob.density;
      obs.push_back(o);
    }
    j["obstacles"] = obs;
  }
  ojson tasks = ojson::array();
  for (const TaskSpec& t : s.tasks) tasks.push_back(writeTask(t, space));
  j["tasks"] = tasks;
  const ControllerSpec& c = s.controller;
  j["controller"] = {{"solver", wordOf(kSolvers, c.solver)},
                     {"damping", c.damping},
                     {"rank_tolerance", c.rank_tolerance},
                     {"pseudo_inverse", wordOf(kPseudoInverses, c.pseudo_inverse)},
                     {"filter_threshold", c.filter_threshold},
                     {"filter_damping", c.filter_damping},
                     {"time_law", wordOf(kTimeLaws, c.time_law)},
                     {"hierarchy", wordOf(kHierarchies, c.hierarchy)},
                     {"wrench", wordOf(kWrenches, c.wrench)},
                     {"supervisor", c.supervisor},
                     {"hand_back", c.hand_back},
                     {"redundancy", wordOf(kRedundancies, c.redundancy)},
                     {"budget", wordOf(kBudgets, c.budget)},
                     {"supervisor_form", wordOf(kLimitForms, c.limit_form)},
                     {"fault_gain_off", c.fault_gain_off},
                     {"fault_column_always", c.fault_column_always},
                     {"sns_composition", wordOf(kCompositions, c.sns_composition)}};
  if (!s.faults.empty()) {
    ojson faults = ojson::array();
    for (const FaultSpec& f : s.faults) {
      ojson o = ojson::object();
      o["time"] = f.time;
      o["arm"] = f.arm;
      o["joint"] = f.joint;
      o["type"] = wordOf(kFaultKinds, f.kind);
      if (f.kind == FaultSpec::Kind::PLJTF) o["reduction"] = f.reduction;
      faults.push_back(o);
    }
    j["faults"] = faults;
  }
  j["sim"] = {{"dt", s.dt}, {"duration", s.duration}};
  if (!s.expectations.empty()) j["expectations"] = writeExpectations(s.expectations);
  if (!s.comparisons.empty()) {
    ojson cs = ojson::array();
    for (const Comparison& k : s.comparisons) {
      ojson o = ojson::object();
      o["label"] = k.label;
      ojson set = ojson::array();
      for (const auto& [path, value] : k.set) set.push_back(path + "=" + value);
      o["set"] = set;
      if (k.expectations) o["expectations"] = writeExpectations(*k.expectations);
      cs.push_back(o);
    }
    j["comparisons"] = cs;
  }
  if (!s.sweeps.empty()) {
    ojson ss = ojson::array();
    for (const SweepSuggestion& k : s.sweeps) {
      ojson o = ojson::object();
      o["label"] = k.label;
      ojson vary = ojson::array();
      for (const SweepAxis& a : k.axes) {
        std::string list;
        for (const std::string& v : a.values) list += (list.empty() ? "" : ",") + v;
        vary.push_back(a.path + "=" + list);
      }
      o["vary"] = vary;
      o["metric"] = k.metric;
      ss.push_back(o);
    }
    j["sweeps"] = ss;
  }
  return j;
}

}  // namespace
}  // namespace scene_format

using namespace scene_format;

std::string sceneToJson(const Scene& s) {
  if (s.arms.empty()) throw Error("scene writer: the scene has no arms");
  try {
    return writeScene(s).dump(2) + "\n";
  } catch (const ojson::exception& e) {  // e.g. a name that is not valid UTF-8
    throw Error(std::string("scene writer: ") + e.what());
  }
}

void saveScene(const Scene& s, const std::string& path) {
  try {
    validate(s);
  } catch (const Error& e) {
    throw Error(path + ": not saved: " + e.what());
  }
  writeFileAtomic(path, sceneToJson(s));
}

}  // namespace dal
