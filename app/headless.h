#pragma once
#include <string>
#include <vector>

namespace dal {
/// Runs the headless command line (see `dualarm-lab --help`). Returns the exit code:
/// 0 expectations passed, 1 an expectation (or a replay check) failed, 2 bad input.
int runHeadless(const std::vector<std::string>& args);
}  // namespace dal
