// The sweep dialog built (value rows, parameter lists, suggestions) and a sweep run: start, cancel,
// the worker thread, each finished run, the end; its figure, table and exports are in sweep_dialog_results.cpp.
#include "widgets/sweep_dialog.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <QCheckBox>
#include <QComboBox>
#include <QCompleter>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QtCharts/QChartView>
#include <QtCharts/QLegend>
#include <cmath>

#include "core/io/scene_source.h"
#include "core/sim/quantity.h"
#include "widgets/document.h"
#include "widgets/figures/plot_engine.h"
#include "widgets/sim_runner.h"

namespace dal {

using fig::qs;

namespace {

/// "0.5,1,1.5": n evenly spaced values from a to b, as %.10g (what a user would type).
QString rangeList(double a, double b, int n) {
  QStringList out;
  for (int i = 0; i < n; ++i) {
    const double v = n == 1 ? a : a + (b - a) * i / (n - 1);
    out << QString::number(v, 'g', 10);
  }
  return out.join(',');
}
}  // namespace

SweepDialog::SweepDialog(Document* doc, QWidget* parent) : QDialog(parent), doc_(doc) {
  setWindowTitle(tr("Sweep"));
  setObjectName("sweepDialog");
  auto* top = new QVBoxLayout(this);

  auto* sug = new QHBoxLayout;
  sug->addWidget(new QLabel(tr("Suggested by the lesson:"), this));
  suggestion_ = new QComboBox(this);
  suggestion_->setObjectName("sweepSuggestion");
  sug->addWidget(suggestion_, 1);
  top->addLayout(sug);

  auto* g = new QGridLayout;
  g->addWidget(new QLabel(tr("Value"), this), 0, 1);
  g->addWidget(new QLabel(tr("Now"), this), 0, 2);
  g->addWidget(new QLabel(tr("Values (comma-separated)"), this), 0, 3);
  g->addWidget(new QLabel(tr("or from / to / steps"), this), 0, 4, 1, 4);
  axis_[0] = makeAxis(0, g, 1);
  axis_[1] = makeAxis(1, g, 2);
  g->setColumnStretch(1, 2);
  g->setColumnStretch(3, 3);
  top->addLayout(g);

  auto* mrow = new QHBoxLayout;
  mrow->addWidget(new QLabel(tr("Plot:"), this));
  metric_ = new QComboBox(this);
  metric_->setObjectName("sweepMetric");
  metric_->setEditable(true);
  // Every per-run form of the catalogue: families as PREFIX*, single metrics by name.
  for (const Quantity& q : quantities())
    for (const RunForm& f : q.runs) {
      const QString name = qs(f.metric) + (f.per_joint ? "*" : "");
      metric_->addItem(name);
      metric_->setItemData(metric_->count() - 1, qs(q.label + ", " + f.form + " (" + q.equation + ")"),
                           Qt::ToolTipRole);
    }
  metric_->setCurrentText("final_r_*");
  mrow->addWidget(metric_, 1);
  run_ = new QPushButton(tr("&Run"), this);
  run_->setObjectName("sweepRun");
  run_->setDefault(true);
  cancel_ = new QPushButton(tr("&Cancel"), this);
  cancel_->setObjectName("sweepCancel");
  cancel_->setEnabled(false);
  mrow->addWidget(run_);
  mrow->addWidget(cancel_);
  top->addLayout(mrow);

  progress_ = new QProgressBar(this);
  progress_->setObjectName("sweepProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  top->addWidget(progress_);
  status_ = new QLabel(this);
  status_->setObjectName("sweepStatus");
  status_->setWordWrap(true);
  top->addWidget(status_);

  auto* split = new QSplitter(Qt::Vertical, this);
  view_ = new QChartView(split);
  view_->setObjectName("sweepChart");
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setMinimumHeight(260);
  view_->setMouseTracking(true);
  view_->chart()->legend()->setAlignment(Qt::AlignRight);
  table_ = new QTableWidget(split);
  table_->setObjectName("sweepTable");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  split->addWidget(view_);
  split->addWidget(table_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  top->addWidget(split, 1);

  auto* erow = new QHBoxLayout;
  erow->addStretch(1);
  export_table_ = new QPushButton(tr("Export table (CSV)..."), this);
  export_figure_ = new QPushButton(tr("Export figure (PNG, SVG)..."), this);
  export_table_->setObjectName("sweepExportTable");
  export_figure_->setObjectName("sweepExportFigure");
  export_table_->setEnabled(false);
  export_figure_->setEnabled(false);
  erow->addWidget(export_table_);
  erow->addWidget(export_figure_);
  top->addLayout(erow);
  resize(900, 760);

  refresh_ = new QTimer(this);
  refresh_->setSingleShot(true);
  refresh_->setInterval(SimRunner::kSweepPanelIntervalMs);  // with the docks, while runs finish
  connect(refresh_, &QTimer::timeout, this, [this] {
    rebuildFigure();
    rebuildTable();
  });
  connect(run_, &QPushButton::clicked, this, [this] { start(); });
  connect(cancel_, &QPushButton::clicked, this, &SweepDialog::cancel);
  connect(metric_, &QComboBox::currentTextChanged, this, [this] { rebuildFigure(); rebuildTable(); });
  connect(export_table_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export sweep table"), "sweep.csv", tr("CSV (*.csv)"));
    if (!f.isEmpty()) exportTable(f);
  });
  connect(export_figure_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export sweep figure"), "sweep.png",
                                                   tr("PNG (*.png);;SVG (*.svg)"));
    if (!f.isEmpty()) exportFigure(f);
  });
  connect(suggestion_, &QComboBox::activated, this, [this](int i) {
    if (i > 0) useSuggestion(i - 1);
  });
  fillParameters();
  // Another scene, an undo or an edit: the value list, the current values and the
  // suggestions follow (a sweep already running keeps the scenes it was built from).
  connect(doc_, &Document::changed, this, [this] {
    if (!running_) fillParameters();
  });
}

