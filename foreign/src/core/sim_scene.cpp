// The simulator's scene description: JSON in and out (docs/simulation.md, "Scene
// description"), the camera pose, and seeded random scenes.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "domus/error.hpp"
#include "domus/levelling.hpp"
#include "sim_model.hpp"

namespace domus::sim {

using nlohmann::json;
using detail::Rng;

Eigen::Matrix4d CameraSpec::sensor_to_base() const {
  if (pose) return *pose;
  const double p = pitch_deg * M_PI / 180.0, y = yaw_deg * M_PI / 180.0;
  const Eigen::Vector3d z(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), -std::sin(p));
  const Eigen::Vector3d x(std::sin(y), -std::cos(y), 0.0);
  const Eigen::Vector3d yv = z.cross(x);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 0) = x;
  T.block<3, 1>(0, 1) = yv;
  T.block<3, 1>(0, 2) = z;
  T.block<3, 1>(0, 3) = Eigen::Vector3d(position_m.x(), position_m.y(), height_m);
  return T;
}

namespace {

[[noreturn]] void bad(const std::string& src, const std::string& msg) {
  throw Error(ErrorKind::format, src + ": " + msg, src);
}

void check_keys(const json& j, const std::set<std::string>& allowed, const std::string& src, const std::string& where) {
  if (!j.is_object()) bad(src, where + " must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key())) bad(src, "unknown key '" + it.key() + "' in " + where);
}

double num(const json& j, const char* key, double def, const std::string& src) {
  if (!j.contains(key)) return def;
  if (!j.at(key).is_number()) bad(src, std::string("'") + key + "' must be a number");
  const double v = j.at(key).get<double>();
  // metres, degrees and pixels alike: nothing in a room is larger (and Embree asserts on rays
  // and geometry beyond ~1e18)
  if (!std::isfinite(v) || std::abs(v) > 1e6) bad(src, std::string("'") + key + "' must be a finite number within +-1e6");
  return v;
}

bool flag(const json& j, const char* key, bool def, const std::string& src) {
  if (!j.contains(key)) return def;
  if (!j.at(key).is_boolean()) bad(src, std::string("'") + key + "' must be true or false");
  return j.at(key).get<bool>();
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& j, const char* key, const Eigen::Matrix<double, N, 1>& def,
                                const std::string& src) {
  if (!j.contains(key)) return def;
  const json& a = j.at(key);
  if (!a.is_array() || a.size() != N) bad(src, std::string("'") + key + "' must be an array of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    if (!a[i].is_number()) bad(src, std::string("'") + key + "' must hold numbers");
    v[i] = a[i].get<double>();
    if (!std::isfinite(v[i]) || std::abs(v[i]) > 1e6) bad(src, std::string("'") + key + "' must hold finite numbers within +-1e6");
  }
  return v;
}

void positive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw Error(ErrorKind::domain, std::string(what) + " must be > 0", what);
}

}  // namespace

