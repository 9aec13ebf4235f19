// The Box2D contact world: link-obstacle distances against closed-form geometry (the
// distance of the obstacle task, 5.4), contacts with static and movable obstacles, the
// per-arm closest pair, spatial scenes, determinism, penetration and bad input.
#include <QtTest>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "core/io/scene_io.h"
#include "core/kinematics/chain.h"
#include "core/model/scene.h"
#include "core/world/world.h"

// Counts operator new calls, to show the per-step calls do not allocate.
static std::atomic<long> g_news{0};
void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace dal;
using Vec2 = Eigen::Vector2d;

namespace {

constexpr double kHalfWidth = 0.02;  // planarChain's link width 0.04

// Two planar 3R arms facing each other across x = 0.
Scene twoArmScene() {
  Scene s;
  s.name = "world_test";
  for (int a = 0; a < 2; ++a) {
    ArmSpec arm;
    arm.name = a ? "B" : "A";
    arm.model = RobotModel::planarChain({0.4, 0.3, 0.2});
    arm.base = a ? planarPose(1.5, 0.0, M_PI) : planarPose(0.0, 0.0, 0.0);
    arm.q0 = {0.0, 0.0, 0.0};
    s.arms.push_back(arm);
  }
  return s;
}

Obstacle circle(double x, double y, double r, bool movable = false) {
  Obstacle o;
  o.name = "c";
  o.shape = Shape::Circle;
  o.center = Vec3(x, y, 0);
  o.radius = r;
  o.movable = movable;
  return o;
}

Obstacle box(double x, double y, double w, double h, double angle, bool movable = false) {
  Obstacle o;
  o.name = "b";
  o.shape = Shape::Box;
  o.center = Vec3(x, y, 0);
  o.width = w;
  o.height = h;
  o.angle = angle;
  o.movable = movable;
  return o;
}

struct Arms {
  std::array<ChainData, 2> chain;
  void set(const Scene& s, const std::array<std::array<double, 3>, 2>& q) {
    for (int a = 0; a < 2; ++a) forwardKinematics(s.arms[a].model, s.arms[a].base, q[a].data(), chain[a]);
  }
};

Vec2 xy(const Vec3& v) { return v.head<2>(); }

double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + t * e - p).norm();
}

bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto cr = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  return cr(b - a, c - a) * cr(b - a, d - a) < 0 && cr(d - c, a - c) * cr(d - c, b - c) < 0;
}

// Closed-form distance between segment [a, b] and a solid rectangle, or -1 if they meet.
double segmentBox(const Vec2& a, const Vec2& b, const Vec2& c, double angle, double hx, double hy) {
  const Eigen::Rotation2Dd R(angle);
  const Vec2 la = R.inverse() * (a - c), lb = R.inverse() * (b - c);
  auto inside = [&](const Vec2& p) { return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy; };
  const Vec2 k[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  if (inside(la) || inside(lb)) return -1;
  for (int i = 0; i < 4; ++i)
    if (segmentsCross(la, lb, k[i], k[(i + 1) % 4])) return -1;
  double d = 1e9;
  for (int i = 0; i < 4; ++i) {
    d = std::min(d, pointSegment(k[i], la, lb));
    d = std::min(d, pointSegment(la, k[i], k[(i + 1) % 4]));
    d = std::min(d, pointSegment(lb, k[i], k[(i + 1) % 4]));
  }
  return d;
}

Vec2 linkStart(const ChainData& c, int i) { return c.frames[i].translation().head<2>(); }
Vec2 linkEnd(const ChainData& c, int i) { return c.frames[i + 1].translation().head<2>(); }

}  // namespace

class TestWorld : public QObject {
  Q_OBJECT
 private slots:
  void circleDistanceMatchesSegmentCircle();
  void boxDistanceMatchesSegmentBox();
  void staticObstacleReportsContactAndStaysPut();
  void movableObstacleIsPushed();
  void closestForArmPicksArmAndLink();
  void spatialSceneIsEmpty();
  void determinism();
  void obstacleInsideLink();
  void heldObjectContacts();
  void badInput();
  void stepDoesNotAllocate();
  void armsTouchingEachOther();
  void handMoveRefreshesContactsWithoutAnEvent();
};

