// The scene views' GL surface (GlHost) under Xvfb: what the user sees on the screen is what
// the view draws, and input that arrives at the native GL window the way the user's does
// reaches the view: a drag moves the target in one undo step, the wheel zooms, keyboard
// focus and the window's shortcuts stay with the widgets, the view's tooltip shows on hover.
#include <QScreen>
#include <QSignalSpy>
#include <QToolTip>
#include <QtTest>

#include "widgets/main_window.h"
#include "widget_test_util.h"

using namespace dal;
using dal::test::distinctColours;
using dal::test::openWindow;

namespace {
const QString kScene = DAL_TEST_DATA_DIR "/gui/gui_dual.json";

// Waits until the view has put `n` new frames on the screen.
bool waitFrames(GlHost* v, int n) {
  QSignalSpy swapped(v, &GlHost::frameSwapped);
  v->update();
  for (int i = 0; i < 100 && swapped.count() < n; ++i) {
    swapped.wait(50);
    v->update();
  }
  return swapped.count() >= n;
}

}  // namespace

class TestGlHost : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  // The X server's own pixels under the view (the native window's last swapped frame) against
  // a frame the view renders offscreen: the same picture, so the screen is not blank and the
  // grab used by screenshots shows what the user sees.
  void screenShowsWhatTheViewDraws_data() {
    QTest::addColumn<bool>("three_d");
    QTest::newRow("2D") << false;
    QTest::newRow("3D") << true;
  }
  void screenShowsWhatTheViewDraws() {
    QFETCH(bool, three_d);
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    w.show3D(three_d);
    GlHost* v = three_d ? static_cast<GlHost*>(w.view3d()) : static_cast<GlHost*>(w.view());
    for (int i = 0; i < 10; ++i) w.runner()->stepOnce();
    QVERIFY(waitFrames(v, 2));
    const QPoint g = v->mapToGlobal(QPoint(0, 0));
    const QImage screen = w.screen()->grabWindow(0, g.x(), g.y(), v->width(), v->height()).toImage()
                              .convertToFormat(QImage::Format_RGB32);
    const QImage frame = v->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    QCOMPARE(screen.size(), frame.size());
    QVERIFY2(distinctColours(screen) > 60, qPrintable(QString::number(distinctColours(screen))));
    int differ = 0;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x) {
        const QRgb a = screen.pixel(x, y), b = frame.pixel(x, y);
        differ += std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b)) > 24;
      }
    const double share = double(differ) / (frame.width() * frame.height());
    qInfo("%.3f %% of the pixels differ", 100 * share);
    QVERIFY2(share < 0.01, qPrintable(QString("%1 % of the pixels differ").arg(100 * share)));
  }

  void inputOnTheSurfaceReachesTheView() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    SceneView* v = w.view();
    Document* d = w.document();
    QWindow* s = v->surface();
    QVERIFY(waitFrames(v, 1));
    for (int i = 0; i < 5; ++i) w.runner()->stepOnce();
    const QPoint p0 = v->toScreen(w.runner()->sim()->report().p_Ad).toPoint();
    const QPoint p1 = p0 + QPoint(40, -20);
    QTest::mousePress(s, Qt::LeftButton, {}, p0);
    for (int k = 1; k <= 6; ++k) QTest::mouseMove(s, p0 + (p1 - p0) * k / 6);
    QTest::mouseRelease(s, Qt::LeftButton, {}, p1);
    const Path& path = d->scene().tasks[d->absoluteTask()].path;
    QVERIFY((path.points.at(0) - v->toWorld(p1)).norm() < 1e-9);
    QCOMPARE(d->undoStack()->count(), 1);
    // The click gave the view the keyboard focus; the GL window never took it, so the
    // window's shortcuts (Ctrl+Z, delivered to the focus widget) still work.
    QCOMPARE(QApplication::focusWidget(), static_cast<QWidget*>(v));
    QCOMPARE(QGuiApplication::focusWindow(), w.windowHandle());
    QTest::keyClick(QApplication::focusWidget(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(d->undoStack()->index(), 0);
    // The wheel zooms about the cursor.
    const double scale = v->pixelsPerMetre();
    const QPointF at(v->width() / 2.0, v->height() / 2.0);
    QWheelEvent wheel(at, s->mapToGlobal(at), {}, QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QGuiApplication::sendEvent(s, &wheel);
    QVERIFY(v->pixelsPerMetre() > scale * 1.1);
    // Hovering the surface shows the view's tooltip, as over any widget.
    QTest::mouseMove(s, QPoint(10, v->height() - 10));
    QTest::mouseMove(s, QPoint(12, v->height() - 12));
    QTRY_VERIFY_WITH_TIMEOUT(QToolTip::isVisible(), 3000);
    QCOMPARE(QToolTip::text(), v->toolTip());
    QToolTip::hideText();
  }

  // A view grabbed before it was ever on screen (switched to and grabbed at once) still
  // renders: its GL comes up on an offscreen surface.
  void grabBeforeFirstExposure() {
    MainWindow w;
    QVERIFY(openWindow(w, kScene));
    QVERIFY(!w.view3d()->isVisible());
    const QImage img = w.view3d()->grabFramebuffer();
    QVERIFY(!img.isNull());
    QVERIFY(distinctColours(img) > 60);
  }
};

QTEST_MAIN(TestGlHost)
#include "test_gl_host.moc"
