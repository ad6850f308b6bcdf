// The domus command, run as a separate process on temporary files: JSON contents, levelling
// options, depth images, error messages and exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "domus/levelling.hpp"
#include "support/cli_run.hpp"
#include "support/synthetic_io.hpp"

using nlohmann::json;
using domus::test::SynthPoint;
using domus::test::TempDir;

namespace {

// A table in the base frame: a 1.0 m (x) by 0.6 m (y) top at 0.75 m centred on (1.8, 0), four
// legs of radius 2.5 cm, on a 2.5 m x 2.5 m floor. Seeded noise of +-1 mm.
std::vector<SynthPoint> table_scene() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.001f, 0.001f);
  std::vector<SynthPoint> pts;
  for (int i = 0; i <= 125; ++i)
    for (int j = 0; j <= 125; ++j) {
      const float x = 0.5f + 0.02f * i, y = -1.25f + 0.02f * j;
      if (std::abs(x - 1.8f) < 0.5f && std::abs(y) < 0.3f) continue;  // under the table: not seen
      pts.push_back({x, y, noise(rng)});
    }
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 60; ++j)
      pts.push_back({1.3f + 0.01f * i, -0.3f + 0.01f * j, 0.75f + noise(rng)});
  const float lx[2] = {1.8f - 0.44f, 1.8f + 0.44f}, ly[2] = {-0.24f, 0.24f};
  for (float cx : lx)
    for (float cy : ly)
      for (int k = 0; k < 74; ++k)
        for (int a = 0; a < 24; ++a) {
          const float ang = float(a) * 2.f * float(M_PI) / 24.f;
          pts.push_back({cx + 0.025f * std::cos(ang), cy + 0.025f * std::sin(ang), 0.005f + 0.01f * k});
        }
  return pts;
}

std::vector<SynthPoint> transformed(const std::vector<SynthPoint>& pts, const Eigen::Matrix4d& T) {
  std::vector<SynthPoint> out = pts;
  for (auto& p : out) {
    const Eigen::Vector4d q = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
    p.x = float(q.x());
    p.y = float(q.y());
    p.z = float(q.z());
  }
  return out;
}

void write_ascii_pcd(const std::string& path, const std::vector<SynthPoint>& pts) {
  domus::test::PcdOptions o;
  o.encoding = domus::test::PcdEncoding::ascii;
  domus::test::write_pcd(path, pts, o);
}

using domus::test::Outcome;
using domus::test::q;
using domus::test::run_domus;

std::vector<json> of_type(const json& j, const std::string& type) {
  std::vector<json> v;
  for (const auto& c : j.at("components"))
    if (c.at("type") == type) v.push_back(c);
  return v;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::access(DOMUS_CLI, X_OK), 0) << DOMUS_CLI << " is missing: build the domus target";
    pts_ = table_scene();
    table_ = dir_.file("table.pcd");
    write_ascii_pcd(table_, pts_);
  }
  TempDir dir_;
  std::vector<SynthPoint> pts_;
  std::string table_;
};

void expect_number_array(const json& a, std::size_t n, const std::string& what) {
  ASSERT_TRUE(a.is_array()) << what;
  ASSERT_EQ(a.size(), n) << what;
  for (const auto& v : a) EXPECT_TRUE(v.is_number()) << what;
}

}  // namespace

