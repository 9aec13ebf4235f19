// dualarm-lab: the GUI by default, or `--headless` for scene runs, exports and replays.
#include <cstdio>
#include <string>
#include <vector>

#include "app/headless.h"
#include "app/headless_cli.h"
#include "app/window_options.h"
#include "core/io/data_dirs.h"

#ifdef DAL_WITH_GUI
#include "app/gui.h"
#endif

namespace {

// Answered before any QGuiApplication/QApplication exists: a package's --version, or a
// look at --help over ssh or in CI, must not need a display.
void printHelp() {
  std::printf(
      "usage:\n"
      "  dualarm-lab [SCENE] [window options]\n"
      "  dualarm-lab --version\n"
      "\n");
#ifdef DAL_WITH_GUI
  std::printf("Opens the window on SCENE (default: the sandbox preset). Window options:\n");
  for (const dal::WindowOption& o : dal::kWindowOptions) {
    const std::string left = std::string("--") + o.name + (o.value ? std::string(" ") + o.value : "");
    std::printf("  %-22s %s\n", left.c_str(), o.help);
  }
#else
  std::printf("This build has no window (DAL_BUILD_GUI=OFF): only the headless runs below.\n");
#endif
  std::printf(
      "\n"
      "Shipped presets: %s\n"
      "(set DAL_SCENES_DIR, DAL_ROBOTS_DIR, DAL_LESSONS_DIR to use other folders; a scene's\n"
      "relative robot paths are read from the scene file's folder)\n"
      "\n"
      "Headless runs, without a window or a display:\n",
      dal::scenesDir().c_str());
  std::printf("%s", dal::cli::usage().c_str());
}

void printVersion() {
  std::printf("dualarm-lab %s\nscenes:  %s\nrobots:  %s\nlessons: %s\n", DAL_VERSION,
              dal::scenesDir().c_str(), dal::robotsDir().c_str(), dal::lessonsDir().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  bool headless = false;
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      printHelp();
      return 0;
    }
    if (a == "--version") {
      printVersion();
      return 0;
    }
    headless |= a == "--headless";
  }
  if (headless) return dal::runHeadless(args);
#ifdef DAL_WITH_GUI
  return dal::runGui(argc, argv);
#else
  std::fprintf(stderr, "dualarm-lab was built without the GUI; use --headless (see --help)\n");
  return 2;
#endif
}
