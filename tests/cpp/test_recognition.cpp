// Recognition (core paper §6) on ray-cast scenes, through the whole pipeline (render ->
// level -> extract -> recognise), with the repository's category models exported by
// library(domus_models) (swipl; the tests skip when swipl cannot be run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/levelling.hpp"
#include "domus/model.hpp"
#include "domus/recognition.hpp"
#include "support/synthetic_scene.hpp"

namespace {

using domus::ComponentType;
using domus::test::box_from_z;
using domus::test::Camera;
using domus::test::Scene;

constexpr double kPi = 3.14159265358979323846;

// The models of models/ as JSON, from Prolog ("" when swipl cannot be run).
std::string exported_models() {
  const std::string cmd = std::string("swipl -q -p library=") + DOMUS_SOURCE_DIR +
                          "/prolog -g \"use_module(library(domus_models)),domus_models_json(all,J),write(J)\" -t halt 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, n);
  return out;
}

const std::vector<domus::Model>& models() {
  static const std::vector<domus::Model> ms = [] {
    const std::string j = exported_models();
    return j.empty() ? std::vector<domus::Model>{} : domus::models_from_json(j);
  }();
  return ms;
}

// Whether the model called `name` is among detection d's candidates.
bool has_candidate(const domus::Detection& d, const std::string& name) {
  for (const domus::Candidate& c : d.candidates)
    if (models()[static_cast<std::size_t>(c.model)].name == name) return true;
  return false;
}

#define REQUIRE_MODELS()                                                     \
  do {                                                                       \
    ASSERT_FALSE(models().empty()) << "swipl could not export the models"; \
  } while (0)

domus::Extraction render_extract(const Scene& s, const Camera& cam) {
  const domus::Cloud base = domus::transform_cloud(s.render(cam), cam.sensor_to_world);
  return domus::extract(base);
}

// A chair facing the robot: seat 0.45 x 0.45 at 0.46 m on four legs, a backrest on its back
// edge (away from the robot) up to 0.90 m.
void add_chair(Scene& s, double cx, double cy, double yaw_deg) {
  const double a = yaw_deg * kPi / 180.0;
  s.add_table(cx, cy, 0.45, 0.45, 0.46, 0.04, 0.03, 0.0, yaw_deg);
  const double bx = 0.45 / 2 - 0.015;
  s.add_box(box_from_z(cx + bx * std::cos(a), cy + bx * std::sin(a), 0.03, 0.45, 0.46, 0.90, yaw_deg));
}

const domus::Detection* detection_at(const domus::Recognition& r, const domus::Extraction& x,
                                     const Eigen::Vector2d& xy, double max_m = 0.3) {
  for (const auto& d : r.detections)
    if ((x.components[static_cast<std::size_t>(d.main_component)].center.head<2>() - xy).norm() < max_m) return &d;
  return nullptr;
}
// The detection points into the recognition: a temporary one would be gone before its use.
const domus::Detection* detection_at(const domus::Recognition&& r, const domus::Extraction& x,
                                     const Eigen::Vector2d& xy, double max_m = 0.3) = delete;

std::string explain(const domus::Recognition& r, const domus::Extraction& x) {
  std::string s;
  for (const auto& d : r.detections) {
    s += x.components[static_cast<std::size_t>(d.main_component)].id + " -> " + d.label + " " +
         std::to_string(d.score) + " [";
    for (const auto& c : d.candidates) s += models()[static_cast<std::size_t>(c.model)].name + ":" + std::to_string(c.score) + " ";
    s += "]\n";
  }
  return s;
}

// Table 4's scene (Fig. 14a): a dining table and a chair. The table (1.4 x 0.8 m, 0.75 m) stands
// 2.6 m ahead; the chair stands to its right, nearer the robot, its back away from the robot.
TEST(Recognition, Table4DiningTableAndChair) {
  REQUIRE_MODELS();
  Scene s;
  s.add_table(2.8, 0.4, 0.8, 1.4, 0.75, 0.05, 0.03, 0.03);
  add_chair(s, 2.0, -0.8, 0.0);
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  domus::RecognitionParams p;
  p.max_occlusion = 1.0;    // the paper's procedure: no main-area gates (neither the
  p.max_area_excess = 1e9;  //   smallest nor the largest area of the model's main node)
  const domus::Recognition r = domus::recognise(x.components, models(), p);
  SCOPED_TRACE(explain(r, x));
  const domus::Detection* table = detection_at(r, x, {2.8, 0.4});
  const domus::Detection* chair = detection_at(r, x, {2.0, -0.8});
  ASSERT_NE(table, nullptr);
  ASSERT_NE(chair, nullptr);
  EXPECT_EQ(table->label, "dining_table");
  EXPECT_EQ(chair->label, "chair");
  auto has = [&](const domus::Detection* d, const std::string& name) {
    for (const auto& c : d->candidates)
      if (models()[static_cast<std::size_t>(c.model)].name == name) return true;
    return false;
  };
  // Node similarity: the table's plane is a candidate for the chest of drawers too; the chair's
  // for the centre table and the couch.
  EXPECT_TRUE(has(table, "chest_of_drawers"));
  EXPECT_TRUE(has(chair, "centre_table"));
  EXPECT_TRUE(has(chair, "couch"));
  // The graphs decide: the table's legs rule out the chest of drawers, the backrest the
  // centre table.
  for (const auto& h : table->hypotheses) {
    if (models()[static_cast<std::size_t>(h.model)].name == "chest_of_drawers") { EXPECT_FALSE(h.consistent); }
  }
  for (const auto& h : chair->hypotheses) {
    if (models()[static_cast<std::size_t>(h.model)].name == "centre_table") { EXPECT_FALSE(h.consistent); }
  }
  // The chair's backrest is matched, and the chair faces the robot (its front is -x: yaw pi).
  const domus::Hypothesis& hc = chair->hypotheses[static_cast<std::size_t>(chair->best_hypothesis)];
  bool backrest = false;
  for (const auto& m : hc.matches)
    if (models()[static_cast<std::size_t>(hc.model)].vertices[static_cast<std::size_t>(m.vertex)].role == "backrest" &&
        m.component >= 0 && x.components[static_cast<std::size_t>(m.component)].type == ComponentType::vertical)
      backrest = true;
  EXPECT_TRUE(backrest);
  EXPECT_LT(std::abs(std::abs(chair->yaw) - kPi), 0.2);
  // At least two table legs matched.
  const domus::Hypothesis& ht = table->hypotheses[static_cast<std::size_t>(table->best_hypothesis)];
  int legs = 0;
  for (const auto& m : ht.matches)
    if (m.component >= 0 && x.components[static_cast<std::size_t>(m.component)].type == ComponentType::leg) ++legs;
  EXPECT_GE(legs, 2);
  EXPECT_NEAR(table->position.z(), 0.75, 0.02);
}

// A chest of drawers seen from its front left: the front and the left side are matched and
// the view is front_left or front_right (mirror images score the same; the robot's side
// decides).
TEST(Recognition, ChestOfDrawersFrontView) {
  REQUIRE_MODELS();
  Scene s;
  s.add_box(box_from_z(2.5, 0.3, 0.45, 0.9, 0.0, 0.85, 20.0));
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  const domus::Recognition r = domus::recognise(x.components, models(), {});
  SCOPED_TRACE(explain(r, x));
  const domus::Detection* d = detection_at(r, x, {2.5, 0.3});
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->label, "chest_of_drawers");
  const domus::Hypothesis& h = d->hypotheses[static_cast<std::size_t>(d->best_hypothesis)];
  const std::string view = models()[static_cast<std::size_t>(h.model)].views[static_cast<std::size_t>(h.view)].name;
  EXPECT_TRUE(view == "front_left" || view == "front_right") << view;
  EXPECT_TRUE(h.yaw_from_vertices);
}

// Nothing above the candidate threshold: no detection at all (a shelf at 1.8 m).
TEST(Recognition, HighShelfIsNotFurniture) {
  REQUIRE_MODELS();
  Scene s;
  s.add_box(box_from_z(2.5, 0.0, 0.4, 1.0, 1.78, 1.80));
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 0.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  const domus::Recognition r = domus::recognise(x.components, models(), {});
  for (const auto& d : r.detections)
    EXPECT_LT(x.components[static_cast<std::size_t>(d.main_component)].height, 1.5);
}

// A chair whose backrest is one panel with its rear legs (seen from the side the extraction
// gives one vertical plane from the floor cut to the backrest's top, across the seat's level,
// as on simulated chairs 3-4 m away): that upright at the seat's back edge is its backrest,
// and it rules out the centre table. Without the upright rule (upright_max_rise_m = 0) it is
// neither, and the seat on its legs is a centre table (with the corner-leg rule off as well).
// The rendered chair's backrest plane is
// extended down to 0.10 m to stand for that extraction.
TEST(Recognition, BackrestOnItsRearLegsIsAnUpright) {
  REQUIRE_MODELS();
  Scene s;
  add_chair(s, 2.0, 0.0, 0.0);
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  domus::Extraction x = render_extract(s, cam);
  int backs = 0;
  for (auto& c : x.components)
    if (c.type == ComponentType::vertical && c.z_min > 0.4) {
      c.z_min = 0.10;
      c.height = 0.55;
      c.height_dev = 0.22;
      ++backs;
    }
  ASSERT_EQ(backs, 1);
  const domus::Recognition r = domus::recognise(x.components, models(), {});
  SCOPED_TRACE(explain(r, x));
  const domus::Detection* d = detection_at(r, x, {2.0, 0.0});
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->label, "chair");
  for (const auto& h : d->hypotheses)
    if (models()[static_cast<std::size_t>(h.model)].name == "centre_table") { EXPECT_FALSE(h.consistent); }
  domus::RecognitionParams off;
  off.upright_max_rise_m = 0;
  // the seat on its four corner legs is also seen whole, which rules out the centre table on
  // its own (LegsAtTheCornersShowThePlaneWhole): off too, to test the upright alone
  off.corner_leg_margin_m = 0;
  const domus::Recognition r0 = domus::recognise(x.components, models(), off);
  const domus::Detection* d0 = detection_at(r0, x, {2.0, 0.0});
  ASSERT_NE(d0, nullptr);
  EXPECT_EQ(d0->label, "centre_table");
  // seen from the side the same upright is a narrow piece (a "leg" from 0.10 to 0.90 m at the
  // seat's back edge): adjacent, a backrest seen edge-on, and again no centre table
  domus::Extraction side = x;
  for (auto& c : side.components)
    if (c.type == ComponentType::vertical && c.z_min < 0.2) {
      c.type = ComponentType::leg;
      const Eigen::Vector2d q = c.center.head<2>();
      c.footprint = {q + Eigen::Vector2d(-0.015, -0.02), q + Eigen::Vector2d(0.015, -0.02),
                     q + Eigen::Vector2d(0.015, 0.02), q + Eigen::Vector2d(-0.015, 0.02)};
      c.area = 0.03;
    }
  const domus::Recognition rs = domus::recognise(side.components, models(), {});
  SCOPED_TRACE(explain(rs, side));
  const domus::Detection* ds = detection_at(rs, side, {2.0, 0.0});
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->label, "chair");
  const domus::Recognition rs0 = domus::recognise(side.components, models(), off);  // outlives ds0
  const domus::Detection* ds0 = detection_at(rs0, side, {2.0, 0.0});
  ASSERT_NE(ds0, nullptr);
  EXPECT_EQ(ds0->label, "centre_table");
}

