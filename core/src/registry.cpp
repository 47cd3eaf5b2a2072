#include "granflow/registry.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>

#include <boost/dll/shared_library.hpp>

namespace granflow {

void Registry::add(ComponentInfo info) {
  if (auto it = components_.find(info.name); it != components_.end()) {
    const std::string a = it->second.plugin.empty() ? "the core" : "plugin '" + it->second.plugin + "'";
    const std::string b = info.plugin.empty() ? "the core" : "plugin '" + info.plugin + "'";
    throw PluginError("component name '" + info.name + "' is registered twice: by " + a + " and by " + b +
                      "; component names must be unique across all loaded plugins");
  }
  std::string name = info.name;
  components_.emplace(std::move(name), std::move(info));
}

const ComponentInfo* Registry::find(const std::string& name) const {
  auto it = components_.find(name);
  return it == components_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : components_) n.push_back(k);
  return n;
}

std::vector<const ComponentInfo*> Registry::all() const {
  std::vector<const ComponentInfo*> v;
  for (const auto& [k, info] : components_) v.push_back(&info);
  return v;
}

void Registry::remove_plugin(const std::string& plugin) {
  for (auto it = components_.begin(); it != components_.end();) {
    if (it->second.plugin == plugin)
      it = components_.erase(it);
    else
      ++it;
  }
}

ComponentPtr Registry::create(const std::string& name, const Parameters& params, const BuildContext& ctx) const {
  const ComponentInfo* info = find(name);
  if (!info) throw std::logic_error("create: unknown component '" + name + "'");
  return instantiate(*info, params, ctx);
}

ComponentPtr instantiate(const ComponentInfo& info, const Parameters& params, const BuildContext& ctx) {
  Component* raw = info.create(params, ctx);
  // The deleter holds the library: the component's code (its destructor
  // included) stays mapped until the last reference to it is gone.
  std::shared_ptr<boost::dll::shared_library> lib = info.library;
  return ComponentPtr(raw, [lib](Component* c) { delete c; });
}

const char* family_name(Family f) {
  switch (f) {
    case Family::integrator:
      return "integrator";
    case Family::force:
      return "force";
    case Family::contact:
      return "contact";
    case Family::drag:
      return "drag";
    case Family::boundary:
      return "boundary";
    case Family::insertion:
      return "insertion";
    case Family::gas:
      return "gas";
    case Family::analysis:
      return "analysis";
    case Family::output:
      return "output";
  }
  return "unknown";
}

namespace {

// The parameters (blocks' included, as "pairs[].species") without a description.
void undescribed(const ParamSchema& schema, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& spec : schema.specs()) {
    if (spec.doc.empty()) out.push_back(prefix + spec.name);
    if (spec.block) undescribed(*spec.block, prefix + spec.name + (spec.type == ParamType::List ? "[]." : "."), out);
  }
}

// "Uniform gravity. Its factors ..." -> "Uniform gravity." (not cut at
// "et al. (2008)" or "Phys. Rev. E": a sentence ends before a capital that
// follows no abbreviation).
std::string first_sentence(const std::string& text) {
  static const char* const kAbbreviations[] = {"al", "e.g", "i.e", "Eq", "Fig", "Phys", "Rev", "Chem", "Eng", "vs"};
  for (auto end = text.find(". "); end != std::string::npos; end = text.find(". ", end + 1)) {
    if (end + 2 >= text.size() || !std::isupper(static_cast<unsigned char>(text[end + 2]))) continue;
    const auto space = text.find_last_of(" (", end);
    const std::size_t word = space == std::string::npos ? 0 : space + 1;
    const std::string before = text.substr(word, end - word);
    if (std::find(std::begin(kAbbreviations), std::end(kAbbreviations), before) == std::end(kAbbreviations))
      return text.substr(0, end + 1);
  }
  return text;
}

}  // namespace

void Registrar::add_info(ComponentInfo info) {
  info.plugin = plugin_;
  const std::string who = "component '" + info.name + "' of plugin '" + plugin_ + "'";
  if (info.name.empty()) throw PluginError(who + " has an empty name");
  if (info.schema.doc().empty())
    throw PluginError(who + " has no description: give its schema one, ParamSchema s(\"What it models ...\")");
  std::vector<std::string> missing;
  undescribed(info.schema, "", missing);
  if (!missing.empty())
    throw PluginError(who + " declares parameters without a description (" + join(missing) +
                      "); describe each with .describe(\"...\")");
  info.doc = first_sentence(info.schema.doc());
  std::string name = info.name;
  registry_.add(std::move(info));
  added_.push_back(std::move(name));
}

}  // namespace granflow
