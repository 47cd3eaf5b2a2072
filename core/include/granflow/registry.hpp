// The registry of component types. Plugins add their components here from
// their entry function; the scenario builder creates instances by name.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "granflow/component.hpp"

namespace boost::dll {
class shared_library;
}

namespace granflow {

// The families a component may belong to; the builder enforces scene-level
// rules on some (exactly one integrator for a scene with particles).
inline const std::vector<std::string> kComponentFamilies{"integrator", "force", "contact",  "drag",  "boundary",
                                                         "insertion",  "gas",   "analysis", "output"};

using ComponentPtr = std::shared_ptr<Component>;

struct ComponentInfo {
  // Declared first so it is destroyed last: the factory and the schema's code
  // live in the plugin, which must stay loaded until they are gone.
  std::shared_ptr<boost::dll::shared_library> library;
  std::string name;
  std::string family;
  std::string doc;
  StageMask stages = 0;
  long long default_every = 1;  // the type's own rate; a scene's `every`/`interval` overrides it
  ParamSchema schema;
  std::function<Component*(const Parameters&, const BuildContext&)> create;
  std::string plugin;  // name of the plugin that registered it ("" for built-ins)
};

class Registry {
 public:
  // Throws PluginError when the name is taken.
  void add(ComponentInfo info);
  const ComponentInfo* find(const std::string& name) const;
  std::vector<std::string> names() const;
  std::vector<const ComponentInfo*> all() const;
  void remove_plugin(const std::string& plugin);

  // Builds an instance. The returned pointer keeps the plugin's library loaded
  // for as long as the instance lives (even after the registry is gone).
  ComponentPtr create(const std::string& name, const Parameters& params, const BuildContext& ctx) const;

 private:
  std::map<std::string, ComponentInfo> components_;
};

// Builds an instance of `info`; the returned pointer keeps the plugin's
// library loaded for as long as the instance lives.
ComponentPtr instantiate(const ComponentInfo& info, const Parameters& params, const BuildContext& ctx);

// Handed to a plugin's register function; tags everything with the plugin.
class Registrar {
 public:
  Registrar(Registry& registry, std::string plugin, std::shared_ptr<boost::dll::shared_library> lib)
      : registry_(registry), plugin_(std::move(plugin)), library_(std::move(lib)) {}

  // One registration line per component:
  //   r.add<Gravity>("gravity", "force", "Uniform gravity with per-species factors");
  // C must provide `static ParamSchema schema()`, `static StageMask stages()` and
  // a constructor C(const Parameters&, const BuildContext&); it may provide
  // `static long long default_every()`, its rate in particle steps (default 1).
  template <class C>
  void add(const std::string& name, const std::string& family, const std::string& doc) {
    ComponentInfo info;
    info.library = library_;
    info.name = name;
    info.family = family;
    info.doc = doc;
    info.stages = C::stages();
    if constexpr (requires { C::default_every(); }) info.default_every = C::default_every();
    info.schema = C::schema();
    info.create = [](const Parameters& p, const BuildContext& b) -> Component* { return new C(p, b); };
    add_info(std::move(info));
  }
  const std::vector<std::string>& added() const { return added_; }

 private:
  void add_info(ComponentInfo info);
  Registry& registry_;
  std::string plugin_;
  std::shared_ptr<boost::dll::shared_library> library_;
  std::vector<std::string> added_;
};

}  // namespace granflow
