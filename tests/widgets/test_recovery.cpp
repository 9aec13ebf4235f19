// Nothing lost: each window autosaves its unsaved edits to a file of its own; a window that
// goes without a clean close (destroyed, or its process killed) leaves the file, and the next
// start, done the way `main` does it (MainWindow::start: open the scene, then offer), offers
// each one back. The unsaved-changes question has Save as its default (Return never
// discards), Escape cancels, and Save As has a shortcut shown in the menu.
#include <QFileDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QProcess>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <cmath>
#include <csignal>
#include <functional>
#include <map>
#include <memory>

#include "core/io/scene_io.h"
#include "widgets/main_window.h"
#include "widget_test_util.h"

using namespace dal;

using dal::test::onNextModal;

namespace {

const char* kChildEnv = "DAL_TEST_RECOVERY_CHILD";

QString preset(const char* name) { return MainWindow::scenesDir() + "/" + name + ".json"; }

// What the edits below move: obstacle 0, or else the absolute task's target.
double marker(const Scene& s) {
  if (!s.obstacles.empty()) return s.obstacles[0].center.x();
  for (const TaskSpec& t : s.tasks)
    if (t.type == TaskType::Absolute && t.path.kind == Path::Kind::Waypoints) return t.path.points[0].x();
  return std::nan("");
}

// Moves obstacle 0 (or the target) by dx through the document, as a drag does; returns
// the new marker().
double moveObstacle(MainWindow& w, double dx) {
  const Scene& s = w.document()->scene();
  if (!s.obstacles.empty()) {
    w.document()->moveObstacle(0, s.obstacles[0].center + Vec3(dx, 0, 0));
  } else {
    const Simulation* sim = w.runner()->sim();
    w.document()->setTarget(sim->report().p_Ad + Vec3(dx, 0, 0));
  }
  return marker(w.document()->scene());
}

QStringList autosaves() { return QDir(Autosave::directory()).entryList({"autosave-*.json"}, QDir::Files); }

QList<MainWindow*> otherWindows(const MainWindow* self) {
  QList<MainWindow*> out;
  for (QWidget* t : QApplication::topLevelWidgets())
    if (auto* m = qobject_cast<MainWindow*>(t); m && m != self) out << m;
  return out;
}

void pressReturn(QWidget* m) { QTest::keyClick(m, Qt::Key_Return); }
void pressEscape(QWidget* m) { QTest::keyClick(m, Qt::Key_Escape); }

}  // namespace

