// Occupancy grids above supporting surfaces (see domus/occupancy.hpp). Written by hand rather
// than with PCL: the grid is a 2D histogram of a few thousand cells over one polygon, and the
// free-spot search is an exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012)
// over it; neither needs a point-cloud library, and keeping PCL out keeps this file cheap.
#include "domus/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/levelling.hpp"

namespace domus {
namespace {

[[noreturn]] void domain(const std::string& what, const std::string& culprit) {
  throw Error(ErrorKind::domain, what, culprit);
}

bool finite(double v) { return std::isfinite(v); }

// Crossing-number test; the polygon may be convex or not.
bool inside_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

constexpr double kInf = 1e20;

// 1D squared distance transform of f (Felzenszwalb & Huttenlocher), in place.
void dt1d(std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  if (n == 0) return;
  d.assign(n, 0);
  v.assign(n, 0);
  z.assign(n + 1, 0);
  int k = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto cross = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = cross(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int p = v[k];
    d[q] = double(q - p) * (q - p) + f[p];
  }
  f.swap(d);
}

// Squared distance [cells^2] from every cell of a w x h grid to the nearest blocked cell.
std::vector<double> squared_distance(const std::vector<char>& blocked, int w, int h) {
  std::vector<double> g(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = blocked[i] ? 0.0 : kInf;
  std::vector<double> f, d, z;
  std::vector<int> v;
  for (int x = 0; x < w; ++x) {
    f.resize(h);
    for (int y = 0; y < h; ++y) f[y] = g[static_cast<std::size_t>(y) * w + x];
    dt1d(f, d, v, z);
    for (int y = 0; y < h; ++y) g[static_cast<std::size_t>(y) * w + x] = f[y];
  }
  for (int y = 0; y < h; ++y) {
    f.assign(g.begin() + static_cast<std::ptrdiff_t>(y) * w, g.begin() + static_cast<std::ptrdiff_t>(y + 1) * w);
    dt1d(f, d, v, z);
    std::copy(f.begin(), f.end(), g.begin() + static_cast<std::ptrdiff_t>(y) * w);
  }
  return g;
}

}  // namespace

std::size_t OccupancyGrid::count(char code) const {
  std::size_t n = 0;
  for (const auto& r : cells) n += static_cast<std::size_t>(std::count(r.begin(), r.end(), code));
  return n;
}

void validate_grid(const OccupancyGrid& g) {
  if (!(g.cell_m > 0) || !finite(g.cell_m) || !finite(g.x0_m) || !finite(g.y0_m))
    domain("occupancy grid: cell must be > 0 and the origin finite", "occupancy_grid");
  if (g.cols < 0 || g.rows < 0) domain("occupancy grid: cols and rows must be >= 0", "occupancy_grid");
  if (static_cast<int>(g.cells.size()) != g.rows)
    domain("occupancy grid: the number of row strings must equal rows", "occupancy_grid");
  for (const auto& r : g.cells) {
    if (static_cast<int>(r.size()) != g.cols)
      domain("occupancy grid: every row string must have cols characters", "occupancy_grid");
    for (char c : r)
      if (c != occupancy_code::outside && c != occupancy_code::unseen && c != occupancy_code::free &&
          c != occupancy_code::clutter)
        domain(std::string("occupancy grid: unknown cell code '") + c + "' (known: ' ', '?', '.', '#')",
               "occupancy_grid");
  }
}

OccupancyGrid surface_occupancy(const Cloud& cloud, const Eigen::Matrix4d& T, const SurfacePlane& plane,
                                const OccupancyParams& p) {
  check_cloud_shape(cloud);
  check_rigid_transform(T);  // a scaled or sheared matrix would give a grid of the wrong size
  if (!(p.cell_m >= 0.005 && p.cell_m <= 0.2)) domain("occupancy cell must be in [0.005, 0.2] m", "cell");
  if (!(p.min_above_m >= 0) || !finite(p.min_above_m)) domain("min_above must be >= 0 m", "min_above");
  if (!(p.max_above_m > p.min_above_m) || !finite(p.max_above_m))
    domain("max_above must be finite and above min_above", "max_above");
  if (!(p.noise_factor >= 0) || !finite(p.noise_factor)) domain("noise_factor must be >= 0", "noise_factor");
  if (!(p.plane_dev_m >= 0) || !finite(p.plane_dev_m)) domain("plane deviation must be >= 0 m", "plane_dev");
  if (p.min_clutter_points < 1) domain("min_clutter_points must be >= 1", "min_clutter_points");
  if (p.closing_cells < 0 || p.closing_cells > 5) domain("closing_cells must be in [0, 5]", "closing_cells");
  if (plane.polygon.size() < 3) domain("a surface polygon needs at least 3 vertices", "polygon");
  for (const auto& v : plane.polygon)
    if (!finite(v.x()) || !finite(v.y())) domain("a surface polygon vertex is not finite", "polygon");
  const Eigen::Vector3d n = plane.normal.normalized();
  if (!n.allFinite() || n.z() < 0.5 || !plane.point.allFinite())
    domain("a surface plane needs a finite point and an upward normal (z > 0.5)", "plane");
  if (!T.allFinite()) domain("the transform is not finite", "transform");

  Eigen::Vector2d lo = plane.polygon[0], hi = plane.polygon[0];
  for (const auto& v : plane.polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  OccupancyGrid g;
  g.cell_m = p.cell_m;
  g.x0_m = std::floor(lo.x() / p.cell_m) * p.cell_m;
  g.y0_m = std::floor(lo.y() / p.cell_m) * p.cell_m;
  const double wc = std::ceil((hi.x() - g.x0_m) / p.cell_m), hc = std::ceil((hi.y() - g.y0_m) / p.cell_m);
  if (!(wc * hc <= static_cast<double>(p.max_cells)))
    domain("the surface polygon is too large for an occupancy grid", "polygon");
  g.cols = std::max(1, static_cast<int>(wc));
  g.rows = std::max(1, static_cast<int>(hc));
  const std::size_t ncell = static_cast<std::size_t>(g.cols) * g.rows;

  std::vector<char> in(ncell, 0);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) in[static_cast<std::size_t>(r) * g.cols + c] = inside_polygon(plane.polygon, g.centre(c, r));

  g.clutter_from_m = std::max(p.min_above_m, p.noise_factor * p.plane_dev_m);
  if (g.clutter_from_m >= p.max_above_m) g.clutter_from_m = p.max_above_m * 0.5;
  std::vector<std::uint32_t> surface(ncell, 0), above(ncell, 0);
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>().cast<float>();
  for (const auto& ps : cloud.xyz) {
    if (!Cloud::valid(ps)) continue;
    const Eigen::Vector3f q = R * ps + t;
    const int c = static_cast<int>(std::floor((q.x() - g.x0_m) / g.cell_m));
    const int r = static_cast<int>(std::floor((q.y() - g.y0_m) / g.cell_m));
    if (c < 0 || r < 0 || c >= g.cols || r >= g.rows) continue;
    const std::size_t i = static_cast<std::size_t>(r) * g.cols + c;
    if (!in[i]) continue;
    const double zp = plane.point.z() - (n.x() * (q.x() - plane.point.x()) + n.y() * (q.y() - plane.point.y())) / n.z();
    const double dz = (q.z() - zp) * n.z();  // distance along the normal
    if (dz >= g.clutter_from_m && dz <= p.max_above_m) ++above[i];
    else if (std::abs(dz) < g.clutter_from_m) ++surface[i];
  }

  // Seen surface, with small holes (sparse sampling at grazing angles) closed.
  std::vector<char> seen(ncell, 0);
  for (std::size_t i = 0; i < ncell; ++i) seen[i] = surface[i] > 0;
  const int rc = p.closing_cells;
  if (rc > 0) {
    std::vector<char> dil(ncell, 0), ero(ncell, 0);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        bool any = false;
        for (int dr = -rc; dr <= rc && !any; ++dr)
          for (int dc = -rc; dc <= rc && !any; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr >= 0 && cc >= 0 && rr < g.rows && cc < g.cols) any = seen[static_cast<std::size_t>(rr) * g.cols + cc];
          }
        dil[static_cast<std::size_t>(r) * g.cols + c] = any;
      }
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        bool all = true;
        for (int dr = -rc; dr <= rc && all; ++dr)
          for (int dc = -rc; dc <= rc && all; ++dc) {
            const int rr = r + dr, cc = c + dc;
            // Beyond the grid counts as dilated, so the border is not eroded away.
            if (rr >= 0 && cc >= 0 && rr < g.rows && cc < g.cols) all = dil[static_cast<std::size_t>(rr) * g.cols + cc];
          }
        ero[static_cast<std::size_t>(r) * g.cols + c] = all;
      }
    for (std::size_t i = 0; i < ncell; ++i) seen[i] = seen[i] || ero[i];
  }

  g.cells.assign(g.rows, std::string(g.cols, occupancy_code::outside));
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * g.cols + c;
      char code = occupancy_code::outside;
      if (in[i]) {
        if (above[i] >= p.min_clutter_points) code = occupancy_code::clutter;
        else if (seen[i]) code = occupancy_code::free;
        else code = occupancy_code::unseen;
      }
      g.cells[r][c] = code;
    }
  return g;
}

