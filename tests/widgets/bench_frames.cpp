// Frame-time benchmark of the scene view (prints figures, asserts nothing): a 1280x800 main
// window with every overlay on, the simulation running, ~300 frames. Reports the paint time
// inside paintGL and the whole repaint (paint + GL composition), median / p95 / worst.
// Run: xvfb-run -a -s "-screen 0 1280x800x24" widgets_bench_frames [scene.json] [frames]
#include <QApplication>
#include <QElapsedTimer>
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
}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("DualArmLabBench");
  const QString scene = argc > 1 ? argv[1] : MainWindow::scenesDir() + "/sandbox.json";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 300;
  MainWindow w;
  w.resize(1280, 800);
  w.show();
  if (!w.openFile(scene)) return 1;
  for (int i = 0; i < 20; ++i) app.processEvents();
  w.view()->clearFrameTimes();
  std::vector<double> repaint, sim, total;
  QElapsedTimer t;
  SimRunner* r = w.runner();
  const int steps_per_frame = std::max(1, static_cast<int>(std::lround(1.0 / 60 / r->sim()->scene().dt)));
  w.nullSpace()->refresh();
  for (int f = 0; f < frames; ++f) {
    t.start();
    for (int k = 0; k < steps_per_frame; ++k) r->sim()->step();  // one 60 Hz frame of simulated time
    const double s = t.nsecsElapsed() * 1e-6;
    emit r->stepped();
    t.start();
    w.view()->repaint();
    const double p = t.nsecsElapsed() * 1e-6;
    app.processEvents();
    sim.push_back(s);
    repaint.push_back(p);
    total.push_back(s + p);
  }
  std::printf("scene %s, view %dx%d, window %dx%d, all overlays on\n", qPrintable(scene), w.view()->width(),
              w.view()->height(), w.width(), w.height());
  report("paintGL (QPainter)", w.view()->frameTimes());
  report("repaint (paint + GL blit)", repaint);
  report("simulation, 1/60 s", sim);
  report("frame total", total);
  // Plots refresh cost (every 100 ms in the GUI).
  std::vector<double> plots;
  for (int i = 0; i < 30; ++i) {
    w.plots()->refresh();
    plots.push_back(w.plots()->lastRefreshMs());
  }
  report("plots refresh (2 charts)", plots);
  return 0;
}
