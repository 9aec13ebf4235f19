#pragma once
// The figures' plot engine: panels of lines on axes (linear, log or categorical), their
// legends, and a figure of panels in a grid, written as PNG and SVG with QPainter. It knows
// nothing of runs or scenes; figures.cpp (a run's or two runs' figures) and sweep_figure.cpp
// fill its panels. No widgets and no OpenGL, so the headless mode draws on the offscreen
// platform.
#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "widgets/figures/figures.h"  // FigureFormat, paletteColor

class QPainter;

namespace dal::fig {

struct Line {
  std::vector<QPointF> pts;  // NaN y breaks the line
  QColor color = Qt::black;
  Qt::PenStyle style = Qt::SolidLine;
  double width = 1.6;
  std::string label;         // empty: not in the legend
  bool markers = false;
};

/// Maps data coordinates to pixels inside a panel's plot rectangle.
struct Mapper {
  QRectF rect;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  bool logy = false;
  double fy(double y) const { return logy ? std::log10(y) : y; }
  QPointF operator()(double x, double y) const {
    return {rect.left() + (x - x0) / (x1 - x0) * rect.width(),
            rect.bottom() - (fy(y) - fy(y0)) / (fy(y1) - fy(y0)) * rect.height()};
  }
  double pxPerUnitX() const { return rect.width() / (x1 - x0); }
};

struct LegendEntry {
  std::string label;
  QColor color;
  Qt::PenStyle style = Qt::SolidLine;
  double width = 1.6;
  bool patch = false;  // filled square (obstacles) instead of a line
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Line> lines;
  bool logy = false;
  bool equal_aspect = false;
  std::optional<double> ymin, ymax;      // forced range ends
  std::vector<std::string> xcats;        // categorical x axis
  std::vector<QRectF> extent;            // extra data extents (configuration drawing)
  std::function<void(QPainter&, const Mapper&)> draw;  // drawn under the lines
  std::vector<LegendEntry> extra_legend;
  bool legend = true;
};

struct Figure {
  std::string title;
  int cols = 1;
  int width = 1200;
  int panel_height = 300;
  std::vector<Panel> panels;
};

/// DejaVu Sans at `px` pixels (the figures are drawn at fixed pixel sizes).
QFont font(double px, bool bold = false);
inline QString qs(const std::string& s) { return QString::fromStdString(s); }

/// Columns of a figure of n panels: one up to three, two up to eight, then three.
inline int gridCols(int n) { return n <= 3 ? 1 : n <= 8 ? 2 : 3; }

/// Draws one panel (axes, ticks, grid, lines, legend) into `area`.
void drawPanel(QPainter& g, const QRectF& area, const Panel& p);
/// Writes <stem>.png and/or <stem>.svg (atomically); throws dal::Error naming the file.
void writeFigure(const Figure& f, const std::string& stem, unsigned formats = kPngFigure | kSvgFigure);

}  // namespace dal::fig
