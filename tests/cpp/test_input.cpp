// Input stage: PCD / PLY point clouds and 16-bit depth PNGs into domus::Cloud.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "support/synthetic_io.hpp"

namespace {

using domus::Cloud;
using domus::DepthEncoding;
using domus::DepthImageParams;
using domus::Error;
using domus::ErrorKind;
using domus::load_cloud;
using domus::load_depth_png;
using domus::test::PcdEncoding;
using domus::test::PcdOptions;
using domus::test::PlyOptions;
using domus::test::SynthPoint;
using domus::test::TempDir;

const float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string source_file(const std::string& rel) { return std::string(DOMUS_SOURCE_DIR) + "/" + rel; }
std::string shared_file(const std::string& rel) {
  return std::string(DOMUS_SHARED_DIR) + "/data/real/" + rel;
}
bool exists(const std::string& p) { return std::filesystem::exists(p); }

// Runs f, expects a domus::Error of `kind`; returns it for further checks.
Error expect_error(const std::function<void()>& f, ErrorKind kind) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(kind)) << "message: " << e.what();
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected domus::Error, got std::exception: " << e.what();
    return Error(ErrorKind::internal, e.what());
  }
  ADD_FAILURE() << "expected domus::Error, nothing was thrown";
  return Error(ErrorKind::internal, "nothing thrown");
}

Error expect_cloud_error(const std::string& path, ErrorKind kind) {
  Error e = expect_error([&] { (void)load_cloud(path); }, kind);
  EXPECT_EQ(e.culprit(), path);
  // Messages name the file first: "<path>: <what is wrong>".
  EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  return e;
}

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

// Seeded random points, all valid, with distinct colours and labels.
std::vector<SynthPoint> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-3.f, 3.f);
  std::uniform_int_distribution<std::uint32_t> colour(0, 0xFFFFFF);
  std::vector<SynthPoint> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].x = pos(rng);
    pts[i].y = pos(rng);
    pts[i].z = pos(rng) + 4.f;
    pts[i].rgb = colour(rng);
    pts[i].label = static_cast<std::uint32_t>(i % 7 + 1);
  }
  return pts;
}

void expect_same_points(const Cloud& c, const std::vector<SynthPoint>& pts, bool rgb, bool label) {
  ASSERT_EQ(c.size(), pts.size());
  EXPECT_EQ(c.has_rgb(), rgb);
  EXPECT_EQ(c.has_label(), label);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(c.xyz[i].x(), pts[i].x) << "point " << i;
    ASSERT_EQ(c.xyz[i].y(), pts[i].y) << "point " << i;
    ASSERT_EQ(c.xyz[i].z(), pts[i].z) << "point " << i;
    if (rgb) {
      ASSERT_EQ(c.rgb[i], pts[i].rgb) << "point " << i;
    }
    if (label) {
      ASSERT_EQ(c.label[i], pts[i].label) << "point " << i;
    }
  }
}

// ----------------------------------------------------------------------------- PCD, synthetic

struct PcdCase {
  PcdEncoding encoding;
  bool rgb;
  bool rgb_as_float;
  bool label;
  bool padding;
};

std::string case_name(const testing::TestParamInfo<PcdCase>& info) {
  const PcdCase& c = info.param;
  std::string s = c.encoding == PcdEncoding::ascii    ? "ascii"
                  : c.encoding == PcdEncoding::binary ? "binary"
                                                      : "compressed";
  if (c.rgb) s += c.rgb_as_float ? "_rgbfloat" : "_rgbuint";
  if (c.label) s += "_label";
  if (c.padding) s += "_padded";
  return s;
}

class PcdRoundTrip : public testing::TestWithParam<PcdCase> {};

TEST_P(PcdRoundTrip, UnorganizedPointsRgbAndLabelsComeBackExactly) {
  const PcdCase& pc = GetParam();
  TempDir dir;
  const auto pts = random_points(1500, 42);
  PcdOptions opt;
  opt.encoding = pc.encoding;
  opt.rgb = pc.rgb;
  opt.rgb_as_float = pc.rgb_as_float;
  opt.label = pc.label;
  opt.padding = pc.padding;
  const std::string path = dir.file("cloud.pcd");
  domus::test::write_pcd(path, pts, opt);
  const Cloud c = load_cloud(path);
  EXPECT_FALSE(c.organized());
  EXPECT_EQ(c.width, 1500u);
  EXPECT_EQ(c.height, 1u);
  EXPECT_EQ(c.source, path);
  expect_same_points(c, pts, pc.rgb, pc.label);
}

INSTANTIATE_TEST_SUITE_P(
    AllEncodings, PcdRoundTrip,
    testing::Values(PcdCase{PcdEncoding::ascii, false, false, false, false},
                    PcdCase{PcdEncoding::ascii, true, true, true, false},
                    PcdCase{PcdEncoding::ascii, true, false, false, true},
                    PcdCase{PcdEncoding::binary, false, false, false, false},
                    PcdCase{PcdEncoding::binary, true, true, false, false},
                    PcdCase{PcdEncoding::binary, true, false, true, true},
                    PcdCase{PcdEncoding::binary_compressed, false, false, false, false},
                    PcdCase{PcdEncoding::binary_compressed, true, true, true, false},
                    PcdCase{PcdEncoding::binary_compressed, true, false, true, true}),
    case_name);

