#include "widgets/export_dialog.h"

#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace dal {

ExportDialog::ExportDialog(const Scene& scene, QWidget* parent) : QDialog(parent), scene_(scene) {
  setWindowTitle(tr("Export robot trajectory"));
  setMinimumWidth(560);
  auto* lay = new QVBoxLayout(this);
  info_ = new QLabel(tr("Runs \"%1\" from t = 0 to %2 s (dt %3 s), then writes the joint trajectory of one "
                        "real robot, resampled from the initial configuration and checked against its "
                        "position and velocity limits.")
                         .arg(QString::fromStdString(scene.name))
                         .arg(scene.duration)
                         .arg(scene.dt),
                     this);
  info_->setWordWrap(true);
  lay->addWidget(info_);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 1000);
  bar_->setFormat(tr("simulating %p %"));
  lay->addWidget(bar_);

  auto* form = new QFormLayout;
  robot_ = new QComboBox(this);
  robot_->setToolTip(tr("The physical robot whose joints are written (a planar hardware arm becomes its "
                        "robot's full joint vector; Baxter's two arms make one trajectory)"));
  format_ = new QComboBox(this);
  // The formats of the table (core/io/trajectory_io.h), each item's tooltip what its file holds.
  QStringList what;
  for (const TrajectoryFormat& f : trajectoryFormatTable()) {
    format_->addItem(QString::fromStdString(f.name));
    format_->setItemData(format_->count() - 1, QString::fromStdString(f.label + ": " + f.carries), Qt::ToolTipRole);
    what << QString::fromStdString(f.name + ": " + f.label);
  }
  format_->setToolTip(what.join("; "));
  rate_ = new QDoubleSpinBox(this);
  rate_->setRange(1, 1000);
  rate_->setDecimals(1);
  rate_->setValue(100);
  rate_->setSuffix(" Hz");
  rate_->setToolTip(tr("Sample rate of the file (the robot's command rate; 100 Hz by default)"));
  auto* pathRow = new QHBoxLayout;
  path_ = new QLineEdit(this);
  path_->setToolTip(tr("Written atomically: a temporary file, then a rename (an existing file is never half "
                       "overwritten)"));
  browse_ = new QPushButton(tr("Browse..."), this);
  pathRow->addWidget(path_, 1);
  pathRow->addWidget(browse_);
  force_ = new QCheckBox(tr("Write it even though it leaves the robot's limits"), this);
  force_->setToolTip(tr("Forced files say so in the report; do not send them to a real robot"));
  form->addRow(tr("Robot"), robot_);
  form->addRow(tr("Format"), format_);
  form->addRow(tr("Rate"), rate_);
  form->addRow(tr("File"), pathRow);
  form->addRow(QString(), force_);
  lay->addLayout(form);
  // Each joint against the robot's own limits, with the scene's task limit beside it.
  ranges_ = new QTableWidget(0, kRangeColumns, this);
  ranges_->setHorizontalHeaderLabels({tr("Joint"), tr("robot range [rad]"), tr("run min, max [rad]"), tr("margin [rad]"),
                                      tr("task limit (scene) [rad]"), tr("max |dq| / bound [rad/s]")});
  const QString tips[kRangeColumns] = {
      tr("The robot's joint, as its driver names it"),
      tr("Position limits of the robot file or URDF the arm stands for (hover a cell for the file)"),
      tr("Lowest and highest q of the resampled trajectory"),
      tr("How far the run stays inside the robot's range: min(q_min - lower, upper - q_max); negative (red) "
         "means the trajectory leaves it and the export is refused unless forced"),
      tr("The scene's joint-limit task limit of this joint (Tables 5.1, 5.4, 5.6), usually tighter than the "
         "robot's: crossing it is reported, never refused"),
      tr("The fastest |dq| of the trajectory and the robot's velocity bound (1 % tolerance)")};
  for (int c = 0; c < kRangeColumns; ++c) ranges_->horizontalHeaderItem(c)->setToolTip(tips[c]);
  ranges_->verticalHeader()->hide();
  ranges_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  ranges_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  ranges_->horizontalHeader()->setStretchLastSection(true);
  ranges_->setMinimumHeight(160);
  lay->addWidget(ranges_, 2);
  report_ = new QPlainTextEdit(this);
  report_->setReadOnly(true);
  report_->setMinimumHeight(110);
  lay->addWidget(report_, 1);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  export_ = buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
  lay->addWidget(buttons);

  const QString stem = QString::fromStdString(scene.name.empty() ? "trajectory" : scene.name);
  path_->setText(QDir::home().filePath(stem + extensionFor(format_->currentText())));
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(export_, &QPushButton::clicked, this, [this] { exportNow(); });
  connect(browse_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export trajectory"), path_->text());
    if (!f.isEmpty()) path_->setText(f);
  });
  connect(robot_, &QComboBox::currentIndexChanged, this, [this] { prepare(); });
  connect(rate_, &QDoubleSpinBox::valueChanged, this, [this] { prepare(); });
  connect(format_, &QComboBox::currentTextChanged, this, [this](const QString& f) {
    // Follow the format with the extension, unless the user typed another one.
    const QString p = path_->text();
    const QFileInfo fi(p);
    for (const std::string& g : trajectoryFormats())
      if (p.endsWith(extensionFor(QString::fromStdString(g)))) {
        path_->setText(fi.path() + "/" + fi.completeBaseName() + extensionFor(f));
        break;
      }
    updateButtons();
  });
  connect(path_, &QLineEdit::textChanged, this, [this] { updateButtons(); });
  connect(force_, &QCheckBox::toggled, this, [this] { updateButtons(); });

  try {
    sim_ = std::make_unique<Simulation>(scene_);
  } catch (const std::exception& e) {
    run_error_ = tr("The scene cannot run: %1").arg(e.what());
  }
  if (sim_) {
    connect(&slicer_, &QTimer::timeout, this, &ExportDialog::runSlice);
    slicer_.start(0);
  } else {
    onRunFinished();
  }
  updateButtons();
}

