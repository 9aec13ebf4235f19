// The sweep dialog's results: the figure and its read-out, a point as compare B, the table (rows
// added as runs finish) and the CSV and figure exports; the dialog and the runs are in sweep_dialog.cpp.
#include <QCursor>
#include <QDir>
#include <QFileInfo>
#include <QTableWidget>
#include <QToolTip>
#include <QtCharts/QChartView>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/io/atomic_file.h"
#include "core/sim/quantity.h"
#include "widgets/figures/figures.h"
#include "widgets/figures/plot_engine.h"
#include "widgets/sweep_dialog.h"

namespace dal {

using fig::qs;

namespace {
const Qt::PenStyle kGroupStyle[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine};
}  // namespace

std::vector<std::string> SweepDialog::plottedMetrics() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < results_.size(); ++i)
    if (done_[i])
      for (const std::string& k : selectMetrics(selection(), results_[i].metrics))
        if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  std::sort(out.begin(), out.end());
  return out;
}

void SweepDialog::rebuildFigure() {
  QChart* c = view_->chart();
  c->removeAllSeries();
  for (QAbstractAxis* a : c->axes()) {
    c->removeAxis(a);
    delete a;
  }
  if (axes_.empty()) return;
  const SweepFigure f = sweepFigure(scene_name_, selection(), axes_, combos_, results_, done_, plottedMetrics());
  c->setTitle(qs(f.title));
  auto* ax = new QValueAxis;
  auto* ay = new QValueAxis;
  ax->setTitleText(qs(f.xlabel) + (f.x_categories.empty() ? "" : tr(" (value number)")));
  ay->setTitleText(f.panels.size() == 1 ? qs(f.panels[0].title) : qs(selection()));
  c->addAxis(ax, Qt::AlignBottom);
  c->addAxis(ay, Qt::AlignLeft);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (size_t m = 0; m < f.panels.size(); ++m)
    for (size_t g = 0; g < f.panels[m].series.size(); ++g) {
      const SweepSeries& s = f.panels[m].series[g];
      auto* line = new QLineSeries;
      auto* dots = new QScatterSeries;
      QString name = qs(f.panels[m].metric);
      if (!s.label.empty()) name += ", " + qs(s.label);
      line->setName(name);
      QPen pen(paletteColor(m), 2, kGroupStyle[g % 4]);
      line->setPen(pen);
      dots->setColor(paletteColor(m));
      dots->setBorderColor(paletteColor(m));
      dots->setMarkerSize(8);
      for (size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.y[k])) continue;
        line->append(s.x[k], s.y[k]);
        dots->append(s.x[k], s.y[k]);
        x0 = std::min(x0, s.x[k]);
        x1 = std::max(x1, s.x[k]);
        y0 = std::min(y0, s.y[k]);
        y1 = std::max(y1, s.y[k]);
      }
      for (QXYSeries* xy : {static_cast<QXYSeries*>(line), static_cast<QXYSeries*>(dots)}) {
        c->addSeries(xy);
        xy->attachAxis(ax);
        xy->attachAxis(ay);
      }
      // The dots carry no legend entry of their own: the line names them.
      c->legend()->markers(dots).front()->setVisible(false);
      const std::vector<size_t> runs = s.run;
      const std::vector<double> xs = s.x, ys = s.y;
      connect(dots, &QScatterSeries::clicked, this, [this, runs, xs, ys](const QPointF& p) {
        size_t best = 0;
        double bd = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < runs.size(); ++k) {
          const double d = std::hypot(xs[k] - p.x(), ys[k] - p.y());
          if (d < bd) bd = d, best = k;
        }
        if (!runs.empty()) emit openRun(runAsComparison(runs[best]));
      });
      connect(dots, &QScatterSeries::hovered, this, [this](const QPointF&, bool on) {
        if (on) QToolTip::showText(QCursor::pos(), readoutAt(view_->mapFromGlobal(QCursor::pos())), view_);
        else QToolTip::hideText();
      });
    }
  if (std::isfinite(x0)) {
    const double px = x1 > x0 ? 0.04 * (x1 - x0) : 0.5, py = y1 > y0 ? 0.06 * (y1 - y0) : std::max(1e-9, std::abs(y0) * 0.1);
    ax->setRange(x0 - px, x1 + px);
    ay->setRange(y0 - py, y1 + py);
    ax->applyNiceNumbers();  // ticks at round values
    ay->applyNiceNumbers();
  }
}

int SweepDialog::pointCount() const {
  int n = 0;
  for (QAbstractSeries* s : view_->chart()->series())
    if (auto* d = qobject_cast<QScatterSeries*>(s)) n += d->count();
  return n;
}

