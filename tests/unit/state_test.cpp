#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "granflow/state.hpp"

using namespace granflow;

TEST(State, ParticleArraysGrowKeepValuesAndZeroNewEntries) {
  ParticleArrays p;
  p.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.position()[i] = Vec3(1.0 * static_cast<double>(i), 2.0, 3.0);
    p.id()[i] = static_cast<std::int64_t>(10 + i);
  }
  p.resize(5000);
  EXPECT_GE(p.capacity(), 5000u);
  EXPECT_EQ(p.position()[2], Vec3(2, 2, 3));
  EXPECT_EQ(p.id()[1], 11);
  EXPECT_EQ(p.velocity()[4999], Vec3::Zero());
  EXPECT_EQ(p.radius()[4000], 0.0);
  p.resize(2);
  EXPECT_EQ(p.size(), 2u);
  p.resize(3);
  EXPECT_EQ(p.position()[2], Vec3::Zero());  // re-grown entries are fresh
}

TEST(State, ArrayStartsAreStaggeredWithinThePage) {
  // Large arrays that all start at the same page offset thrash the L1 sets
  // (shared/bench/README.md); the pool staggers them.
  ParticleArrays p;
  p.resize(30000);
  std::set<std::size_t> offsets;
  for (std::size_t o : p.page_offsets()) offsets.insert(o / 64);  // cache-line index in the page
  EXPECT_EQ(offsets.size(), p.page_offsets().size());
}

TEST(State, AddParticleDerivesTheThreeMassesFromTheSpecies) {
  State s;
  s.species.add({"bronze", 8900, 2525, 4100, 8900});
  s.species_acceleration.assign(1, Vec3::Zero());
  const double r = 55e-6, V = 4.0 / 3.0 * M_PI * r * r * r;
  std::size_t i = s.add_particle(0, r, Vec3(1, 2, 3), Vec3(0, 0, 1));
  const auto& P = s.particles;
  EXPECT_DOUBLE_EQ(P.mass_gravity()[i], 2525 * V);
  EXPECT_DOUBLE_EQ(P.mass_collision()[i], 4100 * V);
  EXPECT_DOUBLE_EQ(P.mass_gas()[i], 8900 * V);
  EXPECT_DOUBLE_EQ(P.inertia()[i], 0.4 * 4100 * V * r * r);
  EXPECT_EQ(P.id()[i], 0);
  EXPECT_EQ(s.add_particle(0, r, Vec3::Zero()), 1u);
  EXPECT_EQ(P.id()[1], 1);
  EXPECT_THROW(s.add_particle(3, r, Vec3::Zero()), std::logic_error);
}

TEST(State, ContactHistorySurvivesRebuildsAndDropsEndedContacts) {
  ContactHistory h;
  h.set_width(3);
  const std::vector<std::uint32_t> a1{0, 1, 2, 3}, b1{1, 2, 5, 4};
  EXPECT_EQ(h.carry(a1.data(), b1.data(), 4, 7), 0u);
  for (std::size_t c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) h.values(c)[k] = 10.0 * static_cast<double>(c) + k;
  h.in_contact()[3] = 1;  // (3,4) touches with a zero spring: still a contact
  // Rebuilt list: (2,5) moved first and is given as (5,2), (0,1) ended, (4,6) is new.
  const std::vector<std::uint32_t> a2{5, 4, 1, 3}, b2{2, 6, 2, 4};
  EXPECT_EQ(h.carry(a2.data(), b2.data(), 4, 7), 3u);
  EXPECT_EQ(h.values(0)[2], 22.0);
  EXPECT_EQ(h.values(1)[0], 0.0);
  EXPECT_EQ(h.in_contact()[1], 0);
  EXPECT_EQ(h.values(2)[1], 11.0);
  EXPECT_EQ(h.in_contact()[3], 1);
  EXPECT_EQ(h.size(), 4u);
  EXPECT_EQ(h.first(0), 5u);
  EXPECT_EQ(h.second(0), 2u);
  // A list in the neighbour list's order (grouped by the first, the second
  // ascending) takes the other path: the same carry-over.
  const std::vector<std::uint32_t> a3{1, 2, 3, 4}, b3{2, 5, 4, 6};
  EXPECT_EQ(h.carry(a3.data(), b3.data(), 4, 7), 3u);
  EXPECT_EQ(h.values(0)[1], 11.0);  // (1,2)
  EXPECT_EQ(h.values(1)[2], 22.0);  // (2,5), given before as (5,2)
  EXPECT_EQ(h.in_contact()[2], 1);  // (3,4)
  EXPECT_EQ(h.values(3)[0], 0.0);   // (4,6) new
}

