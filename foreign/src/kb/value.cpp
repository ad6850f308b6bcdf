// domus::kb::Value, Solution and quoted(): plain C++, no Prolog.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "domus/kb.hpp"

namespace domus::kb {

const char* kind_name(Value::Kind k) {
  switch (k) {
    case Value::Kind::Integer: return "integer";
    case Value::Kind::Float: return "float";
    case Value::Kind::Atom: return "atom";
    case Value::Kind::String: return "string";
    case Value::Kind::Point: return "point";
    case Value::Kind::List: return "list";
    case Value::Kind::Compound: return "compound";
    case Value::Kind::Variable: return "variable";
    case Value::Kind::Other: return "other";
  }
  return "?";
}

namespace {

[[noreturn]] void mismatch(const char* wanted, const Value& v) {
  throw TypeMismatch(std::string("domus::kb::Value: expected ") + wanted + ", found " +
                     kind_name(v.kind()) + " " + v.to_text());
}

const std::vector<Value>& no_values() {
  static const std::vector<Value> none;
  return none;
}

// Escapes the characters that must be escaped between the quotes `q` of a Prolog atom or string.
void append_escaped(std::string& out, const std::string& s, char q) {
  out += q;
  for (unsigned char c : s) {
    switch (c) {
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c == static_cast<unsigned char>(q)) {
          out += '\\';
          out += static_cast<char>(c);
        } else if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%x\\", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += q;
}

bool is_plain_atom(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_') || c >= 0x80) return false;
  return true;
}

std::string float_text(double v) {
  if (std::isnan(v)) return "1.5NaN";
  if (std::isinf(v)) return v > 0 ? "1.0Inf" : "-1.0Inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) {
    s += ".0";
  } else if (s.find('.') == std::string::npos) {
    s.insert(s.find('e'), ".0");  // 1e+20 -> 1.0e+20 (Prolog wants a fraction before e)
  }
  return s;
}

void write_text(std::string& out, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Integer: out += std::to_string(v.as_integer()); break;
    case Value::Kind::Float: out += float_text(v.as_number()); break;
    case Value::Kind::Atom: out += is_plain_atom(v.as_atom()) ? v.as_atom() : quoted(v.as_atom()); break;
    case Value::Kind::String: append_escaped(out, v.as_string(), '"'); break;
    case Value::Kind::Point: {
      const Point p = v.as_point();
      out += "point(" + float_text(p.x) + "," + float_text(p.y) + "," + float_text(p.z) + ")";
      break;
    }
    case Value::Kind::List: {
      out += '[';
      bool first = true;
      for (const auto& item : v.as_list()) {
        if (!first) out += ',';
        first = false;
        write_text(out, item);
      }
      out += ']';
      break;
    }
    case Value::Kind::Compound: {
      out += is_plain_atom(v.name()) ? v.name() : quoted(v.name());
      out += '(';
      bool first = true;
      for (const auto& a : v.args()) {
        if (!first) out += ',';
        first = false;
        write_text(out, a);
      }
      out += ')';
      break;
    }
    case Value::Kind::Variable:
    case Value::Kind::Other: out += v.text(); break;
  }
}

}  // namespace

Value Value::list(std::vector<Value> items) {
  Value v;
  v.items_ = std::make_shared<const std::vector<Value>>(std::move(items));
  return v;
}

Value Value::compound(std::string name, std::vector<Value> args) {
  if (args.empty()) throw std::invalid_argument("domus::kb::Value::compound: " + name + " needs at least one argument");
  Value v(Kind::Compound, std::move(name));
  v.items_ = std::make_shared<const std::vector<Value>>(std::move(args));
  return v;
}

