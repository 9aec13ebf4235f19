#include "core/io/scene_format.h"
// The scene reader: JSON text or tree -> Scene, validated, with its warnings.

#include <filesystem>
#include <utility>

#include "core/control/task_table.h"
#include "core/io/atomic_file.h"
#include "core/io/robot_io.h"
#include "core/io/scene_source.h"
#include "core/io/urdf_io.h"
#include "core/kinematics/planar_subchain.h"

namespace dal {
namespace scene_format {

Ctx::Ctx(const std::string& source) : JsonReader(source, scenePolicy()) {
  const auto k = source.find_last_of('/');
  if (k != std::string::npos) dir = k == 0 ? "/" : source.substr(0, k);
}

JsonPolicy scenePolicy() { return {"the scene", KeyPolicy::Warn, KeyPolicy::Warn, {}}; }

// A point: [x, y, z]; planar scenes may write [x, y] (z = 0).
Vec3 readPoint(Ctx& c, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(c, v, path);
  if (p.size() == 3) return Vec3(p[0], p[1], p[2]);
  if (p.size() == 2 && c.space == Space::Planar) return Vec3(p[0], p[1], 0.0);
  c.fail(path, c.space == Space::Planar ? " must be [x, y] or [x, y, z]"
                                        : " must be [x, y, z] in a spatial scene");
}

namespace {

std::pair<double, double> readInterval(Ctx& c, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(c, v, path);
  if (p.size() != 2) c.fail(path, " must be [lower, upper], got " + std::to_string(p.size()) + " values");
  return {p[0], p[1]};
}

bool looksLikePath(const std::string& robot) {
  return robot.find('/') != std::string::npos || isUrdfPath(robot) ||
         (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".json") == 0);
}

std::vector<JointOverride> readJointOverrides(Ctx& c, const json& v, const std::string& path) {
  std::vector<JointOverride> out;
  for (size_t i = 0; i < readArray(c, v, path).size(); ++i) {
    JointOverride jo;
    if (!v[i].is_null()) {
      JsonObject o(c, v[i], idx(path, i));
      if (const json* x = o.opt("lower")) jo.lower = readDouble(c, *x, o.at("lower"));
      if (const json* x = o.opt("upper")) jo.upper = readDouble(c, *x, o.at("upper"));
      if (const json* x = o.opt("velocity")) jo.velocity = readDouble(c, *x, o.at("velocity"));
      o.finish();
    }
    out.push_back(jo);
  }
  return out;
}

// A URDF arm: the chain ("chain": {"base", "tip"}) and optionally a planar sub-chain
// ("planar": {"joints": [URDF joint names], "hold": {name: rad}}) with its hardware map.
void readUrdfArm(Ctx& c, JsonObject& o, const std::string& where, ArmSpec& a) {
  if (const json* v = o.opt("chain")) {
    JsonObject ch(c, *v, o.at("chain"));
    readString(c, ch, "base", a.urdf_base);
    readString(c, ch, "tip", a.urdf_tip);
    ch.finish();
  }
  readBool(c, o, "skip_unreadable_visuals", a.urdf_skip_unreadable_visuals);
  const std::string file = std::filesystem::absolute(where).lexically_normal().string();
  RobotModel full;
  UrdfReport report;
  try {
    full = importUrdf(file, {a.urdf_base, a.urdf_tip}, {.skip_unreadable_visuals = a.urdf_skip_unreadable_visuals},
                      &report);
  } catch (const UnreadableVisualError& e) {
    c.fail(o.at("robot"), ": " + std::string(e.what()) + " (\"skip_unreadable_visuals\": true on the arm goes on without it)");
  } catch (const Error& e) {
    c.fail(o.at("robot"), ": " + std::string(e.what()));
  }
  for (const std::string& v : report.skipped_visuals) {
    c.warn(o.at("robot"), ": visual left out: " + v);
    c.skipped_visuals.push_back(v);
  }
  const json* pv = o.opt("planar");
  if (!pv) {
    a.model = full;
    return;
  }
  JsonObject pl(c, *pv, o.at("planar"));
  auto jointIndex = [&](const std::string& name, const std::string& path) {
    for (int k = 0; k < full.dof(); ++k)
      if (full.joints[k].name == name) return k;
    std::string list;
    for (const auto& jt : full.joints) list += (list.empty() ? "" : ", ") + jt.name;
    c.fail(path, ": \"" + name + "\" is not a joint of the chain (" + list + ")");
  };
  std::vector<int> S;
  const json& js = readArray(c, pl.req("joints"), pl.at("joints"));
  for (size_t k = 0; k < js.size(); ++k) {
    const std::string name = readString(c, js[k], idx(pl.at("joints"), k));
    S.push_back(jointIndex(name, idx(pl.at("joints"), k)));
    a.planar_joints.push_back(name);
  }
  std::vector<double> hold = defaultHold(full);
  if (const json* hv = pl.opt("hold")) {
    if (!hv->is_object()) c.fail(pl.at("hold"), " must be an object {joint name: rad}, got " + jsonType(*hv));
    for (auto it = hv->begin(); it != hv->end(); ++it) {
      const std::string path = member(pl.at("hold"), it.key());
      const double q = readDouble(c, it.value(), path);
      hold[jointIndex(it.key(), path)] = q;
      a.planar_hold.push_back({it.key(), q});
    }
  }
  pl.finish();
  try {
    a.model = planarSubchain(full, S, hold, file).model;
  } catch (const Error& e) {
    c.fail(o.at("planar"), ": " + std::string(e.what()));
  }
  HardwareMap& h = *a.model.hardware;
  h.base_link = a.urdf_base;
  h.tip_link = a.urdf_tip;
  // Two chains of a multi-arm URDF (Baxter) are arms of one robot: its export has both.
  if (!a.urdf_tip.empty() && summarizeUrdf(file).arm_tips.size() > 1) h.arm_prefix = a.urdf_tip;
}

ArmSpec readArm(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("arms", i));
  ArmSpec a;
  a.name = i == 0 ? "A" : "B";
  readString(c, o, "name", a.name);
  readString(c, o, "robot", a.robot);
  std::vector<JointOverride> overrides;
  if (const json* v = o.opt("joints")) overrides = readJointOverrides(c, *v, o.at("joints"));

