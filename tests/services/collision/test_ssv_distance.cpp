// Closed-form swept-sphere distances against FCL 0.7, degenerate, touching and penetrating
// cases, and continuity of the points of parallel volumes sliding along each other.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <limits>
#include <random>

#include "services/collision/geometry/ssv_distance.hpp"
#include "services/collision/geometry/volume.hpp"

namespace tc = tauguard::collision;
using tc::Vec3;

namespace {

constexpr int kPairsPerCombination = 10000;

struct Rng {
  std::mt19937_64 gen{12345};
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  Vec3 point(double half) {
    return {uniform(-half, half), uniform(-half, half), uniform(-half, half)};
  }
};

/// A random rectangle core (corners in order) about \p centre: random axes, sides 2-30 cm.
tc::SsvCore randomRectangle(Rng& rng, const Vec3& centre) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  const double hx = rng.uniform(0.01, 0.15), hy = rng.uniform(0.01, 0.15);
  tc::SsvCore c;
  c.n = 4;
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) c.v[i] = centre + sx[i] * hx * R.col(0) + sy[i] * hy * R.col(1);
  return c;
}

tc::SsvCore randomCore(Rng& rng, int n, const Vec3& centre) {
  if (n == 4) return randomRectangle(rng, centre + rng.point(0.05));
  tc::SsvCore c;
  c.n = n;
  for (int i = 0; i < n; ++i) c.v[i] = centre + rng.point(0.15);
  return c;
}

/// Reference through FCL 0.7: spheres and capsules as fcl::Sphere / fcl::Capsule (FCL's closed
/// forms); any pair with a triangle or a rectangle by FCL's exact triangle-triangle distance
/// (fcl::detail::TriangleDistance, PQP), a point or a segment given as a degenerate triangle, a
/// rectangle as its two halves (the closest of the pairs of halves), radii subtracted afterwards.
struct Reference {
  double distance;
  Vec3 x_a, x_b;
};

fcl::Transform3d capsuleFrame(const tc::SsvCore& c, double& L) {
  const Vec3 d = c.v[1] - c.v[0];
  L = d.norm();
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.translation() = 0.5 * (c.v[0] + c.v[1]);
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / L).toRotationMatrix();
  return T;
}

Reference fclReference(const tc::SsvCore& a, double ra, const tc::SsvCore& b, double rb,
                       bool signed_distance = false) {
  Reference ref{};
  if (a.n < 3 && b.n < 3) {
    std::shared_ptr<fcl::CollisionGeometryd> ga, gb;
    fcl::Transform3d Ta = fcl::Transform3d::Identity(), Tb = fcl::Transform3d::Identity();
    double L = 0.0;
    if (a.n == 1) {
      ga = std::make_shared<fcl::Sphered>(ra);
      Ta.translation() = a.v[0];
    } else {
      Ta = capsuleFrame(a, L);
      ga = std::make_shared<fcl::Capsuled>(ra, L);
    }
    if (b.n == 1) {
      gb = std::make_shared<fcl::Sphered>(rb);
      Tb.translation() = b.v[0];
    } else {
      Tb = capsuleFrame(b, L);
      gb = std::make_shared<fcl::Capsuled>(rb, L);
    }
    fcl::DistanceRequestd req(true, signed_distance);
    req.distance_tolerance = 1e-12;
    fcl::DistanceResultd res;
    fcl::distance(ga.get(), Ta, gb.get(), Tb, req, res);
    ref.distance = res.min_distance;
    ref.x_a = res.nearest_points[0];
    ref.x_b = res.nearest_points[1];
    return ref;
  }
  Vec3 T1[2][3], T2[2][3];
  const int n1 = tc::coreTriangles(a, T1), n2 = tc::coreTriangles(b, T2);
  Vec3 P = Vec3::Zero(), Q = Vec3::Zero();
  double dc = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) {
      Vec3 p, q;
      const double d = fcl::detail::TriangleDistance<double>::triDistance(T1[i], T2[j], p, q);
      if (d < dc) {
        dc = d;
        P = p;
        Q = q;
      }
    }
  const Vec3 e = (Q - P) / dc;
  ref.distance = dc - ra - rb;
  ref.x_a = P + ra * e;
  ref.x_b = Q - rb * e;
  return ref;
}

const char* coreName(int n) {
  return n == 1 ? "sphere" : (n == 2 ? "capsule" : (n == 3 ? "swept_triangle" : "lozenge"));
}

}  // namespace

