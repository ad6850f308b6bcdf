// SWI-Prolog binding of the Domus core: the foreign library domus_pl.so loaded by
// prolog/domus.pl. This is the only code that includes SWI-cpp2.h; it includes it LAST, after
// every core/Eigen/standard header, because SWI-cpp2.h defines the macros A1..A10.
//
// The foreign predicates are internal ('$domus_...' in module domus). prolog/domus.pl checks
// every argument and option before calling them and documents the public predicates; the
// checks here are a second line of defence so that no bad term can crash the process.
//
// Clouds are blobs of type "domus_cloud" (SWI-Prolog 9.0.4's SWI-cpp2.h has no PlBlob class
// yet, so the C blob API PL_blob_t is used). The blob's data is a pointer to a heap CloudBox;
// the release hook (atom garbage collection) deletes it.
//
// Every predicate body runs inside guard(): a domus::Error becomes an ISO error term
// error(Formal, context(Pred, Message)) (see map_error()), std::bad_alloc becomes
// resource_error(memory), any other C++ exception becomes system_error. No C++ exception
// crosses into Prolog.
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "domus/cloud.hpp"
#include "domus/component.hpp"
#include "domus/error.hpp"
#include "domus/extraction.hpp"
#include "domus/input.hpp"
#include "domus/levelling.hpp"
#include "domus/occupancy.hpp"  // knowledge base: free space above surfaces
#include "domus/placement.hpp"  // knowledge base: ranking the places for an object
#include "domus/params.hpp"
#include "domus/pipeline.hpp"

// Foreign predicates register themselves (static PlRegister objects) in module domus.
#define PROLOG_MODULE "domus"
#include <SWI-Stream.h>
#include <SWI-cpp2.h>  // LAST: defines A1..A10

#include "pl_terms.hpp"

namespace {

using domus::pl::check;
using domus::pl::functor;
using domus::pl::new_ref;
using domus::pl::put_atom;
using domus::pl::put_string;

// ------------------------------------------------------------------ the cloud blob

std::atomic<long> g_live_clouds{0};  // CloudBox objects alive (domus_live_clouds/1)

struct CloudBox {
  domus::Cloud cloud;
  std::size_t valid = 0;  // cached count_valid() for write and properties
  explicit CloudBox(domus::Cloud c) : cloud(std::move(c)), valid(cloud.count_valid()) {
    ++g_live_clouds;
  }
  ~CloudBox() { --g_live_clouds; }
  CloudBox(const CloudBox&) = delete;
  CloudBox& operator=(const CloudBox&) = delete;
};

// The Box pointer a blob of ours holds (its data), nullptr when the blob holds none.
template <class Box>
Box** blob_slot(atom_t a) {
  size_t len = 0;
  PL_blob_t* type = nullptr;
  void* data = PL_blob_data(a, &len, &type);
  if (data == nullptr || len != sizeof(Box*)) return nullptr;
  return static_cast<Box**>(data);
}


// Called by atom GC (possibly in the gc thread): must not call Prolog.
int release_cloud(atom_t a) {
  if (CloudBox** slot = blob_slot<CloudBox>(a)) {
    delete *slot;
    *slot = nullptr;
  }
  return TRUE;
}

// <domus_cloud>(0x55d0c8a4f2a0, 640x480, 254456 valid)
int write_cloud(IOSTREAM* s, atom_t a, int /*flags*/) {
  char buf[160];
  CloudBox** slot = blob_slot<CloudBox>(a);
  if (slot == nullptr || *slot == nullptr) {
    std::snprintf(buf, sizeof buf, "<domus_cloud>(%p, released)",
                  slot ? static_cast<void*>(*slot) : nullptr);
  } else {
    const CloudBox* b = *slot;
    std::snprintf(buf, sizeof buf, "<domus_cloud>(%p, %ux%u, %zu valid)",
                  static_cast<const void*>(b), static_cast<unsigned>(b->cloud.width),
                  static_cast<unsigned>(b->cloud.height), b->valid);
  }
  return Sfputs(buf, s) >= 0;
}

PL_blob_t make_cloud_blob_type() {
  PL_blob_t t{};
  t.magic = PL_BLOB_MAGIC;
  t.flags = 0;  // not unique, data copied: the data is the CloudBox pointer
  t.name = "domus_cloud";
  t.release = release_cloud;
  t.write = write_cloud;
  return t;
}

PL_blob_t g_cloud_blob = make_cloud_blob_type();

// The CloudBox of a cloud blob term, nullptr when t is anything else.
CloudBox* get_cloud(term_t t) {
  void* data = nullptr;
  size_t len = 0;
  PL_blob_t* type = nullptr;
  if (!PL_get_blob(t, &data, &len, &type) || type != &g_cloud_blob || len != sizeof(CloudBox*))
    return nullptr;
  return *static_cast<CloudBox**>(data);
}

// ------------------------------------------------------------------ term helpers

// Name/Arity. PL_new_atom() adds a reference to the atom; the functor keeps its name alive,
// so the reference is dropped again (no reference-count creep in long sessions).
// t = Name(Arg)
void put_compound1(term_t t, const char* name, term_t arg) {
  check(PL_cons_functor(t, functor(name, 1), arg));
}

void put_float(term_t t, double v) { check(PL_put_float(t, v)); }

// A list of floats.
void put_float_list(term_t list, const double* v, std::size_t n) {
  const term_t h = new_ref();
  check(PL_put_nil(list));
  for (std::size_t i = n; i-- > 0;) {
    put_float(h, v[i]);
    check(PL_cons_list(list, h, list));
  }
}

// X-Y
void put_pair(term_t t, double x, double y) {
  const term_t a = PL_new_term_refs(2);
  if (!a) throw PlFail();
  put_float(a, x);
  put_float(a + 1, y);
  check(PL_cons_functor(t, functor("-", 2), a, a + 1));
}

// A parameter value: a float, an integer or true/false.
void put_param_value(term_t t, const domus::ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) put_float(t, *d);
  else if (const long long* i = std::get_if<long long>(&v)) check(PL_put_int64(t, static_cast<int64_t>(*i)));
  else check(PL_put_atom_chars(t, std::get<bool>(v) ? "true" : "false"));
}

// A file name: the text of an atom or string term in the locale's multibyte encoding, as
// SWI-Prolog itself passes file names to the OS (nullopt when t is not text; a
// representation error is pending when the locale cannot encode it).
std::optional<std::string> get_path(term_t t) {
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s, CVT_ATOM | CVT_STRING | REP_MB | BUF_STACK))
    return std::nullopt;
  return std::string(s, len);
}

// t = the atom of file name `path` (locale multibyte encoding, as get_path()).
void put_path_atom(term_t t, const std::string& path) {
  PL_put_variable(t);
  if (!PL_unify_chars(t, PL_ATOM | REP_MB, path.size(), path.data())) {
    PL_clear_exception();  // not valid in the locale: keep the bytes as Latin-1 characters
    PL_put_variable(t);
    check(PL_unify_chars(t, PL_ATOM | REP_ISO_LATIN_1, path.size(), path.data()));
  }
}

std::string get_atom_text(term_t t) {
  char* s = nullptr;
  size_t len = 0;
  if (!PL_get_nchars(t, &len, &s, CVT_ATOM | REP_UTF8 | BUF_STACK)) {
    if (PL_is_variable(t)) check(PL_instantiation_error(t));
    check(PL_type_error("atom", t));
  }
  return std::string(s, len);
}

