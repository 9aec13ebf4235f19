#include "core/sim/quantity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/kinematics/chain.h"

namespace dal {

std::string jointLabel(const Scene& s, int a, int j) { return s.arms[a].name + std::to_string(j + 1); }

std::string jointLabel(const Scene& s, int i) {
  for (int a = 0, off = 0; a < static_cast<int>(s.arms.size()); off += s.arms[a].model.dof(), ++a)
    if (i < off + s.arms[a].model.dof()) return jointLabel(s, a, i - off);
  return std::to_string(i + 1);
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Series = std::vector<QuantitySeries>;
bool always(const Scene&) { return true; }

constexpr unsigned kAll = kSummaryTable | kSweepTable | kCompareTable;
constexpr unsigned kSummaryCompare = kSummaryTable | kCompareTable;

/// One series per joint of the equivalent manipulator, value v(x, i).
Series perJoint(const Scene& s, double (*v)(const Sample&, int)) {
  Series out;
  for (int i = 0; i < s.dof(); ++i) out.push_back({jointLabel(s, i), [v, i](const Sample& x) { return v(x, i); }});
  return out;
}

double entry(const VecN& v, int i) { return i < v.size() ? v(i) : kNaN; }

std::vector<Quantity> build() {
  std::vector<Quantity> c;
  c.push_back({QuantityId::RelativeError, "relative_error", "Relative error |e_R| (4.10)", "m, rad",
               "Grasp error between the end effectors: position in m, orientation in rad (4.10)", "",
               [](const Scene& s) { return s.dualArm(); },
               [](const Scene&) {
                 return Series{{"position [m]", [](const Sample& x) { return x.rel_pos_error; }},
                               {"orientation [rad]", [](const Sample& x) { return x.rel_ori_error; }}};
               },
               {{"max_relative_position_error", "position, max over the run", false, false, kAll},
                {"max_relative_orientation_error", "orientation, max over the run", false, false, kAll}}});
  c.push_back({QuantityId::PathError, "path_error", "Path error |p_Ad - p_Ae|", "m",
               "Distance of the master's end effector from the desired point p_Ad(t)", "", always,
               [](const Scene&) { return Series{{"path [m]", [](const Sample& x) { return x.path_error; }}}; },
               {{"max_path_error", "max over the run", false, false, kAll},
                {"mean_path_error", "mean over the samples", false, false, kSummaryCompare},
                {"final_path_error", "at t = T", false, false, kSummaryCompare}}});
  c.push_back({QuantityId::MinDistance, "min_distance", "Min obstacle distance (5.4)", "m",
               "Smallest link-obstacle distance d, surface to surface; dashed: the activation threshold d_T (5.5)",
               "dashed: d_T", [](const Scene& s) { return !s.obstacles.empty(); },
               [](const Scene& s) {
                 Series out{{"d [m]", [](const Sample& x) { return std::isfinite(x.min_distance) ? x.min_distance : kNaN; }}};
                 if (const TaskSpec* ob = s.findTask(TaskType::Obstacle)) {
                   const double dT = ob->threshold;
                   out.push_back({"d_T", [dT](const Sample&) { return dT; }, true});
                 }
                 return out;
               },
               {{"min_obstacle_distance", "min over the run", false, false, kAll}}});
  c.push_back({QuantityId::JointPositions, "joint_positions", "Joint positions and limits", "rad",
               "q_i of every joint; dashed: limits q_L of the joints the joint-limit task watches",
               "dashed: limits q_L", always,
               [](const Scene& s) {
                 Series out = perJoint(s, [](const Sample& x, int i) { return entry(x.q, i); });
                 if (const TaskSpec* jl = s.findTask(TaskType::JointLimits))
                   for (const CriticalJoint& cj : jl->joints) {
                     const int col = (cj.arm ? s.arms[0].model.dof() : 0) + cj.joint;
                     const std::string l = jointLabel(s, col);
                     const double lo = cj.limit_lower, hi = cj.limit_upper;
                     out.push_back({l + " q_L-", [lo](const Sample&) { return lo; }, true, col});
                     out.push_back({l + " q_L+", [hi](const Sample&) { return hi; }, true, col});
                   }
                 return out;
               },
               {{"joint_limit_violations", "steps beyond a limit", false, true, kAll},
                {"max_joint_limit_violation", "largest excess over a limit", false, false, kAll},
                {"max_q_", "max over the run", true, false, 0},
                {"min_q_", "min over the run", true, false, 0},
                {"final_q_", "at t = T", true, false, 0},
                {"max_joint_limit_violation_", "largest excess over its limit", true, false, 0}}});
  c.push_back({QuantityId::JointVelocities, "joint_velocities", "Joint velocities and bounds", "rad/s",
               "dq_i commanded; dashed: the velocity bounds in force (after faults, 6.4)", "dashed: bounds", always,
               [](const Scene& s) {
                 Series out = perJoint(s, [](const Sample& x, int i) { return entry(x.dq, i); });
                 for (int i = 0; i < s.dof(); ++i) {
                   out.push_back({jointLabel(s, i) + " bound+", [i](const Sample& x) { return entry(x.upper, i); }, true, i});
                   out.push_back({jointLabel(s, i) + " bound-", [i](const Sample& x) { return entry(x.lower, i); }, true, i});
                 }
                 return out;
               },
               {{"velocity_bound_violations", "steps beyond a bound", false, true, kAll},
                {"max_velocity_bound_excess", "largest excess over a bound", false, false, kSummaryTable},
                {"max_abs_dq_", "max |dq_i| over the run", true, false, 0}}});
  c.push_back({QuantityId::Scale, "scale", "SNS scale factor s (3.21)", "",
               "Smallest task scale factor of the step: 1 = the task is met in full", "", always,
               [](const Scene&) { return Series{{"s", [](const Sample& x) { return x.s; }}}; },
               {{"min_task_scaling", "min over the run", false, false, kAll}}});
  c.push_back({QuantityId::RelManip, "relative_manipulability", "Relative manipulability r_i (6.2)", "",
               "r_i per joint: manipulability without joint i over the full one (6.2)", "", always,
               [](const Scene& s) { return perJoint(s, [](const Sample& x, int i) { return x.r.size() > i ? x.r(i) : 0.0; }); },
               {{"final_r_", "at t = T", true, false, kSweepTable},
                {"fault_r_", "at the first fault's instant", true, false, kSweepTable}}});
  c.push_back({QuantityId::Manipulability, "manipulability", "Manipulability (3.18)", "",
               "sqrt det(J J^T) of each arm's task rows (3.18)", "", always,
               [](const Scene& s) {
                 Series out{{s.arms.empty() ? "A" : s.arms[0].name, [](const Sample& x) { return x.manipulability_A; }}};
                 if (s.dualArm()) out.push_back({s.arms[1].name, [](const Sample& x) { return x.manipulability_B; }});
                 return out;
               },
               {}});
  c.push_back({QuantityId::AbsoluteShare, "absolute_share", "Absolute task share (5.2)", "",
               "Component of J_A dq along the asked xdot_Ad + K e_A, over its length (position rows): 1 = "
               "the absolute task in full. Below 1 with s = 1: the projection into the higher levels' "
               "null space (3.26, 4.15) holds it back, not SNS. In the successive form the relative "
               "level's command moves the master too; a steady path error is where the feedback K e_A "
               "cancels that, so the share can stay low, even negative, while the path error is small",
               "dashed: 1 = in full", [](const Scene& s) { return s.findTask(TaskType::Absolute) != nullptr; },
               [](const Scene&) {
                 // Recorded with the sample (Sample::absolute), not computed again per refresh.
                 return Series{{"share", [](const Sample& x) { return x.absolute.share; }},
                               {"in full", [](const Sample&) { return 1.0; }, true}};
               },
               {}});
  c.push_back({QuantityId::Contacts, "contacts", "Contacts (Box2D)", "",
               "Touching link-object and link-obstacle pairs at the step; per run: contacts begun", "", always,
               [](const Scene&) { return Series{{"pairs", [](const Sample& x) { return double(x.contacts); }}}; },
               {{"contacts", "contacts begun over the run", false, true, kAll},
                {"contacts_object", "contacts the held object began", false, true, 0},
                // Link k of an arm is named by the joint that moves it last (A3: arm A's third link);
                // a contact between two links counts for both.
                {"contacts_link_", "contacts this link began", true, true, 0}}});
  c.push_back({QuantityId::EndEffector, "end_effector", "Master end effector p_Ae (2.10)", "m, rad",
               "Where the master's end effector (its tool point) is, in the world frame: x, y (and z in "
               "space), and in the plane its angle from the x axis; from q by forward kinematics (2.10)",
               "", [](const Scene& s) { return !s.arms.empty(); },
               [](const Scene& s) {
                 Series out;
                 const char* axis[] = {"x [m]", "y [m]", "z [m]"};
                 const bool planar = s.space() == Space::Planar;
                 for (int k = 0; k < (planar ? 2 : 3); ++k)
                   out.push_back({axis[k], [k](const Sample& x) { return x.T_Ae.translation()(k); }});
                 // Recorded with the sample (Sample::T_Ae), not computed again per refresh.
                 if (planar) out.push_back({"angle [rad]", [](const Sample& x) { return planarAngle(x.T_Ae); }});
                 return out;
               },
               {}});
  c.push_back({QuantityId::Activation, "activation", "Joint-limit activation w_i (5.11)", "",
               "Smooth activation w_i of each joint the joint-limit task watches: 0 outside its threshold "
               "zone, rising to 1 at its limit (5.11)",
               "", [](const Scene& s) { return s.findTask(TaskType::JointLimits) != nullptr; },
               [](const Scene& s) {
                 Series out;
                 if (const TaskSpec* jl = s.findTask(TaskType::JointLimits))
                   for (const CriticalJoint& cj : jl->joints) {
                     const int col = (cj.arm ? s.arms[0].model.dof() : 0) + cj.joint;
                     out.push_back({jointLabel(s, col), [col](const Sample& x) { return entry(x.w, col); }, false, col});
                   }
                 return out;
               },
               {}});
  c.push_back({QuantityId::NullDiag, "null_diag_critical", "Null-space diagonal of a critical joint (5.17)", "",
               "(P_X)_jj of the arm's own null-space projector P_X = I - J_X^+ J_X (5.15) at a joint the "
               "joint-limit task watches, while it is critical: ~0 = the arm's redundancy cannot move it",
               "", [](const Scene& s) { return s.findTask(TaskType::JointLimits) != nullptr; }, {},
               {{"max_null_diag_critical_", "max while critical", true, false, 0},
                {"min_null_diag_critical_", "min while critical", true, false, 0},
                {"null_diag_first_critical_", "at its first critical instant", true, false, 0}}});
  c.push_back({QuantityId::OrientationError, "orientation_error", "Orientation task error |e_O| (3.2.5)", "rad",
               "Angle between the master's end-effector orientation and the orientation task's target "
               "(the third link's angle from horizontal in the 3.2.5 example)",
               "", [](const Scene& s) { return s.findTask(TaskType::Orientation) != nullptr; }, {},
               {{"max_orientation_error", "max over the run", false, false, kSummaryCompare},
                {"final_orientation_error", "at t = T", false, false, kSummaryCompare}}});
  c.push_back({QuantityId::Events, "events", "Event times", "s",
               "Time of the first (last) sample at which an event holds: a watched joint critical "
               "(alpha < beta, 5.2.1; read from its threshold zone also while the joint-limit task is off), "
               "a joint saturated by SNS (3.22), a task raised by the supervisor (5.16), a contact, the "
               "damped inverse in use (3.11); absent when it never happens",
               "", always, {},
               {{"first_critical_t_", "first instant critical", true, false, 0},
                {"last_critical_t_", "last instant critical", true, false, 0},
                {"first_saturated_t_", "first instant saturated", true, false, 0},
                {"first_raised_t", "first instant the supervisor raises a joint", false, false, 0},
                {"first_contact_t", "first instant with a contact", false, false, 0},
                {"first_damped_t", "first instant the damped inverse acts", false, false, 0}}});
  c.push_back({QuantityId::Degraded, "degraded", "Degraded levels", "",
               "Steps the controller flagged as degraded but safe: a level lost rank, DLS damping, SNS scaling, a raised joint, infeasible bounds, a clipped faulty joint, a lost grasp", "", always,
               {}, {{"degraded_steps", "steps with a degraded level", false, true, kSummaryTable}}});
  c.push_back({QuantityId::Supervisor, "supervisor", "Supervisor raises (5.16)", "",
               "Steps at which the supervisor ran the joint-limit task above its place", "", always, {},
               {{"raised_steps", "steps with a raised task", false, true, kSummaryTable}}});
  c.push_back({QuantityId::PathTime, "path_time", "Path time tau", "s",
               "Time the desired path was evaluated at: t under the clock law, the integral of s under the scaled law",
               "", [](const Scene& s) { return s.controller.time_law == TimeLaw::Scaled; }, {},
               {{"final_tau", "at t = T", false, false, 0}}});
  c.push_back({QuantityId::Steps, "steps", "Control steps", "", "Fixed steps of dt the run took", "", always, {},
               {{"steps", "steps taken", false, true, kSweepTable}, {"dt", "control period", false, false, 0}}});
  c.push_back({QuantityId::WallTime, "wall_time", "Wall time", "s", "Seconds the run took on this machine", "",
               always, {}, {{"wall_time_s", "of the run", false, false, kSummaryTable}}});
  for (size_t i = 0; i < c.size(); ++i)
    if (static_cast<size_t>(c[i].id) != i || c[i].plotted() != (static_cast<int>(i) < kPlottedQuantities))
      throw std::logic_error("quantity catalogue out of QuantityId order");
  return c;
}

}  // namespace

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> table = build();
  return table;
}

