// Issue 24 point 2: every action that changes the document, the run or the scene (undo,
// redo, open, reset, compare on/off, replay on/off) leaves every view as a fresh start in
// that state shows it. Each action is done by input (keys, menu clicks, drags, buttons);
// the views are then read as a student reads them (each dock raised in turn) and compared,
// line by line, with a fresh window brought to the same state.
#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>

#include "classroom_util.h"
#include "core/world/world.h"
#include "widgets/main_window.h"

using namespace dal;
using namespace dal::test;

namespace {

QStringList tableText(const QString& name, QTableWidget* t) {
  QStringList out;
  for (int r = 0; r < t->rowCount(); ++r) {
    QStringList row;
    for (int c = 0; c < t->columnCount(); ++c) {
      QString v = t->item(r, c) ? t->item(r, c)->text() : QString();
      // Cells that are widgets (the task stack's switches, priorities and gains).
      if (auto* b = qobject_cast<QCheckBox*>(t->cellWidget(r, c))) v += b->isChecked() ? "[x]" : "[ ]";
      if (auto* sp = qobject_cast<QAbstractSpinBox*>(t->cellWidget(r, c))) v += sp->text();
      if (auto* cb = qobject_cast<QComboBox*>(t->cellWidget(r, c))) v += cb->currentText();
      row << v;
    }
    out << QString("%1[%2]: %3").arg(name).arg(r).arg(row.join(" | "));
  }
  return out;
}

/// Every view's content as text: the scene read-out, both plots, the timeline, the task,
/// null-space, joint and SNS tables, the replay dock and which central view shows. Each dock
/// is raised first (a hidden panel refreshes when shown) and given a panel tick.
QStringList shown(MainWindow& w) {
  QTest::qWait(250);
  QStringList out;
  out << "title: " + w.windowTitle();
  out << "readout: " + w.view()->readoutText();
  raiseDockOf(w, w.plots());
  QTest::qWait(250);
  for (int i = 0; i < 2; ++i) out << QString("plot %1: ").arg(i) + w.plots()->chart(i)->shownState();
  QSlider* tl = w.plots()->timeline();
  out << QString("timeline: %1 of %2..%3, %4").arg(tl->value()).arg(tl->minimum()).arg(tl->maximum()).arg(w.plots()->timeLabel()->text());
  out << tableText("tasks", w.tasks()->table());
  raiseDockOf(w, w.nullSpace());
  QTest::qWait(250);
  out << tableText("levels", w.nullSpace()->levelTable()) << "share: " + w.nullSpace()->shareLabel()->text();
  raiseDockOf(w, w.jointTable());
  QTest::qWait(250);
  out << tableText("joints", w.jointTable()->table()) << "joints: " + w.jointTable()->summary()->text();
  raiseDockOf(w, w.snsIterations());
  QTest::qWait(250);
  out << tableText("sns", w.snsIterations()->table()) << "sns: " + w.snsIterations()->header()->text();
  raiseDockOf(w, w.replayPanel());
  out << QString("replay: active %1, report '%2'").arg(w.replayPanel()->active()).arg(w.replayPanel()->report());
  out << QString("central: 3D %1, split %2").arg(w.is3D()).arg(w.compareSplit());
  raiseDockOf(w, w.plots());
  raiseDockOf(w, w.nullSpace());
  return out;
}

/// Fails naming the first differing line.
bool sameViews(const QStringList& a, const QStringList& b, QString* why) {
  for (int i = 0; i < std::max(a.size(), b.size()); ++i)
    if (a.value(i) != b.value(i)) {
      *why = QString("line %1:\n  after the action: %2\n  fresh window:     %3").arg(i).arg(a.value(i), b.value(i));
      return false;
    }
  return true;
}

void steps(MainWindow& w, int n) {
  for (int i = 0; i < n; ++i) QTest::keyClick(&w, Qt::Key_S);
}

QMenu* subMenu(MainWindow& w, const QString& top, const QString& sub) {
  for (QAction* t : w.menuBar()->actions())
    if (t->menu() && t->text().remove('&') == top)
      for (QAction* a : t->menu()->actions())
        if (a->menu() && a->text().remove('&') == sub) return a->menu();
  return nullptr;
}

/// The contacts and closest distance a world built afresh from `s` shows with the arms at q.
std::pair<int, double> freshWorld(const Scene& s, const VecN& q) {
  World world(s);
  std::array<ChainData, 2> ch;
  for (size_t a = 0, off = 0; a < s.arms.size(); off += s.arms[a].model.dof(), ++a)
    forwardKinematics(s.arms[a].model, s.arms[a].base, q.data() + off, ch[a]);
  world.syncArms(ch.data(), static_cast<int>(s.arms.size()));
  world.refreshContacts();
  return {world.contactCount(), world.closest().valid ? world.closest().distance : INFINITY};
}

}  // namespace

