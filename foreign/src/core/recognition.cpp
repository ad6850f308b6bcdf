// Recognition (core paper §6), see domus/recognition.hpp and docs/recognition.md.
#include "domus/recognition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "domus/error.hpp"
#include "polygon2d.hpp"

namespace domus {
namespace {

constexpr double kPi = 3.14159265358979323846;

using detail::Poly;
using detail::Vec2;
using detail::extent_along;
using detail::Interval;

using detail::inside_polygon;
using detail::point_polygon_distance;
using detail::point_segment_distance;
using detail::polygon_distance;

// A component's floor projection (the footprint, or its centre when it has none).
Poly footprint_of(const Component& c) {
  if (!c.footprint.empty()) return c.footprint;
  return {c.center.head<2>()};
}

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

bool is_side(Placement p) { return p != Placement::centre; }
bool is_side(Facing f) { return f != Facing::any && f != Facing::up; }

Vec2 direction(Placement p) {
  switch (p) {
    case Placement::front: return {1, 0};
    case Placement::back: return {-1, 0};
    case Placement::left: return {0, 1};
    case Placement::right: return {0, -1};
    case Placement::centre: break;
  }
  return {0, 0};
}
Vec2 direction(Facing f) {
  switch (f) {
    case Facing::front: return {1, 0};
    case Facing::back: return {-1, 0};
    case Facing::left: return {0, 1};
    case Facing::right: return {0, -1};
    default: break;
  }
  return {0, 0};
}
Vec2 rotate(const Vec2& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// How an adjacent component relates to the main plane of height H.
struct Relations {
  bool leg_under = false, above = false, below = false, across = false, vertical = false;
  bool rises = false;    // its top is more than level_tolerance_m above the plane
  bool upright = false;  // across, touching the plane's edge, rising at most upright_max_rise_m
};

// The top of points spread evenly in z with this mean and deviation [m]: from a to b, the mean
// is (a + b) / 2 and the deviation (b - a) / sqrt(12), so b = mean + sqrt(3) * deviation.
double even_top(double mean, double dev) { return mean + std::sqrt(3.0) * dev; }

// The lowest and the highest top a plane with vertex v's features can have [m]: even_top of its
// mean and deviation, both at their smallest (value - epsilon) or largest (rules 10, 35, 43).
struct TopRange {
  double min, max;
};
TopRange top_range(const ModelVertex& v) {
  return {even_top(v.height.value - v.height.eps, std::max(0.0, v.height_dev.value - v.height_dev.eps)),
          even_top(v.height.value + v.height.eps, v.height_dev.value + v.height_dev.eps)};
}

// Whether a vertex of relation r reaches above the main plane: a part rising from it (an arm),
// standing above it (a backrest) or across its level (a couch's rear).
bool rises_above_main(Relation r) { return r == Relation::rising || r == Relation::above || r == Relation::across; }

// Whether no vertex of the model rises above its main plane: a box, such as a chest of
// drawers (rule 22, unseen_face_min_angle_deg).
bool is_box(const Model& model) {
  for (const ModelVertex& v : model.vertices)
    if (rises_above_main(v.relation)) return false;
  return true;
}

Relations relations_of(const Component& c, double H, const RecognitionParams& p) {
  Relations r;
  r.rises = c.z_max > H + p.level_tolerance_m;
  if (c.type == ComponentType::leg) {
    r.leg_under = c.z_max <= H + p.level_tolerance_m;
    // a thin board seen edge-on (a backrest from the side) is a narrow piece: a leg rising
    // above the plane from its level
    r.above = c.z_max > H + p.level_tolerance_m && c.z_min >= H - p.reach_m;
  } else if (c.type == ComponentType::vertical) {
    r.vertical = true;
    // the top of its bulk (bulk_top, even_top); a few points higher up (a bed's side joined to
    // its headboard's post at the corner) do not lift it
    const double top = p.bulk_top ? std::min(c.z_max, even_top(c.height, c.height_dev)) : c.z_max;
    r.rises = top > H + p.level_tolerance_m;
    r.above = top > H + p.level_tolerance_m && c.z_min >= H - p.reach_m;
    r.below = top <= H + p.level_tolerance_m;
    r.across = c.z_min < H - p.level_tolerance_m && top > H + p.level_tolerance_m;
  }
  return r;
}

bool relation_ok(Relation want, const Relations& r, ComponentType type) {
  switch (want) {
    case Relation::under: return type == ComponentType::leg && r.leg_under;
    case Relation::above: return r.above || r.upright;
    case Relation::below: return r.below;
    case Relation::across: return r.across;
    case Relation::rising: return r.vertical && r.rises;
    case Relation::touching: return type == ComponentType::leg ? r.leg_under : r.vertical;
    case Relation::main: return false;
  }
  return false;
}

// May scene component `c` (with relations r) be model vertex v? Same type and relation, or a
// board seen edge-on: a leg rising above the plane for a vertical vertex that rises above it
// (relation above), or that reaches above it from wherever it starts (relation rising).
bool may_be(const ModelVertex& v, const Component& c, const Relations& r) {
  if (v.type == c.type) return relation_ok(v.relation, r, c.type);
  if (v.type != ComponentType::vertical || c.type != ComponentType::leg) return false;
  if (v.relation == Relation::above) return r.above || r.upright;
  return v.relation == Relation::rising && r.rises;
}

bool same_vertex_kind(const ModelVertex& a, const ModelVertex& b) {
  return a.type == b.type && a.role == b.role && a.faces == b.faces && a.at == b.at &&
         a.relation == b.relation && a.height.value == b.height.value && a.height.eps == b.height.eps &&
         a.height_dev.value == b.height_dev.value && a.height_dev.eps == b.height_dev.eps &&
         a.area.value == b.area.value && a.area.eps == b.area.eps && a.has_center == b.has_center &&
         (!a.has_center || (a.center == b.center && a.center_eps == b.center_eps));
}

struct Search {
  const std::vector<Component>& comps;
  const Component& main;
  const std::vector<int>& adjacent;
  const Model& model;
  const ModelView& view;
  const RecognitionParams& p;
  Vec2 robot;                          // robot direction from the main centre (base frame)
  std::vector<int> order;              // positions in the view of the non-main vertices
  std::vector<std::vector<double>> sim;// [order index][adjacent index], < 0 = not allowed
  std::vector<std::vector<double>> yaw_of;  // implied yaw, NaN when none
  std::vector<int> twin;               // order index of the previous identical vertex, -1
  std::vector<double> rest;            // sum of the weights from order index k on
  std::vector<int> assign, best_assign;
  double best = -1;
  double main_term = 0;
  bool best_yaw_known = false;
  double best_yaw = 0;
  Vec2 long_axis = Vec2::Zero();  // the main plane's long side, when its front side is checked
  int front_rejections = 0;       // assignments dropped by the front-side check only
  double unseen_cos = -2;         // cos(unseen_face_min_angle_deg); -2 = off
  double bound_scale = 1;         // 1 / (1 - the weight of the view's vertices that may be unseen)
  double best_unseen = 0;         // the weight left out of the best assignment's view

  // A vertex that may leave the view when the robot sees its face edge-on: a panel below the
  // main plane facing a side (a chest's side, front or back)
  static bool unseen_vertex(const ModelVertex& v) { return is_side(v.faces) && v.relation == Relation::below; }
  // Whether the vertex at order index k is such a panel, seen edge-on at yaw (the rule on, the
  // robot not at the main plane's centre)
  bool unseen_at(std::size_t k, double yaw) const {
    const double rn = robot.norm();
    if (unseen_cos <= -2 || rn <= 0) return false;
    const ModelVertex& v = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(order[k])])];
    return unseen_vertex(v) && std::abs(rotate(direction(v.faces), yaw).dot(robot / rn)) <= unseen_cos;
  }

  void run(std::size_t k, double score, bool yaw_known, double yaw, std::vector<char>& used) {
    if ((main_term + score + rest[k]) * bound_scale <= best + 1e-12) return;
    if (k == order.size()) {
      leaf(score, yaw_known, yaw);
      return;
    }
    const int vi = view.vertices[static_cast<std::size_t>(order[k])];
    const double w = view.weights[static_cast<std::size_t>(order[k])];
    const int tw = twin[k];
    for (std::size_t a = 0; a < adjacent.size(); ++a) {
      const double s = sim[k][a];
      if (s < 0 || used[a]) continue;
      if (tw >= 0 && (assign[static_cast<std::size_t>(tw)] < 0 ||
                      assign[static_cast<std::size_t>(tw)] >= static_cast<int>(a)))
        continue;  // identical vertices take components in increasing order (no permutations)
      bool yk = yaw_known;
      double y = yaw;
      const double implied = yaw_of[k][a];
      if (!std::isnan(implied)) {
        if (yk) {
          if (std::abs(wrap(implied - yaw)) > p.yaw_tolerance_deg * kPi / 180) continue;
        } else {
          yk = true;
          y = implied;
        }
      }
      (void)vi;
      used[a] = 1;
      assign[k] = static_cast<int>(a);
      run(k + 1, score + w * s, yk, y, used);
      used[a] = 0;
      assign[k] = -1;
    }
    assign[k] = -1;
    run(k + 1, score, yaw_known, yaw, used);
  }

