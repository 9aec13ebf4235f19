#include "widgets/scene_view.h"

#include <QContextMenuEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "core/control/path.h"
#include "widgets/readout.h"

// The scene view's state and what the hand does to it (fit, pan, zoom, drags, the context
// menu, keys); how it is drawn is in scene_view_paint.cpp.

namespace dal {

void reuseLargeAllocations() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the most glibc allows: up to a 4K window's image
  mallopt(M_TRIM_THRESHOLD, 256 << 20);  // and do not hand the freed copies back at once
#endif
}

SceneView::SceneView(Document* doc, SimRunner* runner, QWidget* parent)
    : GlHost(parent), doc_(doc), runner_(runner) {
  setMouseTracking(true);
  setContextMenuPolicy(Qt::PreventContextMenu);  // right drag pans; menu on a right click
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  setToolTip(tr("Left drag: target, obstacles, bases, waypoints. Middle/right drag: pan. Wheel: zoom."));
  connect(runner_, &SimRunner::stepped, this, qOverload<>(&SceneView::update));
  connect(runner_, &SimRunner::scrubChanged, this, qOverload<>(&SceneView::update));
  connect(runner_, &SimRunner::playingChanged, this, qOverload<>(&SceneView::update));
  connect(runner_, &SimRunner::finishedChanged, this, qOverload<>(&SceneView::update));
  connect(runner_, &SimRunner::comparisonChanged, this, qOverload<>(&SceneView::update));
  connect(runner_, &SimRunner::sceneRebuilt, this, [this] {
    ghosts_.clear();
    preview_.reset();
  });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) {
      sel_obstacle_ = -1;
      fitted_ = false;
    }
    update();
  });
}

void SceneView::setShows(Shows s) {
  if (s == shows_) return;
  shows_ = s;
  update();
}

const Simulation* SceneView::shownSim() const {
  return shows_ == Shows::RunB ? runner_->simB() : runner_->sim();
}

const Sample* SceneView::shownScrub() const {
  const int i = runner_->scrubIndex();
  if (shows_ == Shows::RunB) return i >= 0 ? runner_->sampleB(i) : nullptr;
  return scrubbedSample(*runner_);
}

void SceneView::setGhosts(std::vector<VecN> ghosts, std::optional<VecN> preview) {
  ghosts_ = std::move(ghosts);
  preview_ = std::move(preview);
  update();
}

void SceneView::setRegion(const Vec3& c, double pixels_per_metre) {
  if (!std::isfinite(pixels_per_metre) || !c.allFinite()) return;
  centre_ = c;
  scale_ = std::clamp(pixels_per_metre, 2.0, 20000.0);
  fitted_ = true;  // a region given is not fitted over again at the next paint
  update();
}

QPointF SceneView::toScreen(const Vec3& p) const {
  return {width() * 0.5 + (p.x() - centre_.x()) * scale_, height() * 0.5 - (p.y() - centre_.y()) * scale_};
}

Vec3 SceneView::toWorld(const QPointF& s) const {
  return {centre_.x() + (s.x() - width() * 0.5) / scale_, centre_.y() - (s.y() - height() * 0.5) / scale_, 0.0};
}

QFont SceneView::labelFont(double pt) const {
  QFont f = font();
  f.setPointSizeF(pt * font_scale_);
  // A style strategy of its own gives the GL painter font engines nobody else shares: Qt
  // Charts keeps a static text item whose font engine, if it also held GL glyph caches,
  // would be destroyed after the GL context at exit and crash (seen with Qt 6.4).
  f.setStyleStrategy(QFont::PreferAntialias);
  return f;
}

