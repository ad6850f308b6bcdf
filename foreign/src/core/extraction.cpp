// Histogram-based extraction of horizontal planes, vertical planes and legs (core paper §4.1,
// earlier paper §3.2-3.3). Every stage is one or a few linear passes over the points; the
// algorithm and its parameters are described in docs/extraction.md.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <numeric>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "grid2d.hpp"
#include "polygon2d.hpp"

namespace domus {
namespace {

using Clock = std::chrono::steady_clock;
// The largest floor grid extract() allocates (cells): 4000 x 4000, i.e. +-40 m at 2 cm.
constexpr double kMaxFloorCells = 16e6;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Douglas-Peucker on the histogram curve (x = bin, y = count) with the vertical distance to
// the chord: returns the indices of the kept vertices, first and last included.
std::vector<int> douglas_peucker(const std::vector<std::uint32_t>& y, double eps) {
  const int n = static_cast<int>(y.size());
  std::vector<char> keep(static_cast<std::size_t>(n), 0);
  if (n == 0) return {};
  keep[0] = keep[static_cast<std::size_t>(n - 1)] = 1;
  std::vector<std::pair<int, int>> stack{{0, n - 1}};
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 2) continue;
    double best = -1;
    int at = -1;
    for (int i = a + 1; i < b; ++i) {
      const double t = static_cast<double>(i - a) / (b - a);
      const double chord = y[static_cast<std::size_t>(a)] + t * (double(y[static_cast<std::size_t>(b)]) - y[static_cast<std::size_t>(a)]);
      const double d = std::abs(double(y[static_cast<std::size_t>(i)]) - chord);
      if (d > best) { best = d; at = i; }
    }
    if (best > eps) {
      keep[static_cast<std::size_t>(at)] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (keep[static_cast<std::size_t>(i)]) out.push_back(i);
  return out;
}

struct Band {
  int lo, hi;       // inclusive bin range
  int summit;
  double prominence;
};

// At most this many height bands are searched for planes, over both searches (the first and
// the residual one, see add_residual_bands).
constexpr std::size_t kMaxBands = 16;

// peak_half_width_m in height bins (at least one).
int half_width_bins(const ExtractionParams& P) {
  return std::max(1, static_cast<int>(std::lround(P.peak_half_width_m / P.height_bin_m)));
}

// Peaks of the simplified curve, ranked by prominence, turned into disjoint bin bands.
std::vector<Band> find_peaks(const std::vector<std::uint32_t>& hist, const ExtractionParams& P) {
  std::vector<Band> bands;
  if (hist.empty()) return bands;
  const double top = *std::max_element(hist.begin(), hist.end());
  if (top <= 0) return bands;
  const std::vector<int> v = douglas_peucker(hist, P.dp_epsilon_frac * top);
  auto Y = [&](int k) { return static_cast<double>(hist[static_cast<std::size_t>(v[static_cast<std::size_t>(k)])]); };
  const int m = static_cast<int>(v.size());
  std::vector<Band> cand;
  for (int k = 0; k < m; ++k) {
    const double yk = Y(k);
    const bool left_ok = k == 0 || Y(k - 1) < yk;
    const bool right_ok = k == m - 1 || Y(k + 1) <= yk;
    if (!left_ok || !right_ok) continue;
    double lmin = yk, rmin = yk;
    for (int j = k - 1; j >= 0 && Y(j) <= yk; --j) lmin = std::min(lmin, Y(j));
    for (int j = k + 1; j < m && Y(j) <= yk; ++j) rmin = std::min(rmin, Y(j));
    if (k == 0) lmin = 0;
    if (k == m - 1) rmin = 0;
    const double base = std::max(lmin, rmin);
    const double prom = yk - base;
    if (prom < P.peak_min_prominence_frac * top) continue;
    // Summit: the raw maximum near the vertex.
    int s = v[static_cast<std::size_t>(k)];
    for (int b = std::max(0, s - 2); b <= std::min<int>(static_cast<int>(hist.size()) - 1, s + 2); ++b)
      if (hist[static_cast<std::size_t>(b)] > hist[static_cast<std::size_t>(s)]) s = b;
    const double thr = base + 0.3 * (hist[static_cast<std::size_t>(s)] - base);
    const int half = half_width_bins(P);
    // The band always holds the summit's neighbours: a perfectly flat surface lying on a bin
    // boundary splits its points between two bins.
    int lo = std::max(0, s - 1), hi = std::min<int>(static_cast<int>(hist.size()) - 1, s + 1);
    while (lo - 1 >= 0 && s - (lo - 1) <= half && hist[static_cast<std::size_t>(lo - 1)] > thr) --lo;
    while (hi + 1 < static_cast<int>(hist.size()) && (hi + 1) - s <= half &&
           hist[static_cast<std::size_t>(hi + 1)] > thr)
      ++hi;
    cand.push_back({lo, hi, s, prom});
  }
  std::sort(cand.begin(), cand.end(), [](const Band& a, const Band& b) { return a.prominence > b.prominence; });
  for (Band c : cand) {
    bool clash = false;
    for (const Band& b : bands) {
      if (c.summit >= b.lo && c.summit <= b.hi) { clash = true; break; }
      if (c.lo <= b.hi && c.hi >= b.lo) {  // trim the overlap away from the stronger band
        if (c.summit < b.lo) c.hi = b.lo - 1; else c.lo = b.hi + 1;
      }
    }
    if (!clash && c.lo <= c.hi) bands.push_back(c);
    if (bands.size() >= kMaxBands) break;
  }
  return bands;
}

// The second look at the height histogram (residual_max_bands): `residual` is the histogram less
// the points of the planes the first bands gave. A large near surface (a dining table's top,
// tens of thousands of points in one bin) sets the prominence threshold (a share of the
// highest bin) above what a small far one (a chair's seat 3 m away: a few thousand points
// over 5-7 bins) can reach, and a far surface a few centimetres from a near one lies on its
// flank. With the planes already found taken away the same search, relative to what is left,
// finds them. Bands whose summit lies inside a band already taken are not searched again, nor
// those with fewer points left (`left`, every cell) than a plane needs; the residual_max_bands
// most prominent of the others are (each costs a pass over its window's points).
void add_residual_bands(const std::vector<std::uint32_t>& residual, const std::vector<std::uint32_t>& left,
                        const ExtractionParams& P, std::vector<Band>& bands) {
  const std::size_t first = bands.size();
  for (const Band& c : find_peaks(residual, P)) {
    if (bands.size() >= kMaxBands || bands.size() - first >= static_cast<std::size_t>(P.residual_max_bands)) break;
    bool inside = false;
    for (std::size_t k = 0; k < first; ++k)
      if (c.summit >= bands[k].lo && c.summit <= bands[k].hi) inside = true;
    // a band with fewer points left (in any cell) than a plane needs can give none
    std::size_t held = 0;
    for (int b = c.lo; b <= c.hi; ++b) held += left[static_cast<std::size_t>(b)];
    if (!inside && held >= P.min_horizontal_points) bands.push_back(c);
  }
}

// A plane of a residual band that touches (within the cluster gap) a plane already taken
// within vertical_window_m of its height is the rest of that one's surface, left out of its
// band by noise (the far edge of a top seen at a slant), not a surface of its own; one lying on
// a taken plane (on_top_max_rise_m) is something on that surface. Its points stay free for
// the vertical stage.
bool continues_a_plane(const Component& c, const std::vector<Component>& taken, const ExtractionParams& P) {
  const double gap = (P.cluster_gap_cells + 1) * P.cell_m;
  for (const Component& h : taken) {
    if (std::abs(h.height - c.height) <= P.vertical_window_m && detail::polygon_distance(c.footprint, h.footprint) <= gap)
      return true;
    // lying on it: smaller, centred over it, at most on_top_max_rise_m higher (pillows on a
    // mattress, a cushion on a seat, a box on a table)
    if (c.height > h.height && c.height <= h.height + P.on_top_max_rise_m && c.area < h.area &&
        detail::point_polygon_distance(c.center.head<2>(), h.footprint) == 0)
      return true;
  }
  return false;
}

// The z extent of a floor cell's points [m]; empty: lo > hi.
struct ZExtent {
  float lo = std::numeric_limits<float>::max(), hi = -std::numeric_limits<float>::max();
  void add(float z) {
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
};

// A kept point [m] and a tag (its height bin in pass 1's list, its floor cell after the sort):
// 16 bytes, written with one store.
struct Tagged {
  float x, y, z;
  std::uint32_t tag;
  Eigen::Vector3f p() const { return {x, y, z}; }
  void set(float px, float py, float pz, std::uint32_t t) {
#if defined(__SSE2__)
    float tf;
    std::memcpy(&tf, &t, sizeof tf);  // the tag's bits in the fourth lane (no arithmetic on it)
    _mm_storeu_ps(&x, _mm_setr_ps(px, py, pz, tf));
#else
    x = px; y = py; z = pz; tag = t;
#endif
  }
};
static_assert(sizeof(Tagged) == 16, "Tagged is one 16-byte store");

// Points kept after the floor cut, in height order (counting sort by height bin).
struct Kept {
  std::vector<std::uint32_t> idx;   // index in the cloud
  std::vector<Tagged> pt;           // the point [m] and its floor cell (gy * nx + gx, see FloorGrid)
  std::vector<std::uint32_t> start; // [start[b], start[b+1]) is height bin b
};

// Points of one piece of a vertical segment, in segment order.
struct Piece {
  std::vector<std::uint32_t> ids;
  std::vector<Eigen::Vector3f> pts;
  std::vector<detail::Cell> uz;
};

// One line segment of a floor-projection blob.
struct Segment {
  std::vector<int> cells;  // indices into the mask cell list
  Eigen::Vector2d a, b;    // chord end points [m]
};

// Scratch memory of extract(), kept per thread between calls: a 640x480 frame needs a few MB
// of arrays, and fresh pages from the kernel (a page fault and zeroing per 4 KB) cost
// more than the passes that use them. Only capacity is kept; every call sets what it reads.
struct Workspace {
  std::vector<std::uint32_t> kept_px, all_hist, fill, lstart, member_k, touched, hcell_id,
      vcell_id, cstart, cpts, seg_ids, gidx, pgidx, pstart, psize;
  std::vector<Tagged> kept_p;
  std::vector<std::uint8_t> flag, used;
  std::vector<ZExtent> cz;  // per floor cell, its points' z extent (both bounds in one cache line)
  std::vector<std::uint32_t> n_band, n_near, n_above, residual, left, n_sight, sight_touched, ncells, nsteep;
  std::vector<std::uint8_t> is_steep;
  bool sight_dirty = false;  // n_sight may hold marks (a call threw mid-way)
  std::vector<std::int32_t> cell_label;
  std::vector<detail::Cell> hcells, vcells;
  std::vector<int> labels, vlabels, ul, bcells, at, run_label, width, root_of;
  std::vector<Segment> segs;
  detail::GridRuns runs;
  std::vector<std::pair<std::uint32_t, int>> border;
  std::vector<Eigen::Vector3f> member_p, cxyz, seg_pts;
  std::vector<Eigen::Vector2d> pos;
  detail::BitGrid mask;
  detail::Moments moments;
  Kept kept;
};

Workspace& workspace() {
  static thread_local Workspace w;
  return w;
}

// The floor grid is stored with base y along its rows (columns gx) and base x down them (rows
// gy): a camera looks along x, so consecutive pixels of an image row sweep across y at about
// the same range and fall in neighbouring cells of memory, not one row of cells apart.
struct FloorGrid {
  double x0 = 0, y0 = 0, cell = 0.02;  // base-frame corner of cell (0, 0) [m], cell size [m]
  int nx = 0, ny = 0;                   // columns (along base y), rows (along base x)
  Eigen::Vector2d centre(int gx, int gy) const { return {x0 + (gy + 0.5) * cell, y0 + (gx + 0.5) * cell}; }
  int gx(std::uint32_t c) const { return static_cast<int>(c % static_cast<std::uint32_t>(nx)); }
  int gy(std::uint32_t c) const { return static_cast<int>(c / static_cast<std::uint32_t>(nx)); }
};

using detail::point_segment_distance2;

// Splits a blob at its corners: the chord between the extremes along the principal axis, the
// cell farthest from it is a joint when farther than corner_split_m (polygon approximation,
// Douglas-Peucker style), recursively. `cells` is sorted in place into the pieces' order.
void split_lines(const std::vector<Eigen::Vector2d>& pos, int* cells, std::size_t n, int depth,
                 const ExtractionParams& P, std::vector<Segment>& out) {
  if (n == 0) return;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < n; ++k) mean += pos[static_cast<std::size_t>(cells[k])];
  mean /= static_cast<double>(n);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d d = pos[static_cast<std::size_t>(cells[k])] - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d axis = es.eigenvectors().col(1);
  int ia = cells[0], ib = cells[0];
  double tmin = 1e300, tmax = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    const int i = cells[k];
    const double t = (pos[static_cast<std::size_t>(i)] - mean).dot(axis);
    if (t < tmin) { tmin = t; ia = i; }
    if (t > tmax) { tmax = t; ib = i; }
  }
  const Eigen::Vector2d A = pos[static_cast<std::size_t>(ia)], B = pos[static_cast<std::size_t>(ib)];
  double dmax = -1;
  int ic = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = point_segment_distance2(pos[static_cast<std::size_t>(cells[k])], A, B);
    if (d > dmax) { dmax = d; ic = cells[k]; }
  }
  if (dmax > P.corner_split_m * P.corner_split_m && depth < 4 && n >= 8) {
    const Eigen::Vector2d C = pos[static_cast<std::size_t>(ic)];
    // The cells nearer the chord A-C first, then those nearer C-B, each in their order (a
    // stable partition through a scratch buffer kept between calls: std::stable_partition
    // allocates one every time).
    static thread_local std::vector<int> right;
    right.clear();
    std::size_t nl = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const int i = cells[k];
      const Eigen::Vector2d& p = pos[static_cast<std::size_t>(i)];
      if (point_segment_distance2(p, A, C) <= point_segment_distance2(p, C, B)) cells[nl++] = i;
      else right.push_back(i);
    }
    std::copy(right.begin(), right.end(), cells + nl);
    int* mid = cells + nl;
    if (nl > 0 && nl < n) {
      split_lines(pos, cells, nl, depth + 1, P, out);
      split_lines(pos, mid, n - nl, depth + 1, P, out);
      return;
    }
  }
  out.push_back({std::vector<int>(cells, cells + n), A, B});
}


