// The domus command: `domus extract` and `domus render` on one point cloud or depth image.
//
// Exit codes: 0 success, 1 input or processing error (missing/corrupt file, empty cloud, no
// floor found), 2 usage error (bad option or parameter). Messages go to stderr as
// `domus: error: ...`; with --json stdout holds exactly one JSON object.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"
#include "domus/pipeline.hpp"
#include "domus/render.hpp"
#include "params.hpp"

#ifndef DOMUS_VERSION
#define DOMUS_VERSION "0.1.0"
#endif

namespace {

using domus::cli::UsageError;

// Options shared by both subcommands.
struct Common {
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

struct Opts {
  CLI::Option* transform = nullptr;
  CLI::Option* height = nullptr;
  CLI::Option* pitch = nullptr;
  CLI::Option* frame = nullptr;
  std::vector<CLI::Option*> depth;
};

Opts add_common(CLI::App* sub, Common& c) {
  Opts o;
  sub->add_option("CLOUD", c.cloud, "Point cloud (.pcd, .ply) or 16-bit depth image (.png)")
      ->required();
  o.frame = sub->add_option("--frame", c.frame,
                            "What is known about the input frame: auto (estimate), optical "
                            "(camera x right y down z forward), zup (gravity aligned), base "
                            "(already x forward y left z up, floor at z = 0)")
                ->check(CLI::IsMember({"auto", "optical", "zup", "base"}))
                ->capture_default_str();
  o.transform = sub->add_option("--transform", c.transform_file,
                                "File with the 16 numbers (row-major) of the sensor -> base transform");
  o.height = sub->add_option("--camera-height", c.camera_height_m,
                             "Height of the camera above the floor [m] (camera in optical frame, no roll)");
  o.pitch = sub->add_option("--pitch", c.pitch_deg,
                            "Downward pitch of the camera [deg], 0 = horizontal (needs --camera-height)");
  o.transform->excludes(o.height);
  o.transform->excludes(o.pitch);
  o.pitch->needs(o.height);
  auto* g = sub->add_option_group("depth image", "Options for a depth PNG CLOUD");
  o.depth.push_back(g->add_option("--fx", c.fx, "Focal length x [pixels]")->capture_default_str());
  o.depth.push_back(g->add_option("--fy", c.fy, "Focal length y [pixels]")->capture_default_str());
  o.depth.push_back(g->add_option("--cx", c.cx, "Principal point x [pixels]")->capture_default_str());
  o.depth.push_back(g->add_option("--cy", c.cy, "Principal point y [pixels]")->capture_default_str());
  o.depth.push_back(g->add_option("--depth-encoding", c.depth_encoding,
                                  "Depth units: tum (1/5000 m), mm (1/1000 m), sun (SUN RGB-D bit shift), "
                                  "scale (--depth-scale)")
                        ->check(CLI::IsMember({"tum", "mm", "millimetres", "sun", "scale"}))
                        ->capture_default_str());
  o.depth.push_back(g->add_option("--depth-scale", c.depth_scale_m,
                                  "Metres per depth unit with --depth-encoding scale [m]"));
  o.depth.push_back(g->add_option("--max-depth", c.max_depth_m,
                                  "Readings farther than this are invalid [m] (default 10)"));
  sub->add_option("--param", c.params,
                  "Extraction or levelling parameter name=value (repeatable); names:\n" + domus::cli::describe_params())
      ->expected(1)
      ->allow_extra_args(false)  // one value per --param: a following CLOUD stays positional
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  return o;
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0; }

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return e;
}

void warn(const std::string& msg) { std::cerr << "domus: warning: " << msg << "\n"; }

// Everything that can be checked before reading a file; throws UsageError.
struct Prepared {
  domus::PipelineOptions pipeline;
  domus::DepthImageParams depth;
  bool depth_png = false;
};

Prepared prepare(const Common& c, const Opts& o) {
  Prepared p;
  p.pipeline.levelling.frame = domus::parse_input_frame(c.frame);
  if (c.camera_height_m) {
    if (!finite_positive(*c.camera_height_m) || *c.camera_height_m > 100)
      throw UsageError("--camera-height must be in (0, 100] m");
    p.pipeline.camera_height_m = *c.camera_height_m;
    p.pipeline.camera_pitch_deg = c.pitch_deg.value_or(0.0);
  }
  if (c.pitch_deg && !(std::isfinite(*c.pitch_deg) && std::abs(*c.pitch_deg) <= 90))
    throw UsageError("--pitch must be in [-90, 90] deg");
  if (o.frame->count() > 0 && (o.transform->count() > 0 || o.height->count() > 0))
    warn("--frame is ignored with --transform or --camera-height");
  for (const auto& a : c.params) domus::cli::set_param(p.pipeline.extraction, p.pipeline.levelling, a);
  try {
    domus::validate(p.pipeline.extraction);
    domus::validate(p.pipeline.levelling);
  } catch (const domus::Error& e) {
    throw UsageError(std::string("--param: ") + e.what());
  }

  const std::string ext = lower_extension(c.cloud);
  p.depth_png = ext == "png";
  bool depth_given = false;
  for (auto* d : o.depth) depth_given = depth_given || d->count() > 0;
  if (depth_given && !p.depth_png) warn("the depth image options are ignored for a ." + ext + " file");
  if (p.depth_png) {
    if (!finite_positive(c.fx) || !finite_positive(c.fy)) throw UsageError("--fx and --fy must be > 0 pixels");
    if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) throw UsageError("--cx and --cy must be finite");
    p.depth.fx = c.fx;
    p.depth.fy = c.fy;
    p.depth.cx = c.cx;
    p.depth.cy = c.cy;
    p.depth.encoding = domus::parse_depth_encoding(c.depth_encoding);
    if (c.depth_scale_m) {
      if (!finite_positive(*c.depth_scale_m)) throw UsageError("--depth-scale must be > 0 m per unit");
      if (p.depth.encoding != domus::DepthEncoding::scale)
        warn("--depth-scale is ignored without --depth-encoding scale");
      p.depth.depth_scale_m = *c.depth_scale_m;
    } else if (p.depth.encoding == domus::DepthEncoding::scale) {
      throw UsageError("--depth-encoding scale needs --depth-scale");
    }
    if (c.max_depth_m) {
      if (!finite_positive(*c.max_depth_m)) throw UsageError("--max-depth must be > 0 m");
      p.depth.max_depth_m = *c.max_depth_m;
    }
  }
  return p;
}

