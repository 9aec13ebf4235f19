#include "widgets/panels.h"

#include "core/io/claims.h"

#include <QDesktopServices>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <algorithm>
#include <QPainter>
#include <QRegularExpression>
#include <QStyle>
#include <QTextDocumentFragment>
#include <QUrl>
#include <QVBoxLayout>

#include "core/control/null_space.h"
#include "core/control/task_table.h"
#include "core/io/data_dirs.h"
#include "core/io/scene_io.h"
#include "core/io/exercise.h"
#include "widgets/quantities.h"
#include "widgets/readout.h"
#include "widgets/scene_view.h"

namespace dal {

namespace {
QString fromView(std::string_view v) { return QString::fromUtf8(v.data(), static_cast<qsizetype>(v.size())); }
}  // namespace

QString taskName(TaskType t) { return fromView(taskKind(t).label); }

QString levelTaskNames(const Scene& s, unsigned tasks) {
  QStringList names;
  for (const TaskSpec& t : s.tasks)
    if (tasks & (1u << static_cast<int>(t.type))) names << taskName(t.type);
  names.removeDuplicates();
  return names.join(", ");
}

namespace {
QString taskEquation(TaskType t) { return fromView(taskKind(t).equation); }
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

// ---------------------------------------------------------------- TaskPanel
TaskPanel::TaskPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* lay = new QVBoxLayout(this);
  table_ = new QTableWidget(0, 4, this);
  table_->setHorizontalHeaderLabels({tr("On"), tr("Task"), tr("Priority"), tr("Gain")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setToolTip(tr("The task stack: levels are combined by successive projection (3.26, 4.15) or "
                        "the recursive form; 1 = highest priority, equal numbers share a level."));
  lay->addWidget(table_);
  auto* row = new QHBoxLayout;
  auto* up = new QPushButton(tr("Priority up"), this);
  auto* down = new QPushButton(tr("Priority down"), this);
  up->setToolTip(tr("Raise the selected task one level: its null-space projector (3.14) then constrains the others"));
  down->setToolTip(tr("Lower the selected task one level: it acts only in the null space of the levels above (3.26)"));
  row->addWidget(up);
  row->addWidget(down);
  lay->addLayout(row);
  connect(up, &QPushButton::clicked, this, [this] { movePriority(table_->currentRow(), -1); });
  connect(down, &QPushButton::clicked, this, [this] { movePriority(table_->currentRow(), +1); });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w & (Document::Tasks | Document::Target)) rebuild();
  });
  rebuild();
}

int TaskPanel::preferredHeight() const {
  int rows = 0;
  for (int r = 0; r < table_->rowCount(); ++r) rows += table_->rowHeight(r);
  // The table's frame and header, the buttons and margins as laid out now, and every row.
  return height() - table_->viewport()->height() + rows;
}

void TaskPanel::rebuild() {
  building_ = true;
  const Scene& s = doc_->scene();
  const int cur = table_->currentRow();
  table_->setRowCount(static_cast<int>(s.tasks.size()));
  for (int i = 0; i < static_cast<int>(s.tasks.size()); ++i) {
    const TaskSpec& t = s.tasks[i];
    auto* on = new QCheckBox;
    on->setChecked(t.enabled);
    on->setToolTip(tr("Enable or disable this task live"));
    connect(on, &QCheckBox::toggled, this, [this, i](bool v) { setEnabled(i, v); });
    table_->setCellWidget(i, 0, on);
    auto* name = new QTableWidgetItem(taskName(t.type));
    name->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    name->setToolTip(taskEquation(t.type));
    table_->setItem(i, 1, name);
    auto* pr = new QSpinBox;
    pr->setRange(1, kMaxLevels);
    pr->setValue(t.priority);
    pr->setToolTip(tr("Priority level (1 = highest; equal numbers share a level)"));
    connect(pr, &QSpinBox::valueChanged, this, [this, i](int v) {
      if (building_) return;
      Scene s = doc_->scene();
      s.tasks[i].priority = v;
      doc_->edit(s, Document::Tasks, tr("Change priority"));
    });
    table_->setCellWidget(i, 2, pr);
    auto* g = new QDoubleSpinBox;
    g->setRange(0, 1000);
    g->setDecimals(3);
    g->setValue(t.gain);
    g->setToolTip(tr("Gain of the task: %1").arg(taskEquation(t.type)));
    connect(g, &QDoubleSpinBox::valueChanged, this, [this, i](double v) {
      if (building_) return;
      Scene s = doc_->scene();
      s.tasks[i].gain = v;
      doc_->edit(s, Document::Tasks, tr("Change gain"));
    });
    table_->setCellWidget(i, 3, g);
  }
  if (cur >= 0 && cur < table_->rowCount()) table_->selectRow(cur);
  building_ = false;
}

