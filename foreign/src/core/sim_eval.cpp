// Extraction evaluation on simulated scenes (docs/evaluation.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "domus/error.hpp"
#include "domus/sim_eval.hpp"
#include "eval_json.hpp"

namespace domus::sim {
namespace {

// A share with nothing to count (no component, no detectable part of a type; an empty bin):
// NaN, null in JSON, n/a in `domus eval-extract`, rather than a 0 that reads as a failure.
const double kUndefined = std::numeric_limits<double>::quiet_NaN();

// May a component of `type` lying on a part of `kind` be called correct? A part's expected
// type always; also the other faces real parts have: the top of a couch arm or backrest and
// of a headboard is a horizontal plane, the side of a mattress or of a couch cushion a
// vertical one.
bool allowed(const std::string& type, PartKind kind) {
  if (type == expected_component_type(kind)) return true;
  switch (kind) {
    case PartKind::arm: case PartKind::backrest: case PartKind::headboard: case PartKind::footboard:
      return type == "horizontal";
    case PartKind::mattress: case PartKind::seat: return type == "vertical";
    default: return false;
  }
}

const std::vector<double> kDistanceEdges = {0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 6.0};
const std::vector<double> kOcclusionEdges = {0, 0.1, 0.3, 0.5, 0.7, 1.0001};

std::vector<Bin> bins(const std::vector<const PartOutcome*>& parts, const std::vector<double>& edges, bool distance) {
  std::vector<Bin> out;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    Bin bin;
    bin.lo = edges[b];
    bin.hi = edges[b + 1];
    std::vector<double> err, aerr;
    for (const auto* p : parts) {
      const double x = distance ? p->distance_m : p->occlusion;
      if (x < bin.lo || x >= bin.hi) continue;
      ++bin.detectable;
      if (p->found) {
        ++bin.found;
        err.push_back(std::abs(p->found_height_m - p->true_height_m));
        if (p->true_area_m2 > 0) aerr.push_back(std::abs(p->found_area_m2 - p->true_area_m2) / p->true_area_m2);
      }
    }
    bin.recall = bin.detectable ? double(bin.found) / double(bin.detectable) : kUndefined;
    bin.height_err_m = stat(err);
    bin.area_rel_err = stat(aerr);
    out.push_back(bin);
  }
  return out;
}

}  // namespace

Stat stat(std::vector<double> v) {
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double x = f * double(v.size() - 1);
    const std::size_t i = std::size_t(std::floor(x));
    const double r = x - double(i);
    return i + 1 < v.size() ? v[i] * (1 - r) + v[i + 1] * r : v[i];
  };
  s.median = q(0.5);
  s.p90 = q(0.9);
  return s;
}

