#include "granflow/checkpoint.hpp"

#include "granflow/durable_file.hpp"
#include "granflow/hdf5_support.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <utility>
#include <vector>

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
    case CheckpointValue::Kind::f64:
      return "float64 values";
    case CheckpointValue::Kind::i64:
      return "int64 values";
    case CheckpointValue::Kind::u32:
      return "uint32 values";
    case CheckpointValue::Kind::u8:
      return "uint8 values";
    case CheckpointValue::Kind::text:
      return "a string";
  }
  return "?";
}
}  // namespace

InputError CheckpointReader::error(const std::string& message) const {
  return InputError(SourceLocation{file_, 0, 0}, (owner_.empty() ? "" : owner_ + ": ") + message);
}
InputError CheckpointReader::not_the_runs_file(const std::filesystem::path& file, const std::string& problem) const {
  return error(file.string() + " " + problem +
               ": a restart continues the run's own files; give its folder with --output DIR");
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
std::int64_t CheckpointReader::count(const std::string& key, std::int64_t lowest) const {
  const std::int64_t v = integer(key);
  if (v < lowest || v > kCheckpointMaxCount)
    throw error("'" + prefix_ + key + "' is " + std::to_string(v) + "; a count a run makes lies between " +
                std::to_string(lowest) + " and 2^62 (a damaged checkpoint?)");
  return v;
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

}  // namespace

void write_checkpoint_file(const std::string& path, const CheckpointData& data) {
  h5::quiet();
  const std::string tmp = path + ".tmp";
  auto fail = [&](const std::string& what) {
    ::unlink(tmp.c_str());
    throw RunError("cannot write checkpoint " + path + ": " + what + " (earlier checkpoints are left as they were)");
  };
  {
    h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_file_locking(fapl, false, true);
    h5::Id f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
    if (f < 0) fail("cannot create " + tmp + ": " + h5::reason());
    h5::Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl, 1);
    {
      h5::Id st = h5::string_type();
      h5::Id space(H5Screate(H5S_SCALAR), H5Sclose);
      h5::Id a(H5Acreate2(f, "format", st, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      const char* fmt = kCheckpointFormat;
      if (a < 0 || H5Awrite(a, st, &fmt) < 0) fail(h5::reason());
    }
    int written = 0;
    for (const auto& [key, v] : data) {
      maybe_killed(written, data.size());
      using K = CheckpointValue::Kind;
      if (v.kind == K::text) {
        h5::Id st = h5::string_type();
        h5::Id space(H5Screate(H5S_SCALAR), H5Sclose);
        h5::Id d(H5Dcreate2(f, key.c_str(), st, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
        const char* p = v.text.c_str();
        if (d < 0 || H5Dwrite(d, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0) fail(key + ": " + h5::reason());
        continue;
      }
      const void* buf = nullptr;
      std::size_t n = 0;
      hid_t ftype = 0, mtype = 0;
      switch (v.kind) {
        case K::f64:
          buf = v.f64.data(), n = v.f64.size(), ftype = H5T_IEEE_F64LE, mtype = H5T_NATIVE_DOUBLE;
          break;
        case K::i64:
          buf = v.i64.data(), n = v.i64.size(), ftype = H5T_STD_I64LE, mtype = H5T_NATIVE_INT64;
          break;
        case K::u32:
          buf = v.u32.data(), n = v.u32.size(), ftype = H5T_STD_U32LE, mtype = H5T_NATIVE_UINT32;
          break;
        case K::u8:
          buf = v.u8.data(), n = v.u8.size(), ftype = H5T_STD_U8LE, mtype = H5T_NATIVE_UINT8;
          break;
        case K::text:
          break;
      }
      const std::size_t cols = v.columns > 1 ? v.columns : 1;
      if (n % cols != 0) throw std::logic_error("checkpoint value '" + key + "' is not a whole number of rows");
      hsize_t dims[2] = {n / cols, cols};
      h5::Id space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose);
      h5::Id d(H5Dcreate2(f, key.c_str(), ftype, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (d < 0 || (n > 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0))
        fail(key + ": " + h5::reason());
    }
    if (H5Fclose(f.release()) < 0) fail(h5::reason());  // closed here, so that a failure is seen
  }
  if (std::string why = replace_durably(tmp, path); !why.empty()) fail(why);
}

namespace {

// Bytes for messages: "24000000000000 bytes".
std::string bytes_text(std::uint64_t b) { return std::to_string(b) + (b == 1 ? " byte" : " bytes"); }

// A file element type in words, for the message that refuses it.
std::string type_text(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::string bits = std::to_string(8 * H5Tget_size(type));
  const bool big = H5Tget_order(type) == H5T_ORDER_BE;
  switch (cls) {
    case H5T_FLOAT:
      return "float" + bits + (big ? " (big-endian)" : "") + " values";
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + bits + (big ? " (big-endian)" : "") +
             " values";
    case H5T_STRING:
      return H5Tis_variable_str(type) > 0 ? "variable-length strings" : "fixed-length strings";
    case H5T_COMPOUND:
      return "compound values";
    case H5T_ENUM:
      return "enumeration values";
    case H5T_ARRAY:
      return "array values";
    case H5T_VLEN:
      return "variable-length sequences";
    case H5T_REFERENCE:
      return "references";
    case H5T_OPAQUE:
      return "opaque values";
    case H5T_BITFIELD:
      return "bitfields";
    case H5T_TIME:
      return "time values";
    default:
      return "values of an unknown type";
  }
}

constexpr const char* kWhatIsRead =
    "a checkpoint holds little-endian float64, int64, uint32 or uint8 values, or one variable-length UTF-8 string";

// The file's own bytes, for what HDF5 1.10 checks too late or not at all on
// a damaged file (it is not instrumented here, and a checkpoint may come
// from anywhere): it allocates what a block's stored size says before it
// checks the size against the file (an object header, a group's name heap:
// up to 2^64 bytes), and for a variable-length string it allocates and
// clears the stored length (up to 4 GiB) before it reads the string, loops
// forever on a global heap collection whose free space has size 0, and
// copies the heap object's own size into the buffer of the stored length.
// So those sizes are checked here first, on the structures as HDF5 1.10
// writes them by default (superblock 0, object headers 1, groups with a
// symbol table), which is how every checkpoint is written.
class RawBytes {
 public:
  RawBytes(const void* image, std::size_t size) : image_(static_cast<const unsigned char*>(image)), size_(size) {}
  RawBytes(const std::string& path, std::uint64_t size) : file_(path, std::ios::binary), size_(size) {}
  std::uint64_t size() const { return size_; }
  bool read(std::uint64_t at, void* out, std::size_t n) {
    if (at > size_ || n > size_ - at) return false;
    if (image_) {
      std::memcpy(out, image_ + at, n);
      return true;
    }
    file_.clear();
    file_.seekg(static_cast<std::streamoff>(at));
    return static_cast<bool>(file_.read(static_cast<char*>(out), static_cast<std::streamsize>(n)));
  }
  // A little-endian unsigned integer of 1 to 8 bytes (HDF5's byte order on disk).
  bool uint(std::uint64_t at, std::size_t n, std::uint64_t& v) {
    unsigned char b[8] = {};
    if (n < 1 || n > 8 || !read(at, b, n)) return false;
    v = 0;
    for (std::size_t k = n; k-- > 0;) v = v << 8 | b[k];
    return true;
  }
  bool tag(std::uint64_t at, const char* four) {
    char b[4] = {};
    return read(at, b, 4) && std::memcmp(b, four, 4) == 0;
  }

 private:
  const unsigned char* image_ = nullptr;
  std::ifstream file_;
  std::uint64_t size_ = 0;
};

class RawChecks {
  // A group's name heap, as far as its names are concerned.
  struct Heap {
    std::uint64_t last_nul = UINT64_MAX;  // offset of its data's last NUL (none: UINT64_MAX)
    bool names(std::uint64_t offset) const { return last_nul != UINT64_MAX && offset <= last_nul; }
  };

 public:
  explicit RawChecks(RawBytes& raw) : raw_(raw) {}
  std::uint64_t file_bytes() const { return raw_.size(); }

  // The superblock (version 0 or 1, where H5Fis_hdf5 finds the signature),
  // its sizes of addresses and lengths, and the root group it names, before
  // H5Fopen loads that group.
  std::string superblock_problem() {
    std::uint64_t at = 0;
    while (at + 8 <= raw_.size() && !(raw_.tag(at, "\211HDF") && raw_.tag(at + 4, "\r\n\032\n")))
      at = at ? 2 * at : 512;
    std::uint64_t version = 0, a = 0, l = 0, base = 0, end = 0, driver = 0, root = 0, cache = 0, heap = 0;
    if (at + 8 > raw_.size() || !raw_.uint(at + 8, 1, version) || !raw_.uint(at + 13, 1, a) ||
        !raw_.uint(at + 14, 1, l))
      return "its superblock does not read";
    if (version > 1) return "its superblock is version " + std::to_string(version) + " (the writer writes version 0)";
    if ((a != 2 && a != 4 && a != 8) || (l != 2 && l != 4 && l != 8)) return "its superblock's sizes are damaged";
    addr_ = a, len_ = l;
    if (!raw_.uint(at + 16, 2, leaf_k_) || !raw_.uint(at + 18, 2, internal_k_) || leaf_k_ == 0 || internal_k_ == 0)
      return "its superblock is damaged";
    const std::uint64_t fields = at + (version == 1 ? 28 : 24), entry = fields + 4 * a;
    if (!raw_.uint(fields, a, base) || base != at || !raw_.uint(fields + 2 * a, a, end) ||
        !raw_.uint(fields + 3 * a, a, driver) || !raw_.uint(entry + a, a, root) || !raw_.uint(entry + 2 * a, 4, cache))
      return "its superblock is damaged";
    base_ = base;
    // (the drivers differ on a block past the end; the writer writes no driver block)
    if (end > raw_.size() - base)
      return "its superblock says it has " + bytes_text(base + end) + ", it has " + bytes_text(raw_.size());
    if (driver != (a == 8 ? UINT64_MAX : (std::uint64_t{1} << (8 * a)) - 1))
      return "its superblock names a driver block the writer never writes";
    if (std::string p = object_header_problem(root); !p.empty()) return "its root group " + p;
    // (the scratch pad names the root's name heap, which HDF5 loads at open)
    if (cache == 1 && (!raw_.uint(entry + 2 * a + 8 + a, a, heap) || !heap_ok(heap)))
      return "its root group's name heap is damaged";
    if (std::string p = group_problem(root); !p.empty()) return "its root group " + p;
    return {};
  }

  // An object header: version 1, its first block and every continuation
  // within the file (HDF5 allocates each block's stored size), and only the
  // messages the writer writes, none shared (every other decoder of HDF5
  // stays out of reach).
  std::string object_header_problem(std::uint64_t addr) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> blocks;
    std::string why;
    if (!header_blocks(addr, blocks, &why))
      return why.empty() ? "has a damaged object header (or one of another version than the writer's 1)" : why;
    return {};
  }

  // A group's symbol table message names its B-tree and its name heap:
  // both sound, every address in them within the file.
  std::string group_problem(std::uint64_t addr) {
    std::uint64_t data = 0, size = 0, tree = 0, heap = 0, nodes = 0;
    if (!find_message(addr, 0x11, nullptr, data, size)) return {};  // (not a group of the old kind: HDF5 refuses it)
    Heap names;
    if (size < 2 * addr_ || !raw_.uint(data + addr_, addr_, heap) || !heap_ok(heap, &names))
      return "has a damaged name heap";
    if (!raw_.uint(data, addr_, tree) || !tree_ok(tree, 0, nodes, names)) return "has a damaged member list (B-tree)";
    return {};
  }

  // Where the value of the root attribute `format` starts.
  bool format_value(std::uint64_t header, std::uint64_t& value) {
    std::uint64_t data = 0, size = 0;
    if (!find_message(header, 0x0C, "format", data, size)) return false;
    std::uint64_t v = 0, name = 0, dt = 0, ds = 0;
    raw_.uint(data, 1, v), raw_.uint(data + 2, 2, name), raw_.uint(data + 4, 2, dt), raw_.uint(data + 6, 2, ds);
    // Version 1 pads the name, datatype and dataspace to 8 bytes; 3 has an encoding byte.
    auto pad = [&](std::uint64_t n) { return v == 1 ? (n + 7) / 8 * 8 : n; };
    value = data + (v == 3 ? 9 : 8) + pad(name) + pad(dt) + pad(ds);
    return value + 8 + addr_ <= data + size;
  }

  // Empty when the string whose descriptor is at `at` (absolute) reads
  // safely and needs at most `budget` bytes; its length in `length`.
  std::string string_problem(std::uint64_t at, std::uint64_t budget, std::uint64_t& length) {
    std::uint64_t heap = 0, index = 0, heap_at = 0;
    if (!raw_.uint(at, 4, length) || !raw_.uint(at + 4, addr_, heap) || !raw_.uint(at + 4 + addr_, 4, index))
      return "is a string whose descriptor does not read";
    if (heap == 0) {  // (HDF5's null string, as an empty one is written: no heap object is read)
      length = 0;
      return {};
    }
    if (length > budget) return "holds a string of " + bytes_text(length);
    // The heap collection: "GCOL", version 1, 3 bytes, its size; then
    // objects of index (2), references (2), 4 bytes, size, data padded to 8.
    std::uint64_t size = 0, version = 0;
    const std::uint64_t header = 8 + len_, object = 8 + len_;
    if (!absolute(heap, heap_at) || !raw_.tag(heap_at, "GCOL") || !raw_.uint(heap_at + 4, 1, version) || version != 1 ||
        !raw_.uint(heap_at + 8, len_, size) || size < header || size > raw_.size() - heap_at)
      return "is a string whose global heap collection is damaged";
    std::uint64_t found = UINT64_MAX;
    for (std::uint64_t p = header; p < size;) {
      if (size - p < object) break;  // (too small for an object: free space)
      std::uint64_t idx = 0, osize = 0;
      if (!raw_.uint(heap_at + p, 2, idx) || !raw_.uint(heap_at + p + 8, len_, osize))
        return "is a string whose global heap collection is damaged";
      const std::uint64_t need = idx > 0 ? (osize > size ? UINT64_MAX : object + (osize + 7) / 8 * 8) : osize;
      if (need == 0 || need > size - p) return "is a string whose global heap collection is damaged";
      if (idx == index && idx > 0) found = osize;
      p += need;
    }
    // (HDF5 copies the object's size into a buffer of the stored length)
    if (found == UINT64_MAX || found > length) return "is a string whose heap object is missing or too long";
    return {};
  }

 private:
  // A group's B-tree node (version 1: "TREE", type 0, level, children used,
  // two siblings, then keys and children) and below it the symbol nodes
  // ("SNOD", version 1, 1 byte, entry count, entries of a name offset, an
  // object header address, 24 bytes): HDF5 follows each child without
  // checking it against the file, and a child that points back up forever.
  // The keys and the entries name their links by an offset into the
  // group's name heap, which HDF5 copies (strdup) or compares (strcmp) up
  // to a NUL without a bound: each must start a NUL-terminated name there.
  bool tree_ok(std::uint64_t addr, int depth, std::uint64_t& nodes, const Heap& names) {
    std::uint64_t at = 0, type = 0, level = 0, used = 0;
    if (depth > 16 || ++nodes > 65536 || !absolute(addr, at) || !raw_.tag(at, "TREE") || !raw_.uint(at + 4, 1, type) ||
        type != 0 || !raw_.uint(at + 5, 1, level) || !raw_.uint(at + 6, 2, used) || used > 2 * internal_k_)
      return false;
    for (std::uint64_t k = 0; k <= used; ++k) {  // (one key more than children)
      std::uint64_t key = 0;
      if (!raw_.uint(at + 8 + 2 * addr_ + k * (len_ + addr_), len_, key) || !names.names(key)) return false;
    }
    for (std::uint64_t k = 0; k < used; ++k) {
      std::uint64_t child = 0, child_at = 0, version = 0, count = 0;
      if (!raw_.uint(at + 8 + 2 * addr_ + len_ + k * (len_ + addr_), addr_, child)) return false;
      if (level > 0) {
        if (!tree_ok(child, depth + 1, nodes, names)) return false;
        continue;
      }
      if (!absolute(child, child_at) || !raw_.tag(child_at, "SNOD") || !raw_.uint(child_at + 4, 1, version) ||
          version != 1 || !raw_.uint(child_at + 6, 2, count) || count > 2 * leaf_k_)
        return false;
      const std::uint64_t entry = 2 * addr_ + 24;
      for (std::uint64_t e = 0; e < count; ++e) {
        std::uint64_t name = 0, header = 0, header_at = 0;
        if (!raw_.uint(child_at + 8 + e * entry, addr_, name) || !names.names(name) ||
            !raw_.uint(child_at + 8 + e * entry + addr_, addr_, header) || !absolute(header, header_at))
          return false;
      }
    }
    return true;
  }

  bool absolute(std::uint64_t addr, std::uint64_t& at) const {
    if (addr > raw_.size() || base_ > raw_.size() - addr) return false;
    at = base_ + addr;
    return true;
  }
  // A local heap: "HEAP", version 0, 3 bytes, its data's size, the free
  // list's offset, its data's address: the data within the file, and a free
  // list that ends (HDF5 follows a cycle in it forever, allocating). In
  // `heap`, where the last NUL of its data is: a name at any offset up to it
  // ends inside the heap.
  bool heap_ok(std::uint64_t addr, Heap* heap = nullptr) {
    std::uint64_t at = 0, version = 0, size = 0, next = 0, data = 0, data_at = 0;
    if (!absolute(addr, at) || !raw_.tag(at, "HEAP") || !raw_.uint(at + 4, 1, version) || version != 0 ||
        !raw_.uint(at + 8, len_, size) || !raw_.uint(at + 8 + len_, len_, next) ||
        !raw_.uint(at + 8 + 2 * len_, addr_, data) || !absolute(data, data_at) || size > raw_.size() - data_at)
      return false;
    // (each free block holds the next one's offset and its own size: at most size / 2 lengths of them)
    for (std::uint64_t steps = 0; next != 1; ++steps) {  // (1: the end of the list)
      std::uint64_t after = 0, bytes = 0;
      if (steps > size / (2 * len_) || next >= size || !raw_.uint(data_at + next, len_, after) ||
          !raw_.uint(data_at + next + len_, len_, bytes) || after == 0 || bytes > size - next)
        return false;
      next = after;
    }
    if (heap) {
      heap->last_nul = UINT64_MAX;
      for (std::uint64_t i = size, byte = 1; i-- > 0;)
        if (raw_.uint(data_at + i, 1, byte) && byte == 0) {
          heap->last_nul = i;
          break;
        }
    }
    return true;
  }
  // Version 1: a 16-byte prefix (version, 1 byte, message count, reference
  // count, the first block's size), then messages of an 8-byte header and
  // their data, maybe continued in other blocks.
  bool header_blocks(std::uint64_t addr, std::vector<std::pair<std::uint64_t, std::uint64_t>>& blocks,
                     std::string* why = nullptr) {
    std::uint64_t at = 0, version = 0, size = 0;
    if (!absolute(addr, at) || !raw_.uint(at, 1, version) || version != 1 || !raw_.uint(at + 8, 4, size) ||
        at + 16 > raw_.size() || size > raw_.size() - at - 16)
      return false;
    blocks.assign(1, {at + 16, size});
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (b >= 64) return false;
      const auto [from, len] = blocks[b];
      for (std::uint64_t off = 0; off + 8 <= len;) {
        std::uint64_t type = 0, msize = 0, flags = 0, where = 0, more = 0, where_at = 0;
        if (!raw_.uint(from + off, 2, type) || !raw_.uint(from + off + 2, 2, msize) ||
            !raw_.uint(from + off + 4, 1, flags) || msize > len - off - 8)
          return false;
        // nil, dataspace, datatype, fill value, layout, attribute,
        // continuation, symbol table, modification time; at most "constant"
        static constexpr std::uint64_t kWritten[] = {0x00, 0x01, 0x03, 0x05, 0x08, 0x0C, 0x10, 0x11, 0x12};
        if (std::find(std::begin(kWritten), std::end(kWritten), type) == std::end(kWritten) || flags > 1) {
          if (why)
            *why = "has an object header message the writer never writes (type " + std::to_string(type) +
                   (flags > 1 ? ", flags " + std::to_string(flags) : "") + ")";
          return false;
        }
        if (std::string p = message_problem(type, from + off + 8, msize); !p.empty()) {
          if (why) *why = p;
          return false;
        }
        if (type == 0x10) {  // continuation: address, length
          if (msize < addr_ + len_ || !raw_.uint(from + off + 8, addr_, where) ||
              !raw_.uint(from + off + 8 + addr_, len_, more) || !absolute(where, where_at) ||
              more > raw_.size() - where_at)
            return false;
          blocks.emplace_back(where_at, more);
        }
        off += 8 + msize;
      }
    }
    return true;
  }
  // A datatype (in its own message or inside an attribute's) of the kinds
  // the writer writes: class and version, bit fields, size; fixed or
  // floating point, or a variable-length string of 1-byte characters that
  // stores its size on disk (length, heap address, index). HDF5 gives a
  // variable-length type that size once the object is open, whatever the
  // message stores: H5Aread copied it out of an attribute's values of the
  // stored size (found by tests/fuzz/checkpoint_fuzzer, a
  // heap-buffer-overflow in H5A__read). What is wrong, as "a damaged
  // element type" or "an element type the writer never writes (...)", or
  // empty; the element size in `element`.
  std::string type_problem(std::uint64_t data, std::uint64_t size, std::uint64_t* element = nullptr) {
    static const char* const kClasses[] = {"integer",     "floating-point",  "time",     "fixed-length string",
                                           "bitfield",    "opaque",          "compound", "reference",
                                           "enumeration", "variable-length", "array"};
    std::uint64_t b0 = 0, b1 = 0, bytes = 0, base = 0, base_bytes = 0;
    if (size < 8 || !raw_.uint(data, 1, b0) || !raw_.uint(data + 1, 1, b1) || !raw_.uint(data + 4, 4, bytes))
      return "a damaged element type";
    const std::uint64_t cls = b0 & 0x0f, version = b0 >> 4, on_disk = 4 + addr_ + 4;
    const bool number = (cls == 0 && (bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8)) ||
                        (cls == 1 && (bytes == 4 || bytes == 8));
    // (a variable-length string: the base type of 1-byte characters follows)
    const bool text = cls == 9 && (b1 & 0x0f) == 1 && bytes == on_disk && size >= 20 && raw_.uint(data + 8, 1, base) &&
                      base == 0x10 && raw_.uint(data + 12, 4, base_bytes) && base_bytes == 1;
    if (version != 1 || !(number || text))
      return "an element type the writer never writes (" +
             std::string(cls < std::size(kClasses) ? kClasses[cls] : "an unknown class") + ", " + bytes_text(bytes) +
             ", version " + std::to_string(version) + ")";
    if (element) *element = bytes;
    return {};
  }

  // The messages whose decoders in HDF5 1.10 trust a stored size or a name
  // (they copy that many bytes, or up to a NUL, out of the message), in the
  // forms the writer writes them.
  std::string message_problem(std::uint64_t type, std::uint64_t data, std::uint64_t size) {
    std::uint64_t b0 = 0, b1 = 0, b3 = 0, n = 0;
    if (size < 4 || !raw_.uint(data, 1, b0) || !raw_.uint(data + 1, 1, b1) || !raw_.uint(data + 3, 1, b3))
      return type == 0x03 || type == 0x05 || type == 0x08 || type == 0x0C ? "has a damaged object header message" : "";
    if (type == 0x03) {  // datatype
      if (std::string p = type_problem(data, size); !p.empty()) return "has " + p;
    } else if (type == 0x05) {
      // fill value, version 2: a size and that many bytes when defined; the
      // writer's is HDF5's default, defined with 0 bytes. (A defined value
      // is converted to the dataset's type when its creation properties
      // are read, and a variable-length string reads its size on disk out
      // of the stored bytes: a heap-buffer-overflow in H5T__conv_vlen,
      // found by hand after the attribute's above.)
      if (b0 != 2 || (b3 == 1 && (size < 8 || !raw_.uint(data + 4, 4, n) || n != 0)))
        return "has a fill value the writer never writes";
    } else if (type == 0x08) {  // layout, version 3: compact (a size and the values) or contiguous
      // (HDF5 divides by a chunk's sizes as it opens a chunked dataset: 0
      // dimensions made it divide by zero in H5D__chunk_set_info, SIGFPE,
      // found by hand after the attribute's; read_one says the same of one
      // that reads)
      if (b0 == 3 && b1 == 2) return "is stored in chunks; checkpoints are written contiguous and uncompressed";
      if (b0 != 3 || b1 > 1 || (b1 == 0 && (!raw_.uint(data + 2, 2, n) || n > size - 4)))
        return "has a storage layout the writer never writes";
    } else if (type == 0x0C) {
      // attribute: version, the sizes of its name, datatype and dataspace,
      // then each (padded to 8 bytes in version 1; version 3 adds a byte):
      // HDF5 copies the name by its stored size (found by
      // tests/fuzz/checkpoint_fuzzer: a heap-buffer-overflow in H5Aexists)
      std::uint64_t name = 0, type_bytes = 0, space_bytes = 0;
      const std::uint64_t head = b0 == 3 ? 9 : 8;
      auto padded = [&](std::uint64_t k) { return b0 == 1 ? (k + 7) / 8 * 8 : k; };
      if (b0 < 1 || b0 > 3 || size < head || !raw_.uint(data + 2, 2, name) || !raw_.uint(data + 4, 2, type_bytes) ||
          !raw_.uint(data + 6, 2, space_bytes) || name == 0 ||
          padded(name) + padded(type_bytes) + padded(space_bytes) > size - head)
        return "has a damaged attribute (its name, type and shape do not fit in it)";
      // and its values, element size times elements, which HDF5 copies out
      // of the message as the type and the shape say
      const std::uint64_t type_at = data + head + padded(name), space_at = type_at + padded(type_bytes);
      const std::uint64_t left = size - head - padded(name) - padded(type_bytes) - padded(space_bytes);
      std::uint64_t element = 0, sv = 0, rank = 0, kind = 0, count = 1;
      if (std::string p = type_problem(type_at, type_bytes, &element); !p.empty()) return "has an attribute of " + p;
      if (space_bytes < 4 || !raw_.uint(space_at, 1, sv) || !raw_.uint(space_at + 1, 1, rank) || (sv != 1 && sv != 2) ||
          rank > 32)
        return "has a damaged attribute (its type or shape)";
      if (sv == 2 && raw_.uint(space_at + 3, 1, kind) && kind == 2) count = 0;  // (a null dataspace)
      const std::uint64_t dims_at = space_at + (sv == 1 ? 8 : 4);
      if (dims_at + rank * len_ > space_at + space_bytes) return "has a damaged attribute (its shape)";
      for (std::uint64_t d = 0; d < rank && count > 0; ++d) {
        std::uint64_t extent = 0;
        if (!raw_.uint(dims_at + d * len_, len_, extent)) return "has a damaged attribute (its shape)";
        count = extent != 0 && count > UINT64_MAX / extent ? UINT64_MAX : count * extent;
      }
      if (count > 0 && (element == 0 || count > left / element))
        return "has a damaged attribute (its values do not fit in it)";
    }
    return {};
  }

  // The first message of `type` (an attribute: with that name) in an object header.
  bool find_message(std::uint64_t addr, std::uint64_t type, const char* name, std::uint64_t& data,
                    std::uint64_t& size) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> blocks;
    if (!header_blocks(addr, blocks)) return false;
    for (const auto& [from, len] : blocks)
      for (std::uint64_t off = 0; off + 8 <= len;) {
        std::uint64_t t = 0, msize = 0;
        raw_.uint(from + off, 2, t), raw_.uint(from + off + 2, 2, msize);
        data = from + off + 8, size = msize;
        if (t == type) {
          if (!name) return true;
          std::uint64_t v = 0, n = 0;
          char text[16] = {};
          const std::size_t want = std::strlen(name) + 1;
          if (size >= 9 && raw_.uint(data, 1, v) && v >= 1 && v <= 3 && raw_.uint(data + 2, 2, n) && n == want &&
              raw_.read(data + (v == 3 ? 9 : 8), text, want) && std::memcmp(text, name, want) == 0)
            return true;
        }
        off += 8 + msize;
      }
    return false;
  }

  RawBytes& raw_;
  std::uint64_t addr_ = 8, len_ = 8, base_ = 0, leaf_k_ = 4, internal_k_ = 16;
};

struct Visit {
  CheckpointData* data;
  RawChecks* raw;
  std::string error;
  std::uint64_t file_bytes;  // the file's size: what all values together may need at most
  std::uint64_t left;        // what the values read so far leave of it
  std::string room() const {
    return "more than this file of " + bytes_text(file_bytes) + " can hold" +
           (left < file_bytes ? " (" + bytes_text(left) + " of it left after the values before)" : "") +
           "; checkpoints are written uncompressed";
  }
};

herr_t read_one(hid_t root, const char* name, const H5L_info_t* link, void* op) {
  auto* visit = static_cast<Visit*>(op);
  auto refuse = [&](const std::string& why) {
    visit->error = std::string("'") + name + "' " + why;
    return -1;
  };
  // A soft link may point anywhere, an external one into another file.
  if (link->type != H5L_TYPE_HARD)
    return refuse("is a soft or external link; a checkpoint holds only groups and datasets");
  // (its object header, and a group's name heap, before HDF5 loads them: RawChecks)
  if (std::string p = visit->raw->object_header_problem(link->u.address); !p.empty()) return refuse(p);
  h5::Id obj(H5Oopen(root, name, H5P_DEFAULT), H5Oclose);
  if (obj < 0) {
    visit->error = std::string("cannot open '") + name + "': " + h5::reason();
    return -1;
  }
  if (H5Iget_type(obj) == H5I_GROUP) {
    if (std::string p = visit->raw->group_problem(link->u.address); !p.empty()) return refuse(p);
    return 0;
  }
  if (H5Iget_type(obj) != H5I_DATASET) return 0;
  h5::Id type(H5Dget_type(obj), H5Tclose);
  h5::Id space(H5Dget_space(obj), H5Sclose);
  h5::Id dcpl(H5Dget_create_plist(obj), H5Pclose);
  if (type < 0 || space < 0 || dcpl < 0)
    return refuse("has a type, shape or layout that does not read: " + h5::reason());
  // What the writer writes (contiguous values, or small ones in the object
  // header), and nothing that makes HDF5 reach further: no chunks and filters
  // (their decoders run on the file's bytes), no external storage.
  const H5D_layout_t layout = H5Pget_layout(dcpl);
  const auto storage_problem = [&]() -> std::string {
    if (layout != H5D_CONTIGUOUS && layout != H5D_COMPACT)
      return std::string(layout == H5D_CHUNKED ? "is stored in chunks" : "is not a plain dataset") +
             "; checkpoints are written contiguous and uncompressed";
    if (H5Pget_external_count(dcpl) != 0) return "keeps its values in another file (external storage)";
    return {};
  };
  const H5S_class_t extent = H5Sget_simple_extent_type(space);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[H5S_MAX_RANK] = {};
  if (extent == H5S_NULL) return refuse("holds no values at all (a null dataspace); " + std::string(kWhatIsRead));
  if (extent != H5S_SCALAR && extent != H5S_SIMPLE) return refuse("has an unknown kind of shape");
  if (rank < 0 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0)
    return refuse("has " + std::to_string(rank) + " dimensions; a checkpoint's values have 0 (one value), 1 or 2");

  CheckpointValue v;
  using K = CheckpointValue::Kind;
  herr_t rc = 0;
  if (H5Tget_class(type) == H5T_STRING) {
    // H5Dread writes one pointer per element: exactly one string, as
    // written; and of 1-byte characters (HDF5 allocates the stored length
    // times the character size).
    h5::Id st = h5::string_type();
    if (H5Tequal(type, st) <= 0 || extent != H5S_SCALAR)
      return refuse("holds " +
                    (extent != H5S_SCALAR           ? std::string("an array of strings")
                     : H5Tis_variable_str(type) > 0 ? std::string("a variable-length string of other characters")
                                                    : type_text(type)) +
                    "; a checkpoint's texts are one variable-length UTF-8 string");
    if (const std::string p = storage_problem(); !p.empty()) return refuse(p);
    // Its descriptor and heap, checked before HDF5 reads them (RawChecks).
    const haddr_t at = H5Dget_offset(obj);
    std::uint64_t length = 0;
    if (layout != H5D_CONTIGUOUS || at == HADDR_UNDEF)
      return refuse("holds a string that is not stored as the writer stores one (contiguous, written)");
    if (const std::string p = visit->raw->string_problem(at, visit->left, length); !p.empty())
      return refuse(p + (length > visit->left ? ", " + visit->room() : "; restart from an earlier checkpoint"));
    visit->left -= length;
    v.kind = K::text;
    char* p = nullptr;
    rc = H5Dread(obj, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (rc >= 0 && p) {
      v.text = p;
      H5free_memory(p);
    }
  } else {
    hid_t mtype = 0;
    if (H5Tequal(type, H5T_IEEE_F64LE) > 0)
      v.kind = K::f64, mtype = H5T_NATIVE_DOUBLE;
    else if (H5Tequal(type, H5T_STD_I64LE) > 0)
      v.kind = K::i64, mtype = H5T_NATIVE_INT64;
    else if (H5Tequal(type, H5T_STD_U32LE) > 0)
      v.kind = K::u32, mtype = H5T_NATIVE_UINT32;
    else if (H5Tequal(type, H5T_STD_U8LE) > 0)
      v.kind = K::u8, mtype = H5T_NATIVE_UINT8;
    else
      return refuse("holds " + type_text(type) + "; " + kWhatIsRead);
    // The declared extent, bounded before anything is allocated for it.
    const std::uint64_t rows = rank == 0 ? 1 : dims[0], cols = rank == 2 ? dims[1] : 1;
    const std::string shape = rank == 2 ? std::to_string(rows) + " x " + std::to_string(cols) : std::to_string(rows);
    if (cols != 0 && rows > kCheckpointMaxValues / cols)
      return refuse("declares " + shape + " values, more than any checkpoint holds (at most 2^32 per dataset)");
    const std::uint64_t n = rows * cols, bytes = n * H5Tget_size(type);
    if (bytes > visit->left)
      return refuse("declares " + shape + " values (" + bytes_text(bytes) + "), " + visit->room());
    if (const std::string p = storage_problem(); !p.empty()) return refuse(p);
    // What is stored is what the shape needs, inside the file (or nothing yet:
    // fill values); HDF5 1.10 reads the shape's bytes from whatever is there.
    {
      const hsize_t stored = H5Dget_storage_size(obj);
      const haddr_t at = H5Dget_offset(obj);
      if (layout == H5D_COMPACT ? stored != bytes
                                : stored != 0 && (stored != bytes || at == HADDR_UNDEF || at > visit->file_bytes ||
                                                  bytes > visit->file_bytes - at))
        return refuse("stores " + bytes_text(stored) + " for " + shape + " values of " + bytes_text(H5Tget_size(type)) +
                      " (" + bytes_text(bytes) + ")" + (stored == bytes ? " outside the file" : ""));
    }
    visit->left -= bytes;
    v.columns = static_cast<std::size_t>(cols);
    void* buf = nullptr;
    const auto count = static_cast<std::size_t>(n);
    switch (v.kind) {
      case K::f64:
        v.f64.resize(count), buf = v.f64.data();
        break;
      case K::i64:
        v.i64.resize(count), buf = v.i64.data();
        break;
      case K::u32:
        v.u32.resize(count), buf = v.u32.data();
        break;
      case K::u8:
        v.u8.resize(count), buf = v.u8.data();
        break;
      case K::text:
        break;
    }
    if (n > 0) rc = H5Dread(obj, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  }
  if (rc < 0) {
    visit->error = std::string("cannot read '") + name + "': " + h5::reason();
    return -1;
  }
  (*visit->data)[name] = std::move(v);
  return 0;
}

// The root attribute format, or "" when there is none that reads as one
// string; `odd` when there is one of another kind, `damage` when its string
// is not safe to read.
std::string format_of(hid_t f, RawChecks& raw, bool& odd, std::string& damage) {
  std::string fmt;
  odd = false;
  if (H5Aexists(f, "format") > 0) {
    h5::Id a(H5Aopen(f, "format", H5P_DEFAULT), H5Aclose);
    h5::Id type(a >= 0 ? H5Aget_type(a) : -1, H5Tclose);
    h5::Id space(a >= 0 ? H5Aget_space(a) : -1, H5Sclose);
    // (H5Aread writes one pointer per element: only a single string is read,
    // and only once its descriptor and heap are checked: RawChecks)
    h5::Id st = h5::string_type();
    odd = type < 0 || space < 0 || H5Tequal(type, st) <= 0 || H5Sget_simple_extent_type(space) != H5S_SCALAR;
    H5O_info_t root{};
    std::uint64_t value = 0, length = 0;
    const std::uint64_t file_bytes = raw.file_bytes();
    if (!odd && (H5Oget_info2(f, &root, H5O_INFO_BASIC) < 0 || !raw.format_value(root.addr, value)))
      damage = "is not where the writer puts it (the root's object header, version 1)";
    else if (!odd && !(damage = raw.string_problem(value, file_bytes, length)).empty() && length > file_bytes)
      damage += ", more than this file of " + bytes_text(file_bytes) + " can hold";
    char* p = nullptr;
    if (!odd && damage.empty() && H5Aread(a, st, &p) >= 0 && p) {
      fmt = p;
      H5free_memory(p);
    }
  }
  H5Eclear2(H5E_DEFAULT);
  return fmt;
}

InputError damaged(const SourceLocation& where, const std::string& what) {
  return InputError(where, "cannot read the checkpoint (truncated or damaged?): " + what +
                               "; restart from an earlier checkpoint of the run");
}

// The raw checks, then the file opened by `open` and read: the same for a
// file and its image.
CheckpointData read_checkpoint(RawBytes& raw, const SourceLocation& where, const std::function<hid_t()>& open) {
  RawChecks checks(raw);
  if (std::string p = checks.superblock_problem(); !p.empty()) {
    if (p.rfind("its superblock is version", 0) == 0)  // (HDF5 of another layout, e.g. a run's particles.h5)
      throw InputError(where, "not a granflow checkpoint (an HDF5 file without the attribute format = '" +
                                  std::string(kCheckpointFormat) + "' where checkpoints have it: " + p +
                                  "); give a checkpoint_*.h5 a run wrote");
    throw damaged(where, p);
  }
  h5::Id f(open(), H5Fclose);
  if (f < 0) throw damaged(where, h5::reason());
  {
    bool odd = false;
    std::string damage;
    const std::string fmt = format_of(f, checks, odd, damage);
    if (!damage.empty()) throw damaged(where, "its root attribute 'format' " + damage);
    if (fmt != kCheckpointFormat)
      throw InputError(where, "not a granflow checkpoint (an HDF5 file without the attribute format = '" +
                                  std::string(kCheckpointFormat) + "'" + (fmt.empty() ? "" : ", it has '" + fmt + "'") +
                                  (odd ? ", it has one that is not a single string" : "") +
                                  "); give a checkpoint_*.h5 a run wrote");
  }
  CheckpointData data;
  Visit visit{&data, &checks, {}, raw.size(), raw.size()};
  if (H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, read_one, &visit) < 0)
    throw damaged(where, visit.error.empty() ? h5::reason() : visit.error);
  return data;
}

}  // namespace

CheckpointData read_checkpoint_file(const std::string& path) {
  h5::quiet();
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(where, fs::exists(path, ec) ? "the checkpoint is not a regular file"
                                                 : "no such checkpoint file; give a checkpoint_*.h5 a run wrote");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(where, "not a granflow checkpoint (not an HDF5 file); give a checkpoint_*.h5 a run wrote");
  }
  const std::uint64_t file_bytes = fs::file_size(path, ec);
  if (ec) throw InputError(where, "cannot read the checkpoint: " + ec.message());
  RawBytes raw(path, file_bytes);
  return read_checkpoint(raw, where, [&] {
    h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_file_locking(fapl, false, true);
    return H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  });
}

CheckpointData read_checkpoint_image(const void* bytes, std::size_t size, const std::string& name) {
  h5::quiet();
  const SourceLocation where{name, 0, 0};
  // The signature where H5Fis_hdf5 looks for it: at 0, 512, 1024, 2048, ...
  static const char kSignature[8] = {'\211', 'H', 'D', 'F', '\r', '\n', '\032', '\n'};
  bool signed_image = false;
  for (std::size_t at = 0; at + 8 <= size && !signed_image; at = at ? 2 * at : 512)
    signed_image = std::memcmp(static_cast<const char*>(bytes) + at, kSignature, 8) == 0;
  if (!signed_image)
    throw InputError(where, "not a granflow checkpoint (not an HDF5 file); give a checkpoint_*.h5 a run wrote");
  RawBytes raw(bytes, size);
  return read_checkpoint(raw, where, [&]() -> hid_t {
    h5::Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // The core driver opens the image as a file, read-only, with no file behind it.
    if (H5Pset_fapl_core(fapl, 1 << 16, false) < 0 || H5Pset_file_image(fapl, const_cast<void*>(bytes), size) < 0)
      return -1;
    // (under a name no file can have: the core driver refuses an image whose
    // name is that of a file on disk)
    return H5Fopen("/dev/null/granflow-checkpoint-image", H5F_ACC_RDONLY, fapl);
  });
}

}  // namespace granflow
