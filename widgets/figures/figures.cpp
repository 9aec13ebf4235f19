#include "widgets/figures/figures.h"

#include <QPainter>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/control/path.h"
#include "core/kinematics/chain.h"
#include "core/sim/quantity.h"
#include "widgets/figures/plot_engine.h"

// The figures of one run, or of two runs drawn together: one table entry per figure
// (kFigures below), each filling the plot engine's panels from the recorded samples.

namespace dal {

namespace {

using namespace fig;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const QColor kLimitColor(200, 30, 30);
const QColor kThresholdColor(230, 140, 0);

/// A panel's title in the catalogue's words: the quantity's label, and which part of it.
std::string titleOf(QuantityId id, const std::string& part = "") {
  const std::string& l = quantity(id).label;
  return part.empty() ? l : l + ": " + part;
}

/// Bucket boundaries for drawing: every sample when few, else every k-th (series() keeps
/// each bucket's extremes).
std::vector<size_t> decimate(size_t n, size_t target = 2400) {
  std::vector<size_t> idx;
  const size_t step = std::max<size_t>(1, n / target);
  for (size_t i = 0; i < n; i += step) idx.push_back(i);
  if (idx.empty() || idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

Line series(const std::vector<Sample>& s, const std::vector<size_t>& idx,
            const std::function<double(const Sample&)>& f, QColor c, const std::string& label) {
  Line l;
  l.color = c;
  l.label = label;
  l.pts.reserve(idx.size() * 2);
  // Min and max of each bucket between kept indices, in time order, so a one-step spike
  // (a fault, a contact) is not lost.
  for (size_t k = 0; k < idx.size(); ++k) {
    const size_t a = idx[k], b = k + 1 < idx.size() ? idx[k + 1] : a + 1;
    if (b - a <= 2) {
      for (size_t i = a; i < b && i < s.size(); ++i) l.pts.emplace_back(s[i].t, f(s[i]));
      continue;
    }
    size_t lo = a, hi = a;
    bool gap = false;
    for (size_t i = a; i < b; ++i) {
      const double v = f(s[i]);
      if (!std::isfinite(v)) {
        gap = true;
        continue;
      }
      if (!std::isfinite(f(s[lo])) || v < f(s[lo])) lo = i;
      if (!std::isfinite(f(s[hi])) || v > f(s[hi])) hi = i;
    }
    if (gap) l.pts.emplace_back(s[a].t, kNaN);
    const size_t first = std::min(lo, hi), second = std::max(lo, hi);
    l.pts.emplace_back(s[first].t, f(s[first]));
    if (second != first) l.pts.emplace_back(s[second].t, f(s[second]));
  }
  return l;
}

Line hline(double t0, double t1, double y, QColor c, Qt::PenStyle st, const std::string& label) {
  Line l;
  l.pts = {{t0, y}, {t1, y}};
  l.color = c;
  l.style = st;
  l.width = 1.3;
  l.label = label;
  return l;
}

/// True when the positive values span more than three decades (then a log axis reads better).
bool wantsLog(const std::vector<Line>& lines) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const Line& l : lines)
    for (const QPointF& p : l.pts) {
      if (!std::isfinite(p.y())) continue;
      if (p.y() < 0) return false;
      if (p.y() > 0) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    }
  return hi > 0 && std::isfinite(lo) && hi / lo > 1e3;
}

const TaskSpec* enabledTask(const Scene& s, TaskType t) {
  for (const TaskSpec& k : s.tasks)
    if (k.type == t && k.enabled) return &k;
  return nullptr;
}

struct ArmPoints {
  std::vector<Vec3> joints;  // frame origins 0..n, then the tool point
};

ArmPoints armPoints(const ArmSpec& arm, const double* q) {
  ChainData d;
  forwardKinematics(arm.model, arm.base, q, d);
  ArmPoints p;
  p.joints.push_back(arm.base.translation());
  for (int i = 0; i <= d.n; ++i) p.joints.push_back(d.frames[i].translation());
  p.joints.push_back(d.ee.translation());
  return p;
}

Panel configurationPanel(const Scene& sc, const std::vector<Sample>& s) {
  Panel p;
  p.equal_aspect = true;
  p.xlabel = "x [m]";
  p.ylabel = "y [m]";
  const bool spatial = sc.space() == Space::Spatial;
  p.title = spatial ? "Top view (x-y projection)" : "Plane of motion";
  const int na = static_cast<int>(sc.arms.size());
  std::array<int, 2> off{0, sc.arms[0].model.dof()};

  std::vector<std::vector<ArmPoints>> poses(2);  // [start/end][arm]
  for (int k = 0; k < 2; ++k) {
    const Sample& x = k == 0 ? s.front() : s.back();
    for (int a = 0; a < na; ++a) poses[k].push_back(armPoints(sc.arms[a], x.q.data() + off[a]));
  }
  QRectF ext;
  auto grow = [&](double x, double y, double r = 0) {
    const QRectF b(x - r, y - r, 2 * r, 2 * r);
    ext = ext.isNull() ? b.adjusted(-1e-9, -1e-9, 1e-9, 1e-9) : ext.united(b);
  };
  for (const auto& ps : poses)
    for (const ArmPoints& ap : ps)
      for (const Vec3& v : ap.joints) grow(v.x(), v.y(), 0.03);
  for (const Obstacle& o : sc.obstacles)
    grow(o.center.x(), o.center.y(),
         o.shape == Shape::Circle ? o.radius : 0.5 * std::hypot(o.width, o.height));

  // Desired path, sampled over the run.
  const TaskSpec* abs = enabledTask(sc, TaskType::Absolute);
  if (abs && abs->path.kind != Path::Kind::Hold) {
    Line l;
    l.color = QColor(40, 40, 40);
    l.style = Qt::DashLine;
    l.width = 1.4;
    l.label = "desired path";
    const double T = s.back().t;
    for (int i = 0; i <= 400; ++i) {
      Vec3 pd, vd;
      evaluatePath(abs->path, T * i / 400.0, pd, vd);
      l.pts.emplace_back(pd.x(), pd.y());
    }
    p.lines.push_back(l);
  }
  // Master's traced path.
  {
    Line l;
    l.color = paletteColor(0);
    l.width = 2.0;
    l.label = "traced path (" + sc.arms[sc.master].name + ")";
    for (size_t i : decimate(s.size(), 800))  // the pose the step recorded (Sample::T_Ae)
      l.pts.emplace_back(s[i].T_Ae.translation().x(), s[i].T_Ae.translation().y());
    p.lines.push_back(l);
  }
  p.extent.push_back(ext.adjusted(-0.05, -0.05, 0.05, 0.05));

  const double T = s.back().t;
  p.draw = [sc, poses, na](QPainter& g, const Mapper& m) {
    const double ppm = m.pxPerUnitX();
    // Obstacles at their initial place (movable ones are pushed during the run).
    for (const Obstacle& o : sc.obstacles) {
      const QColor fill = o.movable ? QColor(230, 200, 120) : QColor(200, 200, 200);
      g.setPen(QPen(fill.darker(160), 1.2));
      g.setBrush(fill);
      const QPointF c = m(o.center.x(), o.center.y());
      if (o.shape == Shape::Circle) {
        g.drawEllipse(c, o.radius * ppm, o.radius * ppm);
      } else {
        g.save();
        g.translate(c);
        g.rotate(-o.angle * 180 / M_PI);
        g.drawRect(QRectF(-0.5 * o.width * ppm, -0.5 * o.height * ppm, o.width * ppm,
                          o.height * ppm));
        g.restore();
      }
      if (!o.name.empty()) {
        g.setPen(Qt::black);
        g.setFont(font(11));
        g.drawText(c + QPointF(4, -4 - (o.shape == Shape::Circle ? o.radius : 0.5 * o.height) * ppm),
                   qs(o.name));
      }
    }
    for (int k = 0; k < 2; ++k) {
      const int alpha = k == 0 ? 70 : 255;
      // Held object between the end-effectors (as the world places it).
      if (sc.object && na > 0) {
        const Vec3 pa = poses[k][0].joints.back();
        Vec3 c = pa;
        double ang = 0;
        if (na > 1) {
          const Vec3 pb = poses[k][1].joints.back();
          c = 0.5 * (pa + pb);
          ang = std::atan2(pb.y() - pa.y(), pb.x() - pa.x());
        }
        g.setPen(QPen(QColor(120, 60, 20, alpha), 1.2));
        g.setBrush(QColor(205, 133, 63, alpha));
        const QPointF q = m(c.x(), c.y());
        if (sc.object->shape == Shape::Circle) {
          g.drawEllipse(q, sc.object->radius * ppm, sc.object->radius * ppm);
        } else {
          g.save();
          g.translate(q);
          g.rotate(-ang * 180 / M_PI);
          g.drawRect(QRectF(-0.5 * sc.object->width * ppm, -0.5 * sc.object->height * ppm,
                            sc.object->width * ppm, sc.object->height * ppm));
          g.restore();
        }
      }
      for (int a = 0; a < na; ++a) {
        QColor col = paletteColor(a == 0 ? 0 : 1);
        col.setAlpha(alpha);
        const auto& pts = poses[k][a].joints;
        const RobotModel& rm = sc.arms[a].model;
        for (size_t i = 1; i + 2 < pts.size(); ++i) {
          const size_t link = i - 1;
          // Planar links at their collision width; spatial links, seen from above, thin.
          const double px = rm.planar && link < rm.link_width.size() ? rm.link_width[link] * ppm : 6.0;
          QPen pen(col, std::clamp(px, 2.0, 40.0));
          pen.setCapStyle(Qt::RoundCap);
          g.setPen(pen);
          g.drawLine(m(pts[i].x(), pts[i].y()), m(pts[i + 1].x(), pts[i + 1].y()));
        }
        // Tool offset (flange -> tool point), thin.
        g.setPen(QPen(col, 2));
        const Vec3& fl = pts[pts.size() - 2];
        const Vec3& tp = pts.back();
        g.drawLine(m(fl.x(), fl.y()), m(tp.x(), tp.y()));
        g.setPen(QPen(QColor(0, 0, 0, alpha), 1));
        g.setBrush(QColor(255, 255, 255, alpha));
        for (size_t i = 1; i + 2 < pts.size(); ++i) g.drawEllipse(m(pts[i].x(), pts[i].y()), 4, 4);
        // Base: a small filled square.
        g.setBrush(QColor(60, 60, 60, alpha));
        const QPointF b = m(pts[0].x(), pts[0].y());
        g.drawRect(QRectF(b.x() - 7, b.y() - 7, 14, 14));
        if (k == 1) {
          g.setPen(Qt::black);
          g.setFont(font(12, true));
          g.drawText(b + QPointF(10, 16), qs(sc.arms[a].name));
        }
      }
    }
  };
  QColor faded = paletteColor(0);
  faded.setAlpha(70);
  p.extra_legend.push_back({"start, t = 0 s", faded, Qt::SolidLine, 5, false});
  p.extra_legend.push_back(
      {"end, t = " + QString::number(T, 'g', 4).toStdString() + " s", paletteColor(0),
       Qt::SolidLine, 5, false});
  if (!sc.obstacles.empty())
    p.extra_legend.push_back({"obstacle (initial place)", QColor(200, 200, 200), Qt::SolidLine, 1, true});
  if (sc.object) p.extra_legend.push_back({"held object", QColor(205, 133, 63), Qt::SolidLine, 1, true});
  return p;
}

// Line style per run when two runs share a panel; the colour names the joint or quantity.
constexpr Qt::PenStyle kRunStyle[2] = {Qt::SolidLine, Qt::DashLine};

/// Legend rows for the two runs' line styles, in colour c.
std::vector<LegendEntry> runLegend(const std::vector<const FigureRun*>& runs, QColor c) {
  std::vector<LegendEntry> out;
  for (size_t k = 0; k < runs.size() && k < 2; ++k) out.push_back({runs[k]->label, c, kRunStyle[k], 1.6, false});
  return out;
}

/// Adds a horizontal reference line unless one of the same colour already sits at y (two
/// runs usually share their limits; a changed one shows as a second line), naming it once.
void addReference(Panel& p, double t0, double t1, double y, QColor c, Qt::PenStyle st,
                  const std::string& label) {
  if (!std::isfinite(y)) return;
  for (const Line& l : p.lines)
    if (l.pts.size() == 2 && l.color == c && l.pts[0].y() == y) return;
  bool named = false;
  for (const Line& l : p.lines) named |= l.label == label;
  p.lines.push_back(hline(t0, t1, y, c, st, named ? "" : label));
}

/// A panel against time: its title and its y axis.
Panel timePanel(const std::string& title, const std::string& ylabel) {
  Panel p;
  p.title = title;
  p.xlabel = "t [s]";
  p.ylabel = ylabel;
  return p;
}

/// A figure of one panel, 1000 px wide.
Figure onePanel(const std::string& title, int height, Panel p) {
  Figure f;
  f.title = title;
  f.width = 1000;
  f.panel_height = height;
  f.panels.push_back(std::move(p));
  return f;
}

/// The runs a figure set draws and what every figure of it shares: the time span, the
/// decimated sample indices, the run styles. renderRunFigures has one run; renderCompareFigures
/// two (stems prefixed compare_, one trace per run in every panel, the line style naming it).
class FigureSet {
 public:
  explicit FigureSet(const std::vector<const FigureRun*>& runs);

