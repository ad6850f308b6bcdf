// JSON -> domus::Model (see domus/model.hpp). The Prolog side has already checked the models;
// this parser still checks every field so that a hand-written or stale JSON file gives a clear
// error instead of undefined behaviour.
#include "domus/model.hpp"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "domus/error.hpp"

namespace domus {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& model, const std::string& what) {
  throw Error(ErrorKind::format, "models JSON: model " + model + ": " + what, model);
}

const json& field(const json& o, const char* key, const std::string& model) {
  if (!o.is_object() || !o.contains(key)) bad(model, std::string("missing field \"") + key + "\"");
  return o.at(key);
}

std::string str(const json& o, const char* key, const std::string& model) {
  const json& v = field(o, key, model);
  if (!v.is_string()) bad(model, std::string("field \"") + key + "\" is not a string");
  return v.get<std::string>();
}

double num(const json& v, const std::string& model, const std::string& what) {
  if (!v.is_number()) bad(model, what + " is not a number");
  const double d = v.get<double>();
  // the bound of the Prolog loader's check (prolog/domus_models.pl, finite/1)
  if (!(std::abs(d) <= 1e6)) bad(model, what + " is not a finite number within 1e6");
  return d;
}

ToleratedValue tolerated(const json& o, const char* key, const std::string& model) {
  const json& v = field(o, key, model);
  if (!v.is_array() || v.size() != 2) bad(model, std::string("\"") + key + "\" is not [value, epsilon]");
  ToleratedValue t{num(v[0], model, key), num(v[1], model, key)};
  if (t.eps < 0) bad(model, std::string("\"") + key + "\" has a negative epsilon");
  return t;
}

template <class E>
E enum_of(const std::string& s, const std::map<std::string, E>& table, const std::string& model,
          const char* what) {
  auto it = table.find(s);
  if (it == table.end()) bad(model, std::string("unknown ") + what + " \"" + s + "\"");
  return it->second;
}

}  // namespace

const char* to_string(Facing f) {
  switch (f) {
    case Facing::any: return "any";
    case Facing::up: return "up";
    case Facing::front: return "front";
    case Facing::back: return "back";
    case Facing::left: return "left";
    case Facing::right: return "right";
  }
  return "?";
}
const char* to_string(Placement p) {
  switch (p) {
    case Placement::centre: return "centre";
    case Placement::front: return "front";
    case Placement::back: return "back";
    case Placement::left: return "left";
    case Placement::right: return "right";
  }
  return "?";
}
const char* to_string(Relation r) {
  switch (r) {
    case Relation::main: return "main";
    case Relation::above: return "above";
    case Relation::below: return "below";
    case Relation::across: return "across";
    case Relation::rising: return "rising";
    case Relation::under: return "under";
    case Relation::touching: return "touching";
  }
  return "?";
}

const char* to_string(FrontSide f) {
  switch (f) {
    case FrontSide::any: return "any";
    case FrontSide::long_side: return "long_side";
    case FrontSide::short_side: return "short_side";
  }
  return "?";
}

