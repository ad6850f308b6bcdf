// Learning a model from views (domus/learn.hpp, `domus learn`, docs/learning.md): simulated
// views of parametric pieces of known dimensions, the learned values against those dimensions,
// the written file through library(domus_models)'s checker, recognition of a fresh view with
// the learned model (`domus detect --models DIR`), --mesh, and bad input.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_run.hpp"
#include "domus/error.hpp"
#include "domus/learn.hpp"
#include "domus/output.hpp"
#include "domus/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace domus;

constexpr double kPi = 3.14159265358979323846;

using CliRun = domus::test::Outcome;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("domus_learn_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CliRun run(const std::string& args) { return domus::test::run_domus(args); }

// A scene with one piece at the origin (yaw 0: its front faces -x) seen from azimuth az_deg
// (0 = from +x) at distance dist_m, the camera looking at the piece.
sim::SceneDescription view_scene(sim::FurnitureClass cls, const std::map<std::string, double>& dims, double az_deg,
                                 double dist_m, std::uint64_t seed, double target_z = 0.4) {
  sim::SceneDescription s;
  sim::FurnitureSpec f;
  f.cls = cls;
  f.dims = dims;
  s.furniture.push_back(f);
  const double az = az_deg * kPi / 180;
  s.camera.position_m = Eigen::Vector2d(dist_m * std::cos(az), dist_m * std::sin(az));
  s.camera.yaw_deg = az_deg + 180;
  s.camera.height_m = 1.3;
  s.camera.pitch_deg = std::atan2(1.3 - target_z, dist_m) * 180 / kPi;
  s.seed = seed;
  return s;
}

LearnView view_of(const sim::SceneDescription& s, bool with_pose, const std::string& name) {
  const sim::SimResult r = sim::simulate(s);
  LearnView v;
  v.name = name;
  v.cloud = r.cloud;
  v.cloud.label.clear();
  if (with_pose) v.pose = r.sensor_to_base;
  return v;
}

const std::map<std::string, double> kTable = {{"length", 1.20}, {"depth", 0.80}, {"height", 0.74}};
const std::map<std::string, double> kChair = {{"seat_width", 0.44}, {"seat_depth", 0.44}, {"seat_height", 0.46},
                                              {"back_height", 0.40}};

int count_type(const LearnResult& r, ComponentType t) {
  int n = 0;
  for (const auto& v : r.vertices) n += v.type == t ? 1 : 0;
  return n;
}

// Loads FILE with library(domus_models) in a child swipl; returns its output (empty = ok).
std::string checker(const std::string& file, int& code) {
  const std::string goal = "use_module(library(domus_models)),domus_load_model_file('" + file + "')";
  const std::string cmd = "swipl -q --on-error=status -p library=" + std::string(DOMUS_SOURCE_DIR) + "/prolog -g \"" +
                          goal + "\" -t halt 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, n);
  const int st = pclose(pipe.release());
  code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

// Writes the simulated view (organized, optical frame) and its pose file; returns the PCD path.
std::string write_view(const sim::SceneDescription& s, const fs::path& dir, const std::string& stem) {
  const sim::SimResult r = sim::simulate(s);
  Cloud c = r.cloud;
  c.label.clear();
  const std::string pcd = (dir / (stem + ".pcd")).string();
  save_pcd(c, pcd);
  std::ofstream t(dir / (stem + ".pose"));
  for (int i = 0; i < 16; ++i) t << r.sensor_to_base(i / 4, i % 4) << (i % 4 == 3 ? "\n" : " ");
  return pcd;
}


// `domus detect PCD --json --models DIR` (only those models when `only`).
nlohmann::json detect_json(const std::string& pcd, const fs::path& models, bool only) {
  const CliRun d = run("detect " + pcd + " --json " + (only ? "--no-default-models " : "") + "--models " + models.string());
  EXPECT_EQ(d.code, 0) << d.err;
  return d.code == 0 ? nlohmann::json::parse(d.out) : nlohmann::json::object();
}

// The best score of model `name` over the pieces detected in PCD (class == name when `as_class`,
// else among the candidates); -1 when absent.
double score_of(const std::string& pcd, const fs::path& models, const std::string& name, bool as_class) {
  const nlohmann::json j = detect_json(pcd, models, as_class);
  double best = -1;
  if (!j.contains("furniture")) return best;
  for (const auto& f : j["furniture"]) {
    if (as_class) {
      if (f["class"] == name) best = std::max(best, f["score"].get<double>());
    } else {
      for (const auto& c : f["candidates"])
        if (c["class"] == name) best = std::max(best, c["score"].get<double>());
    }
  }
  if (best < 0) ADD_FAILURE() << name << " not found in " << j.dump();
  return best;
}

// ---------------------------------------------------------------- the core

// A voxel below a millimetre is refused by the parameter check (PCL's voxel grid overflowed and
// the merge then found no plane).
TEST(Learn, TinyVoxelIsAParameterError) {
  LearnParams p;
  p.voxel_m = 1e-9;
  EXPECT_THROW(domus::validate(p), domus::Error);
  p = {};
  p.icp_voxel_m = 1e-9;
  EXPECT_THROW(domus::validate(p), domus::Error);
  EXPECT_NO_THROW(domus::validate(LearnParams{}));
}

TEST(Learn, TableFromThreeViewsWithPoses) {
  std::vector<LearnView> views;
  int k = 0;
  for (double az : {180.0, 100.0, 20.0}) {
    ++k;
    views.push_back(view_of(view_scene(sim::FurnitureClass::dining_table, kTable, az, 2.2, 11 + k), true,
                            "table view " + std::to_string(k)));
  }
  const LearnResult r = learn_model("my_table", views, LearnParams{});
  ASSERT_FALSE(r.vertices.empty());
  const LearnedVertex& top = r.vertices[0];
  EXPECT_EQ(top.type, ComponentType::horizontal);
  EXPECT_EQ(top.role, "top");
  EXPECT_NEAR(top.height, 0.74, 0.02);
  // the extraction's area is the occupied area after a closing of 2 cells (docs/extraction.md):
  // it exceeds the true 0.96 m2 by a rim of about a cell around the top
  EXPECT_NEAR(top.area, 1.20 * 0.80, 0.15);
  EXPECT_EQ(top.views_seen, 3);
  EXPECT_GE(top.height_eps, 0.02);  // the floor
  EXPECT_GE(top.area_eps, 0.15 * top.area - 1e-9);
  EXPECT_EQ(count_type(r, ComponentType::leg), 4);
  EXPECT_EQ(count_type(r, ComponentType::vertical), 0);
  for (const auto& v : r.vertices) {
    if (v.type != ComponentType::leg) continue;
    // legs stand at the corners: 0.6 - 0.05 - 0.03 = 0.52 m and 0.4 - 0.08 = 0.32 m from the centre
    EXPECT_NEAR(std::hypot(v.center.x(), v.center.y()), std::hypot(0.52, 0.32), 0.08) << v.name;
    EXPECT_LT(v.center.z(), -0.2) << v.name;
    EXPECT_EQ(v.relation, "under");
  }
  // poses known: the registration only corrects noise
  for (std::size_t i = 1; i < r.views.size(); ++i) {
    EXPECT_TRUE(r.views[i].registered);
    EXPECT_LT(std::abs(r.views[i].yaw_deg), 2.0);
    EXPECT_GT(r.views[i].overlap, 0.5);
  }
}

TEST(Learn, ChairFromViewsWithUnknownPosesRegistersByIcp) {
  // the clouds are levelled one by one (floor estimated), so each view has its own base frame:
  // the registration must find the yaw between them
  std::vector<LearnView> views;
  int k = 0;
  for (double az : {200.0, 150.0, 60.0}) {
    ++k;
    views.push_back(view_of(view_scene(sim::FurnitureClass::chair, kChair, az, 1.6, 21 + k), false,
                            "chair view " + std::to_string(k)));
  }
  std::vector<std::string> log;
  const LearnResult r = learn_model("my_chair", views, LearnParams{}, [&](const std::string& s) { log.push_back(s); });
  ASSERT_FALSE(r.vertices.empty());
  EXPECT_EQ(r.vertices[0].role, "seat");
  EXPECT_NEAR(r.vertices[0].height, 0.46, 0.02);
  EXPECT_NEAR(r.vertices[0].area, 0.44 * 0.44, 0.05);
  const LearnedVertex* back = nullptr;
  for (const auto& v : r.vertices)
    if (v.role == "backrest") back = &v;
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->relation, "above");
  EXPECT_EQ(back->at, "back");
  EXPECT_EQ(back->faces, "any");                  // seen from the front and from behind
  EXPECT_NEAR(back->center.x(), -0.21, 0.05);     // at the back edge of a 0.44 m seat
  EXPECT_NEAR(back->height, 0.46 + 0.20, 0.04);   // the middle of a 0.40 m backrest
  EXPECT_GE(count_type(r, ComponentType::leg), 3);
  // The view yaws relative to the first, in the levelled frames (each base frame has x along
  // its camera's heading), are the differences of the camera azimuths: -50 and -140 deg.
  ASSERT_EQ(r.views.size(), 3u);
  auto wrapped = [](double d) { return std::remainder(d, 360.0); };
  EXPECT_NEAR(wrapped(r.views[1].yaw_deg - (-50.0)), 0.0, 4.0);
  EXPECT_NEAR(wrapped(r.views[2].yaw_deg - (-140.0)), 0.0, 4.0);
  EXPECT_FALSE(log.empty());
}

TEST(Learn, ModelTextPassesTheChecker) {
  std::vector<LearnView> views;
  for (double az : {180.0, 60.0})
    views.push_back(view_of(view_scene(sim::FurnitureClass::chair, kChair, az, 1.6, 5), true, "v"));
  const LearnResult r = learn_model("chair_a", views, LearnParams{});
  const std::string text = model_file_text(r, "chair", {"a.pcd", "b.pcd"});
  EXPECT_NE(text.find("model(chair_a, [kind(instance), category(chair)"), std::string::npos) << text;
  EXPECT_NE(text.find("main(chair_a, seat)."), std::string::npos) << text;
  const fs::path dir = temp_dir("text");
  const std::string file = (dir / "chair_a.pl").string();
  std::ofstream(file) << text;
  int code = -1;
  const std::string out = checker(file, code);
  EXPECT_EQ(code, 0) << out << "\n" << text;
}

TEST(Learn, BadNameAndNoHorizontalPlane) {
  std::vector<LearnView> views = {
      view_of(view_scene(sim::FurnitureClass::dining_table, kTable, 180, 2.2, 1), true, "t")};
  EXPECT_THROW(learn_model("My Table", views, LearnParams{}), Error);
  EXPECT_THROW(learn_model("", views, LearnParams{}), Error);
  EXPECT_THROW(learn_model("table", {}, LearnParams{}), Error);
  // only a wall in front of the camera: no horizontal plane
  sim::SceneDescription s;
  sim::WallSpec w;
  w.from_m = Eigen::Vector2d(2.0, 1.5);
  w.to_m = Eigen::Vector2d(2.0, -1.5);
  s.walls.push_back(w);
  const std::vector<LearnView> wall = {view_of(s, true, "wall.pcd")};
  try {
    learn_model("wall", wall, LearnParams{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no horizontal plane found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wall.pcd"), std::string::npos) << e.what();
  }
}

TEST(Learn, ViewsOfDifferentPiecesDoNotRegister) {
  const std::vector<LearnView> views = {
      view_of(view_scene(sim::FurnitureClass::dining_table, kTable, 180, 2.2, 1), false, "table.pcd"),
      view_of(view_scene(sim::FurnitureClass::chair, kChair, 180, 1.6, 2), false, "chair.pcd")};
  try {
    learn_model("mixed", views, LearnParams{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("chair.pcd does not register"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- the command

TEST(LearnCli, LearnsWritesAndRecognisesAFreshView) {
  const fs::path dir = temp_dir("cli_table");
  const fs::path models = dir / "models";
  std::string views, poses;
  int k = 0;
  for (double az : {180.0, 100.0, 20.0}) {
    const std::string stem = "view" + std::to_string(++k);
    views += " " + write_view(view_scene(sim::FurnitureClass::dining_table, kTable, az, 2.2, 30 + k), dir, stem);
    poses += " " + (dir / (stem + ".pose")).string();
  }
  const std::string out = (models / "my_table.pl").string();
  const CliRun r = run("learn my_table --views" + views + " --transform" + poses + " -o " + out +
                       " --category dining_table");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("registered"), std::string::npos) << r.err;  // progress on stderr
  ASSERT_TRUE(fs::exists(out));
  int code = -1;
  const std::string chk = checker(out, code);
  EXPECT_EQ(code, 0) << chk;

  // a fresh view of the same piece, from a side no learning view came from
  const std::string pcd = write_view(view_scene(sim::FurnitureClass::dining_table, kTable, 240, 2.4, 99), dir, "fresh");
  // with only the learned model: recognised as my_table
  const double same = score_of(pcd, models, "my_table", true);
  EXPECT_GE(same, 0.9);
  // with the shipped models too, my_table is a candidate with about the category's score (Eq. 8
  // gives d = 0 within either epsilon; docs/learning.md §5)
  const nlohmann::json j = detect_json(pcd, models, false);
  bool candidate = false;
  for (const auto& f : j["furniture"])
    for (const auto& c : f["candidates"])
      if (c["class"] == "my_table" && c["score"].get<double>() >= 0.9) candidate = true;
  EXPECT_TRUE(candidate) << j.dump();

  // the learned instance is specific: a table 0.04 m lower with a 1.8 x 1.0 m top scores clearly
  // lower against it — or is no candidate at all, its top being larger than the instance's
  // (occlusion only hides: RecognitionParams::max_area_excess); that counts as 0
  std::map<std::string, double> other = kTable;
  other["height"] = 0.70;
  other["length"] = 1.80;
  other["depth"] = 1.00;
  const std::string pcd2 = write_view(view_scene(sim::FurnitureClass::dining_table, other, 200, 2.6, 7), dir, "other");
  double diff = 0;
  const nlohmann::json j2 = detect_json(pcd2, models, false);
  ASSERT_TRUE(j2.contains("furniture")) << j2.dump();
  ASSERT_FALSE(j2["furniture"].empty()) << j2.dump();  // the other table is still found
  for (const auto& f : j2["furniture"])
    for (const auto& c : f["candidates"])
      if (c["class"] == "my_table") diff = std::max(diff, c["score"].get<double>());
  std::cout << "my_table scores: the same piece " << same << ", the other table " << diff << "\n";
  EXPECT_LT(diff, same - 0.05);
}

TEST(LearnCli, ChairWithoutPosesIsRecognisedWithOnlyItsModel) {
  const fs::path dir = temp_dir("cli_chair");
  std::string views;
  int k = 0;
  for (double az : {200.0, 150.0, 60.0, 320.0}) {
    ++k;
    views += " " + write_view(view_scene(sim::FurnitureClass::chair, kChair, az, 1.6, 40 + k), dir, "v" + std::to_string(k));
  }
  const std::string out = (dir / "m" / "my_chair.pl").string();
  const CliRun r = run("learn my_chair --views" + views + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("domus learn: view 1/4"), std::string::npos) << r.err;  // progress on stderr
  EXPECT_EQ(r.out, out + "\n");
  // -q: the same model, nothing on stderr
  const std::string quiet_out = (dir / "q" / "my_chair.pl").string();
  const CliRun q = run("learn my_chair --views" + views + " -o " + quiet_out + " -q");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.err, "");
  EXPECT_EQ(domus::test::read_bytes(quiet_out), domus::test::read_bytes(out));
  const std::string pcd = write_view(view_scene(sim::FurnitureClass::chair, kChair, 110, 1.7, 77), dir, "fresh");
  EXPECT_GE(score_of(pcd, dir / "m", "my_chair", true), 0.9);
}

TEST(LearnCli, FromAMesh) {
  const std::string mesh = std::string(DOMUS_SOURCE_DIR) + "/data/meshes/coffee_table.ply";
  const fs::path dir = temp_dir("cli_mesh");
  // a file name near the 255-byte limit: the temporary copy beside it once added a suffix and
  // could not be written
  const std::string out = (dir / "m" / ("coffee" + std::string(246, 'e') + ".pl")).string();
  const std::string png = (dir / "coffee.png").string();
  const CliRun r = run("learn coffee --mesh " + mesh + " --mesh-views 6 -o " + out + " --render " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("simulated"), std::string::npos) << r.err;
  {
    std::ifstream p(png, std::ios::binary);
    char magic[8] = {};
    p.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
  }
  int code = -1;
  const std::string chk = checker(out, code);
  EXPECT_EQ(code, 0) << chk;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  // the coffee table's top: 0.40 m high (PROVENANCE: 0.70 x 1.20 x 0.40 m)
  const auto p = text.find("main(coffee, top).");
  ASSERT_NE(p, std::string::npos) << text;
  const auto q = text.find("vertex(coffee, top, horizontal, top, [height(");
  ASSERT_NE(q, std::string::npos) << text;
  const double h = std::stod(text.substr(q + std::string("vertex(coffee, top, horizontal, top, [height(").size()));
  EXPECT_NEAR(h, 0.40, 0.03) << text;

  // a fresh simulated view of the mesh is recognised as coffee
  sim::SceneDescription s;
  sim::FurnitureSpec f;
  f.cls = sim::FurnitureClass::mesh;
  f.mesh_path = mesh;
  f.position_m = Eigen::Vector2d(2.0, 0.3);
  f.yaw_deg = 30;
  s.furniture.push_back(f);
  s.camera.height_m = 1.2;
  s.camera.pitch_deg = 30;
  s.seed = 5;
  const std::string pcd = write_view(s, dir, "fresh");
  // with the shipped models loaded too: the coffee table is `coffee`, not a centre table
  const nlohmann::json j = detect_json(pcd, dir / "m", false);
  bool found = false;
  for (const auto& fu : j["furniture"])
    if (fu["class"] == "coffee" && fu["score"].get<double>() >= 0.9) found = true;
  EXPECT_TRUE(found) << j.dump();

  // -o replaces a model file of the same model (a new version), not another model's file nor a
  // file that is no model (both were replaced without a word), unless --force; refused before
  // the learning
  const std::string text_before = domus::test::read_bytes(out);
  CliRun again = run("learn other --mesh " + mesh + " --mesh-views 2 -o " + out + " -q");
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_NE(again.err.find("exists and holds model coffee"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(domus::test::read_bytes(out), text_before);
  const std::string notes = (dir / "notes.pl").string();
  std::ofstream(notes) << "% my notes\n";
  again = run("learn notes --mesh " + mesh + " --mesh-views 2 -o " + notes + " -q");
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_NE(again.err.find("exists and is not a model file"), std::string::npos) << again.err;
  EXPECT_EQ(domus::test::read_bytes(notes), "% my notes\n");
  again = run("learn notes --mesh " + mesh + " --mesh-views 2 -o " + notes + " -q --force");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(domus::test::read_bytes(notes).find("main(notes, top)."), std::string::npos);
  again = run("learn coffee --mesh " + mesh + " --mesh-views 2 -o " + out + " -q");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(domus::test::read_bytes(out), text_before);  // 2 views instead of 6
}

TEST(LearnCli, BadInput) {
  const fs::path dir = temp_dir("cli_bad");
  const std::string good = write_view(view_scene(sim::FurnitureClass::dining_table, kTable, 180, 2.2, 1), dir, "t");
  // a missing view file
  CliRun r = run("learn t --views " + good + " " + (dir / "missing.pcd").string() + " -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("missing.pcd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "t.pl"));
  // a bad name
  r = run("learn 'My Table' --views " + good + " -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("bad model name 'My Table'"), std::string::npos) << r.err;
  // no horizontal plane
  sim::SceneDescription s;
  sim::WallSpec w;
  w.from_m = Eigen::Vector2d(2.0, 1.5);
  w.to_m = Eigen::Vector2d(2.0, -1.5);
  s.walls.push_back(w);
  const std::string wall = write_view(s, dir, "wall");
  r = run("learn w --views " + wall + " --transform " + (dir / "wall.pose").string() + " -o " + (dir / "w.pl").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no horizontal plane found"), std::string::npos) << r.err;
  // views of two different pieces: the registration fails
  const std::string chair = write_view(view_scene(sim::FurnitureClass::chair, kChair, 180, 1.6, 2), dir, "c");
  r = run("learn mixed --views " + good + " " + chair + " -o " + (dir / "mixed.pl").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("does not register"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mixed.pl"));
  // usage errors
  r = run("learn t -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("learn t --views " + good + " --transform a b -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 2) << r.err;
  // an output that is an input, or another output, is refused before anything is written (the
  // view was replaced by the model text); -o a directory is refused before learning
  const std::string before = domus::test::read_bytes(good);
  r = run("learn t --views " + good + " " + good + " -o " + (dir / "t.pl").string());  // one view, not two
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is given twice (as views 1 and 2)"), std::string::npos) << r.err;
  // a category of the user's, from --models, before anything is learned
  r = run("learn t --views " + good + " --category stool -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--category stool: no such category model (loaded: bed, centre_table"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("domus learn: view"), std::string::npos) << r.err;  // nothing learned first
  fs::create_directories(dir / "cats");
  std::ofstream(dir / "cats" / "stool.pl") << "model(stool, [kind(category)]).\nmain(stool, top).\n"
      "vertex(stool, top, horizontal, seat, [height(0.6, 0.05), height_dev(0.01, 0.01), area(0.1, 0.05)], [faces(up)]).\n";
  r = run("learn t --views " + good + " --category stool --models " + (dir / "cats").string() + " -o " +
          (dir / "cat" / "t.pl").string() + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(domus::test::read_bytes((dir / "cat" / "t.pl").string()).find("category(stool)"), std::string::npos);
  // re-learning a model of a --models directory into its own file: no warning that it replaces itself
  r = run("learn t --views " + good + " --models " + (dir / "cat").string() + " -o " + (dir / "cat" / "t.pl").string() +
          " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // a device is no model file: as root, `-o /dev/null` replaced the device with a regular file
  r = run("learn t --views " + good + " -o /dev/null -q --force");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o /dev/null exists and is not a regular file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::is_regular_file("/dev/null"));
  // an empty -o file (touch, mktemp) is no model to keep
  std::ofstream(dir / "empty.pl").close();
  r = run("learn t --views " + good + " -o " + (dir / "empty.pl").string() + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("learn t --views " + good + " -o " + good);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is the input --views"), std::string::npos) << r.err;
  EXPECT_EQ(domus::test::read_bytes(good), before);
  r = run("learn t --views " + good + " -o " + (dir / "t.pl").string() + " --save-merged " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
  r = run("learn t --views " + good + " -o " + dir.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  r = run("learn t --views " + good + " --mesh x.ply -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 2) << r.err;
  // a mesh that does not exist
  r = run("learn t --mesh " + (dir / "nope.ply").string() + " -o " + (dir / "t.pl").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  // broken meshes are errors, not crashes: a face index past the vertices (assimp's validation),
  // a NaN vertex (Embree asserts on it), a file cut short (assimp's triangulation asserts on it)
  auto mesh_file = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::vector<std::pair<std::string, std::string>> broken = {
      {mesh_file("oob.ply", head + "0 0 0\n1 0 0\n0 1 0.5\n3 0 1 99999999\n"), "out of range"},
      {mesh_file("nan.ply", head + "0 0 0\n1 0 nan\n0 1 0.5\n3 0 1 2\n"), "not a finite point"},
      // 0.105 m tall: above the 0.1 m size gate, but its top within 2 cm of the floor cut (a
      // mug; every view failed with "no horizontal plane")
      {mesh_file("low.ply", head + "0 0 0\n0.5 0 0\n0 0.5 0.105\n3 0 1 2\n"),
       "its top is not 0.020 m above the extraction's floor cut (floor_cut_m 0.100 m)"},
  };
  {  // the shipped mesh cut after 20,000 bytes (assimp's triangulation asserted on it; then it
     // read the rest as zeros, and learned a wrong model): the PLY body's check names the vertex
    std::ifstream in(std::string(DOMUS_SOURCE_DIR) + "/data/meshes/coffee_table.ply", std::ios::binary);
    std::string bytes(20000, '\0');
    in.read(&bytes[0], static_cast<std::streamsize>(bytes.size()));
    broken.emplace_back(mesh_file("cut.ply", bytes), "cut.ply: PLY vertex 765 holds '-'");
  }
  for (const auto& [path, message] : broken) {
    SCOPED_TRACE(path);
    r = run("learn t --mesh " + path + " --mesh-views 2 -o " + (dir / "t.pl").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

}  // namespace
