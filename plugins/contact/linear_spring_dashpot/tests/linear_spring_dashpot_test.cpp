// linear_spring_dashpot against analytic values, through the whole scenario
// path (and, through it, the shared contact loop's history over rebuilds and
// reorders). A plugin's own tests live in its folder and join the
// verification tests.
// Reference particle: glass, r = 55 um, m = 2525 (4/3) pi r^3 = 1.76e-9 kg,
// k_n = 20 N/m: binary collision time t_c = pi sqrt(m_eff / k_n) = 2.08e-5 s
// (SPEC §8). Time steps are t_c / 200 unless said otherwise.
#include <cmath>
#include <cstdarg>

#include <gtest/gtest.h>

#include "granflow/contact_loop.hpp"
#include "test_support.hpp"

using namespace granflow;

namespace {

using gftest::fmt;

constexpr double kR = 55e-6, kRho = 2525;
const double kM = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

// Two particles approaching head-on along x; returns the measured normal
// restitution -(v1 - v2)_after / (v1 - v2)_before.
double binary_restitution(double e, double dt = 1e-7) {
  auto b =
      gftest::build(fmt("simulation: {time_step: %.17g, end_time: 1e-4}\n"
                        "species: {glass: {density: 2525}}\n"
                        "components:\n"
                        "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: %.17g, friction: 0}\n"
                        "  integrator: {type: velocity_verlet}\n"
                        "  p:\n    type: particle_list\n    particles:\n"
                        "      - {species: glass, radius: 55 um, position: [-56 um, 0, 0], velocity: [0.05, 0, 0]}\n"
                        "      - {species: glass, radius: 55 um, position: [56 um, 0, 0], velocity: [-0.05, 0, 0]}\n",
                        dt, e));
  b->sim->advance(b->sim->settings().steps);
  const Vec3* v = b->sim->state().particles.velocity();
  return -(v[0].x() - v[1].x()) / 0.1;
}

double wall_restitution(double e, double dt = 1e-7) {
  auto b =
      gftest::build(fmt("simulation: {time_step: %.17g, end_time: 1e-4}\n"
                        "species: {glass: {density: 2525}}\n"
                        "components:\n"
                        "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 1 mm]}\n"
                        "  contact: {type: linear_spring_dashpot, stiffness: 1, restitution: 0.5,\n"
                        "            walls: [{walls: [z_lo], stiffness: 20, restitution: %.17g}]}\n"
                        "  integrator: {type: velocity_verlet}\n"
                        "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, 57 "
                        "um], velocity: [0, 0, -0.1]}]}\n",
                        dt, e));
  b->sim->advance(b->sim->settings().steps);
  return b->sim->state().particles.velocity()[0].z() / 0.1;
}

}  // namespace

// The model's restitution is exact in continuous time. Discretely, contact
// starts and ends within a step and velocity Verlet's dashpot sees the
// half-step velocity: errors of order dt/t_c (4.8e-3 binary, 3.4e-3 at the
// wall, at dt = 1e-7 s), measured up to 2.1e-3 and shrinking with dt. The
// tolerance is 3e-3; for e = 1 (no dashpot) energy conservation leaves 1e-4.
double restitution_tolerance(double e) { return e == 1.0 ? 1e-4 : 3e-3; }

TEST(LinearSpringDashpot, BinaryNormalRestitution) {
  for (double e : {0.2, 0.6, 0.97, 0.995, 1.0})
    EXPECT_NEAR(binary_restitution(e), e, restitution_tolerance(e)) << "e = " << e;
  // Four times smaller steps: within a quarter of the tolerance (first order).
  EXPECT_NEAR(binary_restitution(0.6, 2.5e-8), 0.6, 0.25 * restitution_tolerance(0.6));
}

TEST(LinearSpringDashpot, WallNormalRestitutionUsesThatWallsParameters) {
  for (double e : {0.2, 0.6, 0.97, 0.995, 1.0})
    EXPECT_NEAR(wall_restitution(e), e, restitution_tolerance(e)) << "e = " << e;
}

