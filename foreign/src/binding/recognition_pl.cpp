// SWI-Prolog binding of similarity and recognition (domus/similarity.hpp,
// domus/recognition.hpp), used by prolog/domus_recognise.pl. Kept apart from domus_pl.cpp
// (the extraction binding); the term helpers both need are in pl_terms.hpp. SWI-cpp2.h is
// included LAST (it defines A1..A10).
//
// Foreign predicates (module domus, internal):
//   '$domus_rec_similarity'(+Type, +Features, +Component, +Method, -S, -Terms)
//       Features = [H, HEps, D, DEps, A, AEps] of a model vertex; Component a component/3
//       term; Method graph_paper or earlier_paper; Terms = [T1, T2, T3] (see ComponentScore).
//   '$domus_rec_recognise'(+Components, +ModelsJSON, +Pairs, +Main, -Detections)
//       Main = -1 (every horizontal, with the candidate threshold) or the index of one
//       component (every model tried). Detections: see put_detection().
// Every body runs inside guard(): domus::Error -> error(domain_error(...)) etc., never a C++
// exception into Prolog.
#include <cmath>
#include <cstring>
#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "domus/component.hpp"
#include "domus/error.hpp"
#include "domus/model.hpp"
#include "domus/recognition.hpp"
#include "domus/similarity.hpp"

#define PROLOG_MODULE "domus"
#include <SWI-cpp2.h>  // LAST

#include "pl_terms.hpp"

namespace {

using domus::pl::check;
using domus::pl::functor;
using domus::pl::new_ref;
using domus::pl::put_atom;
using domus::pl::put_string;

[[noreturn]] void throw_error(term_t formal, term_t pred, const std::string& message) {
  const term_t msg = new_ref();
  put_string(msg, message);
  const term_t ctx = new_ref();
  check(PL_cons_functor(ctx, functor("context", 2), pred, msg));
  const term_t ex = new_ref();
  check(PL_cons_functor(ex, functor("error", 2), formal, ctx));
  throw PlException(PlTerm_term_t(ex));
}

[[noreturn]] void throw_formal2(const char* name, const std::string& a1, term_t culprit, term_t pred,
                                const std::string& message) {
  const term_t a = PL_new_term_refs(2);
  if (!a) throw PlFail();
  put_atom(a, a1);
  check(PL_put_term(a + 1, culprit));
  const term_t formal = new_ref();
  check(PL_cons_functor(formal, functor(name, 2), a, a + 1));
  throw_error(formal, pred, message);
}

term_t pred_indicator(const char* name, int arity) {
  const term_t t = new_ref();
  check(PL_unify_term(t, PL_FUNCTOR_CHARS, "/", 2, PL_CHARS, name, PL_INT, arity));
  return t;
}

template <class F>
foreign_t guard(term_t pred, term_t subject, F&& f) {
  try {
    return f();
  } catch (const PlFail&) {
    throw;
  } catch (const PlException&) {
    throw;
  } catch (const domus::Error& e) {
    const std::string what = e.culprit().empty() ? std::string("domus_recognition") : e.culprit();
    throw_formal2("domain_error", what, subject, pred, e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    const term_t formal = new_ref();
    check(PL_put_atom_chars(formal, "system_error"));
    throw_error(formal, pred, std::string("domus: unexpected C++ exception: ") + e.what());
  }
}

std::string atom_text(term_t t, term_t pred, const char* what) {
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s, CVT_ATOM | CVT_STRING | REP_UTF8 | BUF_STACK))
    throw_formal2("type_error", "atom", t, pred, std::string(what) + " must be an atom");
  return std::string(s, len);
}

// The atom true or false (anything else: type_error(bool, T), as must_be(boolean, T) gives).
bool get_bool(term_t t, term_t pred, const char* what) {
  char* s = nullptr;
  if (PL_get_atom_chars(t, &s)) {
    if (std::strcmp(s, "true") == 0) return true;
    if (std::strcmp(s, "false") == 0) return false;
  }
  throw_formal2("type_error", "bool", t, pred, std::string(what) + " is true or false");
}