// (1a) For random arm poses and circle positions, each arm's closest distance equals
// min over links of |segment - centre| - r - w/2, and the witness points agree with it.
void TestWorld::circleDistanceMatchesSegmentCircle() {
  Scene s = twoArmScene();
  const double r = 0.05;
  s.obstacles.push_back(circle(0.7, 0.2, r));
  World world(s);
  Arms arms;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-M_PI, M_PI), X(-0.5, 2.0), Y(-1.0, 1.0);
  double worst = 0, worst_axis = 0;
  int separated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    arms.set(s, {{{U(rng), U(rng), U(rng)}, {U(rng), U(rng), U(rng)}}});
    const Vec2 c(X(rng), Y(rng));
    world.setObstacleCenter(0, Vec3(c.x(), c.y(), 0));
    world.syncArms(arms.chain.data(), 2);
    for (int a = 0; a < 2; ++a) {
      double best = 1e9;
      int best_link = -1;
      for (int i = 0; i < 3; ++i) {
        const double d = pointSegment(c, linkStart(arms.chain[a], i), linkEnd(arms.chain[a], i)) - r - kHalfWidth;
        if (d < best) best = d, best_link = i;
      }
      const ObstacleDistance& od = world.closestForArm(a);
      QVERIFY(od.valid);
      QCOMPARE(od.arm, a);
      QCOMPARE(od.obstacle, 0);
      worst = std::max(worst, std::abs(od.distance - best));
      QVERIFY2(std::abs(od.distance - best) < 1e-6, qPrintable(QString::number(od.distance - best)));
      if (best > 1e-9) ++separated;
      QCOMPARE(od.link, best_link);
      // point_axis on the link's centre segment, at distance d + r + w/2 from the centre.
      const Vec2 pa = xy(od.point_axis);
      worst_axis = std::max(worst_axis, pointSegment(pa, linkStart(arms.chain[a], od.link), linkEnd(arms.chain[a], od.link)));
      QVERIFY(std::abs((pa - c).norm() - (best + r + kHalfWidth)) < 1e-9);
      QVERIFY(std::abs((xy(od.point_obstacle) - c).norm() - r) < 1e-9);
      QVERIFY((od.point_arm - od.point_obstacle - od.distance * od.normal).norm() < 1e-9);
      QVERIFY(std::abs(od.normal.norm() - 1) < 1e-12);
    }
  }
  QVERIFY(worst_axis < 1e-12);
  QVERIFY(separated > 2000);  // most samples are away from the obstacle
  qInfo("circle: worst |distance - analytic| = %.3g m over 4000 arm samples (%d separated)", worst, separated);
}

// (1b) Same against the closed-form segment-rectangle distance, for random box poses.
void TestWorld::boxDistanceMatchesSegmentBox() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-M_PI, M_PI), X(-0.5, 2.0), Y(-1.0, 1.0), S(0.02, 0.3);
  Arms arms;
  double worst = 0;
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Scene s = twoArmScene();
    const Vec2 c(X(rng), Y(rng));
    const double w = S(rng), h = S(rng), ang = U(rng);
    s.obstacles.push_back(box(c.x(), c.y(), w, h, ang));
    World world(s);
    arms.set(s, {{{U(rng), U(rng), U(rng)}, {U(rng), U(rng), U(rng)}}});
    world.syncArms(arms.chain.data(), 2);
    for (int a = 0; a < 2; ++a) {
      double best = 1e9;
      bool meets = false;
      for (int i = 0; i < 3; ++i) {
        const double d = segmentBox(linkStart(arms.chain[a], i), linkEnd(arms.chain[a], i), c, ang, w / 2, h / 2);
        if (d < 0) meets = true;
        else best = std::min(best, d - kHalfWidth);
      }
      const ObstacleDistance& od = world.closestForArm(a);
      QVERIFY(od.valid && std::isfinite(od.distance));
      if (meets) {
        // The centre segment enters the box: penetration at least the half width.
        ++overlapping;
        QVERIFY2(od.distance <= -kHalfWidth + 1e-12, qPrintable(QString::number(od.distance)));
      } else {
        ++separated;
        worst = std::max(worst, std::abs(od.distance - best));
        QVERIFY2(std::abs(od.distance - best) < 1e-6, qPrintable(QString::number(od.distance - best)));
      }
    }
  }
  QVERIFY(separated > 1000 && overlapping > 0);
  qInfo("box: worst |distance - analytic| = %.3g m over %d separated samples (%d overlapping)",
        worst, separated, overlapping);
}

