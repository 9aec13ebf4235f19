#pragma once
// Planar contact world (Box2D 2.4): obstacles, the held object, and the arm links.
// The core fills plain reports; widgets draw them (as Box2D's b2Draw keeps its library
// free of any GUI).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/kinematics/chain.h"
#include "core/model/scene.h"

namespace dal {

constexpr int kMaxObstacles = 64;
constexpr int kMaxContacts = 64;

/// Closest pair between one arm's links and one obstacle, from b2Distance between the
/// link's capsule (segment, radius = width/2) and the obstacle's shape (surface to surface).
struct ObstacleDistance {
  bool valid = false;
  int obstacle = -1, arm = -1, link = -1;  ///< link k is moved by joints 0..k
  double distance = 0;                     ///< m, surface to surface (<= 0: touching)
  Vec3 point_arm = Vec3::Zero();           ///< closest point on the link's surface, world
  Vec3 point_obstacle = Vec3::Zero();      ///< closest point on the obstacle's surface
  Vec3 point_axis = Vec3::Zero();          ///< closest point on the link's centre segment
  /// Unit direction (obstacle -> link) along which moving point_axis increases `distance`
  /// (the gradient of (5.4) w.r.t. point_axis); stays meaningful when penetrating, where
  /// point_axis - point_obstacle flips sign. point_arm = point_obstacle + distance * normal.
  Vec3 normal = Vec3::UnitX();
};

/// A touching pair, reported while it lasts.
struct Contact {
  enum class Body { Link, Object, Obstacle };
  Body a = Body::Link, b = Body::Obstacle;
  int a_arm = -1, a_index = -1;  ///< arm and link index (Link), -1 otherwise
  int b_index = -1;              ///< obstacle index (Obstacle), link index of arm b_arm (Link), -1 for the object
  int b_arm = -1;                ///< b == Link: the other arm (arm-arm contacts: a_arm 0, b_arm 1)
  Vec3 point = Vec3::Zero();
  bool began = false;            ///< first step of this contact
};

class World {
 public:
  /// Planar scenes only: a spatial scene gives an empty world (no obstacles, contacts or
  /// distances). Throws dal::Error for bad sizes (non-positive radii, more than
  /// kMaxObstacles obstacles, missing link widths, ...).
  explicit World(const Scene& scene);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Moves the kinematic link bodies (and the held object, rigidly attached to the master's
  /// end-effector) to the arms' current frames. `chains` holds one entry per arm.
  void syncArms(const ChainData* chains, int arms);

  /// Advances Box2D by dt (movable obstacles get pushed) and refreshes contacts.
  void step(double dt);

  /// Closest link-obstacle pair over all arms and obstacles, and per arm (index = arm).
  const ObstacleDistance& closest() const { return closest_; }
  /// Throws dal::Error for an arm index outside 0..1.
  const ObstacleDistance& closestForArm(int arm) const;

  /// Touching pairs of a link or the held object with an obstacle (obstacle-obstacle pairs
  /// are not reported), at most kMaxContacts per step, in (arm, link, obstacle) order, then
  /// links of arm A touching links of arm B (A link, B link order). Arms that move in
  /// different parallel planes (Baxter's two planar sub-chains, 0.518 m apart) never touch.
  int contactCount() const { return contact_count_; }
  /// Throws dal::Error for i outside 0..contactCount()-1.
  const Contact& contact(int i) const;
  /// Distinct contact events (a pair that begins touching) since construction.
  int contactEvents() const { return contact_events_; }
  /// Whether links of the two arms are tested against each other (two arms in one plane).
  bool armsShareAPlane() const;

  int obstacleCount() const;
  /// Current centre and angle (movable obstacles move when pushed).
  Vec3 obstacleCenter(int i) const;
  double obstacleAngle(int i) const;
  /// Teleports an obstacle (GUI drag); velocity is reset.
  void setObstacleCenter(int i, const Vec3& c);
  /// The touching pairs where the bodies are now, without advancing Box2D: after a hand edit
  /// (a moved or added obstacle) the contacts reported are those of the new poses. Counts no
  /// contact event, and the next step() still compares with the state of the last one.
  void refreshContacts();

 private:
  void refreshDistances();
  void collectContacts(bool stepped);  ///< contacts_ from the current poses (after step: Box2D's too)
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ObstacleDistance closest_;
  std::array<ObstacleDistance, 2> closest_arm_;
  std::array<Contact, kMaxContacts> contacts_;
  int contact_count_ = 0;
  int contact_events_ = 0;
};

}  // namespace dal