double get_number(term_t t, term_t pred, const char* what) {
  double d = 0;
  if (!PL_get_float(t, &d)) throw_formal2("type_error", "float", t, pred, std::string(what) + " must be a number");
  // a number, but NaN or an infinity: the right type, outside every domain
  if (!std::isfinite(d)) throw_formal2("domain_error", what, t, pred, std::string(what) + " must be a finite number");
  return d;
}

std::vector<term_t> list_items(term_t list, term_t pred, const char* what) {
  std::vector<term_t> out;
  const term_t tail = PL_copy_term_ref(list);
  for (;;) {
    const term_t head = new_ref();
    if (!PL_get_list(tail, head, tail)) break;
    out.push_back(head);
  }
  if (!PL_get_nil(tail)) throw_formal2("type_error", "list", list, pred, std::string(what) + " must be a list");
  return out;
}

// X-Y
Eigen::Vector2d get_pair(term_t t, term_t pred) {
  const term_t a = new_ref(), b = new_ref();
  if (!PL_is_functor(t, functor("-", 2)) || !PL_get_arg(1, t, a) || !PL_get_arg(2, t, b))
    throw_formal2("type_error", "pair", t, pred, "expected X-Y");
  return {get_number(a, pred, "a coordinate"), get_number(b, pred, "a coordinate")};
}

