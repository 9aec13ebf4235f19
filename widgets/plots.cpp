#include "widgets/plots.h"

#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QLegendMarker>
#include <cmath>
#include <limits>

namespace dal {

QString plotName(PlotQuantity q) {
  switch (q) {
    case PlotQuantity::RelativeError: return QObject::tr("Relative error |e_R| (4.10)");
    case PlotQuantity::PathError: return QObject::tr("Path error |p_d - p_e|");
    case PlotQuantity::JointPositions: return QObject::tr("Joint positions and limits");
    case PlotQuantity::JointVelocities: return QObject::tr("Joint velocities and bounds");
    case PlotQuantity::MinDistance: return QObject::tr("Min obstacle distance (5.4)");
    case PlotQuantity::Scale: return QObject::tr("SNS scale factor s (3.21)");
    case PlotQuantity::RelManip: return QObject::tr("Relative manipulability r_i (6.2)");
    case PlotQuantity::Manipulability: return QObject::tr("Manipulability (3.18)");
  }
  return {};
}

namespace {
const QColor kJointColors[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
                               QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(127, 127, 127),
                               QColor(188, 189, 34), QColor(23, 190, 207)};
QString jointLabel(const Scene& s, int i) {
  for (size_t a = 0, off = 0; a < s.arms.size(); off += s.arms[a].model.dof(), ++a)
    if (i < static_cast<int>(off) + s.arms[a].model.dof())
      return QString::fromStdString(s.arms[a].name) + QString::number(i - static_cast<int>(off) + 1);
  return QString::number(i + 1);
}
}  // namespace

PlotChart::PlotChart(SimRunner* runner, Document* doc, PlotQuantity q, QWidget* parent)
    : QChartView(parent), runner_(runner), doc_(doc), q_(q) {
  auto* c = new QChart;
  c->setMargins(QMargins(4, 4, 4, 4));
  c->legend()->setAlignment(Qt::AlignRight);
  c->legend()->setFont(QFont(font().family(), 7));
  ax_ = new QValueAxis;
  ay_ = new QValueAxis;
  ax_->setTitleText(tr("t [s]"));
  ax_->setLabelFormat("%.3g");
  ay_->setLabelFormat("%.3g");
  c->addAxis(ax_, Qt::AlignBottom);
  c->addAxis(ay_, Qt::AlignLeft);
  cursor_ = new QLineSeries;
  cursor_->setPen(QPen(QColor(200, 30, 60), 1.5));
  c->addSeries(cursor_);
  cursor_->attachAxis(ax_);
  cursor_->attachAxis(ay_);
  setChart(c);
  setRenderHint(QPainter::Antialiasing, false);
  // The chart repaints when refresh() or setQuantity() says so. With the default mode each
  // scene's item pass ends in QGraphicsView::dispatchPendingUpdateRequests, which repaints
  // at once: two charts would cost two extra window repaints and flushes on every refresh.
  setViewportUpdateMode(QGraphicsView::NoViewportUpdate);
  setMinimumHeight(160);
  setQuantity(q);
}

void PlotChart::setQuantity(PlotQuantity q) {
  q_ = q;
  chart()->setTitle(plotName(q));
  for (QLineSeries* s : series_) {
    chart()->removeSeries(s);
    delete s;
  }
  series_.clear();
  setToolTip(plotName(q));
  viewport()->update();
}

std::vector<PlotChart::Curve> PlotChart::curves() const {
  std::vector<Curve> out;
  const Scene& s = doc_->scene();
  const int n = s.dof();
  switch (q_) {
    case PlotQuantity::RelativeError:
      out.push_back({tr("position [m]"), [](const Sample& x) { return x.rel_pos_error; }});
      out.push_back({tr("orientation [rad]"), [](const Sample& x) { return x.rel_ori_error; }});
      break;
    case PlotQuantity::PathError:
      out.push_back({tr("path [m]"), [](const Sample& x) { return x.path_error; }});
      break;
    case PlotQuantity::JointPositions: {
      const TaskSpec* jl = s.findTask(TaskType::JointLimits);
      for (int i = 0; i < n; ++i) out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.q(i); }});
      // Limits of the joint-limit task's critical joints (q_L, Tables 5.1, 5.4, 5.6).
      if (jl)
        for (const CriticalJoint& c : jl->joints) {
          const QString l = QString::fromStdString(s.arms[c.arm].name) + QString::number(c.joint + 1);
          const double lo = c.limit_lower, hi = c.limit_upper;
          const int col = (c.arm ? s.arms[0].model.dof() : 0) + c.joint;
          out.push_back({l + tr(" q_L-"), [lo](const Sample&) { return lo; }, true, col});
          out.push_back({l + tr(" q_L+"), [hi](const Sample&) { return hi; }, true, col});
        }
      break;
    }
    case PlotQuantity::JointVelocities:
      for (int i = 0; i < n; ++i) out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.dq(i); }});
      for (int i = 0; i < n; ++i) {
        out.push_back({jointLabel(s, i) + tr(" bound"), [i](const Sample& x) { return x.upper(i); }, true, i});
        out.push_back({jointLabel(s, i) + tr(" -bound"), [i](const Sample& x) { return x.lower(i); }, true, i});
      }
      break;
    case PlotQuantity::MinDistance:
      out.push_back({tr("d [m]"), [](const Sample& x) {
                       return std::isfinite(x.min_distance) ? x.min_distance : std::numeric_limits<double>::quiet_NaN();
                     }});
      if (const TaskSpec* ob = s.findTask(TaskType::Obstacle)) {
        const double dT = ob->threshold;
        out.push_back({tr("d_T"), [dT](const Sample&) { return dT; }, true});
      }
      break;
    case PlotQuantity::Scale:
      out.push_back({tr("s"), [](const Sample& x) { return x.s; }});
      break;
    case PlotQuantity::RelManip:
      for (int i = 0; i < n; ++i)
        out.push_back({jointLabel(s, i), [i](const Sample& x) { return x.r.size() > i ? x.r(i) : 0.0; }});
      break;
    case PlotQuantity::Manipulability:
      out.push_back({QString::fromStdString(s.arms[0].name), [](const Sample& x) { return x.manipulability_A; }});
      if (s.dualArm())
        out.push_back({QString::fromStdString(s.arms[1].name), [](const Sample& x) { return x.manipulability_B; }});
      break;
  }
  return out;
}

