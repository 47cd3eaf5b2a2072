#include <gtest/gtest.h>

#include "granflow/parameters.hpp"

using namespace granflow;

namespace {

ParamSchema contact_schema() {
  ParamSchema s("test contact law");
  s.number("stiffness", "N/m").make_required().above(0).describe("normal stiffness");
  s.number("restitution").default_number(0.97).at_least(0).at_most(1).describe("normal restitution");
  s.number("friction").default_number(0.1).at_least(0).describe("Coulomb friction");
  s.integer("history").default_integer(3).at_least(0);
  s.boolean("rolling").default_bool(false);
  s.enumeration("model", {"linear", "hertz"}).default_string("linear");
  s.vector3("g", "m/s^2").default_vec3({0, 0, -9.81});
  s.list("radii", ParamType::Number, "m").items(1, 3);
  ParamSchema wall("a wall");
  wall.string("name").make_required();
  wall.number("friction").default_number(0.1).at_least(0);
  s.list_of_blocks("walls", wall);
  ParamSchema inner("inner");
  inner.number("frequency", "Hz").make_required().above(0);
  s.block("shake", inner);
  return s;
}

Parameters check(const std::string& yaml) {
  return validate_parameters(contact_schema(), parse_yaml_text(yaml, "scene.yaml"),
                             {"component 'lsd' (linear_spring_dashpot)", "lsd"});
}

// Runs the validation and returns the error text (empty when it passed).
std::string error_of(const std::string& yaml) {
  try {
    check(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Parameters, FillsDefaultsAndConvertsUnits) {
  Parameters p = check("stiffness: 20 N/m\nshake: {frequency: 130 Hz}\nradii: [55 um, 60 um]\n");
  EXPECT_DOUBLE_EQ(p.number("stiffness"), 20.0);
  EXPECT_DOUBLE_EQ(p.number("restitution"), 0.97);
  EXPECT_EQ(p.integer("history"), 3);
  EXPECT_FALSE(p.flag("rolling"));
  EXPECT_EQ(p.string("model"), "linear");
  EXPECT_DOUBLE_EQ(p.vec3("g").z(), -9.81);
  EXPECT_DOUBLE_EQ(p.block("shake").number("frequency"), 130.0);
  ASSERT_EQ(p.numbers("radii").size(), 2u);
  EXPECT_DOUBLE_EQ(p.numbers("radii")[1], 60e-6);
  EXPECT_TRUE(p.given("stiffness"));
  EXPECT_FALSE(p.given("friction"));
  EXPECT_FALSE(p.has("walls"));
}

TEST(Parameters, UnknownKeySuggestsTheClosestAndNamesTheLine) {
  std::string e = error_of("stiffness: 20\nfricton: 0.3\n");
  EXPECT_EQ(
      e, "scene.yaml:2:1: unknown key 'fricton' in component 'lsd' (linear_spring_dashpot): did you mean 'friction'?");
  std::string far = error_of("stiffness: 20\nzzzzzzzz: 1\n");
  EXPECT_NE(far.find("valid keys are: stiffness, restitution"), std::string::npos) << far;
}

TEST(Parameters, WrongTypeWrongUnitOutOfRangeMissing) {
  EXPECT_NE(error_of("stiffness: soft\n")
                .find("scene.yaml:1:12: parameter 'stiffness' of component 'lsd' (linear_spring_dashpot): 'soft' is "
                      "not a number"),
            std::string::npos);
  EXPECT_NE(
      error_of("stiffness: 20 m/s\n").find("'20 m/s' has dimension [m s^-1] but the parameter is in N/m [kg s^-2]"),
      std::string::npos)
      << error_of("stiffness: 20 m/s\n");
  EXPECT_NE(error_of("stiffness: 20\nrestitution: 1.5\n").find("scene.yaml:2:14: parameter 'restitution'"),
            std::string::npos);
  EXPECT_NE(error_of("stiffness: 20\nrestitution: 1.5\n").find("out of range; allowed: [0, 1]"), std::string::npos);
  EXPECT_NE(error_of("stiffness: -1\n").find("allowed: > 0"), std::string::npos);
  EXPECT_NE(
      error_of("restitution: 0.5\n").find("missing required parameter 'stiffness' (number [N/m]: normal stiffness)"),
      std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\nhistory: 2.5\n").find("expected an integer, got '2.5'"), std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\nrolling: maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\nmodel: herz\n").find("'herz' is not one of {linear, hertz}; did you mean 'hertz'?"),
            std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\ng: [0, 0]\n").find("expected a list of 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\ng: [0, 0, -9.81 Hz]\n").find("has dimension [s^-1]"), std::string::npos);
  EXPECT_NE(error_of("stiffness: 1\nradii: []\n").find("has 0 items; allowed: 1-3 items"), std::string::npos);
  EXPECT_NE(error_of("stiffness: [1, 2]\n").find("expected a number in N/m, got a list"), std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2\n").find("expected a map of parameters, got a list"), std::string::npos);
}

TEST(Parameters, NestedBlocksReportTheirOwnLocation) {
  std::string e = error_of("stiffness: 1\nwalls:\n  - {name: bottom}\n  - {name: top, friction: -2}\n");
  EXPECT_NE(e.find("scene.yaml:4:27: parameter 'friction' of component 'lsd' (linear_spring_dashpot), walls item 2"),
            std::string::npos)
      << e;
  std::string m = error_of("stiffness: 1\nshake: {}\n");
  EXPECT_NE(m.find("missing required parameter 'frequency'"), std::string::npos) << m;
  EXPECT_NE(error_of("stiffness: 1\nshake: {frequncy: 3}\n").find("did you mean 'frequency'?"), std::string::npos);
}

TEST(Parameters, ReadingAnUndeclaredNameIsAProgrammingError) {
  Parameters p = check("stiffness: 20\nshake: {frequency: 1}\n");
  EXPECT_THROW(p.number("stifness"), std::logic_error);
  EXPECT_THROW(p.integer("stiffness"), std::logic_error);  // wrong type
  EXPECT_THROW(p.numbers("radii"), std::logic_error);      // no value, no default
}

TEST(Parameters, DeclarationsDocumentThemselves) {
  std::string md = schema_markdown(contact_schema());
  EXPECT_NE(md.find("| `stiffness` | number [N/m] | required | > 0 | normal stiffness |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `restitution` | number | 0.97 | [0, 1] | normal restitution |"), std::string::npos) << md;
  EXPECT_NE(md.find("`walls[].friction`"), std::string::npos) << md;
  EXPECT_THROW(ParamSchema().number("x", "furlong"), std::invalid_argument);
}
