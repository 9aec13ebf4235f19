#pragma once
// Helpers of the classroom suites: open a preset, run it headless, play it to its end, scrub
// the timeline, read the joint table and the plot read-outs, by QTest input only.
#include <QComboBox>
#include <QDockWidget>
#include <QRegularExpression>
#include <QtTest>

#include "core/io/scene_io.h"
#include "widget_test_util.h"
#include "widgets/main_window.h"

namespace dal::test {

inline QString preset(const QString& name) { return MainWindow::scenesDir() + "/" + name + ".json"; }

/// The same scene run headless to its duration (or `steps` steps).
inline std::vector<Sample> headless(const QString& file, int steps = -1) {
  const Scene s = loadScene(file.toStdString()).scene;
  Simulation h(s);
  if (steps < 0)
    h.run();
  else
    for (int i = 0; i < steps; ++i) h.step();
  return h.samples();
}

/// The first number after `key` in `text` ("d = 12.3 mm" -> 12.3 for "d ="); NaN if absent.
inline double numberAfter(const QString& text, const QString& key) {
  const int i = text.indexOf(key);
  if (i < 0) return NAN;
  static const QRegularExpression num("[-+]?(\\d+\\.?\\d*|\\.\\d+)([eE][-+]?\\d+)?");
  const auto m = num.match(text, i + key.size());
  return m.hasMatch() ? m.captured(0).toDouble() : NAN;
}

/// Presses ] up to 10x, Space, and waits until the run stops at its duration.
inline bool playToEnd(MainWindow& w, int timeout_ms = 60000) {
  for (int i = 0; i < 4; ++i) QTest::keyClick(&w, Qt::Key_BracketRight);
  QTest::keyClick(&w, Qt::Key_Space);
  if (!w.runner()->playing()) return false;
  QElapsedTimer c;
  c.start();
  while (w.runner()->playing() && c.elapsed() < timeout_ms) QTest::qWait(20);
  QTest::qWait(250);  // the panel and plot ticks after the last step
  return !w.runner()->playing();
}

/// Drags the timeline's handle to `fraction` of its groove (0 = start, 1 = live end).
inline void scrubTo(MainWindow& w, double fraction) {
  QSlider* sl = w.plots()->timeline();
  const int len = sl->style()->pixelMetric(QStyle::PM_SliderLength, nullptr, sl);
  const int span = sl->width() - len;
  const int x0 = QStyle::sliderPositionFromValue(sl->minimum(), sl->maximum(), sl->value(), span) + len / 2;
  const int x1 = static_cast<int>(fraction * span) + len / 2;
  const int y = sl->height() / 2;
  QTest::mousePress(sl, Qt::LeftButton, {}, QPoint(x0, y));
  for (int k = 1; k <= 5; ++k) QTest::mouseMove(sl, QPoint(x0 + (x1 - x0) * k / 5, y));
  QTest::mouseRelease(sl, Qt::LeftButton, {}, QPoint(x1, y));
  QTest::qWait(50);
}

/// Row of the joint table whose first cell is `name` ("A q1"), -1 if none.
inline int jointRow(MainWindow& w, const QString& name) {
  QTableWidget* t = w.jointTable()->table();
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0) && t->item(r, 0)->text() == name) return r;
  return -1;
}
inline QString cell(MainWindow& w, int row, int col) {
  QTableWidgetItem* it = w.jointTable()->table()->item(row, col);
  return it ? it->text() : QString();
}
/// Shows the tab of the dock holding `panel` (as a click on its tab does).
inline void raiseDockOf(MainWindow& w, QWidget* panel) {
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->widget() && d->widget()->isAncestorOf(panel)) d->raise();
  QTest::qWait(30);
}

/// Shows the joint table's dock tab (as a click on its tab does) and refreshes it.
inline void showJoints(MainWindow& w) {
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->widget() == w.jointTable()) d->raise();
  QTest::qWait(30);
  w.jointTable()->refresh();
}

/// Moves the pointer over chart i at time t; returns the read-out shown.
inline QString hover(MainWindow& w, int i, double t) {
  PlotChart* c = w.plots()->chart(i);
  c->refresh(0);
  const QRectF a = c->chart()->plotArea();
  const auto* ax = static_cast<QValueAxis*>(c->chart()->axes(Qt::Horizontal).first());
  const double x = a.left() + (t - ax->min()) / (ax->max() - ax->min()) * a.width();
  QTest::mouseMove(c->viewport(), QPoint(static_cast<int>(std::lround(x)), static_cast<int>(a.center().y())));
  QTest::qWait(20);
  return c->readout();
}

/// Picks quantity q in chart i through its combo box, by keys (Home, then Down k times).
inline void pick(MainWindow& w, int i, PlotQuantity q) {
  QComboBox* cb = w.plots()->picker(i);
  cb->setFocus();
  QTest::keyClick(cb, Qt::Key_Home);
  for (int k = 0; k < static_cast<int>(q); ++k) QTest::keyClick(cb, Qt::Key_Down);
  QCOMPARE(cb->currentIndex(), static_cast<int>(q));
  w.plots()->refresh();
}

}  // namespace dal::test
