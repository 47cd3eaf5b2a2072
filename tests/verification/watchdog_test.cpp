// The watchdog stops runs that went wrong and says why.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {
std::string failure(const std::string& yaml, std::int64_t steps) {
  auto b = gftest::build(yaml);
  try {
    b->sim->advance(steps);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}
const char* kHead =
    "species: {glass: {density: 2525}}\n"
    "components:\n"
    "  box: {type: box, lo: [-1 mm, -1 mm, -1 mm], hi: [1 mm, 1 mm, 1 mm]}\n"
    "  watchdog: {type: watchdog, every: 10}\n"
    "  integrator: {type: velocity_verlet}\n";
}  // namespace

TEST(Watchdog, StopsOnAnOverlapBeyondTheLimitNamingTheParticles) {
  // Two particles thrown together at 5 m/s with a soft spring: the overlap
  // reaches v sqrt(m_eff / k) = 5 * 6.6e-6 m = 0.6 of the radius.
  std::string e =
      failure(std::string("simulation: {time_step: 2e-8, end_time: 1e-4}\n") + kHead +
                  "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9}\n"
                  "  p:\n    type: particle_list\n    particles:\n"
                  "      - {species: glass, radius: 55 um, position: [-56 um, 0, 0], velocity: [2.5, 0, 0]}\n"
                  "      - {species: glass, radius: 55 um, position: [56 um, 0, 0], velocity: [-2.5, 0, 0]}\n",
              5000);
  EXPECT_NE(e.find("watchdog stopped the run at step "), std::string::npos) << e;
  EXPECT_NE(e.find("particles 0 and 1 overlap by 0.2"), std::string::npos) << e;
  EXPECT_NE(e.find("Likely cause: the contact stiffness is too low"), std::string::npos) << e;
}

TEST(Watchdog, StopsWhenEnergyAppearsWithoutASource) {
  // Velocity Verlet on a spring with w dt = 2.5 > 2 is unstable: the
  // amplitude grows 4x per step (eigenvalue -4), with no contact involved.
  const double r = 1e-3, m = 2525 * 4.0 / 3.0 * M_PI * r * r * r, dt = 1e-3, w = 2.5 / dt;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: %.17g, end_time: 1}\nspecies: {glass: {density: 2525}}\ncomponents:\n"
                "  spring: {type: harmonic_spring, stiffness: %.17g}\n  watchdog: {type: watchdog, every: 10}\n"
                "  integrator: {type: velocity_verlet}\n"
                "  p: {type: particle_list, particles: [{species: glass, radius: 1 mm, position: [0.01, 0, 0]}]}\n",
                dt, m * w * w);
  std::string e = failure(buf, 1000);
  EXPECT_NE(e.find("watchdog stopped the run at step 20"), std::string::npos) << e;
  EXPECT_NE(e.find("the kinetic energy grew"), std::string::npos) << e;
  EXPECT_NE(e.find("energy appearing without a source"), std::string::npos) << e;
}

TEST(Watchdog, StopsOnOverlapWhenTheTimeStepIsFarTooLarge) {
  // A time step of 3x the contact time (guard overridden): particles pass
  // into each other and into the walls.
  std::string e =
      failure(std::string("simulation: {time_step: 6e-5, end_time: 1, allow_large_time_step: true}\n") + kHead +
                  "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 1}\n"
                  "  cloud: {type: lattice, species: glass, count: 100, radius: 55 um, region_min: [-0.5 mm, -0.5 mm, "
                  "-0.5 mm],\n"
                  "          region_max: [0.5 mm, 0.5 mm, 0.5 mm], velocity_spread: 0.5}\n",
              20000);
  EXPECT_NE(e.find("watchdog stopped the run at step 10 "), std::string::npos) << e;
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;
}

TEST(Watchdog, QuietOnAHealthyRun) {
  EXPECT_EQ(failure(std::string("simulation: {time_step: 1e-6, end_time: 1e-2}\n") + kHead +
                        "  gravity: {type: gravity}\n"
                        "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.5, friction: 0.3}\n"
                        "  cloud: {type: lattice, species: glass, count: 100, radius: 55 um, region_min: [-0.5 mm, "
                        "-0.5 mm, -0.9 mm],\n"
                        "          region_max: [0.5 mm, 0.5 mm, 0.5 mm], velocity_spread: 0.05}\n",
                    10000),
            "");
}
