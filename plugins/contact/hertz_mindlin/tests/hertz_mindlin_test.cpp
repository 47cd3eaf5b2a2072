// hertz_mindlin against Hertz theory: the contact duration of a head-on
// impact, t = 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Hertz's impact theory, as in
// Johnson, Contact Mechanics, 1985, ch. 11), and the restitution its Tsuji
// damping gives. A plugin's
// own tests live in its folder (tests/*.cpp) and join the verification tests.
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

using gftest::fmt;

// The reference particle of the contact tests: glass, r = 55 um.
constexpr double kR = 55e-6, kRho = 2525;
const double kM = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

}  // namespace

namespace {
// Two glass spheres (E = 5 MPa, nu = 0.3) meet head-on at relative speed v;
// returns the time they overlapped and the restitution.
std::pair<double, double> hertz_impact(double v, double e, double dt) {
  auto b = gftest::build(fmt(
      "simulation: {time_step: %.17g, end_time: 1e-4}\n"
      "species: {glass: {density: 2525}}\n"
      "components:\n"
      "  contact: {type: hertz_mindlin, young_modulus: 5 MPa, poisson_ratio: 0.3, restitution: %.17g, friction: 0.3}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  p:\n    type: particle_list\n    particles:\n"
      "      - {species: glass, radius: 55 um, position: [-55.5 um, 0, 0], velocity: [%.17g, 0, 0]}\n"
      "      - {species: glass, radius: 55 um, position: [55.5 um, 0, 0], velocity: [%.17g, 0, 0]}\n",
      dt, e, v / 2, -v / 2));
  double touching = 0;
  const auto steps = b->sim->settings().steps;
  for (std::int64_t k = 0; k < steps; ++k) {
    b->sim->advance(1);
    const Vec3* x = b->sim->state().particles.position();
    if ((x[1] - x[0]).norm() < 2 * kR) touching += dt;
  }
  const Vec3* u = b->sim->state().particles.velocity();
  return {touching, -(u[0].x() - u[1].x()) / v};
}
}  // namespace

// Elastic Hertz impact: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5), E* = E / (2 (1 - nu^2)).
// Counting steps of overlap resolves t_c to dt = 1e-8 s (0.05%); allow 0.5%.
TEST(HertzMindlin, ContactDurationMatchesHertzTheory) {
  const double E = 5e6, nu = 0.3, es = E / (2 * (1 - nu * nu)), ms = kM / 2, rs = kR / 2;
  for (double v : {0.05, 0.2, 0.8}) {
    auto [t, e] = hertz_impact(v, 1.0, 1e-8);
    const double theory = 2.868 * std::pow(ms * ms / (rs * es * es * v), 0.2);
    EXPECT_NEAR(t / theory, 1.0, 5e-3) << "v = " << v;
    EXPECT_NEAR(e, 1.0, 1e-4);
  }
  // Hertz contacts are shorter at higher speed (t ~ v^-1/5), unlike the linear law.
  EXPECT_GT(hertz_impact(0.05, 1.0, 1e-8).first, 1.3 * hertz_impact(0.8, 1.0, 1e-8).first);
}

// The Tsuji damping makes e nearly independent of impact speed; its mapping
// from e is approximate for the nonlinear spring: within 3% here.
TEST(HertzMindlin, DampedRestitutionIsCloseToTheGivenValueAtAnySpeed) {
  for (double v : {0.05, 0.8}) EXPECT_NEAR(hertz_impact(v, 0.6, 1e-8).second, 0.6, 0.03 * 0.6) << "v = " << v;
}
