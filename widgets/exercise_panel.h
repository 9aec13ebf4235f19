#pragma once
// Exercises dock (issue 26 point 2): the exercises of the scene's lesson (core/io/exercise.h)
// with their state, re-checked as the run goes (on the panels' tick) and after each edit:
// not started; not yet, with the measured value against the goal; reached, at which time;
// the score with its formula where the exercise has one. A hint per exercise on request.
// "Check from t = 0" runs the scene to its end at once, so the verdict is the one headless
// --exercise gives on the saved scene. Reached exercises are remembered per user (QSettings,
// group "exercises/<lesson>") until "Reset progress". Core computes every verdict; this draws.
#include <QWidget>
#include <vector>

#include "core/io/exercise.h"
#include "widgets/document.h"
#include "widgets/sim_runner.h"

class QLabel;
class QPushButton;
class QVBoxLayout;

namespace dal {

class ExercisePanel : public QWidget {
  Q_OBJECT
 public:
  ExercisePanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);

  int count() const { return static_cast<int>(list_.size()); }
  const Exercise& exercise(int i) const { return list_[i]; }
  /// The verdict shown for exercise i (as of the last refresh).
  const ExerciseResult& result(int i) const { return results_[i]; }
  /// Text of the state line of exercise i, e.g. "Reached at t = 4.2 s".
  QString stateText(int i) const;
  /// The clause lines and score shown under it.
  QString detailText(int i) const;
  /// Whether the hint of exercise i is shown, and its button.
  bool hintShown(int i) const;
  QPushButton* hintButton(int i) const;
  QPushButton* checkButton() const { return check_; }
  QPushButton* resetProgressButton() const { return reset_; }
  /// Reached before by this user (QSettings).
  bool remembered(int i) const;
  /// The load error of the lesson's exercises, empty when none.
  QString loadError() const { return error_; }
  /// The note on an edit made during the run (empty when none).
  QString note() const;

 public slots:
  void refresh();

 private:
  void reload();
  void remember(int i);
  QString settingsGroup() const;

  struct Row {
    QLabel* state = nullptr;
    QLabel* detail = nullptr;
    QLabel* hint = nullptr;
    QLabel* best = nullptr;
    QPushButton* hint_button = nullptr;
  };
  Document* doc_;
  SimRunner* runner_;
  std::vector<Exercise> list_;
  std::vector<ExerciseResult> results_;
  std::vector<bool> was_reached_;  ///< reached at the last refresh (remembered then)
  std::vector<Row> rows_;
  QString error_;
  double edited_at_ = -1;  ///< t of the last live edit of this run (-1: none)
  QLabel* header_;
  QLabel* note_;
  QPushButton* check_;
  QPushButton* reset_;
  QWidget* list_widget_ = nullptr;
  QVBoxLayout* layout_;
};

}  // namespace dal
