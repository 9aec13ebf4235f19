#include "core/world/world_impl.h"

// Contacts and surface distances in the world (the links, the held object, the obstacles),
// found from the same convex distances the obstacle task uses; building and moving the
// world is world.cpp's.
#include <box2d/b2_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dal {

using namespace world_detail;
using namespace convex;

void World::refreshContacts() {
  // A hand move is not a collision of the run: the pairs are recomputed where the bodies now
  // are, but the bookkeeping the next step compares against (and the event count) is kept.
  Impl& w = *impl_;
  const auto touching = w.touching, was = w.was_touching;
  const auto arm_touching = w.arm_touching, arm_was = w.arm_was_touching;
  const int events = contact_events_;
  collectContacts(false);
  w.touching = touching;
  w.was_touching = was;
  w.arm_touching = arm_touching;
  w.arm_was_touching = arm_was;
  contact_events_ = events;
}

void World::collectContacts(bool stepped) {
  Impl& w = *impl_;
  if (!w.planar) return;
  const int nlinks = w.linkCount();
  // Touching pairs: Box2D's own contacts (movable obstacles; only current after its step) ...
  w.was_touching = w.touching;
  w.touching.fill(0);
  for (b2Contact* c = stepped ? w.world->GetContactList() : nullptr; c; c = c->GetNext()) {
    if (!c->IsTouching()) continue;
    uintptr_t ta = c->GetFixtureA()->GetUserData().pointer;
    uintptr_t tb = c->GetFixtureB()->GetUserData().pointer;
    if (tagKind(ta) == kKindObstacle) std::swap(ta, tb);
    if (tagKind(tb) != kKindObstacle || tagKind(ta) == kKindObstacle) continue;  // obstacle-obstacle
    const int obstacle = tagIndex(tb);
    const int pair = tagKind(ta) == kKindLink
                         ? (w.link_offset[tagArm(ta)] + tagIndex(ta)) * kMaxObstacles + obstacle
                         : kMaxLinks * kMaxObstacles + obstacle;
    b2WorldManifold wm;
    c->GetWorldManifold(&wm);
    const int np = c->GetManifold()->pointCount;
    Vec2 p = Vec2::Zero();
    for (int k = 0; k < np; ++k) p += Vec2(wm.points[k].x, wm.points[k].y);
    w.touching[pair] = 1;
    w.contact_point[pair] = np > 0 ? Vec2(p / np) : w.obstacleCenter(obstacle);
  }
  // ... and explicit tests for the static ones, which Box2D never pairs with kinematic bodies
  // (and for every one between steps, when Box2D's list predates the move).
  if (w.synced) {
    for (int j = 0; j < w.obstacle_count; ++j) {
      if (w.obstacles[j].movable && stepped) continue;
      for (int g = 0; g < nlinks; ++g) {
        const int pair = g * kMaxObstacles + j;
        if (w.pair_distance[pair] <= 0) {
          w.touching[pair] = 1;
          w.contact_point[pair] = w.pair_point[pair];
        }
      }
      if (w.has_object) {
        const Convex ob = w.obstacleConvex(j), obj = w.objectConvex();
        Vec2 p;
        if (shapesTouch(obj, ob, ob.v[0], p)) {
          const int pair = kMaxLinks * kMaxObstacles + j;
          w.touching[pair] = 1;
          w.contact_point[pair] = p;
        }
      }
    }
  }
  // Links of the two arms: the same capsule distance as the obstacle task's, <= 0 touching.
  // Kinematic bodies never make Box2D contacts with each other, so this is the only test.
  w.arm_was_touching = w.arm_touching;
  w.arm_touching.fill(0);
  if (w.synced && w.arm_pairs) {
    for (int i = 0; i < w.dof[0]; ++i)
      for (int k = 0; k < w.dof[1]; ++k) {
        const Impl::LinkRec &la = w.links[w.link_offset[0] + i], &lb = w.links[w.link_offset[1] + k];
        Convex A, B;
        A.v[0] = la.a;
        A.v[1] = la.b;
        A.n = (la.b - la.a).norm() > 1e-12 ? 2 : 1;
        A.r = la.half_width;
        B.v[0] = lb.a;
        B.v[1] = lb.b;
        B.n = (lb.b - lb.a).norm() > 1e-12 ? 2 : 1;
        B.r = lb.half_width;
        // Capsules whose boxes (segment box grown by the radius) are apart cannot touch:
        // most link pairs end here, without Box2D's distance.
        const Vec2 loA = la.a.cwiseMin(la.b).array() - A.r, hiA = la.a.cwiseMax(la.b).array() + A.r;
        const Vec2 loB = lb.a.cwiseMin(lb.b).array() - B.r, hiB = lb.a.cwiseMax(lb.b).array() + B.r;
        if ((loA.array() > hiB.array()).any() || (loB.array() > hiA.array()).any()) continue;
        const PairDistance d = capsuleDistance(A, B, 0.5 * (lb.a + lb.b));
        if (d.distance > 0) continue;
        w.arm_touching[i * kMaxArmDof + k] = 1;
        w.arm_point[i * kMaxArmDof + k] = 0.5 * ((d.pa - A.r * d.normal) + (d.pb + B.r * d.normal));
      }
  }
  // Report in pair order (arm, link, obstacle; then the object), whatever Box2D's list order.
  contact_count_ = 0;
  auto report = [&](int pair, Contact::Body a, int arm, int link, int obstacle) {
    if (!w.touching[pair]) return;
    const bool began = !w.was_touching[pair];
    if (began) ++contact_events_;
    if (contact_count_ >= kMaxContacts) return;  // events still counted
    Contact& c = contacts_[contact_count_++];
    c.a = a;
    c.b = Contact::Body::Obstacle;
    c.b_arm = -1;
    c.a_arm = arm;
    c.a_index = link;
    c.b_index = obstacle;
    c.point = Vec3(w.contact_point[pair].x(), w.contact_point[pair].y(), 0.0);
    c.began = began;
  };
  for (int a = 0; a < w.arms; ++a)
    for (int i = 0; i < w.dof[a]; ++i)
      for (int j = 0; j < w.obstacle_count; ++j)
        report((w.link_offset[a] + i) * kMaxObstacles + j, Contact::Body::Link, a, i, j);
  if (w.has_object)
    for (int j = 0; j < w.obstacle_count; ++j)
      report(kMaxLinks * kMaxObstacles + j, Contact::Body::Object, -1, -1, j);
  for (int i = 0; i < w.dof[0] && w.arm_pairs; ++i)
    for (int k = 0; k < w.dof[1]; ++k) {
      const int pair = i * kMaxArmDof + k;
      if (!w.arm_touching[pair]) continue;
      const bool began = !w.arm_was_touching[pair];
      if (began) ++contact_events_;
      if (contact_count_ >= kMaxContacts) continue;
      Contact& c = contacts_[contact_count_++];
      c.a = c.b = Contact::Body::Link;
      c.a_arm = 0;
      c.a_index = i;
      c.b_arm = 1;
      c.b_index = k;
      c.point = Vec3(w.arm_point[pair].x(), w.arm_point[pair].y(), 0.0);
      c.began = began;
    }
}

