#pragma once
// The plotted quantities as the widgets read them: the core catalogue (core/sim/quantity.h)
// with its words as QStrings. No quantity is listed here; a new one is an entry there.
#include <QString>
#include <functional>
#include <vector>

#include "core/sim/quantity.h"
#include "core/sim/simulation.h"

namespace dal {

/// The plot menus offer the catalogue's plotted quantities, which come first in QuantityId.
using PlotQuantity = QuantityId;
constexpr int kPlotQuantities = kPlottedQuantities;

struct PlotSeries {
  QString name;                               ///< legend / read-out / CSV column name
  std::function<double(const Sample&)> value;
  bool reference = false;                     ///< a limit, bound or threshold (dashed)
  int color = -1;                             ///< palette index (-1: the series' own index)
};

struct QuantityInfo {
  PlotQuantity id;
  QString title;     ///< with the equation number
  QString unit;
  QString equation;  ///< what is plotted, for the tooltip
  QString reference; ///< what the dashed lines are ("" when none)
  std::function<bool(const Scene&)> applies;
  std::function<std::vector<PlotSeries>(const Scene&)> series;
};

const QuantityInfo& quantityInfo(PlotQuantity q);
QString plotName(PlotQuantity q);
/// "A1", "B3" (jointLabel of the catalogue, as a QString).
inline QString jointName(const Scene& s, int i) { return QString::fromStdString(jointLabel(s, i)); }

/// What share of the absolute task's velocity (5.2) the command of sample x delivers:
/// "J_A dq gives 61 % of xdot_A + K e_A (0.19 of 0.31 m/s)"; empty without an absolute task.
/// The successive projection (3.26) can hold it below 1 while s = 1 (a path lag SNS does
/// not cause). Read from the sample (Sample::absolute), as recorded with the scene of its step.
QString absoluteShareText(const Sample& x);

// sampleNear (the sample nearest a time) is the catalogue's, core/sim/quantity.h.

}  // namespace dal
