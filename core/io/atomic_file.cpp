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

void writeFileAtomic(const std::string& path, const std::string& contents) {
  if (path.empty()) throw Error("cannot write: empty file name");
  struct stat st{};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(path + ": is a directory, not a file");
  std::string tmpl = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw Error(path + ": cannot create a file in " + dirOf(path) + ": " + reason());
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = reason();
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw Error(path + ": write failed: " + why);
    }
    p += w;
    left -= static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0 || ::fchmod(fd, 0644) != 0) {
    const std::string why = reason();
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw Error(path + ": flush failed: " + why);
  }
  ::close(fd);
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(tmpl.c_str());
    throw Error(path + ": rename failed: " + why);
  }
  // Make the rename itself durable.
  const int dfd = ::open(dirOf(path).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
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
