// Learning a furniture model from examples (core paper §4 and §5.2; docs/learning.md): several
// views of ONE piece are levelled, registered with ICP onto a growing merged cloud and voxel
// downsampled; the merged cloud's components make the graph (main node = the largest horizontal
// plane, edges = the recognition's scene graph: legs under it, vertical planes touching it) and
// each feature's uncertainty epsilon is the largest deviation of the same component measured
// in the single views (with documented floors). The result is written as a model file of
// models/*.pl that library(domus_models) loads and checks.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "domus/cloud.hpp"
#include "domus/component.hpp"
#include "domus/extraction.hpp"
#include "domus/pipeline.hpp"
#include "domus/recognition.hpp"

namespace domus {

struct LearnParams {
  // Levelling and extraction of each view (the transform field is ignored: a view's pose, when
  // known, is LearnView::pose). Learning is offline, so by default each view is read at every
  // pixel (ExtractionParams::checkerboard off), for the most detail in the model.
  PipelineOptions pipeline = [] {
    PipelineOptions o;
    o.extraction.checkerboard = false;
    return o;
  }();
  // --- the piece in each view ---
  double crop_margin_m = 0.35;   // the piece = points above the floor cut whose floor projection
                                 //   lies within this of the view's largest horizontal plane [m]
  // --- registration (each view onto the merged cloud, x, y and yaw only: views are levelled) ---
  double icp_voxel_m = 0.02;            // views and merged cloud downsampled to this for ICP, >= 0.001 [m]
  double icp_max_correspondence_m = 0.15;  // first ICP pass; a second pass uses a third of it [m]
  int icp_max_iterations = 60;          // per pass
  double coarse_yaw_step_deg = 15;      // unknown poses: initial yaws tried about the main plane
                                        //   centres (0 < step <= 180) [deg]
  double inlier_distance_m = 0.03;      // a registered point is an inlier within this of the
                                        //   merged cloud [m]
  double min_overlap = 0.35;            // registration accepted when at least this share of the
                                        //   view's piece points are inliers ...
  double max_rms_m = 0.02;              // ... and their RMS distance is at most this [m]
  // --- the merged cloud ---
  double voxel_m = 0.01;                // voxel grid leaf of the merged cloud, 0.001-0.1 [m]
  // --- correspondences between the merged components and those of each view ---
  double match_distance_m = 0.12;       // a view's component centre within this of the merged
                                        //   component's footprint (same type) [m]
  double match_normal_deg = 30;         // vertical planes: normals within this [deg]
  // --- epsilon floors (§5.2: epsilon = the largest deviation across the views, at least ...) ---
  double min_height_eps_m = 0.02;       // sensor noise and levelling of one frame [m]
  double min_height_dev_eps_m = 0.01;   // [m]
  double min_area_eps_frac = 0.15;      // of the area value
  double min_area_eps_m2 = 0.01;        // [m^2]
  double min_center_eps_m = 0.10;       // [m]
  // --- the graph ---
  RecognitionParams adjacency;          // touch_distance_m, leg_margin_m, level_tolerance_m,
                                        //   reach_m: the same scene graph as the recognition's
  double centre_radius_m = 0.10;        // a vertical plane closer than this to the main centre
                                        //   stands at(centre) [m]
};

// Throws domus::Error(domain) naming the first parameter out of range.
void validate(const LearnParams& p);

// One view of the piece: a cloud in its sensor frame and, when known (odometry, simulator),
// its pose: sensor -> a world frame common to all views with known poses (z up, floor z = 0).
struct LearnView {
  std::string name;  // for messages (the file path)
  Cloud cloud;
  std::optional<Eigen::Matrix4d> pose;
};

struct LearnedVertex {
  std::string name;       // top, seat, backrest, front, back, left_side, leg1, ...
  std::string role;
  ComponentType type = ComponentType::horizontal;
  int component = -1;     // index into LearnResult::extraction.components
  double height = 0, height_eps = 0;          // [m]
  double height_dev = 0, height_dev_eps = 0;  // [m]
  double area = 0, area_eps = 0;              // [m^2]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // relative to the main centre, furniture
                                                     //   frame (x front, y left) [m]
  double center_eps = 0;                             // [m]
  std::string faces = "any";     // up, any, front, back, left, right
  std::string at = "centre";     // centre, front, back, left, right
  std::string relation;          // "" (main), above, below, across, rising (above in some views,
                                 //   across in others), under, touching
  std::vector<std::string> opposites;
  int views_seen = 0;            // single views in which a corresponding component was found
};

struct LearnViewReport {
  std::string name;
  Eigen::Matrix4d sensor_to_merged = Eigen::Matrix4d::Identity();
  std::size_t piece_points = 0;  // points of the piece (cropped) in this view
  std::size_t components = 0;    // components extracted from the view
  bool registered = false;       // false for the reference view
  double yaw_deg = 0;            // registration yaw [deg]
  double rms_m = 0;              // inlier RMS after ICP [m]
  double overlap = 0;            // inlier share after ICP
};

struct LearnResult {
  std::string name;
  Cloud merged;                   // the merged, downsampled piece (merged frame, z up) [m]
  Extraction extraction;          // components of the merged cloud
  std::vector<LearnedVertex> vertices;  // main first
  std::vector<std::pair<int, int>> edges;  // indices into vertices
  Eigen::Vector2d front = Eigen::Vector2d::UnitX();  // the piece's front direction (merged frame)
  std::vector<LearnViewReport> views;
};

// Progress messages (one line each, no newline), e.g. for stderr.
using LearnProgress = std::function<void(const std::string&)>;

// The whole procedure. Throws domus::Error: domain (a bad name or parameter; a view or the
// merged cloud without a horizontal plane; a view that does not register), empty (a view
// without valid points).
LearnResult learn_model(const std::string& name, const std::vector<LearnView>& views, const LearnParams& params,
                        const LearnProgress& progress = {});

// A model name usable as an unquoted Prolog atom: [a-z][a-z0-9_]*, at most 64 characters.
bool valid_model_name(const std::string& name);

// The model file (models/*.pl format, docs/models.md). `category` (may be empty): the
// category model this piece is an instance of; `sources`: the views' names, for the header.
std::string model_file_text(const LearnResult& result, const std::string& category,
                            const std::vector<std::string>& sources);

// Simulated views of a mesh (the `--mesh` route): the mesh stands on the floor at the world
// origin; `count` cameras on a circle around it look at its centre, the first from -x (the
// simulator's front of a piece). Each view has its exact pose; the sensor model is on.
struct MeshViewParams {
  std::string mesh_path;
  double scale = 1.0;              // mesh units -> m
  bool z_up = true;                // else y up
  int count = 6;                   // views, evenly spaced in azimuth (1..36)
  double camera_height_m = 1.3;    // optical centre above the floor [m]
  double distance_m = 0;           // camera to piece centre on the floor; 0 = fit the piece in
                                   //   the image [m]
  std::uint64_t seed = 1;          // of the sensor noise
  double floor_cut_m = 0.10;       // the extraction's floor cut [m]: a piece whose top is not
                                   //   kMeshTopAboveCutM above it is refused (all of it is floor)
};
constexpr double kMeshTopAboveCutM = 0.02;  // a top's noisy points must clear the floor cut [m]
std::vector<LearnView> simulate_mesh_views(const MeshViewParams& params, const LearnProgress& progress = {});

}  // namespace domus
