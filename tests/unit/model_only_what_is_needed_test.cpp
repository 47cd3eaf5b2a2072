// A scene models only what it requires (issue 15 item 5): without a gas
// component no gas plugin is loaded, no grid is allocated and nothing is
// spent in the gas stage; a gas and a drag component set `enabled: false`
// cost nothing either (their plugins are loaded, to validate their blocks,
// and then left out of the schedule). The same scene with its gas on is the
// control: it has all three, so the test can fail.
#include <fstream>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kDry =
    "simulation: {time_step: 2.0833333333333333e-6 s, end_time: 0.0002 s}\n"
    "species: {glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  gravity: {type: gravity}\n"
    "  box: {type: box, hi: [2 mm, 0.65 mm, 4 mm]}\n"
    "  bed: {type: random_mixed, region_min: [0, 0, 0], region_max: [2 mm, 0.65 mm, 3 mm],\n"
    "        groups: [{species: glass, count: 100, radius: 55 um}]}\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9}\n"
    "  integrator: {type: velocity_verlet}\n";
const std::string kGas =
    "  gas: {type: compressible_gas, every: 12, lo: [0, 0, 0], hi: [2 mm, 0.65 mm, 4 mm], cells: [6, 1, 12]}\n"
    "  drag: {type: ergun_wen_yu}\n";

struct Seen {
  bool gas_plugin_loaded, gas_in_timing, grid, gas_forces;
};

Seen run(const std::string& yaml) {
  gftest::TempDir d;
  std::ofstream(d.path() / "s.yaml") << yaml;
  auto r = gftest::run_cli("run s.yaml --quiet --output o", d.path());
  EXPECT_EQ(r.status, 0) << r.err;
  std::ifstream f(d.path() / "o/scenario.resolved.yaml");
  std::string first, plugins;
  std::getline(f, first);
  std::getline(f, plugins);
  const std::string timing = gftest::read_file(d.path() / "o/timing.txt");
  auto b = gftest::build(yaml);
  b->sim->advance(24);
  return {plugins.find("compressible_gas") != std::string::npos,
          timing.find("gas_step") != std::string::npos || timing.find("gas coupling") != std::string::npos,
          b->sim->state().grid.has_value(), !b->sim->state().gas.force.empty()};
}

}  // namespace

TEST(ModelOnlyWhatIsNeeded, ASceneWithoutGasLoadsAllocatesAndSpendsNothingForIt) {
  const Seen with = run(kDry + kGas);
  EXPECT_TRUE(with.gas_plugin_loaded && with.gas_in_timing && with.grid && with.gas_forces);  // (the control)
  const Seen dry = run(kDry);
  EXPECT_FALSE(dry.gas_plugin_loaded);
  EXPECT_FALSE(dry.gas_in_timing);
  EXPECT_FALSE(dry.grid);
  EXPECT_FALSE(dry.gas_forces);
}

TEST(ModelOnlyWhatIsNeeded, DisabledComponentsCostNothing) {
  std::string off = kGas;
  off.replace(off.find("cells: [6, 1, 12]}"), 18, "cells: [6, 1, 12], enabled: false}");
  off.replace(off.find("ergun_wen_yu}"), 13, "ergun_wen_yu, enabled: false}");
  const Seen disabled = run(kDry + off);
  EXPECT_TRUE(disabled.gas_plugin_loaded);  // (loaded to validate the block)
  EXPECT_FALSE(disabled.gas_in_timing);
  EXPECT_FALSE(disabled.grid);
  EXPECT_FALSE(disabled.gas_forces);
}
