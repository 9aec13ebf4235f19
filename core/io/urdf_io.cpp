#include "core/io/urdf_io.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include "core/io/atomic_file.h"
#include "core/io/robot_io.h"
#include "core/model/scene.h"

namespace dal {

namespace {

namespace fs = std::filesystem;

// Beyond these a number is a unit or typing mistake, not a robot: 100 m offsets, 100 rad
// (16 turns) limits, 1000 rad/s speeds, 10 m visuals.
constexpr double kMaxOffset = 100, kMaxAngle = 100, kMaxSpeed = 1000, kMaxVisual = 10;

/// Collects what urdfdom reports through console_bridge while it parses, so the error we
/// throw says what urdfdom found instead of it going to stderr.
class Capture : public console_bridge::OutputHandler {
 public:
  std::string text;
  void log(const std::string& t, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!text.empty()) text += "; ";
    text += t;
  }
};

urdf::ModelInterfaceSharedPtr parseWithMessages(const std::string& xml, std::string& messages) {
  static std::mutex mutex;  // console_bridge's handler is process-wide
  std::lock_guard<std::mutex> lock(mutex);
  Capture cap;
  console_bridge::useOutputHandler(&cap);
  urdf::ModelInterfaceSharedPtr m;
  try {
    // TinyXML (under urdfdom) reads up to three bytes past the end of the text when it ends
    // in the lead byte of a UTF-8 sequence (fuzz_urdf): NULs after the text keep that read
    // inside the buffer, and the first of them still ends the text.
    std::string padded = xml;
    padded.append(8, '\0');
    m = urdf::parseURDF(padded);
  } catch (const std::exception& e) {
    cap.text += (cap.text.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  messages = cap.text;
  return m;
}

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

Pose toPose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

void checkPose(const urdf::Pose& p, const std::string& what) {
  const double v[] = {p.position.x, p.position.y, p.position.z, p.rotation.x,
                      p.rotation.y, p.rotation.z, p.rotation.w};
  for (double x : v)
    if (!std::isfinite(x)) throw Error(what + ": <origin> is not finite");
  if (Vec3(p.position.x, p.position.y, p.position.z).norm() > kMaxOffset)
    throw Error(what + ": <origin> xyz is more than " + std::to_string(int(kMaxOffset)) +
                " m from its parent (absurd)");
}

/// A rotation taking z onto the unit axis a (exact identity for a = z, so DH-shaped URDFs
/// keep their numbers bit for bit).
Mat3 alignZ(const Vec3& a) {
  if (a == Vec3::UnitZ()) return Mat3::Identity();
  if (a == -Vec3::UnitZ()) return Vec3(1, -1, -1).asDiagonal();
  return Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), a).toRotationMatrix();
}

std::string jointWhat(const std::string& where, const urdf::Joint& j) {
  return where + ": joint " + inQuotes(j.name) + " (" + j.parent_link_name + " -> " + j.child_link_name + ")";
}

/// Every link's parent joint, refusing a link that is the child of two joints (a closed
/// loop, which URDF cannot describe and urdfdom does not report).
std::map<std::string, const urdf::Joint*> parentJoints(const urdf::ModelInterface& m, const std::string& where) {
  std::map<std::string, const urdf::Joint*> parent;
  for (const auto& [name, j] : m.joints_) {
    if (j->child_link_name == j->parent_link_name)
      throw Error(jointWhat(where, *j) + ": joins a link to itself (a loop)");
    auto [it, fresh] = parent.emplace(j->child_link_name, j.get());
    if (!fresh)
      throw Error(where + ": link " + inQuotes(j->child_link_name) + " is the child of two joints, " +
                  inQuotes(it->second->name) + " and " + inQuotes(name) +
                  " (a closed loop; a URDF describes a tree)");
  }
  return parent;
}

bool movable(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

/// A joint an arm chain is made of: revolute or continuous, driven on its own (a mimic
/// joint follows another and is no degree of freedom of the arm).
bool armJoint(const urdf::Joint& j) {
  return (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) && !j.mimic;
}

/// One arm below a base: its chosen tip and the leaves whose arm joints are its joints.
struct ArmEnds {
  std::string tip;
  int depth = 0;                     // arm joints from the base
  std::vector<std::string> leaves;   // sorted
};

/// The arms below `base`: leaves grouped by their last arm joint (in a tree that joint
/// fixes the whole sequence of arm joints from the base, so leaves sharing it share the
/// chain's movable joints), keeping only the arms with the most arm joints; sorted by tip.
/// Each tip is the link reached from the last arm joint by fixed joints only (a prismatic
/// finger or mimic joint stops it at the hand), chosen by most fixed joints, then farthest
/// from the joint, then name (UrdfSummary). Breadth first, no recursion: a fuzzed chain may
/// be very deep.
std::vector<ArmEnds> armsBelow(const urdf::ModelInterface& m, const std::string& base) {
  struct Node {
    std::string link;
    int depth = 0;
    const urdf::Joint* last_arm = nullptr;
    std::string tip;                   // end of the fixed-only run after last_arm
    int tip_fixed = 0;                 // fixed joints in that run
    Pose tip_pose = Pose::Identity();  // tip in the last arm joint's child frame
    bool blocked = false;              // a non-arm movable joint since last_arm
  };
  std::vector<Node> nodes{{base, 0, nullptr, base, 0, Pose::Identity(), false}};
  for (size_t k = 0; k < nodes.size(); ++k) {
    const urdf::LinkConstSharedPtr l = m.getLink(nodes[k].link);
    if (!l) continue;
    for (const auto& j : l->child_joints) {
      if (!j) continue;
      Node n = nodes[k];
      n.link = j->child_link_name;
      if (armJoint(*j)) {
        n.depth += 1;
        n.last_arm = j.get();
        n.tip = n.link;
        n.tip_fixed = 0;
        n.tip_pose = Pose::Identity();
        n.blocked = false;
      } else if (j->type == urdf::Joint::FIXED && !n.blocked) {
        n.tip = n.link;
        n.tip_fixed += 1;
        n.tip_pose = n.tip_pose * toPose(j->parent_to_joint_origin_transform);
      } else {
        n.blocked = true;
      }
      nodes.push_back(std::move(n));
    }
  }
  int best = -1;
  for (const Node& n : nodes) {
    const urdf::LinkConstSharedPtr l = m.getLink(n.link);
    if (l && l->child_joints.empty()) best = std::max(best, n.depth);
  }
  std::map<const urdf::Joint*, std::pair<ArmEnds, const Node*>> arms;  // by last arm joint
  for (const Node& n : nodes) {
    const urdf::LinkConstSharedPtr l = m.getLink(n.link);
    if (!l || !l->child_joints.empty() || n.depth != best) continue;
    auto& [arm, chosen] = arms[n.last_arm];
    arm.depth = n.depth;
    arm.leaves.push_back(n.link);
    auto key = [](const Node& x) { return std::tuple(x.tip_fixed, x.tip_pose.translation().norm()); };
    if (!chosen || key(n) > key(*chosen) || (key(n) == key(*chosen) && n.tip < chosen->tip)) chosen = &n;
  }
  std::vector<ArmEnds> out;
  for (auto& [j, ac] : arms) {
    ac.first.tip = ac.second->tip;
    std::sort(ac.first.leaves.begin(), ac.first.leaves.end());
    out.push_back(std::move(ac.first));
  }
  std::sort(out.begin(), out.end(), [](const ArmEnds& x, const ArmEnds& y) { return x.tip < y.tip; });
  return out;
}

std::string defaultTip(const urdf::ModelInterface& m, const std::string& base, const std::string& where) {
  const std::vector<ArmEnds> arms = armsBelow(m, base);
  if (arms.size() == 1) return arms.front().tip;
  std::string list;
  for (const auto& a : arms) list += (list.empty() ? "" : ", ") + a.tip;
  throw Error(where + ": base link " + inQuotes(base) + ": " + std::to_string(arms.size()) +
              " arms end equally far (" + std::to_string(arms.empty() ? 0 : arms.front().depth) +
              " arm joints): " + list + "; choose the tip link");
}

/// "name (prismatic, mimics other)": how a joint left off the chain is listed.
std::string describeJoint(const urdf::Joint& j) {
  std::string type = j.type == urdf::Joint::REVOLUTE     ? "revolute"
                     : j.type == urdf::Joint::CONTINUOUS ? "continuous"
                     : j.type == urdf::Joint::PRISMATIC  ? "prismatic"
                     : j.type == urdf::Joint::FLOATING   ? "floating"
                     : j.type == urdf::Joint::PLANAR     ? "planar"
                                                         : "unknown type";
  if (j.mimic) type += ", mimics " + j.mimic->joint_name;
  return j.name + " (" + type + ")";
}

/// "package://pkg/rest" is looked up as a directory named pkg at or above the URDF's
/// directory (or beside one), "file://" is a path, anything else is relative to the URDF.
/// A package found without the file is reported as the file missing, with the path tried.
std::string resolveMesh(const std::string& name, const std::string& dir, const std::string& what) {
  if (dir.empty()) throw UnreadableVisualError(what + ": mesh " + inQuotes(name) + ": no directory to find it from");
  if (name.rfind("file://", 0) == 0) return name.substr(7);
  if (name.rfind("package://", 0) == 0) {
    const std::string rest = name.substr(10);
    const size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash), file = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::error_code ec;
    std::vector<fs::path> found;  // package directories seen, nearest first
    for (fs::path p = fs::absolute(dir, ec); !p.empty(); p = p.parent_path()) {
      for (const fs::path& d : {p, p / pkg})
        if (d.filename() == pkg && fs::is_directory(d, ec)) {
          if (fs::exists(d / file, ec)) return (d / file).string();
          found.push_back(d);
        }
      if (p == p.parent_path()) break;
    }
    if (!found.empty())
      throw UnreadableVisualError(what + ": mesh " + inQuotes(name) + ": file not found: " +
                           (found.front() / file).lexically_normal().string() + " (package " + inQuotes(pkg) +
                           " found at " + found.front().lexically_normal().string() + ")");
    throw UnreadableVisualError(what + ": mesh " + inQuotes(name) + ": package " + inQuotes(pkg) +
                         " not found at or above " + dir);
  }
  return fs::path(name).is_absolute() ? name : (fs::path(dir) / name).string();
}

/// A mesh as its bounding cylinder (along the box's longest side), read through Assimp.
Visual meshCylinder(const std::string& file, const Vec3& scale, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw UnreadableVisualError(what + ": mesh file " + file + ": not found");
  Assimp::Importer imp;
  const aiScene* s = imp.ReadFile(file, aiProcess_Triangulate);
  if (!s || !s->mRootNode || s->mNumMeshes == 0)
    throw UnreadableVisualError(what + ": mesh file " + file + ": cannot be read (" +
                (imp.GetErrorString()[0] ? imp.GetErrorString() : "no meshes in it") + ")");
  Eigen::AlignedBox3d box;
  for (unsigned k = 0; k < s->mNumMeshes; ++k)
    for (unsigned v = 0; v < s->mMeshes[k]->mNumVertices; ++v) {
      const aiVector3D& p = s->mMeshes[k]->mVertices[v];
      box.extend(Vec3(p.x, p.y, p.z).cwiseProduct(scale));
    }
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite())
    throw UnreadableVisualError(what + ": mesh file " + file + ": has no finite vertices");
  const Vec3 size = box.sizes();
  int axis = 0;
  size.maxCoeff(&axis);
  Visual v;
  v.kind = Visual::Kind::Cylinder;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  v.size = Vec3::Constant(0.5 * std::hypot(size(a), size(b)));
  v.size.z() = size(axis);
  v.pose.translation() = box.center();
  Mat3 R;  // columns: two sides, then the long side as the cylinder's z
  R.col(0) = Vec3::Unit(a);
  R.col(1) = Vec3::Unit(b);
  R.col(2) = Vec3::Unit(axis);
  v.pose.linear() = R;
  v.mesh = file;
  return v;
}

