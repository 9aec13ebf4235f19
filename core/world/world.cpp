#include "core/world/world_impl.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// Design choices (see design.md, "Known platform facts"):
//
// * Static obstacles. Box2D 2.4 makes no contacts between kinematic and static bodies, so a
//   link swept through a static obstacle would go unnoticed. Static obstacles stay Box2D
//   static bodies (they still stop movable obstacles), and their contacts with the links and
//   the held object are detected here, from the same surface-to-surface distances the
//   obstacle task uses. A heavy or jointed dynamic body was rejected: it would creep under
//   the solver's position correction, so a "fixed" obstacle would not stay exactly put.
//
// * Link motion. syncArms only records each link's target pose (and teleports on the very
//   first call). step(dt) gives every kinematic body the velocity that carries it from its
//   current pose to the target in dt, steps, and then snaps it onto the target. The solver
//   therefore sees the real link velocity and pushes movable obstacles with a sensible
//   impulse; the snap removes float integration drift. Box2D refreshes its contact list at
//   the start of Step, so contacts with movable obstacles lag the link pose by one step.
//
// * Distances. b2Distance (GJK, float) searches for the closest features; the metric is then
//   recomputed on those features in double, so distances and witness points are exact to
//   double rounding (float GJK alone was measured at 5e-7 m error near 1 m from the origin).
//   When the link's centre segment enters the obstacle's core the GJK distance is zero and a
//   separating-axis test gives the penetration depth instead: `distance` is then negative,
//   about -(depth + half width), and continuous with the separated case.

