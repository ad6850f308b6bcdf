// Internal to the domus command: what every subcommand shares.
//
// A subcommand lives in its own file (cmd_<name>.cpp) as a class derived from Command and
// registered with DOMUS_REGISTER_COMMAND; main.cpp knows none of them by name. The options
// that read one cloud (CLOUD, --frame, --transform, --camera-height/--pitch, the depth image
// options, --param) are added by add_cloud_options and turned into a levelled, extracted
// scene by prepare + run_pipeline, so every command reads clouds the same way.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "domus/input.hpp"
#include "domus/pipeline.hpp"
#include "params.hpp"

namespace domus::cli {

// ---------------------------------------------------------------- subcommands
class Command {
 public:
  virtual ~Command() = default;
  // Adds the subcommand (its options bound to members) to `app` and returns it.
  virtual CLI::App* setup(CLI::App& app) = 0;
  // Runs the parsed subcommand; returns the exit code. May throw UsageError (exit 2) or
  // domus::Error / std::exception (exit 1), reported by main as `domus: error: ...`.
  virtual int run() = 0;
};

std::vector<std::unique_ptr<Command>>& commands();

template <class T>
struct CommandRegistration {
  CommandRegistration() { commands().push_back(std::make_unique<T>()); }
};

#define DOMUS_REGISTER_COMMAND(T) static const ::domus::cli::CommandRegistration<T> domus_registration_##T

// ---------------------------------------------------------------- one cloud in
struct CloudArgs {
  std::string cloud;
  std::string frame = "auto";
  std::string transform_file;
  std::optional<double> camera_height_m;
  std::optional<double> pitch_deg;
  // depth PNG
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  // [pixels]
  std::string depth_encoding = "mm";
  std::optional<double> depth_scale_m;  // [m per unit]
  std::optional<double> max_depth_m;    // [m]
  std::vector<std::string> params;
};

struct CloudOptions {
  CLI::Option* transform = nullptr;
  CLI::Option* height = nullptr;
  CLI::Option* pitch = nullptr;
  CLI::Option* frame = nullptr;
  std::vector<CLI::Option*> depth;
};

// Adds CLOUD (required positional unless `positional` is false: then --cloud), and the
// frame, transform, depth image and --param options.
CloudOptions add_cloud_options(CLI::App* sub, CloudArgs& c, bool positional = true);

// Everything that can be checked before reading a file.
struct Prepared {
  PipelineOptions pipeline;
  DepthImageParams depth;
  bool depth_png = false;
};

// Checks the options; throws UsageError.
Prepared prepare(const CloudArgs& c, const CloudOptions& o);

// Reads the transform file and the cloud, levels and extracts (domus::Error on failure).
SceneResult run_pipeline(const CloudArgs& c, Prepared& p);

// ---------------------------------------------------------------- output helpers
// A file argument: the option's name ("-o", "CLOUD") and the path given.
using FileArg = std::pair<std::string, std::string>;
// Throws UsageError when an output is one of the inputs, or two outputs are one file (the same
// path, or two paths to one file): the command would overwrite what it reads, or one output
// with another. Empty paths (options not given) are skipped.
void check_outputs(const std::vector<FileArg>& inputs, const std::vector<FileArg>& outputs);

// Sends whatever is written to stdout (by us or a library) to stderr while alive, so that
// --json keeps stdout to exactly one object.
class StdoutToStderr {
 public:
  StdoutToStderr();
  ~StdoutToStderr();
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  int saved_ = -1;
};

// The progress of a long loop on stderr ("domus eval: 17/200 scenes"). On a terminal the line
// is rewritten in place; otherwise (a log file, CI) a line is printed at each tenth of the work,
// so that logs hold a few lines instead of one line of carriage returns. Nothing when quiet.
class Progress {
 public:
  Progress(std::string what, std::size_t total, bool quiet);
  ~Progress();                  // ends the terminal line
  void step(std::size_t done);  // `done` of the `total` items are finished
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  std::string what_;
  std::size_t total_;
  bool quiet_, tty_, open_ = false;
};

void warn(const std::string& msg);           // "domus: warning: ..." on stderr
int fail(const std::string& msg, int code);  // "domus: error: ..." on stderr, returns code
std::string fmt(const char* printf_format, double v);
// fmt, or "n/a" for a value that is undefined (NaN) or, with defined = false, has nothing to
// measure (`domus eval`'s scores of a class with no piece, its errors with no correct piece).
std::string fmt_or_na(const char* printf_format, double v, bool defined = true);
std::string lower_extension(const std::string& path);
// Creates the parent directory of an output file when it is missing (errors surface later).
void make_parent_dir(const std::string& path);

// The text form of `domus extract` (no --json).
void print_summary(std::ostream& os, const SceneResult& r);

}  // namespace domus::cli
