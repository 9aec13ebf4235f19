// Frame-time benchmark of the main window (prints figures, asserts nothing): 1280x800 with
// every dock and every overlay on (the joint table and the SNS iterations beside the plots), the GUI's own process setup. Two measurements:
//  - driven: 300 frames back to back, each 1/60 s of simulated time and one repaint. A frame
//    lasts from one new scene image on screen to the next (GlHost::frameSwapped after
//    paintGL), so it holds the simulation, the QPainter scene, dock repaints (panels, plots)
//    and the window's raster flush; frames with dock repaints are also shown
//    on their own. DAL_BENCH_VERBOSE=1 names the widgets repainted in each frame.
//  - live: the simulation playing on its own timers for 5 s, as in the GUI: the frame
//    interval a user sees, and the simulated time against the wall time (the fixed dt does
//    not follow the frame rate).
// Run: xvfb-run -a -s "-screen 0 1280x800x24" widgets_bench_frames [scene.json] [frames]
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sys/resource.h>
#include <thread>

#include <QComboBox>
#include <QFile>
#include <QLineEdit>
#include <QProcess>
#include <QTemporaryDir>

#include "widgets/main_window.h"
#include "widgets/sweep_dialog.h"

using namespace dal;

namespace {
void report(const char* what, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  const auto at = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))]; };
  std::printf("%-30s median %6.2f ms   p95 %6.2f ms   worst %6.2f ms   (%zu frames)\n", what, at(0.5), at(0.95),
              v.back(), v.size());
}

// CPU time of the whole process (every thread), ms: unlike wall time, it hardly depends on
// what else the machine runs.
double cpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

// CPU time of the calling thread, ms.
double threadCpuMs() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

// Notes whether any widget other than the scene view got a paint event (a dock repaint).
struct DockPaints : QObject {
  QWidget* view;
  bool seen = false;
  const bool verbose = qEnvironmentVariableIsSet("DAL_BENCH_VERBOSE");  // names the repainted widgets
  explicit DockPaints(QWidget* v) : view(v) {}
  bool eventFilter(QObject* o, QEvent* e) override {
    if (e->type() == QEvent::Paint && o != view) {
      seen = true;
      if (verbose) std::printf("    paint %s %s\n", o->metaObject()->className(), qPrintable(o->objectName()));
    }
    return false;
  }
};

// A frame ends when a new scene-view image is swapped to the screen: the first frameSwapped
// after paintGL (a grab paints without swapping; dock-only repaints only lengthen the
// interval to the next frame).
struct FrameClock {
  QElapsedTimer clock;
  bool painted = false;
  std::vector<double> swaps;  ///< ms on the clock of each frame's swap
  QMetaObject::Connection drawn, shown;
  explicit FrameClock(SceneView* v) {
    clock.start();
    drawn = QObject::connect(v, &SceneView::frameDrawn, v, [this](double) { painted = true; });
    shown = QObject::connect(v, &GlHost::frameSwapped, v, [this] {
      if (!painted) return;
      painted = false;
      swaps.push_back(clock.nsecsElapsed() * 1e-6);
    });
  }
  std::vector<double> intervals() const {
    std::vector<double> d;
    for (size_t i = 1; i < swaps.size(); ++i) d.push_back(swaps[i] - swaps[i - 1]);
    return d;
  }
  ~FrameClock() {
    QObject::disconnect(drawn);
    QObject::disconnect(shown);
  }
  double now() const { return clock.nsecsElapsed() * 1e-6; }
};

