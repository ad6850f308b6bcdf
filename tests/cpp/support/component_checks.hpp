// Test helpers shared by the extraction and real-frame tests: invariants every extracted
// component must satisfy, and small geometric predicates.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "domus/cloud.hpp"
#include "domus/component.hpp"
#include "domus/error.hpp"
#include "domus/extraction.hpp"

namespace domus::test {

// Checks (with gtest EXPECT_*) the invariants of every component of an extraction of
// `base_cloud` with `params`: ids "h0.."/"v0.."/"l0.." unique and in order (horizontals,
// verticals, legs; horizontals and verticals by decreasing area), points == indices.size()
// when indices are kept, every index valid and above the floor cut, PCA eigenvalues
// descending and >= 0 with orthonormal eigenvectors, z_min <= height <= z_max,
// height_dev >= 0, area > 0, a convex footprint with >= 3 vertices for planes (positive
// counter-clockwise area for horizontal planes; vertical ones may degenerate to a segment),
// the centre inside the footprint, unit normal_xy for vertical planes and legs.
void expect_sane(const Extraction& x, const Cloud& base_cloud, const ExtractionParams& params);

// Signed area of a polygon (positive when counter-clockwise) [m^2].
double signed_area(const std::vector<Eigen::Vector2d>& poly);

// Whether p lies inside the convex polygon (CCW), allowing a margin [m].
bool inside_convex(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p,
                   double margin_m = 0.0);

// The components of a given type.
std::vector<const Component*> of_type(const Extraction& x, ComponentType t);

// The component of type t whose centre is closest (in the floor plane) to xy, or nullptr.
const Component* nearest(const Extraction& x, ComponentType t, const Eigen::Vector2d& xy);

// Runs f and expects a domus::Error of `kind` (and, when given, this culprit).
void expect_error(const std::function<void()>& f, ErrorKind kind, const std::string& culprit = {});

// A one-line description of a component, for failure messages.
std::string describe(const Component& c);
std::string describe(const Extraction& x);

}  // namespace domus::test
