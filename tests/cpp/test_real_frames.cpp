// Levelling + extraction on real frames, levelling estimated from the data (no transform
// given). The shipped PCL frames (data/pcl/) always run; the SUN RGB-D frames come from
// ../shared and are skipped when it is absent.
//
// Expected values: where no ground truth exists (the PCL frames), the components are those a
// person sees in the colour image (the desk at the left, the chair seat, the swivel chair's
// column, the chest of drawers' front), at the positions and heights found when these tests
// were written, with tolerances of a few cm in height and 10-25 cm in position. The SUN RGB-D
// frames come with 3D boxes (see bed_reference_height for how a height is derived from them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"
#include "support/component_checks.hpp"

namespace {

using domus::Cloud;
using domus::Component;
using domus::ComponentType;
using domus::Extraction;
using domus::Levelling;
using domus::test::describe;
using domus::test::expect_sane;
using domus::test::of_type;

std::string source_file(const std::string& rel) { return std::string(DOMUS_SOURCE_DIR) + "/" + rel; }
std::string shared_file(const std::string& rel) { return std::string(DOMUS_SHARED_DIR) + "/data/real/" + rel; }

struct Frame {
  Cloud sensor, base;
  Levelling levelling;
  Extraction x;
};

Frame process(const std::string& path, const domus::LevellingParams& lp = {}) {
  Frame f;
  f.sensor = domus::load_cloud(path);
  f.levelling = domus::estimate_levelling(f.sensor, lp);
  f.base = domus::transform_cloud(f.sensor, f.levelling.sensor_to_base);
  f.x = domus::extract(f.base);
  return f;
}

// The component of type t within max_dist_m (floor plane) of xy whose height is closest to
// height_m (any height when height_m < 0), or nullptr.
const Component* find(const Extraction& x, ComponentType t, const Eigen::Vector2d& xy, double max_dist_m,
                      double height_m = -1) {
  const Component* best = nullptr;
  double bd = 1e300;
  for (const auto& c : x.components) {
    if (c.type != t || (c.center.head<2>() - xy).norm() > max_dist_m) continue;
    const double d = height_m < 0 ? (c.center.head<2>() - xy).norm() : std::abs(c.height - height_m);
    if (d < bd) { bd = d; best = &c; }
  }
  return best;
}

// ------------------------------------------------------------------ PCL office1

class Office1 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { frame_ = new Frame(process(source_file("data/pcl/office1.pcd"))); }
  static void TearDownTestSuite() { delete frame_; frame_ = nullptr; }
  static Frame* frame_;
};
Frame* Office1::frame_ = nullptr;

TEST_F(Office1, LevellingIsPlausible) {
  const Levelling& L = frame_->levelling;
  EXPECT_EQ(L.method, "estimated_optical");
  EXPECT_GE(L.camera_height_m, 1.2);
  EXPECT_LE(L.camera_height_m, 1.5);
  EXPECT_GT(L.floor_points, 100u);
  EXPECT_LT(L.floor_rms_m, 0.02);
}

TEST_F(Office1, ComponentsAreSane) {
  SCOPED_TRACE(describe(frame_->x));
  expect_sane(frame_->x, frame_->base, {});
  EXPECT_GE(of_type(frame_->x, ComponentType::horizontal).size(), 2u);
  EXPECT_GE(of_type(frame_->x, ComponentType::vertical).size(), 3u);
}

// keep_indices off (what recognition and the benchmarks use) carries no cloud index through the
// stages; every feature of every component stays the same to the bit. office1 has planes,
// multi-piece and single-piece wall segments, and pieces standing on legs (the split path).
TEST_F(Office1, KeepIndicesOffChangesNoFeature) {
  domus::ExtractionParams P;
  P.keep_indices = false;
  const Extraction& a = frame_->x;
  const Extraction b = domus::extract(frame_->base, P);
  ASSERT_EQ(a.components.size(), b.components.size());
  std::size_t with_indices = 0;
  for (std::size_t i = 0; i < a.components.size(); ++i) {
    const Component& p = a.components[i];
    const Component& q = b.components[i];
    SCOPED_TRACE(describe(p));
    EXPECT_EQ(p.id, q.id);
    EXPECT_EQ(p.points, q.points);
    EXPECT_EQ(p.indices.size(), p.points);
    with_indices += p.indices.empty() ? 0 : 1;
    EXPECT_TRUE(q.indices.empty());
    EXPECT_EQ(p.height, q.height);
    EXPECT_EQ(p.height_dev, q.height_dev);
    EXPECT_EQ(p.area, q.area);
    EXPECT_EQ(p.center, q.center);
    EXPECT_EQ(p.pca_values, q.pca_values);
    EXPECT_EQ(p.pca_vectors, q.pca_vectors);
    EXPECT_EQ(p.footprint, q.footprint);
  }
  EXPECT_EQ(with_indices, a.components.size());
}

