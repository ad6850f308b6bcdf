// Input stage, point-cloud files: PCD and PLY into domus::Cloud.
//
// PCL does the decoding (ascii / binary / binary_compressed PCD, ascii / binary PLY) into a
// pcl::PCLPointCloud2 blob; the fields Domus needs (x y z, rgb or rgba, label) are then read
// straight out of the blob by offset and type. Before PCL sees a file its header is checked
// here, because PCL reacts to corrupt input (truncated data, bogus counts, garbage) with console
// messages, silently short clouds or worse; every such case becomes a domus::Error(format).
#include <algorithm>
#include <cerrno>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "input_detail.hpp"

namespace domus {

void check_cloud_shape(const Cloud& c) {
  const std::string what = c.source.empty() ? std::string("cloud") : c.source;
  const std::size_t n = c.xyz.size();
  if (c.organized() && static_cast<std::size_t>(c.width) * c.height != n)
    throw Error(ErrorKind::domain,
                what + ": an organized cloud of " + std::to_string(c.width) + " x " + std::to_string(c.height) +
                    " pixels holds " + std::to_string(n) + " points",
                "cloud");
  if (!c.rgb.empty() && c.rgb.size() != n)
    throw Error(ErrorKind::domain, what + ": " + std::to_string(c.rgb.size()) + " colours for " + std::to_string(n) + " points", "cloud");
  if (!c.label.empty() && c.label.size() != n)
    throw Error(ErrorKind::domain, what + ": " + std::to_string(c.label.size()) + " labels for " + std::to_string(n) + " points", "cloud");
}
namespace input_detail {

std::uintmax_t require_readable_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw Error(ErrorKind::existence, "empty file name", path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    if (ec == std::errc::permission_denied)
      throw Error(ErrorKind::permission, path + ": permission denied", path);
    throw Error(ErrorKind::existence, path + ": " + ec.message(), path);
  }
  if (!fs::exists(st)) throw Error(ErrorKind::existence, path + ": no such file", path);
  if (fs::is_directory(st))
    throw Error(ErrorKind::format, path + ": is a directory, not a file", path);
  if (!fs::is_regular_file(st))  // (a FIFO or device would block or stream forever)
    throw Error(ErrorKind::format, path + ": not a regular file", path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    const int err = errno;
    throw Error(ErrorKind::permission,
                path + ": cannot open for reading (" + std::strerror(err) + ")", path);
  }
  std::fclose(f);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(ErrorKind::permission, path + ": cannot stat (" + ec.message() + ")", path);
  return size;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string excerpt(const std::string& text, std::size_t max_len) {
  std::string out;
  for (unsigned char c : text) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace input_detail

namespace {

using input_detail::excerpt;

constexpr std::size_t kMaxHeaderBytes = 1u << 20;  // a header longer than 1 MiB is not a header
constexpr std::size_t kSmallHeaderBytes = 1u << 16;  // first read; enough for any usual header

[[noreturn]] void bad_format(const std::string& path, const std::string& what) {
  throw Error(ErrorKind::format, path + ": " + what, path);
}

// Reads at most `max_bytes` from the start of the file.
std::string read_prefix(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::permission, path + ": cannot open for reading", path);
  std::string buf(max_bytes, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(max_bytes));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

// Splits the header text into lines; `next` is the offset just past the line's '\n'.
struct LineCursor {
  const std::string& buf;
  std::size_t pos = 0;
  // Returns false at the end of the buffer.
  bool next_line(std::string& line) {
    if (pos >= buf.size()) return false;
    std::size_t nl = buf.find('\n', pos);
    if (nl == std::string::npos) nl = buf.size();
    line.assign(buf, pos, nl - pos);
    pos = nl < buf.size() ? nl + 1 : nl;
    return true;
  }
};

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream ss(line);
  std::string t;
  while (ss >> t) out.push_back(t);
  return out;
}

bool has_control_bytes(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return (c < 0x20 && c != '\t' && c != '\r') || c == 0x7f;
  });
}

std::uint64_t parse_count(const std::string& path, const std::string& token,
                          const std::string& what) {
  std::uint64_t v = 0;
  const char* b = token.data();
  const char* e = b + token.size();
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e)
    bad_format(path, what + " is not a non-negative integer ('" + excerpt(token) + "')");
  return v;
}

bool parse_real(const std::string& token) {
  const char* b = token.c_str();
  char* e = nullptr;
  errno = 0;
  (void)std::strtod(b, &e);
  return e != b && *e == '\0';
}