std::vector<Model> models_from_json(const std::string& text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::format, std::string("models JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("models") || !doc["models"].is_array())
    throw Error(ErrorKind::format, "models JSON: expected {\"models\": [...]}");
  static const std::map<std::string, ComponentType> types{{"horizontal", ComponentType::horizontal},
                                                          {"vertical", ComponentType::vertical},
                                                          {"leg", ComponentType::leg}};
  static const std::map<std::string, Facing> facings{{"any", Facing::any},     {"up", Facing::up},
                                                     {"front", Facing::front}, {"back", Facing::back},
                                                     {"left", Facing::left},   {"right", Facing::right}};
  static const std::map<std::string, Placement> places{{"centre", Placement::centre}, {"front", Placement::front},
                                                       {"back", Placement::back},     {"left", Placement::left},
                                                       {"right", Placement::right}};
  static const std::map<std::string, Relation> relations{
      {"main", Relation::main},   {"above", Relation::above}, {"below", Relation::below},
      {"across", Relation::across}, {"rising", Relation::rising}, {"under", Relation::under}, {"touching", Relation::touching}};

  static const std::map<std::string, FrontSide> fronts{
      {"any", FrontSide::any}, {"long_side", FrontSide::long_side}, {"short_side", FrontSide::short_side}};

  std::vector<Model> out;
  for (const json& jm : doc["models"]) {
    Model m;
    m.name = str(jm, "name", "?");
    const std::string& mn = m.name;
    std::map<std::string, int> index;
    const json& vs = field(jm, "vertices", mn);
    if (!vs.is_array() || vs.empty()) bad(mn, "\"vertices\" is not a non-empty array");
    for (const json& jv : vs) {
      ModelVertex v;
      v.name = str(jv, "name", mn);
      v.role = str(jv, "role", mn);
      v.type = enum_of(str(jv, "type", mn), types, mn, "component type");
      v.height = tolerated(jv, "height", mn);
      v.height_dev = tolerated(jv, "height_dev", mn);
      v.area = tolerated(jv, "area", mn);
      v.faces = enum_of(str(jv, "faces", mn), facings, mn, "facing");
      v.at = enum_of(str(jv, "at", mn), places, mn, "placement");
      v.relation = enum_of(str(jv, "relation", mn), relations, mn, "relation");
      if (jv.contains("front")) v.front = enum_of(str(jv, "front", mn), fronts, mn, "front side");
      if (jv.contains("max_width")) {
        v.max_width_m = num(jv["max_width"], mn, "max_width");
        if (!(v.max_width_m > 0)) bad(mn, "vertex " + v.name + ": max_width is not a positive number");
      }
      if (jv.contains("center")) {
        const json& c = jv["center"];
        if (!c.is_array() || c.size() != 4) bad(mn, "\"center\" is not [dx, dy, dz, epsilon]");
        v.has_center = true;
        v.center = {num(c[0], mn, "center"), num(c[1], mn, "center"), num(c[2], mn, "center")};
        v.center_eps = num(c[3], mn, "center");
      }
      if (index.count(v.name)) bad(mn, "vertex " + v.name + " given twice");
      index[v.name] = static_cast<int>(m.vertices.size());
      m.vertices.push_back(std::move(v));
    }
    auto vertex_index = [&](const json& j) {
      if (!j.is_string()) bad(mn, "a vertex reference is not a string");
      auto it = index.find(j.get<std::string>());
      if (it == index.end()) bad(mn, "unknown vertex " + j.get<std::string>());
      return it->second;
    };
    m.main = vertex_index(field(jm, "main", mn));
    if (m.main_vertex().type != ComponentType::horizontal) bad(mn, "the main node is not horizontal");
    m.vertices[static_cast<std::size_t>(m.main)].relation = Relation::main;
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      if (static_cast<int>(i) != m.main && std::isfinite(m.vertices[i].max_width_m))
        bad(mn, "vertex " + m.vertices[i].name + ": max_width is for the main node only");
    if (jm.contains("edges")) {
      for (const json& e : jm["edges"]) {
        if (!e.is_array() || e.size() != 2) bad(mn, "an edge is not [a, b]");
        m.edges.emplace_back(vertex_index(e[0]), vertex_index(e[1]));
      }
    }
    const json& views = field(jm, "views", mn);
    if (!views.is_array() || views.empty()) bad(mn, "\"views\" is not a non-empty array");
    for (const json& jw : views) {
      ModelView w;
      w.name = str(jw, "name", mn);
      const json& wv = field(jw, "vertices", mn);
      const json& ww = field(jw, "weights", mn);
      if (!wv.is_array() || !ww.is_array() || wv.size() != ww.size())
        bad(mn, "view " + w.name + ": vertices and weights differ in length");
      double sum = 0;
      bool has_main = false;
      for (std::size_t i = 0; i < wv.size(); ++i) {
        w.vertices.push_back(vertex_index(wv[i]));
        w.weights.push_back(num(ww[i], mn, "a weight"));
        sum += w.weights.back();
        has_main = has_main || w.vertices.back() == m.main;
      }
      if (std::abs(sum - 1.0) > 0.005) bad(mn, "view " + w.name + ": weights do not sum to 1");
      if (!has_main) bad(mn, "view " + w.name + " lacks the main node");
      m.views.push_back(std::move(w));
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace domus