// |w_a| of (5.4) per arm: the minimum over links and obstacles of the surface distance, with
// the closest point on the link's axis for the point Jacobian of (5.5).
void World::refreshDistances() {
  Impl& w = *impl_;
  closest_ = ObstacleDistance{};
  closest_arm_.fill(ObstacleDistance{});
  if (!w.planar || !w.synced) return;
  for (int j = 0; j < w.obstacle_count; ++j) {
    const Convex B = w.obstacleConvex(j);
    const Vec2 origin = w.obstacleCenter(j);
    for (int a = 0; a < w.arms; ++a) {
      for (int i = 0; i < w.dof[a]; ++i) {
        const Impl::LinkRec& l = w.links[w.link_offset[a] + i];
        Convex A;
        A.v[0] = l.a;
        A.v[1] = l.b;
        A.n = (l.b - l.a).norm() > 1e-12 ? 2 : 1;
        A.r = l.half_width;
        const PairDistance d = capsuleDistance(A, B, origin);
        const int pair = (w.link_offset[a] + i) * kMaxObstacles + j;
        w.pair_distance[pair] = d.distance;
        w.pair_point[pair] = 0.5 * ((d.pa - A.r * d.normal) + (d.pb + B.r * d.normal));
        ObstacleDistance& best = closest_arm_[a];
        if (best.valid && !(d.distance < best.distance)) continue;
        best.valid = true;
        best.obstacle = j;
        best.arm = a;
        best.link = i;
        best.distance = d.distance;
        best.point_axis = Vec3(d.pa.x(), d.pa.y(), 0.0);
        best.point_arm = Vec3(d.pa.x() - A.r * d.normal.x(), d.pa.y() - A.r * d.normal.y(), 0.0);
        best.point_obstacle = Vec3(d.pb.x() + B.r * d.normal.x(), d.pb.y() + B.r * d.normal.y(), 0.0);
        best.normal = Vec3(d.normal.x(), d.normal.y(), 0.0);
      }
    }
  }
  for (int a = 0; a < w.arms; ++a)
    if (closest_arm_[a].valid && (!closest_.valid || closest_arm_[a].distance < closest_.distance))
      closest_ = closest_arm_[a];
}

const ObstacleDistance& World::closestForArm(int arm) const {
  if (arm < 0 || arm >= int(closest_arm_.size()))
    throw Error("world: closestForArm(" + std::to_string(arm) + "): arm index out of range");
  return closest_arm_[arm];
}

const Contact& World::contact(int i) const {
  if (i < 0 || i >= contact_count_)
    throw Error("world: contact(" + std::to_string(i) + "): " + std::to_string(contact_count_) +
                " contacts this step");
  return contacts_[i];
}

}  // namespace dal
