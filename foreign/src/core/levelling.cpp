// Levelling: the sensor -> base transform, given or estimated from the data.
//
// Estimation (docs/extraction.md, "Levelling"): on an even subsample of the points, the up
// direction is the one, within a cone around a prior axis (-y for an optical frame, +z for a
// z-up one), along which the heights concentrate most sharply — every horizontal surface (floor,
// table tops, seats) then falls into a single histogram bin. A coarse-to-fine search over the
// cone finds it; the floor is then the lowest well-supported height peak with (almost) nothing
// below it, refined by a least-squares plane fit. RANSAC is not used: on office1 the floor is a
// small strip of the image and random triples almost never land on it. Local normals are not used: Kinect depth is quantised in steps
// of several centimetres at 4-5 m, which makes per-pixel normals useless there.
#include "domus/levelling.hpp"


#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "domus/error.hpp"
#include "input_detail.hpp"

namespace domus {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A deterministic subsample of at most `target` valid points.
std::vector<Eigen::Vector3f> subsample(const Cloud& c, std::size_t target) {
  std::size_t valid = 0;
  for (const auto& p : c.xyz) valid += Cloud::valid(p) ? 1 : 0;
  const std::size_t step = std::max<std::size_t>(1, (valid + target - 1) / target);
  std::vector<Eigen::Vector3f> out;
  out.reserve(valid / step + 1);
  std::size_t k = 0;
  for (const auto& p : c.xyz)
    if (Cloud::valid(p) && k++ % step == 0) out.push_back(p);
  return out;
}

struct FloorFit {
  bool ok = false;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double offset = 0;          // floor: up . p = offset
  std::size_t support = 0;    // sampled points on the floor
  double rms = 0;
  double below = 0;           // share of sampled points clearly below the floor
};

// Least-squares refinement of a plane (unit normal u, offset h) from the points within tol.
FloorFit refine_plane(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3d u, double h,
                      double tol, bool refine_normal) {
  FloorFit fit;
  const Eigen::Vector3d u0 = u;
  for (int it = 0; it < 3; ++it) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const auto& pf : pts) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (std::abs(p.dot(u) - h) <= tol) { mean += p; ++n; }
    }
    if (n < 10) return fit;
    mean /= static_cast<double>(n);
    if (refine_normal) {
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const auto& pf : pts) {
        const Eigen::Vector3d p = pf.cast<double>();
        if (std::abs(p.dot(u) - h) <= tol) cov += (p - mean) * (p - mean).transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
      Eigen::Vector3d nrm = es.eigenvectors().col(0);
      if (nrm.dot(u0) < 0) nrm = -nrm;
      if (nrm.dot(u0) > std::cos(15.0 * kPi / 180.0)) u = nrm;
    }
    h = mean.dot(u);
    double ss = 0;
    std::size_t below = 0;
    for (const auto& pf : pts) {
      const double d = pf.cast<double>().dot(u) - h;
      if (std::abs(d) <= tol) ss += d * d;
      if (d < -3 * tol) ++below;
    }
    fit.rms = std::sqrt(ss / static_cast<double>(n));
    fit.support = n;
    fit.below = static_cast<double>(below) / static_cast<double>(pts.size());
  }
  fit.ok = true;
  fit.up = u;
  fit.offset = h;
  return fit;
}

