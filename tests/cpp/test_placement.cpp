// The robot-independent free region (domus::free_region, spot_in) and the place index that
// ranks supporting surfaces from it (domus/placement.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "domus/error.hpp"
#include "domus/occupancy.hpp"
#include "domus/placement.hpp"

namespace {

using domus::OccupancyGrid;

// A free rectangle of cols x rows cells of 2 cm with its lower-left corner at (x0, y0).
OccupancyGrid free_rect(int cols, int rows, double x0 = 0, double y0 = 0) {
  OccupancyGrid g;
  g.x0_m = x0;
  g.y0_m = y0;
  g.cols = cols;
  g.rows = rows;
  g.cells.assign(rows, std::string(cols, '.'));
  return g;
}

domus::FreeSpotParams small_object() {
  domus::FreeSpotParams p;
  p.object_radius_m = 0.02;
  p.clutter_margin_m = 0;
  p.edge_margin_m = 0;
  return p;
}

TEST(FreeRegion, ChoosesAsFindFreeSpotDoesForEveryRobotPosition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 3.0);
  OccupancyGrid g = free_rect(40, 25);
  g.cells[12][20] = '#';
  g.cells[3][5] = '?';
  const auto region = domus::free_region(g, small_object());
  ASSERT_TRUE(region);
  EXPECT_FALSE(region->deepest.empty());
  for (int i = 0; i < 50; ++i) {
    domus::FreeSpotParams p = small_object();
    if (i > 0) p.prefer = Eigen::Vector2d(u(rng), u(rng));
    const auto direct = domus::find_free_spot(g, p);
    ASSERT_TRUE(direct);
    const domus::FreeSpot chosen = domus::spot_in(*region, p.prefer);
    EXPECT_EQ(chosen.point, direct->point);
    EXPECT_EQ(chosen.clutter_clearance_m, direct->clutter_clearance_m);
    EXPECT_EQ(chosen.edge_clearance_m, direct->edge_clearance_m);
    EXPECT_EQ(chosen.fitting_cells, direct->fitting_cells);
  }
}

TEST(FreeRegion, AnElongatedRectangleHasItsDeepestCellsOnTheLongAxis) {
  // 1.0 x 0.2 m: the deepest cells run along y = 0.1 m, the robot picks the nearest end.
  const OccupancyGrid g = free_rect(50, 10);
  const auto region = domus::free_region(g, small_object());
  ASSERT_TRUE(region);
  ASSERT_GT(region->deepest.size(), 10u);
  for (const auto& c : region->deepest) EXPECT_NEAR(c.point.y(), 0.1, 0.011);
  EXPECT_EQ(region->fitting_cells, 50u * 10u - 2 * 50 - 2 * 8);  // all but the border ring
  const domus::FreeSpot left = domus::spot_in(*region, Eigen::Vector2d(-1.0, 0.1));
  const domus::FreeSpot right = domus::spot_in(*region, Eigen::Vector2d(2.0, 0.1));
  EXPECT_LT(left.point.x(), 0.2);
  EXPECT_GT(right.point.x(), 0.8);
  EXPECT_EQ(domus::spot_in(*region, std::nullopt).point, region->deepest.front().point);
}

TEST(FreeRegion, NoneWhenNothingFits) {
  domus::FreeSpotParams p = small_object();
  p.object_radius_m = 0.5;
  EXPECT_FALSE(domus::free_region(free_rect(10, 10), p));
  EXPECT_THROW(domus::spot_in(domus::FreeRegion{}, std::nullopt), domus::Error);
}

domus::PlaceSurface surface(const std::string& name, const std::string& instance, const OccupancyGrid& g,
                            double flat, double z = 0.75) {
  domus::PlaceSurface s;
  s.surface = name;
  s.instance = instance;
  s.flatness_term = flat;
  s.centre = Eigen::Vector3d(g.x0_m, g.y0_m, z);
  s.region = *domus::free_region(g, small_object());
  return s;
}

