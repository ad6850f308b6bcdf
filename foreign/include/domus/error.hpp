// Domus error type: every failure of the core is a domus::Error with a kind that the
// binding layer maps onto an ISO error term and the CLI onto a message + exit code.
#pragma once
#include <cctype>
#include <stdexcept>
#include <string>

namespace domus {

enum class ErrorKind {
  existence,   // a file that does not exist            -> existence_error(file, Path)
  permission,  // a file that cannot be opened          -> permission_error(open, source_sink, Path)
  format,      // a corrupt or unsupported file         -> syntax_error / domain_error(cloud_file, Path)
  domain,      // a parameter outside its domain        -> domain_error(What, Value)
  empty,       // an input with no valid point at all   -> domain_error(non_empty_cloud, Path)
  internal     // anything else                          -> system_error
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string what_arg, std::string culprit = {})
      : std::runtime_error(std::move(what_arg)), kind_(kind), culprit_(std::move(culprit)) {}
  ErrorKind kind() const noexcept { return kind_; }
  // The offending file path, option name or value (used as the ISO error's culprit).
  const std::string& culprit() const noexcept { return culprit_; }
  // The message with the culprit's first whole-word mention (a parameter's C++ name, cell_m)
  // spelt `name`, a front-end's name for it (the Prolog option cell, the flag --max-depth).
  std::string what_naming(const std::string& name) const {
    std::string msg = what();
    const std::string& from = culprit_;
    if (from.empty() || from == name) return msg;
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = msg.find(from); at != std::string::npos; at = msg.find(from, at + 1))
      if ((at == 0 || !word(msg[at - 1])) && (at + from.size() == msg.size() || !word(msg[at + from.size()])))
        return msg.replace(at, from.size(), name);
    return msg;
  }

 private:
  ErrorKind kind_;
  std::string culprit_;
};

}  // namespace domus