  if (a.robot == "planar") {
    const json& links = readArray(c, o.req("links"), o.at("links"));
    if (links.empty()) c.fail(o.at("links"), " must have at least one link");
    if (links.size() > static_cast<size_t>(kMaxArmDof))
      c.fail(o.at("links"), " has " + std::to_string(links.size()) + " links, at most " +
                                std::to_string(kMaxArmDof) + " are supported");
    std::vector<double> lengths, widths;
    for (size_t k = 0; k < links.size(); ++k) {
      JsonObject l(c, links[k], idx(o.at("links"), k));
      lengths.push_back(readDouble(c, l.req("length"), l.at("length")));
      double w = 0.04;
      readDouble(c, l, "width", w);
      widths.push_back(w);
      l.finish();
    }
    a.model = RobotModel::planarChain(lengths);
    a.model.link_width = widths;
    if (overrides.size() > lengths.size())
      c.fail(o.at("joints"), " has " + std::to_string(overrides.size()) + " entries, the arm has " +
                                 std::to_string(lengths.size()) + " links");
    // An inline chain has no limits of its own: the entries are its limits.
    applyJointOverrides(a.model, overrides);
  } else {
    // Relative robot file paths are relative to the scene file, not the working directory.
    std::string where = a.robot;
    if (looksLikePath(where) && where[0] != '/' && !c.dir.empty()) where = c.dir + "/" + where;
    if (isUrdfPath(where)) {
      readUrdfArm(c, o, where, a);
    } else {
      if (o.opt("chain") || o.opt("planar"))
        c.fail(o.at(o.opt("chain") ? "chain" : "planar"), ": only a URDF robot (robot \"....urdf\") has a chain or a planar sub-chain");
      try {
        a.model = loadRobotModel(where);
      } catch (const Error& e) {
        c.fail(o.at("robot"), ": " + std::string(e.what()));
      }
    }
    if (o.opt("links"))
      c.fail(o.at("links"), ": only an inline planar arm (robot \"planar\") has links; \"" +
                                a.robot + "\" takes its links from the robot file");
    a.joint_overrides = overrides;
    applyJointOverrides(a.model, overrides);
  }
  c.space = a.model.space();

