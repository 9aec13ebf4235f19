#include "widgets/equations_panel.h"

#include <QFontDatabase>
#include <QHBoxLayout>
#include <QScrollBar>
#include <QStyle>
#include <QVBoxLayout>
#include <cmath>

#include "core/control/task_table.h"
#include "widgets/panels.h"
#include "widgets/quantities.h"
#include "widgets/readout.h"

namespace dal {

namespace {
QString sv(std::string_view v) { return QString::fromUtf8(v.data(), static_cast<qsizetype>(v.size())); }
unsigned bit(TaskType t) { return 1u << static_cast<unsigned>(t); }

// One entry in a fixed width of kCell, so the columns of a monospace block line up: four
// decimals where they say something, else two significant digits (one below 1e-9) in
// exponent form; an exact zero as 0, so a zeroed row or column reads as one.
constexpr int kCell = 7;
QString entry(double v) {
  QString t;
  if (v == 0) t = QStringLiteral("0");
  else if (!std::isfinite(v)) t = QString::number(v);
  else if (std::abs(v) >= 1e-3 && std::abs(v) < 1e2) t = QString::number(v, 'f', 4);
  else {
    t = QString::number(v, 'e', 1).replace("e-0", "e-").replace("e+0", "e");
    if (t.size() > kCell) t = QString::number(v, 'e', 0).replace("e-0", "e-").replace("e+0", "e");
  }
  return t.rightJustified(kCell);
}

// The symbols of level k from the task table: the stacked Jacobian, desired velocity and
// projector of its task rows, and the sum of its joint-space velocities.
struct LevelSymbols {
  QString J, x, P, q, eq;
  bool task = false, js = false;
};
LevelSymbols levelSymbols(const Scene& s, const LevelReport& L, int k) {
  LevelSymbols o;
  QStringList J, x, P, q, eq;
  for (const TaskKind& kind : taskKinds()) {
    if (!(L.tasks & bit(kind.type))) continue;
    const TaskSymbols& y = kind.symbols;
    if (!y.J.empty()) J << sv(y.J), x << sv(y.x), P << sv(y.P);
    if (!y.q_plus.empty()) q << sv(y.q_plus);
    eq << sv(y.eq);
  }
  // One arm: the path's rows are the arm's own Jacobian, with no zero block beside it (3.12).
  if (!s.dualArm()) J.replaceInStrings("[J_A 0]", "J_A");
  o.task = !J.isEmpty() && L.rows > 0;
  o.js = !q.isEmpty();
  o.J = J.size() == 1 ? J[0] : "[" + J.join("; ") + "]";
  o.x = x.size() == 1 ? x[0] : "[" + x.join("; ") + "]";
  o.P = P.size() == 1 ? P[0] : QString("P_%1").arg(k + 1);
  o.q = q.join(" + ");
  o.eq = eq.join(", ");
  return o;
}

bool isSns(const Scene& s) { return s.controller.solver == Solver::SNS; }
bool printedSns(const Scene& s) {
  return isSns(s) && s.controller.hierarchy == Hierarchy::Successive &&
         s.controller.sns_composition == SnsComposition::Printed;
}
// The level right below the absolute one that holds the joint-limit task: its velocity goes
// through (C + B P_AB) (5.16) or the identity columns of rule (5.14), not P_AB alone.
bool limitBelowAbsolute(const StepReport& r, int k) {
  return k > 0 && (r.level[k].tasks & bit(TaskType::JointLimits)) && (r.level[k - 1].tasks & bit(TaskType::Absolute));
}
QString esc(const QString& t) { return t.toHtmlEscaped(); }
const char* kMark = "background-color:#fde7a6;";
}  // namespace

EquationsPanel::EquationsPanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* lay = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Level:"), this));
  level_ = new QComboBox(this);
  level_->setToolTip(tr("The priority level whose term is written out (level 1 = highest)"));
  top->addWidget(level_, 1);
  lay->addLayout(top);
  header_ = new QLabel(this);
  header_->setWordWrap(true);
  lay->addWidget(header_);
  view_ = new QTextBrowser(this);
  view_->setLineWrapMode(QTextEdit::WidgetWidth);
  QFont mono = QFontDatabase::systemFont(QFontDatabase::FixedFont);
  view_->setFont(mono);
  view_->setToolTip(tr("The numbers are the controller's at the instant shown; bold and coloured: the shown digits "
                       "changed since the last instant shown"));
  lay->addWidget(view_, 1);
  followRun(this, runner_, &dirty_, [this] { refresh(); });
  auto mark = [this] {
    dirty_ = true;
    if (isVisible()) refresh();
  };
  connect(level_, &QComboBox::currentIndexChanged, this, mark);
}

void EquationsPanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refresh();
}

int EquationsPanel::level() const { return report_ && report_->levels > 0 ? level_->currentIndex() : -1; }

void EquationsPanel::setLevel(int k) {
  if (k >= 0 && k < level_->count()) level_->setCurrentIndex(k);
}

const EquationsPanel::Shown* EquationsPanel::find(const QString& key) const {
  for (const Shown& b : shown_)
    if (b.key == key) return &b;
  return nullptr;
}

int EquationsPanel::preferredWidth() const {
  // The widest block is P_R: n columns, "A1 [" before them and " ]" after.
  const QFontMetrics fm(view_->font());
  const int chars = std::max({widest_, 4 + doc_->scene().dof() * (kCell + 1) + 2, 40});
  // The text's margins, the frame, a vertical scroll bar and the dock's own margins.
  return fm.horizontalAdvance(QString(chars, '0')) + 2 * static_cast<int>(view_->document()->documentMargin()) +
         view_->frameWidth() * 2 + style()->pixelMetric(QStyle::PM_ScrollBarExtent) + layout()->contentsMargins().left() +
         layout()->contentsMargins().right() + 12;
}

int EquationsPanel::changedEntries() const {
  int c = 0;
  for (const Shown& b : shown_)
    for (bool x : b.changed) c += x;
  return c;
}

void EquationsPanel::fillLevels(const StepReport& r) {
  const Scene& s = doc_->scene();
  QStringList names;
  for (int k = 0; k < r.levels; ++k)
    names << tr("%1: %2 (priority %3)").arg(k + 1).arg(levelTaskNames(s, r.level[k].tasks)).arg(r.level[k].priority);
  if (names == level_names_) return;
  const int keep = std::max(0, level_->currentIndex());
  const QSignalBlocker block(level_);
  level_->clear();
  level_->addItems(names);
  level_->setCurrentIndex(std::min(keep, static_cast<int>(names.size()) - 1));
  level_names_ = names;
}

// The whole command in the scene's form, the chosen level's part marked.
QString EquationsPanel::hierarchyHtml(const StepReport& r, int sel) const {
  const Scene& s = doc_->scene();
  const bool sns = isSns(s), printed = printedSns(s);
  const int L = r.levels;
  auto mark = [&](int k, const QString& t) {
    return k == sel ? QString("<span style=\"%1\">%2</span>").arg(kMark, esc(t)) : esc(t);
  };
  if (s.controller.hierarchy == Hierarchy::Recursive) {
    // Strict form: one recursion, written once; the chosen level is its k.
    QString h = tr("<b>Hierarchy, strict form</b> ((4.15) / (5.12) read recursively, augmented projectors):<br>");
    h += esc("dq_0 = ") + (sns ? esc("q_f") : esc("0")) + ",  " +
         mark(sel, QString("dq_k = dq_k-1 + (J_k P_k-1)^+ (s_k x_k - J_k dq_k-1) + P_k q^+_k")) +
         esc(",  P_k = W_R - Q_k Q_k^T,  dq = dq_L") + QString(" &nbsp; (k = %1 shown)").arg(sel + 1);
    return h;
  }
  // Successive: dq = [q_f +] T_1 + P_1 (q^+_1 + T_2 + P_2 (...)), built from the bottom up.
  QString inner;  // HTML of the levels below the one being written
  for (int k = L - 1; k >= 0; --k) {
    const LevelSymbols y = levelSymbols(s, r.level[k], k);
    const QString star = sns ? "*" : "";
    QString task;
    if (y.task) {
      const QString Jp = sns ? QString("(%1 W_R)^+").arg(y.J) : QString("%1^+").arg(y.J);
      if (!sns) task = QString("%1 (%2)").arg(Jp, y.x);
      else if (printed) task = k == 0 ? QString("%1 s (%2)").arg(Jp, y.x) : QString("%1 (%2)").arg(Jp, y.x);
      else task = QString("%1 (s_%2 (%3) - %4 q_f)").arg(Jp).arg(k + 1).arg(y.x, y.J);
    }
    QString q;
    if (y.js && !limitBelowAbsolute(r, k)) q = y.q;
    const QString own_text = task.isEmpty() ? q : q.isEmpty() ? task : task + " + " + q;
    QString own = own_text.isEmpty() ? QString() : mark(k, own_text);
    if (!y.task) {
      if (!own.isEmpty()) inner = own + (inner.isEmpty() ? "" : " + " + inner);
      continue;
    }
    // The joint-limit level right below: (5.16) / (5.14) in place of P_AB for its velocity.
    QString below = inner;
    if (k + 1 < L && limitBelowAbsolute(r, k + 1)) {
      const LevelSymbols z = levelSymbols(s, r.level[k + 1], k + 1);
      const QString M = s.controller.supervisor ? QString("(C + B %1)").arg(y.P + star) : y.P + star;
      own += " + " + mark(k + 1, M + " " + z.q);
      below.clear();  // a level below the joint limits is rare; its term is in the level's own line
    }
    QString P = y.P + star;
    if (!q.isEmpty() && !task.isEmpty()) {
      // q^+ of a task level enters inside its own projector (3.15).
      own = mark(k, task) + " + " + esc(P) + " (" + mark(k, q) + (below.isEmpty() ? "" : " + " + below) + ")";
      inner = own;
      continue;
    }
    inner = own + (below.isEmpty() ? "" : " + " + esc(P) + " (" + below + ")");
  }
  if (printed && !inner.isEmpty()) inner += esc(" + P* ... q_f");
  QString eq;
  const bool jl = s.findTask(TaskType::JointLimits) != nullptr;
  if (sns && !s.dualArm() && L == 1) eq = "(3.21)";
  else if (sns) eq = printed ? tr("(6.16) as printed") : tr("(6.16)-(6.19), every level scaled by its own s_k (3.21)");
  else if (jl && s.controller.supervisor) eq = "(5.16)-(5.17)";
  else if (jl) eq = "(5.12)";
  else if (s.dualArm()) eq = "(4.15)";
  else eq = "(3.26)";
  QString h = tr("<b>Hierarchy</b> %1, successive:<br>").arg(eq);
  h += esc("dq = ") + (sns && !printed ? esc("q_f + ") : QString()) + inner;
  return h;
}

