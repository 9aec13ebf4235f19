// Compare mode (issue 15): a scene's suggested comparison opened by QTest input (the
// Simulation > Compare with menu, the lesson's link), both runs followed to the duration in
// lockstep, B checked bit for bit against a headless run of the same variant, the
// read-out's B line and the plot read-out's B values against that run, a target drag that
// moves both runs' targets, and a bad override refused with the path named.
#include <QCheckBox>
#include <QMenuBar>
#include <QRegularExpression>
#include <QHeaderView>
#include <QScrollBar>
#include <QStatusBar>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QtTest>

#include "core/io/scene_io.h"
#include "classroom_util.h"
#include "widget_test_util.h"
#include "widgets/joint_table.h"
#include "widgets/main_window.h"
#include "widgets/panels.h"
#include "widgets/plots.h"
#include "widgets/quantities.h"
#include "widgets/scene_view.h"
#include "widgets/view3d.h"

using namespace dal;
using dal::test::clickInMenu;
using dal::test::clickMenuAction;
using dal::test::compareMenu;
using dal::test::numberAfter;
using dal::test::openWindow;
using dal::test::playToEnd;
using dal::test::preset;

namespace {

bool clickCompareEntry(MainWindow& w, const QString& object) { return clickInMenu(w, compareMenu(w), object); }

/// The Compare menu's entry `object`, listed for the scene as it is now (aboutToShow).
QAction* compareEntry(MainWindow& w, const QString& object) {
  QMenu* m = compareMenu(w);
  if (!m) return nullptr;
  emit m->aboutToShow();
  for (QAction* x : m->actions())
    if (x->objectName() == object) return x;
  return nullptr;
}

/// A left-button drag in `v` from p0 to p1 through `moves` mouse moves, as a hand does.
void drag(QWidget* v, QPoint p0, QPoint p1, int moves) {
  QTest::mousePress(v, Qt::LeftButton, {}, p0);
  for (int k = 1; k <= moves; ++k) QTest::mouseMove(v, p0 + (p1 - p0) * k / moves);
  QTest::mouseRelease(v, Qt::LeftButton, {}, p1);
}

/// The variant run headless, as `--headless SCENE --comparison N` runs it.
std::vector<Sample> headlessB(const QString& file, int comparison) {
  const LoadResult r = loadScene(file.toStdString());
  Simulation h(variantOf(r.scene, r.scene.comparisons.at(comparison), r.scene.name));
  h.run();
  return h.samples();
}

/// The report of the step that recorded sample `i` of `scene` run headless (steps 0..i).
StepReport reportAt(const Scene& scene, int i) {
  Simulation h(scene);
  for (int k = 0; k <= i; ++k) h.step();
  return h.report();
}

/// The level of `r` with priority `p`, or null.
const LevelReport* levelOf(const StepReport& r, int p) {
  for (int k = 0; k < r.levels; ++k)
    if (r.level[k].priority == p) return &r.level[k];
  return nullptr;
}

/// Pixels that differ between `on` and `off` and are violet in `on` (red and blue over green,
/// as kRunBColor blended over the view), and those that are violet in `on` at all.
int violetChanged(const QImage& on, const QImage& off) {
  int n = 0;
  for (int y = 0; y < on.height(); ++y)
    for (int x = 0; x < on.width(); ++x) {
      const QColor c = on.pixelColor(x, y);
      if (c == off.pixelColor(x, y)) continue;
      if (c.red() - c.green() > 15 && c.blue() - c.green() > 25 && c.blue() >= c.red() - 10) ++n;
    }
  return n;
}

/// Pixels of the target's colour (kTarget, 200 30 60) within `r` px of `c`.
int targetPixels(const QImage& img, QPointF c, int r) {
  int n = 0;
  for (int y = int(c.y()) - r; y <= int(c.y()) + r; ++y)
    for (int x = int(c.x()) - r; x <= int(c.x()) + r; ++x) {
      if (!img.rect().contains(x, y)) continue;
      const QColor p = img.pixelColor(x, y);
      if (p.red() > 150 && p.green() < 90 && p.blue() < 110 && p.red() - p.blue() > 80) ++n;
    }
  return n;
}

/// Why the level table is not readable whole (sideways scrolling, a cut cell, header or
/// title), or empty.
QString levelTableFits(QTableWidget* t) {
  if (t->horizontalScrollBar()->maximum() > 0) return "scrolls sideways";
  const QFontMetrics hf(t->horizontalHeader()->font());
  for (int c = 0; c < t->columnCount(); ++c) {
    for (const QString& h : t->horizontalHeaderItem(c)->text().split('\n'))
      if (hf.horizontalAdvance(h) + 6 > t->columnWidth(c)) return QString("header '%1' cut").arg(h);
    for (int k = 0; k < t->rowCount(); ++k) {
      if (!t->item(k, c)) continue;
      const QFont f = t->item(k, c)->font();
      const QString x = t->item(k, c)->text();
      const int room = t->columnSpan(k, c) > 1 ? t->viewport()->width() : t->columnWidth(c);
      if (QFontMetrics(f).horizontalAdvance(x) + 6 > room) return QString("'%1' in %2 px").arg(x).arg(room);
    }
  }
  // The error column (the last) holds any error 'g'-formatted to 3 digits.
  const int last = t->columnCount() - 1;
  if (QFontMetrics(t->font()).horizontalAdvance("-9.99e-99") + 6 > t->columnWidth(last))
    return QString("no room for -9.99e-99 in %1 px").arg(t->columnWidth(last));
  return {};
}

/// The wheelchair scene compared with its first comparison, a few steps in, split side by side.
bool openSplit(MainWindow& w) {
  if (!openWindow(w, preset("obstacle_wheelchair")) || !clickCompareEntry(w, "compare0")) return false;
  for (int i = 0; i < 5; ++i) QTest::keyClick(&w, Qt::Key_S);
  if (!clickMenuAction(w, "View", "compareSplit")) return false;
  QTest::qWait(100);  // the halves fit the scene once laid out
  return w.compareSplit() && w.viewB()->isVisible();
}

/// Pixels within `tol` of colour `c` (each channel) in the columns [x0, x1) of `img`.
int pixelsNear(const QImage& img, const QColor& c, int x0, int x1, int tol = 6) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width(), x1); ++x) {
      const QColor p = img.pixelColor(x, y);
      if (std::abs(p.red() - c.red()) <= tol && std::abs(p.green() - c.green()) <= tol &&
          std::abs(p.blue() - c.blue()) <= tol)
        ++n;
    }
  return n;
}

}  // namespace

