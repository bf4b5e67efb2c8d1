#include "services/fit/volume_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace tauguard::fit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

using Mat3 = Eigen::Matrix3d;
using Vec2 = Eigen::Vector2d;

double steinerVolume(double hu, double hv, double r) {
  const double area = 4.0 * hu * hv, perimeter = 4.0 * (hu + hv);
  return 2.0 * area * r + 0.5 * kPi * perimeter * r * r + 4.0 / 3.0 * kPi * r * r * r;
}

/// Smallest circle enclosing 2-D points (Welzl's incremental algorithm, expected O(n)).
struct Circle {
  Vec2 c = Vec2::Zero();
  double r = 0.0;
  bool contains(const Vec2& p) const { return (p - c).norm() <= r * (1 + 1e-12) + 1e-15; }
};
Circle circleOf2(const Vec2& a, const Vec2& b) {
  return {0.5 * (a + b), 0.5 * (a - b).norm()};
}
Circle circleOf3(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-18) {  // collinear: the circle over the two farthest points
    Circle best = circleOf2(a, b);
    for (const Circle& k : {circleOf2(a, c), circleOf2(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Vec2 o(ac.y() * ab2 - ab.y() * ac2, ab.x() * ac2 - ac.x() * ab2);
  const Vec2 center = a + o / d;
  return {center, (center - a).norm()};
}
Circle minimalCircle(std::vector<Vec2> p) {
  std::mt19937 rng(7);
  std::shuffle(p.begin(), p.end(), rng);
  Circle c{p[0], 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (c.contains(p[i])) continue;
    c = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.contains(p[j])) continue;
      c = circleOf2(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.contains(p[k])) c = circleOf3(p[i], p[j], p[k]);
    }
  }
  return c;
}

/// Minimises f over [lo, hi]: a grid, then golden sections around the best grid point.
template <class F>
double minimise1d(F f, double lo, double hi, double& best_x) {
  constexpr int kGrid = 12;
  double best = kInf;
  best_x = lo;
  for (int k = 0; k <= kGrid; ++k) {
    const double x = lo + (hi - lo) * k / kGrid;
    const double y = f(x);
    if (y < best) best = y, best_x = x;
  }
  double a = std::max(lo, best_x - (hi - lo) / kGrid), b = std::min(hi, best_x + (hi - lo) / kGrid);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 20; ++it) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    }
  }
  for (const auto& [x, y] : {std::pair{x1, f1}, std::pair{x2, f2}})
    if (y < best) best = y, best_x = x;
  return best;
}

/// Sets the radius to the largest core distance of the points (plus nothing: inflation later).
void encloseAll(FittedVolume& v, const std::vector<Vec3>& pts) {
  double r = 0.0;
  for (const Vec3& p : pts) r = std::max(r, v.coreDistance(p));
  v.radius = r;
}

/// Capsule with axis R.col(0): the segment's line through the smallest circle of the points
/// projected on the plane orthogonal to the axis, its length the shortest for each radius.
FittedVolume capsuleAlong(const Mat3& R, const std::vector<Vec3>& pts) {
  const Vec3 u = R.col(0).normalized();
  const Vec3 e1 = R.col(1) - R.col(1).dot(u) * u;
  const Vec3 v = e1.normalized(), w = u.cross(v);
  std::vector<Vec2> proj(pts.size());
  std::vector<double> t(pts.size());
  double tlo = kInf, thi = -kInf;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    proj[i] = Vec2(pts[i].dot(v), pts[i].dot(w));
    t[i] = pts[i].dot(u);
    tlo = std::min(tlo, t[i]), thi = std::max(thi, t[i]);
  }
  const Circle c = minimalCircle(proj);
  std::vector<double> rho2(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) rho2[i] = (proj[i] - c.c).squaredNorm();
  auto segment = [&](double r, double& t0, double& t1) {
    t0 = kInf, t1 = -kInf;  // t1 >= t_i - h_i, t0 <= t_i + h_i
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double h = std::sqrt(std::max(0.0, r * r - rho2[i]));
      t1 = std::max(t1, t[i] - h), t0 = std::min(t0, t[i] + h);
    }
  };
  auto vol = [&](double r) {
    double t0, t1;
    segment(r, t0, t1);
    return steinerVolume(std::max(0.0, 0.5 * (t1 - t0)), 0.0, r);
  };
  double r_best;
  minimise1d(vol, c.r, std::max(c.r, 0.5 * (thi - tlo)) + 1e-9, r_best);
  double t0, t1;
  segment(r_best, t0, t1);
  FittedVolume out;
  out.shape = Shape::Capsule;
  out.u = u, out.v = v;
  out.hu = std::max(0.0, 0.5 * (t1 - t0));
  out.center = 0.5 * (t0 + t1) * u + c.c.x() * v + c.c.y() * w;
  encloseAll(out, pts);
  return out;
}