  Figure configuration() const;
  Figure jointPositions() const { return jointFigure("positions", "q [rad]", true); }
  Figure jointVelocities() const { return jointFigure("velocities", "dq [rad/s]", false); }
  Figure errors() const;
  std::optional<Figure> obstacleDistance() const;
  Figure relativeManipulability() const;
  Figure scaleFactor() const;

  bool paired() const { return paired_; }

 private:
  // Joint positions against the model's limits and the joint-limit task's q_L, q_T;
  // joint velocities against the bounds in force (a fault lowers them, 6.4).
  Figure jointFigure(const std::string& what, const std::string& ylabel, bool positions) const;
  // Minimum obstacle distance against d_T (5.4-5.6): its own figure for one run, a panel of
  // the errors figure (the thesis's side-by-side quantities) for two.
  Panel distancePanel() const;
  /// One line per run of the quantity g in colour c: styled per run when paired, else `style`.
  void each(Panel& p, const std::function<double(const Sample&, int run)>& g, QColor c, const std::string& label,
            const std::function<bool(int run)>& has = {}, Qt::PenStyle style = Qt::SolidLine) const;
  /// Index into q of joint j of `arm` in run `run`, or -1 if that run lacks it.
  int jointOf(int run, int arm, int j) const;
  /// A figure's title: the scene's name, what it shows, and ", two runs" when paired.
  std::string title(const std::string& what) const { return name_ + ": " + what + (paired_ ? ", two runs" : ""); }

