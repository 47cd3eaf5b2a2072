// Fuzzes the checkpoint reader with HDF5 files mutated byte by byte: the
// input is a file's image, read in memory (read_checkpoint_image) and from
// a file (read_checkpoint_file), which must agree; what reads back is then
// restarted from, as `granflow run SCENE --restart FILE` does, and run a few
// steps (tests/fuzz/fuzz_support.hpp). A refused checkpoint is the expected
// outcome; any other exception, crash, leak, sanitizer report or allocation
// beyond the bound is a bug.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "granflow/checkpoint.hpp"

using namespace granflow;

namespace {

std::optional<CheckpointData> read(const std::function<CheckpointData()>& f, std::string& error) {
  try {
    return f();
  } catch (const InputError& e) {
    error = e.what();
    return std::nullopt;
  }
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool same(const CheckpointData& a, const CheckpointData& b) {
  if (a.size() != b.size()) return false;
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
    const CheckpointValue &x = i->second, &y = j->second;
    if (i->first != j->first || x.kind != y.kind || x.columns != y.columns || x.text != y.text ||
        !same_bits(x.f64, y.f64) || !same_bits(x.i64, y.i64) || !same_bits(x.u32, y.u32) || !same_bits(x.u8, y.u8))
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::keep_plugins();
  fuzz::maybe_write_seed();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::temp_dir() / fuzz::kCheckpointName;
  fuzz::write_bytes(file, data, size);
  std::string image_error, file_error;
  const auto in_memory = read([&] { return read_checkpoint_image(data, size, file.string()); }, image_error);
  const auto from_file = read([&] { return read_checkpoint_file(file.string()); }, file_error);
  if (in_memory.has_value() != from_file.has_value() || (in_memory && !same(*in_memory, *from_file))) {
    std::fprintf(stderr, "read_checkpoint_image and read_checkpoint_file disagree: %s\n  image: %s\n  file:  %s\n",
                 in_memory.has_value() != from_file.has_value() ? "one refuses what the other reads" : "other data",
                 in_memory ? "read" : image_error.c_str(), from_file ? "read" : file_error.c_str());
    std::abort();
  }
  if (in_memory)
    fuzz::restart_from(file);
  else
    fuzz::outcome(image_error.c_str());
  return 0;
}