TEST(LzfFixture, CompressesRepetitiveDataWithBackReferences) {
  // The synthetic binary_compressed files must really exercise LZF back-references.
  std::string s;
  for (int i = 0; i < 1000; ++i) s += "abcdefgh";
  const std::string z = domus::test::lzf_compress(s);
  EXPECT_LT(z.size(), s.size() / 10);
}

class PcdOrganized : public testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdOrganized, KeepsGridAndInvalidPointsAsNaN) {
  TempDir dir;
  const std::uint32_t w = 16, h = 12;
  auto pts = random_points(w * h, 7);
  std::size_t holes = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i % 5 == 0) {  // NaN hole
      pts[i].x = pts[i].y = pts[i].z = kNaN;
      ++holes;
    } else if (i % 11 == 3) {  // "no return" written as 0,0,0
      pts[i].x = pts[i].y = pts[i].z = 0.f;
      ++holes;
    }
  }
  PcdOptions opt;
  opt.encoding = GetParam();
  opt.rgb = true;
  opt.width = w;
  opt.height = h;
  const std::string path = dir.file("organized.pcd");
  domus::test::write_pcd(path, pts, opt);
  const Cloud c = load_cloud(path);
  ASSERT_TRUE(c.organized());
  EXPECT_EQ(c.width, w);
  EXPECT_EQ(c.height, h);
  ASSERT_EQ(c.size(), std::size_t(w) * h);
  ASSERT_EQ(c.rgb.size(), c.size());
  EXPECT_EQ(c.count_valid(), pts.size() - holes);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool hole = (i % 5 == 0) || (i % 11 == 3);
    if (hole) {
      EXPECT_TRUE(std::isnan(c.xyz[i].x()) && std::isnan(c.xyz[i].y()) && std::isnan(c.xyz[i].z()))
          << "point " << i << " should be NaN";
    } else {
      EXPECT_EQ(c.xyz[i].x(), pts[i].x) << i;
      EXPECT_EQ(c.xyz[i].z(), pts[i].z) << i;
    }
    EXPECT_EQ(c.rgb[i], pts[i].rgb) << i;  // colour kept even for holes (grid aligned)
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdOrganized,
                         testing::Values(PcdEncoding::ascii, PcdEncoding::binary,
                                         PcdEncoding::binary_compressed));

TEST(PcdUnorganized, DropsNaNAndZeroPointsKeepingColoursAndLabelsAligned) {
  TempDir dir;
  auto pts = random_points(300, 3);
  std::vector<SynthPoint> expected;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i % 4 == 1) pts[i].y = kNaN;                              // partly NaN
    else if (i % 9 == 2) pts[i].x = pts[i].y = pts[i].z = 0.f;    // 0,0,0
    else if (i % 13 == 5) pts[i].z = std::numeric_limits<float>::infinity();
    else expected.push_back(pts[i]);
  }
  for (PcdEncoding enc : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    if (enc == PcdEncoding::ascii) continue;  // "inf" is not in PCL's ascii vocabulary
    PcdOptions opt;
    opt.encoding = enc;
    opt.rgb = true;
    opt.label = true;
    const std::string path = dir.file("u.pcd");
    domus::test::write_pcd(path, pts, opt);
    const Cloud c = load_cloud(path);
    EXPECT_FALSE(c.organized());
    EXPECT_EQ(c.width, expected.size());
    EXPECT_EQ(c.count_valid(), c.size());
    expect_same_points(c, expected, true, true);
  }
}

TEST(PcdUnorganized, AsciiNaNPointsAreDropped) {
  TempDir dir;
  auto pts = random_points(50, 9);
  std::vector<SynthPoint> expected;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i % 3 == 0) pts[i].x = pts[i].y = pts[i].z = kNaN;
    else expected.push_back(pts[i]);
  }
  PcdOptions opt;
  opt.encoding = PcdEncoding::ascii;
  const std::string path = dir.file("nan.pcd");
  domus::test::write_pcd(path, pts, opt);
  const Cloud c = load_cloud(path);
  expect_same_points(c, expected, false, false);
}

TEST(PcdExtension, IsCaseInsensitive) {
  TempDir dir;
  const auto pts = random_points(20, 1);
  const std::string path = dir.file("UPPER.PcD");
  domus::test::write_pcd(path, pts, PcdOptions{});
  EXPECT_EQ(load_cloud(path).size(), 20u);
}

TEST(PcdDoubles, DoublePrecisionXyzIsRead) {
  TempDir dir;
  std::string s =
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1.5 -2.25 3\n0.125 4 5.5\n";
  domus::test::write_bytes(dir.file("d.pcd"), s);
  const Cloud c = load_cloud(dir.file("d.pcd"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(1.5f, -2.25f, 3.f));
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(0.125f, 4.f, 5.5f));
}

// ----------------------------------------------------------------------------- PCD, errors

TEST(PcdErrors, MissingFileIsExistenceError) {
  TempDir dir;
  const std::string path = dir.file("nope.pcd");
  const Error e = expect_cloud_error(path, ErrorKind::existence);
  EXPECT_TRUE(contains(e.what(), "no such file")) << e.what();
  expect_error([&] { (void)load_cloud(""); }, ErrorKind::existence);
}

TEST(PcdErrors, UnknownExtensionIsFormatError) {
  TempDir dir;
  for (const char* name : {"cloud.xyz", "cloud", "cloud.pcd.bak", "cloud.obj"}) {
    const std::string path = dir.file(name);
    domus::test::write_pcd(path, random_points(5, 2), PcdOptions{});
    const Error e = expect_cloud_error(path, ErrorKind::format);
    EXPECT_TRUE(contains(e.what(), ".pcd or .ply")) << e.what();
  }
}