std::optional<FreeRegion> free_region(const OccupancyGrid& g, const FreeSpotParams& p) {
  validate_grid(g);
  if (!(p.object_radius_m > 0) || !finite(p.object_radius_m)) domain("object radius must be > 0 m", "radius");
  if (!(p.clutter_margin_m >= 0) || !finite(p.clutter_margin_m)) domain("clutter margin must be >= 0 m", "clutter_margin");
  if (!(p.edge_margin_m >= 0) || !finite(p.edge_margin_m)) domain("edge margin must be >= 0 m", "edge_margin");
  if (g.cols == 0 || g.rows == 0) return std::nullopt;
  // Padded by one outside cell on every side: beyond the grid is outside.
  const int w = g.cols + 2, h = g.rows + 2;
  std::vector<char> edge(static_cast<std::size_t>(w) * h, 1), clutter(static_cast<std::size_t>(w) * h, 0);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const char code = g.cells[r][c];
      const std::size_t i = static_cast<std::size_t>(r + 1) * w + (c + 1);
      edge[i] = code == occupancy_code::outside;
      clutter[i] = code == occupancy_code::clutter || code == occupancy_code::unseen;
    }
  const std::vector<double> de = squared_distance(edge, w, h), dc = squared_distance(clutter, w, h);
  const double need_c = p.object_radius_m + p.clutter_margin_m, need_e = p.object_radius_m + p.edge_margin_m;
  struct Candidate {
    int c, r;
    double depth, ce, cc;
  };
  std::vector<Candidate> fit;
  double best_depth = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if (g.cells[r][c] != occupancy_code::free) continue;
      const std::size_t i = static_cast<std::size_t>(r + 1) * w + (c + 1);
      const double ce = std::sqrt(de[i]) * g.cell_m - 0.5 * g.cell_m;
      // No clutter or unseen cell at all: the clearance is the grid's diagonal.
      const double cc = dc[i] >= kInf * 0.5 ? std::hypot(w, h) * g.cell_m
                                            : std::sqrt(dc[i]) * g.cell_m - 0.5 * g.cell_m;
      if (ce < need_e || cc < need_c) continue;
      const double depth = std::min(ce - need_e, cc - need_c);
      fit.push_back({c, r, depth, ce, cc});
      best_depth = std::max(best_depth, depth);
    }
  if (fit.empty()) return std::nullopt;
  FreeRegion region;
  for (const Candidate& k : fit)
    if (k.depth >= best_depth - 0.25 * g.cell_m) region.deepest.push_back({g.centre(k.c, k.r), k.cc, k.ce});
  region.fitting_cells = fit.size();
  region.free_area_m2 = fit.size() * g.cell_m * g.cell_m;
  return region;
}