void TaskPanel::movePriority(int row, int delta) {
  const Scene& cur = doc_->scene();
  if (row < 0 || row >= static_cast<int>(cur.tasks.size())) return;
  Scene s = cur;
  const int p = std::clamp(s.tasks[row].priority + delta, 1, kMaxLevels);
  if (p == s.tasks[row].priority) return;
  s.tasks[row].priority = p;
  doc_->edit(s, Document::Tasks, delta < 0 ? tr("Raise priority") : tr("Lower priority"));
  table_->selectRow(row);
}

void TaskPanel::setEnabled(int row, bool on) {
  if (building_) return;
  Scene s = doc_->scene();
  if (row < 0 || row >= static_cast<int>(s.tasks.size()) || s.tasks[row].enabled == on) return;
  s.tasks[row].enabled = on;
  doc_->edit(s, Document::Tasks, on ? tr("Enable task") : tr("Disable task"));
}

// ---------------------------------------------------------------- ControllerPanel
ControllerPanel::ControllerPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* f = new QFormLayout(this);
  // A row too long for the dock puts its field under its label: the dock stays at its width
  // and every choice reads whole (issue 24.3).
  f->setRowWrapPolicy(QFormLayout::WrapLongRows);
  solver_ = new QComboBox(this);
  solver_->addItems({tr("Pseudo-inverse"), tr("Damped least squares"), tr("SNS")});
  solver_->setToolTip(tr("Inverse used at every level: J^+ (3.10), DLS J^T(JJ^T+k^2 I)^-1 (3.11), "
                         "or saturation in the null space with task scaling (3.21, 6.16-6.19)"));
  damping_ = new QDoubleSpinBox(this);
  damping_->setRange(0, 1);
  damping_->setDecimals(4);
  damping_->setSingleStep(0.005);
  damping_->setToolTip(tr("DLS damping k (3.11)"));
  rank_tol_ = new QDoubleSpinBox(this);
  rank_tol_->setRange(1e-12, 1e-1);
  rank_tol_->setDecimals(12);
  rank_tol_->setToolTip(tr("Singular values below this are zero in J^+ (3.10) and in the ranks of Table 5.2"));
  pseudo_inverse_ = new QComboBox(this);
  pseudo_inverse_->addItems({tr("Filtered (damped near singularities)"), tr("Moore-Penrose (plain)")});
  pseudo_inverse_->setToolTip(
      tr("Which pseudo-inverse (3.10) the pseudo-inverse and SNS solvers use at each level. "
         "Filtered (default): J^# = J^T (J J^T + lambda^2 I)^-1 with lambda^2 = (1 - (sigma_min / sigma_0)^2) "
         "lambda_max^2 when sigma_min < sigma_0, plain J^+ above it; |J^#| stays at most 1 / sigma_0 (for lambda_max >= sigma_0, as by default). "
         "It is the default because a target dragged into a singularity must not command unbounded rates. "
         "Moore-Penrose: J^+ = V S^+ U^T, singular values <= max(m, n) eps sigma_max counted as zero, as "
         "numerical libraries do; |J^+| = 1 / sigma_min grows without bound near a singularity"));
  filter_threshold_ = new QDoubleSpinBox(this);
  filter_threshold_->setRange(0, 1);
  filter_threshold_->setDecimals(4);
  filter_threshold_->setSingleStep(0.005);
  filter_threshold_->setToolTip(tr("Filtered pseudo-inverse: sigma_0, the smallest singular value below which "
                                   "damping acts (default 0.04; 0 switches the filter off)"));
  filter_damping_ = new QDoubleSpinBox(this);
  filter_damping_->setRange(1e-4, 1);
  filter_damping_->setDecimals(4);
  filter_damping_->setSingleStep(0.005);
  filter_damping_->setToolTip(tr("Filtered pseudo-inverse: lambda_max, the damping reached at sigma_min = 0 "
                                 "(default 0.05)"));
  time_law_ = new QComboBox(this);
  time_law_->addItems({tr("Clock: path at t"), tr("Scaled: path at tau, tau' = s")});
  time_law_->setToolTip(
      tr("Time at which the path p_d, xdot_d is evaluated when SNS scales the absolute task (3.21, 6.16). "
         "Clock (default): p_d(t); the thesis's figures are against t and (6.16) states no time law, so a "
         "scaled run falls behind and catches up through the feedback K e. Scaled: p_d(tau) with tau(0) = 0 "
         "and dtau/dt = s of the path's level (Flacco's SNS): the path waits for the arm. The run's "
         "duration stays in clock time"));
  hierarchy_ = new QComboBox(this);
  hierarchy_->addItems({tr("Successive (thesis)"), tr("Recursive (augmented)")});
  hierarchy_->setToolTip(tr("Successive projection of the thesis (3.26, 4.15, 5.12) or the strict "
                            "recursive form with augmented projectors: each lower task through N([J_R; J_A 0]) "
                            "of all tasks above, the Siciliano-Slotine form, not the thesis's (it has no strict form)"));
  wrench_ = new QComboBox(this);
  wrench_->addItems({tr("Exact psi"), tr("Identity")});
  wrench_->setToolTip(tr("Wrench term psi of the relative Jacobian (4.8), or its identity approximation"));
  supervisor_ = new QCheckBox(tr("Supervisor"), this);  // tooltip names the reading (rebuild)
  budget_ = new QComboBox(this);
  budget_->addItems({tr("Instant (5.17 as printed)"), tr("Sticky (until hand-back)")});
  budget_->setToolTip(tr("Which critical joints count against rank P_X (5.17). Instant: the joints "
                         "critical now, as printed. Sticky: a joint keeps its place from its first "
                         "critical step until hand-back frees it"));
  limit_form_ = new QComboBox(this);
  limit_form_->addItems({tr("Rows: C + B P_AB (printed)"), tr("Columns: P_AB B + C (text)")});
  limit_form_->setToolTip(tr("How B and C of (5.16) change P_AB for a raised joint: its row, as the "
                             "equation is printed, or its column, as the text says"));
  hand_back_ = new QCheckBox(tr("Hand back priority"), this);
  hand_back_->setToolTip(tr("Extension: a joint no longer critical returns to its level (time-variant B/C, 5.17)"));
  redundancy_ = new QComboBox(this);
  redundancy_->addItems({tr("Per arm (dr)"), tr("Coupled")});
  redundancy_->setToolTip(tr("How the supervisor counts remaining redundancy: per arm dr = rank P_X (5.15) or coupled"));
  composition_ = new QComboBox(this);
  composition_->setObjectName("snsComposition");
  composition_->addItems({tr("Exact levels"), tr("(6.16) as printed")});
  composition_->setToolTip(
      tr("How the SNS composes the stack, two readings of (6.16).\n"
         "Exact levels (default): dq = dq_N + v_1 + P_1 (v_2 + ...), v_k = (J_k W)^+ (s_k x_k - J_k dq_N): "
         "every level has its own scale s_k and makes up for the saturated joints itself, so each level "
         "the SNS keeps is met exactly; the relative task comes first and the path is scaled only as "
         "much as the bounds need.\n"
         "As printed: dq = (J_R W)^+ s x_R + P*_R ([J_A W 0]^+ x_A + P*_ab (q_H + q_f)), "
         "P* = I - (J W)^+ J (6.18, 6.19): one scale s on x_R; x_A and the saturated joints' q_f pass "
         "through P*_R and P*_ab, so the absolute level is neither scaled nor exact while a joint is "
         "saturated. Successive form only."));
  fault_gain_off_ = new QCheckBox(tr("k_q off after a fault"), this);
  fault_gain_off_->setToolTip(tr("Switch the fault-tolerance gain off once a fault is active (section 6.4)"));
  solver_->setObjectName("solver");
  pseudo_inverse_->setObjectName("pseudo_inverse");
  time_law_->setObjectName("time_law");
  hierarchy_->setObjectName("hierarchy");
  redundancy_->setObjectName("redundancy");
  f->addRow(tr("Solver"), solver_);
  f->addRow(tr("Damping k"), damping_);
  f->addRow(tr("Rank tolerance"), rank_tol_);
  f->addRow(tr("Pseudo-inverse"), pseudo_inverse_);
  f->addRow(tr("Filter sigma_0"), filter_threshold_);
  f->addRow(tr("Filter lambda_max"), filter_damping_);
  f->addRow(tr("Time law"), time_law_);
  f->addRow(tr("Hierarchy"), hierarchy_);
  f->addRow(tr("Wrench"), wrench_);
  f->addRow(supervisor_);
  f->addRow(tr("Budget"), budget_);
  f->addRow(tr("(5.16) form"), limit_form_);
  f->addRow(hand_back_);
  f->addRow(tr("Redundancy"), redundancy_);
  f->addRow(fault_gain_off_);
  f->addRow(tr("SNS (6.16)"), composition_);
  for (int a = 0; a < 2; ++a) {
    orient_[a] = new QComboBox(this);
    orient_[a]->addItems({tr("free"), tr("specified")});
    orient_[a]->setToolTip(tr("End-effector orientation specified (task rows include it) or free: "
                              "functional redundancy (section 2.3)"));
    orient_label_[a] = new QLabel(this);
    f->addRow(orient_label_[a], orient_[a]);
    connect(orient_[a], &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change orientation")); });
  }
  connect(solver_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change solver")); });
  connect(pseudo_inverse_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change pseudo-inverse")); });
  connect(time_law_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change time law")); });
  connect(filter_threshold_, &QDoubleSpinBox::valueChanged, this, [this] { commit(tr("Change filter threshold")); });
  connect(filter_damping_, &QDoubleSpinBox::valueChanged, this, [this] { commit(tr("Change filter damping")); });
  connect(hierarchy_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change hierarchy")); });
  connect(wrench_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change wrench")); });
  connect(redundancy_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change redundancy")); });
  connect(budget_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change supervisor budget")); });
  connect(limit_form_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change (5.16) form")); });
  connect(damping_, &QDoubleSpinBox::valueChanged, this, [this] { commit(tr("Change damping")); });
  connect(rank_tol_, &QDoubleSpinBox::valueChanged, this, [this] { commit(tr("Change rank tolerance")); });
  connect(supervisor_, &QCheckBox::toggled, this, [this] { commit(tr("Toggle supervisor")); });
  connect(hand_back_, &QCheckBox::toggled, this, [this] { commit(tr("Toggle hand-back")); });
  connect(fault_gain_off_, &QCheckBox::toggled, this, [this] { commit(tr("Toggle fault gain")); });
  connect(composition_, &QComboBox::currentIndexChanged, this, [this] { commit(tr("Change SNS composition")); });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w & Document::Controller) rebuild();
  });
  rebuild();
}

void ControllerPanel::rebuild() {
  building_ = true;
  const Scene& s = doc_->scene();
  const ControllerSpec& c = s.controller;
  solver_->setCurrentIndex(static_cast<int>(c.solver));
  damping_->setValue(c.damping);
  rank_tol_->setValue(c.rank_tolerance);
  pseudo_inverse_->setCurrentIndex(static_cast<int>(c.pseudo_inverse));
  filter_threshold_->setValue(c.filter_threshold);
  filter_damping_->setValue(c.filter_damping);
  time_law_->setCurrentIndex(static_cast<int>(c.time_law));
  hierarchy_->setCurrentIndex(static_cast<int>(c.hierarchy));
  wrench_->setCurrentIndex(static_cast<int>(c.wrench));
  supervisor_->setChecked(c.supervisor);
  hand_back_->setChecked(c.hand_back);
  redundancy_->setCurrentIndex(static_cast<int>(c.redundancy));
  budget_->setCurrentIndex(static_cast<int>(c.budget));
  limit_form_->setCurrentIndex(static_cast<int>(c.limit_form));
  supervisor_->setToolTip(
      tr("Raise the critical joint that finds no redundancy left to the absolute level (5.16-5.17). "
         "Reading in use: %1 budget (%2), %3 form (%4)%5")
          .arg(c.budget == Budget::Instant ? tr("instant") : tr("sticky"),
               c.budget == Budget::Instant ? tr("the joints critical now count against rank P_X, as printed")
                                           : tr("a joint keeps its place once critical, until hand-back"),
               c.limit_form == LimitForm::Rows ? tr("rows") : tr("columns"),
               c.limit_form == LimitForm::Rows ? tr("C + B P_AB, as printed") : tr("P_AB B + C, as the text says"),
               c.hand_back ? tr(", hand-back on") : QString()));
  fault_gain_off_->setChecked(c.fault_gain_off);
  composition_->setCurrentIndex(static_cast<int>(c.sns_composition));
  composition_->setEnabled(c.solver == Solver::SNS && c.hierarchy == Hierarchy::Successive);
  for (int a = 0; a < 2; ++a) {
    const bool has = a < static_cast<int>(s.arms.size());
    orient_[a]->setVisible(has);
    orient_label_[a]->setVisible(has);
    if (has) {
      orient_label_[a]->setText(tr("Arm %1 orientation").arg(QString::fromStdString(s.arms[a].name)));
      orient_[a]->setCurrentIndex(s.arms[a].orientation_specified ? 1 : 0);
    }
  }
  building_ = false;
}

void ControllerPanel::commit(const QString& what) {
  if (building_) return;
  Scene s = doc_->scene();
  ControllerSpec& c = s.controller;
  c.solver = static_cast<Solver>(solver_->currentIndex());
  c.damping = damping_->value();
  c.rank_tolerance = rank_tol_->value();
  c.pseudo_inverse = static_cast<PseudoInverse>(pseudo_inverse_->currentIndex());
  c.time_law = static_cast<TimeLaw>(time_law_->currentIndex());
  // The filter's boxes show 4 decimals (as QDoubleSpinBox rounds): a scene value they cannot
  // show is kept unless the box itself was changed.
  const auto take = [](const QDoubleSpinBox* box, double& v) {
    if (box->value() != QString::number(v, 'f', box->decimals()).toDouble()) v = box->value();
  };
  take(filter_threshold_, c.filter_threshold);
  take(filter_damping_, c.filter_damping);
  c.hierarchy = static_cast<Hierarchy>(hierarchy_->currentIndex());
  c.wrench = static_cast<Wrench>(wrench_->currentIndex());
  c.supervisor = supervisor_->isChecked();
  c.hand_back = hand_back_->isChecked();
  c.redundancy = static_cast<Redundancy>(redundancy_->currentIndex());
  c.budget = static_cast<Budget>(budget_->currentIndex());
  c.limit_form = static_cast<LimitForm>(limit_form_->currentIndex());
  c.fault_gain_off = fault_gain_off_->isChecked();
  c.sns_composition = static_cast<SnsComposition>(composition_->currentIndex());
  for (size_t a = 0; a < s.arms.size() && a < 2; ++a) s.arms[a].orientation_specified = orient_[a]->currentIndex() == 1;
  if (s == doc_->scene()) return;
  doc_->edit(s, Document::Controller, what);
}

// ---------------------------------------------------------------- FaultPanel
FaultPanel::FaultPanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* f = new QFormLayout(this);
  f->setRowWrapPolicy(QFormLayout::WrapLongRows);  // as the controller's
  arm_ = new QComboBox(this);
  arm_->setToolTip(tr("Arm of the faulty joint"));
  joint_ = new QSpinBox(this);
  joint_->setToolTip(tr("Joint index (1 = nearest the base)"));
  kind_ = new QComboBox(this);
  kind_->addItems({tr("Partial loss of torque (PLJTF)"), tr("Locked joint")});
  kind_->setToolTip(tr("PLJTF shrinks the joint's velocity bound; a locked joint gets bound 0 (section 6.4, 6.16-6.19)"));
  reduction_ = new QDoubleSpinBox(this);
  reduction_->setRange(0, 100);
  reduction_->setSuffix(" %");
  reduction_->setValue(50);
  reduction_->setToolTip(tr("Fraction of the velocity bound lost: |dq_i| <= (1 - r) V_i (PLJTF, section 6.4)"));
  now_ = new QCheckBox(tr("Now"), this);
  now_->setChecked(true);
  now_->setToolTip(tr("Inject at the current time, or schedule at the time below"));
  time_ = new QDoubleSpinBox(this);
  time_->setRange(0, 1e5);
  time_->setSuffix(" s");
  time_->setToolTip(tr("Scene time at which the fault occurs"));
  auto* inject = new QPushButton(tr("Inject fault"), this);
  inject->setToolTip(tr("Add the fault: the SNS bounds (6.16-6.19) shrink from its time on"));
  auto* clear = new QPushButton(tr("Clear faults"), this);
  clear->setToolTip(tr("Remove every fault (undoable)"));
  list_ = new QListWidget(this);
  list_->setToolTip(tr("Faults of the scene; active ones are marked"));
  f->addRow(tr("Arm"), arm_);
  f->addRow(tr("Joint"), joint_);
  f->addRow(tr("Kind"), kind_);
  f->addRow(tr("Bound lost"), reduction_);
  f->addRow(now_, time_);
  auto* row = new QHBoxLayout;
  row->addWidget(inject);
  row->addWidget(clear);
  f->addRow(row);
  f->addRow(list_);
  connect(now_, &QCheckBox::toggled, time_, [this](bool on) { time_->setEnabled(!on); });
  time_->setEnabled(false);
  connect(kind_, &QComboBox::currentIndexChanged, this, [this](int k) { reduction_->setEnabled(k == 0); });
  connect(arm_, &QComboBox::currentIndexChanged, this, [this](int a) {
    const Scene& s = doc_->scene();
    if (a >= 0 && a < static_cast<int>(s.arms.size())) joint_->setRange(1, s.arms[a].model.dof());
  });
  connect(inject, &QPushButton::clicked, this, &FaultPanel::inject);
  connect(clear, &QPushButton::clicked, runner_, &SimRunner::clearFaults);
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) rebuild();
    refreshStatus();
  });
  // The [active] marks follow the run on the 10 Hz panel tick, and only while the list can
  // be seen: a widget changing on every step would repaint its dock on every frame.
  connect(runner_, &SimRunner::stepped, this, [this] { dirty_ = true; });
  connect(runner_, &SimRunner::panelsDue, this, [this] {
    if (dirty_ && isVisible()) refreshStatus();
  });
  rebuild();
}

void FaultPanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refreshStatus();
}

