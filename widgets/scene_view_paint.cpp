#include <QPainter>
#include <QPainterPath>
#include <QRegularExpression>
#include <algorithm>
#include <cmath>

#include "core/control/path.h"
#include "widgets/readout.h"
#include "widgets/scene_view.h"

// How the scene view draws a frame: grid, path, obstacles, arms, the held object, the
// joint-limit arcs, ellipses, r_i bars, the compare legend and the read-out (paintScene is
// also what pictures and clips draw, without GL).

namespace dal {

const QColor kRunBColor(140, 60, 170, 120);

namespace {
const QColor kBg(250, 250, 247);
const QColor kGridMinor(232, 232, 228), kGridMajor(205, 205, 200);
const QColor kArmColor[2] = {QColor(40, 90, 170), QColor(190, 90, 30)};
const QColor kTarget(200, 30, 60), kPath(120, 120, 120);
const QColor kObstacle(90, 90, 95), kMovable(120, 100, 70);

QColor mix(const QColor& a, const QColor& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return QColor::fromRgbF(a.redF() + (b.redF() - a.redF()) * t, a.greenF() + (b.greenF() - a.greenF()) * t,
                          a.blueF() + (b.blueF() - a.blueF()) * t, a.alphaF() + (b.alphaF() - a.alphaF()) * t);
}
double deg(double rad) { return rad * 180.0 / M_PI; }

/// An obstacle's (or the held object's) outline at `sc` on the screen, turned by `ang`, with
/// the painter's pen and brush.
template <class Body>  // Obstacle or HeldObject: a shape, a radius or width and height
void drawShape(QPainter& p, const Body& o, const QPointF& sc, double ang, double scale) {
  if (o.shape == Shape::Circle) {
    p.drawEllipse(sc, o.radius * scale, o.radius * scale);
  } else {
    p.save();
    p.translate(sc);
    p.rotate(-deg(ang));
    p.drawRect(QRectF(-0.5 * o.width * scale, -0.5 * o.height * scale, o.width * scale, o.height * scale));
    p.restore();
  }
}
}  // namespace

void SceneView::paintGL() {
  frame_clock_.start();
  if (!fitted_) fitScene();
  QPainter p(paintDevice());
  paintScene(p);
  p.end();
  const double ms = frame_clock_.nsecsElapsed() * 1e-6;
  frame_ms_.push_back(ms);
  if (frame_ms_.size() > 100000) frame_ms_.erase(frame_ms_.begin(), frame_ms_.begin() + 50000);
  emit frameDrawn(ms);
}

void SceneView::paintScene(QPainter& p) {
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), kBg);
  labels_.reset(rect());
  hud_rect_ = gauge_rect_ = scale_rect_ = QRectF();
  const Scene& s = doc_->scene();
  const Simulation* sim = shownSim();
  if (ov_.grid) drawGrid(p);
  if (!sim || s.arms.empty()) {
    p.setPen(Qt::darkRed);
    p.setFont(labelFont(11));
    const QString why = shows_ == Shows::RunB && runner_->sim() ? tr("Not comparing: there is no run B.")
                                                                : tr("The scene cannot run:\n%1").arg(runner_->lastError());
    p.drawText(rect().adjusted(20, 20, -20, -20), Qt::AlignCenter | Qt::TextWordWrap, why);
    return;
  }
  const bool only_b = shows_ == Shows::RunB;
  const Scene* run_scene = only_b ? &sim->scene() : nullptr;  // B's arms may carry B's overrides
  const Sample* scrub = shownScrub();
  // The live report belongs to the live state; while scrubbing only the recorded q is drawn.
  const StepReport* r = (!scrub && sim->steps() > 0) ? &sim->report() : nullptr;
  const VecN q = scrub ? scrub->q : sim->q();
  std::array<ChainData, 2> ch;
  chainsAt(q, ch, run_scene);

  drawPath(p, r);
  drawObstacles(p, r);
  if (ov_.ghosts && !only_b) {  // the ghosts are self-motions of A's configuration
    for (const VecN& g : ghosts_)
      drawArms(p, g, QColor(60, 150, 90, 50), QColor(60, 150, 90, 70), false);
    if (preview_) drawArms(p, *preview_, QColor(40, 160, 80, 150), QColor(20, 110, 50, 200), false);
  }
  const Simulation* b = runner_->simB();
  if (b && shows_ == Shows::Overlay) {
    // Run B under A, in its own colour, at the same instant (the scrubbed one too).
    const Sample* xb = scrub ? runner_->sampleB(runner_->scrubIndex()) : nullptr;
    drawArms(p, xb ? xb->q : b->q(), kRunBColor, kRunBColor.darker(130), false, &b->scene());
  }
  if (s.object) drawObject(p, ch);
  // Alone in its half, B is drawn solid (bases, names, frames) in B's colour, opaque.
  drawArms(p, q, only_b ? QColor(kRunBColor.rgb()) : QColor(), QColor(), true, run_scene);
  if (r && ov_.limits) drawLimits(p, ch, q, *r);
  if (r && ov_.ellipses) drawEllipses(p, ch, *r);
  if (r && ov_.r_bars) drawRBars(p, ch, *r);
  if (ov_.hud) drawHud(p, r, scrub);
  const CompareLegend legend = compareLegend();
  if (!legend.rows.empty()) labels_.block(legend.box);  // scene labels keep off the legend
  labels_.draw(p);
  if (!legend.rows.empty()) drawCompareLegend(p, legend);
}