// The top of a thick board 0.22 x 1.8 m at 0.78 m (a couch's backrest, at a dining table's
// height) is a strip, no candidate main plane; with the strip rule off (and rule 33, the board
// being 8.2 times longer than wide) it is taken for a piece.
TEST(Recognition, NarrowStripIsNoMainPlane) {
  REQUIRE_MODELS();
  Scene s;
  s.add_box(box_from_z(2.5, 0.0, 0.22, 1.8, 0.0, 0.78));
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  const domus::Recognition r = domus::recognise(x.components, models(), {});
  SCOPED_TRACE(explain(r, x));
  EXPECT_EQ(detection_at(r, x, {2.5, 0.0}), nullptr);
  domus::RecognitionParams off;
  off.strip_max_width_m = 0;
  off.band_min_aspect = std::numeric_limits<double>::infinity();
  const domus::Recognition r0 = domus::recognise(x.components, models(), off);
  const domus::Detection* d0 = detection_at(r0, x, {2.5, 0.0});
  ASSERT_NE(d0, nullptr);
  EXPECT_NE(d0->label, "unknown");
}

// A chest of drawers at a dining table's height (0.76 m), seen square from the front: only
// its top and front are seen, and the front is a closed panel under the top along its whole
// width, which rules out the dining table (a table on legs). Without the rule
// (closed_panel_min_cover above 1, and rule 22 off) it is taken for a dining table. A desk with a drawer
// pedestal under one end (0.4 of its 1.4 m) stays a table.
TEST(Recognition, ClosedPanelRulesOutATableOnLegs) {
  REQUIRE_MODELS();
  Scene s;
  s.add_box(box_from_z(2.5, 0.0, 0.45, 0.9, 0.0, 0.76));
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  const domus::Recognition r = domus::recognise(x.components, models(), {});
  SCOPED_TRACE(explain(r, x));
  const domus::Detection* d = detection_at(r, x, {2.5, 0.0});
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->label, "chest_of_drawers");
  domus::RecognitionParams off;
  off.closed_panel_min_cover = 1.5;
  off.closed_panel_min_length_m = 10;
  off.unseen_face_min_angle_deg = 90;  // rule 22 (its sides, edge-on, leave the view) gives the chest too
  const domus::Recognition r0 = domus::recognise(x.components, models(), off);
  const domus::Detection* d0 = detection_at(r0, x, {2.5, 0.0});
  ASSERT_NE(d0, nullptr);
  EXPECT_EQ(d0->label, "dining_table");

  Scene desk;
  desk.add_table(2.6, 0.0, 0.7, 1.4, 0.75, 0.05, 0.03, 0.03);
  desk.add_box(box_from_z(2.6, -0.45, 0.6, 0.4, 0.0, 0.72));
  const domus::Extraction xd = render_extract(desk, cam);
  const domus::Recognition rd = domus::recognise(xd.components, models(), {});
  SCOPED_TRACE(explain(rd, xd));
  const domus::Detection* dd = detection_at(rd, xd, {2.6, 0.0}, 0.4);
  ASSERT_NE(dd, nullptr);
  EXPECT_EQ(dd->label, "dining_table");
}

// Occlusion only hides: a low platform 1.6 x 2.0 m at 0.45 m (a double mattress) is larger
// than any couch seat the model allows (1.0 + 0.6 m2, +20 %), so the couch is no candidate;
// with the rule off (max_area_excess very large, and the seat's max_width, rule 38, lifted:
// the platform is too wide as well) it is one.
TEST(Recognition, PlaneLargerThanTheModelAllowsIsNoCandidate) {
  REQUIRE_MODELS();
  Scene s;
  s.add_box(box_from_z(3.0, 0.0, 2.0, 1.6, 0.0, 0.45));
  const Camera cam = Camera::from_height_pitch_yaw(1.3, 25.0, 0.0);
  const domus::Extraction x = render_extract(s, cam);
  std::vector<domus::Model> ms = models();
  auto candidate = [&](const domus::RecognitionParams& p, const std::string& cls) {
    const domus::Recognition r = domus::recognise(x.components, ms, p);
    const domus::Detection* d = detection_at(r, x, {3.0, 0.0}, 0.5);
    if (!d) return false;
    for (const auto& c : d->candidates)
      if (models()[static_cast<std::size_t>(c.model)].name == cls) return true;
    return false;
  };
  EXPECT_FALSE(candidate({}, "couch"));
  EXPECT_TRUE(candidate({}, "bed"));
  for (domus::Model& m : ms) m.vertices[static_cast<std::size_t>(m.main)].max_width_m = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(candidate({}, "couch"));  // the area alone rules it out
  domus::RecognitionParams off;
  off.max_area_excess = 100;
  EXPECT_TRUE(candidate(off, "couch"));
}

// A horizontal component built by hand: a w x d rectangle (w along x) centred at (x, y), z h.
domus::Component plane(const std::string& id, double x, double y, double w, double d, double h) {
  domus::Component c;
  c.id = id;
  c.type = ComponentType::horizontal;
  c.points = 2000;
  c.height = h;
  c.height_dev = 0.005;
  c.area = w * d;
  c.center = {x, y, h};
  c.z_min = h - 0.01;
  c.z_max = h + 0.01;
  const bool along_x = w >= d;
  c.pca_values = {std::pow(std::max(w, d), 2) / 12, std::pow(std::min(w, d), 2) / 12, 1e-5};
  c.pca_vectors << (along_x ? 1 : 0), (along_x ? 0 : 1), 0, (along_x ? 0 : 1), (along_x ? 1 : 0), 0, 0, 0, 1;
  c.footprint = {{x - w / 2, y - d / 2}, {x + w / 2, y - d / 2}, {x + w / 2, y + d / 2}, {x - w / 2, y + d / 2}};
  return c;
}

domus::Component leg(const std::string& id, double x, double y, double top) {
  domus::Component c;
  c.id = id;
  c.type = ComponentType::leg;
  c.points = 300;
  c.z_min = 0.10;
  c.z_max = top;
  c.height = (c.z_min + c.z_max) / 2;
  c.height_dev = (c.z_max - c.z_min) / std::sqrt(12.0);
  c.area = 0.03 * (c.z_max - c.z_min);
  c.center = {x, y, c.height};
  c.pca_vectors << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  c.pca_values = {c.height_dev * c.height_dev, 1e-4, 1e-4};
  c.footprint = {{x - 0.015, y - 0.015}, {x + 0.015, y - 0.015}, {x + 0.015, y + 0.015}, {x - 0.015, y + 0.015}};
  return c;
}

// A table top at 0.76 m (1.4 m x 0.9 m) with a 0.45 m x 0.45 m plane 0.30 m lower on four
// legs: wholly under the top it is a shelf (shelf_margin_m), no candidate main plane; the same
// plane and legs moved out 0.40 m from under the top (a chair half pushed under a table) are
// recognised as a piece.
TEST(Recognition, ShelfUnderATopIsNoMainPlane) {
  REQUIRE_MODELS();
  auto scene = [](double y) {
    std::vector<domus::Component> cs = {plane("h0", 2.5, 0.0, 1.4, 0.9, 0.76), plane("h1", 2.5, y, 0.45, 0.45, 0.46)};
    int k = 0;
    for (double dx : {-0.2, 0.2})
      for (double dy : {-0.2, 0.2}) cs.push_back(leg("l" + std::to_string(k++), 2.5 + dx, y + dy, 0.44));
    return cs;
  };
  auto on = [](const domus::Recognition& r, int main) -> const domus::Detection* {
    for (const domus::Detection& d : r.detections)
      if (d.main_component == main) return &d;
    return nullptr;
  };
  const std::vector<domus::Component> under = scene(0.1);
  const domus::Recognition r = domus::recognise(under, models(), {});
  EXPECT_EQ(on(r, 1), nullptr);
  ASSERT_NE(on(r, 0), nullptr);  // the top itself is still a piece
  const std::vector<domus::Component> out = scene(0.6);
  const domus::Recognition r2 = domus::recognise(out, models(), {});
  const domus::Detection* d = on(r2, 1);
  ASSERT_NE(d, nullptr);
  EXPECT_NE(d->label, "unknown");
  // A shelf 0.075 m out beyond the top's edge (a shelf's front seen from above while the top's
  // extracted edge stops short: seed 6 scene_0169) is still one; the former margin, 0.05 m,
  // let it be a piece (there, a couch on a centre table's shelf).
  EXPECT_EQ(on(domus::recognise(scene(0.3), models(), {}), 1), nullptr);
  domus::RecognitionParams tight;
  tight.shelf_margin_m = 0.05;
  EXPECT_NE(on(domus::recognise(scene(0.3), models(), tight), 1), nullptr);
  // a margin of 0.5 m takes in the moved plane too
  domus::RecognitionParams wide;
  wide.shelf_margin_m = 0.5;
  EXPECT_EQ(on(domus::recognise(out, models(), wide), 1), nullptr);
}

// A vertical plane along y at x, from z0 to z1, `width` wide (its normal along x).
domus::Component wall_piece(const std::string& id, double x, double y, double width, double z0, double z1) {
  domus::Component c;
  c.id = id;
  c.type = ComponentType::vertical;
  c.points = 3000;
  c.z_min = z0;
  c.z_max = z1;
  c.height = (z0 + z1) / 2;
  c.height_dev = (z1 - z0) / std::sqrt(12.0);
  c.area = width * (z1 - z0);
  c.center = {x, y, c.height};
  c.pca_vectors << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  c.pca_values = {width * width / 12, c.height_dev * c.height_dev, 1e-5};
  c.footprint = {{x - 0.01, y - width / 2}, {x + 0.01, y - width / 2}, {x + 0.01, y + width / 2}, {x - 0.01, y + width / 2}};
  return c;
}