// Throws error(Formal, context(Pred, Message)).
[[noreturn]] void throw_error(term_t formal, term_t pred, const std::string& message) {
  const term_t msg = new_ref();
  put_string(msg, message);
  const term_t ctx = new_ref();
  check(PL_cons_functor(ctx, functor("context", 2), pred, msg));
  const term_t ex = new_ref();
  check(PL_cons_functor(ex, functor("error", 2), formal, ctx));
  throw PlException(PlTerm_term_t(ex));
}

[[noreturn]] void throw_type_error(const char* type, term_t culprit, term_t pred,
                                   const std::string& message) {
  const term_t formal = new_ref();
  if (PL_is_variable(culprit)) {
    check(PL_put_atom_chars(formal, "instantiation_error"));
  } else {
    const term_t a = PL_new_term_refs(2);
    check(PL_put_atom_chars(a, type));
    check(PL_put_term(a + 1, culprit));
    check(PL_cons_functor(formal, functor("type_error", 2), a, a + 1));
  }
  throw_error(formal, pred, message);
}

[[noreturn]] void throw_domain_error(const std::string& domain, term_t culprit, term_t pred,
                                     const std::string& message) {
  const term_t a = PL_new_term_refs(2);
  if (!a) throw PlFail();
  put_atom(a, domain);
  check(PL_put_term(a + 1, culprit));
  const term_t formal = new_ref();
  check(PL_cons_functor(formal, functor("domain_error", 2), a, a + 1));
  throw_error(formal, pred, message);
}

// ------------------------------------------------------------------ option tables
// The parameters of levelling and extraction come from the core's table (domus/params.hpp):
// the Prolog option name is ParamInfo::option (the C++ name without its unit suffix). The
// exception is keep_indices, which Prolog spells indices(Bool) with default false; it is
// handled with the other options that are not core parameters (frame, transform, ...).
// Name-Value pairs arrive here already type-checked by prolog/domus.pl; the conversions below
// still type-check them. Ranges are checked by the core (domus::Error(domain) -> map_error()).

// The table entry of Prolog option `name`, nullptr if it is none.
const domus::ParamInfo* prolog_param(const std::string& name) {
  const domus::ParamInfo* p = domus::find_param_option(name);
  return p && p->name != "keep_indices" ? p : nullptr;
}

