// The scene picture: size, layout (top view, side view, same scale) and where each
// component's colour lands, read back with libpng.
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/render.hpp"
#include "support/synthetic_io.hpp"

using domus::Cloud;
using domus::Component;
using domus::ComponentType;
using domus::Extraction;

namespace {

// The synthetic table of test_cli, in the base frame: a 1.0 m (x) by 0.6 m (y) top at 0.75 m
// centred on (1.8, 0), four legs, on a 2.5 m x 2.5 m floor (x 0.5..3.0, y -1.25..1.25).
// Fills the index lists of the top and of each leg.
struct Table {
  Cloud cloud;
  std::vector<std::uint32_t> top;
  std::vector<std::uint32_t> legs[4];
  std::vector<std::uint32_t> floor;
  std::vector<std::uint32_t> stool;  // a 0.2 m square at 0.4 m centred on (1.0, 0.8), left behind
};

Table make_table() {
  Table t;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.001f, 0.001f);
  auto add = [&](float x, float y, float z, std::vector<std::uint32_t>& ids) {
    ids.push_back(std::uint32_t(t.cloud.xyz.size()));
    t.cloud.xyz.emplace_back(x, y, z);
  };
  for (int i = 0; i <= 250; ++i)
    for (int j = 0; j <= 250; ++j) {
      const float x = 0.5f + 0.01f * i, y = -1.25f + 0.01f * j;
      if (std::abs(x - 1.8f) < 0.5f && std::abs(y) < 0.3f) continue;
      add(x, y, noise(rng), t.floor);
    }
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 120; ++j) add(1.3f + 0.005f * i, -0.3f + 0.005f * j, 0.75f, t.top);
  const float lx[2] = {1.8f - 0.44f, 1.8f + 0.44f}, ly[2] = {-0.24f, 0.24f};
  int leg = 0;
  for (float cx : lx)
    for (float cy : ly) {
      for (int k = 0; k < 148; ++k)
        for (int a = 0; a < 24; ++a) {
          const float ang = float(a) * 2.f * float(M_PI) / 24.f;
          add(cx + 0.025f * std::cos(ang), cy + 0.025f * std::sin(ang), 0.005f * k, t.legs[leg]);
        }
      ++leg;
    }
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) add(0.9f + 0.005f * i, 0.7f + 0.005f * j, 0.4f, t.stool);
  t.cloud.width = std::uint32_t(t.cloud.xyz.size());
  t.cloud.height = 1;
  t.cloud.source = "table";
  return t;
}

Component component(const Cloud& cloud, const std::string& id, ComponentType type,
                    const std::vector<std::uint32_t>& ids) {
  Component c;
  c.id = id;
  c.type = type;
  c.indices = ids;
  c.points = ids.size();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double lo = 1e9, hi = -1e9, xlo = 1e9, xhi = -1e9, ylo = 1e9, yhi = -1e9;
  for (auto i : ids) {
    const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
    sum += p;
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
    xlo = std::min(xlo, p.x());
    xhi = std::max(xhi, p.x());
    ylo = std::min(ylo, p.y());
    yhi = std::max(yhi, p.y());
  }
  c.center = sum / double(ids.size());
  c.height = c.center.z();
  c.z_min = lo;
  c.z_max = hi;
  c.footprint = {{xlo, ylo}, {xhi, ylo}, {xhi, yhi}, {xlo, yhi}};
  return c;
}

Extraction table_extraction(const Table& t) {
  Extraction ex;
  ex.components.push_back(component(t.cloud, "h0", ComponentType::horizontal, t.top));
  for (int k = 0; k < 4; ++k)
    ex.components.push_back(component(t.cloud, "l" + std::to_string(k), ComponentType::leg, t.legs[k]));
  ex.components.push_back(component(t.cloud, "h1", ComponentType::horizontal, t.stool));
  return ex;
}

struct Picture {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3];
    return {p[0], p[1], p[2]};
  }
};

bool read_rows(png_structp png, png_infop info, std::FILE* f, Picture& pic) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_read_info(png, info);
  pic.w = int(png_get_image_width(png, info));
  pic.h = int(png_get_image_height(png, info));
  if (png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB || png_get_bit_depth(png, info) != 8) return false;
  pic.rgb.assign(std::size_t(pic.w) * std::size_t(pic.h) * 3, 0);
  for (int y = 0; y < pic.h; ++y) png_read_row(png, &pic.rgb[std::size_t(y) * std::size_t(pic.w) * 3], nullptr);
  png_read_end(png, nullptr);
  return true;
}

