// Levelling stage: the transform from the sensor frame into the base frame (ROS REP-103/105:
// x forward, y left, z up, floor at z = 0, metres).
#pragma once
#include <Eigen/Core>
#include <string>

#include "domus/cloud.hpp"

namespace domus {

// What is known about the input frame.
enum class InputFrame {
  automatic,  // nothing known: try an optical-frame and a z-up hypothesis, keep the better
  optical,    // camera optical frame (x right, y down, z forward); up and floor estimated
  zup,        // gravity-aligned, z up, floor height unknown; only the floor is estimated
  base        // already the base frame: identity
};

InputFrame parse_input_frame(const std::string& name);  // "auto", "optical", "zup", "base"
const char* to_string(InputFrame f);

struct LevellingParams {
  InputFrame frame = InputFrame::automatic;
  std::size_t max_samples = 20000;  // points (evenly spread) used for the estimation
  double prior_cone_deg = 50.0;     // the up direction lies within this angle of the prior [deg]
  double min_floor_fraction = 0.02; // the floor holds at least this share of the samples
  double floor_inlier_m = 0.03;     // plane inlier distance for the floor search and fit [m]
  double min_floor_contrast = 1.5;  // the floor holds this many times the points of the slab of
                                    //   the same thickness just above it
  double min_camera_height_m = 0.15;// optical frames: plausible sensor heights above the floor [m]
  double max_camera_height_m = 3.0;
};

struct Levelling {
  Eigen::Matrix4d sensor_to_base = Eigen::Matrix4d::Identity();  // p_base = T * p_sensor
  std::string method;               // "given", "height_pitch", "estimated_optical", "estimated_zup", "identity"
  double camera_height_m = 0.0;     // height of the sensor origin above the floor [m]
  std::size_t floor_points = 0;     // sampled points that supported the floor (estimation only)
  double floor_rms_m = 0.0;         // RMS distance of those points to the fitted floor [m]
};

// The transform of a camera (optical frame) at height_m above the floor, pitched down by
// pitch_deg (0 = looking horizontally, positive = looking down), no roll. Base origin: on the
// floor below the camera.
Eigen::Matrix4d transform_from_height_pitch(double height_m, double pitch_deg);

// Checks every parameter; throws domus::Error(domain) naming the first bad one.
void validate(const LevellingParams& params);

// Estimates the transform from the data. Throws domus::Error(domain) when no floor is found.
Levelling estimate_levelling(const Cloud& cloud, const LevellingParams& params = {});

// Applies T to every valid point, keeping invalid points as NaN (organization preserved).
// Throws domus::Error(domain) for a cloud whose arrays disagree (check_cloud_shape) or a T
// that is no rigid motion (check_rigid_transform).
Cloud transform_cloud(const Cloud& cloud, const Eigen::Matrix4d& T);

// Reads 16 whitespace- or comma-separated numbers (row-major, sensor -> base).
Eigen::Matrix4d read_transform_file(const std::string& path);

// Throws domus::Error(domain, culprit "transform") unless T is a finite rigid motion: its 3x3
// part a rotation (orthonormal within 1e-3, determinant +1), its last row 0 0 0 1 (1e-6).
void check_rigid_transform(const Eigen::Matrix4d& T);

}  // namespace domus
