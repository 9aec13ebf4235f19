// Issue 24 point 5: every action that replaces the document asks about unsaved edits first.
// Each is done by input (menu clicks, the file and import dialogs, a drop, a click on a
// lesson's link) on a scene with an unsaved edit; the test answers Cancel and checks the
// edit is still there, then for some answers Discard and checks the new scene opened.
// Recovery never replaces an edited scene (it opens a window of its own); importing an arm
// into the scene is an edit that Ctrl+Z takes back whole.
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QInputDialog>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QUndoStack>
#include <QtTest>

#include "classroom_util.h"
#include "core/io/scene_io.h"
#include "widgets/autosave.h"
#include "widgets/main_window.h"

using namespace dal;
using namespace dal::test;

namespace {

QMenu* fileSubMenu(MainWindow& w, const QString& sub) {
  for (QAction* t : w.menuBar()->actions())
    if (t->menu() && t->text().remove('&') == "File") {
      if (sub.isEmpty()) return t->menu();
      for (QAction* a : t->menu()->actions())
        if (a->menu() && a->text().remove('&') == sub) return a->menu();
    }
  return nullptr;
}

/// An unsaved edit whose mark (the bottle's x) tells whether it survived.
double edit(MainWindow& w) {
  const Vec3 c = w.document()->scene().obstacles.at(0).center + Vec3(0.07, -0.1, 0);
  w.document()->moveObstacle(0, c);
  // Without an edit no question comes and the file dialog would wait for nobody.
  if (!w.document()->isModified()) qFatal("the edit did not take: %s", qPrintable(w.runner()->lastError()));
  return c.x();
}
bool editKept(MainWindow& w, double mark) {
  const Scene& s = w.document()->scene();
  return w.document()->isModified() && s.name == "obstacle_wheelchair" && !s.obstacles.empty() &&
         s.obstacles[0].center.x() == mark;
}

/// The unsaved-edits question, answered with `answer`; `seen` says it came.
std::function<void(QWidget*)> answerQuestion(QMessageBox::StandardButton answer) {
  return [answer](QWidget* m) {
    auto* box = qobject_cast<QMessageBox*>(m);
    if (box && box->text().contains("unsaved")) box->button(answer)->click();
    else if (m) m->close();  // not the question: the check below fails on `seen`
  };
}

/// The file dialog: picks `file`.
std::function<void(QWidget*)> pickFile(const QString& file, std::function<void(QWidget*)> next = {},
                                       QObject* ctx = nullptr, QString* seen_next = nullptr) {
  return [=](QWidget* m) {
    auto* fd = qobject_cast<QFileDialog*>(m);
    if (!fd) {
      if (m) m->close();
      return;
    }
    if (next) onNextModal(ctx, seen_next, next);
    fd->selectFile(file);
    static_cast<QDialog*>(fd)->accept();  // QFileDialog::accept, as its Open button
  };
}

/// Clicks the first link of the lesson whose target starts with `scheme`; false if none.
bool clickLessonLink(MainWindow& w, const QString& scheme, QString* href) {
  LessonPanel* l = w.lesson();
  raiseDockOf(w, l);
  for (QTextBlock b = l->document()->begin(); b.isValid(); b = b.next())
    for (auto it = b.begin(); !it.atEnd(); ++it) {
      const QTextFragment f = it.fragment();
      if (!f.charFormat().anchorHref().startsWith(scheme)) continue;
      *href = f.charFormat().anchorHref();
      QTextCursor c(l->document());
      c.setPosition(f.position() + 1);
      l->setTextCursor(c);
      l->ensureCursorVisible();
      QTest::qWait(50);
      const QRect r = l->cursorRect(c);
      QTest::mouseClick(l->viewport(), Qt::LeftButton, {}, r.center());
      return true;
    }
  return false;
}

void dropFile(MainWindow& w, const QString& file) {
  QMimeData data;
  data.setUrls({QUrl::fromLocalFile(file)});
  const QPoint at(w.width() / 2, w.height() / 2);
  QDragEnterEvent enter(at, Qt::CopyAction, &data, Qt::LeftButton, {});
  QApplication::sendEvent(&w, &enter);
  QVERIFY(enter.isAccepted());
  QDropEvent drop(at, Qt::CopyAction, &data, Qt::LeftButton, {});
  QApplication::sendEvent(&w, &drop);
}

}  // namespace