  void leaf(double score, bool yaw_known, double yaw) {
    const double rn = robot.norm();
    if (yaw_known && rn > 0) {
      // every matched vertex that faces a side must face the robot
      for (std::size_t k = 0; k < order.size(); ++k) {
        if (assign[k] < 0) continue;
        const ModelVertex& v = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(order[k])])];
        if (is_side(v.faces) && rotate(direction(v.faces), yaw).dot(robot) <= 0) return;
      }
      // the front on the main plane's long side (a couch) or short side (a bed's foot end):
      // the front direction across the long side, or along it, within 45 degrees
      if (long_axis.norm() > 0.5) {
        const double c = std::abs(std::cos(yaw) * long_axis.x() + std::sin(yaw) * long_axis.y());
        const bool across = c <= std::sqrt(0.5);
        if ((model.main_vertex().front == FrontSide::long_side) != across) {
          ++front_rejections;
          return;
        }
      }
    }
    if (!yaw_known) yaw = pca_yaw();
    if (view.name != "full" && rn > 0) {
      const Vec2 r = rotate(robot, -yaw);
      const double sl = p.view_slack_m;
      const std::string& n = view.name;
      if (n.rfind("front", 0) == 0 && r.x() < -sl) return;
      if (n.rfind("back", 0) == 0 && r.x() > sl) return;
      if (n.find("left") != std::string::npos && r.y() < -sl) return;
      if (n.find("right") != std::string::npos && r.y() > sl) return;
    }
    // A box's panels below its main plane that the robot sees edge-on (their normal more than
    // unseen_face_min_angle_deg from the direction to it, either way, at this yaw) cannot be
    // seen from where it stands: left unmatched, they leave the view and the others' weights
    // are scaled up. Panels turned away from the robot still count (the full view keeps its
    // back, so a quadrant view that leaves it out wins).
    double unseen = 0;
    if (yaw_known)
      for (std::size_t k = 0; k < order.size(); ++k)
        if (assign[k] < 0 && unseen_at(k, yaw)) unseen += view.weights[static_cast<std::size_t>(order[k])];
    const double total = (main_term + score) / std::max(1e-9, 1 - unseen);
    if (total <= best + 1e-12) return;
    best = total;
    best_unseen = unseen;
    best_assign = assign;
    best_yaw_known = yaw_known;
    best_yaw = yaw;
  }

  // The main plane's short axis, turned towards the robot (its front faces the robot).
  double pca_yaw() const {
    Vec2 f(main.pca_vectors(1, 0), main.pca_vectors(1, 1));
    if (f.norm() < 1e-9) f = Vec2(1, 0);
    if (f.dot(robot) < 0) f = -f;
    return std::atan2(f.y(), f.x());
  }
};

// Whether component `c` stands at the edge of horizontal plane `h`: its centre outside h's
// footprint or within touch_distance_m / 3 of its border.
bool at_edge(const Component& c, const Component& h, const RecognitionParams& p) {
  const Poly mf = footprint_of(h);
  const Vec2 q = c.center.head<2>();
  if (mf.size() < 3 || !inside_polygon(q, mf)) return true;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mf.size(); ++i) d = std::min(d, point_segment_distance(q, mf[i], mf[(i + 1) % mf.size()]));
  return d <= p.touch_distance_m / 3;
}

// Whether leg `c` lies on one of the adjacent vertical planes (within touch_distance_m / 3 of
// its footprint): a narrow strip of a panel, not a free-standing leg.
bool on_vertical_plane(const std::vector<Component>& comps, const std::vector<int>& adjacent, const Component& c,
                       const RecognitionParams& p) {
  for (int a : adjacent) {
    const Component& v = comps[static_cast<std::size_t>(a)];
    if (v.type != ComponentType::vertical) continue;
    if (point_polygon_distance(c.center.head<2>(), footprint_of(v)) <= p.touch_distance_m / 3) return true;
  }
  return false;
}

// The smallest rectangle around a polygon, its sides along one of the polygon's edges (exact
// for a convex polygon): centre, long-side direction, width (short side) and length.
struct Rect {
  Vec2 centre = Vec2::Zero(), axis = Vec2::Zero();
  double width = 0, length = 0;
};
Rect min_rect(const Poly& pf) {
  Rect r;
  if (pf.size() == 2) {
    const Vec2 e = pf[1] - pf[0];
    r.centre = (pf[0] + pf[1]) / 2;
    if (e.norm() > 1e-9) r.axis = e.normalized();
    r.length = e.norm();
    return r;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pf.size(); ++i) {
    const Vec2 e = pf[(i + 1) % pf.size()] - pf[i];
    if (e.norm() < 1e-9) continue;
    const Vec2 u = e.normalized(), v(-u.y(), u.x());
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const Vec2& q : pf) {
      a0 = std::min(a0, q.dot(u)), a1 = std::max(a1, q.dot(u));
      b0 = std::min(b0, q.dot(v)), b1 = std::max(b1, q.dot(v));
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best) {
      best = area;
      r.centre = (a0 + a1) / 2 * u + (b0 + b1) / 2 * v;
      r.axis = a1 - a0 >= b1 - b0 ? u : v;
      r.width = std::min(a1 - a0, b1 - b0);
      r.length = std::max(a1 - a0, b1 - b0);
    }
  }
  return r;
}

// Whether horizontal component `main` has its centre (the middle of the smallest rectangle
// around its footprint) on a vertical plane (within touch_distance_m / 3 of its footprint) that
// runs from at least level_tolerance_m below the plane's height up to within level_tolerance_m
// of it: no surface to sit on or put things on has, but the depth steps of a far wall do, and
// the band of a wall cut by the image's top (rule 27: that band takes the wall's top rows, so
// the wall's plane ends just below it). A plane standing on the surface from its level up (a
// book, a box's side on a chest's top) does not count.
bool centred_on_vertical_plane(const std::vector<Component>& comps, int main, const RecognitionParams& p) {
  const Component& h = comps[static_cast<std::size_t>(main)];
  // the middle of its footprint, not its points' centroid: a top seen from its front edge
  // has most of its points there, next to the front's plane
  const Vec2 mid = h.footprint.size() >= 3 ? min_rect(h.footprint).centre : Vec2(h.center.head<2>());
  // (rule 32) only a plane that is one: a footprint wider than 2 touch_distance_m across is
  // no straight plane but a hull over stray points (a couch's front with a few points from
  // under its backrest spans the seat), and the seat's middle inside it says nothing
  for (const Component& v : comps)
    if (v.type == ComponentType::vertical && v.z_min <= h.height - p.level_tolerance_m && v.z_max >= h.height - p.level_tolerance_m &&
        point_polygon_distance(mid, footprint_of(v)) <= p.touch_distance_m / 3 &&
        (v.footprint.size() < 3 || min_rect(v.footprint).width <= 2 * p.touch_distance_m))
      return true;
  return false;
}

// How a vertical plane `c` runs along a side of horizontal plane `h`: its extent along its own
// axis (the long axis of the smallest rectangle around its footprint) [m], and that extent as a
// share of h's extent along the same axis. Zero unless c's axis is within 30 degrees of one of
// the axes of h's smallest rectangle: a panel under a side, long or short, of the plane.
struct PanelRun {
  double length_m = 0;
  double cover = 0;
};
PanelRun panel_run(const Component& c, const Component& h) {
  if (c.footprint.size() < 2 || h.footprint.size() < 3) return {};
  const Vec2 u = min_rect(c.footprint).axis, w = min_rect(h.footprint).axis;
  if (u.norm() < 0.5 || w.norm() < 0.5) return {};
  const double along = std::abs(u.dot(w));
  if (along < std::cos(30.0 * kPi / 180.0) && along > std::sin(30.0 * kPi / 180.0)) return {};
  const double eh = extent_along(h.footprint, u).length();
  PanelRun r;
  r.length_m = extent_along(c.footprint, u).length();
  r.cover = eh > 0 ? r.length_m / eh : 0;
  return r;
}

