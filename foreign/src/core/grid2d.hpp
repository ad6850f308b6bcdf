// Small 2D integer-grid helpers shared by extraction and features (internal header).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace domus::detail {

using Cell = std::pair<int, int>;

// A dense bit mask over an axis-aligned box of cells [x0, x0+w) x [y0, y0+h): 64 cells per
// word, row by row (bit i of word j of a row is cell x0 + 64 j + i). The closing works on whole
// words (about 64 times fewer operations than on a byte per cell).
struct BitGrid {
  int x0 = 0, y0 = 0, w = 0, h = 0, nw = 0;  // nw: words per row
  std::vector<std::uint64_t> v, tmp;
  void reset(int x0_, int y0_, int w_, int h_) {
    x0 = x0_; y0 = y0_; w = w_; h = h_;
    nw = (w + 63) / 64;
    v.assign(static_cast<std::size_t>(nw) * static_cast<std::size_t>(h), 0);
  }
  // Cell (x, y), absolute coordinates inside the box.
  void set(int x, int y) {
    const int dx = x - x0;
    v[static_cast<std::size_t>(y - y0) * nw + static_cast<std::size_t>(dx >> 6)] |= std::uint64_t{1} << (dx & 63);
  }
  bool get(int x, int y) const {
    const int dx = x - x0;
    return (v[static_cast<std::size_t>(y - y0) * nw + static_cast<std::size_t>(dx >> 6)] >> (dx & 63)) & 1U;
  }
  std::size_t count() const;  // set cells
  // Morphological closing (dilation then erosion) with a (2r+1)^2 square, separable. Cells
  // outside the box count as empty, so the erosion clears the r cells along the box's edge:
  // pad the box by r for a closing that keeps what touches it.
  void close(int r);
};

// Connected components of a set of cells (repeats allowed, e.g. one per point), where two cells are neighbours when they
// are at most `reach` cells apart in x and in y (reach 1 = 8-connectivity). Returns one label
// per input cell (0..n-1) and the number of labels.
int label_cells(const std::vector<Cell>& cells, int reach, std::vector<int>& labels);

// The connected components of the occupied cells of a dense W x H grid, with the neighbourhood
// of label_cells (reach >= 1): the occupied cells of each row form runs, joined by union-find.
// label() takes at[] with -2 for an occupied cell (anything else is empty), turns each occupied
// entry into the index of its run and returns the number of components; find(run) gives the
// run's representative (the lowest run index of its component).
struct GridRuns {
  struct Run { int x0, x1, y; };
  std::vector<Run> runs;
  std::vector<int> parent, row_start, back;  // back: scratch of unite()
  int label(std::vector<int>& at, int W, int H, int reach);
  // The same for the set cells of a bit grid (run coordinates relative to its box).
  int label(const BitGrid& grid, int reach);
  // The runs of cells given as (y * W + x, input index) pairs sorted by the first (repeats
  // allowed); run_of[index] is its cell's run. Then unite() joins them as label() does.
  int label_sorted(const std::vector<std::pair<std::int64_t, int>>& sorted, int W, int H, std::vector<int>& run_of);
  // Joins the runs filled by the above (runs, row_start) and returns the number of components.
  int unite(int H, int reach);
  int find(int i);
};

// Convex hull (counter-clockwise, no repeated first point) of 2D points, Andrew's monotone chain.
std::vector<std::pair<double, double>> convex_hull(std::vector<std::pair<double, double>> pts);


}  // namespace domus::detail

