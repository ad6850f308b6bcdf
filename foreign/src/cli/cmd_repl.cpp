// `domus repl`: an interactive SWI-Prolog session with library(domus), the world map and its
// queries loaded and a banner naming a few queries. It runs the real swipl (exec, so line editing, Ctrl-C and help/1 behave as usual)
// with the prolog/ directory and foreign library that the embedded knowledge base would use.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "kb_support.hpp"

#ifndef DOMUS_SWIPL_PROGRAM
#define DOMUS_SWIPL_PROGRAM "swipl"
#endif
#ifndef DOMUS_REPL_SAMPLE_CLOUD
#define DOMUS_REPL_SAMPLE_CLOUD ""
#endif

namespace domus::cli {
namespace {

class ReplCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("repl", "Open an interactive Prolog session with Domus loaded");
    sub->add_option("--load", files_, "Prolog file of the knowledge base to load too (repeatable)");
    sub->add_flag("--no-banner", no_banner_, "Do not print the banner");
    return sub;
  }

  int run() override {
    const auto where = domus::kb::locate();
    if (!where.lib_dir.empty()) ::setenv("DOMUS_LIB_DIR", where.lib_dir.c_str(), 1);
    std::vector<std::string> args = {DOMUS_SWIPL_PROGRAM, "-p", "library=" + where.prolog_dir,
                                     // pldoc collects the %! comments, so help/1 shows them
                                     "-g", "use_module(library(pldoc)), doc_collect(true)",
                                     "-g", "use_module(library(domus))",
                                     // the world map and its queries, as the service has them
                                     "-g", "use_module(library(domus_kb)), use_module(library(domus_map)), "
                                           "use_module(library(domus_queries))"};
    for (const auto& f : files_) args.insert(args.end(), {"-g", "ensure_loaded(" + quoted(f) + ")"});
    if (!no_banner_) args.insert(args.end(), {"-g", banner_goal()});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    ::execvp(argv[0], argv.data());
    return fail(std::string("cannot run ") + argv[0] + ": " + std::strerror(errno), 1);
  }

 private:
  static std::string banner_goal() {
    std::string cloud = DOMUS_REPL_SAMPLE_CLOUD;
    if (cloud.empty() || ::access(cloud.c_str(), R_OK) != 0) cloud = "my_frame.pcd";
    const std::string q = quoted(cloud);
    const std::string text =
        "Domus: library(domus), the world map (domus_map) and its queries (domus_queries) are loaded.\n"
        "Try, for instance:\n"
        "  ?- domus_load_cloud(" + q + ", C), perceive_cloud(C, identity, []).   % the robot at the origin\n"
        "  ?- map_instance(Id, Class, present).\n"
        "  ?- place_for(glass, Surface, Point).\n"
        "  ?- explain(place_for(glass, Surface, _)).\n"
        "  ?- domus_load_cloud(" + q + ", C), domus_extract(C, Cs, []),\n"
        "     member(component(Id, horizontal, Ps), Cs), memberchk(height(H), Ps).\n"
        "  ?- help(place_for/3).      % every exported predicate has its documentation\n"
        "  ?- apropos(domus).\n";
    return "format(user_error, " + domus::kb::Value::string(text).to_text() + ", [])";
  }

  std::vector<std::string> files_;
  bool no_banner_ = false;
};

}  // namespace

DOMUS_REGISTER_COMMAND(ReplCommand);

}  // namespace domus::cli