TEST(PcdErrors, DirectoryIsFormatError) {
  TempDir dir;
  const std::string path = dir.file("folder.pcd");
  std::filesystem::create_directory(path);
  expect_cloud_error(path, ErrorKind::format);
}

TEST(PcdErrors, UnreadableFileIsPermissionError) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root: file permissions are not enforced";
  TempDir dir;
  const std::string path = dir.file("secret.pcd");
  domus::test::write_pcd(path, random_points(5, 2), PcdOptions{});
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  expect_cloud_error(path, ErrorKind::permission);
}

TEST(PcdErrors, GarbageFilesAreFormatErrors) {
  TempDir dir;
  std::mt19937 rng(1234);
  std::string noise(4096, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xff);
  const std::vector<std::string> garbage = {
      noise,
      "hello world, this is not a point cloud\n",
      "",
      "\n\n\n",
      "# only a comment\n",
      "VERSION 0.7\nFIELDS x y z\n",                                       // header cut short
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA xml\n",
      "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n1 2 3\n1 2 3\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n4 5 6\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\nfoo bar baz\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nGARBAGE\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE U U U\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 2 3\n",
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 99999999999\nDATA binary\n",
  };
  for (std::size_t i = 0; i < garbage.size(); ++i) {
    SCOPED_TRACE("garbage case " + std::to_string(i));
    const std::string path = dir.file("garbage" + std::to_string(i) + ".pcd");
    domus::test::write_bytes(path, garbage[i]);
    expect_cloud_error(path, ErrorKind::format);
  }
}

TEST(PcdErrors, MissingXyzFieldIsFormatError) {
  TempDir dir;
  const std::string path = dir.file("noz.pcd");
  domus::test::write_bytes(path,
                           "VERSION 0.7\nFIELDS x y rgb\nSIZE 4 4 4\nTYPE F F U\nCOUNT 1 1 1\n"
                           "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  const Error e = expect_cloud_error(path, ErrorKind::format);
  EXPECT_TRUE(contains(e.what(), "'z'")) << e.what();
}

TEST(PcdErrors, ZeroPointsIsEmptyError) {
  TempDir dir;
  for (PcdEncoding enc : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    PcdOptions opt;
    opt.encoding = enc;
    const std::string path = dir.file("zero.pcd");
    domus::test::write_pcd(path, {}, opt);
    const Error e = expect_cloud_error(path, ErrorKind::empty);
    EXPECT_TRUE(contains(e.what(), "zero points")) << e.what();
  }
}

TEST(PcdErrors, AllPointsInvalidIsEmptyError) {
  TempDir dir;
  auto pts = random_points(40, 5);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i % 2) pts[i].x = pts[i].y = pts[i].z = kNaN;
    else pts[i].x = pts[i].y = pts[i].z = 0.f;
  }
  for (std::uint32_t h : {1u, 4u}) {
    PcdOptions opt;
    opt.height = h;
    opt.width = static_cast<std::uint32_t>(pts.size() / h);
    const std::string path = dir.file("invalid.pcd");
    domus::test::write_pcd(path, pts, opt);
    expect_cloud_error(path, ErrorKind::empty);
  }
}

class PcdTruncated : public testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdTruncated, IsFormatErrorAtEveryCut) {
  TempDir dir;
  PcdOptions opt;
  opt.encoding = GetParam();
  opt.rgb = true;
  const std::string full = domus::test::pcd_bytes(random_points(200, 11), opt);
  const std::size_t header_end = full.find("DATA");
  ASSERT_NE(header_end, std::string::npos);
  // Cuts inside the header, right after it, inside the data, and one byte short.
  for (std::size_t cut : {header_end / 2, header_end + 3, full.find('\n', header_end) + 1,
                          full.find('\n', header_end) + 5, full.size() / 2, full.size() - 20,
                          full.size() - 1}) {
    if (GetParam() == PcdEncoding::ascii && cut == full.size() - 1) continue;  // only the '\n'
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(full.size()));
    const std::string path = dir.file("cut.pcd");
    domus::test::write_bytes(path, full.substr(0, cut));
    expect_cloud_error(path, ErrorKind::format);
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdTruncated,
                         testing::Values(PcdEncoding::ascii, PcdEncoding::binary,
                                         PcdEncoding::binary_compressed));

TEST(PcdErrors, CorruptCompressedPayloadIsFormatError) {
  TempDir dir;
  PcdOptions opt;
  opt.encoding = PcdEncoding::binary_compressed;
  std::string bytes = domus::test::pcd_bytes(random_points(200, 13), opt);
  const std::size_t data = bytes.find('\n', bytes.find("DATA")) + 1;
  // A back-reference pointing before the start of the output is invalid LZF.
  bytes[data + 8] = static_cast<char>(0xE0 | 0x1F);
  bytes[data + 9] = static_cast<char>(0x10);
  bytes[data + 10] = static_cast<char>(0xFF);
  const std::string path = dir.file("corrupt.pcd");
  domus::test::write_bytes(path, bytes);
  expect_cloud_error(path, ErrorKind::format);
  // Wrong uncompressed size word.
  std::string bytes2 = domus::test::pcd_bytes(random_points(200, 13), opt);
  bytes2[data + 4] = static_cast<char>(bytes2[data + 4] + 1);
  domus::test::write_bytes(path, bytes2);
  expect_cloud_error(path, ErrorKind::format);
}

