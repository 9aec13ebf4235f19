// Fuzz target: the four trajectory importers. The first byte picks the format
// (0 baxter-csv, 1 ros-yaml, 2 krl, 3 plain csv, 4 plain csv with the rest split at the
// first NUL into CSV and metadata JSON); the rest is the file text. Only dal::Error may
// escape. What an importer returns must pass checkTrajectory (trajectory_io.h: "Structural
// check every exporter and importer applies") and survive resample.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/export/trajectory_export.h"
#include "core/io/trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > (1u << 20)) return 0;
  const int format = data[0] % 5;
  std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  dal::Trajectory tr;
  try {
    switch (format) {
      case 0: tr = dal::parseBaxterCsv(text, "fuzz.csv"); break;
      case 1: tr = dal::parseRosYaml(text, "fuzz.yaml"); break;
      case 2: tr = dal::parseKrl(text, "fuzz.src"); break;
      case 3: tr = dal::parsePlainCsv(text, "fuzz.csv"); break;
      default: {
        const size_t nul = text.find('\0');
        const std::string csv = text.substr(0, nul);
        const std::string meta = nul == std::string::npos ? "" : text.substr(nul + 1);
        tr = dal::parsePlainCsv(csv, "fuzz.csv", meta);
      }
    }
  } catch (const dal::Error&) {
    return 0;
  }
  try {
    dal::checkTrajectory(tr, "fuzz");
  } catch (const dal::Error& e) {
    std::fprintf(stderr, "importer returned a trajectory checkTrajectory refuses: %s\n", e.what());
    std::abort();
  }
  // Resample only short trajectories (the sample count is duration * rate).
  const double T = tr.points.back().t - tr.points.front().t;
  if (T < 100) {
    try {
      const dal::Trajectory r = dal::resample(tr, 10);
      dal::checkTrajectory(r, "fuzz resampled");
    } catch (const dal::Error& e) {
      std::fprintf(stderr, "resample of an accepted trajectory failed: %s\n", e.what());
      std::abort();
    }
  }
  // Exporters may refuse (wrong joints for the format) but only with dal::Error.
  try { (void)dal::toPlainCsv(tr); } catch (const dal::Error&) {}
  try { (void)dal::toRosYaml(tr); } catch (const dal::Error&) {}
  try { (void)dal::toKrl(tr); } catch (const dal::Error&) {}
  try { (void)dal::toBaxterCsv(tr); } catch (const dal::Error&) {}
  return 0;
}