// Whether horizontal component `h` is a narrow strip (narrower than strip_max_width_m and
// longer than strip_min_aspect times its width): the top of a couch's backrest or arm, or a
// depth step of a wall, not a surface to sit on or put things on.
bool narrow_strip(const Component& h, const RecognitionParams& p) {
  if (h.footprint.size() < 3) return false;
  const Rect r = min_rect(h.footprint);
  // (rule 33) however wide, a plane more than band_min_aspect times longer than wide is a band
  // along a wall (a far wall's noisy foot cut by the image's top: 5.6 x 0.47 m), no furniture's
  // top (a 2.4 m couch seat, half hidden, is 5 times longer than deep)
  return (r.width < p.strip_max_width_m && r.length > p.strip_min_aspect * r.width) ||
         r.length > p.band_min_aspect * r.width;
}

// Whether free legs under horizontal plane `main` (legs of its scene graph below its level,
// centre within leg_margin_m of its footprint, on no adjacent vertical plane) stand within
// corner_leg_margin_m of at least three corners of the smallest rectangle around its footprint.
// Legs stand at the corners of a table's top, a chair's seat, a bed's frame: three such
// corners fix the rectangle, so the plane is seen whole, not a visible remnant of a larger top.
bool seen_whole(const std::vector<Component>& comps, const std::vector<int>& adjacent, const Component& h,
                const RecognitionParams& p) {
  if (p.corner_leg_margin_m <= 0 || h.footprint.size() < 3) return false;
  const Rect r = min_rect(h.footprint);
  if (r.axis.norm() < 0.5) return false;
  const Vec2 u = r.axis, v(-u.y(), u.x());
  const Poly mf = footprint_of(h);
  bool corner[4] = {false, false, false, false};
  for (int a : adjacent) {
    const Component& c = comps[static_cast<std::size_t>(a)];
    if (c.type != ComponentType::leg || c.z_max > h.height + p.level_tolerance_m) continue;
    if (point_polygon_distance(c.center.head<2>(), mf) > p.leg_margin_m) continue;
    if (on_vertical_plane(comps, adjacent, c, p)) continue;
    for (int k = 0; k < 4; ++k) {
      const Vec2 q = r.centre + ((k & 1) ? 0.5 : -0.5) * r.length * u + ((k & 2) ? 0.5 : -0.5) * r.width * v;
      if ((c.center.head<2>() - q).norm() <= p.corner_leg_margin_m) corner[k] = true;
    }
  }
  return corner[0] + corner[1] + corner[2] + corner[3] >= 3;
}

// Whether every vertex of footprint a lies within margin [m] of footprint b.
bool footprint_within(const Poly& a, const Poly& b, double margin) {
  return std::all_of(a.begin(), a.end(), [&](const Vec2& q) { return point_polygon_distance(q, b) <= margin; });
}

// Whether horizontal component `h` lies wholly under a higher horizontal plane (more than
// level_tolerance_m above it; every vertex of h's footprint within shelf_margin_m of that
// plane's footprint): a shelf under a table's top or in a cupboard, no surface of a piece of
// its own. A chair pushed under a table leaves its seat's front out from under the top.
bool under_a_plane(const std::vector<Component>& comps, int main, const RecognitionParams& p) {
  const Component& h = comps[static_cast<std::size_t>(main)];
  if (h.footprint.size() < 3) return false;
  for (std::size_t j = 0; j < comps.size(); ++j) {
    const Component& t = comps[j];
    if (static_cast<int>(j) == main || t.type != ComponentType::horizontal || t.footprint.size() < 3 ||
        t.height <= h.height + p.level_tolerance_m)
      continue;
    if (footprint_within(h.footprint, t.footprint, p.shelf_margin_m)) return true;
  }
  return false;
}

// Rule 40: whether horizontal component `main` stands on a larger plane below it: its
// footprint lies (all of it, within shelf_margin_m) over a horizontal plane clutter_min_rise_m to
// clutter_max_rise_m lower and at least clutter_min_area_ratio times larger. A box, a pile of
// books or a cup on a table or a chest has such a top, which looked like a small chest's top with
// the box's face below it as its side; no piece's main plane rests on a larger one that close.
// The mirror of under_a_plane's shelf.
bool on_a_plane(const std::vector<Component>& comps, int main, const RecognitionParams& p) {
  const Component& h = comps[static_cast<std::size_t>(main)];
  if (p.clutter_max_rise_m <= 0 || h.footprint.size() < 3) return false;
  for (std::size_t j = 0; j < comps.size(); ++j) {
    const Component& t = comps[j];
    if (static_cast<int>(j) == main || t.type != ComponentType::horizontal || t.footprint.size() < 3 ||
        t.height > h.height - p.clutter_min_rise_m || t.height < h.height - p.clutter_max_rise_m ||
        t.area < p.clutter_min_area_ratio * h.area)
      continue;
    if (footprint_within(h.footprint, t.footprint, p.shelf_margin_m)) return true;
  }
  return false;
}

// Rule 43: the horizontal planes (indices into comps) that are a raised part's top beside
// `main`: reach_m at most and more than level_tolerance_m above it, no wider than
// strip_max_width_m but at least raised_top_min_width_m wide (smallest rectangle around its
// footprint), its centre outside main's footprint and its footprint within touch_distance_m / 3
// of it, and carried by a vertical plane from lower than reach_m under main up to its level
// (within level_tolerance_m): a part standing on the floor beside the main plane and rising a
// little above it, a couch's arm. A box or a book on a table's edge stands on the table, not on
// the floor; a footboard's top is a board's edge, narrower.
std::vector<int> raised_tops_beside(const std::vector<Component>& comps, int main, const RecognitionParams& p) {
  std::vector<int> tops;
  const Component& h = comps[static_cast<std::size_t>(main)];
  if (p.raised_top_min_width_m <= 0 || h.footprint.size() < 3) return tops;
  const Poly mf = footprint_of(h);
  for (std::size_t j = 0; j < comps.size(); ++j) {
    const Component& t = comps[j];
    if (static_cast<int>(j) == main || t.type != ComponentType::horizontal || t.footprint.size() < 3) continue;
    const double rise = t.height - h.height;
    if (rise <= p.level_tolerance_m || rise > p.reach_m) continue;
    if (inside_polygon(t.center.head<2>(), mf)) continue;
    const Poly tf = footprint_of(t);
    if (polygon_distance(tf, mf) > p.touch_distance_m / 3) continue;
    const Rect r = min_rect(t.footprint);
    if (r.width > p.strip_max_width_m || r.width < p.raised_top_min_width_m) continue;
    const bool carried = std::any_of(comps.begin(), comps.end(), [&](const Component& v) {
      return v.type == ComponentType::vertical && v.z_min < h.height - p.reach_m &&
             std::abs(v.z_max - t.height) <= p.level_tolerance_m && polygon_distance(footprint_of(v), tf) <= p.touch_distance_m / 3;
    });
    if (carried) tops.push_back(static_cast<int>(j));
  }
  return tops;
}

// Whether a vertex of `model` other than its main node, a vertical part above, across or
// rising from the main plane, can have its top at height z [m]: within vertex_top_margin_m of
// the range of even_top over its features (rule 35's bounds). A part `touching` the plane (a
// bed's foot) does not count: raised, it is a board, whose top edge rule 43 does not consider.
bool a_part_tops_at(const Model& model, double z, const RecognitionParams& p) {
  for (std::size_t k = 0; k < model.vertices.size(); ++k) {
    const ModelVertex& v = model.vertices[k];
    if (static_cast<int>(k) == model.main || v.type != ComponentType::vertical || !rises_above_main(v.relation))
      continue;
    const TopRange top = top_range(v);
    if (z >= top.min - p.vertex_top_margin_m && z <= top.max + p.vertex_top_margin_m) return true;
  }
  return false;
}

// An index the caller gives (a main component, a model, a view, an adjacent component) must
// name one: a domus::Error, not std::out_of_range or a read past the end.
void check_index(int i, std::size_t n, const char* what) {
  if (i < 0 || static_cast<std::size_t>(i) >= n)
    throw Error(ErrorKind::domain, std::string("recognition: ") + what + " index " + std::to_string(i) + " is not in [0, " +
                                       std::to_string(n) + ")",
                what);
}

}  // namespace