SweepDialog::~SweepDialog() { cancel(); }

SweepDialog::AxisRow SweepDialog::makeAxis(int i, QGridLayout* g, int row) {
  AxisRow a;
  a.on = new QCheckBox(i == 0 ? tr("1st") : tr("2nd"), this);
  a.on->setChecked(i == 0);
  a.on->setEnabled(i == 1);  // the first is always swept
  a.on->setToolTip(i == 0 ? tr("Plotted along x") : tr("One line per value"));
  a.path = new QComboBox(this);
  a.path->setEditable(true);
  a.path->setInsertPolicy(QComboBox::NoInsert);
  a.path->completer()->setFilterMode(Qt::MatchContains);
  a.path->completer()->setCompletionMode(QCompleter::PopupCompletion);
  a.current = new QLabel(this);
  a.values = new QLineEdit(this);
  a.values->setPlaceholderText("0.5,1,1.5");
  a.from = new QLineEdit(this);
  a.to = new QLineEdit(this);
  a.from->setPlaceholderText(tr("from"));
  a.to->setPlaceholderText(tr("to"));
  a.from->setMaximumWidth(70);
  a.to->setMaximumWidth(70);
  a.steps = new QSpinBox(this);
  a.steps->setRange(1, 200);
  a.steps->setValue(5);
  auto* fill = new QPushButton(tr("Fill"), this);
  fill->setToolTip(tr("Write the evenly spaced values into the list"));
  const QString n = QString::number(i + 1);
  a.path->setObjectName("sweepPath" + n);
  a.values->setObjectName("sweepValues" + n);
  a.from->setObjectName("sweepFrom" + n);
  a.to->setObjectName("sweepTo" + n);
  a.steps->setObjectName("sweepSteps" + n);
  fill->setObjectName("sweepFill" + n);
  a.on->setObjectName("sweepOn" + n);
  g->addWidget(a.on, row, 0);
  g->addWidget(a.path, row, 1);
  g->addWidget(a.current, row, 2);
  g->addWidget(a.values, row, 3);
  g->addWidget(a.from, row, 4);
  g->addWidget(a.to, row, 5);
  g->addWidget(a.steps, row, 6);
  g->addWidget(fill, row, 7);
  connect(fill, &QPushButton::clicked, this, [this, i] { fillRange(i); });
  connect(a.path, &QComboBox::currentTextChanged, this, [this, i] { showCurrent(i); });
  if (i == 1) {
    auto enable = [a](bool on) {
      for (QWidget* w : {static_cast<QWidget*>(a.path), static_cast<QWidget*>(a.values),
                         static_cast<QWidget*>(a.from), static_cast<QWidget*>(a.to), static_cast<QWidget*>(a.steps)})
        w->setEnabled(on);
    };
    enable(false);
    connect(a.on, &QCheckBox::toggled, this, enable);
  }
  return a;
}

