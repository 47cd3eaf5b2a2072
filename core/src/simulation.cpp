#include "granflow/simulation.hpp"

#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string_view>

#include "granflow/parallel.hpp"
#include "granflow/user_config.hpp"
#include "granflow/progress.hpp"
#include "granflow/version.hpp"

namespace granflow {

namespace fs = std::filesystem;

Simulation::Simulation(const Scenario& scenario, const ResolvedScenario& r, RunOptions options)
    : settings_(r.settings),
      options_(std::move(options)),
      overwrite_(r.overwrite || options_.overwrite),
      output_location_(r.output_location),
      time_step_location_(r.time_step_location),
      rng_(r.settings.seed) {
  scenario_text_ = to_yaml(scenario.root);
  for (const auto& c : r.components)
    if (c.enabled && c.info && c.info->family == Family::insertion)
      inserters_.push_back({c.instance, c.info->name, c.location});
  if (!options_.output_override.empty()) {
    settings_.output_dir = options_.output_override;  // the user's choice, anywhere
  } else if (r.output_given) {
    // A scene's own choice stays below the working directory or its own folder.
    const fs::path scene = output_location_.file.empty() ? scenario.file : fs::path(output_location_.file);
    if (std::string why = scene_output_problem(settings_.output_dir, scene); !why.empty())
      throw InputError(output_location_, why, "", "output");
  }
  settings_.output = std::make_shared<OutputFolder>(settings_.output_dir, overwrite_, output_location_);
  if (options_.threads >= 0) settings_.threads = options_.threads;
  if (settings_.threads == 0) settings_.threads = hardware_threads();
  state_.neighbors.set_blocks(settings_.threads);
  // A fast particle's skin is sized to last this many steps at its speed
  // (granflow/neighbors.hpp; the choice is measured in docs/performance.md).
  constexpr double kFastSkinLifetimeSteps = 50;
  state_.neighbors.set_lifetime(kFastSkinLifetimeSteps * settings_.time_step);
  RunInfo& info = settings_.run_info;  // before the components are built: their constructors see it
  info.scenario_file = fs::absolute(scenario.file).lexically_normal().string();
  info.scenario_text = scenario_text_;
  for (const auto& p : r.plugins) info.plugins.push_back({p.name, p.version, p.path.string()});
  info.seed = settings_.seed;
  info.version = version_string();
  info.build_id = build_id();
  state_.species = r.species;
  state_.species_acceleration.assign(static_cast<std::size_t>(state_.species.size()), Vec3::Zero());
  std::vector<std::pair<Family, const Component*>> families;
  for (auto& c : r.components) {
    BuildContext b{c.instance, c.info->name, state_.species, settings_, c.every};
    scheduler_.add({c.instance, c.info->name, instantiate(*c.info, c.params, b), c.info->stages, c.every});
    families.emplace_back(c.info->family, scheduler_.entries().back().component.get());
    if (c.info->family == Family::integrator && (c.info->stages & bit(Stage::initial_integrate)))
      positions_lead_ = true;
  }
  // Fused passes need the integrator alone in its stages (integrate, and
  // initial_integrate where it has one), declaring fused_integrate, every step.
  {
    constexpr StageMask kSplit = bit(Stage::initial_integrate) | bit(Stage::integrate);
    constexpr StageMask kFusable = bit(Stage::integrate) | bit(Stage::fused_integrate);
    int in_split = 0;
    bool fusable = false;  // (of the one entry in those stages, when there is one)
    for (const auto& e : scheduler_.entries())
      if (e.stages & kSplit) ++in_split, fusable = (e.stages & kFusable) == kFusable && e.every == 1;
    can_fuse_kicks_ = in_split == 1 && fusable;
  }
  time_ = settings_.start_time;
  check_resources(scenario, families);
}

// Whether step `step_index`'s `integrate` call may wait for the next step's
// fused_integrate (stages.hpp): decided from the schedule alone, so the same
// in every run of the scene.
bool Simulation::defer_kick(std::int64_t step_index) const {
  return can_fuse_kicks_ && step_index + 1 < settings_.steps && !scheduler_.due(Stage::gas_step, step_index) &&
         !scheduler_.due(Stage::post_step, step_index) && !scheduler_.due(Stage::output, step_index);
}

// The pending second half kick, for whatever needs the state whole (a
// checkpoint, the end of advance()).
void Simulation::apply_pending_kick() {
  if (!kick_pending_) return;
  RunContext ctx = context();
  scheduler_.run_stage(Stage::integrate, ctx, step_ - 1);
  kick_pending_ = false;
}

// The scene's plan against the machine, before anything is read or written
// (docs/security.md): insertion first (the particle count), then the gas,
// then the rest (writers, who see the count).
void Simulation::check_resources(const Scenario& scenario,
                                 const std::vector<std::pair<Family, const Component*>>& families) {
  ResourcePlan plan;
  const auto pass_of = [](Family f) { return f == Family::insertion ? 0 : f == Family::gas ? 1 : 2; };
  for (int pass = 0; pass < 3; ++pass)
    for (const auto& [family, c] : families)
      if (pass_of(family) == pass) c->plan(plan, settings_);
  // The core's share per particle: state, neighbour list, contact history,
  // sorting scratch (48.6 MB peak for the 30,000-particle reference bed,
  // docs/performance.md, is about 1.1 kB a particle with the program itself).
  constexpr double kCoreBytesPerParticle = 1500, kCheckpointBytesPerParticle = 600, kProgramBytes = 64e6;
  plan.add_memory(kProgramBytes + plan.particles * kCoreBytesPerParticle,
                  "the core: " + number_text(plan.particles) + " particles x " + number_text(kCoreBytesPerParticle) +
                      " bytes + 64 MB");
  if (settings_.checkpoint.enabled())
    plan.add_disk(static_cast<double>(settings_.checkpoint.keep + 1) * plan.particles * kCheckpointBytesPerParticle,
                  "checkpoints: " + std::to_string(settings_.checkpoint.keep + 1) + " x " +
                      number_text(plan.particles) + " particles x " + number_text(kCheckpointBytesPerParticle) +
                      " bytes");
  const SourceLocation where{scenario.file.string(), 0, 0};
  auto gb = [](double b) { return number_text(std::round(b / 1e7) / 100) + " GB"; };
  const std::string config = user_config_file().string();
  if (plan.particles > 4.0e9)
    throw InputError(where, "the scene plans " + number_text(plan.particles) +
                                " particles; particles are counted with 32-bit indices, at most 4e9");
  if (plan.grid_cells > 2.0e9)
    throw InputError(where, "the scene plans " + number_text(plan.grid_cells) + " gas cells; at most 2e9");
  const double memory = options_.memory_limit > 0 ? options_.memory_limit : machine_memory_bytes();
  if (memory > 0 && plan.memory_bytes > memory)
    throw InputError(where, "the scene would need about " + gb(plan.memory_bytes) + " of memory (" +
                                join(plan.memory_items, "; ") + ")" + ", more than the " + gb(memory) +
                                (options_.memory_limit > 0
                                     ? " limit (memory_limit in " + config + ")"
                                     : " this machine has (a limit can be set with memory_limit in " + config + ")") +
                                "; reduce the particles or the grid");
  const double disk = free_disk_bytes(settings_.output_dir) - options_.disk_reserve;
  if (plan.disk_bytes > disk)
    throw InputError(where, "the run would write about " + gb(plan.disk_bytes) + " (" + join(plan.disk_items, "; ") +
                                "), more than the " + gb(std::max(disk, 0.0)) + " free on the disk of '" +
                                settings_.output_dir.string() + "'" +
                                (options_.disk_reserve > 0 ? " beyond disk_reserve in " + config : "") +
                                "; write fewer snapshots (the writer's every / snapshot_every) or fewer fields");
  planned_ = plan;
}

Simulation::~Simulation() = default;

RunContext Simulation::context() {
  return RunContext{state_, settings_, time_, time_, settings_.time_step, step_, rng_, options_.quiet};
}

// The checks that need nothing written: whether the folder can take this run.
void Simulation::check_output_dir() const { settings_.output->check_new_run(); }

void Simulation::prepare_output_dir() {
  settings_.output->prepare_new_run();
  std::ofstream f(settings_.output_file("scenario.resolved.yaml"));
  const RunInfo& info = settings_.run_info;
  f << "# granflow " << info.version << " (build " << info.build_id << "), seed " << info.seed << ", started "
    << info.start_time << "\n# plugins:";
  for (const auto& p : info.plugins) f << " " << p.name << " " << p.version << ";";
  f << "\n";
  f << scenario_text_;
  if (!f) throw RunError("cannot write " + (settings_.output_dir / "scenario.resolved.yaml").string());
}

void Simulation::check_time_step() {
  const double dt = settings_.time_step, fraction = settings_.step_fraction;
  for (const auto& e : scheduler_.entries()) {
    auto limit = e.component->step_limit(state_);
    if (!limit || !(limit->contact_time > 0)) continue;
    const double max_dt = fraction * limit->contact_time;
    if (dt <= max_dt) continue;
    std::string msg = "time step " + number_text(dt) + " s exceeds the limit " + number_text(max_dt) +
                      " s = " + number_text(fraction) + " x the contact time " + number_text(limit->contact_time) +
                      " s of " + limit->detail + " in component '" + e.instance + "' (" + e.type + ")";
    if (!limit->set_by.empty())
      msg += ", set by " + limit->set_by + " (if one is mistyped, e.g. N/mm for N/m, which is 1000 times, correct it)";
    if (!settings_.allow_large_time_step)
      throw InputError(time_step_location_,
                       msg +
                           "; lower time_step, or set simulation: allow_large_time_step: true "
                           "to run anyway",
                       "", "time_step");
    if (!options_.quiet) std::cerr << "granflow: warning: " << msg << " (allowed by allow_large_time_step)\n";
  }
}

void Simulation::update_neighbors() {
  if (!state_.neighbors.enabled()) return;
  scheduler_.run_core("neighbour list", Stage::pre_force, [&] {
    auto& P = state_.particles;
    auto& nl = state_.neighbors;
    if (!nl.needs_rebuild(P)) return;
    // Neighbours close in memory: the particles are reordered by cell first.
    if (settings_.sort_particles)
      nl.sort_and_build(P, [&](const std::vector<std::uint32_t>& order) { state_.reorder(order, settings_.threads); });
    else
      nl.build(P);
    // Each surviving contact's history moves to its new slot.
    state_.contact_history.carry(nl.first(), nl.second(), nl.size(), P.size(), settings_.threads);
  });
}

// forces_zeroed: the fused pass has zeroed the forces and torques as it read
// them (stages.hpp); the per-species accelerations are still to clear.
void Simulation::clear_forces(bool forces_zeroed) {
  scheduler_.run_core("clear forces", Stage::pre_force, [&] {
    auto& P = state_.particles;
    Vec3* f = P.force();
    Vec3* t = P.torque();
    if (!forces_zeroed)
      parallel_ranges(P.size(), settings_.threads, [&](std::size_t lo, std::size_t hi) {
        std::fill(f + lo, f + hi, Vec3::Zero());
        std::fill(t + lo, t + hi, Vec3::Zero());
      });
    std::fill(state_.species_acceleration.begin(), state_.species_acceleration.end(), Vec3::Zero());
  });
}

// The two halves of the gas coupling (granflow/gas.hpp), each timed under its own row.
void Simulation::gas_to_grid() {
  scheduler_.run_core("gas coupling: voidage and drag", Stage::gas_step,
                      [&] { couple_particles_to_gas(state_, settings_.threads); });
}
void Simulation::gas_to_particles() {
  scheduler_.run_core("gas coupling: particle forces", Stage::gas_step,
                      [&] { apply_gas_forces(state_, settings_.threads); });
}

void Simulation::initial_forces(bool settling) {
  RunContext ctx = context();
  ctx.settling = settling;
  clear_forces();
  update_neighbors();
  // The gas forces of the starting state (the gas as its solver set it up),
  // held until the first gas step. None while the bed settles: the gas does
  // not step then (the clock stands still), and a resting bed in still gas
  // feels only buoyancy.
  if (state_.gas.active && !settling) {
    gas_to_grid();
    gas_to_particles();
  }
  scheduler_.run_stage(Stage::pre_force, ctx, step_);
  scheduler_.run_stage(Stage::force, ctx, step_);
  scheduler_.run_stage(Stage::post_force, ctx, step_);
}

void Simulation::setup_only() {
  if (set_up_) return;
  if (settings_.run_info.start_time.empty())
    settings_.run_info.start_time = iso8601_utc(std::chrono::system_clock::now());
  RunContext ctx = context();
  scheduler_.run_stage(Stage::setup, ctx, 0);
  if (!state_.gas.active && !state_.gas.boundaries.empty()) {
    const GasBoundary& b = state_.gas.boundaries.front();
    throw InputError(b.location,
                     "component '" + b.instance + "': a gas boundary on wall " + b.wall +
                         " needs a gas solver: add a `gas` component (e.g. compressible_gas) or remove it",
                     b.instance);
  }
  // Writers fix their columns at their first call, after this.
  state_.diagnostics.close_declarations();
  // (the contact laws learn the walls here; with settling, this is its first step)
  scheduler_.set_settling(settings_.settle.enabled);
  initial_forces(settings_.settle.enabled);
  check_start_inside_walls();
  check_time_step();
  if (settings_.settle.enabled) settle();
  set_up_ = true;
}

// Refuses a start with particles placed through a wall, as the walls stand
// at the start (a vibrating box is already offset by z(0) = A sin(phase)):
// the wall would fire them off at tens of m/s. A settled bed from a file
// overlaps its floor by its weight over k_n, far below the 10% allowed here.
void Simulation::check_start_inside_walls() const {
  const auto& P = state_.particles;
  const Vec3* x = P.position();
  const double* r = P.radius();
  for (const auto& w : state_.walls) {
    std::size_t count = 0, worst = 0;
    double deepest = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double overlap = r[i] - (x[i] - w.point).dot(w.normal);
      // (less the round-off of that difference, a few ulps of the numbers in
      // it: a particle placed at exactly 10% is not refused by an ulp)
      const double slack = 8 * DBL_EPSILON * (std::fabs(x[i].dot(w.normal)) + std::fabs(w.point.dot(w.normal)) + r[i]);
      if (overlap > 0.1 * r[i] + slack) {
        if (count == 0 || overlap > deepest) deepest = overlap, worst = i;
        ++count;
      }
    }
    if (count == 0) continue;
    const Vec3 at = x[worst];
    const std::string what =
        std::to_string(count) + " particle(s) start through wall " + w.name + " (by more than 10% of their radius), " +
        "as the walls stand at t = " + number_text(settings_.start_time) + " s: the deepest, id " +
        std::to_string(P.id()[worst]) + " (" + state_.species[P.species()[worst]].name + ") at (" +
        number_text(at.x()) + ", " + number_text(at.y()) + ", " + number_text(at.z()) + ") m, by " +
        number_text(deepest) + " m; the wall passes through (" + number_text(w.point.x()) + ", " +
        number_text(w.point.y()) + ", " + number_text(w.point.z()) + ") m with normal (" + number_text(w.normal.x()) +
        ", " + number_text(w.normal.y()) + ", " + number_text(w.normal.z()) + "). Place the particles inside the " +
        "walls where they stand at the start (a vibrating box is already moved by A sin(phase) then); nothing was " +
        "written.";
    if (inserters_.size() == 1) {
      const auto& c = inserters_.front();
      throw InputError(c.location, "component '" + c.instance + "' (" + c.type + "): " + what, c.instance);
    }
    std::string list;
    for (const auto& c : inserters_)
      list += (list.empty() ? "" : ", ") + ("'" + c.instance + "' (" + c.type + ", " + c.location.str() + ")");
    throw RunError(what + (list.empty() ? std::string() : " Components that insert particles: " + list + "."));
  }
}