namespace {
struct Oblique {
  double tangential_ratio;  // contact-point tangential velocity after / before
  double slip_after;
};
// A sphere hits the floor obliquely without spin, friction high enough to stick.
Oblique oblique_wall(double mu, double b0, double vx) {
  auto b =
      gftest::build(fmt("simulation: {time_step: 1e-7, end_time: 1e-4}\n"
                        "species: {glass: {density: 2525}}\n"
                        "components:\n"
                        "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 1 mm]}\n"
                        "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.97, "
                        "tangential_restitution: %.17g, friction: %.17g}\n"
                        "  integrator: {type: velocity_verlet}\n"
                        "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, 57 "
                        "um], velocity: [%.17g, 0, -0.1]}]}\n",
                        b0, mu, vx));
  b->sim->advance(b->sim->settings().steps);
  const auto& P = b->sim->state().particles;
  const Vec3 vc = P.velocity()[0] - kR * P.angular_velocity()[0].cross(Vec3::UnitZ());
  return {vc.x() / vx, vc.x()};
}
}  // namespace

// With k_t from SPEC §2 the tangential and normal contact times match, so a
// sticking contact reverses the contact point's tangential velocity by b0.
TEST(LinearSpringDashpot, TangentialRestitutionOfAStickingObliqueImpact) {
  for (double b0 : {0.33, 0.6, 0.9}) {
    Oblique o = oblique_wall(10.0, b0, 0.02);
    EXPECT_NEAR(o.tangential_ratio, -b0, 0.01) << "b0 = " << b0;
  }
}

// A sliding impact: the tangential impulse is mu times the normal impulse,
// J_n = m (1 + e) v_n, so the centre's tangential speed drops by mu (1+e) v_n.
TEST(LinearSpringDashpot, SlidingImpactLosesMuTimesTheNormalImpulse) {
  auto b = gftest::build(
      "simulation: {time_step: 1e-7, end_time: 1e-4}\n"
      "species: {glass: {density: 2525}}\n"
      "components:\n"
      "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 1 mm]}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.97, tangential_restitution: 0.33, "
      "friction: 0.1}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, 57 um], velocity: [1.0, "
      "0, -0.1]}]}\n");
  b->sim->advance(b->sim->settings().steps);
  const auto& P = b->sim->state().particles;
  const double e = P.velocity()[0].z() / 0.1;
  EXPECT_NEAR(P.velocity()[0].x(), 1.0 - 0.1 * (1 + e) * 0.1, 2e-4);
  // and the friction spins it up: I dw = r J_t, J_t = m dv.
  EXPECT_NEAR(P.angular_velocity()[0].y(), (1.0 - P.velocity()[0].x()) * kM * kR / P.inertia()[0], 1e-6 * 1e3);
}

namespace {
// A sphere resting on the floor under gravity tilted by theta about y.
double incline_acceleration(double tan_theta, double* slip = nullptr) {
  const double th = std::atan(tan_theta), g = 9.81, T = 0.02;
  const double delta = kM * g * std::cos(th) / 20.0;  // resting overlap
  auto b = gftest::build(
      fmt("simulation: {time_step: 1e-6, end_time: %.17g}\n"
          "species: {glass: {density: 2525}}\n"
          "components:\n"
          "  gravity: {type: gravity, g: [%.17g, 0, %.17g]}\n"
          "  box: {type: box, lo: [-10 cm, -1 mm, 0], hi: [10 cm, 1 mm, 1 mm]}\n"
          "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.5, tangential_restitution: 0.5, "
          "friction: 0.1}\n"
          "  integrator: {type: velocity_verlet}\n"
          "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, %.17g]}]}\n",
          T, g * std::sin(th), -g * std::cos(th), kR - delta));
  b->sim->advance(b->sim->settings().steps);
  const auto& P = b->sim->state().particles;
  if (slip) *slip = P.velocity()[0].x() - kR * P.angular_velocity()[0].y();
  return 2 * P.position()[0].x() / (T * T);
}
}  // namespace