// Every combination of sphere / capsule / swept triangle / lozenge, 10 000 random separated
// pairs each: distance to 1e-9, points to 1e-6 (random pairs have unique closest points almost
// surely).
TEST(SsvDistance, MatchesFclOnRandomPairsOfEveryCombination) {
  Rng rng;
  for (int na = 1; na <= 4; ++na) {
    for (int nb = na; nb <= 4; ++nb) {
      int checked = 0, attempts = 0;
      double worst_d = 0.0, worst_p = 0.0;
      while (checked < kPairsPerCombination && attempts < 20 * kPairsPerCombination) {
        ++attempts;
        const tc::SsvCore a = randomCore(rng, na, Vec3::Zero());
        const tc::SsvCore b = randomCore(rng, nb, rng.point(0.3));
        // Radii, including exact zeros (degenerate "volumes" of zero thickness).
        const double ra = (attempts % 7 == 0) ? 0.0 : rng.uniform(0.0, 0.05);
        const double rb = (attempts % 11 == 0) ? 0.0 : rng.uniform(0.0, 0.05);
        const Reference ref = fclReference(a, ra, b, rb);
        if (ref.distance < 1e-4) continue;  // separated pairs only (penetration tested below)
        const tc::SsvResult r = tc::ssvDistance(a, ra, b, rb);
        worst_d = std::max(worst_d, std::abs(r.distance - ref.distance));
        worst_p = std::max({worst_p, (r.x_a - ref.x_a).norm(), (r.x_b - ref.x_b).norm()});
        ASSERT_NEAR(r.distance, ref.distance, 1e-9)
            << coreName(na) << "-" << coreName(nb) << " pair " << checked;
        ASSERT_LT((r.x_a - ref.x_a).norm(), 1e-6)
            << coreName(na) << "-" << coreName(nb) << " pair " << checked;
        ASSERT_LT((r.x_b - ref.x_b).norm(), 1e-6)
            << coreName(na) << "-" << coreName(nb) << " pair " << checked;
        // Conventions: unit normal, x_b - x_a = d e.
        ASSERT_NEAR(r.normal.norm(), 1.0, 1e-12);
        ASSERT_LT((r.x_b - r.x_a - r.distance * r.normal).norm(), 1e-12);
        ++checked;
      }
      EXPECT_EQ(checked, kPairsPerCombination) << coreName(na) << "-" << coreName(nb);
      RecordProperty(std::string(coreName(na)) + "_" + coreName(nb) + "_worst_distance_error",
                     std::to_string(worst_d));
      std::printf("%s-%s: %d pairs, max |d - d_fcl| = %.2e m, max point error = %.2e m\n",
                  coreName(na), coreName(nb), checked, worst_d, worst_p);
    }
  }
}

// The same pairs through the volume layer against fcl::distance on the same volumes (FCL
// shapes built by makeFclVolume), to check frames and the swept-triangle radius handling.
TEST(SsvDistance, VolumeLayerMatchesFclVolumeLayer) {
  Rng rng;
  const tc::VolumeType types[4] = {tc::VolumeType::Sphere, tc::VolumeType::Capsule,
                                   tc::VolumeType::SweptTriangle, tc::VolumeType::Lozenge};
  const int vertices[4] = {1, 2, 3, 4};
  for (int ia = 0; ia < 4; ++ia) {
    for (int ib = 0; ib < 2; ++ib) {  // FCL lacks closed forms for triangle-triangle with radius
      for (int k = 0; k < 200; ++k) {
        tc::Volume va, vb;
        va.type = types[ia];
        vb.type = types[ib];
        va.core = randomCore(rng, vertices[ia], Vec3::Zero());
        vb.core = randomCore(rng, vertices[ib], Vec3::Zero());
        va.radius = rng.uniform(0.0, 0.05);
        vb.radius = rng.uniform(0.01, 0.05);
        va.finalize();
        vb.finalize();
        tc::SE3 Xa, Xb;
        Xa.R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
        Xb.R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
        Xb.p = rng.point(0.4);
        tc::PlacedVolume pa, pb;
        tc::placeVolume(va, Xa, pa);
        tc::placeVolume(vb, Xb, pb);
        const tc::SsvResult r = tc::volumeDistance(va, pa, vb, pb);
        if (r.distance < 1e-3) continue;
        const tc::SsvResult f =
            tc::fclVolumeDistance(pa, tc::makeFclVolume(va), pb, tc::makeFclVolume(vb));
        // Capsule/sphere vs triangle go through FCL's GJK: its tolerance, not ours, limits this.
        // Triangle or rectangle vs sphere/capsule: FCL runs GJK (tolerance-limited).
        const bool gjk = (ia >= 2);
        const double tol = gjk ? 1e-6 : 1e-9;
        ASSERT_NEAR(r.distance, f.distance, tol)
            << tc::volumeTypeName(va.type) << "-" << tc::volumeTypeName(vb.type);
        ASSERT_LT((r.x_a - f.x_a).norm(), gjk ? 1e-3 : 1e-6);
        ASSERT_LT((r.x_b - f.x_b).norm(), gjk ? 1e-3 : 1e-6)
            << ia << ib << " d=" << r.distance << " " << f.distance;
      }
    }
  }
}