// Silences PCL's console while it parses a file: Domus reports problems as exceptions, and
// PCL's own messages would only duplicate them on stderr. Nested/concurrent use is counted.
class QuietPcl {
 public:
  QuietPcl() {
    std::lock_guard<std::mutex> lock(mutex());
    if (depth()++ == 0) {
      saved() = pcl::console::getVerbosityLevel();
      pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    }
  }
  ~QuietPcl() {
    std::lock_guard<std::mutex> lock(mutex());
    if (--depth() == 0) pcl::console::setVerbosityLevel(saved());
  }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& depth() {
    static int d = 0;
    return d;
  }
  static pcl::console::VERBOSITY_LEVEL& saved() {
    static pcl::console::VERBOSITY_LEVEL v = pcl::console::L_INFO;
    return v;
  }
};

// ------------------------------------------------------------------------------ PCD header

struct PcdField {
  std::string name;
  std::uint64_t size = 4;   // bytes per element
  char type = 'F';          // I, U or F
  std::uint64_t count = 1;  // elements per point
};

enum class PcdData { ascii, binary, binary_compressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  PcdData data = PcdData::ascii;
  std::uint64_t data_offset = 0;  // first byte after the DATA line [bytes from file start]
  std::uint64_t point_step = 0;   // bytes per point
  std::uint64_t values = 0;       // numbers per point (sum of counts)
};

// Whether `buf` holds a line starting with DATA (a quick scan, so that usual headers need only
// a small read).
bool has_data_line(const std::string& buf) {
  for (std::size_t pos = 0; pos < buf.size();) {
    std::size_t nl = buf.find('\n', pos);
    if (nl == std::string::npos) return false;
    std::size_t b = pos;
    while (b < nl && std::isspace(static_cast<unsigned char>(buf[b]))) ++b;
    if (buf.compare(b, 4, "DATA") == 0) return true;
    pos = nl + 1;
  }
  return false;
}

