#pragma once
// Runs the document's scene in a Simulation at its fixed dt, independent of the frame rate:
// each tick accumulates wall time x speed and performs that many steps (capped per tick so
// a slow machine degrades to slow motion, not to a frozen window). Live document edits
// reach the simulation through Simulation::setScene; edits to the arms restart it.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <QWidget>
#include <algorithm>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/sim/simulation.h"
#include "widgets/document.h"

namespace dal {

/// One level's row of the null-space table at a recorded step (from its LevelReport).
struct LevelRow {
  int priority = 0;
  unsigned tasks = 0;  ///< LevelReport::tasks bits
  int rows = 0, rank = 0, null_rank = 0;
  double s = 1, task_error = 0;
  int dr = 0;  ///< LevelReport::dr: the thesis's coupled degree of redundancy left (5.3, 5.8)
};

/// The SNS iterations and the levels of one step (StepReport::sns, ::level), kept compactly
/// beside its recorded Sample (which does not keep them), so the panels can follow the
/// timeline: only the entries the step had, so a step without saturation costs a time stamp
/// and its level rows. Entry i: the level being saturated, the whole command after solution
/// i (n values), the joint saturated next (-1: none) and the level's s.
struct SnsSteps {
  double t = 0;
  int n = 0;
  bool truncated = false;       ///< the solver took more iterations than SnsTrace keeps
  int levels = 0;
  std::vector<LevelRow> level_rows;  ///< one per level (levels of them)
  double k_a = 0;                    ///< the obstacle gain at this step (5.6)
  std::vector<int> level, joint;
  std::vector<double> s, dq;    ///< dq row i = entries [i n, (i + 1) n)
  /// What the step read besides its sample: with it the step can be evaluated again
  /// (Simulation::reevaluate), for the Equations dock while scrubbing.
  StepContext context;
  int count() const { return static_cast<int>(level.size()); }
  double dqAt(int i, int j) const { return dq[static_cast<size_t>(i) * n + j]; }
};

class SimRunner : public QObject {
  Q_OBJECT
 public:
  explicit SimRunner(Document* doc, QObject* parent = nullptr);
  ~SimRunner() override;

  /// Null only when the document's scene is invalid.
  Simulation* sim() { return sim_.get(); }
  const Simulation* sim() const { return sim_.get(); }
  bool playing() const { return playing_; }
  /// What playing does at the scene's duration: stop there (the run is "finished" and Play
  /// starts it again from t = 0), loop back to t = 0, or run on past it.
  enum class EndMode { Stop, Loop, Continue };
  EndMode endMode() const { return end_mode_; }
  void setEndMode(EndMode m) { end_mode_ = m; }
  /// Played to sim.duration and stopped there (cleared by reset, a new scene or a step).
  bool finished() const { return finished_; }
  double speed() const { return speed_; }
  /// Frame tick, ms (10 by default: about 100 frames a second). A sweep running beside the
  /// window asks for 31 (32 frames a second) so the cores go to its runs; simulated time
  /// still follows the wall clock.
  void setTickInterval(int ms) { timer_.setInterval(std::clamp(ms, 5, 100)); }
  int tickInterval() const { return timer_.interval(); }
  /// Most steps one tick may run (keeps the GUI responsive).
  void setMaxStepsPerTick(int n) { max_steps_ = n; }
  /// Samples kept for the plots and the timeline at least; a run to its duration is always
  /// kept whole (only running on past it with EndMode::Continue trims the oldest).
  static constexpr size_t kRecordLimit = 40000;
  /// Period of panelsDue() and of plotsDue() (10 Hz each, half a period apart).
  static constexpr int kPanelIntervalMs = 100;
  /// The period of the docks (and of the sweep dialog's figure and table) while a sweep
  /// shares the cores, 2 Hz: their text layout costs the GUI thread more than the scene's
  /// frames, and what the GUI thread takes the runs lose.
  static constexpr int kSweepPanelIntervalMs = 500;
  /// The period of panelsDue() and plotsDue(): kPanelIntervalMs, or kSweepPanelIntervalMs.
  void setPanelInterval(int ms) { panel_timer_.setInterval(std::clamp(ms, 20, 1000) / 2); }

  /// Scrubbing: index into sim()->samples() shown instead of the live state (-1 = live).
  int scrubIndex() const { return scrub_; }
  void setScrubIndex(int i);

  /// The SNS iterations of the step recorded at time t (the sample's t), null if not kept.
  const SnsSteps* snsAt(double t) const;
  /// Those of the last step (live), null before the first.
  const SnsSteps* snsLast() const { return sns_log_.empty() ? nullptr : &sns_log_.back(); }
  /// The same for run B in compare mode (B's sample times; null when not comparing).
  const SnsSteps* snsAtB(double t) const;
  const SnsSteps* snsLastB() const { return sns_log_b_.empty() ? nullptr : &sns_log_b_.back(); }

  /// The controller's whole report of recorded sample i, evaluated again from the sample and
  /// the context logged with it (Simulation::reevaluate): what the step reported, the
  /// teaching terms included. Null when the sample's step was not logged. The last one is
  /// kept, so the panels showing one instant evaluate it once; an edit or a new run drops it.
  const StepReport* reportAt(int i);

