#pragma once
// The open scene as an editable document (after Tiled's Document): owns the Scene value and
// a QUndoStack; every edit is a QUndoCommand holding the scene before and after, and views
// subscribe to the typed changed() signal. A drag is one undo step: commands pushed between
// beginDrag() and endDrag() merge (mergeWith) into the first.
#include <QObject>
#include <QString>
#include <QUndoStack>

#include "core/model/scene.h"

namespace dal {

class Document : public QObject {
  Q_OBJECT
 public:
  /// What an edit touched; the simulation decides from it whether a live setScene is
  /// enough (tasks, obstacles, target) or the run must restart (arms, bases, q0).
  enum Change : unsigned {
    Target = 1u << 0,
    Obstacles = 1u << 1,
    Arms = 1u << 2,       ///< bases, q0, links: needs a reset
    PathShape = 1u << 3,  ///< waypoints / path shape
    Tasks = 1u << 4,
    Controller = 1u << 5,
    Faults = 1u << 6,
    Everything = 0xffffu  ///< a new scene was loaded
  };
  Q_DECLARE_FLAGS(Changes, Change)

  explicit Document(QObject* parent = nullptr);

  const Scene& scene() const { return scene_; }
  QUndoStack* undoStack() { return &undo_; }
  const QString& filePath() const { return path_; }
  bool isModified() const { return !undo_.isClean(); }

  /// Loads a file; on error throws dal::Error (the current scene is kept).
  void load(const QString& path);
  /// Replaces the whole scene (new document state, clears the undo stack).
  void setScene(const Scene& s, const QString& path);
  /// Writes the scene with core saveScene (atomic); throws dal::Error on failure.
  void save(const QString& path);

  /// Pushes an edit: `after` replaces the scene; `what` says what changed.
  void edit(const Scene& after, Changes what, const QString& text);

  void beginDrag();
  void endDrag();
  bool dragging() const { return drag_ != 0; }

  // Convenience edits used by the views and panels.
  void setTarget(const Vec3& p);
  void moveObstacle(int i, const Vec3& c);
  void addObstacle(const Obstacle& o);
  void removeObstacle(int i);
  void moveBase(int arm, const Vec3& p);
  void moveWaypoint(int task, int point, const Vec3& p);

  /// Index of the absolute task, -1 if none.
  int absoluteTask() const;

  /// Applies `s` and emits changed (used by the undo commands).
  void apply(const Scene& s, Changes what);

 signals:
  void changed(dal::Document::Changes what);
  void fileChanged(const QString& path);

 private:
  Scene scene_;
  QUndoStack undo_;
  QString path_;
  int drag_ = 0;       ///< current drag serial (0 = none)
  int drag_serial_ = 0;
  friend class SceneCommand;
};

/// The path a dragged target becomes: hold at p. Stored as a single waypoint at t = 0, which
/// the scene file can write and read back (a "hold" path keeps no point in the file format).
Path holdAt(const Vec3& p);

}  // namespace dal

Q_DECLARE_OPERATORS_FOR_FLAGS(dal::Document::Changes)
