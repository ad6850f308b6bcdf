// `domus simulate` and `domus eval-extract` as separate processes: the files they write, the
// same bytes from the same seed, progress on stderr, the JSON of the evaluation, and the
// messages and exit codes of bad input (1) and usage errors (2).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "domus/input.hpp"
#include "domus/simulate.hpp"
#include "support/cli_run.hpp"
#include "support/synthetic_io.hpp"

using domus::test::TempDir;
using nlohmann::json;

namespace {

using domus::test::Outcome;
using domus::test::q;
using domus::test::run_domus;
std::string fixture(const std::string& name) { return std::string(DOMUS_SOURCE_DIR) + "/data/sim/" + name; }

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(::access(DOMUS_CLI, X_OK), 0) << DOMUS_CLI << " is missing"; }
  TempDir dir_;
};

}  // namespace

// A dataset whose only piece is a box (clutter): no furniture part of any type to find, so
// every share is undefined, n/a in the text and null in the JSON, not a 0.000 that reads as a
// failure.
TEST_F(SimCli, EvalExtractSaysNaWhereThereIsNothingToCount) {
  const Outcome s = run_domus(dir_, "simulate " + q(fixture("box_on_floor.json")) + " -o " + q(dir_.file("box/scene_0000.pcd")));
  ASSERT_EQ(s.code, 0) << s.err;
  const Outcome t = run_domus(dir_, "eval-extract " + q(dir_.file("box")) + " --levelling given -q");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("  leg             0    n/a    n/a    n/a    n/a      0      0"), std::string::npos) << t.out;
  const Outcome j = run_domus(dir_, "eval-extract " + q(dir_.file("box")) + " --levelling given --json -q");
  ASSERT_EQ(j.code, 0) << j.err;
  const json leg = json::parse(j.out).at("results")[0].at("types").at("leg");
  EXPECT_EQ(leg.at("detectable"), 0);
  EXPECT_TRUE(leg.at("recall").is_null()) << leg;
  // errors of nothing found are null too (they were 0.0, a perfect score), in eval-extract ...
  EXPECT_TRUE(leg.at("height_err_m").at("median").is_null()) << leg;
  EXPECT_EQ(leg.at("height_err_m").at("n"), 0) << leg;
  // ... and in eval: no piece, no accuracy; no correct piece, no position error
  const Outcome e = run_domus(dir_, "eval " + q(dir_.file("box")) + " --json -q");
  ASSERT_EQ(e.code, 0) << e.err;
  const json ej = json::parse(e.out).at("within");
  EXPECT_EQ(ej.at("pieces"), 0) << ej;
  EXPECT_TRUE(ej.at("accuracy").is_null()) << ej;
  EXPECT_TRUE(ej.at("position_err_m").at("median").is_null()) << ej;
  const Outcome et = run_domus(dir_, "eval " + q(dir_.file("box")) + " -q");
  ASSERT_EQ(et.code, 0) << et.err;
  EXPECT_NE(et.out.find(": 0, correct 0 (n/a)"), std::string::npos) << et.out;
  EXPECT_NE(et.out.find("all: position error median n/a, p90 n/a; yaw error median n/a"), std::string::npos) << et.out;
}

// A scene whose .pcd or .json is lost is an error naming it: it was left out without a word
// (199 of 200 scenes scored, "failed": 0).
TEST_F(SimCli, ADatasetWithAnUnpairedSceneFileIsAnError) {
  const Outcome s = run_domus(dir_, "simulate --random 2 --seed 3 --out " + q(dir_.file("ds")) + " -q");
  ASSERT_EQ(s.code, 0) << s.err;
  std::remove(dir_.file("ds/scene_0001.json").c_str());
  for (const char* cmd : {"eval", "eval-extract"}) {
    const Outcome r = run_domus(dir_, std::string(cmd) + " " + q(dir_.file("ds")) + " -q");
    EXPECT_EQ(r.code, 1) << cmd << r.err;
    EXPECT_NE(r.err.find("1 scene file(s) without their pair (scene_0001.pcd has no scene_0001.json)"),
              std::string::npos)
        << cmd << r.err;
  }
}

