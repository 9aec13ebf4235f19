#include "widgets/readout.h"

#include <cmath>

namespace dal {

const Sample* scrubbedSample(const SimRunner& runner) {
  const Simulation* sim = runner.sim();
  const int i = runner.scrubIndex();
  if (!sim || i < 0 || i >= static_cast<int>(sim->samples().size())) return nullptr;
  return &sim->samples()[i];
}

QString raisedByText(RaisedBy by) {
  return QString("%1 %2").arg(QString::fromLatin1(raisedByName(by)), QString::fromLatin1(raisedByEquation(by)));
}

QString runStateText(const SimRunner& runner) {
  if (scrubbedSample(runner)) return QObject::tr("recorded (scrubbing)");
  if (runner.playing()) return QObject::tr("running");
  if (runner.finished() && runner.sim())
    return QObject::tr("finished at T = %1 s (Play starts again)").arg(runner.sim()->scene().duration, 0, 'g', 4);
  return QObject::tr("paused");
}

QStringList readoutLines(const Scene& s, const SimRunner& runner) {
  QStringList lines;
  const Simulation* sim = runner.sim();
  if (!sim) return lines;
  const Sample* x = scrubbedSample(runner);
  const StepReport* r = (!x && sim->steps() > 0) ? &sim->report() : nullptr;
  const double t = x ? x->t : sim->t();
  QString head = QObject::tr("t = %1 s").arg(t, 0, 'f', 3);
  // The path's own time under the scaled time law, when it shows a different value.
  const double tau = x ? x->tau : sim->tau();
  if (QString::number(tau, 'f', 3) != QString::number(t, 'f', 3))
    head += QObject::tr(" (path tau = %1 s)").arg(tau, 0, 'f', 3);
  head += QObject::tr("   %1").arg(runStateText(runner));
  if (!x) head += QObject::tr("   x%1").arg(runner.speed());
  if (x) head += QObject::tr("   (live t = %1 s)").arg(sim->t(), 0, 'f', 3);
  lines << head;
  if (!x && !r) return lines;
  const double e_p = x ? x->rel_pos_error : r->rel_pos_error, e_o = x ? x->rel_ori_error : r->rel_ori_error;
  const double path = x ? x->path_error : r->path_error, sc = x ? x->s : r->s;
  lines << QObject::tr("grasp error |e_R| = %1 mm, %2 rad   path error = %3 mm   s = %4")
               .arg(1000 * e_p, 0, 'g', 3).arg(e_o, 0, 'g', 3).arg(1000 * path, 0, 'g', 3).arg(sc, 0, 'f', 3);
  // Joints in their threshold zones (w_i > 0, 5.11) and those the supervisor raised (5.16).
  QStringList zone;
  int off = 0;
  for (const ArmSpec& a : s.arms) {
    for (int j = 0; j < a.model.dof(); ++j) {
      const int k = off + j;
      const VecN& w = x ? x->w : r->w;
      const bool raised = x ? x->raised[k] : r->raised[k];
      const bool in = (k < w.size() && w(k) > 0) || (r && r->critical[k]);
      // Which arm, and which rule put the joint at the path's priority (5.14 or 5.17).
      if (in || raised)
        zone << QString("%1 %2%3").arg(QString::fromStdString(a.name), QString::fromStdString(a.model.joints[j].name),
                                       raised ? QObject::tr(" raised by %1").arg(raisedByText(x ? x->raised_by[k] : r->raised_by[k]))
                                              : QString());
    }
    off += a.model.dof();
  }
  if (!zone.isEmpty()) lines << QObject::tr("in the threshold zone: %1").arg(zone.join(", "));
  if (!s.obstacles.empty()) {
    // After an obstacle edit the world has the new poses, the report the old ones.
    const bool fresh_report = r && r->closest.valid && !sim->worldEditedSinceStep();
    const ObstacleDistance& cd = fresh_report ? r->closest : sim->world().closest();
    const double d = x ? x->min_distance : (cd.valid ? cd.distance : INFINITY);
    QString l = std::isfinite(d) ? QObject::tr("closest obstacle d = %1 mm").arg(1000 * d, 0, 'f', 1)
                                 : QObject::tr("no obstacle near");
    if (const TaskSpec* ob = s.findTask(TaskType::Obstacle))
      l += QObject::tr(" (d_T = %1 mm)").arg(1000 * ob->threshold, 0, 'f', 1);
    const int contacts = x ? x->contacts : sim->world().contactCount();
    if (contacts > 0) l += QObject::tr("   contacts: %1").arg(contacts);
    lines << l;
  }
  if (const std::string d = describeDegraded(x ? x->degraded : r->degraded); !d.empty())
    lines << QObject::tr("degraded: %1").arg(QString::fromStdString(d));
  if (const QString b = readoutLineB(s, runner, path); !b.isEmpty()) lines << b;
  return lines;
}

QString readoutLineB(const Scene& s, const SimRunner& runner, double path_a) {
  const Simulation* b = runner.simB();
  if (!b) return {};
  // The sample of B at the time under the cursor, or B's live report.
  const Sample* x = scrubbedSample(runner) ? runner.sampleB(runner.scrubIndex()) : nullptr;
  const StepReport* r = (!x && b->steps() > 0) ? &b->report() : nullptr;
  if (!x && !r) return QObject::tr("B: not started");
  const double e_p = x ? x->rel_pos_error : r->rel_pos_error, path = x ? x->path_error : r->path_error;
  const double sc = x ? x->s : r->s;
  QString l = QObject::tr("B: |e_R| = %1 mm   path error = %2 mm (B - A %3 mm)   s = %4")
                  .arg(1000 * e_p, 0, 'g', 3).arg(1000 * path, 0, 'g', 3)
                  .arg(1000 * (path - path_a), 0, 'g', 3).arg(sc, 0, 'f', 3);
  if (!s.obstacles.empty() || !b->scene().obstacles.empty()) {
    const ObstacleDistance& cd = r && r->closest.valid ? r->closest : b->world().closest();
    const double d = x ? x->min_distance : (cd.valid ? cd.distance : INFINITY);
    if (std::isfinite(d)) l += QObject::tr("   d = %1 mm").arg(1000 * d, 0, 'f', 1);
  }
  if (const std::string d = describeDegraded(x ? x->degraded : r->degraded); !d.empty())
    l += QObject::tr("   degraded: %1").arg(QString::fromStdString(d));
  return l;
}

}  // namespace dal