// A narrow bed seen from its foot end: a 2.0 m x 0.95 m mattress at 0.50 m (1.9 m2, within
// 1.2 x the couch's largest seat) and, at its far end, a headboard from the mattress up to
// 1.18 m. A couch's backrest (mean z 0.64 +- 0.08 m, deviation 0.11 +- 0.04 m) reaches at most
// 0.72 + sqrt(3) * 0.15 = 0.98 m: the headboard, 0.10 m (vertex_top_margin_m) higher still, is
// no couch backrest. A board of the same width up to 0.88 m (a couch's backrest) still is.
TEST(Recognition, PlaneRisingAboveAVertexTopIsNotThatVertex) {
  REQUIRE_MODELS();
  auto scene = [](double top) {
    return std::vector<domus::Component>{plane("h0", 3.0, 0.0, 2.0, 0.95, 0.50),
                                         wall_piece("v0", 4.01, 0.0, 0.95, 0.48, top)};
  };
  const auto couch = std::find_if(models().begin(), models().end(), [](const domus::Model& m) { return m.name == "couch"; });
  ASSERT_NE(couch, models().end());
  const int ci = static_cast<int>(couch - models().begin());
  int backrest = -1;
  for (std::size_t j = 0; j < couch->vertices.size(); ++j)
    if (couch->vertices[j].name == "backrest") backrest = static_cast<int>(j);
  ASSERT_GE(backrest, 0);
  // does any couch hypothesis match v0 (component 1) to the couch's backrest?
  auto backrest_taken = [&](const domus::Detection& d) {
    for (const domus::Hypothesis& h : d.hypotheses)
      if (h.model == ci)
        for (const domus::VertexMatch& m : h.matches)
          if (m.vertex == backrest && m.component == 1) return true;
    return false;
  };
  // (front_side_min_aspect 0: the couch's front on its seat's long side, which this narrow
  // mattress would also rule out, is tested by itself below)
  domus::RecognitionParams on;
  on.front_side_min_aspect = 0;
  const std::vector<domus::Component> bed = scene(1.18);
  const domus::Detection d = domus::recognise_main(bed, 0, models(), on);
  EXPECT_FALSE(backrest_taken(d));
  EXPECT_EQ(d.label, "bed");
  domus::RecognitionParams off = on;
  off.vertex_top_margin_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(backrest_taken(domus::recognise_main(bed, 0, models(), off)));
  const std::vector<domus::Component> low = scene(0.88);
  EXPECT_TRUE(backrest_taken(domus::recognise_main(low, 0, models(), on)));
}

// A chair's seat whose backrest gives no component: 0.45 m x 0.45 m (0.2025 m2) at 0.46 m.
// On four legs at its corners it is seen whole: no model whose smallest main area (less the
// extraction's area error) it does not reach is a candidate, so neither the centre table
// (0.36 m2 whole) nor the dining table (0.4 m2): it is a chair. With two legs along one edge
// the rest of a larger top may be hidden, and with corner_leg_margin_m 0 the rule is off:
// then the centre table is a candidate again (it needs half its smallest top, 0.18 m2).
TEST(Recognition, LegsAtTheCornersShowThePlaneWhole) {
  REQUIRE_MODELS();
  auto scene = [](int legs) {
    std::vector<domus::Component> cs = {plane("h0", 2.0, 0.3, 0.45, 0.45, 0.46)};
    const double c[4][2] = {{-0.2, -0.2}, {-0.2, 0.2}, {0.2, -0.2}, {0.2, 0.2}};
    for (int k = 0; k < legs; ++k) cs.push_back(leg("l" + std::to_string(k), 2.0 + c[k][0], 0.3 + c[k][1], 0.44));
    return cs;
  };
  const std::vector<domus::Component> four = scene(4);
  const domus::Detection d4 = domus::recognise_main(four, 0, models(), {});
  EXPECT_FALSE(has_candidate(d4, "centre_table"));
  EXPECT_FALSE(has_candidate(d4, "dining_table"));
  EXPECT_EQ(d4.label, "chair");
  // three corners fix the rectangle too
  const std::vector<domus::Component> three = scene(3);
  EXPECT_FALSE(has_candidate(domus::recognise_main(three, 0, models(), {}), "centre_table"));
  // two legs along one edge: the plane may be what is left in view of a larger top
  const std::vector<domus::Component> two = scene(2);
  const domus::Detection d2 = domus::recognise_main(two, 0, models(), {});
  EXPECT_TRUE(has_candidate(d2, "centre_table"));
  domus::RecognitionParams off;
  off.corner_leg_margin_m = 0;
  const domus::Detection d0 = domus::recognise_main(four, 0, models(), off);
  EXPECT_TRUE(has_candidate(d0, "centre_table"));
  EXPECT_EQ(d0.label, "centre_table");
  // legs 0.21 m in from the corners of a 0.5 m x 0.5 m plane (0.25 m2, under the middle of
  // what is seen of a larger top) are no corner legs
  std::vector<domus::Component> inner = {plane("h0", 2.0, 0.3, 0.5, 0.5, 0.46)};
  for (double dx : {-0.1, 0.1})
    for (double dy : {-0.1, 0.1}) inner.push_back(leg("l", 2.0 + dx, 0.3 + dy, 0.44));
  EXPECT_TRUE(has_candidate(domus::recognise_main(inner, 0, models(), {}), "centre_table"));
}

// Indices given by the caller must name a component, a model and a view: a domus::Error (a
// bad adjacent index read past the components, a bad main one threw std::out_of_range).
TEST(Recognition, BadIndicesAreErrors) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {plane("h0", 2.0, 0.0, 0.45, 0.45, 0.46)};
  EXPECT_THROW(domus::match_view(cs, 0, {12345}, models(), 0, 0, {}), domus::Error);
  EXPECT_THROW(domus::match_view(cs, 0, {}, models(), 99, 0, {}), domus::Error);
  EXPECT_THROW(domus::match_view(cs, 0, {}, models(), 0, 99, {}), domus::Error);
  EXPECT_THROW(domus::recognise_main(cs, 3, models(), {}), domus::Error);
  EXPECT_NO_THROW(domus::match_view(cs, 0, {}, models(), 0, 0, {}));
}

TEST(Recognition, ParamsValidated) {
  using P = domus::RecognitionParams;
  const std::vector<std::function<void(P&)>> bad = {
      [](P& p) { p.candidate_threshold = 1.5; },   [](P& p) { p.yaw_tolerance_deg = 0; },
      [](P& p) { p.strip_min_aspect = 0.5; },      [](P& p) { p.upright_max_rise_m = -1; },
      [](P& p) { p.shelf_margin_m = -0.01; },      [](P& p) { p.corner_leg_margin_m = -0.1; },
      [](P& p) { p.vertex_top_margin_m = -0.1; },  [](P& p) { p.front_side_min_aspect = -1; },
      [](P& p) { p.front_side_min_fill = 1.5; },    [](P& p) { p.unseen_face_min_angle_deg = 200; },
      [](P& p) { p.unseen_top_min_similarity = -1; }, [](P& p) { p.unseen_top_max_depression_deg = 95; },
      [](P& p) { p.sensor_height_m = std::numeric_limits<double>::infinity(); },
      [](P& p) { p.closed_panel_min_length_m = -0.5; }, [](P& p) { p.main_height_margin_m = -0.1; },
      [](P& p) { p.box_clutter_max_width_m = std::numeric_limits<double>::quiet_NaN(); }, [](P& p) { p.band_min_aspect = 0.5; },
      [](P& p) { p.clutter_min_rise_m = -0.01; }, [](P& p) { p.clutter_max_rise_m = std::numeric_limits<double>::infinity(); },
      [](P& p) { p.clutter_min_area_ratio = 0.5; }, [](P& p) { p.rising_side_min_length_m = -0.1; },
      [](P& p) { p.raised_top_min_width_m = -0.07; },
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    SCOPED_TRACE("bad parameter " + std::to_string(k));
    P p;
    bad[k](p);
    EXPECT_THROW(domus::recognise({}, {}, p), domus::Error);
  }
}

}  // namespace

// A vertical plane from (x0, y0) to (x1, y1) on the floor, from z0 to z1, its normal facing the
// base origin (as the extraction orients it).
domus::Component panel(const std::string& id, double x0, double y0, double x1, double y1, double z0, double z1) {
  domus::Component c;
  c.id = id;
  c.type = ComponentType::vertical;
  c.points = 3000;
  c.z_min = z0;
  c.z_max = z1;
  c.height = (z0 + z1) / 2;
  c.height_dev = (z1 - z0) / std::sqrt(12.0);
  const Eigen::Vector2d a(x0, y0), b(x1, y1), u = (b - a).normalized();
  const double len = (b - a).norm();
  c.area = len * (z1 - z0);
  c.center = {(x0 + x1) / 2, (y0 + y1) / 2, c.height};
  Eigen::Vector2d n(-u.y(), u.x());
  if (n.dot(-c.center.head<2>()) < 0) n = -n;
  c.normal_xy = n;
  c.pca_vectors << u.x(), u.y(), 0, 0, 0, 1, n.x(), n.y(), 0;
  c.pca_values = {len * len / 12, c.height_dev * c.height_dev, 1e-5};
  c.footprint = {{x0, y0}, {x1, y1}};
  return c;
}

int vertex_index(const domus::Model& m, const std::string& name) {
  for (std::size_t j = 0; j < m.vertices.size(); ++j)
    if (m.vertices[j].name == name) return static_cast<int>(j);
  return -1;
}

const domus::Model* model_named(const std::string& name) {
  for (const domus::Model& m : models())
    if (m.name == name) return &m;
  return nullptr;
}

// Does any hypothesis of model `name` in d match component `comp` to one of `vertices`?
bool matched_as(const domus::Detection& d, const std::string& name, int comp, const std::vector<std::string>& vertices) {
  const domus::Model* m = model_named(name);
  if (!m) return false;
  const int mi = static_cast<int>(m - models().data());
  for (const domus::Hypothesis& h : d.hypotheses)
    if (h.model == mi)
      for (const domus::VertexMatch& vm : h.matches)
        for (const std::string& v : vertices)
          if (vm.component == comp && vm.vertex == vertex_index(*m, v)) return true;
  return false;
}

// Is any hypothesis of model `name` in d consistent?
bool consistent_as(const domus::Detection& d, const std::string& name) {
  for (const domus::Hypothesis& h : d.hypotheses)
    if (models()[static_cast<std::size_t>(h.model)].name == name && h.consistent) return true;
  return false;
}

