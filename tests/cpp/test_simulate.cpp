// The simulator: determinism, labels against an independent ray-box computation, the sensor
// model's statistics, the ground truth, the description format, and extraction on simulated
// scenes reaching the figures of docs/evaluation.md.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/sim_eval.hpp"
#include "domus/simulate.hpp"
#include "support/synthetic_io.hpp"

using namespace domus;
using namespace domus::sim;

namespace {

std::string fixture(const std::string& name) { return std::string(DOMUS_SOURCE_DIR) + "/data/sim/" + name; }

// ../shared beside the source tree, or $DOMUS_SHARED_DIR (a git worktree elsewhere).
std::string shared_dir() {
  const char* e = std::getenv("DOMUS_SHARED_DIR");
  return e && *e ? e : DOMUS_SHARED_DIR;
}

// The floors of docs/evaluation.md ("Extraction on simulated scenes", "What the tests
// guard"): the 40 scenes of `domus simulate --random 40 --seed 99` with the true transform gave
// recall 0.912 / 0.885 / 0.927 (horizontal / vertical / leg), precision 0.743 (horizontal) and
// 0.889 (leg), purity 0.983 (vertical); the floors are a little under. (Before the second
// search of the height histogram, residual_max_bands: horizontal recall 0.735, precision
// 0.901; the planes it adds beyond the far pieces' tops are mostly strips on walls. With 3
// bands instead of 4: recall 0.892, precision 0.770. Before the leg merges, leg_merge_gap_m:
// leg precision 0.526.)
constexpr double DOC_H_RECALL = 0.88, DOC_H_PRECISION = 0.72, DOC_V_RECALL = 0.85, DOC_V_PURITY = 0.95,
                 DOC_L_RECALL = 0.90, DOC_L_PRECISION = 0.85;

// A wall facing the camera at distance d (camera 3 m up at x = y = 0, looking along +x, level):
// it fills the image up to d = 6 m.
SceneDescription wall_scene(double d) {
  SceneDescription s;
  s.floor = false;
  s.walls.push_back({{d, 20.0}, {d, -20.0}, 10.0, 0.1});
  s.camera.height_m = 3.0;
  s.camera.pitch_deg = 0;
  return s;
}

// Only the named effect of the sensor model on.
SensorModel only(const std::string& what) {
  SensorModel m;
  m.axial_noise = what == "axial";
  m.lateral_noise = what == "lateral";
  m.quantisation = what == "quantisation";
  m.grazing_dropout = what == "grazing";
  m.edge_dropout = what == "edge";
  return m;
}

double sigma_model(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

}  // namespace

TEST(Simulate, SameSeedSameBytesOtherSeedOtherCloud) {
  domus::test::TempDir tmp;
  const SceneDescription s = random_scene(7);
  write_outputs(simulate(s), tmp.file("a"));
  write_outputs(simulate(random_scene(7)), tmp.file("b"));
  EXPECT_EQ(domus::test::read_bytes(tmp.file("a.pcd")), domus::test::read_bytes(tmp.file("b.pcd")));
  EXPECT_EQ(domus::test::read_bytes(tmp.file("a.json")), domus::test::read_bytes(tmp.file("b.json")));
  // same scene, other noise seed: the labels of most pixels agree but the depths do not
  SceneDescription s2 = s;
  s2.seed = s.seed + 1;
  const auto r1 = simulate(s), r2 = simulate(s2);
  std::size_t differ = 0, both = 0;
  for (std::size_t i = 0; i < r1.cloud.size(); ++i)
    if (Cloud::valid(r1.cloud.xyz[i]) && Cloud::valid(r2.cloud.xyz[i])) {
      ++both;
      differ += r1.cloud.xyz[i].z() != r2.cloud.xyz[i].z();
    }
  ASSERT_GT(both, 100000u);
  EXPECT_GT(double(differ) / double(both), 0.5);
  // another scene seed: another scene
  EXPECT_NE(to_json(random_scene(7)), to_json(random_scene(8)));
}

TEST(Simulate, BoxOnFloorLabelsMatchAnIndependentRayBoxTest) {
  const SceneDescription s = load_scene(fixture("box_on_floor.json"));
  const SimResult r = simulate(s);
  ASSERT_EQ(r.cloud.width, 640u);
  ASSERT_EQ(r.cloud.height, 480u);
  const Eigen::Matrix4d T = s.camera.sensor_to_base();
  const Eigen::Vector3d o = T.block<3, 1>(0, 3);
  const Eigen::Vector3d lo(1.75, -0.25, 0.0), hi(2.25, 0.25, 0.5);
  std::size_t box_px = 0, mismatched = 0, floor_px = 0;
  double max_depth_err = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d d = T.block<3, 3>(0, 0) * Eigen::Vector3d((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
      // slab test
      double t0 = 0, t1 = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
      }
      const bool hits_box = t0 <= t1;
      const double t_floor = d.z() < 0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
      const std::size_t i = std::size_t(v) * 640 + u;
      const std::uint32_t l = r.cloud.label[i];
      const bool in_range = (hits_box ? t0 : t_floor) <= 5.0 && (hits_box ? t0 : t_floor) >= 0.5;
      if (hits_box) ++box_px;
      if (!hits_box && in_range && std::isfinite(t_floor)) ++floor_px;
      const PartKind expect = !in_range ? PartKind::none : hits_box ? PartKind::clutter : PartKind::floor;
      if (label_kind(l) != expect) {
        ++mismatched;
        continue;
      }
      if (expect != PartKind::none)
        max_depth_err = std::max(max_depth_err, std::abs(double(r.cloud.xyz[i].z()) - (hits_box ? t0 : t_floor)));
    }
  EXPECT_GT(box_px, 5000u);
  EXPECT_GT(floor_px, 100000u);
  EXPECT_LT(mismatched, 40u) << "pixels whose label differs from the slab test (edge rays only)";
  EXPECT_LT(max_depth_err, 2e-4);
  // its truth: the top and the two faces towards the camera
  const PartTruth* box = r.truth.find(make_label(1, 0, PartKind::clutter));
  ASSERT_NE(box, nullptr);
  EXPECT_NEAR(box->visible_fraction, 1.0, 0.01);
  EXPECT_EQ(box->points, [&] {
    std::size_t n = 0;
    for (auto l : r.cloud.label) n += label_kind(l) == PartKind::clutter;
    return n;
  }());
}

TEST(Simulate, AxialNoiseFollowsTheKinectModel) {
  for (double d : {1.5, 3.0}) {
    SceneDescription s = wall_scene(d);
    s.sensor = only("axial");
    const SimResult r = simulate(s);
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i)
      if (Cloud::valid(r.cloud.xyz[i])) {
        const double e = r.cloud.xyz[i].z() - d;
        sum += e;
        sum2 += e * e;
        ++n;
      }
    ASSERT_EQ(n, 640u * 480u);
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5e-5) << d;
    EXPECT_NEAR(sd / sigma_model(d), 1.0, 0.01) << d;
  }
}

