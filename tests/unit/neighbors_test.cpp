#include <iostream>
#include <map>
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

// ---- Adaptive (per-particle) skins ----
namespace {
using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;
PairSet listed(const NeighborList& nl) {
  PairSet s;
  for (std::size_t k = 0; k < nl.size(); ++k) s.insert({nl.first()[k], nl.second()[k]});
  return s;
}
// The pairs within r_i + r_j + s_i + s_j (the adaptive list, exactly).
PairSet brute_half_skins(const ParticleArrays& p, const std::vector<double>& s) {
  PairSet out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius()[i] + p.radius()[j] + s[i] + s[j];
      if ((p.position()[i] - p.position()[j]).squaredNorm() < cut * cut) out.insert({i, j});
    }
  return out;
}
// The pairs in contact now (d < r_i + r_j) missing from `got` (the list).
std::size_t missing_contacts(const ParticleArrays& p, const PairSet& got) {
  std::size_t missing = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius()[i] + p.radius()[j];
      if ((p.position()[i] - p.position()[j]).squaredNorm() < cut * cut) missing += got.count({i, j}) == 0;
    }
  return missing;
}
void expect_canonical(const NeighborList& nl) {
  bool ok = true;  // (one assertion: this runs at every build)
  for (std::size_t k = 0; k < nl.size(); ++k) ok &= nl.first()[k] < nl.second()[k];
  for (std::size_t k = 1; k < nl.size(); ++k)  // grouped by i, j ascending within i, each pair once
    ok &= nl.first()[k - 1] < nl.first()[k] || (nl.first()[k - 1] == nl.first()[k] && nl.second()[k - 1] < nl.second()[k]);
  ASSERT_TRUE(ok) << "the pairs are not in (i, j) order, each once with i < j";
}

// A polydisperse bed on a floor shaken at 55 Hz, Gamma 11, soft linear
// springs between the listed pairs (so a missing contact would also change
// the motion), walls at x, y = 0 and 1 mm, and a few particles thrown up fast.
struct ShakenBed {
  ParticleArrays p;
  std::vector<double> mass;
  double t = 0;
  static constexpr double dt = 2e-6, k = 5, box = 1e-3;
  explicit ShakenBed(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1), rad(35e-6, 65e-6);
    p.resize(n);
    mass.resize(n);
    for (std::size_t i = 0; i < n; ++i) {  // a loose lattice, 9 x 9 per layer
      const std::size_t l = i % 81, layer = i / 81;
      p.position()[i] = Vec3((0.5 + static_cast<double>(l % 9)) * box / 9, (0.5 + static_cast<double>(l / 9)) * box / 9,
                             70e-6 + 140e-6 * static_cast<double>(layer));
      p.radius()[i] = rad(rng);
      mass[i] = 2500 * 4.18879 * std::pow(p.radius()[i], 3);
      p.velocity()[i] = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.05;
      if (i % 37 == 0) p.velocity()[i] = Vec3(u(rng) - 0.5, u(rng) - 0.5, 2 + 2 * u(rng));  // thrown up, 2-4 m/s
    }
  }
  // Symplectic Euler with forces from the list's pairs.
  void step(const NeighborList& nl) {
    const std::size_t n = p.size();
    std::vector<Vec3> f(n, Vec3::Zero());
    const double w = 2 * 3.141592653589793 * 55, amp = 11 * 9.81 / (w * w);
    const double floor = amp * std::sin(w * t);
    for (std::size_t q = 0; q < nl.size(); ++q) {
      const std::uint32_t i = nl.first()[q], j = nl.second()[q];
      const Vec3 d = p.position()[i] - p.position()[j];
      const double dist = d.norm(), overlap = p.radius()[i] + p.radius()[j] - dist;
      if (overlap > 0) {
        const Vec3 nrm = d / dist;
        const double damp = 2e-6 * nrm.dot(p.velocity()[i] - p.velocity()[j]);
        f[i] += (k * overlap - damp) * nrm;
        f[j] -= (k * overlap - damp) * nrm;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      Vec3& x = p.position()[i];
      const double r = p.radius()[i];
      f[i].z() -= 9.81 * mass[i];
      if (x.z() - r < floor) f[i].z() += k * (floor - x.z() + r);
      for (int a = 0; a < 2; ++a) {
        if (x[a] < r) f[i][a] += k * (r - x[a]);
        if (x[a] > box - r) f[i][a] -= k * (x[a] - box + r);
      }
      p.velocity()[i] += f[i] / mass[i] * dt;
      x += p.velocity()[i] * dt;
    }
    t += dt;
  }
};
}  // namespace