class TestCompare : public QObject {
  Q_OBJECT
 private slots:
  // A target drag turns baxter_planar_box's waypoints into one point, which its comparisons
  // set the second of: the entry is then disabled with the reason, and the scene saved and
  // opened again keeps its comparisons (that cannot run, and say why), so nothing is lost.
  void comparisonAnEditTookAwayIsDisabledAndKept() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_planar_box")));
    const size_t n = w.document()->scene().comparisons.size();
    QVERIFY(n >= 1);
    QAction* entry = compareEntry(w, "compare0");
    QVERIFY(entry && entry->isEnabled());
    QTest::keyClick(&w, Qt::Key_S);
    SceneView* v = w.view();
    const QPoint p0 = v->toScreen(w.runner()->sim()->report().p_Ad).toPoint();
    const QPoint p1 = p0 + QPoint(15, -10);
    drag(v, p0, p1, 4);
    const int abs = w.document()->absoluteTask();
    QCOMPARE(w.document()->scene().tasks[abs].path.points.size(), size_t(1));
    entry = compareEntry(w, "compare0");
    QVERIFY(entry && !entry->isEnabled());
    QVERIFY2(entry->toolTip().contains("does not exist"), qPrintable(entry->toolTip()));
    QVERIFY(!clickCompareEntry(w, "compare0"));
    QVERIFY(!w.runner()->simB());
    QTemporaryDir dir;
    const QString file = dir.filePath("edited.json");
    QVERIFY(w.saveFile(file));
    MainWindow again;
    QVERIFY(openWindow(again, file));
    QCOMPARE(again.document()->scene().comparisons.size(), n);
    QVERIFY(!comparisonProblem(again.document()->scene(), again.document()->scene().comparisons[0]).empty());
  }

  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void menuOpensTheLessonsComparisonAndBothRunInLockstep() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    const Scene& s = w.document()->scene();
    QVERIFY(!s.comparisons.empty());
    QVERIFY(!w.runner()->simB());
    QVERIFY(clickCompareEntry(w, "compare0"));
    const Simulation* b = w.runner()->simB();
    QVERIFY(b);
    QVERIFY(w.runner()->labelB().contains(QString::fromStdString(s.comparisons[0].label)));
    // The variant is what the comparison says: here the obstacle task off.
    QCOMPARE(b->scene(), variantOf(s, s.comparisons[0], s.name));
    QVERIFY(playToEnd(w));
    // Both stop at the duration, on the same clock; B equals the headless variant bit for bit.
    const std::vector<Sample> h = headlessB(preset("obstacle_wheelchair"), 0);
    QCOMPARE(b->samples().size(), h.size());
    QCOMPARE(w.runner()->sim()->samples().size(), h.size());
    for (size_t k = 0; k < h.size(); ++k) {
      QCOMPARE(b->samples()[k].t, h[k].t);
      QVERIFY2(b->samples()[k].q == h[k].q, qPrintable(QString("sample %1").arg(k)));
    }
    // What a student reads: the overlay's B line gives B's path error and obstacle distance
    // at T (B drives through the bottle: d < 0), and B - A.
    const QString ro = w.view()->readoutText();
    const QString lineB = ro.split('\n').filter(QRegularExpression("^B: ")).value(0);
    QVERIFY2(!lineB.isEmpty(), qPrintable(ro));
    QCOMPARE(numberAfter(lineB, "path error ="), QString::number(1000 * h.back().path_error, 'g', 3).toDouble());
    QCOMPARE(numberAfter(lineB, "d ="), std::round(h.back().min_distance * 1e4) / 10);
    QVERIFY(h.back().min_distance < 0);
    const double dA = w.runner()->sim()->samples().back().path_error;
    QCOMPARE(numberAfter(lineB, "B - A"), QString::number(1000 * (h.back().path_error - dA), 'g', 3).toDouble());
    // Each plot draws B's traces too, and its read-out at a time gives B's value there.
    PlotChart* c = w.plots()->chart(1);
    QCOMPARE(c->quantity(), PlotQuantity::MinDistance);
    c->refresh(0);
    QVERIFY(c->chart()->title().contains("dotted"));
    const QString pr = c->readoutAt(3.0);
    const Sample& y = h[sampleNear(h, 3.0)];
    QVERIFY2(pr.contains("(B)"), qPrintable(pr));
    QCOMPARE(numberAfter(pr, "d [m] (B) ="), QString::number(y.min_distance, 'g', 5).toDouble());
    // "B - A" draws the difference alone: B's distance minus A's at the same instant.
    QCheckBox* diff = w.plots()->difference();
    QVERIFY(diff->isEnabled());
    QTest::mouseClick(diff, Qt::LeftButton, {}, QPoint(8, diff->height() / 2));
    QVERIFY(diff->isChecked());
    c->refresh(0);
    QVERIFY2(c->chart()->title().contains("B - A"), qPrintable(c->chart()->title()));
    const auto& SA = w.runner()->sim()->samples();
    const double want = y.min_distance - SA[sampleNear(SA, y.t)].min_distance;
    const QString prd = c->readoutAt(3.0);
    QVERIFY2(std::abs(numberAfter(prd, "d [m] B - A =") - want) <= 1e-4 * std::max(1.0, std::abs(want)), qPrintable(prd));
    QTest::mouseClick(diff, Qt::LeftButton, {}, QPoint(8, diff->height() / 2));
    QVERIFY(!diff->isChecked());
    // Scrubbing moves both: the read-out's B line is B's recorded sample at that time.
    dal::test::scrubTo(w, 0.5);  // the timeline's handle dragged to the middle
    const int si = w.runner()->scrubIndex();
    QVERIFY(si > 0);
    const Sample& m = h[sampleNear(h, w.runner()->sim()->samples()[si].t)];
    const QString lineBs = w.view()->readoutText().split('\n').filter(QRegularExpression("^B: ")).value(0);
    QCOMPARE(numberAfter(lineBs, "path error ="), QString::number(1000 * m.path_error, 'g', 3).toDouble());
    // The joint table has B's q and dq and dq B - A at the scrubbed instant, per joint.
    dal::test::showJoints(w);
    const Sample& ma = w.runner()->sim()->samples()[si];
    QTableWidget* jt = w.jointTable()->table();
    QCOMPARE(jt->columnCount(), int(JointTablePanel::kColumns) + 3);
    for (int i = 0; i < s.dof(); ++i) {
      const QString name = QString("%1 %2").arg(QString::fromStdString(s.arms[i / 3].name),
                                                QString::fromStdString(s.arms[i / 3].model.joints[i % 3].name));
      const int r = dal::test::jointRow(w, name);
      QVERIFY2(r >= 0, qPrintable(name));
      QCOMPARE(dal::test::cell(w, r, JointTablePanel::kColumns), QString::number(m.q(i), 'f', 4));
      QCOMPARE(dal::test::cell(w, r, JointTablePanel::kColumns + 1), QString::number(m.dq(i), 'f', 4));
      QCOMPARE(dal::test::cell(w, r, JointTablePanel::kColumns + 2), QString::number(m.dq(i) - ma.dq(i), 'f', 4));
    }
    // Stop comparing: one run again, and the table loses B's columns.
    QVERIFY(clickCompareEntry(w, "compareOff"));
    w.jointTable()->refresh();
    QCOMPARE(jt->columnCount(), int(JointTablePanel::kColumns));
    QVERIFY(!w.runner()->simB());
  }

  void lessonLinkOpensItAndADragMovesBothTargets() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    // The lesson lists the scene's comparisons as links; its signal is what a click emits.
    LessonPanel* lesson = w.findChild<LessonPanel*>();
    QVERIFY(lesson);
    QVERIFY(lesson->toPlainText().contains(QString::fromStdString(w.document()->scene().comparisons[0].label)));
    emit lesson->anchorClicked(QUrl("compare:0"));
    QVERIFY(w.runner()->simB());
    for (int i = 0; i < 5; ++i) QTest::keyClick(&w, Qt::Key_S);
    QCOMPARE(w.runner()->simB()->steps(), w.runner()->sim()->steps());
    // Drag the target: both scenes hold the dragged point, each run moves on its own.
    SceneView* v = w.view();
    const QPoint p0 = v->toScreen(w.runner()->sim()->report().p_Ad).toPoint();
    const QPoint p1 = p0 + QPoint(30, -15);
    drag(v, p0, p1, 6);
    const int abs = w.document()->absoluteTask();
    const Path& pa = w.runner()->sim()->scene().tasks[abs].path;
    const Path& pb = w.runner()->simB()->scene().tasks[abs].path;
    QVERIFY(!pa.points.empty() && !pb.points.empty());
    QVERIFY((pa.points[0] - v->toWorld(p1)).norm() < 1e-9);
    QVERIFY((pb.points[0] - pa.points[0]).norm() < 1e-12);
    // B keeps its own overrides through the edit (the obstacle task still off).
    QCOMPARE(w.runner()->simB()->scene(), variantOf(w.document()->scene(), w.document()->scene().comparisons[0],
                                                    w.document()->scene().name));
    QCOMPARE(w.runner()->simB()->steps(), w.runner()->sim()->steps());
  }

  void badOverrideIsRefusedNamingThePath() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    QString why;
    QVERIFY(!MainWindow::parseOverrides("controller.solver", &why));
    QVERIFY(why.contains("PATH=VALUE"));
    const auto c = MainWindow::parseOverrides("tasks[9].gain=2", &why);
    QVERIFY(c);
    QVERIFY(!w.compareWith(*c));
    QVERIFY(!w.runner()->simB());
    QVERIFY2(w.statusBar()->currentMessage().contains("tasks[9]"), qPrintable(w.statusBar()->currentMessage()));
    // A good one of one's own works: SNS against pinv.
    const auto d = MainWindow::parseOverrides("controller.solver=pinv", &why);
    QVERIFY(d && w.compareWith(*d));
    QCOMPARE(w.runner()->simB()->scene().controller.solver, Solver::Pinv);
    // Another scene ends the comparison (it was this scene's).
    QVERIFY(w.openFile(preset("sns_example")));
    QVERIFY(!w.runner()->simB());
  }

  void levelTableShowsBAndBMinusAAtTheScrubbedInstant() {
    // SNS against the plain pseudo-inverse: B's levels are never scaled (s = 1), A's are.
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    QTableWidget* lv = w.nullSpace()->levelTable();
    QCOMPARE(lv->columnCount(), NullSpacePanel::kLevelColumns);
    QVERIFY(clickCompareEntry(w, "compare0"));
    QVERIFY(playToEnd(w));
    dal::test::raiseDockOf(w, w.nullSpace());
    QCOMPARE(lv->columnCount(), NullSpacePanel::kCompareColumns);
    const Scene& s = w.document()->scene();
    const Scene sb = variantOf(s, s.comparisons[0], s.name);
    // Scrub to where A is scaled (s < 1): B - A of s is then not 0.
    const auto& SA = w.runner()->sim()->samples();
    size_t first = 0, last = 0;  // the first stretch of scaled samples
    while (first < SA.size() && SA[first].s >= 0.99) ++first;
    for (last = first; last + 1 < SA.size() && SA[last + 1].s < 0.99;) ++last;
    QVERIFY2(first < SA.size(), "SNS scales the task somewhere in sns_example");
    dal::test::scrubTo(w, 0.5 * (first + last) / double(SA.size() - 1));
    const int ia = w.runner()->scrubIndex();
    QVERIFY(ia > 0);
    const Sample* yb = w.runner()->sampleB(ia);
    QVERIFY(yb);
    const int ib = sampleNear(w.runner()->simB()->samples(), yb->t);
    // Each run's own report at that instant, from a headless run of it.
    const StepReport ra = reportAt(s, ia), rb = reportAt(sb, ib);
    QCOMPARE(ra.t, SA[ia].t);
    QCOMPARE(rb.t, yb->t);
    // Each level: its title across the table, then rows A, B (violet) and B - A.
    bool scaled = false;
    int levels = 0;
    for (int k = 0; k < lv->rowCount(); k += 4, ++levels) {
      QVERIFY(k + 3 < lv->rowCount());
      QCOMPARE(lv->columnSpan(k, 0), lv->columnCount());
      const int p = int(numberAfter(lv->item(k, 0)->text(), ""));
      const LevelReport* A = levelOf(ra, p);
      const LevelReport* B = levelOf(rb, p);
      QVERIFY(A && B);
      auto at = [&](int r, int c) { return lv->item(k + r, c)->text(); };
      QCOMPARE(at(1, 0), QString("A"));
      QCOMPARE(at(2, 0), QString("B"));
      QCOMPARE(at(3, 0), QString("B - A"));
      QCOMPARE(lv->item(k + 2, 3)->foreground().color(), QColor(kRunBColor.rgb()));
      for (int r = 1; r <= 2; ++r) {
        const LevelReport* L = r == 1 ? A : B;
        QCOMPARE(at(r, 1), QString::number(L->rows));
        QCOMPARE(at(r, 2), QString::number(L->rank));
        QCOMPARE(at(r, 3), QString::number(L->null_rank));
        QCOMPARE(at(r, 4), QString::number(L->dr));
        QCOMPARE(at(r, 5), QString::number(L->s, 'f', 3));
        QCOMPARE(at(r, 6).toDouble(), QString::number(L->task_error, 'g', 3).toDouble());
      }
      QCOMPARE(at(3, 1), QString::number(B->rows - A->rows));
      QCOMPARE(at(3, 2), QString::number(B->rank - A->rank));
      QCOMPARE(at(3, 3), QString::number(B->null_rank - A->null_rank));
      QCOMPARE(at(3, 4), QString::number(B->dr - A->dr));
      QCOMPARE(at(3, 5), QString::number(B->s - A->s, 'f', 3));
      QVERIFY(std::abs(at(3, 6).toDouble() - (B->task_error - A->task_error)) <=
              5e-3 * std::abs(B->task_error - A->task_error) + 1e-15);
      QCOMPARE(B->s, 1.0);  // the pseudo-inverse never scales
      if (A->s < 0.99) scaled = true;
    }
    QCOMPARE(levels, ra.levels);
    QCOMPARE(levels, rb.levels);
    // Readable in the default dock at 1280x800.
    QApplication::processEvents();
    QVERIFY2(levelTableFits(lv).isEmpty(), qPrintable(levelTableFits(lv)));
    QVERIFY2(scaled, "the scrubbed instant has a scaled level in A");
    // Back to live: the table shows the last step again; stop comparing drops B's columns.
    QVERIFY(clickCompareEntry(w, "compareOff"));
    QCOMPARE(lv->columnCount(), NullSpacePanel::kLevelColumns);
  }

  void levelTableFitsTheDockWithALevelOnlyARunHas() {
    // The wheelchair's B turns the obstacle task off: three levels in A, two in B.
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    QVERIFY(clickCompareEntry(w, "compare0"));
    for (int i = 0; i < 5; ++i) QTest::keyClick(&w, Qt::Key_S);
    dal::test::raiseDockOf(w, w.nullSpace());
    w.nullSpace()->refresh();
    QApplication::processEvents();
    QTableWidget* lv = w.nullSpace()->levelTable();
    const StepReport& ra = w.runner()->sim()->report();
    const StepReport& rb = w.runner()->simB()->report();
    QCOMPARE(ra.levels, rb.levels + 1);
    QCOMPARE(lv->rowCount(), 4 * rb.levels + 2);  // title, A, B, B - A; the A-only level: title, A
    const int last = lv->rowCount() - 2;
    QCOMPARE(lv->columnSpan(last, 0), lv->columnCount());
    const QString title = lv->item(last, 0)->text();
    QVERIFY2(title.contains("Obstacle") && title.contains("A only"), qPrintable(title));
    QCOMPARE(lv->item(last + 1, 0)->text(), QString("A"));
    QCOMPARE(lv->item(last + 1, 3)->text(), QString::number(ra.level[ra.levels - 1].null_rank));
    QVERIFY2(levelTableFits(lv).isEmpty(), qPrintable(levelTableFits(lv)));
    // All of it shows without scrolling: the table is as tall as its rows.
    QCOMPARE(lv->verticalScrollBar()->maximum(), 0);
  }

  void splitReadoutKeepsClearOfTheGauge() {
    MainWindow w;
    QVERIFY(openSplit(w));
    QCOMPARE(w.size(), QSize(1280, 800));
    for (SceneView* v : {w.view(), w.viewB()}) {
      const QImage img = v->grabFramebuffer();  // paints the half, so the rects are this frame's
      const QRectF ro = v->readoutRect(), g = v->gaugeRect();
      QVERIFY(!ro.isEmpty() && !g.isEmpty());
      QVERIFY2(!ro.intersects(g), qPrintable(QString("read-out right %1, gauge left %2").arg(ro.right()).arg(g.left())));
      QVERIFY(QRectF(v->rect()).contains(ro));
      // The half is narrower than the read-out's longest line: it wrapped, nothing was lost.
      const QString text = v->readoutText();
      QVERIFY(QFontMetrics(v->font()).horizontalAdvance(text.split('\n').value(1)) > ro.width());
      // Pixels: the read-out's dark text stays in its box; the strip beside it, up to the
      // gauge, has none (labels are placed elsewhere, off both).
      const double dpr = img.devicePixelRatio();
      int stray = 0;
      for (int y = int(ro.top()); y < int(ro.bottom()); ++y)
        for (int x = int(ro.right()) + 1; x < int(g.left()); ++x) {
          bool label = false;
          for (const LabelLayout::Label& l : v->labelLayout().labels()) label = label || l.rect.contains(x, y);
          const QColor c = img.pixelColor(int(x * dpr), int(y * dpr));
          if (!label && c.red() < 70 && c.green() < 70 && c.blue() < 70) ++stray;
        }
      QCOMPARE(stray, 0);
    }
    // Each half reads its own run: B's line is in B's half only.
    QVERIFY(!w.view()->readoutText().contains("B: "));
    QVERIFY(w.viewB()->readoutText().contains("B: "));
  }

  void splitHalvesPanAndZoomTogether() {
    MainWindow w;
    QVERIFY(openSplit(w));
    SceneView* va = w.view();
    SceneView* vb = w.viewB();
    QCOMPARE(va->pixelsPerMetre(), vb->pixelsPerMetre());
    // A wheel zoom in A's half, about the target (off the centre): B's half zooms the same.
    const double s0 = va->pixelsPerMetre();
    const Vec3 t = w.runner()->sim()->report().p_Ad;
    const QPointF at = va->toScreen(t);
    QVERIFY(QLineF(at, QPointF(va->width() / 2, va->height() / 2)).length() > 20);
    const Vec3 under = va->toWorld(at);
    QWheelEvent wheel(at, va->mapToGlobal(at), QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(va, &wheel);
    QVERIFY(va->pixelsPerMetre() > 1.3 * s0);
    QVERIFY((va->toWorld(at) - under).norm() < 1e-9);  // about the cursor
    QCOMPARE(vb->pixelsPerMetre(), va->pixelsPerMetre());
    QVERIFY((vb->centre() - va->centre()).norm() < 1e-12);
    // The same region: corners equal up to the halves' width difference (the splitter's pixels).
    auto sameRegion = [&] {
      const double tol = (std::abs(va->width() - vb->width()) + 1) / va->pixelsPerMetre();
      for (const QPointF f : {QPointF(0, 0), QPointF(1, 1), QPointF(0, 1), QPointF(1, 0)}) {
        const Vec3 a = va->toWorld(QPointF(f.x() * va->width(), f.y() * va->height()));
        const Vec3 b = vb->toWorld(QPointF(f.x() * vb->width(), f.y() * vb->height()));
        if ((a - b).norm() > tol) return false;
      }
      return true;
    };
    QVERIFY(sameRegion());
    // A middle-button pan in B's half: A's half pans with it.
    const Vec3 c0 = vb->centre();
    const QPoint p0(vb->width() / 2, vb->height() / 2 + 40), p1 = p0 + QPoint(60, 30);
    QTest::mousePress(vb, Qt::MiddleButton, {}, p0);
    for (int k = 1; k <= 5; ++k) QTest::mouseMove(vb, p0 + (p1 - p0) * k / 5);
    QTest::mouseRelease(vb, Qt::MiddleButton, {}, p1);
    const double ppm = vb->pixelsPerMetre();
    QVERIFY((vb->centre() - (c0 - Vec3(60 / ppm, -30 / ppm, 0))).norm() < 1e-9);
    QVERIFY((va->centre() - vb->centre()).norm() < 1e-12);
    QVERIFY(sameRegion());
    // The target (drawn by toScreen, like everything) at the same place in both halves.
    QVERIFY(QLineF(va->toScreen(t), vb->toScreen(t)).length() <= 0.5 * std::abs(va->width() - vb->width()) + 1e-9);
    // Not split: the halves move alone again (B's hidden half follows nothing).
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QTest::qWait(50);
    const double sb = vb->pixelsPerMetre();
    QApplication::sendEvent(va, &wheel);
    QCOMPARE(vb->pixelsPerMetre(), sb);
  }

  void splitExportWritesBothHalves() {
    MainWindow w;
    QVERIFY(openSplit(w));
    SceneView* va = w.view();
    SceneView* vb = w.viewB();
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QColor blueA(40, 90, 170), violetB(kRunBColor.rgb());
    // Checks an exported image: A's half (blue arms, no violet) left, B's (violet) right, at
    // least `least` pixels of each run's colour.
    auto check = [&](const QImage& img, int least) {
      QCOMPARE(img.size(), QSize(va->width() + vb->width(), std::max(va->height(), vb->height())));
      QVERIFY(std::abs(img.width() - 2 * va->width()) <= 8);
      const int mid = va->width();
      const int a_blue = pixelsNear(img, blueA, 0, mid), a_violet = pixelsNear(img, violetB, 0, mid);
      const int b_violet = pixelsNear(img, violetB, mid, img.width());
      QVERIFY2(a_blue > least && b_violet > least && a_violet < 20,
               qPrintable(QString("A: %1 blue, %2 violet; B: %3 violet").arg(a_blue).arg(a_violet).arg(b_violet)));
    };
    const QString png = dir.filePath("split.png");
    QVERIFY(w.exportScene(png));
    QImage img(png);
    QVERIFY(!img.isNull());
    check(img, 300);  // 402 blue, 417 violet in the 302 px halves at 1280x800
    // The same as on screen: the halves' own frames, side by side.
    QCOMPARE(img.copy(0, 0, va->width(), va->height()), va->grabFramebuffer().convertToFormat(img.format()));
    // SVG: both halves too, drawn by the same painter code.
    const QString svg = dir.filePath("split.svg");
    QVERIFY(w.exportScene(svg));
    QSvgRenderer r(svg);
    QVERIFY(r.isValid());
    QCOMPARE(r.viewBox(), QRect(QPoint(0, 0), img.size()));
    QImage drawn(img.size(), QImage::Format_RGB32);
    drawn.fill(Qt::white);
    QPainter p(&drawn);
    r.render(&p);
    p.end();
    // 250, not 300: the SVG's strokes, rendered again by QSvgRenderer, are antialiased
    // otherwise and fewer pixels keep the arms' exact colour: 277 blue and 281 violet in the
    // 302 px halves at 1280x800 (the PNG's 402 and 417). Halves drawing 300 would need about
    // 25 px more each, taken from the 300 px and 360 px docks that show their text whole at
    // that size (issue 24.3). 250 still tells a drawn half from an empty or a wrong one (< 20).
    check(drawn, 250);
    // One view again: the export is that view alone, at its size.
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QTest::qWait(100);
    QVERIFY(w.exportScene(png));
    QCOMPARE(QImage(png).size(), va->size());
  }

  void view3dDrawsRunBInItsColour() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    QTest::keyClick(&w, Qt::Key_3, Qt::ControlModifier);  // View > 3D view
    QVERIFY(w.is3D());
    QVERIFY(clickCompareEntry(w, "compare0"));
    QVERIFY(playToEnd(w));
    // B (obstacle task off) ends through the bottle, A around it: B's arms stand apart.
    View3D* v = w.view3d();
    QVERIFY(v->readoutText().contains("translucent violet arms = " + w.runner()->labelB()));
    const QImage on = v->grabFramebuffer();
    QVERIFY(!on.isNull());
    QVERIFY(clickCompareEntry(w, "compareOff"));  // A's state is kept: only B's arms leave
    QVERIFY(!v->readoutText().contains("translucent violet"));
    const QImage off = v->grabFramebuffer();
    QCOMPARE(on.size(), off.size());
    const int n = violetChanged(on, off);
    QVERIFY2(n > 300, qPrintable(QString("violet pixels only with B: %1").arg(n)));
    // And nothing violet appears without B (the off frame against itself is the baseline).
    QCOMPARE(violetChanged(off, off), 0);
  }

  void splitShowsTwoViewsAndADragInEitherMovesBoth() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("obstacle_wheelchair")));
    // Off while not comparing.
    QVERIFY(!clickMenuAction(w, "View", "compareSplit"));
    QVERIFY(clickCompareEntry(w, "compare0"));
    // Split before the first step: B's half says B has not started (it is being compared).
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QTest::qWait(50);
    QVERIFY(w.viewB());
    QCOMPARE(w.viewB()->readoutText().split('\n').value(1), QString("B: not started"));
    for (int i = 0; i < 5; ++i) QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(100);
    SceneView* va = w.view();
    SceneView* vb = w.viewB();
    QVERIFY(vb && vb->isVisible() && w.compareSplit());
    QCOMPARE(va->shows(), SceneView::Shows::RunA);
    QCOMPARE(vb->shows(), SceneView::Shows::RunB);
    QVERIFY(std::abs(va->width() - vb->width()) <= 8);
    QVERIFY(vb->mapTo(&w, QPoint(0, 0)).x() > va->mapTo(&w, QPoint(0, 0)).x() + va->width() / 2);
    // Each half reads its own run: A's lines in A's, B's line (with B - A) in B's.
    QVERIFY(va->readoutText().contains("grasp error"));
    const QString rb = vb->readoutText();
    QVERIFY2(rb.split('\n').size() == 2 && rb.split('\n')[1].startsWith("B: "), qPrintable(rb));
    QCOMPARE(numberAfter(rb, "path error ="),
             QString::number(1000 * w.runner()->simB()->report().path_error, 'g', 3).toDouble());
    // Drag the target in B's half: the document's target moves, so both runs' do.
    const QPoint p0 = vb->toScreen(w.runner()->sim()->report().p_Ad).toPoint();
    const QPoint p1 = p0 + QPoint(-40, 25);
    QCOMPARE(targetPixels(va->grabFramebuffer(), va->toScreen(vb->toWorld(p1)), 4), 0);
    drag(vb, p0, p1, 6);
    const Vec3 goal = vb->toWorld(p1);
    const int abs = w.document()->absoluteTask();
    const Path& pa = w.runner()->sim()->scene().tasks[abs].path;
    const Path& pb = w.runner()->simB()->scene().tasks[abs].path;
    QVERIFY(!pa.points.empty() && !pb.points.empty());
    QVERIFY((pa.points[0] - goal).norm() < 1e-9);
    QVERIFY((pb.points[0] - goal).norm() < 1e-12);
    QTest::keyClick(&w, Qt::Key_S);
    QVERIFY((w.runner()->sim()->report().p_Ad - goal).norm() < 1e-9);
    QVERIFY((w.runner()->simB()->report().p_Ad - goal).norm() < 1e-9);
    // Both halves draw the target where it was dropped (the views share one scale and centre).
    const QImage ga = va->grabFramebuffer(), gb = vb->grabFramebuffer();
    QVERIFY(std::abs(va->pixelsPerMetre() - vb->pixelsPerMetre()) < 1e-9);
    QVERIFY2(targetPixels(gb, vb->toScreen(goal), 4) > 4, "B's half draws the target at the drop");
    QVERIFY2(targetPixels(ga, va->toScreen(goal), 4) > 4, "A's half draws the target at the drop");
    // A drag in A's half moves both too.
    const QPoint q0 = va->toScreen(goal).toPoint(), q1 = q0 + QPoint(30, 0);
    drag(va, q0, q1, 4);
    QVERIFY((w.runner()->simB()->scene().tasks[abs].path.points[0] - va->toWorld(q1)).norm() < 1e-12);
    // Off again: one overlaid view; stopping the comparison ends the split too.
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QVERIFY(!vb->isVisible() && va->shows() == SceneView::Shows::Overlay);
    QVERIFY(clickMenuAction(w, "View", "compareSplit"));
    QVERIFY(w.compareSplit());
    QVERIFY(clickCompareEntry(w, "compareOff"));
    QVERIFY(!w.compareSplit());
    QCOMPARE(va->shows(), SceneView::Shows::Overlay);
  }
};

QTEST_MAIN(TestCompare)
#include "test_compare.moc"
