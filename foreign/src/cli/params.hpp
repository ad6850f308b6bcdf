// Internal to the domus command: `--param name=value` for the parameters of the core's table
// (domus/params.hpp: every field of ExtractionParams and LevellingParams, by C++ name).
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "domus/extraction.hpp"
#include "domus/levelling.hpp"

namespace domus::cli {

// A mistake in the command line: reported as `domus: error: ...`, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Sets the parameter named by its C++ name from "name=value".
// Throws UsageError naming the parameter (unknown name, malformed or out-of-kind value).
void set_param(ExtractionParams& extraction, LevellingParams& levelling, const std::string& assignment);

// Sets every "name=value" of --param, then checks both parameter sets as a whole (ranges and
// the bounds one parameter puts on another): UsageError "--param: ..." for any mistake, so
// that every command reports a bad --param the same way (exit 2).
void set_params(ExtractionParams& extraction, LevellingParams& levelling, const std::vector<std::string>& assignments);

// Every settable name with its kind, unit, default and doc, one per line, for --help.
std::string describe_params();

}  // namespace domus::cli
