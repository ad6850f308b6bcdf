// Features of a geometric component (core paper §4.2 and §5.2): height, height deviation,
// occupied area on the component's own plane, centre, PCA, z extent and floor footprint.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <climits>
#include <cmath>

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "grid2d.hpp"

namespace domus {

const char* to_string(ComponentType t) {
  switch (t) {
    case ComponentType::horizontal: return "horizontal";
    case ComponentType::vertical: return "vertical";
    case ComponentType::leg: return "leg";
  }
  return "?";
}

namespace detail {

Moments moments(PointSpan pts) {
  Moments m;
  if (pts.size() == 0) return m;
  m.start(pts[0]);
  m.add_all(pts.begin(), pts.size());
  return m;
}

// Count, centre, height statistics, z extent, PCA and (vertical planes, legs) normal_xy.
void shape_from_moments(const Moments& mo, Component& c) {
  const std::size_t n = mo.n;
  c.points = n;
  if (n == 0) throw Error(ErrorKind::domain, "a component needs at least one point", c.id);
  const Eigen::Vector3f ref = mo.ref;
  const double sx = mo.sx, sy = mo.sy, sz = mo.sz, sxx = mo.sxx, syy = mo.syy, szz = mo.szz,
               sxy = mo.sxy, sxz = mo.sxz, syz = mo.syz;
  const float zmin = mo.zmin, zmax = mo.zmax;
  const double inv = 1.0 / static_cast<double>(n);
  const Eigen::Vector3d m(sx * inv, sy * inv, sz * inv);
  Eigen::Matrix3d cov;
  cov << sxx * inv - m.x() * m.x(), sxy * inv - m.x() * m.y(), sxz * inv - m.x() * m.z(),
         sxy * inv - m.x() * m.y(), syy * inv - m.y() * m.y(), syz * inv - m.y() * m.z(),
         sxz * inv - m.x() * m.z(), syz * inv - m.y() * m.z(), szz * inv - m.z() * m.z();
  c.z_min = zmin;
  c.z_max = zmax;
  shape_from_covariance(ref.cast<double>() + m, cov, c);
}

// Centre, height statistics, PCA and (vertical planes, legs) normal_xy from the points' mean
// and covariance.
void shape_from_covariance(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov, Component& c) {
  c.center = mean;
  c.height = c.center.z();
  c.height_dev = std::sqrt(std::max(0.0, cov(2, 2)));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  // Eigen returns ascending eigenvalues; Domus reports them descending.
  for (int k = 0; k < 3; ++k) {
    c.pca_values(k) = std::max(0.0, es.eigenvalues()(2 - k));
    Eigen::Vector3d v = es.eigenvectors().col(2 - k);
    // Deterministic sign: the largest-magnitude coordinate positive.
    int big = 0;
    v.cwiseAbs().maxCoeff(&big);
    if (v(big) < 0) v = -v;
    c.pca_vectors.row(k) = v.transpose();
  }
  // The horizontal covariance, kept for the own-plane axes of pass 2.
  c.normal_xy = Eigen::Vector2d::Zero();
  if (c.type != ComponentType::horizontal) {
    const Eigen::Matrix2d cxy = cov.topLeftCorner<2, 2>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e2(cxy);
    const Eigen::Vector2d u_dir = e2.eigenvectors().col(1).normalized();
    Eigen::Vector2d nrm(-u_dir.y(), u_dir.x());
    // Normal faces the base origin (the sensor stands above it).
    if (nrm.dot(-c.center.head<2>()) < 0) nrm = -nrm;
    c.normal_xy = nrm;
  }
}

// Pass 2: occupied area on the own plane and the floor footprint.
void compute_extent(PointSpan pts, const Moments& box, Component& c, const ExtractionParams& P) {
  // Own-plane axes: horizontal planes use (x, y); vertical planes and legs use (u, z) with u
  // the horizontal direction of largest spread (perpendicular to normal_xy).
  const bool horizontal = c.type == ComponentType::horizontal;
  const float ux = horizontal ? 1.f : static_cast<float>(c.normal_xy.y());
  const float uy = horizontal ? 0.f : static_cast<float>(-c.normal_xy.x());
  auto own = [&](const Eigen::Vector3f& p, float& a, float& b) {
    if (horizontal) { a = p.x(); b = p.y(); }
    else { a = ux * p.x() + uy * p.y(); b = p.z(); }
  };
  // Extents on the own plane and in x, from the bounding box: (x, y) for horizontal planes;
  // for the others u over the box's corners (a little wider than the points' own u range,
  // which only pads the mask) and z.
  const float xmin = box.xmin, xmax = box.xmax;
  float amin, amax, bmin, bmax;
  if (horizontal) {
    amin = box.xmin; amax = box.xmax; bmin = box.ymin; bmax = box.ymax;
  } else {
    const float c0 = ux * box.xmin + uy * box.ymin, c1 = ux * box.xmax + uy * box.ymin;
    const float c2 = ux * box.xmin + uy * box.ymax, c3 = ux * box.xmax + uy * box.ymax;
    amin = std::min(std::min(c0, c1), std::min(c2, c3));
    amax = std::max(std::max(c0, c1), std::max(c2, c3));
    bmin = box.zmin; bmax = box.zmax;
  }
  const double cell = P.cell_m;
  const float inv = static_cast<float>(1.0 / cell);
  // Pass 2: the occupancy mask on the own plane (padded for the closing) and the
  // floor-projection extremes per x column.
  const int pad = std::max(P.closing_cells, 0) + 1;
  const int a0 = static_cast<int>(std::floor(amin * inv)), b0 = static_cast<int>(std::floor(bmin * inv));
  const int aw = static_cast<int>(std::floor(amax * inv)) - a0 + 1;
  const int bh = static_cast<int>(std::floor(bmax * inv)) - b0 + 1;
  // A component larger than the extraction can give (points built by hand, far apart) must
  // not size a grid of billions of cells: 64 M cells (8 MB of bits) at most.
  if (!(static_cast<double>(aw) * static_cast<double>(bh) <= 64e6))
    throw Error(ErrorKind::domain, "a component spanning more than 64 M cells of cell_m on its own plane", "cell_m");
  static thread_local BitGrid mask;  // scratch kept per thread between calls
  mask.reset(a0 - pad, b0 - pad, aw + 2 * pad, bh + 2 * pad);
  const int nxcol = static_cast<int>(std::floor((xmax - xmin) / cell)) + 1;
  std::vector<float> col_lo(static_cast<std::size_t>(nxcol), std::numeric_limits<float>::max());
  std::vector<float> col_hi(static_cast<std::size_t>(nxcol), -std::numeric_limits<float>::max());
  const float ao = static_cast<float>(a0 * cell), bo = static_cast<float>(b0 * cell);
  for (const Eigen::Vector3f& p : pts) {
    float a, b;
    own(p, a, b);
    // a >= ao and b >= bo, so truncation is the floor (clamped against rounding at the top).
    const int ia = std::min(aw - 1, static_cast<int>((a - ao) * inv));
    const int ib = std::min(bh - 1, static_cast<int>((b - bo) * inv));
    mask.set(a0 + ia, b0 + ib);
    const int col = std::min(nxcol - 1, static_cast<int>((p.x() - xmin) * inv));
    col_lo[static_cast<std::size_t>(col)] = std::min(col_lo[static_cast<std::size_t>(col)], p.y());
    col_hi[static_cast<std::size_t>(col)] = std::max(col_hi[static_cast<std::size_t>(col)], p.y());
  }
  mask.close(P.closing_cells);
  const std::size_t occupied = mask.count();
  c.area = static_cast<double>(occupied) * cell * cell;
  std::vector<std::pair<double, double>> ext;
  ext.reserve(static_cast<std::size_t>(nxcol) * 2);
  for (int k = 0; k < nxcol; ++k) {
    if (col_lo[static_cast<std::size_t>(k)] > col_hi[static_cast<std::size_t>(k)]) continue;
    const double x = xmin + (k + 0.5) * cell;
    ext.emplace_back(x, col_lo[static_cast<std::size_t>(k)]);
    ext.emplace_back(x, col_hi[static_cast<std::size_t>(k)]);
  }
  // Columns are cell-wide: widen the first and last to the true x extent.
  if (!ext.empty()) {
    ext.front().first = xmin; ext[1].first = xmin;
    ext[ext.size() - 1].first = xmax; ext[ext.size() - 2].first = xmax;
  }
  c.footprint.clear();
  for (const auto& q : convex_hull(std::move(ext))) c.footprint.emplace_back(q.first, q.second);
}

std::vector<Eigen::Vector3f> gather(const Cloud& cloud, const std::vector<std::uint32_t>& indices) {
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(indices.size());
  for (std::uint32_t i : indices) {
    if (i >= cloud.xyz.size())
      throw Error(ErrorKind::domain, "component index " + std::to_string(i) + " outside the cloud", "indices");
    // a component's points are measured points: finite and within the extraction's range
    // (larger coordinates overflow the own-plane grid's cell numbers)
    const Eigen::Vector3f& p = cloud.xyz[i];
    if (!Cloud::valid(p) || !(p.cwiseAbs().maxCoeff() <= 1e4f))
      throw Error(ErrorKind::domain,
                  "component index " + std::to_string(i) + " is an invalid point or one beyond 1e4 m", "indices");
    pts.push_back(p);
  }
  return pts;
}

}  // namespace detail

void compute_features(const Cloud& cloud, Component& c, const ExtractionParams& P) {
  validate(P);  // cell_m and closing_cells size the own-plane grid
  const std::vector<Eigen::Vector3f> pts = detail::gather(cloud, c.indices);
  const detail::Moments m = detail::moments(pts);
  detail::shape_from_moments(m, c);
  detail::compute_extent(pts, m, c, P);
}

}  // namespace domus
