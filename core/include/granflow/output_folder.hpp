// The folder a run writes to, and the one gate every written file passes.
//
// A scene must not make the program write outside its output folder or
// replace files granflow did not write (docs/security.md). So each file a
// run writes is claimed here first, by a plain name inside the folder, and
// recorded in the folder's marker file `.granflow-run`. `overwrite` then
// replaces only files an earlier run recorded there; a file of the same name
// that no run recorded (or a link) is never replaced, and a folder with files
// but no marker is not a run folder at all.
#pragma once
#include <filesystem>
#include <set>
#include <string>

#include "granflow/errors.hpp"

namespace granflow {

class OutputFolder {
 public:
  static constexpr const char* kMarker = ".granflow-run";

  OutputFolder(std::filesystem::path dir, bool overwrite, SourceLocation where)
      : dir_(std::move(dir)), overwrite_(overwrite), where_(std::move(where)) {}
  const std::filesystem::path& dir() const { return dir_; }

  // A new run: whether the folder can take it (absent, empty, or with
  // overwrite an earlier run's folder). Writes nothing.
  void check_new_run() const;
  // Creates the folder, removes the files an earlier run recorded (with
  // overwrite), and starts the marker.
  void prepare_new_run();
  // A restart continues an earlier run's folder: it must hold the marker.
  void continue_run();
  // Reads what the marker records (none: nothing), requiring nothing.
  void read_marker();

  // The path to write `name` to: refused unless it is a plain file name and
  // either new in the folder or a file a granflow run recorded. Recorded
  // before anything is written.
  std::filesystem::path claim(const std::string& name);
  // Whether a granflow run recorded `name` in this folder.
  bool owns(const std::string& name) const { return recorded_.count(name) > 0; }

 private:
  std::filesystem::path dir_;
  bool overwrite_ = false;
  SourceLocation where_;
  std::set<std::string> recorded_;  // names in the marker
};

// Empty when `name` is a plain file name a run may write (no folders, not
// `.`/`..`, not the marker); otherwise why not.
std::string output_name_problem(const std::string& name);

// Whether a folder a scene names for its output lies inside the working
// directory or the folder of the scene file that names it (compared
// lexically; `..` cannot climb out). Empty when it does, else the message.
std::string scene_output_problem(const std::filesystem::path& output, const std::filesystem::path& scene_file);

}  // namespace granflow
