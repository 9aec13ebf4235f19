#include "widgets/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QToolBar>
#include <QUndoStack>

#include "core/io/data_dirs.h"
#include "core/io/scene_io.h"
#include "widgets/picture_dialog.h"

// The main window's menus and tool bar, one function per menu; the presets and recent files lists.

namespace dal {

void MainWindow::buildMenus() {
  buildFileMenu();
  buildEditMenu();
  buildSimulationMenu();
  buildViewMenu();
}

void MainWindow::buildFileMenu() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open..."), QKeySequence::Open, this, [this] {
    if (!confirmDiscard()) return;
    const QString f = QFileDialog::getOpenFileName(this, tr("Open scene"), scenesDir(), tr("Scenes (*.json)"));
    if (!f.isEmpty()) openFile(f);
  })->setObjectName("fileOpen");
  presets_menu_ = file->addMenu(tr("&Presets"));
  connect(presets_menu_, &QMenu::aboutToShow, this, &MainWindow::updatePresetsMenu);
  updatePresetsMenu();
  recent_menu_ = file->addMenu(tr("Open &recent"));
  updateRecentMenu();
  file->addAction(tr("&Save"), QKeySequence::Save, this, [this] { saveOrAsk(false); });
  // The platform's Save As binding is empty outside KDE/GNOME themes (plain X11, Xvfb):
  // Ctrl+Shift+S then, so that the menu shows it everywhere.
  QList<QKeySequence> saveAsKeys = QKeySequence::keyBindings(QKeySequence::SaveAs);
  if (saveAsKeys.isEmpty()) saveAsKeys << QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S);
  file->addAction(tr("Save &as..."), this, [this] { saveOrAsk(true); })->setShortcuts(saveAsKeys);
  file->addSeparator();
  file->addAction(tr("Export scene &image..."), this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export scene"), "scene.png", tr("PNG (*.png);;SVG (*.svg)"));
    if (!f.isEmpty() && !exportScene(f))
      QMessageBox::warning(this, tr("Export"),
                           is3D() && f.endsWith(".svg", Qt::CaseInsensitive)
                               ? tr("The 3D view exports PNG only; choose a .png file or switch to the 2D view.")
                               : tr("Could not write %1").arg(f));
  });
  addPictureMenu(this, file);  // at a chosen size, and clips (widgets/picture_dialog.h)
  for (int i = 0; i < 2; ++i) {
    file->addAction(tr("Export plot %1 (PNG/SVG/CSV)...").arg(i + 1), this, [this, i] {
      const QString f = QFileDialog::getSaveFileName(this, tr("Export plot"), "plot.png",
                                                     tr("PNG (*.png);;SVG (*.svg);;CSV data (*.csv)"));
      if (!f.isEmpty() && !exportPlot(i, f)) QMessageBox::warning(this, tr("Export"), tr("Could not write %1").arg(f));
    });
  }
  file->addSeparator();
  QAction* ex = file->addAction(tr("Export robot &trajectory..."), QKeySequence(Qt::CTRL | Qt::Key_E), this,
                                [this] { openExportDialog(); });
  ex->setToolTip(tr("Run the scene and write one robot's joint trajectory (Baxter CSV, ROS YAML, KRL, CSV), "
                    "checked against its limits"));
  file->addAction(tr("Re&play trajectory..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P), this, [this] {
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->widget() == replay_) d->show(), d->raise();
    replay_->chooseFile();
  });
  file->addAction(tr("&Import robot (URDF)..."), this, [this] { importRobot(); })->setObjectName("importRobot");
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
}

void MainWindow::buildEditMenu() {
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
  QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
  if (!redoKeys.contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)))
    redoKeys.prepend(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  redo->setShortcuts(redoKeys);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  edit->addAction(tr("Add obstacle at view centre"), this, [this] {
    view_->addObstacleAt(view_->toWorld(QPointF(view_->width() / 2.0, view_->height() / 2.0)));
  });
  QAction* del = edit->addAction(tr("Delete selected obstacle"), this, [this] { view_->deleteSelected(); });
  del->setShortcut(QKeySequence::Delete);
  del->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  view_->addAction(del);
}

