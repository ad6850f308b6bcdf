// Learning a furniture model from views of one piece (domus/learn.hpp, docs/learning.md).
#include "domus/learn.hpp"

// GCC 12 reports -Warray-bounds inside Eigen's SSE loads of 3-vectors, instantiated by PCL's ICP
// (Umeyama) and TransformationEstimation2D: a known false positive in third-party templates.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "domus/error.hpp"
#include "input_detail.hpp"
#include "polygon2d.hpp"
#include "domus/levelling.hpp"
#include "domus/simulate.hpp"

namespace domus {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vec2 = Eigen::Vector2d;
using PC = pcl::PointCloud<pcl::PointXYZ>;

std::string f3(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string f1(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// ---------------------------------------------------------------- 2D geometry
// Distance from p to a component's floor projection (its footprint, else its centre).
double distance_to(const Vec2& p, const Component& c) {
  if (c.footprint.empty()) return (p - c.center.head<2>()).norm();
  return detail::point_polygon_distance(p, c.footprint);
}

// ---------------------------------------------------------------- components
int largest_horizontal(const std::vector<Component>& cs) {
  int best = -1;
  for (std::size_t i = 0; i < cs.size(); ++i)
    if (cs[i].type == ComponentType::horizontal && (best < 0 || cs[i].area > cs[static_cast<std::size_t>(best)].area))
      best = static_cast<int>(i);
  return best;
}

// A component moved by a rigid transform that keeps z up (a levelled view -> the merged frame).
Component moved(const Component& c, const Eigen::Matrix4d& T) {
  Component m = c;
  const Eigen::Matrix2d R = T.topLeftCorner<2, 2>();
  const Vec2 t = T.block<2, 1>(0, 3);
  m.center = T.topLeftCorner<3, 3>() * c.center + T.block<3, 1>(0, 3);
  for (auto& p : m.footprint) p = R * p + t;
  m.normal_xy = R * c.normal_xy;
  const double dz = T(2, 3);
  m.z_min += dz;
  m.z_max += dz;
  m.height += dz;
  return m;
}

// The recognition's relations of an adjacent component to a main plane of height H
// (RecognitionParams; docs/recognition.md §3).
std::string relation_of(const Component& c, double H, const RecognitionParams& p) {
  if (c.type == ComponentType::leg) return "under";
  if (c.z_max > H + p.level_tolerance_m && c.z_min >= H - p.reach_m) return "above";
  if (c.z_min < H - p.level_tolerance_m && c.z_max > H + p.level_tolerance_m) return "across";
  if (c.z_max <= H + p.level_tolerance_m) return "below";
  return "touching";
}

// ---------------------------------------------------------------- point clouds
PC::Ptr to_pcl(const std::vector<Eigen::Vector3f>& pts) {
  PC::Ptr pc(new PC);
  pc->reserve(pts.size());
  for (const auto& p : pts) pc->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pc->width = static_cast<std::uint32_t>(pc->size());
  pc->height = 1;
  pc->is_dense = true;
  return pc;
}

PC::Ptr voxel(const PC::Ptr& in, double leaf) {
  PC::Ptr out(new PC);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(in);
  const float l = static_cast<float>(leaf);
  vg.setLeafSize(l, l, l);
  vg.filter(*out);
  return out;
}

struct Fit {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  double rms = std::numeric_limits<double>::infinity();
  double overlap = 0;
  bool better_than(const Fit& o) const {
    if (std::abs(overlap - o.overlap) > 0.02) return overlap > o.overlap;
    return rms < o.rms;
  }
};

Fit evaluate(const PC& src, const Eigen::Matrix4d& T, const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, double inlier) {
  Fit f;
  f.T = T;
  std::size_t n = 0;
  double sum = 0;
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  const Eigen::Matrix4f Tf = T.cast<float>();
  for (const auto& p : src) {
    const Eigen::Vector4f q = Tf * Eigen::Vector4f(p.x, p.y, p.z, 1.f);
    if (tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, idx, d2) == 1 && d2[0] <= inlier * inlier) {
      ++n;
      sum += d2[0];
    }
  }
  f.overlap = src.empty() ? 0.0 : double(n) / double(src.size());
  f.rms = n ? std::sqrt(sum / double(n)) : std::numeric_limits<double>::infinity();
  return f;
}

// The planar part (x, y, yaw) of a rigid motion.
Eigen::Matrix4d planar_part(const Eigen::Matrix4d& T) {
  const double yaw = std::atan2(T(1, 0), T(0, 0));
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 0) = std::cos(yaw);
  P(0, 1) = -std::sin(yaw);
  P(1, 0) = std::sin(yaw);
  P(1, 1) = std::cos(yaw);
  P(0, 3) = T(0, 3);
  P(1, 3) = T(1, 3);
  return P;
}

Eigen::Matrix4d icp(const PC::Ptr& src, const PC::Ptr& tgt, const Eigen::Matrix4d& init, double max_corr, int iters) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  using TE2D = pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ>;
  icp.setTransformationEstimation(TE2D::Ptr(new TE2D));
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  icp.setMaxCorrespondenceDistance(max_corr);
  icp.setMaximumIterations(iters);
  icp.setTransformationEpsilon(1e-9);
  icp.setEuclideanFitnessEpsilon(1e-9);
  PC out;
  icp.align(out, init.cast<float>());
  // keep the motion planar (x, y, yaw): the views are levelled
  return planar_part(icp.getFinalTransformation().cast<double>());
}

