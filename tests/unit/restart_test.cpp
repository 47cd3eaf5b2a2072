// Checkpoints and restart, as a user meets them through the command line: a
// run killed while it writes a checkpoint leaves the previous one readable,
// a restart from it reaches a result bit-identical to the uninterrupted run
// (every particle field, the series CSV, the HDF5 snapshots and series), and
// every bad checkpoint is a clear error that writes nothing.
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>

#include "granflow/checkpoint.hpp"
#include "test_support.hpp"

using gftest::CliResult;
using gftest::run_cli;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {

// Contacts with friction (the tangential history matters), a vibrating box
// (walls moving, wall history), random insertion (the RNG), threads from the
// caller; 1200 steps with a checkpoint every 300.
std::string scene(int threads, const std::string& friction = "0.5") {
  return "simulation:\n"
         "  time_step: 2.08e-6 s\n"
         "  end_time: 2.496e-3 s\n"
         "  seed: 5\n"
         "  threads: " +
         std::to_string(threads) +
         "\n"
         "  checkpoint: {every: 300, keep: 2}\n"
         "species:\n"
         "  bronze: {density: 8900 kg/m^3}\n"
         "  glass: {density: 2525 kg/m^3}\n"
         "components:\n"
         "  fill:\n"
         "    type: random_mixed\n"
         "    region_min: [0, 0, 0]\n"
         "    region_max: [1 mm, 0.4 mm, 1.6 mm]\n"
         "    groups:\n"
         "      - {species: bronze, count: 60, radius: 55 um, sigma: 7.5 um}\n"
         "      - {species: glass, count: 120, radius: 55 um, sigma: 7.5 um}\n"
         "  gravity: {type: gravity}\n"
         "  box: {type: vibrating_box, hi: [1 mm, 0.4 mm, 3 mm], frequency: 55 Hz, gamma: 11}\n"
         "  contact:\n"
         "    type: linear_spring_dashpot\n"
         "    stiffness: 20 N/m\n"
         "    restitution: 0.9\n"
         "    tangential_restitution: 0.5\n"
         "    friction: " +
         friction +
         "\n"
         "    skin: 10 um\n"
         "  integrator: {type: velocity_verlet}\n"
         "  watchdog: {type: watchdog, every: 50}\n"
         "  seg: {type: segregation, every: 25, bins: 4}\n"  // its history must carry over too
         "  walls: {type: wall_contacts, every: 5}\n"        // and its totals
         "  series: {type: scalar_series, every: 25}\n"
         "  h5: {type: hdf5, every: 5, snapshot_every: 30}\n";  // more often than seg: its vectors are restored
}

std::string ckpt(long long step) {
  char b[48];
  std::snprintf(b, sizeof b, "checkpoint_%010lld.h5", step);
  return b;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Every dataset of an HDF5 file as doubles, by path (ids and steps convert exactly).
herr_t collect(hid_t root, const char* name, const H5L_info_t*, void* op) {
  auto* out = static_cast<std::map<std::string, std::vector<double>>*>(op);
  hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (H5Iget_type(o) == H5I_DATASET) {
    hid_t t = H5Dget_type(o);
    if (H5Tget_class(t) != H5T_STRING) {
      hid_t s = H5Dget_space(o);
      std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
      if (!v.empty()) H5Dread(o, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      (*out)[name] = v;
      H5Sclose(s);
    }
    H5Tclose(t);
  }
  H5Oclose(o);
  return 0;
}
std::map<std::string, std::vector<double>> h5_datasets(const fs::path& file) {
  std::map<std::string, std::vector<double>> out;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return out;
  H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, collect, &out);
  H5Fclose(f);
  return out;
}

// Equal bit for bit (NaN included: a diagnostic is NaN before its first value).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Particle fields by id, compared with ==.
void expect_same_particles(const granflow::CheckpointData& a, const granflow::CheckpointData& b) {
  const auto& ida = a.at("particles/id").i64;
  const auto& idb = b.at("particles/id").i64;
  ASSERT_EQ(ida.size(), idb.size());
  std::map<std::int64_t, std::size_t> row_b;
  for (std::size_t k = 0; k < idb.size(); ++k) row_b[idb[k]] = k;
  int fields = 0;
  for (const char* f : {"position", "velocity", "angular_velocity", "force", "torque", "radius", "mass_gravity",
                        "mass_collision", "mass_gas", "inertia", "species"}) {
    const auto& va = a.at(std::string("particles/") + f);
    const auto& vb = b.at(std::string("particles/") + f);
    const std::size_t c = va.columns;
    for (std::size_t k = 0; k < ida.size(); ++k) {
      const std::size_t kb = row_b.at(ida[k]);
      for (std::size_t j = 0; j < c; ++j) {
        if (va.kind == granflow::CheckpointValue::Kind::f64)
          ASSERT_EQ(va.f64[k * c + j], vb.f64[kb * c + j]) << f << " of particle " << ida[k];
        else
          ASSERT_EQ(va.i64[k * c + j], vb.i64[kb * c + j]) << f << " of particle " << ida[k];
      }
    }
    ++fields;
  }
  EXPECT_EQ(fields, 11);
}

class Restart : public ::testing::TestWithParam<int> {
 protected:
  // Threads that sleep at barriers instead of spinning: the results do not
  // depend on it, and on a busy 2-core machine spinning makes a 0.5 s run take 3.
  void SetUp() override { ::setenv("OMP_WAIT_POLICY", "passive", 1); }
};

TEST_P(Restart, KilledWhileWritingACheckpointThenRestartedIsBitIdentical) {
  const int threads = GetParam();
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(threads));
  const fs::path a = d.path() / "a", b = d.path() / "b";

  CliResult straight = run_cli("run --quiet " + q(file) + " --output " + q(a));
  ASSERT_EQ(straight.status, 0) << straight.err;
  // keep: 2, and one at the end (step 1200)
  EXPECT_TRUE(fs::exists(a / ckpt(900)));
  EXPECT_TRUE(fs::exists(a / ckpt(1200)));
  EXPECT_FALSE(fs::exists(a / ckpt(600)));

  // Killed (SIGKILL) half way through writing its third checkpoint (step 900).
  ::setenv("GRANFLOW_TEST_KILL_IN_CHECKPOINT", "3", 1);
  CliResult killed = run_cli("run --quiet " + q(file) + " --output " + q(b));
  ::unsetenv("GRANFLOW_TEST_KILL_IN_CHECKPOINT");
  ASSERT_EQ(killed.status, 128 + 9) << killed.err;
  EXPECT_TRUE(fs::exists(b / (ckpt(900) + ".tmp"))) << "killed before the temporary file was written";
  EXPECT_FALSE(fs::exists(b / ckpt(900)));
  ASSERT_TRUE(fs::exists(b / ckpt(600)));
  EXPECT_TRUE(fs::exists(b / ckpt(300)));
  // The previous checkpoint is whole and readable.
  const granflow::CheckpointData at600 = granflow::read_checkpoint_file((b / ckpt(600)).string());
  EXPECT_EQ(at600.at("clock/step").i64.at(0), 600);
  // The killed run got further than the checkpoint: its rows after it must not be duplicated.
  EXPECT_GT(gftest::read_file(b / "series.csv").size(), 0u);

  // Continues in the checkpoint's folder (which holds files; no --overwrite needed).
  CliResult resumed = run_cli("run --quiet " + q(file) + " --restart " + q(b / ckpt(600)));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(b / (ckpt(900) + ".tmp")));
  EXPECT_FALSE(fs::exists(b / ckpt(300)));  // keep: 2, counting the killed run's earlier ones
  EXPECT_FALSE(fs::exists(b / ckpt(600)));
  ASSERT_TRUE(fs::exists(b / ckpt(1200)));

  // The end states: every particle field by id, and everything else the checkpoint holds.
  const auto end_a = granflow::read_checkpoint_file((a / ckpt(1200)).string());
  const auto end_b = granflow::read_checkpoint_file((b / ckpt(1200)).string());
  expect_same_particles(end_a, end_b);
  EXPECT_GT(end_a.at("neighbors/builds").i64.at(0), 10) << "the test should rebuild the neighbour list often";
  std::size_t touching = 0;
  for (auto f : end_a.at("contact_history/in_contact").u8) touching += f;
  EXPECT_GT(touching, 20u) << "the test should have many contacts";
  for (const auto& [key, v] : end_a) {
    if (key == "provenance/start_time" || key == "clock/wall") continue;  // (the clocks of two runs)
    ASSERT_TRUE(end_b.count(key)) << key;
    const auto& w = end_b.at(key);
    EXPECT_TRUE(v.f64 == w.f64 && v.i64 == w.i64 && v.u32 == w.u32 && v.u8 == w.u8 && v.text == w.text) << key;
  }
  // The series CSV, byte for byte (no row lost or written twice).
  const std::string csv_a = gftest::read_file(a / "series.csv");
  EXPECT_EQ(csv_a, gftest::read_file(b / "series.csv"));
  EXPECT_EQ(std::count(csv_a.begin(), csv_a.end(), '\n'), 1 + 1200 / 25 + 1);
  // The HDF5 file: the same snapshots and series, every dataset equal.
  const auto h5a = h5_datasets(a / "particles.h5"), h5b = h5_datasets(b / "particles.h5");
  EXPECT_EQ(h5a.size(), h5b.size());
  EXPECT_TRUE(h5a.count("snapshots/000008/position"));  // (calls at 0, 5, ..., 1200: every 30th, and the final)
  for (const auto& [path, v] : h5a) {
    ASSERT_TRUE(h5b.count(path)) << path;
    EXPECT_TRUE(same_bits(v, h5b.at(path))) << path;
  }
  EXPECT_EQ(h5a.at("series/time").size(), 1200u / 5 + 1);
  const std::string xmf = gftest::read_file(b / "particles.xmf");
  EXPECT_EQ(xmf, gftest::read_file(a / "particles.xmf"));
}

