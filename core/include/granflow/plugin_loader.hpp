// Finds and opens plugins (shared libraries named granflow_<name>.so) with
// Boost.DLL, checks their API version, and lets them register components.
//
// Loading a plugin runs its code, so plugins come only from trusted folders
// (docs/security.md): the installation's own plugin folder and the folders
// the user names outside any scene (GRANFLOW_PLUGIN_PATH, `--plugin-path`,
// `plugin_paths` in the user config file), all added with add_search_dir.
// A folder or file a scene names (`plugins: paths:` / `load:`) is accepted
// only inside those, or when the user allows scene plugins for this run
// (`--allow-scene-plugins`). A file found in a trusted folder that is a link
// to somewhere outside every trusted folder is refused too.
// Search order: scene folders (once accepted), the folders added by the
// program, then GRANFLOW_PLUGIN_PATH (colon-separated), then the built-in folder.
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
  int api_version = 0;
  std::filesystem::path path;
  std::vector<std::string> components;
};

class PluginLoader {
 public:
  explicit PluginLoader(Registry& registry);

  // Trusted folders, searched in the order added, before the environment and
  // the built-in folder (the user's own: the command line, the config file).
  void add_search_dir(const std::filesystem::path& dir);
  // A folder a scene names. Refused (PluginError, saying how to allow it)
  // unless it lies inside a trusted folder or scene plugins are allowed.
  // `requester` names the scene file in the message.
  void add_scene_dir(const std::filesystem::path& dir, const std::string& requester);
  // A plugin a scene names by file: the same rule for the file's folder.
  const PluginRecord& load_scene_file(const std::filesystem::path& file, const std::string& requester);
  void allow_scene_plugins(bool allow) { allow_scene_plugins_ = allow; }
  bool scene_plugins_allowed() const { return allow_scene_plugins_; }
  std::vector<std::filesystem::path> search_dirs() const;
  // The trusted folders (search_dirs without the scene's), as the user set them.
  std::vector<std::filesystem::path> trusted_dirs() const;
  static std::filesystem::path builtin_plugin_dir();
  static std::string file_name_for(const std::string& plugin_name);  // granflow_<name>.so

  // Loads a plugin by name (searching) or by path. Loading the same file twice
  // is a no-op. Throws PluginError with a specific reason. A path given here
  // is the program's own choice (trusted); a scene's goes through
  // load_scene_file.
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
  // Throws unless `file` (links resolved) lies in a trusted folder, or in an
  // accepted scene folder while scene plugins are allowed.
  void check_trusted(const std::filesystem::path& file) const;
  Registry& registry_;
  std::vector<std::filesystem::path> dirs_;        // the program's (trusted)
  std::vector<std::filesystem::path> scene_dirs_;  // a scene's, once accepted
  bool allow_scene_plugins_ = false;
  std::deque<PluginRecord> loaded_;  // deque: records keep their address
};

}  // namespace granflow
