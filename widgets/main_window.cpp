#include "widgets/main_window.h"
#include "widgets/exercise_panel.h"
#include "widgets/parameter_panel.h"
#include "widgets/picture_dialog.h"
#include "widgets/sweep_dialog.h"

#include <QAbstractSpinBox>
#include <memory>
#include <QAction>
#include <QActionGroup>
#include <QComboBox>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QTextEdit>
#include <QApplication>
#include <QCloseEvent>
#include <QCoreApplication>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontMetrics>
#include <QInputDialog>
#include <QProxyStyle>
#include <QPushButton>
#include <QTabBar>
#include <QLabel>
#include <QMenuBar>
#include <QLocale>
#include <QMessageBox>
#include <QMimeData>
#include <QPainter>
#include <functional>
#include <QSaveFile>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStandardPaths>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QSvgGenerator>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>

#include "core/io/data_dirs.h"
#include "core/io/scene_io.h"
#include "core/io/atomic_file.h"
#include "core/io/urdf_io.h"

namespace dal {

namespace {

/// A text field the user is typing in: there Space, S, R, [ and ] are characters.
bool editingText(const QWidget* w) {
  if (const auto* e = qobject_cast<const QLineEdit*>(w))
    return !e->isReadOnly() && !qobject_cast<const QAbstractSpinBox*>(e->parentWidget());
  if (const auto* e = qobject_cast<const QTextEdit*>(w)) return !e->isReadOnly();
  if (const auto* e = qobject_cast<const QPlainTextEdit*>(w)) return !e->isReadOnly();
  return false;
}

/// A control a wheel turn would change: only when it has the focus (a wheel turn while
/// scrolling a dock switched Redundancy from "Per arm" to "Coupled" under the pointer).
QWidget* wheelControl(QObject* o) {
  for (auto* w = qobject_cast<QWidget*>(o); w; w = w->parentWidget()) {
    if (qobject_cast<QComboBox*>(w) || qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QAbstractSlider*>(w))
      return qobject_cast<QScrollBar*>(w) ? nullptr : w;
    if (w->isWindow()) break;
  }
  return nullptr;
}

/// The style of the dock areas' tab bars: the application's, with half its room beside a
/// tab's text (Fusion gives 12 px a side). At 1280x800 the right column's five tabs (Null
/// space, Equations, Lesson, Exercises, Replay: 259 px of text) need 379 px with the full
/// room and got 360: every title was elided ("Null sp...", issue 24.3). One for all windows,
/// owned by the application (a widget's style is not owned by the widget).
QStyle* dockTabStyle() {
  class DockTabStyle : public QProxyStyle {
   public:
    int pixelMetric(PixelMetric m, const QStyleOption* o, const QWidget* w) const override {
      const int v = QProxyStyle::pixelMetric(m, o, w);
      return m == PM_TabBarTabHSpace ? v / 2 : v;
    }
  };
  static QPointer<QStyle> style;
  if (!style) {
    style = new DockTabStyle;  // no base style: one of the application style's kind
    style->setParent(qApp);
  }
  return style;
}

}  // namespace

void MainWindow::childEvent(QChildEvent* e) {
  // Polished: constructed whole, so it is known to be a tab bar.
  if (e->type() == QEvent::ChildPolished)
    if (auto* bar = qobject_cast<QTabBar*>(e->child()); bar && bar->style() != dockTabStyle()) bar->setStyle(dockTabStyle());
  QMainWindow::childEvent(e);
}

bool MainWindow::eventFilter(QObject* o, QEvent* e) {
  if (e->type() == QEvent::Wheel) {
    QWidget* c = wheelControl(o);
    if (c && c->window() == this && !c->hasFocus()) {
      // Hand the turn to the scroll area around the control (the dock scrolls), not to it.
      for (QWidget* p = c->parentWidget(); p; p = p->parentWidget())
        if (auto* sa = qobject_cast<QAbstractScrollArea*>(p)) {
          QCoreApplication::sendEvent(sa->verticalScrollBar(), e);
          break;
        }
      return true;
    }
  } else if (e->type() == QEvent::ShortcutOverride) {
    // The simulation keys work whichever control has the focus: a control that claims the
    // key (a combo box, a spin box, a table) is not asked, unless the user is typing text.
    auto* ke = static_cast<QKeyEvent*>(e);
    QWidget* w = qobject_cast<QWidget*>(o);
    static const int keys[] = {Qt::Key_Space, Qt::Key_S, Qt::Key_R, Qt::Key_BracketLeft, Qt::Key_BracketRight};
    if (w && w->window() == this && (ke->modifiers() & ~Qt::KeypadModifier) == Qt::NoModifier &&
        std::find(std::begin(keys), std::end(keys), ke->key()) != std::end(keys) && !editingText(w)) {
      e->ignore();
      return true;
    }
  }
  return QMainWindow::eventFilter(o, e);
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  doc_ = new Document(this);
  // Autosave for crash recovery, to this window's own file; it goes once the scene is
  // saved, reloaded or closed (loading touches no other window's file).
  autosave_ = std::make_unique<Autosave>();
  auto* autosave = new QTimer(this);
  connect(autosave, &QTimer::timeout, this, [this]() { autosaveNow(); });
  autosave->start(3000);
  connect(doc_, &Document::fileChanged, this, [this]() {
    if (!doc_->isModified()) autosave_->remove();
  });
  runner_ = new SimRunner(doc_, this);
  view_ = new SceneView(doc_, runner_, this);
  view3d_ = new View3D(doc_, runner_, this);
  view3d_->setOverlays(&view_->overlays());  // one set of switches for both views
  central_ = new QStackedWidget(this);
  split_ = new QSplitter(Qt::Horizontal, this);
  split_->setChildrenCollapsible(false);
  split_->addWidget(view_);
  central_->addWidget(split_);
  central_->addWidget(view3d_);
  setCentralWidget(central_);
  setAcceptDrops(true);
  connect(view_, &SceneView::frameDrawn, this, &MainWindow::frameDrawn);
  connect(view3d_, &View3D::frameDrawn, this, &MainWindow::frameDrawn);
  base_font_ = QApplication::font();
  base_font_pt_ = base_font_.pointSizeF() > 0 ? base_font_.pointSizeF() : 9;

  // Every dock scrolls: its content's minimum size (larger with the text scale) then bounds
  // the scroll area's, not the window's, which must fit 1024x600 at 1x and 1280x720 at the
  // largest text (issue 18).
  auto dock = [this](const QString& title, QWidget* w, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);
    auto* sa = new QScrollArea(d);
    sa->setWidget(w);
    sa->setWidgetResizable(true);
    sa->setFrameShape(QFrame::NoFrame);
    d->setWidget(sa);
    addDockWidget(area, d);
    return d;
  };
  tasks_ = new TaskPanel(doc_);
  controller_ = new ControllerPanel(doc_);
  faults_ = new FaultPanel(doc_, runner_);
  null_ = new NullSpacePanel(doc_, runner_, view_);
  plots_ = new PlotsPanel(doc_, runner_);
  lesson_ = new LessonPanel(doc_);
  connect(lesson_, &LessonPanel::compareRequested, this, [this](int i) {
    const auto& cs = doc_->scene().comparisons;
    if (i >= 0 && i < static_cast<int>(cs.size())) compareWith(cs[i]);
  });
  connect(lesson_, &LessonPanel::sweepRequested, this, [this](int i) { openSweep(i); });
  connect(lesson_, &LessonPanel::timeRequested, runner_, &SimRunner::showTime);
  connect(lesson_, &LessonPanel::sceneRequested, this, [this](const QString& name) {
    openAsked(scenesDir() + "/" + name + ".json");
  });
  joints_ = new JointTablePanel(doc_, runner_);
  sns_ = new SnsIterationsPanel(doc_, runner_);
  replay_ = new ReplayPanel(view3d_);
  auto* dTasks = dock(tr("Task stack"), tasks_, Qt::LeftDockWidgetArea);
  auto* dCtl = dock(tr("Controller"), controller_, Qt::LeftDockWidgetArea);
  auto* dFault = dock(tr("Faults"), faults_, Qt::LeftDockWidgetArea);
  params_ = new ParameterPanel(doc_);
  auto* dParams = dock(tr("Parameters"), params_, Qt::LeftDockWidgetArea);
  auto* dNull = dock(tr("Null space"), null_, Qt::RightDockWidgetArea);
  equations_ = new EquationsPanel(doc_, runner_);
  auto* dEquations = dock(tr("Equations"), equations_, Qt::RightDockWidgetArea);
  // A level chosen in the null-space table is the level the equations write out.
  connect(null_->levelTable(), &QTableWidget::currentCellChanged, this, [this](int row) {
    if (!runner_->comparison()) equations_->setLevel(row);
  });
  // Shown, the dock widens to its matrices (n columns of numbers), at most 40 % of the
  // window: a matrix cut at the dock's edge would hide the joints a student asks about.
  auto fitEquations = [this, dEquations] {
    // A tab behind another stays "visible", moved off the window: only the shown tab widens
    // (compare mode's rebuild widened the Null space tab to 468 px, squeezing the split halves).
    if (!equations_->isVisible() || dEquations->visibleRegion().isEmpty()) return;
    const int want = std::min(equations_->preferredWidth() + 24, width() * 2 / 5);
    if (dEquations->width() < want) resizeDocks({dEquations}, {want}, Qt::Horizontal);
  };
  connect(dEquations, &QDockWidget::visibilityChanged, this, [this, fitEquations](bool on) {
    if (on) QTimer::singleShot(0, this, fitEquations);
  });
  connect(runner_, &SimRunner::sceneRebuilt, this, fitEquations);
  auto* dLesson = dock(tr("Lesson"), lesson_, Qt::RightDockWidgetArea);
  exercises_ = new ExercisePanel(doc_, runner_);
  auto* dExercises = dock(tr("Exercises"), exercises_, Qt::RightDockWidgetArea);
  auto* dPlots = dock(tr("Plots"), plots_, Qt::BottomDockWidgetArea);
  auto* dReplay = dock(tr("Replay"), replay_, Qt::RightDockWidgetArea);
  auto* dJoints = dock(tr("Joints"), joints_, Qt::BottomDockWidgetArea);
  auto* dSns = dock(tr("SNS iterations"), sns_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(dPlots, dJoints);
  tabifyDockWidget(dJoints, dSns);
  dPlots->raise();
  tabifyDockWidget(dCtl, dFault);
  tabifyDockWidget(dFault, dParams);
  dCtl->raise();
  tabifyDockWidget(dNull, dEquations);
  tabifyDockWidget(dEquations, dLesson);
  tabifyDockWidget(dLesson, dExercises);
  tabifyDockWidget(dExercises, dReplay);
  dNull->raise();
  // The task stack shows every task unscrolled: a scene with more tasks than its dock holds
  // (the sandbox's fourth was half hidden behind the table's scroll bar at 1280x800) takes
  // the height from the docks below it, which scroll.
  auto fitTasks = [this, dTasks] {
    const int over = tasks_->preferredHeight() - tasks_->height();
    if (over <= 0 || !dTasks->isVisible() || dTasks->isFloating() || presenting_) return;
    // Given alone, resizeDocks spreads the change over the column by weight (+7 of +12 px):
    // the dock shown below gives exactly what the task stack takes.
    QList<QDockWidget*> docks{dTasks};
    QList<int> heights{dTasks->height() + over};
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d != dTasks && !d->isFloating() && dockWidgetArea(d) == dockWidgetArea(dTasks) && !d->visibleRegion().isEmpty() &&
          d->y() > dTasks->y()) {
        docks << d, heights << std::max(d->minimumSizeHint().height(), d->height() - over);
        break;
      }
    resizeDocks(docks, heights, Qt::Vertical);
  };
  connect(doc_, &Document::changed, this, [this, fitTasks](Document::Changes c) {
    if (c & Document::Tasks) QTimer::singleShot(0, this, fitTasks);
  });
  // 360 px: the level table's six columns with "2: Orientation" unbroken (issue 24.3).
  resizeDocks({dTasks, dNull}, {300, 360}, Qt::Horizontal);
  resizeDocks({dPlots}, {240}, Qt::Vertical);

