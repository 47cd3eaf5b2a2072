// The command line as a user meets it: every kind of bad input gives one
// clear line and a non-zero exit, no crash, and writes nothing.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <thread>

#include <gtest/gtest.h>

#include "granflow/progress.hpp"
#include "granflow/version.hpp"
#include "test_support.hpp"

using gftest::CliResult;
using gftest::run_cli;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {

void expect_clean_failure(const CliResult& r, const std::string& what) {
  EXPECT_EQ(r.status, 1) << what << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("granflow: ", 0), 0u) << what << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": one line expected:\n" << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
}

}  // namespace

// Each file of tests/data/bad is its own test case, named after the file
// (File/BadInput.GivesOneClearErrorAndWritesNothing/<file stem>), so that a
// failure names the input. Its first line is `# expect: REGEX`.
std::vector<std::string> bad_input_files() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(gftest::source_dir() / "tests/data/bad"))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class BadInput : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInput, GivesOneClearErrorAndWritesNothing) {
  const fs::path file = gftest::source_dir() / "tests/data/bad" / GetParam();
  std::string first;
  std::getline(std::ifstream(file) >> std::ws, first);
  ASSERT_EQ(first.rfind("# expect: ", 0), 0u) << file << " lacks its '# expect: REGEX' line";
  const std::regex expect(first.substr(10));
  TempDir cwd;
  CliResult r = run_cli("run --quiet '" + file.string() + "'", cwd.path(), gftest::test_plugin_dir());
  expect_clean_failure(r, file.filename().string());
  EXPECT_TRUE(std::regex_search(r.err, expect)) << file.filename() << "\n  got:  " << r.err << "  want: " << first;
  EXPECT_TRUE(fs::is_empty(cwd.path())) << file.filename() << " left files behind";
}

std::string case_name(const ::testing::TestParamInfo<std::string>& param) {
  std::string n = fs::path(param.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(File, BadInput, ::testing::ValuesIn(bad_input_files()), case_name);

TEST(Cli, TheBadInputCasesAreThere) { EXPECT_GE(bad_input_files().size(), 49u); }

TEST(Cli, UnreadableScenarioFiles) {
  TempDir d;
  CliResult a = run_cli("validate '" + (d.path() / "nothing.yaml").string() + "'");
  expect_clean_failure(a, "missing file");
  EXPECT_NE(a.err.find("nothing.yaml: cannot read scenario file: no such file"), std::string::npos) << a.err;
  CliResult b = run_cli("validate '" + d.path().string() + "'");
  expect_clean_failure(b, "folder");
  EXPECT_NE(b.err.find("not a regular file"), std::string::npos) << b.err;
  CliResult u = run_cli("frobnicate");
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.err.find("unknown command 'frobnicate'"), std::string::npos);
  for (const char* bad : {"two", "-1", "3x", "2000", "+2", " 2", "2.0", "99999999999999999999"}) {
    CliResult t = run_cli(std::string("run --threads '") + bad + "' scene.yaml", d.path());
    EXPECT_EQ(t.status, 2) << bad;
    EXPECT_NE(t.err.find("--threads needs a whole number from 0 (all cores) to 1024, got '" + std::string(bad) + "'"),
              std::string::npos)
        << t.err;
  }
}

// --threads replaces the scene's count, and the performance line says so.
TEST(Cli, ThreadsOptionRunsTheScene) {
  TempDir d;
  const std::string scene = (gftest::source_dir() / "scenarios/examples/free_flight.yaml").string();
  CliResult r = run_cli("run --quiet --threads 2 --output out '" + scene + "'", d.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("particle-steps/s on 2 threads;"), std::string::npos) << r.out;
  CliResult one = run_cli("run --quiet --overwrite --output out '" + scene + "'", d.path());
  EXPECT_NE(one.out.find("particle-steps/s on 1 thread;"), std::string::npos) << one.out;  // the scene's default
}

// An output folder that cannot be made (tests run as root, for whom
// permission bits do not hold; /proc refuses new folders to everyone).
TEST(Cli, AnOutputFolderThatCannotBeMadeIsAClearError) {
  TempDir d;
  const std::string scene = (gftest::source_dir() / "scenarios/examples/free_flight.yaml").string();
  CliResult r = run_cli("run --quiet --output /proc/granflow-not-writable/out '" + scene + "'", d.path());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder '/proc/granflow-not-writable/out'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists("/proc/granflow-not-writable"));
}

