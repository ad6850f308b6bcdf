// Furniture graph models as the C++ core sees them (core paper §3.1-3.3): vertices with
// features and their uncertainty epsilon, the main node, edges and the partial views with
// their weights. The models themselves are Prolog files (models/*.pl), checked and turned
// into views by prolog/domus_models.pl and prolog/domus_views.pl; the core receives them as
// the JSON of domus_models_json/2 (docs/models.md, "JSON form").
#pragma once
#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "domus/component.hpp"

namespace domus {

// A feature value and its uncertainty epsilon of Eq. 7 (same unit as the value).
struct ToleratedValue {
  double value = 0;
  double eps = 0;
};

// From which side a vertex is seen (decides the partial views).
enum class Facing { any, up, front, back, left, right };
// Where a vertex stands relative to the main node, in the furniture's frame (x out of its
// front, y to its left).
enum class Placement { centre, front, back, left, right };
// How a vertex relates to the main plane of height H (RecognitionParams::level_tolerance_m):
// above = rises above it, below = stays under its level, across = spans it, rising = its top
// reaches above the level from wherever it starts (above or across: a couch's arm, seen from
// the side or from the front), under = a leg under it, touching = any vertical relation, main =
// the main node itself.
enum class Relation { main, above, below, across, rising, under, touching };
// Which side of the main plane is the piece's front (used on the main node): along its long
// side (a couch, a chest of drawers), along its short side (a bed: the foot end), or either.
enum class FrontSide { any, long_side, short_side };

struct ModelVertex {
  std::string name;
  std::string role;
  ComponentType type = ComponentType::horizontal;
  ToleratedValue height;      // mean z [m]
  ToleratedValue height_dev;  // standard deviation of z [m]
  ToleratedValue area;        // occupied area on the own plane [m^2]
  bool has_center = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // relative to the main node's centre [m]
  double center_eps = 0;                             // [m]
  Facing faces = Facing::any;
  Placement at = Placement::centre;
  Relation relation = Relation::touching;
  FrontSide front = FrontSide::any;  // main node only: the side of the main plane the front is on
  // main node only: the widest the piece's main plane can be [m], the short side of the
  // smallest rectangle around its footprint (occlusion only narrows a plane, so a wider one
  // is not this model's; +inf = no bound)
  double max_width_m = std::numeric_limits<double>::infinity();
};

struct ModelView {
  std::string name;              // full, front_left, front_right, back_left, back_right
  std::vector<int> vertices;     // indices into Model::vertices
  std::vector<double> weights;   // w_Fj of Eq. 9, same order, summing to 1
};

struct Model {
  std::string name;
  int main = 0;                                // index of the main node in vertices
  std::vector<ModelVertex> vertices;
  std::vector<std::pair<int, int>> edges;
  std::vector<ModelView> views;                // "full" first
  const ModelVertex& main_vertex() const { return vertices[static_cast<std::size_t>(main)]; }
};

// Parses the JSON of domus_models_json/2: {"models": [...]}. Throws domus::Error(format) with
// the model and field at fault.
std::vector<Model> models_from_json(const std::string& text);

const char* to_string(Facing f);
const char* to_string(Placement p);
const char* to_string(Relation r);
const char* to_string(FrontSide f);

}  // namespace domus
