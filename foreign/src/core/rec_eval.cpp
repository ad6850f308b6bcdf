// Recognition evaluation on simulated scenes (docs/evaluation.md, "Recognition").
#include "domus/rec_eval.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "domus/error.hpp"
#include "eval_json.hpp"

namespace domus::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kClasses = {"dining_table", "chair", "couch", "centre_table", "bed",
                                           "chest_of_drawers"};
const std::vector<double> kOcclusionEdges = {0, 0.1, 0.3, 0.5, 0.7, 1.0001};

bool is_main_kind(PartKind k) { return k == PartKind::top || k == PartKind::seat || k == PartKind::mattress; }

// Yaw symmetry of a class as the models see it: a table's plane has no front (its yaw is the
// short axis of the top turned towards the robot), so its yaw is known modulo 180 deg.
double yaw_period(const std::string& cls) {
  return cls == "dining_table" || cls == "centre_table" ? kPi : 2 * kPi;
}

double yaw_error(double a, double b, double period) {
  double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

}  // namespace

RecognitionSceneEval evaluate_recognition(const Cloud& cloud, const GroundTruth& truth, const SceneResult& result,
                                          const Recognition& rec, const std::vector<Model>& models,
                                          const ExtractionParams& ep) {
  RecognitionSceneEval ev;
  ev.scene = truth.name;
  ev.recognition_ms = rec.ms;
  if (!cloud.has_label() || cloud.label.size() != cloud.size())
    throw Error(ErrorKind::format, "simulated cloud '" + cloud.source + "' has no label field", cloud.source);
  const auto& comps = result.extraction.components;

  // points of each label above the floor cut (what the extraction could use)
  std::map<std::uint32_t, std::size_t> above;
  for (std::size_t i = 0; i < result.base.size(); ++i) {
    const auto& p = result.base.xyz[i];
    if (!Cloud::valid(p) || p.z() < ep.floor_cut_m || p.z() > ep.max_height_m) continue;
    ++above[cloud.label[i]];
  }

  // the pieces and their main parts
  struct Main {
    const InstanceTruth* inst;
    const PartTruth* part;
  };
  std::map<std::uint32_t, Main> mains;  // instance -> main part
  for (const auto& inst : truth.instances) {
    if (inst.instance == 0 || std::find(kClasses.begin(), kClasses.end(), inst.cls) == kClasses.end()) continue;
    for (const auto& p : inst.parts)
      if (is_main_kind(p.kind)) {
        mains[inst.instance] = {&inst, &p};
        break;
      }
  }

  // The label a component's points mostly carry, and its share. Clutter lying on a top (books,
  // boxes, cups) is part of the surface the robot sees but no piece: its points do not vote,
  // and the share is of the other points, unless clutter makes up more than 2/3 of the
  // component (then it is the clutter's, share of all points).
  auto owner = [&](const Component& c) {
    std::map<std::uint32_t, std::size_t> votes;
    std::size_t clutter = 0;
    for (auto i : c.indices) {
      const std::uint32_t l = cloud.label[i];
      ++votes[l];
      if (label_kind(l) == PartKind::clutter) ++clutter;
    }
    const bool mostly_clutter = 3 * clutter > 2 * c.indices.size();
    std::pair<std::uint32_t, std::size_t> best{0, 0};
    for (const auto& v : votes)
      if ((mostly_clutter || label_kind(v.first) != PartKind::clutter) && v.second > best.second) best = v;
    const std::size_t of = mostly_clutter ? c.indices.size() : c.indices.size() - clutter;
    return std::make_pair(best.first, of == 0 ? 0.0 : double(best.second) / double(of));
  };

  // each detection: the label its main component's points mostly carry
  struct Det {
    const Detection* d;
    std::uint32_t label;
    double share;
  };
  std::vector<Det> dets;
  for (const Detection& d : rec.detections) {
    const Component& c = comps.at(static_cast<std::size_t>(d.main_component));
    if (c.indices.empty())
      throw Error(ErrorKind::domain, "evaluate_recognition needs the components' point indices (keep_indices)");
    const auto [label, share] = owner(c);
    dets.push_back(Det{&d, label, share});
  }

  auto part_name = [&](std::uint32_t label) {
    const PartTruth* p = truth.find(label);
    return "#" + std::to_string(label_instance(label)) + "." + (p ? p->name : std::string(to_string(label_kind(label))));
  };
  auto describe = [&](const Detection& d) {
    std::string s = comps[static_cast<std::size_t>(d.main_component)].id + " " + d.label + ", adjacent:";
    for (int a : d.adjacent) {
      const Component& c = comps[static_cast<std::size_t>(a)];
      s += " " + c.id + "=" + part_name(owner(c).first);
    }
    // components of the same piece that are not adjacent
    const auto main_label = owner(comps[static_cast<std::size_t>(d.main_component)]).first;
    std::string others;
    for (std::size_t i = 0; i < comps.size(); ++i) {
      if (int(i) == d.main_component || std::find(d.adjacent.begin(), d.adjacent.end(), int(i)) != d.adjacent.end())
        continue;
      const auto mj = owner(comps[i]);
      if (label_instance(mj.first) == label_instance(main_label))
        others += " " + comps[i].id + "=" + part_name(mj.first);
    }
    if (!others.empty()) s += "; not adjacent:" + others;
    return s;
  };

  // the answer for a piece: the best-scoring detection on its main part, labelled ones first
  std::set<const Detection*> used;
  for (const auto& [instance, m] : mains) {
    PieceOutcome po;
    po.scene = truth.name;
    po.instance = instance;
    po.cls = m.inst->cls;
    po.occlusion = 1.0 - m.part->observed_fraction;
    po.distance_m = m.part->distance_m;
    const auto a = above.find(m.part->label);
    const std::size_t n = a == above.end() ? 0 : a->second;
    po.evaluable = n >= ep.min_horizontal_points && m.part->visible_area_m2 >= ep.min_horizontal_area_m2;
    for (const Component& c : comps)
      if (c.type == ComponentType::horizontal) {
        const auto mj = owner(c);
        if (mj.first == m.part->label && mj.second >= 0.5) po.extracted = true;
      }
    const Det* best = nullptr;
    for (const Det& x : dets) {
      // a detection stands on the piece's main part, or (a box whose top was not seen, rule
      // 26) on another part of the piece
      const bool on_piece = x.d->main_seen ? x.label == m.part->label : label_instance(x.label) == instance;
      if (!on_piece || x.share < 0.5) continue;
      const bool lab = x.d->label != "unknown", blab = best && best->d->label != "unknown";
      if (!best || (lab && !blab) || (lab == blab && x.d->score > best->d->score)) best = &x;
    }
    if (best) {
      used.insert(best->d);
      po.predicted = best->d->label;
      po.score = best->d->score;
      po.detail = describe(*best->d);
      if (po.predicted == po.cls) {
        po.position_err_m = (best->d->position.head<2>() - m.part->center_m.head<2>()).norm();
        const double true_front = m.inst->yaw_deg * kPi / 180.0 + kPi;
        po.yaw_err_deg = yaw_error(best->d->yaw, true_front, yaw_period(po.cls)) * 180.0 / kPi;
        if (best->d->best_hypothesis >= 0)
          po.yaw_from_vertices = best->d->hypotheses[static_cast<std::size_t>(best->d->best_hypothesis)].yaw_from_vertices;
      }
    }
    ev.pieces.push_back(po);
  }

  // the other labelled detections
  for (const Det& x : dets) {
    if (used.count(x.d) || x.d->label == "unknown") continue;
    ExtraDetection e;
    e.scene = truth.name;
    e.predicted = x.d->label;
    e.score = x.d->score;
    e.part = x.share >= 0.5 ? part_name(x.label) : "mixed";
    const std::uint32_t inst = label_instance(x.label);
    const auto m = mains.find(inst);
    if (x.share >= 0.5 && m != mains.end()) {
      e.on = "other part";
      e.instance = inst;
      e.occlusion = 1.0 - m->second.part->observed_fraction;
    } else if (x.share >= 0.5 && label_kind(x.label) == PartKind::mesh) {
      e.on = "mesh";  // the truth does not know what the mesh is: judged neither way
      e.instance = inst;
    } else {
      e.on = "background";
    }
    ev.extras.push_back(e);
  }
  (void)models;
  return ev;
}