namespace dal {

using namespace world_detail;
using namespace convex;

namespace {

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

/// Box2D polygon for a box: the core is shrunk by the polygon skin so that the rounded
/// collision shape has the box's true side lengths (corners rounded by at most 1 cm).
b2PolygonShape boxShape(double hx, double hy) {
  const double r = std::min<double>(b2_polygonRadius, 0.25 * std::min(hx, hy));
  b2PolygonShape p;
  p.SetAsBox(float(hx - r), float(hy - r));
  p.m_radius = float(r);
  return p;
}

/// A circle of `radius` or a box of half sides hx, hy on `body`, with `fd`'s other settings
/// (an obstacle's, the held object's).
void attachShape(b2Body* body, Shape shape, double radius, double hx, double hy, b2FixtureDef fd) {
  b2CircleShape circle;
  b2PolygonShape box;
  if (shape == Shape::Circle) {
    circle.m_radius = float(radius);
    fd.shape = &circle;
  } else {
    box = boxShape(hx, hy);
    fd.shape = &box;
  }
  body->CreateFixture(&fd);
}

/// Two planar arms share a plane of motion unless both are sub-chains of one physical robot
/// (hardware maps of baxter_left and baxter_right: one torso frame) whose planes, parallel,
/// lie further apart along their normal than the links are wide.
bool shareAPlane(const RobotModel& a, const RobotModel& b) {
  if (!a.hardware || !b.hardware) return true;
  auto stem = [](const std::string& id) {
    for (const char* s : {"_left", "_right"})
      if (id.size() > std::strlen(s) && id.ends_with(s)) return id.substr(0, id.size() - std::strlen(s));
    return id;
  };
  const HardwareMap &ha = *a.hardware, &hb = *b.hardware;
  if (ha.robot == hb.robot || stem(ha.robot) != stem(hb.robot)) return true;
  const Vec3 na = ha.plane.linear().col(2), nb = hb.plane.linear().col(2);
  if (std::abs(na.dot(nb)) < 1 - 1e-9) return true;  // not parallel: they may cross
  const double gap = std::abs(na.dot(ha.plane.translation() - hb.plane.translation()));
  double width = 0;
  for (double x : a.link_width) width = std::max(width, 0.5 * x);
  for (double x : b.link_width) width = std::max(width, 0.5 * x);
  return gap <= 2 * width;
}

void requirePositive(double v, double min, const std::string& what) {
  if (!std::isfinite(v) || v < min)
    throw Error(what + " must be a finite number >= " + std::to_string(min) + " (got " +
                std::to_string(v) + ")");
}

}  // namespace

World::World(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.planar = scene.space() == Space::Planar;
  // A spatial scene has no planar contact world: every query reports nothing.
  if (!w.planar) return;

  if (scene.arms.size() > 2) throw Error("world: at most two arms are supported");
  if (scene.obstacles.size() > size_t(kMaxObstacles))
    throw Error("world: " + std::to_string(scene.obstacles.size()) + " obstacles, at most " +
                std::to_string(kMaxObstacles) + " are supported");
  if (!scene.arms.empty() && (scene.master < 0 || scene.master >= int(scene.arms.size())))
    throw Error("world: master arm index " + std::to_string(scene.master) + " out of range");

  w.world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));  // top view: no gravity
  w.world->SetAllowSleeping(false);  // pushed bodies must always answer a teleport or a push

  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    const std::string where = "world: obstacle " + std::to_string(i) +
                              (o.name.empty() ? "" : " '" + o.name + "'");
    if (!std::isfinite(o.center.x()) || !std::isfinite(o.center.y()) || !std::isfinite(o.angle))
      throw Error(where + ": centre and angle must be finite");
    Impl::ObstacleRec& r = w.obstacles[i];
    r.shape = o.shape;
    r.movable = o.movable;
    r.center = o.center.head<2>();
    r.angle = o.angle;
    if (o.shape == Shape::Circle) {
      requirePositive(o.radius, 0.005, where + ": radius");
      r.radius = o.radius;
    } else {
      requirePositive(o.width, 0.01, where + ": width");
      requirePositive(o.height, 0.01, where + ": height");
      r.hx = 0.5 * o.width;
      r.hy = 0.5 * o.height;
    }
    b2BodyDef bd;
    bd.type = o.movable ? b2_dynamicBody : b2_staticBody;
    bd.position.Set(float(o.center.x()), float(o.center.y()));
    bd.angle = float(o.angle);
    if (o.movable) {
      bd.linearDamping = kLinearDamping;
      bd.angularDamping = kAngularDamping;
    }
    r.body = w.world->CreateBody(&bd);
    if (o.movable) requirePositive(o.density, 1e-9, where + ": density");
    b2FixtureDef fd;
    fd.density = o.movable ? float(o.density) : 0.0f;
    fd.friction = kFriction;
    fd.filter.categoryBits = kCatObstacle;
    fd.filter.maskBits = kCatObstacle | kCatLink | kCatObject;
    fd.userData.pointer = tag(kKindObstacle, 0, int(i));
    attachShape(r.body, o.shape, o.radius, r.hx, r.hy, fd);
  }
  w.obstacle_count = int(scene.obstacles.size());

  w.arms = int(scene.arms.size());
  int offset = 0;
  for (int a = 0; a < w.arms; ++a) {
    const RobotModel& m = scene.arms[a].model;
    const std::string where = "world: arm " + std::to_string(a) + " '" + scene.arms[a].name + "'";
    if (m.dof() < 1 || m.dof() > kMaxArmDof)
      throw Error(where + ": " + std::to_string(m.dof()) + " links, 1.." +
                  std::to_string(kMaxArmDof) + " supported");
    if (int(m.link_width.size()) != m.dof())
      throw Error(where + ": " + std::to_string(m.link_width.size()) + " link widths for " +
                  std::to_string(m.dof()) + " links");
    w.dof[a] = m.dof();
    w.link_offset[a] = offset;
    for (int i = 0; i < m.dof(); ++i) {
      requirePositive(m.link_width[i], 0.005, where + ": link " + std::to_string(i) + " width");
      // Planar links: the xy distance between frame origins i and i+1 is |a_i|.
      const double L = std::abs(m.dh[i].a);
      if (!std::isfinite(L)) throw Error(where + ": link " + std::to_string(i) + " length is not finite");
      Impl::LinkRec& l = w.links[offset + i];
      l.half_width = 0.5 * m.link_width[i];
      b2BodyDef bd;
      bd.type = b2_kinematicBody;
      bd.enabled = false;  // until the first syncArms puts it somewhere meaningful
      l.body = w.world->CreateBody(&bd);
      // Rounded rectangle around the centre segment [0, L] on the body's x axis: a thin core
      // (half width s) swept by hw - s. Box2D needs a core with area; extending the core by s
      // past both joints keeps the shape within 2 mm of the true capsule everywhere.
      const double hw = l.half_width;
      const double s = std::min<double>(b2_linearSlop, 0.5 * hw);
      b2PolygonShape shape;
      shape.SetAsBox(float(0.5 * L + s), float(s), b2Vec2(float(0.5 * L), 0.0f), 0.0f);
      shape.m_radius = float(hw - s);
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.density = 0.0f;
      fd.friction = kFriction;
      fd.filter.categoryBits = kCatLink;
      fd.filter.maskBits = kCatObstacle;  // not each other, not the object they hold
      fd.userData.pointer = tag(kKindLink, a, i);
      l.body->CreateFixture(&fd);
    }
    offset += m.dof();
  }

  w.arm_pairs = w.arms == 2 && shareAPlane(scene.arms[0].model, scene.arms[1].model);

  if (scene.object && w.arms > 0) {
    w.has_object = true;
    w.object = *scene.object;
    w.master = scene.master;
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    bd.enabled = false;
    w.object_body = w.world->CreateBody(&bd);
    if (w.object.shape == Shape::Circle) {
      requirePositive(w.object.radius, 0.005, "world: held object radius");
    } else {
      requirePositive(w.object.width, 0.01, "world: held object width");
      requirePositive(w.object.height, 0.01, "world: held object height");
    }
    b2FixtureDef fd;
    fd.density = 0.0f;
    fd.friction = kFriction;
    fd.filter.categoryBits = kCatObject;
    fd.filter.maskBits = kCatObstacle;
    fd.userData.pointer = tag(kKindObject, 0, 0);
    attachShape(w.object_body, w.object.shape, w.object.radius, 0.5 * w.object.width, 0.5 * w.object.height, fd);
  }
  refreshDistances();
}