PcdHeader check_pcd_header(const std::string& path, std::uintmax_t file_size) {
  std::string buf = read_prefix(path, kSmallHeaderBytes);
  if (buf.size() == kSmallHeaderBytes && !has_data_line(buf))
    buf = read_prefix(path, kMaxHeaderBytes);
  if (buf.empty()) bad_format(path, "empty file");
  LineCursor cur{buf};
  PcdHeader h;
  bool seen_fields = false, seen_size = false, seen_type = false, seen_count = false;
  bool seen_width = false, seen_points = false, seen_data = false;
  std::vector<std::string> sizes, types, counts;
  std::string raw;
  int line_no = 0;
  while (!seen_data && cur.next_line(raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = "header line " + std::to_string(line_no);
    if (has_control_bytes(line))
      bad_format(path, "not a PCD file (binary bytes in " + where + ": '" + excerpt(line) + "')");
    std::vector<std::string> tok = tokens(line);
    const std::string& key = tok[0];
    const std::size_t nargs = tok.size() - 1;
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (nargs == 0) bad_format(path, "FIELDS line lists no field");
      h.fields.assign(nargs, PcdField{});
      for (std::size_t i = 0; i < nargs; ++i) h.fields[i].name = tok[i + 1];
      seen_fields = true;
    } else if (key == "SIZE") {
      if (!seen_fields) bad_format(path, "SIZE line before FIELDS line");
      sizes.assign(tok.begin() + 1, tok.end());
      seen_size = true;
    } else if (key == "TYPE") {
      if (!seen_size) bad_format(path, "TYPE line before SIZE line");
      types.assign(tok.begin() + 1, tok.end());
      seen_type = true;
    } else if (key == "COUNT") {
      if (!seen_type) bad_format(path, "COUNT line before TYPE line");
      counts.assign(tok.begin() + 1, tok.end());
      seen_count = true;
    } else if (key == "WIDTH") {
      if (nargs != 1) bad_format(path, "WIDTH line must hold one number");
      h.width = parse_count(path, tok[1], "WIDTH");
      seen_width = true;
    } else if (key == "HEIGHT") {
      if (nargs != 1) bad_format(path, "HEIGHT line must hold one number");
      h.height = parse_count(path, tok[1], "HEIGHT");
    } else if (key == "VIEWPOINT") {
      if (nargs != 7) bad_format(path, "VIEWPOINT line must hold 7 numbers (tx ty tz qw qx qy qz)");
      for (std::size_t i = 1; i <= 7; ++i)
        if (!parse_real(tok[i]))
          bad_format(path, "VIEWPOINT value '" + excerpt(tok[i]) + "' is not a number");
    } else if (key == "POINTS") {
      if (nargs != 1) bad_format(path, "POINTS line must hold one number");
      h.points = parse_count(path, tok[1], "POINTS");
      seen_points = true;
    } else if (key == "DATA") {
      if (nargs != 1) bad_format(path, "DATA line must name one encoding");
      if (tok[1] == "ascii")
        h.data = PcdData::ascii;
      else if (tok[1] == "binary")
        h.data = PcdData::binary;
      else if (tok[1] == "binary_compressed")
        h.data = PcdData::binary_compressed;
      else
        bad_format(path, "unknown DATA encoding '" + excerpt(tok[1]) +
                             "' (expected ascii, binary or binary_compressed)");
      h.data_offset = cur.pos;
      seen_data = true;
    } else {
      bad_format(path, (line_no == 1 ? std::string("not a PCD file (")
                                     : std::string("unexpected ")) +
                           where + ": '" + excerpt(line) + "'" + (line_no == 1 ? ")" : ""));
    }
  }
  if (!seen_data) {
    if (buf.size() >= kMaxHeaderBytes)
      bad_format(path, "no DATA line within the first 1 MiB (not a PCD file?)");
    bad_format(path, seen_fields ? "header ends before its DATA line (truncated file?)"
                                 : "not a PCD file (no FIELDS or DATA line)");
  }
  if (!seen_fields) bad_format(path, "header has no FIELDS line");
  if (!seen_size) bad_format(path, "header has no SIZE line");
  if (!seen_type) bad_format(path, "header has no TYPE line");
  if (!seen_width) bad_format(path, "header has no WIDTH line");
  if (!seen_points) bad_format(path, "header has no POINTS line");
  const std::size_t nf = h.fields.size();
  auto mismatch = [&](const char* what, std::size_t n) {
    bad_format(path, std::string(what) + " lists " + std::to_string(n) + " values but FIELDS lists " +
                         std::to_string(nf));
  };
  if (sizes.size() != nf) mismatch("SIZE", sizes.size());
  if (types.size() != nf) mismatch("TYPE", types.size());
  if (seen_count && counts.size() != nf) mismatch("COUNT", counts.size());
  for (std::size_t i = 0; i < nf; ++i) {
    PcdField& f = h.fields[i];
    f.size = parse_count(path, sizes[i], "SIZE of field '" + f.name + "'");
    if (types[i].size() != 1 || std::string("IUF").find(types[i][0]) == std::string::npos)
      bad_format(path, "TYPE of field '" + f.name + "' is '" + excerpt(types[i]) +
                           "' (expected I, U or F)");
    f.type = types[i][0];
    if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8)
      bad_format(path, "SIZE of field '" + f.name + "' is " + std::to_string(f.size) +
                           " (expected 1, 2, 4 or 8)");
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      bad_format(path, "float field '" + f.name + "' has SIZE " + std::to_string(f.size) +
                           " (expected 4 or 8)");
    if (seen_count) {
      f.count = parse_count(path, counts[i], "COUNT of field '" + f.name + "'");
      if (f.count == 0 || f.count > (1u << 20))
        bad_format(path, "COUNT of field '" + f.name + "' is " + std::to_string(f.count));
    }
    h.point_step += f.size * f.count;
    h.values += f.count;
  }
  for (const char* axis : {"x", "y", "z"}) {
    auto it = std::find_if(h.fields.begin(), h.fields.end(),
                           [&](const PcdField& f) { return f.name == axis; });
    if (it == h.fields.end()) bad_format(path, std::string("no '") + axis + "' field");
    if (it->type != 'F' || it->count != 1)
      bad_format(path, std::string("field '") + axis + "' must be a single float (F 4 or F 8)");
  }
  if (h.width > std::numeric_limits<std::uint32_t>::max() ||
      h.height > std::numeric_limits<std::uint32_t>::max())
    bad_format(path, "WIDTH or HEIGHT too large");
  if (h.height == 0) bad_format(path, "HEIGHT is 0");
  if (h.width * h.height != h.points)
    bad_format(path, "WIDTH x HEIGHT (" + std::to_string(h.width) + " x " +
                         std::to_string(h.height) + ") differs from POINTS (" +
                         std::to_string(h.points) + ")");
  if (h.points == 0)
    throw Error(ErrorKind::empty, path + ": the cloud is empty (the header declares zero points)", path);

  const std::uint64_t body = file_size > h.data_offset ? file_size - h.data_offset : 0;
  const std::uint64_t raw_bytes = h.points * h.point_step;
  if (h.points > (std::uint64_t{1} << 40) / std::max<std::uint64_t>(h.point_step, 1))
    bad_format(path, "POINTS (" + std::to_string(h.points) + ") is implausibly large");
  switch (h.data) {
    case PcdData::ascii:
      // Every value takes at least one character and one separator.
      if (body + 1 < h.points * h.values * 2)
        bad_format(path, "ascii data too short for " + std::to_string(h.points) +
                             " points (truncated file?)");
      break;
    case PcdData::binary:
      if (body < raw_bytes)
        bad_format(path, "binary data truncated: " + std::to_string(body) + " bytes for " +
                             std::to_string(h.points) + " points of " +
                             std::to_string(h.point_step) + " bytes (expected " +
                             std::to_string(raw_bytes) + ")");
      break;
    case PcdData::binary_compressed: {
      if (body < 8) bad_format(path, "binary_compressed data truncated (no size words)");
      std::ifstream in(path, std::ios::binary);
      in.seekg(static_cast<std::streamoff>(h.data_offset));
      unsigned char w[8];
      in.read(reinterpret_cast<char*>(w), 8);
      if (in.gcount() != 8) bad_format(path, "binary_compressed data truncated (no size words)");
      auto le32 = [](const unsigned char* p) {
        return std::uint64_t(p[0]) | std::uint64_t(p[1]) << 8 | std::uint64_t(p[2]) << 16 |
               std::uint64_t(p[3]) << 24;
      };
      const std::uint64_t compressed = le32(w), uncompressed = le32(w + 4);
      if (uncompressed != raw_bytes)
        bad_format(path, "binary_compressed data declares " + std::to_string(uncompressed) +
                             " uncompressed bytes, header implies " + std::to_string(raw_bytes));
      if (compressed == 0) bad_format(path, "binary_compressed data declares 0 compressed bytes");
      if (body - 8 < compressed)
        bad_format(path, "binary_compressed data truncated: " + std::to_string(body - 8) +
                             " of " + std::to_string(compressed) + " compressed bytes present");
      break;
    }
  }
  return h;
}