// Does the reason of some hypothesis of model `name` in d contain `text`?
bool reason_of_mentions(const domus::Detection& d, const std::string& name, const std::string& text) {
  for (const domus::Hypothesis& h : d.hypotheses)
    if (models()[static_cast<std::size_t>(h.model)].name == name && h.reason.find(text) != std::string::npos) return true;
  return false;
}

// Relation rising (the couch's arms): a 2.0 m x 0.95 m mattress at 0.50 m, seen from its
// front left, with a plane along its left edge from the floor cut up. A bed's side reaches the
// mattress's top (0.50 m) and is no couch arm; a plane up to 0.68 m (an arm: 0.55-0.70 m)
// is, and so is the arm's inner face alone, from the seat up (0.50-0.68 m).
TEST(Recognition, CouchArmMustRiseAboveTheSeat) {
  REQUIRE_MODELS();
  ASSERT_NE(model_named("couch"), nullptr);
  auto scene = [](double z0, double z1) {
    return std::vector<domus::Component>{plane("h0", 3.0, 1.0, 2.0, 0.95, 0.50), panel("v0", 2.0, 0.525, 4.0, 0.525, z0, z1)};
  };
  const std::vector<std::string> arms = {"left_arm", "right_arm"};
  domus::RecognitionParams p;  // the front-side check (tested below) off: arms on the long side
  p.front_side_min_aspect = 0;
  const domus::Detection bed = domus::recognise_main(scene(0.10, 0.50), 0, models(), p);
  EXPECT_FALSE(matched_as(bed, "couch", 1, arms));
  EXPECT_TRUE(matched_as(bed, "bed", 1, {"left_side", "right_side"}));
  EXPECT_EQ(bed.label, "bed");
  EXPECT_TRUE(matched_as(domus::recognise_main(scene(0.10, 0.68), 0, models(), p), "couch", 1, arms));
  EXPECT_TRUE(matched_as(domus::recognise_main(scene(0.50, 0.68), 0, models(), p), "couch", 1, arms));
}

// bulk_top: a 1.94 m x 0.91 m mattress at 0.58 m (seed 5 scene_0081), 0.6 m to the robot's left
// of its line of sight (so that the near side faces the robot), its headboard at the far end
// rising to 0.93 m, and its side along the near long edge extracted together with the
// headboard's post at the corner: z from 0.10 up to 0.93 m, but with mean z 0.35 m and
// deviation 0.166 m, the bulk of its points ends at 0.35 + sqrt(3) * 0.166 = 0.64 m, at the
// mattress. By its bulk it is the bed's side; by z_max it crosses the mattress's level, a
// couch's rear, and the bed loses it.
TEST(Recognition, ASidesBulkEndsAtTheMattressEvenWithAPostOnIt) {
  REQUIRE_MODELS();
  domus::Component side = panel("v1", 2.03, 0.145, 3.97, 0.145, 0.10, 0.93);
  side.height = 0.35;
  side.height_dev = 0.166;
  const std::vector<domus::Component> cs = {plane("h0", 3.0, 0.6, 1.94, 0.91, 0.58),
                                            panel("v0", 3.97, 0.145, 3.97, 1.055, 0.56, 0.93), side};
  const domus::Detection d = domus::recognise_main(cs, 0, models(), {});
  EXPECT_EQ(d.label, "bed");
  EXPECT_TRUE(matched_as(d, "bed", 2, {"left_side", "right_side"}));
  domus::RecognitionParams zmax;
  zmax.bulk_top = false;
  const domus::Detection z = domus::recognise_main(cs, 0, models(), zmax);
  EXPECT_FALSE(matched_as(z, "bed", 2, {"left_side", "right_side"}));
  EXPECT_NE(z.label, "bed");
}

// yaw_from_normal: a 2.2 m x 0.6 m couch seat facing the robot (its front towards -x), whose
// backrest is seen only from y = 0.2 m to 1.2 m: the direction from the seat's centre to the
// backrest's centre is 67 degrees off the couch's back, the backrest's normal is not. The same
// for a chair's backrest (faces any), seen in part.
TEST(Recognition, YawFromThePlaneNormal) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 0.6, 2.2, 0.43),
                                            panel("v0", 3.3, 0.2, 3.3, 1.2, 0.43, 0.85),
                                            panel("v1", 2.7, -1.1, 2.7, 1.1, 0.10, 0.40)};
  const domus::Detection d = domus::recognise_main(cs, 0, models(), {});
  ASSERT_EQ(d.label, "couch");
  EXPECT_TRUE(matched_as(d, "couch", 1, {"backrest"}));
  // yaw: the direction the couch's front faces, here -x (pi)
  EXPECT_LT(std::abs(std::remainder(d.yaw - kPi, 2 * kPi)), 3 * kPi / 180) << d.yaw;
  // From the centres, the backrest implies a yaw 67 degrees off the front's, so the couch
  // leaves it unmatched (its front fixes the yaw). Without rule 42 a bed then won, with the
  // backrest as its headboard and a yaw more than 30 degrees off; rule 42 rules that out (the
  // plane lies along the seat's long side).
  domus::RecognitionParams centres;
  centres.yaw_from_normal = false;
  const domus::Detection c = domus::recognise_main(cs, 0, models(), centres);
  EXPECT_EQ(c.label, "couch");
  EXPECT_FALSE(matched_as(c, "couch", 1, {"backrest"}));
  centres.rising_side_min_length_m = 0;
  const domus::Detection c0 = domus::recognise_main(cs, 0, models(), centres);
  EXPECT_EQ(c0.label, "bed");
  EXPECT_GT(std::abs(std::remainder(c0.yaw - kPi, 2 * kPi)), 30 * kPi / 180) << c0.yaw;
  // A chair's backrest faces any side (a panel seen from both): its normal lies along its
  // placement's axis. A 0.45 m seat facing -x, its backrest seen from y = 0.0 to 0.22 m only.
  const std::vector<domus::Component> chair = {plane("h0", 2.0, 0.0, 0.45, 0.45, 0.46),
                                               panel("v0", 2.22, 0.0, 2.22, 0.22, 0.48, 0.90)};
  const domus::Detection ch = domus::recognise_main(chair, 0, models(), {});
  ASSERT_EQ(ch.label, "chair");
  EXPECT_TRUE(matched_as(ch, "chair", 1, {"backrest"}));
  EXPECT_LT(std::abs(std::remainder(ch.yaw - kPi, 2 * kPi)), 3 * kPi / 180) << ch.yaw;
  const domus::Detection chc = domus::recognise_main(chair, 0, models(), centres);
  EXPECT_GT(std::abs(std::remainder(chc.yaw - kPi, 2 * kPi)), 15 * kPi / 180) << chc.yaw;
}

// A plane on the top edge of a couch's backrest (0.5 m x 1.4 m at 0.85 m) is part of the
// couch, not a piece of its own, even when what it matches shares no plane with the couch: here
// a "shelf" model (a top and a low panel in front, a model made for the test) takes the top and
// a panel of its own. 0.3 m higher, off the backrest's top edge, it is no part of the couch.
TEST(Recognition, PlaneOnTopOfAnotherPiecesPartIsPartOfIt) {
  REQUIRE_MODELS();
  ASSERT_NE(model_named("couch"), nullptr);
  std::vector<domus::Model> ms = {*model_named("couch")};
  const std::vector<domus::Model> shelf = domus::models_from_json(R"({"models": [{"name": "shelf", "main": "top",
    "edges": [["top", "panel"]],
    "vertices": [
      {"name": "top", "role": "top", "type": "horizontal", "at": "centre", "faces": "up", "relation": "touching",
       "height": [1.0, 0.2], "height_dev": [0.01, 0.01], "area": [0.7, 0.3]},
      {"name": "panel", "role": "front", "type": "vertical", "at": "front", "faces": "front", "relation": "below",
       "height": [0.40, 0.05], "height_dev": [0.173, 0.03], "area": [0.84, 0.2]}],
    "views": [{"name": "full", "vertices": ["top", "panel"], "weights": [0.5, 0.5]}]}]})");
  ms.push_back(shelf.at(0));
  auto scene = [](double top) {
    return std::vector<domus::Component>{plane("h0", 3.0, 0.0, 0.6, 2.0, 0.43), plane("h1", 3.45, 0.0, 0.5, 1.4, top),
                                         panel("v0", 3.3, -1.0, 3.3, 1.0, 0.43, 0.85),
                                         panel("v1", 2.7, -1.0, 2.7, 1.0, 0.10, 0.40),
                                         panel("v2", 3.25, -0.7, 3.25, 0.7, 0.10, 0.70)};
  };
  auto at = [](const domus::Recognition& r, int main) -> const domus::Detection* {
    for (const domus::Detection& d : r.detections)
      if (d.main_component == main) return &d;
    return nullptr;
  };
  auto matched = [](const domus::Detection& d, int comp) {
    for (const domus::VertexMatch& m : d.hypotheses.at(static_cast<std::size_t>(d.best_hypothesis)).matches)
      if (m.component == comp) return true;
    return false;
  };
  const domus::Recognition r = domus::recognise(scene(0.85), ms, {});
  const domus::Detection* couch = at(r, 0);
  const domus::Detection* top = at(r, 1);
  ASSERT_NE(couch, nullptr);
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(couch->label, "couch");
  EXPECT_TRUE(matched(*couch, 2));  // the backrest
  ASSERT_GE(top->best_hypothesis, 0);
  EXPECT_TRUE(matched(*top, 4));    // the shelf's own panel ...
  EXPECT_FALSE(matched(*top, 2));   // ... and not the backrest
  EXPECT_EQ(top->label, "unknown");
  EXPECT_EQ(top->part_of, static_cast<int>(couch - r.detections.data()));
  const domus::Recognition r2 = domus::recognise(scene(1.15), ms, {});
  ASSERT_NE(at(r2, 1), nullptr);
  EXPECT_EQ(at(r2, 1)->part_of, -1);
}

