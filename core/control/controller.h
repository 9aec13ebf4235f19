#pragma once
// One control step of the dual-arm (or single-arm) redundancy resolution:
// prioritised task levels (relative grasp, absolute path, secondary tasks) combined by
// the thesis's successive projection (3.26, 4.15, 5.12) or the strict recursive form with
// augmented projectors (Siciliano-Slotine), optional SNS velocity saturation per level
// (3.21, 6.16-6.19), joint-limit priority rules (5.14) and the supervisor (5.16-5.17).
// The StepReport holds what commanding needs (dq, scales, flags, saturation, supervisor)
// every step, and what only teaching needs (null ranks, contributions, per-level task
// errors, manipulability, r_i, ellipses) when the input asks for it or report() is called.
#include <array>

#include "core/control/sns.h"
#include "core/math/linalg.h"
#include "core/kinematics/chain.h"
#include "core/model/scene.h"
#include "core/world/world.h"

namespace dal {

/// Ways a step degraded but still produced a safe command (design note 8).
enum Degraded : unsigned {
  kDegradedNone = 0,
  kSingular = 1u << 0,          ///< a task level lost rank (pinv truncated)
  kDamped = 1u << 1,            ///< DLS inverse in use
  kScaled = 1u << 2,            ///< SNS scaled a task (s < 1)
  kSupervisorRaised = 1u << 3,  ///< a critical joint was raised to the absolute level
  kInfeasible = 1u << 4,        ///< bounds could not all be met (even s = 0 could not keep a
                                ///< higher level within them); command clipped
  kNonFinite = 1u << 5,         ///< non-finite input or result; zero velocity commanded
  kFaultClipped = 1u << 6,      ///< a faulty joint could not give the commanded velocity
  kOverspeed = 1u << 7,         ///< a commanded rate exceeds its bound (only SNS bounds them)
  kGraspLost = 1u << 8,         ///< the relative error e_R exceeds the grasp tolerance below:
                                ///< the object is no longer held, whatever caused it
};

/// The rule that put a critical joint's repulsive velocity at the absolute task's priority
/// instead of through its null space (section 5.2): StepReport::raised_by, per joint.
enum class RaisedBy : unsigned char {
  None,
  Supervisor,  ///< (5.16)-(5.17): B_AB, C_AB; the arm's redundancy was used up by joints detected before
  P_IB,        ///< (5.14): arm A non-redundant, P_AB replaced by P_IB = [I 0; 0 P_B]
  P_IA,        ///< (5.14): arm B non-redundant, P_AB replaced by P_IA = [P_A 0; 0 I]
  Identity,    ///< (5.14): I_AB in place of P_AB (no arm redundant, or the scene's rule says identity)
};
/// The rule's name, "supervisor", "P_IB", "P_IA" or "identity" (empty for None), and the
/// equation that defines it, "(5.17)" or "(5.14)".
const char* raisedByName(RaisedBy r);
const char* raisedByEquation(RaisedBy r);

/// Grasp tolerance of kGraspLost: a relative pose error beyond this no longer holds an
/// object. Every preset stays below it (the identity-wrench drift of 5.1 reaches 4.9 mm);
/// unbounded rates on a far target (Euler's (2.27) residual) go past it.
constexpr double kGraspPosTolerance = 0.01;  ///< m
constexpr double kGraspOriTolerance = 0.05;  ///< rad

struct LevelReport {
  // Every step:
  int priority = 0;
  unsigned tasks = 0;      ///< bit (1 << int(TaskType)) per task in the level
  int rows = 0;            ///< task rows (0 for joint-space levels)
  int rank = 0;            ///< rank of the level's (reduced/projected) Jacobian
  double s = 1;            ///< SNS scale factor of this level
  bool infeasible = false; ///< SNS: even s = 0 left a joint out of bounds at this level
  int sns_first = 0;       ///< SNS: this level's iterations are StepReport::sns entries
  int sns_count = 0;       ///<   [sns_first, sns_first + sns_count)
  // Teaching (StepReport::teaching):
  int null_rank = 0;       ///< rank of the projector after this level = remaining redundancy
  /// The thesis's coupled degree of redundancy left after this level (5.3, 5.8): n minus
  /// the rank of the task rows of this and the higher levels, minus one for each scalar
  /// objective of a joint-space level (s* = 1 of 5.8: obstacle, manipulability, mid-range,
  /// fault tolerance) and one per critical joint of the joint-limit task (what the supervisor
  /// counts against rank P, 5.17); never below 0. Unlike null_rank of the successive form
  /// (3.26), which is the rank of a product of projectors, it is what the tasks together leave.
  int dr = 0;
  VecN contribution;       ///< this level's share of dq
  /// True when the level is met exactly: task rows, s > 0, full rank, undamped, and no
  /// raised joint shares its priority (5.16). Then task_error is round-off.
  bool exact = false;
  /// |J_k dq_k - s_k x_k|_inf, m/s or rad/s: the strict form checks the whole command dq;
  /// the successive form its own nested term dq_k = dq_N + v_k + P_k (v_k+1 + ...) as
  /// (3.26, 5.12, 6.16) compose it (for the top level that is dq itself).
  double task_error = 0;
  /// The terms of the level's equation as the step used them, for the Equations dock: its
  /// task rows J_k (J_R for the grasp, [J_A 0] for the path), the desired task velocity
  /// split into its feed-forward xdot_d and its feedback K e (x_k = xdot_d + K e, 2.29,
  /// 4.9, 5.2), the joint-space velocity entering at the level (k_a grad|w| 5.5,
  /// H W (q_T - q) 5.9-5.10, grad H 6.14; before any projector) and the level's own term
  /// before the projectors of the levels above (successive: v_k + P_k q^+_k, 4.15 / 6.16;
  /// strict: the same as contribution). xdot_d and K e are split only by a step whose input
  /// asked for the report (ControlInput::report); report() after another step leaves them empty.
  MatTN J;
  VecT xdot_d, Ke;
  VecN q_plus;
  VecN term;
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
  double orientation_error = 0;  ///< |e_O| of the orientation task (3.2.5) toward its target, rad
  // Joint limits (5.9-5.11) and supervisor (5.16-5.17)
  VecN w;                        ///< activation per joint (0 when not critical)
  VecN dq_limits;                ///< repulsive velocity H W (q_T - q)
  std::array<bool, kMaxDof> critical{}, raised{};
  std::array<RaisedBy, kMaxDof> raised_by{};  ///< why each raised joint is raised (None when not)
  // SNS
  double s = 1;                  ///< smallest scale factor over the levels
  std::array<bool, kMaxDof> saturated{};  ///< zero columns of W_R (6.17): joints SNS holds at q_f
  VecN q_f;                      ///< teaching: the velocities the saturated joints are held at (6.16)
  VecN lower, upper;             ///< velocity bounds used (after faults)
  int sns_iterations = 0;
  /// Every intermediate command of the SNS search (whole dq, level being saturated, joint
  /// saturated next, that level's scale), level by level: the thesis's iterations
  /// (3.22)-(3.24) for each level. Empty unless the solver is SNS.
  SnsTrace sns;
  // Obstacle (5.4-5.6)
  ObstacleDistance closest;
  double k_a = 0;
  // Per arm and coupled redundancy
  int arms = 0;
  std::array<ArmReport, 2> arm;
  int dr_coupled = 0;            ///< n - rank of [J_R; master rows]: what the levels leave
  unsigned degraded = kDegradedNone;
  /// True when the teaching quantities (marked above; per-arm manipulability, r, ellipses
  /// and the relative ellipse too) were computed for this step. arm[].dr and dr_coupled are
  /// always computed when a joint-limit task is present (the supervisor reads them).
  bool teaching = false;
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
  /// Forward kinematics (frames, forwardKinematics) of each arm at exactly `q`, when the
  /// caller has it (the simulation computes it for the world): the step then only adds the
  /// Jacobians. Null: the step computes it.
  const ChainData* frames = nullptr;
  /// The closest obstacle pair to use instead of world->closest(): a recorded step
  /// evaluated again (Simulation::reevaluate) has the pair the step had, not a world.
  const ObstacleDistance* closest = nullptr;
  /// Also compute the teaching quantities (StepReport::teaching). Off for sweeps and
  /// benchmarks: the command is the same either way.
  bool report = true;
};

/// One priority level as assembled for a step.
struct TaskLevel {
  int priority = 0;
  unsigned tasks = 0;
  MatTN J_vel;   ///< rows that carry a desired velocity
  VecT x_vel;    ///< desired velocity with feedback (xdot_d + K e)
  VecT xdot_d, Ke;  ///< its two parts, kept for the report (LevelReport::xdot_d, Ke)
  MatTN J_proj;  ///< rows whose null space the lower levels must respect (superset)
  VecN v_js;     ///< joint-space velocity of objectives at this level
  VecN v_jl;     ///< joint-limit repulsive velocity at this level
  bool task = false, js = false, jl = false;
};

/// A step's view of the controller while it assembles its levels: what a task's builder
/// (TaskKind::build, task_table.h) reads, and the level and report it writes.
struct TaskBuild {
  const Scene& scene;
  Space space;
  int arms, nA, nB, n;
  const std::array<ChainData, 2>& chain;
  const Pose& rel_d;                 ///< relative pose being held (4.9)
  const std::array<Mat3, 2>& R0;     ///< initial end-effector orientations
  const std::array<VecN, 2>& q_opt;  ///< fault-tolerant configuration per arm (6.12)
  const ControlInput& in;
  StepReport& out;
  TaskLevel& lv;                     ///< the level being built
  int offset(int a) const { return a ? nA : 0; }
  int dof(int a) const { return a ? nB : nA; }
  /// Rows of arm a's own task (position, plus orientation if asked), embedded in n columns.
  void armRows(int a, bool orientation, MatTN& J) const;
  /// Orientation rows of arm a and their desired velocity K e_o toward R_d (4.10, 2.29).
  /// Rows and gain * error of arm a's orientation toward R_d; |error| (rad) into *error if given.
  void orientationTask(int a, const Mat3& R_d, double gain, MatTN& J, VecT& x, double* error = nullptr) const;
  /// Appends task rows J with desired velocity xdot_d + Ke (feed-forward and feedback) to the
  /// level, both to the rows it meets and to the rows whose null space the lower levels keep.
  void addTaskRows(const MatTN& J, const VecT& xdot_d, const VecT& Ke);
  /// Appends rows that only bound the lower levels (P_ab of 4.16).
  void addProjectorRows(const MatTN& J);
};

/// What the supervisor remembers from one step to the next (5.17, Fig. 5.21): the detection
/// order of the critical joints and which are raised. With the scene, the initial q and a
/// step's input, it is all a step depends on (a recorded step can be evaluated again).
struct SupervisorMemory {
  std::array<int, kMaxDof> detect_order{};
  std::array<bool, kMaxDof> raised{};
  int detect_counter = 0;
};

class Controller : private SnsStack {
 public:
  /// Takes the scene's tasks, gains and controller settings; `q_init` (size n) fixes the
  /// grasp to hold and the orientations to keep.
  Controller(const Scene& scene, const double* q_init);
  /// Live edit (GUI): new tasks, gains, switches. Keeps the grasp and supervisor state.
  void setScene(const Scene& scene);
  const Scene& scene() const { return scene_; }

