// Numerical stability at the extremes (issue 15 item 4): each case either
// runs stably with its energy bounded by what it started with (no source of
// energy in these scenes: a box at rest, gravity, contacts), or stops with
// an error that names the cause. Never a run that goes on producing garbage.
// The bound: the kinetic plus gravitational energy at the end (the springs'
// energy is >= 0, so leaving it out only lowers the end value) may not exceed
// the start's by more than 2% (symplectic Euler's energy error on elastic,
// frictionless contacts; dissipative cases end far lower). Measured end /
// start: e = 1, mu = 0: 0.99986; e = 0.995, mu = 0: 0.963; e = 0.2: 0.42 to
// 0.47; per-pair extremes: 0.47; k_n = 2e5: 0.991; half the stability
// limit, elastic: 1.013 (3.1% in the sanitizer build; allowed 10% there).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;
using gftest::fmt;

namespace {

constexpr double kG = 9.81;

// Kinetic (translation and rotation) plus gravitational energy, z from the floor.
double mechanical_energy(const State& st) {
  const auto& P = st.particles;
  double e = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e += 0.5 * P.mass_collision()[i] * P.velocity()[i].squaredNorm() +
         0.5 * P.inertia()[i] * P.angular_velocity()[i].squaredNorm() + P.mass_gravity()[i] * kG * P.position()[i].z();
    if (!std::isfinite(P.position()[i].z()) || !std::isfinite(P.velocity()[i].squaredNorm())) return NAN;
  }
  return e;
}

struct Outcome {
  std::string error;  // "" when the run went to its end
  double start = NAN, end = NAN;
};

