#pragma once
// Export dialog: runs the open scene from t = 0 to its duration (in slices, so the window
// stays live and the progress bar moves), then exports one robot's joint trajectory in a
// chosen format and rate. The validation against the robot's limits is shown before
// anything is written; a violating trajectory is written only with "force". All the work
// is core's (robotExports, prepareExport, exportTrajectory), the dialog only shows it.
#include <QDialog>
#include <QTimer>
#include <memory>
#include <optional>
#include <vector>

#include "core/export/robot_export.h"
#include "widgets/document.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace dal {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ExportDialog(const Scene& scene, QWidget* parent = nullptr);
  ~ExportDialog() override;

  /// Runs whatever is left of the simulation now (tests; the dialog does it in slices).
  void finishRun();
  bool runDone() const { return done_; }
  int progress() const;

  QStringList robots() const;
  void setRobot(int i);
  void setFormat(const QString& f);
  void setRate(double hz);
  void setPath(const QString& p);
  void setForce(bool on);
  bool canExport() const;
  /// Writes the file; false (and the report says why) if refused or it failed.
  bool exportNow();
  QString report() const;
  /// Violations of the prepared trajectory (empty when within the limits or not prepared).
  const std::vector<LimitViolation>& violations() const;
  /// One row per joint of the prepared trajectory: the robot's range (robot file or URDF),
  /// the run's min and max, the margin left, the scene's task limit beside it, and the
  /// fastest |dq| against the bound (PreparedExport::ranges, ::task_limits).
  enum RangeColumn { RangeJoint, RobotRange, RunRange, Margin, TaskLimitColumn, Speed, kRangeColumns };
  QTableWidget* rangeTable() const { return ranges_; }

 signals:
  void exported(const QString& path);

 private:
  void runSlice();
  void onRunFinished();
  void prepare();
  void updateButtons();
  void fillRanges();
  static QString extensionFor(const QString& format);

  Scene scene_;
  std::unique_ptr<Simulation> sim_;
  std::vector<RobotExport> exports_;
  std::optional<PreparedExport> prepared_;
  QString run_error_, last_result_;
  bool done_ = false;
  QTimer slicer_;

  QLabel* info_;
  QProgressBar* bar_;
  QComboBox *robot_, *format_;
  QDoubleSpinBox* rate_;
  QLineEdit* path_;
  QCheckBox* force_;
  QPlainTextEdit* report_;
  QTableWidget* ranges_;
  QPushButton *export_, *browse_;
};

}  // namespace dal
