// Error types. Every error a user can cause carries where it happened (file,
// line, column) and, where it applies, the component and parameter involved,
// so the command line can print one clear line and exit non-zero.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace granflow {

struct SourceLocation {
  std::string file;  // empty when the value did not come from a file
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  bool known() const { return !file.empty() || line > 0; }
  std::string str() const;  // "file:line:col" or "file" or ""
};

// A problem with what the user wrote: scenario, parameter, unit, command line.
class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string message, std::string component = {}, std::string parameter = {});
  // Out of line on purpose: the vtable and type_info then live in the core
  // only, so an error thrown by plugin code stays valid after the plugin is
  // unloaded during stack unwinding.
  ~InputError() override;
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }
  const std::string& component() const { return component_; }
  const std::string& parameter() const { return parameter_; }

 private:
  SourceLocation where_;
  std::string message_, component_, parameter_;
};

// A plugin that cannot be found, opened, or accepted.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;  // out of line: see InputError
};

// A failure while a run is going (watchdogs, I/O during the run).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~RunError() override;  // out of line: see InputError
};

// "did you mean 'x'?" helper: the closest candidate within a small edit
// distance, or empty when nothing is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);
// A number for messages: up to 10 significant digits, no trailing zeros.
std::string number_text(double v);
std::string join(const std::vector<std::string>& items, const std::string& sep = ", ");

}  // namespace granflow
