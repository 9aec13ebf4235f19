// Simulation > Sweep (issue 23), as a student uses it: the dialog opened from the menu,
// values typed and Run clicked; the rows are those of headless --sweep with the same values,
// bit for bit; the figure fills in, reads out on hover and opens a clicked run as compare B;
// Cancel stops within a second; bad input is refused in the dialog naming the reason; a
// lesson's suggested sweep is two clicks away.
#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QHeaderView>
#include <QTemporaryDir>
#include <QtCharts/QChartView>
#include <QtCharts/QScatterSeries>
#include <QtTest>
#include <chrono>

#include "classroom_util.h"
#include "tests/common/run_app.h"
#include "widget_test_util.h"
#include "widgets/main_window.h"
#include "widgets/plots.h"
#include "widgets/sweep_dialog.h"

using namespace dal;
using dal::test::clickMenuAction;
using dal::test::openWindow;
using dal::test::preset;

namespace {

SweepDialog* openDialog(MainWindow& w) {
  if (!clickMenuAction(w, "Simulation", "sweepAction")) return nullptr;
  auto* d = w.findChild<SweepDialog*>();
  if (!d || !QTest::qWaitForWindowExposed(d)) return nullptr;
  return d;
}

template <class T>
T* part(SweepDialog* d, const char* name) {
  return d->findChild<T*>(QString::fromLatin1(name));
}

/// Replaces the text of a line edit (or an editable combo's) as typing does.
void typeInto(QWidget* w, const QString& text) {
  QLineEdit* e = qobject_cast<QLineEdit*>(w);
  if (auto* c = qobject_cast<QComboBox*>(w)) e = c->lineEdit();
  QVERIFY(e);
  e->setFocus();
  QTest::mouseDClick(e, Qt::LeftButton);
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
}

void clickRun(SweepDialog* d) { QTest::mouseClick(part<QPushButton>(d, "sweepRun"), Qt::LeftButton); }

bool waitDone(SweepDialog* d, int ms = 120000) {
  QElapsedTimer t;
  t.start();
  while (d->running() && t.elapsed() < ms) QTest::qWait(20);
  return !d->running();
}

QString readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}


/// Why the dialog's table does not show the rows of `csv` (the sweep's CSV), empty when it
/// does: the same columns, one row per finished run in run order, every number as the CSV's
/// to the 8 digits the table shows.
QString tableDiffersFromCsv(SweepDialog* d, const QString& csv) {
  auto* t = part<QTableWidget>(d, "sweepTable");
  if (!t) return "no table";
  QStringList lines = csv.split('\n', Qt::SkipEmptyParts);
  if (lines.isEmpty()) return "empty CSV";
  const QStringList head = lines.takeFirst().split(',');
  if (t->columnCount() != head.size()) return QString("%1 columns, the CSV %2").arg(t->columnCount()).arg(head.size());
  for (int c = 0; c < head.size(); ++c)
    if (t->horizontalHeaderItem(c)->text() != head[c])
      return QString("column %1 is %2, the CSV's %3").arg(c).arg(t->horizontalHeaderItem(c)->text(), head[c]);
  if (t->rowCount() != lines.size()) return QString("%1 rows, the CSV %2").arg(t->rowCount()).arg(lines.size());
  for (int r = 0; r < lines.size(); ++r) {
    const QStringList cells = lines[r].split(',');
    for (int c = 0; c < head.size(); ++c) {
      const QString shown = t->item(r, c) ? t->item(r, c)->text() : QString();
      QString want = cells.value(c);
      if (head[c] == "passed") want = want == "1" ? "yes" : "no";
      else if (!want.isEmpty() && c > 0) want = QString::number(want.toDouble(), 'g', 8);
      const bool same = c > 0 && c <= static_cast<int>(head.indexOf("passed")) - 1
                            ? shown.toDouble() == cells.value(c).toDouble()  // the typed value
                            : shown == want;
      if (!same) return QString("row %1, %2: %3, the CSV %4").arg(r).arg(head[c], shown, cells.value(c));
    }
  }
  return {};
}

}  // namespace