// component(Id, Type, Props) -> domus::Component (height, height_dev, area, center required).
domus::Component get_component(term_t t, term_t pred) {
  domus::Component c;
  const term_t id = new_ref(), type = new_ref(), props = new_ref();
  if (!PL_is_functor(t, functor("component", 3)) || !PL_get_arg(1, t, id) || !PL_get_arg(2, t, type) ||
      !PL_get_arg(3, t, props))
    throw_formal2("type_error", "domus_component", t, pred, "expected component(Id, Type, Properties)");
  c.id = atom_text(id, pred, "a component id");
  const std::string ty = atom_text(type, pred, "a component type");
  if (ty == "horizontal") c.type = domus::ComponentType::horizontal;
  else if (ty == "vertical") c.type = domus::ComponentType::vertical;
  else if (ty == "leg") c.type = domus::ComponentType::leg;
  else throw_formal2("domain_error", "domus_component_type", type, pred, "a component type is horizontal, vertical or leg");
  bool h = false, d = false, a = false, ctr = false, zmin = false, zmax = false;
  // Every property is checked: a hand-written component with a misspelt or malformed property
  // would otherwise be recognised with the property's default, silently.
  auto non_negative = [&](term_t v, const char* what) {
    const double x = get_number(v, pred, what);
    if (x < 0) throw_formal2("domain_error", what, v, pred, std::string(what) + " must be >= 0");
    return x;
  };
  for (term_t p : list_items(props, pred, "component properties")) {
    atom_t name = 0;
    size_t arity = 0;
    if (!PL_get_name_arity(p, &name, &arity) || arity != 1)
      throw_formal2("type_error", "domus_component_property", p, pred, "a component property is Name(Value)");
    const term_t v = new_ref();
    check(PL_get_arg(1, p, v));
    const char* n = PL_atom_chars(name);
    const std::string key = n ? n : "";
    if (key == "height") { c.height = get_number(v, pred, "height"); h = true; }
    else if (key == "height_dev") { c.height_dev = non_negative(v, "height_dev"); d = true; }
    else if (key == "area") { c.area = non_negative(v, "area"); a = true; }
    else if (key == "z_min") { c.z_min = get_number(v, pred, "z_min"); zmin = true; }
    else if (key == "z_max") { c.z_max = get_number(v, pred, "z_max"); zmax = true; }
    else if (key == "points") {
      int64_t np = 0;
      if (!PL_is_integer(v)) throw_formal2("type_error", "integer", v, pred, "points is a count of points");
      if (!PL_get_int64(v, &np) || np < 0) throw_formal2("domain_error", "points", v, pred, "points must be >= 0");
      c.points = static_cast<std::size_t>(np);
    } else if (key == "center") {
      const term_t x = new_ref(), y = new_ref(), z = new_ref();
      if (!PL_is_functor(v, functor("point", 3)) || !PL_get_arg(1, v, x) || !PL_get_arg(2, v, y) || !PL_get_arg(3, v, z))
        throw_formal2("type_error", "point", v, pred, "center(point(X, Y, Z))");
      c.center = {get_number(x, pred, "center"), get_number(y, pred, "center"), get_number(z, pred, "center")};
      ctr = true;
    } else if (key == "footprint") {
      // fewer than 3 vertices is a degenerate hull (points on a line), as extract gives too
      for (term_t q : list_items(v, pred, "footprint")) c.footprint.push_back(get_pair(q, pred));
    } else if (key == "normal_xy") {
      c.normal_xy = get_pair(v, pred);
    } else if (key == "top_cut") {
      c.top_cut = get_bool(v, pred, "top_cut");
    } else if (key == "top_hidden") {
      c.top_hidden = get_bool(v, pred, "top_hidden");
    } else if (key == "pca_vectors") {
      const auto rows = list_items(v, pred, "pca_vectors");
      if (rows.size() != 3) throw_formal2("domain_error", "pca_vectors", v, pred, "pca_vectors holds three [X,Y,Z] lists");
      for (std::size_t i = 0; i < 3; ++i) {
        const auto cols = list_items(rows[i], pred, "pca_vectors");
        if (cols.size() != 3) throw_formal2("domain_error", "pca_vectors", v, pred, "pca_vectors holds three [X,Y,Z] lists");
        for (std::size_t j = 0; j < 3; ++j) c.pca_vectors(static_cast<int>(i), static_cast<int>(j)) = get_number(cols[j], pred, "pca_vectors");
      }
    } else if (key == "pca_values") {
      const auto vals = list_items(v, pred, "pca_values");
      if (vals.size() != 3) throw_formal2("domain_error", "pca_values", v, pred, "pca_values holds three numbers");
      for (std::size_t i = 0; i < 3; ++i) c.pca_values(static_cast<int>(i)) = non_negative(vals[i], "pca_values");
    } else if (key == "indices") {
      // the cloud indices of extract's indices(true): not used by recognition
    } else {
      throw_formal2("domain_error", "domus_component_property", p, pred,
                    "unknown component property (see domus_component_property/2)");
    }
  }
  if (!h || !d || !a || !ctr)
    throw_formal2("domain_error", "domus_component", t, pred, "a component needs height, height_dev, area and center");
  if (!zmin) c.z_min = c.height - 2 * c.height_dev;
  if (!zmax) c.z_max = c.height + 2 * c.height_dev;
  if (c.z_min > c.z_max) throw_formal2("domain_error", "domus_component", t, pred, "z_min must be <= z_max");
  return c;
}

void put_float(term_t t, double v) { check(PL_put_float(t, v)); }

// list = reverse-built from items (items given in order)
void put_list(term_t list, const std::vector<term_t>& items) {
  check(PL_put_nil(list));
  for (std::size_t i = items.size(); i-- > 0;) check(PL_cons_list(list, items[i], list));
}

term_t make_float(double v) { const term_t t = new_ref(); put_float(t, v); return t; }
term_t make_int(long v) { const term_t t = new_ref(); check(PL_put_int64(t, v)); return t; }
term_t make_atom(const std::string& s) { const term_t t = new_ref(); put_atom(t, s); return t; }

term_t make_compound(const char* name, const std::vector<term_t>& args) {
  const term_t a = PL_new_term_refs(static_cast<int>(args.size()));
  if (!a) throw PlFail();
  for (std::size_t i = 0; i < args.size(); ++i) check(PL_put_term(a + static_cast<term_t>(i), args[i]));
  const term_t t = new_ref();
  check(PL_cons_functor_v(t, functor(name, args.size()), a));
  return t;
}

term_t make_list(const std::vector<term_t>& items) { const term_t t = new_ref(); put_list(t, items); return t; }

