#include "services/collision/geometry/ssv_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tauguard::collision {
namespace {

/// Segments whose direction vectors satisfy |d1 x d2|^2 <= kParallel |d1|^2 |d2|^2 (sin^2 of
/// the angle) are treated as parallel. The distance error of the "middle of the overlap" choice
/// is second order in the angle: <= (1e-6 L)^2 / (8 d), far below 1e-9 m.
constexpr double kParallel = 1e-12;
/// A segment / triangle whose vertex heights over a plane differ by less than this [m] is
/// treated as parallel to it (first-order distance error <= kFlat / 2).
constexpr double kFlat = 1e-10;
/// Squared lengths / areas below this are degenerate [m^2, m^4].
constexpr double kTiny2 = 1e-24;
/// Core distances below this [m] leave the normal undefined (cores touch or intersect).
constexpr double kTouch = 1e-12;
/// Slack of the separating-slab test [m]: a vertex may stand this far into the slab and it still
/// separates (the closest feature's own vertices lie on its face, their offsets zero but for
/// rounding). The distance it proves is then short by at most twice this.
constexpr double kSlabSlack = 1e-12;

inline double clamp01(double x) {
  return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

inline void keepBest(CoreClosest& best, double d2, const Vec3& ca, const Vec3& cb,
                     double& best_d2) {
  if (d2 < best_d2) {
    best_d2 = d2;
    best.c_a = ca;
    best.c_b = cb;
  }
}

inline CoreClosest finish(const Vec3& ca, const Vec3& cb) {
  CoreClosest r;
  r.c_a = ca;
  r.c_b = cb;
  r.distance = (cb - ca).norm();
  return r;
}

/// Triangle normal (not normalised) and whether the triangle is degenerate.
inline bool triangleNormal(const Vec3 t[3], Vec3& n) {
  const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  n = e1.cross(e2);
  return n.squaredNorm() > kTiny2 + 1e-20 * e1.squaredNorm() * e2.squaredNorm();
}

/// Point - segment with the point given as a core a.
CoreClosest pointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  Vec3 c;
  closestPointSegment(p, a, b, c);
  return finish(p, c);
}

}  // namespace

double closestPointSegment(const Vec3& p, const Vec3& a, const Vec3& b, Vec3& c) {
  const Vec3 d = b - a;
  const double L2 = d.squaredNorm();
  if (L2 <= kTiny2) {
    c = a;
    return 0.0;
  }
  const double t = clamp01((p - a).dot(d) / L2);
  c = a + t * d;
  return t;
}

Vec3 closestPointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 tri[3] = {a, b, c};
  Vec3 n;
  if (!triangleNormal(tri, n)) {
    // Degenerate: the triangle is (part of) a segment or a point; the closest of its edges.
    Vec3 best = a, q;
    double best_d2 = (p - a).squaredNorm();
    for (int i = 0; i < 3; ++i) {
      closestPointSegment(p, tri[i], tri[(i + 1) % 3], q);
      const double d2 = (p - q).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = q;
      }
    }
    return best;
  }
  // Voronoi regions [Ericson 2005, §5.1.5].
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

/// segmentSegment's closest points, without their distance (no square root).
void segmentSegmentPoints(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, Vec3& ca,
                          Vec3& cb) {
  // [Ericson 2005, §5.1.9], plus the parallel case.
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kTiny2 && e <= kTiny2) {
    ca = p0;
    cb = q0;
    return;
  }
  if (a <= kTiny2) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny2) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // = a e sin^2(angle) >= 0
      if (denom <= kParallel * a * e) {
        // Parallel: q0, q1 projected on p's line at parameters sq0, sq1.
        const double sq0 = -c / a, sq1 = (b - c) / a;
        const double lo = std::max(0.0, std::min(sq0, sq1));
        const double hi = std::min(1.0, std::max(sq0, sq1));
        if (lo <= hi) {
          s = 0.5 * (lo + hi);  // middle of the overlap: continuous when sliding
        } else {
          s = std::max(sq0, sq1) < 0.0 ? 0.0 : 1.0;
        }
        const Vec3 P = p0 + s * d1;
        t = clamp01((P - q0).dot(d2) / e);
        ca = P;
        cb = q0 + t * d2;
        return;
      }
      s = clamp01((b * f - c * e) / denom);
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  ca = p0 + s * d1;
  cb = q0 + t * d2;
}

}  // namespace

CoreClosest segmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  Vec3 ca, cb;
  segmentSegmentPoints(p0, p1, q0, q1, ca, cb);
  return finish(ca, cb);
}

