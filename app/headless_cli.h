#pragma once
// Internal to the headless runner (app/headless*.cpp): parsed options and shared helpers.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/scene_io.h"

namespace dal::cli {

struct Sweep {
  std::string path;
  std::vector<std::string> values;
};

struct Options {
  bool help = false, quiet = false, force = false;
  std::string scene;
  std::optional<std::string> duration;  ///< seconds, as typed (applied as sim.duration)
  std::string out, figures;
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<Sweep> sweeps;
  std::string sweep_metric;
  std::string export_format;
  double rate = 100;                    ///< Hz
  std::string robot;
  std::string replay;
  std::optional<double> max_drift;      ///< m
};

/// A scene file read as JSON, before any override.
struct SceneSource {
  std::string path;
  nlohmann::json json;
};

/// Reads the file; JSON syntax errors are reported as parseScene words them.
SceneSource readSceneSource(const std::string& path);
/// Applies --set, --duration and `extra` (sweep values) in that order, then parses, so
/// every error names the same JSON path the file uses.
LoadResult buildScene(const SceneSource& src, const Options& o,
                      const std::vector<std::pair<std::string, std::string>>& extra = {});
/// Whole string is a finite number.
bool isNumber(const std::string& s, double& v);
/// Creates `dir` (and parents); throws dal::Error naming the option and the directory.
void ensureDir(const std::string& dir, const std::string& option);
/// Non-finite numbers become null.
nlohmann::ordered_json jsonNumber(double v);

int runExport(const Options& o);
int runReplay(const Options& o);

extern const char* const kUsage;

}  // namespace dal::cli
