#pragma once
/// \file
/// Closed-form distances between swept-sphere volumes (SSV).
///
/// A swept-sphere volume is a convex *core* (a point, a segment, a triangle or a rectangle)
/// inflated by a radius r: the set of points at distance <= r from the core. Sphere = point
/// core, capsule ("rounded cylinder") = segment core, swept-sphere triangle = triangle core (the
/// paper's "bodies obtained by unrolling spheres on triangles", Fig. 4), lozenge (the paper's
/// rectangle-swept sphere) = rectangle core. The distance between two SSVs is the distance
/// between their cores minus the radii, so every pair reduces to one of ten core pairs: point,
/// segment, triangle and rectangle against each other [Ericson 2005, §5.1; Larsen et al. 2000].
///
/// Sign and normal convention (used by the whole collision engine):
///   (1) d = ||c_b - c_a|| - r_a - r_b, with c_a, c_b the closest core points;
///   (2) e = (c_b - c_a) / ||c_b - c_a||, unit, from a to b, = the paper's Eq. (4) when d > 0;
///   (3) x_a = c_a + r_a e, x_b = c_b - r_b e, so x_b - x_a = d e for every sign of d.
/// d < 0 when the volumes overlap; e stays the direction in which moving b increases d
/// (gradient of d w.r.t. x_b), so d(q) and e are continuous through d = 0 and the paper's
/// Jacobian relation ddot = e^T (xdot_b - xdot_a) holds on both sides.
/// When the cores themselves touch or intersect (||c_b - c_a|| ~ 0: deep penetration, beyond
/// any physically meaningful state) d = -(r_a + r_b) and e is the cores' common normal
/// (segment x segment cross product, triangle normal) oriented from a's core centroid to b's,
/// or +z if that is still undefined.
///
/// Non-unique closest points (parallel segments, segment parallel to a triangle or a rectangle,
/// parallel triangles and rectangles): the middle of the set of closest points is returned (the middle of the overlap
/// of the two segments, the middle of the clipped segment, the centroid of the overlap polygon)
/// so that the points move continuously when the volumes slide along each other (the problem
/// named in the paper's Sec. V-A). No function here allocates.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tauguard::collision {

using Vec3 = Eigen::Vector3d;