FreeSpot spot_in(const FreeRegion& region, const std::optional<Eigen::Vector2d>& prefer) {
  if (region.deepest.empty()) domain("a free region has at least one deepest cell", "region");
  const FreeRegion::Cell* best = &region.deepest.front();
  if (prefer) {
    double best_d = (best->point - *prefer).norm();
    for (const FreeRegion::Cell& k : region.deepest) {
      const double d = (k.point - *prefer).norm();
      if (d < best_d) {
        best = &k;
        best_d = d;
      }
    }
  }
  FreeSpot s;
  s.point = best->point;
  s.clutter_clearance_m = best->clutter_clearance_m;
  s.edge_clearance_m = best->edge_clearance_m;
  s.free_area_m2 = region.free_area_m2;
  s.fitting_cells = region.fitting_cells;
  return s;
}

std::optional<FreeSpot> find_free_spot(const OccupancyGrid& g, const FreeSpotParams& p) {
  const std::optional<FreeRegion> region = free_region(g, p);
  if (!region) return std::nullopt;
  return spot_in(*region, p.prefer);
}

std::vector<ClutterBlob> clutter_blobs(const OccupancyGrid& g) {
  validate_grid(g);
  std::vector<int> label(static_cast<std::size_t>(g.cols) * g.rows, -1);
  std::vector<ClutterBlob> blobs;
  std::vector<std::pair<int, int>> stack;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if (g.cells[r][c] != occupancy_code::clutter || label[static_cast<std::size_t>(r) * g.cols + c] >= 0) continue;
      const int id = static_cast<int>(blobs.size());
      ClutterBlob b;
      b.min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
      b.max = -b.min;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      stack.assign(1, {c, r});
      label[static_cast<std::size_t>(r) * g.cols + c] = id;
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        ++b.cells;
        const Eigen::Vector2d ctr = g.centre(x, y);
        sum += ctr;
        b.min = b.min.cwiseMin(ctr - Eigen::Vector2d::Constant(0.5 * g.cell_m));
        b.max = b.max.cwiseMax(ctr + Eigen::Vector2d::Constant(0.5 * g.cell_m));
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= g.cols || yy >= g.rows) continue;
            const std::size_t j = static_cast<std::size_t>(yy) * g.cols + xx;
            if (g.cells[yy][xx] != occupancy_code::clutter || label[j] >= 0) continue;
            label[j] = id;
            stack.push_back({xx, yy});
          }
      }
      b.centre = sum / static_cast<double>(b.cells);
      b.area_m2 = b.cells * g.cell_m * g.cell_m;
      blobs.push_back(b);
    }
  std::stable_sort(blobs.begin(), blobs.end(), [](const ClutterBlob& a, const ClutterBlob& b) { return a.cells > b.cells; });
  return blobs;
}

