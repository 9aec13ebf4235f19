#include "widgets/joint_table.h"

#include <QApplication>
#include <QClipboard>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

#include "widgets/readout.h"

namespace dal {

namespace {
// Numbers sort as numbers (QTableWidgetItem compares the text otherwise: "10" < "9").
class NumberItem : public QTableWidgetItem {
 public:
  using QTableWidgetItem::QTableWidgetItem;
  bool operator<(const QTableWidgetItem& o) const override {
    const QVariant a = data(Qt::UserRole), b = o.data(Qt::UserRole);
    if (a.isValid() && b.isValid()) return a.toDouble() < b.toDouble();
    return QTableWidgetItem::operator<(o);
  }
};
QString num(double v, int prec = 4) {
  if (std::isinf(v)) return v > 0 ? QStringLiteral("inf") : QStringLiteral("-inf");
  return QString::number(v, 'f', prec);
}
QString range(double lo, double hi, int prec = 3) { return QStringLiteral("[%1, %2]").arg(num(lo, prec), num(hi, prec)); }
}  // namespace

JointTablePanel::JointTablePanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* lay = new QVBoxLayout(this);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setHorizontalHeaderLabels({tr("Joint"), tr("q [rad]"), tr("dq [rad/s]"), tr("bound [rad/s]"), tr("saturated"),
                                     tr("w_i"), tr("raised by"), tr("r_i"), tr("limits q_L [rad]"), tr("thresholds q_T [rad]")});
  const QString tips[kColumns] = {
      tr("Arm and joint of the equivalent manipulator (arm A then arm B)"),
      tr("Joint position q_i"),
      tr("Commanded joint velocity dq_i (integrated by Euler, 2.27)"),
      tr("Velocity bounds in force [lower, upper], after faults: PLJTF scales them, a locked joint has [0, 0] (6.4)"),
      tr("Left at a bound by SNS at this step (3.21)"),
      tr("Activation w_i (5.9-5.11): 0 outside the threshold zone, 1 at the limit; '-' for joints the "
         "joint-limit task does not watch"),
      tr("The rule that gives a critical joint's repulsive velocity the path's priority instead of its null "
         "space: P_IB or P_IA (5.14) when arm A or arm B has no redundancy (its block of P_AB becomes I), "
         "identity (5.14) when neither has (I_AB), supervisor (5.17) when the arm's redundancy is used by "
         "joints detected before; empty when the joint is not raised"),
      tr("Relative manipulability r_i (6.2): the arm's manipulability with joint i removed over its full one"),
      tr("Joint limits q_L (Tables 5.1, 5.4, 5.6; the model's limits when the task lists none)"),
      tr("Thresholds q_T where the joint-limit task activates (5.9)")};
  for (int c = 0; c < kColumns; ++c) table_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->horizontalHeader()->setSortIndicator(Joint, Qt::AscendingOrder);
  table_->setSortingEnabled(true);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  lay->addWidget(table_, 1);
  auto* row = new QHBoxLayout;
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  summary_->setToolTip(tr("sum over the arm's joints of r_i^2 (6.3): the fault-tolerance measure the "
                          "supervisor compares between configurations"));
  auto* copy = new QPushButton(tr("Copy"), this);
  copy->setToolTip(tr("Copy the selected rows (all if none) as tab-separated text (Ctrl+C)"));
  connect(copy, &QPushButton::clicked, this, [this] { QApplication::clipboard()->setText(copyText()); });
  row->addWidget(summary_, 1);
  row->addWidget(copy);
  lay->addLayout(row);
  followRun(this, runner_, &dirty_, [this] { refresh(); });
  connect(runner_, &SimRunner::comparisonChanged, this, [this] {
    dirty_ = true;
    if (isVisible()) refresh();
  });
}

void JointTablePanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refresh();
}

void JointTablePanel::keyPressEvent(QKeyEvent* e) {
  if (e->matches(QKeySequence::Copy)) {
    QApplication::clipboard()->setText(copyText());
    return;
  }
  QWidget::keyPressEvent(e);
}

