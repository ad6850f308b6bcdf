// Scene pictures: a top view and a side view of a base-frame cloud, components in colour.
#include "domus/render.hpp"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <sstream>
#include <vector>

#include "domus/error.hpp"
#include "render_font.hpp"

namespace domus {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

const Rgb kWhite{255, 255, 255};
const Rgb kBlack{0, 0, 0};
const Rgb kPointGrey{196, 196, 196};  // points that belong to no component
const Rgb kFloorGrey{150, 150, 150};  // the z = 0 line of the side view
const Rgb kSeparator{110, 110, 110};  // the line between the two views
const Rgb kTextGrey{90, 90, 90};      // axis hints

// ------------------------------------------------------------------ raster

struct Image {
  int w, h;
  std::vector<std::uint8_t> px;  // RGB, row-major
  Image(int w_, int h_) : w(w_), h(h_), px(std::size_t(w_) * std::size_t(h_) * 3, 255) {}
};

// A rectangle of the image that drawing is clipped to (one of the two views).
struct Canvas {
  Image& img;
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
  void set(int x, int y, const Rgb& c) const {
    if (x < x0 || y < y0 || x >= x1 || y >= y1) return;
    std::uint8_t* p = &img.px[(std::size_t(y) * std::size_t(img.w) + std::size_t(x)) * 3];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  bool inside(int x, int y) const { return x >= x0 && y >= y0 && x < x1 && y < y1; }
  void fill(int x, int y, int w, int h, const Rgb& c) const {
    for (int yy = y; yy < y + h; ++yy)
      for (int xx = x; xx < x + w; ++xx) set(xx, yy, c);
  }
};

void line(const Canvas& cv, int xa, int ya, int xb, int yb, const Rgb& c, int thickness = 1,
          int dash = 0) {
  const int dx = std::abs(xb - xa), sx = xa < xb ? 1 : -1;
  const int dy = -std::abs(yb - ya), sy = ya < yb ? 1 : -1;
  // Guard against absurd lengths (a point projected far outside): clip by step count.
  long steps = 0;
  const long max_steps = 4L * (cv.img.w + cv.img.h) + 16;
  int err = dx + dy;
  for (int x = xa, y = ya;; ++steps) {
    if (steps > max_steps) break;
    if (dash <= 0 || (steps / dash) % 2 == 0) cv.fill(x - (thickness - 1) / 2, y - (thickness - 1) / 2, thickness, thickness, c);
    if (x == xb && y == yb) break;
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x += sx; }
    if (e2 <= dx) { err += dx; y += sy; }
  }
}

void text(const Canvas& cv, int x, int y, const std::string& s, int scale, const Rgb& ink,
          bool halo) {
  auto each_ink = [&](auto&& f) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const font::Glyph& g = font::glyph(s[i]);
      const int gx = x + int(i) * font::kAdvance * scale;
      for (int r = 0; r < font::kGlyphH; ++r)
        for (int col = 0; col < font::kGlyphW; ++col)
          if (g[r] & (1u << (font::kGlyphW - 1 - col))) f(gx + col * scale, y + r * scale);
    }
  };
  if (halo) each_ink([&](int px, int py) { cv.fill(px - 1, py - 1, scale + 2, scale + 2, kWhite); });
  each_ink([&](int px, int py) { cv.fill(px, py, scale, scale, ink); });
}

Rgb darker(const Rgb& c, double f) {
  return {std::uint8_t(c[0] * f), std::uint8_t(c[1] * f), std::uint8_t(c[2] * f)};
}

// ------------------------------------------------------------------ PNG output

