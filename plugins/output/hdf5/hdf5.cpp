// HDF5 output with an XDMF sidecar, so that ParaView opens a run (even one
// still going) as particles and gas grid, and scripts read it with h5py.
//
// Layout of <file> (default particles.h5), written with the HDF5 C API:
//   /                       attributes: scenario (the resolved scene text), scenario_file,
//                           plugins ("name version" each), seed, build_id, start_time (ISO 8601
//                           UTC), granflow_version, time_step
//   /species/names          species names (index = the species number in `species` below),
//   /species/density...     their densities [kg/m^3]: density, density_gravity, density_collision,
//                           density_gas
//   /snapshots/NNNNNN/      one group per snapshot (N = 0, 1, 2, ...), attributes time [s], step;
//     position              N x 3 float64 [m]     velocity  N x 3 [m/s]
//     angular_velocity      N x 3 [rad/s]         radius    N [m]
//     species               N int32               id        N int64
//                           rows in ascending id: row k is the same particle in every snapshot
//                           (the state reorders particles for speed; the file does not)
//   /grid/                  only when the state has gas fields: attributes origin, spacing [m],
//                           cells (nx, ny, nz), dimensions (2 or 3); with a gas solver,
//                           gas_viscosity [Pa s] (mu_g of the closures' F_d = 3 pi mu_g d F (u - v),
//                           so that a script turns drag_coefficient into F: tools/drag_factor.py)
//     NNNNNN/<field>        per snapshot, float64 [nz][ny][nx] (or [nz][ny][nx][c]); time, step
//   /series/time, step      one row per call (extendible): the writer's time and step
//   /series/<instance>/<quantity>
//                           each published diagnostic (diagnostics.hpp), its latest value at
//                           that row; attributes unit, description
//   /series/<instance>/<quantity>  for a vector diagnostic (a profile): rows x entries float64,
//                           extendible in rows; attributes unit, description, name, and
//                           coordinates (one per entry, e.g. bin centres) when declared
//
// <stem>.xmf beside it: XDMF 3 with a temporal collection "particles" (a
// Polyvertex grid per snapshot: position as geometry, the other fields as
// point attributes) and, with gas fields, a temporal collection "gas" (a
// 3DCoRectMesh per snapshot, fields as cell attributes; a 2D (x, z) grid is
// a mesh one cell deep in y). Every DataItem names its dataset in the .h5.
//
// Rates: the scheduler calls the writer at its `every` / `interval` (default
// every 1000 steps) and at t0; each call appends a series row, every
// `snapshot_every`-th call (the first included) writes a snapshot, and the
// end of the run writes a last one (`final_snapshot`).
//
// Checkpoints: the writer saves its counters and the snapshots it has
// written (after syncing the file); a restarted run reopens the file, cuts
// the series back to the rows at the checkpoint and deletes the snapshots a
// killed run wrote after it, rewrites the .xmf, and appends from there.
//
// Faults: after each snapshot the file is flushed and fsync'ed, then the
// .xmf is rewritten atomically (temporary file, fsync, rename), so a killed
// run leaves an .h5 readable up to its last snapshot and an .xmf that names
// only snapshots on disk. On a failed write (disk full) the file is sealed:
// its descriptor is pointed at a read-only one, so that nothing HDF5 still
// holds in memory reaches the disk and the snapshots already there stay
// readable; the run then stops with an error naming the file.
#include <dlfcn.h>
#include <fcntl.h>  // posix_fallocate
#include <hdf5.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include <granflow/durable_file.hpp>
#include <granflow/hdf5_support.hpp>
#include <granflow/plugin.hpp>

#include "xdmf.hpp"

using namespace granflow;
using granflow::h5::Id;
using granflow::hdf5_output::link_name;
using granflow::hdf5_output::SnapshotRecord;
using granflow::hdf5_output::xdmf_text;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kFields{"position", "velocity", "angular_velocity", "radius", "species", "id"};
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as N x 3 doubles");

// HDF5 is never shut down nor unloaded in a run that used it: its shutdown
// at exit is off (h5::quiet says why), and so is the one when this plugin,
// and with it the library, is unloaded: the plugin stays loaded.
void hold_hdf5() {
  static const bool held = [] {
    h5::quiet();  // (which also has HDF5 print no error stacks: the writer reports each, naming the file)
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&hold_hdf5), &self) && self.dli_fname)
      dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    return true;
  }();
  (void)held;
}