// ----------------------------------------------------------------------------- PLY

struct PlyCase {
  bool binary, color, double_xyz, faces;
};

class PlyRoundTrip : public testing::TestWithParam<PlyCase> {};

TEST_P(PlyRoundTrip, VerticesAndColoursComeBack) {
  const PlyCase& pc = GetParam();
  TempDir dir;
  const auto pts = random_points(400, 21);
  PlyOptions opt;
  opt.binary = pc.binary;
  opt.color = pc.color;
  opt.double_xyz = pc.double_xyz;
  opt.faces = pc.faces;
  const std::string path = dir.file(pc.binary ? "mesh.PLY" : "mesh.ply");
  domus::test::write_ply(path, pts, opt);
  const Cloud c = load_cloud(path);
  EXPECT_FALSE(c.organized());
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.mesh_faces, pc.faces ? 1u : 0u);  // write_ply's mesh has one face
  expect_same_points(c, pts, pc.color, false);
}

INSTANTIATE_TEST_SUITE_P(Variants, PlyRoundTrip,
                         testing::Values(PlyCase{false, false, false, false},
                                         PlyCase{false, true, false, true},
                                         PlyCase{false, true, true, false},
                                         PlyCase{true, false, false, false},
                                         PlyCase{true, true, false, true},
                                         PlyCase{true, true, true, false}));

TEST(PlyErrors, ZeroVerticesIsEmptyError) {
  TempDir dir;
  const std::string path = dir.file("zero.ply");
  {
    std::ofstream f(path);
    f << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
  }
  const Error e = expect_cloud_error(path, ErrorKind::empty);
  EXPECT_TRUE(contains(e.what(), "zero vertices")) << e.what();
}

TEST(PlyErrors, CorruptFilesAreFormatErrors) {
  TempDir dir;
  PlyOptions bin;
  bin.binary = true;
  bin.color = true;
  domus::test::write_ply(dir.file("good.ply"), random_points(100, 4), bin);
  const std::string good = domus::test::read_bytes(dir.file("good.ply"));
  PlyOptions asc;
  domus::test::write_ply(dir.file("good_ascii.ply"), random_points(100, 4), asc);
  const std::string good_ascii = domus::test::read_bytes(dir.file("good_ascii.ply"));
  std::mt19937 rng(77);
  std::string noise(2048, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xff);
  const std::vector<std::string> bad = {
      noise,
      "",
      "ply\n",
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\n",  // no end_header
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n3 0 1 2\n",  // no vertices
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n1 2\n",  // no z
      "ply\nformat xml 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n",
      good.substr(0, good.size() / 2),                  // truncated binary
      good.substr(0, good.size() - 1),                  // one byte short
      good_ascii.substr(0, good_ascii.size() / 2),      // truncated ascii
      good_ascii.substr(0, good_ascii.rfind('\n', good_ascii.size() - 2) + 1),  // last vertex cut
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 five 6\n",  // not a number
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5\n",  // short line
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty list uchar int idx\nend_header\n1 2 3 0\n1 2 4 1 5\n",  // per-vertex list (PCL aborts)
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE("bad PLY case " + std::to_string(i));
    const std::string path = dir.file("bad" + std::to_string(i) + ".ply");
    domus::test::write_bytes(path, bad[i]);
    expect_cloud_error(path, ErrorKind::format);
  }
}

// ----------------------------------------------------------------------------- depth PNG

DepthImageParams params(DepthEncoding enc, double fx = 500.0, double fy = 400.0, double cx = 2.0,
                        double cy = 1.5) {
  DepthImageParams p;
  p.fx = fx;
  p.fy = fy;
  p.cx = cx;
  p.cy = cy;
  p.encoding = enc;
  return p;
}

// Writes a 5x4 image whose value at (u,v) is value(u,v).
std::string write_depth(const TempDir& dir, const std::string& name,
                        const std::function<std::uint16_t(int, int)>& value, int bit_depth = 16) {
  std::vector<std::uint16_t> vals(5 * 4);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) vals[v * 5 + u] = value(u, v);
  const std::string path = dir.file(name);
  domus::test::write_gray_png(path, 5, 4, vals, bit_depth);
  return path;
}

void expect_backprojected(const Cloud& c, int u, int v, double z, const DepthImageParams& p) {
  const Eigen::Vector3f& q = c.xyz[v * c.width + u];
  EXPECT_NEAR(q.z(), z, 1e-6) << "pixel " << u << "," << v;
  EXPECT_NEAR(q.x(), (u - p.cx) * z / p.fx, 1e-6) << "pixel " << u << "," << v;
  EXPECT_NEAR(q.y(), (v - p.cy) * z / p.fy, 1e-6) << "pixel " << u << "," << v;
}

