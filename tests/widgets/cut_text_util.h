#pragma once
// Nothing cut (issue 24, point 3): walks what a window shows and names every text that is
// elided or clipped (a dock tab's title too), every plot legend that drops a trace, a plot read-out that covers the
// point it describes, and scene labels that touch each other or the read-out. Each finding
// names the dock, the widget and the widths; an empty list means nothing is cut. Shared by
// the suites that check a layout (1280x800, presentation mode).
#include <QAbstractButton>
#include <QAbstractScrollArea>
#include <QComboBox>
#include <QDockWidget>
#include <QGraphicsTextItem>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QStyleOptionComboBox>
#include <QStyleOptionHeader>
#include <QStyleOptionTab>
#include <QTabBar>
#include <QTableView>
#include <QTextDocumentFragment>
#include <QTextEdit>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtTest>
#include <cmath>

#include "widgets/plots.h"
#include "widgets/scene_view.h"
#include "widgets/view3d.h"

namespace dal::test {

/// "dock 'Null space' QLabel 'share' ('absolute task (5.2)...')": where a finding is.
inline QString whereIs(const QWidget* w, const QString& text = {}) {
  QString dock;
  for (const QWidget* p = w; p; p = p->parentWidget())
    if (auto* d = qobject_cast<const QDockWidget*>(p)) {
      dock = QString("dock '%1' ").arg(d->windowTitle());
      break;
    }
  QString t = text;
  t.replace('\n', ' ');
  if (t.size() > 60) t = t.left(57) + "...";
  return QString("%1%2%3%4").arg(dock, w->metaObject()->className(),
                                 w->objectName().isEmpty() ? QString() : " '" + w->objectName() + "'",
                                 t.isEmpty() ? QString() : " ('" + t + "')");
}

/// Shown on the screen: visible, and not wholly clipped away by its ancestors.
inline bool shownOnScreen(const QWidget* w) {
  if (!w->isVisible()) return false;
  QRect r(w->mapTo(w->window(), QPoint(0, 0)), w->size());
  for (const QWidget* p = w->parentWidget(); p && !r.isEmpty(); p = p->parentWidget())
    r &= QRect(p->mapTo(w->window(), QPoint(0, 0)), p->size());
  return !r.isEmpty();
}

/// A widget its ancestors clip (part of it lies outside one of them): "clipped ... WxH of
/// WxH shown". Cut below is fine when a scroll bar reaches it (a dock scrolls down to its
/// further lines); cut at the side only inside a table or text view meant to scroll so
/// (tableCuts judges a table's columns): a line read by scrolling a dock sideways is cut.
inline QString clippedText(const QWidget* w) {
  const QRect full(w->mapTo(w->window(), QPoint(0, 0)), w->size());
  QRect r = full;
  bool scroll_h = false, scroll_v = false;
  for (const QWidget* p = w->parentWidget(); p; p = p->parentWidget()) {
    r &= QRect(p->mapTo(w->window(), QPoint(0, 0)), p->size());
    if (auto* sa = qobject_cast<const QAbstractScrollArea*>(p)) {
      const bool view = qobject_cast<const QAbstractItemView*>(p) || qobject_cast<const QTextEdit*>(p) ||
                        qobject_cast<const QPlainTextEdit*>(p);
      scroll_h |= view && sa->horizontalScrollBar()->maximum() > 0 && sa->horizontalScrollBarPolicy() != Qt::ScrollBarAlwaysOff;
      scroll_v |= sa->verticalScrollBar()->maximum() > 0 && sa->verticalScrollBarPolicy() != Qt::ScrollBarAlwaysOff;
    }
  }
  if (r.isEmpty()) return {};
  const bool cut_h = r.width() < full.width() && !scroll_h, cut_v = r.height() < full.height() && !scroll_v;
  if (!cut_h && !cut_v) return {};
  return QString("clipped%1: %2x%3 of %4x%5 shown")
      .arg(cut_h ? " at the side" : " without a scroll bar")
      .arg(r.width()).arg(r.height()).arg(full.width()).arg(full.height());
}

inline bool looksElided(const QString& t) { return t.contains(QChar(0x2026)) || t.endsWith("..."); }

/// Findings for one label: a one-line text wider or taller than its contents, a wrapped one
/// taller than the label, a text elided by code.
inline QString labelCut(const QLabel* l) {
  const QString t = l->text();
  if (t.isEmpty()) return {};
  if (looksElided(t)) return "elided text";
  const QRect cr = l->contentsRect().adjusted(l->margin(), l->margin(), -l->margin(), -l->margin());
  if (l->wordWrap()) {
    const int need = l->heightForWidth(l->width());
    if (need > l->height()) return QString("wrapped text needs %1 px height, has %2").arg(need).arg(l->height());
    return {};
  }
  const QSize need = l->sizeHint();
  if (need.width() > l->width())
    return QString("text needs %1 px width, has %2 (contents %3)").arg(need.width()).arg(l->width()).arg(cr.width());
  if (need.height() > l->height()) return QString("text needs %1 px height, has %2").arg(need.height()).arg(l->height());
  return {};
}

inline QString comboCut(const QComboBox* c) {
  QStyleOptionComboBox opt;
  opt.initFrom(c);
  opt.editable = c->isEditable();
  opt.currentText = c->currentText();
  opt.frame = c->hasFrame();
  const QRect edit = c->style()->subControlRect(QStyle::CC_ComboBox, &opt, QStyle::SC_ComboBoxEditField, c);
  const int need = c->fontMetrics().horizontalAdvance(c->currentText()) + (c->itemIcon(c->currentIndex()).isNull() ? 0 : c->iconSize().width() + 4);
  if (need > edit.width()) return QString("current text needs %1 px, has %2").arg(need).arg(edit.width());
  return {};
}

inline QString lineEditCut(const QLineEdit* e) {
  const QString t = e->displayText();
  if (t.isEmpty()) return {};
  const QMargins tm = e->textMargins();
  const int frame = e->hasFrame() ? e->style()->pixelMetric(QStyle::PM_DefaultFrameWidth, nullptr, e) : 0;
  // QLineEdit keeps 2 px on each side of the text (its horizontalMargin).
  const int room = e->contentsRect().width() - tm.left() - tm.right() - 2 * frame - 4;
  const int need = e->fontMetrics().horizontalAdvance(t);
  if (need > room) return QString("text needs %1 px, has %2").arg(need).arg(room);
  return {};
}

/// A table's header sections and cells each wide (and tall) enough for their text, the
/// columns and rows either inside the viewport or reachable by a scroll bar; unless
/// `sideways_ok`, all columns inside the viewport (read side by side, without scrolling).
inline QStringList tableCuts(const QTableView* t, bool sideways_ok = false) {
  QStringList out;
  const QAbstractItemModel* m = t->model();
  if (!m) return out;
  for (const QHeaderView* h : {t->horizontalHeader(), t->verticalHeader()}) {
    if (!h->isVisible()) continue;
    const int n = h->orientation() == Qt::Horizontal ? m->columnCount() : m->rowCount();
    for (int i = 0; i < n; ++i) {
      if (h->isSectionHidden(i) || h->sectionSize(i) == 0) continue;
      const QString text = m->headerData(i, h->orientation(), Qt::DisplayRole).toString();
      if (text.isEmpty()) continue;
      QStyleOptionHeader opt;
      opt.initFrom(h);
      opt.section = i;
      opt.text = text;
      opt.fontMetrics = h->fontMetrics();
      if (h->isSortIndicatorShown() && h->sortIndicatorSection() == i) opt.sortIndicator = QStyleOptionHeader::SortDown;
      const QSize need = h->style()->sizeFromContents(QStyle::CT_HeaderSection, &opt, QSize(), h);
      const int have = h->sectionSize(i);
      const int need_along = h->orientation() == Qt::Horizontal ? need.width() : need.height();
      if (need_along > have)
        out << QString("%1: header '%2' needs %3 px, section has %4").arg(whereIs(t), text.simplified()).arg(need_along).arg(have);
      if (h->orientation() == Qt::Horizontal && need.height() > h->height())
        out << QString("%1: header '%2' needs %3 px height, header has %4").arg(whereIs(t), text.simplified()).arg(need.height()).arg(h->height());
      // A column partly shown (a table scrolled sideways, its section wider than the
      // viewport) shows its title: a centred one sat in the part scrolled away.
      if (h->orientation() == Qt::Horizontal) {
        const int x = h->sectionViewportPosition(i), vw = h->viewport()->width();
        if (x < vw && x + have > 0) {
          const int m = h->style()->pixelMetric(QStyle::PM_HeaderMargin, nullptr, h);
          int tw = 0;
          for (const QString& line : text.split('\n')) tw = std::max(tw, h->fontMetrics().horizontalAdvance(line) + 2 * m);
          const Qt::Alignment a = QStyle::visualAlignment(h->layoutDirection(), h->defaultAlignment());
          const int x0 = (a & Qt::AlignLeft) ? x : (a & Qt::AlignRight) ? x + have - tw : x + (have - tw) / 2;
          if (x0 < 0 || x0 + tw > vw)
            out << QString("%1: header '%2' drawn at %3..%4 px, the viewport shows 0..%5").arg(whereIs(t), text.simplified()).arg(x0).arg(x0 + tw).arg(vw);
        }
      }
    }
  }
  QStyleOptionViewItem opt;
  opt.initFrom(t->viewport());
  opt.font = t->font();
  opt.fontMetrics = t->fontMetrics();
  opt.features = t->wordWrap() ? QStyleOptionViewItem::WrapText : QStyleOptionViewItem::None;
  int last_row = -1, last_col = -1;
  for (int r = 0; r < m->rowCount(); ++r) {
    if (t->isRowHidden(r)) continue;
    last_row = r;
    for (int c = 0; c < m->columnCount(); ++c) {
      if (t->isColumnHidden(c)) continue;
      last_col = c;
      const QModelIndex i = m->index(r, c);
      const QString text = i.data(Qt::DisplayRole).toString();
      if (text.isEmpty() || t->indexWidget(i)) continue;
      const int span_c = t->columnSpan(r, c), span_r = t->rowSpan(r, c);
      int w = 0, ht = 0;
      for (int k = 0; k < span_c; ++k) w += t->columnWidth(c + k);
      for (int k = 0; k < span_r; ++k) ht += t->rowHeight(r + k);
      QStyleOptionViewItem o = opt;
      o.rect = QRect(0, 0, w, ht);
      const QSize one_line = t->itemDelegateForIndex(i)->sizeHint(o, i);
      if (one_line.width() > w && !t->wordWrap())
        out << QString("%1: cell (%2,%3) '%4' needs %5 px, column has %6").arg(whereIs(t)).arg(r).arg(c).arg(text.simplified()).arg(one_line.width()).arg(w);
      // Wrapped, the text takes as many lines as the column's width gives it.
      const QFont f = i.data(Qt::FontRole).canConvert<QFont>() ? i.data(Qt::FontRole).value<QFont>() : t->font();
      const QFontMetrics fm(f);
      const int margin = 2 * (t->style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, t) + 1);
      const QRect br = fm.boundingRect(QRect(0, 0, std::max(1, w - margin), 100000),
                                       (t->wordWrap() ? Qt::TextWordWrap : 0) | Qt::AlignLeft, text);
      const bool unbreakable = br.width() > w - margin;
      if (t->wordWrap() && unbreakable)
        out << QString("%1: cell (%2,%3) '%4' has a word wider than the column (%5 px of %6)").arg(whereIs(t)).arg(r).arg(c).arg(text.simplified()).arg(br.width()).arg(w - margin);
      if (br.height() > ht)
        out << QString("%1: cell (%2,%3) '%4' needs %5 px height, row has %6").arg(whereIs(t)).arg(r).arg(c).arg(text.simplified()).arg(br.height()).arg(ht);
    }
  }
  // The last row and column inside the viewport, or a scroll bar that reaches them.
  const QWidget* vp = t->viewport();
  if (last_row >= 0 && t->verticalScrollBar()->maximum() == 0 &&
      t->rowViewportPosition(last_row) + t->rowHeight(last_row) > vp->height())
    out << QString("%1: last row ends at %2 px, the viewport is %3 px tall and does not scroll").arg(whereIs(t))
               .arg(t->rowViewportPosition(last_row) + t->rowHeight(last_row)).arg(vp->height());
  if (last_col >= 0) {
    const int right = t->columnViewportPosition(last_col) + t->columnWidth(last_col);
    if (right > vp->width() + t->horizontalScrollBar()->maximum() - t->horizontalScrollBar()->value())
      out << QString("%1: last column ends at %2 px, the viewport is %3 px wide and does not scroll there").arg(whereIs(t)).arg(right).arg(vp->width());
    // A student reads a table's columns side by side: one that needs the scroll bar to be
    // read (the task stack's Gain) is cut too.
    else if (right > vp->width() && !sideways_ok)
      out << QString("%1: columns need %2 px, the viewport shows %3 (scroll to read '%4')").arg(whereIs(t)).arg(right).arg(vp->width())
                 .arg(m->headerData(last_col, Qt::Horizontal).toString().simplified());
  }
  return out;
}

