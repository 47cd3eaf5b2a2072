// The checkpoint reader against damaged and hostile files (the cases the
// checkpoint fuzzers found, docs/fuzzing.md): what a file declares is bounded
// by what it can hold before anything is allocated, only what the writer
// writes is read, and every refusal is an InputError naming the file and the
// dataset. A file and its image in memory read the same.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <fstream>
#include <utility>
#include <vector>

#include "granflow/checkpoint.hpp"
#include "test_support.hpp"

using namespace granflow;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {

const char* kScene =
    "simulation: {time_step: 1e-6 s, end_time: 1e-4 s, seed: 2}\n"
    "species: {glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  fill:\n"
    "    type: random_mixed\n"
    "    region_min: [0, 0, 0]\n"
    "    region_max: [1 mm, 1 mm, 1 mm]\n"
    "    groups: [{species: glass, count: 5, radius: 50 um}]\n"
    "  box: {type: box, hi: [1 mm, 1 mm, 1 mm]}\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0.3}\n"
    "  integrator: {type: velocity_verlet}\n";

// A checkpoint of a small scene after a few steps.
fs::path real_checkpoint(const TempDir& d) {
  auto b = gftest::build(kScene, d.path());
  b->sim->advance(3);
  fs::path file = d.path() / "checkpoint.h5";
  b->sim->write_checkpoint(file);
  return file;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the InputError that reading `file` (as a file and as an
// image) throws; both must throw the same.
std::string refusal(const fs::path& file) {
  std::string from_file, from_image;
  try {
    read_checkpoint_file(file.string());
  } catch (const InputError& e) {
    from_file = e.what();
  }
  const std::string bytes = bytes_of(file);
  try {
    read_checkpoint_image(bytes.data(), bytes.size(), file.string());
  } catch (const InputError& e) {
    from_image = e.what();
  }
  EXPECT_EQ(from_file, from_image) << "the file and its image read differently";
  return from_file;
}

// Replaces dataset `key` of a checkpoint through the HDF5 API: `make` creates
// the new one in the file given.
template <class Make>
void replace(const fs::path& file, const std::string& key, Make make) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, key.c_str(), H5P_DEFAULT), 0) << key;
  make(f);
  H5Fclose(f);
}

hid_t vlen_string() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  return t;
}

}  // namespace

TEST(CheckpointReader, AFileAndItsImageReadTheSame) {
  TempDir d;
  const fs::path file = real_checkpoint(d);
  const CheckpointData a = read_checkpoint_file(file.string());
  const std::string bytes = bytes_of(file);
  const CheckpointData b = read_checkpoint_image(bytes.data(), bytes.size(), "image.h5");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.at("particles/position").f64.size(), 15u);
  for (const auto& [key, v] : a) {
    const CheckpointValue& w = b.at(key);
    EXPECT_TRUE(v.kind == w.kind && v.columns == w.columns && v.f64 == w.f64 && v.i64 == w.i64 && v.u32 == w.u32 &&
                v.u8 == w.u8 && v.text == w.text)
        << key;
  }
  try {
    read_checkpoint_image("not hdf5", 8, "text.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("text.h5: not a granflow checkpoint (not an HDF5 file)"), std::string::npos)
        << e.what();
  }
}

