// Domus knowledge base embedded in a C++ program (a robot task planner, the `domus` command).
//
//   #include <domus/kb.hpp>
//   domus::kb::KnowledgeBase kb;                       // SWI-Prolog + prolog/domus.pl
//   for (const auto& s : kb.ask("member(X, [1, 2.5, point(1,2,3)])"))
//     std::cout << s["X"].to_text() << "\n";
//   auto s = kb.once("domus_default_options", {domus::kb::Value::atom("load"), domus::kb::Var{"O"}});
//
// SWI-Prolog is initialised once per process, by the first KnowledgeBase constructed; later
// ones share it (and load their own extra files). Queries may be made from any thread: each
// calling thread gets its own Prolog engine on first use (released when the thread ends), so
// several planner threads can query at once. Goals run in module `user`, where library(domus)
// is imported.
//
// Errors: a Prolog exception (including syntax errors in goal text) becomes a PrologError whose
// what() is the message SWI-Prolog would print and whose term() is the error term. A failure
// to start Prolog or to find prolog/domus.pl is a PrologError as well.
//
// This header is plain C++17: it does not include the SWI-Prolog headers.
#pragma once
#if __cplusplus < 201703L
#error "domus/kb.hpp needs C++17 or later (-std=c++17; find_package(domus) sets it)"
#endif
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace domus::kb {

// A point in the base or map frame [m]; the Prolog term point(X, Y, Z).
struct Point {
  double x = 0, y = 0, z = 0;  // [m]
  bool operator==(const Point& o) const { return x == o.x && y == o.y && z == o.z; }
};

// A named logic variable in a typed query: ask("p", {Value::atom("a"), Var{"X"}}). The same
// name twice is the same variable; a name starting with '_' is not reported in solutions.
struct Var {
  std::string name;
};

// A Prolog term as a C++ value. Numbers, atoms, strings, point(X,Y,Z) (with three numbers),
// proper lists and other compounds have their own kind; an unbound variable is kind
// Variable (text() its name); anything else (a big integer, a rational, a blob such as a
// domus_cloud, a dict, a cyclic term) is kind Other with text() its written (quoted) form.
class Value {
 public:
  enum class Kind { Integer, Float, Atom, String, Point, List, Compound, Variable, Other };

  Value() : kind_(Kind::List) {}  // the empty list []
  Value(int v) : kind_(Kind::Integer), int_(v) {}
  Value(long v) : kind_(Kind::Integer), int_(v) {}
  Value(long long v) : kind_(Kind::Integer), int_(static_cast<std::int64_t>(v)) {}
  Value(double v) : kind_(Kind::Float), float_(v) {}
  Value(const Point& p) : kind_(Kind::Point), point_(p) {}
  Value(const Var& v) : kind_(Kind::Variable), text_(v.name) {}

  static Value integer(std::int64_t v) { return Value(static_cast<long long>(v)); }
  static Value number(double v) { return Value(v); }
  static Value atom(std::string name) { return Value(Kind::Atom, std::move(name)); }
  static Value string(std::string text) { return Value(Kind::String, std::move(text)); }
  static Value point(double x, double y, double z) { return Value(Point{x, y, z}); }
  static Value list(std::vector<Value> items);
  static Value compound(std::string name, std::vector<Value> args);
  static Value variable(std::string name) { return Value(Var{std::move(name)}); }
  // Written Prolog text, parsed when the value is put into a query (e.g. "f(_, \"s\")").
  static Value other(std::string prolog_text) { return Value(Kind::Other, std::move(prolog_text)); }

  Kind kind() const { return kind_; }
  bool is_integer() const { return kind_ == Kind::Integer; }
  bool is_float() const { return kind_ == Kind::Float; }
  bool is_number() const { return is_integer() || is_float(); }
  bool is_atom() const { return kind_ == Kind::Atom; }
  bool is_string() const { return kind_ == Kind::String; }
  bool is_point() const { return kind_ == Kind::Point; }
  bool is_list() const { return kind_ == Kind::List; }
  bool is_compound() const { return kind_ == Kind::Compound; }
  bool is_variable() const { return kind_ == Kind::Variable; }

  // Typed access; each throws std::logic_error (TypeMismatch) naming the actual kind.
  std::int64_t as_integer() const;
  double as_number() const;            // an integer or a float
  const std::string& as_atom() const;  // the atom's name (UTF-8)
  const std::string& as_string() const;
  Point as_point() const;
  const std::vector<Value>& as_list() const;
  // The name of a compound (its functor name) and its arguments.
  const std::string& name() const;
  const std::vector<Value>& args() const;
  std::size_t arity() const { return is_compound() ? args().size() : 0; }
  // The variable's name (kind Variable) or the written form (kind Other).
  const std::string& text() const { return text_; }

  // The value written as Prolog text, atoms and strings quoted when needed (reads back).
  std::string to_text() const;

  bool operator==(const Value& o) const;
  bool operator!=(const Value& o) const { return !(*this == o); }

 private:
  Value(Kind k, std::string text) : kind_(k), text_(std::move(text)) {}
  Kind kind_;
  std::int64_t int_ = 0;
  double float_ = 0;
  Point point_;
  std::string text_;                              // atom, string, compound name, variable, other
  std::shared_ptr<const std::vector<Value>> items_;  // list items or compound arguments
};

const char* kind_name(Value::Kind k);

// Thrown by Value's typed accessors when the value has another kind.
class TypeMismatch : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// One solution: the bindings of the query's reported variables, in the order they first
// appear in the query.
class Solution {
 public:
  Solution() = default;
  explicit Solution(std::vector<std::pair<std::string, Value>> bindings)
      : bindings_(std::move(bindings)) {}
  bool has(const std::string& var) const;
  // Throws std::out_of_range naming the variable when it is not in the solution.
  const Value& operator[](const std::string& var) const;
  const Value& at(const std::string& var) const { return (*this)[var]; }
  std::size_t size() const { return bindings_.size(); }
  bool empty() const { return bindings_.empty(); }
  auto begin() const { return bindings_.begin(); }
  auto end() const { return bindings_.end(); }
  const std::vector<std::pair<std::string, Value>>& bindings() const { return bindings_; }

 private:
  std::vector<std::pair<std::string, Value>> bindings_;
};

// A Prolog exception. what() is the message as SWI-Prolog prints it (e.g. "domus_load_cloud/2:
// file `x.pcd' does not exist"); term() the error term, term_text() it written quoted.
class PrologError : public std::runtime_error {
 public:
  PrologError(const std::string& message, Value term, std::string term_text)
      : std::runtime_error(message), term_(std::move(term)), term_text_(std::move(term_text)) {}
  const Value& term() const { return term_; }
  const std::string& term_text() const { return term_text_; }

 private:
  Value term_;
  std::string term_text_;
};

struct Options {
  // Directory holding domus.pl. Empty: env DOMUS_PROLOG_DIR, else the source tree this library
  // was built from, else the install prefix's prolog/ directory.
  std::string prolog_dir;
  // Directory holding the foreign library domus_pl.so. Empty: env DOMUS_LIB_DIR, else (when
  // domus.pl comes from the source tree) the build's lib/, else what domus.pl finds itself.
  std::string lib_dir;
  // Prolog libraries of the prolog directory loaded into module user after library(domus), in
  // order, as use_module(library(Name)). The world map and its queries:
  // {"domus_kb", "domus_map", "domus_queries"} (ontology, map_attach/perceive, place_for/3, ...);
  // see kWorldMap. Default: none (library(domus) alone).
  std::vector<std::string> libraries;
  // Prolog files loaded into module user after the libraries, in order (e.g. a KB's rules). A
  // file that prints errors while loading (a syntax error) is a PrologError
  // (domain_error(prolog_file_without_errors, File)).
  std::vector<std::string> files;
  // Furniture model directories loaded after the files (domus_load_models/1 of
  // library(domus_models): every *.pl model of the directory; the repository's models/ is
  // always loaded), then extra ontology files (Turtle or RDF/XML, kb_load_ontology/1 of
  // library(domus_kb)), then a world-map journal (map_attach/1 of library(domus_map), created
  // if missing). These go through the hooks domus_embed:load_models/1, load_ontology/1 and
  // load_map/1; load_map/1 is defined by library(domus_map) (Options::libraries = kWorldMap):
  // a map_file without it is a PrologError (existence_error(domus_embed_hook, ...)).
  std::vector<std::string> model_dirs;
  std::vector<std::string> ontologies;
  std::string map_file;
};

// Options::libraries of a knowledge base with the world map (perceive(), map_file) and the
// robot's queries (place_for/3, supporting_surface/1, can_sit/3, explain/2, ...).
inline const std::vector<std::string> kWorldMap = {"domus_kb", "domus_map", "domus_queries"};

class KnowledgeBase {
 public:
  // Starts SWI-Prolog if this is the first KnowledgeBase of the process, loads library(domus)
  // and the Options' files. Throws PrologError.
  explicit KnowledgeBase(const Options& options = {});
  ~KnowledgeBase();
  KnowledgeBase(const KnowledgeBase&) = delete;
  KnowledgeBase& operator=(const KnowledgeBase&) = delete;

  // All solutions of a goal given as Prolog text ("place_for(glass, S, P)"; a final '.' is
  // optional). Variables whose name starts with '_' are not reported.
  std::vector<Solution> ask(const std::string& goal_text) const;
  // At most `max_solutions` solutions (0: all).
  std::vector<Solution> ask(const std::string& goal_text, std::size_t max_solutions) const;
  // The first solution, or nothing when the goal fails.
  std::optional<Solution> once(const std::string& goal_text) const;

  // Typed form: the goal Predicate(Args...), Predicate an atom name (optionally Module:Name).
  std::vector<Solution> ask(const std::string& predicate, const std::vector<Value>& args,
                            std::size_t max_solutions = 0) const;
  std::optional<Solution> once(const std::string& predicate, const std::vector<Value>& args) const;

  // Loads one more Prolog file into module user (as ensure_loaded/1); PrologError if it prints
  // errors while loading (domain_error(prolog_file_without_errors, File)).
  void load_file(const std::string& path) const;

  // Perceives a cloud file (PCD, PLY, depth PNG) seen from the robot pose map_from_base (16
  // numbers, row-major, p_map = T * p_base; empty: identity) by calling the hook
  // domus_serve:perceive(+File, +MapFromBase) that the world-map module defines (MapFromBase
  // the list of 16 numbers or the atom identity). Throws PrologError, e.g.
  // existence_error(domus_serve_hook, perceive/2) when no loaded file defines the hook.
  void perceive(const std::string& cloud_file, const std::vector<double>& map_from_base = {}) const;

  // Where domus.pl was loaded from.
  const std::string& prolog_dir() const { return prolog_dir_; }

 private:
  std::string prolog_dir_;
};

// Where a KnowledgeBase with these options loads domus.pl from (prolog_dir) and the directory
// it gives domus.pl for domus_pl.so (lib_dir; "" when domus.pl is left to search itself), without
// starting Prolog: for programs that run swipl themselves (`domus repl`). Throws PrologError
// when no domus.pl is found.
struct Locations {
  std::string prolog_dir;
  std::string lib_dir;
};
Locations locate(const Options& options = {});

// JSON text in the form of `domus ask --json` and `POST /ask`: integers and floats as numbers
// (NaN and infinities as null), atoms and strings as strings, point(X,Y,Z) as [x, y, z], lists as
// arrays, other compounds as {"name": Name, "args": [...]}, unbound variables as null, kind
// Other as its text (a string).
std::string to_json(const Value& value);
// {"X": ..., "Y": ...}: one key per variable.
std::string to_json(const Solution& solution);
// {"solutions": [...]}.
std::string to_json(const std::vector<Solution>& solutions);

// The atom with this text, always single-quoted, for goal text: quoted("it's") == "'it\\'s'",
// quoted("glass") == "'glass'" (UTF-8 passes through; \\, ' and control characters escaped).
// Throws std::invalid_argument for text that is not valid UTF-8.
std::string quoted(const std::string& atom_text);
// Exact matches for non-const strings and literals: an unqualified quoted(s) must not pick
// std::quoted (found by argument-dependent lookup on std::string).
inline std::string quoted(std::string& atom_text) { return quoted(static_cast<const std::string&>(atom_text)); }
inline std::string quoted(const char* atom_text) { return quoted(std::string(atom_text)); }

// Whether text is well-formed UTF-8 (no stray continuation bytes, overlong forms, surrogates or
// code points past U+10FFFF). All text a KnowledgeBase is given (goal text, atom and string
// values, compound and predicate names, Value::other text, file names) must be: other text
// would reach Prolog as other characters, so it throws std::invalid_argument instead.
bool valid_utf8(const std::string& text);

}  // namespace domus::kb