Outcome run(const std::string& yaml, std::int64_t steps) {
  Outcome o;
  try {
    auto b = gftest::build(yaml);
    b->sim->setup_only();
    o.start = mechanical_energy(b->sim->state());
    b->sim->advance(steps);
    o.end = mechanical_energy(b->sim->state());
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

// 64 glass (and bronze) spheres on a lattice 1 um apart, the lowest layer
// 0.5 um above the floor of a 1 x 1 x 3 mm box, with sideways velocities of
// up to 2 cm/s: contacts form within the first microseconds, then the
// column settles under gravity (the springs loaded from the first steps).
std::string bed(const std::string& contact, double dt, const std::string& extra = "",
                const char* second_species = "glass") {
  std::string particles;
  const double a = 111e-6;
  for (int k = 0; k < 64; ++k) {
    const int ix = k % 4, iy = (k / 4) % 4, iz = k / 16;  // a 4 x 4 x 4 lattice
    const double x = 0.3e-3 + a * ix, y = 0.3e-3 + a * iy, z = 55.5e-6 + a * iz;
    particles += fmt("      - {species: %s, radius: 55 um, position: [%.17g, %.17g, %.17g], velocity: [%.3g, 0, 0]}\n",
                     k % 3 == 0 ? second_species : "glass", x, y, z, 0.01 * ((k % 5) - 2));
  }
  return fmt("simulation: {time_step: %.17g, end_time: 1}\n", dt) +
         "species: {glass: {density: 2525}, bronze: {density: 8900}}\n"
         "components:\n"
         "  gravity: {type: gravity}\n"
         "  box: {type: box, lo: [0, 0, 0], hi: [1 mm, 1 mm, 3 mm]}\n"
         "  integrator: {type: symplectic_euler}\n"
         "  contact: " +
         contact + "\n" + extra + "  p:\n    type: particle_list\n    particles:\n" + particles;
}

// Glass pair contact time at k_n: pi sqrt(m_eff / k_n), m_eff = m / 2.
double glass_contact_time(double kn) {
  const double m = 2525 * 4.0 / 3.0 * M_PI * std::pow(55e-6, 3);
  return M_PI * std::sqrt(0.5 * m / kn);
}

void expect_bounded(const Outcome& o, const std::string& what, bool dissipative, double allowed = 1.02) {
  ASSERT_EQ(o.error, "") << what;
  ASSERT_TRUE(std::isfinite(o.end)) << what;
  EXPECT_LE(o.end, allowed * o.start) << what;
  if (dissipative) {
    EXPECT_LT(o.end, o.start) << what;
  }
}

}  // namespace

TEST(Extremes, RestitutionAndFrictionAcrossTheirRange) {
  for (double e : {0.2, 0.995, 1.0})
    for (double mu : {0.0, 0.4, 1.0}) {
      const std::string contact =
          fmt("{type: linear_spring_dashpot, stiffness: 20, restitution: %.17g, friction: %.17g}", e, mu);
      expect_bounded(run(bed(contact, glass_contact_time(20) / 20), 30000), contact, e < 1 || mu > 0);
    }
  // e = 0 is no spring-dashpot (infinite damping): refused, saying what is allowed.
  const Outcome zero = run(bed("{type: linear_spring_dashpot, stiffness: 20, restitution: 0}", 1e-6), 1);
  EXPECT_NE(zero.error.find("parameter 'restitution'"), std::string::npos) << zero.error;
  EXPECT_NE(zero.error.find("allowed: (0, 1]"), std::string::npos) << zero.error;
}

TEST(Extremes, PerPairValuesOrdersOfMagnitudeApart) {
  // Bronze-bronze 1000x stiffer than glass-glass, friction 0 against 1,
  // restitution 0.2 against 0.995, glass at 1000 kg/m^3 (density ratio 8.9):
  // the guard takes the stiffest, lightest pair's contact time.
  const std::string contact =
      "{type: linear_spring_dashpot, stiffness: 20, restitution: 0.995, friction: 0,\n"
      "            pairs: [{species: [bronze, bronze], stiffness: 2e4, restitution: 0.2, friction: 1},\n"
      "                    {species: [bronze, glass], stiffness: 200, restitution: 0.6, friction: 0.4}]}";
  // (the guard's limit is 0.25 x 1.24e-6 s, the bronze-bronze contact)
  std::string scene = bed(contact, 2.5e-7, "", "bronze");
  scene.replace(scene.find("glass: {density: 2525}"), 22, "glass: {density: 1000}");
  expect_bounded(run(scene, 100000), "per-pair values", true);
}

TEST(Extremes, StiffnessFrom20To2e5WithTheStepScaled) {
  for (double kn : {20.0, 2e3, 2e5}) {
    const std::string contact =
        fmt("{type: linear_spring_dashpot, stiffness: %.17g, restitution: 0.9, friction: 0.4}", kn);
    expect_bounded(run(bed(contact, glass_contact_time(kn) / 20), 20000), contact, true);
  }
}

// The explicit integrators are stable for a spring while w dt < 2, i.e.
// dt < (2 / pi) t_c = 0.64 t_c for an undamped contact; the guard allows
// 0.25 t_c. At half the stability limit the guard refuses, and with
// allow_large_time_step the run is stable (with a large restitution error);
// at the limit and at twice it the guard refuses, and allowed anyway, the
// watchdog stops it.
TEST(Extremes, StepsAroundTheStabilityLimit) {
  const std::string contact = "{type: linear_spring_dashpot, stiffness: 20, restitution: 1, friction: 0}";
  const double limit = 2.0 / M_PI * glass_contact_time(20);
  for (double f : {0.5, 2.0}) {
    const Outcome refused = run(bed(contact, f * limit), 10);
    EXPECT_NE(refused.error.find("exceeds the limit"), std::string::npos) << f << ": " << refused.error;
    EXPECT_NE(refused.error.find("contact time"), std::string::npos) << refused.error;
    EXPECT_NE(refused.error.find("stiffness = 20"), std::string::npos) << refused.error;
  }
  const std::string allowed = "  watchdog: {type: watchdog, every: 10}\n";
  auto allow = [&](double f) {
    std::string s = bed(contact, f * limit, allowed);
    s.replace(s.find("end_time: 1}"), 12, "end_time: 1, allow_large_time_step: true}");
    return run(s, 20000);
  };
  // (symplectic Euler at w dt = 1 keeps a shadow energy that differs from the
  // true one by a fraction of the vibrations' energy: bounded, not small;
  // measured 1.3% with -O2 and 3.1% in the sanitizer build's -O1 arithmetic)
  expect_bounded(allow(0.5), "0.5 x the stability limit", false, 1.10);
  // At the limit itself (w dt = 2, marginal for a lone spring; a column's
  // stiffest modes, several contacts in series, are above it): stopped by
  // the watchdog (measured: at step 400, an overlap).
  const Outcome edge = allow(1.0);
  EXPECT_NE(edge.error.find("watchdog stopped the run"), std::string::npos) << edge.error;
  const Outcome unstable = allow(2.0);
  EXPECT_NE(unstable.error.find("watchdog stopped the run"), std::string::npos) << unstable.error;
}

TEST(Extremes, OneParticleNoParticlesAndOverlappingStarts) {
  const std::string contact = "{type: linear_spring_dashpot, stiffness: 20, restitution: 0.9, friction: 0.4}";
  const std::string head = fmt("simulation: {time_step: %.17g, end_time: 1}\n", glass_contact_time(20) / 20) +
                           "species: {glass: {density: 2525}}\ncomponents:\n  gravity: {type: gravity}\n"
                           "  box: {type: box, lo: [0, 0, 0], hi: [1 mm, 1 mm, 3 mm]}\n"
                           "  integrator: {type: symplectic_euler}\n  contact: " +
                           contact + "\n";
  // One particle: falls, bounces, loses energy.
  expect_bounded(run(head + "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 "
                            "mm, 0.5 mm, 1 mm]}]}\n",
                     20000),
                 "one particle", true);
  // No particles at all: the steps run on nothing.
  const Outcome none = run(head, 1000);
  EXPECT_EQ(none.error, "");
  EXPECT_EQ(none.end, 0);
  // Two particles started 40% of a radius into each other: resolved, not
  // refused. They are pushed apart by the spring, at most with the spring's
  // energy k delta^2 / 2 on top of the start's.
  const double delta = 0.4 * 55e-6;
  Outcome apart = run(head + fmt("  p:\n    type: particle_list\n    particles:\n"
                                 "      - {species: glass, radius: 55 um, position: [%.17g, 0.5 mm, 1 mm]}\n"
                                 "      - {species: glass, radius: 55 um, position: [%.17g, 0.5 mm, 1 mm]}\n",
                                 0.5e-3 - 55e-6 + 0.5 * delta, 0.5e-3 + 55e-6 - 0.5 * delta),
                      20000);
  ASSERT_EQ(apart.error, "");
  EXPECT_LE(apart.end, apart.start + 0.5 * 20 * delta * delta);
}

TEST(Extremes, ZeroGravityInAShakenBox) {
  // No gravity, the box shaken at 55 Hz, Gamma 11 (as scenarios/paper/zero_gravity_55Hz_G11.yaml): the walls
  // feed energy in, so the bound is the walls' speed: no particle much faster
  // than a few times the box's peak velocity A w = 0.31 m/s. (A wall impact
  // adds at most 2 A w, and a particle may meet the floor and the lid in
  // turn: correct runs reach 3.0 A w, 0.932 m/s in the sanitizer build of
  // 3b11a7c; a blow-up reaches many times that.)
  std::string scene = bed("{type: linear_spring_dashpot, stiffness: 20, restitution: 0.97, friction: 0.1}",
                          glass_contact_time(20) / 20);
  scene.replace(scene.find("  gravity: {type: gravity}\n"), 27, "");
  scene.replace(scene.find("  box: {type: box, lo: [0, 0, 0], hi: [1 mm, 1 mm, 3 mm]}"), 57,
                "  box: {type: vibrating_box, hi: [1 mm, 1 mm, 3 mm], frequency: 55 Hz, gamma: 11}");
  auto b = gftest::build(scene);
  b->sim->advance(40000);
  const auto& P = b->sim->state().particles;
  double vmax = 0;
  for (std::size_t i = 0; i < P.size(); ++i) vmax = std::max(vmax, P.velocity()[i].norm());
  EXPECT_TRUE(std::isfinite(vmax));
  EXPECT_LT(vmax, 4 * 0.31);
  EXPECT_GT(vmax, 0.01);  // (the box did shake them)
}