TEST(Simulate, DisparityQuantisationSteps) {
  const double d = 4.0;
  SceneDescription s = wall_scene(d);
  s.sensor = only("quantisation");
  const SimResult r = simulate(s);
  const double k = 525.0 * 0.075 * 8;  // fx * baseline * subpixel [m]
  const double disp = std::round(k / d);
  for (std::size_t i = 0; i < r.cloud.size(); i += 997) {
    ASSERT_TRUE(Cloud::valid(r.cloud.xyz[i]));
    EXPECT_NEAR(r.cloud.xyz[i].z(), k / disp, 1e-5);
  }
  // with axial noise on too the depths fall on the steps k / n, about z^2 / k = 5 cm apart
  s.sensor.axial_noise = true;
  const SimResult r2 = simulate(s);
  std::set<long> steps;
  for (const auto& p : r2.cloud.xyz)
    if (Cloud::valid(p)) {
      const double n = k / p.z();
      EXPECT_NEAR(n, std::round(n), 1e-3);
      steps.insert(std::lround(n));
    }
  EXPECT_GE(steps.size(), 2u);
  EXPECT_LE(steps.size(), 7u);  // +-3 sigma(4 m) = +-8 cm
}

TEST(Simulate, LateralNoiseMovesDepthEdges) {
  // A box edge in front of a wall: with lateral jitter some pixels near the edge take the
  // other surface's depth, without it none does.
  SceneDescription s = wall_scene(3.0);
  s.clutter.push_back({ClutterShape::box, {2.0, -1.0, 0.0}, {0.4, 2.0, 6.0}, 0.0});
  auto count_mixed_column = [&](bool jitter) {
    s.sensor = only(jitter ? "lateral" : "none");
    const SimResult r = simulate(s);
    std::size_t changes = 0;
    for (int v = 100; v < 380; ++v) {
      int transitions = 0;
      for (int u = 1; u < 640; ++u) {
        const auto a = label_kind(r.cloud.label[std::size_t(v) * 640 + u - 1]);
        const auto b = label_kind(r.cloud.label[std::size_t(v) * 640 + u]);
        transitions += a != b;
      }
      changes += std::size_t(std::max(0, transitions - 1));
    }
    return changes;
  };
  EXPECT_EQ(count_mixed_column(false), 0u);
  EXPECT_GT(count_mixed_column(true), 50u);
}