std::vector<std::pair<std::uint32_t, std::size_t>> labels_near(const Cloud& cloud, const Eigen::Matrix4d& T,
                                                               const Eigen::Vector2d& centre, double radius_m,
                                                               double z_min_m, double z_max_m) {
  check_cloud_shape(cloud);
  if (!(radius_m > 0) || !finite(radius_m)) domain("radius must be > 0 m", "radius");
  if (!T.allFinite() || !centre.allFinite()) domain("the transform and the centre must be finite", "transform");
  std::vector<std::pair<std::uint32_t, std::size_t>> out;
  if (!cloud.has_label()) return out;
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>().cast<float>();
  const double r2 = radius_m * radius_m;
  std::vector<std::pair<std::uint32_t, std::size_t>> counts;
  for (std::size_t i = 0; i < cloud.xyz.size(); ++i) {
    if (!Cloud::valid(cloud.xyz[i])) continue;
    const Eigen::Vector3f q = R * cloud.xyz[i] + t;
    const double dx = q.x() - centre.x(), dy = q.y() - centre.y();
    if (dx * dx + dy * dy > r2 || q.z() < z_min_m || q.z() > z_max_m) continue;
    const std::uint32_t l = cloud.label[i];
    auto it = std::find_if(counts.begin(), counts.end(), [l](const auto& p) { return p.first == l; });
    if (it == counts.end()) counts.push_back({l, 1});
    else ++it->second;
  }
  std::sort(counts.begin(), counts.end());
  return counts;
}

}  // namespace domus