// How sharply the heights along u concentrate into narrow peaks of a 2 cm-bin histogram:
// maximal when the horizontal surfaces (floor, table tops, seats) each collapse into one bin.
double concentration(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& u, double bin,
                     std::vector<std::uint32_t>& hist) {
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (const auto& p : pts) {
    const float h = p.dot(u);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const std::size_t nb = std::min<std::size_t>(200000, static_cast<std::size_t>((hi - lo) / bin) + 2);
  hist.assign(nb, 0);
  const float inv = static_cast<float>(1.0 / bin);
  for (const auto& p : pts) ++hist[std::min(nb - 1, static_cast<std::size_t>((p.dot(u) - lo) * inv))];
  // High-pass: how far each bin rises above the mean of the bins 6-12 cm away on either side.
  // (A plain sum of squares prefers whatever direction shortens the overall height range.)
  double s = 0;
  const int n = static_cast<int>(hist.size());
  for (int b = 0; b < n; ++b) {
    double m = 0;
    int k = 0;
    for (int d = 3; d <= 6; ++d) {
      if (b - d >= 0) { m += hist[static_cast<std::size_t>(b - d)]; ++k; }
      if (b + d < n) { m += hist[static_cast<std::size_t>(b + d)]; ++k; }
    }
    const double e = hist[static_cast<std::size_t>(b)] - (k ? m / k : 0.0);
    if (e > 0) s += e * e;
  }
  return s;
}

// Unit vector at polar angle `theta` (from `axis`) and azimuth `phi`.
Eigen::Vector3f around(const Eigen::Vector3f& axis, double theta, double phi) {
  Eigen::Vector3f a = axis.normalized();
  Eigen::Vector3f e1 = std::abs(a.x()) < 0.9f ? a.cross(Eigen::Vector3f::UnitX()).normalized()
                                              : a.cross(Eigen::Vector3f::UnitY()).normalized();
  Eigen::Vector3f e2 = a.cross(e1);
  return (std::cos(theta) * a + std::sin(theta) * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
}

// The up direction within `cone_deg` of `axis` that makes the heights most concentrated,
// searched coarse to fine (2.5 deg on a third of the samples, then 0.5 deg and 0.1 deg).
Eigen::Vector3f best_up(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& axis,
                        double cone_deg, double bin) {
  std::vector<std::uint32_t> hist;
  // The coarse stage scans the whole cone on every third sample; the finer ones use them all.
  std::vector<Eigen::Vector3f> coarse;
  coarse.reserve(pts.size() / 3 + 1);
  for (std::size_t i = 0; i < pts.size(); i += 3) coarse.push_back(pts[i]);
  Eigen::Vector3f best = axis.normalized();
  const double deg = kPi / 180.0;
  Eigen::Vector3f centre = best;
  double radius = cone_deg * deg;
  for (double step : {2.5 * deg, 0.5 * deg, 0.1 * deg}) {
    const std::vector<Eigen::Vector3f>& sample = step > 1.0 * deg ? coarse : pts;
    double best_s = concentration(sample, best, bin, hist);
    if (step > radius) step = radius;
    // rings at step, 2 step, ... up to the radius, counted (a tolerance added to th would give
    // 1e-9 / step rings for a cone of 1e-20 degrees)
    const int rings = std::max(1, static_cast<int>(std::floor(radius / step + 1e-6)));
    for (int ring = 1; ring <= rings; ++ring) {
      const double th = ring * step;
      const int nphi = std::max(6, static_cast<int>(std::ceil(2 * kPi * std::sin(th) / step)));
      for (int k = 0; k < nphi; ++k) {
        const Eigen::Vector3f u = around(centre, th, 2 * kPi * k / nphi);
        if (u.dot(axis.normalized()) < std::cos(cone_deg * deg)) continue;
        const double sc = concentration(sample, u, bin, hist);
        if (sc > best_s) { best_s = sc; best = u; }
      }
    }
    centre = best;
    radius = step * 1.5;
  }
  return best;
}

// The floor along up direction u: the lowest height peak holding at least min_floor_fraction of
// the samples with (almost) nothing below it, refined by least squares.
FloorFit find_floor(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& u,
                    const LevellingParams& P, bool refine_normal) {
  FloorFit fit;
  const double bin = 0.02;
  std::vector<std::uint32_t> hist;
  concentration(pts, u, bin, hist);
  float lo = std::numeric_limits<float>::max();
  for (const auto& p : pts) lo = std::min(lo, p.dot(u));
  const double need = P.min_floor_fraction * static_cast<double>(pts.size());
  std::size_t below = 0;
  for (std::size_t b = 0; b + 2 < hist.size(); ++b) {
    const double three = static_cast<double>(hist[b]) + hist[b + 1] + hist[b + 2];
    if (three >= need) {
      if (static_cast<double>(below) > 0.03 * static_cast<double>(pts.size())) break;
      std::size_t pb = b;
      for (std::size_t k = b + 1; k <= b + 2; ++k) if (hist[k] > hist[pb]) pb = k;
      const double h0 = lo + (static_cast<double>(pb) + 0.5) * bin;
      fit = refine_plane(pts, u.cast<double>(), h0, P.floor_inlier_m, refine_normal);
      if (fit.ok) {
        // A floor is a peak: denser than the slab of the same thickness just above it (a wall
        // filling the view spreads its points evenly over height and has no such peak).
        std::size_t above = 0;
        const double t = P.floor_inlier_m;
        for (const auto& p : pts) {
          const double d = p.cast<double>().dot(fit.up) - fit.offset;
          if (d > 2 * t && d <= 4 * t) ++above;
        }
        if (static_cast<double>(fit.support) < P.min_floor_contrast * static_cast<double>(above))
          fit.ok = false;
      }
      return fit;
    }
    below += hist[b];
  }
  return fit;
}

// Rotation whose third row is `up` and whose first row is `forward` projected orthogonally.
Eigen::Matrix3d frame_from_up(const Eigen::Vector3d& up, const Eigen::Vector3d& forward_hint,
                              const Eigen::Vector3d& fallback) {
  Eigen::Vector3d x = forward_hint - forward_hint.dot(up) * up;
  if (x.norm() < 0.2) x = fallback - fallback.dot(up) * up;
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = up.transpose();
  return R;
}

Eigen::Matrix4d make_transform(const Eigen::Matrix3d& R, double floor_offset) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T(2, 3) = -floor_offset;  // z_base = up . p - offset
  return T;
}

}  // namespace

