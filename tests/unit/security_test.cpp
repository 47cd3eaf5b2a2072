// Running a scene someone sent you (docs/security.md): plugin code only from
// trusted folders, writes only inside the output folder and never over files
// granflow did not write, and scenes too large for the machine refused at
// validate time.
#include <cstdlib>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using gftest::CliResult;
using gftest::run_cli;
using gftest::TempDir;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A scene that uses the test plugin `harmonic_spring` (found by its component name).
std::string spring_scene(const std::string& plugins_block) {
  return plugins_block +
         "simulation: {time_step: 1e-4 s, end_time: 1e-3 s, output: out}\n"
         "species: {glass: {density: 2500 kg/m^3}}\n"
         "components:\n"
         "  p: {type: lattice, species: glass, count: 8, radius: 1 mm, region_min: [0, 0, 0], region_max: [1 cm, 1 cm, "
         "1 cm]}\n"
         "  spring: {type: harmonic_spring, stiffness: 1 N/m}\n"
         "  integrator: {type: symplectic_euler}\n";
}

// A folder next to the scene holding a plugin, as a downloaded scene would bring it.
fs::path bring_plugin(const TempDir& d, const std::string& folder) {
  fs::path dir = d.path() / folder;
  fs::create_directories(dir);
  fs::copy_file(gftest::test_plugin_dir() / "granflow_harmonic_spring.so", dir / "granflow_harmonic_spring.so");
  return dir;
}

void expect_one_line_error(const CliResult& r, const std::string& part) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.rfind("granflow: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
}

