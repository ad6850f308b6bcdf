// Distances between points, segments and polygons on the floor plane (internal header), shared
// by extraction, recognition and learning. Polygons are vertex lists (Component::footprint); one
// of one or two vertices is a point or a segment. Units: metres.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace domus::detail {

using Vec2 = Eigen::Vector2d;
using Poly = std::vector<Vec2>;

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Squared distance from p to the segment [a, b] [m^2] (for comparisons without a square root).
inline double point_segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

inline double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  return std::sqrt(point_segment_distance2(p, a, b));
}

// Whether the segments [a, b] and [c, d] cross (proper crossing).
inline bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Even-odd test; works for any simple polygon.
inline bool inside_polygon(const Vec2& p, const Poly& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// Distance from p to the polygon [m]: 0 inside (3 or more vertices); empty: infinity.
inline double point_polygon_distance(const Vec2& p, const Poly& poly) {
  if (poly.empty()) return std::numeric_limits<double>::infinity();
  if (poly.size() >= 3 && inside_polygon(p, poly)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Distance between two polygons [m]: 0 when they overlap or their edges cross; empty: infinity.
inline double polygon_distance(const Poly& a, const Poly& b) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  double d = std::numeric_limits<double>::infinity();
  for (const Vec2& p : a) d = std::min(d, point_polygon_distance(p, b));
  for (const Vec2& p : b) d = std::min(d, point_polygon_distance(p, a));
  if (d == 0) return 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_cross(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return 0;
  return d;
}

// The interval [lo, hi] a polygon's vertices cover along direction u (u.dot(vertex)) [m];
// empty: lo > hi.
struct Interval {
  double lo = std::numeric_limits<double>::max(), hi = -std::numeric_limits<double>::max();
  double length() const { return hi - lo; }
};
inline Interval extent_along(const Poly& poly, const Vec2& u) {
  Interval r;
  for (const Vec2& q : poly) {
    r.lo = std::min(r.lo, q.dot(u));
    r.hi = std::max(r.hi, q.dot(u));
  }
  return r;
}

// How deep two convex polygons (counter-clockwise or clockwise, 3+ vertices) overlap [m]: the
// least overlap of their extents along the normals of all their edges (separating-axis test),
// <= 0 when they are apart.
inline double convex_penetration(const Poly& a, const Poly& b) {
  double depth = std::numeric_limits<double>::max();
  for (const Poly* p : {&a, &b})
    for (std::size_t i = 0; i < p->size(); ++i) {
      const Vec2 e = (*p)[(i + 1) % p->size()] - (*p)[i];
      if (e.norm() <= 0) continue;
      const Vec2 n = Vec2(-e.y(), e.x()).normalized();
      const Interval ia = extent_along(a, n), ib = extent_along(b, n);
      depth = std::min(depth, std::min(ia.hi, ib.hi) - std::max(ia.lo, ib.lo));
    }
  return depth;
}

}  // namespace domus::detail