  /// Last error of a live edit the simulation refused (empty if none).
  const QString& lastError() const { return error_; }

  /// Compare mode (issue 15): a second run B, the document's scene with a comparison's
  /// overrides (the same paths as headless --compare), stepped in lockstep with A on one
  /// clock; every document edit (a target drag, an obstacle move, a switch) reaches both,
  /// each run keeping its own state. Null when not comparing.
  const Simulation* simB() const { return simB_.get(); }
  const Comparison* comparison() const { return cmp_ ? &*cmp_ : nullptr; }
  /// Legend text of B: "B: <label> (<overrides>)".
  QString labelB() const;
  /// Starts comparing from t = 0 (both runs restart). A variant that cannot be built (a bad
  /// override path, a value the scene refuses) is refused with editRefused(why): false.
  bool setComparison(const Comparison& c);
  void stopComparing();
  /// B's recorded sample at the time of A's sample i (the scrub cursor), or null.
  const Sample* sampleB(int i) const;

 public slots:
  void setPlaying(bool on);
  void togglePlaying() { setPlaying(!playing_); }
  void stepOnce();
  /// Runs `seconds` of simulated time now (at most max steps per tick), e.g. so a paused
  /// arm follows a dragged target.
  void settle(double seconds);
  void reset();
  /// Runs the scene from t = 0 to its duration at once, as headless does (the run is then
  /// finished): a verdict on the scene as it stands, without waiting in real time.
  void runToEnd();
  /// Shows time t on the timeline (a lesson's time link): if the run has no sample at t yet,
  /// it runs on from where it is (to the scene's duration at most, where the state at T is
  /// recorded as runToEnd does); then scrubs to the recorded sample nearest t.
  void showTime(double t);
  void setSpeed(double s);
  void faster();
  void slower();
  /// A fault injected live (time = now) or scheduled; recorded in the document too.
  void injectFault(const FaultSpec& f);
  void clearFaults();

 signals:
  void stepped();          ///< the state advanced (or was reset)
  /// At most every kPanelIntervalMs while the state advances: the dock panels refresh on
  /// this tick, so they repaint together, once per period, whatever the step rate.
  void panelsDue();
  /// The same for the plots, half a period after panelsDue().
  void plotsDue();
  void playingChanged(bool);
  void finishedChanged(bool);  ///< played to the duration (true) or left that state
  void speedChanged(double);
  void sceneRebuilt();     ///< new Simulation (reset or new scene)
  void scrubChanged(int);
  void editRefused(const QString& why);
  void comparisonChanged();  ///< compare mode started, stopped, or its run B rebuilt

 private:
  void onDocChanged(Document::Changes what);
  void tick();
  void rebuild();
  /// Builds B from the document's scene and the comparison; false (and compare mode off)
  /// when the variant is refused.
  bool rebuildB();
  void setFinished(bool on);
  /// Records the state reached at the duration as the last sample (A and B), as headless.
  void finishRuns();
  /// Steps left before t reaches the scene's duration (0 when there).
  int stepsToEnd() const;
  /// n steps of the simulation, each step's SNS iterations logged (the only way it steps);
  /// in compare mode each followed by the steps of B that bring it to A's time.
  void advance(int n);
  /// Appends the step `sim` recorded last to `log` (once per sample; trimmed as its samples).
  static void logSns(const Simulation& sim, std::deque<SnsSteps>& log);
  static const SnsSteps* snsIn(const std::deque<SnsSteps>& log, double t);

  Document* doc_;
  std::unique_ptr<Simulation> sim_;
  std::optional<Comparison> cmp_;
  std::unique_ptr<Simulation> simB_;
  size_t record_limit_ = kRecordLimit;  ///< both runs keep the same samples
  QTimer timer_;
  QTimer panel_timer_;
  bool panels_stale_ = false;  ///< stepped since the last panelsDue()
  bool plots_stale_ = false;   ///< stepped since the last plotsDue()
  bool plots_phase_ = false;   ///< the panel timer's last tick was the plots' one
  QElapsedTimer clock_;
  qint64 last_ns_ = 0;   ///< clock_ reading at the last tick
  double acc_ = 0;       ///< simulated seconds owed
  double speed_ = 1;
  bool playing_ = false;
  bool finished_ = false;
  EndMode end_mode_ = EndMode::Stop;
  int max_steps_ = 400;
  int scrub_ = -1;
  QString error_;
  std::deque<SnsSteps> sns_log_;  ///< one per recorded sample, in time order
  std::deque<SnsSteps> sns_log_b_;  ///< the same for run B
  StepReport recorded_;      ///< reportAt's last answer
  double recorded_t_ = -1;   ///< its sample's t (-1: none kept)
};

/// How a dock follows the run: `*dirty` is set at every step and `refresh` runs on the
/// runner's 10 Hz panel tick when the state changed, and at once on a scrub or a new run,
/// in each case only while `panel` is shown (a hidden panel refreshes when shown again).
void followRun(QWidget* panel, SimRunner* runner, bool* dirty, const std::function<void()>& refresh);

}  // namespace dal
