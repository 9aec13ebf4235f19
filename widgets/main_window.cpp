#include "widgets/main_window.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QCoreApplication>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileInfo>
#include <QFontMetrics>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProxyStyle>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTabBar>
#include <QTextEdit>
#include <QTimer>
#include <QUndoStack>
#include <functional>
#include <memory>

#include "widgets/exercise_panel.h"
#include "widgets/parameter_panel.h"

// The main window: its docks (built in the constructor), the central views, the keys and the wheel
// the whole window answers, the title, and drops. What else it does is in the files beside it:
// menus, files (open, save, import, exports), compare mode, presentation mode, recovery.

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

void MainWindow::updateTitle() {
  const Scene& s = doc_->scene();
  const QString name = doc_->filePath().isEmpty() ? QString::fromStdString(s.name) : QFileInfo(doc_->filePath()).fileName();
  setWindowTitle(QString("%1%2 - DualArmLab").arg(name, doc_->isModified() ? "*" : ""));
}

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

}  // namespace dal
