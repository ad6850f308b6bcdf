#include "support/synthetic_scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace domus::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

Eigen::Matrix4d pose_from_axes(const Eigen::Vector3d& right, const Eigen::Vector3d& down,
                               const Eigen::Vector3d& forward, const Eigen::Vector3d& origin) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 0) = right;
  T.block<3, 1>(0, 1) = down;
  T.block<3, 1>(0, 2) = forward;
  T.block<3, 1>(0, 3) = origin;
  return T;
}

// Ray / box (slab test in the box's own frame). Returns the entry parameter or +inf.
double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = -b.yaw_deg * kPi / 180.0;
  const double ca = std::cos(a), sa = std::sin(a);
  const Eigen::Vector3d po = o - b.center;
  const Eigen::Vector3d lo(ca * po.x() - sa * po.y(), sa * po.x() + ca * po.y(), po.z());
  const Eigen::Vector3d ld(ca * d.x() - sa * d.y(), sa * d.x() + ca * d.y(), d.z());
  double t0 = -kInf, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    const double h = 0.5 * b.size(k);
    if (std::abs(ld(k)) < 1e-15) {
      if (lo(k) < -h || lo(k) > h) return kInf;
      continue;
    }
    double ta = (-h - lo(k)) / ld(k), tb = (h - lo(k)) / ld(k);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > kEps ? t0 : kInf;  // a camera inside a box sees nothing of it
}

double hit_cylinder(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = kInf;
  // Side: |o_xy + t d_xy - c|^2 = r^2.
  const Eigen::Vector2d q = o.head<2>() - c.center_xy;
  const Eigen::Vector2d dd = d.head<2>();
  const double A = dd.squaredNorm(), B = 2 * q.dot(dd), C = q.squaredNorm() - c.radius * c.radius;
  if (A > 1e-15) {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (double t : {(-B - s) / (2 * A), (-B + s) / (2 * A)}) {
        if (t <= kEps) continue;
        const double z = o.z() + t * d.z();
        if (z >= c.z0 && z <= c.z1) { best = std::min(best, t); break; }
      }
    }
  }
  // Caps.
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {c.z0, c.z1}) {
      const double t = (zc - o.z()) / d.z();
      if (t <= kEps || t >= best) continue;
      const Eigen::Vector2d p = o.head<2>() + t * dd;
      if ((p - c.center_xy).squaredNorm() <= c.radius * c.radius) best = t;
    }
  }
  return best;
}

}  // namespace

Eigen::Matrix4d pose_from_height_pitch_yaw(double height_m, double pitch_deg, double yaw_deg,
                                           double x_m, double y_m) {
  const double p = pitch_deg * kPi / 180.0, y = yaw_deg * kPi / 180.0;
  const Eigen::Vector3d forward(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), -std::sin(p));
  const Eigen::Vector3d right(std::sin(y), -std::cos(y), 0.0);
  const Eigen::Vector3d down = forward.cross(right);
  return pose_from_axes(right, down, forward, Eigen::Vector3d(x_m, y_m, height_m));
}

Camera Camera::from_height_pitch_yaw(double height_m, double pitch_deg, double yaw_deg, double x_m,
                                     double y_m) {
  Camera c;
  c.sensor_to_world = pose_from_height_pitch_yaw(height_m, pitch_deg, yaw_deg, x_m, y_m);
  return c;
}

Camera Camera::from_pose(const Eigen::Matrix4d& sensor_to_world) {
  Camera c;
  c.sensor_to_world = sensor_to_world;
  return c;
}

Camera Camera::looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Camera c;
  c.sensor_to_world = pose_from_axes(right, down, forward, eye);
  return c;
}

Box box_from_z(double cx, double cy, double sx, double sy, double z0, double z1, double yaw_deg) {
  Box b;
  b.center = Eigen::Vector3d(cx, cy, 0.5 * (z0 + z1));
  b.size = Eigen::Vector3d(sx, sy, z1 - z0);
  b.yaw_deg = yaw_deg;
  return b;
}

