// The hdf5 writer: the file is read back with the HDF5 C API and compared
// with the state and with analytic values; the XDMF sidecar is parsed and
// every dataset it names is looked up (tools/check_xdmf.py); faults (a full
// disk, an unwritable file) stop the run with the file named and leave what
// was written readable.
#include <hdf5.h>

#include <cmath>
#include <regex>

#include <gtest/gtest.h>

#include "granflow/version.hpp"
#include "test_support.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {

// ---- reading the file back ------------------------------------------------------------

struct File {
  explicit File(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~File() {
    if (id >= 0) H5Fclose(id);
  }
  hid_t id;
};

bool exists(hid_t f, const std::string& path) {
  // H5Lexists needs each parent to exist: walk the path.
  std::string sofar;
  std::istringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    sofar += "/" + part;
    if (H5Lexists(f, sofar.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::vector<hsize_t> dims_of(hid_t f, const std::string& path) {
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims;
}

template <class T>
std::vector<T> read(hid_t f, const std::string& path, hid_t mem_type) {
  std::size_t n = 1;
  for (auto x : dims_of(f, path)) n *= x;
  std::vector<T> v(n);
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (n > 0) {
    EXPECT_GE(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << path;
  }
  H5Dclose(d);
  return v;
}
std::vector<double> doubles(hid_t f, const std::string& p) { return read<double>(f, p, H5T_NATIVE_DOUBLE); }
std::vector<std::int64_t> ints(hid_t f, const std::string& p) { return read<std::int64_t>(f, p, H5T_NATIVE_INT64); }

hid_t open_attr(hid_t f, const std::string& obj, const std::string& name) {
  hid_t a = H5Aopen_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << obj << " @" << name;
  return a;
}
double attr_double(hid_t f, const std::string& obj, const std::string& name) {
  double v = NAN;
  hid_t a = open_attr(f, obj, name);
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}
std::vector<double> attr_doubles(hid_t f, const std::string& obj, const std::string& name) {
  hid_t a = open_attr(f, obj, name);
  hid_t s = H5Aget_space(a);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  H5Aread(a, H5T_NATIVE_DOUBLE, v.data());
  H5Sclose(s);
  H5Aclose(a);
  return v;
}
std::int64_t attr_int(hid_t f, const std::string& obj, const std::string& name) {
  std::int64_t v = -1;
  hid_t a = open_attr(f, obj, name);
  H5Aread(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  return v;
}
std::vector<std::string> attr_strings(hid_t f, const std::string& obj, const std::string& name) {
  hid_t a = open_attr(f, obj, name);
  hid_t s = H5Aget_space(a);
  std::vector<char*> ptrs(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  H5Aread(a, t, ptrs.data());
  std::vector<std::string> out;
  out.reserve(ptrs.size());
  for (char* p : ptrs) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(t, s, H5P_DEFAULT, ptrs.data());
  H5Tclose(t);
  H5Sclose(s);
  H5Aclose(a);
  return out;
}
std::string attr_string(hid_t f, const std::string& obj, const std::string& name) {
  auto v = attr_strings(f, obj, name);
  return v.empty() ? "" : v.front();
}

// tools/check_xdmf.py (python3-h5py): exit status and output.
std::pair<int, std::string> check_xdmf(const fs::path& xmf) {
  gftest::TempDir t;
  const std::string cmd = "/usr/bin/python3 '" + (gftest::source_dir() / "tools/check_xdmf.py").string() + "' '" +
                          xmf.string() + "' >'" + (t.path() / "o").string() + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128, gftest::read_file(t.path() / "o")};
}

// Three particles thrown from different places; nothing but gravity.
std::string free_flight(const fs::path& out, const std::string& writer, const std::string& end = "0.1 s") {
  return "simulation: {time_step: 1e-3 s, end_time: " + end + ", seed: 1234, output: '" + out.string() +
         "'}\n"
         "species: {glass: {density: 2525 kg/m^3}, bronze: {density: 8900 kg/m^3}}\n"
         "components:\n"
         "  gravity: {type: gravity, g: [0, 0, -9.81 m/s^2]}\n"
         "  integrator: {type: velocity_verlet}\n"
         "  thrown:\n"
         "    type: particle_list\n"
         "    particles:\n"
         "      - {species: glass, radius: 55 um, position: [0, 0, 0], velocity: [1 m/s, 0, 1 m/s]}\n"
         "      - {species: bronze, radius: 60 um, position: [1 mm, 2 mm, 3 mm], velocity: [0, -0.5 m/s, 2 m/s]}\n"
         "      - {species: glass, radius: 50 um, position: [-1 mm, 0, 0.5 mm], velocity: [0, 0, 0]}\n"
         "  dog: {type: watchdog, every: 25}\n" +
         writer;
}

const Vec3 kG(0, 0, -9.81);
const Vec3 kX0[3] = {Vec3(0, 0, 0), Vec3(1e-3, 2e-3, 3e-3), Vec3(-1e-3, 0, 0.5e-3)};
const Vec3 kV0[3] = {Vec3(1, 0, 1), Vec3(0, -0.5, 2), Vec3(0, 0, 0)};

}  // namespace

TEST(Hdf5Output, FreeFlightSnapshotsMatchTheParabolaAndTheState) {
  gftest::TempDir d;
  auto b = gftest::build(free_flight(d.path() / "out", "  h5: {type: hdf5, every: 25}\n"));
  b->sim->run();
  File f(d.path() / "out/particles.h5");
  ASSERT_GE(f.id, 0);
  // t0 and every 25 steps up to 100: five snapshots, no extra final one.
  for (int s = 0; s < 5; ++s) {
    char g[64];
    std::snprintf(g, sizeof g, "/snapshots/%06d", s);
    const std::string base = g;
    const double t = attr_double(f.id, base, "time");
    EXPECT_NEAR(t, 0.025 * s, 1e-15) << base;
    EXPECT_EQ(attr_int(f.id, base, "step"), 25 * s);
    ASSERT_EQ(dims_of(f.id, base + "/position"), (std::vector<hsize_t>{3, 3}));
    const auto x = doubles(f.id, base + "/position"), v = doubles(f.id, base + "/velocity");
    for (int i = 0; i < 3; ++i) {
      // Velocity Verlet is exact for a constant force: x0 + v0 t + g t^2 / 2.
      const Vec3 xa = kX0[i] + kV0[i] * t + 0.5 * kG * t * t, va = kV0[i] + kG * t;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(x[static_cast<std::size_t>(3 * i + c)], xa[c], 1e-13) << base << " particle " << i;
        EXPECT_NEAR(v[static_cast<std::size_t>(3 * i + c)], va[c], 1e-13) << base << " particle " << i;
      }
    }
    EXPECT_EQ(doubles(f.id, base + "/angular_velocity"), std::vector<double>(9, 0.0));
    const auto r = doubles(f.id, base + "/radius");
    ASSERT_EQ(r.size(), 3u);
    EXPECT_DOUBLE_EQ(r[0], 55e-6);
    EXPECT_DOUBLE_EQ(r[1], 60e-6);
    EXPECT_DOUBLE_EQ(r[2], 50e-6);
    EXPECT_EQ(ints(f.id, base + "/species"), (std::vector<std::int64_t>{0, 1, 0}));
    EXPECT_EQ(ints(f.id, base + "/id"), (std::vector<std::int64_t>{0, 1, 2}));
  }
  EXPECT_FALSE(exists(f.id, "/snapshots/000005"));
  EXPECT_FALSE(exists(f.id, "/grid")) << "no gas fields in this scene";
  // The last snapshot holds the state's own bits.
  const auto x = doubles(f.id, "/snapshots/000004/position");
  const auto& P = b->sim->state().particles;
  for (std::size_t i = 0; i < P.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(x[3 * static_cast<std::size_t>(P.id()[i]) + static_cast<std::size_t>(c)], P.position()[i][c]);
}

TEST(Hdf5Output, RootAttributesCarryTheProvenance) {
  gftest::TempDir d;
  auto b = gftest::build(free_flight(d.path() / "out", "  h5: {type: hdf5, every: 50}\n"));
  b->sim->run();
  const RunInfo& info = b->sim->settings().run_info;
  File f(d.path() / "out/particles.h5");
  ASSERT_GE(f.id, 0);
  EXPECT_EQ(attr_string(f.id, "/", "scenario"), info.scenario_text);
  EXPECT_NE(info.scenario_text.find("particle_list"), std::string::npos);
  EXPECT_EQ(attr_int(f.id, "/", "seed"), 1234);
  EXPECT_EQ(attr_string(f.id, "/", "build_id"), build_id());
  EXPECT_EQ(attr_string(f.id, "/", "granflow_version"), version_string());
  EXPECT_EQ(attr_string(f.id, "/", "start_time"), info.start_time);
  EXPECT_TRUE(std::regex_match(info.start_time, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_EQ(attr_string(f.id, "/", "scenario_file"), info.scenario_file);
  EXPECT_EQ(attr_double(f.id, "/", "time_step"), 1e-3);
  const auto plugins = attr_strings(f.id, "/", "plugins");
  for (const char* p :
       {"gravity 1.0.0", "velocity_verlet 1.0.0", "particle_list 1.0.0", "watchdog 1.0.0", "hdf5 1.0.0"})
    EXPECT_NE(std::find(plugins.begin(), plugins.end(), p), plugins.end()) << p << " in " << join(plugins);
  // The species table: names by index, densities.
  hid_t d2 = H5Dopen2(f.id, "/species/names", H5P_DEFAULT);
  std::vector<char*> names(2);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  ASSERT_GE(H5Dread(d2, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, names.data()), 0);
  EXPECT_STREQ(names[0], "glass");
  EXPECT_STREQ(names[1], "bronze");
  hid_t s = H5Dget_space(d2);
  H5Dvlen_reclaim(t, s, H5P_DEFAULT, names.data());
  H5Sclose(s);
  H5Tclose(t);
  H5Dclose(d2);
  EXPECT_EQ(doubles(f.id, "/species/density"), (std::vector<double>{2525, 8900}));
}

TEST(Hdf5Output, SeriesHoldEachPublishedDiagnosticAtEachCall) {
  gftest::TempDir d;
  auto b = gftest::build(free_flight(d.path() / "out", "  h5: {type: hdf5, every: 25}\n"));
  b->sim->run();
  File f(d.path() / "out/particles.h5");
  ASSERT_GE(f.id, 0);
  const auto time = doubles(f.id, "/series/time");
  ASSERT_EQ(time.size(), 5u);
  EXPECT_EQ(ints(f.id, "/series/step"), (std::vector<std::int64_t>{0, 25, 50, 75, 100}));
  const auto ek = doubles(f.id, "/series/dog/kinetic_energy");
  ASSERT_EQ(ek.size(), 5u);
  EXPECT_TRUE(std::isnan(ek[0])) << "the watchdog first runs after step 25";
  const double rho[3] = {2525, 8900, 2525}, r[3] = {55e-6, 60e-6, 50e-6};
  for (std::size_t k = 1; k < 5; ++k) {
    double want = 0;
    for (int i = 0; i < 3; ++i)
      want += 0.5 * rho[i] * 4.0 / 3.0 * M_PI * std::pow(r[i], 3) * (kV0[i] + kG * time[k]).squaredNorm();
    EXPECT_NEAR(ek[k], want, 1e-12 * want) << "t = " << time[k];
  }
  EXPECT_EQ(attr_string(f.id, "/series/dog/kinetic_energy", "unit"), "J");
  EXPECT_EQ(attr_string(f.id, "/series/dog/kinetic_energy", "name"), "dog.kinetic_energy");
  EXPECT_EQ(doubles(f.id, "/series/dog/max_overlap").size(), 5u);
}

TEST(Hdf5Output, SnapshotEveryFieldListAndFinalSnapshot) {
  gftest::TempDir d;
  // Calls at steps 0, 30, 60, 90 and the end (100): snapshots at calls 0 and 2, and at the end.
  auto b = gftest::build(free_flight(d.path() / "out",
                                     "  h5: {type: hdf5, every: 30, snapshot_every: 2, fields: [position, id], "
                                     "file: run.h5, xdmf: true}\n"));
  b->sim->run();
  File f(d.path() / "out/run.h5");
  ASSERT_GE(f.id, 0);
  EXPECT_EQ(attr_int(f.id, "/snapshots/000000", "step"), 0);
  EXPECT_EQ(attr_int(f.id, "/snapshots/000001", "step"), 60);
  EXPECT_EQ(attr_int(f.id, "/snapshots/000002", "step"), 100);
  EXPECT_FALSE(exists(f.id, "/snapshots/000003"));
  EXPECT_EQ(ints(f.id, "/series/step"), (std::vector<std::int64_t>{0, 30, 60, 90, 100}));
  EXPECT_TRUE(exists(f.id, "/snapshots/000001/position"));
  EXPECT_TRUE(exists(f.id, "/snapshots/000001/id"));
  EXPECT_FALSE(exists(f.id, "/snapshots/000001/velocity"));
  EXPECT_FALSE(exists(f.id, "/snapshots/000001/radius"));
  const std::string xmf = gftest::read_file(d.path() / "out/run.xmf");
  EXPECT_NE(xmf.find("run.h5:/snapshots/000002/position"), std::string::npos) << xmf;
  EXPECT_EQ(xmf.find("velocity"), std::string::npos) << "only the fields written";
  auto [rc, out] = check_xdmf(d.path() / "out/run.xmf");
  EXPECT_EQ(rc, 0) << out;
}

TEST(Hdf5Output, GasFieldsAreWrittenOnTheGridAndInTheXdmf) {
  gftest::TempDir d;
  auto b = gftest::build(free_flight(d.path() / "out", "  h5: {type: hdf5, every: 50}\n"));
  // A pseudo-2D (x, z) grid, one cell deep in y, as the gas solver will make it.
  GridSpec spec;
  spec.origin = Vec3(-2e-3, -0.5e-3, -1e-3);
  spec.spacing = Vec3(1e-3, 1e-3, 0.5e-3);
  spec.cells = {4, 1, 3};
  spec.dimensions = 2;
  auto& grid = b->sim->state().grid.emplace(spec);
  const int eps = grid.add("voidage"), u = grid.add("velocity", 3);
  // Each value says which cell (and component) it belongs to.
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) {
      const auto cell = static_cast<std::size_t>(i) + 4 * static_cast<std::size_t>(k);
      grid.data(eps)[cell] = 0.4 + 0.01 * i + 0.1 * k;
      for (int c = 0; c < 3; ++c) grid.data(u)[3 * cell + static_cast<std::size_t>(c)] = 100 * k + 10 * i + c;
    }
  b->sim->run();
  File f(d.path() / "out/particles.h5");
  ASSERT_GE(f.id, 0);
  EXPECT_EQ(attr_doubles(f.id, "/grid", "origin"), (std::vector<double>{-2e-3, -0.5e-3, -1e-3}));
  EXPECT_EQ(attr_doubles(f.id, "/grid", "spacing"), (std::vector<double>{1e-3, 1e-3, 0.5e-3}));
  EXPECT_EQ(attr_int(f.id, "/grid", "dimensions"), 2);
  for (const char* s : {"000000", "000001", "000002"}) {
    const std::string base = std::string("/grid/") + s;
    EXPECT_EQ(attr_int(f.id, base, "step"), attr_int(f.id, std::string("/snapshots/") + s, "step"));
    ASSERT_EQ(dims_of(f.id, base + "/voidage"), (std::vector<hsize_t>{3, 1, 4}));
    ASSERT_EQ(dims_of(f.id, base + "/velocity"), (std::vector<hsize_t>{3, 1, 4, 3}));
    const auto e = doubles(f.id, base + "/voidage"), v = doubles(f.id, base + "/velocity");
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(e[static_cast<std::size_t>(k * 4 + i)], 0.4 + 0.01 * i + 0.1 * k);  // [k][0][i]
        for (int c = 0; c < 3; ++c) EXPECT_EQ(v[static_cast<std::size_t>((k * 4 + i) * 3 + c)], 100 * k + 10 * i + c);
      }
  }
  const std::string xmf = gftest::read_file(d.path() / "out/particles.xmf");
  EXPECT_NE(xmf.find("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"4 2 5\"/>"), std::string::npos) << xmf;
  EXPECT_NE(xmf.find(">-0.001 -5e-04 -0.002</DataItem>"), std::string::npos) << "origin z y x\n" << xmf;
  EXPECT_NE(xmf.find(">5e-04 0.001 0.001</DataItem>"), std::string::npos) << "spacing z y x\n" << xmf;
  EXPECT_NE(xmf.find("particles.h5:/grid/000002/velocity"), std::string::npos) << xmf;
  auto [rc, out] = check_xdmf(d.path() / "out/particles.xmf");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("ok, 6 grids, 24 datasets found"), std::string::npos) << out;
}

TEST(Hdf5Output, TheXdmfCheckerCatchesADanglingReference) {
  // The check above can fail: a sidecar naming a dataset that is not there.
  gftest::TempDir d;
  auto b = gftest::build(free_flight(d.path() / "out", "  h5: {type: hdf5, every: 50}\n"));
  b->sim->run();
  std::string xmf = gftest::read_file(d.path() / "out/particles.xmf");
  const std::string good = "/snapshots/000002/radius";
  ASSERT_NE(xmf.find(good), std::string::npos);
  xmf.replace(xmf.find(good), good.size(), "/snapshots/000009/radius");
  const fs::path bad = d.write("out/bad.xmf", xmf);
  auto [rc, out] = check_xdmf(bad);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("no dataset /snapshots/000009/radius"), std::string::npos) << out;
}

// ---- faults, through the command line as a user meets them ----------------------------

namespace {

// 2000 particles: one snapshot is about 180 KB.
std::string cloud_scene(const fs::path& out) {
  return "simulation: {time_step: 1e-4 s, end_time: 0.1 s, output: '" + out.string() +
         "'}\n"
         "species: {glass: {density: 2525 kg/m^3}}\n"
         "components:\n"
         "  gravity: {type: gravity}\n"
         "  integrator: {type: velocity_verlet}\n"
         "  cloud: {type: lattice, species: glass, radius: 55 um, count: 2000, region_min: [0, 0, 0],\n"
         "          region_max: [0.01, 0.01, 0.01]}\n"
         "  h5: {type: hdf5, every: 100}\n";
}

// The command line with a shell prefix (a file-size limit) before it.
gftest::CliResult run_limited(const std::string& prefix, const std::string& args, const fs::path& cwd) {
  gftest::TempDir t;
  const fs::path o = t.path() / "o", e = t.path() / "e";
  const std::string cmd = "cd '" + cwd.string() + "' && bash -c \"" + prefix + " exec '" + GRANFLOW_EXE + "' " + args +
                          "\" >'" + o.string() + "' 2>'" + e.string() + "'";
  const int raw = std::system(cmd.c_str());
  gftest::CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = gftest::read_file(o);
  r.err = gftest::read_file(e);
  return r;
}

int snapshot_count(const fs::path& h5) {
  File f(h5);
  EXPECT_GE(f.id, 0) << h5 << " must still open";
  if (f.id < 0) return -1;
  H5G_info_t info{};
  EXPECT_GE(H5Gget_info_by_name(f.id, "/snapshots", &info, H5P_DEFAULT), 0);
  return static_cast<int>(info.nlinks);
}

}  // namespace

TEST(Hdf5Faults, ADiskThatFillsUpStopsTheRunAndLeavesTheFileReadable) {
  gftest::TempDir d;
  const fs::path scene = d.write("cloud.yaml", cloud_scene(d.path() / "out"));
  // A file-size limit of 600 KiB stands in for a full disk (writes fail with
  // EFBIG instead of ENOSPC; SIGXFSZ is ignored so that they fail instead of
  // killing the process).
  auto r = run_limited("ulimit -f 600; trap '' XFSZ;", "run --quiet '" + scene.string() + "'", d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.err.rfind("granflow: run failed: component 'h5' (hdf5): cannot write ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find((d.path() / "out/particles.h5").string() + ": File too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("snapshots written before stay readable"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // What was written is intact: the file opens, the sidecar names only what it holds.
  const int n = snapshot_count(d.path() / "out/particles.h5");
  EXPECT_GE(n, 2);
  auto [rc, out] = check_xdmf(d.path() / "out/particles.xmf");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("ok, " + std::to_string(n) + " grids"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(d.path() / "out/particles.xmf.tmp"));
  EXPECT_NE(gftest::read_file(d.path() / "out/scenario.resolved.yaml").find("lattice"), std::string::npos);
}

TEST(Hdf5Faults, AFileThatCannotBeCreatedIsNamedWithTheComponent) {
  gftest::TempDir d;
  const fs::path scene = d.write("cloud.yaml", cloud_scene(d.path() / "out"));
  // The file's name is taken by a folder (a stand-in for a folder the run may not write to).
  fs::create_directories(d.path() / "out/particles.h5");
  d.write("out/keep.txt", "earlier results\n");
  d.write("out/.granflow-run", "particles.h5\n");  // (an earlier run's folder: overwrite may go ahead)
  auto r = gftest::run_cli("run --quiet --overwrite '" + scene.string() + "'", d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.err.rfind("granflow: run failed: component 'h5' (hdf5): cannot create " +
                            (d.path() / "out/particles.h5").string() + ": ",
                        0),
            0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(gftest::read_file(d.path() / "out/keep.txt"), "earlier results\n");
}

TEST(Hdf5Faults, ASidecarThatCannotBeReplacedIsNamedAndTheH5StaysReadable) {
  gftest::TempDir d;
  const fs::path scene = d.write("cloud.yaml", cloud_scene(d.path() / "out"));
  fs::create_directories(d.path() / "out/particles.xmf/taken");
  d.write("out/.granflow-run", "particles.xmf\n");  // (an earlier run's folder: overwrite may go ahead)
  auto r = gftest::run_cli("run --quiet --overwrite '" + scene.string() + "'", d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("component 'h5' (hdf5): cannot replace " + (d.path() / "out/particles.xmf").string() + ": "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(snapshot_count(d.path() / "out/particles.h5"), 1);
  EXPECT_FALSE(fs::exists(d.path() / "out/particles.xmf.tmp"));
  EXPECT_TRUE(fs::exists(d.path() / "out/particles.xmf/taken"));
}

TEST(Hdf5Output, VectorDiagnosticsAreTwoDimensionalSeries) {
  gftest::TempDir d;
  // The segregation analysis (listed before the writer, so it fills the t0 row too) publishes
  // one profile per species, 4 bins each.
  auto b = gftest::build(free_flight(d.path() / "out",
                                     "  seg: {type: segregation, every: 25, bins: 4}\n"
                                     "  h5: {type: hdf5, every: 25}\n"));
  b->sim->run();
  File f(d.path() / "out/particles.h5");
  ASSERT_GE(f.id, 0);
  EXPECT_EQ(dims_of(f.id, "/series/seg/volume_fraction_bronze"), (std::vector<hsize_t>{5, 4}));
  EXPECT_EQ(dims_of(f.id, "/series/seg/volume_fraction_glass"), (std::vector<hsize_t>{5, 4}));
  EXPECT_EQ(attr_string(f.id, "/series/seg/volume_fraction_bronze", "name"), "seg.volume_fraction_bronze");
  const auto mix = doubles(f.id, "/series/seg/mixing_index");
  ASSERT_EQ(mix.size(), 5u);
  const auto pos = doubles(f.id, "/series/seg/heavy_position");
  EXPECT_FALSE(std::isnan(pos[0])) << "sampled at t0";
  // Row 0: the three particles at t0; the bronze one is the highest: its bin is the top one.
  const auto prof = doubles(f.id, "/series/seg/volume_fraction_bronze");
  EXPECT_EQ(prof[0], 0.0);
  EXPECT_GT(prof[3], 0.0);
  const std::string summary = gftest::read_file(d.path() / "out/segregation.txt");
  EXPECT_NE(summary.find("heavy_species = bronze"), std::string::npos) << summary;
  EXPECT_NE(summary.find("outcome = "), std::string::npos) << summary;
}
