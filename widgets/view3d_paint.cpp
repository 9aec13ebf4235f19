// How the 3D view draws a frame: GL set-up, meshes and primitives, the arms (live, run B,
// replay), path, target, ellipsoids and the read-out; its state and camera are in view3d.cpp.
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "core/control/path.h"
#include "core/kinematics/chain.h"
#include "widgets/readout.h"
#include "widgets/view3d.h"

namespace dal {

namespace {

const QColor kBg(246, 246, 243);
const QColor kArm[2] = {QColor(55, 100, 175), QColor(200, 105, 45)};
const QColor kJoint(70, 70, 76), kLimit(215, 40, 30), kCritical(230, 180, 20), kRaised(170, 40, 170);
const QColor kTarget(205, 30, 60), kPath(110, 110, 110), kObject(140, 120, 90);

// GLSL 1.10 (compatibility contexts, as Mesa's llvmpipe gives under Xvfb). Normals are in
// world space, so the key light stays put while the camera orbits.
const char* kVertex = R"(
attribute vec3 a_pos;
attribute vec3 a_nrm;
uniform mat4 u_mvp;
uniform mat3 u_nrm;
varying vec3 v_n;
void main() {
  v_n = u_nrm * a_nrm;
  gl_Position = u_mvp * vec4(a_pos, 1.0);
})";
const char* kFragment = R"(
uniform vec4 u_col;
uniform float u_lit;
varying vec3 v_n;
void main() {
  vec3 n = normalize(v_n);
  float key = abs(dot(n, normalize(vec3(0.35, 0.25, 0.9))));
  float fill = abs(dot(n, normalize(vec3(-0.6, -0.5, 0.2))));
  float k = mix(1.0, 0.32 + 0.55 * key + 0.2 * fill, u_lit);
  gl_FragColor = vec4(min(u_col.rgb * k, vec3(1.0)), u_col.a);
})";

QColor mix(const QColor& a, const QColor& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return QColor::fromRgbF(a.redF() + (b.redF() - a.redF()) * t, a.greenF() + (b.greenF() - a.greenF()) * t,
                          a.blueF() + (b.blueF() - a.blueF()) * t, a.alphaF() + (b.alphaF() - a.alphaF()) * t);
}

QMatrix4x4 toQt(const Eigen::Matrix4d& m) {
  float v[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v[4 * r + c] = static_cast<float>(m(r, c));
  return QMatrix4x4(v);  // row-major
}

void push(std::vector<float>& v, const Vec3& p, const Vec3& n) {
  for (int i = 0; i < 3; ++i) v.push_back(static_cast<float>(p(i)));
  for (int i = 0; i < 3; ++i) v.push_back(static_cast<float>(n(i)));
}

// Unit sphere (radius 1) and unit cylinder (radius 1, z from 0 to 1), as triangles.
std::vector<float> sphereMesh(int stacks = 12, int slices = 20) {
  std::vector<float> v;
  auto at = [&](int i, int j) {
    const double th = M_PI * i / stacks, ph = 2 * M_PI * j / slices;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const Vec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      for (const Vec3& p : {a, b, c, a, c, d}) push(v, p, p);
    }
  return v;
}

std::vector<float> cylinderMesh(int slices = 20) {
  std::vector<float> v;
  for (int j = 0; j < slices; ++j) {
    const double a0 = 2 * M_PI * j / slices, a1 = 2 * M_PI * (j + 1) / slices;
    const Vec3 r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0), z(0, 0, 1);
    for (const Vec3& p : {r0, r1, Vec3(r1 + z), r0, Vec3(r1 + z), Vec3(r0 + z)}) push(v, p, Vec3(p.x(), p.y(), 0));
    for (const Vec3& p : {Vec3::Zero().eval(), r1, r0}) push(v, p, -z);
    for (const Vec3& p : {z, Vec3(r0 + z), Vec3(r1 + z)}) push(v, p, z);
  }
  return v;
}