// Fused passes (granflow/stages.hpp): where velocity Verlet's second half
// kick, or symplectic Euler's whole pass, waits for the next step's fused
// pass, the result is the separate passes' bit for bit. A checkpoint makes
// the core apply a waiting pass on its own (the separate pass), so a run with
// a checkpoint every 7 steps (most of them between this scene's outputs,
// which come every 5) takes the separate path where the other takes the
// fused one; their end states must be equal.
TEST_P(Restart, FusedKicksGiveTheSeparatePassesBits) {
  const int threads = GetParam();
  for (const std::string integrator : {"velocity_verlet", "symplectic_euler"}) {
    SCOPED_TRACE(integrator);
    TempDir d;
    std::string text = scene(threads);
    const std::string every300 = "checkpoint: {every: 300, keep: 2}", vv = "integrator: {type: velocity_verlet}";
    text.replace(text.find(vv), vv.size(), "integrator: {type: " + integrator + "}");
    std::string often = text, rare = text;
    often.replace(often.find(every300), every300.size(), "checkpoint: {every: 7, keep: 1, at_end: true}");
    rare.replace(rare.find(every300), every300.size(), "checkpoint: {every: 1200, keep: 1}");
    const fs::path fo = d.write("often.yaml", often), fr = d.write("rare.yaml", rare);
    const fs::path a = d.path() / "often", b = d.path() / "rare";
    CliResult ra = run_cli("run --quiet " + q(fo) + " --output " + q(a));
    ASSERT_EQ(ra.status, 0) << ra.err;
    CliResult rb = run_cli("run --quiet " + q(fr) + " --output " + q(b));
    ASSERT_EQ(rb.status, 0) << rb.err;
    // The fused pass ran: at 4 of every 5 steps in both runs.
    const std::string timing = gftest::read_file(b / "timing.txt");
    EXPECT_EQ(gftest::calls_in(timing, "integrator", "fused_integrate", integrator), 960) << timing;
    const auto end_a = granflow::read_checkpoint_file((a / ckpt(1200)).string());
    const auto end_b = granflow::read_checkpoint_file((b / ckpt(1200)).string());
    expect_same_particles(end_a, end_b);
    EXPECT_EQ(gftest::read_file(a / "series.csv"), gftest::read_file(b / "series.csv"));
    const auto h5a = h5_datasets(a / "particles.h5"), h5b = h5_datasets(b / "particles.h5");
    EXPECT_EQ(h5a.size(), h5b.size());
    for (const auto& [path, v] : h5a) {
      ASSERT_TRUE(h5b.count(path)) << path;
      EXPECT_TRUE(same_bits(v, h5b.at(path))) << path;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, Restart, ::testing::Values(1, 2));

void expect_refused(const CliResult& r, const std::string& what, const std::string& message) {
  EXPECT_EQ(r.status, 1) << what << ": " << r.err;
  EXPECT_EQ(r.err.rfind("granflow: error: ", 0), 0u) << what << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": one line expected:\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << what << ": " << r.err;
}

// Every file in a run folder, by name, with its bytes: a refused restart must leave them as they were.
std::map<std::string, std::string> folder_bytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename()] = gftest::read_file(e.path());
  return files;
}