namespace {
// Sweeps joint 0 of arm A from q_from to q_to in `steps` steps of dt, arm B parked.
struct Sweep {
  int began = 0, touching_steps = 0, wrong_bodies = 0;
  double min_distance = 1e9;
};
Sweep sweep(const Scene& s, World& world, double q_from, double q_to, int steps, double dt) {
  Arms arms;
  Sweep out;
  for (int k = 0; k <= steps; ++k) {
    const double q0 = q_from + (q_to - q_from) * k / steps;
    arms.set(s, {{{q0, 1.5, 1.5}, {0.0, -1.5, -1.5}}});
    world.syncArms(arms.chain.data(), 2);
    world.step(dt);
    out.min_distance = std::min(out.min_distance, world.closest().distance);
    if (world.contactCount() > 0) ++out.touching_steps;
    for (int i = 0; i < world.contactCount(); ++i) {
      const Contact& c = world.contact(i);
      if (c.began) ++out.began;
      if (c.a != Contact::Body::Link || c.a_arm != 0 || c.a_index != 0 ||
          c.b != Contact::Body::Obstacle || c.b_index != 0)
        ++out.wrong_bodies;
    }
  }
  return out;
}
}  // namespace

// (2) Link 0 of arm A sweeps through a static circle: one contact event, on the right
// bodies, lasting several steps; the circle does not move at all.
void TestWorld::staticObstacleReportsContactAndStaysPut() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.2, 0.0, 0.03));
  World world(s);
  const Sweep r = sweep(s, world, -0.5, 0.5, 1000, 1e-3);
  QCOMPARE(world.contactEvents(), 1);
  QCOMPARE(r.began, 1);
  QCOMPARE(r.wrong_bodies, 0);
  QVERIFY(r.touching_steps > 10);
  QVERIFY(r.min_distance <= -kHalfWidth);  // the centre segment passed through it
  QCOMPARE(world.obstacleCenter(0), Vec3(0.2, 0.0, 0.0));
  QCOMPARE(world.obstacleAngle(0), 0.0);
  QCOMPARE(world.contactCount(), 0);  // the sweep ends clear of it
  qInfo("static: %d contact event(s), %d touching steps, min distance %.4f m", world.contactEvents(),
        r.touching_steps, r.min_distance);
}

// (3) The same sweep into a movable circle pushes it along the link's motion (+y there).
void TestWorld::movableObstacleIsPushed() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.25, 0.1, 0.03, true));
  World world(s);
  const Vec3 c0 = world.obstacleCenter(0);
  const Sweep r = sweep(s, world, -0.3, 0.8, 1000, 1e-3);
  for (int k = 0; k < 3000; ++k) world.step(1e-3);  // let it coast and stop (damping 5/s)
  const Vec3 c1 = world.obstacleCenter(0);
  const Vec3 d = c1 - c0;
  // The link sweeps counter-clockwise about the base: motion direction at the obstacle is
  // the tangent (-sin, cos) of its polar angle.
  const double phi = std::atan2(c0.y(), c0.x());
  const Vec3 tangent(-std::sin(phi), std::cos(phi), 0);
  QVERIFY(world.contactEvents() >= 1);
  QCOMPARE(r.wrong_bodies, 0);
  QVERIFY2(d.dot(tangent) > 0.01, qPrintable(QString("moved %1 along the motion").arg(d.dot(tangent))));
  // A pushed body never ends up deep inside the link that pushed it.
  QVERIFY(r.min_distance > -0.01);
  Arms arms;
  arms.set(s, {{{0.8, 1.5, 1.5}, {0.0, -1.5, -1.5}}});
  world.syncArms(arms.chain.data(), 2);
  world.step(1e-3);
  const Vec3 c2 = world.obstacleCenter(0);
  QVERIFY((c2 - c1).norm() < 1e-6);  // damped: at rest once the arm stops
  qInfo("movable: pushed (%.4f, %.4f) m, %.4f m along the motion, %d event(s), %d touching steps, "
        "min distance %.4f m",
        d.x(), d.y(), d.dot(tangent), world.contactEvents(), r.touching_steps, r.min_distance);
}

