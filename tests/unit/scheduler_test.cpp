#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

// A component that records every call, registered in-process (no plugin).
std::vector<std::string>* g_log = nullptr;

class Recorder final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  static StageMask stages() {
    StageMask m = 0;
    for (Stage s : kAllStages) m |= bit(s);
    return m;
  }
  Recorder(const Parameters&, const BuildContext& b) : name_(b.instance) {}
  void run(Stage s, RunContext& ctx) override {
    g_log->push_back(name_ + ":" + stage_name(s) + "@" + std::to_string(ctx.step));
  }

 private:
  std::string name_;
};

}  // namespace

namespace {
std::unique_ptr<Simulation> recorder_sim(const std::string& components, Registry& reg, long long default_every = 1) {
  ComponentInfo info;
  info.default_every = default_every;
  info.name = "recorder";
  info.family = Family::analysis;
  info.stages = Recorder::stages();
  info.create = [](const Parameters& p, const BuildContext& b) -> Component* { return new Recorder(p, b); };
  reg.add(info);
  PluginLoader loader(reg);
  Scenario sc =
      load_scenario_text("simulation: {time_step: 1, end_time: 4}\ncomponents:\n" + components, "t.yaml", ".");
  return std::make_unique<Simulation>(sc, resolve_scenario(sc, reg, loader));
}
}  // namespace

TEST(Scheduler, StagesRunInTheDocumentedOrderAtTheirRates) {
  std::vector<std::string> log;
  g_log = &log;
  Registry reg;
  auto sim = recorder_sim("  a: {type: recorder}\n  b: {type: recorder, every: 2}\n", reg);
  sim->advance(2);
  std::vector<std::string> want{
      "a:setup@0", "b:setup@0",
      // initial forces at t0
      "a:pre_force@0", "b:pre_force@0", "a:force@0", "b:force@0", "a:post_force@0", "b:post_force@0",
      // step 0 (b runs at index 0 before the clock, and not after: 1 completed step)
      "a:initial_integrate@0", "b:initial_integrate@0", "a:pre_force@0", "b:pre_force@0", "a:force@0", "b:force@0",
      "a:post_force@0", "b:post_force@0", "a:integrate@0", "b:integrate@0", "a:gas_step@1", "a:post_step@1",
      "a:output@1",
      // step 1 (b skips index 1, runs after the clock: 2 completed steps)
      "a:initial_integrate@1", "a:pre_force@1", "a:force@1", "a:post_force@1", "a:integrate@1", "a:gas_step@2",
      "b:gas_step@2", "a:post_step@2", "b:post_step@2", "a:output@2", "b:output@2"};
  EXPECT_EQ(log, want);
  EXPECT_DOUBLE_EQ(sim->time(), 2.0);
  g_log = nullptr;
}

TEST(Scheduler, IntervalMustBeAWholeNumberOfSteps) {
  std::vector<std::string> log;
  g_log = &log;
  Registry reg;
  try {
    recorder_sim("  gas: {type: recorder, interval: 2.5}\n", reg);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "interval 2.5 s is not a whole number of time steps (1 s): the ratio is 2.5; use `every: 3`"),
              std::string::npos)
        << e.what();
  }
  Registry reg2;
  auto sim = recorder_sim("  gas: {type: recorder, interval: 3}\n", reg2);
  EXPECT_EQ(sim->scheduler().entries()[0].every, 3);
  g_log = nullptr;
}

TEST(Scheduler, TimingTableHasARowPerComponentAndStage) {
  std::vector<std::string> log;
  g_log = &log;
  Registry reg;
  auto sim = recorder_sim("  a: {type: recorder}\n", reg);
  sim->advance(3);
  std::ostringstream out;
  sim->scheduler().write_timing_table(out, 1.0);
  const std::string t = out.str();
  EXPECT_NE(t.find("a                      recorder             integrate                   3"), std::string::npos)
      << t;
  EXPECT_NE(t.find("clear forces           (core)               pre_force                   4"), std::string::npos)
      << t;
  EXPECT_NE(t.find("per stage (the run):"), std::string::npos);
  g_log = nullptr;
}

TEST(Scheduler, AComponentTypeDeclaresItsOwnRateAndASceneMayOverrideIt) {
  std::vector<std::string> log;
  g_log = &log;
  Registry reg;
  auto sim = recorder_sim("  gas: {type: recorder}\n  fast: {type: recorder, every: 1}\n", reg, 12);
  EXPECT_EQ(sim->scheduler().entries()[0].every, 12);
  EXPECT_EQ(sim->scheduler().entries()[1].every, 1);
  g_log = nullptr;
}

TEST(Scheduler, TimeSpentSettlingIsKeptApartFromTheRunsRows) {
  // A particle resting on the floor: the first speed check, after 100 steps,
  // finds it at rest; then 30 steps of the run.
  const double r = 55e-6, m = 2525 * 4.0 / 3.0 * M_PI * r * r * r, k = 20;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: 1e-6, end_time: 3e-5, settle: {max_time: 0.01, check_interval: 1e-4}}\n"
                "species: {glass: {density: 2525}}\n"
                "components:\n"
                "  gravity: {type: gravity}\n"
                "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 2 mm]}\n"
                "  contact: {type: linear_spring_dashpot, stiffness: %.17g, restitution: 0.5}\n"
                "  integrator: {type: symplectic_euler}\n"
                "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, %.17g]}]}\n",
                k, r - m * 9.81 / k);
  auto b = gftest::build(buf);
  b->sim->advance(30);
  std::ostringstream out;
  b->sim->scheduler().write_timing_table(out, 1.0);
  const std::string t = out.str();
  const auto split = t.find("while the bed settled");
  ASSERT_NE(split, std::string::npos) << t;
  const std::string run = t.substr(0, split), settle = t.substr(split);
  // (in the run, symplectic Euler's pass of a step may come late as the
  // next step's fused_integrate: stages.hpp; 30 passes either way)
  EXPECT_EQ(gftest::calls_in(run, "integrator", "integrate") + gftest::calls_in(run, "integrator", "fused_integrate"),
            30)
      << t;
  EXPECT_EQ(gftest::calls_in(settle, "integrator", "integrate"), 100) << t;
  // The force evaluation before settling belongs to it; the one at t0 to the run.
  EXPECT_EQ(gftest::calls_in(settle, "contact", "force"), 101) << t;
  EXPECT_EQ(gftest::calls_in(run, "contact", "force"), 31) << t;
  EXPECT_EQ(t.find("settling               (core)"), std::string::npos) << "settling counted twice\n" << t;
}
