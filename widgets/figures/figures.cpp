#include "widgets/figures/figures.h"

#include <QBuffer>
#include <QByteArray>
#include <QFont>
#include <QFontMetricsF>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "core/control/path.h"
#include "core/io/atomic_file.h"
#include "core/kinematics/chain.h"
#include "core/sim/quantity.h"

namespace dal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Colour-blind-friendly palette (Okabe-Ito), then a few extra for long legends.
const QColor kPalette[] = {QColor(0, 114, 178),  QColor(213, 94, 0),   QColor(0, 158, 115),
                           QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233),
                           QColor(120, 120, 120), QColor(0, 0, 0),     QColor(153, 79, 0),
                           QColor(0, 90, 60),     QColor(140, 40, 120), QColor(90, 90, 200)};
}  // namespace

QColor paletteColor(size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

namespace {

const QColor kLimitColor(200, 30, 30);
const QColor kThresholdColor(230, 140, 0);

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

QFont font(double px, bool bold = false) {
  QFont f("DejaVu Sans");
  f.setPixelSize(static_cast<int>(std::lround(px)));
  f.setBold(bold);
  return f;
}

QString qs(const std::string& s) { return QString::fromStdString(s); }

/// 1, 2 or 5 times a power of ten, near range/target.
double niceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

QString tickLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) return QString::number(v, 'e', 1);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return QString::number(v, 'f', std::min(decimals, 8));
}

QString decadeLabel(int k) { return k == 0 ? "1" : QString("1e%1").arg(k); }

/// Data range of a panel's lines (x and y), ignoring non-finite (and, on log axes,
/// non-positive) values.
void dataRange(const Panel& p, double& x0, double& x1, double& y0, double& y1) {
  x0 = y0 = std::numeric_limits<double>::infinity();
  x1 = y1 = -std::numeric_limits<double>::infinity();
  for (const Line& l : p.lines)
    for (const QPointF& q : l.pts) {
      if (!std::isfinite(q.x())) continue;
      x0 = std::min(x0, q.x());
      x1 = std::max(x1, q.x());
      if (!std::isfinite(q.y()) || (p.logy && q.y() <= 0)) continue;
      y0 = std::min(y0, q.y());
      y1 = std::max(y1, q.y());
    }
  for (const QRectF& r : p.extent) {
    x0 = std::min(x0, r.left());
    x1 = std::max(x1, r.right());
    y0 = std::min(y0, r.top());
    y1 = std::max(y1, r.bottom());
  }
}

void drawLegend(QPainter& g, const QRectF& plot, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  g.setFont(font(12));
  const QFontMetricsF fm(g.font());
  const double row = fm.height() + 2, sample = 26;
  double w = 0;
  for (const auto& e : entries) w = std::max(w, fm.horizontalAdvance(qs(e.label)));
  const int rows = static_cast<int>(entries.size());
  QRectF box(plot.right() - w - sample - 22, plot.top() + 6, w + sample + 16, rows * row + 8);
  g.setPen(QPen(QColor(160, 160, 160), 1));
  g.setBrush(QColor(255, 255, 255, 225));
  g.drawRect(box);
  for (int i = 0; i < rows; ++i) {
    const auto& e = entries[i];
    const double y = box.top() + 4 + i * row + row / 2;
    if (e.patch) {
      g.setPen(QPen(e.color.darker(140), 1));
      g.setBrush(e.color);
      g.drawRect(QRectF(box.left() + 6, y - 5, sample - 6, 10));
    } else {
      QPen pen(e.color, e.width);
      pen.setStyle(e.style);
      g.setPen(pen);
      g.drawLine(QPointF(box.left() + 6, y), QPointF(box.left() + sample, y));
    }
    g.setPen(Qt::black);
    g.drawText(QRectF(box.left() + sample + 6, y - row / 2, w + 4, row),
               Qt::AlignLeft | Qt::AlignVCenter, qs(e.label));
  }
}