TEST_F(Cli, JsonOfTheTableHasEveryKeyAndOneHorizontalAtTableHeight) {
  const Outcome r = run_domus(dir_, "extract " + q(table_) + " --frame base --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);  // throws on anything but one JSON value (+ whitespace)
  ASSERT_TRUE(j.is_object());
  for (const char* k : {"input", "transform", "levelling", "timing_ms", "components"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j.size(), 5u);

  const json& in = j.at("input");
  EXPECT_EQ(in.at("path"), table_);
  EXPECT_EQ(in.at("points"), pts_.size());
  EXPECT_EQ(in.at("valid_points"), pts_.size());
  EXPECT_EQ(in.at("organized"), false);
  EXPECT_EQ(in.at("width"), pts_.size());
  EXPECT_EQ(in.at("height"), 1);

  expect_number_array(j.at("transform"), 16, "transform");
  for (int i = 0; i < 16; ++i) EXPECT_EQ(j["transform"][i].get<double>(), i % 5 == 0 ? 1.0 : 0.0) << i;

  const json& lev = j.at("levelling");
  EXPECT_EQ(lev.at("method"), "identity");
  for (const char* k : {"camera_height_m", "floor_points", "floor_rms_m"}) EXPECT_TRUE(lev.at(k).is_number()) << k;

  const json& t = j.at("timing_ms");
  ASSERT_TRUE(t.contains("total"));
  ASSERT_TRUE(t.contains("levelling"));
  EXPECT_GT(t.size(), 2u) << "one entry per extraction stage";
  double stages = 0;
  for (const auto& [name, ms] : t.items()) {
    ASSERT_TRUE(ms.is_number()) << name;
    EXPECT_GE(ms.get<double>(), 0.0) << name;
    if (name != "total") stages += ms.get<double>();
  }
  EXPECT_GE(t["total"].get<double>() + 0.01, stages * 0.99);

  ASSERT_TRUE(j.at("components").is_array());
  for (const auto& c : j["components"]) {
    for (const char* k : {"id", "type", "points", "height", "height_dev", "area", "center", "z_min", "z_max",
                          "pca_values", "pca_vectors", "footprint", "top_cut", "top_hidden"})
      EXPECT_TRUE(c.contains(k)) << k;
    EXPECT_EQ(c.size(), 14u);
    EXPECT_TRUE(c.at("top_cut").is_boolean());
    EXPECT_TRUE(c.at("top_hidden").is_boolean());
    if (c.at("type") == "horizontal") {
      EXPECT_FALSE(c.at("top_cut").get<bool>());
      EXPECT_FALSE(c.at("top_hidden").get<bool>());
    }
    if (c.at("top_cut").get<bool>()) { EXPECT_TRUE(c.at("top_hidden").get<bool>()); }
    const std::string type = c.at("type");
    const std::string id = c.at("id");
    EXPECT_EQ(id[0], type == "horizontal" ? 'h' : type == "vertical" ? 'v' : 'l') << id;
    expect_number_array(c.at("center"), 3, "center");
    expect_number_array(c.at("pca_values"), 3, "pca_values");
    ASSERT_EQ(c.at("pca_vectors").size(), 3u);
    for (const auto& v : c["pca_vectors"]) expect_number_array(v, 3, "pca_vectors row");
    for (const auto& p : c.at("footprint")) expect_number_array(p, 2, "footprint vertex");
    EXPECT_LE(c["z_min"].get<double>(), c["height"].get<double>());
    EXPECT_LE(c["height"].get<double>(), c["z_max"].get<double>());
  }
  const auto hs = of_type(j, "horizontal");
  ASSERT_EQ(hs.size(), 1u) << j["components"].dump();
  EXPECT_NEAR(hs[0]["height"].get<double>(), 0.75, 0.01);
  EXPECT_EQ(hs[0]["id"], "h0");
  EXPECT_GT(hs[0]["area"].get<double>(), 0.45);  // 0.6 m^2 (occupancy cells may add a rim)
  EXPECT_LT(hs[0]["area"].get<double>(), 0.80);
  EXPECT_NEAR(hs[0]["center"][0].get<double>(), 1.8, 0.02);
  EXPECT_NEAR(hs[0]["center"][1].get<double>(), 0.0, 0.02);
  // The top has 101 x 61 points; a few near the legs may go to the legs, and the legs' own
  // points within the top's height band (their upper 2-3 cm) may join the top's border cells.
  EXPECT_LE(hs[0]["points"].get<int>(), 101 * 61 * 105 / 100);
  EXPECT_GE(hs[0]["points"].get<int>(), 101 * 61 * 9 / 10);
}

TEST_F(Cli, JsonModePrintsExactlyOneObjectOnOneLineAndNothingElse) {
  const Outcome r = run_domus(dir_, "extract " + q(table_) + " --frame base --json");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_EQ(r.out.substr(r.out.size() - 2), "}\n");
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line";
  EXPECT_TRUE(json::parse(r.out).is_object());

  const Outcome indented = run_domus(dir_, "extract " + q(table_) + " --frame base --json --indent 2");
  ASSERT_EQ(indented.code, 0) << indented.err;
  EXPECT_EQ(json::parse(indented.out).at("components"), json::parse(r.out).at("components"));
  EXPECT_NE(indented.out.find("\n  \"input\""), std::string::npos);
}

TEST_F(Cli, TransformFileIsAppliedAndReported) {
  // sensor -> base: a rotation about z by 30 deg then about x by -100 deg, and a shift.
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-100 * M_PI / 180, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  T.block<3, 1>(0, 3) = Eigen::Vector3d(0.2, -0.1, 1.3);
  write_ascii_pcd(dir_.file("sensor.pcd"), transformed(pts_, T.inverse()));
  {
    std::ofstream f(dir_.file("T.txt"));
    f.precision(17);
    for (int i = 0; i < 4; ++i) f << T(i, 0) << " " << T(i, 1) << ", " << T(i, 2) << " " << T(i, 3) << "\n";
  }
  const Outcome r = run_domus(dir_, "extract " + q(dir_.file("sensor.pcd")) + " --transform " + q(dir_.file("T.txt")) +
                                " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["levelling"]["method"], "given");
  EXPECT_NEAR(j["levelling"]["camera_height_m"].get<double>(), 1.3, 1e-6);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(j["transform"][i].get<double>(), T(i / 4, i % 4), 1e-6) << i;
  const auto hs = of_type(j, "horizontal");
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_NEAR(hs[0]["height"].get<double>(), 0.75, 0.01);
  EXPECT_NEAR(hs[0]["center"][0].get<double>(), 1.8, 0.02);
}

TEST_F(Cli, CameraHeightAndPitch) {
  const Eigen::Matrix4d T = domus::transform_from_height_pitch(1.2, 25.0);
  write_ascii_pcd(dir_.file("optical.pcd"), transformed(pts_, T.inverse()));
  const Outcome r = run_domus(dir_, "extract " + q(dir_.file("optical.pcd")) + " --camera-height 1.2 --pitch 25 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["levelling"]["method"], "height_pitch");
  EXPECT_NEAR(j["levelling"]["camera_height_m"].get<double>(), 1.2, 1e-9);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(j["transform"][i].get<double>(), T(i / 4, i % 4), 1e-6) << i;
  const auto hs = of_type(j, "horizontal");
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_NEAR(hs[0]["height"].get<double>(), 0.75, 0.01);
}

TEST_F(Cli, ReadableSummaryWithoutJson) {
  const Outcome r = run_domus(dir_, "extract " + q(table_) + " --frame base");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"input", "levelling   identity", "transform", "timing", "components", "z-range",
                        "h0     horizontal"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  EXPECT_NE(r.out.find(std::to_string(pts_.size()) + " points, " + std::to_string(pts_.size()) + " valid"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("0.750"), std::string::npos) << r.out;
}

// A mesh's vertices are no scan: read, but with a warning pointing to `learn --mesh`.
TEST_F(Cli, AMeshIsReadAsItsVerticesWithAWarning) {
  const std::string mesh = std::string(DOMUS_SOURCE_DIR) + "/data/meshes/coffee_table.ply";
  const Outcome r = run_domus(dir_, "extract " + q(mesh) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("domus: warning: " + mesh + " is a mesh (1484 faces): only its 782 vertices are read"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(json::parse(r.out)["input"]["points"], 782);
  // a point cloud: no warning
  const Outcome t = run_domus(dir_, "extract " + q(table_) + " --frame base --json");
  EXPECT_EQ(t.err, "");
}

TEST_F(Cli, ParamOverridesChangeTheResult) {
  const Outcome defaults = run_domus(dir_, "extract " + q(table_) + " --frame base --json");
  ASSERT_EQ(defaults.code, 0) << defaults.err;
  EXPECT_EQ(of_type(json::parse(defaults.out), "horizontal").size(), 1u);
  // Nothing above 0.5 m is looked at: no table top.
  const Outcome low = run_domus(dir_, "extract " + q(table_) + " --frame base --json --param max_height_m=0.5");
  ASSERT_EQ(low.code, 0) << low.err;
  EXPECT_TRUE(of_type(json::parse(low.out), "horizontal").empty());
  // Options before the positional CLOUD, each --param taking exactly one value; a bool and a
  // count: without density adaptation the top's 6161 points are below 7000.
  const Outcome before = run_domus(dir_, "extract --param adapt_density=false --param min_horizontal_points=7000 " +
                                             q(table_) + " --frame base --json");
  ASSERT_EQ(before.code, 0) << before.err;
  EXPECT_TRUE(of_type(json::parse(before.out), "horizontal").empty());
}

TEST_F(Cli, DepthImageWithIntrinsicsAndEncoding) {
  // A 160x120 image of a plane in front of the camera, every pixel 2000 units. In --frame base
  // the optical z becomes height: one horizontal plane centred on x = y = 0 at 2000 units.
  const std::uint32_t w = 160, h = 120;
  std::vector<std::uint16_t> depth(w * h, 2000);
  depth[0] = 0;  // no reading
  domus::test::write_gray_png(dir_.file("depth.png"), w, h, depth);
  const std::string base = "extract " + q(dir_.file("depth.png")) +
                           " --frame base --fx 125 --fy 125 --cx 79.5 --cy 59.5 --json";
  struct Case {
    std::string options;
    double metres;
  };
  for (const Case& c : {Case{"", 2.0}, Case{" --depth-encoding mm", 2.0}, Case{" --depth-encoding tum", 0.4},
                        Case{" --depth-encoding scale --depth-scale 0.0005", 1.0}}) {
    const Outcome r = run_domus(dir_, base + c.options);
    ASSERT_EQ(r.code, 0) << c.options << "\n" << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["input"]["organized"], true);
    EXPECT_EQ(j["input"]["width"], w);
    EXPECT_EQ(j["input"]["height"], h);
    EXPECT_EQ(j["input"]["points"], w * h);
    EXPECT_EQ(j["input"]["valid_points"], w * h - 1);
    const auto hs = of_type(j, "horizontal");
    ASSERT_EQ(hs.size(), 1u) << c.options << "\n" << r.out;
    EXPECT_NEAR(hs[0]["height"].get<double>(), c.metres, 0.005) << c.options;
    // cx, cy honoured (the defaults 319.5, 239.5 would put the centre metres away).
    EXPECT_NEAR(hs[0]["center"][0].get<double>(), 0.0, 0.02 * c.metres) << c.options;
    EXPECT_NEAR(hs[0]["center"][1].get<double>(), 0.0, 0.02 * c.metres) << c.options;
    // fx, fy honoured: the plane spans (160 / 125) d by (120 / 125) d.
    EXPECT_NEAR(hs[0]["area"].get<double>(), 1.28 * 0.96 * c.metres * c.metres, 0.12 * c.metres * c.metres)
        << c.options;
  }
}

TEST_F(Cli, RenderWritesAPng) {
  const std::string png = dir_.file("table.png");
  const Outcome r = run_domus(dir_, "render " + q(table_) + " --frame base -o " + q(png) + " --view-px 300");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string bytes = domus::test::read_bytes(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t o) {
    return (std::uint32_t(std::uint8_t(bytes[o])) << 24) | (std::uint32_t(std::uint8_t(bytes[o + 1])) << 16) |
           (std::uint32_t(std::uint8_t(bytes[o + 2])) << 8) | std::uint32_t(std::uint8_t(bytes[o + 3]));
  };
  EXPECT_EQ(be32(16), 600u);  // IHDR width
  EXPECT_EQ(be32(20), 300u);  // IHDR height
  EXPECT_NE(r.out.find("h0"), std::string::npos) << r.out;

  const std::string nested = dir_.file("new/dir/t.png");  // missing directories are created
  const Outcome made = run_domus(dir_, "render " + q(table_) + " --frame base -o " + q(nested));
  ASSERT_EQ(made.code, 0) << made.err;
  EXPECT_EQ(domus::test::read_bytes(nested).substr(1, 3), "PNG");

  // -o naming the input cloud (another path to it) is refused: the cloud was turned into a PNG
  const std::string cloud_bytes = domus::test::read_bytes(table_);
  const Outcome self = run_domus(dir_, "render " + q(table_) + " --frame base -o " + q(dir_.file("./table.pcd")));
  EXPECT_EQ(self.code, 2) << self.err;
  EXPECT_NE(self.err.find("is the input CLOUD"), std::string::npos) << self.err;
  const Outcome self2 = run_domus(dir_, "detect " + q(table_) + " --frame base --render " + q(table_));
  EXPECT_EQ(self2.code, 2) << self2.err;
  EXPECT_EQ(domus::test::read_bytes(table_), cloud_bytes);

  const Outcome bad = run_domus(dir_, "render " + q(table_) + " --frame base -o " + q(table_ + "/sub/x.png"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("domus: error: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("x.png"), std::string::npos) << bad.err;
}

// Output that cannot be written (a full disk) is an error, not a silent success. The disk is
// made full by a file-size limit of 0 on the command (SIGXFSZ ignored, so a write fails with
// EFBIG); its stderr goes through a pipe, which the limit does not touch.
TEST_F(Cli, AFullDiskIsAnError) {
  const std::string err = dir_.file("full.err"), script = dir_.file("full.sh");
  {
    std::ofstream(script) << "set -o pipefail\n( trap '' XFSZ; ulimit -f 0; exec '" << DOMUS_CLI << "' extract "
                          << q(table_) << " --frame base --json > " << q(dir_.file("full.json")) << " ) 2>&1 | cat > "
                          << q(err) << "\n";
  }
  const int status = std::system(("bash " + q(script)).c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(domus::test::read_bytes(err).find("cannot write the output"), std::string::npos) << domus::test::read_bytes(err);
}

TEST_F(Cli, InputErrorsExitWithOne) {
  struct Case {
    std::string args, mention;
  };
  domus::test::write_bytes(dir_.file("corrupt.pcd"), "this is not a point cloud\n");
  write_ascii_pcd(dir_.file("zeros.pcd"), std::vector<SynthPoint>(10));  // (0,0,0): no valid point
  {
    std::ofstream(dir_.file("short.txt")) << "1 0 0 0\n0 1 0 0\n";
  }
  const std::vector<Case> cases = {
      {"extract " + q(dir_.file("missing.pcd")), "missing.pcd"},
      {"extract " + q(dir_.file("missing.pcd")) + " --json", "missing.pcd"},
      {"render " + q(dir_.file("missing.pcd")) + " -o " + q(dir_.file("m.png")), "missing.pcd"},
      {"extract " + q(dir_.file("corrupt.pcd")), "corrupt.pcd"},
      {"extract " + q(dir_.file("zeros.pcd")) + " --frame base", "zeros.pcd"},
      {"extract " + q(table_) + " --transform " + q(dir_.file("nope.txt")), "nope.txt"},
      {"extract " + q(table_) + " --transform " + q(dir_.file("short.txt")), "short.txt"},
      {"extract " + q(dir_.file("cloud.xyz")), "cloud.xyz"},
  };
  for (const auto& c : cases) {
    const Outcome r = run_domus(dir_, c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("domus: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
}

TEST_F(Cli, UsageErrorsExitWithTwo) {
  struct Case {
    std::string args, mention;
  };
  const std::string t = q(table_);
  {
    std::ofstream(dir_.file("T.txt")) << "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
  }
  const std::vector<Case> cases = {
      {"", "subcommand"},
      {"frobnicate x.pcd", "frobnicate"},
      {"--frame base", "subcommand"},
      {"extract", "CLOUD"},
      {"extract " + t + " --bogus", "--bogus"},
      {"extract " + t + " --frame sideways", "sideways"},
      {"extract " + t + " --pitch 10", "--camera-height"},
      {"extract " + t + " --camera-height abc", "abc"},
      {"extract " + t + " --camera-height -1", "--camera-height"},
      {"extract " + t + " --camera-height 1 --pitch 100", "--pitch"},
      {"extract " + t + " --transform " + q(dir_.file("T.txt")) + " --camera-height 1", "--transform"},
      {"extract " + t + " --param nosuch=1", "nosuch"},
      {"extract " + t + " --param cell_m=abc", "cell_m"},
      {"extract " + t + " --param cluster_gap_cells=1.5", "cluster_gap_cells"},
      {"extract " + t + " --param min_leg_points=-3", "min_leg_points"},
      {"extract " + t + " --param keep_indices=maybe", "keep_indices"},
      {"extract " + t + " --param cell_m", "cell_m"},
      {"extract " + t + " --param cell_m=-0.5", "cell_m"},
      {"extract " + t + " --param floor_cut=0.1", "floor_cut"},  // C++ names only
      {"extract " + t + " --param max_samples=-5", "max_samples"},
      {"extract x.png --fx 0", "depth image parameter --fx must be a focal length in [1, 1e6] [pixels], got 0"},
      {"extract x.png --max-depth -1", "depth image parameter --max-depth must be > 0 [m]"},
      {"extract x.png --depth-scale 0", "depth image parameter --depth-scale must be a finite scale"},
      {"extract x.png --depth-encoding furlongs", "furlongs"},
      {"extract x.png --depth-encoding scale", "--depth-scale"},
      {"render " + t, "--output"},
      {"render " + t + " -o x.png --view-px 5", "--view-px"},
      // empty values (an unset shell variable) and hexadecimal numbers are refused: `--pitch ''`
      // was dropped silently, 0x10 read as 16, `--transform ''` estimated the levelling
      {"extract " + t + " --camera-height 1.3 --pitch ''", "--pitch: an empty value"},
      {"extract " + t + " --camera-height '' --pitch 10", "--camera-height: an empty value"},
      {"extract " + t + " --camera-height 0x1", "not a decimal number"},
      {"extract " + t + " --transform ''", "--transform: an empty value"},
      {"extract ''", "CLOUD: an empty value"},
      {"extract " + t + " --camera-height 50", "(0, 10] m"},  // the core's bound, not 100 m
      {"extract " + t + " --max-depth nan", "'nan' is not a finite number"},  // NaN passed every range
      {"detect " + t + " --candidate-threshold nan", "--candidate-threshold: 'nan' is not a finite number"},
      {"extract " + t + " --indent 2", "--indent requires --json"},  // it was ignored
  };
  for (const auto& c : cases) {
    const Outcome r = run_domus(dir_, c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("domus: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
}

TEST_F(Cli, HelpAndVersion) {
  const Outcome v = run_domus(dir_, "--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("domus ", 0), 0u) << v.out;
  for (const std::string args : {"--help", "extract --help", "render --help"}) {
    const Outcome r = run_domus(dir_, args);
    EXPECT_EQ(r.code, 0) << args;
    EXPECT_NE(r.out.find("Usage: domus"), std::string::npos) << args << "\n" << r.out;
  }
  const Outcome e = run_domus(dir_, "extract --help");
  for (const char* s : {"--frame", "--transform", "--camera-height", "--pitch", "--json", "--param", "--fx",
                        "--depth-encoding", "--depth-scale", "min_horizontal_points", "leg_max_radius_m"})
    EXPECT_NE(e.out.find(s), std::string::npos) << s;
  const Outcome rh = run_domus(dir_, "render --help");
  EXPECT_NE(rh.out.find("--output"), std::string::npos);
  const Outcome top = run_domus(dir_, "--help");
  EXPECT_NE(top.out.find("extract"), std::string::npos);
  EXPECT_NE(top.out.find("render"), std::string::npos);
}

// Every field of ExtractionParams and LevellingParams (read from the headers; not the enum
// LevellingParams::frame, which is --frame) can be set with --param, by its C++ name.
TEST_F(Cli, EveryParameterCanBeSet) {
  std::string args;
  int n = 0;
  for (const char* header : {"extraction.hpp", "levelling.hpp"}) {
    std::ifstream f(std::string(DOMUS_SOURCE_DIR) + "/foreign/include/domus/" + header);
    ASSERT_TRUE(f) << header << " not found";
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    const std::string head = std::string(header) == "extraction.hpp" ? "struct ExtractionParams {"
                                                                      : "struct LevellingParams {";
    const auto begin = text.find(head);
    ASSERT_NE(begin, std::string::npos) << head;
    const auto end = text.find("\n};", begin);
    const std::string body = text.substr(begin, end - begin);
    const std::regex field(R"(\n\s*(double|int|std::size_t|bool)\s+(\w+)\s*=\s*([^;]+);)");
    for (std::sregex_iterator it(body.begin(), body.end(), field), stop; it != stop; ++it, ++n) {
      std::string value = (*it)[3];
      value.erase(std::remove(value.begin(), value.end(), ' '), value.end());
      args += " --param " + std::string((*it)[2]) + "=" + value;  // each at its default
    }
  }
  ASSERT_GE(n, 37) << "parsed too few fields of ExtractionParams and LevellingParams";
  const Outcome r = run_domus(dir_, "extract " + q(table_) + " --frame base --json" + args);
  ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
  EXPECT_EQ(of_type(json::parse(r.out), "horizontal").size(), 1u);
}

// A levelling parameter set with --param reaches the levelling: out of its range, the floor
// estimation rejects it (a processing error, exit code 1, naming the parameter).
TEST_F(Cli, LevellingParameterReachesTheLevelling) {
  // Out of range: a usage error, checked before the file is read (like extraction parameters).
  const Outcome bad = run_domus(dir_, "extract " + q(table_) + " --frame zup --param max_samples=50");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("max_samples"), std::string::npos) << bad.err;
  // In range, and it reaches the levelling: a floor needing 99 % of the samples is not found.
  const Outcome strict =
      run_domus(dir_, "extract " + q(table_) + " --frame zup --param min_floor_fraction=0.99");
  EXPECT_EQ(strict.code, 1) << strict.err;
  EXPECT_NE(strict.err.find("no floor"), std::string::npos) << strict.err;
  const Outcome ok = run_domus(dir_, "extract " + q(table_) + " --frame zup --json --param max_samples=5000");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(of_type(json::parse(ok.out), "horizontal").size(), 1u);
}
