// Occupancy grids above supporting surfaces (domus/occupancy.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "domus/error.hpp"
#include "domus/occupancy.hpp"

namespace {

using domus::Cloud;
using domus::OccupancyGrid;

// A table top z = 0.75 over [0, 1] x [0, 0.6] sampled every 5 mm, with upright cylinders
// (cups: centre, radius, height) standing on it, sampled on their walls and lids.
struct Cup {
  double x, y, r, h;
};

Cloud table_with_cups(const std::vector<Cup>& cups, double z = 0.75) {
  Cloud c;
  for (double x = 0.0025; x < 1.0; x += 0.005)
    for (double y = 0.0025; y < 0.6; y += 0.005) {
      bool under = false;
      for (const Cup& k : cups) under = under || std::hypot(x - k.x, y - k.y) < k.r;
      if (!under) c.xyz.emplace_back(x, y, z);
    }
  for (const Cup& k : cups) {
    for (double a = 0; a < 2 * M_PI; a += 0.05)
      for (double dz = 0.005; dz <= k.h; dz += 0.005)
        c.xyz.emplace_back(k.x + k.r * std::cos(a), k.y + k.r * std::sin(a), z + dz);
    for (double rr = 0; rr < k.r; rr += 0.005)
      for (double a = 0; a < 2 * M_PI; a += 0.1) c.xyz.emplace_back(k.x + rr * std::cos(a), k.y + rr * std::sin(a), z + k.h);
  }
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  return c;
}

domus::SurfacePlane table_plane(double z = 0.75) {
  domus::SurfacePlane p;
  p.point = {0.5, 0.3, z};
  p.polygon = {{0, 0}, {1, 0}, {1, 0.6}, {0, 0.6}};
  return p;
}

TEST(Occupancy, EmptyTableIsAllFree) {
  const OccupancyGrid g = domus::surface_occupancy(table_with_cups({}), Eigen::Matrix4d::Identity(), table_plane(), {});
  EXPECT_EQ(g.cols, 50);
  EXPECT_EQ(g.rows, 30);
  EXPECT_EQ(g.count('#'), 0u);
  EXPECT_EQ(g.count('?'), 0u);
  EXPECT_EQ(g.count('.'), 1500u);
  const auto spot = domus::find_free_spot(g, {});
  ASSERT_TRUE(spot);
  // The deepest spot of a 1 x 0.6 rectangle lies on its long axis, y = 0.3 (cell centres at .01).
  EXPECT_NEAR(spot->point.y(), 0.3, 0.011);
  EXPECT_NEAR(spot->edge_clearance_m, 0.29, 0.011);
}

TEST(Occupancy, CupsAreClutterAndTheSpotKeepsAway) {
  const std::vector<Cup> cups = {{0.3, 0.3, 0.04, 0.10}, {0.7, 0.3, 0.04, 0.10}, {0.5, 0.15, 0.035, 0.08}};
  const OccupancyGrid g = domus::surface_occupancy(table_with_cups(cups), Eigen::Matrix4d::Identity(), table_plane(), {});
  const auto blobs = domus::clutter_blobs(g);
  ASSERT_EQ(blobs.size(), 3u);
  for (const auto& b : blobs) {
    double best = 1e9;
    for (const Cup& k : cups) best = std::min(best, std::hypot(b.centre.x() - k.x, b.centre.y() - k.y));
    EXPECT_LT(best, 0.01);
    EXPECT_GT(b.area_m2, 0.003);
    EXPECT_LT(b.area_m2, 0.008);
  }
  domus::FreeSpotParams fp;
  fp.object_radius_m = 0.04;
  fp.clutter_margin_m = 0.03;
  fp.edge_margin_m = 0.05;
  const auto spot = domus::find_free_spot(g, fp);
  ASSERT_TRUE(spot);
  for (const Cup& k : cups)
    EXPECT_GE(std::hypot(spot->point.x() - k.x, spot->point.y() - k.y), k.r + 0.04 + 0.03 - 0.011);
  EXPECT_GE(spot->edge_clearance_m, 0.09);
}

TEST(Occupancy, NoSpotWhenTheObjectDoesNotFit) {
  const OccupancyGrid g = domus::surface_occupancy(table_with_cups({}), Eigen::Matrix4d::Identity(), table_plane(), {});
  domus::FreeSpotParams fp;
  fp.object_radius_m = 0.3;  // a 0.6 m disc + 5 cm margins does not fit a 0.6 m deep table
  EXPECT_FALSE(domus::find_free_spot(g, fp));
}

TEST(Occupancy, TransformAndNoiseFloor) {
  // The same table seen through a transform: points stored 1 m lower and shifted by 2 m in x.
  Cloud c = table_with_cups({{0.5, 0.3, 0.05, 0.1}});
  for (auto& p : c.xyz) p += Eigen::Vector3f(-2, 0, -1);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(0, 3) = 2;
  T(2, 3) = 1;
  domus::OccupancyParams op;
  op.plane_dev_m = 0.02;  // a noisy plane: clutter starts at 2.5 * 2 cm
  const OccupancyGrid g = domus::surface_occupancy(c, T, table_plane(), op);
  EXPECT_NEAR(g.clutter_from_m, 0.05, 1e-12);
  EXPECT_EQ(domus::clutter_blobs(g).size(), 1u);
}

TEST(Occupancy, DistanceTransformMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> d(0, 19);
  OccupancyGrid g;
  g.cols = 23;
  g.rows = 17;
  g.cells.assign(g.rows, std::string(g.cols, '.'));
  for (int i = 0; i < 12; ++i) g.cells[d(rng) % g.rows][d(rng) % g.cols] = '#';
  domus::FreeSpotParams fp;
  fp.object_radius_m = 0.01;
  fp.clutter_margin_m = 0;
  fp.edge_margin_m = 0;
  const auto spot = domus::find_free_spot(g, fp);
  ASSERT_TRUE(spot);
  // Brute force: the clutter clearance of the spot is its distance to the nearest '#'.
  double best = 1e9;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      if (g.cells[r][c] == '#') best = std::min(best, (g.centre(c, r) - spot->point).norm());
  EXPECT_NEAR(spot->clutter_clearance_m, best - 0.5 * g.cell_m, 1e-9);
}

TEST(Occupancy, BadInputIsADomainError) {
  domus::SurfacePlane p = table_plane();
  p.polygon.resize(2);
  EXPECT_THROW(domus::surface_occupancy(Cloud{}, Eigen::Matrix4d::Identity(), p, {}), domus::Error);
  domus::OccupancyParams op;
  op.cell_m = 0;
  EXPECT_THROW(domus::surface_occupancy(Cloud{}, Eigen::Matrix4d::Identity(), table_plane(), op), domus::Error);
  OccupancyGrid g;
  g.cols = 2;
  g.rows = 1;
  g.cells = {"x."};
  EXPECT_THROW(domus::find_free_spot(g, {}), domus::Error);
}

}  // namespace