class TestNothingLost : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName("DualArmLabTest");
    QVERIFY(dir_.isValid());
    qputenv("DAL_RECOVERY_DIR", dir_.filePath("recovery").toLocal8Bit());
    QSettings().setValue("recentFiles", QStringList{preset("sandbox")});
  }

  void fileOpenAsksFirst() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    QString seen;
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Cancel));
    QVERIFY(clickInMenu(w, fileSubMenu(w, ""), "fileOpen"));
    QTRY_VERIFY(!seen.isEmpty());
    QVERIFY2(seen.contains("unsaved"), qPrintable(seen));
    QVERIFY(editKept(w, mark));
    // Discard, then the file dialog: the picked scene opens.
    QString seen_dialog;
    seen.clear();
    onNextModal(&w, &seen, [&](QWidget* m) {
      onNextModal(&w, &seen_dialog, pickFile(preset("sandbox")));
      answerQuestion(QMessageBox::Discard)(m);
    });
    QVERIFY(clickInMenu(w, fileSubMenu(w, ""), "fileOpen"));
    QTRY_VERIFY(w.document()->scene().name == "sandbox");
    QVERIFY2(seen.contains("unsaved") && seen_dialog == "QFileDialog", qPrintable(seen + " / " + seen_dialog));
    QVERIFY(!w.document()->isModified());
  }

  void presetsAndRecentAskFirst() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    for (const auto& [menu, entry] : {std::pair<QString, QString>{"Presets", "preset:sandbox"}, {"Open recent", "recent0"}}) {
      QString seen;
      onNextModal(&w, &seen, answerQuestion(QMessageBox::Cancel));
      QVERIFY2(clickInMenu(w, fileSubMenu(w, menu), entry), qPrintable(entry));
      QTRY_VERIFY(!seen.isEmpty());
      QVERIFY2(seen.contains("unsaved"), qPrintable(menu + ": " + seen));
      QVERIFY2(editKept(w, mark), qPrintable(menu));
    }
    // The sandbox's entry (opening the wheelchair put that one first).
    const int sandbox = QSettings().value("recentFiles").toStringList().indexOf(QFileInfo(preset("sandbox")).absoluteFilePath());
    QVERIFY(sandbox >= 0);
    QString seen;
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Discard));
    QVERIFY(clickInMenu(w, fileSubMenu(w, "Open recent"), QString("recent%1").arg(sandbox)));
    QTRY_VERIFY(w.document()->scene().name == "sandbox");
  }

  void droppedSceneAsksFirst() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    QString seen;
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Cancel));
    dropFile(w, preset("sandbox"));
    QTRY_VERIFY(!seen.isEmpty());
    QVERIFY2(seen.contains("unsaved"), qPrintable(seen));
    QVERIFY(editKept(w, mark));
    seen.clear();
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Discard));
    dropFile(w, preset("sandbox"));
    QTRY_VERIFY(w.document()->scene().name == "sandbox");
  }

  void lessonSceneLinkAsksFirst() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    QString seen, href;
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Cancel));
    QVERIFY2(clickLessonLink(w, "scene:", &href), "the wheelchair lesson names its variants as links");
    QCOMPARE(href, QString("scene:obstacle_wheelchair_no_obstacle"));
    QTRY_VERIFY(!seen.isEmpty());
    QVERIFY2(seen.contains("unsaved"), qPrintable(seen));
    QVERIFY(editKept(w, mark));
    seen.clear();
    onNextModal(&w, &seen, answerQuestion(QMessageBox::Discard));
    QVERIFY(clickLessonLink(w, "scene:", &href));
    QTRY_VERIFY(w.document()->scene().name == "obstacle_wheelchair_no_obstacle");
  }

  void importingANewPairAsksFirstAndArmBIsUndoable() {
    const QString urdf = QString(DAL_TEST_DATA_DIR) + "/../../resources/robots/lwr4plus.urdf";
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    // File dialog -> "New two-arm scene" -> the question, cancelled.
    QString seen_file, seen_box, seen_question;
    auto choose = [&](const QString& button, QString* seen_after, std::function<void(QWidget*)> after) {
      return [=, &w](QWidget* m) {
        auto* box = qobject_cast<QMessageBox*>(m);
        if (!box) {
          if (m) m->close();
          return;
        }
        if (after) onNextModal(&w, seen_after, after);
        for (QAbstractButton* b : box->buttons())
          if (b->text() == button) b->click();
      };
    };
    onNextModal(&w, &seen_file,
                pickFile(urdf, choose("New two-arm scene", &seen_question, answerQuestion(QMessageBox::Cancel)), &w,
                         &seen_box));
    QVERIFY(clickInMenu(w, fileSubMenu(w, ""), "importRobot"));
    QTRY_VERIFY(!seen_question.isEmpty());
    QVERIFY2(seen_file == "QFileDialog" && seen_box.contains("new scene"), qPrintable(seen_file + " / " + seen_box));
    QVERIFY2(seen_question.contains("unsaved"), qPrintable(seen_question));
    QVERIFY(editKept(w, mark));
    // "Arm B of this scene" asks nothing: it is one edit, undone whole by Ctrl+Z.
    const std::string before = sceneToJson(w.document()->scene());
    seen_file.clear(), seen_box.clear();
    onNextModal(&w, &seen_file, pickFile(urdf, choose("Arm B of this scene", nullptr, {}), &w, &seen_box));
    QVERIFY(clickInMenu(w, fileSubMenu(w, ""), "importRobot"));
    QTRY_VERIFY(sceneToJson(w.document()->scene()) != before);
    const int undo_steps = w.document()->undoStack()->index();
    w.activateWindow();  // back to the window once the dialogs are gone (no window manager here)
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(w.document()->undoStack()->index(), undo_steps - 1);
    QCOMPARE(sceneToJson(w.document()->scene()), before);
    QVERIFY(editKept(w, mark));
  }

  void recoveryNeverReplacesAnEditedScene() {
    // An orphaned autosave (another window's edits), offered while this scene has edits of
    // its own: it opens in a window of its own.
    Scene other = loadScene(preset("sandbox").toStdString()).scene;
    other.name = "recovered_here";
    {
      Autosave a;
      QVERIFY(a.write(sceneToJson(other)));  // left behind: the lock goes, the file stays
    }
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const double mark = edit(w);
    QCOMPARE(w.offerRecovery(false), 1);
    QVERIFY(editKept(w, mark));
    MainWindow* got = nullptr;
    for (QWidget* t : QApplication::topLevelWidgets())
      if (auto* m = qobject_cast<MainWindow*>(t); m && m != &w) got = m;
    QVERIFY(got);
    QCOMPARE(got->document()->scene().name, std::string("recovered_here"));
    got->document()->undoStack()->setClean();  // closes without asking
    delete got;
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(TestNothingLost)
#include "test_nothing_lost.moc"