class TestFreshViews : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void undoAndRedoOfABottleDragShowTheBottleWhereItIs() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    steps(w, 10);
    // Drag the bottle onto the middle of arm A's second link, then run a few steps in contact.
    const Simulation* sim = w.runner()->sim();
    const ChainData& a = sim->controller().chain(0);
    const Vec3 mid = 0.5 * (a.frames[1].translation() + a.frames[2].translation());
    const Vec3 c0 = w.document()->scene().obstacles[0].center;
    const QPoint p0 = w.view()->toScreen(c0).toPoint(), p1 = w.view()->toScreen(mid).toPoint();
    QTest::mousePress(w.view(), Qt::LeftButton, {}, p0);
    for (int k = 1; k <= 6; ++k) QTest::mouseMove(w.view(), p0 + (p1 - p0) * k / 6);
    QTest::mouseRelease(w.view(), Qt::LeftButton, {}, p1);
    QVERIFY((w.document()->scene().obstacles[0].center - c0).norm() > 0.05);
    steps(w, 5);
    QTest::qWait(150);
    QVERIFY2(numberAfter(w.view()->readoutText(), "contacts:") > 0, qPrintable(w.view()->readoutText()));

    auto check = [&](const char* what) {
      QTest::qWait(150);
      const auto [contacts, d] = freshWorld(w.document()->scene(), w.runner()->sim()->q());
      const QString ro = w.view()->readoutText();
      const double shown_contacts = ro.contains("contacts:") ? numberAfter(ro, "contacts:") : 0;
      QVERIFY2(shown_contacts == contacts, qPrintable(QString("%1: fresh world %2 contacts; read-out: %3").arg(what).arg(contacts).arg(ro)));
      QVERIFY2(std::abs(numberAfter(ro, "closest obstacle d =") - std::round(1e4 * d) / 10) < 0.051,
               qPrintable(QString("%1: fresh world d = %2 mm; read-out: %3").arg(what).arg(1000 * d).arg(ro)));
      QCOMPARE(w.view()->showsLiveContacts(), true);
    };
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY((w.document()->scene().obstacles[0].center - c0).norm() < 1e-12);
    check("after Ctrl+Z");
    QVERIFY2(!w.view()->readoutText().contains("contacts:"), qPrintable(w.view()->readoutText()));
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QVERIFY((w.document()->scene().obstacles[0].center - c0).norm() > 0.05);
    check("after redo");
    QVERIFY2(w.view()->readoutText().contains("contacts:"), qPrintable(w.view()->readoutText()));
    // The run goes on from there: the next step shows the world's contacts and its own
    // report's distance (evaluated at the state before the step, as every step's read-out).
    steps(w, 1);
    QTest::qWait(150);
    const StepReport& r = w.runner()->sim()->report();
    QVERIFY(r.closest.valid);
    QCOMPARE(numberAfter(w.view()->readoutText(), "closest obstacle d ="), std::round(1e4 * r.closest.distance) / 10);
    QCOMPARE(numberAfter(w.view()->readoutText(), "contacts:"), double(w.runner()->sim()->world().contactCount()));
  }

  // The fresh window of each comparison is made after the acted-on one is gone: two windows
  // at once share their key shortcuts (S, R, Space) and a key may reach the wrong one.
  void openingAnotherPresetShowsWhatAFreshWindowShows() {
    QStringList after;
    double duration = 0;
    {
      MainWindow w;
      QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
      QVERIFY(playToEnd(w));  // at x10 (the speed is the user's and stays)
      QVERIFY(clickInMenu(w, subMenu(w, "File", "Presets"), "preset:joint_limits_case_I"));
      QVERIFY(w.document()->filePath().endsWith("joint_limits_case_I.json"));
      after = shown(w);
      duration = w.document()->scene().duration;
    }
    MainWindow fresh;
    QVERIFY(openWindow(fresh, preset("joint_limits_case_I")));
    for (int i = 0; i < 4; ++i) QTest::keyClick(&fresh, Qt::Key_BracketRight);
    QString why;
    QVERIFY2(sameViews(after, shown(fresh), &why), qPrintable(why));
    // The time axis spans the new scene's duration, not the 6 s of the one before.
    QVERIFY2(after.join('\n').contains(QString("t [0, %1]").arg(duration)), qPrintable(after.join('\n')));
  }

  void resetShowsWhatAFreshStartShows() {
    QTemporaryDir dir;
    const QString file = dir.filePath("edited.json");
    QStringList after;
    {
      MainWindow w;
      QVERIFY(openWindow(w, preset("sandbox")));
      steps(w, 20);
      // An edit (a task switched off by its check box), saved, then more steps and R.
      QTableWidget* t = w.tasks()->table();
      auto* on = qobject_cast<QCheckBox*>(t->cellWidget(t->rowCount() - 1, 0));
      QVERIFY(on && on->isChecked());
      QTest::mouseClick(on, Qt::LeftButton, {}, QPoint(on->height() / 2, on->height() / 2));
      QVERIFY(!on->isChecked());
      QVERIFY(w.document()->isModified());
      QVERIFY(w.saveFile(file));
      steps(w, 15);
      QTest::keyClick(&w, Qt::Key_R);
      QCOMPARE(w.runner()->sim()->steps(), 0);
      after = shown(w);
    }
    MainWindow fresh;
    QVERIFY(openWindow(fresh, file));
    QString why;
    QVERIFY2(sameViews(after, shown(fresh), &why), qPrintable(why));
  }

  void compareOnAndOffShowWhatAFreshWindowShows() {
    QStringList fresh_on, fresh_off;
    {
      MainWindow f;
      QVERIFY(openWindow(f, preset("obstacle_wheelchair")));
      QVERIFY(clickInMenu(f, subMenu(f, "Simulation", "Compare with"), "compare0"));
      steps(f, 12);
      fresh_on = shown(f);
    }
    {
      MainWindow f;
      QVERIFY(openWindow(f, preset("obstacle_wheelchair")));
      steps(f, 15);
      fresh_off = shown(f);
    }
    QString why;
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    steps(w, 30);
    QMenu* cmp = subMenu(w, "Simulation", "Compare with");
    QVERIFY(clickInMenu(w, cmp, "compare0"));
    QCOMPARE(w.runner()->sim()->steps(), 0);  // both runs restart
    steps(w, 12);
    QCOMPARE(w.runner()->sim()->steps(), 12);
    QVERIFY2(sameViews(shown(w), fresh_on, &why), qPrintable(why));
    // Off: run A goes on where it was, every trace of run B gone.
    QVERIFY(clickInMenu(w, cmp, "compareOff"));
    steps(w, 3);
    const QStringList off = shown(w);
    QVERIFY2(!off.join('\n').contains("(B)") && !off.join('\n').contains("B: "), qPrintable(off.join('\n')));
    QVERIFY2(sameViews(off, fresh_off, &why), qPrintable(why));
  }

  void leavingAReplayShowsWhatAFreshWindowShows() {
    QStringList after;
    {
      MainWindow w;
      QVERIFY(openWindow(w, preset("sandbox")));
      QString err;
      QVERIFY2(w.replayPanel()->load(QFINDTESTDATA("../data/trajectories/ros_lwr_example.yaml"), "lwr4plus", &err),
               qPrintable(err));
      QVERIFY(w.is3D());
      QVERIFY(!w.replayPanel()->report().isEmpty());
      QPushButton* back = nullptr;
      for (QPushButton* b : w.replayPanel()->findChildren<QPushButton*>())
        if (b->text() == "Back to the scene") back = b;
      QVERIFY(back && back->isEnabled());
      raiseDockOf(w, w.replayPanel());
      QTest::mouseClick(back, Qt::LeftButton);
      QVERIFY(!w.replayPanel()->active());
      after = shown(w);
    }
    MainWindow fresh;
    QVERIFY(openWindow(fresh, preset("sandbox")));
    QString why;
    QVERIFY2(sameViews(after, shown(fresh), &why), qPrintable(why));
  }
};

QTEST_MAIN(TestFreshViews)
#include "test_fresh_views.moc"