namespace {
SceneDescription parse_scene_checked(const std::string& text, const std::string& src) {
  json j;
  // A key given twice in one object: nlohmann keeps the last one without a word.
  std::vector<std::set<std::string>> open_objects;
  std::string twice;
  const json::parser_callback_t keys = [&](int, json::parse_event_t ev, json& parsed) {
    if (ev == json::parse_event_t::object_start) open_objects.emplace_back();
    else if (ev == json::parse_event_t::object_end && !open_objects.empty()) open_objects.pop_back();
    else if (ev == json::parse_event_t::key && !open_objects.empty() &&
             !open_objects.back().insert(parsed.get<std::string>()).second && twice.empty())
      twice = parsed.get<std::string>();
    return true;
  };
  try {
    j = json::parse(text, keys);
  } catch (const json::exception& e) {
    bad(src, std::string("not valid JSON: ") + e.what());
  }
  if (!twice.empty()) bad(src, "key '" + twice + "' is given twice in one object (only the last would be used)");
  check_keys(j, {"name", "seed", "floor", "walls", "furniture", "clutter", "camera", "sensor"}, src, "the scene");
  SceneDescription s;
  if (j.contains("name")) {
    if (!j["name"].is_string()) bad(src, "'name' must be a string");
    s.name = j["name"].get<std::string>();
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) bad(src, "'seed' must be a non-negative integer");
    s.seed = j["seed"].get<std::uint64_t>();
  }
  s.floor = flag(j, "floor", true, src);
  if (j.contains("walls")) {
    if (!j["walls"].is_array()) bad(src, "'walls' must be an array");
    for (const auto& w : j["walls"]) {
      check_keys(w, {"from_m", "to_m", "height_m", "thickness_m"}, src, "a wall");
      WallSpec ws;
      ws.from_m = vec<2>(w, "from_m", ws.from_m, src);
      ws.to_m = vec<2>(w, "to_m", ws.to_m, src);
      ws.height_m = num(w, "height_m", ws.height_m, src);
      ws.thickness_m = num(w, "thickness_m", ws.thickness_m, src);
      s.walls.push_back(ws);
    }
  }
  if (j.contains("furniture")) {
    if (!j["furniture"].is_array()) bad(src, "'furniture' must be an array");
    for (const auto& f : j["furniture"]) {
      check_keys(f, {"class", "position_m", "yaw_deg", "dims", "mesh", "scale", "z_up"}, src, "a furniture entry");
      if (!f.contains("class") || !f["class"].is_string()) bad(src, "a furniture entry needs a 'class' string");
      FurnitureSpec fs;
      fs.cls = parse_furniture_class(f["class"].get<std::string>());
      fs.position_m = vec<2>(f, "position_m", fs.position_m, src);
      fs.yaw_deg = num(f, "yaw_deg", 0.0, src);
      if (f.contains("dims")) {
        if (!f["dims"].is_object()) bad(src, "'dims' must be an object of numbers [m]");
        for (auto it = f["dims"].begin(); it != f["dims"].end(); ++it) {
          if (!it->is_number()) bad(src, "dimension '" + it.key() + "' must be a number");
          fs.dims[it.key()] = it->get<double>();
          // (3.5 was built as 4 drawers and recorded as 3.5 in the truth)
          if (it.key() == "drawers" && fs.dims["drawers"] != std::floor(fs.dims["drawers"]))
            bad(src, "dimension 'drawers' must be a whole number");
        }
      }
      if (fs.cls == FurnitureClass::mesh) {
        if (!f.contains("mesh") || !f["mesh"].is_string()) bad(src, "a mesh entry needs a 'mesh' file name");
        fs.mesh_path = f["mesh"].get<std::string>();
        if (!fs.mesh_path.empty() && fs.mesh_path[0] != '/' && !std::filesystem::exists(fs.mesh_path)) {
          const auto rel = std::filesystem::path(src).parent_path() / fs.mesh_path;
          if (std::filesystem::exists(rel)) fs.mesh_path = rel.string();
        }
        fs.mesh_scale = num(f, "scale", 1.0, src);
        fs.mesh_z_up = flag(f, "z_up", true, src);
        positive(fs.mesh_scale, "scale");
        if (!fs.dims.empty()) bad(src, "'dims' are for the furniture classes; a mesh has its own (use 'scale')");
      } else {
        if (f.contains("mesh") || f.contains("scale") || f.contains("z_up"))
          bad(src, "'mesh', 'scale' and 'z_up' are for class mesh only");
        detail::resolved_dims(fs);  // checks names and ranges
      }
      // (without it the piece stood at the origin, where the camera is by default)
      if (!f.contains("position_m")) bad(src, "a furniture entry needs 'position_m' [x, y] (the centre of its footprint)");
      s.furniture.push_back(fs);
    }
  }
  if (j.contains("clutter")) {
    if (!j["clutter"].is_array()) bad(src, "'clutter' must be an array");
    for (const auto& c : j["clutter"]) {
      check_keys(c, {"shape", "position_m", "size_m", "yaw_deg"}, src, "a clutter entry");
      ClutterSpec cs;
      if (c.contains("shape") && !c["shape"].is_string()) bad(src, "clutter 'shape' must be a string (cup, book, box)");
      const std::string shape = c.value("shape", std::string("cup"));
      bool known = false;
      for (ClutterShape k : kClutterShapes)
        if (shape == to_string(k)) {
          cs.shape = k;
          known = true;
        }
      if (!known) throw Error(ErrorKind::domain, "unknown clutter shape '" + shape + "' (cup, book, box)", shape);
      cs.position_m = vec<3>(c, "position_m", cs.position_m, src);
      cs.size_m = vec<3>(c, "size_m", cs.size_m, src);
      cs.yaw_deg = num(c, "yaw_deg", 0.0, src);
      if (!(cs.size_m.minCoeff() > 0)) throw Error(ErrorKind::domain, "clutter size_m must be > 0", "size_m");
      s.clutter.push_back(cs);
    }
  }
  if (j.contains("camera")) {
    const json& c = j["camera"];
    check_keys(c, {"width", "height", "fx", "fy", "cx", "cy", "height_m", "pitch_deg", "yaw_deg", "position_m", "pose"},
               src, "the camera");
    auto& k = s.camera;
    k.width = int(num(c, "width", k.width, src));
    k.height = int(num(c, "height", k.height, src));
    k.fx = num(c, "fx", k.fx, src);
    k.fy = num(c, "fy", k.fy, src);
    k.cx = num(c, "cx", (k.width - 1) / 2.0, src);
    k.cy = num(c, "cy", (k.height - 1) / 2.0, src);
    k.height_m = num(c, "height_m", k.height_m, src);
    k.pitch_deg = num(c, "pitch_deg", k.pitch_deg, src);
    k.yaw_deg = num(c, "yaw_deg", k.yaw_deg, src);
    k.position_m = vec<2>(c, "position_m", k.position_m, src);
    if (c.contains("pose")) {
      const auto& a = c["pose"];
      if (!a.is_array() || a.size() != 16) bad(src, "camera 'pose' must be 16 numbers (row-major optical -> base)");
      Eigen::Matrix4d T;
      for (int i = 0; i < 16; ++i) {
        if (!a[i].is_number()) bad(src, "camera 'pose' must hold numbers");
        T(i / 4, i % 4) = a[i].get<double>();
      }
      try {
        check_rigid_transform(T);
      } catch (const Error& e) {
        bad(src, std::string("camera 'pose' must be a rigid transform: ") + e.what());
      }
      if (T.block<3, 1>(0, 3).cwiseAbs().maxCoeff() > 1e6) bad(src, "camera 'pose' must translate by at most 1e6 m");
      k.pose = T;
    }
    if (k.width < 8 || k.width > 8192 || k.height < 8 || k.height > 8192)
      throw Error(ErrorKind::domain, "camera width/height must be in [8, 8192] pixels", "width");
    positive(k.fx, "fx");
    positive(k.fy, "fy");
    if (k.fx < 1 || k.fy < 1) throw Error(ErrorKind::domain, "camera fx and fy must be at least 1 pixel", "fx");
    if (!k.pose && !(k.height_m > 0))
      throw Error(ErrorKind::domain, "camera height_m must be > 0 (above the floor)", "height_m");
  }
  if (j.contains("sensor")) {
    const json& c = j["sensor"];
    check_keys(c, {"enabled", "min_range_m", "max_range_m", "axial_noise", "axial_a_m", "axial_b_per_m", "axial_c_m",
                   "lateral_noise", "lateral_sigma_px", "quantisation", "baseline_m", "disparity_subpixel",
                   "grazing_dropout", "grazing_start_deg", "grazing_max_deg", "edge_dropout", "edge_jump_m",
                   "edge_dropout_prob"},
               src, "the sensor");
    auto& m = s.sensor;
    m.enabled = flag(c, "enabled", m.enabled, src);
    m.min_range_m = num(c, "min_range_m", m.min_range_m, src);
    m.max_range_m = num(c, "max_range_m", m.max_range_m, src);
    m.axial_noise = flag(c, "axial_noise", m.axial_noise, src);
    m.axial_a_m = num(c, "axial_a_m", m.axial_a_m, src);
    m.axial_b_per_m = num(c, "axial_b_per_m", m.axial_b_per_m, src);
    m.axial_c_m = num(c, "axial_c_m", m.axial_c_m, src);
    m.lateral_noise = flag(c, "lateral_noise", m.lateral_noise, src);
    m.lateral_sigma_px = num(c, "lateral_sigma_px", m.lateral_sigma_px, src);
    m.quantisation = flag(c, "quantisation", m.quantisation, src);
    m.baseline_m = num(c, "baseline_m", m.baseline_m, src);
    m.disparity_subpixel = num(c, "disparity_subpixel", m.disparity_subpixel, src);
    m.grazing_dropout = flag(c, "grazing_dropout", m.grazing_dropout, src);
    m.grazing_start_deg = num(c, "grazing_start_deg", m.grazing_start_deg, src);
    m.grazing_max_deg = num(c, "grazing_max_deg", m.grazing_max_deg, src);
    m.edge_dropout = flag(c, "edge_dropout", m.edge_dropout, src);
    m.edge_jump_m = num(c, "edge_jump_m", m.edge_jump_m, src);
    m.edge_dropout_prob = num(c, "edge_dropout_prob", m.edge_dropout_prob, src);
    if (!(m.min_range_m >= 0) || !(m.max_range_m > m.min_range_m))
      throw Error(ErrorKind::domain, "sensor ranges need 0 <= min_range_m < max_range_m", "max_range_m");
    if (m.axial_a_m < 0 || m.axial_b_per_m < 0 || m.lateral_sigma_px < 0)
      throw Error(ErrorKind::domain, "sensor noise parameters must be >= 0", "axial_a_m");
    positive(m.baseline_m, "baseline_m");
    positive(m.disparity_subpixel, "disparity_subpixel");
    if (!(m.grazing_start_deg <= m.grazing_max_deg) || m.grazing_max_deg > 90)
      throw Error(ErrorKind::domain, "need grazing_start_deg <= grazing_max_deg <= 90", "grazing_max_deg");
    if (m.edge_dropout_prob < 0 || m.edge_dropout_prob > 1)
      throw Error(ErrorKind::domain, "edge_dropout_prob must be in [0, 1]", "edge_dropout_prob");
  }
  return s;
}
}  // namespace

