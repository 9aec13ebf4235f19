#include "core/io/scene_io.h"
#include "core/io/scene_source.h"

#include "core/model/message_text.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "core/control/task_table.h"
#include "core/io/atomic_file.h"
#include "core/io/nesting.h"
#include "core/io/robot_io.h"
#include "core/io/urdf_io.h"
#include "core/kinematics/planar_subchain.h"

namespace dal {

namespace {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------
// Enum spellings: one table per enum serves the reader, the writer and the messages.

template <class E>
struct Spelling {
  const char* word;
  E value;
};

constexpr Spelling<Shape> kShapes[] = {{"circle", Shape::Circle}, {"box", Shape::Box}};
constexpr Spelling<Path::Kind> kPathKinds[] = {{"hold", Path::Kind::Hold},
                                               {"line", Path::Kind::Line},
                                               {"circle", Path::Kind::Circle},
                                               {"waypoints", Path::Kind::Waypoints}};
constexpr Spelling<LimitRule> kLimitRules[] = {{"auto", LimitRule::Auto},
                                               {"projected", LimitRule::Projected},
                                               {"identity", LimitRule::Identity}};
constexpr Spelling<Solver> kSolvers[] = {
    {"pinv", Solver::Pinv}, {"dls", Solver::DLS}, {"sns", Solver::SNS}};
constexpr Spelling<Hierarchy> kHierarchies[] = {{"successive", Hierarchy::Successive},
                                                {"recursive", Hierarchy::Recursive}};
constexpr Spelling<Wrench> kWrenches[] = {{"exact", Wrench::Exact},
                                          {"identity", Wrench::Identity}};
constexpr Spelling<Redundancy> kRedundancies[] = {{"per_arm", Redundancy::PerArm},
                                                  {"coupled", Redundancy::Coupled}};
constexpr Spelling<Budget> kBudgets[] = {{"instant", Budget::Instant},
                                         {"sticky", Budget::Sticky}};
constexpr Spelling<LimitForm> kLimitForms[] = {{"rows", LimitForm::Rows},
                                               {"columns", LimitForm::Columns}};
constexpr Spelling<SnsComposition> kCompositions[] = {{"exact_levels", SnsComposition::ExactLevels},
                                                     {"printed", SnsComposition::Printed}};
constexpr Spelling<PseudoInverse> kPseudoInverses[] = {{"filtered", PseudoInverse::Filtered},
                                                      {"moore_penrose", PseudoInverse::MoorePenrose}};
constexpr Spelling<TimeLaw> kTimeLaws[] = {{"clock", TimeLaw::Clock}, {"scaled", TimeLaw::Scaled}};
constexpr Spelling<FaultSpec::Kind> kFaultKinds[] = {{"pljtf", FaultSpec::Kind::PLJTF},
                                                     {"locked", FaultSpec::Kind::Locked}};

template <class E, size_t N>
const char* wordOf(const Spelling<E> (&table)[N], E v) {
  for (const auto& s : table)
    if (s.value == v) return s.word;
  throw Error("scene writer: enum value without a spelling");
}

using text::idx;
using text::num;
std::string member(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

// ---------------------------------------------------------------------------------------
// Reader

struct Finding {
  std::string path, problem;  // problem starts with ": " or " "
};

struct Ctx {
  std::string source;
  std::string dir;  // directory of the source, for relative robot paths
  std::vector<Finding> warnings;
  std::vector<std::string> skipped_visuals;  // URDF visuals left out, with their messages
  Space space = Space::Planar;

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw Error(source + ": " + (path.empty() ? "the scene" : path) + problem);
  }
  void warn(const std::string& path, const std::string& problem) {
    warnings.push_back({path, problem});
  }
};

std::string typeOf(const json& v) {
  return std::string(v.type_name());
}

double readDouble(Ctx& c, const json& v, const std::string& path) {
  if (!v.is_number()) c.fail(path, " must be a number, got " + typeOf(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) c.fail(path, " must be a finite number");
  return d;
}

int readInt(Ctx& c, const json& v, const std::string& path) {
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
      c.fail(path, " = " + std::to_string(i) + " is out of range");
    return static_cast<int>(i);
  }
  if (v.is_number_unsigned()) c.fail(path, " is out of range");
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 1e9) return static_cast<int>(d);
    c.fail(path, " must be an integer, got " + num(d));
  }
  c.fail(path, " must be an integer, got " + typeOf(v));
}