void MainWindow::buildSimulationMenu() {
  QMenu* sim = menuBar()->addMenu(tr("&Simulation"));
  QToolBar* tb = addToolBar(tr("Simulation"));
  tb->setObjectName("simulation");
  play_action_ = sim->addAction(tr("&Play / pause"));
  play_action_->setCheckable(true);
  play_action_->setShortcut(Qt::Key_Space);
  play_action_->setShortcutContext(Qt::ApplicationShortcut);
  play_action_->setToolTip(tr("Run the fixed-step loop (Euler, 2.27) at the scene's dt (Space)"));
  connect(play_action_, &QAction::triggered, runner_, &SimRunner::setPlaying);
  connect(runner_, &SimRunner::playingChanged, play_action_, &QAction::setChecked);
  QAction* step = sim->addAction(tr("&Step"), runner_, &SimRunner::stepOnce);
  step->setShortcuts({QKeySequence(Qt::Key_S), QKeySequence(Qt::Key_Right)});
  step->setToolTip(tr("One control step of dt (S or Right)"));
  QAction* reset = sim->addAction(tr("&Reset"), runner_, &SimRunner::reset);
  reset->setShortcut(Qt::Key_R);
  reset->setToolTip(tr("Back to q0 at t = 0 (R)"));
  QAction* slower = sim->addAction(tr("Slower"), runner_, &SimRunner::slower);
  slower->setShortcut(Qt::Key_BracketLeft);
  QAction* faster = sim->addAction(tr("Faster"), runner_, &SimRunner::faster);
  faster->setShortcut(Qt::Key_BracketRight);
  slower->setToolTip(tr("Halve the simulation speed, down to 0.1x ([)"));
  faster->setToolTip(tr("Double the simulation speed, up to 10x (])"));
  for (QAction* a : {step, reset, slower, faster}) a->setShortcutContext(Qt::ApplicationShortcut);
  // At sim.duration: stop (finished; Play starts again), loop, or run on past it.
  sim->addSeparator();
  auto* ends = new QActionGroup(this);
  const std::pair<QString, SimRunner::EndMode> modes[] = {{tr("Stop at the duration"), SimRunner::EndMode::Stop},
                                                          {tr("Loop at the duration"), SimRunner::EndMode::Loop},
                                                          {tr("Run on past the duration"), SimRunner::EndMode::Continue}};
  for (const auto& [name, mode] : modes) {
    QAction* a = sim->addAction(name);
    a->setCheckable(true);
    a->setChecked(mode == runner_->endMode());
    a->setObjectName(QStringLiteral("endMode%1").arg(static_cast<int>(mode)));
    ends->addAction(a);
    connect(a, &QAction::triggered, this, [this, m = mode] { runner_->setEndMode(m); });
  }
  // Compare mode (issue 15): the scene's suggested comparisons, overrides of one's own, off.
  sim->addSeparator();
  compare_menu_ = sim->addMenu(tr("&Compare with"));
  compare_menu_->setToolTipsVisible(true);
  connect(compare_menu_, &QMenu::aboutToShow, this, &MainWindow::updateCompareMenu);
  updateCompareMenu();
  // Sweeps (issue 23): the dialog, and the scene's suggested sweeps one click away.
  QAction* sweep = sim->addAction(tr("S&weep..."), this, [this] { openSweep(); });
  sweep->setObjectName("sweepAction");
  sweep->setToolTip(tr("Run the scene for every value of one or two parameters, in parallel, and plot a quantity"));
  sweep_menu_ = sim->addMenu(tr("Suggested s&weeps"));
  sweep_menu_->setObjectName("sweepMenu");
  connect(sweep_menu_, &QMenu::aboutToShow, this, [this] {
    sweep_menu_->clear();
    const auto& sw = doc_->scene().sweeps;
    if (sw.empty()) sweep_menu_->addAction(tr("(none in this scene)"))->setEnabled(false);
    for (size_t i = 0; i < sw.size(); ++i)
      sweep_menu_->addAction(QString::fromStdString(sw[i].label), this, [this, i] { openSweep(static_cast<int>(i)); })
          ->setObjectName(QStringLiteral("sweepSuggestion%1").arg(i));
  });
  sim->setToolTipsVisible(true);
  tb->addAction(play_action_);
  tb->addAction(step);
  tb->addAction(reset);
  tb->addAction(slower);
  tb->addAction(faster);
  auto* speed = new QLabel(tr(" speed 1x "), this);
  speed->setToolTip(tr("Simulated seconds per wall second"));
  tb->addWidget(speed);
  connect(runner_, &SimRunner::speedChanged, speed, [speed](double s) { speed->setText(QString(" speed %1x ").arg(s)); });
}