// Reads an 8-bit RGB PNG; an empty picture when the file is missing or anything else.
Picture read_png(const std::string& path) {
  Picture pic;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return pic;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (!read_rows(png, info, f, pic)) pic = Picture{};
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return pic;
}

// Pixels of exactly one colour within columns [x0, x1): count and bounding box.
struct Blob {
  int count = 0;
  int xmin = 1 << 30, xmax = -1, ymin = 1 << 30, ymax = -1;
  int width() const { return xmax - xmin + 1; }
  int height() const { return ymax - ymin + 1; }
  double cx() const { return 0.5 * (xmin + xmax); }
  double cy() const { return 0.5 * (ymin + ymax); }
};

Blob find(const Picture& pic, const std::array<std::uint8_t, 3>& c, int x0, int x1) {
  Blob b;
  for (int y = 0; y < pic.h; ++y)
    for (int x = x0; x < x1; ++x)
      if (pic.at(x, y) == c) {
        ++b.count;
        b.xmin = std::min(b.xmin, x);
        b.xmax = std::max(b.xmax, x);
        b.ymin = std::min(b.ymin, y);
        b.ymax = std::max(b.ymax, y);
      }
  return b;
}

class Render : public ::testing::Test {
 protected:
  domus::test::TempDir dir_;
  Table table_ = make_table();
};

}  // namespace

TEST_F(Render, TableTopAndLegsLandWhereTheyShouldInBothViews) {
  const Extraction ex = table_extraction(table_);
  domus::RenderParams rp;
  rp.view_px = 400;
  rp.draw_footprints = false;  // so that the top's pixels are all of its own colour
  const std::string path = dir_.file("table.png");
  domus::render_png(table_.cloud, ex, path, rp);
  const Picture pic = read_png(path);
  ASSERT_EQ(pic.w, 800);
  ASSERT_EQ(pic.h, 400);

  const Blob top = find(pic, domus::component_colour(0), 0, 400);
  const Blob side = find(pic, domus::component_colour(0), 400, 800);
  ASSERT_GT(top.count, 0);
  ASSERT_GT(side.count, 0);
  // Top view: x (1.0 m) runs up the image, y (0.6 m) across; the dense top fills its box
  // (only the label and the centre marker cover a few of its pixels).
  const double s = 1.0 / top.height();  // [m/px]
  EXPECT_NEAR(double(top.width()) / top.height(), 0.6, 0.03);
  EXPECT_GT(top.count, 0.85 * top.width() * top.height());
  EXPECT_LE(top.count, top.width() * top.height());
  EXPECT_GT(top.height(), 100) << "the scene is fitted to the view";
  // Side view at the same scale: the top is a thin line 1.0 m wide.
  EXPECT_NEAR(side.width(), top.height(), 2);
  EXPECT_LE(side.height(), 2);

  // The floor (grey) spans 2.5 m in both directions of the top view, centred on y = 0 like the
  // table; the table's centre is 0.05 m forward of the floor's centre.
  const Blob floor = find(pic, {196, 196, 196}, 0, 400);
  ASSERT_GT(floor.count, 0);
  EXPECT_NEAR(floor.width() * s, 2.5, 0.03);
  EXPECT_NEAR(floor.height() * s, 2.5, 0.03);
  EXPECT_NEAR(top.cx(), floor.cx(), 1.5);
  EXPECT_NEAR((floor.cy() - top.cy()) * s, 0.05, 0.01);

  // Legs (components 1..4 at x = 1.8 -+ 0.44, y = -+0.24): hidden under the top in the top
  // view; in the side view (seen from -y) from the floor up to the top, the legs at y = -0.24
  // in front of those at y = +0.24, which they hide.
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(find(pic, domus::component_colour(std::size_t(k)), 0, 400).count, 0) << k;
    const Blob leg = find(pic, domus::component_colour(std::size_t(k)), 400, 800);
    const bool near = k % 2 == 1;
    if (!near) {
      EXPECT_EQ(leg.count, 0) << k;
      continue;
    }
    ASSERT_GT(leg.count, 0) << k;
    EXPECT_NEAR((leg.ymax - side.cy()) * s, 0.75, 0.015) << k;
    EXPECT_NEAR(leg.width() * s, 0.05, 0.012) << k;
    const double leg_x = (leg.cx() - side.cx()) * s;  // relative to the top's centre [m]
    EXPECT_NEAR(leg_x, k == 1 ? -0.44 : 0.44, 0.01) << k;
  }

  // The stool (component 5) is left of (y > 0) and behind (x smaller) the table in the top
  // view, left of it in the side view and at 0.4 m.
  const Blob stool_top = find(pic, domus::component_colour(5), 0, 400);
  const Blob stool_side = find(pic, domus::component_colour(5), 400, 800);
  ASSERT_GT(stool_top.count, 0);
  ASSERT_GT(stool_side.count, 0);
  EXPECT_NEAR((top.cx() - stool_top.cx()) * s, 0.8, 0.015);   // y left = image left
  EXPECT_NEAR((stool_top.cy() - top.cy()) * s, 0.8, 0.015);   // x forward = image up
  EXPECT_NEAR((side.cx() - stool_side.cx()) * s, 0.8, 0.015); // x = image right
  EXPECT_NEAR((stool_side.cy() - side.cy()) * s, 0.35, 0.015);// z = image up
  EXPECT_NEAR(stool_top.width(), stool_top.height(), 1);

  // A marker at each component's centre: black pixels at the middle of the top's blob.
  int black = 0;
  for (int y = int(top.cy()) - 3; y <= int(top.cy()) + 3; ++y)
    for (int x = int(top.cx()) - 3; x <= int(top.cx()) + 3; ++x)
      black += pic.at(x, y) == std::array<std::uint8_t, 3>{0, 0, 0};
  EXPECT_GE(black, 4);
  // Titles, labels and scale bars are dark pixels outside the components.
  int dark_top_strip = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 800; ++x) dark_top_strip += pic.at(x, y)[0] < 60;
  EXPECT_GT(dark_top_strip, 20) << "panel titles";
}

