// `domus detect` as a user runs it: JSON shape (docs/recognition.md §5), a model file added at run time
// with --models, bad model files, usage errors. Skips when swipl cannot be run.
#include "support/cli_run.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

using CliRun = domus::test::Outcome;

CliRun run(const std::string& args) { return domus::test::run_domus(args); }

std::string office1() { return std::string(DOMUS_SOURCE_DIR) + "/data/pcl/office1.pcd"; }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("domus_detect_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(DetectCli, JsonOnOffice1) {
  const CliRun r = run("detect " + office1() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one object
  ASSERT_TRUE(j.contains("components"));
  ASSERT_TRUE(j["furniture"].is_array());
  // the keys in `domus extract --json`'s order, "furniture" last (they came out sorted)
  const auto o = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : o.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"input", "transform", "levelling", "timing_ms", "components", "furniture"}));
  std::vector<std::string> ckeys;
  for (const auto& [k, v] : o["components"][0].items()) ckeys.push_back(k);
  ASSERT_GE(ckeys.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(ckeys.begin(), ckeys.begin() + 3), (std::vector<std::string>{"id", "type", "points"}));
  bool chair = false, desk_as_table = false;
  for (const auto& f : j["furniture"]) {
    for (const char* k : {"id", "class", "score", "view", "main", "matches", "position", "yaw", "candidates"})
      EXPECT_TRUE(f.contains(k)) << k;
    EXPECT_EQ(f["position"].size(), 3u);
    for (const auto& m : f["matches"])
      for (const char* k : {"vertex", "component", "similarity"}) EXPECT_TRUE(m.contains(k));
    // the chair seat (h4, 0.50 m, centre (2.47, 0.82)) and the desk (h0, 0.81 m)
    const double x = f["position"][0], y = f["position"][1], z = f["position"][2];
    if (f["class"] == "chair" && std::abs(x - 2.47) < 0.2 && std::abs(y - 0.82) < 0.2 && std::abs(z - 0.50) < 0.05)
      chair = true;
    if (f["class"] == "dining_table" && std::abs(z - 0.81) < 0.05 && std::abs(y - 1.43) < 0.2) desk_as_table = true;
  }
  EXPECT_TRUE(chair) << r.out;
  EXPECT_TRUE(desk_as_table) << r.out;
}

TEST(DetectCli, NewModelFilePickedUp) {
  const fs::path dir = temp_dir("desk");
  std::ofstream(dir / "desk.pl") << R"(model(desk, [kind(category), description("office desk")]).
main(desk, top).
vertex(desk, top, horizontal, top, [height(0.74, 0.05), height_dev(0.015, 0.01), area(0.8, 0.4)], [faces(up)]).
vertex(desk, side, vertical, side, [height(0.40, 0.1), height_dev(0.18, 0.06), area(0.4, 0.2)], [at(left), faces(left), relation(below)]).
edge(desk, top, side).
)";
  const CliRun r = run("detect " + office1() + " --json --models " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool desk = false;
  for (const auto& f : j["furniture"])
    for (const auto& c : f["candidates"])
      if (c["class"] == "desk") desk = true;
  EXPECT_TRUE(desk) << r.out;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;  // a new name replaces nothing
}

// A --models file that replaces a shipped model (same name) says so: a one-leg `chair` there
// made both of office1's chairs unknown without a word. So does a directory with no model file.
TEST(DetectCli, ReplacedModelsAndEmptyDirectoriesAreWarnedAbout) {
  const fs::path dir = temp_dir("replace");
  std::ofstream(dir / "my_chair.pl") << R"(model(chair, [kind(category)]).
main(chair, seat).
vertex(chair, seat, horizontal, seat, [height(0.46, 0.04), height_dev(0.01, 0.01), area(0.18, 0.10)], [faces(up)]).
)";
  const fs::path empty = temp_dir("nomodels");
  const CliRun r = run("detect " + office1() + " --json --models " + dir.string() + " --models " + empty.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("domus: warning: domus model chair in " + (dir / "my_chair.pl").string() + " replaces the one of "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("models/chair.pl"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--models " + empty.string() + " holds no .pl model file"), std::string::npos) << r.err;
}

TEST(DetectCli, BadModelFile) {
  const fs::path dir = temp_dir("bad");
  std::ofstream(dir / "stool.pl") << R"(model(stool, []).
main(stool, top).
vertex(stool, top, horizonal, seat, [height(0.6, 0.05), height_dev(0.01, 0.01), area(0.1, 0.05)], []).
)";
  const CliRun r = run("detect " + office1() + " --models " + dir.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("stool"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("horizonal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stool.pl"), std::string::npos) << r.err;
}

TEST(DetectCli, UsageErrors) {
  EXPECT_EQ(run("detect " + office1() + " --min-score 2").code, 2);
  EXPECT_EQ(run("detect " + office1() + " --no-default-models").code, 2);
  EXPECT_EQ(run("detect " + office1() + " --method magic").code, 2);
  EXPECT_EQ(run("detect /no/such/file.pcd").code, 1);
  const CliRun missing = run("detect " + office1() + " --models /no/such/dir");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("no such model directory: /no/such/dir"), std::string::npos) << missing.err;
  // a model file given instead of its directory: said so, for detect and eval alike
  const fs::path dir = temp_dir("model_file");
  const std::string file = (dir / "stool.pl").string();
  std::ofstream(file) << "model(stool, []).\n";
  for (const std::string& cmd : {"detect " + office1(), "eval " + dir.string()}) {
    const CliRun r = run(cmd + " --models " + file);
    EXPECT_EQ(r.code, 1) << cmd;
    EXPECT_NE(r.err.find("--models " + file + " is not a directory: models are read by directory"), std::string::npos)
        << r.err;
  }
}

}  // namespace

