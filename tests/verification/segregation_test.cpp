// The segregation analysis against beds whose answers are known: layered
// (bronze on top, sandwich, bronze at the bottom), randomly mixed, and the
// final-state time on a made-up history; then through a scene, and its bad input.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../../plugins/analysis/segregation/segregation_analysis.hpp"
#include "test_support.hpp"

using namespace granflow;
namespace seg = granflow::segregation;

namespace {

// A simple cubic lattice of nx x ny x nz spheres of radius r (spacing 2r),
// species by layer: species_of(layer k of nz) for layered beds, or random.
struct Bed {
  std::vector<double> z, r;
  std::vector<std::int32_t> s;
  double area = 0;
};
constexpr double kR = 55e-6;
template <class F>
Bed lattice(int nx, int ny, int nz, F species_of) {
  Bed b;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        b.z.push_back(kR + 2 * kR * k);
        b.r.push_back(kR);
        b.s.push_back(species_of(i, j, k));
      }
  b.area = (2 * kR * nx) * (2 * kR * ny);
  return b;
}
// 20 bins of a 40-layer bed: 2 layers a bin, so layered beds fill whole bins.
seg::Result analyse(const Bed& b, int bins = 20) {
  seg::Options o;
  o.bins = bins;
  o.heavy = 1;  // species 0 glass, 1 bronze
  o.species_count = 2;
  o.edge_fraction = 0.0;
  o.area = b.area;
  return seg::analyse(b.z.data(), b.r.data(), b.s.data(), b.z.size(), o);
}

}  // namespace

TEST(Segregation, BronzeOnTopIsTopAndFullySegregated) {
  // 40 layers, the top 10 bronze (a quarter, as in the paper's bed).
  auto r = analyse(lattice(10, 10, 40, [](int, int, int k) { return k >= 30 ? 1 : 0; }));
  EXPECT_EQ(r.position, seg::Position::top);
  EXPECT_NEAR(r.mixing_index, 0.0, 0.02);
  EXPECT_NEAR(r.heavy_share, 0.25, 1e-12);
  // Bed from 0 to 80 r: bronze centres span layers 30..39 -> mean (k + 0.5) / 40 = 0.875.
  EXPECT_NEAR(r.mean_height[1], 0.875, 1e-9);
  EXPECT_NEAR(r.mean_height[0], 0.375, 1e-9);
  EXPECT_NEAR(r.thirds[2], 0.75, 0.01);
  EXPECT_NEAR(r.thirds[0], 0.0, 1e-12);
  // Profiles: 2 layers per bin, simple cubic: solids fraction pi/6 in every bin.
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_NEAR(r.volume_fraction[0][k] + r.volume_fraction[1][k], M_PI / 6, 1e-9) << "bin " << k;
    EXPECT_NEAR(r.volume_fraction[1][k], k >= 15 ? M_PI / 6 : 0.0, 1e-9) << "bin " << k;
  }
}

TEST(Segregation, SandwichIsMiddle) {
  // Bronze in layers 16..25 of 40: glass below and above.
  auto r = analyse(lattice(10, 10, 40, [](int, int, int k) { return k >= 16 && k < 26 ? 1 : 0; }));
  EXPECT_EQ(r.position, seg::Position::middle);
  EXPECT_NEAR(r.mixing_index, 0.0, 0.02);
  EXPECT_NEAR(r.mean_height[1], 0.525, 1e-9);
}

TEST(Segregation, BronzeBelowIsBottom) {
  auto r = analyse(lattice(10, 10, 40, [](int, int, int k) { return k < 10 ? 1 : 0; }));
  EXPECT_EQ(r.position, seg::Position::bottom);
  EXPECT_NEAR(r.mixing_index, 0.0, 0.02);
}

TEST(Segregation, RandomlyMixedIsMixedWithAnIndexNearOne) {
  std::mt19937 rng(7);
  std::bernoulli_distribution bronze(0.25);
  auto r = analyse(lattice(10, 10, 40, [&](int, int, int) { return bronze(rng) ? 1 : 0; }));
  EXPECT_EQ(r.position, seg::Position::mixed);
  EXPECT_NEAR(r.mixing_index, 1.0, 0.1);
  EXPECT_NEAR(r.mean_height[0], r.mean_height[1], 0.05);
}