// Checks an ascii PCD body: exactly `points` non-empty lines of `values` numbers each.
// PCL tolerates short bodies and stray tokens; Domus does not.
void check_pcd_ascii_body(const std::string& path, const PcdHeader& h) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  std::string line;
  std::uint64_t n = 0;
  while (std::getline(in, line)) {
    std::size_t i = 0, ntok = 0;
    const std::size_t len = line.size();
    const char* text = line.c_str();
    while (i < len) {
      while (i < len && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i >= len) break;
      ++ntok;
      char* end = nullptr;
      (void)std::strtod(text + i, &end);
      const std::size_t stop = static_cast<std::size_t>(end - text);
      if (stop == i || (stop < len && !std::isspace(static_cast<unsigned char>(line[stop])))) {
        std::size_t e = i;
        while (e < len && !std::isspace(static_cast<unsigned char>(line[e]))) ++e;
        bad_format(path, "ascii data for point " + std::to_string(n) + " holds '" +
                             excerpt(line.substr(i, e - i)) + "', which is not a number");
      }
      i = stop;
    }
    if (ntok == 0) continue;
    ++n;
    if (n > h.points) break;
    if (ntok != h.values)
      bad_format(path, "ascii data for point " + std::to_string(n - 1) + " holds " +
                           std::to_string(ntok) + " values, expected " + std::to_string(h.values));
  }
  if (n != h.points)
    bad_format(path, "ascii data holds " + (n > h.points ? std::string("more than ") : std::string()) +
                         std::to_string(std::min(n, h.points)) + " points, header declares " +
                         std::to_string(h.points) + (n < h.points ? " (truncated file?)" : ""));
}

// ------------------------------------------------------------------------------ PLY header

std::uint64_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
      t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t row_bytes = 0;  // bytes per element in binary; valid only if !has_list
  bool has_list = false;
  std::vector<std::pair<std::string, std::string>> props;  // (name, type or "list")
  // per property, its bytes in binary: a fixed size, or for a list the sizes of its length
  // and of its items (size 0)
  struct Layout {
    std::uint8_t size = 0, count = 0, item = 0;
  };
  std::vector<Layout> layout;
};

struct PlyHeader {
  std::vector<PlyElement> elements;
  std::string format;            // ascii, binary_little_endian or binary_big_endian
  std::size_t vertex = 0;        // index of the vertex element
  std::uint64_t body_offset = 0;  // first byte after end_header [bytes from file start]
};

