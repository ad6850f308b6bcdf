// The simulator's furniture: the six parametric classes of the core paper built from boxes and
// cylinders, meshes read with assimp, clutter, walls and the floor (docs/simulation.md).
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "domus/error.hpp"
#include "input_detail.hpp"
#include "sim_model.hpp"

namespace domus::sim {

const char* to_string(PartKind k) {
  switch (k) {
    case PartKind::none: return "none";
    case PartKind::floor: return "floor";
    case PartKind::wall: return "wall";
    case PartKind::clutter: return "clutter";
    case PartKind::mesh: return "mesh";
    case PartKind::top: return "top";
    case PartKind::leg: return "leg";
    case PartKind::seat: return "seat";
    case PartKind::backrest: return "backrest";
    case PartKind::arm: return "arm";
    case PartKind::front: return "front";
    case PartKind::side: return "side";
    case PartKind::back: return "back";
    case PartKind::mattress: return "mattress";
    case PartKind::headboard: return "headboard";
    case PartKind::footboard: return "footboard";
    case PartKind::shelf: return "shelf";
    case PartKind::base: return "base";
  }
  return "none";
}

PartKind parse_part_kind(const std::string& name) {
  for (int k = 0; k < 256; ++k) {
    const char* s = to_string(PartKind(k));
    if ((k == 0 || std::string(s) != "none") && name == s) return PartKind(k);
  }
  throw Error(ErrorKind::domain, "unknown part kind '" + name + "'", name);
}

const char* expected_component_type(PartKind k) {
  switch (k) {
    case PartKind::top: case PartKind::seat: case PartKind::mattress: case PartKind::shelf:
      return "horizontal";
    case PartKind::leg: return "leg";
    case PartKind::wall: case PartKind::backrest: case PartKind::arm: case PartKind::front:
    case PartKind::side: case PartKind::back: case PartKind::headboard: case PartKind::footboard:
    case PartKind::base:
      return "vertical";
    default: return "";
  }
}

const char* to_string(FurnitureClass c) {
  switch (c) {
    case FurnitureClass::dining_table: return "dining_table";
    case FurnitureClass::chair: return "chair";
    case FurnitureClass::couch: return "couch";
    case FurnitureClass::centre_table: return "centre_table";
    case FurnitureClass::bed: return "bed";
    case FurnitureClass::chest_of_drawers: return "chest_of_drawers";
    case FurnitureClass::mesh: return "mesh";
  }
  return "mesh";
}

const char* to_string(ClutterShape s) {
  switch (s) {
    case ClutterShape::cup: return "cup";
    case ClutterShape::book: return "book";
    case ClutterShape::box: return "box";
  }
  return "box";
}

FurnitureClass parse_furniture_class(const std::string& name) {
  for (int c = 0; c <= int(FurnitureClass::mesh); ++c)
    if (name == to_string(FurnitureClass(c))) return FurnitureClass(c);
  throw Error(ErrorKind::domain,
              "unknown furniture class '" + name +
                  "' (expected dining_table, chair, couch, centre_table, bed, chest_of_drawers or mesh)",
              name);
}

// Ranges: ordinary furniture norms (Neufert, Architects' Data; EN 1729 / EN 527 seat and table
// heights; the European standard mattress sizes) — see docs/simulation.md, "Dimensions".
const std::vector<DimensionRange>& dimension_ranges(FurnitureClass c) {
  static const std::vector<DimensionRange> table = {
      {"length", 1.10, 1.80, 1.40, "top, along the piece's y axis"},
      {"depth", 0.75, 1.00, 0.85, "top, along x"},
      {"height", 0.70, 0.78, 0.74, "floor to the top's upper face"},
      {"top_thickness", 0.02, 0.05, 0.03, ""},
      {"leg_size", 0.04, 0.08, 0.06, "square legs"},
      {"leg_inset", 0.02, 0.12, 0.05, "from the top's edges"}};
  static const std::vector<DimensionRange> chair = {
      {"seat_width", 0.40, 0.50, 0.44, ""},
      {"seat_depth", 0.38, 0.50, 0.44, ""},
      {"seat_height", 0.42, 0.48, 0.45, "floor to the seat's upper face"},
      {"seat_thickness", 0.02, 0.05, 0.03, ""},
      {"back_height", 0.30, 0.50, 0.40, "backrest above the seat"},
      {"back_thickness", 0.02, 0.04, 0.025, ""},
      {"leg_size", 0.025, 0.045, 0.035, "square legs"}};
  static const std::vector<DimensionRange> couch = {
      {"length", 1.40, 2.30, 1.90, "along y, arms included"},
      {"depth", 0.80, 0.98, 0.88, ""},
      {"seat_height", 0.40, 0.48, 0.43, "floor to the cushion's upper face"},
      {"base_height", 0.18, 0.30, 0.25, "floor to the top of the base under the cushion"},
      {"back_height", 0.72, 0.92, 0.82, "floor to the top of the backrest"},
      {"back_thickness", 0.15, 0.28, 0.20, ""},
      {"arm_height", 0.55, 0.70, 0.62, "floor to the top of the arms"},
      {"arm_width", 0.08, 0.25, 0.15, ""},
      {"clearance", 0.02, 0.10, 0.05, "floor to the bottom of the base (feet)"}};
  static const std::vector<DimensionRange> centre = {
      {"length", 0.80, 1.30, 1.00, "along y"},
      {"depth", 0.45, 0.75, 0.60, ""},
      {"height", 0.35, 0.48, 0.42, "floor to the top's upper face"},
      {"top_thickness", 0.02, 0.05, 0.03, ""},
      {"leg_size", 0.03, 0.07, 0.05, "square legs"},
      {"shelf_height", 0.0, 0.20, 0.0, "upper face of a lower shelf, 0 = none"}};
  static const std::vector<DimensionRange> bed = {
      {"width", 0.90, 1.80, 1.40, "along y"},
      {"length", 1.90, 2.10, 2.00, "along x, foot at -x"},
      {"mattress_top", 0.45, 0.62, 0.52, "floor to the mattress's upper face"},
      {"mattress_thickness", 0.14, 0.25, 0.18, ""},
      {"frame_thickness", 0.02, 0.04, 0.03, "side and foot boards"},
      {"headboard_height", 0.85, 1.25, 1.00, "floor to the top of the headboard"},
      {"footboard_height", 0.0, 0.80, 0.0, "floor to the top of a raised footboard, 0 = none"}};
  static const std::vector<DimensionRange> chest = {
      {"width", 0.60, 1.20, 0.80, "along y"},
      {"depth", 0.40, 0.55, 0.45, ""},
      {"height", 0.70, 1.20, 0.85, "floor to the top's upper face"},
      {"panel_thickness", 0.015, 0.025, 0.018, ""},
      {"plinth", 0.0, 0.10, 0.04, "front panel starts this high"},
      {"drawers", 2, 6, 4, "number of drawers (one handle each)"}};
  static const std::vector<DimensionRange> none;
  switch (c) {
    case FurnitureClass::dining_table: return table;
    case FurnitureClass::chair: return chair;
    case FurnitureClass::couch: return couch;
    case FurnitureClass::centre_table: return centre;
    case FurnitureClass::bed: return bed;
    case FurnitureClass::chest_of_drawers: return chest;
    case FurnitureClass::mesh: return none;
  }
  return none;
}

namespace detail {

void Mesh::append(const Mesh& m) {
  const auto off = std::uint32_t(vertices.size());
  vertices.insert(vertices.end(), m.vertices.begin(), m.vertices.end());
  for (auto t : m.triangles) triangles.push_back(t + Eigen::Matrix<std::uint32_t, 3, 1>::Constant(off));
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::map<std::string, double> resolved_dims(const FurnitureSpec& spec) {
  std::map<std::string, double> d;
  const auto& ranges = dimension_ranges(spec.cls);
  for (const auto& r : ranges) d[r.name] = r.default_m;
  for (const auto& [k, v] : spec.dims) {
    auto it = std::find_if(ranges.begin(), ranges.end(), [&](const DimensionRange& r) { return r.name == k; });
    if (it == ranges.end())
      throw Error(ErrorKind::domain, std::string("unknown dimension '") + k + "' for " + to_string(spec.cls), k);
    if (!std::isfinite(v) || v < it->min_m - 1e-9 || v > it->max_m + 1e-9)
      throw Error(ErrorKind::domain,
                  std::string(to_string(spec.cls)) + " " + k + " = " + std::to_string(v) + " is outside [" +
                      std::to_string(it->min_m) + ", " + std::to_string(it->max_m) + "] m",
                  k);
    d[k] = v;
  }
  return d;
}

namespace {

using Vec3 = Eigen::Vector3d;

// Rigid placement of a piece: local -> base.
struct Placement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 operator()(const Vec3& p) const { return R * p + t; }
};

Placement placement(const Eigen::Vector2d& xy, double yaw_deg) {
  Placement P;
  P.R = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix();
  P.t = Vec3(xy.x(), xy.y(), 0.0);
  return P;
}

enum class Faces { top, vertical, all };

void add_face_samples(std::vector<Sample>& out, const Vec3& corner, const Vec3& e1, const Vec3& e2,
                      const Vec3& normal) {
  const double l1 = e1.norm(), l2 = e2.norm();
  const double area = l1 * l2;
  if (area <= 0) return;
  const double step = std::max(0.01, std::sqrt(area / 2500.0));  // at most ~2500 per face
  const int n1 = std::max(1, int(std::ceil(l1 / step))), n2 = std::max(1, int(std::ceil(l2 / step)));
  const float a = float(area / (n1 * n2));
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j) {
      const Vec3 p = corner + e1 * ((i + 0.5) / n1) + e2 * ((j + 0.5) / n2);
      out.push_back({p.cast<float>(), normal.cast<float>(), a});
    }
}

// A box given in the piece's frame by its min and max corners.
void add_box(ModelPart& part, const Placement& P, const Vec3& lo, const Vec3& hi, Faces faces) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    m.vertices.push_back(P(c).cast<float>());
    part.bbox.extend(P(c));
  }
  // faces as quads (a, b, c, d) counter-clockwise seen from outside
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
    m.triangles.push_back({std::uint32_t(f[0]), std::uint32_t(f[2]), std::uint32_t(f[3])});
  }
  part.mesh.append(m);
  const Vec3 d = hi - lo;
  const Vec3 ex = P.R * Vec3(d.x(), 0, 0), ey = P.R * Vec3(0, d.y(), 0), ez = P.R * Vec3(0, 0, d.z());
  const Vec3 c0 = P(lo), c1 = P(hi);
  if (faces == Faces::top || faces == Faces::all) add_face_samples(part.samples, c0 + ez, ex, ey, Vec3::UnitZ());
  if (faces == Faces::vertical || faces == Faces::all) {
    add_face_samples(part.samples, c0, ey, ez, -ex.normalized());
    add_face_samples(part.samples, c1 - ey - ez, ey, ez, ex.normalized());
    add_face_samples(part.samples, c0, ex, ez, -ey.normalized());
    add_face_samples(part.samples, c1 - ex - ez, ex, ez, ey.normalized());
  }
  if (faces == Faces::top) {
    part.horizontal = true;
    part.top_z_m = c0.z() + d.z();
  }
}

