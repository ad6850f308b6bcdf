// The parameter table (domus/params.hpp): one line per field of ExtractionParams and
// LevellingParams. tests/cpp/test_params.cpp checks that every field of the two headers is
// listed, in order, with the kind of its declared type.
#include "domus/params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <type_traits>

#include "domus/error.hpp"

namespace domus {

namespace {

template <class S, class T>
constexpr ParamKind kind_of(T S::*) {
  if constexpr (std::is_same_v<T, double>) return ParamKind::real;
  else if constexpr (std::is_same_v<T, int>) return ParamKind::integer;
  else if constexpr (std::is_same_v<T, std::size_t>) return ParamKind::size;
  else {
    static_assert(std::is_same_v<T, bool>, "a parameter is a double, int, std::size_t or bool");
    return ParamKind::boolean;
  }
}

template <class S, class T>
ParamInfo entry(const char* name, T S::*field, const char* unit, const char* doc) {
  return ParamInfo{name, param_option_name(name), kind_of(field), unit, doc, ParamField(field)};
}

#define DOMUS_EX(f, unit, doc) entry(#f, &ExtractionParams::f, unit, doc)
#define DOMUS_LV(f, unit, doc) entry(#f, &LevellingParams::f, unit, doc)

std::vector<ParamInfo> make_table() {
  return {
      // ExtractionParams: floor removal and the height histogram (horizontal planes)
      DOMUS_EX(floor_cut_m, "m", "points below this height are floor and dropped"),
      DOMUS_EX(max_height_m, "m", "points above this height are ignored (ceiling, lamps)"),
      DOMUS_EX(max_range_m, "m", "points farther than this in x or y are ignored"),
      DOMUS_EX(height_bin_m, "m", "height-histogram bin"),
      DOMUS_EX(thin_cell_m, "m", "the histogram counts points of floor cells whose z extent is at most this"),
      DOMUS_EX(dp_epsilon_frac, "", "Douglas-Peucker tolerance, fraction of the highest bin"),
      DOMUS_EX(peak_min_prominence_frac, "", "a peak rises at least this share of the highest bin"),
      DOMUS_EX(peak_half_width_m, "m", "a band extends at most this far from its peak's summit"),
      DOMUS_EX(vertical_window_m, "m", "window above/below a band that tells horizontal from vertical cells"),
      DOMUS_EX(horizontal_dominance, "", "a cell is horizontal if its band points outnumber this times the window's"),
      DOMUS_EX(residual_max_bands, "bands", "bands taken from a second search of the histogram of the points the first bands' planes left"),
      DOMUS_EX(on_top_max_rise_m, "m", "a second-search plane centred over a larger plane taken, at most this higher, lies on it: dropped"),
      DOMUS_EX(steep_min_share, "", "a cluster most of whose cells the window's points outnumber, with their neighbours along the line of sight, is a steep surface: dropped (0 = off)"),
      // clustering on the floor projection
      DOMUS_EX(cell_m, "m", "floor-grid and own-plane occupancy cell"),
      DOMUS_EX(cluster_gap_cells, "cells", "gap bridged when clustering (8-neighbour)"),
      DOMUS_EX(closing_cells, "cells", "radius of the closing applied before counting area"),
      DOMUS_EX(min_horizontal_points, "", "smaller horizontal clusters are dropped"),
      DOMUS_EX(min_horizontal_area_m2, "m^2", "smaller horizontal clusters are dropped"),
      // vertical planes and legs
      DOMUS_EX(min_vertical_span_m, "m", "a cell is vertical if its z extent reaches this"),
      DOMUS_EX(min_cell_points, "", "and if it holds at least this many points"),
      DOMUS_EX(leg_max_width_m, "m", "a blob whose footprint is at most this wide is a leg candidate"),
      DOMUS_EX(leg_max_radius_m, "m", "sqrt of a leg's 2nd PCA eigenvalue is at most this"),
      DOMUS_EX(leg_min_vertical_cos, "", "|first PCA axis . z| of a leg is at least this"),
      DOMUS_EX(leg_min_length_m, "m", "a leg is at least this tall"),
      DOMUS_EX(leg_merge_gap_m, "m", "legs side by side, or in the line of a vertical plane over the same heights, whose union is a vertical plane become that plane (0 = off)"),
      DOMUS_EX(corner_split_m, "m", "a line whose blob bends this far from its chord is split"),
      DOMUS_EX(vertical_gap_m, "m", "gap on the own plane that separates two pieces"),
      DOMUS_EX(max_plane_thickness_m, "m", "sqrt of the smallest PCA eigenvalue of a vertical plane is at most this"),
      DOMUS_EX(min_vertical_points, "", "smaller vertical planes are dropped"),
      DOMUS_EX(min_vertical_area_m2, "m^2", "smaller vertical planes are dropped"),
      DOMUS_EX(min_leg_points, "", "smaller legs are dropped"),
      DOMUS_EX(leg_max_bottom_m, "m", "a leg reaches down to at most this height"),
      DOMUS_EX(keep_indices, "", "fill the point indices of every component"),
      DOMUS_EX(pixel_stride, "pixels", "organized clouds: read every n-th pixel of every n-th row (thresholds scaled)"),
      DOMUS_EX(checkerboard, "", "organized clouds: read every other pixel of each row, offset by one from row to row (thresholds scaled)"),
      DOMUS_EX(adapt_density, "", "scale the point thresholds and cell of sparse unorganized clouds"),
      DOMUS_EX(reference_points, "points", "valid points of a full frame, the reference of adapt_density"),
      DOMUS_EX(max_adapted_cell_m, "m", "the cell adapt_density may grow to"),
      // LevellingParams (frame, an enum, is not a parameter here)
      DOMUS_LV(max_samples, "points", "points (evenly spread) used to estimate the floor"),
      DOMUS_LV(prior_cone_deg, "deg", "the up direction lies within this angle of the frame's prior"),
      DOMUS_LV(min_floor_fraction, "", "the floor holds at least this share of the samples"),
      DOMUS_LV(floor_inlier_m, "m", "plane inlier distance of the floor search and fit"),
      DOMUS_LV(min_floor_contrast, "", "the floor holds this many times the points of the slab just above it"),
      DOMUS_LV(min_camera_height_m, "m", "optical frames: lowest plausible sensor height above the floor"),
      DOMUS_LV(max_camera_height_m, "m", "optical frames: highest plausible sensor height above the floor"),
  };
}

#undef DOMUS_EX
#undef DOMUS_LV

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string unit_text(const ParamInfo& p) { return p.unit.empty() ? std::string() : " [" + p.unit + "]"; }

[[noreturn]] void bad(const ParamInfo& p, const std::string& what) {
  throw Error(ErrorKind::domain, "parameter " + p.name + " " + what, p.name);
}

template <class M>
struct member_of;
template <class S, class T>
struct member_of<T S::*> {
  using type = S;
};

// Applies f to the field of p in ex or lv (E, L: possibly const ExtractionParams, LevellingParams).
template <class E, class L, class F>
void with_field(const ParamInfo& p, E& ex, L& lv, F&& f) {
  std::visit(
      [&](auto member) {
        if constexpr (std::is_same_v<typename member_of<decltype(member)>::type, ExtractionParams>) f(ex.*member);
        else f(lv.*member);
      },
      p.field);
}

}  // namespace

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::real: return "real";
    case ParamKind::integer: return "int";
    case ParamKind::size: return "size";
    case ParamKind::boolean: return "bool";
  }
  return "?";
}

