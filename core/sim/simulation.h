#pragma once
// Fixed-step simulation of a scene: path -> controller -> Euler integration (2.27) ->
// Box2D world -> recorder. Deterministic: the same scene gives the same trajectory bit
// for bit (no wall clock, no threads, no unordered containers in the loop).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/control/controller.h"
#include "core/control/task_share.h"
#include "core/world/world.h"

namespace dal {

/// One recorded instant: q(t) and the dq commanded at t (the first row is t = 0; after a
/// run() the last row is t = T, whose dq is commanded but not integrated).
struct Sample {
  double t = 0;
  /// Path time tau the desired motion was evaluated at (controller.time_law): t under the
  /// clock law; under the scaled law tau(0) = 0 and dtau/dt = s of the path's level.
  double tau = 0;
  VecN q, dq;
  double s = 1;
  double rel_pos_error = 0, rel_ori_error = 0, path_error = 0;
  double min_distance = 0;      ///< NaN-free: +inf written as empty in CSV when no obstacle
  int contacts = 0;             ///< touching pairs at this step
  VecN w, r;                    ///< activations; relative manipulability (arm A then B)
  double manipulability_A = 0, manipulability_B = 0;
  std::array<bool, kMaxDof> saturated{}, raised{};
  std::array<RaisedBy, kMaxDof> raised_by{};  ///< StepReport::raised_by: the rule of each raised joint
  unsigned degraded = 0;
  VecN lower, upper;            ///< velocity bounds in force (faults applied)
  // Kinematics the views read, from the frames the step computed (once per sample, not per
  // frame drawn or plot refreshed): the master's end-effector pose T_Ae in the world (2.10;
  // the end-effector plot, the 3D view's trail), and the absolute task's share of the command
  // (5.2, task_share.h; its plot, the Null space dock), both with the scene as it was at the step.
  Pose T_Ae = Pose::Identity();
  AbsoluteTaskShare absolute;
};

/// What a recorded step's controller read besides its Sample (q, t, velocity bounds): the
/// supervisor's memory before the step (5.17), the desired motion of the master (the path
/// at tau, or a dragged target), the closest obstacle pair (5.4) and the faulty joints.
/// With the Sample, enough to evaluate that step again (Simulation::reevaluate).
struct StepContext {
  SupervisorMemory supervisor;
  Vec3 p_Ad = Vec3::Zero(), v_Ad = Vec3::Zero();
  ObstacleDistance closest;
  std::array<bool, kMaxDof> faulty{};
};

/// Summary metrics of a run, by name (the names expectations refer to).
using Metrics = std::map<std::string, double>;

class Simulation {
 public:
  /// Throws dal::Error if the scene is not valid.
  explicit Simulation(const Scene& scene);
  ~Simulation();

  void reset();
  /// One fixed step of dt: evaluates (and records) the controller at t, then integrates.
  void step();
  /// Runs until t >= duration (scene's duration unless given), then records the state
  /// reached at T as the last sample; progress(t) every ~1 %.
  void run(double duration = -1, const std::function<void(double)>& progress = {});

  /// Evaluates and records the state reached at t(), once (run() ends with it): the last
  /// sample of a finished run. A later step() does not evaluate that instant again.
  void finish();

  /// Live edits (GUI): tasks, gains, switches, obstacles, faults. Arms must not change.
  void setScene(const Scene& scene);
  const Scene& scene() const { return scene_; }
  /// Moves the absolute task's target (path becomes Hold at p).
  void setTarget(const Vec3& p);
  /// Injects a fault now (time is ignored) or schedules it (time in the future).
  void addFault(const FaultSpec& f);
  void clearFaults();

  double t() const { return t_; }
  /// Path time tau at t() (see Sample::tau): equal to t() under the clock law.
  double tau() const { return tau_; }
  int steps() const { return steps_; }
  const VecN& q() const { return q_; }
  const StepReport& report() const { return report_; }
  /// The context of the last evaluated step (that of report() and of the last sample).
  const StepContext& context() const { return context_; }
  /// The report of a recorded step, evaluated again with the teaching quantities on: a new
  /// controller on the scene as it is now, from the initial q, given the step's context and
  /// its sample's q, t and velocity bounds. Equal to the report the step had (dq to round-off)
  /// unless the tasks, gains or switches were edited live since; a target drag, obstacle
  /// motion or fault is in the context and is reproduced.
  StepReport reevaluate(const Sample& x, const StepContext& c) const;
  const Controller& controller() const { return *controller_; }
  const World& world() const { return *world_; }
  /// An obstacle was moved, added or removed since the last step: the world's distances and
  /// contacts are those of the new poses, the report's (closest pair, k_a) of the old ones.
  /// What is shown until the next step comes from the world.
  bool worldEditedSinceStep() const { return world_edit_step_ == steps_; }
  const std::vector<Sample>& samples() const { return samples_; }
  /// Keep at most this many samples (GUI ring); 0 = all (headless).
  void setRecordLimit(size_t n) { record_limit_ = n; }
  /// Records into `buffer` (its contents dropped) when it holds at least the samples reserved
  /// here: a sweep's worker hands each run the buffer of its last, whose pages are already in
  /// memory (first touching a fresh record, 15 MB in a fault scene, took about a sixth of the
  /// window's first sweep). Else it keeps its own.
  void recordInto(std::vector<Sample>&& buffer);
  /// The record's buffer, handed on to the next run (this simulation's samples go with it).
  std::vector<Sample> takeSampleBuffer() { return std::move(samples_); }
  /// Ask the controller for its teaching quantities each step (default). Off for sweeps
  /// and benchmarks: the command is the same, the samples' r_i and manipulability are 0.
  void setReport(bool on) { report_on_ = on; }
  Metrics metrics() const;
  double wallTime() const { return wall_s_; }
  /// Velocity bound multiplier per joint from the faults active at time t (1 = healthy).
  void faultBounds(double t, VecN& lower, VecN& upper, std::array<bool, kMaxDof>& faulty) const;

