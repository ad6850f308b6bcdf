// PlaceIndex (see domus/placement.hpp). Written by hand: it is the knowledge base's own
// ranking rule (a weighted sum over a few hundred or thousand kept surfaces), nothing a
// library provides.
#include "domus/placement.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "domus/error.hpp"

namespace domus {
namespace {

[[noreturn]] void domain(const std::string& what, const std::string& culprit) {
  throw Error(ErrorKind::domain, what, culprit);
}

void check_weights(const PlaceWeights& w) {
  const bool ok = std::isfinite(w.flatness) && std::isfinite(w.free_area) && std::isfinite(w.nearness) &&
                  std::isfinite(w.full_area_m2) && w.flatness >= 0 && w.free_area >= 0 && w.nearness >= 0 &&
                  w.full_area_m2 > 0;
  if (!ok) domain("place weights must be finite and >= 0, the full area > 0 m^2", "weights");
}

// The score of placement.hpp, for checked weights.
double score_of(const PlaceWeights& w, double flatness_term, double free_area_m2, double distance_m) {
  return w.flatness * flatness_term + w.free_area * std::min(1.0, free_area_m2 / w.full_area_m2) +
         w.nearness * (1.0 / (1.0 + distance_m));
}

}  // namespace

double place_score(const PlaceWeights& w, double flatness_term, double free_area_m2, double distance_m) {
  check_weights(w);
  if (!(flatness_term >= 0 && flatness_term <= 1)) domain("the flatness term must lie in [0, 1]", "flatness_term");
  if (!(free_area_m2 >= 0) || !std::isfinite(free_area_m2)) domain("the free area must be finite and >= 0 m^2", "free_area");
  if (!(distance_m >= 0) || !std::isfinite(distance_m)) domain("the distance must be finite and >= 0 m", "distance");
  return score_of(w, flatness_term, free_area_m2, distance_m);
}

PlaceIndex::PlaceIndex(const PlaceWeights& weights) : weights_(weights) { check_weights(weights_); }

void PlaceIndex::put(PlaceSurface s) {
  if (s.region.deepest.empty()) domain("a surface's free region has at least one deepest cell", "region");
  if (!s.centre.allFinite() || !s.normal.allFinite() || !std::isfinite(s.flatness_term))
    domain("a surface's plane and flatness must be finite", "surface");
  if (!(s.normal.z() > 0.5)) domain("a supporting surface's normal points up (z > 0.5)", "normal");
  for (const FreeRegion::Cell& c : s.region.deepest)
    if (!c.point.allFinite()) domain("a free region's cells must be finite", "region");
  if (auto it = by_name_.find(s.surface); it != by_name_.end()) {
    by_order_.erase(it->second);
    by_name_.erase(it);
  }
  const std::uint64_t order = next_++;
  by_name_.emplace(s.surface, order);
  by_order_.emplace(order, std::move(s));
}

std::size_t PlaceIndex::remove_instance(const std::string& instance) {
  std::size_t n = 0;
  for (auto it = by_order_.begin(); it != by_order_.end();) {
    if (it->second.instance == instance) {
      by_name_.erase(it->second.surface);
      it = by_order_.erase(it);
      ++n;
    } else {
      ++it;
    }
  }
  return n;
}

std::vector<RankedPlace> PlaceIndex::rank(const std::optional<Eigen::Vector2d>& robot) const {
  if (robot && !robot->allFinite()) domain("the robot's position must be finite", "robot");
  std::vector<RankedPlace> out;
  out.reserve(by_order_.size());
  for (const auto& [order, s] : by_order_) {
    RankedPlace r;
    r.surface = &s;
    r.spot = spot_in(s.region, robot);
    r.distance_m = robot ? (r.spot.point - *robot).norm() : 0.0;
    const Eigen::Vector2d d = r.spot.point - s.centre.head<2>();
    r.point = Eigen::Vector3d(r.spot.point.x(), r.spot.point.y(),
                              s.centre.z() - (s.normal.x() * d.x() + s.normal.y() * d.y()) / s.normal.z());
    r.score = score_of(weights_, s.flatness_term, r.spot.free_area_m2, r.distance_m);
    out.push_back(r);
  }
  // by_order_ is in put order, so a stable sort keeps equal scores in that order.
  std::stable_sort(out.begin(), out.end(), [](const RankedPlace& a, const RankedPlace& b) { return a.score > b.score; });
  return out;
}

}  // namespace domus