class Hdf5Writer final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Particle snapshots, gas fields and the published diagnostics in one HDF5 file, with an XDMF "
        "sidecar for ParaView and the run's provenance as attributes. The writer runs at its `every` / "
        "`interval` (default: every 1000 steps) and at t0: each call appends a series row (time, step, each "
        "published diagnostic), every snapshot_every-th call writes a snapshot.");
    s.string("file")
        .default_string("particles.h5")
        .describe("HDF5 file name inside the output folder; the XDMF sidecar is the same name with .xmf");
    s.list("fields", ParamType::String)
        .items(1)
        .describe("particle fields in each snapshot, any of: " + join(kFields) + " (default: all)");
    s.integer("snapshot_every")
        .default_integer(1)
        .at_least(1)
        .describe(
            "a snapshot at every this many calls (the first call, at t0, included); the series gets a row at every "
            "call");
    s.boolean("final_snapshot")
        .default_bool(true)
        .describe("also write a snapshot (and series row) at the end of the run when the last call was earlier");
    s.boolean("xdmf").default_bool(true).describe("write the XDMF sidecar (needs `position` in fields)");
    s.boolean("grid").default_bool(true).describe("write the gas fields with each snapshot when the scene has them");
    return s;
  }
  static StageMask stages() { return bit(Stage::output) | bit(Stage::finish); }
  static long long default_every() { return 1000; }

  Hdf5Writer(const Parameters& p, const BuildContext& b)
      : instance_(b.instance),
        type_(b.type),
        file_(p.string("file")),
        snapshot_every_(p.integer("snapshot_every")),
        final_snapshot_(p.flag("final_snapshot")),
        xdmf_(p.flag("xdmf")),
        grid_(p.flag("grid")) {
    if (std::string why = output_name_problem(file_); !why.empty()) throw p.error("file", why);
    xmf_ = fs::path(file_).stem().string() + ".xmf";
    if (xmf_ == file_ || fs::path(file_).stem().empty())
      throw p.error("file", "'" + file_ + "' would collide with its XDMF sidecar '" + xmf_ +
                                "'; use a name ending in .h5, e.g. particles.h5");
    if (p.has("fields")) {
      for (const auto& f : p.strings("fields")) {
        if (std::find(kFields.begin(), kFields.end(), f) == kFields.end()) {
          const std::string hint = did_you_mean(f, kFields);
          throw p.error("fields", "unknown field '" + f + "'" + (hint.empty() ? "" : "; " + hint) +
                                      " (fields: " + join(kFields) + ")");
        }
        if (want(f)) throw p.error("fields", "'" + f + "' is listed twice");
        fields_.push_back(f);
      }
    } else {
      fields_ = kFields;
    }
    if (xdmf_ && !want("position"))
      throw p.error("fields",
                    "the XDMF sidecar places particles by their position: add `position` to fields, or "
                    "set `xdmf: false`");
    hold_hdf5();
    every_ = b.every;
  }

  // Snapshots the run will write: one per snapshot_every calls, the call at
  // t0 included, plus the final one; each holds the chosen fields per particle.
  void plan(ResourcePlan& plan, const RunSettings& s) const override {
    double per_particle = 0;
    for (const auto& f : fields_)
      per_particle += f == "position" || f == "velocity" || f == "angular_velocity" ? 24 : f == "species" ? 4 : 8;
    const double calls = std::floor(static_cast<double>(s.steps) / static_cast<double>(every_)) + 1;
    const double snapshots = std::ceil(calls / static_cast<double>(snapshot_every_)) + (final_snapshot_ ? 1 : 0);
    plan.add_disk(snapshots * plan.particles * per_particle,
                  "writer '" + instance_ + "' (hdf5): " + number_text(snapshots) + " snapshots x " +
                      number_text(plan.particles) + " particles x " + number_text(per_particle) + " bytes");
  }

  ~Hdf5Writer() override {
    try {
      close();
    } catch (...) {  // a destructor must not throw; the run already reported its error
    }
  }

  void run(Stage stage, RunContext& ctx) override {
    if (failed_) return;
    try {
      if (!file_id_.valid() && resume_) reopen(ctx);
      if (stage == Stage::finish) {
        if (final_snapshot_ && file_id_.valid() && last_snapshot_step_ != ctx.step) {
          if (last_row_step_ != ctx.step) append_series(ctx);
          write_snapshot(ctx);
        }
        close();
        return;
      }
      if (!file_id_.valid()) open(ctx);
      append_series(ctx);
      if (calls_ % snapshot_every_ == 0) {
        write_snapshot(ctx);
      } else {
        flush(false);
      }
      ++calls_;
    } catch (const RunError&) {
      failed_ = true;
      seal();
      throw;
    }
  }

  // The file on disk before the checkpoint names its rows and snapshots.
  // A restarted run that has not reopened its file yet (its first call after
  // the restart is still to come) has it on disk as of the checkpoint it
  // started from: that file is still the run's, to be continued.
  void save(CheckpointWriter& w) override {
    const bool open = (file_id_.valid() || resume_) && !failed_;
    if (file_id_.valid() && !failed_) flush(true);
    w.put("open", open);
    w.put("calls", calls_);
    w.put("rows", static_cast<std::int64_t>(rows_));
    w.put("last_snapshot_step", last_snapshot_step_);
    w.put("last_row_step", last_row_step_);
    std::vector<double> t;
    std::vector<std::int64_t> n, g;
    for (const auto& r : snapshots_written_)
      t.push_back(r.time), n.push_back(static_cast<std::int64_t>(r.n)), g.push_back(r.grid);
    w.put("snapshot_time", t);
    w.put("snapshot_particles", n);
    w.put("snapshot_grid", g);
  }
  void load(const CheckpointReader& r) override {
    calls_ = r.count("calls");
    rows_ = static_cast<hsize_t>(r.count("rows"));
    last_snapshot_step_ = r.count("last_snapshot_step", -1);
    last_row_step_ = r.count("last_row_step", -1);
    const auto& t = r.numbers("snapshot_time");
    const auto &n = r.integers("snapshot_particles"), &g = r.integers("snapshot_grid");
    if (n.size() != t.size() || g.size() != t.size()) throw r.error("the snapshot records have different lengths");
    snapshots_written_.clear();
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (n[k] < 0) throw r.error("a snapshot of " + std::to_string(n[k]) + " particles");
      char name[32];
      std::snprintf(name, sizeof name, "%06lld", static_cast<long long>(k));
      snapshots_written_.push_back({name, t[k], static_cast<std::size_t>(n[k]), g[k] != 0});
    }
    resume_ = r.flag("open");
    if (!resume_) return;
    const fs::path p = r.output_dir() / file_;
    hold_hdf5();
    if (H5Fis_hdf5(p.c_str()) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      throw r.error(p.string() +
                    " is missing or not an HDF5 file: a restart continues the run's own files; give "
                    "its folder with --output DIR");
    }
    holds_what_the_checkpoint_counts(r, p);
  }

 private:
  // The file must hold at least the series rows and every snapshot the
  // checkpoint counts (another run's file in the folder would be cut or
  // padded to them at the first call): checked, read-only, before any
  // component changes a file.
  void holds_what_the_checkpoint_counts(const CheckpointReader& r, const fs::path& p) const {
    auto not_this_runs = [&](const std::string& what) {
      H5Eclear2(H5E_DEFAULT);
      return r.not_the_runs_file(p, what + ", not what this run had written at the checkpoint");
    };
    Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_file_locking(fapl, false, true);
    const Id f(H5Fopen(p.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
    if (!f.valid()) throw not_this_runs("cannot be opened");
    auto exists = [&](const std::string& path) {
      const htri_t e = H5Lexists(f, path.c_str(), H5P_DEFAULT);
      H5Eclear2(H5E_DEFAULT);  // (a missing group on the way is an error, not false)
      return e > 0;
    };
    hsize_t have = 0;
    if (exists("series/time")) {
      const Id ds(H5Dopen2(f, "series/time", H5P_DEFAULT), H5Dclose);
      const Id space(ds.valid() ? H5Dget_space(ds) : H5I_INVALID_HID, H5Sclose);
      if (!space.valid() || H5Sget_simple_extent_ndims(space) != 1) throw not_this_runs("has no series of times");
      H5Sget_simple_extent_dims(space, &have, nullptr);
    }
    if (have < rows_)
      throw not_this_runs("holds " + std::to_string(have) + " series rows, the checkpoint counts " +
                          std::to_string(rows_));
    for (const auto& s : snapshots_written_)
      if (!exists("snapshots/" + s.name) || (s.grid && !exists("grid/" + s.name)))
        throw not_this_runs("lacks snapshot " + s.name + " that the checkpoint lists");
  }

  // A restarted run: the file as it was at the checkpoint (see load()).
  void reopen(const RunContext& ctx) {
    resume_ = false;
    path_ = ctx.settings.output_file(file_);
    xmf_path_ = ctx.settings.output_file(xmf_);
    ctx.settings.output_file(xmf_ + ".tmp");
    Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_file_locking(fapl, false, true);
    hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
    if (f < 0) fail(path_, "cannot reopen", h5::reason());
    file_id_ = Id(f, H5Fclose);
    auto open_group = [&](hid_t parent, const std::string& name) {
      return Id(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "a group"), H5Gclose);
    };
    auto open_dataset = [&](hid_t parent, const std::string& name) {
      return Id(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "a series"), H5Dclose);
    };
    snapshots_ = open_group(file_id_, "snapshots");
    series_ = open_group(file_id_, "series");
    series_time_ = open_dataset(series_, "time");
    series_step_ = open_dataset(series_, "step");
    series_values_.clear();
    for (const auto& d : ctx.state.diagnostics.series())
      series_values_.push_back(open_dataset(series_, link_name(d.source) + "/" + d.quantity));
    series_vectors_.clear();
    for (const auto& d : ctx.state.diagnostics.vectors())
      series_vectors_.push_back(open_dataset(series_, link_name(d.source) + "/" + d.quantity));
    if (grid_ && ctx.state.grid && H5Lexists(file_id_, "grid", H5P_DEFAULT) > 0)
      grid_group_ = open_group(file_id_, "grid");
    // Drop what a killed run wrote after the checkpoint.
    const hsize_t rows = rows_;
    check(H5Dset_extent(series_time_, &rows), "a series row", 0);
    check(H5Dset_extent(series_step_, &rows), "a series row", 0);
    for (const auto& d : series_values_) check(H5Dset_extent(d, &rows), "a series row", 0);
    for (const auto& d : series_vectors_) {  // [row][entry]: keep the entries, cut the rows
      Id space(H5Dget_space(d), H5Sclose);
      hsize_t dims[2] = {0, 0};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      dims[0] = rows;
      check(H5Dset_extent(d, dims), "a series row", 0);
    }
    for (std::size_t k = snapshots_written_.size();; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "%06lld", static_cast<long long>(k));
      bool found = false;
      for (hid_t g : {snapshots_.get(), grid_group_.get()}) {
        if (g < 0 || H5Lexists(g, name, H5P_DEFAULT) <= 0) continue;
        check(H5Ldelete(g, name, H5P_DEFAULT), "a snapshot removal", 0);
        found = true;
      }
      if (!found) break;
    }
    flush(true);
    if (xdmf_) write_xdmf(ctx);
  }

  bool want(const std::string& f) const { return std::find(fields_.begin(), fields_.end(), f) != fields_.end(); }

  [[noreturn]] void fail(const fs::path& file, const std::string& what, const std::string& reason) const {
    fail_because(what + " " + file.string() + ": " + reason);
  }
  // `why` names the file: "cannot write F: reason".
  [[noreturn]] void fail_because(const std::string& why) const {
    throw RunError("component '" + instance_ + "' (" + type_ + "): " + why +
                   (snapshots_written_.empty()       ? std::string()
                    : snapshots_written_.size() == 1 ? std::string(" (the snapshot written before stays readable)")
                                                     : " (the " + std::to_string(snapshots_written_.size()) +
                                                           " snapshots written before stay readable)"));
  }
  // Throws a RunError naming the file when an HDF5 call failed.
  hid_t check(hid_t id, const char* what) const {
    if (id < 0) fail(path_, std::string("cannot write ") + what + " to", h5::reason());
    return id;
  }
  void check(herr_t rc, const char* what, int) const {
    if (rc < 0) fail(path_, std::string("cannot write ") + what + " to", h5::reason());
  }

  // ---- small HDF5 helpers ----------------------------------------------------------
  Id group(hid_t parent, const std::string& name) {
    return Id(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "a group"), H5Gclose);
  }
  // Variable-length strings: their text lives in the global heap, so a long
  // scenario does not meet the 64 KiB limit of an attribute in the object header.
  void attr_strings(hid_t obj, const char* name, const std::vector<std::string>& values, bool scalar = false) {
    Id type = h5::string_type();
    const hsize_t n = values.size();
    Id space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Id a(check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), "an attribute"), H5Aclose);
    std::vector<const char*> ptrs;
    ptrs.reserve(values.size());
    for (const auto& v : values) ptrs.push_back(v.c_str());
    if (!ptrs.empty()) check(H5Awrite(a, type, ptrs.data()), "an attribute", 0);
  }
  void attr_string(hid_t obj, const char* name, const std::string& value) { attr_strings(obj, name, {value}, true); }
  void attr_doubles(hid_t obj, const char* name, const double* v, hsize_t n) {
    Id space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Id a(check(H5Acreate2(obj, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), "an attribute"), H5Aclose);
    check(H5Awrite(a, H5T_NATIVE_DOUBLE, v), "an attribute", 0);
  }
  void attr_double(hid_t obj, const char* name, double v) { attr_doubles(obj, name, &v, 1); }
  void attr_ints(hid_t obj, const char* name, const std::int64_t* v, hsize_t n) {
    Id space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
    Id a(check(H5Acreate2(obj, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), "an attribute"), H5Aclose);
    check(H5Awrite(a, H5T_NATIVE_INT64, v), "an attribute", 0);
  }
  void attr_int(hid_t obj, const char* name, std::int64_t v) { attr_ints(obj, name, &v, 1); }

  // A fixed-size dataset written at once; rank 1 or 2 (dims[1] components).
  void dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
               std::vector<hsize_t> dims) {
    Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Id d(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "a dataset"),
         H5Dclose);
    hsize_t count = 1;
    for (auto x : dims) count *= x;
    if (count > 0) check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "a dataset", 0);
    // The data may reach the file only now (HDF5's sieve buffer): a full disk shows here.
    check(H5Dclose(d.release()), "a dataset", 0);
  }

  // An extendible 1-D series dataset, appended to one value per call.
  Id series_dataset(hid_t parent, const std::string& name, hid_t file_type) {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 1024;
    Id space(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
    Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(plist, 1, &chunk);
    return Id(check(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, plist, H5P_DEFAULT), "a series"),
              H5Dclose);
  }
  // An extendible 2-D dataset [row][entry] for a vector diagnostic.
  Id vector_dataset(hid_t parent, const std::string& name, hsize_t length) {
    const hsize_t zero[2] = {0, length}, max[2] = {H5S_UNLIMITED, length};
    const hsize_t chunk[2] = {std::max<hsize_t>(1, std::min<hsize_t>(256, 65536 / length)), length};
    Id space(H5Screate_simple(2, zero, max), H5Sclose);
    Id plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(plist, 2, chunk);
    return Id(check(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, plist, H5P_DEFAULT),
                    "a vector series"),
              H5Dclose);
  }
  void append_row(hid_t d, const std::vector<double>& values) {
    const hsize_t length = values.size(), n[2] = {rows_ + 1, length}, start[2] = {rows_, 0}, count[2] = {1, length};
    check(H5Dset_extent(d, n), "a series row", 0);
    Id fspace(H5Dget_space(d), H5Sclose);
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    Id mspace(H5Screate_simple(2, count, nullptr), H5Sclose);
    check(H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, values.data()), "a series row", 0);
  }
  void append(hid_t d, hid_t mem_type, const void* value) {
    const hsize_t n = rows_ + 1, start = rows_, one = 1;
    check(H5Dset_extent(d, &n), "a series row", 0);
    Id fspace(H5Dget_space(d), H5Sclose);
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, &start, nullptr, &one, nullptr);
    Id mspace(H5Screate_simple(1, &one, nullptr), H5Sclose);
    check(H5Dwrite(d, mem_type, mspace, fspace, H5P_DEFAULT, value), "a series row", 0);
  }

  // ---- the file --------------------------------------------------------------------
  void open(const RunContext& ctx) {
    path_ = ctx.settings.output_file(file_);
    xmf_path_ = ctx.settings.output_file(xmf_);
    ctx.settings.output_file(xmf_ + ".tmp");  // (the sidecar is rewritten through it)
    Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // No lock: a reader (ParaView, h5py) may open the file while the run goes
    // on; it sees the file as of the last flush.
    H5Pset_file_locking(fapl, false, true);
    hid_t f = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (f < 0) fail(path_, "cannot create", h5::reason());
    file_id_ = Id(f, H5Fclose);

    const RunInfo& info = ctx.settings.run_info;
    attr_string(file_id_, "scenario", info.scenario_text);
    attr_string(file_id_, "scenario_file", info.scenario_file);
    std::vector<std::string> plugins;
    for (const auto& p : info.plugins) plugins.push_back(p.name + " " + p.version);
    attr_strings(file_id_, "plugins", plugins);
    attr_int(file_id_, "seed", static_cast<std::int64_t>(info.seed));
    attr_string(file_id_, "build_id", info.build_id);
    attr_string(file_id_, "start_time", info.start_time);
    attr_string(file_id_, "granflow_version", info.version);
    attr_double(file_id_, "time_step", ctx.settings.time_step);

    const SpeciesTable& sp = ctx.state.species;
    Id species = group(file_id_, "species");
    std::vector<const char*> names;
    std::vector<std::string> keep = sp.names();
    names.reserve(keep.size());
    for (const auto& n : keep) names.push_back(n.c_str());
    Id st = h5::string_type();
    dataset(species, "names", st, st, names.data(), {keep.size()});
    std::vector<double> rho[4];
    for (int s = 0; s < sp.size(); ++s) {
      rho[0].push_back(sp[s].density);
      rho[1].push_back(sp[s].density_gravity);
      rho[2].push_back(sp[s].density_collision);
      rho[3].push_back(sp[s].density_gas);
    }
    const char* rho_names[4] = {"density", "density_gravity", "density_collision", "density_gas"};
    for (int k = 0; k < 4; ++k)
      dataset(species, rho_names[k], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rho[k].data(), {rho[k].size()});

    snapshots_ = group(file_id_, "snapshots");
    series_ = group(file_id_, "series");
    series_time_ = series_dataset(series_, "time", H5T_IEEE_F64LE);
    attr_string(series_time_, "unit", "s");
    series_step_ = series_dataset(series_, "step", H5T_STD_I64LE);
    // The channel's set is fixed after setup (diagnostics.hpp), so these are all of them.
    for (const auto& d : ctx.state.diagnostics.series()) {
      // One group per publishing component.
      const std::string src = link_name(d.source);
      Id g = H5Lexists(series_, src.c_str(), H5P_DEFAULT) > 0
                 ? Id(check(H5Gopen2(series_, src.c_str(), H5P_DEFAULT), "a group"), H5Gclose)
                 : group(series_, src);
      Id ds = series_dataset(g, d.quantity, H5T_IEEE_F64LE);
      attr_string(ds, "unit", d.unit);
      attr_string(ds, "description", d.doc);
      attr_string(ds, "name", d.name());
      series_values_.push_back(std::move(ds));
    }
    for (const auto& v : ctx.state.diagnostics.vectors()) {
      const std::string src = link_name(v.source);
      Id g = H5Lexists(series_, src.c_str(), H5P_DEFAULT) > 0
                 ? Id(check(H5Gopen2(series_, src.c_str(), H5P_DEFAULT), "a group"), H5Gclose)
                 : group(series_, src);
      Id ds = vector_dataset(g, v.quantity, v.values.size());
      attr_string(ds, "unit", v.unit);
      attr_string(ds, "description", v.doc);
      attr_string(ds, "name", v.name());
      if (!v.coordinates.empty()) attr_doubles(ds, "coordinates", v.coordinates.data(), v.coordinates.size());
      series_vectors_.push_back(std::move(ds));
    }
    if (grid_ && ctx.state.grid) {
      const GridSpec& g = ctx.state.grid->spec();
      grid_group_ = group(file_id_, "grid");
      attr_doubles(grid_group_, "origin", g.origin.data(), 3);
      attr_doubles(grid_group_, "spacing", g.spacing.data(), 3);
      const std::int64_t cells[3] = {g.cells[0], g.cells[1], g.cells[2]};
      attr_ints(grid_group_, "cells", cells, 3);
      attr_int(grid_group_, "dimensions", g.dimensions);
      attr_string(grid_group_, "layout", "C order [nz][ny][nx] (x fastest), then components; cell-centred");
      if (ctx.state.gas.active) attr_double(grid_group_, "gas_viscosity", ctx.state.gas.viscosity);
    }
    flush(false);
  }

  void append_series(const RunContext& ctx) {
    const std::int64_t step = ctx.step;
    append(series_time_, H5T_NATIVE_DOUBLE, &ctx.time);
    append(series_step_, H5T_NATIVE_INT64, &step);
    const auto& all = ctx.state.diagnostics.series();
    for (std::size_t k = 0; k < series_values_.size() && k < all.size(); ++k)
      append(series_values_[k], H5T_NATIVE_DOUBLE, &all[k].value);
    const auto& vectors = ctx.state.diagnostics.vectors();
    for (std::size_t k = 0; k < series_vectors_.size() && k < vectors.size(); ++k)
      append_row(series_vectors_[k], vectors[k].values);
    ++rows_;
    last_row_step_ = step;
  }

  void write_snapshot(const RunContext& ctx) {
    char name[32];
    std::snprintf(name, sizeof name, "%06lld", static_cast<long long>(snapshots_written_.size()));
    const State& st = ctx.state;
    const auto& P = st.particles;
    const std::size_t n = P.size();
    // Rows in id order: row k is the same particle in every snapshot.
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    const std::int64_t* ids = P.id();
    std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });

    Id g = group(snapshots_, name);
    attr_double(g, "time", ctx.time);
    attr_int(g, "step", ctx.step);
    auto vec3 = [&](const char* field, const Vec3* v) {
      if (!want(field)) return;
      buf_.resize(3 * n);
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < 3; ++c) buf_[3 * k + static_cast<std::size_t>(c)] = v[order_[k]][c];
      dataset(g, field, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, buf_.data(), {n, 3});
    };
    vec3("position", P.position());
    vec3("velocity", P.velocity());
    vec3("angular_velocity", P.angular_velocity());
    if (want("radius")) {
      buf_.resize(n);
      for (std::size_t k = 0; k < n; ++k) buf_[k] = P.radius()[order_[k]];
      dataset(g, "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, buf_.data(), {n});
    }
    if (want("species")) {
      std::vector<std::int32_t> s(n);
      for (std::size_t k = 0; k < n; ++k) s[k] = P.species()[order_[k]];
      dataset(g, "species", H5T_STD_I32LE, H5T_NATIVE_INT32, s.data(), {n});
    }
    if (want("id")) {
      std::vector<std::int64_t> s(n);
      for (std::size_t k = 0; k < n; ++k) s[k] = ids[order_[k]];
      dataset(g, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, s.data(), {n});
    }
    const bool with_grid = grid_group_.valid() && st.grid;
    if (with_grid) {
      const GridFields& gf = *st.grid;
      const GridSpec& spec = gf.spec();
      Id gg = group(grid_group_, name);
      attr_double(gg, "time", ctx.time);
      attr_int(gg, "step", ctx.step);
      const auto names = gf.names();
      for (std::size_t f = 0; f < names.size(); ++f) {
        const int c = gf.components(static_cast<int>(f));
        std::vector<hsize_t> dims{static_cast<hsize_t>(spec.cells[2]), static_cast<hsize_t>(spec.cells[1]),
                                  static_cast<hsize_t>(spec.cells[0])};
        if (c > 1) dims.push_back(static_cast<hsize_t>(c));
        dataset(gg, link_name(names[f]), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, gf.data(static_cast<int>(f)), dims);
      }
    }
    snapshots_written_.push_back({name, ctx.time, n, with_grid});
    last_snapshot_step_ = ctx.step;
    flush(true);
    if (xdmf_) write_xdmf(ctx);
  }

  int file_descriptor() const {
    void* handle = nullptr;
    if (H5Fget_vfd_handle(file_id_, H5P_DEFAULT, &handle) < 0 || !handle) return -1;
    return *static_cast<int*>(handle);
  }

  // H5Fflush hands HDF5's metadata to the system; fsync (at snapshots) puts
  // it on the disk before the .xmf names the snapshot.
  //
  // A flush writes the superblock (at the start of the file, which always
  // fits) with the new end of file, and the other metadata at its end (which
  // may not fit). If the disk filled up in between, the file would claim a
  // size it does not have and no longer open. So the space is reserved
  // first: a disk that is full fails here, before the flush, and the file
  // stays as of its last flush.
  void flush(bool sync) {
    const int fd = file_descriptor();
    hsize_t need = 0;
    struct stat st {};
    if (fd >= 0 && H5Fget_filesize(file_id_, &need) >= 0 && ::fstat(fd, &st) == 0 &&
        need > static_cast<hsize_t>(st.st_size)) {
      const int err = ::posix_fallocate(fd, st.st_size, static_cast<off_t>(need - static_cast<hsize_t>(st.st_size)));
      if (err != 0 && err != EOPNOTSUPP && err != EINVAL) fail(path_, "cannot write to", std::strerror(err));
    }
    check(H5Fflush(file_id_, H5F_SCOPE_LOCAL), "the file contents", 0);
    if (sync && fd >= 0 && ::fsync(fd) != 0 && errno != EINVAL) fail(path_, "cannot sync", std::strerror(errno));
  }

  // Atomic: a reader sees the old sidecar or the new one, never half of one.
  void write_xdmf(const RunContext& ctx) {
    const GridFields* grid = ctx.state.grid && grid_group_.valid() ? &*ctx.state.grid : nullptr;
    const std::string why = write_durably(xmf_path_, xdmf_text(file_, snapshots_written_, fields_, grid));
    if (!why.empty()) fail_because(why);
  }

  // ---- closing -----------------------------------------------------------------------
  void close_objects() {
    series_values_.clear();
    series_vectors_.clear();
    series_time_.reset();
    series_step_.reset();
    series_.reset();
    grid_group_.reset();
    snapshots_.reset();
  }
  void close() {
    if (!file_id_.valid()) return;
    close_objects();
    if (!failed_) {
      try {
        flush(true);  // the same reservation as at each snapshot, before the closing writes
      } catch (const RunError&) {
        failed_ = true;
        seal();
        throw;
      }
    }
    const hid_t f = file_id_.release();  // closed here, so that a failure is seen
    if (H5Fclose(f) < 0) {
      const std::string why = h5::reason();
      // Still open inside HDF5: let it go without writing (it would
      // otherwise be closed, and fail again, when the library unloads).
      file_id_ = Id(f, H5Fclose);
      const bool first = !failed_;
      failed_ = true;
      seal();
      if (first) fail(path_, "cannot close", why);
    }
  }
  // After a failed write: point the file's descriptor at an anonymous
  // in-memory file, so that the metadata HDF5 still holds (and writes when it
  // closes the file) goes nowhere; the file on disk stays as of its last
  // flush, readable, and HDF5 closes it cleanly (a file it failed to close
  // crashes the library when it unloads).
  void seal() {
    if (!file_id_.valid()) return;
    if (const int fd = file_descriptor(); fd >= 0) {
      const int sink = ::memfd_create("granflow-sealed-hdf5", MFD_CLOEXEC);
      if (sink >= 0) {
        ::dup2(sink, fd);
        ::close(sink);
      }
    }
    close_objects();
    // This can still fail (a file-size limit refuses the final truncate
    // even on the sink); the file is then left to HDF5, which is never shut
    // down (hold_hdf5), and the system closes it at exit.
    H5Fclose(file_id_.release());
    H5Eclear2(H5E_DEFAULT);
  }

  std::string instance_, type_, file_, xmf_;
  long long snapshot_every_;
  bool final_snapshot_, xdmf_, grid_;
  std::vector<std::string> fields_;
  long long every_ = 1;
  fs::path path_, xmf_path_;
  Id file_id_, snapshots_, series_, series_time_, series_step_, grid_group_;
  std::vector<Id> series_values_, series_vectors_;
  std::vector<SnapshotRecord> snapshots_written_;
  std::vector<std::size_t> order_;
  std::vector<double> buf_;
  std::int64_t calls_ = 0;
  hsize_t rows_ = 0;
  std::int64_t last_snapshot_step_ = -1, last_row_step_ = -1;
  bool failed_ = false;
  bool resume_ = false;  // a restarted run reopens its file at the first call
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Hdf5Writer>(Family::output))