namespace {

/// A triangle's plane and the inward normals of its edges (point P is in the triangle's prism iff
/// m_i.(P - t_i) >= 0 for all i); ok is false for a degenerate triangle.
struct Face {
  bool ok = false;
  Vec3 nh = Vec3::Zero();
  Vec3 m[3];
};

Face faceOf(const Vec3 t[3]) {
  Face f;
  Vec3 n;
  f.ok = triangleNormal(t, n);
  if (!f.ok) return f;
  f.nh = n / n.norm();
  for (int i = 0; i < 3; ++i) f.m[i] = f.nh.cross(t[(i + 1) % 3] - t[i]);
  return f;
}

/// The candidates of segment [p0, p1] against triangle t's face (segment-triangle without its
/// segment-edge pairs): parallel to the plane over the triangle, the middle of its overlap with
/// the prism (continuous as the segment slides); crossing the plane inside the triangle,
/// distance 0; otherwise each endpoint over the triangle with its projection. An endpoint outside
/// the prism is nearest to an edge, which the caller's segment-edge pairs cover. \p swap: the
/// segment is core b. Returns true when the candidate is the segment's closest point (the first
/// two cases): no segment-edge pair is nearer.
bool faceCandidates(const Vec3& p0, const Vec3& p1, const Vec3 t[3], const Face& f, bool swap,
                    CoreClosest& best, double& best_d2) {
  if (!f.ok) return false;
  auto keep = [&](const Vec3& on_segment, const Vec3& on_face) {
    const double d2 = (on_face - on_segment).squaredNorm();
    if (swap)
      keepBest(best, d2, on_face, on_segment, best_d2);
    else
      keepBest(best, d2, on_segment, on_face, best_d2);
  };
  const Vec3 d = p1 - p0;
  const double h0 = f.nh.dot(p0 - t[0]), h1 = f.nh.dot(p1 - t[0]);
  if (std::abs(h0 - h1) <= kFlat) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 3 && lo <= hi; ++i) {
      const double g0 = f.m[i].dot(p0 - t[i]), gd = f.m[i].dot(d);
      if (std::abs(gd) <= kTiny2) {
        if (g0 < 0.0) hi = -1.0;
      } else if (gd > 0.0) {
        lo = std::max(lo, -g0 / gd);
      } else {
        hi = std::min(hi, -g0 / gd);
      }
    }
    if (lo <= hi) {
      const Vec3 P = p0 + 0.5 * (lo + hi) * d;
      keep(P, P - f.nh * f.nh.dot(P - t[0]));
      return true;
    }
    return false;
  }
  if ((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) {
    const Vec3 X = p0 + (h0 / (h0 - h1)) * d;
    if (f.m[0].dot(X - t[0]) >= 0.0 && f.m[1].dot(X - t[1]) >= 0.0 &&
        f.m[2].dot(X - t[2]) >= 0.0) {
      keep(X, X);
      return true;
    }
  }
  for (const Vec3* p : {&p0, &p1})
    if (f.m[0].dot(*p - t[0]) >= 0.0 && f.m[1].dot(*p - t[1]) >= 0.0 &&
        f.m[2].dot(*p - t[2]) >= 0.0)
      keep(*p, *p - f.nh * f.nh.dot(*p - t[0]));
  return false;
}

}  // namespace

