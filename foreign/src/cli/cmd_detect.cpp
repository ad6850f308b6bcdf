// `domus detect CLOUD [--models DIR]... [--json] [--render PNG]`: extraction + recognition
// (core paper §6) of one cloud; docs/recognition.md §5.
//
// The models are Prolog files (models/*.pl) checked by library(domus_models) in the embedded
// Prolog of this process (models_support.hpp); recognition runs in the C++ core, so the answer
// is the same as domus_recognise/3's. A new model file is picked up at the next run, no rebuild.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/model.hpp"
#include "domus/recognition.hpp"
#include "domus/render.hpp"
#include "models_support.hpp"

namespace domus::cli {
namespace {

namespace fs = std::filesystem;

struct Piece {
  std::string id;
  const Detection* d;
  const Hypothesis* h;  // best hypothesis, may be null
};

class DetectCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("detect", "Level a cloud, extract its components and recognise its furniture");
    opts_ = add_cloud_options(sub, args_);
    sub->add_option("--models", model_dirs_,
                    "Also load the model files (*.pl) of this directory (repeatable; a model of the same name replaces "
                    "the shipped one)");
    sub->add_flag("--no-default-models", no_defaults_, "Do not use the shipped models (only --models DIR)");
    auto* json = sub->add_flag("--json", json_, "Print one JSON object (and nothing else) on stdout");
    sub->add_option("--indent", indent_, "Indent the JSON by this many spaces (default: one line)")
        ->check(CLI::Range(0, 16))
        ->needs(json);  // (it was ignored without --json)
    sub->add_option("--render", render_, "Also write a PNG with the components coloured by recognised piece");
    sub->add_option("--candidate-threshold", rp_.candidate_threshold,
                    "Main-node similarity for a model to be a candidate")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    sub->add_option("--min-score", rp_.min_score, "Graph similarity below which a piece is 'unknown'")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    sub->add_option("--max-occlusion", rp_.max_occlusion,
                    "Largest hidden share of a model's smallest main plane (1 = no lower area test for planes not seen whole)")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    sub->add_option("--method", method_, "Component similarity: graph_paper (Eq. 6-8) or earlier_paper (Eq. 1-4)")
        ->check(CLI::IsMember({"graph_paper", "earlier_paper"}))->capture_default_str();
    return sub;
  }

  int run() override {
    Prepared p = prepare(args_, opts_);
    check_outputs({{"CLOUD", args_.cloud}, {"--transform", args_.transform_file}}, {{"--render", render_}});
    if (no_defaults_ && model_dirs_.empty()) throw UsageError("--no-default-models needs --models DIR");
    check_model_dirs(model_dirs_);
    rp_.similarity.method = method_ == "earlier_paper" ? SimilarityMethod::earlier_paper : SimilarityMethod::graph_paper;
    validate(rp_);
    if (!render_.empty()) p.pipeline.extraction.keep_indices = true;

    std::string text;
    {
      std::unique_ptr<StdoutToStderr> guard;
      if (json_) guard = std::make_unique<StdoutToStderr>();
      const std::vector<Model> models = load_models(model_dirs_, !no_defaults_);
      const SceneResult r = run_pipeline(args_, p);
      const Recognition rec = recognise(r, models, rp_);
      if (!render_.empty()) render(r, rec);
      text = json_ ? to_json_text(r, rec, models) : to_text(r, rec, models);
    }
    std::cout << text << std::endl;
    return 0;
  }

