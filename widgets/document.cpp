#include "widgets/document.h"

#include <QUndoCommand>

#include "core/io/scene_io.h"

namespace dal {

Path holdAt(const Vec3& p) {
  Path h;
  h.kind = Path::Kind::Waypoints;
  h.points = {p};
  h.times = {0.0};
  return h;
}

/// One edit: the scene before and after. Commands of the same drag merge.
class SceneCommand : public QUndoCommand {
 public:
  SceneCommand(Document* d, Scene before, Scene after, Document::Changes what, const QString& text,
               int drag)
      : QUndoCommand(text), d_(d), before_(std::move(before)), after_(std::move(after)),
        what_(what), drag_(drag) {}
  void undo() override { d_->apply(before_, what_); }
  void redo() override { d_->apply(after_, what_); }
  int id() const override { return drag_ ? 1 : -1; }
  bool mergeWith(const QUndoCommand* other) override {
    auto* o = dynamic_cast<const SceneCommand*>(other);
    if (!o || o->drag_ != drag_ || drag_ == 0) return false;
    after_ = o->after_;
    what_ |= o->what_;
    return true;
  }

 private:
  Document* d_;
  Scene before_, after_;
  Document::Changes what_;
  int drag_;
};

Document::Document(QObject* parent) : QObject(parent) {}

void Document::load(const QString& path) {
  LoadResult r = loadScene(path.toStdString());  // throws with the file and the JSON path
  setScene(r.scene, path);
}

void Document::setScene(const Scene& s, const QString& path) {
  undo_.clear();
  scene_ = s;
  path_ = path;
  undo_.setClean();
  emit fileChanged(path_);
  emit changed(Everything);
}

void Document::save(const QString& path) {
  saveScene(scene_, path.toStdString());
  path_ = path;
  undo_.setClean();
  emit fileChanged(path_);
}

void Document::edit(const Scene& after, Changes what, const QString& text) {
  undo_.push(new SceneCommand(this, scene_, after, what, text, drag_));
}

void Document::apply(const Scene& s, Changes what) {
  scene_ = s;
  emit changed(what);
}

void Document::beginDrag() { drag_ = ++drag_serial_; }
void Document::endDrag() { drag_ = 0; }

int Document::absoluteTask() const {
  for (size_t i = 0; i < scene_.tasks.size(); ++i)
    if (scene_.tasks[i].type == TaskType::Absolute) return static_cast<int>(i);
  return -1;
}

void Document::setTarget(const Vec3& p) {
  const int k = absoluteTask();
  if (k < 0) return;
  Scene s = scene_;
  s.tasks[k].path = holdAt(p);
  edit(s, Target, tr("Move target"));
}

void Document::moveObstacle(int i, const Vec3& c) {
  if (i < 0 || i >= static_cast<int>(scene_.obstacles.size())) return;
  Scene s = scene_;
  s.obstacles[i].center = c;
  edit(s, Obstacles, tr("Move obstacle"));
}

void Document::addObstacle(const Obstacle& o) {
  Scene s = scene_;
  s.obstacles.push_back(o);
  edit(s, Obstacles, tr("Add obstacle"));
}

void Document::removeObstacle(int i) {
  if (i < 0 || i >= static_cast<int>(scene_.obstacles.size())) return;
  Scene s = scene_;
  s.obstacles.erase(s.obstacles.begin() + i);
  edit(s, Obstacles, tr("Delete obstacle"));
}

void Document::moveBase(int arm, const Vec3& p) {
  if (arm < 0 || arm >= static_cast<int>(scene_.arms.size())) return;
  Scene s = scene_;
  s.arms[arm].base.translation() = p;
  edit(s, Arms, tr("Move base"));
}

void Document::moveWaypoint(int task, int point, const Vec3& p) {
  if (task < 0 || task >= static_cast<int>(scene_.tasks.size())) return;
  Scene s = scene_;
  auto& path = s.tasks[task].path;
  if (path.kind == Path::Kind::Waypoints && point >= 0 && point < static_cast<int>(path.points.size()))
    path.points[point] = p;
  else if (path.kind == Path::Kind::Line && point == 0)
    path.from = p;
  else if (path.kind == Path::Kind::Line && point == 1)
    path.to = p;
  else if (path.kind == Path::Kind::Circle && point == 0)
    path.center = p;
  else
    return;
  edit(s, PathShape, tr("Move waypoint"));
}

}  // namespace dal
