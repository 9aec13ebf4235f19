// dualarm-lab: the GUI by default, or `--headless` for scene runs, exports and replays.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "app/headless.h"

#ifdef DAL_WITH_GUI
#include "app/gui.h"
#endif

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  bool headless = false;
  for (const auto& a : args) headless |= a == "--headless" || a == "--help" || a == "-h";
  if (headless) return dal::runHeadless(args);
#ifdef DAL_WITH_GUI
  return dal::runGui(argc, argv);
#else
  std::fprintf(stderr, "dualarm-lab was built without the GUI; use --headless (see --help)\n");
  return 2;
#endif
}
