#include "widgets/panels.h"

#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QVBoxLayout>
#include <algorithm>

#include "core/control/task_table.h"
#include "core/io/scene_io.h"
#include "widgets/quantities.h"
#include "widgets/readout.h"
#include "widgets/scene_view.h"

// The edit docks: the task stack (TaskPanel), the controller's options (ControllerPanel) and
// the faults (FaultPanel); the Null space dock is in null_space_panel.cpp, the Lesson dock in
// lesson_panel.cpp.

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

}  // namespace dal
