#include "support/component_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace domus::test {

double signed_area(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

bool inside_convex(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p,
                   double margin_m) {
  if (poly.size() < 3) return false;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len < 1e-12) continue;
    // Signed distance of p to the left of edge a->b.
    const double d = (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len;
    if (d < -margin_m) return false;
  }
  return true;
}

std::vector<const Component*> of_type(const Extraction& x, ComponentType t) {
  std::vector<const Component*> out;
  for (const auto& c : x.components)
    if (c.type == t) out.push_back(&c);
  return out;
}

const Component* nearest(const Extraction& x, ComponentType t, const Eigen::Vector2d& xy) {
  const Component* best = nullptr;
  double bd = std::numeric_limits<double>::infinity();
  for (const auto& c : x.components) {
    if (c.type != t) continue;
    const double d = (c.center.head<2>() - xy).norm();
    if (d < bd) { bd = d; best = &c; }
  }
  return best;
}

void expect_error(const std::function<void()>& f, ErrorKind kind, const std::string& culprit) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(kind)) << "message: " << e.what();
    EXPECT_NE(std::string(e.what()), "");
    if (!culprit.empty()) {
      EXPECT_EQ(e.culprit(), culprit) << "message: " << e.what();
    }
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected domus::Error, got std::exception: " << e.what();
    return;
  }
  ADD_FAILURE() << "expected domus::Error, nothing was thrown";
}

std::string describe(const Component& c) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s %s n=%zu h=%.3f area=%.4f c=(%.3f,%.3f,%.3f) z=[%.3f,%.3f] nxy=(%.2f,%.2f)",
                c.id.c_str(), to_string(c.type), c.points, c.height, c.area, c.center.x(),
                c.center.y(), c.center.z(), c.z_min, c.z_max, c.normal_xy.x(), c.normal_xy.y());
  return buf;
}

std::string describe(const Extraction& x) {
  std::string s = std::to_string(x.components.size()) + " components:\n";
  for (const auto& c : x.components) s += "  " + describe(c) + "\n";
  return s;
}

void expect_sane(const Extraction& x, const Cloud& cloud, const ExtractionParams& params) {
  const ExtractionParams P = effective_params(cloud, params);
  std::set<std::string> ids;
  int order = 0;  // 0 horizontals, 1 verticals, 2 legs
  int next[3] = {0, 0, 0};
  double last_area = std::numeric_limits<double>::infinity();
  for (const auto& c : x.components) {
    SCOPED_TRACE(describe(c));
    const int t = static_cast<int>(c.type);
    ASSERT_GE(t, order) << "components out of type order";
    if (t > order) { order = t; last_area = std::numeric_limits<double>::infinity(); }
    const char letter = "hvl"[t];
    EXPECT_EQ(c.id, std::string(1, letter) + std::to_string(next[t]++));
    EXPECT_TRUE(ids.insert(c.id).second) << "duplicate id";
    if (c.type != ComponentType::leg) {
      EXPECT_LE(c.area, last_area + 1e-12) << "not sorted by decreasing area";
      last_area = c.area;
    }
    EXPECT_GT(c.points, 0u);
    if (P.keep_indices) {
      EXPECT_EQ(c.points, c.indices.size());
      for (std::uint32_t i : c.indices) {
        ASSERT_LT(i, cloud.xyz.size());
        ASSERT_TRUE(Cloud::valid(cloud.xyz[i]));
        ASSERT_GE(cloud.xyz[i].z(), static_cast<float>(P.floor_cut_m)) << "a floor point was reported";
        ASSERT_LT(cloud.xyz[i].z(), static_cast<float>(P.max_height_m));
      }
    }
    // PCA.
    EXPECT_GE(c.pca_values(0), c.pca_values(1));
    EXPECT_GE(c.pca_values(1), c.pca_values(2));
    EXPECT_GE(c.pca_values(2), 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.pca_vectors.row(k).norm(), 1.0, 1e-6);
    EXPECT_NEAR((c.pca_vectors * c.pca_vectors.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-6);
    // Heights.
    EXPECT_LE(c.z_min, c.height + 1e-6);
    EXPECT_LE(c.height, c.z_max + 1e-6);
    EXPECT_NEAR(c.height, c.center.z(), 1e-9);
    EXPECT_GE(c.height_dev, 0.0);
    EXPECT_LE(c.height_dev, 0.5 * (c.z_max - c.z_min) + 1e-6);
    EXPECT_GE(c.z_min, P.floor_cut_m - 1e-6);
    EXPECT_GT(c.area, 0.0);
    // Footprint: convex, counter-clockwise, >= 3 vertices for planes.
    if (c.type != ComponentType::leg || c.footprint.size() >= 3) {
      ASSERT_GE(c.footprint.size(), 3u) << "a plane needs a polygon footprint";
      // A horizontal plane has a proper polygon; the floor projection of a perfectly flat
      // vertical plane (or a leg face) may degenerate to a segment (zero area), never clockwise.
      if (c.type == ComponentType::horizontal) {
        EXPECT_GT(signed_area(c.footprint), 0.0) << "footprint not counter-clockwise";
      } else {
        EXPECT_GE(signed_area(c.footprint), -1e-12) << "footprint clockwise";
      }
      for (std::size_t i = 0; i < c.footprint.size(); ++i) {
        const Eigen::Vector2d a = c.footprint[i], b = c.footprint[(i + 1) % c.footprint.size()],
                              d = c.footprint[(i + 2) % c.footprint.size()];
        const Eigen::Vector2d e1 = b - a, e2 = d - b;
        EXPECT_GE(e1.x() * e2.y() - e1.y() * e2.x(), -1e-9) << "footprint not convex at vertex " << i;
      }
      // The centre of the points lies inside their floor hull (up to a cell of rounding).
      EXPECT_TRUE(inside_convex(c.footprint, c.center.head<2>(), P.cell_m));
    }
    if (c.type != ComponentType::horizontal) {
      EXPECT_NEAR(c.normal_xy.norm(), 1.0, 1e-6);
    }
  }
}

}  // namespace domus::test
