// Crash recovery: unsaved edits are autosaved to a recovery file, offered back by the next
// window, and the file disappears after a clean save.
#include <QTemporaryDir>
#include <QtTest>

#include "core/io/scene_io.h"
#include "widgets/main_window.h"

using namespace dal;

class TestRecovery : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    qputenv("DAL_RECOVERY_FILE", dir_.filePath("recovery.json").toLocal8Bit());
  }

  void unsavedEditIsRecoveredAfterACrash() {
    const QString scene = MainWindow::scenesDir() + "/obstacle_wheelchair.json";
    double moved_x = 0;
    {
      auto* w = new MainWindow;  // never closed: stands for a crashed session
      w->show();
      QVERIFY(w->openFile(scene));
      QVERIFY(!w->autosaveNow());  // nothing unsaved yet
      QVERIFY(!QFileInfo::exists(MainWindow::recoveryPath()));
      Scene s = w->document()->scene();
      s.obstacles[0].center.x() += 0.1;
      moved_x = s.obstacles[0].center.x();
      w->document()->edit(s, Document::Obstacles, "move bottle");
      QVERIFY(w->document()->isModified());
      QVERIFY(w->autosaveNow());
      QVERIFY(QFileInfo::exists(MainWindow::recoveryPath()));
      // The recovery file is a valid scene holding the edit.
      const LoadResult r = loadScene(MainWindow::recoveryPath().toStdString());
      QCOMPARE(r.scene.obstacles[0].center.x(), moved_x);
      w->hide();
      w->deleteLater();
    }
    MainWindow next;
    next.show();
    QVERIFY(next.offerRecovery(false));
    QCOMPARE(next.document()->scene().obstacles[0].center.x(), moved_x);
    QVERIFY(next.document()->filePath().isEmpty());  // recovered scenes are unsaved
    QVERIFY(next.document()->isModified());
    // Saving it for real removes the recovery file.
    const QString saved = dir_.filePath("saved.json");
    QVERIFY(next.saveFile(saved));
    QVERIFY(!QFileInfo::exists(MainWindow::recoveryPath()));
    QVERIFY(!next.offerRecovery(false));
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(TestRecovery)
#include "test_recovery.moc"
