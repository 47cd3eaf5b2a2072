#include <cmath>
#include <iostream>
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
// Site i of a 10 x 10 x 10 lattice of pitch a (x fastest).
Vec3 lattice_site(std::size_t i, double a) {
  const std::size_t ix = i % 10, iy = (i / 10) % 10, iz = i / 100;
  return a * Vec3(double(ix), double(iy), double(iz));
}
// 10 x 10 x 10 particles of radius R, a apart.
void lattice(ParticleArrays& p, double a, double R) {
  p.resize(1000);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position()[i] = lattice_site(i, a);
    p.radius()[i] = R;
  }
}
// The list's pairs as a set.
std::set<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const NeighborList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::size_t k = 0; k < nl.size(); ++k) s.insert({nl.first()[k], nl.second()[k]});
  return s;
}
// The touching pairs (closer than r_i + r_j) the list lacks, and how many touch.
std::pair<std::size_t, std::size_t> missing_touching_pairs(const NeighborList& nl, const ParticleArrays& p) {
  const auto listed = listed_pairs(nl);
  const auto touching = brute(p, 0);
  std::size_t missing = 0;
  for (const auto& pair : touching) missing += listed.count(pair) == 0;
  return {missing, touching.size()};
}
// Whether the list is in (i, j) order (grouped by i, j ascending); `bad` is
// the first pair out of order.
bool in_pair_order(const NeighborList& nl, std::size_t& bad) {
  for (std::size_t k = 1; k < nl.size(); ++k)
    if (!(nl.first()[k - 1] < nl.first()[k] ||
          (nl.first()[k - 1] == nl.first()[k] && nl.second()[k - 1] < nl.second()[k]))) {
      bad = k;
      return false;
    }
  return true;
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

// The cells are numbered with the axis of most cells outermost: a box long
// in x, in y or in z, sorted by cell or not, gives exactly the pairs within
// the cut-off, each once, in (i, j) order.
TEST(Neighbors, BoxesLongAlongEachAxisFindExactlyThePairsInOrder) {
  for (int axis = 0; axis < 3; ++axis)
    for (bool sort_first : {false, true}) {
      ParticleArrays p;
      std::mt19937_64 rng(static_cast<unsigned>(40 + axis));
      std::uniform_real_distribution<double> u(0, 1), rad(20e-6, 80e-6);
      p.resize(2500);
      for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 x(0.5e-3 * u(rng), 0.5e-3 * u(rng), 0.5e-3 * u(rng));
        x[axis] *= 10;  // 5 mm along the long axis
        p.position()[i] = x;
        p.radius()[i] = rad(rng);
      }
      NeighborList nl;
      nl.request(20e-6);
      nl.set_blocks(3);
      if (sort_first)
        nl.sort_and_build(p, [&](const std::vector<std::uint32_t>& order) { p.permute(order); });
      else
        nl.build(p);
      std::size_t bad = 0;
      ASSERT_TRUE(in_pair_order(nl, bad)) << "axis " << axis << ", sorted " << sort_first << ", pair " << bad;
      const auto got = listed_pairs(nl);
      EXPECT_EQ(got.size(), nl.size());
      EXPECT_EQ(got, brute(p, 20e-6)) << "axis " << axis << ", sorted " << sort_first;
      EXPECT_GT(nl.size(), 3000u);
    }
}

TEST(Neighbors, RebuildWhenTwoParticlesCouldHaveClosedTheSkin) {
  ParticleArrays p;
  random_particles(p, 100, 1e-3, 4);
  NeighborList nl;
  nl.request(20e-6);
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p);
  EXPECT_FALSE(nl.needs_rebuild(p));
  // One particle alone may move up to the whole skin: every other stayed, so
  // no pair's distance changed by more than the skin.
  p.position()[37].x() += 19.9e-6;
  EXPECT_FALSE(nl.needs_rebuild(p));
  EXPECT_EQ(nl.kept_by_check(), 0);  // the displacements still fit one ball
  // Two moving apart along x by more than the skin between them: a missing
  // pair of theirs could have closed its gap, so the two are checked (this
  // sparse cloud has no contact to find).
  p.position()[37].x() -= 9.9e-6;  // +10.0 um
  p.position()[12].x() -= 9.9e-6;
  EXPECT_FALSE(nl.needs_rebuild(p));  // 19.9 um apart in displacement
  EXPECT_EQ(nl.kept_by_check(), 0);
  p.position()[12].x() -= 0.2e-6;
  EXPECT_FALSE(nl.needs_rebuild(p));  // 20.1 um: out of the ball, but they touch nothing
  EXPECT_EQ(nl.kept_by_check(), 1);
  nl.build(p);
  p.resize(101);
  EXPECT_TRUE(nl.needs_rebuild(p));  // a particle was added
}

