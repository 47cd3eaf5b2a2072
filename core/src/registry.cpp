#include "granflow/registry.hpp"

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

void Registrar::add_info(ComponentInfo info) {
  info.plugin = plugin_;
  std::string name = info.name;
  registry_.add(std::move(info));
  added_.push_back(std::move(name));
}

}  // namespace granflow
