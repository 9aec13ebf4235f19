#include "widgets/panels.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QPainter>
#include <QStyle>
#include <QVBoxLayout>
#include <algorithm>

#include "core/control/null_space.h"
#include "widgets/quantities.h"
#include "widgets/readout.h"
#include "widgets/scene_view.h"

// The Null space dock: each level's share of the command as bars (LevelBars), the level
// table with its null rank (3.26) and coupled dr (5.3), the redundancy line, the absolute
// task's share (5.2) and the self-motion ghosts along null(J_R).

namespace dal {

namespace {
const QColor kLevelColors[] = {QColor(70, 110, 200), QColor(220, 120, 40), QColor(60, 160, 90),
                               QColor(190, 60, 140), QColor(120, 120, 120), QColor(40, 170, 190),
                               QColor(180, 160, 40), QColor(120, 70, 40)};

/// The level table's columns outside compare mode: the numbers as wide as their text, Rows
/// as wide as the longest word of its joint-space note ("0 (joint space, k_a = 0.0123)"
/// wraps there), the level's names ("2: Orientation") the rest. Rows' width comes from the
/// font, not from the values shown, so a changing k_a does not re-lay out the table.
void fitLevelColumns(QTableWidget* t) {
  QHeaderView* h = t->horizontalHeader();
  h->setSectionResizeMode(QHeaderView::ResizeToContents);
  h->setSectionResizeMode(0, QHeaderView::Stretch);
  h->setSectionResizeMode(1, QHeaderView::Fixed);
  const QFontMetrics fm(t->font());
  const int margin = 2 * (t->style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, t) + 1) + 2;
  int w = h->sectionSizeHint(1);
  for (const QString& word : {QStringLiteral("(joint"), QStringLiteral("space,"), QStringLiteral("0.0000)")})
    w = std::max(w, fm.horizontalAdvance(word) + margin);
  t->setColumnWidth(1, w);
}
}  // namespace

// ---------------------------------------------------------------- LevelBars
LevelBars::LevelBars(SimRunner* runner, QWidget* parent) : QWidget(parent), runner_(runner) {
  // Low enough that the Null space dock shows all its lines at 1280x800; it takes any room left.
  setMinimumHeight(72);
  setAttribute(Qt::WA_OpaquePaintEvent);  // paints every pixel: the dock behind needs no repaint
  setToolTip(tr("Each level's share of dq per joint (StepReport level contributions): the successive "
                "projection sums them (3.26, 4.15)"));
}

void LevelBars::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), Qt::white);
  const Simulation* sim = runner_->sim();
  if (!sim || sim->steps() == 0) {
    p.drawText(rect(), Qt::AlignCenter, tr("Run or step the simulation to see the levels"));
    return;
  }
  const StepReport& r = sim->report();
  const int n = r.n;
  if (n <= 0) return;
  double vmax = 1e-9;
  for (int i = 0; i < n; ++i) {
    double pos = 0, neg = 0;
    for (int k = 0; k < r.levels; ++k) {
      const double v = r.level[k].contribution.size() > i ? r.level[k].contribution(i) : 0;
      (v > 0 ? pos : neg) += v;
    }
    vmax = std::max({vmax, pos, -neg});
  }
  const double left = 34, right = width() - 6, top = 18, bottom = height() - 18;
  const double mid = 0.5 * (top + bottom), half = 0.5 * (bottom - top);
  const double bw = (right - left) / n;
  p.setPen(QColor(150, 150, 150));
  p.drawLine(QPointF(left, mid), QPointF(right, mid));
  p.setFont(QFont(font().family(), 7));
  p.drawText(QPointF(2, top + 8), QString::number(vmax, 'g', 2));
  p.drawText(QPointF(2, bottom), QString::number(-vmax, 'g', 2));
  for (int i = 0; i < n; ++i) {
    double pos = 0, neg = 0;
    for (int k = 0; k < r.levels; ++k) {
      const double v = r.level[k].contribution.size() > i ? r.level[k].contribution(i) : 0;
      const double h = std::abs(v) / vmax * half;
      p.setPen(Qt::NoPen);
      p.setBrush(kLevelColors[k % 8]);
      if (v > 0) {
        p.drawRect(QRectF(left + i * bw + 2, mid - pos - h, bw - 4, h));
        pos += h;
      } else {
        p.drawRect(QRectF(left + i * bw + 2, mid + neg, bw - 4, h));
        neg += h;
      }
    }
    if (r.saturated[i]) {
      p.setPen(QPen(QColor(0, 120, 220), 2));
      p.setBrush(Qt::NoBrush);
      p.drawRect(QRectF(left + i * bw + 1, top, bw - 2, bottom - top));
    }
    p.setPen(Qt::black);
    p.drawText(QRectF(left + i * bw, bottom, bw, 16), Qt::AlignCenter, QString::number(i + 1));
  }
  // Legend
  double x = left;
  for (int k = 0; k < r.levels; ++k) {
    p.setBrush(kLevelColors[k % 8]);
    p.setPen(Qt::NoPen);
    p.drawRect(QRectF(x, 3, 10, 10));
    p.setPen(Qt::black);
    p.drawText(QPointF(x + 13, 12), tr("L%1").arg(r.level[k].priority));
    x += 40;
  }
}