// A piece that stands on legs (a backrest on a chair's back legs, an apron on table legs) is
// split where its occupied width on the own-plane grid jumps from leg-like to plane-like. W is
// the piece's width in cells, width[r] its occupied cells in z row zmin + r. Returns the z cell
// row to split at (points below it are the legs), or INT_MIN.
int leg_split_row(int W, const std::vector<int>& width, int zmin, const ExtractionParams& P) {
  const int H = static_cast<int>(width.size());
  const int legw = std::max(1, static_cast<int>(std::ceil(P.leg_max_width_m / P.cell_m)));
  if (H < 6) return INT_MIN;
  if (zmin * P.cell_m > P.leg_max_bottom_m) return INT_MIN;  // does not reach the floor
  // The number of leg rows from the bottom (at most `leg_width` cells wide), or -1 when there
  // are none, fewer than leg_min_length_m of them, or nothing above them.
  auto leg_rows = [&](int leg_width) {
    int r = 0;
    while (r < H && width[static_cast<std::size_t>(r)] <= leg_width) ++r;
    return r == 0 || r == H || r * P.cell_m < P.leg_min_length_m ? -1 : r;
  };
  // Whether, of the rows from r up (at most 5, at least min_rows), most are at least
  // `min_width` cells wide: a plane above the jump, not just a noisy row.
  auto stays_wide = [&](int r, int min_width, int min_rows) {
    int wide = 0, n = 0;
    for (int k = r; k < std::min(H, r + 5); ++k, ++n) wide += width[static_cast<std::size_t>(k)] >= min_width ? 1 : 0;
    return n >= min_rows && 2 * wide > n;
  };
  if (W <= 3 * legw) {
    // Too narrow for a plane on two legs, but one leg may carry something wider that only
    // touches it: a box standing on a table's top over the table's leg, joined to the leg
    // across the top's edge. Split at the first row wider than a leg when, of the rows from
    // there up (at least 3), most are wider than the leg rows' median width by at least half
    // of it and 3 cells.
    const int r = leg_rows(legw);
    if (r < 0) return INT_MIN;
    std::vector<int> lower(width.begin(), width.begin() + r);
    std::nth_element(lower.begin(), lower.begin() + r / 2, lower.end());
    const int typical = lower[static_cast<std::size_t>(r / 2)];
    return stays_wide(r, typical + std::max(3, typical / 2), 3) ? zmin + r : INT_MIN;
  }
  // Rows of one or two legs, then rows wider than three legs.
  const int r = leg_rows(2 * legw);
  return r >= 0 && stays_wide(r, 3 * legw + 1, 1) ? zmin + r : INT_MIN;
}

// One component from `parts` (legs or vertical planes), its moments combined exactly (count,
// mean, covariance: each part's own plus its mean's spread), its footprint the hull of theirs
// and its area their sum. Whether it passes the vertical-plane tests.
bool combine_into_plane(const std::vector<const Component*>& parts, const ExtractionParams& P, Component& u) {
  double N = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Component* c : parts) {
    N += static_cast<double>(c->points);
    mean += static_cast<double>(c->points) * c->center;
  }
  mean /= N;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  u = Component();
  u.type = ComponentType::vertical;
  u.z_min = std::numeric_limits<double>::infinity();
  u.z_max = -u.z_min;
  std::vector<std::pair<double, double>> hull_pts;
  for (const Component* c : parts) {
    Eigen::Matrix3d ci = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) ci += c->pca_values(k) * c->pca_vectors.row(k).transpose() * c->pca_vectors.row(k);
    const Eigen::Vector3d d = c->center - mean;
    cov += static_cast<double>(c->points) * (ci + d * d.transpose());
    u.points += c->points;
    u.area += c->area;
    u.z_min = std::min(u.z_min, c->z_min);
    u.z_max = std::max(u.z_max, c->z_max);
    for (const auto& q : c->footprint) hull_pts.emplace_back(q.x(), q.y());
    u.indices.insert(u.indices.end(), c->indices.begin(), c->indices.end());
  }
  cov /= N;
  detail::shape_from_covariance(mean, cov, u);
  for (const auto& q : detail::convex_hull(std::move(hull_pts))) u.footprint.emplace_back(q.first, q.second);
  if (!P.keep_indices) u.indices.clear();
  return u.points >= P.min_vertical_points && std::sqrt(u.pca_values(2)) <= P.max_plane_thickness_m &&
         std::abs(u.pca_vectors(2, 2)) <= 0.5 && u.area >= P.min_vertical_area_m2 &&
         std::sqrt(u.pca_values(1)) > P.leg_max_radius_m;
}

// Overlap of the z extents of a and b [m] (negative when apart).
double z_overlap(const Component& a, const Component& b) {
  return std::min(a.z_max, b.z_max) - std::max(a.z_min, b.z_min);
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  }
  void unite(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

// The groups of two or more parts that `uf` joined (part i is at(i), i < n) whose union passes
// the vertical-plane tests (combine_into_plane): the unions, and gone[i] set for their parts.
template <class At>
std::vector<Component> join_groups(UnionFind& uf, std::size_t n, At at, const ExtractionParams& P, std::vector<char>& gone) {
  std::vector<std::vector<std::size_t>> groups(n);
  for (std::size_t i = 0; i < n; ++i) groups[static_cast<std::size_t>(uf.find(static_cast<int>(i)))].push_back(i);
  gone.assign(n, 0);
  std::vector<Component> planes;
  for (const auto& g : groups) {
    if (g.size() < 2) continue;
    std::vector<const Component*> parts;
    for (std::size_t i : g) parts.push_back(&at(i));
    Component u;
    if (!combine_into_plane(parts, P, u)) continue;
    for (std::size_t i : g) gone[i] = 1;
    planes.push_back(std::move(u));
  }
  return planes;
}

// The components of `v` whose gone flag (from offset on) is not set.
std::vector<Component> kept(std::vector<Component>& v, const std::vector<char>& gone, std::size_t offset) {
  std::vector<Component> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!gone[offset + i]) out.push_back(std::move(v[i]));
  return out;
}

