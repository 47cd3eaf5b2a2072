// Finds and opens plugins (shared libraries named granflow_<name>.so) with
// Boost.DLL, checks their API version, and lets them register components.
// Search order: folders a scenario names, then GRANFLOW_PLUGIN_PATH
// (colon-separated), then the installation's own plugin folder.
#pragma once
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "granflow/registry.hpp"

namespace granflow {

struct PluginRecord {
  std::string name;
  std::string version;
  std::string description;
  int api_version = 0;
  std::filesystem::path path;
  std::vector<std::string> components;
};

class PluginLoader {
 public:
  explicit PluginLoader(Registry& registry);

  // Folders are searched in the order added, before the environment and the
  // built-in folder.
  void add_search_dir(const std::filesystem::path& dir);
  std::vector<std::filesystem::path> search_dirs() const;
  static std::filesystem::path builtin_plugin_dir();
  static std::string file_name_for(const std::string& plugin_name);  // granflow_<name>.so

  // Loads a plugin by name (searching) or by path. Loading the same file twice
  // is a no-op. Throws PluginError with a specific reason.
  const PluginRecord& load(const std::string& name_or_path);
  const PluginRecord& load_file(const std::filesystem::path& file);
  // For a component type not yet registered: loads the plugin of the same
  // name if one exists. Returns false when there is none.
  bool load_for_component(const std::string& type);
  // Loads every plugin found in the search folders (for `granflow plugins`);
  // failures are collected, not thrown.
  std::vector<std::string> load_all();
  // Plugin names that could be loaded, from file names (without loading).
  std::vector<std::string> available() const;

  const std::deque<PluginRecord>& loaded() const { return loaded_; }

 private:
  std::filesystem::path find_file(const std::string& name) const;
  Registry& registry_;
  std::vector<std::filesystem::path> dirs_;
  std::deque<PluginRecord> loaded_;  // deque: records keep their address
};

}  // namespace granflow
