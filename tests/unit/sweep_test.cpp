// `granflow run --set` and `granflow sweep`: a value set from the command
// line reaches the physics (a particle in free flight ends where its
// velocity, set from outside, takes it), a wrong key is named with a
// suggestion, and a sweep runs every point of its grid, collects one CSV,
// draws its phase diagram, and resumes without redoing a finished run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

using gftest::csv_rows;
using gftest::run_cli;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {

// One glass particle in free flight (no gravity, no walls) from z = 1 mm
// for 0.01 s; scalar_series writes its height at the end.
const char* kFlight =
    "simulation: {time_step: 1e-5 s, end_time: 0.01 s}\n"
    "species: {glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  p:\n    type: particle_list\n    particles:\n"
    "      - {species: glass, radius: 55 um, position: [0, 0, 1 mm], velocity: [0, 0, 0.1]}\n"
    "  integrator: {type: velocity_verlet}\n"
    "  series: {type: scalar_series, every: 1000}\n";

// A small bed in a shaken box, classified: 200 particles, 2000 steps.
const char* kShaken =
    "simulation: {time_step: 1e-6 s, end_time: 0.002 s, checkpoint: {every: 1000, keep: 2}}\n"
    "species: {bronze: {density: 8900 kg/m^3}, glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  gravity: {type: gravity}\n"
    "  box: {type: vibrating_box, hi: [1 mm, 0.65 mm, 6 mm], frequency: 55 Hz, gamma: 2}\n"
    "  bed:\n    type: random_mixed\n    region_min: [0, 0, 0]\n    region_max: [1 mm, 0.65 mm, 4 mm]\n"
    "    groups: [{species: bronze, count: 50, radius: 55 um}, {species: glass, count: 150, radius: 55 um}]\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0.1}\n"
    "  integrator: {type: symplectic_euler}\n"
    "  segregation: {type: segregation, every: 100, bins: 5}\n";

// The last row's mean height of glass in a run's series.csv.
double final_height(const fs::path& run) {
  std::ifstream f(run / "series.csv");
  std::string header, line, last;
  std::getline(f, header);
  while (std::getline(f, line)) last = line;
  std::vector<std::string> names, cells;
  std::stringstream h(header), r(last);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  for (std::string c; std::getline(r, c, ',');) cells.push_back(c);
  for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k)
    if (names[k] == "mean_z_glass") return std::stod(cells[k]);
  return NAN;
}

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

}  // namespace

// z(T) = z0 + v T: 1 mm + 0.3 m/s x 0.01 s = 4 mm with the velocity set
// from the command line (the file says 0.1 m/s: 2 mm).
TEST(RunSet, AValueSetOnTheCommandLineReachesThePhysics) {
  TempDir d;
  std::ofstream(d.path() / "flight.yaml") << kFlight;
  auto r = run_cli("run flight.yaml --quiet --output plain", d.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(final_height(d.path() / "plain"), 2e-3, 1e-9);
  r = run_cli("run flight.yaml --quiet --output set --set 'components.p.particles.0.velocity=[0, 0, 30 cm/s]'",
              d.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(final_height(d.path() / "set"), 4e-3, 1e-9);
}

TEST(RunSet, AWrongKeyOrPathIsNamedWithWhatWouldBeValid) {
  TempDir d;
  std::ofstream(d.path() / "flight.yaml") << kFlight;
  struct Case {
    std::string set, expect;
  };
  const Case cases[] = {
      {"simulation.end_tme=1", "--set simulation.end_tme: unknown key 'end_tme'"},
      {"simulation.end_tme=1", "did you mean 'end_time'?"},
      {"components.p.particles.1.radius=1", "is a list of 1 item: '1' is not an index from 0 to 0"},
      {"simulation.end_time.x=1", "'simulation.end_time' is a single value (flight.yaml:1:"},
      {"simulation.end_time", "is not KEY=VALUE"},
      {"simulation.end_time=-1 s", "value -1 s is out of range"},
  };
  for (const auto& c : cases) {
    auto r = run_cli("validate flight.yaml --set '" + c.set + "'", d.path());
    EXPECT_EQ(r.status, 1) << c.set;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.set << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(d.path() / "runs"));  // nothing written
}

// Two velocities, one per point (a value with commas inside brackets); each
// point's run ends at its own height; the CSV has a row per point.
TEST(Sweep, EveryPointRunsWithItsValueAndIsCollected) {
  TempDir d;
  std::ofstream(d.path() / "flight.yaml") << kFlight;
  auto r = run_cli(
      "sweep flight.yaml --output sw --jobs 2 --vary 'components.p.particles.0.velocity=[0, 0, 0.1],[0, 0, 0.2]'",
      d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto rows = csv_rows(d.path() / "sw/sweep.csv");
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0][0], "point");
  EXPECT_EQ(rows[0][1], "components.p.particles.0.velocity");
  const double expected[] = {2e-3, 3e-3};
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(rows[k][2], "done") << rows[k][0];
    EXPECT_NEAR(final_height(d.path() / "sw" / rows[k].back()), expected[k - 1], 1e-9) << rows[k][0];
    EXPECT_GT(std::stod(rows[k][7]), 0) << "particle-steps/s of " << rows[k][0];
  }
  EXPECT_EQ(rows[1][1], "[0, 0, 0.1]");
  EXPECT_FALSE(fs::exists(d.path() / "sw/phase_diagram.svg"));  // (not shaken: no diagram)
}