// ---------------------------------------------------------------- NullSpacePanel
NullSpacePanel::NullSpacePanel(Document* doc, SimRunner* runner, SceneView* view, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner), view_(view) {
  auto* lay = new QVBoxLayout(this);
  bars_ = new LevelBars(runner_, this);
  // At its own height, the room left over below the last line: a line below that wraps
  // anew (the first fill, a note) then moves nothing above it and does not resize (and
  // repaint) the bars (widgets_test_mainwindow docksRefreshAtPanelRate).
  lay->addWidget(bars_);
  levels_ = new QTableWidget(0, kLevelColumns, this);
  setLevelHeaders(false);
  levels_->verticalHeader()->hide();
  fitLevelColumns(levels_);
  levels_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  levels_->setToolTip(tr("Per level: task rows, rank of the level's Jacobian, the null rank the successive "
                         "projector leaves (3.26), the coupled degree of redundancy dr the thesis counts "
                         "(5.3, 5.8) and the SNS scale s (3.21): a live Table 5.2"));
  // Three levels tall, fixed (more scroll): the dock's height goes to the lines below (the
  // redundancy note, the absolute task's share), not to empty rows, and a new level count
  // does not re-lay out the dock (compare mode: see fillLevels).
  row_height_ = levels_->verticalHeader()->defaultSectionSize();
  levels_->setFixedHeight(levels_->horizontalHeader()->sizeHint().height() + 3 * row_height_ +
                          2 * levels_->frameWidth() + 2);  // fillLevels' least: the first fill keeps it
  lay->addWidget(levels_);
  redundancy_ = new QLabel(this);
  redundancy_->setWordWrap(true);
  redundancy_tip_ = tr("dr = rank P_X of each arm (5.15): the redundancy of the arm's own absolute task; "
                       "coupled dr = n - rank[J_R; J_A]: what the relative and absolute tasks leave together");
  redundancy_->setToolTip(redundancy_tip_);
  // Room for the longest text (per-arm line, coupled dr, the note when they differ), so a
  // changing text does not re-lay out the dock (and repaint the bars) at every tick.
  redundancy_->setMinimumHeight(redundancy_->fontMetrics().lineSpacing() * 5);
  lay->addWidget(redundancy_);
  share_ = new QLabel(this);
  share_->setWordWrap(true);
  share_->setToolTip(quantityInfo(PlotQuantity::AbsoluteShare).equation +
                     tr(". The same quantity can be plotted (Absolute task share)."));
  share_->setFixedHeight(share_->fontMetrics().lineSpacing() * 4);
  lay->addWidget(share_);
  auto* row = new QHBoxLayout;
  direction_ = new QSpinBox(this);
  direction_->setPrefix(tr("direction "));
  direction_->setRange(1, 1);
  direction_->setToolTip(tr("Which basis vector of null(J_R) (SVD) the slider follows"));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(-100, 100);
  slider_->setValue(0);
  slider_->setToolTip(tr("Self-motion: move the arms through null(J_R) with a CLIK correction (4.10); the grasp stays fixed"));
  row->addWidget(direction_);
  row->addWidget(slider_, 1);
  lay->addLayout(row);
  auto* row2 = new QHBoxLayout;
  ghosts_ = new QCheckBox(tr("Ghost arms"), this);
  ghosts_->setChecked(true);
  ghosts_->setToolTip(tr("Draw configurations along the null space of the relative task J_R (4.7)"));
  apply_ = new QPushButton(tr("Use as start"), this);
  apply_->setToolTip(tr("Make the slider's configuration the scene's q0 (undoable; restarts the run)"));
  row2->addWidget(ghosts_);
  row2->addWidget(apply_);
  lay->addLayout(row2);
  motion_label_ = new QLabel(this);
  motion_label_->setWordWrap(true);
  // Two lines' room from the start, the self-motion line's (the first step does not re-lay
  // out the dock).
  motion_label_->setMinimumHeight(motion_label_->fontMetrics().lineSpacing() * 2);
  lay->addWidget(motion_label_);
  lay->addStretch(1);
  connect(slider_, &QSlider::valueChanged, this, &NullSpacePanel::updateSelfMotion);
  connect(direction_, &QSpinBox::valueChanged, this, &NullSpacePanel::updateSelfMotion);
  connect(ghosts_, &QCheckBox::toggled, this, &NullSpacePanel::updateSelfMotion);
  connect(apply_, &QPushButton::clicked, this, [this] {
    if (preview_q_.size() == 0) return;
    Scene s = doc_->scene();
    for (size_t a = 0, i = 0; a < s.arms.size(); ++a)
      for (double& v : s.arms[a].q0) v = preview_q_(static_cast<int>(i++));
    slider_->setValue(0);
    doc_->edit(s, Document::Arms, tr("Self-motion start"));
  });
  // On the 10 Hz panel tick, only when the state changed and the panel is visible: the bars,
  // the table and the ghosts follow the running arms without repainting the dock every frame.
  connect(runner_, &SimRunner::stepped, this, [this] { dirty_ = true; });
  connect(runner_, &SimRunner::panelsDue, this, [this] {
    if (dirty_ && isVisible()) refresh();
  });
  connect(runner_, &SimRunner::sceneRebuilt, this, [this] { refresh(); });
  connect(runner_, &SimRunner::scrubChanged, this, [this] {
    updateShare();
    fillLevels();
  });
  connect(runner_, &SimRunner::comparisonChanged, this, [this] { fillLevels(); });
}

