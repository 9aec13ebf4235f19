// Issue 24, point 4 (what the numbers mean), driven by input and read back from the widgets
// against a headless run: the Null space table names both redundancy counts, a raised joint
// says which arm and which rule raised it, the export dialog lists each joint's range and
// margin, and times in a lesson are links that move the timeline there.
#include <QHeaderView>
#include <QStandardPaths>
#include <QTextBlock>
#include <QTextBrowser>
#include <QtTest>

#include "classroom_util.h"
#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"
#include "core/export/robot_export.h"
#include "widgets/export_dialog.h"

using namespace dal;
using namespace dal::test;

namespace {
/// Steps of a headless run of `file` until a joint is raised (5.14, 5.17); 0 if none is.
int firstRaisedStep(const QString& file, StepReport& r) {
  Simulation h(loadScene(file.toStdString()).scene);
  const double T = h.scene().duration;
  for (int n = 1; h.t() < T; ++n) {
    h.step();
    for (int i = 0; i < h.report().n; ++i)
      if (h.report().raised[i]) return r = h.report(), n;
  }
  return 0;
}

/// Document position of the middle of the link whose href is `href`, -1 if none.
int linkPosition(QTextBrowser* b, const QString& href) {
  for (QTextBlock bl = b->document()->begin(); bl.isValid(); bl = bl.next())
    for (auto it = bl.begin(); !it.atEnd(); ++it)
      if (it.fragment().charFormat().anchorHref() == href) return it.fragment().position() + it.fragment().length() / 2;
  return -1;
}
/// The text of the link whose href is `href`.
QString linkText(QTextBrowser* b, const QString& href) {
  for (QTextBlock bl = b->document()->begin(); bl.isValid(); bl = bl.next())
    for (auto it = bl.begin(); !it.atEnd(); ++it)
      if (it.fragment().charFormat().anchorHref() == href) return it.fragment().text();
  return {};
}
/// Scrolls the link into view and clicks it with the mouse.
bool clickLink(QTextBrowser* b, const QString& href) {
  const int pos = linkPosition(b, href);
  if (pos < 0) return false;
  QTextCursor c(b->document());
  c.setPosition(pos);
  b->setTextCursor(c);
  b->ensureCursorVisible();
  QApplication::processEvents();
  const QPoint p = b->cursorRect(c).center();
  QTest::mouseClick(b->viewport(), Qt::LeftButton, {}, p);
  QTest::qWait(50);
  return true;
}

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

  // ---- A raised joint says which arm and which rule raised it (section 5.2)
  void raisedJointNamesItsRule_data() {
    QTest::addColumn<QString>("scene");
    QTest::addColumn<int>("ruleA");  // RaisedBy of arm A's raised joints; None: A has none raised
    QTest::addColumn<int>("ruleB");
    // Case I: neither arm is redundant, I_AB replaces P_AB; no supervisor.
    QTest::newRow("case I") << "joint_limits_case_I" << int(RaisedBy::Identity) << int(RaisedBy::Identity);
    // Case III: A is not redundant, P_IB = [I 0; 0 P_B]; B's joints stay in its null space.
    QTest::newRow("case III") << "joint_limits_case_III" << int(RaisedBy::P_IB) << int(RaisedBy::None);
    // Baxter, Case III of 5.2.5 (sticky budget): the supervisor raises w1, for which its arm's
    // one redundant motion is taken by w0 (5.17).
    QTest::newRow("baxter III") << "baxter_circle_case_III_sticky" << int(RaisedBy::Supervisor) << int(RaisedBy::None);
  }
  void raisedJointNamesItsRule() {
    QFETCH(QString, scene);
    QFETCH(int, ruleA);
    QFETCH(int, ruleB);
    StepReport h;
    const int n = firstRaisedStep(preset(scene), h);
    QVERIFY2(n > 0, "a joint is raised in the run");
    MainWindow w;
    QVERIFY(openWindow(w, preset(scene)));
    const Scene& s = w.document()->scene();
    w.runner()->setMaxStepsPerTick(100000);
    for (int i = 0; i < n; ++i) QTest::keyClick(&w, Qt::Key_S);
    const StepReport& r = w.runner()->sim()->report();
    QCOMPARE(r.t, h.t);
    showJoints(w);
    const bool planar = s.space() == Space::Planar;
    if (planar) w.view()->repaint();
    const QString ro = planar ? w.view()->readoutText() : w.view3d()->readoutText();
    int raised = 0;
    for (int a = 0, i = 0; a < static_cast<int>(s.arms.size()); ++a)
      for (int j = 0; j < s.arms[a].model.dof(); ++j, ++i) {
        const RaisedBy want = r.raised[i] ? RaisedBy(a ? ruleB : ruleA) : RaisedBy::None;
        QCOMPARE(int(r.raised_by[i]), int(want));
        QCOMPARE(int(h.raised_by[i]), int(want));
        const QString name = QString::fromStdString(s.arms[a].name + " " + s.arms[a].model.joints[j].name);
        const QString rule = QString("%1 %2").arg(raisedByName(want), raisedByEquation(want));
        const int row = jointRow(w, name);
        QVERIFY(row >= 0);
        if (!r.raised[i]) {
          QVERIFY2(!ro.contains(name + " raised"), qPrintable(ro));
          QCOMPARE(cell(w, row, JointTablePanel::Raised), QString());
          continue;
        }
        ++raised;
        // The read-out names the arm, the joint and the rule with its equation.
        QVERIFY2(ro.contains(name + " raised by " + rule), qPrintable(name + " / " + rule + "\n" + ro));
        QCOMPARE(cell(w, row, JointTablePanel::Raised), rule);
        // The 2D view's w= label at the joint says the rule too.
        if (planar) {
          bool label = false;
          for (const auto& l : w.view()->labelLayout().labels())
            label |= l.text.startsWith("w=") && l.text.endsWith(QString(" raised: %1").arg(raisedByName(want)));
          QVERIFY2(label, qPrintable(rule));
        }
      }
    QVERIFY(raised > 0);
  }

