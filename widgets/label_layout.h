#pragma once
// Scene labels placed so that none covers another (issue 14: w_A, w_R, w_B, the bottle,
// the target and "A (master)" piled up into one unreadable mass near the grasp). A view
// queues its labels while it paints (each with the spot it would like, beside its anchor),
// marks what no label may cover (the read-out box, the s gauge), then places them greedily
// in the order queued: the wanted spot if free, else the nearest free spot on rings around
// it, with a thin leader line back to the anchor when the label had to move away.
#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <functional>
#include <vector>

class QPainter;

namespace dal {

class LabelLayout {
 public:
  struct Label {
    QString text;
    QFont font;
    QColor color;
    QPointF anchor;    ///< the point the label names (the leader line's end)
    QPointF baseline;  ///< where the text's baseline starts once placed
    QRectF rect;       ///< the text's box once placed (with a small margin)
    bool moved = false;
  };
  void reset(const QRectF& bounds);
  /// A region no label may cover.
  void block(const QRectF& r) { blocks_.push_back(r); }
  /// A label wanted with its baseline at anchor + offset.
  void add(const QString& text, const QFont& f, const QColor& c, const QPointF& anchor, const QPointF& offset);
  /// Places every queued label (see above); then labels() holds their final boxes.
  void place();
  /// Places and draws: the text by `draw_text` (default QPainter::drawText with the label's
  /// font and colour), the leader lines in the label's colour, faint.
  void draw(QPainter& p, const std::function<void(QPainter&, const Label&)>& draw_text = {});
  const std::vector<Label>& labels() const { return labels_; }
  const std::vector<QRectF>& blocks() const { return blocks_; }
  /// The view's rectangle the labels were last placed in.
  const QRectF& bounds() const { return bounds_; }

 private:
  QRectF bounds_;
  std::vector<QRectF> blocks_;
  std::vector<Label> labels_;
  bool placed_ = false;
};

}  // namespace dal