// front(long_side | short_side): a narrow bed's mattress (2.0 m x 0.95 m at 0.50 m) with a
// board across its far short end up to 0.88 m. By its features the board is a couch's
// backrest, but a couch's backrest runs along its seat's long side: with the check no couch
// hypothesis takes it, and the bed wins. Off (front_side_min_aspect 0), the couch takes it. A
// couch's seat (2.0 m x 0.6 m) with the same board along its long side keeps it; an L-shaped
// seat (filling less than half its rectangle) is not checked.
TEST(Recognition, FrontOnTheMainPlanesLongOrShortSide) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> bed = {plane("h0", 3.0, 0.0, 2.0, 0.95, 0.50),
                                             panel("v0", 4.01, -0.475, 4.01, 0.475, 0.50, 0.88)};
  const domus::Detection d = domus::recognise_main(bed, 0, models(), {});
  EXPECT_FALSE(matched_as(d, "couch", 1, {"backrest"}));
  EXPECT_EQ(d.label, "bed");
  domus::RecognitionParams off;
  off.front_side_min_aspect = 0;
  EXPECT_TRUE(matched_as(domus::recognise_main(bed, 0, models(), off), "couch", 1, {"backrest"}));
  const std::vector<domus::Component> couch = {plane("h0", 3.0, 0.0, 0.6, 2.0, 0.43),
                                               panel("v0", 3.31, -0.95, 3.31, 0.95, 0.43, 0.85)};
  const domus::Detection c = domus::recognise_main(couch, 0, models(), {});
  EXPECT_TRUE(matched_as(c, "couch", 1, {"backrest"}));
  EXPECT_EQ(c.label, "couch");
  // the narrow mattress as an L: a 0.95 m wide leg along x and one along y, filling 0.45 of
  // its 2.0 m x 1.5 m rectangle; not checked, the couch takes the board again
  std::vector<domus::Component> ell = bed;
  ell[0].footprint = {{2.0, -0.475}, {4.0, -0.475}, {4.0, 1.025}, {2.0, 1.025}};
  ell[0].area = 0.45 * 2.0 * 1.5;
  EXPECT_TRUE(matched_as(domus::recognise_main(ell, 0, models(), {}), "couch", 1, {"backrest"}));
}

// A chest's top (0.9 m x 0.5 m at 0.89 m) seen from its front edge holds most of its points
// there: their centroid lies 3 cm behind the front, whose plane reaches the top. It is a
// candidate all the same, because the middle of its footprint is 0.25 m behind the front. A
// step of a far wall (a 0.9 m x 0.1 m plane straddling a vertical plane that crosses its
// height) is no candidate.
TEST(Recognition, CentredOnAVerticalPlaneMeansItsFootprintsMiddle) {
  REQUIRE_MODELS();
  domus::Component top = plane("h0", 3.0, 0.0, 0.5, 0.9, 0.89);
  top.center.x() = 2.78;  // the points' centroid, 3 cm behind the front at x = 2.75
  const std::vector<domus::Component> chest = {top, panel("v0", 2.75, -0.45, 2.75, 0.45, 0.10, 0.90)};
  const domus::Recognition r = domus::recognise(chest, models(), {});
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].label, "chest_of_drawers");
  const std::vector<domus::Component> step = {plane("h0", 3.0, 0.0, 0.1, 0.9, 0.89),
                                              panel("v0", 3.0, -0.45, 3.0, 0.45, 0.10, 1.50)};
  EXPECT_TRUE(domus::recognise(step, models(), {}).detections.empty());
}

// Rule 27: a far wall cut by the image's top gives a band of "thin" cells at the cut (its top
// rows, spread in depth by the noise), a horizontal plane (0.5 m x 2.0 m at 0.72 m) along the
// wall; the band's points leave the wall's plane ending just below it (0.69 m). Within
// level_tolerance_m below its level the plane still counts as crossing it: no candidate. A
// plane ending 0.17 m lower leaves the horizontal one a candidate.
TEST(Recognition, ABandAtAWallsCutTopIsNoMainPlane) {
  REQUIRE_MODELS();
  auto scene = [](double wall_top) {
    return std::vector<domus::Component>{plane("h0", 5.0, 0.0, 0.5, 2.0, 0.72),
                                         panel("v0", 5.0, -1.5, 5.0, 1.5, 0.10, wall_top)};
  };
  EXPECT_TRUE(domus::recognise(scene(0.69), models(), {}).detections.empty());
  EXPECT_FALSE(domus::recognise(scene(0.55), models(), {}).detections.empty());
}

// Rule 32: a couch's seat (2.0 x 0.9 m at 0.45 m) whose front, from the floor cut to 0.46 m,
// carries a few stray points from under the backrest, so that its footprint is a triangle
// 0.5 m deep over the seat's middle (seed 3 scene_0092). That hull is no straight plane: the
// seat stays a main plane and the couch is found. A straight plane through the middle (a
// wall's depth step) still leaves no main plane.
TEST(Recognition, AFatHullIsNoPlaneTheSeatLiesOn) {
  REQUIRE_MODELS();
  std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 0.9, 2.0, 0.45),
                                      panel("v0", 2.55, -1.0, 2.55, 1.0, 0.10, 0.46),
                                      panel("v1", 3.45, -1.0, 3.45, 1.0, 0.45, 0.85)};
  cs[1].footprint = {{2.55, -1.0}, {2.55, 1.0}, {3.05, 0.1}};
  const domus::Recognition r = domus::recognise(cs, models(), {});
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].label, "couch");
  cs[1].footprint = {{2.55, -1.0}, {2.55, 1.0}, {3.0, 0.05}, {3.0, -0.05}};  // 0.45 m: still fat
  EXPECT_EQ(domus::recognise(cs, models(), {}).detections.size(), 1u);
  std::vector<domus::Component> step = cs;
  step[1] = panel("v0", 3.0, -1.5, 3.0, 1.5, 0.10, 0.46);
  EXPECT_TRUE(domus::recognise(step, models(), {}).detections.empty());
}

// Rule 33 (band_min_aspect): a band 5.6 m long and 0.47 m deep at 0.52 m (the noisy foot of a
// far wall cut by the image's top, seed 4 scene_0137) with a plane under one end is no main
// plane, though it is too wide for a strip; a couch's seat 2.2 m long and 0.5 m deep is one.
TEST(Recognition, ABandAlongAWallIsNoMainPlane) {
  REQUIRE_MODELS();
  auto scene = [](double length) {
    return std::vector<domus::Component>{plane("h0", 5.2, 0.0, 0.47, length, 0.52),
                                         panel("v0", 4.96, -length / 2, 5.3, -length / 2, 0.10, 0.50)};
  };
  EXPECT_TRUE(domus::recognise(scene(5.6), models(), {}).detections.empty());
  domus::RecognitionParams off;
  off.band_min_aspect = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(domus::recognise(scene(5.6), models(), off).detections.empty());
  const std::vector<domus::Component> seat = {plane("h0", 3.0, 0.0, 0.5, 2.2, 0.45)};
  EXPECT_FALSE(domus::recognise(seat, models(), {}).detections.empty());
}

// A book standing in the middle of a chest's top (a 0.2 m wide plane from the top's level,
// 0.89 m, up to 1.06 m; seed 4 scene_0023) lies on the top's centre, but it does not run from
// below the top: the top is still a candidate, and the chest is found. A wall's depth step
// straddling a plane from the floor stays no candidate (above).
TEST(Recognition, APlaneStandingOnATopsMiddleLeavesItACandidate) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> chest = {plane("h0", 3.0, 0.0, 0.5, 0.9, 0.89),
                                               panel("v0", 2.75, -0.45, 2.75, 0.45, 0.10, 0.90),
                                               panel("v1", 3.0, -0.1, 3.0, 0.1, 0.89, 1.06)};
  const domus::Recognition r = domus::recognise(chest, models(), {});
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].label, "chest_of_drawers");
  // the same plane from 0.70 m up crosses the top's level from below: the top is no candidate
  std::vector<domus::Component> crossed = chest;
  crossed[2] = panel("v1", 3.0, -0.1, 3.0, 0.1, 0.70, 1.06);
  EXPECT_TRUE(domus::recognise(crossed, models(), {}).detections.empty());
}

// A centre table (1.0 m x 0.5 m top at 0.38 m on four legs) with a cup standing on its top
// right over one leg: the extraction joins leg and cup into one "leg" from 0.10 m to 0.50 m,
// across the top's level. Rising less than reach_m above the top, it is no backrest's post
// (an upright): the table stays a centre table. A post rising 0.32 m above a seat is one,
// and rules the legged tables out.
TEST(Recognition, ACupOverALegIsNoUpright) {
  REQUIRE_MODELS();
  std::vector<domus::Component> cs = {plane("h0", 2.5, 0.0, 1.0, 0.5, 0.38), leg("l0", 2.07, -0.2, 0.35),
                                      leg("l1", 2.93, -0.2, 0.35), leg("l2", 2.07, 0.2, 0.35),
                                      leg("l3", 2.93, 0.2, 0.50)};
  const domus::Detection d = domus::recognise_main(cs, 0, models(), {});
  EXPECT_EQ(d.label, "centre_table");
  EXPECT_GT(d.score, 0.9);
  cs[4] = leg("l3", 2.93, 0.2, 0.70);
  const domus::Detection post = domus::recognise_main(cs, 0, models(), {});
  for (const domus::Hypothesis& h : post.hypotheses) {
    const std::string& m = models()[static_cast<std::size_t>(h.model)].name;
    if (m == "centre_table" || m == "dining_table") { EXPECT_FALSE(h.consistent) << m; }
  }
}