  std::vector<const FigureRun*> runs_;
  bool paired_;
  int nr_;
  const Scene& sa_;
  std::string name_;
  Qt::PenStyle ref_;  // thresholds dotted when paired: there a dash names run B
  std::vector<std::vector<size_t>> idx_;
  double t0_ = 0, t1_ = 0;
  bool obstacles_ = false;
};

FigureSet::FigureSet(const std::vector<const FigureRun*>& runs)
    : runs_(runs),
      paired_(runs.size() > 1),
      nr_(static_cast<int>(runs.size())),
      sa_(*runs[0]->scene),
      name_(sa_.name.empty() ? std::string("scene") : sa_.name),
      ref_(paired_ ? Qt::DotLine : Qt::DashLine),
      idx_(runs.size()) {
  for (int k = 0; k < nr_; ++k) {
    const auto& s = *runs_[k]->samples;
    idx_[k] = decimate(s.size());
    t0_ = k == 0 ? s.front().t : std::min(t0_, s.front().t);
    t1_ = k == 0 ? s.back().t : std::max(t1_, s.back().t);
    obstacles_ |= !runs_[k]->scene->obstacles.empty();
  }
}

void FigureSet::each(Panel& p, const std::function<double(const Sample&, int run)>& g, QColor c,
                     const std::string& label, const std::function<bool(int run)>& has, Qt::PenStyle style) const {
  for (int k = 0; k < nr_; ++k) {
    if (has && !has(k)) continue;
    Line l = series(*runs_[k]->samples, idx_[k], [&](const Sample& x) { return g(x, k); }, c, k == 0 ? label : "");
    l.style = paired_ ? kRunStyle[k] : style;
    p.lines.push_back(std::move(l));
  }
  if (paired_ && p.extra_legend.empty()) p.extra_legend = runLegend(runs_, c);
}

int FigureSet::jointOf(int run, int arm, int j) const {
  const Scene& s = *runs_[run]->scene;
  if (arm >= static_cast<int>(s.arms.size()) || j >= s.arms[arm].model.dof()) return -1;
  return arm == 0 ? j : s.arms[0].model.dof() + j;
}

Figure FigureSet::configuration() const {
  Figure f;
  f.title = name_ + ": configuration" + (paired_ ? ", " + runs_[0]->label + " | " + runs_[1]->label : "");
  f.cols = nr_;
  f.width = paired_ ? 1700 : 1000;
  f.panel_height = 760;
  for (const FigureRun* r : runs_) {
    Panel p = configurationPanel(*r->scene, *r->samples);
    if (paired_) p.title = r->label;
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure FigureSet::jointFigure(const std::string& what, const std::string& ylabel, bool positions) const {
  Figure f;
  f.title = title("joint " + what);
  f.cols = gridCols(sa_.dof());
  f.panel_height = 240;
  const int na = static_cast<int>(sa_.arms.size());
  for (int arm = 0, i = 0; arm < na; ++arm)
    for (int j = 0; j < sa_.arms[arm].model.dof(); ++j, ++i) {
      const JointSpec& ja = sa_.arms[arm].model.joints[j];
      Panel p = timePanel("joint " + jointLabel(sa_, arm, j) + (positions && !ja.name.empty() ? " (" + ja.name + ")" : ""),
                          ylabel);
      auto value = [&](const Sample& x, int run) {
        const int n = jointOf(run, arm, j);
        const VecN& v = positions ? x.q : x.dq;
        return n >= 0 && n < v.size() ? v(n) : kNaN;
      };
      each(p, value, paletteColor(i), (positions ? "q_" : "dq_") + jointLabel(sa_, arm, j),
           [&](int run) { return jointOf(run, arm, j) >= 0; });
      for (int k = 0; k < nr_; ++k) {
        const int n = jointOf(k, arm, j);
        if (n < 0) continue;
        const Scene& s = *runs_[k]->scene;
        if (positions) {
          const JointSpec& js = s.arms[arm].model.joints[j];
          if (!js.continuous) {
            addReference(p, t0_, t1_, js.lower, QColor(90, 90, 90), Qt::SolidLine, "joint limit");
            addReference(p, t0_, t1_, js.upper, QColor(90, 90, 90), Qt::SolidLine, "joint limit");
          }
          if (const TaskSpec* jl = enabledTask(s, TaskType::JointLimits))
            for (const CriticalJoint& cj : jl->joints)
              if (cj.arm == arm && cj.joint == j) {
                addReference(p, t0_, t1_, cj.limit_lower, kLimitColor, ref_, "q_L");
                addReference(p, t0_, t1_, cj.limit_upper, kLimitColor, ref_, "q_L");
                addReference(p, t0_, t1_, cj.threshold_lower, kThresholdColor, ref_, "q_T");
                addReference(p, t0_, t1_, cj.threshold_upper, kThresholdColor, ref_, "q_T");
              }
        } else {
          auto bound = [n](const Sample& x, bool up) {
            const VecN& v = up ? x.upper : x.lower;
            return n < v.size() && std::isfinite(v(n)) ? v(n) : kNaN;
          };
          for (bool up : {true, false}) {
            Line l = series(*runs_[k]->samples, idx_[k], [&](const Sample& x) { return bound(x, up); }, kLimitColor,
                            up && k == 0 ? "bound" : "");
            l.style = paired_ ? kRunStyle[k] : Qt::DashLine;
            l.width = 1.3;
            p.lines.push_back(std::move(l));
          }
        }
      }
      p.legend = !paired_ || f.panels.empty();  // paired: the same runs in every panel
      if (!p.legend) p.extra_legend.clear();
      f.panels.push_back(std::move(p));
    }
  return f;
}

Panel FigureSet::distancePanel() const {
  Panel p = timePanel(titleOf(QuantityId::MinDistance, "closest link, surface to surface"), "d [m]");
  each(p, [](const Sample& x, int) { return std::isfinite(x.min_distance) ? x.min_distance : kNaN; },
       paletteColor(0), paired_ ? "" : "d_min");
  for (const FigureRun* r : runs_)
    if (const TaskSpec* ob = enabledTask(*r->scene, TaskType::Obstacle))
      addReference(p, t0_, t1_, ob->threshold, kThresholdColor, ref_, "d_T");
  addReference(p, t0_, t1_, 0.0, kLimitColor, Qt::SolidLine, "contact");
  return p;
}

// Errors: relative pose (4.10) and path; two runs: the obstacle distance beside them.
Figure FigureSet::errors() const {
  Figure f;
  f.title = title("task errors");
  f.panel_height = 260;
  f.width = 1000;
  auto errPanel = [&](const std::string& title, const std::string& ylabel,
                      const std::function<double(const Sample&)>& g, QColor c) {
    Panel p = timePanel(title, ylabel);
    each(p, [&](const Sample& x, int) { return g(x); }, c, "");
    p.logy = wantsLog(p.lines);
    if (!p.logy) p.ymin = 0;
    f.panels.push_back(std::move(p));
  };
  if (sa_.dualArm()) {
    errPanel(titleOf(QuantityId::RelativeError, "position |e_R,p|"), "error [m]",
             [](const Sample& x) { return x.rel_pos_error; }, paletteColor(0));
    errPanel(titleOf(QuantityId::RelativeError, "orientation |e_R,o|"), "error [rad]",
             [](const Sample& x) { return x.rel_ori_error; }, paletteColor(1));
  }
  errPanel(titleOf(QuantityId::PathError), "error [m]", [](const Sample& x) { return x.path_error; },
           paletteColor(2));
  if (paired_ && obstacles_) f.panels.push_back(distancePanel());
  return f;
}

std::optional<Figure> FigureSet::obstacleDistance() const {
  if (paired_ || !obstacles_) return std::nullopt;  // paired: a panel of the errors figure
  return onePanel(name_ + ": minimum obstacle distance", 420, distancePanel());
}

// Relative manipulability r_i (6.2); one run: arm B dashed.
Figure FigureSet::relativeManipulability() const {
  Panel p = timePanel(titleOf(QuantityId::RelManip, "each joint"), "r_i [-]");
  if (paired_) p.extra_legend = runLegend(runs_, Qt::black);
  const int na = static_cast<int>(sa_.arms.size());
  for (int arm = 0, i = 0; arm < na; ++arm)
    for (int j = 0; j < sa_.arms[arm].model.dof(); ++j, ++i)
      each(p,
           [&](const Sample& x, int run) {
             const int n = jointOf(run, arm, j);
             return n >= 0 && n < x.r.size() ? x.r(n) : kNaN;
           },
           paletteColor(i), "r_" + jointLabel(sa_, arm, j), [&](int run) { return jointOf(run, arm, j) >= 0; },
           arm == 1 ? Qt::DashLine : Qt::SolidLine);
  return onePanel(title("relative manipulability"), 460, std::move(p));
}

// SNS scale factor (3.21).
Figure FigureSet::scaleFactor() const {
  Panel p = timePanel(titleOf(QuantityId::Scale, "smallest over the levels"), "s [-]");
  each(p, [](const Sample& x, int) { return x.s; }, paletteColor(0), paired_ ? "" : "s");
  p.ymin = 0;
  p.ymax = 1.05;
  return onePanel(title("task scale factor"), 380, std::move(p));
}

/// The figures, in the order they are written: a new figure is one entry (its stem and the
/// member that builds it; nullopt when it does not apply to these runs).
struct FigureEntry {
  const char* stem;
  std::optional<Figure> (*build)(const FigureSet&);
};
const FigureEntry kFigures[] = {
    {"configuration", [](const FigureSet& s) -> std::optional<Figure> { return s.configuration(); }},
    {"joint_positions", [](const FigureSet& s) -> std::optional<Figure> { return s.jointPositions(); }},
    {"joint_velocities", [](const FigureSet& s) -> std::optional<Figure> { return s.jointVelocities(); }},
    {"errors", [](const FigureSet& s) -> std::optional<Figure> { return s.errors(); }},
    {"obstacle_distance", [](const FigureSet& s) { return s.obstacleDistance(); }},
    {"relative_manipulability", [](const FigureSet& s) -> std::optional<Figure> { return s.relativeManipulability(); }},
    {"scale_factor", [](const FigureSet& s) -> std::optional<Figure> { return s.scaleFactor(); }},
};

std::vector<std::string> renderFigureSet(const std::vector<const FigureRun*>& runs, const std::string& dir) {
  for (const FigureRun* r : runs) {
    if (!r->scene || !r->samples || r->samples->empty())
      throw Error("figures: " + (r->label.empty() ? std::string("the run") : r->label) + " recorded no samples");
    if (r->scene->arms.empty()) throw Error("figures: the scene has no arms");
  }
  const FigureSet set(runs);
  const std::string base = dir.empty() ? std::string(".") : dir;
  const std::string prefix = set.paired() ? "compare_" : "";
  std::vector<std::string> written;
  for (const FigureEntry& e : kFigures)
    if (const std::optional<Figure> f = e.build(set)) {
      writeFigure(*f, base + "/" + prefix + e.stem);
      written.push_back(prefix + e.stem);
    }
  return written;
}

}  // namespace

std::vector<std::string> renderRunFigures(const Scene& sc, const std::vector<Sample>& s,
                                          const std::string& dir) {
  const FigureRun run{&sc, &s, ""};
  return renderFigureSet({&run}, dir);
}

std::vector<std::string> renderCompareFigures(const FigureRun& a, const FigureRun& b,
                                              const std::string& dir) {
  return renderFigureSet({&a, &b}, dir);
}

}  // namespace dal
