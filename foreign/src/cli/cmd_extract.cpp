// `domus extract` (components of one cloud, as text or JSON) and `domus render` (a PNG).
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "domus/error.hpp"
#include "domus/recognition.hpp"
#include "domus/render.hpp"
#include "models_support.hpp"

namespace domus::cli {
namespace {

class ExtractCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("extract", "Level a cloud and extract its components");
    opts_ = add_cloud_options(sub, args_);
    auto* json = sub->add_flag("--json", json_, "Print one JSON object (and nothing else) on stdout");
    sub->add_option("--indent", indent_, "Indent the JSON by this many spaces (default: one line)")
        ->check(CLI::Range(0, 16))
        ->needs(json);  // (it was ignored without --json)
    return sub;
  }
  int run() override {
    Prepared p = prepare(args_, opts_);
    if (json_) {
      std::string text;
      {
        StdoutToStderr guard;
        text = to_json(run_pipeline(args_, p), indent_);
      }
      std::cout << text << std::endl;
    } else {
      print_summary(std::cout, run_pipeline(args_, p));
    }
    return 0;
  }

 private:
  CloudArgs args_;
  CloudOptions opts_;
  bool json_ = false;
  int indent_ = -1;
};

class RenderCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("render", "Draw the top and side views of a cloud with its components");
    opts_ = add_cloud_options(sub, args_);
    sub->add_option("-o,--output", out_, "PNG file to write")->required();
    sub->add_option("--view-px", view_px_, "Side of each of the two square views [pixels]")
        ->check(CLI::Range(64, 8192))
        ->capture_default_str();
    sub->add_flag("--no-footprints", no_footprints_, "Do not outline the footprints");
    sub->add_flag("--furniture", furniture_,
                  "Recognise the furniture (as `domus detect`) and colour the components by recognised piece");
    sub->add_option("--models", model_dirs_, "With --furniture: also load the model files (*.pl) of this directory")
        ->needs("--furniture");
    return sub;
  }
  int run() override {
    Prepared p = prepare(args_, opts_);
    check_outputs({{"CLOUD", args_.cloud}, {"--transform", args_.transform_file}}, {{"-o", out_}});
    if (lower_extension(out_) != "png") warn("-o " + out_ + ": the file is a PNG image whatever its name");
    if (furniture_) p.pipeline.extraction.keep_indices = true;
    const std::vector<Model> models = furniture_ ? load_models(model_dirs_, true) : std::vector<Model>{};
    SceneResult r = run_pipeline(args_, p);
    RenderParams rp;
    rp.view_px = view_px_;
    rp.draw_footprints = !no_footprints_;
    make_parent_dir(out_);
    if (furniture_) {
      const Recognition rec = recognise(r, models, RecognitionParams{});
      const std::size_t n = render_pieces(r, rec, out_, rp);
      std::cout << "wrote " << out_ << " (" << 2 * view_px_ << " x " << view_px_ << "), " << n << " pieces:";
      for (std::size_t i = 0; i < rec.detections.size(); ++i)
        if (rec.detections[i].label != "unknown") std::cout << " f" << i << " " << rec.detections[i].label;
      std::cout << std::endl;
      return 0;
    }
    render_png(r.base, r.extraction, out_, rp);
    std::cout << "wrote " << out_ << " (" << 2 * view_px_ << " x " << view_px_ << "), "
              << r.extraction.components.size() << " components:";
    for (const auto& comp : r.extraction.components) std::cout << " " << comp.id;
    std::cout << std::endl;
    return 0;
  }

 private:
  CloudArgs args_;
  CloudOptions opts_;
  std::string out_;
  int view_px_ = 640;
  bool no_footprints_ = false;
  bool furniture_ = false;
  std::vector<std::string> model_dirs_;
};

}  // namespace

DOMUS_REGISTER_COMMAND(ExtractCommand);
DOMUS_REGISTER_COMMAND(RenderCommand);

}  // namespace domus::cli