// A vertical cylinder in the piece's frame.
void add_cylinder(ModelPart& part, const Placement& P, const Vec3& base_centre, double r, double h, Faces faces) {
  constexpr int N = 20;
  Mesh m;
  const Vec3 c = P(base_centre);
  for (int k = 0; k < N; ++k) {
    const double a = 2 * M_PI * k / N;
    const Vec3 off(r * std::cos(a), r * std::sin(a), 0);
    m.vertices.push_back((c + off).cast<float>());
    m.vertices.push_back((c + off + Vec3(0, 0, h)).cast<float>());
  }
  m.vertices.push_back(c.cast<float>());
  m.vertices.push_back((c + Vec3(0, 0, h)).cast<float>());
  const std::uint32_t cb = 2 * N, ct = 2 * N + 1;
  for (std::uint32_t k = 0; k < N; ++k) {
    const std::uint32_t a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % N), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({cb, b0, a0});
    m.triangles.push_back({ct, a1, b1});
  }
  part.mesh.append(m);
  part.bbox.extend(c - Vec3(r, r, 0));
  part.bbox.extend(c + Vec3(r, r, h));
  if (faces == Faces::top) {
    part.horizontal = true;
    part.top_z_m = c.z() + h;
  }
  const double step = 0.01;
  const int nh = std::max(1, int(std::ceil(h / step))), na = std::max(8, int(std::ceil(2 * M_PI * r / step)));
  if (faces != Faces::top)
    for (int i = 0; i < na; ++i) {
      const double a = 2 * M_PI * (i + 0.5) / na;
      const Vec3 n(std::cos(a), std::sin(a), 0);
      for (int j = 0; j < nh; ++j)
        part.samples.push_back({(c + r * n + Vec3(0, 0, h * (j + 0.5) / nh)).cast<float>(), n.cast<float>(),
                                float(2 * M_PI * r * h / (na * nh))});
    }
  if (faces != Faces::vertical) {
    const int nr = std::max(2, int(std::ceil(r / step)));
    for (int i = 0; i < nr; ++i)
      for (int j = 0; j < na; ++j) {
        const double rr = r * (i + 0.5) / nr, a = 2 * M_PI * (j + 0.5) / na;
        part.samples.push_back({(c + Vec3(rr * std::cos(a), rr * std::sin(a), h)).cast<float>(),
                                Vec3::UnitZ().cast<float>(), float(M_PI * r * r / (nr * na))});
      }
  }
}