TEST(RestartRefuses, BadCheckpointsWithAClearErrorAndDamageNothing) {
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(1));
  const fs::path a = d.path() / "a";
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(a)).status, 0);
  const fs::path good = a / ckpt(1200);
  const auto before = folder_bytes(a);

  // Truncated: the first half of a good checkpoint.
  {
    const std::string bytes = gftest::read_file(good);
    std::ofstream(d.path() / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(d.path() / "truncated.h5") + " --output " + q(a)),
                 "truncated", "truncated.h5: cannot read the checkpoint (truncated or damaged?)");
  // Not a checkpoint: the run's own HDF5 output, and a text file.
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(a / "particles.h5")), "particles.h5",
                 "particles.h5: not a granflow checkpoint (an HDF5 file without the attribute format");
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(a / "series.csv")), "csv",
                 "series.csv: not a granflow checkpoint (not an HDF5 file)");
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(a / "nothing.h5")), "missing",
                 "nothing.h5: no such checkpoint file");
  // Another scene: the friction changed.
  const fs::path other = d.write("other.yaml", scene(1, "0.4"));
  expect_refused(run_cli("run --quiet " + q(other) + " --restart " + q(good)), "other scene",
                 "the checkpoint was written for another scene");
  {
    CliResult r = run_cli("run --quiet " + q(other) + " --restart " + q(good));
    EXPECT_NE(r.err.find("the checkpoint has '    friction: 0.5', "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("other.yaml has '    friction: 0.4'"), std::string::npos) << r.err;
  }
  // Another thread count.
  expect_refused(run_cli("run --quiet --threads 2 " + q(file) + " --restart " + q(good)), "threads",
                 "was written by a run on 1 thread(s), this run would use 2 (the order of summation differs between "
                 "counts); restart with --threads 1");
  // Another version: the same checkpoint with its version string replaced.
  {
    const fs::path copy = d.path() / "old_version.h5";
    fs::copy_file(good, copy);
    hid_t f = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Ldelete(f, "provenance/granflow_version", H5P_DEFAULT);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    hid_t s = H5Screate(H5S_SCALAR);
    hid_t ds = H5Dcreate2(f, "provenance/granflow_version", t, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* v = "0.0.1";
    H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
    H5Dclose(ds);
    H5Sclose(s);
    H5Tclose(t);
    H5Fclose(f);
    expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(copy) + " --output " + q(a)), "version",
                   "the checkpoint was written by granflow 0.0.1 (build ");
  }
  // The run's wall time so far not a time: -1 and NaN.
  for (const double bad : {-1.0, std::nan("")}) {
    const fs::path copy = d.path() / "bad_wall.h5";
    fs::remove(copy);
    fs::copy_file(good, copy);
    hid_t f = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t ds = H5Dopen2(f, "clock/wall", H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &bad);
    H5Dclose(ds);
    H5Fclose(f);
    expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(copy) + " --output " + q(a)), "clock/wall",
                   "clock/wall, the wall seconds of the run's earlier legs, must be a finite number >= 0");
  }
  EXPECT_TRUE(before == folder_bytes(a)) << "a refused restart changed the run's folder";
  // --restart needs its argument.
  EXPECT_EQ(run_cli("run " + q(file) + " --restart").status, 2);
}