bool ParamInfo::levelling() const {
  return std::holds_alternative<double LevellingParams::*>(field) ||
         std::holds_alternative<std::size_t LevellingParams::*>(field);
}

std::string param_option_name(const std::string& name) {
  for (const char* suffix : {"_m", "_m2", "_deg"})
    if (ends_with(name, suffix)) return name.substr(0, name.size() - std::char_traits<char>::length(suffix));
  return name;
}

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> table = make_table();
  return table;
}

const ParamInfo* find_param(const std::string& name) {
  for (const auto& p : param_table())
    if (p.name == name) return &p;
  return nullptr;
}

const ParamInfo* find_param_option(const std::string& option) {
  for (const auto& p : param_table())
    if (p.option == option) return &p;
  return nullptr;
}

ParamValue get_param(const ParamInfo& p, const ExtractionParams& ex, const LevellingParams& lv) {
  ParamValue v;
  with_field(p, ex, lv, [&](const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, double>) v = field;
    else if constexpr (std::is_same_v<T, bool>) v = field;
    else v = static_cast<long long>(field);
  });
  return v;
}

void set_param_value(const ParamInfo& p, ExtractionParams& ex, LevellingParams& lv, const ParamValue& v) {
  with_field(p, ex, lv, [&](auto& field) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, double>) {
      double d = 0;
      if (const double* x = std::get_if<double>(&v)) d = *x;
      else if (const long long* i = std::get_if<long long>(&v)) d = static_cast<double>(*i);
      else bad(p, "needs a number" + unit_text(p) + ", got a bool");
      if (!std::isfinite(d)) bad(p, "needs a finite number" + unit_text(p));
      field = d;
    } else if constexpr (std::is_same_v<T, bool>) {
      const bool* b = std::get_if<bool>(&v);
      if (!b) bad(p, "needs true or false");
      field = *b;
    } else {
      const long long* i = std::get_if<long long>(&v);
      if (!i) bad(p, "needs an integer");
      if constexpr (std::is_same_v<T, int>) {
        if (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max())
          bad(p, "is out of the range of an int, got " + std::to_string(*i));
      } else {
        if (*i < 0) bad(p, "must be >= 0, got " + std::to_string(*i));
      }
      field = static_cast<T>(*i);
    }
  });
}