int PlotChart::pointCount() const {
  int n = 0;
  for (const QLineSeries* s : series_) n += s->count();
  return n;
}

void PlotChart::refresh(double t_cursor) {
  const Simulation* sim = runner_->sim();
  if (!sim) return;
  const auto& S = sim->samples();
  const std::vector<Curve> cs = curves();
  // (Re)create the series when the set of curves changed.
  if (cs.size() != series_.size()) {
    setQuantity(q_);
    for (size_t k = 0; k < cs.size(); ++k) {
      auto* ls = new QLineSeries;
      ls->setName(cs[k].name);
      const int col = cs[k].color >= 0 ? cs[k].color : static_cast<int>(k);
      QPen pen(kJointColors[col % 10], cs[k].dashed ? 1 : 1.5);
      if (cs[k].dashed) pen.setStyle(Qt::DashLine);
      ls->setPen(pen);
      chart()->addSeries(ls);
      ls->attachAxis(ax_);
      ls->attachAxis(ay_);
      series_.push_back(ls);
    }
    // Bound and limit lines stay out of the legend.
    const auto markers = chart()->legend()->markers();
    for (QLegendMarker* m : markers) {
      m->setVisible(m->series() != cursor_);
      for (size_t k = 0; k < cs.size(); ++k)
        if (m->series() == series_[k] && cs[k].dashed) m->setVisible(false);
    }
  }
  if (S.empty()) {
    for (QLineSeries* s : series_) s->clear();
    cursor_->clear();
    viewport()->update();
    return;
  }
  const double t0 = S.front().t, t1 = std::max(S.back().t, t0 + 1e-6);
  // Decimation: one min and one max per two pixel columns (keeps the peaks).
  const int cols = std::max(50, static_cast<int>(chart()->plotArea().width()) / 2);
  const size_t N = S.size();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::vector<QList<QPointF>> all(cs.size());
  for (size_t k = 0; k < cs.size(); ++k) {
    QList<QPointF>& pts = all[k];
    if (cs[k].dashed && q_ != PlotQuantity::JointVelocities) {
      const double v = cs[k].value(S.front());
      pts << QPointF(t0, v) << QPointF(t1, v);
    } else if (N <= static_cast<size_t>(2 * cols)) {
      for (const Sample& x : S) pts << QPointF(x.t, cs[k].value(x));
    } else {
      for (int c = 0; c < cols; ++c) {
        const size_t a = N * c / cols, b = N * (c + 1) / cols;
        size_t imin = a, imax = a;
        double vmin = cs[k].value(S[a]), vmax = vmin;
        for (size_t i = a + 1; i < b; ++i) {
          const double v = cs[k].value(S[i]);
          if (v < vmin) vmin = v, imin = i;
          if (v > vmax) vmax = v, imax = i;
        }
        if (imin <= imax) pts << QPointF(S[imin].t, vmin) << QPointF(S[imax].t, vmax);
        else pts << QPointF(S[imax].t, vmax) << QPointF(S[imin].t, vmin);
      }
    }
    for (const QPointF& p : pts)
      if (std::isfinite(p.y())) {
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
      }
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) hi = lo + std::max(1e-9, std::abs(lo) * 0.1), lo -= (hi - lo);
  const double pad = 0.05 * (hi - lo);
  // Empty the series before the axes move: a range change re-maps (and re-strokes, for the
  // hit shape) every point of every attached series, so moving the axes first with the
  // old points in place costs a second full geometry pass (measured 9 ms vs 3 ms a chart).
  for (QLineSeries* ls : series_) ls->clear();
  cursor_->clear();
  ax_->setRange(t0, t1);
  ay_->setRange(lo - pad, hi + pad);
  for (size_t k = 0; k < cs.size(); ++k) series_[k]->replace(all[k]);
  cursor_->replace(QList<QPointF>{{t_cursor, lo - pad}, {t_cursor, hi + pad}});
  viewport()->update();
}

