#pragma once
// Desired position and velocity of the master end-effector along a scene path.
#include "core/model/scene.h"

namespace dal {

/// p_d(t) and its derivative. Hold: p_d = path.to (the target the user drags).
void evaluatePath(const Path& path, double t, Vec3& p, Vec3& v);

}  // namespace dal