TEST(Cli, ASecondRunDoesNotClobberTheFirst) {
  TempDir d;
  const std::string scene = (gftest::source_dir() / "scenarios/examples/free_flight.yaml").string();
  CliResult first = run_cli("run --quiet --output out '" + scene + "'", d.path());
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.out.find("output: " + (d.path() / "out").string()), std::string::npos) << first.out;
  const std::string series = gftest::read_file(d.path() / "out/series.csv");
  ASSERT_FALSE(series.empty());
  const auto stamp = fs::last_write_time(d.path() / "out/series.csv");
  CliResult second = run_cli("run --quiet --output out '" + scene + "'", d.path());
  expect_clean_failure(second, "clobber");
  EXPECT_NE(second.err.find("already holds files (an earlier run?); nothing was written"), std::string::npos)
      << second.err;
  EXPECT_EQ(gftest::read_file(d.path() / "out/series.csv"), series);
  EXPECT_EQ(fs::last_write_time(d.path() / "out/series.csv"), stamp);
  CliResult third = run_cli("run --quiet --overwrite --output out '" + scene + "'", d.path());
  EXPECT_EQ(third.status, 0) << third.err;
}

TEST(Cli, RunPrintsTimingTableAndSavesIt) {
  TempDir d;
  CliResult r = run_cli("run --output o '" + (gftest::source_dir() / "scenarios/examples/fountain.yaml").string() + "'",
                        d.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("where the time went (5000 steps, 4000 particles"), std::string::npos) << r.out;
  const std::string t = gftest::read_file(d.path() / "o/timing.txt");
  // The fountain writes its series every 100 steps: at those 50 steps the
  // second half kick runs there (integrate), at the other 4950 it waits for
  // the next step's fused pass (stages.hpp), and the 50 steps after an output
  // (and the first) start with initial_integrate.
  EXPECT_NE(t.find("integrator             velocity_verlet      fused_integrate          4950"), std::string::npos)
      << t;
  EXPECT_NE(t.find("integrator             velocity_verlet      initial_integrate          50"), std::string::npos)
      << t;
  EXPECT_NE(t.find("integrator             velocity_verlet      integrate                  50"), std::string::npos)
      << t;
  EXPECT_NE(gftest::read_file(d.path() / "o/scenario.resolved.yaml").find("velocity_verlet"), std::string::npos);
}

TEST(Cli, ExampleScenesValidate) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(gftest::source_dir() / "scenarios")) {
    if (e.path().extension() != ".yaml" || e.path().filename().string().starts_with("base")) continue;
    CliResult r = run_cli("validate '" + e.path().string() + "'");
    EXPECT_EQ(r.status, 0) << e.path() << ": " << r.err;
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(Cli, PluginsAndDescribeListWhatIsInstalled) {
  CliResult p = run_cli("plugins");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.out.find("velocity_verlet 1.0.0  (API " + std::to_string(granflow::kPluginApiVersion) + ", "),
            std::string::npos)
      << p.out;
  EXPECT_NE(p.out.find("    gravity  [force]"), std::string::npos) << p.out;
  CliResult d = run_cli("describe lattice");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(
      d.out.find("  count : integer\n      number of particles\n      default: required   allowed: [1, 100000000]"),
      std::string::npos)
      << d.out;
  CliResult bad = run_cli("describe latice");
  expect_clean_failure(bad, "describe");
  EXPECT_NE(bad.err.find("did you mean 'lattice'?"), std::string::npos) << bad.err;
}

TEST(Cli, ScenarioReferenceInDocsIsCurrent) {
  CliResult r = run_cli("reference");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string committed = gftest::read_file(gftest::source_dir() / "docs/scenario-reference.md");
  EXPECT_TRUE(r.out == committed) << "docs/scenario-reference.md is stale: regenerate it with "
                                     "build/bin/granflow reference --output docs/scenario-reference.md";
}

