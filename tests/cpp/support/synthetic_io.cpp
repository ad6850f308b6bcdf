#include "support/synthetic_io.hpp"

#include <png.h>
#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace domus::test {
namespace {

template <typename T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian host (x86-64, aarch64)
  out.append(b, sizeof(T));
}

std::string fmt_float(float v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
  return b;
}

float bits_to_float(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

}  // namespace

std::string lzf_compress(const std::string& in) {
  const std::size_t n = in.size();
  std::string out;
  std::vector<long long> table(1 << 14, -1);
  std::size_t lit_start = 0, i = 0;
  auto flush_literals = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t k = std::min<std::size_t>(32, end - lit_start);
      out += static_cast<char>(k - 1);
      out.append(in, lit_start, k);
      lit_start += k;
    }
  };
  auto byte = [&](std::size_t k) { return static_cast<unsigned char>(in[k]); };
  while (i + 2 < n) {
    const unsigned h = ((byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2)) * 2654435761u) >> 18;
    const long long cand = table[h & 0x3fff];
    table[h & 0x3fff] = static_cast<long long>(i);
    if (cand >= 0 && i - static_cast<std::size_t>(cand) <= 8192 &&
        in.compare(static_cast<std::size_t>(cand), 3, in, i, 3) == 0) {
      const std::size_t c = static_cast<std::size_t>(cand);
      std::size_t len = 3;
      while (i + len < n && len < 264 && in[c + len] == in[i + len]) ++len;
      flush_literals(i);
      const std::size_t off = i - c - 1;
      const std::size_t l = len - 2;
      if (l < 7) {
        out += static_cast<char>((l << 5) | (off >> 8));
      } else {
        out += static_cast<char>((7 << 5) | (off >> 8));
        out += static_cast<char>(l - 7);
      }
      out += static_cast<char>(off & 0xff);
      i += len;
      lit_start = i;
    } else {
      ++i;
    }
  }
  flush_literals(n);
  return out;
}

std::string pcd_bytes(const std::vector<SynthPoint>& pts, const PcdOptions& opt) {
  const std::uint32_t width = opt.width ? opt.width : static_cast<std::uint32_t>(pts.size());
  struct Field {
    std::string name;
    char type;
  };
  std::vector<Field> fields;
  if (opt.padding) fields.push_back({"intensity", 'F'});
  fields.push_back({"x", 'F'});
  fields.push_back({"y", 'F'});
  fields.push_back({"z", 'F'});
  if (opt.rgb) fields.push_back({"rgb", opt.rgb_as_float ? 'F' : 'U'});
  if (opt.label) fields.push_back({"label", 'U'});

  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format (synthetic test fixture)\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h << ' ' << f.name;
  h << "\nSIZE";
  for (std::size_t i = 0; i < fields.size(); ++i) h << " 4";
  h << "\nTYPE";
  for (const auto& f : fields) h << ' ' << f.type;
  h << "\nCOUNT";
  for (std::size_t i = 0; i < fields.size(); ++i) h << " 1";
  h << "\nWIDTH " << width << "\nHEIGHT " << opt.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << pts.size() << "\nDATA "
    << (opt.encoding == PcdEncoding::ascii    ? "ascii"
        : opt.encoding == PcdEncoding::binary ? "binary"
                                              : "binary_compressed")
    << "\n";
  std::string out = h.str();

  // One value of field f of point p, as 4 raw bytes.
  auto raw = [&](const SynthPoint& p, const Field& f) -> std::uint32_t {
    std::uint32_t u = 0;
    if (f.name == "intensity") {
      const float v = 0.5f;
      std::memcpy(&u, &v, 4);
    } else if (f.name == "x") {
      std::memcpy(&u, &p.x, 4);
    } else if (f.name == "y") {
      std::memcpy(&u, &p.y, 4);
    } else if (f.name == "z") {
      std::memcpy(&u, &p.z, 4);
    } else if (f.name == "rgb") {
      u = p.rgb;
    } else if (f.name == "label") {
      u = p.label;
    }
    return u;
  };

  switch (opt.encoding) {
    case PcdEncoding::ascii:
      for (const auto& p : pts) {
        for (std::size_t k = 0; k < fields.size(); ++k) {
          const Field& f = fields[k];
          if (k) out += ' ';
          if (f.type == 'U')  // (PCL itself writes packed rgb in ascii files as U 4)
            out += std::to_string(raw(p, f));
          else
            out += fmt_float(bits_to_float(raw(p, f)));
        }
        out += '\n';
      }
      break;
    case PcdEncoding::binary:
      for (const auto& p : pts)
        for (const auto& f : fields) put(out, raw(p, f));
      break;
    case PcdEncoding::binary_compressed: {
      std::string soa;  // binary_compressed stores the fields one after the other
      for (const auto& f : fields)
        for (const auto& p : pts) put(soa, raw(p, f));
      const std::string z = lzf_compress(soa);
      put(out, static_cast<std::uint32_t>(z.size()));
      put(out, static_cast<std::uint32_t>(soa.size()));
      out += z;
      break;
    }
  }
  return out;
}