// A file of a few kilobytes that declares 1e12 particles (a contiguous
// dataset never written: HDF5 would hand back fill values for all of them)
// is refused before anything is allocated for them.
TEST(CheckpointReader, HugeDeclaredCountsAreRefusedBeforeAllocating) {
  TempDir d;
  const fs::path file = real_checkpoint(d);
  replace(file, "particles/position", [](hid_t f) {
    const hsize_t dims[2] = {1000000000000ull, 3};
    hid_t space = H5Screate_simple(2, dims, nullptr);
    hid_t ds = H5Dcreate2(f, "particles/position", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Sclose(space);
  });
  const std::string e = refusal(file);
  EXPECT_NE(e.find("checkpoint.h5: cannot read the checkpoint (truncated or damaged?): 'particles/position' declares "
                   "1000000000000 x 3 values, more than any checkpoint holds (at most 2^32 per dataset)"),
            std::string::npos)
      << e;

  replace(file, "particles/position", [](hid_t f) {
    const hsize_t dims[2] = {100000000, 3};  // under 2^32 values, far over the file's size
    hid_t space = H5Screate_simple(2, dims, nullptr);
    hid_t ds = H5Dcreate2(f, "particles/position", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(ds);
    H5Sclose(space);
  });
  const std::string size = std::to_string(fs::file_size(file));
  const std::string e2 = refusal(file);
  EXPECT_NE(e2.find("'particles/position' declares 100000000 x 3 values (2400000000 bytes), more than this file of " +
                    size + " bytes can hold"),
            std::string::npos)
      << e2;
}

// An array of strings where one string is expected: H5Dread wrote one
// pointer per element into the one the reader had (a stack overflow).
TEST(CheckpointReader, OnlyTheTypesAndShapesTheWriterWritesAreRead) {
  TempDir d;
  const fs::path file = real_checkpoint(d);
  replace(file, "provenance/scenario", [](hid_t f) {
    const hsize_t two = 2;
    hid_t t = vlen_string(), space = H5Screate_simple(1, &two, nullptr);
    hid_t ds = H5Dcreate2(f, "provenance/scenario", t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* text[2] = {"a", "b"};
    H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, text);
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(t);
  });
  std::string e = refusal(file);
  EXPECT_NE(e.find("'provenance/scenario' holds an array of strings; a checkpoint's texts are one variable-length "
                   "UTF-8 string"),
            std::string::npos)
      << e;

  const fs::path other = d.path() / "float32.h5";
  fs::copy_file(real_checkpoint(d), other);
  replace(other, "particles/radius", [](hid_t f) {
    const hsize_t five = 5;
    hid_t space = H5Screate_simple(1, &five, nullptr);
    hid_t ds = H5Dcreate2(f, "particles/radius", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(ds);
    H5Sclose(space);
  });
  e = refusal(other);
  EXPECT_NE(e.find("float32.h5: cannot read the checkpoint (truncated or damaged?): 'particles/radius' holds float32 "
                   "values; a checkpoint holds little-endian float64, int64, uint32 or uint8 values"),
            std::string::npos)
      << e;

  // A link where a dataset was: a soft one may point anywhere, an external one into another file.
  const fs::path linked = d.path() / "linked.h5";
  fs::copy_file(real_checkpoint(d), linked);
  replace(linked, "particles/id",
          [](hid_t f) { H5Lcreate_external("/etc/passwd", "/x", f, "particles/id", H5P_DEFAULT, H5P_DEFAULT); });
  e = refusal(linked);
  // (HDF5 stores an external link as a link message, which the byte checks
  // refuse before the link is ever followed; a soft link in an old-style
  // group reaches the reader's own check)
  EXPECT_TRUE(e.find("'particles/id' is a soft or external link; a checkpoint holds only groups and datasets") !=
                  std::string::npos ||
              e.find("'particles' has an object header message the writer never writes (type 2)") != std::string::npos)
      << e;
}

// The format attribute as an array of strings (the same overflow in H5Aread).
TEST(CheckpointReader, AFormatAttributeOfAnotherKindIsNotACheckpoint) {
  TempDir d;
  const fs::path file = real_checkpoint(d);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, "format");
  const hsize_t two = 2;
  hid_t t = vlen_string(), space = H5Screate_simple(1, &two, nullptr);
  hid_t a = H5Acreate2(f, "format", t, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* text[2] = {kCheckpointFormat, kCheckpointFormat};
  H5Awrite(a, t, text);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(t);
  H5Fclose(f);
  const std::string e = refusal(file);
  EXPECT_NE(e.find("not a granflow checkpoint (an HDF5 file without the attribute format = 'granflow checkpoint 1', "
                   "it has one that is not a single string)"),
            std::string::npos)
      << e;
}

// A string whose stored length says 2 GiB in a file of a few kilobytes:
// HDF5 1.10 allocates and clears that much before it finds the string is
// not there. Refused first, for a dataset and for the format attribute.
TEST(CheckpointReader, StringsLongerThanTheFileAreRefusedBeforeHdf5AllocatesThem) {
  TempDir d;
  const fs::path file = real_checkpoint(d);
  haddr_t at = HADDR_UNDEF;
  {
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "provenance/scenario", H5P_DEFAULT);
    at = H5Dget_offset(ds);
    H5Dclose(ds);
    H5Fclose(f);
  }
  ASSERT_NE(at, HADDR_UNDEF);
  std::string bytes = bytes_of(file);
  const std::uint32_t huge = 0x7fffffff;  // the descriptor's first field: the length
  std::memcpy(&bytes[at], &huge, 4);
  const fs::path patched = d.path() / "long_string.h5";
  std::ofstream(patched, std::ios::binary) << bytes;
  std::string e = refusal(patched);
  EXPECT_NE(e.find("'provenance/scenario' holds a string of 2147483647 bytes, more than this file of " +
                   std::to_string(bytes.size()) + " bytes can hold"),
            std::string::npos)
      << e;

  // The attribute's descriptor follows its name and type in the root's
  // object header: the first stored length of 21 (the format's) after "format".
  bytes = bytes_of(file);
  const auto name = bytes.find(std::string("format\0", 7));
  ASSERT_NE(name, std::string::npos);
  const auto length = bytes.find(std::string("\x15\0\0\0", 4), name);
  ASSERT_NE(length, std::string::npos);
  std::memcpy(&bytes[length], &huge, 4);
  const fs::path attribute = d.path() / "long_format.h5";
  std::ofstream(attribute, std::ios::binary) << bytes;
  e = refusal(attribute);
  EXPECT_NE(e.find("long_format.h5: cannot read the checkpoint (truncated or damaged?): its root attribute 'format' "
                   "holds a string of 2147483647 bytes, more than this file of " +
                   std::to_string(bytes.size()) + " bytes can hold"),
            std::string::npos)
      << e;
}

namespace {

// Little-endian fields of a file's bytes, for the tests that damage one.
std::uint64_t field(const std::string& b, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t k = n; k-- > 0;) v = v << 8 | static_cast<unsigned char>(b[at + k]);
  return v;
}
void set_field(std::string& b, std::size_t at, std::size_t n, std::uint64_t v) {
  for (std::size_t k = 0; k < n; ++k, v >>= 8) b[at + k] = static_cast<char>(v & 0xff);
}
// The data of the first message of `type` in the version-1 object header at `addr`.
std::size_t message(const std::string& b, std::uint64_t addr, unsigned type) {
  std::vector<std::pair<std::size_t, std::size_t>> blocks{{addr + 16, field(b, addr + 8, 4)}};
  for (std::size_t k = 0; k < blocks.size(); ++k)
    for (std::size_t off = 0; off + 8 <= blocks[k].second; off += 8 + field(b, blocks[k].first + off + 2, 2)) {
      const std::size_t at = blocks[k].first + off;
      if (field(b, at, 2) == 0x10) blocks.emplace_back(field(b, at + 8, 8), field(b, at + 16, 8));
      if (field(b, at, 2) == type) return at + 8;
    }
  ADD_FAILURE() << "no message of type " << type;
  return 0;
}
std::uint64_t object_address(const fs::path& file, const char* name) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5O_info_t info{};
  H5Oget_info_by_name2(f, name, &info, H5O_INFO_BASIC, H5P_DEFAULT);
  H5Fclose(f);
  return info.addr;
}

// A checkpoint with `damage` done to its bytes, read both ways: the refusal.
template <class Damage>
std::string damaged(const TempDir& d, const std::string& name, Damage damage) {
  const fs::path good = real_checkpoint(d);
  std::string bytes = bytes_of(good);
  damage(bytes, good);
  const fs::path file = d.path() / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  return refusal(file);
}

// Superblock version 0 with 8-byte addresses: the root group's entry.
constexpr std::size_t kDriverBlock = 48, kRootBtree = 80, kRootHeap = 88;

}  // namespace

