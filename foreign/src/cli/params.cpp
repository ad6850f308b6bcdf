// `--param name=value`: every field of domus::ExtractionParams by its C++ name.
#include "params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <variant>

namespace domus::cli {

namespace {

using P = ExtractionParams;
using Field = std::variant<double P::*, int P::*, std::size_t P::*, bool P::*>;

struct Entry {
  const char* name;
  Field field;
};

// Keep in step with domus/extraction.hpp (test_cli checks that every field there is listed).
const Entry kFields[] = {
    {"floor_cut_m", &P::floor_cut_m},
    {"max_height_m", &P::max_height_m},
    {"max_range_m", &P::max_range_m},
    {"height_bin_m", &P::height_bin_m},
    {"thin_cell_m", &P::thin_cell_m},
    {"dp_epsilon_frac", &P::dp_epsilon_frac},
    {"peak_min_prominence_frac", &P::peak_min_prominence_frac},
    {"peak_half_width_m", &P::peak_half_width_m},
    {"vertical_window_m", &P::vertical_window_m},
    {"horizontal_dominance", &P::horizontal_dominance},
    {"cell_m", &P::cell_m},
    {"cluster_gap_cells", &P::cluster_gap_cells},
    {"closing_cells", &P::closing_cells},
    {"min_horizontal_points", &P::min_horizontal_points},
    {"min_horizontal_area_m2", &P::min_horizontal_area_m2},
    {"min_vertical_span_m", &P::min_vertical_span_m},
    {"min_cell_points", &P::min_cell_points},
    {"leg_max_width_m", &P::leg_max_width_m},
    {"leg_max_radius_m", &P::leg_max_radius_m},
    {"leg_min_vertical_cos", &P::leg_min_vertical_cos},
    {"leg_min_length_m", &P::leg_min_length_m},
    {"corner_split_m", &P::corner_split_m},
    {"vertical_gap_m", &P::vertical_gap_m},
    {"max_plane_thickness_m", &P::max_plane_thickness_m},
    {"min_vertical_points", &P::min_vertical_points},
    {"min_vertical_area_m2", &P::min_vertical_area_m2},
    {"min_leg_points", &P::min_leg_points},
    {"leg_max_bottom_m", &P::leg_max_bottom_m},
    {"keep_indices", &P::keep_indices},
    {"adapt_density", &P::adapt_density},
    {"reference_points", &P::reference_points},
    {"max_adapted_cell_m", &P::max_adapted_cell_m},
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void bad_value(const std::string& name, const std::string& value, const char* expected) {
  throw UsageError("--param " + name + ": bad value '" + value + "' (expected " + expected + ")");
}

struct Assign {
  ExtractionParams& p;
  const std::string& name;
  const std::string& value;

  void operator()(double P::*f) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      bad_value(name, value, "a finite number");
    p.*f = v;
  }
  void operator()(int P::*f) const {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno == ERANGE || v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      bad_value(name, value, "an integer");
    p.*f = int(v);
  }
  void operator()(std::size_t P::*f) const {
    errno = 0;
    char* end = nullptr;
    if (value.empty() || value.find('-') != std::string::npos) bad_value(name, value, "a non-negative integer");
    const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE || v > std::numeric_limits<std::size_t>::max())
      bad_value(name, value, "a non-negative integer");
    p.*f = std::size_t(v);
  }
  void operator()(bool P::*f) const {
    if (value == "true" || value == "1" || value == "yes" || value == "on") p.*f = true;
    else if (value == "false" || value == "0" || value == "no" || value == "off") p.*f = false;
    else bad_value(name, value, "true or false");
  }
};

struct Describe {
  const ExtractionParams& d;
  std::ostream& os;
  void operator()(double P::*f) const { os << "number, default " << d.*f; }
  void operator()(int P::*f) const { os << "integer, default " << d.*f; }
  void operator()(std::size_t P::*f) const { os << "count, default " << d.*f; }
  void operator()(bool P::*f) const { os << "true/false, default " << (d.*f ? "true" : "false"); }
};

}  // namespace

void set_param(ExtractionParams& params, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw UsageError("--param '" + assignment + "': expected name=value");
  const std::string name = trim(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  for (const auto& e : kFields)
    if (name == e.name) {
      std::visit(Assign{params, name, value}, e.field);
      return;
    }
  throw UsageError("--param: unknown parameter '" + name + "' (see `domus extract --help`)");
}

std::string describe_params() {
  const ExtractionParams d;
  std::ostringstream os;
  for (const auto& e : kFields) {
    os << "  " << e.name << " (";
    std::visit(Describe{d, os}, e.field);
    os << ")\n";
  }
  return os.str();
}

std::vector<std::string> param_names() {
  std::vector<std::string> v;
  for (const auto& e : kFields) v.push_back(e.name);
  return v;
}

}  // namespace domus::cli