/// Unit cube centred at the origin (URDF box visuals), two triangles per face.
std::vector<float> boxMesh() {
  std::vector<float> v;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      const Vec3 n = side * Vec3::Unit(axis), u = Vec3::Unit((axis + 1) % 3), w = Vec3::Unit((axis + 2) % 3);
      const Vec3 c = 0.5 * n;
      const Vec3 p00 = c - 0.5 * u - 0.5 * w, p10 = c + 0.5 * u - 0.5 * w, p11 = c + 0.5 * u + 0.5 * w,
                 p01 = c - 0.5 * u + 0.5 * w;
      for (const Vec3& p : {p00, p10, p11, p00, p11, p01}) push(v, p, n);
    }
  return v;
}

/// Text rasterised on the CPU and drawn as an image: text painted straight onto a GL
/// surface gives its font engine a GL glyph cache, which Qt 6.4 then destroys after the GL
/// context at exit (a crash seen with Qt Charts' cached text items), and a window grab
/// lost such text.
void drawLabel(QPainter& p, const QFont& f, const QPointF& baseline, const QString& text, const QColor& c) {
  const QFontMetrics fm(f);
  const qreal dpr = p.device()->devicePixelRatioF();
  const QSize sz(fm.horizontalAdvance(text) + 4, fm.height() + 2);
  QImage img(sz * dpr, QImage::Format_ARGB32_Premultiplied);
  img.setDevicePixelRatio(dpr);
  img.fill(Qt::transparent);
  QPainter ip(&img);
  ip.setFont(f);
  ip.setPen(QColor(255, 255, 255, 210));  // a light halo keeps it readable over the arms
  ip.drawText(QPointF(2, 1 + fm.ascent() + 1), text);
  ip.setPen(c);
  ip.drawText(QPointF(1, 1 + fm.ascent()), text);
  ip.end();
  p.drawImage(baseline - QPointF(1, 1 + fm.ascent()), img);
}

}  // namespace

// ---------------------------------------------------------------- GL

void View3D::initializeGL() {
  initializeOpenGLFunctions();
  if (!prog_.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertex) ||
      !prog_.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragment) || !prog_.link()) {
    qWarning("View3D: shader build failed: %s", qPrintable(prog_.log()));
    return;
  }
  uploadMesh(sphere_, sphereMesh());
  uploadMesh(cylinder_, cylinderMesh());
  uploadMesh(box_, boxMesh());
  lines_.vbo.create();
  lines_.vbo.setUsagePattern(QOpenGLBuffer::StreamDraw);
  gl_ready_ = true;
}

void View3D::resizeGL(int, int) {}

void View3D::uploadMesh(Mesh& m, const std::vector<float>& v) {
  m.vbo.create();
  m.vbo.bind();
  m.vbo.allocate(v.data(), static_cast<int>(v.size() * sizeof(float)));
  m.vbo.release();
  m.vertices = static_cast<int>(v.size() / 6);
}

void View3D::drawMesh(Mesh& m, const QMatrix4x4& model, const QColor& c, GLenum mode) {
  m.vbo.bind();
  prog_.setUniformValue("u_mvp", vp_ * model);
  prog_.setUniformValue("u_nrm", model.normalMatrix());
  prog_.setUniformValue("u_col", c);
  prog_.setUniformValue("u_lit", mode == GL_TRIANGLES && &m != &lines_ ? 1.0f : 0.0f);
  prog_.enableAttributeArray("a_pos");
  prog_.enableAttributeArray("a_nrm");
  prog_.setAttributeBuffer("a_pos", GL_FLOAT, 0, 3, 6 * sizeof(float));
  prog_.setAttributeBuffer("a_nrm", GL_FLOAT, 3 * sizeof(float), 3, 6 * sizeof(float));
  glDrawArrays(mode, 0, m.vertices);
  m.vbo.release();
}

void View3D::drawSphere(const Vec3& c, double r, const QColor& col) {
  QMatrix4x4 m;
  m.translate(c.x(), c.y(), c.z());
  m.scale(r);
  drawMesh(sphere_, m, col);
}

void View3D::drawCylinder(const Vec3& a, const Vec3& b, double r, const QColor& col) {
  const Vec3 d = b - a;
  const double L = d.norm();
  if (L < 1e-9) return;
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix() *
                            Vec3(r, r, L).asDiagonal();
  M.topRightCorner<3, 1>() = a;
  drawMesh(cylinder_, toQt(M), col);
}

void View3D::drawEllipsoid(const Vec3& c, const Vec3& axes, const Mat3& dirs, const QColor& col) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = dirs * axes.cwiseMax(1e-4).asDiagonal();
  M.topRightCorner<3, 1>() = c;
  drawMesh(sphere_, toQt(M), col);
}

