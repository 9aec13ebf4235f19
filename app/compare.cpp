// Headless comparison (issue 15): the scene (run A) and a variant of it (run B, the same
// scene with --compare overrides or one of the scene's own comparisons), each checked
// against its own expectations, written side by side with the differences B - A.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/headless_cli.h"
#include "core/model/message_text.h"
#include "core/io/atomic_file.h"
#include "core/io/scene_io.h"
#include "core/sim/quantity.h"
#include "core/sim/simulation.h"
#include "widgets/figures/figures.h"

namespace dal::cli {

namespace {

using ojson = nlohmann::ordered_json;

std::string fmt(double v) { return text::printed(v); }

struct CompareRun {
  std::string tag;    ///< "A" or "B"
  std::string label;  ///< legend text naming the run by its overrides
  SceneRun run;       ///< its overrides are those summary.json lists
  std::string error;
};

/// The scene's comparison named by its label or its number (1-based), or an error listing
/// them all.
const Comparison& findComparison(const Scene& sc, const std::string& scene, const std::string& key) {
  char* end = nullptr;
  const long n = std::strtol(key.c_str(), &end, 10);
  for (size_t i = 0; i < sc.comparisons.size(); ++i)
    if (sc.comparisons[i].label == key || (end && *end == '\0' && n == long(i + 1)))
      return sc.comparisons[i];
  std::string known;
  for (size_t i = 0; i < sc.comparisons.size(); ++i)
    known += (i ? ", " : "") + std::to_string(i + 1) + " \"" + sc.comparisons[i].label + "\"";
  throw Error("--comparison " + key + ": " + scene +
              (sc.comparisons.empty() ? " suggests no comparisons (use --compare PATH=VALUE)"
                                      : " has no such comparison (it has " + known + ")"));
}

void runOne(CompareRun& r) {
  try {
    runBuilt(r.run);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
}

/// The compare table of the catalogue (the quantities that apply to either run), then whatever
/// either run's expectations name.
std::vector<std::string> compareRows(const CompareRun& a, const CompareRun& b) {
  std::vector<std::string> out = tableMetrics(kCompareTable, &a.run.loaded.scene);
  for (const std::string& k : tableMetrics(kCompareTable, &b.run.loaded.scene))
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  // In catalogue order whichever run a row came from.
  const std::vector<std::string> all = tableMetrics(kCompareTable);
  std::sort(out.begin(), out.end(), [&](const std::string& x, const std::string& y) {
    return std::find(all.begin(), all.end(), x) < std::find(all.begin(), all.end(), y);
  });
  for (const CompareRun* r : {&a, &b})
    for (const ExpectationResult& e : r->run.result.expectations)
      if (std::find(out.begin(), out.end(), e.e.metric) == out.end()) out.push_back(e.e.metric);
  return out;
}

double metricOr(const Metrics& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? std::nan("") : it->second;
}

ojson comparisonJson(const std::string& source, const CompareRun& a, const CompareRun& b,
                     const std::vector<std::vector<std::string>>& overrides) {
  ojson j;
  j["scene"] = a.run.loaded.scene.name;
  j["source"] = source;
  j["passed"] = a.run.result.passed && b.run.result.passed;
  const CompareRun* runs[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    const CompareRun& r = *runs[k];
    ojson x;
    x["label"] = r.label;
    x["overrides"] = overrides[k];
    x["passed"] = r.run.result.passed;
    ojson failed = ojson::array();
    for (const ExpectationResult& e : r.run.result.expectations)
      if (!(e.known && e.passed)) failed.push_back(e.e.metric);
    x["failed_expectations"] = failed;
    x["trajectory"] = std::string(k == 0 ? "a" : "b") + "/trajectory.csv";
    x["summary"] = std::string(k == 0 ? "a" : "b") + "/summary.json";
    j[k == 0 ? "a" : "b"] = x;
  }
  // Every metric either run has, with B - A where both are finite.
  std::set<std::string> names;
  for (const CompareRun* r : runs)
    for (const auto& [k, v] : r->run.result.metrics) names.insert(k);
  ojson m = ojson::object();
  for (const std::string& k : names) {
    const double va = metricOr(a.run.result.metrics, k), vb = metricOr(b.run.result.metrics, k);
    m[k] = {{"a", jsonNumber(va)}, {"b", jsonNumber(vb)}, {"b_minus_a", jsonNumber(vb - va)}};
  }
  j["metrics"] = m;
  return j;
}

}  // namespace

int runCompare(const Options& o) {
  if (!o.sweeps.empty()) throw Error("--compare and --sweep cannot be combined (run one or the other)");
  if (!o.export_format.empty()) throw Error("--compare and --export cannot be combined");
  const SceneSource src = readSceneSource(o.scene);
  const nlohmann::json jsonA = sceneJsonWithSets(src, o);

  CompareRun a, b;
  a.tag = "A";
  b.tag = "B";
  a.run.loaded = parseSceneJson(jsonA, o.scene);
  Comparison k;
  std::string option = "--compare";
  if (!o.comparison.empty()) {
    k = findComparison(a.run.loaded.scene, o.scene, o.comparison);
    option = "--comparison \"" + k.label + "\":";
  }
  k.set.insert(k.set.end(), o.compares.begin(), o.compares.end());
  b.run.loaded = parseVariant(jsonA, k, o.scene, option);
  // The overrides each summary.json lists: --set, B's own, then --duration.
  a.run.sets = o.sets;
  b.run.sets = o.sets;
  b.run.sets.insert(b.run.sets.end(), k.set.begin(), k.set.end());
  for (CompareRun* r : {&a, &b}) {
    r->run.source = o.scene;
    if (o.duration) r->run.sets.push_back({"sim.duration", *o.duration});
  }
  for (CompareRun* r : {&a, &b})  // the file's keys written twice, as buildScene adds them
    r->run.loaded.warnings.insert(r->run.loaded.warnings.end(), src.warnings.begin(), src.warnings.end());

  // Legends name each run by what was changed: A by its --set (if any), B by its label and
  // its overrides.
  const std::string overA = overridesLabel(a.run.sets), overB = overridesLabel(k.set);
  a.label = "A: " + (overA.empty() ? a.run.loaded.scene.name + " as in the file" : overA);
  b.label = "B: " + (k.label.empty() || k.label == overB ? overB
                                                         : k.label + (overB.empty() ? "" : " (" + overB + ")"));
  if (overB.empty() && k.label.empty()) b.label = "B: expectations changed only";
  for (CompareRun* r : {&a, &b}) r->run.name = "run " + r->tag + " (" + r->label + ")";

  if (!o.quiet)
    for (const CompareRun* r : {&a, &b})
      for (const auto& w : r->run.loaded.warnings) std::fprintf(stderr, "warning: %s: %s\n", r->tag.c_str(), w.c_str());
  if (!o.out.empty()) {
    ensureDir(o.out + "/a", "--out");
    ensureDir(o.out + "/b", "--out");
  }
  if (!o.figures.empty()) ensureDir(o.figures, "--figures");

  {
    // The runs are independent and deterministic: A on a second thread, B here.
    std::thread other([&] { runOne(a); });
    runOne(b);
    other.join();
  }
  for (const CompareRun* r : {&a, &b})
    if (!r->error.empty()) throw Error(r->error);

  if (!o.out.empty()) {
    std::vector<std::vector<std::string>> listed(2);
    for (int i = 0; i < 2; ++i) {
      const CompareRun& r = i == 0 ? a : b;
      ojson summary = runSummaryJson(r.run);
      summary["label"] = r.label;
      for (const auto& v : summary["overrides"]) listed[i].push_back(v.get<std::string>());
      writeRunFiles(r.run, o.out + (i == 0 ? "/a" : "/b"), &summary);
    }
    writeFileAtomic(o.out + "/comparison.json", comparisonJson(o.scene, a, b, listed).dump(2) + "\n");
  }
  if (!o.figures.empty()) {
    ensureGui();
    const FigureRun fa{&a.run.loaded.scene, &a.run.sim->samples(), a.label};
    const FigureRun fb{&b.run.loaded.scene, &b.run.sim->samples(), b.label};
    const auto stems = renderCompareFigures(fa, fb, o.figures);
    if (!o.quiet)
      std::fprintf(stderr, "figures: %zu written to %s (%s ...)\n", stems.size(), o.figures.c_str(),
                   stems.empty() ? "" : stems.front().c_str());
  }
  if (!o.quiet) {
    for (const CompareRun* r : {&a, &b}) {
      int passed = 0;
      for (const auto& e : r->run.result.expectations) passed += e.known && e.passed;
      std::printf("%s: %s (%d/%zu expectations, %d steps of %g s)\n", r->label.c_str(),
                  r->run.result.passed ? "passed" : "FAILED", passed, r->run.result.expectations.size(),
                  r->run.sim->steps(), r->run.loaded.scene.dt);
      for (const auto& e : r->run.result.expectations)
        std::printf("  %s %s\n", r->tag.c_str(), expectationLine(e, r->run.result.metrics).c_str());
    }
    std::printf("%-32s %14s %14s %14s\n", "metric", "A", "B", "B - A");
    for (const std::string& m : compareRows(a, b)) {
      const double va = metricOr(a.run.result.metrics, m), vb = metricOr(b.run.result.metrics, m);
      auto cell = [](double v) { return std::isfinite(v) ? fmt(v) : std::string("-"); };
      std::printf("%-32s %14s %14s %14s\n", m.c_str(), cell(va).c_str(), cell(vb).c_str(),
                  cell(vb - va).c_str());
    }
    std::printf("compare: A %s, B %s\n", a.run.result.passed ? "passed" : "FAILED",
                b.run.result.passed ? "passed" : "FAILED");
  }
  return a.run.result.passed && b.run.result.passed ? 0 : 1;
}

}  // namespace dal::cli