void drawPanel(QPainter& g, const QRectF& area, const Panel& p) {
  const QRectF plot(area.left() + 90, area.top() + 30, area.width() - 90 - 16,
                    area.height() - 30 - 48);
  Mapper m;
  m.rect = plot;
  m.logy = p.logy;
  double x0, x1, y0, y1;
  dataRange(p, x0, x1, y0, y1);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = p.logy ? 1e-3 : 0, y1 = p.logy ? 1 : 1;
  if (p.ymin) y0 = *p.ymin;
  if (p.ymax) y1 = *p.ymax;
  if (x1 - x0 <= 0) x0 -= 0.5, x1 += 0.5;
  if (!p.xcats.empty()) {
    x0 -= 0.5, x1 += 0.5;
  } else if (std::any_of(p.lines.begin(), p.lines.end(), [](const Line& l) { return l.markers; })) {
    const double pad = 0.04 * (x1 - x0);  // markers at the ends stay whole
    x0 -= pad, x1 += pad;
  }
  if (p.logy) {
    // Whole decades around the data, at most nine below the peak: round-off zeros (1e-16)
    // would otherwise squash the part that matters; smaller values sit on the floor.
    y0 = std::max(y0, y1 * 1e-9);
    y0 = std::pow(10.0, std::floor(std::log10(y0)));
    y1 = std::pow(10.0, std::ceil(std::log10(y1)));
    if (y1 <= y0) y1 = y0 * 10;
  } else {
    // Spans below 1e-4 of the magnitude are round-off, not signal: show them flat.
    const double minSpan = std::max(1e-4 * std::max(std::abs(y0), std::abs(y1)), 1e-9);
    if (y1 - y0 < minSpan) {
      const double c = 0.5 * (y0 + y1);
      const double h = y1 - y0 <= 1e-12 * std::max(1.0, std::abs(c))
                           ? (std::abs(c) < 1e-12 ? 1.0 : std::abs(c) * 0.1)
                           : 0.5 * minSpan;
      y0 = c - h, y1 = c + h;
    }
    const double pad = 0.06 * (y1 - y0);
    if (!p.ymin) y0 -= pad;
    if (!p.ymax) y1 += pad;
  }
  if (p.equal_aspect) {
    // Same metres per pixel on both axes: widen the short side around its centre.
    const double sx = (x1 - x0) / plot.width(), sy = (y1 - y0) / plot.height();
    if (sx > sy) {
      const double c = 0.5 * (y0 + y1), h = 0.5 * sx * plot.height();
      y0 = c - h, y1 = c + h;
    } else {
      const double c = 0.5 * (x0 + x1), h = 0.5 * sy * plot.width();
      x0 = c - h, x1 = c + h;
    }
  }
  m.x0 = x0, m.x1 = x1, m.y0 = y0, m.y1 = y1;

  // Panel title and axis labels.
  g.setPen(Qt::black);
  g.setFont(font(14, true));
  g.drawText(QRectF(plot.left(), area.top() + 4, plot.width(), 24), Qt::AlignCenter, qs(p.title));
  g.setFont(font(13));
  g.drawText(QRectF(plot.left(), plot.bottom() + 24, plot.width(), 22), Qt::AlignCenter,
             qs(p.xlabel));
  g.save();
  g.translate(area.left() + 12, plot.center().y());
  g.rotate(-90);
  g.drawText(QRectF(-plot.height() / 2, -10, plot.height(), 22), Qt::AlignCenter, qs(p.ylabel));
  g.restore();

  // Grid and ticks.
  g.setFont(font(11));
  const QPen grid(QColor(225, 225, 225), 1);
  auto xtick = [&](double x, const QString& label) {
    const QPointF a = m(x, y0);
    g.setPen(grid);
    g.drawLine(QPointF(a.x(), plot.top()), QPointF(a.x(), plot.bottom()));
    g.setPen(Qt::black);
    g.drawLine(QPointF(a.x(), plot.bottom()), QPointF(a.x(), plot.bottom() + 4));
    g.drawText(QRectF(a.x() - 50, plot.bottom() + 5, 100, 16), Qt::AlignHCenter | Qt::AlignTop,
               label);
  };
  auto ytick = [&](double y, const QString& label) {
    const QPointF a = m(x0, y);
    g.setPen(grid);
    g.drawLine(QPointF(plot.left(), a.y()), QPointF(plot.right(), a.y()));
    g.setPen(Qt::black);
    g.drawLine(QPointF(plot.left() - 4, a.y()), QPointF(plot.left(), a.y()));
    g.drawText(QRectF(plot.left() - 60, a.y() - 8, 54, 16), Qt::AlignRight | Qt::AlignVCenter,
               label);
  };
  if (!p.xcats.empty()) {
    for (size_t i = 0; i < p.xcats.size(); ++i) xtick(double(i), qs(p.xcats[i]));
  } else {
    const double st = niceStep(x1 - x0, std::max(3, static_cast<int>(plot.width() / 90)));
    for (double x = std::ceil(x0 / st) * st; x <= x1 + st * 1e-9; x += st) xtick(x, tickLabel(x, st));
  }
  if (p.logy) {
    const int k0 = static_cast<int>(std::lround(std::log10(y0)));
    const int k1 = static_cast<int>(std::lround(std::log10(y1)));
    const int every = std::max(1, (k1 - k0) / 8);
    for (int k = k0; k <= k1; k += every) ytick(std::pow(10.0, k), decadeLabel(k));
  } else {
    const double st = niceStep(y1 - y0, std::max(3, static_cast<int>(plot.height() / 60)));
    for (double y = std::ceil(y0 / st) * st; y <= y1 + st * 1e-9; y += st) ytick(y, tickLabel(y, st));
  }

  // Contents, clipped to the plot.
  g.save();
  g.setClipRect(plot);
  if (p.draw) p.draw(g, m);
  for (const Line& l : p.lines) {
    QPen pen(l.color, l.width);
    pen.setStyle(l.style);
    pen.setCapStyle(Qt::FlatCap);
    pen.setJoinStyle(Qt::RoundJoin);
    g.setPen(pen);
    g.setBrush(Qt::NoBrush);
    QPainterPath path;
    bool open = false;
    for (const QPointF& q : l.pts) {
      if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || (p.logy && q.y() <= 0)) {
        open = false;
        continue;
      }
      const QPointF a = m(q.x(), p.logy ? std::max(q.y(), y0) : q.y());
      if (open) path.lineTo(a);
      else path.moveTo(a);
      open = true;
    }
    g.drawPath(path);
    if (l.markers) {
      g.setPen(QPen(l.color, 1.2));
      g.setBrush(Qt::white);
      for (const QPointF& q : l.pts)
        if (std::isfinite(q.x()) && std::isfinite(q.y()) && !(p.logy && q.y() <= 0))
          g.drawEllipse(m(q.x(), q.y()), 3.5, 3.5);
    }
  }
  g.restore();
  g.setPen(QPen(Qt::black, 1));
  g.setBrush(Qt::NoBrush);
  g.drawRect(plot);

  if (!p.legend) return;
  std::vector<LegendEntry> legend = p.extra_legend;
  for (const Line& l : p.lines)
    if (!l.label.empty()) legend.push_back({l.label, l.color, l.style, l.width, false});
  drawLegend(g, plot, legend);
}

