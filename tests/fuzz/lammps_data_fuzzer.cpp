// Fuzzes the lammps_data insertion through the path a scene takes: the
// input is the data file a scene names; the scene is built (the plugin
// reads the file), set up (the atoms inserted, the first forces, the walls'
// check) and run a few steps. An InputError naming the file is the expected
// outcome for a bad file (a RunError for atoms that read but make no
// physics); any other exception, crash, leak, sanitizer report or
// allocation beyond the bound is a bug.
#include <cstdint>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::keep_plugins();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::temp_dir() / "bed.data";
  fuzz::write_bytes(file, data, size);
  static const std::string scene =
      "simulation: {time_step: 1e-6 s, end_time: 1e-5 s, threads: 1}\n"
      "species: {bronze: {density: 8900 kg/m^3}, glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  bed: {type: lammps_data, file: bed.data, species: [bronze, glass], velocity: [0, 0, 0.1]}\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: box, lo: [-1, -1, -1], hi: [1, 1, 1]}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0.3}\n"
      "  integrator: {type: velocity_verlet}\n";
  fuzz::run_scene(scene, fuzz::temp_dir(), 3);
  return 0;
}