SceneView::CompareLegend SceneView::compareLegend() const {
  CompareLegend L;
  if (!runner_->simB()) return L;
  L.font = labelFont(9);
  std::vector<std::pair<QColor, QString>> rows;
  if (shows_ != Shows::RunB)
    rows.emplace_back(kArmColor[0], shows_ == Shows::RunA ? tr("A: the scene as it is")
                                                          : tr("A: the scene as it is (solid arms)"));
  if (shows_ != Shows::RunA) rows.emplace_back(kRunBColor, runner_->labelB());
  // Each label wraps at spaces to what the view leaves beside the colour swatch (8 px
  // margins, 38 px swatch before the text, 10 after), anywhere in a word longer than that.
  const QFontMetrics fm(L.font);
  const int room = std::max(40, width() - 16 - 48);
  double y = 6, wmax = 0;
  for (const auto& [colour, text] : rows) {
    int flags = Qt::TextWordWrap;
    QRect br = fm.boundingRect(QRect(0, 0, room, 100000), flags, text);
    if (br.width() > room) flags = Qt::TextWrapAnywhere, br = fm.boundingRect(QRect(0, 0, room, 100000), flags, text);
    L.rows.push_back({colour, text, QRectF(38, y, br.width(), br.height()), flags});
    y += br.height();
    wmax = std::max<double>(wmax, br.width());
  }
  // Bottom left, 28 px above the view's bottom and clear of the scale bar's label (a label
  // wrapped to the view's width reaches the bar's columns).
  const double bottom = scale_rect_.isNull() ? height() - 28 : std::min<double>(height() - 28, scale_rect_.top() - 2);
  L.box = QRectF(8, bottom - (y + 6), wmax + 48, y + 6);
  for (LegendRow& r : L.rows) r.text_rect.translate(L.box.topLeft());
  return L;
}