Eigen::Matrix4d planar(double x, double y, double yaw_rad) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  P(0, 0) = std::cos(yaw_rad);
  P(0, 1) = -std::sin(yaw_rad);
  P(1, 0) = std::sin(yaw_rad);
  P(1, 1) = std::cos(yaw_rad);
  P(0, 3) = x;
  P(1, 3) = y;
  return P;
}

// One view, levelled and cut down to the piece.
struct PreparedView {
  SceneResult scene;
  int main = -1;
  std::vector<int> piece;                  // main + adjacent components
  std::vector<Eigen::Vector3f> points;     // piece points, base frame
};

PreparedView prepare_view(const LearnView& v, const LearnParams& p) {
  PreparedView pv;
  PipelineOptions po = p.pipeline;
  po.transform = v.pose;
  if (v.pose) {
    po.camera_height_m.reset();
    po.camera_pitch_deg.reset();
  }
  po.extraction.keep_indices = false;
  pv.scene = process(v.cloud, po);
  const auto& cs = pv.scene.extraction.components;
  pv.main = largest_horizontal(cs);
  if (pv.main < 0)
    throw Error(ErrorKind::domain,
                v.name + ": no horizontal plane found (the piece's main plane must be seen in every view)",
                v.name);
  pv.piece.push_back(pv.main);
  for (int a : adjacent_components(cs, pv.main, p.adjacency)) pv.piece.push_back(a);
  const Component& m = cs[static_cast<std::size_t>(pv.main)];
  const double zlo = p.pipeline.extraction.floor_cut_m, zhi = p.pipeline.extraction.max_height_m;
  for (const auto& q : pv.scene.base.xyz) {
    if (!Cloud::valid(q) || q.z() < zlo || q.z() > zhi) continue;
    if (distance_to(Vec2(q.x(), q.y()), m) <= p.crop_margin_m) pv.points.push_back(q);
  }
  return pv;
}

std::vector<Eigen::Vector3f> to_points(const PC& pc) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(pc.size());
  for (const auto& q : pc) out.emplace_back(q.x, q.y, q.z);
  return out;
}

std::string side_of(const Vec2& local) {
  if (std::abs(local.x()) >= std::abs(local.y())) return local.x() >= 0 ? "front" : "back";
  return local.y() >= 0 ? "left" : "right";
}

std::string opposite_side(const std::string& s) {
  if (s == "front") return "back";
  if (s == "back") return "front";
  if (s == "left") return "right";
  if (s == "right") return "left";
  return "";
}

bool is_side(const std::string& s) { return s == "front" || s == "back" || s == "left" || s == "right"; }

std::string number(double v) {
  if (!std::isfinite(v)) throw Error(ErrorKind::internal, "learn: a non-finite feature value", "model");
  char b[64];
  std::snprintf(b, sizeof b, "%.4f", v == 0.0 ? 0.0 : v);
  std::string s = b;
  if (s == "-0.0000") s = "0.0000";
  return s;
}

std::string prolog_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20) q += ' ';
    else q += c;
  }
  return q + "\"";
}

std::string comment_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  return o;
}

}  // namespace

