// The stages of one time step, in the order the scheduler runs them.
//
//   setup             once, before the first step (insertion, allocation)
//   -- then once at t0: pre_force, force, post_force, output (initial forces and snapshot)
//   per step n (t_n -> t_{n+1}):
//   initial_integrate first half of a split integrator (velocity Verlet: half kick, drift)
//   pre_force         core clears forces and per-species accelerations; neighbour lists
//   force             pair and body forces (contacts, drag, springs)
//   post_force        force modifiers (rescaling, constraints)
//   integrate         the integrator's main pass (symplectic Euler: kick and drift;
//                     velocity Verlet: the second half kick)
//   -- the clock advances to t_{n+1} here --
//   gas_step          the gas solver, typically every N particle steps
//   post_step         boundary motion bookkeeping, watchdogs, analysis
//   output            writers
//   finish            once, after the last step
//
// Time seen by a stage: t_n up to and including `integrate`, except that
// pre_force, force and post_force see t_{n+1} when the integrator drifts the
// positions in initial_integrate (velocity Verlet): forces are evaluated at
// the time the positions belong to (a moving wall must be where the particles
// meet it). After the clock advances, stages see t_{n+1}.
//
// fused_integrate: an integrator that declares it may get one call of it at
// the start of step n+1 in place of `integrate` at step n and
// `initial_integrate` at step n+1 (where it has one): velocity Verlet's
// second half kick of step n and first half kick and drift of step n+1 in
// one pass over the particles, with the same forces; symplectic Euler's
// kick and drift of step n, late. Bit for bit what the separate calls give;
// the pass also zeroes the forces and torques it has read (the core's
// clearing in pre_force then clears only the per-species accelerations: the
// pass has the lines in cache, a clearing pass would read them again). The
// core fuses only where nothing can look at the particles in between: the
// integrator is the only component of initial_integrate and integrate, runs
// every step, and at step n no component is due in gas_step, post_step or
// output and n is not the run's last step. A checkpoint, or anything else
// that needs the state whole, first gets the pending `integrate` call.
//
// A component's rate `every: N` means: stages before the clock advances run
// when the step index n is a multiple of N; stages after it run when the
// number of completed steps n+1 is a multiple of N.
#pragma once
#include <array>
#include <cstdint>
#include <string>

namespace granflow {

enum class Stage : std::uint8_t {
  setup,
  initial_integrate,
  pre_force,
  force,
  post_force,
  integrate,
  gas_step,
  post_step,
  output,
  finish,
  fused_integrate,  // (last: the values of the others are the plugin interface's)
};
inline constexpr int kStageCount = 11;

constexpr std::uint32_t bit(Stage s) { return 1u << static_cast<unsigned>(s); }
using StageMask = std::uint32_t;

const char* stage_name(Stage s);
inline constexpr std::array<Stage, kStageCount> kAllStages{
    Stage::setup,      Stage::fused_integrate, Stage::initial_integrate, Stage::pre_force, Stage::force,
    Stage::post_force, Stage::integrate,       Stage::gas_step,          Stage::post_step, Stage::output,
    Stage::finish};
// True for stages that run after the clock advanced within a step.
constexpr bool after_clock(Stage s) { return s == Stage::gas_step || s == Stage::post_step || s == Stage::output; }
std::string stage_mask_text(StageMask m);

}  // namespace granflow