void validate(const RecognitionParams& p) {
  validate(p.similarity);
  auto check = [](bool ok, const char* name) {
    if (!ok) throw Error(ErrorKind::domain, std::string("recognition parameter ") + name + " out of range", name);
  };
  check(p.candidate_threshold >= 0 && p.candidate_threshold <= 1, "candidate_threshold");
  check(p.min_score >= 0 && p.min_score <= 1, "min_score");
  check(p.max_occlusion >= 0 && p.max_occlusion <= 1, "max_occlusion");
  check(p.touch_distance_m >= 0 && std::isfinite(p.touch_distance_m), "touch_distance_m");
  check(p.leg_margin_m >= 0 && std::isfinite(p.leg_margin_m), "leg_margin_m");
  check(p.level_tolerance_m >= 0 && std::isfinite(p.level_tolerance_m), "level_tolerance_m");
  check(p.reach_m >= 0 && std::isfinite(p.reach_m), "reach_m");
  check(p.yaw_tolerance_deg > 0 && p.yaw_tolerance_deg <= 180, "yaw_tolerance_deg");
  check(p.view_slack_m >= 0 && std::isfinite(p.view_slack_m), "view_slack_m");
  check(p.unseen_face_min_angle_deg >= 0 && p.unseen_face_min_angle_deg <= 90, "unseen_face_min_angle_deg");
  check(p.min_match_similarity >= 0 && p.min_match_similarity <= 1, "min_match_similarity");
  check(p.shelf_margin_m >= 0 && std::isfinite(p.shelf_margin_m), "shelf_margin_m");
  check(p.upright_max_rise_m >= 0 && std::isfinite(p.upright_max_rise_m), "upright_max_rise_m");
  check(p.strip_max_width_m >= 0 && std::isfinite(p.strip_max_width_m), "strip_max_width_m");
  check(p.strip_min_aspect >= 1 && std::isfinite(p.strip_min_aspect), "strip_min_aspect");
  check(p.closed_panel_min_cover >= 0 && std::isfinite(p.closed_panel_min_cover), "closed_panel_min_cover");
  check(p.closed_panel_min_length_m >= 0 && std::isfinite(p.closed_panel_min_length_m), "closed_panel_min_length_m");
  check(p.main_height_margin_m >= 0 && !std::isnan(p.main_height_margin_m), "main_height_margin_m");
  check(p.box_clutter_max_width_m >= 0 && std::isfinite(p.box_clutter_max_width_m), "box_clutter_max_width_m");
  check(p.band_min_aspect >= 1 && !std::isnan(p.band_min_aspect), "band_min_aspect");
  check(p.clutter_min_rise_m >= 0 && std::isfinite(p.clutter_min_rise_m), "clutter_min_rise_m");
  check(p.clutter_max_rise_m >= 0 && std::isfinite(p.clutter_max_rise_m), "clutter_max_rise_m");
  check(p.clutter_min_area_ratio >= 1 && std::isfinite(p.clutter_min_area_ratio), "clutter_min_area_ratio");
  check(p.rising_side_min_length_m >= 0 && std::isfinite(p.rising_side_min_length_m), "rising_side_min_length_m");
  check(p.max_area_excess >= 0 && std::isfinite(p.max_area_excess), "max_area_excess");
  check(p.vertex_top_margin_m >= 0, "vertex_top_margin_m");  // +inf = off
  check(p.front_side_min_aspect >= 0 && std::isfinite(p.front_side_min_aspect), "front_side_min_aspect");
  check(p.front_side_min_fill >= 0 && p.front_side_min_fill <= 1, "front_side_min_fill");
  check(std::isnan(p.sensor_height_m) || std::isfinite(p.sensor_height_m), "sensor_height_m");
  check(p.unseen_top_max_depression_deg >= -90 && p.unseen_top_max_depression_deg <= 90, "unseen_top_max_depression_deg");
  check(p.raised_top_min_width_m >= 0 && std::isfinite(p.raised_top_min_width_m), "raised_top_min_width_m");
  check(p.unseen_top_min_similarity >= 0 && !std::isnan(p.unseen_top_min_similarity), "unseen_top_min_similarity");
  check(p.corner_leg_margin_m >= 0 && std::isfinite(p.corner_leg_margin_m), "corner_leg_margin_m");
}

