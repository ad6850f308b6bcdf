// Recognition (core paper §6): extracted components -> labelled furniture, with the
// explanation of every answer. See docs/recognition.md.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "domus/component.hpp"
#include "domus/model.hpp"
#include "domus/similarity.hpp"

namespace domus {

struct RecognitionParams {
  SimilarityParams similarity;
  double candidate_threshold = 0.6;  // main-node similarity for a model to be a candidate (§6)
  double min_score = 0.5;            // best graph similarity below this -> class "unknown"
  double max_occlusion = 0.5;        // a candidate's main plane shows at least (1 - this) of the
                                     //   model's smallest main area (value - epsilon): §6 states
                                     //   occlusions up to 50 % of the main plane
  double touch_distance_m = 0.15;    // a vertical plane's footprint within this of the main
                                     //   plane's footprint is adjacent to it [m]
  double leg_margin_m = 0.10;        // a leg's centre within the main footprint grown by this [m]
  double level_tolerance_m = 0.10;   // "rises above" = z_max > H + this; "below" = z_max <= H + this [m]
  double reach_m = 0.25;             // an adjacent vertical reaches within this of H (z_min <= H + reach
                                     //   and z_max >= H - reach); "above" starts no lower than H - reach;
                                     //   a leg crossing H is a backrest's post (upright) only when it
                                     //   rises more than this above H [m]
  double yaw_tolerance_deg = 45;     // vertical vertices placed front/back/left/right must agree on the
                                     //   piece's yaw within this [deg]
  bool own_rising_planes = true;     // a labelled detection owns, besides the vertical planes
                                     //   it matched, the planes rising above its main plane from
                                     //   its edge, at most upright_max_rise_m, that a vertex of
                                     //   its model could be (a couch's far arm, outside its
                                     //   view): a smaller detection that matched one of them is
                                     //   part of it (false: matched only)
  bool bulk_top = true;              // a vertical plane's top, for its relation to H (below,
                                     //   across, above, rising), is that of the bulk of its
                                     //   points: min(z_max, mean z + sqrt(3) * z deviation), the
                                     //   top of points spread evenly in z (false: z_max). A bed's
                                     //   side joined to its headboard's post reaches z_max at the
                                     //   post; its bulk ends at the mattress
  bool yaw_from_normal = true;       // a vertical plane matched to a vertex that faces a side
                                     //   (or faces any: then the side of its placement)
                                     //   implies the yaw by its normal, turned by a half turn
                                     //   when that puts its centre on the wrong side of its
                                     //   placement (false: by the direction from the main
                                     //   plane's centre to its centre, off on long pieces seen
                                     //   in part)
  double view_slack_m = 0.10;        // the robot may be this far on the wrong side of a quadrant [m]
  double unseen_face_min_angle_deg = 75;  // a box's panel below its main plane facing a side
                                     //   (a chest's side), unmatched, that the robot sees edge-on
                                     //   (its normal more than this angle from the direction to
                                     //   the robot, and less than 180 minus it, at the piece's
                                     //   yaw) leaves the view, the other weights scaled up; only
                                     //   for models none of whose vertices rises above the main
                                     //   plane; in [0, 90], 90 = off [deg]
  double min_match_similarity = 0.05;// a scene component matches a vertex only above this similarity
  double upright_max_rise_m = 0.70;  // a vertical plane touching the main plane's edge (within
                                     //   touch_distance_m / 3) from below it up to at most this
                                     //   above it is an upright: a backrest on the rear legs (one
                                     //   plane from the floor up), which counts as rising above [m]
  double strip_max_width_m = 0.35;   // a horizontal plane narrower than this (smallest rectangle
  double strip_min_aspect = 3.0;     //   around its footprint) and longer than strip_min_aspect
                                     //   times its width is a strip (the top of a backrest or an
                                     //   arm, a wall's step), no candidate main plane [m]
  double band_min_aspect = 8.0;      // a horizontal plane longer than this times its width,
                                     //   however wide, is a band along a wall, no candidate
                                     //   main plane (infinity: off)
  double closed_panel_min_cover = 0.8;  // a vertical plane under the main plane, touching its
                                        //   edge, deeper than reach_m and along at least this
                                        //   share of its extent is a closed panel (a chest's
                                        //   front): it rules out views with no vertex for it
  double closed_panel_min_length_m = 0.5;  // ... or, at the main plane's edge, along at least
                                           //   this much of one of its sides (a bed's side) [m]
  double box_clutter_max_width_m = 0.30;  // on a box model (vertical panels, no vertex above
                                          //   its top) a vertical plane at most this wide and
                                          //   rising at most reach_m above the top is clutter
                                          //   on it: it demands no vertex; 0 = off [m]
  double main_height_margin_m = 0.20;  // a horizontal plane farther from a model's main height
                                       //   than its epsilon plus this is no candidate of that
                                       //   model (infinity: off) [m]
  double shelf_margin_m = 0.10;      // a horizontal plane whose footprint lies within this of a
                                     //   plane more than level_tolerance_m above it (all of it)
                                     //   is a shelf under a top, no candidate main plane [m]
  double clutter_min_rise_m = 0.03;  // (rule 40) a horizontal plane whose footprint lies within
  double clutter_max_rise_m = 0.25;  //   shelf_margin_m of a plane lower by this much (min to max,
  double clutter_min_area_ratio = 2; //   clutter_max_rise_m 0 = off) and at least this many times
                                     //   larger stands on it: a box or a book on a table, no
                                     //   candidate main plane [m, m, ratio]
  double rising_side_min_length_m = 0.5;  // (rule 42) a plane rising above the main plane, with
                                     //   a free top (not cut, not hidden, at most
                                     //   upright_max_rise_m above it) and at least this long, is
                                     //   only a vertex placed on its kind of side (long or short)
                                     //   of the main plane, when the model's front side fixes
                                     //   which is which; 0 = off [m]
  double raised_top_min_width_m = 0.07;  // (rule 43) a horizontal plane beside the main plane
                                     //   (centre outside it, within touch_distance_m / 3), more
                                     //   than level_tolerance_m and at most reach_m above it, as
                                     //   wide as this at least and at most strip_max_width_m, on
                                     //   a vertical plane from below the main plane up to it, is
                                     //   a raised part's top (a couch's arm): only a model with a
                                     //   part above or rising from the main plane whose top can
                                     //   be at that height may take the main plane (a footboard's
                                     //   top, a board's edge, is narrower); 0 = off [m]
  double max_area_excess = 0.2;      // a main plane larger than (1 + this) * the model's largest
                                     //   main area (value + epsilon) is no candidate for it
  double vertex_top_margin_m = 0.10; // a vertical plane whose top (z_max) rises more than this
                                     //   above the highest top a vertical vertex's features allow
                                     //   (vertices above or across the main plane)
                                     //   (a plane of uniform height spread: mean z + sqrt(3) *
                                     //   deviation, both at value + epsilon) cannot be matched to
                                     //   that vertex: occlusion hides a part's top, it never
                                     //   raises it (a 1.2 m headboard is no couch backrest) [m]
  double front_side_min_aspect = 1.5;  // a main plane at least this many times longer than
                                       //   wide (smallest rectangle around its footprint) shows
                                       //   where a model's front(long_side | short_side) is:
                                       //   a hypothesis whose yaw puts the front elsewhere (a
                                       //   couch's backrest across a narrow bed's head end) is
                                       //   dropped; 0 = off [ratio]
  double front_side_min_fill = 0.5;    // ... when its area fills at least this share of that
                                       //   rectangle (an L-shaped corner sofa's seat does not:
                                       //   its rectangle's long side is no side of it) [ratio]
  double unseen_top_min_similarity = 0.6;  // a vertical plane no detection took, with no
                                     //   horizontal plane at its top, its top not cut by the
                                     //   image's border and seen edge-on (below), that a box
                                     //   model's panel below its main plane (a chest's front)
                                     //   matches with at least this similarity stands for that
                                     //   box with its top unseen: the detection has main_seen
                                     //   false, its top counts 0 in Eq. 9 (docs/recognition.md,
                                     //   rule 26); > 1 = off
  double unseen_top_max_depression_deg = 9;  // ... when the line of sight from the sensor to the
                                     //   plane's top edge descends at most this much (a top at
                                     //   least 90 minus this from its normal returns next to
                                     //   nothing; a sensor below the top never sees it) [deg]
  double sensor_height_m = std::numeric_limits<double>::quiet_NaN();  // the sensor's height above
                                     //   the floor (z of its origin in the base frame), for rule
                                     //   26; NaN = unknown: rule 26 is off. recognise(SceneResult)
                                     //   and domus_recognise/3 take it from the transform [m]
  double corner_leg_margin_m = 0.12; // free legs under the main plane within this of three or
                                     //   four corners of its smallest rectangle show the plane
                                     //   whole (legs stand at a piece's corners): a candidate
                                     //   then needs (1 - max_area_excess) * the model's smallest
                                     //   main area (value - epsilon), with no allowance for
                                     //   occlusion (max_occlusion); 0 = off [m]
};

// Throws domus::Error(domain) for out-of-range parameters.
void validate(const RecognitionParams& p);

struct VertexMatch {
  int vertex = -1;          // index into Model::vertices
  int component = -1;       // index into the scene's components; -1 = unmatched
  double similarity = 0;    // s_Gc (0 when unmatched)
  double weight = 0;        // w_Fj of the view
};

// One model view tried against one candidate scene graph.
struct Hypothesis {
  int model = -1;                // index into the models
  int view = -1;                 // index into Model::views
  double main_similarity = 0;
  double score = 0;              // Eq. 9
  bool consistent = false;       // false: a leg under the plane or a plane rising above it has
                                 //   no vertex it could be (the paper's "No match")
  std::string reason;            // why not consistent
  std::vector<VertexMatch> matches;  // one per vertex of the view, in view order
  double yaw = 0;                // the piece's yaw in the base frame [rad]
  bool yaw_from_vertices = false;// yaw fixed by matched vertical vertices (else: main plane PCA)
};

struct Candidate {
  int model = -1;
  double main_similarity = 0;
  bool large_enough = true;      // the main plane passes the max_occlusion area test
  double score = 0;              // best consistent hypothesis of the model (0 if none)
  int best_hypothesis = -1;      // index into Detection::hypotheses, -1 if none consistent
};

struct Detection {
  int main_component = -1;          // index into the scene's components
  std::vector<int> adjacent;        // adjacent components (indices), the scene graph
  std::string label;                // best model name, or "unknown"
  int model = -1;                   // index of the best model, -1 for unknown
  double score = 0;
  int best_hypothesis = -1;         // index into hypotheses (-1 for unknown without any)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // centre of the smallest rectangle around the main
                                                       //   plane's footprint (z its height), base frame [m]
  double yaw = 0;                   // [rad]
  bool main_seen = true;            // false: a box whose top was not seen (rule 26):
                                    //   main_component is then the vertical plane it stands on
                                    //   (its front, matched in the best hypothesis), the main
                                    //   vertex is unmatched, and position is the middle of the
                                    //   top inferred behind that plane
  int part_of = -1;                 // recognise(): index of the detection with a larger main plane
                                    //   that matched a vertical plane this one matched too, or
                                    //   one adjacent to this main plane and ending at its height
                                    //   (docs/recognition.md §4.4); the label is then "unknown"
                                    //   (the best hypothesis is kept)
  std::vector<Candidate> candidates;    // models above candidate_threshold, best score first
  std::vector<Hypothesis> hypotheses;   // every model view tried
};

struct Recognition {
  std::vector<Detection> detections;  // one per horizontal component with a candidate, then
                                      //   the boxes whose top was not seen (rule 26)
  double ms = 0;                       // time spent [ms]
};

// The components adjacent to horizontal component `main` (its scene graph, §6): legs under
// it and vertical planes touching its footprint that reach its height.
std::vector<int> adjacent_components(const std::vector<Component>& components, int main,
                                     const RecognitionParams& params);

// Best assignment of the adjacent components to the vertices of one model view, scored with
// Eq. 9 (type and geometry must agree: docs/recognition.md §3).
Hypothesis match_view(const std::vector<Component>& components, int main,
                      const std::vector<int>& adjacent, const std::vector<Model>& models,
                      int model, int view, const RecognitionParams& params);

// The whole §6 procedure on every horizontal component.
Recognition recognise(const std::vector<Component>& components, const std::vector<Model>& models,
                      const RecognitionParams& params);

// Recognition of one given horizontal component against the given models only (every model is
// tried, whatever its main-node similarity).
Detection recognise_main(const std::vector<Component>& components, int main,
                         const std::vector<Model>& models, const RecognitionParams& params,
                         bool apply_threshold = true);

}  // namespace domus