std::int64_t Value::as_integer() const {
  if (kind_ != Kind::Integer) mismatch("an integer", *this);
  return int_;
}
double Value::as_number() const {
  if (kind_ == Kind::Integer) return static_cast<double>(int_);
  if (kind_ != Kind::Float) mismatch("a number", *this);
  return float_;
}
const std::string& Value::as_atom() const {
  if (kind_ != Kind::Atom) mismatch("an atom", *this);
  return text_;
}
const std::string& Value::as_string() const {
  if (kind_ != Kind::String) mismatch("a string", *this);
  return text_;
}
Point Value::as_point() const {
  if (kind_ != Kind::Point) mismatch("a point(X,Y,Z)", *this);
  return point_;
}
const std::vector<Value>& Value::as_list() const {
  if (kind_ != Kind::List) mismatch("a list", *this);
  return items_ ? *items_ : no_values();
}
const std::string& Value::name() const {
  if (kind_ != Kind::Compound) mismatch("a compound", *this);
  return text_;
}
const std::vector<Value>& Value::args() const {
  if (kind_ != Kind::Compound) mismatch("a compound", *this);
  return *items_;
}

std::string Value::to_text() const {
  std::string out;
  write_text(out, *this);
  return out;
}

bool Value::operator==(const Value& o) const {
  if (kind_ != o.kind_) return false;
  switch (kind_) {
    case Kind::Integer: return int_ == o.int_;
    case Kind::Float: return float_ == o.float_;
    case Kind::Point: return point_ == o.point_;
    case Kind::List: return as_list() == o.as_list();
    case Kind::Compound: return text_ == o.text_ && *items_ == *o.items_;
    default: return text_ == o.text_;
  }
}

bool Solution::has(const std::string& var) const {
  for (const auto& b : bindings_)
    if (b.first == var) return true;
  return false;
}

const Value& Solution::operator[](const std::string& var) const {
  for (const auto& b : bindings_)
    if (b.first == var) return b.second;
  std::string names;
  for (const auto& b : bindings_) names += (names.empty() ? "" : ", ") + b.first;
  throw std::out_of_range("domus::kb::Solution: no variable " + var + " (the solution binds: " +
                          (names.empty() ? std::string("nothing") : names) + ")");
}

namespace {

void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);  // UTF-8 passes through
        }
    }
  }
  out += '"';
}

void json_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

void json_value(std::string& out, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Integer: out += std::to_string(v.as_integer()); break;
    case Value::Kind::Float: json_number(out, v.as_number()); break;
    case Value::Kind::Atom: json_string(out, v.as_atom()); break;
    case Value::Kind::String: json_string(out, v.as_string()); break;
    case Value::Kind::Point: {
      const Point p = v.as_point();
      out += '[';
      json_number(out, p.x);
      out += ", ";
      json_number(out, p.y);
      out += ", ";
      json_number(out, p.z);
      out += ']';
      break;
    }
    case Value::Kind::List: {
      out += '[';
      bool first = true;
      for (const auto& item : v.as_list()) {
        if (!first) out += ", ";
        first = false;
        json_value(out, item);
      }
      out += ']';
      break;
    }
    case Value::Kind::Compound: {
      out += "{\"name\": ";
      json_string(out, v.name());
      out += ", \"args\": ";
      json_value(out, Value::list(v.args()));
      out += '}';
      break;
    }
    case Value::Kind::Variable: out += "null"; break;
    case Value::Kind::Other: json_string(out, v.text()); break;
  }
}

}  // namespace

std::string to_json(const Value& value) {
  std::string out;
  json_value(out, value);
  return out;
}

std::string to_json(const Solution& solution) {
  std::string out = "{";
  bool first = true;
  for (const auto& [name, value] : solution) {
    if (!first) out += ", ";
    first = false;
    json_string(out, name);
    out += ": ";
    json_value(out, value);
  }
  return out + "}";
}

std::string to_json(const std::vector<Solution>& solutions) {
  std::string out = "{\"solutions\": [";
  for (std::size_t i = 0; i < solutions.size(); ++i) out += (i ? ", " : "") + to_json(solutions[i]);
  return out + "]}";
}

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? c : c & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    static const std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

std::string quoted(const std::string& atom_text) {
  // Text that is not UTF-8 would be read back as other characters (two bytes came back as four)
  if (!valid_utf8(atom_text)) throw std::invalid_argument("domus::kb::quoted: the text is not valid UTF-8");
  std::string out;
  append_escaped(out, atom_text, '\'');
  return out;
}

}  // namespace domus::kb