using DepthField = void* (*)(domus::DepthImageParams&);
struct DepthOption {
  const char* name;
  const char* core_name;
  DepthField field;
};
#define DOMUS_DP(pname, fld) \
  DepthOption { pname, #fld, [](domus::DepthImageParams& p) -> void* { return &p.fld; } }
const DepthOption kDepthOptions[] = {
    DOMUS_DP("fx", fx),
    DOMUS_DP("fy", fy),
    DOMUS_DP("cx", cx),
    DOMUS_DP("cy", cy),
    DOMUS_DP("depth_scale", depth_scale_m),
    DOMUS_DP("max_depth", max_depth_m),
};

// Aliases of core culprit names that are not table fields.
const std::pair<const char*, const char*> kCulpritAliases[] = {
    {"camera_height_m", "camera_height"},
    {"camera_pitch_deg", "pitch"},
    {"frame", "frame"},
    {"transform", "transform"},
    {"depth_encoding", "depth_encoding"},
};

// The Prolog option name for a core culprit name ("" when it is none).
std::string prolog_option_name(const std::string& culprit) {
  if (const domus::ParamInfo* p = domus::find_param(culprit)) return p->name == "keep_indices" ? "indices" : p->option;
  if (prolog_param(culprit)) return culprit;
  for (const auto& o : kDepthOptions)
    if (culprit == o.core_name || culprit == o.name) return o.name;
  for (const auto& a : kCulpritAliases)
    if (culprit == a.first || culprit == a.second) return a.second;
  return {};
}

double get_real(term_t v, term_t pred, const char* name) {
  double d = 0;
  if (!PL_get_float(v, &d))  // accepts integers too
    throw_type_error("float", v, pred, std::string("option ") + name + " needs a number");
  return d;
}

long long get_integer(term_t v, term_t pred, const char* name) {
  int64_t i = 0;
  if (!PL_is_integer(v)) throw_type_error("integer", v, pred, std::string("option ") + name + " needs an integer");
  // an integer beyond 64 bits is the right type, out of every parameter's range
  if (!PL_get_int64(v, &i)) throw_domain_error(name, v, pred, std::string("option ") + name + " is out of range");
  return i;
}

bool get_boolean(term_t v, term_t pred, const char* name) {
  int b = 0;
  if (!PL_get_bool(v, &b))
    throw_type_error("bool", v, pred, std::string("option ") + name + " needs true or false");
  return b != 0;
}

// Iterates a proper list of Name-Value pairs.
template <class F>
void for_each_pair(term_t list, term_t pred, const char* what, F&& f) {
  const term_t tail = PL_copy_term_ref(list);
  const term_t head = new_ref();
  const term_t name = new_ref();
  const term_t value = new_ref();
  const functor_t minus = functor("-", 2);
  while (PL_get_list(tail, head, tail)) {
    if (!PL_is_functor(head, minus))
      throw_domain_error(what, head, pred, "expected Name-Value");
    check(PL_get_arg(1, head, name));
    check(PL_get_arg(2, head, value));
    f(get_atom_text(name), name, value, head);
  }
  if (!PL_get_nil(tail)) throw_type_error("list", list, pred, "expected a list of options");
}

void set_pipeline_option(domus::PipelineOptions& o, const std::string& name, term_t value,
                         term_t pair, term_t pred) {
  if (name == "frame") {
    o.levelling.frame = domus::parse_input_frame(get_atom_text(value));
    return;
  }
  if (name == "camera_height") {
    o.camera_height_m = get_real(value, pred, "camera_height");
    return;
  }
  if (name == "pitch") {
    o.camera_pitch_deg = get_real(value, pred, "pitch");
    return;
  }
  if (name == "transform") {
    Eigen::Matrix4d T;
    const term_t tail = PL_copy_term_ref(value);
    const term_t head = new_ref();
    int n = 0;
    while (PL_get_list(tail, head, tail)) {
      if (n == 16) break;
      T(n / 4, n % 4) = get_real(head, pred, "transform");
      ++n;
    }
    if (n != 16 || !PL_get_nil(tail))
      throw_domain_error("transform", value, pred,
                         "transform(List) needs a list of 16 numbers (row-major sensor -> base)");
    o.transform = T;
    return;
  }
  if (name == "indices") {
    o.extraction.keep_indices = get_boolean(value, pred, "indices");
    return;
  }
  if (const domus::ParamInfo* p = prolog_param(name)) {
    const char* n = p->option.c_str();
    switch (p->kind) {
      case domus::ParamKind::real:
        domus::set_param_value(*p, o.extraction, o.levelling, get_real(value, pred, n));
        break;
      case domus::ParamKind::integer:
      case domus::ParamKind::size:
        domus::set_param_value(*p, o.extraction, o.levelling, get_integer(value, pred, n));
        break;
      case domus::ParamKind::boolean:
        domus::set_param_value(*p, o.extraction, o.levelling, get_boolean(value, pred, n));
        break;
    }
    return;
  }
  throw_domain_error("domus_extract_option", pair, pred, "unknown option " + name);
}

void set_depth_option(domus::DepthImageParams& p, const std::string& name, term_t value,
                      term_t pair, term_t pred) {
  if (name == "depth_encoding") {
    p.encoding = domus::parse_depth_encoding(get_atom_text(value));
    return;
  }
  for (const auto& opt : kDepthOptions) {
    if (name != opt.name) continue;
    *static_cast<double*>(opt.field(p)) = get_real(value, pred, opt.name);
    return;
  }
  throw_domain_error("domus_load_option", pair, pred, "unknown option " + name);
}

// ------------------------------------------------------------------ error mapping

// What the failing call was about, for the culprit of the ISO error.
struct Subject {
  term_t pred;        // Name/Arity of the public predicate
  term_t subject;     // the path (loading) or the cloud (extraction)
  term_t options;     // the Name-Value pairs, to find the value of a bad parameter (or 0)
};

term_t path_atom(const domus::Error& e, const Subject& s) {
  const term_t t = new_ref();
  if (!e.culprit().empty()) {
    put_path_atom(t, e.culprit());
  } else if (PL_is_atom(s.subject) || PL_is_string(s.subject)) {
    check(PL_put_term(t, s.subject));
    if (PL_is_string(t)) {
      char* text = nullptr;
      size_t len = 0;
      check(PL_get_nchars(t, &len, &text, CVT_STRING | REP_UTF8 | BUF_STACK));
      put_atom(t, std::string(text, len));
    }
  } else {
    check(PL_put_term(t, s.subject));
  }
  return t;
}

// The value given for Prolog option `name` in s.options, or 0.
term_t option_value(const std::string& name, const Subject& s) {
  if (!s.options || name.empty()) return 0;
  const term_t tail = PL_copy_term_ref(s.options);
  const term_t head = new_ref();
  const term_t n = new_ref();
  const term_t v = new_ref();
  while (PL_get_list(tail, head, tail)) {
    if (!PL_get_arg(1, head, n) || !PL_get_arg(2, head, v)) continue;
    char* text = nullptr;
    if (PL_get_chars(n, &text, CVT_ATOM) && name == text) return v;
  }
  return 0;
}

[[noreturn]] void map_error(const domus::Error& e, const Subject& s) {
  std::string msg = e.what();
  const term_t formal = new_ref();
  switch (e.kind()) {
    case domus::ErrorKind::existence:
      check(PL_unify_term(formal, PL_FUNCTOR_CHARS, "existence_error", 2, PL_CHARS, "file",
                          PL_TERM, path_atom(e, s)));
      break;
    case domus::ErrorKind::permission:
      check(PL_unify_term(formal, PL_FUNCTOR_CHARS, "permission_error", 3, PL_CHARS, "open",
                          PL_CHARS, "source_sink", PL_TERM, path_atom(e, s)));
      break;
    case domus::ErrorKind::format:
      check(PL_unify_term(formal, PL_FUNCTOR_CHARS, "domain_error", 2, PL_CHARS, "cloud_file",
                          PL_TERM, path_atom(e, s)));
      break;
    case domus::ErrorKind::empty: {
      // Loading: the path. Extraction: the cloud's source path, or the cloud itself.
      const term_t culprit = e.culprit().empty() ? s.subject : path_atom(e, s);
      check(PL_unify_term(formal, PL_FUNCTOR_CHARS, "domain_error", 2, PL_CHARS,
                          "non_empty_cloud", PL_TERM, culprit));
      break;
    }
    case domus::ErrorKind::domain: {
      // A parameter: domain_error(OptionName, Value). Anything else (e.g. "floor": no floor
      // found to level the cloud): domain_error(Culprit, PathOrCloud).
      std::string name = prolog_option_name(e.culprit());
      if (name.empty()) name = e.culprit().empty() ? std::string("domus_input") : e.culprit();
      msg = e.what_naming(name);  // the message names the option the user wrote
      term_t value = option_value(name, s);  // an option of this call (occupancy: min_above, ...)
      // A parameter the call did not set, found out of bounds by another one set (vertical_gap
      // below a cell set to 0.5 m): its value, the default, rather than the cloud.
      if (const domus::ParamInfo* pi = value ? nullptr : domus::find_param(e.culprit())) {
        value = new_ref();
        const domus::ParamValue v = domus::get_param(*pi, domus::ExtractionParams{}, domus::LevellingParams{});
        if (const double* d = std::get_if<double>(&v)) check(PL_put_float(value, *d));
        else if (const long long* i = std::get_if<long long>(&v)) check(PL_put_int64(value, *i));
        else check(PL_put_atom_chars(value, std::get<bool>(v) ? "true" : "false"));
      }
      if (!value) value = s.subject;
      const term_t a = PL_new_term_refs(2);
      if (!a) throw PlFail();
      put_atom(a, name);
      check(PL_put_term(a + 1, value));
      check(PL_cons_functor(formal, functor("domain_error", 2), a, a + 1));
      break;
    }
    case domus::ErrorKind::internal:
    default:
      check(PL_put_atom_chars(formal, "system_error"));
      break;
  }
  throw_error(formal, s.pred, msg);
}

// Runs f, turning every C++ exception into a Prolog exception (see the file comment).
template <class F>
foreign_t guard(const Subject& s, F&& f) {
  try {
    return f();
  } catch (const PlFail&) {
    throw;
  } catch (const PlException&) {
    throw;
  } catch (const domus::Error& e) {
    map_error(e, s);
  } catch (const std::bad_alloc&) {
    throw;  // resource_error(memory), by the PREDICATE wrapper
  } catch (const std::exception& e) {
    const term_t formal = new_ref();
    check(PL_put_atom_chars(formal, "system_error"));
    throw_error(formal, s.pred, std::string("domus: unexpected C++ exception: ") + e.what());
  } catch (...) {
    const term_t formal = new_ref();
    check(PL_put_atom_chars(formal, "system_error"));
    throw_error(formal, s.pred, "domus: unknown C++ exception");
  }
}

CloudBox* require_cloud(term_t t, term_t pred) {
  CloudBox* b = get_cloud(t);
  if (b == nullptr) throw_type_error("domus_cloud", t, pred, "expected a cloud from domus_load_cloud/2,3");
  return b;
}

bool ends_with_png(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

// ------------------------------------------------------------------ result terms

void put_component(term_t t, const domus::Component& c, bool with_indices) {
  const term_t props = new_ref();
  const term_t item = new_ref();
  const term_t arg = new_ref();
  check(PL_put_nil(props));
  auto push = [&](const char* name) {  // props = [name(arg)|props]; built back to front
    put_compound1(item, name, arg);
    check(PL_cons_list(props, item, props));
  };

  if (with_indices) {
    const term_t h = new_ref();
    check(PL_put_nil(arg));
    for (std::size_t i = c.indices.size(); i-- > 0;) {
      check(PL_put_int64(h, static_cast<int64_t>(c.indices[i])));
      check(PL_cons_list(arg, h, arg));
    }
    push("indices");
  }
  if (c.type != domus::ComponentType::horizontal) {
    check(PL_put_atom_chars(arg, c.top_hidden ? "true" : "false"));
    push("top_hidden");
    check(PL_put_atom_chars(arg, c.top_cut ? "true" : "false"));
    push("top_cut");
    put_pair(arg, c.normal_xy.x(), c.normal_xy.y());
    push("normal_xy");
  }
  {
    const term_t p = new_ref();
    check(PL_put_nil(arg));
    for (std::size_t i = c.footprint.size(); i-- > 0;) {
      put_pair(p, c.footprint[i].x(), c.footprint[i].y());
      check(PL_cons_list(arg, p, arg));
    }
    push("footprint");
  }
  {
    const term_t row = new_ref();
    check(PL_put_nil(arg));
    for (int i = 2; i >= 0; --i) {
      const double v[3] = {c.pca_vectors(i, 0), c.pca_vectors(i, 1), c.pca_vectors(i, 2)};
      put_float_list(row, v, 3);
      check(PL_cons_list(arg, row, arg));
    }
    push("pca_vectors");
  }
  {
    const double v[3] = {c.pca_values(0), c.pca_values(1), c.pca_values(2)};
    put_float_list(arg, v, 3);
    push("pca_values");
  }
  put_float(arg, c.z_max);
  push("z_max");
  put_float(arg, c.z_min);
  push("z_min");
  {
    const term_t xyz = PL_new_term_refs(3);
    if (!xyz) throw PlFail();
    put_float(xyz, c.center.x());
    put_float(xyz + 1, c.center.y());
    put_float(xyz + 2, c.center.z());
    check(PL_cons_functor(arg, functor("point", 3), xyz, xyz + 1, xyz + 2));
    push("center");
  }
  put_float(arg, c.area);
  push("area");
  put_float(arg, c.height_dev);
  push("height_dev");
  put_float(arg, c.height);
  push("height");
  check(PL_put_int64(arg, static_cast<int64_t>(c.points)));
  push("points");

  const term_t a = PL_new_term_refs(3);
  if (!a) throw PlFail();
  put_atom(a, c.id);
  check(PL_put_atom_chars(a + 1, domus::to_string(c.type)));
  check(PL_put_term(a + 2, props));
  check(PL_cons_functor(t, functor("component", 3), a, a + 1, a + 2));
}

void put_components(term_t list, const std::vector<domus::Component>& cs, bool with_indices) {
  const term_t c = new_ref();
  check(PL_put_nil(list));
  for (std::size_t i = cs.size(); i-- > 0;) {
    // Keeps the number of term refs bounded; closed also when a PlFail unwinds (only
    // PL_* failures, whose Prolog exception is already pending, can happen in here).
    PlFrame frame;
    put_component(c, cs[i], with_indices);
    check(PL_cons_list(list, c, list));
  }
}

void put_timing(term_t list, const domus::SceneResult& r) {
  const term_t p = new_ref();
  const term_t ab = PL_new_term_refs(2);
  if (!ab) throw PlFail();
  const functor_t minus = functor("-", 2);
  auto cons = [&](const std::string& stage, double ms) {
    put_atom(ab, stage);
    put_float(ab + 1, ms);
    check(PL_cons_functor(p, minus, ab, ab + 1));
    check(PL_cons_list(list, p, list));
  };
  check(PL_put_nil(list));
  cons("total", r.levelling_ms + r.extraction.total_ms);
  for (std::size_t i = r.extraction.timing.size(); i-- > 0;)
    cons(r.extraction.timing[i].stage, r.extraction.timing[i].ms);
  cons("levelling", r.levelling_ms);
}

// scene(Transform, Method, Components, Timing)
void put_scene(term_t t, const domus::SceneResult& r, bool with_indices) {
  const term_t a = PL_new_term_refs(4);
  if (!a) throw PlFail();
  double T[16];
  for (int i = 0; i < 16; ++i) T[i] = r.levelling.sensor_to_base(i / 4, i % 4);
  put_float_list(a, T, 16);
  put_atom(a + 1, r.levelling.method);
  put_components(a + 2, r.extraction.components, with_indices);
  put_timing(a + 3, r);
  check(PL_cons_functor(t, functor("scene", 4), a, a + 1, a + 2, a + 3));
}

}  // namespace

// ------------------------------------------------------------------ foreign predicates

// '$domus_load_cloud'(+Path, +DepthPairs, +Pred, -Cloud)
NAMED_PREDICATE("$domus_load_cloud", domus_load_cloud, 4) {
  const Subject s{A3.C_, A1.C_, A2.C_};
  return guard(s, [&]() -> foreign_t {
    const auto path = get_path(A1.C_);
    if (!path) {
      if (PL_exception(0)) throw PlFail();  // e.g. not representable in the locale
      throw_type_error("text", A1.C_, A3.C_, "a file name is an atom or a string");
    }
    domus::DepthImageParams depth;
    term_t encoding_pair = 0;
    bool scale_given = false;
    for_each_pair(A2.C_, A3.C_, "domus_load_option",
                  [&](const std::string& name, term_t, term_t value, term_t pair) {
                    set_depth_option(depth, name, value, pair, A3.C_);
                    if (name == "depth_encoding") encoding_pair = pair;
                    if (name == "depth_scale") scale_given = true;
                  });
    // as on the CLI: the scale encoding has no default scale to fall back on silently
    if (depth.encoding == domus::DepthEncoding::scale && !scale_given)
      throw_domain_error("domus_load_option", encoding_pair, A3.C_,
                         "depth_encoding(scale) needs depth_scale(M) [m per unit]");
    domus::validate(depth);  // for every file, not only the PNGs that use them
    auto box = std::make_unique<CloudBox>(ends_with_png(*path) ? domus::load_depth_png(*path, depth)
                                                               : domus::load_cloud(*path));
    CloudBox* raw = box.get();
    const term_t blob = new_ref();
    if (!PL_put_blob(blob, &raw, sizeof raw, &g_cloud_blob)) {
      if (PL_exception(0)) throw PlFail();  // box still owned by unique_ptr: freed
    }
    box.release();  // now owned by the atom; freed by release_cloud
    return PL_unify(A4.C_, blob);
  });
}

// '$domus_block_sigpipe'(-WasBlocked): blocks SIGPIPE in the calling thread (and so in the
// threads it creates from now on, which inherit its mask); WasBlocked is 1 when it already was.
// The HTTP service's threads write to sockets that a client may reset: with the embedded
// Prolog started without signal handling (--no-signals, the host's signals are its own),
// that write raised SIGPIPE and its default action ended the whole process. Blocked, the
// write returns EPIPE, which the HTTP layer handles as a closed connection.
NAMED_PREDICATE("$domus_block_sigpipe", domus_block_sigpipe, 1) {
  sigset_t pipe, old;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  if (pthread_sigmask(SIG_BLOCK, &pipe, &old) != 0) return false;
  return A1.unify_integer(sigismember(&old, SIGPIPE) == 1 ? 1 : 0);
}

// '$domus_restore_sigpipe'(+WasBlocked): unblocks SIGPIPE in the calling thread unless it
// was blocked before '$domus_block_sigpipe'/1 (the threads created meanwhile keep it blocked).
NAMED_PREDICATE("$domus_restore_sigpipe", domus_restore_sigpipe, 1) {
  if (A1.as_int64_t() == 1) return true;
  sigset_t pipe;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  return pthread_sigmask(SIG_UNBLOCK, &pipe, nullptr) == 0;
}

// '$domus_is_cloud'(@Term)
NAMED_PREDICATE("$domus_is_cloud", domus_is_cloud, 1) {
  return get_cloud(A1.C_) != nullptr;
}

// '$domus_cloud_info'(+Cloud, +Pred, -Props)
NAMED_PREDICATE("$domus_cloud_info", domus_cloud_info, 3) {
  const Subject s{A2.C_, A1.C_, 0};
  return guard(s, [&]() -> foreign_t {
    const CloudBox* b = require_cloud(A1.C_, A2.C_);
    const domus::Cloud& c = b->cloud;
    const term_t list = new_ref();
    const term_t item = new_ref();
    const term_t arg = new_ref();
    check(PL_put_nil(list));
    auto push = [&](const char* name) {
      put_compound1(item, name, arg);
      check(PL_cons_list(list, item, list));
    };
    put_path_atom(arg, c.source);
    push("source");
    check(PL_put_atom_chars(arg, c.has_label() ? "true" : "false"));
    push("has_label");
    check(PL_put_atom_chars(arg, c.has_rgb() ? "true" : "false"));
    push("has_rgb");
    check(PL_put_int64(arg, c.height));
    push("height");
    check(PL_put_int64(arg, c.width));
    push("width");
    check(PL_put_atom_chars(arg, c.organized() ? "true" : "false"));
    push("organized");
    check(PL_put_int64(arg, static_cast<int64_t>(b->valid)));
    push("valid_points");
    check(PL_put_int64(arg, static_cast<int64_t>(c.size())));
    push("points");
    return PL_unify(A3.C_, list);
  });
}

// '$domus_process'(+Cloud, +Pairs, +Pred, -Scene)
NAMED_PREDICATE("$domus_process", domus_process, 4) {
  const Subject s{A3.C_, A1.C_, A2.C_};
  return guard(s, [&]() -> foreign_t {
    const CloudBox* b = require_cloud(A1.C_, A3.C_);
    domus::PipelineOptions options;
    options.extraction.keep_indices = false;  // Prolog default: indices(false)
    for_each_pair(A2.C_, A3.C_, "domus_extract_option",
                  [&](const std::string& name, term_t, term_t value, term_t pair) {
                    set_pipeline_option(options, name, value, pair, A3.C_);
                  });
    const domus::SceneResult r = domus::process(b->cloud, options);
    const term_t scene = new_ref();
    put_scene(scene, r, options.extraction.keep_indices);
    return PL_unify(A4.C_, scene);
  });
}

// '$domus_defaults'(-ExtractOptions, -LoadOptions): the core's defaults as Name(Value) lists.
NAMED_PREDICATE("$domus_defaults", domus_defaults, 2) {
  const term_t pred = new_ref();
  check(PL_unify_term(pred, PL_FUNCTOR_CHARS, "/", 2, PL_CHARS, "domus_default_options",
                      PL_INT, 2));
  const Subject s{pred, pred, 0};
  return guard(s, [&]() -> foreign_t {
    domus::PipelineOptions po;
    po.extraction.keep_indices = false;
    const term_t list = new_ref();
    const term_t item = new_ref();
    const term_t arg = new_ref();
    auto push = [&](const char* name) {
      put_compound1(item, name, arg);
      check(PL_cons_list(list, item, list));
    };
    check(PL_put_nil(list));
    check(PL_put_atom_chars(arg, po.extraction.keep_indices ? "true" : "false"));
    push("indices");
    const auto& table = domus::param_table();
    for (std::size_t i = table.size(); i-- > 0;) {
      if (!prolog_param(table[i].option)) continue;
      put_param_value(arg, domus::get_param(table[i], po.extraction, po.levelling));
      push(table[i].option.c_str());
    }
    check(PL_put_atom_chars(arg, domus::to_string(po.levelling.frame)));
    push("frame");
    if (!PL_unify(A1.C_, list)) return false;

    domus::DepthImageParams dp;
    check(PL_put_nil(list));
    check(PL_put_atom_chars(arg, dp.encoding == domus::DepthEncoding::tum     ? "tum"
                                 : dp.encoding == domus::DepthEncoding::sun   ? "sun"
                                 : dp.encoding == domus::DepthEncoding::scale ? "scale"
                                                                              : "mm"));
    push("depth_encoding");
    const std::size_t m = sizeof kDepthOptions / sizeof kDepthOptions[0];
    for (std::size_t i = m; i-- > 0;) {
      put_float(arg, *static_cast<double*>(kDepthOptions[i].field(dp)));
      push(kDepthOptions[i].name);
    }
    return PL_unify(A2.C_, list);
  });
}

// '$domus_params'(-Params): the core's parameter table as Prolog sees it, a list of
// param(Name, Kind, Unit, Default): Name the option name, Kind real, int, size or bool, Unit a
// string ("" for none), Default the core's default. prolog/domus.pl derives its type checks
// of these options from it. keep_indices is left out (Prolog's indices/1, default false).
NAMED_PREDICATE("$domus_params", domus_params, 1) {
  const term_t pred = new_ref();
  check(PL_unify_term(pred, PL_FUNCTOR_CHARS, "/", 2, PL_CHARS, "$domus_params", PL_INT, 1));
  const Subject s{pred, pred, 0};
  return guard(s, [&]() -> foreign_t {
    const domus::ExtractionParams ex;
    const domus::LevellingParams lv;
    const term_t list = new_ref();
    const term_t item = new_ref();
    const term_t a = PL_new_term_refs(4);
    if (!a) throw PlFail();
    const functor_t param = functor("param", 4);
    check(PL_put_nil(list));
    const auto& table = domus::param_table();
    for (std::size_t i = table.size(); i-- > 0;) {
      const domus::ParamInfo& p = table[i];
      if (!prolog_param(p.option)) continue;
      put_atom(a, p.option);
      check(PL_put_atom_chars(a + 1, domus::to_string(p.kind)));
      put_string(a + 2, p.unit);
      put_param_value(a + 3, domus::get_param(p, ex, lv));
      check(PL_cons_functor_v(item, param, a));
      check(PL_cons_list(list, item, list));
    }
    return PL_unify(A1.C_, list);
  });
}

// '$domus_live_clouds'(-N): clouds not yet released by atom GC.
NAMED_PREDICATE("$domus_live_clouds", domus_live_clouds, 1) {
  return A1.unify_integer(static_cast<long>(g_live_clouds.load()));
}

// ------------------------------------------------------------------ occupancy (knowledge base)
// Free space above supporting surfaces for prolog/domus_kb_*.pl and domus_queries.pl (see
// domus/occupancy.hpp). The grid travels as
//   occupancy_grid(X0, Y0, Cell, Cols, Rows, RowStrings, ClutterFrom)
// X0, Y0 the lower-left corner of cell (0,0) [m], Cell [m], RowStrings a list of Rows strings
// of Cols characters (' ' outside, '?' unseen, '.' free, '#' clutter), row 0 = lowest y, and
// ClutterFrom the lower clutter bound used [m]. Never point lists.

namespace {

double get_number(term_t t, term_t pred, const char* what) {
  double d = 0;
  if (!PL_get_float(t, &d)) throw_type_error("float", t, pred, std::string(what) + " needs a number");
  if (!std::isfinite(d)) throw_domain_error(what, t, pred, std::string(what) + " needs a finite number");
  return d;
}

// Arg i (1-based) of t, which must be Name/Arity.
term_t get_arg_of(term_t t, const char* name, size_t arity, size_t i, term_t pred, const char* what) {
  if (!PL_is_functor(t, functor(name, arity)))
    throw_type_error(what, t, pred, std::string("expected ") + name + "/" + std::to_string(arity));
  const term_t a = new_ref();
  check(PL_get_arg(i, t, a));
  return a;
}

Eigen::Vector3d get_xyz(term_t t, const char* name, term_t pred) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = get_number(get_arg_of(t, name, 3, i + 1, pred, name), pred, name);
  return v;
}

std::vector<Eigen::Vector2d> get_polygon(term_t list, term_t pred) {
  std::vector<Eigen::Vector2d> poly;
  const term_t tail = PL_copy_term_ref(list);
  const term_t head = new_ref();
  while (PL_get_list(tail, head, tail)) {
    const double x = get_number(get_arg_of(head, "-", 2, 1, pred, "polygon_vertex"), pred, "polygon");
    const double y = get_number(get_arg_of(head, "-", 2, 2, pred, "polygon_vertex"), pred, "polygon");
    poly.emplace_back(x, y);
  }
  if (!PL_get_nil(tail)) throw_type_error("list", list, pred, "a polygon is a list of X-Y");
  return poly;
}

Eigen::Matrix4d get_transform16(term_t list, term_t pred) {
  Eigen::Matrix4d T;
  const term_t tail = PL_copy_term_ref(list);
  const term_t head = new_ref();
  int n = 0;
  while (n < 16 && PL_get_list(tail, head, tail)) {
    T(n / 4, n % 4) = get_number(head, pred, "transform");
    ++n;
  }
  if (n != 16 || !PL_get_nil(tail))
    throw_domain_error("transform", list, pred, "a transform is a list of 16 numbers, row-major");
  return T;
}

domus::OccupancyGrid get_grid(term_t t, term_t pred) {
  const char* what = "occupancy_grid";
  domus::OccupancyGrid g;
  g.x0_m = get_number(get_arg_of(t, what, 7, 1, pred, what), pred, what);
  g.y0_m = get_number(get_arg_of(t, what, 7, 2, pred, what), pred, what);
  g.cell_m = get_number(get_arg_of(t, what, 7, 3, pred, what), pred, what);
  int cols = 0, rows = 0;
  if (!PL_get_integer(get_arg_of(t, what, 7, 4, pred, what), &cols) ||
      !PL_get_integer(get_arg_of(t, what, 7, 5, pred, what), &rows))
    throw_type_error("integer", t, pred, "occupancy_grid cols and rows are integers");
  g.cols = cols;
  g.rows = rows;
  const term_t tail = PL_copy_term_ref(get_arg_of(t, what, 7, 6, pred, what));
  const term_t head = new_ref();
  while (PL_get_list(tail, head, tail)) {
    char* s = nullptr;
    size_t len = 0;
    if (!PL_get_nchars(head, &len, &s, CVT_STRING | CVT_ATOM | REP_UTF8 | BUF_STACK))
      throw_type_error("string", head, pred, "occupancy_grid rows are strings");
    g.cells.emplace_back(s, len);
  }
  if (!PL_get_nil(tail)) throw_type_error("list", t, pred, "occupancy_grid rows are a list of strings");
  g.clutter_from_m = get_number(get_arg_of(t, what, 7, 7, pred, what), pred, what);
  domus::validate_grid(g);
  return g;
}

// Prefer: none, or point(X, Y) [m] (a robot position).
std::optional<Eigen::Vector2d> get_prefer(term_t t, term_t pred) {
  if (PL_is_functor(t, functor("point", 2)))
    return Eigen::Vector2d(get_number(get_arg_of(t, "point", 2, 1, pred, "point"), pred, "prefer"),
                           get_number(get_arg_of(t, "point", 2, 2, pred, "point"), pred, "prefer"));
  char* a = nullptr;
  if (!PL_get_atom_chars(t, &a) || std::string(a) != "none")
    throw_domain_error("prefer", t, pred, "prefer is none or point(X, Y)");
  return std::nullopt;
}

void put_int(term_t t, long long v) { check(PL_put_int64(t, static_cast<int64_t>(v))); }

void put_grid(term_t t, const domus::OccupancyGrid& g) {
  const term_t a = PL_new_term_refs(7);
  if (!a) throw PlFail();
  put_float(a, g.x0_m);
  put_float(a + 1, g.y0_m);
  put_float(a + 2, g.cell_m);
  put_int(a + 3, g.cols);
  put_int(a + 4, g.rows);
  const term_t h = new_ref();
  check(PL_put_nil(a + 5));
  for (std::size_t i = g.cells.size(); i-- > 0;) {
    put_string(h, g.cells[i]);
    check(PL_cons_list(a + 5, h, a + 5));
  }
  put_float(a + 6, g.clutter_from_m);
  check(PL_cons_functor_v(t, functor("occupancy_grid", 7), a));
}

void put_point2(term_t t, const Eigen::Vector2d& p) {
  const term_t a = PL_new_term_refs(2);
  if (!a) throw PlFail();
  put_float(a, p.x());
  put_float(a + 1, p.y());
  check(PL_cons_functor(t, functor("point", 2), a, a + 1));
}

}  // namespace

