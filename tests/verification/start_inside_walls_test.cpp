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

// A particle through a wall by exactly the 10% of its radius allowed is
// accepted, whatever the round-off of its position and the wall's (before,
// r - (x - p).n came out an ulp above 0.1 r for some and the start was
// refused); by 10.1% it is refused. Every wall of boxes placed away from
// the origin, radii from 10 um to 1 mm.
TEST(StartInsideWalls, ExactlyTheAllowedOverlapIsAcceptedAndMoreIsNot) {
  for (double r : {10e-6, 55e-6, 61.3e-6, 1e-3})
    for (double lo : {0.0, 1e-3, 3.7e-3, 0.25}) {
      const double hi = lo + 40 * r;
      for (double excess : {1.0, 1.01}) {
        const double in = (1 - 0.1 * excess) * r;  // centre distance from the wall
        std::string particles;
        const double mid = 0.5 * (lo + hi);
        const double at[6][3] = {{lo + in, mid, mid}, {hi - in, mid, mid}, {mid, lo + in, mid},
                                 {mid, hi - in, mid}, {mid, mid, lo + in}, {mid, mid, hi - in}};
        for (const auto& p : at)
          particles += gftest::fmt("      - {species: glass, radius: %.17g, position: [%.17g, %.17g, %.17g]}\n", r,
                                   p[0], p[1], p[2]);
        const std::string yaml = gftest::fmt(
            "simulation: {time_step: 1e-9, end_time: 1e-9}\n"
            "species: {glass: {density: 2525}}\n"
            "components:\n"
            "  box: {type: box, lo: [%.17g, %.17g, %.17g], hi: [%.17g, %.17g, %.17g]}\n"
            "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9}\n"
            "  integrator: {type: velocity_verlet}\n"
            "  bed:\n    type: particle_list\n    particles:\n%s",
            lo, lo, lo, hi, hi, hi, particles.c_str());
        bool refused = false;
        try {
          auto b = gftest::build(yaml);
          b->sim->advance(1);
        } catch (const InputError& e) {
          refused = std::string(e.what()).find("start through wall") != std::string::npos;
          if (!refused) ADD_FAILURE() << e.what();
        }
        EXPECT_EQ(refused, excess > 1) << "r = " << r << ", lo = " << lo << ", overlap " << 0.1 * excess << " r";
      }
    }
}