// The border pixels mark_cut_tops compares with: per column, the first valid pixel of the first
// height / 16 rows and the last valid one of the last height / 16, sorted by height. Read row
// by row from the border inwards (a row's pixels are contiguous, a column's a row apart), each
// row only in the columns still without a valid pixel: most columns have one in the border
// row itself.
std::vector<Eigen::Vector3f> border_points(const Cloud& cloud) {
  std::vector<Eigen::Vector3f> edge;
  if (!cloud.organized() || cloud.width < 2) return edge;
  const std::size_t w = cloud.width, h = cloud.height, rows = std::max<std::size_t>(1, h / 16);
  edge.reserve(2 * w);
  std::vector<std::uint32_t> pending;
  auto scan = [&](std::size_t row) {
    const Eigen::Vector3f* line = cloud.xyz.data() + row * w;
    std::size_t still = 0;  // columns still without a valid pixel
    for (std::uint32_t col : pending) {
      if (Cloud::valid(line[col])) edge.push_back(line[col]);
      else pending[still++] = col;
    }
    pending.resize(still);
  };
  auto all_columns = [&] {
    pending.resize(w);
    std::iota(pending.begin(), pending.end(), 0U);
  };
  all_columns();
  for (std::size_t row = 0; row < rows && !pending.empty(); ++row) scan(row);
  all_columns();
  for (std::size_t row = h; row-- > h - rows && !pending.empty();) scan(row);
  // by height, for mark_cut_tops's look-up of the points near a z_max
  std::sort(edge.begin(), edge.end(), [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
  return edge;
}

// Component::top_cut: a vertical plane or leg whose top edge runs along the first or last row
// of an organized image (a wall seen up to the image's top) ends there because the view does:
// its z_max is no edge of the surface. Its top is cut when at least 3 of those rows' points lie
// within 2 cells of its footprint and of its z_max. A Kinect leaves the outermost rows of its
// registered depth invalid (15-18 in region_growing_rgb_tutorial), so the first valid pixel of
// each column within the first height / 16 rows stands for the border, and the same from the
// bottom. (Only rows: the left and right columns cut a surface's side, not its top, for a
// camera held upright.) At most 2 x width x height / 16 pixels are read (border_points, which
// sorts them by height), once for all the components; each component looks at those within
// 2 cells of its z_max only.
void mark_cut_tops(const std::vector<Eigen::Vector3f>& edge, double cell_m, std::vector<Component>& comps) {
  if (edge.empty()) return;
  const float tol = static_cast<float>(2 * cell_m);
  for (Component& c : comps) {
    if (c.footprint.empty()) continue;
    double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const Eigen::Vector2d& q : c.footprint) {
      x0 = std::min(x0, q.x()); x1 = std::max(x1, q.x());
      y0 = std::min(y0, q.y()); y1 = std::max(y1, q.y());
    }
    const float zt = static_cast<float>(c.z_max);
    int hits = 0;
    // from the first point with z >= zt - 2 tol (a margin: the test below is the exact one)
    auto from = std::lower_bound(edge.begin(), edge.end(), zt - 2 * tol,
                                 [](const Eigen::Vector3f& p, float z) { return p.z() < z; });
    for (auto it = from; it != edge.end() && it->z() <= zt + 2 * tol; ++it) {
      const Eigen::Vector3f& p = *it;
      if (std::abs(p.z() - zt) > tol || p.x() < x0 - tol || p.x() > x1 + tol || p.y() < y0 - tol || p.y() > y1 + tol)
        continue;
      if (detail::point_polygon_distance(p.head<2>().cast<double>(), c.footprint) <= tol && ++hits >= 3) break;
    }
    c.top_cut = hits >= 3;
  }
}

}  // namespace

// "Legs" standing side by side, their footprints within leg_merge_gap_m of each other and
// their z extents overlapping by at least 80 % of the shorter: the strips of one panel (a far
// chest's front, cut into strips of constant depth by the sensor's depth quantisation), not
// legs. Each group of two or more becomes one component, its moments combined exactly from
// the parts'; it is a vertical plane when that union passes the vertical-plane tests, and
// the strips stay legs otherwise. Returns the new vertical planes; `legs` keeps the rest.
std::vector<Component> detail::merge_side_by_side_legs(std::vector<Component>& legs, const ExtractionParams& P) {
  const std::size_t n = legs.size();
  if (P.leg_merge_gap_m <= 0 || n < 2) return {};
  UnionFind uf(n);
  auto gap = [](const Component& a, const Component& b) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& p : a.footprint)
      for (const auto& q : b.footprint) best = std::min(best, (p - q).norm());
    return best;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Component &a = legs[i], &b = legs[j];
      if (z_overlap(a, b) < 0.8 * std::min(a.z_max - a.z_min, b.z_max - b.z_min)) continue;
      if (gap(a, b) > P.leg_merge_gap_m) continue;
      uf.unite(static_cast<int>(i), static_cast<int>(j));
    }
  std::vector<char> gone;
  std::vector<Component> planes = join_groups(uf, n, [&](std::size_t i) -> const Component& { return legs[i]; }, P, gone);
  legs = kept(legs, gone, 0);
  return planes;
}

// "Legs" in the line of a vertical plane: a leg whose footprint lies within leg_merge_gap_m of
// a vertical plane's and whose z extent covers at least 80 % of the longer of the two (they
// run from about the same bottom to about the same top) is a fragment of that plane (a
// chest's front broken at its drawers' gaps, between two pieces of it), not a leg standing by
// it. A table's leg under its apron, a chair's back leg under its backrest or a lamp's pole by
// a wall span other heights than the plane, and a fragment reaches neither above nor below its
// plane by more than kFragmentEndM. Planes and legs so joined, through any chain of
// such pairs, become one plane when their union passes the vertical-plane tests (moments
// combined exactly); otherwise all stay as they were.
constexpr double kFragmentEndM = 0.05;  // a fragment's top and bottom lie this close to its plane's [m]

void detail::merge_legs_into_planes(std::vector<Component>& legs, std::vector<Component>& verticals,
                                    const ExtractionParams& P) {
  const std::size_t nl = legs.size(), nv = verticals.size();
  if (P.leg_merge_gap_m <= 0 || nl == 0 || nv == 0) return;
  auto at = [&](std::size_t i) -> const Component& { return i < nl ? legs[i] : verticals[i - nl]; };
  UnionFind uf(nl + nv);
  for (std::size_t i = 0; i < nl; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const Component &a = legs[i], &b = verticals[j];
      if (a.footprint.empty() || b.footprint.empty()) continue;
      if (z_overlap(a, b) < 0.8 * std::max(a.z_max - a.z_min, b.z_max - b.z_min)) continue;
      // and neither end beyond the plane's by more than kFragmentEndM: a leg that rises above
      // a chest's side (a chair's upright beside it) would raise the side above the top
      if (a.z_max > b.z_max + kFragmentEndM || a.z_min < b.z_min - kFragmentEndM) continue;
      if (detail::polygon_distance(a.footprint, b.footprint) > P.leg_merge_gap_m) continue;
      uf.unite(static_cast<int>(i), static_cast<int>(nl + j));
    }
  std::vector<char> gone;  // a group holds a leg and a plane at least
  std::vector<Component> planes = join_groups(uf, nl + nv, at, P, gone);
  if (planes.empty()) return;
  legs = kept(legs, gone, 0);
  verticals = kept(verticals, gone, nl);
  for (Component& u : planes) verticals.push_back(std::move(u));
}

void validate(const ExtractionParams& P) {
  auto need = [](bool ok, const char* name, const char* what) {
    if (!ok) throw Error(ErrorKind::domain, std::string("extraction parameter ") + name + " " + what, name);
  };
  auto fin = [](double x) { return std::isfinite(x); };
  need(fin(P.floor_cut_m) && P.floor_cut_m >= 0 && P.floor_cut_m < 2, "floor_cut_m", "must be in [0, 2) m");
  need(fin(P.max_height_m) && P.max_height_m > P.floor_cut_m && P.max_height_m <= 10, "max_height_m",
       "must be above floor_cut_m and at most 10 m");
  need(fin(P.height_bin_m) && P.height_bin_m >= 0.001 && P.height_bin_m <= 0.2, "height_bin_m",
       "must be in [0.001, 0.2] m");
  need((P.max_height_m - P.floor_cut_m) / P.height_bin_m < 60000, "height_bin_m", "gives too many bins");
  need(fin(P.thin_cell_m) && P.thin_cell_m > 0, "thin_cell_m", "must be > 0 m");
  need(fin(P.dp_epsilon_frac) && P.dp_epsilon_frac >= 0 && P.dp_epsilon_frac < 1, "dp_epsilon_frac", "must be in [0, 1)");
  need(fin(P.peak_min_prominence_frac) && P.peak_min_prominence_frac > 0 && P.peak_min_prominence_frac < 1,
       "peak_min_prominence_frac", "must be in (0, 1)");
  need(fin(P.peak_half_width_m) && P.peak_half_width_m > 0 && P.peak_half_width_m <= 0.5, "peak_half_width_m",
       "must be in (0, 0.5] m");
  need(fin(P.vertical_window_m) && P.vertical_window_m >= 0 && P.vertical_window_m <= 1, "vertical_window_m",
       "must be in [0, 1] m");
  need(fin(P.horizontal_dominance) && P.horizontal_dominance >= 0, "horizontal_dominance", "must be >= 0");
  need(fin(P.cell_m) && P.cell_m >= 0.005 && P.cell_m <= 0.5, "cell_m", "must be in [0.005, 0.5] m");
  need(fin(P.on_top_max_rise_m) && P.on_top_max_rise_m >= 0, "on_top_max_rise_m", "must be >= 0 m");
  need(fin(P.steep_min_share) && P.steep_min_share >= 0 && P.steep_min_share <= 1, "steep_min_share", "must be in [0, 1]");
  need(P.residual_max_bands >= 0 && P.residual_max_bands <= static_cast<int>(kMaxBands), "residual_max_bands", "must be in [0, 16]");
  need(P.cluster_gap_cells >= 1 && P.cluster_gap_cells <= 10, "cluster_gap_cells", "must be in [1, 10]");
  need(P.closing_cells >= 0 && P.closing_cells <= 10, "closing_cells", "must be in [0, 10]");
  need(fin(P.min_horizontal_area_m2) && P.min_horizontal_area_m2 >= 0, "min_horizontal_area_m2", "must be >= 0");
  need(fin(P.min_vertical_span_m) && P.min_vertical_span_m > 0, "min_vertical_span_m", "must be > 0 m");
  need(P.min_cell_points >= 1, "min_cell_points", "must be >= 1");
  need(fin(P.leg_max_width_m) && P.leg_max_width_m > 0, "leg_max_width_m", "must be > 0 m");
  need(fin(P.leg_max_radius_m) && P.leg_max_radius_m > 0, "leg_max_radius_m", "must be > 0 m");
  need(fin(P.leg_min_vertical_cos) && P.leg_min_vertical_cos >= 0 && P.leg_min_vertical_cos <= 1,
       "leg_min_vertical_cos", "must be in [0, 1]");
  need(fin(P.leg_min_length_m) && P.leg_min_length_m >= 0, "leg_min_length_m", "must be >= 0 m");
  need(fin(P.leg_merge_gap_m) && P.leg_merge_gap_m >= 0 && P.leg_merge_gap_m <= 1, "leg_merge_gap_m", "must be in [0, 1] m");
  need(fin(P.leg_max_bottom_m) && P.leg_max_bottom_m >= 0, "leg_max_bottom_m", "must be >= 0 m");
  need(fin(P.corner_split_m) && P.corner_split_m > 0, "corner_split_m", "must be > 0 m");
  need(fin(P.vertical_gap_m) && P.vertical_gap_m >= P.cell_m, "vertical_gap_m", "must be at least cell_m");
  need(fin(P.max_plane_thickness_m) && P.max_plane_thickness_m > 0, "max_plane_thickness_m", "must be > 0 m");
  need(fin(P.min_vertical_area_m2) && P.min_vertical_area_m2 >= 0, "min_vertical_area_m2", "must be >= 0");
  need(fin(P.max_range_m) && P.max_range_m > 0 && P.max_range_m <= 100, "max_range_m", "must be in (0, 100] m");
  need(fin(P.reference_points) && P.reference_points >= 1, "reference_points", "must be >= 1");
  need(P.pixel_stride >= 1 && P.pixel_stride <= 8, "pixel_stride", "must be in [1, 8] pixels");
  need(fin(P.max_adapted_cell_m) && P.max_adapted_cell_m >= 0.005 && P.max_adapted_cell_m <= 0.5,
       "max_adapted_cell_m", "must be in [0.005, 0.5] m");
}