// A solid sphere on an incline rolls without slipping while tan(theta) <=
// (7/2) mu, with a = (5/7) g sin(theta); beyond it slides with
// a = g (sin(theta) - mu cos(theta)). mu = 0.1: onset at tan(theta) = 0.35.
TEST(LinearSpringDashpot, CoulombSlidingOnsetOnAnIncline) {
  const double g = 9.81;
  double slip = 0;
  const double th1 = std::atan(0.30);
  EXPECT_NEAR(incline_acceleration(0.30, &slip), 5.0 / 7.0 * g * std::sin(th1), 0.01 * g * std::sin(th1));
  EXPECT_LT(std::fabs(slip), 1e-3);  // rolls: contact point at rest (speed there ~0.04 m/s)
  const double th2 = std::atan(0.40);
  EXPECT_NEAR(incline_acceleration(0.40, &slip), g * (std::sin(th2) - 0.1 * std::cos(th2)), 0.01 * g * std::sin(th2));
  EXPECT_GT(slip, 1e-3);  // slides
}

namespace {
// Glass below, bronze above, thrown at each other (no initial overlaps).
std::string cloud(double e, double mu, double dt, double t_end, const std::string& extra, int count = 100) {
  return fmt(
      "simulation: {time_step: %.17g, end_time: %.17g, seed: 11}\n"
      "species: {glass: {density: 2525}, bronze: {density: 8900}}\n"
      "components:\n%s"
      "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: %.17g, tangential_restitution: 0.5, "
      "friction: %.17g}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  a: {type: lattice, species: glass, count: %d, radius: 55 um, region_min: [0.1 mm, 0.1 mm, 0.1 mm],\n"
      "      region_max: [0.9 mm, 0.9 mm, 0.45 mm], velocity: [0, 0, 0.1], velocity_spread: 0.1}\n"
      "  b: {type: lattice, species: bronze, count: %d, radius: 45 um, region_min: [0.1 mm, 0.1 mm, 0.55 mm],\n"
      "      region_max: [0.9 mm, 0.9 mm, 0.9 mm], velocity: [0, 0, -0.1], velocity_spread: 0.1}\n",
      dt, t_end, extra.c_str(), e, mu, count, count / 2);
}

double kinetic(State& s) {
  auto& P = s.particles;
  double k = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    k += 0.5 * P.mass_collision()[i] * P.velocity()[i].squaredNorm() +
         0.5 * P.inertia()[i] * P.angular_velocity()[i].squaredNorm();
  return k;
}
// Spring energy of all overlaps (pairs by brute force, and walls).
double elastic(State& s, double k) {
  auto& P = s.particles;
  double u = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    for (std::size_t j = i + 1; j < P.size(); ++j) {
      const double d = P.radius()[i] + P.radius()[j] - (P.position()[i] - P.position()[j]).norm();
      if (d > 0) u += 0.5 * k * d * d;
    }
    for (const auto& w : s.walls) {
      const double d = P.radius()[i] - (P.position()[i] - w.point).dot(w.normal);
      if (d > 0) u += 0.5 * k * d * d;
    }
  }
  return u;
}
}  // namespace

// e = 1 and mu = 0: no dissipation. Velocity Verlet keeps kinetic plus spring
// energy within O((w dt)^2) of the start and does not drift, over 10^5 steps.
TEST(LinearSpringDashpot, EnergyConservedOverHundredThousandStepsWhenElasticAndFrictionless) {
  auto b = gftest::build(cloud(1.0, 0.0, 5e-7, 0.05, "  box: {type: box, hi: [1 mm, 1 mm, 1 mm]}\n", 60));
  State& s = b->sim->state();
  b->sim->advance(0);
  const double e0 = kinetic(s) + elastic(s, 20);
  double worst = 0;
  std::int64_t steps = 0;
  for (int chunk = 0; chunk < 100; ++chunk) {
    b->sim->advance(1000);
    steps += 1000;
    worst = std::max(worst, std::fabs(kinetic(s) + elastic(s, 20) - e0) / e0);
  }
  EXPECT_EQ(steps, 100000);
  EXPECT_LT(worst, 2e-3);
  EXPECT_GT(s.neighbors.builds(), 10);  // the bed was really stirred
}