World::~World() = default;

void World::syncArms(const ChainData* chains, int arms) {
  Impl& w = *impl_;
  if (!w.planar) return;
  if (arms != w.arms)
    throw Error("world: syncArms got " + std::to_string(arms) + " chains for " +
                std::to_string(w.arms) + " arms");
  if (arms > 0 && !chains) throw Error("world: syncArms got no chain data");
  // Check everything before moving anything: a NaN pose must not reach Box2D's tree.
  for (int a = 0; a < arms; ++a) {
    if (chains[a].n != w.dof[a])
      throw Error("world: chain " + std::to_string(a) + " has " + std::to_string(chains[a].n) +
                  " joints, the arm has " + std::to_string(w.dof[a]));
    for (int i = 0; i <= chains[a].n; ++i)
      if (!chains[a].frames[i].matrix().allFinite())
        throw Error("world: arm " + std::to_string(a) + " frame " + std::to_string(i) +
                    " is not finite");
    if (!chains[a].ee.matrix().allFinite())
      throw Error("world: arm " + std::to_string(a) + " end-effector pose is not finite");
  }
  // The link bodies' poses only matter to Box2D (movable obstacles, or the first pose).
  const bool bodies = !w.synced || w.anyMovable();
  for (int a = 0; a < arms; ++a) {
    for (int i = 0; i < w.dof[a]; ++i) {
      Impl::LinkRec& l = w.links[w.link_offset[a] + i];
      l.a = chains[a].frames[i].translation().head<2>();
      l.b = chains[a].frames[i + 1].translation().head<2>();
      if (!bodies) continue;
      const Vec2 d = l.b - l.a;
      l.target_p = l.a;
      l.target_angle = d.norm() > 1e-12 ? std::atan2(d.y(), d.x())
                                        : planarAngle(chains[a].frames[i + 1]);
    }
  }
  if (w.has_object) {
    // Rigid grasp: centre at the end-effectors' midpoint, box along master -> slave.
    const Pose& Am = chains[w.master].ee;
    if (arms == 2) {
      const Pose& Bs = chains[1 - w.master].ee;
      const Vec2 pa = Am.translation().head<2>(), pb = Bs.translation().head<2>();
      w.object_p = 0.5 * (pa + pb);
      const Vec2 d = pb - pa;
      w.object_angle = d.norm() > 1e-12 ? std::atan2(d.y(), d.x()) : planarAngle(Am);
    } else {
      w.object_p = Am.translation().head<2>();
      w.object_angle = planarAngle(Am);
    }
  }
  if (!w.synced) {
    // First pose: teleport, there is no motion to give the bodies.
    for (int g = 0; g < w.linkCount(); ++g) {
      Impl::LinkRec& l = w.links[g];
      l.body->SetEnabled(true);
      l.body->SetTransform(b2Vec2(float(l.target_p.x()), float(l.target_p.y())), float(l.target_angle));
    }
    if (w.has_object) {
      w.object_body->SetEnabled(true);
      w.object_body->SetTransform(b2Vec2(float(w.object_p.x()), float(w.object_p.y())),
                                  float(w.object_angle));
    }
    w.synced = arms > 0;
  }
  refreshDistances();
}