void write_pcd(const std::string& path, const std::vector<SynthPoint>& pts,
               const PcdOptions& opt) {
  write_bytes(path, pcd_bytes(pts, opt));
}

void write_ply(const std::string& path, const std::vector<SynthPoint>& pts,
               const PlyOptions& opt) {
  std::ostringstream h;
  h << "ply\nformat " << (opt.binary ? "binary_little_endian" : "ascii") << " 1.0\n"
    << "comment synthetic test fixture\nelement vertex " << pts.size() << "\n";
  const char* t = opt.double_xyz ? "double" : "float";
  h << "property " << t << " x\nproperty " << t << " y\nproperty " << t << " z\n";
  if (opt.color) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (opt.faces) h << "element face 1\nproperty list uchar int vertex_indices\n";
  h << "end_header\n";
  std::string out = h.str();
  for (const auto& p : pts) {
    const unsigned r = (p.rgb >> 16) & 0xff, g = (p.rgb >> 8) & 0xff, b = p.rgb & 0xff;
    if (opt.binary) {
      if (opt.double_xyz) {
        put(out, static_cast<double>(p.x));
        put(out, static_cast<double>(p.y));
        put(out, static_cast<double>(p.z));
      } else {
        put(out, p.x);
        put(out, p.y);
        put(out, p.z);
      }
      if (opt.color) {
        out += static_cast<char>(r);
        out += static_cast<char>(g);
        out += static_cast<char>(b);
      }
    } else {
      out += fmt_float(p.x) + " " + fmt_float(p.y) + " " + fmt_float(p.z);
      if (opt.color) out += " " + std::to_string(r) + " " + std::to_string(g) + " " + std::to_string(b);
      out += "\n";
    }
  }
  if (opt.faces) {
    if (opt.binary) {
      out += static_cast<char>(3);
      for (std::int32_t k = 0; k < 3; ++k) put(out, k);
    } else {
      out += "3 0 1 2\n";
    }
  }
  write_bytes(path, out);
}

namespace {

// Writes `values` (samples, row-major, `channels` per pixel) as a PNG.
void write_png(const std::string& path, std::uint32_t width, std::uint32_t height,
               const std::vector<std::uint16_t>& values, int bit_depth, int color_type,
               int channels, bool interlaced) {
  if (values.size() != std::size_t(width) * height * channels)
    throw std::invalid_argument("write_png: wrong number of values");
  const std::size_t bytes = bit_depth == 16 ? 2 : 1;
  std::vector<unsigned char> buf(values.size() * bytes);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (bit_depth == 16) {
      buf[2 * i] = static_cast<unsigned char>(values[i] >> 8);
      buf[2 * i + 1] = static_cast<unsigned char>(values[i] & 0xff);
    } else {
      buf[i] = static_cast<unsigned char>(values[i]);
    }
  }
  std::vector<png_bytep> rows(height);
  const std::size_t stride = std::size_t(width) * channels * bytes;
  for (std::uint32_t v = 0; v < height; ++v) rows[v] = buf.data() + v * stride;

  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("write_png: cannot create " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("write_png: libpng failed for " + path);
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, bit_depth, color_type,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (interlaced) png_set_interlace_handling(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace

void write_gray_png(const std::string& path, std::uint32_t width, std::uint32_t height,
                    const std::vector<std::uint16_t>& values, int bit_depth, bool interlaced) {
  write_png(path, width, height, values, bit_depth, PNG_COLOR_TYPE_GRAY, 1, interlaced);
}

void write_rgb16_png(const std::string& path, std::uint32_t width, std::uint32_t height,
                     std::uint16_t value) {
  write_png(path, width, height, std::vector<std::uint16_t>(std::size_t(width) * height * 3, value),
            16, PNG_COLOR_TYPE_RGB, 3, false);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("write_bytes: cannot write " + path);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "domus_test_XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("TempDir: mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace domus::test