// Reads the transform file and the cloud, levels and extracts (domus::Error on failure).
domus::SceneResult run(const Common& c, Prepared& p) {
  if (!c.transform_file.empty()) p.pipeline.transform = domus::read_transform_file(c.transform_file);
  const domus::Cloud cloud =
      p.depth_png ? domus::load_depth_png(c.cloud, p.depth) : domus::load_cloud(c.cloud);
  return domus::process(cloud, p.pipeline);
}

// Sends whatever is written to stdout (by us or a library) to stderr while alive.
class StdoutToStderr {
 public:
  StdoutToStderr() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::dup(1);
    if (saved_ >= 0) ::dup2(2, 1);
  }
  ~StdoutToStderr() {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, 1);
      ::close(saved_);
    }
  }
  StdoutToStderr(const StdoutToStderr&) = delete;
  StdoutToStderr& operator=(const StdoutToStderr&) = delete;

 private:
  int saved_ = -1;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void print_summary(std::ostream& os, const domus::SceneResult& r) {
  const auto& lev = r.levelling;
  os << "input       " << r.path << "\n"
     << "            " << r.input_points << " points, " << r.valid_points << " valid, "
     << (r.organized ? "organized " + std::to_string(r.width) + " x " + std::to_string(r.height)
                     : std::string("unorganized"))
     << "\n";
  os << "levelling   " << lev.method;
  if (lev.method == "identity") {
    os << " (input already in the base frame)";
  } else {
    os << ", camera " << fmt("%.3f", lev.camera_height_m) << " m above the floor";
    if (lev.method.rfind("estimated", 0) == 0)
      os << ", floor " << lev.floor_points << " sampled points, rms " << fmt("%.4f", lev.floor_rms_m) << " m";
  }
  os << "\n";
  for (int i = 0; i < 4; ++i) {
    os << (i == 0 ? "transform   " : "            ");
    for (int k = 0; k < 4; ++k) {
      const double v = lev.sensor_to_base(i, k);
      os << fmt("%10.5f", std::abs(v) < 5e-6 ? 0.0 : v);  // no "-0.00000"
    }
    os << (i == 0 ? "   (sensor -> base)" : "") << "\n";
  }
  os << "timing      total " << fmt("%.2f", r.levelling_ms + r.extraction.total_ms) << " ms: levelling "
     << fmt("%.2f", r.levelling_ms);
  for (const auto& s : r.extraction.timing) os << ", " << s.stage << " " << fmt("%.2f", s.ms);
  os << "\n";
  os << "components  " << r.extraction.components.size() << "\n";
  if (r.extraction.components.empty()) return;
  char line[256];
  std::snprintf(line, sizeof line, "  %-6s %-10s %8s %10s %10s  %s\n", "id", "type", "points",
                "height[m]", "area[m2]", "z-range[m]");
  os << line;
  for (const auto& c : r.extraction.components) {
    std::snprintf(line, sizeof line, "  %-6s %-10s %8zu %10.3f %10.3f  %.3f .. %.3f\n", c.id.c_str(),
                  domus::to_string(c.type), c.points, c.height, c.area, c.z_min, c.z_max);
    os << line;
  }
}

