// Nothing cut at 1280x800 (issue 24, point 3): the window at 1280x800 on presets of every
// size (a sandbox, the wheelchair, a 110 s joint-limit run, Baxter's 14 joints, a fault),
// run a little, each dock tab clicked in turn; then every shown label, button, combo box,
// dock tab, table header and cell, text view, plot title and legend, plot read-out and scene
// label (the 2D view's, the 3D view's for Baxter) is checked
// for elided or clipped text (cut_text_util.h). Compare mode side by side too, both halves.
#include <QMenuBar>
#include <QScrollBar>
#include <QTabBar>
#include <QTableWidget>
#include <QtTest>

#include "classroom_util.h"
#include "cut_text_util.h"
#include "widget_test_util.h"
#include "widgets/main_window.h"

using namespace dal;
using namespace dal::test;

namespace {

/// Everything cut in what the window shows now (no input).
QStringList cutsNow(MainWindow& w) {
  // The Parameters dock lists every value of the scene (60-100 rows, found by its filter),
  // a row read at a time: a path and a 7-joint vector alone are over 500 px, so no four
  // columns fit its 300 px dock. Its columns are as wide as their longest text and its
  // horizontal scroll bar reaches the range column: sideways scrolling is allowed for it,
  // every cell is still checked whole, and each column partly shown shows its title. Every
  // other table is read side by side.
  QStringList out = cutTexts(&w, {"parameterTable"});
  // The docks read whole while a run plays show all of their lines. Not yet the Null space
  // dock (left open, issue 24.3): its redundancy note and share lines keep a fixed room (five
  // and four lines) so that a changing text does not re-lay out the dock and repaint its bars
  // at every panel tick (widgets_test_mainwindow docksRefreshAtPanelRate), and with the
  // six-column level table and its two-line headers the last 12-37 px lie below the 439 px
  // dock at 1280x800 (122 px in compare mode, with a row per run and B - A): they are reached
  // by its vertical scroll bar (cutTexts checks that every line is reachable), not shown at
  // once. Compare mode's level table scrolls anyway. The
  // other docks are read a part at a time (the settings' fields, a lesson's or an exercise's
  // text, a table of every joint, the equations) and scroll by design: for them, too, every
  // line is only checked to be reachable.
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->windowTitle() == "Task stack" || d->windowTitle() == "Plots")
      if (const QString s = dockScrolls(d); !s.isEmpty()) out << s;
  // The task stack's table itself shows every task (it scrolled the sandbox's fourth away).
  if (QTableWidget* t = w.tasks()->table(); shownOnScreen(t) && t->verticalScrollBar()->maximum() > 0)
    out << QString("dock 'Task stack': the task table scrolls %1 px to its last task").arg(t->verticalScrollBar()->maximum());
  for (int i = 0; i < 2; ++i) out << legendCuts(w.plots()->chart(i));
  if (w.is3D()) {
    out << labelCuts(w.view3d());
  } else {
    out << labelCuts(w.view(), w.compareSplit() ? "scene view (run A)" : "scene view");
    if (w.compareSplit()) out << labelCuts(w.viewB(), "scene view (run B)");
  }
  return out;
}

/// Clicks each tab of each dock tab bar in turn and collects what is cut on each; hovers the
/// plots once while they show. Findings once each, in the order found.
QStringList walkTabs(MainWindow& w) {
  QStringList out;
  auto add = [&out](const QStringList& l) {
    for (const QString& s : l)
      if (!out.contains(s)) out << s;
  };
  add(cutsNow(w));
  bool hovered = false;
  for (QTabBar* bar : w.findChildren<QTabBar*>()) {
    if (bar->parentWidget() != &w || !bar->isVisible()) continue;  // the dock areas' tab bars
    for (int i = 0; i < bar->count(); ++i) {
      QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(i).center());
      QTest::qWait(80);
      add(cutsNow(w));
      if (!hovered && w.plots()->isVisible() && !w.plots()->visibleRegion().isEmpty()) {
        hovered = true;
        for (int k = 0; k < 2; ++k) add(hoverCuts(w.plots()->chart(k)));
      }
    }
  }
  return out;
}

}  // namespace

class TestNothingCut : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void presets_data() {
    QTest::addColumn<QString>("scene");
    for (const char* s : {"sandbox", "obstacle_wheelchair", "joint_limits_case_III", "baxter_circle_case_III",
                          "fault_tolerance_q1_50_t5", "hierarchy_example"})
      QTest::newRow(s) << QString(s);
  }
  void presets() {
    QFETCH(QString, scene);
    MainWindow w;
    QVERIFY(openWindow(w, preset(scene)));
    QCOMPARE(w.size(), QSize(1280, 800));
    // Play a little (the read-outs, tables and plots fill), then pause and step.
    QTest::keyClick(&w, Qt::Key_Space);
    QTest::qWait(700);
    QTest::keyClick(&w, Qt::Key_Space);
    for (int i = 0; i < 5; ++i) QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(300);  // the panel and plot ticks
    QVERIFY(w.runner()->sim()->steps() > 5);
    const QStringList cuts = walkTabs(w);
    for (const QString& c : cuts) qWarning().noquote() << c;
    QVERIFY2(cuts.isEmpty(), qPrintable(QString("%1 cut at 1280x800 (listed above)").arg(cuts.size())));
  }

  // Run B opened from a sweep point names its values: over the joint plot (six joints'
  // legend below it) the whole label took three title lines and left the plot 15 px, its
  // tick labels elided.
  void compareWithALongLabel() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_fast_q1_80_t5")));
    Comparison c;
    c.label = "sweep run 7: faults[0].time=8 faults[0].reduction=0.8";  // as the sweep dialog once named it
    c.set = {{"faults[0].time", "8"}, {"faults[0].reduction", "0.8"}};
    QVERIFY(w.compareWith(c));
    QTest::keyClick(&w, Qt::Key_Space);
    QTest::qWait(700);
    QTest::keyClick(&w, Qt::Key_Space);
    QTest::qWait(300);
    const QStringList cuts = walkTabs(w);
    for (const QString& c : cuts) qWarning().noquote() << c;
    QVERIFY2(cuts.isEmpty(), qPrintable(QString("%1 cut at 1280x800 in compare mode (listed above)").arg(cuts.size())));
  }

  void compareSideBySide() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    QVERIFY(clickInMenu(w, compareMenu(w), "compare0"));
    QVERIFY(w.runner()->simB());
    for (int i = 0; i < 40; ++i) QTest::keyClick(&w, Qt::Key_S);
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QTest::qWait(300);
    QVERIFY(w.compareSplit() && w.viewB()->isVisible());
    const QStringList cuts = walkTabs(w);
    for (const QString& c : cuts) qWarning().noquote() << c;
    QVERIFY2(cuts.isEmpty(), qPrintable(QString("%1 cut at 1280x800 in compare mode (listed above)").arg(cuts.size())));
  }
};

QTEST_MAIN(TestNothingCut)
#include "test_nothing_cut.moc"
