// `domus ask`, run as a separate process on the real office frame data/pcl/office1.pcd (a desk
// recognised as a dining table, chairs): the text output with its explanation, the --json
// object of issue 5, a world map kept in a file across two invocations (the second one from
// another robot pose), and the error paths (exit 2 usage, 1 input).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "support/cli_run.hpp"
#include "support/synthetic_io.hpp"

using nlohmann::json;
using domus::test::TempDir;

namespace {

using domus::test::Outcome;
using domus::test::q;
using domus::test::run_domus;

const std::string kOffice = std::string(DOMUS_SOURCE_DIR) + "/data/pcl/office1.pcd";

class AskCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access(DOMUS_CLI, X_OK), 0) << DOMUS_CLI << " is missing: build the domus target";
  }
  TempDir dir_;
};

// The desk top of office1 (h0) lies at 0.81 m; its polygon spans x 2.45..3.55, y 1.13..1.84 in
// the base frame (docs/knowledge_base.md, test_queries.plt office_frame).
void expect_on_the_desk(const json& p, double dx = 0.0) {
  ASSERT_TRUE(p.is_array());
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[2].get<double>(), 0.81, 0.03);
  EXPECT_GT(p[0].get<double>(), 2.45 + dx);
  EXPECT_LT(p[0].get<double>(), 3.55 + dx);
  EXPECT_GT(p[1].get<double>(), 1.13);
  EXPECT_LT(p[1].get<double>(), 1.84);
}

}  // namespace

