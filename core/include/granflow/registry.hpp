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

// The families a component belongs to; the builder enforces scene-level
// rules on some (exactly one integrator for a scene with particles, one gas
// solver and one drag closure at most).
enum class Family { integrator, force, contact, drag, boundary, insertion, gas, analysis, output };
// "integrator", "force", ... (as `granflow plugins` and the reference print them).
const char* family_name(Family f);

using ComponentPtr = std::shared_ptr<Component>;

struct ComponentInfo {
  // Declared first so it is destroyed last: the factory and the schema's code
  // live in the plugin, which must stay loaded until they are gone.
  std::shared_ptr<boost::dll::shared_library> library;
  std::string name;
  Family family = Family::force;
  std::string doc;  // the first sentence of the schema's description (for listings)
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

  // One registration line per component, in GRANFLOW_PLUGIN (plugin.hpp):
  //   r.add<Gravity>(Family::force)                  the plugin's own component, named as the plugin
  //   r.add<Other>("other_name", Family::analysis)   any further one
  // C must provide `static ParamSchema schema()` (its description is the
  // component's, and every parameter in it must have one), `static StageMask
  // stages()` and a constructor C(const Parameters&, const BuildContext&); it
  // may provide `static long long default_every()`, its rate in particle
  // steps (default 1). A schema without descriptions is refused (PluginError).
  template <class C>
  void add(Family family) {
    add<C>(plugin_, family);
  }
  template <class C>
  void add(const std::string& name, Family family) {
    ComponentInfo info;
    info.library = library_;
    info.name = name;
    info.family = family;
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
