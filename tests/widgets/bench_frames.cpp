// Frame-time benchmark of the scene view (prints figures, asserts nothing): a 1280x800 main
// window with every overlay on, the simulation running, ~300 frames. Reports the paint time
// inside paintGL and the whole repaint (paint + GL composition), median / p95 / worst.
// Run: xvfb-run -a -s "-screen 0 1280x800x24" widgets_bench_frames [scene.json] [frames]
#include <QApplication>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <algorithm>
#include <cstdio>

#include "widgets/main_window.h"

using namespace dal;

namespace {
void report(const char* what, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  const auto at = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))]; };
  std::printf("%-28s median %6.2f ms   p95 %6.2f ms   worst %6.2f ms   (%zu frames)\n", what, at(0.5), at(0.95),
              v.back(), v.size());
}

// Drives `frames` frames: one 60 Hz frame of simulated time, update(), then the event loop
// until paintGL has run; the wall time of the whole iteration is the frame time.
void run(QApplication& app, MainWindow& w, int frames, const char* label) {
  SimRunner* r = w.runner();
  r->reset();
  const int steps_per_frame = std::max(1, static_cast<int>(std::lround(1.0 / 60 / r->sim()->scene().dt)));
  for (int i = 0; i < 20; ++i) app.processEvents();
  w.nullSpace()->refresh();
  w.view()->clearFrameTimes();
  std::vector<double> sim, total;
  QElapsedTimer t;
  for (int f = 0; f < frames; ++f) {
    t.start();
    for (int k = 0; k < steps_per_frame; ++k) r->sim()->step();
    sim.push_back(t.nsecsElapsed() * 1e-6);
    emit r->stepped();
    const size_t before = w.view()->frameTimes().size();
    w.view()->update();
    while (w.view()->frameTimes().size() == before) app.processEvents(QEventLoop::AllEvents, 5);
    total.push_back(t.nsecsElapsed() * 1e-6);
  }
  std::printf("%s: view %dx%d in a %dx%d window, all overlays on, %s\n", label, w.view()->width(), w.view()->height(),
              w.width(), w.height(), qPrintable(QString::fromStdString(r->sim()->scene().name)));
  report("  paintGL (QPainter)", w.view()->frameTimes());
  report("  simulation (1/60 s)", sim);
  report("  frame (sim+paint+compose)", total);
}
}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsSet("DAL_BENCH_SWAP0")) {
    QSurfaceFormat f;
    f.setSwapInterval(0);
    QSurfaceFormat::setDefaultFormat(f);
  }
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("DualArmLabBench");
  const QString scene = argc > 1 ? argv[1] : MainWindow::scenesDir() + "/sandbox.json";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 300;
  MainWindow w;
  w.resize(1280, 800);
  w.show();
  if (!w.openFile(scene)) return 1;
  Overlays all;  // every overlay on (the defaults), ghosts included
  w.view()->setOverlays(all);
  run(app, w, frames, "main window with docks");
  // Plots refresh cost (every 100 ms in the GUI).
  std::vector<double> plots;
  for (int i = 0; i < 30; ++i) {
    w.plots()->refresh();
    plots.push_back(w.plots()->lastRefreshMs());
  }
  report("  plots refresh (2 charts)", plots);
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) d->hide();
  for (int i = 0; i < 20; ++i) app.processEvents();
  run(app, w, frames, "scene view alone");
  return 0;
}