void SceneView::drawCompareLegend(QPainter& p, const CompareLegend& L) {
  // Which drawing is which run: A solid in the arms' colours, B violet (translucent overlaid).
  p.setFont(L.font);
  const QFontMetrics fm(p.font());
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 255, 215));
  p.drawRoundedRect(L.box, 4, 4);
  for (const LegendRow& r : L.rows) {
    const double y = r.text_rect.top() + fm.height() / 2.0;  // beside the label's first line
    p.setPen(QPen(r.colour, 5, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(QPointF(L.box.left() + 8, y), QPointF(L.box.left() + 30, y));
    p.setPen(QColor(30, 30, 30));
    p.drawText(r.text_rect, r.flags, r.text);
  }
}

void SceneView::drawGrid(QPainter& p) {
  // Metres grid: minor lines every 0.1 m (or 1 m when zoomed out), majors every metre.
  const Vec3 lo = toWorld(QPointF(0, height())), hi = toWorld(QPointF(width(), 0));
  const double minor = scale_ > 60 ? 0.1 : (scale_ > 8 ? 1.0 : 10.0);
  const double major = minor * 10;
  for (int pass = 0; pass < 2; ++pass) {
    const double step = pass ? major : minor;
    p.setPen(QPen(pass ? kGridMajor : kGridMinor, pass ? 1.2 : 1.0));
    for (double x = std::floor(lo.x() / step) * step; x <= hi.x(); x += step) {
      const double sx = toScreen(Vec3(x, 0, 0)).x();
      p.drawLine(QPointF(sx, 0), QPointF(sx, height()));
    }
    for (double y = std::floor(lo.y() / step) * step; y <= hi.y(); y += step) {
      const double sy = toScreen(Vec3(0, y, 0)).y();
      p.drawLine(QPointF(0, sy), QPointF(width(), sy));
    }
  }
  // Axes and a scale label.
  p.setPen(QPen(QColor(170, 170, 165), 1.5));
  const QPointF o = toScreen(Vec3::Zero());
  p.drawLine(QPointF(o.x(), 0), QPointF(o.x(), height()));
  p.drawLine(QPointF(0, o.y()), QPointF(width(), o.y()));
  p.setFont(labelFont(8));
  p.setPen(QColor(130, 130, 125));
  for (double x = std::floor(lo.x() / major) * major; x <= hi.x(); x += major)
    p.drawText(toScreen(Vec3(x, 0, 0)) + QPointF(3, -3), QString::number(x, 'g', 3) + " m");
  const double bar_px = minor * scale_ * (minor * scale_ < 40 ? 10 : 1);
  const double bar_m = bar_px / scale_;
  const QPointF b0(width() - bar_px - 16, height() - 14);
  p.setPen(QPen(QColor(80, 80, 80), 2));
  p.drawLine(b0, b0 + QPointF(bar_px, 0));
  p.drawText(b0 + QPointF(0, -5), QString::number(bar_m, 'g', 3) + " m");
  const QFontMetricsF fm(p.font());
  scale_rect_ = QRectF(b0.x(), b0.y() - 5 - fm.ascent(), std::max(bar_px, fm.horizontalAdvance("0.000 m")), fm.ascent() + 8);
  labels_.block(scale_rect_);
}

QString SceneView::readoutText() const { return hudLines().join('\n'); }

QStringList SceneView::hudLines() const {
  QStringList lines = readoutLines(doc_->scene(), *runner_);
  if (shows_ == Shows::Overlay || lines.isEmpty()) return lines;
  // A's half: A's lines only (B's is in the other half, and a narrow half has no room).
  if (shows_ == Shows::RunA) return lines.filter(QRegularExpression("^(?!B: )"));
  // B's half: the clock, then B's own line (A's lines are in the other half).
  const QString b = lines.filter(QRegularExpression("^B: ")).value(0);
  // Before the first step the read-out has no run lines yet: B is compared, not started.
  if (!b.isEmpty()) return {lines.front(), b};
  return {lines.front(), runner_->simB() ? tr("B: not started") : tr("B: not comparing")};
}

bool SceneView::showsLiveContacts() const {
  const Simulation* sim = runner_->sim();
  return sim && runner_->scrubIndex() < 0;
}

void SceneView::drawPath(QPainter& p, const StepReport* r) {
  const Scene& s = doc_->scene();
  const int k = doc_->absoluteTask();
  if (k < 0) return;
  const Path& path = s.tasks[k].path;
  QPen pen(kPath, 1.5, Qt::DashLine);
  p.setPen(pen);
  p.setBrush(Qt::NoBrush);
  auto handle = [&](const Vec3& w, const QColor& c) {
    p.setPen(QPen(c, 1.5));
    p.setBrush(QColor(c.red(), c.green(), c.blue(), 60));
    p.drawEllipse(toScreen(w), 6, 6);
  };
  switch (path.kind) {
    case Path::Kind::Line:
      if ((path.to - path.from).norm() > 1e-12) {
        p.drawLine(toScreen(path.from), toScreen(path.to));
        handle(path.from, kPath);
        handle(path.to, kPath);
      }
      break;
    case Path::Kind::Circle: {
      const QPointF c = toScreen(path.center);
      p.drawEllipse(c, path.radius * scale_, path.radius * scale_);
      handle(path.center, kPath);
      break;
    }
    case Path::Kind::Waypoints: {
      QPolygonF poly;
      for (const Vec3& w : path.points) poly << toScreen(w);
      p.drawPolyline(poly);
      for (const Vec3& w : path.points) handle(w, kPath);
      break;
    }
    case Path::Kind::Hold:
      break;
  }
  // Desired point p_Ad(t) from the report, or the path at t when not yet stepped.
  const Vec3 pd = r ? r->p_Ad : targetPoint();
  const QPointF c = toScreen(pd);
  p.setPen(QPen(kTarget, 2));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(c, 9, 9);
  p.drawLine(c - QPointF(13, 0), c + QPointF(13, 0));
  p.drawLine(c - QPointF(0, 13), c + QPointF(0, 13));
  labels_.add(tr("target"), labelFont(8), kTarget, c, QPointF(12, -10));
}

void SceneView::drawObstacles(QPainter& p, const StepReport* r) {
  const Scene& s = doc_->scene();
  const Simulation* sim = shownSim();
  const World& w = sim->world();
  const TaskSpec* ob = s.findTask(TaskType::Obstacle);
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const bool live = static_cast<int>(i) < w.obstacleCount();
    const Vec3 c = live ? w.obstacleCenter(static_cast<int>(i)) : o.center;
    const double ang = live ? w.obstacleAngle(static_cast<int>(i)) : o.angle;
    const QPointF sc = toScreen(c);
    const bool sel = static_cast<int>(i) == sel_obstacle_;
    p.setPen(QPen(sel ? QColor(250, 170, 0) : QColor(40, 40, 40), sel ? 3 : 1.2));
    p.setBrush(o.movable ? kMovable : kObstacle);
    drawShape(p, o, sc, ang, scale_);
    // d_T zone (5.5): surface-to-surface threshold where the obstacle task activates.
    if (ov_.obstacle && ob && ob->enabled) {
      p.setPen(QPen(QColor(220, 120, 0, 150), 1, Qt::DotLine));
      p.setBrush(QColor(255, 170, 60, 22));
      if (o.shape == Shape::Circle) {
        const double R = (o.radius + ob->threshold) * scale_;
        p.drawEllipse(sc, R, R);
      } else {
        p.save();
        p.translate(sc);
        p.rotate(-deg(ang));
        const double t = ob->threshold * scale_;
        p.drawRoundedRect(QRectF(-0.5 * o.width * scale_ - t, -0.5 * o.height * scale_ - t,
                                 o.width * scale_ + 2 * t, o.height * scale_ + 2 * t), t, t);
        p.restore();
      }
    }
    if (!o.name.empty()) {
      const QPointF top = sc - QPointF(0, (o.shape == Shape::Circle ? o.radius : 0.5 * o.height) * scale_);
      labels_.add(QString::fromStdString(o.name), labelFont(8), QColor(60, 60, 60), top, QPointF(-20, -6));
    }
  }
  if (!ov_.obstacle) return;
  // The closest pair and the contacts belong to the live state: not while scrubbing (the
  // read-out gives the recorded distance). After an obstacle edit the world's are current
  // (it recomputes them for the new poses), the report's are not.
  if (!showsLiveContacts()) return;
  // Closest link-obstacle pair (from the report when the obstacle task ran, else the world).
  const bool fresh_report = r && r->closest.valid && !runner_->sim()->worldEditedSinceStep();
  const ObstacleDistance& cd = fresh_report ? r->closest : w.closest();
  if (cd.valid) {
    const double dT = ob ? ob->threshold : 0;
    const bool inside = ob && cd.distance < dT;
    p.setPen(QPen(inside ? QColor(220, 40, 30) : QColor(60, 130, 60), 2));
    p.drawLine(toScreen(cd.point_arm), toScreen(cd.point_obstacle));
    p.setBrush(p.pen().color());
    p.drawEllipse(toScreen(cd.point_arm), 3, 3);
    p.drawEllipse(toScreen(cd.point_obstacle), 3, 3);
    // Millimetres, as the read-out says them (one unit for distances in both views).
    QString label = QString("d = %1 mm").arg(1000 * cd.distance, 0, 'f', 1);
    if (fresh_report && r->k_a > 0) label += QString("  k_a = %1").arg(r->k_a, 0, 'g', 3);
    labels_.add(label, labelFont(8), p.pen().color(), 0.5 * (toScreen(cd.point_arm) + toScreen(cd.point_obstacle)),
                QPointF(8, 4));
  }
  // Contacts: a flash ring, larger the step a contact begins.
  for (int i = 0; i < w.contactCount(); ++i) {
    const Contact& c = w.contact(i);
    p.setPen(QPen(QColor(230, 0, 0), c.began ? 4 : 2));
    p.setBrush(QColor(255, 60, 0, 90));
    p.drawEllipse(toScreen(c.point), c.began ? 16 : 10, c.began ? 16 : 10);
  }
}