// '$domus_occupancy'(+Cloud, +Transform16, +plane(point(X,Y,Z), normal(NX,NY,NZ), Polygon),
//                    +Pairs, +Pred, -Grid)
// Pairs: cell, min_above, max_above, plane_dev, noise_factor (numbers), min_clutter_points,
// closing_cells (integers), as Name-Value.
NAMED_PREDICATE("$domus_occupancy", domus_occupancy, 6) {
  // the plane and its polygon as Name-Value pairs before the options, so that a bad one is
  // the culprit of the core's error (plane: its point or normal; polygon), not the cloud
  const term_t pairs = PL_copy_term_ref(A4.C_);
  auto add = [&](const char* name, term_t value) {
    const term_t pair = new_ref();
    check(PL_unify_term(pair, PL_FUNCTOR_CHARS, "-", 2, PL_CHARS, name, PL_TERM, value));
    check(PL_cons_list(pairs, pair, pairs));
  };
  add("plane", A3.C_);
  const term_t poly = new_ref();
  if (PL_is_compound(A3.C_) && PL_get_arg(3, A3.C_, poly)) add("polygon", poly);
  const Subject s{A5.C_, A1.C_, pairs};
  return guard(s, [&]() -> foreign_t {
    const CloudBox* b = require_cloud(A1.C_, A5.C_);
    const Eigen::Matrix4d T = get_transform16(A2.C_, A5.C_);
    try {
      domus::check_rigid_transform(T);
    } catch (const domus::Error& e) {
      throw_domain_error("transform", A2.C_, A5.C_, e.what());  // the matrix is the culprit, not the cloud
    }
    domus::SurfacePlane plane;
    plane.point = get_xyz(get_arg_of(A3.C_, "plane", 3, 1, A5.C_, "plane"), "point", A5.C_);
    plane.normal = get_xyz(get_arg_of(A3.C_, "plane", 3, 2, A5.C_, "plane"), "normal", A5.C_);
    plane.polygon = get_polygon(get_arg_of(A3.C_, "plane", 3, 3, A5.C_, "plane"), A5.C_);
    domus::OccupancyParams p;
    for_each_pair(A4.C_, A5.C_, "domus_occupancy_option",
                  [&](const std::string& name, term_t, term_t value, term_t pair) {
                    if (name == "cell") p.cell_m = get_real(value, A5.C_, "cell");
                    else if (name == "min_above") p.min_above_m = get_real(value, A5.C_, "min_above");
                    else if (name == "max_above") p.max_above_m = get_real(value, A5.C_, "max_above");
                    else if (name == "plane_dev") p.plane_dev_m = get_real(value, A5.C_, "plane_dev");
                    else if (name == "noise_factor") p.noise_factor = get_real(value, A5.C_, "noise_factor");
                    else if (name == "min_clutter_points") {
                      const long long v = get_integer(value, A5.C_, "min_clutter_points");
                      if (v < 1) throw_domain_error("min_clutter_points", value, A5.C_, "min_clutter_points must be >= 1");
                      p.min_clutter_points = static_cast<std::size_t>(v);
                    } else if (name == "closing_cells") {
                      const long long v = get_integer(value, A5.C_, "closing_cells");
                      if (v < 0 || v > 5) throw_domain_error("closing_cells", value, A5.C_, "closing_cells must be in [0, 5]");
                      p.closing_cells = static_cast<int>(v);
                    } else
                      throw_domain_error("domus_occupancy_option", pair, A5.C_, "unknown option " + name);
                  });
    const domus::OccupancyGrid g = domus::surface_occupancy(b->cloud, T, plane, p);
    const term_t out = new_ref();
    put_grid(out, g);
    return PL_unify(A6.C_, out);
  });
}

