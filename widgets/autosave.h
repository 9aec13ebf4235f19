#pragma once
// Crash recovery files. Each window autosaves its unsaved scene to a file of its own in the
// recovery directory (autosave-<pid>-<time>-<n>.json), held by a QLockFile while the window
// lives. A file whose lock nobody holds (the process died, or the window was destroyed
// without a clean close) is an orphan: the next start claims each one and offers it back.
// Separate files are what keep two windows, or two instances, from overwriting each other's
// edits; the lock is what keeps a running window's file from being taken as an orphan.
#include <QDateTime>
#include <QLockFile>
#include <QString>
#include <memory>
#include <string>
#include <vector>

namespace dal {

class Autosave {
 public:
  Autosave();
  /// Releases the lock and keeps the file: a window that goes without a clean close leaves
  /// its edits to the next start.
  ~Autosave();
  Autosave(const Autosave&) = delete;
  Autosave& operator=(const Autosave&) = delete;

  /// DAL_RECOVERY_DIR if set, else <app data>/recovery; created if missing.
  static QString directory();
  /// This window's file (it exists only while there are unsaved edits).
  const QString& path() const { return path_; }
  /// Writes `text` atomically (QSaveFile), locking the file first; false if it cannot
  /// (unwritable directory, lock taken). Skips the write when the text is unchanged.
  bool write(const std::string& text);
  /// The edits are saved or deliberately dropped: the file and its lock go.
  void remove();

  /// An autosave left by a window that is gone, claimed (locked) by this process while it
  /// is offered, so that two starting instances cannot both take it.
  struct Orphan {
    QString path;
    QDateTime saved;  ///< last write
    std::unique_ptr<QLockFile> lock;
    /// Deletes the file and releases it (after recovering or discarding it).
    void discard();
  };
  /// Every orphaned autosave in directory(), oldest first.
  static std::vector<Orphan> claimOrphans();

 private:
  QString path_;
  std::unique_ptr<QLockFile> lock_;
  std::string last_;  ///< text of the last write
};

}  // namespace dal
