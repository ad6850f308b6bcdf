// The domus command. Each subcommand is a domus::cli::Command in its own cmd_*.cpp file.
//
// Exit codes: 0 success, 1 input or processing error (missing/corrupt file, empty cloud, no
// floor found), 2 usage error (bad option or parameter). Messages go to stderr as
// `domus: error: ...`; with --json stdout holds exactly one JSON object.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "command.hpp"
#include "domus/error.hpp"

#ifndef DOMUS_VERSION
#define DOMUS_VERSION "0.1.0"
#endif

namespace {

using namespace domus::cli;

// Every numeric option's value is a decimal number, and present (every text option's too): CLI11 takes an empty value
// as "not given" for an optional one (`--pitch ''`, an unset shell variable, was dropped with
// no word) and reads 0x10 as 16 (`--param` refused it).
void check_numbers(CLI::App* a) {
  for (CLI::Option* o : a->get_options()) {
    const std::string t = o->get_type_name();
    if (t.rfind("TEXT", 0) == 0) {  // a file, a name, a goal: never empty (--transform '' estimated)
      o->check([](const std::string& v) -> std::string { return v.empty() ? "an empty value" : ""; }, "", "nonempty");
      continue;
    }
    if (t.rfind("FLOAT", 0) != 0 && t.rfind("INT", 0) != 0 && t.rfind("UINT", 0) != 0) continue;
    const bool is_float = t.rfind("FLOAT", 0) == 0;
    o->check(
        [is_float](const std::string& v) -> std::string {
          if (v.empty()) return "an empty value: a number is expected";
          const std::size_t k = (v[0] == '+' || v[0] == '-') ? 1 : 0;
          if (v.size() > k + 1 && v[k] == '0' && std::string("xXbBoO").find(v[k + 1]) != std::string::npos)
            return "'" + v + "' is not a decimal number";
          // NaN passes every range check (its comparisons are false) and no option means it
          char* end = nullptr;
          const double d = std::strtod(v.c_str(), &end);
          if (is_float && end != v.c_str() && *end == '\0' && !std::isfinite(d))
            return "'" + v + "' is not a finite number";
          // an integer beyond 64 bits was clamped to the largest one without a word
          if (!is_float) {
            errno = 0;
            end = nullptr;
            (void)std::strtoll(v.c_str(), &end, 10);
            if (errno == ERANGE) return "'" + v + "' is out of the range of a 64-bit integer";
          }
          return {};
        },
        "", "decimal");
  }
  for (CLI::App* sub : a->get_subcommands(std::function<bool(CLI::App*)>{})) check_numbers(sub);
}

int real_main(int argc, char** argv) {
  CLI::App app{"Domus: recognise household furniture from one RGB-D view and reason about it.", "domus"};
  app.set_version_flag("--version", std::string("domus ") + DOMUS_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 input or processing error, 2 usage error.");

  std::vector<std::pair<CLI::App*, Command*>> apps;
  for (auto& c : commands()) apps.emplace_back(c->setup(app), c.get());
  check_numbers(&app);

  if (argc >= 2 && argv[1][0] != '-') {
    const std::string name = argv[1];
    const bool known = std::any_of(apps.begin(), apps.end(),
                                   [&](const auto& a) { return a.first->get_name() == name; });
    if (!known) {
      std::vector<std::string> names;
      for (const auto& a : apps) names.push_back(a.first->get_name());
      std::sort(names.begin(), names.end());
      std::string list;
      for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
      return fail("unknown command '" + name + "' (expected one of: " + list +
                      ")\nRun `domus --help` for more information.",
                  2);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (what.empty()) what = e.get_name();
    std::cerr << "domus: error: " << what << "\nRun `domus --help` for more information.\n";
    return 2;
  }
  for (auto& [sub, cmd] : apps) {
    if (!sub->parsed()) continue;
    try {
      const int code = cmd->run();
      // A full disk or a closed pipe: the output is lost, which is no success (`> /dev/full`
      // exited 0).
      std::cout.flush();
      if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout))
        return fail(std::string("cannot write the output to stdout: ") + std::strerror(errno ? errno : EIO), 1);
      return code;
    } catch (const UsageError& e) {
      return fail(e.what(), 2);
    } catch (const domus::Error& e) {
      return fail(e.what(), 1);
    }
  }
  return fail("no command given", 2);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return real_main(argc, argv);
  } catch (const std::bad_alloc&) {
    return fail("out of memory", 1);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  } catch (...) {
    return fail("unexpected failure", 1);
  }
}
