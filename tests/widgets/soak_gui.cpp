// GUI input soak: a seeded random stream of real input events (QTest mouse and key events,
// wheel events sent to the GL surfaces) over every preset, 2D and 3D, for
// DAL_SOAK_SECONDS (default 60; the README's hour is 3600) with DAL_SOAK_SEED (default 1).
// Each preset gets seconds / presets, between 2 and 30 s, in turn until the time is up.
// Drags, clicks and double-clicks anywhere in the window, wheel turns, right-clicks (and a
// random entry of the menu that opens), the window's shortcuts, digits typed into whatever
// has focus, Tab, preset switches; modal dialogs and popups that open are answered (Escape /
// reject, or a random menu entry). After each burst it checks that
//  - the window answers: a zero-timer posted to the event loop runs within 5 s;
//  - nothing is NaN: q, the commanded dq and the document's targets are finite;
//  - the grasp holds: on every recorded step that was exact (no degraded flag) while the
//    relative task was alone at the top priority, the relative error grew by no more than
//    Euler's (2.27) own second-order error, c (|dq|_1 dt)^2 with c = the sum of the arms'
//    joint-to-tool distances plus the tools' distance (the curvature of the relative pose in
//    q is bounded by these lever arms), plus 1 um of round-off;
//  - memory stays flat: resident memory at the end is within 64 MB + 25 % of what it was
//    at the end of the first full cycle (after a warm-up pass over every preset when the
//    run is shorter than one cycle).
// Figures are printed (events, dialogs, steps checked, latency, RSS) and asserted only as
// above. Presets are copied to a temporary directory first, so a Ctrl+S saves the copy.
#include <QDialog>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QMenu>
#include <QRandomGenerator>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QWindow>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "widgets/main_window.h"
#include "widget_test_util.h"

using namespace dal;

namespace {

double envNumber(const char* name, double fallback) {
  bool ok = false;
  const double v = qEnvironmentVariable(name).toDouble(&ok);
  return ok ? v : fallback;
}

double residentMB() {
  QFile f("/proc/self/status");
  if (!f.open(QIODevice::ReadOnly)) return 0;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').value(0).toDouble() / 1024.0;
  return 0;
}

// True if the relative task is enabled and alone at the smallest priority number.
// The grasp bound below holds only for the exact relative Jacobian: with psi of (4.8)
// approximated by the identity, J_R misses S(P_R) R^T J_oA and the grasp drifts at first
// order by design (obstacle_wheelchair_identity_wrench shows that drift).
bool relativeOnTop(const Scene& s) {
  if (s.controller.wrench != Wrench::Exact) return false;
  int best = 1 << 30, rel = -1, at_best = 0;
  for (const TaskSpec& t : s.tasks)
    if (t.enabled) best = std::min(best, t.priority);
  for (const TaskSpec& t : s.tasks) {
    if (!t.enabled || t.priority != best) continue;
    ++at_best;
    if (t.type == TaskType::Relative) rel = t.priority;
  }
  return s.arms.size() == 2 && rel == best && at_best == 1;
}

bool sceneFinite(const Scene& s) {
  for (const TaskSpec& t : s.tasks) {
    for (const Vec3& p : t.path.points)
      if (!p.allFinite()) return false;
    if (!t.path.from.allFinite() || !t.path.to.allFinite() || !t.path.center.allFinite()) return false;
    if (!std::isfinite(t.gain)) return false;
  }
  for (const Obstacle& o : s.obstacles)
    if (!o.center.allFinite()) return false;
  return true;
}

// Lever arms of the relative pose's second derivative in q (see the header comment).
double eulerConstant(const Simulation& sim) {
  double c = 0;
  const int arms = static_cast<int>(sim.scene().arms.size());
  for (int a = 0; a < arms; ++a) {
    const ChainData& ch = sim.controller().chain(a);
    double r = 0;
    for (int i = 0; i < ch.n; ++i) r = std::max(r, (ch.ee.translation() - ch.frames[i].translation()).norm());
    c += r;
  }
  if (arms == 2)
    c += (sim.controller().chain(0).ee.translation() - sim.controller().chain(1).ee.translation()).norm();
  return c;
}

class Soak : public QObject {
 public:
  Soak(MainWindow& w, quint32 seed) : w_(w), rng_(seed) {
    // Answers whatever modal dialog or popup the input opened; a menu gets a random
    // entry half of the time.
    connect(&answer_, &QTimer::timeout, this, [this] {
      if (QWidget* p = QApplication::activePopupWidget()) {
        auto* m = qobject_cast<QMenu*>(p);
        QList<QAction*> acts;
        if (m)
          for (QAction* a : m->actions())
            if (a->isEnabled() && !a->isSeparator() && !a->menu() && !quits(a)) acts << a;
        ++popups;
        if (m && !acts.isEmpty() && rng_.bounded(2)) {
          QAction* a = acts[rng_.bounded(static_cast<int>(acts.size()))];
          m->close();
          // Later, from the event loop: a dialog the entry opens must find this timer free
          // (a timer does not fire again while its own handler runs).
          QTimer::singleShot(0, a, &QAction::trigger);
        } else {
          p->close();
        }
        return;
      }
      if (QWidget* d = QApplication::activeModalWidget()) {
        ++dialogs;
        if (auto* dlg = qobject_cast<QDialog*>(d))
          dlg->reject();
        else
          d->close();
      }
    });
    answer_.start(40);
  }

