// Integrators against analytic solutions, through the whole scenario path.
//  - free flight under gravity: x(t) = x0 + v0 t + g t^2 / 2.
//    Velocity Verlet is exact for constant acceleration (to round-off).
//    Symplectic Euler gives x_n = x0 + v0 t + g t^2/2 + g t dt/2 exactly, a
//    first-order error we check to round-off as well.
//  - harmonic oscillator (test plugin harmonic_spring):
//    x(t) = x0 cos(w t) + v0/w sin(w t), w = sqrt(k/m). Halving dt must cut the
//    position error at a fixed time by ~2x (symplectic Euler, first order) and
//    ~4x (velocity Verlet, second order).
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

constexpr double kG = 9.81;

std::string free_flight(const std::string& integrator, double dt, double t_end) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: %.17g, end_time: %.17g}\n"
                "species: {glass: {density: 2525 kg/m^3}, bronze: {density: 8900 kg/m^3}}\n"
                "components:\n"
                "  gravity: {type: gravity, g: [0, 0, -9.81]}\n"
                "  integrator: {type: %s}\n"
                "  thrown:\n"
                "    type: particle_list\n"
                "    particles:\n"
                "      - {species: glass, radius: 55 um, position: [0.1, 0.2, 0.3], velocity: [1.5, -0.5, 2.0]}\n"
                "      - {species: bronze, radius: 70 um, position: [0, 0, 0], velocity: [0, 0, 0]}\n",
                dt, t_end, integrator.c_str());
  return buf;
}

Vec3 parabola(const Vec3& x0, const Vec3& v0, double t) { return x0 + v0 * t + 0.5 * Vec3(0, 0, -kG) * t * t; }

}  // namespace

TEST(FreeFlight, VelocityVerletFollowsTheParabolaToRoundOff) {
  const double dt = 1e-3, T = 0.5;
  auto b = gftest::build(free_flight("velocity_verlet", dt, T));
  const auto steps = b->sim->settings().steps;
  ASSERT_EQ(steps, 500);
  b->sim->advance(steps);
  const auto& P = b->sim->state().particles;
  const Vec3 want = parabola({0.1, 0.2, 0.3}, {1.5, -0.5, 2.0}, T);
  EXPECT_LT((P.position()[0] - want).norm(), 1e-12) << P.position()[0].transpose();
  EXPECT_LT((P.velocity()[0] - Vec3(1.5, -0.5, 2.0 - kG * T)).norm(), 1e-12);
  // Species do not matter to gravity (same factor 1): the bronze falls the same.
  EXPECT_NEAR(P.position()[1].z(), -0.5 * kG * T * T, 1e-12);
}

TEST(FreeFlight, SymplecticEulerIsFirstOrderWithTheKnownError) {
  const double T = 0.5;
  double previous = 0;
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    auto b = gftest::build(free_flight("symplectic_euler", dt, T));
    b->sim->advance(b->sim->settings().steps);
    const Vec3 x = b->sim->state().particles.position()[0];
    const Vec3 exact = parabola({0.1, 0.2, 0.3}, {1.5, -0.5, 2.0}, T);
    const double err = x.z() - exact.z();
    // x_n - x(t_n) = g t dt / 2 with g = -9.81, exactly (round-off aside).
    EXPECT_NEAR(err, -0.5 * kG * T * dt, 1e-12) << "dt " << dt;
    EXPECT_NEAR(x.x(), exact.x(), 1e-12);  // no force in x: exact
    if (previous != 0) {
      EXPECT_NEAR(previous / err, 2.0, 1e-6);
    }
    previous = err;
  }
}

namespace {

// Oscillator: glass particle r = 1 mm (m = 2525 * 4/3 pi 1e-9 kg), k chosen
// for a period of 0.1 s; error measured at t = 0.225 s (2.25 periods).
// Why not a whole or half period: symplectic Euler's positions are those of
// velocity Verlet started with v0 shifted by a(x0) dt/2, so its first-order
// error is (a(x0) dt / 2w) sin(w t), which vanishes at multiples of half a
// period and would make the scheme look second order there.
double oscillator_error(const std::string& integrator, double dt) {
  const double r = 1e-3, m = 2525.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double w = 2 * M_PI / 0.1, k = m * w * w, T = 0.225;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: %.17g, end_time: %.17g}\n"
                "species: {glass: {density: 2525}}\n"
                "components:\n"
                "  spring: {type: harmonic_spring, stiffness: %.17g, anchor: [0, 0, 0]}\n"
                "  integrator: {type: %s}\n"
                "  p:\n"
                "    type: particle_list\n"
                "    particles: [{species: glass, radius: 1 mm, position: [0.01, 0, 0], velocity: [0, 0, 0.5]}]\n",
                dt, T, k, integrator.c_str());
  auto b = gftest::build(buf);
  b->sim->advance(b->sim->settings().steps);
  const Vec3 x = b->sim->state().particles.position()[0];
  const Vec3 exact(0.01 * std::cos(w * T), 0, 0.5 / w * std::sin(w * T));
  return (x - exact).norm();
}

}  // namespace

TEST(HarmonicOscillator, SymplecticEulerConvergesAtFirstOrder) {
  const double e1 = oscillator_error("symplectic_euler", 1e-4);
  const double e2 = oscillator_error("symplectic_euler", 5e-5);
  const double e3 = oscillator_error("symplectic_euler", 2.5e-5);
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);
  EXPECT_NEAR(e2 / e3, 2.0, 0.1);
  EXPECT_LT(e1, 1e-3 * 0.01 * 10);  // and the error is small in absolute terms
}

TEST(HarmonicOscillator, VelocityVerletConvergesAtSecondOrder) {
  const double e1 = oscillator_error("velocity_verlet", 1e-4);
  const double e2 = oscillator_error("velocity_verlet", 5e-5);
  const double e3 = oscillator_error("velocity_verlet", 2.5e-5);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2);
  EXPECT_NEAR(e2 / e3, 4.0, 0.2);
  EXPECT_LT(e1, 1e-6);
}

TEST(HarmonicOscillator, VelocityVerletKeepsEnergyBoundedOverManyPeriods) {
  // 200 periods at 100 steps per period: a symplectic scheme's energy error
  // stays bounded (O((w dt)^2) ~ 0.4%) instead of drifting.
  const double r = 1e-3, m = 2525.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double w = 2 * M_PI / 0.1, k = m * w * w;
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "simulation: {time_step: 1e-3, end_time: 20}\nspecies: {glass: {density: 2525}}\n"
      "components:\n  spring: {type: harmonic_spring, stiffness: %.17g}\n  integrator: {type: velocity_verlet}\n"
      "  p: {type: particle_list, particles: [{species: glass, radius: 1 mm, position: [0.01, 0, 0]}]}\n",
      k);
  auto b = gftest::build(buf);
  const double e0 = 0.5 * k * 0.01 * 0.01;
  double worst = 0;
  for (int chunk = 0; chunk < 200; ++chunk) {
    b->sim->advance(100);
    const auto& P = b->sim->state().particles;
    const double e = 0.5 * m * P.velocity()[0].squaredNorm() + 0.5 * k * P.position()[0].squaredNorm();
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst, 0.0);
}
