#include <iterator>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "granflow/neighbors.hpp"

using namespace granflow;

namespace {
void random_particles(ParticleArrays& p, std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, box), rad(20e-6, 80e-6);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.position()[i] = Vec3(u(rng), u(rng), 0.3 * u(rng));
    p.radius()[i] = rad(rng);
  }
}
std::set<std::pair<std::uint32_t, std::uint32_t>> brute(const ParticleArrays& p, double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius()[i] + p.radius()[j] + skin;
      if ((p.position()[i] - p.position()[j]).squaredNorm() < cut * cut) s.insert({i, j});
    }
  return s;
}
}  // namespace

TEST(Neighbors, LinkedCellsFindExactlyThePairsWithinTheCutOffForPolydisperseRadii) {
  for (unsigned seed : {1u, 2u, 3u}) {
    ParticleArrays p;
    random_particles(p, 3000, 2e-3, seed);
    NeighborList nl;
    nl.request(20e-6);
    nl.build(p);
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (std::size_t k = 0; k < nl.size(); ++k) {
      EXPECT_LT(nl.first()[k], nl.second()[k]);
      got.insert({nl.first()[k], nl.second()[k]});
    }
    EXPECT_EQ(got.size(), nl.size());  // no duplicates
    EXPECT_EQ(got, brute(p, 20e-6));
    EXPECT_GT(nl.size(), 1000u);
  }
}

TEST(Neighbors, RebuildWhenAnyParticleMovedMoreThanHalfTheSkin) {
  ParticleArrays p;
  random_particles(p, 100, 1e-3, 4);
  NeighborList nl;
  nl.request(20e-6);
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p);
  EXPECT_FALSE(nl.needs_rebuild(p));
  p.position()[37].x() += 9.9e-6;
  EXPECT_FALSE(nl.needs_rebuild(p));
  p.position()[37].x() += 0.2e-6;
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p);
  p.resize(101);
  EXPECT_TRUE(nl.needs_rebuild(p));  // a particle was added
}

TEST(Neighbors, SparseCloudDoesNotExplodeTheCellGrid) {
  ParticleArrays p;
  p.resize(3);
  p.position()[0] = Vec3(0, 0, 0);
  p.position()[1] = Vec3(1e3, 1e3, 1e3);  // a particle flew far away
  p.position()[2] = Vec3(1e-4, 0, 0);
  for (int i = 0; i < 3; ++i) p.radius()[i] = 55e-6;
  NeighborList nl;
  nl.request(20e-6);
  nl.build(p);
  ASSERT_EQ(nl.size(), 1u);
  EXPECT_EQ(nl.second()[0], 2u);
}

// The blocks the threads own: contiguous particle ranges covering every
// particle, each pair in the block owning its first particle, and the same
// pairs whether or not the particles were sorted by cell first.
TEST(Neighbors, BlocksPartitionThePairsByFirstParticle) {
  for (int blocks : {1, 2, 3, 7}) {
    ParticleArrays p;
    random_particles(p, 6000, 2e-3, 9);
    NeighborList nl;
    nl.request(20e-6);
    nl.set_blocks(blocks);
    std::vector<std::uint32_t> applied;
    nl.sort_and_build(p, [&](const std::vector<std::uint32_t>& order) {
      applied = order;
      p.permute(order);
    });
    ASSERT_EQ(applied.size(), 6000u);
    const auto& bl = nl.blocks();
    ASSERT_EQ(bl.size(), static_cast<std::size_t>(blocks));
    EXPECT_EQ(bl.front().particle_begin, 0u);
    EXPECT_EQ(bl.back().particle_end, 6000u);
    EXPECT_EQ(bl.front().pair_begin, 0u);
    EXPECT_EQ(bl.back().pair_end, nl.size());
    for (std::size_t b = 0; b < bl.size(); ++b) {
      if (b > 0) {
        EXPECT_EQ(bl[b].particle_begin, bl[b - 1].particle_end);
        EXPECT_EQ(bl[b].pair_begin, bl[b - 1].pair_end);
      }
      for (std::size_t k = bl[b].pair_begin; k < bl[b].pair_end; ++k) {
        ASSERT_GE(nl.first()[k], bl[b].particle_begin);
        ASSERT_LT(nl.first()[k], bl[b].particle_end);
      }
    }
    for (std::size_t k = 1; k < nl.size(); ++k)  // grouped by i, j ascending within i
      ASSERT_TRUE(nl.first()[k - 1] < nl.first()[k] ||
                  (nl.first()[k - 1] == nl.first()[k] && nl.second()[k - 1] < nl.second()[k]));
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (std::size_t k = 0; k < nl.size(); ++k) got.insert({nl.first()[k], nl.second()[k]});
    EXPECT_EQ(got, brute(p, 20e-6)) << blocks << " blocks";
  }
}

// A blown-up run (a particle flung at 1e284 m/s, or a checkpoint's values)
// can put particles at infinity or NaN, or further apart than a double
// holds: the grid then takes that axis as one cell instead of casting inf or
// NaN to a cell count (undefined behaviour; in practice a cell count of
// -2^63 and a failed allocation). Found by tests/fuzz/particle_list_fuzzer.
TEST(Neighbors, PositionsNotFiniteOrFurtherApartThanADoubleHoldsStillBuild) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 x[] = {{0, 0, 0}, {90e-6, 0, 0}, {-1e308, 0, 0}, {1e308, 0, 0}, {nan, inf, 0}, {0, 0, -inf}};
  ParticleArrays p;
  p.resize(std::size(x));
  for (std::size_t i = 0; i < std::size(x); ++i) p.position()[i] = x[i], p.radius()[i] = 50e-6;
  NeighborList nl;
  nl.request(10e-6);
  nl.build(p);
  ASSERT_EQ(nl.size(), 1u);  // only the two that touch
  EXPECT_EQ(nl.first()[0], 0u);
  EXPECT_EQ(nl.second()[0], 1u);
  EXPECT_EQ(nl.spatial_order(p).size(), std::size(x));
}