bool write_png_rows(png_structp png, png_infop info, std::FILE* f, int w, int h, png_bytep* rows) {
  // Nothing with a destructor lives in this frame: libpng reports errors by longjmp.
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

void quiet_png_warning(png_structp, png_const_charp) {}

void write_png(const std::string& path, Image& img) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    throw Error(ErrorKind::permission, "cannot write " + path + ": " + std::strerror(errno), path);
  std::vector<png_bytep> rows(std::size_t(img.h));
  for (int y = 0; y < img.h; ++y) rows[std::size_t(y)] = &img.px[std::size_t(y) * std::size_t(img.w) * 3];
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, quiet_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = png && info && write_png_rows(png, info, f, img.w, img.h, rows.data());
  if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(path.c_str());
    throw Error(ErrorKind::permission, "cannot write " + path + " (write error)", path);
  }
}

// ------------------------------------------------------------------ scene geometry

double percentile(std::vector<float>& v, double q) {
  const std::size_t k = std::size_t(std::llround(q * double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

struct Extent {
  double lo[3], hi[3];
};

// The 1st..99th percentile box of the valid points (so that a few outliers do not shrink the
// picture), grown to hold every component and the floor (z = 0), plus the margin.
Extent scene_extent(const Cloud& cloud, const Extraction& ex, double margin_m) {
  const std::size_t max_samples = 200000;
  const std::size_t stride = std::max<std::size_t>(1, cloud.size() / max_samples);
  std::vector<float> axis[3];
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    const auto& p = cloud.xyz[i];
    if (!Cloud::valid(p)) continue;
    for (int a = 0; a < 3; ++a) axis[a].push_back(p[a]);
  }
  Extent e{};
  for (int a = 0; a < 3; ++a) {
    auto& v = axis[a];
    if (v.empty()) {
      e.lo[a] = 0;
      e.hi[a] = 0;
    } else if (v.size() < 100) {
      e.lo[a] = *std::min_element(v.begin(), v.end());
      e.hi[a] = *std::max_element(v.begin(), v.end());
    } else {
      e.lo[a] = percentile(v, 0.01);
      e.hi[a] = percentile(v, 0.99);
    }
  }
  auto grow = [&](int a, double value) {
    if (!std::isfinite(value) || std::abs(value) > 1e4) return;
    e.lo[a] = std::min(e.lo[a], value);
    e.hi[a] = std::max(e.hi[a], value);
  };
  for (const auto& c : ex.components) {
    for (const auto& q : c.footprint) {
      grow(0, q.x());
      grow(1, q.y());
    }
    grow(0, c.center.x());
    grow(1, c.center.y());
    grow(2, c.z_min);
    grow(2, c.z_max);
  }
  grow(2, 0.0);
  for (int a = 0; a < 3; ++a) {
    e.lo[a] -= margin_m;
    e.hi[a] += margin_m;
    const double min_span = 0.2;  // [m]
    if (e.hi[a] - e.lo[a] < min_span) {
      const double mid = 0.5 * (e.lo[a] + e.hi[a]);
      e.lo[a] = mid - 0.5 * min_span;
      e.hi[a] = mid + 0.5 * min_span;
    }
  }
  return e;
}

// Where the two views put a metre: both share the scale s [m/pixel].
struct Layout {
  int view = 0;                    // view side [px]
  int pad = 0, top = 0, bottom = 0;  // margins of the drawable area [px]
  int font_scale = 1;
  double s = 0;                    // [m/px]
  double xm = 0, ym = 0, zm = 0;   // centre of the extent [m]
  double ccol = 0, crow = 0;       // centre of the drawable area within a view [px]

  // Top view: x forward is up, y left is left.
  void top_px(double x, double y, int& col, int& row) const {
    col = clamp_px(ccol - (y - ym) / s);
    row = clamp_px(crow - (x - xm) / s);
  }
  // Side view (to the right of the top view): x to the right, z up.
  void side_px(double x, double z, int& col, int& row) const {
    col = clamp_px(view + ccol + (x - xm) / s);
    row = clamp_px(crow - (z - zm) / s);
  }
  static int clamp_px(double v) {
    if (!(v > -1e6)) return -1000000;  // NaN and far left/up
    if (v > 1e6) return 1000000;
    return int(std::floor(v));
  }
};

Layout make_layout(const Extent& e, int view_px) {
  Layout L;
  L.view = view_px;
  L.font_scale = view_px >= 320 ? 2 : 1;
  L.pad = std::max(4, view_px / 64);
  L.top = 6 + font::kGlyphH * L.font_scale + 6;
  L.bottom = font::kGlyphH * L.font_scale + 14;
  const double uw = view_px - 2 * L.pad;
  const double uh = view_px - L.top - L.bottom;
  const double X = e.hi[0] - e.lo[0], Y = e.hi[1] - e.lo[1], Z = e.hi[2] - e.lo[2];
  // Top: X spans rows, Y spans columns. Side: X spans columns, Z spans rows.
  L.s = std::max({X / uh, Y / uw, X / uw, Z / uh});
  L.xm = 0.5 * (e.lo[0] + e.hi[0]);
  L.ym = 0.5 * (e.lo[1] + e.hi[1]);
  L.zm = 0.5 * (e.lo[2] + e.hi[2]);
  L.ccol = L.pad + 0.5 * uw;
  L.crow = L.top + 0.5 * uh;
  return L;
}

struct Box {
  int x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// Draws a marker at (ax, ay) and the label beside it, at the first of a few positions that
// overlaps no label placed before in the same view.
void place_label(const Canvas& cv, std::vector<Box>& placed, int ax, int ay, const std::string& label,
                 int scale, const Rgb& ink) {
  if (!cv.inside(ax, ay)) return;
  cv.fill(ax - 2, ay - 2, 5, 5, kWhite);
  cv.fill(ax - 1, ay - 1, 3, 3, kBlack);
  const int tw = font::text_width(label, scale), th = font::kGlyphH * scale;
  const int gap = 5;
  std::vector<std::pair<int, int>> cand;
  for (int k = 1; k <= 3; ++k) {
    const int g = gap * k + (k - 1) * th;
    cand.push_back({ax + g, ay - th / 2});
    cand.push_back({ax - g - tw, ay - th / 2});
    cand.push_back({ax - tw / 2, ay - g - th});
    cand.push_back({ax - tw / 2, ay + g});
    cand.push_back({ax + g, ay - g - th});
    cand.push_back({ax + g, ay + g});
    cand.push_back({ax - g - tw, ay - g - th});
    cand.push_back({ax - g - tw, ay + g});
  }
  auto box_at = [&](const std::pair<int, int>& p) {
    return Box{p.first - 1, p.second - 1, p.first + tw + 1, p.second + th + 1};
  };
  auto fits = [&](const Box& b) { return b.x0 >= cv.x0 && b.y0 >= cv.y0 && b.x1 <= cv.x1 && b.y1 <= cv.y1; };
  std::size_t chosen = cand.size();
  for (std::size_t i = 0; i < cand.size() && chosen == cand.size(); ++i) {
    const Box b = box_at(cand[i]);
    if (!fits(b)) continue;
    bool free = true;
    for (const auto& o : placed) free = free && !b.overlaps(o);
    if (free) chosen = i;
  }
  if (chosen == cand.size()) {  // crowded: the first position that fits the view, or the first
    chosen = 0;
    for (std::size_t i = 0; i < cand.size(); ++i)
      if (fits(box_at(cand[i]))) { chosen = i; break; }
  }
  placed.push_back(box_at(cand[chosen]));
  text(cv, cand[chosen].first, cand[chosen].second, label, scale, ink, true);
}

std::string metres_label(double m) {
  std::ostringstream os;
  os << m << " m";
  return os.str();
}

void scale_bar(const Canvas& cv, const Layout& L) {
  const double usable = L.view - 2 * L.pad;
  double len_m = 1.0;
  if (1.0 / L.s > 0.6 * usable || 1.0 / L.s < 15) {
    const double choices[] = {0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
    len_m = choices[0];
    for (double c : choices)
      if (c / L.s <= 0.4 * usable) len_m = c;
  }
  const int len = int(std::lround(len_m / L.s));
  const int x = cv.x0 + L.pad, y = cv.y1 - L.bottom / 2;
  cv.fill(x, y - 1, len, 3, kBlack);
  cv.fill(x, y - 5, 2, 11, kBlack);
  cv.fill(x + len - 2, y - 5, 2, 11, kBlack);
  const int th = font::kGlyphH * L.font_scale;
  text(cv, x + len + 8, y - th / 2, metres_label(len_m), L.font_scale, kBlack, true);
}

void titles(const Canvas& cv, const Layout& L, const std::string& title, const std::string& hint) {
  const int x = cv.x0 + L.pad, y = 6;
  text(cv, x, y, title, L.font_scale, kBlack, true);
  const int hx = x + font::text_width(title, L.font_scale) + 4 * L.font_scale + 4;
  text(cv, hx, y + font::kGlyphH * (L.font_scale - 1), hint, 1, kTextGrey, true);
}

}  // namespace

std::array<std::uint8_t, 3> component_colour(std::size_t index) {
  // Twelve well separated saturated colours, then golden-angle hues.
  static const Rgb kPalette[] = {
      {230, 25, 75},  {0, 130, 200},  {60, 180, 75},  {245, 130, 48}, {145, 30, 180}, {0, 190, 200},
      {240, 50, 230}, {170, 150, 0},  {0, 128, 128},  {170, 90, 30},  {128, 0, 0},    {0, 0, 160}};
  constexpr std::size_t n = sizeof(kPalette) / sizeof(kPalette[0]);
  if (index < n) return kPalette[index];
  const double h = std::fmod(double(index) * 0.6180339887498949, 1.0) * 6.0;
  const double v = 0.85, s = 0.9;
  const int sector = int(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  return {std::uint8_t(std::lround(r * 255)), std::uint8_t(std::lround(g * 255)),
          std::uint8_t(std::lround(b * 255))};
}

void render_png(const Cloud& cloud, const Extraction& ex, const std::string& path,
                const RenderParams& params) {
  if (params.view_px < 64 || params.view_px > 8192)
    throw Error(ErrorKind::domain,
                "view_px must be in [64, 8192] pixels, got " + std::to_string(params.view_px), "view_px");
  if (!std::isfinite(params.margin_m) || params.margin_m < 0 || params.margin_m > 100)
    throw Error(ErrorKind::domain, "margin_m must be in [0, 100] m", "margin_m");
  const std::size_t n = cloud.size();
  std::size_t n_valid = 0;
  for (const auto& p : cloud.xyz) n_valid += Cloud::valid(p) ? 1 : 0;
  if (n_valid == 0)
    throw Error(ErrorKind::empty,
                (cloud.source.empty() ? std::string("the cloud") : cloud.source) + " has no valid point to draw",
                cloud.source);

  const Extent e = scene_extent(cloud, ex, params.margin_m);
  const Layout L = make_layout(e, params.view_px);
  Image img(2 * params.view_px, params.view_px);
  const Canvas top{img, 0, 0, params.view_px, params.view_px};
  const Canvas side{img, params.view_px, 0, 2 * params.view_px, params.view_px};

  // The floor (z = 0) in the side view.
  {
    int c0, r0;
    L.side_px(e.lo[0], 0.0, c0, r0);
    line(side, side.x0, r0, side.x1 - 1, r0, kFloorGrey, 1, 4);
  }

  // Which component owns each point (the last one listing it).
  std::vector<int> owner(n, -1);
  for (std::size_t k = 0; k < ex.components.size(); ++k)
    for (auto i : ex.components[k].indices)
      if (i < n) owner[i] = int(k);

  // Every valid point outside the components, subsampled beyond a few million.
  const std::size_t max_grey = 4000000;
  const std::size_t stride = std::max<std::size_t>(1, (n_valid + max_grey - 1) / max_grey);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud.xyz[i];
    if (!Cloud::valid(p) || owner[i] >= 0) continue;
    if (seen++ % stride) continue;
    int c, r;
    L.top_px(p.x(), p.y(), c, r);
    top.set(c, r, kPointGrey);
    L.side_px(p.x(), p.z(), c, r);
    side.set(c, r, kPointGrey);
  }

  // Component points: in the top view lower components first (higher ones hide them), in the
  // side view (seen from -y) the farther ones (larger y) first.
  std::vector<std::size_t> order(ex.components.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  auto paint = [&](const Canvas& cv, bool top_view) {
    for (std::size_t k : order) {
      const Rgb col = component_colour(k);
      for (auto i : ex.components[k].indices) {
        if (i >= n || owner[i] != int(k)) continue;
        const auto& p = cloud.xyz[i];
        if (!Cloud::valid(p)) continue;
        int c, r;
        if (top_view) L.top_px(p.x(), p.y(), c, r);
        else L.side_px(p.x(), p.z(), c, r);
        cv.set(c, r, col);
      }
    }
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ex.components[a].height < ex.components[b].height;
  });
  paint(top, true);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return ex.components[a].center.y() > ex.components[b].center.y();
  });
  paint(side, false);

  // Footprint outlines.
  if (params.draw_footprints) {
    for (std::size_t k = 0; k < ex.components.size(); ++k) {
      const auto& fp = ex.components[k].footprint;
      const Rgb col = darker(component_colour(k), 0.6);
      for (std::size_t j = 0; j < fp.size(); ++j) {
        const auto& a = fp[j];
        const auto& b = fp[(j + 1) % fp.size()];
        int ca, ra, cb, rb;
        L.top_px(a.x(), a.y(), ca, ra);
        L.top_px(b.x(), b.y(), cb, rb);
        if (std::abs(ca) > 100000 || std::abs(ra) > 100000 || std::abs(cb) > 100000 || std::abs(rb) > 100000)
          continue;
        line(top, ca, ra, cb, rb, col, 1);
      }
    }
  }

  // The base-frame origin (on the floor below the sensor) in the top view.
  {
    int c, r;
    L.top_px(0.0, 0.0, c, r);
    if (top.inside(c, r)) {
      line(top, c - 5, r, c + 5, r, kTextGrey);
      line(top, c, r - 5, c, r + 5, kTextGrey);
      line(top, c, r, c, r - 12, kTextGrey);  // pointing forward (+x)
      line(top, c, r - 12, c - 3, r - 9, kTextGrey);
      line(top, c, r - 12, c + 3, r - 9, kTextGrey);
    }
  }

  // Labels next to each component's centre, higher components first in the top view.
  std::vector<Box> top_boxes, side_boxes;
  // Titles and scale bars reserve their space first.
  const int ts = L.font_scale;
  top_boxes.push_back({0, 0, params.view_px, L.top - 4});
  side_boxes.push_back({side.x0, 0, side.x1, L.top - 4});
  top_boxes.push_back({0, params.view_px - L.bottom + 4, params.view_px / 2, params.view_px});
  side_boxes.push_back({side.x0, params.view_px - L.bottom + 4, side.x0 + params.view_px / 2, params.view_px});
  for (std::size_t k = 0; k < ex.components.size(); ++k) {
    const auto& c = ex.components[k];
    if (!c.center.allFinite()) continue;
    const Rgb ink = darker(component_colour(k), 0.55);
    int col, row;
    L.top_px(c.center.x(), c.center.y(), col, row);
    place_label(top, top_boxes, col, row, c.id, ts, ink);
    L.side_px(c.center.x(), c.center.z(), col, row);
    place_label(side, side_boxes, col, row, c.id, ts, ink);
  }

  titles(top, L, "top", "x up, y left");
  titles(side, L, "side", "x right, z up");
  scale_bar(top, L);
  scale_bar(side, L);
  line(Canvas{img, 0, 0, img.w, img.h}, params.view_px, 0, params.view_px, params.view_px - 1, kSeparator);

  write_png(path, img);
}

}  // namespace domus