 private:
  void evaluate();  ///< controller at t_, fault clip, record; sets evaluated_
  void record();
  Scene scene_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<World> world_;
  /// The frames step() computed for the world, at q = frames_q_ with the current scene: the
  /// next control step takes them instead of computing them again (empty: none).
  std::array<ChainData, 2> frames_;
  VecN frames_q_;
  std::vector<FaultSpec> faults_;
  VecN q_, q0_;
  double t_ = 0;
  double tau_ = 0;  ///< path time (controller.time_law): t_ - lag_
  double lag_ = 0;  ///< integral of (1 - s) dt under the scaled law, 0 under the clock law
  int steps_ = 0;
  StepReport report_;
  StepContext context_;
  VecN lower_, upper_, dq_exec_;  ///< bounds in force at t_ and the dq integrated from t_
  bool evaluated_ = false;        ///< the state at t_ has been evaluated and recorded
  bool fault_r_taken_ = false;    ///< fault_r_* (r_i at the first fault's instant) recorded
  std::vector<Sample> samples_;
  size_t record_limit_ = 0;
  bool report_on_ = true;
  double wall_s_ = 0;
  // Running metrics (over all steps, also when samples are trimmed), in slots whose names
  // are built once per scene (metricTable), so recording a step builds no string.
  struct Acc {
    double v = 0;
    bool set = false;  ///< the metric exists (some are only there once they happen)
  };
  enum GlobalMetric : int {
    kMaxRelPos, kMaxRelOri, kMaxPath, kFinalPath, kSumPath, kRecorded, kMinObstacle, kMinScaling,
    kVelViolations, kJlViolations, kMaxJlViolation, kMaxVelExcess, kRaisedSteps, kDegradedSteps, kFinalTau,
    kMaxOri, kFinalOri, kFirstRaisedT, kFirstContactT, kFirstDampedT, kContactsObject, kGlobalMetrics
  };
  enum JointMetric : int {
    kMaxQ, kMinQ, kMaxAbsDq, kFinalR, kFaultR, kFinalQ, kMaxJlViolationJ, kMaxNullDiagCritical,
    kMinNullDiagCritical, kNullDiagFirstCritical, kFirstCriticalT, kLastCriticalT, kFirstSaturatedT, kContactsLink,
    kJointMetrics
  };
  void metricTable();  ///< names and joint limits of the slots, from scene_
  Acc& acc(int g) { return acc_[g]; }
  Acc& acc(int joint, int m) { return acc_[kGlobalMetrics + kJointMetrics * joint + m]; }
  std::vector<Acc> acc_;
  std::vector<std::string> acc_names_;
  std::vector<double> limit_lo_, limit_hi_;  ///< per joint: model limits tightened by q_L
  /// The joint-limit task's watched joints (column, spec), kept also when the task is off:
  /// first_critical_t_ and last_critical_t_ read their threshold zones (5.2.1) either way.
  std::vector<std::pair<int, CriticalJoint>> watched_;
  bool timing_ = true;                       ///< step()/evaluate() time themselves (run() times its loop)
  int contact_events_start_ = 0;
  int world_edit_step_ = -1;  ///< steps_ at the last obstacle edit
};

/// Checks each expectation against the metrics: value, bound, pass.
struct ExpectationResult {
  Expectation e;
  double value = 0;
  bool known = false, passed = false;
};
std::vector<ExpectationResult> checkExpectations(const Scene& s, const Metrics& m);

/// A finished run: its metrics checked against its scene's expectations.
struct RunResult {
  Metrics metrics;
  std::vector<ExpectationResult> expectations;
  bool passed = true;  ///< every expectation known and met
  std::string error;   ///< non-empty: the run failed
};
RunResult evaluateRun(const Scene& s, const Simulation& sim);

/// Scale of the level that holds the absolute task in a step's report (1 without one): the
/// s of dtau/dt = s under TimeLaw::Scaled.
double pathLevelScale(const StepReport& r);

/// CSV of the samples (header + one row per step), columns documented in the README; a
/// `tau` column after `t` when the scene's time law is scaled.
std::string trajectoryCsv(const Scene& s, const std::vector<Sample>& samples);

}  // namespace dal