void drawFigure(QPainter& g, const Figure& f, const QSize& size) {
  g.setRenderHint(QPainter::Antialiasing, true);
  g.setRenderHint(QPainter::TextAntialiasing, true);
  g.fillRect(QRectF(0, 0, size.width(), size.height()), Qt::white);
  g.setPen(Qt::black);
  g.setFont(font(17, true));
  const double head = 40;
  g.drawText(QRectF(0, 6, size.width(), head - 8), Qt::AlignCenter, qs(f.title));
  const int cols = std::max(1, f.cols);
  const double w = double(size.width()) / cols;
  for (size_t i = 0; i < f.panels.size(); ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    drawPanel(g, QRectF(c * w, head + r * f.panel_height, w, f.panel_height), f.panels[i]);
  }
}

void writeFigure(const Figure& f, const std::string& stem, unsigned formats = kPngFigure | kSvgFigure) {
  const int cols = std::max(1, f.cols);
  const int rows = static_cast<int>((f.panels.size() + cols - 1) / cols);
  const QSize size(f.width, 40 + rows * f.panel_height + 6);

  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  {
    QPainter g(&img);
    drawFigure(g, f, size);
  }
  if (formats & kPngFigure) {
    QByteArray png;
    QBuffer buf(&png);
    buf.open(QIODevice::WriteOnly);
    if (!img.save(&buf, "PNG")) throw Error(stem + ".png: PNG encoding failed");
    writeFileAtomic(stem + ".png", png.toStdString());
  }
  if (!(formats & kSvgFigure)) return;

  QByteArray svg;
  {
    QBuffer buf(&svg);
    buf.open(QIODevice::WriteOnly);
    QSvgGenerator gen;
    gen.setOutputDevice(&buf);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(qs(f.title));
    gen.setDescription("DualArmLab figure");
    QPainter g(&gen);
    drawFigure(g, f, size);
  }
  writeFileAtomic(stem + ".svg", svg.toStdString());
}

// ---------------------------------------------------------------------------------------
// Run figures

/// A panel's title in the catalogue's words: the quantity's label, and which part of it.
std::string titleOf(QuantityId id, const std::string& part = "") {
  const std::string& l = quantity(id).label;
  return part.empty() ? l : l + ": " + part;
}

