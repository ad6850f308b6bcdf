// The point cloud that travels through Domus. Plain data, no PCL in it, so that this header
// stays cheap to include. Units: metres.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace domus {

struct Cloud {
  // One entry per point (width*height for organized clouds, row-major). Invalid points
  // (no depth) are stored as NaN in organized clouds so that the image grid is kept;
  // they are never counted as points by any algorithm.
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::uint32_t> rgb;    // 0x00RRGGBB per point, empty when the input has no colour
  std::vector<std::uint32_t> label;  // per-point label, empty when the input has none
  std::uint32_t width = 0;           // columns (organized) or number of points (unorganized)
  std::uint32_t height = 1;          // rows; 1 for an unorganized cloud
  std::string source;                // path it was read from, for messages
  std::uint64_t mesh_faces = 0;      // a PLY mesh's faces (its vertices are the points); 0 otherwise

  bool organized() const { return height > 1; }
  std::size_t size() const { return xyz.size(); }
  bool has_rgb() const { return !rgb.empty(); }
  bool has_label() const { return !label.empty(); }
  static bool valid(const Eigen::Vector3f& p) {
    return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
           !(p.x() == 0.f && p.y() == 0.f && p.z() == 0.f);
  }
  std::size_t count_valid() const {
    std::size_t n = 0;
    for (const auto& p : xyz) n += valid(p) ? 1 : 0;
    return n;
  }
};

// Throws domus::Error(domain, culprit "cloud") unless the cloud's arrays agree: an organized
// cloud has width * height points, and rgb and label are empty or one per point. A cloud
// built by hand that breaks this would be read past its end (input.cpp). (The width of an
// unorganized cloud is not read by any algorithm.)
void check_cloud_shape(const Cloud& cloud);

}  // namespace domus