// unseen_face_min_angle_deg: a chest of drawers (0.9 m x 0.5 m top at 0.78 m) seen straight
// from its front, 3 m away, the front's right third hidden (no closed panel over 80 % of the
// top's length; the 0.6 m that are seen would be one by closed_panel_min_length_m, turned off
// here so that only this rule tells the chest from a table): its sides face +-y, at 90 degrees from the direction to the
// robot, so they cannot be seen and leave the front-left view; top and front alone score 1 and
// the chest wins. Counted as unmatched (the angle at 90: off), the side costs the chest 0.22
// and the top alone is a dining table (0.83 of its weight) that beats it.
TEST(Recognition, ABoxsSidesSeenEdgeOnLeaveTheView) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 0.5, 0.9, 0.78),
                                            panel("v0", 2.75, -0.45, 2.75, 0.15, 0.10, 0.79)};
  domus::RecognitionParams on;
  on.closed_panel_min_length_m = 10;
  const domus::Detection d = domus::recognise_main(cs, 0, models(), on);
  ASSERT_EQ(d.label, "chest_of_drawers");
  EXPECT_GT(d.score, 0.99);
  const domus::Hypothesis& h = d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)];
  double sum = 0;
  for (const domus::VertexMatch& m : h.matches) {
    sum += m.weight;
    if (m.component < 0) {
      EXPECT_EQ(m.weight, 0.0) << "an unseen side keeps no weight";
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  domus::RecognitionParams off = on;
  off.unseen_face_min_angle_deg = 90;
  const domus::Detection o = domus::recognise_main(cs, 0, models(), off);
  EXPECT_EQ(o.label, "dining_table");
  // the rule is for boxes only: the same chest model with a vertex that rises above its top
  // (a mirror; a bed's headboard, a couch's arms) is no box, its unseen side counts 0 again
  domus::Model mirror = *model_named("chest_of_drawers");
  domus::ModelVertex up = mirror.vertices.at(1);
  up.name = "mirror";
  up.relation = domus::Relation::rising;
  mirror.vertices.push_back(up);
  const std::vector<domus::Model> ms = {mirror, *model_named("dining_table")};
  EXPECT_EQ(domus::recognise_main(cs, 0, ms, on).label, "dining_table");
  // with closed_panel_min_length_m at its default the seen 0.6 m of front are a closed panel:
  // no vertex of the table can be it, so the mirrored chest is the answer
  EXPECT_EQ(domus::recognise_main(cs, 0, ms, {}).label, "chest_of_drawers");
}

// main_height_margin_m: occlusion does not move a plane's height. A 1.4 x 2.0 m plane 0.20 m
// high (a strip at a wall's foot, a low platform) is 0.35 m from the bed's 0.55 m mattress,
// 0.25 m beyond its epsilon (0.10): Eq. 8 still gives it 0.63 as a mattress, above the
// candidate threshold, but it is no candidate; at 0.30 m (0.15 beyond) it is one, and with the
// margin off (infinity) so is the 0.20 m plane.
TEST(Recognition, APlaneFarFromTheModelsHeightIsNoCandidate) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> low = {plane("h0", 3.0, 0.0, 1.4, 2.0, 0.20)};
  const domus::ModelVertex& mattress = model_named("bed")->main_vertex();
  EXPECT_GT(domus::component_similarity(mattress, low[0], {}).similarity, 0.6);
  EXPECT_FALSE(has_candidate(domus::recognise_main(low, 0, models(), {}), "bed"));
  domus::RecognitionParams off;
  off.main_height_margin_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(has_candidate(domus::recognise_main(low, 0, models(), off), "bed"));
  const std::vector<domus::Component> platform = {plane("h0", 3.0, 0.0, 1.4, 2.0, 0.30)};
  EXPECT_TRUE(has_candidate(domus::recognise_main(platform, 0, models(), {}), "bed"));
}

// Rule 38 (models/couch.pl: the seat's max_width(1.0)): a 1.05 x 1.5 m plane at 0.45 m, a
// bed's mattress partly hidden at its foot, is no couch seat, however well its height and area
// (1.58 m2, inside the seat's 1.0 +- 0.6) fit; a 0.8 m deep one is. Without the bound the wide
// one is a couch candidate too. An L-shaped seat (a corner sofa, filling less than
// front_side_min_fill of its 1.6 x 1.6 m rectangle) is not held to it.
TEST(Recognition, APlaneWiderThanTheModelsMaxWidthIsNoCandidate) {
  REQUIRE_MODELS();
  const domus::Model* couch = model_named("couch");
  ASSERT_NE(couch, nullptr);
  EXPECT_DOUBLE_EQ(couch->main_vertex().max_width_m, 1.0);
  const std::vector<domus::Component> wide = {plane("h0", 3.0, 0.0, 1.05, 1.5, 0.45)};
  const std::vector<domus::Component> deep = {plane("h0", 3.0, 0.0, 0.8, 1.5, 0.45)};
  EXPECT_FALSE(has_candidate(domus::recognise_main(wide, 0, models(), {}), "couch"));
  EXPECT_TRUE(has_candidate(domus::recognise_main(deep, 0, models(), {}), "couch"));
  std::vector<domus::Model> unbounded = {*couch};
  unbounded[0].vertices[static_cast<std::size_t>(unbounded[0].main)].max_width_m =
      std::numeric_limits<double>::infinity();
  EXPECT_EQ(domus::recognise_main(wide, 0, unbounded, {}).candidates.size(), 1u);
  domus::Component ell = plane("h0", 3.0, 0.0, 1.6, 1.6, 0.45);
  ell.area = 1.2;  // two 0.6 m deep arms of 1.6 m, meeting at the corner
  EXPECT_TRUE(has_candidate(domus::recognise_main({ell}, 0, models(), {}), "couch"));
}

// closed_panel_min_length_m: a 0.9 x 1.6 m plane at a dining table's height (0.74 m) with a
// panel from the floor cut up to 0.72 m along 0.8 m of its long edge (a bed's side, the rest
// hidden: half the side, under closed_panel_min_cover) is no table on legs: every view of the
// dining table is inconsistent. Along 0.4 m it is no closed panel (a desk's pedestal), nor
// along 0.8 m inside the plane's footprint, 0.25 m from its edge (a pedestal's inner side).
TEST(Recognition, APartlyHiddenPanelAtThePlanesEdgeIsClosed) {
  REQUIRE_MODELS();
  auto table_consistent = [](const std::vector<domus::Component>& cs) {
    return consistent_as(domus::recognise_main(cs, 0, models(), {}), "dining_table");
  };
  const domus::Component top = plane("h0", 3.0, 0.0, 0.9, 1.6, 0.74);
  EXPECT_TRUE(table_consistent({top}));
  EXPECT_FALSE(table_consistent({top, panel("v0", 2.55, -0.8, 2.55, 0.0, 0.10, 0.72)}));
  EXPECT_TRUE(table_consistent({top, panel("v0", 2.55, -0.8, 2.55, -0.4, 0.10, 0.72)}));
  EXPECT_TRUE(table_consistent({top, panel("v0", 2.8, -0.8, 2.8, 0.0, 0.10, 0.72)}));
}

// A bed seen from behind (models/bed.pl: the headboard faces(any)): a 0.9 x 2.0 m mattress at
// 0.50 m, its head towards the robot, and the headboard's back between them, from the floor cut
// up to 1.1 m. The back views hold the headboard, so it is matched and scores (0.78); with the
// headboard facing the front only, the back views left it out and the best was the mattress
// and its unseen sides (0.70), the largest part of what the robot sees unexplained.
TEST(Recognition, AHeadboardSeenFromBehindIsTheBeds) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 2.0, 0.9, 0.50),
                                            panel("v0", 1.98, -0.45, 1.98, 0.45, 0.10, 1.10)};
  const domus::Detection d = domus::recognise_main(cs, 0, models(), {});
  ASSERT_EQ(d.label, "bed");
  EXPECT_GT(d.score, 0.75);
  const domus::Hypothesis& h = d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)];
  const domus::Model& bed = *model_named("bed");
  bool headboard = false;
  for (const domus::VertexMatch& m : h.matches)
    if (bed.vertices[static_cast<std::size_t>(m.vertex)].name == "headboard") headboard = m.component == 1;
  EXPECT_TRUE(headboard);
  EXPECT_EQ(bed.views[static_cast<std::size_t>(h.view)].name.rfind("back", 0), 0u) << "a back view";
}

// box_clutter_max_width_m (rule 31): a chest of drawers (0.45 x 0.9 m top at 0.77 m) seen from
// its front, a box 0.2 m tall standing on the top at the front edge. The extraction joins the
// box's face to the front panel below it: one plane 0.2 m wide from the floor cut up to
// 0.97 m, across the top's level. On a box of panels that is clutter, so the chest is the
// answer; with the rule off the plane is an upright that no vertex of the chest can be, and
// so it is when the plane rises 0.3 m (more than reach_m), or is 0.4 m wide.
TEST(Recognition, ClutterOnABoxsTopEdgeIsNoPartOfIt) {
  REQUIRE_MODELS();
  auto chest = [](double top, double y1) {
    const std::vector<domus::Component> cs = {plane("h0", 2.5, 0.0, 0.45, 0.9, 0.77),
                                              panel("v0", 2.275, -0.45, 2.275, 0.05, 0.10, 0.76),
                                              panel("v1", 2.275, 0.05, 2.275, y1, 0.10, top)};
    return cs;
  };
  EXPECT_EQ(domus::recognise_main(chest(0.97, 0.25), 0, models(), {}).label, "chest_of_drawers");
  domus::RecognitionParams off;
  off.box_clutter_max_width_m = 0;
  EXPECT_NE(domus::recognise_main(chest(0.97, 0.25), 0, models(), off).label, "chest_of_drawers");
  EXPECT_NE(domus::recognise_main(chest(1.07, 0.25), 0, models(), {}).label, "chest_of_drawers");
  EXPECT_NE(domus::recognise_main(chest(0.97, 0.45), 0, models(), {}).label, "chest_of_drawers");
}

// Rule 44 (rule 31 on a table): a dining table top (1.2 x 0.9 m at 0.75 m) on two legs at its
// near corners, and beyond its far edge (the top seen only up to the box standing on it) the
// face of a box 0.2 m wide, from the top's level up 0.15 m. A table has no vertex rising above
// its top, so that face would rule it out ("no match"); narrow, rising at most reach_m and with
// a free top edge, it is clutter on the top. Not when its top is cut by the image (how far it
// rises is unknown: a chair's backrest seen up to the image's top), nor 0.4 m wide.
TEST(Recognition, ClutterOnATablesTopEdgeIsNoPartOfIt) {
  REQUIRE_MODELS();
  auto label = [](double y1, bool cut) {
    std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 0.9, 1.2, 0.75), leg("l0", 2.58, -0.55, 0.74),
                                        leg("l1", 2.58, 0.55, 0.74), panel("v0", 3.47, -0.1, 3.47, y1, 0.76, 0.90)};
    cs[3].top_cut = cut;
    return domus::recognise_main(cs, 0, models(), {}).label;
  };
  EXPECT_EQ(label(0.1, false), "dining_table");
  EXPECT_NE(label(0.1, true), "dining_table");
  EXPECT_NE(label(0.3, false), "dining_table");
}

// Rule 35: a 1.0 x 2.0 m plane at 0.50 m with, across its near short end, a plane from the
// floor cut up to 0.65 m (a couch's arm, 0.15 m above its seat). The bed's headboard can top
// out no lower than even_top(0.45, 0.20) = 0.80 m, so that plane is no headboard (0.65 <
// 0.80 - vertex_top_margin_m); up to 1.0 m it is one, and so it is up to 0.65 m when the
// image cuts its top.
TEST(Recognition, APlaneTooLowForAHeadboardIsNone) {
  REQUIRE_MODELS();
  auto headboard_matched = [](double top, bool cut) {
    std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 2.0, 1.0, 0.50),
                                        panel("v0", 1.98, -0.5, 1.98, 0.5, 0.10, top)};
    cs[1].top_cut = cut;
    const domus::Detection d = domus::recognise_main(cs, 0, models(), {});
    const domus::Model& bed = *model_named("bed");
    const int hb = vertex_index(bed, "headboard");
    for (const domus::Hypothesis& h : d.hypotheses) {
      if (models()[static_cast<std::size_t>(h.model)].name != "bed") continue;
      for (const domus::VertexMatch& m : h.matches)
        if (m.vertex == hb && m.component == 1) return true;
    }
    return false;
  };
  EXPECT_FALSE(headboard_matched(0.65, false));
  EXPECT_TRUE(headboard_matched(1.00, false));
  EXPECT_TRUE(headboard_matched(0.65, true));
}

