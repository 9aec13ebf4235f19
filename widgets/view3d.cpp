// The 3D view's state, its camera (projection, the task plane, fit) and what the hand does
// to it (orbit, pan, zoom, target drags); how it is drawn is in view3d_paint.cpp.
#include "widgets/view3d.h"

#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "core/control/path.h"
#include "core/kinematics/chain.h"

namespace dal {

namespace {
constexpr double kFovDeg = 35;
}  // namespace

View3D::View3D(Document* doc, SimRunner* runner, QWidget* parent)
    : GlHost(parent), doc_(doc), runner_(runner) {
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
  setToolTip(tr("3D view. Left drag on the red target: move it on the task plane (grey square). "
                "Left drag elsewhere: orbit. Right or middle drag: pan. Wheel: zoom. F: fit."));
  connect(runner_, &SimRunner::stepped, this, qOverload<>(&View3D::update));
  connect(runner_, &SimRunner::scrubChanged, this, qOverload<>(&View3D::update));
  connect(runner_, &SimRunner::playingChanged, this, qOverload<>(&View3D::update));
  connect(runner_, &SimRunner::finishedChanged, this, qOverload<>(&View3D::update));
  connect(runner_, &SimRunner::comparisonChanged, this, qOverload<>(&View3D::update));
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) fitted_ = false;
    update();
  });
}

View3D::~View3D() {
  if (!gl_ready_) return;
  makeCurrent();
  for (Mesh* m : {&sphere_, &cylinder_, &box_, &lines_}) m->vbo.destroy();
  doneCurrent();
}

void View3D::setReplay(std::shared_ptr<const ReplayState> r) {
  replay_ = std::move(r);
  fitted_ = false;
  update();
}

// ---------------------------------------------------------------- camera

QMatrix4x4 View3D::viewProjection() const {
  const Vec3 eye = centre_ + dist_ * Vec3(std::cos(pitch_) * std::cos(yaw_), std::cos(pitch_) * std::sin(yaw_),
                                          std::sin(pitch_));
  QMatrix4x4 proj, view;
  proj.perspective(kFovDeg, std::max(1, width()) / double(std::max(1, height())), 0.02 * dist_, 30 * dist_);
  view.lookAt(QVector3D(eye.x(), eye.y(), eye.z()), QVector3D(centre_.x(), centre_.y(), centre_.z()),
              QVector3D(0, 0, 1));
  return proj * view;
}

bool View3D::project(const Vec3& p, QPointF& s) const {
  const QVector4D c = viewProjection() * QVector4D(p.x(), p.y(), p.z(), 1);
  if (c.w() <= 1e-9) return false;
  s = QPointF((c.x() / c.w() + 1) * 0.5 * width(), (1 - c.y() / c.w()) * 0.5 * height());
  return true;
}

bool View3D::unprojectOnPlane(const QPointF& s, const Vec3& o, const Vec3& n, Vec3& hit) const {
  bool invertible = false;
  const QMatrix4x4 inv = viewProjection().inverted(&invertible);
  if (!invertible) return false;
  const double x = 2 * s.x() / std::max(1, width()) - 1, y = 1 - 2 * s.y() / std::max(1, height());
  auto at = [&](double z) {
    const QVector4D w = inv * QVector4D(x, y, z, 1);
    return Vec3(w.x() / w.w(), w.y() / w.w(), w.z() / w.w());
  };
  const Vec3 a = at(-1), b = at(1), d = (b - a).normalized();
  const double den = n.dot(d);
  if (std::abs(den) < 1e-6) return false;  // ray along the plane
  const double t = n.dot(o - a) / den;
  if (t < 0) return false;
  hit = a + t * d;
  return true;
}

Vec3 View3D::targetPoint() const {
  const Simulation* sim = runner_->sim();
  if (sim && sim->steps() > 0) return sim->report().p_Ad;
  const int k = doc_->absoluteTask();
  if (k < 0) return Vec3::Zero();
  Vec3 p, v;
  evaluatePath(doc_->scene().tasks[k].path, sim ? sim->tau() : 0.0, p, v);  // the path at its own time
  return p;
}

void View3D::taskPlane(Vec3& origin, Vec3& normal) const {
  origin = targetPoint();
  normal = Vec3::UnitZ();
  const int k = doc_->absoluteTask();
  if (k < 0) return;
  const Path& path = doc_->scene().tasks[k].path;
  if (path.kind == Path::Kind::Circle && path.normal.norm() > 1e-12) normal = path.normal.normalized();
}