TEST(Neighbors, AParticleOutOfItsSkinKeepsTheListUntilItTouchesOneItIsNotListedWith) {
  // A row of particles 2R + 1.5 skins apart (no pair listed: the cut-off is
  // 2R + skin), and the whole row carried 3 mm by the floor. Particle 2 is
  // kicked towards particle 3 beyond its skin: the list holds while the gap
  // is open and is due the step they touch.
  const double skin = 20e-6, R = 50e-6, a = 2 * R + 1.5 * skin;
  ParticleArrays p;
  p.resize(6);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position()[i] = Vec3(a * double(i), 0, 0);
    p.radius()[i] = R;
  }
  NeighborList nl;
  nl.request(skin);
  nl.limit_out_of_skin(NeighborList::kDefaultMaxOutOfSkin);  // as given by a scene (6 particles would allow 0)
  nl.build(p);
  ASSERT_EQ(nl.size(), 0u);
  const Vec3 carried(0, 0, 3e-3);
  for (std::size_t i = 0; i < p.size(); ++i) p.position()[i] += carried;
  const Vec3 x2 = p.position()[2];
  p.position()[2] = x2 + Vec3(15e-6, 0, 0);  // still one ball: around 7.5 um
  EXPECT_FALSE(nl.needs_rebuild(p));
  EXPECT_EQ(nl.kept_by_check(), 0);
  p.position()[2] = x2 + Vec3(29.9e-6, 0, 0);  // a gap of 0.1 um to particle 3
  EXPECT_FALSE(nl.needs_rebuild(p));
  EXPECT_EQ(nl.kept_by_check(), 1);
  p.position()[2] = x2 + Vec3(30.1e-6, 0, 0);  // touching, not listed
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p);
  ASSERT_EQ(nl.size(), 1u);  // (2, 3)
  // Pressed further into particle 3, which it is listed with: kept.
  p.position()[2] += Vec3(15e-6, 0, 0);
  EXPECT_FALSE(nl.needs_rebuild(p));
  // Particles 0 and 1, both out of their skins, closing the gap between
  // them from both sides: due when they touch.
  const Vec3 x0 = p.position()[0], x1 = p.position()[1];
  p.position()[0] = x0 + Vec3(14.9e-6, 0, 0), p.position()[1] = x1 - Vec3(14.9e-6, 0, 0);
  EXPECT_FALSE(nl.needs_rebuild(p));
  p.position()[0] = x0 + Vec3(15.1e-6, 0, 0), p.position()[1] = x1 - Vec3(15.1e-6, 0, 0);
  EXPECT_TRUE(nl.needs_rebuild(p));
}

