// walton_braun against the analytic solution of its hysteretic spring. For a
// head-on impact at approach speed v (effective mass m*, loading stiffness
// k_1, unloading k_2 = k_1 / e^2, omega_i = sqrt(k_i / m*)):
//     loading:    delta = (v / omega_1) sin(omega_1 t),   delta_max = v / omega_1
//     unloading:  about delta_0 = delta_max (1 - e^2) with amplitude e^2 delta_max,
//                 leaving at speed omega_2 e^2 delta_max = e v
//     then force-free until the overlap closes: (delta_0) / (e v) more,
// so the bodies overlap for pi / (2 omega_1) + pi / (2 omega_2) + (1 - e^2) / (e omega_1)
// and leave at e v whatever v is. The largest overlap is the law's memory
// (kMemory = 1): these tests also fail if the memory is lost over neighbour
// rebuilds or a checkpoint, or kept past the end of a contact.
#include <cmath>

#include <gtest/gtest.h>

#include "granflow/contact_loop.hpp"
#include "test_support.hpp"

using namespace granflow;

namespace {

using gftest::fmt;

constexpr double kR = 55e-6, kRho = 2525, kK1 = 20;
const double kM = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

// The overlap time predicted above.
double overlap_time(double m_eff, double e) {
  const double w1 = std::sqrt(kK1 / m_eff), w2 = w1 / e;
  return M_PI / (2 * w1) + M_PI / (2 * w2) + (1 - e * e) / (e * w1);
}

std::string pair_scene(double v, double e, double dt, const std::string& extra = "") {
  return fmt(
      "simulation: {time_step: %.17g, end_time: 1e-3}\n"
      "species: {glass: {density: 2525}}\n"
      "components:\n"
      "  contact: {type: walton_braun, loading_stiffness: %.17g, restitution: %.17g%s}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  p:\n    type: particle_list\n    particles:\n"
      "      - {species: glass, radius: 55 um, position: [-56 um, 0, 0], velocity: [%.17g, 0, 0]}\n"
      "      - {species: glass, radius: 55 um, position: [56 um, 0, 0], velocity: [%.17g, 0, 0]}\n",
      dt, kK1, e, extra.c_str(), v / 2, -v / 2);
}

struct Impact {
  double overlap_time = 0, restitution = 0;
};

// Steps until the pair has met and parted; the time they overlapped and the
// ratio of leaving to approach speed.
Impact run_pair_impact(gftest::Built& b, double v, double dt) {
  Impact out;
  bool met = false;
  for (int k = 0; k < 10'000'000; ++k) {
    b.sim->advance(1);
    const Vec3* x = b.sim->state().particles.position();
    const bool touching = (x[1] - x[0]).norm() < 2 * kR;
    if (touching) out.overlap_time += dt, met = true;
    if (met && !touching) break;
  }
  const Vec3* u = b.sim->state().particles.velocity();
  out.restitution = -(u[0].x() - u[1].x()) / v;
  return out;
}

}  // namespace

// e = sqrt(k_1 / k_2) at speeds 50 times apart, and the overlap time of the
// three phases. dt = 1e-8 s resolves the 2.6e-5 s overlap in 2600 steps:
// counting steps gives its time to one step (4e-4; allow 1e-3); velocity
// Verlet leaves e within 3e-7 here (the turn from the loading to the
// unloading line falls inside a step): allow 1e-5.
TEST(WaltonBraun, RestitutionIsTheSquareRootOfTheStiffnessRatioAtAnySpeed) {
  for (double e : {0.6, 0.9})
    for (double v : {0.02, 0.2, 1.0}) {
      auto b = gftest::build(pair_scene(v, e, 1e-8));
      const Impact hit = run_pair_impact(*b, v, 1e-8);
      EXPECT_NEAR(hit.restitution, e, 1e-5) << "e = " << e << ", v = " << v;
      EXPECT_NEAR(hit.overlap_time / overlap_time(kM / 2, e), 1.0, 1e-3) << "e = " << e << ", v = " << v;
    }
}

// The largest overlap is carried when the neighbour list is rebuilt in
// mid-contact (a 20 nm skin: rebuilt every few steps of a 0.2 m/s impact;
// max_out_of_skin 0, since a pair touching only itself would otherwise keep
// its list), so the impact ends as with a list that is never rebuilt.
TEST(WaltonBraun, TheLargestOverlapSurvivesNeighbourRebuilds) {
  auto thick = gftest::build(pair_scene(0.2, 0.6, 1e-8, ", skin: 20 um"));
  auto thin = gftest::build(pair_scene(0.2, 0.6, 1e-8, ", skin: 20 nm, max_out_of_skin: 0"));
  const Impact a = run_pair_impact(*thick, 0.2, 1e-8), b = run_pair_impact(*thin, 0.2, 1e-8);
  EXPECT_GT(thin->sim->state().neighbors.builds(), 50);
  EXPECT_LT(thick->sim->state().neighbors.builds(), 3);
  EXPECT_NEAR(b.restitution, a.restitution, 1e-12);
  EXPECT_NEAR(b.restitution, 0.6, 1e-5);
}

