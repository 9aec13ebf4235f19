#pragma once
// Main window: the scene view in the centre, docks for the task stack, controller, faults,
// null space, plots and lesson; menus for files, presets, simulation and view.
#include <QMainWindow>
#include <optional>
#include <QPointer>
#include <vector>
#include <memory>

#include "widgets/autosave.h"
#include "widgets/document.h"
#include "widgets/export_dialog.h"
#include "widgets/joint_table.h"
#include "widgets/panels.h"
#include "widgets/plots.h"
#include "widgets/replay_panel.h"
#include "widgets/scene_view.h"
#include "widgets/sim_runner.h"
#include "widgets/equations_panel.h"
#include "widgets/sns_panel.h"
#include "widgets/view3d.h"

class QDockWidget;
class QLabel;
class QMenu;
class QStackedWidget;
class QTableWidget;

class QSplitter;

namespace dal {
class SweepDialog;
class ParameterPanel;
class ExercisePanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// What `main` does once the window is shown: opens `scene` (none: the default preset,
  /// see defaultScene()), then offers every orphaned autosave (offerRecovery). The order
  /// matters no more: each window's autosave is its own file.
  void start(const QString& scene, bool ask = true);
  /// scenes/sandbox.json, or the first preset when there is none.
  static QString defaultScene();

  /// Opens a scene file; on failure shows a dialog naming the file and the problem, keeps
  /// the current scene and returns false (error text in *error if given).
  bool openFile(const QString& path, QString* error = nullptr);
  /// What every action that replaces the scene goes through (File > Open, Presets, Open
  /// recent, a dropped file, a lesson's scene link): asks about unsaved edits first
  /// (confirmDiscard), then openFile. False when cancelled or the file is refused.
  bool openAsked(const QString& path);
  /// Saves through core saveScene (atomic write); false + dialog on failure.
  void importRobot();
  bool saveFile(const QString& path);
  /// Every *.json in scenesDir() (core/io/data_dirs.h: $DAL_SCENES_DIR, the installed
  /// share/dualarm-lab/scenes, or the source tree's scenes/).
  static QStringList presetFiles();
  static QString scenesDir();
  /// Where Save As starts: the folder of the last save (QSettings "scenes/userDir"), else
  /// Documents/DualArmLab (created); never the shipped scenes/ folder.
  static QString userScenesDir();
  /// The file Save As proposes: userScenesDir() / the scene's file name (or scene.json).
  QString saveAsStartPath() const;

  /// Compare mode (issue 15): runs `c` (a comparison of the scene, or overrides of one's
  /// own) beside the scene in lockstep, both from t = 0; false with the reason in the status
  /// bar when the variant is refused.
  bool compareWith(const Comparison& c);
  /// Simulation > Sweep: the sweep dialog on the scene as it stands (one per window); with a
  /// suggestion (index into Scene::sweeps) filled in with it and started.
  SweepDialog* openSweep(int suggestion = -1);
  /// Overrides typed as "PATH=VALUE; PATH=VALUE" (the paths of headless --set), or an error.
  static std::optional<Comparison> parseOverrides(const QString& text, QString* error);

  /// Scene view to PNG (or SVG by the extension; the 3D view writes PNG only).
  bool exportScene(const QString& path);
  /// The whole window as an image: QWidget::grab paints the widgets only, so a frame of the
  /// showing GL view (GlHost::grabFramebuffer) is laid over the place it occupies.
  QImage grabWindowImage();
  /// Plot `i` (0 or 1) to PNG / SVG, or its data to CSV (by the extension).
  bool exportPlot(int i, const QString& path);

  Document* document() { return doc_; }
  SimRunner* runner() { return runner_; }
  SceneView* view() { return view_; }
  /// Compare mode, side by side (View > Compare side by side): view() draws run A alone
  /// and this second view run B alone, in a splitter; null until first split.
  SceneView* viewB() { return view_b_; }
  /// On only while comparing; turns off when the comparison ends.
  void setCompareSplit(bool on);
  bool compareSplit() const;
  View3D* view3d() { return view3d_; }
  ReplayPanel* replayPanel() { return replay_; }
  /// Central view: the 3D one (spatial scenes and replays) or the planar one. Opening a
  /// scene picks by its space; View > 3D view switches by hand.
  void show3D(bool on);
  bool is3D() const;
  /// The robot-trajectory export dialog on the open scene (modal when `exec`).
  ExportDialog* openExportDialog(bool exec = true);
  TaskPanel* tasks() { return tasks_; }
  ControllerPanel* controllerPanel() { return controller_; }
  FaultPanel* faults() { return faults_; }
  ParameterPanel* parameters() { return params_; }
  ExercisePanel* exercises() { return exercises_; }
  NullSpacePanel* nullSpace() { return null_; }
  PlotsPanel* plots() { return plots_; }
  JointTablePanel* jointTable() { return joints_; }
  SnsIterationsPanel* snsIterations() { return sns_; }
  EquationsPanel* equations() { return equations_; }
  LessonPanel* lesson() { return lesson_; }

  /// Crash recovery: while the scene has unsaved edits it is written every few seconds to
  /// this window's own autosave file (atomically, locked); a clean save, load or close
  /// removes it. A window destroyed without a clean close leaves it for the next start.
  QString recoveryPath() const { return autosave_->path(); }
  /// Writes the autosave now if the scene has unsaved edits; true if written.
  bool autosaveNow();
  /// Offers back each autosave no live window holds, one question each (Recover is the
  /// default; Discard deletes it; Escape keeps it for the next start). The first recovered
  /// scene replaces this window's scene if that has no unsaved edits, each further one
  /// opens in a window of its own. ask = false takes them all without asking (tests).
  /// Returns how many were recovered.
  int offerRecovery(bool ask = true);