std::vector<int> adjacent_components(const std::vector<Component>& comps, int main,
                                     const RecognitionParams& p) {
  std::vector<int> out;
  if (main < 0 || main >= static_cast<int>(comps.size())) return out;
  const Component& h = comps[static_cast<std::size_t>(main)];
  const double H = h.height;
  const Poly mf = footprint_of(h);
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (static_cast<int>(i) == main) continue;
    const Component& c = comps[i];
    if (c.type == ComponentType::leg) {
      const bool under = c.z_max <= H + p.level_tolerance_m &&
                         point_polygon_distance(c.center.head<2>(), mf) <= p.leg_margin_m;
      const bool edge_on = c.z_max > H + p.level_tolerance_m && c.z_min >= H - p.reach_m &&
                           c.z_min <= H + p.reach_m && point_polygon_distance(c.center.head<2>(), mf) <= p.touch_distance_m;
      // a board seen edge-on that also reaches below the plane (a chair's rear leg and
      // backrest upright from the side), at the plane's edge, rising no more than a backrest
      const bool upright = c.z_min < H - p.level_tolerance_m && c.z_max > H + p.level_tolerance_m &&
                           c.z_max <= H + p.upright_max_rise_m &&
                           point_polygon_distance(c.center.head<2>(), mf) <= p.touch_distance_m / 3;
      if (under || edge_on || upright) out.push_back(static_cast<int>(i));
    } else if (c.type == ComponentType::vertical) {
      if (c.z_min <= H + p.reach_m && c.z_max >= H - p.reach_m &&
          polygon_distance(footprint_of(c), mf) <= p.touch_distance_m)
        out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

Hypothesis match_view(const std::vector<Component>& comps, int main, const std::vector<int>& adjacent,
                      const std::vector<Model>& models, int model_index, int view_index,
                      const RecognitionParams& p) {
  check_index(main, comps.size(), "main");
  check_index(model_index, models.size(), "model");
  check_index(view_index, models[static_cast<std::size_t>(model_index)].views.size(), "view");
  for (int a : adjacent) check_index(a, comps.size(), "adjacent");
  const Model& model = models[static_cast<std::size_t>(model_index)];
  const ModelView& view = model.views[static_cast<std::size_t>(view_index)];
  const Component& h = comps[static_cast<std::size_t>(main)];
  Hypothesis hyp;
  hyp.model = model_index;
  hyp.view = view_index;
  hyp.main_similarity = component_similarity(model.main_vertex(), h, p.similarity).similarity;

  Search s{comps, h, adjacent, model, view, p, -h.center.head<2>(), {}, {}, {}, {}, {}, {}, {}};
  if (model.main_vertex().front != FrontSide::any && p.front_side_min_aspect > 0 && h.footprint.size() >= 3) {
    const Rect r = min_rect(h.footprint);
    if (r.width > 0 && r.length >= p.front_side_min_aspect * r.width && h.area >= p.front_side_min_fill * r.width * r.length)
      s.long_axis = r.axis;
  }
  std::size_t main_pos = 0;
  for (std::size_t j = 0; j < view.vertices.size(); ++j) {
    if (view.vertices[j] == model.main) {
      main_pos = j;
      s.main_term = view.weights[j] * hyp.main_similarity;
    } else {
      s.order.push_back(static_cast<int>(j));
    }
  }

  // The paper's "No match": a leg under the plane, or a plane rising above it, that no vertex
  // of the view could be.
  std::vector<Relations> rel(adjacent.size());
  // a box of panels (a chest of drawers): clutter on its top may join a panel below (§3.3)
  const bool panels = std::any_of(model.vertices.begin(), model.vertices.end(), [](const ModelVertex& v) {
               return v.type == ComponentType::vertical;
             });
  const bool box = is_box(model);  // no vertex above the main plane (rules 31, 44)
  for (std::size_t a = 0; a < adjacent.size(); ++a) {
    const Component& c = comps[static_cast<std::size_t>(adjacent[a])];
    rel[a] = relations_of(c, h.height, p);
    // A chair's rear legs often continue up into the backrest's uprights: the extraction then
    // gives one vertical plane from near the floor to the backrest's top, across the seat's
    // level. Touching the plane's edge and rising no more than a backrest (a wall or a tall
    // cupboard rises higher) it counts as rising above the plane. A leg must rise more than
    // reach_m to be such a post: one that rises less is more often a cup or a bottle standing
    // on a table's top right over its leg, joined to it by the extraction.
    const bool crosses = c.type == ComponentType::vertical
                             ? rel[a].across
                             : c.type == ComponentType::leg && c.z_min < h.height - p.level_tolerance_m &&
                                   c.z_max > h.height + p.reach_m;
    rel[a].upright = crosses && c.z_max <= h.height + p.upright_max_rise_m &&
                     polygon_distance(footprint_of(c), footprint_of(h)) <= p.touch_distance_m / 3;
    // Only a plane rising clearly above (more than reach_m: a backrest) counts; pillows on a
    // bed or a cushion on a seat rise less. A leg counts when it stands free: a narrow piece
    // on an adjacent vertical plane (a fragment of a couch's front or arm) is no support leg.
    // (A panel under the plane from the floor up does not count: a desk's drawer pedestal is
    // one, and the dining table is the closest model of a desk.)
    const bool free_leg = c.type == ComponentType::leg && rel[a].leg_under && !on_vertical_plane(comps, adjacent, c, p);
    // At the plane's edge (outside it or within touch_distance_m / 3 of its border) a plane
    // or edge-on board counts from level_tolerance_m above: a backrest, partly hidden; what
    // stands inside the plane (clutter) must rise more than reach_m.
    const double margin = at_edge(c, h, p) ? p.level_tolerance_m : p.reach_m;
    // On a box of panels (rule 31), a vertical plane no wider than box_clutter_max_width_m that
    // rises no more than reach_m above the top is clutter standing on the top at its edge (a
    // box, a pile of books), its face joined by the extraction to the panel below: it neither
    // rises above the box nor is an upright. (A chair's backrest or a couch's arm, so narrow
    // when seen edge-on, still counts for the models that have one.) So it is on a table
    // (rule 44: no vertex rises above its top either) when the plane's top edge is free,
    // neither cut by the image nor hidden: a box standing at the far edge of the part of the
    // top that was seen. A plane whose top the view ends may rise any height (a chair's
    // backrest seen up to the image's top behind a seat taken for a centre table's top).
    const bool clutter = box && p.box_clutter_max_width_m > 0 && c.type == ComponentType::vertical &&
                         c.z_max <= h.height + p.reach_m && (panels || (!c.top_cut && !c.top_hidden)) &&
                         c.footprint.size() >= 2 && min_rect(c.footprint).length <= p.box_clutter_max_width_m;
    const bool rising = rel[a].above && c.z_max > h.height + margin && !clutter;
    // A closed panel under the plane: a vertical plane below it, at its edge (outside it or
    // within touch_distance_m / 3 of its border), from its underside down more than reach_m
    // (deeper than a table's apron), along one of its sides, and over at least
    // closed_panel_min_cover of that side's length — a chest's front or back, a couch's front —
    // or at least closed_panel_min_length_m of it — a bed's side or foot, partly hidden. A table
    // on legs has none; a desk's drawer pedestal stands inside its footprint or covers a part of
    // its length, narrower than that.
    bool closed_panel = c.type == ComponentType::vertical && rel[a].below &&
                        c.z_max >= h.height - p.reach_m && c.z_min <= h.height - p.reach_m &&
                        polygon_distance(footprint_of(c), footprint_of(h)) <= p.touch_distance_m / 3;
    if (closed_panel) {
      const PanelRun run = panel_run(c, h);
      closed_panel = at_edge(c, h, p) &&
                     (run.cover >= p.closed_panel_min_cover || run.length_m >= p.closed_panel_min_length_m);
    }
    if (!free_leg && !rising && !(rel[a].upright && !clutter) && !closed_panel) continue;
    // (rule 42) A rising plane with a free top edge (its top neither cut nor hidden, no higher
    // than upright_max_rise_m above the plane: no wall) and at least rising_side_min_length_m
    // long (a strip's normal says little) lies along a long side of the main plane (parallel
    // to its long axis, within 45 degrees) or a short one, when the model's front side makes
    // the long axis known. Only a vertex placed on that kind of side may be it: at the front
    // or the back, the side the main node's front is on; at the left or the right, the other.
    // A couch's backrest along the long side of a seat is no bed's headboard.
    int side_kind = -1;  // -1 unknown, 0 a long side, 1 a short side
    if (p.rising_side_min_length_m > 0 && rising && c.type == ComponentType::vertical && s.long_axis.norm() > 0.5 &&
        c.normal_xy.norm() > 0.5 && !c.top_cut && !c.top_hidden && c.z_max <= h.height + p.upright_max_rise_m &&
        c.footprint.size() >= 2 && min_rect(c.footprint).length >= p.rising_side_min_length_m) {
      const Vec2 n = c.normal_xy.normalized();
      const Vec2 t(-n.y(), n.x());
      side_kind = std::abs(t.dot(s.long_axis)) >= std::sqrt(0.5) ? 0 : 1;
    }
    const int front_kind = model.main_vertex().front == FrontSide::long_side ? 0 : 1;
    bool fits = false;
    for (int pos : s.order) {
      const ModelVertex& v = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(pos)])];
      if (!may_be(v, c, rel[a])) continue;
      if (side_kind >= 0 && is_side(v.at)) {
        const bool fb = v.at == Placement::front || v.at == Placement::back;
        if ((fb ? front_kind : 1 - front_kind) != side_kind) continue;
      }
      fits = true;
    }
    // an upright only rules out a model none of whose vertices it could be: a view leaves out
    // the parts whose faces the robot does not see, yet a board seen from its other side is
    // still the piece's (an edge-on upright may be a post of any vertical vertex: a
    // headboard's, a footboard's)
    if (!free_leg && !rising && !closed_panel)
      for (std::size_t j = 0; j < model.vertices.size(); ++j)
        if (static_cast<int>(j) != model.main &&
            (may_be(model.vertices[j], c, rel[a]) ||
             (c.type == ComponentType::leg && model.vertices[j].type == ComponentType::vertical)))
          fits = true;
    if (!fits) {
      hyp.reason = "component " + c.id +
                   (free_leg ? " (a leg under the plane)" : closed_panel ? " (a closed panel under it)" : " (a plane rising above it)") +
                   " matches no vertex of the view";
      break;
    }
  }
  // (rule 43) A raised part's top beside the main plane (a couch's arm) must be the top of a
  // part of the model: no bed's headboard ends 0.15 m above its mattress. A couch seen from
  // close and high, its backrest above the image, showed only its seat and front, a mattress
  // and a bed's side; its arm tells it apart.
  if (hyp.reason.empty())
    for (int t : raised_tops_beside(comps, main, p))
      if (!a_part_tops_at(model, comps[static_cast<std::size_t>(t)].height, p)) {
        hyp.reason = "component " + comps[static_cast<std::size_t>(t)].id +
                     " (a raised part's top beside it) is the top of no part of the model";
        break;
      }

  const std::size_t n = s.order.size();
  s.sim.assign(n, std::vector<double>(adjacent.size(), -1));
  s.yaw_of.assign(n, std::vector<double>(adjacent.size(), std::numeric_limits<double>::quiet_NaN()));
  s.twin.assign(n, -1);
  s.rest.assign(n + 1, 0);
  s.assign.assign(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const ModelVertex& v = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(s.order[k])])];
    for (std::size_t k2 = k; k2-- > 0;) {
      const ModelVertex& u = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(s.order[k2])])];
      if (same_vertex_kind(u, v)) {
        s.twin[k] = static_cast<int>(k2);
        break;
      }
    }
    const TopRange top = top_range(v);
    for (std::size_t a = 0; a < adjacent.size(); ++a) {
      const Component& c = comps[static_cast<std::size_t>(adjacent[a])];
      if (!may_be(v, c, rel[a])) continue;
      // occlusion may hide a part's top, never raise it: a plane rising higher than a part
      // above or across the main plane (a backrest, a couch's rear: their top is a free edge)
      // allows is not that part (it still counts in the consistency test above). Parts below,
      // touching or rising are left out: a couch's front or a chest's side joins the arms or
      // the top at its upper end, and a couch's arm plane may run on into what stands by it.
      if (v.type == ComponentType::vertical && (v.relation == Relation::above || v.relation == Relation::across) &&
          c.z_max > top.max + p.vertex_top_margin_m)
        continue;
      // (rule 35) A part's top is a free edge that a nearer thing rarely hides (it would have
      // to stand taller), so neither is a plane whose top stays more than vertex_top_margin_m
      // below the lowest top such a part can have (even_top of its mean and deviation at their
      // smallest), unless the image cuts it: a couch's arm, 0.15 m above the seat, is no
      // headboard (0.80 m at least). The price: a headboard whose top something hides is left
      // unmatched.
      if (v.type == ComponentType::vertical && c.type == ComponentType::vertical && !c.top_cut &&
          rises_above_main(v.relation) &&
          c.z_max < top.min - p.vertex_top_margin_m)
        continue;
      const Vec2 d = c.center.head<2>() - h.center.head<2>();
      if (v.has_center) {
        const double dz = c.center.z() - h.center.z();
        if (std::abs(d.norm() - v.center.head<2>().norm()) > v.center_eps ||
            std::abs(dz - v.center.z()) > v.center_eps)
          continue;
      }
      double sc;
      if (c.type == v.type) {
        sc = component_similarity(v, c, p.similarity).similarity;
      } else {  // an edge-on board: its features as a vertical plane's
        Component board = c;
        board.type = v.type;
        sc = component_similarity(v, board, p.similarity).similarity;
      }
      if (sc <= p.min_match_similarity) continue;
      if (is_side(v.at) && v.type == ComponentType::vertical && d.norm() > 0.05) {
        const Vec2 m = direction(v.at);
        double implied = wrap(std::atan2(d.y(), d.x()) - std::atan2(m.y(), m.x()));
        // A plane facing a side tells the yaw by its normal up to a half turn (the face seen
        // may be the other one: an arm's inner face), and so does a panel seen from either
        // side (faces(any): a chair's backrest), whose normal lies along its placement's axis;
        // the half turn that puts its centre on the side of its placement is taken.
        if (p.yaw_from_normal && (is_side(v.faces) || v.faces == Facing::any) && c.type == ComponentType::vertical &&
            c.normal_xy.norm() > 0.5) {
          const Vec2 f = is_side(v.faces) ? direction(v.faces) : direction(v.at);
          double yn = wrap(std::atan2(c.normal_xy.y(), c.normal_xy.x()) - std::atan2(f.y(), f.x()));
          if (rotate(m, yn).dot(d) < 0) yn = wrap(yn + kPi);
          implied = yn;
        }
        s.yaw_of[k][a] = implied;
      }
      s.sim[k][a] = sc;
    }
  }
  for (std::size_t k = n; k-- > 0;)
    s.rest[k] = s.rest[k + 1] + view.weights[static_cast<std::size_t>(s.order[k])];

  // unseen_face_min_angle_deg: only for a box, and only its panels below the main plane that
  // face a side
  if (is_box(model) && p.unseen_face_min_angle_deg < 90) {
    s.unseen_cos = std::cos(p.unseen_face_min_angle_deg * kPi / 180);
    double side = 0;
    for (int pos : s.order) {
      const ModelVertex& v = model.vertices[static_cast<std::size_t>(view.vertices[static_cast<std::size_t>(pos)])];
      if (s.unseen_vertex(v)) side += view.weights[static_cast<std::size_t>(pos)];
    }
    s.bound_scale = 1 / std::max(1e-9, 1 - side);
  }
  std::vector<char> used(adjacent.size(), 0);
  s.run(0, 0.0, false, 0.0, used);

  hyp.matches.resize(view.vertices.size());
  for (std::size_t j = 0; j < view.vertices.size(); ++j) {
    hyp.matches[j].vertex = view.vertices[j];
    hyp.matches[j].weight = view.weights[j];
  }
  hyp.matches[main_pos].component = main;
  hyp.matches[main_pos].similarity = hyp.main_similarity;
  if (s.best < 0) {  // no assignment passes the view checks
    if (hyp.reason.empty())
      hyp.reason = s.front_rejections > 0
                       ? std::string("its front would not be on the main plane's ") +
                             (model.main_vertex().front == FrontSide::long_side ? "long" : "short") +
                             " side, or the robot is not on the side of the view"
                       : "the robot is not on the side of the view";
    hyp.score = s.main_term;
    hyp.consistent = false;
    hyp.yaw = s.pca_yaw();
    return hyp;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const int a = s.best_assign[k];
    if (a < 0) continue;
    VertexMatch& m = hyp.matches[static_cast<std::size_t>(s.order[k])];
    m.component = adjacent[static_cast<std::size_t>(a)];
    m.similarity = s.sim[k][static_cast<std::size_t>(a)];
  }
  if (s.best_unseen > 0) {  // the vertices the robot cannot see leave the view (Search::leaf)
    for (std::size_t k = 0; k < n; ++k)
      if (s.best_assign[k] < 0 && s.unseen_at(k, s.best_yaw)) hyp.matches[static_cast<std::size_t>(s.order[k])].weight = 0;
    for (VertexMatch& m : hyp.matches) m.weight /= std::max(1e-9, 1 - s.best_unseen);
  }
  std::vector<double> w, sims;
  for (const VertexMatch& m : hyp.matches) {
    w.push_back(m.weight);
    sims.push_back(m.similarity);
  }
  hyp.score = graph_similarity(w, sims);
  hyp.consistent = hyp.reason.empty();
  hyp.yaw = wrap(s.best_yaw);
  hyp.yaw_from_vertices = s.best_yaw_known;
  return hyp;
}

