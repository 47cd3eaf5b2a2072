// Checkpoints: everything a run needs to continue bit for bit, in one HDF5
// file (the layout is in docs/architecture.md, "Checkpoints and restart").
//
// The core saves the state it owns (particles, neighbour list, contact and
// wall history, walls, diagnostics, clock, RNG). A component with state of
// its own (counters, a file it appends to, an energy baseline) saves it
// through Component::save and gets it back in Component::load, as named
// values in its own group:
//
//   void save(CheckpointWriter& w) override { w.put("rows", rows_); w.put("last_energy", last_ek_); }
//   void load(const CheckpointReader& r) override { rows_ = r.count("rows"); last_ek_ = r.number("last_energy"); }
//
// A value that load asks for and the checkpoint lacks is an input error that
// names the checkpoint file, the component and the value.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granflow/errors.hpp"

namespace granflow {

// One stored value: an array of one element type (rank 1, or rank 2 with
// `columns` > 1), or a string.
struct CheckpointValue {
  enum class Kind { f64, i64, u32, u8, text };
  Kind kind = Kind::f64;
  std::size_t columns = 1;  // N x columns (a Vec3 array has 3)
  std::vector<double> f64;
  std::vector<std::int64_t> i64;
  std::vector<std::uint32_t> u32;
  std::vector<std::uint8_t> u8;
  std::string text;
};

// Named values, '/' separating groups: "particles/position".
using CheckpointData = std::map<std::string, CheckpointValue>;

class CheckpointWriter {
 public:
  explicit CheckpointWriter(CheckpointData& data, std::string prefix = {}) : data_(data), prefix_(std::move(prefix)) {}
  void put(const std::string& key, double v) { put(key, std::vector<double>{v}); }
  void put(const std::string& key, std::int64_t v) { put(key, std::vector<std::int64_t>{v}); }
  void put(const std::string& key, int v) { put(key, static_cast<std::int64_t>(v)); }
  void put(const std::string& key, bool v) { put(key, static_cast<std::int64_t>(v)); }
  void put(const std::string& key, const std::string& v);
  void put(const std::string& key, const char* v) { put(key, std::string(v)); }
  void put(const std::string& key, std::vector<double> v, std::size_t columns = 1);
  void put(const std::string& key, std::vector<std::int64_t> v, std::size_t columns = 1);
  void put(const std::string& key, std::vector<std::uint32_t> v);
  void put(const std::string& key, std::vector<std::uint8_t> v);

 private:
  CheckpointValue& slot(const std::string& key);
  CheckpointData& data_;
  std::string prefix_;
};

// The largest count a checkpoint may hold: far beyond any run (2^62 steps
// of 1 ns are 146 years), far enough below 2^63 that adding to it is safe.
inline constexpr std::int64_t kCheckpointMaxCount = std::int64_t{1} << 62;

class CheckpointReader {
 public:
  // `file` and `owner` ("component 'series' (scalar_series)") name the source in errors.
  // `output_dir` is the folder the restarted run writes to (where a writer finds its files).
  CheckpointReader(const CheckpointData& data, std::string prefix, std::string file, std::string owner,
                   std::filesystem::path output_dir = {})
      : data_(data),
        prefix_(std::move(prefix)),
        file_(std::move(file)),
        owner_(std::move(owner)),
        output_dir_(std::move(output_dir)) {}
  bool has(const std::string& key) const;
  double number(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool flag(const std::string& key) const { return integer(key) != 0; }
  // A count a run makes (steps, rows, calls), from `lowest` (-1 for "not
  // yet") to kCheckpointMaxCount: anything else is an error saying so, so
  // that the count cannot overflow when the run adds to it.
  std::int64_t count(const std::string& key, std::int64_t lowest = 0) const;
  // A flag every checkpoint of the component has set (an insertion's
  // "inserted": checkpoints are taken after setup inserts): an error if not.
  void require_set(const std::string& key, const std::string& why) const;
  const std::string& text(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;
  const std::vector<std::int64_t>& integers(const std::string& key) const;
  const std::vector<std::uint32_t>& indices(const std::string& key) const;
  const std::vector<std::uint8_t>& bytes(const std::string& key) const;
  // An InputError naming the checkpoint file and the owner.
  InputError error(const std::string& message) const;
  // The error for an output file in the restart's folder that is not the one
  // this run had written at the checkpoint: "FILE PROBLEM: a restart
  // continues the run's own files; give its folder with --output DIR".
  InputError not_the_runs_file(const std::filesystem::path& file, const std::string& problem) const;
  const std::string& file() const { return file_; }
  const std::filesystem::path& output_dir() const { return output_dir_; }

 private:
  const CheckpointValue& get(const std::string& key, CheckpointValue::Kind kind) const;
  const CheckpointData& data_;
  std::string prefix_, file_, owner_;
  std::filesystem::path output_dir_;
};

// Writes `data` to `path` as HDF5 (root attribute format = kCheckpointFormat).
// Atomic: a temporary file in the same folder, fsync, rename, fsync of the
// folder; a failure is a RunError and leaves any earlier file at `path` as it was.
inline constexpr const char* kCheckpointFormat = "granflow checkpoint 1";
void write_checkpoint_file(const std::string& path, const CheckpointData& data);
// Reads a whole checkpoint; an unreadable, truncated or foreign file is an InputError naming it.
//
// What a file may declare is bounded before anything is allocated for it
// (docs/fuzzing.md): the writer stores every value uncompressed, so the
// values of all datasets together (strings included) cannot need more bytes
// than the file has, and no dataset holds more than kCheckpointMaxValues
// values (neighbour and contact indices are 32-bit, so no run writes more).
// Only what the writer writes is read: plain groups and datasets of
// little-endian float64, int64, uint32 or uint8 (rank 0 to 2), and scalar
// variable-length strings, without filters, links or external storage.
inline constexpr std::uint64_t kCheckpointMaxValues = std::uint64_t{1} << 32;
CheckpointData read_checkpoint_file(const std::string& path);
// The same for a file's bytes in memory (HDF5's core driver); `name` names
// it in errors. A file and its image read to the same data or the same error.
CheckpointData read_checkpoint_image(const void* bytes, std::size_t size, const std::string& name);

}  // namespace granflow
