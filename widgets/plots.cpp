#include "widgets/plots.h"

// One chart of a quantity of the catalogue against time (runs A and B, the cursor, the
// read-out, its CSV); the Plots dock that holds two of them is plots_panel.cpp.

#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dal {

namespace {
// Ten of Tableau's, then four darker ones, so that Baxter's 14 joints each have a colour of
// their own (with ten, B4 took A1's blue).
const QColor kJointColors[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
                               QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(127, 127, 127),
                               QColor(188, 189, 34), QColor(23, 190, 207), QColor(0, 0, 0),   QColor(0, 90, 60),
                               QColor(90, 90, 200),   QColor(150, 60, 0)};
constexpr int kJointColorCount = sizeof kJointColors / sizeof kJointColors[0];
}  // namespace

PlotChart::PlotChart(SimRunner* runner, Document* doc, PlotQuantity q, QWidget* parent)
    : QChartView(parent), runner_(runner), doc_(doc), q_(q) {
  auto* c = new QChart;
  c->setMargins(QMargins(4, 4, 4, 4));
  c->layout()->setContentsMargins(0, 0, 0, 0);  // the chart's own frame margins: room for the axes
  c->setBackgroundRoundness(0);
  c->legend()->setAlignment(Qt::AlignRight);
  ax_ = new QValueAxis;
  ay_ = new QValueAxis;
  // The unit in the time labels, no axis title: the line it took is what the labels lacked in
  // a 1280x800 Plots dock (they were elided to "...").
  ax_->setTitleText(tr("t [s]"));
  ax_->setTitleVisible(false);
  ax_->setLabelFormat("%.3g s");
  ay_->setLabelFormat("%.3g");
  c->addAxis(ax_, Qt::AlignBottom);
  c->addAxis(ay_, Qt::AlignLeft);
  cursor_ = new QLineSeries;
  cursor_->setPen(QPen(QColor(200, 30, 60), 1.5));
  pin_line_ = new QLineSeries;
  pin_line_->setPen(QPen(QColor(30, 30, 30), 1.2, Qt::DotLine));
  for (QLineSeries* l : {cursor_, pin_line_}) {
    c->addSeries(l);
    l->attachAxis(ax_);
    l->attachAxis(ay_);
  }
  setChart(c);
  setMouseTracking(true);
  viewport()->setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  readout_ = new QLabel(this);
  readout_->setAttribute(Qt::WA_TransparentForMouseEvents);
  readout_->setStyleSheet("QLabel { background: rgba(255,255,255,225); border: 1px solid #999; padding: 2px; }");
  readout_->setWordWrap(true);
  readout_->hide();
  setFontScale(1);
  setRenderHint(QPainter::Antialiasing, false);
  // The chart repaints when refresh() or setQuantity() says so. With the default mode each
  // scene's item pass ends in QGraphicsView::dispatchPendingUpdateRequests, which repaints
  // at once: two charts would cost two extra window repaints and flushes on every refresh.
  setViewportUpdateMode(QGraphicsView::NoViewportUpdate);
  // Low enough that the timeline below the charts shows in the Plots dock at 1280x800 with
  // the dock tabs (Plots, Joints, SNS iterations) under it; at 160 the dock scrolled it away.
  setMinimumHeight(120);
  setQuantity(q);
}

void PlotChart::setFontScale(double s) {
  font_scale_ = s;
  QChart* c = chart();
  if (!c) return;
  const QString fam = font().family();
  c->legend()->setFont(QFont(fam, std::max(5, static_cast<int>(std::lround(7 * s)))));
  QFont title(fam, static_cast<int>(std::lround(9 * s)));
  title.setBold(true);
  c->setTitleFont(title);
  fitTitle();
  for (QAbstractAxis* a : c->axes()) {
    a->setLabelsFont(QFont(fam, static_cast<int>(std::lround(7 * s))));
    a->setTitleFont(QFont(fam, static_cast<int>(std::lround(8 * s))));
  }
  QFont rf = readout_ ? readout_->font() : font();
  rf.setPointSizeF(8 * s);
  if (readout_) readout_->setFont(rf);
  viewport()->update();
}