// The desk at the left of the image (base y > 0), about 0.8 m high.
TEST_F(Office1, DeskTop) {
  SCOPED_TRACE(describe(frame_->x));
  const Component* d = find(frame_->x, ComponentType::horizontal, {2.95, 1.43}, 0.25, 0.81);
  ASSERT_NE(d, nullptr) << "no horizontal plane near (2.95, 1.43)";
  EXPECT_NEAR(d->height, 0.81, 0.04);
  EXPECT_GT(d->center.y(), 0.0);
  EXPECT_LT(d->height_dev, 0.03);
  EXPECT_GT(d->area, 0.2);
}

// The office chair's seat, about 0.5 m high, in front of the desk.
TEST_F(Office1, ChairSeat) {
  SCOPED_TRACE(describe(frame_->x));
  const Component* s = find(frame_->x, ComponentType::horizontal, {2.5, 0.86}, 0.20, 0.50);
  ASSERT_NE(s, nullptr) << "no horizontal plane near (2.5, 0.86)";
  EXPECT_NEAR(s->height, 0.50, 0.04);
  EXPECT_GT(s->area, 0.02);
  EXPECT_LT(s->area, 0.4);
}

TEST_F(Office1, FloorNotReported) {
  for (const Component* h : of_type(frame_->x, ComponentType::horizontal))
    EXPECT_GE(h->height, 0.12) << describe(*h);
}

// ------------------------------------------------------------------ PCL region_growing_rgb_tutorial

class RegionGrowing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    frame_ = new Frame(process(source_file("data/pcl/region_growing_rgb_tutorial.pcd")));
  }
  static void TearDownTestSuite() { delete frame_; frame_ = nullptr; }
  static Frame* frame_;
};
Frame* RegionGrowing::frame_ = nullptr;

TEST_F(RegionGrowing, LevellingAndSanity) {
  EXPECT_EQ(frame_->levelling.method, "estimated_optical");
  // A camera held below a metre, looking down at the office floor.
  EXPECT_GT(frame_->levelling.camera_height_m, 0.5);
  EXPECT_LT(frame_->levelling.camera_height_m, 1.2);
  SCOPED_TRACE(describe(frame_->x));
  expect_sane(frame_->x, frame_->base, {});
  for (const Component* h : of_type(frame_->x, ComponentType::horizontal))
    EXPECT_GE(h->height, domus::ExtractionParams{}.floor_cut_m) << describe(*h);
}

// The swivel chair's column: a leg reaching down to the floor cut, under the chair.
TEST_F(RegionGrowing, SwivelChairColumn) {
  SCOPED_TRACE(describe(frame_->x));
  const Component* l = find(frame_->x, ComponentType::leg, {1.71, 0.28}, 0.10);
  ASSERT_NE(l, nullptr) << "no leg near (1.71, 0.28)";
  EXPECT_LT(l->z_min, 0.15);
  EXPECT_GT(l->z_max, 0.22);
  EXPECT_LT(l->z_max, 0.45);
  EXPECT_GT(std::abs(l->pca_vectors(0, 2)), 0.9);
  EXPECT_GE(l->points, 300u);
}

// The front of the chest of drawers: a vertical plane from the floor cut to about 0.54 m.
TEST_F(RegionGrowing, ChestOfDrawersFront) {
  SCOPED_TRACE(describe(frame_->x));
  const Component* v = find(frame_->x, ComponentType::vertical, {1.40, 0.76}, 0.15);
  ASSERT_NE(v, nullptr) << "no vertical plane near (1.40, 0.76)";
  EXPECT_LT(v->z_min, 0.15);
  EXPECT_NEAR(v->z_max, 0.54, 0.08);
  EXPECT_GT(v->area, 0.10);
  EXPECT_LT(std::sqrt(v->pca_values(2)), 0.03);
}

// ------------------------------------------------------------------ SUN RGB-D (../shared)

// One 3D box of a SUN RGB-D label file (PROVENANCE.md §1e): `class x y w h cx cy cz s8 s9 s10
// o1 o2` in the gravity-aligned "upright depth" frame (x right, y forward, z up).
struct SunBox {
  std::string cls;
  Eigen::Vector3d centre;  // [m]
  double half_x = 0, half_y = 0, half_z = 0;  // along the heading, across it, vertical [m]
  double heading = 0;  // [rad]
};

