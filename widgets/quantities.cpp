#include "widgets/quantities.h"

#include <QObject>
#include <cmath>
#include <limits>
#include <memory>


namespace dal {

namespace {
QString qs(const std::string& s) { return QString::fromStdString(s); }

std::vector<QuantityInfo> build() {
  std::vector<QuantityInfo> out;
  for (int k = 0; k < kPlotQuantities; ++k) {
    const Quantity& q = quantity(static_cast<QuantityId>(k));
    out.push_back({q.id, qs(q.label), qs(q.unit), qs(q.equation), qs(q.reference), q.applies,
                   [&q](const Scene& s) {
                     std::vector<PlotSeries> v;
                     for (QuantitySeries& c : q.series(s)) v.push_back({qs(c.name), std::move(c.value), c.reference, c.color});
                     return v;
                   }});
  }
  return out;
}
}  // namespace

const QuantityInfo& quantityInfo(PlotQuantity q) {
  static const std::vector<QuantityInfo> table = build();
  return table.at(static_cast<size_t>(q));
}

QString plotName(PlotQuantity q) { return quantityInfo(q).title; }

QString absoluteShareText(const Sample& x) {
  const AbsoluteTaskShare& a = x.absolute;  // recorded with the sample, the path at its time
  if (!a.valid) return {};
  return QObject::tr("absolute task (5.2): J_A dq gives %1 % of xdot_A + K e_A (%2 of %3 m/s)")
      .arg(100 * a.share, 0, 'f', 1).arg(a.delivered, 0, 'f', 3).arg(a.asked, 0, 'f', 3);
}

}  // namespace dal
