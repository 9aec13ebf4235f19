#include "core/world/convex_distance.h"

#include <box2d/b2_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dal::convex {

namespace {

Vec2 closestOnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  const double ee = e.squaredNorm();
  if (ee <= 0) return a;
  const double t = std::clamp((p - a).dot(e) / ee, 0.0, 1.0);
  return a + t * e;
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Closest points between two features (1 or 2 vertices each), in double. Returns false if
/// two segments cross (distance zero, no unique pair).
bool featureDistance(const Vec2* fa, int na, const Vec2* fb, int nb, Vec2& pa, Vec2& pb) {
  if (na == 1 && nb == 1) {
    pa = fa[0];
    pb = fb[0];
  } else if (na == 1) {
    pa = fa[0];
    pb = closestOnSegment(fb[0], fb[1], pa);
  } else if (nb == 1) {
    pb = fb[0];
    pa = closestOnSegment(fa[0], fa[1], pb);
  } else {
    const double o1 = cross2(fa[1] - fa[0], fb[0] - fa[0]), o2 = cross2(fa[1] - fa[0], fb[1] - fa[0]);
    const double o3 = cross2(fb[1] - fb[0], fa[0] - fb[0]), o4 = cross2(fb[1] - fb[0], fa[1] - fb[0]);
    if (o1 * o2 < 0 && o3 * o4 < 0) return false;
    // Parallel edges (or nearly): the minimum is at one of the four endpoints.
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      const Vec2 qb = closestOnSegment(fb[0], fb[1], fa[k]);
      if ((fa[k] - qb).squaredNorm() < best) best = (fa[k] - qb).squaredNorm(), pa = fa[k], pb = qb;
      const Vec2 qa = closestOnSegment(fa[0], fa[1], fb[k]);
      if ((qa - fb[k]).squaredNorm() < best) best = (qa - fb[k]).squaredNorm(), pa = qa, pb = fb[k];
    }
  }
  return true;
}

/// Separating-axis test on the cores of A (point/segment) and B, for overlapping cores:
/// the axis of least penetration gives depth, normal and witness points.
PairDistance penetration(const Convex& A, const Convex& B) {
  PairDistance out;
  double best = -std::numeric_limits<double>::infinity();
  out.pa = A.v[0];
  out.pb = B.v[0];
  out.normal = Vec2(1, 0);
  // Faces of A: a segment has the two faces +m and -m (m its left normal).
  if (A.n == 2) {
    Vec2 m(-(A.v[1] - A.v[0]).y(), (A.v[1] - A.v[0]).x());
    if (m.norm() > 0) {
      m.normalize();
      for (const Vec2& nA : {Vec2(m), Vec2(-m)}) {
        int j = 0;
        double s = nA.dot(B.v[0] - A.v[0]);
        for (int k = 1; k < B.n; ++k)
          if (nA.dot(B.v[k] - A.v[0]) < s) s = nA.dot(B.v[k] - A.v[0]), j = k;
        if (s > best) {
          best = s;
          out.pb = B.v[j];
          out.pa = closestOnSegment(A.v[0], A.v[1], B.v[j] - s * nA);
          out.normal = -nA;
        }
      }
    }
  }
  // Faces of B (polygon, CCW: outward normal of edge k -> k+1 is the edge turned clockwise).
  if (B.n >= 3) {
    for (int k = 0; k < B.n; ++k) {
      const Vec2 e = B.v[(k + 1) % B.n] - B.v[k];
      if (e.norm() <= 0) continue;
      const Vec2 nB = Vec2(e.y(), -e.x()).normalized();
      int j = 0;
      double s = nB.dot(A.v[0] - B.v[k]);
      for (int i = 1; i < A.n; ++i)
        if (nB.dot(A.v[i] - B.v[k]) < s) s = nB.dot(A.v[i] - B.v[k]), j = i;
      if (s > best) {
        best = s;
        out.pa = A.v[j];
        out.pb = A.v[j] - s * nB;
        out.normal = nB;
      }
    }
  }
  if (!std::isfinite(best)) best = 0;  // two coincident points: no axis, depth zero
  out.distance = best - A.r - B.r;
  return out;
}

