#pragma once
// Pictures for slides (issue 24, point 6): the scene view, the plots or the whole window at
// a chosen size, drawn by the same code as the screen. The scene and the plots are drawn by
// hidden copies of their widgets (a SceneView, a PlotChart on the same document and run,
// with the on-screen view's region, overlays and text size), laid out at the picture's size
// divided by `scale` and painted at `scale` device pixels a pixel: the picture looks like
// the view would in a window of that size on a screen of that pixel ratio, and the window
// on screen is not touched. The whole window is laid out at that size for the moment of
// the grab and put back.
#include <QImage>
#include <QSize>
#include <QString>
#include <memory>

class QPainter;

namespace dal {

class MainWindow;
class SceneView;

enum class PictureTarget { Scene, Plot1, Plot2, Plots, Window };

struct PictureSpec {
  PictureTarget target = PictureTarget::Scene;
  QSize size{1920, 1080};  ///< device pixels of the picture
  /// Device pixels per layout pixel (text, lines and markers grow with it); <= 0: the
  /// default, defaultPictureScale(size).
  double scale = 0;
  /// Scene: fit the arms, obstacles and path (SceneView::fitScene) instead of showing the
  /// region the view shows on screen (widened to the picture's aspect).
  bool fit = false;
};

/// size.height() / 540: a 1920x1080 picture is laid out as a 960x540 view at scale 2, a
/// 3840x2160 one the same at scale 4 (the same picture, sharper), at least 1.
double defaultPictureScale(const QSize& size);
/// The scene and the plots have a vector form (SVG); the window does not.
bool pictureHasVectorForm(PictureTarget t);
QString pictureTargetName(PictureTarget t);

/// Renders the target at spec.size device pixels; a null image with *error set when it
/// cannot (the 3D view at a chosen size, a size out of range).
QImage renderPicture(MainWindow& w, const PictureSpec& spec, QString* error = nullptr);
/// Renders and writes the picture by the file's extension (.png, .jpg, or .svg for the
/// scene and the plots) atomically (core/io/atomic_file.h). Returns an empty string, or
/// the reason naming the path; on failure no file is left and an old one is untouched.
QString savePicture(MainWindow& w, const PictureSpec& spec, const QString& path);

/// The scene view's renderer at any size: a hidden SceneView (or two, side by side, for the
/// compare split) showing what the window's planar view shows. Made once and painted many
/// times (the frames of a clip).
class SceneShot {
 public:
  /// `logical`: the layout size (device pixels / scale).
  SceneShot(MainWindow& w, const QSize& logical, bool fit);
  ~SceneShot();
  /// Paints the scene as the views would now (scrubbed or live) over logical() pixels.
  void paint(QPainter& p);
  QSize logical() const { return logical_; }
  SceneView* view(int i) { return views_[i].get(); }
  int views() const { return n_; }

 private:
  QSize logical_;
  std::unique_ptr<SceneView> views_[2];
  int n_ = 1;
};

/// An image of `size` device pixels at `scale`, as the scene shot paints it.
QImage paintSceneImage(SceneShot& shot, const QSize& size, double scale, QImage::Format f = QImage::Format_RGB32);

}  // namespace dal
