#pragma once
// Simulation > Sweep (issue 23): one or two scene values swept over lists, run in parallel on
// the local cores by core's sweep runner (the one headless --sweep runs, so the same values
// give the same rows), the figure filling in as runs finish. The window stays live: the runs
// go on worker threads at a lower priority, results come back as queued calls. A click on a
// point opens that run as compare B beside the scene.
#include <QDialog>
#include <QString>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "core/model/scene.h"
#include "core/io/scene_source.h"
#include "core/sim/sweep.h"

class QCheckBox;
class QComboBox;
class QGridLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;
class QChartView;

namespace dal {

class Document;

class SweepDialog : public QDialog {
  Q_OBJECT
 public:
  SweepDialog(Document* doc, QWidget* parent = nullptr);
  ~SweepDialog() override;

  /// Reads the scene's values and suggestions again (the scene changed).
  void refreshScene() { fillParameters(); }
  /// Fills the dialog with one of the scene's suggested sweeps (index into Scene::sweeps).
  void useSuggestion(int index);
  /// What Run does: checks the input, builds every scene, starts the workers. False with the
  /// reason shown in the dialog (and in *error) when the input is refused.
  bool start(QString* error = nullptr);
  /// What Cancel does: stops every worker (a run in progress stops within about 1 % of it)
  /// and waits for them.
  void cancel();
  bool running() const { return running_; }

  /// The table as headless sweep.csv writes it (the runs finished so far).
  QString csv() const;
  /// Writes csv() (atomically); PNG or SVG of the figure by the extension. False + message.
  bool exportTable(const QString& path, QString* error = nullptr);
  bool exportFigure(const QString& path, QString* error = nullptr);
  /// Finished runs / all runs of the current sweep.
  int finishedRuns() const;
  int totalRuns() const { return static_cast<int>(combos_.size()); }
  /// The points drawn now, over all lines.
  int pointCount() const;
  /// The read-out of the point nearest to the chart's local position (what hovering shows).
  QString readoutAt(const QPoint& pos) const;
  /// The combination of run i as PATH=VALUE overrides (what a click opens as compare B).
  Comparison runAsComparison(size_t i) const;
  QChartView* chartView() const { return view_; }
  QString status() const;

 signals:
  /// A point was clicked: open this run beside the scene.
  void openRun(const dal::Comparison& c);
  /// A sweep started (its runs are on the worker threads now).
  void sweepStarted();
  /// The sweep finished (or was cancelled).
  void sweepFinished(bool cancelled);

 private:
  struct AxisRow {
    QCheckBox* on = nullptr;
    QComboBox* path = nullptr;
    QLabel* current = nullptr;
    QLineEdit* values = nullptr;
    QLineEdit *from = nullptr, *to = nullptr;
    QSpinBox* steps = nullptr;
  };
  AxisRow makeAxis(int i, QGridLayout* g, int row);
  void fillParameters();
  void fillRange(int axis);
  void showCurrent(int axis);
  void finishedOne(size_t index, const RunResult& r);
  void done();
  void rebuildFigure();
  void rebuildTable();
  void setStatus(const QString& text, bool error = false);
  std::vector<std::string> plottedMetrics() const;
  std::string selection() const;

  Document* doc_;
  QComboBox* suggestion_ = nullptr;
  AxisRow axis_[2];
  QComboBox* metric_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr, *export_table_ = nullptr, *export_figure_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QChartView* view_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTimer* refresh_ = nullptr;  ///< coalesces the figure's rebuilds while runs finish
  QStringList table_head_;     ///< the table's columns as last set
  std::vector<size_t> table_runs_;  ///< the runs the table's rows show, in order

  // The sweep: its axes and combinations, the scenes built for it and what came back.
  std::vector<SweepAxis> axes_;
  std::vector<SweepChoice> combos_;
  std::vector<Scene> scenes_;
  std::vector<RunResult> results_;
  std::vector<bool> done_;
  std::string scene_name_;
  std::vector<SceneParameter> params_;  ///< the scene's values as the path lists show them
  std::atomic<bool> cancel_flag_{false};
  std::thread thread_;
  bool running_ = false;
  int generation_ = 0;  ///< which sweep the queued results belong to
};

}  // namespace dal