  frame_label_ = new QLabel(this);
  fitFrameLabel();
  status_label_ = new QLabel(this);
  // A long message is cut, never widens the window.
  status_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  status_label_->setMinimumWidth(1);
  statusBar()->addWidget(status_label_, 1);
  statusBar()->addPermanentWidget(frame_label_);
  connect(view_, &SceneView::status, status_label_, &QLabel::setText);
  connect(runner_, &SimRunner::editRefused, this, [this](const QString& why) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(why), 6000);
  });
  // Status: smoothed paint time, refreshed at 2 Hz (a label changing every frame would
  // repaint and flush the status bar on every frame).
  auto* status_timer = new QTimer(this);
  connect(status_timer, &QTimer::timeout, this, [this] {
    const auto& ft = is3D() ? view3d_->frameTimes() : view_->frameTimes();
    if (ft.empty()) return;
    double sum = 0;
    const size_t n = std::min<size_t>(ft.size(), 30);
    for (size_t i = ft.size() - n; i < ft.size(); ++i) sum += ft[i];
    frame_label_->setText(tr("paint %1 ms | plots %2 ms").arg(sum / n, 0, 'f', 1).arg(plots_->lastRefreshMs(), 0, 'f', 1));
  });
  status_timer->start(500);
  connect(doc_, &Document::fileChanged, this, &MainWindow::updateTitle);
  // A new scene shows in the view of its space (spatial robots in 3D, planar arms in 2D).
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything && !replay_->active()) show3D(doc_->scene().space() == Space::Spatial);
  });
  connect(replay_, &ReplayPanel::started, this, [this, dReplay] {
    dReplay->show();
    dReplay->raise();
    show3D(true);
  });
  connect(replay_, &ReplayPanel::stopped, this, [this] { show3D(doc_->scene().space() == Space::Spatial); });
  connect(doc_->undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
  buildMenus();
  qApp->installEventFilter(this);
  QSettings st;
  restoreGeometry(st.value("window/geometry").toByteArray());
  updateTitle();
}