  /// Label/zoom scale for projectors (Ctrl+plus / Ctrl+minus).
  void setUiScale(double s);
  double uiScale() const { return ui_scale_; }

  /// Presentation mode (F5): the window fills the screen (with or without a window manager),
  /// the scene view takes it above the docks chosen under View > Presentation keeps (the
  /// others are hidden), text everywhere scales to presentationScale() and the read-out and
  /// the s gauge to a third more, and the view fits the arms and the path below the
  /// read-out; leaving restores the window, every dock and every selection as they were.
  void setPresentation(bool on);
  bool presentation() const { return presenting_; }
  /// The text scale of presentation mode on this window's screen: the smallest text (the
  /// plots' ticks and legends, kSmallestTextPt at scale 1) of 24 px on a 1080-line screen,
  /// in proportion on others (16 px at 720 lines), so text takes the same share of the
  /// projected picture; never below the current scale.
  double presentationScale() const;
  /// Text sizes presentation mode promises at 1080 lines (scaled by lines / 1080): every
  /// text, and the read-out and the s gauge.
  static constexpr double kPresentTextPx = 24, kPresentHudPx = 32;
  static constexpr double kSmallestTextPt = 7;
  /// The docks kept in presentation mode (by object name; default: Plots).
  QStringList presentationDocks() const { return present_docks_; }
  void setPresentationDocks(const QStringList& names) { present_docks_ = names; }

 signals:
  /// A frame of whichever view is showing was drawn (screenshot mode counts these).
  void frameDrawn(double ms);

 protected:
  void closeEvent(QCloseEvent* e) override;
  /// A scene file (*.json) dropped on the window opens, after the unsaved-edits question.
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;
  /// Wheel turns reach a combo box, spin box or slider only when it has the focus; the
  /// simulation keys work with any control focused except a text field being typed in.
  bool eventFilter(QObject* o, QEvent* e) override;
  /// The dock areas' tab bars (made by the main window's layout as docks are tabified) get
  /// tabs that fit their text more closely (see dockTabStyle in the .cpp).
  void childEvent(QChildEvent* e) override;

 private:
  void buildMenus();  // each menu by its own function (main_window_menus.cpp)
  void buildFileMenu();
  void buildEditMenu();
  void buildSimulationMenu();
  void buildViewMenu();
  void addRecent(const QString& path);
  void updateRecentMenu();
  void updatePresetsMenu();
  void updateCompareMenu();
  void updateTitle();
  /// Before the scene is replaced or the window closes: true if there are no unsaved
  /// edits or the user saved them or chose Discard; Save is the default button (Return
  /// never discards), Escape cancels.
  bool confirmDiscard();
  /// Save; to a chosen file when the scene has none. False if cancelled or it failed.
  bool saveOrAsk(bool choose);
  void fitFrameLabel();
  void restoreNormalDocks();
  /// Puts back the tables' picks and the raised dock tabs saved when presentation began.
  void restorePicks();

  Document* doc_;
  std::unique_ptr<Autosave> autosave_;
  SimRunner* runner_;
  SceneView* view_;
  View3D* view3d_;
  QStackedWidget* central_;
  QSplitter* split_;             ///< the planar view, and run B's half when split
  SceneView* view_b_ = nullptr;
  QAction* split_action_ = nullptr;
  ReplayPanel* replay_;
  QAction* view3d_action_ = nullptr;
  TaskPanel* tasks_;
  ControllerPanel* controller_;
  FaultPanel* faults_;
  NullSpacePanel* null_;
  PlotsPanel* plots_;
  JointTablePanel* joints_;
  SnsIterationsPanel* sns_;
  EquationsPanel* equations_;
  LessonPanel* lesson_;
  // Presentation mode: what leaving it restores.
  bool presenting_ = false;
  QByteArray saved_state_, saved_geometry_;
  QRect saved_rect_;
  Qt::WindowStates saved_window_state_;
  double saved_scale_ = 1;
  bool saved_status_visible_ = true;
  /// Each table's current cell and selected rows, and the docks shown, before presentation.
  struct TablePick {
    QPointer<QTableWidget> table;
    int row = -1, column = -1;
    QList<int> selected;
  };
  std::vector<TablePick> saved_picks_;
  std::vector<QPointer<QDockWidget>> saved_raised_;
  std::vector<std::pair<QPointer<QDockWidget>, QRect>> saved_dock_rects_;  ///< those on screen
  Vec3 saved_centre_ = Vec3::Zero();  ///< the scene view's region before presentation
  double saved_ppm_ = 0;
  QStringList present_docks_{QStringLiteral("Plots")};
  QAction* present_action_ = nullptr;
  QMenu *recent_menu_ = nullptr, *presets_menu_ = nullptr, *compare_menu_ = nullptr, *sweep_menu_ = nullptr;
  SweepDialog* sweep_ = nullptr;
  ParameterPanel* params_ = nullptr;
  ExercisePanel* exercises_ = nullptr;
  QLabel *frame_label_, *status_label_;
  QAction* play_action_ = nullptr;
  double ui_scale_ = 1;
  /// Dock and window sizes at 1x text, taken when the text grows; Ctrl+0 puts them back.
  std::vector<std::pair<QPointer<QDockWidget>, QSize>> normal_docks_;
  QSize normal_window_;
  double base_font_pt_ = 9;
  QFont base_font_;
};

}  // namespace dal
