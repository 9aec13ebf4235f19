// The classroom walk-through: each preset opened and driven as a student would, by keys,
// clicks, drags and wheel turns only, and every answer read back from what is on screen
// (the joint table, the level table, the plot read-outs, the time label, the views'
// read-out text), checked against a headless run of the same scene.
#include <QAbstractSpinBox>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QLineEdit>
#include <QRegularExpression>
#include <QtTest>
#include <map>

#include "core/io/scene_io.h"
#include "classroom_util.h"
#include "widgets/main_window.h"

using namespace dal;
using namespace dal::test;


class TestClassroom : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  // ---- SNS example (section 3.2.4)
  void snsStepsShowSaturation() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    const std::vector<Sample> h = headless(preset("sns_example"), 2);
    const Scene& s = w.document()->scene();
    // Q1: the first step already commands the path's speed at t = 0 (the worked example
    // (3.22)-(3.24)), so joints saturate on it, the ones the headless run saturates; Q2: the
    // second step too.
    for (int step = 0; step < 2; ++step) {
      QTest::keyClick(&w, Qt::Key_S);
      showJoints(w);
      int saturated = 0;
      for (int k = 0; k < s.dof(); ++k) {
        const int r = jointRow(w, "A " + QString::fromStdString(s.arms[0].model.joints[k].name));
        QVERIFY(r >= 0);
        QCOMPARE(cell(w, r, JointTablePanel::Saturated), h[step].saturated[k] ? QString("yes") : QString("no"));
        saturated += h[step].saturated[k];
        QCOMPARE(cell(w, r, JointTablePanel::Dq).toDouble() + 1, std::round(h[step].dq(k) * 1e4) / 1e4 + 1);
      }
      QVERIFY2(saturated > 0, qPrintable(QString("step %1").arg(step + 1)));
    }
    // Q3: s of the step in the level table equals the headless s.
    w.nullSpace()->refresh();
    auto* lv = w.nullSpace()->findChild<QTableWidget*>();
    QVERIFY(lv && lv->rowCount() >= 1);
    QCOMPARE(lv->item(0, NullSpacePanel::kScaleColumn)->text().toDouble(), std::round(h[1].s * 1e3) / 1e3);
    // Q4: the plot of two steps shows its points (not an empty chart).
    pick(w, 0, PlotQuantity::Scale);
    QCOMPARE(w.plots()->chart(0)->pointCount(), 2);
  }

  void snsPlaysToItsDurationAndStops() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    QVERIFY(playToEnd(w));
    const std::vector<Sample> h = headless(preset("sns_example"));
    // Q5: the run stops at sim.duration = 0.3 s, with the same number of steps as headless.
    QCOMPARE(w.runner()->sim()->samples().size(), h.size());
    QVERIFY(w.runner()->finished());
    QCOMPARE(numberAfter(w.plots()->timeLabel()->text(), "t ="), 0.3);
    QVERIFY2(w.view()->readoutText().contains("finished"), qPrintable(w.view()->readoutText()));
    // Q6: the scale-factor plot read-out at t = 0.1 s equals the headless s there.
    pick(w, 0, PlotQuantity::Scale);
    const QString ro = hover(w, 0, 0.1);
    const int i = sampleNear(h, numberAfter(ro, "t ="));
    QVERIFY2(i >= 0 && std::abs(h[i].t - 0.1) < 0.01, qPrintable(ro));
    QCOMPARE(numberAfter(ro, "s ="), QString::number(h[i].s, 'g', 5).toDouble());
    // Q7: Play on a finished run starts it again from t = 0.
    QTest::keyClick(&w, Qt::Key_Space);
    QVERIFY(w.runner()->playing());
    QVERIFY(w.runner()->sim()->t() < 0.2);
    QTest::keyClick(&w, Qt::Key_Space);
  }

  void snsKeepsEveryRateInsideItsBoundPinvDoesNot() {
    // Q8: with SNS every |dq_i| stays inside the bound column; with J^+ some joint leaves it.
    for (const bool sns : {true, false}) {
      MainWindow w;
      QVERIFY(openWindow(w, preset(sns ? "sns_example" : "sns_example_pinv")));
      for (int k = 0; k < 50; ++k) QTest::keyClick(&w, Qt::Key_S);
      showJoints(w);
      bool outside = false;
      for (int r = 0; r < w.jointTable()->table()->rowCount(); ++r) {
        const double dq = cell(w, r, JointTablePanel::Dq).toDouble();
        const QString b = cell(w, r, JointTablePanel::Bound);
        const double lo = numberAfter(b, "["), hi = numberAfter(b, ",");
        if (dq < lo - 1e-3 || dq > hi + 1e-3) outside = true;
      }
      QCOMPARE(outside, !sns);
    }
  }

  // ---- The wheelchair (section 5.2.1)
  void wheelchairStopsAtSixSecondsAndScrubsRecorded() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    // Q9: a new scene with obstacles starts with the distance plot, the previous picks gone.
    QCOMPARE(w.plots()->chart(1)->quantity(), PlotQuantity::MinDistance);
    QVERIFY(playToEnd(w));
    const std::vector<Sample> h = headless(preset("obstacle_wheelchair"));
    // Q10: stops at 6 s (it ran on to 24 s before).
    QCOMPARE(w.runner()->sim()->samples().size(), h.size());
    QVERIFY(std::abs(w.runner()->sim()->t() - 6.0) < 1e-6);
    // Q11: scrubbed to about 1 s, the read-out's distance is the recorded one at that time.
    scrubTo(w, 1.0 / 6.0);
    QVERIFY(w.runner()->scrubIndex() >= 0);
    const QString label = w.plots()->timeLabel()->text();
    QVERIFY2(label.contains("recorded"), qPrintable(label));
    const double t = numberAfter(label, "t =");
    const Sample& x = h[sampleNear(h, t)];
    const QString ro = w.view()->readoutText();
    QVERIFY2(ro.contains("recorded"), qPrintable(ro));
    QCOMPARE(numberAfter(ro, "d ="), std::round(x.min_distance * 1e4) / 10);
    QCOMPARE(numberAfter(ro, "path error ="), QString::number(1000 * x.path_error, 'g', 3).toDouble());
    // Q12: no live closest-pair line or contact ring is drawn while scrubbing.
    QVERIFY(!w.view()->showsLiveContacts());
    // Q13: the distance plot read-out at the same time says the same distance.
    const QString pr = hover(w, 1, x.t);
    const Sample& y = h[sampleNear(h, numberAfter(pr, "t ="))];
    QVERIFY(std::abs(y.t - x.t) < 0.05);
    QCOMPARE(numberAfter(pr, "d [m] ="), QString::number(y.min_distance, 'g', 5).toDouble());
    // Q14: the 3D view's read-out follows the timeline too (it kept the live time before).
    QVERIFY2(w.view3d()->readoutText().contains(QString("t = %1 s").arg(x.t, 0, 'f', 3)),
             qPrintable(w.view3d()->readoutText()));
    // Q15: dragging the timeline to its end goes live again.
    scrubTo(w, 1.0);
    QCOMPARE(w.runner()->scrubIndex(), -1);
    QVERIFY(w.plots()->timeLabel()->text().contains("live"));
  }

  void wheelchairObstacleLevelSaysWhatItIs() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const Scene s = w.document()->scene();
    // Step until the obstacle task is active (k_a > 0), as the headless run says.
    Simulation h(s);
    int n = 0;
    while (h.report().k_a <= 0 && h.t() < s.duration) h.step(), ++n;
    QVERIFY2(h.report().k_a > 0, "the wheelchair comes within d_T");
    w.runner()->setMaxStepsPerTick(100000);
    for (int i = 0; i < n; ++i) QTest::keyClick(&w, Qt::Key_S);
    w.nullSpace()->refresh();
    auto* lv = w.nullSpace()->findChild<QTableWidget*>();
    // Q16: the obstacle level's row says it is joint space and gives k_a (5.6).
    int row = -1;
    for (int r = 0; r < lv->rowCount(); ++r)
      if (lv->item(r, 0)->text().contains(taskName(TaskType::Obstacle))) row = r;
    QVERIFY(row >= 0);
    QCOMPARE(numberAfter(lv->item(row, 1)->text(), "k_a ="), QString::number(h.report().k_a, 'g', 3).toDouble());
    QVERIFY(lv->item(row, 1)->toolTip().contains("(5.6)"));
    // Q17: the successive null rank and the coupled dr are explained where they stand.
    auto* red = w.nullSpace()->findChildren<QLabel*>().first();
    int abs_null = -1;
    for (int k = 0; k < h.report().levels; ++k)
      if (h.report().level[k].tasks & (1u << static_cast<int>(TaskType::Absolute))) abs_null = h.report().level[k].null_rank;
    QCOMPARE(numberAfter(red->text(), "coupled dr ="), double(h.report().dr_coupled));
    QCOMPARE(red->text().contains("not a projector"), abs_null != h.report().dr_coupled);
    QCOMPARE(red->toolTip().contains("successive form, 3.26"), abs_null != h.report().dr_coupled);
  }

  // ---- The joint-limit cases (section 5.2.2)
  void jointLimitsWholeRunIsKeptAndReadable() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_I")));
    QVERIFY(playToEnd(w, 120000));
    const std::vector<Sample> h = headless(preset("joint_limits_case_I"));
    const auto& S = w.runner()->sim()->samples();
    // Q19: the 110 s run is kept whole (it was cut at 60-70 s) and stops at 110 s.
    QCOMPARE(S.size(), h.size());
    QCOMPARE(S.front().t, 0.0);
    QVERIFY(std::abs(w.runner()->sim()->t() - 110.0) < 1e-6);
    // Q20: the joint-position read-out at t = 5 s is the exact recorded value.
    pick(w, 1, PlotQuantity::JointPositions);
    const QString ro = hover(w, 1, 5.0);
    const Sample& x = h[sampleNear(h, numberAfter(ro, "t ="))];
    QCOMPARE(numberAfter(ro, "A1 ="), QString::number(x.q(0), 'g', 5).toDouble());
    // Q21: a click pins that time; the read-out stays after the pointer leaves.
    PlotChart* c = w.plots()->chart(1);
    const QRectF a = c->chart()->plotArea();
    const auto* ax = static_cast<QValueAxis*>(c->chart()->axes(Qt::Horizontal).first());
    const int px = static_cast<int>(a.left() + (5.0 - ax->min()) / (ax->max() - ax->min()) * a.width());
    QTest::mouseClick(c->viewport(), Qt::LeftButton, {}, QPoint(px, static_cast<int>(a.center().y())));
    QTest::mouseMove(w.view(), QPoint(10, 10));
    QEvent leave(QEvent::Leave);
    QApplication::sendEvent(c, &leave);
    QVERIFY2(c->readout().startsWith("pinned t"), qPrintable(c->readout()));
    QVERIFY(std::abs(c->pinnedTime() - 5.0) < 0.5);
    // Q22: the joint table at the end: w_i and thresholds of each watched joint as recorded.
    showJoints(w);
    const Scene& s = w.document()->scene();
    const TaskSpec* jl = s.findTask(TaskType::JointLimits);
    QVERIFY(jl && !jl->joints.empty());
    for (const CriticalJoint& cj : jl->joints) {
      const int k = (cj.arm ? s.arms[0].model.dof() : 0) + cj.joint;
      const int r = jointRow(w, QString("%1 %2").arg(QString::fromStdString(s.arms[cj.arm].name),
                                                    QString::fromStdString(s.arms[cj.arm].model.joints[cj.joint].name)));
      QVERIFY(r >= 0);
      QCOMPARE(cell(w, r, JointTablePanel::W).toDouble(), std::round(h.back().w(k) * 1e3) / 1e3);
      QCOMPARE(numberAfter(cell(w, r, JointTablePanel::Thresholds), "["), std::round(cj.threshold_lower * 1e3) / 1e3);
      QCOMPARE(numberAfter(cell(w, r, JointTablePanel::Limits), ","), std::round(cj.limit_upper * 1e3) / 1e3);
    }
    // Q23: the HUD at the end says finished, not a path error from running on.
    QVERIFY(w.view()->readoutText().contains("finished"));
    QCOMPARE(numberAfter(w.view()->readoutText(), "path error ="),
             QString::number(1000 * h.back().path_error, 'g', 3).toDouble());
  }

  void recursiveFormNullRankMatchesCoupledDr() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_III_recursive")));
    for (int i = 0; i < 3; ++i) QTest::keyClick(&w, Qt::Key_S);
    w.nullSpace()->refresh();
    // Q24: in the recursive form no "why they differ" note is needed.
    auto* red = w.nullSpace()->findChildren<QLabel*>().first();
    QVERIFY2(!red->text().contains("not a projector"), qPrintable(red->text()));
  }

  // ---- The fault scenes (section 6.4)
  void faultHalvesTheBoundAndSumR2IsShown() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_q1_50_t5")));
    QVERIFY(playToEnd(w));
    const std::vector<Sample> h = headless(preset("fault_tolerance_q1_50_t5"));
    QCOMPARE(w.runner()->sim()->samples().size(), h.size());
    showJoints(w);
    // Q25: the faulty joint's bound column after t = 5 s is the recorded (halved) bound.
    const Scene& s = w.document()->scene();
    QVERIFY(!s.faults.empty());
    const FaultSpec& f = s.faults[0];
    const int k = (f.arm ? s.arms[0].model.dof() : 0) + f.joint;
    const int r = jointRow(w, QString("%1 %2").arg(QString::fromStdString(s.arms[f.arm].name),
                                                  QString::fromStdString(s.arms[f.arm].model.joints[f.joint].name)));
    QVERIFY(r >= 0);
    QCOMPARE(numberAfter(cell(w, r, JointTablePanel::Bound), ","), std::round(h.back().upper(k) * 1e3) / 1e3);
    QVERIFY(h.back().upper(k) < 0.75 * h.front().upper(k));
    // Q26: sum r_i^2 per arm (6.3) as the headless last sample gives it.
    for (int a = 0; a < 2; ++a) {
      double r2 = 0;
      for (int j = 0, off = a ? s.arms[0].model.dof() : 0; j < s.arms[a].model.dof(); ++j) r2 += h.back().r(off + j) * h.back().r(off + j);
      QCOMPARE(numberAfter(w.jointTable()->summary()->text(), QString::fromStdString(s.arms[a].name) + " ="),
               std::round(r2 * 1e3) / 1e3);
    }
    // Q27: Ctrl+C on the table copies a header and one line per joint.
    w.jointTable()->table()->setFocus();
    w.jointTable()->table()->clearSelection();
    QTest::keyClick(w.jointTable()->table(), Qt::Key_C, Qt::ControlModifier);
    QCOMPARE(QApplication::clipboard()->text().count('\n'), s.dof() + 1);
    // Q28: a click on the q header sorts the rows by q.
    QHeaderView* hh = w.jointTable()->table()->horizontalHeader();
    QTest::mouseClick(hh->viewport(), Qt::LeftButton, {},
                      QPoint(hh->sectionViewportPosition(JointTablePanel::Q) + 5, hh->height() / 2));
    w.jointTable()->refresh();
    for (int i = 1; i < s.dof(); ++i) {
      const double a = cell(w, i - 1, JointTablePanel::Q).toDouble(), b = cell(w, i, JointTablePanel::Q).toDouble();
      QVERIFY(hh->sortIndicatorOrder() == Qt::AscendingOrder ? a <= b : a >= b);
    }
  }

  // ---- A Baxter case
  void baxterReadoutsAndLegend() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_circle_case_I")));
    QVERIFY(w.is3D());
    for (int i = 0; i < 20; ++i) QTest::keyClick(&w, Qt::Key_S);
    // Q29: the 14-joint legend goes below the plot, where it wraps instead of being cut.
    pick(w, 1, PlotQuantity::JointPositions);
    QCOMPARE(w.plots()->chart(1)->chart()->legend()->alignment(), Qt::AlignBottom);
    // Q30: pausing says paused in the 3D read-out (it kept "running").
    QTest::keyClick(&w, Qt::Key_Space);
    QTest::qWait(50);
    QVERIFY(w.view3d()->readoutText().contains("running"));
    QTest::keyClick(&w, Qt::Key_Space);
    QVERIFY2(w.view3d()->readoutText().contains("paused"), qPrintable(w.view3d()->readoutText()));
    // Q31: the 3D and 2D read-outs speak the same units (mm) and say the same.
    QCOMPARE(w.view3d()->readoutText().section('\n', 1), w.view()->readoutText());
    QVERIFY(w.view()->readoutText().contains("mm"));
  }

  // ---- Controls that change by accident (problem 4)
  void wheelChangesOnlyAFocusedControl() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    auto* red = w.controllerPanel()->findChild<QComboBox*>("redundancy");
    QVERIFY(red);
    const int before = red->currentIndex();
    w.view()->setFocus();
    QWheelEvent wheel(QPointF(5, 5), red->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, -120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(red, &wheel);
    QCOMPARE(red->currentIndex(), before);
    QCOMPARE(w.document()->scene().controller.redundancy, static_cast<Redundancy>(before));
    // Focused by a click, the same turn changes it (and it is one undo step).
    red->setFocus();
    QWheelEvent wheel2(QPointF(5, 5), red->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, -120), Qt::NoButton,
                       Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(red, &wheel2);
    QVERIFY(red->currentIndex() != before);
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(w.document()->scene().controller.redundancy, static_cast<Redundancy>(before));
    QCOMPARE(red->currentIndex(), before);
  }

  void simulationKeysWorkWhateverHasFocus() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    QList<QWidget*> focus{w.controllerPanel()->findChild<QComboBox*>("solver"),
                          w.controllerPanel()->findChild<QAbstractSpinBox*>(), w.controllerPanel()->supervisor(),
                          w.tasks()->table(), w.plots()->timeline(), w.lesson()};
    for (QWidget* f : focus) {
      QVERIFY(f);
      f->setFocus();
      const QString what = f->metaObject()->className();
      QTest::keyClick(f, Qt::Key_Space);
      QVERIFY2(w.runner()->playing(), qPrintable(what));
      QTest::keyClick(f, Qt::Key_Space);
      QVERIFY2(!w.runner()->playing(), qPrintable(what));
      const int steps = w.runner()->sim()->steps();
      QTest::keyClick(f, Qt::Key_S);
      QVERIFY2(w.runner()->sim()->steps() == steps + 1, qPrintable(what));
      const double sp = w.runner()->speed();
      QTest::keyClick(f, Qt::Key_BracketRight);
      QVERIFY2(w.runner()->speed() > sp, qPrintable(what));
      QTest::keyClick(f, Qt::Key_BracketLeft);
      QCOMPARE(w.runner()->speed(), sp);
      QTest::keyClick(f, Qt::Key_R);
      QVERIFY2(w.runner()->sim()->steps() == 0, qPrintable(what));
    }
    // A text field being typed in keeps its characters.
    QLineEdit edit(&w);
    edit.show();
    edit.setFocus();
    QTest::keyClicks(&edit, "s r");
    QCOMPARE(edit.text(), QString("s r"));
    QVERIFY(!w.runner()->playing());
    QCOMPARE(w.runner()->sim()->steps(), 0);
  }
  // Presentation mode: widgets_test_presentation.
};

QTEST_MAIN(TestClassroom)
#include "test_classroom.moc"