  if (const json* v = o.opt("base")) {
    JsonObject b(c, *v, o.at("base"));
    if (a.model.planar) {
      double x = 0, y = 0, theta = 0;
      readDouble(c, b, "x", x);
      readDouble(c, b, "y", y);
      readDouble(c, b, "theta", theta);
      a.base = planarPose(x, y, theta);
      a.base_rpy = Vec3(0, 0, theta);
      b.finish({"xyz", "rpy"}, "a planar arm's base (use x, y, theta)");
    } else {
      Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero();
      if (const json* x = b.opt("xyz")) xyz = readVec3(c, *x, b.at("xyz"));
      if (const json* x = b.opt("rpy")) rpy = readVec3(c, *x, b.at("rpy"));
      a.base = Pose::Identity();
      a.base.translation() = xyz;
      a.base.linear() = rotationFromRpy(rpy);
      a.base_rpy = rpy;
      b.finish({"x", "y", "theta"}, "a spatial arm's base (use xyz, rpy)");
    }
  }
  a.q0 = readNumbers(c, o.req("q0"), o.at("q0"));
  if (const json* v = o.opt("orientation")) {
    const std::string w = readString(c, *v, o.at("orientation"));
    if (w != "specified" && w != "free")
      c.fail(o.at("orientation"), ": \"" + w + "\" is not one of specified, free");
    a.orientation_specified = w == "specified";
  }
  o.finish();
  return a;
}

HeldObject readObject(Ctx& c, const json& j) {
  JsonObject o(c, j, "object");
  HeldObject h;
  h.shape = readEnum(c, o.req("shape"), o.at("shape"), kShapes);
  if (h.shape == Shape::Circle) {
    h.radius = readDouble(c, o.req("radius"), o.at("radius"));
    o.finish({"width", "height"}, "a circle");
  } else {
    h.width = readDouble(c, o.req("width"), o.at("width"));
    h.height = readDouble(c, o.req("height"), o.at("height"));
    o.finish({"radius"}, "a box");
  }
  return h;
}

Obstacle readObstacle(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("obstacles", i));
  Obstacle ob;
  readString(c, o, "name", ob.name);
  ob.shape = readEnum(c, o.req("shape"), o.at("shape"), kShapes);
  ob.center = readPoint(c, o.req("center"), o.at("center"));
  if (ob.shape == Shape::Circle) {
    ob.radius = readDouble(c, o.req("radius"), o.at("radius"));
  } else {
    ob.width = readDouble(c, o.req("width"), o.at("width"));
    ob.height = readDouble(c, o.req("height"), o.at("height"));
    readDouble(c, o, "angle", ob.angle);
  }
  readBool(c, o, "movable", ob.movable);
  readDouble(c, o, "density", ob.density);
  if (ob.shape == Shape::Circle)
    o.finish({"width", "height", "angle"}, "a circle");
  else
    o.finish({"radius"}, "a box");
  return ob;
}


}  // namespace

Path readPath(Ctx& c, const json& j, const std::string& path) {
  JsonObject o(c, j, path);
  Path p;
  p.kind = readEnum(c, o.req("kind"), o.at("kind"), kPathKinds);
  switch (p.kind) {
    case Path::Kind::Hold:  // the held target is `to`, as when the user drags it
      p.to = readPoint(c, o.req("to"), o.at("to"));
      o.finish({"from", "speed", "start_time", "center", "radius", "period", "phase", "normal",
                "points", "times"},
               "a hold path");
      break;
    case Path::Kind::Line:
      p.from = readPoint(c, o.req("from"), o.at("from"));
      p.to = readPoint(c, o.req("to"), o.at("to"));
      p.speed = readDouble(c, o.req("speed"), o.at("speed"));
      readDouble(c, o, "start_time", p.start_time);
      o.finish({"center", "radius", "period", "phase", "normal", "points", "times"}, "a line path");
      break;
    case Path::Kind::Circle:
      p.center = readPoint(c, o.req("center"), o.at("center"));
      p.radius = readDouble(c, o.req("radius"), o.at("radius"));
      p.period = readDouble(c, o.req("period"), o.at("period"));
      readDouble(c, o, "phase", p.phase);
      if (const json* v = o.opt("normal")) p.normal = readVec3(c, *v, o.at("normal"));
      readDouble(c, o, "start_time", p.start_time);
      o.finish({"from", "to", "speed", "points", "times"}, "a circle path");
      break;
    case Path::Kind::Waypoints: {
      const json& pts = readArray(c, o.req("points"), o.at("points"));
      for (size_t i = 0; i < pts.size(); ++i)
        p.points.push_back(readPoint(c, pts[i], idx(o.at("points"), i)));
      p.times = readNumbers(c, o.req("times"), o.at("times"));
      o.finish({"from", "to", "speed", "start_time", "center", "radius", "period", "phase",
                "normal"},
               "a waypoints path (its times are scene times)");
      break;
    }
  }
  return p;
}

