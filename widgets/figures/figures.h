#pragma once
// Thesis-style figures of a recorded run, drawn with QPainter into a QImage (PNG) and a
// QSvgGenerator (SVG). No widgets and no OpenGL, so the headless runner can draw them on
// the offscreen platform. A QGuiApplication must exist (fonts).
#include <QColor>
#include <string>
#include <vector>

#include "core/model/scene.h"
#include "core/sim/simulation.h"
#include "core/sim/sweep.h"

namespace dal {

/// Writes <dir>/<name>.png and <dir>/<name>.svg for each figure of the run:
///   configuration        arms at the start (faded) and the end (solid), held object,
///                        obstacles, the desired path and the master's traced path
///   joint_positions      q_i(t) per joint against the model's limits and, dashed, the
///                        joint-limit task's q_L and q_T (Tables 5.1, 5.4, 5.6)
///   joint_velocities     dq_i(t) per joint against the bounds in force (faults show as a drop)
///   errors               relative position/orientation error (4.10) and path error
///   obstacle_distance    minimum link-obstacle distance with d_T (5.4-5.6), if obstacles
///   relative_manipulability  r_i(t) per joint (6.2)
///   scale_factor         SNS task scale factor s(t) (3.21)
/// Returns the file stems written (e.g. "configuration"). Throws dal::Error naming the file
/// when one cannot be written, or when `samples` is empty.
std::vector<std::string> renderRunFigures(const Scene& scene, const std::vector<Sample>& samples,
                                          const std::string& dir);

/// SweepFigure (core/sim/sweep.h): what a sweep figure shows.
/// Colour i of the figures' palette (Okabe-Ito first, colour-blind friendly), cycling.
QColor paletteColor(size_t i);

enum FigureFormat : unsigned { kPngFigure = 1, kSvgFigure = 2 };
/// Writes <stem>.png and <stem>.svg (or the one `formats` names): the panels in a grid, one
/// line per series with markers at the swept values. Throws dal::Error naming the file when
/// it cannot be written.
void renderSweepFigure(const SweepFigure& figure, const std::string& stem, unsigned formats = kPngFigure | kSvgFigure);

/// One run of a paired figure: its scene, its samples, and the legend text naming it.
struct FigureRun {
  const Scene* scene = nullptr;
  const std::vector<Sample>* samples = nullptr;
  std::string label;  ///< e.g. "B: obstacle task off (tasks[2].enabled=false)"
};

/// Paired figures of two runs of one scene (issue 15), both traces in every panel, the
/// colour per joint (or quantity) and the line style per run (A solid, B dashed), each
/// legend naming the runs. Writes <dir>/compare_<name>.png and .svg:
///   compare_configuration   the two runs' configuration figures side by side (Fig. 5.4 a/b)
///   compare_errors          relative position/orientation error (4.10), path error and,
///                           with obstacles, the minimum distance against d_T (5.4-5.6)
///   compare_joint_positions, compare_joint_velocities, compare_relative_manipulability,
///   compare_scale_factor    as renderRunFigures, both runs per panel
/// Joints are paired by index; a joint only one run has is drawn for that run alone.
/// Returns the stems written; throws dal::Error as renderRunFigures does.
std::vector<std::string> renderCompareFigures(const FigureRun& a, const FigureRun& b,
                                              const std::string& dir);

}  // namespace dal