/// Bucket boundaries for drawing: every sample when few, else every k-th (series() keeps
/// each bucket's extremes).
std::vector<size_t> decimate(size_t n, size_t target = 2400) {
  std::vector<size_t> idx;
  const size_t step = std::max<size_t>(1, n / target);
  for (size_t i = 0; i < n; i += step) idx.push_back(i);
  if (idx.empty() || idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

Line series(const std::vector<Sample>& s, const std::vector<size_t>& idx,
            const std::function<double(const Sample&)>& f, QColor c, const std::string& label) {
  Line l;
  l.color = c;
  l.label = label;
  l.pts.reserve(idx.size() * 2);
  // Min and max of each bucket between kept indices, in time order, so a one-step spike
  // (a fault, a contact) is not lost.
  for (size_t k = 0; k < idx.size(); ++k) {
    const size_t a = idx[k], b = k + 1 < idx.size() ? idx[k + 1] : a + 1;
    if (b - a <= 2) {
      for (size_t i = a; i < b && i < s.size(); ++i) l.pts.emplace_back(s[i].t, f(s[i]));
      continue;
    }
    size_t lo = a, hi = a;
    bool gap = false;
    for (size_t i = a; i < b; ++i) {
      const double v = f(s[i]);
      if (!std::isfinite(v)) {
        gap = true;
        continue;
      }
      if (!std::isfinite(f(s[lo])) || v < f(s[lo])) lo = i;
      if (!std::isfinite(f(s[hi])) || v > f(s[hi])) hi = i;
    }
    if (gap) l.pts.emplace_back(s[a].t, kNaN);
    const size_t first = std::min(lo, hi), second = std::max(lo, hi);
    l.pts.emplace_back(s[first].t, f(s[first]));
    if (second != first) l.pts.emplace_back(s[second].t, f(s[second]));
  }
  return l;
}

Line hline(double t0, double t1, double y, QColor c, Qt::PenStyle st, const std::string& label) {
  Line l;
  l.pts = {{t0, y}, {t1, y}};
  l.color = c;
  l.style = st;
  l.width = 1.3;
  l.label = label;
  return l;
}

/// True when the positive values span more than three decades (then a log axis reads better).
bool wantsLog(const std::vector<Line>& lines) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const Line& l : lines)
    for (const QPointF& p : l.pts) {
      if (!std::isfinite(p.y())) continue;
      if (p.y() < 0) return false;
      if (p.y() > 0) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    }
  return hi > 0 && std::isfinite(lo) && hi / lo > 1e3;
}

int gridCols(int n) { return n <= 3 ? 1 : n <= 8 ? 2 : 3; }

const TaskSpec* enabledTask(const Scene& s, TaskType t) {
  for (const TaskSpec& k : s.tasks)
    if (k.type == t && k.enabled) return &k;
  return nullptr;
}

struct ArmPoints {
  std::vector<Vec3> joints;  // frame origins 0..n, then the tool point
};

ArmPoints armPoints(const ArmSpec& arm, const double* q) {
  ChainData d;
  forwardKinematics(arm.model, arm.base, q, d);
  ArmPoints p;
  p.joints.push_back(arm.base.translation());
  for (int i = 0; i <= d.n; ++i) p.joints.push_back(d.frames[i].translation());
  p.joints.push_back(d.ee.translation());
  return p;
}