// for_cloud: also what a point cloud needs (float or double x, y, z; no per-vertex list; at
// least one vertex); a mesh's header is checked for its structure and sizes only.
PlyHeader check_ply_header(const std::string& path, std::uintmax_t file_size, bool for_cloud = true) {
  std::string buf = read_prefix(path, kSmallHeaderBytes);
  if (buf.size() == kSmallHeaderBytes && buf.find("end_header") == std::string::npos)
    buf = read_prefix(path, kMaxHeaderBytes);
  LineCursor cur{buf};
  std::string raw;
  if (!cur.next_line(raw) || trim(raw) != "ply")
    bad_format(path, "not a PLY file (first line is not 'ply')");
  PlyHeader hdr;
  std::vector<PlyElement>& elements = hdr.elements;
  std::string& format = hdr.format;
  bool end = false;
  int line_no = 1;
  while (!end && cur.next_line(raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    const std::string where = "header line " + std::to_string(line_no);
    if (has_control_bytes(line))
      bad_format(path, "binary bytes in PLY " + where + " (truncated or corrupt header)");
    std::vector<std::string> tok = tokens(line);
    const std::string& key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (tok.size() != 3 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" &&
                              tok[1] != "binary_big_endian"))
        bad_format(path, "unsupported PLY format line '" + excerpt(line) + "'");
      format = tok[1];
    } else if (key == "element") {
      if (tok.size() != 3) bad_format(path, "malformed PLY " + where + ": '" + excerpt(line) + "'");
      PlyElement e;
      e.name = tok[1];
      e.count = parse_count(path, tok[2], "PLY element '" + e.name + "' count");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) bad_format(path, "PLY property before any element (" + where + ")");
      PlyElement& e = elements.back();
      if (tok.size() == 5 && tok[1] == "list") {
        if (ply_type_size(tok[2]) == 0 || ply_type_size(tok[3]) == 0)
          bad_format(path, "unknown PLY list type in " + where + ": '" + excerpt(line) + "'");
        if (tok[2].find("float") != std::string::npos || tok[2] == "double")
          bad_format(path, "PLY list length type is " + tok[2] + ", not an integer type, in " + where);
        e.has_list = true;
        e.props.emplace_back(tok[4], "list");
        e.layout.push_back({0, static_cast<std::uint8_t>(ply_type_size(tok[2])), static_cast<std::uint8_t>(ply_type_size(tok[3]))});
      } else if (tok.size() == 3) {
        const std::uint64_t s = ply_type_size(tok[1]);
        if (s == 0) bad_format(path, "unknown PLY property type '" + excerpt(tok[1]) + "'");
        e.row_bytes += s;
        e.props.emplace_back(tok[2], tok[1]);
        e.layout.push_back({static_cast<std::uint8_t>(s), 0, 0});
      } else {
        bad_format(path, "malformed PLY " + where + ": '" + excerpt(line) + "'");
      }
    } else if (key == "end_header") {
      end = true;
    } else {
      bad_format(path, "unexpected PLY " + where + ": '" + excerpt(line) + "'");
    }
  }
  if (!end) bad_format(path, "PLY header has no end_header line (truncated file?)");
  if (format.empty()) bad_format(path, "PLY header has no format line");
  auto vit = std::find_if(elements.begin(), elements.end(),
                          [](const PlyElement& e) { return e.name == "vertex"; });
  if (vit == elements.end()) bad_format(path, "PLY file has no vertex element");
  // What PCL's point-cloud reader needs (a mesh goes to assimp, which takes integer
  // coordinates and per-vertex lists): PCL aborts the process on a per-vertex list whose
  // lengths vary, and a point cloud has no use for one, so all are refused.
  if (for_cloud) {
    for (const auto& prop : vit->props)
      if (prop.second == "list")
        bad_format(path, "PLY vertex element has a list property ('" + excerpt(prop.first) +
                             "'): per-vertex lists are not supported in point clouds");
    for (const char* axis : {"x", "y", "z"}) {
      auto pit = std::find_if(vit->props.begin(), vit->props.end(),
                              [&](const auto& p) { return p.first == axis; });
      if (pit == vit->props.end()) bad_format(path, std::string("PLY vertex has no '") + axis + "'");
      const std::string& t = pit->second;
      if (t != "float" && t != "float32" && t != "double" && t != "float64")
        bad_format(path, std::string("PLY vertex property '") + axis + "' is " + t +
                             " (expected float or double)");
    }
    if (vit->count == 0)
      throw Error(ErrorKind::empty, path + ": the cloud is empty (the PLY file declares zero vertices)", path);
  }
  if (vit->count > (std::uint64_t{1} << 34)) bad_format(path, "PLY vertex count implausibly large");
  const std::uint64_t body = file_size > cur.pos ? file_size - cur.pos : 0;
  if (format == "ascii") {
    if (body + 1 < vit->count * vit->props.size() * 2)
      bad_format(path, "ascii PLY data too short for " + std::to_string(vit->count) +
                           " vertices (truncated file?)");
  } else {
    // Bytes needed up to the end of the vertex element, when the sizes are fixed.
    std::uint64_t need = 0;
    bool known = true;
    for (auto it = elements.begin(); it != elements.end(); ++it) {
      if (it->has_list) {
        known = false;
        break;
      }
      need += it->count * it->row_bytes;
      if (it == vit) break;
    }
    if (known && body < need)
      bad_format(path, "binary PLY data truncated: " + std::to_string(body) + " bytes, vertices need " +
                           std::to_string(need));
  }
  hdr.vertex = static_cast<std::size_t>(vit - elements.begin());
  hdr.body_offset = cur.pos;
  return hdr;
}

