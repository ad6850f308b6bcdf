// Extraction stage on rendered scenes: each scene is ray-cast into an organized optical-frame
// cloud (support/synthetic_scene), levelled with the camera's known pose, and extracted with
// the default parameters; the components are checked against the scene's true geometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/levelling.hpp"
#include "domus/simulate.hpp"
#include "support/component_checks.hpp"
#include "support/synthetic_scene.hpp"

namespace {

using domus::Cloud;
using domus::Component;
using domus::ComponentType;
using domus::ErrorKind;
using domus::Extraction;
using domus::ExtractionParams;
using domus::test::Box;
using domus::test::box_from_z;
using domus::test::Camera;
using domus::test::describe;
using domus::test::expect_error;
using domus::test::expect_sane;
using domus::test::nearest;
using domus::test::of_type;
using domus::test::RenderOptions;
using domus::test::Scene;

constexpr double kPi = 3.14159265358979323846;
const float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Rendered {
  Cloud base;  // levelled with the known camera pose
  Extraction x;
};

Rendered render_and_extract(const Scene& s, const Camera& cam, const RenderOptions& ro = {},
                            const ExtractionParams& P = {}) {
  Rendered r;
  const Cloud optical = s.render(cam, ro);
  r.base = domus::transform_cloud(optical, cam.sensor_to_world);
  r.x = domus::extract(r.base, P);
  return r;
}

// Projects a world point into the camera; false when it is behind it or outside the image.
bool in_view(const Camera& cam, const Eigen::Vector3d& p_world) {
  const Eigen::Matrix3d R = cam.sensor_to_world.topLeftCorner<3, 3>();
  const Eigen::Vector3d q = R.transpose() * (p_world - cam.sensor_to_world.topRightCorner<3, 1>());
  if (q.z() <= 0) return false;
  const double u = cam.fx * q.x() / q.z() + cam.cx, v = cam.fy * q.y() / q.z() + cam.cy;
  return u >= 0 && u <= cam.width - 1 && v >= 0 && v <= cam.height - 1;
}

// The four upper corners of a box.
std::vector<Eigen::Vector3d> top_corners(const Box& b) {
  const double a = b.yaw_deg * kPi / 180.0;
  std::vector<Eigen::Vector3d> out;
  for (int i : {-1, 1})
    for (int j : {-1, 1}) {
      const double lx = 0.5 * i * b.size.x(), ly = 0.5 * j * b.size.y();
      out.emplace_back(b.center.x() + std::cos(a) * lx - std::sin(a) * ly,
                       b.center.y() + std::sin(a) * lx + std::cos(a) * ly, b.center.z() + 0.5 * b.size.z());
    }
  return out;
}

// Pixels of primitive `id` at least `z_min` above the floor (base frame).
std::size_t visible_above(const Cloud& base, std::uint32_t id, double z_min) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < base.size(); ++i)
    if (base.label[i] == id && Cloud::valid(base.xyz[i]) && base.xyz[i].z() >= z_min) ++n;
  return n;
}

// Mean (base frame) of the pixels of primitive `id` with z >= z_min: the centre the
// component made of exactly those points must have.
Eigen::Vector3d label_mean(const Cloud& base, std::uint32_t id, double z_min) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < base.size(); ++i)
    if (base.label[i] == id && Cloud::valid(base.xyz[i]) && base.xyz[i].z() >= z_min) {
      m += base.xyz[i].cast<double>();
      ++n;
    }
  return n ? Eigen::Vector3d(m / static_cast<double>(n)) : m;
}

double angle_between_deg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

// ------------------------------------------------------------------ a table

class TableScene : public ::testing::TestWithParam<double> {};

// A 1.2 x 0.8 m table (top surface at 0.75 m, 3 cm thick, legs 5 cm square) 2.5 m in front
// of a camera at 1.2 m pitched 25 deg down; the table is turned by the parameter [deg]. All
// of the top and all four legs are in view.
TEST_P(TableScene, OneTopAndFourLegs) {
  const double yaw = GetParam();
  Scene s;
  const std::uint32_t top = s.add_table(2.5, 0.0, 0.8, 1.2, 0.75, 0.05, 0.03, 0.03, yaw);
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  for (const auto& p : top_corners(s.boxes()[top])) ASSERT_TRUE(in_view(cam, p)) << "top corner out of view";
  const Rendered r = render_and_extract(s, cam);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  const auto hs = of_type(r.x, ComponentType::horizontal);
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_NEAR(hs[0]->height, 0.75, 0.01);
  EXPECT_LT(hs[0]->height_dev, 0.005);
  // The whole top is visible from above: 1.2 x 0.8 = 0.96 m^2.
  EXPECT_NEAR(hs[0]->area, 0.96, 0.096);
  // It is made of the top surface's pixels: nearly all of those read (recall; by default a
  // checkerboard, row + column even), and little else.
  ASSERT_TRUE(ExtractionParams{}.checkerboard && r.base.organized());
  std::size_t top_px = 0, hits = 0;
  for (std::size_t i = 0; i < r.base.size(); ++i)
    if ((i / r.base.width + i % r.base.width) % 2 == 0 && r.base.label[i] == top && Cloud::valid(r.base.xyz[i]) &&
        r.base.xyz[i].z() > 0.745)
      ++top_px;
  for (std::uint32_t i : hs[0]->indices) hits += r.base.label[i] == top ? 1 : 0;
  EXPECT_GE(static_cast<double>(hs[0]->points), 0.95 * static_cast<double>(top_px))
      << hs[0]->points << " of the top's " << top_px << " visible surface pixels";
  EXPECT_GE(static_cast<double>(hits), 0.99 * static_cast<double>(hs[0]->points));
  // Its centre is (close to) the mean of the top's visible points: nearer parts are denser,
  // so it lies a few cm in front of the geometric centre.
  EXPECT_LT((hs[0]->center - label_mean(r.base, top, 0.745)).norm(), 0.03);
  EXPECT_LT((hs[0]->center.head<2>() - Eigen::Vector2d(2.5, 0.0)).norm(), 0.10);
  // Its footprint covers the table's: every top corner lies inside, up to the spacing of the
  // samples at the far corners (about 4 cm along the view at 3 m, seen this obliquely).
  for (const auto& p : top_corners(s.boxes()[top]))
    EXPECT_TRUE(domus::test::inside_convex(hs[0]->footprint, p.head<2>(), 0.05))
        << "corner (" << p.x() << ", " << p.y() << ") outside the footprint";
  // No vertical plane: the top's 3 cm edges are far below min_vertical_span_m.
  EXPECT_EQ(of_type(r.x, ComponentType::vertical).size(), 0u);
  // Four legs, each at a true leg position, reaching from near the floor cut upwards.
  const auto legs = of_type(r.x, ComponentType::leg);
  EXPECT_EQ(legs.size(), 4u);
  for (std::uint32_t id = top + 1; id <= top + 4; ++id) {
    const Eigen::Vector2d xy = s.boxes()[id].center.head<2>();
    SCOPED_TRACE("leg at (" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) + ")");
    ASSERT_GT(visible_above(r.base, id, 0.10), 300u);
    const Component* l = nearest(r.x, ComponentType::leg, xy);
    ASSERT_NE(l, nullptr);
    EXPECT_LT((l->center.head<2>() - xy).norm(), 0.05);
    EXPECT_LT(l->z_min, 0.15);
    EXPECT_GT(l->z_max, 0.45);
    EXPECT_LE(l->z_max, 0.76);
    EXPECT_GT(std::abs(l->pca_vectors(0, 2)), 0.9);
  }
}

INSTANTIATE_TEST_SUITE_P(Yaw, TableScene, ::testing::Values(0.0, 20.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return "yaw" + std::to_string(static_cast<int>(i.param));
                         });

// ------------------------------------------------------------------ a chair

struct ChairView {
  const char* name;
  double yaw_deg;      // the chair's turn (0: facing the camera squarely) [deg]
  double cam_height_m; // camera height [m]
  double pitch_deg;    // camera pitch [deg]
  int min_legs;        // legs with >= 300 visible pixels above the floor cut in this view
};

void PrintTo(const ChairView& v, std::ostream* os) { *os << v.name; }

class ChairScene : public ::testing::TestWithParam<ChairView> {};