MainWindow::~MainWindow() = default;  // the autosave's lock goes, its file stays

QString MainWindow::defaultScene() {
  const QString sandbox = scenesDir() + "/sandbox.json";
  if (QFileInfo::exists(sandbox) || presetFiles().isEmpty()) return sandbox;
  return presetFiles().first();
}

void MainWindow::start(const QString& scene, bool ask) {
  openFile(scene.isEmpty() ? defaultScene() : scene);
  offerRecovery(ask);
}

QString MainWindow::scenesDir() { return QString::fromStdString(dal::scenesDir()); }

namespace {
bool inShippedScenes(const QString& dir) {
  return QDir(dir).canonicalPath() == QDir(MainWindow::scenesDir()).canonicalPath();
}
}  // namespace

QString MainWindow::userScenesDir() {
  // A preset saved back into scenes/ would be overwritten by the next install, and a student's
  // edits would mix with the shipped presets: the user's scenes get a folder of their own.
  const QString last = QSettings().value("scenes/userDir").toString();
  if (!last.isEmpty() && QDir(last).exists() && !inShippedScenes(last)) return last;
  const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  const QString d = (docs.isEmpty() ? QDir::homePath() : docs) + "/DualArmLab";
  QDir().mkpath(d);
  return d;
}

QString MainWindow::saveAsStartPath() const {
  const QString name = doc_->filePath().isEmpty() ? QStringLiteral("scene.json") : QFileInfo(doc_->filePath()).fileName();
  return userScenesDir() + "/" + name;
}

QStringList MainWindow::presetFiles() {
  QStringList out;
  const QDir d(scenesDir());
  for (const QString& f : d.entryList({"*.json"}, QDir::Files, QDir::Name)) out << d.filePath(f);
  return out;
}

// Asks whether to go on without the URDF visuals listed (their links drawn as cylinders).
static bool offerToSkipVisuals(QWidget* parent, const QString& what, const std::vector<std::string>& skipped) {
  QStringList items;
  for (const std::string& v : skipped) items << QString::fromStdString(v);
  QMessageBox box(QMessageBox::Question, QObject::tr("Unreadable visuals"),
                  QObject::tr("%n visual(s) of %1 cannot be read. Go on without them? Their links are drawn as "
                              "plain cylinders; the kinematics are unchanged.", nullptr, int(skipped.size())).arg(what),
                  QMessageBox::Cancel, parent);
  box.setDetailedText(items.join("\n\n"));
  QPushButton* go = box.addButton(QObject::tr("Go on without them"), QMessageBox::AcceptRole);
  box.exec();
  return box.clickedButton() == go;
}

