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

void compute_features(const Cloud& cloud, Component& c, const ExtractionParams& P) {
  const std::size_t n = c.indices.size();
  c.points = n;
  if (n == 0) throw Error(ErrorKind::domain, "a component needs at least one point", c.id);
  // Pass 1: mean, covariance (shifted by the first point for numerical stability), z extent.
  const Eigen::Vector3d ref = cloud.xyz[c.indices[0]].cast<double>();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  float zmin = std::numeric_limits<float>::max(), zmax = -zmin;
  float xmin = zmin, xmax = -zmin, ymin = zmin, ymax = -zmin;
  for (std::uint32_t i : c.indices) {
    const Eigen::Vector3f& pf = cloud.xyz[i];
    const Eigen::Vector3d d = pf.cast<double>() - ref;
    s += d;
    ss.noalias() += d * d.transpose();
    zmin = std::min(zmin, pf.z()); zmax = std::max(zmax, pf.z());
    xmin = std::min(xmin, pf.x()); xmax = std::max(xmax, pf.x());
    ymin = std::min(ymin, pf.y()); ymax = std::max(ymax, pf.y());
  }
  const double inv = 1.0 / static_cast<double>(n);
  const Eigen::Vector3d mean_d = s * inv;
  Eigen::Matrix3d cov = ss * inv - mean_d * mean_d.transpose();
  cov = 0.5 * (cov + cov.transpose());
  c.center = ref + mean_d;
  c.height = c.center.z();
  c.height_dev = std::sqrt(std::max(0.0, cov(2, 2)));
  c.z_min = zmin;
  c.z_max = zmax;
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

  // Own-plane axes: horizontal planes use (x, y); vertical planes and legs use (u, z) with u
  // the horizontal direction of largest spread.
  Eigen::Vector2d u_dir(1, 0);
  if (c.type != ComponentType::horizontal) {
    const Eigen::Matrix2d cxy = cov.topLeftCorner<2, 2>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e2(cxy);
    u_dir = e2.eigenvectors().col(1).normalized();
    Eigen::Vector2d nrm(-u_dir.y(), u_dir.x());
    // Normal faces the base origin (the sensor stands above it).
    if (nrm.dot(-c.center.head<2>()) < 0) nrm = -nrm;
    c.normal_xy = nrm;
  }
  const double cell = P.cell_m;
  // Pass 2: occupancy cells on the own plane and the floor-projection extremes per column.
  std::vector<detail::Cell> cells;
  cells.reserve(std::min<std::size_t>(n, 1 << 16));
  const int nxcol = static_cast<int>(std::floor((xmax - xmin) / cell)) + 1;
  std::vector<float> col_lo(static_cast<std::size_t>(nxcol), std::numeric_limits<float>::max());
  std::vector<float> col_hi(static_cast<std::size_t>(nxcol), -std::numeric_limits<float>::max());
  // Consecutive duplicates are skipped cheaply; closed_cell_count tolerates repeats.
  detail::Cell last{INT_MIN, INT_MIN};
  for (std::uint32_t i : c.indices) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    detail::Cell cc;
    if (c.type == ComponentType::horizontal) {
      cc = {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell))};
    } else {
      const double u = u_dir.x() * p.x() + u_dir.y() * p.y();
      cc = {static_cast<int>(std::floor(u / cell)), static_cast<int>(std::floor(p.z() / cell))};
    }
    if (cc != last) { cells.push_back(cc); last = cc; }
    const int col = std::min(nxcol - 1, static_cast<int>((p.x() - xmin) / cell));
    col_lo[static_cast<std::size_t>(col)] = std::min(col_lo[static_cast<std::size_t>(col)], p.y());
    col_hi[static_cast<std::size_t>(col)] = std::max(col_hi[static_cast<std::size_t>(col)], p.y());
  }
  c.area = static_cast<double>(detail::closed_cell_count(cells, P.closing_cells)) * cell * cell;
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
  for (const auto& q : detail::convex_hull(std::move(ext))) c.footprint.emplace_back(q.first, q.second);
}

}  // namespace domus
