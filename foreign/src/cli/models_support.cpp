#include "models_support.hpp"

#include <filesystem>

#include "domus/error.hpp"
#include "command.hpp"
#include "kb_support.hpp"

namespace domus::cli {

void check_model_dirs(const std::vector<std::string>& dirs) {
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (std::filesystem::is_directory(d, ec)) continue;
    if (std::filesystem::exists(d, ec))
      throw Error(ErrorKind::existence,
                  "--models " + d + " is not a directory: models are read by directory (every .pl file in it); "
                                    "give the directory that holds the model file",
                  d);
    throw Error(ErrorKind::existence, "no such model directory: " + d, d);
  }
}

void load_model_dirs(const std::vector<std::string>& dirs, bool defaults) {
  check_model_dirs(dirs);
  for (const std::string& d : dirs) {
    bool any = false;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(d, ec))
      any = any || (e.path().extension() == ".pl" && e.path().filename().string()[0] != '.');
    if (!any) warn("--models " + d + " holds no .pl model file");
  }
  std::string goal = "use_module(library(domus_models))";
  if (!defaults) goal += ",forall(domus_models:domus_model(M),domus_models:domus_unload_model(M))";
  // (a model replacing one of the same name is warned about by domus_load_models/1)
  for (const std::string& d : dirs) goal += ",domus_models:domus_load_models(" + quoted(d) + ")";
  try {
    StdoutToStderr guard;
    if (!cli_knowledge_base().once(goal)) throw Error(ErrorKind::internal, "loading the models failed");
  } catch (const kb::PrologError& e) {
    throw Error(ErrorKind::format, std::string("loading the models failed: ") + e.what());
  }
}

std::vector<Model> load_models(const std::vector<std::string>& dirs, bool defaults) {
  load_model_dirs(dirs, defaults);
  std::string json;
  try {
    const auto s = cli_knowledge_base().once("domus_models:domus_models_json(all, JSON)");
    if (!s) throw Error(ErrorKind::internal, "loading the models failed (domus_models_json/2 failed)");
    const kb::Value& v = s->at("JSON");
    json = v.is_string() ? v.as_string() : v.is_atom() ? v.as_atom() : v.to_text();
  } catch (const kb::PrologError& e) {
    throw Error(ErrorKind::format, std::string("loading the models failed: ") + e.what());
  }
  std::vector<Model> models = models_from_json(json);
  if (models.empty()) warn("no furniture model is loaded (the directories hold none): nothing can be recognised");
  return models;
}

std::size_t render_pieces(const SceneResult& r, const Recognition& rec, const std::string& path,
                          const RenderParams& params) {
  Extraction x = r.extraction;
  x.components.clear();
  for (std::size_t i = 0; i < rec.detections.size(); ++i) {
    const Detection& d = rec.detections[i];
    if (d.best_hypothesis < 0 || d.label == "unknown") continue;
    const Hypothesis& h = d.hypotheses[static_cast<std::size_t>(d.best_hypothesis)];
    Component merged = r.extraction.components[static_cast<std::size_t>(d.main_component)];
    merged.id = "f" + std::to_string(i) + " " + d.label;
    for (const VertexMatch& vm : h.matches) {
      if (vm.component < 0 || vm.component == d.main_component) continue;
      const Component& c = r.extraction.components[static_cast<std::size_t>(vm.component)];
      merged.indices.insert(merged.indices.end(), c.indices.begin(), c.indices.end());
    }
    x.components.push_back(std::move(merged));
  }
  render_png(r.base, x, path, params);
  return x.components.size();
}

}  // namespace domus::cli
