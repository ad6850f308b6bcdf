// `domus eval DIR [--json]`: the recognition on a simulated dataset (scene_*.pcd + .json from
// `domus simulate --random`) against its ground truth: confusion matrix, per-class precision,
// recall and F1, position and yaw errors, accuracy against the main plane's occlusion
// (docs/evaluation.md, "Recognition").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/rec_eval.hpp"
#include "models_support.hpp"

namespace domus::cli {
namespace {

class EvalCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "eval", "Evaluate the recognition on a simulated dataset (DIR from `domus simulate --random`)");
    sub->add_option("DIR", dir_, "Directory with STEM.pcd + STEM.json pairs")->required();
    sub->add_option("--models", model_dirs_, "Also load the model files (*.pl) of this directory (repeatable)");
    sub->add_option("--max-occlusion", max_occlusion_,
                    "The headline tables leave out pieces whose main plane is more hidden than this (the paper's "
                    "stated limit: 0.5)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    sub->add_option("--limit", limit_, "Evaluate at most this many scenes")->check(CLI::Range(1, 100000000));
    sub->add_flag("--json", json_, "Print one JSON object (and nothing else) on stdout");
    sub->add_flag("--errors", errors_, "Also list every piece not recognised and every extra detection");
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
    base.extraction.keep_indices = true;
    check_model_dirs(model_dirs_);  // before the dataset is listed: both are arguments to check
    const std::vector<std::string> stems = sim::dataset_stems(dir_, limit_ > 0 ? std::size_t(limit_) : 0);

    std::vector<sim::RecognitionSceneEval> evals;
    {
      std::optional<StdoutToStderr> guard;
      if (json_) guard.emplace();
      const std::vector<Model> models = load_models(model_dirs_, true);
      const RecognitionParams rp;
      Progress progress("domus eval", stems.size(), quiet_);
      for (std::size_t i = 0; i < stems.size(); ++i) {
        const sim::GroundTruth truth = sim::load_truth(stems[i] + ".json");
        sim::RecognitionSceneEval ev;
        const std::optional<Cloud> seen = sim::load_scene_cloud(stems[i] + ".pcd", ev.error);
        if (!seen) {  // a camera that saw nothing: a failed scene, like one not levelled
          ev.scene = truth.name;
          ev.failed = true;
          evals.push_back(ev);
          progress.step(i + 1);
          continue;
        }
        const Cloud& cloud = *seen;
        // The true transform: positions and yaws are compared in the simulator's world frame,
        // which is the base frame only when the levelling is the true one.
        PipelineOptions o = base;
        o.transform = truth.sensor_to_base;
        const auto t0 = std::chrono::steady_clock::now();
        SceneResult r;
        try {
          r = process(cloud, o);
        } catch (const Error& e) {
          ev.scene = truth.name;
          ev.failed = true;
          ev.error = e.what();
          evals.push_back(ev);
          progress.step(i + 1);
          continue;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const Recognition rec = recognise(r, models, rp);
        ev = sim::evaluate_recognition(cloud, truth, r, rec, models, effective_params(cloud, o.extraction));
        ev.process_ms = ms;
        evals.push_back(std::move(ev));
        progress.step(i + 1);
      }
    }
    // Why each failed scene failed (the summary only counts them), and no success when none
    // could be evaluated.
    std::size_t failed = 0;
    for (const auto& e : evals)
      if (e.failed) {
        ++failed;
        std::cerr << "domus eval: " << e.scene << " failed: " << e.error << "\n";
      }
    if (!evals.empty() && failed == evals.size())
      throw Error(ErrorKind::domain, "every scene of " + dir_ + " failed (" + evals.front().error + ")", dir_);
    const sim::RecognitionSummary within = sim::summarise_recognition(evals, max_occlusion_);
    const sim::RecognitionSummary all = sim::summarise_recognition(evals, 1.0);
    if (json_) {
      // (the name first, in full: a name that is not UTF-8 threw half way through the object)
      const std::string name = nlohmann::json(dir_).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::cout << "{\"dataset\":" + name + ",\"within\":" + sim::to_json(within) + ",\"all\":" + sim::to_json(all) + "}"
                << std::endl;
      return 0;
    }
    std::printf("%zu scenes (%zu failed); extraction median %.1f ms, recognition median %.2f ms\n", within.scenes,
                within.failed, within.process_ms_median, within.recognition_ms_median);
    print(within);
    print(all);
    std::printf("accuracy against the main plane's occlusion (every evaluable piece):\n");
    for (const auto& b : all.by_occlusion)
      std::printf("  %3.0f-%3.0f %%  %5s  (%zu of %zu)\n", 100 * b.lo, 100 * b.hi, fmt_or_na("%.3f", b.accuracy).c_str(),
                  b.correct, b.pieces);
    if (errors_) {
      // each list says "none" rather than leaving its heading empty
      std::size_t listed = 0;
      auto end_list = [&listed] {
        if (listed == 0) std::printf("  none\n");
        listed = 0;
      };
      std::printf("pieces not recognised (occlusion <= %.2f):\n", max_occlusion_);
      for (const auto& e : evals)
        for (const auto& p : e.pieces) {
          if (!p.evaluable || p.occlusion > max_occlusion_ || p.predicted == p.cls) continue;
          ++listed;
          std::printf("  %s #%u %s -> %s (score %.3f, occlusion %.2f, %.1f m%s)%s%s\n", e.scene.c_str(), p.instance,
                      p.cls.c_str(), p.predicted.c_str(), p.score, p.occlusion, p.distance_m,
                      p.extracted ? "" : ", main plane not extracted", p.detail.empty() ? "" : "\n      ",
                      p.detail.c_str());
        }
      end_list();
      std::printf("extra detections:\n");
      for (const auto& e : evals)
        for (const auto& x : e.extras) {
          ++listed;
          std::printf("  %s %s on %s %s (score %.3f, occlusion %.2f)\n", e.scene.c_str(), x.predicted.c_str(),
                      x.on.c_str(), x.part.c_str(), x.score, x.occlusion);
        }
      end_list();
      std::printf("correct pieces with position error > 5 cm or yaw error > 20 deg:\n");
      for (const auto& e : evals)
        for (const auto& p : e.pieces) {
          if (p.predicted != p.cls || (p.position_err_m <= 0.05 && p.yaw_err_deg <= 20)) continue;
          ++listed;
          std::printf("  %s #%u %s position %.1f cm, yaw %.1f deg%s (occlusion %.2f)\n", e.scene.c_str(), p.instance,
                      p.cls.c_str(), 100 * p.position_err_m, p.yaw_err_deg,
                      p.yaw_from_vertices ? "" : " (from the plane)", p.occlusion);
        }
      end_list();
    }
    return 0;
  }

 private:
  static void print(const sim::RecognitionSummary& s) {
    std::printf("\npieces with main-plane occlusion <= %.0f %%: %zu, correct %zu (%s)\n", 100 * s.max_occlusion,
                s.pieces, s.correct, fmt_or_na("%.3f", double(s.correct) / double(s.pieces), s.pieces > 0).c_str());
    std::printf("  confusion (rows: truth, columns: answer)\n  %-16s", "");
    for (const auto& c : s.columns) std::printf(" %8.8s", c.c_str());
    std::printf("\n");
    for (std::size_t r = 0; r < s.confusion.size(); ++r) {
      std::printf("  %-16s", s.rows[r].c_str());
      for (std::size_t c = 0; c < s.columns.size(); ++c) std::printf(" %8zu", s.confusion[r][c]);
      std::printf("\n");
    }
    std::printf("  %-16s %6s %6s %6s %6s %6s %6s %9s %9s %8s %8s\n", "class", "truth", "found", "right", "prec",
                "recall", "F1", "pos.med", "pos.p90", "yaw.med", "yaw.p90");
    // undefined scores (no piece or no detection of the class) and errors of no correct piece: n/a
    for (const auto& c : s.per_class) {
      const bool any = c.position_err_m.n > 0;
      std::printf("  %-16s %6zu %6zu %6zu %6s %6s %6s %9s %9s %8s %8s\n", c.cls.c_str(), c.truth, c.predicted,
                  c.correct, fmt_or_na("%.3f", c.precision).c_str(), fmt_or_na("%.3f", c.recall).c_str(),
                  fmt_or_na("%.3f", c.f1).c_str(), fmt_or_na("%.1fcm", 100 * c.position_err_m.median, any).c_str(),
                  fmt_or_na("%.1fcm", 100 * c.position_err_m.p90, any).c_str(),
                  fmt_or_na("%.1fdg", c.yaw_err_deg.median, any).c_str(),
                  fmt_or_na("%.1fdg", c.yaw_err_deg.p90, any).c_str());
    }
    const bool any = s.position_err_m.n > 0;
    std::printf("  all: position error median %s, p90 %s; yaw error median %s, p90 %s "
                "(%s of yaws from matched vertices)\n",
                fmt_or_na("%.1f cm", 100 * s.position_err_m.median, any).c_str(),
                fmt_or_na("%.1f cm", 100 * s.position_err_m.p90, any).c_str(),
                fmt_or_na("%.1f deg", s.yaw_err_deg.median, any).c_str(),
                fmt_or_na("%.1f deg", s.yaw_err_deg.p90, any).c_str(),
                fmt_or_na("%.0f %%", 100 * s.yaw_from_vertices_share, any).c_str());
  }

  std::string dir_;
  std::vector<std::string> model_dirs_, params_;
  double max_occlusion_ = 0.5;
  long limit_ = 0;
  bool json_ = false, errors_ = false, quiet_ = false;
};

}  // namespace

DOMUS_REGISTER_COMMAND(EvalCommand);

}  // namespace domus::cli
