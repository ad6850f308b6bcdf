// Free space above a supporting surface: a small occupancy grid of the points of a scene that
// stand 1-30 cm above a horizontal plane inside its footprint, and the queries the knowledge
// base asks of it (a free spot for an object's footprint, the clutter blobs). Plain C++17, no
// PCL, no Prolog. Units: metres, square metres.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "domus/cloud.hpp"

namespace domus {

// One character per cell of OccupancyGrid::rows.
namespace occupancy_code {
constexpr char outside = ' ';  // cell centre outside the surface polygon
constexpr char unseen = '?';   // inside, but neither surface nor clutter points (occluded / sparse)
constexpr char free = '.';     // inside, surface points seen, no clutter
constexpr char clutter = '#';  // inside, enough points 1-30 cm above the plane
}  // namespace occupancy_code

struct OccupancyParams {
  double cell_m = 0.02;            // grid cell [m], in [0.005, 0.2]
  double min_above_m = 0.01;       // clutter starts this high above the plane [m], >= 0 ...
  double noise_factor = 2.5;       // ... raised to noise_factor * plane_dev_m when that is more
  double max_above_m = 0.30;       // clutter ends this high above the plane [m], > min_above_m
  double plane_dev_m = 0.0;        // the plane's height deviation [m], >= 0 (component height_dev)
  std::size_t min_clutter_points = 2;  // points a cell needs to be clutter, >= 1
  int closing_cells = 1;           // holes in the seen surface up to 2*closing_cells are closed [cells], in [0, 5]
  std::size_t max_cells = 1000000; // a surface larger than this many cells is an error
};

// A plane z = p.z - (n.x (x - p.x) + n.y (y - p.y)) / n.z, n the upward unit normal.
struct SurfacePlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // a point on the plane (the centre) [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // upward normal, normal.z() > 0.5
  std::vector<Eigen::Vector2d> polygon;              // the footprint (x, y) [m], >= 3 vertices
};

struct OccupancyGrid {
  double x0_m = 0, y0_m = 0;  // lower-left corner of cell (col 0, row 0) [m]
  double cell_m = 0.02;       // [m]
  int cols = 0, rows = 0;
  std::vector<std::string> cells;  // rows strings of cols characters (occupancy_code), row 0 = lowest y
  double clutter_from_m = 0;       // the lower clutter bound actually used [m]
  std::size_t count(char code) const;
  // Centre of a cell [m].
  Eigen::Vector2d centre(int col, int row) const {
    return {x0_m + (col + 0.5) * cell_m, y0_m + (row + 0.5) * cell_m};
  }
};

// The grid of `plane` for the valid points of `cloud` mapped by `to_frame` (a rigid 4x4 into the
// frame of the plane, e.g. map <- sensor). Throws domus::Error(domain) for bad parameters or a
// degenerate plane, and when the polygon's bounding box exceeds params.max_cells.
OccupancyGrid surface_occupancy(const Cloud& cloud, const Eigen::Matrix4d& to_frame,
                                const SurfacePlane& plane, const OccupancyParams& params);

struct FreeSpotParams {
  double object_radius_m = 0.04;   // radius of the object's footprint disc [m], > 0
  double clutter_margin_m = 0.03;  // gap kept to clutter and unseen cells [m], >= 0
  double edge_margin_m = 0.05;     // gap kept to the polygon's edge [m], >= 0
  std::optional<Eigen::Vector2d> prefer;  // among equally deep spots, the one nearest this [m]
};

struct FreeSpot {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // centre of the spot [m]
  double clutter_clearance_m = 0;  // distance from the centre to the nearest clutter/unseen cell [m]
  double edge_clearance_m = 0;     // distance from the centre to the nearest outside cell [m]
  double free_area_m2 = 0;         // area of all cells where the object's centre fits [m^2]
  std::size_t fitting_cells = 0;   // number of those cells
};

// The spot deepest inside the region where a disc of object_radius_m fits with both margins;
// nullopt when there is none. Distances are between cell centres less half a cell (the blocking
// cell's extent); cells beyond the grid count as outside. The same as
// spot_in(*free_region(grid, params), params.prefer).
std::optional<FreeSpot> find_free_spot(const OccupancyGrid& grid, const FreeSpotParams& params);

// The region where the object fits, before a position chooses a spot in it: what
// find_free_spot() computes that does not depend on FreeSpotParams::prefer, so that a caller
// whose robot moves can choose again without a new distance transform.
struct FreeRegion {
  struct Cell {
    Eigen::Vector2d point = Eigen::Vector2d::Zero();  // cell centre [m]
    double clutter_clearance_m = 0;                   // as in FreeSpot [m]
    double edge_clearance_m = 0;                      // as in FreeSpot [m]
  };
  std::vector<Cell> deepest;      // the deepest cells (within a quarter cell), row order; never empty
  double free_area_m2 = 0;        // area of all cells where the object's centre fits [m^2]
  std::size_t fitting_cells = 0;  // number of those cells
};

// nullopt when the object fits nowhere; params.prefer is not used.
std::optional<FreeRegion> free_region(const OccupancyGrid& grid, const FreeSpotParams& params);

// The spot of `region` find_free_spot() chooses: the deepest cell nearest `prefer`, the first
// in row order without one (or among equally near ones).
FreeSpot spot_in(const FreeRegion& region, const std::optional<Eigen::Vector2d>& prefer);

struct ClutterBlob {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // mean of the cell centres [m]
  double area_m2 = 0;                                // cells * cell^2 [m^2]
  std::size_t cells = 0;
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  // cell-extent box [m]
};

// 8-connected groups of clutter cells, largest first.
std::vector<ClutterBlob> clutter_blobs(const OccupancyGrid& grid);

// How many valid points of each label lie within radius_m (in x, y) of `centre` with z in
// [z_min_m, z_max_m], after mapping by `to_frame`: (label, count) pairs by label. For checking
// a put-down spot against a labelled cloud (ground truth); empty when the cloud has no labels.
std::vector<std::pair<std::uint32_t, std::size_t>> labels_near(const Cloud& cloud, const Eigen::Matrix4d& to_frame,
                                                               const Eigen::Vector2d& centre, double radius_m,
                                                               double z_min_m, double z_max_m);

// Checks that `grid` is consistent (rows strings of cols known codes, cell > 0); throws
// domus::Error(domain, ..., "occupancy_grid") otherwise.
void validate_grid(const OccupancyGrid& grid);

}  // namespace domus