TEST(Neighbors, MoreThanAFewParticlesOutOfTheirSkinsRebuild) {
  // A sparse lattice (no contact anywhere): max_out_of_skin particles out of
  // their skins (up and down, so that no ball holds the displacements) are
  // checked and the list kept; one more and it is rebuilt.
  const double skin = 20e-6, R = 50e-6, a = 4 * R;
  ParticleArrays p;
  lattice(p, a, R);
  NeighborList nl;
  nl.request(skin);
  nl.build(p);
  const std::size_t k = NeighborList::kDefaultMaxOutOfSkin;
  for (std::size_t i = 0; i < k; ++i) p.position()[7 * i].z() += (i % 2 ? 0.8 : -0.8) * skin;
  EXPECT_FALSE(nl.needs_rebuild(p));
  EXPECT_EQ(nl.kept_by_check(), 1);
  p.position()[7 * k].z() += 0.8 * skin;
  EXPECT_TRUE(nl.needs_rebuild(p));
  // A contact law may ask for more than the default: those k + 1 are kept.
  // (A limit above the default used to be ignored: the smallest request won
  // against the default itself.)
  NeighborList wide;
  wide.request(skin);
  wide.limit_out_of_skin(k + 1);
  EXPECT_EQ(wide.max_out_of_skin(p.size()), k + 1);
  for (std::size_t i = 0; i <= k; ++i) p.position()[7 * i].z() -= (i % 2 || i == k ? 0.8 : -0.8) * skin;
  wide.build(p);
  for (std::size_t i = 0; i <= k; ++i) p.position()[7 * i].z() += (i % 2 || i == k ? 0.8 : -0.8) * skin;
  EXPECT_FALSE(wide.needs_rebuild(p));
  p.position()[7 * (k + 1)].z() += 0.8 * skin;
  EXPECT_TRUE(wide.needs_rebuild(p));
  p.position()[7 * (k + 1)].z() -= 0.8 * skin;
  // A limit of 0: the classic rule, due as soon as one is out.
  NeighborList classic;
  classic.request(skin);
  classic.limit_out_of_skin(0);
  p.position()[7 * k].z() -= 0.8 * skin;
  for (std::size_t i = 0; i < k; ++i) p.position()[7 * i].z() -= (i % 2 ? 0.8 : -0.8) * skin;
  classic.build(p);
  p.position()[0].z() += 0.6 * skin, p.position()[7].z() -= 0.6 * skin;
  EXPECT_TRUE(classic.needs_rebuild(p));
}

// Without a request (the scene gives no max_out_of_skin) a scene of fewer
// than 512 particles keeps its list for an eighth of them out, not 64: in a
// box of 64 particles, 64 out cost 1.8x the run time of 8 (each checked
// against nearly every other at every step; docs/performance.md). A value
// the scene gives is taken as it is.
TEST(Neighbors, WithoutARequestASmallSceneKeepsItsListForAnEighthOfItsParticlesOut) {
  NeighborList defaults;
  EXPECT_EQ(defaults.max_out_of_skin(40), 5u);
  EXPECT_EQ(defaults.max_out_of_skin(512), NeighborList::kDefaultMaxOutOfSkin);
  EXPECT_EQ(defaults.max_out_of_skin(30000), NeighborList::kDefaultMaxOutOfSkin);
  NeighborList given;
  given.limit_out_of_skin(64);
  EXPECT_EQ(given.max_out_of_skin(40), 64u);

  const double skin = 20e-6, R = 50e-6, a = 4 * R;  // 40 particles apart, no contact
  ParticleArrays p;
  p.resize(40);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t row = i / 4, column = i % 4;
    p.position()[i] = a * Vec3(double(column), double(row), 0);
    p.radius()[i] = R;
  }
  NeighborList nl;
  nl.request(skin);
  nl.build(p);
  for (std::size_t i = 0; i < 5; ++i) p.position()[7 * i].z() += (i % 2 ? 0.8 : -0.8) * skin;
  EXPECT_FALSE(nl.needs_rebuild(p));  // 5 out: kept
  p.position()[std::size_t{7} * 5].z() += 0.8 * skin;
  EXPECT_TRUE(nl.needs_rebuild(p));  // 6 out: rebuilt
}

TEST(Neighbors, TwoParticlesFarFromWhereTheyWereBuiltAreCheckedAgainstEachOther) {
  // Two particles from opposite corners of a sparse lattice fly to meet
  // above it: neither is near the other's build position, so only the check
  // of the particles out of their skins among themselves can see them touch.
  const double skin = 20e-6, R = 50e-6, a = 4 * R;
  ParticleArrays p;
  lattice(p, a, R);
  NeighborList nl;
  nl.request(skin);
  nl.build(p);
  const Vec3 meet = a * Vec3(4.5, 4.5, 11);
  p.position()[0] = meet - Vec3(R + 0.1e-6, 0, 0);
  p.position()[99] = meet + Vec3(R + 0.1e-6, 0, 0);  // a gap of 0.2 um
  EXPECT_FALSE(nl.needs_rebuild(p));
  p.position()[99] = meet + Vec3(R - 0.2e-6, 0, 0);  // touching
  EXPECT_TRUE(nl.needs_rebuild(p));
}