Detection recognise_main(const std::vector<Component>& comps, int main, const std::vector<Model>& models,
                         const RecognitionParams& p, bool apply_threshold) {
  check_index(main, comps.size(), "main");
  Detection d;
  d.main_component = main;
  const Component& h = comps[static_cast<std::size_t>(main)];
  // The centre of the smallest rectangle around the main plane's footprint, not the mean of
  // its points (a plane seen at a slant has many more points on its near side: their mean
  // leans towards the robot by 0.3 m on a dining table 3.5 m away) nor the centre of its area
  // (a notch or hole where something nearer hides the plane pulls that away from the hidden
  // part; the main planes of the six are rectangles, and the rectangle spans the visible
  // extent: median error on seed-1 beds 9.5 -> 4 cm).
  d.position = h.center;
  const bool has_rect = h.footprint.size() >= 3;
  const Rect hr = has_rect ? min_rect(h.footprint) : Rect();
  if (has_rect) d.position.head<2>() = hr.centre;
  d.adjacent = adjacent_components(comps, main, p);
  // Legs at three or four corners of the plane show it whole: then it may be no larger piece
  // partly hidden, only the extraction's area error is allowed (a chair's seat on its four
  // legs is no table, however much of a table's top occlusion may hide).
  const bool whole = seen_whole(comps, d.adjacent, h, p);
  const double shown = whole ? 1.0 - p.max_area_excess : 1.0 - p.max_occlusion;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const ModelVertex& mv = models[m].main_vertex();
    const double ms = component_similarity(mv, h, p.similarity).similarity;
    const bool large = h.area >= shown * (mv.area.value - mv.area.eps);
    // occlusion only hides: a main plane larger than the model's largest (value + epsilon) by
    // more than the extraction's area error is not that model (a double bed's mattress is no
    // couch seat)
    const bool too_large = h.area > (1.0 + p.max_area_excess) * (mv.area.value + mv.area.eps);
    // a plane's height does not change with occlusion: one farther from the model's height than
    // its epsilon plus main_height_margin_m is not that model's main plane, however lenient
    // Eq. 8 is (a strip at a wall's foot, 0.14 m high, scores 0.63 as a 0.55 m mattress)
    const bool off_height = std::abs(h.height - mv.height.value) - mv.height.eps > p.main_height_margin_m;
    // rule 38: nor does occlusion widen one: a main plane wider than the model's max_width (the
    // short side of its smallest rectangle) is not that model's (a bed's mattress, 1.1 m wide
    // with its side seen, is no couch seat, at most 0.85 m deep). Only for planes that fill
    // front_side_min_fill of their rectangle: an L-shaped corner sofa's seat is wide as a whole.
    const bool too_wide = has_rect && hr.width > mv.max_width_m && h.area >= p.front_side_min_fill * hr.width * hr.length;
    if (apply_threshold && (ms < p.candidate_threshold || !large || too_large || off_height || too_wide)) continue;
    Candidate c;
    c.model = static_cast<int>(m);
    c.main_similarity = ms;
    c.large_enough = large;
    for (std::size_t v = 0; v < models[m].views.size(); ++v) {
      Hypothesis hyp = match_view(comps, main, d.adjacent, models, static_cast<int>(m), static_cast<int>(v), p);
      if (hyp.consistent && (c.best_hypothesis < 0 || hyp.score > c.score)) {
        c.score = hyp.score;
        c.best_hypothesis = static_cast<int>(d.hypotheses.size());
      }
      d.hypotheses.push_back(std::move(hyp));
    }
    d.candidates.push_back(c);
  }
  std::stable_sort(d.candidates.begin(), d.candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.score > b.score || (a.score == b.score && a.main_similarity > b.main_similarity);
  });
  d.label = "unknown";
  if (!d.candidates.empty() && d.candidates[0].best_hypothesis >= 0) {
    const Candidate& best = d.candidates[0];
    const Hypothesis& hyp = d.hypotheses[static_cast<std::size_t>(best.best_hypothesis)];
    d.yaw = hyp.yaw;
    d.best_hypothesis = best.best_hypothesis;
    if (best.score >= p.min_score) {
      d.label = models[static_cast<std::size_t>(best.model)].name;
      d.model = best.model;
      d.score = best.score;
    } else {
      d.score = best.score;
    }
  }
  return d;
}