TEST(Simulate, GrazingAndEdgeDropouts) {
  // the floor seen from 1 m: beyond the distance where the incidence angle passes 85 deg
  // (1 m * tan 85 = 11.4 m, cut by the range) nothing; between 75 and 85 deg some
  SceneDescription s;
  s.camera.height_m = 1.0;
  s.camera.pitch_deg = 5;
  s.sensor = only("grazing");
  s.sensor.max_range_m = 8.0;
  const SimResult r = simulate(s);
  std::size_t near_total = 0, near_kept = 0, mid_total = 0, mid_kept = 0;
  const Eigen::Matrix4d T = s.camera.sensor_to_base();
  for (int v = 240; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d d = T.block<3, 3>(0, 0) * Eigen::Vector3d((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
      if (d.z() >= 0) continue;
      const double inc = std::acos(std::abs(d.normalized().z())) * 180 / M_PI;
      const double z = -1.0 / d.z();
      if (z > 8.0 || z < 0.5) continue;
      const bool kept = Cloud::valid(r.cloud.xyz[std::size_t(v) * 640 + u]);
      if (inc < 74) {
        ++near_total;
        near_kept += kept;
      } else if (inc > 76 && inc < 84) {
        ++mid_total;
        mid_kept += kept;
      } else if (inc > 85.5) {
        EXPECT_FALSE(kept);
      }
    }
  ASSERT_GT(near_total, 1000u);
  ASSERT_GT(mid_total, 1000u);
  EXPECT_EQ(near_kept, near_total);
  EXPECT_GT(mid_kept, mid_total / 10);
  EXPECT_LT(mid_kept, mid_total * 9 / 10);

  // edge dropout: the wall's pixels next to a box in front of it lose about 70 %
  SceneDescription e = wall_scene(3.0);
  e.clutter.push_back({ClutterShape::box, {2.0, -1.0, 0.0}, {0.4, 2.0, 6.0}, 0.0});
  e.sensor = only("edge");
  const SimResult re = simulate(e);
  e.sensor = only("none");
  const SimResult rn = simulate(e);
  std::size_t beside = 0, lost = 0;
  for (std::size_t i = 0; i < rn.cloud.size(); ++i) {
    const int u = int(i % 640), v = int(i / 640);
    if (u == 0 || u == 639 || v == 0 || v == 479) continue;
    if (label_kind(rn.cloud.label[i]) != PartKind::wall) continue;
    bool next_to_box = false;
    for (int du : {-1, 1}) next_to_box |= label_kind(rn.cloud.label[i + du]) == PartKind::clutter;
    for (int dv : {-640, 640}) next_to_box |= label_kind(rn.cloud.label[i + dv]) == PartKind::clutter;
    if (!next_to_box) {
      EXPECT_TRUE(Cloud::valid(re.cloud.xyz[i]));
      continue;
    }
    ++beside;
    lost += !Cloud::valid(re.cloud.xyz[i]);
  }
  ASSERT_GT(beside, 200u);
  EXPECT_NEAR(double(lost) / double(beside), 0.7, 0.08);
}

TEST(Simulate, RangeLimitsApplyAlsoWithoutTheSensorModel) {
  SceneDescription s = wall_scene(6.0);
  s.sensor.enabled = false;
  EXPECT_EQ(simulate(s).cloud.count_valid(), 0u);
  s.sensor.max_range_m = 7.0;
  EXPECT_EQ(simulate(s).cloud.count_valid(), 640u * 480u);
}

TEST(Simulate, GroundTruthOfATableAndAnOccludedChair) {
  SceneDescription s;
  s.sensor.enabled = false;
  s.camera.height_m = 1.4;
  s.camera.pitch_deg = 35;
  FurnitureSpec table;
  table.cls = FurnitureClass::dining_table;
  table.position_m = {2.0, 0.0};
  table.dims = {{"length", 1.2}, {"depth", 0.8}, {"height", 0.75}};
  FurnitureSpec chair;  // behind a chest of drawers
  chair.cls = FurnitureClass::chair;
  chair.position_m = {2.6, 1.5};
  FurnitureSpec chest;
  chest.cls = FurnitureClass::chest_of_drawers;
  chest.position_m = {1.9, 1.2};
  chest.dims = {{"height", 1.1}, {"width", 0.9}};
  s.furniture = {table, chair, chest};
  const SimResult r = simulate(s);
  const auto& gt = r.truth;
  ASSERT_EQ(gt.instances.size(), 4u);
  EXPECT_EQ(gt.instances[1].cls, "dining_table");
  const PartTruth& top = gt.instances[1].parts[0];
  EXPECT_EQ(top.name, "top");
  EXPECT_EQ(top.expected_type, "horizontal");
  EXPECT_DOUBLE_EQ(top.height_m, 0.75);
  EXPECT_NEAR(top.surface_area_m2, 1.2 * 0.8, 0.005);
  EXPECT_NEAR(top.visible_fraction, 1.0, 0.01);
  EXPECT_EQ(top.label, make_label(1, 0, PartKind::top));
  EXPECT_GT(top.points, 10000u);
  const PartTruth& seat = gt.instances[2].parts[0];
  EXPECT_EQ(seat.name, "seat");
  EXPECT_GT(seat.occluded_fraction, 0.2);
  EXPECT_LT(seat.visible_fraction, 0.8);
  EXPECT_NEAR(seat.visible_area_m2, seat.visible_fraction * seat.surface_area_m2, 1e-9);
  EXPECT_EQ(gt.instances[3].parts.size(), 5u);  // top, sides, back, front
  // the JSON round-trips
  const GroundTruth back = parse_truth(to_json(gt));
  ASSERT_EQ(back.instances.size(), gt.instances.size());
  EXPECT_TRUE(back.sensor_to_base.isApprox(gt.sensor_to_base, 1e-12));
  EXPECT_EQ(back.instances[2].parts[0].points, seat.points);
  EXPECT_EQ(to_json(back), to_json(gt));
}

// The observed share of a main plane (docs/evaluation.md, "Recognition"): a table top whose
// far part is seen at more than 85 deg incidence (where the sensor returns no depth) is in
// view and hidden by nothing (visible_fraction 1), but that part is not observed. Expected
// value: the share of the top nearer than 0.25 m * tan(85 deg) = 2.86 m to the camera (0.25 m
// above the top), integrated on a 1 mm grid, against the simulator's 1 cm samples.
TEST(Simulate, ObservedFractionOfATopSeenAtGrazingIncidence) {
  SceneDescription s;
  s.sensor.enabled = false;  // the measure uses the sensor's incidence limit all the same
  s.camera.height_m = 1.0;
  s.camera.pitch_deg = 5;
  FurnitureSpec table;
  table.cls = FurnitureClass::dining_table;
  table.position_m = {2.8, 0.0};
  table.dims = {{"length", 1.2}, {"depth", 0.8}, {"height", 0.75}};  // depth along x at yaw 0
  s.furniture = {table};
  const SimResult r = simulate(s);
  const PartTruth& top = r.truth.instances[1].parts[0];
  ASSERT_EQ(top.name, "top");
  EXPECT_NEAR(top.visible_fraction, 1.0, 0.01);
  EXPECT_NEAR(top.occluded_fraction, 0.0, 0.01);
  const Eigen::Vector3d o = s.camera.sensor_to_base().block<3, 1>(0, 3);
  const double limit_m = (o.z() - 0.75) * std::tan(85.0 * M_PI / 180.0);
  std::size_t in = 0, n = 0;
  for (double x = 2.4005; x < 3.2; x += 0.001)
    for (double y = -0.5995; y < 0.6; y += 0.001, ++n) in += std::hypot(x - o.x(), y - o.y()) < limit_m;
  const double expected = double(in) / double(n);
  EXPECT_GT(expected, 0.3);
  EXPECT_LT(expected, 0.7);
  EXPECT_NEAR(top.observed_fraction, expected, 0.02);
  // a top 5 cm under the camera, 2.4-3.2 m away: beyond 85 deg everywhere, nothing observed
  SceneDescription s2 = s;
  s2.camera.height_m = 0.80;
  s2.camera.pitch_deg = 0;
  const SimResult r2 = simulate(s2);
  const PartTruth& top2 = r2.truth.instances[1].parts[0];
  EXPECT_GT(top2.visible_fraction, 0.9);
  EXPECT_DOUBLE_EQ(top2.observed_fraction, 0.0);
  // a top above the camera is not observed at all (and visible_fraction says 0 too)
  SceneDescription s3 = s;
  s3.camera.height_m = 0.70;
  s3.camera.pitch_deg = 0;
  EXPECT_DOUBLE_EQ(simulate(s3).truth.instances[1].parts[0].observed_fraction, 0.0);
  // nearer, at 1.6-2.4 m (81-84 deg), the top is thinned by dropouts but observed all over
  SceneDescription s4 = s;
  s4.furniture[0].position_m = {2.0, 0.0};
  EXPECT_NEAR(simulate(s4).truth.instances[1].parts[0].observed_fraction, 1.0, 0.01);
  // the truth JSON carries it
  EXPECT_DOUBLE_EQ(parse_truth(to_json(r.truth)).instances[1].parts[0].observed_fraction, top.observed_fraction);
}

// What a scene file probably gets wrong is warned about: two pieces given overlapping places,
// the camera inside a piece (a mesh in the wrong units). Pieces that only come near each other
// (a chair turned 45 deg beside a table: their axis-aligned bounds overlap, their shapes do not)
// and the shipped living room are not.
TEST(Simulate, OverlapsAndACameraInsideAPieceAreWarned) {
  auto piece = [](FurnitureClass c, double x, double y, double yaw) {
    FurnitureSpec f;
    f.cls = c;
    f.position_m = {x, y};
    f.yaw_deg = yaw;
    return f;
  };
  SceneDescription s;
  s.furniture = {piece(FurnitureClass::chair, 2.5, 0.0, 0), piece(FurnitureClass::dining_table, 2.6, 0.1, 0)};
  auto w = simulate(s).warnings;
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("#1 chair and #2 dining_table overlap"), std::string::npos) << w[0];

  // a 1.2 x 0.8 m table and a 0.45 m chair turned 45 deg off its corner (3.6, 0.4), its seat's
  // edge 5 cm from the corner: the seat's axis-aligned bounds reach 12 cm past the corner
  const double off = (0.225 + 0.05) * std::sqrt(0.5);
  s.furniture = {piece(FurnitureClass::dining_table, 3.0, 0.0, 0),
                 piece(FurnitureClass::chair, 3.6 + off, 0.4 + off, 45)};
  s.furniture[0].dims = {{"length", 1.2}, {"depth", 0.8}};
  s.furniture[1].dims = {{"seat_width", 0.45}, {"seat_depth", 0.45}};
  EXPECT_TRUE(simulate(s).warnings.empty());

  s.furniture = {piece(FurnitureClass::bed, 0.0, 0.0, 0)};
  s.camera.height_m = 0.4;  // inside the mattress
  w = simulate(s).warnings;
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("the camera (0.00, 0.00, 0.40) is inside #1 bed"), std::string::npos) << w[0];

  EXPECT_TRUE(simulate(load_scene(fixture("living_room.json"))).warnings.empty());
}

