// `domus eval-extract DIR`: the extraction on a simulated dataset (scene_*.pcd + .json from
// `domus simulate --random`) against its ground truth: per component type precision, recall,
// height and area errors, and recall against distance and occlusion (docs/evaluation.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include <nlohmann/json.hpp>

#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/sim_eval.hpp"

namespace domus::cli {
namespace {

class EvalExtractCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("eval-extract",
                                   "Evaluate the extraction on a simulated dataset (DIR from `domus simulate --random`)");
    sub->add_option("DIR", dir_, "Directory with STEM.pcd + STEM.json pairs")->required();
    sub->add_option("--levelling", levelling_,
                    "given (the true transform), estimated (from the data), or both")
        ->check(CLI::IsMember({"given", "estimated", "both"}))
        ->capture_default_str();
    sub->add_option("--plots", plots_, "Write recall/height-error charts (PNG) into this directory");
    sub->add_option("--limit", limit_, "Evaluate at most this many scenes")->check(CLI::Range(1, 100000000));
    sub->add_flag("--json", json_, "Print one JSON object (and nothing else) on stdout");
    sub->add_flag("-q,--quiet", quiet_, "No progress on stderr");
    sub->add_option("--param", params_, "Extraction or levelling parameter name=value (repeatable)")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    return sub;
  }

  int run() override {
    PipelineOptions base;
    set_params(base.extraction, base.levelling, params_);
    namespace fs = std::filesystem;
    // the plots' directory before the work, not after it
    if (!plots_.empty()) {
      std::error_code ec;
      fs::create_directories(plots_, ec);
      if (!fs::is_directory(plots_)) throw UsageError("--plots " + plots_ + ": not a directory, and cannot be made one");
    }
    const std::vector<std::string> stems = sim::dataset_stems(dir_, limit_ > 0 ? std::size_t(limit_) : 0);

    std::vector<std::string> modes;
    if (levelling_ != "estimated") modes.push_back("given");
    if (levelling_ != "given") modes.push_back("estimated");
    std::vector<std::vector<sim::SceneEvaluation>> evals(modes.size());
    {
      std::optional<StdoutToStderr> guard;
      if (json_) guard.emplace();
      Progress progress("domus eval-extract", stems.size(), quiet_);
      for (std::size_t i = 0; i < stems.size(); ++i) {
        const sim::GroundTruth truth = sim::load_truth(stems[i] + ".json");
        std::string why;
        const std::optional<Cloud> seen = sim::load_scene_cloud(stems[i] + ".pcd", why);
        if (!seen) {  // a camera that saw nothing: a failed scene in every mode
          for (std::size_t m = 0; m < modes.size(); ++m) {
            sim::SceneEvaluation ev;
            ev.scene = truth.name;
            ev.failed = true;
            ev.error = why;
            ev.levelling = modes[m];
            evals[m].push_back(ev);
          }
          progress.step(i + 1);
          continue;
        }
        const Cloud& cloud = *seen;
        for (std::size_t m = 0; m < modes.size(); ++m) {
          PipelineOptions o = base;
          if (modes[m] == "given") o.transform = truth.sensor_to_base;
          else o.levelling.frame = InputFrame::optical;  // the simulator's clouds are optical
          evals[m].push_back(sim::evaluate_scene(cloud, truth, o));
        }
        progress.step(i + 1);
      }
    }
    // Why each failed scene failed (the summary only counts them), and no success when none
    // could be evaluated with any levelling.
    bool any_ok = false;
    for (std::size_t m = 0; m < modes.size(); ++m)
      for (std::size_t i = 0; i < evals[m].size(); ++i) {
        if (!evals[m][i].failed) { any_ok = true; continue; }
        std::cerr << "domus eval-extract: " << fs::path(stems[i]).filename().string() << " (levelling " << modes[m]
                  << ") failed: " << evals[m][i].error << "\n";
      }
    if (!stems.empty() && !any_ok) throw Error(ErrorKind::domain, "every scene of " + dir_ + " failed", dir_);
    std::vector<sim::EvalSummary> sums;
    for (std::size_t m = 0; m < modes.size(); ++m) sums.push_back(sim::summarise(evals[m], modes[m]));
    if (!plots_.empty()) {
      sim::plot_recall(sums, true, (fs::path(plots_) / "sim_recall_distance.png").string());
      sim::plot_recall(sums, false, (fs::path(plots_) / "sim_recall_occlusion.png").string());
      sim::plot_height_error(sums, (fs::path(plots_) / "sim_height_error.png").string());
    }
    if (json_) {
      // the name escaped (a quote or a backslash in it made invalid JSON), invalid UTF-8 replaced
      std::string out = "{\"dataset\":" + nlohmann::json(dir_).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
                        ",\"results\":[";
      for (std::size_t m = 0; m < sums.size(); ++m) out += (m ? "," : "") + sim::to_json(sums[m]);
      std::cout << out << "]}" << std::endl;
      return 0;
    }
    for (const auto& s : sums) print(s);
    return 0;
  }