// At every step of 3000 (a third of a cycle: the floor throws the bed), every pair in
// contact is listed; at every build the list is exactly the pairs within
// r_i + r_j + s_i + s_j, in canonical order; 1 and 2 threads give the same
// adaptive run; and the adaptive skin needs fewer builds than the fixed one.
TEST(AdaptiveSkin, ShakenBedWithFastParticlesListsEveryContactAtEveryStep) {
  std::map<std::pair<bool, int>, std::vector<Vec3>> end;
  std::map<bool, std::int64_t> builds;
  for (bool adaptive : {false, true})
    for (int threads : {1, 2}) {
      if (!adaptive && threads == 2) continue;  // (the fixed list's threads: BlocksPartitionThePairsByFirstParticle)
      ShakenBed bed(405, 11);
      NeighborList nl;
      nl.request(10e-6);
      nl.set_adaptive(adaptive, ShakenBed::dt);
      nl.set_blocks(threads);
      std::size_t max_fast = 0;
      PairSet got;
      for (int s = 0; s < 3000; ++s) {
        if (nl.needs_rebuild(bed.p)) {
          nl.sort_and_build(bed.p, [&](const std::vector<std::uint32_t>& order) {
            bed.p.permute(order);
            std::vector<double> m(order.size());
            for (std::size_t q = 0; q < order.size(); ++q) m[q] = bed.mass[order[q]];
            bed.mass = m;
          });
          max_fast = std::max(max_fast, nl.fast_at_build());
          expect_canonical(nl);
          got = listed(nl);
          if (adaptive) {
            ASSERT_EQ(nl.half_skins().size(), bed.p.size());
            ASSERT_EQ(listed(nl), brute_half_skins(bed.p, nl.half_skins())) << "step " << s;
          } else if (nl.builds() % 16 == 0) {  // (it rebuilds nearly every step)
            ASSERT_EQ(got, brute(bed.p, 10e-6)) << "step " << s;
          }
        }
        ASSERT_EQ(missing_contacts(bed.p, got), 0u) << "step " << s << ", " << threads << " threads";
        bed.step(nl);
      }
      if (adaptive) {
        EXPECT_GT(max_fast, 5u) << "the test should have fast particles";
      }
      builds[adaptive] = nl.builds();
      end[{adaptive, threads}] = std::vector<Vec3>(bed.p.position(), bed.p.position() + bed.p.size());
    }
  EXPECT_EQ(end[std::make_pair(true, 1)], end[std::make_pair(true, 2)]);
  EXPECT_LT(builds[true], builds[false]);
  std::cout << "builds in 3000 steps: fixed " << builds[false] << ", adaptive " << builds[true] << "\n";
}

// One particle at 5 m/s (its skin capped: it rebuilds every few steps)
// heading into a dense cluster at rest: no contact is ever missed.
TEST(AdaptiveSkin, OneVeryFastParticleIntoADenseClusterMissesNoContact) {
  ParticleArrays p;
  const int side = 8;
  const std::size_t n = side * side * side + 1;
  p.resize(n);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> rad(40e-6, 60e-6);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    p.position()[i] = Vec3(static_cast<double>(i % side), static_cast<double>((i / side) % side),
                           static_cast<double>(i / (side * side))) * 100e-6;
    p.radius()[i] = rad(rng);
  }
  p.position()[n - 1] = Vec3(350e-6, 350e-6, -400e-6);
  p.radius()[n - 1] = 40e-6;
  p.velocity()[n - 1] = Vec3(0.1, 0.05, 5);
  NeighborList nl;
  nl.request(10e-6);
  nl.set_adaptive(true, 2e-6);
  PairSet got;
  for (int s = 0; s < 150; ++s) {
    if (nl.needs_rebuild(p)) {
      nl.build(p);
      expect_canonical(nl);
      got = listed(nl);
      ASSERT_EQ(got, brute_half_skins(p, nl.half_skins()));
      EXPECT_EQ(nl.fast_at_build(), 1u);
    }
    ASSERT_EQ(missing_contacts(p, got), 0u) << "step " << s;
    p.position()[n - 1] += p.velocity()[n - 1] * 2e-6;  // straight through (no forces)
  }
  EXPECT_GT(nl.builds(), 10);
  EXPECT_LT(nl.builds(), 75);
}

// The same list with 1, 2 and 3 threads (the parallel paths: over 4096
// particles, over 256 fast ones), exactly the pairs within the per-particle
// cut-offs, and a rigid shift of everything asks for no rebuild.
TEST(AdaptiveSkin, ThreadsGiveTheSameListAndARigidShiftNeedsNoRebuild) {
  std::vector<std::uint32_t> first1, second1;
  for (int blocks : {1, 2, 3}) {
    ParticleArrays p;
    random_particles(p, 6000, 2e-3, 21);
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < p.size(); ++i) p.velocity()[i] = Vec3(u(rng), u(rng), u(rng)) * (i % 11 ? 0.01 : 2.0);
    NeighborList nl;
    nl.request(20e-6);
    nl.set_adaptive(true, 2e-6);
    nl.set_blocks(blocks);
    nl.sort_and_build(p, [&](const std::vector<std::uint32_t>& order) { p.permute(order); });
    EXPECT_GT(nl.fast_at_build(), 400u);
    expect_canonical(nl);
    if (blocks == 1) {
      EXPECT_EQ(listed(nl), brute_half_skins(p, nl.half_skins()));
      first1.assign(nl.first(), nl.first() + nl.size());
      second1.assign(nl.second(), nl.second() + nl.size());
    } else {
      EXPECT_EQ(std::vector<std::uint32_t>(nl.first(), nl.first() + nl.size()), first1) << blocks;
      EXPECT_EQ(std::vector<std::uint32_t>(nl.second(), nl.second() + nl.size()), second1) << blocks;
    }
    for (std::size_t i = 0; i < p.size(); ++i) p.position()[i] += Vec3(1e-3, -2e-4, 3e-4);
    EXPECT_FALSE(nl.needs_rebuild(p));
    std::size_t slow = 0;
    while (nl.half_skins()[slow] > 10e-6) ++slow;
    p.position()[slow] += Vec3(0, 0, 12e-6);  // beyond skin/2 relative to the rest
    EXPECT_TRUE(nl.needs_rebuild(p));
  }
}