/// A text view whose content runs past its viewport without a scroll bar to reach it.
inline QString textViewCut(const QAbstractScrollArea* a) {
  QRect end;
  if (auto* te = qobject_cast<const QTextEdit*>(a)) {
    QTextCursor c(te->document());
    c.movePosition(QTextCursor::End);
    end = te->cursorRect(c);
    if (te->document()->isEmpty()) return {};
  } else if (auto* pe = qobject_cast<const QPlainTextEdit*>(a)) {
    QTextCursor c(pe->document());
    c.movePosition(QTextCursor::End);
    end = pe->cursorRect(c);
    if (pe->document()->isEmpty()) return {};
  } else {
    return {};
  }
  const QScrollBar* v = a->verticalScrollBar();
  const bool can_scroll = v->maximum() > v->value() && a->verticalScrollBarPolicy() != Qt::ScrollBarAlwaysOff;
  if (end.bottom() > a->viewport()->height() && !can_scroll)
    return QString("text ends at %1 px, the viewport is %2 px tall and cannot scroll").arg(end.bottom()).arg(a->viewport()->height());
  return {};
}

/// A dock whose content is taller than the dock (its scroll bar shows and the last lines
/// are cut at its edge until scrolled): for the docks a student reads whole while it runs.
inline QString dockScrolls(const QDockWidget* d) {
  auto* sa = qobject_cast<const QAbstractScrollArea*>(d->widget());
  if (!sa || !shownOnScreen(d)) return {};
  const int over = sa->verticalScrollBar()->maximum();
  if (over <= 0) return {};
  return QString("dock '%1': content %2 px taller than its %3 px (the last lines are cut until scrolled)")
      .arg(d->windowTitle()).arg(over).arg(sa->viewport()->height());
}