// match(Vertex, ComponentId or none, Similarity, Weight)
term_t put_matches(const domus::Hypothesis& h, const domus::Model& m, const std::vector<domus::Component>& comps) {
  std::vector<term_t> items;
  for (const domus::VertexMatch& vm : h.matches) {
    items.push_back(make_compound("match", {make_atom(m.vertices[static_cast<std::size_t>(vm.vertex)].name),
                                            make_atom(vm.component >= 0 ? comps[static_cast<std::size_t>(vm.component)].id : "none"),
                                            make_float(vm.similarity), make_float(vm.weight)}));
  }
  return make_list(items);
}

// detection(MainId, Label, Score, View, point(X,Y,Z), Yaw, AdjacentIds,
//           [candidate(Class, MainSim, Score)], [hypothesis(Class, View, MainSim, Score,
//           Consistent, Reason, Matches, Yaw, YawFrom)], BestMatches, PartOf, MainSeen)
// PartOf: the index of the detection this one is part of (docs/recognition.md §4.4), or -1.
// MainSeen: false for a box whose top was not seen (rule 26, §4.6), else true.
term_t put_detection(const domus::Detection& d, const std::vector<domus::Model>& models,
                     const std::vector<domus::Component>& comps) {
  std::vector<term_t> adj;
  for (int a : d.adjacent) adj.push_back(make_atom(comps[static_cast<std::size_t>(a)].id));
  std::vector<term_t> cands;
  for (const domus::Candidate& c : d.candidates)
    cands.push_back(make_compound("candidate", {make_atom(models[static_cast<std::size_t>(c.model)].name),
                                                make_float(c.main_similarity), make_float(c.score)}));
  std::vector<term_t> hyps;
  for (const domus::Hypothesis& h : d.hypotheses) {
    const domus::Model& m = models[static_cast<std::size_t>(h.model)];
    const term_t reason = new_ref();
    put_string(reason, h.reason);
    hyps.push_back(make_compound("hypothesis", {make_atom(m.name), make_atom(m.views[static_cast<std::size_t>(h.view)].name),
                                                make_float(h.main_similarity), make_float(h.score),
                                                make_atom(h.consistent ? "true" : "false"), reason,
                                                put_matches(h, m, comps), make_float(h.yaw),
                                                make_atom(h.yaw_from_vertices ? "vertices" : "main_plane")}));
  }
  std::string view = "none";
  term_t best_matches = make_list({});
  if (d.best_hypothesis >= 0) {
    const domus::Hypothesis& h = d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)];
    view = models[static_cast<std::size_t>(h.model)].views[static_cast<std::size_t>(h.view)].name;
    best_matches = put_matches(h, models[static_cast<std::size_t>(h.model)], comps);
  }
  const term_t pos = make_compound("point", {make_float(d.position.x()), make_float(d.position.y()), make_float(d.position.z())});
  return make_compound("detection", {make_atom(comps[static_cast<std::size_t>(d.main_component)].id), make_atom(d.label),
                                     make_float(d.score), make_atom(view), pos, make_float(d.yaw), make_list(adj),
                                     make_list(cands), make_list(hyps), best_matches, make_int(d.part_of),
                                     make_atom(d.main_seen ? "true" : "false")});
}

