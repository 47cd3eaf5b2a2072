// Fuzzes the checkpoint reader and the restart at the level of datasets: a
// valid HDF5 container is written from the layout of a real checkpoint of
// the fuzzers' scene (taken by this build at start), after the input's bytes
// have changed it: datasets removed, added, retyped (float32, big-endian,
// unsigned, compound, arrays, variable-length sequences, fixed-length
// strings, strings for numbers), reshaped (rank 0 to 3, other column counts),
// resized so that counts disagree, declared huge without data (chunked, never
// written: 1e12 particles in a few kilobytes), given extreme values (NaN,
// indices past the end), replaced by links or groups, and the format
// attribute changed. The file is read (read_checkpoint_image) and, when it
// reads, restarted from and run a few steps (tests/fuzz/fuzz_support.hpp).
// A refused checkpoint is the expected outcome; anything else is a bug.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "fuzz_support.hpp"
#include "granflow/checkpoint.hpp"

using namespace granflow;

namespace {

// The element types an entry may be stored as.
enum class Type {
  f64,
  f32,
  f64be,
  i64,
  i64be,
  u64,
  i32,
  u32,
  u32be,
  i16,
  u8,
  i8,
  vstr,
  fstr,
  compound,
  array3,
  vlen,
  opaque
};
constexpr int kTypes = 18;
bool is_float(Type t) {
  return t == Type::f64 || t == Type::f32 || t == Type::f64be || t == Type::compound || t == Type::array3 ||
         t == Type::vlen;
}
bool is_text(Type t) { return t == Type::vstr || t == Type::fstr; }

struct Entry {
  std::string key;
  Type type = Type::f64;
  int rank = 1;                  // 0 (scalar) to 3
  std::vector<hsize_t> dims{0};  // the declared extent
  bool null_space = false;       // H5S_NULL
  bool unwritten = false;        // chunked and never written: the extent without the data
  int link = 0;                  // 1: a soft link to `target`, 2: an external link
  std::string target;
  std::vector<double> f;        // values of the float types
  std::vector<std::int64_t> i;  // values of the integer types
  std::string text;             // the strings'
};

std::uint64_t count(const Entry& e) {
  std::uint64_t n = 1;
  for (int d = 0; d < e.rank; ++d)
    n = e.dims[static_cast<std::size_t>(d)] && n > UINT64_MAX / e.dims[static_cast<std::size_t>(d)]
            ? UINT64_MAX
            : n * e.dims[static_cast<std::size_t>(d)];
  return n;
}

std::vector<Entry> reference;  // the real checkpoint, as entries
std::uint64_t particles = 0;   // its particle count (for indices just past the end)

std::vector<Entry> entries_of(const CheckpointData& data) {
  std::vector<Entry> out;
  using K = CheckpointValue::Kind;
  for (const auto& [key, v] : data) {
    Entry e;
    e.key = key;
    std::size_t n = 0;
    switch (v.kind) {
      case K::f64:
        e.type = Type::f64, e.f = v.f64, n = v.f64.size();
        break;
      case K::i64:
        e.type = Type::i64, e.i = v.i64, n = v.i64.size();
        break;
      case K::u32:
        e.type = Type::u32, e.i.assign(v.u32.begin(), v.u32.end()), n = v.u32.size();
        break;
      case K::u8:
        e.type = Type::u8, e.i.assign(v.u8.begin(), v.u8.end()), n = v.u8.size();
        break;
      case K::text:
        e.type = Type::vstr, e.text = v.text, e.rank = 0, e.dims = {};
        break;
    }
    if (v.kind != K::text) {
      const std::size_t cols = v.columns > 1 ? v.columns : 1;
      e.rank = cols > 1 ? 2 : 1;
      e.dims = cols > 1 ? std::vector<hsize_t>{n / cols, cols} : std::vector<hsize_t>{n};
    }
    out.push_back(std::move(e));
  }
  return out;
}

double extreme_double(FuzzedDataProvider& in) {
  static const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                                  INFINITY,
                                  -INFINITY,
                                  0.0,
                                  -0.0,
                                  1e308,
                                  -1e308,
                                  4.9e-324,
                                  -1,
                                  1,
                                  0.5,
                                  1e6,
                                  -1e6,
                                  2.08e-6,
                                  55e-6};
  if (in.ConsumeBool()) return in.ConsumeFloatingPoint<double>();
  return values[in.ConsumeIntegralInRange<std::size_t>(0, std::size(values) - 1)];
}
std::int64_t extreme_integer(FuzzedDataProvider& in) {
  const std::int64_t n = static_cast<std::int64_t>(particles);
  const std::int64_t values[] = {
      0, -1,    1,     2,    INT64_MIN, INT64_MAX, INT32_MAX, std::int64_t{UINT32_MAX}, std::int64_t{1} << 32,
      n, n + 1, n - 1, 1000, 255,       256};
  if (in.ConsumeBool()) return in.ConsumeIntegral<std::int64_t>();
  return values[in.ConsumeIntegralInRange<std::size_t>(0, std::size(values) - 1)];
}
// A double's value as an integer without undefined behaviour.
std::int64_t to_integer(double v) {
  if (!(v == v)) return 0;
  if (v >= 9.2e18) return INT64_MAX;
  if (v <= -9.2e18) return INT64_MIN;
  return static_cast<std::int64_t>(v);
}

