// Crash recovery: unsaved edits are autosaved to a recovery file, offered back by the next
// window, and the file disappears after a clean save. Closing with unsaved edits asks first.
#include <QMessageBox>
#include <QTemporaryDir>
#include <QTimer>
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

  // Closing a window with unsaved edits asks; Cancel keeps the window and the edit,
  // Discard closes it. An unedited scene closes without asking.
  void closingUnsavedAsks() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(MainWindow::scenesDir() + "/obstacle_wheelchair.json"));
    Scene s = w.document()->scene();
    s.obstacles[0].center.x() += 0.1;
    w.document()->edit(s, Document::Obstacles, "move bottle");
    QString asked;
    // Answers the next modal box; the timer dies with `ctx`, before `asked` does.
    auto answer = [&asked](QObject* ctx, QMessageBox::StandardButton b) {
      QTimer::singleShot(50, ctx, [&asked, b] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (!box) return;
        asked = box->text();
        box->button(b)->click();
      });
    };
    answer(&w, QMessageBox::Cancel);
    QVERIFY(!w.close());
    QVERIFY2(asked.contains("unsaved"), qPrintable(asked));
    QVERIFY(w.isVisible());
    QVERIFY(w.document()->isModified());
    QCOMPARE(w.document()->scene().obstacles[0].center.x(), s.obstacles[0].center.x());
    asked.clear();
    answer(&w, QMessageBox::Discard);
    QVERIFY(w.close());
    QVERIFY(!asked.isEmpty());
    MainWindow clean;
    clean.show();
    QVERIFY(QTest::qWaitForWindowExposed(&clean));
    QVERIFY(clean.openFile(MainWindow::scenesDir() + "/obstacle_wheelchair.json"));
    asked.clear();
    answer(&clean, QMessageBox::Cancel);  // would keep it open, were it asked
    QVERIFY(clean.close());
    QVERIFY(asked.isEmpty());
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(TestRecovery)
#include "test_recovery.moc"
