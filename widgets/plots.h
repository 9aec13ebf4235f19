#pragma once
// Plots of the recorded samples on a shared timeline (Qt Charts). Two chart slots show any
// quantity of the catalogue (widgets/quantities.h); the whole run is kept, series are decimated to a min/max pair per two pixel columns (about a
// point per column) and refreshed at 10 Hz (SimRunner::plotsDue), not every frame (Qt Charts
// costs, design notes). The timeline slider scrubs: the scene view then draws the recorded
// state at that time. Hovering a chart reads the exact sample under the pointer (time and
// each series' value); a click pins that time (a second click on the pin, or Esc, unpins).
#include <QCheckBox>
#include <QComboBox>
#include <limits>
#include <QLabel>
#include <QSlider>
#include <QTimer>
#include <QWidget>
#include <QFontMetricsF>
#include <QtCharts/QChartView>
#include <array>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include "widgets/document.h"
#include "widgets/quantities.h"
#include "widgets/sim_runner.h"

namespace dal {

/// One chart slot.
class PlotChart : public QChartView {
  Q_OBJECT
 public:
  PlotChart(SimRunner* runner, Document* doc, PlotQuantity q, QWidget* parent = nullptr);
  void setQuantity(PlotQuantity q);
  PlotQuantity quantity() const { return q_; }
  /// Rebuilds the series from the samples (decimated to the chart's width).
  void refresh(double t_cursor);
  /// The plotted data as CSV: t followed by one column per series (undecimated).
  QString csv() const;
  int pointCount() const;
  /// What the chart shows, as text: title, both axis ranges, and each series' name and
  /// point count (tests compare it with a fresh window's).
  QString shownState() const;
  /// The read-out shown over the chart: the hovered (or pinned) sample's time and each
  /// series' exact value; empty when the pointer is away and nothing is pinned.
  QString readout() const;
  /// Title, axis, legend and read-out text at `s` times their normal size (projectors).
  void setFontScale(double s);
  /// Pins the sample nearest to t (NaN unpins).
  void pin(double t);
  double pinnedTime() const { return pin_t_; }
  /// Compare mode: draw run B minus run A (per trace, same instant) instead of both runs.
  void setDifference(bool on);
  /// The read-out for the sample nearest to t (what hovering at t shows).
  QString readoutAt(double t) const;

 protected:
  void mouseMoveEvent(QMouseEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  void showReadout(double t);
  std::vector<PlotSeries> seriesB() const;
  double timeAt(const QPointF& pos) const;
  SimRunner* runner_;
  Document* doc_;
  PlotQuantity q_;
  QValueAxis *ax_, *ay_;
  QLineSeries *cursor_, *pin_line_;
  std::vector<QLineSeries*> series_;
  bool compared_ = false;  ///< the series include run B's (compare mode)
  bool difference_ = false;  ///< B - A instead of both runs
  QLabel* readout_ = nullptr;
  double pin_t_ = std::numeric_limits<double>::quiet_NaN();
  double hover_t_ = std::numeric_limits<double>::quiet_NaN();
  double hover_y_ = 0;  ///< the pointer's height over the plot (viewport px): the read-out goes opposite
  int traces_ = 0;      ///< series with a legend marker
  /// Legend beside the plot or below it, by whether the markers fit (see plots.cpp).
  void placeLegend();
  /// Sets the title `t`, on more lines when one is wider than the chart, or `brief` when `t`
  /// would need more than two (see plots.cpp).
  void setTitle(const QString& t, const QString& brief = {});
  void fitTitle();
  /// `title`'s lines at most `room` px wide: its clauses ("; ") each on a line of its own, a
  /// clause still too wide broken between words.
  static QStringList wrapped(const QString& title, const QFontMetricsF& fm, double room);
  QString title_;  ///< the whole title, one line
  QString brief_;  ///< the title short enough for a low chart ("" = none)
  double font_scale_ = 1;
};

class PlotsPanel : public QWidget {
  Q_OBJECT
 public:
  PlotsPanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  PlotChart* chart(int i) { return charts_[i]; }
  QComboBox* picker(int i) { return pick_[i]; }
  QCheckBox* difference() { return difference_; }
  void setFontScale(double s) {
    for (auto* c : charts_) c->setFontScale(s);
  }
  /// Shows quantity q in chart i (as picking it in the combo box does).
  void setQuantity(int i, PlotQuantity q);
  QSlider* timeline() { return timeline_; }
  /// "t = 1.234 s live" or "t = 1.234 s (recorded)".
  QLabel* timeLabel() { return time_label_; }
  /// Refreshes both charts now.
  void refresh();
  /// Milliseconds the last refresh took.
  double lastRefreshMs() const { return refresh_ms_; }

 private:
  Document* doc_;
  SimRunner* runner_;
  PlotChart* charts_[2];
  QComboBox* pick_[2];
  QCheckBox* difference_ = nullptr;
  QSlider* timeline_;
  QLabel* time_label_;
  bool dirty_ = true;
  double refresh_ms_ = 0;

 protected:
  void showEvent(QShowEvent* e) override;
  void changeEvent(QEvent* e) override;

 private:
  void fitTimeLabel();
};

}  // namespace dal
