#include "core/export/trajectory_export.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/io/atomic_file.h"
#include "core/io/trajectory_text.h"

namespace dal {

using namespace trajectory_text;

// ------------------------------------------------------------------ resampling

Trajectory resample(const Trajectory& tr, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw Error("resample: rate " + num(rate_hz) + " Hz must be a positive number");
  checkTrajectory(tr, "resample");
  Trajectory out = tr;
  out.points.clear();
  out.rate_hz = rate_hz;
  const double t0 = tr.points.front().t, T = tr.points.back().t - t0;
  const long long N = static_cast<long long>(std::floor(T * rate_hz + 1e-9));
  if (N > 100000000) throw Error("resample: " + std::to_string(N) + " samples is too many");
  std::vector<double> times;
  for (long long k = 0; k <= N; ++k) times.push_back(k / rate_hz);
  if (T - times.back() > 1e-9) times.push_back(T);  // always end on the last point
  const size_t n = tr.joint_names.size();
  const bool vel = allHaveVelocity(tr);
  size_t seg = 0;
  for (double t : times) {
    while (seg + 2 < tr.points.size() && tr.points[seg + 1].t - t0 <= t) ++seg;
    TrajectoryPoint p;
    p.t = t;
    if (tr.points.size() == 1) {
      p.q = tr.points[0].q;
      p.dq = vel ? tr.points[0].dq : std::vector<double>(n, 0.0);
    } else {
      const TrajectoryPoint &a = tr.points[seg], &b = tr.points[seg + 1];
      const double s = std::clamp((t - (a.t - t0)) / (b.t - a.t), 0.0, 1.0);
      for (size_t i = 0; i < n; ++i) p.q.push_back((1 - s) * a.q[i] + s * b.q[i]);
      if (vel)
        for (size_t i = 0; i < n; ++i) p.dq.push_back((1 - s) * a.dq[i] + s * b.dq[i]);
    }
    out.points.push_back(std::move(p));
  }
  if (!vel && out.points.size() >= 2) {
    const size_t m = out.points.size();
    for (size_t k = 0; k < m; ++k) {
      const size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == m ? k : k + 1;
      const double dt = out.points[hi].t - out.points[lo].t;
      out.points[k].dq.resize(n);
      for (size_t i = 0; i < n; ++i) out.points[k].dq[i] = (out.points[hi].q[i] - out.points[lo].q[i]) / dt;
    }
  }
  return out;
}

// ------------------------------------------------------------------ limits and export

std::vector<LimitViolation> checkLimits(const Trajectory& tr, const std::vector<RobotModel>& arms,
                                        double vel_tolerance) {
  checkTrajectory(tr, "limit check");
  if (!(vel_tolerance >= 0)) throw Error("limit check: velocity tolerance must be >= 0");
  std::vector<JointSpec> specs;
  for (const RobotModel& m : arms) specs.insert(specs.end(), m.joints.begin(), m.joints.end());
  if (specs.size() != tr.joint_names.size())
    throw Error("limit check: the robot models have " + std::to_string(specs.size()) +
                " joints, the trajectory " + std::to_string(tr.joint_names.size()));
  for (size_t i = 0; i < specs.size(); ++i)
    if (specs[i].name != tr.joint_names[i])
      throw Error("limit check: trajectory joint " + std::to_string(i) + " is '" + tr.joint_names[i] +
                  "', the robot model's is '" + specs[i].name + "'");
  std::vector<LimitViolation> out;
  for (size_t k = 0; k < tr.points.size(); ++k) {
    const TrajectoryPoint& p = tr.points[k];
    for (size_t i = 0; i < specs.size(); ++i) {
      const JointSpec& s = specs[i];
      const double q = p.q[i];
      if (!s.continuous) {
        if (q > s.upper + kPositionTolerance)
          out.push_back({int(k), p.t, s.name, "position", q, s.upper, q - s.upper});
        else if (q < s.lower - kPositionTolerance)
          out.push_back({int(k), p.t, s.name, "position", q, s.lower, s.lower - q});
      }
      double v;
      if (!p.dq.empty()) v = p.dq[i];
      else if (k > 0) v = (q - tr.points[k - 1].q[i]) / (p.t - tr.points[k - 1].t);
      else continue;
      if (std::abs(v) > s.velocity * (1 + vel_tolerance))
        out.push_back({int(k), p.t, s.name, "velocity", v, s.velocity, std::abs(v) - s.velocity});
    }
  }
  return out;
}

std::string describeViolations(const std::vector<LimitViolation>& v, size_t max_listed) {
  if (v.empty()) return "within all joint limits";
  std::set<int> points;
  for (const auto& x : v) points.insert(x.point);
  std::string s = std::to_string(v.size()) + " limit violation" + (v.size() > 1 ? "s" : "") + " at " +
                  std::to_string(points.size()) + " point" + (points.size() > 1 ? "s" : "") + ":\n";
  auto line = [](const LimitViolation& x) {
    const bool pos = x.kind == "position";
    const std::string unit = pos ? " rad" : " rad/s";
    const std::string side = pos ? (x.value > x.limit ? "above the upper limit " : "below the lower limit ")
                                 : "|velocity| above the bound ";
    return "  point " + std::to_string(x.point) + " (t = " + fixed(x.t, 3) + " s): " + x.joint + " " + x.kind +
           " " + fixed(x.value, 4) + unit + ", " + side + fixed(x.limit, 4) + unit + " by " +
           fixed(x.excess, 4) + unit + (pos ? " (" + fixed(x.excess * 180 / kPi, 2) + " deg)" : "") + "\n";
  };
  for (size_t i = 0; i < v.size() && i < max_listed; ++i) s += line(v[i]);
  if (v.size() > max_listed) {
    // The worst of each kind, in its own unit (a ratio to the limit means nothing for a
    // position limit at or near zero).
    s += "  ... and " + std::to_string(v.size() - max_listed) + " more; the largest:\n";
    for (const char* kind : {"position", "velocity"}) {
      const LimitViolation* worst = nullptr;
      for (const auto& x : v)
        if (x.kind == kind && (!worst || x.excess > worst->excess)) worst = &x;
      if (worst) s += line(*worst);
    }
  }
  return s;
}

void exportTrajectory(const Trajectory& tr, const std::string& format, const std::string& path,
                      const std::vector<RobotModel>& arms, bool force, std::string& report,
                      double vel_tolerance) {
  const TrajectoryFormat* f = findTrajectoryFormat(format);
  if (!f) throw Error("unknown trajectory format '" + format + "' (valid: " + joinNames(trajectoryFormats()) + ")");
  if (arms.empty()) throw Error(path + ": no robot model to check the limits against");
  const auto violations = checkLimits(tr, arms, vel_tolerance);
  const std::string found = describeViolations(violations);
  if (!violations.empty() && !force)
    throw Error(path + ": export refused, " + found + "(export with force to write it anyway)");
  // Render before writing, so a trajectory that does not fit the format writes nothing.
  const std::string contents = f->write(tr, arms);
  writeFileAtomic(path, contents);
  if (f->sidecar) writeFileAtomic(path + ".json", toMetadataJson(tr, arms, violations, force && !violations.empty()));
  const double duration = tr.points.back().t - tr.points.front().t;
  report = "wrote " + path + " (" + format + ", " + std::to_string(tr.points.size()) + " points, " +
           fixed(duration, 3) + " s)";
  if (!violations.empty()) report += "\nFORCED: exported despite " + found;
}

}  // namespace dal
