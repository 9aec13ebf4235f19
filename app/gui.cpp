// GUI start: application setup, the main window, and the --screenshot mode for the README.
#ifdef DAL_WITH_GUI
#include "app/gui.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

#include "app/window_options.h"
#include "widgets/main_window.h"

namespace dal {

int runGui(int argc, char** argv) {
  reuseLargeAllocations();  // window-sized images (dock repaints, grabs; see scene_view.h)
  QApplication::setHighDpiScaleFactorRoundingPolicy(Qt::HighDpiScaleFactorRoundingPolicy::PassThrough);
  // No multisampling in the default format: the scene views ask for their own samples
  // (viewSamples()), none on software GL.
  QApplication app(argc, argv);
  QApplication::setApplicationName("DualArmLab");
  QApplication::setOrganizationName("DualArmLab");
  QApplication::setApplicationVersion(DAL_VERSION);
  QGuiApplication::setDesktopFileName(DAL_APP_ID);  // Wayland matches the window to its menu entry (icon, name)

  QCommandLineParser cl;
  // --help and --version are answered in main.cpp, before this QApplication exists.
  cl.addPositionalArgument("scene", "Scene file to open (default: scenes/sandbox.json)");
  for (const WindowOption& o : kWindowOptions)
    cl.addOption(o.value ? QCommandLineOption(o.name, o.help, o.value, o.fallback ? o.fallback : QString())
                         : QCommandLineOption(o.name, o.help));
  cl.process(app);
  const QString shot = "screenshot", frames = "frames", size = "size", play = "play", present = "presentation",
                compare = "comparison", split = "split";

  MainWindow w;
  const QStringList sz = cl.value(size).split('x');
  if (sz.size() == 2) w.resize(sz[0].toInt(), sz[1].toInt());
  const QString scene = cl.positionalArguments().value(0);
  w.show();
  if (cl.isSet(shot))
    w.openFile(scene.isEmpty() ? MainWindow::defaultScene() : scene);
  else
    w.start(scene);  // opens the scene, then offers back what a crash left unsaved
  if (cl.isSet(present)) w.setPresentation(true);
  if (cl.isSet(compare)) {
    const QString key = cl.value(compare);
    const auto& cs = w.document()->scene().comparisons;
    bool num = false;
    const int n = key.toInt(&num);
    int found = -1;
    for (int i = 0; i < static_cast<int>(cs.size()); ++i)
      if ((num && n == i + 1) || QString::fromStdString(cs[i].label) == key) found = i;
    if (found < 0) {
      std::fprintf(stderr, "--comparison %s: the scene has no such comparison (%d suggested)\n",
                   key.toLocal8Bit().constData(), static_cast<int>(cs.size()));
      return 2;
    }
    w.compareWith(cs[found]);
    if (cl.isSet(split)) w.setCompareSplit(true);
  }

  if (cl.isSet(shot)) {
    const QString file = cl.value(shot);
    const int n = std::max(1, cl.value(frames).toInt());
    w.runner()->setPlaying(true);
    int count = 0;
    // Count frames; grab and quit from the event loop, never from inside paintGL.
    QObject::connect(&w, &MainWindow::frameDrawn, &w, [&, file, n](double) {
      if (++count != n) return;
      QTimer::singleShot(0, &w, [&w, file] {
        w.plots()->refresh();
        const QImage img = w.grabWindowImage();
        const bool ok = img.save(file);
        std::fprintf(ok ? stdout : stderr, ok ? "wrote %s\n" : "could not write %s\n", file.toLocal8Bit().constData());
        QTimer::singleShot(0, qApp, [ok] { QApplication::exit(ok ? 0 : 1); });
      });
    });
    // Keep frames coming while the simulation runs.
    auto* pump = new QTimer(&w);
    QObject::connect(pump, &QTimer::timeout, &w, [&w] {
      w.view()->update();
      w.view3d()->update();
      if (w.viewB()) w.viewB()->update();
    });
    pump->start(16);
  } else if (cl.isSet(play)) {
    w.runner()->setPlaying(true);
  }
  return app.exec();
}

}  // namespace dal
#endif