void FaultPanel::rebuild() {
  const Scene& s = doc_->scene();
  arm_->clear();
  for (const ArmSpec& a : s.arms) arm_->addItem(QString::fromStdString(a.name));
  refreshStatus();
}

void FaultPanel::refreshStatus() {
  dirty_ = false;
  const Scene& s = doc_->scene();
  const Simulation* sim = runner_->sim();
  const double t = sim ? sim->t() : 0;
  if (list_->count() != static_cast<int>(s.faults.size())) list_->clear();
  for (size_t i = 0; i < s.faults.size(); ++i) {
    const FaultSpec& f = s.faults[i];
    const QString name = f.arm < static_cast<int>(s.arms.size()) ? QString::fromStdString(s.arms[f.arm].name) : "?";
    const QString text = QString("%1%2 %3 at %4 s%5")
                             .arg(name).arg(f.joint + 1)
                             .arg(f.kind == FaultSpec::Kind::Locked ? tr("locked") : tr("PLJTF %1 %").arg(f.reduction * 100, 0, 'f', 0))
                             .arg(f.time, 0, 'f', 2)
                             .arg(f.time <= t + 1e-12 ? tr("  [active]") : QString());
    if (static_cast<int>(i) < list_->count())
      list_->item(static_cast<int>(i))->setText(text);
    else
      list_->addItem(text);
  }
}

