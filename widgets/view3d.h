#pragma once
// The 3D view of spatial scenes (Baxter, Jaco + LWR4+) and of trajectory replays: shaded
// links and joints drawn with OpenGL, a text read-out painted over them with QPainter.
// Left drag on the red target moves it on the task plane (the path's plane: the circle's
// plane, else the horizontal plane through the target); left drag elsewhere orbits, right
// or middle drag pans, the wheel zooms. Kinematics come from core (forwardKinematics); the
// view only places meshes where core says the frames are.
#include <QElapsedTimer>
#include <QMatrix4x4>
#include <QStringList>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <memory>
#include <vector>

#include "core/model/trajectory.h"
#include "widgets/document.h"
#include "widgets/scene_view.h"
#include "widgets/sim_runner.h"

namespace dal {

/// A trajectory being played back on robot models (models carry their own mounts).
struct ReplayState {
  Trajectory traj;
  std::vector<RobotModel> models;
  std::vector<std::vector<Vec3>> ee_path;  ///< end-effector position per model per point
  int index = 0;                            ///< point shown
};

class View3D : public GlHost, protected QOpenGLFunctions {
  Q_OBJECT
 public:
  View3D(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  ~View3D() override;

  /// Shares the overlay switches of the 2D view (ellipses, limits, SNS, read-out, grid).
  void setOverlays(const Overlays* ov) { ov_ = ov; update(); }
  void setFontScale(double s) { font_scale_ = s; update(); }

  /// Shows a replay instead of the live scene (null: back to the scene).
  void setReplay(std::shared_ptr<const ReplayState> r);
  const ReplayState* replay() const { return replay_.get(); }

  /// Looks at the whole scene (arms, path, target) from the front-left, slightly above.
  void fitScene();
  /// The read-out drawn top left (the same lines as the 2D view's, after the scene title).
  QString readoutText() const;
  /// The labels of the last frame as placed (no two overlap) and the read-out they avoid.
  const LabelLayout& labelLayout() const { return labels_; }
  // Camera (orbit about `centre`): yaw about world z, pitch above the horizon, distance.
  double yaw() const { return yaw_; }
  double pitch() const { return pitch_; }
  double distance() const { return dist_; }
  Vec3 centre() const { return centre_; }

  /// Window coordinates of a world point (logical pixels); false behind the camera.
  bool project(const Vec3& p, QPointF& s) const;
  /// Where the ray under window point `s` meets the plane through `o` with normal `n`.
  bool unprojectOnPlane(const QPointF& s, const Vec3& o, const Vec3& n, Vec3& hit) const;
  /// The live target and the plane it is dragged in.
  Vec3 targetPoint() const;
  void taskPlane(Vec3& origin, Vec3& normal) const;

  const std::vector<double>& frameTimes() const { return frame_ms_; }

 signals:
  void frameDrawn(double ms);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  struct Mesh {
    QOpenGLBuffer vbo{QOpenGLBuffer::VertexBuffer};
    int vertices = 0;
  };
  enum class Drag { None, Target, Centre, Orbit, Pan };

  QMatrix4x4 viewProjection() const;
  void uploadMesh(Mesh& m, const std::vector<float>& xyz_nxyz);
  void drawMesh(Mesh& m, const QMatrix4x4& model, const QColor& c, GLenum mode = GL_TRIANGLES);
  void drawSphere(const Vec3& c, double r, const QColor& col);
  void drawCylinder(const Vec3& a, const Vec3& b, double r, const QColor& col);
  void drawEllipsoid(const Vec3& c, const Vec3& axes, const Mat3& dirs, const QColor& col);
  void drawLines(const std::vector<Vec3>& pts, const QColor& col, GLenum mode);
  /// `d`: the chain's frames from forwardKinematics (the caller keeps them for the object).
  /// `tint`: every part in that colour instead of the model's own (run B in compare mode).
  void drawChain(const RobotModel& m, const Pose& base, const ChainData& d, const QColor& link,
                 const std::vector<QColor>& joint_colours, const QColor* tint = nullptr);
  void drawVisuals(const RobotModel& m, const ChainData& d, const QColor* tint = nullptr);
  /// Compare mode: run B's arms, translucent in kRunBColor, at the instant the timeline shows.
  void drawRunB();
  void drawGrid(double z);
  void drawLive();
  void drawReplay();
  void paintHud(QPainter& p);
  QStringList hudLines() const;
  /// Floor height and a bounding sphere of what is shown.
  void sceneBounds(double& floor_z, Vec3& centre, double& radius) const;

  Document* doc_;
  SimRunner* runner_;
  const Overlays* ov_ = nullptr;
  Overlays default_ov_;
  std::shared_ptr<const ReplayState> replay_;
  double font_scale_ = 1;
  // Camera
  double yaw_ = -0.6, pitch_ = 0.45, dist_ = 3;
  Vec3 centre_ = Vec3::Zero();
  bool fitted_ = false;
  // Interaction
  Drag drag_ = Drag::None;
  QPointF last_mouse_;
  Vec3 drag_origin_ = Vec3::Zero(), drag_normal_ = Vec3::UnitZ();  ///< task plane at the press
  // GL state
  bool gl_ready_ = false;
  QOpenGLShaderProgram prog_;
  Mesh sphere_, cylinder_, box_, lines_;
  QMatrix4x4 vp_;
  QElapsedTimer clock_;
  std::vector<double> frame_ms_;
  LabelLayout labels_;
};

}  // namespace dal
