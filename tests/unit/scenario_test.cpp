#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {
std::string load_error(const fs::path& file) {
  try {
    load_scenario(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, ExtendsAndIncludeMergeMapsDeepAndDerivedWins) {
  TempDir d;
  d.write("species.yaml", "species:\n  glass: {density: 2525}\n  bronze: {density: 8900}\n");
  d.write("base.yaml",
          "include: [species.yaml]\nsimulation: {time_step: 1e-4, end_time: 1, seed: 3}\n"
          "components:\n  shaker: {type: x, frequency: 55 Hz, gamma: 11}\n  g: {type: gravity}\n");
  fs::path scene = d.write("sub/scene.yaml",
                           "extends: ../base.yaml\nsimulation: {end_time: 2}\n"
                           "components:\n  shaker: {frequency: 130 Hz}\n  extra: {type: y}\n");
  Scenario s = load_scenario(scene);
  ASSERT_EQ(s.files.size(), 3u);
  const YNode* sim = s.root.find("simulation");
  EXPECT_EQ(sim->find("end_time")->scalar, "2");      // derived wins
  EXPECT_EQ(sim->find("time_step")->scalar, "1e-4");  // base kept
  const YNode* shaker = s.root.find("components")->find("shaker");
  EXPECT_EQ(shaker->find("frequency")->scalar, "130 Hz");
  EXPECT_EQ(shaker->find("gamma")->scalar, "11");
  EXPECT_EQ(shaker->find("frequency")->location.file, scene.string());  // points at the file that set it
  EXPECT_EQ(shaker->find("gamma")->location.file, (d.path() / "base.yaml").string());
  // Order: the base's components first, new ones appended.
  const auto& e = s.root.find("components")->entries;
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].key, "shaker");
  EXPECT_EQ(e[2].key, "extra");
  EXPECT_EQ(s.root.find("species")->entries.size(), 2u);
  EXPECT_EQ(s.root.find("extends"), nullptr);
}

TEST(Scenario, IncludeCycleIsNamed) {
  TempDir d;
  d.write("a.yaml", "extends: b.yaml\n");
  d.write("b.yaml", "include: [c.yaml]\n");
  d.write("c.yaml", "extends: a.yaml\n");
  std::string e = load_error(d.path() / "a.yaml");
  EXPECT_NE(e.find("c.yaml:1:10: include cycle: a.yaml -> b.yaml -> c.yaml -> a.yaml"), std::string::npos) << e;
  d.write("self.yaml", "include: self.yaml\n");
  EXPECT_NE(load_error(d.path() / "self.yaml").find("include cycle: self.yaml -> self.yaml"), std::string::npos);
}

TEST(Scenario, MissingOrUnreadableFilesAreReportedWhereTheyWereNamed) {
  TempDir d;
  fs::path s = d.write("s.yaml", "simulation: {}\nextends: nothere.yaml\n");
  std::string e = load_error(s);
  EXPECT_NE(e.find("s.yaml:2:10: cannot use '"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
  EXPECT_NE(load_error(d.path() / "absent.yaml").find("absent.yaml: cannot read scenario file: no such file"),
            std::string::npos);
  EXPECT_NE(load_error(d.path()).find("not a regular file"), std::string::npos);
  fs::path dev = d.write("dev.yaml", "include: /dev/zero\n");
  EXPECT_NE(load_error(dev).find("not a regular file"), std::string::npos);
  fs::path bin = d.write("bin.yaml", std::string("a: 1\n\0\0", 7));
  EXPECT_NE(load_error(bin).find("NUL"), std::string::npos);
}

TEST(Scenario, MalformedYamlGivesTheLine) {
  TempDir d;
  std::string e = load_error(d.write("bad.yaml", "simulation:\n  time_step: [1, 2\n  end_time: 3\n"));
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
  EXPECT_NE(load_error(d.write("dup.yaml", "a: 1\nb: 2\na: 3\n")).find("dup.yaml:3:1: duplicate key 'a'"),
            std::string::npos);
  EXPECT_NE(load_error(d.write("two.yaml", "a: 1\n---\nb: 2\n")).find("more than one YAML document"),
            std::string::npos);
  EXPECT_EQ(load_error(d.write("one.yaml", "# c\n---\na: 1\n")), "");  // a leading marker is one document
  // yaml-cpp 0.7 stops silently at a stray ',' (and LoadAll would loop forever).
  EXPECT_NE(load_error(d.write("comma.yaml", ", x}\na: 1\n")).find("malformed YAML"), std::string::npos)
      << load_error(d.path() / "comma.yaml");
  EXPECT_NE(load_error(d.write("list.yaml", "- a\n- b\n")).find("must be a map of sections"), std::string::npos);
  EXPECT_NE(load_error(d.write("tag.yaml", "a: !include x.yaml\n")).find("YAML tag '!include' is not supported"),
            std::string::npos);
  EXPECT_NE(load_error(d.write("key.yaml", "[a]: 1\n")).find("map keys must be plain names"), std::string::npos);
}

TEST(Scenario, AliasBombIsRefusedNotExpanded) {
  std::string y = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  std::string prev = "a";
  for (int i = 0; i < 8; ++i) {
    std::string name = "l" + std::to_string(i);
    y += name + ": &" + name + " [";
    for (int k = 0; k < 10; ++k) y += (k ? ", *" : "*") + prev;
    y += "]\n";
    prev = name;
  }
  try {
    parse_yaml_text(y, "bomb.yaml");
    FAIL() << "expanded 10^9 nodes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("document too large"), std::string::npos);
  }
}

TEST(Scenario, ResolvedTreeWritesBackAsYaml) {
  YNode n = parse_yaml_text("a: {b: [1, 2 m], c: 'x y'}\nd: ~\n", "t.yaml");
  YNode back = parse_yaml_text(to_yaml(n), "back.yaml");
  EXPECT_EQ(back.find("a")->find("b")->items[1].scalar, "2 m");
  EXPECT_EQ(back.find("a")->find("c")->scalar, "x y");
  EXPECT_TRUE(back.find("d")->is_null());
}
