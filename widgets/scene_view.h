#pragma once
// The scene view: an OpenGL surface (GlHost) painted with QPainter; geometry comes from the
// Scene and every number from the Simulation's report.
// Pan: middle or right drag. Zoom: wheel, about the cursor. Left drag moves the target,
// obstacles, bases and waypoints through the Document (one undo step per drag).
#include <QElapsedTimer>
#include <optional>
#include <vector>

#include "core/sim/simulation.h"
#include "widgets/document.h"
#include "widgets/gl_host.h"
#include "widgets/label_layout.h"
#include "widgets/sim_runner.h"

namespace dal {

/// Overlay switches (one plain settings struct, as Box2D's testbed keeps them).
struct Overlays {
  bool grid = true;
  bool ellipses = true;      ///< manipulability ellipses (3.18) of each arm and of J_R (4.7)
  bool limits = true;        ///< joint-limit arcs, threshold zones, w_i (5.9-5.11)
  bool sns = true;           ///< saturated joints and the scale factor s (3.21)
  bool obstacle = true;      ///< closest points, d_T zone (5.4-5.6), contacts
  bool r_bars = true;        ///< relative manipulability r_i per joint (6.2)
  bool ghosts = true;        ///< self-motion of the grasp (null space of J_R)
  bool hud = true;           ///< text read-out
};

/// Compare mode: run B's arms in both views (violet, translucent over run A).
extern const QColor kRunBColor;

/// Keeps multi-megabyte allocations in the heap (glibc; call once, before QApplication).
/// Window-sized images (dock repaints, grabs, the 3D view's read-out) are otherwise served
/// with fresh mmaps, each one faulting in every page again: with a QOpenGLWidget composing
/// the window this was 45 ms of a 60 ms frame under Xvfb, 2 ms once reused.
void reuseLargeAllocations();


class SceneView : public GlHost {
  Q_OBJECT
 public:
  SceneView(Document* doc, SimRunner* runner, QWidget* parent = nullptr);

  /// What the view draws: run A with run B overlaid in compare mode (the default), or one
  /// run alone (the two halves of the side-by-side split). Either way drags edit the
  /// document, so they move both runs.
  enum class Shows { Overlay, RunA, RunB };
  void setShows(Shows s);
  Shows shows() const { return shows_; }

  Overlays& overlays() { return ov_; }
  void setOverlays(const Overlays& o) { ov_ = o; update(); }
  /// Label size multiplier (projectors).
  void setFontScale(double s) { font_scale_ = s; update(); }
  /// The read-out and the s gauge's text a third larger than the window's smallest text
  /// (presentation mode: 32 px where the smallest is 24 px, MainWindow::kSmallestTextPt);
  /// off, the read-out is 9 pt and the gauge text 8 pt.
  void setHudEmphasis(bool on) { hud_emphasis_ = on; update(); }
  /// The read-out's font (the gauge's text uses it too when emphasised).
  QFont hudFont() const { return labelFont(hud_emphasis_ ? 7 * 4.0 / 3 : 9); }
  double fontScale() const { return font_scale_; }
  /// Fits the arms' reach, obstacles and path into the view.
  /// Fits the view to the scene: the arms' reach (room to drag the target anywhere), or,
  /// tight, the arms as they start and as they stand now, the path and the obstacles only
  /// (presentation: the class sees the scene as large as the view allows).
  void fitScene(bool tight = false);
  /// Presentation: fit tightly again whenever the view's size changes (the full-screen
  /// window and its docks settle over several layouts), until a pan or zoom by hand.
  void setKeepFitted(bool on);
  /// Ghost configurations (self-motions computed by core/control/null_space) and the
  /// slider's configuration, drawn over the arms; empty to clear.
  void setGhosts(std::vector<VecN> ghosts, std::optional<VecN> preview);
  const std::vector<VecN>& ghosts() const { return ghosts_; }
  const std::optional<VecN>& ghostPreview() const { return preview_; }

  /// Paints the whole scene with any painter of the widget's size (screen, SVG, image).
  void paintScene(QPainter& p);

  /// Shows the world region of centre `c` at `pixels_per_metre` (the split's other half
  /// follows this one's pan and zoom); does not emit regionChanged.
  void setRegion(const Vec3& c, double pixels_per_metre);
  Vec3 centre() const { return centre_; }

  QPointF toScreen(const Vec3& p) const;
  Vec3 toWorld(const QPointF& s) const;
  double pixelsPerMetre() const { return scale_; }