TEST(SsvDistance, TouchingAndPenetratingSpheresAndCapsules) {
  tc::SsvCore a, b;
  a.n = 2;
  a.v[0] = Vec3(0, 0, 0);
  a.v[1] = Vec3(1, 0, 0);
  b.n = 2;
  b.v[0] = Vec3(0.5, -1, 0.15);
  b.v[1] = Vec3(0.5, 1, 0.15);
  // Touching: 0.15 = 0.1 + 0.05.
  tc::SsvResult r = tc::ssvDistance(a, 0.1, b, 0.05);
  EXPECT_NEAR(r.distance, 0.0, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vec3::UnitZ()));
  EXPECT_LT((r.x_a - Vec3(0.5, 0, 0.1)).norm(), 1e-15);
  EXPECT_LT((r.x_b - r.x_a).norm(), 1e-15);
  // Penetrating by 5 cm: d < 0, the normal keeps pointing from a to b (continuous through 0).
  r = tc::ssvDistance(a, 0.15, b, 0.05);
  EXPECT_NEAR(r.distance, -0.05, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vec3::UnitZ()));
  EXPECT_LT((r.x_b - r.x_a - r.distance * r.normal).norm(), 1e-15);
  // Against FCL's signed capsule-capsule distance.
  const Reference ref = fclReference(a, 0.15, b, 0.05, true);
  EXPECT_NEAR(r.distance, ref.distance, 1e-9);
  // Cores crossing (deep penetration): d = -(ra + rb), normal = the cores' common normal a -> b.
  b.v[0].z() = 0.0;
  b.v[1].z() = 0.0;
  b.v[1].x() = 0.5 + 1e-3;  // slightly skew so the cores cross at one point
  r = tc::ssvDistance(a, 0.1, b, 0.05);
  EXPECT_NEAR(r.distance, -0.15, 1e-15);
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(r.normal.z()), 1.0, 1e-12);
  // Sphere inside a sphere.
  tc::SsvCore p, q;
  q.v[0] = Vec3(0.01, 0, 0);
  r = tc::ssvDistance(p, 0.1, q, 0.1);
  EXPECT_NEAR(r.distance, -0.19, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(Vec3::UnitX()));
  // Concentric spheres: normal defined (+z fallback), d = -(ra + rb).
  r = tc::ssvDistance(p, 0.1, p, 0.2);
  EXPECT_NEAR(r.distance, -0.3, 1e-15);
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-15);
}

