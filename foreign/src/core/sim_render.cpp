// The simulator's camera: Embree ray casting, the Kinect v1 sensor model, the ground truth of
// every part, and the output files (docs/simulation.md).
#include <embree3/rtcore.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <atomic>
#include <exception>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"
#include "domus/output.hpp"
#include "grid2d.hpp"
#include "polygon2d.hpp"
#include "sim_model.hpp"

namespace domus::sim {

nlohmann::json scene_json(const SceneDescription& s);  // sim_scene.cpp

using detail::ModelInstance;
using detail::Rng;

namespace {

// The simulated world's bound [m]: scene coordinates and ray origins beyond it are errors.
constexpr float kWorld_m = 1e5f;

bool within_world(const Eigen::Vector3f& q) { return q.allFinite() && q.cwiseAbs().maxCoeff() <= kWorld_m; }

void check_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  if (!within_world(o) || !d.allFinite() || !(d.cwiseAbs().maxCoeff() <= 1e6f))
    throw Error(ErrorKind::domain,
                "simulator: a ray from the camera is not finite or starts farther than " + std::to_string(int(kWorld_m)) +
                    " m (check the camera's pose, intrinsics and the sensor's noise)");
}

// One Embree scene: one triangle geometry per labelled part.
class RayScene {
 public:
  explicit RayScene(const std::vector<ModelInstance>& model) {
    // Embree asserts (aborting the process) on geometry or rays that are not finite or beyond
    // ~1.8e18: a scene within the simulator's world bound (kWorld_m) is checked here, each ray
    // in cast() and occluded()
    for (const auto& inst : model)
      for (const auto& part : inst.parts)
        for (const auto& q : part.mesh.vertices)
          if (!within_world(q))
            throw Error(ErrorKind::domain, "simulator: part '" + part.name + "' has a vertex that is not finite or lies " +
                                               "farther than " + std::to_string(int(kWorld_m)) + " m (check the scene's sizes)");
    // one build thread: the BVH (and so the order of equal-distance hits) does not depend on
    // the machine's load
    dev_ = rtcNewDevice("threads=1");
    if (!dev_) throw Error(ErrorKind::internal, "Embree: cannot create a device");
    scene_ = rtcNewScene(dev_);
    for (const auto& inst : model)
      for (const auto& part : inst.parts) {
        if (part.mesh.triangles.empty()) continue;
        RTCGeometry g = rtcNewGeometry(dev_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float), part.mesh.vertices.size()));
        auto* ix = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(unsigned), part.mesh.triangles.size()));
        for (std::size_t i = 0; i < part.mesh.vertices.size(); ++i)
          for (int k = 0; k < 3; ++k) v[3 * i + k] = part.mesh.vertices[i][k];
        for (std::size_t i = 0; i < part.mesh.triangles.size(); ++i)
          for (int k = 0; k < 3; ++k) ix[3 * i + k] = part.mesh.triangles[i][k];
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
        if (labels_.size() <= id) labels_.resize(id + 1, 0);
        labels_[id] = part.label;
      }
    rtcCommitScene(scene_);
  }
  ~RayScene() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(dev_);
  }
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // First hit along o + t d (t > 0): t, the label and |cos| of the incidence angle.
  bool cast(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float& t, std::uint32_t& label, float& cos_inc) const {
    check_ray(o, d);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh;
    rh.ray.org_x = o.x(); rh.ray.org_y = o.y(); rh.ray.org_z = o.z();
    rh.ray.dir_x = d.x(); rh.ray.dir_y = d.y(); rh.ray.dir_z = d.z();
    rh.ray.tnear = 0.f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0.f;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    t = rh.ray.tfar;
    label = labels_[rh.hit.geomID];
    const Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    cos_inc = std::abs(n.dot(d)) / (n.norm() * d.norm());
    return true;
  }
  // Is anything between o and o + d (t in (0, tfar))?
  bool occluded(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float tfar) const {
    check_ray(o, d);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    r.org_x = o.x(); r.org_y = o.y(); r.org_z = o.z();
    r.dir_x = d.x(); r.dir_y = d.y(); r.dir_z = d.z();
    r.tnear = 0.f;
    r.tfar = tfar;
    r.mask = 0xFFFFFFFFu;
    r.flags = 0;
    r.time = 0.f;
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar < 0;
  }

 private:
  RTCDevice dev_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<std::uint32_t> labels_;
};