const char* to_string(InputFrame f) {
  switch (f) {
    case InputFrame::automatic: return "auto";
    case InputFrame::optical: return "optical";
    case InputFrame::zup: return "zup";
    case InputFrame::base: return "base";
  }
  return "?";
}

InputFrame parse_input_frame(const std::string& name) {
  if (name == "auto" || name == "automatic") return InputFrame::automatic;
  if (name == "optical") return InputFrame::optical;
  if (name == "zup") return InputFrame::zup;
  if (name == "base") return InputFrame::base;
  throw Error(ErrorKind::domain, "unknown frame '" + name + "' (expected auto, optical, zup or base)",
              name);
}

Eigen::Matrix4d transform_from_height_pitch(double height_m, double pitch_deg) {
  if (!std::isfinite(height_m) || height_m <= 0 || height_m > 10)
    throw Error(ErrorKind::domain, "camera height must be in (0, 10] m", "camera_height");
  if (!std::isfinite(pitch_deg) || pitch_deg < -90 || pitch_deg > 90)
    throw Error(ErrorKind::domain, "pitch must be in [-90, 90] degrees", "pitch");
  const double a = pitch_deg * kPi / 180.0;
  // Optical axes in the base frame: z_cam (forward, pitched down), x_cam (right), y_cam (down).
  const Eigen::Vector3d zc(std::cos(a), 0, -std::sin(a));
  const Eigen::Vector3d xc(0, -1, 0);
  const Eigen::Vector3d yc = zc.cross(xc);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 0) = xc;
  T.block<3, 1>(0, 1) = yc;
  T.block<3, 1>(0, 2) = zc;
  T(2, 3) = height_m;
  return T;
}