// Checks an ascii PLY body up to the end of element `last`: one line per element, each
// property a number (a list: its length, then that many numbers). PCL's parser accepts
// non-numbers and short files.
void check_ply_ascii_body(const std::string& path, const PlyHeader& h, std::size_t last) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.body_offset));
  std::string line;
  for (std::size_t ei = 0; ei <= last; ++ei) {
    const PlyElement& el = h.elements[ei];
    for (std::uint64_t k = 0; k < el.count; ++k) {
      const std::string what = "PLY " + el.name + " " + std::to_string(k);
      do {
        if (!std::getline(in, line))
          bad_format(path, "ascii PLY data ends at " + what + " of " + std::to_string(el.count) +
                               " (truncated file?)");
      } while (trim(line).empty());
      const char* p = line.c_str();
      auto number = [&](double& v) {
        while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
        if (*p == '\0') return false;
        char* e = nullptr;
        v = std::strtod(p, &e);
        if (e == p || (*e != '\0' && !std::isspace(static_cast<unsigned char>(*e)))) {
          const char* t = p;
          while (*t && !std::isspace(static_cast<unsigned char>(*t))) ++t;
          bad_format(path, what + " holds '" + excerpt(std::string(p, t)) + "', which is not a number");
        }
        p = e;
        return true;
      };
      double v = 0.0;
      for (const auto& prop : el.props) {
        if (!number(v)) bad_format(path, what + " has too few values");
        if (prop.second == "list") {
          if (!(v >= 0.0 && v <= 1e6 && v == std::floor(v)))
            bad_format(path, what + " has a bad list length");
          for (long n = static_cast<long>(v); n > 0; --n)
            if (!number(v)) bad_format(path, what + " has too few values");
        }
      }
      if (number(v)) bad_format(path, what + " has too many values");
    }
  }
}

// Checks that a binary PLY body holds every element the header declares: the fixed-size ones
// by their size, those with lists element by element (each list's length read in the file's
// byte order). A truncated file is a format error naming the element it ends in.
void check_ply_binary_body(const std::string& path, const PlyHeader& h, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.body_offset));
  const bool big = h.format == "binary_big_endian";
  std::uint64_t at = h.body_offset;  // bytes from the file's start, checked against file_size
  auto ends = [&](const PlyElement& el, std::uint64_t k) {
    bad_format(path, "binary PLY data ends in " + el.name + " " + std::to_string(k) + " of " + std::to_string(el.count) +
                         " (truncated file?)");
  };
  for (const PlyElement& el : h.elements) {
    if (!el.has_list) {
      const std::uint64_t left = file_size - at;  // at <= file_size throughout
      if (el.row_bytes > 0 && el.count > left / el.row_bytes) ends(el, left / el.row_bytes);
      at += el.count * el.row_bytes;
      in.seekg(static_cast<std::streamoff>(at));
      continue;
    }
    // element by element, read in order (a seek per element would drop the stream's buffer)
    for (std::uint64_t k = 0; k < el.count; ++k)
      for (const PlyElement::Layout& l : el.layout) {
        std::uint64_t skip = l.size;
        if (l.size == 0) {
          unsigned char b[8] = {};
          if (file_size - at < l.count || !in.read(reinterpret_cast<char*>(b), l.count)) ends(el, k);
          at += l.count;
          std::uint64_t n = 0;
          for (int i = 0; i < l.count; ++i) n = (n << 8) | b[big ? i : l.count - 1 - i];
          skip = n * l.item;  // n < 2^32 (a count is at most 4 bytes), an item at most 8
        }
        if (file_size - at < skip) ends(el, k);
        at += skip;
        in.ignore(static_cast<std::streamsize>(skip));
      }
  }
}

// ------------------------------------------------------------------------------ blob -> Cloud

