// A Simulation owns the State and the Scheduler built from a resolved
// scenario, and runs it from start to end time.
#pragma once
#include <chrono>
#include <filesystem>
#include <random>
#include <string>

#include "granflow/scenario.hpp"
#include "granflow/scheduler.hpp"

namespace granflow {

struct RunOptions {
  bool quiet = false;
  bool overwrite = false;                 // also settable in the scenario
  std::filesystem::path output_override;  // replaces simulation.output
  int threads = -1;                       // replaces simulation.threads when >= 0
  // Continue from this checkpoint (granflow run SCENE --restart FILE): the
  // scene must be the one that wrote it; the output folder defaults to the
  // checkpoint's folder and may hold the run's files.
  std::filesystem::path restart;
  // Limits a scene's plan is checked against (granflow/user_config.hpp; 0:
  // the machine's physical memory, no disk reserve).
  double memory_limit = 0;  // [bytes]
  double disk_reserve = 0;  // [bytes]
};

class Simulation {
 public:
  // Builds every component (their constructors may still reject values);
  // touches no file.
  Simulation(const Scenario& scenario, const ResolvedScenario& resolved, RunOptions options = {});
  ~Simulation();

  // Creates the output folder (refusing to clobber an earlier run unless
  // overwrite is set), runs setup, all steps and finish, writes the timing
  // table. Returns the output folder.
  std::filesystem::path run();

  State& state() { return state_; }
  const RunSettings& settings() const { return settings_; }
  const Scheduler& scheduler() const { return scheduler_; }
  double time() const { return time_; }
  // What the scene plans to use (checked against the limits when built).
  const ResourcePlan& plan() const { return planned_; }

  // For tests: set up (settling included) and advance a given number of
  // steps without output folder.
  void setup_only();
  void advance(std::int64_t steps);

  // Checkpoints (simulation_checkpoint.cpp): writes one of the current state
  // to `file` (atomically); restore() reads one and puts the run where it was
  // (run() calls it for RunOptions::restart; for tests without run()).
  void write_checkpoint(const std::filesystem::path& file);
  void restore(const std::filesystem::path& file);

 private:
  void check_resources(const Scenario& scenario, const std::vector<std::pair<Family, const Component*>>& families);
  void check_output_dir() const;
  void prepare_output_dir();
  void settle();
  void clear_forces(bool forces_zeroed = false);
  void check_time_step();
  void update_neighbors();
  void initial_forces(bool settling = false);
  void gas_to_grid();       // particles to the grid: voidage, drag coefficient and source
  void gas_to_particles();  // the gas forces on the particles for the next gas interval
  void check_start_inside_walls() const;
  struct Inserter {
    std::string instance, type;
    SourceLocation location;
  };
  std::vector<Inserter> inserters_;  // the scene's insertion components, for errors about where particles start
  void step_once(bool settling = false);
  RunContext context();
  CheckpointData capture();
  void checkpoint_if_due(bool at_end);

  ResourcePlan planned_;
  std::string scenario_text_;
  RunSettings settings_;
  RunOptions options_;
  bool overwrite_ = false;
  SourceLocation output_location_, time_step_location_;
  State state_;
  Scheduler scheduler_;
  std::mt19937_64 rng_;
  double time_ = 0;
  std::int64_t step_ = 0;
  bool set_up_ = false;
  bool continuing_run_ = false;  // restore() for run(): the folder must be a run's
  std::string extended_from_;    // restore(): the checkpoint's scene when only its end_time differs
  std::string settle_summary_;
  bool positions_lead_ = false;  // a split integrator drifts before the forces
  // Fused kicks (stages.hpp, fused_integrate): whether the scene's integrator
  // allows them, and whether step step_ - 1's `integrate` call is pending.
  bool can_fuse_kicks_ = false;
  bool kick_pending_ = false;
  bool defer_kick(std::int64_t step_index) const;
  void apply_pending_kick();
  // Checkpoints written by this run (oldest first) and when the last was.
  std::vector<std::filesystem::path> checkpoints_;
  std::int64_t last_checkpoint_step_ = -1;
  std::chrono::steady_clock::time_point last_checkpoint_wall_{};
  // The run's wall time over its legs (a run continued from a checkpoint is
  // a second leg): the earlier legs' seconds up to the checkpoint this leg
  // continued from (its clock/wall), and when this leg began. A checkpoint
  // records both summed, so the last leg knows what the whole run cost.
  // (unknown after a checkpoint without it: then none is written on)
  double wall_before_ = 0;
  bool wall_known_ = true;
  std::chrono::steady_clock::time_point leg_start_ = std::chrono::steady_clock::now();
};

}  // namespace granflow
