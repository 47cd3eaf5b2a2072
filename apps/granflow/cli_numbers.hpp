// Whole-number values on the command line (--threads, --jobs), read the same
// way by every command so that each accepts and refuses the same texts.
#pragma once
#include <cerrno>
#include <cstdlib>
#include <optional>
#include <string>

namespace granflow {

// `text` as a whole number in [lo, hi]; nothing when it is not one: empty,
// a sign or blank in front ("+4", " 4"), anything after the digits ("4x",
// "4.0"), or out of range.
inline std::optional<long> whole_number(const std::string& text, long lo, long hi) {
  if (text.empty() || !(text[0] == '-' || (text[0] >= '0' && text[0] <= '9'))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0' || n < lo || n > hi) return std::nullopt;
  return n;
}

}  // namespace granflow