void SweepDialog::fillParameters() {
  params_ = sceneParameters(doc_->scene());
  for (int i = 0; i < 2; ++i) {
    AxisRow& a = axis_[i];
    const QString typed = a.path->currentText();  // kept: the scene changed, not the choice
    a.path->clear();
    for (const SceneParameter& p : params_) {
      a.path->addItem(qs(p.path));
      a.path->setItemData(a.path->count() - 1,
                          qs(p.value + (p.unit.empty() ? "" : " " + p.unit) + (p.meaning.empty() ? "" : ": " + p.meaning) +
                             (p.range.empty() ? "" : "; accepted: " + p.range)),
                          Qt::ToolTipRole);
    }
    a.path->setCurrentIndex(-1);
    a.path->setEditText(typed);
    showCurrent(i);
  }
  suggestion_->clear();
  const auto& sw = doc_->scene().sweeps;
  suggestion_->addItem(sw.empty() ? tr("(none in this scene)") : tr("(choose one)"));
  for (const SweepSuggestion& s : sw) suggestion_->addItem(qs(s.label));
  suggestion_->setEnabled(!sw.empty());
}

void SweepDialog::showCurrent(int i) {
  const std::string path = axis_[i].path->currentText().trimmed().toStdString();
  QString text;
  for (const SceneParameter& p : params_)
    if (p.path == path) {
      text = qs(p.value + (p.unit.empty() ? "" : " " + p.unit));
      axis_[i].current->setToolTip(qs(p.meaning));
    }
  axis_[i].current->setText(text);
}

void SweepDialog::fillRange(int i) {
  bool ok1 = false, ok2 = false;
  const double a = axis_[i].from->text().toDouble(&ok1), b = axis_[i].to->text().toDouble(&ok2);
  if (!ok1 || !ok2 || !std::isfinite(a) || !std::isfinite(b)) {
    setStatus(tr("Value %1: from and to must be numbers").arg(i + 1), true);
    return;
  }
  axis_[i].values->setText(rangeList(a, b, axis_[i].steps->value()));
}

void SweepDialog::useSuggestion(int index) {
  const auto& sw = doc_->scene().sweeps;
  if (index < 0 || index >= static_cast<int>(sw.size())) return;
  const SweepSuggestion& s = sw[index];
  for (int i = 0; i < 2; ++i) {
    const bool has = i < static_cast<int>(s.axes.size());
    if (i == 1) axis_[1].on->setChecked(has);
    if (!has) continue;
    axis_[i].path->setEditText(qs(s.axes[i].path));
    QStringList v;
    for (const std::string& x : s.axes[i].values) v << qs(x);
    axis_[i].values->setText(v.join(','));
  }
  metric_->setCurrentText(qs(s.metric));
  suggestion_->setCurrentIndex(index + 1);
}

void SweepDialog::setStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? "color: #b00020;" : "");
}

QString SweepDialog::status() const { return status_->text(); }

std::string SweepDialog::selection() const {
  const std::string s = metric_->currentText().trimmed().toStdString();
  return s.empty() ? std::string("final_r_*") : s;
}

