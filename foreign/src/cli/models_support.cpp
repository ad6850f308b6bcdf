#include "models_support.hpp"

#include <filesystem>

#include "domus/error.hpp"
#include "kb_support.hpp"

namespace domus::cli {

std::vector<Model> load_models(const std::vector<std::string>& dirs, bool defaults) {
  for (const std::string& d : dirs)
    if (!std::filesystem::is_directory(d)) throw Error(ErrorKind::existence, "no such model directory: " + d, d);
  std::string goal = "use_module(library(domus_models)),";
  if (!defaults) goal += "forall(domus_models:domus_model(M),domus_models:domus_unload_model(M)),";
  for (const std::string& d : dirs) goal += "domus_models:domus_load_models(" + quoted(d) + "),";
  goal += "domus_models:domus_models_json(all,JSON)";
  std::string json;
  try {
    const auto s = cli_knowledge_base().once(goal);
    if (!s) throw Error(ErrorKind::internal, "loading the models failed (domus_models_json/2 failed)");
    const kb::Value& v = s->at("JSON");
    json = v.is_string() ? v.as_string() : v.is_atom() ? v.as_atom() : v.to_text();
  } catch (const kb::PrologError& e) {
    throw Error(ErrorKind::format, std::string("loading the models failed: ") + e.what());
  }
  return models_from_json(json);
}

}  // namespace domus::cli