void validate(const LearnParams& p) {
  auto check = [](bool ok, const char* name) {
    if (!ok) throw Error(ErrorKind::domain, std::string("learn parameter ") + name + " out of range", name);
  };
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  check(nonneg(p.crop_margin_m), "crop_margin_m");
  check(p.icp_voxel_m >= 1e-3 && std::isfinite(p.icp_voxel_m), "icp_voxel_m");
  check(pos(p.icp_max_correspondence_m), "icp_max_correspondence_m");
  check(p.icp_max_iterations >= 1 && p.icp_max_iterations <= 10000, "icp_max_iterations");
  check(pos(p.coarse_yaw_step_deg) && p.coarse_yaw_step_deg <= 180, "coarse_yaw_step_deg");
  check(pos(p.inlier_distance_m), "inlier_distance_m");
  check(p.min_overlap >= 0 && p.min_overlap <= 1, "min_overlap");
  check(pos(p.max_rms_m), "max_rms_m");
  check(p.voxel_m >= 1e-3 && p.voxel_m <= 0.1, "voxel_m");  // below 1 mm PCL's voxel grid overflows
  check(pos(p.match_distance_m), "match_distance_m");
  check(p.match_normal_deg >= 0 && p.match_normal_deg <= 90, "match_normal_deg");
  check(nonneg(p.min_height_eps_m), "min_height_eps_m");
  check(nonneg(p.min_height_dev_eps_m), "min_height_dev_eps_m");
  check(nonneg(p.min_area_eps_frac), "min_area_eps_frac");
  check(nonneg(p.min_area_eps_m2), "min_area_eps_m2");
  check(nonneg(p.min_center_eps_m), "min_center_eps_m");
  check(nonneg(p.centre_radius_m), "centre_radius_m");
  validate(p.adjacency);
  validate(p.pipeline.extraction);
}

