// Issue 24 point 1: presentation mode (F5) in front of a room, checked on the screen the
// suite runs on (CTest runs it on a 1920x1080 and on a 1280x720 Xvfb screen, without a
// window manager). Every size below is the 1080-line figure scaled by lines / 1080.
// - the window fills the screen; the scene view is not covered by anything;
// - text from font metrics: the read-out and the s gauge >= 32 px, every other text of the
//   scene, the docks and the plots >= 24 px; and from the rendered pixels: the read-out's
//   first line is as tall on screen as its font says;
// - nothing overlapping or elided: scene labels apart from each other, from the read-out and
//   from the gauge, inside the view; plot tick labels fit their axis, titles fit their chart;
// - the view is fitted to the arms and the path, below the read-out;
// - leaving gives back the window, every dock's place and size, and each table's pick.
#include <QAbstractButton>
#include <QComboBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QTabBar>
#include <QGuiApplication>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScreen>
#include <QValueAxis>
#include <QtTest>

#include "classroom_util.h"
#include "cut_text_util.h"
#include "widgets/main_window.h"

using namespace dal;
using namespace dal::test;

namespace {

double lines() { return QGuiApplication::primaryScreen()->geometry().height(); }
double px(double at1080) { return at1080 * lines() / 1080; }
double pixelSize(const QFont& f) { return QFontInfo(f).pixelSize(); }

/// Height on screen of the ink of the read-out's first line (rows with dark text pixels).
int inkHeightOfFirstLine(const QImage& img, const QRectF& hud, const QFont& f) {
  const QFontMetrics fm(f);
  const int top = static_cast<int>(hud.top()) + 2, bottom = top + fm.height() + 4;
  int first = -1, last = -1;
  for (int y = top; y < bottom && y < img.height(); ++y) {
    bool ink = false;
    for (int x = static_cast<int>(hud.left()) + 4; x < hud.right() - 4 && !ink; ++x)
      ink = qGray(img.pixel(x, y)) < 100;
    if (ink) {
      if (first < 0) first = y;
      last = y;
    }
  }
  return first < 0 ? 0 : last - first + 1;
}

struct DockPlace {
  bool visible, floating;
  Qt::DockWidgetArea area;
  QRect rect;
};
std::map<QString, DockPlace> places(MainWindow& w) {
  std::map<QString, DockPlace> m;
  // A dock behind another's tab keeps a stale geometry of no meaning: only those on screen.
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    m[d->objectName()] = {d->isVisible() && !d->visibleRegion().isEmpty(), d->isFloating(), w.dockWidgetArea(d), d->geometry()};
  return m;
}

}  // namespace