TEST_F(SimCli, SceneToLabelledCloudTruthAndPicture) {
  const std::string stem = dir_.file("out/box");
  const Outcome r = run_domus(dir_, "simulate " + q(fixture("box_on_floor.json")) + " -o " + q(stem + ".pcd") +
                                        " --png --write-scene");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + stem + ".pcd"), std::string::npos) << r.out;
  const domus::Cloud c = domus::load_cloud(stem + ".pcd");
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  ASSERT_TRUE(c.has_label());
  std::size_t box = 0;
  for (auto l : c.label) box += domus::sim::label_kind(l) == domus::sim::PartKind::clutter;
  const json t = json::parse(domus::test::read_bytes(stem + ".json"));
  EXPECT_EQ(t.at("format"), "domus-sim-truth/1");
  EXPECT_EQ(t.at("instances").size(), 2u);  // the room and the box
  EXPECT_EQ(t.at("instances")[1].at("parts")[0].at("points").get<std::size_t>(), box);
  EXPECT_GT(box, 5000u);
  EXPECT_EQ(domus::test::read_bytes(stem + ".png").substr(1, 3), "PNG");
  // the written description reads back as the same scene
  EXPECT_EQ(domus::sim::to_json(domus::sim::load_scene(stem + ".scene.json")),
            domus::sim::to_json(domus::sim::load_scene(fixture("box_on_floor.json"))));
}

TEST_F(SimCli, RandomDatasetIsTheSameForTheSameSeedAndEvaluates) {
  const Outcome a = run_domus(dir_, "simulate --random 3 --seed 5 --out " + q(dir_.file("a")));
  ASSERT_EQ(a.code, 0) << a.err;
  // progress on stderr; not a terminal here, so whole lines (one per tenth, i.e. each of 3)
  // and no carriage returns
  EXPECT_EQ(a.err, "domus simulate: 1/3 scenes\ndomus simulate: 2/3 scenes\ndomus simulate: 3/3 scenes\n");
  const Outcome b = run_domus(dir_, "simulate --random 3 --seed 5 --out " + q(dir_.file("b")) + " -q");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(b.err.empty()) << b.err;
  const Outcome c = run_domus(dir_, "simulate --random 1 --seed 6 --out " + q(dir_.file("c")) + " -q");
  ASSERT_EQ(c.code, 0) << c.err;
  for (const char* f : {"scene_0000.pcd", "scene_0000.json", "scene_0002.pcd", "scene_0002.json"})
    EXPECT_EQ(domus::test::read_bytes(dir_.file(std::string("a/") + f)),
              domus::test::read_bytes(dir_.file(std::string("b/") + f)))
        << f;
  EXPECT_NE(domus::test::read_bytes(dir_.file("a/scene_0000.pcd")), domus::test::read_bytes(dir_.file("c/scene_0000.pcd")));
  // every truth records the occlusion of each piece's main horizontal plane
  for (int i = 0; i < 3; ++i) {
    const json t = json::parse(domus::test::read_bytes(dir_.file("a/scene_000" + std::to_string(i) + ".json")));
    for (const auto& in : t.at("instances")) {
      const std::string cls = in.at("class");
      if (cls == "room" || cls == "cup" || cls == "book" || cls == "box") {
        EXPECT_TRUE(in.at("main_horizontal_plane").is_null()) << cls;
        continue;
      }
      const auto& m = in.at("main_horizontal_plane");
      ASSERT_TRUE(m.is_object()) << cls;
      EXPECT_GE(m.at("occluded_fraction").get<double>(), 0.0);
      EXPECT_LE(m.at("occluded_fraction").get<double>(), 1.0);
    }
  }

  const Outcome e = run_domus(dir_, "eval-extract " + q(dir_.file("a")) + " --json --levelling given --plots " +
                                        q(dir_.file("plots")));
  ASSERT_EQ(e.code, 0) << e.err;
  const json j = json::parse(e.out);  // nothing but the JSON on stdout
  ASSERT_EQ(j.at("results").size(), 1u);
  const auto& g = j.at("results")[0];
  EXPECT_EQ(g.at("levelling"), "given");
  EXPECT_EQ(g.at("scenes"), 3);
  for (const char* type : {"horizontal", "vertical", "leg"}) {
    const auto& ty = g.at("types").at(type);
    for (const char* k : {"precision", "recall", "purity"}) {
      EXPECT_GE(ty.at(k).get<double>(), 0.0) << type << " " << k;
      EXPECT_LE(ty.at(k).get<double>(), 1.0) << type << " " << k;
    }
    EXPECT_TRUE(ty.at("height_err_m").contains("p90"));
    EXPECT_TRUE(ty.at("area_rel_err").contains("median"));
    EXPECT_EQ(ty.at("by_distance_m").size(), 7u);
    EXPECT_EQ(ty.at("by_occlusion").size(), 5u);
  }
  EXPECT_GT(g.at("types").at("horizontal").at("detectable").get<int>(), 0);
  for (const char* png : {"sim_recall_distance.png", "sim_recall_occlusion.png", "sim_height_error.png"})
    EXPECT_EQ(domus::test::read_bytes(dir_.file(std::string("plots/") + png)).substr(1, 3), "PNG") << png;
  // the text report names the three types
  const Outcome text = run_domus(dir_, "eval-extract " + q(dir_.file("a")) + " --levelling given -q");
  ASSERT_EQ(text.code, 0) << text.err;
  for (const char* w : {"horizontal", "vertical", "leg", "recall by distance", "recall by occlusion"})
    EXPECT_NE(text.out.find(w), std::string::npos) << w << "\n" << text.out;
}

