#pragma once
// One control step of the dual-arm (or single-arm) redundancy resolution:
// prioritised task levels (relative grasp, absolute path, secondary tasks) combined by
// the thesis's successive projection (3.26, 4.15, 5.12) or the strict recursive form with
// augmented projectors (Siciliano-Slotine), optional SNS velocity saturation per level
// (3.21, 6.16-6.19), joint-limit priority rules (5.14) and the supervisor (5.16-5.17).
// The StepReport exposes every intermediate quantity for teaching and testing.
#include <array>

#include "core/control/sns.h"
#include "core/kinematics/chain.h"
#include "core/model/scene.h"
#include "core/world/world.h"

namespace dal {

constexpr int kMaxLevels = 8;

/// Ways a step degraded but still produced a safe command (design note 8).
enum Degraded : unsigned {
  kDegradedNone = 0,
  kSingular = 1u << 0,          ///< a task level lost rank (pinv truncated)
  kDamped = 1u << 1,            ///< DLS inverse in use
  kScaled = 1u << 2,            ///< SNS scaled a task (s < 1)
  kSupervisorRaised = 1u << 3,  ///< a critical joint was raised to the absolute level
  kInfeasible = 1u << 4,        ///< bounds could not all be met; command clipped
  kNonFinite = 1u << 5,         ///< non-finite input or result; zero velocity commanded
  kFaultClipped = 1u << 6,      ///< a faulty joint could not give the commanded velocity
  kOverspeed = 1u << 7,         ///< a commanded rate exceeds its bound (only SNS bounds them)
};

struct LevelReport {
  int priority = 0;
  unsigned tasks = 0;      ///< bit (1 << int(TaskType)) per task in the level
  int rows = 0;            ///< task rows (0 for joint-space levels)
  int rank = 0;            ///< rank of the level's (reduced/projected) Jacobian
  int null_rank = 0;       ///< rank of the projector after this level = remaining redundancy
  double s = 1;            ///< SNS scale factor of this level
  VecN contribution;       ///< this level's share of dq
};

/// The flags of StepReport::degraded as words ("damped scaled ..."), empty when none.
std::string describeDegraded(unsigned flags);

struct ArmReport {
  int n = 0;
  int task_rows = 0;          ///< specified rows of the arm's absolute task
  int dr = 0;                 ///< rank(P_X): the arm's own degree of redundancy (5.15)
  /// Diagonal of P_X = I - J_X^+ J_X: how much of the arm's self-motion joint j has; a
  /// critical joint whose entry is ~0 cannot be moved by the redundancy dr counts (5.17).
  VecN P_diag;
  double manipulability = 0;  ///< (3.18) of the arm's task rows
  VecN r;                     ///< relative manipulability per joint (6.2)
  Vec3 ellipse_axes = Vec3::Zero();   ///< velocity ellipse of the position rows
  Mat3 ellipse_dirs = Mat3::Identity();
  Pose ee = Pose::Identity();
};

struct StepReport {
  double t = 0;
  int n = 0;
  VecN dq;                       ///< commanded joint velocity, rad/s
  int levels = 0;
  std::array<LevelReport, kMaxLevels> level;
  // Relative task (4.9, 4.10)
  VecT e_R;                      ///< relative pose error in A_e
  double rel_pos_error = 0, rel_ori_error = 0;
  double rel_manipulability = 0;
  Vec3 rel_ellipse_axes = Vec3::Zero();
  Mat3 rel_ellipse_dirs = Mat3::Identity();
  MatN P_R;                      ///< projector of the top level (n x n)
  // Absolute task
  Vec3 p_Ad = Vec3::Zero(), v_Ad = Vec3::Zero();
  double path_error = 0;         ///< |p_Ad - p_Ae|, m
  // Joint limits (5.9-5.11) and supervisor (5.16-5.17)
  VecN w;                        ///< activation per joint (0 when not critical)
  VecN dq_limits;                ///< repulsive velocity H W (q_T - q)
  std::array<bool, kMaxDof> critical{}, raised{};
  // SNS
  double s = 1;                  ///< smallest scale factor over the levels
  std::array<bool, kMaxDof> saturated{};
  VecN lower, upper;             ///< velocity bounds used (after faults)
  int sns_iterations = 0;
  // Obstacle (5.4-5.6)
  ObstacleDistance closest;
  double k_a = 0;
  // Per arm and coupled redundancy
  int arms = 0;
  std::array<ArmReport, 2> arm;
  int dr_coupled = 0;            ///< n - rank of [J_R; master rows]: what the levels leave
  unsigned degraded = kDegradedNone;
};

/// Inputs that change every step.
struct ControlInput {
  double t = 0;
  const double* q = nullptr;      ///< n joint positions, arm 0 then arm 1
  Vec3 p_Ad = Vec3::Zero();       ///< desired master end-effector position, world
  Vec3 v_Ad = Vec3::Zero();       ///< its velocity
  const VecN* lower = nullptr;    ///< velocity bounds after faults (size n); null: model's
  const VecN* upper = nullptr;
  const std::array<bool, kMaxDof>* faulty = nullptr;
  const World* world = nullptr;   ///< obstacle distances (planar scenes), may be null
};

/// One priority level as assembled for a step.
struct TaskLevel {
  int priority = 0;
  unsigned tasks = 0;
  MatTN J_vel;   ///< rows that carry a desired velocity
  VecT x_vel;    ///< desired velocity with feedback (xdot_d + K e)
  MatTN J_proj;  ///< rows whose null space the lower levels must respect (superset)
  VecN v_js;     ///< joint-space velocity of objectives at this level
  VecN v_jl;     ///< joint-limit repulsive velocity at this level
  bool task = false, js = false, jl = false;
};

class Controller {
 public:
  /// Takes the scene's tasks, gains and controller settings; `q_init` (size n) fixes the
  /// grasp to hold and the orientations to keep.
  Controller(const Scene& scene, const double* q_init);
  /// Live edit (GUI): new tasks, gains, switches. Keeps the grasp and supervisor state.
  void setScene(const Scene& scene);
  const Scene& scene() const { return scene_; }