// Rule 26: boxes whose top is not seen. Seen from about its own height, a chest's top is
// edge-on: the sensor returns next to nothing from it and no horizontal plane is extracted,
// while its front is a large vertical plane. A vertical plane that no detection took and that
// has no horizontal plane at its top stands, for each box model (is_box), on the model's top
// inferred behind it (its top not cut by the image's border, Component::top_cut: a wall seen up
// to the image's top ends there too; nor hidden, Component::top_hidden: a far wall seen under a
// table's top ends where that top hides it; and seen edge-on: unseen_top_max_depression_deg, with
// sensor_height_m known): a horizontal rectangle at the plane's top (its z_max), as wide as the
// plane and main area / width deep (at most as deep as wide: the front is on the long side),
// on the side away from the robot. That top only places the scene graph (adjacency, yaw,
// view): it is matched to nothing and counts 0 in Eq. 9, as an unmatched vertex does. The
// plane must be matched in the best hypothesis with at least unseen_top_min_similarity.
void add_unseen_tops(const std::vector<Component>& comps, const std::vector<Model>& models,
                     const RecognitionParams& p, const std::vector<int>& owner, Recognition& r) {
  if (p.unseen_top_min_similarity > 1 || !std::isfinite(p.sensor_height_m)) return;
  std::vector<int> boxes;
  for (std::size_t m = 0; m < models.size(); ++m)
    if (is_box(models[m]) && models[m].main_vertex().type == ComponentType::horizontal) boxes.push_back(static_cast<int>(m));
  if (boxes.empty()) return;
  // a top at height z [m] is near the range of model main vertex mv: value +- (eps + reach_m)
  auto top_height_fits = [&](const ModelVertex& mv, double z) { return std::abs(z - mv.height.value) <= mv.height.eps + p.reach_m; };
  // The planes that may stand for a box, cheap tests first: a vertical plane with a normal,
  // its top neither cut by the image's border nor hidden by a nearer surface, seen edge-on (or
  // from below: the line of sight to its top descends little), with a straight top edge (the
  // bulk of its points, even_top, reaches within level_tolerance_m of its z_max: a wall's piece
  // behind furniture rises higher in part), at a height some box model's top may have.
  std::vector<int> order;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const Component& c = comps[i];
    if (c.type != ComponentType::vertical || owner[i] >= 0 || c.top_cut || c.top_hidden || c.normal_xy.norm() <= 0.5 ||
        c.footprint.size() < 2)
      continue;
    const double depression = std::atan2(p.sensor_height_m - c.z_max, c.center.head<2>().norm()) * 180 / kPi;
    if (depression > p.unseen_top_max_depression_deg || c.z_max - even_top(c.height, c.height_dev) > p.level_tolerance_m)
      continue;
    if (std::any_of(boxes.begin(), boxes.end(), [&](int m) {
          return top_height_fits(models[static_cast<std::size_t>(m)].main_vertex(), c.z_max);
        }))
      order.push_back(static_cast<int>(i));
  }
  if (order.empty()) return;
  // The planes taken: matched by a detection, in a labelled detection's scene graph, owned by
  // one (above), or with a horizontal plane at their top (that top was seen; the main-plane
  // path decided about it).
  std::vector<char> taken(comps.size(), 0);
  for (std::size_t i = 0; i < comps.size(); ++i)
    if (owner[i] >= 0) taken[i] = 1;
  for (const Detection& d : r.detections) {
    if (d.best_hypothesis >= 0)
      for (const VertexMatch& m : d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)].matches)
        if (m.component >= 0) taken[static_cast<std::size_t>(m.component)] = 1;
    if (d.model >= 0)  // a labelled piece's scene graph: its arms, its sides, its back
      for (int a : d.adjacent) taken[static_cast<std::size_t>(a)] = 1;
  }
  for (int i : order) {
    if (taken[static_cast<std::size_t>(i)]) continue;
    const Component& c = comps[static_cast<std::size_t>(i)];
    for (const Component& h : comps)
      if (h.type == ComponentType::horizontal && std::abs(h.height - c.z_max) <= p.reach_m &&
          polygon_distance(footprint_of(c), footprint_of(h)) <= p.touch_distance_m) {
        taken[static_cast<std::size_t>(i)] = 1;
        break;
      }
  }
  order.erase(std::remove_if(order.begin(), order.end(), [&](int i) { return taken[static_cast<std::size_t>(i)] != 0; }),
              order.end());
  if (order.empty()) return;
  // Larger planes first: a box's front anchors it before its side could.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return comps[static_cast<std::size_t>(a)].area > comps[static_cast<std::size_t>(b)].area;
  });
  // The scene with room for the inferred top (geometry only: no point indices copied).
  std::vector<Component> scene(comps.size() + 1);
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const Component& c = comps[i];
    Component& g = scene[i];
    g.id = c.id; g.type = c.type; g.points = c.points; g.height = c.height; g.height_dev = c.height_dev;
    g.area = c.area; g.center = c.center; g.pca_values = c.pca_values; g.pca_vectors = c.pca_vectors;
    g.z_min = c.z_min; g.z_max = c.z_max; g.footprint = c.footprint; g.normal_xy = c.normal_xy; g.top_cut = c.top_cut;
    g.top_hidden = c.top_hidden;
  }
  const int top = static_cast<int>(comps.size());
  std::vector<Poly> inferred;  // the tops inferred for the boxes found so far
  for (int i : order) {
    if (taken[static_cast<std::size_t>(i)]) continue;
    const Component& c = comps[static_cast<std::size_t>(i)];
    Vec2 n = c.normal_xy.normalized();
    if (n.dot(-c.center.head<2>()) < 0) n = -n;  // towards the robot
    const Vec2 t(-n.y(), n.x());
    const Interval along = extent_along(c.footprint, t);
    const double w = along.length();
    if (w <= 0.05) continue;
    const Vec2 base = t * ((along.lo + along.hi) / 2) + n * c.center.head<2>().dot(n);  // middle of the plane's line
    Detection best;
    int best_m = -1;
    Poly best_top;
    for (int m : boxes) {
      const Model& model = models[static_cast<std::size_t>(m)];
      const ModelVertex& mv = model.main_vertex();
      const double depth = std::min(w, mv.area.value / w);
      Component& g = scene[static_cast<std::size_t>(top)];
      g = Component();
      g.id = c.id;
      g.type = ComponentType::horizontal;
      g.height = c.z_max;
      g.z_min = g.z_max = c.z_max;
      g.area = w * depth;
      const Vec2 mid = base - n * (depth / 2);
      g.center = Eigen::Vector3d(mid.x(), mid.y(), c.z_max);
      const Vec2 a = t * (w / 2), b = n * depth;
      g.footprint = {base - a, base + a, base + a - b, base - a - b};
      const bool wide = w >= depth;
      g.pca_values = Eigen::Vector3d((wide ? w : depth) * (wide ? w : depth) / 12, (wide ? depth : w) * (wide ? depth : w) / 12, 0);
      const Vec2 first = wide ? t : n, second = wide ? n : t;
      g.pca_vectors << first.x(), first.y(), 0, second.x(), second.y(), 0, 0, 0, 1;
      // the space behind the plane holds no seen surface up to the inferred top: no horizontal
      // plane overlaps the top shrunk by touch_distance_m / 3 (behind a couch's arm, its seat)
      {
        const double in = p.touch_distance_m / 3;
        const Vec2 ai = t * std::max(0.0, w / 2 - in), bi0 = n * std::min(in, depth / 2), bi1 = n * std::max(depth / 2, depth - in);
        const Poly inner = {base - ai - bi0, base + ai - bi0, base + ai - bi1, base - ai - bi1};
        bool occupied = false;
        for (int h = 0; h < top && !occupied; ++h) {
          const Component& o = scene[static_cast<std::size_t>(h)];
          occupied = o.type == ComponentType::horizontal && o.height <= c.z_max + p.reach_m &&
                     polygon_distance(footprint_of(o), inner) == 0;
        }
        // nor a top inferred for a box found before (a larger front): the side of that box,
        // standing apart from its front, is no box of its own
        for (std::size_t k = 0; k < inferred.size() && !occupied; ++k)
          occupied = polygon_distance(inferred[k], inner) == 0;
        if (occupied) continue;
      }
      // the inferred top must be a candidate for the main node as a seen one would, though it
      // counts 0, at a height near this model's range
      if (!top_height_fits(mv, c.z_max) || component_similarity(mv, g, p.similarity).similarity < p.candidate_threshold)
        continue;
      // its scene graph: the planes adjacent to it that no other piece took
      std::vector<int> adjacent;
      for (int a : adjacent_components(scene, top, p))
        if (a == i || !taken[static_cast<std::size_t>(a)]) adjacent.push_back(a);
      if (std::find(adjacent.begin(), adjacent.end(), i) == adjacent.end()) continue;
      Detection d;
      d.main_component = i;
      d.main_seen = false;
      d.adjacent = adjacent;
      d.position = g.center;
      Candidate cand;
      cand.model = m;
      for (std::size_t v = 0; v < model.views.size(); ++v) {
        Hypothesis hyp = match_view(scene, top, adjacent, models, m, static_cast<int>(v), p);
        if (!hyp.consistent) continue;
        // the top is unmatched; the plane must be matched well enough to stand for the box
        double anchor = -1;
        std::vector<double> wts, sims;
        for (VertexMatch& vm : hyp.matches) {
          if (vm.component == top) {
            vm.component = -1;
            vm.similarity = 0;
          }
          // occlusion only hides: a plane larger than the vertex's largest area by more than
          // the extraction's error (max_area_excess) is not that vertex (a couch's back); and
          // (rule 34), standing for the box as its main plane would, it shows at least as much
          // of the vertex's smallest area as a main plane must (1 - max_occlusion): a sliver
          // of a couch's arm or of a wall (0.06-0.08 m2) is no chest's side or front
          const ModelVertex& av = model.vertices[static_cast<std::size_t>(vm.vertex)];
          if (vm.component == i && c.area <= (1 + p.max_area_excess) * (av.area.value + av.area.eps) &&
              c.area >= (1 - p.max_occlusion) * (av.area.value - av.area.eps))
            anchor = vm.similarity;
          wts.push_back(vm.weight);
          sims.push_back(vm.similarity);
        }
        if (anchor < p.unseen_top_min_similarity) continue;
        hyp.main_similarity = 0;
        hyp.score = graph_similarity(wts, sims);
        if (cand.best_hypothesis < 0 || hyp.score > cand.score) {
          cand.score = hyp.score;
          cand.best_hypothesis = static_cast<int>(d.hypotheses.size());
        }
        d.hypotheses.push_back(std::move(hyp));
      }
      if (cand.best_hypothesis < 0) continue;
      d.candidates.push_back(cand);
      d.best_hypothesis = cand.best_hypothesis;
      d.score = cand.score;
      d.yaw = d.hypotheses[static_cast<std::size_t>(cand.best_hypothesis)].yaw;
      if (best_m < 0 || d.score > best.score) {
        best = std::move(d);
        best_m = m;
        best_top = g.footprint;
      }
    }
    if (best_m < 0 || best.score < p.min_score) continue;
    best.label = models[static_cast<std::size_t>(best_m)].name;
    best.model = best_m;
    // its whole scene graph, matched or not: its sides, and the other pieces of a front that
    // an occluder or a drawer's gap split (in line with the front, beside it), must not anchor
    // a second box. Two boxes side by side, closer than touch_distance_m, give one.
    taken[static_cast<std::size_t>(i)] = 1;
    for (int a : best.adjacent) taken[static_cast<std::size_t>(a)] = 1;
    inferred.push_back(best_top);
    r.detections.push_back(std::move(best));
  }
}