/// Lozenge whose rectangle lies in the plane orthogonal to R.col(2), sides along R.col(0/1).
FittedVolume lozengeIn(const Mat3& R, const std::vector<Vec3>& pts) {
  const Vec3 u = R.col(0), v = R.col(1), w = R.col(2);
  std::vector<Vec3> local(pts.size());
  double wlo = kInf, whi = -kInf, ulo = kInf, uhi = -kInf, vlo = kInf, vhi = -kInf;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    local[i] = Vec3(pts[i].dot(u), pts[i].dot(v), pts[i].dot(w));
    wlo = std::min(wlo, local[i].z()), whi = std::max(whi, local[i].z());
    ulo = std::min(ulo, local[i].x()), uhi = std::max(uhi, local[i].x());
    vlo = std::min(vlo, local[i].y()), vhi = std::max(vhi, local[i].y());
  }
  const double cw = 0.5 * (wlo + whi), rw = 0.5 * (whi - wlo);
  auto make = [&](double r) {
    double u0 = kInf, u1 = -kInf, v0 = kInf, v1 = -kInf;
    for (const Vec3& p : local) {
      const double dz = p.z() - cw;
      const double h = std::sqrt(std::max(0.0, r * r - dz * dz));
      u1 = std::max(u1, p.x() - h), u0 = std::min(u0, p.x() + h);
      v1 = std::max(v1, p.y() - h), v0 = std::min(v0, p.y() + h);
    }
    FittedVolume out;
    out.shape = Shape::Lozenge;
    out.u = u, out.v = v;
    out.hu = std::max(0.0, 0.5 * (u1 - u0)), out.hv = std::max(0.0, 0.5 * (v1 - v0));
    out.center = 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v + cw * w;
    encloseAll(out, pts);
    return out;
  };
  double r_best;
  minimise1d([&](double r) { return make(r).volume(); }, rw,
             std::max(rw, 0.5 * std::max(uhi - ulo, vhi - vlo)) + 1e-9, r_best);
  return make(r_best);
}

FittedVolume sphereAround(const std::vector<Vec3>& pts) {
  // Badoiu-Clarkson iterations towards the smallest enclosing sphere; the radius then encloses.
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  for (int it = 1; it <= 2000; ++it) {
    std::size_t far = 0;
    double d = -1;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double di = (pts[i] - c).squaredNorm();
      if (di > d) d = di, far = i;
    }
    c += (pts[far] - c) / (it + 1.0);
  }
  FittedVolume out;
  out.shape = Shape::Sphere;
  out.center = c;
  encloseAll(out, pts);
  return out;
}

Mat3 rotation(const Vec3& axis_angle) {
  const double a = axis_angle.norm();
  if (a < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(a, axis_angle / a).toRotationMatrix();
}

/// Orthonormal frame with R.col(2) (or col(0)) = d.
Mat3 frameWithAxis(const Vec3& d, int column) {
  const Vec3 a = d.normalized();
  const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 b = a.cross(helper).normalized(), c = a.cross(b);
  Mat3 R;
  if (column == 0)
    R << a, b, c;
  else
    R << b, c, a;
  return R;
}

/// Principal axes of the points (columns, largest variance first).
Mat3 principalAxes(const std::vector<Vec3>& pts) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Mat3 C = Mat3::Zero();
  for (const Vec3& p : pts) C += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(C);
  Mat3 R;
  R << es.eigenvectors().col(2), es.eigenvectors().col(1), es.eigenvectors().col(0);
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  return R;
}