void SceneView::fitScene(bool tight) {
  const Scene& s = doc_->scene();
  if (s.arms.empty() || width() <= 0) return;
  Eigen::AlignedBox2d box;
  for (const ArmSpec& a : s.arms) {
    if (tight) break;
    double reach = 0;
    for (const DHRow& r : a.model.dh) reach += std::hypot(r.a, r.d);
    reach += a.model.tool.translation().norm();
    const Vec3 b = a.base.translation();
    box.extend(Eigen::Vector2d(b.x() - reach, b.y() - 0.25 * reach));
    box.extend(Eigen::Vector2d(b.x() + reach, b.y() + reach));
  }
  for (const Obstacle& o : s.obstacles) box.extend(o.center.head<2>());
  // The arms as they start and the path: an arm that hangs below its base (the planar
  // Baxter box) ran off the bottom of the view with the reach box alone.
  double reach_max = 0;
  for (const ArmSpec& a : s.arms) {
    double reach = a.model.tool.translation().norm();
    for (const DHRow& r : a.model.dh) reach += std::hypot(r.a, r.d);
    reach_max = std::max(reach_max, reach);
  }
  // Room around them for the held object, the ellipses and their labels.
  const Eigen::Vector2d pad = Eigen::Vector2d::Constant(0.2 * reach_max);
  auto extend = [&](const Vec3& p) {
    box.extend(p.head<2>() - pad);
    box.extend(p.head<2>() + pad);
  };
  VecN q0(s.dof());
  for (size_t a = 0, i = 0; a < s.arms.size(); ++a)
    for (double v : s.arms[a].q0) q0(static_cast<int>(i++)) = v;
  std::array<ChainData, 2> ch;
  chainsAt(q0, ch);
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
    for (int j = 0; j <= ch[a].n; ++j) extend(ch[a].frames[j].translation());
    extend(ch[a].ee.translation());
  }
  if (const Simulation* sim = runner_->sim(); tight && sim) {
    chainsAt(sim->q(), ch);
    for (size_t a = 0; a < s.arms.size() && a < 2; ++a)
      for (int j = 0; j <= ch[a].n; ++j) extend(ch[a].frames[j].translation());
  }
  for (const Obstacle& o : s.obstacles) {
    if (!tight) break;
    const double r = o.shape == Shape::Circle ? o.radius : 0.5 * std::hypot(o.width, o.height);
    box.extend(o.center.head<2>() - Eigen::Vector2d::Constant(r));
    box.extend(o.center.head<2>() + Eigen::Vector2d::Constant(r));
  }
  if (const TaskSpec* abs = s.findTask(TaskType::Absolute)) {
    const Path& P = abs->path;
    if (P.kind == Path::Kind::Line) extend(P.from), extend(P.to);
    if (P.kind == Path::Kind::Circle)
      extend(P.center - Vec3(P.radius, P.radius, 0)), extend(P.center + Vec3(P.radius, P.radius, 0));
    for (const Vec3& w : P.points) extend(w);
  }
  // Tight (presentation), fitted below the read-out (as many lines as it has now, wrapped
  // to the view's width, three at least) and left of the s gauge, so that at large text
  // neither covers an arm or the path; the reach box leaves room for them otherwise.
  const QFontMetrics hud(hudFont());
  const double right = tight && ov_.sns ? hud.height() * 1.6 + 24 : 0;
  const int lines = std::max<int>(3, wrapReadout(hudLines(), hud, std::max(40, int(width() - right) - 24)).size());
  const double top = tight && ov_.hud ? lines * hud.height() + 18 : 0;
  const double w = std::max(50.0, width() - right), h = std::max(50.0, height() - top);
  const Eigen::Vector2d c = box.center(), d = box.sizes();
  scale_ = std::min(w / std::max(0.1, d.x() * 1.1), h / std::max(0.1, d.y() * 1.1));
  // The box's centre at the centre of that free area.
  centre_ = Vec3(c.x() + (0.5 * width() - 0.5 * w) / scale_, c.y() + 0.5 * top / scale_, 0);
  fitted_ = true;
  update();
  emit regionChanged();
}

void SceneView::chainsAt(const VecN& q, std::array<ChainData, 2>& ch, const Scene* scene) const {
  const Scene& s = scene ? *scene : doc_->scene();
  int off = 0;
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
    forwardKinematics(s.arms[a].model, s.arms[a].base, q.data() + off, ch[a]);
    off += s.arms[a].model.dof();
  }
}

