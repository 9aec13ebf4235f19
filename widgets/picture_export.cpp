#include "widgets/picture_export.h"

#include <QApplication>
#include <QBuffer>
#include <QDeadlineTimer>
#include <QDir>
#include <QFileInfo>
#include <QImageWriter>
#include <QPainter>
#include <QSvgGenerator>
#include <cmath>

#include "core/io/atomic_file.h"
#include "widgets/main_window.h"

namespace dal {

namespace {

constexpr int kMaxSide = 8192;  ///< beyond 8K a side the image alone is a quarter gigabyte

QString sizeProblem(const QSize& s, double scale) {
  if (s.width() < 16 || s.height() < 16 || s.width() > kMaxSide || s.height() > kMaxSide)
    return QObject::tr("a picture is 16 to %1 pixels a side, not %2x%3").arg(kMaxSide).arg(s.width()).arg(s.height());
  if (!(scale >= 0.25 && scale <= 16)) return QObject::tr("the scale must be between 0.25 and 16, not %1").arg(scale);
  const QSizeF l = QSizeF(s) / scale;
  if (l.width() < 160 || l.height() < 120)
    return QObject::tr("at scale %1 a %2x%3 picture leaves a %4x%5 layout, too small to draw the view in")
        .arg(scale).arg(s.width()).arg(s.height()).arg(std::lround(l.width())).arg(std::lround(l.height()));
  return {};
}

QSize logicalOf(const QSize& size, double scale) {
  return QSize(std::max(1L, std::lround(size.width() / scale)), std::max(1L, std::lround(size.height() / scale)));
}

/// A hidden SceneView drawing what `src` draws, laid out at `logical`: the same region
/// (centre; pixels per metre so that the region shown on screen fits) or fitted.
std::unique_ptr<SceneView> twinOf(MainWindow& w, SceneView& src, const QSize& logical, bool fit) {
  auto v = std::make_unique<SceneView>(w.document(), w.runner());
  v->setAttribute(Qt::WA_DontShowOnScreen);
  v->setFont(src.font());
  v->resize(logical);  // never shown: paintScene reads width() and height(), nothing else
  v->setOverlays(src.overlays());
  v->setFontScale(src.fontScale());
  v->setShows(src.shows());
  v->setGhosts(src.ghosts(), src.ghostPreview());
  if (fit || src.width() <= 0 || src.height() <= 0 || !src.isVisible()) {
    v->fitScene();
  } else {
    const double k = std::min(double(logical.width()) / src.width(), double(logical.height()) / src.height());
    v->setRegion(src.centre(), src.pixelsPerMetre() * k);
  }
  return v;
}

/// The plot twin: a hidden chart of the same quantity, run and pin, laid out at `logical`.
std::unique_ptr<PlotChart> plotTwin(MainWindow& w, int i, const QSize& logical) {
  PlotChart* src = w.plots()->chart(i);
  auto c = std::make_unique<PlotChart>(w.runner(), w.document(), src->quantity());
  c->setAttribute(Qt::WA_DontShowOnScreen);
  c->setFont(src->font());
  c->setFontScale(w.view()->fontScale());
  c->setDifference(w.plots()->difference() && w.plots()->difference()->isChecked() && w.runner()->simB());
  c->resize(logical);
  c->show();  // off screen: the chart is laid out by its resize event
  QCoreApplication::sendPostedEvents(c.get());
  if (std::isfinite(src->pinnedTime())) c->pin(src->pinnedTime());
  const Simulation* sim = w.runner()->sim();
  if (sim) {
    const auto& S = sim->samples();
    const int scrub = w.runner()->scrubIndex();
    c->refresh(scrub >= 0 && scrub < static_cast<int>(S.size()) ? S[scrub].t : sim->t());
  }
  return c;
}

/// Paints `target` (one plot, or both stacked as in the dock) over `logical` pixels.
void paintPlots(MainWindow& w, PictureTarget target, QPainter& p, const QSize& logical) {
  std::vector<int> which;
  if (target != PictureTarget::Plot2) which.push_back(0);
  if (target != PictureTarget::Plot1) which.push_back(1);
  const int h = logical.height() / static_cast<int>(which.size());
  for (size_t k = 0; k < which.size(); ++k) {
    const QSize one(logical.width(), k + 1 == which.size() ? logical.height() - h * int(k) : h);
    auto c = plotTwin(w, which[k], one);
    c->render(&p, QRectF(QPointF(0, h * double(k)), QSizeF(one)), QRect(QPoint(0, 0), one));
  }
}

QImage renderWindow(MainWindow& w, const QSize& size, double scale, QString* error) {
  const QSize logical = logicalOf(size, scale), old = w.size();
  if (logical != old) {
    w.resize(logical);
    // A shown window takes its new size from the window system: wait for it (briefly).
    QDeadlineTimer deadline(2000);
    while (w.size() != logical && !deadline.hasExpired())
      QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents, 20);
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
  }
  QImage img;
  if (w.size() != logical) {
    if (error)
      *error = QObject::tr("the window could not be laid out at %1x%2 (it stayed at %3x%4; the screen or the "
                           "window manager limits it): choose a larger scale")
                   .arg(logical.width()).arg(logical.height()).arg(w.width()).arg(w.height());
  } else {
    img = QImage(size, QImage::Format_RGB32);
    img.setDevicePixelRatio(scale);
    img.fill(w.palette().window().color());
    w.plots()->refresh();
    w.render(&img);
    // The views are GL windows of their own, which QWidget::render does not reach: the
    // planar ones are painted again at this resolution, the 3D one is its frame.
    QPainter p(&img);
    auto place = [&](QWidget* v) { return QRect(v->mapTo(&w, QPoint(0, 0)), v->size()); };
    if (w.is3D()) {
      const QImage frame = w.view3d()->grabFramebuffer();
      if (!frame.isNull()) p.drawImage(place(w.view3d()), frame);
    } else {
      for (SceneView* v : {w.view(), w.compareSplit() ? w.viewB() : nullptr}) {
        if (!v || !v->isVisible()) continue;
        auto twin = twinOf(w, *v, v->size(), false);
        p.save();
        p.translate(place(v).topLeft());
        p.setClipRect(QRect(QPoint(0, 0), v->size()));
        twin->paintScene(p);
        p.restore();
      }
    }
  }
  if (logical != old) w.resize(old);
  return img;
}

}  // namespace