// (4) An obstacle by arm B's last link: closestForArm(1) names arm B, link 2; arm A's own
// closest pair is farther; closest() is arm B's.
void TestWorld::closestForArmPicksArmAndLink() {
  Scene s = twoArmScene();
  Arms arms;
  const std::array<std::array<double, 3>, 2> q{{{0.3, 0.4, 0.5}, {-0.2, -0.6, -0.9}}};
  arms.set(s, q);
  // 6 cm to the left of the middle of arm B's last link.
  const Vec2 a = linkStart(arms.chain[1], 2), b = linkEnd(arms.chain[1], 2);
  const Vec2 e = (b - a).normalized();
  const Vec2 c = 0.5 * (a + b) + 0.06 * Vec2(-e.y(), e.x());
  s.obstacles.push_back(circle(c.x(), c.y(), 0.02));
  s.obstacles.push_back(circle(-1.0, 1.0, 0.02));  // far from everything
  World world(s);
  world.syncArms(arms.chain.data(), 2);
  const ObstacleDistance& B = world.closestForArm(1);
  const ObstacleDistance& A = world.closestForArm(0);
  QVERIFY(B.valid && A.valid);
  QCOMPARE(B.arm, 1);
  QCOMPARE(B.link, 2);
  QCOMPARE(B.obstacle, 0);
  QVERIFY(std::abs(B.distance - (0.06 - 0.02 - kHalfWidth)) < 1e-12);
  QVERIFY((xy(B.point_axis) - 0.5 * (a + b)).norm() < 1e-12);
  QCOMPARE(A.arm, 0);
  QVERIFY(A.distance > B.distance);
  QCOMPARE(world.closest().arm, 1);
  QCOMPARE(world.closest().link, 2);
  QCOMPARE(world.closest().distance, B.distance);
  qInfo("closest: arm B link %d at %.6f m, arm A link %d at %.4f m", B.link, B.distance, A.link, A.distance);
}

// (5) A spatial scene builds an empty world: no obstacles, no contacts, no distances.
void TestWorld::spatialSceneIsEmpty() {
  Scene s;
  ArmSpec arm;
  arm.model = RobotModel::planarChain({0.3, 0.3});
  arm.model.planar = false;
  arm.model.dh[0].alpha = M_PI / 2;
  s.arms.push_back(arm);
  s.obstacles.push_back(circle(0.1, 0.1, 0.05));
  QCOMPARE(s.space(), Space::Spatial);
  World world(s);
  ChainData chain;
  const double q[2] = {0.1, 0.2};
  forwardKinematics(arm.model, arm.base, q, chain);
  world.syncArms(&chain, 1);
  world.step(1e-3);
  QCOMPARE(world.obstacleCount(), 0);
  QCOMPARE(world.contactCount(), 0);
  QCOMPARE(world.contactEvents(), 0);
  QVERIFY(!world.closest().valid);
  QVERIFY(!world.closestForArm(0).valid);
  QVERIFY_THROWS_EXCEPTION(Error, world.obstacleCenter(0));
}