// A chair 2 m ahead, facing the camera: seat 0.45 x 0.45 m (top at 0.45 m, 3 cm thick), four
// 4 cm legs at its corners, a backrest 0.45 wide x 0.45 tall x 3 cm standing on the seat's
// back edge (z 0.45 - 0.90 m). Expected: the seat as a horizontal plane, the backrest as a
// vertical plane entirely above the seat, and every visible leg as a leg.
//  - "frontal": squarely in front of a low camera; the back legs show below the seat only.
//  - "oblique": turned 20 deg, camera at 1.2 m; the back leg on the visible side is seen all
//    the way up to the seat, just under the backrest.
TEST_P(ChairScene, SeatBackrestLegs) {
  const ChairView k = GetParam();
  const double a = k.yaw_deg * kPi / 180.0;
  const Eigen::Vector2d c(2.0, 0.0);
  Scene s;
  const std::uint32_t seat = s.add_table(c.x(), c.y(), 0.45, 0.45, 0.45, 0.04, 0.03, 0.0, k.yaw_deg);
  // The back is the seat's +x (local) edge, away from the camera.
  const double bx = 0.45 / 2 - 0.015;
  const Eigen::Vector2d back_xy = c + bx * Eigen::Vector2d(std::cos(a), std::sin(a));
  const std::uint32_t back = s.add_box(box_from_z(back_xy.x(), back_xy.y(), 0.03, 0.45, 0.45, 0.90, k.yaw_deg));
  const Camera cam = Camera::from_height_pitch_yaw(k.cam_height_m, k.pitch_deg, 0.0);
  for (const auto& p : top_corners(s.boxes()[back])) ASSERT_TRUE(in_view(cam, p));
  const Rendered r = render_and_extract(s, cam);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  // Seat: one horizontal plane at 0.45 m; its visible top is 0.45 x 0.42 (the backrest covers
  // the last 3 cm).
  const auto hs = of_type(r.x, ComponentType::horizontal);
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_NEAR(hs[0]->height, 0.45, 0.01);
  EXPECT_NEAR(hs[0]->area, 0.45 * 0.42, 0.1 * 0.45 * 0.42);
  EXPECT_LT((hs[0]->center - label_mean(r.base, seat, 0.445)).norm(), 0.02);
  // Backrest: a vertical plane above the seat, facing the camera.
  const Component* v = nearest(r.x, ComponentType::vertical, back_xy);
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(of_type(r.x, ComponentType::vertical).size(), 1u);
  EXPECT_LT((v->center.head<2>() - back_xy).norm(), 0.05);
  EXPECT_GE(v->z_min, 0.40) << "the backrest reaches below the seat";
  EXPECT_NEAR(v->z_max, 0.90, 0.02);
  EXPECT_NEAR(v->height, 0.675, 0.03);
  EXPECT_NEAR(v->area, 0.45 * 0.45, 0.2 * 0.45 * 0.45);
  EXPECT_LT(angle_between_deg(v->normal_xy, -Eigen::Vector2d(std::cos(a), std::sin(a))), 10.0);
  // Legs: every leg with a fair visible part below the seat is found where it stands.
  int checked = 0;
  for (std::uint32_t id = seat + 1; id <= seat + 4; ++id) {
    const Eigen::Vector2d xy = s.boxes()[id].center.head<2>();
    const std::size_t vis = visible_above(r.base, id, 0.10);
    SCOPED_TRACE("leg " + std::to_string(id) + " at (" + std::to_string(xy.x()) + ", " +
                 std::to_string(xy.y()) + "), " + std::to_string(vis) + " visible pixels");
    if (vis < 300) continue;
    ++checked;
    const Component* l = nearest(r.x, ComponentType::leg, xy);
    ASSERT_NE(l, nullptr);
    EXPECT_LT((l->center.head<2>() - xy).norm(), 0.05);
    EXPECT_LT(l->z_min, 0.15);
    EXPECT_GT(l->z_max, 0.25);
    EXPECT_LE(l->z_max, 0.46);
  }
  EXPECT_GE(checked, k.min_legs) << "the viewpoint should show more legs";
  // Legs with fewer visible pixels than checked above may be found too, but never more than 4.
  EXPECT_GE(of_type(r.x, ComponentType::leg).size(), static_cast<std::size_t>(checked));
  EXPECT_LE(of_type(r.x, ComponentType::leg).size(), 4u);
}

INSTANTIATE_TEST_SUITE_P(Views, ChairScene,
                         ::testing::Values(ChairView{"frontal", 0.0, 0.9, 15.0, 4},
                                           ChairView{"oblique", 20.0, 1.2, 25.0, 3}),
                         [](const ::testing::TestParamInfo<ChairView>& i) { return std::string(i.param.name); });

// ------------------------------------------------------------------ a leg under a box

// A box standing on a low table's top, its front face flush with the table's front edge and
// with the front face of the leg under it: the leg, the top's edge and the box's face form
// one narrow column on the floor-projection line. The leg must come out as a leg under the
// top, and the box's face as a plane above it, not one plane from the floor to 0.6 m (which
// recognition took for a couch's back panel rising through its seat).
TEST(NarrowLegSplit, BoxOnATableOverItsLegIsNotPartOfTheLeg) {
  Scene s;
  s.add_table(2.5, 0.0, 0.5, 0.9, 0.40, 0.05, 0.03, 0.0);  // legs flush with the top's edges
  // the near-left leg spans x 2.25-2.30, y -0.45 to -0.40; the box is 0.2 m wide (y), 0.2 m tall
  s.add_box(box_from_z(2.325, -0.35, 0.15, 0.20, 0.40, 0.60));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Rendered r = render_and_extract(s, cam);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  const Component* leg = nearest(r.x, ComponentType::leg, Eigen::Vector2d(2.275, -0.425));
  ASSERT_NE(leg, nullptr);
  EXPECT_LT((leg->center.head<2>() - Eigen::Vector2d(2.275, -0.425)).norm(), 0.05);
  EXPECT_LT(leg->z_min, 0.15);
  EXPECT_LE(leg->z_max, 0.41);
  const Component* face = nearest(r.x, ComponentType::vertical, Eigen::Vector2d(2.25, -0.35));
  ASSERT_NE(face, nullptr);
  EXPECT_NEAR(face->center.x(), 2.25, 0.03);
  EXPECT_GE(face->z_min, 0.36);
  EXPECT_NEAR(face->z_max, 0.60, 0.02);
  for (const Component* v : of_type(r.x, ComponentType::vertical))
    EXPECT_FALSE(v->z_min < 0.3 && v->z_max > 0.5) << v->id << " spans the leg and the box";
}

// leg_min_length_m 0 is a valid setting: a narrow panel from the floor (a 0.25 m wide,
// 0.6 m tall box 2 m ahead) then has no leg rows below its first, wide one, and stays one
// vertical plane (the split found no leg rows to cut off; it once read past them).
TEST(NarrowLegSplit, NoLegRowsWithZeroLegLength) {
  Scene s;
  s.add_box(box_from_z(2.0, 0.0, 0.10, 0.25, 0.0, 0.60));
  const Camera cam = Camera::from_height_pitch_yaw(1.0, 20.0, 0.0);
  ExtractionParams P;
  P.leg_min_length_m = 0;
  const Rendered r = render_and_extract(s, cam, {}, P);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  const Component* v = nearest(r.x, ComponentType::vertical, Eigen::Vector2d(1.95, 0.0));
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->center.x(), 1.95, 0.03);
  EXPECT_LT(v->z_min, 0.15);
  EXPECT_GT(v->z_max, 0.55);  // its top's points near 0.6 m go to the box's top plane
  EXPECT_EQ(of_type(r.x, ComponentType::leg).size(), 0u);
}

// ------------------------------------------------------------------ a wall corner

// Two 2.5 m walls meeting at 90 deg (one along x at y = 1.5, one along y at x = 3), seen from
// inside the corner.
TEST(WallCorner, TwoPerpendicularVerticals) {
  Scene s;
  s.add_box(box_from_z(1.5, 1.5, 3.0, 0.1, 0.0, 2.5));
  s.add_box(box_from_z(3.0, 0.0, 0.1, 3.0, 0.0, 2.5));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 15.0, 40.0, 0.5, -0.5);
  const Rendered r = render_and_extract(s, cam);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  EXPECT_EQ(of_type(r.x, ComponentType::horizontal).size(), 0u);
  const auto vs = of_type(r.x, ComponentType::vertical);
  ASSERT_EQ(vs.size(), 2u);
  EXPECT_NEAR(angle_between_deg(vs[0]->normal_xy, vs[1]->normal_xy), 90.0, 5.0);
  const Component* left = nearest(r.x, ComponentType::vertical, Eigen::Vector2d(1.5, 1.45));
  const Component* front = nearest(r.x, ComponentType::vertical, Eigen::Vector2d(2.95, 0.0));
  ASSERT_NE(left, front);
  // Inner faces: y = 1.45 and x = 2.95; normals face the room.
  EXPECT_NEAR(left->center.y(), 1.45, 0.02);
  EXPECT_NEAR(front->center.x(), 2.95, 0.02);
  EXPECT_LT(angle_between_deg(left->normal_xy, Eigen::Vector2d(0, -1)), 5.0);
  EXPECT_LT(angle_between_deg(front->normal_xy, Eigen::Vector2d(-1, 0)), 5.0);
  EXPECT_LT(std::sqrt(left->pca_values(2)), 0.01);
  EXPECT_LT(std::sqrt(front->pca_values(2)), 0.01);
  EXPECT_GT(left->area, 1.0);
  EXPECT_GT(front->area, 1.0);
}