TEST(SsvDistance, DegenerateVolumes) {
  // Zero-length capsule = sphere; zero-radius capsule = segment; collapsed triangle = segment.
  tc::SsvCore s, c, t;
  s.v[0] = Vec3(0.3, 0.2, 0.1);
  c.n = 2;
  c.v[0] = c.v[1] = Vec3(0.3, 0.2, 0.1);
  t.n = 3;
  t.v[0] = Vec3(1, 0, 0);
  t.v[1] = Vec3(1, 1, 0);
  t.v[2] = Vec3(1, 0.5, 0);  // collinear
  tc::SsvCore seg;
  seg.n = 2;
  seg.v[0] = t.v[0];
  seg.v[1] = t.v[1];
  for (const tc::SsvCore* other : {&t, &seg}) {
    const tc::SsvResult r1 = tc::ssvDistance(s, 0.05, *other, 0.0);
    const tc::SsvResult r2 = tc::ssvDistance(c, 0.05, *other, 0.0);
    EXPECT_NEAR(r1.distance, r2.distance, 1e-15);
    EXPECT_LT((r1.x_a - r2.x_a).norm(), 1e-15);
    EXPECT_NEAR(r1.distance, Vec3(0.7, 0.0, 0.1).norm() - 0.05, 1e-12);
  }
  // Point on a zero-radius segment: distance 0, finite normal.
  tc::SsvCore on;
  on.v[0] = Vec3(1, 0.25, 0);
  const tc::SsvResult r = tc::ssvDistance(on, 0.0, seg, 0.0);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_TRUE(r.normal.allFinite());
  // Triangle-triangle with a collapsed triangle agrees with segment-triangle.
  tc::SsvCore tri;
  tri.n = 3;
  tri.v[0] = Vec3(0, 0, 0.3);
  tri.v[1] = Vec3(1.2, 0, 0.3);
  tri.v[2] = Vec3(0, 1.2, 0.5);
  EXPECT_NEAR(tc::ssvDistance(t, 0.01, tri, 0.02).distance,
              tc::ssvDistance(seg, 0.01, tri, 0.02).distance, 1e-12);
  // Segment crossing a triangle: core distance 0, normal = triangle normal oriented a -> b.
  tc::SsvCore cross;
  cross.n = 2;
  cross.v[0] = Vec3(0.2, 0.2, -0.5);
  cross.v[1] = Vec3(0.2, 0.2, 1.5);
  const tc::SsvResult rc = tc::ssvDistance(cross, 0.01, tri, 0.02);
  EXPECT_NEAR(rc.distance, -0.03, 1e-15);
  EXPECT_NEAR(rc.normal.norm(), 1.0, 1e-12);
}

// Parallel capsules sliding past each other: the reported points are the middle of the
// overlap and move continuously (and linearly) with the slide, also at the ends of the overlap.
TEST(SsvDistance, ParallelCapsulesSlidingHaveContinuousPoints) {
  tc::SsvCore a, b;
  a.n = b.n = 2;
  a.v[0] = Vec3(0, 0, 0);
  a.v[1] = Vec3(0.4, 0, 0);
  Vec3 prev_a, prev_b;
  double max_step = 0.0;
  const int steps = 2000;
  const double ds = 1.2 / steps;
  for (int k = 0; k <= steps; ++k) {
    const double s = -0.4 + k * ds;  // b slides from fully left, through, to fully right
    b.v[0] = Vec3(s, 0.1, 0.0);
    b.v[1] = Vec3(s + 0.3, 0.1, 0.0);
    const tc::SsvResult r = tc::ssvDistance(a, 0.02, b, 0.03);
    ASSERT_NEAR(r.distance, (s > 0.4 || s + 0.3 < 0.0) ? 0.0 : 0.05, 0.5);
    if (s + 0.3 >= 0.0 && s <= 0.4) {
      const double mid = 0.5 * (std::max(0.0, s) + std::min(0.4, s + 0.3));
      EXPECT_NEAR(r.x_a.x(), mid, 1e-12);
      EXPECT_NEAR(r.x_b.x(), mid, 1e-12);
      EXPECT_NEAR(r.distance, 0.05, 1e-12);
    }
    if (k > 0) max_step = std::max({max_step, (r.x_a - prev_a).norm(), (r.x_b - prev_b).norm()});
    prev_a = r.x_a;
    prev_b = r.x_b;
  }
  // Points never move faster than the slide itself (Lipschitz 1 per endpoint of the overlap).
  EXPECT_LE(max_step, ds * (1.0 + 1e-9));
  // Anti-parallel direction gives the same points.
  std::swap(b.v[0], b.v[1]);
  b.v[0] = Vec3(0.3, 0.1, 0.0);
  b.v[1] = Vec3(0.0, 0.1, 0.0);
  const tc::SsvResult r = tc::ssvDistance(a, 0.02, b, 0.03);
  EXPECT_NEAR(r.x_a.x(), 0.15, 1e-12);
}

