// Which walls each particle touches. The contact driver scans the walls over
// tiles of 64 particles and skips a wall for a tile whose bounding box lies
// further from it than the tile's largest radius (contact_drivers.hpp); the
// skip must never drop a touch. Reference: the definition itself, particle i
// touches plane wall k when r_i > (x_i - p_k) . n_k, evaluated here for every
// particle and wall of a box filled at random (a third of the coordinates near a wall: about 100 touches per wall),
// on 1 and 2 threads (two blocks of particles).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;
using gftest::fmt;

namespace {

class WallTouch : public ::testing::TestWithParam<int> {};

TEST_P(WallTouch, EveryTouchTheDefinitionGivesIsFoundAndNoOther) {
  constexpr int kN = 5000;
  constexpr double kR = 50e-6, kL = 2e-3;
  std::mt19937_64 rng(7);
  // A third of the coordinates close to a wall (0.91 r to 1.5 r from it: the
  // scene refuses a start more than 10% of a radius through a wall), the
  // rest anywhere.
  std::uniform_real_distribution<double> anywhere(0.91 * kR, kL - 0.91 * kR), near(0.91 * kR, 1.5 * kR), u(0, 1);
  auto at = [&] {
    const double w = u(rng);
    return w < 1.0 / 6 ? near(rng) : w < 1.0 / 3 ? kL - near(rng) : anywhere(rng);
  };
  std::string particles;
  for (int k = 0; k < kN; ++k)
    particles +=
        fmt("      - {species: glass, radius: %.17g, position: [%.17g, %.17g, %.17g]}\n", kR, at(), at(), at());
  auto b =
      gftest::build(fmt("simulation: {time_step: 1e-7, end_time: 1e-7, threads: %d}\n"
                        "species: {glass: {density: 2525}}\n"
                        "components:\n"
                        "  box: {type: box, lo: [0, 0, 0], hi: [%.17g, %.17g, %.17g]}\n"
                        "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9, friction: 0.3}\n"
                        "  integrator: {type: velocity_verlet}\n"
                        "  p:\n    type: particle_list\n    particles:\n",
                        GetParam(), kL, kL, kL) +
                    particles);
  b->sim->advance(1);  // at rest and no force before the step: the contact stage saw these positions
  const State& st = b->sim->state();
  const ParticleArrays& p = st.particles;
  ASSERT_EQ(p.size(), std::size_t{kN});
  ASSERT_EQ(st.walls.size(), 6u);
  ASSERT_EQ(st.wall_contacts.size(), std::size_t{kN});
  std::vector<int> per_wall(st.walls.size(), 0);
  int mismatches = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t k = 0; k < st.walls.size(); ++k) {
      const Wall& w = st.walls[k];
      const double d = (p.position()[i] - w.point).dot(w.normal);
      if (std::abs(d - p.radius()[i]) < 1e-12) continue;  // at the edge to rounding: either answer
      const bool want = p.radius()[i] > d, got = (st.wall_contacts[i] >> k) & 1;
      per_wall[k] += want;
      if (want != got && ++mismatches <= 5)
        ADD_FAILURE() << "particle " << i << " at " << p.position()[i].transpose() << ", wall " << w.name
                      << ": touches " << want << ", the driver says " << got;
    }
  EXPECT_EQ(mismatches, 0);
  for (std::size_t k = 0; k < per_wall.size(); ++k)
    EXPECT_GT(per_wall[k], 50) << st.walls[k].name << ": too few touches for the test to mean anything";
}

INSTANTIATE_TEST_SUITE_P(Threads, WallTouch, ::testing::Values(1, 2));

}  // namespace
