#pragma once
// The world's state behind World (world.h), shared by its two files: world.cpp builds the
// Box2D world and moves it, world_contacts.cpp finds the contacts and distances in it.
#include <box2d/box2d.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "core/world/convex_distance.h"
#include "core/world/world.h"

namespace dal {

namespace world_detail {

using namespace convex;

constexpr int kMaxLinks = 2 * kMaxArmDof;
constexpr int kPairs = (kMaxLinks + 1) * kMaxObstacles;  // link-obstacle pairs + object-obstacle
constexpr uint16 kCatObstacle = 0x0001, kCatLink = 0x0002, kCatObject = 0x0004;
constexpr double kFriction = 0.3;
// A pushed obstacle slides on the table (top view, no gravity): damping stands in for floor
// friction, so an obstacle left alone comes to rest within about a second.
constexpr double kLinearDamping = 5.0, kAngularDamping = 5.0;

// Fixture user data: kind in the high byte, arm and index below.
enum Kind : uintptr_t { kKindObstacle = 1, kKindLink = 2, kKindObject = 3 };
inline uintptr_t tag(Kind k, int arm, int index) {
  return (uintptr_t(k) << 16) | (uintptr_t(arm & 0xff) << 8) | uintptr_t(index & 0xff);
}
inline Kind tagKind(uintptr_t t) { return Kind(t >> 16); }
inline int tagArm(uintptr_t t) { return int((t >> 8) & 0xff); }
inline int tagIndex(uintptr_t t) { return int(t & 0xff); }

}  // namespace world_detail

using namespace world_detail;

struct World::Impl {
  bool planar = false;
  std::unique_ptr<b2World> world;

  struct ObstacleRec {
    Shape shape = Shape::Circle;
    bool movable = false;
    double radius = 0, hx = 0, hy = 0;
    Vec2 center = Vec2::Zero();  // static ones: exact; movable ones: read from the body
    double angle = 0;
    b2Body* body = nullptr;
  };
  std::array<ObstacleRec, kMaxObstacles> obstacles;
  int obstacle_count = 0;

  int arms = 0;
  std::array<int, 2> dof{};
  std::array<int, 2> link_offset{};  // global link index = offset + link
  struct LinkRec {
    b2Body* body = nullptr;
    double half_width = 0;
    Vec2 a = Vec2::Zero(), b = Vec2::Zero();  // current centre segment (target)
    Vec2 target_p = Vec2::Zero();             // body origin = a
    double target_angle = 0;
  };
  std::array<LinkRec, kMaxLinks> links;

  bool has_object = false;
  HeldObject object;
  int master = 0;
  b2Body* object_body = nullptr;
  Vec2 object_p = Vec2::Zero();
  double object_angle = 0;

  bool synced = false;
  // Links of arm A against links of arm B: off when the arms move in different planes.
  bool arm_pairs = false;
  /// Movable obstacles exist (fixed when the world is built): Box2D then steps the bodies.
  bool anyMovable() const {
    for (int j = 0; j < obstacle_count; ++j)
      if (obstacles[j].movable) return true;
    return false;
  }
  std::array<uint8_t, kMaxArmDof * kMaxArmDof> arm_touching{}, arm_was_touching{};
  std::array<Vec2, kMaxArmDof * kMaxArmDof> arm_point;

  int linkCount() const { return arms ? link_offset[arms - 1] + dof[arms - 1] : 0; }

  // Touching state per pair (pair = global link * kMaxObstacles + obstacle; the object's
  // pairs follow the links'), this step and the previous one, and the contact point.
  std::array<uint8_t, kPairs> touching{}, was_touching{};
  std::array<Vec2, kPairs> contact_point;
  // Surface distance per link-obstacle pair, from the last refreshDistances.
  std::array<double, kMaxLinks * kMaxObstacles> pair_distance{};
  std::array<Vec2, kMaxLinks * kMaxObstacles> pair_point;

  Vec2 obstacleCenter(int i) const {
    const ObstacleRec& o = obstacles[i];
    if (!o.movable) return o.center;
    const b2Vec2 p = o.body->GetPosition();
    return Vec2(p.x, p.y);
  }
  double obstacleAngle(int i) const {
    const ObstacleRec& o = obstacles[i];
    return o.movable ? double(o.body->GetAngle()) : o.angle;
  }
  Convex obstacleConvex(int i) const {
    const ObstacleRec& o = obstacles[i];
    Convex c;
    if (o.shape == Shape::Circle) {
      c.n = 1;
      c.v[0] = obstacleCenter(i);
      c.r = o.radius;
    } else {
      boxCorners(obstacleCenter(i), obstacleAngle(i), o.hx, o.hy, c);
    }
    return c;
  }
  Convex objectConvex() const {
    Convex c;
    if (object.shape == Shape::Circle) {
      c.n = 1;
      c.v[0] = object_p;
      c.r = object.radius;
    } else {
      boxCorners(object_p, object_angle, 0.5 * object.width, 0.5 * object.height, c);
    }
    return c;
  }
};


}  // namespace dal
