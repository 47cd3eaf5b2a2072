// A component: one model (an integrator, a force, a contact law, a writer)
// that the scheduler calls at the stages its type declared. Components act on
// whole arrays: one call per stage, never one virtual call per particle.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "granflow/checkpoint.hpp"
#include "granflow/output_folder.hpp"
#include "granflow/parameters.hpp"
#include "granflow/provenance.hpp"
#include "granflow/stages.hpp"
#include "granflow/state.hpp"

namespace granflow {

// The defaults of the scene's `simulation:` section, declared once: its
// schema (simulation_schema(), scenario.cpp) and RunSettings both use them.
namespace run_defaults {
inline constexpr double kStepFraction = 0.25;
inline constexpr bool kAllowLargeTimeStep = false;
inline constexpr bool kSortParticles = true;
inline constexpr int kThreads = 1;
inline constexpr std::uint64_t kSeed = 1;
inline constexpr double kSettleSpeed = 1e-3;          // [m/s]
inline constexpr double kSettleCheckInterval = 5e-3;  // [s]
inline constexpr int kCheckpointKeep = 2;
inline constexpr bool kCheckpointAtEnd = true;
}  // namespace run_defaults

struct RunSettings {
  double time_step = 0;
  // The guard refuses time_step > step_fraction * (shortest contact time);
  // allow_large_time_step turns the refusal into a warning.
  double step_fraction = run_defaults::kStepFraction;
  bool allow_large_time_step = run_defaults::kAllowLargeTimeStep;
  // Reorder particles by cell at each neighbour rebuild (memory locality).
  // Array positions then change; a particle keeps its id.
  bool sort_particles = run_defaults::kSortParticles;
  // Threads for the particle loops (granflow/parallel.hpp); 0 in a scene
  // means all cores and is resolved to the count before components are built.
  int threads = run_defaults::kThreads;
  // Settling before the run (simulation: settle): the scene runs with its
  // boundaries held still at their start position until the fastest particle
  // is slower than `speed`, then every particle is put at rest and the run
  // starts at start_time. Refused (a run error) if that takes over max_time.
  struct Settle {
    bool enabled = false;
    double max_time = 0;                        // [s] of settling at most
    double speed = run_defaults::kSettleSpeed;  // [m/s] the bed is at rest when every particle is slower
    std::int64_t check_every = 1;               // steps between checks (from check_interval and the time step)
  } settle;
  // Checkpoints (simulation: checkpoint): every `every` steps and/or every
  // `wall_interval` seconds of wall-clock time, and one at the end; the last
  // `keep` are kept. Off when neither rate is set.
  struct Checkpoint {
    std::int64_t every = 0;    // steps between checkpoints (0: none by steps)
    double wall_interval = 0;  // [s] of wall-clock time between checkpoints (0: none by wall time)
    int keep = run_defaults::kCheckpointKeep;
    bool at_end = run_defaults::kCheckpointAtEnd;
    bool enabled() const { return every > 0 || wall_interval > 0; }
  } checkpoint;
  double start_time = 0;
  double end_time = 0;
  std::int64_t steps = 0;
  std::uint64_t seed = run_defaults::kSeed;
  std::filesystem::path output_dir;
  // The gate for every file a run writes (granflow/output_folder.hpp): a
  // writer asks output_file(name) for its path instead of joining output_dir.
  std::shared_ptr<OutputFolder> output;
  std::filesystem::path output_file(const std::string& name) const;
  // Provenance for outputs (scene text, plugins, seed, build, start time).
  RunInfo run_info;
};

// What a component sees when it is called.
struct RunContext {
  State& state;
  const RunSettings& settings;
  double time = 0;  // see stages.hpp for which time a stage sees
  // The time the particle velocities belong to. Equal to `time`, except in
  // pre_force..post_force after a split integrator's drift: velocity Verlet
  // evaluates forces with x_{n+1} and v_{n+1/2}, so a moving wall's velocity
  // must be taken at t_{n+1/2} (else a dashpot sees a spurious relative
  // velocity a dt / 2 and glues particles to an accelerating wall).
  double velocity_time = 0;
  double dt = 0;          // the particle time step
  std::int64_t step = 0;  // completed steps so far
  std::mt19937_64& rng;   // the run's seeded generator
  bool quiet = false;
  // True while the bed settles before the run: time-dependent boundaries
  // hold their start position and are at rest; nothing is written.
  bool settling = false;
};

// What a component's constructor sees: its validated parameters, its instance
// name, and the parts of the scene that are fixed before the run starts.
struct BuildContext {
  std::string instance;  // the key in `components:`
  std::string type;      // the registered component name
  const SpeciesTable& species;
  const RunSettings& settings;
  // The component's own rate in particle steps (its `every`, or `interval`
  // / time_step, or the type's default): a gas solver's step is every * dt.
  long long every = 1;
};

// The shortest contact time a component's model allows with the particles
// present, for the time-step guard: dt must stay below a fraction of it.
struct StepLimit {
  double contact_time = 0;  // [s]
  std::string detail;       // what sets it, e.g. "glass-glass, k_n = 20 N/m, m_eff = 1.8e-10 kg"
  // The scene's values behind it, with their places, e.g. "stiffness =
  // 2e+04 N/m (scene.yaml:7:30)": the guard names them, since a step that
  // was fine before is refused when one of them is mistyped (20 N/mm).
  std::string set_by;
};

// What a scene plans to use, added up before it runs (docs/security.md):
// the scene is refused at validate time when the total exceeds what the
// machine (or the user's config) allows. Components are asked in order,
// insertion first, so a writer sees the particle count it will write.
struct ResourcePlan {
  double particles = 0;                               // particles the insertion components will add
  double grid_cells = 0;                              // gas grid cells
  double memory_bytes = 0;                            // a component's own memory (the core adds its per-particle share)
  double disk_bytes = 0;                              // what the run will write
  std::vector<std::string> memory_items, disk_items;  // what each figure is, for the message
  void add_memory(double bytes, std::string what) { memory_bytes += bytes, memory_items.push_back(std::move(what)); }
  void add_disk(double bytes, std::string what) { disk_bytes += bytes, disk_items.push_back(std::move(what)); }
};

class Component {
 public:
  virtual ~Component() = default;
  // Called for each declared stage when the component is due (setup and finish once).
  virtual void run(Stage stage, RunContext& ctx) = 0;
  // Asked once after setup (particles and walls exist); nothing by default.
  virtual std::optional<StepLimit> step_limit(const State&) const { return std::nullopt; }
  // Checkpoints (granflow/checkpoint.hpp). A component with state beyond its
  // parameters (counters, files it appends to, baselines) saves it here, at
  // the end of a step, and gets it back in load, which a restarted run calls
  // after building the components and before setup. Default: nothing to save.
  // save may flush the component's files: the checkpoint records them as
  // they are on disk.
  virtual void save(CheckpointWriter&) {}
  virtual void load(const CheckpointReader&) {}
  // Asked once when the simulation is built (no file read yet, nothing
  // inserted): what this component will add to the plan. Nothing by default.
  virtual void plan(ResourcePlan&, const RunSettings&) const {}
};

}  // namespace granflow