void FaultPanel::inject() {
  FaultSpec f;
  f.arm = std::max(0, arm_->currentIndex());
  f.joint = joint_->value() - 1;
  f.kind = kind_->currentIndex() == 1 ? FaultSpec::Kind::Locked : FaultSpec::Kind::PLJTF;
  f.reduction = reduction_->value() / 100.0;
  f.time = now_->isChecked() ? 0.0 : time_->value();
  runner_->injectFault(f);
}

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

// ---------------------------------------------------------------- LessonPanel
LessonPanel::LessonPanel(Document* doc, QWidget* parent) : QTextBrowser(parent), doc_(doc) {
  setOpenExternalLinks(true);
  // The lesson's comparisons open compare mode with one click (compare:N links).
  setOpenLinks(false);
  connect(this, &QTextBrowser::anchorClicked, this, [this](const QUrl& u) {
    if (u.scheme() == "compare") emit compareRequested(u.path().toInt());
    else if (u.scheme() == "sweep") emit sweepRequested(u.path().toInt());
    else if (u.scheme() == "scene") emit sceneRequested(u.path());
    else if (u.scheme() == "time") emit timeRequested(u.path().toDouble());
    else if (u.scheme() == "http" || u.scheme() == "https") QDesktopServices::openUrl(u);
  });
  setToolTip(tr("What this scene shows, the equations behind it, and what to try"));
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) load();
  });
  load();
}