TEST(SsvDistance, ParallelSegmentOverTriangleAndParallelTriangles) {
  tc::SsvCore tri;
  tri.n = 3;
  tri.v[0] = Vec3(0, 0, 0);
  tri.v[1] = Vec3(1, 0, 0);
  tri.v[2] = Vec3(0, 1, 0);
  tc::SsvCore seg;
  seg.n = 2;
  double max_step = 0.0;
  Vec3 prev;
  for (int k = 0; k <= 1000; ++k) {
    const double s = -0.6 + 1.2 * k / 1000.0;
    seg.v[0] = Vec3(s, 0.2, 0.1);
    seg.v[1] = Vec3(s + 0.5, 0.2, 0.1);
    const tc::SsvResult r = tc::ssvDistance(seg, 0.01, tri, 0.01);
    if (s > -0.5 && s < 0.8) {
      EXPECT_NEAR(r.distance, 0.08, 1e-12);
      const double mid = 0.5 * (std::max(0.0, s) + std::min(0.8, s + 0.5));
      EXPECT_NEAR(r.x_a.x(), mid, 1e-9) << s;
    }
    if (k > 0 && s > -0.5 && s < 0.8) max_step = std::max(max_step, (r.x_a - prev).norm());
    prev = r.x_a;
  }
  EXPECT_LT(max_step, 1.2 / 1000.0 * 1.01);
  // Parallel triangles: centroid of the overlap polygon.
  tc::SsvCore top = tri;
  for (Vec3& v : top.v) v += Vec3(0.5, 0.0, 0.2);  // overlap: triangle (0.5,0),(1,0),(0.5,0.5)
  const tc::SsvResult r = tc::ssvDistance(top, 0.0, tri, 0.0);
  EXPECT_NEAR(r.distance, 0.2, 1e-12);
  EXPECT_LT((r.x_b - Vec3(2.0 / 3.0, 1.0 / 6.0, 0.0)).norm(), 1e-12);
}

// The rectangle closed forms (point, segment, triangle and rectangle against a rectangle core)
// against the rectangle as its two triangles (coreDistance per pair of halves, the closest): on
// random cores around random rectangles, including segments crossing it, parallel to it, above
// it and beyond one side or a corner, triangles and rectangles tilted against it and parallel to
// it. The distance agrees to rounding; the witness points are on their cores and as far apart as
// the distance (closest points may differ where they are not unique: parallel cores).
TEST(SsvDistance, RectangleClosedFormsEqualTheirTwoTriangles) {
  std::mt19937_64 gen(1414);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.03, 0.4);
  double worst = 0, worst_on = 0;
  int compared[5] = {0, 0, 0, 0, 0}, parallel = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    const Vec3 centre(u(gen), u(gen), u(gen)), ex = R.col(0), ey = R.col(1), ez = R.col(2);
    const double hx = s(gen), hy = s(gen);
    tc::SsvCore b;
    b.n = 4;
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) b.v[i] = centre + sx[i] * hx * ex + sy[i] * hy * ey;
    tc::SsvCore a;
    a.n = 1 + trial % 4;
    // In the rectangle's frame: some flat (parallel), some crossing, some beyond a side (+x;
    // -y) or a corner (-x, +y).
    const double shift_x = trial % 7 == 0 ? 2.0 : (trial % 7 == 3 ? -2.0 : 0.0);
    const double shift_y = trial % 7 == 3 ? 2.0 : (trial % 7 == 5 ? -2.0 : 0.0);
    const bool flat = trial % 5 == 0;
    if (a.n == 4) {
      // A rectangle: its centre placed as the other cores' vertices, tilted or (flat) parallel.
      const double z = flat ? 0.1 : 0.3 * u(gen);
      const Vec3 c =
          centre + (1.5 * u(gen) + shift_x) * hx * ex + (1.5 * u(gen) + shift_y) * hy * ey + z * ez;
      const Eigen::Matrix3d Q =
          flat ? Eigen::Matrix3d(R * Eigen::AngleAxisd(3.0 * u(gen), Vec3::UnitZ()))
               : Eigen::Matrix3d(Eigen::Quaterniond::UnitRandom().toRotationMatrix());
      const double ax = s(gen), ay = s(gen);
      for (int i = 0; i < 4; ++i) a.v[i] = c + sx[i] * ax * Q.col(0) + sy[i] * ay * Q.col(1);
    } else {
      for (int j = 0; j < a.n; ++j) {
        const double x = (1.5 * u(gen) + shift_x) * hx, y = (1.5 * u(gen) + shift_y) * hy;
        const double z = flat ? 0.1 : 0.3 * u(gen);
        a.v[j] = centre + x * ex + y * ey + z * ez;
      }
    }
    const tc::CoreClosest c = tc::coreDistance(a, b);
    Vec3 ta[2][3], tb[2][3];
    const int na = tc::coreTriangles(a, ta), nb = tc::coreTriangles(b, tb);
    double ref = std::numeric_limits<double>::infinity();
    for (int i = 0; i < na; ++i)
      for (int j = 0; j < nb; ++j) {
        tc::SsvCore x, y;
        x.n = a.n == 4 ? 3 : a.n;
        y.n = 3;
        for (int k = 0; k < 3; ++k) {
          x.v[k] = ta[i][k];
          y.v[k] = tb[j][k];
        }
        ref = std::min(ref, tc::coreDistance(x, y).distance);
      }
    worst = std::max(worst, std::abs(c.distance - ref));
    ASSERT_NEAR(c.distance, ref, 1e-12) << "trial " << trial << ", core of " << a.n;
    // c_b on the rectangle, c_a on the core, |c_b - c_a| = the distance.
    const Vec3 r = c.c_b - centre;
    worst_on = std::max({worst_on, std::abs(ez.dot(r)), std::max(0.0, std::abs(ex.dot(r)) - hx),
                         std::max(0.0, std::abs(ey.dot(r)) - hy),
                         std::abs((c.c_b - c.c_a).norm() - c.distance)});
    tc::SsvCore pa;
    pa.v[0] = c.c_a;
    worst_on = std::max(worst_on, tc::coreDistance(pa, a).distance);
    // The order of the arguments only swaps the points (where they are unique: neither
    // intersecting nor parallel cores).
    const tc::CoreClosest back = tc::coreDistance(b, a);
    ASSERT_NEAR(back.distance, c.distance, 1e-12);
    if (c.distance > 1e-9 && !(flat && a.n >= 2)) {
      ASSERT_LT((back.c_a - c.c_b).norm() + (back.c_b - c.c_a).norm(), 1e-9)
          << "trial " << trial << " core of " << a.n << " flat " << flat << " d " << c.distance;
    }
    ++compared[a.n];
    parallel += flat && a.n >= 2;
  }
  // 1e-10: the centroid of a sliver of overlap (a parallel triangle over a rectangle's corner)
  // can come out some 1e-11 m beside the triangle (clipped points, rounding).
  EXPECT_LE(worst_on, 1e-10);
  for (int n = 1; n <= 4; ++n) EXPECT_GT(compared[n], 1500) << n;
  std::printf(
      "rectangle closed forms vs the two triangles: %d points, %d segments, %d triangles, %d "
      "rectangles (%d of them parallel): max |d - d_ref| %.2e m, witness points off their cores "
      "%.2e m\n",
      compared[1], compared[2], compared[3], compared[4], parallel, worst, worst_on);
}