// The chosen level's own term and its share of dq, with the reading of ^+ in force.
QString EquationsPanel::termHtml(const StepReport& r, int k) const {
  const Scene& s = doc_->scene();
  const LevelSymbols y = levelSymbols(s, r.level[k], k);
  const bool sns = isSns(s);
  QString h = tr("<b>Level %1</b> %2:<br>").arg(k + 1).arg(esc(y.eq));
  if (s.controller.hierarchy == Hierarchy::Recursive) {
    h += esc(QString("dq_%1 - dq_%2 = ").arg(k + 1).arg(k));
    if (y.task) h += esc(QString("(%1 P_%2)^+ (s_%3 (%4) - %1 dq_%2)").arg(y.J).arg(k).arg(k + 1).arg(y.x));
    if (y.js) h += esc(QString("%1P_%2 (%3)").arg(y.task ? " + " : "").arg(k + 1).arg(y.q));
    return h;
  }
  QString above;  // the projectors of the levels above, outermost first
  for (int j = 0; j < k; ++j) {
    const LevelSymbols z = levelSymbols(s, r.level[j], j);
    if (z.task) above += z.P + (sns ? "* " : " ");
  }
  QString own;
  if (y.task) {
    if (sns) own = QString("(%1 W_R)^+ (s_%2 (%3) - %1 q_f)").arg(y.J).arg(k + 1).arg(y.x);
    else own = QString("%1^+ (%2)").arg(y.J, y.x);
    if (y.js) own += QString(" + %1 (%2)").arg(y.P + (sns ? "*" : ""), y.q);
  } else if (limitBelowAbsolute(r, k)) {
    const LevelSymbols a = levelSymbols(s, r.level[k - 1], k - 1);
    own = (s.controller.supervisor ? QString("(C + B %1) ").arg(a.P) : a.P + " ") + y.q;
    above.chop(a.P.size() + (sns ? 2 : 1));  // the absolute level's P is inside the combination
  } else {
    own = y.q;
  }
  h += esc(QString("term_%1 = ").arg(k + 1) + own) + "<br>";
  if (limitBelowAbsolute(r, k)) {
    // Which joints pass at the path's priority now: rule (5.14) or the supervisor (5.17).
    QStringList raised;
    for (int j = 0; j < r.n; ++j)
      if (r.raised[j]) raised << jointName(s, j);
    if (!raised.isEmpty())
      h += esc(s.controller.supervisor
                   ? tr("raised to the path's level (5.17): %1; B zeroes their part of P_AB, C puts I's").arg(raised.join(", "))
                   : tr("raised to the path's level by rule (5.14): %1; their columns of P_AB are I's").arg(raised.join(", "))) +
           "<br>";
  }
  h += esc(QString("contribution_%1 = ").arg(k + 1) + (above.isEmpty() ? QString("term_%1").arg(k + 1)
                                                                       : above + QString("term_%1").arg(k + 1)));
  QString pinv;
  if (s.controller.solver == Solver::DLS) pinv = tr("^+ is the damped least-squares inverse (3.11)");
  else if (s.controller.pseudo_inverse == PseudoInverse::MoorePenrose) pinv = tr("^+ is the Moore-Penrose pseudo-inverse (3.10)");
  else pinv = tr("^+ is the pseudo-inverse (3.10), filtered near singularities");
  h += "<br><i>" + esc(pinv) + "</i>";
  return h;
}

