#pragma once
// Runs the document's scene in a Simulation at its fixed dt, independent of the frame rate:
// each tick accumulates wall time x speed and performs that many steps (capped per tick so
// a slow machine degrades to slow motion, not to a frozen window). Live document edits
// reach the simulation through Simulation::setScene; edits to the arms restart it.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <deque>
#include <memory>
#include <vector>

#include "core/sim/simulation.h"
#include "widgets/document.h"

namespace dal {

/// The SNS iterations of one step (StepReport::sns), kept compactly beside its recorded
/// Sample (which does not keep them): only the entries the step had, so a step without
/// saturation costs a time stamp. Entry i: the level being saturated, the whole command
/// after solution i (n values), the joint saturated next (-1: none) and the level's s.
struct SnsSteps {
  double t = 0;
  int n = 0;
  bool truncated = false;       ///< the solver took more iterations than SnsTrace keeps
  int levels = 0;
  std::array<unsigned, kMaxLevels> tasks{};  ///< task bits of each level (LevelReport::tasks)
  std::vector<int> level, joint;
  std::vector<double> s, dq;    ///< dq row i = entries [i n, (i + 1) n)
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
  /// Most steps one tick may run (keeps the GUI responsive).
  void setMaxStepsPerTick(int n) { max_steps_ = n; }
  /// Samples kept for the plots and the timeline at least; a run to its duration is always
  /// kept whole (only running on past it with EndMode::Continue trims the oldest).
  static constexpr size_t kRecordLimit = 40000;
  /// Period of panelsDue() (10 Hz).
  static constexpr int kPanelIntervalMs = 100;

  /// Scrubbing: index into sim()->samples() shown instead of the live state (-1 = live).
  int scrubIndex() const { return scrub_; }
  void setScrubIndex(int i);

  /// The SNS iterations of the step recorded at time t (the sample's t), null if not kept.
  const SnsSteps* snsAt(double t) const;
  /// Those of the last step (live), null before the first.
  const SnsSteps* snsLast() const { return sns_log_.empty() ? nullptr : &sns_log_.back(); }

  /// Last error of a live edit the simulation refused (empty if none).
  const QString& lastError() const { return error_; }

 public slots:
  void setPlaying(bool on);
  void togglePlaying() { setPlaying(!playing_); }
  void stepOnce();
  /// Runs `seconds` of simulated time now (at most max steps per tick), e.g. so a paused
  /// arm follows a dragged target.
  void settle(double seconds);
  void reset();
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

 private:
  void onDocChanged(Document::Changes what);
  void tick();
  void rebuild();
  void setFinished(bool on);
  /// Steps left before t reaches the scene's duration (0 when there).
  int stepsToEnd() const;
  /// n steps of the simulation, each step's SNS iterations logged (the only way it steps).
  void advance(int n);
  void logSns();

  Document* doc_;
  std::unique_ptr<Simulation> sim_;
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
};

}  // namespace dal