ExtractionParams effective_params(const Cloud& cloud, const ExtractionParams& params) {
  validate(params);
  ExtractionParams P = params;
  if (cloud.organized()) {
    if (P.pixel_stride > 1 || P.checkerboard) {
      // one pixel read of every k2 (points per area), k per side (per cell)
      const std::size_t k2 = static_cast<std::size_t>(P.pixel_stride) * static_cast<std::size_t>(P.pixel_stride) *
                             (P.checkerboard ? 2 : 1);
      const double k = P.pixel_stride * (P.checkerboard ? std::sqrt(2.0) : 1.0);
      auto scale = [k2](std::size_t n) { return std::max<std::size_t>(1, (n + k2 / 2) / k2); };
      P.min_horizontal_points = scale(P.min_horizontal_points);
      P.min_vertical_points = scale(P.min_vertical_points);
      P.min_leg_points = scale(P.min_leg_points);
      P.min_cell_points = std::max(1, static_cast<int>(std::lround(static_cast<double>(P.min_cell_points) / k)));
    }
    return P;
  }
  P.pixel_stride = 1;
  P.checkerboard = false;
  if (!P.adapt_density) return P;
  const double valid = static_cast<double>(cloud.count_valid());
  if (valid <= 0 || valid >= P.reference_points) return P;
  const double s = valid / P.reference_points;
  P.cell_m = std::min(std::max(P.cell_m, P.max_adapted_cell_m), P.cell_m / std::sqrt(s));
  auto scale = [s](std::size_t n) { return std::max<std::size_t>(5, static_cast<std::size_t>(std::lround(n * s))); };
  P.min_horizontal_points = scale(P.min_horizontal_points);
  P.min_vertical_points = scale(P.min_vertical_points);
  // A leg needs enough points for its PCA to mean something, however sparse the cloud.
  P.min_leg_points = std::max<std::size_t>(40, scale(P.min_leg_points));
  P.min_cell_points = std::max(1, static_cast<int>(std::lround(P.min_cell_points * std::sqrt(s))));
  return P;
}