CoreClosest segmentTriangle(const Vec3& p0, const Vec3& p1, const Vec3 t[3]) {
  CoreClosest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  if (faceCandidates(p0, p1, t, faceOf(t), false, best, best_d2)) {
    best.distance = std::sqrt(best_d2);
    return best;
  }
  for (int i = 0; i < 3; ++i) {
    Vec3 x, y;
    segmentSegmentPoints(p0, p1, t[i], t[(i + 1) % 3], x, y);
    const Vec3 v = y - x;
    const double d2 = v.squaredNorm();
    keepBest(best, d2, x, y, best_d2);
    // The slab normal to v = y - x between the closest points separates segment and triangle:
    // this pair is the answer (as in triangleTriangle).
    if (d2 > 0.0 && (p0 - x).dot(v) <= 0.0 && (p1 - x).dot(v) <= 0.0 &&
        (t[(i + 2) % 3] - y).dot(v) >= 0.0 && (t[i] - y).dot(v) >= 0.0 &&
        (t[(i + 1) % 3] - y).dot(v) >= 0.0)
      return finish(x, y);
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

namespace {

/// Parallel convex polygons (triangles, rectangles: \p ns, \p nt vertices in order): clip s
/// by t's prism; if the overlap is non-empty, return its centroid and its projection on t.
/// Returns false when the polygons are not parallel, coplanar or do not overlap.
bool parallelPolygons(const Vec3* s, int ns, const Vec3* t, int nt, CoreClosest& out) {
  Vec3 n;
  if (!triangleNormal(t, n)) return false;
  Vec3 n_s;
  if (!triangleNormal(s, n_s)) return false;
  const Vec3 nh = n.normalized();
  double h_lo = std::numeric_limits<double>::infinity(), h_hi = -h_lo;
  bool all_zero = true;
  for (int i = 0; i < ns; ++i) {
    const double h = nh.dot(s[i] - t[0]);
    h_lo = std::min(h_lo, h);
    h_hi = std::max(h_hi, h);
    all_zero = all_zero && h == 0.0;
  }
  if (h_hi - h_lo > kFlat) return false;
  if (all_zero) return false;  // coplanar: handled by the general path
  // Sutherland-Hodgman, fixed buffers (an n-gon clipped by m half-planes has <= n + m vertices).
  Vec3 poly[12], tmp[12];
  int np = ns;
  for (int i = 0; i < ns; ++i) poly[i] = s[i];
  for (int e = 0; e < nt && np > 0; ++e) {
    const Vec3 m = nh.cross(t[(e + 1) % nt] - t[e]);
    int k = 0;
    for (int i = 0; i < np; ++i) {
      const Vec3& A = poly[i];
      const Vec3& B = poly[(i + 1) % np];
      const double ga = m.dot(A - t[e]), gb = m.dot(B - t[e]);
      if (ga >= 0.0) tmp[k++] = A;
      if ((ga >= 0.0) != (gb >= 0.0)) tmp[k++] = A + (ga / (ga - gb)) * (B - A);
    }
    np = k;
    for (int i = 0; i < np; ++i) poly[i] = tmp[i];
  }
  if (np == 0) return false;
  // Area centroid (fan from poly[0]); vertex average if the polygon has no area.
  Vec3 c = Vec3::Zero(), avg = Vec3::Zero();
  double area = 0.0;
  for (int i = 0; i < np; ++i) avg += poly[i];
  avg /= np;
  for (int i = 1; i + 1 < np; ++i) {
    const double w = (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).dot(nh);
    area += w;
    c += w * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
  }
  const double scale2 = (t[1] - t[0]).squaredNorm() + (t[2] - t[0]).squaredNorm();
  const Vec3 P = std::abs(area) > 1e-12 * scale2 ? Vec3(c / area) : avg;
  out = finish(P, P - nh * nh.dot(P - t[0]));
  return true;
}

}  // namespace

// Two triangles: the closest points are an edge pair, or a vertex over the other's face (or the
// triangles intersect, found by an edge crossing the other's face). Each of the 9 edge pairs
// once, as PQP's TriDist: an edge pair whose closest points x, y have every vertex of s on x's
// side and every vertex of t on y's side of the planes normal to v = y - x is the answer (the
// slab between them separates the triangles), which ends most queries early. Otherwise each edge
// against the other's face.
CoreClosest triangleTriangle(const Vec3 s[3], const Vec3 t[3]) {
  CoreClosest best;
  if (parallelPolygons(s, 3, t, 3, best)) return best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Vec3 x, y;
      segmentSegmentPoints(s[i], s[(i + 1) % 3], t[j], t[(j + 1) % 3], x, y);
      const Vec3 v = y - x;
      const double d2 = v.squaredNorm();
      keepBest(best, d2, x, y, best_d2);
      if (d2 > 0.0 && (s[(i + 2) % 3] - x).dot(v) <= 0.0 && (s[i] - x).dot(v) <= 0.0 &&
          (s[(i + 1) % 3] - x).dot(v) <= 0.0 && (t[(j + 2) % 3] - y).dot(v) >= 0.0 &&
          (t[j] - y).dot(v) >= 0.0 && (t[(j + 1) % 3] - y).dot(v) >= 0.0)
        return finish(x, y);
    }
  const Face fs = faceOf(s), ft = faceOf(t);
  for (int i = 0; i < 3 && best_d2 > 0.0; ++i)
    faceCandidates(s[i], s[(i + 1) % 3], t, ft, false, best, best_d2);
  for (int i = 0; i < 3 && best_d2 > 0.0; ++i)
    faceCandidates(t[i], t[(i + 1) % 3], s, fs, true, best, best_d2);
  best.distance = std::sqrt(best_d2);
  return best;
}

namespace {

/// A rectangle's two halves, the triangles of corners 0, 1, 2 and 0, 2, 3.
inline void rectangleHalves(const Vec3 corner[4], Vec3 h[2][3]) {
  const int k[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) h[j][i] = corner[k[j][i]];
}

}  // namespace

int coreTriangles(const SsvCore& c, Vec3 t[2][3]) {
  if (c.n == 4) {
    rectangleHalves(c.v, t);
    return 2;
  }
  for (int i = 0; i < 3; ++i) t[0][i] = c.v[std::min(i, c.n - 1)];
  return 1;
}

Rectangle rectangleOf(const SsvCore& c) {
  Rectangle r;
  for (int k = 0; k < 4; ++k) r.corner[k] = c.v[k];
  r.centre = 0.5 * (c.v[0] + c.v[2]);
  const Vec3 e1 = c.v[1] - c.v[0], e2 = c.v[3] - c.v[0];
  const double l1 = e1.norm(), l2 = e2.norm();
  r.u = e1 / l1;
  r.w = e2 / l2;
  r.n = r.u.cross(r.w);
  r.hx = 0.5 * l1;
  r.hy = 0.5 * l2;
  return r;
}

namespace {

/// A point in a rectangle's frame: x, y in its plane (along u, w), h above it (along n).
struct RectLocal {
  double x, y, h;
};
inline RectLocal rectLocal(const Rectangle& r, const Vec3& p) {
  const Vec3 d = p - r.centre;
  return {r.u.dot(d), r.w.dot(d), r.n.dot(d)};
}

/// The sides of rectangle r that every one of the points \p l (in r's frame) lies beyond: bit k
/// for edge k (0: y < -hy, 1: x > hx, 2: y > hy, 3: x < -hx).
inline unsigned sidesBeyond(const Rectangle& r, const RectLocal* l, int n) {
  unsigned all = 15u;
  for (int i = 0; i < n; ++i)
    all &= (l[i].y < -r.hy ? 1u : 0u) | (l[i].x > r.hx ? 2u : 0u) | (l[i].y > r.hy ? 4u : 0u) |
           (l[i].x < -r.hx ? 8u : 0u);
  return all;
}

/// The corner common to two of sidesBeyond's sides (corner k ends edge k - 1 and starts edge
/// k), or -1 for a single side.
inline int cornerOfSides(unsigned sides) {
  for (int k = 0; k < 4; ++k) {
    const unsigned both = (1u << k) | (1u << ((k + 3) % 4));
    if ((sides & both) == both) return k;
  }
  return -1;
}

/// The edge of a single side of sidesBeyond's (non-zero) sides.
inline int edgeOfSides(unsigned sides) {
  int e = 0;
  while (!(sides & (1u << e))) ++e;
  return e;
}

inline void keepCloser(CoreClosest& best, double& best_d2, const Vec3& ca, const Vec3& cb) {
  keepBest(best, (cb - ca).squaredNorm(), ca, cb, best_d2);
}

/// segmentRectangle with the ends already in the rectangle's frame; the result kept in \p best
/// / \p best_d2 if closer (a crossing gives 0).
void segmentRectangleLocal(const Rectangle& r, const Vec3& p0, const Vec3& p1, const RectLocal& l0,
                           const RectLocal& l1, CoreClosest& best, double& best_d2) {
  const double hx = r.hx, hy = r.hy;
  const double x0 = l0.x, x1 = l1.x, y0 = l0.y, y1 = l1.y, h0 = l0.h, h1 = l1.h;
  const Vec3 d = p1 - p0;
  if (std::abs(h0 - h1) <= kFlat) {
    // Parallel to the plane: clip the segment by the rectangle's prism, take the middle.
    double lo = 0.0, hi = 1.0;
    auto clip = [&](double v0, double vd, double h) {
      if (std::abs(vd) <= 1e-12) {
        if (std::abs(v0) > h) hi = -1.0;
        return;
      }
      double t0 = (-h - v0) / vd, t1 = (h - v0) / vd;
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
    };
    clip(x0, x1 - x0, hx);
    clip(y0, y1 - y0, hy);
    if (lo <= hi) {
      const double t = 0.5 * (lo + hi);
      const Vec3 P = p0 + t * d;
      keepCloser(best, best_d2, P, P - r.n * (h0 + t * (h1 - h0)));
      return;
    }
  } else if ((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) {
    const double t = h0 / (h0 - h1);
    if (std::abs(x0 + t * (x1 - x0)) <= hx && std::abs(y0 + t * (y1 - y0)) <= hy) {
      const Vec3 X = p0 + t * d;
      keepCloser(best, best_d2, X, X);
      return;
    }
  } else {
    // On one side, both ends over the rectangle: the segment stays in its prism (convex),
    // where the distance is |h|, linear along it: the nearer end is the closest point.
    if (std::abs(x0) <= hx && std::abs(y0) <= hy && std::abs(x1) <= hx && std::abs(y1) <= hy) {
      const bool first = std::abs(h0) <= std::abs(h1);
      const Vec3& p = first ? p0 : p1;
      keepCloser(best, best_d2, p, p - r.n * (first ? h0 : h1));
      return;
    }
    // The whole segment beyond one side (x > hx, say): the rectangle's point closest to any of
    // its points (clamped in the frame) is on that side's edge, so the edge alone gives the
    // distance (and a corner region is on two edges: either does).
    int edge = -1;
    if (x0 > hx && x1 > hx)
      edge = 1;
    else if (x0 < -hx && x1 < -hx)
      edge = 3;
    else if (y0 > hy && y1 > hy)
      edge = 2;
    else if (y0 < -hy && y1 < -hy)
      edge = 0;
    if (edge >= 0) {
      Vec3 ca, cb;
      segmentSegmentPoints(p0, p1, r.corner[edge], r.corner[(edge + 1) % 4], ca, cb);
      keepCloser(best, best_d2, ca, cb);
      return;
    }
  }
  // Otherwise the closest pair has its rectangle point on an edge, or an end of the segment
  // over the rectangle. The rectangle's point closest to a point P is P clamped in its frame,
  // on the edge x = hx only if P's x >= hx: an edge is needed only if an end lies beyond (or
  // on) its side (the segment is convex), an end's projection only if it lies over it.
  const bool beyond[4] = {std::min(y0, y1) <= -hy, std::max(x0, x1) >= hx, std::max(y0, y1) >= hy,
                          std::min(x0, x1) <= -hx};
  for (int i = 0; i < 4; ++i) {
    if (!beyond[i]) continue;
    Vec3 ca, cb;
    segmentSegmentPoints(p0, p1, r.corner[i], r.corner[(i + 1) % 4], ca, cb);
    keepCloser(best, best_d2, ca, cb);
  }
  if (std::abs(x0) <= hx && std::abs(y0) <= hy) keepCloser(best, best_d2, p0, p0 - r.n * h0);
  if (std::abs(x1) <= hx && std::abs(y1) <= hy) keepCloser(best, best_d2, p1, p1 - r.n * h1);
}

/// Whether the slab normal to v = y - x between the points x (of polygon a) and y (of polygon b)
/// separates them: every vertex of a on x's side, every vertex of b on y's side. Then x, y are
/// the closest pair (as PQP's TriDist ends its edge pairs early).
bool slabSeparates(const Vec3* a, int na, const Vec3* b, int nb, const Vec3& x, const Vec3& y) {
  const Vec3 v = y - x;
  const double len2 = v.squaredNorm();
  if (!(len2 > 0.0)) return false;
  const double slack = kSlabSlack * std::sqrt(len2);  // (p - x) . v <= slack: p near x's face
  for (int i = 0; i < na; ++i)
    if ((a[i] - x).dot(v) > slack) return false;
  for (int i = 0; i < nb; ++i)
    if ((b[i] - y).dot(v) < -slack) return false;
  return true;
}

/// The closed form of triangle - rectangle for a non-degenerate triangle whose plane is not
/// parallel to the rectangle's; false (nothing written) otherwise.
bool triangleRectangleClosedForm(const Vec3 t[3], const Rectangle& r, CoreClosest& out) {
  const Vec3 nt = (t[1] - t[0]).cross(t[2] - t[0]);
  const double nt_norm = nt.norm();
  if (!(nt_norm > 1e-12)) return false;  // a degenerate triangle
  const Vec3 nh = nt / nt_norm;
  if (nh.cross(r.n).norm() <= 1e-9) return false;  // parallel planes
  CoreClosest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  RectLocal l[3];  // the triangle's vertices in the rectangle's frame, once
  for (int i = 0; i < 3; ++i) l[i] = rectLocal(r, t[i]);
  for (int i = 0; i < 3 && best_d2 > 0.0; ++i) {
    segmentRectangleLocal(r, t[i], t[(i + 1) % 3], l[i], l[(i + 1) % 3], best, best_d2);
    if (slabSeparates(t, 3, r.corner, 4, best.c_a, best.c_b)) {
      best.distance = std::sqrt(best_d2);
      out = best;
      return true;
    }
  }
  // The rectangle's edges crossing the triangle, its corners against it (the edge pairs are
  // done above). As in segmentRectangleLocal, only the edges whose side a vertex of the triangle
  // reaches (a crossing point X of the edge x = hx has x = hx), and only the corners of two
  // such sides (the closest rectangle point to the triangle's point is that point clamped).
  const double hx = r.hx, hy = r.hy;
  const bool side[4] = {
      std::min({l[0].y, l[1].y, l[2].y}) <= -hy, std::max({l[0].x, l[1].x, l[2].x}) >= hx,
      std::max({l[0].y, l[1].y, l[2].y}) >= hy, std::min({l[0].x, l[1].x, l[2].x}) <= -hx};
  Vec3 m[3];
  for (int i = 0; i < 3; ++i) m[i] = nh.cross(t[(i + 1) % 3] - t[i]);
  for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
    if (!side[i]) continue;
    const Vec3& q0 = r.corner[i];
    const Vec3& q1 = r.corner[(i + 1) % 4];
    const double g0 = nh.dot(q0 - t[0]), g1 = nh.dot(q1 - t[0]);
    if (std::abs(g0 - g1) > kFlat && ((g0 <= 0.0 && g1 >= 0.0) || (g0 >= 0.0 && g1 <= 0.0))) {
      const Vec3 X = q0 + (g0 / (g0 - g1)) * (q1 - q0);
      if (m[0].dot(X - t[0]) >= 0.0 && m[1].dot(X - t[1]) >= 0.0 && m[2].dot(X - t[2]) >= 0.0)
        keepCloser(best, best_d2, X, X);
    }
  }
  for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
    if (!(side[i] && side[(i + 3) % 4])) continue;
    const Vec3& q = r.corner[i];
    keepCloser(best, best_d2, closestPointTriangle(q, t[0], t[1], t[2]), q);
  }
  best.distance = std::sqrt(best_d2);
  out = best;
  return true;
}

/// The closed form of rectangle - rectangle for planes that are not parallel: as
/// triangleRectangleClosedForm with a's four edges (its diagonal is no edge) and b's corners
/// clamped in a's frame. \p l: a's corners in b's frame, \p m: b's corners in a's frame. a's
/// edges are taken nearest to b first (by b's centre in a's frame), so that the slab exit
/// comes early.
CoreClosest rectangleRectangleClosedForm(const Rectangle& a, const Rectangle& b,
                                         const RectLocal l[4], const RectLocal m[4]) {
  CoreClosest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  const double bx = (m[0].x + m[1].x + m[2].x + m[3].x) / a.hx;
  const double by = (m[0].y + m[1].y + m[2].y + m[3].y) / a.hy;
  const double toward[4] = {-by, bx, by, -bx};  // along edge k's outward normal
  int first = 0;
  for (int k = 1; k < 4; ++k)
    if (toward[k] > toward[first]) first = k;
  const int next = toward[(first + 1) % 4] >= toward[(first + 3) % 4] ? 1 : 3;
  const int order[4] = {first, (first + next) % 4, (first + 4 - next) % 4, (first + 2) % 4};
  for (int k = 0; k < 4 && best_d2 > 0.0; ++k) {
    const int i = order[k];
    segmentRectangleLocal(b, a.corner[i], a.corner[(i + 1) % 4], l[i], l[(i + 1) % 4], best,
                          best_d2);
    if (slabSeparates(a.corner, 4, b.corner, 4, best.c_a, best.c_b)) {
      best.distance = std::sqrt(best_d2);
      return best;
    }
  }
  // b's edges crossing a, b's corners against a: only the edges whose side a corner of a
  // reaches, only the corners of two such sides (as in triangleRectangleClosedForm).
  const double hx = b.hx, hy = b.hy;
  const bool side[4] = {std::min({l[0].y, l[1].y, l[2].y, l[3].y}) <= -hy,
                        std::max({l[0].x, l[1].x, l[2].x, l[3].x}) >= hx,
                        std::max({l[0].y, l[1].y, l[2].y, l[3].y}) >= hy,
                        std::min({l[0].x, l[1].x, l[2].x, l[3].x}) <= -hx};
  for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
    if (!side[i]) continue;
    const Vec3& q0 = b.corner[i];
    const Vec3& q1 = b.corner[(i + 1) % 4];
    const double g0 = a.n.dot(q0 - a.centre), g1 = a.n.dot(q1 - a.centre);
    if (std::abs(g0 - g1) > kFlat && ((g0 <= 0.0 && g1 >= 0.0) || (g0 >= 0.0 && g1 <= 0.0))) {
      const Vec3 X = q0 + (g0 / (g0 - g1)) * (q1 - q0);
      const RectLocal x = rectLocal(a, X);
      if (std::abs(x.x) <= a.hx && std::abs(x.y) <= a.hy) keepCloser(best, best_d2, X, X);
    }
  }
  for (int i = 0; i < 4 && best_d2 > 0.0; ++i) {
    if (!(side[i] && side[(i + 3) % 4])) continue;
    const Vec3& q = b.corner[i];
    keepCloser(best, best_d2, closestPointRectangle(q, a), q);
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

/// Polygon \p p lies wholly beyond the sides \p sides (non-zero) of rectangle r. The point of r
/// closest to any point is that point clamped in r's frame, so for every point of p it is on
/// that edge (two sides: on their common corner), and the distance to r is the distance to that
/// edge (or corner) alone. Closest points (on r, on p).
CoreClosest rectangleFeatureAgainst(const Rectangle& r, unsigned sides, const Rectangle& p) {
  const int corner = cornerOfSides(sides);
  if (corner >= 0) return finish(r.corner[corner], closestPointRectangle(r.corner[corner], p));
  const int edge = edgeOfSides(sides);
  return segmentRectangle(r.corner[edge], r.corner[(edge + 1) % 4], p);
}

/// The rectangle's halves (corners 0, 1, 2 and 0, 2, 3), triangle t against each: the closer.
CoreClosest triangleAgainstHalves(const Vec3 t[3], const Rectangle& r) {
  Vec3 h[2][3];
  rectangleHalves(r.corner, h);
  const CoreClosest a = triangleTriangle(t, h[0]);
  if (a.distance <= 0.0) return a;
  const CoreClosest b = triangleTriangle(t, h[1]);
  return b.distance < a.distance ? b : a;
}

}  // namespace

Vec3 closestPointRectangle(const Vec3& p, const Rectangle& r) {
  const RectLocal l = rectLocal(r, p);
  return r.centre + std::clamp(l.x, -r.hx, r.hx) * r.u + std::clamp(l.y, -r.hy, r.hy) * r.w;
}

Vec3 closestPointCore(const Vec3& p, const SsvCore& c, const Rectangle* rect) {
  Vec3 q = c.v[0];
  if (c.n == 2)
    closestPointSegment(p, c.v[0], c.v[1], q);
  else if (c.n == 3)
    q = closestPointTriangle(p, c.v[0], c.v[1], c.v[2]);
  else if (c.n == 4)
    q = closestPointRectangle(p, rect != nullptr ? *rect : rectangleOf(c));
  return q;
}

CoreClosest segmentRectangle(const Vec3& p0, const Vec3& p1, const Rectangle& r) {
  CoreClosest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  segmentRectangleLocal(r, p0, p1, rectLocal(r, p0), rectLocal(r, p1), best, best_d2);
  best.distance = std::sqrt(best_d2);
  return best;
}

CoreClosest triangleRectangle(const Vec3 t[3], const Rectangle& r) {
  CoreClosest c;
  if (triangleRectangleClosedForm(t, r, c)) return c;
  if (parallelPolygons(t, 3, r.corner, 4, c)) return c;
  return triangleAgainstHalves(t, r);
}

CoreClosest rectangleRectangle(const Rectangle& a, const Rectangle& b) {
  RectLocal l[4];  // a's corners in b's frame, once
  for (int i = 0; i < 4; ++i) l[i] = rectLocal(b, a.corner[i]);
  if (const unsigned sides = sidesBeyond(b, l, 4)) {  // a beyond a side of b: b's edge or corner
    CoreClosest c = rectangleFeatureAgainst(b, sides, a);
    std::swap(c.c_a, c.c_b);
    return c;
  }
  RectLocal m[4];  // b's corners in a's frame
  for (int i = 0; i < 4; ++i) m[i] = rectLocal(a, b.corner[i]);
  if (const unsigned sides = sidesBeyond(a, m, 4)) return rectangleFeatureAgainst(a, sides, b);
  if (a.n.cross(b.n).norm() > 1e-9) return rectangleRectangleClosedForm(a, b, l, m);
  CoreClosest best;
  // Parallel planes: the overlap's centroid, or (no overlap) a's halves against b's.
  if (parallelPolygons(a.corner, 4, b.corner, 4, best)) return best;
  Vec3 h[2][3];
  rectangleHalves(a.corner, h);
  best = triangleAgainstHalves(h[0], b);
  if (best.distance <= 0.0) return best;
  const CoreClosest c = triangleAgainstHalves(h[1], b);
  return c.distance < best.distance ? c : best;
}

CoreClosest coreDistance(const SsvCore& a, const SsvCore& b, const Rectangle* rect_a,
                         const Rectangle* rect_b) {
  if (a.n > b.n) {
    CoreClosest r = coreDistance(b, a, rect_b, rect_a);
    std::swap(r.c_a, r.c_b);
    return r;
  }
  Rectangle own_a, own_b;  // the frames the caller did not give
  const auto frame = [](const SsvCore& c, const Rectangle* given,
                        Rectangle& own) -> const Rectangle& {
    if (given != nullptr) return *given;
    own = rectangleOf(c);
    return own;
  };
  switch (a.n * 5 + b.n) {  // a.n <= b.n
    case 1 * 5 + 1:
      return finish(a.v[0], b.v[0]);
    case 1 * 5 + 2:
      return pointSegment(a.v[0], b.v[0], b.v[1]);
    case 1 * 5 + 3:
      return finish(a.v[0], closestPointTriangle(a.v[0], b.v[0], b.v[1], b.v[2]));
    case 2 * 5 + 2:
      return segmentSegment(a.v[0], a.v[1], b.v[0], b.v[1]);
    case 2 * 5 + 3:
      return segmentTriangle(a.v[0], a.v[1], b.v);
    case 3 * 5 + 3:
      return triangleTriangle(a.v, b.v);
    case 1 * 5 + 4:
      return finish(a.v[0], closestPointRectangle(a.v[0], frame(b, rect_b, own_b)));
    case 2 * 5 + 4:
      return segmentRectangle(a.v[0], a.v[1], frame(b, rect_b, own_b));
    case 3 * 5 + 4:
      return triangleRectangle(a.v, frame(b, rect_b, own_b));
    default:
      return rectangleRectangle(frame(a, rect_a, own_a), frame(b, rect_b, own_b));
  }
}

namespace {

Vec3 centroid(const SsvCore& c) {
  Vec3 s = Vec3::Zero();
  for (int i = 0; i < c.n; ++i) s += c.v[i];
  return s / c.n;
}

/// Normal when the cores touch: the cores' common normal, oriented from a to b.
Vec3 touchingNormal(const SsvCore& a, const SsvCore& b) {
  Vec3 n = Vec3::Zero();
  if (a.n >= 3) {
    n = (a.v[1] - a.v[0]).cross(a.v[2] - a.v[0]);
  } else if (b.n >= 3) {
    n = (b.v[1] - b.v[0]).cross(b.v[2] - b.v[0]);
  } else if (a.n == 2 && b.n == 2) {
    n = (a.v[1] - a.v[0]).cross(b.v[1] - b.v[0]);
  }
  const Vec3 dc = centroid(b) - centroid(a);
  if (n.squaredNorm() <= kTiny2) n = dc;
  if (n.squaredNorm() <= kTiny2) return Vec3::UnitZ();
  n.normalize();
  return n.dot(dc) < 0.0 ? Vec3(-n) : n;
}

}  // namespace

SsvResult ssvDistance(const SsvCore& a, double ra, const SsvCore& b, double rb,
                      const Rectangle* rect_a, const Rectangle* rect_b) {
  const CoreClosest c = coreDistance(a, b, rect_a, rect_b);
  SsvResult r;
  if (c.distance > kTouch) {
    r.normal = (c.c_b - c.c_a) / c.distance;
  } else {
    r.normal = touchingNormal(a, b);
  }
  r.distance = c.distance - ra - rb;  // Eq. (1)
  r.x_a = c.c_a + ra * r.normal;      // Eq. (3)
  r.x_b = c.c_b - rb * r.normal;
  return r;
}

SsvResult ssvHalfspaceDistance(const SsvCore& a, double ra, const Vec3& n, double offset) {
  double h[4];
  double hmin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < a.n; ++i) {
    h[i] = n.dot(a.v[i]) - offset;
    hmin = std::min(hmin, h[i]);
  }
  Vec3 c = Vec3::Zero();
  int k = 0;
  for (int i = 0; i < a.n; ++i) {
    if (h[i] <= hmin + kFlat) {
      c += a.v[i];
      ++k;
    }
  }
  c /= k;
  const double hc = n.dot(c) - offset;
  SsvResult r;
  r.normal = -n;
  r.distance = hc - ra;
  r.x_a = c - ra * n;
  r.x_b = c - hc * n;
  return r;
}

}  // namespace tauguard::collision
