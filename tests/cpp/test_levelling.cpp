// Levelling stage: transform_from_height_pitch, estimate_levelling on rendered scenes
// (optical and z-up frames), the identity frame, clouds without a floor, transform files.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <string>

#include "domus/error.hpp"
#include "domus/levelling.hpp"
#include "support/component_checks.hpp"
#include "support/synthetic_io.hpp"
#include "support/synthetic_scene.hpp"

namespace {

using domus::Cloud;
using domus::ErrorKind;
using domus::InputFrame;
using domus::Levelling;
using domus::LevellingParams;
using domus::test::box_from_z;
using domus::test::Camera;
using domus::test::expect_error;
using domus::test::kFloorLabel;
using domus::test::RenderOptions;
using domus::test::Scene;
using domus::test::TempDir;

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180.0 / kPi; }

// The angle between two directions [deg].
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return deg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

Eigen::Vector3d apply(const Eigen::Matrix4d& T, const Eigen::Vector3d& p) {
  return T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>();
}

// A room: floor, a 1.2 x 0.8 table (top at 0.75 m) 2.5 m ahead, a back wall 5 m ahead and a
// side wall 2.5 m to the left.
Scene room() {
  Scene s;
  s.add_table(2.5, 0.3, 0.8, 1.2, 0.75);
  s.add_box(box_from_z(5.05, 0.0, 0.1, 8.0, 0.0, 2.6));
  s.add_box(box_from_z(2.5, 2.55, 5.0, 0.1, 0.0, 2.6));
  return s;
}

// ------------------------------------------------------------------ transform_from_height_pitch

TEST(TransformFromHeightPitch, CameraOriginAndAxes) {
  for (double h : {0.5, 1.2, 2.0})
    for (double pitch : {-10.0, 0.0, 20.0, 35.0, 90.0}) {
      SCOPED_TRACE("h=" + std::to_string(h) + " pitch=" + std::to_string(pitch));
      const Eigen::Matrix4d T = domus::transform_from_height_pitch(h, pitch);
      // The camera origin is at height h above the base origin.
      const Eigen::Vector3d o = apply(T, Eigen::Vector3d::Zero());
      EXPECT_NEAR(o.x(), 0.0, 1e-12);
      EXPECT_NEAR(o.y(), 0.0, 1e-12);
      EXPECT_NEAR(o.z(), h, 1e-12);
      const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
      EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
      EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
      const double a = pitch * kPi / 180.0;
      // Optical z (forward): along base x, tilted down by the pitch.
      const Eigen::Vector3d fwd = R * Eigen::Vector3d::UnitZ();
      EXPECT_NEAR((fwd - Eigen::Vector3d(std::cos(a), 0, -std::sin(a))).norm(), 0.0, 1e-12);
      // Optical x (right) is base -y; optical y (down) points down (and back when pitched).
      EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-std::sin(a), 0, -std::cos(a))).norm(),
                  0.0, 1e-12);
      // Same pose as the ray caster's independent construction.
      EXPECT_NEAR((T - domus::test::pose_from_height_pitch_yaw(h, pitch, 0.0)).norm(), 0.0, 1e-12);
    }
}

TEST(TransformFromHeightPitch, PointOnTheOpticalAxisHitsTheFloor) {
  // At 1.2 m, pitched down 30 deg, the optical axis meets the floor 2.4 m ahead (depth).
  const Eigen::Matrix4d T = domus::transform_from_height_pitch(1.2, 30.0);
  const Eigen::Vector3d p = apply(T, Eigen::Vector3d(0, 0, 2.4));
  EXPECT_NEAR(p.z(), 0.0, 1e-9);
  EXPECT_NEAR(p.x(), 2.4 * std::cos(kPi / 6), 1e-9);
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  // A point right of the image centre lands at negative base y (REP-103: y left).
  EXPECT_LT(apply(T, Eigen::Vector3d(0.5, 0, 2.0)).y(), -0.49);
}

TEST(TransformFromHeightPitch, RejectsBadValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_error([] { domus::transform_from_height_pitch(0.0, 10); }, ErrorKind::domain, "camera_height");
  expect_error([] { domus::transform_from_height_pitch(-1.0, 10); }, ErrorKind::domain, "camera_height");
  expect_error([&] { domus::transform_from_height_pitch(nan, 10); }, ErrorKind::domain, "camera_height");
  expect_error([] { domus::transform_from_height_pitch(1.0, 91); }, ErrorKind::domain, "pitch");
  expect_error([&] { domus::transform_from_height_pitch(1.0, nan); }, ErrorKind::domain, "pitch");
}