void MainWindow::buildViewMenu() {
  QMenu* view = menuBar()->addMenu(tr("&View"));
  auto toggle = [this, view](const QString& name, bool Overlays::*m, const QString& tip) {
    QAction* a = view->addAction(name);
    a->setCheckable(true);
    a->setChecked(view_->overlays().*m);
    a->setToolTip(tip);
    connect(a, &QAction::toggled, this, [this, m](bool on) {
      view_->overlays().*m = on;
      view_->update();
      if (view_b_) view_b_->setOverlays(view_->overlays());
      view3d_->update();
    });
  };
  view->setToolTipsVisible(true);
  view3d_action_ = view->addAction(tr("&3D view"));
  view3d_action_->setCheckable(true);
  view3d_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_3));
  view3d_action_->setToolTip(tr("Shaded 3D view (orbit, pan, zoom; drag the target on the task plane)"));
  connect(view3d_action_, &QAction::toggled, this, &MainWindow::show3D);
  split_action_ = view->addAction(tr("Compare side by side"));
  split_action_->setObjectName("compareSplit");
  split_action_->setCheckable(true);
  split_action_->setEnabled(false);
  split_action_->setToolTip(tr("Compare mode: run A and run B in two views side by side instead of overlaid "
                               "(a drag in either moves both runs' targets and obstacles)"));
  connect(split_action_, &QAction::toggled, this, &MainWindow::setCompareSplit);
  connect(runner_, &SimRunner::comparisonChanged, this, [this] {
    split_action_->setEnabled(runner_->simB() != nullptr);
    if (!runner_->simB()) setCompareSplit(false);
  });
  view->addSeparator();
  toggle(tr("Grid"), &Overlays::grid, tr("Metres grid"));
  toggle(tr("Manipulability ellipses"), &Overlays::ellipses, tr("Velocity ellipses of J J^T per arm (3.18) and of J_R (4.7)"));
  toggle(tr("Joint limits"), &Overlays::limits, tr("Limit arcs, threshold zones q_T and activation w_i (5.9-5.11)"));
  toggle(tr("SNS saturation"), &Overlays::sns, tr("Saturated joints and the task scale s (3.21)"));
  toggle(tr("Obstacle distance"), &Overlays::obstacle, tr("Closest points, d_T zone (5.4-5.6), contacts"));
  toggle(tr("Relative manipulability r_i"), &Overlays::r_bars, tr("r_i per joint (6.2)"));
  toggle(tr("Self-motion ghosts"), &Overlays::ghosts, tr("Configurations along null(J_R)"));
  toggle(tr("Read-out"), &Overlays::hud, tr("Time, errors and degraded flags"));
  view->addSeparator();
  view->addAction(tr("Fit scene"), QKeySequence(Qt::Key_F), this, [this] {
    if (is3D())
      view3d_->fitScene();
    else
      view_->fitScene();
  });
  view->addAction(tr("Larger text"), QKeySequence::ZoomIn, this, [this] { setUiScale(ui_scale_ * 1.15); });
  view->addAction(tr("Smaller text"), QKeySequence::ZoomOut, this, [this] { setUiScale(ui_scale_ / 1.15); });
  view->addAction(tr("Normal text"), QKeySequence(Qt::CTRL | Qt::Key_0), this, [this] { setUiScale(1); });
  present_action_ = view->addAction(tr("&Presentation mode"));
  present_action_->setCheckable(true);
  present_action_->setShortcut(Qt::Key_F5);
  present_action_->setShortcutContext(Qt::ApplicationShortcut);
  present_action_->setToolTip(tr("Full screen for a projector: the scene view, larger text, the chosen docks "
                                 "floating; F5 or Esc leaves it and restores the layout"));
  connect(present_action_, &QAction::toggled, this, &MainWindow::setPresentation);
  auto* leave = new QAction(this);
  leave->setShortcut(Qt::Key_Escape);
  leave->setShortcutContext(Qt::WindowShortcut);
  connect(leave, &QAction::triggered, this, [this] { setPresentation(false); });
  addAction(leave);
  QMenu* keep = view->addMenu(tr("Presentation keeps"));
  connect(keep, &QMenu::aboutToShow, this, [this, keep] {
    keep->clear();
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
      QAction* a = keep->addAction(d->windowTitle());
      a->setCheckable(true);
      a->setChecked(present_docks_.contains(d->objectName()));
      connect(a, &QAction::toggled, this, [this, n = d->objectName()](bool on) {
        present_docks_.removeAll(n);
        if (on) present_docks_ << n;
      });
    }
  });
  view->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
}

void MainWindow::updatePresetsMenu() {
  presets_menu_->clear();
  const QStringList files = presetFiles();
  if (files.isEmpty()) presets_menu_->addAction(tr("(no scenes in %1)").arg(scenesDir()))->setEnabled(false);
  for (const QString& f : files)
    presets_menu_->addAction(QFileInfo(f).completeBaseName(), this, [this, f] { openAsked(f); })->setObjectName("preset:" + QFileInfo(f).completeBaseName());
}

void MainWindow::addRecent(const QString& path) {
  QSettings st;
  QStringList r = st.value("recentFiles").toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  r.removeAll(abs);
  r.prepend(abs);
  while (r.size() > 10) r.removeLast();
  st.setValue("recentFiles", r);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  const QStringList r = QSettings().value("recentFiles").toStringList();
  for (int i = 0; i < r.size(); ++i)
    recent_menu_->addAction(r[i], this, [this, f = r[i]] { openAsked(f); })->setObjectName(QString("recent%1").arg(i));
  recent_menu_->setEnabled(!r.isEmpty());
}

}  // namespace dal
