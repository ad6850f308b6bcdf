// Extraction stage (core paper §4.1; earlier paper §3.2-3.3): linear-time, histogram-based
// extraction of horizontal planes, vertical planes and legs from a levelled cloud.
#pragma once
#include <string>
#include <vector>

#include "domus/cloud.hpp"
#include "domus/component.hpp"
#include "domus/levelling.hpp"

namespace domus {

struct ExtractionParams {
  // --- floor removal and the height histogram (horizontal planes) ---
  double floor_cut_m = 0.10;        // points below this height are floor and dropped [m]
  double max_height_m = 2.60;       // points above are ignored (ceiling, lamps) [m]
  double max_range_m = 4.5;         // points farther than this in x or y are ignored [m]: a
                                    //   Kinect-class sensor's rated range (0.8-4 m; depth steps
                                    //   of ~6 cm and noise of ~4 cm at 5 m), the knowledge
                                    //   base's view_max_range; raise it for a longer-range sensor
  double height_bin_m = 0.01;       // height-histogram bin [m]
  double thin_cell_m = 0.08;        // the histogram counts points of floor cells whose z extent
                                    //   is at most this (walls do not raise its baseline) [m]
  double dp_epsilon_frac = 0.02;    // Douglas-Peucker tolerance, fraction of the highest bin
  double peak_min_prominence_frac = 0.04;  // a peak rises at least this share of the highest bin
  double peak_half_width_m = 0.03;  // at most this far from a peak's summit a band extends [m]
  double vertical_window_m = 0.10;  // a cell is horizontal if its points in the band outnumber
  double horizontal_dominance = 1.0;//   dominance * (points within vertical_window above/below)
  int residual_max_bands = 4;       // once the planes of the bands found are taken, the
                                    //   histogram of the points left is searched once more (its
                                    //   own highest bin: small far surfaces make no peak beside
                                    //   large near ones) and at most this many new bands, the
                                    //   most prominent, are taken; a new plane touching a taken
                                    //   one within vertical_window_m of its height is its rest
                                    //   and dropped. 0 = one search only [bands]
  double on_top_max_rise_m = 0.25;  // a plane of the second search, smaller than a plane
                                    //   taken, centred over it and at most this higher, lies on
                                    //   it (pillows on a mattress, a cushion on a seat): dropped,
                                    //   its points left to the vertical stage [m]
  double steep_min_share = 0.9;     // a band's cluster is a steep or vertical surface, not a
                                    //   plane, when at least this share of its cells hold fewer
                                    //   band points than the window's points (outside the band)
                                    //   in them and in the cells before and behind them along the
                                    //   line of sight from the base frame's origin: a far wall,
                                    //   whose depth steps leave a few heights in each cell, or a
                                    //   cushion's rounded front. Points of thin cells within
                                    //   peak_half_width_m of the band do not count (the same
                                    //   surface split between two bands). Its points are left
                                    //   to the vertical stage. 0 = off [share of cells]
  // --- clustering on the floor projection ---
  double cell_m = 0.02;             // floor-grid and own-plane occupancy cell [m]
  int cluster_gap_cells = 3;        // cells of gap bridged when clustering (8-neighbour) [cells]
  int closing_cells = 2;            // radius of the closing applied before counting area [cells]
  std::size_t min_horizontal_points = 300;  // smaller horizontal clusters are dropped
  double min_horizontal_area_m2 = 0.02;     // smaller horizontal clusters are dropped [m^2]
  // --- vertical planes and legs (floor-projection image) ---
  double min_vertical_span_m = 0.12;  // a cell is vertical if its z extent reaches this [m]
  int min_cell_points = 3;            // and it holds at least this many points
  double leg_max_width_m = 0.12;      // a blob whose footprint is at most this wide is a spot [m]
  double leg_max_radius_m = 0.035;    // sqrt of the 2nd PCA eigenvalue (cross-section spread) of a leg [m]
  double leg_min_vertical_cos = 0.90; // |first PCA axis . z| of a leg at least this
  double leg_min_length_m = 0.10;     // a leg is at least this tall [m]
  double leg_merge_gap_m = 0.02;      // legs side by side (footprints this close, z extents
                                      //   overlapping by 80 %) whose union is a vertical plane
                                      //   are that plane: the strips a sensor's depth steps cut
                                      //   a far panel into; and a leg in the line of a plane,
                                      //   spanning the same heights (80 % of the longer, ends
                                      //   within 5 cm), is part of it; 0 = off [m]
  double corner_split_m = 0.08;       // a line whose blob bends this far from its chord is split [m]
  double vertical_gap_m = 0.06;       // gap on the own plane (u, z) that separates two pieces [m]
  double max_plane_thickness_m = 0.06;// sqrt of the smallest PCA eigenvalue of a vertical plane [m]
  std::size_t min_vertical_points = 300;    // smaller vertical planes are dropped
  double min_vertical_area_m2 = 0.03;       // smaller vertical planes are dropped [m^2]
  std::size_t min_leg_points = 80;          // smaller legs are dropped
  double leg_max_bottom_m = 0.35;           // a leg reaches down to at most this height [m]
  bool keep_indices = true;                 // fill Component::indices
  // Organized clouds (640x480 frames): only every pixel_stride-th pixel of every
  // pixel_stride-th row is read, for speed (each pass reads 1/stride^2 of the points); the
  // point-count thresholds (min_*_points) are divided by pixel_stride^2 and min_cell_points by
  // pixel_stride. Component points and indices are those of the sampled pixels. Small legs
  // and thin far planes are lost first (docs/extraction.md). 1 = every pixel (default).
  // Unorganized clouds are never strided.
  int pixel_stride = 1;                     // [pixels]
  // Organized clouds: of the pixels read (all, or those of pixel_stride), only every other one
  // of each row, offset by one from row to row (a checkerboard): half of them, every row kept,
  // so a surface seen at a grazing angle keeps its row spacing (a Kinect's neighbouring depths
  // are correlated anyway). The point-count thresholds are halved and min_cell_points divided
  // by sqrt(2). On by default: about 1.6 times faster on office1, at a small cost in
  // recognition (docs/benchmarks.md; docs/evaluation.md, "2026-12-22"); false reads every pixel.
  // Unorganized clouds are never thinned.
  bool checkerboard = true;
  // Sparse (unorganized, subsampled) clouds: the point-count thresholds above are meant for a
  // full 640x480 frame. When adapt_density is on and an unorganized cloud has fewer valid
  // points than reference_points, they are scaled by s = valid / reference_points and cell_m
  // is divided by sqrt(s) (at most max_adapted_cell_m), keeping cells as populated as in a
  // full frame. Organized clouds are never adapted.
  bool adapt_density = true;
  double reference_points = 300000;
  double max_adapted_cell_m = 0.06;          // [m]
};

// The parameters extract() actually uses for this cloud (after density adaptation).
ExtractionParams effective_params(const Cloud& cloud, const ExtractionParams& params);

struct StageTiming {
  std::string stage;
  double ms = 0;
};

struct Extraction {
  std::vector<Component> components;  // horizontals first, then verticals, then legs
  std::vector<StageTiming> timing;    // per stage, in order [ms]
  double total_ms = 0;
  std::size_t points_above_floor = 0;
  std::vector<std::uint32_t> height_histogram;  // per height bin from floor_cut_m: points of
                                                // thin floor cells (see thin_cell_m)
};

// Extracts components from a cloud already in the base frame (z up, floor at z = 0).
// Invalid points are skipped. Throws domus::Error(empty) when the cloud has no valid point,
// domus::Error(domain) for parameters outside their domain.
Extraction extract(const Cloud& base_cloud, const ExtractionParams& params = {});

// Sets Component::top_hidden of the vertical planes of an organized cloud in the base frame
// (sensor_to_base: the transform it was levelled with): see docs/extraction.md.
void mark_hidden_tops(const Cloud& base_cloud, const Eigen::Matrix4d& sensor_to_base, std::vector<Component>& comps);

// Checks every parameter; throws domus::Error(domain) naming the first bad one.
void validate(const ExtractionParams& params);

// Fills the features (height, deviation, centre, PCA, z extent, footprint, area) of a
// component from the points given by its indices. own-plane area uses cell_m/closing_cells.
void compute_features(const Cloud& base_cloud, Component& c, const ExtractionParams& params);

}  // namespace domus
