#include "widgets/autosave.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QSaveFile>
#include <QStandardPaths>
#include <algorithm>

namespace dal {

namespace {

// Age never makes a lock stale (a window may sit for days with unsaved edits); only a
// holder that no longer runs does (QLockFile checks the pid, and flock on Linux).
std::unique_ptr<QLockFile> makeLock(const QString& file) {
  auto l = std::make_unique<QLockFile>(file + ".lock");
  l->setStaleLockTime(0);
  return l;
}

}  // namespace

Autosave::Autosave() {
  static int serial = 0;
  // pid + start time + serial: unique among live windows and never the name of an orphan
  // left by an earlier process that had the same pid.
  path_ = QDir(directory()).filePath(QStringLiteral("autosave-%1-%2-%3.json")
                                         .arg(QCoreApplication::applicationPid())
                                         .arg(QDateTime::currentMSecsSinceEpoch())
                                         .arg(++serial));
  lock_ = makeLock(path_);
}

Autosave::~Autosave() = default;  // QLockFile's destructor unlocks; the file stays

QString Autosave::directory() {
  const QByteArray env = qgetenv("DAL_RECOVERY_DIR");
  const QString dir = !env.isEmpty()
                          ? QString::fromLocal8Bit(env)
                          : QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
  QDir().mkpath(dir);
  return dir;
}

bool Autosave::write(const std::string& text) {
  if (!lock_->isLocked() && !lock_->tryLock(0)) return false;
  if (text == last_ && QFileInfo::exists(path_)) return true;
  QSaveFile f(path_);
  if (!f.open(QIODevice::WriteOnly)) return false;
  f.write(text.data(), static_cast<qint64>(text.size()));
  if (!f.commit()) return false;
  last_ = text;
  return true;
}

void Autosave::remove() {
  QFile::remove(path_);
  last_.clear();
  if (lock_->isLocked()) lock_->unlock();
}

void Autosave::Orphan::discard() {
  QFile::remove(path);
  if (lock) lock->unlock();
}

std::vector<Autosave::Orphan> Autosave::claimOrphans() {
  std::vector<Orphan> out;
  const QDir d(directory());
  for (const QFileInfo& fi : d.entryInfoList({"autosave-*.json"}, QDir::Files)) {
    auto lock = makeLock(fi.filePath());
    if (!lock->tryLock(0)) continue;  // a live window's file (or another start claimed it)
    // Re-check after locking: the owner may have removed it (clean save) just before.
    if (!QFileInfo::exists(fi.filePath())) {
      lock->unlock();
      continue;
    }
    out.push_back({fi.filePath(), QFileInfo(fi.filePath()).lastModified(), std::move(lock)});
  }
  std::sort(out.begin(), out.end(), [](const Orphan& a, const Orphan& b) { return a.saved < b.saved; });
  return out;
}

}  // namespace dal