TEST_F(Render, ScaleBarIsOneMetre) {
  const Extraction ex = table_extraction(table_);
  domus::RenderParams rp;
  rp.view_px = 400;
  rp.draw_footprints = false;
  const std::string path = dir_.file("bar.png");
  domus::render_png(table_.cloud, ex, path, rp);
  const Picture pic = read_png(path);
  ASSERT_EQ(pic.w, 800);
  const Blob top = find(pic, domus::component_colour(0), 0, 400);
  // The longest run of black pixels in the bottom strip of the top view is the 1 m bar.
  int longest = 0;
  for (int y = pic.h - 40; y < pic.h; ++y) {
    int run = 0;
    for (int x = 0; x < 400; ++x) {
      run = pic.at(x, y) == std::array<std::uint8_t, 3>{0, 0, 0} ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_NEAR(longest, top.height(), 2) << "1 m bar vs the 1 m table";
}

TEST_F(Render, OutliersDoNotShrinkThePicture) {
  const Extraction ex = table_extraction(table_);
  domus::RenderParams rp;
  rp.view_px = 300;
  rp.draw_footprints = false;
  domus::render_png(table_.cloud, ex, dir_.file("a.png"), rp);
  Cloud noisy = table_.cloud;
  for (int i = 0; i < 50; ++i) noisy.xyz.emplace_back(40.f + i, -30.f, 9.f);  // far away spray
  noisy.width = std::uint32_t(noisy.xyz.size());
  domus::render_png(noisy, ex, dir_.file("b.png"), rp);
  const Blob a = find(read_png(dir_.file("a.png")), domus::component_colour(0), 0, 300);
  const Blob b = find(read_png(dir_.file("b.png")), domus::component_colour(0), 0, 300);
  ASSERT_GT(a.count, 0);
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.width(), b.width());
}

TEST_F(Render, FootprintOutlineAndRealExtraction) {
  // The components that extract() finds on the table, drawn with their footprints.
  const Extraction ex = domus::extract(table_.cloud);
  std::size_t h = ex.components.size();
  for (std::size_t k = 0; k < ex.components.size(); ++k)
    if (ex.components[k].type == ComponentType::horizontal && std::abs(ex.components[k].height - 0.75) < 0.02) h = k;
  ASSERT_LT(h, ex.components.size()) << "extract found no table top";
  const std::string path = dir_.file("extracted.png");
  domus::render_png(table_.cloud, ex, path);
  const Picture pic = read_png(path);
  ASSERT_EQ(pic.w, 2 * domus::RenderParams{}.view_px);
  ASSERT_EQ(pic.h, domus::RenderParams{}.view_px);
  const Blob top = find(pic, domus::component_colour(h), 0, pic.h);
  ASSERT_GT(top.count, 100);
  EXPECT_NEAR(double(top.width()) / top.height(), 0.6, 0.05);
  // The outline is a darker shade of the component's colour around the blob.
  const auto c = domus::component_colour(h);
  int outline = 0;
  for (int y = 0; y < pic.h; ++y)
    for (int x = 0; x < pic.h; ++x) {
      const auto p = pic.at(x, y);
      if (p != c && p[0] <= c[0] && p[1] <= c[1] && p[2] <= c[2] && p != std::array<std::uint8_t, 3>{0, 0, 0} &&
          (p[0] > 0 || p[1] > 0 || p[2] > 0) && std::abs(x - top.cx()) <= top.width() / 2 + 7 &&
          std::abs(y - top.cy()) <= top.height() / 2 + 7 &&
          (std::abs(x - top.xmin) <= 6 || std::abs(x - top.xmax) <= 6 || std::abs(y - top.ymin) <= 6 ||
           std::abs(y - top.ymax) <= 6))
        ++outline;
    }
  EXPECT_GT(outline, top.width() + top.height()) << "footprint outline";
}

TEST_F(Render, ComponentColoursAreDistinctAndSaturated) {
  std::set<std::array<std::uint8_t, 3>> seen;
  for (std::size_t i = 0; i < 64; ++i) {
    const auto c = domus::component_colour(i);
    const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
    EXPECT_GE(hi - lo, 100) << i;  // far from the grey of the other points
    EXPECT_TRUE(seen.insert(c).second) << "colour " << i << " repeats";
  }
}

TEST_F(Render, ErrorsAreDomusErrors) {
  const Extraction ex = table_extraction(table_);
  // A path below a regular file cannot be created, even by root.
  domus::test::write_bytes(dir_.file("plain"), "x");
  try {
    domus::render_png(table_.cloud, ex, dir_.file("plain") + "/x.png");
    FAIL() << "no error";
  } catch (const domus::Error& e) {
    EXPECT_EQ(e.kind(), domus::ErrorKind::permission);
    EXPECT_EQ(e.culprit(), dir_.file("plain") + "/x.png");
  }
  try {
    domus::render_png(table_.cloud, ex, dir_.path());  // a directory
    FAIL() << "no error";
  } catch (const domus::Error& e) {
    EXPECT_EQ(e.kind(), domus::ErrorKind::permission);
  }
  Cloud empty;
  empty.xyz.assign(10, Eigen::Vector3f(NAN, NAN, NAN));
  empty.width = 10;
  try {
    domus::render_png(empty, Extraction{}, dir_.file("e.png"));
    FAIL() << "no error";
  } catch (const domus::Error& e) {
    EXPECT_EQ(e.kind(), domus::ErrorKind::empty);
  }
  domus::RenderParams tiny;
  tiny.view_px = 10;
  try {
    domus::render_png(table_.cloud, ex, dir_.file("t.png"), tiny);
    FAIL() << "no error";
  } catch (const domus::Error& e) {
    EXPECT_EQ(e.kind(), domus::ErrorKind::domain);
    EXPECT_EQ(e.culprit(), "view_px");
  }
  domus::RenderParams neg;
  neg.margin_m = -1;
  EXPECT_THROW(domus::render_png(table_.cloud, ex, dir_.file("n.png"), neg), domus::Error);
}

TEST_F(Render, OddComponentsDoNotCrash) {
  Extraction ex = table_extraction(table_);
  Component bad;
  bad.id = "v0";
  bad.type = ComponentType::vertical;
  bad.indices = {0, 1, 4000000000u};  // out of range index
  bad.center = Eigen::Vector3d(NAN, 0, 0);
  bad.footprint = {{1e30, 0}, {0, -1e30}, {NAN, 1}};
  ex.components.push_back(bad);
  Component far;
  far.id = "v1";
  far.center = Eigen::Vector3d(500, 500, 3);
  far.footprint = {{500, 500}, {501, 500}};
  ex.components.push_back(far);
  for (int i = 0; i < 40; ++i) ex.components.push_back(component(table_.cloud, "l" + std::to_string(10 + i),
                                                                 ComponentType::leg, table_.legs[i % 4]));
  const std::string path = dir_.file("odd.png");
  ASSERT_NO_THROW(domus::render_png(table_.cloud, ex, path));
  EXPECT_EQ(read_png(path).w, 1280);
  // A single point and the smallest view.
  Cloud one;
  one.xyz = {Eigen::Vector3f(1, 2, 0.5f)};
  one.width = 1;
  domus::RenderParams small;
  small.view_px = 64;
  small.margin_m = 0;
  ASSERT_NO_THROW(domus::render_png(one, Extraction{}, dir_.file("one.png"), small));
  EXPECT_EQ(read_png(dir_.file("one.png")).h, 64);
}