bool valid_model_name(const std::string& n) {
  if (n.empty() || n.size() > 64 || !(n[0] >= 'a' && n[0] <= 'z')) return false;
  for (char c : n)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

LearnResult learn_model(const std::string& name, const std::vector<LearnView>& views, const LearnParams& p,
                        const LearnProgress& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  if (!valid_model_name(name))
    throw Error(ErrorKind::domain,
                "bad model name '" + name + "': it must be a Prolog atom of lower-case letters, digits and _, "
                "starting with a letter (at most 64 characters)",
                name);
  if (views.empty()) throw Error(ErrorKind::domain, "learning needs at least one view", "views");
  validate(p);
  const bool poses = std::all_of(views.begin(), views.end(), [](const LearnView& v) { return bool(v.pose); });

  LearnResult r;
  r.name = name;
  std::vector<PreparedView> pv;
  pv.reserve(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    pv.push_back(prepare_view(views[i], p));
    const PreparedView& v = pv.back();
    const Component& m = v.scene.extraction.components[static_cast<std::size_t>(v.main)];
    say("view " + std::to_string(i + 1) + "/" + std::to_string(views.size()) + " " + views[i].name + ": " +
        std::to_string(v.scene.extraction.components.size()) + " components, main plane " + m.id + " at " +
        f3(m.height) + " m, " + f3(m.area) + " m2; " + std::to_string(v.points.size()) + " piece points (" +
        v.scene.levelling.method + ")");
    if (v.points.size() < 50)
      throw Error(ErrorKind::domain, "view " + views[i].name + ": too few points of the piece (" +
                                         std::to_string(v.points.size()) + ")", views[i].name);
  }

  // ---- registration onto the growing merged cloud
  std::vector<Eigen::Matrix4d> T(views.size(), Eigen::Matrix4d::Identity());  // base_i -> merged
  std::vector<Eigen::Vector3f> merged = pv[0].points;
  LearnViewReport rep0;
  rep0.name = views[0].name;
  rep0.piece_points = pv[0].points.size();
  rep0.components = pv[0].scene.extraction.components.size();
  r.views.push_back(rep0);
  for (std::size_t i = 1; i < views.size(); ++i) {
    PC::Ptr tgt = voxel(to_pcl(merged), p.icp_voxel_m);
    PC::Ptr src = voxel(to_pcl(pv[i].points), p.icp_voxel_m);
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(tgt);
    // the coarse search runs on clouds twice as coarse
    PC::Ptr tgt_c = voxel(tgt, 2 * p.icp_voxel_m), src_c = voxel(src, 2 * p.icp_voxel_m);
    const double c1 = p.icp_max_correspondence_m, c2 = p.icp_max_correspondence_m / 3;
    Fit best;
    std::vector<Eigen::Matrix4d> inits;
    if (poses) {
      inits.push_back(Eigen::Matrix4d::Identity());
    } else {
      const Component& ms = pv[i].scene.extraction.components[static_cast<std::size_t>(pv[i].main)];
      const Component& m0 = pv[0].scene.extraction.components[static_cast<std::size_t>(pv[0].main)];
      const int steps = std::max(1, int(std::lround(360.0 / p.coarse_yaw_step_deg)));
      for (int k = 0; k < steps; ++k) {
        const double yaw = 2 * kPi * k / steps;
        inits.push_back(planar(m0.center.x(), m0.center.y(), yaw) * planar(-ms.center.x(), -ms.center.y(), 0));
      }
    }
    for (const auto& init : inits) {
      const Eigen::Matrix4d Ti =
          icp(inits.size() > 1 ? src_c : src, inits.size() > 1 ? tgt_c : tgt, init, c1,
              std::max(1, inits.size() > 1 ? p.icp_max_iterations / 4 : p.icp_max_iterations / 2));
      const Fit f = evaluate(*src, Ti, tree, p.inlier_distance_m);
      if (f.better_than(best)) best = f;
    }
    const Eigen::Matrix4d Tr = icp(src, tgt, best.T, c2, p.icp_max_iterations);
    const Fit fin = evaluate(*src, Tr, tree, p.inlier_distance_m);
    if (fin.overlap >= best.overlap - 0.02) best = fin;
    if (poses) {
      // A correction that does not improve the fit measurably is not applied: point-to-point ICP
      // drifts by a centimetre or two along a wide plane where one view sees an edge face the
      // others do not, and a known pose is better than that.
      const Fit as_given = evaluate(*src, Eigen::Matrix4d::Identity(), tree, p.inlier_distance_m);
      if (as_given.overlap >= best.overlap - 0.01 && as_given.rms <= best.rms + 0.001) best = as_given;
    }
    LearnViewReport rep;
    rep.name = views[i].name;
    rep.piece_points = pv[i].points.size();
    rep.components = pv[i].scene.extraction.components.size();
    rep.registered = true;
    rep.yaw_deg = std::atan2(best.T(1, 0), best.T(0, 0)) * 180 / kPi;
    rep.rms_m = best.rms;
    rep.overlap = best.overlap;
    say("view " + std::to_string(i + 1) + "/" + std::to_string(views.size()) + " registered: yaw " + f1(rep.yaw_deg) +
        " deg, shift (" + f3(best.T(0, 3)) + ", " + f3(best.T(1, 3)) + ") m, inlier RMS " + f3(best.rms) +
        " m, overlap " + f1(100 * best.overlap) + " %" + (poses ? " (from its pose)" : " (coarse yaw search)"));
    if (!(best.overlap >= p.min_overlap) || !(best.rms <= p.max_rms_m))
      throw Error(ErrorKind::domain,
                  "view " + views[i].name + " does not register onto the merged cloud (ICP did not converge): " +
                      f1(100 * best.overlap) + " % of its points within " + f3(p.inlier_distance_m) +
                      " m (at least " + f1(100 * p.min_overlap) + " % needed), inlier RMS " + f3(best.rms) +
                      " m (at most " + f3(p.max_rms_m) + " m); are all views of the same piece?",
                  views[i].name);
    T[i] = best.T;
    r.views.push_back(rep);
    const Eigen::Matrix3f R = best.T.topLeftCorner<3, 3>().cast<float>();
    const Eigen::Vector3f t = best.T.block<3, 1>(0, 3).cast<float>();
    for (const auto& q : pv[i].points) merged.push_back(R * q + t);
  }
  for (std::size_t i = 0; i < views.size(); ++i)
    r.views[i].sensor_to_merged = T[i] * pv[i].scene.levelling.sensor_to_base;

  // ---- the merged cloud and its components
  const PC::Ptr down = voxel(to_pcl(merged), p.voxel_m);
  r.merged.xyz = to_points(*down);
  r.merged.width = static_cast<std::uint32_t>(r.merged.xyz.size());
  r.merged.height = 1;
  r.merged.source = name + " (merged)";
  ExtractionParams ep = p.pipeline.extraction;
  ep.adapt_density = false;  // the merged cloud's density is set by the voxel grid
  const double per_m2 = 1.0 / (p.voxel_m * p.voxel_m);  // points per m^2 of surface
  ep.min_horizontal_points = std::max<std::size_t>(30, std::size_t(0.5 * ep.min_horizontal_area_m2 * per_m2));
  ep.min_vertical_points = std::max<std::size_t>(30, std::size_t(0.5 * ep.min_vertical_area_m2 * per_m2));
  ep.min_leg_points = std::max<std::size_t>(10, std::size_t(0.003 * per_m2));
  ep.keep_indices = true;  // for pictures of the learned components
  r.extraction = extract(r.merged, ep);
  const auto& cs = r.extraction.components;
  const int main = largest_horizontal(cs);
  if (main < 0) throw Error(ErrorKind::domain, "no horizontal plane found in the merged views", name);
  const Component& h = cs[static_cast<std::size_t>(main)];
  const std::vector<int> adj = adjacent_components(cs, main, p.adjacency);
  say("merged cloud: " + std::to_string(r.merged.size()) + " points (voxel " + f3(p.voxel_m) + " m), " +
      std::to_string(cs.size()) + " components; main plane " + h.id + " at " + f3(h.height) + " m, " + f3(h.area) +
      " m2, " + std::to_string(adj.size()) + " adjacent components");

  // ---- the piece's frame: x out of its front, y to its left
  const RecognitionParams& ap = p.adjacency;
  int backrest = -1;
  int biggest_vertical = -1;
  for (int a : adj) {
    const Component& c = cs[static_cast<std::size_t>(a)];
    if (c.type != ComponentType::vertical) continue;
    if (biggest_vertical < 0 || c.area > cs[static_cast<std::size_t>(biggest_vertical)].area) biggest_vertical = a;
    if (relation_of(c, h.height, ap) == "above" && c.z_max > h.height + ap.reach_m &&
        (backrest < 0 || c.area > cs[static_cast<std::size_t>(backrest)].area))
      backrest = a;
  }
  Vec2 axis(h.pca_vectors(0, 0), h.pca_vectors(0, 1));
  if (biggest_vertical >= 0 && cs[static_cast<std::size_t>(biggest_vertical)].normal_xy.norm() > 0.5)
    axis = cs[static_cast<std::size_t>(biggest_vertical)].normal_xy;
  if (axis.norm() < 1e-9) axis = Vec2(1, 0);
  axis.normalize();
  const std::vector<Vec2> cand = {axis, -axis, Vec2(-axis.y(), axis.x()), Vec2(axis.y(), -axis.x())};
  const Vec2 c0 = h.center.head<2>();
  Vec2 front;
  if (backrest >= 0) {  // the front is away from the backrest
    const Vec2 o = cs[static_cast<std::size_t>(backrest)].center.head<2>() - c0;
    front = *std::min_element(cand.begin(), cand.end(), [&](const Vec2& a, const Vec2& b) { return a.dot(o) < b.dot(o); });
  } else {  // the front faces the first view's camera
    const Vec2 o = r.views[0].sensor_to_merged.block<2, 1>(0, 3) - c0;
    front = *std::max_element(cand.begin(), cand.end(), [&](const Vec2& a, const Vec2& b) { return a.dot(o) < b.dot(o); });
  }
  r.front = front;
  const Vec2 left(-front.y(), front.x());
  auto local = [&](const Vec2& d) { return Vec2(d.dot(front), d.dot(left)); };

  // ---- correspondences with the components of each view (in the merged frame)
  std::vector<int> members = {main};
  members.insert(members.end(), adj.begin(), adj.end());
  const std::size_t nm = members.size();
  std::vector<std::vector<const Component*>> seen(nm, std::vector<const Component*>(views.size(), nullptr));
  std::vector<std::vector<Component>> moved_views(views.size());
  const double cos_max = std::cos(p.match_normal_deg * kPi / 180);
  std::vector<std::size_t> order(nm);
  for (std::size_t k = 0; k < nm; ++k) order[k] = k;
  std::stable_sort(order.begin() + 1, order.end(), [&](std::size_t a, std::size_t b) {
    return cs[static_cast<std::size_t>(members[a])].area > cs[static_cast<std::size_t>(members[b])].area;
  });
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& vc = pv[i].scene.extraction.components;
    for (int k : pv[i].piece) moved_views[i].push_back(moved(vc[static_cast<std::size_t>(k)], T[i]));
    std::vector<char> used(moved_views[i].size(), 0);
    seen[0][i] = &moved_views[i][0];  // the view's main plane
    used[0] = 1;
    for (std::size_t oi = 1; oi < nm; ++oi) {
      const std::size_t k = order[oi];
      const Component& mc = cs[static_cast<std::size_t>(members[k])];
      double best = std::numeric_limits<double>::infinity();
      int bj = -1;
      for (std::size_t j = 1; j < moved_views[i].size(); ++j) {
        const Component& c = moved_views[i][j];
        if (used[j] || c.type != mc.type) continue;
        if (c.type == ComponentType::vertical && std::abs(c.normal_xy.dot(mc.normal_xy)) < cos_max) continue;
        const double d = distance_to(c.center.head<2>(), mc);
        if (d <= p.match_distance_m && d < best) {
          best = d;
          bj = static_cast<int>(j);
        }
      }
      if (bj >= 0) {
        used[static_cast<std::size_t>(bj)] = 1;
        seen[k][i] = &moved_views[i][static_cast<std::size_t>(bj)];
      }
    }
  }

  // ---- the vertices
  std::map<std::string, int> used_names;
  auto unique_name = [&](const std::string& base) {
    const int n = ++used_names[base];
    return n == 1 ? base : base + "_" + std::to_string(n);
  };
  int legs = 0;
  for (std::size_t k = 0; k < nm; ++k) {
    const Component& c = cs[static_cast<std::size_t>(members[k])];
    if (k > 0 && std::none_of(seen[k].begin(), seen[k].end(), [](const Component* s) { return s != nullptr; })) {
      // no single view shows it: an artefact of the merge (a doubled edge, a registration
      // residue), not a part of the piece
      say("merged component " + c.id + " (" + to_string(c.type) + ") is in no single view: left out");
      continue;
    }
    LearnedVertex v;
    v.component = members[k];
    v.type = c.type;
    v.height = c.height;
    v.height_dev = c.height_dev;
    v.area = c.area;
    double dh = 0, ds = 0, da = 0, dc = 0;
    const Vec2 off = c.center.head<2>() - c0;
    const double dz = c.center.z() - h.center.z();
    std::set<std::string> sides;
    bool relation_agrees = true;
    bool always_rises = true;  // above or across in every view: its top is always seen above the plane
    const std::string rel = k == 0 ? "" : relation_of(c, h.height, ap);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Component* s = seen[k][i];
      if (!s) continue;
      ++v.views_seen;
      dh = std::max(dh, std::abs(s->height - c.height));
      ds = std::max(ds, std::abs(s->height_dev - c.height_dev));
      da = std::max(da, std::abs(s->area - c.area));
      if (k == 0) continue;
      const Component& vm = *seen[0][i];
      const Vec2 so = s->center.head<2>() - vm.center.head<2>();
      dc = std::max({dc, std::abs(so.norm() - off.norm()), std::abs((s->center.z() - vm.center.z()) - dz)});
      const std::string rel_i = relation_of(*s, vm.height, ap);
      if (rel_i != rel) relation_agrees = false;
      if (rel_i != "above" && rel_i != "across") always_rises = false;
      if (c.type == ComponentType::vertical && c.normal_xy.norm() > 0.5) {
        const Vec2 cam = r.views[i].sensor_to_merged.block<2, 1>(0, 3);
        const Vec2 n = c.normal_xy.normalized();
        const Vec2 seen_dir = n.dot(cam - c.center.head<2>()) >= 0 ? n : Vec2(-n);
        sides.insert(side_of(local(seen_dir)));
      }
    }
    v.height_eps = std::max(p.min_height_eps_m, dh);
    v.height_dev_eps = std::max(p.min_height_dev_eps_m, ds);
    v.area_eps = std::max({p.min_area_eps_m2, p.min_area_eps_frac * c.area, da});
    if (k == 0) {
      v.role = backrest >= 0 ? "seat" : "top";
      v.name = unique_name(v.role);
      v.faces = "up";
    } else {
      const Vec2 lo = local(off);
      v.center = Eigen::Vector3d(lo.x(), lo.y(), dz);
      v.center_eps = std::max(p.min_center_eps_m, dc);
      v.relation = relation_agrees ? rel : always_rises && c.type == ComponentType::vertical ? "rising" : "touching";
      if (c.type == ComponentType::leg) {
        v.role = "leg";
        v.name = "leg" + std::to_string(++legs);
      } else {
        // at(Side) only when the centre lies on that side's axis (within 30 deg): the
        // recognition takes the piece's yaw from the direction of an at(Side) vertex
        const double ang = std::atan2(std::abs(lo.y()), std::abs(lo.x())) * 180 / kPi;  // 0 = on x
        const bool on_axis = ang <= 30 || ang >= 60;
        v.at = lo.norm() < p.centre_radius_m || !on_axis ? "centre" : side_of(lo);
        v.faces = sides.size() == 1 ? *sides.begin() : "any";
        const std::string& where = is_side(v.faces) ? v.faces : v.at;
        if (members[k] == backrest) v.role = "backrest";
        else if (where == "front") v.role = "front";
        else if (where == "back") v.role = "back";
        else if (where == "centre") v.role = "panel";
        else v.role = "side";
        v.name = unique_name(v.role == "side" ? where + "_side" : v.role);
      }
    }
    r.vertices.push_back(v);
    if (k > 0) r.edges.emplace_back(0, static_cast<int>(r.vertices.size() - 1));
  }
  for (std::size_t a = 1; a < r.vertices.size(); ++a)
    for (std::size_t b = 1; b < r.vertices.size(); ++b)
      if (a != b && is_side(r.vertices[a].faces) && r.vertices[b].faces == opposite_side(r.vertices[a].faces))
        r.vertices[a].opposites.push_back(r.vertices[b].name);
  for (const LearnedVertex& v : r.vertices) {
    std::string line = "vertex " + v.name + " (" + to_string(v.type) + "): height " + f3(v.height) + " +- " +
                       f3(v.height_eps) + " m, dev " + f3(v.height_dev) + " +- " + f3(v.height_dev_eps) + " m, area " +
                       f3(v.area) + " +- " + f3(v.area_eps) + " m2, seen in " + std::to_string(v.views_seen) + "/" +
                       std::to_string(views.size()) + " views";
    if (v.type == ComponentType::vertical) line += ", at " + v.at + ", faces " + v.faces + ", " + v.relation;
    say(line);
  }
  return r;
}