// ------------------------------------------------------------------ two tables

TEST(TwoTables, SameHeightHalfAMetreApart) {
  Scene s;
  // 0.6 (deep) x 0.8 (wide) tops at 0.75 m, centres at y = +-0.65: a 0.5 m gap between them.
  const std::uint32_t left_top = s.add_table(2.5, 0.65, 0.6, 0.8, 0.75);
  const std::uint32_t right_top = s.add_table(2.5, -0.65, 0.6, 0.8, 0.75);
  const Rendered r = render_and_extract(s, Camera::from_height_pitch_yaw(1.4, 28.0, 0.0));
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  const auto hs = of_type(r.x, ComponentType::horizontal);
  ASSERT_EQ(hs.size(), 2u);
  for (double y : {0.65, -0.65}) {
    const Component* h = nearest(r.x, ComponentType::horizontal, Eigen::Vector2d(2.5, y));
    ASSERT_NE(h, nullptr);
    // Its centre is the mean of that top's visible points (nearer parts are denser).
    const std::uint32_t top = y > 0 ? left_top : right_top;
    EXPECT_LT((h->center - label_mean(r.base, top, 0.745)).norm(), 0.03);
    EXPECT_LT((h->center.head<2>() - Eigen::Vector2d(2.5, y)).norm(), 0.10);
    EXPECT_NEAR(h->height, 0.75, 0.01);
    EXPECT_NEAR(h->area, 0.48, 0.048);
  }
  EXPECT_EQ(of_type(r.x, ComponentType::leg).size(), 8u);
}

// The numbering docs/extraction.md §4 promises: two equal tops seen symmetrically have the
// same area, and their ids then follow their position (centre x, then y); legs go by position.
// (Here the stages happen to meet the tops in that order too, so this guards the contract, not
// the tie-break alone.)
TEST(TwoTables, EqualAreasAreNumberedByPosition) {
  Scene s;
  s.add_table(2.5, 0.65, 0.6, 0.8, 0.75);
  s.add_table(2.5, -0.65, 0.6, 0.8, 0.75);
  const Rendered r = render_and_extract(s, Camera::from_height_pitch_yaw(1.4, 28.0, 0.0));
  SCOPED_TRACE(describe(r.x));
  const auto hs = of_type(r.x, ComponentType::horizontal);
  ASSERT_EQ(hs.size(), 2u);
  ASSERT_EQ(hs[0]->area, hs[1]->area);  // the scene is symmetric about the camera's axis
  EXPECT_EQ(hs[0]->id, "h0");
  EXPECT_EQ(hs[1]->id, "h1");
  const double dx = hs[0]->center.x() - hs[1]->center.x();
  EXPECT_TRUE(dx < 0 || (dx == 0 && hs[0]->center.y() < hs[1]->center.y()))
      << "h0 at " << hs[0]->center.transpose() << ", h1 at " << hs[1]->center.transpose();
  // The legs are numbered by position too.
  const auto ls = of_type(r.x, ComponentType::leg);
  for (std::size_t i = 1; i < ls.size(); ++i) EXPECT_LE(ls[i - 1]->center.x(), ls[i]->center.x());
}

// ------------------------------------------------------------------ steep surfaces

// A bare wall 4.6 m away, seen by the simulated Kinect (depth steps of about 6 cm there): each
// step moves the wall's points along their rays, so some floor cells hold a few centimetres of
// the wall's height and nothing just above or below, and a band of the height histogram takes
// them for a "horizontal plane" along the wall: 10 of them above 0.2 m without the test (13 when
// it was written). With
// steep_min_share such clusters, whose cells and their neighbours along the line of sight hold
// the wall's other heights, are no planes. (The strip at the floor cut, the wall's foot, has no
// points below it and stays: docs/extraction.md §2.)
TEST(SteepSurfaces, AFarWallSeenThroughDepthStepsGivesNoHorizontalPlane) {
  domus::sim::SceneDescription s;
  s.walls.push_back({{4.6, 3.0}, {4.6, -3.0}, 2.5, 0.1});
  s.camera.height_m = 1.05;
  s.camera.pitch_deg = 25.0;
  s.seed = 3;
  const domus::sim::SimResult r = domus::sim::simulate(s);
  const Cloud base = domus::transform_cloud(r.cloud, r.sensor_to_base);
  auto on_wall = [](const Extraction& x) {
    std::size_t n = 0;
    for (const Component* h : of_type(x, ComponentType::horizontal)) n += h->center.x() > 4.3 && h->height > 0.2;
    return n;
  };
  ExtractionParams far;  // the wall lies beyond the default max_range_m (4.5 m); every pixel
  far.max_range_m = 6.0;  // is read, as when this was written (before the default checkerboard)
  far.checkerboard = false;
  ExtractionParams off = far;
  off.steep_min_share = 0;
  const Extraction without = domus::extract(base, off);
  SCOPED_TRACE("without the test: " + describe(without));
  ASSERT_GE(on_wall(without), 10u);  // the artefact this guards against
  const Extraction x = domus::extract(base, far);
  SCOPED_TRACE("with it: " + describe(x));
  EXPECT_EQ(on_wall(x), 0u);
  // the wall is still there, as vertical planes
  std::size_t wall_points = 0;
  for (const Component* v : of_type(x, ComponentType::vertical))
    if (v->center.x() > 4.3) wall_points += v->points;
  std::size_t wall_points_off = 0;
  for (const Component* v : of_type(without, ComponentType::vertical))
    if (v->center.x() > 4.3) wall_points_off += v->points;
  EXPECT_GE(wall_points, wall_points_off);
  EXPECT_GT(wall_points, 60000u);  // their points went to the wall (48,838 without the test)
}

// ------------------------------------------------------------------ area independent of range

// Area of the single component of `type` in a rendered scene (fails when not exactly one).
double single_area(const Scene& s, const Camera& cam, ComponentType type) {
  const Rendered r = render_and_extract(s, cam);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  EXPECT_EQ(r.x.components.size(), 1u);
  const auto cs = of_type(r.x, type);
  if (cs.size() != 1) {
    ADD_FAILURE() << "expected one " << domus::to_string(type) << " component";
    return -1;
  }
  return cs[0]->area;
}

// A plate (1 cm thick, top at 0.75 m) seen from a camera at 1.6 m, its centre 1 m and 4 m
// ahead, the camera pitched to look at the centre. The area on the own plane must not depend
// on the range (the point density does, by a factor of ~100).
//
// Occupancy has one known, documented loss (docs/extraction.md, §4): the outermost samples lie
// on average half a sample spacing inside the near and far edges. At 4 m, seen this obliquely,
// rows are ~3.75 cm apart along the view, so a plate loses ~3.75 cm of depth times its width.
// A 0.6 x 1.0 m plate (1.0 m deep) loses ~4 %; the same plate turned (0.6 m deep) ~6 %.
std::pair<double, double> plate_areas(double deep_m, double wide_m) {
  double area[2];
  int k = 0;
  for (double d : {1.0, 4.0}) {
    Scene s;
    s.floor = true;
    s.add_box(box_from_z(d, 0.0, deep_m, wide_m, 0.74, 0.75));
    const Camera cam = Camera::from_height_pitch_yaw(1.6, std::atan2(0.85, d) * 180.0 / kPi, 0.0);
    for (const auto& p : top_corners(s.boxes()[0])) EXPECT_TRUE(in_view(cam, p));
    area[k++] = single_area(s, cam, ComponentType::horizontal);
  }
  return {area[0], area[1]};
}

