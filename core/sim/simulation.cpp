#include "core/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>

#include "core/control/objectives.h"
#include "core/control/path.h"
#include "core/sim/quantity.h"

namespace dal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A metric slot: the first value creates it, later ones replace it if larger (smaller).
template <class A>
void maxInto(A& a, double v) {
  if (!a.set || v > a.v) a.v = v;
  a.set = true;
}
template <class A>
void minInto(A& a, double v) {
  if (!a.set || v < a.v) a.v = v;
  a.set = true;
}
template <class A>
void setTo(A& a, double v) {
  a.v = v;
  a.set = true;
}
template <class A>
void addTo(A& a, double v) {  // as map[k] += v: created at 0
  if (!a.set) a.v = 0;
  a.v += v;
  a.set = true;
}
}  // namespace

namespace {
// Upper bound on how far an arm's tool point can get from its base.
double reach(const RobotModel& m) { return m.reach(); }

// A relative target farther apart than the two arms can ever be is refused up front.
void checkGraspReachable(const Scene& s) {
  if (s.arms.size() != 2) return;
  for (size_t k = 0; k < s.tasks.size(); ++k) {
    const TaskSpec& t = s.tasks[k];
    if (t.type != TaskType::Relative || t.relative_from_initial || t.relative_target.size() < 2)
      continue;
    const int pr = positionRows(s.space());
    double d2 = 0;
    for (int i = 0; i < pr && i < static_cast<int>(t.relative_target.size()); ++i)
      d2 += t.relative_target[i] * t.relative_target[i];
    const double need = std::sqrt(d2);
    const double most = reach(s.arms[0].model) + reach(s.arms[1].model) +
                        (s.arms[0].base.translation() - s.arms[1].base.translation()).norm();
    if (need > most)
      throw Error("tasks[" + std::to_string(k) + "].target: the grasp cannot be reached: the end-effectors would be " +
                  std::to_string(need) + " m apart, the arms reach at most " + std::to_string(most) + " m apart");
  }
}
}  // namespace

Simulation::Simulation(const Scene& scene) : scene_(scene) {
  validate(scene_);
  checkGraspReachable(scene_);
  reset();
}

Simulation::~Simulation() = default;

void Simulation::recordInto(std::vector<Sample>&& buffer) {
  if (buffer.capacity() < samples_.capacity()) return;
  buffer.clear();
  buffer.insert(buffer.end(), std::make_move_iterator(samples_.begin()), std::make_move_iterator(samples_.end()));
  samples_.swap(buffer);  // the reservation made here, never touched, leaves with `buffer`
}

void Simulation::reset() {
  const int n = scene_.dof();
  q0_.resize(n);
  for (int a = 0, i = 0; a < static_cast<int>(scene_.arms.size()); ++a)
    for (double v : scene_.arms[a].q0) q0_(i++) = v;
  q_ = q0_;
  t_ = 0;
  tau_ = lag_ = 0;
  steps_ = 0;
  faults_ = scene_.faults;
  controller_ = std::make_unique<Controller>(scene_, q_.data());
  frames_q_.resize(0);
  world_ = std::make_unique<World>(scene_);
  std::array<ChainData, 2> ch;
  for (size_t a = 0; a < scene_.arms.size(); ++a) ch[a] = controller_->chain(static_cast<int>(a));
  world_->syncArms(ch.data(), static_cast<int>(scene_.arms.size()));
  contact_events_start_ = world_->contactEvents();
  world_edit_step_ = -1;
  samples_.clear();
  if (record_limit_ == 0) {
    const double steps = scene_.duration / scene_.dt;
    if (steps < 2e6) samples_.reserve(static_cast<size_t>(steps) + 2);
  }
  acc_.clear();
  metricTable();
  wall_s_ = 0;
  report_ = StepReport{};
  evaluated_ = false;
  fault_r_taken_ = false;
}

