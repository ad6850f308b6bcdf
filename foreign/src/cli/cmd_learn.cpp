// `domus learn NAME (--views A.pcd B.pcd ... | --mesh sofa.ply) -o models/NAME.pl`: a model of
// one particular piece learned from several views of it (core paper §4, §5.2; docs/learning.md).
// The views are levelled, registered with ICP onto the growing merged cloud, voxel downsampled;
// the merged components make the graph, and each epsilon is the largest deviation across the
// single views. The file written is loaded through library(domus_models)'s checker before it
// replaces OUT, so a file this command writes always loads.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "models_support.hpp"
#include "domus/error.hpp"
#include "domus/input.hpp"
#include "domus/kb.hpp"
#include "domus/learn.hpp"
#include "domus/output.hpp"
#include "domus/render.hpp"
#include "kb_support.hpp"

namespace domus::cli {
namespace {

namespace fs = std::filesystem;

class LearnCommand : public Command {
 public:
  CLI::App* setup(CLI::App& app) override {
    auto* sub = app.add_subcommand("learn",
                                   "Learn the model of one piece of furniture from several views of it (or a mesh) "
                                   "and write it as a model file (docs/learning.md)");
    sub->add_option("NAME", name_, "Model name: a Prolog atom of lower-case letters, digits and _")->required();
    auto* views = sub->add_option("--views", views_, "Point clouds (.pcd, .ply) of the piece, one per view; the first "
                                                     "is the reference (take it from the piece's front)")
                      ->expected(1, -1);
    auto* mesh = sub->add_option("--mesh", mesh_, "A mesh of the piece (.ply, .obj, .stl, .dae): simulated views "
                                                  "around it are learned from instead");
    views->excludes(mesh);
    sub->add_option("-o,--output", output_, "The model file to write (e.g. models/NAME.pl)")->required();
    sub->add_option("--category", category_,
                    "The category model (a loaded model of kind category, e.g. chair) this piece is an instance of");
    sub->add_option("--models", model_dirs_,
                    "Also load the model files (*.pl) of this directory (repeatable): --category may name one of "
                    "them");
    auto* tr = sub->add_option("--transform", transforms_,
                               "Pose of a view: file with the 16 numbers (row-major) of its sensor -> world "
                               "transform, world z up with the floor at z = 0; give one per view, in order "
                               "(odometry, simulator). Without them the views are levelled one by one and "
                               "registered by a coarse yaw search + ICP")
                   ->expected(1, -1);
    auto* frame = sub->add_option("--frame", frame_, "What is known about the views' frames: auto, optical, zup, base")
                      ->check(CLI::IsMember({"auto", "optical", "zup", "base"}))
                      ->capture_default_str();
    auto* h = sub->add_option("--camera-height", camera_height_m_,
                              "Height of the camera above the floor for every view [m] (optical frame, no roll)");
    auto* pitch = sub->add_option("--pitch", pitch_deg_, "Downward pitch of the camera for every view [deg]");
    pitch->needs(h);
    tr->excludes(h);
    tr->excludes(frame);
    sub->add_option("--param", params_, "Extraction or levelling parameter name=value (repeatable; see `domus extract --help`)")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    sub->add_option("--voxel", lp_.voxel_m, "Voxel grid leaf of the merged cloud [m]")
        ->check(CLI::Range(0.002, 0.1))->capture_default_str();
    sub->add_option("--crop-margin", lp_.crop_margin_m,
                    "The piece = points within this of each view's largest horizontal plane [m]")
        ->check(CLI::Range(0.0, 3.0))->capture_default_str();
    sub->add_option("--yaw-step", lp_.coarse_yaw_step_deg, "Initial yaws tried when poses are unknown [deg]")
        ->check(CLI::Range(1.0, 180.0))->capture_default_str();
    sub->add_option("--min-overlap", lp_.min_overlap,
                    "A view registers when at least this share of its points lies near the merged cloud")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    sub->add_option("--max-rms", lp_.max_rms_m, "... and their RMS distance is at most this [m]")
        ->check(CLI::Range(0.001, 0.2))->capture_default_str();
    auto* mv = sub->add_option("--mesh-views", mesh_params_.count, "With --mesh: number of simulated views around it")
                   ->check(CLI::Range(1, 36))->capture_default_str();
    auto* ms = sub->add_option("--scale", mesh_params_.scale, "With --mesh: mesh units -> metres")
                   ->check(CLI::PositiveNumber)->capture_default_str();
    auto* my = sub->add_flag("--y-up", y_up_, "With --mesh: the mesh's y axis is up (else z)");
    auto* mh = sub->add_option("--mesh-camera-height", mesh_params_.camera_height_m,
                               "With --mesh: camera height of the simulated views [m]")
                   ->check(CLI::Range(0.3, 2.9))->capture_default_str();
    auto* md = sub->add_option("--mesh-distance", mesh_params_.distance_m,
                               "With --mesh: camera distance from the piece's centre [m] (0 = fit it in the image)")
                   ->check(CLI::Range(0.0, 10.0))->capture_default_str();
    auto* seed = sub->add_option("--seed", mesh_params_.seed, "With --mesh: seed of the simulated sensor noise")
                     ->capture_default_str();
    for (auto* o : {mv, ms, mh, md, seed}) o->needs(mesh);
    my->needs(mesh);
    mesh->excludes(tr);
    sub->add_flag("--force", force_,
                  "Replace OUT even when it holds another model than NAME or is no model file (by default "
                  "only a model file of NAME alone is replaced)");
    sub->add_flag("-q,--quiet", quiet_, "No progress on stderr (warnings and errors only)");
    sub->add_option("--save-merged", merged_out_, "Also write the merged, downsampled cloud (PCD, merged frame)");
    sub->add_option("--render", render_out_,
                    "Also write a PNG of the merged cloud (top and side view), each learned vertex in its colour "
                    "and labelled with its name");
    return sub;
  }