CriticalJoint readCriticalJoint(Ctx& c, const json& j, const std::string& path) {
  JsonObject o(c, j, path);
  CriticalJoint cj;
  cj.arm = readInt(c, o.req("arm"), o.at("arm"));
  cj.joint = readInt(c, o.req("joint"), o.at("joint"));
  std::tie(cj.limit_lower, cj.limit_upper) = readInterval(c, o.req("limit"), o.at("limit"));
  std::tie(cj.threshold_lower, cj.threshold_upper) =
      readInterval(c, o.req("threshold"), o.at("threshold"));
  readDouble(c, o, "h", cj.h);
  readDouble(c, o, "k", cj.k);
  o.finish();
  return cj;
}

namespace {

TaskType readTaskType(Ctx& c, const json& v, const std::string& path) {
  const std::string w = readString(c, v, path);
  if (const TaskKind* k = taskKindByWord(w)) return k->type;
  std::string choices;
  for (const TaskKind& k : taskKinds()) choices += (choices.empty() ? "" : ", ") + std::string(k.word);
  c.fail(path, ": \"" + w + "\" is not one of " + choices);
}

TaskSpec readTask(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("tasks", i));
  TaskSpec t;
  t.type = readTaskType(c, o.req("type"), o.at("type"));
  if (const json* v = o.opt("priority")) t.priority = readInt(c, *v, o.at("priority"));
  readBool(c, o, "enabled", t.enabled);
  readDouble(c, o, "gain", t.gain);
  readTaskFields(c, o, t);
  o.finish({"target", "path", "threshold", "rule", "joints", "arms", "q_opt"},
           "a " + std::string(taskKind(t.type).word) + " task");
  return t;
}

ControllerSpec readController(Ctx& c, const json& j) {
  JsonObject o(c, j, "controller");
  ControllerSpec s;
  readEnum(c, o, "solver", s.solver, kSolvers);
  readDouble(c, o, "damping", s.damping);
  readDouble(c, o, "rank_tolerance", s.rank_tolerance);
  readEnum(c, o, "pseudo_inverse", s.pseudo_inverse, kPseudoInverses);
  readDouble(c, o, "filter_threshold", s.filter_threshold);
  readDouble(c, o, "filter_damping", s.filter_damping);
  readEnum(c, o, "time_law", s.time_law, kTimeLaws);
  readEnum(c, o, "hierarchy", s.hierarchy, kHierarchies);
  readEnum(c, o, "wrench", s.wrench, kWrenches);
  readBool(c, o, "supervisor", s.supervisor);
  readBool(c, o, "hand_back", s.hand_back);
  readEnum(c, o, "redundancy", s.redundancy, kRedundancies);
  readEnum(c, o, "budget", s.budget, kBudgets);
  readEnum(c, o, "supervisor_form", s.limit_form, kLimitForms);
  readBool(c, o, "fault_gain_off", s.fault_gain_off);
  readBool(c, o, "fault_column_always", s.fault_column_always);
  readEnum(c, o, "sns_composition", s.sns_composition, kCompositions);
  o.finish();
  return s;
}

FaultSpec readFault(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("faults", i));
  FaultSpec f;
  f.time = readDouble(c, o.req("time"), o.at("time"));
  f.arm = readInt(c, o.req("arm"), o.at("arm"));
  f.joint = readInt(c, o.req("joint"), o.at("joint"));
  readEnum(c, o, "type", f.kind, kFaultKinds);
  if (f.kind == FaultSpec::Kind::PLJTF) {
    readDouble(c, o, "reduction", f.reduction);
    o.finish();
  } else {
    o.finish({"reduction"}, "a locked fault");
  }
  return f;
}

