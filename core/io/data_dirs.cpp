#include "core/io/data_dirs.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace dal {

namespace {

std::string lookUp(const char* env, const char* sub, const char* sourceDir) {
  if (const char* e = std::getenv(env); e && *e) return e;
  const std::string installed = installedDataDir();
  std::error_code ec;
  if (!installed.empty() && fs::is_directory(installed + "/" + sub, ec)) return installed + "/" + sub;
  if (fs::is_directory(sourceDir, ec)) return sourceDir;
  return installed.empty() ? std::string(sourceDir) : installed + "/" + sub;
}

}  // namespace

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return exe.parent_path().string();
}

std::string installedDataDir() {
  const std::string exe = executableDir();
  if (exe.empty()) return {};
  // Lexically normal: messages and --version show /usr/share/dualarm-lab, not /usr/bin/../share.
  return (fs::path(exe) / DAL_DATA_REL).lexically_normal().string();
}

std::string scenesDir() { return lookUp("DAL_SCENES_DIR", "scenes", DAL_SOURCE_SCENES_DIR); }
std::string robotsDir() { return lookUp("DAL_ROBOTS_DIR", "robots", DAL_SOURCE_ROBOTS_DIR); }
std::string lessonsDir() { return lookUp("DAL_LESSONS_DIR", "lessons", DAL_SOURCE_LESSONS_DIR); }

}  // namespace dal
