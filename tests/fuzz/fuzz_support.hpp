// What the reader fuzzers share (docs/fuzzing.md): the plugins held open for
// the whole session, a private temporary folder, and the restart of the
// checkpoint scene from a file, the way `granflow run SCENE --restart FILE`
// does it, followed by a few steps from the restored state.
#pragma once
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "granflow/output_folder.hpp"
#include "granflow/plugin_loader.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"

namespace fuzz {

namespace fs = std::filesystem;
using namespace granflow;

// Every built-in plugin open for the whole session, so that each input's
// fresh loader only bumps a reference count instead of mapping the files again.
struct Plugins {
  Registry registry;
  PluginLoader loader{registry};
  Plugins() { loader.load_all(); }
};
inline void keep_plugins() { static Plugins keeper; }

// The checkpoint the fuzzers restart from, in temp_dir().
inline constexpr const char* kCheckpointName = "checkpoint_0000000030.h5";

// A folder of this process's own, removed at exit: a run folder (a restart
// continues only a granflow run's folder) that holds the checkpoint.
inline const fs::path& temp_dir() {
  struct Dir {
    fs::path path;
    Dir() {
      std::string t = (fs::temp_directory_path() / "granflow-fuzz-XXXXXX").string();
      if (!::mkdtemp(t.data())) std::abort();
      path = t;
      OutputFolder run(path, false, {});
      run.prepare_new_run();
      run.claim(kCheckpointName);
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static Dir dir;
  return dir.path;
}

inline void write_bytes(const fs::path& file, const void* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
}

// GRANFLOW_FUZZ_VERBOSE=1: says on stderr how each input ended (for replaying one).
inline void outcome(const char* what) {
  static const bool verbose = std::getenv("GRANFLOW_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "fuzz: %s\n", what);
}

// A simulation of scene text through the path every scene takes; its files
// are named relative to `dir`.
struct Built {
  Registry registry;
  PluginLoader loader{registry};
  std::unique_ptr<Simulation> sim;
};
inline std::unique_ptr<Built> build(const std::string& text, const fs::path& dir, RunOptions options = {}) {
  keep_plugins();
  auto b = std::make_unique<Built>();
  Scenario sc = load_scenario_text(text, (dir / "fuzz.yaml").string(), dir);
  ResolvedScenario r = resolve_scenario(sc, b->registry, b->loader);
  options.quiet = true;
  b->sim = std::make_unique<Simulation>(sc, std::move(r), options);
  return b;
}

// Builds the scene, sets it up (insertion, the first forces, the walls'
// check) and runs `steps` steps: what the insertion fuzzers do with each
// input. An InputError naming the file is the expected outcome for a bad
// input, a RunError for one that reads but makes no physics (the watchdog,
// the time-step guard); anything else, a crash or a sanitizer report is a bug.
inline void run_scene(const std::string& text, const fs::path& dir, std::int64_t steps) {
  try {
    auto b = build(text, dir);
    b->sim->setup_only();
    b->sim->advance(steps);
    outcome("ran");
  } catch (const InputError& e) {
    outcome(e.what());
  } catch (const RunError& e) {
    outcome(e.what());
  }
}

// The checkpoint fuzzers' scene, read once.
inline const std::string& checkpoint_scene() {
  static const std::string text = [] {
    std::ifstream in(GRANFLOW_FUZZ_DIR "/checkpoint_scene.yaml");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (s.empty()) std::abort();
    return s;
  }();
  return text;
}

// A checkpoint of the scene taken by this build after a few steps (a
// restart accepts only its own build's checkpoints).
inline void write_reference_checkpoint(const fs::path& file) {
  auto b = build(checkpoint_scene(), GRANFLOW_FUZZ_DIR);
  b->sim->advance(30);
  b->sim->write_checkpoint(file);
}

// In LLVMFuzzerInitialize: GRANFLOW_FUZZ_SEED_OUT=FILE writes the reference
// checkpoint there first (tools/fuzz.sh puts it in the corpus).
inline void maybe_write_seed() {
  if (const char* out = std::getenv("GRANFLOW_FUZZ_SEED_OUT")) write_reference_checkpoint(out);
}

// Restarts the checkpoint scene from `file` and runs a few steps. A refused
// checkpoint (InputError) is the expected outcome for a bad file; a run that
// a restored state makes fail (RunError: the watchdog, the time-step guard)
// is the expected outcome for values that read back but make no physics.
inline void restart_from(const fs::path& file) {
  try {
    auto b = build(checkpoint_scene(), GRANFLOW_FUZZ_DIR);  // (continues in the file's folder)
    b->sim->restore(file);
    try {
      b->sim->advance(13);  // past one gas step (every 12)
      outcome("restarted and ran");
    } catch (const RunError& e) {
      outcome(e.what());
    }
  } catch (const InputError& e) {
    outcome(e.what());
  }
}

}  // namespace fuzz
