#pragma once
// Hardware-configured planar sub-chains of a spatial arm: with the other joints held, a set
// of joints whose axes are parallel moves the tool point in a plane normal to them, so the
// planar case studies can run on it and export to the real joint space (core/io/hardware.h).
#include <string>
#include <vector>

#include "core/model/robot_model.h"

namespace dal {

struct PlanarCandidate {
  std::vector<int> joints;  ///< full-robot joint indices, in chain order
  RobotModel model;         ///< the planar model, with its HardwareMap
  /// Largest distance along the common axis between a joint's frame origin and the tool
  /// point, m: 0 when the links move in one plane; otherwise they move in parallel planes
  /// and the planar links are their projections (the tool point stays exact either way).
  double plane_offset = 0;
  bool one_plane = false;
};

/// Every set of at least two joints whose axes are parallel (angle below angle_tol) at the
/// configuration `hold` (full joint values), with non-degenerate links between them. For
/// each parallel group: the joints lying in the tool point's plane (within dist_tol), and,
/// when that leaves some out, the whole group in parallel planes. Largest sets first,
/// one-plane sets before parallel-plane ones. `robot` is what the HardwareMap names (a
/// model id or a URDF path).
std::vector<PlanarCandidate> findPlanarSubchains(const RobotModel& full, const std::vector<double>& hold,
                                                 const std::string& robot, double angle_tol = 1e-9,
                                                 double dist_tol = 1e-9);

/// The planar model of the chosen joints with the others at `hold`: planar q_i is the full
/// joint's own angle (hardware sign 1, offset 0); the plane's z is the common axis, its y the
/// base z projected (x the base x when the axis is vertical), so planar "up" is up. Throws
/// dal::Error naming the joint when the axes are not parallel or a link has no length.
PlanarCandidate planarSubchain(const RobotModel& full, const std::vector<int>& joints,
                               const std::vector<double>& hold, const std::string& robot,
                               double angle_tol = 1e-9);

/// Joint values to hold a robot at when none are chosen: 0, or the nearest limit when 0 is
/// outside them.
std::vector<double> defaultHold(const RobotModel& full);

}  // namespace dal