void NullSpacePanel::updateShare() {
  const Simulation* sim = runner_->sim();
  const Sample* x = scrubbedSample(*runner_);
  const bool live = !x;
  if (!x && sim && !sim->samples().empty()) x = &sim->samples().back();
  QString t = x && sim ? absoluteShareText(*x) : QString();
  if (!t.isEmpty())
    // Live, the time is the read-out's (a time here would lag it by up to a panel tick).
    t += live ? tr("\n(live, s = %1)").arg(x->s, 0, 'f', 3)
              : tr("\n(recorded t = %1 s, s = %2)").arg(x->t, 0, 'f', 3).arg(x->s, 0, 'f', 3);
  // A fixed height (four lines of the current font): a text that re-wraps every tick would
  // re-lay out the dock and repaint all of it 10 times a second.
  const int h = share_->fontMetrics().lineSpacing() * 4;
  if (share_->minimumHeight() != h) share_->setFixedHeight(h);
  share_->setText(t);
}

void NullSpacePanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refresh();
}

void NullSpacePanel::refresh() {
  dirty_ = false;
  bars_->update();
  const Simulation* sim = runner_->sim();
  if (!sim) return;
  const StepReport& r = sim->report();
  const Scene& s = doc_->scene();
  fillLevels();
  QStringList red;
  for (int a = 0; a < r.arms && a < static_cast<int>(s.arms.size()); ++a)
    red << tr("%1: n = %2, task rows %3, dr = %4").arg(QString::fromStdString(s.arms[a].name))
               .arg(r.arm[a].n).arg(r.arm[a].task_rows).arg(r.arm[a].dr);
  if (r.arms == 2) red << tr("coupled dr = %1").arg(r.dr_coupled);
  QString text = red.join("; ");
  // The successive null rank and the coupled dr count different things; say so where both show.
  int abs_null = -1;
  for (int k = 0; k < r.levels; ++k)
    if (r.level[k].tasks & (1u << static_cast<int>(TaskType::Absolute))) abs_null = r.level[k].null_rank;
  QString why;
  if (r.arms == 2 && abs_null >= 0 && abs_null != r.dr_coupled) {
    text += tr("\nnull rank %1 vs coupled dr %2: the successive product of projectors is not a projector "
               "(hover for why)").arg(abs_null).arg(r.dr_coupled);
    why = tr("The null rank column is the rank of the product of the projectors (successive form, 3.26), which "
             "is not a projector and passes more directions than the tasks leave free together; coupled dr = "
             "n - rank[J_R; J_A] is what the relative and absolute tasks leave together. The recursive form's "
             "null rank equals it.");
  }
  redundancy_->setToolTip(why.isEmpty() ? redundancy_tip_ : redundancy_tip_ + "\n\n" + why);
  redundancy_->setText(sim->steps() ? text : tr("Step the simulation to fill the table."));
  updateShare();
  updateSelfMotion();
}