TEST(Simulate, DescriptionFormat) {
  const SceneDescription s = load_scene(fixture("living_room.json"));
  EXPECT_EQ(s.furniture.size(), 4u);
  EXPECT_EQ(s.clutter.size(), 2u);
  EXPECT_EQ(to_json(parse_scene(to_json(s))), to_json(s));
  auto error_kind = [](const std::string& text) {
    try {
      parse_scene(text);
    } catch (const Error& e) {
      return e.kind();
    }
    return ErrorKind::internal;
  };
  EXPECT_EQ(error_kind("{"), ErrorKind::format);
  EXPECT_EQ(error_kind(R"({"furnitur": []})"), ErrorKind::format);
  EXPECT_EQ(error_kind(R"({"furniture": [{"class": "sofa"}]})"), ErrorKind::domain);
  EXPECT_EQ(error_kind(R"({"furniture": [{"class": "chair", "dims": {"seat_height": 0.9}}]})"), ErrorKind::domain);
  EXPECT_EQ(error_kind(R"({"furniture": [{"class": "chair", "dims": {"wings": 0.1}}]})"), ErrorKind::domain);
  EXPECT_EQ(error_kind(R"({"sensor": {"max_range_m": 0.1}})"), ErrorKind::domain);
  EXPECT_EQ(error_kind(R"({"camera": {"fx": -1}})"), ErrorKind::domain);
  try {
    load_scene("/nonexistent/scene.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::existence);
  }
}

// A corrupt ground-truth file is a format error naming the file and the fault, never scores:
// a non-rigid sensor_to_base, a number that is not finite, a fraction outside [0, 1], an
// instance or a part label given twice, a class the simulator does not write, a part label of
// another instance, a point count that is not a count.
TEST(Simulate, TruthFormatRefusesCorruptFiles) {
  GroundTruth g;
  g.name = "scene_x";
  g.width = 640;
  g.height = 480;
  g.camera_height_m = 1.0;
  InstanceTruth table;
  table.instance = 1;
  table.cls = "dining_table";
  PartTruth top;
  top.label = make_label(1, 0, PartKind::top);
  top.kind = PartKind::top;
  top.name = "top";
  top.expected_type = "horizontal";
  top.visible_fraction = 0.8;
  table.parts = {top};
  g.instances = {table};
  const nlohmann::json good = nlohmann::json::parse(to_json(g));
  ASSERT_EQ(parse_truth(good.dump(), "t.json").instances.size(), 1u);
  auto fault = [&](auto&& edit) {
    nlohmann::json j = good;
    edit(j);
    try {
      parse_truth(j.dump(), "t.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::format);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(fault([](nlohmann::json& j) { j["sensor_to_base"][10] = 3.0; }),
            "t.json: sensor_to_base: the transform's 3x3 part must be a rotation (orthonormal, determinant +1)");
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"][0]["yaw_deg"] = 1e300; }),
            "t.json: instance 1 yaw_deg is not a finite number within 1e6");
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"][0]["parts"][0]["visible_fraction"] = 1.5; }),
            "t.json: instance 1 part " + std::to_string(top.label) + " visible_fraction must lie in [0, 1]");
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"].push_back(j["instances"][0]); }),
            "t.json: instance 1 is given twice");
  EXPECT_EQ(fault([](nlohmann::json& j) {
              j["instances"].push_back(j["instances"][0]);
              j["instances"][1]["instance"] = 2;
            }),
            "t.json: part label " + std::to_string(top.label) + " is given twice");
  // values that dropped a piece or a part from every count, or wrapped around
  const std::string not_written = "', which the simulator does not write (furniture classes, mesh, room, cup, book, box)";
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"][0]["class"] = ""; }), "t.json: instance 1 has class '" + not_written);
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"][0]["class"] = "wardrobe"; }),
            "t.json: instance 1 has class 'wardrobe" + not_written);
  const std::uint32_t other = make_label(2, 0, PartKind::top);
  EXPECT_EQ(fault([&](nlohmann::json& j) { j["instances"][0]["parts"][0]["label"] = other; }),
            "t.json: instance 1 part label " + std::to_string(other) + " is of instance 2");
  EXPECT_EQ(fault([](nlohmann::json& j) { j["instances"][0]["parts"][0]["kind"] = "topp"; }),
            "t.json: instance 1 part " + std::to_string(top.label) + ": unknown part kind 'topp'");  // named no file
  for (const nlohmann::json& bad : {nlohmann::json(-5), nlohmann::json(2.7)})
    EXPECT_EQ(fault([&](nlohmann::json& j) { j["instances"][0]["parts"][0]["points"] = bad; }),
              "t.json: instance 1 part " + std::to_string(top.label) + " points is not a count (an integer >= 0)");
}