 private:
  static std::vector<Piece> pieces(const Recognition& rec) {
    std::vector<Piece> out;
    for (std::size_t i = 0; i < rec.detections.size(); ++i) {
      const Detection& d = rec.detections[i];
      out.push_back({"f" + std::to_string(i), &d,
                     d.best_hypothesis >= 0 ? &d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)] : nullptr});
    }
    return out;
  }

  static std::string view_name(const Piece& pc, const std::vector<Model>& ms) {
    if (!pc.h) return "none";
    return ms[static_cast<std::size_t>(pc.h->model)].views[static_cast<std::size_t>(pc.h->view)].name;
  }

  // The extraction's JSON (in its key order, as `domus extract --json` prints it) with
  // "furniture" added last.
  std::string to_json_text(const SceneResult& r, const Recognition& rec, const std::vector<Model>& ms) const {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(to_json(r));
    nlohmann::ordered_json fs = nlohmann::ordered_json::array();
    const auto& cs = r.extraction.components;
    for (const Piece& pc : pieces(rec)) {
      const Detection& d = *pc.d;
      nlohmann::ordered_json f;
      f["id"] = pc.id;
      f["class"] = d.label;
      f["score"] = d.score;
      f["view"] = view_name(pc, ms);
      f["main"] = cs[static_cast<std::size_t>(d.main_component)].id;
      f["main_seen"] = d.main_seen;
      nlohmann::ordered_json matches = nlohmann::ordered_json::array();
      if (pc.h) {
        const Model& m = ms[static_cast<std::size_t>(pc.h->model)];
        for (const VertexMatch& vm : pc.h->matches) {
          if (vm.component < 0) continue;
          matches.push_back({{"vertex", m.vertices[static_cast<std::size_t>(vm.vertex)].name},
                             {"component", cs[static_cast<std::size_t>(vm.component)].id},
                             {"similarity", vm.similarity}});
        }
      }
      f["matches"] = matches;
      f["position"] = {d.position.x(), d.position.y(), d.position.z()};
      f["yaw"] = d.yaw;
      nlohmann::ordered_json cands = nlohmann::ordered_json::array();
      for (const Candidate& c : d.candidates)
        cands.push_back({{"class", ms[static_cast<std::size_t>(c.model)].name},
                         {"score", c.score},
                         {"main_similarity", c.main_similarity}});
      f["candidates"] = cands;
      nlohmann::ordered_json adj = nlohmann::ordered_json::array();
      for (int a : d.adjacent) adj.push_back(cs[static_cast<std::size_t>(a)].id);
      f["adjacent"] = adj;
      if (d.part_of >= 0) f["part_of"] = "f" + std::to_string(d.part_of);
      fs.push_back(f);
    }
    j["furniture"] = fs;
    j["timing_ms"]["recognition"] = rec.ms;
    return j.dump(indent_);
  }

  static std::string to_text(const SceneResult& r, const Recognition& rec, const std::vector<Model>& ms) {
    std::ostringstream os;
    print_summary(os, r);
    const auto& cs = r.extraction.components;
    os << "furniture (" << rec.detections.size() << ", recognised in " << fmt("%.2f", rec.ms) << " ms):\n";
    // " vertex=component (similarity)" for each vertex of a hypothesis's view, "-" if unmatched
    auto matches = [&](const Hypothesis& h) {
      const Model& m = ms[static_cast<std::size_t>(h.model)];
      std::string out;
      for (const VertexMatch& vm : h.matches) {
        out += " " + m.vertices[static_cast<std::size_t>(vm.vertex)].name + "=" +
               (vm.component >= 0 ? cs[static_cast<std::size_t>(vm.component)].id : std::string("-"));
        if (vm.component >= 0) out += " (" + fmt("%.2f", vm.similarity) + ")";
      }
      return out;
    };
    for (const Piece& pc : pieces(rec)) {
      const Detection& d = *pc.d;
      os << "  " << pc.id << " " << d.label << " " << fmt("%.3f", d.score) << " view " << view_name(pc, ms)
         << (d.main_seen ? ", main " : ", top unseen, on ") << cs[static_cast<std::size_t>(d.main_component)].id << " at (" << fmt("%.2f", d.position.x())
         << ", " << fmt("%.2f", d.position.y()) << ", " << fmt("%.2f", d.position.z()) << ") m, yaw "
         << fmt("%.2f", d.yaw) << " rad" << (d.part_of >= 0 ? ", part of f" + std::to_string(d.part_of) : std::string())
         << "\n";
      if (pc.h) os << "     matches:" << matches(*pc.h) << "\n";
      os << "     candidates:";
      for (const Candidate& c : d.candidates) {
        os << " " << ms[static_cast<std::size_t>(c.model)].name << " " << fmt("%.3f", c.score) << " (node "
           << fmt("%.2f", c.main_similarity) << ")";
        if (c.best_hypothesis < 0) os << " no match";
      }
      os << "\n";
      // The runner-ups' best hypotheses, or why none of their views was consistent: why they lost.
      for (const Candidate& c : d.candidates) {
        if (c.best_hypothesis < 0) {
          std::vector<std::string> reasons;
          for (const Hypothesis& h : d.hypotheses)
            if (h.model == c.model && std::find(reasons.begin(), reasons.end(), h.reason) == reasons.end())
              reasons.push_back(h.reason);
          os << "     " << ms[static_cast<std::size_t>(c.model)].name << " no match:";
          for (std::size_t k = 0; k < reasons.size(); ++k) os << (k ? "; " : " ") << reasons[k];
          os << "\n";
          continue;
        }
        if (c.best_hypothesis == d.best_hypothesis) continue;
        const Hypothesis& h = d.hypotheses[static_cast<std::size_t>(c.best_hypothesis)];
        const Model& m = ms[static_cast<std::size_t>(h.model)];
        os << "     " << m.name << " " << m.views[static_cast<std::size_t>(h.view)].name << ":" << matches(h) << "\n";
      }
    }
    std::string s = os.str();
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }

  void render(const SceneResult& r, const Recognition& rec) const {
    make_parent_dir(render_);
    render_pieces(r, rec, render_);
  }

  CloudArgs args_;
  CloudOptions opts_;
  std::vector<std::string> model_dirs_;
  bool no_defaults_ = false;
  bool json_ = false;
  int indent_ = -1;
  std::string render_;
  std::string method_ = "graph_paper";
  RecognitionParams rp_;
};

}  // namespace

DOMUS_REGISTER_COMMAND(DetectCommand);

}  // namespace domus::cli