QString LessonPanel::lessonsDir() { return QString::fromStdString(dal::lessonsDir()); }

namespace {
/// The lesson's times as time: links: "t = 2.5 s" whole, and the time after at / from /
/// after / until / to ("at 24.27 s", "from about 50 s"). Not inside code spans or links.
QString linkTimes(const QString& md) {
  static const QRegularExpression time(
      "(`[^`]*`|\\[[^\\]]*\\]\\([^)]*\\))"                                     // code span or link: kept
      "|(?<![\\w.])(t = )(\\d+(?:\\.\\d+)?)( s)\\b"                          // t = 2.5 s
      "|\\b((?:at|from|after|until|to) (?:about )?)(\\d+(?:\\.\\d+)?)( s)\\b");  // at 24.27 s
  QString out;
  qsizetype last = 0;
  for (auto it = time.globalMatch(md); it.hasNext();) {
    const QRegularExpressionMatch m = it.next();
    out += md.mid(last, m.capturedStart() - last);
    last = m.capturedEnd();
    if (m.capturedLength(1)) out += m.captured(1);
    else if (m.capturedLength(3))
      out += QString("[%1%2%3](time:%2)").arg(m.captured(2), m.captured(3), m.captured(4));
    else
      out += QString("%1[%2%3](time:%2)").arg(m.captured(5), m.captured(6), m.captured(7));
  }
  return out + md.mid(last);
}
}  // namespace


