// Evaluation of the extraction on simulated scenes (docs/evaluation.md, "Extraction"):
// components are matched to ground-truth parts through the labels of their points.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "domus/pipeline.hpp"
#include "domus/simulate.hpp"

namespace domus::sim {

// What happened to one ground-truth part of a furniture instance.
struct PartOutcome {
  std::string scene;
  std::uint32_t label = 0;
  std::string cls, kind, type;  // instance class, part kind, expected component type
  bool detectable = false;      // enough of it in view for the extraction's thresholds (see docs)
  bool found = false;           // a component of the expected type lies mostly on it
  double true_height_m = 0, found_height_m = 0;
  double true_area_m2 = 0, found_area_m2 = 0;   // visible area / the component's area [m^2]
  double distance_m = 0;        // camera to the part's centre [m]
  double occlusion = 0;         // the truth's occluded_fraction: share of the in-view surface hidden
                                //   by something nearer (parts cut by the image border are not occluded)
  std::size_t points_above_cut = 0;  // its points above floor_cut_m
};

// What one extracted component is.
struct ComponentOutcome {
  std::string scene, id, type;
  std::uint32_t label = 0;  // majority label of its points
  double share = 0;         // of its points carrying that label
  // "correct", "duplicate" (a second component on a part already matched), "floor",
  // "wrong_type" (e.g. a leg on a wall), "mixed" (no label reaches min_share), "clutter"
  // (on clutter or a mesh: not counted)
  std::string verdict;
};

struct SceneEvaluation {
  std::string scene;
  std::string levelling;  // the method used
  bool failed = false;    // levelling or extraction threw
  std::string error;
  double ms = 0;          // process() time [ms]
  std::vector<PartOutcome> parts;
  std::vector<ComponentOutcome> components;
};

struct EvalParams {
  double min_share = 0.5;  // a component lies on a part when this share of its points do
};

// Runs domus::process on the simulated cloud (options as given: set options.transform to the
// truth's sensor_to_base for "given" levelling, leave it empty to estimate) and matches.
SceneEvaluation evaluate_scene(const Cloud& cloud, const GroundTruth& truth, const PipelineOptions& options,
                               const EvalParams& params = {});

struct Stat {  // of absolute errors
  std::size_t n = 0;
  double median = 0, p90 = 0;
};

// Count, median and 90th percentile (linear interpolation between order statistics) of v.
Stat stat(std::vector<double> v);

struct Bin {
  double lo = 0, hi = 0;
  std::size_t detectable = 0, found = 0;
  double recall = 0;
  Stat height_err_m;  // |found - true| height of the found parts in the bin [m]
  Stat area_rel_err;  // |found - true| / true visible area of the found parts in the bin
};

struct TypeSummary {
  std::string type;  // horizontal, vertical, leg
  std::size_t components = 0, correct = 0, duplicate = 0, floor = 0, wrong_type = 0, mixed = 0, clutter = 0;
  std::size_t detectable = 0, found = 0;
  // The shares below are NaN when there is nothing to count (null in JSON).
  double precision = 0;  // correct / (components - clutter)
  double purity = 0;     // (correct + duplicate) / (components - clutter): lying on a right part
  double recall = 0;     // found / detectable
  // The same without the room: components whose majority label is the floor or a wall (e.g. a
  // wall's end taken for a leg) left out, so it says how well furniture itself is cut up.
  std::size_t on_room = 0, correct_on_furniture = 0;
  double precision_furniture = 0;  // correct_on_furniture / (components - clutter - on_room)
  Stat height_err_m;     // |found - true| height of found parts [m]
  Stat area_rel_err;     // |found - true| / true visible area of found parts
  std::vector<Bin> by_distance, by_occlusion;
  std::map<std::string, std::size_t> errors;  // "verdict on kind" (e.g. "wrong_type on wall") -> count
};

struct EvalSummary {
  std::string levelling;  // "given" or "estimated"
  std::size_t scenes = 0, failed = 0;
  double ms_median = 0;
  std::vector<TypeSummary> types;  // horizontal, vertical, leg
  std::map<std::string, std::pair<std::size_t, std::size_t>> recall_by_kind;  // kind -> found, detectable
};

EvalSummary summarise(const std::vector<SceneEvaluation>& scenes, const std::string& levelling);
std::string to_json(const EvalSummary& s, int indent = -1);

// Line charts (PNG) of recall against distance and against occlusion, one line per type, for
// one or more summaries (e.g. given and estimated levelling). Throws domus::Error(permission).
void plot_recall(const std::vector<EvalSummary>& summaries, bool by_distance, const std::string& path);
// Median |height error| against distance, one line per type.
void plot_height_error(const std::vector<EvalSummary>& summaries, const std::string& path);

}  // namespace domus::sim