bool readBool(Ctx& c, const json& v, const std::string& path) {
  if (!v.is_boolean()) c.fail(path, " must be true or false, got " + typeOf(v));
  return v.get<bool>();
}

std::string readString(Ctx& c, const json& v, const std::string& path) {
  if (!v.is_string()) c.fail(path, " must be a string, got " + typeOf(v));
  return v.get<std::string>();
}

template <class E, size_t N>
E readEnum(Ctx& c, const json& v, const std::string& path, const Spelling<E> (&table)[N]) {
  const std::string w = readString(c, v, path);
  std::string choices;
  for (const auto& s : table) {
    if (w == s.word) return s.value;
    choices += (choices.empty() ? "" : ", ") + std::string(s.word);
  }
  c.fail(path, ": \"" + w + "\" is not one of " + choices);
}

const json& readArray(Ctx& c, const json& v, const std::string& path) {
  if (!v.is_array()) c.fail(path, " must be an array, got " + typeOf(v));
  return v;
}

std::vector<double> readNumbers(Ctx& c, const json& v, const std::string& path) {
  std::vector<double> out;
  for (size_t i = 0; i < readArray(c, v, path).size(); ++i)
    out.push_back(readDouble(c, v[i], idx(path, i)));
  return out;
}

std::vector<int> readInts(Ctx& c, const json& v, const std::string& path) {
  std::vector<int> out;
  for (size_t i = 0; i < readArray(c, v, path).size(); ++i)
    out.push_back(readInt(c, v[i], idx(path, i)));
  return out;
}

// A point: [x, y, z]; planar scenes may write [x, y] (z = 0).
Vec3 readPoint(Ctx& c, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(c, v, path);
  if (p.size() == 3) return Vec3(p[0], p[1], p[2]);
  if (p.size() == 2 && c.space == Space::Planar) return Vec3(p[0], p[1], 0.0);
  c.fail(path, c.space == Space::Planar ? " must be [x, y] or [x, y, z]"
                                        : " must be [x, y, z] in a spatial scene");
}

Vec3 readVec3(Ctx& c, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(c, v, path);
  if (p.size() != 3) c.fail(path, " must have 3 values, got " + std::to_string(p.size()));
  return Vec3(p[0], p[1], p[2]);
}

std::pair<double, double> readInterval(Ctx& c, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(c, v, path);
  if (p.size() != 2) c.fail(path, " must be [lower, upper], got " + std::to_string(p.size()) + " values");
  return {p[0], p[1]};
}

// One JSON object being read: hands out its members by name and, at finish(), warns about
// every member nobody asked for. `known_elsewhere` lists keys the format knows at this
// place but does not use in this variant (e.g. a path on a relative task).
class Obj {
 public:
  Obj(Ctx& c, const json& j, std::string path) : c_(c), j_(j), path_(std::move(path)) {
    if (!j.is_object()) c.fail(path_, " must be an object, got " + typeOf(j));
  }
  std::string at(const std::string& key) const { return member(path_, key); }
  const std::string& path() const { return path_; }
  /// The member, or nullptr when absent or null (null means "use the default").
  const json* opt(const std::string& key) {
    used_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() || it->is_null() ? nullptr : &*it;
  }
  const json& req(const std::string& key) {
    const json* v = opt(key);
    if (!v) c_.fail(at(key), ": required field is missing");
    return *v;
  }
  void finish(std::initializer_list<const char*> known_elsewhere = {},
              const std::string& variant = "") {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (used_.count(it.key())) continue;
      bool elsewhere = false;
      for (const char* k : known_elsewhere) elsewhere |= it.key() == k;
      c_.warn(at(it.key()), elsewhere ? ": not used by " + variant + " (ignored)"
                                      : ": unknown key (ignored)");
    }
  }

 private:
  Ctx& c_;
  const json& j_;
  std::string path_;
  std::set<std::string> used_;
};

void readString(Ctx& c, Obj& o, const char* key, std::string& out) {
  if (const json* v = o.opt(key)) out = readString(c, *v, o.at(key));
}
void readDouble(Ctx& c, Obj& o, const char* key, double& out) {
  if (const json* v = o.opt(key)) out = readDouble(c, *v, o.at(key));
}
void readBool(Ctx& c, Obj& o, const char* key, bool& out) {
  if (const json* v = o.opt(key)) out = readBool(c, *v, o.at(key));
}
template <class E, size_t N>
void readEnum(Ctx& c, Obj& o, const char* key, E& out, const Spelling<E> (&table)[N]) {
  if (const json* v = o.opt(key)) out = readEnum(c, *v, o.at(key), table);
}

