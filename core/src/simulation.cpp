#include "granflow/simulation.hpp"

#include <chrono>
#include <fstream>
#include <iostream>

#include "granflow/version.hpp"

namespace granflow {

namespace fs = std::filesystem;

Simulation::Simulation(const Scenario& scenario, ResolvedScenario r, RunOptions options)
    : settings_(r.settings), options_(std::move(options)), overwrite_(r.overwrite || options_.overwrite),
      output_location_(r.output_location), rng_(r.settings.seed) {
  scenario_text_ = to_yaml(scenario.root);
  if (!options_.output_override.empty()) settings_.output_dir = options_.output_override;
  state_.species = r.species;
  state_.species_acceleration.assign(static_cast<std::size_t>(state_.species.size()), Vec3::Zero());
  for (auto& c : r.components) {
    BuildContext b{c.instance, c.info->name, state_.species, settings_};
    scheduler_.add({c.instance, c.info->name, instantiate(*c.info, c.params, b), c.info->stages, c.every});
  }
  time_ = settings_.start_time;
}

Simulation::~Simulation() = default;

RunContext Simulation::context() {
  return RunContext{state_, settings_, time_, settings_.time_step, step_, rng_, options_.quiet};
}

void Simulation::prepare_output_dir() {
  const fs::path& out = settings_.output_dir;
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec))
      throw InputError(output_location_, "output '" + out.string() + "' exists and is not a folder");
    const bool empty = fs::is_empty(out, ec);
    if (!empty && !overwrite_)
      throw InputError(output_location_,
                       "output folder '" + out.string() +
                           "' already holds files (an earlier run?); nothing was written. Choose another "
                           "`simulation: output:`, pass --output DIR, or allow it with --overwrite",
                       "", "output");
  }
  fs::create_directories(out, ec);
  if (ec) throw InputError(output_location_, "cannot create output folder '" + out.string() + "': " + ec.message());
  std::ofstream f(out / "scenario.resolved.yaml");
  f << "# granflow " << version_string() << " (build " << build_id() << "), seed " << settings_.seed << "\n";
  f << scenario_text_;
  if (!f) throw RunError("cannot write " + (out / "scenario.resolved.yaml").string());
}

void Simulation::clear_forces() {
  scheduler_.run_core("clear forces", Stage::pre_force, [&] {
    auto& P = state_.particles;
    std::fill_n(P.force(), P.size(), Vec3::Zero());
    std::fill_n(P.torque(), P.size(), Vec3::Zero());
    std::fill(state_.species_acceleration.begin(), state_.species_acceleration.end(), Vec3::Zero());
  });
}

void Simulation::initial_forces() {
  RunContext ctx = context();
  clear_forces();
  scheduler_.run_stage(Stage::pre_force, ctx, step_);
  scheduler_.run_stage(Stage::force, ctx, step_);
  scheduler_.run_stage(Stage::post_force, ctx, step_);
}

void Simulation::setup_only() {
  if (set_up_) return;
  RunContext ctx = context();
  scheduler_.run_stage(Stage::setup, ctx, 0);
  initial_forces();
  set_up_ = true;
}

void Simulation::step_once() {
  RunContext ctx = context();
  scheduler_.run_stage(Stage::initial_integrate, ctx, step_);
  clear_forces();
  scheduler_.run_stage(Stage::pre_force, ctx, step_);
  scheduler_.run_stage(Stage::force, ctx, step_);
  scheduler_.run_stage(Stage::post_force, ctx, step_);
  scheduler_.run_stage(Stage::integrate, ctx, step_);
  // The clock advances: later stages see the state at t_{n+1}.
  const std::int64_t index = step_;
  ++step_;
  time_ = settings_.start_time + static_cast<double>(step_) * settings_.time_step;
  ctx.time = time_;
  ctx.step = step_;
  scheduler_.run_stage(Stage::gas_step, ctx, index);
  scheduler_.run_stage(Stage::post_step, ctx, index);
  scheduler_.run_stage(Stage::output, ctx, index);
}

void Simulation::advance(std::int64_t steps) {
  setup_only();
  for (std::int64_t i = 0; i < steps; ++i) step_once();
}

fs::path Simulation::run() {
  prepare_output_dir();
  auto t0 = std::chrono::steady_clock::now();
  setup_only();
  {
    // Output at t0 (completed steps = 0), then every step as due.
    RunContext ctx = context();
    scheduler_.run_stage(Stage::output, ctx, -1);
  }
  while (step_ < settings_.steps) step_once();
  RunContext ctx = context();
  scheduler_.run_stage(Stage::finish, ctx, step_);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ofstream f(settings_.output_dir / "timing.txt");
  scheduler_.write_timing_table(f, wall);
  if (!options_.quiet) {
    std::cout << "\nwhere the time went (" << settings_.steps << " steps, " << state_.particles.size()
              << " particles, " << wall << " s wall):\n";
    scheduler_.write_timing_table(std::cout, wall);
  }
  return settings_.output_dir;
}

}  // namespace granflow
