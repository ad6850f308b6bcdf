#include "grid2d.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <climits>

namespace domus::detail {

namespace {
// One pass of a 1D max (dilate) or min (erode) filter of radius r along rows or columns, with
// running sums over each line (cells outside the mask count as empty).
void filter_pass(Mask& mk, int r, bool dilate, bool along_x) {
  const int W = mk.w, H = mk.h;
  const int n = along_x ? W : H, lines = along_x ? H : W;
  const std::size_t step = along_x ? 1 : static_cast<std::size_t>(W);
  // Scratch kept per thread between calls (no fresh pages per call).
  static thread_local std::vector<std::uint8_t> out;
  static thread_local std::vector<int> S;
  out.resize(mk.m.size());
  S.resize(static_cast<std::size_t>(n) + 1);
  for (int l = 0; l < lines; ++l) {
    const std::size_t base = along_x ? static_cast<std::size_t>(l) * W : static_cast<std::size_t>(l);
    S[0] = 0;
    for (int i = 0; i < n; ++i) S[static_cast<std::size_t>(i) + 1] = S[static_cast<std::size_t>(i)] + mk.m[base + i * step];
    for (int i = 0; i < n; ++i) {
      const int lo = std::max(0, i - r), hi = std::min(n - 1, i + r);
      const int count = S[static_cast<std::size_t>(hi) + 1] - S[static_cast<std::size_t>(lo)];
      out[base + i * step] = dilate ? count > 0 : count == 2 * r + 1;
    }
  }
  mk.m.swap(out);
}
}  // namespace

void close_mask(Mask& mask, int r) {
  if (r <= 0 || mask.m.empty()) return;
  filter_pass(mask, r, true, true);
  filter_pass(mask, r, true, false);
  filter_pass(mask, r, false, true);
  filter_pass(mask, r, false, false);
}

// Labels on a dense grid over the cells' bounding box; labels[i] is the component of cells[i].
int label_cells(const std::vector<Cell>& cells, int reach, std::vector<int>& labels) {
  labels.assign(cells.size(), -1);
  if (cells.empty()) return 0;
  int xmin = INT_MAX, ymin = INT_MAX, xmax = INT_MIN, ymax = INT_MIN;
  for (const auto& c : cells) {
    xmin = std::min(xmin, c.first); xmax = std::max(xmax, c.first);
    ymin = std::min(ymin, c.second); ymax = std::max(ymax, c.second);
  }
  const int W = xmax - xmin + 1, H = ymax - ymin + 1;
  // Per grid position: -1 empty, -2 occupied and unlabelled, >= 0 its label.
  static thread_local std::vector<int> at;  // scratch kept per thread between calls
  at.assign(static_cast<std::size_t>(W) * H, -1);
  auto pos = [&](const Cell& c) { return static_cast<std::size_t>(c.second - ymin) * W + (c.first - xmin); };
  for (const auto& c : cells) at[pos(c)] = -2;
  int next = 0;
  static thread_local std::vector<std::pair<int, int>> stack;
  for (const auto& seed : cells) {
    const std::size_t ps = pos(seed);
    if (at[ps] != -2) continue;
    at[ps] = next;
    stack.assign(1, {seed.first - xmin, seed.second - ymin});
    while (!stack.empty()) {
      const auto [cx, cy] = stack.back();
      stack.pop_back();
      for (int y = std::max(0, cy - reach); y <= std::min(H - 1, cy + reach); ++y)
        for (int x = std::max(0, cx - reach); x <= std::min(W - 1, cx + reach); ++x) {
          int& a = at[static_cast<std::size_t>(y) * W + x];
          if (a == -2) {
            a = next;
            stack.push_back({x, y});
          }
        }
    }
    ++next;
  }
  for (std::size_t i = 0; i < cells.size(); ++i) labels[i] = at[pos(cells[i])];
  return next;
}

std::vector<std::pair<double, double>> convex_hull(std::vector<std::pair<double, double>> pts) {
  namespace bg = boost::geometry;
  using P = bg::model::d2::point_xy<double>;
  bg::model::multi_point<P> mp;
  mp.reserve(pts.size());
  for (const auto& p : pts) mp.emplace_back(p.first, p.second);
  bg::model::polygon<P, false /*counter-clockwise*/, true /*closed*/> hull;
  bg::convex_hull(mp, hull);
  std::vector<std::pair<double, double>> out;
  const auto& ring = hull.outer();
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) out.emplace_back(ring[i].x(), ring[i].y());
  if (ring.size() == 1) out.emplace_back(ring[0].x(), ring[0].y());
  return out;
}

}  // namespace domus::detail