void LessonPanel::load() {
  const Scene& s = doc_->scene();
  // A lesson named after the scene itself, else the scene's lesson id (shared by variants).
  const QString file = QString::fromStdString(lessonPath(s));
  // The scene's own comparisons, each a link that runs it beside this one (issue 15).
  QString compare;
  if (!s.comparisons.empty()) {
    compare = "\n\n## " + tr("Compare") + "\n\n" +
              tr("Run a variant of this scene beside it, in lockstep (Simulation > Compare with):") + "\n";
    for (size_t i = 0; i < s.comparisons.size(); ++i) {
      const Comparison& k = s.comparisons[i];
      if (const std::string why = comparisonProblem(s, k); !why.empty()) {  // kept, cannot run
        compare += QString("\n- %1 (%2): ").arg(QString::fromStdString(k.label), QString::fromStdString(overridesLabel(k.set))) +
                   tr("cannot run on this scene: %1").arg(QString::fromStdString(why));
        continue;
      }
      compare += QString("\n- [%1](compare:%2) (%3)")
                     .arg(QString::fromStdString(k.label))
                     .arg(i)
                     .arg(QString::fromStdString(overridesLabel(k.set)));
    }
  }
  // The scene's suggested sweeps (issue 23): one click runs one in Simulation > Sweep.
  if (!s.sweeps.empty()) {
    compare += "\n\n## " + tr("Sweep") + "\n\n" +
               tr("Run the scene for every listed value, in parallel, and plot the result (Simulation > Sweep):") +
               "\n";
    for (size_t i = 0; i < s.sweeps.size(); ++i) {
      QStringList vary;
      for (const SweepAxis& a : s.sweeps[i].axes) vary << QString::fromStdString(a.path);
      compare += QString("\n- [%1](sweep:%2) (%3 against %4)")
                     .arg(QString::fromStdString(s.sweeps[i].label))
                     .arg(i)
                     .arg(QString::fromStdString(s.sweeps[i].metric), vary.join(tr(" and ")));
    }
  }
  QFile f(file);
  if (!file.isEmpty() && f.open(QIODevice::ReadOnly)) {
    // Checked claims ({{metric = value}}, core/io/claims.h) read as their numbers.
    // Exercise blocks (core/io/exercise.h) read as their label, task and goal.
    QString text = QString::fromStdString(showExercises(showClaims(f.readAll().toStdString())));
    // A preset the lesson names in italics (*obstacle_wheelchair_no_obstacle*) is a link that
    // opens it (after the unsaved-edits question).
    static const QRegularExpression named("\\*([a-z0-9_]+)\\*");
    for (auto it = named.globalMatch(text); it.hasNext();) {
      const QString name = it.next().captured(1);
      if (QFileInfo::exists(QString::fromStdString(scenesDir()) + "/" + name + ".json"))
        text.replace("*" + name + "*", QString("*[%1](scene:%1)*").arg(name));
    }
    if (file.endsWith(".md")) setMarkdown(linkTimes(text) + compare);
    else setHtml(text + (compare.isEmpty() ? QString() : QTextDocumentFragment::fromMarkdown(compare).toHtml()));
    return;
  }
  // No lesson file: show what the scene says about itself.
  QString md = "# " + QString::fromStdString(s.title.empty() ? s.name : s.title) + "\n\n" +
               QString::fromStdString(showClaims(s.description)) + "\n";
  for (const std::string& n : s.notes) md += "\n- " + QString::fromStdString(showClaims(n));
  setMarkdown(linkTimes(md) + compare);
}

}  // namespace dal