// Pair forces are equal and opposite: total linear momentum is conserved to
// round-off with dissipation, friction and rotation on (no walls, no gravity).
TEST(LinearSpringDashpot, MomentumConservedToRoundOff) {
  auto b = gftest::build(cloud(0.6, 0.5, 2e-7, 2e-3, ""));
  State& s = b->sim->state();
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      p += s.particles.mass_collision()[i] * s.particles.velocity()[i];
      scale += s.particles.mass_collision()[i] * s.particles.velocity()[i].norm();
    }
    return std::make_pair(p, scale);
  };
  b->sim->advance(0);
  auto [p0, scale] = momentum();
  const double k0 = kinetic(s);
  b->sim->advance(b->sim->settings().steps);
  auto [p1, unused] = momentum();
  EXPECT_LT((p1 - p0).norm(), 1e-13 * scale);
  EXPECT_LT(kinetic(s), 0.99 * k0);  // collisions did happen and dissipated
}

// The tangential spring is history: a contact that lasts across neighbour-list
// rebuilds must keep it. A tiny skin forces rebuilds during the contact (with
// max_out_of_skin 0: a pair touching only itself would otherwise keep its
// list); the outcome must match a run whose list is never rebuilt during it.
TEST(LinearSpringDashpot, HistorySurvivesNeighbourRebuilds) {
  auto run = [](double skin, std::int64_t* builds) {
    auto b = gftest::build(
        fmt("simulation: {time_step: 1e-7, end_time: 1e-4}\n"
            "species: {glass: {density: 2525}}\n"
            "components:\n"
            "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9, tangential_restitution: 0.4, "
            "friction: 5, skin: %.17g, max_out_of_skin: 0}\n"
            "  integrator: {type: velocity_verlet}\n"
            "  p:\n    type: particle_list\n    particles:\n"
            "      - {species: glass, radius: 55 um, position: [-56 um, -20 um, 0], velocity: [0.05, 0.05, 0]}\n"
            "      - {species: glass, radius: 55 um, position: [56 um, 20 um, 0], velocity: [-0.05, -0.05, 0]}\n",
            skin));
    b->sim->advance(b->sim->settings().steps);
    *builds = b->sim->state().neighbors.builds();
    return std::make_pair(b->sim->state().particles.velocity()[0], b->sim->state().particles.angular_velocity()[0]);
  };
  std::int64_t many = 0, few = 0;
  auto [v_small, w_small] = run(2e-8, &many);
  auto [v_large, w_large] = run(1e-4, &few);
  EXPECT_GT(many, 50);
  EXPECT_LE(few, 2);
  EXPECT_LT((v_small - v_large).norm(), 1e-12);
  EXPECT_LT((w_small - w_large).norm(), 1e-12 * 1e4);
  EXPECT_GT(w_large.norm(), 1.0);  // friction acted
}

// Reordering particles by cell at each rebuild (the default) moves them in
// memory but must not change the physics: followed by id, the particles end
// where they end without reordering (up to round-off of the summation order,
// which collisions amplify; over 1000 steps it stays below 1e-12 m here).
TEST(LinearSpringDashpot, ReorderingParticlesDoesNotChangeThePhysics) {
  auto run = [](bool sort) {
    std::string yaml = cloud(0.6, 0.5, 2e-7, 2e-4, "");
    yaml.replace(yaml.find("seed: 11}"), 9, std::string("seed: 11, sort_particles: ") + (sort ? "true}" : "false}"));
    auto b = gftest::build(yaml);
    b->sim->advance(b->sim->settings().steps);
    const auto& P = b->sim->state().particles;
    std::vector<Vec3> by_id(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) by_id[static_cast<std::size_t>(P.id()[i])] = P.position()[i];
    bool moved = false;
    for (std::size_t i = 0; i < P.size(); ++i) moved = moved || P.id()[i] != static_cast<std::int64_t>(i);
    return std::make_pair(by_id, moved);
  };
  auto [sorted, moved] = run(true);
  auto [plain, unmoved] = run(false);
  EXPECT_TRUE(moved);     // the reordering happened
  EXPECT_FALSE(unmoved);  // and is off when asked
  double worst = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) worst = std::max(worst, (sorted[i] - plain[i]).norm());
  EXPECT_LT(worst, 1e-12);
}