SceneDescription parse_scene(const std::string& text, const std::string& src) {
  try {
    return parse_scene_checked(text, src);
  } catch (const Error& e) {
    // values out of their domain: say in which description (format errors already do)
    if (e.kind() != ErrorKind::domain) throw;
    throw Error(ErrorKind::domain, src + ": " + e.what(), e.culprit());
  }
}

SceneDescription load_scene(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(ErrorKind::existence, "scene file '" + path + "' does not exist", path);
  if (!std::filesystem::is_regular_file(path))
    throw Error(ErrorKind::permission, "scene file '" + path + "' is a directory or a device, not a file", path);
  std::ifstream in(path);
  if (!in) throw Error(ErrorKind::permission, "cannot open scene file '" + path + "'", path);
  std::stringstream ss;
  ss << in.rdbuf();
  SceneDescription s = parse_scene(ss.str(), path);
  if (s.name.empty()) s.name = std::filesystem::path(path).stem().string();
  return s;
}

namespace {
json arr(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }
json arr(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
}  // namespace

json scene_json(const SceneDescription& s) {
  json j;
  j["name"] = s.name;
  j["seed"] = s.seed;
  j["floor"] = s.floor;
  j["walls"] = json::array();
  for (const auto& w : s.walls)
    j["walls"].push_back({{"from_m", arr(w.from_m)}, {"to_m", arr(w.to_m)}, {"height_m", w.height_m},
                          {"thickness_m", w.thickness_m}});
  j["furniture"] = json::array();
  for (const auto& f : s.furniture) {
    json e{{"class", to_string(f.cls)}, {"position_m", arr(f.position_m)}, {"yaw_deg", f.yaw_deg}};
    if (f.cls == FurnitureClass::mesh) {
      e["mesh"] = f.mesh_path;
      e["scale"] = f.mesh_scale;
      e["z_up"] = f.mesh_z_up;
    } else {
      e["dims"] = json::object();
      for (const auto& [k, v] : f.dims) e["dims"][k] = v;
    }
    j["furniture"].push_back(e);
  }
  j["clutter"] = json::array();
  for (const auto& c : s.clutter)
    j["clutter"].push_back({{"shape", to_string(c.shape)},
                            {"position_m", arr(c.position_m)}, {"size_m", arr(c.size_m)}, {"yaw_deg", c.yaw_deg}});
  const auto& k = s.camera;
  j["camera"] = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                 {"height_m", k.height_m}, {"pitch_deg", k.pitch_deg}, {"yaw_deg", k.yaw_deg},
                 {"position_m", arr(k.position_m)}};
  if (k.pose) {
    json p = json::array();
    for (int i = 0; i < 16; ++i) p.push_back((*k.pose)(i / 4, i % 4));
    j["camera"]["pose"] = p;
  }
  const auto& m = s.sensor;
  j["sensor"] = {{"enabled", m.enabled}, {"min_range_m", m.min_range_m}, {"max_range_m", m.max_range_m},
                 {"axial_noise", m.axial_noise}, {"axial_a_m", m.axial_a_m}, {"axial_b_per_m", m.axial_b_per_m},
                 {"axial_c_m", m.axial_c_m}, {"lateral_noise", m.lateral_noise},
                 {"lateral_sigma_px", m.lateral_sigma_px}, {"quantisation", m.quantisation},
                 {"baseline_m", m.baseline_m}, {"disparity_subpixel", m.disparity_subpixel},
                 {"grazing_dropout", m.grazing_dropout}, {"grazing_start_deg", m.grazing_start_deg},
                 {"grazing_max_deg", m.grazing_max_deg}, {"edge_dropout", m.edge_dropout},
                 {"edge_jump_m", m.edge_jump_m}, {"edge_dropout_prob", m.edge_dropout_prob}};
  return j;
}