  // ---- The export dialog lists every joint's robot range, the run's range and the margin
  void exportDialogListsEveryJointsRangeAndMargin() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_circle_case_III")));
    Scene s = w.document()->scene();
    // What the dialog must show, from a headless run resampled at the dialog's 100 Hz.
    Simulation h(s);
    h.run();
    const std::vector<RobotExport> ex = robotExports(h);
    QCOMPARE(ex.size(), size_t(1));
    const Trajectory tr = resample(ex[0].traj, 100);
    std::vector<JointSpec> joints;
    for (const RobotModel& m : ex[0].models) joints.insert(joints.end(), m.joints.begin(), m.joints.end());
    const std::vector<TaskLimit> task = sceneTaskLimits(s);
    QVERIFY(!task.empty());
    QString seen;
    bool checked = false;
    // File > Export robot trajectory (Ctrl+E) opens the dialog modally.
    onNextModal(&w, &seen, [&](QWidget* m) {
      auto* dlg = qobject_cast<ExportDialog*>(m);
      if (!dlg) return m->close(), void();
      dlg->finishRun();
      QTableWidget* t = dlg->rangeTable();
      [&] {
        QCOMPARE(t->rowCount(), int(joints.size()));
        QVERIFY(t->horizontalHeaderItem(ExportDialog::Margin)->toolTip().contains("min(q_min - lower, upper - q_max)"));
        int with_task = 0;
        for (int i = 0; i < t->rowCount(); ++i) {
          const JointSpec& j = joints[i];
          double lo = INFINITY, hi = -INFINITY;
          for (const TrajectoryPoint& p : tr.points) lo = std::min(lo, p.q[i]), hi = std::max(hi, p.q[i]);
          auto f4 = [](double v) { return QString::number(v, 'f', 4); };
          QCOMPARE(t->item(i, ExportDialog::RangeJoint)->text(), QString::fromStdString(j.name));
          if (j.continuous) continue;
          QCOMPARE(t->item(i, ExportDialog::RobotRange)->text(), QString("[%1, %2]").arg(f4(j.lower), f4(j.upper)));
          QCOMPARE(t->item(i, ExportDialog::RunRange)->text(), QString("%1, %2").arg(f4(lo), f4(hi)));
          QCOMPARE(t->item(i, ExportDialog::Margin)->text(), f4(std::min(lo - j.lower, j.upper - hi)));
          // The scene's task limit beside the robot's, for the joints the task watches.
          for (const TaskLimit& l : task)
            if (l.joint == j.name) {
              ++with_task;
              QVERIFY2(t->item(i, ExportDialog::TaskLimitColumn)->text().startsWith(QString("[%1, %2]").arg(f4(l.lower), f4(l.upper))),
                       qPrintable(t->item(i, ExportDialog::TaskLimitColumn)->text()));
            }
        }
        QCOMPARE(with_task, int(task.size()));
        checked = true;
      }();
      dlg->close();
    });
    QTest::keyClick(&w, Qt::Key_E, Qt::ControlModifier);
    QVERIFY2(seen.contains("ExportDialog"), qPrintable(seen));
    QVERIFY(checked);
  }

  // ---- Times in the lesson are links that move the timeline there
  void lessonTimesMoveTheTimeline() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_I")));
    raiseDockOf(w, w.lesson());
    QTextBrowser* b = w.lesson();
    // "t = 83 s" is a link as written; "from about 50 s" links its time.
    QCOMPARE(linkText(b, "time:83"), QString("t = 83 s"));
    QCOMPARE(linkText(b, "time:50"), QString("50 s"));
    QCOMPARE(linkText(b, "time:80"), QString("80 s"));
    const double dt = w.document()->scene().dt;
    QCOMPARE(w.runner()->sim()->steps(), 0);
    // Not run yet: the click runs to 83 s, then shows that sample.
    QVERIFY(clickLink(b, "time:83"));
    const int i = w.runner()->scrubIndex();
    QVERIFY(i >= 0);
    const Sample& x = w.runner()->sim()->samples()[i];
    QVERIFY2(std::abs(x.t - 83) <= 0.5 * dt, qPrintable(QString::number(x.t)));
    QVERIFY2(w.runner()->sim()->t() < w.document()->scene().duration, "ran to the time, not past it");
    QCOMPARE(w.plots()->timeLabel()->text(), QString("t = 83.000 s (recorded)"));
    // The sample is the headless run's at that step.
    const std::vector<Sample> h = headless(preset("joint_limits_case_I"), i + 1);
    QCOMPARE(h.back().t, x.t);
    QCOMPARE(h.back().q, x.q);
    // Back in time: scrubs without running further.
    const double live = w.runner()->sim()->t();
    QVERIFY(clickLink(b, "time:80"));
    QCOMPARE(w.runner()->sim()->t(), live);
    QVERIFY(std::abs(w.runner()->sim()->samples()[w.runner()->scrubIndex()].t - 80) <= 0.5 * dt);
    QCOMPARE(w.plots()->timeLabel()->text(), QString("t = 80.000 s (recorded)"));
    QVERIFY(w.view()->readoutText().contains("t = 80.000 s"));
  }
};

QTEST_MAIN(TestMeaning)
#include "test_meaning.moc"