void Simulation::setScene(const Scene& scene) {
  validate(scene);
  if (scene.arms.size() != scene_.arms.size() || scene.dof() != scene_.dof())
    throw Error("a live edit cannot change the arms; reload the scene instead");
  // The controller checks what it can stack (row budget) and throws before it changes
  // anything; only then does the simulation take the scene, so a refused edit leaves both
  // as they were.
  controller_->setScene(scene);
  const Scene old = scene_;
  scene_ = scene;
  frames_q_.resize(0);  // an edit may move a base or change a link
  // Obstacles edited in place move in the world; added/removed ones rebuild it.
  if (scene.obstacles.size() != old.obstacles.size() || scene.object != old.object) {
    world_ = std::make_unique<World>(scene_);
    std::array<ChainData, 2> ch;
    for (size_t a = 0; a < scene_.arms.size(); ++a) ch[a] = controller_->chain(static_cast<int>(a));
    world_->syncArms(ch.data(), static_cast<int>(scene_.arms.size()));
    world_->refreshContacts();
    world_edit_step_ = steps_;
  } else {
    bool moved = false;
    for (size_t i = 0; i < scene.obstacles.size(); ++i)
      if (!(scene.obstacles[i].center == old.obstacles[i].center)) {
        world_->setObstacleCenter(static_cast<int>(i), scene.obstacles[i].center);
        moved = true;
      }
    if (moved) {
      world_->refreshContacts();
      world_edit_step_ = steps_;
    }
  }
  faults_ = scene_.faults;
  metricTable();
}

void Simulation::metricTable() {
  // Slot names as the metrics map spells them; kept values survive (a live edit keeps the
  // running metrics), new slots start unset.
  static const char* kGlobal[kGlobalMetrics] = {
      "max_relative_position_error", "max_relative_orientation_error", "max_path_error", "final_path_error",
      "sum_path_error", "recorded", "min_obstacle_distance", "min_task_scaling", "velocity_bound_violations",
      "joint_limit_violations", "max_joint_limit_violation", "max_velocity_bound_excess", "raised_steps",
      "degraded_steps", "final_tau", "max_orientation_error", "final_orientation_error", "first_raised_t",
      "first_contact_t", "first_damped_t", "contacts_object"};
  static const char* kJoint[kJointMetrics] = {
      "max_q_",          "min_q_",         "max_abs_dq_",       "final_r_",
      "fault_r_",        "final_q_",       "max_joint_limit_violation_", "max_null_diag_critical_",
      "min_null_diag_critical_", "null_diag_first_critical_", "first_critical_t_", "last_critical_t_",
      "first_saturated_t_", "contacts_link_"};
  const int n = scene_.dof();
  const size_t slots = kGlobalMetrics + static_cast<size_t>(kJointMetrics) * n;
  if (acc_.size() != slots) acc_.assign(slots, Acc{});
  acc_names_.assign(kGlobal, kGlobal + kGlobalMetrics);
  limit_lo_.assign(n, 0);
  limit_hi_.assign(n, 0);
  const TaskSpec* jl = scene_.findTask(TaskType::JointLimits);
  watched_.clear();
  if (jl)
    for (const CriticalJoint& c : jl->joints)
      watched_.push_back({(c.arm ? scene_.arms[0].model.dof() : 0) + c.joint, c});
  for (int a = 0, i = 0; a < static_cast<int>(scene_.arms.size()); ++a) {
    const RobotModel& m = scene_.arms[a].model;
    for (int j = 0; j < m.dof(); ++j, ++i) {
      const std::string lab = jointLabel(scene_, a, j);
      for (const char* pre : kJoint) acc_names_.push_back(pre + lab);
      // Limits: the model's, tightened by the joint-limit task's q_L (Tables 5.1, 5.4, 5.6).
      double lo = m.joints[j].continuous ? -kInf : m.joints[j].lower;
      double hi = m.joints[j].continuous ? kInf : m.joints[j].upper;
      if (jl)
        for (const CriticalJoint& c : jl->joints)
          if (c.arm == a && c.joint == j) {
            lo = std::max(lo, c.limit_lower);
            hi = std::min(hi, c.limit_upper);
          }
      limit_lo_[i] = lo;
      limit_hi_[i] = hi;
    }
  }
}

void Simulation::setTarget(const Vec3& p) {
  Scene s = scene_;
  for (TaskSpec& t : s.tasks)
    if (t.type == TaskType::Absolute) {
      t.path.kind = Path::Kind::Hold;
      t.path.to = p;
    }
  controller_->setScene(s);
  scene_ = std::move(s);
}