QStringList NullSpacePanel::levelColumnTips(bool compare) const {
  const QString null_tip =
      doc_->scene().controller.hierarchy == Hierarchy::Successive
          ? tr("Null rank of the successive projector: the rank of the product P_1 ... P_k of the levels' projectors "
               "down to this one, the form (3.26) this run uses. The product is not a projector: it can pass more "
               "directions than the levels together leave free, so it may exceed dr")
          : tr("Null rank of the augmented projector down to this level (recursive form): the redundancy left; "
               "for task levels it equals dr");
  const QString dr_tip =
      tr("dr: the coupled degree of redundancy the thesis counts after this level (5.3, 5.8): n minus the rank of "
         "the task rows of this and the higher levels together ([J_R; J_A ...]), minus one for each scalar objective "
         "(s* = 1: obstacle, manipulability, mid-range, fault tolerance) and each critical joint");
  return {compare ? tr("Run A (the scene), run B (%1, violet) and B's value minus A's").arg(runner_->labelB())
                  : tr("Priority and the tasks of this level"),
          tr("Task rows of the level's Jacobian"), tr("Rank of the level's Jacobian after the levels above (3.14)"),
          null_tip, dr_tip, tr("SNS task scale factor of this level (3.21): 1 = met in full"),
          tr("The level's task error |J_k dq_k - s_k x_k|_inf (m/s or rad/s)")};
}

void NullSpacePanel::setLevelHeaders(bool compare) {
  // Two-line names: seven columns (compare mode's error needs the room for "-6.35e-17").
  levels_->setHorizontalHeaderLabels(
      compare ? QStringList{tr("Run"), tr("Rows"), tr("Rank"), tr("Null\nrank"), tr("dr"), tr("s"), tr("error")}
              : QStringList{tr("Level"), tr("Rows"), tr("Rank"), tr("Null rank\n(3.26)"), tr("dr\n(5.3)"), tr("s")});
  const QStringList tips = levelColumnTips(compare);
  for (int c = 0; c < levels_->columnCount(); ++c) levels_->horizontalHeaderItem(c)->setToolTip(tips.value(c));
}

