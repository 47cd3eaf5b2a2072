#include "granflow/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace granflow {

namespace fs = std::filesystem;

// ---- writer / reader of named values -------------------------------------------------

CheckpointValue& CheckpointWriter::slot(const std::string& key) {
  if (key.empty() || key.find('/') == 0) throw std::logic_error("checkpoint key '" + key + "' is not a plain name");
  CheckpointValue& v = data_[prefix_ + key];
  v = CheckpointValue{};
  return v;
}
void CheckpointWriter::put(const std::string& key, const std::string& v) {
  auto& s = slot(key);
  s.kind = CheckpointValue::Kind::text;
  s.text = v;
}
void CheckpointWriter::put(const std::string& key, std::vector<double> v, std::size_t columns) {
  auto& s = slot(key);
  s.kind = CheckpointValue::Kind::f64;
  s.columns = columns;
  s.f64 = std::move(v);
}
void CheckpointWriter::put(const std::string& key, std::vector<std::int64_t> v, std::size_t columns) {
  auto& s = slot(key);
  s.kind = CheckpointValue::Kind::i64;
  s.columns = columns;
  s.i64 = std::move(v);
}
void CheckpointWriter::put(const std::string& key, std::vector<std::uint32_t> v) {
  auto& s = slot(key);
  s.kind = CheckpointValue::Kind::u32;
  s.u32 = std::move(v);
}
void CheckpointWriter::put(const std::string& key, std::vector<std::uint8_t> v) {
  auto& s = slot(key);
  s.kind = CheckpointValue::Kind::u8;
  s.u8 = std::move(v);
}

namespace {
const char* kind_name(CheckpointValue::Kind k) {
  switch (k) {
    case CheckpointValue::Kind::f64: return "float64 values";
    case CheckpointValue::Kind::i64: return "int64 values";
    case CheckpointValue::Kind::u32: return "uint32 values";
    case CheckpointValue::Kind::u8: return "uint8 values";
    case CheckpointValue::Kind::text: return "a string";
  }
  return "?";
}
}  // namespace

InputError CheckpointReader::error(const std::string& message) const {
  return InputError(SourceLocation{file_, 0, 0}, (owner_.empty() ? "" : owner_ + ": ") + message);
}
bool CheckpointReader::has(const std::string& key) const { return data_.count(prefix_ + key) > 0; }
const CheckpointValue& CheckpointReader::get(const std::string& key, CheckpointValue::Kind kind) const {
  auto it = data_.find(prefix_ + key);
  if (it == data_.end())
    throw error("the checkpoint lacks '" + prefix_ + key +
                "' (written by another version of the component, or damaged); restart from a checkpoint this "
                "build wrote");
  if (it->second.kind != kind)
    throw error("'" + prefix_ + key + "' holds " + kind_name(it->second.kind) + ", expected " + kind_name(kind));
  return it->second;
}
double CheckpointReader::number(const std::string& key) const {
  const auto& v = numbers(key);
  if (v.size() != 1) throw error("'" + prefix_ + key + "' holds " + std::to_string(v.size()) + " values, expected 1");
  return v[0];
}
std::int64_t CheckpointReader::integer(const std::string& key) const {
  const auto& v = integers(key);
  if (v.size() != 1) throw error("'" + prefix_ + key + "' holds " + std::to_string(v.size()) + " values, expected 1");
  return v[0];
}
void CheckpointReader::require_set(const std::string& key, const std::string& why) const {
  if (!flag(key)) throw error("'" + prefix_ + key + "' is not set, but " + why + " (a damaged checkpoint?)");
}
const std::string& CheckpointReader::text(const std::string& key) const {
  return get(key, CheckpointValue::Kind::text).text;
}
const std::vector<double>& CheckpointReader::numbers(const std::string& key) const {
  return get(key, CheckpointValue::Kind::f64).f64;
}
const std::vector<std::int64_t>& CheckpointReader::integers(const std::string& key) const {
  return get(key, CheckpointValue::Kind::i64).i64;
}
const std::vector<std::uint32_t>& CheckpointReader::indices(const std::string& key) const {
  return get(key, CheckpointValue::Kind::u32).u32;
}
const std::vector<std::uint8_t>& CheckpointReader::bytes(const std::string& key) const {
  return get(key, CheckpointValue::Kind::u8).u8;
}