TEST(DepthPng, MillimetresBackProjectWithPinhole) {
  TempDir dir;
  // value = 1000 + 100*u + 10*v mm; pixel (0,0) = 0 (no depth).
  const std::string path = write_depth(dir, "mm.png", [](int u, int v) {
    return static_cast<std::uint16_t>((u == 0 && v == 0) ? 0 : 1000 + 100 * u + 10 * v);
  });
  const auto p = params(DepthEncoding::millimetres);
  const Cloud c = load_depth_png(path, p);
  ASSERT_TRUE(c.organized());
  EXPECT_EQ(c.width, 5u);
  EXPECT_EQ(c.height, 4u);
  EXPECT_EQ(c.source, path);
  EXPECT_FALSE(c.has_rgb());
  EXPECT_EQ(c.count_valid(), 19u);
  EXPECT_TRUE(std::isnan(c.xyz[0].z()));
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u)
      if (u || v) expect_backprojected(c, u, v, (1000 + 100 * u + 10 * v) / 1000.0, p);
  // Hand-checked pixel: (4,3) = 1430 mm -> x = (4-2)*1.43/500, y = (3-1.5)*1.43/400.
  EXPECT_NEAR(c.xyz[3 * 5 + 4].x(), 0.00572, 1e-7);
  EXPECT_NEAR(c.xyz[3 * 5 + 4].y(), 0.0053625, 1e-7);
}

TEST(DepthPng, TumDividesBy5000) {
  TempDir dir;
  const std::string path =
      write_depth(dir, "tum.png", [](int u, int v) { return static_cast<std::uint16_t>(5000 + 500 * u + 50 * v); });
  const auto p = params(DepthEncoding::tum);
  const Cloud c = load_depth_png(path, p);
  EXPECT_EQ(c.count_valid(), 20u);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) expect_backprojected(c, u, v, (5000 + 500 * u + 50 * v) / 5000.0, p);
  EXPECT_NEAR(c.xyz[0].z(), 1.0, 1e-7);
}

TEST(DepthPng, SunRotatesRightByThreeBits) {
  TempDir dir;
  // SUN RGB-D stores d rotated left by 3 bits: stored = (d << 3) | (d >> 13).
  auto stored = [](std::uint16_t d) {
    return static_cast<std::uint16_t>(((d << 3) | (d >> 13)) & 0xFFFF);
  };
  const std::string path = write_depth(dir, "sun.png", [&](int u, int v) {
    return stored(static_cast<std::uint16_t>(1100 + 900 * u + 37 * v));  // 1.1 .. 4.8 m
  });
  const auto p = params(DepthEncoding::sun);
  const Cloud c = load_depth_png(path, p);
  EXPECT_EQ(c.count_valid(), 20u);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) expect_backprojected(c, u, v, (1100 + 900 * u + 37 * v) / 1000.0, p);
  // Concrete value: stored 0x2260 is d = 0x044C = 1100 mm.
  EXPECT_EQ(stored(1100), 0x2260);
}

TEST(DepthPng, ScaleAndMaxDepthCut) {
  TempDir dir;
  const std::string path =
      write_depth(dir, "scale.png", [](int u, int v) { return static_cast<std::uint16_t>(10 * (u + 5 * v)); });
  auto p = params(DepthEncoding::scale);
  p.depth_scale_m = 0.01;  // 1 unit = 1 cm -> depth = (u + 5v) * 0.1 m, 0 .. 1.9 m
  p.max_depth_m = 1.0;
  const Cloud c = load_depth_png(path, p);
  // Valid: 0 < (u+5v)*0.1 <= 1.0 -> u+5v in 1..10 -> 10 pixels.
  EXPECT_EQ(c.count_valid(), 10u);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) {
      const int k = u + 5 * v;
      if (k >= 1 && k <= 10)
        expect_backprojected(c, u, v, k * 0.1, p);
      else
        EXPECT_TRUE(std::isnan(c.xyz[v * 5 + u].z())) << u << "," << v;
    }
}

TEST(DepthPng, InterlacedPngIsDecodedLikeAPlainOne) {
  TempDir dir;
  const std::uint32_t w = 37, h = 23;  // odd sizes exercise every Adam7 pass
  std::vector<std::uint16_t> vals(w * h);
  for (std::uint32_t i = 0; i < vals.size(); ++i) vals[i] = static_cast<std::uint16_t>(500 + 7 * i);
  domus::test::write_gray_png(dir.file("plain.png"), w, h, vals, 16, false);
  domus::test::write_gray_png(dir.file("adam7.png"), w, h, vals, 16, true);
  ASSERT_NE(domus::test::read_bytes(dir.file("plain.png")), domus::test::read_bytes(dir.file("adam7.png")));
  const auto p = params(DepthEncoding::millimetres, 500, 400, 18, 11);  // the image's centre
  const Cloud c = load_depth_png(dir.file("adam7.png"), p);
  ASSERT_EQ(c.width, w);
  ASSERT_EQ(c.height, h);
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u)
      ASSERT_NEAR(c.xyz[v * w + u].z(), vals[v * w + u] / 1000.0, 1e-6) << u << "," << v;
}

TEST(DepthPng, SingleRowImageGivesUnorganizedValidPoints) {
  TempDir dir;
  domus::test::write_gray_png(dir.file("row.png"), 6, 1, {0, 1000, 0, 2000, 3000, 0});
  const auto p = params(DepthEncoding::millimetres);
  const Cloud c = load_depth_png(dir.file("row.png"), p);
  EXPECT_FALSE(c.organized());
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.width, 3u);
  EXPECT_NEAR(c.xyz[0].z(), 1.0, 1e-7);
  EXPECT_NEAR(c.xyz[0].x(), (1 - 2.0) * 1.0 / 500.0, 1e-7);
  EXPECT_NEAR(c.xyz[2].z(), 3.0, 1e-7);
  EXPECT_NEAR(c.xyz[2].x(), (4 - 2.0) * 3.0 / 500.0, 1e-7);
}