bool SweepDialog::start(QString* error) {
  if (running_) return false;
  auto refuse = [&](const QString& why) {
    setStatus(why, true);
    if (error) *error = why;
    return false;
  };
  std::vector<SweepAxis> axes;
  try {
    for (int i = 0; i < 2; ++i) {
      if (!axis_[i].on->isChecked()) continue;
      const std::string path = axis_[i].path->currentText().trimmed().toStdString();
      if (path.empty()) return refuse(tr("Value %1: choose the scene value to sweep").arg(i + 1));
      const std::string list = axis_[i].values->text().trimmed().toStdString();
      if (list.empty()) return refuse(tr("Value %1 (%2): no values").arg(i + 1).arg(qs(path)));
      axes.push_back({path, splitSweepValues(path, list)});
    }
    const std::vector<SweepChoice> combos = sweepCombinations(axes);
    if (combos.size() > kMaxSweepRuns)
      return refuse(tr("%1 runs: at most %2 are allowed").arg(combos.size()).arg(kMaxSweepRuns));
    // Every scene is built before any run: a bad value or an unknown path stops here.
    std::vector<Scene> scenes = sweepScenes(sceneSource(doc_->scene(), doc_->scene().name), {}, axes, combos);
    // The plotted metric must exist (as headless checks): one step names them all.
    Simulation probe(scenes.front());
    probe.step();
    if (selectMetrics(selection(), probe.metrics()).empty() && !metricAppearsLater(selection()))
      return refuse(tr("Plot %1: no such metric").arg(qs(selection())));
    axes_ = std::move(axes);
    combos_ = combos;
    scenes_ = std::move(scenes);
  } catch (const std::exception& e) {
    return refuse(qs(e.what()));
  }
  scene_name_ = doc_->scene().name;
  results_.assign(combos_.size(), RunResult{});
  done_.assign(combos_.size(), false);
  cancel_flag_ = false;
  running_ = true;
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  export_table_->setEnabled(false);
  export_figure_->setEnabled(false);
  progress_->setRange(0, static_cast<int>(combos_.size()));
  progress_->setValue(0);
  setStatus(tr("Running %1 runs on %2 threads...").arg(combos_.size()).arg(std::max(1u, std::thread::hardware_concurrency())));
  table_head_.clear();  // a new sweep's rows, even under the same columns
  rebuildFigure();
  rebuildTable();

  emit sweepStarted();
  const int gen = ++generation_;  // results of an earlier, cancelled sweep are dropped
  thread_ = std::thread([this, gen] {
    SweepOptions o;
    o.cancel = &cancel_flag_;
    // Below the window's thread, so the scene keeps its frame rate while the sweep runs.
    o.worker_start = [] { setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10); };
    o.finished = [this, gen](size_t i, const RunResult& r, SweepProgress) {
      QMetaObject::invokeMethod(this, [this, gen, i, r] {
        if (gen == generation_) finishedOne(i, r);
      }, Qt::QueuedConnection);
    };
    const SweepOutcome out = runSweep(scenes_, o);
    const bool cancelled = out.cancelled;
    QMetaObject::invokeMethod(this, [this, gen, cancelled] {
      if (gen != generation_ || !running_) return;  // cancel() settled it already
      if (thread_.joinable()) thread_.join();
      running_ = false;
      done();
      emit sweepFinished(cancelled);
    }, Qt::QueuedConnection);
  });
  return true;
}

void SweepDialog::cancel() {
  cancel_flag_ = true;
  if (thread_.joinable()) thread_.join();
  // The queued done() may not have run yet: settle the dialog here.
  if (running_) {
    running_ = false;
    done();
    emit sweepFinished(true);
  }
}

void SweepDialog::finishedOne(size_t i, const RunResult& r) {
  if (i >= results_.size()) return;
  results_[i] = r;
  done_[i] = true;
  progress_->setValue(finishedRuns());
  // The figure and the table catch up at most every 300 ms: rebuilding the chart per run
  // would take the window's thread (and so the cores) from the runs.
  if (!refresh_->isActive()) refresh_->start();
}

void SweepDialog::done() {
  refresh_->stop();
  rebuildFigure();
  rebuildTable();
  run_->setEnabled(true);
  cancel_->setEnabled(false);
  const int n = finishedRuns();
  export_table_->setEnabled(n > 0);
  export_figure_->setEnabled(n > 0);
  int failed = 0, errors = 0;
  for (size_t i = 0; i < results_.size(); ++i) {
    if (!done_[i]) continue;
    errors += !results_[i].error.empty();
    failed += !results_[i].passed;
  }
  QString s = n < totalRuns() ? tr("Cancelled: %1 of %2 runs finished").arg(n).arg(totalRuns())
                              : tr("%1 runs finished, %2 met every expectation").arg(n).arg(n - failed);
  if (errors) s += tr("; %1 failed (see the table)").arg(errors);
  setStatus(s, errors > 0);
}

int SweepDialog::finishedRuns() const {
  int n = 0;
  for (bool d : done_) n += d;
  return n;
}

}  // namespace dal
