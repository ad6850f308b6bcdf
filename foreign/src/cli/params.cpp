// `--param name=value`: the parameters of the core's table (domus/params.hpp) by C++ name.
#include "params.hpp"

#include <sstream>

#include "domus/error.hpp"
#include "domus/params.hpp"

namespace domus::cli {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

const char* kind_text(ParamKind k) {
  switch (k) {
    case ParamKind::real: return "number";
    case ParamKind::integer: return "integer";
    case ParamKind::size: return "count";
    case ParamKind::boolean: return "true/false";
  }
  return "?";
}

}  // namespace

void set_param(ExtractionParams& extraction, LevellingParams& levelling, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw UsageError("--param '" + assignment + "': expected name=value");
  const std::string name = trim(assignment.substr(0, eq));
  const std::string value = trim(assignment.substr(eq + 1));
  try {
    domus::set_param(extraction, levelling, name, value);
  } catch (const domus::Error& e) {
    throw UsageError("--param: " + std::string(e.what()) + " (see `domus extract --help`)");
  }
}

void set_params(ExtractionParams& extraction, LevellingParams& levelling, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) set_param(extraction, levelling, a);
  try {
    domus::validate(extraction);
    domus::validate(levelling);
  } catch (const domus::Error& e) {
    throw UsageError(std::string("--param: ") + e.what());
  }
}

std::string describe_params() {
  const ExtractionParams ex;
  const LevellingParams lv;
  std::ostringstream os;
  for (const auto& p : param_table()) {
    os << "  " << p.name << " (" << kind_text(p.kind);
    if (!p.unit.empty()) os << " [" << p.unit << "]";
    os << ", default " << format_param_value(get_param(p, ex, lv)) << "): " << p.doc << "\n";
  }
  return os.str();
}

}  // namespace domus::cli