// Linked keys move together (a stiffness and the step scaled to it, here a
// velocity and the flight time): two points, not four, each ending at
// z0 + v T with its own pair; the CSV has a column per key. A value with
// the wrong number of parts is refused before anything runs.
TEST(Sweep, LinkedKeysMoveTogether) {
  TempDir d;
  std::ofstream(d.path() / "flight.yaml") << kFlight;
  auto r = run_cli(
      "sweep flight.yaml --output sw --jobs 2 --vary "
      "'components.p.particles.0.velocity,simulation.end_time=[0, 0, 0.1]:0.01 s,[0, 0, 0.2]:0.02 s'",
      d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto rows = csv_rows(d.path() / "sw/sweep.csv");
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0][1], "components.p.particles.0.velocity");
  EXPECT_EQ(rows[0][2], "simulation.end_time");
  const double expected[] = {1e-3 + 0.1 * 0.01, 1e-3 + 0.2 * 0.02};
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(rows[k][3], "done") << rows[k][0];
    EXPECT_NEAR(final_height(d.path() / "sw" / rows[k].back()), expected[k - 1], 1e-9) << rows[k][0];
  }
  EXPECT_EQ(rows[2][2], "0.02 s");

  r = run_cli(
      "sweep flight.yaml --output bad --vary 'components.p.particles.0.velocity,simulation.end_time=[0, 0, 0.1]'",
      d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("has 1 part(s) for 2 linked keys"), std::string::npos) << r.err;
  r = run_cli("sweep flight.yaml --output bad --vary simulation.end_time,simulation.end_time=1:2", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is given twice"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path() / "bad"));
}