Panel configurationPanel(const Scene& sc, const std::vector<Sample>& s) {
  Panel p;
  p.equal_aspect = true;
  p.xlabel = "x [m]";
  p.ylabel = "y [m]";
  const bool spatial = sc.space() == Space::Spatial;
  p.title = spatial ? "Top view (x-y projection)" : "Plane of motion";
  const int na = static_cast<int>(sc.arms.size());
  std::array<int, 2> off{0, sc.arms[0].model.dof()};

  std::vector<std::vector<ArmPoints>> poses(2);  // [start/end][arm]
  for (int k = 0; k < 2; ++k) {
    const Sample& x = k == 0 ? s.front() : s.back();
    for (int a = 0; a < na; ++a) poses[k].push_back(armPoints(sc.arms[a], x.q.data() + off[a]));
  }
  QRectF ext;
  auto grow = [&](double x, double y, double r = 0) {
    const QRectF b(x - r, y - r, 2 * r, 2 * r);
    ext = ext.isNull() ? b.adjusted(-1e-9, -1e-9, 1e-9, 1e-9) : ext.united(b);
  };
  for (const auto& ps : poses)
    for (const ArmPoints& ap : ps)
      for (const Vec3& v : ap.joints) grow(v.x(), v.y(), 0.03);
  for (const Obstacle& o : sc.obstacles)
    grow(o.center.x(), o.center.y(),
         o.shape == Shape::Circle ? o.radius : 0.5 * std::hypot(o.width, o.height));

  // Desired path, sampled over the run.
  const TaskSpec* abs = enabledTask(sc, TaskType::Absolute);
  if (abs && abs->path.kind != Path::Kind::Hold) {
    Line l;
    l.color = QColor(40, 40, 40);
    l.style = Qt::DashLine;
    l.width = 1.4;
    l.label = "desired path";
    const double T = s.back().t;
    for (int i = 0; i <= 400; ++i) {
      Vec3 pd, vd;
      evaluatePath(abs->path, T * i / 400.0, pd, vd);
      l.pts.emplace_back(pd.x(), pd.y());
    }
    p.lines.push_back(l);
  }
  // Master's traced path.
  {
    Line l;
    l.color = paletteColor(0);
    l.width = 2.0;
    l.label = "traced path (" + sc.arms[sc.master].name + ")";
    const ArmSpec& m = sc.arms[sc.master];
    ChainData d;
    for (size_t i : decimate(s.size(), 800)) {
      forwardKinematics(m.model, m.base, s[i].q.data() + off[sc.master], d);
      l.pts.emplace_back(d.ee.translation().x(), d.ee.translation().y());
    }
    p.lines.push_back(l);
  }
  p.extent.push_back(ext.adjusted(-0.05, -0.05, 0.05, 0.05));

  const double T = s.back().t;
  p.draw = [sc, poses, na](QPainter& g, const Mapper& m) {
    const double ppm = m.pxPerUnitX();
    // Obstacles at their initial place (movable ones are pushed during the run).
    for (const Obstacle& o : sc.obstacles) {
      const QColor fill = o.movable ? QColor(230, 200, 120) : QColor(200, 200, 200);
      g.setPen(QPen(fill.darker(160), 1.2));
      g.setBrush(fill);
      const QPointF c = m(o.center.x(), o.center.y());
      if (o.shape == Shape::Circle) {
        g.drawEllipse(c, o.radius * ppm, o.radius * ppm);
      } else {
        g.save();
        g.translate(c);
        g.rotate(-o.angle * 180 / M_PI);
        g.drawRect(QRectF(-0.5 * o.width * ppm, -0.5 * o.height * ppm, o.width * ppm,
                          o.height * ppm));
        g.restore();
      }
      if (!o.name.empty()) {
        g.setPen(Qt::black);
        g.setFont(font(11));
        g.drawText(c + QPointF(4, -4 - (o.shape == Shape::Circle ? o.radius : 0.5 * o.height) * ppm),
                   qs(o.name));
      }
    }
    for (int k = 0; k < 2; ++k) {
      const int alpha = k == 0 ? 70 : 255;
      // Held object between the end-effectors (as the world places it).
      if (sc.object && na > 0) {
        const Vec3 pa = poses[k][0].joints.back();
        Vec3 c = pa;
        double ang = 0;
        if (na > 1) {
          const Vec3 pb = poses[k][1].joints.back();
          c = 0.5 * (pa + pb);
          ang = std::atan2(pb.y() - pa.y(), pb.x() - pa.x());
        }
        g.setPen(QPen(QColor(120, 60, 20, alpha), 1.2));
        g.setBrush(QColor(205, 133, 63, alpha));
        const QPointF q = m(c.x(), c.y());
        if (sc.object->shape == Shape::Circle) {
          g.drawEllipse(q, sc.object->radius * ppm, sc.object->radius * ppm);
        } else {
          g.save();
          g.translate(q);
          g.rotate(-ang * 180 / M_PI);
          g.drawRect(QRectF(-0.5 * sc.object->width * ppm, -0.5 * sc.object->height * ppm,
                            sc.object->width * ppm, sc.object->height * ppm));
          g.restore();
        }
      }
      for (int a = 0; a < na; ++a) {
        QColor col = paletteColor(a == 0 ? 0 : 1);
        col.setAlpha(alpha);
        const auto& pts = poses[k][a].joints;
        const RobotModel& rm = sc.arms[a].model;
        for (size_t i = 1; i + 2 < pts.size(); ++i) {
          const size_t link = i - 1;
          // Planar links at their collision width; spatial links, seen from above, thin.
          const double px = rm.planar && link < rm.link_width.size() ? rm.link_width[link] * ppm : 6.0;
          QPen pen(col, std::clamp(px, 2.0, 40.0));
          pen.setCapStyle(Qt::RoundCap);
          g.setPen(pen);
          g.drawLine(m(pts[i].x(), pts[i].y()), m(pts[i + 1].x(), pts[i + 1].y()));
        }
        // Tool offset (flange -> tool point), thin.
        g.setPen(QPen(col, 2));
        const Vec3& fl = pts[pts.size() - 2];
        const Vec3& tp = pts.back();
        g.drawLine(m(fl.x(), fl.y()), m(tp.x(), tp.y()));
        g.setPen(QPen(QColor(0, 0, 0, alpha), 1));
        g.setBrush(QColor(255, 255, 255, alpha));
        for (size_t i = 1; i + 2 < pts.size(); ++i) g.drawEllipse(m(pts[i].x(), pts[i].y()), 4, 4);
        // Base: a small filled square.
        g.setBrush(QColor(60, 60, 60, alpha));
        const QPointF b = m(pts[0].x(), pts[0].y());
        g.drawRect(QRectF(b.x() - 7, b.y() - 7, 14, 14));
        if (k == 1) {
          g.setPen(Qt::black);
          g.setFont(font(12, true));
          g.drawText(b + QPointF(10, 16), qs(sc.arms[a].name));
        }
      }
    }
  };
  QColor faded = paletteColor(0);
  faded.setAlpha(70);
  p.extra_legend.push_back({"start, t = 0 s", faded, Qt::SolidLine, 5, false});
  p.extra_legend.push_back(
      {"end, t = " + QString::number(T, 'g', 4).toStdString() + " s", paletteColor(0),
       Qt::SolidLine, 5, false});
  if (!sc.obstacles.empty())
    p.extra_legend.push_back({"obstacle (initial place)", QColor(200, 200, 200), Qt::SolidLine, 1, true});
  if (sc.object) p.extra_legend.push_back({"held object", QColor(205, 133, 63), Qt::SolidLine, 1, true});
  return p;
}

