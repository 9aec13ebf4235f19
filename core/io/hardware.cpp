#include "core/io/hardware.h"

#include <algorithm>
#include <map>

#include "core/io/robot_io.h"
#include "core/io/urdf_io.h"

namespace dal {

std::vector<double> toHardwareJoints(const RobotModel& planar, const double* q_planar) {
  if (!planar.hardware)
    throw Error("robot '" + planar.id + "': no hardware map, it stands for no real robot");
  const HardwareMap& h = *planar.hardware;
  std::vector<double> full = h.fixed;
  for (size_t i = 0; i < h.joint_map.size(); ++i)
    full[h.joint_map[i]] = h.sign[i] * q_planar[i] + h.offset[i];
  return full;
}

namespace {

/// One physical robot being assembled from one or more planar arms.
struct Group {
  std::string robot;
  std::vector<size_t> arms;  ///< indices into the caller's arms, in joint order
};

std::string robotOf(const HardwareMap& h, const RobotModel& full) {
  if (isUrdfPath(h.robot)) return full.id;  // the URDF's robot name, not its path
  if (h.arm_prefix.empty()) return h.robot;
  std::string side = h.arm_prefix;
  if (side.ends_with("_")) side.pop_back();
  const std::string suffix = "_" + side;
  return h.robot.ends_with(suffix) ? h.robot.substr(0, h.robot.size() - suffix.size()) : h.robot;
}

}  // namespace

std::vector<Trajectory> hardwareTrajectories(const std::vector<double>& times,
                                             const std::vector<PlanarArmHistory>& arms,
                                             const std::string& scene,
                                             std::vector<std::vector<size_t>>* arms_of) {
  std::vector<Group> groups;
  std::vector<RobotModel> full(arms.size());
  for (size_t a = 0; a < arms.size(); ++a) {
    const RobotModel& m = arms[a].model;
    const std::string where = "arm " + std::to_string(a) + " ('" + m.id + "')";
    if (!m.hardware) throw Error(where + ": no hardware map, it stands for no real robot");
    const HardwareMap& h = *m.hardware;
    full[a] = hardwareRobotModel(h);
    if (static_cast<int>(h.fixed.size()) != full[a].dof())
      throw Error(where + ": hardware.fixed has " + std::to_string(h.fixed.size()) +
                  " values, robot '" + h.robot + "' has " + std::to_string(full[a].dof()) +
                  " joints");
    if (arms[a].q.size() != times.size())
      throw Error(where + ": " + std::to_string(arms[a].q.size()) + " rows of q for " +
                  std::to_string(times.size()) + " times");
    if (!arms[a].dq.empty() && arms[a].dq.size() != times.size())
      throw Error(where + ": " + std::to_string(arms[a].dq.size()) + " rows of dq for " +
                  std::to_string(times.size()) + " times");
    for (size_t k = 0; k < times.size(); ++k) {
      if (static_cast<int>(arms[a].q[k].size()) != m.dof())
        throw Error(where + ": row " + std::to_string(k) + " has " +
                    std::to_string(arms[a].q[k].size()) + " joint values, the arm has " +
                    std::to_string(m.dof()));
      if (!arms[a].dq.empty() && static_cast<int>(arms[a].dq[k].size()) != m.dof())
        throw Error(where + ": dq row " + std::to_string(k) + " has " +
                    std::to_string(arms[a].dq[k].size()) + " values, the arm has " +
                    std::to_string(m.dof()));
    }
    const std::string robot = robotOf(h, full[a]);
    auto g = std::find_if(groups.begin(), groups.end(), [&](const Group& x) {
      return !h.arm_prefix.empty() && x.robot == robot;
    });
    if (g == groups.end()) {
      groups.push_back({robot, {a}});
    } else {
      for (size_t b : g->arms)
        if (arms[b].model.hardware->arm_prefix == h.arm_prefix)
          throw Error(where + ": arm '" + h.arm_prefix + "' of robot '" + robot +
                      "' is already given by arm " + std::to_string(b));
      g->arms.push_back(a);
    }
  }

  std::vector<Trajectory> out;
  for (Group& g : groups) {
    std::sort(g.arms.begin(), g.arms.end(), [&](size_t x, size_t y) {
      return arms[x].model.hardware->arm_prefix < arms[y].model.hardware->arm_prefix;
    });
    Trajectory tr;
    tr.robot = g.robot;
    tr.scene = scene;
    for (size_t a : g.arms)
      for (const JointSpec& j : full[a].joints) tr.joint_names.push_back(j.name);
    const bool withVelocity = std::all_of(g.arms.begin(), g.arms.end(),
                                          [&](size_t a) { return !arms[a].dq.empty(); });
    for (size_t k = 0; k < times.size(); ++k) {
      TrajectoryPoint p;
      p.t = times[k];
      for (size_t a : g.arms) {
        const auto q = toHardwareJoints(arms[a].model, arms[a].q[k].data());
        p.q.insert(p.q.end(), q.begin(), q.end());
        if (withVelocity) {
          const HardwareMap& h = *arms[a].model.hardware;
          std::vector<double> dq(h.fixed.size(), 0.0);
          for (size_t i = 0; i < h.joint_map.size(); ++i)
            dq[h.joint_map[i]] = h.sign[i] * arms[a].dq[k][i];
          p.dq.insert(p.dq.end(), dq.begin(), dq.end());
        }
      }
      tr.points.push_back(std::move(p));
    }
    if (times.size() >= 2) {
      const double span = times.back() - times.front();
      if (span > 0) tr.rate_hz = (times.size() - 1) / span;
    }
    out.push_back(std::move(tr));
    if (arms_of) arms_of->push_back(g.arms);
  }
  return out;
}

}  // namespace dal