RecognitionSummary summarise_recognition(const std::vector<RecognitionSceneEval>& scenes, double max_occlusion) {
  RecognitionSummary s;
  s.max_occlusion = max_occlusion;
  s.classes = kClasses;
  for (const auto& e : scenes)
    for (const auto& p : e.pieces)
      if (std::find(s.classes.begin(), s.classes.end(), p.cls) == s.classes.end()) s.classes.push_back(p.cls);
  s.columns = s.classes;
  s.columns.push_back("unknown");
  s.columns.push_back("missed");
  s.rows = s.classes;
  for (const char* on : {"other part", "background", "mesh"}) s.rows.push_back(on);
  s.confusion.assign(s.rows.size(), std::vector<std::size_t>(s.columns.size(), 0));
  auto col = [&](const std::string& name) {
    const auto it = std::find(s.columns.begin(), s.columns.end(), name);
    if (it != s.columns.end()) return std::size_t(it - s.columns.begin());
    s.columns.insert(s.columns.end() - 2, name);  // a class only a model of --models knows
    for (auto& r : s.confusion) r.insert(r.end() - 2, 0);
    return s.columns.size() - 3;
  };
  auto row = [&](const std::string& name) {
    return std::size_t(std::find(s.rows.begin(), s.rows.end(), name) - s.rows.begin());
  };

  std::vector<double> proc, recms, pos, yaw;
  std::map<std::string, std::vector<double>> pos_c, yaw_c;
  std::size_t from_vertices = 0;
  for (const auto& b : std::vector<double>(kOcclusionEdges.begin(), kOcclusionEdges.end() - 1)) {
    OcclusionBin bin;
    bin.lo = b;
    s.by_occlusion.push_back(bin);
  }
  for (std::size_t i = 0; i < s.by_occlusion.size(); ++i) s.by_occlusion[i].hi = std::min(kOcclusionEdges[i + 1], 1.0);

  for (const auto& e : scenes) {
    ++s.scenes;
    if (e.failed) {
      ++s.failed;
      continue;
    }
    proc.push_back(e.process_ms);
    recms.push_back(e.recognition_ms);
    for (const auto& p : e.pieces) {
      if (!p.evaluable) continue;
      for (std::size_t i = 0; i < s.by_occlusion.size(); ++i)
        if (p.occlusion >= kOcclusionEdges[i] && p.occlusion < kOcclusionEdges[i + 1]) {
          ++s.by_occlusion[i].pieces;
          if (p.predicted == p.cls) ++s.by_occlusion[i].correct;
        }
      if (p.occlusion > max_occlusion) continue;
      ++s.pieces;
      ++s.confusion[row(p.cls)][col(p.predicted)];
      if (p.predicted == p.cls) {
        ++s.correct;
        pos.push_back(p.position_err_m);
        yaw.push_back(p.yaw_err_deg);
        pos_c[p.cls].push_back(p.position_err_m);
        yaw_c[p.cls].push_back(p.yaw_err_deg);
        if (p.yaw_from_vertices) ++from_vertices;
      }
    }
    // a labelled detection on a piece's main part that is not evaluable (too few points) or
    // too hidden counts neither way; on another part of a counted piece, or on the
    // background, it is a false positive; on a mesh it is listed (row "mesh") and judged
    // neither way
    for (const auto& x : e.extras) {
      if (x.on == "other part" && x.occlusion > max_occlusion) continue;
      ++s.confusion[row(x.on)][col(x.predicted)];
    }
  }
  for (auto& b : s.by_occlusion)
    b.accuracy = b.pieces ? double(b.correct) / double(b.pieces) : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t c = 0; c < s.columns.size() - 2; ++c) {
    ClassScores cs;
    cs.cls = s.columns[c];
    for (std::size_t r = 0; r < s.rows.size(); ++r)
      if (s.rows[r] != "mesh") cs.predicted += s.confusion[r][c];
    const std::size_t r = row(cs.cls);
    if (r < s.classes.size()) {  // a class of the truth (rows: classes first)
      for (std::size_t k = 0; k < s.columns.size(); ++k) cs.truth += s.confusion[r][k];
      cs.correct = s.confusion[r][c];
    }
    const double undefined = std::numeric_limits<double>::quiet_NaN();
    cs.precision = cs.predicted ? double(cs.correct) / double(cs.predicted) : undefined;
    cs.recall = cs.truth ? double(cs.correct) / double(cs.truth) : undefined;
    if (!cs.predicted && !cs.truth) cs.f1 = undefined;  // nothing to score
    else if (!cs.predicted || !cs.truth || cs.correct == 0) cs.f1 = 0;
    else cs.f1 = 2 * cs.precision * cs.recall / (cs.precision + cs.recall);
    cs.position_err_m = stat(pos_c[cs.cls]);
    cs.yaw_err_deg = stat(yaw_c[cs.cls]);
    s.per_class.push_back(cs);
  }
  s.position_err_m = stat(pos);
  s.yaw_err_deg = stat(yaw);
  s.yaw_from_vertices_share = s.correct ? double(from_vertices) / double(s.correct) : 0;
  s.process_ms_median = stat(proc).median;
  s.recognition_ms_median = stat(recms).median;
  return s;
}

