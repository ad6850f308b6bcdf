// The 2D grid helpers of the extraction (foreign/src/core/grid2d.hpp): the bit grid, its
// closing, and the connected runs read from its words.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "../../foreign/src/core/grid2d.hpp"
#include "domus/component.hpp"
#include "domus/extraction.hpp"

using domus::detail::BitGrid;
using domus::detail::GridRuns;

namespace {

// The components of a grid by the reference path (GridRuns on an int grid, -2 = occupied):
// per occupied cell in row-major order, its component's lowest run index.
std::vector<int> reference_roots(const std::vector<std::vector<bool>>& occ, int reach, int& n) {
  const int H = static_cast<int>(occ.size()), W = static_cast<int>(occ[0].size());
  std::vector<int> at(static_cast<std::size_t>(W) * H, -1);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (occ[y][x]) at[static_cast<std::size_t>(y) * W + x] = -2;
  GridRuns gr;
  n = gr.label(at, W, H, reach);
  std::vector<int> roots;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (occ[y][x]) roots.push_back(gr.find(at[static_cast<std::size_t>(y) * W + x]));
  return roots;
}

}  // namespace

TEST(BitGrid, SetGetCountWithAnOffsetBox) {
  BitGrid g;
  g.reset(-5, 10, 130, 3);  // three words a row, the last one partial
  EXPECT_EQ(g.nw, 3);
  g.set(-5, 10);    // first cell
  g.set(58, 10);    // bit 63 of word 0
  g.set(59, 11);    // bit 0 of word 1
  g.set(124, 12);   // last cell (x0 + w - 1)
  g.set(124, 12);   // twice: still one cell
  EXPECT_TRUE(g.get(-5, 10));
  EXPECT_TRUE(g.get(58, 10));
  EXPECT_TRUE(g.get(59, 11));
  EXPECT_TRUE(g.get(124, 12));
  EXPECT_FALSE(g.get(59, 10));
  EXPECT_FALSE(g.get(123, 12));
  EXPECT_EQ(g.count(), 4u);
}

TEST(BitGrid, ClosingFillsGapsUpToTwiceItsRadiusAndErodesAtTheBox) {
  // A row of cells with a one-cell and a three-cell gap: closing with r = 1 fills the first
  // gap only. Cells outside the box count as empty, so the erosion takes the r cells at each
  // end of the row (callers pad their boxes by the radius).
  BitGrid g;
  g.reset(0, 0, 100, 5);
  for (int x = 0; x < 100; ++x)
    if (x != 40 && (x < 70 || x > 72)) g.set(x, 2);
  g.close(1);
  EXPECT_TRUE(g.get(40, 2));
  EXPECT_FALSE(g.get(71, 2));
  EXPECT_FALSE(g.get(0, 2));
  EXPECT_TRUE(g.get(1, 2));
  EXPECT_TRUE(g.get(98, 2));
  EXPECT_FALSE(g.get(99, 2));
  EXPECT_FALSE(g.get(50, 1));  // no growth off the line
  EXPECT_FALSE(g.get(50, 3));
  EXPECT_EQ(g.count(), 95u);   // 96 set, the one-cell gap filled, the two ends eroded
  // r = 2 fills the three-cell gap too (a gap of up to 2r cells closes).
  BitGrid h;
  h.reset(0, 0, 100, 5);
  for (int x = 0; x < 100; ++x)
    if (x < 70 || x > 72) h.set(x, 2);
  h.close(2);
  EXPECT_TRUE(h.get(71, 2));
  EXPECT_EQ(h.count(), 96u);  // all 100 but two cells at each end
}

