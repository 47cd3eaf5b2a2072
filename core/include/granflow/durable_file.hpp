// Files that a crash, a kill or a full disk leaves either as they were or
// wholly new, never half written: the checkpoints (core/src/checkpoint.cpp)
// and the hdf5 writer's XDMF sidecar write a temporary file next to the
// target, put its bytes on the disk (fsync), rename it over the target, and
// sync the folder so that the rename reaches the disk too (rename(2) is
// atomic; fsync(2) on a folder makes its new entry durable).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace granflow {

// The temporary file `target` is written through first: "<target>.tmp".
std::filesystem::path temporary_for(const std::filesystem::path& target);

// fsync of a file, or of a folder (its entries). Returns "" or what failed,
// "cannot sync FILE: REASON". A file system that cannot sync (EINVAL) is
// not a failure.
std::string sync_path(const std::filesystem::path& path, bool folder = false);

// Puts the finished `temporary` in place of `target`: sync, rename, sync
// the folder. Returns "" or what failed, "cannot sync|replace FILE: REASON";
// a temporary file left by a failure before the rename is removed.
std::string replace_durably(const std::filesystem::path& temporary, const std::filesystem::path& target);

// Writes `text` to `target` that way. Returns "" or what failed, as above
// (or "cannot create|write FILE: REASON"); the target is untouched then.
std::string write_durably(const std::filesystem::path& target, std::string_view text);

}  // namespace granflow
