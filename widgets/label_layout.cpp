#include "widgets/label_layout.h"

#include <QFontMetricsF>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace dal {

namespace {
constexpr double kGap = 2;  ///< px kept between two label boxes, and from a blocked region
}  // namespace

void LabelLayout::reset(const QRectF& bounds) {
  bounds_ = bounds;
  blocks_.clear();
  labels_.clear();
  placed_ = false;
}

void LabelLayout::add(const QString& text, const QFont& f, const QColor& c, const QPointF& anchor,
                      const QPointF& offset) {
  Label l{text, f, c, anchor, anchor + offset, {}, false};
  const QFontMetricsF fm(f);
  // The box of the whole line (ascent to descent, advance wide), a pixel or two around it.
  l.rect = QRectF(l.baseline.x() - 2, l.baseline.y() - fm.ascent() - 1, fm.horizontalAdvance(text) + 4,
                  fm.ascent() + fm.descent() + 2);
  labels_.push_back(l);
  placed_ = false;
}

void LabelLayout::place() {
  if (placed_) return;
  placed_ = true;
  std::vector<QRectF> taken = blocks_;
  auto cost = [&](const QRectF& r) {
    // Area covered of what is taken, plus what leaves the view (a free spot costs 0). Boxes
    // that only touch read as one label (the bottle's and w_A's in a split half): a free
    // spot keeps a pixel or two from every other box.
    double c = 0;
    const QRectF g = r.adjusted(-kGap, -kGap, kGap, kGap);
    for (const QRectF& t : taken) {
      const QRectF i = g.intersected(t);
      if (!i.isEmpty()) c += i.width() * i.height() + 1;
    }
    // What leaves the view is not read at all: it costs more than an overlap.
    const QRectF in = r.intersected(bounds_);
    c += 10 * (r.width() * r.height() - (in.isEmpty() ? 0 : in.width() * in.height()));
    return c;
  };
  // A box moved inside the view where it fits (a label cut at the view's edge, issue 24.3).
  auto inside = [this](QRectF r) {
    if (bounds_.isEmpty()) return r;
    if (r.width() <= bounds_.width()) r.moveLeft(std::clamp(r.left(), bounds_.left(), bounds_.right() - r.width()));
    if (r.height() <= bounds_.height()) r.moveTop(std::clamp(r.top(), bounds_.top(), bounds_.bottom() - r.height()));
    return r;
  };
  for (Label& l : labels_) {
    const QRectF want = l.rect;
    QRectF best = want;
    double best_cost = cost(want);
    // Rings of 16 directions around the wanted spot, a third of a line apart, out to ~12 lines.
    const double step = want.height() / 3;
    for (int k = 1; best_cost > 0 && k <= 36; ++k)
      for (int d = 0; d < 16; ++d) {
        const double a = d * M_PI / 8;
        const QRectF r = inside(want.translated(k * step * std::cos(a) * 1.5, k * step * std::sin(a)));
        const double c = cost(r);
        if (c < best_cost) best_cost = c, best = r;
        if (c == 0) break;
      }
    l.moved = QLineF(best.center(), want.center()).length() > want.height();
    l.baseline += best.topLeft() - want.topLeft();
    l.rect = best;
    taken.push_back(best);
  }
}

void LabelLayout::draw(QPainter& p, const std::function<void(QPainter&, const Label&)>& draw_text) {
  place();
  p.save();
  for (const Label& l : labels_) {
    if (!l.moved) continue;
    // From the anchor to the nearest point of the box: which label names what stays clear.
    const QPointF e(std::clamp(l.anchor.x(), l.rect.left(), l.rect.right()),
                    std::clamp(l.anchor.y(), l.rect.top(), l.rect.bottom()));
    QColor c = l.color;
    c.setAlpha(140);
    p.setPen(QPen(c, 1));
    p.drawLine(l.anchor, e);
  }
  for (const Label& l : labels_) {
    if (draw_text) {
      draw_text(p, l);
      continue;
    }
    // A light box under the text: readable over arms, ellipses and obstacles alike.
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(255, 255, 255, 190));
    p.drawRoundedRect(l.rect, 2, 2);
    p.setFont(l.font);
    p.setPen(l.color);
    p.drawText(l.baseline, l.text);
  }
  p.restore();
}

}  // namespace dal