ExportDialog::~ExportDialog() = default;

QString ExportDialog::extensionFor(const QString& format) {
  const TrajectoryFormat* f = findTrajectoryFormat(format.toStdString());
  return f && !f->extensions.empty() ? QString::fromStdString(f->extensions.front()) : QStringLiteral(".csv");
}

int ExportDialog::progress() const { return bar_->value(); }

void ExportDialog::runSlice() {
  // About 20 ms of stepping per slice: the progress bar and Close stay responsive.
  QElapsedTimer t;
  t.start();
  try {
    while (sim_->t() < scene_.duration - 0.5 * scene_.dt && t.elapsed() < 20) sim_->step();
  } catch (const std::exception& e) {
    run_error_ = tr("The run failed at t = %1 s: %2").arg(sim_->t()).arg(e.what());
  }
  bar_->setValue(static_cast<int>(1000 * std::min(1.0, sim_->t() / std::max(1e-9, scene_.duration))));
  if (!run_error_.isEmpty() || sim_->t() >= scene_.duration - 0.5 * scene_.dt) onRunFinished();
}

void ExportDialog::finishRun() {
  while (!done_) runSlice();
}

void ExportDialog::onRunFinished() {
  slicer_.stop();
  done_ = true;
  bar_->setValue(1000);
  bar_->setFormat(run_error_.isEmpty() ? tr("run complete") : tr("run failed"));
  if (run_error_.isEmpty()) {
    try {
      sim_->finish();  // the state reached at T is the trajectory's last point
      exports_ = robotExports(*sim_);
    } catch (const std::exception& e) {
      run_error_ = tr("Nothing to export: %1").arg(e.what());
    }
  }
  const QSignalBlocker block(robot_);
  robot_->clear();
  for (const RobotExport& e : exports_) robot_->addItem(QString::fromStdString(e.label()));
  if (!exports_.empty() && exports_.front().traj.robot == "baxter") format_->setCurrentText("baxter-csv");
  prepare();
}

void ExportDialog::prepare() {
  prepared_.reset();
  last_result_.clear();
  const int i = robot_->currentIndex();
  if (done_ && run_error_.isEmpty() && i >= 0 && i < static_cast<int>(exports_.size())) {
    try {
      prepared_ = prepareExport(exports_[i], rate_->value(), scene_.name, sceneTaskLimits(scene_));
    } catch (const std::exception& e) {
      run_error_ = tr("Cannot resample: %1").arg(e.what());
    }
  }
  updateButtons();
}

const std::vector<LimitViolation>& ExportDialog::violations() const {
  static const std::vector<LimitViolation> none;
  return prepared_ ? prepared_->violations : none;
}

bool ExportDialog::canExport() const {
  return prepared_ && !path_->text().trimmed().isEmpty() && (prepared_->violations.empty() || force_->isChecked());
}