/// A tab bar's tabs (the dock areas' "Null space | Equations | ..."): each tab's text whole in
/// the room the style gives it inside its tab (the room QTabBar elides to when it paints),
/// and each tab inside the bar (not scrolled away behind its arrows).
inline QStringList tabBarCuts(const QTabBar* bar) {
  QStringList out;
  const QFontMetrics fm = bar->fontMetrics();
  for (int i = 0; i < bar->count(); ++i) {
    if (!bar->isTabVisible(i)) continue;
    const QString text = bar->tabText(i);
    if (text.isEmpty()) continue;
    const QString where = QString("%1 tab '%2'").arg(whereIs(bar), text);
    QStyleOptionTab opt;
    opt.initFrom(bar);
    opt.rect = bar->tabRect(i);
    opt.text = text;
    opt.shape = bar->shape();
    opt.documentMode = bar->documentMode();
    opt.icon = bar->tabIcon(i);
    opt.iconSize = bar->iconSize();
    const QRect room = bar->style()->subElementRect(QStyle::SE_TabBarTabText, &opt, bar);
    const bool vertical = opt.shape == QTabBar::RoundedWest || opt.shape == QTabBar::RoundedEast ||
                          opt.shape == QTabBar::TriangularWest || opt.shape == QTabBar::TriangularEast;
    const int have = vertical ? room.height() : room.width();
    const int need = fm.horizontalAdvance(text);
    if (need > have) out << QString("%1: text needs %2 px, the tab gives it %3 (tab %4 px wide)").arg(where).arg(need).arg(have).arg(vertical ? opt.rect.height() : opt.rect.width());
    if (!bar->rect().contains(opt.rect)) out << QString("%1: tab at %2..%3 px lies outside the %4 px bar").arg(where).arg(opt.rect.left()).arg(opt.rect.right()).arg(bar->width());
  }
  return out;
}

