// Small screens (issue 18, point 4): the window fits 1024x600 at normal text and 1280x720
// at the largest text scale; the docks scroll instead of growing the window, the central
// view keeps a usable area and is not drawn over the docks, and after Ctrl+0 the docks
// return to the widths they had.
#include <QDockWidget>
#include <QtTest>

#include "widgets/main_window.h"
#include "widget_test_util.h"

using namespace dal;

namespace {

QList<QDockWidget*> shownDocks(MainWindow& w) {
  QList<QDockWidget*> out;
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->isVisible() && !d->visibleRegion().isEmpty()) out << d;  // not a tab behind another
  return out;
}

// The central view and every shown dock lie inside the window and do not overlap.
QString layoutProblem(MainWindow& w) {
  const QRect win(QPoint(0, 0), w.size());
  QWidget* c = w.centralWidget();
  const QRect cg(c->mapTo(&w, QPoint(0, 0)), c->size());
  if (cg.width() < 200 || cg.height() < 150)
    return QString("central view only %1x%2").arg(cg.width()).arg(cg.height());
  if (!win.contains(cg)) return "central view outside the window";
  for (QDockWidget* d : shownDocks(w)) {
    const QRect dg(d->mapTo(&w, QPoint(0, 0)), d->size());
    if (!win.contains(dg)) return d->windowTitle() + " outside the window";
    if (dg.intersects(cg)) return d->windowTitle() + " under the central view";
  }
  return {};
}

}  // namespace

class TestSmallScreen : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void fits_data() {
    QTest::addColumn<double>("scale");
    QTest::addColumn<QSize>("screen");
    QTest::newRow("1x at 1024x600") << 1.0 << QSize(1024, 600);
    QTest::newRow("largest text at 1280x720") << 3.0 << QSize(1280, 720);
  }
  void fits() {
    QFETCH(double, scale);
    QFETCH(QSize, screen);
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, MainWindow::scenesDir() + "/sandbox.json"));
    w.setUiScale(scale);
    QTest::qWait(50);
    const QSize min = w.minimumSizeHint().expandedTo(w.minimumSize());
    QVERIFY2(min.width() <= screen.width() && min.height() <= screen.height(),
             qPrintable(QString("minimum %1x%2").arg(min.width()).arg(min.height())));
    w.resize(screen);
    QTest::qWait(50);
    QCOMPARE(w.size(), screen);
    const QString problem = layoutProblem(w);
    QVERIFY2(problem.isEmpty(), qPrintable(problem));
  }

  void normalTextRestoresDockWidths() {
    MainWindow w;
    QVERIFY(dal::test::openWindow(w, MainWindow::scenesDir() + "/sandbox.json"));
    QTest::qWait(50);
    QMap<QString, int> before;
    for (QDockWidget* d : shownDocks(w)) before[d->windowTitle()] = d->width();
    for (int i = 0; i < 8; ++i) QTest::keyClick(&w, Qt::Key_Plus, Qt::ControlModifier);
    QTest::qWait(50);
    QVERIFY(w.uiScale() > 2);
    QTest::keyClick(&w, Qt::Key_0, Qt::ControlModifier);
    QTest::qWait(50);
    QCOMPARE(w.uiScale(), 1.0);
    for (QDockWidget* d : shownDocks(w))
      QVERIFY2(std::abs(d->width() - before.value(d->windowTitle())) <= 2,
               qPrintable(QString("%1: %2 px, was %3").arg(d->windowTitle()).arg(d->width()).arg(before.value(d->windowTitle()))));
  }
};

QTEST_MAIN(TestSmallScreen)
#include "test_small_screen.moc"