struct Builder {
  ModelInstance& inst;
  Placement P;
  ModelPart& part(PartKind kind, const std::string& name) {
    ModelPart p;
    p.kind = kind;
    p.name = name;
    p.label = make_label(inst.instance, std::uint32_t(inst.parts.size()), kind);
    inst.parts.push_back(std::move(p));
    return inst.parts.back();
  }
  // Box from min/max corners in the piece frame.
  void box(PartKind kind, const std::string& name, const Vec3& lo, const Vec3& hi, Faces faces) {
    add_box(part(kind, name), P, lo, hi, faces);
  }
  // Four square legs under a rectangle of half extents (hx, hy), inset.
  void legs(double hx, double hy, double size, double inset, double top_z) {
    int k = 0;
    for (int sx : {-1, 1})
      for (int sy : {-1, 1}) {
        const double cx = sx * (hx - inset - size / 2), cy = sy * (hy - inset - size / 2);
        box(PartKind::leg, "leg_" + std::to_string(k++), Vec3(cx - size / 2, cy - size / 2, 0),
            Vec3(cx + size / 2, cy + size / 2, top_z), Faces::vertical);
      }
  }
};

void build_table(Builder& b, const std::map<std::string, double>& d, bool centre) {
  const double hx = d.at("depth") / 2, hy = d.at("length") / 2, h = d.at("height"), t = d.at("top_thickness");
  b.box(PartKind::top, "top", Vec3(-hx, -hy, h - t), Vec3(hx, hy, h), Faces::top);
  b.legs(hx, hy, d.at("leg_size"), centre ? 0.02 : d.at("leg_inset"), h - t);
  if (centre && d.at("shelf_height") > 0) {
    const double s = d.at("shelf_height"), in = 0.02 + d.at("leg_size");
    b.box(PartKind::shelf, "shelf", Vec3(-hx + in, -hy + in, s - 0.02), Vec3(hx - in, hy - in, s), Faces::top);
  }
}