// Rule 42: a couch seen from its front-right (seed 6 scene_0030): its seat (2.0 x 0.9 m at 0.46 m)
// with the backrest's face along the far long side (2.0 m, 0.46-0.86 m) and the front panel
// along the near one (0.10-0.44 m). A bed's mattress could be the seat, its side the front;
// its headboard stands at a short side (the bed's front is its foot end), so a plane along a
// long side that rises above the mattress is no part of a bed: every bed view is
// inconsistent, and the couch is the answer. With the rule off the bed stays consistent; a
// 0.4 m piece of that plane (a strip: shorter than rising_side_min_length_m) says nothing.
TEST(Recognition, APlaneRisingAlongALongSideIsNoBedsHeadboard) {
  REQUIRE_MODELS();
  auto scene = [](double back_len) {
    const std::vector<domus::Component> cs = {plane("h0", 3.0, 0.0, 0.9, 2.0, 0.46),
                                              panel("v0", 3.45, -back_len / 2, 3.45, back_len / 2, 0.46, 0.86),
                                              panel("v1", 2.55, -1.0, 2.55, 1.0, 0.10, 0.44)};
    return cs;
  };
  auto bed_consistent = [](const domus::Detection& d) { return consistent_as(d, "bed"); };
  const domus::Detection on = domus::recognise_main(scene(2.0), 0, models(), {});
  EXPECT_EQ(on.label, "couch");
  EXPECT_FALSE(bed_consistent(on));
  EXPECT_TRUE(reason_of_mentions(on, "bed", "component v0")) << "the reason names the plane";
  domus::RecognitionParams off;
  off.rising_side_min_length_m = 0;
  EXPECT_TRUE(bed_consistent(domus::recognise_main(scene(2.0), 0, models(), off)));
  EXPECT_TRUE(bed_consistent(domus::recognise_main(scene(0.4), 0, models(), {})));
}

// Rule 43: a couch seen from close and high, its backrest above the image (seed 9 scene_0085):
// its seat, cut by the image at 0.56 m deep (1.3 x 0.56 m at 0.44 m), the front panel below it
// (0.10-0.44 m) and, beside the seat's end, the arm: its top (0.60 x 0.22 m at 0.58 m) on its
// front face from the floor cut up. Seat and front read as a mattress and a bed's side; but no
// part of a bed tops out 0.14 m above its mattress (the headboard no lower than 0.80 m), so
// every bed view is inconsistent and the couch is the answer. With the rule off the bed wins.
// A footboard's top (4 cm wide) or a box on the seat's edge (its face not from the floor) says
// nothing.
TEST(Recognition, ARaisedTopBesideTheSeatIsNoBedsPart) {
  REQUIRE_MODELS();
  auto scene = [](double top_width, double face_from) {
    const std::vector<domus::Component> cs = {plane("h0", 1.35, 0.2, 0.56, 1.3, 0.44),
                                              panel("v0", 1.07, -0.45, 1.07, 0.85, 0.10, 0.44),
                                              plane("h1", 1.25, -0.45 - top_width / 2 - 0.02, 0.6, top_width, 0.58),
                                              panel("v1", 0.95, -0.47 - top_width, 0.95, -0.47, face_from, 0.58)};
    return cs;
  };
  auto bed_consistent = [](const domus::Detection& d) { return consistent_as(d, "bed"); };
  const domus::Detection on = domus::recognise_main(scene(0.22, 0.10), 0, models(), {});
  EXPECT_EQ(on.label, "couch");
  EXPECT_FALSE(bed_consistent(on));
  EXPECT_TRUE(reason_of_mentions(on, "bed", "component h1")) << "the reason names the raised top";
  domus::RecognitionParams off;
  off.raised_top_min_width_m = 0;
  const domus::Detection without = domus::recognise_main(scene(0.22, 0.10), 0, models(), off);
  EXPECT_EQ(without.label, "bed");
  EXPECT_TRUE(bed_consistent(domus::recognise_main(scene(0.04, 0.10), 0, models(), {})));
  EXPECT_TRUE(bed_consistent(domus::recognise_main(scene(0.22, 0.44), 0, models(), {})));
}

// Rule 37: two chests of drawers side by side, 0.96 m and 1.05 m high, their fronts in one
// plane (seed 7 scene_0074). The extraction gives the lower chest's front and the first part
// of its neighbour's as one component, up to the taller top (its foot hidden: from 0.25 m),
// and the rest of the taller front as another. The lower chest, with the larger top, takes the first as its front; the
// taller one's top lies at that plane's top edge, but a front is a part below its chest, so
// the edge is not the first chest's: both are found.
TEST(Recognition, TwoChestsSideBySideShareAFrontAndStayTwo) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {plane("h0", 2.4, -0.4, 0.45, 0.7, 0.96),
                                            plane("h1", 2.4, 0.3, 0.45, 0.6, 1.05),
                                            panel("v0", 2.175, -0.75, 2.175, 0.2, 0.25, 1.05),
                                            panel("v1", 2.175, 0.2, 2.175, 0.6, 0.10, 1.05)};
  const domus::Recognition r = domus::recognise(cs, models(), {});
  int chests = 0;
  for (const domus::Detection& d : r.detections) chests += d.label == "chest_of_drawers";
  EXPECT_EQ(chests, 2);
}

// own_rising_planes: a couch (2.0 m seat at 0.43 m facing -x, 0.6 m to the robot's left of its
// line of sight, so that its front-left view is the one seen; backrest, front, both arms' inner
// faces rising to 0.65 m; the backrest and the front between them stop 0.2 m short of each)
// and, on its right arm (the far one, +y), the arm's top (0.6 m x 0.25 m at 0.65 m) with the
// arm's outer face below it, which alone look like a small chest's top and front. The couch's
// view holds its left arm; the right arm's face, unmatched, is still the couch's, so the arm
// top that matched it is part of the couch, not a chest.
TEST(Recognition, APiecesUnmatchedRisingPlaneIsStillItsOwn) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {
      plane("h0", 3.0, 0.6, 0.6, 2.0, 0.43),         panel("v0", 3.3, -0.2, 3.3, 1.4, 0.43, 0.85),
      panel("v1", 2.7, -0.2, 2.7, 1.4, 0.10, 0.40),  panel("v2", 2.7, 1.6, 3.3, 1.6, 0.43, 0.65),
      panel("v3", 2.7, -0.4, 3.3, -0.4, 0.43, 0.65), plane("h1", 3.0, 1.725, 0.6, 0.25, 0.65),
      panel("v4", 2.7, 1.85, 3.3, 1.85, 0.10, 0.65)};
  struct Answer { std::string label; int part_of = -1, index = -1; };
  auto labels = [&](const domus::RecognitionParams& p) {
    std::map<std::string, Answer> out;  // main id -> label, part_of, detection index
    const domus::Recognition r = domus::recognise(cs, models(), p);
    for (std::size_t i = 0; i < r.detections.size(); ++i) {
      const domus::Detection& d = r.detections[i];
      out[cs[static_cast<std::size_t>(d.main_component)].id] = {d.label, d.part_of, static_cast<int>(i)};
    }
    return out;
  };
  auto on = labels({});
  EXPECT_EQ(on["h0"].label, "couch");
  EXPECT_EQ(on["h1"].label, "unknown");
  EXPECT_EQ(on["h1"].part_of, on["h0"].index);  // part of the couch
  domus::RecognitionParams off;
  off.own_rising_planes = false;
  auto o = labels(off);
  EXPECT_EQ(o["h0"].label, "couch");
  EXPECT_EQ(o["h1"].label, "chest_of_drawers");
}

// vertex_top_margin_m for a vertex across the main plane: a couch's rear, from the floor to
// the backrest's top (mean z 0.48 +- 0.08 m, deviation 0.22 +- 0.05 m: a top of at most
// 0.56 + sqrt(3) * 0.27 = 1.03 m). Seen from behind, a 2.0 m x 0.6 m seat with a plane along
// its near long side up to 0.90 m has that plane as its rear; up to 1.25 m (a headboard seen
// from behind) it has not.
TEST(Recognition, PlaneRisingAboveARearsTopIsNotTheRear) {
  REQUIRE_MODELS();
  auto scene = [](double top) {
    return std::vector<domus::Component>{plane("h0", 3.0, 0.0, 0.6, 2.0, 0.45), panel("v0", 2.69, -1.0, 2.69, 1.0, 0.10, top)};
  };
  EXPECT_TRUE(matched_as(domus::recognise_main(scene(0.90), 0, models(), {}), "couch", 1, {"rear"}));
  EXPECT_FALSE(matched_as(domus::recognise_main(scene(1.25), 0, models(), {}), "couch", 1, {"rear"}));
  domus::RecognitionParams off;
  off.vertex_top_margin_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(matched_as(domus::recognise_main(scene(1.25), 0, models(), off), "couch", 1, {"rear"}));
}

// ------------------------------------------------------------------ rule 26: unseen tops

