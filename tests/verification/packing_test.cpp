// Insertion and settling: random_mixed places polydisperse particles without
// overlap (mixed or layered), and a bed settled under gravity with a
// dissipative, frictional contact law packs in the random-packing range,
// between random loose packing (~0.55 with friction) and random close packing
// (~0.64) (Onoda and Liniger, PRL 64, 2727, 1990; Scott and Kilgour, 1969).
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {
std::string bed(const std::string& arrangement, const std::string& groups, double end, const std::string& extra = "",
                const std::string& sim_extra = "") {
  return "simulation: {time_step: 2e-6, end_time: " + std::to_string(end) + ", seed: 5" + sim_extra +
         "}\n"
         "species: {glass: {density: 2525}, bronze: {density: 8900}}\n"
         "components:\n"
         "  gravity: {type: gravity}\n"
         "  box: {type: box, hi: [1.5 mm, 1.5 mm, 6 mm]}\n"
         "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.3, tangential_restitution: 0.3, "
         "friction: 0.1}\n"
         "  integrator: {type: velocity_verlet}\n" +
         extra + "  fill:\n    type: random_mixed\n    arrangement: " + arrangement +
         "\n    region_min: [0, 0, 0]\n    region_max: [1.5 mm, 1.5 mm, 6 mm]\n    groups:\n" + groups;
}
const char* kGroups =
    "      - {species: glass, count: 1500, radius: 55 um, sigma: 7.5 um, clip: 3}\n"
    "      - {species: bronze, count: 500, radius: 55 um, sigma: 7.5 um, clip: 3}\n";
}  // namespace

TEST(RandomMixed, PlacesWithoutOverlapWithinTheClippedRadiusRange) {
  auto b = gftest::build(bed("mixed", kGroups, 2e-6));
  b->sim->setup_only();
  const auto& P = b->sim->state().particles;
  ASSERT_EQ(P.size(), 2000u);
  double rmin = 1, rmax = 0, mean = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    rmin = std::min(rmin, P.radius()[i]);
    rmax = std::max(rmax, P.radius()[i]);
    mean += P.radius()[i] / 2000;
    for (std::size_t j = i + 1; j < P.size(); ++j)
      ASSERT_GE((P.position()[i] - P.position()[j]).norm(), P.radius()[i] + P.radius()[j]) << i << " " << j;
  }
  EXPECT_GE(rmin, 55e-6 - 3 * 7.5e-6);
  EXPECT_LE(rmax, 55e-6 + 3 * 7.5e-6);
  EXPECT_NEAR(mean, 55e-6, 4 * 7.5e-6 / std::sqrt(2000.0));  // 4 standard errors
  // Mixed: both species spread over the whole height.
  double zg = 0, zb = 0;
  for (std::size_t i = 0; i < P.size(); ++i) (P.species()[i] == 0 ? zg : zb) += P.position()[i].z();
  EXPECT_NEAR(zg / 1500, zb / 500, 0.3e-3);
}

TEST(RandomMixed, LayeredStacksGroupsInListOrder) {
  auto b = gftest::build(bed("layered", kGroups, 2e-6));  // glass below, bronze on top
  b->sim->setup_only();
  const auto& P = b->sim->state().particles;
  double top_glass = 0, bottom_bronze = 1;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.species()[i] == 0)
      top_glass = std::max(top_glass, P.position()[i].z() + P.radius()[i]);
    else
      bottom_bronze = std::min(bottom_bronze, P.position()[i].z() - P.radius()[i]);
  }
  EXPECT_LE(top_glass, bottom_bronze + 1e-12);
}

TEST(RandomMixed, SaysSoWhenTheParticlesDoNotFit) {
  try {
    gftest::build(bed("mixed", "      - {species: glass, count: 50000, radius: 55 um}\n", 2e-6))->sim->setup_only();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("could place only "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("random insertion jams near 0.38): enlarge the region"), std::string::npos);
  }
}

// Settling is a step of setting up (simulation: settle): the scene runs with
// its boundaries still until every particle is slower than the threshold.
// The box here is the vibrating one (Gamma = 11): had it moved while the bed
// settled, the bed would never have come to rest.
TEST(Settling, APolydisperseBedSettlesToARandomPacking) {
  std::string yaml =
      bed("mixed", kGroups, 4e-6, "", ", settle: {max_time: 0.3 s, speed: 2 mm/s, check_interval: 2 ms}");
  const std::string still = "box: {type: box, hi: [1.5 mm, 1.5 mm, 6 mm]}";
  yaml.replace(yaml.find(still), still.size(),
               "box: {type: vibrating_box, hi: [1.5 mm, 1.5 mm, 6 mm], frequency: 55 Hz, gamma: 11}");
  auto b = gftest::build(yaml);
  b->sim->setup_only();
  EXPECT_EQ(b->sim->time(), 0.0);  // settling takes no time from the run
  {
    const auto& P = b->sim->state().particles;
    double fastest = 0, lowest = 1;
    for (std::size_t i = 0; i < P.size(); ++i) {
      fastest = std::max(fastest, P.velocity()[i].norm() + P.angular_velocity()[i].norm());
      lowest = std::min(lowest, P.position()[i].z() - P.radius()[i]);
    }
    EXPECT_EQ(fastest, 0.0);         // put at rest
    EXPECT_NEAR(lowest, 0.0, 5e-6);  // on the floor at its start position (A sin 0 = 0), overlap < 5 um
  }
  const auto& P = b->sim->state().particles;
  double ek = 0, vol = 0;
  // Packing fraction of the interior, counting particles by their centres:
  // more than 0.2 mm (2 diameters) from the side walls and the floor, below
  // 0.9 mm (the bed is ~1.15 mm high). About 1100 particles: the counting
  // error is ~1/sqrt(1100) = 3% of phi. Bounds: random loose packing 0.55 to
  // random close packing of this polydispersity (sigma/r = 0.14: ~0.65) plus
  // that error.
  const double lo = 0.2e-3, hi = 1.3e-3, z0 = 0.2e-3, z1 = 0.9e-3;
  for (std::size_t i = 0; i < P.size(); ++i) {
    ek += 0.5 * P.mass_collision()[i] * P.velocity()[i].squaredNorm();
    const Vec3& x = P.position()[i];
    if (x.x() > lo && x.x() < hi && x.y() > lo && x.y() < hi && x.z() > z0 && x.z() < z1)
      vol += 4.0 / 3.0 * M_PI * std::pow(P.radius()[i], 3);
  }
  const double phi = vol / ((hi - lo) * (hi - lo) * (z1 - z0));
  EXPECT_EQ(ek, 0.0);
  EXPECT_GT(phi, 0.55);
  EXPECT_LT(phi, 0.67);
  std::printf("settled packing fraction %.3f (interior)\n", phi);
}

TEST(Settling, ABedStillMovingAtMaxTimeIsARunError) {
  auto b = gftest::build(bed("mixed", kGroups, 4e-6, "", ", settle: {max_time: 0.002 s, check_interval: 1 ms}"));
  try {
    b->sim->setup_only();
    FAIL() << "settled in 2 ms";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the bed did not come to rest within simulation: settle: max_time = 0.002 s (1000 steps): the "
                     "fastest particle still moves at "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("above settle.speed = 0.001 m/s; raise max_time"), std::string::npos) << m;
  }
}
