#pragma once
// Helpers shared by the widget suites (all run under Xvfb).
#include <QApplication>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPointer>
#include <QTimer>
#include <functional>
#include <memory>
#include <QMenuBar>
#include <QSet>
#include <QTableWidget>
#include <QtTest>

#include "widgets/main_window.h"

namespace dal::test {

/// Colours in an image, sampled every other pixel: a blank or background-only frame has few.
inline int distinctColours(const QImage& img) {
  QSet<QRgb> c;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) c.insert(img.pixel(x, y));
  return c.size();
}

/// Shows the window at 1280x800, waits until it is exposed and active (shortcuts need an
/// active window), then opens `file`; QVERIFY-friendly.
inline bool openWindow(MainWindow& w, const QString& file) {
  w.resize(1280, 800);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return false;
  w.activateWindow();
  if (!QTest::qWaitForWindowActive(&w)) return false;
  return w.openFile(file);
}

/// The master arm's end-effector position in the running simulation.
inline Vec3 masterEe(MainWindow& w) {
  const Simulation* sim = w.runner()->sim();
  return sim->controller().chain(sim->scene().master).ee.translation();
}

/// Pops `m` up (its aboutToShow fills it) and clicks its action `object`; false, with the
/// menu closed, when there is no such enabled action.
inline bool clickInMenu(MainWindow& w, QMenu* m, const QString& object) {
  if (!m) return false;
  m->popup(w.mapToGlobal(QPoint(200, 60)));
  if (!QTest::qWaitForWindowExposed(m)) return false;
  QAction* a = nullptr;
  for (QAction* x : m->actions())
    if (x->objectName() == object) a = x;
  if (!a || !a->isEnabled()) {
    m->close();
    return false;
  }
  QTest::mouseClick(m, Qt::LeftButton, {}, m->actionGeometry(a).center());
  QTest::qWait(50);
  return true;
}

/// Opens `title` (a top-level menu of the window) and clicks its action `object`.
inline bool clickMenuAction(MainWindow& w, const QString& title, const QString& object) {
  QMenu* m = nullptr;
  for (QAction* top : w.menuBar()->actions())
    if (top->menu() && top->text().remove('&') == title) m = top->menu();
  return clickInMenu(w, m, object);
}

/// The Simulation > Compare with submenu.
inline QMenu* compareMenu(MainWindow& w) {
  for (QAction* top : w.menuBar()->actions())
    if (top->menu() && top->text().remove('&') == "Simulation")
      for (QAction* a : top->menu()->actions())
        if (a->menu() && a->text().remove('&') == "Compare with") return a->menu();
  return nullptr;
}


/// Runs `act` on the next modal box or dialog within a few seconds of the event loop; the
/// timer dies with `ctx`. `seen` gets the dialog's class and text. Registered from inside a
/// dialog's handler, it waits for the dialog after that one (the current one is skipped
/// while it closes).
inline void onNextModal(QObject* ctx, QString* seen, std::function<void(QWidget*)> act) {
  auto* poll = new QTimer(ctx);
  // Up to 30 s: a file dialog on a loaded machine took longer than the 3 s this once waited,
  // and a dialog nobody answers hangs the suite.
  auto left = std::make_shared<int>(1000);
  QPointer<QWidget> current = QApplication::activeModalWidget();
  QObject::connect(poll, &QTimer::timeout, ctx, [poll, left, seen, act, current] {
    QWidget* m = QApplication::activeModalWidget();
    if (m && m == current) m = nullptr;
    if (!m && --*left > 0) return;
    poll->deleteLater();
    if (!m) return;
    if (auto* box = qobject_cast<QMessageBox*>(m))
      *seen = QString("QMessageBox: ") + box->text();
    else
      *seen = m->metaObject()->className();
    act(m);
  });
  poll->start(30);
}

/// Types `text` into the value cell of `row` of a table (the Parameters dock's) as a user
/// does: double-click, select all, type, Enter.
inline void typeValue(QTableWidget* t, int row, const QString& text) {
  t->scrollToItem(t->item(row, 1));
  const QRect r = t->visualItemRect(t->item(row, 1));
  QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, r.center());
  QTest::mouseDClick(t->viewport(), Qt::LeftButton, {}, r.center());
  QLineEdit* e = t->viewport()->findChild<QLineEdit*>();
  QVERIFY2(e, "no editor opened");
  e->selectAll();
  QTest::keyClicks(e, text);
  QTest::keyClick(e, Qt::Key_Return);
  QTest::qWait(10);
}

}  // namespace dal::test