template <class F>
void parallel_rows(int rows, F&& f) {
  const int nt = std::max(1, std::min(4, int(std::thread::hardware_concurrency())));
  std::vector<std::thread> th;
  // the first exception of any thread is rethrown here, after all have stopped (an exception
  // leaving a thread would terminate the process)
  std::vector<std::exception_ptr> err(static_cast<std::size_t>(nt));
  std::atomic<bool> failed{false};
  for (int k = 0; k < nt; ++k)
    th.emplace_back([&, k] {
      try {
        for (int r = k; r < rows && !failed.load(std::memory_order_relaxed); r += nt) f(r);
      } catch (...) {
        err[static_cast<std::size_t>(k)] = std::current_exception();
        failed = true;
      }
    });
  for (auto& t : th) t.join();
  for (const auto& e : err)
    if (e) std::rethrow_exception(e);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const PartTruth* GroundTruth::find(std::uint32_t label) const {
  const auto inst = label_instance(label);
  for (const auto& i : instances)
    if (i.instance == inst)
      for (const auto& p : i.parts)
        if (p.label == label) return &p;
  return nullptr;
}

const PartTruth* main_horizontal_plane(const InstanceTruth& inst) {
  if (inst.instance == 0) return nullptr;
  for (const auto& p : inst.parts)
    if (p.kind == PartKind::top || p.kind == PartKind::seat || p.kind == PartKind::mattress) return &p;
  return nullptr;
}

namespace {

// A part's floor footprint (the convex hull of its vertices) and height range.
struct PartShape {
  domus::detail::Poly hull;
  double z0 = 0, z1 = 0;
};

PartShape part_shape(const detail::ModelPart& p) {
  std::vector<std::pair<double, double>> xy;
  for (const auto& v : p.mesh.vertices) xy.emplace_back(v.x(), v.y());
  PartShape s;
  for (const auto& q : domus::detail::convex_hull(std::move(xy))) s.hull.emplace_back(q.first, q.second);
  s.z0 = p.bbox.min().z();
  s.z1 = p.bbox.max().z();
  return s;
}

// How deep two parts overlap [m]: the lesser of their footprints' penetration and their height
// ranges' overlap (<= 0: apart).
double overlap(const PartShape& a, const PartShape& b) {
  if (a.hull.size() < 3 || b.hull.size() < 3) return 0;
  return std::min(std::min(a.z1, b.z1) - std::max(a.z0, b.z0), domus::detail::convex_penetration(a.hull, b.hull));
}

std::string piece_name(const detail::ModelInstance& m) { return "#" + std::to_string(m.instance) + " " + m.cls; }

// The camera inside a piece's part (it sees the piece's inside, or nothing) and two pieces
// (furniture or meshes) with parts that overlap by more than 2 cm; parts are their footprints'
// convex hulls and their heights. What a scene file gets wrong: a 100 m mesh in the wrong
// units, two pieces given one position. A mesh is one part, its hull loose around a concave
// shape; clutter and the room are left out (clutter stands on a piece, touching it).
std::vector<std::string> scene_warnings(const std::vector<detail::ModelInstance>& model, const Eigen::Vector3d& camera) {
  constexpr double kOverlapM = 0.02;
  std::vector<std::string> out;
  auto is_piece = [](const detail::ModelInstance& m) {
    return m.instance != 0 && !m.parts.empty() && m.parts.front().kind != PartKind::clutter;
  };
  char at[64];
  std::snprintf(at, sizeof at, "(%.2f, %.2f, %.2f)", camera.x(), camera.y(), camera.z());
  std::vector<std::vector<PartShape>> shapes(model.size());
  for (std::size_t i = 0; i < model.size(); ++i)
    if (is_piece(model[i]))
      for (const auto& p : model[i].parts) shapes[i].push_back(part_shape(p));
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (!is_piece(model[i])) continue;
    for (std::size_t k = 0; k < shapes[i].size(); ++k) {
      const PartShape& sh = shapes[i][k];
      if (sh.hull.size() >= 3 && camera.z() >= sh.z0 && camera.z() <= sh.z1 &&
          domus::detail::inside_polygon(camera.head<2>(), sh.hull)) {
        out.push_back("the camera " + std::string(at) + " is inside " + piece_name(model[i]) + " (its " +
                      model[i].parts[k].name + "): it sees the piece from within (check the piece's size, a mesh's "
                      "scale, and the camera's pose)");
        break;
      }
    }
    for (std::size_t j = i + 1; j < model.size(); ++j) {
      if (!is_piece(model[j])) continue;
      double worst = 0;
      for (const auto& a : shapes[i])
        for (const auto& b : shapes[j]) worst = std::max(worst, overlap(a, b));
      if (worst > kOverlapM) {
        char by[32];
        std::snprintf(by, sizeof by, "%.2f", worst);
        out.push_back(piece_name(model[i]) + " and " + piece_name(model[j]) + " overlap (parts of them by " + by +
                      " m): check their positions and sizes");
      }
    }
  }
  return out;
}

}  // namespace

