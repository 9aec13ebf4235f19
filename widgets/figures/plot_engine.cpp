#include "widgets/figures/plot_engine.h"

#include <QBuffer>
#include <QByteArray>
#include <QFontMetricsF>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>

#include <algorithm>
#include <limits>

#include "core/io/atomic_file.h"
#include "core/model/types.h"  // dal::Error

namespace dal {

namespace {
// Colour-blind-friendly palette (Okabe-Ito), then a few extra for long legends.
const QColor kPalette[] = {QColor(0, 114, 178),  QColor(213, 94, 0),   QColor(0, 158, 115),
                           QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233),
                           QColor(120, 120, 120), QColor(0, 0, 0),     QColor(153, 79, 0),
                           QColor(0, 90, 60),     QColor(140, 40, 120), QColor(90, 90, 200)};
}  // namespace

QColor paletteColor(size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

namespace fig {

QFont font(double px, bool bold) {
  QFont f("DejaVu Sans");
  f.setPixelSize(static_cast<int>(std::lround(px)));
  f.setBold(bold);
  return f;
}

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

void writeFigure(const Figure& f, const std::string& stem, unsigned formats) {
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

}  // namespace fig
}  // namespace dal