void EquationsPanel::addBlock(QString& html, const QString& key, const QString& title, int rows, int cols,
                              const double* v, const QStringList& row_labels, const QStringList& col_labels) {
  Shown b;
  b.key = key;
  b.title = title;
  b.rows = rows;
  b.cols = cols;
  b.values.assign(v, v + static_cast<size_t>(rows) * cols);
  QStringList printed;
  for (double x : b.values) printed << entry(x);
  const QStringList* before = nullptr;
  if (auto it = previous_.find(key); it != previous_.end() && it->second.size() == printed.size()) before = &it->second;
  b.changed.assign(b.values.size(), false);
  for (int i = 0; i < printed.size(); ++i) b.changed[i] = before && (*before)[i] != printed[i];
  current_[key] = printed;
  int lw = 0;
  for (const QString& l : row_labels) lw = std::max(lw, static_cast<int>(l.size()));
  // In the view's own monospace font (a <pre> would take Qt's Courier at another size, and
  // preferredWidth measures with the view's font).
  html += QString("<p style=\"margin-bottom:0px\"><a name=\"%1\"></a><b>%2</b></p>").arg(esc(key), esc(title)) +
          QString("<p style=\"white-space:pre; font-family:'%1'; margin-top:2px\">").arg(view_->font().family().toHtmlEscaped());
  if (!col_labels.isEmpty()) {
    QString head = QString(lw + (lw ? 1 : 0) + 1, ' ');
    for (const QString& c : col_labels) head += c.rightJustified(kCell) + ' ';
    html += esc(head) + "<br>";
  }
  for (int i = 0; i < rows; ++i) {
    QString line = esc((i < row_labels.size() ? row_labels[i] : QString()).leftJustified(lw) + (lw ? " " : "") + "[");
    for (int j = 0; j < cols; ++j) {
      const int e = i * cols + j;
      const QString cell = esc(printed[e]);
      line += b.changed[e] ? QString("<b style=\"color:#b0301c\">%1</b>").arg(cell) : cell;
      line += j + 1 < cols ? " " : "";
    }
    html += line + " ]" + (i + 1 < rows ? "<br>" : "");
  }
  widest_ = std::max(widest_, lw + (lw ? 1 : 0) + 1 + cols * (kCell + 1) + 1);
  html += "</p>";
  shown_.push_back(std::move(b));
}