TEST(State, GridFieldsLiveOnALabFixedGrid) {
  GridSpec g;
  g.cells = {10, 1, 20};
  g.dimensions = 2;
  GridFields f(g);
  int eps = f.add("voidage");
  int u = f.add("gas_velocity", 3);
  EXPECT_EQ(f.add("voidage"), eps);
  EXPECT_EQ(f.find("gas_velocity"), u);
  EXPECT_EQ(f.find("pressure"), -1);
  f.data(u)[3 * 199 + 2] = 1.5;  // last cell, z component
  EXPECT_EQ(f.components(u), 3);
  EXPECT_THROW(f.add("voidage", 2), std::logic_error);
}

TEST(State, ReorderMovesEveryFieldAndRenumbersContactHistory) {
  State s;
  s.species.add({"a", 1000, 1000, 1000, 1000});
  s.species_acceleration.assign(1, Vec3::Zero());
  for (int i = 0; i < 4; ++i) s.add_particle(0, 1e-3 * (i + 1), Vec3(i, 0, 0));
  s.walls = box_walls(Vec3::Zero(), Vec3::Ones());
  s.wall_history_width = 3;
  s.wall_history.assign(std::size_t{4} * 6 * 3, 0.0);
  s.wall_history[std::size_t{2 * 6 + 4} * 3] = 7.0;  // particle 2, wall z_lo (in contact)
  s.wall_history[std::size_t{3 * 6 + 1} * 3] = 5.0;  // particle 3, not in contact: dropped
  s.wall_contacts.assign(4, 0);
  s.wall_contacts[2] = 1u << 4;
  s.contact_history.set_width(1);
  const std::vector<std::uint32_t> a{0, 1}, b{3, 2};
  s.contact_history.carry(a.data(), b.data(), 2, 4);
  s.contact_history.values(0)[0] = 3.0;
  s.contact_history.values(1)[0] = 12.0;
  s.reorder({3, 2, 1, 0});  // reverse
  EXPECT_EQ(s.particles.id()[0], 3);
  EXPECT_DOUBLE_EQ(s.particles.radius()[1], 3e-3);
  EXPECT_EQ(s.particles.position()[3], Vec3(0, 0, 0));
  EXPECT_DOUBLE_EQ(s.wall_history[std::size_t{1 * 6 + 4} * 3], 7.0);  // followed particle 2, now at 1
  EXPECT_DOUBLE_EQ(s.wall_history[std::size_t{0 * 6 + 1} * 3], 0.0);  // particle 3, now at 0, had no contact
  EXPECT_EQ(s.wall_contacts[1], 1u << 4);
  EXPECT_EQ(s.wall_contacts[2], 0u);
  // (0,3) -> (3,0); (1,2) -> (2,1): the slots remember their pairs.
  ASSERT_EQ(s.contact_history.size(), 2u);
  EXPECT_EQ(s.contact_history.first(0), 3u);
  EXPECT_EQ(s.contact_history.second(0), 0u);
  s.reorder({1, 0, 2, 3});  // swap 0 and 1: (3,0) -> (3,1), (2,1) -> (2,0)
  // A list rebuilt in the new numbering finds each contact's value.
  const std::vector<std::uint32_t> a2{0, 1}, b2{2, 3};
  EXPECT_EQ(s.contact_history.carry(a2.data(), b2.data(), 2, 4), 2u);
  EXPECT_DOUBLE_EQ(s.contact_history.values(0)[0], 12.0);
  EXPECT_DOUBLE_EQ(s.contact_history.values(1)[0], 3.0);
}

