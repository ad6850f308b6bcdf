// Evaluation of the recognition on simulated scenes (docs/evaluation.md, "Recognition"): each
// furniture instance of the ground truth is matched to the detection whose main component lies
// on the instance's main part (top, seat or mattress), through the labels of the points.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "domus/model.hpp"
#include "domus/pipeline.hpp"
#include "domus/recognition.hpp"
#include "domus/sim_eval.hpp"
#include "domus/simulate.hpp"

namespace domus::sim {

// What became of one ground-truth piece (one of the six classes; meshes are not evaluated).
struct PieceOutcome {
  std::string scene;
  std::uint32_t instance = 0;
  std::string cls;               // true class
  // the label of the detection on its main part: a class, "unknown" (below min_score), or
  // "missed" (no detection has its main component there)
  std::string predicted = "missed";
  double score = 0;
  bool evaluable = false;        // the main part is detectable by the extraction's thresholds
  double occlusion = 0;          // hidden share of the main part's reference surface (out of
                                 //   view, out of range or behind something) = 1 - visible
  double distance_m = 0;         // camera to the main part's centre [m]
  double position_err_m = -1;    // horizontal distance of the reported position to the main
                                 //   part's true centre [m]; -1 unless predicted == cls
  double yaw_err_deg = -1;       // |reported - true| yaw of the front, modulo the class's
                                 //   symmetry (180 deg for tables) [deg]; -1 unless correct
  bool yaw_from_vertices = false;
  bool extracted = false;        // a horizontal component lies mostly on the main part (if
                                 //   not, a miss is the extraction's)
  std::string detail;            // for --errors: the detection's main component and adjacent
                                 //   components with the parts they lie on
};

// A labelled detection that is not the answer for an evaluable piece's main part.
struct ExtraDetection {
  std::string scene, predicted;
  std::string on;                // "other part" (a second plane of a piece, e.g. a couch
                                 //   arm), "mesh" (a mesh's points: not judged),
                                 //   "background" (floor, wall, clutter, mixed)
  std::uint32_t instance = 0;    // the piece it lies on (0: none)
  std::string part;              // the part its main component mostly lies on ("#3.arm_0",
                                 //   "#0.wall_1", "#5.clutter"), "mixed" below half its points
  double occlusion = 0;          // of that piece's main part (0 for background)
  double score = 0;
};

struct RecognitionSceneEval {
  std::string scene;
  bool failed = false;
  std::string error;
  double process_ms = 0, recognition_ms = 0;
  std::vector<PieceOutcome> pieces;
  std::vector<ExtraDetection> extras;
};

// Matches the detections of one simulated scene to its truth. `cloud` is the simulated
// (labelled) cloud, `result` the pipeline's output on it (with component indices), `params`
// the effective extraction parameters (for which parts are detectable).
RecognitionSceneEval evaluate_recognition(const Cloud& cloud, const GroundTruth& truth, const SceneResult& result,
                                          const Recognition& recognition, const std::vector<Model>& models,
                                          const ExtractionParams& params);

using ErrStat = Stat;  // of absolute errors (sim_eval.hpp)

struct ClassScores {
  std::string cls;
  std::size_t truth = 0, predicted = 0, correct = 0;  // pieces, labelled detections, true positives
  // NaN where undefined (null in JSON, n/a in `domus eval`): precision with no detection of the
  // class, recall with no piece of it, F1 with neither (with one of them only, F1 is 0).
  double precision = 0, recall = 0, f1 = 0;
  ErrStat position_err_m, yaw_err_deg;  // over the correct ones (n = 0: none)
};

struct OcclusionBin {
  double lo = 0, hi = 0;
  std::size_t pieces = 0, correct = 0;
  double accuracy = 0;  // correct / pieces; NaN with no piece (null in JSON)
};

struct RecognitionSummary {
  double max_occlusion = 1;  // pieces whose main part is more hidden than this are left out,
                             //   and so are the detections on them
  std::size_t scenes = 0, failed = 0, pieces = 0, correct = 0;
  std::vector<std::string> classes;  // confusion rows and columns, in this order
  std::vector<std::string> columns;  // classes + "unknown" + "missed"
  // classes + "other part" + "background" + "mesh" (ExtraDetection::on): the confusion's rows.
  // The "mesh" row (detections on a mesh, whose class the truth does not know) counts in no
  // precision.
  std::vector<std::string> rows;
  std::vector<std::vector<std::size_t>> confusion;  // [row][column] counts
  std::vector<ClassScores> per_class;
  ErrStat position_err_m, yaw_err_deg;  // of all correctly labelled pieces
  double yaw_from_vertices_share = 0;   // of correct pieces whose yaw came from matched vertices
  std::vector<OcclusionBin> by_occlusion;
  double process_ms_median = 0, recognition_ms_median = 0;
};

// `classes`: the six classes in the order of the tables (others seen in the data follow).
RecognitionSummary summarise_recognition(const std::vector<RecognitionSceneEval>& scenes, double max_occlusion);
std::string to_json(const RecognitionSummary& s, int indent = -1);

}  // namespace domus::sim
