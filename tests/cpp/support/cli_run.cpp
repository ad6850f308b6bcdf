#include "support/cli_run.hpp"

#include <sys/wait.h>

#include <cstdlib>

namespace domus::test {

Outcome run_domus(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = std::string("'") + DOMUS_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status;
  r.out = read_bytes(out);
  r.err = read_bytes(err);
  return r;
}

Outcome run_domus(const std::string& args) {
  const TempDir dir;
  return run_domus(dir, args);
}

}  // namespace domus::test
