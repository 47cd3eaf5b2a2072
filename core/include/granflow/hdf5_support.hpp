// What the two HDF5 writers share: the checkpoints (core/src/checkpoint.cpp)
// and the hdf5 output plugin (plugins/output/hdf5). Needs HDF5's headers:
// a plugin that includes this links hdf5::hdf5 itself (the core links it
// privately, so other plugins and the app need no HDF5).
#pragma once

#include <hdf5.h>

#include <string>
#include <utility>

namespace granflow::h5 {

// An HDF5 identifier closed by its own close function (H5Fclose, H5Dclose, ...).
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  ~Id() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t get() const { return id_; }
  // Hands the identifier over (e.g. to close it where its failure is seen).
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// Why the last HDF5 call failed, in words: the innermost message of its
// error stack, which for a system error is the system's reason ("No space
// left on device"); clears the stack.
std::string reason();

// HDF5 prints no error stacks (granflow reports each failure as one message
// naming the file) and does not shut itself down at exit: HDF5 closes the
// files still open then, and one it failed to close before (a write refused
// by a full disk) crashes it, so the user would see a segmentation fault
// instead of the error. Every file granflow finishes is closed explicitly.
void quiet();

// A variable-length UTF-8 string type.
Id string_type();

}  // namespace granflow::h5
