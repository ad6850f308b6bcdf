// Small line charts for docs/evaluation.md, drawn with the scene pictures' bitmap font and
// written with libpng (no plotting package is installed on the build machines).
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "domus/error.hpp"
#include "domus/sim_eval.hpp"
#include "render_font.hpp"

namespace domus::sim {
namespace {

struct Rgb { std::uint8_t r, g, b; };

struct Img {
  int w, h;
  std::vector<std::uint8_t> px;
  Img(int w_, int h_) : w(w_), h(h_), px(std::size_t(w_) * h_ * 3, 255) {}
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    auto* p = &px[(std::size_t(y) * w + x) * 3];
    p[0] = c.r; p[1] = c.g; p[2] = c.b;
  }
  void dot(int x, int y, Rgb c, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= r * r) set(x + dx, y + dy, c);
  }
  void line(int x0, int y0, int x1, int y1, Rgb c, int th = 1) {
    const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0)) + 1;
    for (int i = 0; i <= n; ++i) {
      const int x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
      for (int k = -(th / 2); k <= th / 2; ++k)
        for (int m = -(th / 2); m <= th / 2; ++m) set(x + k, y + m, c);
    }
  }
  void text(int x, int y, const std::string& s, Rgb c, int scale = 2) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto& g = font::glyph(s[i]);
      for (int r = 0; r < font::kGlyphH; ++r)
        for (int col = 0; col < font::kGlyphW; ++col)
          if (g[r] & (1 << (font::kGlyphW - 1 - col)))
            for (int a = 0; a < scale; ++a)
              for (int b = 0; b < scale; ++b)
                set(x + int(i) * font::kAdvance * scale + col * scale + a, y + r * scale + b, c);
    }
  }
  void save(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw Error(ErrorKind::permission, "cannot write '" + path + "'", path);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    bool ok = png && info;
    if (ok && setjmp(png_jmpbuf(png))) ok = false;
    else if (ok) {
      png_init_io(png, f);
      png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                   PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      png_write_info(png, info);
      for (int y = 0; y < h; ++y) png_write_row(png, &px[std::size_t(y) * w * 3]);
      png_write_end(png, nullptr);
    }
    if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
    std::fclose(f);
    if (!ok) throw Error(ErrorKind::permission, "cannot write '" + path + "'", path);
  }
};

const Rgb kTypeColour[3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}};  // horizontal, vertical, leg

std::string num(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

struct Series {
  std::string name;
  Rgb colour;
  bool dashed;
  std::vector<double> y;  // NaN = no data
};

void chart(const std::string& title, const std::string& ylabel, const std::vector<std::string>& xlabels,
           const std::string& xtitle, double ymax, const std::vector<Series>& series, const std::string& path) {
  const int W = 1040, H = 520, L = 90, R = 330, T = 70, B = 80;
  Img im(W, H);
  const Rgb black{0, 0, 0}, grey{215, 215, 215};
  const int pw = W - L - R, ph = H - T - B;
  im.text(L + pw / 2 - font::text_width(title, 2) / 2, 15, title, black, 2);
  for (int k = 0; k <= 5; ++k) {
    const int y = T + ph - ph * k / 5;
    im.line(L, y, L + pw, y, grey);
    const std::string s = num(ymax * k / 5, ymax >= 1 ? 1 : 2);
    im.text(L - 8 - font::text_width(s, 2), y - 7, s, black, 2);
  }
  im.line(L, T, L, T + ph, black, 2);
  im.line(L, T + ph, L + pw, T + ph, black, 2);
  const int n = int(xlabels.size());
  auto xpos = [&](int i) { return L + int((i + 0.5) * pw / n); };
  for (int i = 0; i < n; ++i) {
    im.line(xpos(i), T + ph, xpos(i), T + ph + 5, black);
    im.text(xpos(i) - font::text_width(xlabels[i], 2) / 2, T + ph + 12, xlabels[i], black, 2);
  }
  im.text(L + pw / 2 - font::text_width(xtitle, 2) / 2, T + ph + 40, xtitle, black, 2);
  im.text(10, T - 26, ylabel, black, 2);
  int ly = T + 10;
  for (const auto& s : series) {
    int px = -1, py = -1;
    for (int i = 0; i < n && i < int(s.y.size()); ++i) {
      if (!std::isfinite(s.y[i])) {
        px = -1;
        continue;
      }
      const int x = xpos(i), y = T + ph - int(std::round(std::min(s.y[i], ymax) / ymax * ph));
      if (px >= 0) {
        if (s.dashed) {
          const int seg = 12;
          const int len = std::max(std::abs(x - px), std::abs(y - py));
          for (int a = 0; a < len; a += 2 * seg) {
            const int b = std::min(len, a + seg);
            im.line(px + (x - px) * a / len, py + (y - py) * a / len, px + (x - px) * b / len,
                    py + (y - py) * b / len, s.colour, 3);
          }
        } else {
          im.line(px, py, x, y, s.colour, 3);
        }
      }
      im.dot(x, y, s.colour, 5);
      px = x;
      py = y;
    }
    im.line(L + pw + 15, ly + 7, L + pw + 45, ly + 7, s.colour, 3);
    im.dot(L + pw + 30, ly + 7, s.colour, 4);
    im.text(L + pw + 52, ly, s.name, black, 2);
    ly += 24;
  }
  im.save(path);
}

std::string short_num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::round(v * 100) / 100);
  return b;
}