TEST(AreaVersusRange, HorizontalPlane) {
  const auto [a1, a4] = plate_areas(1.0, 0.6);
  EXPECT_NEAR(a4 / a1, 1.0, 0.05) << "1 m: " << a1 << " m^2, 4 m: " << a4 << " m^2";
  EXPECT_NEAR(a1, 0.6, 0.03);
  EXPECT_NEAR(a4, 0.6, 0.03);
}

TEST(AreaVersusRange, HorizontalPlaneTurnedLosesHalfASpacingAtEachEdge) {
  const auto [a1, a4] = plate_areas(0.6, 1.0);
  EXPECT_NEAR(a1, 0.6, 0.03);
  // The loss at 4 m is one row spacing (~3.75 cm) times the 1.0 m width: 0.5625 m^2 expected.
  EXPECT_NEAR(a4, 0.6 - 0.0375, 0.015) << "1 m: " << a1 << " m^2, 4 m: " << a4 << " m^2";
}

// A 0.8 wide x 0.6 tall panel (2 cm thick, z 0.6 - 1.2 m) facing the camera at 1 m and 4 m.
TEST(AreaVersusRange, VerticalPlane) {
  double area[2];
  int k = 0;
  for (double d : {1.0, 4.0}) {
    Scene s;
    s.add_box(box_from_z(d + 0.01, 0.0, 0.02, 0.8, 0.6, 1.2));
    const Camera cam = Camera::from_height_pitch_yaw(1.6, std::atan2(0.7, d) * 180.0 / kPi, 0.0);
    area[k++] = single_area(s, cam, ComponentType::vertical);
  }
  EXPECT_NEAR(area[1] / area[0], 1.0, 0.05) << "1 m: " << area[0] << " m^2, 4 m: " << area[1] << " m^2";
  EXPECT_NEAR(area[0], 0.48, 0.048);
  EXPECT_NEAR(area[1], 0.48, 0.048);
}

// ------------------------------------------------------------------ invalid points

Scene table_scene() {
  Scene s;
  s.add_table(2.5, 0.0, 0.8, 1.2, 0.75);
  s.add_box(box_from_z(4.0, 0.0, 0.05, 3.0, 0.0, 2.0));  // a wall behind it
  return s;
}

// area_rel applies to planes; legs get leg_area_rel (a leg's "own plane" is chosen from the
// horizontal spread of a nearly round blob, so its area is less stable).
void expect_same_components(const Extraction& a, const Extraction& b, double height_tol, double area_rel,
                            double centre_tol, double leg_area_rel) {
  ASSERT_EQ(a.components.size(), b.components.size()) << describe(a) << describe(b);
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const Component& p = a.components[i];
    const Component& q = b.components[i];
    SCOPED_TRACE(describe(p) + "  vs  " + describe(q));
    EXPECT_EQ(p.id, q.id);
    EXPECT_EQ(p.type, q.type);
    EXPECT_NEAR(p.height, q.height, height_tol);
    EXPECT_NEAR(p.area, q.area, (p.type == ComponentType::leg ? leg_area_rel : area_rel) * p.area);
    EXPECT_NEAR((p.center - q.center).norm(), 0.0, centre_tol);
  }
}

// An unorganized cloud with NaN entries interleaved: exactly the same components, the
// indices pointing at the same points.
TEST(InvalidPoints, InterleavedNaNChangeNothing) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Cloud base = domus::transform_cloud(table_scene().render(cam), cam.sensor_to_world);
  Cloud plain, holey;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& p : base.xyz) {
    if (!Cloud::valid(p)) continue;
    plain.xyz.push_back(p);
    while (u(rng) < 0.2) holey.xyz.push_back(Eigen::Vector3f(kNaN, kNaN, kNaN));
    if (u(rng) < 0.05) holey.xyz.push_back(Eigen::Vector3f(0, 0, 0));  // "no depth"
    holey.xyz.push_back(p);
  }
  plain.width = static_cast<std::uint32_t>(plain.xyz.size());
  holey.width = static_cast<std::uint32_t>(holey.xyz.size());
  ASSERT_EQ(plain.count_valid(), holey.count_valid());
  ASSERT_GT(holey.size(), plain.size() + plain.size() / 10);
  const Extraction a = domus::extract(plain), b = domus::extract(holey);
  expect_sane(b, holey, {});
  ASSERT_GE(a.components.size(), 5u) << describe(a);
  expect_same_components(a, b, 1e-9, 1e-9, 1e-9, 1e-9);
  for (std::size_t i = 0; i < a.components.size() && i < b.components.size(); ++i) {
    const Component& p = a.components[i];
    const Component& q = b.components[i];
    EXPECT_EQ(p.points, q.points);
    ASSERT_EQ(p.indices.size(), q.indices.size());
    for (std::size_t j = 0; j < p.indices.size(); ++j)
      ASSERT_EQ(plain.xyz[p.indices[j]], holey.xyz[q.indices[j]]);
  }
}

// An organized frame with 5 % of its pixels knocked out at random: the same components.
TEST(InvalidPoints, SprinkledNaNKeepComponents) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Cloud base = domus::transform_cloud(table_scene().render(cam), cam.sensor_to_world);
  Cloud holey = base;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::size_t knocked = 0;
  for (auto& p : holey.xyz)
    if (Cloud::valid(p) && u(rng) < 0.05) { p = Eigen::Vector3f(kNaN, kNaN, kNaN); ++knocked; }
  ASSERT_GT(knocked, 5000u);
  const Extraction a = domus::extract(base), b = domus::extract(holey);
  expect_sane(b, holey, {});
  ASSERT_GE(a.components.size(), 5u) << describe(a);
  expect_same_components(a, b, 0.01, 0.10, 0.03, 0.30);
}

// The pixels a sampled extraction reads: the kept ones among those (row, col) that `take` allows.
std::size_t kept_pixels(const Cloud& c, const ExtractionParams& P, const std::function<bool(std::size_t, std::size_t)>& take) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3f& p = c.xyz[i];
    if (take(i / c.width, i % c.width) && p.z() >= P.floor_cut_m && p.z() < P.max_height_m &&
        std::abs(p.x()) <= P.max_range_m && std::abs(p.y()) <= P.max_range_m)
      ++n;
  }
  return n;
}

// A checkerboard of an organized frame (the default): exactly the pixels with row + col even
// are read, about half; the table and its legs come out as with every pixel read, within the
// tolerances of a frame with 5 % of its pixels missing (areas are from occupancy, so they do
// not halve); points about halve.
TEST(Sampling, CheckerboardReadsHalfThePixelsAndKeepsTheComponents) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Cloud base = domus::transform_cloud(table_scene().render(cam), cam.sensor_to_world);
  ASSERT_TRUE(base.organized());
  const ExtractionParams cb;
  ASSERT_TRUE(cb.checkerboard);
  ExtractionParams every;
  every.checkerboard = false;
  const Extraction a = domus::extract(base, every), b = domus::extract(base);
  expect_sane(b, base, {});
  const std::size_t all = kept_pixels(base, cb, [](std::size_t, std::size_t) { return true; });
  const std::size_t even = kept_pixels(base, cb, [](std::size_t r, std::size_t c) { return (r + c) % 2 == 0; });
  EXPECT_EQ(a.points_above_floor, all);
  EXPECT_EQ(b.points_above_floor, even);
  EXPECT_NEAR(static_cast<double>(even), 0.5 * static_cast<double>(all), 0.01 * static_cast<double>(all));
  for (const Component& c : b.components)
    for (std::uint32_t i : c.indices) ASSERT_EQ((i / base.width + i % base.width) % 2, 0u) << c.id << " holds pixel " << i;
  // The same components: as many, each one's nearest of its type in the checkerboard's
  // within the tolerances (the two back legs are mirror images: their ids may
  // swap, so they are paired by position, not by id).
  ASSERT_GE(a.components.size(), 5u) << describe(a);
  ASSERT_EQ(a.components.size(), b.components.size()) << describe(a) << describe(b);
  for (const Component& p : a.components) {
    const Component* q = nullptr;  // the nearest of its type in 3D (the wall is in two pieces, one above the other)
    for (const Component& c : b.components)
      if (c.type == p.type && (!q || (c.center - p.center).norm() < (q->center - p.center).norm())) q = &c;
    ASSERT_NE(q, nullptr) << describe(p);
    SCOPED_TRACE(describe(p) + "  vs  " + describe(*q));
    EXPECT_NEAR((p.center - q->center).norm(), 0.0, 0.03);
    EXPECT_NEAR(p.height, q->height, 0.01);
    EXPECT_NEAR(p.area, q->area, (p.type == ComponentType::leg ? 0.30 : 0.10) * p.area);
    EXPECT_NEAR(static_cast<double>(q->points), 0.5 * static_cast<double>(p.points), 0.05 * static_cast<double>(p.points));
  }
  // with pixel_stride 2: a checkerboard of pixels (2i, 2j), i + j even
  ExtractionParams both = cb;
  both.pixel_stride = 2;
  const Extraction s2 = domus::extract(base, both);
  EXPECT_EQ(s2.points_above_floor, kept_pixels(base, both, [](std::size_t r, std::size_t c) {
              return r % 2 == 0 && c % 2 == 0 && (r / 2 + c / 2) % 2 == 0;
            }));
}