  /// Computes dq and fills the report. No heap allocation.
  void step(const ControlInput& in, StepReport& out);

  /// Kinematics of arm a at the last step (frames, Jacobian).
  const ChainData& chain(int a) const { return chain_[a]; }
  /// Relative pose being held (B_e in A_e).
  const Pose& relativeTarget() const { return rel_d_; }

 private:
  void buildLevels(const ControlInput& in, StepReport& out);
  void solve(int upto, const std::array<bool, kMaxDof>& free, const VecN& dqN,
             const std::array<double, kMaxLevels>& s, VecN& dq, StepReport* out,
             std::array<int, kMaxLevels>* ranks);
  void updateSupervisor(StepReport& out);
  void armTaskRows(int a, bool orientation, MatTN& J) const;
  void orientationTask(int a, const Mat3& R_d, double gain, MatTN& J, VecT& x) const;

  Scene scene_;
  int n_ = 0, nA_ = 0, nB_ = 0, arms_ = 1;
  Space space_ = Space::Planar;
  std::array<ChainData, 2> chain_;
  Pose rel_d_ = Pose::Identity();
  std::array<Mat3, 2> R0_;        ///< initial end-effector orientations
  std::array<VecN, 2> q_opt_;     ///< fault-tolerant configuration per arm (6.12)
  // Supervisor: detection order of critical joints and whether each is raised.
  std::array<int, kMaxDof> detect_order_{};
  std::array<bool, kMaxDof> raised_{};
  int detect_counter_ = 0;
  // Built each step
  int L_ = 0;
  std::array<TaskLevel, kMaxLevels> lv_{};
  int abs_level_ = -1, jl_level_ = -1;
  std::array<bool, kMaxDof> limit_raised_{};  ///< columns using the identity rule (5.14)
  std::array<bool, kMaxDof> raised_now_{};    ///< raised by the supervisor this step (5.17)
};

/// The combination of (5.16): M = P_X with the identity (I_free) put in place of the
/// columns of the joints raised by rule (5.14), and of the rows (LimitForm::Rows, C + B P_X
/// as printed) or columns (P_X B + C) of the joints the supervisor raised (5.17).
void supervisedProjector(const MatN& P_X, const MatN& I_free, const std::array<bool, kMaxDof>& by_rule,
                         const std::array<bool, kMaxDof>& by_supervisor, LimitForm form, MatN& M);

}  // namespace dal