Extraction extract(const Cloud& cloud, const ExtractionParams& params) {
  check_cloud_shape(cloud);
  const ExtractionParams P = effective_params(cloud, params);
  Extraction X;
  const auto t_all = Clock::now();
  auto t = Clock::now();
  auto stage = [&](const char* name) {
    X.timing.push_back({name, ms_since(t)});
    t = Clock::now();
  };

  // ---- binning: floor cut, height bins, floor-grid bounds --------------------------------
  Workspace& W = workspace();
  // Without keep_indices the points' cloud indices are not carried through the stages at all.
  const bool keep = P.keep_indices;
  const int nbins = static_cast<int>(std::ceil((P.max_height_m - P.floor_cut_m) / P.height_bin_m));
  // Pass 1 reads the cloud: it counts the kept points per height bin, finds the floor-grid
  // bounds and copies the kept points (index, coordinates and height bin: 20 bytes a point)
  // into one compact list. Pass 2 reads that list only and places every point straight into its
  // height-sorted slot (a counting sort) with its floor cell, recording each cell's z extent.
  // The floor is not read twice, and pass 2 reads memory sequentially (gathering the kept
  // pixels from the 3.7 MB cloud instead took longer than the copy).
  std::vector<std::uint32_t>& all_hist = W.all_hist;
  all_hist.assign(static_cast<std::size_t>(nbins), 0);
  std::size_t valid = 0, n = 0;
  float xmin = std::numeric_limits<float>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  const float fcut = static_cast<float>(P.floor_cut_m), zmaxh = static_cast<float>(P.max_height_m);
  const float inv_bin = static_cast<float>(1.0 / P.height_bin_m);
  const float range = static_cast<float>(P.max_range_m);
  const Eigen::Vector3f* xyz = cloud.xyz.data();
  // The range tests reject NaN and infinite coordinates too, so the hot loops need no
  // validity test; the count of valid points only matters when nothing was kept.
  // bin_of(p) is the height bin of a kept point, -1 for a point that is cut.
  auto bin_of = [&](const Eigen::Vector3f& p) __attribute__((always_inline)) {
    const float x = p.x(), y = p.y(), z = p.z();
    if (!(z >= fcut && z < zmaxh && std::abs(x) <= range && std::abs(y) <= range)) return -1;
    return std::min(nbins - 1, static_cast<int>((z - fcut) * inv_bin));
  };
  // Every pixel the extraction reads, in cloud order: with pixel_stride k > 1, pixels (k*i, k*j)
  // only; with checkerboard, those with i + j even.
  auto for_each_pixel = [&](auto&& f) __attribute__((always_inline)) {
    if (cloud.organized() && (P.pixel_stride > 1 || P.checkerboard)) {
      const std::size_t k = static_cast<std::size_t>(P.pixel_stride), w = cloud.width;
      const std::size_t step = P.checkerboard ? 2 * k : k;
      for (std::size_t row = 0, i = 0; row < cloud.height; row += k, ++i)
        for (std::size_t col = P.checkerboard ? (i & 1) * k : 0; col < w; col += step) f(row * w + col);
    } else {
      for (std::size_t i = 0; i < cloud.xyz.size(); ++i) f(i);
    }
  };
  // Pass 1: counts per height bin, the bounds, the kept pixels.
  std::vector<std::uint32_t>& kept_px = W.kept_px;
  std::vector<Tagged>& kept_p = W.kept_p;
  kept_px.resize(cloud.size());
  kept_p.resize(cloud.size());
  {
    std::uint32_t* kx = kept_px.data();
    Tagged* kq = kept_p.data();
    // local accumulators: the stores into the lists (floats among them) cannot alias them
    std::size_t m = 0;
    float x0 = xmin, x1 = xmax, y0 = ymin, y1 = ymax;
    for_each_pixel([&](std::size_t i) __attribute__((always_inline)) {
      const Eigen::Vector3f& p = xyz[i];
      const int b = bin_of(p);
      if (b < 0) return;
      kx[m] = static_cast<std::uint32_t>(i);
      kq[m].set(p.x(), p.y(), p.z(), static_cast<std::uint32_t>(b));
      ++m;
      ++all_hist[static_cast<std::size_t>(b)];
      x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
    });
    n = m;
    xmin = x0; xmax = x1; ymin = y0; ymax = y1;
  }
  valid = n;
  if (n == 0)  // "no valid point" is about the whole cloud, not the sample
    valid = static_cast<std::size_t>(std::count_if(cloud.xyz.begin(), cloud.xyz.end(), [](const Eigen::Vector3f& p) { return Cloud::valid(p); }));
  if (valid == 0)
    throw Error(ErrorKind::empty,
                (cloud.source.empty() ? std::string("cloud") : cloud.source) + ": the cloud has no valid point",
                cloud.source);
  const std::size_t N = n;
  X.points_above_floor = N;
  FloorGrid G;
  G.cell = P.cell_m;
  if (N > 0) {
    G.x0 = std::floor(xmin / P.cell_m) * P.cell_m - 2 * P.cell_m;
    G.y0 = std::floor(ymin / P.cell_m) * P.cell_m - 2 * P.cell_m;
    // The per-cell arrays take some 60 bytes a cell: bound the grid before allocating it.
    const double nx = (ymax - G.y0) / P.cell_m + 3, ny = (xmax - G.x0) / P.cell_m + 3;
    if (nx * ny > kMaxFloorCells)
      throw Error(ErrorKind::domain,
                  "the floor grid would have " + std::to_string(static_cast<long long>(nx)) + " x " +
                      std::to_string(static_cast<long long>(ny)) + " cells of cell_m = " + std::to_string(P.cell_m) +
                      " m (at most " + std::to_string(static_cast<long long>(kMaxFloorCells)) +
                      "): raise cell_m or lower max_range_m",
                  "cell_m");
    G.nx = static_cast<int>(nx);
    G.ny = static_cast<int>(ny);
  }
  // Pass 2, the counting sort by height bin: the kept points' index, cell and coordinates in
  // height order (stable, so cloud order within a bin). Later stages read memory sequentially,
  // and a band of bins is the contiguous range [start[lo], start[hi + 1]). Each cell's z extent
  // is gathered on the way (cells crossed by a vertical surface have a large one).
  const float gx0 = static_cast<float>(G.x0), gy0 = static_cast<float>(G.y0);
  const float inv_cell = static_cast<float>(1.0 / P.cell_m);
  const std::size_t ncell = N ? static_cast<std::size_t>(G.nx) * static_cast<std::size_t>(G.ny) : 0;
  std::vector<ZExtent>& cz = W.cz;
  cz.assign(ncell, ZExtent{});
  Kept& K = W.kept;
  K.start.assign(static_cast<std::size_t>(nbins) + 1, 0);
  for (int b = 0; b < nbins; ++b)
    K.start[static_cast<std::size_t>(b) + 1] = K.start[static_cast<std::size_t>(b)] + all_hist[static_cast<std::size_t>(b)];
  {
    std::vector<std::uint32_t>& fill = W.fill;
    fill.assign(K.start.begin(), K.start.end() - 1);
    K.idx.resize(keep ? N : 0);
    K.pt.resize(N);
    std::uint32_t* fp = fill.data();
    std::uint32_t* kidx = K.idx.data();
    Tagged* kp = K.pt.data();
    ZExtent* ze = cz.data();
    const std::uint32_t nx = static_cast<std::uint32_t>(G.nx);
    for (std::size_t k = 0; k < N; ++k) {
      const Tagged& q = kept_p[k];
      const std::uint32_t r = fp[q.tag]++;
      const int col = static_cast<int>((q.y - gy0) * inv_cell);
      const int row = static_cast<int>((q.x - gx0) * inv_cell);
      const std::uint32_t c = static_cast<std::uint32_t>(row) * nx + static_cast<std::uint32_t>(col);
      if (keep) kidx[r] = kept_px[k];
      kp[r].set(q.x, q.y, q.z, c);
      ze[c].add(q.z);
    }
  }
  // The height histogram counts the points of "thin" cells only, so that walls and other
  // vertical surfaces do not raise a broad baseline under the peaks of horizontal surfaces.
  const float thin = static_cast<float>(P.thin_cell_m);
  std::vector<std::uint8_t>& thin_cell = W.flag;
  thin_cell.resize(ncell);
  for (std::size_t c = 0; c < ncell; ++c) thin_cell[c] = cz[c].hi - cz[c].lo <= thin;
  X.height_histogram.assign(static_cast<std::size_t>(nbins), 0);
  for (int b = 0; b < nbins; ++b) {
    std::uint32_t count = 0;
    for (std::uint32_t r = K.start[static_cast<std::size_t>(b)]; r < K.start[static_cast<std::size_t>(b) + 1]; ++r)
      count += thin_cell[K.pt[r].tag];
    X.height_histogram[static_cast<std::size_t>(b)] = count;
  }
  stage("binning");

  // ---- height histogram: Douglas-Peucker, peak search -------------------------------------
  std::vector<Band> bands = find_peaks(X.height_histogram, P);
  stage("height_peaks");

  // ---- horizontal planes: per band, cells dominated by the band, clustered on the floor ----
  std::vector<std::uint8_t>& used = W.used;
  used.assign(N, 0);
  std::vector<Component> horizontals;
  std::vector<std::uint32_t>& n_band = W.n_band;
  std::vector<std::uint32_t>& n_near = W.n_near;
  std::vector<std::uint32_t>& n_above = W.n_above;
  std::vector<std::int32_t>& cell_label = W.cell_label;
  n_band.assign(ncell, 0);
  n_near.assign(ncell, 0);
  n_above.assign(ncell, 0);
  cell_label.assign(ncell, -1);
  std::vector<std::uint32_t>& touched = W.touched;
  const int win = static_cast<int>(std::lround(P.vertical_window_m / P.height_bin_m));
  const int half = half_width_bins(P);
  // steep_min_share: per cell 1 + its window points, 0 where not counted. All zero between
  // bands (each band clears the cells it set), so only growth needs zeroing.
  std::vector<std::uint32_t>& n_sight = W.n_sight;
  std::vector<std::uint32_t>& sight_touched = W.sight_touched;
  // (A call that threw on the way may have left some set: then all are cleared.)
  if (W.sight_dirty) std::fill(n_sight.begin(), n_sight.end(), 0);
  if (P.steep_min_share > 0 && n_sight.size() < ncell) n_sight.resize(ncell, 0);
  W.sight_dirty = true;
  // The cells one step before and behind cell (col, row) along the line of sight from the base
  // frame's origin (rows run along base x, columns along base y), those inside the grid.
  // (A unit step's component rounds to +-1 when it is at least 1/2: 3 a^2 >= b^2.)
  auto sight_neighbours = [&](int col, int row, int* out) __attribute__((always_inline)) {
    const Eigen::Vector2d q = G.centre(col, row);
    const double qx = q.x(), qy = q.y(), x2 = qx * qx, y2 = qy * qy;
    int n = 0;
    if (x2 + y2 <= 0.25 * G.cell * G.cell) return n;
    const int drow = 3 * x2 >= y2 ? (qx > 0 ? 1 : -1) : 0, dcol = 3 * y2 >= x2 ? (qy > 0 ? 1 : -1) : 0;
    for (int sgn : {-1, 1}) {
      const int rr = row + sgn * drow, cc = col + sgn * dcol;
      if (rr >= 0 && cc >= 0 && rr < G.ny && cc < G.nx) out[n++] = rr * G.nx + cc;
    }
    return n;
  };
  // residual_max_bands: the histogram less the points of the planes taken (see add_residual_bands)
  std::vector<std::uint32_t>& residual = W.residual;
  std::vector<std::uint32_t>& left = W.left;  // every kept point not in a plane, per bin
  if (P.residual_max_bands > 0) {
    residual = X.height_histogram;
    left = all_hist;
  }
  const std::size_t first_round = bands.size();
  for (std::size_t bi = 0; bi < bands.size(); ++bi) {
    const Band band = bands[bi];  // a copy: the vector grows after the first round
    const int wlo = std::max(0, band.lo - win), whi = std::min(nbins - 1, band.hi + win);
    touched.clear();
    // The band's points first (the cells they touch, in order), then the window around it:
    // only cells holding band points can be horizontal, so only theirs are counted there.
    const std::uint32_t rb0 = K.start[static_cast<std::size_t>(band.lo)], rb1 = K.start[static_cast<std::size_t>(band.hi) + 1];
    const bool second = bi >= first_round;
    const bool tally = !second && P.residual_max_bands > 0;
    // (These loops are written without branches on the point where they can be: which cells
    // a point falls in changes too irregularly for a branch to be predicted. A list grows by
    // writing its next entry always and advancing only when it is taken.)
    touched.resize(rb1 - rb0);  // at most one cell a point
    {
      std::uint32_t* tc = touched.data();
      std::size_t nt = 0;
      for (std::uint32_t r = rb0; r < rb1; ++r) {
        const std::uint32_t c = K.pt[r].tag;
        // a second look only offers the points left
        const std::uint32_t add = second ? std::uint32_t{used[r] == 0} : 1U;
        tc[nt] = c;
        nt += (n_band[c] == 0) & add;
        n_band[c] += add;
      }
      touched.resize(nt);
    }
    // With the steep test, the window's points are also counted (n_sight, plus one: 0 marks a
    // cell not counted) in the band's cells and their neighbours along the line of sight, but
    // for those of thin cells within peak_half_width of the band: another part of the same
    // surface.
    const bool steep = P.steep_min_share > 0;
    sight_touched.clear();
    if (steep) {
      sight_touched.resize(3 * touched.size());  // a cell and its two neighbours
      std::uint32_t* st = sight_touched.data();
      std::size_t ns = 0;
      auto mark = [&](std::uint32_t c) {  // (marks are all 1 until the counting below)
        st[ns] = c;
        ns += n_sight[c] == 0;
        n_sight[c] = 1;
      };
      for (std::uint32_t c : touched) {
        mark(c);
        const int col = G.gx(c), row = G.gy(c);
        int nb[2];
        for (int k = 0, n = sight_neighbours(col, row, nb); k < n; ++k) mark(static_cast<std::uint32_t>(nb[k]));
      }
      sight_touched.resize(ns);
    }
    const std::uint32_t rs0 = K.start[static_cast<std::size_t>(std::max(wlo, band.lo - half))];
    const std::uint32_t rs1 = K.start[static_cast<std::size_t>(std::min(whi, band.hi + half)) + 1];
    for (std::uint32_t r = K.start[static_cast<std::size_t>(wlo)]; r < rb0; ++r) {
      const std::uint32_t c = K.pt[r].tag;
      n_near[c] += n_band[c] != 0;
      if (steep) n_sight[c] += n_sight[c] != 0 && !(r >= rs0 && thin_cell[c]);
    }
    for (std::uint32_t r = rb1; r < K.start[static_cast<std::size_t>(whi) + 1]; ++r) {
      const std::uint32_t c = K.pt[r].tag;
      const std::uint32_t in = n_band[c] != 0;
      n_near[c] += in;
      n_above[c] += in;
      if (steep) n_sight[c] += n_sight[c] != 0 && !(r < rs1 && thin_cell[c]);
    }
    std::vector<detail::Cell>& hcells = W.hcells;
    std::vector<std::uint32_t>& hcell_id = W.hcell_id;
    hcells.clear();
    hcell_id.clear();
    for (std::uint32_t c : touched)
      if (n_band[c] > 0 && static_cast<double>(n_band[c]) > P.horizontal_dominance * n_near[c]) {
        hcells.emplace_back(G.gx(c), G.gy(c));
        hcell_id.push_back(c);
      }
    std::vector<int>& labels = W.labels;
    const int nl = detail::label_cells(hcells, P.cluster_gap_cells, labels);
    for (std::size_t i = 0; i < hcell_id.size(); ++i) cell_label[hcell_id[i]] = labels[i];
    // steep_min_share: a cluster most of whose cells, counted with their neighbours before and
    // behind them along the line of sight, hold more window points than band points is a
    // steep surface. (A wall seen through a sensor's depth steps: each step moves its points
    // along their rays, so the wall's other heights lie in the cells in front and behind.)
    std::vector<std::uint8_t>& is_steep = W.is_steep;
    is_steep.assign(static_cast<std::size_t>(nl), 0);
    if (steep && nl > 0) {
      std::vector<std::uint32_t>& ncells = W.ncells;
      std::vector<std::uint32_t>& nsteep = W.nsteep;
      ncells.assign(static_cast<std::size_t>(nl), 0);
      nsteep.assign(static_cast<std::size_t>(nl), 0);
      for (std::size_t i = 0; i < hcell_id.size(); ++i) {
        const std::uint32_t c = hcell_id[i];
        double window = n_sight[c] - 1.0;
        int nb[2];
        for (int k = 0, n = sight_neighbours(hcells[i].first, hcells[i].second, nb); k < n; ++k)
          window += n_sight[static_cast<std::size_t>(nb[k])] - 1.0;
        const std::size_t l = static_cast<std::size_t>(labels[i]);
        ++ncells[l];
        if (!(static_cast<double>(n_band[c]) > P.horizontal_dominance * window)) ++nsteep[l];
      }
      for (std::size_t l = 0; l < static_cast<std::size_t>(nl); ++l)
        is_steep[l] = static_cast<double>(nsteep[l]) >= P.steep_min_share * ncells[l];
    }
    for (std::uint32_t c : sight_touched) n_sight[c] = 0;
    // The surface's own border: band points in a rejected cell next to a surface cell belong to
    // that surface when what outnumbers them lies below (a table's apron or front face), not
    // above (a backrest rising from a seat's edge, a wall).
    std::vector<std::pair<std::uint32_t, int>>& border = W.border;
    border.clear();
    for (std::uint32_t c : touched) {
      if (n_band[c] == 0 || cell_label[c] >= 0 || n_above[c] > n_band[c]) continue;
      const int x = G.gx(c), y = G.gy(c);
      int l = -1;
      for (int dy = -1; dy <= 1 && l < 0; ++dy)
        for (int dx = -1; dx <= 1 && l < 0; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= G.nx || yy >= G.ny) continue;
          l = cell_label[static_cast<std::size_t>(yy) * G.nx + xx];
        }
      if (l >= 0) border.emplace_back(c, l);
    }
    for (const auto& [c, l] : border) cell_label[c] = l;
    // Each label's points: count, then place (one contiguous run per label). The count is
    // that of its cells: n_band holds each touched cell's band points not used yet (a first
    // round's bands are disjoint, so none of theirs is; a second look counted only those left).
    std::vector<std::uint32_t>& lstart = W.lstart;
    lstart.assign(static_cast<std::size_t>(nl) + 1, 0);
    const std::uint32_t r0 = K.start[static_cast<std::size_t>(band.lo)], r1 = K.start[static_cast<std::size_t>(band.hi) + 1];
    for (std::uint32_t c : touched) {
      const int l = cell_label[c];
      if (l >= 0) lstart[static_cast<std::size_t>(l) + 1] += n_band[c];
    }
    // A label too small for a plane, or steep, can give none: its points are not placed (its
    // cells lose the label, and it holds no points below).
    for (int l = 0; l < nl; ++l) {
      std::uint32_t& count = lstart[static_cast<std::size_t>(l) + 1];
      if (count < P.min_horizontal_points || is_steep[static_cast<std::size_t>(l)]) count = 0;
    }
    for (std::uint32_t c : touched) {
      const int l = cell_label[c];
      if (l >= 0 && lstart[static_cast<std::size_t>(l) + 1] == 0) cell_label[c] = -1;
    }
    for (int l = 0; l < nl; ++l) lstart[static_cast<std::size_t>(l) + 1] += lstart[static_cast<std::size_t>(l)];
    std::vector<std::uint32_t>& mk = W.member_k;
    std::vector<Eigen::Vector3f>& mp = W.member_p;
    mk.resize(lstart.back());
    mp.resize(lstart.back());
    {
      std::vector<std::uint32_t>& lf = W.fill;
      lf.assign(lstart.begin(), lstart.end() - 1);
      for (std::uint32_t r = r0; r < r1; ++r) {
        const int l = cell_label[K.pt[r].tag];
        if (l < 0 || used[r]) continue;
        const std::uint32_t j = lf[static_cast<std::size_t>(l)]++;
        mk[j] = r;
        mp[j] = K.pt[r].p();
      }
    }
    for (int l = 0; l < nl; ++l) {
      const std::uint32_t a = lstart[static_cast<std::size_t>(l)], e = lstart[static_cast<std::size_t>(l) + 1];
      if (e - a < P.min_horizontal_points || is_steep[static_cast<std::size_t>(l)]) continue;
      Component c;
      c.type = ComponentType::horizontal;
      const detail::PointSpan pts(mp.data() + a, e - a);
      const detail::Moments mo = detail::moments(pts);
      detail::shape_from_moments(mo, c);
      detail::compute_extent(pts, mo, c, P);
      if (c.area < P.min_horizontal_area_m2) continue;
      if (second && continues_a_plane(c, horizontals, P)) continue;
      for (std::uint32_t j = a; j < e; ++j) used[mk[j]] = 1;
      if (keep) {
        c.indices.resize(e - a);
        for (std::uint32_t j = a; j < e; ++j) c.indices[j - a] = K.idx[mk[j]];
      }
      if (tally) {  // the second search will look at what the first round's planes left
        int b = band.lo;  // the bin of row mk[j] (rows ascend within a label)
        for (std::uint32_t j = a; j < e; ++j) {
          while (mk[j] >= K.start[static_cast<std::size_t>(b) + 1]) ++b;
          residual[static_cast<std::size_t>(b)] -= thin_cell[K.pt[mk[j]].tag];
          --left[static_cast<std::size_t>(b)];
        }
      }
      horizontals.push_back(std::move(c));
    }
    for (std::uint32_t c : touched) { n_band[c] = 0; n_near[c] = 0; n_above[c] = 0; cell_label[c] = -1; }
    if (bi + 1 == first_round && P.residual_max_bands > 0) add_residual_bands(residual, left, P, bands);
  }
  W.sight_dirty = false;
  stage("horizontal");

  // ---- vertical planes and legs: the floor projection as a grey image ---------------------
  std::vector<Component> verticals, legs;
  if (N > 0) {
    std::vector<std::uint32_t>& count = n_band;  // reuse (all zero again)
    std::fill(cz.begin(), cz.end(), ZExtent{});
    for (std::size_t k = 0; k < N; ++k) {
      if (used[k]) continue;
      const std::uint32_t c = K.pt[k].tag;
      const float z = K.pt[k].z;
      ++count[c];
      cz[c].add(z);
    }
    // Grey image: point count of cells with a vertical extent; 3x3 smoothing; threshold.
    const int GW = G.nx, GH = G.ny;
    std::vector<std::uint32_t>& grey = n_near;  // reuse (all zero again)
    for (std::size_t c = 0; c < ncell; ++c)
      if (count[c] >= static_cast<std::uint32_t>(P.min_cell_points) && cz[c].hi - cz[c].lo >= P.min_vertical_span_m)
        grey[c] = count[c];
    detail::BitGrid& mkv = W.mask;
    mkv.reset(0, 0, GW, GH);
    for (int y = 1; y + 1 < GH; ++y) {
      const std::uint32_t* g0 = grey.data() + static_cast<std::size_t>(y - 1) * GW;
      const std::uint32_t* g1 = g0 + GW;
      const std::uint32_t* g2 = g1 + GW;
      for (int x = 1; x + 1 < GW; ++x) {
        if (g1[x] == 0) continue;
        const std::uint32_t s = g0[x - 1] + g0[x] + g0[x + 1] + g1[x - 1] + g1[x] + g1[x + 1] + g2[x - 1] + g2[x] + g2[x + 1];
        // A cell is kept when the smoothed image is bright enough and the cell itself is
        // vertical; the closing then joins broken lines.
        if (s >= static_cast<std::uint32_t>(2 * P.min_cell_points)) mkv.set(x, y);
      }
    }
    mkv.close(1);
    // Mask cells in row-major order, and their blobs (8-connected components: the mask's runs
    // joined, numbered in the order of their first cell).
    std::vector<detail::Cell>& vcells = W.vcells;
    std::vector<std::uint32_t>& vcell_id = W.vcell_id;
    vcells.clear();
    vcell_id.clear();
    detail::GridRuns& mruns = W.runs;
    mruns.label(mkv, 1);
    std::vector<int>& labels = W.vlabels;
    labels.clear();
    std::vector<int>& blob_of = W.root_of;  // root run -> blob
    blob_of.assign(mruns.runs.size(), -1);
    int nb = 0;
    for (std::size_t r = 0; r < mruns.runs.size(); ++r) {
      const auto& R = mruns.runs[r];
      int& b = blob_of[static_cast<std::size_t>(mruns.find(static_cast<int>(r)))];
      if (b < 0) b = nb++;
      for (int x = R.x0; x <= R.x1; ++x) {
        vcells.emplace_back(x, R.y);
        vcell_id.push_back(static_cast<std::uint32_t>(R.y) * GW + x);
        labels.push_back(b);
      }
    }
    std::vector<Eigen::Vector2d>& pos = W.pos;
    pos.resize(vcells.size());
    for (std::size_t i = 0; i < vcells.size(); ++i)
      pos[i] = G.centre(vcells[i].first, vcells[i].second);
    // The cells of each blob (in row-major order), then its line segments (cells only). Blobs
    // and segments too small for a leg are dropped before any point is touched.
    std::vector<std::uint32_t>& bstart = W.lstart;
    bstart.assign(static_cast<std::size_t>(nb) + 1, 0);
    for (int l : labels) ++bstart[static_cast<std::size_t>(l) + 1];
    for (int b = 0; b < nb; ++b) bstart[static_cast<std::size_t>(b) + 1] += bstart[static_cast<std::size_t>(b)];
    std::vector<int>& bcells = W.bcells;
    bcells.resize(vcells.size());
    {
      std::vector<std::uint32_t>& bfill = W.fill;
      bfill.assign(bstart.begin(), bstart.end() - 1);
      for (std::size_t i = 0; i < vcells.size(); ++i) bcells[bfill[static_cast<std::size_t>(labels[i])]++] = static_cast<int>(i);
    }
    auto points_of = [&](const std::vector<int>& cells) {
      std::size_t n = 0;
      for (int i : cells) n += count[vcell_id[static_cast<std::size_t>(i)]];
      return n;
    };
    std::vector<Segment>& segs = W.segs;
    segs.clear();
    {
      std::vector<Segment> blob_segs;
      std::vector<int> cells;
      for (int b = 0; b < nb; ++b) {
        std::size_t npts = 0;
        for (std::uint32_t j = bstart[static_cast<std::size_t>(b)]; j < bstart[static_cast<std::size_t>(b) + 1]; ++j)
          npts += count[vcell_id[static_cast<std::size_t>(bcells[j])]];
        if (npts < P.min_leg_points) continue;
        cells.assign(bcells.begin() + bstart[static_cast<std::size_t>(b)], bcells.begin() + bstart[static_cast<std::size_t>(b) + 1]);
        blob_segs.clear();
        split_lines(pos, cells.data(), cells.size(), 0, P, blob_segs);
        for (Segment& s : blob_segs)
          if (points_of(s.cells) >= P.min_leg_points) segs.push_back(std::move(s));
      }
    }
    // The points of every segment as one contiguous run, in height order (counting sort by
    // segment: few destinations, so the writes stay in cache; cstart[s] starts segment s).
    std::vector<std::int32_t>& cell_index = cell_label;  // cell -> its segment (all -1 again)
    std::vector<std::uint32_t>& cstart = W.cstart;
    cstart.assign(segs.size() + 1, 0);
    for (std::size_t si = 0; si < segs.size(); ++si) {
      std::uint32_t ns = 0;
      for (int i : segs[si].cells) {
        const std::uint32_t c = vcell_id[static_cast<std::size_t>(i)];
        cell_index[c] = static_cast<std::int32_t>(si);
        ns += count[c];
      }
      cstart[si + 1] = cstart[si] + ns;
    }
    std::vector<std::uint32_t>& cpts = W.cpts;
    std::vector<Eigen::Vector3f>& cxyz = W.cxyz;
    cpts.resize(cstart.back());
    cxyz.resize(cstart.back());
    {
      std::vector<std::uint32_t>& fill = W.fill;
      fill.assign(cstart.begin(), cstart.end() - 1);
      // Consecutive points mostly go to the same segment: its fill position is kept in a
      // register (a counter in memory would chain every point to the previous one's store).
      std::int32_t cur = -1;
      std::uint32_t r = 0;
      for (std::size_t k = 0; k < N; ++k) {
        if (used[k]) continue;
        const std::int32_t ci = cell_index[K.pt[k].tag];
        if (ci < 0) continue;
        if (ci != cur) {
          if (cur >= 0) fill[static_cast<std::size_t>(cur)] = r;
          cur = ci;
          r = fill[static_cast<std::size_t>(ci)];
        }
        if (keep) cpts[r] = K.idx[k];
        cxyz[r] = K.pt[k].p();
        ++r;
      }
    }
    for (const Segment& s : segs)
      for (int i : s.cells) cell_index[vcell_id[static_cast<std::size_t>(i)]] = -1;
    stage("vertical_image");

    // A piece becomes a leg (first PCA axis vertical, the others small, tall enough) or a
    // vertical plane (thin, normal roughly horizontal, large enough); anything else is clutter.
    // `known` holds the points' moments when the caller already has them.
    auto emit = [&](const std::uint32_t* ids, detail::PointSpan pts, const detail::Moments* known = nullptr) {
      Component c;
      c.type = ComponentType::vertical;
      const detail::Moments mo = known ? *known : detail::moments(pts);
      detail::shape_from_moments(mo, c);
      const bool leg = c.points >= P.min_leg_points &&
                       std::abs(c.pca_vectors(0, 2)) >= P.leg_min_vertical_cos &&
                       std::sqrt(c.pca_values(1)) <= P.leg_max_radius_m &&
                       c.z_max - c.z_min >= P.leg_min_length_m && c.z_min <= P.leg_max_bottom_m;
      const bool plane = !leg && c.points >= P.min_vertical_points &&
                         std::sqrt(c.pca_values(2)) <= P.max_plane_thickness_m &&
                         std::abs(c.pca_vectors(2, 2)) <= 0.5;
      if (!leg && !plane) return;
      detail::compute_extent(pts, mo, c, P);
      if (!leg && c.area < P.min_vertical_area_m2) return;
      if (keep) c.indices.assign(ids, ids + pts.size());
      if (leg) {
        c.type = ComponentType::leg;
        legs.push_back(std::move(c));
      } else {
        verticals.push_back(std::move(c));
      }
    };
    const int reach = std::max(1, static_cast<int>(std::lround(P.vertical_gap_m / P.cell_m)) - 1);
    // The own-plane grid of the segment being processed: gw x gh cells from (gu0, gz0); `at`
    // holds the run of every occupied cell, gidx the cell of every point.
    std::vector<int>& at = W.at;
    std::vector<std::uint32_t>& gidx = W.gidx;
    detail::GridRuns& runs = W.runs;
    int gw = 0, gh = 0, gu0 = 0, gz0 = 0;
    std::vector<int>& run_label = W.run_label;  // run -> piece
    // A piece standing on legs is split where its width jumps (leg_split_row, on the piece's
    // own-plane cells: the runs of piece q, or all runs when q < 0).
    auto split_row = [&](int q) {
      int umin = INT_MAX, umax = INT_MIN, zmin = INT_MAX, zmax = INT_MIN;
      for (std::size_t r = 0; r < runs.runs.size(); ++r) {
        if (q >= 0 && run_label[r] != q) continue;
        const auto& R = runs.runs[r];
        umin = std::min(umin, R.x0); umax = std::max(umax, R.x1);
        zmin = std::min(zmin, R.y); zmax = std::max(zmax, R.y);
      }
      if (umin > umax) return INT_MIN;
      std::vector<int>& width = W.width;
      width.assign(static_cast<std::size_t>(zmax - zmin + 1), 0);
      for (std::size_t r = 0; r < runs.runs.size(); ++r) {
        if (q >= 0 && run_label[r] != q) continue;
        const auto& R = runs.runs[r];
        width[static_cast<std::size_t>(R.y - zmin)] += R.x1 - R.x0 + 1;
      }
      return leg_split_row(umax - umin + 1, width, gz0 + zmin, P);
    };
    // Emits a piece, split first into the plane above `row` and the legs below when it stands on legs.
    auto emit_piece = [&](const std::uint32_t* ids, detail::PointSpan pts, const std::uint32_t* g, int row,
                          const detail::Moments* known) {
      if (pts.size() < P.min_leg_points) return;
      if (row == INT_MIN) {
        emit(ids, pts, known);
        return;
      }
      Piece upper, lower;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const int iz = gz0 + static_cast<int>(g[j] / static_cast<std::uint32_t>(gw));
        const int iu = gu0 + static_cast<int>(g[j] % static_cast<std::uint32_t>(gw));
        Piece& dst = iz < row ? lower : upper;
        dst.ids.push_back(ids[j]);
        dst.pts.push_back(pts[j]);
        dst.uz.push_back({iu, iz});
      }
      if (upper.ids.size() >= P.min_leg_points) emit(upper.ids.data(), upper.pts);
      std::vector<int> ll;
      const int nlegs = detail::label_cells(lower.uz, reach, ll);
      std::vector<Piece> legs_of(static_cast<std::size_t>(nlegs));
      for (std::size_t j = 0; j < lower.ids.size(); ++j) {
        legs_of[static_cast<std::size_t>(ll[j])].ids.push_back(lower.ids[j]);
        legs_of[static_cast<std::size_t>(ll[j])].pts.push_back(lower.pts[j]);
      }
      for (Piece& lg : legs_of)
        if (lg.ids.size() >= P.min_leg_points) emit(lg.ids.data(), lg.pts);
    };
    const float inv = static_cast<float>(1.0 / P.cell_m);
    for (std::size_t si = 0; si < segs.size(); ++si) {
      const Segment& s = segs[si];
      // Own-plane clustering: (u along the chord, z) grid; separate pieces become separate
      // components (planes on one line at different heights, a leg under a plane).
      Eigen::Vector2d dir = s.b - s.a;
      if (dir.norm() < 1e-9) dir = Eigen::Vector2d(1, 0);
      dir.normalize();
      const std::uint32_t r0 = cstart[si], ns = cstart[si + 1] - r0;
      const std::uint32_t* ids = cpts.data() + r0;
      const detail::PointSpan pts(cxyz.data() + r0, ns);
      const float ax = static_cast<float>(s.a.x()), ay = static_cast<float>(s.a.y());
      const float dx = static_cast<float>(dir.x()), dy = static_cast<float>(dir.y());
      // The grid's extent from the cells: a point lies within a cell diagonal of its cell's
      // centre (a margin of 3 cells in u), and within its cell's z extent.
      {
        float umin = std::numeric_limits<float>::max(), umax = -umin, zlo = umin, zhi = -umin;
        for (int i : s.cells) {
          const Eigen::Vector2d& c = pos[static_cast<std::size_t>(i)];
          const float u = (static_cast<float>(c.x()) - ax) * dx + (static_cast<float>(c.y()) - ay) * dy;
          umin = std::min(umin, u); umax = std::max(umax, u);
          const std::uint32_t id = vcell_id[static_cast<std::size_t>(i)];
          zlo = std::min(zlo, cz[id].lo); zhi = std::max(zhi, cz[id].hi);
        }
        gu0 = static_cast<int>(std::floor(umin * inv)) - 3;
        gw = static_cast<int>(std::floor(umax * inv)) + 3 - gu0 + 1;
        gz0 = static_cast<int>(zlo * inv) - 1;
        gh = static_cast<int>(zhi * inv) + 1 - gz0 + 1;
      }
      at.assign(static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh), -1);
      gidx.resize(ns);
      for (std::size_t j = 0; j < ns; ++j) {
        const Eigen::Vector3f& p = pts[j];
        const float u = (p.x() - ax) * dx + (p.y() - ay) * dy;
        // Truncation of a positive value is the floor (u shifted by 65536 cells, more than
        // max_range_m allows; z >= floor_cut_m >= 0). The clamps never bind (margins above).
        const int iu = std::clamp(static_cast<int>(u * inv + 65536.f) - 65536 - gu0, 0, gw - 1);
        const int iz = std::clamp(static_cast<int>(p.z() * inv) - gz0, 0, gh - 1);
        const std::uint32_t g = static_cast<std::uint32_t>(iz) * static_cast<std::uint32_t>(gw) + static_cast<std::uint32_t>(iu);
        gidx[j] = g;
        at[g] = -2;
      }
      // Connected pieces with a gap tolerance; a piece standing on legs is split where its
      // width jumps, and its legs are separated again.
      const int npieces = runs.label(at, gw, gh, reach);
      run_label.assign(runs.runs.size(), -1);
      if (npieces == 1) {
        detail::Moments& mo = W.moments;
        mo.start(pts[0]);
        mo.add_all(pts.begin(), ns);
        emit_piece(ids, pts, gidx.data(), split_row(-1), &mo);
        continue;
      }
      // Pieces numbered in the order of their first point (run_label: run -> piece).
      std::vector<int>& root_of = W.root_of;
      root_of.resize(runs.runs.size());
      for (std::size_t r = 0; r < runs.runs.size(); ++r) root_of[r] = runs.find(static_cast<int>(r));
      std::vector<int>& ul = W.ul;
      ul.resize(ns);
      std::vector<std::uint32_t>& psize = W.psize;
      psize.clear();
      {
        // Consecutive points mostly lie in one piece: its label and count stay in registers
        // until the piece changes (as in the segment placement above).
        int cur_root = -1, l = -1;
        std::uint32_t nl = 0;
        for (std::size_t j = 0; j < ns; ++j) {
          const int root = root_of[static_cast<std::size_t>(at[gidx[j]])];
          if (root != cur_root) {
            if (l >= 0) psize[static_cast<std::size_t>(l)] += nl;
            int& rl = run_label[static_cast<std::size_t>(root)];
            if (rl < 0) {
              rl = static_cast<int>(psize.size());
              psize.push_back(0);
            }
            cur_root = root;
            l = rl;
            nl = 0;
          }
          ++nl;
          ul[j] = l;
        }
        if (l >= 0) psize[static_cast<std::size_t>(l)] += nl;
      }
      const int nq = static_cast<int>(psize.size());
      for (std::size_t r = 0; r < runs.runs.size(); ++r) run_label[r] = run_label[static_cast<std::size_t>(root_of[r])];
      // The points of the pieces large enough to matter, placed piece by piece (counting sort,
      // segment order kept within a piece).
      std::vector<std::uint32_t>& pstart = W.pstart;
      pstart.assign(static_cast<std::size_t>(nq) + 1, 0);
      for (int q = 0; q < nq; ++q)
        pstart[static_cast<std::size_t>(q) + 1] = pstart[static_cast<std::size_t>(q)] +
            (psize[static_cast<std::size_t>(q)] >= P.min_leg_points ? psize[static_cast<std::size_t>(q)] : 0);
      const std::uint32_t placed = pstart.back();
      if (placed == 0) continue;
      std::vector<std::uint32_t>& pids = W.seg_ids;
      std::vector<Eigen::Vector3f>& ppts = W.seg_pts;
      std::vector<std::uint32_t>& pg = W.pgidx;
      pids.resize(placed);
      ppts.resize(placed);
      pg.resize(placed);
      {
        std::vector<std::uint32_t>& pf = W.fill;
        pf.assign(pstart.begin(), pstart.end() - 1);
        int cur = -1;
        bool big = false;
        std::uint32_t d = 0;  // the fill position of piece cur, in a register
        for (std::size_t j = 0; j < ns; ++j) {
          const int q = ul[j];
          if (q != cur) {
            if (cur >= 0 && big) pf[static_cast<std::size_t>(cur)] = d;
            cur = q;
            big = psize[static_cast<std::size_t>(q)] >= P.min_leg_points;
            d = pf[static_cast<std::size_t>(q)];
          }
          if (!big) continue;
          if (keep) pids[d] = ids[j];
          ppts[d] = pts[j];
          pg[d] = gidx[j];
          ++d;
        }
      }
      for (int q = 0; q < nq; ++q) {
        const std::uint32_t a = pstart[static_cast<std::size_t>(q)], e = pstart[static_cast<std::size_t>(q) + 1];
        if (e - a < P.min_leg_points) continue;
        const detail::PointSpan qp(ppts.data() + a, e - a);
        const detail::Moments qm = detail::moments(qp);
        emit_piece(pids.data() + a, qp, pg.data() + a, split_row(q), &qm);
      }
    }
    stage("vertical_segments");
  } else {
    stage("vertical_image");
    stage("vertical_segments");
  }

  for (Component& c : detail::merge_side_by_side_legs(legs, P)) verticals.push_back(std::move(c));
  detail::merge_legs_into_planes(legs, verticals, P);

  // ---- tops cut by the image's border --------------------------------------------------------
  {
    const std::vector<Eigen::Vector3f> edge = border_points(cloud);
    mark_cut_tops(edge, P.cell_m, verticals);
    mark_cut_tops(edge, P.cell_m, legs);
  }

  // ---- naming and order ---------------------------------------------------------------------
  // Largest first; equal areas (counted in whole cells, so ties are common among small
  // components) by position, so that ids do not depend on the order the stages met them in.
  auto by_position = [](const Component& a, const Component& b) {
    return a.center.x() != b.center.x() ? a.center.x() < b.center.x() : a.center.y() < b.center.y();
  };
  auto by_area = [&](const Component& a, const Component& b) { return a.area != b.area ? a.area > b.area : by_position(a, b); };
  std::sort(horizontals.begin(), horizontals.end(), by_area);
  std::sort(verticals.begin(), verticals.end(), by_area);
  std::sort(legs.begin(), legs.end(), by_position);
  int k = 0;
  for (auto& c : horizontals) c.id = "h" + std::to_string(k++);
  k = 0;
  for (auto& c : verticals) c.id = "v" + std::to_string(k++);
  k = 0;
  for (auto& c : legs) c.id = "l" + std::to_string(k++);
  for (auto* group : {&horizontals, &verticals, &legs})
    for (auto& c : *group) X.components.push_back(std::move(c));
  stage("output");
  X.total_ms = ms_since(t_all);
  return X;
}