double defaultPictureScale(const QSize& size) { return std::max(1.0, size.height() / 540.0); }

bool pictureHasVectorForm(PictureTarget t) { return t != PictureTarget::Window; }

QString pictureTargetName(PictureTarget t) {
  switch (t) {
    case PictureTarget::Scene: return QObject::tr("Scene view");
    case PictureTarget::Plot1: return QObject::tr("Plot 1");
    case PictureTarget::Plot2: return QObject::tr("Plot 2");
    case PictureTarget::Plots: return QObject::tr("Both plots");
    case PictureTarget::Window: return QObject::tr("Whole window");
  }
  return {};
}

SceneShot::SceneShot(MainWindow& w, const QSize& logical, bool fit) : logical_(logical) {
  // Split: both halves side by side, as on screen (each names its run in its legend).
  n_ = w.compareSplit() && w.viewB() ? 2 : 1;
  const int half = logical.width() / n_;
  for (int i = 0; i < n_; ++i) {
    SceneView* src = i == 0 ? w.view() : w.viewB();
    views_[i] = twinOf(w, *src, QSize(i + 1 == n_ ? logical.width() - half * i : half, logical.height()), fit);
  }
}

SceneShot::~SceneShot() = default;

void SceneShot::paint(QPainter& p) {
  int x = 0;
  for (int i = 0; i < n_; ++i) {
    SceneView* v = views_[i].get();
    p.save();
    p.translate(x, 0);
    p.setClipRect(v->rect());
    v->paintScene(p);
    p.restore();
    if (x > 0) {
      p.setPen(QPen(QColor(120, 120, 120), 1));
      p.drawLine(QPointF(x + 0.5, 0), QPointF(x + 0.5, logical_.height()));
    }
    x += v->width();
  }
}