void build_chair(Builder& b, const std::map<std::string, double>& d) {
  const double hx = d.at("seat_depth") / 2, hy = d.at("seat_width") / 2, h = d.at("seat_height");
  const double t = d.at("seat_thickness"), bt = d.at("back_thickness");
  b.box(PartKind::seat, "seat", Vec3(-hx, -hy, h - t), Vec3(hx, hy, h), Faces::top);
  b.box(PartKind::backrest, "backrest", Vec3(hx - bt, -hy, h), Vec3(hx, hy, h + d.at("back_height")),
        Faces::vertical);
  b.legs(hx, hy, d.at("leg_size"), 0.0, h - t);
}

void build_couch(Builder& b, const std::map<std::string, double>& d) {
  const double hx = d.at("depth") / 2, hy = d.at("length") / 2, aw = d.at("arm_width");
  const double cl = d.at("clearance"), bh = d.at("base_height"), sh = std::max(d.at("seat_height"), bh + 0.08);
  const double bt = d.at("back_thickness");
  b.box(PartKind::seat, "seat", Vec3(-hx, -hy + aw, bh), Vec3(hx - bt, hy - aw, sh), Faces::top);
  b.box(PartKind::front, "front", Vec3(-hx, -hy + aw, cl), Vec3(hx - bt, hy - aw, bh), Faces::vertical);
  b.box(PartKind::backrest, "backrest", Vec3(hx - bt, -hy + aw, cl), Vec3(hx, hy - aw, d.at("back_height")),
        Faces::vertical);
  const double ah = std::max(d.at("arm_height"), sh + 0.05);
  b.box(PartKind::arm, "arm_0", Vec3(-hx, -hy, cl), Vec3(hx, -hy + aw, ah), Faces::vertical);
  b.box(PartKind::arm, "arm_1", Vec3(-hx, hy - aw, cl), Vec3(hx, hy, ah), Faces::vertical);
}