// '$domus_free_spot'(+Grid, +RadiusM, +ClutterMarginM, +EdgeMarginM, +Prefer, +Pred, -Spot)
// Prefer: none or point(X,Y). Spot = spot(point(X,Y), ClutterClearance, EdgeClearance,
// FreeArea, FittingCells); fails when no spot fits.
NAMED_PREDICATE("$domus_free_spot", domus_free_spot, 7) {
  // the arguments as Name-Value pairs, so that a bad one is the culprit (not the grid)
  const term_t pairs = new_ref();
  PL_put_nil(pairs);
  const std::pair<const char*, term_t> args[] = {{"radius", A2.C_}, {"clutter_margin", A3.C_}, {"edge_margin", A4.C_}};
  for (const auto& [name, value] : args) {
    const term_t pair = new_ref();
    check(PL_unify_term(pair, PL_FUNCTOR_CHARS, "-", 2, PL_CHARS, name, PL_TERM, value));
    check(PL_cons_list(pairs, pair, pairs));
  }
  const Subject s{A6.C_, A1.C_, pairs};
  return guard(s, [&]() -> foreign_t {
    const domus::OccupancyGrid g = get_grid(A1.C_, A6.C_);
    domus::FreeSpotParams p;
    p.object_radius_m = get_number(A2.C_, A6.C_, "radius");
    p.clutter_margin_m = get_number(A3.C_, A6.C_, "clutter_margin");
    p.edge_margin_m = get_number(A4.C_, A6.C_, "edge_margin");
    p.prefer = get_prefer(A5.C_, A6.C_);
    const auto spot = domus::find_free_spot(g, p);
    if (!spot) return false;
    const term_t a = PL_new_term_refs(5);
    if (!a) throw PlFail();
    put_point2(a, spot->point);
    put_float(a + 1, spot->clutter_clearance_m);
    put_float(a + 2, spot->edge_clearance_m);
    put_float(a + 3, spot->free_area_m2);
    put_int(a + 4, static_cast<long long>(spot->fitting_cells));
    const term_t out = new_ref();
    check(PL_cons_functor_v(out, functor("spot", 5), a));
    return PL_unify(A7.C_, out);
  });
}

