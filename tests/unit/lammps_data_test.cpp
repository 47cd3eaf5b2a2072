#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;
using gftest::TempDir;

namespace {
const char* kData =
    "LAMMPS data file (test)\n\n3 atoms\n2 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n"
    "7 2 1e-4 2525 0.1 0.2 0.3\n"
    "2 1 2e-4 8900 0.4 0.5 0.6\n"
    "5 2 3e-4 2525 0.7 0.8 0.9\n\nVelocities\n\n5 1 2 3 0 0 9\n";
std::string scene(const std::string& file) {
  return "simulation: {time_step: 1e-6, end_time: 1e-6}\n"
         "species: {bronze: {density: 8900}, glass: {density: 2525}}\n"
         "components:\n"
         "  bed: {type: lammps_data, file: " +
         file +
         ", species: [bronze, glass], velocity: [0, 0, 0.5]}\n"
         "  integrator: {type: velocity_verlet}\n";
}
}  // namespace

TEST(LammpsData, ReadsSphereAtomsInIdOrderRelativeToTheScenario) {
  TempDir d;
  d.write("data/bed.data", kData);
  auto b = gftest::build(scene("data/bed.data"), d.path());
  b->sim->setup_only();
  const auto& P = b->sim->state().particles;
  ASSERT_EQ(P.size(), 3u);
  EXPECT_EQ(P.species()[0], 0);  // id 2, type 1 = bronze
  EXPECT_DOUBLE_EQ(P.radius()[0], 1e-4);
  EXPECT_EQ(P.position()[1], Vec3(0.7, 0.8, 0.9));  // id 5
  EXPECT_EQ(P.velocity()[1], Vec3(1, 2, 3.5));      // file velocity + offset
  EXPECT_DOUBLE_EQ(P.angular_velocity()[1].z(), 9);
  EXPECT_EQ(P.velocity()[2], Vec3(0, 0, 0.5));
}

TEST(LammpsData, DensityMismatchAndBrokenFilesAreErrors) {
  TempDir d;
  std::string bad = kData;
  bad.replace(bad.find("8900 0.4"), 4, "8000");
  d.write("bad.data", bad);
  try {
    gftest::build(scene("bad.data"), d.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("bad.data line 13: density 8000 for type 1 but species 'bronze' has 8900 kg/m^3"),
        std::string::npos)
        << e.what();
  }
  std::string missing = kData;
  missing.erase(missing.find("5 2 3e-4"), std::string("5 2 3e-4 2525 0.7 0.8 0.9\n").size());
  d.write("short.data", missing);
  EXPECT_THROW(gftest::build(scene("short.data"), d.path()), InputError);
  EXPECT_THROW(gftest::build(scene("nothere.data"), d.path()), InputError);
}

// A header that claims more atoms than the file has room for is refused
// before the atoms are read (a 1e12-atom claim in a 200-byte file), and a
// count that is not a whole number is an input error naming the line
// (std::stoll threw std::out_of_range and std::invalid_argument out of the
// plugin: "granflow: internal error: stoll").
TEST(LammpsData, AtomCountsTheFileCannotHoldOrThatAreNotWholeNumbersAreRefused) {
  TempDir d;
  auto refused = [&](const std::string& count) {
    std::string text = kData;
    text.replace(text.find("3 atoms"), 1, count);
    d.write("bed.data", text);
    try {
      gftest::build(scene("bed.data"), d.path());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string size = std::to_string(std::string(kData).size() + 12);  // "1000000000000" for "3"
  std::string e = refused("1000000000000");
  EXPECT_NE(e.find("bed.data line 3: the header declares 1000000000000 atoms, but this file of " + size +
                   " bytes has room for at most "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("atom lines ('id type diameter density x y z', at least 14 bytes each)"), std::string::npos) << e;
  for (const char* bad : {"99999999999999999999", "-3", "3e0", "3.5"}) {
    e = refused(bad);
    EXPECT_NE(e.find("bed.data line 3: '" + std::string(bad) + " atoms': the atom count must be a whole number >= 0"),
              std::string::npos)
        << bad << ": " << e;
  }
  EXPECT_EQ(refused("3"), "accepted");
}