std::vector<std::string> bin_labels(const std::vector<Bin>& b) {
  std::vector<std::string> out;
  for (const auto& x : b) out.push_back(short_num(x.lo) + "-" + short_num(std::min(x.hi, 1e9)));
  return out;
}

}  // namespace

void plot_recall(const std::vector<EvalSummary>& sums, bool by_distance, const std::string& path) {
  if (sums.empty() || sums[0].types.empty()) throw Error(ErrorKind::empty, "nothing to plot", path);
  std::vector<Series> series;
  for (std::size_t s = 0; s < sums.size(); ++s)
    for (std::size_t t = 0; t < sums[s].types.size() && t < 3; ++t) {
      const auto& ts = sums[s].types[t];
      Series se{ts.type + (sums.size() > 1 ? " (" + sums[s].levelling + ")" : ""), kTypeColour[t], s > 0, {}};
      for (const auto& b : by_distance ? ts.by_distance : ts.by_occlusion)
        se.y.push_back(b.detectable >= 5 ? b.recall : std::nan(""));
      series.push_back(se);
    }
  const auto& ref = by_distance ? sums[0].types[0].by_distance : sums[0].types[0].by_occlusion;
  auto labels = bin_labels(ref);
  if (!by_distance && !labels.empty()) labels.back() = short_num(ref.back().lo) + "-1";
  chart(by_distance ? "Recall against distance" : "Recall against occlusion", "recall", labels,
        by_distance ? "camera to part centre (m)" : "occluded share of the part in view", 1.0, series, path);
}

void plot_height_error(const std::vector<EvalSummary>& sums, const std::string& path) {
  if (sums.empty() || sums[0].types.empty()) throw Error(ErrorKind::empty, "nothing to plot", path);
  std::vector<Series> series;
  double ymax = 0.01;
  for (std::size_t s = 0; s < sums.size(); ++s)
    for (std::size_t t = 0; t < sums[s].types.size() && t < 3; ++t) {
      const auto& ts = sums[s].types[t];
      Series se{ts.type + (sums.size() > 1 ? " (" + sums[s].levelling + ")" : ""), kTypeColour[t], s > 0, {}};
      for (const auto& b : ts.by_distance) {
        se.y.push_back(b.height_err_m.n >= 5 ? b.height_err_m.median * 100 : std::nan(""));
        if (b.height_err_m.n >= 5) ymax = std::max(ymax, b.height_err_m.median * 100);
      }
      series.push_back(se);
    }
  ymax = std::ceil(ymax * 1.1);
  chart("Median height error against distance", "abs. error (cm)", bin_labels(sums[0].types[0].by_distance),
        "camera to part centre (m)", ymax, series, path);
}

void write_label_png(const SimResult& r, const std::string& path) {
  const Cloud& c = r.cloud;
  const int W = int(c.width), H = int(c.height);
  Img im(2 * W, H);
  float zmin = 1e9f, zmax = 0;
  for (const auto& p : c.xyz)
    if (Cloud::valid(p)) {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  const Rgb hues[8] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                       {255, 127, 14}, {23, 190, 207}, {227, 119, 194}, {188, 189, 34}};
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      const auto& p = c.xyz[i];
      if (!Cloud::valid(p)) {
        im.set(u, v, {0, 0, 0});
        im.set(W + u, v, {0, 0, 0});
        continue;
      }
      const double g = zmax > zmin ? 1.0 - 0.8 * (p.z() - zmin) / (zmax - zmin) : 1.0;
      const auto gg = std::uint8_t(std::lround(255 * g));
      im.set(u, v, {gg, gg, gg});
      const std::uint32_t l = c.label[i];
      const PartKind k = label_kind(l);
      Rgb col{128, 128, 128};
      if (k == PartKind::wall) col = {222, 205, 170};
      else if (k == PartKind::clutter) col = {250, 250, 250};
      else if (k != PartKind::floor) {
        const Rgb h = hues[(label_instance(l) - 1) % 8];
        const double f = 0.55 + 0.45 * double((label_part(l) * 5) % 8) / 7.0;  // per part
        col = {std::uint8_t(h.r * f), std::uint8_t(h.g * f), std::uint8_t(h.b * f)};
      }
      im.set(W + u, v, col);
    }
  im.save(path);
}

}  // namespace domus::sim