 private:
  static void print(const sim::EvalSummary& s) {
    std::printf("levelling %s: %zu scenes (%zu failed), process() median %.1f ms\n", s.levelling.c_str(), s.scenes,
                s.failed, s.ms_median);
    std::printf("  %-10s %6s %6s %6s %6s %6s %6s %6s %6s %6s %9s %9s %8s %8s\n", "type", "comps", "prec", "p.furn",
                "purity", "recall", "found", "detect", "dup", "wrong", "h.med[cm]", "h.p90[cm]", "a.med", "a.p90");
    // nothing to count: n/a (a share), or no found part to measure (an error)
    for (const auto& t : s.types) {
      const bool heights = t.height_err_m.n > 0, areas = t.area_rel_err.n > 0;
      std::printf("  %-10s %6zu %6s %6s %6s %6s %6zu %6zu %6zu %6zu %9s %9s %8s %8s\n", t.type.c_str(), t.components,
                  fmt_or_na("%.3f", t.precision).c_str(), fmt_or_na("%.3f", t.precision_furniture).c_str(),
                  fmt_or_na("%.3f", t.purity).c_str(), fmt_or_na("%.3f", t.recall).c_str(), t.found, t.detectable,
                  t.duplicate, t.wrong_type + t.floor + t.mixed,
                  fmt_or_na("%.2f", 100 * t.height_err_m.median, heights).c_str(),
                  fmt_or_na("%.2f", 100 * t.height_err_m.p90, heights).c_str(),
                  fmt_or_na("%.3f", t.area_rel_err.median, areas).c_str(),
                  fmt_or_na("%.3f", t.area_rel_err.p90, areas).c_str());
    }
    std::printf("  not correct:");
    for (const auto& t : s.types) {
      std::printf("\n    %-10s", t.type.c_str());
      for (const auto& [k, n] : t.errors) std::printf("  %s %zu", k.c_str(), n);
    }
    std::printf("\n  recall by distance [m]:");
    for (const auto& t : s.types) {
      std::printf("\n    %-10s", t.type.c_str());
      for (const auto& b : t.by_distance)
        if (b.detectable) std::printf("  %.1f-%.1f %.2f (%zu)", b.lo, std::min(b.hi, 9.9), b.recall, b.detectable);
    }
    std::printf("\n  recall by occlusion:");
    for (const auto& t : s.types) {
      std::printf("\n    %-10s", t.type.c_str());
      for (const auto& b : t.by_occlusion)
        if (b.detectable) std::printf("  %.1f-%.1f %.2f (%zu)", b.lo, std::min(b.hi, 1.0), b.recall, b.detectable);
    }
    std::printf("\n");
  }
  std::string dir_, levelling_ = "both", plots_;
  long limit_ = 0;
  bool json_ = false, quiet_ = false;
  std::vector<std::string> params_;
};

}  // namespace

DOMUS_REGISTER_COMMAND(EvalExtractCommand);

}  // namespace domus::cli
