// Term helpers shared by the binding files (domus_pl.cpp, recognition_pl.cpp). Include it
// after SWI-cpp2.h, which every binding file includes last of the library headers.
#pragma once

#include <cstddef>
#include <string>

namespace domus::pl {

// Throws PlFail when a Prolog API call failed; a pending Prolog exception (if any) is then
// raised by SWI-Prolog.
inline void check(int rc) {
  if (!rc) throw PlFail();
}

inline term_t new_ref() {
  const term_t t = PL_new_term_ref();
  if (!t) throw PlFail();
  return t;
}

inline void put_atom(term_t t, const std::string& s) {
  PL_put_variable(t);
  check(PL_unify_chars(t, PL_ATOM | REP_UTF8, s.size(), s.data()));
}

inline void put_string(term_t t, const std::string& s) {
  PL_put_variable(t);
  check(PL_unify_chars(t, PL_STRING | REP_UTF8, s.size(), s.data()));
}

inline functor_t functor(const char* name, std::size_t arity) {
  const atom_t a = PL_new_atom(name);
  if (!a) throw PlFail();
  const functor_t f = PL_new_functor(a, arity);
  PL_unregister_atom(a);
  if (!f) throw PlFail();
  return f;
}

}  // namespace domus::pl