void PlotChart::setQuantity(PlotQuantity q) {
  q_ = q;
  setTitle(plotName(q));
  for (QLineSeries* s : series_) {
    chart()->removeSeries(s);
    delete s;
  }
  series_.clear();
  const QuantityInfo& info = quantityInfo(q);
  setToolTip(QString("%1\n%2%3\nHover: time and values; click: pin a time").arg(
      info.title, info.equation, info.unit.isEmpty() ? QString() : tr(" [%1]").arg(info.unit)));
  pin(std::numeric_limits<double>::quiet_NaN());
  viewport()->update();
}

int PlotChart::pointCount() const {
  int n = 0;
  for (const QLineSeries* s : series_) n += s->count();
  return n;
}

std::vector<PlotSeries> PlotChart::seriesB() const {
  // Compare mode: B's traces of the same quantity (not its reference lines: A's limits,
  // bounds and d_T are drawn once; B's own ones are in its scene).
  std::vector<PlotSeries> out;
  if (const Simulation* b = runner_->simB())
    for (PlotSeries& c : quantityInfo(q_).series(b->scene()))
      if (!c.reference) out.push_back(std::move(c));
  if (!difference_ || !runner_->sim()) return out;
  // B - A: each of B's traces minus A's trace of the same name at the same instant.
  const std::vector<Sample>& SA = runner_->sim()->samples();
  std::vector<PlotSeries> d;
  for (const PlotSeries& c : out)
    for (const PlotSeries& a : quantityInfo(q_).series(doc_->scene()))
      if (a.name == c.name && !a.reference) {
        PlotSeries x = c;
        x.name = c.name + " B - A";
        x.value = [bv = c.value, av = a.value, &SA](const Sample& y) {
          const int i = sampleNear(SA, y.t);
          return i >= 0 ? bv(y) - av(SA[i]) : NAN;
        };
        d.push_back(std::move(x));
      }
  return d;
}

void PlotChart::setDifference(bool on) {
  if (on == difference_) return;
  difference_ = on;
  setQuantity(q_);  // the set of curves changes
}

