// The 3D view, the export dialog and the replay dock under Xvfb: spatial presets open in 3D
// and draw, the target drags on the task plane and undoes, the camera orbits and zooms, the
// dialog refuses a trajectory past the limits unless forced and writes atomically, and an
// exported file replays on the robot it was made for (and is refused by another robot).
#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include "core/control/path.h"
#include "core/io/scene_io.h"
#include "core/io/trajectory_io.h"
#include "core/export/robot_export.h"
#include "widgets/main_window.h"
#include "widget_test_util.h"

using namespace dal;
using dal::test::distinctColours;
using dal::test::masterEe;
using dal::test::openWindow;

namespace {
QString preset(const char* name) { return MainWindow::scenesDir() + "/" + name + ".json"; }

/// Case III of the Baxter circle, shortened, with every joint's velocity bound overridden to
/// `vel` rad/s (the pseudo-inverse does not respect bounds, so a low one is crossed).
Scene baxterScene(double duration, double vel = 0) {
  Scene s = loadScene(preset("baxter_circle_case_III").toStdString()).scene;
  s.duration = duration;
  if (vel > 0)
    for (ArmSpec& a : s.arms) {
      std::vector<JointOverride> o(a.model.dof());
      for (auto& j : o) j.velocity = vel;
      applyJointOverrides(a.model, o);
    }
  return s;
}
}  // namespace