// '$domus_clutter_blobs'(+Grid, +Pred, -Blobs): Blobs = [blob(point(X,Y), AreaM2, Cells,
// box(MinX, MinY, MaxX, MaxY)), ...] largest first.
NAMED_PREDICATE("$domus_clutter_blobs", domus_clutter_blobs, 3) {
  const Subject s{A2.C_, A1.C_, 0};
  return guard(s, [&]() -> foreign_t {
    const domus::OccupancyGrid g = get_grid(A1.C_, A2.C_);
    const auto blobs = domus::clutter_blobs(g);
    const term_t list = new_ref();
    const term_t item = new_ref();
    check(PL_put_nil(list));
    for (std::size_t i = blobs.size(); i-- > 0;) {
      const auto& b = blobs[i];
      const term_t a = PL_new_term_refs(4);
      if (!a) throw PlFail();
      put_point2(a, b.centre);
      put_float(a + 1, b.area_m2);
      put_int(a + 2, static_cast<long long>(b.cells));
      const term_t box = PL_new_term_refs(4);
      if (!box) throw PlFail();
      put_float(box, b.min.x());
      put_float(box + 1, b.min.y());
      put_float(box + 2, b.max.x());
      put_float(box + 3, b.max.y());
      check(PL_cons_functor_v(a + 3, functor("box", 4), box));
      check(PL_cons_functor_v(item, functor("blob", 4), a));
      check(PL_cons_list(list, item, list));
    }
    return PL_unify(A3.C_, list);
  });
}

