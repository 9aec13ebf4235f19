#pragma once
// The hardware trajectory pipeline's last steps: resampling to the controller's rate, the
// limit check against the robot models, and the export that check guards, written in a
// format of the table (core/io/trajectory_io.h).
#include <string>
#include <vector>

#include "core/io/trajectory_io.h"

namespace dal {

/// Samples at rate_hz from t = 0 (the first point) to the last point, which is always
/// included. q is interpolated linearly; dq linearly when every point has it, otherwise by
/// central finite differences of the resampled q (one-sided at the ends).
Trajectory resample(const Trajectory& traj, double rate_hz);

/// Position (not for continuous joints) and velocity violations against the arms' limits;
/// the trajectory's joints must be the arms' joints in order. Velocity is dq when present,
/// else the backward difference of q. vel_tolerance is a fraction of each bound that is
/// tolerated (0.01 = 1 %), since finite differences of a bounded motion overshoot slightly.
std::vector<LimitViolation> checkLimits(const Trajectory& traj,
                                        const std::vector<RobotModel>& arms_in_order,
                                        double vel_tolerance);

/// Human-readable summary: count, then the first `max_listed` violations.
std::string describeViolations(const std::vector<LimitViolation>& v, size_t max_listed = 5);

/// Checks and writes `traj` in `format` to `path` atomically (csv: plus path + ".json").
/// With limit violations it throws dal::Error with the description and writes nothing,
/// unless `force`; then it writes, and `report` says the export was forced and why.
/// `report` also receives a one-line summary on success.
void exportTrajectory(const Trajectory& traj, const std::string& format, const std::string& path,
                      const std::vector<RobotModel>& arms, bool force, std::string& report,
                      double vel_tolerance = 0.01);

}  // namespace dal
