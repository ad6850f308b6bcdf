// Test helper: a small ray caster that renders simple furniture-like scenes (boxes, vertical
// cylinders, a floor plane) into an ORGANIZED domus::Cloud in the camera optical frame
// (x right, y down, z forward), as a Kinect-like pinhole camera would see them.
//
// World frame = the Domus base frame (REP-103: x forward, y left, z up, floor at z = 0),
// metres. Pixels that hit nothing, or whose depth (optical z) exceeds max_range_m, are NaN.
// The cloud's `label` field holds, per pixel, the id of the primitive that was hit
// (kFloorLabel for the floor, kNoHit for none) so that tests can compute the visible part of
// a surface independently of the extraction.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "domus/cloud.hpp"

namespace domus::test {

// A pinhole camera. sensor_to_world maps optical-frame points into the world frame.
struct Camera {
  int width = 640;            // [pixels]
  int height = 480;           // [pixels]
  double fx = 525.0;          // focal lengths [pixels]
  double fy = 525.0;
  double cx = 319.5;          // principal point [pixels]
  double cy = 239.5;
  Eigen::Matrix4d sensor_to_world = Eigen::Matrix4d::Identity();

  // A camera at (x_m, y_m, height_m), pitched down by pitch_deg (0 = horizontal, positive =
  // looking down), turned by yaw_deg about the world z axis (0 = looking along +x, positive =
  // turning left, towards +y), no roll.
  static Camera from_height_pitch_yaw(double height_m, double pitch_deg, double yaw_deg = 0.0,
                                      double x_m = 0.0, double y_m = 0.0);
  // A camera with an arbitrary pose (optical frame -> world frame).
  static Camera from_pose(const Eigen::Matrix4d& sensor_to_world);

  // A camera at `eye` looking at `target` (world frame, metres), no roll.
  static Camera looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);
};

// The optical-frame -> world rotation+translation of a camera at height h, pitch, yaw (same
// convention as Camera::from_height_pitch_yaw), built from explicit axis vectors.
Eigen::Matrix4d pose_from_height_pitch_yaw(double height_m, double pitch_deg, double yaw_deg,
                                           double x_m = 0.0, double y_m = 0.0);

// A box of size (sx, sy, sz) centred at `center`, turned by yaw_deg about the vertical axis.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // full extents along its own x, y, z [m]
  double yaw_deg = 0.0;                              // rotation about z [deg]
};

// A box from its floor-projection centre, size and z range (z0 < z1).
Box box_from_z(double cx, double cy, double sx, double sy, double z0, double z1,
               double yaw_deg = 0.0);

// A vertical cylinder (axis parallel to z), closed by two discs.
struct Cylinder {
  Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();  // [m]
  double radius = 0.05;                                 // [m]
  double z0 = 0.0, z1 = 1.0;                            // bottom and top [m]
};

constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;
constexpr std::uint32_t kFloorLabel = 0xFFFFFFFEu;

struct RenderOptions {
  double max_range_m = 10.0;    // depth (optical z) beyond this is NaN [m]
  double noise_sigma_m = 0.0;   // Gaussian depth noise: sigma = noise_sigma_m + noise_quadratic * z^2 [m]
  double noise_quadratic = 0.0; // [1/m]
  std::uint32_t seed = 1;       // for the noise
};

// A scene: an optional infinite floor plane at z = floor_z, plus boxes and cylinders.
// Primitive ids (the cloud's labels): boxes 0..nb-1 in insertion order, then cylinders
// nb..nb+nc-1 (add_* return the id).
class Scene {
 public:
  bool floor = true;
  double floor_z = 0.0;  // [m]

  std::uint32_t add_box(const Box& b);
  std::uint32_t add_cylinder(const Cylinder& c);
  // A table: a top of sx x sy x top_thickness_m whose upper surface is at height_m, four
  // legs of leg_m x leg_m square inset by inset_m from the top's edges. Returns the top's id;
  // the legs get the next four ids.
  std::uint32_t add_table(double cx, double cy, double sx, double sy, double height_m,
                          double leg_m = 0.05, double top_thickness_m = 0.03,
                          double inset_m = 0.03, double yaw_deg = 0.0);

  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

  // Renders the scene. The cloud is organized (camera.width x camera.height), in the
  // camera's optical frame, with label = primitive id per pixel.
  Cloud render(const Camera& camera, const RenderOptions& options = {}) const;

  // The ray parameter t of the first hit of origin + t * dir (world frame, t > 0; `dir` need
  // not be unit), or +inf; `id` receives the primitive id (kFloorLabel / kNoHit).
  double cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, std::uint32_t& id) const;

 private:
  std::vector<Box> boxes_;
  std::vector<Cylinder> cylinders_;
};

// Expresses an optical-frame cloud in the world frame (applies camera.sensor_to_world),
// keeping NaN points and the organization.
Cloud to_world(const Cloud& optical, const Camera& camera);

// The number of pixels of `cloud` whose label is `id`.
std::size_t count_label(const Cloud& cloud, std::uint32_t id);

}  // namespace domus::test