void View3D::drawLines(const std::vector<Vec3>& pts, const QColor& col, GLenum mode) {
  if (pts.size() < 2) return;
  std::vector<float> v;
  v.reserve(pts.size() * 6);
  for (const Vec3& p : pts) push(v, p, Vec3::UnitZ());
  lines_.vbo.bind();
  lines_.vbo.allocate(v.data(), static_cast<int>(v.size() * sizeof(float)));
  lines_.vbo.release();
  lines_.vertices = static_cast<int>(pts.size());
  drawMesh(lines_, QMatrix4x4(), col, mode);
}

void View3D::drawGrid(double z) {
  // 10 cm lines over a 4 m square about the view centre, metre lines darker.
  std::vector<Vec3> minor, major;
  const double cx = std::round(centre_.x()), cy = std::round(centre_.y());
  for (int i = -20; i <= 20; ++i) {
    auto& v = (i % 10 == 0) ? major : minor;
    v.push_back({cx + 0.1 * i, cy - 2, z});
    v.push_back({cx + 0.1 * i, cy + 2, z});
    v.push_back({cx - 2, cy + 0.1 * i, z});
    v.push_back({cx + 2, cy + 0.1 * i, z});
  }
  drawLines(minor, QColor(222, 222, 216), GL_LINES);
  drawLines(major, QColor(185, 185, 178), GL_LINES);
  // World axes at the origin: x red, y green, z blue, 0.2 m.
  drawLines({Vec3(0, 0, z), Vec3(0.2, 0, z)}, QColor(200, 40, 40), GL_LINES);
  drawLines({Vec3(0, 0, z), Vec3(0, 0.2, z)}, QColor(40, 150, 40), GL_LINES);
  drawLines({Vec3(0, 0, z), Vec3(0, 0, z + 0.2)}, QColor(40, 70, 200), GL_LINES);
}

// An imported robot's URDF shapes, each on its chain frame (meshes come as bounding cylinders).
void View3D::drawVisuals(const RobotModel& m, const ChainData& d, const QColor* tint) {
  for (const Visual& v : m.visuals) {
    if (v.body > d.n) continue;
    const Pose W = d.frames[v.body] * v.pose;
    const QColor c = tint ? *tint : QColor::fromRgbF(v.rgb.x(), v.rgb.y(), v.rgb.z());
    switch (v.kind) {
      case Visual::Kind::Sphere:
        drawSphere(W.translation(), v.size.x(), c);
        break;
      case Visual::Kind::Cylinder: {
        const Vec3 h = 0.5 * v.size.z() * W.linear().col(2);
        drawCylinder(W.translation() - h, W.translation() + h, v.size.x(), c);
        break;
      }
      case Visual::Kind::Box: {
        Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
        M.topLeftCorner<3, 3>() = W.linear() * v.size.asDiagonal();
        M.topRightCorner<3, 1>() = W.translation();
        drawMesh(box_, toQt(M), c);
        break;
      }
    }
  }
}

void View3D::drawChain(const RobotModel& m, const Pose& base, const ChainData& d, const QColor& link,
                       const std::vector<QColor>& joint_colours, const QColor* tint) {
  double reach = 0;
  for (int i = 0; i < m.dof(); ++i) reach += m.linkOffset(i).lpNorm<1>();
  const double r = std::clamp(0.035 * reach, 0.012, 0.045);
  if (m.visuals.empty()) {
    drawCylinder(base.translation(), d.frames[0].translation(), 1.2 * r, link.darker(140));  // mount
    for (int i = 0; i < d.n; ++i) drawCylinder(d.frames[i].translation(), d.frames[i + 1].translation(), r, link);
    drawCylinder(d.frames[d.n].translation(), d.ee.translation(), 0.7 * r, link.darker(120));
  }
  drawVisuals(m, d, tint);
  // Joint i turns about frames[i].z: a short drum along that axis.
  for (int i = 0; i < d.n; ++i) {
    const Vec3 o = d.frames[i].translation(), z = d.frames[i].linear().col(2);
    drawCylinder(o - 1.6 * r * z, o + 1.6 * r * z, 1.45 * r,
                 tint ? *tint : i < static_cast<int>(joint_colours.size()) ? joint_colours[i] : kJoint);
  }
  drawSphere(d.ee.translation(), 1.1 * r, tint ? *tint : link.darker(160));
}