  /// Computes dq and fills the report (the teaching part if in.report). No heap allocation.
  void step(const ControlInput& in, StepReport& out);
  /// Teaching quantities of the last step, from its factorisations (what step() adds when
  /// in.report is set). `out` must be the report of that step. No heap allocation.
  void report(StepReport& out) const;

  /// Kinematics of arm a at the last step (frames, Jacobian).
  const ChainData& chain(int a) const { return chain_[a]; }
  /// Relative pose being held (B_e in A_e).
  const Pose& relativeTarget() const { return rel_d_; }
  /// The supervisor's memory after the last step, and to set before a step is evaluated again.
  SupervisorMemory supervisorMemory() const { return {detect_order_, raised_, detect_counter_}; }
  void setSupervisorMemory(const SupervisorMemory& m) {
    detect_order_ = m.detect_order;
    raised_ = m.raised;
    detect_counter_ = m.detect_counter;
  }

 private:
  // One level's factorisation for the current saturation set.
  struct LevelFactor {
    LevelInverse vel;    ///< of J_k W (successive) or J_k P_k-1 (strict)
    MatNT B;             ///< successive: orthonormal rows whose span P_k removes
    int q1 = 0;          ///< strict: columns of Qaug_ after this level
  };
  using MatNC = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, 2 * kMaxLevels>;

