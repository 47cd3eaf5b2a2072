// Fuzzes the particle_list insertion through the path a scene takes: the
// scene is built, set up (the particles inserted, the first forces, the
// walls' check) and run a few steps. The input is, after a first byte that
// picks how it is read, either the YAML of the list itself (the scene's
// last lines, so mutations reach the YAML parser too) or records of numbers
// written as the list's entries (species, radius, position, velocity,
// angular velocity: extreme values reach the insertion directly). An
// InputError is the expected outcome for a bad list (a RunError for
// particles that read but make no physics); anything else is a bug.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "fuzz_support.hpp"

namespace {

const char* kScene =
    "simulation: {time_step: 1e-6 s, end_time: 1e-5 s, threads: 1}\n"
    "species: {bronze: {density: 8900 kg/m^3}, glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  gravity: {type: gravity}\n"
    "  box: {type: box, lo: [-1 mm, -1 mm, -1 mm], hi: [1 mm, 1 mm, 1 mm]}\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0.3}\n"
    "  integrator: {type: velocity_verlet}\n"
    "  list:\n"
    "    type: particle_list\n"
    "    particles:\n";

// A double as the scene would write it (YAML's .inf and .nan included).
std::string number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Records of one species byte and ten doubles, as flow-style entries.
std::string list_of_records(const std::uint8_t* data, std::size_t size) {
  static const char* species[] = {"bronze", "glass", "steel", ""};
  constexpr std::size_t kRecord = 1 + 10 * sizeof(double);
  std::string out;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    double v[10];
    std::memcpy(v, data + at + 1, sizeof v);
    out += "      - {species: " + std::string(species[data[at] % 4]) + ", radius: " + number(v[0]) + ", position: [" +
           number(v[1]) + ", " + number(v[2]) + ", " + number(v[3]) + "], velocity: [" + number(v[4]) + ", " +
           number(v[5]) + ", " + number(v[6]) + "], angular_velocity: [" + number(v[7]) + ", " + number(v[8]) + ", " +
           number(v[9]) + "]}\n";
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::keep_plugins();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string list = data[0] % 2 == 0 ? std::string(reinterpret_cast<const char*>(data + 1), size - 1)
                                            : list_of_records(data + 1, size - 1);
  fuzz::run_scene(kScene + list, fuzz::temp_dir(), 3);
  return 0;
}
