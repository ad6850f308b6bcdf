// Internal to the simulator: the scene as triangle meshes, one per labelled part, each with
// the samples of its reference surface (what "visible fraction" is measured on).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "domus/simulate.hpp"

namespace domus::sim::detail {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;           // base frame [m]
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> triangles;
  void append(const Mesh& m);
};

// A surface sample: point, outward unit normal, the area it stands for [m^2].
struct Sample {
  Eigen::Vector3f p, n;
  float area;
};

struct ModelPart {
  PartKind kind = PartKind::none;
  std::string name;
  std::uint32_t label = 0;
  Mesh mesh;
  std::vector<Sample> samples;  // reference surface
  bool horizontal = false;      // reference surface = top face, height = top_z_m
  double top_z_m = 0;
  Eigen::AlignedBox3d bbox;
};

struct ModelInstance {
  std::uint32_t instance = 0;
  std::string cls;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_deg = 0;
  std::map<std::string, double> dims;
  std::vector<ModelPart> parts;
};

// All instances: the room (0), furniture (1..), clutter (after). Throws domus::Error.
std::vector<ModelInstance> build_model(const SceneDescription& scene);

// The dimensions of a piece: class defaults overridden by spec.dims, checked against the
// ranges (domus::Error(domain) when outside or unknown).
std::map<std::string, double> resolved_dims(const FurnitureSpec& spec);

// ---------------------------------------------------------------- seeded random numbers
// std::mt19937_64 is specified bit for bit by the standard; the distributions below are our
// own (the standard library's are implementation-defined), so a seed gives the same numbers
// with any compiler.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double uniform() { return double(gen_() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) { return lo + int(uniform() * double(hi - lo + 1)); }  // [lo, hi]
  double normal();  // standard normal (Marsaglia polar method)
  bool chance(double p) { return uniform() < p; }

 private:
  std::mt19937_64 gen_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// SplitMix64: decorrelated seeds for sub-streams (per image row, per scene).
std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b);

}  // namespace domus::sim::detail
