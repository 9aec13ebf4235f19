// GUI start: application setup, the main window, and the --screenshot mode for the README.
#ifdef DAL_WITH_GUI
#include "app/gui.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QTimer>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/window_options.h"
#include "core/io/scene_io.h"
#include "widgets/main_window.h"
#include "widgets/picture_dialog.h"

namespace dal {

namespace {

/// --clip and --picture (but of the window) draw hidden views only: without a display they
/// run on the offscreen platform, which needs no GL (issue 24: README pictures on a server).
bool drawsHiddenOnly(int argc, char** argv) {
  bool hidden = false, window = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    hidden |= a == "--clip" || a == "--picture";
    window |= a == "--picture-target" && i + 1 < argc && std::string(argv[i + 1]) == "window";
  }
  return hidden && !window;
}

/// Opens `scene`, runs it to `t_end` (its duration when < 0) and writes the clip or the
/// picture; the exit code. Errors go to stderr naming the file.
int exportFromCommandLine(MainWindow& w, const QCommandLineParser& cl, const QString& scene) {
  auto fail = [](const QString& why) {
    std::fprintf(stderr, "%s\n", why.toLocal8Bit().constData());
    return 1;
  };
  const QString file = scene.isEmpty() ? MainWindow::defaultScene() : scene;
  try {
    w.document()->load(file);
  } catch (const std::exception& e) {
    return fail(QString::fromStdString(e.what()));
  }
  Simulation* sim = w.runner()->sim();
  if (!sim) return fail(QStringLiteral("%1: the scene cannot run: %2").arg(file, w.runner()->lastError()));
  const QStringList sz = cl.value("size").split('x');
  const QSize size(sz.value(0).toInt(), sz.value(1).toInt());
  bool ok = false;
  const double scale = cl.value("scale").toDouble(&ok);
  if (!ok || !std::isfinite(scale)) return fail(QStringLiteral("--scale %1: not a number").arg(cl.value("scale")));
  const bool fit = cl.isSet("fit") || !w.isVisible();
  if (cl.isSet("clip")) {
    ClipSpec c;
    c.size = size, c.scale = scale, c.fit = fit;
    c.fps = cl.value("fps").toDouble(&ok);
    if (!ok) return fail(QStringLiteral("--fps %1: not a number").arg(cl.value("fps")));
    if (cl.isSet("clip-range")) {
      const QStringList r = cl.value("clip-range").split(':');
      bool a = false, b = false;
      if (r.size() == 2) c.t0 = r[0].toDouble(&a), c.t1 = r[1].toDouble(&b);
      if (!a || !b || !(c.t1 > c.t0) || c.t0 < 0)
        return fail(QStringLiteral("--clip-range %1: expected A:B seconds with 0 <= A < B").arg(cl.value("clip-range")));
    }
    sim->run(c.t1 > 0 ? std::max(c.t1, 0.0) : -1);
    QElapsedTimer clock;
    clock.start();
    QString why;
    ClipJob* job = startClip(&w, c, cl.value("clip"), &why, true);
    if (!job) return fail(why);
    int code = 1;
    QObject::connect(job, &ClipJob::finished, qApp, [&code, &clock](bool done, const QString& message) {
      std::fprintf(done ? stdout : stderr, "%s (%.1f s)\n", message.toLocal8Bit().constData(), clock.nsecsElapsed() * 1e-9);
      code = done ? 0 : 1;
      QApplication::exit(code);
    });
    QApplication::exec();
    return code;
  }
  sim->run();
  PictureSpec p;
  p.size = size, p.scale = scale, p.fit = fit;
  const QString what = cl.value("picture-target");
  const QStringList names{"scene", "plot1", "plot2", "plots", "window"};
  if (!names.contains(what)) return fail(QStringLiteral("--picture-target %1: expected one of %2").arg(what, names.join(", ")));
  p.target = static_cast<PictureTarget>(names.indexOf(what));
  const QString why = savePicture(w, p, cl.value("picture"));
  if (!why.isEmpty()) return fail(why);
  std::printf("wrote %s\n", cl.value("picture").toLocal8Bit().constData());
  return 0;
}

}  // namespace

int runGui(int argc, char** argv) {
  reuseLargeAllocations();  // window-sized images (dock repaints, grabs; see scene_view.h)
  QApplication::setHighDpiScaleFactorRoundingPolicy(Qt::HighDpiScaleFactorRoundingPolicy::PassThrough);
  // No multisampling in the default format: the scene views ask for their own samples
  // (viewSamples()), none on software GL.
  if (drawsHiddenOnly(argc, argv) && qgetenv("DISPLAY").isEmpty() && qgetenv("WAYLAND_DISPLAY").isEmpty() &&
      qgetenv("QT_QPA_PLATFORM").isEmpty())
    qputenv("QT_QPA_PLATFORM", "offscreen");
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
  const QString scene = cl.positionalArguments().value(0);
  if (cl.isSet("clip") || cl.isSet("picture")) {
    // The views are drawn hidden at --size; only the window picture needs the window shown.
    if (cl.value("picture-target") == "window" && !cl.isSet("clip")) w.show();
    return exportFromCommandLine(w, cl, scene);
  }
  const QStringList sz = cl.value(size).split('x');
  if (sz.size() == 2) w.resize(sz[0].toInt(), sz[1].toInt());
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