// A restart into a folder whose particles.h5 is not the one the run had
// written at the checkpoint (another run's, shorter; or one missing a
// snapshot the checkpoint lists) is refused before any file changes: the
// writer would otherwise cut or pad that file to the checkpoint's counts.
TEST(RestartRefuses, AParticlesFileThatIsNotTheRunsOwnIsLeftAsItWas) {
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(1));
  const fs::path a = d.path() / "a", c = d.path() / "c", e = d.path() / "e";
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(a)).status, 0);
  // c: a shorter run's particles.h5 (300 steps), beside a's series.csv (so that only the HDF5 file differs).
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --set simulation.end_time=6.24e-4 --output " + q(c)).status, 0);
  fs::copy_file(a / "series.csv", c / "series.csv", fs::copy_options::overwrite_existing);
  // e: a's folder with one snapshot removed.
  fs::copy(a, e);
  {
    hid_t f = H5Fopen((e / "particles.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "snapshots/000001", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  const auto c_before = folder_bytes(c), e_before = folder_bytes(e);
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(a / ckpt(900)) + " --output " + q(c)), "shorter",
                 "component 'h5' (hdf5): " + (c / "particles.h5").string() +
                     " holds 61 series rows, the checkpoint counts 181, not what this run had written at "
                     "the checkpoint: a restart continues the run's own files; give its folder with "
                     "--output DIR");
  expect_refused(run_cli("run --quiet " + q(file) + " --restart " + q(a / ckpt(900)) + " --output " + q(e)),
                 "a snapshot missing",
                 (e / "particles.h5").string() + " lacks snapshot 000001 that the checkpoint lists");
  EXPECT_TRUE(c_before == folder_bytes(c)) << "a refused restart changed the folder";
  EXPECT_TRUE(e_before == folder_bytes(e)) << "a refused restart changed the folder";
}