TEST_F(SimCli, BadInputIsAMessageAndExitOne) {
  domus::test::write_bytes(dir_.file("corrupt.json"), "{\"furniture\": [");
  domus::test::write_bytes(dir_.file("sofa.json"), R"({"furniture": [{"class": "sofa"}]})");
  domus::test::write_bytes(dir_.file("nomesh.json"),
                           R"({"furniture": [{"class": "mesh", "mesh": "no_such_mesh.ply", "position_m": [2, 0]}]})");
  domus::test::write_bytes(dir_.file("junkmesh.obj"), "not a mesh\n");
  domus::test::write_bytes(dir_.file("junkmesh.json"), R"({"furniture": [{"class": "mesh", "mesh": "junkmesh.obj", "position_m": [2, 0]}]})");
  domus::test::write_bytes(dir_.file("range.json"), R"({"furniture": [{"class": "chair", "dims": {"seat_height": 2}}]})");
  domus::test::write_bytes(dir_.file("key.json"), R"({"camera": {"hieght_m": 1.2}})");
  // built as 4 drawers, recorded as 3.5; dims a mesh ignored
  domus::test::write_bytes(dir_.file("drawers.json"),
                           R"({"furniture": [{"class": "chest_of_drawers", "position_m": [2, 0], "dims": {"drawers": 3.5}}]})");
  domus::test::write_bytes(dir_.file("meshdims.json"),
                           R"({"furniture": [{"class": "mesh", "mesh": "junkmesh.obj", "position_m": [2, 0], "dims": {"width": 1}}]})");
  domus::test::write_bytes(dir_.file("shape.json"), R"({"clutter": [{"shape": 3}]})");
  // values Embree would assert on (a ray from 1e20 m, through a 1e-20 px focal length, a scaled
  // pose): errors before any ray is cast
  domus::test::write_bytes(dir_.file("far.json"), R"({"camera": {"height_m": 1e20}})");
  domus::test::write_bytes(dir_.file("fx.json"), R"({"camera": {"fx": 1e-20}})");
  domus::test::write_bytes(dir_.file("pose.json"),
                           R"({"camera": {"pose": [1e10,0,0,0, 0,1e10,0,0, 0,0,1e10,1, 0,0,0,1]}})");
  domus::test::write_bytes(dir_.file("huge.json"), R"({"clutter": [{"shape": "box", "size_m": [1e39, 1, 1]}]})");
  domus::test::write_bytes(dir_.file("pitch.json"), R"({"camera": {"pitch_deg": 120}})");
  domus::test::write_bytes(dir_.file("wall.json"), R"({"walls": [{"from_m": [1, 1], "to_m": [1, 1]}]})");
  domus::test::write_bytes(dir_.file("nopos.json"), R"({"furniture": [{"class": "chair"}]})");
  domus::test::write_bytes(dir_.file("twice.json"), R"({"camera": {"height_m": 1.2, "height_m": 0.5}})");
  // ground truth whose part centres have one number instead of three (read past the array once)
  ASSERT_EQ(run_domus(dir_, "simulate --random 1 --seed 6 --out " + q(dir_.file("short")) + " -q").code, 0);
  for (const auto& e : std::filesystem::directory_iterator(dir_.file("short")))
    if (e.path().extension() == ".json" && e.path().stem().extension() != ".scene") {
      const std::string text = domus::test::read_bytes(e.path().string());
      domus::test::write_bytes(e.path().string(),
                               std::regex_replace(text, std::regex(R"("center_m":\s*\[[^\]]*\])"), R"("center_m": [1])"));
    }
  // a dataset whose scene_0001.json is a copy of scene_0000.json
  ASSERT_EQ(run_domus(dir_, "simulate --random 2 --seed 6 --out " + q(dir_.file("swapped")) + " -q").code, 0);
  std::filesystem::copy_file(dir_.file("swapped/scene_0000.json"), dir_.file("swapped/scene_0001.json"),
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::create_directories(dir_.file("empty"));
  std::filesystem::create_directories(dir_.file("badtruth"));
  domus::test::write_bytes(dir_.file("badtruth/s.json"), "{\"format\": \"something else\"}");
  domus::test::write_bytes(dir_.file("badtruth/s.pcd"), "not a cloud\n");
  struct Case {
    std::string args, mention;
  };
  const std::string o = " -o " + q(dir_.file("x"));
  const std::vector<Case> cases = {
      {"simulate " + q(dir_.file("missing.json")) + o, "missing.json"},
      {"simulate " + q(dir_.file("empty")) + o, "is a directory or a device, not a file"},
      {"simulate " + q(dir_.file("corrupt.json")) + o, "not valid JSON"},
      {"simulate " + q(dir_.file("sofa.json")) + o, "sofa.json: unknown furniture class 'sofa'"},
      {"simulate " + q(dir_.file("nomesh.json")) + o, "no_such_mesh.ply"},
      {"simulate " + q(dir_.file("junkmesh.json")) + o, "junkmesh.obj"},
      {"simulate " + q(dir_.file("range.json")) + o, "range.json: chair seat_height"},
      {"simulate " + q(dir_.file("drawers.json")) + o, "drawers.json: dimension 'drawers' must be a whole number"},
      {"simulate " + q(dir_.file("meshdims.json")) + o, "meshdims.json: 'dims' are for the furniture classes"},
      {"simulate " + q(dir_.file("key.json")) + o, "hieght_m"},
      {"simulate " + q(dir_.file("shape.json")) + o, "shape"},
      {"simulate " + q(dir_.file("far.json")) + o, "'height_m' must be a finite number within +-1e6"},
      {"simulate " + q(dir_.file("fx.json")) + o, "fx and fy must be at least 1 pixel"},
      {"simulate " + q(dir_.file("pose.json")) + o, "must be a rigid transform"},
      {"simulate " + q(dir_.file("huge.json")) + o, "'size_m' must hold finite numbers"},
      // the renderer's checks name the file too (they said only "camera pitch_deg ...")
      {"simulate " + q(dir_.file("pitch.json")) + o, "pitch.json: camera pitch_deg must be in [-90, 90] deg"},
      {"simulate " + q(dir_.file("wall.json")) + o, "wall.json: a wall needs distinct ends"},
      {"simulate " + q(dir_.file("nopos.json")) + o, "needs 'position_m'"},
      {"simulate " + q(dir_.file("twice.json")) + o, "key 'height_m' is given twice"},
      {"eval-extract " + q(dir_.file("short")), "bad ground-truth JSON"},
      {"eval " + q(dir_.file("short")), "bad ground-truth JSON"},
      {"eval " + q(dir_.file("swapped")) + " -q", "the truth of scene_0000, not of scene_0001"},
      {"eval-extract " + q(dir_.file("nodir")), "nodir"},
      {"eval-extract " + q(dir_.file("empty")), "empty"},
      {"eval-extract " + q(dir_.file("badtruth")), "s.json"},
  };
  for (const auto& c : cases) {
    const Outcome r = run_domus(dir_, c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("domus: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_.file("x.pcd")));
}

// A dataset none of whose scenes can be evaluated is an error (it printed an all-zero table and
// exited 0), and each failed scene says why. A camera 0.12 m high: the estimated levelling finds
// no plausible floor; with the true levelling the scene evaluates.
TEST_F(SimCli, EvalOfScenesThatAllFailSaysWhyAndExitsOne) {
  domus::test::write_bytes(dir_.file("low.json"),
                           R"({"camera": {"height_m": 0.12, "pitch_deg": 5},
                               "furniture": [{"class": "dining_table", "position_m": [2.5, 0]}]})");
  std::filesystem::create_directories(dir_.file("low"));
  ASSERT_EQ(run_domus(dir_, "simulate " + q(dir_.file("low.json")) + " -o " + q(dir_.file("low/scene_0000")) + " -q").code, 0);
  const Outcome r = run_domus(dir_, "eval-extract " + q(dir_.file("low")) + " --levelling estimated -q");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("scene_0000 (levelling estimated) failed: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no plausible floor"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("domus: error: every scene of"), std::string::npos) << r.err;
  const Outcome g = run_domus(dir_, "eval-extract " + q(dir_.file("low")) + " --levelling given -q");
  EXPECT_EQ(g.code, 0) << g.err;
  EXPECT_NE(g.out.find("1 scenes (0 failed)"), std::string::npos) << g.out;
}

// A camera that sees nothing (looking straight down past the floor's edge, here the sky): simulate
// warns, and eval and eval-extract count the scene as failed, as one that cannot be levelled,
// instead of stopping the whole evaluation on it.
TEST_F(SimCli, AScenePixelsAllInvalidIsWarnedAboutAndCountedAsFailed) {
  ASSERT_EQ(run_domus(dir_, "simulate --random 1 --seed 4 --out " + q(dir_.file("mx")) + " -q").code, 0);
  domus::test::write_bytes(dir_.file("sky.json"), R"({"camera": {"pitch_deg": -90},
                               "furniture": [{"class": "chair", "position_m": [2, 0]}]})");
  const Outcome s = run_domus(dir_, "simulate " + q(dir_.file("sky.json")) + " -o " + q(dir_.file("mx/scene_0001")));
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.err.find("the camera sees nothing"), std::string::npos) << s.err;
  const Outcome e = run_domus(dir_, "eval " + q(dir_.file("mx")) + " -q");
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("2 scenes (1 failed)"), std::string::npos) << e.out;
  EXPECT_NE(e.err.find("failed: "), std::string::npos) << e.err;
  const Outcome x = run_domus(dir_, "eval-extract " + q(dir_.file("mx")) + " --levelling given -q");
  EXPECT_EQ(x.code, 0) << x.err;
  EXPECT_NE(x.out.find("2 scenes (1 failed)"), std::string::npos) << x.out;
}