  int run() override {
    if (views_.empty() && mesh_.empty()) throw UsageError("give the views (--views A.pcd B.pcd ...) or --mesh FILE");
    if (!transforms_.empty() && transforms_.size() != views_.size())
      throw UsageError("--transform: give one per view (" + std::to_string(views_.size()) + " views, " +
                       std::to_string(transforms_.size()) + " transforms)");
    {
      std::vector<FileArg> in;
      for (const std::string& v : views_) in.emplace_back("--views", v);
      for (const std::string& t : transforms_) in.emplace_back("--transform", t);
      in.emplace_back("--mesh", mesh_);
      check_outputs(in, {{"-o", output_}, {"--save-merged", merged_out_}, {"--render", render_out_}});
      // the same view twice would count as two views of the piece (learned_views, epsilon)
      for (std::size_t i = 0; i < views_.size(); ++i)
        for (std::size_t j = 0; j < i; ++j) {
          std::error_code ec;
          if (views_[i] == views_[j] || fs::equivalent(views_[i], views_[j], ec))
            throw UsageError("--views: " + views_[i] + " is given twice (as views " + std::to_string(j + 1) + " and " +
                             std::to_string(i + 1) + ")");
        }
      if (std::filesystem::is_directory(output_))
        throw UsageError("-o " + output_ + " is a directory: give the model file to write (e.g. " + output_ + "/" +
                         name_ + ".pl)");
    }
    if (!valid_model_name(name_))
      throw Error(ErrorKind::domain,
                  "bad model name '" + name_ + "': use a Prolog atom of lower-case letters, digits and _, "
                  "starting with a letter (at most 64 characters), e.g. my_chair",
                  name_);
    if (!category_.empty() && !valid_model_name(category_))
      throw Error(ErrorKind::domain, "bad category name '" + category_ + "'", category_);
    set_params(lp_.pipeline.extraction, lp_.pipeline.levelling, params_);
    lp_.pipeline.levelling.frame = parse_input_frame(frame_);
    lp_.pipeline.camera_height_m = camera_height_m_;
    lp_.pipeline.camera_pitch_deg = pitch_deg_;
    if (camera_height_m_ && !pitch_deg_) lp_.pipeline.camera_pitch_deg = 0.0;
    validate(lp_);
    check_before_learning();

    auto progress = [this](const std::string& s) {
      if (!quiet_) std::cerr << "domus learn: " << s << std::endl;
    };
    std::vector<LearnView> views;
    std::vector<std::string> sources;
    if (!mesh_.empty()) {
      mesh_params_.mesh_path = mesh_;
      mesh_params_.z_up = !y_up_;
      mesh_params_.floor_cut_m = lp_.pipeline.extraction.floor_cut_m;
      views = simulate_mesh_views(mesh_params_, progress);
      for (const auto& v : views) sources.push_back(v.name);
    } else {
      for (std::size_t i = 0; i < views_.size(); ++i) {
        LearnView v;
        v.name = views_[i];
        v.cloud = load_cloud(views_[i]);
        if (!transforms_.empty()) v.pose = read_transform_file(transforms_[i]);
        sources.push_back(views_[i]);
        views.push_back(std::move(v));
      }
    }
    const LearnResult r = learn_model(name_, views, lp_, progress);
    const std::string text = model_file_text(r, category_, sources);

    // Written beside OUT, checked by library(domus_models), then renamed onto OUT.
    make_parent_dir(output_);
    // (a short name: OUT plus a suffix could pass the file-name limit, and the message named it)
    const fs::path parent = fs::path(output_).parent_path();
    const std::string tmp = (parent / (".domus_learn_" + std::to_string(::getpid()) + ".pl")).string();
    {
      std::ofstream out(tmp);
      out << text;
      out.close();
      if (!out) {
        std::remove(tmp.c_str());
        throw Error(ErrorKind::permission, "cannot write " + output_ + " (no space, or its directory is not writable)",
                    output_);
      }
    }
    try {
      check_model_file(tmp);
    } catch (...) {
      std::remove(tmp.c_str());
      throw;
    }
    std::error_code ec;
    fs::rename(tmp, output_, ec);
    if (ec) {
      std::remove(tmp.c_str());
      throw Error(ErrorKind::permission, "cannot write " + output_ + ": " + ec.message(), output_);
    }
    if (!merged_out_.empty()) {
      make_parent_dir(merged_out_);
      save_pcd(r.merged, merged_out_);
      progress("merged cloud written to " + merged_out_);
    }
    if (!render_out_.empty()) {
      Extraction x;
      for (const LearnedVertex& v : r.vertices) {
        Component c = r.extraction.components[static_cast<std::size_t>(v.component)];
        c.id = v.name;
        x.components.push_back(std::move(c));
      }
      make_parent_dir(render_out_);
      render_png(r.merged, x, render_out_);
      progress("picture of the learned vertices written to " + render_out_);
    }
    progress("model " + name_ + " (" + std::to_string(r.vertices.size()) + " vertices, " +
             std::to_string(r.edges.size()) + " edges) written to " + output_ + "; it loads with library(domus_models)");
    std::cout << output_ << std::endl;
    return 0;
  }

