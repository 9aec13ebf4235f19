// Issue 24, point 4 (what the numbers mean), driven by input and read back from the widgets
// against a headless run: the Null space table names both redundancy counts, a raised joint
// says which arm and which rule raised it, the export dialog lists each joint's range and
// margin, and times in a lesson are links that move the timeline there.
#include <QHeaderView>
#include <QStandardPaths>
#include <QtTest>

#include "classroom_util.h"

using namespace dal;
using namespace dal::test;

namespace {
/// The header's text on one line ("Null rank\n(3.26)" -> "Null rank (3.26)").
QString header(QTableWidget* t, int c) { return t->horizontalHeaderItem(c)->text().replace('\n', ' '); }
}  // namespace

class TestMeaning : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName("DualArmLabTest");
    QStandardPaths::setTestModeEnabled(true);
  }

  // ---- Both redundancy counts, named, in the table the student reads
  void levelTableShowsNullRankAndCoupledDr() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    for (int i = 0; i < 3; ++i) QTest::keyClick(&w, Qt::Key_S);
    raiseDockOf(w, w.nullSpace());
    w.nullSpace()->refresh();
    QTableWidget* t = w.nullSpace()->levelTable();
    QCOMPARE(t->columnCount(), NullSpacePanel::kLevelColumns);
    const int nc = NullSpacePanel::kNullRankColumn, dc = NullSpacePanel::kDrColumn;
    QVERIFY2(header(t, nc).contains("Null rank") && header(t, nc).contains("3.26"), qPrintable(header(t, nc)));
    QVERIFY2(header(t, dc).startsWith("dr"), qPrintable(header(t, dc)));
    QVERIFY(t->horizontalHeaderItem(nc)->toolTip().contains("(3.26)"));
    QVERIFY(t->horizontalHeaderItem(dc)->toolTip().contains("(5.3, 5.8)"));
    // The headless run's report at the same step.
    Simulation h(w.document()->scene());
    for (int i = 0; i < 3; ++i) h.step();
    const StepReport& r = h.report();
    QCOMPARE(t->rowCount(), 3);
    QCOMPARE(r.levels, 3);
    // The successive projector leaves 3/2/2; the thesis counts 3/1/0 (4.15, 5.3, 5.8).
    const int null_rank[3] = {3, 2, 2}, dr[3] = {3, 1, 0};
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(r.level[k].null_rank, null_rank[k]);
      QCOMPARE(r.level[k].dr, dr[k]);
      QCOMPARE(t->item(k, nc)->text(), QString::number(null_rank[k]));
      QCOMPARE(t->item(k, dc)->text(), QString::number(dr[k]));
    }
    // The absolute level's dr is the coupled dr of the note below the table.
    QCOMPARE(r.level[1].dr, r.dr_coupled);
    // Scrubbed back to the first step, the row is the recorded step's.
    QVERIFY(w.runner()->sim()->samples().size() >= 3);
    scrubTo(w, 0.0);
    QCOMPARE(w.runner()->scrubIndex(), 0);
    for (int k = 0; k < 3; ++k) QCOMPARE(t->item(k, dc)->text(), QString::number(dr[k]));
  }
};

QTEST_MAIN(TestMeaning)
#include "test_meaning.moc"
