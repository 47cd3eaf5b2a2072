// The user's own settings, from a file no scene can name or change: the
// plugin folders the user trusts and the limits every scene is checked
// against before it runs (docs/security.md).
//
//   # ~/.config/granflow/config.yaml
//   plugin_paths: [~/granflow-plugins, /opt/lab/plugins]
//   memory_limit: 16e9      # bytes a scene may plan to use (default: the machine's memory)
//   disk_reserve: 1e9       # bytes of the output disk a run must leave free
#pragma once
#include <filesystem>
#include <vector>

#include "granflow/parameters.hpp"

namespace granflow {

struct UserConfig {
  std::filesystem::path file;                       // where it was read (empty: no file)
  std::vector<std::filesystem::path> plugin_paths;  // trusted plugin folders
  double memory_limit = 0;                          // [bytes]; 0: the machine's physical memory
  double disk_reserve = 0;                          // [bytes] left free on the output disk
};

// $GRANFLOW_CONFIG if set, else $XDG_CONFIG_HOME/granflow/config.yaml, else
// ~/.config/granflow/config.yaml.
std::filesystem::path user_config_file();
// The file's settings (defaults when it does not exist). A malformed file is
// an InputError naming its line.
UserConfig load_user_config();
const ParamSchema& user_config_schema();

// The machine: physical memory, and the free space of the disk that holds
// `dir` (or of its nearest existing parent). 0 when unknown.
double machine_memory_bytes();
double free_disk_bytes(const std::filesystem::path& dir);

}  // namespace granflow