void View3D::drawRunB() {
  const Simulation* b = runner_->simB();
  if (!b) return;
  // B's sample at the time under the cursor, else its live state (as the 2D view draws it).
  const Sample* xb = runner_->scrubIndex() >= 0 ? runner_->sampleB(runner_->scrubIndex()) : nullptr;
  const VecN& q = xb ? xb->q : b->q();
  const Scene& s = b->scene();
  std::array<ChainData, 2> ch;
  int off = 0;
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
    const RobotModel& m = s.arms[a].model;
    if (off + m.dof() > q.size()) return;
    forwardKinematics(m, s.arms[a].base, q.data() + off, ch[a]);
    drawChain(m, s.arms[a].base, ch[a], kRunBColor, {}, &kRunBColor);
    off += m.dof();
  }
  if (s.dualArm()) drawCylinder(ch[0].ee.translation(), ch[1].ee.translation(), 0.012, kRunBColor);
}

void View3D::paintGL() {
  clock_.start();
  if (!fitted_) fitScene();
  // Raw GL inside begin/endNativePainting, so QPainter's GL engine restores its own state
  // before the read-out is painted over the shaded scene.
  QPainter p(paintDevice());
  p.beginNativePainting();
  glClearColor(kBg.redF(), kBg.greenF(), kBg.blueF(), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (gl_ready_) {
    vp_ = viewProjection();
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    prog_.bind();
    if (replay_)
      drawReplay();
    else
      drawLive();
    prog_.disableAttributeArray("a_pos");
    prog_.disableAttributeArray("a_nrm");
    prog_.release();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }
  p.endNativePainting();
  p.setRenderHint(QPainter::Antialiasing);
  paintHud(p);
  p.end();
  const double ms = clock_.nsecsElapsed() * 1e-6;
  frame_ms_.push_back(ms);
  if (frame_ms_.size() > 100000) frame_ms_.erase(frame_ms_.begin(), frame_ms_.begin() + 50000);
  emit frameDrawn(ms);
}

void View3D::drawLive() {
  const Scene& s = doc_->scene();
  const Simulation* sim = runner_->sim();
  const Overlays& ov = ov_ ? *ov_ : default_ov_;
  double floor_z;
  Vec3 c;
  double rad;
  sceneBounds(floor_z, c, rad);
  if (ov.grid) drawGrid(floor_z);
  if (!sim || s.arms.empty()) return;
  const int scrub_i = runner_->scrubIndex();
  const Sample* scrub = scrub_i >= 0 && scrub_i < static_cast<int>(sim->samples().size()) ? &sim->samples()[scrub_i] : nullptr;
  const StepReport* r = (!scrub && sim->steps() > 0) ? &sim->report() : nullptr;
  const VecN q = scrub ? scrub->q : sim->q();

  // Joint colours: activation w_i (5.11) shades toward red, critical yellow, raised by the
  // supervisor purple, saturated by SNS red (what the 2D view shows with arcs and rings).
  int off = 0;
  std::array<ChainData, 2> ch;
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
    const RobotModel& m = s.arms[a].model;
    std::vector<QColor> jc(m.dof(), kJoint);
    for (int j = 0; j < m.dof(); ++j) {
      const int k = off + j;
      const double w = scrub ? (k < scrub->w.size() ? scrub->w(k) : 0) : (r && k < r->w.size() ? r->w(k) : 0);
      const bool raised = scrub ? scrub->raised[k] : (r && r->raised[k]);
      const bool sat = scrub ? scrub->saturated[k] : (r && r->saturated[k]);
      const bool critical = r && r->critical[k];
      if (ov.limits) {
        if (critical) jc[j] = mix(kCritical, kLimit, w);
        if (raised) jc[j] = kRaised;
      }
      if (ov.sns && sat) jc[j] = kLimit;
    }
    forwardKinematics(m, s.arms[a].base, q.data() + off, ch[a]);
    drawChain(m, s.arms[a].base, ch[a], kArm[a], jc);
    off += m.dof();
  }
  if (s.dualArm()) drawCylinder(ch[0].ee.translation(), ch[1].ee.translation(), 0.012, kObject);  // the grasp

  // Obstacles (planar scenes seen in 3D): upright discs at their height.
  for (const Obstacle& o : s.obstacles) {
    if (o.shape == Shape::Circle)
      drawCylinder(o.center, o.center + Vec3(0, 0, 0.05), o.radius, QColor(110, 110, 116));
    else
      drawCylinder(o.center, o.center + Vec3(0, 0, 0.05), 0.5 * std::hypot(o.width, o.height), QColor(110, 110, 116));
  }

  // Path, target, master trail.
  const int k = doc_->absoluteTask();
  if (k >= 0) {
    const Path& path = s.tasks[k].path;
    std::vector<Vec3> line;
    Vec3 p, v;
    if (path.kind == Path::Kind::Circle) {
      for (int i = 0; i <= 96; ++i) {
        evaluatePath(path, path.start_time + path.period * i / 96.0, p, v);
        line.push_back(p);
      }
      drawSphere(path.center, 0.01, kPath);
    } else if (path.kind == Path::Kind::Line) {
      line = {path.from, path.to};
    } else if (path.kind == Path::Kind::Waypoints) {
      line = path.points;
    }
    drawLines(line, kPath, GL_LINE_STRIP);
    std::vector<Vec3> trail;
    const auto& S = sim->samples();
    const size_t n = S.size(), stride = std::max<size_t>(1, n / 400);
    for (size_t i = 0; i < n; i += stride) trail.push_back(S[i].T_Ae.translation());  // recorded with the sample
    drawLines(trail, kArm[s.master].lighter(130), GL_LINE_STRIP);
    drawSphere(r ? r->p_Ad : targetPoint(), 0.018, kTarget);
  }

  // Translucent layers last: manipulability ellipsoids (3.18, 4.7) and the task plane.
  glEnable(GL_BLEND);
  // Colour blends; the framebuffer's alpha stays 1, or a grab (an RGBA framebuffer) would
  // come out see-through where the translucent layers are.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDepthMask(GL_FALSE);
  drawRunB();  // behind A where A is nearer (A's depth is written), over it where B is
  if (r && ov.ellipses) {
    const double kScale = 0.25;  // as the 2D view: semi-axes in m/s per rad/s, drawn at 1/4
    for (int a = 0; a < r->arms && a < static_cast<int>(s.arms.size()); ++a)
      drawEllipsoid(ch[a].ee.translation(), kScale * r->arm[a].ellipse_axes, r->arm[a].ellipse_dirs,
                    QColor(kArm[a].red(), kArm[a].green(), kArm[a].blue(), 60));
    if (s.dualArm())
      drawEllipsoid(0.5 * (ch[0].ee.translation() + ch[1].ee.translation()), kScale * r->rel_ellipse_axes,
                    ch[s.master].ee.linear() * r->rel_ellipse_dirs, QColor(130, 40, 160, 50));
  }
  if (k >= 0) {
    Vec3 o, n;
    taskPlane(o, n);
    const Path& path = s.tasks[k].path;
    if (path.kind == Path::Kind::Circle) o = path.center;
    const double half = path.kind == Path::Kind::Circle ? 2.2 * path.radius + 0.05 : 0.15;
    const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
    drawLines({o + half * (u + w), o + half * (w - u), o - half * (u + w), o + half * (u - w)},
              QColor(120, 120, 130, 45), GL_TRIANGLE_FAN);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void View3D::drawReplay() {
  const ReplayState& rs = *replay_;
  double floor_z;
  Vec3 c;
  double rad;
  sceneBounds(floor_z, c, rad);
  if (!ov_ || ov_->grid) drawGrid(floor_z);
  const TrajectoryPoint& pt = rs.traj.points[std::clamp<size_t>(rs.index, 0, rs.traj.points.size() - 1)];
  size_t off = 0;
  std::vector<Vec3> ee;
  for (size_t a = 0; a < rs.models.size(); ++a) {
    const RobotModel& m = rs.models[a];
    if (a < rs.ee_path.size() && rs.index < static_cast<int>(rs.ee_path[a].size())) ee.push_back(rs.ee_path[a][rs.index]);
    // Joints at their position limit are shown red.
    std::vector<QColor> jc(m.dof(), kJoint);
    for (int j = 0; j < m.dof(); ++j) {
      const JointSpec& js = m.joints[j];
      const double v = pt.q[off + j];
      if (!js.continuous && (v <= js.lower + 1e-9 || v >= js.upper - 1e-9)) jc[j] = kLimit;
    }
    ChainData d;
    forwardKinematics(m, Pose::Identity(), pt.q.data() + off, d);
    drawChain(m, Pose::Identity(), d, kArm[a % 2], jc);
    off += m.dof();
    if (a < rs.ee_path.size()) drawLines(rs.ee_path[a], kArm[a % 2].lighter(130), GL_LINE_STRIP);
  }
  if (ee.size() == 2) drawCylinder(ee[0], ee[1], 0.012, kObject);  // the grasp, as in the live view
}

QStringList View3D::hudLines() const {
  const Overlays& ov = ov_ ? *ov_ : default_ov_;
  QStringList lines;
  if (!gl_ready_) lines << tr("OpenGL shaders are unavailable: the 3D view cannot draw.");
  if (replay_) {
    const ReplayState& rs = *replay_;
    const int i = std::clamp<int>(rs.index, 0, static_cast<int>(rs.traj.points.size()) - 1);
    lines << tr("Replay of %1 on %2").arg(QString::fromStdString(rs.traj.scene.empty() ? "a trajectory" : rs.traj.scene),
                                          QString::fromStdString(rs.traj.robot))
          << tr("point %1 / %2   t = %3 s").arg(i + 1).arg(rs.traj.points.size()).arg(rs.traj.points[i].t, 0, 'f', 2);
  } else if (const Simulation* sim = runner_->sim(); sim && ov.hud) {
    const Scene& s = doc_->scene();
    lines << QString::fromStdString(s.title.empty() ? s.name : s.title);
    lines << readoutLines(s, *runner_);  // the same lines as the 2D view, following the timeline
    if (runner_->simB()) lines << tr("translucent violet arms = %1").arg(runner_->labelB());
  }
  return lines;
}

QString View3D::readoutText() const { return hudLines().join('\n'); }

void View3D::paintHud(QPainter& p) {
  QFont f = font();
  f.setPointSizeF(9 * font_scale_);
  p.setFont(f);
  const QFontMetrics fm(f);
  const QStringList lines = hudLines();
  labels_.reset(rect());
  // The read-out and the help line stay where they are; the scene labels go around them.
  int y = 8 + fm.ascent();
  for (const QString& l : lines) {
    drawLabel(p, f, QPointF(10, y), l, QColor(30, 30, 35));
    labels_.block(QRectF(9, y - fm.ascent() - 1, fm.horizontalAdvance(l) + 4, fm.height() + 2));
    y += fm.height();
  }
  const QString help = tr("drag target: task plane   drag: orbit   right drag: pan   wheel: zoom");
  drawLabel(p, f, QPointF(10, height() - 8), help, QColor(90, 90, 95));
  labels_.block(QRectF(9, height() - 8 - fm.ascent() - 1, fm.horizontalAdvance(help) + 4, fm.height() + 2));
  const Scene& s = doc_->scene();
  if (!replay_ && runner_->sim()) {
    // Arm names at the bases, as the 2D view writes them.
    for (size_t a = 0; a < s.arms.size() && a < 2; ++a) {
      QPointF b;
      if (project(s.arms[a].base.translation(), b))
        labels_.add(QString::fromStdString(s.arms[a].name) +
                        (static_cast<int>(a) == s.master && s.dualArm() ? tr(" (master)") : QString()),
                    f, QColor(40, 40, 45), b, QPointF(-20, 24));
    }
  }
  if (!replay_ && doc_->absoluteTask() >= 0) {
    QPointF t;
    if (project(targetPoint(), t)) labels_.add(tr("target"), f, kTarget, t, QPointF(10, -8));
  }
  labels_.draw(p, [](QPainter& q, const LabelLayout::Label& l) {
    // A light box under the text: the halo alone was lost over the dark Baxter and Jaco links.
    q.setPen(Qt::NoPen);
    q.setBrush(QColor(255, 255, 255, 190));
    q.drawRoundedRect(l.rect, 2, 2);
    drawLabel(q, l.font, l.baseline, l.text, l.color);
  });
}

}  // namespace dal