void PlotChart::refresh(double t_cursor) {
  const Simulation* sim = runner_->sim();
  if (!sim) return;
  const auto& S = sim->samples();
  const Simulation* simB = runner_->simB();
  // B - A alone when the difference is asked for (A's values would squash it).
  const bool diff = difference_ && simB;
  const std::vector<PlotSeries> cs = diff ? std::vector<PlotSeries>{} : quantityInfo(q_).series(doc_->scene());
  const std::vector<PlotSeries> csB = seriesB();
  const size_t nA = cs.size();
  // (Re)create the series when the set of curves changed (another quantity, compare on/off).
  if (nA + csB.size() != series_.size() || compared_ != (simB != nullptr)) {
    setQuantity(q_);
    compared_ = simB != nullptr;
    for (size_t k = 0; k < nA + csB.size(); ++k) {
      const bool b = k >= nA;
      const PlotSeries& c = b ? csB[k - nA] : cs[k];
      auto* ls = new QLineSeries;
      ls->setName(b ? tr("%1 (B)").arg(c.name) : c.name);
      const int col = c.color >= 0 ? c.color : static_cast<int>(b ? k - nA : k);
      // Traces solid and wide; reference lines (limits, bounds, d_T) thin, dashed, lighter;
      // run B's traces in the same colour as A's, dotted.
      QColor pc = kJointColors[col % kJointColorCount];
      if (c.reference) pc.setAlpha(150);
      QPen pen(pc, c.reference ? 1 : 2);
      if (c.reference) pen.setStyle(Qt::DashLine);
      if (b) pen.setStyle(Qt::DotLine), pen.setWidthF(2.4);
      ls->setPen(pen);
      chart()->addSeries(ls);
      ls->attachAxis(ax_);
      ls->attachAxis(ay_);
      series_.push_back(ls);
    }
    // Reference lines and B's traces stay out of the legend (the title says what the
    // dashes and dots are); a long legend (Baxter's 14 joints) goes below the plot, where
    // it wraps instead of being cut.
    int traces = 0;
    const auto markers = chart()->legend()->markers();
    for (QLegendMarker* m : markers) {
      m->setVisible(m->series() != cursor_ && m->series() != pin_line_);
      for (size_t k = 0; k < series_.size(); ++k)
        if (m->series() == series_[k]) {
          if ((k >= nA && !diff) || (k < nA && cs[k].reference)) m->setVisible(false);
          else ++traces;
        }
    }
    traces_ = traces;
    QString title = plotName(q_);
    const QString ref = quantityInfo(q_).reference;
    if (!ref.isEmpty()) title += QString(" (%1)").arg(ref);
    // Run B's label (the sweep's or comparison's values) can take two more lines than a low
    // chart has: the plot area of a 1280x800 window's joint plot shrank to 15 px. The brief
    // title names the dotted run only; the scene view's legend and the status bar name it whole.
    QString brief;
    if (diff) {
      title = tr("%1, B - A (%2)").arg(plotName(q_), runner_->labelB());
      brief = tr("%1, B - A").arg(plotName(q_));
    } else if (simB) {
      brief = title + tr("; dotted: run B");
      title += tr("; dotted: %1").arg(runner_->labelB());
    }
    setTitle(title, brief);
  }
  placeLegend();
  // The time axis spans the scene's duration from the first step (further only when the run
  // goes on past it): the curves grow across a fixed axis, and a plot shows the same axes
  // for a scene whether it was opened first, after another one, or reset.
  const double duration = sim->scene().duration;
  if (S.empty()) {
    for (QLineSeries* s : series_) s->clear();
    cursor_->clear();
    pin_line_->clear();
    ax_->setRange(0, std::max(duration, 1e-6));
    ay_->setRange(0, 1);
    viewport()->update();
    return;
  }
  const double t0 = S.front().t, t1 = std::max({S.back().t, duration, t0 + 1e-6});
  // Decimation: one min and one max per two pixel columns (keeps the peaks).
  const int cols = std::max(50, static_cast<int>(chart()->plotArea().width()) / 2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto points = [&](const std::vector<Sample>& R, const PlotSeries& c) {
    QList<QPointF> pts;
    const size_t N = R.size();
    if (N == 0) return pts;
    if (c.reference && q_ != PlotQuantity::JointVelocities) {
      const double v = c.value(R.front());
      pts << QPointF(t0, v) << QPointF(t1, v);
    } else if (N <= static_cast<size_t>(2 * cols)) {
      for (const Sample& x : R) pts << QPointF(x.t, c.value(x));
    } else {
      for (int k = 0; k < cols; ++k) {
        const size_t a = N * k / cols, b = N * (k + 1) / cols;
        size_t imin = a, imax = a;
        double vmin = c.value(R[a]), vmax = vmin;
        for (size_t i = a + 1; i < b; ++i) {
          const double v = c.value(R[i]);
          if (v < vmin) vmin = v, imin = i;
          if (v > vmax) vmax = v, imax = i;
        }
        if (imin <= imax) pts << QPointF(R[imin].t, vmin) << QPointF(R[imax].t, vmax);
        else pts << QPointF(R[imax].t, vmax) << QPointF(R[imin].t, vmin);
      }
    }
    for (const QPointF& p : pts)
      if (std::isfinite(p.y())) {
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
      }
    return pts;
  };
  std::vector<QList<QPointF>> all;
  all.reserve(series_.size());
  for (const PlotSeries& c : cs) all.push_back(points(S, c));
  for (const PlotSeries& c : csB) all.push_back(points(simB->samples(), c));
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) hi = lo + std::max(1e-9, std::abs(lo) * 0.1), lo -= (hi - lo);
  const double pad = 0.05 * (hi - lo);
  // Empty the series before the axes move: a range change re-maps (and re-strokes, for the
  // hit shape) every point of every attached series, so moving the axes first with the
  // old points in place costs a second full geometry pass (measured 9 ms vs 3 ms a chart).
  for (QLineSeries* ls : series_) ls->clear();
  cursor_->clear();
  pin_line_->clear();
  // As many value labels as the plot's height holds: a short plot (legend below, 14 joints)
  // had five labels crowded into "..." each.
  const double label_h = QFontMetricsF(ay_->labelsFont()).height();
  const int ticks = std::clamp(static_cast<int>(chart()->plotArea().height() / (2 * label_h)) + 1, 2, 5);
  if (ay_->tickCount() != ticks) ay_->setTickCount(ticks);
  ax_->setRange(t0, t1);
  ay_->setRange(lo - pad, hi + pad);
  for (size_t k = 0; k < series_.size() && k < all.size(); ++k) {
    series_[k]->replace(all[k]);
    series_[k]->setPointsVisible(all[k].size() < 3);  // one step is a point, not an empty chart
  }
  cursor_->replace(QList<QPointF>{{t_cursor, lo - pad}, {t_cursor, hi + pad}});
  if (std::isfinite(pin_t_)) pin_line_->replace(QList<QPointF>{{pin_t_, lo - pad}, {pin_t_, hi + pad}});
  if (readout_->isVisible()) showReadout(std::isfinite(hover_t_) ? hover_t_ : pin_t_);
  viewport()->update();
}

