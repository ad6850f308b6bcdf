// domus::kb::KnowledgeBase: SWI-Prolog embedded through its C API (one engine per thread).
//
// The Prolog side of the embedding is the small module domus_embed below (kEmbeddedModule),
// loaded from a string when Prolog starts: it parses goal text with the variable names,
// formats exception messages as SWI-Prolog prints them and loads library(domus). Terms are
// converted to domus::kb::Value in C, on the calling thread's engine.
#include <SWI-Prolog.h>
#include <dlfcn.h>
#include <limits.h>
#include <sys/stat.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "domus/kb.hpp"

#ifndef DOMUS_KB_SOURCE_PROLOG_DIR
#define DOMUS_KB_SOURCE_PROLOG_DIR ""
#endif
#ifndef DOMUS_KB_BUILD_LIB_DIR
#define DOMUS_KB_BUILD_LIB_DIR ""
#endif
#ifndef DOMUS_KB_INSTALL_PROLOG_DIR
#define DOMUS_KB_INSTALL_PROLOG_DIR ""
#endif
#ifndef DOMUS_KB_SWIPL_HOME
#define DOMUS_KB_SWIPL_HOME ""
#endif

namespace domus::kb {
namespace {

const char* const kEmbeddedModule = R"PL(
:- module(domus_embed, []).
/** <module> Support of the C++ embedding (domus::kb::KnowledgeBase)

Loaded from a string by libdomus_kb when SWI-Prolog starts inside a C++ program.
*/

:- multifile load_models/1, load_map/1.
:- dynamic load_models/1, load_map/1.

% A query (or a file loaded) must not end the program that embeds the knowledge base: halt/0,1
% called from user (where queries run) raise a permission error. The C++ side shuts
% SWI-Prolog down with PL_cleanup, which does not call them.
:- user:redefine_system_predicate(halt(_)).
:- user:redefine_system_predicate(halt).
user:halt(Status) :-
    throw(error(permission_error(halt, prolog, Status),
                context(halt/1, "a knowledge-base query cannot end the program that embeds it"))).
user:halt :- user:halt(0).

%!  solve(+Text, +Module, -Names, -Values) is nondet.
%   Parses Text as a goal and calls it in Module; Names are the names of its variables
%   that do not start with an underscore, Values their values (in the same order).
solve(Text, Module, Names, Values) :-
    domus:query_term(Text, Goal, Bindings),
    (   Goal == end_of_file
    ->  throw(error(domain_error(goal_text, Text), context(_, "the goal text is empty")))
    ;   true
    ),
    reported(Bindings, Names, Values),
    catch(Module:Goal, error(Formal, context(Ctx, Msg)), rethrow(Formal, Ctx, Msg)).

% An unknown procedure called by the goal itself is reported without our own frames' names.
rethrow(Formal, Ctx, Msg) :-
    (   memberchk(Ctx, [domus_embed:solve/4, system:catch/3])
    ->  throw(error(Formal, context(_, Msg)))
    ;   throw(error(Formal, context(Ctx, Msg)))
    ).

reported([], [], []).
reported([Name=Var|Bs], Names, Values) :-
    (   sub_atom(Name, 0, _, _, '_')
    ->  reported(Bs, Names, Values)
    ;   Names = [Name|Ns],
        Values = [Var|Vs],
        reported(Bs, Ns, Vs)
    ).

%!  message(+Exception, -Message, -TermText) is det.
message(E, Message, TermText) :-
    format(string(TermText), "~q", [E]),
    (   E \= error(_, _),
        \+ catch(message_hook_known(E), _, fail)
    ->  format(string(Message), "Unhandled exception: ~q", [E])
    ;   catch('$messages':translate_message(E, Lines, []), _, fail),
        catch(with_output_to(string(S), print_message_lines(current_output, '', Lines)), _, fail)
    ->  split_string(S, "", "\n ", [Message])
    ;   Message = TermText
    ).

% A ball other than error/2 that SWI-Prolog has a message for (e.g. time_limit_exceeded).
message_hook_known(E) :-
    '$messages':translate_message(E, Lines, []),
    Lines \= ['Unknown message: ~p'-_|_],
    Lines \= ['Unknown exception term: ~p'-_|_].

%!  boot(+PrologDir) is det.
%   Makes PrologDir a library directory and loads library(domus) into user.
boot(Dir) :-
    (   user:file_search_path(library, Dir)
    ->  true
    ;   asserta(user:file_search_path(library, Dir))
    ),
    directory_file_path(Dir, 'domus.pl', File),
    user:use_module(File).

% A file that prints errors while loading (a syntax error, a clause that cannot be added) is an
% error of its own: SWI-Prolog reports them and goes on, which left a knowledge base with some
% of the file's rules silently missing. The errors printed meanwhile are counted.
load_file(File) :-
    flag(domus_load_errors, _, 0),
    setup_call_cleanup(nb_setval(domus_loading, true),
                       load_files(user:File, [if(not_loaded)]),
                       nb_setval(domus_loading, false)),
    flag(domus_load_errors, N, 0),
    (   N =:= 0
    ->  true
    ;   format(string(Msg), "~w: ~d error(s) while loading it (printed above)", [File, N]),
        throw(error(domain_error(prolog_file_without_errors, File), context(load_file/1, Msg)))
    ).

:- multifile user:message_hook/3.
user:message_hook(_, error, _) :-
    nb_current(domus_loading, true),
    flag(domus_load_errors, N, N + 1),
    fail.

%!  use_library(+Name) is det.
%   Loads library(Name) into user.
use_library(Name) :-
    user:use_module(library(Name)).

%!  perceive(+File, +MapFromBase) is det.
%   Calls the world map's hook domus_serve:perceive/2.
perceive(File, MapFromBase) :-
    (   current_predicate(domus_serve:perceive/2)
    ->  (   domus_serve:perceive(File, MapFromBase)
        ->  true
        ;   format(string(Msg), "domus_serve:perceive/2 failed for ~q", [File]),
            throw(error(domain_error(perceivable_cloud, File), context(domus_serve:perceive/2, Msg)))
        )
    ;   throw(error(existence_error(domus_serve_hook, domus_serve:perceive/2),
                    context(domus_serve:perceive/2,
                            "no loaded file defines the hook domus_serve:perceive/2 (the world map does)")))
    ).

% The models and ontology loaders (Options::model_dirs, Options::ontologies); a KB module may
% add clauses of its own.
load_models(Dir) :-
    use_module(library(domus_models)),
    domus_models:domus_load_models(Dir).

:- multifile load_ontology/1.
:- dynamic load_ontology/1.
load_ontology(File) :-
    use_module(library(domus_kb)),
    domus_kb:kb_load_ontology(File).

%!  hook(+Name, +Arg) is det.
%   Calls the hook domus_embed:Name(Arg) (load_models/1, load_map/1) that a KB module defines.
hook(Name, Arg) :-
    Goal =.. [Name, Arg],
    (   predicate_property(domus_embed:Goal, number_of_clauses(N)), N > 0
    ->  (   call(domus_embed:Goal)
        ->  true
        ;   format(string(Msg), "domus_embed:~w/1 failed for ~q", [Name, Arg]),
            throw(error(domain_error(Name, Arg), context(domus_embed:Name/1, Msg)))
        )
    ;   format(string(Msg), "no loader for ~q: no loaded file defines the hook domus_embed:~w/1 \c
                             (load the knowledge-base module that provides it first)",
               [Arg, Name]),
        throw(error(existence_error(domus_embed_hook, domus_embed:Name/1), context(domus_embed:Name/1, Msg)))
    ).
)PL";

bool is_dir(const std::string& p) {
  struct stat st {};
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool is_file(const std::string& p) {
  struct stat st {};
  return !p.empty() && ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

PrologError plain_error(const std::string& msg) {
  return PrologError(msg, Value::compound("domus_kb_error", {Value::string(msg)}),
                     "domus_kb_error(" + Value::string(msg).to_text() + ")");
}

// ---------------------------------------------------------------- engines
// A thread that is not a Prolog thread gets an engine on its first query; it is released when
// the thread ends. The thread that started Prolog owns the main engine.
struct EngineGuard {
  bool attached = false;
  ~EngineGuard() {
    if (attached) PL_thread_destroy_engine();
  }
};

void ensure_engine() {
  if (PL_thread_self() >= 0) return;
  thread_local EngineGuard guard;
  if (!PL_thread_attach_engine(nullptr))
    throw plain_error("domus::kb: cannot create a Prolog engine for this thread (out of memory or too many threads)");
  guard.attached = true;
}

class Frame {
 public:
  Frame() : fid_(PL_open_foreign_frame()) {
    if (!fid_) throw plain_error("domus::kb: out of Prolog stack (cannot open a frame)");
  }
  ~Frame() { PL_discard_foreign_frame(fid_); }
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;

 private:
  fid_t fid_;
};

// Predicates and functors looked up once (they are shared by all engines).
struct Handles {
  predicate_t solve, message, boot, load_file, use_library, hook, call1;
  functor_t point3, colon2;
  atom_t user_atom;
};
const Handles* handles = nullptr;

// ---------------------------------------------------------------- terms -> values
// The text is copied out and its buffer released at once: an answer holding a million atoms
// exhausted SWI-Prolog's stacked string buffers and aborted the host program ("Too many
// stacked strings").
std::string term_chars(term_t t, unsigned flags) {
  std::string out;
  bool ok = false;
  PL_STRINGS_MARK();
  char* s = nullptr;
  size_t len = 0;
  ok = PL_get_nchars(t, &len, &s, flags | BUF_STACK | REP_UTF8 | CVT_EXCEPTION);
  if (ok) out.assign(s, len);
  PL_STRINGS_RELEASE();
  if (!ok) {
    PL_clear_exception();
    return "<unprintable term>";
  }
  return out;
}

// Terms deeper than this are not converted (each level is a C++ frame here, in the Value's
// destructor and in to_json): the deeper part becomes Value::other (30,000 levels overflowed
// the stack of the host program; with AddressSanitizer's larger frames 10,000 did).
constexpr int kMaxValueDepth = 1000;

Value to_value(term_t t, int depth = 0);

Value to_compound(term_t t, int depth) {
  atom_t name;
  size_t arity;
  if (!PL_get_name_arity(t, &name, &arity)) return Value::other(term_chars(t, CVT_WRITEQ));
  size_t nlen = 0;
  const char* nm = PL_atom_nchars(name, &nlen);
  term_t a = PL_new_term_ref();
  if (arity == 3 && nm && std::strcmp(nm, "point") == 0) {
    double xyz[3];
    bool numeric = true;
    for (size_t i = 0; i < 3 && numeric; ++i)
      numeric = PL_get_arg(i + 1, t, a) && PL_is_number(a) && PL_get_float(a, &xyz[i]);
    if (numeric) return Value::point(xyz[0], xyz[1], xyz[2]);
  }
  std::vector<Value> args;
  args.reserve(arity);
  for (size_t i = 1; i <= arity; ++i) {
    _PL_get_arg(i, t, a);
    args.push_back(to_value(a, depth + 1));
  }
  std::string n;
  if (nm) {
    n.assign(nm, nlen);
  } else {  // a wide-character name: ask for UTF-8
    size_t wl = 0;
    char* s = nullptr;
    term_t na = PL_new_term_ref();
    PL_put_atom(na, name);
    PL_STRINGS_MARK();
    if (PL_get_nchars(na, &wl, &s, CVT_ATOM | BUF_STACK | REP_UTF8)) n.assign(s, wl);
    PL_STRINGS_RELEASE();
  }
  return Value::compound(std::move(n), std::move(args));
}

Value to_value(term_t t, int depth) {
  if (depth > kMaxValueDepth) return Value::other("<term nested more than 1000 deep>");
  switch (PL_term_type(t)) {
    case PL_VARIABLE: return Value::variable(term_chars(t, CVT_VARIABLE));
    case PL_INTEGER: {
      int64_t v;
      if (PL_get_int64(t, &v)) return Value::integer(v);
      return Value::other(term_chars(t, CVT_WRITEQ));
    }
    case PL_FLOAT: {
      double d = 0;
      if (!PL_get_float(t, &d)) return Value::other(term_chars(t, CVT_WRITEQ));
      return Value::number(d);
    }
    case PL_ATOM: return Value::atom(term_chars(t, CVT_ATOM));
    case PL_STRING: return Value::string(term_chars(t, CVT_STRING));
    case PL_NIL: return Value::list({});
    case PL_LIST_PAIR: {
      size_t len = 0;
      if (PL_skip_list(t, 0, &len) != PL_LIST) return to_compound(t, depth);
      std::vector<Value> items;
      items.reserve(len);
      term_t list = PL_copy_term_ref(t);
      term_t head = PL_new_term_ref();
      while (PL_get_list(list, head, list)) items.push_back(to_value(head, depth + 1));
      return Value::list(std::move(items));
    }
    case PL_TERM: return to_compound(t, depth);
    default: return Value::other(term_chars(t, CVT_WRITEQ));  // blobs, rationals, dicts
  }
}

Value to_value_checked(term_t t) {
  if (!PL_is_acyclic(t)) return Value::other("<cyclic term>");
  return to_value(t);
}

// ---------------------------------------------------------------- values -> terms
using VarMap = std::vector<std::pair<std::string, term_t>>;  // first-appearance order

PrologError error_from_term(term_t ex);

void check(int ok, const char* what) {
  if (ok) return;
  term_t ex = PL_exception(0);
  if (ex) {
    PrologError e = error_from_term(ex);
    PL_clear_exception();
    throw e;
  }
  throw plain_error(std::string("domus::kb: cannot build the query (") + what + ")");
}

// The text itself, when it is UTF-8 (every text is handed to Prolog as UTF-8).
const std::string& utf8(const std::string& text, const char* what) {
  if (!valid_utf8(text)) throw std::invalid_argument(std::string("domus::kb: ") + what + " is not valid UTF-8");
  return text;
}

void put_value(term_t t, const Value& v, VarMap& vars) {
  switch (v.kind()) {
    case Value::Kind::Integer: check(PL_put_int64(t, v.as_integer()), "integer"); break;
    case Value::Kind::Float: check(PL_put_float(t, v.as_number()), "float"); break;
    case Value::Kind::Atom:
      check(PL_put_chars(t, PL_ATOM | REP_UTF8, v.as_atom().size(), utf8(v.as_atom(), "an atom").data()), "atom");
      break;
    case Value::Kind::String:
      check(PL_put_chars(t, PL_STRING | REP_UTF8, v.as_string().size(), utf8(v.as_string(), "a string").data()), "string");
      break;
    case Value::Kind::Point: {
      term_t a = PL_new_term_refs(3);
      const Point p = v.as_point();
      check(PL_put_float(a, p.x) && PL_put_float(a + 1, p.y) && PL_put_float(a + 2, p.z), "point");
      check(PL_cons_functor_v(t, handles->point3, a), "point");
      break;
    }
    case Value::Kind::List: {
      const auto& items = v.as_list();
      check(PL_put_nil(t), "list");
      term_t h = PL_new_term_ref();
      for (auto it = items.rbegin(); it != items.rend(); ++it) {
        put_value(h, *it, vars);
        check(PL_cons_list(t, h, t), "list");
      }
      break;
    }
    case Value::Kind::Compound: {
      const auto& args = v.args();
      term_t a = PL_new_term_refs(args.size());
      for (size_t i = 0; i < args.size(); ++i) put_value(a + i, args[i], vars);
      atom_t name = PL_new_atom_mbchars(REP_UTF8, v.name().size(), utf8(v.name(), "a compound's name").data());
      functor_t f = PL_new_functor(name, args.size());
      PL_unregister_atom(name);
      check(PL_cons_functor_v(t, f, a), "compound");
      break;
    }
    case Value::Kind::Variable: {
      const std::string& name = v.text();
      if (name.empty() || name == "_") {
        PL_put_variable(t);
        break;
      }
      for (const auto& nv : vars)
        if (nv.first == name) {
          check(PL_put_term(t, nv.second), "variable");
          return;
        }
      PL_put_variable(t);
      vars.emplace_back(name, PL_copy_term_ref(t));
      break;
    }
    case Value::Kind::Other: {
      // Read as UTF-8 (PL_chars_to_term reads ISO Latin-1: "café" came back as five characters).
      const std::string& text = utf8(v.text(), "Value::other text");
      if (!PL_put_term_from_chars(t, REP_UTF8, text.size(), text.data())) {
        // t holds the syntax error term
        throw error_from_term(t);
      }
      break;
    }
  }
}

// ---------------------------------------------------------------- running queries
// Runs pred(args) on this thread's engine; calls on_solution() after each solution until it
// has been called max_solutions times (0: no limit). A Prolog exception becomes PrologError.
template <class F>
void run_query(module_t m, predicate_t pred, term_t args, std::size_t max_solutions, F&& on_solution) {
  qid_t q = PL_open_query(m, PL_Q_CATCH_EXCEPTION | PL_Q_EXT_STATUS | PL_Q_NODEBUG, pred, args);
  if (!q) throw plain_error("domus::kb: cannot open a Prolog query (out of stack?)");
  std::size_t count = 0;
  try {
    for (;;) {
      const int rc = PL_next_solution(q);
      if (rc == PL_S_EXCEPTION) {
        term_t ex = PL_exception(q);
        record_t rec = PL_record(ex);
        PL_cut_query(q);
        PL_clear_exception();
        Frame f;
        term_t e = PL_new_term_ref();
        PL_recorded(rec, e);
        PL_erase(rec);
        throw error_from_term(e);
      }
      if (rc == PL_S_FALSE) break;
      on_solution();
      ++count;
      if (rc == PL_S_LAST || (max_solutions && count >= max_solutions)) break;
    }
  } catch (const PrologError&) {
    throw;  // the query is already closed when the exception came from Prolog
  } catch (...) {
    PL_cut_query(q);
    throw;
  }
  PL_cut_query(q);
}

PrologError error_from_term(term_t ex) {
  Value term = to_value_checked(ex);
  std::string text = term.to_text();
  std::string message = text;
  if (handles) {
    term_t a = PL_new_term_refs(3);
    qid_t q = nullptr;
    if (PL_put_term(a, ex)) q = PL_open_query(nullptr, PL_Q_CATCH_EXCEPTION | PL_Q_NODEBUG, handles->message, a);
    if (q) {
      if (PL_next_solution(q)) {
        message = term_chars(a + 1, CVT_STRING);
        text = term_chars(a + 2, CVT_STRING);
      }
      PL_cut_query(q);
      PL_clear_exception();
    }
  }
  return PrologError(message, std::move(term), std::move(text));
}

// Runs a det helper of module domus_embed with text arguments.
void call_helper(predicate_t pred, const std::vector<std::string>& texts) {
  ensure_engine();
  Frame f;
  term_t a = PL_new_term_refs(texts.size());
  for (size_t i = 0; i < texts.size(); ++i)
    check(PL_put_chars(a + i, PL_ATOM | REP_UTF8, texts[i].size(), utf8(texts[i], "a file name").data()), "argument");
  bool ok = false;
  run_query(nullptr, pred, a, 1, [&] { ok = true; });
  if (!ok) throw plain_error("domus::kb: a helper of the embedding failed");
}

// ---------------------------------------------------------------- starting Prolog
std::mutex start_mutex;
bool started = false;

void start_prolog() {
  std::lock_guard<std::mutex> lock(start_mutex);
  if (started) return;
  if (!PL_is_initialised(nullptr, nullptr)) {
    static std::vector<std::string> args = {"domus", "-q", "--no-signals", "--no-packs", "--no-tty",
                                            "--no-debug", "-f", "none", "-F", "none"};
    const std::string home = DOMUS_KB_SWIPL_HOME;
    if (!std::getenv("SWI_HOME_DIR") && is_dir(home)) args.push_back("--home=" + home);
    static std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (!PL_initialise(static_cast<int>(args.size()), argv.data()))
      throw plain_error("domus::kb: SWI-Prolog failed to start (PL_initialise); is SWI-Prolog installed "
                        "(its home " + home + ")?");
  }
  ensure_engine();
  {
    Frame f;
    term_t g = PL_new_term_ref();
    check(PL_chars_to_term(
              "g(Src, setup_call_cleanup(open_string(Src, S), "
              "load_files(domus_embed, [stream(S), silent(true)]), close(S)))",
              g),
          "loader");
    term_t src = PL_new_term_ref(), goal = PL_new_term_ref();
    _PL_get_arg(1, g, src);
    _PL_get_arg(2, g, goal);
    check(PL_unify_chars(src, PL_STRING | REP_UTF8, std::strlen(kEmbeddedModule), kEmbeddedModule), "loader");
    bool ok = false;
    run_query(nullptr, PL_predicate("call", 1, "system"), goal, 1, [&] { ok = true; });
    if (!ok) throw plain_error("domus::kb: cannot load the embedding's Prolog module");
  }
  static Handles h;
  h.solve = PL_predicate("solve", 4, "domus_embed");
  h.message = PL_predicate("message", 3, "domus_embed");
  h.boot = PL_predicate("boot", 1, "domus_embed");
  h.load_file = PL_predicate("load_file", 1, "domus_embed");
  h.use_library = PL_predicate("use_library", 1, "domus_embed");
  h.hook = PL_predicate("hook", 2, "domus_embed");
  h.call1 = PL_predicate("call", 1, "system");
  h.point3 = PL_new_functor(PL_new_atom("point"), 3);
  h.colon2 = PL_new_functor(PL_new_atom(":"), 2);
  h.user_atom = PL_new_atom("user");
  handles = &h;
  started = true;
}

std::string real_path(const std::string& p) {
  char buf[PATH_MAX];
  return ::realpath(p.c_str(), buf) ? std::string(buf) : p;
}

// The directory holding this library (libdomus_kb.so), or "" when unknown.
std::string this_library_dir() {
  Dl_info info{};
  if (!::dladdr(reinterpret_cast<void*>(&real_path), &info) || !info.dli_fname) return {};
  std::string self = real_path(info.dli_fname);
  const auto slash = self.rfind('/');
  return slash == std::string::npos ? std::string() : self.substr(0, slash);
}

bool this_library_is_in_build_tree() {
  const std::string dir = this_library_dir();
  return dir.empty() || dir == real_path(DOMUS_KB_BUILD_LIB_DIR);
}

// <prefix>/prolog for an installed <prefix>/lib/libdomus_kb.so (relocatable), else the
// configured install prefix's.
std::string install_prolog_dir() {
  const std::string dir = this_library_dir();
  const auto slash = dir.rfind('/');
  if (!dir.empty() && slash != std::string::npos && is_file(dir.substr(0, slash) + "/prolog/domus.pl"))
    return dir.substr(0, slash) + "/prolog";
  return DOMUS_KB_INSTALL_PROLOG_DIR;
}

std::string find_prolog_dir(const Options& o) {
  auto has_domus = [](const std::string& d) { return is_file(d + "/domus.pl"); };
  std::vector<std::pair<std::string, std::string>> tried;
  if (!o.prolog_dir.empty()) {
    if (has_domus(o.prolog_dir)) return o.prolog_dir;
    throw plain_error("domus::kb: Options::prolog_dir " + o.prolog_dir + " holds no domus.pl");
  }
  if (const char* env = std::getenv("DOMUS_PROLOG_DIR"); env && *env) {
    if (has_domus(env)) return env;
    throw plain_error(std::string("domus::kb: DOMUS_PROLOG_DIR is ") + env + " but it holds no domus.pl");
  }
  // The library in the build tree prefers the source tree; an installed one its install prefix.
  std::vector<std::string> dirs = {DOMUS_KB_SOURCE_PROLOG_DIR, install_prolog_dir()};
  if (!this_library_is_in_build_tree()) std::swap(dirs[0], dirs[1]);
  for (const std::string& d : dirs)
    if (has_domus(d)) return d;
  throw plain_error(std::string("domus::kb: cannot find domus.pl; looked in $DOMUS_PROLOG_DIR, ") +
                    dirs[0] + " and " + dirs[1] +
                    "; set DOMUS_PROLOG_DIR to the directory holding it");
}

}  // namespace

// ---------------------------------------------------------------- KnowledgeBase
Locations locate(const Options& options) {
  Locations l;
  l.prolog_dir = find_prolog_dir(options);
  // domus.pl looks for domus_pl.so in $DOMUS_LIB_DIR first; point it at this build's library
  // when domus.pl comes from the source tree, so that the embedding finds the matching one.
  if (!options.lib_dir.empty()) {
    l.lib_dir = options.lib_dir;
  } else if (const char* env = std::getenv("DOMUS_LIB_DIR"); env && *env) {
    l.lib_dir = env;
  } else if (l.prolog_dir == DOMUS_KB_SOURCE_PROLOG_DIR &&
             is_file(std::string(DOMUS_KB_BUILD_LIB_DIR) + "/domus_pl.so")) {
    l.lib_dir = DOMUS_KB_BUILD_LIB_DIR;
  }
  return l;
}

KnowledgeBase::KnowledgeBase(const Options& options) {
  const Locations where = locate(options);
  prolog_dir_ = where.prolog_dir;
  if (!where.lib_dir.empty()) ::setenv("DOMUS_LIB_DIR", where.lib_dir.c_str(), 1);
  start_prolog();
  call_helper(handles->boot, {prolog_dir_});
  for (const auto& l : options.libraries) call_helper(handles->use_library, {l});
  for (const auto& f : options.files) load_file(f);
  for (const auto& d : options.model_dirs) call_helper(handles->hook, {"load_models", d});
  for (const auto& o : options.ontologies) call_helper(handles->hook, {"load_ontology", o});
  if (!options.map_file.empty()) call_helper(handles->hook, {"load_map", options.map_file});
}

KnowledgeBase::~KnowledgeBase() = default;

void KnowledgeBase::load_file(const std::string& path) const { call_helper(handles->load_file, {path}); }

std::vector<Solution> KnowledgeBase::ask(const std::string& goal_text) const { return ask(goal_text, 0); }

std::vector<Solution> KnowledgeBase::ask(const std::string& goal_text, std::size_t max_solutions) const {
  ensure_engine();
  Frame f;
  term_t a = PL_new_term_refs(4);
  check(PL_put_chars(a, PL_STRING | REP_UTF8, goal_text.size(), utf8(goal_text, "the goal text").data()), "goal text");
  PL_put_atom(a + 1, handles->user_atom);
  std::vector<Solution> out;
  std::vector<std::string> names;
  run_query(nullptr, handles->solve, a, max_solutions, [&] {
    if (out.empty()) {  // the names are the same in every solution
      term_t list = PL_copy_term_ref(a + 2), head = PL_new_term_ref();
      while (PL_get_list(list, head, list)) names.push_back(term_chars(head, CVT_ATOM));
    }
    std::vector<std::pair<std::string, Value>> b;
    b.reserve(names.size());
    term_t list = PL_copy_term_ref(a + 3), head = PL_new_term_ref();
    for (const auto& n : names) {
      if (!PL_get_list(list, head, list)) break;
      b.emplace_back(n, to_value_checked(head));
    }
    out.emplace_back(std::move(b));
  });
  return out;
}

void KnowledgeBase::perceive(const std::string& cloud_file, const std::vector<double>& map_from_base) const {
  Value pose = Value::atom("identity");
  if (!map_from_base.empty()) {
    if (map_from_base.size() != 16)
      throw std::invalid_argument("domus::kb::KnowledgeBase::perceive: map_from_base has " +
                                  std::to_string(map_from_base.size()) + " numbers, not 16");
    std::vector<Value> m(map_from_base.begin(), map_from_base.end());
    pose = Value::list(std::move(m));
  }
  if (!once("domus_embed:perceive", {Value::atom(cloud_file), pose}))
    throw plain_error("domus::kb: perceive failed for " + cloud_file);
}

std::optional<Solution> KnowledgeBase::once(const std::string& goal_text) const {
  auto s = ask(goal_text, 1);
  if (s.empty()) return std::nullopt;
  return std::move(s.front());
}

std::vector<Solution> KnowledgeBase::ask(const std::string& predicate, const std::vector<Value>& args,
                                         std::size_t max_solutions) const {
  ensure_engine();
  Frame f;
  std::string module = "user", name = predicate;
  if (auto colon = predicate.find(':'); colon != std::string::npos && colon > 0 && colon + 1 < predicate.size()) {
    module = predicate.substr(0, colon);
    name = predicate.substr(colon + 1);
  }
  VarMap vars;
  term_t goal = PL_new_term_ref();
  if (args.empty()) {
    check(PL_put_chars(goal, PL_ATOM | REP_UTF8, name.size(), utf8(name, "the predicate name").data()), "goal");
  } else {
    put_value(goal, Value::compound(name, args), vars);
  }
  term_t qualified = PL_new_term_refs(3);  // qualified, module, goal
  check(PL_put_chars(qualified + 1, PL_ATOM | REP_UTF8, module.size(), utf8(module, "the module name").data()), "module");
  check(PL_put_term(qualified + 2, goal), "goal");
  check(PL_cons_functor(qualified, handles->colon2, qualified + 1, qualified + 2), "goal");
  std::vector<Solution> out;
  run_query(nullptr, handles->call1, qualified, max_solutions, [&] {
    std::vector<std::pair<std::string, Value>> b;
    for (const auto& nv : vars)
      if (nv.first[0] != '_') b.emplace_back(nv.first, to_value_checked(nv.second));
    out.emplace_back(std::move(b));
  });
  return out;
}

std::optional<Solution> KnowledgeBase::once(const std::string& predicate, const std::vector<Value>& args) const {
  auto s = ask(predicate, args, 1);
  if (s.empty()) return std::nullopt;
  return std::move(s.front());
}

}  // namespace domus::kb