  int events = 0, dialogs = 0, popups = 0;

  // One burst of n random events.
  void burst(int n) {
    for (int i = 0; i < n; ++i) {
      oneEvent();
      ++events;
      QTest::qWait(rng_.bounded(12));
    }
  }

 private:
  static bool quits(const QAction* a) {
    const QString t = a->text().remove('&');
    return t.startsWith("Quit") || t.startsWith("Save");  // never leave, never write the presets' copies at random
  }

  QPoint randomIn(const QSize& s) {
    return QPoint(rng_.bounded(std::max(1, s.width())), rng_.bounded(std::max(1, s.height())));
  }

  GlHost* view() { return w_.is3D() ? static_cast<GlHost*>(w_.view3d()) : static_cast<GlHost*>(w_.view()); }

  // A point on the view: often the target (so drags move it, also far outside the
  // workspace), otherwise anywhere.
  QPoint viewPoint() {
    const Simulation* sim = w_.runner()->sim();
    if (!w_.is3D() && sim && rng_.bounded(3) == 0) return inView(w_.view()->toScreen(sim->report().p_Ad).toPoint());
    return randomIn(surfaceSize());
  }
  QSize surfaceSize() {
    QWindow* s = view()->surface();
    return s ? s->size() : view()->size();
  }
  // To the view's edge at most (QTest refuses points outside the window); zoomed out by
  // the wheel, the edge lies far outside the workspace.
  QPoint inView(const QPoint& p) {
    const QSize size = surfaceSize();
    return QPoint(std::clamp(p.x(), 0, size.width() - 1), std::clamp(p.y(), 0, size.height() - 1));
  }

  void drag() {
    QWindow* s = view()->surface();
    if (!s) return;
    const Qt::MouseButton b = rng_.bounded(5) == 0 ? Qt::MiddleButton : Qt::LeftButton;
    const Qt::KeyboardModifiers mod = rng_.bounded(6) == 0 ? Qt::ShiftModifier : Qt::NoModifier;
    QPoint p = viewPoint();
    QTest::mousePress(s, b, mod, p);
    const int moves = 2 + rng_.bounded(10);
    // Sometimes far off the view: a target thrown out of the workspace.
    const int reach = rng_.bounded(4) == 0 ? 3000 : 200;
    for (int k = 0; k < moves; ++k) {
      p = inView(p + QPoint(rng_.bounded(2 * reach + 1) - reach, rng_.bounded(2 * reach + 1) - reach) / moves);
      QTest::mouseMove(s, p);
      QTest::qWait(rng_.bounded(8));
    }
    QTest::mouseRelease(s, b, mod, p);
  }

