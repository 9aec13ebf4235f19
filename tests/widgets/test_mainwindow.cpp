// The main window under Xvfb: every preset opens and draws, direct manipulation reaches the
// simulation, panel switches reach the controller, undo restores, files round-trip, bad files
// are refused with a dialog naming the file, and the framebuffer is not blank.
#include <QDir>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QTemporaryDir>
#include <QThread>
#include <QSignalSpy>
#include <QtTest>

#include "core/io/scene_io.h"
#include "widgets/main_window.h"
#include "widgets/panels.h"
#include "widget_test_util.h"

using namespace dal;
using dal::test::distinctColours;
using dal::test::masterEe;
using dal::test::openWindow;

namespace {
const QString kScene = DAL_TEST_DATA_DIR "/gui/gui_dual.json";

// Counts the paint events a widget receives.
struct PaintCounter : QObject {
  int* count;
  PaintCounter(QWidget* w, int* n) : count(n) { w->installEventFilter(this); }
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::Paint) ++*count;
    return false;
  }
};

}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void openEveryPreset_data() {
    QTest::addColumn<QString>("file");
    QStringList files = MainWindow::presetFiles();
    files << kScene;
    for (const QString& f : files) QTest::newRow(qPrintable(QFileInfo(f).completeBaseName())) << f;
  }
  void openEveryPreset() {
    QFETCH(QString, file);
    MainWindow w;
    QVERIFY(openWindow(w, file));
    QVERIFY2(w.runner()->sim(), qPrintable(w.runner()->lastError()));
    for (int i = 0; i < 30; ++i) w.runner()->stepOnce();
    QCOMPARE(w.runner()->sim()->steps(), 30);
    QVERIFY(std::isfinite(w.runner()->sim()->q().norm()));
    w.nullSpace()->refresh();
    w.plots()->refresh();
    QVERIFY(w.plots()->chart(0)->pointCount() > 0);
    QVERIFY(!w.lesson()->toPlainText().trimmed().isEmpty());
    w.view()->update();
    QTest::qWait(30);
    const QImage img = w.view()->grabFramebuffer();
    QVERIFY(!img.isNull());
    const int colours = distinctColours(img);
    QVERIFY2(colours > 60, qPrintable(QString("only %1 colours").arg(colours)));
    QVERIFY(w.view()->frameTimes().size() > 0);
  }

  void dragTargetMovesMasterAndUndoRestores() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    Document* d = w.document();
    SceneView* v = w.view();
    for (int i = 0; i < 5; ++i) w.runner()->stepOnce();
    const Scene before = d->scene();
    const Vec3 ee0 = masterEe(w);
    const QPoint p0 = v->toScreen(w.runner()->sim()->report().p_Ad).toPoint();
    const QPoint p1 = p0 + QPoint(40, -20);  // toward the path's end: reachable with the grasp
    QTest::mousePress(v, Qt::LeftButton, {}, p0);
    for (int k = 1; k <= 6; ++k) QTest::mouseMove(v, p0 + (p1 - p0) * k / 6);
    QTest::mouseRelease(v, Qt::LeftButton, {}, p1);
    const Vec3 target = v->toWorld(p1);
    // The document holds the dragged target, the simulation has it too ...
    const Path& path = d->scene().tasks[d->absoluteTask()].path;
    QCOMPARE(path.kind, Path::Kind::Waypoints);
    QVERIFY((path.points.at(0) - target).norm() < 1e-9);
    QVERIFY(w.runner()->sim()->scene() == d->scene());
    QCOMPARE(d->undoStack()->count(), 1);  // the whole drag is one undo step
    // ... and the (paused) master end-effector followed the hand.
    const Vec3 ee1 = masterEe(w);
    QVERIFY2((ee1 - ee0).norm() > 0.01, qPrintable(QString::number((ee1 - ee0).norm())));
    QVERIFY((ee1 - target).norm() < (ee0 - target).norm());
    for (int k = 0; k < 4; ++k) w.runner()->settle(0.8);
    // Most of the way there (the lower-priority obstacle and limit tasks may hold it off a little).
    QVERIFY2((masterEe(w) - target).norm() < 0.3 * (ee0 - target).norm(),
             qPrintable(QString::number((masterEe(w) - target).norm())));
    QVERIFY(w.runner()->sim()->report().rel_pos_error < 1e-3);  // the grasp held
    // Ctrl+Z restores the target.
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(d->scene() == before);
    QVERIFY(w.runner()->sim()->scene().tasks == before.tasks);
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QVERIFY((d->scene().tasks[d->absoluteTask()].path.points.at(0) - target).norm() < 1e-9);
  }

  void dragObstacleAndDelete() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    SceneView* v = w.view();
    Document* d = w.document();
    const Vec3 c0 = d->scene().obstacles[0].center;
    const QPoint p0 = v->toScreen(c0).toPoint();
    QTest::mousePress(v, Qt::LeftButton, {}, p0);
    QTest::mouseMove(v, p0 + QPoint(20, 0));
    QTest::mouseMove(v, p0 + QPoint(40, 10));
    QTest::mouseRelease(v, Qt::LeftButton, {}, p0 + QPoint(40, 10));
    const Vec3 c1 = d->scene().obstacles[0].center;
    QVERIFY(std::abs((c1 - c0).x() - 40 / v->pixelsPerMetre()) < 1e-6);
    QVERIFY((w.runner()->sim()->world().obstacleCenter(0) - c1).norm() < 1e-6);
    QCOMPARE(v->selectedObstacle(), 0);
    v->setFocus();
    QTest::keyClick(v, Qt::Key_Delete);
    QCOMPARE(d->scene().obstacles.size(), size_t(0));
    QCOMPARE(w.runner()->sim()->world().obstacleCount(), 0);
    d->undoStack()->undo();
    QCOMPARE(d->scene().obstacles.size(), size_t(1));
    d->undoStack()->undo();
    QVERIFY((d->scene().obstacles[0].center - c0).norm() < 1e-12);
  }

  void supervisorToggleReachesController() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    QCheckBox* sup = w.controllerPanel()->supervisor();
    const bool was = w.runner()->sim()->scene().controller.supervisor;
    sup->click();
    QCOMPARE(w.runner()->sim()->scene().controller.supervisor, !was);
    QCOMPARE(w.runner()->sim()->controller().scene().controller.supervisor, !was);
    w.controllerPanel()->solver()->setCurrentIndex(2);
    QCOMPARE(w.runner()->sim()->controller().scene().controller.solver, Solver::SNS);
    w.document()->undoStack()->undo();
    w.document()->undoStack()->undo();
    QCOMPARE(w.runner()->sim()->scene().controller.supervisor, was);
    QCOMPARE(sup->isChecked(), was);  // the panel follows the undo
  }

  // The two named readings of issue 22: each combo edit reaches the controller as one undo
  // step, and under the scaled time law the read-out shows the path's tau beside t.
  void readingsReachControllerAndReadout() {
    MainWindow w;
    QVERIFY(openWindow(w, QString(DAL_SCENES_DIR) + "/sns_example.json"));
    ControllerPanel* c = w.controllerPanel();
    const auto ctl = [&] { return w.runner()->sim()->controller().scene().controller; };
    QCOMPARE(ctl().pseudo_inverse, PseudoInverse::Filtered);
    QCOMPARE(c->filterThreshold()->value(), 0.04);
    c->pseudoInverse()->setCurrentIndex(1);
    QCOMPARE(ctl().pseudo_inverse, PseudoInverse::MoorePenrose);
    QCOMPARE(ctl().filter_threshold, 0.04);  // the other fields are untouched
    QVERIFY(c->pseudoInverse()->toolTip().contains("lambda^2 = (1 - (sigma_min / sigma_0)^2)"));
    c->timeLaw()->setCurrentIndex(1);
    QCOMPARE(ctl().time_law, TimeLaw::Scaled);
    QVERIFY(c->timeLaw()->toolTip().contains("(6.16) states no time law"));
    w.document()->undoStack()->undo();
    QCOMPARE(ctl().time_law, TimeLaw::Clock);
    QCOMPARE(ctl().pseudo_inverse, PseudoInverse::MoorePenrose);
    w.document()->undoStack()->undo();
    QCOMPARE(ctl().pseudo_inverse, PseudoInverse::Filtered);
    QCOMPARE(c->pseudoInverse()->currentIndex(), 0);  // the panel follows the undo
    // Scaled: SNS scales this task from the first steps, so tau falls behind t.
    c->timeLaw()->setCurrentIndex(1);
    for (int i = 0; i < 100; ++i) w.runner()->stepOnce();
    const Simulation* sim = w.runner()->sim();
    QVERIFY(sim->tau() < sim->t() - 0.01);
    const QString ro = w.view()->readoutText();
    QVERIFY2(ro.contains(QString("t = %1 s (path tau = %2 s)").arg(sim->t(), 0, 'f', 3).arg(sim->tau(), 0, 'f', 3)),
             qPrintable(ro));
    // Clock: no tau in the read-out.
    w.document()->undoStack()->undo();
    w.runner()->stepOnce();
    QVERIFY2(!w.view()->readoutText().contains("tau"), qPrintable(w.view()->readoutText()));
  }

  void faultReachesSimulation() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    for (int i = 0; i < 10; ++i) w.runner()->stepOnce();
    FaultPanel* f = w.faults();
    f->arm()->setCurrentIndex(0);
    f->joint()->setValue(1);
    f->kind()->setCurrentIndex(0);  // PLJTF 50 %
    f->inject();
    const Simulation* sim = w.runner()->sim();
    VecN lo, hi;
    std::array<bool, kMaxDof> faulty;
    sim->faultBounds(sim->t(), lo, hi, faulty);
    QVERIFY(faulty[0]);
    QCOMPARE(hi(0), 1.0);  // 50 % of 2 rad/s
    QCOMPARE(hi(1), 2.0);
    w.runner()->stepOnce();
    QCOMPARE(sim->report().upper(0), 1.0);
    // Locked joint 2 of A, scheduled later: not yet active, then active.
    f->kind()->setCurrentIndex(1);
    f->joint()->setValue(2);
    f->inject();
    sim->faultBounds(sim->t(), lo, hi, faulty);
    QCOMPARE(hi(1), 0.0);
    w.runner()->clearFaults();
    sim->faultBounds(sim->t(), lo, hi, faulty);
    QVERIFY(!faulty[0] && !faulty[1]);
  }

  void taskToggleAndPriority() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    TaskPanel* t = w.tasks();
    t->setEnabled(2, false);
    QVERIFY(!w.runner()->sim()->controller().scene().tasks[2].enabled);
    const int p = w.document()->scene().tasks[3].priority;
    t->movePriority(3, +1);
    QCOMPARE(w.runner()->sim()->controller().scene().tasks[3].priority, p + 1);
    w.runner()->stepOnce();
    QVERIFY(w.runner()->sim()->report().levels >= 3);
  }

  void saveAndReloadEquals() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    Document* d = w.document();
    d->setTarget(Vec3(0.4, 0.95, 0));
    d->moveObstacle(0, Vec3(1.0, 0.5, 0));
    QTemporaryDir tmp;
    const QString out = tmp.filePath("round.json");
    QVERIFY(w.saveFile(out));
    const Scene saved = d->scene();
    QVERIFY(loadScene(out.toStdString()).scene == saved);
    QVERIFY(w.openFile(out));
    QVERIFY(d->scene() == saved);
  }

  void malformedFileShowsDialogAndKeepsScene() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    const Scene before = w.document()->scene();
    QTemporaryDir tmp;
    const QString bad = tmp.filePath("broken_scene.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"schema\": \"dualarm-lab/scene/1\", \"arms\": 3}");
    f.close();
    QString dialogText;
    QTimer::singleShot(200, [&] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        dialogText = box->text();
        box->accept();
      }
    });
    QString err;
    QVERIFY(!w.openFile(bad, &err));
    QVERIFY2(dialogText.contains("broken_scene.json"), qPrintable(dialogText));
    QVERIFY2(dialogText.contains("missing"), qPrintable(dialogText));  // the problem is named
    QVERIFY(w.document()->scene() == before);
    QVERIFY(w.runner()->sim());
  }

  void nullSpaceSliderKeepsGrasp() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    w.runner()->stepOnce();
    w.nullSpace()->slider()->setValue(60);
    QVERIFY(w.nullSpace()->previewQ().size() == w.document()->scene().dof());
    QVERIFY(w.nullSpace()->previewError() < 1e-6);
    QVERIFY((w.nullSpace()->previewQ() - w.runner()->sim()->q()).norm() > 0.3);
  }

  void keyboardAndScrub() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    w.view()->setFocus();
    QTest::keyClick(w.view(), Qt::Key_S);
    QCOMPARE(w.runner()->sim()->steps(), 1);
    QTest::keyClick(w.view(), Qt::Key_BracketRight);
    QCOMPARE(w.runner()->speed(), 2.0);
    QTest::keyClick(w.view(), Qt::Key_Space);
    QVERIFY(w.runner()->playing());
    QTRY_VERIFY(w.runner()->sim()->steps() > 100);
    QTest::keyClick(w.view(), Qt::Key_Space);
    QVERIFY(!w.runner()->playing());
    w.plots()->refresh();
    w.plots()->timeline()->setValue(20);
    QCOMPARE(w.runner()->scrubIndex(), 20);
    const QImage scrub = w.view()->grabFramebuffer();
    w.plots()->timeline()->setValue(w.plots()->timeline()->maximum());
    QCOMPARE(w.runner()->scrubIndex(), -1);
    QVERIFY(scrub != w.view()->grabFramebuffer());  // the recorded arms are drawn elsewhere
    QTest::keyClick(w.view(), Qt::Key_R);
    QCOMPARE(w.runner()->sim()->steps(), 0);
  }

  // Docks follow the run on the 10 Hz panel and plot ticks, not on every step: a dock
  // repainting with every frame would add its repaint and flush to every frame.
  void docksRefreshAtPanelRate() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    auto* bars = w.nullSpace()->findChild<LevelBars*>();
    QVERIFY(bars);
    int bar_paints = 0;
    PaintCounter counter(bars, &bar_paints);
    w.view()->clearFrameTimes();
    // Count the ticks the runner really emitted (a wall-clock estimate is load-dependent).
    QSignalSpy ticks(w.runner(), &SimRunner::panelsDue);
    QSignalSpy plot_ticks(w.runner(), &SimRunner::plotsDue);
    int chart_paints = 0;
    PaintCounter chart_counter(w.plots()->chart(0)->viewport(), &chart_paints);
    const int steps = 40;
    for (int i = 0; i < steps; ++i) {
      w.runner()->stepOnce();
      QTest::qWait(5);
    }
    // One repaint per tick, plus an expose or layout pass of the freshly shown dock.
    QVERIFY2(bar_paints <= ticks.count() + 2,
             qPrintable(QString("%1 bar repaints in %2 panel ticks").arg(bar_paints).arg(ticks.count())));
    QVERIFY(ticks.count() < steps);
    // The plots on their own tick, half a period later: as often, not in the same frames.
    QVERIFY2(chart_paints <= plot_ticks.count() + 2,
             qPrintable(QString("%1 chart repaints in %2 plot ticks").arg(chart_paints).arg(plot_ticks.count())));
    QVERIFY(std::abs(plot_ticks.count() - ticks.count()) <= 1);
    qInfo("%d bar repaints in %d panel ticks, %d chart repaints in %d plot ticks", bar_paints, int(ticks.count()), chart_paints, int(plot_ticks.count()));
    QVERIFY(static_cast<int>(w.view()->frameTimes().size()) > bar_paints);
    // ...and they catch up within a tick.
    const int n = static_cast<int>(w.runner()->sim()->samples().size());
    QTRY_COMPARE(w.plots()->timeline()->maximum(), n);
    QTRY_VERIFY(w.nullSpace()->findChild<QTableWidget*>()->rowCount() > 0);
  }

  // The simulation steps at the scene's dt against the wall clock, whatever the frame rate:
  // with every frame made 30 ms slower it still covers the wall time, in whole steps.
  void simulationIgnoresFrameRate() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    connect(w.view(), &SceneView::frameDrawn, &w, [](double) { QThread::msleep(30); });
    const Simulation* sim = w.runner()->sim();
    QElapsedTimer wall;
    wall.start();
    w.runner()->setPlaying(true);
    QTest::qWait(1000);
    w.runner()->setPlaying(false);
    const double elapsed = wall.elapsed() * 1e-3;
    QVERIFY2(sim->t() > 0.75 * elapsed && sim->t() < elapsed + 0.02,
             qPrintable(QString("simulated %1 s in %2 s").arg(sim->t()).arg(elapsed)));
    QCOMPARE(sim->t(), sim->steps() * sim->scene().dt);
    QVERIFY(w.view()->frameTimes().size() < 0.9 * elapsed / 0.030 + 5);  // the frames were slow
  }

  // The window grab (--screenshot, README) holds the GL scene, not just its background.
  void windowGrabShowsTheScene() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    for (int i = 0; i < 5; ++i) w.runner()->stepOnce();
    const QImage win = w.grabWindowImage();
    const QImage img = win.copy(QRect(w.view()->mapTo(&w, QPoint(0, 0)), w.view()->size()));
    QVERIFY2(distinctColours(img) > 60, qPrintable(QString("only %1 colours").arg(distinctColours(img))));
  }

  void exportsWriteFiles() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    for (int i = 0; i < 50; ++i) w.runner()->stepOnce();
    QTemporaryDir tmp;
    for (const char* name : {"scene.png", "scene.svg"}) {
      QVERIFY(w.exportScene(tmp.filePath(name)));
      QVERIFY(QFileInfo(tmp.filePath(name)).size() > 1000);
    }
    for (const char* name : {"plot.png", "plot.svg", "plot.csv"}) {
      QVERIFY(w.exportPlot(0, tmp.filePath(name)));
      QVERIFY(QFileInfo(tmp.filePath(name)).size() > 100);
    }
    QFile csv(tmp.filePath("plot.csv"));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QCOMPARE(csv.readAll().count('\n'), 51);  // header + one row per sample
  }
};

QTEST_MAIN(TestMainWindow)
#include "test_mainwindow.moc"
