#include "widgets/replay_panel.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

#include "core/io/robot_io.h"
#include "core/io/trajectory_io.h"

namespace dal {

ReplayPanel::ReplayPanel(View3D* view, QWidget* parent) : QWidget(parent), view_(view) {
  auto* lay = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  open_ = new QPushButton(tr("Open trajectory..."), this);
  open_->setToolTip(tr("An exported file: Baxter CSV, ROS JointTrajectory YAML, KUKA KRL or plain CSV"));
  robot_ = new QComboBox(this);
  robot_->setToolTip(tr("The robot model the file is checked against and played on"));
  QStringList robots = {"baxter", "lwr4plus", "jaco2"};
  for (const std::string& r : knownRobots())
    if (!robots.contains(QString::fromStdString(r))) robots << QString::fromStdString(r);
  robot_->addItems(robots);
  top->addWidget(open_);
  top->addWidget(new QLabel(tr("on"), this));
  top->addWidget(robot_, 1);
  lay->addLayout(top);
  file_ = new QLabel(tr("No trajectory loaded."), this);
  file_->setWordWrap(true);
  lay->addWidget(file_);
  report_ = new QPlainTextEdit(this);
  report_->setReadOnly(true);
  report_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  report_->setLineWrapMode(QPlainTextEdit::WidgetWidth);
  lay->addWidget(report_, 1);
  auto* row = new QHBoxLayout;
  play_ = new QPushButton(tr("Play"), this);
  play_->setCheckable(true);
  speed_ = new QComboBox(this);
  for (const char* s : {"0.25x", "0.5x", "1x", "2x", "4x"}) speed_->addItem(s);
  speed_->setCurrentText("1x");
  speed_->setToolTip(tr("Playback speed against the file's own time"));
  leave_ = new QPushButton(tr("Back to the scene"), this);
  row->addWidget(play_);
  row->addWidget(speed_);
  row->addStretch(1);
  row->addWidget(leave_);
  lay->addLayout(row);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setToolTip(tr("Point of the trajectory shown"));
  time_ = new QLabel(this);
  lay->addWidget(slider_);
  lay->addWidget(time_);
  for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(slider_), static_cast<QWidget*>(leave_),
                     static_cast<QWidget*>(speed_)})
    w->setEnabled(false);

  connect(open_, &QPushButton::clicked, this, &ReplayPanel::chooseFile);
  connect(play_, &QPushButton::toggled, this, &ReplayPanel::setPlaying);
  connect(slider_, &QSlider::valueChanged, this, [this](int i) {
    if (!state_ || i == state_->index) return;
    play_t_ = state_->traj.points[i].t;
    show(i);
  });
  connect(leave_, &QPushButton::clicked, this, &ReplayPanel::stop);
  connect(&timer_, &QTimer::timeout, this, &ReplayPanel::tick);
}

void ReplayPanel::chooseFile() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Replay trajectory"), QString(),
                                                 tr("Trajectories (%1);;All files (*)").arg(QString::fromStdString(trajectoryFileGlobs())));
  if (!f.isEmpty()) load(f, robot_->currentText());
}