std::string to_json(const SceneDescription& s, int indent) { return scene_json(s).dump(indent); }

// ---------------------------------------------------------------- random scenes
namespace {

// Half extents (along the piece's x and y) of a piece's footprint.
Eigen::Vector2d half_extent(const FurnitureSpec& f) {
  const auto d = detail::resolved_dims(f);
  switch (f.cls) {
    case FurnitureClass::dining_table: case FurnitureClass::centre_table:
      return {d.at("depth") / 2, d.at("length") / 2};
    case FurnitureClass::chair: return {d.at("seat_depth") / 2, d.at("seat_width") / 2};
    case FurnitureClass::couch: return {d.at("depth") / 2, d.at("length") / 2};
    case FurnitureClass::bed: return {d.at("length") / 2, d.at("width") / 2};
    case FurnitureClass::chest_of_drawers: return {d.at("depth") / 2, d.at("width") / 2};
    case FurnitureClass::mesh: break;
  }
  return {0.5, 0.5};
}

// The horizontal surface clutter may stand on: its half extents and height (0: none).
double clutter_surface(const FurnitureSpec& f, Eigen::Vector2d& half) {
  const auto d = detail::resolved_dims(f);
  switch (f.cls) {
    case FurnitureClass::dining_table: case FurnitureClass::centre_table:
      half = {d.at("depth") / 2, d.at("length") / 2};
      return d.at("height");
    case FurnitureClass::chest_of_drawers:
      half = {d.at("depth") / 2, d.at("width") / 2};
      return d.at("height");
    case FurnitureClass::bed:
      half = {d.at("length") / 2 - 0.1, d.at("width") / 2 - 0.03};
      return d.at("mattress_top");
    default: return 0;
  }
}

}  // namespace