void ExportDialog::updateButtons() {
  const bool over = prepared_ && !prepared_->violations.empty();
  force_->setEnabled(over);
  export_->setEnabled(canExport());
  QString text;
  if (!done_) text = tr("Simulating...");
  if (!run_error_.isEmpty()) text = run_error_;
  if (prepared_) {
    const Trajectory& t = prepared_->traj;
    text = tr("%1: %2 joints, %3 points at %4 Hz over %5 s.\n")
               .arg(QString::fromStdString(t.robot))
               .arg(t.joint_names.size())
               .arg(t.points.size())
               .arg(rate_->value())
               .arg(t.points.back().t, 0, 'f', 3);
    if (prepared_->violations.empty())
      text += tr("Within the robot's position and velocity limits (velocity tolerance 1 %).");
    else
      text += tr("REFUSED unless forced: the trajectory leaves the robot's limits: %1")
                  .arg(QString::fromStdString(describeViolations(prepared_->violations, 8)));
    // The scene's joint-limit task limits are not the robot's: reported, never refused.
    const std::string task = describeTaskLimits(prepared_->task_limits);
    if (!task.empty()) text += "\n" + QString::fromStdString(task).trimmed();
  }
  if (!last_result_.isEmpty()) text += "\n\n" + last_result_;
  report_->setPlainText(text);
  fillRanges();
}

void ExportDialog::fillRanges() {
  const std::vector<JointRange> none;
  const std::vector<JointRange>& r = prepared_ ? prepared_->ranges : none;
  ranges_->setRowCount(static_cast<int>(r.size()));
  auto num = [](double v) { return std::isfinite(v) ? QString::number(v, 'f', 4) : QString(v > 0 ? "inf" : "-inf"); };
  for (int i = 0; i < static_cast<int>(r.size()); ++i) {
    const JointRange& j = r[i];
    QString task = tr("-");
    QString task_tip;
    if (prepared_)
      for (const TaskLimitCrossing& c : prepared_->task_limits)
        if (c.limit.joint == j.joint) {
          task = QString("[%1, %2]").arg(num(c.limit.lower), num(c.limit.upper)) +
                 (c.points ? tr(" crossed by %1").arg(c.worst_excess, 0, 'f', 4) : tr(" kept"));
          task_tip = tr("scene joint %1").arg(QString::fromStdString(c.limit.scene_joint));
        }
    const QString cells[kRangeColumns] = {
        QString::fromStdString(j.joint),
        j.continuous ? tr("continuous") : QString("[%1, %2]").arg(num(j.lower), num(j.upper)),
        QString("%1, %2").arg(num(j.min), num(j.max)),
        j.continuous ? tr("-") : num(j.margin),
        task,
        QString("%1 / %2").arg(num(j.max_speed), num(j.velocity))};
    for (int c = 0; c < kRangeColumns; ++c) {
      auto* it = ranges_->item(i, c);
      if (!it) ranges_->setItem(i, c, it = new QTableWidgetItem);
      it->setText(cells[c]);
      it->setForeground(palette().color(QPalette::Text));
    }
    ranges_->item(i, RobotRange)->setToolTip(tr("%1 (%2)").arg(QString::fromStdString(j.model),
                                                                 QString::fromStdString(j.source)));
    ranges_->item(i, TaskLimitColumn)->setToolTip(task_tip);
    if (!j.continuous && j.margin < 0) ranges_->item(i, Margin)->setForeground(QColor(200, 0, 0));
    if (j.max_speed > j.velocity * 1.01) ranges_->item(i, Speed)->setForeground(QColor(200, 0, 0));
  }
}

bool ExportDialog::exportNow() {
  if (!canExport()) {
    last_result_ = prepared_ ? tr("Not written: the trajectory leaves the limits and \"force\" is off.")
                             : tr("Not written: nothing to export yet.");
    updateButtons();
    return false;
  }
  const QString path = path_->text().trimmed();
  bool ok = false;
  try {
    std::string summary;
    exportTrajectory(prepared_->traj, format_->currentText().toStdString(), path.toStdString(), prepared_->models,
                     force_->isChecked(), summary);
    last_result_ = summary.empty() ? tr("Wrote %1").arg(QDir::toNativeSeparators(path)) : QString::fromStdString(summary);
    ok = true;
  } catch (const std::exception& e) {
    last_result_ = tr("Not written (any existing file is untouched): %1").arg(e.what());
  }
  updateButtons();
  if (ok) emit exported(path);
  return ok;
}

QString ExportDialog::report() const { return report_->toPlainText(); }
QStringList ExportDialog::robots() const {
  QStringList r;
  for (int i = 0; i < robot_->count(); ++i) r << robot_->itemText(i);
  return r;
}
void ExportDialog::setRobot(int i) { robot_->setCurrentIndex(i); }
void ExportDialog::setFormat(const QString& f) { format_->setCurrentText(f); }
void ExportDialog::setRate(double hz) { rate_->setValue(hz); }
void ExportDialog::setPath(const QString& p) { path_->setText(p); }
void ExportDialog::setForce(bool on) { force_->setChecked(on); }

}  // namespace dal
