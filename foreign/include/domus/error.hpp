// Domus error type: every failure of the core is a domus::Error with a kind that the
// binding layer maps onto an ISO error term and the CLI onto a message + exit code.
#pragma once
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

 private:
  ErrorKind kind_;
  std::string culprit_;
};

}  // namespace domus