// ------------------------------------------------------------------ estimation, optical frame

struct OpticalCase {
  double pitch_deg;
  double noise_m;  // depth noise sigma at 1 m (Kinect-like: sigma = noise * z^2)
};

void PrintTo(const OpticalCase& k, std::ostream* os) { *os << "pitch " << k.pitch_deg << " deg, noise " << k.noise_m; }

class EstimateOptical : public ::testing::TestWithParam<OpticalCase> {};

TEST_P(EstimateOptical, RecoversHeightAndUp) {
  const OpticalCase k = GetParam();
  const Camera cam = Camera::from_height_pitch_yaw(1.2, k.pitch_deg, 0.0);
  RenderOptions ro;
  ro.noise_quadratic = k.noise_m;
  ro.seed = 7;
  const Cloud cloud = room().render(cam, ro);
  ASSERT_GT(cloud.count_valid(), 100000u);
  const Levelling L = domus::estimate_levelling(cloud);
  EXPECT_EQ(L.method, "estimated_optical");
  EXPECT_NEAR(L.camera_height_m, 1.2, 0.02);
  // Up direction in the sensor frame: the base z axis (third row of the rotation).
  const Eigen::Vector3d up_true = cam.sensor_to_world.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_est = L.sensor_to_base.block<1, 3>(2, 0).transpose();
  EXPECT_LT(angle_deg(up_true, up_est), 1.0);
  EXPECT_GT(L.floor_points, 1000u);
  EXPECT_LT(L.floor_rms_m, k.noise_m > 0 ? 0.02 : 0.005);
  // The transform is rigid and maps the camera origin to (0, 0, h); its x axis is the
  // camera's forward direction on the floor (no yaw), so base coincides with the true world.
  const Eigen::Matrix3d R = L.sensor_to_base.topLeftCorner<3, 3>();
  EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-6);
  const Eigen::Vector3d o = apply(L.sensor_to_base, Eigen::Vector3d::Zero());
  EXPECT_NEAR(o.z(), L.camera_height_m, 1e-9);
  EXPECT_NEAR((L.sensor_to_base - cam.sensor_to_world).norm(), 0.0, 0.05);
  // After levelling, the floor pixels are at z = 0 and the table top at 0.75 m.
  const Cloud base = domus::transform_cloud(cloud, L.sensor_to_base);
  double floor_err = 0, top_err = 0;
  std::size_t nf = 0, nt = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    if (!Cloud::valid(base.xyz[i])) continue;
    const double z = base.xyz[i].z();
    if (base.label[i] == kFloorLabel && base.xyz[i].head<2>().norm() < 4.0) { floor_err += std::abs(z); ++nf; }
    if (base.label[i] == 0) { top_err += std::abs(z - 0.75); ++nt; }
  }
  ASSERT_GT(nf, 0u);
  ASSERT_GT(nt, 0u);
  EXPECT_LT(floor_err / nf, k.noise_m > 0 ? 0.02 : 0.01);
  EXPECT_LT(top_err / nt, k.noise_m > 0 ? 0.02 : 0.01);
}

INSTANTIATE_TEST_SUITE_P(Pitches, EstimateOptical,
                         ::testing::Values(OpticalCase{20.0, 0.0}, OpticalCase{35.0, 0.0},
                                           OpticalCase{20.0, 0.0025}, OpticalCase{35.0, 0.0025}),
                         [](const ::testing::TestParamInfo<OpticalCase>& i) {
                           return "pitch" + std::to_string(static_cast<int>(i.param.pitch_deg)) +
                                  (i.param.noise_m > 0 ? "_noisy" : "_exact");
                         });

TEST(EstimateLevelling, DeclaredOpticalFrameGivesTheSameResult) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 20.0, 0.0);
  const Cloud cloud = room().render(cam);
  LevellingParams P;
  P.frame = InputFrame::optical;
  const Levelling a = domus::estimate_levelling(cloud, P);
  const Levelling b = domus::estimate_levelling(cloud);
  EXPECT_EQ(a.method, "estimated_optical");
  EXPECT_NEAR((a.sensor_to_base - b.sensor_to_base).norm(), 0.0, 1e-12);
}

TEST(EstimateLevelling, IsDeterministic) {
  const Camera cam = Camera::from_height_pitch_yaw(1.2, 35.0, 0.0);
  RenderOptions ro;
  ro.noise_quadratic = 0.0025;
  const Cloud cloud = room().render(cam, ro);
  const Levelling a = domus::estimate_levelling(cloud), b = domus::estimate_levelling(cloud);
  EXPECT_EQ(a.sensor_to_base, b.sensor_to_base);
  EXPECT_EQ(a.floor_points, b.floor_points);
}

