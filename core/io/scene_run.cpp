#include "core/io/scene_run.h"

#include <cmath>
#include <cstdio>

#include "core/io/atomic_file.h"
#include "core/sim/quantity.h"
#include "core/model/message_text.h"

namespace dal {

namespace {
using ojson = nlohmann::ordered_json;

std::string fmt(double v) { return text::printed(v); }
}  // namespace

ojson jsonNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

SceneRun runSceneFile(const std::string& source, const Overrides& sets, const RunListener& listener) {
  SceneRun run;
  run.source = source;
  run.sets = sets;
  run.loaded = buildScene(readSceneSource(source), sets);
  runBuilt(run, listener);
  return run;
}

void runBuilt(SceneRun& run, const RunListener& listener) {
  if (listener.loaded) listener.loaded(run.loaded);
  run.sim = std::make_unique<Simulation>(run.loaded.scene);
  const double T = run.loaded.scene.duration;
  try {
    run.sim->run(-1, [&](double t) {
      if (listener.progress) listener.progress(t, T);
    });
  } catch (const std::exception& e) {
    throw Error(run.source + ": " + run.name + " failed at t = " + fmt(run.sim->t()) + " s: " + e.what());
  }
  run.result = evaluateRun(run.loaded.scene, *run.sim);
}

ojson runSummaryJson(const SceneRun& run) {
  const Scene& sc = run.loaded.scene;
  const RunResult& r = run.result;
  const Metrics& m = r.metrics;
  auto get = [&](const std::string& k) -> ojson {
    auto it = m.find(k);
    return it == m.end() ? ojson(nullptr) : jsonNumber(it->second);
  };
  ojson j;
  j["scene"] = sc.name;
  j["title"] = sc.title;
  j["source"] = run.source;
  ojson sets = ojson::array();
  for (const auto& [p, v] : run.sets) sets.push_back(p + "=" + v);
  j["overrides"] = sets;
  j["passed"] = r.passed;
  j["steps"] = m.count("steps") ? static_cast<long>(m.at("steps")) : 0;
  j["dt"] = sc.dt;
  j["duration"] = sc.duration;
  // The summary table of the catalogue: counts as integers (0 when nothing happened), the
  // rest null where the run has no finite value (no obstacle: no distance).
  for (const std::string& k : tableMetrics(kSummaryTable)) {
    const MetricInfo info = metricInfo(k);
    if (info.form && info.form->count)
      j[k] = static_cast<long>(m.count(k) ? m.at(k) : 0);
    else
      j[k] = get(k);
  }
  ojson ex = ojson::array();
  for (const auto& e : r.expectations) {
    ojson x;
    x["metric"] = e.e.metric;
    x["value"] = e.known ? jsonNumber(e.value) : ojson(nullptr);
    x["min"] = e.e.min ? ojson(*e.e.min) : ojson(nullptr);
    x["max"] = e.e.max ? ojson(*e.e.max) : ojson(nullptr);
    x["passed"] = e.known && e.passed;
    if (!e.known) x["problem"] = "unknown metric";
    ex.push_back(x);
  }
  j["expectations"] = ex;
  j["warnings"] = run.loaded.warnings;
  ojson mm = ojson::object();
  for (const auto& [k, v] : m) mm[k] = jsonNumber(v);
  j["metrics"] = mm;
  return j;
}

void writeRunFiles(const SceneRun& run, const std::string& dir, const ojson* summary) {
  writeFileAtomic(dir + "/trajectory.csv", trajectoryCsv(run.loaded.scene, run.sim->samples()));
  writeFileAtomic(dir + "/summary.json", (summary ? *summary : runSummaryJson(run)).dump(2) + "\n");
}

}  // namespace dal