namespace {
/// Velocity that carries a kinematic body from its pose to (p, angle) in dt.
void driveKinematic(b2Body* body, const Vec2& p, double angle, double dt) {
  const b2Vec2 c = body->GetPosition();
  body->SetLinearVelocity(b2Vec2(float((p.x() - c.x) / dt), float((p.y() - c.y) / dt)));
  body->SetAngularVelocity(float(wrapAngle(angle - body->GetAngle()) / dt));
}
void snapKinematic(b2Body* body, const Vec2& p, double angle) {
  body->SetTransform(b2Vec2(float(p.x()), float(p.y())), float(angle));
}
}  // namespace

void World::step(double dt) {
  Impl& w = *impl_;
  if (!std::isfinite(dt) || dt <= 0)
    throw Error("world: step needs a finite dt > 0 (got " + std::to_string(dt) + ")");
  if (!w.planar) return;
  const int nlinks = w.linkCount();
  // Only movable (dynamic) obstacles make Box2D's step, or the link and object bodies' poses
  // in it, matter: kinematic links make no contacts with static bodies nor with each other,
  // and every distance and contact below is computed from the links' own segments. Without
  // movable obstacles (fixed when the world is built) Box2D is left alone after the first
  // pose; its step, its profiling timers and the broad-phase updates of moving the bodies
  // were a tenth of a headless run.
  const bool dynamic = !w.synced || w.anyMovable();
  if (dynamic && w.synced) {
    for (int g = 0; g < nlinks; ++g) driveKinematic(w.links[g].body, w.links[g].target_p, w.links[g].target_angle, dt);
    if (w.has_object) driveKinematic(w.object_body, w.object_p, w.object_angle, dt);
  }
  if (dynamic) w.world->Step(float(dt), 8, 3);
  if (dynamic && w.synced) {
    for (int g = 0; g < nlinks; ++g) snapKinematic(w.links[g].body, w.links[g].target_p, w.links[g].target_angle);
    if (w.has_object) snapKinematic(w.object_body, w.object_p, w.object_angle);
  }
  refreshDistances();
  collectContacts(true);
}

bool World::armsShareAPlane() const { return impl_->arm_pairs; }

int World::obstacleCount() const { return impl_->planar ? impl_->obstacle_count : 0; }

namespace {
void checkObstacle(int i, int n) {
  if (i < 0 || i >= n)
    throw Error("world: obstacle index " + std::to_string(i) + " out of range (" +
                std::to_string(n) + " obstacles)");
}
}  // namespace

Vec3 World::obstacleCenter(int i) const {
  checkObstacle(i, obstacleCount());
  const Vec2 c = impl_->obstacleCenter(i);
  return Vec3(c.x(), c.y(), 0.0);
}

double World::obstacleAngle(int i) const {
  checkObstacle(i, obstacleCount());
  return impl_->obstacleAngle(i);
}

void World::setObstacleCenter(int i, const Vec3& c) {
  checkObstacle(i, obstacleCount());
  if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
    throw Error("world: setObstacleCenter needs a finite centre");
  Impl::ObstacleRec& o = impl_->obstacles[i];
  o.center = c.head<2>();
  o.angle = impl_->obstacleAngle(i);
  o.body->SetTransform(b2Vec2(float(c.x()), float(c.y())), float(o.angle));
  o.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  o.body->SetAngularVelocity(0.0f);
  refreshDistances();
}

}  // namespace dal
