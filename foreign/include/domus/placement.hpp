// Ranking supporting surfaces for "where can I put it?" (the knowledge base's place_for/4)
// from what does not change when the robot moves. A PlaceIndex keeps, per surface, its
// flatness, its plane and its FreeRegion for one object and margins; ranking then costs one
// pass over the kept surfaces (the nearest deepest cell to the robot, a score, a sort) and no
// distance transform, so a robot that moved re-ranks 1,000 surfaces in well under a
// millisecond, and a new observation re-ranks after putting only the surfaces it changed.
// Plain C++17, no Prolog, not thread-safe (the binding locks it). Units: metres.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "domus/occupancy.hpp"

namespace domus {

// score = flatness * flatness_term + free_area * min(1, area / full_area_m2)
//       + nearness / (1 + distance to the robot [m])   (distance 0 without a robot position)
struct PlaceWeights {
  double flatness = 0.3;      // weight of the flatness term, >= 0
  double free_area = 0.4;     // weight of the free-area term, >= 0
  double full_area_m2 = 0.5;  // free area that counts as the whole term [m^2], > 0
  double nearness = 0.3;      // weight of the nearness term, >= 0
};

// Throws domus::Error(domain) for weights out of range.
double place_score(const PlaceWeights& w, double flatness_term, double free_area_m2, double distance_m);

struct PlaceSurface {
  std::string surface;   // its name (unique in an index)
  std::string instance;  // the furniture instance it belongs to
  double flatness_term = 1;                           // in [0, 1]
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // a point on its plane [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // upward unit normal, normal.z() > 0.5
  FreeRegion region;                                  // where the object fits on it
};

struct RankedPlace {
  const PlaceSurface* surface = nullptr;           // valid until the index next changes
  double score = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the spot on the plane [m]
  FreeSpot spot;                                   // the spot in the plane's (x, y)
  double distance_m = 0;                           // from the robot, 0 without one [m]
};

class PlaceIndex {
 public:
  explicit PlaceIndex(const PlaceWeights& weights = {});  // throws domus::Error(domain)
  // Adds the surface, or replaces the one of the same name (which then ranks as if added now).
  // Throws domus::Error(domain) for a region without cells, a normal with z <= 0.5 or
  // non-finite numbers.
  void put(PlaceSurface s);
  // Removes every surface of `instance`; returns how many.
  std::size_t remove_instance(const std::string& instance);
  std::size_t size() const { return by_order_.size(); }
  const PlaceWeights& weights() const { return weights_; }
  // Best first; equal scores in the order the surfaces were put.
  std::vector<RankedPlace> rank(const std::optional<Eigen::Vector2d>& robot) const;

 private:
  PlaceWeights weights_;
  std::uint64_t next_ = 0;
  std::map<std::uint64_t, PlaceSurface> by_order_;
  std::unordered_map<std::string, std::uint64_t> by_name_;
};

}  // namespace domus