namespace domus {
struct Component;
struct Cloud;
struct ExtractionParams;
namespace detail {
// A read-only run of consecutive points (a compact copy of a component's points).
struct PointSpan {
  const Eigen::Vector3f* first = nullptr;
  std::size_t n = 0;
  PointSpan() = default;
  PointSpan(const Eigen::Vector3f* f, std::size_t count) : first(f), n(count) {}
  PointSpan(const std::vector<Eigen::Vector3f>& v) : first(v.data()), n(v.size()) {}  // NOLINT
  const Eigen::Vector3f* begin() const { return first; }
  const Eigen::Vector3f* end() const { return first + n; }
  std::size_t size() const { return n; }
  const Eigen::Vector3f& operator[](std::size_t i) const { return first[i]; }
};
// The two passes of compute_features: shape (count, centre, height statistics, z extent, PCA,
// normal_xy) and extent (own-plane occupancy area, floor footprint; needs the shape).
// Both work on consecutive points (sequential memory).
//
// Moments accumulates pass 1 (sums relative to the first point and the bounding box), so that
// a caller already walking the points can fill it on the way; shape_from_moments finishes it.
// Sums are taken in float over blocks of at most kBlock points (relative to the first point,
// so each term is small) and the block sums added in double: as precise as double
// accumulators for the covariances here, at a fraction of the cost (no conversion per point).
struct Moments {
  static constexpr std::size_t kBlock = 32;
  Eigen::Vector3f ref = Eigen::Vector3f::Zero();
  std::size_t n = 0;
  double sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  float xmin = 0, xmax = 0, ymin = 0, ymax = 0, zmin = 0, zmax = 0;
  void start(const Eigen::Vector3f& first) {
    *this = Moments();
    ref = first;
    xmin = xmax = first.x();
    ymin = ymax = first.y();
    zmin = zmax = first.z();
  }
  // A block of at most kBlock points (more points lose float precision, not correctness).
  void add_block(const Eigen::Vector3f* p, std::size_t count) {
#if defined(__SSE2__)
    // The same float sums, lane by lane (x, y, z, unused): d, d*d, and d times d rotated
    // (dx*dy, dy*dz, dz*dx), each accumulated in the same order as the scalar code below, so
    // the results are the same to the bit.
    const __m128 r = _mm_setr_ps(ref.x(), ref.y(), ref.z(), 0.f);
    __m128 s1 = _mm_setzero_ps(), s2 = s1, s3 = s1;
    __m128 lo = _mm_setr_ps(xmin, ymin, zmin, 0.f), hi = _mm_setr_ps(xmax, ymax, zmax, 0.f);
    for (std::size_t i = 0; i < count; ++i) {
      const float* q = p[i].data();
      // x, y as one unaligned 8-byte load (_mm_loadl_epi64 reads through an unaligned,
      // may-alias type) and z alone: never reads past the point
      const __m128 xy = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q)));
      const __m128 v = _mm_movelh_ps(xy, _mm_load_ss(q + 2));
      const __m128 d = _mm_sub_ps(v, r);
      s1 = _mm_add_ps(s1, d);
      s2 = _mm_add_ps(s2, _mm_mul_ps(d, d));
      s3 = _mm_add_ps(s3, _mm_mul_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1))));
      lo = _mm_min_ps(v, lo);  // (v < lo) ? v : lo, as std::min(lo, v)
      hi = _mm_max_ps(v, hi);
    }
    alignas(16) float a1[4], a2[4], a3[4], l[4], h[4];
    _mm_store_ps(a1, s1); _mm_store_ps(a2, s2); _mm_store_ps(a3, s3);
    _mm_store_ps(l, lo); _mm_store_ps(h, hi);
    n += count;
    sx += a1[0]; sy += a1[1]; sz += a1[2]; sxx += a2[0]; syy += a2[1]; szz += a2[2];
    sxy += a3[0]; syz += a3[1]; sxz += a3[2];
    xmin = l[0]; ymin = l[1]; zmin = l[2]; xmax = h[0]; ymax = h[1]; zmax = h[2];
#else
    float bx = 0, by = 0, bz = 0, bxx = 0, byy = 0, bzz = 0, bxy = 0, bxz = 0, byz = 0;
    float x0 = xmin, x1 = xmax, y0 = ymin, y1 = ymax, z0 = zmin, z1 = zmax;
    for (std::size_t i = 0; i < count; ++i) {
      const float px = p[i].x(), py = p[i].y(), pz = p[i].z();
      const float dx = px - ref.x(), dy = py - ref.y(), dz = pz - ref.z();
      bx += dx; by += dy; bz += dz;
      bxx += dx * dx; byy += dy * dy; bzz += dz * dz;
      bxy += dx * dy; bxz += dx * dz; byz += dy * dz;
      x0 = std::min(x0, px); x1 = std::max(x1, px);
      y0 = std::min(y0, py); y1 = std::max(y1, py);
      z0 = std::min(z0, pz); z1 = std::max(z1, pz);
    }
    n += count;
    sx += bx; sy += by; sz += bz; sxx += bxx; syy += byy; szz += bzz; sxy += bxy; sxz += bxz; syz += byz;
    xmin = x0; xmax = x1; ymin = y0; ymax = y1; zmin = z0; zmax = z1;
#endif
  }
  void add_all(const Eigen::Vector3f* p, std::size_t count) {
    for (std::size_t i = 0; i < count; i += kBlock) add_block(p + i, std::min(kBlock, count - i));
  }
};
Moments moments(PointSpan pts);
void shape_from_moments(const Moments& m, Component& c);
void shape_from_covariance(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, Component& c);
inline void compute_shape(PointSpan pts, Component& c) { shape_from_moments(moments(pts), c); }
// Pass 2; `box` gives the points' bounding box (from their Moments).
void compute_extent(PointSpan pts, const Moments& box, Component& c, const ExtractionParams& P);
// Legs side by side (footprints within P.leg_merge_gap_m, z extents overlapping by 80 % of the
// shorter) whose union passes the vertical-plane tests: each such group leaves `legs` and is
// returned as one vertical plane, its moments combined exactly (extraction.cpp).
std::vector<Component> merge_side_by_side_legs(std::vector<Component>& legs, const ExtractionParams& P);
// Legs in the line of a vertical plane (footprints within P.leg_merge_gap_m, z extents
// overlapping by 80 % of the longer, neither end more than 5 cm beyond the plane's), joined with it into one plane when the union passes the
// vertical-plane tests: they leave `legs` and `verticals`, and the union is appended to
// `verticals` (extraction.cpp).
void merge_legs_into_planes(std::vector<Component>& legs, std::vector<Component>& verticals, const ExtractionParams& P);
// The points of `indices`; Error(domain) for an index outside the cloud.
std::vector<Eigen::Vector3f> gather(const Cloud& cloud, const std::vector<std::uint32_t>& indices);
}  // namespace detail
}  // namespace domus