/// Every shown text under `root` that is elided or clipped (see the file's comment). Tables
/// named in `scroll_sideways` (object names) may need their horizontal scroll bar to reach
/// the last column; their cells are still checked whole (the caller says why it allows it).
inline QStringList cutTexts(QWidget* root, const QStringList& scroll_sideways = {}) {
  QStringList out;
  QList<QWidget*> all = root->findChildren<QWidget*>();
  all.prepend(root);
  for (QWidget* w : all) {
    if (!shownOnScreen(w)) continue;
    QString text, why;
    QStringList more;
    if (auto* l = qobject_cast<QLabel*>(w)) {
      text = l->text();
      why = labelCut(l);
    } else if (auto* b = qobject_cast<QAbstractButton*>(w)) {
      text = b->text();
      if (!text.isEmpty() && b->sizeHint().width() > b->width())
        why = QString("needs %1 px width, has %2").arg(b->sizeHint().width()).arg(b->width());
    } else if (auto* c = qobject_cast<QComboBox*>(w)) {
      text = c->currentText();
      why = comboCut(c);
    } else if (auto* e = qobject_cast<QLineEdit*>(w)) {
      text = e->displayText();
      why = lineEditCut(e);
    } else if (auto* tb = qobject_cast<QTabBar*>(w)) {
      more = tabBarCuts(tb);
    } else if (auto* t = qobject_cast<QTableView*>(w)) {
      more = tableCuts(t, !t->objectName().isEmpty() && scroll_sideways.contains(t->objectName()));
    } else if (auto* a = qobject_cast<QAbstractScrollArea*>(w)) {
      why = textViewCut(a);
    }
    if (why.isEmpty() && (!text.isEmpty() || qobject_cast<QTableView*>(w))) why = clippedText(w);
    if (!why.isEmpty()) out << whereIs(w, text) + ": " + why;
    out << more;
  }
  return out;
}

