// Internal to the domus command: the furniture models of library(domus_models), for the
// commands that recognise (detect, eval).
#pragma once
#include <string>
#include <vector>

#include "domus/model.hpp"
#include "domus/pipeline.hpp"
#include "domus/recognition.hpp"
#include "domus/render.hpp"

namespace domus::cli {

// The shipped models (unless !defaults) and those of the model directories `dirs` (a model of
// the same name replaces a shipped one), read and checked by library(domus_models) in this
// process's embedded Prolog (cli_knowledge_base) and handed to the core as the JSON of
// domus_models_json/2. A model file added to a directory is picked up at the next run, no
// rebuild. Throws domus::Error(existence) for a missing directory, domus::Error(format) with
// Prolog's message (naming the file, the model and the fault) for a bad model.
std::vector<Model> load_models(const std::vector<std::string>& dirs, bool defaults);

// The first half of load_models: the directories checked (check_model_dirs; one without any
// .pl file warned about) and their models loaded into the embedded Prolog, nothing converted.
void load_model_dirs(const std::vector<std::string>& dirs, bool defaults = true);

// Throws domus::Error(existence) unless every one of `dirs` is a directory: "no such model
// directory", or, for a file (a model file given instead of its directory), a message saying
// that models are read by directory.
void check_model_dirs(const std::vector<std::string>& dirs);

// Draws the scene (render_png) with one colour per recognised piece: the points of all the
// components its best hypothesis matched, labelled "f0 chair"; components of no labelled piece
// are left grey. Needs the components' point indices. Returns the number of pieces drawn.
std::size_t render_pieces(const SceneResult& r, const Recognition& rec, const std::string& path,
                          const RenderParams& params = {});

}  // namespace domus::cli