// `domus eval` on the first scene of the seed-1 random dataset (the one of docs/evaluation.md):
// a dining table and three chairs, all recognised where they stand (the far chair's seat, 3.1 m
// away and 2 cm above a near one, is found by the second search of the height histogram:
// before it, it was not extracted and counted as missed).
TEST(EvalCli, FirstSceneOfTheSeed1Dataset) {
  const fs::path dir = temp_dir("eval");
  const CliRun sim = run("simulate --random 1 --seed 1 --out " + dir.string() + " -q");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliRun r = run("eval " + dir.string() + " --json -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& w = j["within"];
  EXPECT_EQ(w["scenes"], 1);
  EXPECT_EQ(w["pieces"], 4);
  EXPECT_EQ(w["correct"], 4);
  EXPECT_EQ(w["confusion"]["dining_table"]["dining_table"], 1);
  EXPECT_EQ(w["confusion"]["chair"]["chair"], 3);
  EXPECT_EQ(w["confusion"]["chair"]["missed"], 0);
  EXPECT_EQ(w["per_class"]["chair"]["truth"], 3);
  EXPECT_DOUBLE_EQ(w["per_class"]["chair"]["precision"].get<double>(), 1.0);
  EXPECT_NEAR(w["per_class"]["chair"]["recall"].get<double>(), 1.0, 1e-9);
  // no couch in the scene and none detected: its scores are undefined (null), not 0
  for (const char* k : {"precision", "recall", "f1"}) EXPECT_TRUE(w["per_class"]["couch"][k].is_null()) << k;
  EXPECT_EQ(w["per_class"]["couch"]["position_err_m"]["n"], 0);
  EXPECT_EQ(w["position_err_m"]["n"], 4);
  EXPECT_LT(w["position_err_m"]["median"].get<double>(), 0.05);
  // every row of the confusion matrix sums to the class's pieces
  for (const auto& [cls, row] : w["confusion"].items()) {
    if (!w["per_class"].contains(cls)) continue;
    std::size_t n = 0;
    for (const auto& [col, v] : row.items()) n += v.get<std::size_t>();
    EXPECT_EQ(n, w["per_class"][cls]["truth"].get<std::size_t>()) << cls;
  }
  // the text form: undefined scores as n/a, empty --errors lists as "none"
  const CliRun t = run("eval " + dir.string() + " --errors -q");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("  couch                 0      0      0    n/a    n/a    n/a       n/a"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("pieces not recognised (occlusion <= 0.50):\n  none\nextra detections:\n  none\n"),
            std::string::npos)
      << t.out;
  EXPECT_EQ(run("eval /no/such/dir").code, 1);
  EXPECT_EQ(run("eval " + dir.string() + " --max-occlusion 2").code, 2);
  const fs::path empty = temp_dir("eval_empty");
  EXPECT_EQ(run("eval " + empty.string()).code, 1);
}

// A stool written as a Prolog file in a scratch directory is used at the next run (no
// rebuild): alone, it is the only candidate class, and office1's chair seat (h4, 0.50 m) is not
// a stool because its backrest rises above it (no vertex of the stool can be a backrest).
TEST(DetectCli, StoolModelFromAScratchDirectory) {
  const fs::path dir = temp_dir("stool");
  std::ofstream(dir / "stool.pl") << R"(model(stool, [kind(category), description("stool: a seat 0.42-0.65 m high on legs")]).
main(stool, seat).
vertex(stool, seat, horizontal, seat, [height(0.53, 0.11), height_dev(0.01, 0.01), area(0.12, 0.08)], [faces(up)]).
vertex(stool, leg1, leg, leg, [height(0.30, 0.10), height_dev(0.10, 0.04), area(0.02, 0.015)], [relation(under)]).
vertex(stool, leg2, leg, leg, [height(0.30, 0.10), height_dev(0.10, 0.04), area(0.02, 0.015)], [relation(under)]).
vertex(stool, leg3, leg, leg, [height(0.30, 0.10), height_dev(0.10, 0.04), area(0.02, 0.015)], [relation(under)]).
edge(stool, seat, leg1).
edge(stool, seat, leg2).
edge(stool, seat, leg3).
)";
  const CliRun r = run("detect " + office1() + " --json --no-default-models --models " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["furniture"].empty());
  bool chair_seat = false;
  for (const auto& f : j["furniture"]) {
    for (const auto& c : f["candidates"]) EXPECT_EQ(c["class"], "stool");
    if (f["main"] == "h4") {
      chair_seat = true;
      EXPECT_EQ(f["class"], "unknown");
      EXPECT_DOUBLE_EQ(f["candidates"][0]["score"].get<double>(), 0.0);
      EXPECT_GT(f["candidates"][0]["main_similarity"].get<double>(), 0.9);
    }
  }
  EXPECT_TRUE(chair_seat) << r.out;
}