void PlotChart::setTitle(const QString& t, const QString& brief) {
  title_ = t;
  brief_ = brief;
  fitTitle();
}

void PlotChart::fitTitle() {
  // A title wider than the chart goes on more lines: its clauses ("; dotted: B: ...") each
  // on a line of its own, a clause still too wide broken between words. Qt Charts elides
  // one long line ("...; dotted: B: obstacle task off (tasks[2].enabled..." in compare
  // mode at 1280x800).
  const QFontMetricsF fm(chart()->titleFont());
  const QMargins m = chart()->margins();
  const double room = chart()->size().width() - m.left() - m.right() - 4;
  if (room <= 0 || fm.horizontalAdvance(title_) <= room) {
    if (chart()->title() != title_) chart()->setTitle(title_);
    return;
  }
  QStringList lines = wrapped(title_, fm, room);
  if (lines.size() > 2 && !brief_.isEmpty()) {
    if (fm.horizontalAdvance(brief_) <= room) {
      if (chart()->title() != brief_) chart()->setTitle(brief_);
      return;
    }
    lines = wrapped(brief_, fm, room);
  }
  for (QString& l : lines) l = l.toHtmlEscaped();
  const QString html = lines.join("<br>");
  if (chart()->title() != html) chart()->setTitle(html);
}

QStringList PlotChart::wrapped(const QString& title, const QFontMetricsF& fm, double room) {
  QStringList lines;
  const QStringList clauses = title.split("; ");
  for (int c = 0; c < clauses.size(); ++c) {
    QString line;
    const QString clause = clauses[c] + (c + 1 < clauses.size() ? ";" : "");
    for (const QString& word : clause.split(' ')) {
      const QString longer = line.isEmpty() ? word : line + ' ' + word;
      if (!line.isEmpty() && fm.horizontalAdvance(longer) > room) {
        lines << line;
        line = word;
      } else {
        line = longer;
      }
    }
    lines << line;
  }
  return lines;
}

void PlotChart::resizeEvent(QResizeEvent* e) {
  QChartView::resizeEvent(e);  // resizes the chart
  fitTitle();
}

void PlotChart::placeLegend() {
  // Beside the plot while every trace's marker fits the plot's height, else below it, where
  // the markers wrap into rows: six joints' markers beside a 1280x800 plot dropped B3.
  QLegend* lg = chart()->legend();
  const double row = QFontMetricsF(lg->font()).height() + 9;  // a marker's row, Qt Charts' padding included
  double room = chart()->plotArea().height();
  if (lg->alignment() == Qt::AlignBottom) room += lg->geometry().height();
  const Qt::Alignment a = traces_ * row > room ? Qt::AlignBottom : Qt::AlignRight;
  if (lg->alignment() != a) lg->setAlignment(a);
  // Below the plot the markers stand in one row, and Qt Charts drops every label when they
  // are wider than the chart (Baxter's 14 joints in presentation mode on a 1280 px screen):
  // the legend's font then shrinks until they fit, to no less than 60 % of its size.
  const QString fam = font().family();
  const int base = std::max(5, static_cast<int>(std::lround(7 * font_scale_)));
  int pt = base;
  if (a == Qt::AlignBottom) {
    const QMargins m = chart()->margins();
    const double width = chart()->size().width() - m.left() - m.right() - 8;
    for (const int least = std::max(5, static_cast<int>(0.6 * base)); pt > least; --pt) {
      const QFontMetricsF fm(QFont(fam, pt));
      double need = 0;  // each marker: its square, its label and Qt Charts' padding
      for (QLegendMarker* mk : lg->markers())
        if (mk->isVisible()) need += fm.horizontalAdvance(mk->label()) + 1.5 * fm.height() + 10;
      if (need <= width) break;
    }
  }
  if (lg->font().pointSize() != pt) lg->setFont(QFont(fam, pt));
}