  void wheel() {
    QWindow* s = view()->surface();
    if (!s) return;
    const QPointF p = viewPoint();
    const int delta = (rng_.bounded(2) ? 120 : -120) * (1 + rng_.bounded(3));
    QWheelEvent e(p, s->mapToGlobal(p), QPoint(), QPoint(0, delta), Qt::NoButton, Qt::NoModifier,
                  Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(s, &e);
  }

  // A click (or double-click, or right-click) on whatever widget lies at a random point of
  // the window: dock controls, tabs, the toolbar, the menu bar, the views.
  void clickAnywhere() {
    const QPoint p = randomIn(w_.size());
    QWidget* c = w_.childAt(p);
    if (!c) return;
    const QPoint local = c->mapFrom(&w_, p);
    const int kind = rng_.bounded(10);
    if (auto* host = qobject_cast<GlHost*>(c); host && host->surface() && QRect(QPoint(), host->surface()->size()).contains(local)) {
      if (kind == 0)
        QTest::mouseClick(host->surface(), Qt::RightButton, {}, local);
      else
        QTest::mouseClick(host->surface(), Qt::LeftButton, {}, local);
      return;
    }
    if (kind == 0)
      QTest::mouseClick(c, Qt::RightButton, {}, local);
    else if (kind == 1)
      QTest::mouseDClick(c, Qt::LeftButton, {}, local);
    else
      QTest::mouseClick(c, Qt::LeftButton, {}, local);
  }

  void shortcut() {
    static const QKeyCombination keys[] = {
        Qt::Key_Space, Qt::Key_S, Qt::Key_Right, Qt::Key_R, Qt::Key_BracketLeft, Qt::Key_BracketRight,
        Qt::Key_F, Qt::Key_Delete, Qt::CTRL | Qt::Key_Z, Qt::CTRL | Qt::SHIFT | Qt::Key_Z,
        Qt::CTRL | Qt::Key_3, Qt::CTRL | Qt::Key_Plus, Qt::CTRL | Qt::Key_Minus, Qt::CTRL | Qt::Key_0,
        Qt::CTRL | Qt::Key_O, Qt::CTRL | Qt::SHIFT | Qt::Key_S, Qt::CTRL | Qt::Key_E,
        Qt::CTRL | Qt::SHIFT | Qt::Key_P, Qt::ALT | Qt::Key_F, Qt::ALT | Qt::Key_V, Qt::Key_Escape};
    const QKeyCombination k = keys[rng_.bounded(static_cast<int>(std::size(keys)))];
    QWidget* target = QApplication::focusWidget() ? QApplication::focusWidget() : &w_;
    QTest::keyClick(target, k.key(), k.keyboardModifiers());
  }

  void typeDigits() {
    QWidget* f = QApplication::focusWidget();
    if (!f) return;
    static const char* texts[] = {"0", "1", "5", "-2", "0.5", "12", "999", "1e9", "-0", "3.14", "\b\b", ""};
    QTest::keyClicks(f, texts[rng_.bounded(static_cast<int>(std::size(texts)))]);
    QTest::keyClick(f, rng_.bounded(2) ? Qt::Key_Return : Qt::Key_Tab);
  }

  void oneEvent() {
    switch (rng_.bounded(20)) {
      case 0: case 1: case 2: case 3: case 4: drag(); break;
      case 5: case 6: wheel(); break;
      case 7: case 8: case 9: case 10: case 11: clickAnywhere(); break;
      case 12: case 13: case 14: case 15: shortcut(); break;
      case 16: case 17: typeDigits(); break;
      case 18: QTest::keyClick(&w_, Qt::Key_Tab); break;
      default: w_.runner()->setPlaying(true); break;  // keep the simulation mostly running
    }
  }

  MainWindow& w_;
  QRandomGenerator rng_;
  QTimer answer_;
};

}  // namespace

class SoakGui : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabSoak"); }