class TestSweep : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  // The window's sweep gives the rows of headless --sweep with the same values, bit for bit.
  void typedSweepEqualsHeadless() {
    MainWindow w;
    const QString file = preset("fault_tolerance_q1_50_t5");
    QVERIFY(openWindow(w, file));
    SweepDialog* d = openDialog(w);
    QVERIFY(d);
    typeInto(part<QComboBox>(d, "sweepPath1"), "faults[0].time");
    typeInto(part<QLineEdit>(d, "sweepValues1"), "5,7");
    QTest::mouseClick(part<QCheckBox>(d, "sweepOn2"), Qt::LeftButton);
    QVERIFY(part<QComboBox>(d, "sweepPath2")->isEnabled());
    typeInto(part<QComboBox>(d, "sweepPath2"), "faults[0].reduction");
    // from / to / steps fill the list.
    typeInto(part<QLineEdit>(d, "sweepFrom2"), "0.5");
    typeInto(part<QLineEdit>(d, "sweepTo2"), "0.8");
    auto* steps = part<QSpinBox>(d, "sweepSteps2");
    steps->setFocus();
    steps->selectAll();
    QTest::keyClicks(steps, "2");
    QTest::mouseClick(part<QPushButton>(d, "sweepFill2"), Qt::LeftButton);
    QCOMPARE(part<QLineEdit>(d, "sweepValues2")->text(), QString("0.5,0.8"));
    typeInto(part<QComboBox>(d, "sweepMetric"), "fault_r_*");
    QSignalSpy finished(d, &SweepDialog::sweepFinished);
    clickRun(d);
    QVERIFY2(d->running() || finished.count() == 1, qPrintable(d->status()));
    QVERIFY(waitDone(d));
    QCOMPARE(finished.count(), 1);
    QCOMPARE(finished[0][0].toBool(), false);
    QCOMPARE(d->finishedRuns(), 4);

    QTemporaryDir tmp;
    const dal::testing::AppResult r = dal::testing::runApp(
        {"--headless", file, "--sweep", "faults[0].time=5,7", "--sweep", "faults[0].reduction=0.5,0.8",
         "--sweep-metric", "fault_r_*", "--out", tmp.path(), "--quiet"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    const QString headless = readAll(tmp.filePath("sweep.csv"));
    QVERIFY(!headless.isEmpty());
    QCOMPARE(d->csv(), headless);
    QVERIFY(d->exportTable(tmp.filePath("window.csv")));
    QCOMPARE(readAll(tmp.filePath("window.csv")), headless);
    const QString table = tableDiffersFromCsv(d, headless);
    QVERIFY2(table.isEmpty(), qPrintable(table));

    // The figure: 4 runs x 6 joints, a read-out at each point, PNG and SVG exports.
    QCOMPARE(d->pointCount(), 24);
    QChart* c = d->chartView()->chart();
    QScatterSeries* dots = nullptr;
    for (QAbstractSeries* s : c->series())
      if (auto* x = qobject_cast<QScatterSeries*>(s); x && !dots) dots = x;
    QVERIFY(dots && dots->count() == 2);
    const QPoint at = d->chartView()->mapFromScene(c->mapToScene(c->mapToPosition(dots->at(1), dots)));
    const QString ro = d->readoutAt(at);
    QVERIFY2(ro.contains("fault_r_A1") && ro.contains("faults[0].time = 7") &&
                 ro.contains(QString::number(dots->at(1).y(), 'g', 8)),
             qPrintable(ro));
    QVERIFY(d->exportFigure(tmp.filePath("fig.png")));
    QVERIFY(d->exportFigure(tmp.filePath("fig.svg")));
    QVERIFY(!QImage(tmp.filePath("fig.png")).isNull());
    QVERIFY(readAll(tmp.filePath("fig.svg")).contains("<svg"));
    QVERIFY(!QFile::exists(tmp.filePath("fig.svg.png")));
    QString why;
    QVERIFY(!d->exportFigure(tmp.filePath("fig.jpg"), &why));
    QVERIFY2(why.contains(".png or .svg"), qPrintable(why));

    // A click on a point opens that run as compare B.
    QTest::mouseClick(d->chartView()->viewport(), Qt::LeftButton, {}, at);
    QTRY_VERIFY_WITH_TIMEOUT(w.runner()->labelB().contains("sweep run"), 5000);
    QVERIFY2(w.runner()->labelB().contains("faults[0].time=7"), qPrintable(w.runner()->labelB()));

    // Run again under the same columns: the table shows the new sweep's two rows only.
    typeInto(part<QLineEdit>(d, "sweepValues1"), "7");
    clickRun(d);
    QVERIFY(waitDone(d));
    QCOMPARE(d->finishedRuns(), 2);
    const QString again = tableDiffersFromCsv(d, d->csv());
    QVERIFY2(again.isEmpty(), qPrintable(again));
  }

  // Bad input is refused in the dialog with the reason, before any run; Cancel stops every
  // worker within a second and the table keeps only what finished.
  void refusedAndCancelled() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_q1_50_t5")));
    SweepDialog* d = openDialog(w);
    QVERIFY(d);
    // Types path, values and quantity, clicks Run: refused, the status naming `why`.
    auto refused = [&](const char* path, const char* values, const char* metric, const char* why) {
      typeInto(part<QComboBox>(d, "sweepPath1"), path);
      typeInto(part<QLineEdit>(d, "sweepValues1"), values);
      typeInto(part<QComboBox>(d, "sweepMetric"), metric);
      clickRun(d);
      return !d->running() && d->status().contains(why);
    };
    QVERIFY2(refused("tasks[9].gain", "1,2", "final_r_*", "tasks[9]"), qPrintable(d->status()));
    QVERIFY2(refused("tasks[0].gain", "1,,2", "final_r_*", "empty value"), qPrintable(d->status()));
    QVERIFY2(refused("tasks[0].gain", "fast", "final_r_*", "tasks[0].gain"), qPrintable(d->status()));
    QVERIFY2(refused("tasks[0].gain", "1", "no_such_metric", "no_such_metric"), qPrintable(d->status()));

    // Four long runs: cancelled mid-run.
    typeInto(part<QComboBox>(d, "sweepPath1"), "sim.duration");
    typeInto(part<QLineEdit>(d, "sweepValues1"), "400,401,402,403");
    typeInto(part<QComboBox>(d, "sweepMetric"), "final_r_*");
    clickRun(d);
    QVERIFY2(d->running(), qPrintable(d->status()));
    QTest::qWait(300);
    const auto t0 = std::chrono::steady_clock::now();
    QTest::mouseClick(part<QPushButton>(d, "sweepCancel"), Qt::LeftButton);
    QVERIFY(waitDone(d, 5000));
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    QVERIFY2(took < 1.0, qPrintable(QString::number(took)));
    QCOMPARE(d->finishedRuns(), 0);
    QVERIFY2(d->status().startsWith("Cancelled"), qPrintable(d->status()));
    QTemporaryDir tmp;
    QString why;
    QVERIFY(!d->exportFigure(tmp.filePath("none.png"), &why));
    QVERIFY(!QFile::exists(tmp.filePath("none.png")));
    // The dialog runs again after a cancel.
    typeInto(part<QLineEdit>(d, "sweepValues1"), "0.5");
    clickRun(d);
    QVERIFY(waitDone(d));
    QCOMPARE(d->finishedRuns(), 1);
    // The table shows this sweep's one row, none left from the cancelled one.
    const QString table = tableDiffersFromCsv(d, d->csv());
    QVERIFY2(table.isEmpty(), qPrintable(table));
  }

  // The open dialog follows the scene: another preset opened, an edit undone.
  void dialogFollowsTheScene() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_q1_50_t5")));
    SweepDialog* d = openDialog(w);
    QVERIFY(d);
    auto* sug = part<QComboBox>(d, "sweepSuggestion");
    QCOMPARE(sug->count(), 4);  // "(choose one)" and the scene's three
    typeInto(part<QComboBox>(d, "sweepPath1"), "controller.damping");
    QVERIFY(w.openFile(preset("obstacle_wheelchair")));
    QCOMPARE(sug->count(), 1);
    QVERIFY(!sug->isEnabled());
    auto* path = part<QComboBox>(d, "sweepPath1");
    QCOMPARE(path->currentText(), QString("controller.damping"));  // the choice is kept
    QVERIFY(path->findText("tasks[2].threshold") >= 0);             // the wheelchair's obstacle task
    QVERIFY(path->findText("faults[0].time") < 0);                  // the fault scene's fault is gone
  }

  // The plot menus and chart titles are the catalogue's plotted quantities, in its order.
  void plotsNameTheCatalogue() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    for (int i = 0; i < 2; ++i) {
      QComboBox* c = w.plots()->picker(i);
      QCOMPARE(c->count(), kPlottedQuantities);
      for (int k = 0; k < kPlottedQuantities; ++k)
        QCOMPARE(c->itemText(k), QString::fromStdString(quantity(static_cast<QuantityId>(k)).label));
      QVERIFY(w.plots()->chart(i)->chart()->title().startsWith(
          QString::fromStdString(quantity(w.plots()->chart(i)->quantity()).label)));
    }
  }

  // The fault lesson's Figure 6.3: Simulation > Suggested sweeps > its entry, two clicks.
  void suggestedSweepInTwoClicks() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_q1_50_t5")));
    QMenu* m = nullptr;
    for (QAction* top : w.menuBar()->actions())
      if (top->menu() && top->text().remove('&') == "Simulation")
        for (QAction* a : top->menu()->actions())
          if (a->menu() && a->menu()->objectName() == "sweepMenu") m = a->menu();
    QVERIFY(m);
    QVERIFY(dal::test::clickInMenu(w, m, "sweepSuggestion0"));
    auto* d = w.findChild<SweepDialog*>();
    QVERIFY(d);
    QVERIFY(waitDone(d));
    QCOMPARE(d->totalRuns(), 7);
    QCOMPARE(d->finishedRuns(), 7);
    QCOMPARE(d->pointCount(), 7 * 6);
    QVERIFY(d->chartView()->chart()->title().contains("fault_r_*"));
    // What the lesson says of it: every r_i at the fault within 0.553-0.595 at 0.01 m/s.
    const QStringList rows = d->csv().split('\n', Qt::SkipEmptyParts);
    const QStringList head = rows[0].split(',');
    for (int r = 1; r < rows.size(); ++r) {
      const QStringList v = rows[r].split(',');
      for (int k = 0; k < head.size(); ++k)
        if (head[k].startsWith("fault_r_")) {
          const double x = v[k].toDouble();
          QVERIFY2(x > 0.553 && x < 0.596, qPrintable(head[k] + " = " + v[k]));
        }
    }
  }
};

QTEST_MAIN(TestSweep)
#include "test_sweep.moc"
