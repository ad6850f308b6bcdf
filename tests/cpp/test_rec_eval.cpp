// Tests of the recognition evaluation (foreign/src/core/rec_eval.cpp, docs/evaluation.md):
// which piece a detection stands on, when clutter lies on the piece's top.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "domus/rec_eval.hpp"
#include "domus/simulate.hpp"

namespace {

using domus::sim::make_label;
using domus::sim::PartKind;

// A chest of drawers (instance 1) whose top at 0.85 m is one extracted plane of `top_points`
// points of the top and `book_points` of a book (instance 2, clutter) lying on it, and one
// labelled detection standing on that plane.
struct Fixture {
  domus::Cloud cloud;
  domus::sim::GroundTruth truth;
  domus::SceneResult result;
  domus::Recognition rec;

  Fixture(std::size_t top_points, std::size_t book_points) {
    const std::uint32_t top = make_label(1, 0, PartKind::top), book = make_label(2, 0, PartKind::clutter);
    domus::Component c;
    c.id = "h0";
    c.type = domus::ComponentType::horizontal;
    c.height = 0.85;
    c.center = {3.0, 0.0, 0.85};
    c.area = 0.4;
    for (std::size_t i = 0; i < top_points + book_points; ++i) {
      cloud.xyz.emplace_back(3.0f + 0.001f * float(i % 300), 0.001f * float(i / 300), i < top_points ? 0.85f : 0.88f);
      cloud.label.push_back(i < top_points ? top : book);
      c.indices.push_back(static_cast<std::uint32_t>(i));
    }
    result.base = cloud;
    result.extraction.components.push_back(c);

    domus::sim::InstanceTruth room;
    room.instance = 0;
    room.cls = "room";
    domus::sim::InstanceTruth chest;
    chest.instance = 1;
    chest.cls = "chest_of_drawers";
    chest.position_m = {3.0, 0.0};
    domus::sim::PartTruth part;
    part.label = top;
    part.kind = PartKind::top;
    part.name = "top";
    part.surface_area_m2 = part.visible_area_m2 = 0.4;
    part.visible_fraction = part.observed_fraction = 1.0;
    part.center_m = {3.0, 0.0, 0.85};
    chest.parts.push_back(part);
    domus::sim::InstanceTruth clutter;
    clutter.instance = 2;
    clutter.cls = "clutter";
    domus::sim::PartTruth cover;
    cover.label = book;
    cover.kind = PartKind::clutter;
    cover.name = "book";
    clutter.parts.push_back(cover);
    truth.name = "scene";
    truth.instances = {room, chest, clutter};

    domus::Detection d;
    d.main_component = 0;
    d.label = "chest_of_drawers";
    d.model = 0;
    d.score = 0.9;
    d.position = {3.0, 0.0, 0.85};
    rec.detections.push_back(d);
  }

  domus::sim::RecognitionSceneEval eval() const {
    return domus::sim::evaluate_recognition(cloud, truth, result, rec, {}, {});
  }
};

// A book covering 55 % of the chest's top: its points do not vote, the plane is the chest's and
// the detection is a right answer, not a miss plus an extra detection.
TEST(RecEval, ClutterOnATopDoesNotVote) {
  const auto ev = Fixture(450, 550).eval();
  ASSERT_EQ(ev.pieces.size(), 1u);
  EXPECT_EQ(ev.pieces[0].predicted, "chest_of_drawers");
  EXPECT_TRUE(ev.pieces[0].extracted);
  EXPECT_TRUE(ev.extras.empty());
}

// A plane that is more than 2/3 clutter is the clutter's: the chest is missed and the
// detection is an extra one, on the background.
TEST(RecEval, APlaneMostlyOfClutterIsTheClutters) {
  const auto ev = Fixture(300, 700).eval();
  ASSERT_EQ(ev.pieces.size(), 1u);
  EXPECT_NE(ev.pieces[0].predicted, "chest_of_drawers");
  EXPECT_FALSE(ev.pieces[0].extracted);
  ASSERT_EQ(ev.extras.size(), 1u);
  EXPECT_EQ(ev.extras[0].on, "background");
}

// A couch detected on a mesh (an armchair's points, instance 3): the truth does not know what
// the mesh is, so the detection is listed on the mesh and counts in no precision; the same
// detection on a wall is a false positive on the background.
TEST(RecEval, ADetectionOnAMeshIsJudgedNeitherWay) {
  const std::uint32_t mesh = make_label(3, 0, PartKind::mesh), wall = make_label(0, 1, PartKind::wall);
  auto summary_on = [](std::uint32_t label, domus::sim::RecognitionSceneEval& ev) {
    Fixture f(0, 0);
    domus::Component c = f.result.extraction.components[0];
    c.id = "h1";
    c.indices.clear();
    for (std::uint32_t i = 0; i < 500; ++i) {
      f.cloud.xyz.emplace_back(1.0f + 0.001f * float(i), 2.0f, 0.45f);
      f.cloud.label.push_back(label);
      c.indices.push_back(i);
    }
    f.result.base = f.cloud;
    f.result.extraction.components = {c};
    domus::sim::InstanceTruth armchair;
    armchair.instance = 3;
    armchair.cls = "mesh";
    domus::sim::PartTruth whole;
    whole.label = make_label(3, 0, PartKind::mesh);
    whole.kind = PartKind::mesh;
    whole.name = "mesh";
    armchair.parts.push_back(whole);
    f.truth.instances.push_back(armchair);
    f.rec.detections[0].label = "couch";
    ev = f.eval();
    return domus::sim::summarise_recognition({ev}, 0.5);
  };
  auto couch = [](const domus::sim::RecognitionSummary& s) {
    for (const auto& c : s.per_class)
      if (c.cls == "couch") return c;
    ADD_FAILURE() << "no couch column";
    return domus::sim::ClassScores{};
  };
  auto at = [](const domus::sim::RecognitionSummary& s, std::size_t row, const std::string& col) {
    const auto c = std::find(s.columns.begin(), s.columns.end(), col) - s.columns.begin();
    return s.confusion.at(row).at(static_cast<std::size_t>(c));
  };
  domus::sim::RecognitionSceneEval ev;
  const auto on_mesh = summary_on(mesh, ev);
  ASSERT_EQ(ev.extras.size(), 1u);
  EXPECT_EQ(ev.extras[0].on, "mesh");
  EXPECT_EQ(ev.extras[0].instance, 3u);
  const std::size_t nc = on_mesh.classes.size();
  ASSERT_EQ(on_mesh.confusion.size(), nc + 3);
  EXPECT_EQ(at(on_mesh, nc + 2, "couch"), 1u);  // the mesh row
  EXPECT_EQ(at(on_mesh, nc + 1, "couch"), 0u);  // not the background's
  EXPECT_EQ(couch(on_mesh).predicted, 0u);
  EXPECT_NE(domus::sim::to_json(on_mesh).find("\"mesh\":{\""), std::string::npos);  // the row in --json

  const auto on_wall = summary_on(wall, ev);
  ASSERT_EQ(ev.extras.size(), 1u);
  EXPECT_EQ(ev.extras[0].on, "background");
  EXPECT_EQ(at(on_wall, nc + 1, "couch"), 1u);
  EXPECT_EQ(couch(on_wall).predicted, 1u);
  EXPECT_EQ(couch(on_wall).precision, 0.0);
}

}  // namespace
