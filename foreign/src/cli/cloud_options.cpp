// The options every command uses to read one cloud, and the shared output helpers.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/levelling.hpp"

namespace domus::cli {

std::vector<std::unique_ptr<Command>>& commands() {
  static std::vector<std::unique_ptr<Command>> all;
  return all;
}




// Options shared by both subcommands.


CloudOptions add_cloud_options(CLI::App* sub, CloudArgs& c, bool positional) {
  CloudOptions o;
  const char* what = "Point cloud (.pcd, .ply) or 16-bit depth image (.png)";
  if (positional)
    sub->add_option("CLOUD", c.cloud, what)->required();
  else
    sub->add_option("--cloud", c.cloud, what);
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

static bool finite_positive(double v) { return std::isfinite(v) && v > 0; }

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return e;
}

void warn(const std::string& msg) { std::cerr << "domus: warning: " << msg << "\n"; }

Progress::Progress(std::string what, std::size_t total, bool quiet)
    : what_(std::move(what)), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (open_) std::cerr << std::endl;
}

void Progress::step(std::size_t done) {
  if (quiet_ || total_ == 0 || done == 0) return;
  const std::string line = what_ + ": " + std::to_string(done) + "/" + std::to_string(total_) + " scenes";
  if (tty_) {
    std::cerr << "\r" << line << std::flush;
    open_ = true;
  } else if (done == total_ || (done * 10) / total_ != ((done - 1) * 10) / total_) {
    std::cerr << line << std::endl;  // each tenth done, and the end
  }
}

// Whether a and b name one file: equivalent() when both exist, else the same normalised path.
static bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code e1, e2;
  if (fs::exists(a, e1) && fs::exists(b, e2)) {
    std::error_code e;
    const bool eq = fs::equivalent(a, b, e);
    if (!e) return eq;
  }
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, e1), e1), pb = fs::weakly_canonical(fs::absolute(b, e2), e2);
  return !e1 && !e2 ? pa == pb : fs::path(a).lexically_normal() == fs::path(b).lexically_normal();
}

void check_outputs(const std::vector<FileArg>& inputs, const std::vector<FileArg>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [oname, opath] = outputs[i];
    if (opath.empty()) continue;
    for (const auto& [iname, ipath] : inputs)
      if (!ipath.empty() && same_file(opath, ipath))
        throw UsageError(oname + " " + opath + " is the input " + iname + ": the command would overwrite it");
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].second.empty() && same_file(opath, outputs[j].second))
        throw UsageError(oname + " and " + outputs[j].first + " are the same file " + opath);
  }
}


Prepared prepare(const CloudArgs& c, const CloudOptions& o) {
  Prepared p;
  p.pipeline.levelling.frame = domus::parse_input_frame(c.frame);
  if (c.camera_height_m) {
    if (!finite_positive(*c.camera_height_m) || *c.camera_height_m > 10)  // the core's bound (levelling.cpp)
      throw UsageError("--camera-height must be in (0, 10] m");
    p.pipeline.camera_height_m = *c.camera_height_m;
    p.pipeline.camera_pitch_deg = c.pitch_deg.value_or(0.0);
  }
  if (c.pitch_deg && !(std::isfinite(*c.pitch_deg) && std::abs(*c.pitch_deg) <= 90))
    throw UsageError("--pitch must be in [-90, 90] deg");
  if (o.frame->count() > 0 && (o.transform->count() > 0 || o.height->count() > 0))
    warn("--frame is ignored with --transform or --camera-height");
  set_params(p.pipeline.extraction, p.pipeline.levelling, c.params);

  const std::string ext = lower_extension(c.cloud);
  p.depth_png = ext == "png";
  bool depth_given = false;
  for (auto* d : o.depth) depth_given = depth_given || d->count() > 0;
  if (depth_given && !p.depth_png) warn("the depth image options are ignored for a ." + ext + " file");
  if (p.depth_png) {
    p.depth.fx = c.fx;
    p.depth.fy = c.fy;
    p.depth.cx = c.cx;
    p.depth.cy = c.cy;
    p.depth.encoding = domus::parse_depth_encoding(c.depth_encoding);
    if (c.depth_scale_m) p.depth.depth_scale_m = *c.depth_scale_m;
    if (c.max_depth_m) p.depth.max_depth_m = *c.max_depth_m;
    // the core's bounds, as usage errors naming the option
    try {
      domus::validate(p.depth);
    } catch (const domus::Error& e) {
      const std::string& f = e.culprit();
      const std::string flag = f == "depth_scale_m" ? "--depth-scale" : f == "max_depth_m" ? "--max-depth" : "--" + f;
      throw UsageError(e.what_naming(flag));
    }
    if (p.depth.encoding == domus::DepthEncoding::scale && !c.depth_scale_m)
      throw UsageError("--depth-encoding scale needs --depth-scale");
    if (p.depth.encoding != domus::DepthEncoding::scale && c.depth_scale_m)
      warn("--depth-scale is ignored without --depth-encoding scale");
  }
  return p;
}

SceneResult run_pipeline(const CloudArgs& c, Prepared& p) {
  if (!c.transform_file.empty()) p.pipeline.transform = domus::read_transform_file(c.transform_file);
  const domus::Cloud cloud =
      p.depth_png ? domus::load_depth_png(c.cloud, p.depth) : domus::load_cloud(c.cloud);
  if (cloud.mesh_faces > 0)  // a sparse set of vertices, not a scan: most thresholds fail on it
    warn(c.cloud + " is a mesh (" + std::to_string(cloud.mesh_faces) + " faces): only its " +
         std::to_string(cloud.size()) + " vertices are read, as points; `domus learn NAME --mesh " + c.cloud +
         "` renders views of a mesh");
  return domus::process(cloud, p.pipeline);
}

StdoutToStderr::StdoutToStderr() {
  std::cout.flush();
  std::fflush(stdout);
  saved_ = ::dup(1);
  if (saved_ >= 0) ::dup2(2, 1);
}

StdoutToStderr::~StdoutToStderr() {
  std::cout.flush();
  std::fflush(stdout);
  if (saved_ >= 0) {
    ::dup2(saved_, 1);
    ::close(saved_);
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string fmt_or_na(const char* f, double v, bool defined) {
  return defined && !std::isnan(v) ? fmt(f, v) : std::string("n/a");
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


void make_parent_dir(const std::string& path) {
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::exists(parent, ec)) std::filesystem::create_directories(parent, ec);
}

}  // namespace domus::cli