void NullSpacePanel::fillLevels() {
  const Simulation* sim = runner_->sim();
  if (!sim) return;
  const Scene& s = doc_->scene();
  // The rows of the instant the timeline shows (the scrubbed sample, else the last step).
  const Sample* xa = scrubbedSample(*runner_);
  const SnsSteps* ea = xa ? runner_->snsAt(xa->t) : runner_->snsLast();
  const Simulation* b = runner_->simB();
  const SnsSteps* eb = nullptr;
  if (b) {
    const Sample* xb = xa ? runner_->sampleB(runner_->scrubIndex()) : nullptr;
    eb = xa ? (xb ? runner_->snsAtB(xb->t) : nullptr) : runner_->snsLastB();
  }
  const int cols = b ? kCompareColumns : kLevelColumns;
  if (levels_->columnCount() != cols) {
    levels_->clearSpans();
    levels_->setRowCount(0);
    levels_->setColumnCount(cols);
    setLevelHeaders(b != nullptr);
    // Compare mode: numbers sized to their text, the error (the longest) takes the rest; the
    // title rows span. Else as in the constructor (fitLevelColumns).
    // The Run column is as wide as its own words: sized to contents it would take the
    // spanning titles' width.
    if (!b) fitLevelColumns(levels_);
    for (int c = 0; b && c < cols; ++c)
      levels_->horizontalHeader()->setSectionResizeMode(
          c, c == cols - 1 ? QHeaderView::Stretch : c == 0 ? QHeaderView::Fixed : QHeaderView::ResizeToContents);
    if (b) {
      const QFontMetrics fm(levels_->font());
      int run_w = levels_->horizontalHeader()->fontMetrics().horizontalAdvance(tr("Run"));
      for (const QString& t : {tr("A"), tr("B"), tr("B - A")}) run_w = std::max(run_w, fm.horizontalAdvance(t));
      levels_->setColumnWidth(0, run_w + 14);
    }
    // Compare mode stacks A, B and B - A under each level, so rows are compact.
    levels_->verticalHeader()->setDefaultSectionSize(b ? levels_->fontMetrics().height() + 6 : row_height_);
  }
  // Levels are matched by priority: a comparison may drop a level (a task off) or add one.
  struct Line {
    const LevelRow* a = nullptr;
    const LevelRow* b = nullptr;
  };
  std::vector<Line> lines;
  if (ea)
    for (const LevelRow& L : ea->level_rows) lines.push_back({&L, nullptr});
  if (eb)
    for (const LevelRow& L : eb->level_rows) {
      auto it = std::find_if(lines.begin(), lines.end(), [&](const Line& l) { return l.a && l.a->priority == L.priority; });
      if (it != lines.end()) it->b = &L;
      else lines.push_back({nullptr, &L});
    }
  if (b) levels_->clearSpans();  // the level titles' spans are set again below
  const int rows_before = levels_->rowCount();
  const double k_a = ea ? ea->k_a : 0;
  const QStringList tips = levelColumnTips(b != nullptr);
  for (int c = 0; c < cols; ++c)  // the hierarchy (and so the null rank's meaning) may have changed
    if (levels_->horizontalHeaderItem(c)->toolTip() != tips[c]) levels_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  const QString tip_rank = tips[2], tip_null = tips[kNullRankColumn], tip_dr = tips[kDrColumn], tip_s = tips[kScaleColumn];
  // One table row: its cells from column 0, its colour; every property set, as rows are reused.
  int row = 0;
  auto put = [&](const QStringList& cells, const QStringList& tips, const QColor& colour, bool bold) {
    if (levels_->rowCount() <= row) levels_->setRowCount(row + 1);
    for (int c = 0; c < cols; ++c) {
      auto* it = levels_->item(row, c);
      if (!it) levels_->setItem(row, c, it = new QTableWidgetItem);
      it->setText(cells.value(c));
      it->setToolTip(tips.value(c));
      it->setForeground(colour);
      QFont f = levels_->font();
      f.setBold(bold);
      it->setFont(f);
    }
    ++row;
  };
  // A joint-space level (obstacle gradient 5.6, joint limits 5.9) adds a joint velocity, not
  // task rows: say so instead of a bare 0 next to a k_a that is not 0.
  auto rowsText = [&](const LevelRow& L) {
    if (L.rows) return QString::number(L.rows);
    return (L.tasks & (1u << static_cast<int>(TaskType::Obstacle))) ? tr("0 (joint space, k_a = %1)").arg(k_a, 0, 'g', 3)
                                                                    : tr("0 (joint space)");
  };
  auto rowsTip = [&](const LevelRow& L) {
    if (L.rows) return tr("Task rows of the level's Jacobian");
    if (L.tasks & (1u << static_cast<int>(TaskType::Obstacle)))
      return tr("The obstacle objective adds the joint velocity k_a J_p^T n (5.6) at this level: no task rows. "
                "k_a = (1 - d/d_T) k falls to 0 at d_T and is %1 now").arg(k_a, 0, 'g', 3);
    return tr("A joint-space objective (joint limits 5.9-5.11, manipulability): a joint velocity, no task rows");
  };
  auto err = [](double v) { return QString::number(v, 'g', 3); };
  auto values = [&](const LevelRow& L) {
    return QStringList{QString::number(L.rows), QString::number(L.rank), QString::number(L.null_rank),
                       QString::number(L.dr), QString::number(L.s, 'f', 3), err(L.task_error)};
  };
  const QString tip_level = tr("Priority and the tasks of this level");
  for (const Line& l : lines) {
    const LevelRow* A = l.a;
    const LevelRow* B = l.b;
    if (!b) {
      put({QString("%1: %2").arg(A->priority).arg(levelTaskNames(s, A->tasks)), rowsText(*A), QString::number(A->rank),
           QString::number(A->null_rank), QString::number(A->dr), QString::number(A->s, 'f', 3)},
          {tip_level, rowsTip(*A), tip_rank, tip_null, tip_dr, tip_s}, palette().color(QPalette::Text), false);
      continue;
    }
    // Compare mode: the level's name across the table, then a row per run and B - A, so each
    // column holds one quantity and fits the dock.
    const LevelRow& N = A ? *A : *B;
    QString title = QString("%1: %2").arg(N.priority).arg(levelTaskNames(A ? s : b->scene(), N.tasks));
    QStringList notes;  // short: the title has the table's width only
    if (!N.rows)
      notes << ((N.tasks & (1u << static_cast<int>(TaskType::Obstacle))) ? tr("k_a = %1").arg(k_a, 0, 'g', 3)
                                                                         : tr("joint space"));
    if (!A || !B) notes << (A ? tr("A only") : tr("B only"));
    if (!notes.isEmpty()) title += QString(" (%1)").arg(notes.join("; "));
    put({title}, {tip_level}, palette().color(QPalette::Text), true);
    levels_->setSpan(row - 1, 0, 1, cols);  // once the row exists
    const QStringList run_tips{QString(), rowsTip(N), tip_rank, tip_null, tip_dr, tip_s, tips[6]};
    if (A) put(QStringList{tr("A")} + values(*A), run_tips, palette().color(QPalette::Text), false);
    if (B) put(QStringList{tr("B")} + values(*B), run_tips, QColor(kRunBColor.rgb()), false);
    if (A && B)
      put({tr("B - A"), QString::number(B->rows - A->rows), QString::number(B->rank - A->rank),
           QString::number(B->null_rank - A->null_rank), QString::number(B->dr - A->dr), QString::number(B->s - A->s, 'f', 3),
           err(B->task_error - A->task_error)},
          QStringList(cols, tr("B's value minus A's at the same instant")), QColor(110, 110, 110), false);
  }
  levels_->setRowCount(row);
  // Compare mode: tall enough for three levels of four rows (more scroll); else four levels.
  // Else the levels' rows, each as tall as its wrapped text (a joint-space level's note takes
  // three lines in the 1280x800 dock and was cut at two), at least three rows' room.
  int rows_h = 0;
  if (!b) {
    levels_->resizeRowsToContents();
    for (int r = 0; r < row; ++r) rows_h += levels_->rowHeight(r);
  }
  const int shown = b ? std::clamp(row, 4, 12) : 0;
  const int h = levels_->horizontalHeader()->sizeHint().height() +
                std::max(shown * levels_->verticalHeader()->defaultSectionSize(), b ? 0 : std::max(rows_h, 3 * row_height_)) +
                2 * levels_->frameWidth() + 2;
  // With the same rows the table only grows: a note that wraps to one line less as k_a
  // changes would re-lay out the dock (and repaint its bars) at every tick.
  if (levels_->maximumHeight() != h && !(row == rows_before && h < levels_->maximumHeight())) levels_->setFixedHeight(h);
}