  void buildLevels(const ControlInput& in, StepReport& out);
  void armRedundancy(StepReport& out, bool rank) const;
  /// dr_coupled down to the absolute level; with `levels`, also every level's dr (teaching).
  void coupledRedundancy(StepReport& out, bool levels = false) const;
  // SnsStack: the hierarchy's command for a saturation set, dq = c + sum_k s_k a_k.
  int levels() const override { return printed() ? std::min(L_, 1) : L_; }
  /// (6.16) read as printed: one scale, on the top level (SnsComposition::Printed).
  bool printed() const {
    return scene_.controller.solver == Solver::SNS && scene_.controller.hierarchy == Hierarchy::Successive &&
           scene_.controller.sns_composition == SnsComposition::Printed;
  }
  bool hasTask(int k) const override { return lv_[k].task; }
  bool terms(const std::array<bool, kMaxDof>& free, const VecN& dqN, SnsTerms& t, int upto,
             const std::array<int, kMaxLevels>* base) override;
  void keep() override { best_ = cur_; }
  void recall() override { cur_ = best_; }
  bool termsSuccessive(const VecN& dqN, SnsTerms& t, int upto, const std::array<int, kMaxLevels>* base);
  bool termsStrict(const VecN& dqN, SnsTerms& t, int upto, const std::array<int, kMaxLevels>* base);
  bool rankLost(int k, const MatTN& JW, int upto, const std::array<int, kMaxLevels>* base) const;
  void clearLevel(int k, SnsTerms& t);
  bool factorLevel(int k, const MatTN& J_reduced, SnsTerms& t, int upto, const std::array<int, kMaxLevels>* base);
  void factorVelocity(const MatTN& J, LevelFactor& f) const;
  void velocity(const LevelFactor& f, const VecT& b, VecN& y) const;
  void projectSuccessive(int k, VecN& u) const;
  void pseudoProject(int k, VecN& u) const;
  void projectStrict(int cols, VecN& u) const;
  bool limitBelowAbsolute(int k) const;
  void limitCombination(const MatN& P_X, const VecN& v, VecN& out) const;
  void successiveProjector(int k, MatN& P) const;
  void strictProjector(int cols, MatN& P) const;
  void teachSuccessive(StepReport& out) const;
  void teachStrict(StepReport& out) const;
  void updateSupervisor(StepReport& out);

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
  // The last step's saturation set, scales and factorisations (report() reads them).
  std::array<bool, kMaxDof> free_{};
  VecN dqN_;
  std::array<double, kMaxLevels> s_{};
  int kept_ = kMaxLevels;  ///< levels the command holds (an infeasible level and those below are left out)
  /// The factorisations of one saturation set. Two buffers: the SNS keeps the best set's
  /// in one while it tries further saturations in the other, so going back to it costs no
  /// factorisation (keep / recall).
  struct Factors {
    std::array<LevelFactor, kMaxLevels> fa{};
    MatN Qaug;                    ///< strict: orthonormal rows of [J_1; ...; J_k] W
    VecN wmask;                   ///< W: 1 on the free joints, 0 on the saturated ones
  };
  std::array<Factors, 2> buf_{};
  int cur_ = 0, best_ = 0;
  Factors& F() { return buf_[cur_]; }
  const Factors& F() const { return buf_[cur_]; }
  ThinQR extra_;                  ///< scratch: the projector rows beyond the velocity rows
  SnsTerms terms_;
};

/// The combination of (5.16): M = P_X with the identity (I_free) put in place of the
/// columns of the joints raised by rule (5.14), and of the rows (LimitForm::Rows, C + B P_X
/// as printed) or columns (P_X B + C) of the joints the supervisor raised (5.17).
void supervisedProjector(const MatN& P_X, const MatN& I_free, const std::array<bool, kMaxDof>& by_rule,
                         const std::array<bool, kMaxDof>& by_supervisor, LimitForm form, MatN& M);

}  // namespace dal
