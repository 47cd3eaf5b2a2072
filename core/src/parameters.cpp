#include "granflow/parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow {

std::string type_name(ParamType t) {
  switch (t) {
    case ParamType::Number:
      return "number";
    case ParamType::Integer:
      return "integer";
    case ParamType::Bool:
      return "bool";
    case ParamType::String:
      return "string";
    case ParamType::Enum:
      return "enum";
    case ParamType::Vector3:
      return "3-vector";
    case ParamType::List:
      return "list";
    case ParamType::Block:
      return "block";
  }
  return "?";
}

// ---- declaration -----------------------------------------------------------

ParamSpec& ParamSpec::with_unit(std::string u) {
  unit = std::move(u);
  unit_si = parse_unit(unit);  // a bad declared unit is a programming error: throws
  return *this;
}
ParamSpec& ParamSpec::make_required() {
  required = true;
  has_default = false;
  return *this;
}
ParamSpec& ParamSpec::default_number(double v) {
  def_number = v;
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::default_integer(long long v) {
  def_integer = v;
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::default_bool(bool v) {
  def_bool = v;
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::default_string(std::string v) {
  def_string = std::move(v);
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::default_vec3(const Vec3& v) {
  def_vec3 = v;
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::default_numbers(std::vector<double> v) {
  def_numbers = std::move(v);
  has_default = true;
  return *this;
}
ParamSpec& ParamSpec::at_least(double v) {
  min = v;
  min_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::above(double v) {
  min = v;
  min_exclusive = true;
  return *this;
}
ParamSpec& ParamSpec::at_most(double v) {
  max = v;
  max_exclusive = false;
  return *this;
}
ParamSpec& ParamSpec::below(double v) {
  max = v;
  max_exclusive = true;
  return *this;
}
ParamSpec& ParamSpec::items(std::size_t lo, std::size_t hi) {
  min_items = lo;
  max_items = hi;
  return *this;
}
ParamSpec& ParamSpec::describe(std::string d) {
  doc = std::move(d);
  return *this;
}

static std::string fmt(double v) { return number_text(v); }

std::string ParamSpec::range_text() const {
  std::string r;
  if (min && max) {
    r = std::string(min_exclusive ? "(" : "[") + fmt(*min) + ", " + fmt(*max) + (max_exclusive ? ")" : "]");
  } else if (min) {
    r = std::string(min_exclusive ? "> " : ">= ") + fmt(*min);
  } else if (max) {
    r = std::string(max_exclusive ? "< " : "<= ") + fmt(*max);
  }
  if (min_items) {
    std::string n = (max_items && *max_items != static_cast<std::size_t>(-1))
                        ? (*min_items == *max_items ? std::to_string(*min_items)
                                                    : std::to_string(*min_items) + "-" + std::to_string(*max_items))
                        : "at least " + std::to_string(*min_items);
    r += std::string(r.empty() ? "" : ", ") + n + " items";
  }
  return r;
}

std::string ParamSpec::default_text() const {
  if (required) return "required";
  if (!has_default) return "none";
  const std::string u = unit.empty() ? "" : " " + unit;
  const double f = unit_si.factor;
  switch (type) {
    case ParamType::Number:
      return fmt(def_number / f) + u;
    case ParamType::Integer:
      return std::to_string(def_integer);
    case ParamType::Bool:
      return def_bool ? "true" : "false";
    case ParamType::String:
    case ParamType::Enum:
      return def_string.empty() ? "\"\"" : def_string;
    case ParamType::Vector3:
      return "[" + fmt(def_vec3.x() / f) + ", " + fmt(def_vec3.y() / f) + ", " + fmt(def_vec3.z() / f) + "]" + u;
    case ParamType::List: {
      std::string s = "[";
      for (std::size_t i = 0; i < def_numbers.size(); ++i) s += (i ? ", " : "") + fmt(def_numbers[i] / f);
      return s + "]" + u;
    }
    case ParamType::Block:
      return "(block)";
  }
  return "";
}

std::string ParamSpec::type_text() const {
  std::string u = unit.empty() ? "" : " [" + unit + "]";
  switch (type) {
    case ParamType::Enum:
      return "enum {" + join(choices, ", ") + "}";
    case ParamType::List:
      return "list of " + (element == ParamType::Block ? std::string("blocks") : type_name(element)) + u;
    case ParamType::Number:
    case ParamType::Vector3:
      return type_name(type) + u;
    default:
      return type_name(type);
  }
}

ParamSpec& ParamSchema::add(std::string name, ParamType t) {
  for (const auto& s : specs_)
    if (s.name == name) throw std::logic_error("parameter '" + name + "' declared twice");
  ParamSpec s;
  s.name = std::move(name);
  s.type = t;
  specs_.push_back(std::move(s));
  return specs_.back();
}
ParamSpec& ParamSchema::number(std::string name, std::string unit) {
  return add(std::move(name), ParamType::Number).with_unit(std::move(unit));
}
ParamSpec& ParamSchema::integer(std::string name) { return add(std::move(name), ParamType::Integer); }
ParamSpec& ParamSchema::boolean(std::string name) { return add(std::move(name), ParamType::Bool); }
ParamSpec& ParamSchema::string(std::string name) { return add(std::move(name), ParamType::String); }
ParamSpec& ParamSchema::enumeration(std::string name, std::vector<std::string> choices) {
  auto& s = add(std::move(name), ParamType::Enum);
  s.choices = std::move(choices);
  return s;
}
ParamSpec& ParamSchema::vector3(std::string name, std::string unit) {
  return add(std::move(name), ParamType::Vector3).with_unit(std::move(unit));
}
ParamSpec& ParamSchema::list(std::string name, ParamType element, std::string unit) {
  if (element == ParamType::Block || element == ParamType::List || element == ParamType::Vector3 ||
      element == ParamType::Enum || element == ParamType::Bool)
    throw std::logic_error("list '" + name + "': use list_of_blocks for structured items");
  auto& s = add(std::move(name), ParamType::List).with_unit(std::move(unit));
  s.element = element;
  return s;
}
ParamSpec& ParamSchema::block(std::string name, ParamSchema schema) {
  auto& s = add(std::move(name), ParamType::Block);
  s.block = std::make_shared<const ParamSchema>(std::move(schema));
  return s;
}
ParamSpec& ParamSchema::list_of_blocks(std::string name, ParamSchema schema) {
  auto& s = add(std::move(name), ParamType::List);
  s.element = ParamType::Block;
  s.block = std::make_shared<const ParamSchema>(std::move(schema));
  return s;
}
const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}
ParamSchema ParamSchema::optional_subset(const std::vector<std::string>& names, std::string doc) const {
  ParamSchema out(std::move(doc));
  for (const auto& name : names) {
    const ParamSpec* spec = find(name);
    if (!spec || out.find(name))
      throw std::logic_error("optional_subset: '" + name + "' is " + (spec ? "listed twice" : "not declared"));
    ParamSpec copy = *spec;
    copy.required = false;
    copy.has_default = false;
    out.specs_.push_back(std::move(copy));
  }
  return out;
}

std::vector<std::string> ParamSchema::names() const {
  std::vector<std::string> n;
  for (const auto& s : specs_) n.push_back(s.name);
  return n;
}

// ---- access ----------------------------------------------------------------

const ParamValue& Parameters::get(const std::string& name, ParamType t) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter '" + name + "' is not declared by " + context_.what);
  if (it->second.type != t)
    throw std::logic_error("parameter '" + name + "' of " + context_.what + " is a " + type_name(it->second.type) +
                           ", read as " + type_name(t));
  if (!it->second.present)
    throw std::logic_error("parameter '" + name + "' of " + context_.what +
                           " has no value and no default; check has() first");
  return it->second;
}
double Parameters::number(const std::string& n) const { return get(n, ParamType::Number).number; }
long long Parameters::integer(const std::string& n) const { return get(n, ParamType::Integer).integer; }
bool Parameters::flag(const std::string& n) const { return get(n, ParamType::Bool).boolean; }
const std::string& Parameters::string(const std::string& n) const {
  auto it = values_.find(n);
  if (it != values_.end() && it->second.type == ParamType::Enum) return get(n, ParamType::Enum).text;
  return get(n, ParamType::String).text;
}
const Vec3& Parameters::vec3(const std::string& n) const { return get(n, ParamType::Vector3).vec3; }
const std::vector<double>& Parameters::numbers(const std::string& n) const { return get(n, ParamType::List).numbers; }
const std::vector<long long>& Parameters::integers(const std::string& n) const {
  return get(n, ParamType::List).integers;
}
const std::vector<std::string>& Parameters::strings(const std::string& n) const {
  return get(n, ParamType::List).strings;
}
const Parameters& Parameters::block(const std::string& n) const { return get(n, ParamType::Block).blocks.front(); }
const std::vector<Parameters>& Parameters::blocks(const std::string& n) const { return get(n, ParamType::List).blocks; }
bool Parameters::has(const std::string& n) const {
  auto it = values_.find(n);
  if (it == values_.end()) throw std::logic_error("parameter '" + n + "' is not declared by " + context_.what);
  return it->second.present;
}
bool Parameters::given(const std::string& n) const {
  auto it = values_.find(n);
  if (it == values_.end()) throw std::logic_error("parameter '" + n + "' is not declared by " + context_.what);
  return it->second.from_scenario;
}
SourceLocation Parameters::location(const std::string& n) const {
  auto it = values_.find(n);
  return (it != values_.end() && it->second.location.known()) ? it->second.location : location_;
}
InputError Parameters::error(const std::string& name, const std::string& message) const {
  return InputError(location(name), "parameter '" + name + "' of " + context_.what + ": " + message, context_.component,
                    name);
}

// ---- validation ------------------------------------------------------------

namespace {

struct Validator {
  const ParamContext& ctx;

  [[noreturn]] void fail(const SourceLocation& where, const ParamSpec& s, const std::string& msg) const {
    throw InputError(where, "parameter '" + s.name + "' of " + ctx.what + ": " + msg, ctx.component, s.name);
  }

  double number(const YNode& n, const ParamSpec& s) const {
    if (!n.is_scalar())
      fail(n.location, s,
           "expected a number" + std::string(s.unit.empty() ? "" : " in " + s.unit) + ", got " + n.kind_name());
    Quantity q;
    try {
      q = parse_quantity(n.scalar);
    } catch (const std::invalid_argument& e) {
      fail(n.location, s, e.what());
    }
    if (!q.unit_text.empty() && q.unit.dim != s.unit_si.dim) {
      fail(n.location, s,
           "'" + n.scalar + "' has dimension [" + q.unit.dim.str() + "] but the parameter is in " +
               (s.unit.empty() ? std::string("no unit (dimensionless)") : s.unit) + " [" + s.unit_si.dim.str() + "]");
    }
    double v = q.unit_text.empty() ? q.value : q.si();  // a plain number is SI
    check_range(n.location, s, v, n.scalar);
    return v;
  }

  void check_range(const SourceLocation& where, const ParamSpec& s, double v, const std::string& text) const {
    bool lo_bad = s.min && (s.min_exclusive ? !(v > *s.min) : !(v >= *s.min));
    bool hi_bad = s.max && (s.max_exclusive ? !(v < *s.max) : !(v <= *s.max));
    if (lo_bad || hi_bad) {
      std::string si = s.unit.empty() ? "" : " (SI)";
      fail(where, s, "value " + text + " is out of range; allowed: " + s.range_text() + si);
    }
  }

  long long integer(const YNode& n, const ParamSpec& s) const {
    double v;
    if (!n.is_scalar() || !parse_number(n.scalar, v) || v != std::floor(v) || std::fabs(v) > 9.0e15)
      fail(n.location, s, "expected an integer, got " + (n.is_scalar() ? "'" + n.scalar + "'" : n.kind_name()));
    check_range(n.location, s, v, n.scalar);
    return static_cast<long long>(v);
  }

  ParamValue convert(const YNode& n, const ParamSpec& s) const {
    ParamValue v;
    v.type = s.type;
    v.present = true;
    v.from_scenario = true;
    v.location = n.location;
    switch (s.type) {
      case ParamType::Number:
        v.number = number(n, s);
        break;
      case ParamType::Integer:
        v.integer = integer(n, s);
        break;
      case ParamType::Bool:
        if (n.is_scalar() && (n.scalar == "true" || n.scalar == "True" || n.scalar == "TRUE"))
          v.boolean = true;
        else if (n.is_scalar() && (n.scalar == "false" || n.scalar == "False" || n.scalar == "FALSE"))
          v.boolean = false;
        else
          fail(n.location, s, "expected true or false, got " + (n.is_scalar() ? "'" + n.scalar + "'" : n.kind_name()));
        break;
      case ParamType::String:
        if (!n.is_scalar()) fail(n.location, s, "expected a string, got " + n.kind_name());
        v.text = n.scalar;
        break;
      case ParamType::Enum: {
        if (!n.is_scalar()) fail(n.location, s, "expected one of {" + join(s.choices) + "}, got " + n.kind_name());
        bool ok = false;
        for (const auto& c : s.choices) ok = ok || c == n.scalar;
        if (!ok) {
          std::string hint = did_you_mean(n.scalar, s.choices);
          fail(n.location, s,
               "'" + n.scalar + "' is not one of {" + join(s.choices) + "}" + (hint.empty() ? "" : "; " + hint));
        }
        v.text = n.scalar;
        break;
      }
      case ParamType::Vector3: {
        if (!n.is_sequence() || n.items.size() != 3)
          fail(n.location, s,
               "expected a list of 3 numbers like [0, 0, -9.81]" +
                   std::string(s.unit.empty() ? "" : " (each may carry a unit: [0, 0, -9.81 m/s^2])") + ", got " +
                   (n.is_sequence() ? "a list of " + std::to_string(n.items.size()) : n.kind_name()));
        ParamSpec each = s;
        each.min.reset();
        each.max.reset();
        for (int i = 0; i < 3; ++i) v.vec3[i] = number(n.items[static_cast<std::size_t>(i)], each);
        break;
      }
      case ParamType::List: {
        if (!n.is_sequence()) fail(n.location, s, "expected a list, got " + n.kind_name());
        std::size_t count = n.items.size();
        if ((s.min_items && count < *s.min_items) || (s.max_items && count > *s.max_items))
          fail(n.location, s, "has " + std::to_string(count) + " items; allowed: " + s.range_text());
        for (std::size_t i = 0; i < count; ++i) {
          const YNode& item = n.items[i];
          switch (s.element) {
            case ParamType::Number:
              v.numbers.push_back(number(item, s));
              break;
            case ParamType::Integer:
              v.integers.push_back(integer(item, s));
              break;
            case ParamType::String:
              if (!item.is_scalar())
                fail(item.location, s,
                     "item " + std::to_string(i + 1) + ": expected a string, got " + item.kind_name());
              v.strings.push_back(item.scalar);
              break;
            case ParamType::Block: {
              ParamContext sub{ctx.what + ", " + s.name + " item " + std::to_string(i + 1), ctx.component};
              v.blocks.push_back(validate_parameters(*s.block, item, sub));
              break;
            }
            default:
              throw std::logic_error("unsupported list element");
          }
        }
        break;
      }
      case ParamType::Block: {
        ParamContext sub{ctx.what + ", block '" + s.name + "'", ctx.component};
        v.blocks.push_back(validate_parameters(*s.block, n, sub));
        break;
      }
    }
    return v;
  }

  ParamValue fill_default(const ParamSpec& s) const {
    ParamValue v;
    v.type = s.type;
    v.present = s.has_default;
    v.number = s.def_number;
    v.integer = s.def_integer;
    v.boolean = s.def_bool;
    v.text = s.def_string;
    v.vec3 = s.def_vec3;
    v.numbers = s.def_numbers;
    if (s.type == ParamType::Block) {
      // An absent block is validated as an empty one: its own defaults apply
      // and its own required entries are reported.
      v.present = true;
      v.blocks.push_back(
          validate_parameters(*s.block, YNode{}, ParamContext{ctx.what + ", block '" + s.name + "'", ctx.component}));
    }
    return v;
  }
};

}  // namespace

Parameters validate_parameters(const ParamSchema& schema, const YNode& node, const ParamContext& ctx,
                               const std::vector<std::string>& extra_keys) {
  Parameters p;
  p.context_ = ctx;
  p.location_ = node.location;
  if (!node.is_map() && !node.is_null())
    throw InputError(node.location, ctx.what + ": expected a map of parameters, got " + node.kind_name(),
                     ctx.component);
  Validator val{ctx};
  for (const auto& e : node.entries) {
    if (schema.find(e.key)) continue;
    bool extra = false;
    for (const auto& k : extra_keys) extra = extra || k == e.key;
    if (extra) continue;
    std::vector<std::string> known = schema.names();
    known.insert(known.end(), extra_keys.begin(), extra_keys.end());
    std::string hint = did_you_mean(e.key, known);
    throw InputError(
        e.key_location,
        "unknown key '" + e.key + "' in " + ctx.what + ": " +
            (hint.empty() ? "valid keys are: " + (known.empty() ? std::string("(none)") : join(known)) : hint),
        ctx.component, e.key);
  }
  for (const auto& s : schema.specs()) {
    const YNode::Entry* e = node.find_entry(s.name);
    if (e && !e->node.is_null()) {
      p.values_[s.name] = val.convert(e->node, s);
    } else if (s.required) {
      SourceLocation where = e ? e->key_location : node.location;
      throw InputError(where,
                       "missing required parameter '" + s.name + "' (" + s.type_text() +
                           (s.doc.empty() ? "" : ": " + s.doc) + ") in " + ctx.what,
                       ctx.component, s.name);
    } else {
      p.values_[s.name] = val.fill_default(s);
      if (e) p.values_[s.name].location = e->key_location;
    }
  }
  return p;
}

// ---- documentation ---------------------------------------------------------

static std::string md_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|')
      o += "\\|";
    else
      o += c;
  }
  return o;
}

std::string schema_markdown(const ParamSchema& schema, const std::string& prefix) {
  std::ostringstream out;
  if (schema.specs().empty()) {
    out << "No parameters.\n";
    return out.str();
  }
  out << "| parameter | type | default | allowed | description |\n|---|---|---|---|---|\n";
  for (const auto& s : schema.specs()) {
    out << "| `" << prefix << s.name << "` | " << md_escape(s.type_text()) << " | " << md_escape(s.default_text())
        << " | " << md_escape(s.range_text()) << " | " << md_escape(s.doc) << " |\n";
  }
  for (const auto& s : schema.specs()) {
    if (s.block) {
      out << "\n`" << prefix << s.name << "`" << (s.type == ParamType::List ? " items" : "") << ":\n\n";
      out << schema_markdown(*s.block, prefix + s.name + (s.type == ParamType::List ? "[]." : "."));
    }
  }
  return out.str();
}

std::string schema_text(const ParamSchema& schema) {
  std::ostringstream out;
  for (const auto& s : schema.specs()) {
    out << "  " << s.name << " : " << s.type_text() << "\n";
    out << "      " << s.doc << "\n";
    out << "      default: " << s.default_text();
    std::string r = s.range_text();
    if (!r.empty()) out << "   allowed: " << r;
    out << "\n";
    if (s.block) {
      std::string sub = schema_text(*s.block);
      std::istringstream lines(sub);
      for (std::string l; std::getline(lines, l);) out << "    " << l << "\n";
    }
  }
  return out.str();
}

}  // namespace granflow