void build_bed(Builder& b, const std::map<std::string, double>& d) {
  const double hx = d.at("length") / 2, hy = d.at("width") / 2, ft = d.at("frame_thickness");
  const double mt = d.at("mattress_top"), mb = mt - d.at("mattress_thickness");
  const double hb = 0.05;  // headboard thickness
  b.box(PartKind::mattress, "mattress", Vec3(-hx + ft, -hy + ft, mb), Vec3(hx - hb, hy - ft, mt), Faces::top);
  b.box(PartKind::headboard, "headboard", Vec3(hx - hb, -hy, 0), Vec3(hx, hy, d.at("headboard_height")),
        Faces::vertical);
  const double rail_top = mb + 0.05;
  b.box(PartKind::side, "side_0", Vec3(-hx, -hy, 0.02), Vec3(hx - hb, -hy + ft, rail_top), Faces::vertical);
  b.box(PartKind::side, "side_1", Vec3(-hx, hy - ft, 0.02), Vec3(hx - hb, hy, rail_top), Faces::vertical);
  const double foot = d.at("footboard_height") > rail_top ? d.at("footboard_height") : rail_top;
  b.box(PartKind::footboard, "footboard", Vec3(-hx, -hy + ft, 0.02), Vec3(-hx + ft, hy - ft, foot),
        Faces::vertical);
}

void build_chest(Builder& b, const std::map<std::string, double>& d) {
  const double hx = d.at("depth") / 2, hy = d.at("width") / 2, h = d.at("height"), t = d.at("panel_thickness");
  const double pl = d.at("plinth");
  b.box(PartKind::top, "top", Vec3(-hx, -hy, h - t), Vec3(hx, hy, h), Faces::top);
  b.box(PartKind::side, "side_0", Vec3(-hx, -hy, 0), Vec3(hx, -hy + t, h - t), Faces::vertical);
  b.box(PartKind::side, "side_1", Vec3(-hx, hy - t, 0), Vec3(hx, hy, h - t), Faces::vertical);
  b.box(PartKind::back, "back", Vec3(hx - t, -hy + t, 0), Vec3(hx, hy - t, h - t), Faces::vertical);
  // The drawer fronts as one panel flush with the sides, with one handle per drawer (labelled
  // front too: they are part of what a sensor sees of the front).
  auto& front = b.part(PartKind::front, "front");
  add_box(front, b.P, Vec3(-hx, -hy + t, pl), Vec3(-hx + t, hy - t, h - t), Faces::vertical);
  const int n = int(std::lround(d.at("drawers")));
  const double dh = (h - t - pl) / n;
  for (int i = 0; i < n; ++i) {
    const double zc = pl + dh * (i + 0.5);
    auto keep_samples = front.samples;
    add_box(front, b.P, Vec3(-hx - 0.025, -0.06, zc - 0.01), Vec3(-hx, 0.06, zc + 0.01), Faces::all);
    front.samples = keep_samples;  // the reference surface stays the panel
  }
}