// Values to fill an entry with, as many as its extent holds (capped: a bigger
// extent is declared without its data). Variable-length values are capped
// lower: HDF5 puts each in the global heap, and 65,536 of them took the
// sanitized target 7 minutes to write (a libFuzzer timeout in CI, input
// 7f00 6868 6868 0020 ff00 6b), with nothing more to find in the reader.
constexpr std::uint64_t kMaxWritten = 1 << 16, kMaxWrittenVariable = 1 << 10;
void fit_values(Entry& e) {
  const std::uint64_t n = count(e);
  if (n > (e.type == Type::vlen || e.type == Type::vstr ? kMaxWrittenVariable : kMaxWritten)) {
    e.unwritten = true;
    return;
  }
  if (is_float(e.type))
    e.f.resize(n, 0.0);
  else
    e.i.resize(n, 0);
}

void mutate(std::vector<Entry>& entries, FuzzedDataProvider& in, int& format_mode) {
  const int ops = in.ConsumeIntegralInRange(0, 12);
  for (int k = 0; k < ops && in.remaining_bytes() > 0; ++k) {
    const int op = in.ConsumeIntegralInRange(0, 14);
    if (op == 10) {  // the root attribute
      format_mode = in.ConsumeIntegralInRange(0, 5);
      continue;
    }
    if (op == 7 || entries.empty()) {  // an extra dataset
      Entry e;
      if (!entries.empty() && in.ConsumeBool()) {
        const std::string& base = entries[in.ConsumeIntegralInRange<std::size_t>(0, entries.size() - 1)].key;
        e.key = in.ConsumeBool() ? base + "/" + in.ConsumeRandomLengthString(8)
                                 : base.substr(0, base.rfind('/') + 1) + in.ConsumeRandomLengthString(12);
      } else {
        e.key = in.ConsumeRandomLengthString(24);
      }
      if (e.key.empty() || e.key.back() == '/') e.key += "x";
      e.type = static_cast<Type>(in.ConsumeIntegralInRange(0, kTypes - 1));
      e.rank = in.ConsumeIntegralInRange(0, 2);
      e.dims.assign(static_cast<std::size_t>(e.rank), 0);
      for (auto& d : e.dims) d = in.ConsumeIntegralInRange<hsize_t>(0, 8);
      e.text = in.ConsumeRandomLengthString(32);
      fit_values(e);
      entries.push_back(std::move(e));
      continue;
    }
    const std::size_t at = in.ConsumeIntegralInRange<std::size_t>(0, entries.size() - 1);
    Entry& e = entries[at];
    switch (op) {
      case 0:
        entries.erase(entries.begin() + static_cast<std::ptrdiff_t>(at));
        break;
      case 1: {  // another element type, the values converted
        const Type t = static_cast<Type>(in.ConsumeIntegralInRange(0, kTypes - 1));
        if (is_float(t) && !is_float(e.type)) e.f.assign(e.i.begin(), e.i.end());
        if (!is_float(t) && is_float(e.type)) {
          e.i.clear();
          for (double v : e.f) e.i.push_back(to_integer(v));
        }
        if (is_text(e.type) && !is_text(t)) e.rank = 1, e.dims = {1};
        if (is_text(t) && in.ConsumeBool()) e.text = e.key;
        e.type = t;
        fit_values(e);
        break;
      }
      case 2: {  // another length: counts that disagree
        if (e.rank == 0) e.rank = 1, e.dims = {1};
        const hsize_t n = e.dims[0];
        const hsize_t choices[] = {0, 1, n ? n - 1 : 0, n + 1, 2 * n, n + 3, in.ConsumeIntegral<std::uint16_t>()};
        e.dims[0] = choices[in.ConsumeIntegralInRange<std::size_t>(0, std::size(choices) - 1)];
        fit_values(e);
        break;
      }
      case 3: {  // a huge declared extent, no data behind it
        if (e.rank == 0) e.rank = 1, e.dims = {1};
        const hsize_t huge[] = {
            hsize_t{1} << 31, hsize_t{1} << 32, (hsize_t{1} << 32) + 1, 1000000000000ull,
            3000000000000ull, hsize_t{1} << 62, (hsize_t{1} << 61) + 3, in.ConsumeIntegral<hsize_t>()};
        e.dims[in.ConsumeIntegralInRange<std::size_t>(0, e.dims.size() - 1)] =
            huge[in.ConsumeIntegralInRange<std::size_t>(0, std::size(huge) - 1)];
        e.unwritten = true;
        break;
      }
      case 4: {  // another shape
        e.rank = in.ConsumeIntegralInRange(0, 3);
        e.dims.assign(static_cast<std::size_t>(e.rank), 1);
        for (auto& d : e.dims) d = in.ConsumeIntegralInRange<hsize_t>(0, 12);
        fit_values(e);
        break;
      }
      case 5: {  // extreme values at some elements
        const int times = in.ConsumeIntegralInRange(1, 4);
        for (int t = 0; t < times; ++t) {
          if (is_float(e.type) && !e.f.empty())
            e.f[in.ConsumeIntegralInRange<std::size_t>(0, e.f.size() - 1)] = extreme_double(in);
          if (!is_float(e.type) && !e.i.empty())
            e.i[in.ConsumeIntegralInRange<std::size_t>(0, e.i.size() - 1)] = extreme_integer(in);
        }
        break;
      }
      case 6:  // a string where numbers are expected
        e.type = in.ConsumeBool() ? Type::vstr : Type::fstr;
        e.rank = in.ConsumeBool() ? 0 : 1, e.dims.assign(static_cast<std::size_t>(e.rank), 1);
        e.text = in.ConsumeRandomLengthString(16);
        break;
      case 8:
        e.null_space = true;
        break;
      case 9:
        e.link = in.ConsumeBool() ? 1 : 2;
        e.target = "/" + entries[in.ConsumeIntegralInRange<std::size_t>(0, entries.size() - 1)].key;
        break;
      case 11: {  // the text: lines dropped, added, changed
        const int how = in.ConsumeIntegralInRange(0, 4);
        if (how == 0) e.text = in.ConsumeRandomLengthString(64);
        if (how == 1) e.text += in.ConsumeRandomLengthString(16) + "\n";
        if (how == 2 && !e.text.empty())
          e.text.erase(e.text.rfind('\n', e.text.size() - 2) == std::string::npos
                           ? 0
                           : e.text.rfind('\n', e.text.size() - 2) + 1);
        if (how == 3) e.text = e.text + e.text;
        if (how == 4 && !e.text.empty())
          e.text[in.ConsumeIntegralInRange<std::size_t>(0, e.text.size() - 1)] = in.ConsumeIntegral<char>();
        break;
      }
      case 12: {  // another entry's contents under this name
        Entry& other = entries[in.ConsumeIntegralInRange<std::size_t>(0, entries.size() - 1)];
        std::string key = e.key;
        Entry copy = other;
        copy.key = key;
        e = std::move(copy);
        break;
      }
      case 13:
        e.key += "/" + in.ConsumeRandomLengthString(6) + "x";
        break;    // a group where the dataset was
      case 14: {  // every element one extreme value
        if (is_float(e.type))
          std::fill(e.f.begin(), e.f.end(), extreme_double(in));
        else
          std::fill(e.i.begin(), e.i.end(), extreme_integer(in));
        break;
      }
      default:
        break;
    }
  }
}