TEST(PlaceIndex, ScoresAsDocumentedAndRanksBestFirst) {
  domus::PlaceIndex index;
  // A: 0.4 x 0.4 m at x 0..0.4, flatness 1. B: 1.0 x 1.0 m 10 m away, flatness 0.5.
  index.put(surface("a", "ia", free_rect(20, 20), 1.0));
  index.put(surface("b", "ib", free_rect(50, 50, 10.0, 0.0), 0.5));
  ASSERT_EQ(index.size(), 2u);
  const auto ranked = index.rank(Eigen::Vector2d(0.0, 0.0));
  ASSERT_EQ(ranked.size(), 2u);
  EXPECT_EQ(ranked[0].surface->surface, "a");
  const auto& a = ranked[0];
  // 18 x 18 cells fit (all but the border ring), 0.1296 m^2; the spot is the centre cell nearest (0, 0).
  EXPECT_NEAR(a.spot.free_area_m2, 18 * 18 * 0.0004, 1e-12);
  const double da = a.spot.point.norm();
  EXPECT_NEAR(a.distance_m, da, 1e-12);
  EXPECT_NEAR(a.score, 0.3 * 1.0 + 0.4 * (0.1296 / 0.5) + 0.3 / (1 + da), 1e-12);
  EXPECT_NEAR(a.point.z(), 0.75, 1e-12);
  EXPECT_EQ(a.score, domus::place_score(index.weights(), 1.0, a.spot.free_area_m2, a.distance_m));
  const auto& b = ranked[1];
  EXPECT_NEAR(b.score, 0.3 * 0.5 + 0.4 * 1.0 + 0.3 / (1 + b.distance_m), 1e-12);
  // Seen from beside B, B wins: nearness and area outweigh flatness.
  const auto near_b = index.rank(Eigen::Vector2d(10.5, 0.5));
  EXPECT_EQ(near_b[0].surface->surface, "b");
  EXPECT_NEAR(near_b[0].distance_m, 0.0, 0.02);
}

TEST(PlaceIndex, TiltedPlaneGivesTheHeightAtTheSpot) {
  domus::PlaceIndex index;
  domus::PlaceSurface s = surface("t", "it", free_rect(20, 20), 1.0);
  s.normal = Eigen::Vector3d(0.1, 0.0, 1.0).normalized();
  index.put(s);
  EXPECT_THROW(index.rank(Eigen::Vector2d(std::nan(""), 0.0)), domus::Error);  // gave NaN scores
  const auto r = index.rank(std::nullopt);
  ASSERT_EQ(r.size(), 1u);
  const Eigen::Vector2d d = r[0].spot.point - s.centre.head<2>();
  EXPECT_NEAR(r[0].point.z(), 0.75 - 0.1 * d.x(), 1e-12);
  EXPECT_EQ(r[0].distance_m, 0.0);
}

TEST(PlaceIndex, EqualScoresKeepPutOrderAndPutReplaces) {
  domus::PlaceIndex index;
  for (const char* n : {"s1", "s2", "s3"}) index.put(surface(n, std::string("i_") + n, free_rect(20, 20), 1.0));
  auto r = index.rank(std::nullopt);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].surface->surface, "s1");
  EXPECT_EQ(r[2].surface->surface, "s3");
  index.put(surface("s1", "i_s1", free_rect(20, 20), 1.0));  // put again: now the latest
  r = index.rank(std::nullopt);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].surface->surface, "s2");
  EXPECT_EQ(r[2].surface->surface, "s1");
  index.put(surface("s4", "i_s2", free_rect(10, 10), 1.0));  // a second surface of i_s2
  EXPECT_EQ(index.remove_instance("i_s2"), 2u);
  EXPECT_EQ(index.remove_instance("nobody"), 0u);
  r = index.rank(std::nullopt);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].surface->surface, "s3");
}

TEST(PlaceIndex, BadInputIsADomainError) {
  domus::PlaceWeights w;
  w.full_area_m2 = 0;
  EXPECT_THROW(domus::PlaceIndex{w}, domus::Error);
  w = {};
  w.nearness = std::nan("");
  EXPECT_THROW(domus::place_score(w, 1, 1, 1), domus::Error);
  // NaN, a negative area or distance are errors, not a NaN or infinite score
  const domus::PlaceWeights ok;
  EXPECT_THROW(domus::place_score(ok, std::nan(""), 1, 1), domus::Error);
  EXPECT_THROW(domus::place_score(ok, 1, -1, 1), domus::Error);
  EXPECT_THROW(domus::place_score(ok, 1, 1, -1), domus::Error);
  EXPECT_TRUE(std::isfinite(domus::place_score(ok, 1, 1, 1)));
  domus::PlaceIndex index;
  domus::PlaceSurface s = surface("v", "iv", free_rect(20, 20), 1.0);
  s.normal = Eigen::Vector3d::UnitX();  // a wall is no supporting surface
  EXPECT_THROW(index.put(s), domus::Error);
  s = surface("v", "iv", free_rect(20, 20), 1.0);
  s.region.deepest.clear();
  EXPECT_THROW(index.put(s), domus::Error);
  EXPECT_EQ(index.size(), 0u);
}

}  // namespace