// Parallel lozenges sliding over each other: the points are the centroid of the overlap of the
// two rectangles (one polygon, not per half), so they move continuously with the slide, and the
// distance is the gap between the planes while they overlap.
TEST(SsvDistance, ParallelLozengesSlidingHaveContinuousPoints) {
  tc::SsvCore a, b;
  a.n = b.n = 4;
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) a.v[i] = Vec3(0.2 * sx[i], 0.1 * sy[i], 0.0);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  Vec3 prev_a, prev_b;
  double max_step = 0.0;
  const int steps = 2000;
  const double ds = 0.8 / steps;
  int overlapping = 0;
  for (int k = 0; k <= steps; ++k) {
    const Vec3 c(-0.4 + k * ds, 0.03, 0.1);
    for (int i = 0; i < 4; ++i) b.v[i] = c + turn * Vec3(0.15 * sx[i], 0.05 * sy[i], 0.0);
    const tc::SsvResult r = tc::ssvDistance(a, 0.02, b, 0.03);
    // Overlapping in projection while |c.x| is well inside both: the gap 0.1 - 0.05.
    if (std::abs(c.x()) < 0.15) {
      EXPECT_NEAR(r.distance, 0.05, 1e-12);
      EXPECT_LT((r.normal - Vec3::UnitZ()).norm(), 1e-12);
      ++overlapping;
    }
    if (k > 0 && std::abs(c.x()) < 0.15)
      max_step = std::max({max_step, (r.x_a - prev_a).norm(), (r.x_b - prev_b).norm()});
    prev_a = r.x_a;
    prev_b = r.x_b;
  }
  EXPECT_GT(overlapping, 500);
  // The overlap's centroid moves continuously, at about the slide's pace (a jump from one half's
  // overlap to the other's would be centimetres; a step is 0.4 mm).
  EXPECT_LE(max_step, 2.0 * ds);
  // The centroid, where the overlap is b itself (b inside a's projection).
  for (int i = 0; i < 4; ++i)
    b.v[i] = Vec3(0.05, 0.0, 0.1) + turn * Vec3(0.1 * sx[i], 0.02 * sy[i], 0.0);
  const tc::SsvResult r = tc::ssvDistance(a, 0.0, b, 0.0);
  EXPECT_LT((r.x_b - Vec3(0.05, 0.0, 0.1)).norm(), 1e-12);
  EXPECT_LT((r.x_a - Vec3(0.05, 0.0, 0.0)).norm(), 1e-12);
}