TEST(DepthPng, IntrinsicsOfAnotherImageSizeAreADomainError) {
  TempDir dir;
  const std::string path = write_depth(dir, "small.png", [](int, int) { return 1000; });
  // the defaults (cx 319.5, cy 239.5: a 640 x 480 Kinect's) on a 5 x 4 image
  Error e = expect_error([&] { (void)load_depth_png(path, DepthImageParams{}); }, ErrorKind::domain);
  EXPECT_EQ(e.culprit(), "cx");
  EXPECT_TRUE(contains(e.what(), "5 x 4 image")) << e.what();
  EXPECT_TRUE(contains(e.what(), "640 x 480")) << e.what();
  // cy alone off: its own culprit; within a quarter of the size of the centre (2, 1.5): read
  e = expect_error([&] { (void)load_depth_png(path, params(DepthEncoding::millimetres, 500, 400, 2.0, 3.0)); },
                   ErrorKind::domain);
  EXPECT_EQ(e.culprit(), "cy");
  EXPECT_EQ(load_depth_png(path, params(DepthEncoding::millimetres, 500, 400, 3.2, 0.6)).count_valid(), 20u);
}

TEST(DepthPng, EightBitIsFormatErrorSayingSixteen) {
  TempDir dir;
  const std::string path = write_depth(dir, "eight.png", [](int, int) { return 100; }, 8);
  Error e = expect_error([&] { (void)load_depth_png(path, DepthImageParams{}); }, ErrorKind::format);
  EXPECT_TRUE(contains(e.what(), "16-bit")) << e.what();
  EXPECT_EQ(e.culprit(), path);
}

TEST(DepthPng, ColourPngIsFormatErrorSayingSingleChannel) {
  TempDir dir;
  const std::string path = dir.file("rgb16.png");
  domus::test::write_rgb16_png(path, 4, 3, 1000);
  Error e = expect_error([&] { (void)load_depth_png(path, DepthImageParams{}); }, ErrorKind::format);
  EXPECT_TRUE(contains(e.what(), "single-channel")) << e.what();
}

TEST(DepthPng, BrokenFilesAreErrors) {
  TempDir dir;
  const std::string good = write_depth(dir, "good.png", [](int u, int) { return 1000 + u; });
  const std::string bytes = domus::test::read_bytes(good);
  domus::test::write_bytes(dir.file("trunc.png"), bytes.substr(0, bytes.size() / 2));
  domus::test::write_bytes(dir.file("text.png"), "not a png at all\n");
  domus::test::write_bytes(dir.file("empty.png"), "");
  std::string flipped = bytes;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x5a);  // damages IDAT -> CRC / zlib error
  domus::test::write_bytes(dir.file("flipped.png"), flipped);
  for (const char* name : {"trunc.png", "text.png", "empty.png", "flipped.png"}) {
    SCOPED_TRACE(name);
    expect_error([&] { (void)load_depth_png(dir.file(name), DepthImageParams{}); }, ErrorKind::format);
  }
  expect_error([&] { (void)load_depth_png(dir.file("missing.png"), DepthImageParams{}); },
               ErrorKind::existence);
  // All zero -> no valid point.
  const std::string zeros = write_depth(dir, "zeros.png", [](int, int) { return 0; });
  expect_error([&] { (void)load_depth_png(zeros, DepthImageParams{}); }, ErrorKind::empty);
}

TEST(DepthPng, BadParametersAreDomainErrorsNamingTheParameter) {
  TempDir dir;
  const std::string path = write_depth(dir, "ok.png", [](int, int) { return 1000; });
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    std::function<void(DepthImageParams&)> set;
    const char* name;
  };
  const std::vector<Bad> bad = {
      {[](DepthImageParams& p) { p.fx = 0; }, "fx"},
      {[](DepthImageParams& p) { p.fx = -525; }, "fx"},
      {[&](DepthImageParams& p) { p.fy = nan; }, "fy"},
      {[&](DepthImageParams& p) { p.fy = inf; }, "fy"},
      {[&](DepthImageParams& p) { p.cx = inf; }, "cx"},
      {[&](DepthImageParams& p) { p.cy = nan; }, "cy"},
      {[](DepthImageParams& p) { p.max_depth_m = 0; }, "max_depth_m"},
      {[](DepthImageParams& p) {
         p.encoding = DepthEncoding::scale;
         p.depth_scale_m = 0;
       },
       "depth_scale_m"},
      {[&](DepthImageParams& p) {
         p.encoding = DepthEncoding::scale;
         p.depth_scale_m = nan;
       },
       "depth_scale_m"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.name);
    DepthImageParams p;
    b.set(p);
    Error e = expect_error([&] { (void)load_depth_png(path, p); }, ErrorKind::domain);
    EXPECT_EQ(e.culprit(), b.name);
    EXPECT_TRUE(contains(e.what(), b.name)) << e.what();
    // validate() is the check load_depth_png makes (the front-ends call it before reading)
    EXPECT_EQ(expect_error([&] { validate(p); }, ErrorKind::domain).culprit(), b.name);
  }
  // A bad scale is refused even where the encoding does not use it (a mistake all the same),
  // as the CLI and Prolog options always did; an infinite max_depth_m means no cut.
  DepthImageParams p = params(DepthEncoding::millimetres);
  p.depth_scale_m = 0;
  EXPECT_EQ(expect_error([&] { (void)load_depth_png(path, p); }, ErrorKind::domain).culprit(), "depth_scale_m");
  p.depth_scale_m = 0.001;
  p.max_depth_m = inf;
  validate(p);
  EXPECT_EQ(load_depth_png(path, p).count_valid(), 20u);
}