bool ReplayPanel::load(const QString& path, const QString& robot, QString* error) {
  try {
    auto st = std::make_shared<ReplayState>();
    // Of a multi-arm URDF, the arms the file drives (the chains used are in the report).
    ReplayRobot rr = replayRobot(robot.toStdString());
    st->traj = loadTrajectory(path.toStdString());
    rr.pick(st->traj);
    st->models = rr.models;
    const ReplayCheck c = checkReplay(st->traj, st->models);
    const std::string text = replayReport(QFileInfo(path).fileName().toStdString(), robot.toStdString(), st->traj,
                                          st->models, c, 0, rr.notes);
    report_->setPlainText(QString::fromStdString(text));
    if (!c.joints_match) {
      if (error) *error = tr("the file's joints are not %1's").arg(robot);
      file_->setText(tr("%1 cannot be played on %2.").arg(QFileInfo(path).fileName(), robot));
      return false;
    }
    // End-effector path of each arm (core FK), drawn as a trail in the 3D view.
    st->ee_path.assign(st->models.size(), {});
    for (const TrajectoryPoint& p : st->traj.points) {
      const std::vector<Pose> ee = replayPoses(p, st->models);
      for (size_t a = 0; a < ee.size(); ++a) st->ee_path[a].push_back(ee[a].translation());
    }
    setPlaying(false);
    state_ = st;
    check_ = c;
    robot_->setCurrentText(robot);
    file_->setText(tr("%1 on %2: %3").arg(QFileInfo(path).fileName(), robot,
                                           c.ok() ? tr("checks passed") : tr("CHECKS FAILED, see below")));
    {
      const QSignalBlocker b(slider_);
      slider_->setRange(0, static_cast<int>(st->traj.points.size()) - 1);
      slider_->setValue(0);
    }
    for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(slider_), static_cast<QWidget*>(leave_),
                       static_cast<QWidget*>(speed_)})
      w->setEnabled(true);
    play_t_ = st->traj.points.front().t;
    view_->setReplay(state_);
    show(0);
    emit started();
    return true;
  } catch (const std::exception& e) {
    const QString why = QString::fromStdString(e.what());
    report_->setPlainText(tr("Cannot replay %1:\n%2").arg(path, why));
    file_->setText(tr("Not loaded; the view is unchanged."));
    if (error) *error = why;
    return false;
  }
}

void ReplayPanel::stop() {
  setPlaying(false);
  const bool was = state_ != nullptr;
  state_.reset();
  check_.reset();
  view_->setReplay(nullptr);
  for (QWidget* w : {static_cast<QWidget*>(play_), static_cast<QWidget*>(slider_), static_cast<QWidget*>(leave_),
                     static_cast<QWidget*>(speed_)})
    w->setEnabled(false);
  // As a fresh dock shows it: the check report belongs to the trajectory left (the robot
  // and speed picks are the user's and stay).
  file_->setText(tr("No trajectory loaded."));
  report_->clear();
  {
    const QSignalBlocker b(slider_);
    slider_->setRange(0, 99);  // a fresh QSlider's range
    slider_->setValue(0);
  }
  time_->clear();
  if (was) emit stopped();
}

void ReplayPanel::setPlaying(bool on) {
  if (on && state_) {
    if (state_->index >= static_cast<int>(state_->traj.points.size()) - 1) seek(0);  // replay from the start
    clock_.start();
    timer_.start(16);
  } else {
    timer_.stop();
  }
  const QSignalBlocker b(play_);
  play_->setChecked(timer_.isActive());
  play_->setText(timer_.isActive() ? tr("Pause") : tr("Play"));
}

void ReplayPanel::seek(int i) {
  if (!state_) return;
  i = std::clamp(i, 0, static_cast<int>(state_->traj.points.size()) - 1);
  play_t_ = state_->traj.points[i].t;
  show(i);
}

int ReplayPanel::index() const { return state_ ? state_->index : -1; }
QString ReplayPanel::report() const { return report_->toPlainText(); }

void ReplayPanel::tick() {
  if (!state_) return setPlaying(false);
  const double speed = speed_->currentText().chopped(1).toDouble();
  play_t_ += speed * clock_.restart() * 1e-3;
  const auto& P = state_->traj.points;
  // Last point at or before the playback time.
  const auto it = std::upper_bound(P.begin(), P.end(), play_t_,
                                   [](double t, const TrajectoryPoint& p) { return t < p.t; });
  const int i = std::max(0, static_cast<int>(it - P.begin()) - 1);
  show(i);
  if (i >= static_cast<int>(P.size()) - 1) setPlaying(false);
}

void ReplayPanel::show(int i) {
  state_->index = i;
  {
    const QSignalBlocker b(slider_);
    slider_->setValue(i);
  }
  time_->setText(tr("t = %1 s of %2 s").arg(state_->traj.points[i].t, 0, 'f', 2).arg(state_->traj.points.back().t, 0, 'f', 2));
  view_->update();
}

}  // namespace dal