 private:
  // What can be refused before the (seconds-long) learning: an unknown --category, and an OUT
  // that is not a model file of NAME alone (a hand-written model, another learned one: it
  // was replaced without a word) unless --force.
  void check_before_learning() const {
    kb::KnowledgeBase& kb = cli_knowledge_base();
    load_model_dirs(model_dirs_);
    if (!category_.empty() &&
        !kb.once("domus_models:domus_model_property(" + quoted(category_) + ", kind(category))")) {
      const auto cats = kb.once("findall(M, domus_models:domus_model_property(M, kind(category)), Ms)");
      std::string known;
      if (cats)
        for (const kb::Value& v : (*cats)["Ms"].as_list()) known += (known.empty() ? "" : ", ") + v.as_atom();
      throw UsageError("--category " + category_ + ": no such category model (loaded: " + known +
                       "; --models DIR loads more)");
    }
    if (fs::path(output_).extension() != ".pl")
      warn("-o " + output_ + " does not end in .pl: `detect --models DIR` reads only the .pl files of DIR");
    {  // a device or a FIFO was replaced by a regular file (-o /dev/null, as root)
      std::error_code ec;
      if (fs::exists(output_, ec) && !fs::is_regular_file(output_, ec))
        throw UsageError("-o " + output_ + " exists and is not a regular file (a device, a FIFO, a socket)");
    }
    if (force_) return;
    const auto r = kb.once("domus_models:model_file_replaceable(" + quoted(fs::absolute(output_).string()) + ", " +
                           quoted(name_) + ", Why)");
    const kb::Value* why = r ? &(*r)["Why"] : nullptr;
    if (why && why->is_atom() && why->as_atom() == "ok") return;
    throw UsageError("-o " + output_ + " exists and " + (why && why->is_string() ? why->as_string() : "cannot be read") +
                     ": learn replaces only a model file of " + name_ +
                     " alone (a new version of it); choose another file, or --force to replace it");
  }

  // Loads FILE through library(domus_models) (the model checker) in this process's knowledge
  // base; a fault is a domus::Error(format) with the checker's message.
  void check_model_file(const std::string& file) const {
    StdoutToStderr guard;
    kb::KnowledgeBase& kb = cli_knowledge_base();
    try {
      kb.once("use_module(library(domus_models))");
      if (const auto loaded = kb.once("domus_models:domus_model_property(" + quoted(name_) + ", file(F))")) {
        const kb::Value& f = (*loaded)["F"];
        const std::string from = f.is_atom() ? f.as_atom() : f.to_text();
        std::error_code ec;
        if (!fs::equivalent(from, output_, ec))  // not the file being re-learned (--models DIR)
          warn("a model named " + name_ + " is already loaded (from " + from + "): loading " + output_ +
               " beside it replaces it");
      }
      // (said above in learn's words: the checker's own warning would name the temporary file)
      kb.once("domus_models:domus_unload_model(" + quoted(name_) + ")");
      kb.once("domus_models:domus_load_model_file(" + quoted(file) + ")");
    } catch (const kb::PrologError& e) {
      throw Error(ErrorKind::format, std::string("the learned model does not pass the model checker: ") + e.what(), file);
    }
  }

  std::string name_;
  std::vector<std::string> views_;
  std::string mesh_;
  std::string output_;
  std::string category_;
  std::vector<std::string> transforms_;
  std::string frame_ = "auto";
  std::optional<double> camera_height_m_, pitch_deg_;
  std::vector<std::string> params_;
  bool y_up_ = false, quiet_ = false, force_ = false;
  std::vector<std::string> model_dirs_;
  std::string merged_out_;
  std::string render_out_;
  LearnParams lp_;
  MeshViewParams mesh_params_;
};

}  // namespace

DOMUS_REGISTER_COMMAND(LearnCommand);

}  // namespace domus::cli