/// The legend of a plot: every trace (a solid, wide pen, or a B - A difference) has a
/// visible marker whose text is shown whole inside the legend and the chart.
inline QStringList legendCuts(PlotChart* c) {
  QStringList out;
  if (!shownOnScreen(c)) return out;
  QChart* ch = c->chart();
  QLegend* lg = ch->legend();
  const QString plot = QString("plot '%1'").arg(ch->title());
  QList<QGraphicsTextItem*> texts;
  QList<QGraphicsItem*> todo = lg->childItems();
  while (!todo.isEmpty()) {
    QGraphicsItem* i = todo.takeFirst();
    if (auto* t = dynamic_cast<QGraphicsTextItem*>(i)) texts << t;
    todo << i->childItems();
  }
  const QRectF legend_box = lg->sceneBoundingRect().adjusted(-0.5, -0.5, 0.5, 0.5);
  const QRectF chart_box = ch->sceneBoundingRect().adjusted(-0.5, -0.5, 0.5, 0.5);
  // The title: Qt Charts elides a title wider than the chart ("...; dotted: B: obstacle task
  // off (tasks[2].enabled..."); its item shows the whole text, inside the chart.
  if (!ch->title().isEmpty()) {
    const QString want = QTextDocumentFragment::fromHtml(ch->title()).toPlainText().simplified();
    QList<QGraphicsItem*> items = ch->childItems();
    QGraphicsTextItem* title = nullptr;
    while (!items.isEmpty()) {
      QGraphicsItem* i = items.takeFirst();
      if (i == lg) continue;
      auto* t = dynamic_cast<QGraphicsTextItem*>(i);
      if (t && t->isVisible() && t->font() == ch->titleFont()) {
        const QString shown = t->toPlainText().simplified();
        if (shown == want || looksElided(shown) || want.startsWith(shown.left(8))) title = t;
      }
      items << i->childItems();
    }
    const QString shown = title ? title->toPlainText().simplified() : QString();
    if (shown != want)
      out << QString("%1: title shows '%2'").arg(plot, shown);
    else if (!chart_box.contains(title->sceneBoundingRect()))
      out << QString("%1: title lies outside the chart").arg(plot);
  }
  // The axes' tick labels: Qt Charts elides them ("...") when the chart leaves the plot too
  // little height (a three-line compare title over a joint plot's legend at 1280x800).
  QList<QFont> tick_fonts;
  for (QAbstractAxis* a : ch->axes()) tick_fonts << a->labelsFont();
  QList<QGraphicsItem*> all = ch->childItems();
  while (!all.isEmpty()) {
    QGraphicsItem* i = all.takeFirst();
    if (i == lg) continue;
    auto* t = dynamic_cast<QGraphicsTextItem*>(i);
    if (t && t->isVisible() && tick_fonts.contains(t->font()) && looksElided(t->toPlainText()))
      out << QString("%1: axis label '%2' elided").arg(plot, t->toPlainText());
    all << i->childItems();
  }
  for (QAbstractSeries* s : ch->series()) {
    auto* ls = qobject_cast<QLineSeries*>(s);
    if (!ls || ls->name().isEmpty()) continue;
    const bool trace = (ls->pen().style() == Qt::SolidLine && ls->pen().widthF() >= 2) || ls->name().endsWith("B - A");
    if (!trace) continue;
    const QList<QLegendMarker*> ms = lg->markers(s);
    if (ms.isEmpty() || !ms.front()->isVisible() || !lg->isVisible()) {
      out << QString("%1: trace '%2' has no legend marker").arg(plot, ls->name());
      continue;
    }
    const QString label = ms.front()->label();
    QGraphicsTextItem* shown = nullptr;
    QString seen;
    for (QGraphicsTextItem* t : texts) {
      const QString p = t->toPlainText();
      if (p == label && t->isVisible()) shown = t;
      else if (!p.isEmpty() && (label.startsWith(p.left(2)) || looksElided(p))) seen = p;
    }
    if (!shown) {
      out << QString("%1: legend shows '%2' for trace '%3' (elided or hidden)").arg(plot, seen, label);
      continue;
    }
    const QRectF r = shown->sceneBoundingRect();
    if (!legend_box.contains(r) || !chart_box.contains(r))
      out << QString("%1: legend text '%2' at (%3,%4 %5x%6) lies outside the legend (%7,%8 %9x%10) or the chart")
                 .arg(plot, label).arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height())
                 .arg(legend_box.x()).arg(legend_box.y()).arg(legend_box.width()).arg(legend_box.height());
  }
  return out;
}