std::vector<Expectation> readExpectations(Ctx& c, const json& v, const std::string& path) {
  std::vector<Expectation> out;
  JsonObject ex(c, v, path);
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (it->is_null()) continue;
    Expectation e;
    e.metric = it.key();
    JsonObject b(c, *it, ex.at(it.key()));
    ex.opt(it.key());
    if (const json* x = b.opt("min")) e.min = readDouble(c, *x, b.at("min"));
    if (const json* x = b.opt("max")) e.max = readDouble(c, *x, b.at("max"));
    b.finish();
    out.push_back(e);
  }
  ex.finish();
  return out;
}

// An array of "PATH=..." strings (a comparison's set, a sweep's vary), split at the first
// '='; `form` names what each must look like in the error.
std::vector<std::pair<std::string, std::string>> readAssignments(Ctx& c, const json& j, const std::string& at,
                                                                 const char* form) {
  std::vector<std::pair<std::string, std::string>> out;
  const json& list = readArray(c, j, at);
  for (size_t m = 0; m < list.size(); ++m) {
    const std::string where = idx(at, m);
    const std::string a = readString(c, list[m], where);
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) c.fail(where, ": \"" + a + "\" is not " + form);
    out.push_back({a.substr(0, eq), a.substr(eq + 1)});
  }
  return out;
}

Comparison readComparison(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("comparisons", i));
  Comparison k;
  k.label = readString(c, o.req("label"), o.at("label"));
  k.set = readAssignments(c, o.req("set"), o.at("set"), "PATH=VALUE");
  if (const json* v = o.opt("expectations"))
    k.expectations = readExpectations(c, *v, o.at("expectations"));
  o.finish();
  return k;
}

// A suggested sweep: {"label", "vary": ["PATH=v1,v2,...", ...], "metric"}, the values as
// headless --sweep takes them.
SweepSuggestion readSweep(Ctx& c, const json& j, size_t i) {
  JsonObject o(c, j, idx("sweeps", i));
  SweepSuggestion k;
  k.label = readString(c, o.req("label"), o.at("label"));
  const auto vary = readAssignments(c, o.req("vary"), o.at("vary"), "PATH=v1,v2,...");
  for (size_t m = 0; m < vary.size(); ++m) {
    try {
      k.axes.push_back({vary[m].first, splitSweepValues(vary[m].first, vary[m].second)});
    } catch (const Error& e) {
      c.fail(idx(o.at("vary"), m), std::string(": ") + e.what());
    }
  }
  readString(c, o, "metric", k.metric);
  o.finish();
  return k;
}

