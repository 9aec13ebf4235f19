#include "core/control/task_table.h"

#include <algorithm>

#include "core/control/controller.h"
#include "core/control/objectives.h"
#include "core/kinematics/relative.h"

namespace dal {

// ---------------------------------------------------------------- TaskBuild helpers
namespace {
void appendRows(MatTN& J, const MatTN& rows) {
  const int r0 = static_cast<int>(J.rows());
  MatTN tmp = J;
  J.resize(r0 + rows.rows(), rows.cols());
  if (r0) J.topRows(r0) = tmp;
  J.bottomRows(rows.rows()) = rows;
}
void appendVec(VecT& x, const VecT& v) {
  const int r0 = static_cast<int>(x.size());
  VecT tmp = x;
  x.resize(r0 + v.size());
  if (r0) x.head(r0) = tmp;
  x.tail(v.size()) = v;
}
bool armSelected(const TaskSpec& t, int a) {
  return t.arms.empty() || std::find(t.arms.begin(), t.arms.end(), a) != t.arms.end();
}
}  // namespace

void TaskBuild::armRows(int a, bool orientation, MatTN& J) const {
  taskRows(space, chain[a].J, orientation, J, offset(a), n);
}

void TaskBuild::orientationTask(int a, const Mat3& R_d, double gain, MatTN& J, VecT& x, double* error) const {
  MatTN full;
  armRows(a, true, full);
  J = full.bottomRows(orientationRows(space));
  Pose D = Pose::Identity(), A = Pose::Identity();
  D.linear() = R_d;
  A.linear() = chain[a].ee.linear();
  VecT e;
  poseError(space, D, A, e);
  x = gain * e.tail(orientationRows(space));
  if (error) *error = e.tail(orientationRows(space)).norm();
}

void TaskBuild::addTaskRows(const MatTN& J, const VecT& xdot_d, const VecT& Ke) {
  appendRows(lv.J_vel, J);
  appendVec(lv.x_vel, VecT(xdot_d + Ke));
  if (in.report) {  // the split is only for the report's teaching terms
    appendVec(lv.xdot_d, xdot_d);
    appendVec(lv.Ke, Ke);
  }
  appendRows(lv.J_proj, J);
  lv.task = true;
}

void TaskBuild::addProjectorRows(const MatTN& J) { appendRows(lv.J_proj, J); }

// ---------------------------------------------------------------- rows per type
namespace {
int noRows(const Scene&, const TaskSpec&) { return 0; }
int relativeRows(const Scene& s, const TaskSpec&) { return s.dualArm() ? poseRows(s.space()) : 0; }
int absoluteRows(const Scene& s, const TaskSpec&) {
  const Space sp = s.space();
  return (s.arms[s.master].orientation_specified ? poseRows(sp) : positionRows(sp)) +
         (s.dualArm() ? poseRows(sp) : 0);  // the slave's rows of P_ab (4.16) at most
}
int orientationRowsOf(const Scene& s, const TaskSpec&) { return orientationRows(s.space()); }

// ---------------------------------------------------------------- builders per type
// Keep the grasp: J_R dq = xdot_R + K_R e_R with xdot_R = 0 for a rigid grasp (4.7-4.10).
void buildRelative(TaskBuild& b, const TaskSpec& t) {
  const int m = b.scene.master, sl = 1 - m;
  MatTN J_R;
  relativeJacobian(b.space, b.chain[m], b.chain[sl], b.scene.controller.wrench, J_R);
  if (m == 1) {  // columns are ordered (master, slave); store them as (arm0, arm1)
    MatTN tmp = J_R;
    J_R.leftCols(b.nA) = tmp.rightCols(b.nA);
    J_R.rightCols(b.nB) = tmp.leftCols(b.nB);
  }
  VecT e;
  poseError(b.space, b.rel_d, relativePose(b.chain[m], b.chain[sl]), e);
  b.out.e_R = e;
  b.addTaskRows(J_R, VecT::Zero(e.size()), VecT(t.gain * e));
}

// Master end-effector along the path: [J_A 0] dq = xdot_d + K e (5.2).
void buildAbsolute(TaskBuild& b, const TaskSpec& t) {
  const int m = b.scene.master, sl = 1 - m;
  const bool ori = b.scene.arms[m].orientation_specified;
  MatTN rows;
  b.armRows(m, ori, rows);
  const Vec3 ep = b.in.p_Ad - b.chain[m].ee.translation();
  VecT xdot = VecT::Zero(rows.rows()), Ke = VecT::Zero(rows.rows());
  const int pr = positionRows(b.space);
  for (int i = 0; i < pr; ++i) {
    xdot(i) = b.in.v_Ad(i);
    Ke(i) = t.gain * ep(i);
  }
  if (ori) {  // hold the initial orientation: feedback only
    MatTN o;
    VecT xo;
    b.orientationTask(m, b.R0[m], t.gain, o, xo);
    Ke.tail(xo.size()) = xo;
  }
  b.addTaskRows(rows, xdot, Ke);
  if (b.arms == 2) {
    const bool ori_s = b.scene.arms[sl].orientation_specified;
    if (b.scene.controller.hierarchy == Hierarchy::Successive) {
      // P_ab = blkdiag(P_A, P_B) (4.16): the slave's specified rows bound lower levels.
      b.armRows(sl, ori_s, rows);
      b.addProjectorRows(rows);
    } else if (ori_s && !ori) {
      // Strict form: the slave's position follows from the grasp, and so does its
      // orientation when the master's is specified (rows that would only repeat levels 1
      // and 2 numerically). Otherwise its specified orientation is a task row of its own
      // (hold the initial orientation).
      MatTN o;
      VecT xo;
      b.orientationTask(sl, b.R0[sl], t.gain, o, xo);
      b.addTaskRows(o, VecT::Zero(xo.size()), xo);
    }
  }
  b.out.path_error = ep.head(pr).norm();
}

// Master end-effector orientation alone, toward a given or the initial orientation.
void buildOrientation(TaskBuild& b, const TaskSpec& t) {
  const int m = b.scene.master;
  Mat3 R_d = b.R0[m];
  const auto& v = t.orientation_target;
  if (b.space == Space::Planar && v.size() == 1)
    R_d = Eigen::AngleAxisd(v[0], Vec3::UnitZ()).toRotationMatrix();
  else if (b.space == Space::Spatial && v.size() == 3)
    R_d = rotationFromVector(Vec3(v[0], v[1], v[2]));
  MatTN o;
  VecT xo;
  b.orientationTask(m, R_d, t.gain, o, xo, &b.out.orientation_error);
  b.addTaskRows(o, VecT::Zero(xo.size()), xo);
}

// Closest arm only (5.4, 5.5); the gain falls linearly to 0 at d_T (5.6).
void buildObstacle(TaskBuild& b, const TaskSpec& t) {
  if (!b.in.closest && !b.in.world) return;
  const ObstacleDistance& c = b.in.closest ? *b.in.closest : b.in.world->closest();
  b.out.closest = c;
  if (!c.valid || c.distance >= t.threshold) return;
  const double k_a = (1.0 - c.distance / t.threshold) * t.gain;
  b.out.k_a = k_a;
  const Vec3 nrm = c.normal;  // d|w|/d(point_axis), valid also when penetrating
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxArmDof> Jp;
  pointJacobian(b.chain[c.arm], c.link, c.point_axis, Jp);
  b.lv.v_js.segment(b.offset(c.arm), Jp.cols()) += k_a * (Jp.transpose() * nrm);  // k_a grad |w|
  b.lv.js = true;
}

// Repulsive velocity toward the nearest threshold, weighted by (5.11) (5.9, 5.10).
void buildJointLimits(TaskBuild& b, const TaskSpec& t) {
  for (const CriticalJoint& cj : t.joints) {
    const int i = b.offset(cj.arm) + cj.joint;
    const double q = b.in.q[i];
    const LimitZone z = limitZone(cj, q);
    const double w = activation(z.alpha, z.beta);
    b.out.w(i) = w;
    // Critical by the definition (alpha < beta, 5.2.1), not by w > 0: just inside the
    // threshold (5.11) rounds to exactly 0 in double precision.
    b.out.critical[i] = z.critical();
    const double v = cj.h * w * (z.q_T - q);
    b.out.dq_limits(i) += v;
    b.lv.v_jl(i) += v;
  }
  b.lv.jl = true;
}

// Central differences of (3.18) on each selected arm's task rows.
void buildManipulability(TaskBuild& b, const TaskSpec& t) {
  for (int a = 0; a < b.arms; ++a) {
    if (!armSelected(t, a)) continue;
    const RobotModel& mdl = b.scene.arms[a].model;
    const int na = mdl.dof(), off = b.offset(a);
    std::array<double, kMaxArmDof> qa;
    for (int j = 0; j < na; ++j) qa[j] = b.in.q[off + j];
    ChainData cd;
    MatTN Jt;
    for (int j = 0; j < na; ++j) {
      const double h = 1e-6, q0 = qa[j];
      double wpm[2];
      for (int sgn = 0; sgn < 2; ++sgn) {
        qa[j] = q0 + (sgn ? -h : h);
        kinematics(mdl, b.scene.arms[a].base, qa.data(), cd);
        taskRows(b.space, cd.J, b.scene.arms[a].orientation_specified, Jt, 0, na);
        wpm[sgn] = manipulability(Jt);
      }
      qa[j] = q0;
      b.lv.v_js(off + j) += t.gain * (wpm[0] - wpm[1]) / (2 * h);
    }
  }
  b.lv.js = true;
}

// Gradient of the mid-range objective (3.19).
void buildMidRange(TaskBuild& b, const TaskSpec& t) {
  for (int a = 0; a < b.arms; ++a) {
    if (!armSelected(t, a)) continue;
    const int off = b.offset(a);
    std::array<double, kMaxArmDof> g;
    midRangeGradient(b.scene.arms[a].model, b.in.q + off, g.data());
    for (int j = 0; j < b.dof(a); ++j) b.lv.v_js(off + j) += t.gain * g[j];
  }
  b.lv.js = true;
}

// grad H = -(q - q0) (6.12), toward the fault-tolerant configuration; off once a fault is
// active if the scene asks (section 6.4).
void buildFaultTolerance(TaskBuild& b, const TaskSpec& t) {
  bool fault = false;
  if (b.in.faulty)
    for (int i = 0; i < b.n; ++i) fault |= (*b.in.faulty)[i];
  if (fault && b.scene.controller.fault_gain_off) return;
  for (int a = 0; a < b.arms; ++a) {
    if (!armSelected(t, a)) continue;
    const int off = b.offset(a);
    for (int j = 0; j < b.dof(a); ++j) b.lv.v_js(off + j) += -t.gain * (b.in.q[off + j] - b.q_opt[a](j));
  }
  b.lv.js = true;
}

// In the order of the TaskType enum (checked below).
// type, word, label, equation, two_arms, rows, build, symbols {J, x, P, q^+, equation}
constexpr TaskKind kTaskKinds[] = {
    {TaskType::Relative, "relative", "Relative (grasp)",
     "J_R dq = xdot_R + K_R e_R  (4.7, 4.10)", true, relativeRows, buildRelative,
     {"J_R", "xdot_R + K_R e_R", "P_R", "", "(4.9)"}},
    {TaskType::Absolute, "absolute", "Absolute (path)",
     "master end-effector along the path, K = gain  (5.2)", false, absoluteRows, buildAbsolute,
     {"[J_A 0]", "xdot_A + K e", "P_AB", "", "(5.2)"}},
    {TaskType::Obstacle, "obstacle", "Obstacle",
     "k_a grad d, active inside d_T  (5.4-5.6)", false, noRows, buildObstacle,
     {"", "", "", "k_a grad|w|", "(5.5)"}},
    {TaskType::JointLimits, "joint_limits", "Joint limits",
     "repulsive H W (q_T - q), smooth activation  (5.9-5.11)", false, noRows, buildJointLimits,
     {"", "", "", "H W (q_T - q)", "(5.9)-(5.10)"}},
    {TaskType::Manipulability, "manipulability", "Manipulability",
     "gradient of sqrt(det J J^T)  (3.18)", false, noRows, buildManipulability,
     {"", "", "", "k grad w", "(3.18)"}},
    {TaskType::MidRange, "mid_range", "Mid-range",
     "gradient of the mid-range objective  (3.19)", false, noRows, buildMidRange,
     {"", "", "", "k grad w", "(3.19)"}},
    {TaskType::FaultTolerance, "fault_tolerance", "Fault tolerance",
     "gradient of H toward the fault-tolerant configuration  (6.12-6.14)", false, noRows,
     buildFaultTolerance, {"", "", "", "q_H = k_q grad H", "(6.12)-(6.14)"}},
    {TaskType::Orientation, "orientation", "Orientation",
     "master end-effector orientation alone (3.2.5)", false, orientationRowsOf, buildOrientation,
     {"J_O", "K e_O", "P_O", "", "(3.2.5)"}},
};
static_assert(oneEntryPerTaskType(kTaskKinds), "one entry per TaskType, in its order");
}  // namespace

std::span<const TaskKind> taskKinds() { return kTaskKinds; }

const TaskKind& taskKind(TaskType t) { return kTaskKinds[static_cast<size_t>(t)]; }

const TaskKind* taskKindByWord(std::string_view word) {
  for (const TaskKind& k : kTaskKinds)
    if (k.word == word) return &k;
  return nullptr;
}

}  // namespace dal