Recognition recognise(const std::vector<Component>& comps, const std::vector<Model>& models,
                      const RecognitionParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(p);
  Recognition r;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (comps[i].type != ComponentType::horizontal) continue;
    if (centred_on_vertical_plane(comps, static_cast<int>(i), p)) continue;
    if (narrow_strip(comps[i], p)) continue;
    if (under_a_plane(comps, static_cast<int>(i), p)) continue;
    if (on_a_plane(comps, static_cast<int>(i), p)) continue;
    Detection d = recognise_main(comps, static_cast<int>(i), models, p, true);
    if (d.candidates.empty()) continue;
    r.detections.push_back(std::move(d));
  }
  // A vertical plane belongs to one piece: when two labelled detections match the same one
  // (a couch's backrest is the front of its top edge, too), the one with the larger main plane
  // keeps it and the other becomes "unknown", part of it. So does a detection whose main plane
  // is the top edge of a plane the larger one matched (adjacent to it, at its z_max within
  // level_tolerance_m: the top of a couch's backrest), whatever it matched itself.
  std::vector<std::size_t> order(r.detections.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return comps[static_cast<std::size_t>(r.detections[a].main_component)].area >
           comps[static_cast<std::size_t>(r.detections[b].main_component)].area;
  });
  std::vector<int> owner(comps.size(), -1);
  // whether the owner took the plane as a part that may rise above its main plane (a
  // backrest, an arm, a headboard, a rear, a couch's front joined to its arm): only such a
  // plane's top edge is the owner's. A part below it (a chest's front) may run on into a
  // neighbour's: two chests side by side give one front plane, up to the taller top (rule 37)
  std::vector<char> owner_rises(comps.size(), 0);
  for (std::size_t k : order) {
    Detection& d = r.detections[k];
    if (d.model < 0 || d.best_hypothesis < 0) continue;
    const Hypothesis& h = d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)];
    for (const VertexMatch& m : h.matches)
      if (m.component >= 0 && comps[static_cast<std::size_t>(m.component)].type == ComponentType::vertical &&
          owner[static_cast<std::size_t>(m.component)] >= 0) {
        d.part_of = owner[static_cast<std::size_t>(m.component)];
        break;
      }
    const double H = comps[static_cast<std::size_t>(d.main_component)].height;
    for (int a : d.adjacent)
      if (d.part_of < 0 && owner[static_cast<std::size_t>(a)] >= 0 && owner_rises[static_cast<std::size_t>(a)] &&
          std::abs(comps[static_cast<std::size_t>(a)].z_max - H) <= p.level_tolerance_m)
        d.part_of = owner[static_cast<std::size_t>(a)];
    const Model& model = models[static_cast<std::size_t>(d.model)];
    // the vertical planes its best hypothesis matched go to piece `who`: all of them for a
    // labelled detection (the last one to match a plane owns it), those nobody claimed yet for
    // a part of another piece
    auto claim_matches = [&](int who, bool take_claimed) {
      for (const VertexMatch& m : h.matches)
        if (m.component >= 0 && comps[static_cast<std::size_t>(m.component)].type == ComponentType::vertical &&
            (take_claimed || owner[static_cast<std::size_t>(m.component)] < 0)) {
          owner[static_cast<std::size_t>(m.component)] = who;
          owner_rises[static_cast<std::size_t>(m.component)] =
              model.vertices[static_cast<std::size_t>(m.vertex)].relation != Relation::below;
        }
    };
    if (d.part_of >= 0) {
      // (rule 39) a piece of another piece: the planes it matched that nobody owns yet are that
      // piece's too (a couch's seat split in two: the front under its smaller half is the
      // couch's, so a chest made of the arm's top and that front is part of the couch as well)
      claim_matches(d.part_of, false);
      d.label = "unknown";
      d.model = -1;
      continue;
    }
    claim_matches(static_cast<int>(k), true);
    // and the planes rising above its main plane from its edge that its view left unmatched
    // but a vertex of its model could be (a couch's far arm, outside a front-right view):
    // another piece's part (the arm's top taken for a chest's) cannot take them
    if (p.own_rising_planes) {
      const Component& hm = comps[static_cast<std::size_t>(d.main_component)];
      for (int a : d.adjacent) {
        const Component& c = comps[static_cast<std::size_t>(a)];
        if (owner[static_cast<std::size_t>(a)] >= 0 || c.type != ComponentType::vertical || !at_edge(c, hm, p)) continue;
        const Relations rel = relations_of(c, H, p);
        // rising, but no higher than a backrest or an arm can (upright_max_rise_m): a wall
        // behind the piece is not its part
        if (!rel.rises || c.z_max > H + p.upright_max_rise_m) continue;
        for (std::size_t j = 0; j < model.vertices.size(); ++j)
          if (static_cast<int>(j) != model.main && may_be(model.vertices[j], c, rel)) {
            owner[static_cast<std::size_t>(a)] = static_cast<int>(k);
            owner_rises[static_cast<std::size_t>(a)] = 1;
            break;
          }
      }
    }
  }
  add_unseen_tops(comps, models, p, owner, r);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace domus
