// The rest of issue 14, driven as a student would (QTest input only) and read back from the
// widgets against a headless run: the SNS iterations of a step (3.22)-(3.24), the absolute
// task's share of its velocity (why the fast fault scene lags with s = 1), scene labels
// that do not overlap, and Save As into the user's own scenes folder.
#include <QAbstractItemView>
#include <QCompleter>
#include <QFileDialog>
#include <QFileInfo>
#include <QLineEdit>
#include <QTemporaryDir>
#include <functional>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>

#include "classroom_util.h"
#include "core/control/task_share.h"

using namespace dal;
using namespace dal::test;

namespace {
QString snsCell(MainWindow& w, int row, int col) {
  QTableWidgetItem* it = w.snsIterations()->table()->item(row, col);
  return it ? it->text() : QString();
}
/// The headless report's SNS trace of step i (0 = the first, at t = 0).
StepReport headlessReport(const QString& file, int i) {
  Simulation h(loadScene(file.toStdString()).scene);
  for (int k = 0; k <= i; ++k) h.step();
  return h.report();
}
/// Checks the SNS table against a trace (every row, every joint to the 4 decimals shown).
void compareTrace(MainWindow& w, const SnsTrace& t, const Scene& s) {
  QTableWidget* tb = w.snsIterations()->table();
  QCOMPARE(tb->rowCount(), t.count);
  for (int i = 0; i < t.count; ++i) {
    QCOMPARE(snsCell(w, i, SnsIterationsPanel::SaturatesNext),
             t.saturated_joint[i] >= 0 ? jointName(s, t.saturated_joint[i]) : QString("-"));
    QCOMPARE(snsCell(w, i, SnsIterationsPanel::Scale), QString::number(t.s[i], 'f', 3));
    for (int j = 0; j < s.dof(); ++j)
      QCOMPARE(snsCell(w, i, SnsIterationsPanel::kFirstJoint + j), QString::number(t.dq[i](j), 'f', 4));
  }
}
/// Why the labels of the view's last frame are not cleanly placed ("" when they are): two
/// labels overlap, a label covers the read-out or the gauge, or leaves the view.
QString labelClash(const LabelLayout& L, const QRectF& view) {
  const auto& ls = L.labels();
  for (size_t i = 0; i < ls.size(); ++i) {
    const QRectF a = ls[i].rect.adjusted(0.5, 0.5, -0.5, -0.5);
    if (!view.contains(a)) return QString("'%1' leaves the view").arg(ls[i].text);
    for (size_t j = i + 1; j < ls.size(); ++j)
      if (a.intersects(ls[j].rect)) return QString("'%1' overlaps '%2'").arg(ls[i].text, ls[j].text);
    for (const QRectF& b : L.blocks())
      if (a.intersects(b)) return QString("'%1' covers the read-out or gauge").arg(ls[i].text);
  }
  return {};
}

/// Runs `answer` on the file dialog once it is up (polled: the dialog is modal).
void answerFileDialog(std::function<void(QFileDialog*)> answer) {
  auto* poll = new QTimer;
  poll->setInterval(50);
  QObject::connect(poll, &QTimer::timeout, [poll, answer] {
    // The visible file dialog, whether or not it is active yet (a loaded machine activates
    // it late); the answer always closes it, so a failed check never leaves it open.
    QFileDialog* d = nullptr;
    for (QWidget* w : QApplication::topLevelWidgets())
      if (auto* f = qobject_cast<QFileDialog*>(w); f && f->isVisible()) d = f;
    if (!d) return;
    poll->stop();
    poll->deleteLater();
    answer(d);
    if (d->isVisible()) d->reject();
  });
  poll->start();
}
}  // namespace