// A restart from the checkpoint at the end finishes again to the same files.
TEST(RestartRefuses, NothingIsLeftToRunFromTheLastCheckpoint) {
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(1));
  const fs::path a = d.path() / "a";
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(a)).status, 0);
  const std::string csv = gftest::read_file(a / "series.csv");
  const auto h5 = h5_datasets(a / "particles.h5");
  CliResult r = run_cli("run --quiet " + q(file) + " --restart " + q(a / ckpt(1200)));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(csv, gftest::read_file(a / "series.csv"));
  const auto again = h5_datasets(a / "particles.h5");
  ASSERT_EQ(h5.size(), again.size());
  for (const auto& [path, v] : h5) EXPECT_TRUE(again.count(path) && same_bits(v, again.at(path))) << path;
}

// A finished run goes on when restarted with a later end_time (the only
// line of the scene that may change): it ends as a run straight to that
// time, bit for bit, and its folder records the new end. A checkpoint
// already past the new end_time is refused, and nothing is written.
TEST(Restart, AFinishedRunGoesOnToALaterEndTimeAsARunStraightToIt) {
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(1));
  const fs::path a = d.path() / "a", b = d.path() / "b";
  const std::string later = " --set simulation.end_time=3.744e-3";  // 1800 steps
  ASSERT_EQ(run_cli("run --quiet " + q(file) + later + " --output " + q(a)).status, 0);
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(b)).status, 0);
  const std::string csv_before = gftest::read_file(b / "series.csv");
  CliResult sooner =
      run_cli("run --quiet " + q(file) + " --set simulation.end_time=1e-3 --restart " + q(b / ckpt(1200)));
  expect_refused(sooner, "a checkpoint past the new end", "does not fit this scene's");
  EXPECT_EQ(csv_before, gftest::read_file(b / "series.csv"));
  CliResult other =
      run_cli("run --quiet " + q(file) + later + " --set simulation.seed=6 --restart " + q(b / ckpt(1200)));
  expect_refused(other, "another seed as well", "only simulation.end_time may differ");
  CliResult on = run_cli("run " + q(file) + later + " --restart " + q(b / ckpt(1200)));
  ASSERT_EQ(on.status, 0) << on.err;
  EXPECT_NE(on.out.find("the run goes on to end_time: 0.003744 s"), std::string::npos) << on.out;
  ASSERT_TRUE(fs::exists(b / ckpt(1800)));
  const auto end_a = granflow::read_checkpoint_file((a / ckpt(1800)).string());
  const auto end_b = granflow::read_checkpoint_file((b / ckpt(1800)).string());
  expect_same_particles(end_a, end_b);
  for (const char* key : {"clock/step", "clock/time", "clock/rng", "contact_history/in_contact", "neighbors/first"}) {
    const auto &v = end_a.at(key), &w = end_b.at(key);
    EXPECT_TRUE(v.f64 == w.f64 && v.i64 == w.i64 && v.u32 == w.u32 && v.u8 == w.u8 && v.text == w.text) << key;
  }
  // The series: every row of the straight run, none twice.
  EXPECT_EQ(gftest::read_file(a / "series.csv"), gftest::read_file(b / "series.csv"));
  const std::string resolved = gftest::read_file(b / "scenario.resolved.yaml");
  EXPECT_NE(resolved.find("# restarted from " + ckpt(1200) + " at t = 0.002496 s with simulation.end_time: 0.003744 s"),
            std::string::npos)
      << resolved;
  // And once more from the extended run's own checkpoint, with its end_time: nothing left to run.
  EXPECT_EQ(run_cli("run --quiet " + q(file) + later + " --restart " + q(b / ckpt(1800))).status, 0);
}