// ------------------------------------------------------------------ the place index blob
// A domus::PlaceIndex for place_for/4 (prolog/domus_queries.pl), as a blob "domus_place_index"
// like the cloud blob: the data is a pointer to a heap PlaceBox, deleted by atom GC. Several
// Prolog threads may share one index (the query service's workers, the C++ API's engines), so
// every use locks the box's mutex.
namespace {

struct PlaceBox {
  std::mutex m;
  domus::PlaceIndex index;
  explicit PlaceBox(const domus::PlaceWeights& w) : index(w) {}
};

int release_place_index(atom_t a) {
  if (PlaceBox** slot = blob_slot<PlaceBox>(a)) {
    delete *slot;
    *slot = nullptr;
  }
  return TRUE;
}

int write_place_index(IOSTREAM* s, atom_t a, int /*flags*/) {
  PlaceBox** slot = blob_slot<PlaceBox>(a);
  const PlaceBox* b = slot ? *slot : nullptr;
  char buf[96];
  std::snprintf(buf, sizeof buf, "<domus_place_index>(%p)", static_cast<const void*>(b));
  return Sfputs(buf, s) >= 0;
}

PL_blob_t make_place_blob_type() {
  PL_blob_t t{};
  t.magic = PL_BLOB_MAGIC;
  t.flags = 0;
  t.name = "domus_place_index";
  t.release = release_place_index;
  t.write = write_place_index;
  return t;
}

PL_blob_t g_place_blob = make_place_blob_type();

PlaceBox* require_place_index(term_t t, term_t pred) {
  void* data = nullptr;
  size_t len = 0;
  PL_blob_t* type = nullptr;
  if (!PL_get_blob(t, &data, &len, &type) || type != &g_place_blob || len != sizeof(PlaceBox*) ||
      *static_cast<PlaceBox**>(data) == nullptr)
    throw_type_error("domus_place_index", t, pred, "expected a place index");
  return *static_cast<PlaceBox**>(data);
}

}  // namespace

