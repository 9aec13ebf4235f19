#include "core/io/robot_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/io/atomic_file.h"
#include "core/io/json_reader.h"
#include "core/io/urdf_io.h"

namespace dal {

namespace {

using nlohmann::json;
constexpr const char* kSchema = "dualarm-lab/robot/1";

/// Robot files are read by programs as much as written by people: a misspelt key would
/// silently fall back to a default, so unknown and repeated keys are errors; "note",
/// "source" and "comment" may annotate any object.
JsonPolicy robotPolicy() { return {"the robot", KeyPolicy::Fail, KeyPolicy::Fail, {"note", "source", "comment"}}; }

double positive(JsonReader& r, const json& v, const std::string& path) {
  const double x = readDouble(r, v, path);
  if (!(x > 0)) r.fail(path, " must be > 0, got " + text::num(x));
  return x;
}

double unitSign(JsonReader& r, const json& v, const std::string& path) {
  const double x = readDouble(r, v, path);
  if (x != 1.0 && x != -1.0) r.fail(path, " must be +1 or -1, got " + text::num(x));
  return x;
}

/// xyz, then rpy (or an exact rotation matrix).
Pose readFrame(JsonReader& r, const json& v, const std::string& path) {
  JsonObject o(r, v, path);
  Pose T = Pose::Identity();
  if (const json* x = o.opt("xyz")) T.translation() = readVec3(r, *x, o.at("xyz"));
  const json* rpy = o.opt("rpy");
  const json* rotation = o.opt("rotation");
  if (rpy && rotation) r.fail(path, ": give either rpy or rotation, not both");
  if (rpy) T.linear() = rotationFromRpy(readVec3(r, *rpy, o.at("rpy")));
  if (rotation) {
    // Row-major 3x3, written when rpy would not reproduce the matrix bit for bit.
    const auto m = readNumbers(r, *rotation, o.at("rotation"), 9);
    Mat3 R;
    R << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
    if ((R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0)
      r.fail(o.at("rotation"), ": not a rotation matrix");
    T.linear() = R;
  }
  o.finish();
  return T;
}

json frameToJson(const Pose& T) {
  const Mat3 R = T.linear();
  const Vec3 rpy = rpyFromRotation(R);
  const Vec3 p = T.translation();
  if (rotationFromRpy(rpy) == R) return {{"xyz", {p.x(), p.y(), p.z()}}, {"rpy", {rpy.x(), rpy.y(), rpy.z()}}};
  // rpy would change the matrix in the last bit: write it exactly, so files round-trip.
  return {{"xyz", {p.x(), p.y(), p.z()}},
          {"rotation", {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)}}};
}

/// Numbers of a per-joint list: one per joint of the model.
std::vector<double> perJoint(JsonReader& r, const json& v, const std::string& path, int dof) {
  return readNumbers(r, v, path, static_cast<size_t>(dof));
}

HardwareMap readHardware(JsonReader& r, const json& v, const std::string& path, int dof) {
  JsonObject o(r, v, path);
  HardwareMap h;
  h.robot = readString(r, o.req("robot"), o.at("robot"));
  readString(r, o, "base_link", h.base_link);
  readString(r, o, "tip_link", h.tip_link);
  readString(r, o, "arm_prefix", h.arm_prefix);
  readString(r, o, "note", h.note);
  h.fixed = readNumbers(r, o.req("fixed"), o.at("fixed"));  // the full robot's joint values
  if (h.fixed.empty()) r.fail(o.at("fixed"), ": empty: the full robot has no joints");
  const std::string at_map = o.at("joint_map");
  const std::vector<int> map = readInts(r, readArray(r, o.req("joint_map"), at_map), at_map);
  if (map.size() != static_cast<size_t>(dof))
    r.fail(at_map, " must have " + std::to_string(dof) + " values, got " + std::to_string(map.size()));
  std::set<int> seen;
  for (size_t i = 0; i < map.size(); ++i) {
    const int k = map[i];
    if (k < 0 || k >= static_cast<int>(h.fixed.size()))
      r.fail(idx(at_map, i), ": joint index " + std::to_string(k) + " is not in [0, " +
                                 std::to_string(h.fixed.size() - 1) + "]");
    if (!seen.insert(k).second) r.fail(idx(at_map, i), ": full-robot joint " + std::to_string(k) + " mapped twice");
    h.joint_map.push_back(k);
  }
  h.sign.assign(dof, 1.0);
  if (const json* x = o.opt("sign")) {
    perJoint(r, *x, o.at("sign"), dof);
    for (int i = 0; i < dof; ++i) h.sign[i] = unitSign(r, (*x)[i], idx(o.at("sign"), i));
  }
  h.offset.assign(dof, 0.0);
  if (const json* x = o.opt("offset")) h.offset = perJoint(r, *x, o.at("offset"), dof);
  if (const json* x = o.opt("plane")) h.plane = readFrame(r, *x, o.at("plane"));
  o.finish();
  return h;
}

DHRow readDh(JsonReader& r, const json& v, const std::string& path, bool planar) {
  JsonObject o(r, v, path);
  DHRow d;
  readDouble(r, o, "a", d.a);
  readDouble(r, o, "alpha", d.alpha);
  readDouble(r, o, "d", d.d);
  readDouble(r, o, "theta_offset", d.theta_offset);
  if (const json* x = o.opt("sign")) d.sign = unitSign(r, *x, o.at("sign"));
  if (planar && (d.alpha != 0 || d.d != 0))
    r.fail(path, ": a planar model needs alpha = 0 and d = 0 (all axes parallel to z)");
  o.finish();
  return d;
}

void readJoint(JsonReader& r, const json& v, const std::string& path, RobotModel& m, std::set<std::string>& names) {
  JsonObject o(r, v, path);
  JointSpec s;
  s.name = readString(r, o.req("name"), o.at("name"));
  if (s.name.empty()) r.fail(o.at("name"), ": empty");
  if (!names.insert(s.name).second) r.fail(o.at("name"), ": joint name '" + s.name + "' used twice");
  readBool(r, o, "continuous", s.continuous);
  readDouble(r, o, "lower", s.lower);  // absent: unbounded (JSON has no infinity)
  readDouble(r, o, "upper", s.upper);
  if (!s.continuous && s.lower > s.upper)
    r.fail(path, ": lower limit " + text::num(s.lower) + " > upper limit " + text::num(s.upper));
  if (const json* x = o.opt("velocity")) s.velocity = positive(r, *x, o.at("velocity"));
  const DHRow d = readDh(r, o.req("dh"), o.at("dh"), m.planar);
  // A general (URDF) joint: theta from dh, then the fixed link transform (RobotModel::link).
  if (const json* x = o.opt("link")) {
    if (m.planar) r.fail(o.at("link"), ": a planar model has DH rows only");
    if (d.a != 0 || d.alpha != 0 || d.d != 0) r.fail(o.at("link"), ": give dh a, alpha, d or a link transform, not both");
    if (m.dh.size() != m.link.size()) r.fail(o.at("link"), ": every joint or none has a link transform");
    m.link.push_back(readFrame(r, *x, o.at("link")));
  } else if (!m.link.empty()) {
    r.fail(path, ": missing link: every joint or none has a link transform");
  }
  o.finish();
  m.dh.push_back(d);
  m.joints.push_back(s);
}

RobotModel readRobot(JsonReader& r, const json& j) {
  JsonObject o(r, j, "");
  const std::string schema = readString(r, o.req("schema"), "schema");
  if (schema != kSchema) r.fail("schema", ": '" + schema + "' is not supported (expected '" + kSchema + "')");
  RobotModel m;
  m.id = readString(r, o.req("id"), "id");
  if (m.id.empty()) r.fail("id", ": empty");
  m.name = m.id;
  readString(r, o, "name", m.name);
  readBool(r, o, "planar", m.planar);
  readString(r, o, "source", m.source);
  if (const json* x = o.opt("mount")) m.mount = readFrame(r, *x, "mount");
  if (const json* x = o.opt("tool")) m.tool = readFrame(r, *x, "tool");

  const json& js = readArray(r, o.req("joints"), "joints");
  if (js.empty()) r.fail("joints", ": the chain has no joints");
  if (js.size() > static_cast<size_t>(kMaxArmDof))
    r.fail("joints", ": " + std::to_string(js.size()) + " joints, at most " + std::to_string(kMaxArmDof) +
                         " are supported");
  std::set<std::string> names;
  for (size_t i = 0; i < js.size(); ++i) readJoint(r, js[i], idx("joints", i), m, names);
  if (const json* x = o.opt("links")) {
    const json& ls = readArray(r, *x, "links");
    if (ls.size() != js.size())
      r.fail("links", ": " + std::to_string(ls.size()) + " links for " + std::to_string(js.size()) + " joints");
    for (size_t i = 0; i < ls.size(); ++i) {
      JsonObject l(r, ls[i], idx("links", i));
      m.link_width.push_back(positive(r, l.req("width"), l.at("width")));
      l.finish();
    }
  } else if (m.planar) {
    m.link_width.assign(m.dh.size(), 0.04);  // same default as RobotModel::planarChain
  }
  if (const json* x = o.opt("hardware")) m.hardware = readHardware(r, *x, "hardware", m.dof());
  o.finish();
  validate(m, r.source());
  return m;
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

RobotModel parseRobotModel(const json& j, const std::string& where) {
  JsonReader r(where, robotPolicy());
  return readRobot(r, j);
}

json robotModelToJson(const RobotModel& m) {
  json j;
  j["schema"] = kSchema;
  j["id"] = m.id;
  j["name"] = m.name;
  j["planar"] = m.planar;
  if (!m.source.empty()) j["source"] = m.source;
  j["mount"] = frameToJson(m.mount);
  j["tool"] = frameToJson(m.tool);
  json joints = json::array();
  for (int i = 0; i < m.dof(); ++i) {
    const DHRow& r = m.dh[i];
    const JointSpec& s = m.joints[i];
    json o;
    o["name"] = s.name;
    o["dh"] = {{"a", r.a}, {"alpha", r.alpha}, {"d", r.d}, {"theta_offset", r.theta_offset},
               {"sign", r.sign}};
    if (!m.link.empty()) o["link"] = frameToJson(m.link[i]);
    // JSON has no infinity: an absent limit means unbounded.
    if (std::isfinite(s.lower)) o["lower"] = s.lower;
    if (std::isfinite(s.upper)) o["upper"] = s.upper;
    if (std::isfinite(s.velocity)) o["velocity"] = s.velocity;
    o["continuous"] = s.continuous;
    joints.push_back(o);
  }
  j["joints"] = joints;
  if (!m.link_width.empty()) {
    json links = json::array();
    for (double w : m.link_width) links.push_back({{"width", w}});
    j["links"] = links;
  }
  if (m.hardware) {
    const HardwareMap& h = *m.hardware;
    j["hardware"] = {{"robot", h.robot}, {"arm_prefix", h.arm_prefix}, {"joint_map", h.joint_map},
                     {"sign", h.sign},   {"offset", h.offset},         {"fixed", h.fixed},
                     {"plane", frameToJson(h.plane)}, {"note", h.note}};
    if (!h.base_link.empty()) j["hardware"]["base_link"] = h.base_link;
    if (!h.tip_link.empty()) j["hardware"]["tip_link"] = h.tip_link;
  }
  return j;
}

std::vector<std::string> knownRobots() {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(robotsDir(), ec))
    if (e.is_regular_file() && e.path().extension() == ".json") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

RobotModel loadRobotModel(const std::string& idOrPath) {
  if (isUrdfPath(idOrPath)) return importUrdf(idOrPath);
  const bool byPath = idOrPath.find('/') != std::string::npos ||
                      (idOrPath.size() > 5 && idOrPath.ends_with(".json"));
  std::string path = idOrPath;
  if (!byPath) {
    const std::string dir = robotsDir();
    path = dir + "/" + idOrPath + ".json";
    std::error_code ec;
    // A missing folder is an install problem, not a typo in the scene: say which.
    if (!std::filesystem::is_directory(dir, ec))
      throw Error("robot id '" + idOrPath + "': the robots directory " + dir +
                  " does not exist (set DAL_ROBOTS_DIR to the folder of the robot files)");
    if (!std::filesystem::is_regular_file(path)) {
      std::string list;
      for (const auto& id : knownRobots()) list += (list.empty() ? "" : ", ") + id;
      throw Error("unknown robot id '" + idOrPath + "' (known in " + dir + ": " +
                  (list.empty() ? "none" : list) + ")");
    }
  }
  JsonReader r(path, robotPolicy());
  const json j = parseJsonText(readFile(path), r);
  RobotModel m = readRobot(r, j);
  if (!byPath && m.id != idOrPath)
    r.fail("id", ": '" + m.id + "' does not match the file name '" + stem(path) + "'");
  return m;
}

}  // namespace dal