Mat3 rotationFromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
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
      Obj o(c, v[i], idx(path, i));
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
void readUrdfArm(Ctx& c, Obj& o, const std::string& where, ArmSpec& a) {
  if (const json* v = o.opt("chain")) {
    Obj ch(c, *v, o.at("chain"));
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
  Obj pl(c, *pv, o.at("planar"));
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
    if (!hv->is_object()) c.fail(pl.at("hold"), " must be an object {joint name: rad}, got " + typeOf(*hv));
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
  Obj o(c, j, idx("arms", i));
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
      Obj l(c, links[k], idx(o.at("links"), k));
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
    Obj b(c, *v, o.at("base"));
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
  Obj o(c, j, "object");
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
  Obj o(c, j, idx("obstacles", i));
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

Path readPath(Ctx& c, const json& j, const std::string& path) {
  Obj o(c, j, path);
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
  Obj o(c, j, path);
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

// The fields of each task type beyond type, priority, enabled and gain: one reader and one
// writer per type, found through kTaskFields (after the writers).
void readArms(Ctx& c, Obj& o, TaskSpec& t) {
  if (const json* v = o.opt("arms")) t.arms = readInts(c, *v, o.at("arms"));
}
// "target": "initial" (the default) or an array of numbers; true when numbers were given.
bool readTarget(Ctx& c, Obj& o, std::vector<double>& target) {
  const json* v = o.opt("target");
  if (!v) return false;
  if (v->is_string()) {
    if (v->get<std::string>() != "initial") c.fail(o.at("target"), " must be \"initial\" or an array of numbers");
    return false;
  }
  target = readNumbers(c, *v, o.at("target"));
  return true;
}
void readRelativeFields(Ctx& c, Obj& o, TaskSpec& t) {
  if (readTarget(c, o, t.relative_target)) t.relative_from_initial = false;
}
void readAbsoluteFields(Ctx& c, Obj& o, TaskSpec& t) { t.path = readPath(c, o.req("path"), o.at("path")); }
void readObstacleFields(Ctx& c, Obj& o, TaskSpec& t) {
  readDouble(c, o, "threshold", t.threshold);
  readArms(c, o, t);
}
void readJointLimitFields(Ctx& c, Obj& o, TaskSpec& t) {
  readEnum(c, o, "rule", t.rule, kLimitRules);
  if (const json* v = o.opt("joints")) {
    for (size_t k = 0; k < readArray(c, *v, o.at("joints")).size(); ++k)
      t.joints.push_back(readCriticalJoint(c, (*v)[k], idx(o.at("joints"), k)));
  }
}
void readOrientationFields(Ctx& c, Obj& o, TaskSpec& t) { readTarget(c, o, t.orientation_target); }
void readFaultToleranceFields(Ctx& c, Obj& o, TaskSpec& t) {
  readArms(c, o, t);
  if (const json* v = o.opt("q_opt")) {
    for (size_t k = 0; k < readArray(c, *v, o.at("q_opt")).size(); ++k)
      t.q_opt.push_back(readNumbers(c, (*v)[k], idx(o.at("q_opt"), k)));
  }
}

void readTaskFields(Ctx& c, Obj& o, TaskSpec& t);  // by t.type, through kTaskFields below

TaskType readTaskType(Ctx& c, const json& v, const std::string& path) {
  const std::string w = readString(c, v, path);
  if (const TaskKind* k = taskKindByWord(w)) return k->type;
  std::string choices;
  for (const TaskKind& k : taskKinds()) choices += (choices.empty() ? "" : ", ") + std::string(k.word);
  c.fail(path, ": \"" + w + "\" is not one of " + choices);
}

TaskSpec readTask(Ctx& c, const json& j, size_t i) {
  Obj o(c, j, idx("tasks", i));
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
  Obj o(c, j, "controller");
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
  Obj o(c, j, idx("faults", i));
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
  Obj ex(c, v, path);
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (it->is_null()) continue;
    Expectation e;
    e.metric = it.key();
    Obj b(c, *it, ex.at(it.key()));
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
  Obj o(c, j, idx("comparisons", i));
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
  Obj o(c, j, idx("sweeps", i));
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
  if (!j.is_object()) c.fail("", " must be a JSON object, got " + typeOf(j));
  Obj o(c, j, "");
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
    Obj sim(c, *v, "sim");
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
    throw Error(c.source + ": " + e.what());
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
      parseVariant(j, k, c.source, at + part);
    } catch (const Error& e) {
      std::string what = e.what();
      if (what.rfind(c.source + ": ", 0) == 0) what = what.substr(c.source.size() + 2);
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

std::string dirOf(const std::string& path) {
  const auto k = path.find_last_of('/');
  if (k == std::string::npos) return "";
  return k == 0 ? "/" : path.substr(0, k);
}

LoadResult parseWithFindings(const json& j, const std::string& source,
                             std::vector<Finding>* findings) {
  Ctx c;
  c.source = source;
  c.dir = dirOf(source);
  LoadResult r;
  try {
    r.scene = readScene(c, j);
  } catch (const Error&) {
    if (findings) *findings = std::move(c.warnings);  // what was seen before the error
    throw;
  }
  for (const Finding& f : c.warnings) r.warnings.push_back(source + ": " + f.path + f.problem);
  r.skipped_visuals = std::move(c.skipped_visuals);
  if (findings) *findings = std::move(c.warnings);
  return r;
}

// ---------------------------------------------------------------------------------------
// Writer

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
    if (!sameRotation(rotationFromRpy(rpy), R))  // ZYX angles of R
      rpy = Vec3(std::atan2(R(2, 1), R(2, 2)),
                 std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2))),
                 std::atan2(R(1, 0), R(0, 0)));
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

void writeArms(const TaskSpec& t, Space, ojson& j) {
  if (!t.arms.empty()) j["arms"] = t.arms;
}
ojson writeTarget(const std::vector<double>& target, bool initial) {
  return initial ? ojson("initial") : numbers(target);
}
void writeRelativeFields(const TaskSpec& t, Space, ojson& j) {
  j["target"] = writeTarget(t.relative_target, t.relative_from_initial);
}
void writeAbsoluteFields(const TaskSpec& t, Space space, ojson& j) { j["path"] = writePath(t.path, space); }
void writeObstacleFields(const TaskSpec& t, Space space, ojson& j) {
  j["threshold"] = t.threshold;
  writeArms(t, space, j);
}
void writeJointLimitFields(const TaskSpec& t, Space, ojson& j) {
  j["rule"] = wordOf(kLimitRules, t.rule);
  ojson joints = ojson::array();
  for (const CriticalJoint& c : t.joints) {
    ojson e = ojson::object();
    e["arm"] = c.arm;
    e["joint"] = c.joint;
    e["limit"] = {c.limit_lower, c.limit_upper};
    e["threshold"] = {c.threshold_lower, c.threshold_upper};
    e["h"] = c.h;
    e["k"] = c.k;
    joints.push_back(e);
  }
  j["joints"] = joints;
}
void writeOrientationFields(const TaskSpec& t, Space, ojson& j) {
  j["target"] = writeTarget(t.orientation_target, t.orientation_target.empty());
}
void writeFaultToleranceFields(const TaskSpec& t, Space space, ojson& j) {
  writeArms(t, space, j);
  if (!t.q_opt.empty()) {
    ojson q = ojson::array();
    for (const auto& v : t.q_opt) q.push_back(numbers(v));
    j["q_opt"] = q;
  }
}

// Each task type's reader and writer, in the order of TaskType (the task table's order).
struct TaskFields {
  TaskType type;
  void (*read)(Ctx&, Obj&, TaskSpec&);
  void (*write)(const TaskSpec&, Space, ojson&);
};
constexpr TaskFields kTaskFields[] = {
    {TaskType::Relative, readRelativeFields, writeRelativeFields},
    {TaskType::Absolute, readAbsoluteFields, writeAbsoluteFields},
    {TaskType::Obstacle, readObstacleFields, writeObstacleFields},
    {TaskType::JointLimits, readJointLimitFields, writeJointLimitFields},
    {TaskType::Manipulability, readArms, writeArms},
    {TaskType::MidRange, readArms, writeArms},
    {TaskType::FaultTolerance, readFaultToleranceFields, writeFaultToleranceFields},
    {TaskType::Orientation, readOrientationFields, writeOrientationFields},
};
static_assert(oneEntryPerTaskType(kTaskFields), "a reader and a writer per TaskType, in its order");
const TaskFields& taskFields(TaskType t) { return kTaskFields[static_cast<size_t>(t)]; }
void readTaskFields(Ctx& c, Obj& o, TaskSpec& t) { taskFields(t.type).read(c, o, t); }

ojson writeTask(const TaskSpec& t, Space space) {
  ojson j = ojson::object();
  j["type"] = std::string(taskKind(t.type).word);
  j["priority"] = t.priority;
  j["enabled"] = t.enabled;
  j["gain"] = t.gain;
  taskFields(t.type).write(t, space, j);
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

// ---------------------------------------------------------------------------------------
// Overrides

struct Step {
  bool is_index = false;
  std::string key;
  size_t index = 0;
};

std::vector<Step> parseOverridePath(const std::string& path, const std::string& option) {
  const auto bad = [&](const std::string& why) -> Error {
    return Error(option + " " + path + ": malformed path (" + why +
                 "; expected e.g. controller.damping or tasks[2].gain)");
  };
  std::vector<Step> steps;
  size_t i = 0;
  const auto isKeyChar = [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      if (steps.empty()) throw bad("must start with a key");
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) throw bad("unclosed or empty [ ]");
      const std::string digits = path.substr(i + 1, close - i - 1);
      for (char ch : digits)
        if (!std::isdigit(static_cast<unsigned char>(ch))) throw bad("index must be a number");
      if (digits.size() > 9) throw bad("index too large");
      steps.push_back({true, "", std::stoul(digits)});
      i = close + 1;
    } else {
      if (!steps.empty()) {
        if (path[i] != '.') throw bad("expected . or [ after a key or index");
        ++i;
      }
      const size_t start = i;
      while (i < path.size() && isKeyChar(path[i])) ++i;
      if (i == start) throw bad("empty key");
      steps.push_back({false, path.substr(start, i - start), 0});
    }
  }
  if (steps.empty()) throw bad("empty");
  return steps;
}

