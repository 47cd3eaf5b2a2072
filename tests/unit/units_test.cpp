#include <cmath>

#include <gtest/gtest.h>

#include "granflow/units.hpp"

using namespace granflow;

namespace {
double si(const char* text) { return parse_quantity(text).si(); }
Dimension dim(const char* unit) { return parse_unit(unit).dim; }
}  // namespace

TEST(Units, ConvertsScenarioSpellingsToSI) {
  EXPECT_DOUBLE_EQ(si("55 um"), 55e-6);
  EXPECT_DOUBLE_EQ(si("130 Hz"), 130.0);
  EXPECT_DOUBLE_EQ(si("1 bar"), 1e5);
  EXPECT_DOUBLE_EQ(si("2.5e-5 s"), 2.5e-5);
  EXPECT_DOUBLE_EQ(si("0.147 mm"), 0.147e-3);
  EXPECT_DOUBLE_EQ(si("8900 kg/m^3"), 8900.0);
  EXPECT_DOUBLE_EQ(si("2525 g/cm^3"), 2525.0 * 1e-3 / 1e-6);
  EXPECT_DOUBLE_EQ(si("1.8e-5 Pa s"), 1.8e-5);
  EXPECT_DOUBLE_EQ(si("2 ms"), 2e-3);
  EXPECT_DOUBLE_EQ(si("1 min"), 60.0);
  EXPECT_DOUBLE_EQ(si("180 deg"), M_PI);
  EXPECT_DOUBLE_EQ(si("-9.81 m/s^2"), -9.81);
  EXPECT_DOUBLE_EQ(si("20"), 20.0);  // plain number: already SI
}

TEST(Units, DimensionsAreCheckedNotJustNames) {
  EXPECT_EQ(dim("N/m"), dim("kg s^-2"));
  EXPECT_EQ(dim("Pa s"), dim("kg/m/s"));
  EXPECT_EQ(dim("Hz"), dim("1/s"));
  EXPECT_EQ(dim("J"), dim("N m"));
  EXPECT_FALSE(dim("m/s").dimensionless());
  EXPECT_TRUE(dim("rad").dimensionless());
  EXPECT_TRUE(dim("").dimensionless());
  EXPECT_EQ(dim("m/s^2").str(), "m s^-2");
  EXPECT_EQ(dim("kg/m^3").str(), "m^-3 kg");
}

TEST(Units, RejectsWhatIsNotANumberWithAUnit) {
  for (const char* bad :
       {"", "abc", "5 furlongs", "1e400", "nan", "inf", "0x10", "5 m^", "5 m//s", "5 m/", "5 e", "1.2.3 m", "--5"}) {
    EXPECT_THROW(parse_quantity(bad), std::invalid_argument) << bad;
  }
  try {
    parse_quantity("3 mph");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown unit symbol 'mph'"), std::string::npos) << e.what();
  }
}
