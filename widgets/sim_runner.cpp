#include "widgets/sim_runner.h"

#include <algorithm>
#include <cmath>

#include "core/io/scene_io.h"
#include "widgets/quantities.h"

namespace dal {

SimRunner::SimRunner(Document* doc, QObject* parent) : QObject(parent), doc_(doc) {
  connect(doc_, &Document::changed, this, &SimRunner::onDocChanged);
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(10);
  connect(&timer_, &QTimer::timeout, this, &SimRunner::tick);
  timer_.start();
  connect(this, &SimRunner::stepped, this, [this] { panels_stale_ = plots_stale_ = true; });
  // Two ticks half a period apart, so the panels' and the plots' repaints land in different
  // frames: each adds its own cost only (the scene views are GL windows of their own).
  panel_timer_.setInterval(kPanelIntervalMs / 2);
  connect(&panel_timer_, &QTimer::timeout, this, [this] {
    plots_phase_ = !plots_phase_;
    bool& stale = plots_phase_ ? plots_stale_ : panels_stale_;
    if (!stale) return;
    stale = false;
    if (plots_phase_)
      emit plotsDue();
    else
      emit panelsDue();
  });
  panel_timer_.start();
  clock_.start();
  rebuild();
}

SimRunner::~SimRunner() = default;

void SimRunner::rebuild() {
  error_.clear();
  scrub_ = -1;
  try {
    sim_ = std::make_unique<Simulation>(doc_->scene());
    // The whole run to its duration, so a long scene (110 s at 2 ms) can be read to its end.
    const Scene& s = doc_->scene();
    const double steps = s.dt > 0 ? std::ceil(s.duration / s.dt) + 2 : 0;
    record_limit_ = std::max<size_t>(kRecordLimit, steps < 5e6 ? static_cast<size_t>(steps) : 0);
    sim_->setRecordLimit(record_limit_);
  } catch (const std::exception& e) {
    sim_.reset();
    error_ = QString::fromStdString(e.what());
    emit editRefused(error_);
  }
  if (cmp_ && sim_) rebuildB();
  acc_ = 0;
  sns_log_.clear();
  sns_log_b_.clear();
  recorded_t_ = -1;
  setFinished(false);
  emit sceneRebuilt();
  emit stepped();
}

bool SimRunner::rebuildB() {
  try {
    simB_ = std::make_unique<Simulation>(variantOf(doc_->scene(), *cmp_, doc_->scene().name));
    simB_->setRecordLimit(record_limit_);
  } catch (const std::exception& e) {
    simB_.reset();
    cmp_.reset();
    emit editRefused(tr("Compare: %1").arg(QString::fromStdString(e.what())));
    emit comparisonChanged();
    return false;
  }
  emit comparisonChanged();
  return true;
}

bool SimRunner::setComparison(const Comparison& c) {
  if (!sim_) return false;
  const std::optional<Comparison> before = cmp_;
  cmp_ = c;
  setPlaying(false);
  // Both runs from t = 0 on the same clock.
  rebuild();
  if (!simB_) {
    cmp_ = before;  // refused: keep what was compared before, if anything
    if (cmp_) rebuild();
    return false;
  }
  return true;
}

void SimRunner::stopComparing() {
  if (!cmp_) return;
  cmp_.reset();
  simB_.reset();
  sns_log_b_.clear();
  emit comparisonChanged();
  emit stepped();
}

QString SimRunner::labelB() const {
  if (!cmp_) return {};
  const QString over = QString::fromStdString(overridesLabel(cmp_->set));
  const QString label = QString::fromStdString(cmp_->label);
  if (label.isEmpty() || label == over) return tr("B: %1").arg(over);
  return tr("B: %1 (%2)").arg(label, over);
}

const Sample* SimRunner::sampleB(int i) const {
  if (!sim_ || !simB_ || i < 0 || i >= static_cast<int>(sim_->samples().size())) return nullptr;
  const int k = sampleNear(simB_->samples(), sim_->samples()[i].t);
  return k >= 0 ? &simB_->samples()[k] : nullptr;
}


void SimRunner::onDocChanged(Document::Changes what) {
  // Arms (bases, q0) define the initial grasp: restart. Everything else is a live edit.
  if (!sim_ || (what & Document::Arms) || what == Document::Everything) {
    // Another scene (opened, imported, recovered): its comparison is not this one's.
    if (what == Document::Everything && cmp_) {
      cmp_.reset();
      simB_.reset();
      emit comparisonChanged();
    }
    rebuild();
    return;
  }
  recorded_t_ = -1;  // a re-evaluation reads the scene as it is now
  try {
    sim_->setScene(doc_->scene());
    error_.clear();
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    emit editRefused(error_);
  }
  if (simB_) {
    // The same edit, with the comparison's overrides on top (B keeps its own state).
    try {
      simB_->setScene(variantOf(doc_->scene(), *cmp_, doc_->scene().name));
    } catch (const std::exception& e) {
      emit editRefused(tr("Compare, run B: %1").arg(QString::fromStdString(e.what())));
    }
  }
  emit stepped();
}

void SimRunner::setFinished(bool on) {
  if (on == finished_) return;
  finished_ = on;
  emit finishedChanged(on);
}

int SimRunner::stepsToEnd() const {
  if (!sim_) return 0;
  // As many steps as the headless run takes (Simulation::run), counted, not summed from dt.
  const Scene& s = sim_->scene();
  const long total = std::lround(s.duration / s.dt);
  return static_cast<int>(std::max(0L, total - static_cast<long>(sim_->steps())));
}

void SimRunner::setPlaying(bool on) {
  if (on == playing_) return;
  // Play on a finished run (or one stepped to its end) starts it again, unless it runs on.
  if (on && sim_ && end_mode_ != EndMode::Continue && (finished_ || stepsToEnd() == 0)) rebuild();
  playing_ = on;
  if (on) {
    setScrubIndex(-1);
    last_ns_ = clock_.nsecsElapsed();
    acc_ = 0;
  }
  emit playingChanged(on);
}

void SimRunner::tick() {
  // Nanoseconds on one running clock: QElapsedTimer::restart() returns whole milliseconds,
  // and dropping the fraction on every 10 ms tick ran the simulation 5 % slower than the wall.
  const qint64 now = clock_.nsecsElapsed();
  const double wall = (now - last_ns_) * 1e-9;
  last_ns_ = now;
  if (!playing_ || !sim_) return;
  const double dt = sim_->scene().dt;
  acc_ += std::min(wall, 0.1) * speed_;
  int n = static_cast<int>(std::floor(acc_ / dt));
  if (n <= 0) return;
  if (n > max_steps_) {
    n = max_steps_;
    acc_ = 0;  // drop the backlog: slow motion instead of a spiral of death
  } else {
    acc_ -= n * dt;
  }
  bool end = false;
  if (end_mode_ != EndMode::Continue && n >= stepsToEnd()) {
    n = stepsToEnd();
    end = true;
  }
  advance(n);
  if (end && end_mode_ == EndMode::Loop) {
    rebuild();  // emits stepped; playing goes on from t = 0
    return;
  }
  if (end) {
    finishRuns();
    playing_ = false;
    acc_ = 0;
    emit stepped();
    setFinished(true);
    emit playingChanged(false);
    return;
  }
  emit stepped();
}

void SimRunner::finishRuns() {
  sim_->finish();  // the state reached at T is the run's last sample, as headless
  logSns(*sim_, sns_log_);
  if (simB_) {
    simB_->finish();
    logSns(*simB_, sns_log_b_);
  }
}

void SimRunner::runToEnd() {
  if (!sim_) return;
  setPlaying(false);
  rebuild();
  if (!sim_) return;
  advance(stepsToEnd());
  finishRuns();
  emit stepped();
  setFinished(true);
}

void SimRunner::showTime(double t) {
  if (!sim_ || !std::isfinite(t)) return;
  setPlaying(false);
  const double dt = sim_->scene().dt;
  auto reached = [&] { return !sim_->samples().empty() && sim_->samples().back().t >= t - 0.5 * dt; };
  if (!reached()) {
    // On from the state the run is in (edits made while it ran are kept), counted in steps
    // as the headless run counts them.
    const int want = static_cast<int>(std::ceil((t - sim_->t()) / dt - 1e-9)) + 1;
    advance(std::clamp(want, 0, stepsToEnd()));
    if (!reached() && stepsToEnd() == 0 && !finished_) {
      finishRuns();
      emit stepped();
      setFinished(true);
    } else {
      emit stepped();
    }
  }
  const auto& S = sim_->samples();
  if (S.empty()) return;
  const auto it = std::lower_bound(S.begin(), S.end(), t, [](const Sample& x, double v) { return x.t < v; });
  size_t i = static_cast<size_t>(it - S.begin());
  if (i == S.size() || (i > 0 && t - S[i - 1].t <= S[i].t - t)) --i;
  setScrubIndex(static_cast<int>(i));
}

void SimRunner::stepOnce() {
  if (!sim_) return;
  setPlaying(false);
  setScrubIndex(-1);
  setFinished(false);  // an explicit step goes on past the duration
  advance(1);
  emit stepped();
}

void SimRunner::settle(double seconds) {
  if (!sim_) return;
  setScrubIndex(-1);
  const int n = std::min(max_steps_, static_cast<int>(std::lround(seconds / sim_->scene().dt)));
  advance(n);
  emit stepped();
}

void SimRunner::advance(int n) {
  for (int k = 0; k < n; ++k) {
    sim_->step();
    logSns(*sim_, sns_log_);
    // Compare mode: B follows to A's time (the runs may have different dt).
    if (simB_)
      while (simB_->t() < sim_->t() - 1e-9 * sim_->scene().dt) {
        simB_->step();
        logSns(*simB_, sns_log_b_);
      }
  }
}

void SimRunner::logSns(const Simulation& sim, std::deque<SnsSteps>& log) {
  // The report is that of the sample recorded last; a step after finish() records none.
  const StepReport& r = sim.report();
  if (sim.samples().empty() || (!log.empty() && r.t <= log.back().t)) return;
  SnsSteps e;
  e.t = r.t;
  e.n = r.n > 0 ? r.n : static_cast<int>(r.dq.size());
  e.truncated = r.sns.truncated;
  e.levels = std::min(r.levels, kMaxLevels);
  e.k_a = r.k_a;
  e.context = sim.context();
  e.level_rows.resize(e.levels);
  for (int k = 0; k < e.levels; ++k) {
    const LevelReport& L = r.level[k];
    e.level_rows[k] = {L.priority, L.tasks, L.rows, L.rank, L.null_rank, L.s, L.task_error, L.dr};
  }
  const int c = r.sns.count;
  if (c > 0) {
    e.level.assign(r.sns.level.begin(), r.sns.level.begin() + c);
    e.joint.assign(r.sns.saturated_joint.begin(), r.sns.saturated_joint.begin() + c);
    e.s.assign(r.sns.s.begin(), r.sns.s.begin() + c);
    e.dq.resize(static_cast<size_t>(c) * e.n);
    for (int i = 0; i < c; ++i)
      for (int j = 0; j < e.n; ++j) e.dq[static_cast<size_t>(i) * e.n + j] = j < r.sns.dq[i].size() ? r.sns.dq[i](j) : 0.0;
  }
  log.push_back(std::move(e));
  // Past the duration (EndMode::Continue) the samples are trimmed from the front: so is this.
  while (log.size() > std::max<size_t>(sim.samples().size(), 1)) log.pop_front();
}

const SnsSteps* SimRunner::snsIn(const std::deque<SnsSteps>& log, double t) {
  const auto it = std::lower_bound(log.begin(), log.end(), t - 1e-9,
                                   [](const SnsSteps& e, double v) { return e.t < v; });
  return it != log.end() && std::abs(it->t - t) < 1e-9 ? &*it : nullptr;
}

const SnsSteps* SimRunner::snsAt(double t) const { return snsIn(sns_log_, t); }

const StepReport* SimRunner::reportAt(int i) {
  if (!sim_ || i < 0 || i >= static_cast<int>(sim_->samples().size())) return nullptr;
  const Sample& x = sim_->samples()[i];
  if (recorded_t_ >= 0 && std::abs(recorded_t_ - x.t) < 1e-12) return &recorded_;
  const SnsSteps* e = snsAt(x.t);
  if (!e) return nullptr;
  try {
    recorded_ = sim_->reevaluate(x, e->context);
  } catch (const std::exception&) {
    recorded_t_ = -1;
    return nullptr;
  }
  recorded_t_ = x.t;
  return &recorded_;
}
const SnsSteps* SimRunner::snsAtB(double t) const { return simB_ ? snsIn(sns_log_b_, t) : nullptr; }

void SimRunner::reset() { rebuild(); }

void SimRunner::setSpeed(double s) {
  s = std::clamp(s, 0.1, 10.0);
  if (s == speed_) return;
  speed_ = s;
  emit speedChanged(s);
}

// Speed steps 0.1, 0.2, 0.5, 1, 2, 5, 10.
void SimRunner::faster() {
  static const double k[] = {0.1, 0.2, 0.5, 1, 2, 5, 10};
  for (double v : k)
    if (v > speed_ + 1e-9) return setSpeed(v);
}
void SimRunner::slower() {
  static const double k[] = {10, 5, 2, 1, 0.5, 0.2, 0.1};
  for (double v : k)
    if (v < speed_ - 1e-9) return setSpeed(v);
}

void SimRunner::setScrubIndex(int i) {
  if (!sim_) return;
  const int n = static_cast<int>(sim_->samples().size());
  if (i >= n) i = -1;
  if (i == scrub_) return;
  scrub_ = i;
  if (i >= 0 && playing_) {
    playing_ = false;
    emit playingChanged(false);
  }
  emit scrubChanged(i);
}

void SimRunner::injectFault(const FaultSpec& f) {
  // The document keeps the fault (so a reset replays it at the same time); setScene then
  // hands the whole fault list to the simulation.
  Scene s = doc_->scene();
  FaultSpec g = f;
  if (sim_ && g.time < sim_->t()) g.time = sim_->t();
  s.faults.push_back(g);
  doc_->edit(s, Document::Faults, tr("Inject fault"));
}

void SimRunner::clearFaults() {
  Scene s = doc_->scene();
  if (s.faults.empty()) return;
  s.faults.clear();
  doc_->edit(s, Document::Faults, tr("Clear faults"));
}

void followRun(QWidget* panel, SimRunner* runner, bool* dirty, const std::function<void()>& refresh) {
  QObject::connect(runner, &SimRunner::stepped, panel, [dirty] { *dirty = true; });
  QObject::connect(runner, &SimRunner::panelsDue, panel, [panel, dirty, refresh] {
    if (*dirty && panel->isVisible()) refresh();
  });
  auto now = [panel, dirty, refresh] {
    *dirty = true;
    if (panel->isVisible()) refresh();
  };
  QObject::connect(runner, &SimRunner::scrubChanged, panel, now);
  QObject::connect(runner, &SimRunner::sceneRebuilt, panel, now);
}

}  // namespace dal