void SceneView::drawArms(QPainter& p, const VecN& q, const QColor& link, const QColor& joint, bool solid,
                         const Scene* scene) {
  const Scene& s = scene ? *scene : doc_->scene();
  std::array<ChainData, 2> ch;
  chainsAt(q, ch, &s);
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
    const RobotModel& m = s.arms[a].model;
    const ChainData& d = ch[a];
    const QColor lc = solid && !link.isValid() ? kArmColor[a] : link;
    const QColor jc = solid ? QColor(30, 30, 30) : joint;
    if (solid) {
      // Base: a hatched pedestal.
      const QPointF b = toScreen(s.arms[a].base.translation());
      p.setPen(QPen(QColor(50, 50, 50), 1.5));
      p.setBrush(QColor(170, 170, 170));
      QPolygonF ped;
      ped << b << b + QPointF(-14, 18) << b + QPointF(14, 18);
      p.drawPolygon(ped);
      p.drawLine(b + QPointF(-20, 18), b + QPointF(20, 18));
    }
    for (int i = 0; i < m.dof(); ++i) {
      const double wdt = i < static_cast<int>(m.link_width.size()) ? m.link_width[i] : 0.04;
      QPen pen(lc, std::max(3.0, wdt * scale_), Qt::SolidLine, Qt::RoundCap);
      p.setPen(pen);
      p.drawLine(toScreen(d.frames[i].translation()), toScreen(d.frames[i + 1].translation()));
    }
    // Tool segment (flange -> tool point), thin.
    p.setPen(QPen(lc, 2));
    p.drawLine(toScreen(d.frames[m.dof()].translation()), toScreen(d.ee.translation()));
    p.setPen(QPen(jc, 1.2));
    p.setBrush(solid ? QColor(255, 255, 255) : joint);
    for (int i = 0; i < m.dof(); ++i) p.drawEllipse(toScreen(d.frames[i].translation()), 4.5, 4.5);
    if (solid) {
      // End-effector frame (x axis) and arm name.
      const QPointF e = toScreen(d.ee.translation());
      const Vec3 xa = d.ee.translation() + 0.12 * d.ee.linear().col(0);
      p.setPen(QPen(lc.darker(140), 2));
      p.drawLine(e, toScreen(xa));
      p.setBrush(lc);
      p.drawEllipse(e, 4, 4);
      const QPointF b = toScreen(s.arms[a].base.translation());
      labels_.add(QString::fromStdString(s.arms[a].name) +
                      (static_cast<int>(a) == s.master && s.dualArm() ? tr(" (master)") : QString()),
                  labelFont(9), lc.darker(150), b, QPointF(-30, 34));
    }
  }
}