void validate(const LevellingParams& P) {
  if (P.max_samples < 100 || P.max_samples > 1000000)
    throw Error(ErrorKind::domain, "max_samples must be in [100, 1000000]", "max_samples");
  if (!(P.prior_cone_deg > 0 && P.prior_cone_deg < 90))
    throw Error(ErrorKind::domain, "prior_cone_deg must be in (0, 90)", "prior_cone_deg");
  if (!(P.min_floor_contrast >= 1))
    throw Error(ErrorKind::domain, "min_floor_contrast must be >= 1", "min_floor_contrast");
  if (!(P.min_camera_height_m >= 0 && P.max_camera_height_m > P.min_camera_height_m))
    throw Error(ErrorKind::domain, "camera height bounds must satisfy 0 <= min < max", "min_camera_height_m");
  if (!(P.min_floor_fraction > 0 && P.min_floor_fraction < 1))
    throw Error(ErrorKind::domain, "min_floor_fraction must be in (0, 1)", "min_floor_fraction");
  if (!(P.floor_inlier_m > 0 && P.floor_inlier_m < 1))
    throw Error(ErrorKind::domain, "floor_inlier_m must be in (0, 1) m", "floor_inlier_m");

}

Levelling estimate_levelling(const Cloud& cloud, const LevellingParams& P) {
  check_cloud_shape(cloud);
  validate(P);
  Levelling L;
  if (P.frame == InputFrame::base) {
    L.method = "identity";
    return L;
  }
  const std::vector<Eigen::Vector3f> pts = subsample(cloud, P.max_samples);
  if (pts.empty())
    throw Error(ErrorKind::empty, cloud.source + ": the cloud has no valid point", cloud.source);

  FloorFit best;
  InputFrame best_frame = InputFrame::optical;
  bool optical_possible = P.frame == InputFrame::optical;
  if (P.frame == InputFrame::automatic) {
    // In an optical frame z is depth: every valid point lies in front of the sensor.
    std::size_t ahead = 0;
    for (const auto& p : pts) ahead += p.z() > 0 ? 1 : 0;
    optical_possible = static_cast<double>(ahead) >= 0.99 * static_cast<double>(pts.size());
  }
  auto plausible = [&](const FloorFit& f) {
    return -f.offset >= P.min_camera_height_m && -f.offset <= P.max_camera_height_m;
  };
  double implausible_m = std::numeric_limits<double>::quiet_NaN();  // a sensor height refused
  if (optical_possible) {
    const Eigen::Vector3f up = best_up(pts, Eigen::Vector3f(0, -1, 0), P.prior_cone_deg, 0.02);
    FloorFit f = find_floor(pts, up, P, true);
    // The sensor must stand at a plausible height above the floor it found.
    if (f.ok && plausible(f)) {
      best = f;
      best_frame = InputFrame::optical;
    } else if (f.ok) {
      implausible_m = -f.offset;
    }
  }
  if (!best.ok && (P.frame == InputFrame::automatic || P.frame == InputFrame::zup)) {
    const bool declared = P.frame == InputFrame::zup;
    const Eigen::Vector3f up =
        declared ? Eigen::Vector3f(0, 0, 1) : best_up(pts, Eigen::Vector3f(0, 0, 1), P.prior_cone_deg, 0.02);
    FloorFit f = find_floor(pts, up, P, !declared);
    // A declared zup frame says nothing of where the sensor is. A cloud that looks optical
    // (every point in front of the sensor) read as zup instead must still have its sensor at a
    // plausible height: a camera 0.12 m high, refused as optical, came out 0.5 m below the
    // floor with a wall taken for it.
    if (f.ok && (declared || !optical_possible || plausible(f))) {
      best = f;
      best_frame = InputFrame::zup;
    } else if (f.ok && std::isnan(implausible_m)) {
      implausible_m = -f.offset;
    }
  }
  if (!best.ok) {
    std::string why = ": no floor found to level the cloud";
    if (!std::isnan(implausible_m)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    ": no plausible floor found to level the cloud (the best puts the sensor %.2f m above it, "
                    "outside [%.2f, %.2f] m: min_camera_height_m, max_camera_height_m)",
                    implausible_m, P.min_camera_height_m, P.max_camera_height_m);
      why = buf;
    }
    throw Error(ErrorKind::domain,
                (cloud.source.empty() ? std::string("cloud") : cloud.source) + why +
                    "; give the sensor -> base transform or the camera's height and pitch, or declare the frame "
                    "(options transform, camera_height and pitch, frame; domus: --transform, "
                    "--camera-height/--pitch, --frame)",
                "floor");
  }

  Eigen::Matrix3d R;
  if (best_frame == InputFrame::optical) {
    R = frame_from_up(best.up, Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY());
    L.method = "estimated_optical";
  } else {
    // Keep the input's horizontal axes (rotated minimally onto the refined up direction).
    const Eigen::Matrix3d Q =
        Eigen::Quaterniond::FromTwoVectors(best.up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    R = Q;
    L.method = "estimated_zup";
  }
  L.sensor_to_base = make_transform(R, best.offset);
  L.camera_height_m = -best.offset;
  L.floor_points = best.support;
  L.floor_rms_m = best.rms;
  return L;
}