// The thresholds follow the pixels read (half of them: point counts halved, min_cell_points
// divided by sqrt 2); an unorganized cloud is never thinned.
TEST(Sampling, CheckerboardScalesThresholdsOnlyForOrganizedClouds) {
  ExtractionParams cb;
  cb.checkerboard = true;
  Cloud organized;
  organized.xyz.assign(640 * 480, Eigen::Vector3f(1, 0, 0.5));
  organized.width = 640;
  organized.height = 480;
  const ExtractionParams d{}, Q = domus::effective_params(organized, cb);
  EXPECT_EQ(Q.min_horizontal_points, (d.min_horizontal_points + 1) / 2);
  EXPECT_EQ(Q.min_vertical_points, (d.min_vertical_points + 1) / 2);
  EXPECT_EQ(Q.min_leg_points, (d.min_leg_points + 1) / 2);
  EXPECT_EQ(Q.min_cell_points, std::max(1, static_cast<int>(std::lround(d.min_cell_points / std::sqrt(2.0)))));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Cloud base = domus::transform_cloud(table_scene().render(cam), cam.sensor_to_world);
  Cloud plain;
  for (const auto& p : base.xyz)
    if (Cloud::valid(p)) plain.xyz.push_back(p);
  plain.width = static_cast<std::uint32_t>(plain.xyz.size());
  EXPECT_FALSE(domus::effective_params(plain, cb).checkerboard);
  const Extraction a = domus::extract(plain), b = domus::extract(plain, cb);
  EXPECT_EQ(a.points_above_floor, b.points_above_floor);
  expect_same_components(a, b, 1e-9, 1e-9, 1e-9, 1e-9);
}

TEST(InvalidPoints, EmptyAndAllInvalidClouds) {
  expect_error([] { domus::extract(Cloud{}); }, ErrorKind::empty);
  Cloud nan_cloud;
  nan_cloud.width = 640;
  nan_cloud.height = 480;
  nan_cloud.xyz.assign(640 * 480, Eigen::Vector3f(kNaN, kNaN, kNaN));
  expect_error([&] { domus::extract(nan_cloud); }, ErrorKind::empty);
  Cloud zeros;
  zeros.width = 1000;
  zeros.xyz.assign(1000, Eigen::Vector3f::Zero());
  expect_error([&] { domus::extract(zeros); }, ErrorKind::empty);
  Cloud inf_cloud;
  inf_cloud.width = 3;
  const float inf = std::numeric_limits<float>::infinity();
  inf_cloud.xyz = {Eigen::Vector3f(inf, 0, 1), Eigen::Vector3f(0, -inf, 1), Eigen::Vector3f(0, 0, kNaN)};
  expect_error([&] { domus::extract(inf_cloud); }, ErrorKind::empty);
}

// Two points 28 m apart with 5 mm cells would need a floor grid of 5,600 x 5,600 cells (31 M,
// some 2 GB of per-cell arrays): a domain error naming cell_m, before anything is allocated;
// with 2 cm cells (1,400 x 1,400) the same cloud extracts.
TEST(InvalidPoints, AFloorGridTooLargeIsAnError) {
  Cloud c;
  c.width = 2;
  c.xyz = {Eigen::Vector3f(-14, -14, 0.5), Eigen::Vector3f(14, 14, 0.5)};
  ExtractionParams P;
  P.adapt_density = false;
  P.max_range_m = 20;
  P.cell_m = 0.005;
  expect_error([&] { domus::extract(c, P); }, ErrorKind::domain, "cell_m");
  P.cell_m = 0.02;
  EXPECT_EQ(domus::extract(c, P).points_above_floor, 2u);
}

// A cloud whose arrays disagree (built by hand) is a domain error, not a read past its end:
// an organized cloud of 640 x 480 pixels holding 2 points, colours for fewer points than it has.
// So is a transform that is no rigid motion (a zero matrix made every point invalid).
TEST(InvalidPoints, ACloudWhoseArraysDisagreeIsAnError) {
  Cloud c;
  c.width = 640;
  c.height = 480;
  c.xyz = {Eigen::Vector3f(1, 0, 0.5), Eigen::Vector3f(1, 0.1f, 0.5)};
  expect_error([&] { domus::extract(c); }, ErrorKind::domain, "cloud");
  expect_error([&] { domus::estimate_levelling(c); }, ErrorKind::domain, "cloud");
  c.width = 2;
  c.height = 1;
  c.rgb = {0xff0000};
  expect_error([&] { domus::extract(c); }, ErrorKind::domain, "cloud");
  c.rgb.clear();
  EXPECT_EQ(domus::extract(c).points_above_floor, 2u);
  expect_error([&] { domus::transform_cloud(c, Eigen::Matrix4d::Zero()); }, ErrorKind::domain, "transform");
}

// Valid points, but none above the floor cut (or all above max_height_m): no component, no error.
TEST(InvalidPoints, NothingAboveTheFloor) {
  Cloud c;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) c.xyz.emplace_back(0.01f * i, 0.01f * j, 0.0f);
  c.xyz.emplace_back(0.5f, 0.5f, 3.5f);  // above max_height_m
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  const Extraction x = domus::extract(c);
  EXPECT_EQ(x.components.size(), 0u);
  EXPECT_EQ(x.points_above_floor, 0u);
}

// ------------------------------------------------------------------ parameters

TEST(Params, BadValuesAreDomainErrors) {
  const Cloud c = [] {
    Cloud k;
    k.xyz = {Eigen::Vector3f(1, 0, 0.5)};
    k.width = 1;
    return k;
  }();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    const char* name;
    std::function<void(ExtractionParams&)> set;
  };
  const std::vector<Bad> bad = {
      {"cell_m", [](ExtractionParams& p) { p.cell_m = -0.02; }},
      {"cell_m", [](ExtractionParams& p) { p.cell_m = 0.0; }},
      {"cell_m", [&](ExtractionParams& p) { p.cell_m = nan; }},
      {"floor_cut_m", [](ExtractionParams& p) { p.floor_cut_m = -0.1; }},
      {"max_height_m", [](ExtractionParams& p) { p.max_height_m = 0.05; }},
      {"height_bin_m", [](ExtractionParams& p) { p.height_bin_m = 0.0; }},
      {"height_bin_m", [](ExtractionParams& p) { p.height_bin_m = -0.01; }},
      {"thin_cell_m", [](ExtractionParams& p) { p.thin_cell_m = -1; }},
      {"dp_epsilon_frac", [](ExtractionParams& p) { p.dp_epsilon_frac = 1.5; }},
      {"peak_min_prominence_frac", [](ExtractionParams& p) { p.peak_min_prominence_frac = 0; }},
      {"peak_half_width_m", [](ExtractionParams& p) { p.peak_half_width_m = 0; }},
      {"vertical_window_m", [](ExtractionParams& p) { p.vertical_window_m = -0.1; }},
      {"horizontal_dominance", [](ExtractionParams& p) { p.horizontal_dominance = -1; }},
      {"residual_max_bands", [](ExtractionParams& p) { p.residual_max_bands = -1; }},
      {"residual_max_bands", [](ExtractionParams& p) { p.residual_max_bands = 17; }},
      {"on_top_max_rise_m", [](ExtractionParams& p) { p.on_top_max_rise_m = -0.1; }},
      {"steep_min_share", [](ExtractionParams& p) { p.steep_min_share = 1.5; }},
      {"steep_min_share", [](ExtractionParams& p) { p.steep_min_share = -0.1; }},
      {"cluster_gap_cells", [](ExtractionParams& p) { p.cluster_gap_cells = 0; }},
      {"closing_cells", [](ExtractionParams& p) { p.closing_cells = -1; }},
      {"min_horizontal_area_m2", [](ExtractionParams& p) { p.min_horizontal_area_m2 = -0.1; }},
      {"min_vertical_span_m", [](ExtractionParams& p) { p.min_vertical_span_m = 0; }},
      {"min_cell_points", [](ExtractionParams& p) { p.min_cell_points = 0; }},
      {"leg_max_width_m", [](ExtractionParams& p) { p.leg_max_width_m = -0.1; }},
      {"leg_max_radius_m", [](ExtractionParams& p) { p.leg_max_radius_m = 0; }},
      {"leg_min_vertical_cos", [](ExtractionParams& p) { p.leg_min_vertical_cos = 1.5; }},
      {"leg_min_length_m", [](ExtractionParams& p) { p.leg_min_length_m = -1; }},
      {"leg_max_bottom_m", [](ExtractionParams& p) { p.leg_max_bottom_m = -1; }},
      {"leg_merge_gap_m", [](ExtractionParams& p) { p.leg_merge_gap_m = -0.01; }},
      {"leg_merge_gap_m", [](ExtractionParams& p) { p.leg_merge_gap_m = 2; }},
      {"corner_split_m", [](ExtractionParams& p) { p.corner_split_m = 0; }},
      {"vertical_gap_m", [](ExtractionParams& p) { p.vertical_gap_m = 0.01; }},
      {"max_plane_thickness_m", [](ExtractionParams& p) { p.max_plane_thickness_m = 0; }},
      {"min_vertical_area_m2", [](ExtractionParams& p) { p.min_vertical_area_m2 = -1; }},
      {"max_range_m", [](ExtractionParams& p) { p.max_range_m = 0; }},
      {"reference_points", [](ExtractionParams& p) { p.reference_points = 0; }},
      {"max_adapted_cell_m", [](ExtractionParams& p) { p.max_adapted_cell_m = 0; }},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.name);
    ExtractionParams P;
    b.set(P);
    expect_error([&] { domus::validate(P); }, ErrorKind::domain, b.name);
    expect_error([&] { domus::extract(c, P); }, ErrorKind::domain, b.name);
  }
  // Bad parameters win over an empty cloud: the caller learns about the parameter first.
  ExtractionParams P;
  P.cell_m = -1;
  expect_error([&] { domus::extract(Cloud{}, P); }, ErrorKind::domain, "cell_m");
  EXPECT_NO_THROW(domus::validate(ExtractionParams{}));
}

