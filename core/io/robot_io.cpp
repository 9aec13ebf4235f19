#include "core/io/robot_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/io/atomic_file.h"
#include "core/io/nesting.h"
#include "core/io/urdf_io.h"

namespace dal {

namespace {

using nlohmann::json;
constexpr const char* kSchema = "dualarm-lab/robot/1";

/// Context of one JSON value: the file (or caller's label) and the JSON pointer path.
struct At {
  const std::string& where;
  std::string path;
  At operator/(const std::string& key) const { return {where, path + "/" + key}; }
  At operator/(size_t i) const { return {where, path + "/" + std::to_string(i)}; }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(where + ": " + (path.empty() ? "/" : path) + ": " + what);
  }
};

std::string typeName(const json& v) { return v.type_name(); }

/// Rejects misspelt keys: a typo would otherwise silently fall back to a default.
void checkKeys(const json& obj, const At& at, std::initializer_list<const char*> allowed) {
  if (!obj.is_object()) at.fail("expected an object, found " + typeName(obj));
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& k = it.key();
    if (k == "note" || k == "source" || k == "comment") continue;
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) ==
        allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      (at / k).fail("unknown key (expected one of: " + list + ")");
    }
  }
}

double number(const json& obj, const At& at, const char* key, std::optional<double> dflt = {}) {
  if (!obj.contains(key)) {
    if (dflt) return *dflt;
    (at / key).fail("missing (a number is required)");
  }
  const json& v = obj.at(key);
  if (!v.is_number()) (at / key).fail("expected a number, found " + typeName(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) (at / key).fail("not a finite number");
  return x;
}

std::string text(const json& obj, const At& at, const char* key, std::optional<std::string> dflt = {}) {
  if (!obj.contains(key)) {
    if (dflt) return *dflt;
    (at / key).fail("missing (a string is required)");
  }
  const json& v = obj.at(key);
  if (!v.is_string()) (at / key).fail("expected a string, found " + typeName(v));
  return v.get<std::string>();
}

bool boolean(const json& obj, const At& at, const char* key, bool dflt) {
  if (!obj.contains(key)) return dflt;
  const json& v = obj.at(key);
  if (!v.is_boolean()) (at / key).fail("expected true or false, found " + typeName(v));
  return v.get<bool>();
}

std::vector<double> numbers(const json& v, const At& at, int expected_size = -1) {
  if (!v.is_array()) at.fail("expected an array of numbers, found " + typeName(v));
  if (expected_size >= 0 && static_cast<int>(v.size()) != expected_size)
    at.fail("expected " + std::to_string(expected_size) + " numbers, found " +
            std::to_string(v.size()));
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) (at / i).fail("expected a number, found " + typeName(v[i]));
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) (at / i).fail("not a finite number");
    out.push_back(x);
  }
  return out;
}

/// URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rpyRotation(const std::vector<double>& r) {
  return (Eigen::AngleAxisd(r[2], Vec3::UnitZ()) * Eigen::AngleAxisd(r[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(r[0], Vec3::UnitX()))
      .toRotationMatrix();
}

/// xyz, then rpy (or an exact rotation matrix).
Pose parseFrame(const json& v, const At& at) {
  checkKeys(v, at, {"xyz", "rpy", "rotation"});
  Pose T = Pose::Identity();
  if (v.contains("xyz")) {
    const auto p = numbers(v["xyz"], at / "xyz", 3);
    T.translation() = Vec3(p[0], p[1], p[2]);
  }
  if (v.contains("rpy") && v.contains("rotation"))
    at.fail("give either rpy or rotation, not both");
  if (v.contains("rpy")) T.linear() = rpyRotation(numbers(v["rpy"], at / "rpy", 3));
  if (v.contains("rotation")) {
    // Row-major 3x3, written when rpy would not reproduce the matrix bit for bit.
    const auto r = numbers(v["rotation"], at / "rotation", 9);
    Mat3 R;
    R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    if ((R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0)
      (at / "rotation").fail("not a rotation matrix");
    T.linear() = R;
  }
  return T;
}

json frameToJson(const Pose& T) {
  const Mat3 R = T.linear();
  // Inverse of Rz Ry Rx; pitch from the bottom-left entry.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: put the whole rotation about z
    roll = 0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  const Vec3 p = T.translation();
  if (rpyRotation({roll, pitch, yaw}) == R)
    return {{"xyz", {p.x(), p.y(), p.z()}}, {"rpy", {roll, pitch, yaw}}};
  // rpy would change the matrix in the last bit: write it exactly, so files round-trip.
  return {{"xyz", {p.x(), p.y(), p.z()}},
          {"rotation", {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)}}};
}

HardwareMap parseHardware(const json& v, const At& at, int dof) {
  checkKeys(v, at, {"robot", "base_link", "tip_link", "arm_prefix", "joint_map", "sign", "offset", "fixed", "plane"});
  HardwareMap h;
  h.robot = text(v, at, "robot");
  h.base_link = text(v, at, "base_link", std::string());
  h.tip_link = text(v, at, "tip_link", std::string());
  h.arm_prefix = text(v, at, "arm_prefix", std::string());
  h.note = text(v, at, "note", std::string());
  if (!v.contains("fixed")) (at / "fixed").fail("missing (the full robot's joint values)");
  h.fixed = numbers(v["fixed"], at / "fixed");
  if (h.fixed.empty()) (at / "fixed").fail("empty: the full robot has no joints");
  if (!v.contains("joint_map")) (at / "joint_map").fail("missing");
  const auto map = numbers(v["joint_map"], at / "joint_map", dof);
  std::set<int> seen;
  for (size_t i = 0; i < map.size(); ++i) {
    const int k = static_cast<int>(map[i]);
    if (k != map[i] || k < 0 || k >= static_cast<int>(h.fixed.size()))
      (at / "joint_map" / i)
          .fail("joint index " + std::to_string(map[i]) + " is not an integer in [0, " +
                std::to_string(h.fixed.size() - 1) + "]");
    if (!seen.insert(k).second)
      (at / "joint_map" / i).fail("full-robot joint " + std::to_string(k) + " mapped twice");
    h.joint_map.push_back(k);
  }
  h.sign = v.contains("sign") ? numbers(v["sign"], at / "sign", dof) : std::vector<double>(dof, 1.0);
  for (size_t i = 0; i < h.sign.size(); ++i)
    if (h.sign[i] != 1.0 && h.sign[i] != -1.0) (at / "sign" / i).fail("must be +1 or -1");
  h.offset = v.contains("offset") ? numbers(v["offset"], at / "offset", dof)
                                  : std::vector<double>(dof, 0.0);
  if (v.contains("plane")) h.plane = parseFrame(v["plane"], at / "plane");
  return h;
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

RobotModel parseRobotModel(const json& j, const std::string& where) {
  const At root{where, ""};
  checkKeys(j, root, {"schema", "id", "name", "planar", "mount", "tool", "joints", "links", "hardware"});
  const std::string schema = text(j, root, "schema");
  if (schema != kSchema)
    (root / "schema").fail("'" + schema + "' is not supported (expected '" + kSchema + "')");
  RobotModel m;
  m.id = text(j, root, "id");
  if (m.id.empty()) (root / "id").fail("empty");
  m.name = text(j, root, "name", m.id);
  m.planar = boolean(j, root, "planar", false);
  m.source = text(j, root, "source", std::string());
  if (j.contains("mount")) m.mount = parseFrame(j["mount"], root / "mount");
  if (j.contains("tool")) m.tool = parseFrame(j["tool"], root / "tool");

  if (!j.contains("joints")) (root / "joints").fail("missing");
  const json& js = j["joints"];
  const At aj = root / "joints";
  if (!js.is_array()) aj.fail("expected an array, found " + typeName(js));
  if (js.empty()) aj.fail("the chain has no joints");
  if (js.size() > static_cast<size_t>(kMaxArmDof))
    aj.fail(std::to_string(js.size()) + " joints, at most " + std::to_string(kMaxArmDof) +
            " are supported");
  std::set<std::string> names;
  for (size_t i = 0; i < js.size(); ++i) {
    const At a = aj / i;
    checkKeys(js[i], a, {"name", "dh", "link", "lower", "upper", "velocity", "continuous"});
    JointSpec s;
    s.name = text(js[i], a, "name");
    if (s.name.empty()) (a / "name").fail("empty");
    if (!names.insert(s.name).second) (a / "name").fail("joint name '" + s.name + "' used twice");
    s.continuous = boolean(js[i], a, "continuous", false);
    const double inf = std::numeric_limits<double>::infinity();
    s.lower = number(js[i], a, "lower", -inf);
    s.upper = number(js[i], a, "upper", inf);
    if (!s.continuous && s.lower > s.upper)
      a.fail("lower limit " + std::to_string(s.lower) + " > upper limit " + std::to_string(s.upper));
    s.velocity = number(js[i], a, "velocity", inf);
    if (!(s.velocity > 0)) (a / "velocity").fail("must be > 0");
    if (!js[i].contains("dh")) (a / "dh").fail("missing");
    const json& d = js[i]["dh"];
    const At ad = a / "dh";
    checkKeys(d, ad, {"a", "alpha", "d", "theta_offset", "sign"});
    DHRow r;
    r.a = number(d, ad, "a", 0.0);
    r.alpha = number(d, ad, "alpha", 0.0);
    r.d = number(d, ad, "d", 0.0);
    r.theta_offset = number(d, ad, "theta_offset", 0.0);
    r.sign = number(d, ad, "sign", 1.0);
    if (r.sign != 1.0 && r.sign != -1.0) (ad / "sign").fail("must be +1 or -1");
    if (m.planar && (r.alpha != 0 || r.d != 0))
      ad.fail("a planar model needs alpha = 0 and d = 0 (all axes parallel to z)");
    // A general (URDF) joint: theta from dh, then the fixed link transform (RobotModel::link).
    if (js[i].contains("link")) {
      if (m.planar) (a / "link").fail("a planar model has DH rows only");
      if (r.a != 0 || r.alpha != 0 || r.d != 0) (a / "link").fail("give dh a, alpha, d or a link transform, not both");
      if (i != m.link.size()) (a / "link").fail("every joint or none has a link transform");
      m.link.push_back(parseFrame(js[i]["link"], a / "link"));
    } else if (!m.link.empty()) {
      a.fail("missing link: every joint or none has a link transform");
    }
    m.dh.push_back(r);
    m.joints.push_back(s);
  }
  if (j.contains("links")) {
    const At al = root / "links";
    const json& ls = j["links"];
    if (!ls.is_array()) al.fail("expected an array, found " + typeName(ls));
    if (ls.size() != js.size())
      al.fail(std::to_string(ls.size()) + " links for " + std::to_string(js.size()) + " joints");
    for (size_t i = 0; i < ls.size(); ++i) {
      checkKeys(ls[i], al / i, {"width"});
      const double w = number(ls[i], al / i, "width");
      if (!(w > 0)) (al / i / "width").fail("must be > 0");
      m.link_width.push_back(w);
    }
  } else if (m.planar) {
    m.link_width.assign(m.dh.size(), 0.04);  // same default as RobotModel::planarChain
  }
  if (j.contains("hardware")) m.hardware = parseHardware(j["hardware"], root / "hardware", m.dof());
  validate(m, where);
  return m;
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
  const std::string text = readFile(path);
  checkJsonNesting(text, path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // Turn nlohmann's byte offset into a line and column.
    const size_t at = std::min(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + at, '\n');
    const auto nl = text.rfind('\n', at == 0 ? 0 : at - 1);
    const size_t col = at - (nl == std::string::npos ? 0 : nl + 1) + 1;
    throw Error(path + ":" + std::to_string(line) + ":" + std::to_string(col) +
                ": invalid JSON: " + e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw Error(path + ": invalid JSON: " + e.what());
  }
  RobotModel m = parseRobotModel(j, path);
  if (!byPath && m.id != idOrPath)
    throw Error(path + ": /id: '" + m.id + "' does not match the file name '" + stem(path) + "'");
  return m;
}

}  // namespace dal
