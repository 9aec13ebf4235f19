#pragma once
// Desired position and velocity of the master end-effector along a scene path.
#include "core/model/scene.h"

namespace dal {

/// p_d(t) and its derivative. Hold: p_d = path.to (the target the user drags).
/// Every path moves from its start time on: v at t = start_time is the velocity of the
/// motion that begins there (right derivative), zero only before it and after the end.
void evaluatePath(const Path& path, double t, Vec3& p, Vec3& v);

}  // namespace dal