QString SweepDialog::readoutAt(const QPoint& pos) const {
  QChart* c = view_->chart();
  QString best;
  double bd = std::numeric_limits<double>::infinity();
  for (QAbstractSeries* s : c->series()) {
    auto* d = qobject_cast<QScatterSeries*>(s);
    if (!d) continue;
    for (int k = 0; k < d->count(); ++k) {
      const QPointF at = c->mapToPosition(d->at(k), d);
      const double dist = std::hypot(at.x() - pos.x(), at.y() - pos.y());
      if (dist >= bd) continue;
      bd = dist;
      // The run is found by its plotted value: the line series before the dots names it.
      const auto all = c->series();
      const int li = static_cast<int>(all.indexOf(s)) - 1;
      const QString name = li >= 0 ? all[li]->name() : QString();
      best = QStringLiteral("%1\n%2 = %3\n%4").arg(name, qs(axes_[0].path), QString::number(d->at(k).x(), 'g', 6),
                                                 QString::number(d->at(k).y(), 'g', 8));
    }
  }
  return best;
}

Comparison SweepDialog::runAsComparison(size_t i) const {
  Comparison c;
  if (i >= combos_.size()) return c;
  c.label = "sweep run " + std::to_string(i + 1);  // the legends add its values (SimRunner::labelB)
  for (size_t k = 0; k < axes_.size(); ++k) c.set.push_back({axes_[k].path, axes_[k].values[combos_[i][k]]});
  return c;
}

void SweepDialog::rebuildTable() {
  const std::vector<std::string> cols = sweepColumns(results_, plottedMetrics());
  QStringList head{tr("run")};
  for (const SweepAxis& a : axes_) head << qs(a.path);
  head << tr("passed");
  for (const std::string& c : cols) head << qs(c);
  // Runs only ever finish, so while the columns stay the same a refresh adds the rows of the
  // runs finished since the last one. Setting the header again or every cell made the
  // columns measure themselves over all rows each time: a third of the window's thread
  // while a sweep ran.
  if (head != table_head_) {
    table_head_ = head;
    table_runs_.clear();
    table_->clear();
    table_->setRowCount(0);
    table_->setColumnCount(head.size());
    table_->setHorizontalHeaderLabels(head);
    for (int k = 2 + static_cast<int>(axes_.size()); k < head.size(); ++k) {
      const std::string& c = cols[k - 2 - axes_.size()];
      table_->horizontalHeaderItem(k)->setToolTip(qs(metricInfo(c).describe(c)));
    }
  }
  for (size_t i = 0; i < results_.size(); ++i) {
    if (!done_[i]) continue;
    const auto at = std::lower_bound(table_runs_.begin(), table_runs_.end(), i);
    if (at != table_runs_.end() && *at == i) continue;
    const int row = static_cast<int>(at - table_runs_.begin());
    table_runs_.insert(at, i);
    table_->insertRow(row);
    int col = 0;
    table_->setItem(row, col++, new QTableWidgetItem(QString::number(i + 1)));
    for (size_t k = 0; k < axes_.size(); ++k) table_->setItem(row, col++, new QTableWidgetItem(qs(axes_[k].values[combos_[i][k]])));
    const RunResult& r = results_[i];
    table_->setItem(row, col++, new QTableWidgetItem(!r.error.empty() ? tr("error: %1").arg(qs(r.error))
                                                                   : r.passed ? tr("yes") : tr("no")));
    for (const std::string& c : cols) {
      const auto it = r.metrics.find(c);
      table_->setItem(row, col++, new QTableWidgetItem(it == r.metrics.end() || !std::isfinite(it->second)
                                                           ? QString()
                                                           : QString::number(it->second, 'g', 8)));
    }
  }
}

QString SweepDialog::csv() const {
  // Only finished runs are rows; their numbers stay those of the whole sweep.
  std::vector<SweepChoice> combos;
  std::vector<RunResult> runs;
  std::vector<size_t> index;
  for (size_t i = 0; i < results_.size(); ++i)
    if (done_[i]) {
      combos.push_back(combos_[i]);
      runs.push_back(results_[i]);
      index.push_back(i);
    }
  return qs(sweepCsv(axes_, combos, runs, sweepColumns(runs, plottedMetrics()), &index));
}

bool SweepDialog::exportTable(const QString& path, QString* error) {
  try {
    writeFileAtomic(path.toStdString(), csv().toStdString());
    setStatus(tr("Table written to %1").arg(path));
    return true;
  } catch (const std::exception& e) {
    setStatus(qs(e.what()), true);
    if (error) *error = qs(e.what());
    return false;
  }
}

bool SweepDialog::exportFigure(const QString& path, QString* error) {
  const QFileInfo fi(path);
  const QString ext = fi.suffix().toLower();
  auto fail = [&](const QString& why) {
    setStatus(why, true);
    if (error) *error = why;
    return false;
  };
  if (ext != "png" && ext != "svg") return fail(tr("%1: the figure is written as .png or .svg").arg(path));
  const std::vector<std::string> metrics = plottedMetrics();
  if (metrics.empty()) return fail(tr("%1: no finished run to draw").arg(path));
  try {
    const SweepFigure f = sweepFigure(scene_name_, selection(), axes_, combos_, results_, done_, metrics);
    const QString stem = fi.dir().filePath(fi.completeBaseName());
    renderSweepFigure(f, stem.toStdString(), ext == "png" ? kPngFigure : kSvgFigure);
    setStatus(tr("Figure written to %1").arg(path));
    return true;
  } catch (const std::exception& e) {
    return fail(qs(e.what()));
  }
}

}  // namespace dal