TEST(SsvDistance, HalfspaceClosedFormAndFcl) {
  tc::SsvCore c;
  c.n = 2;
  c.v[0] = Vec3(0, 0, 0.3);
  c.v[1] = Vec3(0.5, 0, 0.1);
  tc::SsvResult r = tc::ssvHalfspaceDistance(c, 0.05, Vec3::UnitZ(), 0.0);
  EXPECT_NEAR(r.distance, 0.05, 1e-15);
  EXPECT_TRUE(r.normal.isApprox(-Vec3::UnitZ()));
  EXPECT_LT((r.x_b - Vec3(0.5, 0, 0)).norm(), 1e-15);
  // Lying flat on the floor: middle of the segment; penetrating: d < 0.
  c.v[0].z() = 0.02;
  c.v[1].z() = 0.02;
  r = tc::ssvHalfspaceDistance(c, 0.05, Vec3::UnitZ(), 0.0);
  EXPECT_NEAR(r.distance, -0.03, 1e-15);
  EXPECT_LT((r.x_b - Vec3(0.25, 0, 0)).norm(), 1e-15);
  // Against FCL (sphere - halfspace) through the volume layer.
  tc::Volume s, h;
  s.type = tc::VolumeType::Sphere;
  s.radius = 0.1;
  s.finalize();
  h.type = tc::VolumeType::Halfspace;
  h.finalize();
  tc::SE3 Xs, Xh;
  Xs.p = Vec3(0.1, 0.2, 0.35);
  Xh.R = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  tc::PlacedVolume ps, ph;
  tc::placeVolume(s, Xs, ps);
  tc::placeVolume(h, Xh, ph);
  const tc::SsvResult mine = tc::volumeDistance(s, ps, h, ph);
  const tc::SsvResult fcl =
      tc::fclVolumeDistance(ps, tc::makeFclVolume(s), ph, tc::makeFclVolume(h));
  EXPECT_NEAR(mine.distance, fcl.distance, 1e-6);  // FCL: GJK against a 100 m box
  const tc::SsvResult back = tc::volumeDistance(h, ph, s, ps);
  EXPECT_NEAR(back.distance, mine.distance, 1e-15);
  EXPECT_TRUE(back.normal.isApprox(-mine.normal));
}

// Box / cylinder go through FCL; check the wrapper's conventions (normal a -> b, sign).
TEST(SsvDistance, FclPathConventionsForBoxesAndCylinders) {
  tc::Volume box, cyl;
  box.type = tc::VolumeType::Box;
  box.half_extents = Vec3(0.1, 0.1, 0.1);
  box.finalize();
  cyl.type = tc::VolumeType::Cylinder;
  cyl.radius = 0.05;
  cyl.length = 0.3;
  cyl.finalize();
  const tc::FclVolume fb = tc::makeFclVolume(box), fc = tc::makeFclVolume(cyl);
  tc::SE3 Xa, Xb;
  for (double x : {0.30, 0.16, 0.12}) {  // separated, and penetrating by 3 cm
    Xb.p = Vec3(x, 0.0, 0.0);
    tc::PlacedVolume pa, pb;
    tc::placeVolume(box, Xa, pa);
    tc::placeVolume(cyl, Xb, pb);
    const tc::SsvResult r = tc::volumeDistance(box, pa, cyl, pb, &fb, &fc);
    EXPECT_NEAR(r.distance, x - 0.15, 1e-6) << x;
    EXPECT_GT(r.normal.x(), 0.99) << x;
    EXPECT_LT((r.x_b - r.x_a - r.distance * r.normal).norm(), 1e-6) << x;
  }
}