TEST(Params, KeepIndicesOff) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  const Cloud base = domus::transform_cloud(table_scene().render(cam), cam.sensor_to_world);
  ExtractionParams P;
  P.keep_indices = false;
  const Extraction a = domus::extract(base), b = domus::extract(base, P);
  ASSERT_EQ(a.components.size(), b.components.size());
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    EXPECT_TRUE(b.components[i].indices.empty());
    EXPECT_EQ(a.components[i].points, b.components[i].points);
    EXPECT_EQ(a.components[i].area, b.components[i].area);
  }
}

// The default range is a Kinect-class sensor's, 4.5 m in base x or y: a point beyond it is not
// read (NaN-free, above the floor cut), and is with a longer range.
TEST(Params, PointsBeyondTheDefaultRangeAreIgnored) {
  EXPECT_DOUBLE_EQ(ExtractionParams{}.max_range_m, 4.5);
  Cloud c;
  c.xyz = {Eigen::Vector3f(4.4f, 0, 0.5f), Eigen::Vector3f(0, -4.45f, 0.5f), Eigen::Vector3f(4.6f, 0, 0.5f),
           Eigen::Vector3f(1, 4.6f, 0.5f), Eigen::Vector3f(-4.7f, 0, 0.5f)};
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  EXPECT_EQ(domus::extract(c).points_above_floor, 2u);
  ExtractionParams far;
  far.max_range_m = 5.0;
  EXPECT_EQ(domus::extract(c, far).points_above_floor, 5u);
}

// Unorganized sparse clouds get coarser cells and smaller count thresholds; organized never.
TEST(Params, DensityAdaptation) {
  Cloud sparse;
  for (int i = 0; i < 30000; ++i) sparse.xyz.emplace_back(0.001f * i, 0.f, 0.5f);
  sparse.width = 30000;
  const ExtractionParams P = domus::effective_params(sparse, {});
  EXPECT_GT(P.cell_m, 0.02);
  EXPECT_LE(P.cell_m, 0.06 + 1e-12);
  EXPECT_LT(P.min_horizontal_points, 300u);
  EXPECT_GE(P.min_horizontal_points, 5u);
  Cloud organized = sparse;
  organized.width = 300;
  organized.height = 100;
  ExtractionParams every;  // (the default checkerboard halves the thresholds: Sampling.*)
  every.checkerboard = false;
  const ExtractionParams Q = domus::effective_params(organized, every);
  EXPECT_EQ(Q.cell_m, 0.02);
  EXPECT_EQ(Q.min_horizontal_points, 300u);
}

// ------------------------------------------------------------------ the floor

TEST(Floor, FloorAndLowObjectsAreNeverReported) {
  // Floor only, then floor plus a 5 cm high mat: nothing is above the 10 cm floor cut.
  for (bool mat : {false, true}) {
    Scene s;
    if (mat) s.add_box(box_from_z(2.5, 0.0, 1.0, 1.5, 0.0, 0.05));
    const Camera cam = Camera::from_height_pitch_yaw(1.2, 30.0, 0.0);
    const Rendered r = render_and_extract(s, cam);
    EXPECT_EQ(r.x.components.size(), 0u) << describe(r.x);
    EXPECT_EQ(r.x.points_above_floor, 0u);
  }
  // A table over a noisy floor (Kinect-like depth noise, sigma = 1.5 mm * z^2, up to ~4 cm at
  // the 5 m range limit, so some floor points rise above the cut): nothing reported holds a
  // point below the cut (checked by expect_sane), and no component is made of floor pixels.
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  RenderOptions ro;
  ro.noise_quadratic = 0.0015;
  ro.max_range_m = 5.0;
  const Rendered r = render_and_extract(table_scene(), cam, ro);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  for (const auto& c : r.x.components) {
    std::size_t on_floor = 0;
    for (std::uint32_t i : c.indices) on_floor += r.base.label[i] == domus::test::kFloorLabel ? 1 : 0;
    EXPECT_LT(static_cast<double>(on_floor), 0.5 * static_cast<double>(c.points))
        << describe(c) << ": " << on_floor << " floor pixels";
  }
}

// ------------------------------------------------------------------ noise, determinism

TEST(Noise, KinectLikeNoiseKeepsTheTable) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  RenderOptions ro;
  ro.noise_quadratic = 0.0015;  // sigma = 1.5 mm * z^2 (about 9 mm at 2.5 m)
  ro.seed = 3;
  const Rendered r = render_and_extract(table_scene(), cam, ro);
  SCOPED_TRACE(describe(r.x));
  expect_sane(r.x, r.base, {});
  const Component* top = nearest(r.x, ComponentType::horizontal, Eigen::Vector2d(2.5, 0));
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(top->id, "h0");
  EXPECT_NEAR(top->height, 0.75, 0.015);
  EXPECT_NEAR(top->area, 0.96, 0.15);
  const Component* wall = nearest(r.x, ComponentType::vertical, Eigen::Vector2d(3.975, 0));
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->center.x(), 3.975, 0.03);
  EXPECT_GE(of_type(r.x, ComponentType::leg).size(), 2u);
}

TEST(Determinism, SameInputSameOutput) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 10.0);
  RenderOptions ro;
  ro.noise_quadratic = 0.002;
  ro.seed = 11;
  const Cloud base = domus::transform_cloud(table_scene().render(cam, ro), cam.sensor_to_world);
  const Extraction a = domus::extract(base), b = domus::extract(base);
  ASSERT_EQ(a.components.size(), b.components.size());
  ASSERT_GT(a.components.size(), 0u);
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const Component& p = a.components[i];
    const Component& q = b.components[i];
    EXPECT_EQ(p.id, q.id);
    EXPECT_EQ(p.type, q.type);
    EXPECT_EQ(p.points, q.points);
    EXPECT_EQ(p.indices, q.indices);
    EXPECT_EQ(p.height, q.height);
    EXPECT_EQ(p.height_dev, q.height_dev);
    EXPECT_EQ(p.area, q.area);
    EXPECT_EQ(p.center, q.center);
    EXPECT_EQ(p.z_min, q.z_min);
    EXPECT_EQ(p.z_max, q.z_max);
    EXPECT_EQ(p.pca_values, q.pca_values);
    EXPECT_EQ(p.pca_vectors, q.pca_vectors);
    EXPECT_EQ(p.footprint, q.footprint);
    EXPECT_EQ(p.normal_xy, q.normal_xy);
  }
  EXPECT_EQ(a.height_histogram, b.height_histogram);
  EXPECT_EQ(a.points_above_floor, b.points_above_floor);
  // Timing: one entry per stage, in order, non-negative.
  ASSERT_FALSE(a.timing.empty());
  EXPECT_EQ(a.timing.front().stage, "binning");
  for (const auto& t : a.timing) EXPECT_GE(t.ms, 0.0);
  EXPECT_GE(a.total_ms, 0.0);
}

