// `domus simulate`: a labelled cloud and its ground truth from a scene description, or a
// random dataset from a seed (docs/simulation.md).
#include <filesystem>
#include <iostream>
#include <string>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/simulate.hpp"

namespace domus::cli {
namespace {

std::string strip_extension(const std::string& out) {
  const std::string e = lower_extension(out);
  if (e == "pcd" || e == "json") return out.substr(0, out.size() - e.size() - 1);
  return out;
}

class SimulateCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "simulate",
        "Render a labelled Kinect-like cloud (PCD with label) and its ground truth (JSON) from a "
        "scene description, or a random dataset");
    scene_opt_ = sub->add_option("SCENE", scene_, "Scene description (JSON, see docs/simulation.md)");
    out_opt_ = sub->add_option("-o,--output", out_,
                               "Output stem: writes STEM.pcd and STEM.json (a .pcd/.json extension is dropped)");
    random_opt_ = sub->add_option("--random", random_, "Make this many random scenes instead")
                      ->check(CLI::Range(1, 1000000));
    sub->add_option("--seed", seed_, "Seed of the random dataset (scene i uses seed S*1000003+i)")
        ->capture_default_str();
    dir_opt_ = sub->add_option("--out", dir_, "Directory of the random dataset (scene_NNNN.pcd/.json)");
    sub->add_flag("--no-noise", no_noise_, "Switch the sensor model off (exact depths, range limits kept)");
    sub->add_flag("--write-scene", write_scene_, "Also write the description as STEM.scene.json");
    sub->add_flag("--png", png_, "Also write STEM.png: the depth image beside the label image");
    sub->add_flag("-q,--quiet", quiet_, "No progress on stderr");
    random_opt_->excludes(scene_opt_);
    random_opt_->needs(dir_opt_);
    dir_opt_->needs(random_opt_);
    out_opt_->excludes(random_opt_);
    return sub;
  }

  // simulate(s), its errors naming `what` (the scene file, or a random scene's name): the
  // renderer's checks (a wall's ends, the camera's pitch) do not know the file.
  static sim::SimResult simulated(const sim::SceneDescription& s, const std::string& what) {
    try {
      return sim::simulate(s);
    } catch (const Error& e) {
      throw Error(e.kind(), what + ": " + e.what(), e.culprit());
    }
  }

  int run() override {
    if (random_opt_->count() == 0) {
      if (scene_.empty()) throw UsageError("simulate needs SCENE (a JSON description) or --random N --out DIR");
      if (out_.empty()) throw UsageError("simulate SCENE needs -o STEM");
      // a stem of files, not a directory (-o dir/ wrote the hidden files dir/.pcd and dir/.json)
      if (out_.back() == '/' || std::filesystem::is_directory(out_))
        throw UsageError("-o " + out_ + " is a directory: give the stem of the files to write, e.g. " +
                         (std::filesystem::path(out_) / "scene").string());
      const std::string stem = strip_extension(out_);
      // none of the files written may be the scene description (the .scene.json is written only
      // with --write-scene, the .png only with --png)
      check_outputs({{"SCENE", scene_}}, {{"-o", stem + ".pcd"},
                                          {"-o", stem + ".json"},
                                          {"--write-scene", write_scene_ ? stem + ".scene.json" : ""},
                                          {"--png", png_ ? stem + ".png" : ""}});
      sim::SceneDescription s = sim::load_scene(scene_);
      if (no_noise_) s.sensor.enabled = false;
      const auto r = simulated(s, scene_);
      for (const auto& w : r.warnings) warn(scene_ + ": " + w);
      if (r.cloud.count_valid() == 0)  // the camera looks past everything (pitch, pose, principal point)
        warn(scene_ + ": the camera sees nothing: every pixel of " + stem + ".pcd is invalid (check its pose, pitch "
             "and intrinsics); eval counts such a scene as failed");
      make_parent_dir(stem + ".pcd");
      sim::write_outputs(r, stem);
      if (write_scene_) write_text(stem + ".scene.json", sim::to_json(s));
      if (png_) sim::write_label_png(r, stem + ".png");
      std::cout << "wrote " << stem << ".pcd and " << stem << ".json (" << r.cloud.count_valid() << " valid points, "
                << fmt("%.1f", r.render_ms) << " ms render, " << fmt("%.1f", r.truth_ms) << " ms truth)" << std::endl;
      return 0;
    }
    std::filesystem::create_directories(dir_);
    std::vector<std::string> warned;  // a random scene's first warning (the generator should give none)
    {
      Progress progress("domus simulate", static_cast<std::size_t>(random_), quiet_);
      for (long i = 0; i < random_; ++i) {
        sim::SceneDescription s = sim::random_scene(std::uint64_t(seed_) * 1000003ull + std::uint64_t(i));
        char name[32];
        std::snprintf(name, sizeof name, "scene_%04ld", i);
        s.name = name;
        if (no_noise_) s.sensor.enabled = false;
        const auto r = simulated(s, name);
        if (!r.warnings.empty()) warned.push_back(std::string(name) + ": " + r.warnings.front());
        const std::string stem = (std::filesystem::path(dir_) / name).string();
        sim::write_outputs(r, stem);
        if (write_scene_) write_text(stem + ".scene.json", sim::to_json(s));
        if (png_) sim::write_label_png(r, stem + ".png");
        progress.step(static_cast<std::size_t>(i) + 1);
      }
    }
    if (!warned.empty())
      warn(std::to_string(warned.size()) + " of " + std::to_string(random_) + " random scenes may not be what was meant, " +
           warned.front() + (warned.size() > 1 ? " (and others)" : ""));
    // Scenes of an earlier, larger run left in DIR: `domus eval DIR` would count them too.
    std::size_t stale = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      const std::string f = e.path().filename().string();
      long k = -1;
      char tail[8] = {0};
      if (std::sscanf(f.c_str(), "scene_%ld.%7s", &k, tail) == 2 && std::string(tail) == "pcd" && k >= random_) ++stale;
    }
    if (stale > 0) {
      char first[32];
      std::snprintf(first, sizeof first, "scene_%04ld", random_);
      warn(dir_ + " also holds " + std::to_string(stale) + " scene(s) of an earlier run (" + first +
           " and after): `domus eval` would count them; use a new directory");
    }
    std::cout << "wrote " << random_ << " scenes to " << dir_ << std::endl;
    return 0;
  }

 private:
  static void write_text(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw Error(ErrorKind::permission, "cannot write '" + path + "'", path);
    std::fputs(text.c_str(), f);
    std::fputc('\n', f);
    std::fclose(f);
  }
  std::string scene_, out_, dir_;
  long random_ = 0;
  long seed_ = 1;
  bool no_noise_ = false, write_scene_ = false, quiet_ = false, png_ = false;
  CLI::Option *scene_opt_ = nullptr, *out_opt_ = nullptr, *random_opt_ = nullptr, *dir_opt_ = nullptr;
};

}  // namespace

DOMUS_REGISTER_COMMAND(SimulateCommand);

}  // namespace domus::cli
