#pragma once
// Joint table dock: one row per joint of the equivalent manipulator with the numbers the
// thesis reasons with (q, dq, the velocity bound in force after faults, SNS saturation,
// w_i (5.9), the rule that raised a critical joint (5.14, 5.17), r_i (6.2), limits q_L and thresholds q_T) and sum r_i^2 per arm (6.3) below.
// It follows the timeline: the recorded sample under the cursor, or the last step when live.
// Sortable by any column; Ctrl+C (or Copy) puts the selection (all rows if none) on the
// clipboard as tab-separated text. In compare mode three more columns give run B's q and
// dq at the same instant and dq B - A.
#include <QLabel>
#include <QTableWidget>
#include <QWidget>

#include "widgets/document.h"
#include "widgets/sim_runner.h"

namespace dal {

class JointTablePanel : public QWidget {
  Q_OBJECT
 public:
  JointTablePanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  enum Column { Joint, Q, Dq, Bound, Saturated, W, Raised, R, Limits, Thresholds, kColumns };
  QTableWidget* table() { return table_; }
  /// "sum r_i^2 (6.3): A = ..., B = ..." and which sample the table shows.
  QLabel* summary() { return summary_; }
  /// Fills the table from the shown sample now.
  void refresh();
  /// The selected rows (all when none is selected) as tab-separated text with a header.
  QString copyText() const;

 protected:
  void showEvent(QShowEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  void rebuildRows();
  /// Compare mode: B's q, dq and dq B - A beside A's columns (none when not comparing).
  void fillCompareColumns(const Sample* a);
  Document* doc_;
  SimRunner* runner_;
  QTableWidget* table_;
  QLabel* summary_;
  bool dirty_ = true;
};

}  // namespace dal