bool MainWindow::openFile(const QString& path, QString* error) {
  try {
    runner_->setPlaying(false);
    doc_->load(path);
    addRecent(path);
    return true;
  } catch (const std::exception& e) {
    const QString msg = QString::fromStdString(e.what());
    // A URDF arm whose meshes cannot be read: offered to go on without them (not when a
    // caller collects the error instead of a user being asked).
    if (!error) {
      try {
        nlohmann::json j = parseSceneText(readFile(path.toStdString(), kMaxSceneBytes), path.toStdString());
        skipUnreadableVisuals(j);
        const LoadResult lr = parseSceneJson(j, path.toStdString());
        if (!lr.skipped_visuals.empty() && offerToSkipVisuals(this, QFileInfo(path).fileName(), lr.skipped_visuals)) {
          doc_->setScene(lr.scene, path);
          addRecent(path);
          return true;
        }
        if (!lr.skipped_visuals.empty()) return false;  // the user said no: the current scene is kept
      } catch (const std::exception&) {
        // Not only visuals: the first error is the one to show.
      }
    }
    if (error) *error = msg;
    QMessageBox::critical(this, tr("Cannot open scene"),
                          tr("Could not open %1:\n\n%2\n\nThe current scene is kept.").arg(QDir::toNativeSeparators(path), msg));
    return false;
  }
}

// File > Import robot (URDF): the core builds the whole new scene first, so a bad file
// changes nothing; the import is one undoable edit (or a new document for a new pair).
void MainWindow::importRobot() {
  // Starts where the shipped robot files are (the cwd means nothing to a student).
  const QString f = QFileDialog::getOpenFileName(this, tr("Import robot"), QString::fromStdString(robotsDir()),
                                                 tr("URDF (*.urdf)"));
  if (f.isEmpty()) return;
  try {
    const UrdfSummary sum = summarizeUrdf(f.toStdString());
    UrdfChain chain;
    if (sum.arm_tips.size() > 1) {
      QStringList tips;
      for (const auto& t : sum.arm_tips) tips << QString::fromStdString(t);
      bool ok = false;
      const QString tip = QInputDialog::getItem(this, tr("Import robot"), tr("%1 has several arms; tip link:")
                                                .arg(QString::fromStdString(sum.robot)), tips, 0, false, &ok);
      if (!ok) return;
      chain.tip = tip.toStdString();
    }
    QMessageBox box(QMessageBox::Question, tr("Import robot"),
                    tr("Use %1 as arm B of the current scene (a planar sub-chain in a planar scene), "
                       "or make a new scene of two of them?").arg(QFileInfo(f).fileName()), QMessageBox::Cancel, this);
    QPushButton* add = box.addButton(tr("Arm B of this scene"), QMessageBox::AcceptRole);
    QPushButton* pair = box.addButton(tr("New two-arm scene"), QMessageBox::AcceptRole);
    box.exec();
    if (box.clickedButton() != add && box.clickedButton() != pair) return;
    const bool new_pair = box.clickedButton() == pair;
    // A new pair replaces the document (arm B is an undoable edit of it).
    if (new_pair && !confirmDiscard()) return;
    runner_->setPlaying(false);
    Scene s;
    try {
      s = sceneWithUrdfArm(doc_->scene(), f.toStdString(), chain, new_pair);
    } catch (const UnreadableVisualError&) {
      UrdfReport report;
      s = sceneWithUrdfArm(doc_->scene(), f.toStdString(), chain, new_pair, {.skip_unreadable_visuals = true}, &report);
      if (!offerToSkipVisuals(this, QFileInfo(f).fileName(), report.skipped_visuals)) return;
    }
    if (new_pair) doc_->setScene(s, QString());
    else doc_->edit(s, Document::Everything, tr("import %1").arg(QFileInfo(f).fileName()));
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot import robot"),
                          tr("Could not import %1:\n\n%2\n\nThe scene is unchanged.")
                              .arg(QDir::toNativeSeparators(f), QString::fromStdString(e.what())));
  }
}