void SceneView::drawObject(QPainter& p, const std::array<ChainData, 2>& ch) {
  const Scene& s = doc_->scene();
  const HeldObject& o = *s.object;
  // Same placement as the world: centre between the end-effectors, along master -> slave.
  const Vec3 pa = ch[s.master].ee.translation();
  Vec3 c = pa;
  double ang = planarAngle(ch[s.master].ee);
  if (s.dualArm()) {
    const Vec3 pb = ch[1 - s.master].ee.translation();
    c = 0.5 * (pa + pb);
    if ((pb - pa).head<2>().norm() > 1e-12) ang = std::atan2(pb.y() - pa.y(), pb.x() - pa.x());
  }
  p.setPen(QPen(QColor(90, 60, 20), 1.5));
  p.setBrush(QColor(230, 190, 110, 200));
  const QPointF sc = toScreen(c);
  drawShape(p, o, sc, ang, scale_);
}

void SceneView::drawLimits(QPainter& p, const std::array<ChainData, 2>& ch, const VecN& q, const StepReport& r) {
  const Scene& s = doc_->scene();
  const TaskSpec* jl = s.findTask(TaskType::JointLimits);
  const double R = 22;
  for (size_t a = 0, i0 = 0; a < s.arms.size() && a < 2; i0 += s.arms[a].model.dof(), ++a) {
    const RobotModel& m = s.arms[a].model;
    for (int j = 0; j < m.dof(); ++j) {
      const int i = static_cast<int>(i0) + j;
      double lo = m.joints[j].lower, hi = m.joints[j].upper;
      double tlo = lo, thi = hi;
      bool listed = false;
      if (jl)
        for (const CriticalJoint& c : jl->joints)
          if (c.arm == static_cast<int>(a) && c.joint == j) {
            lo = c.limit_lower;
            hi = c.limit_upper;
            tlo = c.threshold_lower;
            thi = c.threshold_upper;
            listed = true;
          }
      if (m.joints[j].continuous && !listed) continue;
      if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
      // World angle of joint value v: frame i's x axis turned by sign*v + offset (DH theta).
      const double phi0 = planarAngle(ch[a].frames[j]);
      const double sg = m.dh[j].sign, off = m.dh[j].theta_offset;
      auto wa = [&](double v) { return phi0 + sg * v + off; };
      const QPointF c = toScreen(ch[a].frames[j].translation());
      const QRectF box(c.x() - R, c.y() - R, 2 * R, 2 * R);
      auto arc = [&](double v0, double v1, const QColor& col, double width) {
        double a0 = wa(v0), a1 = wa(v1);
        p.setPen(QPen(col, width, Qt::SolidLine, Qt::FlatCap));
        p.setBrush(Qt::NoBrush);
        // QPainter angles: 1/16 degree, counter-clockwise on screen = counter-clockwise in world.
        p.drawArc(box, static_cast<int>(deg(a0) * 16), static_cast<int>(deg(a1 - a0) * 16));
      };
      const double w = r.w.size() > i ? r.w(i) : 0;
      arc(lo, hi, mix(QColor(120, 170, 120, 160), QColor(230, 30, 30, 230), w), 3);
      // Threshold zones q_T..q_L (5.10): where the activation w_i rises.
      if (listed) {
        arc(lo, tlo, QColor(255, 140, 0, 200), 5);
        arc(thi, hi, QColor(255, 140, 0, 200), 5);
      }
      // Needle at the current q, limit ticks.
      const double aq = wa(q(i));
      p.setPen(QPen(QColor(30, 30, 30), 1.5));
      p.drawLine(c, c + QPointF(std::cos(aq) * (R + 5), -std::sin(aq) * (R + 5)));
      for (double v : {lo, hi}) {
        const double av = wa(v);
        p.drawLine(c + QPointF(std::cos(av) * (R - 4), -std::sin(av) * (R - 4)),
                   c + QPointF(std::cos(av) * (R + 4), -std::sin(av) * (R + 4)));
      }
      if (r.critical[i] || r.raised[i]) {
        p.setPen(QPen(r.raised[i] ? QColor(170, 0, 200) : QColor(220, 30, 30), r.raised[i] ? 3.5 : 2.5));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(c, 8, 8);
        // The rule that raised it (5.14's P_IB / P_IA / identity, or the supervisor's 5.17).
        labels_.add(QString("w=%1%2").arg(w, 0, 'f', 2).arg(r.raised[i] ? tr(" raised: %1").arg(raisedByName(r.raised_by[i])) : QString()),
                    labelFont(8),
                    p.pen().color(), c, QPointF(10, 16));
      }
    }
  }
  // SNS: saturated joints get a square marker (3.21).
  if (ov_.sns) {
    for (size_t a = 0, i0 = 0; a < s.arms.size() && a < 2; i0 += s.arms[a].model.dof(), ++a)
      for (int j = 0; j < s.arms[a].model.dof(); ++j)
        if (r.saturated[i0 + j]) {
          const QPointF c = toScreen(ch[a].frames[j].translation());
          p.setPen(QPen(QColor(0, 120, 220), 2.5));
          p.setBrush(Qt::NoBrush);
          p.drawRect(QRectF(c.x() - 9, c.y() - 9, 18, 18));
        }
  }
}