TEST(Simulate, RandomScenesStayInTheirRanges) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const SceneDescription s = random_scene(seed);
    ASSERT_GE(s.furniture.size(), 1u);
    ASSERT_LE(s.furniture.size(), 4u);
    EXPECT_GE(s.camera.height_m, 1.0);
    EXPECT_LE(s.camera.height_m, 1.6);
    EXPECT_GE(s.camera.pitch_deg, 15);
    EXPECT_LE(s.camera.pitch_deg, 45);
    for (const auto& f : s.furniture)
      for (const auto& r : dimension_ranges(f.cls)) {
        EXPECT_GE(f.dims.at(r.name), r.min_m);
        EXPECT_LE(f.dims.at(r.name), r.max_m);
      }
  }
}

TEST(Simulate, MeshFromTheApartment) {
  const std::string mesh = shared_dir() + "/data/real/meshes/iai_apartment/ply/armchair.ply";
  if (!std::ifstream(mesh)) GTEST_SKIP() << "no " << mesh;
  SceneDescription s;
  FurnitureSpec f;
  f.cls = FurnitureClass::mesh;
  f.mesh_path = mesh;
  f.position_m = {2.0, 0.0};
  s.furniture.push_back(f);
  s.sensor.enabled = false;
  const SimResult r = simulate(s);
  const PartTruth* p = r.truth.find(make_label(1, 0, PartKind::mesh));
  ASSERT_NE(p, nullptr);
  EXPECT_GT(p->points, 5000u);
  EXPECT_GT(p->visible_fraction, 0.3);
  // the armchair stands on the floor
  double zmin = 1e9;
  const Eigen::Matrix4d T = r.sensor_to_base;
  for (std::size_t i = 0; i < r.cloud.size(); ++i)
    if (label_kind(r.cloud.label[i]) == PartKind::mesh)
      zmin = std::min(zmin, (T * r.cloud.xyz[i].cast<double>().homogeneous()).z());
  EXPECT_NEAR(zmin, 0.0, 0.05);
  // the same sofa as PLY and as the original COLLADA file (Z_UP): it stands the same way up
  double sofa_z[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    SceneDescription s2;
    FurnitureSpec g = f;
    g.mesh_path = shared_dir() + "/data/real/meshes/iai_apartment/" +
                  (k ? "original/sofa.dae" : "ply/sofa.ply");
    g.position_m = {3.0, 0.0};
    s2.furniture.push_back(g);
    s2.sensor.enabled = false;
    const SimResult r2 = simulate(s2);
    const PartTruth* q = r2.truth.find(make_label(1, 0, PartKind::mesh));
    ASSERT_NE(q, nullptr);
    EXPECT_GT(q->points, 3000u);
    sofa_z[k] = q->center_m.z();
  }
  EXPECT_GT(sofa_z[0], 0.2);
  EXPECT_LT(sofa_z[0], 0.6) << "a sofa's bounding box is not 1.2 m tall";
  EXPECT_NEAR(sofa_z[1], sofa_z[0], 0.02);
  FurnitureSpec bad = f;
  bad.mesh_path = "/nonexistent.ply";
  s.furniture = {bad};
  EXPECT_THROW(simulate(s), Error);
  // a description built in C++ gets the checks of a scene file: a scaled pose, an empty range
  // and no baseline gave a cloud without a valid point
  SceneDescription t;
  t.camera.pose = Eigen::Matrix4d::Identity() * 4.0;
  EXPECT_THROW(simulate(t), Error);
  t = {};
  t.sensor.min_range_m = 10;
  t.sensor.max_range_m = 1;
  EXPECT_THROW(simulate(t), Error);
  t = {};
  t.sensor.baseline_m = 0;
  EXPECT_THROW(simulate(t), Error);
}