void View3D::sceneBounds(double& floor_z, Vec3& centre, double& radius) const {
  std::vector<Vec3> pts;
  ChainData d;
  auto addChain = [&](const RobotModel& m, const Pose& base, const double* q) {
    forwardKinematics(m, base, q, d);
    pts.push_back(base.translation());
    for (int i = 0; i <= d.n; ++i) pts.push_back(d.frames[i].translation());
    pts.push_back(d.ee.translation());
  };
  if (replay_) {
    size_t off = 0;
    for (const RobotModel& m : replay_->models) {
      addChain(m, Pose::Identity(), replay_->traj.points.front().q.data() + off);
      off += m.dof();
    }
    for (const auto& path : replay_->ee_path) pts.insert(pts.end(), path.begin(), path.end());
  } else {
    const Scene& s = doc_->scene();
    const Simulation* sim = runner_->sim();
    int off = 0;
    for (const ArmSpec& a : s.arms) {
      const double* q = sim ? sim->q().data() + off : a.q0.data();
      addChain(a.model, a.base, q);
      off += a.model.dof();
    }
    pts.push_back(targetPoint());
  }
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const Vec3& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (pts.empty()) lo = hi = Vec3::Zero();
  centre = 0.5 * (lo + hi);
  radius = std::max(0.3, 0.5 * (hi - lo).norm());
  floor_z = std::min(0.0, lo.z());
}

void View3D::fitScene() {
  double floor_z;
  sceneBounds(floor_z, centre_, dist_);
  dist_ = 1.15 * dist_ / std::sin(0.5 * kFovDeg * M_PI / 180);
  // Look from the side the arms reach toward, turned a little for depth.
  Vec3 reach = Vec3::UnitX();
  if (!replay_ && !doc_->scene().arms.empty()) {
    const Scene& s = doc_->scene();
    Vec3 bases = Vec3::Zero();
    for (const ArmSpec& a : s.arms) bases += a.base * a.model.mount.translation();
    bases /= double(s.arms.size());
    reach = targetPoint() - bases;
    reach.z() = 0;
  }
  const bool planar = !replay_ && doc_->scene().space() == Space::Planar;
  yaw_ = (reach.norm() > 1e-6 ? std::atan2(reach.y(), reach.x()) : 0.0) + 0.6;
  pitch_ = planar ? 1.0 : 0.35;
  fitted_ = true;
  update();
}

// ---------------------------------------------------------------- mouse

void View3D::mousePressEvent(QMouseEvent* e) {
  last_mouse_ = e->position();
  drag_ = Drag::None;
  if (e->button() == Qt::LeftButton) {
    drag_ = Drag::Orbit;
    const int k = doc_->absoluteTask();
    if (!replay_ && k >= 0) {
      QPointF s;
      const Path& path = doc_->scene().tasks[k].path;
      if (project(targetPoint(), s) && QLineF(s, e->position()).length() < 14) {
        drag_ = Drag::Target;
      } else if (path.kind == Path::Kind::Circle && project(path.center, s) && QLineF(s, e->position()).length() < 10) {
        drag_ = Drag::Centre;
      }
      if (drag_ == Drag::Target || drag_ == Drag::Centre) {
        taskPlane(drag_origin_, drag_normal_);  // fixed for the whole drag
        doc_->beginDrag();
      }
    }
  } else if (e->button() == Qt::RightButton || e->button() == Qt::MiddleButton) {
    drag_ = Drag::Pan;
  }
}

void View3D::mouseMoveEvent(QMouseEvent* e) {
  const QPointF d = e->position() - last_mouse_;
  last_mouse_ = e->position();
  switch (drag_) {
    case Drag::Orbit:
      yaw_ -= 0.01 * d.x();
      pitch_ = std::clamp(pitch_ + 0.01 * d.y(), -1.5, 1.5);
      update();
      break;
    case Drag::Pan: {
      const double k = 2 * dist_ * std::tan(0.5 * kFovDeg * M_PI / 180) / std::max(1, height());
      const Vec3 right(-std::sin(yaw_), std::cos(yaw_), 0);
      const Vec3 fwd = -Vec3(std::cos(pitch_) * std::cos(yaw_), std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_));
      const Vec3 up = right.cross(fwd);
      centre_ += k * (-d.x() * right + d.y() * up);
      update();
      break;
    }
    case Drag::Target:
    case Drag::Centre: {
      Vec3 hit;
      if (!unprojectOnPlane(e->position(), drag_origin_, drag_normal_, hit)) break;
      if (drag_ == Drag::Target) {
        doc_->setTarget(hit);
        // Paused: let the arms follow the hand (a short settle at the fixed dt).
        if (!runner_->playing() && runner_->sim()) runner_->settle(0.05);
      } else {
        doc_->moveWaypoint(doc_->absoluteTask(), 0, hit);
      }
      break;
    }
    case Drag::None:
      break;
  }
}

void View3D::mouseReleaseEvent(QMouseEvent*) {
  if (drag_ == Drag::Target || drag_ == Drag::Centre) doc_->endDrag();
  drag_ = Drag::None;
}

void View3D::wheelEvent(QWheelEvent* e) {
  dist_ = std::clamp(dist_ * std::pow(0.999, e->angleDelta().y()), 0.05, 100.0);
  update();
}

}  // namespace dal