std::string to_json(const RecognitionSummary& s, int indent) {
  using nlohmann::json;
  // the accuracy of no piece is null (docs/evaluation.md), not 0; so are errors of nothing counted
  const auto st = detail::stat_json;
  json j{{"max_occlusion", s.max_occlusion}, {"scenes", s.scenes},   {"failed", s.failed},
         {"pieces", s.pieces},               {"correct", s.correct},
         {"accuracy", s.pieces ? json(double(s.correct) / double(s.pieces)) : json(nullptr)}};
  j["columns"] = s.columns;
  json rows = json::object();
  for (std::size_t r = 0; r < s.confusion.size(); ++r) {
    json row = json::object();
    for (std::size_t c = 0; c < s.columns.size(); ++c) row[s.columns[c]] = s.confusion[r][c];
    rows[s.rows[r]] = row;
  }
  j["confusion"] = rows;
  json pc = json::object();
  for (const auto& c : s.per_class)
    pc[c.cls] = {{"truth", c.truth},         {"predicted", c.predicted},   {"correct", c.correct},
                 {"precision", c.precision}, {"recall", c.recall},         {"f1", c.f1},
                 {"position_err_m", st(c.position_err_m)}, {"yaw_err_deg", st(c.yaw_err_deg)}};
  j["per_class"] = pc;
  j["position_err_m"] = st(s.position_err_m);
  j["yaw_err_deg"] = st(s.yaw_err_deg);
  j["yaw_from_vertices_share"] = s.yaw_from_vertices_share;
  json bins = json::array();
  for (const auto& b : s.by_occlusion)
    bins.push_back({{"lo", b.lo}, {"hi", b.hi}, {"pieces", b.pieces}, {"correct", b.correct}, {"accuracy", b.accuracy}});
  j["by_occlusion"] = bins;
  j["process_ms_median"] = s.process_ms_median;
  j["recognition_ms_median"] = s.recognition_ms_median;
  return j.dump(indent);
}

}  // namespace domus::sim