// A shaken, classified scene: the outcome per point, the phase diagram;
// run again, finished runs are kept as they are, an unfinished one continues
// from its checkpoint; a different grid in the same folder is refused.
TEST(Sweep, ResumesWithoutRedoingAFinishedRunAndDrawsThePhaseDiagram) {
  TempDir d;
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  const std::string sweep =
      "sweep bed.yaml --output sw --vary components.box.frequency=50,100 --vary 'components.box.gamma=2,3'";
  auto r = run_cli(sweep, d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  auto rows = csv_rows(d.path() / "sw/sweep.csv");
  ASSERT_EQ(rows.size(), 5u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][3], "done");
    EXPECT_TRUE(rows[k][4] == "mixed" || rows[k][4] == "top" || rows[k][4] == "middle" || rows[k][4] == "bottom")
        << rows[k][4];
    EXPECT_EQ(rows[k][10], rows[k][2]);  // the gamma column: the box's
  }
  EXPECT_EQ(rows[3][9], "100");  // frequency of point 2 (100 Hz, Gamma 2)
  const std::string svg = gftest::read_file(d.path() / "sw/phase_diagram.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("frequency f [Hz]"), std::string::npos);

  // Point 3 loses its end (as if killed after its checkpoint at step 1000).
  const fs::path p0 = d.path() / "sw" / rows[1].back(), p3 = d.path() / "sw" / rows[4].back();
  const auto kept = mtime(p0 / "timing.txt");
  fs::remove(p3 / "timing.txt");
  fs::remove(p3 / "checkpoint_0000002000.h5");
  r = run_cli(sweep, d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("(3 already done)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("continued from checkpoint_"), std::string::npos) << r.out;
  EXPECT_EQ(mtime(p0 / "timing.txt"), kept);  // not run again
  EXPECT_TRUE(fs::exists(p3 / "timing.txt"));
  rows = csv_rows(d.path() / "sw/sweep.csv");
  EXPECT_EQ(rows[4][3], "done");
  // Its wall time is the run's over both legs (the first up to the
  // checkpoint the second continued from), not the two processes' sum.
  const std::string log = gftest::read_file(d.path() / "sw/logs" / (rows[4].back() + ".log"));
  const auto legs = log.find("run wall time: ");
  ASSERT_NE(legs, std::string::npos) << log;
  const double run_wall = std::stod(log.substr(legs + std::strlen("run wall time: ")));
  EXPECT_NEAR(std::stod(rows[4][7]), run_wall, 1e-3 * run_wall) << rows[4][7];

  r = run_cli("sweep bed.yaml --output sw --vary components.box.frequency=50,150", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("records another sweep"), std::string::npos) << r.err;
}

// --keep: the finished points' small files (no snapshots, no checkpoints)
// in KEEP; a new sweep folder (another machine, a clone with KEEP committed)
// takes them from there without running them; a changed scene or an
// unfinished run beside a kept one is refused.
TEST(Sweep, KeptPointsGoOnInAnotherFolderWithoutRunningAgain) {
  TempDir d;
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  const std::string grid = " --vary components.box.frequency=50,100 --keep kept";
  auto r = run_cli("sweep bed.yaml --output first" + grid, d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto first = csv_rows(d.path() / "first/sweep.csv");
  ASSERT_EQ(first.size(), 3u);
  for (std::size_t k = 1; k < first.size(); ++k) {
    const fs::path kept = d.path() / "kept" / first[k].back();
    for (const char* f : {"scenario.resolved.yaml", "timing.txt", "segregation.txt"})
      EXPECT_TRUE(fs::exists(kept / f)) << kept / f;
    EXPECT_EQ(gftest::read_file(kept / "segregation.txt"),
              gftest::read_file(d.path() / "first" / first[k].back() / "segregation.txt"));
    EXPECT_TRUE(fs::exists(d.path() / "kept/logs" / (first[k].back() + ".log")));
    for (const auto& e : fs::directory_iterator(kept)) EXPECT_NE(e.path().extension(), ".h5") << e.path();
  }
  EXPECT_TRUE(fs::exists(d.path() / "kept/sweep.csv"));
  EXPECT_TRUE(fs::exists(d.path() / "kept/phase_diagram.svg"));

  // Another folder, the same KEEP: nothing runs, the same results come back.
  r = run_cli("sweep bed.yaml --output second" + grid, d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("(2 already done)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("sweep: started"), std::string::npos) << r.out;
  const auto second = csv_rows(d.path() / "second/sweep.csv");
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t k = 1; k < first.size(); ++k) {
    EXPECT_EQ(second[k], first[k]);  // outcome, index, wall time and rate from the kept files and log
    EXPECT_FALSE(fs::exists(d.path() / "second" / first[k].back() / "particles.h5"));
  }

  // A kept point from another scene is refused, naming the line.
  std::string changed = kShaken;
  changed.replace(changed.find("restitution: 0.9"), 16, "restitution: 0.8");
  std::ofstream(d.path() / "bed.yaml") << changed;
  r = run_cli("sweep bed.yaml --output third" + grid, d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("was run from another scene"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("restitution: 0.9"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path() / "third"));  // refused before anything was written

  // An unfinished run in the folder beside a finished kept one: refused.
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  fs::remove(d.path() / "first" / first[1].back() / "timing.txt");
  r = run_cli("sweep bed.yaml --output first" + grid, d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("an unfinished one"), std::string::npos) << r.err;
}

// Shell: wait (up to 2 minutes) until the sweep in the background has said
// it started its run.
const std::string kWhenStarted =
    "for i in $(seq 1200); do grep -q 'sweep: started' out 2>/dev/null && break; sleep 0.1; done; ";

// A sweep stopped by a signal (SIGTERM to the sweep alone, as `kill PID` or
// a batch system sends it) stops its runs with the same signal and waits
// for them: no run goes on writing into the folder unwatched, where a later
// sweep would start a second one. sweep.csv says which point was stopped,
// in the --keep folder too, made then although no point had finished. (The
// signal is sent once the run has started, not after fixed seconds, which
// a loaded machine may not give it.)
TEST(Sweep, AStopSignalStopsItsRunsToo) {
  TempDir d;
  std::string scene = kShaken;
  scene.replace(scene.find("end_time: 0.002 s"), 17, "end_time: 0.5 s");  // (many seconds)
  std::ofstream(d.path() / "bed.yaml") << scene;
  const std::string cmd = "cd '" + d.path().string() + "' || exit 1; (GRANFLOW_CONFIG=/nonexistent exec '" +
                          GRANFLOW_EXE +
                          "' sweep bed.yaml --output sw --keep kept --vary components.box.frequency=50 --threads 1 "
                          "> out 2> err) & pid=$!; " +
                          kWhenStarted + "sleep 0.5; kill -TERM $pid; wait $pid; echo $? > rc";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(gftest::read_file(d.path() / "rc"), "143\n");  // 128 + SIGTERM
  const std::string out = gftest::read_file(d.path() / "out");
  EXPECT_NE(out.find("sweep: started 0_frequency=50"), std::string::npos) << out;
  EXPECT_NE(out.find("sweep: stopped by signal 15; 1 run(s) stopped"), std::string::npos) << out;
  EXPECT_EQ(gftest::read_file(d.path() / "err"), "");
  // No process left working in this test's folder (the runs' paths are relative to it).
  int left = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
    std::error_code ec;
    if (fs::read_symlink(e.path() / "cwd", ec) == d.path()) ++left;
  }
  EXPECT_EQ(left, 0);
  const auto rows = csv_rows(d.path() / "sw/sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][2], "stopped (signal 15)");  // (point, frequency, status, ...)
  EXPECT_EQ(csv_rows(d.path() / "kept/sweep.csv"), rows);
  EXPECT_FALSE(fs::exists(d.path() / "kept" / rows[1].back()));  // (an unfinished point is not kept)
  EXPECT_NE(gftest::read_file(d.path() / "sw/logs" / (rows[1].back() + ".log")).find("stopped by signal 15"),
            std::string::npos);
}

// A stop signal the sweep was started ignoring (SIGHUP under nohup) stays
// ignored by the sweep and its runs; SIGTERM still stops both.
TEST(Sweep, AnIgnoredHangupStaysIgnored) {
  TempDir d;
  std::string scene = kShaken;
  scene.replace(scene.find("end_time: 0.002 s"), 17, "end_time: 0.5 s");  // (many seconds)
  std::ofstream(d.path() / "bed.yaml") << scene;
  const std::string cmd = "cd '" + d.path().string() +
                          "' || exit 1; (trap '' HUP; GRANFLOW_CONFIG=/nonexistent exec '" + GRANFLOW_EXE +
                          "' sweep bed.yaml --output sw --vary components.box.frequency=50 --threads 1 > out 2> err) & "
                          "pid=$!; " +
                          kWhenStarted + "kill -HUP $pid; sleep 1; kill -TERM $pid; wait $pid; echo $? > rc";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string out = gftest::read_file(d.path() / "out");
  EXPECT_EQ(gftest::read_file(d.path() / "rc"), "143\n") << out;  // 128 + SIGTERM: the hangup did not stop it
  EXPECT_NE(out.find("sweep: stopped by signal 15; 1 run(s) stopped"), std::string::npos) << out;
  const auto rows = csv_rows(d.path() / "sw/sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][2], "stopped (signal 15)");
}

// A stop signal that comes after the last run ended, while sweep.csv and
// the phase diagram are written, is said and ends the sweep with its
// status, not drained unseen. Made certain here: the sweep starts with a
// SIGTERM blocked and pending, and every point is already kept, so the
// sweep has no run to wait for and meets the signal only at its end.
TEST(Sweep, AStopSignalAfterTheLastRunIsSaidNotDropped) {
  TempDir d;
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  const std::vector<std::string> grid = {
      "--vary", "components.box.frequency=50,100", "--vary", "components.box.gamma=2", "--keep", "kept"};
  std::string command = "sweep bed.yaml --output first";
  for (const auto& g : grid) command += " " + g;
  auto r = run_cli(command, d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // Everything the child needs is made before fork (between fork and exec
  // only async-signal-safe calls: this process may have threads).
  const std::string dir = d.path().string();
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string var = *e;
    if (var.rfind("GRANFLOW_CONFIG=", 0) != 0 && var.rfind("GRANFLOW_PLUGIN_PATH=", 0) != 0) env.push_back(var);
  }
  env.emplace_back("GRANFLOW_CONFIG=/nonexistent/granflow-config.yaml");
  std::vector<char*> envp;
  envp.reserve(env.size() + 1);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = {GRANFLOW_EXE, "sweep", "bed.yaml", "--output", "second"};
  args.insert(args.end(), grid.begin(), grid.end());
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    sigprocmask(SIG_BLOCK, &term, nullptr);
    raise(SIGTERM);  // pending: execve keeps both the mask and the pending signal
    if (chdir(dir.c_str()) != 0) _exit(90);
    const int out = open("out", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || dup2(out, 1) < 0) _exit(91);
    execve(GRANFLOW_EXE, argv.data(), envp.data());
    _exit(92);
  }
  int ws = 0;
  ASSERT_EQ(waitpid(child, &ws, 0), child);
  const std::string out = gftest::read_file(d.path() / "out");
  ASSERT_TRUE(WIFEXITED(ws)) << out;
  EXPECT_EQ(WEXITSTATUS(ws), 143) << out;  // 128 + SIGTERM
  EXPECT_NE(out.find("(2 already done)"), std::string::npos) << out;
  EXPECT_NE(out.find("sweep: stopped by signal 15 after its last run had ended; sweep.csv and the phase diagram "
                     "are complete"),
            std::string::npos)
      << out;
  const auto rows = csv_rows(d.path() / "second/sweep.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows, csv_rows(d.path() / "first/sweep.csv"));
  EXPECT_TRUE(fs::exists(d.path() / "second/phase_diagram.svg"));
}

// A bad value fails before any run starts, naming the point.
TEST(Sweep, ABadValueIsRefusedBeforeAnythingRuns) {
  TempDir d;
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  auto r = run_cli("sweep bed.yaml --output sw --vary components.box.frequency=50,-5", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("(in the sweep's point components.box.frequency=-5)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path() / "sw"));
  r = run_cli("sweep bed.yaml --vary components.box.frequency=", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is not KEY=V1,V2"), std::string::npos) << r.err;
  r = run_cli("sweep bed.yaml", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("needs at least one --vary"), std::string::npos) << r.err;
  // Counts are read as `run --threads` reads them (apps/granflow/cli_numbers.hpp).
  for (const char* option : {"--jobs", "--threads"})
    for (const char* bad : {"0", "two", "3x", "+2", " 2", "2000", "99999999999999999999"}) {
      r = run_cli(std::string("sweep bed.yaml --vary components.box.frequency=50 ") + option + " '" + bad + "'",
                  d.path());
      EXPECT_EQ(r.status, 1) << option << " " << bad;
      EXPECT_NE(r.err.find(std::string(option) + " needs a whole number from 1 to 1024, got '" + bad + "'"),
                std::string::npos)
          << r.err;
    }
  EXPECT_FALSE(fs::exists(d.path() / "sw"));
}

// The --set values are part of the scene a checkpoint belongs to: a restart
// without them is refused, saying so; with them it continues.
TEST(RunSet, ARestartNeedsTheSameSetValues) {
  TempDir d;
  std::ofstream(d.path() / "bed.yaml") << kShaken;
  auto r = run_cli("run bed.yaml --quiet --output o --set components.box.frequency=75Hz", d.path());
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_cli("run bed.yaml --quiet --restart o/checkpoint_0000001000.h5", d.path());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'    frequency: 75Hz'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the same --set values"), std::string::npos) << r.err;
  r = run_cli("run bed.yaml --quiet --restart o/checkpoint_0000001000.h5 --set components.box.frequency=75Hz",
              d.path());
  EXPECT_EQ(r.status, 0) << r.err;
}