// True when `a` is `b` or one of b's ancestors (a JSON path prefix at a step boundary).
bool isPrefixPath(const std::string& a, const std::string& b) {
  if (b.compare(0, a.size(), a) != 0) return false;
  return b.size() == a.size() || b[a.size()] == '.' || b[a.size()] == '[';
}

// JSON objects keep only the last of repeated keys; a hand-edited file with two "gain"s
// would silently lose one, so the text parse reports them with their path.
class DuplicateKeyFinder {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::object_start, {}, "", 0});
        break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          found.push_back({pathHere(), ": duplicate key (the last value is used)"});
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        elementDone();
        break;
      case E::value:
        elementDone();
        break;
    }
    return true;
  }
  std::vector<Finding> found;

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;  // object: key of the member being read
    size_t count;     // array: elements read so far
  };
  // Built only for a finding: storing a path per frame costs O(depth^2) on deep input.
  std::string pathHere() const {
    std::string p;
    for (const Frame& f : frames_) p = f.object ? member(p, f.key) : idx(p, f.count);
    return p;
  }
  void elementDone() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().count;
  }
  std::vector<Frame> frames_;
};

}  // namespace

LoadResult parseSceneJson(const nlohmann::json& j, const std::string& source_name) {
  return parseWithFindings(j, source_name, nullptr);
}

