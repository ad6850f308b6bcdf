// Component and graph similarity (core paper Eq. 6-10, Table 1; earlier paper Eq. 1-5) and the
// models' JSON form. Expected values are computed by hand from the equations.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "domus/error.hpp"
#include "domus/model.hpp"
#include "domus/similarity.hpp"

namespace {

using domus::Component;
using domus::ComponentType;
using domus::ModelVertex;
using domus::SimilarityMethod;
using domus::SimilarityParams;

ModelVertex vertex(ComponentType t, double h, double he, double d, double de, double a, double ae) {
  ModelVertex v;
  v.type = t;
  v.height = {h, he};
  v.height_dev = {d, de};
  v.area = {a, ae};
  return v;
}

Component comp(ComponentType t, double h, double d, double a) {
  Component c;
  c.type = t;
  c.height = h;
  c.height_dev = d;
  c.area = a;
  return c;
}

TEST(FeatureDistance, Eq7And8) {
  // within epsilon: 0
  EXPECT_EQ(domus::feature_distance({0.75, 0.04}, 0.78), 0.0);
  EXPECT_EQ(domus::feature_distance({0.75, 0.04}, 0.72), 0.0);
  // (|0.75 - 0.60| - 0.04) / 0.75
  EXPECT_NEAR(domus::feature_distance({0.75, 0.04}, 0.60), 0.11 / 0.75, 1e-12);
  // clamped at 1
  EXPECT_EQ(domus::feature_distance({0.2, 0.0}, 5.0), 1.0);
  // a zero model value is normalised by epsilon
  EXPECT_NEAR(domus::feature_distance({0.0, 0.01}, 0.015), 0.5, 1e-12);
  EXPECT_EQ(domus::feature_distance({0.0, 0.0}, 0.0), 0.0);
  EXPECT_EQ(domus::feature_distance({0.0, 0.0}, 0.1), 1.0);
}

TEST(ComponentSimilarity, Table1HorizontalRowIsNormalised) {
  const SimilarityParams p;
  const auto w = domus::normalised_weights(p, ComponentType::horizontal);
  EXPECT_NEAR(w[0], 0.65 / 1.05, 1e-12);
  EXPECT_NEAR(w[1], 0.15 / 1.05, 1e-12);
  EXPECT_NEAR(w[2], 0.25 / 1.05, 1e-12);
  EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
  const auto wv = domus::normalised_weights(p, ComponentType::vertical);
  EXPECT_NEAR(wv[0], 0.5, 1e-12);
  EXPECT_NEAR(wv[2], 0.3, 1e-12);
}

TEST(ComponentSimilarity, Eq6) {
  const SimilarityParams p;
  const ModelVertex top = vertex(ComponentType::horizontal, 0.75, 0.04, 0.012, 0.012, 1.0, 0.6);
  // identical within epsilon
  EXPECT_NEAR(domus::component_similarity(top, comp(ComponentType::horizontal, 0.76, 0.01, 1.2), p).similarity, 1.0, 1e-12);
  // height off by 0.20 (d = 0.16/0.75), area off by 1.0 (d = 0.4/1.0), deviation within
  const auto s = domus::component_similarity(top, comp(ComponentType::horizontal, 0.55, 0.01, 2.0), p);
  EXPECT_NEAR(s.terms[0], 0.16 / 0.75, 1e-12);
  EXPECT_EQ(s.terms[1], 0.0);
  EXPECT_NEAR(s.terms[2], 0.4, 1e-12);
  EXPECT_NEAR(s.similarity, 1.0 - (0.65 / 1.05) * (0.16 / 0.75) - (0.25 / 1.05) * 0.4, 1e-12);
  // another type: 0
  EXPECT_EQ(domus::component_similarity(top, comp(ComponentType::vertical, 0.75, 0.01, 1.0), p).similarity, 0.0);
}

TEST(ComponentSimilarity, LegWeights) {
  const SimilarityParams p;
  const ModelVertex leg = vertex(ComponentType::leg, 0.40, 0.0, 0.2, 0.0, 0.05, 0.0);
  // every feature fully different: 1 - (0.5 + 0.2 + 0.3)
  EXPECT_NEAR(domus::component_similarity(leg, comp(ComponentType::leg, 2.0, 1.0, 1.0), p).similarity, 0.0, 1e-12);
  // only the area fully off: 1 - 0.3
  EXPECT_NEAR(domus::component_similarity(leg, comp(ComponentType::leg, 0.40, 0.2, 1.0), p).similarity, 0.7, 1e-12);
}

TEST(ComponentSimilarity, EarlierPaperEq1To4) {
  SimilarityParams p;
  p.method = SimilarityMethod::earlier_paper;
  p.height_range_m = 1.0;
  const ModelVertex seat = vertex(ComponentType::horizontal, 0.45, 0.05, 0.02, 0.01, 0.2, 0.1);
  // ph = 1 - 0.05/1, p_sigma = 1 - 0.01/0.02, pa = 1 - 0.05/0.2; epsilon is not used
  const auto s = domus::component_similarity(seat, comp(ComponentType::horizontal, 0.50, 0.03, 0.25), p);
  EXPECT_NEAR(s.terms[0], 0.95, 1e-12);
  EXPECT_NEAR(s.terms[1], 0.5, 1e-12);
  EXPECT_NEAR(s.terms[2], 0.75, 1e-12);
  EXPECT_NEAR(s.similarity, 0.5 * 0.95 + 0.25 * 0.5 + 0.25 * 0.75, 1e-12);
  // a NaN height matches nothing, as with the core paper's method (it gave a NaN similarity)
  const auto n = domus::component_similarity(seat, comp(ComponentType::horizontal, std::nan(""), 0.03, 0.25), p);
  EXPECT_EQ(n.terms[0], 0.0);
  EXPECT_NEAR(n.similarity, 0.25 * 0.5 + 0.25 * 0.75, 1e-12);
}

TEST(GraphSimilarity, Eq9UnmatchedCountZero) {
  // Table 3's weights; the table top matched at 0.8743 and one leg at 0.7015 (Table 4's node
  // similarities), the three other legs unseen.
  const double wt = 8159.0 / 11947.0, wl = 947.0 / 11947.0;
  const double s = domus::graph_similarity({wt, wl, wl, wl, wl}, {0.8743, 0.7015, 0, 0, 0});
  EXPECT_NEAR(s, wt * 0.8743 + wl * 0.7015, 1e-12);
  EXPECT_THROW(domus::graph_similarity({0.5, 0.5}, {1.0}), domus::Error);
  EXPECT_THROW(domus::graph_similarity({std::nan("")}, {1.0}), domus::Error);  // was NaN
}

TEST(SimilarityParams, Validation) {
  SimilarityParams p;
  EXPECT_NO_THROW(domus::validate(p));
  p.vertical_weights = {0, 0, 0};
  EXPECT_THROW(domus::validate(p), domus::Error);
  p = {};
  p.leg_weights[1] = -0.1;
  EXPECT_THROW(domus::validate(p), domus::Error);
  p = {};
  p.height_range_m = 0;
  EXPECT_THROW(domus::validate(p), domus::Error);
}

const char* kStool = R"({"models": [{"name": "stool", "main": "top",
  "vertices": [
    {"name": "top", "type": "horizontal", "role": "seat", "height": [0.6, 0.05], "height_dev": [0.01, 0.01],
     "area": [0.1, 0.05], "faces": "up", "at": "centre", "relation": "touching"},
    {"name": "leg1", "type": "leg", "role": "leg", "height": [0.3, 0.05], "height_dev": [0.1, 0.03],
     "area": [0.02, 0.01], "faces": "any", "at": "centre", "relation": "under", "center": [0.1, 0.1, -0.3, 0.2]}],
  "edges": [["top", "leg1"]],
  "views": [{"name": "full", "vertices": ["top", "leg1"], "weights": [0.8333, 0.1667]}]}]})";