TEST(DepthEncodingNames, ParseKnownNamesAndRejectOthers) {
  EXPECT_EQ(domus::parse_depth_encoding("tum"), DepthEncoding::tum);
  EXPECT_EQ(domus::parse_depth_encoding("mm"), DepthEncoding::millimetres);
  EXPECT_EQ(domus::parse_depth_encoding("millimetres"), DepthEncoding::millimetres);
  EXPECT_EQ(domus::parse_depth_encoding("millimeters"), DepthEncoding::millimetres);
  EXPECT_EQ(domus::parse_depth_encoding("sun"), DepthEncoding::sun);
  EXPECT_EQ(domus::parse_depth_encoding("scale"), DepthEncoding::scale);
  EXPECT_EQ(domus::parse_depth_encoding("SUN"), DepthEncoding::sun);
  for (const char* bad : {"", "metres", "kinect", "tum "}) {
    Error e = expect_error([&] { (void)domus::parse_depth_encoding(bad); }, ErrorKind::domain);
    EXPECT_EQ(e.culprit(), bad);
  }
}

// ----------------------------------------------------------------------------- robustness

// Seeded mutations of valid files (byte flips, truncation, inserted bytes): every outcome must be
// a loaded cloud or a domus::Error, never another exception or a crash.
void fuzz_file(const std::string& good, const std::string& path, unsigned seed, int rounds,
               const std::function<void()>& load) {
  // DOMUS_FUZZ_ROUNDS=<factor> runs more rounds (e.g. under sanitizers).
  if (const char* f = std::getenv("DOMUS_FUZZ_ROUNDS")) rounds *= std::max(1, std::atoi(f));
  std::mt19937 rng(seed);
  int errors = 0;
  for (int r = 0; r < rounds; ++r) {
    std::string b = good;
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xff);
    } else if (kind == 1) {
      b.resize(rng() % b.size());
    } else {
      b.insert(rng() % b.size(), std::string(1 + rng() % 8, static_cast<char>(rng() & 0xff)));
    }
    domus::test::write_bytes(path, b);
    try {
      load();
    } catch (const Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "round " << r << ": non-domus exception " << e.what();
    }
  }
  EXPECT_GT(errors, rounds / 10) << "mutations should usually be detected";
}

TEST(Robustness, MutatedPcdFilesNeverCrash) {
  TempDir dir;
  for (PcdEncoding enc : {PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed}) {
    PcdOptions opt;
    opt.encoding = enc;
    opt.rgb = true;
    opt.label = true;
    const std::string good = domus::test::pcd_bytes(random_points(64, 99), opt);
    const std::string path = dir.file("fuzz.pcd");
    fuzz_file(good, path, 1000 + static_cast<unsigned>(enc), 150, [&] { (void)load_cloud(path); });
  }
}

TEST(Robustness, MutatedPlyFilesNeverCrash) {
  TempDir dir;
  for (bool binary : {false, true}) {
    PlyOptions opt;
    opt.binary = binary;
    opt.color = true;
    opt.faces = true;
    const std::string src = dir.file("src.ply");
    domus::test::write_ply(src, random_points(64, 98), opt);
    const std::string good = domus::test::read_bytes(src);
    const std::string path = dir.file("fuzz.ply");
    fuzz_file(good, path, 2000 + binary, 150, [&] { (void)load_cloud(path); });
  }
}

TEST(Robustness, MutatedDepthPngsNeverCrash) {
  TempDir dir;
  const std::string src =
      write_depth(dir, "src.png", [](int u, int v) { return static_cast<std::uint16_t>(900 + 37 * u + 91 * v); });
  const std::string good = domus::test::read_bytes(src);
  const std::string path = dir.file("fuzz.png");
  fuzz_file(good, path, 3000, 200, [&] { (void)load_depth_png(path, DepthImageParams{}); });
}

// ----------------------------------------------------------------------------- real frames

TEST(RealFrames, Office1IsOrganizedWithKnownValidCount) {
  const std::string path = source_file("data/pcl/office1.pcd");
  ASSERT_TRUE(exists(path)) << path;
  // Load time is measured in bench/ (speed targets live in benchmarks, not unit tests).
  const Cloud c = load_cloud(path);
  EXPECT_TRUE(c.organized());
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.size(), 307200u);
  EXPECT_EQ(c.count_valid(), 254456u);
  EXPECT_TRUE(c.has_rgb());
  EXPECT_EQ(c.rgb.size(), c.size());
  EXPECT_FALSE(c.has_label());
  // Camera optical frame: everything in front of the camera, within a room.
  std::size_t coloured = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!Cloud::valid(c.xyz[i])) continue;
    ASSERT_GT(c.xyz[i].z(), 0.f);
    ASSERT_LT(c.xyz[i].z(), 15.f);
    coloured += c.rgb[i] != 0 ? 1 : 0;
  }
  EXPECT_GT(coloured, 250000u);
}

TEST(RealFrames, RegionGrowingTutorialHasKnownValidCount) {
  const std::string path = source_file("data/pcl/region_growing_rgb_tutorial.pcd");
  ASSERT_TRUE(exists(path)) << path;
  const Cloud c = load_cloud(path);
  EXPECT_TRUE(c.organized());
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.count_valid(), 259847u);
  EXPECT_TRUE(c.has_rgb());
}