// The carry over a rebuild and the reorder split their passes over the
// threads (above 16,384 slots and 1,024 particles): at 1 and 3 threads they
// give what a plain map of the old values says, slot by slot and row by row.
TEST(State, CarryAndReorderGiveTheSameAtEveryThreadCount) {
  constexpr std::uint32_t kParticles = 6000;
  std::mt19937 gen(7);
  auto rng = [&] { return static_cast<std::uint32_t>(gen()); };
  auto pairs = [&](int per_particle) {  // grouped by the first, the second ascending
    std::vector<std::uint32_t> a, b;
    for (std::uint32_t i = 0; i + 1 < kParticles; ++i) {
      std::set<std::uint32_t> js;
      for (int q = 0; q < per_particle; ++q) js.insert(std::min(kParticles - 1, i + 1 + rng() % 40));
      for (std::uint32_t j : js) a.push_back(i), b.push_back(j);
    }
    return std::pair{a, b};
  };
  const auto [a1, b1] = pairs(5);
  const auto [a2, b2] = pairs(5);
  ASSERT_GT(a1.size(), 16384u);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::array<double, 4>> held;  // values and the flag
  std::vector<ContactHistory> h(2);
  for (std::size_t k = 0; k < a1.size(); ++k) {
    const bool has_values = rng() % 3 == 0, touching = rng() % 5 == 0;
    if (has_values || touching)
      held[{a1[k], b1[k]}] = {has_values ? 1.0 + static_cast<double>(k) : 0.0, has_values ? -2.0 : 0.0, 0.5,
                              touching ? 1.0 : 0.0};
  }
  for (std::size_t t = 0; t < 2; ++t) {
    h[t].set_width(3);
    h[t].carry(a1.data(), b1.data(), a1.size(), kParticles, 1);
    for (std::size_t k = 0; k < a1.size(); ++k)
      if (auto it = held.find({a1[k], b1[k]}); it != held.end()) {
        for (std::size_t c = 0; c < 3; ++c) h[t].values(k)[c] = it->second[c];
        h[t].in_contact()[k] = static_cast<std::uint8_t>(it->second[3]);
      }
  }
  std::size_t expected_kept = 0;
  for (std::size_t k = 0; k < a2.size(); ++k) expected_kept += held.count({a2[k], b2[k]});
  ASSERT_GT(expected_kept, 1000u);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(h[t].carry(a2.data(), b2.data(), a2.size(), kParticles, t == 0 ? 1 : 3), expected_kept);
    for (std::size_t k = 0; k < a2.size(); ++k) {
      const auto it = held.find({a2[k], b2[k]});
      for (std::size_t c = 0; c < 3; ++c) ASSERT_EQ(h[t].values(k)[c], it == held.end() ? 0.0 : it->second[c]) << k;
      ASSERT_EQ(h[t].in_contact()[k], it == held.end() ? 0 : static_cast<int>(it->second[3])) << k;
    }
  }

  // The reorder: wall rows follow the particles touching a wall, the others'
  // rows are zero; the pair list is renumbered.
  std::vector<State> s(2);
  std::vector<std::uint32_t> order(kParticles);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), gen);
  std::vector<std::uint64_t> bits(kParticles);
  auto row_value = [](std::uint32_t i, std::size_t e) { return i + 0.01 * static_cast<double>(e); };
  for (auto& v : bits) v = rng() % 4 == 0 ? (rng() % 63) + 1u : 0u;
  for (std::size_t t = 0; t < 2; ++t) {
    s[t].species.add({"a", 1000, 1000, 1000, 1000});
    s[t].species_acceleration.assign(1, Vec3::Zero());
    for (std::uint32_t i = 0; i < kParticles; ++i) s[t].add_particle(0, 1e-3, Vec3(i, 0, 0));
    s[t].walls = box_walls(Vec3::Zero(), Vec3::Ones());
    s[t].wall_history_width = 3;
    s[t].wall_history.assign(std::size_t{kParticles} * 6 * 3, 0.0);
    s[t].wall_contacts = bits;
    for (std::uint32_t i = 0; i < kParticles; ++i)
      for (std::size_t e = 0; e < 18; ++e) s[t].wall_history[std::size_t{i} * 18 + e] = bits[i] ? row_value(i, e) : 0.0;
    s[t].contact_history.set_width(1);
    s[t].contact_history.carry(a1.data(), b1.data(), a1.size(), kParticles, 1);
    s[t].reorder(order, t == 0 ? 1 : 3);
  }
  for (std::uint32_t k = 0; k < kParticles; ++k) {
    const std::uint32_t old = order[k];
    ASSERT_EQ(s[1].particles.id()[k], old);
    ASSERT_EQ(s[1].wall_contacts[k], bits[old]);
    for (std::size_t e = 0; e < 18; ++e)
      ASSERT_EQ(s[1].wall_history[std::size_t{k} * 18 + e], bits[old] ? row_value(old, e) : 0.0) << k << " " << e;
  }
  std::vector<std::uint32_t> old_to_new(kParticles);
  for (std::uint32_t k = 0; k < kParticles; ++k) old_to_new[order[k]] = k;
  for (std::size_t k = 0; k < a1.size(); ++k) {
    ASSERT_EQ(s[1].contact_history.first(k), old_to_new[a1[k]]);
    ASSERT_EQ(s[1].contact_history.second(k), old_to_new[b1[k]]);
  }
  EXPECT_EQ(s[0].wall_history, s[1].wall_history);
  EXPECT_EQ(s[0].contact_history.firsts(), s[1].contact_history.firsts());
}