// A chest of drawers 3.4 m away whose top (0.95 m) the sensor, 1.3 m high, sees at 84 deg from
// its normal: no horizontal plane, only its front (0.8 m wide, from the floor cut up to the
// top). The front stands for the chest: its top inferred behind it is matched to nothing and
// counts 0, so the score is the front's weight in the view times its similarity.
TEST(Recognition, AChestWhoseTopIsSeenEdgeOnStandsOnItsFront) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {panel("v0", 3.4, -0.4, 3.4, 0.4, 0.10, 0.95)};
  domus::RecognitionParams p;
  p.sensor_height_m = 1.3;
  const domus::Recognition r = domus::recognise(cs, models(), p);
  ASSERT_EQ(r.detections.size(), 1u);
  const domus::Detection& d = r.detections[0];
  EXPECT_EQ(d.label, "chest_of_drawers");
  EXPECT_FALSE(d.main_seen);
  EXPECT_EQ(d.main_component, 0);
  const domus::Hypothesis& h = d.hypotheses.at(static_cast<std::size_t>(d.best_hypothesis));
  double front_weight = 0, front_similarity = 0;
  for (const domus::VertexMatch& m : h.matches) {
    const std::string& v = model_named("chest_of_drawers")->vertices[static_cast<std::size_t>(m.vertex)].name;
    if (v == "top") { EXPECT_EQ(m.component, -1) << "the inferred top is matched to nothing"; }
    if (m.component == 0) {
      EXPECT_EQ(v, "front");
      front_weight = m.weight;
      front_similarity = m.similarity;
    }
  }
  EXPECT_GT(front_similarity, 0.9);
  EXPECT_NEAR(d.score, front_weight * front_similarity, 1e-9);
  EXPECT_LT(d.score, 0.8);  // the top's weight is lost
  // the piece's middle lies behind its front (away from the robot), at its top's height
  EXPECT_GT(d.position.x(), 3.5);
  EXPECT_NEAR(d.position.y(), 0.0, 0.01);
  EXPECT_NEAR(d.position.z(), 0.95, 1e-9);
}

// What keeps rule 26 from taking a plane for a box's front: the sensor's height unknown, the
// rule off, the top seen from above (the sensor 2.5 m high: a top would show), the plane's
// top cut by the image's border, a horizontal plane at its top, a surface behind it (behind a
// couch's arm seen from outside, its seat), a top higher than a chest's, a plane whose bulk
// ends well below its z_max. A front split in two is one chest.
// A chest's front (0.8 m, 3.4 m ahead, to the robot's left) and its near side (0.4 m long,
// 0.22 m beyond the front's end: the front's corner part was lost), both without a seen top
// (seed 12 scene_0180). The front anchors a box first; the top the side would stand on
// overlaps that box's inferred top, so the side gives no second chest. Moved 0.6 m further
// off, it is a box of its own.
TEST(Recognition, TwoUnseenTopsDoNotOverlap) {
  REQUIRE_MODELS();
  domus::RecognitionParams p;
  p.sensor_height_m = 1.3;
  auto chests = [&](double side_y) {
    const std::vector<domus::Component> cs = {panel("v0", 3.4, 0.6, 3.4, 1.4, 0.10, 0.95),
                                              panel("v1", 3.45, side_y, 3.85, side_y, 0.10, 0.95)};
    int n = 0;
    for (const domus::Detection& d : domus::recognise(cs, models(), p).detections)
      n += !d.main_seen && d.label == "chest_of_drawers";
    return n;
  };
  EXPECT_EQ(chests(0.38), 1);
  EXPECT_EQ(chests(-0.22), 2);
}

TEST(Recognition, UnseenTopRuleNeedsAnEdgeOnViewOfAFreeStandingBoxFront) {
  REQUIRE_MODELS();
  const domus::Component front = panel("v0", 3.4, -0.4, 3.4, 0.4, 0.10, 0.95);
  auto chest = [&](const std::vector<domus::Component>& cs, const domus::RecognitionParams& p) {
    const domus::Recognition r = domus::recognise(cs, models(), p);
    for (const domus::Detection& d : r.detections)
      if (!d.main_seen && d.label == "chest_of_drawers") return true;
    return false;
  };
  domus::RecognitionParams p;
  p.sensor_height_m = 1.3;
  ASSERT_TRUE(chest({front}, p));
  EXPECT_FALSE(chest({front}, {})) << "sensor height unknown";
  domus::RecognitionParams off = p;
  off.unseen_top_min_similarity = 1.5;
  EXPECT_FALSE(chest({front}, off)) << "rule off";
  domus::RecognitionParams high = p;
  high.sensor_height_m = 2.5;
  EXPECT_FALSE(chest({front}, high)) << "seen from above";
  domus::Component cut = front;
  cut.top_cut = true;
  EXPECT_FALSE(chest({cut}, p)) << "top cut by the image";
  domus::Component hidden_top = front;
  hidden_top.top_hidden = true;
  EXPECT_FALSE(chest({hidden_top}, p)) << "top hidden by a nearer surface";
  EXPECT_FALSE(chest({front, plane("h0", 3.41, 0.0, 0.02, 0.6, 0.95)}, p)) << "a plane at its top";
  // a low platform behind it (2.5 m x 2.0 m at 0.15 m: larger than any model's main plane,
  // a candidate for none, so the front stays free for rule 26)
  const domus::Component low = plane("h0", 4.6, 0.0, 2.5, 2.0, 0.15);
  ASSERT_TRUE(domus::recognise({low}, models(), p).detections.empty());
  EXPECT_FALSE(chest({front, low}, p)) << "a surface behind it";
  EXPECT_TRUE(chest({front, plane("h0", 5.9, 0.0, 2.5, 2.0, 0.15)}, p)) << "a surface farther behind";
  // the height window alone (the similarity tests and min_score off): the chest's top 0.85 m
  // +- (0.15 + reach_m 0.25) reaches 1.25 m
  domus::RecognitionParams any = p;
  any.unseen_top_min_similarity = 0;
  any.candidate_threshold = 0;
  any.min_score = 0;
  EXPECT_TRUE(chest({panel("v0", 3.4, -0.4, 3.4, 0.4, 0.10, 1.20)}, any)) << "1.20 m is within";
  EXPECT_FALSE(chest({panel("v0", 3.4, -0.4, 3.4, 0.4, 0.10, 1.30)}, any)) << "too high for a chest";
  // rule 34: a sliver 0.2 m wide from 0.6 m up (0.07 m2, less than half the smallest side's
  // 0.15 m2) does not stand for a box, however well it matches; with max_occlusion 1 it may
  const domus::Component sliver = panel("v0", 3.4, -0.1, 3.4, 0.1, 0.60, 0.95);
  EXPECT_FALSE(chest({sliver}, any)) << "too small to stand for a box";
  domus::RecognitionParams hidden = any;
  hidden.max_occlusion = 1;
  EXPECT_TRUE(chest({sliver}, hidden)) << "the area gate off";
  domus::Component ragged = front;
  ragged.z_max = 1.15;  // a few points up to 1.15 m, the bulk to 0.95 m
  EXPECT_FALSE(chest({ragged}, p)) << "its top is no straight edge";
  // a front split in two by an occluder (in line, 0.1 m apart) is one chest, not two
  const domus::Recognition split = domus::recognise(
      {panel("v0", 3.4, -0.4, 3.4, 0.05, 0.10, 0.95), panel("v1", 3.4, 0.15, 3.4, 0.4, 0.10, 0.95)}, models(), p);
  ASSERT_EQ(split.detections.size(), 1u);
  EXPECT_EQ(split.detections[0].label, "chest_of_drawers");
}

// Rule 40 (seed 9 scene_0015): a box 0.30 x 0.25 x 0.17 m standing on a centre table's top
// (1.0 x 0.6 m at 0.43 m) near its back edge: the box's top, 0.17 m higher and an eighth the
// size, with the box's faces below it, made a chest of drawers. Lying over the larger plane,
// that close above it, it is clutter on it, no main plane; with the rule off it is a
// candidate. A top 0.30 m above the table (out of the rise window) still is one.
TEST(Recognition, APlaneStandingOnALargerOneIsNoMainPlane) {
  REQUIRE_MODELS();
  auto scene = [](double box_top) {
    return std::vector<domus::Component>{plane("h0", 3.0, 0.0, 0.6, 1.0, 0.43), plane("h1", 3.1, 0.2, 0.25, 0.30, box_top),
                                         panel("v0", 2.975, 0.05, 2.975, 0.35, 0.43, box_top),
                                         panel("v1", 2.975, 0.05, 3.225, 0.05, 0.43, box_top)};
  };
  auto main_plane = [](const std::vector<domus::Component>& cs, const domus::RecognitionParams& p) {
    for (const domus::Detection& d : domus::recognise(cs, models(), p).detections)
      if (cs[static_cast<std::size_t>(d.main_component)].id == "h1") return true;
    return false;
  };
  EXPECT_FALSE(main_plane(scene(0.60), {}));
  domus::RecognitionParams off;
  off.clutter_max_rise_m = 0;
  EXPECT_TRUE(main_plane(scene(0.60), off));
  EXPECT_TRUE(main_plane(scene(0.73), {}));
}

// Rule 39 (seed 1 scene_0014): a couch facing the robot (-x), its seat split in two planes —
// h0 (1.3 m) with the backrest v0 and the front v1 under it, h1 (0.65 m) with the backrest and
// its own front v2 — and at its near end the arm's top h2 (0.6 x 0.3 m at 0.70 m) with the
// arm's outer face v3 below it. h1 is part of the couch (the backrest is the couch's); the arm's
// top with v3 as a front and v2 as a side looks like a chest (0.96). v2, matched by the part h1,
// is the couch's too, so the "chest" is part of the couch, not an extra piece.
TEST(Recognition, APlaneAPartMatchedBelongsToItsPiece) {
  REQUIRE_MODELS();
  const std::vector<domus::Component> cs = {
      plane("h0", 3.0, 2.15, 0.6, 1.3, 0.43),       plane("h1", 3.0, 0.975, 0.6, 0.65, 0.43),
      panel("v0", 3.3, 0.8, 3.3, 2.8, 0.43, 0.85),  panel("v1", 2.7, 1.5, 2.7, 2.8, 0.10, 0.43),
      panel("v2", 2.7, 0.3, 2.7, 1.3, 0.10, 0.45),  plane("h2", 3.0, 0.45, 0.6, 0.30, 0.70),
      panel("v3", 2.7, 0.3, 3.3, 0.3, 0.10, 0.70)};
  const domus::Recognition r = domus::recognise(cs, models(), {});
  std::map<std::string, const domus::Detection*> by_main;
  for (const domus::Detection& d : r.detections) by_main[cs[static_cast<std::size_t>(d.main_component)].id] = &d;
  ASSERT_EQ(by_main.size(), 3u);
  EXPECT_EQ(by_main["h0"]->label, "couch");
  const int couch = static_cast<int>(by_main["h0"] - r.detections.data());
  EXPECT_EQ(by_main["h1"]->part_of, couch);
  // the arm's top would be a chest by its own scene graph
  ASSERT_FALSE(by_main["h2"]->candidates.empty());
  EXPECT_EQ(models()[static_cast<std::size_t>(by_main["h2"]->candidates[0].model)].name, "chest_of_drawers");
  EXPECT_GT(by_main["h2"]->candidates[0].score, 0.9);
  EXPECT_EQ(by_main["h2"]->label, "unknown");
  EXPECT_EQ(by_main["h2"]->part_of, couch);
}
