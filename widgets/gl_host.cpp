#include "widgets/gl_host.h"

#include <QCoreApplication>
#include <QHelpEvent>
#include <QMouseEvent>
#include <QOpenGLFramebufferObject>
#include <QOpenGLPaintDevice>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QStyle>
#include <QTimer>
#include <QToolTip>
#include <QWindow>
#include <QVBoxLayout>
#include <algorithm>

namespace dal {

// A native GL window with its own context. Not QOpenGLWindow: that creates its context on the
// first exposure only, and the window grab must also work for a view that has not been on
// screen yet (a view switched to and grabbed at once, a hidden view), which an offscreen
// surface and the same context allow.
class GlHost::Surface : public QWindow {
 public:
  explicit Surface(GlHost* host) : host_(host) {
    setSurfaceType(QWindow::OpenGLSurface);
    // Focus stays with the host widget: key events and shortcuts go through the widgets.
    setFlag(Qt::WindowDoesNotAcceptFocus);
    QSurfaceFormat fmt = requestedFormat();
    fmt.setDepthBufferSize(24);   // the 3D view's depth test
    fmt.setStencilBufferSize(8);  // QPainter's GL engine fills paths and clips with it
    setFormat(fmt);
    tip_.setSingleShot(true);
    QObject::connect(&tip_, &QTimer::timeout, this, [this] {
      QHelpEvent help(QEvent::ToolTip, tip_pos_, host_->mapToGlobal(tip_pos_));
      QCoreApplication::sendEvent(host_, &help);
    });
  }
  /// Makes the context current on this window if it exists, else (unless `window_only`) on
  /// an offscreen surface, and runs the host's initializeGL the first time. False when no GL
  /// context can be had.
  bool makeCurrent(bool window_only = false) {
    if (!ctx_ && !failed_) {
      ctx_ = std::make_unique<QOpenGLContext>();
      ctx_->setFormat(requestedFormat());
      if (!ctx_->create()) {
        qWarning("GlHost: no OpenGL context");
        ctx_.reset();
        failed_ = true;
      }
    }
    if (!ctx_) return false;
    bool ok = handle() && ctx_->makeCurrent(this);
    if (!ok && !window_only) {
      if (!offscreen_) {
        offscreen_ = std::make_unique<QOffscreenSurface>();
        offscreen_->setFormat(ctx_->format());
        offscreen_->create();
      }
      ok = ctx_->makeCurrent(offscreen_.get());
    }
    if (ok && !initialised_) {
      initialised_ = true;
      host_->initializeGL();
    }
    return ok;
  }
  void doneCurrent() {
    if (ctx_) ctx_->doneCurrent();
  }
  /// One frame at the next pass of the event loop, however often it is asked for. Not
  /// QWindow::requestUpdate: on xcb without a compositor's frame sync that waits a 5 ms
  /// timer first, which beat against the simulation's 10 ms tick into uneven frames.
  void schedule() {
    if (scheduled_) return;
    scheduled_ = true;
    QCoreApplication::postEvent(this, new QEvent(QEvent::UpdateRequest), Qt::LowEventPriority);
  }
  QOpenGLContext* context() const { return ctx_.get(); }
  bool isValid() const { return ctx_ && initialised_; }

  /// Frees the host's GL resources while the context is still alive (the host's destructor).
  void release() {
    if (!ctx_) return;
    makeCurrent();
    host_->device_.reset();
    ctx_->doneCurrent();
  }

 protected:
  bool event(QEvent* e) override {
    switch (e->type()) {
      case QEvent::UpdateRequest:
        render();
        return true;
      case QEvent::MouseButtonPress:
      case QEvent::MouseButtonDblClick:
        tip_.stop();
        QToolTip::hideText();
        if (host_->focusPolicy() & Qt::ClickFocus) host_->setFocus(Qt::MouseFocusReason);
        forward(e);
        return true;
      case QEvent::MouseMove:
        // QApplication gives widgets their hover tooltip only for events from the window
        // system, which a forwarded event no longer is: the surface keeps that timer.
        if (static_cast<QMouseEvent*>(e)->buttons() == Qt::NoButton) {
          tip_pos_ = static_cast<QMouseEvent*>(e)->position().toPoint();
          tip_.start(host_->style()->styleHint(QStyle::SH_ToolTip_WakeUpDelay, nullptr, host_));
        }
        forward(e);
        return true;
      case QEvent::MouseButtonRelease:
      case QEvent::Wheel:
      case QEvent::KeyPress:
      case QEvent::KeyRelease:
        forward(e);
        return true;
      case QEvent::Leave:
        tip_.stop();
        return QWindow::event(e);
      default:
        return QWindow::event(e);
    }
  }
  void exposeEvent(QExposeEvent*) override {
    if (isExposed()) render();
  }

