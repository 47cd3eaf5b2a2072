// The vibrating box against the analytic lift-off of a particle resting on a
// sinusoidally shaken floor z_f = A sin(w t): it stays on the floor while the
// floor's acceleration -A w^2 sin(w t) is above -g, and leaves when
// sin(w t) = 1 / Gamma, Gamma = A w^2 / g (a classic of the bouncing-ball
// problem, e.g. Luck and Mehta, Phys. Rev. E 48, 3988, 1993). For Gamma < 1 it
// never leaves. A stiff contact (k_n = 2000 N/m, contact time 3e-6 s) makes
// the particle follow the floor closely.
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

// Returns the phase w t (rad) at which the particle first loses contact, or
// a negative value if it never does within `cycles`.
double lift_off_phase(double gamma, double cycles) {
  const double f = 55, w = 2 * M_PI * f, g = 9.81, A = gamma * g / (w * w);
  const double r = 55e-6, m = 2525 * 4.0 / 3.0 * M_PI * r * r * r, k = 2000;
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: 2e-7, end_time: %.17g}\n"
                "species: {glass: {density: 2525}}\n"
                "components:\n"
                "  gravity: {type: gravity}\n"
                "  shaker: {type: vibrating_box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 20 mm], frequency: 55 Hz, "
                "gamma: %.17g}\n"
                "  contact: {type: linear_spring_dashpot, stiffness: %.17g, restitution: 0.3}\n"
                "  integrator: {type: velocity_verlet}\n"
                "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, %.17g], "
                "velocity: [0, 0, %.17g]}]}\n",
                cycles / f, gamma, k, r - m * g / k, A * w);
  auto b = gftest::build(buf);
  const auto steps = b->sim->settings().steps;
  for (std::int64_t s = 0; s < steps; ++s) {
    b->sim->advance(1);
    const State& st = b->sim->state();
    const double floor = st.walls[4].point.z();  // z_lo
    EXPECT_NEAR(floor, A * std::sin(w * b->sim->time()), 1e-12);
    if (st.particles.position()[0].z() - r > floor) return w * b->sim->time();
  }
  return -1;
}

}  // namespace

TEST(VibratingBox, ParticleLeavesTheFloorWhereTheFloorOutAcceleratesGravity) {
  for (double gamma : {1.5, 2.0, 4.0}) {
    const double expected = std::asin(1.0 / gamma);
    const double got = lift_off_phase(gamma, 1.0);
    // The gap opens as the cube of the time since lift-off, so it shows about
    // a microsecond late (measured 3e-4 rad); 2e-3 rad allows for that. Before the wall
    // velocity was taken at t_{n+1/2}, the dashpot glued the particle on for
    // 0.05-0.08 rad (this test caught it).
    EXPECT_NEAR(got, expected, 2e-3) << "Gamma = " << gamma;
    std::printf("Gamma %.1f: lift-off at phase %.4f rad, analytic %.4f\n", gamma, got, expected);
  }
}

TEST(VibratingBox, BelowGammaOneTheParticleStaysOnTheFloor) { EXPECT_LT(lift_off_phase(0.8, 2.0), 0.0); }