void Simulation::addFault(const FaultSpec& f) {
  FaultSpec g = f;
  if (g.time < t_) g.time = t_;
  faults_.push_back(g);
  scene_.faults = faults_;
}

void Simulation::clearFaults() {
  faults_.clear();
  scene_.faults.clear();
}

void Simulation::faultBounds(double t, VecN& lower, VecN& upper,
                             std::array<bool, kMaxDof>& faulty) const {
  const int n = scene_.dof();
  lower.resize(n);
  upper.resize(n);
  faulty.fill(false);
  std::array<int, 2> off{0, scene_.arms[0].model.dof()};
  for (int a = 0, i = 0; a < static_cast<int>(scene_.arms.size()); ++a)
    for (const JointSpec& j : scene_.arms[a].model.joints) {
      lower(i) = -j.velocity;
      upper(i) = j.velocity;
      ++i;
    }
  // PLJTF: the bound shrinks by the lost fraction; a locked joint cannot move (6.4).
  for (const FaultSpec& f : faults_) {
    if (f.time > t + 1e-12) continue;
    const int i = off[f.arm] + f.joint;
    const double factor = f.kind == FaultSpec::Kind::Locked ? 0.0 : (1.0 - f.reduction);
    upper(i) = std::min(upper(i), scene_.arms[f.arm].model.joints[f.joint].velocity * factor);
    lower(i) = -upper(i);
    faulty[i] = true;
  }
}

// A faulty joint physically cannot exceed its reduced bound, whatever is commanded: the
// velocity integrated, and the flag when it differs from the command.
static void faultClip(StepReport& r, const std::array<bool, kMaxDof>& faulty, int n, VecN& dq_exec) {
  dq_exec = r.dq;
  for (int i = 0; i < n; ++i)
    if (faulty[i]) {
      dq_exec(i) = std::min(r.upper(i), std::max(r.lower(i), dq_exec(i)));
      if (std::abs(dq_exec(i) - r.dq(i)) > 1e-12) r.degraded |= kFaultClipped;
    }
}

StepReport Simulation::reevaluate(const Sample& x, const StepContext& c) const {
  const int n = scene_.dof();
  if (x.q.size() != n || x.lower.size() != n || x.upper.size() != n)
    throw Error("reevaluate: the sample does not belong to this scene's arms");
  Controller ctl(scene_, q0_.data());
  ctl.setSupervisorMemory(c.supervisor);
  ControlInput in;
  in.t = x.t;
  in.q = x.q.data();
  in.lower = &x.lower;
  in.upper = &x.upper;
  in.faulty = &c.faulty;
  in.closest = &c.closest;
  in.p_Ad = c.p_Ad;
  in.v_Ad = c.v_Ad;
  in.report = true;
  StepReport r;
  ctl.step(in, r);
  VecN dq_exec;
  faultClip(r, c.faulty, n, dq_exec);
  return r;
}