const Quantity& quantity(QuantityId id) { return quantities()[static_cast<size_t>(id)]; }

const Quantity* findQuantity(std::string_view name) {
  for (const Quantity& q : quantities())
    if (q.name == name) return &q;
  return nullptr;
}

MetricInfo metricInfo(const std::string& metric) {
  MetricInfo best;
  for (const Quantity& q : quantities())
    for (const RunForm& f : q.runs) {
      if (!f.per_joint && f.metric == metric) return {&q, &f, ""};
      // The longest family prefix wins: max_joint_limit_violation_A1 is not max_q_...
      if (f.per_joint && metric.size() > f.metric.size() && metric.rfind(f.metric, 0) == 0 &&
          (!best.form || f.metric.size() > best.form->metric.size()))
        best = {&q, &f, metric.substr(f.metric.size())};
    }
  return best;
}

std::string MetricInfo::describe(const std::string& metric) const {
  if (!quantity || !form) return metric;
  std::string s = quantity->label + (joint.empty() ? "" : ", joint " + joint) + ", " + form->form;
  if (!quantity->unit.empty() && !form->count) s += " [" + quantity->unit + "]";
  return s;
}

std::vector<std::string> tableMetrics(RunTable table, const Scene* scene) {
  std::vector<std::string> out;
  for (const Quantity& q : quantities())
    for (const RunForm& f : q.runs)
      if (!f.per_joint && (f.tables & table) && (!scene || q.applies(*scene))) out.push_back(f.metric);
  return out;
}

