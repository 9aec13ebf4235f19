#pragma once
// Plots of the recorded samples on a shared timeline (Qt Charts). Two chart slots show any
// of the quantities; series are decimated to a min/max pair per two pixel columns (about a
// point per column) and refreshed at 10 Hz (SimRunner::plotsDue), not every frame (Qt Charts
// costs, design notes). The timeline slider scrubs: the scene view then draws the recorded
// state at that time.
#include <QComboBox>
#include <QLabel>
#include <QSlider>
#include <QTimer>
#include <QWidget>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include "widgets/document.h"
#include "widgets/sim_runner.h"

namespace dal {

enum class PlotQuantity {
  RelativeError, PathError, JointPositions, JointVelocities, MinDistance, Scale, RelManip, Manipulability
};
QString plotName(PlotQuantity q);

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

 private:
  struct Curve {
    QString name;
    std::function<double(const Sample&)> value;
    bool dashed = false;
    int color = -1;  ///< palette index (-1: the curve's own index)
  };
  std::vector<Curve> curves() const;
  SimRunner* runner_;
  Document* doc_;
  PlotQuantity q_;
  QValueAxis *ax_, *ay_;
  QLineSeries* cursor_;
  std::vector<QLineSeries*> series_;
};

class PlotsPanel : public QWidget {
  Q_OBJECT
 public:
  PlotsPanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  PlotChart* chart(int i) { return charts_[i]; }
  QSlider* timeline() { return timeline_; }
  /// Refreshes both charts now.
  void refresh();
  /// Milliseconds the last refresh took.
  double lastRefreshMs() const { return refresh_ms_; }

 private:
  Document* doc_;
  SimRunner* runner_;
  PlotChart* charts_[2];
  QComboBox* pick_[2];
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