int fail(const std::string& msg, int code) {
  std::cerr << "domus: error: " << msg << "\n";
  return code;
}

int real_main(int argc, char** argv) {
  CLI::App app{"Domus: recognise furniture components (horizontal planes, vertical planes, legs) "
               "in one RGB-D view.",
               "domus"};
  app.set_version_flag("--version", std::string("domus ") + DOMUS_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 input or processing error, 2 usage error.");

  Common ec, rc;
  bool json = false;
  int indent = -1;
  auto* extract = app.add_subcommand("extract", "Level a cloud and extract its components");
  const Opts eo = add_common(extract, ec);
  extract->add_flag("--json", json, "Print one JSON object (and nothing else) on stdout");
  extract->add_option("--indent", indent, "Indent the JSON by this many spaces (default: one line)")
      ->check(CLI::Range(0, 16));

  std::string out;
  int view_px = 640;
  bool no_footprints = false;
  auto* render = app.add_subcommand("render", "Draw the top and side views of a cloud with its components");
  const Opts ro = add_common(render, rc);
  render->add_option("-o,--output", out, "PNG file to write")->required();
  render->add_option("--view-px", view_px, "Side of each of the two square views [pixels]")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  render->add_flag("--no-footprints", no_footprints, "Do not outline the footprints");

  if (argc >= 2 && argv[1][0] != '-' && std::string(argv[1]) != "extract" && std::string(argv[1]) != "render")
    return fail(std::string("unknown command '") + argv[1] + "' (expected extract or render)\n"
                "Run `domus --help` for more information.", 2);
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

  const bool is_extract = extract->parsed();
  const Common& c = is_extract ? ec : rc;
  const Opts& o = is_extract ? eo : ro;
  Prepared p;
  try {
    p = prepare(c, o);
  } catch (const UsageError& e) {
    return fail(e.what(), 2);
  } catch (const domus::Error& e) {  // parse_* of a name CLI11 already checked
    return fail(e.what(), 2);
  }

  try {
    if (is_extract) {
      if (json) {
        std::string text;
        {
          StdoutToStderr guard;
          text = domus::to_json(run(c, p), indent);
        }
        std::cout << text << std::endl;
      } else {
        print_summary(std::cout, run(c, p));
      }
    } else {
      domus::SceneResult r = run(c, p);
      domus::RenderParams rp;
      rp.view_px = view_px;
      rp.draw_footprints = !no_footprints;
      {  // -o out/x.png: create out/ when missing (a failure surfaces as render_png's error)
        std::error_code ec;
        const auto parent = std::filesystem::path(out).parent_path();
        if (!parent.empty() && !std::filesystem::exists(parent, ec)) std::filesystem::create_directories(parent, ec);
      }
      domus::render_png(r.base, r.extraction, out, rp);
      std::cout << "wrote " << out << " (" << 2 * view_px << " x " << view_px << "), "
                << r.extraction.components.size() << " components:";
      for (const auto& comp : r.extraction.components) std::cout << " " << comp.id;
      std::cout << std::endl;
    }
  } catch (const domus::Error& e) {
    return fail(e.what(), 1);
  }
  return 0;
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
