#include <algorithm>

#include "widgets/figures/figures.h"
#include "widgets/figures/plot_engine.h"

// A sweep's figure (core/sim/sweep.h's SweepFigure): one panel per quantity, one line per
// value of the second parameter, markers at the swept values.

namespace dal {

using namespace fig;

void renderSweepFigure(const SweepFigure& fig, const std::string& stem, unsigned formats) {
  Figure f;
  f.title = fig.title;
  f.cols = gridCols(static_cast<int>(fig.panels.size()));
  f.width = f.cols == 1 ? 1000 : 1200;
  f.panel_height = fig.panels.size() == 1 ? 520 : 280;
  for (const SweepPanel& sp : fig.panels) {
    Panel p;
    p.title = sp.title;
    p.xlabel = fig.xlabel;
    p.ylabel = sp.ylabel;
    p.xcats = fig.x_categories;
    p.legend = f.panels.empty();  // the groups are the same in every panel
    for (size_t k = 0; k < sp.series.size(); ++k) {
      const SweepSeries& ss = sp.series[k];
      Line l;
      l.color = paletteColor(k);
      l.label = ss.label;
      l.markers = true;
      for (size_t i = 0; i < ss.x.size() && i < ss.y.size(); ++i) l.pts.emplace_back(ss.x[i], ss.y[i]);
      p.lines.push_back(std::move(l));
    }
    f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) throw Error(stem + ": sweep figure has no panels");
  writeFigure(f, stem, formats);
}

}  // namespace dal