// Damaged files on which HDF5 1.10.8 (not instrumented) hangs, allocates
// what a size field says, reads past a buffer or follows an address out of
// the file, found by tests/fuzz/checkpoint_fuzzer: refused before HDF5
// reaches them (core/src/checkpoint.cpp, RawChecks), naming what is damaged.
TEST(CheckpointReader, DamageHdf5WouldTripOverIsRefusedFirst) {
  TempDir d;
  // A group's name heap claiming 2^64 bytes (HDF5 allocated it).
  std::string e = damaged(d, "heap_size.h5", [](std::string& b, const fs::path&) {
    set_field(b, field(b, kRootHeap, 8) + 8, 8, 0xff000000000000b0ull);
  });
  EXPECT_NE(e.find("heap_size.h5: cannot read the checkpoint (truncated or damaged?): its root group's name heap is "
                   "damaged"),
            std::string::npos)
      << e;
  // A name heap's free list that points back at itself (HDF5 followed it forever, allocating).
  e = damaged(d, "heap_cycle.h5", [](std::string& b, const fs::path&) {
    const std::uint64_t heap = field(b, kRootHeap, 8), head = field(b, heap + 16, 8), data = field(b, heap + 24, 8);
    ASSERT_NE(head, 1u) << "the root heap has no free block";
    set_field(b, data + head, 8, head);
  });
  EXPECT_NE(e.find("its root group's name heap is damaged"), std::string::npos) << e;
  // A member list (B-tree) child out at 2^64 - 16 (HDF5 read through a null pointer).
  e = damaged(d, "btree.h5", [](std::string& b, const fs::path&) {
    set_field(b, field(b, kRootBtree, 8) + 32, 8, 0xfffffffffffffff0ull);
  });
  EXPECT_NE(e.find("its root group has a damaged member list (B-tree)"), std::string::npos) << e;
  // A driver information block named (the two drivers disagreed on it).
  e = damaged(d, "driver.h5",
              [](std::string& b, const fs::path&) { set_field(b, kDriverBlock, 8, 0x0bffffffffffffffull); });
  EXPECT_NE(e.find("its superblock names a driver block the writer never writes"), std::string::npos) << e;
  // The global heap's free space of size 0 (HDF5 looped forever reading the format).
  e = damaged(d, "gheap.h5", [](std::string& b, const fs::path&) {
    const auto heap = b.find("GCOL");
    ASSERT_NE(heap, std::string::npos);
    set_field(b, heap + 16, 2, 0);      // the first object: index 0 (free space) ...
    set_field(b, heap + 16 + 8, 8, 0);  // ... of size 0
  });
  EXPECT_NE(e.find("its root attribute 'format' is a string whose global heap collection is damaged"),
            std::string::npos)
      << e;
  // A dataset's element type turned into an enumeration (HDF5 read its member names past the message).
  e = damaged(d, "enum.h5", [](std::string& b, const fs::path& file) {
    const std::size_t type = message(b, object_address(file, "particles/radius"), 0x03);
    b[type] = static_cast<char>(0x18);
  });
  EXPECT_NE(e.find("'particles/radius' has an element type the writer never writes (enumeration, 8 bytes, version 1)"),
            std::string::npos)
      << e;
  // A string of 4096-byte characters (HDF5 allocated the length times that).
  e = damaged(d, "wide.h5", [](std::string& b, const fs::path& file) {
    const std::size_t type = message(b, object_address(file, "provenance/scenario"), 0x03);
    set_field(b, type + 12, 4, 4096);
  });
  EXPECT_NE(e.find("'provenance/scenario' has an element type the writer never writes (variable-length, 16 bytes"),
            std::string::npos)
      << e;
  // Values stored "compact" in 0 bytes (HDF5 copied the shape's bytes from a null pointer).
  e = damaged(d, "compact.h5", [](std::string& b, const fs::path& file) {
    const std::size_t layout = message(b, object_address(file, "particles/radius"), 0x08);
    b[layout + 1] = 0;               // compact
    set_field(b, layout + 2, 2, 0);  // of 0 bytes
  });
  EXPECT_NE(e.find("'particles/radius' stores 0 bytes for 5 values of 8 bytes (40 bytes)"), std::string::npos) << e;
  // A layout turned chunked, of 0 dimensions (HDF5 divided by them as it opened the dataset: SIGFPE).
  e = damaged(d, "chunked.h5", [](std::string& b, const fs::path& file) {
    const std::size_t layout = message(b, object_address(file, "particles/radius"), 0x08);
    b[layout + 1] = 2;  // chunked
    b[layout + 2] = 0;  // of 0 dimensions
  });
  EXPECT_NE(e.find("'particles/radius' is stored in chunks; checkpoints are written contiguous and uncompressed"),
            std::string::npos)
      << e;
  // The format attribute's string type storing 10 bytes for its 16 on disk
  // (HDF5 allocated the values by the 10 and H5Aread copied 16 out of them).
  e = damaged(d, "attribute_size.h5", [](std::string& b, const fs::path& file) {
    const std::size_t attribute = message(b, object_address(file, "/"), 0x0C);
    ASSERT_TRUE(b.compare(attribute + 8, 6, "format") == 0 && b[attribute + 14] == 0);
    set_field(b, attribute + 16 + 4, 4, 10);  // (version 1: the 7-byte name padded to 8, then the type)
  });
  EXPECT_NE(e.find("its root group has an attribute of an element type the writer never writes (variable-length, 10 "
                   "bytes, version 1)"),
            std::string::npos)
      << e;
  // A string dataset's fill value defined with 2 bytes (HDF5 converted it
  // from the 16 of a string on disk when the creation properties were read):
  // the fuzz seed with clock/rng's header rewritten by hand to make room.
  e = refusal(fs::path(GRANFLOW_SOURCE_DIR) / "tests/fuzz/known-libhdf5/string-fill-value-smaller-than-on-disk.h5");
  EXPECT_NE(e.find("'clock/rng' has a fill value the writer never writes"), std::string::npos) << e;
}