// ---- tops hidden by a nearer surface ----------------------------------------------------------

namespace {

// A pinhole camera fitted to an organized cloud: pixel (col, row) of a point p in the sensor
// frame is (fx p.x / p.z + cx, fy p.y / p.z + cy). Fitted by least squares on the valid pixels
// of every 16th row and column; `ok` only when the fit is exact to within half a pixel RMS (an
// optical-frame image).
struct Pinhole {
  bool ok = false;
  double fx = 0, cx = 0, fy = 0, cy = 0;
};

Pinhole fit_pinhole(const Cloud& base, const Eigen::Matrix3d& Rt, const Eigen::Vector3d& t) {
  Pinhole cam;
  if (!base.organized() || base.width < 16 || base.height < 16) return cam;
  const std::size_t step = 16;
  // pixel (row, col) of the grid: its normalized coordinates a = x / z, b = y / z in the sensor
  // frame; false for an invalid pixel
  auto normalized = [&](std::size_t row, std::size_t col, double& a, double& b) {
    const Eigen::Vector3f& q = base.xyz[row * base.width + col];
    if (!Cloud::valid(q)) return false;
    const Eigen::Vector3d s = Rt * (q.cast<double>() - t);
    if (!(s.z() > 1e-3)) return false;
    a = s.x() / s.z();
    b = s.y() / s.z();
    return true;
  };
  // sums for col = fx a + cx and row = fy b + cy
  double n = 0, sa = 0, saa = 0, sc = 0, sac = 0, sb = 0, sbb = 0, sr = 0, sbr = 0, a, b;
  for (std::size_t row = step / 2; row < base.height; row += step)
    for (std::size_t col = step / 2; col < base.width; col += step) {
      if (!normalized(row, col, a, b)) continue;
      const double c = static_cast<double>(col), r = static_cast<double>(row);
      n += 1; sa += a; saa += a * a; sc += c; sac += a * c; sb += b; sbb += b * b; sr += r; sbr += b * r;
    }
  if (n < 16) return cam;
  const double da = n * saa - sa * sa, db = n * sbb - sb * sb;
  if (!(std::abs(da) > 1e-12 && std::abs(db) > 1e-12)) return cam;
  cam.fx = (n * sac - sa * sc) / da;
  cam.cx = (sc - cam.fx * sa) / n;
  cam.fy = (n * sbr - sb * sr) / db;
  cam.cy = (sr - cam.fy * sb) / n;
  double se = 0;
  for (std::size_t row = step / 2; row < base.height; row += step)
    for (std::size_t col = step / 2; col < base.width; col += step) {
      if (!normalized(row, col, a, b)) continue;
      const double eu = cam.fx * a + cam.cx - static_cast<double>(col), ev = cam.fy * b + cam.cy - static_cast<double>(row);
      se += eu * eu + ev * ev;
    }
  cam.ok = std::sqrt(se / n) <= 0.5;
  return cam;
}

}  // namespace

