#include "core/control/path.h"

#include <cmath>

namespace dal {

void evaluatePath(const Path& path, double t, Vec3& p, Vec3& v) {
  v.setZero();
  switch (path.kind) {
    case Path::Kind::Hold:
      p = path.to;
      return;
    case Path::Kind::Line: {
      const Vec3 d = path.to - path.from;
      const double L = d.norm();
      const double tau = t - path.start_time;
      // The motion starts at start_time: there p = from and v is already the line's
      // velocity (the right derivative), so the first control step commands it.
      if (L <= 0 || path.speed <= 0 || tau < 0) {
        p = path.from;
        return;
      }
      const double s = path.speed * tau;
      if (s >= L) {
        p = path.to;
        return;
      }
      p = path.from + d * (s / L);
      v = d * (path.speed / L);
      return;
    }
    case Path::Kind::Circle: {
      // Orthonormal basis (u, w) of the circle's plane.
      const Vec3 nrm = path.normal.normalized();
      Vec3 u = nrm.unitOrthogonal();
      if (std::abs(nrm.z()) > 0.9) u = Vec3::UnitX() - nrm * nrm.x();  // keep x first in xy
      u.normalize();
      const Vec3 w = nrm.cross(u);
      const double tau = std::max(0.0, t - path.start_time);
      const double om = path.period > 0 ? 2 * M_PI / path.period : 0;
      const double a = path.phase + om * tau;
      p = path.center + path.radius * (std::cos(a) * u + std::sin(a) * w);
      if (t >= path.start_time) v = path.radius * om * (-std::sin(a) * u + std::cos(a) * w);
      return;
    }
    case Path::Kind::Waypoints: {
      const auto& P = path.points;
      const auto& T = path.times;
      if (P.empty()) {
        p.setZero();
        return;
      }
      // Segments are half-open [T[k-1], T[k]): at the first waypoint time the path already
      // moves with the first segment's velocity.
      if (t < T.front()) {
        p = P.front();
        return;
      }
      for (size_t k = 1; k < P.size(); ++k) {
        if (t < T[k]) {
          const double h = T[k] - T[k - 1];
          p = P[k - 1] + (P[k] - P[k - 1]) * ((t - T[k - 1]) / h);
          v = (P[k] - P[k - 1]) / h;
          return;
        }
      }
      p = P.back();
      return;
    }
  }
  p.setZero();
}

}  // namespace dal