bool MainWindow::saveFile(const QString& path) {
  try {
    doc_->save(path);
    addRecent(path);
    const QString dir = QFileInfo(path).absolutePath();
    if (!inShippedScenes(dir)) QSettings().setValue("scenes/userDir", dir);  // Save As starts here next time
    return true;
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot save scene"),
                          tr("Could not save %1:\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(e.what())));
    return false;
  }
}

bool MainWindow::exportScene(const QString& path) {
  if (is3D()) {
    if (path.endsWith(".svg", Qt::CaseInsensitive)) return false;  // shaded GL has no vector form
    const QImage img = view3d_->grabFramebuffer();
    return !img.isNull() && img.save(path);
  }
  // Split: both halves side by side, as on screen (each names its run in its legend).
  std::vector<SceneView*> views{view_};
  if (compareSplit()) views.push_back(view_b_);
  QSize size(0, 0);
  for (SceneView* v : views) size = QSize(size.width() + v->width(), std::max(size.height(), v->height()));
  auto paintAll = [&](QPainter& p, const std::function<void(QPainter&, SceneView*)>& one) {
    int x = 0;
    for (SceneView* v : views) {
      p.save();
      p.translate(x, 0);
      p.setClipRect(v->rect());
      one(p, v);
      p.restore();
      if (x > 0) {
        p.setPen(QPen(QColor(120, 120, 120), 1));
        p.drawLine(QPointF(x + 0.5, 0), QPointF(x + 0.5, size.height()));
      }
      x += v->width();
    }
  };
  if (path.endsWith(".svg", Qt::CaseInsensitive)) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(windowTitle());
    QPainter p(&gen);
    if (!p.isActive()) return false;
    paintAll(p, [](QPainter& q, SceneView* v) { v->paintScene(q); });
    return p.end();
  }
  const qreal dpr = view_->devicePixelRatioF();  // the frames' own resolution
  QImage img(size * dpr, QImage::Format_RGB32);
  img.setDevicePixelRatio(dpr);
  img.fill(Qt::white);
  bool ok = true;
  {
    QPainter p(&img);
    paintAll(p, [&ok](QPainter& q, SceneView* v) {
      const QImage frame = v->grabFramebuffer();
      ok = ok && !frame.isNull();
      q.drawImage(QRect(QPoint(0, 0), v->size()), frame);
    });
  }
  return ok && img.save(path);
}

QImage MainWindow::grabWindowImage() {
  // QWidget::grab paints the widgets only; the scene view is a GL window of its own, so its
  // frame is laid over the place it occupies.
  QImage img = grab().toImage();
  std::vector<GlHost*> views{is3D() ? static_cast<GlHost*>(view3d_) : static_cast<GlHost*>(view_)};
  if (!is3D() && compareSplit()) views.push_back(view_b_);
  QPainter p(&img);
  for (GlHost* v : views) {
    const QImage frame = v->grabFramebuffer();
    if (!frame.isNull()) p.drawImage(QRect(v->mapTo(this, QPoint(0, 0)), v->size()), frame);
  }
  p.end();
  return img;
}

bool MainWindow::exportPlot(int i, const QString& path) {
  PlotChart* c = plots_->chart(i);
  plots_->refresh();
  if (path.endsWith(".csv", Qt::CaseInsensitive)) {
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return false;
    f.write(c->csv().toUtf8());
    return f.commit();
  }
  if (path.endsWith(".svg", Qt::CaseInsensitive)) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(c->size());
    gen.setViewBox(QRect(QPoint(0, 0), c->size()));
    QPainter p(&gen);
    if (!p.isActive()) return false;
    c->render(&p);
    return p.end();
  }
  return c->grab().save(path);
}

void MainWindow::fitFrameLabel() {
  // Fixed size: a label whose text changes re-lays out the status bar and the window, which
  // repaints the dock separators too.
  const QFontMetrics fm(QApplication::font());
  const QString widest = tr("paint %1 ms | plots %2 ms").arg(888.8, 0, 'f', 1).arg(888.8, 0, 'f', 1);
  frame_label_->setFixedSize(fm.horizontalAdvance(widest) + 8, fm.height() + 2);
}

void MainWindow::show3D(bool on) {
  central_->setCurrentWidget(on ? static_cast<QWidget*>(view3d_) : static_cast<QWidget*>(split_));
  if (view3d_action_) {
    const QSignalBlocker b(view3d_action_);
    view3d_action_->setChecked(on);
  }
}

bool MainWindow::is3D() const { return central_->currentWidget() == view3d_; }

void MainWindow::setCompareSplit(bool on) {
  on = on && runner_->simB();
  if (on && !view_b_) {
    view_b_ = new SceneView(doc_, runner_, split_);
    view_b_->setShows(SceneView::Shows::RunB);
    connect(view_b_, &SceneView::status, status_label_, &QLabel::setText);
    // One region in both halves: a pan or zoom in either is done in the other.
    connect(view_, &SceneView::regionChanged, view_b_, [this] {
      if (view_b_->isVisible()) view_b_->setRegion(view_->centre(), view_->pixelsPerMetre());
    });
    connect(view_b_, &SceneView::regionChanged, view_, [this] {
      if (view_b_->isVisible()) view_->setRegion(view_b_->centre(), view_b_->pixelsPerMetre());
    });
  }
  if (view_b_) {
    view_b_->setOverlays(view_->overlays());
    view_b_->setFontScale(ui_scale_);
    view_b_->setVisible(on);
  }
  view_->setShows(on ? SceneView::Shows::RunA : SceneView::Shows::Overlay);
  if (split_action_) {
    const QSignalBlocker b(split_action_);
    split_action_->setChecked(on);
  }
  // Side by side each half may be narrower than a lone view: the window's 1280 px then keep
  // the left docks at their width (Task stack, Controller read whole, issue 24.3).
  for (SceneView* v : {view_, view_b_})
    if (v) v->setMinimumWidth(on ? 240 : 320);
  if (on) {
    const int half = std::max(1, split_->width() / 2);
    split_->setSizes({half, half});
  }
  // Each half fits the scene at its new width (after the splitter lays them out), so both
  // show the same region at the same scale.
  QTimer::singleShot(0, this, [this] {
    view_->fitScene(presenting_);
    if (view_b_ && view_b_->isVisible()) view_b_->fitScene(presenting_), view_b_->setKeepFitted(presenting_);
  });
}

bool MainWindow::compareSplit() const { return view_b_ && view_b_->isVisible(); }