// ---- HDF5 ----------------------------------------------------------------------------

namespace {

// HDF5's own shutdown at exit is turned off (see plugins/output/hdf5: it
// crashes on a file it failed to close); errors are reported here, not printed.
void quiet_hdf5() {
  static const bool once = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)once;
}

herr_t innermost(unsigned, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (out->empty() && e->desc && *e->desc) *out = e->desc;
  return 0;
}
std::string reason() {
  std::string d;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &d);
  H5Eclear2(H5E_DEFAULT);
  return d.empty() ? "unknown HDF5 error" : d;
}

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

hid_t string_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// Test hook (docs/architecture.md): GRANFLOW_TEST_KILL_IN_CHECKPOINT=N kills
// the process with SIGKILL while it writes its N-th checkpoint, half way
// through the temporary file, so the tests can check what a kill leaves.
void maybe_killed(int& written_values, std::size_t total) {
  static int checkpoint_number = 0;
  if (written_values == 0) ++checkpoint_number;
  ++written_values;
  static const char* env = std::getenv("GRANFLOW_TEST_KILL_IN_CHECKPOINT");
  if (env && std::atoi(env) == checkpoint_number && static_cast<std::size_t>(written_values) == total / 2 + 1) {
    ::kill(::getpid(), SIGKILL);
  }
}

void sync_path(const std::string& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw RunError("cannot open " + p + " to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd), err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) throw RunError("cannot sync " + p + ": " + std::strerror(err));
}

}  // namespace