TEST(ScenePlugins, AFolderTheSceneNamesIsRefusedUntilTheUserTrustsIt) {
  TempDir d;
  const fs::path dir = bring_plugin(d, "plugins");
  const fs::path scene = d.write("scene.yaml", spring_scene("plugins: {paths: [plugins]}\n"));
  for (const char* cmd : {"validate", "run --quiet"}) {
    CliResult r = run_cli(std::string(cmd) + " " + q(scene), d.path());
    expect_one_line_error(r, scene.string() + ":1:18: '" + scene.string() + "' asks to load plugins from the folder '" +
                                 dir.string() + "' (`plugins: paths:`), which is not a trusted plugin folder");
    EXPECT_NE(r.err.find("run with --allow-scene-plugins, or add the folder to GRANFLOW_PLUGIN_PATH, to "
                         "--plugin-path DIR, or to `plugin_paths:` in "),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(d.path() / "out")) << "a refused scene wrote its output folder";
  // Each way the user can say they trust it.
  EXPECT_EQ(run_cli("validate --allow-scene-plugins " + q(scene), d.path()).status, 0);
  EXPECT_EQ(run_cli("validate --plugin-path " + q(dir) + " " + q(scene), d.path()).status, 0);
  EXPECT_EQ(run_cli("validate " + q(scene), d.path(), dir).status, 0);  // GRANFLOW_PLUGIN_PATH
  const fs::path config = d.write("config/granflow.yaml", "plugin_paths: [../plugins]\n");
  setenv("GRANFLOW_TEST_CONFIG", config.c_str(), 1);
  CliResult c = run_cli("validate " + q(scene), d.path());
  unsetenv("GRANFLOW_TEST_CONFIG");
  EXPECT_EQ(c.status, 0) << c.err;
  // A folder inside a trusted one is trusted.
  EXPECT_EQ(run_cli("validate --plugin-path " + q(d.path()) + " " + q(scene), d.path()).status, 0);
}

TEST(ScenePlugins, AFileTheSceneLoadsIsRefusedOutsideTheTrustedFolders) {
  TempDir d;
  const fs::path dir = bring_plugin(d, "plugins");
  const fs::path scene =
      d.write("scene.yaml", spring_scene("plugins: {load: [plugins/granflow_harmonic_spring.so]}\n"));
  expect_one_line_error(run_cli("validate " + q(scene), d.path()),
                        "asks to load the plugin file '" + (dir / "granflow_harmonic_spring.so").string() +
                            "' (`plugins: load:`), which is not in a trusted plugin folder");
  EXPECT_EQ(run_cli("validate --allow-scene-plugins " + q(scene), d.path()).status, 0);
  EXPECT_EQ(run_cli("validate --plugin-path " + q(dir) + " " + q(scene), d.path()).status, 0);
}

TEST(ScenePlugins, DotDotCannotClimbOutOfATrustedFolder) {
  TempDir d;
  fs::create_directories(d.path() / "trusted");
  const fs::path evil = bring_plugin(d, "evil");
  const fs::path scene = d.write("trusted/scene.yaml", spring_scene("plugins: {paths: [../evil]}\n"));
  expect_one_line_error(run_cli("validate --plugin-path " + q(d.path() / "trusted") + " " + q(scene), d.path()),
                        "asks to load plugins from the folder '" + evil.string() + "'");
}

TEST(ScenePlugins, ALinkOutOfATrustedFolderIsRefused) {
  TempDir d;
  const fs::path outside = bring_plugin(d, "outside");
  fs::create_directories(d.path() / "trusted");
  fs::create_symlink(outside / "granflow_harmonic_spring.so", d.path() / "trusted/granflow_harmonic_spring.so");
  const fs::path scene = d.write("scene.yaml", spring_scene(""));
  CliResult r = run_cli("validate --plugin-path " + q(d.path() / "trusted") + " " + q(scene), d.path());
  expect_one_line_error(r, "plugin file '" + (d.path() / "trusted/granflow_harmonic_spring.so").string() +
                               "' is a link to '" + (outside / "granflow_harmonic_spring.so").string() +
                               "', outside the trusted plugin folders");
  // A link that stays inside the trusted folders is fine.
  EXPECT_EQ(
      run_cli("validate --plugin-path " + q(d.path() / "trusted") + " --plugin-path " + q(outside) + " " + q(scene),
              d.path())
          .status,
      0);
}

TEST(UserConfig, AMalformedConfigFileIsNamedWithItsLine) {
  TempDir d;
  const fs::path config = d.write("config.yaml", "plugin_paths: [a]\nmemory_limt: 5\n");
  const fs::path scene = d.write("scene.yaml", spring_scene(""));
  setenv("GRANFLOW_TEST_CONFIG", config.c_str(), 1);
  CliResult r = run_cli("validate --plugin-path " + q(gftest::test_plugin_dir()) + " " + q(scene), d.path());
  unsetenv("GRANFLOW_TEST_CONFIG");
  expect_one_line_error(r, config.string() + ":2:1: ");
  EXPECT_NE(r.err.find("memory_limit"), std::string::npos) << r.err;  // the did-you-mean
}

// ---- writing ------------------------------------------------------------------------

std::string small_scene(const std::string& simulation_extra, const std::string& writer_file = "series.csv") {
  return "simulation: {time_step: 1e-4 s, end_time: 1e-3 s" + simulation_extra +
         "}\n"
         "species: {glass: {density: 2500 kg/m^3}}\n"
         "components:\n"
         "  p: {type: lattice, species: glass, count: 8, radius: 1 mm, region_min: [0, 0, 0], region_max: [1 cm, 1 cm, "
         "1 cm]}\n"
         "  gravity: {type: gravity}\n"
         "  integrator: {type: symplectic_euler}\n"
         "  series: {type: scalar_series, every: 5, file: '" +
         writer_file + "'}\n";
}

TEST(SceneOutput, AScenePointingOutsideItsFolderAndTheWorkingDirectoryIsRefused) {
  TempDir d, elsewhere;
  fs::create_directories(d.path() / "work");
  for (const std::string& out : {elsewhere.path().string(), std::string("../../x"), std::string("/tmp")}) {
    const fs::path scene = d.write("scenes/s.yaml", small_scene(", output: '" + out + "'"));
    CliResult r = run_cli("validate " + q(scene), d.path() / "work");
    expect_one_line_error(r, "is outside both the working directory (" + (d.path() / "work").string() +
                                 ") and the scene's folder (" + (d.path() / "scenes").string() + ")");
    EXPECT_NE(r.err.find("pass --output DIR on the command line"), std::string::npos) << r.err;
  }
  // Below the scene's folder or the working directory: fine; anywhere with --output.
  const fs::path scene = d.write("scenes/s.yaml", small_scene(", output: runs/a"));
  EXPECT_EQ(run_cli("run --quiet " + q(scene), d.path() / "work").status, 0);
  EXPECT_TRUE(fs::exists(d.path() / "work/runs/a/series.csv"));
  const fs::path away = d.write("scenes/away.yaml", small_scene(", output: '" + elsewhere.path().string() + "/r'"));
  EXPECT_EQ(run_cli("run --quiet " + q(away) + " --output " + q(elsewhere.path() / "r"), d.path() / "work").status, 0);
  EXPECT_TRUE(fs::exists(elsewhere.path() / "r/series.csv"));
}

TEST(SceneOutput, AWriterFileNameMustStayInTheFolder) {
  TempDir d;
  for (const char* name : {"../x.csv", ".granflow-run", "sub/x.csv"}) {
    const fs::path scene = d.write("s.yaml", small_scene(", output: out", name));
    CliResult r = run_cli("run --quiet " + q(scene), d.path());
    EXPECT_NE(r.status, 0) << name;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d.path() / "x.csv"));
  }
}