Visual readVisual(const urdf::Visual& u, const std::string& dir, const std::string& what) {
  if (!u.geometry) throw Error(what + ": <visual> has no geometry");
  checkPose(u.origin, what + " <visual>");
  Visual v;
  auto need = [&](double x, const char* name) {
    if (!std::isfinite(x) || x < 0 || x > kMaxVisual)
      throw Error(what + ": <visual> " + name + " " + std::to_string(x) + " is not in [0, " +
                  std::to_string(int(kMaxVisual)) + "] m");
    return x;
  };
  switch (u.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& g = static_cast<const urdf::Box&>(*u.geometry);
      v.kind = Visual::Kind::Box;
      v.size = Vec3(need(g.dim.x, "box size"), need(g.dim.y, "box size"), need(g.dim.z, "box size"));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& g = static_cast<const urdf::Cylinder&>(*u.geometry);
      v.kind = Visual::Kind::Cylinder;
      v.size = Vec3(need(g.radius, "cylinder radius"), g.radius, need(g.length, "cylinder length"));
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& g = static_cast<const urdf::Sphere&>(*u.geometry);
      v.kind = Visual::Kind::Sphere;
      v.size = Vec3::Constant(need(g.radius, "sphere radius"));
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& g = static_cast<const urdf::Mesh&>(*u.geometry);
      const Vec3 scale(g.scale.x, g.scale.y, g.scale.z);
      if (!scale.allFinite() || scale.cwiseAbs().maxCoeff() > 1e3)
        throw Error(what + ": <mesh> scale is not finite or absurd");
      v = meshCylinder(resolveMesh(g.filename, dir, what), scale, what);
      break;
    }
  }
  v.pose = toPose(u.origin) * v.pose;
  if (u.material) {
    const auto& c = u.material->color;
    const Vec3 rgb(c.r, c.g, c.b);
    if (rgb.allFinite() && rgb.minCoeff() >= 0 && rgb.maxCoeff() <= 1 && !(rgb.isZero() && c.a == 0))
      v.rgb = rgb;
  }
  return v;
}

}  // namespace