class TestTeaching : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName("DualArmLabTest");
    QStandardPaths::setTestModeEnabled(true);  // Documents under ~/.qttest, not the user's
  }

  // ---- SNS iterations of the current step (section 3.2.4)
  void snsFirstStepShowsTheWorkedExample() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    const Scene& s = w.document()->scene();
    raiseDockOf(w, w.snsIterations());
    QVERIFY(w.snsIterations()->isVisible());
    QVERIFY(w.snsIterations()->header()->text().contains("not stepped"));
    QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(250);  // the panel tick
    // Q1: three solutions; joint 1 then joint 3 saturate; then none (3.22)-(3.24).
    QCOMPARE(w.snsIterations()->table()->rowCount(), 3);
    QCOMPARE(snsCell(w, 0, SnsIterationsPanel::SaturatesNext), QString("A1"));
    QCOMPARE(snsCell(w, 1, SnsIterationsPanel::SaturatesNext), QString("A3"));
    QCOMPARE(snsCell(w, 2, SnsIterationsPanel::SaturatesNext), QString("-"));
    QVERIFY(w.snsIterations()->header()->text().contains("saturated in this order: A1, A3"));
    // Q2: the solutions to the thesis's one decimal: (3.22), (3.23), (3.24).
    const double thesis[3][4] = {{-1.6, 0.4, 1.2, -0.2}, {-1, -0.5, 2.1, -1.1}, {-1, 1.2, 1, -3.9}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) {
        const double v = snsCell(w, i, SnsIterationsPanel::kFirstJoint + j).toDouble();
        QVERIFY2(std::abs(std::round(v * 10) / 10 - thesis[i][j]) < 1e-9, qPrintable(QString("(3.2%1) dq%2 = %3").arg(i + 2).arg(j + 1).arg(v)));
      }
    // Q3: every number as the headless run's first step has it; s = 1 (the task is kept).
    compareTrace(w, headlessReport(preset("sns_example"), 0).sns, s);
    QCOMPARE(snsCell(w, 2, SnsIterationsPanel::Scale), QString("1.000"));
    QVERIFY(w.snsIterations()->header()->text().contains("live, last step t = 0.000"));
    // Q4: played to the end and scrubbed, the panel shows the recorded step under the cursor.
    QVERIFY(playToEnd(w));
    scrubTo(w, 0.5);
    const int i = w.runner()->scrubIndex();
    QVERIFY(i > 0);
    QTest::qWait(50);
    const Sample& x = w.runner()->sim()->samples()[i];
    QVERIFY2(w.snsIterations()->header()->text().contains(QString("recorded step t = %1").arg(x.t, 0, 'f', 3)),
             qPrintable(w.snsIterations()->header()->text()));
    compareTrace(w, headlessReport(preset("sns_example"), i).sns, s);
    // Q5: back at the start, the first step's iterations again.
    scrubTo(w, 0.0);
    QCOMPARE(w.runner()->scrubIndex(), 0);
    compareTrace(w, headlessReport(preset("sns_example"), 0).sns, s);
  }

  void snsPanelSaysWhenTheSolverIsNotSns() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example_pinv")));
    raiseDockOf(w, w.snsIterations());
    QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(250);
    QCOMPARE(w.snsIterations()->table()->rowCount(), 0);
    QVERIFY(w.snsIterations()->header()->text().contains("not SNS"));
  }

  // ---- Absolute-task share: the lag of the fast fault scene with s = 1
  void absoluteShareExplainsThePathLag() {
    const QString f = preset("fault_tolerance_fast_q1_80_t5");
    MainWindow w;
    QVERIFY(openWindow(w, f));
    QVERIFY(playToEnd(w));
    const std::vector<Sample> h = headless(f);
    const Scene s = loadScene(f.toStdString()).scene;
    QCOMPARE(w.runner()->sim()->samples().size(), h.size());
    QLabel* share = w.nullSpace()->shareLabel();
    for (double frac : {0.3, 0.8}) {
      scrubTo(w, frac);
      const int i = w.runner()->scrubIndex();
      QVERIFY(i >= 0);
      const AbsoluteTaskShare a = absoluteTaskShare(s, h[i].t, h[i].q, h[i].dq);
      // Q6: the share the dock shows is the headless sample's, to the 0.1 % shown.
      QCOMPARE(numberAfter(share->text(), "gives"), std::round(a.share * 1000) / 10);
      QCOMPARE(numberAfter(share->text(), "%"), std::round(a.delivered * 1000) / 1000);
      QVERIFY(share->text().contains(QString("recorded t = %1").arg(h[i].t, 0, 'f', 3)));
    }
    // Q7: after the fault the path lags with s = 1 and the share says why: well below 1.
    double worst = 1, lag = 0;
    for (const Sample& x : h)
      if (x.t > 5.5 && x.s == 1.0) {
        worst = std::min(worst, absoluteTaskShare(s, x.t, x.q, x.dq).share);
        lag = std::max(lag, x.path_error);
      }
    QVERIFY2(worst < 0.9 && lag > 0.05, qPrintable(QString("share %1, lag %2 m").arg(worst).arg(lag)));
    // Q8: the pseudo-inverse with the absolute task alone delivers it in full (share = 1 at
    // every step): the measure itself is right.
    const Scene pinv = loadScene(preset("sns_example_pinv").toStdString()).scene;
    for (const Sample& x : headless(preset("sns_example_pinv"))) {
      const double v = absoluteTaskShare(pinv, x.t, x.q, x.dq).share;
      QVERIFY2(std::abs(v - 1) < 1e-9, qPrintable(QString("t = %1: share %2").arg(x.t).arg(v)));
    }
    // Q9: plotted, the hover read-out gives the share at the hovered time.
    pick(w, 1, PlotQuantity::AbsoluteShare);
    const QString r = hover(w, 1, 7.0);
    const int k = sampleNear(h, numberAfter(r, "t ="));
    QVERIFY(k >= 0);
    QCOMPARE(numberAfter(r, "share ="), QString::number(absoluteTaskShare(s, h[k].t, h[k].q, h[k].dq).share, 'g', 5).toDouble());
  }

  // ---- Scene labels do not overlap, at 1x and at the larger text of a projector
  void sceneLabelsNeverOverlap() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    int checked = 0;
    for (const QString& f : MainWindow::presetFiles()) {
      QVERIFY(w.openFile(f));
      for (int i = 0; i < 30; ++i) QTest::keyClick(&w, Qt::Key_S);  // reports: ellipses, w_i, d
      for (int zoom = 0; zoom < 2; ++zoom) {
        if (zoom)
          for (int k = 0; k < 4; ++k) QTest::keyClick(&w, Qt::Key_Plus, Qt::ControlModifier);
        QTest::qWait(60);
        GlHost* v = w.is3D() ? static_cast<GlHost*>(w.view3d()) : static_cast<GlHost*>(w.view());
        v->grabFramebuffer();  // paints a frame now
        const LabelLayout& L = w.is3D() ? w.view3d()->labelLayout() : w.view()->labelLayout();
        const QString why = labelClash(L, QRectF(QPointF(0, 0), QSizeF(v->size())));
        QVERIFY2(why.isEmpty(), qPrintable(QString("%1 at text x%2: %3").arg(QFileInfo(f).baseName()).arg(w.uiScale()).arg(why)));
        QVERIFY(!L.labels().empty());
        ++checked;
      }
      QVERIFY(w.uiScale() > 1.5);
      QTest::keyClick(&w, Qt::Key_0, Qt::ControlModifier);
      QCOMPARE(w.uiScale(), 1.0);
    }
    QVERIFY(checked >= 2 * 20);
  }

  // ---- One unit for distances: the 2D scene label says mm, as both read-outs do
  void sceneDistanceLabelInMillimetres() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    for (int i = 0; i < 10; ++i) QTest::keyClick(&w, Qt::Key_S);
    w.view()->grabFramebuffer();
    Simulation h(loadScene(preset("obstacle_wheelchair").toStdString()).scene);
    for (int i = 0; i < 10; ++i) h.step();
    QVERIFY(h.report().closest.valid);
    const double mm = std::round(h.report().closest.distance * 1e4) / 10;
    QString label;
    for (const LabelLayout::Label& l : w.view()->labelLayout().labels())
      if (l.text.startsWith("d = ")) label = l.text;
    QVERIFY2(label.contains(" mm") && !label.contains(" m "), qPrintable(label));
    QCOMPARE(numberAfter(label, "d ="), mm);
    QCOMPARE(numberAfter(w.view()->readoutText(), "closest obstacle d ="), mm);
  }

  // ---- Save As goes to the user's scenes folder, remembered
  void saveAsStartsInTheUserScenesFolder() {
    QSettings().remove("scenes/userDir");
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation) + "/DualArmLab";
    QTemporaryDir mine;
    QVERIFY(mine.isValid());
    // Q9: the first Save As starts in Documents/DualArmLab with the scene's name, not in scenes/.
    QString dir, file;
    answerFileDialog([&](QFileDialog* d) {
      dir = d->directory().absolutePath();
      file = d->selectedFiles().value(0);
      auto* name = d->findChild<QLineEdit*>("fileNameEdit");
      QVERIFY(name);
      // The name is set, not typed: under a loaded ctest -j2 the dialog's completer (it
      // remembers earlier folders in QtProject.conf) rewrote typed text now and then, and the
      // save went elsewhere. What this test checks is where the dialog starts and what is
      // remembered, not the dialog's own typing.
      name->setText(mine.filePath("my_sns.json"));  // setText does not start the completer
      QCOMPARE(d->selectedFiles().value(0), mine.filePath("my_sns.json"));
      QMetaObject::invokeMethod(d, "accept");
    });
    QTest::keyClick(&w, Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(QDir(dir).canonicalPath(), QDir(docs).canonicalPath());
    QVERIFY(QDir(dir).canonicalPath() != QDir(MainWindow::scenesDir()).canonicalPath());
    QCOMPARE(QFileInfo(file).fileName(), QString("sns_example.json"));
    // Q10: saved where the user chose; that folder is remembered (QSettings) for the next Save As.
    QVERIFY(QFileInfo::exists(mine.filePath("my_sns.json")));
    QCOMPARE(w.document()->filePath(), mine.filePath("my_sns.json"));
    QCOMPARE(QSettings().value("scenes/userDir").toString(), QFileInfo(mine.filePath("my_sns.json")).absolutePath());
    dir.clear();
    w.activateWindow();  // the shortcut needs the window active again after the dialog
    QVERIFY(QTest::qWaitForWindowActive(&w));
    answerFileDialog([&](QFileDialog* d) {
      dir = d->directory().absolutePath();
      d->reject();
    });
    QTest::keyClick(&w, Qt::Key_S, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(QDir(dir).canonicalPath(), QDir(mine.path()).canonicalPath());
    // Q11: a new window (another session) starts there too; a preset opened afterwards as well.
    MainWindow w2;
    QVERIFY(openWindow(w2, preset("obstacle_wheelchair")));
    QCOMPARE(QFileInfo(w2.saveAsStartPath()).absolutePath(), QFileInfo(mine.filePath("x")).absolutePath());
    QCOMPARE(QFileInfo(w2.saveAsStartPath()).fileName(), QString("obstacle_wheelchair.json"));
    QSettings().remove("scenes/userDir");
  }
};

QTEST_MAIN(TestTeaching)
#include "test_teaching.moc"
