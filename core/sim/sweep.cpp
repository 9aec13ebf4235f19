#include "core/sim/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <thread>

#include "core/model/message_text.h"
#include "core/sim/quantity.h"

namespace dal {

std::vector<SweepChoice> sweepCombinations(const std::vector<SweepAxis>& axes) {
  for (const SweepAxis& a : axes)
    if (a.values.empty()) throw Error("sweep " + a.path + ": no values");
  std::vector<SweepChoice> out;
  SweepChoice c(axes.size(), 0);
  for (;;) {
    out.push_back(c);
    size_t k = axes.size();
    while (k > 0 && ++c[k - 1] == axes[k - 1].values.size()) c[--k] = 0;
    if (k == 0) break;
  }
  return out;
}

std::string sweepLabel(const std::vector<SweepAxis>& axes, const SweepChoice& c) {
  std::string s;
  for (size_t k = 0; k < axes.size() && k < c.size(); ++k)
    s += (k ? " " : "") + axes[k].path + "=" + axes[k].values[c[k]];
  return s;
}

namespace {
/// Thrown from a run's progress callback to stop it when the sweep is cancelled.
struct Cancelled {};
}  // namespace

SweepOutcome runSweep(const std::vector<Scene>& scenes, const SweepOptions& o) {
  SweepOutcome out;
  const size_t n = scenes.size();
  out.runs.assign(n, RunResult{});
  out.done.assign(n, false);
  const unsigned cores = o.workers ? o.workers : std::max(1u, std::thread::hardware_concurrency());
  out.workers = static_cast<unsigned>(std::min<size_t>(cores, std::max<size_t>(n, 1)));
  std::atomic<size_t> next{0};
  std::mutex report;  // one finished() call at a time; guards `finished`
  size_t finished = 0;
  auto cancelled = [&] { return o.cancel && o.cancel->load(std::memory_order_relaxed); };
  auto work = [&] {
    if (o.worker_start) o.worker_start();
    std::vector<Sample> buffer;  // one record's memory for all of this worker's runs
    for (size_t i; !cancelled() && (i = next.fetch_add(1)) < n;) {
      RunResult r;
      try {
        Simulation sim(scenes[i]);
        sim.recordInto(std::move(buffer));
        sim.run(-1, [&](double) {
          if (cancelled()) throw Cancelled{};
        });
        r = evaluateRun(scenes[i], sim);
        buffer = sim.takeSampleBuffer();
      } catch (const Cancelled&) {
        return;
      } catch (const std::exception& e) {
        r.error = e.what();
        r.passed = false;
      }
      std::lock_guard<std::mutex> lock(report);
      out.runs[i] = std::move(r);
      out.done[i] = true;
      ++finished;
      if (o.finished) o.finished(i, out.runs[i], {finished, n});
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < out.workers; ++w) pool.emplace_back(work);
    work();  // the caller's thread works too
    for (auto& t : pool) t.join();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cancelled = finished < n;
  return out;
}

std::vector<std::string> selectMetrics(const std::string& sel, const Metrics& m) {
  std::vector<std::string> out;
  if (!sel.empty() && sel.back() == '*') {
    const std::string pre = sel.substr(0, sel.size() - 1);
    for (const auto& [k, v] : m)
      if (k.rfind(pre, 0) == 0) out.push_back(k);
  } else if (m.count(sel)) {
    out.push_back(sel);
  }
  return out;
}

bool metricAppearsLater(const std::string& sel) {
  return sel.rfind("max_joint_limit_violation_", 0) == 0 || sel.rfind("fault_r_", 0) == 0;
}

std::vector<std::string> sweepColumns(const std::vector<RunResult>& runs, const std::vector<std::string>& selected) {
  std::vector<std::string> cols = tableMetrics(kSweepTable);
  std::vector<std::string> extra = selected;
  const std::vector<std::string> families = tableFamilies(kSweepTable);
  for (const RunResult& r : runs)
    for (const auto& [k, v] : r.metrics)
      for (const std::string& f : families)
        if (k.rfind(f, 0) == 0) extra.push_back(k);
  for (const std::string& k : extra)
    if (std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
  return cols;
}

namespace {
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string sweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepChoice>& combos,
                     const std::vector<RunResult>& runs, const std::vector<std::string>& cols,
                     const std::vector<size_t>* index) {
  std::string csv = "run";
  for (const SweepAxis& a : axes) csv += "," + csvField(a.path);
  csv += ",passed";
  for (const std::string& c : cols) csv += "," + c;
  csv += "\n";
  char buf[40];
  for (size_t i = 0; i < runs.size() && i < combos.size(); ++i) {
    csv += std::to_string((index ? (*index)[i] : i) + 1);
    for (size_t k = 0; k < axes.size(); ++k) csv += "," + csvField(axes[k].values[combos[i][k]]);
    csv += runs[i].passed ? ",1" : ",0";
    for (const std::string& c : cols) {
      const auto it = runs[i].metrics.find(c);
      if (it == runs[i].metrics.end() || !std::isfinite(it->second)) {
        csv += ",";
      } else {
        std::snprintf(buf, sizeof buf, ",%.17g", it->second);
        csv += buf;
      }
    }
    csv += "\n";
  }
  return csv;
}

SweepFigure sweepFigure(const std::string& sceneName, const std::string& selection,
                        const std::vector<SweepAxis>& axes, const std::vector<SweepChoice>& combos,
                        const std::vector<RunResult>& runs, const std::vector<bool>& done,
                        const std::vector<std::string>& metrics) {
  SweepFigure fig;
  if (axes.empty()) return fig;
  fig.title = (sceneName.empty() ? std::string("sweep") : sceneName) + ": " + selection + " against " + axes[0].path;
  fig.xlabel = axes[0].path;
  const std::vector<std::string>& xs = axes[0].values;
  std::vector<double> xv(xs.size());
  bool numeric = true;
  for (size_t i = 0; i < xs.size(); ++i) numeric &= text::finiteNumber(xs[i], xv[i]);
  if (!numeric) {
    fig.x_categories = xs;
    for (size_t i = 0; i < xs.size(); ++i) xv[i] = double(i);
  }
  const size_t groups = axes.size() > 1 ? axes[1].values.size() : 1;
  for (const std::string& metric : metrics) {
    SweepPanel p;
    p.metric = metric;
    p.title = metric;
    const MetricInfo info = metricInfo(metric);
    if (info.quantity) p.title += " — " + info.describe(metric);
    p.ylabel = metric;
    for (size_t g = 0; g < groups; ++g) {
      SweepSeries ser;
      if (axes.size() > 1) ser.label = axes[1].path + " = " + axes[1].values[g];
      for (size_t i = 0; i < combos.size() && i < runs.size(); ++i) {
        const SweepChoice& c = combos[i];
        bool match = axes.size() < 2 || c[1] == g;
        for (size_t k = 2; k < c.size(); ++k) match &= c[k] == 0;
        if (!match || i >= done.size() || !done[i]) continue;
        const auto it = runs[i].metrics.find(metric);
        ser.x.push_back(xv[c[0]]);
        ser.y.push_back(it != runs[i].metrics.end() && std::isfinite(it->second)
                            ? it->second
                            : std::numeric_limits<double>::quiet_NaN());
        ser.run.push_back(i);
      }
      p.series.push_back(std::move(ser));
    }
    fig.panels.push_back(std::move(p));
  }
  return fig;
}

}  // namespace dal