void set_param_text(const ParamInfo& p, ExtractionParams& ex, LevellingParams& lv, const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  switch (p.kind) {
    case ParamKind::real: {
      const double d = std::strtod(s, &end);
      // decimal only: strtod also reads hexadecimal ("0x10" is 16), "inf" and "nan"
      const bool decimal = text.find_first_of("xXpP") == std::string::npos;
      if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d) || !decimal)
        bad(p, "needs a finite number" + unit_text(p) + ", got '" + text + "'");
      set_param_value(p, ex, lv, d);
      return;
    }
    case ParamKind::integer:
    case ParamKind::size: {
      const long long i = std::strtoll(s, &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE)
        bad(p, std::string(p.kind == ParamKind::size ? "needs a non-negative integer" : "needs an integer") +
                   ", got '" + text + "'");
      set_param_value(p, ex, lv, i);
      return;
    }
    case ParamKind::boolean:
      if (text == "true" || text == "1" || text == "yes" || text == "on") set_param_value(p, ex, lv, true);
      else if (text == "false" || text == "0" || text == "no" || text == "off") set_param_value(p, ex, lv, false);
      else bad(p, "needs true or false, got '" + text + "'");
      return;
  }
}

void set_param(ExtractionParams& ex, LevellingParams& lv, const std::string& name, const std::string& text) {
  const ParamInfo* p = find_param(name);
  if (!p) throw Error(ErrorKind::domain, "unknown parameter '" + name + "'", name);
  set_param_text(*p, ex, lv, text);
}

std::string format_param_value(const ParamValue& v) {
  std::ostringstream os;
  if (const double* d = std::get_if<double>(&v)) os << *d;
  else if (const long long* i = std::get_if<long long>(&v)) os << *i;
  else os << (std::get<bool>(v) ? "true" : "false");
  return os.str();
}

}  // namespace domus