QString PlotChart::readoutAt(double t) const {
  const Simulation* sim = runner_->sim();
  if (!sim || !std::isfinite(t)) return {};
  const auto& S = sim->samples();
  const int i = sampleNear(S, t);
  if (i < 0) return {};
  const Sample& x = S[i];
  const std::vector<PlotSeries> cs = quantityInfo(q_).series(doc_->scene());
  QStringList parts;
  for (const PlotSeries& c : cs)
    if (!c.reference || q_ == PlotQuantity::JointVelocities || q_ == PlotQuantity::MinDistance)
      parts << QString("%1 = %2").arg(c.name, QString::number(c.value(x), 'g', 5));
  // Compare mode: B's values at the same instant, and B - A where both have the series.
  if (const Simulation* b = runner_->simB()) {
    const int k = sampleNear(b->samples(), x.t);
    if (k >= 0) {
      const Sample& y = b->samples()[k];
      for (const PlotSeries& c : seriesB()) {
        QString part = QString(difference_ ? "%1 = %2" : "%1 (B) = %2").arg(c.name, QString::number(c.value(y), 'g', 5));
        for (const PlotSeries& a : cs)
          if (a.name == c.name && !a.reference)
            part += tr(" (B - A %1)").arg(QString::number(c.value(y) - a.value(x), 'g', 3));
        parts << part;
      }
    }
  }
  const QString head = std::isfinite(pin_t_) && std::abs(t - pin_t_) < 1e-12 ? tr("pinned t = %1 s") : tr("t = %1 s");
  return head.arg(x.t, 0, 'f', 3) + ": " + parts.join(", ");
}

QString PlotChart::shownState() const {
  QStringList out{chart()->title(), QString("t [%1, %2]").arg(ax_->min()).arg(ax_->max()),
                  QString("y [%1, %2]").arg(ay_->min()).arg(ay_->max())};
  for (const QLineSeries* ls : series_) out << QString("%1: %2 points").arg(ls->name()).arg(ls->count());
  return out.join("\n");
}

QString PlotChart::readout() const { return readout_->isVisible() ? readout_->text() : QString(); }

void PlotChart::showReadout(double t) {
  const QString text = readoutAt(t);
  if (text.isEmpty()) {
    readout_->hide();
    return;
  }
  readout_->setText(text);
  // In the corner of the plot area opposite the pointer (or the pin), on the far side of the
  // time shown: the hovered points all lie on that time's vertical, so the box never covers
  // the values it lists (across the plot's top it hid them).
  const QPoint off = viewport()->pos();
  auto toView = [&](const QPointF& c) { return QPointF(mapFromScene(chart()->mapToScene(c)) + off); };
  const QRectF plot = chart()->plotArea();
  const QRectF area(toView(plot.topLeft()), toView(plot.bottomRight()));
  // Keep clear of the sample's time and of the pointer (past the run's end they differ):
  // the box takes the widest stretch of the plot left free by both, at its outer edge.
  const Simulation* sim = runner_->sim();
  const int i = sim ? sampleNear(sim->samples(), t) : -1;
  const double ts = i >= 0 ? sim->samples()[i].t : t;
  auto xOf = [&](double tt) { return toView(chart()->mapToPosition(QPointF(tt, ay_->min()), cursor_)).x(); };
  const double x0 = std::min(xOf(ts), xOf(t)), x1 = std::max(xOf(ts), xOf(t));
  const double y = std::isfinite(hover_t_) ? hover_y_ + off.y() : area.top();
  const double gap = 10;
  struct Span { double a, b; int edge; };  // edge: -1 left, 0 centred, +1 right
  const Span spans[] = {{area.left() + 4, x0 - gap, -1}, {x0 + gap, x1 - gap, 0}, {x1 + gap, area.right() - 4, +1}};
  Span best = spans[0];
  for (const Span& sp : spans)
    if (sp.b - sp.a > best.b - best.a) best = sp;
  const QFontMetrics fm(readout_->font());
  const int natural = fm.horizontalAdvance(text) + 12;  // padding and border
  readout_->setFixedWidth(std::max(60, std::min(natural, static_cast<int>(best.b - best.a))));
  readout_->adjustSize();
  const int bx = static_cast<int>(best.edge < 0 ? best.a : best.edge > 0 ? best.b - readout_->width()
                                                                         : 0.5 * (best.a + best.b - readout_->width()));
  const bool below = y < area.center().y();
  const int by = below ? static_cast<int>(area.bottom()) - 2 - readout_->height() : static_cast<int>(area.top()) + 2;
  readout_->move(bx, std::max(0, by));
  readout_->show();
  readout_->raise();
}