namespace {
struct Trace {
  std::vector<double> values;
  int events = 0;
};
// 2000 steps, both arms moving, one movable circle, one movable box, one static box.
Trace runSweep() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.29, 0.06, 0.04, true));  // in arm A's sweep
  s.obstacles.push_back(box(1.1, 0.25, 0.08, 0.06, 0.3, true));
  s.obstacles.push_back(box(0.75, -0.45, 0.2, 0.1, -0.2, false));
  World world(s);
  Arms arms;
  Trace t;
  for (int k = 0; k < 2000; ++k) {
    const double tt = k * 1e-3;
    arms.set(s, {{{-0.4 + 0.8 * std::sin(2.0 * tt), 0.6 * std::sin(3.0 * tt), 0.5},
                  {0.4 - 0.8 * std::sin(1.7 * tt), -0.6 * std::sin(2.5 * tt), -0.5}}});
    world.syncArms(arms.chain.data(), 2);
    world.step(1e-3);
    for (int a = 0; a < 2; ++a) {
      const ObstacleDistance& d = world.closestForArm(a);
      t.values.insert(t.values.end(), {d.distance, double(d.link), double(d.obstacle), d.point_axis.x(),
                                       d.point_axis.y(), d.point_obstacle.x(), d.point_obstacle.y()});
    }
    for (int j = 0; j < world.obstacleCount(); ++j) {
      const Vec3 c = world.obstacleCenter(j);
      t.values.insert(t.values.end(), {c.x(), c.y(), world.obstacleAngle(j)});
    }
    t.values.push_back(world.contactCount());
  }
  t.events = world.contactEvents();
  // Also record how far the movable ones went, to make sure the run is not trivial.
  t.values.push_back((world.obstacleCenter(0) - Vec3(0.29, 0.06, 0)).norm());
  t.values.push_back((world.obstacleCenter(1) - Vec3(1.1, 0.25, 0)).norm());
  return t;
}
}  // namespace

// (6) The same calls give bit-identical distances, positions and contacts.
void TestWorld::determinism() {
  const Trace a = runSweep(), b = runSweep();
  QCOMPARE(a.values.size(), b.values.size());
  QVERIFY(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0);
  QCOMPARE(a.events, b.events);
  const double moved0 = a.values[a.values.size() - 2], moved1 = a.values.back();
  QVERIFY(a.events > 0);
  QVERIFY(moved0 > 0.01 && moved1 > 0.01);
  qInfo("determinism: %zu values identical; %d contact events; movable circle moved %.4f m, box %.4f m",
        a.values.size(), a.events, moved0, moved1);
}

// (7) Obstacles inside a link: distance <= 0, finite, unit normal; a circle centred on the
// axis gives exactly -(r + w/2); a box across the link reports the SAT depth.
void TestWorld::obstacleInsideLink() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.2, 0.0, 0.01));           // on link 0's axis (q0 = 0)
  s.obstacles.push_back(box(0.2, 0.0, 0.05, 0.05, 0.3));    // straddles the same link
  s.obstacles.push_back(circle(0.25, 0.005, 0.01));         // just off the axis
  World world(s);
  Arms arms;
  arms.set(s, {{{0.0, 1.5, 1.5}, {0.0, -1.5, -1.5}}});
  world.syncArms(arms.chain.data(), 2);
  world.step(1e-3);
  const ObstacleDistance& d = world.closestForArm(0);
  QVERIFY(d.valid);
  QVERIFY(std::isfinite(d.distance) && d.point_axis.allFinite() && d.point_arm.allFinite() &&
          d.point_obstacle.allFinite() && d.normal.allFinite());
  QVERIFY(d.distance <= 0);
  QVERIFY(std::abs(d.normal.norm() - 1) < 1e-12);
  QCOMPARE(d.link, 0);
  // The box's core holds a piece of link 0's axis: the separating-axis depth along the
  // link's normal is 0.025 (cos 0.3 + sin 0.3) = 0.0313, so distance = -0.0313 - w/2, the
  // deepest of the three.
  QCOMPARE(d.obstacle, 1);
  QVERIFY(std::abs(d.distance - (-0.025 * (std::cos(0.3) + std::sin(0.3)) - kHalfWidth)) < 1e-12);
  QVERIFY(std::abs(std::abs(d.normal.y()) - 1) < 1e-12);  // pushed out across the link
  // One obstacle at a time to read each value.
  for (int j : {0, 2}) {
    Scene one = twoArmScene();
    one.obstacles.push_back(s.obstacles[j]);
    World w1(one);
    w1.syncArms(arms.chain.data(), 2);
    const double expected = std::abs(one.obstacles[0].center.y()) - 0.01 - kHalfWidth;
    QVERIFY2(std::abs(w1.closestForArm(0).distance - expected) < 1e-12,
             qPrintable(QString::number(w1.closestForArm(0).distance)));
    QVERIFY(w1.closestForArm(0).normal.allFinite());
  }
  // A box off-centre on the axis: the shorter way out is down, by 0.015 + w/2.
  {
    Scene one = twoArmScene();
    one.obstacles.push_back(box(0.2, 0.01, 0.05, 0.05, 0.0));
    World w1(one);
    w1.syncArms(arms.chain.data(), 2);
    const ObstacleDistance& o = w1.closestForArm(0);
    QVERIFY(std::abs(o.distance - (-0.015 - kHalfWidth)) < 1e-12);
    QVERIFY((o.normal - Vec3(0, -1, 0)).norm() < 1e-12);
    QVERIFY((o.point_arm - o.point_obstacle - o.distance * o.normal).norm() < 1e-12);
  }
  // Sliding a box and a circle across the link: the signed distance is continuous through
  // touching, core contact and full overlap (1-Lipschitz in the obstacle's translation).
  for (const Obstacle& ob : {box(0.2, -0.12, 0.05, 0.03, 0.4), circle(0.2, -0.12, 0.03)}) {
    Scene one = twoArmScene();
    one.obstacles.push_back(ob);
    World w1(one);
    w1.syncArms(arms.chain.data(), 2);
    double prev = w1.closestForArm(0).distance, worst_jump = 0, min_d = prev;
    const double dy = 1e-4;
    for (int k = 1; k <= 2400; ++k) {
      w1.setObstacleCenter(0, Vec3(0.2, -0.12 + k * dy, 0));
      const double d = w1.closestForArm(0).distance;
      QVERIFY(std::isfinite(d));
      worst_jump = std::max(worst_jump, std::abs(d - prev));
      min_d = std::min(min_d, d);
      prev = d;
    }
    QVERIFY2(worst_jump <= dy + 1e-12, qPrintable(QString::number(worst_jump)));
    QVERIFY(min_d < -kHalfWidth);
  }
  // Every link-obstacle pair that overlaps is reported as a contact with finite points.
  QVERIFY(world.contactCount() >= 3);
  for (int i = 0; i < world.contactCount(); ++i) QVERIFY(world.contact(i).point.allFinite());
  qInfo("inside: box distance %.4f m, normal (%.3f, %.3f); %d contacts", d.distance, d.normal.x(),
        d.normal.y(), world.contactCount());
}