TEST(Neighbors, AWholeBedMovingTogetherKeepsItsList) {
  // The bed riding on the vibrating floor: every particle moved by the same
  // 3 mm (150 skins), so no distance changed and the list is still exact.
  ParticleArrays p;
  random_particles(p, 2000, 2e-3, 5);
  NeighborList nl;
  nl.request(20e-6);
  nl.build(p);
  const auto built = brute(p, 20e-6);
  for (std::size_t i = 0; i < p.size(); ++i) p.position()[i] += Vec3(0.4e-3, -0.1e-3, 3e-3);
  EXPECT_FALSE(nl.needs_rebuild(p));
  EXPECT_EQ(brute(p, 20e-6), built);
}

TEST(Neighbors, WhileNoRebuildIsAskedForEveryTouchingPairIsInTheList) {
  // A drift, a compression and a random jitter a step, the list rebuilt only
  // when needs_rebuild says so: at every step each pair that touches
  // (closer than r_i + r_j) must be in the list. Far fewer rebuilds than the
  // rule "any particle moved skin/2" would make.
  ParticleArrays p;
  random_particles(p, 1500, 1.5e-3, 6);
  for (std::size_t i = 0; i < p.size(); ++i) p.radius()[i] *= 0.5;  // room to move
  NeighborList nl;
  nl.request(20e-6);
  nl.build(p);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> jitter(0, 0.4e-6);
  std::vector<Vec3> at_build(p.position(), p.position() + p.size());
  int rebuilds = 0, classic = 0;
  for (int step = 0; step < 400; ++step) {
    const double squeeze = 1 - 4e-4 * std::sin(0.05 * step);
    for (std::size_t i = 0; i < p.size(); ++i) {
      Vec3& x = p.position()[i];
      x = Vec3(x.x(), x.y(), x.z() * squeeze) + Vec3(0.3e-6, 0, -1.2e-6) + Vec3(jitter(rng), jitter(rng), jitter(rng));
    }
    // The classic rule, followed on its own: it would rebuild (and restart
    // its count) when some particle moved 10 um from its last build.
    bool moved_half = false;
    for (std::size_t i = 0; i < p.size(); ++i) moved_half |= (p.position()[i] - at_build[i]).norm() > 10e-6;
    if (moved_half) {
      ++classic;
      at_build.assign(p.position(), p.position() + p.size());
    }
    if (nl.needs_rebuild(p)) {
      nl.build(p);
      ++rebuilds;
      continue;
    }
    ASSERT_EQ(missing_touching_pairs(nl, p).first, 0u) << "step " << step;
  }
  std::cout << "rebuilds " << rebuilds << ", the classic rule " << classic << "\n";
  EXPECT_GT(rebuilds, 3);  // the jitter and the squeeze do use up the skin
  EXPECT_LT(rebuilds * 3, classic);
}

TEST(Neighbors, ALatticeJustOutsideTheCutOffNeverMissesAContact) {
  // Neighbours 1.02 skins beyond the cut-off, shaken by a random walk of
  // 1 um a step per axis on top of a common drift: many pairs come within
  // touching distance soon after a rebuild would be due. At every step
  // without a rebuild, every touching pair must be in the list (a rule that
  // allowed twice the displacement misses some within a few steps).
  const double skin = 20e-6, R = 50e-6, a = 2 * R + 1.02 * skin;
  ParticleArrays p;
  lattice(p, a, R);
  NeighborList nl;
  nl.request(skin);
  nl.build(p);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> jitter(0, 1e-6);
  int rebuilds = 0;
  std::size_t touching = 0;
  for (int step = 0; step < 300; ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) p.position()[i] += Vec3(jitter(rng), jitter(rng), jitter(rng) - 2e-6);
    if (nl.needs_rebuild(p)) {
      nl.build(p);
      ++rebuilds;
      continue;
    }
    const auto [missing, touch] = missing_touching_pairs(nl, p);
    ASSERT_EQ(missing, 0u) << "step " << step;
    touching += touch;
  }
  EXPECT_GT(rebuilds, 10);
  EXPECT_GT(touching, 0u);  // the test did see contacts form between rebuilds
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

