// Running the built `domus` command from a GoogleTest test (the path comes from the build:
// DOMUS_CLI, set on the test support library).
#pragma once

#include <string>

#include "support/synthetic_io.hpp"

namespace domus::test {

struct Outcome {
  int code = -1;         // exit status; 1000 + status when killed by a signal
  std::string out, err;  // what it wrote to stdout and stderr
};

// Runs `domus ARGS` (ARGS as a shell would split them) with stdout and stderr captured in
// files of dir.
Outcome run_domus(const TempDir& dir, const std::string& args);

// Runs `domus ARGS` with its output captured in a temporary directory of its own.
Outcome run_domus(const std::string& args);

// s single-quoted for the shell (s must hold no single quote).
inline std::string q(const std::string& s) { return "'" + s + "'"; }

}  // namespace domus::test