void build_mesh(Builder& b, const FurnitureSpec& s) {
  if (!std::filesystem::exists(s.mesh_path))
    throw Error(ErrorKind::existence, "mesh file '" + s.mesh_path + "' does not exist", s.mesh_path);
  input_detail::check_mesh_file(s.mesh_path);  // assimp takes a truncated file without a word
  // assimp turns COLLADA files to y up from whatever their <up_axis> says; keep the file's own
  // axes instead, so that `z_up` means the same for every format (a Z_UP .dae is z up)
  aiPropertyStore* props = aiCreatePropertyStore();
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  const aiScene* sc = aiImportFileExWithProperties(
      s.mesh_path.c_str(),
      aiProcess_ValidateDataStructure | aiProcess_PreTransformVertices | aiProcess_JoinIdenticalVertices,
      nullptr, props);
  aiReleasePropertyStore(props);
  if (!sc || !sc->mNumMeshes) {
    if (sc) aiReleaseImport(sc);
    const std::string why = aiGetErrorString();  // assimp gives none for a file it has no importer for
    throw Error(ErrorKind::format,
                "cannot read mesh '" + s.mesh_path + "': " + (why.empty() ? "not a mesh format assimp reads (PLY, OBJ, STL, DAE, ...)" : why),
                s.mesh_path);
  }
  std::vector<Vec3> v;
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> tri;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi) {
    const aiMesh* m = sc->mMeshes[mi];
    const auto off = std::uint32_t(v.size());
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      Vec3 p(m->mVertices[i].x, m->mVertices[i].y, m->mVertices[i].z);
      if (!s.mesh_z_up) p = Vec3(p.x(), -p.z(), p.y());
      v.push_back(p * s.mesh_scale);
    }
    // polygons as fans (assimp's aiProcess_Triangulate aborts on a truncated file's faces);
    // points and lines have no surface
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& fc = m->mFaces[f];
      for (unsigned k = 2; k < fc.mNumIndices; ++k)
        tri.push_back({off + fc.mIndices[0], off + fc.mIndices[k - 1], off + fc.mIndices[k]});
    }
  }
  aiReleaseImport(sc);
  if (tri.empty()) throw Error(ErrorKind::format, "mesh '" + s.mesh_path + "' has no triangle", s.mesh_path);
  // Embree asserts on a ray through a non-finite vertex, and an index past the vertices reads
  // past the array: refuse both here, whatever the importer let through
  for (const auto& p : v)
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e4)
      throw Error(ErrorKind::format,
                  "mesh '" + s.mesh_path + "' has a vertex that is not a finite point within 10 km (after scaling)",
                  s.mesh_path);
  for (const auto& t : tri)
    if (t.maxCoeff() >= v.size())
      throw Error(ErrorKind::format, "mesh '" + s.mesh_path + "' has a face index past its vertices", s.mesh_path);
  Eigen::AlignedBox3d bb;
  for (const auto& p : v) bb.extend(p);
  const Vec3 anchor(bb.center().x(), bb.center().y(), bb.min().z());
  auto& part = b.part(PartKind::mesh, "mesh");
  for (auto& p : v) {
    const Vec3 q = b.P(p - anchor);
    part.mesh.vertices.push_back(q.cast<float>());
    part.bbox.extend(q);
  }
  part.mesh.triangles = tri;
  // reference surface: up to ~20000 samples spread over the triangles by area (deterministic:
  // each triangle gets round(area / step^2) samples on a barycentric grid, at least its centroid)
  double total = 0;
  for (const auto& t : tri) {
    const Vec3 a = part.mesh.vertices[t[0]].cast<double>(), b2 = part.mesh.vertices[t[1]].cast<double>(),
               c = part.mesh.vertices[t[2]].cast<double>();
    total += 0.5 * (b2 - a).cross(c - a).norm();
  }
  const double per = std::max(total / 20000.0, 1e-6);
  for (const auto& t : tri) {
    const Vec3 a = part.mesh.vertices[t[0]].cast<double>(), b2 = part.mesh.vertices[t[1]].cast<double>(),
               c = part.mesh.vertices[t[2]].cast<double>();
    const Vec3 cr = (b2 - a).cross(c - a);
    const double area = 0.5 * cr.norm();
    if (area <= 0) continue;
    const int k = std::max(1, int(std::sqrt(area / per)));
    const float sa = float(area / (k * k));
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k - i; ++j) {
        // the centroids of the k(k+1)/2 upright sub-triangles, sharing the triangle's area
        const double u = (i + 1.0 / 3) / k, w = (j + 1.0 / 3) / k;
        part.samples.push_back({(a + u * (b2 - a) + w * (c - a)).cast<float>(), cr.normalized().cast<float>(),
                                float(sa * double(k * k) / (k * (k + 1) / 2.0))});
      }
  }
}

}  // namespace