// ------------------------------------------------------------------ compute_features

// A regular 1 cm grid of points: the features have closed-form values.
TEST(Features, HorizontalGrid) {
  Cloud c;
  domus::Component comp;
  comp.type = ComponentType::horizontal;
  for (int i = 0; i < 100; ++i)  // x in [2.005, 2.995]
    for (int j = 0; j < 50; ++j) {  // y in [-0.245, 0.245]
      comp.indices.push_back(static_cast<std::uint32_t>(c.xyz.size()));
      c.xyz.emplace_back(2.005f + 0.01f * i, -0.245f + 0.01f * j, 0.7f);
    }
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  domus::compute_features(c, comp, {});
  EXPECT_EQ(comp.points, 5000u);
  EXPECT_NEAR(comp.height, 0.7, 1e-6);
  EXPECT_NEAR(comp.height_dev, 0.0, 1e-6);
  EXPECT_NEAR((comp.center - Eigen::Vector3d(2.5, 0.0, 0.7)).norm(), 0.0, 1e-5);
  // Variance of 100 (50) evenly spaced values 1 cm apart: (n^2 - 1) / 12 cm^2.
  EXPECT_NEAR(comp.pca_values(0), (100.0 * 100 - 1) / 12 * 1e-4, 1e-6);
  EXPECT_NEAR(comp.pca_values(1), (50.0 * 50 - 1) / 12 * 1e-4, 1e-6);
  EXPECT_NEAR(comp.pca_values(2), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(comp.pca_vectors(0, 0)), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(comp.pca_vectors(1, 1)), 1.0, 1e-6);
  EXPECT_NEAR(std::abs(comp.pca_vectors(2, 2)), 1.0, 1e-6);
  // 1.0 x 0.5 m in 2 cm cells: 0.5 m^2 (allow a row of cells on each side).
  EXPECT_NEAR(comp.area, 0.5, 0.5 * 0.1);
  // Footprint: the rectangle [2.005, 2.995] x [-0.245, 0.245].
  ASSERT_GE(comp.footprint.size(), 4u);
  EXPECT_NEAR(domus::test::signed_area(comp.footprint), 0.99 * 0.49, 0.01);
  for (const auto& q : comp.footprint) {
    EXPECT_GE(q.x(), 2.005 - 1e-5);
    EXPECT_LE(q.x(), 2.995 + 1e-5);
    EXPECT_GE(q.y(), -0.245 - 1e-5);
    EXPECT_LE(q.y(), 0.245 + 1e-5);
  }
}

TEST(Features, VerticalGridNormalFacesTheOrigin) {
  Cloud c;
  domus::Component comp;
  comp.type = ComponentType::vertical;
  // A 0.8 m wide (along y), 0.6 m tall panel at x = 3, z in [0.3, 0.9].
  for (int j = 0; j < 80; ++j)
    for (int k = 0; k < 60; ++k) {
      comp.indices.push_back(static_cast<std::uint32_t>(c.xyz.size()));
      c.xyz.emplace_back(3.0f, -0.395f + 0.01f * j, 0.305f + 0.01f * k);
    }
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  domus::compute_features(c, comp, {});
  EXPECT_NEAR(comp.normal_xy.x(), -1.0, 1e-6);
  EXPECT_NEAR(comp.normal_xy.y(), 0.0, 1e-6);
  EXPECT_NEAR(comp.area, 0.48, 0.48 * 0.1);
  EXPECT_NEAR(comp.z_min, 0.305, 1e-6);
  EXPECT_NEAR(comp.z_max, 0.895, 1e-6);
  EXPECT_NEAR(comp.height, 0.6, 1e-5);
  EXPECT_NEAR(std::abs(comp.pca_vectors(2, 0)), 1.0, 1e-6);  // smallest axis = the normal (x)
  EXPECT_NEAR(comp.pca_values(2), 0.0, 1e-9);
}

// The second search of the height histogram (residual_max_bands). A 1 m x 1 m plane near the
// robot, 40,000 points in one height bin, and a small far one (0.4 m x 0.4 m, 1,600 points
// spread over +-2 cm by range noise, its highest bin about 330): the far plane's peak is under
// 4 % of the highest bin, so the first search has no band for it; with the near plane's
// points taken away the second search finds it.
Cloud near_and_far_planes(double far_x, double far_z) {
  Cloud c;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) c.xyz.emplace_back(1.0f + 0.005f * i, -0.5f + 0.005f * j, 0.445f);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      c.xyz.emplace_back(static_cast<float>(far_x) + 0.01f * i, -0.2f + 0.01f * j,
                         static_cast<float>(far_z) + std::clamp(noise(rng), -0.02f, 0.02f));
  c.width = static_cast<std::uint32_t>(c.xyz.size());
  return c;
}

std::string describe_all(const std::vector<Component>& cs) {
  std::string s;
  for (const Component& c : cs) s += describe(c) + "\n";
  return s;
}

std::vector<Component> horizontals_of(const Extraction& x) {
  std::vector<Component> out;
  for (const Component& c : x.components)
    if (c.type == ComponentType::horizontal) out.push_back(c);
  return out;
}

TEST(ResidualPeaks, SmallFarPlaneBesideALargeNearOneIsFound) {
  const Cloud c = near_and_far_planes(3.5, 0.475);
  ExtractionParams P;
  P.adapt_density = false;  // the thresholds of a full frame
  P.residual_max_bands = 0;
  const std::vector<Component> one = horizontals_of(domus::extract(c, P));
  ASSERT_EQ(one.size(), 1u) << describe_all(one);
  EXPECT_NEAR(one[0].height, 0.445, 1e-3);
  EXPECT_EQ(one[0].points, 40000u);

  P.residual_max_bands = ExtractionParams{}.residual_max_bands;
  const std::vector<Component> two = horizontals_of(domus::extract(c, P));
  ASSERT_EQ(two.size(), 2u) << describe_all(two);
  const Component& far = two[0].center.x() > two[1].center.x() ? two[0] : two[1];
  EXPECT_NEAR(far.center.x(), 3.7, 0.02);
  EXPECT_NEAR(far.center.y(), 0.0, 0.02);
  EXPECT_NEAR(far.height, 0.475, 0.005);
  EXPECT_GT(far.points, 1000u);   // most of its 1,600 points (those of its band)
  EXPECT_NEAR(far.area, 0.16, 0.03);
}

// A plane the second search gives that touches one already taken, within vertical_window_m of
// its height, is the rest of that surface (its noisy far edge), not a surface of its own.
TEST(ResidualPeaks, RestOfATakenPlaneIsNoPlaneOfItsOwn) {
  ExtractionParams P;
  P.adapt_density = false;
  // the small plane against the near one's far edge (x = 2.0): dropped
  const std::vector<Component> touching = horizontals_of(domus::extract(near_and_far_planes(2.0, 0.475), P));
  ASSERT_EQ(touching.size(), 1u) << describe_all(touching);
  EXPECT_NEAR(touching[0].height, 0.445, 1e-3);
  // the same 0.5 m away: a plane of its own
  const std::vector<Component> apart = horizontals_of(domus::extract(near_and_far_planes(2.5, 0.475), P));
  EXPECT_EQ(apart.size(), 2u) << describe_all(apart);
}