void SceneView::drawEllipses(QPainter& p, const std::array<ChainData, 2>& ch, const StepReport& r) {
  const Scene& s = doc_->scene();
  const double k = 0.25;  // drawn at 1/4 size: semi-axes are m/s per rad/s
  auto ellipse = [&](const Vec3& c, const Vec3& axes, const Mat3& dirs, const QColor& col, const QString& label) {
    const QPointF sc = toScreen(c);
    const double ang = std::atan2(dirs(1, 0), dirs(0, 0));
    p.save();
    p.translate(sc);
    p.rotate(-deg(ang));
    p.setPen(QPen(col, 1.5));
    p.setBrush(QColor(col.red(), col.green(), col.blue(), 28));
    p.drawEllipse(QPointF(0, 0), k * axes(0) * scale_, std::max(1.0, k * axes(1) * scale_));
    p.restore();
    labels_.add(label, labelFont(8), col.darker(130), sc, QPointF(10, 18));
  };
  for (int a = 0; a < r.arms && a < static_cast<int>(s.arms.size()); ++a)
    ellipse(ch[a].ee.translation(), r.arm[a].ellipse_axes, r.arm[a].ellipse_dirs, kArmColor[a],
            QString("w_%1=%2").arg(QString::fromStdString(s.arms[a].name)).arg(r.arm[a].manipulability, 0, 'f', 3));
  if (s.dualArm()) {
    // J_R is expressed in the master's end-effector frame (4.7): turn its axes into the world.
    const Mat3 dirs = ch[s.master].ee.linear() * r.rel_ellipse_dirs;
    const Vec3 c = 0.5 * (ch[0].ee.translation() + ch[1].ee.translation());
    ellipse(c + Vec3(0, 0, 0), r.rel_ellipse_axes, dirs, QColor(130, 40, 160),
            QString("w_R=%1").arg(r.rel_manipulability, 0, 'f', 3));
  }
}