namespace {

// A box of (sx, sy, sz) file units from the origin, as a Wavefront OBJ or an ASCII STL, with
// outward (counter-clockwise) faces.
void write_box_mesh(const std::string& path, double sx, double sy, double sz, bool stl) {
  std::vector<Eigen::Vector3d> c;
  for (int i = 0; i < 8; ++i) c.emplace_back((i & 1) ? sx : 0, (i & 2) ? sy : 0, (i & 4) ? sz : 0);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::ofstream out(path);
  if (!stl) {
    for (const auto& v : c) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& f : q) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << " " << f[3] + 1 << "\n";
    return;
  }
  out << "solid box\n";
  for (const auto& f : q)
    for (const auto& t : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      const Eigen::Vector3d n = (c[t[1]] - c[t[0]]).cross(c[t[2]] - c[t[0]]).normalized();
      out << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\nouter loop\n";
      for (int k : t) out << "vertex " << c[k].x() << " " << c[k].y() << " " << c[k].z() << "\n";
      out << "endloop\nendfacet\n";
    }
  out << "endsolid box\n";
}

}  // namespace

// A mesh's pose and scale: a box of 40 x 60 x 20 cm in file units of cm, y up (so 60 cm
// tall once z is up), turned 90 deg about z and put at (2, 0.3): its points must fill
// exactly the box 0.2 (x) by 0.4 (y) by 0.6 (z) m there, in OBJ and in STL alike.
TEST(Simulate, MeshPoseAndScaleInObjAndStl) {
  domus::test::TempDir tmp;
  for (const bool stl : {false, true}) {
    const std::string path = tmp.file(stl ? "box.stl" : "box.obj");
    write_box_mesh(path, 40, 60, 20, stl);
    SceneDescription s;
    FurnitureSpec f;
    f.cls = FurnitureClass::mesh;
    f.mesh_path = path;
    f.mesh_scale = 0.01;
    f.mesh_z_up = false;
    f.yaw_deg = 90;
    f.position_m = {2.0, 0.3};
    s.furniture.push_back(f);
    s.camera.height_m = 1.4;
    s.camera.pitch_deg = 30;
    s.sensor.enabled = false;
    const SimResult r = simulate(s);
    Eigen::AlignedBox3d seen;
    std::size_t n = 0;
    for (std::size_t i = 0; i < r.cloud.size(); ++i)
      if (label_kind(r.cloud.label[i]) == PartKind::mesh) {
        seen.extend((r.sensor_to_base * r.cloud.xyz[i].cast<double>().homogeneous()).head<3>());
        ++n;
      }
    ASSERT_GT(n, 2000u) << path;
    EXPECT_NEAR(seen.min().x(), 2.0 - 0.1, 0.01) << path;  // the front face is seen
    EXPECT_LE(seen.max().x(), 2.0 + 0.1 + 1e-3) << path;
    EXPECT_NEAR(seen.min().y(), 0.3 - 0.2, 0.01) << path;
    EXPECT_NEAR(seen.max().y(), 0.3 + 0.2, 0.01) << path;
    EXPECT_NEAR(seen.max().z(), 0.6, 0.01) << path;  // the top is seen from 1.4 m
    EXPECT_GT(seen.min().z(), -1e-3) << path;
    const PartTruth* p = r.truth.find(make_label(1, 0, PartKind::mesh));
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->points, n);
    EXPECT_NEAR(p->center_m.z(), 0.3, 1e-6);
    EXPECT_GT(p->visible_fraction, 0.9) << "front and top face the camera, nothing hides them";
  }
  // not a mesh at all
  domus::test::write_bytes(tmp.file("junk.obj"), "this is not a mesh\n");
  SceneDescription s;
  FurnitureSpec f;
  f.cls = FurnitureClass::mesh;
  f.mesh_path = tmp.file("junk.obj");
  s.furniture.push_back(f);
  try {
    simulate(s);
    FAIL() << "a junk mesh was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::format);
    EXPECT_NE(std::string(e.what()).find("junk.obj"), std::string::npos);
  }
}

