// Internal to the domus command: `--param name=value` for the fields of ExtractionParams.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "domus/extraction.hpp"

namespace domus::cli {

// A mistake in the command line: reported as `domus: error: ...`, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Sets the field of ExtractionParams named by its C++ name from "name=value".
// Throws UsageError naming the parameter (unknown name, malformed or out-of-type value).
void set_param(ExtractionParams& params, const std::string& assignment);

// Every settable name with its type and default, one per line, for --help.
std::string describe_params();

// The settable names.
std::vector<std::string> param_names();

}  // namespace domus::cli