/// Directions spread over a hemisphere (Fibonacci lattice).
std::vector<Vec3> hemisphere(int n) {
  std::vector<Vec3> out;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n;  // (0, 1]
    const double r = std::sqrt(1 - z * z);
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

/// Best volume of a shape family over core orientations: candidate frames, then a pattern
/// search of small rotations around the best ones.
template <class Make>
FittedVolume searchOrientation(const std::vector<Mat3>& starts, Make make, bool quick) {
  std::vector<std::pair<double, Mat3>> scored;
  for (const Mat3& R : starts) scored.emplace_back(make(R).volume(), R);
  std::sort(scored.begin(), scored.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  FittedVolume best = make(scored.front().second);
  double best_v = best.volume();
  for (std::size_t s = 0; s < std::min<std::size_t>(quick ? 1 : 3, scored.size()); ++s) {
    Mat3 R = scored[s].second;
    double v = scored[s].first;
    for (double step = 0.1; step > (quick ? 2e-2 : 2e-3); step *= 0.5) {
      bool improved = true;
      while (improved) {
        improved = false;
        for (int axis = 0; axis < 3; ++axis) {
          for (double sign : {-1.0, 1.0}) {
            const Mat3 Rt = R * rotation(sign * step * Vec3::Unit(axis));
            const double vt = make(Rt).volume();
            if (vt < v - 1e-15) R = Rt, v = vt, improved = true;
          }
        }
      }
    }
    if (v < best_v) best = make(R), best_v = v;
  }
  return best;
}

/// \p quick: a coarser orientation search, to rank the cuts of a split (the chosen cut is then
/// fitted in full).
FittedVolume fitOne(const std::vector<Vec3>& pts, const FitOptions& o, bool quick = false) {
  const Mat3 P = principalAxes(pts);
  // Candidates, compared by volume weighted for their cost at query time: a sphere (no
  // orientation, unique closest points) is taken within 2 % of the best, a lozenge (a rectangle
  // core: its pairs cost more than a segment's) only when 10 % smaller.
  constexpr double kSphereWeight = 1.0 / 1.02, kLozengeWeight = 1.0 / 0.9;
  FittedVolume best;
  double best_cost = kInf;
  auto consider = [&](const FittedVolume& v, double weight) {
    if (v.volume() * weight < best_cost) best = v, best_cost = v.volume() * weight;
  };
  FittedVolume capsule;
  bool have_capsule = false;
  if (o.allow_capsule) {
    std::vector<Mat3> starts{P, frameWithAxis(P.col(1), 0), frameWithAxis(P.col(2), 0)};
    for (const Vec3& d : hemisphere(quick ? 12 : 48)) starts.push_back(frameWithAxis(d, 0));
    capsule = searchOrientation(
        starts, [&](const Mat3& R) { return capsuleAlong(R, pts); }, quick);
    have_capsule = true;
    consider(capsule, 1.0);
  }
  if (o.allow_lozenge) {
    std::vector<Mat3> starts{P};
    for (const Vec3& d : hemisphere(quick ? 8 : 24)) {
      const Mat3 F = frameWithAxis(d, 2);
      for (int k = 0; k < 3; ++k) starts.push_back(F * rotation(Vec3(0, 0, kPi / 6 * k)));
    }
    consider(searchOrientation(
                 starts, [&](const Mat3& R) { return lozengeIn(R, pts); }, quick),
             kLozengeWeight);
  }
  if (o.allow_sphere) {
    FittedVolume sphere = sphereAround(pts);
    if (have_capsule) {  // a capsule with a short core: the sphere about its centre may be smaller
      FittedVolume around = sphere;
      around.center = capsule.center;
      encloseAll(around, pts);
      if (around.volume() < sphere.volume()) sphere = around;
    }
    consider(sphere, kSphereWeight);
  }
  return best;
}

using Triangle = std::array<Vec3, 3>;

/// The triangles of a surface clipped to the side \p side of the plane n.x = s (Sutherland-
/// Hodgman, fan-triangulated): the part of the surface on that side, its edge on the plane
/// included, so that volumes enclosing the parts of a closed surface enclose the whole solid.
std::vector<Triangle> clipSurface(const std::vector<Triangle>& tris, const Vec3& n, double s,
                                  double side) {
  std::vector<Triangle> out;
  std::vector<Vec3> poly;
  for (const Triangle& t : tris) {
    poly.clear();
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = t[k];
      const Vec3& b = t[(k + 1) % 3];
      const double da = side * (a.dot(n) - s), db = side * (b.dot(n) - s);
      if (da >= 0) poly.push_back(a);
      if ((da >= 0) != (db >= 0)) poly.push_back(a + (b - a) * (da / (da - db)));
    }
    for (std::size_t k = 2; k < poly.size(); ++k) out.push_back({poly[0], poly[k - 1], poly[k]});
  }
  return out;
}

std::vector<Vec3> surfacePoints(const std::vector<Triangle>& tris) {
  std::vector<Vec3> pts;
  for (const Triangle& t : tris) pts.insert(pts.end(), t.begin(), t.end());
  return pts;
}

struct Part {
  std::vector<Triangle> surface;
  ConvexHull hull;
  FittedVolume volume;
};

}  // namespace

