#pragma once
// A scene: the whole description of one experiment, as plain values. It carries no file
// format (core/io reads and writes it) and no simulation state (core/sim runs it).
// Units: metres, radians, seconds, unless a field says otherwise.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/robot_model.h"

namespace dal {

/// A scene's change to one joint of a robot file's model; unset fields keep the file's value.
struct JointOverride {
  std::optional<double> lower, upper;  ///< rad; setting either makes the joint non-continuous
  std::optional<double> velocity;      ///< rad/s
  bool empty() const { return !lower && !upper && !velocity; }
  bool operator==(const JointOverride&) const = default;
};

struct ArmSpec {
  std::string name = "A";
  std::string robot = "planar";  ///< model id in resources/robots, a model or URDF file, or "planar" (inline links)
  RobotModel model;              ///< resolved model (inline links or loaded file + overrides)
  /// Robot-file arms only: the overrides as the scene wrote them (entry i = joint i), so a
  /// saved scene names the robot instead of inlining it; `model` has them applied. Planar
  /// arms keep their links and limits in `model` and leave this empty.
  std::vector<JointOverride> joint_overrides;
  /// URDF arms (robot = a .urdf path): the chain's links as the scene named them (empty:
  /// the importer's defaults) and, for a planar sub-chain, its joints (URDF names) and the
  /// values the scene holds other joints at (the rest at defaultHold).
  std::string urdf_base, urdf_tip;
  /// URDF arms: go on without the visuals whose meshes cannot be read (scene key
  /// "skip_unreadable_visuals"; the headless option and the window's offer set it).
  bool urdf_skip_unreadable_visuals = false;
  std::vector<std::string> planar_joints;
  std::vector<std::pair<std::string, double>> planar_hold;
  Pose base = Pose::Identity();  ///< world -> arm base
  /// Roll, pitch, yaw the base rotation was built from (R = Rz(yaw) Ry(pitch) Rx(roll);
  /// planar: yaw = theta). Lets a saved file repeat the angles exactly; ignored by the
  /// writer when it no longer matches base.linear().
  Vec3 base_rpy = Vec3::Zero();
  std::vector<double> q0;        ///< initial joint positions, rad
  bool orientation_specified = false;  ///< functional redundancy (section 2.3)
  bool operator==(const ArmSpec& o) const {
    return name == o.name && robot == o.robot && base.matrix() == o.base.matrix() &&
           q0 == o.q0 && orientation_specified == o.orientation_specified && model == o.model &&
           joint_overrides == o.joint_overrides && urdf_base == o.urdf_base && urdf_tip == o.urdf_tip &&
           urdf_skip_unreadable_visuals == o.urdf_skip_unreadable_visuals &&
           planar_joints == o.planar_joints && planar_hold == o.planar_hold;
  }
};

/// Applies per-joint overrides to a model (entries past the model's dof are ignored;
/// validate(Scene) reports them).
void applyJointOverrides(RobotModel& m, const std::vector<JointOverride>& overrides);

enum class Shape { Circle, Box };

/// The held object, rigidly grasped by both end-effectors (drawn and simulated in Box2D).
struct HeldObject {
  Shape shape = Shape::Circle;
  double radius = 0.1;           ///< circle radius, m
  double width = 0.2, height = 0.05;  ///< box size, m
  bool operator==(const HeldObject&) const = default;
};

struct Obstacle {
  std::string name;
  Shape shape = Shape::Circle;
  Vec3 center = Vec3::Zero();    ///< m (planar: z = 0)
  double radius = 0.05;          ///< circle, m
  double width = 0.1, height = 0.1, angle = 0;  ///< box size m, rotation rad
  bool movable = false;          ///< movable obstacles are pushed by the arms (Box2D dynamic)
  double density = 1.0;          ///< kg/m^2, movable only
  bool operator==(const Obstacle& o) const {
    return name == o.name && shape == o.shape && center == o.center && radius == o.radius &&
           width == o.width && height == o.height && angle == o.angle &&
           movable == o.movable && density == o.density;
  }
};

/// Desired motion of the master end-effector (absolute task).
struct Path {
  enum class Kind { Hold, Line, Circle, Waypoints };
  Kind kind = Kind::Hold;
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  ///< line end points (from = start), m
  double speed = 0;          ///< line speed, m/s (0: use duration)
  double start_time = 0;     ///< motion starts at this time, s
  Vec3 center = Vec3::Zero();  ///< circle centre, m
  Vec3 normal = Vec3::UnitZ(); ///< circle plane normal
  double radius = 0;         ///< circle radius, m
  double period = 0;         ///< time for one turn, s
  double phase = 0;          ///< start angle of the circle, rad
  std::vector<Vec3> points;  ///< waypoints, m
  std::vector<double> times; ///< waypoint times, s (strictly increasing)
  bool operator==(const Path&) const = default;
};

enum class TaskType {
  Relative,        ///< keep the grasp: relative pose of B in A_e (4.9)
  Absolute,        ///< master end-effector along the path (5.2); slave's specified rows too
  Obstacle,        ///< gradient of the obstacle distance (5.4-5.6)
  JointLimits,     ///< repulsive velocities with smooth activation (5.9-5.11)
  Manipulability,  ///< gradient of sqrt(det(J J^T)) (3.18)
  MidRange,        ///< gradient of the mid-range objective (3.19)
  FaultTolerance,  ///< gradient of H, toward the fault-tolerant configuration (6.12-6.14)
  Orientation      ///< master end-effector orientation alone (e.g. "third link horizontal", 3.2.5)
};
/// Number of task types (the entries of the task table, core/control/task_table.h).
constexpr size_t kTaskTypeCount = static_cast<size_t>(TaskType::Orientation) + 1;
/// True when a per-type table has one entry per task type, entry i for TaskType(i), so it
/// can be indexed by the type (the task table and the scene reader's field table).
template <class Entry, size_t N>
constexpr bool oneEntryPerTaskType(const Entry (&table)[N]) {
  if (N != kTaskTypeCount) return false;
  for (size_t i = 0; i < N; ++i)
    if (static_cast<size_t>(table[i].type) != i) return false;
  return true;
}

/// One critical joint of the joint-limit task (one row of Tables 5.1, 5.4, 5.6).
struct CriticalJoint {
  int arm = 0, joint = 0;    ///< which joint
  double limit_lower = 0, limit_upper = 0;          ///< q_L, rad
  double threshold_lower = 0, threshold_upper = 0;  ///< q_T, rad
  double h = 1;              ///< repulsive gain h_i (5.9)
  double k = 0;              ///< k_i as listed by the thesis (tables only; K is the path gain)
  bool operator==(const CriticalJoint&) const = default;
};

/// How the joint-limit velocities of an arm are combined with the absolute level (5.14).
enum class LimitRule {
  Auto,       ///< P_X for redundant arms, identity block for non-redundant ones (5.14)
  Projected,  ///< always P_ab (5.12)
  Identity    ///< same priority as the absolute task for every arm (I_AB)
};

struct TaskSpec {
  TaskType type = TaskType::Relative;
  int priority = 1;          ///< 1 = highest; equal numbers share a level
  bool enabled = true;
  double gain = 1.0;         ///< K_R, K (1/s), k_a*, k_q or the objective's k_a
  // Relative task
  bool relative_from_initial = true;  ///< hold the initial grasp
  std::vector<double> relative_target;///< else [x y theta] (planar) / [x y z rx ry rz]
  // Absolute task
  Path path;
  // Obstacle task
  double threshold = 0.2;    ///< d_T, m (surface-to-surface distance)
  // Joint-limit task
  std::vector<CriticalJoint> joints;
  LimitRule rule = LimitRule::Auto;
  // Objectives restricted to arms (empty = all); FaultTolerance: q0 per arm (empty: initial)
  std::vector<int> arms;
  std::vector<std::vector<double>> q_opt;
  // Orientation task: target orientation (planar [theta]; spatial [rx ry rz] rotation
  // vector); empty = the initial orientation
  std::vector<double> orientation_target;
  bool operator==(const TaskSpec&) const = default;
};

enum class Solver { Pinv, DLS, SNS };
enum class Hierarchy { Successive, Recursive };
enum class Wrench { Exact, Identity };
enum class Redundancy { PerArm, Coupled };
/// Who holds a slot of rank(P_X) when the supervisor counts n_X against it (5.17).
enum class Budget {
  Instant,  ///< as printed: the joints critical at this instant
  Sticky    ///< a joint keeps its slot from its first critical step until hand-back
};
/// How B and C of (5.16) act on P_AB for the joints the supervisor raises.
enum class LimitForm {
  Rows,    ///< C + B P_AB as printed: B zeroes the raised joints' rows
  Columns  ///< P_AB B + C, as the text describes ("modify the column"): their columns
};

/// How the SNS composes a successive stack (6.16), two readings of one equation:
/// ExactLevels: dq = dq_N + v_1 + P_1 (v_2 + P_2 (...)), v_k = (J_k W)^+ (s_k x_k - J_k dq_N):
///   every level has its own scale and compensates the saturated joints itself, so each
///   level it keeps is met exactly (s_k x_k);
/// Printed: dq = (J_1 W)^+ s x_1 + P*_1 ((J_2 W)^+ x_2 + P*_2 (... + q_H + q_f)),
///   P*_k = I - (J_k W)^+ J_k (6.18, 6.19): one scale, on the top level; x_2 ... and the
///   saturated joints' q_f pass through the P*_k as (6.16) writes them. The strict form
///   ignores it (it is a reading of the successive form).
enum class SnsComposition { ExactLevels, Printed };
/// Which generalised inverse "pinv" and SNS form at each task level (3.10): two honest
/// readings of "the pseudo-inverse" that part where sigma_min passes the filter threshold.
enum class PseudoInverse {
  Filtered,     ///< J^+ damped below sigma_min = filter_threshold (numerical filtering):
                ///< lambda^2 = (1 - (sigma_min / filter_threshold)^2) filter_damping^2
  MoorePenrose  ///< plain J^+, singular values <= max(m, n) eps sigma_max treated as zero
};
/// The time at which the path is evaluated when SNS scales the absolute task.
enum class TimeLaw {
  Clock,  ///< p_d(t), xdot_d(t): the thesis's figures are against t; (6.16) states no time law
  Scaled  ///< p_d(tau), xdot_d(tau) with tau(0) = 0, dtau/dt = s of the path's level (Flacco)
};

struct ControllerSpec {
  Solver solver = Solver::Pinv;
  double damping = 0.01;         ///< DLS damping k (3.11)
  double rank_tolerance = 1e-6;  ///< singular values below this are treated as zero
  PseudoInverse pseudo_inverse = PseudoInverse::Filtered;  ///< pinv / SNS level inverse
  double filter_threshold = 0.04;  ///< Filtered: sigma_min below which damping acts (kSigmaDamp)
  double filter_damping = 0.05;    ///< Filtered: lambda at sigma_min = 0 (kLambdaMax)
  TimeLaw time_law = TimeLaw::Clock;  ///< path time under SNS scaling
  Hierarchy hierarchy = Hierarchy::Successive;
  Wrench wrench = Wrench::Exact;
  bool supervisor = false;       ///< (5.16-5.17)
  bool hand_back = false;        ///< extension: a joint no longer critical hands back priority
  Redundancy redundancy = Redundancy::PerArm;  ///< how the supervisor counts dr
  Budget budget = Budget::Instant;             ///< which joints count as n_X (5.17)
  LimitForm limit_form = LimitForm::Rows;      ///< B, C on rows or columns (5.16)
  bool fault_gain_off = true;    ///< k_q -> 0 once a fault is active (section 6.4)
  bool fault_column_always = false;  ///< zero a faulty joint's column at once (else when hit)
  SnsComposition sns_composition = SnsComposition::ExactLevels;  ///< reading of (6.16)
  bool operator==(const ControllerSpec&) const = default;
};

struct FaultSpec {
  enum class Kind { PLJTF, Locked };
  double time = 0;      ///< s
  int arm = 0, joint = 0;
  Kind kind = Kind::PLJTF;
  double reduction = 0.5;  ///< PLJTF: fraction of the velocity bound lost (0.5 = 50 %)
  bool operator==(const FaultSpec&) const = default;
};

/// Bound on one summary metric, e.g. max_relative_position_error <= 1e-4.
struct Expectation {
  std::string metric;
  std::optional<double> min, max;
  bool operator==(const Expectation&) const = default;
};

/// A second run of the same scene that a lesson suggests (issue 15): the scene with
/// `set` applied as `--set PATH=VALUE` applies it, and, when given, its own expectations
/// in place of the scene's (a variant is often expected to do worse: contacts without
/// the obstacle task, drift with psi = I).
struct Comparison {
  std::string label;                                     ///< e.g. "obstacle task off"
  std::vector<std::pair<std::string, std::string>> set;  ///< (path, value as typed)
  std::optional<std::vector<Expectation>> expectations;
  bool operator==(const Comparison&) const = default;
};

/// One swept scene value (issue 23): its path (as --set spells it) and the values it takes,
/// as typed.
struct SweepAxis {
  std::string path;
  std::vector<std::string> values;
  bool operator==(const SweepAxis&) const = default;
};

/// Most runs one sweep may ask for (a bigger one is a typo: 10 values of 3 axes are 1000).
inline constexpr size_t kMaxSweepRuns = 10000;

/// A sweep the lesson suggests (the scene's "sweeps" list): Simulation > Sweep offers it by
/// its label, the dialog filled in.
struct SweepSuggestion {
  std::string label;             ///< e.g. "Figure 6.3: r_i at the fault against its time"
  std::vector<SweepAxis> axes;   ///< one to three
  std::string metric = "final_r_*";  ///< what to plot: a metric, or PREFIX* for a family
  bool operator==(const SweepSuggestion&) const = default;
};

struct Scene {
  std::string name, title, description;
  std::vector<std::string> notes;  ///< choices made where the thesis is silent, and why
  std::string lesson;              ///< lesson id in resources/lessons (default: name)
  std::vector<ArmSpec> arms;       ///< one or two arms
  int master = 0;
  std::optional<HeldObject> object;
  std::vector<Obstacle> obstacles;
  std::vector<TaskSpec> tasks;
  ControllerSpec controller;
  std::vector<FaultSpec> faults;
  double dt = 0.001, duration = 1.0;  ///< s
  std::vector<Expectation> expectations;
  std::vector<Comparison> comparisons;  ///< suggested side-by-side runs, in lesson order
  std::vector<SweepSuggestion> sweeps;  ///< suggested sweeps, in lesson order

  Space space() const { return arms.empty() ? Space::Planar : arms[0].model.space(); }
  int dof() const {
    int n = 0;
    for (const auto& a : arms) n += a.model.dof();
    return n;
  }
  bool dualArm() const { return arms.size() == 2; }
  const TaskSpec* findTask(TaskType t) const {
    for (const auto& k : tasks)
      if (k.type == t) return &k;
    return nullptr;
  }
  bool operator==(const Scene&) const = default;
};

/// Semantic checks that do not depend on the file format; throws dal::Error with a path.
void validate(const Scene& s);

}  // namespace dal