 private:
  // The container fills the host, so window and widget coordinates agree.
  void forward(QEvent* e) { QCoreApplication::sendEvent(host_, e); }
  void render() {
    scheduled_ = false;
    if (!isExposed() || !makeCurrent(true)) return;  // a frame for the window, or none
    const qreal dpr = devicePixelRatio();
    const QSize px = size() * dpr;
    if (px != last_px_) {
      last_px_ = px;
      host_->resizeGL(width(), height());
    }
    host_->paintInto(px, dpr);
    ctx_->swapBuffers(this);
    emit host_->frameSwapped();
  }

  GlHost* host_;
  std::unique_ptr<QOpenGLContext> ctx_;
  std::unique_ptr<QOffscreenSurface> offscreen_;
  bool initialised_ = false;
  bool failed_ = false;
  bool scheduled_ = false;
  QSize last_px_;
  QTimer tip_;
  QPoint tip_pos_;
};

int viewSamples() {
  static const int samples = [] {
    QOffscreenSurface surface;
    surface.create();
    QOpenGLContext ctx;
    if (!ctx.create() || !ctx.makeCurrent(&surface)) return 4;
    const QByteArray gl = reinterpret_cast<const char*>(ctx.functions()->glGetString(GL_RENDERER));
    ctx.doneCurrent();
    const bool software = gl.contains("llvmpipe") || gl.contains("softpipe") || gl.contains("Software Rasterizer");
    return software ? 0 : 4;
  }();
  return samples;
}

GlHost::GlHost(QWidget* parent) : QWidget(parent), surface_(new Surface(this)) {
  setSamples(viewSamples());  // smooth QPainter lines, unless the GL is software
  QWidget* container = QWidget::createWindowContainer(surface_, this);
  container->setFocusPolicy(Qt::NoFocus);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container);
}

GlHost::~GlHost() { surface_->release(); }

void GlHost::update() { surface_->schedule(); }

void GlHost::setCursor(const QCursor& c) { surface_->setCursor(c); }

void GlHost::setSamples(int samples) {
  QSurfaceFormat fmt = surface_->requestedFormat();
  fmt.setSamples(samples);
  surface_->setFormat(fmt);
}

bool GlHost::isValid() const { return surface_->isValid(); }
void GlHost::makeCurrent() { surface_->makeCurrent(); }
void GlHost::doneCurrent() { surface_->doneCurrent(); }
QOpenGLContext* GlHost::context() const { return surface_->context(); }
QWindow* GlHost::surface() const { return surface_; }

QPaintDevice* GlHost::paintDevice() { return device_.get(); }

void GlHost::paintInto(const QSize& device_px, qreal dpr) {
  // The paint device draws into whatever framebuffer is bound: the window's back buffer
  // during a frame, the grab's offscreen one in grabFramebuffer().
  if (!device_) device_ = std::make_unique<QOpenGLPaintDevice>();
  device_->setSize(device_px);
  device_->setDevicePixelRatio(dpr);
  paintGL();
}

QImage GlHost::grabFramebuffer() {
  if (!surface_->makeCurrent()) return {};
  const qreal dpr = devicePixelRatioF();
  const QSize px = size() * dpr;
  // As many samples as the window has, so the grab is as smooth as the screen (toImage()
  // resolves them).
  QOpenGLFramebufferObjectFormat fmt;
  fmt.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
  fmt.setSamples(std::max(0, context()->format().samples()));
  QOpenGLFramebufferObject fbo(px, fmt);
  if (!fbo.isValid() || !fbo.bind()) return {};
  paintInto(px, dpr);
  QImage img = fbo.toImage();
  fbo.release();
  img.setDevicePixelRatio(dpr);
  return img;
}

}  // namespace dal