/// Hovers the plot at a few times (QTest mouse moves over its plot area) and checks that the
/// read-out box covers neither the pointer nor the hovered points of the traces it lists.
inline QStringList hoverCuts(PlotChart* c) {
  QStringList out;
  if (!shownOnScreen(c)) return out;
  QChart* ch = c->chart();
  const QString plot = QString("plot '%1'").arg(ch->title());
  QLabel* box = c->findChild<QLabel*>(QString(), Qt::FindDirectChildrenOnly);  // the read-out
  if (!box) return {plot + ": no read-out box"};
  auto toView = [&](const QPointF& chart_pos) { return c->mapFromScene(ch->mapToScene(chart_pos)); };
  const QRectF area = ch->plotArea();
  QTest::mouseMove(c->viewport(), toView(area.center()));  // enter the chart first
  QTest::qWait(5);
  for (double fx : {0.08, 0.3, 0.5, 0.7, 0.92})
    for (double fy : {0.15, 0.5, 0.85}) {
      const QPoint at = toView(QPointF(area.left() + fx * area.width(), area.top() + fy * area.height()));
      QTest::mouseMove(c->viewport(), at);
      QTest::qWait(40);  // under X the move arrives as the server's pointer motion
      if (!box->isVisible()) {
        out << QString("%1: no read-out when hovered at (%2,%3)").arg(plot).arg(at.x()).arg(at.y());
        continue;
      }
      const QRect b(c->viewport()->mapFrom(c, box->pos()), box->size());
      if (b.contains(at))
        out << QString("%1: read-out box (%2,%3 %4x%5) covers the pointer at (%6,%7)")
                   .arg(plot).arg(b.x()).arg(b.y()).arg(b.width()).arg(b.height()).arg(at.x()).arg(at.y());
      const double t = ch->mapToValue(ch->mapFromScene(c->mapToScene(at))).x();
      for (QAbstractSeries* s : ch->series()) {
        auto* ls = qobject_cast<QLineSeries*>(s);
        if (!ls || ls->count() == 0 || ls->name().isEmpty()) continue;
        if (!box->text().contains(ls->name().remove(" (B)"))) continue;  // the box lists it
        const QList<QPointF> pts = ls->points();
        const auto near = std::min_element(pts.begin(), pts.end(), [t](const QPointF& a, const QPointF& b) {
          return std::abs(a.x() - t) < std::abs(b.x() - t);
        });
        if (std::abs(near->x() - t) > 0.02 * (pts.back().x() - pts.front().x() + 1e-9)) continue;  // not drawn there
        const QPoint sp = toView(ch->mapToPosition(*near, ls));
        if (b.adjusted(-2, -2, 2, 2).contains(sp))
          out << QString("%1: read-out box (%2,%3 %4x%5) covers the hovered point of '%6' at (%7,%8)")
                     .arg(plot).arg(b.x()).arg(b.y()).arg(b.width()).arg(b.height()).arg(ls->name()).arg(sp.x()).arg(sp.y());
      }
    }
  QTest::mouseMove(c->window(), QPoint(2, 2));
  return out;
}