bool isUrdfPath(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".urdf";
}

RobotModel parseUrdf(const std::string& xml, const std::string& where, const std::string& dir,
                     const UrdfChain& chain, const UrdfOptions& options, UrdfReport* report) {
  // TinyXML ends the text at a NUL byte: what follows one would be silently dropped.
  if (const size_t z = xml.find('\0'); z != std::string::npos)
    throw Error(where + ": a NUL byte at offset " + std::to_string(z) + ": a URDF is text");
  std::string messages;
  const urdf::ModelInterfaceSharedPtr um = parseWithMessages(xml, messages);
  if (!um || !um->getRoot())
    throw Error(where + ": not a valid URDF" + (messages.empty() ? "" : ": " + messages));
  const urdf::ModelInterface& u = *um;
  const auto parent = parentJoints(u, where);

  const std::string base = chain.base.empty() ? u.getRoot()->name : chain.base;
  if (!u.getLink(base)) throw Error(where + ": base link " + inQuotes(base) + ": no such <link>");
  const std::string tip = chain.tip.empty() ? defaultTip(u, base, where) : chain.tip;
  if (!u.getLink(tip)) throw Error(where + ": tip link " + inQuotes(tip) + ": no such <link>");

  // Joints from tip up to base; a loop or reaching the root first means no chain.
  std::vector<const urdf::Joint*> path;
  std::set<std::string> seen;
  for (std::string l = tip; l != base;) {
    if (!seen.insert(l).second) throw Error(where + ": link " + inQuotes(l) + " is on a loop of joints");
    const auto it = parent.find(l);
    if (it == parent.end())
      throw Error(where + ": no chain from base link " + inQuotes(base) + " to tip link " + inQuotes(tip) +
                  " (" + inQuotes(tip) + " is not below " + inQuotes(base) + ")");
    path.push_back(it->second);
    l = it->second->parent_link_name;
  }
  std::reverse(path.begin(), path.end());

  RobotModel m;
  m.id = u.getName().empty() ? fs::path(where).stem().string() : u.getName();
  m.name = m.id + " (URDF " + base + " -> " + tip + ")";
  m.planar = false;
  m.source = where + " (URDF, chain " + base + " -> " + tip + ")";

  // Walk down: P is the fixed transform since the last movable joint's child frame (or the
  // base link), R_prev the alignment of that joint's axis onto z.
  Pose P = Pose::Identity();
  Mat3 R_prev = Mat3::Identity();
  bool first = true;
  std::map<std::string, int> body;              // link -> chain body index
  body[base] = 0;
  for (const urdf::Joint* j : path) {
    const std::string what = jointWhat(where, *j);
    checkPose(j->parent_to_joint_origin_transform, what);
    P = P * toPose(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::FIXED:
        body[j->child_link_name] = m.dof();
        continue;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        break;
      case urdf::Joint::PRISMATIC:
        throw Error(what + ": a prismatic joint; only revolute and continuous joints are supported");
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
        throw Error(what + ": a floating or planar joint; only revolute and continuous joints are supported");
      default:
        throw Error(what + ": unknown joint type");
    }
    if (j->mimic)
      throw Error(what + ": mimics joint " + inQuotes(j->mimic->joint_name) +
                  "; coupled joints are not supported");
    Vec3 a(j->axis.x, j->axis.y, j->axis.z);
    if (!a.allFinite() || a.norm() < 1e-9) throw Error(what + ": <axis> is zero or not finite");
    a.normalize();
    if (m.dof() == kMaxArmDof)
      throw Error(where + ": more than " + std::to_string(kMaxArmDof) + " movable joints from " + base +
                  " to " + tip + ", at most " + std::to_string(kMaxArmDof) + " are supported");
    const Mat3 R = alignZ(a);
    Pose align = Pose::Identity();
    align.linear() = R;
    if (first) {
      m.mount = P * align;
      first = false;
    } else {
      Pose back = Pose::Identity();
      back.linear() = R_prev.transpose();
      m.link.push_back(back * P * align);
    }
    R_prev = R;
    P = Pose::Identity();

    JointSpec s;
    s.name = j->name;
    s.continuous = j->type == urdf::Joint::CONTINUOUS;
    if (!s.continuous && !j->limits) throw Error(what + ": a revolute joint needs <limit lower upper velocity>");
    if (j->limits) {
      const urdf::JointLimits& l = *j->limits;
      if (!std::isfinite(l.velocity) || !(l.velocity > 0) || l.velocity > kMaxSpeed)
        throw Error(what + ": <limit velocity> " + std::to_string(l.velocity) + " is not in (0, " +
                    std::to_string(int(kMaxSpeed)) + "] rad/s");
      s.velocity = l.velocity;
      if (!s.continuous) {
        if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || std::abs(l.lower) > kMaxAngle ||
            std::abs(l.upper) > kMaxAngle)
          throw Error(what + ": <limit> lower " + std::to_string(l.lower) + ", upper " + std::to_string(l.upper) +
                      ": not finite or beyond " + std::to_string(int(kMaxAngle)) + " rad (absurd)");
        if (l.lower > l.upper)
          throw Error(what + ": <limit> lower " + std::to_string(l.lower) + " > upper " + std::to_string(l.upper));
        s.lower = l.lower;
        s.upper = l.upper;
      }
    }
    m.dh.push_back(DHRow{});
    m.joints.push_back(s);
    body[j->child_link_name] = m.dof();
  }
  if (m.dof() == 0)
    throw Error(where + ": no revolute or continuous joint between " + inQuotes(base) + " and " + inQuotes(tip));
  Pose back = Pose::Identity();
  back.linear() = R_prev.transpose();
  m.link.push_back(back * P);  // last joint's frame -> the tip link (the flange); tool = identity

  // Visuals of the chain's links and of what hangs off them by fixed joints, each kept
  // relative to its chain frame: link pose at q = 0 against the frame at q = 0.
  std::vector<Pose> frame0(m.dof() + 1);
  frame0[0] = m.mount;
  for (int i = 0; i < m.dof(); ++i) frame0[i + 1] = frame0[i] * m.link[i];
  std::vector<std::pair<std::string, Pose>> todo;  // link, pose in the base link at q = 0
  {
    Pose T = Pose::Identity();
    todo.push_back({base, T});
    for (const urdf::Joint* j : path) {
      T = T * toPose(j->parent_to_joint_origin_transform);
      todo.push_back({j->child_link_name, T});
    }
  }
  std::set<std::string> onPath;
  for (const auto& [l, T] : todo) onPath.insert(l);
  std::set<int> stand_in;  // bodies that lost a visual
  for (size_t k = 0; k < todo.size(); ++k) {
    const auto [name, T] = todo[k];
    const urdf::LinkConstSharedPtr l = u.getLink(name);
    if (!l) continue;
    const int b = body.at(name);
    for (const auto& c : l->child_joints)  // fixed attachments (a gripper, a sensor)
      if (c && c->type == urdf::Joint::FIXED && !onPath.count(c->child_link_name) && todo.size() < 10000) {
        checkPose(c->parent_to_joint_origin_transform, jointWhat(where, *c));
        body[c->child_link_name] = b;
        todo.push_back({c->child_link_name, T * toPose(c->parent_to_joint_origin_transform)});
      }
    for (const auto& vis : l->visual_array) {
      if (!vis) continue;
      Visual v;
      try {
        v = readVisual(*vis, dir, where + ": link " + inQuotes(name));
      } catch (const UnreadableVisualError& e) {
        if (!options.skip_unreadable_visuals) throw;
        if (report) report->skipped_visuals.push_back(e.what());
        stand_in.insert(b);
        continue;
      }
      v.body = b;
      v.pose = frame0[b].inverse() * T * v.pose;
      m.visuals.push_back(v);
    }
  }
  // A body whose visual was left out is drawn as the view draws a chain without visuals: a
  // cylinder from the previous frame (the mount's base for body 0) to its own, radius as
  // there (3.5 % of the summed link offsets, within 12..45 mm).
  double reach = 0;
  for (int i = 0; i < m.dof(); ++i) reach += m.linkOffset(i).lpNorm<1>();
  const double radius = std::clamp(0.035 * reach, 0.012, 0.045);
  for (int b : stand_in) {
    const Vec3 from = (frame0[b].inverse() * (b == 0 ? Pose::Identity() : frame0[b - 1])).translation();
    if (from.norm() < 1e-9) continue;  // no length to draw (the tip link sits on its joint)
    Visual v;
    v.kind = Visual::Kind::Cylinder;
    v.body = b;
    v.size = Vec3(radius, radius, from.norm());
    v.pose.translation() = 0.5 * from;
    v.pose.linear() = alignZ(from.normalized());
    m.visuals.push_back(v);
  }
  if (report) {
    std::set<const urdf::Joint*> used(path.begin(), path.end());
    for (const auto& [jn, j] : u.joints_)
      if (movable(*j) && !used.count(j.get())) report->off_chain.push_back(describeJoint(*j));
  }
  validate(m, where);
  return m;
}