TEST(ModelsJson, Parses) {
  const auto ms = domus::models_from_json(kStool);
  ASSERT_EQ(ms.size(), 1u);
  const auto& m = ms[0];
  EXPECT_EQ(m.name, "stool");
  EXPECT_EQ(m.main, 0);
  EXPECT_EQ(m.main_vertex().relation, domus::Relation::main);
  ASSERT_EQ(m.vertices.size(), 2u);
  EXPECT_EQ(m.vertices[1].type, ComponentType::leg);
  EXPECT_EQ(m.vertices[1].relation, domus::Relation::under);
  EXPECT_TRUE(m.vertices[1].has_center);
  EXPECT_NEAR(m.vertices[1].center.z(), -0.3, 1e-12);
  ASSERT_EQ(m.views.size(), 1u);
  EXPECT_NEAR(m.views[0].weights[0], 0.8333, 1e-12);
  ASSERT_EQ(m.edges.size(), 1u);
}

TEST(ModelsJson, Errors) {
  EXPECT_THROW(domus::models_from_json("not json"), domus::Error);
  EXPECT_THROW(domus::models_from_json("{\"x\": 1}"), domus::Error);
  auto broken = [](const std::string& from, const std::string& to) {
    std::string s = kStool;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_THROW(domus::models_from_json(broken("\"type\": \"leg\"", "\"type\": \"pole\"")), domus::Error);
  EXPECT_THROW(domus::models_from_json(broken("\"main\": \"top\"", "\"main\": \"seat\"")), domus::Error);
  EXPECT_THROW(domus::models_from_json(broken("[\"top\", \"leg1\"]]", "[\"top\", \"leg2\"]]")), domus::Error);
  EXPECT_THROW(domus::models_from_json(broken("0.8333, 0.1667", "0.8, 0.3")), domus::Error);
  try {  // finite but no furniture's height: the Prolog loader's bound, 1e6
    domus::models_from_json(broken("\"height\": [0.6, 0.05]", "\"height\": [1e29, 0.05]"));
    ADD_FAILURE() << "a height of 1e29 m was accepted";
  } catch (const domus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("height is not a finite number within 1e6"), std::string::npos) << e.what();
  }
  try {
    domus::models_from_json(broken("\"type\": \"leg\"", "\"type\": \"pole\""));
  } catch (const domus::Error& e) {
    EXPECT_NE(std::string(e.what()).find("stool"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("pole"), std::string::npos);
  }
}

}  // namespace