std::string model_file_text(const LearnResult& r, const std::string& category, const std::vector<std::string>& sources) {
  if (!valid_model_name(r.name)) throw Error(ErrorKind::domain, "bad model name '" + r.name + "'", r.name);
  if (!category.empty() && !valid_model_name(category))
    throw Error(ErrorKind::domain,
                "bad category name '" + category + "': lower-case letters, digits and _, starting with a letter",
                category);
  if (r.vertices.empty()) throw Error(ErrorKind::internal, "learned model without vertices", r.name);
  std::ostringstream os;
  const std::string& n = r.name;
  os << "% Model " << n << ": an instance model of one particular piece"
     << (category.empty() ? "" : ", of category " + category) << ", learned by `domus learn` (docs/learning.md)\n"
     << "% from " << sources.size() << " view" << (sources.size() == 1 ? "" : "s") << ":\n";
  for (const auto& s : sources) os << "%   " << comment_safe(s) << "\n";
  os << "%\n% Values: the components of the registered, merged and downsampled views; epsilon: the largest\n"
     << "% deviation of the same component measured in the single views (core paper §5.2), at least the\n"
     << "% floors of docs/learning.md. Units: metres, square metres; centre relative to the main node's\n"
     << "% centre in the piece's frame (x towards its front, y to its left).\n\n";
  std::ostringstream desc;
  desc << "learned from " << sources.size() << " view" << (sources.size() == 1 ? "" : "s") << " by domus learn";
  os << "model(" << n << ", [kind(instance), ";
  if (!category.empty()) os << "category(" << category << "), ";
  os << "description(" << prolog_string(desc.str()) << "), learned_views(" << sources.size() << ")]).\n";
  os << "main(" << n << ", " << r.vertices[0].name << ").\n\n";
  for (const LearnedVertex& v : r.vertices) {
    os << "vertex(" << n << ", " << v.name << ", " << to_string(v.type) << ", " << v.role << ", [height("
       << number(v.height) << ", " << number(v.height_eps) << "), height_dev(" << number(v.height_dev) << ", "
       << number(v.height_dev_eps) << "), area(" << number(v.area) << ", " << number(v.area_eps) << ")";
    if (&v != &r.vertices[0])
      os << ", center(" << number(v.center.x()) << ", " << number(v.center.y()) << ", " << number(v.center.z())
         << ", " << number(v.center_eps) << ")";
    os << "], [";
    std::vector<std::string> pl;
    if (&v == &r.vertices[0]) {
      pl.push_back("faces(up)");
    } else if (v.type == ComponentType::vertical) {
      pl.push_back("at(" + v.at + ")");
      pl.push_back("faces(" + v.faces + ")");
      pl.push_back("relation(" + v.relation + ")");
      if (!v.opposites.empty()) {
        std::string o = "opposites([";
        for (std::size_t i = 0; i < v.opposites.size(); ++i) o += (i ? ", " : "") + v.opposites[i];
        pl.push_back(o + "])");
      }
    } else {
      pl.push_back("relation(" + v.relation + ")");
    }
    for (std::size_t i = 0; i < pl.size(); ++i) os << (i ? ", " : "") << pl[i];
    os << "]).\n";
  }
  os << "\n";
  for (const auto& e : r.edges)
    os << "edge(" << n << ", " << r.vertices[static_cast<std::size_t>(e.first)].name << ", "
       << r.vertices[static_cast<std::size_t>(e.second)].name << ").\n";
  return os.str();
}