TEST(SceneOutput, OverwriteReplacesOnlyWhatAnEarlierRunWrote) {
  TempDir d;
  const fs::path scene = d.write("s.yaml", small_scene(", output: out, overwrite: true"));
  // A folder of the user's own files, no run marker: refused, untouched.
  d.write("out/thesis.tex", "mine\n");
  expect_one_line_error(run_cli("run --quiet " + q(scene), d.path()), "holds files but no .granflow-run marker");
  EXPECT_EQ(gftest::read_file(d.path() / "out/thesis.tex"), "mine\n");
  EXPECT_FALSE(fs::exists(d.path() / "out/series.csv"));
  fs::remove(d.path() / "out/thesis.tex");
  // An earlier run, with a file of the user's added to its folder: the run's
  // files are replaced, the user's stays.
  ASSERT_EQ(run_cli("run --quiet " + q(scene), d.path()).status, 0);
  d.write("out/notes.txt", "mine\n");
  d.write("out/series.csv.bak", "mine\n");
  ASSERT_EQ(run_cli("run --quiet " + q(scene), d.path()).status, 0);
  EXPECT_EQ(gftest::read_file(d.path() / "out/notes.txt"), "mine\n");
  EXPECT_EQ(gftest::read_file(d.path() / "out/series.csv.bak"), "mine\n");
  EXPECT_NE(gftest::read_file(d.path() / "out/series.csv").find("time"), std::string::npos);
  // A file the run would write that no run recorded: refused, untouched.
  const std::string marker = gftest::read_file(d.path() / "out/.granflow-run");
  std::string edited = marker;
  edited.erase(edited.find("series.csv\n"), 11);
  d.write("out/.granflow-run", edited);
  d.write("out/series.csv", "mine\n");
  CliResult r = run_cli("run --quiet " + q(scene), d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("refusing to write 'out/series.csv': the file exists and no granflow run wrote it"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(gftest::read_file(d.path() / "out/series.csv"), "mine\n");
  // A link in a run's folder is never followed, even where the marker names it.
  d.write("out/.granflow-run", marker);
  fs::remove(d.path() / "out/series.csv");
  const fs::path target = d.write("precious.txt", "mine\n");
  fs::create_symlink(target, d.path() / "out/series.csv");
  r = run_cli("run --quiet " + q(scene), d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("(it is a link)"), std::string::npos) << r.err;
  EXPECT_EQ(gftest::read_file(target), "mine\n");
}

TEST(SceneOutput, ARestartContinuesOnlyARunsOwnFolder) {
  TempDir d;
  const fs::path scene = d.write("s.yaml", small_scene(", output: out, checkpoint: {every: 5}"));
  ASSERT_EQ(run_cli("run --quiet " + q(scene), d.path()).status, 0);
  const fs::path ckpt = d.path() / "out/checkpoint_0000000005.h5";
  ASSERT_TRUE(fs::exists(ckpt));
  EXPECT_EQ(run_cli("run --quiet " + q(scene) + " --restart " + q(ckpt), d.path()).status, 0);
  // The same checkpoint in a folder of the user's own (no marker): refused, nothing touched.
  fs::create_directories(d.path() / "mine");
  fs::copy_file(ckpt, d.path() / "mine/c.h5");
  d.write("mine/series.csv", "mine\n");
  CliResult r = run_cli("run --quiet " + q(scene) + " --restart " + q(d.path() / "mine/c.h5"), d.path());
  expect_one_line_error(r, "has no .granflow-run marker, so it is not a granflow run folder");
  EXPECT_EQ(gftest::read_file(d.path() / "mine/series.csv"), "mine\n");
}

// ---- resources ------------------------------------------------------------------------

TEST(SceneResources, MoreMemoryThanTheMachineHasIsRefusedAtValidate) {
  TempDir d;
  const fs::path scene = d.write("big.yaml",
                                 "simulation: {time_step: 1e-6 s, end_time: 1e-3 s, output: out}\n"
                                 "species: {glass: {density: 2500 kg/m^3}}\n"
                                 "components:\n"
                                 "  p: {type: lattice, species: glass, count: 100000000, radius: 1 um, region_min: [0, "
                                 "0, 0], region_max: [1 m, 1 m, 1 m]}\n"
                                 "  integrator: {type: symplectic_euler}\n");
  CliResult r = run_cli("validate " + q(scene), d.path());
  expect_one_line_error(r,
                        "the scene would need about 150.06 GB of memory (the core: 100000000 particles x 1500 bytes");
  // (this machine's figure depends on the machine; the user's limit does not)
  const fs::path config = d.write("config.yaml", "memory_limit: 1e8\n");
  const fs::path small = d.write("small.yaml",
                                 "simulation: {time_step: 1e-6 s, end_time: 1e-3 s, output: out}\n"
                                 "species: {glass: {density: 2500 kg/m^3}}\n"
                                 "components:\n"
                                 "  p: {type: lattice, species: glass, count: 30000, radius: 1 um, region_min: [0, 0, "
                                 "0], region_max: [1 m, 1 m, 1 m]}\n"
                                 "  integrator: {type: symplectic_euler}\n");
  EXPECT_EQ(run_cli("validate " + q(small), d.path()).status, 0);
  setenv("GRANFLOW_TEST_CONFIG", config.c_str(), 1);
  r = run_cli("validate " + q(small), d.path());
  unsetenv("GRANFLOW_TEST_CONFIG");
  expect_one_line_error(r, "the scene would need about 0.11 GB of memory");
  EXPECT_NE(r.err.find("more than the 0.1 GB limit (memory_limit in " + config.string() + ")"), std::string::npos)
      << r.err;
}

TEST(SceneResources, MoreOutputThanTheDiskHoldsIsRefusedAtValidate) {
  TempDir d;
  const fs::path scene = d.write("long.yaml",
                                 "simulation: {time_step: 1e-6 s, end_time: 100 s, output: out}\n"
                                 "species: {glass: {density: 2500 kg/m^3}}\n"
                                 "components:\n"
                                 "  p: {type: lattice, species: glass, count: 100000, radius: 1 um, region_min: [0, 0, "
                                 "0], region_max: [1 m, 1 m, 1 m]}\n"
                                 "  integrator: {type: symplectic_euler}\n"
                                 "  h5: {type: hdf5, every: 1}\n");
  CliResult r = run_cli("validate " + q(scene), d.path());
  expect_one_line_error(r,
                        "the run would write about 920000.02 GB (writer 'h5' (hdf5): 100000002 snapshots x 100000 "
                        "particles x 92 bytes), more than the ");
  EXPECT_NE(r.err.find("free on the disk of 'out'; write fewer snapshots"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path() / "out"));
}

}  // namespace