// A --random run into a directory holding more scenes of an earlier run says so (eval would
// count them).
TEST_F(SimCli, StaleScenesOfAnEarlierRunAreReported) {
  ASSERT_EQ(run_domus(dir_, "simulate --random 3 --seed 5 --out " + q(dir_.file("st")) + " -q").code, 0);
  const Outcome r = run_domus(dir_, "simulate --random 1 --seed 6 --out " + q(dir_.file("st")) + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("also holds 2 scene(s) of an earlier run (scene_0001 and after)"), std::string::npos) << r.err;
  const Outcome again = run_domus(dir_, "simulate --random 3 --seed 6 --out " + q(dir_.file("st")) + " -q");
  EXPECT_EQ(again.err.find("earlier run"), std::string::npos) << again.err;
}

TEST_F(SimCli, UsageErrorsExitWithTwo) {
  struct Case {
    std::string args, mention;
  };
  const std::string scene = q(fixture("box_on_floor.json")), out = q(dir_.file("d"));
  const std::vector<Case> cases = {
      {"simulate", "SCENE"},
      {"simulate " + scene, "-o"},
      {"simulate --random 3", "--out"},
      {"simulate --out " + out, "--random"},
      {"simulate --random 0 --out " + out, "--random"},
      {"simulate --random abc --out " + out, "abc"},
      {"simulate --random 1 --seed 99999999999999999999 --out " + out, "out of the range of a 64-bit integer"},
      {"simulate " + scene + " --random 2 --out " + out, "--random"},
      {"simulate --random 2 --out " + out + " -o " + q(dir_.file("s")), "--output"},
      {"simulate " + scene + " -o x --bogus", "--bogus"},
      {"simulate " + scene + " -o " + q(fixture("box_on_floor")), "overwrite"},
      {"eval-extract", "DIR"},
      {"eval-extract " + out + " --levelling sideways", "sideways"},
      {"eval-extract " + out + " --limit 0", "--limit"},
      {"eval-extract " + out + " --param nosuch=1", "nosuch"},
      // -o a directory wrote the hidden files DIR/.pcd and DIR/.json
      {"simulate " + scene + " -o " + q(dir_.file("") ), "is a directory"},
      {"simulate " + scene + " -o " + q(dir_.file("sub/")), "is a directory"},
  };
  for (const auto& c : cases) {
    const Outcome r = run_domus(dir_, c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("domus: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_.file("d")));
}