namespace {

// A run of a small scene with a watchdog-free analysis that keeps state
// (wall_contacts) and a checkpoint at its end; the checkpoint's path.
fs::path run_with_checkpoint(const TempDir& d) {
  std::string scene = kScene;
  scene.replace(scene.find("end_time: 1e-4 s"), 16, "end_time: 1e-5 s, checkpoint: {every: 5}");
  scene += "  walls: {type: wall_contacts, every: 2}\n";
  const fs::path file = d.write("scene.yaml", scene);
  const auto r = gftest::run_cli("run --quiet '" + file.string() + "' --output '" + (d.path() / "a").string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  return d.path() / "a" / "checkpoint_0000000010.h5";
}

void set_integer(const fs::path& file, const char* key, std::int64_t v) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, key, H5P_DEFAULT);
  ASSERT_GE(ds, 0) << key;
  H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v);
  H5Dclose(ds);
  H5Fclose(f);
}

std::string restart_error(const TempDir& d, const fs::path& checkpoint) {
  const auto r = gftest::run_cli("run --quiet '" + (d.path() / "scene.yaml").string() + "' --restart '" +
                                 checkpoint.string() + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(r.err.rfind("granflow: error: ", 0), 0u) << r.err;
  return r.err;
}

// Rewrites a numeric dataset of a checkpoint through `change` (its values
// as T; a size change included), replacing it as replace() does.
template <class T, class Edit>
void edit(const fs::path& file, const char* key, hid_t file_type, hid_t mem_type, Edit change) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t ds = H5Dopen2(f, key, H5P_DEFAULT);
  ASSERT_GE(ds, 0) << key;
  hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<T> v(static_cast<std::size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
  if (!v.empty()) H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
  change(v);
  dims[0] = v.size() / (rank == 2 ? dims[1] : 1);
  replace(file, key, [&](hid_t into) {
    hid_t out_space = H5Screate_simple(rank, dims, nullptr);
    hid_t out = H5Dcreate2(into, key, file_type, out_space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (!v.empty()) H5Dwrite(out, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(out);
    H5Sclose(out_space);
  });
}

}  // namespace

// Values of a component's own that no run writes (found by
// tests/fuzz/checkpoint_dataset_fuzzer): an insertion that says it has not
// inserted yet (the restart then failed with an error blaming the plugin),
// a sample count one step from overflowing, totals for other walls (a
// RunError without the file's name): input errors naming the checkpoint.
TEST(CheckpointComponents, ValuesNoRunWritesAreRefusedNamingTheCheckpoint) {
  TempDir d;
  const fs::path good = run_with_checkpoint(d);
  const fs::path file = d.path() / "a" / "damaged.h5";
  fs::copy_file(good, file);
  set_integer(file, "components/000/inserted", 0);
  std::string e = restart_error(d, file);
  EXPECT_NE(e.find("damaged.h5: component 'fill' (random_mixed): 'components/000/inserted' is not set, but every "
                   "checkpoint is taken after setup inserted the particles (a damaged checkpoint?)"),
            std::string::npos)
      << e;

  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  set_integer(file, "components/004/samples", INT64_MAX);
  e = restart_error(d, file);
  EXPECT_NE(e.find("damaged.h5: component 'walls' (wall_contacts): 'components/004/samples' is 9223372036854775807; a "
                   "count a run makes lies between 0 and 2^62 (a damaged checkpoint?)"),
            std::string::npos)
      << e;

  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  {
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "components/004/contact_time", H5P_DEFAULT);
    const hsize_t two = 2;
    const double zero[2] = {0, 0};
    hid_t space = H5Screate_simple(1, &two, nullptr);
    hid_t ds =
        H5Dcreate2(f, "components/004/contact_time", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zero);
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(f);
  }
  e = restart_error(d, file);
  EXPECT_NE(e.find("damaged.h5: component 'walls' (wall_contacts): the checkpoint's totals per wall (contact_time, "
                   "clearance_min, contacts_max, last_contacts: 2, 6, 6, 6 values) do not fit the 6 walls it watches"),
            std::string::npos)
      << e;
}

// CheckpointReader::count: what a run counts (steps, rows, calls) lies
// between 0 (or -1, "not yet") and 2^62, so that adding to it cannot
// overflow; the reader refuses anything else, naming the value.
TEST(CheckpointReader, CountsOutsideWhatARunMakesAreRefused) {
  CheckpointData data;
  CheckpointWriter w(data, "components/003/");
  w.put("steps", std::int64_t{12});
  w.put("never", std::int64_t{-1});
  w.put("huge", INT64_MAX);
  w.put("negative", std::int64_t{-2});
  w.put("largest", kCheckpointMaxCount);
  const CheckpointReader r(data, "components/003/", "c.h5", "component 'gas' (compressible_gas)");
  EXPECT_EQ(r.count("steps"), 12);
  EXPECT_EQ(r.count("never", -1), -1);
  EXPECT_EQ(r.count("largest"), kCheckpointMaxCount);
  try {
    r.count("huge");
    ADD_FAILURE() << "a count of 2^63 - 1 was taken";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "c.h5: component 'gas' (compressible_gas): 'components/003/huge' is 9223372036854775807; a count a run "
        "makes lies between 0 and 2^62 (a damaged checkpoint?)");
  }
  EXPECT_THROW(r.count("never"), InputError);
  EXPECT_THROW(r.count("negative", -1), InputError);
}