void Simulation::evaluate() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = timing_ ? Clock::now() : Clock::time_point{};
  const int n = scene_.dof();
  std::array<bool, kMaxDof> faulty;
  faultBounds(t_, lower_, upper_, faulty);
  ControlInput in;
  in.t = t_;
  in.q = q_.data();
  in.lower = &lower_;
  in.upper = &upper_;
  in.faulty = &faulty;
  in.world = world_.get();
  in.report = report_on_;
  if (frames_q_.size() == n && frames_q_ == q_) in.frames = frames_.data();
  if (const TaskSpec* abs = scene_.findTask(TaskType::Absolute)) {
    // The path at its own time tau (= t under the clock law; time_law).
    evaluatePath(abs->path, tau_, in.p_Ad, in.v_Ad);
  } else {
    in.p_Ad = controller_->chain(scene_.master).ee.translation();
  }
  context_.supervisor = controller_->supervisorMemory();
  context_.p_Ad = in.p_Ad;
  context_.v_Ad = in.v_Ad;
  context_.closest = world_->closest();
  context_.faulty = faulty;
  controller_->step(in, report_);
  faultClip(report_, faulty, n, dq_exec_);
  record();
  evaluated_ = true;
  if (timing_) wall_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Simulation::step() {
  // The state at t is evaluated (and recorded) once: by this step, or already by run()'s
  // final sample when the simulation goes on after a run.
  if (!evaluated_) evaluate();
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = timing_ ? Clock::now() : Clock::time_point{};
  q_ += dq_exec_ * scene_.dt;  // Euler (2.27)
  t_ = (steps_ + 1) * scene_.dt;  // no accumulated round-off in time
  // Path time: the clock, or tau' = s (Flacco's time law): the path's own time advances by
  // the scale its level was given at this step, so a scaled path waits instead of running
  // ahead of the arm (Euler, like q). Kept as tau = t - lag with lag' = 1 - s, so a run whose
  // path is never scaled has tau == t bit for bit.
  if (scene_.controller.time_law == TimeLaw::Scaled) lag_ += (1.0 - pathLevelScale(report_)) * scene_.dt;
  else lag_ = 0;
  tau_ = t_ - lag_;
  ++steps_;
  evaluated_ = false;
  for (size_t a = 0; a < scene_.arms.size(); ++a)
    forwardKinematics(scene_.arms[a].model, scene_.arms[a].base,
                      q_.data() + (a ? scene_.arms[0].model.dof() : 0), frames_[a]);
  frames_q_ = q_;
  world_->syncArms(frames_.data(), static_cast<int>(scene_.arms.size()));
  world_->step(scene_.dt);
  if (timing_) wall_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Simulation::record() {
  const StepReport& r = report_;
  const int n = scene_.dof();
  Sample s;
  s.t = t_;
  s.tau = tau_;
  s.q = q_;
  s.dq = r.dq;
  s.s = r.s;
  s.rel_pos_error = r.rel_pos_error;
  s.rel_ori_error = r.rel_ori_error;
  s.path_error = r.path_error;
  s.min_distance = r.closest.valid ? r.closest.distance
                                   : (world_->closest().valid ? world_->closest().distance : kInf);
  s.contacts = world_->contactCount();
  s.w = r.w;
  s.r.resize(n);
  for (int a = 0, i = 0; a < r.arms; ++a)
    for (int j = 0; j < r.arm[a].n; ++j) s.r(i++) = r.arm[a].r.size() > j ? r.arm[a].r(j) : 0.0;
  s.manipulability_A = r.arm[0].manipulability;
  s.manipulability_B = r.arms > 1 ? r.arm[1].manipulability : 0;
  s.saturated = r.saturated;
  s.raised = r.raised;
  s.raised_by = r.raised_by;
  s.degraded = r.degraded;
  s.lower = r.lower;
  s.upper = r.upper;
  {
    // The controller's frames are at q unless it refused non-finite input before computing them.
    ChainData fresh;
    const ChainData* master = &controller_->chain(scene_.master);
    if (r.degraded & kNonFinite) {
      const int off = scene_.master ? scene_.arms[0].model.dof() : 0;
      kinematics(scene_.arms[scene_.master].model, scene_.arms[scene_.master].base, q_.data() + off, fresh);
      master = &fresh;
    }
    s.T_Ae = master->ee;
    s.absolute = absoluteTaskShare(scene_, tau_, *master, s.dq);
  }

  // Running metrics.
  maxInto(acc(kMaxRelPos), s.rel_pos_error);
  maxInto(acc(kMaxRelOri), s.rel_ori_error);
  maxInto(acc(kMaxPath), s.path_error);
  setTo(acc(kFinalPath), s.path_error);
  addTo(acc(kSumPath), s.path_error);
  addTo(acc(kRecorded), 1);
  minInto(acc(kMinObstacle), s.min_distance);
  minInto(acc(kMinScaling), s.s);
  addTo(acc(kVelViolations), 0);
  addTo(acc(kJlViolations), 0);
  maxInto(acc(kMaxJlViolation), 0);
  maxInto(acc(kMaxVelExcess), 0);
  addTo(acc(kRaisedSteps), 0);
  addTo(acc(kDegradedSteps), s.degraded != 0 ? 1 : 0);
  // Only a scaled run has a path time of its own: clock runs keep their summaries as before.
  if (scene_.controller.time_law == TimeLaw::Scaled) setTo(acc(kFinalTau), s.tau);
  if (scene_.findTask(TaskType::Orientation)) {
    maxInto(acc(kMaxOri), r.orientation_error);
    setTo(acc(kFinalOri), r.orientation_error);
  }
  // Event times: the first (last) sample at which the event holds.
  auto first = [&](Acc& a) {
    if (!a.set) setTo(a, s.t);
  };
  if (s.contacts > 0) first(acc(kFirstContactT));
  if (s.degraded & kDamped) first(acc(kFirstDampedT));
  for (const auto& [i, cj] : watched_)
    if (limitZone(cj, s.q(i)).critical()) {
      first(acc(i, kFirstCriticalT));
      setTo(acc(i, kLastCriticalT), s.t);
    }
  // Contacts begun, by the bodies in them (a contact already there at t = 0 is not begun
  // over the run, as for the contacts count).
  if (scene_.object) addTo(acc(kContactsObject), 0);
  if (steps_ > 0)
    for (int k = 0; k < world_->contactCount(); ++k) {
      const Contact& c = world_->contact(k);
      if (!c.began) continue;
      const int off1 = scene_.arms.size() > 1 ? scene_.arms[0].model.dof() : 0;
      if (c.a == Contact::Body::Object) addTo(acc(kContactsObject), 1);
      if (c.a == Contact::Body::Link) addTo(acc((c.a_arm ? off1 : 0) + c.a_index, kContactsLink), 1);
      if (c.b == Contact::Body::Link) addTo(acc((c.b_arm ? off1 : 0) + c.b_index, kContactsLink), 1);
    }
  bool raised = false;
  // The first sample at or after the earliest fault's time holds r_i(q(t_f)): the
  // configuration the fault meets, the x of Figures 6.3-6.4 (section 6.5.1).
  bool at_fault = false;
  if (!fault_r_taken_ && !faults_.empty()) {
    double tf = kInf;
    for (const FaultSpec& f : faults_) tf = std::min(tf, f.time);
    at_fault = tf <= s.t + 1e-12;
    fault_r_taken_ = at_fault;
  }
  for (int a = 0, i = 0; a < static_cast<int>(scene_.arms.size()); ++a) {
    const int na = scene_.arms[a].model.dof();
    for (int j = 0; j < na; ++j, ++i) {
      maxInto(acc(i, kMaxQ), s.q(i));
      minInto(acc(i, kMinQ), s.q(i));
      maxInto(acc(i, kMaxAbsDq), std::abs(s.dq(i)));
      setTo(acc(i, kFinalR), s.r(i));
      if (at_fault) setTo(acc(i, kFaultR), s.r(i));
      setTo(acc(i, kFinalQ), s.q(i));
      const double ex = std::max(limit_lo_[i] - s.q(i), s.q(i) - limit_hi_[i]);
      if (ex > 1e-9) {
        addTo(acc(kJlViolations), 1);
        maxInto(acc(kMaxJlViolation), ex);
        maxInto(acc(i, kMaxJlViolationJ), ex);
      }
      const double vex = std::max(s.lower(i) - s.dq(i), s.dq(i) - s.upper(i));
      if (vex > 1e-9) {
        addTo(acc(kVelViolations), 1);
        maxInto(acc(kMaxVelExcess), vex);
      }
      raised |= s.raised[i];
      if (s.saturated[i]) first(acc(i, kFirstSaturatedT));
      // (P_X)_jj while the joint is critical: the self-motion its avoidance can use (5.17).
      if (r.critical[i] && j < r.arm[a].P_diag.size()) {
        const double p = r.arm[a].P_diag(j);
        maxInto(acc(i, kMaxNullDiagCritical), p);
        minInto(acc(i, kMinNullDiagCritical), p);
        if (!acc(i, kNullDiagFirstCritical).set) setTo(acc(i, kNullDiagFirstCritical), p);
      }
    }
  }
  if (raised) {
    addTo(acc(kRaisedSteps), 1);
    first(acc(kFirstRaisedT));
  }
  if (record_limit_ > 0 && samples_.size() >= record_limit_)
    samples_.erase(samples_.begin(), samples_.begin() + static_cast<long>(samples_.size() / 4));
  samples_.push_back(std::move(s));
}

void Simulation::run(double duration, const std::function<void(double)>& progress) {
  const double T = duration > 0 ? duration : scene_.duration;
  const long total = std::lround(T / scene_.dt);
  // About every 1 %, and at least every 1000 steps: a cancelled sweep run (its progress
  // callback throws) stops within a few milliseconds even when it is long.
  const long every = std::clamp(total / 100, 1L, 1000L);
  // One clock reading around the loop instead of two per step (a clock read costs about as
  // much as a planar step's SNS); progress() time is left out as before.
  using Clock = std::chrono::steady_clock;
  struct Untimed {  // restored also when progress() throws (a cancelled run)
    bool& on;
    ~Untimed() { on = true; }
  } untimed{timing_};
  timing_ = false;
  Clock::time_point t0 = Clock::now();
  for (long k = 0; k < total; ++k) {
    step();
    if (progress && (k % every == 0 || k + 1 == total)) {
      wall_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
      progress(t_);
      t0 = Clock::now();
    }
  }
  finish();
  wall_s_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Simulation::finish() {
  // The state reached at T is part of the run: the last row and every final_ / max_ metric
  // see q(T) (and the dq the controller would command there), not q(T - dt).
  if (!evaluated_) evaluate();
}

Metrics Simulation::metrics() const {
  Metrics m;
  for (size_t i = 0; i < acc_.size(); ++i)
    if (acc_[i].set) m[acc_names_[i]] = acc_[i].v;
  m["steps"] = steps_;
  m["dt"] = scene_.dt;
  m["contacts"] = world_->contactEvents() - contact_events_start_;
  const double recorded = acc_[kRecorded].set ? acc_[kRecorded].v : 0;
  m["mean_path_error"] = recorded > 0 && acc_[kSumPath].set ? acc_[kSumPath].v / recorded : 0;
  m.erase("recorded");
  m.erase("sum_path_error");
  m["wall_time_s"] = wall_s_;
  return m;
}

std::vector<ExpectationResult> checkExpectations(const Scene& s, const Metrics& m) {
  std::vector<ExpectationResult> out;
  for (const Expectation& e : s.expectations) {
    ExpectationResult r;
    r.e = e;
    auto it = m.find(e.metric);
    if (it != m.end()) {
      r.known = true;
      r.value = it->second;
      r.passed = (!e.min || r.value >= *e.min) && (!e.max || r.value <= *e.max);
    }
    out.push_back(r);
  }
  return out;
}

RunResult evaluateRun(const Scene& s, const Simulation& sim) {
  RunResult r;
  r.metrics = sim.metrics();
  r.expectations = checkExpectations(s, r.metrics);
  for (const auto& e : r.expectations) r.passed &= e.known && e.passed;
  return r;
}

double pathLevelScale(const StepReport& r) {
  for (int k = 0; k < r.levels; ++k)
    if (r.level[k].tasks & (1u << static_cast<unsigned>(TaskType::Absolute))) return r.level[k].s;
  return 1.0;
}

std::string trajectoryCsv(const Scene& s, const std::vector<Sample>& samples) {
  std::string out;
  out.reserve(samples.size() * 256 + 256);
  const bool scaled = s.controller.time_law == TimeLaw::Scaled;
  out += scaled ? "t,tau" : "t";
  for (const char* pre : {"q_", "dq_"})
    for (size_t a = 0; a < s.arms.size(); ++a)
      for (int j = 0; j < s.arms[a].model.dof(); ++j)
        out += std::string(",") + pre + jointLabel(s, static_cast<int>(a), j);
  out += ",s,rel_pos_error,rel_ori_error,path_error,min_distance,contacts\n";
  char buf[40];
  auto num = [&](double v) {
    if (std::isinf(v)) {
      out += ",";
      return;
    }
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    out += buf;
  };
  for (const Sample& x : samples) {
    std::snprintf(buf, sizeof buf, "%.17g", x.t);
    out += buf;
    if (scaled) num(x.tau);
    for (int i = 0; i < x.q.size(); ++i) num(x.q(i));
    for (int i = 0; i < x.dq.size(); ++i) num(x.dq(i));
    num(x.s);
    num(x.rel_pos_error);
    num(x.rel_ori_error);
    num(x.path_error);
    num(x.min_distance);
    out += "," + std::to_string(x.contacts) + "\n";
  }
  return out;
}

}  // namespace dal