double PlotChart::timeAt(const QPointF& pos) const {
  const QPointF scene = mapToScene(pos.toPoint());
  return chart()->mapToValue(chart()->mapFromScene(scene), cursor_).x();
}

void PlotChart::mouseMoveEvent(QMouseEvent* e) {
  if (chart()->plotArea().contains(e->position())) {
    hover_t_ = timeAt(e->position());
    hover_y_ = e->position().y();
    showReadout(hover_t_);
  } else {
    hover_t_ = std::numeric_limits<double>::quiet_NaN();
    showReadout(pin_t_);
  }
  QChartView::mouseMoveEvent(e);
}

void PlotChart::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton && chart()->plotArea().contains(e->position())) {
    const double t = timeAt(e->position());
    // A click near the pin (4 px) removes it; elsewhere it pins the time clicked.
    const double px = chart()->plotArea().width() / std::max(1e-9, ax_->max() - ax_->min());
    pin(std::isfinite(pin_t_) && std::abs(t - pin_t_) * px < 4 ? std::numeric_limits<double>::quiet_NaN() : t);
    e->accept();
    return;
  }
  QChartView::mousePressEvent(e);
}

void PlotChart::leaveEvent(QEvent* e) {
  hover_t_ = std::numeric_limits<double>::quiet_NaN();
  showReadout(pin_t_);
  QChartView::leaveEvent(e);
}

void PlotChart::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Escape && std::isfinite(pin_t_)) {
    pin(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  QChartView::keyPressEvent(e);
}

// The charts do not zoom or scroll: a wheel turn over a plot scrolls the dock around it.
void PlotChart::wheelEvent(QWheelEvent* e) { e->ignore(); }

void PlotChart::pin(double t) {
  const Simulation* sim = runner_->sim();
  pin_t_ = std::numeric_limits<double>::quiet_NaN();
  if (sim && std::isfinite(t)) {
    const int i = sampleNear(sim->samples(), t);
    if (i >= 0) pin_t_ = sim->samples()[i].t;
  }
  pin_line_->clear();
  if (std::isfinite(pin_t_)) pin_line_->replace(QList<QPointF>{{pin_t_, ay_->min()}, {pin_t_, ay_->max()}});
  showReadout(std::isfinite(hover_t_) ? hover_t_ : pin_t_);
  viewport()->update();
}

QString PlotChart::csv() const {
  const Simulation* sim = runner_->sim();
  const std::vector<PlotSeries> cs = quantityInfo(q_).series(doc_->scene());
  QString out = "t";
  for (const PlotSeries& c : cs) out += "," + QString(c.name).replace(',', ';');
  out += "\n";
  if (!sim) return out;
  for (const Sample& x : sim->samples()) {
    out += QString::number(x.t, 'g', 17);
    for (const PlotSeries& c : cs) out += "," + QString::number(c.value(x), 'g', 17);
    out += "\n";
  }
  return out;
}

}  // namespace dal
