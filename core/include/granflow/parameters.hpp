// Declared parameters. A component declares each parameter once (name, type,
// unit, default or required, allowed range, one-line doc) in a ParamSchema.
// That one declaration validates the scenario block (unknown keys with "did
// you mean", types, units, ranges, required values), fills defaults, and
// generates `granflow describe` and docs/scenario-reference.md. Physics code
// reads values only through the typed getters of Parameters.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granflow/errors.hpp"
#include "granflow/units.hpp"
#include "granflow/yaml_tree.hpp"

namespace granflow {

using Vec3 = Eigen::Vector3d;

enum class ParamType { Number, Integer, Bool, String, Enum, Vector3, List, Block };
std::string type_name(ParamType t);

class ParamSchema;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Number;
  ParamType element = ParamType::Number;  // element type of a List
  std::string unit;                       // declared unit ("" = dimensionless)
  Unit unit_si;                           // parsed form of `unit`
  bool required = false;
  bool has_default = false;
  // Default, stored in SI as the typed value would be.
  double def_number = 0;
  long long def_integer = 0;
  bool def_bool = false;
  std::string def_string;
  Vec3 def_vec3 = Vec3::Zero();
  std::vector<double> def_numbers;
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  std::optional<std::size_t> min_items, max_items;  // List length
  std::vector<std::string> choices;                 // Enum
  std::shared_ptr<const ParamSchema> block;         // Block, or List of Block
  std::string doc;

  // Fluent declaration.
  ParamSpec& with_unit(std::string u);
  ParamSpec& make_required();
  ParamSpec& default_number(double v);  // in SI
  ParamSpec& default_integer(long long v);
  ParamSpec& default_bool(bool v);
  ParamSpec& default_string(std::string v);
  ParamSpec& default_vec3(const Vec3& v);
  ParamSpec& default_numbers(std::vector<double> v);
  ParamSpec& at_least(double v);  // min, inclusive
  ParamSpec& above(double v);     // min, exclusive
  ParamSpec& at_most(double v);   // max, inclusive
  ParamSpec& below(double v);     // max, exclusive
  ParamSpec& items(std::size_t lo, std::size_t hi = static_cast<std::size_t>(-1));
  ParamSpec& describe(std::string d);

  std::string range_text() const;    // "> 0", "[0, 1]", "" when unbounded
  std::string default_text() const;  // "required", "none", or the default written out
  std::string type_text() const;     // "number [N/m]", "list of number [m]", "enum {a, b}"
};

class ParamSchema {
 public:
  ParamSchema() = default;
  explicit ParamSchema(std::string doc) : doc_(std::move(doc)) {}

  ParamSpec& number(std::string name, std::string unit = "");
  ParamSpec& integer(std::string name);
  ParamSpec& boolean(std::string name);
  ParamSpec& string(std::string name);
  ParamSpec& enumeration(std::string name, std::vector<std::string> choices);
  ParamSpec& vector3(std::string name, std::string unit = "");
  ParamSpec& list(std::string name, ParamType element, std::string unit = "");
  ParamSpec& block(std::string name, ParamSchema schema);
  ParamSpec& list_of_blocks(std::string name, ParamSchema schema);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;
  // The parameters `names`, declared as here (unit, range, description) but
  // all optional and without defaults: what a block that overrides some of
  // them for a subset (a species pair, some walls) may set. A name this
  // schema does not declare is a programming error (std::logic_error).
  ParamSchema optional_subset(const std::vector<std::string>& names, std::string doc = "") const;
  std::vector<std::string> names() const;
  const std::string& doc() const { return doc_; }
  void set_doc(std::string d) { doc_ = std::move(d); }

 private:
  ParamSpec& add(std::string name, ParamType t);
  std::string doc_;
  std::vector<ParamSpec> specs_;
};

class Parameters;

struct ParamValue {
  ParamType type = ParamType::Number;
  bool present = false;  // set in the scenario or by a default
  bool from_scenario = false;
  double number = 0;
  long long integer = 0;
  bool boolean = false;
  std::string text;  // String and Enum
  Vec3 vec3 = Vec3::Zero();
  std::vector<double> numbers;
  std::vector<long long> integers;
  std::vector<std::string> strings;
  std::vector<Parameters> blocks;  // Block (one element) or List of Block
  SourceLocation location;
};

// What a validation is about, for messages: "component 'lsd' (linear_spring_dashpot)".
struct ParamContext {
  std::string what;  // e.g. "component 'gravity' (gravity)" or "section 'simulation'"
  std::string component;
};

// Validated, typed values of one block. Reading a name the schema does not
// declare is a programming error (std::logic_error), not an input error.
class Parameters {
 public:
  Parameters() = default;

  double number(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool flag(const std::string& name) const;
  const std::string& string(const std::string& name) const;  // String or Enum
  const Vec3& vec3(const std::string& name) const;
  const std::vector<double>& numbers(const std::string& name) const;
  const std::vector<long long>& integers(const std::string& name) const;
  const std::vector<std::string>& strings(const std::string& name) const;
  const Parameters& block(const std::string& name) const;
  const std::vector<Parameters>& blocks(const std::string& name) const;
  // True when the value was given or has a default.
  bool has(const std::string& name) const;
  // True when the scenario itself set it.
  bool given(const std::string& name) const;
  SourceLocation location(const std::string& name) const;
  const SourceLocation& block_location() const { return location_; }
  const ParamContext& context() const { return context_; }

  // An InputError pointing at parameter `name`, for checks that involve
  // several parameters or the rest of the scene (throw the result).
  InputError error(const std::string& name, const std::string& message) const;

 private:
  friend Parameters validate_parameters(const ParamSchema&, const YNode&, const ParamContext&,
                                        const std::vector<std::string>&);
  const ParamValue& get(const std::string& name, ParamType t) const;
  std::map<std::string, ParamValue> values_;
  SourceLocation location_;
  ParamContext context_;
};

// Validates a map node against a schema. `extra_keys` are keys handled by the
// caller (for example a component's `type`) that are allowed but not returned.
Parameters validate_parameters(const ParamSchema& schema, const YNode& node, const ParamContext& ctx,
                               const std::vector<std::string>& extra_keys = {});

// Markdown table of a schema (used by `describe` and the scenario reference).
std::string schema_markdown(const ParamSchema& schema, const std::string& heading_prefix = "");
// Plain-text description for the terminal.
std::string schema_text(const ParamSchema& schema);

}  // namespace granflow