const char* shapeName(Shape s) {
  switch (s) {
    case Shape::Sphere:
      return "sphere";
    case Shape::Capsule:
      return "capsule";
    case Shape::Lozenge:
      return "lozenge";
  }
  return "?";
}

double FittedVolume::coreDistance(const Vec3& p) const {
  const Vec3 d = p - center;
  const double a = std::clamp(d.dot(u), -hu, hu), b = std::clamp(d.dot(v), -hv, hv);
  return (d - a * u - b * v).norm();
}

double FittedVolume::volume() const {
  return steinerVolume(hu, hv, radius);
}

std::vector<Vec3> FittedVolume::corners() const {
  return {center - hu * u - hv * v, center + hu * u - hv * v, center + hu * u + hv * v,
          center - hu * u + hv * v};
}

double unionVolume(const std::vector<FittedVolume>& volumes, int cells_per_axis) {
  if (volumes.empty()) return 0.0;
  if (cells_per_axis < 1) throw std::invalid_argument("unionVolume: cells_per_axis must be >= 1");
  // Each volume's axis-aligned bounding box: the core's extent plus the radius.
  auto halfBox = [](const FittedVolume& v) -> Vec3 {
    return (v.hu * v.u.cwiseAbs() + v.hv * v.v.cwiseAbs()).array() + v.radius;
  };
  Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
  for (const FittedVolume& v : volumes) {
    lo = lo.cwiseMin(v.center - halfBox(v));
    hi = hi.cwiseMax(v.center + halfBox(v));
  }
  const double h = (hi - lo).maxCoeff() / cells_per_axis;
  if (!(h > 0)) return 0.0;
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a)
    dims[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h)));
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2], 0);
  for (const FittedVolume& v : volumes) {
    // The cells whose centres lo + (i + 1/2) h lie in this volume's box.
    std::array<int, 3> first{}, last{};
    const Vec3 vlo = v.center - halfBox(v), vhi = v.center + halfBox(v);
    for (int a = 0; a < 3; ++a) {
      first[a] = std::max(0, static_cast<int>(std::ceil((vlo[a] - lo[a]) / h - 0.5)));
      last[a] = std::min(dims[a] - 1, static_cast<int>(std::floor((vhi[a] - lo[a]) / h - 0.5)));
    }
    const double r2 = v.radius * v.radius;
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int i = first[0]; i <= last[0]; ++i) {
          std::uint8_t& cell = inside[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i];
          if (cell) continue;
          const Vec3 d = lo + h * Vec3(i + 0.5, j + 0.5, k + 0.5) - v.center;
          const double a = std::clamp(d.dot(v.u), -v.hu, v.hu);
          const double b = std::clamp(d.dot(v.v), -v.hv, v.hv);
          if ((d - a * v.u - b * v.v).squaredNorm() <= r2) cell = 1;
        }
  }
  const auto n = static_cast<double>(std::count(inside.begin(), inside.end(), 1));
  return n * h * h * h;
}

double worstMargin(const std::vector<FittedVolume>& volumes, const std::vector<Vec3>& points) {
  double worst = kInf;
  for (const Vec3& p : points) {
    double m = -kInf;
    for (const FittedVolume& v : volumes) m = std::max(m, v.radius - v.coreDistance(p));
    worst = std::min(worst, m);
  }
  return worst;
}

LinkFit fitVolumes(const std::vector<Vec3>& points, const FitOptions& o) {
  return fitVolumes(points, {}, o);
}

