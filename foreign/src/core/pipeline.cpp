// The per-frame pipeline (levelling, then extraction) and its JSON form.
#include "domus/pipeline.hpp"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "domus/error.hpp"

namespace domus {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}


// Rounds v to a multiple of 1/inv_quantum (inv_quantum = 1e4 rounds to 0.1 mm for metres).
// Dividing by an exact power of ten gives the shortest decimal in the JSON text.
nlohmann::ordered_json num(double v, double inv_quantum) {
  if (!std::isfinite(v)) return nullptr;
  const double r = std::round(v * inv_quantum) / inv_quantum;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

constexpr double kMetre = 1e4;    // 0.1 mm
constexpr double kArea = 1e4;     // 1 cm^2 / 100
constexpr double kVariance = 1e8; // eigenvalues [m^2]: 1e-8 m^2
constexpr double kUnit = 1e6;     // unit vectors, rotation entries
constexpr double kMs = 1e3;       // microsecond

}  // namespace

SceneResult process(const Cloud& sensor_cloud, const PipelineOptions& options) {
  const auto t0 = Clock::now();
  if (options.transform && (options.camera_height_m || options.camera_pitch_deg))
    throw Error(ErrorKind::domain,
                "a transform and a camera height/pitch cannot both be given", "transform");
  if (options.camera_pitch_deg && !options.camera_height_m)
    throw Error(ErrorKind::domain, "a camera pitch needs a camera height", "camera_pitch_deg");
  validate(options.extraction);
  validate(options.levelling);  // checked even when the transform is given: a bad value is a mistake
  if (sensor_cloud.xyz.size() != std::size_t(sensor_cloud.width) * sensor_cloud.height)
    throw Error(ErrorKind::domain,
                "cloud size " + std::to_string(sensor_cloud.xyz.size()) + " is not width*height (" +
                    std::to_string(sensor_cloud.width) + "x" + std::to_string(sensor_cloud.height) + ")",
                sensor_cloud.source);

  SceneResult r;
  r.path = sensor_cloud.source;
  r.input_points = sensor_cloud.size();
  r.valid_points = sensor_cloud.count_valid();
  r.organized = sensor_cloud.organized();
  r.width = sensor_cloud.width;
  r.height = sensor_cloud.height;
  if (r.valid_points == 0)
    throw Error(ErrorKind::empty,
                (sensor_cloud.source.empty() ? std::string("the cloud") : sensor_cloud.source) +
                    " has no valid point",
                sensor_cloud.source);

  Levelling lev;
  if (options.transform) {
    check_rigid_transform(*options.transform);
    lev.sensor_to_base = *options.transform;
    lev.method = "given";
    lev.camera_height_m = (*options.transform)(2, 3);  // z of the sensor origin in the base frame
  } else if (options.camera_height_m) {
    const double h = *options.camera_height_m;
    const double pitch = options.camera_pitch_deg.value_or(0.0);
    if (!std::isfinite(h) || h <= 0.0 || h > 100.0)
      throw Error(ErrorKind::domain, "camera height must be in (0, 100] m, got " + str(h),
                  "camera_height_m");
    if (!std::isfinite(pitch) || pitch < -90.0 || pitch > 90.0)
      throw Error(ErrorKind::domain, "camera pitch must be in [-90, 90] deg, got " + str(pitch),
                  "camera_pitch_deg");
    lev.sensor_to_base = transform_from_height_pitch(h, pitch);
    lev.method = "height_pitch";
    lev.camera_height_m = h;
  } else if (options.levelling.frame == InputFrame::base) {
    lev.sensor_to_base = Eigen::Matrix4d::Identity();
    lev.method = "identity";
    lev.camera_height_m = 0.0;
  } else {
    lev = estimate_levelling(sensor_cloud, options.levelling);
  }
  r.levelling = lev;
  r.base = transform_cloud(sensor_cloud, lev.sensor_to_base);
  r.base.source = sensor_cloud.source;
  r.levelling_ms = ms_since(t0);

  r.extraction = extract(r.base, options.extraction);
  const auto t1 = Clock::now();
  mark_hidden_tops(r.base, lev.sensor_to_base, r.extraction.components);
  const double hidden_ms = ms_since(t1);
  r.extraction.timing.push_back({"hidden_tops", hidden_ms});
  r.extraction.total_ms += hidden_ms;
  return r;
}

Recognition recognise(const SceneResult& scene, const std::vector<Model>& models, RecognitionParams params) {
  // an input declared in the base frame (identity) says nothing about where the sensor is
  if (std::isnan(params.sensor_height_m) && scene.levelling.method != "identity")
    params.sensor_height_m = scene.levelling.sensor_to_base(2, 3);
  return recognise(scene.extraction.components, models, params);
}

std::string to_json(const SceneResult& r, int indent) {
  using J = nlohmann::ordered_json;
  J j;
  j["input"] = J{{"path", r.path},
                 {"points", r.input_points},
                 {"valid_points", r.valid_points},
                 {"organized", r.organized},
                 {"width", r.width},
                 {"height", r.height}};
  J t = J::array();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      t.push_back(num(r.levelling.sensor_to_base(i, k), kUnit));
  j["transform"] = t;
  j["levelling"] = J{{"method", r.levelling.method},
                     {"camera_height_m", num(r.levelling.camera_height_m, kMetre)},
                     {"floor_points", r.levelling.floor_points},
                     {"floor_rms_m", num(r.levelling.floor_rms_m, kMetre * 10)}};
  J timing;
  timing["total"] = num(r.levelling_ms + r.extraction.total_ms, kMs);
  timing["levelling"] = num(r.levelling_ms, kMs);
  for (const auto& s : r.extraction.timing) timing[s.stage] = num(s.ms, kMs);
  j["timing_ms"] = timing;

  J comps = J::array();
  for (const auto& c : r.extraction.components) {
    J pv = J::array();
    for (int i = 0; i < 3; ++i)
      pv.push_back(J{num(c.pca_vectors(i, 0), kUnit), num(c.pca_vectors(i, 1), kUnit),
                     num(c.pca_vectors(i, 2), kUnit)});
    J fp = J::array();
    for (const auto& p : c.footprint) fp.push_back(J{num(p.x(), kMetre), num(p.y(), kMetre)});
    comps.push_back(J{{"id", c.id},
                      {"type", to_string(c.type)},
                      {"points", c.points},
                      {"height", num(c.height, kMetre)},
                      {"height_dev", num(c.height_dev, kMetre)},
                      {"area", num(c.area, kArea)},
                      {"center", J{num(c.center.x(), kMetre), num(c.center.y(), kMetre),
                                   num(c.center.z(), kMetre)}},
                      {"z_min", num(c.z_min, kMetre)},
                      {"z_max", num(c.z_max, kMetre)},
                      {"pca_values", J{num(c.pca_values(0), kVariance), num(c.pca_values(1), kVariance),
                                       num(c.pca_values(2), kVariance)}},
                      {"pca_vectors", pv},
                      {"footprint", fp},
                      {"top_cut", c.top_cut},
                      {"top_hidden", c.top_hidden}});
  }
  j["components"] = comps;
  // Paths need not be UTF-8: replace what is not instead of throwing.
  return j.dump(indent, ' ', false, J::error_handler_t::replace);
}

}  // namespace domus
