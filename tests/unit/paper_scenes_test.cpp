// The scenes of SPEC.md §6 as files (scenarios/paper/): each one is there,
// each `granflow validate`s (its own test case, named after the file), and
// each is built on base.yaml, so the reference parameters live in one place.
// Validation reads every file, loads the plugins, checks every parameter and
// builds every component; it runs nothing, so the large scenes cost nothing.
#include <algorithm>
#include <cctype>

#include <gtest/gtest.h>

#include "granflow/scenario.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kPaper = gftest::source_dir() / "scenarios/paper";

// Files that are fragments to `include:`, not scenes: named base_*.yaml, the
// convention Cli.ExampleScenesValidate also skips by (base.yaml itself is a scene).
bool is_fragment(const fs::path& p) { return p.filename().string().starts_with("base_"); }

std::vector<std::string> scene_files() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(kPaper))
    if (e.path().extension() == ".yaml" && !is_fragment(e.path()))
      out.push_back(fs::relative(e.path(), kPaper).string());
  std::sort(out.begin(), out.end());
  return out;
}

class PaperScene : public ::testing::TestWithParam<std::string> {};

std::string case_name(const ::testing::TestParamInfo<std::string>& param) {
  std::string n = param.param.substr(0, param.param.size() - 5);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

}  // namespace

TEST_P(PaperScene, Validates) {
  const fs::path file = kPaper / GetParam();
  gftest::TempDir cwd;
  auto r = gftest::run_cli("validate '" + file.string() + "'", cwd.path());
  EXPECT_EQ(r.status, 0) << GetParam() << ": " << r.err;
  EXPECT_NE(r.out.find(": valid ("), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(cwd.path()));
}

TEST_P(PaperScene, IsBuiltOnBaseYaml) {
  const auto sc = granflow::load_scenario(kPaper / GetParam());
  const bool on_base = std::any_of(sc.files.begin(), sc.files.end(), [](const fs::path& f) {
    return fs::weakly_canonical(f) == fs::weakly_canonical(kPaper / "base.yaml");
  });
  EXPECT_TRUE(on_base) << GetParam() << " does not extend base.yaml (directly or through another scene)";
}

INSTANTIATE_TEST_SUITE_P(File, PaperScene, ::testing::ValuesIn(scene_files()), case_name);

// SPEC §6, item by item, and the file (or files) that express it.
TEST(PaperScenes, EverySceneOfSpec6HasItsFile) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> spec = {
      {"phase-diagram scan at Gamma 9 (a sweep over the frequency), 55 Hz / 11, 130 Hz / 10",
       {"scan_G9.yaml", "air_55Hz_G11.yaml", "air_130Hz_G10.yaml"}},
      {"vacuum; porous bottom only, top only, both",
       {"vacuum_55Hz_G11.yaml", "porous_bottom_55Hz_G11.yaml", "porous_top_55Hz_G11.yaml",
        "porous_both_55Hz_G11.yaml"}},
      {"gas pressure 100 bar", {"air_100bar_55Hz_G11.yaml"}},
      {"larger particles: 0.5, 1.5, 2 mm",
       {"large_0.5mm_55Hz_G11.yaml", "large_1.5mm_55Hz_G11.yaml", "large_2mm_55Hz_G11.yaml"}},
      {"friction mu_pp, mu_pw in {0, 0.1, 0.4} at 130 Hz / 10 (a sweep); off on some walls",
       {"friction_130Hz_G10.yaml", "friction_off_large_faces_130Hz_G10.yaml"}},
      {"restitution per species pair (0.2 / 0.4 / 0.6) and 0.995",
       {"restitution_pairs_55Hz_G11.yaml", "restitution_0995_55Hz_G11.yaml"}},
      {"box width 8.25 and 16.5 mm; bed height 3.2, 6.5, 9.7, 19.5 mm",
       {"wide_16.5mm_55Hz_G11.yaml", "bed_3.2mm_55Hz_G11.yaml", "bed_9.7mm_55Hz_G11.yaml", "bed_19.5mm_55Hz_G11.yaml"}},
      {"3D box 4.4 x 4.4 mm", {"box3d_4.4mm_55Hz_G11.yaml"}},
      {"glass at 1000 kg/m^3", {"glass_1000_55Hz_G11.yaml"}},
      {"mass splitting", {"mass_splitting_55Hz_G11.yaml"}},
      {"segregated initial states: bronze on top, sandwich",
       {"start_bronze_on_top_130Hz_G10.yaml", "start_sandwich_55Hz_G11.yaml"}},
      {"zero gravity in a 16 mm box", {"zero_gravity_55Hz_G11.yaml"}},
      {"three species at 55/11, 130/10, 75/9; 9.5 mm bed at 125/9",
       {"three_species_55Hz_G11.yaml", "three_species_130Hz_G10.yaml", "three_species_75Hz_G9.yaml",
        "three_species_9.5mm_125Hz_G9.yaml"}},
  };
  for (const auto& [item, files] : spec)
    for (const auto& f : files) EXPECT_TRUE(fs::exists(kPaper / f)) << item << ": " << f << " is missing";
}
