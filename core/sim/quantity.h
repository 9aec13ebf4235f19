#pragma once
// The catalogue of quantities (issue 23): one Qt-free table that the plots, the figures, the
// headless summary, the sweep columns and the compare tables all read. Each entry names a
// quantity the way the thesis does (label, unit, equation), says how to read it from one
// recorded Sample (its per-sample series) and which metrics of Simulation::metrics() are its
// per-run forms (max over the run, value at t = T, ...) and in which tables they appear.
// A new quantity is one entry in quantity.cpp.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/sim/simulation.h"

namespace dal {

/// "A1", "B3": arm name and joint number (from 1) of joint j of arm a.
std::string jointLabel(const Scene& s, int a, int j);
/// The same for joint i of the equivalent manipulator (arm A's joints, then B's).
std::string jointLabel(const Scene& s, int i);

enum class QuantityId {
  // With a per-sample form (plotted), in the order the plot menus list them.
  RelativeError, PathError, MinDistance, JointPositions, JointVelocities, Scale, RelManip, Manipulability,
  AbsoluteShare, Contacts,
  // Per run only.
  NullDiag, OrientationError, Events, Degraded, Supervisor, PathTime, Steps, WallTime
};
constexpr int kQuantities = static_cast<int>(QuantityId::WallTime) + 1;
/// The quantities with a per-sample form come first: RelativeError .. Contacts.
constexpr int kPlottedQuantities = static_cast<int>(QuantityId::Contacts) + 1;

/// One line a quantity draws for a scene.
struct QuantitySeries {
  std::string name;                            ///< legend / read-out / CSV column name
  std::function<double(const Sample&)> value;  ///< NaN where the sample has no value
  bool reference = false;                      ///< a limit, bound or threshold (dashed)
  int color = -1;                              ///< palette index (-1: the series' own index)
};

/// Tables a per-run form is a column of (bit set).
enum RunTable : unsigned { kSummaryTable = 1, kSweepTable = 2, kCompareTable = 4 };

/// A per-run form: one metric of Simulation::metrics(), or a family of them with the joint
/// label appended (max_q_A1, max_q_A2, ...).
struct RunForm {
  std::string metric;     ///< the metric's name, or the family's prefix when per_joint
  std::string form;       ///< how the run is reduced: "max over the run", "at t = T", ...
  bool per_joint = false;
  bool count = false;     ///< a count of steps or events (an integer; 0 when absent)
  unsigned tables = 0;    ///< RunTable bits: the headline tables it is a column of
};

struct Quantity {
  QuantityId id;
  std::string name;         ///< identifier (scene files, tests): "path_error"
  std::string label;        ///< title with the equation number: "Path error |p_Ad - p_Ae|"
  std::string unit;         ///< "m", "rad/s", "" for a ratio
  std::string equation;     ///< what it is, for tooltips and figure captions
  std::string reference;    ///< what its dashed lines are ("" when none)
  /// Whether the quantity means something in this scene (no obstacle distance without
  /// obstacles); a per-run form of a quantity that does not apply is null in the summary.
  std::function<bool(const Scene&)> applies;
  /// The lines it draws for a scene (empty: per run only).
  std::function<std::vector<QuantitySeries>(const Scene&)> series;
  std::vector<RunForm> runs;
  bool plotted() const { return static_cast<bool>(series); }
};

/// Every quantity, in QuantityId order.
const std::vector<Quantity>& quantities();
const Quantity& quantity(QuantityId id);
/// The quantity whose name is `name`, or nullptr.
const Quantity* findQuantity(std::string_view name);

/// What a metric name is: its quantity and per-run form, and for a per-joint family the
/// joint label ("A1"). Null fields when the catalogue has no form of that name.
struct MetricInfo {
  const Quantity* quantity = nullptr;
  const RunForm* form = nullptr;
  std::string joint;
  /// "Path error |p_Ad - p_Ae|, max over the run [m]", or the bare name when unknown.
  std::string describe(const std::string& metric) const;
};
MetricInfo metricInfo(const std::string& metric);

/// The headline metrics of a table, in catalogue order: every single (not per-joint) run
/// form with that table's bit. With a scene, only those whose quantity applies to it.
std::vector<std::string> tableMetrics(RunTable table, const Scene* scene = nullptr);
/// The per-joint families of a table (prefixes, e.g. "final_r_"), in catalogue order.
std::vector<std::string> tableFamilies(RunTable table);
/// Every per-joint family prefix of the catalogue.
std::vector<std::string> jointFamilies();

/// The quantities a scene's plots start with: grasp error (path error for one arm) and
/// joint positions, or the obstacle distance for scenes with obstacles.
std::array<QuantityId, 2> defaultPlots(const Scene& s);

}  // namespace dal
