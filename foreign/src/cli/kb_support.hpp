// Internal to the domus command: the process's knowledge base, for subcommands that ask Prolog
// (ask, serve, repl, ...).
#pragma once
#include <string>

#include "domus/kb.hpp"

namespace domus::cli {

// The knowledge base of this process, created on the first call with `options` (SWI-Prolog
// started, library(domus) and options.files loaded, models and map handed to their hooks).
// Later calls load the further files, model directories and map file their options name.
// Thread-safe. Throws domus::kb::PrologError.
domus::kb::KnowledgeBase& cli_knowledge_base(const domus::kb::Options& options = {});

// Prolog-quotes an atom (a path, a class name) for goal text: quoted("a b.pcd") == "'a b.pcd'".
std::string quoted(const std::string& atom_text);
// An exact match for non-const strings too, so that an unqualified quoted(path) never picks
// std::quoted (found by argument-dependent lookup) instead.
inline std::string quoted(std::string& atom_text) { return quoted(static_cast<const std::string&>(atom_text)); }
inline std::string quoted(const char* atom_text) { return quoted(std::string(atom_text)); }

}  // namespace domus::cli