SceneEvaluation evaluate_scene(const Cloud& cloud, const GroundTruth& truth, const PipelineOptions& options,
                               const EvalParams& params) {
  SceneEvaluation ev;
  ev.scene = truth.name;
  if (!cloud.has_label() || cloud.label.size() != cloud.size())
    throw Error(ErrorKind::format, "simulated cloud '" + cloud.source + "' has no label field", cloud.source);
  SceneResult r;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    r = process(cloud, options);
  } catch (const Error& e) {
    ev.failed = true;
    ev.error = e.what();
    ev.levelling = options.transform ? "given" : "estimated";
  }
  ev.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const ExtractionParams ep = effective_params(cloud, options.extraction);

  // per label: points above the floor cut and their z range (base frame)
  struct Acc { std::size_t n = 0; double zmin = 1e9, zmax = -1e9; };
  std::map<std::uint32_t, Acc> acc;
  if (!ev.failed) {
    ev.levelling = r.levelling.method;
    for (std::size_t i = 0; i < r.base.size(); ++i) {
      const auto& p = r.base.xyz[i];
      if (!Cloud::valid(p) || p.z() < ep.floor_cut_m || p.z() > ep.max_height_m) continue;
      auto& a = acc[cloud.label[i]];
      ++a.n;
      a.zmin = std::min(a.zmin, double(p.z()));
      a.zmax = std::max(a.zmax, double(p.z()));
    }
  }

  // components -> majority labels, largest first so that the first on a part is the match
  std::vector<std::size_t> order(ev.failed ? 0 : r.extraction.components.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.extraction.components[a].points > r.extraction.components[b].points;
  });
  std::map<std::pair<std::uint32_t, std::string>, const Component*> match;  // (label, type) -> component
  for (std::size_t k : order) {
    const Component& c = r.extraction.components[k];
    ComponentOutcome co;
    co.scene = truth.name;
    co.id = c.id;
    co.type = to_string(c.type);
    std::map<std::uint32_t, std::size_t> votes;
    for (auto i : c.indices) ++votes[cloud.label[i]];
    for (const auto& [l, n] : votes)
      if (n > co.share) {
        co.label = l;
        co.share = double(n);
      }
    co.share = c.indices.empty() ? 0 : co.share / double(c.indices.size());
    const PartKind kind = label_kind(co.label);
    if (co.share < params.min_share) co.verdict = "mixed";
    else if (kind == PartKind::floor) co.verdict = "floor";
    else if (kind == PartKind::clutter || kind == PartKind::mesh) co.verdict = "clutter";
    else if (!allowed(co.type, kind)) co.verdict = "wrong_type";
    else if (match.count({co.label, co.type})) co.verdict = "duplicate";
    else {
      co.verdict = "correct";
      match[{co.label, co.type}] = &c;
    }
    ev.components.push_back(co);
  }

  for (const auto& inst : truth.instances) {
    if (inst.instance == 0) continue;  // the room: floor and walls are not furniture parts
    for (const auto& p : inst.parts) {
      if (p.expected_type.empty()) continue;
      PartOutcome po;
      po.scene = truth.name;
      po.label = p.label;
      po.cls = inst.cls;
      po.kind = to_string(p.kind);
      po.type = p.expected_type;
      po.true_height_m = p.height_m;
      po.true_area_m2 = p.visible_area_m2;
      po.distance_m = p.distance_m;
      po.occlusion = p.occluded_fraction;
      const auto a = acc.find(p.label);
      const Acc pa = a == acc.end() ? Acc{} : a->second;
      po.points_above_cut = pa.n;
      const double span = pa.n ? pa.zmax - pa.zmin : 0;
      if (po.type == "horizontal")
        po.detectable = pa.n >= ep.min_horizontal_points && p.visible_area_m2 >= ep.min_horizontal_area_m2;
      else if (po.type == "vertical")
        po.detectable = pa.n >= ep.min_vertical_points && p.visible_area_m2 >= ep.min_vertical_area_m2 &&
                        span >= ep.min_vertical_span_m;
      else
        po.detectable = pa.n >= ep.min_leg_points && span >= ep.leg_min_length_m;
      const auto m = match.find({p.label, p.expected_type});
      if (m != match.end()) {
        po.found = true;
        po.found_height_m = m->second->height;
        po.found_area_m2 = m->second->area;
      }
      ev.parts.push_back(po);
    }
  }
  return ev;
}

