#include "granflow/yaml_tree.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace granflow {

namespace fs = std::filesystem;

const YNode::Entry* YNode::find_entry(std::string_view key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}
const YNode* YNode::find(std::string_view key) const {
  const Entry* e = find_entry(key);
  return e ? &e->node : nullptr;
}
YNode* YNode::find(std::string_view key) {
  for (auto& e : entries)
    if (e.key == key) return &e.node;
  return nullptr;
}

std::string YNode::kind_name() const {
  switch (kind) {
    case Kind::Null:
      return "empty";
    case Kind::Scalar:
      return "a single value";
    case Kind::Sequence:
      return "a list";
    case Kind::Map:
      return "a map";
  }
  return "?";
}

namespace {

SourceLocation loc_of(const YAML::Mark& m, const std::string& file) {
  SourceLocation l;
  l.file = file;
  if (m.line >= 0) l.line = m.line + 1;
  if (m.column >= 0) l.column = m.column + 1;
  return l;
}

struct Converter {
  const std::string& file;
  std::size_t nodes = 0;

  YNode convert(const YAML::Node& n) {
    if (++nodes > kMaxScenarioNodes)
      throw InputError(loc_of(n.Mark(), file), "document too large: more than " + std::to_string(kMaxScenarioNodes) +
                                                   " values (after expanding aliases)");
    YNode out;
    out.location = loc_of(n.Mark(), file);
    const std::string& tag = n.Tag();
    if (!tag.empty() && tag != "?" && tag != "!" && tag != "tag:yaml.org,2002:str" && tag != "tag:yaml.org,2002:map" &&
        tag != "tag:yaml.org,2002:seq")
      throw InputError(out.location, "YAML tag '" + tag + "' is not supported in scenarios");
    switch (n.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        out.kind = YNode::Kind::Null;
        break;
      case YAML::NodeType::Scalar:
        out.kind = YNode::Kind::Scalar;
        out.scalar = n.Scalar();
        break;
      case YAML::NodeType::Sequence:
        out.kind = YNode::Kind::Sequence;
        for (const auto& item : n) out.items.push_back(convert(item));
        break;
      case YAML::NodeType::Map: {
        out.kind = YNode::Kind::Map;
        std::set<std::string> seen;
        for (const auto& kv : n) {
          SourceLocation kl = loc_of(kv.first.Mark(), file);
          if (!kv.first.IsScalar())
            throw InputError(kl, "map keys must be plain names, not " + std::string(kv.first.IsMap()        ? "a map"
                                                                                    : kv.first.IsSequence() ? "a list"
                                                                                                            : "empty"));
          const std::string& key = kv.first.Scalar();
          if (!seen.insert(key).second)
            throw InputError(kl, "duplicate key '" + key + "' (each key may appear once in a map)");
          YNode::Entry e;
          e.key = key;
          e.key_location = kl;
          e.node = convert(kv.second);
          out.entries.push_back(std::move(e));
        }
        break;
      }
    }
    return out;
  }
};

}  // namespace

namespace {

// Records where the first event of a document is; used to find what the
// parser left unread.
struct FirstEvent final : YAML::EventHandler {
  YAML::Mark mark;
  bool content = false;  // saw anything but an empty (null) document
  bool seen = false;
  void at(const YAML::Mark& m, bool real) {
    if (!seen) mark = m;
    seen = true;
    content = content || real;
  }
  void OnDocumentStart(const YAML::Mark& m) override { at(m, false); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { at(m, false); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { at(m, true); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { at(m, true); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    at(m, true);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    at(m, true);
  }
  void OnMapEnd() override {}
};

// Counts "---" document-start markers that follow content: per the YAML spec
// a marker at column 0 cannot occur inside a scalar, so each one after the
// first document's content starts another document.
bool has_second_document(const std::string& text) {
  bool content = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    const bool marker =
        line.starts_with("---") && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    if (marker && content) return true;
    std::size_t first = line.find_first_not_of(" \t\r");
    if (!marker && first != std::string_view::npos && line[first] != '#' && line[first] != '%') content = true;
    if (marker && line.find_first_not_of(" \t\r", 3) != std::string_view::npos) content = true;  // "--- value"
    pos = end + 1;
  }
  return false;
}

}  // namespace

YNode parse_yaml_text(const std::string& text, const std::string& file_name) {
  YAML::Node doc;
  try {
    // YAML::LoadAll is not used: yaml-cpp 0.7 loops forever, allocating, on
    // some malformed input (e.g. a stray ','; yaml-cpp issue #1040, fixed
    // upstream in 0.8.1). Load reads one document; a second bounded pass finds
    // anything the parser left unread.
    doc = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    FirstEvent first, rest;
    parser.HandleNextDocument(first);
    if (parser.HandleNextDocument(rest)) {
      if (has_second_document(text))
        throw InputError(SourceLocation{file_name, 0, 0},
                         "holds more than one YAML document ('---'); a scenario is one document");
      throw InputError(loc_of(rest.mark, file_name),
                       "malformed YAML: the parser stopped here and could not read the rest "
                       "(check for a stray ',', ']' or '}')");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(loc_of(e.mark, file_name), "malformed YAML: " + e.msg);
  }
  Converter c{file_name};
  try {
    return c.convert(doc);
  } catch (const YAML::Exception& e) {
    throw InputError(loc_of(e.mark, file_name), "malformed YAML: " + e.msg);
  }
}

YNode parse_yaml_file(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(SourceLocation{name, 0, 0}, "cannot read scenario file: no such file");
  if (!fs::is_regular_file(st))
    throw InputError(SourceLocation{name, 0, 0}, "cannot read scenario file: not a regular file");
  // Read at most the limit plus one byte whatever size the file claims
  // (files under /proc report 0 and may be endless).
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{name, 0, 0}, "cannot read scenario file: permission denied or unreadable");
  std::string text(kMaxScenarioFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(SourceLocation{name, 0, 0}, "cannot read scenario file: read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioFileBytes)
    throw InputError(SourceLocation{name, 0, 0}, "scenario file too large (the limit is 16 MiB)");
  if (text.find('\0') != std::string::npos)
    throw InputError(SourceLocation{name, 0, 0}, "not a text file (it contains NUL bytes)");
  return parse_yaml_text(text, name);
}

namespace {
void emit(YAML::Emitter& out, const YNode& n) {
  switch (n.kind) {
    case YNode::Kind::Null:
      out << YAML::Null;
      break;
    case YNode::Kind::Scalar:
      out << n.scalar;
      break;
    case YNode::Kind::Sequence:
      out << YAML::BeginSeq;
      for (const auto& i : n.items) emit(out, i);
      out << YAML::EndSeq;
      break;
    case YNode::Kind::Map:
      out << YAML::BeginMap;
      for (const auto& e : n.entries) {
        out << YAML::Key << e.key << YAML::Value;
        emit(out, e.node);
      }
      out << YAML::EndMap;
      break;
  }
}
}  // namespace

std::string to_yaml(const YNode& node) {
  YAML::Emitter out;
  emit(out, node);
  return std::string(out.c_str()) + "\n";
}

}  // namespace granflow