// Line style per run when two runs share a panel; the colour names the joint or quantity.
constexpr Qt::PenStyle kRunStyle[2] = {Qt::SolidLine, Qt::DashLine};

/// Legend rows for the two runs' line styles, in colour c.
std::vector<LegendEntry> runLegend(const std::vector<const FigureRun*>& runs, QColor c) {
  std::vector<LegendEntry> out;
  for (size_t k = 0; k < runs.size() && k < 2; ++k) out.push_back({runs[k]->label, c, kRunStyle[k], 1.6, false});
  return out;
}

/// Adds a horizontal reference line unless one of the same colour already sits at y (two
/// runs usually share their limits; a changed one shows as a second line), naming it once.
void addReference(Panel& p, double t0, double t1, double y, QColor c, Qt::PenStyle st,
                  const std::string& label) {
  if (!std::isfinite(y)) return;
  for (const Line& l : p.lines)
    if (l.pts.size() == 2 && l.color == c && l.pts[0].y() == y) return;
  bool named = false;
  for (const Line& l : p.lines) named |= l.label == label;
  p.lines.push_back(hline(t0, t1, y, c, st, named ? "" : label));
}

/// The figures of one run (renderRunFigures) or of two runs drawn together
/// (renderCompareFigures, stems prefixed compare_): the same quantities, one trace per run
/// in every panel, the line style naming the run when there are two.
std::vector<std::string> renderFigureSet(const std::vector<const FigureRun*>& runs, const std::string& dir) {
  for (const FigureRun* r : runs) {
    if (!r->scene || !r->samples || r->samples->empty())
      throw Error("figures: " + (r->label.empty() ? std::string("the run") : r->label) + " recorded no samples");
    if (r->scene->arms.empty()) throw Error("figures: the scene has no arms");
  }
  const bool paired = runs.size() > 1;
  const int nr = static_cast<int>(runs.size());
  const Scene& sa = *runs[0]->scene;
  const std::string base = dir.empty() ? std::string(".") : dir;
  const std::string name = sa.name.empty() ? std::string("scene") : sa.name;
  const std::string prefix = paired ? "compare_" : "", two = paired ? ", two runs" : "";
  // Thresholds dotted when paired: there a dash names run B.
  const Qt::PenStyle ref = paired ? Qt::DotLine : Qt::DashLine;
  std::vector<std::vector<size_t>> idx(runs.size());
  double t0 = 0, t1 = 0;
  for (int k = 0; k < nr; ++k) {
    const auto& s = *runs[k]->samples;
    idx[k] = decimate(s.size());
    t0 = k == 0 ? s.front().t : std::min(t0, s.front().t);
    t1 = k == 0 ? s.back().t : std::max(t1, s.back().t);
  }
  std::vector<std::string> written;
  auto writeOne = [&](const std::string& stem, const Figure& f) {
    writeFigure(f, base + "/" + prefix + stem);
    written.push_back(prefix + stem);
  };
  // One line per run of the quantity g in colour c: styled per run when paired, else `style`.
  auto each = [&](Panel& p, const std::function<double(const Sample&, int run)>& g, QColor c,
                  const std::string& label, const std::function<bool(int run)>& has = {},
                  Qt::PenStyle style = Qt::SolidLine) {
    for (int k = 0; k < nr; ++k) {
      if (has && !has(k)) continue;
      Line l = series(*runs[k]->samples, idx[k], [&](const Sample& x) { return g(x, k); }, c,
                      k == 0 ? label : "");
      l.style = paired ? kRunStyle[k] : style;
      p.lines.push_back(std::move(l));
    }
    if (paired && p.extra_legend.empty()) p.extra_legend = runLegend(runs, c);
  };
  const int na = static_cast<int>(sa.arms.size());
  auto jointOf = [&](int run, int arm, int j) -> int {  // index into q, or -1 if the run lacks it
    const Scene& s = *runs[run]->scene;
    if (arm >= static_cast<int>(s.arms.size()) || j >= s.arms[arm].model.dof()) return -1;
    return arm == 0 ? j : s.arms[0].model.dof() + j;
  };

  {
    Figure f;
    f.title = name + ": configuration" + (paired ? ", " + runs[0]->label + " | " + runs[1]->label : "");
    f.cols = nr;
    f.width = paired ? 1700 : 1000;
    f.panel_height = 760;
    for (const FigureRun* r : runs) {
      Panel p = configurationPanel(*r->scene, *r->samples);
      if (paired) p.title = r->label;
      f.panels.push_back(std::move(p));
    }
    writeOne("configuration", f);
  }

  // Joint positions against the model's limits and the joint-limit task's q_L, q_T;
  // joint velocities against the bounds in force (a fault lowers them, 6.4).
  auto jointFigure = [&](const std::string& what, const std::string& ylabel, bool positions) {
    Figure f;
    f.title = name + ": joint " + what + two;
    f.cols = gridCols(sa.dof());
    f.panel_height = 240;
    for (int arm = 0, i = 0; arm < na; ++arm)
      for (int j = 0; j < sa.arms[arm].model.dof(); ++j, ++i) {
        const JointSpec& ja = sa.arms[arm].model.joints[j];
        Panel p;
        p.title = "joint " + jointLabel(sa, arm, j) + (positions && !ja.name.empty() ? " (" + ja.name + ")" : "");
        p.xlabel = "t [s]";
        p.ylabel = ylabel;
        auto value = [&](const Sample& x, int run) {
          const int n = jointOf(run, arm, j);
          const VecN& v = positions ? x.q : x.dq;
          return n >= 0 && n < v.size() ? v(n) : kNaN;
        };
        each(p, value, paletteColor(i), (positions ? "q_" : "dq_") + jointLabel(sa, arm, j),
             [&](int run) { return jointOf(run, arm, j) >= 0; });
        for (int k = 0; k < nr; ++k) {
          const int n = jointOf(k, arm, j);
          if (n < 0) continue;
          const Scene& s = *runs[k]->scene;
          if (positions) {
            const JointSpec& js = s.arms[arm].model.joints[j];
            if (!js.continuous) {
              addReference(p, t0, t1, js.lower, QColor(90, 90, 90), Qt::SolidLine, "joint limit");
              addReference(p, t0, t1, js.upper, QColor(90, 90, 90), Qt::SolidLine, "joint limit");
            }
            if (const TaskSpec* jl = enabledTask(s, TaskType::JointLimits))
              for (const CriticalJoint& cj : jl->joints)
                if (cj.arm == arm && cj.joint == j) {
                  addReference(p, t0, t1, cj.limit_lower, kLimitColor, ref, "q_L");
                  addReference(p, t0, t1, cj.limit_upper, kLimitColor, ref, "q_L");
                  addReference(p, t0, t1, cj.threshold_lower, kThresholdColor, ref, "q_T");
                  addReference(p, t0, t1, cj.threshold_upper, kThresholdColor, ref, "q_T");
                }
          } else {
            auto bound = [n](const Sample& x, bool up) {
              const VecN& v = up ? x.upper : x.lower;
              return n < v.size() && std::isfinite(v(n)) ? v(n) : kNaN;
            };
            for (bool up : {true, false}) {
              Line l = series(*runs[k]->samples, idx[k], [&](const Sample& x) { return bound(x, up); },
                              kLimitColor, up && k == 0 ? "bound" : "");
              l.style = paired ? kRunStyle[k] : Qt::DashLine;
              l.width = 1.3;
              p.lines.push_back(std::move(l));
            }
          }
        }
        p.legend = !paired || f.panels.empty();  // paired: the same runs in every panel
        if (!p.legend) p.extra_legend.clear();
        f.panels.push_back(std::move(p));
      }
    writeOne("joint_" + what, f);
  };
  jointFigure("positions", "q [rad]", true);
  jointFigure("velocities", "dq [rad/s]", false);

  // Minimum obstacle distance against d_T (5.4-5.6): its own figure for one run, a panel of
  // the errors figure (the thesis's side-by-side quantities) for two.
  auto distancePanel = [&]() {
    Panel p;
    p.title = titleOf(QuantityId::MinDistance, "closest link, surface to surface");
    p.xlabel = "t [s]";
    p.ylabel = "d [m]";
    each(p, [](const Sample& x, int) { return std::isfinite(x.min_distance) ? x.min_distance : kNaN; },
         paletteColor(0), paired ? "" : "d_min");
    for (const FigureRun* r : runs)
      if (const TaskSpec* ob = enabledTask(*r->scene, TaskType::Obstacle))
        addReference(p, t0, t1, ob->threshold, kThresholdColor, ref, "d_T");
    addReference(p, t0, t1, 0.0, kLimitColor, Qt::SolidLine, "contact");
    return p;
  };
  bool obstacles = false;
  for (const FigureRun* r : runs) obstacles |= !r->scene->obstacles.empty();

  // Errors: relative pose (4.10) and path.
  {
    Figure f;
    f.title = name + ": task errors" + two;
    f.panel_height = 260;
    f.width = 1000;
    auto errPanel = [&](const std::string& title, const std::string& ylabel,
                        const std::function<double(const Sample&)>& g, QColor c) {
      Panel p;
      p.title = title;
      p.xlabel = "t [s]";
      p.ylabel = ylabel;
      each(p, [&](const Sample& x, int) { return g(x); }, c, "");
      p.logy = wantsLog(p.lines);
      if (!p.logy) p.ymin = 0;
      f.panels.push_back(std::move(p));
    };
    if (sa.dualArm()) {
      errPanel(titleOf(QuantityId::RelativeError, "position |e_R,p|"), "error [m]",
               [](const Sample& x) { return x.rel_pos_error; }, paletteColor(0));
      errPanel(titleOf(QuantityId::RelativeError, "orientation |e_R,o|"), "error [rad]",
               [](const Sample& x) { return x.rel_ori_error; }, paletteColor(1));
    }
    errPanel(titleOf(QuantityId::PathError), "error [m]", [](const Sample& x) { return x.path_error; },
             paletteColor(2));
    if (paired && obstacles) f.panels.push_back(distancePanel());
    writeOne("errors", f);
  }
  if (!paired && obstacles) {
    Figure f;
    f.title = name + ": minimum obstacle distance";
    f.width = 1000;
    f.panel_height = 420;
    f.panels.push_back(distancePanel());
    writeOne("obstacle_distance", f);
  }

  // Relative manipulability r_i (6.2); one run: arm B dashed.
  {
    Figure f;
    f.title = name + ": relative manipulability" + two;
    f.width = 1000;
    f.panel_height = 460;
    Panel p;
    p.title = titleOf(QuantityId::RelManip, "each joint");
    p.xlabel = "t [s]";
    p.ylabel = "r_i [-]";
    if (paired) p.extra_legend = runLegend(runs, Qt::black);
    for (int arm = 0, i = 0; arm < na; ++arm)
      for (int j = 0; j < sa.arms[arm].model.dof(); ++j, ++i)
        each(p,
             [&](const Sample& x, int run) {
               const int n = jointOf(run, arm, j);
               return n >= 0 && n < x.r.size() ? x.r(n) : kNaN;
             },
             paletteColor(i), "r_" + jointLabel(sa, arm, j), [&](int run) { return jointOf(run, arm, j) >= 0; },
             arm == 1 ? Qt::DashLine : Qt::SolidLine);
    f.panels.push_back(std::move(p));
    writeOne("relative_manipulability", f);
  }

  // SNS scale factor (3.21).
  {
    Figure f;
    f.title = name + ": task scale factor" + two;
    f.width = 1000;
    f.panel_height = 380;
    Panel p;
    p.title = titleOf(QuantityId::Scale, "smallest over the levels");
    p.xlabel = "t [s]";
    p.ylabel = "s [-]";
    each(p, [](const Sample& x, int) { return x.s; }, paletteColor(0), paired ? "" : "s");
    p.ymin = 0;
    p.ymax = 1.05;
    f.panels.push_back(std::move(p));
    writeOne("scale_factor", f);
  }
  return written;
}

}  // namespace

std::vector<std::string> renderRunFigures(const Scene& sc, const std::vector<Sample>& s,
                                          const std::string& dir) {
  const FigureRun run{&sc, &s, ""};
  return renderFigureSet({&run}, dir);
}

std::vector<std::string> renderCompareFigures(const FigureRun& a, const FigureRun& b,
                                              const std::string& dir) {
  return renderFigureSet({&a, &b}, dir);
}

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