  /// Paint times of the frames drawn so far, ms (benchmark and status bar).
  const std::vector<double>& frameTimes() const { return frame_ms_; }
  void clearFrameTimes() { frame_ms_.clear(); }

  /// The read-out the view draws (top left), one line per row.
  QString readoutText() const;
  /// Where the last paint drew the read-out box and the s gauge with its label (empty when
  /// not drawn): they never overlap, the read-out wraps left of the gauge.
  QRectF readoutRect() const { return hud_rect_; }
  QRectF gaugeRect() const { return gauge_rect_; }
  /// The scene labels of the last paint, as placed (no two overlap), and what they avoid
  /// (the read-out box, the s gauge).
  const LabelLayout& labelLayout() const { return labels_; }
  /// Compare mode's legend (which drawing is which run), laid out for the view's size: its
  /// box at the bottom left, and per run its colour, label and the rectangle the label is
  /// drawn in, wrapped (with `flags`) to the view's width (a long label in a split half went
  /// past the view's edge). No rows outside compare mode.
  struct LegendRow {
    QColor colour;
    QString text;
    QRectF text_rect;
    int flags = 0;
  };
  struct CompareLegend {
    QRectF box;
    QFont font;
    std::vector<LegendRow> rows;
  };
  CompareLegend compareLegend() const;
  /// Whether the closest-pair line and contact rings are drawn now (live, not scrubbing).
  bool showsLiveContacts() const;
  int selectedObstacle() const { return sel_obstacle_; }
  void deleteSelected();
  void addObstacleAt(const Vec3& p);

 signals:
  void frameDrawn(double ms);
  /// The region shown moved: a pan, a zoom or a fit.
  void regionChanged();
  void status(const QString& text);

 protected:
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  enum class Item { None, Target, Obstacle, Base, Waypoint };
  struct Hit {
    Item item = Item::None;
    int index = -1, sub = -1;
  };
  Hit hitTest(const QPointF& s) const;
  void showContextMenu(const QPoint& pos, const QPoint& global);
  void drawGrid(QPainter& p);
  void drawPath(QPainter& p, const StepReport* r);
  void drawObstacles(QPainter& p, const StepReport* r);
  /// The arms at q; `scene` gives the arms' models (run B's in compare mode), default the document's.
  void drawArms(QPainter& p, const VecN& q, const QColor& link, const QColor& joint, bool solid,
                const Scene* scene = nullptr);
  /// The run this view draws as its own: run B in a split's B half, else A (null if none).
  const Simulation* shownSim() const;
  /// Its recorded sample at the timeline's cursor, null when live.
  const Sample* shownScrub() const;
  /// The read-out: A's lines (with B's line in compare mode), or the time and B's line.
  QStringList hudLines() const;
  void drawCompareLegend(QPainter& p, const CompareLegend& L);
  void drawObject(QPainter& p, const std::array<ChainData, 2>& ch);
  void drawLimits(QPainter& p, const std::array<ChainData, 2>& ch, const VecN& q, const StepReport& r);
  void drawEllipses(QPainter& p, const std::array<ChainData, 2>& ch, const StepReport& r);
  void drawRBars(QPainter& p, const std::array<ChainData, 2>& ch, const StepReport& r);
  void drawHud(QPainter& p, const StepReport* r, const Sample* scrub);
  void chainsAt(const VecN& q, std::array<ChainData, 2>& ch, const Scene* scene = nullptr) const;
  Vec3 targetPoint() const;
  QFont labelFont(double pt = 9) const;

  Document* doc_;
  SimRunner* runner_;
  Overlays ov_;
  Shows shows_ = Shows::Overlay;
  double scale_ = 150;          ///< pixels per metre
  Vec3 centre_ = Vec3::Zero();  ///< world point at the widget centre
  double font_scale_ = 1;
  bool hud_emphasis_ = false;
  bool keep_fitted_ = false;
  LabelLayout labels_;  ///< filled while painting, placed and drawn last
  QRectF hud_rect_, gauge_rect_, scale_rect_;  ///< of the last paint (scale: the scale bar's label)
  bool fitted_ = false;
  // Interaction
  Hit drag_;
  bool panning_ = false;
  QPointF last_mouse_, right_press_;
  Vec3 grab_offset_ = Vec3::Zero();
  int sel_obstacle_ = -1;
  // Self-motion ghosts
  std::vector<VecN> ghosts_;
  std::optional<VecN> preview_;
  // Timing
  QElapsedTimer frame_clock_;
  std::vector<double> frame_ms_;
};

}  // namespace dal