TEST(GridRuns, RunsFromBitsJoinAsTheIntGridDoes) {
  // Seeded random grids whose widths put runs across word boundaries and at the last column:
  // the bit path gives the same runs, the same number of components and the same
  // representative for every cell as the int-grid path, for every reach.
  std::mt19937 rng(20261216);
  for (int trial = 0; trial < 60; ++trial) {
    const int W = 1 + static_cast<int>(rng() % 200), H = 1 + static_cast<int>(rng() % 20);
    const double density = 0.2 + 0.7 * (rng() % 1000) / 1000.0;
    std::bernoulli_distribution on(density);
    std::vector<std::vector<bool>> occ(static_cast<std::size_t>(H), std::vector<bool>(static_cast<std::size_t>(W)));
    BitGrid g;
    g.reset(3, -7, W, H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (on(rng)) {
          occ[y][x] = true;
          g.set(3 + x, -7 + y);
        }
    for (int reach : {1, 2, 3}) {
      int n_ref = 0;
      const std::vector<int> ref = reference_roots(occ, reach, n_ref);
      GridRuns gr;
      const int n = gr.label(g, reach);
      ASSERT_EQ(n, n_ref) << "trial " << trial << " reach " << reach;
      std::vector<int> roots;
      for (std::size_t r = 0; r < gr.runs.size(); ++r)
        for (int x = gr.runs[r].x0; x <= gr.runs[r].x1; ++x) {
          ASSERT_TRUE(occ[gr.runs[r].y][x]);
          roots.push_back(gr.find(static_cast<int>(r)));
        }
      ASSERT_EQ(roots, ref) << "trial " << trial << " reach " << reach;
    }
  }
}

TEST(LabelCells, EveryPathLabelsAsAFloodFillInInputOrder) {
  // label_cells takes one of three paths by how densely the cells fill their bounding box
  // (an int grid, a bit grid, the cells sorted): seeded random cell lists with repeats, from
  // a full box down to a few cells over a large one, are labelled as a flood fill with the
  // same reach (cells at most `reach` apart in x and in y), its labels numbered in the order
  // the cells are given.
  std::mt19937 rng(20261222);
  for (int trial = 0; trial < 90; ++trial) {
    const int W = 1 + static_cast<int>(rng() % 300), H = 1 + static_cast<int>(rng() % 300);
    const std::size_t area = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    // area / n from 1 (dense) through 16-1024 (the bit grid) to beyond 1024 (sorted)
    const double per_cell = std::pow(2.0, static_cast<double>(rng() % 1400) / 100.0);
    const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(area) / per_cell));
    std::vector<domus::detail::Cell> cells;
    for (std::size_t i = 0; i < n; ++i) {
      const int x = -40 + static_cast<int>(rng() % static_cast<unsigned>(W));
      const int y = 25 + static_cast<int>(rng() % static_cast<unsigned>(H));
      cells.emplace_back(x, y);
      if (rng() % 4 == 0) cells.emplace_back(x, y);  // a repeat
    }
    const int reach = 1 + static_cast<int>(rng() % 3);
    // the flood fill: over the distinct cells, seeded in input order
    const std::set<domus::detail::Cell> present(cells.begin(), cells.end());
    std::map<domus::detail::Cell, int> label_of;
    int next = 0;
    for (const auto& seed : cells) {
      if (label_of.count(seed)) continue;
      std::vector<domus::detail::Cell> stack{seed};
      label_of[seed] = next;
      while (!stack.empty()) {
        const auto c = stack.back();
        stack.pop_back();
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) {
            const domus::detail::Cell o{c.first + dx, c.second + dy};
            if (present.count(o) && !label_of.count(o)) {
              label_of[o] = next;
              stack.push_back(o);
            }
          }
      }
      ++next;
    }
    std::vector<int> labels;
    const int got = domus::detail::label_cells(cells, reach, labels);
    ASSERT_EQ(got, next) << "trial " << trial << ": " << cells.size() << " cells over " << W << " x " << H;
    ASSERT_EQ(labels.size(), cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i)
      ASSERT_EQ(labels[i], label_of[cells[i]]) << "trial " << trial << " cell " << i;
  }
}

