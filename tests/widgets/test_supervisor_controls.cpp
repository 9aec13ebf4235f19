// The controller dock's supervisor controls: the budget reading and the (5.16) form are
// shown from the scene, edited through the document (undoable), and the Supervisor
// check box's tooltip names the reading in use.
#include <QtTest>

#include "widgets/document.h"
#include "widgets/panels.h"

using namespace dal;

namespace {
QString preset(const char* name) { return QStringLiteral(DAL_SCENES_DIR "/") + name + ".json"; }
}  // namespace

class TestSupervisorControls : public QObject {
  Q_OBJECT
 private slots:
  void tooltipNamesTheReadingInUse() {
    Document d;
    d.load(preset("baxter_circle_case_III"));
    ControllerPanel p(&d);
    auto tip = [&] { return p.supervisor()->toolTip(); };
    QCOMPARE(p.budget()->currentIndex(), 0);
    QCOMPARE(p.limitForm()->currentIndex(), 0);
    QVERIFY2(tip().contains("instant budget") && tip().contains("rows form") &&
                 tip().contains("C + B P_AB, as printed"),
             qPrintable(tip()));

    p.budget()->setCurrentIndex(1);
    QCOMPARE(d.scene().controller.budget, Budget::Sticky);
    QVERIFY2(tip().contains("sticky budget") && !tip().contains("instant"), qPrintable(tip()));
    p.limitForm()->setCurrentIndex(1);
    QCOMPARE(d.scene().controller.limit_form, LimitForm::Columns);
    QVERIFY2(tip().contains("columns form") && tip().contains("P_AB B + C"), qPrintable(tip()));

    // Undo walks the edits back, and the tooltip follows the scene.
    d.undoStack()->undo();
    QCOMPARE(d.scene().controller.limit_form, LimitForm::Rows);
    QVERIFY2(tip().contains("sticky budget") && tip().contains("rows form"), qPrintable(tip()));
    d.undoStack()->undo();
    QCOMPARE(d.scene().controller.budget, Budget::Instant);
    QVERIFY2(tip().contains("instant budget"), qPrintable(tip()));
  }

  void aSceneFileSetsTheControls() {
    Document d;
    d.load(preset("baxter_circle_case_III_sticky_columns"));
    ControllerPanel p(&d);
    QCOMPARE(p.budget()->currentIndex(), 1);
    QCOMPARE(p.limitForm()->currentIndex(), 1);
    QVERIFY2(p.supervisor()->toolTip().contains("sticky budget") &&
                 p.supervisor()->toolTip().contains("columns form"),
             qPrintable(p.supervisor()->toolTip()));
    QVERIFY(d.undoStack()->count() == 0);  // showing a scene is not an edit
  }

  // Issue 13: the strict form is not the thesis's; the hierarchy control and the strict
  // scenes' notes say whose it is.
  void strictFormIsNamedSicilianoSlotine() {
    Document d;
    d.load(preset("obstacle_wheelchair_recursive"));
    ControllerPanel p(&d);
    const QComboBox* hierarchy = nullptr;
    for (const QComboBox* c : p.findChildren<QComboBox*>())
      if (c->findText("Recursive", Qt::MatchContains) >= 0) hierarchy = c;
    QVERIFY(hierarchy);
    QVERIFY2(hierarchy->toolTip().contains("Siciliano-Slotine") &&
                 hierarchy->toolTip().contains("not the thesis"),
             qPrintable(hierarchy->toolTip()));
    for (const char* name : {"obstacle_wheelchair_recursive", "joint_limits_case_III_recursive"}) {
      QFile f(preset(name));
      QVERIFY(f.open(QIODevice::ReadOnly));
      QVERIFY2(f.readAll().contains("Siciliano-Slotine"), name);
    }
  }
};

QTEST_MAIN(TestSupervisorControls)
#include "test_supervisor_controls.moc"
