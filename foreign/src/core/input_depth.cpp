// Input stage, depth images: a 16-bit grayscale PNG back-projected into an organized cloud.
#include <png.h>

#include <array>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "input_detail.hpp"

namespace domus {
namespace {

[[noreturn]] void bad_format(const std::string& path, const std::string& what) {
  throw Error(ErrorKind::format, path + ": " + what, path);
}

// What libpng reports through its error callback before it long-jumps back.
struct PngErrorSink {
  char message[256];
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  if (sink != nullptr) {
    std::snprintf(sink->message, sizeof sink->message, "%s", msg ? msg : "unknown libpng error");
  }
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Result of decoding; filled through a pointer so that nothing the caller owns lives in the
// frame that calls setjmp.
struct DecodedPng {
  std::uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
  std::vector<std::uint16_t> pixels;  // row-major, host byte order
  std::vector<unsigned char> raw;     // decoded image as stored (big-endian samples)
  std::vector<png_bytep> rows;        // row pointers into raw
};

// Returns an empty string on success, otherwise libpng's or our message. Only plain C state
// lives in this frame across setjmp/longjmp.
std::string decode_png(std::FILE* file, DecodedPng* out) {
  PngErrorSink sink{};
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  if (png == nullptr) return "libpng could not allocate its reader";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "libpng could not allocate its reader";
  }
  // `stage` is written after setjmp and read after a longjmp, hence volatile.
  volatile int stage = 0;  // 0 = reading, 1 = not 16-bit, 2 = not grayscale, 3 = too large
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return sink.message[0] != '\0' ? std::string(sink.message) : std::string("corrupt PNG");
  }
  png_init_io(png, file);
  png_read_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->bit_depth = png_get_bit_depth(png, info);
  out->color_type = png_get_color_type(png, info);
  if (out->bit_depth != 16) stage = 1;
  else if (out->color_type != PNG_COLOR_TYPE_GRAY) stage = 2;
  else if (std::uint64_t(out->width) * out->height > (std::uint64_t{1} << 28)) stage = 3;
  if (stage == 0) {
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const std::size_t rowbytes = png_get_rowbytes(png, info);
    if (rowbytes < 2 * std::size_t(out->width)) {
      png_destroy_read_struct(&png, &info, nullptr);
      return "unexpected PNG row size";
    }
    out->raw.assign(rowbytes * out->height, 0);
    out->rows.resize(out->height);
    for (std::uint32_t v = 0; v < out->height; ++v) out->rows[v] = out->raw.data() + v * rowbytes;
    png_read_image(png, out->rows.data());
    png_read_end(png, nullptr);
    const std::size_t w = out->width;
    out->pixels.resize(w * out->height);
    for (std::uint32_t v = 0; v < out->height; ++v) {
      const unsigned char* src = out->rows[v];
      std::uint16_t* dst = out->pixels.data() + v * w;
      for (std::size_t u = 0; u < w; ++u)
        dst[u] = static_cast<std::uint16_t>((src[2 * u] << 8) | src[2 * u + 1]);
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  switch (stage) {
    case 1:
      return "depth must be a 16-bit PNG, this one has " + std::to_string(out->bit_depth) +
             "-bit samples";
    case 2:
      return "depth must be a single-channel (grayscale) 16-bit PNG, this one has colour type " +
             std::to_string(out->color_type) +
             (out->color_type == PNG_COLOR_TYPE_RGB         ? " (RGB)"
              : out->color_type == PNG_COLOR_TYPE_RGB_ALPHA ? " (RGBA)"
              : out->color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? " (gray+alpha)"
              : out->color_type == PNG_COLOR_TYPE_PALETTE    ? " (palette)"
                                                             : "");
    case 3:
      return "image too large (" + std::to_string(out->width) + " x " +
             std::to_string(out->height) + ")";
    default:
      return {};
  }
}

void require(bool ok, const std::string& name, const std::string& what, double value) {
  if (!ok) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", value);
    throw Error(ErrorKind::domain, "depth image parameter " + name + " " + what + ", got " + buf,
                name);
  }
}

// Metres for every possible 16-bit value (NaN = invalid).
std::vector<float> depth_table(const DepthImageParams& p) {
  std::vector<float> t(65536);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t v = 0; v < 65536; ++v) {
    double d = 0.0;
    switch (p.encoding) {
      case DepthEncoding::scale: d = v * p.depth_scale_m; break;
      case DepthEncoding::tum: d = v / 5000.0; break;
      case DepthEncoding::millimetres: d = v / 1000.0; break;
      case DepthEncoding::sun: {
        const std::uint32_t r = ((v >> 3) | (v << 13)) & 0xFFFFu;
        d = r / 1000.0;
        break;
      }
    }
    // compared as stored: a depth that underflows to 0 in float (a scale of 1e-320 m) is none
    const float df = static_cast<float>(d);
    t[v] = (df > 0.0f && d <= p.max_depth_m) ? df : nan;
  }
  return t;
}

}  // namespace