// The held object (circle between the end-effectors) touches a static obstacle at rest, is
// reported as the Object body, ignores the links that hold it, and pushes a movable one.
void TestWorld::heldObjectContacts() {
  Scene s = twoArmScene();
  s.object = HeldObject{};                            // circle, r = 0.1, at the midpoint
  s.obstacles.push_back(circle(0.75, -0.14, 0.05));   // static, overlaps the object by 1 cm
  s.obstacles.push_back(circle(0.75, 0.2, 0.04, true));  // movable, 6 cm above the object
  World world(s);
  Arms arms;
  arms.set(s, {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}});  // end-effectors at x = 0.9 and 0.6
  world.syncArms(arms.chain.data(), 2);
  world.step(1e-3);
  // The third links overlap too (A's spans x 0.7..0.9, B's 0.6..0.8): arm-arm contacts,
  // reported after the obstacle ones.
  int with_obstacles = 0;
  for (int i = 0; i < world.contactCount(); ++i) with_obstacles += world.contact(i).b == Contact::Body::Obstacle;
  QCOMPARE(with_obstacles, 1);
  QVERIFY(world.contactCount() > 1 && world.contact(world.contactCount() - 1).b == Contact::Body::Link);
  const Contact& c = world.contact(0);
  QVERIFY(c.a == Contact::Body::Object && c.a_arm == -1 && c.a_index == -1);
  QVERIFY(c.b == Contact::Body::Obstacle && c.b_index == 0 && c.began);
  QVERIFY(std::abs(c.point.x() - 0.75) < 1e-3 && c.point.y() < -0.09 && c.point.y() > -0.1);
  // Raise the grasp: joint 0 of A up by delta, of B down by delta moves both end-effectors
  // up by 0.9 sin(delta); the object lifts off the static circle and pushes the movable one.
  const Vec3 m0 = world.obstacleCenter(1);
  int object_hits = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double delta = 0.15 * k / 1000;
    arms.set(s, {{{delta, 0.0, 0.0}, {-delta, 0.0, 0.0}}});
    world.syncArms(arms.chain.data(), 2);
    world.step(1e-3);
    for (int i = 0; i < world.contactCount(); ++i)
      if (world.contact(i).a == Contact::Body::Object && world.contact(i).b_index == 1) ++object_hits;
  }
  const Vec3 m1 = world.obstacleCenter(1);
  QVERIFY(object_hits > 0);
  QVERIFY2(m1.y() - m0.y() > 0.01, qPrintable(QString::number(m1.y() - m0.y())));
  QCOMPARE(world.obstacleCenter(0), Vec3(0.75, -0.14, 0.0));
  qInfo("object: lifted the movable circle by %.4f m (%d touching steps), %d events", m1.y() - m0.y(),
        object_hits, world.contactEvents());
}