Vec3 SceneView::targetPoint() const {
  const Scene& s = doc_->scene();
  const int k = doc_->absoluteTask();
  if (k < 0) return Vec3::Zero();
  const Simulation* sim = runner_->sim();
  Vec3 p, v;
  // The path at its own time: the recorded sample's while scrubbing (a clip of the run
  // showed the target standing at the live time while the arms moved).
  const Sample* scrub = shownScrub();
  evaluatePath(s.tasks[k].path, scrub ? scrub->tau : sim ? sim->tau() : 0.0, p, v);
  return p;
}

SceneView::Hit SceneView::hitTest(const QPointF& sp) const {
  const Scene& s = doc_->scene();
  const Simulation* sim = runner_->sim();
  auto near = [&](const Vec3& w, double px) { return QLineF(toScreen(w), sp).length() <= px; };
  const int k = doc_->absoluteTask();
  if (k >= 0) {
    const Vec3 t = (sim && sim->steps() > 0) ? sim->report().p_Ad : targetPoint();
    if (near(t, 12)) return {Item::Target, k, -1};
    const Path& path = s.tasks[k].path;
    if (path.kind == Path::Kind::Waypoints)
      for (size_t i = 0; i < path.points.size(); ++i)
        if (near(path.points[i], 9)) return {Item::Waypoint, k, static_cast<int>(i)};
    if (path.kind == Path::Kind::Line && (path.to - path.from).norm() > 1e-12) {
      if (near(path.from, 9)) return {Item::Waypoint, k, 0};
      if (near(path.to, 9)) return {Item::Waypoint, k, 1};
    }
    if (path.kind == Path::Kind::Circle && near(path.center, 9)) return {Item::Waypoint, k, 0};
  }
  for (size_t a = 0; a < s.arms.size(); ++a)
    if (near(s.arms[a].base.translation(), 14)) return {Item::Base, static_cast<int>(a), -1};
  const Vec3 w = toWorld(sp);
  for (int i = static_cast<int>(s.obstacles.size()) - 1; i >= 0; --i) {
    const Obstacle& o = s.obstacles[i];
    const Vec3 c = (sim && i < sim->world().obstacleCount()) ? sim->world().obstacleCenter(i) : o.center;
    const double r = o.shape == Shape::Circle ? o.radius : 0.5 * std::hypot(o.width, o.height);
    if ((w - c).head<2>().norm() <= r + 6 / scale_) return {Item::Obstacle, i, -1};
  }
  return {};
}

void SceneView::mousePressEvent(QMouseEvent* e) {
  last_mouse_ = e->position();
  if (e->button() == Qt::MiddleButton || (e->button() == Qt::RightButton && (e->modifiers() & Qt::ShiftModifier))) {
    panning_ = true;
    return;
  }
  if (e->button() == Qt::RightButton) {
    // Right drag pans; a right click without motion opens the context menu on release.
    panning_ = true;
    right_press_ = e->position();
    return;
  }
  if (e->button() != Qt::LeftButton) return;
  drag_ = hitTest(e->position());
  const Scene& s = doc_->scene();
  const Vec3 w = toWorld(e->position());
  grab_offset_.setZero();
  if (drag_.item == Item::Obstacle) {
    sel_obstacle_ = drag_.index;
    grab_offset_ = s.obstacles[drag_.index].center - w;
  } else if (drag_.item == Item::Base) {
    grab_offset_ = s.arms[drag_.index].base.translation() - w;
  } else {
    sel_obstacle_ = -1;
  }
  if (drag_.item != Item::None) doc_->beginDrag();
  update();
}

