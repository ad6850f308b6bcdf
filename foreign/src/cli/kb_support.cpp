#include "kb_support.hpp"

#include <memory>
#include <mutex>

namespace domus::cli {

domus::kb::KnowledgeBase& cli_knowledge_base(const domus::kb::Options& options) {
  static std::mutex mutex;
  static std::unique_ptr<domus::kb::KnowledgeBase> kb;
  std::lock_guard<std::mutex> lock(mutex);
  if (!kb) {
    kb = std::make_unique<domus::kb::KnowledgeBase>(options);
    // The model checker's warnings in the command's own form ("domus: warning: ..."), not as
    // SWI-Prolog's "Warning: ..." (only those: other hooks, such as the service's, stay first).
    kb->once("asserta((user:message_hook(domus_model_warning(F, M, W), warning, Lines) :- "
             "print_message_lines(user_error, 'domus: warning: ', Lines)))");
    return *kb;
  }
  // Already open: a second set of options adds what it names (files load once).
  domus::kb::Options more = options;
  more.prolog_dir = kb->prolog_dir();
  more.lib_dir.clear();
  if (!more.libraries.empty() || !more.files.empty() || !more.model_dirs.empty() ||
      !more.ontologies.empty() || !more.map_file.empty())
    domus::kb::KnowledgeBase again(more);  // shares the running Prolog; loads the additions
  return *kb;
}

std::string quoted(const std::string& atom_text) { return domus::kb::quoted(atom_text); }

}  // namespace domus::cli