void driven(QApplication& app, MainWindow& w, int frames, const char* label) {
  SimRunner* r = w.runner();
  r->setPlaying(false);
  r->reset();
  const int steps_per_frame = std::max(1, static_cast<int>(std::lround(1.0 / 60 / r->sim()->scene().dt)));
  for (int i = 0; i < 20; ++i) app.processEvents();
  w.nullSpace()->refresh();
  w.view()->clearFrameTimes();
  FrameClock fc(w.view());
  DockPaints docks(w.view());
  app.installEventFilter(&docks);
  std::vector<double> sim, frame, plain, with_docks;
  const double cpu0 = cpuMs();
  fc.swaps.push_back(fc.now());
  for (int f = 0; f < frames; ++f) {
    const double t0 = fc.now();
    const size_t n = fc.swaps.size();
    // Through the runner, as playing steps (it logs each step's SNS iterations for the dock).
    r->settle(steps_per_frame * r->sim()->scene().dt);
    sim.push_back(fc.now() - t0);
    w.view()->update();
    QElapsedTimer guard;  // should nothing repaint
    guard.start();
    while (fc.swaps.size() == n && guard.elapsed() < 2000) app.processEvents(QEventLoop::WaitForMoreEvents, 20);
    frame.push_back(fc.swaps.back() - fc.swaps[n - 1]);
    (docks.seen ? with_docks : plain).push_back(frame.back());
    if (docks.verbose) std::printf("  frame %d: %.2f ms\n", f, frame.back());
    docks.seen = false;
  }
  const double cpu = (cpuMs() - cpu0) / frames;
  app.removeEventFilter(&docks);
  std::printf("%s: view %dx%d (%d samples) in a %dx%d window, all overlays on, %s\n", label, w.view()->width(),
              w.view()->height(), viewSamples(), w.width(), w.height(),
              qPrintable(QString::fromStdString(r->sim()->scene().name)));
  report("  paintGL (QPainter, CPU)", w.view()->frameTimes());
  report("  simulation (1/60 s)", sim);
  report("  frame (swap to swap)", frame);
  // The first frame after the reset also builds what later frames reuse (llvmpipe compiles
  // QPainter's shaders, the glyphs are rasterised): shown apart from the steady state.
  std::printf("    first frame after the reset      %6.2f ms\n", frame.front());
  report("    the others", std::vector<double>(frame.begin() + 1, frame.end()));
  report("    without dock repaints", plain);
  report("    with dock repaints", with_docks);
  std::printf("  CPU per frame, all threads of this process (llvmpipe's too, not Xvfb's): %.2f ms\n", cpu);
}

void live(QApplication& app, MainWindow& w, double seconds) {
  SimRunner* r = w.runner();
  r->reset();
  for (int i = 0; i < 20; ++i) app.processEvents();
  FrameClock fc(w.view());
  const double t0 = r->sim()->t();
  const int s0 = r->sim()->steps();
  QElapsedTimer wall;
  wall.start();
  r->setPlaying(true);
  while (wall.elapsed() < seconds * 1000) app.processEvents(QEventLoop::WaitForMoreEvents, 20);
  r->setPlaying(false);
  const std::vector<double> intervals = fc.intervals();
  const double elapsed = wall.nsecsElapsed() * 1e-9;
  const Simulation* sim = r->sim();
  std::printf("live, playing %.1f s: %zu frames (%.1f per second)\n", elapsed, intervals.size() + 1,
              (intervals.size() + 1) / elapsed);
  report("  frame interval", intervals);
  std::printf("  simulated %.3f s in %.3f s wall (speed %gx): %d steps of the fixed dt = %g s\n", sim->t() - t0,
              elapsed, r->speed(), sim->steps() - s0, sim->scene().dt);
}
// A 16-run sweep of the fault scene from Simulation > Sweep (issue 23), with the scene playing
// and paused: the frame rate the window keeps, and the sweep's wall time against headless
// --sweep of the same values run right after each (its rows must be the window's, bit for
// bit: the check column). The GUI ticks at 32 Hz while a sweep runs.
void sweepCase(QApplication& app, MainWindow& w) {
  const QString file = MainWindow::scenesDir() + "/fault_tolerance_q1_50_t5.json";
  if (!w.openFile(file)) return;
  QString times;
  for (int k = 0; k < 16; ++k) times += (k ? "," : "") + QString::number(1 + 0.5 * k);
  SweepDialog* d = w.openSweep();
  d->findChild<QComboBox*>("sweepPath1")->setEditText("faults[0].time");
  d->findChild<QLineEdit*>("sweepValues1")->setText(times);
  d->findChild<QComboBox*>("sweepMetric")->setEditText("fault_r_*");
  std::printf("sweep in the window, 16 runs of fault_tolerance_q1_50_t5 (%u cores):\n",
              std::max(1u, std::thread::hardware_concurrency()));
  std::printf("  %-8s %7s %8s %10s %10s %7s %12s   %s\n", "scene", "frames", "per s", "window", "headless", "ratio",
              "GUI thread", "rows equal (bit for bit)");
  for (bool playing : {true, false}) {
    for (int i = 0; i < 20; ++i) app.processEvents();
    SimRunner* r = w.runner();
    r->reset();
    FrameClock fc(w.view());
    QElapsedTimer wall;
    wall.start();
    r->setPlaying(playing);
    const double gui0 = threadCpuMs();
    if (!d->start()) {
      std::printf("warning: the sweep was refused: %s\n", qPrintable(d->status()));
      return;
    }
    // A blocking event loop, as the GUI's: processEvents(flags, ms) would spin this thread.
    QEventLoop loop;
    QObject::connect(d, &SweepDialog::sweepFinished, &loop, &QEventLoop::quit);
    if (d->running()) loop.exec();
    const double sweep_s = wall.nsecsElapsed() * 1e-9;
    const double gui_s = (threadCpuMs() - gui0) * 1e-3;
    r->setPlaying(false);
    const size_t frames = fc.intervals().size() + 1;
    const QString window_csv = d->csv();

    QTemporaryDir tmp;
    QProcess p;
    QElapsedTimer h;
    h.start();
    p.start(QStringLiteral(DAL_APP_PATH), {"--headless", file, "--sweep", "faults[0].time=" + times, "--sweep-metric",
                                           "fault_r_*", "--out", tmp.path(), "--quiet"});
    p.waitForFinished(600000);
    const double headless_s = h.nsecsElapsed() * 1e-9;
    QFile f(tmp.filePath("sweep.csv"));
    const bool same = f.open(QIODevice::ReadOnly) && QString::fromUtf8(f.readAll()) == window_csv;
    std::printf("  %-8s %7zu %8.1f %9.2fs %9.2fs %7.2f %11.2fs   %s\n", playing ? "playing" : "paused", frames,
                frames / sweep_s, sweep_s, headless_s, sweep_s / headless_s, gui_s,
                same ? "yes" : "NO: a defect, the figures in this row do not count");
  }
}
}  // namespace