void set_param(domus::RecognitionParams& p, const std::string& name, term_t v, term_t pred) {
  auto num = [&]() { return get_number(v, pred, name.c_str()); };
  if (name == "candidate_threshold") p.candidate_threshold = num();
  else if (name == "min_score") p.min_score = num();
  else if (name == "max_occlusion") p.max_occlusion = num();
  else if (name == "touch_distance") p.touch_distance_m = num();
  else if (name == "leg_margin") p.leg_margin_m = num();
  else if (name == "level_tolerance") p.level_tolerance_m = num();
  else if (name == "reach") p.reach_m = num();
  else if (name == "yaw_tolerance") p.yaw_tolerance_deg = num();
  else if (name == "view_slack") p.view_slack_m = num();
  else if (name == "unseen_face_min_angle") p.unseen_face_min_angle_deg = num();
  else if (name == "min_match_similarity") p.min_match_similarity = num();
  else if (name == "upright_max_rise") p.upright_max_rise_m = num();
  else if (name == "strip_max_width") p.strip_max_width_m = num();
  else if (name == "strip_min_aspect") p.strip_min_aspect = num();
  else if (name == "closed_panel_min_cover") p.closed_panel_min_cover = num();
  else if (name == "closed_panel_min_length") p.closed_panel_min_length_m = num();
  else if (name == "main_height_margin") p.main_height_margin_m = num();
  else if (name == "box_clutter_max_width") p.box_clutter_max_width_m = num();
  else if (name == "band_min_aspect") p.band_min_aspect = num();
  else if (name == "clutter_min_rise") p.clutter_min_rise_m = num();
  else if (name == "clutter_max_rise") p.clutter_max_rise_m = num();
  else if (name == "clutter_min_area_ratio") p.clutter_min_area_ratio = num();
  else if (name == "rising_side_min_length") p.rising_side_min_length_m = num();
  else if (name == "raised_top_min_width") p.raised_top_min_width_m = num();
  else if (name == "max_area_excess") p.max_area_excess = num();
  else if (name == "shelf_margin") p.shelf_margin_m = num();
  else if (name == "corner_leg_margin") p.corner_leg_margin_m = num();
  else if (name == "sensor_height") p.sensor_height_m = num();
  else if (name == "unseen_top_min_similarity") p.unseen_top_min_similarity = num();
  else if (name == "unseen_top_max_depression") p.unseen_top_max_depression_deg = num();
  else if (name == "vertex_top_margin") p.vertex_top_margin_m = num();
  else if (name == "front_side_min_aspect") p.front_side_min_aspect = num();
  else if (name == "front_side_min_fill") p.front_side_min_fill = num();
  else if (name == "height_range") p.similarity.height_range_m = num();
  else if (name == "yaw_from_normal" || name == "bulk_top" || name == "own_rising_planes") {
    (name == "bulk_top" ? p.bulk_top : name == "own_rising_planes" ? p.own_rising_planes : p.yaw_from_normal) =
        get_bool(v, pred, name.c_str());
  }
  else if (name == "method") {
    const std::string m = atom_text(v, pred, "method");
    if (m == "graph_paper") p.similarity.method = domus::SimilarityMethod::graph_paper;
    else if (m == "earlier_paper") p.similarity.method = domus::SimilarityMethod::earlier_paper;
    else throw_formal2("domain_error", "method", v, pred, "method is graph_paper or earlier_paper");
  } else {
    throw_formal2("domain_error", "domus_recognise_option", v, pred, "unknown recognition option " + name);
  }
}

}  // namespace

// '$domus_rec_similarity'(+Type, +Features, +Component, +Method, -S, -Terms)
NAMED_PREDICATE("$domus_rec_similarity", domus_rec_similarity, 6) {
  const term_t pred = pred_indicator("domus_component_similarity", 4);
  return guard(pred, A3.C_, [&]() -> foreign_t {
    domus::ModelVertex v;
    const std::string ty = atom_text(A1.C_, pred, "a component type");
    if (ty == "horizontal") v.type = domus::ComponentType::horizontal;
    else if (ty == "vertical") v.type = domus::ComponentType::vertical;
    else if (ty == "leg") v.type = domus::ComponentType::leg;
    else throw_formal2("domain_error", "domus_component_type", A1.C_, pred, "horizontal, vertical or leg");
    const auto f = list_items(A2.C_, pred, "features");
    if (f.size() != 6) throw_formal2("domain_error", "domus_features", A2.C_, pred, "six numbers expected");
    v.height = {get_number(f[0], pred, "height"), get_number(f[1], pred, "epsilon")};
    v.height_dev = {get_number(f[2], pred, "height_dev"), get_number(f[3], pred, "epsilon")};
    v.area = {get_number(f[4], pred, "area"), get_number(f[5], pred, "epsilon")};
    const domus::Component c = get_component(A3.C_, pred);
    domus::SimilarityParams sp;
    const std::string m = atom_text(A4.C_, pred, "method");
    if (m == "earlier_paper") sp.method = domus::SimilarityMethod::earlier_paper;
    else if (m != "graph_paper") throw_formal2("domain_error", "method", A4.C_, pred, "method is graph_paper or earlier_paper");
    const domus::ComponentScore s = domus::component_similarity(v, c, sp);
    const term_t terms = make_list({make_float(s.terms[0]), make_float(s.terms[1]), make_float(s.terms[2])});
    return PL_unify(A5.C_, make_float(s.similarity)) && PL_unify(A6.C_, terms);
  });
}

