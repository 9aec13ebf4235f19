#pragma once
// Robot models from URDF files (urdfdom parses the XML): one serial chain between a base
// and a tip link, its revolute and continuous joints as general joints (RobotModel::link),
// fixed joints folded into the link transforms, limits from <limit>, visuals for the 3D view.
#include <string>
#include <vector>

#include "core/model/robot_model.h"

namespace dal {

/// The chain to take from a URDF tree. Empty base: the root link; empty tip: the single
/// arm below the base with the most arm joints (see UrdfSummary::arm_tips; several such arms
/// are an error listing their tips).
struct UrdfChain {
  std::string base, tip;
};

/// How an import treats a <visual> whose mesh cannot be read (file missing, package not
/// found, not a mesh Assimp reads).
struct UrdfOptions {
  /// false: refuse the file, naming the link, the mesh and the path tried. true: go on
  /// without it (UrdfReport::skipped_visuals lists it) and draw the link's body as the
  /// cylinder from its joint to the next, as the 3D view draws a model without visuals.
  bool skip_unreadable_visuals = false;
};

/// Thrown for a <visual> whose mesh cannot be read: what skip_unreadable_visuals skips
/// (bad numbers in the URDF itself are refused always).
struct UnreadableVisualError : Error {
  using Error::Error;
};

/// What an import left out, for the caller to show.
struct UrdfReport {
  /// One line per visual left out: "file: link 'torso': mesh '...': file not found: <path> ...".
  std::vector<std::string> skipped_visuals;
  /// Movable joints not on the chain(s) in use, left alone: "head_pan (revolute)",
  /// "panda_finger_joint2 (prismatic, mimics panda_finger_joint1)".
  std::vector<std::string> off_chain;
};

/// True for a path ending in ".urdf" (any case).
bool isUrdfPath(const std::string& path);

/// Reads `path` and imports one chain (see parseUrdf). Throws dal::Error naming the file,
/// the element (link, joint) and the problem.
RobotModel importUrdf(const std::string& path, const UrdfChain& chain = {}, const UrdfOptions& options = {},
                      UrdfReport* report = nullptr);

/// Imports from URDF text; `where` names the source in messages and `dir` is where mesh
/// file names are resolved from (empty: meshes are refused). Refuses: text urdfdom cannot
/// parse (not XML, no <robot>, a revolute joint without <limit>, ...), a link with two parent
/// joints (a loop), no chain from base to tip, prismatic / floating / planar / mimic joints
/// on the chain (off it they are listed in `report` and left alone), non-finite or absurd
/// numbers, more than kMaxArmDof movable joints, and a mesh visual that cannot be read
/// (unless options.skip_unreadable_visuals).
RobotModel parseUrdf(const std::string& xml, const std::string& where, const std::string& dir,
                     const UrdfChain& chain = {}, const UrdfOptions& options = {}, UrdfReport* report = nullptr);

/// Links and joints of a URDF, for a chooser: every link name (sorted), and the chain the
/// defaults give (tip empty and `default_error` set when the default is ambiguous).
///
/// Arms: an arm joint is a revolute or continuous joint that mimics none. Leaves below the
/// base with the same arm joints (Baxter's gripper, hand_camera, hand_range, ... below one
/// wrist) are ends of one arm; its tip is the end reached from its last arm joint through
/// the most fixed joints (the tool frame makers put past the sensor frames), then the
/// farthest from that joint, then the first by name. A joint that is neither arm nor fixed
/// (a prismatic finger, a mimic joint) ends the tip's search: the hand before it is the tip.
struct UrdfSummary {
  std::string robot;
  std::vector<std::string> links;
  std::string default_base, default_tip, default_error;
  /// Tips of the arms with as many arm joints as the longest (one: the default tip;
  /// several: the arms of a multi-arm robot such as Baxter), sorted by name.
  std::vector<std::string> arm_tips;
  /// For each arm tip, the leaves that end its arm (sorted; the tip's own leaf among them).
  std::vector<std::vector<std::string>> arm_leaves;
};
UrdfSummary summarizeUrdf(const std::string& path);

/// Every arm of a URDF: the default chain, or for a multi-arm robot one chain per arm tip
/// (UrdfSummary::arm_tips, in name order: left_* before right_*). No two of them share a
/// joint (throws dal::Error naming it: a joint two arms share, such as a waist, cannot be
/// replayed as two arms). `report`: visuals left out, and the movable joints on no arm.
std::vector<RobotModel> importUrdfArms(const std::string& path, const UrdfOptions& options = {},
                                       UrdfReport* report = nullptr);

/// File > Import robot (URDF): a new two-arm spatial scene on the URDF's chain (arms A and
/// B facing each other 1 m apart, holding their initial relative pose), or `current` with
/// its arm B (or a new second arm) replaced by the imported one: the full chain in a
/// spatial scene, the finder's best planar sub-chain in a planar one. Paths in the scene
/// are absolute. Throws dal::Error naming the file and problem; nothing is changed then.
struct Scene;
/// `options`/`report` as for importUrdf (the visuals left out of the imported arm).
Scene sceneWithUrdfArm(const Scene& current, const std::string& urdf, const UrdfChain& chain, bool new_pair,
                       const UrdfOptions& options = {}, UrdfReport* report = nullptr);

/// The full robot a hardware map names: a URDF chain (robot = path, base_link, tip_link)
/// or a robot model file / id. Its visuals are not needed (it gives joint vectors and
/// limits), so a visual that cannot be read is left out silently.
RobotModel hardwareRobotModel(const HardwareMap& h);

}  // namespace dal
