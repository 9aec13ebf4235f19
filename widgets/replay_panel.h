#pragma once
// Replay dock: loads an exported trajectory (any format), checks it against a robot model
// with core's checkReplay (joints, limits, velocity consistency, relative-pose drift),
// and plays it in the 3D view with a timeline, play/pause and speed.
#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <optional>

#include "core/export/robot_export.h"
#include "widgets/view3d.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSlider;

namespace dal {

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(View3D* view, QWidget* parent = nullptr);

  /// Loads and checks `path` on robot `robot` (baxter, lwr4plus, jaco2 or a model file).
  /// A file that cannot be read or whose joints do not match the robot is reported and not
  /// played (the view keeps what it showed); false then, with the reason in *error.
  bool load(const QString& path, const QString& robot, QString* error = nullptr);
  /// Asks for a file (and uses the robot chosen in the panel).
  void chooseFile();
  /// Leaves the replay; the 3D view shows the scene again.
  void stop();
  bool active() const { return state_ != nullptr; }
  bool playing() const { return timer_.isActive(); }
  void setPlaying(bool on);
  void seek(int index);
  int index() const;
  QString report() const;
  const ReplayCheck* check() const { return check_ ? &*check_ : nullptr; }

 signals:
  void started();  ///< a replay is shown
  void stopped();

 private:
  void tick();
  void show(int index);

  View3D* view_;
  std::shared_ptr<ReplayState> state_;
  std::optional<ReplayCheck> check_;
  QTimer timer_;
  QElapsedTimer clock_;
  double play_t_ = 0;  ///< trajectory time shown, s

  QComboBox *robot_, *speed_;
  QLabel* file_;
  QPlainTextEdit* report_;
  QPushButton *open_, *play_, *leave_;
  QSlider* slider_;
  QLabel* time_;
};

}  // namespace dal
