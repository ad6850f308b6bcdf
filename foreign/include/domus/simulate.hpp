// The labelled RGB-D scene simulator (docs/simulation.md): parametric furniture of the six
// classes of the core paper built from boxes and cylinders, triangle meshes, clutter, walls and
// a floor, ray cast (Embree) by a Kinect-v1-like camera with a seeded sensor model, into an
// organized cloud in the optical frame whose `label` says, per pixel, which instance and which
// part was hit; plus the ground truth of every part (visible fraction, expected features).
//
// Frames: the world frame IS the Domus base frame (x forward, y left, z up, floor at z = 0,
// metres). The camera's optical frame: x right, y down, z forward. Angles in degrees.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "domus/cloud.hpp"

namespace domus::sim {

// ---------------------------------------------------------------- labels
// label = instance << 16 | part_index << 8 | part_kind (0 = no return / invalid point).
// instance 0 is the room (floor part index 0, walls 1..); furniture instances are numbered
// from 1 in the order of the description, clutter objects follow them.
enum class PartKind : std::uint8_t {
  none = 0,
  floor = 1, wall = 2, clutter = 3, mesh = 4,
  top = 10, leg = 11, seat = 12, backrest = 13, arm = 14, front = 15, side = 16, back = 17,
  mattress = 18, headboard = 19, footboard = 20, shelf = 21, base = 22
};
const char* to_string(PartKind k);
PartKind parse_part_kind(const std::string& name);  // throws domus::Error(domain)

constexpr std::uint32_t make_label(std::uint32_t instance, std::uint32_t part_index, PartKind kind) {
  return (instance << 16) | ((part_index & 0xFFu) << 8) | std::uint32_t(kind);
}
constexpr std::uint32_t label_instance(std::uint32_t label) { return label >> 16; }
constexpr std::uint32_t label_part(std::uint32_t label) { return (label >> 8) & 0xFFu; }
constexpr PartKind label_kind(std::uint32_t label) { return PartKind(label & 0xFFu); }

// The component type the extraction should report for a part: "horizontal", "vertical",
// "leg", or "" (clutter, meshes: not evaluated).
const char* expected_component_type(PartKind k);

// ---------------------------------------------------------------- description
enum class FurnitureClass { dining_table, chair, couch, centre_table, bed, chest_of_drawers, mesh };
const char* to_string(FurnitureClass c);
FurnitureClass parse_furniture_class(const std::string& name);  // throws domus::Error(domain)

// One dimension parameter of a class: its name, range and default [m].
struct DimensionRange {
  std::string name;
  double min_m, max_m, default_m;
  const char* doc;
};
// The dimension parameters of a parametric class, in a fixed order (see docs/simulation.md for
// where the ranges come from). Empty for `mesh`.
const std::vector<DimensionRange>& dimension_ranges(FurnitureClass c);

struct FurnitureSpec {
  FurnitureClass cls = FurnitureClass::dining_table;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // centre of the footprint on the floor [m]
  double yaw_deg = 0.0;                 // rotation about z; 0 = the piece's front faces -x [deg]
  std::map<std::string, double> dims;   // overrides of the class defaults [m]
  // mesh only: a PLY/OBJ/STL/DAE file (read with assimp), its scale (file units -> m), and
  // whether its z axis is up (else y up, rotated to z up). The mesh is placed with its
  // bounding box's bottom centre at position_m, z = 0.
  std::string mesh_path;
  double mesh_scale = 1.0;
  bool mesh_z_up = true;
};

enum class ClutterShape { cup, book, box };
constexpr ClutterShape kClutterShapes[] = {ClutterShape::cup, ClutterShape::book, ClutterShape::box};
const char* to_string(ClutterShape s);  // "cup", "book", "box": the scene's shape, the truth's class
// The truth's class of the room (floor and walls), instance 0.
constexpr const char* kRoomClass = "room";
struct ClutterSpec {
  ClutterShape shape = ClutterShape::cup;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // centre of its bottom face [m]
  Eigen::Vector3d size_m{0.08, 0.08, 0.10};  // cup: diameter, diameter, height; book/box: x, y, z [m]
  double yaw_deg = 0.0;
};

struct WallSpec {
  Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();  // floor line [m]
  double height_m = 2.5;
  double thickness_m = 0.10;  // grows to the left of from -> to [m]
};

struct CameraSpec {
  int width = 640, height = 480;  // [pixels]
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  // [pixels]
  double height_m = 1.3;   // optical centre above the floor [m]
  double pitch_deg = 30.0; // downwards, 0 = horizontal [deg]
  double yaw_deg = 0.0;    // about z, 0 = looking along +x [deg]
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // x, y of the optical centre [m]
  std::optional<Eigen::Matrix4d> pose;  // optical -> base; when set, overrides the above
  Eigen::Matrix4d sensor_to_base() const;
};

// Kinect v1 (structured light) sensor model; every effect can be switched off.
struct SensorModel {
  bool enabled = true;           // false: exact depths, no dropouts, only the range limits
  double min_range_m = 0.5;      // depth (optical z) below: no return [m]
  double max_range_m = 5.0;      // depth above: no return [m]
  bool axial_noise = true;       // sigma(z) = a + b (z - c)^2 (Nguyen et al. 2012)
  double axial_a_m = 0.0012, axial_b_per_m = 0.0019, axial_c_m = 0.4;
  bool lateral_noise = true;     // ray jitter of lateral_sigma_px on the image plane
  double lateral_sigma_px = 0.8; // (Nguyen et al. 2012: about 0.8 px away from grazing angles)
  bool quantisation = true;      // disparity in steps of 1/subpixel px: z = f b / d
  double baseline_m = 0.075;     // projector-camera baseline [m]
  double disparity_subpixel = 8; // steps per pixel of disparity
  bool grazing_dropout = true;   // no return when the incidence angle exceeds grazing_max_deg;
  double grazing_start_deg = 75; //   the probability of a dropout rises linearly from start
  double grazing_max_deg = 85;   //   to max [deg]
  bool edge_dropout = true;      // far side of a depth jump (the projector's shadow) drops out
  double edge_jump_m = 0.05;     // a jump is a 4-neighbour closer by more than this (+ 2 % of z) [m]
  double edge_dropout_prob = 0.7;
};

struct SceneDescription {
  bool floor = true;
  std::vector<WallSpec> walls;
  std::vector<FurnitureSpec> furniture;
  std::vector<ClutterSpec> clutter;
  CameraSpec camera;
  SensorModel sensor;
  std::uint64_t seed = 1;  // of the sensor noise
  std::string name;        // for messages and file names
};

// JSON <-> description (the format of docs/simulation.md). Throws domus::Error(format) on bad
// JSON or unknown keys, domus::Error(domain) on values out of range.
SceneDescription parse_scene(const std::string& json_text, const std::string& source = "scene");
SceneDescription load_scene(const std::string& path);  // + existence/permission errors
std::string to_json(const SceneDescription& scene, int indent = 2);

// A random scene (docs/simulation.md, "Random scenes"): 1..4 pieces of the six classes, random
// dimensions in their ranges, non-overlapping footprints in front of the camera, clutter,
// walls; camera at 1.0-1.6 m, pitched 15-45 deg down. Same seed, same scene.
struct RandomSceneParams {
  int min_pieces = 1, max_pieces = 4;
  double min_camera_height_m = 1.0, max_camera_height_m = 1.6;
  double min_pitch_deg = 15, max_pitch_deg = 45;
  double min_distance_m = 0.8, max_distance_m = 4.0;  // of a piece's centre from the camera [m]
  double wall_probability = 0.7;    // of each of the back and side walls
  double clutter_probability = 0.5; // of each top/seat getting 1..3 objects
};
SceneDescription random_scene(std::uint64_t seed, const RandomSceneParams& params = {});

// ---------------------------------------------------------------- ground truth
struct PartTruth {
  std::uint32_t label = 0;  // as in the cloud
  PartKind kind = PartKind::none;
  std::string name;          // "top", "leg_2", ...
  std::string expected_type; // see expected_component_type
  double surface_area_m2 = 0;   // area of the reference surface facing the camera [m^2]
  double visible_fraction = 0;  // share of that surface seen (in view, in range, unoccluded)
  double in_view_fraction = 0;  // share inside the image and the range limits
  double occluded_fraction = 0; // share in view but hidden by something else
  double visible_area_m2 = 0;   // visible_fraction * surface_area_m2 [m^2]
  double observed_fraction = 0; // share of the reference surface the sensor observes: visible
                                //   samples seen at less than grazing_max_deg incidence (beyond
                                //   it the sensor returns no depth), whether or not the dropout
                                //   is on; for a horizontal part the reference is its whole
                                //   upper face (docs/evaluation.md, "Recognition")
  double height_m = 0;          // horizontal parts: height of the top face; others: mean z of
                                //   the noise-free points hit above 0.10 m (the papers' floor
                                //   cut; the centre's z when none) [m]
  std::size_t points = 0;       // pixels labelled with this part
  double distance_m = 0;        // from the camera's optical centre to the part's centre [m]
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  // centre of the part's bounding box [m]
};

struct InstanceTruth {
  std::uint32_t instance = 0;
  std::string cls;            // a FurnitureClass name, "clutter", or "room"
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_deg = 0;
  std::map<std::string, double> dims;  // [m]
  std::vector<PartTruth> parts;
};

struct GroundTruth {
  std::string name;
  Eigen::Matrix4d sensor_to_base = Eigen::Matrix4d::Identity();
  int width = 0, height = 0;
  double camera_height_m = 0, pitch_deg = 0;
  std::uint64_t seed = 0;
  std::vector<InstanceTruth> instances;  // the room (instance 0) first
  SceneDescription scene;                // what was simulated
  const PartTruth* find(std::uint32_t label) const;  // nullptr when absent
};

// The main horizontal plane of a furniture instance: the top of a table or chest, the seat of
// a chair or couch, the mattress of a bed (its first part of kind top/seat/mattress); nullptr
// for the room, clutter and meshes. The truth JSON repeats its occlusion per instance as
// "main_horizontal_plane".
const PartTruth* main_horizontal_plane(const InstanceTruth& inst);


std::string to_json(const GroundTruth& truth, int indent = 2);
GroundTruth parse_truth(const std::string& json_text, const std::string& source = "truth");
GroundTruth load_truth(const std::string& path);

// The scenes of a dataset directory (what `domus simulate --random` writes): the paths without
// extension of every STEM.json that has a STEM.pcd beside it (not *.scene.json), sorted, at
// most `limit` of them (0: all). Throws Error(existence) when dir is not a directory,
// Error(format) when a STEM.pcd or STEM.json lacks its pair, and Error(empty) when it holds no
// pair.
std::vector<std::string> dataset_stems(const std::string& dir, std::size_t limit = 0);

// The cloud of a dataset's scene, or nothing, with `why` the reader's message, when it has no
// valid point (a camera that saw nothing: the evaluations count the scene as failed). A missing
// or corrupt file throws (it stops an evaluation).
std::optional<Cloud> load_scene_cloud(const std::string& pcd_path, std::string& why);

// ---------------------------------------------------------------- simulation
struct SimResult {
  Cloud cloud;                     // organized, optical frame, with label
  Eigen::Matrix4d sensor_to_base;  // p_base = T * p_optical
  GroundTruth truth;
  double render_ms = 0, truth_ms = 0;
  // What is rendered but probably not meant (scene_warnings()): the camera inside a piece,
  // two pieces overlapping.
  std::vector<std::string> warnings;
};

// Renders the scene. Throws domus::Error (a mesh that cannot be read, bad parameters).
SimResult simulate(const SceneDescription& scene);

// Writes an organized binary PCD with x y z label (NaN for no return), then TRUTH as JSON:
// OUT.pcd and OUT.json (OUT without extension). Throws domus::Error(permission).
void write_outputs(const SimResult& result, const std::string& out_stem);

// A picture of the simulated frame: the depth image (grey, near = light; black = no return)
// beside the label image (one hue per instance, lighter and darker per part; floor grey, walls
// beige, clutter white). 2*width x height pixels. Throws domus::Error(permission).
void write_label_png(const SimResult& result, const std::string& path);

}  // namespace domus::sim