// domus::validate(p), its domain error as domain_error(Option, Value): the option's Prolog name
// (the C++ field's without its unit suffix) and the value given in Pairs (Name-Value), not the
// component list the call is about.
void validate_options(const domus::RecognitionParams& p, term_t pairs, term_t pred) {
  try {
    domus::validate(p);
  } catch (const domus::Error& e) {
    std::string name = e.culprit();
    for (const char* unit : {"_deg", "_m"})
      if (name.size() > std::strlen(unit) && name.compare(name.size() - std::strlen(unit), std::string::npos, unit) == 0) {
        name.resize(name.size() - std::strlen(unit));
        break;
      }
    for (term_t pair : list_items(pairs, pred, "options")) {
      const term_t n = new_ref(), v = new_ref();
      char* text = nullptr;
      if (PL_get_arg(1, pair, n) && PL_get_arg(2, pair, v) && PL_get_chars(n, &text, CVT_ATOM) && name == text)
        throw_formal2("domain_error", name, v, pred, e.what());
    }
    throw;  // a value no option set: guard() reports it
  }
}

// '$domus_rec_recognise'(+Components, +ModelsJSON, +Pairs, +Main, -Detections)
NAMED_PREDICATE("$domus_rec_recognise", domus_rec_recognise, 5) {
  const term_t pred = pred_indicator("domus_recognise", 3);
  return guard(pred, A1.C_, [&]() -> foreign_t {
    std::vector<domus::Component> comps;
    for (term_t t : list_items(A1.C_, pred, "components")) comps.push_back(get_component(t, pred));
    char* js = nullptr;
    size_t jlen = 0;
    if (!PL_get_nchars(A2.C_, &jlen, &js, CVT_ATOM | CVT_STRING | REP_UTF8 | BUF_STACK))
      throw_formal2("type_error", "string", A2.C_, pred, "the models JSON must be a string");
    const std::vector<domus::Model> models = domus::models_from_json(std::string(js, jlen));
    domus::RecognitionParams p;
    for (term_t pair : list_items(A3.C_, pred, "options")) {
      const term_t n = new_ref(), v = new_ref();
      if (!PL_is_functor(pair, functor("-", 2)) || !PL_get_arg(1, pair, n) || !PL_get_arg(2, pair, v))
        throw_formal2("type_error", "pair", pair, pred, "expected Name-Value");
      set_param(p, atom_text(n, pred, "an option name"), v, pred);
    }
    validate_options(p, A3.C_, pred);
    int main = -1;
    if (!PL_get_integer(A4.C_, &main)) throw_formal2("type_error", "integer", A4.C_, pred, "main index");
    std::vector<term_t> out;
    double ms = 0;
    if (main < 0) {
      const domus::Recognition r = domus::recognise(comps, models, p);
      ms = r.ms;
      for (const domus::Detection& d : r.detections) out.push_back(put_detection(d, models, comps));
    } else {
      if (main >= static_cast<int>(comps.size()) || comps[static_cast<std::size_t>(main)].type != domus::ComponentType::horizontal)
        throw_formal2("domain_error", "horizontal_component", A4.C_, pred, "the main node must be a horizontal component");
      out.push_back(put_detection(domus::recognise_main(comps, main, models, p, false), models, comps));
    }
    (void)ms;
    return PL_unify(A5.C_, make_list(out));
  });
}