/// Box2D's distance input for A and B in float, about `origin` (small coordinates keep the
/// float precision); the vertices live beside the input, which points at them.
struct GjkInput {
  b2Vec2 va[4], vb[4];
  b2DistanceInput in;
  GjkInput(const Convex& A, const Convex& B, const Vec2& origin) {
    for (int k = 0; k < A.n; ++k) va[k].Set(float(A.v[k].x() - origin.x()), float(A.v[k].y() - origin.y()));
    for (int k = 0; k < B.n; ++k) vb[k].Set(float(B.v[k].x() - origin.x()), float(B.v[k].y() - origin.y()));
    in.proxyA.Set(va, A.n, float(A.r));
    in.proxyB.Set(vb, B.n, float(B.r));
    in.transformA.SetIdentity();
    in.transformB.SetIdentity();
  }
  GjkInput(const GjkInput&) = delete;  // the proxies point into this object
  GjkInput& operator=(const GjkInput&) = delete;
};

}  // namespace

PairDistance capsuleDistance(const Convex& A, const Convex& B, const Vec2& origin) {
  GjkInput g(A, B, origin);
  b2DistanceInput& in = g.in;
  in.useRadii = false;  // core distance; the radii are subtracted in double below
  b2SimplexCache cache;
  cache.count = 0;
  b2DistanceOutput gjk;
  b2Distance(&gjk, &cache, &in);
  if (cache.count < 3) {
    Vec2 fa[2], fb[2];
    int na = 0, nb = 0;
    for (int k = 0; k < cache.count; ++k) {
      const Vec2& a = A.v[cache.indexA[k]];
      const Vec2& b = B.v[cache.indexB[k]];
      if (na == 0 || (na == 1 && cache.indexA[k] != cache.indexA[0])) fa[na++] = a;
      if (nb == 0 || (nb == 1 && cache.indexB[k] != cache.indexB[0])) fb[nb++] = b;
    }
    PairDistance out;
    if (na > 0 && nb > 0 && featureDistance(fa, na, fb, nb, out.pa, out.pb)) {
      const Vec2 d = out.pa - out.pb;
      const double dc = d.norm();
      if (dc > 1e-12) {
        out.normal = d / dc;
        out.distance = dc - A.r - B.r;
        return out;
      }
    }
  }
  return penetration(A, B);  // the cores touch or overlap
}

bool shapesTouch(const Convex& A, const Convex& B, const Vec2& origin, Vec2& point) {
  GjkInput g(A, B, origin);
  b2DistanceInput& in = g.in;
  in.useRadii = false;
  b2SimplexCache cache;
  cache.count = 0;
  b2DistanceOutput out;
  b2Distance(&out, &cache, &in);
  // Midway between the two surfaces along the core witness line (the cores' midpoint if
  // the cores themselves overlap).
  const Vec2 pa(out.pointA.x, out.pointA.y), pb(out.pointB.x, out.pointB.y);
  const Vec2 d = pb - pa;
  const Vec2 n = d.norm() > 1e-9 ? Vec2(d.normalized()) : Vec2::Zero();
  point = origin + 0.5 * ((pa + A.r * n) + (pb - B.r * n));
  return out.distance <= A.r + B.r;
}

void boxCorners(const Vec2& c, double angle, double hx, double hy, Convex& out) {
  const double ca = std::cos(angle), sa = std::sin(angle);
  const Vec2 ex(ca * hx, sa * hx), ey(-sa * hy, ca * hy);
  out.n = 4;
  out.r = 0;
  out.v[0] = c - ex - ey;
  out.v[1] = c + ex - ey;
  out.v[2] = c + ex + ey;
  out.v[3] = c - ex + ey;
}

}  // namespace dal::convex