// ------------------------------------------------------------------ estimation, z-up frame

// The room seen from 1.1 m, expressed in a gravity-aligned frame like SUN RGB-D's "upright
// depth" one: x right, y forward, z up, camera at the origin, so the floor is at z = -1.1.
Cloud zup_room(Cloud* base_out = nullptr) {
  const Camera cam = Camera::from_height_pitch_yaw(1.1, 25.0, 0.0);
  const Cloud optical = room().render(cam);
  const Cloud base = domus::test::to_world(optical, cam);
  Cloud zup = base;
  for (auto& p : zup.xyz)
    if (Cloud::valid(p)) p = Eigen::Vector3f(-p.y(), p.x(), p.z() - 1.1f);
  if (base_out) *base_out = base;
  return zup;
}

TEST(EstimateLevelling, ZupFrameAutomatic) {
  const Cloud zup = zup_room();
  for (InputFrame f : {InputFrame::automatic, InputFrame::zup}) {
    SCOPED_TRACE(domus::to_string(f));
    LevellingParams P;
    P.frame = f;
    const Levelling L = domus::estimate_levelling(zup, P);
    EXPECT_EQ(L.method, "estimated_zup");
    EXPECT_NEAR(L.camera_height_m, 1.1, 0.02);
    EXPECT_NEAR(L.sensor_to_base(2, 3), 1.1, 0.02);
    // The horizontal axes are kept: the rotation is (close to) the identity.
    EXPECT_NEAR((L.sensor_to_base.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 0.0, 0.02);
    const Cloud lev = domus::transform_cloud(zup, L.sensor_to_base);
    double floor_err = 0, top_err = 0;
    std::size_t nf = 0, nt = 0;
    for (std::size_t i = 0; i < lev.size(); ++i) {
      if (!Cloud::valid(lev.xyz[i])) continue;
      const double z = lev.xyz[i].z();
      if (lev.label[i] == kFloorLabel && lev.xyz[i].head<2>().norm() < 4.0) { floor_err += std::abs(z); ++nf; }
      if (lev.label[i] == 0) { top_err += std::abs(z - 0.75); ++nt; }
    }
    ASSERT_GT(nf, 1000u);
    ASSERT_GT(nt, 1000u);
    EXPECT_LT(floor_err / nf, 0.01);
    EXPECT_LT(top_err / nt, 0.01);
  }
}

TEST(EstimateLevelling, ZupFrameDeclaredKeepsAxesExactly) {
  const Cloud zup = zup_room();
  LevellingParams P;
  P.frame = InputFrame::zup;
  const Levelling L = domus::estimate_levelling(zup, P);
  EXPECT_EQ(L.method, "estimated_zup");
  // A declared z-up frame: only the floor height is estimated.
  EXPECT_NEAR((L.sensor_to_base.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(L.sensor_to_base(2, 3), 1.1, 0.005);
  EXPECT_NEAR(L.sensor_to_base(0, 3), 0.0, 1e-9);
  EXPECT_NEAR(L.sensor_to_base(1, 3), 0.0, 1e-9);
}

// ------------------------------------------------------------------ identity, errors

TEST(EstimateLevelling, BaseFrameIsIdentity) {
  const Cloud zup = zup_room();
  LevellingParams P;
  P.frame = InputFrame::base;
  const Levelling L = domus::estimate_levelling(zup, P);
  EXPECT_EQ(L.method, "identity");
  EXPECT_EQ(L.sensor_to_base, Eigen::Matrix4d::Identity());
  // Even an empty cloud: nothing is estimated.
  EXPECT_EQ(domus::estimate_levelling(Cloud{}, P).method, "identity");
}

struct WallCase {
  double distance_m, pitch_deg;
};
void PrintTo(const WallCase& k, std::ostream* os) {
  *os << "wall at " << k.distance_m << " m, pitch " << k.pitch_deg << " deg";
}
class NoFloor : public ::testing::TestWithParam<WallCase> {};

// Only a wall (no floor in the scene): the levelling must refuse rather than invent a floor.
TEST_P(NoFloor, OnlyAWallThrows) {
  const WallCase k = GetParam();
  Scene s;
  s.floor = false;
  s.add_box(box_from_z(k.distance_m, 0.0, 0.1, 8.0, -1.0, 3.0));
  const Camera cam = Camera::from_height_pitch_yaw(1.2, k.pitch_deg, 0.0);
  const Cloud cloud = s.render(cam);
  ASSERT_GT(cloud.count_valid(), 200000u);
  try {
    const Levelling L = domus::estimate_levelling(cloud);
    ADD_FAILURE() << "no domus::Error: method " << L.method << ", camera height " << L.camera_height_m
                  << " m, floor points " << L.floor_points;
  } catch (const domus::Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(ErrorKind::domain)) << e.what();
    EXPECT_NE(std::string(e.what()).find("no floor"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Walls, NoFloor,
                         ::testing::Values(WallCase{1.5, 0.0}, WallCase{1.5, 20.0}, WallCase{3.0, 0.0},
                                           WallCase{3.0, 20.0}),
                         [](const ::testing::TestParamInfo<WallCase>& i) {
                           return "d" + std::to_string(static_cast<int>(i.param.distance_m * 10)) + "dm_pitch" +
                                  std::to_string(static_cast<int>(i.param.pitch_deg));
                         });

// A camera lower than min_camera_height_m: its floor is refused as optical, and the cloud,
// which looks optical (every point in front of the sensor), must not be read as zup instead
// (that put the sensor 0.5 m below a "floor" that was a wall). Lowering the bound levels it.
TEST(EstimateLevelling, ImplausibleCameraHeightIsAnErrorNotAZupReading) {
  const Camera cam = Camera::from_height_pitch_yaw(0.10, 5.0, 0.0);
  const Cloud cloud = room().render(cam);
  ASSERT_GT(cloud.count_valid(), 100000u);
  try {
    const Levelling L = domus::estimate_levelling(cloud);
    ADD_FAILURE() << "no domus::Error: method " << L.method << ", camera height " << L.camera_height_m << " m";
  } catch (const domus::Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(ErrorKind::domain)) << e.what();
    EXPECT_NE(std::string(e.what()).find("no plausible floor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_camera_height_m"), std::string::npos) << e.what();
  }
  domus::LevellingParams P;
  P.min_camera_height_m = 0.05;
  const Levelling L = domus::estimate_levelling(cloud, P);
  EXPECT_EQ(L.method, "estimated_optical");
  EXPECT_NEAR(L.camera_height_m, 0.10, 0.02);
}

TEST(EstimateLevelling, EmptyAndBadParams) {
  expect_error([] { domus::estimate_levelling(Cloud{}); }, ErrorKind::empty);
  Cloud nan_cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  nan_cloud.xyz.assign(640 * 480, Eigen::Vector3f(nan, nan, nan));
  nan_cloud.width = 640;
  nan_cloud.height = 480;
  expect_error([&] { domus::estimate_levelling(nan_cloud); }, ErrorKind::empty);
  const Cloud cloud = room().render(Camera::from_height_pitch_yaw(1.2, 20.0, 0.0));
  {
    LevellingParams P;
    P.max_samples = 10;
    expect_error([&] { domus::estimate_levelling(cloud, P); }, ErrorKind::domain, "max_samples");
  }
  {
    LevellingParams P;
    P.prior_cone_deg = 95;
    expect_error([&] { domus::estimate_levelling(cloud, P); }, ErrorKind::domain, "prior_cone_deg");
  }
  {
    LevellingParams P;
    P.floor_inlier_m = -0.01;
    expect_error([&] { domus::estimate_levelling(cloud, P); }, ErrorKind::domain, "floor_inlier_m");
  }
  {
    LevellingParams P;
    P.min_floor_fraction = 0;
    expect_error([&] { domus::estimate_levelling(cloud, P); }, ErrorKind::domain, "min_floor_fraction");
  }
}

// A cone far narrower than the search's finest step (1e-20 degrees, which the search once
// scanned in 1e11 rings) is searched in one ring: the prior itself, right for a camera looking
// level.
TEST(EstimateLevelling, TinyPriorConeKeepsThePrior) {
  const Cloud cloud = room().render(Camera::from_height_pitch_yaw(1.2, 0.0, 0.0));
  LevellingParams P;
  P.prior_cone_deg = 1e-20;
  const Levelling L = domus::estimate_levelling(cloud, P);
  EXPECT_EQ(L.method, "estimated_optical");
  EXPECT_NEAR(L.camera_height_m, 1.2, 0.02);
  EXPECT_NEAR(L.sensor_to_base(2, 1), -1.0, 1e-4);  // base z = -y of the optical frame (the floor fit refines it)
}

TEST(InputFrameNames, ParseAndPrint) {
  for (InputFrame f : {InputFrame::automatic, InputFrame::optical, InputFrame::zup, InputFrame::base})
    EXPECT_EQ(domus::parse_input_frame(domus::to_string(f)), f);
  expect_error([] { domus::parse_input_frame("upside_down"); }, ErrorKind::domain, "upside_down");
}

// ------------------------------------------------------------------ transform_cloud

TEST(TransformCloud, KeepsOrganizationAndNaN) {
  Cloud c;
  c.width = 2;
  c.height = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.xyz = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(nan, nan, nan), Eigen::Vector3f(0, 0, 0),
           Eigen::Vector3f(-1, 0, 2)};
  c.rgb = {1, 2, 3, 4};
  const Eigen::Matrix4d T = domus::transform_from_height_pitch(1.0, 0.0);
  const Cloud out = domus::transform_cloud(c, T);
  EXPECT_EQ(out.width, 2u);
  EXPECT_EQ(out.height, 2u);
  EXPECT_EQ(out.rgb, c.rgb);
  ASSERT_EQ(out.size(), 4u);
  // (1, 2, 3) optical at 1 m, looking horizontally: 3 m ahead, 1 m right, 2 m down.
  EXPECT_NEAR((out.xyz[0] - Eigen::Vector3f(3, -1, -1)).norm(), 0.f, 1e-6f);
  EXPECT_FALSE(Cloud::valid(out.xyz[1]));
  EXPECT_FALSE(Cloud::valid(out.xyz[2]));  // (0,0,0) is "no depth", not a point at the camera
  EXPECT_TRUE(std::isnan(out.xyz[2].x()));
  EXPECT_NEAR((out.xyz[3] - Eigen::Vector3f(2, 1, 1)).norm(), 0.f, 1e-6f);
}

// ------------------------------------------------------------------ read_transform_file

TEST(ReadTransformFile, GoodFiles) {
  TempDir dir;
  const Eigen::Matrix4d T = domus::transform_from_height_pitch(1.3, 27.0);
  {
    std::ofstream f(dir.file("t.txt"));
    f.precision(17);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) f << T(r, c) << (c < 3 ? " " : "\n");
    }
  }
  EXPECT_NEAR((domus::read_transform_file(dir.file("t.txt")) - T).norm(), 0.0, 1e-12);
  // Commas, brackets and one line are accepted too.
  domus::test::write_bytes(dir.file("t2.txt"), "[1, 0, 0, 0.5; 0, 1, 0, -0.25; 0, 0, 1, 1.5; 0, 0, 0, 1]\n");
  Eigen::Matrix4d E = Eigen::Matrix4d::Identity();
  E(0, 3) = 0.5;
  E(1, 3) = -0.25;
  E(2, 3) = 1.5;
  EXPECT_EQ(domus::read_transform_file(dir.file("t2.txt")), E);
}

TEST(ReadTransformFile, Errors) {
  TempDir dir;
  expect_error([&] { domus::read_transform_file(dir.file("missing.txt")); }, ErrorKind::existence,
               dir.file("missing.txt"));
  domus::test::write_bytes(dir.file("15.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n");
  expect_error([&] { domus::read_transform_file(dir.file("15.txt")); }, ErrorKind::format, dir.file("15.txt"));
  domus::test::write_bytes(dir.file("17.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 5\n");
  expect_error([&] { domus::read_transform_file(dir.file("17.txt")); }, ErrorKind::format);
  // Scaling is not a rotation.
  domus::test::write_bytes(dir.file("scale.txt"), "2 0 0 0\n0 2 0 0\n0 0 2 0\n0 0 0 1\n");
  expect_error([&] { domus::read_transform_file(dir.file("scale.txt")); }, ErrorKind::format);
  // Nor is a reflection (orthogonal, determinant -1).
  domus::test::write_bytes(dir.file("mirror.txt"), "1 0 0 0\n0 1 0 0\n0 0 -1 0\n0 0 0 1\n");
  expect_error([&] { domus::read_transform_file(dir.file("mirror.txt")); }, ErrorKind::format);
  // A bad last row.
  domus::test::write_bytes(dir.file("row.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  expect_error([&] { domus::read_transform_file(dir.file("row.txt")); }, ErrorKind::format);
  // Not numbers.
  domus::test::write_bytes(dir.file("text.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 zero\n0 0 0 1\n");
  expect_error([&] { domus::read_transform_file(dir.file("text.txt")); }, ErrorKind::format);
  domus::test::write_bytes(dir.file("nan.txt"), "1 0 0 0\n0 1 0 0\n0 0 1 nan\n0 0 0 1\n");
  expect_error([&] { domus::read_transform_file(dir.file("nan.txt")); }, ErrorKind::format);
  domus::test::write_bytes(dir.file("empty.txt"), "");
  expect_error([&] { domus::read_transform_file(dir.file("empty.txt")); }, ErrorKind::format);
}

}  // namespace
