#pragma once
// SNS iterations dock: the saturation search of one step, level by level, as section 3.2.4
// works it by hand. Each row is one solution of the search: the whole command dq after it,
// the joint saturated next ("-": none, the level is done or scaled) and the level's s. For
// one task the rows are (3.22), (3.23), (3.24), ...; for a stack, the multi-level SNS of
// (6.16)-(6.19). It follows the timeline: the step recorded under the scrub cursor (the
// runner logs every step's iterations beside its sample), or the last step when live.
#include <QLabel>
#include <QTableWidget>
#include <QWidget>

#include "widgets/document.h"
#include "widgets/sim_runner.h"

namespace dal {

class SnsIterationsPanel : public QWidget {
  Q_OBJECT
 public:
  SnsIterationsPanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  /// Fixed columns; joint j's dq is column kFirstJoint + j.
  enum Column { Level, Iteration, SaturatesNext, Scale, kFirstJoint };
  QTableWidget* table() { return table_; }
  /// Which step is shown (live / recorded t) and a summary of the search.
  QLabel* header() { return header_; }
  void refresh();

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  Document* doc_;
  SimRunner* runner_;
  QLabel* header_;
  QTableWidget* table_;
  QStringList head_;  ///< the column titles set
  bool dirty_ = true;
};

}  // namespace dal