// Runs the scene with the clock held at start_time (boundaries still) until
// the fastest particle is slower than settle.speed, then puts every particle
// at rest and evaluates the forces of the resting bed for the first step.
void Simulation::settle() {
  const auto& cfg = settings_.settle;
  const double ratio = cfg.max_time / settings_.time_step;  // (a whole number of steps when it is one, up to round-off)
  const auto max_steps = static_cast<std::int64_t>(
      std::fabs(ratio - std::round(ratio)) < 1e-9 * ratio ? std::round(ratio) : std::ceil(ratio));
  auto fastest = [&] {
    const Vec3* v = state_.particles.velocity();
    double m = 0;
    for (std::size_t i = 0; i < state_.particles.size(); ++i) m = std::max(m, v[i].squaredNorm());
    return std::sqrt(m);
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t steps = 0;
  double speed = 0;
  do {  // (a first check only after one interval: particles inserted at rest are not a resting bed)
    if (steps >= max_steps)
      throw RunError("the bed did not come to rest within simulation: settle: max_time = " + number_text(cfg.max_time) +
                     " s (" + std::to_string(steps) + " steps): the fastest particle still moves at " +
                     number_text(speed) + " m/s, above settle.speed = " + number_text(cfg.speed) +
                     " m/s; raise max_time, or speed if that motion is acceptable. Nothing was written.");
    for (std::int64_t k = 0; k < cfg.check_every && steps < max_steps; ++k, ++steps) step_once(true);
    speed = fastest();
  } while (!(speed < cfg.speed));
  // (set by setup_only, with the force evaluation before settling)
  scheduler_.set_settling(false);
  auto& P = state_.particles;
  std::fill_n(P.velocity(), P.size(), Vec3::Zero());
  std::fill_n(P.angular_velocity(), P.size(), Vec3::Zero());
  initial_forces();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char line[256];
  std::snprintf(line, sizeof line,
                "settled: the bed came to rest after %.4g s of settling (%lld steps, %.1f s wall); fastest particle "
                "%.3g m/s, then all put at rest\n",
                static_cast<double>(steps) * settings_.time_step, static_cast<long long>(steps), wall, speed);
  settle_summary_ = line;
  if (!options_.quiet) std::cout << line;
}

void Simulation::step_once(bool settling) {
  RunContext ctx = context();
  ctx.settling = settling;
  if (settling) {  // the clock stands still: boundaries at their start, nothing written
    scheduler_.run_stage(Stage::initial_integrate, ctx, step_);
    clear_forces();
    update_neighbors();
    scheduler_.run_stage(Stage::pre_force, ctx, step_);
    scheduler_.run_stage(Stage::force, ctx, step_);
    scheduler_.run_stage(Stage::post_force, ctx, step_);
    scheduler_.run_stage(Stage::integrate, ctx, step_);
    scheduler_.run_stage(Stage::post_step, ctx, step_);
    return;
  }
  const bool fused = kick_pending_;
  scheduler_.run_stage(fused ? Stage::fused_integrate : Stage::initial_integrate, ctx, step_);
  kick_pending_ = false;
  // Forces are evaluated at the time the positions have reached: t_{n+1}
  // after a split integrator's drift, t_n otherwise.
  if (positions_lead_) {
    ctx.time = settings_.start_time + static_cast<double>(step_ + 1) * settings_.time_step;
    ctx.velocity_time = ctx.time - 0.5 * settings_.time_step;
  }
  clear_forces(fused);
  update_neighbors();
  scheduler_.run_stage(Stage::pre_force, ctx, step_);
  scheduler_.run_stage(Stage::force, ctx, step_);
  scheduler_.run_stage(Stage::post_force, ctx, step_);
  ctx.time = ctx.velocity_time = time_;
  if (defer_kick(step_))
    kick_pending_ = true;
  else
    scheduler_.run_stage(Stage::integrate, ctx, step_);
  // The clock advances: later stages see the state at t_{n+1}.
  const std::int64_t index = step_;
  ++step_;
  time_ = settings_.start_time + static_cast<double>(step_) * settings_.time_step;
  ctx.time = ctx.velocity_time = time_;
  ctx.step = step_;
  // The gas step: the core spreads the particles to the grid (voidage, drag
  // coefficient and source), the gas solver advances the gas, the core sets
  // the particles' gas forces for the next gas interval (granflow/gas.hpp).
  const bool gas_due = state_.gas.active && scheduler_.due(Stage::gas_step, index);
  if (gas_due) gas_to_grid();
  scheduler_.run_stage(Stage::gas_step, ctx, index);
  if (gas_due) gas_to_particles();
  scheduler_.run_stage(Stage::post_step, ctx, index);
  scheduler_.run_stage(Stage::output, ctx, index);
}

void Simulation::advance(std::int64_t steps) {
  setup_only();
  for (std::int64_t i = 0; i < steps; ++i) step_once();
  apply_pending_kick();
}

namespace {

// GRANFLOW_PROFILE_PARALLEL: 1 times every parallel call of the step loop
// by its call site into timing.txt (docs/performance.md); unset, empty or 0:
// not.
bool parallel_profiling_requested() {
  const char* env = std::getenv("GRANFLOW_PROFILE_PARALLEL");
  if (env == nullptr || *env == '\0' || std::string_view(env) == "0") return false;
  if (std::string_view(env) == "1") return true;
  throw InputError({}, "environment variable GRANFLOW_PROFILE_PARALLEL = '" + std::string(env) +
                           "': expected 1 (time every parallel call of the step loop by its call site, into "
                           "timing.txt) or 0 (not)");
}

void write_parallel_call_timings(std::ostream& f, std::int64_t steps) {
  f << "\nparallel calls of the step loop by call site (GRANFLOW_PROFILE_PARALLEL=1; over " << steps
    << " steps; \"call\": as its caller saw it, the caller's own blocks, and the slowest other thread's blocks, "
       "summed over the calls):\n";
  char line[160];
  std::snprintf(line, sizeof line, "%10s %12s %12s %12s %12s  %s\n", "calls", "call [s]", "caller [s]", "others [s]",
                "per call[us]", "site");
  f << line;
  for (const auto& t : parallel_call_timings()) {
    std::snprintf(line, sizeof line, "%10lld %12.6f %12.6f %12.6f %12.3f  ", t.calls, t.call_s, t.caller_s, t.others_s,
                  t.calls > 0 ? 1e6 * t.call_s / static_cast<double>(t.calls) : 0.0);
    f << line << t.site << "\n";
  }
}

}  // namespace

fs::path Simulation::run() {
  auto t0 = std::chrono::steady_clock::now();
  leg_start_ = t0;
  // (first: a bad GRANFLOW_PROGRESS_INTERVAL or GRANFLOW_PROFILE_PARALLEL is
  // refused before anything runs)
  Progress progress(!options_.quiet, settings_.start_time, settings_.end_time, settings_.steps);
  const bool profile_parallel = parallel_profiling_requested();
  if (!options_.restart.empty()) {
    continuing_run_ = true;
    restore(options_.restart);  // instead of setup, settling and the output at t0, which the first run did
  } else {
    check_output_dir();  // before a possibly long settling
    // Setup and the first force evaluation may still reject the scene (their
    // checks need the inserted particles and the walls): before any file exists.
    setup_only();
    prepare_output_dir();
    {
      // Output at t0 (completed steps = 0), then every step as due.
      RunContext ctx = context();
      scheduler_.run_stage(Stage::output, ctx, -1);
    }
  }
  const std::int64_t first_step = step_;
  last_checkpoint_wall_ = std::chrono::steady_clock::now();
  const auto loop_start = std::chrono::steady_clock::now();
  if (profile_parallel) {  // (the step loop's calls only: not setup's or settling's)
    reset_parallel_call_timings();
    set_parallel_profiling(true);
  }
  progress.begin(state_.particles.size(), first_step);  // (a restart's rate counts from its checkpoint)
  while (step_ < settings_.steps) {
    step_once();
    checkpoint_if_due(false);
    progress.update(step_, time_);
  }
  checkpoint_if_due(true);
  progress.finish();
  RunContext ctx = context();
  scheduler_.run_stage(Stage::finish, ctx, step_);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double loop = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  char perf[256];
  std::snprintf(
      perf, sizeof perf,
      "performance: %zu particles x %lld steps in %.3f s (step loop) = %.4g particle-steps/s on %d thread%s; "
      "%lld neighbour-list builds (%lld steps kept the list with particles out of their skins)\n",
      state_.particles.size(), static_cast<long long>(settings_.steps - first_step), loop,
      loop > 0 ? static_cast<double>(state_.particles.size()) * static_cast<double>(settings_.steps - first_step) / loop
               : 0.0,
      settings_.threads, settings_.threads == 1 ? "" : "s", static_cast<long long>(state_.neighbors.builds()),
      static_cast<long long>(state_.neighbors.kept_by_check()));
  std::ofstream f(settings_.output_file("timing.txt"));
  scheduler_.write_timing_table(f, wall);
  // A continued run: what all its legs cost (each earlier leg up to the
  // checkpoint the next continued from; work redone after a lost leg's last
  // checkpoint is not counted). granflow sweep reports this figure.
  char legs[256] = "";
  if (continuing_run_ && wall_known_)
    std::snprintf(legs, sizeof legs,
                  "run wall time: %.3f s over its legs (this leg %.3f s, the earlier ones %.3f s up to the "
                  "checkpoint this one continued from)\n",
                  wall_before_ + wall, wall, wall_before_);
  else if (continuing_run_)
    std::snprintf(legs, sizeof legs,
                  "run wall time: unknown (this leg %.3f s; its checkpoint is from before granflow recorded the "
                  "earlier legs' time)\n",
                  wall);
  f << "\n" << settle_summary_ << perf << legs;
  if (profile_parallel) {
    set_parallel_profiling(false);
    write_parallel_call_timings(f, settings_.steps - first_step);
  }
  if (!options_.quiet) {
    std::cout << "\nwhere the time went (" << settings_.steps << " steps, " << state_.particles.size() << " particles, "
              << wall << " s wall):\n";
    scheduler_.write_timing_table(std::cout, wall);
  }
  std::cout << perf << legs;
  return settings_.output_dir;
}

}  // namespace granflow
