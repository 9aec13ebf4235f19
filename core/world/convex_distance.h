#pragma once
// Distances between convex pieces in the plane, in double: a link (a segment swept by a
// disc), an obstacle (a disc or a box) and the held object. Box2D's GJK (float) finds the
// closest features; the distance is then measured on them in double, and a separating-axis
// test gives the depth when the cores overlap. The world's contacts and the obstacle task's
// distances (5.4-5.6) both come from here.
#include <Eigen/Core>
#include <array>

namespace dal::convex {

using Vec2 = Eigen::Vector2d;

/// A convex piece in double: a point (n = 1), a segment (n = 2) or a CCW polygon (n = 4),
/// swept by a disc of radius r.
struct Convex {
  std::array<Vec2, 4> v;
  int n = 0;
  double r = 0;
};

/// Signed distance between the surfaces of A (point or segment) and B.
struct PairDistance {
  double distance = 0;   ///< surface to surface; negative when penetrating
  Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();  ///< closest points on the cores (A's centre segment, B's core)
  Vec2 normal = Vec2::UnitX();  ///< unit, B -> A: direction in which moving A increases distance
};

/// Surface distance between a link capsule A and an obstacle B: b2Distance finds the closest
/// features, which are then measured in double. `origin` keeps the float coordinates small.
PairDistance capsuleDistance(const Convex& A, const Convex& B, const Vec2& origin);
/// Float touching test for the held object against a static obstacle (contacts only).
bool shapesTouch(const Convex& A, const Convex& B, const Vec2& origin, Vec2& point);
/// A rectangle of half extents (hx, hy) in the frame (c, angle), CCW.
void boxCorners(const Vec2& c, double angle, double hx, double hy, Convex& out);

}  // namespace dal::convex