class TestView3D : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  void spatialScenesOpenIn3D() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_circle_case_III")));
    QVERIFY(w.is3D());
    for (int i = 0; i < 20; ++i) w.runner()->stepOnce();
    const QImage img = w.view3d()->grabFramebuffer();
    QVERIFY(!img.isNull());
    QVERIFY2(distinctColours(img) > 100, qPrintable(QString::number(distinctColours(img))));
    // The whole-window grab carries the 3D view with its read-out: not the background alone.
    const QImage win = w.grabWindowImage();
    const QPoint o = w.view3d()->mapTo(&w, QPoint(0, 0));
    const QImage hud = win.copy(QRect(o, QSize(300, 40)));
    int dark = 0;
    for (int y = 0; y < hud.height(); ++y)
      for (int x = 0; x < hud.width(); ++x) dark += qGray(hud.pixel(x, y)) < 90;
    QVERIFY2(dark > 100, qPrintable(QString("%1 text pixels in the read-out").arg(dark)));
    QVERIFY(w.openFile(preset("sandbox")));
    QVERIFY(!w.is3D());
    w.show3D(true);  // a planar scene can be seen in 3D too
    QVERIFY(w.is3D());
    QVERIFY(distinctColours(w.view3d()->grabFramebuffer()) > 60);
    // Only PNG from the 3D view; SVG is refused, nothing written.
    QTemporaryDir d;
    QVERIFY(w.exportScene(d.filePath("v.png")));
    QVERIFY(QImage(d.filePath("v.png")).width() == w.view3d()->width());
    QVERIFY(!w.exportScene(d.filePath("v.svg")));
    QVERIFY(!QFile::exists(d.filePath("v.svg")));
  }

  void dragTargetOnTaskPlaneAndUndo() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("jaco_lwr_woodblock_case_B")));
    QVERIFY(w.is3D());
    View3D* v = w.view3d();
    for (int i = 0; i < 5; ++i) w.runner()->stepOnce();
    const Scene before = w.document()->scene();
    const Path circle = before.tasks[w.document()->absoluteTask()].path;
    QCOMPARE(circle.kind, Path::Kind::Circle);
    Vec3 o, n;
    v->taskPlane(o, n);
    QVERIFY((n - circle.normal.normalized()).norm() < 1e-12);
    QPointF s;
    QVERIFY(v->project(v->targetPoint(), s));
    const Vec3 ee0 = masterEe(w);
    const QPoint p0 = s.toPoint();
    QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, p0);
    for (int k = 1; k <= 5; ++k) {
      QMouseEvent mv(QEvent::MouseMove, QPointF(p0 + QPoint(8 * k, 5 * k)), v->mapToGlobal(QPointF(p0 + QPoint(8 * k, 5 * k))),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(v, &mv);
    }
    QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, p0 + QPoint(40, 25));
    const Path& held = w.document()->scene().tasks[w.document()->absoluteTask()].path;
    Vec3 target, vel;
    evaluatePath(held, 0, target, vel);
    // The dragged target stays on the plane the circle was in, and moved by centimetres.
    QVERIFY2(std::abs((target - o).dot(n)) < 1e-9, qPrintable(QString::number((target - o).dot(n))));
    QVERIFY((target - o).norm() > 0.01);
    QVERIFY((masterEe(w) - ee0).norm() > 1e-3);  // paused: the arms settled toward it
    // One drag is one undo step: the circle comes back.
    QCOMPARE(w.document()->undoStack()->count(), 1);
    w.document()->undoStack()->undo();
    QVERIFY(w.document()->scene().tasks[w.document()->absoluteTask()].path == circle);
  }

  void orbitAndZoom() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("baxter_circle_case_II")));
    View3D* v = w.view3d();
    const double yaw = v->yaw(), dist = v->distance();
    const QPoint corner(15, v->height() - 40);
    QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, corner);
    QMouseEvent mv(QEvent::MouseMove, QPointF(corner + QPoint(60, 0)), v->mapToGlobal(QPointF(corner + QPoint(60, 0))),
                   Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v, &mv);
    QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, corner + QPoint(60, 0));
    QVERIFY(std::abs(v->yaw() - (yaw - 0.6)) < 1e-9);
    QCOMPARE(w.document()->undoStack()->count(), 0);  // orbiting edits nothing
    QWheelEvent wheel(QPointF(100, 100), v->mapToGlobal(QPointF(100, 100)), QPoint(), QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(v, &wheel);
    QVERIFY(v->distance() < dist);
  }

  void exportDialogWritesAndValidates() {
    QTemporaryDir d;
    ExportDialog dlg(baxterScene(4.0));
    dlg.finishRun();
    QVERIFY(dlg.runDone());
    QCOMPARE(dlg.progress(), 1000);
    QCOMPARE(dlg.robots().size(), 1);
    QVERIFY(dlg.robots().front().startsWith("baxter"));
    QVERIFY(dlg.violations().empty());
    QVERIFY2(dlg.report().contains("Within the robot's position and velocity limits"), qPrintable(dlg.report()));
    dlg.setRate(50);
    const QString file = d.filePath("case3.yaml");
    dlg.setFormat("ros-yaml");
    dlg.setPath(file);
    QVERIFY(dlg.canExport());
    QVERIFY(dlg.exportNow());
    const Trajectory t = loadTrajectory(file.toStdString());
    QCOMPARE(t.joint_names.size(), size_t(14));
    QCOMPARE(t.points.size(), size_t(4 * 50 + 1));
    QCOMPARE(t.points.front().t, 0.0);
    QVERIFY(std::abs(t.points.back().t - 4.0) < 1e-9);
    // An unwritable place: refused with the reason, nothing written.
    dlg.setPath(d.filePath("no/such/dir/x.yaml"));
    QVERIFY(!dlg.exportNow());
    QVERIFY2(dlg.report().contains("Not written"), qPrintable(dlg.report()));
    QVERIFY(!QFile::exists(d.filePath("no/such/dir/x.yaml")));
  }

  void exportDialogRefusesPastLimitsUnlessForced() {
    QTemporaryDir d;
    ExportDialog dlg(baxterScene(3.0, 0.02));
    dlg.finishRun();
    QVERIFY(!dlg.violations().empty());
    QVERIFY2(dlg.report().contains("REFUSED unless forced") && dlg.report().contains("velocity"),
             qPrintable(dlg.report()));
    const QString file = d.filePath("fast.csv");
    dlg.setFormat("baxter-csv");
    dlg.setPath(file);
    QVERIFY(!dlg.canExport());
    QVERIFY(!dlg.exportNow());
    QVERIFY(!QFile::exists(file));
    dlg.setForce(true);
    QVERIFY(dlg.exportNow());
    QVERIFY(QFile::exists(file));
    QVERIFY2(dlg.report().contains("forced", Qt::CaseInsensitive), qPrintable(dlg.report()));
  }

  void exportedFileReplaysIn3D() {
    QTemporaryDir d;
    const QString file = d.filePath("replay.csv");
    {
      ExportDialog dlg(baxterScene(3.0));
      dlg.finishRun();
      dlg.setFormat("baxter-csv");
      dlg.setPath(file);
      QVERIFY(dlg.exportNow());
    }
    MainWindow w;
    QVERIFY(openWindow(w, preset("sandbox")));
    QVERIFY(!w.is3D());
    ReplayPanel* rp = w.replayPanel();
    QString err;
    // Wrong robot: the joints do not match; reported, nothing played.
    QVERIFY(!rp->load(file, "lwr4plus", &err));
    QVERIFY2(rp->report().contains("FAIL joints"), qPrintable(rp->report()));
    QVERIFY(!w.view3d()->replay());
    // A file that is not a trajectory: the reason names the file.
    QFile bad(d.filePath("bad.csv"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("time,left_s0\n0,abc\n");
    bad.close();
    QVERIFY(!rp->load(d.filePath("bad.csv"), "baxter", &err));
    QVERIFY2(err.contains("bad.csv"), qPrintable(err));
    // The right robot: checks pass, the 3D view plays it.
    QVERIFY2(rp->load(file, "baxter", &err), qPrintable(err));
    QVERIFY(rp->check() && rp->check()->ok());
    QVERIFY2(rp->report().contains("result: passed"), qPrintable(rp->report()));
    QVERIFY(w.is3D());
    QVERIFY(w.view3d()->replay());
    const auto& P = w.view3d()->replay()->traj.points;
    QCOMPARE(P.size(), size_t(301));
    // The held object's relative pose stayed put along the replay (it was the top task).
    QVERIFY(rp->check()->drift_position < 1e-3);
    rp->seek(150);
    QCOMPARE(w.view3d()->replay()->index, 150);
    rp->seek(0);
    rp->setPlaying(true);
    QTRY_VERIFY_WITH_TIMEOUT(rp->index() > 10, 3000);
    QVERIFY(distinctColours(w.view3d()->grabFramebuffer()) > 60);
    rp->stop();
    QVERIFY(!w.view3d()->replay());
    QVERIFY(!w.is3D());  // back to the planar scene's view
  }
};

QTEST_MAIN(TestView3D)
#include "test_view3d.moc"