void JointTablePanel::refresh() {
  dirty_ = false;
  const Simulation* sim = runner_->sim();
  const Scene& s = doc_->scene();
  const int n = s.dof();
  // Sorting moves rows while they are written: fill unsorted, then sort again.
  const int sort_col = table_->horizontalHeader()->sortIndicatorSection();
  const Qt::SortOrder order = table_->horizontalHeader()->sortIndicatorOrder();
  table_->setSortingEnabled(false);
  table_->setRowCount(n);
  const Sample* x = scrubbedSample(*runner_);
  if (!x && sim && !sim->samples().empty()) x = &sim->samples().back();
  const TaskSpec* jl = s.findTask(TaskType::JointLimits);
  int k = 0;
  double r2[2] = {0, 0};
  for (size_t a = 0; a < s.arms.size(); ++a) {
    const RobotModel& m = s.arms[a].model;
    for (int j = 0; j < m.dof(); ++j, ++k) {
      const CriticalJoint* c = nullptr;
      if (jl)
        for (const CriticalJoint& cj : jl->joints)
          if (cj.arm == static_cast<int>(a) && cj.joint == j) c = &cj;
      const bool have = x && k < x->q.size();
      const double q = have ? x->q(k) : s.arms[a].q0[j];
      const double r = have && k < x->r.size() ? x->r(k) : NAN;
      if (std::isfinite(r)) r2[a] += r * r;
      QString cells[kColumns];
      QVariant keys[kColumns];
      cells[Joint] = QString("%1 %2").arg(QString::fromStdString(s.arms[a].name), QString::fromStdString(m.joints[j].name));
      keys[Joint] = k;
      cells[Q] = num(q), keys[Q] = q;
      if (have) {
        cells[Dq] = num(x->dq(k)), keys[Dq] = x->dq(k);
        cells[Bound] = range(x->lower(k), x->upper(k)), keys[Bound] = x->upper(k);
        cells[Saturated] = x->saturated[k] ? tr("yes") : tr("no"), keys[Saturated] = x->saturated[k] ? 1 : 0;
        if (c) cells[W] = num(x->w(k), 3), keys[W] = x->w(k);
        else cells[W] = QStringLiteral("-"), keys[W] = -1;
        if (x->raised[k]) cells[Raised] = raisedByText(x->raised_by[k]);
        keys[Raised] = static_cast<int>(x->raised_by[k]);
        cells[R] = num(r, 3), keys[R] = r;
      }
      const double lo = c ? c->limit_lower : m.joints[j].lower, hi = c ? c->limit_upper : m.joints[j].upper;
      cells[Limits] = range(lo, hi), keys[Limits] = hi - lo;
      if (c) cells[Thresholds] = range(c->threshold_lower, c->threshold_upper), keys[Thresholds] = c->threshold_upper;
      for (int col = 0; col < kColumns; ++col) {
        QTableWidgetItem* it = table_->item(k, col);
        if (!it) table_->setItem(k, col, it = new NumberItem);
        it->setText(cells[col]);
        it->setData(Qt::UserRole, keys[col]);
        it->setTextAlignment(col == Joint ? Qt::AlignLeft | Qt::AlignVCenter : Qt::AlignRight | Qt::AlignVCenter);
      }
    }
  }
  fillCompareColumns(x);
  table_->setSortingEnabled(true);
  table_->sortItems(sort_col, order);
  QStringList sums;
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a)
    sums << QString("%1 = %2").arg(QString::fromStdString(s.arms[a].name)).arg(r2[a], 0, 'f', 3);
  const QString when = scrubbedSample(*runner_) ? tr("recorded t = %1 s").arg(x->t, 0, 'f', 3)
                       : x                      ? tr("live, last step t = %1 s").arg(x->t, 0, 'f', 3)
                                                : tr("live, not stepped yet (q = q0)");
  summary_->setText(tr("sum r_i^2 (6.3): %1   (%2)").arg(sums.join(", "), when));
}

void JointTablePanel::fillCompareColumns(const Sample* a) {
  // Compare mode (issue 15): q and dq of run B at the same instant, and dq B - A.
  const Simulation* b = runner_->simB();
  const int cols = b ? kColumns + 3 : kColumns;
  if (table_->columnCount() != cols) {
    table_->setColumnCount(cols);
    if (b) {
      table_->setHorizontalHeaderItem(kColumns, new QTableWidgetItem(tr("q (B) [rad]")));
      table_->setHorizontalHeaderItem(kColumns + 1, new QTableWidgetItem(tr("dq (B) [rad/s]")));
      table_->setHorizontalHeaderItem(kColumns + 2, new QTableWidgetItem(tr("dq B - A [rad/s]")));
      for (int c = kColumns; c < cols; ++c)
        table_->horizontalHeaderItem(c)->setToolTip(tr("Run B (%1) at the same instant").arg(runner_->labelB()));
    }
  }
  if (!b) return;
  const Sample* y = scrubbedSample(*runner_) ? runner_->sampleB(runner_->scrubIndex())
                    : b->samples().empty()   ? nullptr
                                             : &b->samples().back();
  for (int k = 0; k < table_->rowCount(); ++k) {
    const int i = table_->item(k, Joint) ? table_->item(k, Joint)->data(Qt::UserRole).toInt() : k;
    const bool have = y && i < y->q.size();
    const double cells[3] = {have ? y->q(i) : NAN, have ? y->dq(i) : NAN,
                             have && a && i < a->dq.size() ? y->dq(i) - a->dq(i) : NAN};
    for (int c = 0; c < 3; ++c) {
      QTableWidgetItem* it = table_->item(k, kColumns + c);
      if (!it) table_->setItem(k, kColumns + c, it = new NumberItem);
      it->setText(std::isfinite(cells[c]) ? num(cells[c]) : QString());
      it->setData(Qt::UserRole, cells[c]);
      it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    }
  }
}

QString JointTablePanel::copyText() const {
  QStringList head;
  for (int c = 0; c < table_->columnCount(); ++c) head << table_->horizontalHeaderItem(c)->text();
  QStringList lines{head.join('\t')};
  QList<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows << i.row();
  if (rows.isEmpty())
    for (int r = 0; r < table_->rowCount(); ++r) rows << r;
  std::sort(rows.begin(), rows.end());
  for (int r : rows) {
    QStringList cells;
    for (int c = 0; c < table_->columnCount(); ++c) cells << (table_->item(r, c) ? table_->item(r, c)->text() : QString());
    lines << cells.join('\t');
  }
  return lines.join('\n') + '\n';
}

}  // namespace dal