// A restart of a restarted run, from a checkpoint the second run wrote before
// its HDF5 writer's first call (the writer reopens its file lazily): the
// file is still the run's and must be continued, not started anew (it was,
// and lost the snapshots before the restart).
TEST(Restart, TwiceFromACheckpointBeforeTheWritersFirstCallKeepsItsFiles) {
  std::string text = scene(1);
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("checkpoint: {every: 300, keep: 2}", "checkpoint: {every: 100, keep: 20}");
  replace("h5: {type: hdf5, every: 5, snapshot_every: 30}", "h5: {type: hdf5, every: 300, snapshot_every: 1}");
  TempDir d;
  const fs::path file = d.write("scene.yaml", text);
  const fs::path a = d.path() / "a", b = d.path() / "b";
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(a)).status, 0);
  ASSERT_EQ(run_cli("run --quiet " + q(file) + " --output " + q(b)).status, 0);
  CliResult first = run_cli("run --quiet " + q(file) + " --restart " + q(b / ckpt(300)));
  ASSERT_EQ(first.status, 0) << first.err;
  // Its checkpoint at 400 comes before the writer's next call (600).
  CliResult second = run_cli("run --quiet " + q(file) + " --restart " + q(b / ckpt(400)));
  ASSERT_EQ(second.status, 0) << second.err;
  const auto h5a = h5_datasets(a / "particles.h5"), h5b = h5_datasets(b / "particles.h5");
  EXPECT_EQ(h5a.size(), h5b.size());
  EXPECT_TRUE(h5a.count("snapshots/000004/position"));  // (calls at 0, 300, ..., 1200)
  for (const auto& [path, v] : h5a) EXPECT_TRUE(h5b.count(path) && same_bits(v, h5b.at(path))) << path;
  EXPECT_EQ(gftest::read_file(a / "series.csv"), gftest::read_file(b / "series.csv"));
}