std::vector<ModelInstance> build_model(const SceneDescription& scene) {
  std::vector<ModelInstance> out;
  {
    ModelInstance room;
    room.instance = 0;
    room.cls = kRoomClass;
    Builder b{room, Placement{}};
    if (scene.floor) {
      // a floor 60 m square around the camera; its reference surface is not sampled
      auto& f = b.part(PartKind::floor, "floor");
      const Eigen::Vector3d c = scene.camera.sensor_to_base().block<3, 1>(0, 3);
      const float x0 = float(c.x() - 30), x1 = float(c.x() + 30), y0 = float(c.y() - 30), y1 = float(c.y() + 30);
      f.mesh.vertices = {{x0, y0, 0.f}, {x1, y0, 0.f}, {x1, y1, 0.f}, {x0, y1, 0.f}};
      f.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
      f.bbox.extend(Vec3(x0, y0, 0));
      f.bbox.extend(Vec3(x1, y1, 0));
    }
    int w = 0;
    for (const auto& wall : scene.walls) {
      const Eigen::Vector2d dir = wall.to_m - wall.from_m;
      const double len = dir.norm();
      if (!(len > 0) || !(wall.height_m > 0) || !(wall.thickness_m > 0))
        throw Error(ErrorKind::domain, "a wall needs distinct ends, a height and a thickness > 0", "walls");
      Placement P = placement(wall.from_m, std::atan2(dir.y(), dir.x()) * 180.0 / M_PI);
      auto& p = b.part(PartKind::wall, "wall_" + std::to_string(w++));
      add_box(p, P, Vec3(0, 0, 0), Vec3(len, wall.thickness_m, wall.height_m), Faces::vertical);
    }
    out.push_back(std::move(room));
  }
  std::uint32_t id = 1;
  for (const auto& s : scene.furniture) {
    ModelInstance inst;
    inst.instance = id++;
    inst.cls = to_string(s.cls);
    inst.position_m = s.position_m;
    inst.yaw_deg = s.yaw_deg;
    Builder b{inst, placement(s.position_m, s.yaw_deg)};
    if (s.cls == FurnitureClass::mesh) {
      if (!(s.mesh_scale > 0)) throw Error(ErrorKind::domain, "mesh scale must be > 0", "scale");
      build_mesh(b, s);
    } else {
      inst.dims = resolved_dims(s);
      switch (s.cls) {
        case FurnitureClass::dining_table: build_table(b, inst.dims, false); break;
        case FurnitureClass::centre_table: build_table(b, inst.dims, true); break;
        case FurnitureClass::chair: build_chair(b, inst.dims); break;
        case FurnitureClass::couch: build_couch(b, inst.dims); break;
        case FurnitureClass::bed: build_bed(b, inst.dims); break;
        case FurnitureClass::chest_of_drawers: build_chest(b, inst.dims); break;
        case FurnitureClass::mesh: break;
      }
    }
    out.push_back(std::move(inst));
  }
  for (const auto& c : scene.clutter) {
    ModelInstance inst;
    inst.instance = id++;
    inst.cls = to_string(c.shape);
    inst.position_m = c.position_m.head<2>();
    inst.yaw_deg = c.yaw_deg;
    if (!(c.size_m.minCoeff() > 0)) throw Error(ErrorKind::domain, "clutter sizes must be > 0", "size_m");
    Placement P = placement(c.position_m.head<2>(), c.yaw_deg);
    P.t.z() = c.position_m.z();
    Builder b{inst, P};
    auto& p = b.part(PartKind::clutter, inst.cls);
    if (c.shape == ClutterShape::cup)
      add_cylinder(p, P, Vec3::Zero(), c.size_m.x() / 2, c.size_m.z(), Faces::all);
    else
      add_box(p, P, Vec3(-c.size_m.x() / 2, -c.size_m.y() / 2, 0), Vec3(c.size_m.x() / 2, c.size_m.y() / 2, c.size_m.z()),
              Faces::all);
    p.horizontal = false;
    inst.dims = {{"size_x", c.size_m.x()}, {"size_y", c.size_m.y()}, {"size_z", c.size_m.z()}};
    out.push_back(std::move(inst));
  }
  if (out.size() > 0xFFFF) throw Error(ErrorKind::domain, "too many instances", "furniture");
  for (const auto& i : out)
    if (i.parts.size() > 0xFF) throw Error(ErrorKind::domain, "too many parts in one instance", i.cls);
  return out;
}

}  // namespace detail
}  // namespace domus::sim