SimResult simulate(const SceneDescription& scene) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto model = detail::build_model(scene);
  const RayScene rs(model);
  const auto& cam = scene.camera;
  const auto& sm = scene.sensor;
  if (cam.width < 8 || cam.height < 8 || cam.width > 8192 || cam.height > 8192)
    throw Error(ErrorKind::domain, "camera width/height must be in [8, 8192] pixels", "width");
  // The checks of a scene file (parse_scene), for a description built in C++: without them a
  // scaled pose or an empty range gave a cloud with no valid point and no error.
  if (!(sm.min_range_m >= 0) || !(sm.max_range_m > sm.min_range_m))
    throw Error(ErrorKind::domain, "sensor ranges need 0 <= min_range_m < max_range_m", "max_range_m");
  if (!(sm.baseline_m > 0) || !std::isfinite(sm.baseline_m))
    throw Error(ErrorKind::domain, "sensor baseline_m must be > 0 m", "baseline_m");
  // A pitch beyond 90 deg turns the camera upside down: the truth's pitch (asin of the optical
  // axis) could not say so, and recorded 60 for 120. Turn the camera with yaw_deg instead.
  if (!cam.pose && !(std::abs(cam.pitch_deg) <= 90))
    throw Error(ErrorKind::domain, "camera pitch_deg must be in [-90, 90] deg (turn the camera with yaw_deg)",
                "pitch_deg");
  const Eigen::Matrix4d T = cam.sensor_to_base();
  check_rigid_transform(T);
  const Eigen::Matrix3f R = T.block<3, 3>(0, 0).cast<float>();
  const Eigen::Vector3f o = T.block<3, 1>(0, 3).cast<float>();
  const int W = cam.width, H = cam.height;
  const std::size_t N = std::size_t(W) * H;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  // pass 1: the exact first hit of each pixel's (jittered) ray
  std::vector<float> depth(N, nan), cosi(N, 0.f), hit_z(N, nan);
  std::vector<std::uint32_t> hit_label(N, 0);
  const bool jitter = sm.enabled && sm.lateral_noise && sm.lateral_sigma_px > 0;
  parallel_rows(H, [&](int v) {
    Rng rng(detail::mix_seed(scene.seed, std::uint64_t(v)));
    for (int u = 0; u < W; ++u) {
      double du = 0, dv = 0;
      if (jitter) {
        du = sm.lateral_sigma_px * rng.normal();
        dv = sm.lateral_sigma_px * rng.normal();
      }
      const Eigen::Vector3f dopt(float((u + du - cam.cx) / cam.fx), float((v + dv - cam.cy) / cam.fy), 1.f);
      const Eigen::Vector3f d = R * dopt;  // t along d is the optical depth z
      float t, c;
      std::uint32_t lab;
      const std::size_t i = std::size_t(v) * W + u;
      if (rs.cast(o, d, t, lab, c)) {
        depth[i] = t;
        cosi[i] = c;
        hit_label[i] = lab;
        hit_z[i] = o.z() + t * d.z();
      }
    }
  });

  // pass 2: the sensor model
  SimResult res;
  res.warnings = scene_warnings(model, T.block<3, 1>(0, 3));
  Cloud& cl = res.cloud;
  cl.width = std::uint32_t(W);
  cl.height = std::uint32_t(H);
  cl.xyz.assign(N, Eigen::Vector3f(nan, nan, nan));
  cl.label.assign(N, 0);
  cl.source = scene.name;
  const double k_disp = cam.fx * sm.baseline_m * sm.disparity_subpixel;  // z * disparity [m * steps]
  const double cos_start = std::cos(sm.grazing_start_deg * M_PI / 180.0);
  parallel_rows(H, [&](int v) {
    Rng rng(detail::mix_seed(scene.seed ^ 0xA5A5A5A5ull, std::uint64_t(v)));
    for (int u = 0; u < W; ++u) {
      const std::size_t i = std::size_t(v) * W + u;
      double z = depth[i];
      if (!std::isfinite(z) || z < sm.min_range_m || z > sm.max_range_m) continue;
      if (sm.enabled) {
        if (sm.grazing_dropout && cosi[i] < cos_start) {
          const double ang = std::acos(std::min(1.0, double(cosi[i]))) * 180.0 / M_PI;
          const double span = sm.grazing_max_deg - sm.grazing_start_deg;
          const double p = span > 0 ? (ang - sm.grazing_start_deg) / span : 1.0;
          if (rng.uniform() < p) continue;
        }
        if (sm.edge_dropout) {
          bool edge = false;
          const double jump = sm.edge_jump_m + 0.02 * z;
          const int nb[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
          for (const auto& q : nb) {
            const int uu = u + q[0], vv = v + q[1];
            if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
            const float zn = depth[std::size_t(vv) * W + uu];
            if (std::isfinite(zn) && zn < z - jump) edge = true;
          }
          if (edge && rng.uniform() < sm.edge_dropout_prob) continue;
        }
        if (sm.axial_noise) {
          const double s = sm.axial_a_m + sm.axial_b_per_m * (z - sm.axial_c_m) * (z - sm.axial_c_m);
          z += s * rng.normal();
        }
        if (sm.quantisation) {
          const double d = std::round(k_disp / z);
          if (d < 1) continue;
          z = k_disp / d;
        }
        if (z < sm.min_range_m || z > sm.max_range_m) continue;
      }
      cl.xyz[i] = Eigen::Vector3f(float((u - cam.cx) * z / cam.fx), float((v - cam.cy) * z / cam.fy), float(z));
      cl.label[i] = hit_label[i];
    }
  });
  res.sensor_to_base = T;
  res.render_ms = ms_since(t0);

  // ground truth
  const auto t1 = std::chrono::steady_clock::now();
  GroundTruth& gt = res.truth;
  gt.name = scene.name;
  gt.sensor_to_base = T;
  gt.width = W;
  gt.height = H;
  gt.camera_height_m = T(2, 3);
  gt.pitch_deg = std::asin(std::clamp(-T(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
  gt.seed = scene.seed;
  gt.scene = scene;
  std::map<std::uint32_t, std::size_t> points;
  for (std::size_t i = 0; i < N; ++i)
    if (cl.label[i]) ++points[cl.label[i]];
  // mean true z of the points above the papers' floor cut (what the extraction keeps)
  constexpr double kTruthFloorCut_m = 0.10;
  std::map<std::uint32_t, std::pair<std::size_t, double>> per_label;  // points above, sum of true z
  for (std::size_t i = 0; i < N; ++i)
    if (cl.label[i] && hit_z[i] >= kTruthFloorCut_m) {
      auto& e = per_label[cl.label[i]];
      ++e.first;
      e.second += hit_z[i];
    }
  const Eigen::Matrix4d Tinv = T.inverse();
  for (const auto& inst : model) {
    InstanceTruth it;
    it.instance = inst.instance;
    it.cls = inst.cls;
    it.position_m = inst.position_m;
    it.yaw_deg = inst.yaw_deg;
    it.dims = inst.dims;
    for (const auto& part : inst.parts) {
      PartTruth pt;
      pt.label = part.label;
      pt.kind = part.kind;
      pt.name = part.name;
      pt.expected_type = expected_component_type(part.kind);
      pt.center_m = part.bbox.center();
      pt.distance_m = (pt.center_m - o.cast<double>()).norm();
      double total = 0, facing = 0, in_view = 0, visible = 0, observed = 0;
      for (const auto& s : part.samples) {
        total += s.area;
        const Eigen::Vector3f to_cam = o - s.p;
        if (s.n.dot(to_cam) <= 0) continue;
        facing += s.area;
        const Eigen::Vector3d q = (Tinv * s.p.cast<double>().homogeneous()).head<3>();
        if (q.z() < sm.min_range_m || q.z() > sm.max_range_m) continue;
        const double pu = cam.fx * q.x() / q.z() + cam.cx, pv = cam.fy * q.y() / q.z() + cam.cy;
        if (pu < -0.5 || pv < -0.5 || pu >= W - 0.5 || pv >= H - 0.5) continue;
        in_view += s.area;
        const Eigen::Vector3f target = s.p + 0.002f * s.n;
        if (rs.occluded(o, target - o, 0.9999f)) continue;
        visible += s.area;
        const double cos_i = double(s.n.dot(to_cam)) / (double(s.n.norm()) * double(to_cam.norm()));
        if (cos_i > std::cos(sm.grazing_max_deg * M_PI / 180.0)) observed += s.area;
      }
      pt.surface_area_m2 = facing;
      pt.visible_fraction = facing > 0 ? visible / facing : 0;
      pt.in_view_fraction = facing > 0 ? in_view / facing : 0;
      pt.occluded_fraction = in_view > 0 ? (in_view - visible) / in_view : 0;
      pt.visible_area_m2 = visible;
      // a horizontal part's reference surface is its upper face, seen or not (a top above the
      // camera is not observed at all); another part's is its side towards the camera
      const double reference = part.horizontal ? total : facing;
      pt.observed_fraction = reference > 0 ? std::min(1.0, observed / reference) : 0;
      const auto pl = per_label.find(part.label);
      const auto np = points.find(part.label);
      pt.points = np == points.end() ? 0 : np->second;
      if (part.horizontal) pt.height_m = part.top_z_m;
      else if (pl != per_label.end()) pt.height_m = pl->second.second / double(pl->second.first);
      else pt.height_m = pt.center_m.z();
      it.parts.push_back(pt);
    }
    gt.instances.push_back(std::move(it));
  }
  res.truth_ms = ms_since(t1);
  return res;
}

// ---------------------------------------------------------------- truth JSON
using nlohmann::json;

std::string to_json(const GroundTruth& g, int indent) {
  json j;
  j["format"] = "domus-sim-truth/1";
  j["label_encoding"] = "instance << 16 | part_index << 8 | part_kind; 0 = no return";
  j["name"] = g.name;
  j["seed"] = g.seed;
  j["width"] = g.width;
  j["height"] = g.height;
  j["camera_height_m"] = g.camera_height_m;
  j["pitch_deg"] = g.pitch_deg;
  json T = json::array();
  for (int i = 0; i < 16; ++i) T.push_back(g.sensor_to_base(i / 4, i % 4));
  j["sensor_to_base"] = T;
  j["instances"] = json::array();
  for (const auto& in : g.instances) {
    json ji{{"instance", in.instance}, {"class", in.cls}, {"position_m", {in.position_m.x(), in.position_m.y()}},
            {"yaw_deg", in.yaw_deg}, {"dims", json::object()}, {"parts", json::array()}};
    for (const auto& [k, v] : in.dims) ji["dims"][k] = v;
    for (const auto& p : in.parts)
      ji["parts"].push_back({{"label", p.label},
                             {"name", p.name},
                             {"kind", to_string(p.kind)},
                             {"expected_type", p.expected_type},
                             {"surface_area_m2", p.surface_area_m2},
                             {"visible_fraction", p.visible_fraction},
                             {"in_view_fraction", p.in_view_fraction},
                             {"occluded_fraction", p.occluded_fraction},
                             {"visible_area_m2", p.visible_area_m2},
                             {"observed_fraction", p.observed_fraction},
                             {"height_m", p.height_m},
                             {"points", p.points},
                             {"distance_m", p.distance_m},
                             {"center_m", {p.center_m.x(), p.center_m.y(), p.center_m.z()}}});
    if (const PartTruth* m = main_horizontal_plane(in))
      ji["main_horizontal_plane"] = {{"part", m->name},
                                     {"label", m->label},
                                     {"height_m", m->height_m},
                                     {"visible_fraction", m->visible_fraction},
                                     {"in_view_fraction", m->in_view_fraction},
                                     {"occluded_fraction", m->occluded_fraction},
                                     {"observed_fraction", m->observed_fraction}};
    else
      ji["main_horizontal_plane"] = nullptr;
    j["instances"].push_back(ji);
  }
  j["scene"] = scene_json(g.scene);
  return j.dump(indent);
}

GroundTruth parse_truth(const std::string& text, const std::string& src) {
  GroundTruth g;
  try {
    const json j = json::parse(text);
    if (j.value("format", std::string()) != "domus-sim-truth/1")
      throw Error(ErrorKind::format, src + ": not a domus-sim-truth/1 file", src);
    g.name = j.at("name").get<std::string>();
    g.seed = j.at("seed").get<std::uint64_t>();
    g.width = j.at("width").get<int>();
    g.height = j.at("height").get<int>();
    const auto& T = j.at("sensor_to_base");
    if (!T.is_array() || T.size() != 16) throw Error(ErrorKind::format, src + ": sensor_to_base needs 16 numbers", src);
    for (int i = 0; i < 16; ++i) g.sensor_to_base(i / 4, i % 4) = T.at(static_cast<std::size_t>(i)).get<double>();
    if (g.width < 1 || g.width > 8192 || g.height < 1 || g.height > 8192)
      throw Error(ErrorKind::format, src + ": width and height must be 1-8192 pixels", src);
    // Every number an evaluation computes with is finite and within the simulator's world
    // bound, every fraction within [0, 1]: a corrupt truth file is an error, not scores.
    auto bounded = [&](const json& v, const std::string& what) {
      const double x = v.get<double>();
      if (!(std::abs(x) <= 1e6)) throw Error(ErrorKind::format, src + ": " + what + " is not a finite number within 1e6", src);
      return x;
    };
    auto fraction = [&](const json& v, const std::string& what) {
      const double x = v.get<double>();
      if (!(x >= 0 && x <= 1)) throw Error(ErrorKind::format, src + ": " + what + " must lie in [0, 1]", src);
      return x;
    };
    g.camera_height_m = bounded(j.at("camera_height_m"), "camera_height_m");
    g.pitch_deg = bounded(j.at("pitch_deg"), "pitch_deg");
    try {
      check_rigid_transform(g.sensor_to_base);
    } catch (const Error& e) {
      throw Error(ErrorKind::format, src + ": sensor_to_base: " + e.what(), src);
    }
    std::set<std::uint32_t> instances, labels;
    for (const auto& ji : j.at("instances")) {
      InstanceTruth in;
      in.instance = ji.at("instance").get<std::uint32_t>();
      const std::string who = "instance " + std::to_string(in.instance);
      if (!instances.insert(in.instance).second) throw Error(ErrorKind::format, src + ": " + who + " is given twice", src);
      in.cls = ji.at("class").get<std::string>();
      // a class the simulator does not write (a typo, "wardrobe") dropped the piece from every count
      bool known = in.cls == kRoomClass;
      for (ClutterShape k : kClutterShapes) known = known || in.cls == to_string(k);
      for (int c = 0; c <= int(FurnitureClass::mesh) && !known; ++c) known = in.cls == to_string(FurnitureClass(c));
      if (!known)
        throw Error(ErrorKind::format,
                    src + ": " + who + " has class '" + in.cls +
                        "', which the simulator does not write (furniture classes, mesh, room, cup, book, box)",
                    src);
      // at(): an array shorter than expected is a json::out_of_range, not a read past its end
      in.position_m = {bounded(ji.at("position_m").at(0), who + " position_m"),
                       bounded(ji.at("position_m").at(1), who + " position_m")};
      in.yaw_deg = bounded(ji.at("yaw_deg"), who + " yaw_deg");
      for (auto it = ji.at("dims").begin(); it != ji.at("dims").end(); ++it)
        in.dims[it.key()] = bounded(*it, who + " dims." + it.key());
      for (const auto& jp : ji.at("parts")) {
        PartTruth p;
        p.label = jp.at("label").get<std::uint32_t>();
        if (!labels.insert(p.label).second)
          throw Error(ErrorKind::format, src + ": part label " + std::to_string(p.label) + " is given twice", src);
        if (label_instance(p.label) != in.instance)  // its points would count for no piece
          throw Error(ErrorKind::format,
                      src + ": " + who + " part label " + std::to_string(p.label) + " is of instance " +
                          std::to_string(label_instance(p.label)),
                      src);
        const std::string part = who + " part " + std::to_string(p.label);
        p.name = jp.at("name").get<std::string>();
        try {
          p.kind = parse_part_kind(jp.at("kind").get<std::string>());
        } catch (const Error& e) {  // it does not know the file
          throw Error(ErrorKind::format, src + ": " + part + ": " + e.what(), src);
        }
        p.expected_type = jp.at("expected_type").get<std::string>();
        p.surface_area_m2 = bounded(jp.at("surface_area_m2"), part + " surface_area_m2");
        p.visible_fraction = fraction(jp.at("visible_fraction"), part + " visible_fraction");
        p.in_view_fraction = fraction(jp.at("in_view_fraction"), part + " in_view_fraction");
        p.occluded_fraction = fraction(jp.at("occluded_fraction"), part + " occluded_fraction");
        p.visible_area_m2 = bounded(jp.at("visible_area_m2"), part + " visible_area_m2");
        // truth written before observed_fraction existed: no incidence limit known
        p.observed_fraction = jp.contains("observed_fraction") ? fraction(jp["observed_fraction"], part + " observed_fraction")
                                                                : p.visible_fraction;
        p.height_m = bounded(jp.at("height_m"), part + " height_m");
        if (!jp.at("points").is_number_unsigned())  // get<size_t> wrapped -5 and cut 2.7
          throw Error(ErrorKind::format, src + ": " + part + " points is not a count (an integer >= 0)", src);
        p.points = jp.at("points").get<std::size_t>();
        p.distance_m = bounded(jp.at("distance_m"), part + " distance_m");
        const auto& c = jp.at("center_m");
        p.center_m = {bounded(c.at(0), part + " center_m"), bounded(c.at(1), part + " center_m"),
                      bounded(c.at(2), part + " center_m")};
        in.parts.push_back(p);
      }
      g.instances.push_back(std::move(in));
    }
    if (j.contains("scene")) g.scene = parse_scene(j["scene"].dump(), src);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::format, src + ": bad ground-truth JSON: " + e.what(), src);
  }
  return g;
}

std::vector<std::string> dataset_stems(const std::string& dir, std::size_t limit) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw Error(ErrorKind::existence, "'" + dir + "' is not a directory", dir);
  std::vector<std::string> stems, unpaired;
  for (const auto& e : fs::directory_iterator(dir)) {
    const fs::path p = e.path();
    const bool truth = p.extension() == ".json" && p.stem().extension() != ".scene";
    if (!truth && p.extension() != ".pcd") continue;
    const fs::path other = fs::path(p).replace_extension(truth ? ".pcd" : ".json");
    if (!fs::exists(other))
      unpaired.push_back(p.filename().string() + " has no " + other.filename().string());
    else if (truth)
      stems.push_back(fs::path(p).replace_extension("").string());
  }
  // A scene with a lost file was left out without a word (199 of 200 scored, "failed": 0).
  if (!unpaired.empty()) {
    std::sort(unpaired.begin(), unpaired.end());
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(3, unpaired.size()); ++i) list += (i ? ", " : "") + unpaired[i];
    if (unpaired.size() > 3) list += ", ...";
    throw Error(ErrorKind::format,
                "'" + dir + "': " + std::to_string(unpaired.size()) + " scene file(s) without their pair (" + list +
                    "): a dataset is STEM.pcd + STEM.json pairs; restore or remove them",
                dir);
  }
  std::sort(stems.begin(), stems.end());
  if (limit > 0 && stems.size() > limit) stems.resize(limit);
  if (stems.empty()) throw Error(ErrorKind::empty, "no STEM.pcd + STEM.json pair in '" + dir + "'", dir);
  return stems;
}