ExportDialog* MainWindow::openExportDialog(bool exec) {
  runner_->setPlaying(false);
  auto* d = new ExportDialog(doc_->scene(), this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &ExportDialog::exported, this, [this](const QString& path) {
    statusBar()->showMessage(tr("Exported %1").arg(QDir::toNativeSeparators(path)), 8000);
  });
  if (exec)
    d->exec();
  else
    d->show();
  return exec ? nullptr : d;
}

void MainWindow::setUiScale(double s) {
  const double before = ui_scale_;
  ui_scale_ = std::clamp(s, 0.6, 5.0);  // 5: presentation on a 2160-line screen
  // Larger text widens the docks' contents and so the docks; back at 1x they return to
  // the sizes they had there (and the window to its size, if the text grew it).
  if (before == 1 && ui_scale_ != 1) {
    normal_docks_.clear();
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->isVisible() && !d->isFloating()) normal_docks_.push_back({d, d->size()});
    normal_window_ = size();
  }
  // Scale 1 is the font the window started with, exactly (a point size set on a font given
  // in pixels is not the same font, and the docks came back a few pixels off).
  QFont f = base_font_;
  if (ui_scale_ != 1) f.setPointSizeF(base_font_pt_ * ui_scale_);
  QApplication::setFont(f);
  fitFrameLabel();
  view_->setFontScale(ui_scale_);
  if (view_b_) view_b_->setFontScale(ui_scale_);
  view3d_->setFontScale(ui_scale_);
  plots_->setFontScale(ui_scale_);
  if (ui_scale_ == 1 && !normal_docks_.empty()) restoreNormalDocks();
}

void MainWindow::restoreNormalDocks() {
  // After the font change has been laid out (the new minimum sizes are known).
  QTimer::singleShot(0, this, [this] {
    if (ui_scale_ != 1) return;
    if (!(windowState() & (Qt::WindowMaximized | Qt::WindowFullScreen)) && size() != normal_window_)
      resize(normal_window_);
    QList<QDockWidget*> h, v;
    QList<int> w, ht;
    for (const auto& [d, sz] : normal_docks_) {
      if (!d || !d->isVisible()) continue;
      const Qt::DockWidgetArea a = dockWidgetArea(d);
      if (a == Qt::LeftDockWidgetArea || a == Qt::RightDockWidgetArea) h << d, w << sz.width();
      else v << d, ht << sz.height();
    }
    resizeDocks(h, w, Qt::Horizontal);
    resizeDocks(v, ht, Qt::Vertical);
    normal_docks_.clear();
  });
}

double MainWindow::presentationScale() const {
  const QScreen* scr = screen();
  const double lines = scr ? scr->geometry().height() : 1080;
  // The smallest text of the window at scale 1: the plots' tick labels and legends, 7 pt.
  const double smallest_px = kSmallestTextPt * logicalDpiY() / 72.0;
  return std::max(ui_scale_, kPresentTextPx * lines / 1080 / smallest_px);
}

void MainWindow::setPresentation(bool on) {
  if (on == presenting_) return;
  presenting_ = on;
  if (present_action_) {
    const QSignalBlocker b(present_action_);
    present_action_->setChecked(on);
  }
  if (on) {
    saved_state_ = saveState();
    saved_geometry_ = saveGeometry();
    saved_rect_ = geometry();
    saved_window_state_ = windowState();
    saved_scale_ = ui_scale_;
    saved_status_visible_ = statusBar()->isVisible();
    // Hiding docks and changing the text moves tables' current cells (a hidden table that
    // is shown again picks its first row): what was picked is put back on leaving.
    saved_picks_.clear();
    for (QTableWidget* t : findChildren<QTableWidget*>()) {
      TablePick k{t, t->currentRow(), t->currentColumn(), {}};
      for (const QModelIndex& i : t->selectionModel()->selectedRows()) k.selected << i.row();
      saved_picks_.push_back(k);
    }
    saved_raised_.clear();
    saved_dock_rects_.clear();
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->isVisible()) {
        saved_raised_.emplace_back(d);
        if (!d->visibleRegion().isEmpty()) saved_dock_rects_.emplace_back(d, d->geometry());
      }
    saved_centre_ = view_->centre();
    saved_ppm_ = view_->pixelsPerMetre();
    const double scale = presentationScale();
    // The kept docks stay docked along the bottom, a third of the screen high: the scene
    // view above them is all scene, nothing floats over it.
    QList<QDockWidget*> kept;
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
      if (!present_docks_.contains(d->objectName())) {
        d->hide();
        continue;
      }
      d->setFloating(false);
      addDockWidget(Qt::BottomDockWidgetArea, d);
      // No title bar: its small print is of no use to the room (F5 gives it back).
      if (!d->titleBarWidget()) d->setTitleBarWidget(new QWidget(d));
      d->show();
      kept << d;
    }
    statusBar()->hide();
    showFullScreen();
    setUiScale(scale);
    view_->setHudEmphasis(true);
    if (view_b_) view_b_->setHudEmphasis(true);
    view_->setKeepFitted(true);
    if (view_b_ && view_b_->isVisible()) view_b_->setKeepFitted(true);
    // Without a window manager nothing acts on the full-screen request: take the screen.
    const QRect scr = screen() ? screen()->geometry() : geometry();
    if (geometry() != scr) setGeometry(scr);
    QTimer::singleShot(0, this, [this, kept, scr] {
      if (!presenting_) return;
      if (geometry() != scr) setGeometry(scr);
      if (!kept.isEmpty()) resizeDocks({kept.front()}, {scr.height() / 3}, Qt::Vertical);

    });
  } else {
    view_->setHudEmphasis(false);
    view_->setKeepFitted(false);
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (QWidget* bar = d->titleBarWidget()) {
        d->setTitleBarWidget(nullptr);
        delete bar;
      }
    if (view_b_) view_b_->setHudEmphasis(false), view_b_->setKeepFitted(false);
    setUiScale(saved_scale_);
    statusBar()->setVisible(saved_status_visible_);
    setWindowState(saved_window_state_);
    restoreGeometry(saved_geometry_);
    restoreState(saved_state_);
    restorePicks();
    // The window server confirms the old size after leaving full screen some time after Qt
    // asks for it, and docks restored in between come back a few pixels off: check again
    // until the window and the docks are as they were (a few ticks; then it gives up).
    // Done when the window and every dock shown before are back at their pixels for a few
    // ticks in a row (a late layout pass can still move a dock after the first match).
    auto tries = std::make_shared<int>(0), steady = std::make_shared<int>(0);
    auto* settle = new QTimer(this);
    settle->setInterval(30);
    connect(settle, &QTimer::timeout, this, [this, settle, tries, steady] {
      const bool normal = !(saved_window_state_ & (Qt::WindowMaximized | Qt::WindowFullScreen));
      bool docks_back = true;
      for (const auto& [d, r] : saved_dock_rects_)
        if (d && d->geometry() != r) docks_back = false;
      if (presenting_ || ++*tries > 60) {
        settle->deleteLater();
      } else if (normal && geometry() != saved_rect_) {
        *steady = 0;
        setGeometry(saved_rect_);
      } else if (saveState() != saved_state_ || !docks_back) {
        *steady = 0;
        restoreState(saved_state_);
        restorePicks();
      } else if (++*steady >= 3) {
        restorePicks();
        if (saved_ppm_ > 0) view_->setRegion(saved_centre_, saved_ppm_);
        settle->deleteLater();
      }
    });
    settle->start();
  }
}