std::vector<std::string> tableFamilies(RunTable table) {
  std::vector<std::string> out;
  for (const Quantity& q : quantities())
    for (const RunForm& f : q.runs)
      if (f.per_joint && (f.tables & table)) out.push_back(f.metric);
  return out;
}

std::vector<std::string> jointFamilies() {
  std::vector<std::string> out;
  for (const Quantity& q : quantities())
    for (const RunForm& f : q.runs)
      if (f.per_joint) out.push_back(f.metric);
  return out;
}

int sampleNear(const std::vector<Sample>& S, double t) {
  if (S.empty()) return -1;
  const auto it = std::lower_bound(S.begin(), S.end(), t, [](const Sample& x, double v) { return x.t < v; });
  if (it == S.end()) return static_cast<int>(S.size()) - 1;
  const int i = static_cast<int>(it - S.begin());
  return (i > 0 && t - S[i - 1].t < it->t - t) ? i - 1 : i;
}

namespace {
std::string seriesKey(const std::string& legend) {
  std::string k = legend.substr(0, legend.find(" ["));
  std::replace(k.begin(), k.end(), ' ', '_');
  return k;
}
}  // namespace

std::vector<NamedSeries> findSeries(const std::string& ref, const Scene& s, std::string* why, bool every) {
  const size_t dot = ref.find('.');
  const std::string qn = ref.substr(0, dot), sn = dot == std::string::npos ? "" : ref.substr(dot + 1);
  const Quantity* q = findQuantity(qn);
  if (!q || !q->plotted()) {
    std::string known;
    for (const Quantity& x : quantities())
      if (x.plotted()) known += (known.empty() ? "" : ", ") + x.name;
    *why = "no per-sample quantity \"" + qn + "\" (known: " + known + ")";
    return {};
  }
  if (!q->applies(s)) {
    *why = q->name + " does not apply to scene " + s.name;
    return {};
  }
  const std::vector<QuantitySeries> all = q->series(s);
  std::string keys;
  std::vector<NamedSeries> plain;
  for (const QuantitySeries& x : all) {
    keys += (keys.empty() ? "" : ", ") + seriesKey(x.name);
    if (!sn.empty() && seriesKey(x.name) == sn) return {{x.value, q->name + "." + sn}};
    if (!x.reference) plain.push_back({x.value, q->name + (all.size() > 1 ? "." + seriesKey(x.name) : "")});
  }
  if (sn.empty() && (plain.size() == 1 || (every && !plain.empty()))) {
    if (plain.size() == 1) plain[0].name = q->name;
    return plain;
  }
  *why = sn.empty() ? q->name + " has several series: name one as " + q->name + ".SERIES (" + keys + ")"
                    : q->name + " has no series \"" + sn + "\" in scene " + s.name + " (" + keys + ")";
  return {};
}

std::array<QuantityId, 2> defaultPlots(const Scene& s) {
  const QuantityId first = s.dualArm() ? QuantityId::RelativeError : QuantityId::PathError;
  return {first, s.obstacles.empty() ? QuantityId::JointPositions : QuantityId::MinDistance};
}

}  // namespace dal