// mmdetection3d's convention: size (dx, dy, dz) = 2 (s9, s8, s10), heading = atan2(o2, o1).
// (VoteNet's opposite sign was checked too: for 000002's bed it puts 13.3k points inside the
// box against 20.6k with this one, so this is the convention the boxes were drawn with.)
std::vector<SunBox> read_sun_labels(const std::string& path) {
  std::ifstream f(path);
  std::vector<SunBox> out;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    SunBox b;
    double x, y, w, h, s8, s9, s10, o1, o2;
    if (!(in >> b.cls >> x >> y >> w >> h >> b.centre.x() >> b.centre.y() >> b.centre.z() >> s8 >> s9 >> s10 >> o1 >> o2))
      continue;
    b.half_x = s9;
    b.half_y = s8;
    b.half_z = s10;
    b.heading = std::atan2(o2, o1);
    out.push_back(b);
  }
  return out;
}

// The box expressed in our base frame. The levelling of a declared z-up frame is a pure
// vertical shift (rotation identity, T(2,3) = -floor height), so this adds the floor offset to
// the centre's z; the full transform is applied anyway.
SunBox to_base(SunBox b, const Eigen::Matrix4d& T) {
  b.centre = T.topLeftCorner<3, 3>() * b.centre + T.topRightCorner<3, 1>();
  const Eigen::Vector3d h = T.topLeftCorner<3, 3>() * Eigen::Vector3d(std::cos(b.heading), std::sin(b.heading), 0);
  b.heading = std::atan2(h.y(), h.x());
  return b;
}

bool in_footprint(const SunBox& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - b.centre.head<2>();
  const double c = std::cos(b.heading), s = std::sin(b.heading);
  return std::abs(c * d.x() + s * d.y()) <= b.half_x && std::abs(-s * d.x() + c * d.y()) <= b.half_y;
}

// The reference height of a box's top surface, from the points alone (no extraction): take
// the levelled points inside the box's footprint (with its heading) and in its upper part,
// above 0.30 m (above the bed frame, the under-bed shadow and any floor noise) and below the
// box's top; slide a 6 cm slab upwards in 2 cm steps and keep the one holding the most
// points -- the dominant horizontal surface (mattress or cushion top; a headboard or a wall
// behind spreads over many slabs and does not win); the reference is the median height of the
// points in that slab. Returns -1 when fewer than 200 points qualify.
double bed_reference_height(const Cloud& base, const SunBox& b, std::size_t* n_upper = nullptr) {
  std::vector<float> z;
  const double top = b.centre.z() + b.half_z;
  for (const auto& p : base.xyz)
    if (Cloud::valid(p) && p.z() > 0.30 && p.z() <= top && in_footprint(b, p.head<2>().cast<double>()))
      z.push_back(p.z());
  if (n_upper) *n_upper = z.size();
  if (z.size() < 200) return -1;
  std::sort(z.begin(), z.end());
  std::size_t best_n = 0;
  double best_lo = 0;
  for (double lo = 0.30; lo + 0.06 <= top + 0.02; lo += 0.02) {
    const auto a = std::lower_bound(z.begin(), z.end(), static_cast<float>(lo));
    const auto e = std::lower_bound(z.begin(), z.end(), static_cast<float>(lo + 0.06));
    const std::size_t n = static_cast<std::size_t>(e - a);
    if (n > best_n) { best_n = n; best_lo = lo; }
  }
  const auto a = std::lower_bound(z.begin(), z.end(), static_cast<float>(best_lo));
  const auto e = std::lower_bound(z.begin(), z.end(), static_cast<float>(best_lo + 0.06));
  return *(a + (e - a) / 2);
}

struct SunCase {
  int frame;
  const char* cls;       // class of the box in the label file
  int occurrence;        // which box of that class (0 = first)
};
void PrintTo(const SunCase& k, std::ostream* os) { *os << "00000" << k.frame << " " << k.cls; }

class SunRgbd : public ::testing::TestWithParam<SunCase> {};