// The counters of the gas solver, the HDF5 writer and the segregation
// analysis (the fuzzer found the gas step count at 2^63 - 1: a signed
// overflow at the next gas step, tests/fuzz/known-restore/gas-steps-overflow)
// and the wall history's width: refused at the restart naming the checkpoint.
TEST(CheckpointComponents, CountersARunCouldNotAddToAreRefused) {
  TempDir d;
  std::string scene = kScene;
  scene.replace(scene.find("end_time: 1e-4 s"), 16, "end_time: 4e-5 s, checkpoint: {every: 20}");
  scene.replace(scene.find("glass: {"), 0, "bronze: {density: 8900 kg/m^3}, ");
  scene.replace(scene.find("[{species: glass"), 1, "[{species: bronze, count: 3, radius: 50 um}, ");
  scene +=
      "  gas: {type: compressible_gas, every: 5, dimensions: 2, lo: [0, 0, 0], hi: [1 mm, 1 mm, 1 mm], "
      "cells: [2, 1, 2]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  seg: {type: segregation, every: 5}\n"
      "  snapshots: {type: hdf5, every: 10}\n";
  const fs::path yaml = d.write("scene.yaml", scene);
  const auto run = gftest::run_cli("run --quiet '" + yaml.string() + "' --output '" + (d.path() / "a").string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const fs::path good = d.path() / "a" / "checkpoint_0000000020.h5", file = d.path() / "a" / "damaged.h5";
  const CheckpointData data = read_checkpoint_file(good.string());
  auto key_ending = [&](const std::string& tail) {
    for (const auto& [key, value] : data)
      if (key.size() > tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0) return key;
    ADD_FAILURE() << "no " << tail;
    return std::string();
  };
  for (const auto& [tail, v] : std::vector<std::pair<std::string, std::int64_t>>{{"/gas_steps", INT64_MAX},
                                                                                 {"/calls", -1},
                                                                                 {"/rows", INT64_MAX},
                                                                                 {"/last_row_step", -2},
                                                                                 {"/last_step", INT64_MAX}}) {
    const std::string key = key_ending(tail);
    fs::copy_file(good, file, fs::copy_options::overwrite_existing);
    set_integer(file, key.c_str(), v);
    const std::string e = restart_error(d, file);
    EXPECT_NE(e.find("damaged.h5: component '"), std::string::npos) << e;
    EXPECT_NE(e.find("'" + key + "' is " + std::to_string(v) + "; a count a run makes lies between"), std::string::npos)
        << e;
  }
  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  set_integer(file, key_ending("/last_position").c_str(), 7);
  std::string e = restart_error(d, file);
  EXPECT_NE(e.find("(segregation): a segregation position of 7 (0 mixed, 1 bottom, 2 middle, 3 top)"),
            std::string::npos)
      << e;
  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  set_integer(file, "walls/history_width", 2);
  e = restart_error(d, file);
  EXPECT_NE(e.find("damaged.h5: the wall history (144 values, 2 per particle and wall) does not fit 8 particles and 6 "
                   "walls"),
            std::string::npos)
      << e;
  // The gas velocities through the plates, one short (the solver started them all from rest).
  fs::copy_file(good, file, fs::copy_options::overwrite_existing);
  edit<double>(file, key_ending("/plate_velocity").c_str(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
               [](auto& v) { v.pop_back(); });
  e = restart_error(d, file);
  EXPECT_NE(e.find("(compressible_gas): the gas velocities through the plates (3 values) do not fit this grid's 2 "
                   "columns (two each)"),
            std::string::npos)
      << e;
}

// What a restart puts back and the next steps index by, divide by or count
// on (found by tests/fuzz/checkpoint_dataset_fuzzer): refused with the
// checkpoint's name before anything runs, instead of a heap overflow (wall
// contact bits past the walls, walls other than the box made), a
// std::logic_error (neighbour pairs of two lengths), a signed overflow (a
// diagnostic's count), or NaN cast to a cell.
TEST(RestartRefuses, CheckpointValuesTheStepsCannotTake) {
  TempDir d;
  const fs::path good = run_with_checkpoint(d);
  const fs::path file = d.path() / "a" / "damaged.h5";
  auto refused = [&](auto damage) {
    fs::copy_file(good, file, fs::copy_options::overwrite_existing);
    damage();
    return restart_error(d, file);
  };
  std::string e = refused([&] {
    edit<std::int64_t>(file, "walls/contacts", H5T_STD_I64LE, H5T_NATIVE_INT64,
                       [](auto& v) { v[0] |= std::int64_t{1} << 40; });
  });
  EXPECT_NE(e.find("damaged.h5: a particle's wall contacts name walls this scene does not have"), std::string::npos)
      << e;
  e = refused([&] {
    edit<std::uint32_t>(file, "neighbors/second", H5T_STD_U32LE, H5T_NATIVE_UINT32, [](auto& v) { v.push_back(0); });
  });
  EXPECT_NE(e.find("the neighbour list's pair arrays differ in length"), std::string::npos) << e;
  e = refused([&] { set_integer(file, "contact_history/width", 1); });
  EXPECT_NE(e.find("the contact history holds 1 values per contact, this scene's contact laws 3"), std::string::npos)
      << e;
  e = refused([&] {
    edit<std::int64_t>(file, "diagnostics/count", H5T_STD_I64LE, H5T_NATIVE_INT64, [](auto& v) { v[0] = INT64_MAX; });
  });
  EXPECT_NE(e.find("has a count of 9223372036854775807"), std::string::npos) << e;
  e = refused([&] {
    edit<double>(file, "particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                 [](auto& v) { v[0] = std::numeric_limits<double>::quiet_NaN(); });
  });
  EXPECT_NE(e.find("particle 0's position, velocities, force or torque are not finite"), std::string::npos) << e;
  // A half-skin beyond any growth would keep a stale list from ever being rebuilt.
  e = refused([&] {
    edit<double>(file, "neighbors/half_skins", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, [](auto& v) { v[0] = 1e300; });
  });
  EXPECT_NE(e.find("a neighbour half-skin lies outside [skin/2, 8 skin]"), std::string::npos) << e;
  // Per-particle arrays one short (the steps resized them and went on).
  e = refused([&] {
    edit<std::int64_t>(file, "walls/contacts", H5T_STD_I64LE, H5T_NATIVE_INT64, [](auto& v) { v.pop_back(); });
  });
  EXPECT_NE(e.find("damaged.h5: the wall contact bits (4 values) do not fit 5 particles"), std::string::npos) << e;
  e = refused([&] {
    edit<double>(file, "neighbors/positions_at_build", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                 [](auto& v) { v.resize(v.size() - 3); });
  });
  EXPECT_NE(e.find("damaged.h5: the neighbour list's build positions (12 values) do not fit 5 particles"),
            std::string::npos)
      << e;
}

// The inputs with which the byte-level fuzzer made libhdf5 itself misbehave
// (docs/fuzzing.md): each is refused as damaged, naming the file, before
// libhdf5 reaches the bytes that broke it. Under tools/sanitize.sh this is
// where a heap overflow inside libhdf5 (its strdup of a link name with no
// NUL in the group's name heap) would show again.
TEST(CheckpointReader, TheInputsThatBrokeLibhdf5AreRefusedAsDamaged) {
  const fs::path dir = fs::path(GRANFLOW_SOURCE_DIR) / "tests/fuzz/known-libhdf5";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".h5") continue;
    ++files;
    const std::string bytes = bytes_of(entry.path());
    const std::string name = entry.path().filename().string();
    try {
      read_checkpoint_image(bytes.data(), bytes.size(), name);
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name + ": "), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(files, 2);
}