std::optional<Cloud> load_scene_cloud(const std::string& pcd_path, std::string& why) {
  try {
    return load_cloud(pcd_path);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::empty) throw;
    why = e.what();
    return std::nullopt;
  }
}

GroundTruth load_truth(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(ErrorKind::existence, "'" + path + "' does not exist", path);
  std::ifstream in(path);
  if (!in) throw Error(ErrorKind::permission, "cannot open '" + path + "'", path);
  std::stringstream ss;
  ss << in.rdbuf();
  GroundTruth g = parse_truth(ss.str(), path);
  // In a dataset of `domus simulate --random` every scene_NNNN.json is the truth of scene_NNNN:
  // one copied over another was evaluated against the wrong scene without a word.
  auto numbered = [](const std::string& n) {
    return n.size() > 6 && n.compare(0, 6, "scene_") == 0 &&
           n.find_first_not_of("0123456789", 6) == std::string::npos;
  };
  const std::string stem = std::filesystem::path(path).stem().string();
  if (numbered(stem) && numbered(g.name) && stem != g.name)
    throw Error(ErrorKind::format, path + ": the truth of " + g.name + ", not of " + stem + " (a file copied over another?)",
                path);
  return g;
}

void write_outputs(const SimResult& r, const std::string& stem) {
  save_pcd(r.cloud, stem + ".pcd");
  // A truth file cut short by a full disk, beside its complete cloud, made a corrupt pair that a
  // later eval stopped on: neither is left.
  const std::string json_path = stem + ".json";
  std::ofstream out(json_path);
  if (out) {
    out << to_json(r.truth) << "\n";
    out.close();
  }
  if (!out) {
    const std::string why = std::strerror(errno ? errno : EIO);
    std::remove(json_path.c_str());
    std::remove((stem + ".pcd").c_str());
    throw Error(ErrorKind::permission, "cannot write '" + json_path + "': " + why, json_path);
  }
}

}  // namespace domus::sim
