#include <dlfcn.h>

#include <gtest/gtest.h>

#include "granflow/plugin_layout.hpp"
#include "granflow/version.hpp"
#include "test_support.hpp"

using namespace granflow;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {
std::string load_error(PluginLoader& l, const std::string& what) {
  try {
    l.load(what);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}
bool is_loaded(const fs::path& so) {
  void* h = dlopen(so.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (h) dlclose(h);
  return h != nullptr;
}
}  // namespace

TEST(Plugins, BuiltInPluginsLoadByNameAndRegisterTheirComponents) {
  Registry reg;
  PluginLoader l(reg);
  const PluginRecord& r = l.load("gravity");
  EXPECT_EQ(r.name, "gravity");
  EXPECT_EQ(r.api_version, kPluginApiVersion);
  ASSERT_EQ(r.components.size(), 1u);
  const ComponentInfo* g = reg.find("gravity");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->family, Family::force);
  EXPECT_EQ(g->plugin, "gravity");
  EXPECT_EQ(g->stages, bit(Stage::setup) | bit(Stage::pre_force));  // (setup: it records g for the gas)
  EXPECT_EQ(&l.load("gravity"), &r);                                // loading twice is a no-op
  auto avail = l.available();
  for (const char* n : {"gravity", "symplectic_euler", "velocity_verlet", "particle_list", "lattice", "scalar_series"})
    EXPECT_NE(std::find(avail.begin(), avail.end(), n), avail.end()) << n;
}

TEST(Plugins, MissingPluginSaysWhereItLooked) {
  Registry reg;
  PluginLoader l(reg);
  l.add_search_dir("/nonexistent/plugins");
  std::string e = load_error(l, "gravty");
  EXPECT_NE(e.find("plugin 'gravty' not found: no file granflow_gravty.so in /nonexistent/plugins, "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("did you mean 'gravity'?"), std::string::npos) << e;
}

TEST(Plugins, FilesThatAreNotPluginsAreRefusedSpecifically) {
  Registry reg;
  PluginLoader l(reg);
  TempDir d;
  fs::path junk = d.write("granflow_junk.so", "this is not an ELF file\n");
  std::string e1 = load_error(l, junk.string());
  EXPECT_NE(e1.find("is not a loadable shared library"), std::string::npos) << e1;
  std::string e2 = load_error(l, (gftest::test_plugin_dir() / "granflow_not_a_plugin.so").string());
  EXPECT_NE(e2.find("is a shared library but not a granflow plugin: it exports no 'granflow_plugin_entry'"),
            std::string::npos)
      << e2;
  EXPECT_NE(load_error(l, (d.path() / "granflow_none.so").string()).find("does not exist"), std::string::npos);
  EXPECT_TRUE(reg.names().empty());
}

TEST(Plugins, ApiVersionMismatchIsRefusedBeforeRegistration) {
  Registry reg;
  PluginLoader l(reg);
  l.add_search_dir(gftest::test_plugin_dir());
  std::string e = load_error(l, "api_mismatch");  // its register function would abort()
  EXPECT_NE(e.find("was built against plugin API version 999, but this granflow"), std::string::npos) << e;
  EXPECT_NE(e.find("provides API version " + std::to_string(kPluginApiVersion) + "; rebuild the plugin"),
            std::string::npos)
      << e;
  EXPECT_TRUE(l.loaded().empty());
}

TEST(Plugins, LayoutMismatchIsRefusedBeforeRegistrationNamingTheType) {
  Registry reg;
  PluginLoader l(reg);
  l.add_search_dir(gftest::test_plugin_dir());
  std::string e = load_error(l, "layout_mismatch");  // its register function would abort()
  const auto& state = plugin_layout::kTable[0];
  const std::string ours = std::to_string(state.size) + " bytes (alignment " + std::to_string(state.align) + ")";
  const std::string theirs = std::to_string(state.size + 8) + " bytes (alignment " + std::to_string(state.align) + ")";
  EXPECT_NE(e.find("was compiled against another layout of granflow's shared types (State: " + theirs +
                   " in the plugin, " + ours + " in this granflow"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("rebuild the plugin against this granflow's headers"), std::string::npos) << e;
  EXPECT_TRUE(l.loaded().empty());
  EXPECT_TRUE(reg.names().empty());
}

TEST(Plugins, EveryBuiltPluginCarriesThisCoresLayout) {
  // The table's first entry must be State (the mismatch plugin relies on it),
  // and every shipped plugin, compiled with the project's flags, must load.
  EXPECT_STREQ(plugin_layout::kTable[0].type, "State");
  EXPECT_EQ(plugin_layout::kTable[0].size, sizeof(State));
  Registry reg;
  PluginLoader l(reg);
  for (const auto& name : l.available()) EXPECT_NO_THROW(l.load(name)) << name;
  EXPECT_FALSE(l.loaded().empty());
}

TEST(Plugins, DuplicateComponentNameNamesBothPluginsAndRollsBack) {
  Registry reg;
  PluginLoader l(reg);
  l.add_search_dir(gftest::test_plugin_dir());
  l.load("gravity");
  std::string e = load_error(l, "duplicate_gravity");
  EXPECT_EQ(e,
            "component name 'gravity' is registered twice: by plugin 'gravity' and by plugin 'duplicate_gravity'; "
            "component names must be unique across all loaded plugins");
  EXPECT_EQ(reg.find("harmless_before_duplicate"), nullptr);  // all or nothing
  EXPECT_EQ(reg.find("gravity")->plugin, "gravity");
  EXPECT_FALSE(is_loaded(gftest::test_plugin_dir() / "granflow_duplicate_gravity.so"));
}

TEST(Plugins, LibraryStaysLoadedWhileAComponentFromItLives) {
  const fs::path so = gftest::test_plugin_dir() / "granflow_harmonic_spring.so";
  ASSERT_FALSE(is_loaded(so));
  ComponentPtr spring;
  SpeciesTable species;
  RunSettings settings;
  {
    Registry reg;
    PluginLoader l(reg);
    l.load(so.string());
    EXPECT_TRUE(is_loaded(so));
    Parameters p = validate_parameters(reg.find("harmonic_spring")->schema, parse_yaml_text("stiffness: 2", "t"),
                                       {"component 's' (harmonic_spring)", "s"});
    spring = reg.create("harmonic_spring", p, BuildContext{"s", "harmonic_spring", species, settings});
  }  // registry and loader gone
  EXPECT_TRUE(is_loaded(so));
  State st;
  st.species.add({"a", 1000, 1000, 1000, 1000});
  st.species_acceleration.assign(1, Vec3::Zero());
  st.add_particle(0, 1e-3, Vec3(0.5, 0, 0));
  std::mt19937_64 rng(1);
  RunContext ctx{st, settings, 0, 0, 1e-3, 0, rng};
  spring->run(Stage::force, ctx);  // its code is still mapped
  EXPECT_DOUBLE_EQ(st.particles.force()[0].x(), -1.0);
  spring.reset();
  EXPECT_FALSE(is_loaded(so));  // unloaded with the last component
}

namespace {
// A component whose schema is as `Schema` makes it (for the registrar's checks).
template <ParamSchema (*Schema)()>
struct Declared final : Component {
  static ParamSchema schema() { return Schema(); }
  static StageMask stages() { return bit(Stage::pre_force); }
  Declared(const Parameters&, const BuildContext&) {}
  void run(Stage, RunContext&) override {}
};
ParamSchema without_description() {
  ParamSchema s;
  s.number("k").describe("a constant");
  return s;
}
ParamSchema undescribed_parameters() {
  ParamSchema s("A component with parameters nobody explained.");
  s.number("k", "N/m").default_number(1);
  ParamSchema item("One item.");
  item.string("name").describe("its name");
  item.number("weight");
  s.list_of_blocks("items", item).describe("the items");
  return s;
}
ParamSchema described() {
  ParamSchema s("Described. Every parameter too.");
  s.number("k").describe("a constant");
  return s;
}
std::string registration_error(void (*add)(Registrar&)) {
  Registry reg;
  Registrar r(reg, "example", nullptr);
  try {
    add(r);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Every component and every parameter a scene can set has a description, or
// the plugin does not load (issue 13: `granflow describe` and the reference
// are written from them).
TEST(Plugins, AComponentOrParameterWithoutADescriptionIsRefused) {
  EXPECT_EQ(registration_error([](Registrar& r) { r.add<Declared<without_description>>(Family::force); }),
            "component 'example' of plugin 'example' has no description: give its schema one, "
            "ParamSchema s(\"What it models ...\")");
  EXPECT_EQ(registration_error([](Registrar& r) { r.add<Declared<undescribed_parameters>>("other", Family::force); }),
            "component 'other' of plugin 'example' declares parameters without a description (k, items[].weight); "
            "describe each with .describe(\"...\")");
  Registry reg;
  Registrar r(reg, "example", nullptr);
  r.add<Declared<described>>(Family::analysis);  // named as its plugin
  const ComponentInfo* c = reg.find("example");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->family, Family::analysis);
  EXPECT_EQ(c->doc, "Described.");  // (listings show the first sentence)
  EXPECT_STREQ(family_name(Family::boundary), "boundary");
}