void validate(const DepthImageParams& p) {
  // A focal length below a pixel or beyond 1e6 pixels, or a principal point farther than
  // 1e6 pixels, is no camera: the rays' directions overflow or lose every digit, and every
  // point comes out invalid (the simulator's camera has the same bounds).
  require(std::isfinite(p.fx) && p.fx >= 1.0 && p.fx <= 1e6, "fx", "must be a focal length in [1, 1e6] [pixels]",
          p.fx);
  require(std::isfinite(p.fy) && p.fy >= 1.0 && p.fy <= 1e6, "fy", "must be a focal length in [1, 1e6] [pixels]",
          p.fy);
  require(std::abs(p.cx) <= 1e6, "cx", "must be a principal point within 1e6 [pixels]", p.cx);
  require(std::abs(p.cy) <= 1e6, "cy", "must be a principal point within 1e6 [pixels]", p.cy);
  require(!std::isnan(p.max_depth_m) && p.max_depth_m > 0.0, "max_depth_m",
          "must be > 0 [m]", p.max_depth_m);
  // (checked whatever the encoding: a bad scale is a mistake even where it is not used)
  require(std::isfinite(p.depth_scale_m) && p.depth_scale_m > 0.0, "depth_scale_m",
          "must be a finite scale > 0 [m per unit]", p.depth_scale_m);
}

Cloud load_depth_png(const std::string& path, const DepthImageParams& params) {
  validate(params);
  input_detail::require_readable_file(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw Error(ErrorKind::permission, path + ": cannot open for reading", path);
  unsigned char sig[8] = {};
  const std::size_t got = std::fread(sig, 1, sizeof sig, f);
  if (got != sizeof sig || png_sig_cmp(sig, 0, sizeof sig) != 0) {
    std::fclose(f);
    bad_format(path, "not a PNG file");
  }
  std::rewind(f);
  DecodedPng img;
  const std::string err = decode_png(f, &img);
  std::fclose(f);
  if (!err.empty()) bad_format(path, err);
  if (img.width == 0 || img.height == 0) bad_format(path, "image has no pixels");

  const std::size_t w = img.width, h = img.height;
  const std::vector<float> table = depth_table(params);
  std::vector<float> ku(w), kv(h);
  for (std::size_t u = 0; u < w; ++u) ku[u] = static_cast<float>((u - params.cx) / params.fx);
  for (std::size_t v = 0; v < h; ++v) kv[v] = static_cast<float>((v - params.cy) / params.fy);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  Cloud c;
  c.source = path;
  c.xyz.resize(w * h);
  std::size_t valid = 0;
  for (std::size_t v = 0; v < h; ++v) {
    const std::uint16_t* row = img.pixels.data() + v * w;
    Eigen::Vector3f* out = c.xyz.data() + v * w;
    for (std::size_t u = 0; u < w; ++u) {
      const float z = table[row[u]];
      if (std::isnan(z)) {
        out[u] = Eigen::Vector3f(nan, nan, nan);
      } else {
        out[u] = Eigen::Vector3f(ku[u] * z, kv[v] * z, z);
        ++valid;
      }
    }
  }
  if (valid == 0)
    throw Error(ErrorKind::empty,
                path + ": no valid depth (every pixel is 0 or beyond " +
                    std::to_string(params.max_depth_m) + " m)",
                path);
  // Intrinsics of another image size: the defaults are a Kinect's at 640 x 480, and a
  // 1440 x 1080 frame read with them came out sheared, with "no floor found" as the only
  // sign. A principal point more than a quarter of the image away from its centre is no
  // camera's.
  const double mx = (static_cast<double>(w) - 1) / 2, my = (static_cast<double>(h) - 1) / 2;
  const bool cx_off = std::abs(params.cx - mx) > static_cast<double>(w) / 4;
  if (cx_off || (h > 1 && std::abs(params.cy - my) > static_cast<double>(h) / 4)) {
    const DepthImageParams d;  // the defaults, as the message names them
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  ": the principal point (cx, cy) = (%g, %g) pixels lies far from the centre (%g, %g) of this "
                  "%zu x %zu image; give the image's own intrinsics (fx, fy, cx, cy; the defaults %g, %g, "
                  "%g, %g are a Kinect's at 640 x 480)",
                  params.cx, params.cy, mx, my, w, h, d.fx, d.fy, d.cx, d.cy);
    throw Error(ErrorKind::domain, path + buf, cx_off ? "cx" : "cy");
  }
  if (h > 1) {
    c.width = img.width;
    c.height = img.height;
  } else {  // a single row is an unorganized cloud: keep only the valid points
    std::size_t k = 0;
    for (const auto& p : c.xyz)
      if (Cloud::valid(p)) c.xyz[k++] = p;
    c.xyz.resize(k);
    c.width = static_cast<std::uint32_t>(k);
    c.height = 1;
  }
  return c;
}

DepthEncoding parse_depth_encoding(const std::string& name) {
  std::string n;
  for (char ch : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (n == "tum") return DepthEncoding::tum;
  if (n == "mm" || n == "millimetres" || n == "millimeters") return DepthEncoding::millimetres;
  if (n == "sun") return DepthEncoding::sun;
  if (n == "scale") return DepthEncoding::scale;
  throw Error(ErrorKind::domain,
              "unknown depth encoding '" + name +
                  "' (expected tum, mm, millimetres, millimeters, sun or scale)",
              name);
}

}  // namespace domus
