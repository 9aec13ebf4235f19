#pragma once
// Robot models from URDF files (urdfdom parses the XML): one serial chain between a base
// and a tip link, its revolute and continuous joints as general joints (RobotModel::link),
// fixed joints folded into the link transforms, limits from <limit>, visuals for the 3D view.
#include <string>
#include <vector>

#include "core/model/robot_model.h"

namespace dal {

/// The chain to take from a URDF tree. Empty base: the root link; empty tip: the single
/// leaf below the base with the most movable joints between them (several such leaves are
/// an error listing them).
struct UrdfChain {
  std::string base, tip;
};

/// True for a path ending in ".urdf" (any case).
bool isUrdfPath(const std::string& path);

/// Reads `path` and imports one chain (see parseUrdf). Throws dal::Error naming the file,
/// the element (link, joint) and the problem.
RobotModel importUrdf(const std::string& path, const UrdfChain& chain = {});

/// Imports from URDF text; `where` names the source in messages and `dir` is where mesh
/// file names are resolved from (empty: meshes are refused). Refuses: text urdfdom cannot
/// parse (not XML, no <robot>, a revolute joint without <limit>, ...), a link with two parent
/// joints (a loop), no chain from base to tip, prismatic / floating / planar / mimic joints
/// on the chain, non-finite or absurd numbers, more than kMaxArmDof movable joints, and a
/// mesh visual that cannot be read.
RobotModel parseUrdf(const std::string& xml, const std::string& where, const std::string& dir,
                     const UrdfChain& chain = {});

/// Links and joints of a URDF, for a chooser: every link name (sorted), and the chain the
/// defaults give (tip empty and `default_error` set when the default is ambiguous).
struct UrdfSummary {
  std::string robot;
  std::vector<std::string> links;
  std::string default_base, default_tip, default_error;
  /// Leaves as far from the root as the farthest (one: the default tip; several: the arms
  /// of a multi-arm robot such as Baxter), sorted by name.
  std::vector<std::string> arm_tips;
};
UrdfSummary summarizeUrdf(const std::string& path);

/// Every arm of a URDF: the default chain, or for a multi-arm robot one chain per arm tip
/// (UrdfSummary::arm_tips, in name order: left_* before right_*).
std::vector<RobotModel> importUrdfArms(const std::string& path);

/// File > Import robot (URDF): a new two-arm spatial scene on the URDF's chain (arms A and
/// B facing each other 1 m apart, holding their initial relative pose), or `current` with
/// its arm B (or a new second arm) replaced by the imported one: the full chain in a
/// spatial scene, the finder's best planar sub-chain in a planar one. Paths in the scene
/// are absolute. Throws dal::Error naming the file and problem; nothing is changed then.
struct Scene;
Scene sceneWithUrdfArm(const Scene& current, const std::string& urdf, const UrdfChain& chain, bool new_pair);

/// The full robot a hardware map names: a URDF chain (robot = path, base_link, tip_link)
/// or a robot model file / id.
RobotModel hardwareRobotModel(const HardwareMap& h);

}  // namespace dal