QImage paintSceneImage(SceneShot& shot, const QSize& size, double scale, QImage::Format f) {
  QImage img(size, f);
  img.setDevicePixelRatio(scale);
  img.fill(Qt::white);
  QPainter p(&img);
  shot.paint(p);
  return img;
}

QImage renderPicture(MainWindow& w, const PictureSpec& spec, QString* error) {
  const double scale = spec.scale > 0 ? spec.scale : defaultPictureScale(spec.size);
  QString why = sizeProblem(spec.size, scale);
  if (why.isEmpty() && spec.target == PictureTarget::Scene && w.is3D())
    why = QObject::tr("the 3D view is exported with the whole window; switch to the 2D view for the scene alone");
  if (!why.isEmpty()) {
    if (error) *error = why;
    return {};
  }
  const QSize logical = logicalOf(spec.size, scale);
  switch (spec.target) {
    case PictureTarget::Scene: {
      SceneShot shot(w, logical, spec.fit);
      return paintSceneImage(shot, spec.size, scale);
    }
    case PictureTarget::Window:
      return renderWindow(w, spec.size, scale, error);
    default: {
      QImage img(spec.size, QImage::Format_RGB32);
      img.setDevicePixelRatio(scale);
      img.fill(Qt::white);
      QPainter p(&img);
      paintPlots(w, spec.target, p, logical);
      return img;
    }
  }
}

QString savePicture(MainWindow& w, const PictureSpec& spec, const QString& path) {
  const QString native = QDir::toNativeSeparators(path);
  const QString ext = QFileInfo(path).suffix().toLower();
  QByteArray bytes;
  if (ext == "svg") {
    if (!pictureHasVectorForm(spec.target)) return QObject::tr("%1: the whole window has no SVG form; choose a .png file").arg(native);
    if (spec.target == PictureTarget::Scene && w.is3D()) return QObject::tr("%1: the 3D view has no SVG form; choose a .png file").arg(native);
    const double scale = spec.scale > 0 ? spec.scale : defaultPictureScale(spec.size);
    if (const QString why = sizeProblem(spec.size, scale); !why.isEmpty()) return QStringLiteral("%1: %2").arg(native, why);
    // Laid out as the raster picture, drawn in layout units; the SVG's size says how large
    // it shows (spec.size), its view box what it holds.
    const QSize logical = logicalOf(spec.size, scale);
    QBuffer buf(&bytes);
    buf.open(QIODevice::WriteOnly);
    QSvgGenerator gen;
    gen.setOutputDevice(&buf);
    gen.setSize(spec.size);
    gen.setViewBox(QRect(QPoint(0, 0), logical));
    gen.setTitle(w.windowTitle());
    QPainter p(&gen);
    if (spec.target == PictureTarget::Scene) {
      SceneShot shot(w, logical, spec.fit);
      shot.paint(p);
    } else {
      paintPlots(w, spec.target, p, logical);
    }
    p.end();
  } else {
    const QByteArray format = ext == "jpg" || ext == "jpeg" ? "jpg" : ext.toLatin1();
    if (!QImageWriter::supportedImageFormats().contains(format) || format.isEmpty())
      return QObject::tr("%1: unknown picture format \"%2\"; choose .png, .jpg or .svg").arg(native, ext);
    QString why;
    const QImage img = renderPicture(w, spec, &why);
    if (img.isNull()) return QStringLiteral("%1: %2").arg(native, why);
    QBuffer buf(&bytes);
    buf.open(QIODevice::WriteOnly);
    QImage plain = img;
    plain.setDevicePixelRatio(1);  // no resolution hint: the pixels are the size asked for
    if (!plain.save(&buf, format.constData())) return QObject::tr("%1: could not encode the picture as %2").arg(native, ext);
  }
  try {
    writeFileAtomic(path.toStdString(), bytes.toStdString());
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

}  // namespace dal