TEST(ConvexHull, CounterClockwiseFromTheLowestPointWithoutInnerOrCollinearPoints) {
  using P = std::pair<double, double>;
  using V = std::vector<P>;
  // a square with its centre and the middles of two edges, given unsorted and with a repeat
  const V square{{1, 1}, {0.5, 0.5}, {0, 1}, {1, 0}, {0.5, 0}, {0, 0}, {1, 0.5}, {1, 1}};
  EXPECT_EQ(domus::detail::convex_hull(square), (V{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  // the same points sorted (the footprint's order): the same hull
  V sorted = square;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(domus::detail::convex_hull(sorted), (V{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  // no area: its two ends and the first again; one point three times; nothing for nothing
  EXPECT_EQ(domus::detail::convex_hull(V{{2, 2}, {0, 0}, {1, 1}}), (V{{0, 0}, {2, 2}, {0, 0}}));
  EXPECT_EQ(domus::detail::convex_hull(V{{3, -1}, {3, 4}}), (V{{3, -1}, {3, 4}, {3, -1}}));
  EXPECT_EQ(domus::detail::convex_hull(V{{0.5, 2}, {0.5, 2}}), (V{{0.5, 2}, {0.5, 2}, {0.5, 2}}));
  EXPECT_TRUE(domus::detail::convex_hull(V{}).empty());
}

TEST(GridRuns, AFullRowIsOneRunAcrossWords) {
  BitGrid g;
  g.reset(0, 0, 200, 2);
  for (int x = 0; x < 200; ++x) g.set(x, 1);
  GridRuns gr;
  EXPECT_EQ(gr.label(g, 1), 1);
  ASSERT_EQ(gr.runs.size(), 1u);
  EXPECT_EQ(gr.runs[0].x0, 0);
  EXPECT_EQ(gr.runs[0].x1, 199);
  EXPECT_EQ(gr.runs[0].y, 1);
}

// Moments (the first feature pass, SSE2 on x86-64): the count, the sums relative to the first
// point and the bounding box against plain double arithmetic, on seeded random points far from
// the origin, for spans that end inside a 32-point block, on one and past it. Every one of the
// nine sums is checked on its own, so a swapped lane (x*z for y*z) fails.
TEST(Moments, SumsAndBoxMatchDoubleArithmetic) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (std::size_t n : {1u, 2u, 31u, 32u, 33u, 100u, 4099u}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    std::vector<Eigen::Vector3f> pts(n);
    for (auto& p : pts) p = Eigen::Vector3f(3.2f + u(rng), -1.7f + 0.5f * u(rng), 0.9f + 0.2f * u(rng));
    const domus::detail::Moments m = domus::detail::moments(domus::detail::PointSpan(pts));
    ASSERT_EQ(m.n, n);
    EXPECT_EQ(m.ref, pts[0]);
    double s[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    Eigen::Vector3f lo = pts[0], hi = pts[0];
    for (const auto& p : pts) {
      const double dx = double(p.x()) - pts[0].x(), dy = double(p.y()) - pts[0].y(), dz = double(p.z()) - pts[0].z();
      const double t[9] = {dx, dy, dz, dx * dx, dy * dy, dz * dz, dx * dy, dx * dz, dy * dz};
      for (int k = 0; k < 9; ++k) s[k] += t[k];
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double got[9] = {m.sx, m.sy, m.sz, m.sxx, m.syy, m.szz, m.sxy, m.sxz, m.syz};
    const char* name[9] = {"sx", "sy", "sz", "sxx", "syy", "szz", "sxy", "sxz", "syz"};
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(got[k], s[k], 1e-6 * static_cast<double>(n)) << name[k];
    EXPECT_EQ(Eigen::Vector3f(m.xmin, m.ymin, m.zmin), lo);
    EXPECT_EQ(Eigen::Vector3f(m.xmax, m.ymax, m.zmax), hi);
  }
}

// merge_side_by_side_legs: five strips of a 0.6 m x 0.7 m panel 3.9 m away (a staircase of
// 12 cm wide strips, each 1.5 cm deeper than the last, as depth quantisation cuts a panel seen
// obliquely), each made a leg from its own points, are joined into one vertical plane whose
// moments equal those of all the points together; two legs 0.4 m apart, or two touching legs
// whose heights overlap by less than 80 %, stay legs.
namespace {
domus::Component strip_leg(std::vector<Eigen::Vector3f>& all, float x, float y0, float z0, float z1) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 24; ++i)
    for (float z = z0; z <= z1 + 1e-6f; z += 0.005f) pts.emplace_back(x + 0.001f * static_cast<float>(i % 3), y0 + 0.005f * static_cast<float>(i), z);
  all.insert(all.end(), pts.begin(), pts.end());
  domus::Component c;
  c.type = domus::ComponentType::leg;
  domus::detail::compute_shape(pts, c);
  c.area = 0.12 * (z1 - z0);
  c.footprint = {{x, y0}, {x + 0.002, y0}, {x + 0.002, y0 + 0.115}, {x, y0 + 0.115}};
  return c;
}
}  // namespace

TEST(LegMerge, StripsOfOnePanelBecomeOnePlaneWithExactMoments) {
  domus::ExtractionParams P;
  std::vector<Eigen::Vector3f> all;
  std::vector<domus::Component> legs;
  for (int k = 0; k < 5; ++k)
    legs.push_back(strip_leg(all, 3.9f + 0.015f * static_cast<float>(k), -0.3f + 0.12f * static_cast<float>(k), 0.10f, 0.80f));
  std::vector<Eigen::Vector3f> other;  // a table's two legs 0.4 m apart
  legs.push_back(strip_leg(other, 2.0f, 1.0f, 0.10f, 0.70f));
  legs.push_back(strip_leg(other, 2.0f, 1.5f, 0.10f, 0.70f));
  const std::vector<domus::Component> planes = domus::detail::merge_side_by_side_legs(legs, P);
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_EQ(legs.size(), 2u);  // the table's legs
  const domus::Component& v = planes[0];
  EXPECT_EQ(v.type, domus::ComponentType::vertical);
  domus::Component ref;
  ref.type = domus::ComponentType::vertical;
  domus::detail::compute_shape(all, ref);
  EXPECT_EQ(v.points, all.size());
  EXPECT_NEAR((v.center - ref.center).norm(), 0.0, 1e-6);
  EXPECT_NEAR(v.height_dev, ref.height_dev, 1e-6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v.pca_values(k), ref.pca_values(k), 1e-6) << k;
  EXPECT_NEAR(std::abs(v.pca_vectors.row(2).dot(ref.pca_vectors.row(2))), 1.0, 1e-6);
  EXPECT_NEAR(v.z_min, 0.10, 1e-6);
  EXPECT_NEAR(v.z_max, 0.80, 1e-3);
  EXPECT_NEAR(v.area, 5 * 0.12 * 0.70, 1e-6);
  EXPECT_GT(std::abs(v.normal_xy.x()), 0.9);  // it faces the sensor, along x
  EXPECT_LT(v.normal_xy.x(), 0.0);
  // off: nothing joined
  domus::ExtractionParams off = P;
  off.leg_merge_gap_m = 0;
  std::vector<domus::Component> legs2;
  std::vector<Eigen::Vector3f> scratch;
  for (int k = 0; k < 5; ++k)
    legs2.push_back(strip_leg(scratch, 3.9f + 0.015f * static_cast<float>(k), -0.3f + 0.12f * static_cast<float>(k), 0.10f, 0.80f));
  EXPECT_TRUE(domus::detail::merge_side_by_side_legs(legs2, off).empty());
  EXPECT_EQ(legs2.size(), 5u);
  // touching, but 0.45-0.80 m against 0.10-0.50 m: they overlap by 0.05 m, 14 % of the shorter
  std::vector<domus::Component> legs3 = {strip_leg(scratch, 3.9f, -0.3f, 0.45f, 0.80f), strip_leg(scratch, 3.9f, -0.18f, 0.10f, 0.50f)};
  EXPECT_TRUE(domus::detail::merge_side_by_side_legs(legs3, P).empty());
  EXPECT_EQ(legs3.size(), 2u);
}

// merge_legs_into_planes: a chest's front, 0.9 m wide and 0.10-0.80 m high, extracted as two
// plane pieces and a 4 cm "leg" between them (its drawers' gap broke the floor projection),
// is joined into one plane whose moments equal those of all its points; a table's leg under
// its 10 cm apron and a lamp's pole by a 2.4 m wall touch their planes but span other
// heights, and a chair's upright by a chest's side rises above it, so they stay legs.
namespace {
domus::Component panel_part(std::vector<Eigen::Vector3f>& all, domus::ComponentType type, float x, float y0, float y1,
                            float z0, float z1) {
  std::vector<Eigen::Vector3f> pts;
  int i = 0;
  for (float y = y0; y <= y1 + 1e-6f; y += 0.005f, ++i)
    for (float z = z0; z <= z1 + 1e-6f; z += 0.005f) pts.emplace_back(x + 0.001f * static_cast<float>(i % 3), y, z);
  all.insert(all.end(), pts.begin(), pts.end());
  domus::Component c;
  c.type = type;
  domus::detail::compute_shape(pts, c);
  c.area = static_cast<double>(y1 - y0) * static_cast<double>(z1 - z0);
  c.footprint = {{x, y0}, {x + 0.002, y0}, {x + 0.002, y1}, {x, y1}};
  return c;
}
}  // namespace

TEST(LegMerge, LegInTheLineOfAPlaneIsPartOfIt) {
  using T = domus::ComponentType;
  domus::ExtractionParams P;
  std::vector<Eigen::Vector3f> front, other;
  std::vector<domus::Component> verticals = {panel_part(front, T::vertical, 2.0f, -0.45f, -0.06f, 0.10f, 0.80f),
                                             panel_part(front, T::vertical, 2.0f, 0.03f, 0.45f, 0.10f, 0.80f),
                                             // an apron 0.62-0.72 m and a wall 0.10-2.50 m, elsewhere
                                             panel_part(other, T::vertical, 3.0f, 1.0f, 2.0f, 0.62f, 0.72f),
                                             panel_part(other, T::vertical, 4.0f, -1.0f, 1.0f, 0.10f, 2.50f)};
  std::vector<domus::Component> legs = {panel_part(front, T::leg, 2.0f, -0.045f, 0.015f, 0.10f, 0.80f),
                                        panel_part(other, T::leg, 3.0f, 1.0f, 1.04f, 0.10f, 0.62f),   // under the apron
                                        panel_part(other, T::leg, 4.0f, 0.2f, 0.24f, 0.10f, 1.60f)};  // by the wall
  domus::detail::merge_legs_into_planes(legs, verticals, P);
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_NEAR(legs[0].z_max, 0.62, 1e-3);  // the table's leg
  EXPECT_NEAR(legs[1].z_max, 1.60, 1e-3);  // the pole
  ASSERT_EQ(verticals.size(), 3u);          // the apron, the wall and the joined front
  const domus::Component& v = verticals.back();
  domus::Component ref;
  ref.type = T::vertical;
  domus::detail::compute_shape(front, ref);
  EXPECT_EQ(v.type, T::vertical);
  EXPECT_EQ(v.points, front.size());
  EXPECT_NEAR((v.center - ref.center).norm(), 0.0, 1e-6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v.pca_values(k), ref.pca_values(k), 1e-6) << k;
  EXPECT_NEAR(v.area, (0.39 + 0.42 + 0.06) * 0.70, 1e-4);
  EXPECT_NEAR(v.z_min, 0.10, 1e-6);
  EXPECT_NEAR(v.z_max, 0.80, 1e-3);
  // a chair's upright (0.10-0.85 m) by a chest's side (0.10-0.74 m): they overlap by 85 % of
  // the longer, but the upright rises 11 cm above the side, so the side keeps its top edge
  std::vector<Eigen::Vector3f> scratch;
  std::vector<domus::Component> v3 = {panel_part(scratch, T::vertical, 1.0f, 0.0f, 0.45f, 0.10f, 0.74f)};
  std::vector<domus::Component> l3 = {panel_part(scratch, T::leg, 1.0f, 0.46f, 0.50f, 0.10f, 0.85f)};
  domus::detail::merge_legs_into_planes(l3, v3, P);
  EXPECT_EQ(l3.size(), 1u);
  ASSERT_EQ(v3.size(), 1u);
  EXPECT_NEAR(v3[0].z_max, 0.74, 1e-3);
  // off: nothing joined
  domus::ExtractionParams off = P;
  off.leg_merge_gap_m = 0;
  std::vector<domus::Component> v2 = {panel_part(scratch, T::vertical, 2.0f, -0.45f, -0.06f, 0.10f, 0.80f)};
  std::vector<domus::Component> l2 = {panel_part(scratch, T::leg, 2.0f, -0.045f, 0.015f, 0.10f, 0.80f)};
  domus::detail::merge_legs_into_planes(l2, v2, off);
  EXPECT_EQ(l2.size(), 1u);
  EXPECT_EQ(v2.size(), 1u);
}
