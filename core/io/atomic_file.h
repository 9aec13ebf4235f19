#pragma once
// Crash-safe file writing: write a temporary file beside the target, flush it to disk,
// then rename it over the target. An interrupted write never leaves a half file and never
// damages the existing one.
#include <cstddef>
#include <string>

namespace dal {

/// A file written in pieces and put in place whole: the pieces go to a temporary file
/// beside `path` (same directory, so the rename cannot cross file systems); commit()
/// flushes it and renames it over `path`. Destroyed uncommitted (a failure, a cancel) it
/// removes the temporary file: nothing is left and an existing `path` is untouched.
/// Every failure throws dal::Error naming `path` and the reason (directory missing, not
/// writable, disk full...), and removes the temporary file first.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, size_t n);
  void commit();
  /// Removes the temporary file now (as the destructor does); idempotent.
  void discard() noexcept;
  const std::string& path() const { return path_; }
  size_t bytesWritten() const { return written_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  std::string path_, tmp_;
  int fd_ = -1;
  size_t written_ = 0;
};

/// Writes `contents` to `path` atomically (one AtomicFile). Throws dal::Error naming the
/// path and the reason. The old file is untouched on failure.
void writeFileAtomic(const std::string& path, const std::string& contents);

/// Reads a whole file. Throws dal::Error naming the path for: missing, a directory, not
/// readable, larger than max_bytes.
std::string readFile(const std::string& path, size_t max_bytes = 16u << 20);

}  // namespace dal