// '$domus_place_index_new'(+weights(Flatness, FreeArea, FullAreaM2, Nearness), +Pred, -Index)
NAMED_PREDICATE("$domus_place_index_new", domus_place_index_new, 3) {
  const Subject s{A2.C_, A1.C_, 0};
  return guard(s, [&]() -> foreign_t {
    domus::PlaceWeights w;
    w.flatness = get_number(get_arg_of(A1.C_, "weights", 4, 1, A2.C_, "weights"), A2.C_, "weights");
    w.free_area = get_number(get_arg_of(A1.C_, "weights", 4, 2, A2.C_, "weights"), A2.C_, "weights");
    w.full_area_m2 = get_number(get_arg_of(A1.C_, "weights", 4, 3, A2.C_, "weights"), A2.C_, "weights");
    w.nearness = get_number(get_arg_of(A1.C_, "weights", 4, 4, A2.C_, "weights"), A2.C_, "weights");
    auto box = std::make_unique<PlaceBox>(w);
    PlaceBox* raw = box.get();
    const term_t blob = new_ref();
    if (!PL_put_blob(blob, &raw, sizeof raw, &g_place_blob)) throw PlFail();
    box.release();  // owned by the blob now
    return PL_unify(A3.C_, blob);
  });
}

// '$domus_place_index_put'(+Index, +Surface, +Instance, +FlatnessTerm,
//                          +plane(point(X,Y,Z), normal(NX,NY,NZ)), +Grid,
//                          +fit(RadiusM, ClutterMarginM, EdgeMarginM), +Pred)
// Keeps Surface's free region for that object; fails (keeping nothing for Surface) when the
// object fits nowhere on it.
NAMED_PREDICATE("$domus_place_index_put", domus_place_index_put, 8) {
  const Subject s{A8.C_, A2.C_, 0};
  return guard(s, [&]() -> foreign_t {
    PlaceBox* box = require_place_index(A1.C_, A8.C_);
    domus::PlaceSurface ps;
    ps.surface = get_atom_text(A2.C_);
    ps.instance = get_atom_text(A3.C_);
    ps.flatness_term = get_number(A4.C_, A8.C_, "flatness");
    ps.centre = get_xyz(get_arg_of(A5.C_, "plane", 2, 1, A8.C_, "plane"), "point", A8.C_);
    ps.normal = get_xyz(get_arg_of(A5.C_, "plane", 2, 2, A8.C_, "plane"), "normal", A8.C_);
    const domus::OccupancyGrid g = get_grid(A6.C_, A8.C_);
    domus::FreeSpotParams p;
    p.object_radius_m = get_number(get_arg_of(A7.C_, "fit", 3, 1, A8.C_, "fit"), A8.C_, "radius");
    p.clutter_margin_m = get_number(get_arg_of(A7.C_, "fit", 3, 2, A8.C_, "fit"), A8.C_, "clutter_margin");
    p.edge_margin_m = get_number(get_arg_of(A7.C_, "fit", 3, 3, A8.C_, "fit"), A8.C_, "edge_margin");
    std::optional<domus::FreeRegion> region = domus::free_region(g, p);
    if (!region) return false;
    ps.region = std::move(*region);
    const std::lock_guard<std::mutex> lock(box->m);
    box->index.put(std::move(ps));
    return true;
  });
}

// '$domus_place_index_remove'(+Index, +Instance, +Pred, -Removed): drops Instance's surfaces.
NAMED_PREDICATE("$domus_place_index_remove", domus_place_index_remove, 4) {
  const Subject s{A3.C_, A2.C_, 0};
  return guard(s, [&]() -> foreign_t {
    PlaceBox* box = require_place_index(A1.C_, A3.C_);
    const std::string instance = get_atom_text(A2.C_);
    std::size_t n = 0;
    {
      const std::lock_guard<std::mutex> lock(box->m);
      n = box->index.remove_instance(instance);
    }
    const term_t out = new_ref();
    put_int(out, static_cast<long long>(n));
    return PL_unify(A4.C_, out);
  });
}

// '$domus_place_rank'(+Index, +Prefer, +Pred, -Ranked): Prefer none or point(X, Y) (the
// robot); Ranked = [Score-(Surface-point(X,Y,Z)), ...] best first.
NAMED_PREDICATE("$domus_place_rank", domus_place_rank, 4) {
  const Subject s{A3.C_, A1.C_, 0};
  return guard(s, [&]() -> foreign_t {
    PlaceBox* box = require_place_index(A1.C_, A3.C_);
    const std::optional<Eigen::Vector2d> robot = get_prefer(A2.C_, A3.C_);
    const functor_t minus = functor("-", 2), point = functor("point", 3);
    const term_t list = new_ref();
    check(PL_put_nil(list));
    {
      const std::lock_guard<std::mutex> lock(box->m);
      const std::vector<domus::RankedPlace> ranked = box->index.rank(robot);
      const term_t a = PL_new_term_refs(3);
      const term_t sp = new_ref(), item = new_ref();
      if (!a) throw PlFail();
      for (std::size_t i = ranked.size(); i-- > 0;) {
        const domus::RankedPlace& r = ranked[i];
        for (int k = 0; k < 3; ++k) put_float(a + k, r.point[k]);
        check(PL_cons_functor_v(sp, point, a));
        put_atom(item, r.surface->surface);
        check(PL_cons_functor(sp, minus, item, sp));
        put_float(item, r.score);
        check(PL_cons_functor(item, minus, item, sp));
        check(PL_cons_list(list, item, list));
      }
    }
    return PL_unify(A4.C_, list);
  });
}

// '$domus_labels_near'(+Cloud, +Transform16, +point(X,Y), +RadiusM, +ZMin, +ZMax, -Counts):
// Counts = [Label-N, ...] of the valid points within RadiusM of (X, Y) with ZMin =< z =< ZMax
// after the transform (for tests against labelled clouds; [] without labels).
NAMED_PREDICATE("$domus_labels_near", domus_labels_near, 7) {
  const term_t pred = new_ref();
  check(PL_unify_term(pred, PL_FUNCTOR_CHARS, "/", 2, PL_CHARS, "$domus_labels_near", PL_INT, 7));
  const Subject s{pred, A1.C_, 0};
  return guard(s, [&]() -> foreign_t {
    const CloudBox* b = require_cloud(A1.C_, pred);
    const Eigen::Matrix4d T = get_transform16(A2.C_, pred);
    const Eigen::Vector2d c(get_number(get_arg_of(A3.C_, "point", 2, 1, pred, "point"), pred, "point"),
                            get_number(get_arg_of(A3.C_, "point", 2, 2, pred, "point"), pred, "point"));
    const auto counts = domus::labels_near(b->cloud, T, c, get_number(A4.C_, pred, "radius"),
                                           get_number(A5.C_, pred, "z_min"), get_number(A6.C_, pred, "z_max"));
    const term_t list = new_ref();
    const term_t item = new_ref();
    const term_t ab = PL_new_term_refs(2);
    if (!ab) throw PlFail();
    check(PL_put_nil(list));
    for (std::size_t i = counts.size(); i-- > 0;) {
      put_int(ab, counts[i].first);
      put_int(ab + 1, static_cast<long long>(counts[i].second));
      check(PL_cons_functor(item, functor("-", 2), ab, ab + 1));
      check(PL_cons_list(list, item, list));
    }
    return PL_unify(A7.C_, list);
  });
}