nlohmann::json parseSceneText(const std::string& text, const std::string& source_name,
                              std::vector<std::string>* warnings) {
  checkJsonNesting(text, source_name);
  json j;
  DuplicateKeyFinder duplicates;
  try {
    j = json::parse(text, std::ref(duplicates));
  } catch (const json::parse_error& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line and column.
    std::string what = e.what();
    if (const auto k = what.find("] "); what.rfind("[json.exception", 0) == 0 && k != std::string::npos)
      what = what.substr(k + 2);
    // The word the lexer stopped in: NaN, Infinity, inf are common in files written by
    // other tools, and the plain message ("invalid literal") does not say why.
    const auto alpha = [&](size_t k) { return k < text.size() && std::isalpha(static_cast<unsigned char>(text[k])); };
    size_t b = e.byte > 0 ? e.byte - 1 : 0, end = b;
    while (b > 0 && alpha(b - 1)) --b;
    while (alpha(end)) ++end;
    std::string word = end > b ? text.substr(b, end - b) : "";
    for (char& ch : word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (word == "nan" || word == "inf" || word == "infinity")
      what += " (NaN and Infinity are not JSON numbers)";
    throw Error(source_name + ": not valid JSON: " + what);
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    std::string what = e.what();
    if (const auto k = what.find("] "); k != std::string::npos) what = what.substr(k + 2);
    throw Error(source_name + ": not valid JSON: " + what);
  }
  if (warnings)
    for (const Finding& f : duplicates.found)
      warnings->push_back(source_name + ": " + f.path + f.problem);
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

void skipUnreadableVisuals(nlohmann::json& j) {
  if (!j.is_object() || !j.contains("arms") || !j["arms"].is_array()) return;
  for (json& a : j["arms"])
    if (a.is_object() && a.contains("robot") && a["robot"].is_string() && isUrdfPath(a["robot"].get<std::string>()))
      a["skip_unreadable_visuals"] = true;
}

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

void applyOverride(nlohmann::json& sceneJson, const std::string& path, const std::string& value,
                   const std::string& option) {
  const std::vector<Step> steps = parseOverridePath(path, option);
  checkJsonNesting(value, option + " " + path);
  json v = json::parse(value, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) v = value;

  json updated = sceneJson;
  json* cur = &updated;
  std::string at;
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    const bool last = k + 1 == steps.size();
    if (s.is_index) {
      if (!cur->is_array())
        throw Error(option + " " + path + ": " + at + " is " + std::string(cur->type_name()) +
                    ", not an array");
      if (s.index >= cur->size())
        throw Error(option + " " + path + ": " + idx(at, s.index) + " does not exist (" + at +
                    " has " + std::to_string(cur->size()) + " entries)");
      at = idx(at, s.index);
      cur = &(*cur)[s.index];
    } else {
      // Absent or null objects on the way are created: "object.radius=0.1" on "object": null.
      if (cur->is_null()) *cur = json::object();
      if (!cur->is_object())
        throw Error(option + " " + path + ": " + (at.empty() ? "the scene" : at) + " is " +
                    std::string(cur->type_name()) + ", not an object");
      at = member(at, s.key);
      if (!last && !cur->contains(s.key) && steps[k + 1].is_index)
        throw Error(option + " " + path + ": " + at + " does not exist");
      cur = &(*cur)[s.key];
    }
  }
  *cur = v;

  // Whether the format knows the key is decided by the parser itself: a trial parse that
  // warns about (a part of) this path means the override would be silently ignored.
  std::vector<Finding> findings;
  try {
    parseWithFindings(updated, "--set", &findings);
  } catch (const Error&) {
    // Invalid values (or an unrelated problem) are reported by the caller's own parse.
  }
  for (const Finding& f : findings)
    if (isPrefixPath(f.path, at) || isPrefixPath(at, f.path))
      throw Error(option + " " + path + ": " + f.path + f.problem.substr(0, f.problem.find(" (ignored)")));
  sceneJson = std::move(updated);
}

LoadResult parseVariant(const nlohmann::json& sceneJson, const Comparison& k,
                        const std::string& source_name, const std::string& option) {
  json j = sceneJson;
  // A variant is one run: the suggestions belong to the scene it came from.
  if (j.is_object()) {
    j.erase("comparisons");
    j.erase("sweeps");
  }
  for (const auto& [path, value] : k.set) applyOverride(j, path, value, option);
  LoadResult r = parseSceneJson(j, source_name);
  if (k.expectations) r.scene.expectations = *k.expectations;
  return r;
}

Scene variantOf(const Scene& s, const Comparison& k, const std::string& source_name) {
  return parseVariant(json::parse(sceneToJson(s)), k, source_name).scene;
}

std::string comparisonProblem(const Scene& s, const Comparison& k) {
  try {
    variantOf(s, k, s.name);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

std::string overridesLabel(const std::vector<std::pair<std::string, std::string>>& set) {
  std::string out;
  for (const auto& [path, value] : set) {
    // Expectations say what a run should do, not what it does: they name no run.
    if (path == "expectations" || path.rfind("expectations.", 0) == 0) continue;
    out += (out.empty() ? "" : ", ") + path + "=" + value;
  }
  return out;
}

}  // namespace dal
