#pragma once
// Where the shipped data (presets, robot models, lessons) is found at run time, so that one
// binary works from its build folder and installed under any prefix (issue 27).
#include <string>

namespace dal {

/// Directory of the running executable (from /proc/self/exe, symlinks resolved); empty when
/// the system does not tell.
std::string executableDir();

/// <executable dir>/../share/dualarm-lab (the relative path follows the install layout
/// CMake was configured with); empty when the executable's directory is unknown.
std::string installedDataDir();

/// The directory of one kind of shipped data, first match of:
///  1. the environment variable (DAL_SCENES_DIR, DAL_ROBOTS_DIR, DAL_LESSONS_DIR), when set;
///  2. installedDataDir()/<scenes|robots|lessons>, when it exists (an installed program);
///  3. the source tree's folder, when it exists (a run from the build tree);
///  4. else the installed location of 2., so that a message names where the data belongs.
std::string scenesDir();
std::string robotsDir();
std::string lessonsDir();

}  // namespace dal