std::uint32_t Scene::add_box(const Box& b) {
  boxes_.push_back(b);
  return static_cast<std::uint32_t>(boxes_.size() - 1);
}

std::uint32_t Scene::add_cylinder(const Cylinder& c) {
  cylinders_.push_back(c);
  return static_cast<std::uint32_t>(boxes_.size() + cylinders_.size() - 1);
}

std::uint32_t Scene::add_table(double cx, double cy, double sx, double sy, double height_m,
                               double leg_m, double top_thickness_m, double inset_m,
                               double yaw_deg) {
  const std::uint32_t top =
      add_box(box_from_z(cx, cy, sx, sy, height_m - top_thickness_m, height_m, yaw_deg));
  const double a = yaw_deg * kPi / 180.0;
  const double ox = 0.5 * sx - inset_m - 0.5 * leg_m, oy = 0.5 * sy - inset_m - 0.5 * leg_m;
  for (int i : {-1, 1})
    for (int j : {-1, 1}) {
      const double lx = i * ox, ly = j * oy;
      const double wx = cx + std::cos(a) * lx - std::sin(a) * ly;
      const double wy = cy + std::sin(a) * lx + std::cos(a) * ly;
      add_box(box_from_z(wx, wy, leg_m, leg_m, floor ? floor_z : 0.0, height_m - top_thickness_m,
                         yaw_deg));
    }
  return top;
}

double Scene::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, std::uint32_t& id) const {
  double best = kInf;
  id = kNoHit;
  if (floor && std::abs(d.z()) > 1e-15) {
    const double t = (floor_z - o.z()) / d.z();
    if (t > kEps) { best = t; id = kFloorLabel; }
  }
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const double t = hit_box(boxes_[i], o, d);
    if (t < best) { best = t; id = static_cast<std::uint32_t>(i); }
  }
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    const double t = hit_cylinder(cylinders_[i], o, d);
    if (t < best) { best = t; id = static_cast<std::uint32_t>(boxes_.size() + i); }
  }
  return best;
}

Cloud Scene::render(const Camera& cam, const RenderOptions& opt) const {
  Cloud out;
  out.width = static_cast<std::uint32_t>(cam.width);
  out.height = static_cast<std::uint32_t>(cam.height);
  out.source = "synthetic";
  const std::size_t n = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.xyz.assign(n, Eigen::Vector3f(nan, nan, nan));
  out.label.assign(n, kNoHit);
  const Eigen::Matrix3d R = cam.sensor_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d o = cam.sensor_to_world.topRightCorner<3, 1>();
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const bool noisy = opt.noise_sigma_m > 0 || opt.noise_quadratic > 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      // Optical-frame ray with unit z: the ray parameter is the depth.
      const Eigen::Vector3d dc((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      std::uint32_t id = kNoHit;
      double z = cast(o, R * dc, id);
      if (!std::isfinite(z)) continue;
      if (noisy) z += (opt.noise_sigma_m + opt.noise_quadratic * z * z) * gauss(rng);
      if (z > opt.max_range_m || z <= 0) continue;
      out.xyz[i] = (dc * z).cast<float>();
      out.label[i] = id;
    }
  return out;
}

Cloud to_world(const Cloud& in, const Camera& cam) {
  Cloud out = in;
  const Eigen::Matrix3d R = cam.sensor_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = cam.sensor_to_world.topRightCorner<3, 1>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto& p : out.xyz)
    p = Cloud::valid(p) ? Eigen::Vector3f((R * p.cast<double>() + t).cast<float>())
                        : Eigen::Vector3f(nan, nan, nan);
  return out;
}

std::size_t count_label(const Cloud& cloud, std::uint32_t id) {
  return static_cast<std::size_t>(std::count(cloud.label.begin(), cloud.label.end(), id));
}

}  // namespace domus::test
