#pragma once
// Base of the two scene views: a QWidget whose pixels come from a native OpenGL window of
// its own, embedded with QWidget::createWindowContainer. Why not a QOpenGLWidget: with one
// in it, Qt 6.4 composes the whole top-level window through GL on every frame (Xvfb +
// llvmpipe: 12-20 ms for a bare 1280x800 window, most of a frame's CPU), while a native GL
// child window renders and swaps on its own and leaves the docks to the raster backing store.
//
// The host keeps the widget interface the GUI and the tests use: input on the surface is
// forwarded to the host's event handlers (a click focuses the host, hovering shows its
// tooltip), keyboard focus stays with the host (the surface never takes it, so the window's
// shortcuts keep working), update() schedules a frame of the surface, and grabFramebuffer()
// renders one frame into an offscreen framebuffer.
#include <QImage>
#include <QWidget>
#include <memory>

class QOpenGLContext;
class QWindow;
class QOpenGLPaintDevice;

namespace dal {

/// Multisamples for a GL view's surface (the GlHost default): 4, or none on a software
/// rasterizer (llvmpipe, softpipe), where they quadruple the fill. Asks the GL once.
int viewSamples();

class GlHost : public QWidget {
  Q_OBJECT
 public:
  explicit GlHost(QWidget* parent = nullptr);
  ~GlHost() override;

  /// Schedules a frame of the surface. Hides QWidget::update on purpose: the host's own
  /// pixels lie under the surface, so repainting them would only cost a raster flush.
  void update();
  /// Pointer shape over the view (hides QWidget::setCursor for the same reason).
  void setCursor(const QCursor& c);
  /// Multisamples of the surface (before it is first shown; default viewSamples()).
  void setSamples(int samples);

  /// Renders one frame now into an offscreen framebuffer of the view's size (device pixels,
  /// the surface's multisamples) and returns it, shown or not; a null image when there is
  /// no GL or no framebuffer of that size.
  QImage grabFramebuffer();
  /// True once the view has a GL context and ran initializeGL.
  bool isValid() const;
  void makeCurrent();
  void doneCurrent();
  QOpenGLContext* context() const;
  /// The native GL window: input arrives there first (tests drive it to go the user's way).
  QWindow* surface() const;

 signals:
  /// A frame was handed to the screen (after paintGL, once the buffers are swapped).
  void frameSwapped();

 protected:
  virtual void initializeGL() {}
  virtual void resizeGL(int /*w*/, int /*h*/) {}
  /// Draws a frame into the bound framebuffer; QPainter it through paintDevice().
  virtual void paintGL() = 0;
  /// QPainter target of paintGL: the framebuffer being drawn (screen or grab), logical pixels.
  QPaintDevice* paintDevice();

 private:
  class Surface;
  void paintInto(const QSize& device_px, qreal dpr);

  Surface* surface_;
  std::unique_ptr<QOpenGLPaintDevice> device_;
};

}  // namespace dal