void MainWindow::restorePicks() {
  for (const TablePick& k : saved_picks_) {
    if (!k.table) continue;
    const QSignalBlocker b(k.table);
    k.table->setCurrentCell(k.row, k.column);
    k.table->clearSelection();
    for (int r : k.selected) k.table->selectRow(r);
    if (k.selected.isEmpty() && k.row >= 0) k.table->setCurrentCell(k.row, k.column, QItemSelectionModel::NoUpdate);
  }
  for (const QPointer<QDockWidget>& d : saved_raised_)
    if (d) d->raise();
}

void MainWindow::buildMenus() {
  // ---- File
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

  // ---- Edit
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

  // ---- Simulation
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

  // ---- View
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

void MainWindow::updateCompareMenu() {
  compare_menu_->clear();
  const Scene& s = doc_->scene();
  for (size_t i = 0; i < s.comparisons.size(); ++i) {
    const Comparison c = s.comparisons[i];
    QAction* a = compare_menu_->addAction(QString::fromStdString(c.label), this, [this, c] { compareWith(c); });
    a->setToolTip(QString::fromStdString(overridesLabel(c.set)));
    a->setObjectName(QStringLiteral("compare%1").arg(i));
    // An edit can take away what a comparison sets (a target drag leaves one waypoint):
    // such an entry is shown, disabled, with the reason.
    if (const std::string why = comparisonProblem(s, c); !why.empty()) {
      a->setEnabled(false);
      a->setToolTip(tr("Cannot run on the scene as it is now: %1").arg(QString::fromStdString(why)));
    }
  }
  if (!s.comparisons.empty()) compare_menu_->addSeparator();
  QAction* own = compare_menu_->addAction(tr("Other overrides..."), this, [this] {
    bool ok = false;
    const QString text = QInputDialog::getText(
        this, tr("Compare with"),
        tr("Run B: this scene with the values below (paths as in headless --set), separated by ';'\n"
           "e.g. controller.solver=pinv; tasks[2].enabled=false"),
        QLineEdit::Normal, {}, &ok);
    if (!ok || text.trimmed().isEmpty()) return;
    QString why;
    if (const auto c = parseOverrides(text, &why)) compareWith(*c);
    else statusBar()->showMessage(tr("Compare: %1").arg(why), 8000);
  });
  own->setObjectName("compareOther");
  QAction* off = compare_menu_->addAction(tr("Stop comparing"), runner_, &SimRunner::stopComparing);
  off->setObjectName("compareOff");
  off->setEnabled(runner_->comparison() != nullptr);
}

std::optional<Comparison> MainWindow::parseOverrides(const QString& text, QString* error) {
  Comparison c;
  for (const QString& part : text.split(';', Qt::SkipEmptyParts)) {
    const QString p = part.trimmed();
    const int eq = p.indexOf('=');
    if (eq <= 0) {
      if (error) *error = tr("'%1' is not PATH=VALUE").arg(p);
      return std::nullopt;
    }
    c.set.emplace_back(p.left(eq).trimmed().toStdString(), p.mid(eq + 1).trimmed().toStdString());
  }
  if (c.set.empty()) {
    if (error) *error = tr("no PATH=VALUE given");
    return std::nullopt;
  }
  c.label = overridesLabel(c.set);
  return c;
}

SweepDialog* MainWindow::openSweep(int suggestion) {
  if (!sweep_) {
    sweep_ = new SweepDialog(doc_, this);
    connect(sweep_, &SweepDialog::openRun, this, [this](const Comparison& c) { compareWith(c); });
    // 30 frames a second while a sweep runs: the window stays live, the cores go to the runs.
    connect(sweep_, &SweepDialog::sweepStarted, this, [this] {
      runner_->setTickInterval(33);
      runner_->setPanelInterval(300);
    });
    connect(sweep_, &SweepDialog::sweepFinished, this, [this] {
      runner_->setTickInterval(10);
      runner_->setPanelInterval(SimRunner::kPanelIntervalMs);
    });
  }
  if (!sweep_->running()) sweep_->refreshScene();
  sweep_->show();
  sweep_->raise();
  sweep_->activateWindow();
  if (suggestion >= 0 && !sweep_->running()) {
    sweep_->useSuggestion(suggestion);
    sweep_->start();
  }
  return sweep_;
}

bool MainWindow::compareWith(const Comparison& c) {
  if (!runner_->setComparison(c)) return false;  // the reason went to the status bar
  statusBar()->showMessage(tr("Comparing: A is the scene, %1; both restart at t = 0").arg(runner_->labelB()), 8000);
  return true;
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

void MainWindow::updateTitle() {
  const Scene& s = doc_->scene();
  const QString name = doc_->filePath().isEmpty() ? QString::fromStdString(s.name) : QFileInfo(doc_->filePath()).fileName();
  setWindowTitle(QString("%1%2 - DualArmLab").arg(name, doc_->isModified() ? "*" : ""));
}

bool MainWindow::saveOrAsk(bool choose) {
  if (!choose && !doc_->filePath().isEmpty()) return saveFile(doc_->filePath());
  const QString f = QFileDialog::getSaveFileName(this, tr("Save scene"), saveAsStartPath(), tr("Scenes (*.json)"));
  return !f.isEmpty() && saveFile(f);
}

bool MainWindow::openAsked(const QString& path) { return confirmDiscard() && openFile(path); }

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  const QList<QUrl> urls = e->mimeData()->urls();
  if (urls.size() == 1 && urls[0].isLocalFile() && urls[0].toLocalFile().endsWith(".json", Qt::CaseInsensitive))
    e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  const QList<QUrl> urls = e->mimeData()->urls();
  if (urls.size() != 1 || !urls[0].isLocalFile()) return;
  e->acceptProposedAction();
  // Opened once the drop has returned: the question is a modal dialog of its own.
  QTimer::singleShot(0, this, [this, f = urls[0].toLocalFile()] { openAsked(f); });
}

bool MainWindow::confirmDiscard() {
  if (!doc_->isModified() || !isVisible()) return true;
  QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"), tr("The scene has unsaved edits."),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setInformativeText(tr("Save them before going on?"));
  // Return saves, Escape cancels: no single key throws the edits away.
  box.setDefaultButton(QMessageBox::Save);
  box.setEscapeButton(QMessageBox::Cancel);
  switch (box.exec()) {
    case QMessageBox::Save: return saveOrAsk(false);
    case QMessageBox::Discard: return true;
    default: return false;
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!confirmDiscard()) {
    e->ignore();
    return;
  }
  QSettings().setValue("window/geometry", saveGeometry());
  autosave_->remove();  // a deliberate close: nothing to recover
  e->accept();
}

bool MainWindow::autosaveNow() {
  if (!doc_->isModified()) return false;
  std::string text;
  try {
    text = sceneToJson(doc_->scene());
  } catch (const std::exception&) {
    return false;  // an edit the writer refuses is not worth a dialog every 3 s
  }
  return autosave_->write(text);
}

int MainWindow::offerRecovery(bool ask) {
  int recovered = 0;
  for (Autosave::Orphan& o : Autosave::claimOrphans()) {
    LoadResult r;
    try {
      r = loadScene(o.path.toStdString());
    } catch (const std::exception& e) {
      // Kept, not deleted: the file may still be read by hand.
      QMessageBox::warning(this, tr("Recover scene"),
                           tr("The autosave %1 cannot be read: %2").arg(QDir::toNativeSeparators(o.path), e.what()));
      continue;
    }
    if (ask) {
      QMessageBox box(QMessageBox::Question, tr("Recover scene"),
                      tr("DualArmLab did not close cleanly: the scene \"%1\" has unsaved edits "
                         "(autosaved %2). Recover them?")
                          .arg(QString::fromStdString(r.scene.name), QLocale().toString(o.saved, QLocale::ShortFormat)),
                      QMessageBox::NoButton, this);
      QPushButton* take = box.addButton(tr("Recover"), QMessageBox::AcceptRole);
      QPushButton* drop = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
      QPushButton* later = box.addButton(tr("Keep for later"), QMessageBox::RejectRole);
      box.setDefaultButton(take);
      box.setEscapeButton(later);
      box.exec();
      if (box.clickedButton() == drop) o.discard();
      if (box.clickedButton() != take) continue;  // "later": the lock goes, the file stays
    }
    // This window takes the first one when it holds nothing unsaved; others get their own.
    MainWindow* w = this;
    if (doc_->isModified()) {
      w = new MainWindow;
      w->setAttribute(Qt::WA_DeleteOnClose);
      w->resize(size());
      w->show();
    }
    w->doc_->setScene(r.scene, QString());
    // Left unsaved on purpose (the user chooses where it goes): closing asks, autosave goes on.
    w->doc_->edit(r.scene, Document::Everything, tr("recover unsaved scene"));
    // The window's own autosave holds the edits before the orphan goes.
    if (!w->autosaveNow()) continue;
    o.discard();
    w->statusBar()->showMessage(tr("Recovered the unsaved scene; save it to keep it"), 8000);
    ++recovered;
  }
  return recovered;
}

}  // namespace dal
