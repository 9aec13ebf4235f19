#include "widgets/quantities.h"

#include <QObject>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/control/task_share.h"

namespace dal {

QString jointLabel(const Scene& s, int i) {
  for (size_t a = 0, off = 0; a < s.arms.size(); off += s.arms[a].model.dof(), ++a)
    if (i < static_cast<int>(off) + s.arms[a].model.dof())
      return QString::fromStdString(s.arms[a].name) + QString::number(i - static_cast<int>(off) + 1);
  return QString::number(i + 1);
}

namespace {
using Series = std::vector<PlotSeries>;
auto always = [](const Scene&) { return true; };

std::vector<QuantityInfo> build() {
  std::vector<QuantityInfo> c;
  c.push_back({PlotQuantity::RelativeError, QObject::tr("Relative error |e_R| (4.10)"), "m, rad",
               QObject::tr("Grasp error between the end effectors: position in m, orientation in rad (4.10)"), "",
               [](const Scene& s) { return s.dualArm(); },
               [](const Scene&) {
                 return Series{{QObject::tr("position [m]"), [](const Sample& x) { return x.rel_pos_error; }},
                               {QObject::tr("orientation [rad]"), [](const Sample& x) { return x.rel_ori_error; }}};
               }});
  c.push_back({PlotQuantity::PathError, QObject::tr("Path error |p_d - p_e|"), "m",
               QObject::tr("Distance of the master's end effector from the desired point p_Ad(t)"), "", always,
               [](const Scene&) {
                 return Series{{QObject::tr("path [m]"), [](const Sample& x) { return x.path_error; }}};
               }});
  c.push_back({PlotQuantity::JointPositions, QObject::tr("Joint positions and limits"), "rad",
               QObject::tr("q_i of every joint; dashed: limits q_L of the joints the joint-limit task watches"),
               QObject::tr("dashed: limits q_L"), always, [](const Scene& s) {
                 Series out;
                 for (int i = 0; i < s.dof(); ++i)
                   out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.q(i); }});
                 if (const TaskSpec* jl = s.findTask(TaskType::JointLimits))
                   for (const CriticalJoint& cj : jl->joints) {
                     const int col = (cj.arm ? s.arms[0].model.dof() : 0) + cj.joint;
                     const QString l = jointLabel(s, col);
                     const double lo = cj.limit_lower, hi = cj.limit_upper;
                     out.push_back({l + QObject::tr(" q_L-"), [lo](const Sample&) { return lo; }, true, col});
                     out.push_back({l + QObject::tr(" q_L+"), [hi](const Sample&) { return hi; }, true, col});
                   }
                 return out;
               }});
  c.push_back({PlotQuantity::JointVelocities, QObject::tr("Joint velocities and bounds"), "rad/s",
               QObject::tr("dq_i commanded; dashed: the velocity bounds in force (after faults, 6.4)"),
               QObject::tr("dashed: bounds"), always, [](const Scene& s) {
                 Series out;
                 const int n = s.dof();
                 for (int i = 0; i < n; ++i) out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.dq(i); }});
                 for (int i = 0; i < n; ++i) {
                   out.push_back({jointLabel(s, i) + QObject::tr(" bound+"), [i](const Sample& x) { return x.upper(i); }, true, i});
                   out.push_back({jointLabel(s, i) + QObject::tr(" bound-"), [i](const Sample& x) { return x.lower(i); }, true, i});
                 }
                 return out;
               }});
  c.push_back({PlotQuantity::MinDistance, QObject::tr("Min obstacle distance (5.4)"), "m",
               QObject::tr("Smallest link-obstacle distance d; dashed: the activation threshold d_T (5.5)"),
               QObject::tr("dashed: d_T"), [](const Scene& s) { return !s.obstacles.empty(); },
               [](const Scene& s) {
                 Series out{{QObject::tr("d [m]"), [](const Sample& x) {
                               return std::isfinite(x.min_distance) ? x.min_distance
                                                                    : std::numeric_limits<double>::quiet_NaN();
                             }}};
                 if (const TaskSpec* ob = s.findTask(TaskType::Obstacle)) {
                   const double dT = ob->threshold;
                   out.push_back({QObject::tr("d_T"), [dT](const Sample&) { return dT; }, true});
                 }
                 return out;
               }});
  c.push_back({PlotQuantity::Scale, QObject::tr("SNS scale factor s (3.21)"), "",
               QObject::tr("Smallest task scale factor of the step: 1 = the task is met in full"), "", always,
               [](const Scene&) { return Series{{QObject::tr("s"), [](const Sample& x) { return x.s; }}}; }});
  c.push_back({PlotQuantity::RelManip, QObject::tr("Relative manipulability r_i (6.2)"), "",
               QObject::tr("r_i per joint: manipulability without joint i over the full one (6.2)"), "", always,
               [](const Scene& s) {
                 Series out;
                 for (int i = 0; i < s.dof(); ++i)
                   out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.r.size() > i ? x.r(i) : 0.0; }});
                 return out;
               }});
  c.push_back({PlotQuantity::Manipulability, QObject::tr("Manipulability (3.18)"), "",
               QObject::tr("sqrt det(J J^T) of each arm's task rows (3.18)"), "", always, [](const Scene& s) {
                 Series out{{QString::fromStdString(s.arms.empty() ? "A" : s.arms[0].name),
                             [](const Sample& x) { return x.manipulability_A; }}};
                 if (s.dualArm())
                   out.push_back({QString::fromStdString(s.arms[1].name), [](const Sample& x) { return x.manipulability_B; }});
                 return out;
               }});
  c.push_back({PlotQuantity::AbsoluteShare, QObject::tr("Absolute task share (5.2)"), "",
               QObject::tr("Component of J_A dq along the asked xdot_Ad + K e_A, over its length (position rows): 1 = "
                           "the absolute task in full. Below 1 with s = 1: the projection into the higher levels' "
                           "null space (3.26, 4.15) holds it back, not SNS. In the successive form the relative "
                           "level's command moves the master too; a steady path error is where the feedback K e_A "
                           "cancels that, so the share can stay low, even negative, while the path error is small"),
               QObject::tr("dashed: 1 = in full"),
               [](const Scene& s) { return s.findTask(TaskType::Absolute) != nullptr; },
               [](const Scene& s) {
                 auto sc = std::make_shared<const Scene>(s);  // one copy shared by the reader
                 return Series{{QObject::tr("share"),
                                [sc](const Sample& x) { return absoluteTaskShare(*sc, x.tau, x.q, x.dq).share; }},
                               {QObject::tr("in full"), [](const Sample&) { return 1.0; }, true}};
               }});
  return c;
}
}  // namespace