/// "(x,y wxh)" of a box, whole pixels.
inline QString boxText(const QRectF& r) {
  return QString("(%1,%2 %3x%4)").arg(r.x(), 0, 'f', 0).arg(r.y(), 0, 'f', 0).arg(r.width(), 0, 'f', 0).arg(r.height(), 0, 'f', 0);
}

/// Waits for a view's frame at its current size when its labels were placed for another
/// (the view was just resized by a dock): they are judged as drawn at this size.
template <class View>
void drawnAtItsSize(View* v) {
  if (v->labelLayout().bounds() == QRectF(v->rect())) return;
  QSignalSpy drawn(v, &View::frameDrawn);
  v->update();
  drawn.wait(1000);
}

/// Placed labels of a view: inside it, none overlapping or touching another (at least a
/// pixel between their boxes), none on a region in `keep_clear` (named).
inline QStringList placedLabelCuts(const QWidget* v, const LabelLayout& layout,
                                   const std::vector<std::pair<QString, QRectF>>& keep_clear, const QString& name) {
  QStringList out;
  const auto& L = layout.labels();
  const QRectF view(QPointF(0, 0), QSizeF(v->size()));
  for (size_t i = 0; i < L.size(); ++i) {
    const QRectF a = L[i].rect;
    if (!view.contains(a)) out << QString("%1: label '%2' %3 leaves the view %4").arg(name, L[i].text, boxText(a), boxText(view));
    for (size_t j = i + 1; j < L.size(); ++j)
      if (a.adjusted(-1, -1, 1, 1).intersects(L[j].rect))
        out << QString("%1: labels '%2' %3 and '%4' %5 %6").arg(name, L[i].text, boxText(a), L[j].text, boxText(L[j].rect),
                                                                 a.intersects(L[j].rect) ? "overlap" : "touch");
    for (const auto& [what, r] : keep_clear)
      if (a.adjusted(-1, -1, 1, 1).intersects(r))
        out << QString("%1: label '%2' %3 on %4 %5").arg(name, L[i].text, boxText(a), what, boxText(r));
  }
  return out;
}