namespace {

// The box of write_box_mesh (1 m cube) as a PLY mesh (ascii, or binary little endian with
// its faces as uchar-length lists of ints) or a binary STL, as bytes.
std::string box_mesh_bytes(const std::string& format) {
  std::vector<Eigen::Vector3f> c;
  for (int i = 0; i < 8; ++i) c.emplace_back((i & 1) ? 1.f : 0.f, (i & 2) ? 1.f : 0.f, (i & 4) ? 1.f : 0.f);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::string b;
  auto raw = [&b](const auto& v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  if (format == "stl") {
    b.assign(80, ' ');
    raw(std::uint32_t{12});
    for (const auto& f : q)
      for (const auto& t : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
        const Eigen::Vector3f n = (c[t[1]] - c[t[0]]).cross(c[t[2]] - c[t[0]]).normalized();
        for (float x : {n.x(), n.y(), n.z()}) raw(x);
        for (int k : t)
          for (float x : {c[k].x(), c[k].y(), c[k].z()}) raw(x);
        raw(std::uint16_t{0});
      }
    return b;
  }
  if (format == "ascii_int") {  // integer coordinates (in cm), which assimp reads and PCL does not
    b = "ply\nformat ascii 1.0\nelement vertex 8\nproperty int x\nproperty int y\nproperty int z\n"
        "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : c) b += std::to_string(int(v.x())) + " " + std::to_string(int(v.y())) + " " + std::to_string(int(v.z())) + "\n";
    for (const auto& f : q) b += "4 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
    return b;
  }
  // binary_be: big endian, the faces' lengths as ushort
  const bool be = format == "binary_be";
  auto raw_be = [&b](auto v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    for (std::size_t i = sizeof v; i-- > 0;) b.push_back(static_cast<char>(p[i]));
  };
  b = "ply\nformat " + std::string(format == "ascii" ? "ascii" : be ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 6\nproperty list " + std::string(be ? "ushort" : "uchar") + " int vertex_indices\nend_header\n";
  for (const auto& v : c) {
    if (format == "ascii")
      b += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
    else
      for (float x : {v.x(), v.y(), v.z()}) be ? raw_be(x) : raw(x);
  }
  for (const auto& f : q) {
    if (format == "ascii") {
      b += "4 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
    } else if (be) {
      raw_be(std::uint16_t{4});
      for (int k = 0; k < 4; ++k) raw_be(std::int32_t{f[k]});
    } else {
      raw(std::uint8_t{4});
      for (int k = 0; k < 4; ++k) raw(std::int32_t{f[k]});
    }
  }
  return b;
}

// Simulates one mesh file (0.5 scale, 2 m in front of the camera, no sensor noise): its valid
// points, or throws what simulate() throws.
std::size_t mesh_points(const std::string& path) {
  SceneDescription s;
  FurnitureSpec f;
  f.cls = FurnitureClass::mesh;
  f.position_m = {2.0, 0.0};
  f.mesh_scale = 0.5;
  f.mesh_path = path;
  s.furniture.push_back(f);
  s.sensor.enabled = false;
  return simulate(s).cloud.count_valid();
}

// The message of the format error mesh_points(path) raises, or "accepted".
std::string mesh_format_error(const std::string& path) {
  try {
    (void)mesh_points(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::format) << e.what();
    return e.what();
  }
  return "accepted";
}

}  // namespace

// assimp reads a truncated mesh without complaint (the missing vertices at the origin, the
// missing faces degenerate: a mesh cut in half was learned as a half table). The formats that
// declare their sizes are checked first: a cut file is a format error naming where it ends;
// the whole file is read as before.
TEST(Simulate, TruncatedMeshesAreFormatErrors) {
  domus::test::TempDir tmp;
  for (const std::string format : {"ascii", "binary", "binary_be", "stl"}) {
    SCOPED_TRACE(format);
    const std::string bytes = box_mesh_bytes(format);
    const std::string ext = format == "stl" ? ".stl" : ".ply";
    domus::test::write_bytes(tmp.file("whole" + ext), bytes);
    EXPECT_GT(mesh_points(tmp.file("whole" + ext)), 1000u);
    domus::test::write_bytes(tmp.file("cut" + ext), bytes.substr(0, bytes.size() - 30));
    const std::string w = mesh_format_error(tmp.file("cut" + ext));
    EXPECT_NE(w.find("cut" + ext), std::string::npos) << w;
    EXPECT_NE(w.find(format == "ascii"    ? "ends at PLY face 3 of 6"
                     : format == "binary" ? "ends in face 4 of 6"
                     : format == "binary_be" ? "ends in face 4 of 6"  // 18 bytes a face: 30 cut into two
                                             : "ends at triangle 11 of 12"),
              std::string::npos)
        << w;
  }
  // What the check does not refuse: integer coordinates (a point cloud's reader would), a
  // binary STL whose header starts with "solid"
  domus::test::write_bytes(tmp.file("int.ply"), box_mesh_bytes("ascii_int"));
  EXPECT_GT(mesh_points(tmp.file("int.ply")), 1000u);
  std::string stl = box_mesh_bytes("stl");
  stl.replace(0, 5, "solid");
  domus::test::write_bytes(tmp.file("solid_header.stl"), stl);
  EXPECT_GT(mesh_points(tmp.file("solid_header.stl")), 1000u);
  // an ascii STL with blanks before "solid": assimp's own refusal (it reads no such file), not
  // "binary STL data ends at triangle 20 of 807416096"
  write_box_mesh(tmp.file("a.stl"), 1, 1, 1, true);
  domus::test::write_bytes(tmp.file("blanks.stl"), "  \n" + domus::test::read_bytes(tmp.file("a.stl")));
  const std::string blanks = mesh_format_error(tmp.file("blanks.stl"));
  EXPECT_NE(blanks, "accepted");
  EXPECT_EQ(blanks.find("binary STL"), std::string::npos) << blanks;
  // a face count no file could hold: an error at its first face, not an overflow
  std::string huge = box_mesh_bytes("binary");
  huge.replace(huge.find("element face 6"), 14, "element face 1844674407370955161");
  domus::test::write_bytes(tmp.file("huge.ply"), huge);
  const std::string h = mesh_format_error(tmp.file("huge.ply"));
  EXPECT_NE(h.find("ends in face 6 of 1844674407370955161"), std::string::npos) << h;
}

// The figures stated in docs/evaluation.md ("Extraction", the test's floor): on 40 random
// scenes with the true transform, per type.
TEST(SimulateEval, ExtractionReachesTheDocumentedFigures) {
  std::vector<SceneEvaluation> ev;
  for (std::uint64_t i = 0; i < 40; ++i) {
    SceneDescription s = random_scene(1000003ull * 99 + i);
    s.name = "t" + std::to_string(i);
    const SimResult r = simulate(s);
    PipelineOptions o;
    o.transform = r.sensor_to_base;
    ev.push_back(evaluate_scene(r.cloud, r.truth, o));
  }
  const EvalSummary sum = summarise(ev, "given");
  EXPECT_EQ(sum.failed, 0u);
  ASSERT_EQ(sum.types.size(), 3u);
  const auto& h = sum.types[0];
  const auto& v = sum.types[1];
  const auto& l = sum.types[2];
  EXPECT_GT(h.detectable, 50u);
  EXPECT_GE(h.recall, DOC_H_RECALL);
  EXPECT_GE(h.precision, DOC_H_PRECISION);
  EXPECT_GE(v.recall, DOC_V_RECALL);
  EXPECT_GE(v.purity, DOC_V_PURITY);
  EXPECT_GE(l.recall, DOC_L_RECALL);
  EXPECT_GE(l.precision, DOC_L_PRECISION);
  EXPECT_LT(h.height_err_m.median, 0.01);
}