void EquationsPanel::refresh() {
  dirty_ = false;
  const Scene& s = doc_->scene();
  const Sample* x = scrubbedSample(*runner_);
  const Simulation* sim = runner_->sim();
  report_ = nullptr;
  if (x) report_ = runner_->reportAt(runner_->scrubIndex());
  else if (sim && !sim->samples().empty() && sim->report().teaching) report_ = &sim->report();
  shown_.clear();
  widest_ = 0;
  if (!report_ || report_->levels == 0 || report_->n != s.dof()) {
    t_ = -1;
    if (x) header_->setText(tr("recorded t = %1 s: this step was not logged").arg(x->t, 0, 'f', 3));
    else header_->setText(sim ? tr("live: not stepped yet") : tr("the scene is not valid"));
    view_->clear();
    return;
  }
  const StepReport& r = *report_;
  t_ = r.t;
  // The marks compare with the instant shown before this one.
  if (std::abs(t_ - current_t_) > 1e-12) {
    previous_ = std::move(current_);
    current_.clear();
    current_t_ = t_;
  }
  fillLevels(r);
  const int k = std::clamp(level_->currentIndex(), 0, r.levels - 1);
  header_->setText((x ? tr("recorded step t = %1 s: the controller evaluated again at its sample").arg(r.t, 0, 'f', 3)
                      : tr("live, last step t = %1 s").arg(r.t, 0, 'f', 3)) +
                   (runner_->comparison() ? tr(" (run A)") : QString()));
  const int n = r.n;
  QStringList joints;
  for (int j = 0; j < n; ++j) joints << jointName(s, j);
  const LevelReport& L = r.level[k];
  const LevelSymbols y = levelSymbols(s, L, k);
  QString html = "<p>" + hierarchyHtml(r, k) + "</p><p>" + termHtml(r, k) + "</p>";
  auto rowVec = [&](const QString& key, const QString& title, const VecN& v) {
    if (v.size() == n) addBlock(html, key, title, 1, n, v.data(), {}, joints);
  };
  if (y.task && L.J.rows() > 0 && L.J.cols() == n) {
    const int m = static_cast<int>(L.J.rows());
    QStringList rl, cl;
    for (int i = 0; i < m; ++i) rl << QString::number(i + 1), cl << QString::number(i + 1);
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxTaskRows, kMaxDof> Jr = L.J;
    addBlock(html, "J", tr("%1 = J_%2 (%3 x %4)").arg(y.J).arg(k + 1).arg(m).arg(n), m, n, Jr.data(), rl, joints);
    if (L.xdot_d.size() == m) addBlock(html, "xdot_d", tr("xdot_d, desired task velocity (feed-forward)"), 1, m, L.xdot_d.data(), {}, cl);
    if (L.Ke.size() == m) addBlock(html, "Ke", tr("K e, feedback on the task error"), 1, m, L.Ke.data(), {}, cl);
  }
  addBlock(html, "s_k", tr("s_%1, the level's scale factor (3.21)").arg(k + 1), 1, 1, &L.s, {}, {});
  if (y.js) rowVec("q_plus", tr("q^+_%1 = %2").arg(k + 1).arg(y.q), L.q_plus);
  if (k > 0 && s.controller.hierarchy == Hierarchy::Successive) rowVec("term", tr("term_%1").arg(k + 1), L.term);
  rowVec("contribution", tr("contribution_%1, the level's share of dq").arg(k + 1), L.contribution);
  if (r.P_R.rows() == n && r.P_R.cols() == n) {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxDof, kMaxDof> P = r.P_R;
    const LevelSymbols top = levelSymbols(s, r.level[0], 0);
    addBlock(html, "P_R", tr("%1, projector after level 1 (%2 x %2)").arg(top.task ? top.P : QString("P_1")).arg(n), n, n,
             P.data(), joints, joints);
  }
  // W of (5.11, 5.13): zero columns are the joints that are not critical now.
  if (const TaskSpec* jl = s.findTask(TaskType::JointLimits); jl && jl->enabled) {
    rowVec("W", tr("W = diag(w), joint-limit activation (5.11, 5.13)"), r.w);
    QStringList zero, watched;
    for (int j = 0; j < n && j < r.w.size(); ++j) {
      bool limited = false;
      for (const CriticalJoint& c : jl->joints) limited |= (c.arm == 0 ? c.joint : s.arms[0].model.dof() + c.joint) == j;
      if (r.w(j) == 0)
        zero << tr("column %1 of W is zero: joint %2 not critical%3").arg(j + 1).arg(joints[j])
                    .arg(limited ? QString() : tr(" (no limit set on it)"));
    }
    html += "<p>" + esc(zero.join("\n")).replace("\n", "<br>") + "</p>";
  } else {
    html += "<p>" + esc(tr("W: the scene has no joint-limit task")) + "</p>";
  }
  if (isSns(s)) {
    VecN wr(n), qf = r.q_f.size() == n ? r.q_f : VecN::Zero(n);
    QStringList zero;
    for (int j = 0; j < n; ++j) {
      wr(j) = r.saturated[j] ? 0.0 : 1.0;
      if (r.saturated[j])
        zero << tr("column %1 of W_R is zero: joint %2 saturated, held at q_f = %3 rad/s").arg(j + 1).arg(joints[j])
                    .arg(qf(j), 0, 'f', 4);
    }
    rowVec("W_R", tr("W_R, the joints SNS leaves free (6.17)"), wr);
    rowVec("q_f", tr("q_f, the saturated joints' velocities (6.16)"), qf);
    html += "<p>" + (zero.isEmpty() ? esc(tr("W_R = I: no joint saturated")) : esc(zero.join("\n")).replace("\n", "<br>")) + "</p>";
  }
  rowVec("dq", tr("dq, the command (rad/s)"), r.dq);
  addBlock(html, "s", tr("s, the smallest scale over the levels"), 1, 1, &r.s, {}, {});
  const int scroll = view_->verticalScrollBar() ? view_->verticalScrollBar()->value() : 0;
  view_->setHtml(html);
  if (view_->verticalScrollBar()) view_->verticalScrollBar()->setValue(scroll);
}

}  // namespace dal
