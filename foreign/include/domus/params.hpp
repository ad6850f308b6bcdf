// The tunable parameters of the core, described once: every numeric and boolean field of
// ExtractionParams and LevellingParams (not LevellingParams::frame, an enum) with its name,
// kind, unit and a one-line doc. The command's `--param name=value` and the Prolog binding's
// options are derived from this table.
//
// Ranges are not in the table: validate(ExtractionParams) and estimate_levelling() check them
// and throw domus::Error(domain) naming the C++ field. The setters below only check that a
// value fits the field's kind (a finite number, an integer that fits, a count >= 0, a bool).
#pragma once
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "domus/extraction.hpp"
#include "domus/levelling.hpp"

namespace domus {

enum class ParamKind {
  real,     // double: any finite number
  integer,  // int
  size,     // std::size_t: an integer >= 0
  boolean   // bool
};

const char* to_string(ParamKind kind);  // "real", "int", "size", "bool"

// Typed access to the field: a member pointer into ExtractionParams or LevellingParams.
using ParamField =
    std::variant<double ExtractionParams::*, int ExtractionParams::*, std::size_t ExtractionParams::*,
                 bool ExtractionParams::*, double LevellingParams::*, std::size_t LevellingParams::*>;

// A parameter value: real -> double; integer and size -> long long; boolean -> bool.
using ParamValue = std::variant<double, long long, bool>;

struct ParamInfo {
  std::string name;    // the C++ field name, e.g. "floor_cut_m"
  std::string option;  // the name without its unit suffix (_m, _m2, _deg), e.g. "floor_cut";
                       //   the Prolog option name
  ParamKind kind;
  std::string unit;    // "m", "m^2", "deg", "cells", "points", or "" (ratio, count, flag)
  std::string doc;     // one line, no newline
  ParamField field;
  bool levelling() const;  // a field of LevellingParams (else of ExtractionParams)
};

// Every parameter: those of ExtractionParams in declaration order, then those of
// LevellingParams in declaration order.
const std::vector<ParamInfo>& param_table();

// The entry with this C++ name / this option name; nullptr when there is none.
const ParamInfo* find_param(const std::string& name);
const ParamInfo* find_param_option(const std::string& option);

// The option name of a C++ field name: without a trailing "_m", "_m2" or "_deg".
std::string param_option_name(const std::string& name);

// The current value of a parameter.
ParamValue get_param(const ParamInfo& p, const ExtractionParams& ex, const LevellingParams& lv);

// Sets a parameter from a value. real: a finite double or a long long; integer: a long long
// that fits an int; size: a long long >= 0; boolean: a bool. Anything else throws
// domus::Error(domain, "...", p.name).
void set_param_value(const ParamInfo& p, ExtractionParams& ex, LevellingParams& lv, const ParamValue& v);

// Sets a parameter from text. real: a finite decimal number; integer, size: a decimal integer;
// boolean: true/false, 1/0, yes/no, on/off. Throws domus::Error(domain, "...", p.name) for a
// malformed or out-of-kind value.
void set_param_text(const ParamInfo& p, ExtractionParams& ex, LevellingParams& lv, const std::string& text);

// The same by C++ name; an unknown name throws domus::Error(domain, "unknown parameter ...", name).
void set_param(ExtractionParams& ex, LevellingParams& lv, const std::string& name, const std::string& text);

// A value as text: "0.1", "300", "true".
std::string format_param_value(const ParamValue& v);

}  // namespace domus
