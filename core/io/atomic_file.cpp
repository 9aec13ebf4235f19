#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/model/types.h"

namespace dal {

namespace {
std::string reason() { return std::strerror(errno); }

std::string dirOf(const std::string& path) {
  const auto k = path.find_last_of('/');
  if (k == std::string::npos) return ".";
  return k == 0 ? "/" : path.substr(0, k);
}
}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path.empty()) throw Error("cannot write: empty file name");
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(path + ": is a directory, not a file");
  std::string tmpl = path + ".tmp-XXXXXX";
  fd_ = ::mkstemp(tmpl.data());
  if (fd_ < 0) throw Error(path + ": cannot create a file in " + dirOf(path) + ": " + reason());
  tmp_ = tmpl;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
}

void AtomicFile::fail(const std::string& what) {
  const std::string why = reason();
  discard();
  throw Error(path_ + ": " + what + ": " + why);
}

void AtomicFile::write(const void* data, size_t n) {
  if (fd_ < 0) throw Error(path_ + ": write after the file was closed");
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    p += w;
    n -= static_cast<size_t>(w);
    written_ += static_cast<size_t>(w);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw Error(path_ + ": commit after the file was closed");
  if (::fsync(fd_) != 0 || ::fchmod(fd_, 0644) != 0) fail("flush failed");
  // close() is where some file systems (NFS) report a full disk.
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("flush failed");
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail("rename failed");
  tmp_.clear();
  // Make the rename itself durable.
  const int dfd = ::open(dirOf(path_).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.write(contents.data(), contents.size());
  f.commit();
}

std::string readFile(const std::string& path, size_t max_bytes) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot open: " + reason());
  if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, not a file");
  if (static_cast<size_t>(st.st_size) > max_bytes)
    throw Error(path + ": file is " + std::to_string(st.st_size) + " bytes, more than the " +
                std::to_string(max_bytes) + " accepted");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read: " + reason());
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return ss.str();
}

}  // namespace dal