void TestWorld::badInput() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.2, 0.0, -0.1));
  QVERIFY_THROWS_EXCEPTION(Error, World{s});
  s.obstacles[0] = box(0.2, 0.0, 0.0, 0.1, 0.0);
  QVERIFY_THROWS_EXCEPTION(Error, World{s});
  s.obstacles[0] = circle(std::nan(""), 0.0, 0.1);
  QVERIFY_THROWS_EXCEPTION(Error, World{s});
  s.obstacles[0] = circle(0.2, 0.0, 0.1, true);
  s.obstacles[0].density = 0;
  QVERIFY_THROWS_EXCEPTION(Error, World{s});
  s.obstacles.assign(kMaxObstacles + 1, circle(0.2, 0.0, 0.1));
  QVERIFY_THROWS_EXCEPTION(Error, World{s});
  s.obstacles.assign(1, circle(0.2, 0.0, 0.1));
  s.arms[0].model.link_width.pop_back();
  QVERIFY_THROWS_EXCEPTION(Error, World{s});

  s = twoArmScene();
  s.obstacles.push_back(circle(0.2, 0.3, 0.05));
  World world(s);
  Arms arms;
  arms.set(s, {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}});
  QVERIFY_THROWS_EXCEPTION(Error, world.syncArms(arms.chain.data(), 1));
  QVERIFY_THROWS_EXCEPTION(Error, world.syncArms(nullptr, 2));
  ChainData bad = arms.chain[0];
  bad.frames[2].translation().x() = std::nan("");
  std::array<ChainData, 2> pair{bad, arms.chain[1]};
  QVERIFY_THROWS_EXCEPTION(Error, world.syncArms(pair.data(), 2));
  QVERIFY_THROWS_EXCEPTION(Error, world.step(0.0));
  QVERIFY_THROWS_EXCEPTION(Error, world.step(std::nan("")));
  QVERIFY_THROWS_EXCEPTION(Error, world.obstacleCenter(1));
  QVERIFY_THROWS_EXCEPTION(Error, world.setObstacleCenter(0, Vec3(std::nan(""), 0, 0)));
  QVERIFY_THROWS_EXCEPTION(Error, world.closestForArm(2));
  QVERIFY_THROWS_EXCEPTION(Error, world.contact(0));
  // Still usable after the rejected calls.
  world.syncArms(arms.chain.data(), 2);
  world.step(1e-3);
  QVERIFY(world.closest().valid && std::isfinite(world.closest().distance));
}

// syncArms, step and the distance queries make no operator-new allocation after
// construction (Box2D's own block allocator is not counted: it uses malloc directly).
void TestWorld::stepDoesNotAllocate() {
  Scene s = twoArmScene();
  s.obstacles.push_back(circle(0.3, 0.25, 0.04, true));
  s.obstacles.push_back(box(0.75, -0.45, 0.2, 0.1, -0.2));
  s.object = HeldObject{};
  World world(s);
  Arms arms;
  arms.set(s, {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}});
  world.syncArms(arms.chain.data(), 2);
  double sum = 0;
  const long before = g_news.load();
  for (int k = 0; k < 500; ++k) {
    arms.set(s, {{{0.5 * std::sin(k * 1e-2), 0.3, 0.3}, {-0.5 * std::sin(k * 1e-2), -0.3, -0.3}}});
    world.syncArms(arms.chain.data(), 2);
    world.step(1e-3);
    sum += world.closest().distance + world.contactCount();
  }
  const long news = g_news.load() - before;
  QVERIFY(std::isfinite(sum));
  QCOMPARE(news, 0L);
}