// A contact that ends drops its memory: the same pair thrown together again
// (at half the speed) loses energy as a fresh contact does. With the first
// contact's largest overlap kept, the second impact would stay on the elastic
// unloading line and leave at its approach speed (e = 1).
TEST(WaltonBraun, AContactThatEndsForgetsItsLargestOverlap) {
  auto b = gftest::build(pair_scene(0.2, 0.6, 1e-8));
  const Impact first = run_pair_impact(*b, 0.2, 1e-8);
  EXPECT_NEAR(first.restitution, 0.6, 1e-5);
  b->sim->advance(200);  // (apart)
  Vec3* u = b->sim->state().particles.velocity();
  u[0] = Vec3(0.05, 0, 0), u[1] = Vec3(-0.05, 0, 0);
  const Impact second = run_pair_impact(*b, 0.1, 1e-8);
  EXPECT_NEAR(second.restitution, 0.6, 1e-5);
}

// The same on a wall: a particle between two walls 0.5 mm apart, no gravity,
// hits x_lo, x_hi, x_lo, x_hi, each time leaving at e times its speed; the
// wall history holds the spring and the memory.
TEST(WaltonBraun, EachWallImpactLosesTheSameFraction) {
  const double e = 0.7, v = 0.5, dt = 2e-8;
  auto b = gftest::build(
      fmt("simulation: {time_step: %.17g, end_time: 1}\n"
          "species: {glass: {density: 2525}}\n"
          "components:\n"
          "  box: {type: box, lo: [0, 0, 0], hi: [0.5 mm, 0.5 mm, 0.5 mm]}\n"
          "  contact: {type: walton_braun, loading_stiffness: %.17g, restitution: %.17g}\n"
          "  integrator: {type: velocity_verlet}\n"
          "  p:\n    type: particle_list\n    particles:\n"
          "      - {species: glass, radius: 55 um, position: [250 um, 250 um, 250 um], velocity: [%.17g, 0, 0]}\n",
          dt, kK1, e, -v));
  double expected = v, last = -v;
  int hits = 0;
  for (int k = 0; k < 2'000'000 && hits < 4; ++k) {
    b->sim->advance(1);
    const double ux = b->sim->state().particles.velocity()[0].x();
    const double x = b->sim->state().particles.position()[0].x();
    const bool free = x > kR && x < 0.5e-3 - kR;
    if (free && (ux > 0) != (last > 0)) {  // a wall turned it
      ++hits;
      expected *= e;
      EXPECT_NEAR(std::fabs(ux) / expected, 1.0, 1e-5) << "hit " << hits;
      last = ux;
    }
  }
  EXPECT_EQ(hits, 4);
  EXPECT_EQ(b->sim->state().wall_history_width, kSpringWidth + 1);
}

// A run checkpointed in mid-contact (on the unloading line, the memory set)
// ends bit for bit like one straight through.
TEST(WaltonBraun, ACheckpointInMidContactKeepsTheMemory) {
  const std::string yaml = pair_scene(0.2, 0.6, 1e-8);
  gftest::TempDir dir;
  auto a = gftest::build(yaml);
  a->sim->advance(2500);  // (contact from about step 500 to 3000; the turn near 1540)
  const double* row = a->sim->state().contact_history.data();
  ASSERT_EQ(a->sim->state().contact_history.width(), kSpringWidth + 1);
  ASSERT_GT(row[kSpringWidth], 0.5 * 0.1 / std::sqrt(kK1 / (kM / 2)));  // delta_max = v / omega_1 is held
  const auto file = dir.path() / "c.h5";
  a->sim->write_checkpoint(file);
  a->sim->advance(2000);
  auto r = gftest::build(yaml);
  r->sim->restore(file);
  r->sim->advance(2000);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a->sim->state().particles.velocity()[i], r->sim->state().particles.velocity()[i]) << i;
    EXPECT_EQ(a->sim->state().particles.position()[i], r->sim->state().particles.position()[i]) << i;
  }
  EXPECT_NEAR(-a->sim->state().particles.velocity()[0].x() / 0.1, 0.6, 1e-5);
}
