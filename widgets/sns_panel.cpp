#include "widgets/sns_panel.h"

#include <QHeaderView>
#include <QStyle>
#include <QVBoxLayout>

#include "widgets/panels.h"
#include "widgets/quantities.h"
#include "widgets/readout.h"

namespace dal {

SnsIterationsPanel::SnsIterationsPanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* lay = new QVBoxLayout(this);
  header_ = new QLabel(this);
  header_->setWordWrap(true);
  header_->setToolTip(tr("Saturation in the null space (3.21): the joint most over its bound is fixed at it and "
                         "the task solved again with the others, until the command is within the bounds or the "
                         "level would lose rank; then the level is scaled by s. One task: rows (3.22), (3.23), "
                         "(3.24) of section 3.2.4; a stack of levels: (6.16)-(6.19)."));
  header_->setFixedHeight(header_->fontMetrics().lineSpacing() * 3);
  lay->addWidget(header_);
  table_ = new QTableWidget(0, kFirstJoint, this);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  lay->addWidget(table_, 1);
  followRun(this, runner_, &dirty_, [this] { refresh(); });
}

void SnsIterationsPanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refresh();
}

void SnsIterationsPanel::refresh() {
  dirty_ = false;
  const Scene& s = doc_->scene();
  const int n = s.dof();
  const Sample* x = scrubbedSample(*runner_);
  const SnsSteps* e = x ? runner_->snsAt(x->t) : runner_->snsLast();
  // The header only when the joints change: relabelling re-lays out the whole table.
  QStringList head{tr("Level"), tr("Iteration"), tr("then saturates"), tr("s")};
  for (int j = 0; j < n; ++j) head << tr("dq %1").arg(jointName(s, j));
  const bool new_head = head != head_;
  if (new_head) {
    head_ = head;
    table_->setColumnCount(kFirstJoint + n);
    table_->setHorizontalHeaderLabels(head);
  }
  const QString tips[kFirstJoint] = {
      tr("Priority level being saturated (level 1 = highest)"),
      tr("Solution number within the level: 0 is the unsaturated solution (3.22), each next one has one more "
         "joint fixed at its bound (3.23), (3.24)"),
      tr("The joint the search fixes at its bound after this solution (the one that limits s most); '-' "
         "when none: the level is within the bounds, or this is its scaled solution"),
      tr("The level's scale factor in this solution (3.21): 1 = the task in full")};
  if (new_head) {
    for (int c = 0; c < kFirstJoint; ++c) table_->horizontalHeaderItem(c)->setToolTip(tips[c]);
    for (int j = 0; j < n; ++j)
      table_->horizontalHeaderItem(kFirstJoint + j)->setToolTip(
          tr("Whole command dq_%1 after this solution, rad/s; bold: the joint is at its bound").arg(jointName(s, j)));
  }
  const int rows = e ? e->count() : 0;
  const bool new_rows = rows != table_->rowCount();
  table_->setRowCount(rows);
  std::vector<bool> fixed(n, false);
  int prev_level = -1, it_in_level = 0;
  for (int i = 0; i < rows; ++i) {
    const int k = e->level[i];
    if (k != prev_level) it_in_level = 0, prev_level = k;
    QStringList cells{QString("%1: %2").arg(k + 1).arg(k < e->levels ? levelTaskNames(s, e->level_rows[k].tasks) : QString()),
                      QString::number(it_in_level++), e->joint[i] >= 0 ? jointName(s, e->joint[i]) : QStringLiteral("-"),
                      QString::number(e->s[i], 'f', 3)};
    for (int j = 0; j < n; ++j) cells << QString::number(j < e->n ? e->dqAt(i, j) : 0.0, 'f', 4);
    for (int c = 0; c < cells.size(); ++c) {
      QTableWidgetItem* item = table_->item(i, c);
      if (!item) table_->setItem(i, c, item = new QTableWidgetItem);
      item->setText(cells[c]);
      item->setTextAlignment(c == Level ? Qt::AlignLeft | Qt::AlignVCenter : Qt::AlignRight | Qt::AlignVCenter);
      QFont f = item->font();
      f.setBold(c >= kFirstJoint && fixed[c - kFirstJoint]);
      item->setFont(f);
    }
    // Saturated joints stay saturated for every later solution and every lower level.
    if (e->joint[i] >= 0 && e->joint[i] < n) fixed[e->joint[i]] = true;
  }
  // Column widths follow the contents when the table's shape changes, not at every step
  // (resizing to contents on every change re-laid out the dock 10 times a second).
  if (new_head || new_rows) {
    table_->resizeColumnsToContents();
    // A joint's dq changes every step: its column has room for any value the format gives
    // (bold, signed, two digits before the point), not only those shown when it was sized.
    QFont bold = table_->font();
    bold.setBold(true);
    const int margin = 2 * (table_->style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, table_) + 1);
    const int dq_w = QFontMetrics(bold).horizontalAdvance(QStringLiteral("-00.0000")) + margin + 2;
    for (int c = kFirstJoint; c < table_->columnCount(); ++c)
      if (table_->columnWidth(c) < dq_w) table_->setColumnWidth(c, dq_w);
  }
  QString when;
  if (x)
    when = e ? tr("recorded step t = %1 s").arg(x->t, 0, 'f', 3) : tr("recorded t = %1 s: not logged").arg(x->t, 0, 'f', 3);
  else
    when = e ? tr("live, last step t = %1 s").arg(e->t, 0, 'f', 3) : tr("live, not stepped yet");
  QString what;
  if (s.controller.solver != Solver::SNS)
    what = tr("the solver is not SNS: no saturation search");
  else if (e && rows == 0)
    what = tr("no iterations");
  else if (e) {
    QStringList sat;
    for (int i = 0; i < rows; ++i)
      if (e->joint[i] >= 0) sat << jointName(s, e->joint[i]);
    what = sat.isEmpty() ? tr("%1 solution(s), within the bounds, no joint saturated").arg(rows)
                         : tr("%1 solutions, saturated in this order: %2").arg(rows).arg(sat.join(", "));
    if (e->truncated) what += tr(" (more iterations than kept)");
  }
  // Three lines of the current font, fixed: a re-wrapping text would re-lay out the dock.
  const int h = header_->fontMetrics().lineSpacing() * 3;
  if (header_->minimumHeight() != h) header_->setFixedHeight(h);
  header_->setText(what.isEmpty() ? when : when + "   " + what);
}

}  // namespace dal