std::size_t field_type_size(std::uint8_t t) {
  using F = pcl::PCLPointField;
  switch (t) {
    case F::BOOL:
    case F::INT8:
    case F::UINT8:
      return 1;
    case F::INT16:
    case F::UINT16:
      return 2;
    case F::INT32:
    case F::UINT32:
    case F::FLOAT32:
      return 4;
    case F::INT64:
    case F::UINT64:
    case F::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
inline T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline double load_real(const std::uint8_t* p, std::uint8_t t) {
  using F = pcl::PCLPointField;
  switch (t) {
    case F::FLOAT32: return load<float>(p);
    case F::FLOAT64: return load<double>(p);
    case F::INT8: return load<std::int8_t>(p);
    case F::UINT8: return load<std::uint8_t>(p);
    case F::INT16: return load<std::int16_t>(p);
    case F::UINT16: return load<std::uint16_t>(p);
    case F::INT32: return load<std::int32_t>(p);
    case F::UINT32: return load<std::uint32_t>(p);
    case F::INT64: return static_cast<double>(load<std::int64_t>(p));
    case F::UINT64: return static_cast<double>(load<std::uint64_t>(p));
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

inline std::uint32_t load_label(const std::uint8_t* p, std::uint8_t t) {
  using F = pcl::PCLPointField;
  switch (t) {
    case F::BOOL:
    case F::UINT8: return load<std::uint8_t>(p);
    case F::INT8: return static_cast<std::uint32_t>(load<std::int8_t>(p));
    case F::UINT16: return load<std::uint16_t>(p);
    case F::INT16: return static_cast<std::uint32_t>(load<std::int16_t>(p));
    case F::UINT32: return load<std::uint32_t>(p);
    case F::INT32: return static_cast<std::uint32_t>(load<std::int32_t>(p));
    case F::UINT64: return static_cast<std::uint32_t>(load<std::uint64_t>(p));
    case F::INT64: return static_cast<std::uint32_t>(load<std::int64_t>(p));
    default: {
      const double v = load_real(p, t);
      return (std::isfinite(v) && v >= 0.0 && v <= 4294967295.0) ? static_cast<std::uint32_t>(v)
                                                                  : 0xFFFFFFFFu;
    }
  }
}

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& blob, const char* name,
                                     const std::string& path) {
  for (const auto& f : blob.fields) {
    if (f.name != name) continue;
    const std::size_t s = field_type_size(f.datatype);
    if (s == 0) bad_format(path, std::string("field '") + name + "' has an unknown type");
    if (f.count == 0 || f.offset + s * f.count > blob.point_step)
      bad_format(path, std::string("field '") + name + "' lies outside the point record");
    return &f;
  }
  return nullptr;
}

Cloud cloud_from_blob(const pcl::PCLPointCloud2& blob, const std::string& path) {
  using F = pcl::PCLPointField;
  const std::uint64_t n = std::uint64_t(blob.width) * blob.height;
  if (n == 0) bad_format(path, "no points");
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step)
    bad_format(path, "point data shorter than " + std::to_string(n) + " points");
  const F* fx = find_field(blob, "x", path);
  const F* fy = find_field(blob, "y", path);
  const F* fz = find_field(blob, "z", path);
  if (!fx || !fy || !fz) bad_format(path, "no x, y and z fields");
  for (const F* f : {fx, fy, fz})
    if (f->datatype != F::FLOAT32 && f->datatype != F::FLOAT64)
      bad_format(path, "field '" + f->name + "' must be float or double");
  const F* fc = find_field(blob, "rgb", path);
  if (!fc) fc = find_field(blob, "rgba", path);
  if (fc && field_type_size(fc->datatype) != 4)
    bad_format(path, "colour field '" + fc->name + "' must be 4 bytes (packed 0x00RRGGBB)");
  const F* fl = find_field(blob, "label", path);

  const bool organized = blob.height > 1;
  const std::size_t step = blob.point_step;
  const std::uint8_t* data = blob.data.data();
  const float nan = std::numeric_limits<float>::quiet_NaN();

  Cloud c;
  c.source = path;
  c.xyz.resize(n);
  if (fc) c.rgb.resize(n);
  if (fl) c.label.resize(n);

  // Fill everything, then drop invalid points of unorganized clouds in place.
  const bool all_f32 =
      fx->datatype == F::FLOAT32 && fy->datatype == F::FLOAT32 && fz->datatype == F::FLOAT32;
  const std::size_t ox = fx->offset, oy = fy->offset, oz = fz->offset;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = data + i * step;
    Eigen::Vector3f q;
    if (all_f32) {
      q = Eigen::Vector3f(load<float>(p + ox), load<float>(p + oy), load<float>(p + oz));
    } else {
      q = Eigen::Vector3f(static_cast<float>(load_real(p + ox, fx->datatype)),
                          static_cast<float>(load_real(p + oy, fy->datatype)),
                          static_cast<float>(load_real(p + oz, fz->datatype)));
    }
    const bool ok = Cloud::valid(q);
    if (!organized && !ok) continue;
    const std::size_t j = organized ? i : kept;
    c.xyz[j] = ok ? q : Eigen::Vector3f(nan, nan, nan);
    if (fc) c.rgb[j] = load<std::uint32_t>(p + fc->offset) & 0x00FFFFFFu;
    if (fl) c.label[j] = load_label(p + fl->offset, fl->datatype);
    kept += ok ? 1 : 0;
  }
  if (kept == 0)
    throw Error(ErrorKind::empty,
                path + ": no valid point (all " + std::to_string(n) +
                    " points are NaN, infinite or 0,0,0)",
                path);
  if (organized) {
    c.width = blob.width;
    c.height = blob.height;
  } else {
    c.xyz.resize(kept);
    if (fc) c.rgb.resize(kept);
    if (fl) c.label.resize(kept);
    c.width = static_cast<std::uint32_t>(kept);
    c.height = 1;
  }
  return c;
}

// Reads a file already checked by our header checks with PCL's reader (console silenced);
// any PCL failure becomes a format error naming `what` and, on a bad return code, `why`.
template <typename Reader>
pcl::PCLPointCloud2 read_with_pcl(const std::string& path, const char* what, const char* why) {
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int rc = -1;
  try {
    QuietPcl quiet;
    Reader reader;
    rc = reader.read(path, blob, origin, orientation, version, 0);
  } catch (const std::exception& e) {
    bad_format(path, std::string("PCL could not read the ") + what + " data (" + e.what() + ")");
  }
  if (rc < 0) bad_format(path, std::string("PCL could not read the ") + what + " data (" + why + ")");
  return blob;
}

Cloud load_pcd(const std::string& path, std::uintmax_t file_size) {
  const PcdHeader h = check_pcd_header(path, file_size);
  if (h.data == PcdData::ascii) check_pcd_ascii_body(path, h);
  const pcl::PCLPointCloud2 blob =
      read_with_pcl<pcl::PCDReader>(path, "PCD", "corrupt data section");
  if (std::uint64_t(blob.width) * blob.height != h.points)
    bad_format(path, "PCL read " + std::to_string(std::uint64_t(blob.width) * blob.height) +
                         " points, header declares " + std::to_string(h.points));
  return cloud_from_blob(blob, path);
}

Cloud load_ply(const std::string& path, std::uintmax_t file_size) {
  const PlyHeader h = check_ply_header(path, file_size);
  if (h.format == "ascii") check_ply_ascii_body(path, h, h.vertex);
  const pcl::PCLPointCloud2 blob =
      read_with_pcl<pcl::PLYReader>(path, "PLY", "corrupt or truncated file");
  Cloud c = cloud_from_blob(blob, path);
  for (const PlyElement& e : h.elements)
    if (e.name == "face") c.mesh_faces += e.count;
  return c;
}

}  // namespace