TEST(Cli, TimeStepGuardCanBeOverriddenExplicitlyAndThenWarns) {
  TempDir d;
  std::string scene = gftest::read_file(gftest::source_dir() / "tests/data/bad/time_step_too_large.yaml");
  scene.replace(scene.find("output: never-created}"), 22, "output: out, allow_large_time_step: true}");
  const fs::path file = d.write("allowed.yaml", scene);
  CliResult r = run_cli("run '" + file.string() + "'", d.path());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("granflow: warning: time step 6e-06 s exceeds the limit"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(allowed by allow_large_time_step)"), std::string::npos) << r.err;
}

// Progress on stderr: a plain line per interval when stderr is not a
// terminal (here a file), none with --quiet, and a bad interval refused.
TEST(Cli, ProgressLinesArePlainWhenNotATerminalAndOffWhenQuiet) {
  TempDir d;
  const std::string scene = (gftest::source_dir() / "scenarios/examples/fountain.yaml").string();
  ::setenv("GRANFLOW_PROGRESS_INTERVAL", "0.002", 1);
  CliResult r = run_cli("run --output o '" + scene + "'", d.path());
  CliResult quiet = run_cli("run --quiet --output q '" + scene + "'", d.path());
  ::setenv("GRANFLOW_PROGRESS_INTERVAL", "soon", 1);
  CliResult bad = run_cli("run --output b '" + scene + "'", d.path());
  ::unsetenv("GRANFLOW_PROGRESS_INTERVAL");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::regex line(
      R"(progress: t = [0-9.e+-]+ s of 0\.5 s \([0-9.]+%\), [0-9.e+]+ particle-steps/s, [0-9]+:[0-9]{2}:[0-9]{2} left\n)");
  const auto n = std::distance(std::sregex_iterator(r.err.begin(), r.err.end(), line), std::sregex_iterator());
  EXPECT_GE(n, 2) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no carriage returns in a log";
  EXPECT_EQ(r.out.find("progress:"), std::string::npos) << "progress goes to stderr";
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("progress:"), std::string::npos) << quiet.err;
  expect_clean_failure(bad, "bad progress interval");
  EXPECT_NE(bad.err.find("GRANFLOW_PROGRESS_INTERVAL = 'soon'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d.path() / "b")) << "refused before anything was written";
}

// GRANFLOW_PROFILE_PARALLEL=1 adds the step loop's parallel calls, by call
// site, to timing.txt; unset, no table; another value is refused before
// anything is written.
TEST(Cli, ParallelProfilingWritesTheCallSitesIntoTimingAndABadValueIsRefused) {
  TempDir d;
  const std::string scene = (gftest::source_dir() / "scenarios/examples/fountain.yaml").string();
  ::setenv("GRANFLOW_PROFILE_PARALLEL", "1", 1);
  CliResult on = run_cli("run --quiet --threads 2 --output on '" + scene + "'", d.path());
  ::setenv("GRANFLOW_PROFILE_PARALLEL", "yes", 1);
  CliResult bad = run_cli("run --quiet --output b '" + scene + "'", d.path());
  ::unsetenv("GRANFLOW_PROFILE_PARALLEL");
  CliResult off = run_cli("run --quiet --threads 2 --output off '" + scene + "'", d.path());
  ASSERT_EQ(on.status, 0) << on.err;
  ASSERT_EQ(off.status, 0) << off.err;
  const std::string timing = gftest::read_file(d.path() / "on/timing.txt");
  const auto table = timing.find("parallel calls of the step loop by call site (GRANFLOW_PROFILE_PARALLEL=1; over ");
  ASSERT_NE(table, std::string::npos) << timing;
  // the integrator plugin's particle loop (through parallel_ranges): its own
  // file, line and function, once per call of the integrator (the sum of its
  // rows in the component table above)
  long long integrator_calls = 0;
  const std::regex row(R"(\nintegrator +velocity_verlet +[a-z_]+ +([0-9]+) )");
  for (auto it = std::sregex_iterator(timing.begin(), timing.end(), row); it != std::sregex_iterator(); ++it)
    integrator_calls += std::stoll((*it)[1].str());
  EXPECT_GT(integrator_calls, 4000) << timing;
  std::smatch site;
  const std::string calls = timing.substr(table);
  ASSERT_TRUE(std::regex_search(calls, site, std::regex(R"(\n +([0-9]+) .* velocity_verlet\.cpp:[0-9]+ \(run\)\n)")))
      << timing;
  EXPECT_EQ(std::stoll(site[1].str()), integrator_calls) << timing;
  EXPECT_EQ(gftest::read_file(d.path() / "off/timing.txt").find("parallel calls"), std::string::npos);
  expect_clean_failure(bad, "bad GRANFLOW_PROFILE_PARALLEL");
  EXPECT_NE(bad.err.find("GRANFLOW_PROFILE_PARALLEL = 'yes': expected 1"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d.path() / "b")) << "refused before anything was written";
}

// A restarted run's progress counts its rate and time left from the
// checkpoint's step, not from step 0 (which claimed 20x the real rate).
TEST(Progress, RateOfARestartedRunCountsFromItsFirstStep) {
  ::setenv("GRANFLOW_PROGRESS_INTERVAL", "0.001", 1);
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    granflow::Progress p(true, 0.0, 1.0, 1000, out);
    p.begin(10, 900);
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    p.update(950, 0.95);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::rewind(out);
    char buf[512] = {};
    ASSERT_NE(std::fgets(buf, sizeof buf, out), nullptr);
    const std::string line = buf;
    const auto at = line.find("%), ");
    ASSERT_NE(at, std::string::npos) << line;
    const double rate = std::stod(line.substr(at + 4));
    // 10 particles x 50 steps over at least 20 ms and at most `elapsed`.
    EXPECT_LE(rate, 10.0 * 50 / 0.02) << line;
    EXPECT_GE(rate, 10.0 * 50 / elapsed * 0.99) << line;
  }
  std::fclose(out);
  ::unsetenv("GRANFLOW_PROGRESS_INTERVAL");
}