void SceneView::drawRBars(QPainter& p, const std::array<ChainData, 2>& ch, const StepReport& r) {
  // r_i (6.2) as a small vertical bar beside each joint; full height = 1.
  const Scene& s = doc_->scene();
  const double H = 26;
  for (int a = 0; a < r.arms && a < static_cast<int>(s.arms.size()); ++a)
    for (int j = 0; j < r.arm[a].n && j < r.arm[a].r.size(); ++j) {
      const QPointF c = toScreen(ch[a].frames[j].translation()) + QPointF(-16, 6);
      const double v = std::clamp(r.arm[a].r(j), 0.0, 1.0);
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(0, 0, 0, 30));
      p.drawRect(QRectF(c.x(), c.y(), 5, H));
      p.setBrush(QColor(20, 140, 140));
      p.drawRect(QRectF(c.x(), c.y() + H * (1 - v), 5, H * v));
    }
}

void SceneView::drawHud(QPainter& p, const StepReport* r, const Sample*) {
  // SNS scale factor s as a gauge (3.21): full = 1, the task is not scaled. Placed first:
  // the read-out wraps to stay left of it (a split half is too narrow for its lines).
  if (r && ov_.sns) {
    // The bar grows with the text (16 x 120 px at the normal size).
    const double em = QFontMetricsF(hudFont()).height() / QFontMetricsF(labelFont(9)).height() * font_scale_;
    const double gw = 16 * std::max(1.0, em), gh = 120 * std::max(1.0, 0.6 * em);
    const QRectF g(width() - gw - 18, 14, gw, gh);
    p.setPen(QPen(QColor(60, 60, 60), 1));
    p.setBrush(QColor(255, 255, 255, 200));
    p.drawRect(g);
    const double sv = std::clamp(r->s, 0.0, 1.0);
    p.setBrush(sv < 1 ? QColor(0, 120, 220) : QColor(120, 190, 120));
    p.drawRect(QRectF(g.left(), g.bottom() - g.height() * sv, g.width(), g.height() * sv));
    p.setPen(QColor(30, 30, 30));
    p.setFont(hud_emphasis_ ? hudFont() : labelFont(8));
    const QString st = QString("s=%1").arg(r->s, 0, 'f', 2);
    const QFontMetricsF fm8(p.font());
    // Inside the view at any text size (at presentation size it ran off the right edge).
    const double sx = std::min(g.left() - 12, width() - fm8.horizontalAdvance(st) - 4);
    p.drawText(QPointF(sx, g.bottom() + 4 + fm8.ascent()), st);
    gauge_rect_ = g.united(QRectF(sx, g.bottom(), fm8.horizontalAdvance(st), fm8.height() + 4));
    labels_.block(gauge_rect_);
  }
  p.setFont(hudFont());
  const QFontMetrics fm(p.font());
  const double right = gauge_rect_.isNull() ? width() - 8 : gauge_rect_.left() - 8;
  const QStringList lines = wrapReadout(hudLines(), fm, std::max(40, int(right) - 8 - 16));
  const int lh = fm.height();
  int wmax = 0;
  for (const QString& l : lines) wmax = std::max(wmax, fm.horizontalAdvance(l));
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 255, 210));
  hud_rect_ = QRectF(8, 8, wmax + 16, lh * lines.size() + 10);
  p.drawRoundedRect(hud_rect_, 4, 4);
  labels_.block(hud_rect_);
  p.setPen(QColor(30, 30, 30));
  for (int i = 0; i < lines.size(); ++i) p.drawText(QPointF(16, 8 + 5 + fm.ascent() + i * lh), lines[i]);
}

}  // namespace dal
