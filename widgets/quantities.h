#pragma once
// The catalogue of plotted quantities: one entry per quantity (title, unit, equation) and
// the series it draws for a scene, each with the reader that takes its value from a recorded
// Sample and whether it is a reference line (limit, bound, threshold: dashed and labelled).
// The plots, their hover read-out and their CSV read this table; so can anything that shows
// two runs' traces side by side (the readers take any Sample).
#include <QString>
#include <functional>
#include <vector>

#include "core/sim/simulation.h"

namespace dal {

enum class PlotQuantity {
  RelativeError, PathError, JointPositions, JointVelocities, MinDistance, Scale, RelManip, Manipulability,
  AbsoluteShare
};
constexpr int kPlotQuantities = static_cast<int>(PlotQuantity::AbsoluteShare) + 1;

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
  /// Whether the quantity means something in this scene (no obstacle distance without obstacles).
  std::function<bool(const Scene&)> applies;
  std::function<std::vector<PlotSeries>(const Scene&)> series;
};

const QuantityInfo& quantityInfo(PlotQuantity q);
QString plotName(PlotQuantity q);
/// "A1", "B3": arm name and joint number of joint i of the equivalent manipulator.
QString jointLabel(const Scene& s, int i);

/// What share of the absolute task's velocity (5.2) the command of sample x delivers:
/// "J_A dq gives 61 % of xdot_A + K e_A (0.19 of 0.31 m/s)"; empty without an absolute task.
/// The successive projection (3.26) can hold it below 1 while s = 1 (a path lag SNS does
/// not cause).
QString absoluteShareText(const Scene& s, const Sample& x);

/// Index of the sample nearest to time t (samples are in time order); -1 if none.
int sampleNear(const std::vector<Sample>& S, double t);

/// The two quantities a scene's plots start with: grasp error (path error for one arm) and
/// joint positions, or the obstacle distance for scenes with obstacles.
std::array<PlotQuantity, 2> defaultPlots(const Scene& s);

}  // namespace dal