struct H {  // an HDF5 id, closed at the end of its scope
  hid_t id;
  herr_t (*close)(hid_t);
  H(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  H(const H&) = delete;
  H& operator=(const H&) = delete;
  ~H() {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

hid_t vstring() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// The file type of an entry (a new id the caller closes).
hid_t file_type(const Entry& e) {
  switch (e.type) {
    case Type::f64:
      return H5Tcopy(H5T_IEEE_F64LE);
    case Type::f32:
      return H5Tcopy(H5T_IEEE_F32LE);
    case Type::f64be:
      return H5Tcopy(H5T_IEEE_F64BE);
    case Type::i64:
      return H5Tcopy(H5T_STD_I64LE);
    case Type::i64be:
      return H5Tcopy(H5T_STD_I64BE);
    case Type::u64:
      return H5Tcopy(H5T_STD_U64LE);
    case Type::i32:
      return H5Tcopy(H5T_STD_I32LE);
    case Type::u32:
      return H5Tcopy(H5T_STD_U32LE);
    case Type::u32be:
      return H5Tcopy(H5T_STD_U32BE);
    case Type::i16:
      return H5Tcopy(H5T_STD_I16LE);
    case Type::u8:
      return H5Tcopy(H5T_STD_U8LE);
    case Type::i8:
      return H5Tcopy(H5T_STD_I8LE);
    case Type::vstr:
      return vstring();
    case Type::fstr: {
      hid_t t = H5Tcopy(H5T_C_S1);
      H5Tset_size(t, std::max<std::size_t>(e.text.size(), 1));
      return t;
    }
    case Type::compound: {
      hid_t t = H5Tcreate(H5T_COMPOUND, 8);
      H5Tinsert(t, "x", 0, H5T_IEEE_F64LE);
      return t;
    }
    case Type::array3: {
      const hsize_t three = 3;
      return H5Tarray_create2(H5T_IEEE_F64LE, 1, &three);
    }
    case Type::vlen:
      return H5Tvlen_create(H5T_IEEE_F64LE);
    case Type::opaque:
      return H5Tcreate(H5T_OPAQUE, 4);
  }
  return -1;
}

void write_values(hid_t d, const Entry& e, std::uint64_t n) {
  if (n == 0) return;
  switch (e.type) {
    case Type::vstr: {
      std::vector<const char*> p(n, e.text.c_str());
      H ft(vstring(), H5Tclose);
      H5Dwrite(d, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
      return;
    }
    case Type::fstr: {
      const std::size_t len = std::max<std::size_t>(e.text.size(), 1);
      std::vector<char> b(n * len, 0);
      for (std::uint64_t k = 0; k < n; ++k) std::memcpy(b.data() + k * len, e.text.data(), e.text.size());
      H ft(file_type(e), H5Tclose);
      H5Dwrite(d, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
      return;
    }
    case Type::compound: {
      H mt(H5Tcreate(H5T_COMPOUND, 8), H5Tclose);
      H5Tinsert(mt, "x", 0, H5T_NATIVE_DOUBLE);
      H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.f.data());
      return;
    }
    case Type::array3: {
      const hsize_t three = 3;
      std::vector<double> b(3 * n, 0.0);
      std::copy(e.f.begin(), e.f.begin() + static_cast<std::ptrdiff_t>(std::min<std::uint64_t>(n, e.f.size())),
                b.begin());
      H mt(H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &three), H5Tclose);
      H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
      return;
    }
    case Type::vlen: {
      std::vector<hvl_t> b(n);
      for (std::uint64_t k = 0; k < n; ++k) b[k].len = 1, b[k].p = const_cast<double*>(&e.f[k]);
      H mt(H5Tvlen_create(H5T_NATIVE_DOUBLE), H5Tclose);
      H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
      return;
    }
    case Type::opaque: {
      std::vector<std::int32_t> b(n);
      for (std::uint64_t k = 0; k < n; ++k) b[k] = static_cast<std::int32_t>(e.i[k] & 0x7fffffff);
      H ft(file_type(e), H5Tclose);
      H5Dwrite(d, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
      return;
    }
    default:  // the numbers, converted by HDF5 to the file type
      if (is_float(e.type))
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.f.data());
      else
        H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.i.data());
  }
}

void write_entry(hid_t f, hid_t lcpl, const Entry& e) {
  if (e.link == 1) {
    H5Lcreate_soft(e.target.c_str(), f, e.key.c_str(), lcpl, H5P_DEFAULT);
    return;
  }
  if (e.link == 2) {
    H5Lcreate_external("elsewhere.h5", e.target.c_str(), f, e.key.c_str(), lcpl, H5P_DEFAULT);
    return;
  }
  std::vector<hsize_t> max(e.dims.size(), H5S_UNLIMITED);
  H space(e.null_space  ? H5Screate(H5S_NULL)
          : e.rank == 0 ? H5Screate(H5S_SCALAR)
                        : H5Screate_simple(e.rank, e.dims.data(), e.unwritten ? max.data() : nullptr),
          H5Sclose);
  H dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (e.unwritten && e.rank > 0 && !e.null_space) {
    std::vector<hsize_t> chunk(e.dims.size(), 1);
    H5Pset_chunk(dcpl, e.rank, chunk.data());
  }
  H type(file_type(e), H5Tclose);
  H d(H5Dcreate2(f, e.key.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (d < 0 || e.null_space || e.unwritten) return;
  const std::uint64_t n = count(e);
  if (is_float(e.type) ? e.f.size() < n : !is_text(e.type) && e.i.size() < n) return;
  write_values(d, e, n);
}

void write_format(hid_t f, int mode) {
  if (mode == 1) return;  // none
  const char* text = mode == 2 ? "granflow checkpoint 2" : kCheckpointFormat;
  H scalar(H5Screate(H5S_SCALAR), H5Sclose);
  const hsize_t two = 2;
  H pair(H5Screate_simple(1, &two, nullptr), H5Sclose);
  if (mode == 3) {  // an array of strings
    H st(vstring(), H5Tclose);
    const char* p[2] = {text, text};
    H a(H5Acreate2(f, "format", st, pair, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(a, st, p);
  } else if (mode == 4) {  // a fixed-length string
    H st(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(st, std::strlen(text));
    H a(H5Acreate2(f, "format", st, scalar, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(a, st, text);
  } else if (mode == 5) {  // a number
    const std::int64_t one = 1;
    H a(H5Acreate2(f, "format", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(a, H5T_NATIVE_INT64, &one);
  } else {
    H st(vstring(), H5Tclose);
    H a(H5Acreate2(f, "format", st, scalar, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(a, st, &text);
  }
}

// The entries as an HDF5 file image (HDF5's core driver: nothing on disk).
std::vector<unsigned char> file_image(const std::vector<Entry>& entries, int format_mode) {
  H fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_core(fapl, 1 << 16, false);
  H f(H5Fcreate("generated.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
  if (f < 0) std::abort();
  H lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  write_format(f, format_mode);
  for (const auto& e : entries) write_entry(f, lcpl, e);
  H5Eclear2(H5E_DEFAULT);
  H5Fflush(f, H5F_SCOPE_GLOBAL);
  const ssize_t size = H5Fget_file_image(f, nullptr, 0);
  if (size <= 0) std::abort();
  std::vector<unsigned char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(f, image.data(), image.size()) != size) std::abort();
  return image;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5dont_atexit();  // as the reader has it (core/src/checkpoint.cpp)
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  fuzz::keep_plugins();
  const auto file = fuzz::temp_dir() / "reference.h5";
  fuzz::write_reference_checkpoint(file);
  const CheckpointData data = read_checkpoint_file(file.string());
  particles = data.at("particles/id").i64.size();
  reference = entries_of(data);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  std::vector<Entry> entries = reference;
  int format_mode = 0;
  mutate(entries, in, format_mode);
  const std::vector<unsigned char> image = file_image(entries, format_mode);
  const auto file = fuzz::temp_dir() / fuzz::kCheckpointName;
  try {
    read_checkpoint_image(image.data(), image.size(), file.string());
  } catch (const InputError& e) {
    fuzz::outcome(e.what());
    return 0;
  }
  fuzz::write_bytes(file, image.data(), image.size());
  fuzz::restart_from(file);
  return 0;
}