std::vector<LearnView> simulate_mesh_views(const MeshViewParams& mp, const LearnProgress& progress) {
  if (mp.count < 1 || mp.count > 36) throw Error(ErrorKind::domain, "mesh views: count must be 1..36", "count");
  if (!(mp.scale > 0) || !std::isfinite(mp.scale)) throw Error(ErrorKind::domain, "mesh scale must be > 0", "scale");
  if (!(mp.camera_height_m > 0.2 && mp.camera_height_m < 3.0))
    throw Error(ErrorKind::domain, "mesh views: camera height must be within 0.2-3.0 m", "camera_height_m");
  if (!(mp.distance_m >= 0) || !std::isfinite(mp.distance_m))
    throw Error(ErrorKind::domain, "mesh views: distance must be >= 0", "distance_m");
  if (!std::filesystem::exists(mp.mesh_path))
    throw Error(ErrorKind::existence, "mesh file '" + mp.mesh_path + "' does not exist", mp.mesh_path);
  input_detail::check_mesh_file(mp.mesh_path);  // assimp takes a truncated file without a word
  // the mesh's extent, as the simulator will place it (scaled, z up)
  // Only the vertices are read here. ValidateDataStructure runs first: it rejects out-of-range
  // face indices, which the other steps would read past the vertex array with; no
  // aiProcess_Triangulate, whose assertion aborts on a truncated file's faces
  const aiScene* sc = aiImportFile(mp.mesh_path.c_str(), aiProcess_ValidateDataStructure | aiProcess_PreTransformVertices);
  if (!sc || !sc->mNumMeshes) {
    if (sc) aiReleaseImport(sc);
    const std::string why = aiGetErrorString();  // assimp gives none for a file it has no importer for
    throw Error(ErrorKind::format,
                "cannot read mesh '" + mp.mesh_path + "': " + (why.empty() ? "not a mesh format assimp reads (PLY, OBJ, STL, DAE, ...)" : why),
                mp.mesh_path);
  }
  Eigen::AlignedBox3d bb;
  for (unsigned mi = 0; mi < sc->mNumMeshes; ++mi)
    for (unsigned i = 0; i < sc->mMeshes[mi]->mNumVertices; ++i) {
      const aiVector3D& q = sc->mMeshes[mi]->mVertices[i];
      Eigen::Vector3d v(q.x, q.y, q.z);
      if (!mp.z_up) v = Eigen::Vector3d(v.x(), -v.z(), v.y());
      if (!(v * mp.scale).allFinite()) {
        aiReleaseImport(sc);
        throw Error(ErrorKind::format, "mesh '" + mp.mesh_path + "' has a vertex that is not a finite point", mp.mesh_path);
      }
      bb.extend(v * mp.scale);
    }
  aiReleaseImport(sc);
  if (bb.isEmpty()) throw Error(ErrorKind::format, "mesh '" + mp.mesh_path + "' has no vertex", mp.mesh_path);
  const Eigen::Vector3d size = bb.sizes();
  const std::string dims = f3(size.x()) + " x " + f3(size.y()) + " x " + f3(size.z()) + " m after scaling";
  if (size.maxCoeff() > 5.0 || size.z() < 0.1)
    throw Error(ErrorKind::domain,
                "mesh '" + mp.mesh_path + "' is " + dims + ": not a piece of furniture (check --scale and --y-up)",
                mp.mesh_path);
  if (size.z() < mp.floor_cut_m + kMeshTopAboveCutM)
    throw Error(ErrorKind::domain,
                "mesh '" + mp.mesh_path + "' is " + dims + ": its top is not " + f3(kMeshTopAboveCutM) +
                    " m above the extraction's floor cut (floor_cut_m " + f3(mp.floor_cut_m) +
                    " m), below which every point is floor, so no plane of it can be found (check --scale)",
                mp.mesh_path);
  const double radius = 0.5 * std::hypot(size.x(), size.y());
  // fit the piece within about 28 deg of the image centre (the Kinect's half FOV is 31 x 24.5 deg)
  const double dist = mp.distance_m > 0 ? mp.distance_m : std::max(1.2, 1.1 * radius / std::tan(28 * kPi / 180) + 0.3);
  const double cam_h = std::max(mp.camera_height_m, size.z() + 0.3);
  std::vector<LearnView> out;
  for (int k = 0; k < mp.count; ++k) {
    const double az = kPi + 2 * kPi * k / mp.count;  // first camera at -x, the piece's front
    sim::SceneDescription s;
    s.name = "mesh_view_" + std::to_string(k + 1);
    sim::FurnitureSpec f;
    f.cls = sim::FurnitureClass::mesh;
    f.mesh_path = mp.mesh_path;
    f.mesh_scale = mp.scale;
    f.mesh_z_up = mp.z_up;
    s.furniture.push_back(f);
    s.camera.position_m = Vec2(dist * std::cos(az), dist * std::sin(az));
    s.camera.yaw_deg = (az + kPi) * 180 / kPi;
    s.camera.height_m = cam_h;
    s.camera.pitch_deg = std::atan2(cam_h - 0.5 * size.z(), dist) * 180 / kPi;
    s.seed = mp.seed + std::uint64_t(k);
    const sim::SimResult res = sim::simulate(s);
    LearnView v;
    v.name = mp.mesh_path + " view " + std::to_string(k + 1) + "/" + std::to_string(mp.count) + " (azimuth " +
             f1(std::fmod(az * 180 / kPi, 360.0)) + " deg)";
    v.cloud = res.cloud;
    v.cloud.label.clear();
    v.cloud.source = v.name;
    v.pose = res.sensor_to_base;
    if (progress)
      progress("simulated " + v.name + ": camera " + f3(dist) + " m away, " + f3(cam_h) + " m high, pitch " +
               f1(s.camera.pitch_deg) + " deg, " + std::to_string(v.cloud.count_valid()) + " points");
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace domus