class TestRecovery : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName("DualArmLabTest");
    if (qEnvironmentVariableIsSet(kChildEnv)) crashingChild();  // never returns
    QVERIFY(dir_.isValid());
    qputenv("DAL_RECOVERY_DIR", dir_.filePath("recovery").toLocal8Bit());
  }
  void cleanup() {
    for (MainWindow* m : otherWindows(nullptr)) delete m;
    for (const QString& f : autosaves()) QFile::remove(QDir(Autosave::directory()).filePath(f));
  }

  // The case: open a scene, edit, let the autosave write, lose the window without
  // a clean close, start again as main does (scene argument first): the offer comes, and
  // Return recovers.
  void recoveredOnTheNormalStartPath() {
    const QString scene = preset("baxter_planar_box");
    double moved_x = 0;
    QString file;
    {
      auto* w = new MainWindow;
      QVERIFY(dal::test::openWindow(*w, scene));
      QVERIFY(!w->autosaveNow());  // nothing unsaved yet
      moved_x = moveObstacle(*w, 0.1);
      QVERIFY(w->autosaveNow());
      file = w->recoveryPath();
      QVERIFY(QFileInfo::exists(file));
      QCOMPARE(marker(loadScene(file.toStdString()).scene), moved_x);
      delete w;  // no closeEvent: stands for the crash
    }
    QVERIFY(QFileInfo::exists(file));
    MainWindow next;
    next.show();
    QVERIFY(QTest::qWaitForWindowExposed(&next));
    QString asked;
    onNextModal(&next, &asked, pressReturn);
    next.start(scene);  // what runGui does: the scene from the command line, then the offer
    QVERIFY2(asked.contains("unsaved"), qPrintable(asked));
    QCOMPARE(marker(next.document()->scene()), moved_x);
    QVERIFY(next.document()->filePath().isEmpty());  // recovered scenes are unsaved
    QVERIFY(next.document()->isModified());
    QVERIFY(!QFileInfo::exists(file));               // taken over by next's own autosave
    QVERIFY(QFileInfo::exists(next.recoveryPath()));
    // Saving it for real removes the autosave; nothing is offered again.
    QVERIFY(next.saveFile(dir_.filePath("saved.json")));
    QVERIFY(!QFileInfo::exists(next.recoveryPath()));
    QVERIFY(autosaves().isEmpty());
    QCOMPARE(next.offerRecovery(false), 0);
  }

  // Started without a scene the same holds (the default preset opens first).
  void recoveredWithoutSceneArgument() {
    double moved_x = 0;
    {
      auto* w = new MainWindow;
      QVERIFY(dal::test::openWindow(*w, preset("obstacle_wheelchair")));
      moved_x = moveObstacle(*w, -0.07);
      QVERIFY(w->autosaveNow());
      delete w;
    }
    MainWindow next;
    next.show();
    next.start(QString(), false);
    QCOMPARE(next.document()->scene().name, std::string("obstacle_wheelchair"));
    QCOMPARE(marker(next.document()->scene()), moved_x);
  }

  // Two windows (or instances) editing different scenes keep two autosaves; after both
  // are lost, the next start recovers both: one in its window, one in a new window.
  void twoWindowsBothRecovered() {
    double xa = 0, xb = 0;
    {
      auto* a = new MainWindow;
      auto* b = new MainWindow;
      QVERIFY(dal::test::openWindow(*a, preset("obstacle_wheelchair")));
      QVERIFY(dal::test::openWindow(*b, preset("baxter_planar_box")));
      xa = moveObstacle(*a, 0.05);
      xb = moveObstacle(*b, -0.05);
      QVERIFY(a->autosaveNow());
      QVERIFY(b->autosaveNow());
      QVERIFY(a->recoveryPath() != b->recoveryPath());
      // A live window's autosave is no orphan: a third window offers nothing.
      MainWindow third;
      third.show();
      QCOMPARE(third.offerRecovery(false), 0);
      QCOMPARE(autosaves().size(), 2);
      delete a;
      delete b;
    }
    MainWindow next;
    next.show();
    QVERIFY(QTest::qWaitForWindowExposed(&next));
    QStringList asked;
    QString seen;
    // Two questions, each answered with Return (Recover is the default).
    std::function<void(QWidget*)> answer = [&](QWidget* m) {
      asked << seen;
      pressReturn(m);
      if (asked.size() < 2) onNextModal(&next, &seen, answer);
    };
    onNextModal(&next, &seen, answer);
    next.start(preset("sandbox"));
    QCOMPARE(asked.size(), 2);
    const QList<MainWindow*> others = otherWindows(&next);
    QCOMPARE(others.size(), 1);
    std::map<std::string, double> got;
    for (MainWindow* m : {&next, others[0]}) {
      QVERIFY(m->document()->isModified());
      got[m->document()->scene().name] = marker(m->document()->scene());
    }
    QCOMPARE(got.size(), size_t(2));
    QCOMPARE(got["obstacle_wheelchair"], xa);
    QCOMPARE(got["baxter_planar_box"], xb);
    QCOMPARE(autosaves().size(), 2);  // now the two live windows' own
  }

  // Escape on the offer keeps the file for the next start; Discard deletes it.
  void offerKeepsOrDiscards() {
    {
      auto* w = new MainWindow;
      QVERIFY(dal::test::openWindow(*w, preset("obstacle_wheelchair")));
      moveObstacle(*w, 0.02);
      QVERIFY(w->autosaveNow());
      delete w;
    }
    MainWindow next;
    next.show();
    QString seen;
    onNextModal(&next, &seen, pressEscape);
    QCOMPARE(next.offerRecovery(), 0);
    QVERIFY(!seen.isEmpty());
    QCOMPARE(autosaves().size(), 1);  // kept
    onNextModal(&next, &seen, [](QWidget* m) {
      auto* box = qobject_cast<QMessageBox*>(m);
      for (QAbstractButton* b : box->buttons())
        if (box->buttonRole(b) == QMessageBox::DestructiveRole) b->click();
    });
    QCOMPARE(next.offerRecovery(), 0);
    QVERIFY(autosaves().isEmpty());  // discarded
  }

  // A real crash: a child process edits, autosaves and is killed (SIGKILL leaves its lock
  // file behind); the lock is stale, so the next start claims and recovers it.
  void recoveredAfterKill() {
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(kChildEnv, "1");
    child.setProcessEnvironment(env);
    child.start(QCoreApplication::applicationFilePath(), {"saveAsHasAShortcut"});
    QVERIFY(child.waitForFinished(60000));
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);
    const QStringList left = autosaves();
    QCOMPARE(left.size(), 1);
    QVERIFY(QFileInfo::exists(QDir(Autosave::directory()).filePath(left[0] + ".lock")));  // no clean exit
    MainWindow next;
    next.show();
    next.start(preset("sandbox"), false);
    QCOMPARE(next.document()->scene().name, std::string("obstacle_wheelchair"));
    QCOMPARE(marker(next.document()->scene()), 0.4242);
  }

  // Closing with unsaved edits asks: Return saves (the default), Escape cancels, Discard
  // closes; an unedited scene closes without asking.
  void returnInUnsavedChangesSaves() {
    const QString copy = dir_.filePath("wheelchair.json");
    QFile::remove(copy);
    QVERIFY(QFile::copy(preset("obstacle_wheelchair"), copy));
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, copy));
    const double moved = moveObstacle(w, 0.1);
    QString seen;
    onNextModal(&w, &seen, pressEscape);
    QVERIFY(!w.close());
    QVERIFY2(seen.contains("unsaved"), qPrintable(seen));
    QVERIFY(w.isVisible());
    QVERIFY(w.document()->isModified());
    seen.clear();
    onNextModal(&w, &seen, pressReturn);
    QVERIFY(w.close());
    QVERIFY(!seen.isEmpty());
    QCOMPARE(marker(loadScene(copy.toStdString()).scene), moved);  // saved, not discarded
    QVERIFY(autosaves().isEmpty());
  }

  void discardClosesAndCleanClosesWithoutAsking() {
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, preset("obstacle_wheelchair")));
    moveObstacle(w, 0.1);
    QVERIFY(w.autosaveNow());
    QString seen;
    onNextModal(&w, &seen, [](QWidget* m) {
      qobject_cast<QMessageBox*>(m)->button(QMessageBox::Discard)->click();
    });
    QVERIFY(w.close());
    QVERIFY(!seen.isEmpty());
    QVERIFY(autosaves().isEmpty());  // a deliberate close leaves nothing to recover
    MainWindow clean;
    QVERIFY(dal::test::openWindow(clean, preset("obstacle_wheelchair")));
    seen.clear();
    onNextModal(&clean, &seen, pressEscape);  // would keep it open, were it asked
    QVERIFY(clean.close());
    QTest::qWait(50);
    QVERIFY(seen.isEmpty());
  }

  // A scene without a file (recovered): Return means Save, which asks where; cancelling
  // that keeps the window and the edits.
  void saveWithoutFileAsksWhereAndCancelKeeps() {
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, preset("obstacle_wheelchair")));
    w.document()->setScene(w.document()->scene(), QString());
    moveObstacle(w, 0.1);
    QString first, second;
    onNextModal(&w, &first, [&](QWidget* m) {
      onNextModal(&w, &second, [](QWidget* d) { qobject_cast<QDialog*>(d)->reject(); });
      pressReturn(m);
    });
    QVERIFY(!w.close());
    QVERIFY2(first.contains("unsaved"), qPrintable(first));
    QCOMPARE(second, QString("QFileDialog"));
    QVERIFY(w.document()->isModified());
  }

  // Save As: Ctrl+Shift+S, shown in the File menu, opens the save dialog.
  void saveAsHasAShortcut() {
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, preset("obstacle_wheelchair")));
    QAction* saveAs = nullptr;
    for (QAction* m : w.menuBar()->actions())
      if (m->menu())
        for (QAction* a : m->menu()->actions())
          if (a->text().remove('&').startsWith("Save as")) saveAs = a;
    QVERIFY(saveAs);
    QVERIFY(saveAs->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)));
    QString seen;
    onNextModal(&w, &seen, [](QWidget* d) { qobject_cast<QDialog*>(d)->reject(); });
    QTest::keyClick(&w, Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
    QTRY_COMPARE(seen, QString("QFileDialog"));
  }

 private:
  // The child of recoveredAfterKill: edit, autosave, die without any cleanup.
  void crashingChild() {
    auto* w = new MainWindow;
    w->show();
    if (!w->openFile(preset("obstacle_wheelchair"))) std::_Exit(3);
    Scene s = w->document()->scene();
    s.obstacles[0].center.x() = 0.4242;
    w->document()->edit(s, Document::Obstacles, "move");
    if (!w->autosaveNow()) std::_Exit(4);
    std::raise(SIGKILL);
  }

  QTemporaryDir dir_;
};

QTEST_MAIN(TestRecovery)
#include "test_recovery.moc"