RobotModel importUrdf(const std::string& path, const UrdfChain& chain, const UrdfOptions& options,
                      UrdfReport* report) {
  const std::string xml = readFile(path);
  const std::string dir = fs::path(path).parent_path().string();
  return parseUrdf(xml, path, dir.empty() ? "." : dir, chain, options, report);
}

UrdfSummary summarizeUrdf(const std::string& path) {
  const std::string xml = readFile(path);
  // TinyXML ends the text at a NUL byte: what follows one would be silently dropped.
  if (const size_t z = xml.find('\0'); z != std::string::npos)
    throw Error(path + ": a NUL byte at offset " + std::to_string(z) + ": a URDF is text");
  std::string messages;
  const urdf::ModelInterfaceSharedPtr um = parseWithMessages(xml, messages);
  if (!um || !um->getRoot()) throw Error(path + ": not a valid URDF" + (messages.empty() ? "" : ": " + messages));
  parentJoints(*um, path);
  UrdfSummary s;
  s.robot = um->getName();
  for (const auto& [name, l] : um->links_) s.links.push_back(name);
  s.default_base = um->getRoot()->name;
  try {
    s.default_tip = defaultTip(*um, s.default_base, path);
  } catch (const Error& e) {
    s.default_error = e.what();
  }
  for (const ArmEnds& a : armsBelow(*um, s.default_base)) {
    s.arm_tips.push_back(a.tip);
    s.arm_leaves.push_back(a.leaves);
  }
  return s;
}