SceneDescription random_scene(std::uint64_t seed, const RandomSceneParams& rp) {
  Rng rng(detail::mix_seed(seed, 0x5CE7E));
  SceneDescription s;
  s.seed = detail::mix_seed(seed, 0x5E75);
  s.name = "random_" + std::to_string(seed);
  auto& cam = s.camera;
  cam.height_m = rng.uniform(rp.min_camera_height_m, rp.max_camera_height_m);
  cam.pitch_deg = rng.uniform(rp.min_pitch_deg, rp.max_pitch_deg);
  const Eigen::Matrix4d T = cam.sensor_to_base();
  const Eigen::Vector3d eye = T.block<3, 1>(0, 3);

  const int n = rng.integer(rp.min_pieces, rp.max_pieces);
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // centre, radius
  double max_x = 1.0, max_y = 0.5;
  for (int i = 0, tries = 0; i < n && tries < 200; ++tries) {
    FurnitureSpec f;
    f.cls = FurnitureClass(rng.integer(0, 5));
    for (const auto& r : dimension_ranges(f.cls)) {
      double v = rng.uniform(r.min_m, r.max_m);
      if (r.name == "drawers") v = std::floor(rng.uniform(r.min_m, r.max_m + 1 - 1e-9));
      if (r.name == "shelf_height") v = rng.chance(0.5) ? 0.0 : rng.uniform(0.12, 0.20);
      if (r.name == "footboard_height") v = rng.chance(0.6) ? 0.0 : rng.uniform(0.0, r.max_m);
      f.dims[r.name] = v;
    }
    // a piece's centre: where the ray of a random pixel of the lower three quarters of the
    // image meets the floor, so that every piece is at least partly in view
    const double u = rng.uniform(0.1, 0.9) * cam.width, v = rng.uniform(0.25, 0.95) * cam.height;
    const Eigen::Vector3d dir = T.block<3, 3>(0, 0) * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
    if (dir.z() >= -1e-6) continue;
    const double t = -eye.z() / dir.z();
    const Eigen::Vector2d c = (eye + t * dir).head<2>();
    const double dist = (c - eye.head<2>()).norm();
    if (dist < rp.min_distance_m || dist > rp.max_distance_m) continue;
    const double r = half_extent(f).norm();
    bool clash = (c - eye.head<2>()).norm() < r + 0.4;  // not on top of the camera
    for (const auto& [pc, pr] : placed) clash = clash || (c - pc).norm() < r + pr + 0.10;
    if (clash) continue;
    const double bearing = std::atan2(c.y() - eye.y(), c.x() - eye.x()) * 180.0 / M_PI;
    // the front (-x of the piece) faces the camera at yaw = bearing; mostly roughly facing it
    f.yaw_deg = bearing + (rng.chance(0.75) ? rng.uniform(-60, 60) : rng.uniform(-180, 180));
    f.position_m = c;
    placed.emplace_back(c, r);
    max_x = std::max(max_x, c.x() + r);
    max_y = std::max(max_y, std::abs(c.y()) + r);
    s.furniture.push_back(f);
    ++i;
  }
  // clutter on tops
  for (const auto& f : s.furniture) {
    Eigen::Vector2d half = Eigen::Vector2d::Zero();
    const double h = clutter_surface(f, half);
    if (h <= 0 || !rng.chance(rp.clutter_probability)) continue;
    const int k = rng.integer(1, 3);
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(f.yaw_deg * M_PI / 180.0).toRotationMatrix();
    for (int i = 0; i < k; ++i) {
      ClutterSpec c;
      c.shape = ClutterShape(rng.integer(0, 2));
      if (c.shape == ClutterShape::cup) {
        const double d = rng.uniform(0.07, 0.09);
        c.size_m = {d, d, rng.uniform(0.08, 0.12)};
      } else if (c.shape == ClutterShape::book) {
        c.size_m = {rng.uniform(0.15, 0.25), rng.uniform(0.10, 0.18), rng.uniform(0.02, 0.05)};
      } else {
        c.size_m = {rng.uniform(0.10, 0.30), rng.uniform(0.10, 0.25), rng.uniform(0.05, 0.20)};
      }
      const double m = 0.5 * c.size_m.head<2>().norm() + 0.02;
      if (half.x() <= m || half.y() <= m) continue;
      const Eigen::Vector2d local(rng.uniform(-half.x() + m, half.x() - m), rng.uniform(-half.y() + m, half.y() - m));
      const Eigen::Vector2d p = f.position_m + R * local;
      c.position_m = {p.x(), p.y(), h};
      c.yaw_deg = rng.uniform(0, 180);
      s.clutter.push_back(c);
    }
  }
  // walls: behind the farthest piece and beside the outermost ones
  const double wh = rng.uniform(2.4, 2.8);
  const double back = max_x + rng.uniform(0.1, 1.5);
  const double left = max_y + rng.uniform(0.2, 1.5), right = max_y + rng.uniform(0.2, 1.5);
  if (rng.chance(rp.wall_probability)) s.walls.push_back({{back, left}, {back, -right}, wh, 0.1});
  if (rng.chance(rp.wall_probability)) s.walls.push_back({{-1.0, left}, {back, left}, wh, 0.1});
  if (rng.chance(rp.wall_probability)) s.walls.push_back({{back, -right}, {-1.0, -right}, wh, 0.1});
  return s;
}

}  // namespace domus::sim