void SceneView::mouseMoveEvent(QMouseEvent* e) {
  const QPointF d = e->position() - last_mouse_;
  last_mouse_ = e->position();
  if (panning_) {
    keep_fitted_ = false;
    centre_ -= Vec3(d.x() / scale_, -d.y() / scale_, 0);
    update();
    emit regionChanged();
    return;
  }
  const Vec3 w = toWorld(e->position());
  Vec3 pz = w;
  switch (drag_.item) {
    case Item::None: {
      const Hit h = hitTest(e->position());
      setCursor(h.item == Item::None ? Qt::ArrowCursor : Qt::OpenHandCursor);
      emit status(QString("x = %1 m, y = %2 m").arg(w.x(), 0, 'f', 3).arg(w.y(), 0, 'f', 3));
      return;
    }
    case Item::Target:
      doc_->setTarget(pz);
      // Paused: let the arms follow the hand (a short settle at the fixed dt).
      if (!runner_->playing() && runner_->sim()) runner_->settle(0.05);
      break;
    case Item::Obstacle:
      doc_->moveObstacle(drag_.index, w + grab_offset_);
      break;
    case Item::Base:
      doc_->moveBase(drag_.index, w + grab_offset_);
      break;
    case Item::Waypoint:
      doc_->moveWaypoint(drag_.index, drag_.sub, w);
      break;
  }
  update();
}

void SceneView::mouseReleaseEvent(QMouseEvent* e) {
  if (panning_ && (e->button() == Qt::MiddleButton || e->button() == Qt::RightButton)) panning_ = false;
  if (e->button() == Qt::RightButton && QLineF(right_press_, e->position()).length() < 4)
    showContextMenu(e->position().toPoint(), e->globalPosition().toPoint());
  if (e->button() == Qt::LeftButton && drag_.item != Item::None) {
    doc_->endDrag();
    drag_ = {};
  }
}

void SceneView::setKeepFitted(bool on) {
  keep_fitted_ = on;
  if (on) fitScene(true);
}

void SceneView::resizeGL(int, int) {
  if (keep_fitted_) fitScene(true);
}

void SceneView::wheelEvent(QWheelEvent* e) {
  keep_fitted_ = false;  // the hand's zoom wins
  // Zoom about the cursor: the world point under it stays put.
  const Vec3 before = toWorld(e->position());
  const double f = std::pow(1.0015, e->angleDelta().y());
  scale_ = std::clamp(scale_ * f, 2.0, 20000.0);
  const Vec3 after = toWorld(e->position());
  centre_ += before - after;
  update();
  emit regionChanged();
}

void SceneView::addObstacleAt(const Vec3& p) {
  Obstacle o;
  o.name = "obstacle " + std::to_string(doc_->scene().obstacles.size() + 1);
  o.shape = Shape::Circle;
  o.center = p;
  o.radius = 0.08;
  doc_->addObstacle(o);
}

void SceneView::deleteSelected() {
  if (sel_obstacle_ < 0) return;
  doc_->removeObstacle(sel_obstacle_);
  sel_obstacle_ = -1;
}

void SceneView::contextMenuEvent(QContextMenuEvent* e) {
  if (e->reason() != QContextMenuEvent::Mouse) showContextMenu(e->pos(), e->globalPos());
}

void SceneView::showContextMenu(const QPoint& pos, const QPoint& global) {
  const Hit h = hitTest(pos);
  const Vec3 w = toWorld(pos);
  QMenu menu(this);
  if (h.item == Item::Obstacle) {
    sel_obstacle_ = h.index;
    menu.addAction(tr("Delete obstacle"), this, [this] { deleteSelected(); });
  }
  menu.addAction(tr("Add obstacle here"), this, [this, w] { addObstacleAt(w); });
  if (doc_->absoluteTask() >= 0)
    menu.addAction(tr("Put target here"), this, [this, w] { doc_->setTarget(w); });
  menu.addSeparator();
  menu.addAction(tr("Fit view"), this, [this] { fitScene(); });
  menu.exec(global);
}

void SceneView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) {
    deleteSelected();
    return;
  }
  GlHost::keyPressEvent(e);
}

}  // namespace dal