std::vector<RobotModel> importUrdfArms(const std::string& path, const UrdfOptions& options, UrdfReport* report) {
  const UrdfSummary s = summarizeUrdf(path);
  std::vector<UrdfReport> each(std::max<size_t>(s.arm_tips.size(), 1));
  std::vector<RobotModel> arms;
  if (s.arm_tips.size() <= 1) arms.push_back(importUrdf(path, {}, options, &each[0]));
  else
    for (size_t k = 0; k < s.arm_tips.size(); ++k) arms.push_back(importUrdf(path, {"", s.arm_tips[k]}, options, &each[k]));
  std::map<std::string, size_t> owner;  // joint -> arm
  for (size_t k = 0; k < arms.size(); ++k)
    for (const JointSpec& j : arms[k].joints)
      if (auto [it, fresh] = owner.emplace(j.name, k); !fresh)
        throw Error(path + ": joint " + inQuotes(j.name) + " is on the chains to both " + inQuotes(s.arm_tips[it->second]) +
                    " and " + inQuotes(s.arm_tips[k]) + "; a robot model holds each joint once, so these arms "
                    "cannot be driven as two");
  if (report) {
    // Visuals of the shared base appear in every arm: list each once.
    std::set<std::string> seen;
    for (const UrdfReport& r : each)
      for (const std::string& v : r.skipped_visuals)
        if (seen.insert(v).second) report->skipped_visuals.push_back(v);
    // Off every chain: off the first arm's and on no other.
    for (const std::string& j : each[0].off_chain)
      if (std::all_of(each.begin(), each.end(), [&](const UrdfReport& r) {
            return std::find(r.off_chain.begin(), r.off_chain.end(), j) != r.off_chain.end();
          }))
        report->off_chain.push_back(j);
  }
  return arms;
}

RobotModel hardwareRobotModel(const HardwareMap& h) {
  if (isUrdfPath(h.robot)) return importUrdf(h.robot, {h.base_link, h.tip_link}, {.skip_unreadable_visuals = true});
  return loadRobotModel(h.robot);
}

}  // namespace dal