TEST(RealFrames, MosdLearn40HasLabelsAndRgba) {
  // FIELDS label x y z rgba, binary_compressed; label 1 = the table, 137,147 points
  // (shared/data/real/PROVENANCE.md).
  const std::string path = shared_file("rgbd/mosd/learn40.pcd");
  if (!exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const Cloud c = load_cloud(path);
  EXPECT_TRUE(c.organized());
  ASSERT_TRUE(c.has_label());
  EXPECT_TRUE(c.has_rgb());
  std::size_t table = 0, labelled_invalid = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    table += c.label[i] == 1 ? 1 : 0;
    labelled_invalid += (c.label[i] != 0 && !Cloud::valid(c.xyz[i])) ? 1 : 0;
  }
  EXPECT_EQ(table, 137147u);
  EXPECT_EQ(labelled_invalid, 0u);
  EXPECT_EQ(c.count_valid(), 172285u);
}

TEST(RealFrames, SunRgbdDerivedPointsAreUnorganized) {
  const std::string path = shared_file("rgbd/sunrgbd_mmdet3d/derived/000001_points.pcd");
  if (!exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const Cloud c = load_cloud(path);
  EXPECT_FALSE(c.organized());
  EXPECT_EQ(c.size(), 50000u);
  EXPECT_EQ(c.width, 50000u);
  EXPECT_TRUE(c.has_rgb());
  // Upright depth frame, z up: the floor is roughly at z = -1.2 m.
  float zmin = 1e9f;
  for (const auto& p : c.xyz) zmin = std::min(zmin, p.z());
  EXPECT_LT(zmin, -1.0f);
  EXPECT_GT(zmin, -2.0f);
}

struct DepthStats {
  std::size_t valid = 0;
  float zmin = 1e9f, zmax = -1e9f;
};
DepthStats stats(const Cloud& c) {
  DepthStats s;
  for (const auto& p : c.xyz) {
    if (!Cloud::valid(p)) continue;
    ++s.valid;
    s.zmin = std::min(s.zmin, p.z());
    s.zmax = std::max(s.zmax, p.z());
  }
  return s;
}

TEST(RealFrames, SunDepthPngWithSunEncoding) {
  // Expected values cross-checked with an independent PNG decoder (Python zlib + unfiltering).
  const std::string path = shared_file("rgbd/open3d/SUN_depth.png");
  if (!exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  DepthImageParams p;
  p.encoding = DepthEncoding::sun;
  p.max_depth_m = 20.0;  // no cut: see the full range
  const Cloud all = load_depth_png(path, p);
  EXPECT_EQ(all.width, 640u);
  EXPECT_EQ(all.height, 480u);
  const DepthStats s = stats(all);
  std::printf("SUN_depth: %zu valid, z %.3f .. %.3f m\n", s.valid, s.zmin, s.zmax);
  EXPECT_EQ(s.valid, 251188u);  // 56,012 pixels hold 0
  EXPECT_NEAR(s.zmin, 1.057, 1e-4);
  EXPECT_NEAR(s.zmax, 9.870, 1e-4);  // 99% of the pixels are below 8.85 m
  EXPECT_NEAR(all.xyz[50 * 640 + 100].z(), 2.271, 1e-5);
  // The default 10 m cut keeps everything; Open3D's 7 m cut drops 14,231 pixels.
  p.max_depth_m = 10.0;
  EXPECT_EQ(stats(load_depth_png(path, p)).valid, 251188u);
  p.max_depth_m = 7.0;
  const DepthStats cut = stats(load_depth_png(path, p));
  EXPECT_EQ(cut.valid, 251188u - 14231u);
  EXPECT_LE(cut.zmax, 7.0f);
  // Read with the wrong encoding the same file gives absurd depths.
  p.encoding = DepthEncoding::millimetres;
  p.max_depth_m = 1000.0;
  EXPECT_GT(stats(load_depth_png(path, p)).zmax, 20.f);
}

TEST(RealFrames, IclLivingroomDepthInMillimetres) {
  const std::string path = source_file("data/open3d/icl_livingroom_depth_00000.png");
  ASSERT_TRUE(exists(path)) << path;
  DepthImageParams p;  // defaults: fx=fy=525, cx=319.5, cy=239.5, millimetres
  const Cloud c = load_depth_png(path, p);
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  const DepthStats s = stats(c);
  std::printf("icl_livingroom_depth_00000: %zu valid, z %.3f .. %.3f m\n", s.valid, s.zmin, s.zmax);
  EXPECT_EQ(s.valid, 267129u);
  EXPECT_NEAR(s.zmin, 0.955, 1e-5);
  EXPECT_NEAR(s.zmax, 2.702, 1e-5);
  // Pixel (600,400) holds 1331 mm.
  const Eigen::Vector3f q = c.xyz[400 * 640 + 600];
  EXPECT_NEAR(q.z(), 1.331, 1e-6);
  EXPECT_NEAR(q.x(), (600 - 319.5) * 1.331 / 525.0, 1e-6);
  EXPECT_NEAR(q.y(), (400 - 239.5) * 1.331 / 525.0, 1e-6);
  EXPECT_NEAR(c.xyz[240 * 640 + 320].z(), 2.195, 1e-6);
}

}  // namespace