namespace {
// Pairs within each pair's own cut-off r_i + r_j + h_i + h_j, the half-skins
// the list chose at its build.
std::set<std::pair<std::uint32_t, std::uint32_t>> brute_adaptive(const ParticleArrays& p, const NeighborList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  const auto& h = nl.half_skins();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius()[i] + p.radius()[j] + h[i] + h[j];
      if ((p.position()[i] - p.position()[j]).squaredNorm() < cut * cut) s.insert({i, j});
    }
  return s;
}
// A dense random bed at rest with one particle in ten moving at 0.2 to 2 m/s.
void with_fast_tenth(ParticleArrays& p, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), speed(0.2, 2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity()[i] = Vec3(u(rng), u(rng), u(rng)) * 1e-3;
    if (i % 10 == 3) p.velocity()[i] = Vec3(u(rng), u(rng), u(rng)).normalized() * speed(rng);
  }
}
}  // namespace

// Adaptive skins: a fast particle's half-skin is its speed relative to the
// mean times the lifetime, capped at growth x skin/2; the slow ones keep
// skin/2. The list holds exactly the pairs within r_i + r_j + h_i + h_j,
// each once, in (i, j) order, with the particles in cell order (the fast
// pairs merged into the list) or not (sorted at the end), on 1 and 3 blocks.
TEST(Neighbors, AdaptiveSkinsListExactlyThePairsWithinEachPairsOwnCutOff) {
  for (bool sort_first : {false, true})
    for (int blocks : {1, 3}) {
      ParticleArrays p;
      random_particles(p, 5000, 2e-3, 11);
      with_fast_tenth(p, 12);
      NeighborList nl;
      nl.request(20e-6);
      nl.allow_growth(4);
      nl.set_lifetime(3e-5);  // fast from 0.67 m/s (20 um, twice skin/2), capped from 1.33 m/s (40 um)
      nl.set_blocks(blocks);
      if (sort_first)
        nl.sort_and_build(p, [&](const std::vector<std::uint32_t>& order) { p.permute(order); });
      else
        nl.build(p);
      const auto& h = nl.half_skins();
      ASSERT_EQ(h.size(), p.size());
      std::size_t capped = 0, between = 0;
      for (double hi : h) {
        ASSERT_GE(hi, 10e-6);
        ASSERT_LE(hi, 40e-6 * (1 + 1e-15));
        capped += hi >= 40e-6 * (1 - 1e-15);
        between += hi > 20e-6 && hi < 39e-6;
      }
      EXPECT_GT(capped, 20u);
      EXPECT_GT(between, 100u);
      EXPECT_GT(nl.fast_particles(), 200u);
      EXPECT_LT(nl.fast_particles(), 500u);  // only the fast tenth
      std::size_t bad = 0;
      ASSERT_TRUE(in_pair_order(nl, bad)) << "pair " << bad;
      const auto got = listed_pairs(nl);
      EXPECT_EQ(got.size(), nl.size());
      EXPECT_EQ(got, brute_adaptive(p, nl)) << "sorted " << sort_first << ", " << blocks << " blocks";
    }
}

// Fast particles flying through and above a lattice that sits just outside
// the cut-off and jitters: at every step without a rebuild every touching
// pair is listed, and the adaptive skins rebuild far less often than fixed
// ones, which the fast particles use up in a few steps.
TEST(Neighbors, AdaptiveSkinsNeverMissATouchingPairAndRebuildLessOften) {
  const double skin = 20e-6, R = 50e-6, a = 2 * R + 1.02 * skin, dt = 1e-6;
  auto run = [&](double growth) {
    ParticleArrays p;
    p.resize(1100);
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1, 1), pos(0, 10 * a);
    for (std::size_t i = 0; i < 1000; ++i) p.position()[i] = lattice_site(i, a);
    for (std::size_t i = 1000; i < p.size(); ++i) {  // a granular gas, partly inside the lattice
      p.position()[i] = Vec3(pos(rng), pos(rng), 0.5 * pos(rng) + 8 * a);
      p.velocity()[i] = Vec3(u(rng), u(rng), u(rng)).normalized() * 1.0;
    }
    for (std::size_t i = 0; i < p.size(); ++i) p.radius()[i] = R;
    NeighborList nl;
    nl.request(skin);
    nl.allow_growth(growth);
    nl.set_lifetime(50 * dt);
    nl.build(p);
    std::normal_distribution<double> jitter(0, 0.3e-6);
    int rebuilds = 0;
    std::size_t touching = 0;
    for (int step = 0; step < 300; ++step) {
      for (std::size_t i = 0; i < p.size(); ++i)
        p.position()[i] += p.velocity()[i] * dt + Vec3(jitter(rng), jitter(rng), jitter(rng));
      if (nl.needs_rebuild(p)) {
        nl.build(p);
        ++rebuilds;
        continue;
      }
      const auto [missing, touch] = missing_touching_pairs(nl, p);
      EXPECT_EQ(missing, 0u) << "step " << step;
      touching += touch;
    }
    EXPECT_GT(touching, 0u);
    return rebuilds;
  };
  const int fixed = run(1), adaptive = run(4);
  std::cout << "rebuilds: fixed skins " << fixed << ", adaptive " << adaptive << "\n";
  EXPECT_GT(fixed, 25);  // 1 m/s uses half of a 20 um skin in 10 steps
  EXPECT_LT(adaptive * 2.5, fixed);
}