// A continued run reports what all its legs cost: each checkpoint records
// the run's wall seconds so far (clock/wall), and the leg continued from it
// adds its own (`run wall time:`, which granflow sweep reads: a leg that
// died with its machine logs nothing itself).
TEST(Restart, AContinuedRunCountsTheWallTimeOfItsEarlierLegs) {
  TempDir d;
  const fs::path file = d.write("scene.yaml", scene(1));
  const fs::path b = d.path() / "b";
  CliResult first = run_cli("run --quiet " + q(file) + " --output " + q(b));
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(first.out.find("run wall time"), std::string::npos) << "a run of one leg has no earlier legs";
  const double at900 = granflow::read_checkpoint_file((b / ckpt(900)).string()).at("clock/wall").f64.at(0);
  const double at1200 = granflow::read_checkpoint_file((b / ckpt(1200)).string()).at("clock/wall").f64.at(0);
  EXPECT_GT(at900, 0);
  EXPECT_GT(at1200, at900);  // the same leg, later
  auto legs = [](const std::string& out, double& total, double& leg, double& before) {
    const auto at = out.find("run wall time: ");
    return at != std::string::npos &&
           std::sscanf(out.c_str() + at, "run wall time: %lf s over its legs (this leg %lf s, the earlier ones %lf s",
                       &total, &leg, &before) == 3;
  };
  CliResult second = run_cli("run --quiet " + q(file) + " --restart " + q(b / ckpt(900)));
  ASSERT_EQ(second.status, 0) << second.err;
  double total = 0, leg = 0, before = 0;
  ASSERT_TRUE(legs(second.out, total, leg, before)) << second.out;
  EXPECT_NEAR(before, at900, 1e-3);  // (printed to a millisecond)
  EXPECT_GT(leg, 0);
  EXPECT_NEAR(total, before + leg, 2e-3);
  EXPECT_NE(gftest::read_file(b / "timing.txt").find("run wall time: "), std::string::npos);
  // A third leg, from the second leg's last checkpoint, counts both before it.
  const double second_end = granflow::read_checkpoint_file((b / ckpt(1200)).string()).at("clock/wall").f64.at(0);
  EXPECT_GT(second_end, at900);
  EXPECT_LE(second_end, total + 1e-3);  // (its last checkpoint came just before the end)
  CliResult third = run_cli("run --quiet " + q(file) + " --restart " + q(b / ckpt(1200)));
  ASSERT_EQ(third.status, 0) << third.err;
  ASSERT_TRUE(legs(third.out, total, leg, before)) << third.out;
  EXPECT_NEAR(before, second_end, 1e-3);
  EXPECT_GT(before, at900);
  // A checkpoint without clock/wall (written before it was recorded): the
  // earlier legs' time is unknown, and said so, not counted as 0 (which
  // granflow sweep reads as no figure).
  const fs::path old = d.path() / "no_wall.h5";
  fs::copy_file(b / ckpt(1200), old);
  hid_t f = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "clock/wall", H5P_DEFAULT), 0);
  H5Fclose(f);
  CliResult unknown = run_cli("run --quiet " + q(file) + " --restart " + q(old) + " --output " + q(b));
  ASSERT_EQ(unknown.status, 0) << unknown.err;
  EXPECT_NE(unknown.out.find("run wall time: unknown (this leg "), std::string::npos) << unknown.out;
}

}  // namespace

namespace {

// wall_interval: a checkpoint whenever that much wall-clock time has passed
// (here after every step); keep: only the latest two stay.
TEST(Checkpoints, WallIntervalWritesByWallClockAndKeepRemovesTheOldest) {
  TempDir d;
  std::string text = scene(1);
  text.replace(text.find("end_time: 2.496e-3 s"), 20, "end_time: 4.16e-5 s");  // 20 steps
  text.replace(text.find("checkpoint: {every: 300, keep: 2}"), 33, "checkpoint: {wall_interval: 1e-9 s, keep: 2}");
  const fs::path file = d.write("scene.yaml", text);
  const fs::path a = d.path() / "a";
  CliResult r = run_cli("run --quiet " + q(file) + " --output " + q(a));
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().filename().string().rfind("checkpoint_", 0) == 0) found.push_back(e.path().filename());
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<std::string>{ckpt(19), ckpt(20)}));
}

}  // namespace