TEST(Segregation, AGradedBedCountsAsSegregated) {
  // Bronze share rising linearly from 0 at the bottom to 0.5 at the top
  // (p = 0.25): M = 1 - (0.5^2 / 12) / (3/16) = 0.89, under mixed_index 0.9.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  auto r = analyse(lattice(30, 30, 40, [&](int, int, int k) { return u(rng) < 0.5 * (k + 0.5) / 40 ? 1 : 0; }), 10);
  EXPECT_NEAR(r.mixing_index, 0.89, 0.03);
  EXPECT_EQ(r.position, seg::Position::top);
}

TEST(Segregation, BedEdgesIgnoreAFewParticlesThrownAbove) {
  Bed b = lattice(10, 10, 20, [](int, int, int) { return 0; });
  b.z.push_back(1.0);  // one particle a metre up
  b.r.push_back(kR);
  b.s.push_back(1);
  seg::Options o;
  o.heavy = 1;
  o.area = b.area;
  o.edge_fraction = 0.01;
  auto r = seg::analyse(b.z.data(), b.r.data(), b.s.data(), b.z.size(), o);
  EXPECT_NEAR(r.top, 40 * kR, 1e-12);
  EXPECT_NEAR(r.bottom, 0.0, 1e-12);
  o.floor_given = true;
  o.floor = -1e-3;
  EXPECT_NEAR(seg::analyse(b.z.data(), b.r.data(), b.s.data(), b.z.size(), o).bottom, -1e-3, 1e-15);
}

TEST(Segregation, FinalStateTimeOnASyntheticHistory) {
  std::vector<seg::Sample> h;
  // Mixed to t = 2, segregating through t = 3, then on top with a noisy
  // index 0.05 +- 0.02, except one excursion at t = 4.
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    double m;
    seg::Position p;
    if (t < 2)
      m = 1.0, p = seg::Position::mixed;
    else if (t < 3)
      m = 1.0 - (t - 2) * 0.9, p = seg::Position::top;
    else
      m = 0.05 + 0.02 * std::sin(7.0 * k), p = seg::Position::top;
    if (k == 40) m = 0.5;
    h.push_back({t, m, p});
  }
  EXPECT_NEAR(seg::final_state_time(h, 0.1), 4.1, 1e-9);
  h[40].index = 0.05;
  EXPECT_NEAR(seg::final_state_time(h, 0.1), 3.0, 1e-9);
  // Wider band: from the first sample whose index is within 0.3 of the end value 0.05+-0.02 on top.
  EXPECT_LE(seg::final_state_time(h, 0.3), 2.8 + 1e-9);
  EXPECT_TRUE(std::isnan(seg::final_state_time({}, 0.1)));
  EXPECT_EQ(seg::final_state_time({{1.5, 1.0, seg::Position::mixed}}, 0.1), 1.5);
}

// Through a scene: layered insertion (glass below, bronze above), no forces.
namespace {
std::string scene(const std::string& arrangement_groups, const std::string& seg_block) {
  return "simulation: {time_step: 1e-6, end_time: 1e-5}\n"
         "species: {glass: {density: 2525}, bronze: {density: 8900}}\n"
         "components:\n"
         "  box: {type: box, lo: [0, 0, 0], hi: [2 mm, 2 mm, 4 mm]}\n"
         "  fill: {type: random_mixed, region_min: [0.1 mm, 0.1 mm, 0.1 mm], region_max: [1.9 mm, 1.9 mm, 3 mm],\n"
         "         " +
         arrangement_groups +
         "}\n"
         "  seg: {type: segregation, every: 5" +
         seg_block +
         "}\n"
         "  integrator: {type: velocity_verlet}\n";
}
double published(gftest::Built& b, const std::string& name) {
  const auto* s = b.sim->state().diagnostics.find(name);
  EXPECT_NE(s, nullptr) << name;
  return s ? s->value : NAN;
}
}  // namespace

