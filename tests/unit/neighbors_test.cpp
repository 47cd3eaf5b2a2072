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