// A vertical plane's top edge is its own only where the image shows, right above it, the
// surface behind it (a chest's top, the wall) or nothing. Where it shows a nearer surface (a
// far wall seen under a table's top) or ends (the border), z_max is where the view stops. At
// 16 points along the middle 80 % of the top edge (its footprint's extent along the plane, at
// z_max), the pixel is found with a pinhole camera fitted to the cloud (no fit, no flag) and
// the image is walked up (the direction in which z rises) for up to 12 pixels, past invalid
// pixels and pixels still on the plane (within 0.05 m + 2 % of the range of it, no higher than
// z_max + 0.02 m). The first other pixel decides: nearer than the plane by more than 0.25 m +
// 3 % of the range, or the image's top or bottom row passed, hides that point. The top is
// hidden when at least 3 points, and at least half of those decided, are. A side border ends
// the walk undecided (it cuts a side, not the top). Each plane costs at most 16 x 13 pixels.
void mark_hidden_tops(const Cloud& base, const Eigen::Matrix4d& sensor_to_base, std::vector<Component>& comps) {
  check_cloud_shape(base);
  const Eigen::Matrix3d Rt = sensor_to_base.topLeftCorner<3, 3>().transpose();
  const Eigen::Vector3d t = sensor_to_base.topRightCorner<3, 1>();
  bool fitted = false;
  Pinhole cam;
  const int w = static_cast<int>(base.width), h = static_cast<int>(base.height);
  // the pixel of base-frame point q (perhaps off the image), false when q is behind the sensor
  auto pixel = [&](const Eigen::Vector3d& q, double& u, double& v) {
    const Eigen::Vector3d s = Rt * (q - t);
    if (!(s.z() > 1e-3)) return false;
    u = cam.fx * s.x() / s.z() + cam.cx;
    v = cam.fy * s.y() / s.z() + cam.cy;
    return true;
  };
  const Eigen::Vector2d S = t.head<2>();
  constexpr int kSamples = 16, kSteps = 12;
  for (Component& c : comps) {
    c.top_hidden = c.top_cut;
    if (c.type != ComponentType::vertical || c.top_cut || c.footprint.size() < 2 || c.normal_xy.norm() <= 0.5) continue;
    if (!fitted) {
      cam = fit_pinhole(base, Rt, t);
      fitted = true;
    }
    if (!cam.ok) continue;
    Eigen::Vector2d n = c.normal_xy.normalized();
    if (n.dot(S - c.center.head<2>()) < 0) n = -n;  // towards the sensor
    const Eigen::Vector2d tg(-n.y(), n.x());
    const detail::Interval along = detail::extent_along(c.footprint, tg);
    const double lo = along.lo, hi = along.hi;
    const double off = c.center.head<2>().dot(n);
    int hits = 0, decided = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double s = lo + (hi - lo) * (0.1 + 0.8 * (i + 0.5) / kSamples);
      const Eigen::Vector2d xy = n * off + tg * s;
      const Eigen::Vector3d q(xy.x(), xy.y(), c.z_max);
      double u0, v0, u1, v1;
      // the direction of "up" in the image, from the pixel 0.1 m below (the top is near the
      // image's border more often than its foot)
      if (!pixel(q, u0, v0) || !pixel(q - Eigen::Vector3d(0, 0, 0.1), u1, v1)) continue;
      if (!(u1 >= 0 && v1 >= 0 && u1 < w && v1 < h)) continue;  // its foot off the image: no say
      double du = u0 - u1, dv = v0 - v1;
      const double len = std::hypot(du, dv);
      if (!(len > 1e-6)) continue;
      du /= len; dv /= len;  // one pixel up the image's picture of the vertical
      const double range = (q.head<2>() - S).norm();
      const double on_tol = 0.05 + 0.02 * range, front = 0.25 + 0.03 * range;
      for (int k = 0; k <= kSteps; ++k) {
        const int pu = static_cast<int>(std::lround(u0 + k * du)), pv = static_cast<int>(std::lround(v0 + k * dv));
        if (pu < 0 || pu >= w) break;  // a side of the image: no say
        if (pv < 0 || pv >= h) {  // the image ends right above: hidden too
          ++decided;
          ++hits;
          break;
        }
        const Eigen::Vector3f& p = base.xyz[static_cast<std::size_t>(pv) * base.width + static_cast<std::size_t>(pu)];
        if (!Cloud::valid(p)) continue;
        const double d = (p.head<2>().cast<double>() - xy).dot(n);
        if (std::abs(d) <= on_tol && p.z() <= c.z_max + 0.02) continue;  // still on the plane
        ++decided;
        if (d > front) ++hits;  // a nearer surface right above: it hides the top
        break;
      }
    }
    c.top_hidden = hits >= 3 && 2 * hits >= decided;
  }
}

}  // namespace domus
