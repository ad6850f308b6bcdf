// Test helpers: write small synthetic PCD / PLY / PNG files with known content, without PCL,
// so that the input stage can be checked against exact expected values (and so that corrupt
// variants can be produced byte by byte).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace domus::test {

struct SynthPoint {
  float x = 0.f, y = 0.f, z = 0.f;  // [m]
  std::uint32_t rgb = 0;            // 0x00RRGGBB
  std::uint32_t label = 0;
};

enum class PcdEncoding { ascii, binary, binary_compressed };

struct PcdOptions {
  PcdEncoding encoding = PcdEncoding::binary;
  bool rgb = false;           // write an rgb field
  bool rgb_as_float = true;   // rgb as packed float (F 4) instead of U 4
  bool label = false;         // write a label field (U 4)
  bool padding = false;       // add an unrelated field before x ("intensity", F 4, count 1)
  std::uint32_t width = 0;    // 0: number of points
  std::uint32_t height = 1;
};

// Writes `pts` (row-major when organized) as a PCD v0.7 file.
void write_pcd(const std::string& path, const std::vector<SynthPoint>& pts,
               const PcdOptions& opt);

// The PCD file bytes that write_pcd would write.
std::string pcd_bytes(const std::vector<SynthPoint>& pts, const PcdOptions& opt);

// LZF compression (the codec of binary_compressed PCD), greedy with a hash of 3 bytes.
std::string lzf_compress(const std::string& in);

struct PlyOptions {
  bool binary = false;        // binary_little_endian instead of ascii
  bool color = false;         // red green blue (uchar)
  bool double_xyz = false;    // x y z as double
  bool faces = false;         // add a face element after the vertices (one triangle)
};
void write_ply(const std::string& path, const std::vector<SynthPoint>& pts,
               const PlyOptions& opt);

// Writes a single-channel PNG with the given bit depth (8 or 16), row-major values.
void write_gray_png(const std::string& path, std::uint32_t width, std::uint32_t height,
                    const std::vector<std::uint16_t>& values, int bit_depth = 16,
                    bool interlaced = false);

// Writes a 16-bit RGB PNG (every sample = `value`), for "not a depth image" checks.
void write_rgb16_png(const std::string& path, std::uint32_t width, std::uint32_t height,
                     std::uint16_t value);

// Writes raw bytes.
void write_bytes(const std::string& path, const std::string& bytes);
std::string read_bytes(const std::string& path);

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace domus::test