// The issue's "done when": a point on the table and an explanation, then the same as JSON;
// the map is kept in a file and a second invocation, from a robot pose 0.3 m further along x,
// updates the same instances.
TEST_F(AskCli, PlaceForGlassOnOfficeFrameTextJsonAndMapAcrossInvocations) {
  const std::string map = dir_.file("office.map");

  // 1. --json on the scene, map file created.
  Outcome r = run_domus(dir_, "ask 'place_for(glass, S, P)' --scene " + q(kOffice) + " --map " + q(map) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);  // exactly one JSON value on stdout
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 2u) << r.out;  // "transform" and "solutions", nothing else
  ASSERT_TRUE(j.contains("transform"));
  ASSERT_TRUE(j.at("transform").is_array());
  ASSERT_EQ(j.at("transform").size(), 16u);
  for (const auto& v : j.at("transform")) EXPECT_TRUE(v.is_number());
  EXPECT_DOUBLE_EQ(j["transform"][15].get<double>(), 1.0);
  EXPECT_NEAR(j["transform"][11].get<double>(), 1.35, 0.05);  // camera height above the floor
  const json& sols = j.at("solutions");
  ASSERT_TRUE(sols.is_array());
  ASSERT_EQ(sols.size(), 1u) << r.out;  // only the desk: chair seats and unknown furniture are not offered
  EXPECT_EQ(sols[0].size(), 2u);        // one key per variable of the goal
  EXPECT_EQ(sols[0].at("S"), "dining_table_1");
  expect_on_the_desk(sols[0].at("P"));

  // 2. Text, from another pose: the same instances, moved in the map frame, with explanations.
  r = run_domus(dir_, "ask 'place_for(glass, S, P)' --scene " + q(kOffice) + " --map " + q(map) + " --pose 0.3,0,0");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex first(R"(^S = dining_table_1, P = point\((-?[0-9.]+), (-?[0-9.]+), (-?[0-9.]+)\)\n  because:\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, first)) << r.out;
  expect_on_the_desk(json::array({std::stod(m[1]), std::stod(m[2]), std::stod(m[3])}), 0.3);
  for (const char* why : {"    - rule: place_for/4\n", "    - ontology: affords(dining_table, supporting, role(top))\n",
                          "    - measured: tilt_deg(", "    - measured: clutter_clearance(", "    - derived: score("})
    EXPECT_NE(r.out.find(why), std::string::npos) << why << " missing in\n" << r.out;

  // 3. The map alone (no scene): two observations, the desk matched, not duplicated.
  r = run_domus(dir_, "ask 'map_last_observation(N), map_updates(2, U), map_pose_history(dining_table_1, H)' --map " +
                          q(map) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json k = json::parse(r.out);
  EXPECT_FALSE(k.contains("transform"));  // no scene given
  ASSERT_EQ(k.at("solutions").size(), 1u);
  const json& s = k["solutions"][0];
  EXPECT_EQ(s.at("N"), 2);
  ASSERT_EQ(s.at("H").size(), 2u);
  const json& updates = s.at("U");
  bool desk_updated = false;
  for (const auto& u : updates) {
    ASSERT_TRUE(u.contains("name")) << u;
    EXPECT_NE(u.at("name"), "added") << "observation 2 added " << u;
    if (u["name"] == "updated" && u["args"][0] == "dining_table_1") {
      desk_updated = true;
      EXPECT_NEAR(u["args"][1].get<double>(), 0.3, 1e-6);
    }
  }
  EXPECT_TRUE(desk_updated) << updates;

  // 4. --json --explain on the map: each solution gains "explanation", a list of lines.
  r = run_domus(dir_, "ask 'place_for(glass, S, P)' --map " + q(map) + " --json --explain");
  ASSERT_EQ(r.code, 0) << r.err;
  const json e = json::parse(r.out);
  ASSERT_EQ(e.at("solutions").size(), 1u);
  const json& es = e["solutions"][0];
  EXPECT_EQ(es.size(), 3u);
  expect_on_the_desk(es.at("P"), 0.3);
  ASSERT_TRUE(es.at("explanation").is_array());
  EXPECT_EQ(es["explanation"][0], "rule: place_for/4");

  // 5. The same map answers other queries: unknown furniture only on request, chairs to sit on.
  r = run_domus(dir_, "ask 'findall(S, place_for(glass, S, _, [unrecognised(true)]), L)' --map " + q(map) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json u = json::parse(r.out);
  EXPECT_GE(u["solutions"][0]["L"].size(), 1u);
  EXPECT_EQ(u["solutions"][0]["L"][0], "dining_table_1");
  r = run_domus(dir_, "ask 'can_sit(person, F, _)' --map " + q(map) + " --no-explain");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("F = chair_", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find("because"), std::string::npos) << r.out;
}

// A --load file extends the queries as documented (domus_queries:agent_posture/3 facts): loaded
// before library(domus_queries), its facts were abolished when the module was loaded.
TEST_F(AskCli, LoadedFilesExtendTheQueries) {
  const std::string post = dir_.file("post.pl");
  std::ofstream(post) << "domus_queries:agent_posture(child, sitting, [heights(0.20, 0.90), min_area(0.01)]).\n";
  const Outcome r = run_domus(dir_, "ask 'can_sit(child, F, _)' --scene " + kOffice + " --load " + q(post));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("F = chair_"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("abolished"), std::string::npos) << r.err;
}

TEST_F(AskCli, GoalsWithoutScene) {
  struct Answer {
    std::string args, out, err = "";
  };
  const std::string empty_map = "domus: warning: no solution: the world map is empty (no --scene, --map or --load gave it furniture)\n";
  const Answer answers[] = {
      // an empty map: no answer, and a hint for a query about the world (not for plain Prolog)
      {"ask 'place_for(glass, S, P)'", "false.\n", empty_map},
      {"ask '(X = 1, can_sit(person, F, P))'", "false.\n", empty_map},
      {"ask 'member(X, [])'", "false.\n"},
      {"ask 'kb_is_a(centre_table, table).'", "true.\n"},  // a final '.' is fine
      {"ask 'X = point(1.0, -2.5, 0.123456), Y = [1-2, a-(-0.5)], Z = \"s\"'",
       "X = point(1.0, -2.5, 0.1235), Y = [1-2, a- -0.5], Z = \"s\"\n"},
      // brackets where the operators' priorities need them (1-(2-3) was written 1-2-3)
      {"ask 'X = 1-(2-3), Y = (1-2)-3, Z = 2/(3/4), W = (a:b):c, V = a:b:c'",
       "X = 1-(2-3), Y = 1-2-3, Z = 2/(3/4), W = (a:b):c, V = a:b:c\n"},
      // the goal is parsed on its own: a comment in it is a comment (it swallowed the brackets
      // of an internal wrapper)
      {"ask 'X = 1 % the answer'", "X = 1\n"},
  };
  for (const Answer& a : answers) {
    const Outcome r = run_domus(dir_, a.args);
    ASSERT_EQ(r.code, 0) << a.args << "\n" << r.err;
    EXPECT_EQ(r.out, a.out) << a.args;
    EXPECT_EQ(r.err, a.err) << a.args;
  }
  {  // a --scene that gave no furniture (the tutorial frame's chair and chest are not
     // recognised): the hint says so, where it said nothing
    const std::string tutorial = std::string(DOMUS_SOURCE_DIR) + "/data/pcl/region_growing_rgb_tutorial.pcd";
    const Outcome r = run_domus(dir_, "ask 'place_for(glass, S, P)' --scene " + tutorial);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "false.\n");
    EXPECT_EQ(r.err, "domus: warning: no solution: the world map is empty (the --scene frame " + tutorial +
                         " gave no recognised furniture)\n");
  }
  // text that closes a bracket it did not open is a syntax error
  Outcome r = run_domus(dir_, "ask 'true), (fail'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the goal is not Prolog"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("explainable_goal"), std::string::npos) << r.err;
  r = run_domus(dir_, "ask 'member(X, [b, a])' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), json::parse(R"({"solutions": [{"X": "b"}, {"X": "a"}]})"));
  // a goal without end stops at --max-solutions (it ran out of memory once); one with exactly
  // that many is not truncated
  r = run_domus(dir_, "ask 'between(1, inf, X)' --json --max-solutions 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out), json::parse(R"({"solutions": [{"X": 1}, {"X": 2}, {"X": 3}, {"X": 4}, {"X": 5}],
                                                "truncated": true})"));
  r = run_domus(dir_, "ask 'between(1, 3, X)' --max-solutions 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "X = 1\nX = 2\nX = 3\n");
  EXPECT_EQ(r.err.find("stopped"), std::string::npos) << r.err;
  r = run_domus(dir_, "ask 'between(1, inf, X)' --max-solutions 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "X = 1\nX = 2\n");
  EXPECT_NE(r.err.find("stopped after 2 solutions"), std::string::npos) << r.err;
}

TEST_F(AskCli, ErrorsAreMessagesWithExitCodes) {
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::string bad = dir_.file("bad.pcd");
  std::ofstream(bad) << "this is not a point cloud\n";
  const std::string wall = dir_.file("wall.pcd");  // two points, no floor to level them on
  std::ofstream(wall) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 2\n0.1 0 2\n";
  const std::string rules = dir_.file("rules.pl");  // a syntax error between two good clauses
  std::ofstream(rules) << "foo(1).\nfoo(2 :- .\nbar(3).\n";
  const Case cases[] = {
      {"ask 'place_for(glass, S'", 2, "the goal is not Prolog"},
      {"ask ''", 2, "goal: an empty value"},
      {"ask '   '", 2, "the goal is empty"},
      // the cloud's options without a cloud were ignored; --cloud and --scene are one option
      {"ask true --camera-height 1.2", 2, "--camera-height needs --scene"},
      {"ask true --param cell_m=0.05", 2, "--param needs --scene"},
      {"ask true --cloud a.pcd --scene b.pcd", 2, "excludes"},
      {"ask true --scene " + kOffice + " --pose 0,0,1e400", 2, "--pose: inf is not a finite number"},
      {"ask true --load /tmp", 1, "--load /tmp: a directory or a device, not a Prolog file"},
      // the scene's own message, not SWI-Prolog's with the cloud blob as its culprit
      {"ask true --scene " + q(wall), 1, "wall.pcd: no floor found to level the cloud"},
      {"ask 'no_such_query(X)'", 1, "Unknown procedure: no_such_query/1"},
      {"ask 'place_for(piano, S, P)'", 1, "piano"},
      {"ask 'place_for(glass, S, P, [colour(red)])'", 1, "query_option"},
      {"ask 'map_instance(I, C, St)' --explain", 2, "--explain: explain/2 knows the queries"},
      {"ask 'true' --explain --no-explain", 2, "excludes"},
      {"ask 'true' --pose 1,2,0", 2, "--pose needs --scene"},
      {"ask 'true' --scene " + q(kOffice) + " --pose 1,2", 2, "--pose takes X,Y,YAW"},
      // 16 numbers: a map <- base transform that tilts z (a quarter turn about y) is refused,
      // and one with x and z swapped is no rotation at all (a reflection)
      {"ask 'true' --scene " + q(kOffice) + " --pose 0,0,1,0,0,1,0,0,-1,0,0,0,0,0,0,1", 1, "must keep z up"},
      {"ask 'true' --scene " + q(kOffice) + " --pose 0,0,1,0,0,1,0,0,1,0,0,0,0,0,0,1", 1, "rigid_transform"},
      // as `domus extract` says it, not SWI-Prolog's "file `'/x/missing.pcd'' does not exist"
      {"ask 'true' --scene " + q(dir_.file("missing.pcd")), 1, "domus: error: " + dir_.file("missing.pcd") + ": no such file\n"},
      {"ask 'true' --scene " + q(bad), 1, "not a PCD file"},
      {"ask 'bar(X)' --load " + q(rules), 1, "1 error(s) while loading it"},
  };
  for (const auto& c : cases) {
    const Outcome r = run_domus(dir_, c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.find("<domus_cloud>"), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
}