int main(int argc, char** argv) {
  reuseLargeAllocations();  // as the GUI does (app/gui.cpp)
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("DualArmLabBench");
  const QString scene = argc > 1 ? argv[1] : MainWindow::scenesDir() + "/sandbox.json";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 300;
  MainWindow w;
  w.resize(1280, 800);
  w.show();
  if (!w.openFile(scene)) return 1;
  w.show3D(false);  // the planar view is the one with the overlays
  Overlays all;     // every overlay on (the defaults), ghosts included
  w.view()->setOverlays(all);
  // The joint table and the SNS iterations beside the plots (tabs behind them by default),
  // so all three repaint.
  QDockWidget *plots_dock = nullptr, *joints_dock = nullptr, *sns_dock = nullptr;
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
    if (d->objectName() == "Plots") plots_dock = d;
    if (d->objectName() == "Joints") joints_dock = d;
    if (d->objectName() == "SNS iterations") sns_dock = d;
  }
  if (plots_dock && joints_dock) w.splitDockWidget(plots_dock, joints_dock, Qt::Horizontal);
  if (joints_dock && sns_dock) w.splitDockWidget(joints_dock, sns_dock, Qt::Horizontal);
  for (QDockWidget* d : {plots_dock, joints_dock, sns_dock})
    if (!d || !d->isVisible()) std::printf("warning: dock %s not showing\n", d ? qPrintable(d->objectName()) : "?");
  if (qEnvironmentVariableIsSet("DAL_BENCH_SWEEP_ONLY")) {  // the sweep case alone (profiling it)
    sweepCase(app, w);
    return 0;
  }
  driven(app, w, frames, "main window with docks (plots, joint table and SNS iterations side by side)");
  live(app, w, 5);
  // Plots refresh cost (on the 10 Hz plot tick in the GUI).
  std::vector<double> plots;
  for (int i = 0; i < 30; ++i) {
    w.plots()->refresh();
    plots.push_back(w.plots()->lastRefreshMs());
  }
  report("  plots refresh (2 charts)", plots);
  // Compare mode (issue 15): run B stepped beside A, drawn in the view and every plot.
  Comparison cmp;
  if (!w.document()->scene().comparisons.empty()) {
    cmp = w.document()->scene().comparisons.front();
  } else {
    cmp.set = {{"controller.solver", "pinv"}};
    cmp.label = "pinv";
  }
  if (w.compareWith(cmp)) {
    driven(app, w, frames, qPrintable("compare mode, " + w.runner()->labelB() + ", same docks"));
    live(app, w, 5);
    plots.clear();
    for (int i = 0; i < 30; ++i) {
      w.plots()->refresh();
      plots.push_back(w.plots()->lastRefreshMs());
    }
    report("  plots refresh (2 charts, A and B)", plots);
    // Side by side: a second scene view draws run B in the same window, every frame.
    w.setCompareSplit(true);
    for (int i = 0; i < 20; ++i) app.processEvents();
    if (w.compareSplit() && w.viewB()) {
      driven(app, w, frames, "compare side by side (two scene views), same docks");
      report("  run B's half, paintGL (QPainter, CPU)", w.viewB()->frameTimes());
      live(app, w, 5);
      w.setCompareSplit(false);
    } else {
      std::printf("warning: compare side by side refused\n");
    }
    w.runner()->stopComparing();
  } else {
    std::printf("warning: compare mode refused\n");
  }
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) d->hide();
  for (int i = 0; i < 20; ++i) app.processEvents();
  driven(app, w, frames, "scene view alone");
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) d->show();
  sweepCase(app, w);
  return 0;
}
