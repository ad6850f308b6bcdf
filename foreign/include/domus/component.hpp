// A geometric component: a horizontal plane, a vertical plane or a leg, with the features of
// §4.2 and §5.2 of the core paper. All values in the base frame, metres.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace domus {

enum class ComponentType { horizontal, vertical, leg };
const char* to_string(ComponentType t);

struct Component {
  std::string id;                  // "h0", "v3", "l1": type letter + index within its type
  ComponentType type = ComponentType::horizontal;
  std::size_t points = 0;          // number of points that make the component
  double height = 0;               // mean z [m]
  double height_dev = 0;           // standard deviation of z [m]
  double area = 0;                 // occupied area on the component's own plane [m^2]
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // mean of the points [m]
  double z_min = 0, z_max = 0;     // z extent [m]
  Eigen::Vector3d pca_values = Eigen::Vector3d::Zero();  // covariance eigenvalues, descending [m^2]
  Eigen::Matrix3d pca_vectors = Eigen::Matrix3d::Identity();  // row i = unit eigenvector of value i
  std::vector<Eigen::Vector2d> footprint;  // convex polygon of the floor projection, CCW [m]
  Eigen::Vector2d normal_xy = Eigen::Vector2d::Zero();  // vertical/leg: horizontal normal of the own plane
  bool top_cut = false;            // vertical/leg: its top edge lies on the border of the image
                                   //   (organized clouds: 3 or more points of the first or last
                                   //   valid row, per column, within 2 cells of its footprint
                                   //   and of its z_max),
                                   //   so z_max is where the view ends, not the surface's edge
  bool top_hidden = false;       // vertical: right above its top edge, the image shows a nearer
                                   //   surface (organized clouds: mark_hidden_tops), so z_max
                                   //   is where something in front hides it, not its edge
  std::vector<std::uint32_t> indices;  // indices of the points in the input cloud
};

}  // namespace domus