void write_checkpoint_file(const std::string& path, const CheckpointData& data) {
  quiet_hdf5();
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) {
    ::unlink(tmp.c_str());
    throw RunError("cannot write checkpoint " + path + ": " + what + " (earlier checkpoints are left as they were)");
  };
  {
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_file_locking(fapl, false, true);
    Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
    if (f < 0) fail("cannot create " + tmp + ": " + reason());
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl, 1);
    {
      Handle st(string_type(), H5Tclose);
      Handle space(H5Screate(H5S_SCALAR), H5Sclose);
      Handle a(H5Acreate2(f, "format", st, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      const char* fmt = kCheckpointFormat;
      if (a < 0 || H5Awrite(a, st, &fmt) < 0) fail(reason());
    }
    int written = 0;
    for (const auto& [key, v] : data) {
      maybe_killed(written, data.size());
      using K = CheckpointValue::Kind;
      if (v.kind == K::text) {
        Handle st(string_type(), H5Tclose);
        Handle space(H5Screate(H5S_SCALAR), H5Sclose);
        Handle d(H5Dcreate2(f, key.c_str(), st, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
        const char* p = v.text.c_str();
        if (d < 0 || H5Dwrite(d, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0) fail(key + ": " + reason());
        continue;
      }
      const void* buf = nullptr;
      std::size_t n = 0;
      hid_t ftype = 0, mtype = 0;
      switch (v.kind) {
        case K::f64: buf = v.f64.data(), n = v.f64.size(), ftype = H5T_IEEE_F64LE, mtype = H5T_NATIVE_DOUBLE; break;
        case K::i64: buf = v.i64.data(), n = v.i64.size(), ftype = H5T_STD_I64LE, mtype = H5T_NATIVE_INT64; break;
        case K::u32: buf = v.u32.data(), n = v.u32.size(), ftype = H5T_STD_U32LE, mtype = H5T_NATIVE_UINT32; break;
        case K::u8: buf = v.u8.data(), n = v.u8.size(), ftype = H5T_STD_U8LE, mtype = H5T_NATIVE_UINT8; break;
        case K::text: break;
      }
      const std::size_t cols = v.columns > 1 ? v.columns : 1;
      if (n % cols != 0) throw std::logic_error("checkpoint value '" + key + "' is not a whole number of rows");
      hsize_t dims[2] = {n / cols, cols};
      Handle space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose);
      Handle d(H5Dcreate2(f, key.c_str(), ftype, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (d < 0 || (n > 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)) fail(key + ": " + reason());
    }
    const hid_t id = f.id;
    f.id = -1;
    if (H5Fclose(id) < 0) fail(reason());
  }
  try {
    sync_path(tmp, O_RDONLY);
  } catch (const RunError& e) {
    fail(e.what());
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(std::string("cannot rename the temporary file: ") + std::strerror(errno));
  // The rename reaches the disk with the folder's own sync.
  const fs::path dir = fs::path(path).parent_path();
  sync_path(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
}

namespace {

struct Visit {
  CheckpointData* data;
  std::string error;
};

herr_t read_one(hid_t root, const char* name, const H5L_info_t*, void* op) {
  auto* visit = static_cast<Visit*>(op);
  Handle obj(H5Oopen(root, name, H5P_DEFAULT), H5Oclose);
  if (obj < 0) {
    visit->error = std::string("cannot open '") + name + "': " + reason();
    return -1;
  }
  if (H5Iget_type(obj) != H5I_DATASET) return 0;
  Handle type(H5Dget_type(obj), H5Tclose);
  Handle space(H5Dget_space(obj), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  if (rank < 0 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0) {
    visit->error = std::string("'") + name + "' has an unexpected shape";
    return -1;
  }
  CheckpointValue v;
  using K = CheckpointValue::Kind;
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  herr_t rc = 0;
  if (cls == H5T_STRING) {
    v.kind = K::text;
    Handle st(string_type(), H5Tclose);
    char* p = nullptr;
    rc = H5Dread(obj, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (rc >= 0 && p) {
      v.text = p;
      H5free_memory(p);
    }
  } else {
    const std::size_t n = rank == 0 ? 1 : static_cast<std::size_t>(dims[0] * (rank == 2 ? dims[1] : 1));
    v.columns = rank == 2 ? static_cast<std::size_t>(dims[1]) : 1;
    void* buf = nullptr;
    hid_t mtype = 0;
    if (cls == H5T_FLOAT && size == 8) v.kind = K::f64, v.f64.resize(n), buf = v.f64.data(), mtype = H5T_NATIVE_DOUBLE;
    else if (cls == H5T_INTEGER && size == 8) v.kind = K::i64, v.i64.resize(n), buf = v.i64.data(), mtype = H5T_NATIVE_INT64;
    else if (cls == H5T_INTEGER && size == 4) v.kind = K::u32, v.u32.resize(n), buf = v.u32.data(), mtype = H5T_NATIVE_UINT32;
    else if (cls == H5T_INTEGER && size == 1) v.kind = K::u8, v.u8.resize(n), buf = v.u8.data(), mtype = H5T_NATIVE_UINT8;
    else {
      visit->error = std::string("'") + name + "' has an unexpected element type";
      return -1;
    }
    if (n > 0) rc = H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  }
  if (rc < 0) {
    visit->error = std::string("cannot read '") + name + "': " + reason();
    return -1;
  }
  (*visit->data)[name] = std::move(v);
  return 0;
}

}  // namespace

CheckpointData read_checkpoint_file(const std::string& path) {
  quiet_hdf5();
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(where, fs::exists(path, ec) ? "the checkpoint is not a regular file"
                                                 : "no such checkpoint file; give a checkpoint_*.h5 a run wrote");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(where, "not a granflow checkpoint (not an HDF5 file); give a checkpoint_*.h5 a run wrote");
  }
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_file_locking(fapl, false, true);
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
  if (f < 0)
    throw InputError(where, "cannot read the checkpoint (truncated or damaged?): " + reason() +
                                "; restart from an earlier checkpoint of the run");
  {
    std::string fmt;
    if (H5Aexists(f, "format") > 0) {
      Handle a(H5Aopen(f, "format", H5P_DEFAULT), H5Aclose);
      Handle st(string_type(), H5Tclose);
      char* p = nullptr;
      if (a >= 0 && H5Aread(a, st, &p) >= 0 && p) {
        fmt = p;
        H5free_memory(p);
      }
    }
    H5Eclear2(H5E_DEFAULT);
    if (fmt != kCheckpointFormat)
      throw InputError(where, "not a granflow checkpoint (an HDF5 file without the attribute format = '" +
                                  std::string(kCheckpointFormat) + "'" + (fmt.empty() ? "" : ", it has '" + fmt + "'") +
                                  "); give a checkpoint_*.h5 a run wrote");
  }
  CheckpointData data;
  Visit visit{&data, {}};
  if (H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, read_one, &visit) < 0)
    throw InputError(where, "cannot read the checkpoint (truncated or damaged?): " +
                                (visit.error.empty() ? reason() : visit.error) +
                                "; restart from an earlier checkpoint of the run");
  return data;
}

}  // namespace granflow