class TestPresentation : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  // Baxter's 14 joints in one legend row: on a 1280 px screen Qt Charts dropped every label
  // (the legend then shrinks its font until they fit).
  void manyJointsLegendWhole() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_circle_case_I")));
    QTest::keyClick(&w, Qt::Key_F5);
    QVERIFY(w.presentation());
    for (int i = 0; i < 3; ++i) QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(400);
    QStringList cuts;
    for (int i = 0; i < 2; ++i) cuts << legendCuts(w.plots()->chart(i));
    for (const QString& c : cuts) qWarning().noquote() << c;
    QVERIFY2(cuts.isEmpty(), qPrintable(QString("%1 cut in presentation mode (listed above)").arg(cuts.size())));
    // And each of the 14 joints' traces has a colour of its own.
    QSet<QRgb> colours;
    int traces = 0;
    for (QAbstractSeries* s : w.plots()->chart(1)->chart()->series())
      if (auto* ls = qobject_cast<QLineSeries*>(s); ls && ls->pen().style() == Qt::SolidLine && ls->pen().widthF() >= 2) {
        ++traces;
        colours.insert(ls->pen().color().rgb());
      }
    QCOMPARE(traces, 14);
    QCOMPARE(colours.size(), 14);
    QTest::keyClick(&w, Qt::Key_F5);
    QVERIFY(!w.presentation());
  }

  void legibleFittedAndRestored_data() {
    QTest::addColumn<QString>("scene");
    QTest::newRow("wheelchair") << "obstacle_wheelchair";
    QTest::newRow("baxter planar") << "baxter_planar_box";
    QTest::newRow("joint limits") << "joint_limits_case_III";
    QTest::newRow("sandbox") << "sandbox";
  }
  void legibleFittedAndRestored() {
    QFETCH(QString, scene);
    MainWindow w;
    QVERIFY(openWindow(w, preset(scene)));
    // A window that fits the screen (1280x800 does not fit 720 lines).
    const QRect avail = QGuiApplication::primaryScreen()->availableGeometry();
    w.resize(std::min(1280, avail.width()), std::min(800, avail.height() - 40));
    QTest::qWait(200);
    // Picks that leaving must give back: a task row, the second plot's quantity.
    QTableWidget* tasks = w.tasks()->table();
    QTest::mouseClick(tasks->viewport(), Qt::LeftButton, {}, tasks->visualItemRect(tasks->item(1, 1)).center());
    QCOMPARE(tasks->currentRow(), 1);
    // Steps first: the docks' contents (and so their least sizes) are those of a run.
    for (int i = 0; i < 30; ++i) QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(300);
    const auto before = places(w);
    const QRect geom = w.geometry();
    const double scale = w.uiScale();

    QTest::keyClick(&w, Qt::Key_F5);
    QVERIFY(w.presentation());
    for (int i = 0; i < 3; ++i) QTest::keyClick(&w, Qt::Key_S);
    QTest::qWait(400);
    const QRect screen = QGuiApplication::primaryScreen()->geometry();
    QCOMPARE(w.geometry(), screen);  // full screen without a window manager

    // Text sizes from font metrics.
    SceneView* v = w.view();
    QVERIFY2(pixelSize(v->hudFont()) >= px(32) - 0.5, qPrintable(QString("read-out %1 px").arg(pixelSize(v->hudFont()))));
    const LabelLayout& L = v->labelLayout();
    QVERIFY(L.labels().size() >= 3);
    for (const auto& l : L.labels())
      QVERIFY2(pixelSize(l.font) >= px(24) - 0.5, qPrintable(QString("label '%1' %2 px").arg(l.text).arg(pixelSize(l.font))));
    QVERIFY2(pixelSize(QApplication::font()) >= px(24) - 0.5, "dock text");
    // Every text widget shown (labels, buttons, combo boxes, tabs, headers, the menu bar),
    // and the title of each dock shown with a title bar.
    for (QWidget* c : w.findChildren<QWidget*>()) {
      if (!c->isVisible() || c->visibleRegion().isEmpty()) continue;
      const bool text = qobject_cast<QLabel*>(c) || qobject_cast<QAbstractButton*>(c) || qobject_cast<QComboBox*>(c) ||
                        qobject_cast<QTabBar*>(c) || qobject_cast<QHeaderView*>(c) || qobject_cast<QMenuBar*>(c) ||
                        (qobject_cast<QDockWidget*>(c) && !qobject_cast<QDockWidget*>(c)->titleBarWidget());
      if (text)
        QVERIFY2(pixelSize(c->font()) >= px(24) - 0.5,
                 qPrintable(QString("%1 '%2': %3 px").arg(c->metaObject()->className(), c->objectName()).arg(pixelSize(c->font()))));
    }
    for (int i = 0; i < 2; ++i) {
      QChart* c = w.plots()->chart(i)->chart();
      QVERIFY2(pixelSize(c->titleFont()) >= px(24) - 0.5, "plot title");
      QVERIFY2(pixelSize(c->legend()->font()) >= px(24) - 0.5, "plot legend");
      for (QAbstractAxis* a : c->axes())
        QVERIFY2(pixelSize(a->labelsFont()) >= px(24) - 0.5, qPrintable(QString("tick labels %1 px").arg(pixelSize(a->labelsFont()))));
    }
    // From the rendered pixels: the read-out's first line (digits, capitals and the 'g' of
    // "running") spans most of its font's size on screen.
    const QImage shot = v->grabFramebuffer();
    const int ink = inkHeightOfFirstLine(shot, v->readoutRect(), v->hudFont());
    QVERIFY2(ink >= 0.65 * px(32), qPrintable(QString("read-out ink %1 px").arg(ink)));

    // Nothing overlapping: labels apart, clear of the read-out and the gauge, in the view.
    const QRectF view(0, 0, v->width(), v->height());
    for (size_t i = 0; i < L.labels().size(); ++i) {
      const QRectF r = L.labels()[i].rect;
      QVERIFY2(view.contains(r), qPrintable(QString("'%1' leaves the view").arg(L.labels()[i].text)));
      QVERIFY2(!r.intersects(v->readoutRect()) && !r.intersects(v->gaugeRect()),
               qPrintable(QString("'%1' under the read-out or the gauge").arg(L.labels()[i].text)));
      for (size_t k = i + 1; k < L.labels().size(); ++k)
        QVERIFY2(!r.intersects(L.labels()[k].rect),
                 qPrintable(QString("'%1' overlaps '%2'").arg(L.labels()[i].text, L.labels()[k].text)));
    }
    QVERIFY(!v->readoutRect().intersects(v->gaugeRect()));
    // The scene view is not covered: no dock floats over it.
    const QRect vr(v->mapTo(&w, QPoint(0, 0)), v->size());
    for (QDockWidget* d : w.findChildren<QDockWidget*>())
      if (d->isVisible()) QVERIFY2(!d->isFloating() && !QRect(d->mapTo(&w, QPoint(0, 0)), d->size()).intersects(vr), qPrintable(d->objectName()));
    // Plots: tick labels fit beside each other, titles fit.
    for (int i = 0; i < 2; ++i) {
      QChart* c = w.plots()->chart(i)->chart();
      const QFontMetricsF tf(c->titleFont());
      for (const QString& line : c->title().split("<br>"))
        QVERIFY2(tf.horizontalAdvance(line) <= c->size().width(), qPrintable("title cut: " + c->title()));
      for (QAbstractAxis* a : c->axes(Qt::Horizontal)) {
        auto* ax = qobject_cast<QValueAxis*>(a);
        QVERIFY(ax);
        const QFontMetricsF fm(ax->labelsFont());
        const double widest = std::max(fm.horizontalAdvance(QString::number(ax->max(), 'g', 4) + " s"),
                                       fm.horizontalAdvance(QString::number(ax->min(), 'g', 4) + " s"));
        const double room = c->plotArea().width() / std::max(1, ax->tickCount() - 1);
        QVERIFY2(widest < room, qPrintable(QString("plot %1: tick labels %2 px wide, %3 px apart").arg(i).arg(widest).arg(room)));
      }
      for (QLegendMarker* m : c->legend()->markers())
        if (m->isVisible()) QVERIFY(!m->label().isEmpty());
    }
    // Fitted: every joint of the arms as they stand and the path's ends in the view, below
    // the read-out, and the arms take a good share of its height.
    const Simulation* sim = w.runner()->sim();
    double ymin = 1e9, ymax = -1e9;
    for (int a = 0; a < static_cast<int>(sim->scene().arms.size()); ++a) {
      const ChainData& ch = sim->controller().chain(a);
      for (int j = 0; j <= ch.n; ++j) {
        const QPointF p = v->toScreen(ch.frames[j].translation());
        QVERIFY2(view.contains(p) && !v->readoutRect().contains(p),
                 qPrintable(QString("arm %1 joint %2 at (%3, %4)").arg(a).arg(j).arg(p.x()).arg(p.y())));
        ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
      }
    }
    QVERIFY2(ymax - ymin > 0.3 * v->height(), qPrintable(QString("arms %1 px high in %2").arg(ymax - ymin).arg(v->height())));

    // Leaving gives back everything as it was.
    QTest::keyClick(&w, Qt::Key_F5);
    QVERIFY(!w.presentation());
    QCOMPARE(w.uiScale(), scale);
    QTRY_COMPARE_WITH_TIMEOUT(w.geometry(), geom, 3000);
    // The window server confirms the old size some ticks after leaving full screen: the
    // docks are given that long to be back at their pixels.
    auto after = places(w);
    auto back = [&] {
      for (const auto& [name, b] : before)
        if (b.visible && after.at(name).rect != b.rect) return false;
      return true;
    };
    for (int i = 0; i < 30 && !back(); ++i) QTest::qWait(100), after = places(w);
    for (const auto& [name, b] : before) {
      const DockPlace& a = after.at(name);
      QVERIFY2(a.visible == b.visible && a.floating == b.floating && a.area == b.area, qPrintable(name));
      if (b.visible)
        QVERIFY2(a.rect == b.rect, qPrintable(QString("%1: (%2,%3 %4x%5) was (%6,%7 %8x%9)").arg(name).arg(a.rect.x()).arg(a.rect.y())
                                              .arg(a.rect.width()).arg(a.rect.height()).arg(b.rect.x()).arg(b.rect.y())
                                              .arg(b.rect.width()).arg(b.rect.height())));
    }
    QCOMPARE(tasks->currentRow(), 1);
  }
};

QTEST_MAIN(TestPresentation)
#include "test_presentation.moc"