void NullSpacePanel::updateSelfMotion() {
  const Simulation* sim = runner_->sim();
  const Scene& s = doc_->scene();
  preview_q_.resize(0);
  if (!sim || !s.dualArm()) {
    motion_label_->setText(tr("Self-motion of the grasp needs two arms."));
    slider_->setEnabled(false);
    view_->setGhosts({}, std::nullopt);
    return;
  }
  slider_->setEnabled(true);
  const VecN q = sim->q();
  const Pose rel = relativePoseAt(s, q.data());  // hold the grasp as it is now
  std::vector<VecN> ghosts;
  int dim = 0;
  if (ghosts_->isChecked()) {
    for (double a : {-0.6, 0.6}) {
      const SelfMotion m = selfMotion(s, q, rel, direction_->value() - 1, a, 0.05);
      dim = m.null_dim;
      if (m.ok) ghosts.push_back(m.q);
    }
  }
  std::optional<VecN> preview;
  const double amount = slider_->value() / 100.0 * 1.5;
  if (slider_->value() != 0) {
    const SelfMotion m = selfMotion(s, q, rel, direction_->value() - 1, amount, 0.02);
    dim = m.null_dim;
    if (m.ok) {
      preview = m.q;
      preview_q_ = m.q;
      preview_err_ = m.rel_pos_error;
    }
    motion_label_->setText(tr("dim null(J_R) = %1; slider %2 rad along direction %3: grasp error %4 m, %5 rad%6")
                               .arg(m.null_dim).arg(amount, 0, 'f', 2).arg(direction_->value())
                               .arg(m.rel_pos_error, 0, 'e', 1).arg(m.rel_ori_error, 0, 'e', 1)
                               .arg(m.ok ? QString() : tr(" (stopped: singular or diverged)")));
  } else {
    if (dim == 0) dim = selfMotion(s, q, rel, 0, 0.0).null_dim;
    motion_label_->setText(tr("dim null(J_R) = %1: move the slider to slide the arms through it").arg(dim));
  }
  if (direction_->maximum() != std::max(1, dim)) direction_->setRange(1, std::max(1, dim));  // setRange relayouts
  apply_->setEnabled(preview.has_value());
  view_->setGhosts(std::move(ghosts), std::move(preview));
}

}  // namespace dal