// Issue 13: two arms on one base overlap from the first step, and the run reported 0
// contacts (links were only tested against obstacles). Links of arm A touching links of arm
// B are contacts now, named by both links; apart, they are not; and Baxter's two planar
// sub-chains, drawn on top of each other but 0.518 m apart in their own planes, never touch.
void TestWorld::armsTouchingEachOther() {
  Scene s = twoArmScene();
  s.arms[1].base = s.arms[0].base;  // same base, same pose: every link on its twin
  World world(s);
  Arms arms;
  arms.set(s, {{{0.3, 0.2, 0.1}, {0.3, 0.2, 0.1}}});
  world.syncArms(arms.chain.data(), 2);
  world.step(0.01);
  QVERIFY(world.armsShareAPlane());
  QVERIFY(world.contactCount() >= 3);  // at least each link with its twin
  bool twin = false;
  for (int i = 0; i < world.contactCount(); ++i) {
    const Contact& c = world.contact(i);
    QVERIFY(c.a == Contact::Body::Link && c.b == Contact::Body::Link && c.a_arm == 0 && c.b_arm == 1);
    twin |= c.a_index == 2 && c.b_index == 2;
    QVERIFY(c.point.allFinite());
  }
  QVERIFY(twin);
  const int events = world.contactEvents();
  QCOMPARE(events, world.contactCount());  // all began this step
  world.step(0.01);
  QCOMPARE(world.contactEvents(), events);  // still touching: no new events

  // Facing each other 1.5 m apart and stretched out: the tips are 1.5 - 2 * 0.9 < 0 apart
  // along x, i.e. the third links overlap; folded up they are clear.
  Scene f = twoArmScene();
  World w2(f);
  arms.set(f, {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}});
  w2.syncArms(arms.chain.data(), 2);
  w2.step(0.01);
  QVERIFY(w2.contactCount() > 0);
  arms.set(f, {{{M_PI / 2, 0.0, 0.0}, {-M_PI / 2, 0.0, 0.0}}});
  w2.syncArms(arms.chain.data(), 2);
  w2.step(0.01);
  QCOMPARE(w2.contactCount(), 0);

  const Scene bax = loadScene(std::string(DAL_SCENES_DIR) + "/baxter_planar_box.json").scene;
  QVERIFY(!World(bax).armsShareAPlane());
}

// A hand move (the GUI's drag, undo or redo) puts an obstacle onto or off a link between
// steps: refreshContacts gives the contacts of the new poses at once, for static and
// movable obstacles, without counting an event; the next step counts the one that began.
void TestWorld::handMoveRefreshesContactsWithoutAnEvent() {
  for (const bool movable : {false, true}) {
    Scene s = twoArmScene();
    s.obstacles.push_back(circle(0.2, 0.5, 0.03, movable));
    World world(s);
    Arms arms;
    arms.set(s, {{{0.0, 0.0, 0.0}, {1.2, 0.0, 0.0}}});  // B turned away from A
    world.syncArms(arms.chain.data(), 2);
    world.step(1e-3);
    QCOMPARE(world.contactCount(), 0);
    world.setObstacleCenter(0, Vec3(0.2, 0.0, 0));  // onto arm A's first link
    QCOMPARE(world.contactCount(), 0);              // not until asked: a teleport is no step
    world.refreshContacts();
    QCOMPARE(world.contactCount(), 1);
    QCOMPARE(world.contact(0).a_arm, 0);
    QCOMPARE(world.contact(0).a_index, 0);
    QVERIFY(std::abs(world.contact(0).point.x() - 0.2) < 0.04);
    QCOMPARE(world.contactEvents(), 0);
    world.setObstacleCenter(0, Vec3(0.2, 0.5, 0));  // and away again (an undo)
    world.refreshContacts();
    QCOMPARE(world.contactCount(), 0);
    world.setObstacleCenter(0, Vec3(0.2, 0.0, 0));  // back on (a redo), then the run steps
    world.refreshContacts();
    world.step(1e-3);
    QCOMPARE(world.contactCount(), 1);
    QVERIFY(world.contact(0).began);
    QCOMPARE(world.contactEvents(), 1);
  }
}

QTEST_APPLESS_MAIN(TestWorld)
#include "test_world.moc"