  void soak() {
    const double seconds = envNumber("DAL_SOAK_SECONDS", 60);
    const quint32 seed = static_cast<quint32>(envNumber("DAL_SOAK_SEED", 1));
    const int burst_events = std::max(1, static_cast<int>(envNumber("DAL_SOAK_BURST", 30)));
    QTemporaryDir tmp;
    QVERIFY(tmp.isValid());
    QStringList presets;
    for (const QString& f : MainWindow::presetFiles()) {
      const QString copy = tmp.filePath(QFileInfo(f).fileName());
      QVERIFY(QFile::copy(f, copy));
      presets << copy;
    }
    QVERIFY(!presets.isEmpty());

    MainWindow w;
    QVERIFY(dal::test::openWindow(w, presets[0]));
    // Warm-up: every preset once, so that the memory baseline holds each one's caches.
    for (const QString& p : presets) {
      QVERIFY(w.openFile(p));
      for (int i = 0; i < 20; ++i) w.runner()->stepOnce();
      QTest::qWait(30);
    }
    const double rss0 = residentMB();
    double rss_cycle1 = 0;
    double rss_max = rss0;
    Soak soak(w, seed);
    QElapsedTimer clock;
    clock.start();
    // 2 to 30 s a preset: a minute visits each once, an hour cycles through all about 5 times
    // (so memory is compared cycle to cycle).
    const double per_preset = std::clamp(seconds / presets.size(), 2.0, 30.0);
    long long bursts = 0, checked_steps = 0, exact_steps = 0, grasp_lost_samples = 0;
    double max_latency_ms = 0, max_e_exact = 0, max_ratio = 0;
    int cycle = 0;
    std::printf("soak: %.0f s, seed %u, %d presets, %d events a burst, RSS after warm-up %.1f MB\n", seconds, seed,
                static_cast<int>(presets.size()), burst_events, rss0);
    std::fflush(stdout);
    for (int i = 0; clock.elapsed() < seconds * 1000; ++i) {
      const QString& preset = presets[i % presets.size()];
      if (i % presets.size() == 0 && i > 0) {
        ++cycle;
        if (cycle == 1) rss_cycle1 = residentMB();
        std::printf("soak: cycle %d at %.0f s: RSS %.1f MB, %d events, %lld exact steps checked\n", cycle,
                    clock.elapsed() / 1000.0, residentMB(), soak.events, exact_steps);
        std::fflush(stdout);
      }
      // Unsaved edits from the last preset are dropped on purpose (openFile does not ask).
      w.openFile(preset);
      QElapsedTimer on_preset;
      on_preset.start();
      const Simulation* last_sim = nullptr;
      double last_t = -1;
      while (on_preset.elapsed() < per_preset * 1000 && clock.elapsed() < seconds * 1000) {
        // The relative task must be on top for the whole burst for its steps to count.
        bool rel_top = relativeOnTop(w.document()->scene());
        QMetaObject::Connection c = connect(w.document(), &Document::changed, this, [&] {
          rel_top = rel_top && relativeOnTop(w.document()->scene());
        });
        soak.burst(burst_events);
        disconnect(c);
        ++bursts;
        // The window answers.
        bool answered = false;
        QElapsedTimer lat;
        lat.start();
        QTimer::singleShot(0, this, [&answered] { answered = true; });
        while (!answered && lat.elapsed() < 5000) QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
        max_latency_ms = std::max(max_latency_ms, lat.nsecsElapsed() / 1e6);
        QVERIFY2(answered, qPrintable(QString("no answer within 5 s after burst %1 on %2").arg(bursts).arg(preset)));
        QVERIFY2(w.isVisible(), qPrintable(preset));
        // Nothing is NaN.
        QVERIFY2(sceneFinite(w.document()->scene()), qPrintable(preset));
        const Simulation* sim = w.runner()->sim();
        if (!sim) continue;  // an edit made the scene invalid: refused with a message, nothing to run
        QVERIFY2(sim->q().allFinite(), qPrintable(preset));
        QVERIFY2(sim->report().dq.allFinite(), qPrintable(preset));
        // The grasp: consecutive recorded steps since the last check.
        if (sim != last_sim || sim->t() < last_t) last_t = -1;
        last_sim = sim;
        const auto& smp = sim->samples();
        size_t k0 = smp.size();
        while (k0 > 0 && smp[k0 - 1].t > last_t) --k0;
        // Never silently: a sample past the grasp tolerance says so (kGraspLost, "grasp-lost").
        for (size_t k = k0; k < smp.size(); ++k)
          if (smp[k].rel_pos_error > kGraspPosTolerance) {
            ++grasp_lost_samples;
            QVERIFY2(smp[k].degraded & kGraspLost,
                     qPrintable(QString("%1 t=%2: e_R %3 m without the grasp-lost flag")
                                    .arg(QFileInfo(preset).fileName()).arg(smp[k].t).arg(smp[k].rel_pos_error)));
          }
        if (rel_top && relativeOnTop(sim->scene())) {
          const double c = eulerConstant(*sim);
          const double dt = sim->scene().dt;
          for (size_t k = std::max<size_t>(k0, 1); k < smp.size(); ++k) {
            const Sample& a = smp[k - 1];
            const Sample& b = smp[k];
            ++checked_steps;
            if (a.degraded != 0 || std::abs(b.t - a.t - dt) > 1e-9) continue;
            ++exact_steps;
            const double h = a.dq.lpNorm<1>() * dt;
            const double grow = b.rel_pos_error - a.rel_pos_error;
            max_e_exact = std::max(max_e_exact, b.rel_pos_error);
            if (h > 1e-4) max_ratio = std::max(max_ratio, grow / (h * h));
            QVERIFY2(grow <= c * h * h + 1e-6,
                     qPrintable(QString("%1 t=%2: e_R %3 -> %4 m on an exact step, |dq|_1 dt = %5 rad, bound %6 m")
                                    .arg(QFileInfo(preset).fileName()).arg(a.t).arg(a.rel_pos_error)
                                    .arg(b.rel_pos_error).arg(h).arg(c * h * h + 1e-6)));
          }
        }
        if (!smp.empty()) last_t = smp.back().t;
        rss_max = std::max(rss_max, residentMB());
      }
    }
    const double rss1 = residentMB();
    std::printf("soak: %.0f s, %lld bursts, %d events, %d dialogs and %d popups answered, %d full cycles\n",
                clock.elapsed() / 1000.0, bursts, soak.events, soak.dialogs, soak.popups, cycle);
    std::printf("soak: grasp: %lld step pairs with the relative task on top, %lld exact; max e_R on them "
                "%.3g m; max growth / (|dq|_1 dt)^2 %.3g m; %lld samples flagged grasp-lost\n",
                checked_steps, exact_steps, max_e_exact, max_ratio, grasp_lost_samples);
    std::printf("soak: longest answer %.1f ms; RSS %.1f MB after warm-up, %.1f MB max, %.1f MB at the end\n",
                max_latency_ms, rss0, rss_max, rss1);
    // Each preset's recorded run (SimRunner::kRecordLimit samples) and caches reach their
    // high-water mark during the first full cycle; after it, memory must stay flat.
    const double base = cycle >= 1 ? rss_cycle1 : rss0;
    std::printf("soak: memory baseline %.1f MB (%s)\n", base, cycle >= 1 ? "end of the first cycle" : "after warm-up");
    QVERIFY2(rss1 <= base * 1.25 + 64,
             qPrintable(QString("memory grew from %1 MB to %2 MB").arg(base).arg(rss1)));
  }
};

int main(int argc, char** argv) {
  // QTest stops a test function after 5 minutes; the soak runs as long as it is told.
  const double seconds = envNumber("DAL_SOAK_SECONDS", 60);
  if (!qEnvironmentVariableIsSet("QTEST_FUNCTION_TIMEOUT"))
    qputenv("QTEST_FUNCTION_TIMEOUT", QByteArray::number(static_cast<qint64>((seconds + 600) * 1000)));
  QApplication app(argc, argv);
  SoakGui t;
  return QTest::qExec(&t, argc, argv);
}
#include "soak_gui.moc"