/// The scene view's labels as last painted (placedLabelCuts), clear of the read-out box, the
/// s gauge and the regions the view keeps clear; its compare legend inside the view, clear
/// of those, each run's label whole.
inline QStringList labelCuts(SceneView* v, const QString& name = "scene view") {
  QStringList out;
  if (!shownOnScreen(v)) return out;
  drawnAtItsSize(v);
  const QRectF view(QPointF(0, 0), QSizeF(v->size()));
  std::vector<std::pair<QString, QRectF>> keep_clear;
  if (!v->readoutRect().isNull()) keep_clear.push_back({"the read-out box", v->readoutRect()});
  if (!v->gaugeRect().isNull()) keep_clear.push_back({"the s gauge", v->gaugeRect()});
  const SceneView::CompareLegend legend = v->compareLegend();
  for (const QRectF& b : v->labelLayout().blocks())  // the scale bar, the compare legend
    if (b != v->readoutRect() && b != v->gaugeRect()) keep_clear.push_back({b == legend.box ? "the compare legend" : "a region kept clear", b});
  if (!legend.rows.empty()) {
    if (!view.contains(legend.box)) out << QString("%1: compare legend %2 leaves the view %3").arg(name, boxText(legend.box), boxText(view));
    for (const auto& [what, r] : keep_clear)
      if (r != legend.box && legend.box.intersects(r)) out << QString("%1: compare legend %2 on %3 %4").arg(name, boxText(legend.box), what, boxText(r));
    const QFontMetricsF fm(legend.font);
    for (const auto& row : legend.rows) {
      const QRectF need = fm.boundingRect(QRectF(row.text_rect.topLeft(), QSizeF(row.text_rect.width(), 1e5)), row.flags, row.text);
      if (need.width() > row.text_rect.width() + 0.5 || need.height() > row.text_rect.height() + 0.5 || !legend.box.contains(row.text_rect))
        out << QString("%1: compare legend's '%2' needs %3x%4 px, drawn in %5 in the box %6").arg(name, row.text)
                   .arg(need.width(), 0, 'f', 0).arg(need.height(), 0, 'f', 0).arg(boxText(row.text_rect), boxText(legend.box));
    }
  }
  out << placedLabelCuts(v, v->labelLayout(), keep_clear, name);
  return out;
}

/// The 3D view's labels as last painted (placedLabelCuts), clear of the read-out's lines and
/// the mouse help it keeps clear.
inline QStringList labelCuts(View3D* v, const QString& name = "3D view") {
  if (!shownOnScreen(v)) return {};
  drawnAtItsSize(v);
  std::vector<std::pair<QString, QRectF>> keep_clear;
  for (const QRectF& b : v->labelLayout().blocks()) keep_clear.push_back({"the read-out or the mouse help", b});
  return placedLabelCuts(v, v->labelLayout(), keep_clear, name);
}

}  // namespace dal::test
