#pragma once

namespace dal {

/// Opens the main window on the scene given on the command line (default
/// scenes/sandbox.json). `--screenshot FILE [--frames N] [--size WxH]` runs N frames,
/// writes the window to FILE (PNG) and exits. Returns the application's exit code.
int runGui(int argc, char** argv);

}  // namespace dal
