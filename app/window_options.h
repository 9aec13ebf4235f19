#pragma once
// The window's command-line options in one table: gui.cpp parses them with
// QCommandLineParser, and main.cpp lists them for --help before any Qt application
// exists (so --help needs no display), from the same text.

namespace dal {

struct WindowOption {
  const char* name;
  const char* value;  ///< value name, nullptr for a flag
  const char* help;
  const char* fallback;  ///< default value, nullptr for none
};

inline constexpr WindowOption kWindowOptions[] = {
    {"screenshot", "FILE", "Render the window after some frames to FILE (PNG) and exit.", nullptr},
    {"frames", "N", "Frames to run before the screenshot (default 90).", "90"},
    {"size", "WxH", "Window size WxH (default 1280x800).", "1280x800"},
    {"play", nullptr, "Start playing at once.", nullptr},
    {"presentation", nullptr, "Start in presentation mode (F5).", nullptr},
    {"comparison", "N|LABEL", "Start in compare mode with the scene's comparison N (1-based) or LABEL.", nullptr},
    {"split", nullptr, "With --comparison: run A and run B side by side (View > Compare side by side).", nullptr},
};

}  // namespace dal
