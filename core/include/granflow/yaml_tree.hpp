// A scenario document as a plain tree that remembers, for every node and every
// map key, the file, line and column it came from. yaml-cpp parses; this tree is
// what the rest of granflow reads, so that merged documents (extends/include)
// still point each value at the file that set it.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "granflow/errors.hpp"

namespace granflow {

struct YNode {
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind = Kind::Null;
  std::string scalar;        // Scalar
  std::vector<YNode> items;  // Sequence
  struct Entry;
  std::vector<Entry> entries;  // Map, in document order
  SourceLocation location;

  bool is_null() const { return kind == Kind::Null; }
  bool is_scalar() const { return kind == Kind::Scalar; }
  bool is_sequence() const { return kind == Kind::Sequence; }
  bool is_map() const { return kind == Kind::Map; }
  const YNode* find(std::string_view key) const;
  YNode* find(std::string_view key);
  const Entry* find_entry(std::string_view key) const;
  std::string kind_name() const;  // "a map", "a list", "a value", "empty"
};

struct YNode::Entry {
  std::string key;
  SourceLocation key_location;
  YNode node;
};

// Limits that keep a hostile or broken file from exhausting memory: alias
// expansion ("billion laughs") and sheer size are refused with an error.
inline constexpr std::size_t kMaxScenarioNodes = 1'000'000;
inline constexpr std::uintmax_t kMaxScenarioFileBytes = 16u << 20;

// Parse YAML text (file name used for messages only). Throws InputError.
YNode parse_yaml_text(const std::string& text, const std::string& file_name);
// Read and parse one file. Throws InputError (unreadable, not a regular file,
// too large, malformed).
YNode parse_yaml_file(const std::filesystem::path& path);

// Writes the tree back as YAML (used to save the resolved scenario).
std::string to_yaml(const YNode& node);

}  // namespace granflow