QString PlotChart::csv() const {
  const Simulation* sim = runner_->sim();
  const std::vector<Curve> cs = curves();
  QString out = "t";
  for (const Curve& c : cs) out += "," + QString(c.name).replace(',', ';');
  out += "\n";
  if (!sim) return out;
  for (const Sample& x : sim->samples()) {
    out += QString::number(x.t, 'g', 17);
    for (const Curve& c : cs) out += "," + QString::number(c.value(x), 'g', 17);
    out += "\n";
  }
  return out;
}

PlotsPanel::PlotsPanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* lay = new QVBoxLayout(this);
  const PlotQuantity init[2] = {PlotQuantity::RelativeError, PlotQuantity::JointPositions};
  auto* row = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    pick_[i] = new QComboBox(this);
    for (int k = 0; k <= static_cast<int>(PlotQuantity::Manipulability); ++k)
      pick_[i]->addItem(plotName(static_cast<PlotQuantity>(k)));
    pick_[i]->setCurrentIndex(static_cast<int>(init[i]));
    pick_[i]->setToolTip(tr("Quantity shown in this chart (every value is a recorded Sample)"));
    row->addWidget(pick_[i]);
  }
  lay->addLayout(row);
  auto* charts = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    charts_[i] = new PlotChart(runner_, doc_, init[i], this);
    charts->addWidget(charts_[i]);
    connect(pick_[i], &QComboBox::currentIndexChanged, this, [this, i](int k) {
      charts_[i]->setQuantity(static_cast<PlotQuantity>(k));
      dirty_ = true;
      refresh();
    });
  }
  lay->addLayout(charts, 1);
  auto* trow = new QHBoxLayout;
  timeline_ = new QSlider(Qt::Horizontal, this);
  timeline_->setRange(0, 0);
  timeline_->setToolTip(tr("Timeline: drag back to show the recorded state at that time; to the end to go live"));
  time_label_ = new QLabel(tr("live"), this);
  fitTimeLabel();
  trow->addWidget(timeline_, 1);
  trow->addWidget(time_label_);
  lay->addLayout(trow);
  connect(timeline_, &QSlider::valueChanged, this, [this](int v) {
    if (timeline_->signalsBlocked()) return;
    const Simulation* sim = runner_->sim();
    if (!sim) return;
    const int n = static_cast<int>(sim->samples().size());
    runner_->setScrubIndex(v >= n ? -1 : v);
    dirty_ = true;
    refresh();
  });
  connect(runner_, &SimRunner::stepped, this, [this] { dirty_ = true; });
  // 10 Hz, on the runner's plot tick (between two panel ticks).
  connect(runner_, &SimRunner::plotsDue, this, [this] {
    if (dirty_ && isVisible()) refresh();
  });
  connect(runner_, &SimRunner::sceneRebuilt, this, [this] {
    for (auto* c : charts_) c->setQuantity(c->quantity());
    dirty_ = true;
  });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w & (Document::Tasks | Document::Everything))
      for (auto* c : charts_) c->setQuantity(c->quantity());
    dirty_ = true;
  });
}

void PlotsPanel::fitTimeLabel() {
  // A fixed size keeps the 10 Hz text change from re-laying out the dock and the main
  // window (Qt then repaints the dock separators and most of the window).
  const QFontMetrics fm(time_label_->font());
  const QString widest = tr("t = %1 s (recorded)").arg(88888.888, 0, 'f', 3);
  time_label_->setFixedSize(std::max(110, fm.horizontalAdvance(widest) + 8), time_label_->sizeHint().height());
}

void PlotsPanel::changeEvent(QEvent* e) {
  QWidget::changeEvent(e);
  if (e->type() == QEvent::FontChange) fitTimeLabel();
}

void PlotsPanel::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (dirty_) refresh();
}

void PlotsPanel::refresh() {
  QElapsedTimer clock;
  clock.start();
  dirty_ = false;
  const Simulation* sim = runner_->sim();
  if (!sim) return;
  const auto& S = sim->samples();
  const int n = static_cast<int>(S.size());
  const int scrub = runner_->scrubIndex();
  const double t = scrub >= 0 && scrub < n ? S[scrub].t : sim->t();
  timeline_->blockSignals(true);
  timeline_->setRange(0, n);  // n = live
  timeline_->setValue(scrub >= 0 ? scrub : n);
  timeline_->blockSignals(false);
  time_label_->setText(scrub >= 0 ? tr("t = %1 s (recorded)").arg(t, 0, 'f', 3) : tr("t = %1 s live").arg(t, 0, 'f', 3));
  for (auto* c : charts_) c->refresh(t);
  refresh_ms_ = clock.nsecsElapsed() * 1e-6;
}

}  // namespace dal