void input_detail::check_mesh_file(const std::string& path) {
  const std::uintmax_t size = require_readable_file(path);
  const std::string ext = lower_extension(path);
  if (ext == ".ply") {
    const PlyHeader h = check_ply_header(path, size, false);
    if (h.format == "ascii")
      check_ply_ascii_body(path, h, h.elements.size() - 1);
    else
      check_ply_binary_body(path, h, size);
  } else if (ext == ".stl") {
    // binary STL: an 80-byte header, the triangle count, 50 bytes a triangle. A file of exactly
    // that size is binary (even when its header starts with "solid", as some exporters write);
    // else one that starts with "solid" (after blanks) is ascii, which declares no size;
    // anything else is a binary one cut short.
    const std::string head = read_prefix(path, 84);
    std::uint64_t n = 0;
    if (head.size() == 84)
      for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(head[80 + i]);
    if (head.size() == 84 && size == 84 + 50 * n) return;
    const std::size_t text = head.find_first_not_of(" \t\r\n");
    if (text != std::string::npos && head.compare(text, 5, "solid") == 0) return;
    if (head.size() < 84) bad_format(path, "binary STL shorter than its 84-byte header (truncated file?)");
    if (size < 84 + 50 * n)
      bad_format(path, "binary STL data ends at triangle " + std::to_string((size - 84) / 50) + " of " +
                           std::to_string(n) + " (truncated file?)");
  }
}

Cloud load_cloud(const std::string& path) {
  const std::uintmax_t size = input_detail::require_readable_file(path);
  const std::string ext = input_detail::lower_extension(path);
  if (ext == ".pcd") return load_pcd(path, size);
  if (ext == ".ply") return load_ply(path, size);
  throw Error(ErrorKind::format,
              path + ": unsupported point-cloud file type '" + ext + "' (expected .pcd or .ply, or a 16-bit depth .png read with its intrinsics)",
              path);
}

}  // namespace domus