Cloud transform_cloud(const Cloud& in, const Eigen::Matrix4d& T) {
  check_cloud_shape(in);
  check_rigid_transform(T);  // a zero, scaled or NaN matrix made every point invalid, silently
  Cloud out;
  out.width = in.width;
  out.height = in.height;
  out.rgb = in.rgb;
  out.label = in.label;
  out.source = in.source;
  out.xyz.resize(in.xyz.size());
  const Eigen::Matrix3f R = T.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f t = T.topRightCorner<3, 1>().cast<float>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < in.xyz.size(); ++i) {
    const Eigen::Vector3f& p = in.xyz[i];
    out.xyz[i] = Cloud::valid(p) ? Eigen::Vector3f(R * p + t) : Eigen::Vector3f(nan, nan, nan);
  }
  return out;
}

void check_rigid_transform(const Eigen::Matrix4d& T) {
  if (!T.allFinite()) throw Error(ErrorKind::domain, "the transform has a non-finite entry", "transform");
  const Eigen::RowVector4d last = T.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw Error(ErrorKind::domain, "the transform's last row must be 0 0 0 1", "transform");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3 || R.determinant() < 0)
    throw Error(ErrorKind::domain,
                "the transform's 3x3 part must be a rotation (orthonormal, determinant +1)",
                "transform");
}

Eigen::Matrix4d read_transform_file(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw Error(ErrorKind::existence, path + ": no such transform file", path);
  input_detail::require_readable_file(path);  // a directory or a device is no transform file
  std::ifstream f(path);
  if (!f) throw Error(ErrorKind::permission, path + ": cannot open the transform file", path);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  for (char& ch : text)
    if (ch == ',' || ch == '[' || ch == ']' || ch == ';') ch = ' ';
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    try {
      std::size_t used = 0;
      const double x = std::stod(tok, &used);
      if (used != tok.size() || !std::isfinite(x)) throw std::invalid_argument(tok);
      v.push_back(x);
    } catch (const std::exception&) {
      throw Error(ErrorKind::format, path + ": not a number in the transform: '" + tok + "'", path);
    }
  }
  if (v.size() != 16)
    throw Error(ErrorKind::format,
                path + ": a transform needs 16 numbers (row-major 4x4), found " +
                    std::to_string(v.size()),
                path);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<std::size_t>(r * 4 + c)];
  if (std::abs(T(3, 0)) + std::abs(T(3, 1)) + std::abs(T(3, 2)) > 1e-9 || std::abs(T(3, 3) - 1) > 1e-9)
    throw Error(ErrorKind::format, path + ": the last row of the transform must be 0 0 0 1", path);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0)
    throw Error(ErrorKind::format, path + ": the rotation part of the transform is not a rotation",
                path);
  return T;
}

}  // namespace domus