EvalSummary summarise(const std::vector<SceneEvaluation>& scenes, const std::string& levelling) {
  EvalSummary s;
  s.levelling = levelling;
  std::vector<double> ms;
  for (const auto& e : scenes) {
    ++s.scenes;
    if (e.failed) ++s.failed;
    else ms.push_back(e.ms);
  }
  s.ms_median = stat(ms).median;
  for (const std::string type : {"horizontal", "vertical", "leg"}) {
    TypeSummary t;
    t.type = type;
    std::vector<const PartOutcome*> det;
    std::vector<double> herr, aerr;
    for (const auto& e : scenes) {
      for (const auto& c : e.components) {
        if (c.type != type) continue;
        ++t.components;
        if (c.verdict == "correct") ++t.correct;
        else if (c.verdict == "duplicate") ++t.duplicate;
        else if (c.verdict == "floor") ++t.floor;
        else if (c.verdict == "wrong_type") ++t.wrong_type;
        else if (c.verdict == "mixed") ++t.mixed;
        else if (c.verdict == "clutter") ++t.clutter;
        const PartKind ck = label_kind(c.label);
        const bool room = c.verdict != "mixed" && (ck == PartKind::floor || ck == PartKind::wall);
        if (c.verdict != "clutter" && room) ++t.on_room;
        if (c.verdict == "correct" && !room) ++t.correct_on_furniture;
        if (c.verdict != "correct" && c.verdict != "clutter")
          ++t.errors[c.verdict + " on " + (c.verdict == "mixed" ? std::string("-") : to_string(label_kind(c.label)))];
      }
      for (const auto& p : e.parts) {
        if (p.type != type || !p.detectable) continue;
        det.push_back(&p);
        ++t.detectable;
        auto& k = s.recall_by_kind[p.cls + "." + p.kind];
        ++k.second;
        if (p.found) {
          ++t.found;
          ++k.first;
          herr.push_back(std::abs(p.found_height_m - p.true_height_m));
          if (p.true_area_m2 > 0) aerr.push_back(std::abs(p.found_area_m2 - p.true_area_m2) / p.true_area_m2);
        }
      }
    }
    const std::size_t counted = t.components - t.clutter;
    t.precision = counted ? double(t.correct) / double(counted) : kUndefined;
    t.purity = counted ? double(t.correct + t.duplicate) / double(counted) : kUndefined;
    t.recall = t.detectable ? double(t.found) / double(t.detectable) : kUndefined;
    const std::size_t furniture = counted - t.on_room;
    t.precision_furniture = furniture ? double(t.correct_on_furniture) / double(furniture) : kUndefined;
    t.height_err_m = stat(herr);
    t.area_rel_err = stat(aerr);
    t.by_distance = bins(det, kDistanceEdges, true);
    t.by_occlusion = bins(det, kOcclusionEdges, false);
    s.types.push_back(t);
  }
  return s;
}

std::string to_json(const EvalSummary& s, int indent) {
  using nlohmann::json;
  const auto st = detail::stat_json;
  auto bs = [&](const std::vector<Bin>& v) {
    json a = json::array();
    for (const auto& b : v)
      a.push_back({{"lo", b.lo}, {"hi", std::min(b.hi, 1e9)}, {"detectable", b.detectable}, {"found", b.found},
                   {"recall", b.recall}, {"height_err_m", st(b.height_err_m)},
                   {"area_rel_err", st(b.area_rel_err)}});
    return a;
  };
  json j{{"levelling", s.levelling}, {"scenes", s.scenes}, {"failed", s.failed}, {"process_ms_median", s.ms_median}};
  j["types"] = json::object();
  for (const auto& t : s.types)
    j["types"][t.type] = {{"components", t.components}, {"correct", t.correct}, {"duplicate", t.duplicate},
                          {"floor", t.floor}, {"wrong_type", t.wrong_type}, {"mixed", t.mixed},
                          {"clutter", t.clutter}, {"detectable", t.detectable}, {"found", t.found},
                          {"precision", t.precision}, {"purity", t.purity},
                          {"on_room", t.on_room}, {"correct_on_furniture", t.correct_on_furniture},
                          {"precision_furniture", t.precision_furniture}, {"recall", t.recall}, {"height_err_m", st(t.height_err_m)},
                          {"area_rel_err", st(t.area_rel_err)}, {"by_distance_m", bs(t.by_distance)},
                          {"by_occlusion", bs(t.by_occlusion)}, {"errors", t.errors}};
  j["recall_by_part"] = json::object();
  for (const auto& [k, v] : s.recall_by_kind)
    j["recall_by_part"][k] = {{"found", v.first}, {"detectable", v.second},
                              {"recall", v.second ? double(v.first) / double(v.second) : kUndefined}};
  return j.dump(indent);
}

}  // namespace domus::sim
