#include "widgets/plots.h"

// The Plots dock: two charts, each with its quantity picker, the compare-mode B - A switch
// and the time read-out; one chart is plots.cpp.
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <array>

namespace dal {

PlotsPanel::PlotsPanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  auto* lay = new QVBoxLayout(this);
  const std::array<PlotQuantity, 2> init = defaultPlots(doc_->scene());
  auto* row = new QHBoxLayout;
  for (int i = 0; i < 2; ++i) {
    pick_[i] = new QComboBox(this);
    for (int k = 0; k < kPlotQuantities; ++k) {
      pick_[i]->addItem(plotName(static_cast<PlotQuantity>(k)));
      pick_[i]->setItemData(k, quantityInfo(static_cast<PlotQuantity>(k)).equation, Qt::ToolTipRole);
    }
    pick_[i]->setCurrentIndex(static_cast<int>(init[i]));
    pick_[i]->setToolTip(tr("Quantity shown in this chart (every value is a recorded Sample)"));
    row->addWidget(pick_[i]);
  }
  difference_ = new QCheckBox(tr("B - A"), this);
  difference_->setToolTip(tr("Compare mode: plot run B minus run A instead of both runs"));
  difference_->setEnabled(false);
  connect(difference_, &QCheckBox::toggled, this, [this](bool on) {
    for (auto* c : charts_) c->setDifference(on);
    dirty_ = true;
    refresh();
  });
  connect(runner_, &SimRunner::comparisonChanged, difference_, [this] {
    difference_->setEnabled(runner_->simB() != nullptr);
    if (!runner_->simB()) difference_->setChecked(false);
  });
  row->addWidget(difference_);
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
    runner_->setScrubIndex(v >= n ? -1 : v);  // scrubChanged refreshes
    if (dirty_) refresh();
  });
  // A scrub from elsewhere (a lesson's time link) moves the timeline and the cursor too.
  connect(runner_, &SimRunner::scrubChanged, this, [this] {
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
  connect(runner_, &SimRunner::comparisonChanged, this, [this] {
    for (auto* c : charts_) c->setQuantity(c->quantity());
    dirty_ = true;
    refresh();
  });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) {
      // A new scene starts from its own plots (no obstacle distance in a scene without
      // obstacles, no grasp error for one arm), not the previous scene's picks and pins.
      const std::array<PlotQuantity, 2> q = defaultPlots(doc_->scene());
      for (int i = 0; i < 2; ++i) setQuantity(i, q[i]);
    } else if (w & Document::Tasks) {
      for (auto* c : charts_) c->setQuantity(c->quantity());
    }
    dirty_ = true;
  });
}

void PlotsPanel::setQuantity(int i, PlotQuantity q) {
  if (pick_[i]->currentIndex() != static_cast<int>(q)) {
    pick_[i]->setCurrentIndex(static_cast<int>(q));  // the combo's signal sets the chart
  } else {
    charts_[i]->setQuantity(q);
    dirty_ = true;
  }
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
