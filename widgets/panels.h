#pragma once
// Dock panels: task stack, controller settings, faults, null space, lesson. Each edits the
// Document (undoable) and reads every number it shows from the Simulation's StepReport or
// from core functions.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QTextBrowser>
#include <QTimer>
#include <QWidget>

#include "widgets/document.h"
#include "widgets/sim_runner.h"

namespace dal {

class SceneView;

/// Human name of a task type.
QString taskName(TaskType t);
/// "Relative (grasp), Absolute (path)": the scene's tasks in a level (LevelReport::tasks bits).
QString levelTaskNames(const Scene& s, unsigned tasks);

/// Task stack: enabled, priority (up/down), gain and the type's own parameter, live.
class TaskPanel : public QWidget {
  Q_OBJECT
 public:
  TaskPanel(Document* doc, QWidget* parent = nullptr);
  QTableWidget* table() { return table_; }
  /// Moves task `row` one priority level up (-1) or down (+1).
  void movePriority(int row, int delta);
  void setEnabled(int row, bool on);
  /// The panel's height with its table showing every task, unscrolled.
  int preferredHeight() const;

 private:
  void rebuild();
  Document* doc_;
  QTableWidget* table_;
  bool building_ = false;
};

/// Controller switches: solver, damping, hierarchy form, wrench, supervisor, hand-back,
/// per-arm orientation.
class ControllerPanel : public QWidget {
  Q_OBJECT
 public:
  ControllerPanel(Document* doc, QWidget* parent = nullptr);
  QCheckBox* supervisor() { return supervisor_; }
  QComboBox* budget() { return budget_; }
  QComboBox* limitForm() { return limit_form_; }
  QComboBox* solver() { return solver_; }
  QComboBox* composition() { return composition_; }
  QComboBox* pseudoInverse() { return pseudo_inverse_; }
  QComboBox* timeLaw() { return time_law_; }
  QDoubleSpinBox* filterThreshold() { return filter_threshold_; }

 private:
  void rebuild();
  void commit(const QString& what);
  Document* doc_;
  QComboBox *solver_, *hierarchy_, *wrench_, *redundancy_, *budget_, *limit_form_;
  QComboBox *pseudo_inverse_, *time_law_;
  QDoubleSpinBox *damping_, *rank_tol_, *filter_threshold_, *filter_damping_;
  QCheckBox *supervisor_, *hand_back_, *fault_gain_off_;
  QComboBox* orient_[2];
  QLabel* orient_label_[2];
  QComboBox* composition_;  ///< reading of (6.16) for the SNS
  bool building_ = false;
};

/// Joint faults: PLJTF (% of the velocity bound lost) or locked, now or at a time (6.4).
class FaultPanel : public QWidget {
  Q_OBJECT
 public:
  FaultPanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  /// Injects the fault described by the controls.
  void inject();
  QComboBox* arm() { return arm_; }
  QSpinBox* joint() { return joint_; }
  QComboBox* kind() { return kind_; }
  QCheckBox* now() { return now_; }

 private:
  void rebuild();
  void refreshStatus();
  Document* doc_;
  SimRunner* runner_;
  QComboBox *arm_, *kind_;
  QSpinBox* joint_;
  QDoubleSpinBox *reduction_, *time_;
  QCheckBox* now_;
  QListWidget* list_;
  bool dirty_ = false;  ///< stepped since the list was last refreshed

 protected:
  void showEvent(QShowEvent* e) override;
};

/// Stacked bars of each level's joint-velocity contribution (StepReport::level[k]).
/// Repainted by NullSpacePanel::refresh, at the panel's rate, not on every step.
class LevelBars : public QWidget {
  Q_OBJECT
 public:
  LevelBars(SimRunner* runner, QWidget* parent = nullptr);
  // As tall as its minimum: the Null space dock's lines below come first at 1280x800.
  QSize sizeHint() const override { return {320, minimumHeight()}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  SimRunner* runner_;
};

/// Null space: per level rank / null_rank / s (a live Table 5.2), per-arm dr and the
/// coupled redundancy, and the self-motion of the grasp (null(J_R), core/control/null_space).
class NullSpacePanel : public QWidget {
  Q_OBJECT
 public:
  NullSpacePanel(Document* doc, SimRunner* runner, SceneView* view, QWidget* parent = nullptr);
  QSlider* slider() { return slider_; }
  /// Recomputes the bars, the table, the ghosts and the slider configuration now.
  void refresh();
  /// Joint configuration the slider shows (empty when none).
  const VecN& previewQ() const { return preview_q_; }
  double previewError() const { return preview_err_; }
  /// The absolute task's share (absoluteShareText) of the sample the timeline shows.
  QLabel* shareLabel() { return share_; }
  /// The per-level table: Level, Rows, Rank, Null rank, dr, s of run A. In compare mode each
  /// level is a title row (spanning, "priority: tasks") and rows "A", "B" (violet) and
  /// "B - A" (the last only when both runs have the level) of Run, Rows, Rank, Null rank, dr,
  /// s, error: seven columns that fit the dock. Null rank is the successive projector's
  /// (3.26), dr the thesis's coupled count (5.3, 5.8); the header tooltips say which is which.
  QTableWidget* levelTable() { return levels_; }
  static constexpr int kLevelColumns = 6, kCompareColumns = 7;
  enum LevelColumn { kNullRankColumn = 3, kDrColumn = 4, kScaleColumn = 5 };

 private:
  /// The per-level table at the instant the timeline shows (A, and B in compare mode).
  void fillLevels();
  /// The level table's column names and their tooltips (the equations they read).
  void setLevelHeaders(bool compare);
  QStringList levelColumnTips(bool compare) const;
  void updateSelfMotion();
  void updateShare();
  Document* doc_;
  SimRunner* runner_;
  SceneView* view_;
  LevelBars* bars_;
  QTableWidget* levels_;
  int row_height_ = 0;  ///< the table's default row height (compare mode uses compact rows)
  QLabel* redundancy_;
  QString redundancy_tip_;
  QLabel* share_;
  QSpinBox* direction_;
  QSlider* slider_;
  QLabel* motion_label_;
  QCheckBox* ghosts_;
  QPushButton* apply_;
  bool dirty_ = true;  ///< the state changed since the last refresh
  VecN preview_q_;
  double preview_err_ = 0;

 protected:
  void showEvent(QShowEvent* e) override;
};

/// Lesson text of the scene (resources/lessons/<lesson or name>.md). Times in it ("t = 2.5 s",
/// "at 24.27 s", "from t = 3.341 s") are links (time:2.5) that move the timeline there.
class LessonPanel : public QTextBrowser {
  Q_OBJECT
 public:
  LessonPanel(Document* doc, QWidget* parent = nullptr);
  /// Directory searched for lesson files.
  static QString lessonsDir();

 signals:
  /// A click on one of the scene's suggested comparisons (index into Scene::comparisons).
  void compareRequested(int index);
  /// A click on one of the scene's suggested sweeps (index into Scene::sweeps).
  void sweepRequested(int index);
  /// A click on a preset the lesson names (*name* in its text): open that scene.
  void sceneRequested(const QString& name);
  /// A click on a time the lesson gives ("t = 2.5 s", "at 24.27 s"): show the run there.
  void timeRequested(double t);

 private:
  void load();
  Document* doc_;
};

}  // namespace dal