const QuantityInfo& quantityInfo(PlotQuantity q) {
  static const std::vector<QuantityInfo> table = build();
  return table[static_cast<size_t>(q)];
}

QString plotName(PlotQuantity q) { return quantityInfo(q).title; }

QString absoluteShareText(const Scene& s, const Sample& x) {
  const AbsoluteTaskShare a = absoluteTaskShare(s, x.tau, x.q, x.dq);  // path at its time
  if (!a.valid) return {};
  return QObject::tr("absolute task (5.2): J_A dq gives %1 % of xdot_A + K e_A (%2 of %3 m/s)")
      .arg(100 * a.share, 0, 'f', 1).arg(a.delivered, 0, 'f', 3).arg(a.asked, 0, 'f', 3);
}

int sampleNear(const std::vector<Sample>& S, double t) {
  if (S.empty()) return -1;
  const auto it = std::lower_bound(S.begin(), S.end(), t, [](const Sample& x, double v) { return x.t < v; });
  if (it == S.end()) return static_cast<int>(S.size()) - 1;
  const int i = static_cast<int>(it - S.begin());
  return (i > 0 && t - S[i - 1].t < it->t - t) ? i - 1 : i;
}

std::array<PlotQuantity, 2> defaultPlots(const Scene& s) {
  const PlotQuantity first = s.dualArm() ? PlotQuantity::RelativeError : PlotQuantity::PathError;
  return {first, s.obstacles.empty() ? PlotQuantity::JointPositions : PlotQuantity::MinDistance};
}

}  // namespace dal