// A horizontal component lies on the box's top surface: its centre inside the box's
// footprint and its height within 3 cm of the reference height.
TEST_P(SunRgbd, TopSurfaceOfTheBox) {
  const SunCase k = GetParam();
  const std::string dir = "rgbd/sunrgbd_mmdet3d/";
  const std::string pcd = shared_file(dir + "derived/00000" + std::to_string(k.frame) + "_points.pcd");
  const std::string lab = shared_file(dir + "00000" + std::to_string(k.frame) + "_label.txt");
  if (!std::filesystem::exists(pcd) || !std::filesystem::exists(lab))
    GTEST_SKIP() << "SUN RGB-D sample not available (" << pcd << ")";
  domus::LevellingParams lp;
  lp.frame = domus::InputFrame::zup;  // gravity aligned: only the floor is estimated
  const Frame f = process(pcd, lp);
  EXPECT_EQ(f.levelling.method, "estimated_zup");
  // The camera stands at the origin, the floor about 1.2 m below it.
  EXPECT_NEAR(f.levelling.sensor_to_base(2, 3), 1.2, 0.15);
  SCOPED_TRACE(describe(f.x));
  expect_sane(f.x, f.base, {});
  for (const Component* h : of_type(f.x, ComponentType::horizontal)) EXPECT_GE(h->height, 0.12) << describe(*h);

  const std::vector<SunBox> boxes = read_sun_labels(lab);
  int seen = 0;
  const SunBox* raw = nullptr;
  for (const auto& b : boxes)
    if (b.cls == k.cls && seen++ == k.occurrence) raw = &b;
  ASSERT_NE(raw, nullptr) << "no box '" << k.cls << "' in " << lab;
  const SunBox box = to_base(*raw, f.levelling.sensor_to_base);
  std::size_t n_upper = 0;
  const double ref = bed_reference_height(f.base, box, &n_upper);
  ASSERT_GT(ref, 0) << "too few points in the box's upper part: " << n_upper;
  EXPECT_GT(ref, box.centre.z() - box.half_z);
  EXPECT_LT(ref, box.centre.z() + box.half_z);
  const Component* best = nullptr;
  for (const Component* h : of_type(f.x, ComponentType::horizontal))
    if (in_footprint(box, h->center.head<2>()) && (!best || std::abs(h->height - ref) < std::abs(best->height - ref)))
      best = h;
  ASSERT_NE(best, nullptr) << "no horizontal component inside the " << k.cls << " box (reference height " << ref
                           << " m)";
  EXPECT_NEAR(best->height, ref, 0.03) << describe(*best);
  EXPECT_GT(best->area, 0.05) << describe(*best);
}

INSTANTIATE_TEST_SUITE_P(Boxes, SunRgbd,
                         ::testing::Values(SunCase{1, "bed", 0}, SunCase{2, "bed", 0}, SunCase{1, "ottoman", 0}),
                         [](const ::testing::TestParamInfo<SunCase>& i) {
                           return "frame" + std::to_string(i.param.frame) + "_" + i.param.cls;
                         });

// 000001: the ottoman's top where it was found when the test was written (h0, 0.57 m at
// (0.81, 2.56)).
TEST(SunRgbdOttoman, WhereItWasFound) {
  const std::string pcd = shared_file("rgbd/sunrgbd_mmdet3d/derived/000001_points.pcd");
  if (!std::filesystem::exists(pcd)) GTEST_SKIP() << "SUN RGB-D sample not available (" << pcd << ")";
  domus::LevellingParams lp;
  lp.frame = domus::InputFrame::zup;
  const Frame f = process(pcd, lp);
  SCOPED_TRACE(describe(f.x));
  const Component* o = find(f.x, ComponentType::horizontal, {0.80, 2.55}, 0.15, 0.58);
  ASSERT_NE(o, nullptr);
  EXPECT_NEAR(o->height, 0.58, 0.03);
  EXPECT_GT(o->area, 0.3);
}

// Automatic frame: recognised as z-up. The automatic mode also refines the up direction:
// SUN RGB-D's "upright" frame comes from an estimated tilt and is off by 1.6 deg here, so the
// refined floor fits better than the declared-z-up one (whose height under the camera then
// differs by a few cm, the floor being metres ahead).
TEST(SunRgbdLevelling, AutomaticFrameIsZup) {
  const std::string pcd = shared_file("rgbd/sunrgbd_mmdet3d/derived/000001_points.pcd");
  if (!std::filesystem::exists(pcd)) GTEST_SKIP() << "SUN RGB-D sample not available (" << pcd << ")";
  const Cloud c = domus::load_cloud(pcd);
  domus::LevellingParams zup;
  zup.frame = domus::InputFrame::zup;
  const Levelling a = domus::estimate_levelling(c), b = domus::estimate_levelling(c, zup);
  EXPECT_EQ(a.method, "estimated_zup");
  EXPECT_EQ(b.method, "estimated_zup");
  const double tilt = std::acos(std::clamp(a.sensor_to_base(2, 2), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  EXPECT_LT(tilt, 5.0);
  EXPECT_NEAR(a.sensor_to_base(2, 3), b.sensor_to_base(2, 3), 0.10);
  EXPECT_LE(a.floor_rms_m, b.floor_rms_m + 0.001);
  EXPECT_LT(a.floor_rms_m, 0.015);
}

}  // namespace