TEST(Segregation, PublishesThroughTheChannelInAScene) {
  auto b =
      gftest::build(scene("arrangement: layered, groups: [{species: glass, count: 600, radius: 55 um}, "
                          "{species: bronze, count: 200, radius: 55 um}]",
                          ", bins: 8"));
  b->sim->advance(5);
  EXPECT_EQ(published(*b, "seg.heavy_position"), 3.0) << "bronze on top";
  EXPECT_LT(published(*b, "seg.mixing_index"), 0.2);
  EXPECT_GT(published(*b, "seg.mean_height_bronze"), published(*b, "seg.mean_height_glass"));
  EXPECT_GE(published(*b, "seg.bed_bottom"), 0.1e-3 - 55e-6);  // (particle centres inside the region)
  EXPECT_LT(published(*b, "seg.bed_bottom"), 0.3e-3);
  EXPECT_NEAR(published(*b, "seg.final_state_time"), 5e-6, 1e-12);
  const auto& v = b->sim->state().diagnostics.vectors();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1].name(), "seg.volume_fraction_bronze");
  EXPECT_EQ(v[1].values.size(), 8u);
  EXPECT_GT(v[1].values[7], 0.0);
  EXPECT_EQ(v[1].values[0], 0.0);

  auto m =
      gftest::build(scene("arrangement: mixed, groups: [{species: glass, count: 600, radius: 55 um}, "
                          "{species: bronze, count: 200, radius: 55 um}]",
                          ", bins: 8, heavy_species: bronze"));
  m->sim->advance(5);
  EXPECT_EQ(published(*m, "seg.heavy_position"), 0.0) << "mixed";
  EXPECT_GT(published(*m, "seg.mixing_index"), 0.85);
}

TEST(Segregation, BadInputIsRefusedAtTheParameter) {
  const std::string groups =
      "groups: [{species: glass, count: 10, radius: 55 um}, {species: bronze, count: 10, radius: 55 um}]";
  auto message = [&](const std::string& block) {
    try {
      gftest::build(scene(groups, block));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = message(", heavy_species: brass");
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("heavy_species"), std::string::npos) << e;
  EXPECT_NE(e.find("'brass'"), std::string::npos) << e;
  EXPECT_NE(e.find("bronze"), std::string::npos) << "names the valid species: " << e;
  e = message(", bins: 0");
  EXPECT_NE(e.find("parameter 'bins' of component 'seg' (segregation)"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 100000]"), std::string::npos) << "says what is valid: " << e;
  e = message(", bed_bottom: wall");
  EXPECT_NE(e.find("bed_bottom"), std::string::npos) << e;
  // One species only.
  try {
    gftest::build(
        "simulation: {time_step: 1e-6, end_time: 1e-5}\nspecies: {glass: {density: 2525}}\n"
        "components:\n  seg: {type: segregation}\n");
    ADD_FAILURE() << "one species must be refused";
  } catch (const InputError& e1) {
    EXPECT_NE(std::string(e1.what()).find("at least two species"), std::string::npos) << e1.what();
  }
  // Equal densities: the heavy one must be named.
  try {
    gftest::build(
        "simulation: {time_step: 1e-6, end_time: 1e-5}\nspecies: {a: {density: 2525}, b: {density: 2525}}\n"
        "components:\n  seg: {type: segregation}\n");
    ADD_FAILURE() << "equal densities must be refused";
  } catch (const InputError& e1) {
    EXPECT_NE(std::string(e1.what()).find("equally dense"), std::string::npos) << e1.what();
  }
}

TEST(Segregation, FloorBottomWithoutAFloorIsARunErrorAtTheParameter) {
  auto b = gftest::build(
      "simulation: {time_step: 1e-6, end_time: 1e-5}\nspecies: {glass: {density: 2525}, bronze: {density: 8900}}\n"
      "components:\n"
      "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, 0]},"
      " {species: bronze, radius: 55 um, position: [0, 0, 1 mm]}]}\n"
      "  seg: {type: segregation, every: 1, bed_bottom: floor}\n  integrator: {type: velocity_verlet}\n");
  try {
    b->sim->advance(1);
    ADD_FAILURE() << "no floor";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 'bed_bottom'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bed_bottom: particles"), std::string::npos) << e.what();
  }
}
