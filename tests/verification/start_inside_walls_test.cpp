// A start with particles through a wall, as the walls stand at t0, is
// refused before anything is written, naming the insertion component's file
// and line and the wall (found with the reference scene: a vibrating box at
// phase -pi/2 starts 0.9 mm low, and its lid fired the particles above it off).
#include <filesystem>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

TEST(StartInsideWalls, ParticlesThroughAWallAtTheStartAreRefusedNamingTheInserter) {
  // A vibrating box at phase -pi/2 starts moved down by A = 0.9 mm: a particle
  // inserted 0.5 mm below the lid at rest is 0.4 mm through it at the start.
  gftest::TempDir dir;
  const std::string out = (dir.path() / "out").string();
  const std::string yaml =
      "simulation: {time_step: 1e-6, end_time: 1e-5, output: " + out +
      "}\n"
      "species: {glass: {density: 2525}}\n"
      "components:\n"
      "  box: {type: vibrating_box, hi: [1 mm, 1 mm, 10 mm], frequency: 55 Hz, gamma: 11, phase: -1.5707963267948966}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  bed: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 mm, 0.5 mm, 9.5 "
      "mm]}]}\n";
  try {
    auto b = gftest::build(yaml);
    b->sim->run();
    FAIL() << "a particle through the lid was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.yaml:7"), std::string::npos) << what;
    EXPECT_NE(what.find("'bed' (particle_list)"), std::string::npos) << what;
    EXPECT_NE(what.find("wall z_hi"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "output written for a refused start";
}