/// The core of a swept-sphere volume, in whatever frame its vertices are given.
struct SsvCore {
  /// Number of vertices: 1 point, 2 segment, 3 triangle, 4 rectangle (corners in order around
  /// it: v[1] - v[0] and v[3] - v[0] are its sides, at right angles; Volume::finalize makes it so).
  int n = 1;
  Vec3 v[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
};

/// A rectangle core in its own frame: centre, unit axes u = (v1 - v0) / |v1 - v0| and
/// w = (v3 - v0) / |v3 - v0| along its sides, normal n = u x w, half side lengths; corner k of
/// the core is centre -+ hx u -+ hy w in the order (-,-), (+,-), (+,+), (-,+), and edge k runs
/// from corner k to k + 1 (edge 0 at y = -hy, 1 at x = +hx, 2 at y = +hy, 3 at x = -hx).
struct Rectangle {
  Vec3 centre, u, w, n;
  double hx = 0.0, hy = 0.0;
  Vec3 corner[4];  ///< the core's 4 vertices
};
/// The frame of a rectangle core (c.n == 4).
Rectangle rectangleOf(const SsvCore& c);

/// A core as triangles: a rectangle's two halves (corners 0, 1, 2 and 0, 2, 3), a triangle
/// itself, a point or a segment as a degenerate triangle (its last vertex repeated). Returns
/// their number (2 or 1). The rectangle is the union of its halves, so its distance to anything
/// is the smaller of theirs (the references of the tests and benchmarks use this).
int coreTriangles(const SsvCore& c, Vec3 t[2][3]);

/// Closest points between two cores (unsigned core distance).
struct CoreClosest {
  double distance = 0.0;    ///< ||c_b - c_a|| >= 0
  Vec3 c_a = Vec3::Zero();  ///< closest point on core a
  Vec3 c_b = Vec3::Zero();  ///< closest point on core b
};

/// Result of a signed SSV distance (conventions (1)-(3) above).
struct SsvResult {
  double distance = 0.0;        ///< signed distance d
  Vec3 x_a = Vec3::Zero();      ///< surface point of a
  Vec3 x_b = Vec3::Zero();      ///< surface point of b
  Vec3 normal = Vec3::UnitZ();  ///< unit e, a -> b
};

/// Closest point on segment [a, b] to p; returns the parameter t in [0, 1] (0 for a zero-length
/// segment).
double closestPointSegment(const Vec3& p, const Vec3& a, const Vec3& b, Vec3& c);

/// Closest point on triangle (a, b, c) to p (degenerate triangles are handled as their longest
/// edge).
Vec3 closestPointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Segment [p0, p1] - segment [q0, q1]. Parallel overlapping segments: middle of the overlap.
CoreClosest segmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// Segment [p0, p1] - triangle t. Segment parallel to the plane over the triangle: middle of the
/// clipped part.
CoreClosest segmentTriangle(const Vec3& p0, const Vec3& p1, const Vec3 t[3]);

/// Triangle - triangle. Parallel overlapping triangles: centroid of the overlap polygon.
CoreClosest triangleTriangle(const Vec3 s[3], const Vec3 t[3]);

/// Closest point of rectangle \p r to p: p clamped in the rectangle's frame.
Vec3 closestPointRectangle(const Vec3& p, const Rectangle& r);

/// Closest point of any core to p (\p rect: a rectangle core's frame if the caller has it, as in
/// coreDistance).
Vec3 closestPointCore(const Vec3& p, const SsvCore& c, const Rectangle* rect = nullptr);

/// Segment [p0, p1] - rectangle: crossing it (distance 0), parallel to its plane (clipped by its
/// prism: the middle of the clip), over it on one side (the nearer end), beyond one side (that
/// edge alone), else the ends over it and the edges whose sides they reach.
CoreClosest segmentRectangle(const Vec3& p0, const Vec3& p1, const Rectangle& r);

/// Triangle - rectangle: the triangle's edges against the rectangle, the rectangle's edges
/// crossing the triangle and its corners against it. Parallel planes: the centroid of the
/// overlap polygon, or (no overlap, or a degenerate triangle) the rectangle's two triangles.
CoreClosest triangleRectangle(const Vec3 t[3], const Rectangle& r);

/// Rectangle - rectangle: one wholly beyond a side of the other (or two: its corner), that
/// edge (corner) against it alone; otherwise a's four edges against b (nearest to b first),
/// b's edges crossing a and b's corners against a, ending once the slab between the closest
/// points so far separates the two.
/// Parallel planes: the centroid of the overlap polygon (one polygon for the whole rectangles,
/// so the points slide continuously), or (no overlap) the rectangles' triangles.
CoreClosest rectangleRectangle(const Rectangle& a, const Rectangle& b);

/// Closest points between any two cores (dispatch on the vertex counts). A rectangle core's
/// frame is computed here unless the caller has it already (\p rect_a, \p rect_b: placed
/// volumes compute it once per placement, not once per pair).
CoreClosest coreDistance(const SsvCore& a, const SsvCore& b, const Rectangle* rect_a = nullptr,
                         const Rectangle* rect_b = nullptr);

/// Signed distance between SSV (core a, radius ra) and SSV (core b, radius rb), conventions
/// (1)-(3). \p rect_a, \p rect_b as in coreDistance.
SsvResult ssvDistance(const SsvCore& a, double ra, const SsvCore& b, double rb,
                      const Rectangle* rect_a = nullptr, const Rectangle* rect_b = nullptr);

/// Signed distance between SSV (core a, radius ra) and the half-space {x : n.x <= offset}
/// (n unit). The normal points from a into the half-space (-n). Ties (a segment, a triangle or a
/// rectangle parallel to the plane) return the average of the lowest vertices.
SsvResult ssvHalfspaceDistance(const SsvCore& a, double ra, const Vec3& n, double offset);

}  // namespace tauguard::collision