// A checkpoint's half-skins come back with the list (restore); an old
// checkpoint without them gets skin/2 for every particle.
TEST(Neighbors, RestoreKeepsTheHalfSkinsOrGivesSkinHalfToAll) {
  ParticleArrays p;
  random_particles(p, 2000, 2e-3, 14);
  with_fast_tenth(p, 15);
  NeighborList nl;
  nl.request(20e-6);
  nl.allow_growth(4);
  nl.set_lifetime(2e-5);
  nl.build(p);
  ASSERT_GT(nl.fast_particles(), 0u);
  std::vector<std::uint32_t> first(nl.first(), nl.first() + nl.size()), second(nl.second(), nl.second() + nl.size());
  NeighborList back;
  back.restore(nl.skin(), 0, nl.builds(), first, second, nl.positions_at_build(), nl.half_skins(), p.size());
  EXPECT_EQ(back.half_skins(), nl.half_skins());
  EXPECT_EQ(back.fast_particles(), nl.fast_particles());
  NeighborList old;
  old.restore(nl.skin(), 0, nl.builds(), first, second, nl.positions_at_build(), {}, p.size());
  EXPECT_EQ(old.half_skins(), std::vector<double>(p.size(), 10e-6));
  EXPECT_EQ(old.fast_particles(), 0u);
}

TEST(Neighbors, ARestoredListChecksTheParticlesOutOfTheirSkinsAsTheOriginal) {
  // The build's cells are not in a checkpoint: a restored list makes them
  // again from the positions at the build, and must decide as the list that
  // was never saved, step by step, while particles leave their skins and
  // meet particles they are not listed with (a restart bit for bit).
  ParticleArrays p;
  random_particles(p, 2000, 2e-3, 16);
  NeighborList nl;
  nl.request(20e-6);
  nl.build(p);
  std::vector<std::uint32_t> first(nl.first(), nl.first() + nl.size()), second(nl.second(), nl.second() + nl.size());
  NeighborList back;
  back.restore(nl.skin(), 0, nl.builds(), first, second, nl.positions_at_build(), nl.half_skins(), p.size());
  std::mt19937_64 rng(17);
  std::normal_distribution<double> kick(0, 3e-6);
  int due = 0, kept = 0;
  for (int step = 0; step < 200 && due < 5; ++step) {
    for (std::size_t i = 0; i < 40; ++i) p.position()[i * 37] += Vec3(kick(rng), kick(rng), kick(rng));
    const bool a = nl.needs_rebuild(p), b = back.needs_rebuild(p);
    ASSERT_EQ(a, b) << "step " << step;
    kept = static_cast<int>(nl.kept_by_check());
    if (!a) continue;
    ++due;
    nl.build(p);
    first.assign(nl.first(), nl.first() + nl.size()), second.assign(nl.second(), nl.second() + nl.size());
    back = NeighborList();
    back.request(20e-6);
    back.restore(nl.skin(), 0, nl.builds(), first, second, nl.positions_at_build(), nl.half_skins(), p.size());
  }
  EXPECT_GT(kept, 10);  // the check did keep the list at many steps
  EXPECT_GT(due, 0);    // and found contacts it lacked
}