// A small plane of the second search lying on a larger plane already taken (pillows 0.15 m
// above a mattress, centred over it) is something on that surface, not a surface of its own
// (on_top_max_rise_m 0.25); 0.30 m above it is one.
TEST(ResidualPeaks, PlaneLyingOnATakenPlaneIsNoPlaneOfItsOwn) {
  ExtractionParams P;
  P.adapt_density = false;
  // the small plane over the near one's middle, which it hides from the camera (no near-plane
  // points under it)
  auto scene = [](double dz) {
    Cloud c = near_and_far_planes(1.3, 0.445 + dz);
    std::vector<Eigen::Vector3f> kept;
    for (const Eigen::Vector3f& p : c.xyz)
      if (!(std::abs(p.z() - 0.445f) < 1e-4f && p.x() >= 1.28f && p.x() <= 1.72f && p.y() >= -0.22f && p.y() <= 0.22f))
        kept.push_back(p);
    c.xyz = kept;
    c.width = static_cast<std::uint32_t>(c.xyz.size());
    return c;
  };
  const std::vector<Component> on = horizontals_of(domus::extract(scene(0.15), P));
  ASSERT_EQ(on.size(), 1u) << describe_all(on);
  EXPECT_NEAR(on[0].height, 0.445, 1e-3);
  const std::vector<Component> above = horizontals_of(domus::extract(scene(0.30), P));
  ASSERT_EQ(above.size(), 2u) << describe_all(above);
  ExtractionParams low = P;
  low.on_top_max_rise_m = 0.10;
  EXPECT_EQ(horizontals_of(domus::extract(scene(0.15), low)).size(), 2u);
}

TEST(Features, EmptyComponentIsAnError) {
  Cloud c;
  c.xyz = {Eigen::Vector3f(1, 1, 1)};
  c.width = 1;
  domus::Component comp;
  expect_error([&] { domus::compute_features(c, comp, {}); }, ErrorKind::domain);
  // an index of an invalid point, or of one beyond 1e4 m: a domain error (was std::length_error
  // or std::bad_alloc from a grid sized by it)
  c.xyz = {Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(std::nanf(""), 0, 0), Eigen::Vector3f(1e30f, 0, 1)};
  c.width = 3;
  comp.indices = {0, 1};
  expect_error([&] { domus::compute_features(c, comp, {}); }, ErrorKind::domain, "indices");
  comp.indices = {0, 2};
  expect_error([&] { domus::compute_features(c, comp, {}); }, ErrorKind::domain, "indices");
  ExtractionParams zero;
  zero.cell_m = 0;
  comp.indices = {0};
  expect_error([&] { domus::compute_features(c, comp, zero); }, ErrorKind::domain, "cell_m");
}

// ------------------------------------------------------------------ tops cut by the image

// A wall 4 m ahead, 3 m tall, seen by a camera 1.2 m high pitched 25 deg down: the image's top
// row meets it at about 1.17 m, where the view, not the wall, ends: its top is cut. A box
// (0.45 x 0.8 m, 0.9 m tall) 2.5 m ahead has the wall above it in the image: its front's top
// is its own. With the first 12 rows invalid (a Kinect's registered depth), the first valid
// row stands for the border.
TEST(TopCut, AWallSeenUpToTheImageTopIsCutABoxFrontIsNot) {
  Scene s;
  s.add_box(box_from_z(4.0, 0.0, 0.05, 4.0, 0.0, 3.0));
  s.add_box(box_from_z(2.5, 0.0, 0.45, 0.8, 0.0, 0.9));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  Rendered r = render_and_extract(s, cam);
  auto check = [](const Extraction& x, double wall_top_m) {
    const Component* wall = nearest(x, ComponentType::vertical, {3.975, 0.0});
    const Component* front = nearest(x, ComponentType::vertical, {2.275, 0.0});
    ASSERT_NE(wall, nullptr);
    ASSERT_NE(front, nullptr);
    ASSERT_NE(wall, front) << describe(x);
    EXPECT_NEAR(wall->center.x(), 3.975, 0.05) << describe(*wall);
    EXPECT_NEAR(wall->z_max, wall_top_m, 0.03) << describe(*wall);
    EXPECT_TRUE(wall->top_cut) << describe(*wall);
    EXPECT_NEAR(front->center.x(), 2.275, 0.05) << describe(*front);
    EXPECT_NEAR(front->z_max, 0.9, 0.03) << describe(*front);
    EXPECT_FALSE(front->top_cut) << describe(*front);
  };
  {
    SCOPED_TRACE("whole image");
    check(r.x, 1.167);  // 1.2 - 3.975 tan(25 deg - atan(239.5 / 525)), the middle column
  }
  for (std::size_t i = 0; i < 12 * r.base.width; ++i) r.base.xyz[i] = Eigen::Vector3f(kNaN, kNaN, kNaN);
  {
    SCOPED_TRACE("first 12 rows invalid");
    check(domus::extract(r.base), 1.091);  // row 12: 1.2 - 3.975 tan(25 deg - atan(227.5 / 525))
  }
  // an unorganized cloud has no image border: nothing is cut
  Cloud flat = r.base;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  for (const Component& c : domus::extract(flat).components) EXPECT_FALSE(c.top_cut) << describe(c);
}

// ------------------------------------------------------------------ tops hidden by a nearer surface

// A wall 0.8 m wide, 4 m ahead, seen by a camera 1.2 m high pitched 25 deg down under a slab
// (a table's top, 0.95-1.00 m high, 1.6-2.4 m ahead, 1.2 m wide): above the slab's near lower
// edge the image shows the slab, so the wall's piece ends where the slab hides it (1.2 - 3.975 x
// 0.25 / 1.6 = 0.58 m), not at its own top: hidden, though not cut by the image's border. A
// box's front (0.4 x 0.9 m) 2.275 m ahead off to the side has the floor's far end or nothing
// above it: its top is its own.
TEST(TopHidden, AWallSeenUnderASlabIsHiddenABoxFrontIsNot) {
  Scene s;
  s.add_box(box_from_z(4.0, 0.0, 0.05, 0.8, 0.0, 3.0));
  s.add_box(box_from_z(2.0, 0.0, 0.8, 1.2, 0.95, 1.0));
  s.add_box(box_from_z(2.5, 1.15, 0.45, 0.4, 0.0, 0.9));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 25.0, 0.0);
  Rendered r = render_and_extract(s, cam);
  domus::mark_hidden_tops(r.base, cam.sensor_to_world, r.x.components);
  const Component* wall = nearest(r.x, ComponentType::vertical, {3.975, 0.0});
  const Component* front = nearest(r.x, ComponentType::vertical, {2.275, 1.15});
  ASSERT_NE(wall, nullptr);
  ASSERT_NE(front, nullptr);
  ASSERT_NE(wall, front) << describe(r.x);
  EXPECT_NEAR(wall->center.x(), 3.975, 0.05) << describe(*wall);
  EXPECT_NEAR(wall->z_max, 1.2 - 3.975 * 0.25 / 1.6, 0.03) << describe(*wall);
  EXPECT_FALSE(wall->top_cut) << describe(*wall);
  EXPECT_TRUE(wall->top_hidden) << describe(*wall);
  EXPECT_NEAR(front->center.x(), 2.275, 0.05) << describe(*front);
  EXPECT_NEAR(front->z_max, 0.9, 0.03) << describe(*front);
  EXPECT_FALSE(front->top_hidden) << describe(*front);
  // Without the slab the wall is seen up to the image's top row: cut by the border, so hidden.
  Scene open;
  open.add_box(box_from_z(4.0, 0.0, 0.05, 0.8, 0.0, 3.0));
  Rendered o = render_and_extract(open, cam);
  domus::mark_hidden_tops(o.base, cam.sensor_to_world, o.x.components);
  const Component* bare = nearest(o.x, ComponentType::vertical, {3.975, 0.0});
  ASSERT_NE(bare, nullptr);
  EXPECT_NEAR(bare->z_max, 1.167, 0.03) << describe(*bare);
  EXPECT_TRUE(bare->top_cut) << describe(*bare);
  EXPECT_TRUE(bare->top_hidden) << describe(*bare);
  // An unorganized cloud has no image to look in, and a transform that is not the cloud's own
  // fits no camera: no top is hidden but those the border cuts.
  Cloud flat = r.base;
  flat.width = static_cast<std::uint32_t>(flat.size());
  flat.height = 1;
  Extraction fx = domus::extract(flat);
  domus::mark_hidden_tops(flat, cam.sensor_to_world, fx.components);
  for (const Component& c : fx.components) EXPECT_FALSE(c.top_hidden) << describe(c);
  Extraction wrong = r.x;
  domus::mark_hidden_tops(r.base, Eigen::Matrix4d::Identity(), wrong.components);
  const Component* lost = nearest(wrong, ComponentType::vertical, {3.975, 0.0});
  ASSERT_NE(lost, nullptr);
  EXPECT_FALSE(lost->top_hidden) << describe(*lost);
  for (const Component& c : wrong.components) EXPECT_EQ(c.top_hidden, c.top_cut) << describe(c);
}

}  // namespace