LinkFit fitVolumes(const std::vector<Vec3>& points, const std::vector<Eigen::Vector3i>& triangles,
                   const FitOptions& o) {
  if (points.empty()) throw std::invalid_argument("fitVolumes: no point to enclose");
  if (!(o.inflation >= 0)) throw std::invalid_argument("fitVolumes: inflation must be >= 0");
  if (o.max_volumes < 1) throw std::invalid_argument("fitVolumes: max_volumes must be >= 1");
  if (!o.allow_sphere && !o.allow_capsule && !o.allow_lozenge)
    throw std::invalid_argument("fitVolumes: no shape allowed");
  LinkFit fit;
  fit.points = static_cast<int>(points.size());
  std::vector<Part> parts(1);
  parts[0].hull = convexHull(points);
  fit.hull_volume = parts[0].hull.volume;
  // The surface that splits cut: the mesh's triangles, or the hull's (points without a mesh).
  const bool own = !triangles.empty();
  const std::vector<Vec3>& tv = own ? points : parts[0].hull.vertices;
  for (const Eigen::Vector3i& t : own ? triangles : parts[0].hull.triangles) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= static_cast<int>(tv.size()))
        throw std::invalid_argument("fitVolumes: triangle index out of range");
    parts[0].surface.push_back({tv[t[0]], tv[t[1]], tv[t[2]]});
  }
  parts[0].volume = fitOne(parts[0].hull.vertices, o);
  // The union of the parts' volumes with part i replaced by a and b (the split's candidates are
  // ranked on a coarse grid; overlaps near a cut count once).
  auto unionWith = [&](std::size_t i, const FittedVolume* a, const FittedVolume* b, int cells) {
    std::vector<FittedVolume> vs;
    for (std::size_t k = 0; k < parts.size(); ++k)
      if (k != i) vs.push_back(parts[k].volume);
    if (a)
      vs.push_back(*a), vs.push_back(*b);
    else
      vs.push_back(parts[i].volume);
    return unionVolume(vs, cells);
  };
  constexpr int kSearchCells = 48, kAcceptCells = 96;
  // Greedy splits: cut the part whose best cut (across one of its principal axes) saves most.
  while (static_cast<int>(parts.size()) < o.max_volumes) {
    const double total = unionWith(0, nullptr, nullptr, kSearchCells);
    double best_gain = 0.0;
    int best_part = -1;
    Part best_a, best_b;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const ConvexHull& h = parts[i].hull;
      if (h.triangles.empty()) continue;  // flat: nothing to cut
      const Mat3 axes = principalAxes(h.vertices);
      for (int axis = 0; axis < 3; ++axis) {  // cuts across each principal axis
        const Vec3 n = axes.col(axis);
        double lo = kInf, hi = -kInf;
        for (const Vec3& p : h.vertices) lo = std::min(lo, p.dot(n)), hi = std::max(hi, p.dot(n));
        for (double f : {0.3, 0.4, 0.5, 0.6, 0.7}) {
          const double s = lo + f * (hi - lo);
          Part a, b;
          a.surface = clipSurface(parts[i].surface, n, s, -1.0);
          b.surface = clipSurface(parts[i].surface, n, s, +1.0);
          if (a.surface.empty() || b.surface.empty()) continue;
          a.hull = convexHull(surfacePoints(a.surface));
          b.hull = convexHull(surfacePoints(b.surface));
          a.volume = fitOne(a.hull.vertices, o, true);
          b.volume = fitOne(b.hull.vertices, o, true);
          const double gain = total - unionWith(i, &a.volume, &b.volume, kSearchCells);
          if (gain > best_gain)
            best_gain = gain, best_part = static_cast<int>(i), best_a = a, best_b = b;
        }
      }
    }
    if (best_part < 0 || best_gain < o.split_gain * total) break;
    // The chosen cut, fitted in full (kept only if it still saves enough).
    best_a.volume = fitOne(best_a.hull.vertices, o);
    best_b.volume = fitOne(best_b.hull.vertices, o);
    const auto bp = static_cast<std::size_t>(best_part);
    const double before = unionWith(bp, nullptr, nullptr, kAcceptCells);
    if (before - unionWith(bp, &best_a.volume, &best_b.volume, kAcceptCells) <
        o.split_gain * before)
      break;
    parts[bp] = best_a;
    parts.push_back(best_b);
  }
  for (Part& p : parts) {
    p.volume.radius += o.inflation;
    fit.volumes.push_back(p.volume);
    fit.volume_sum += p.volume.volume();
  }
  fit.volume = fit.volumes.size() == 1 ? fit.volume_sum : unionVolume(fit.volumes);
  fit.excess = fit.hull_volume > 0 ? fit.volume / fit.hull_volume - 1.0 : kInf;
  fit.worst_margin = worstMargin(fit.volumes, points);
  return fit;
}

}  // namespace tauguard::fit