Scene readScene(Ctx& c, const json& j) {
  if (!j.is_object()) c.fail("", " must be a JSON object, got " + jsonType(j));
  JsonObject o(c, j, "");
  Scene s;
  if (const json* v = o.opt("schema")) {
    const std::string schema = readString(c, *v, "schema");
    if (schema != kSceneSchema)
      c.fail("schema", ": \"" + schema + "\" is not supported (this version reads \"" +
                           kSceneSchema + "\")");
  } else {
    c.warn("schema", std::string(": missing, assuming \"") + kSceneSchema + "\"");
  }
  s.name = readString(c, o.req("name"), "name");
  readString(c, o, "title", s.title);
  readString(c, o, "description", s.description);
  if (const json* v = o.opt("notes")) {
    for (size_t i = 0; i < readArray(c, *v, "notes").size(); ++i)
      s.notes.push_back(readString(c, (*v)[i], idx("notes", i)));
  }
  readString(c, o, "lesson", s.lesson);

  const json& arms = readArray(c, o.req("arms"), "arms");
  if (arms.empty() || arms.size() > 2)
    c.fail("arms", " must have one or two arms, got " + std::to_string(arms.size()));
  for (size_t i = 0; i < arms.size(); ++i) {
    s.arms.push_back(readArm(c, arms[i], i));
    if (i > 0 && s.arms[i].model.space() != s.arms[0].model.space())
      c.fail(idx("arms", i) + ".robot", ": planar and spatial arms cannot share a scene");
  }
  c.space = s.arms[0].model.space();

  if (const json* v = o.opt("master")) s.master = readInt(c, *v, "master");
  if (const json* v = o.opt("object")) s.object = readObject(c, *v);
  if (const json* v = o.opt("obstacles")) {
    for (size_t i = 0; i < readArray(c, *v, "obstacles").size(); ++i)
      s.obstacles.push_back(readObstacle(c, (*v)[i], i));
  }
  if (const json* v = o.opt("tasks")) {
    for (size_t i = 0; i < readArray(c, *v, "tasks").size(); ++i)
      s.tasks.push_back(readTask(c, (*v)[i], i));
  }
  if (const json* v = o.opt("controller")) s.controller = readController(c, *v);
  if (const json* v = o.opt("faults")) {
    for (size_t i = 0; i < readArray(c, *v, "faults").size(); ++i)
      s.faults.push_back(readFault(c, (*v)[i], i));
  }
  if (const json* v = o.opt("sim")) {
    JsonObject sim(c, *v, "sim");
    readDouble(c, sim, "dt", s.dt);
    readDouble(c, sim, "duration", s.duration);
    sim.finish();
  }
  if (const json* v = o.opt("expectations")) s.expectations = readExpectations(c, *v, "expectations");
  if (const json* v = o.opt("comparisons")) {
    for (size_t i = 0; i < readArray(c, *v, "comparisons").size(); ++i)
      s.comparisons.push_back(readComparison(c, (*v)[i], i));
  }
  if (const json* v = o.opt("sweeps")) {
    for (size_t i = 0; i < readArray(c, *v, "sweeps").size(); ++i) s.sweeps.push_back(readSweep(c, (*v)[i], i));
  }
  o.finish();

  try {
    validate(s);
  } catch (const Error& e) {
    throw Error(c.source() + ": " + e.what());
  }
  // A comparison (and a suggested sweep, by its first values) must make a valid scene: found
  // when the file is read, not when a student asks for it. One that cannot is named in a
  // warning and kept as written, so that the file still opens (a user's edit of the scene,
  // autosaved, can take away a waypoint a comparison sets) and the suggestions keep their
  // numbers; comparisonProblem says why. The variants carry no suggestions, so this does
  // not recurse.
  auto tryVariant = [&](const std::string& at, const Comparison& k, const std::string& label,
                        const std::string& part) {
    try {
      parseVariant(j, k, c.source(), at + part);
    } catch (const Error& e) {
      std::string what = e.what();
      if (what.rfind(c.source() + ": ", 0) == 0) what = what.substr(c.source().size() + 2);
      c.warn(at, " (\"" + label + "\"): " + what + "; kept in the file, it cannot be run on this scene");
    }
  };
  for (size_t i = 0; i < s.comparisons.size(); ++i)
    tryVariant(idx("comparisons", i), s.comparisons[i], s.comparisons[i].label, ".set");
  for (size_t i = 0; i < s.sweeps.size(); ++i) {
    Comparison first;
    for (const SweepAxis& ax : s.sweeps[i].axes) first.set.push_back({ax.path, ax.values.front()});
    tryVariant(idx("sweeps", i), first, s.sweeps[i].label, ".vary");
  }
  return s;
}

}  // namespace

LoadResult parseWithFindings(const json& j, const std::string& source, std::vector<JsonFinding>* findings) {
  Ctx c(source);
  LoadResult r;
  try {
    r.scene = readScene(c, j);
  } catch (const Error&) {
    if (findings) *findings = c.findings();  // what was seen before the error
    throw;
  }
  r.warnings = c.messages();
  r.skipped_visuals = std::move(c.skipped_visuals);
  if (findings) *findings = c.takeFindings();
  return r;
}

}  // namespace scene_format

using namespace scene_format;

LoadResult parseSceneJson(const nlohmann::json& j, const std::string& source_name) {
  return parseWithFindings(j, source_name, nullptr);
}

nlohmann::json parseSceneText(const std::string& text, const std::string& source_name,
                              std::vector<std::string>* warnings) {
  JsonReader r(source_name, scenePolicy());
  json j = parseJsonText(text, r);
  if (warnings)
    for (std::string& m : r.messages()) warnings->push_back(std::move(m));
  return j;
}

LoadResult parseScene(const std::string& text, const std::string& source_name) {
  std::vector<std::string> duplicates;
  const json j = parseSceneText(text, source_name, &duplicates);
  LoadResult r = parseSceneJson(j, source_name);
  r.warnings.insert(r.warnings.end(), duplicates.begin(), duplicates.end());
  return r;
}

LoadResult loadScene(const std::string& path) {
  return parseScene(readFile(path, kMaxSceneBytes), path);
}

}  // namespace dal
