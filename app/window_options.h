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
    {"clip", "FILE.gif", "Run the scene, write a clip of it (animated GIF, at --size, scale --scale) and exit; "
     "no window is shown, and without a display none is needed.", nullptr},
    {"clip-range", "A:B", "With --clip: simulated seconds A to B (default: the whole run).", nullptr},
    {"fps", "N", "With --clip: frames per simulated second (default 15).", "15"},
    {"picture", "FILE", "Run the scene, write a picture (PNG/JPEG, or SVG but for the window) of --picture-target "
     "at --size and exit.", nullptr},
    {"picture-target", "WHAT", "scene, plot1, plot2, plots or window (default scene).", "scene"},
    {"scale", "S", "With --clip or --picture: device pixels per layout pixel (default: height / 540).", "0"},
    {"fit", nullptr, "With --clip or --picture: fit the arms, obstacles and path (default when no window is shown).", nullptr},
};

}  // namespace dal
