#include "granflow/plugin_loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "granflow/plugin.hpp"
#include "granflow/user_config.hpp"

namespace granflow {

namespace fs = std::filesystem;
namespace dll = boost::dll;

PluginLoader::PluginLoader(Registry& registry) : registry_(registry) {}

void PluginLoader::add_search_dir(const fs::path& dir) { dirs_.push_back(dir); }

namespace {

// The path with every link and `..` resolved (as far as it exists).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  if (ec) a = p;
  fs::path c = fs::weakly_canonical(a, ec);
  return ec ? a.lexically_normal() : c;
}

// Whether `p` is `dir` or lies below it (both resolved).
bool inside(const fs::path& p, const fs::path& dir) {
  const fs::path rel = p.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

bool inside_any(const fs::path& p, const std::vector<fs::path>& dirs) {
  const fs::path rp = resolved(p);
  for (const auto& d : dirs)
    if (inside(rp, resolved(d))) return true;
  return false;
}

std::string dirs_text(const std::vector<fs::path>& dirs) {
  std::vector<std::string> s;
  s.reserve(dirs.size());
  for (const auto& d : dirs) s.push_back(d.string());
  return s.empty() ? "(no folders)" : join(s, ", ");
}

std::string how_to_allow(const std::string& what) {
  return "; loading a plugin runs its code. If you trust " + what +
         ", run with --allow-scene-plugins, or add the folder to GRANFLOW_PLUGIN_PATH, to --plugin-path DIR, or to "
         "`plugin_paths:` in " +
         user_config_file().string();
}

// Empty when the plugin's layout table (as it was compiled) is this core's;
// otherwise what differs first, in words.
std::string layout_mismatch(const plugin_layout::Entry* theirs, unsigned count) {
  const auto& ours = plugin_layout::kTable;
  if (theirs == nullptr || count != ours.size())
    return "its table lists " + std::to_string(theirs ? count : 0) + " types, this granflow's " +
           std::to_string(ours.size());
  auto bytes = [](const plugin_layout::Entry& e) {
    return std::to_string(e.size) + " bytes (alignment " + std::to_string(e.align) + ")";
  };
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (theirs[i].size == ours[i].size && theirs[i].align == ours[i].align) continue;
    return std::string(ours[i].type) + ": " + bytes(theirs[i]) + " in the plugin, " + bytes(ours[i]) +
           " in this granflow, build " + build_id();
  }
  return {};
}

}  // namespace

std::vector<fs::path> PluginLoader::trusted_dirs() const {
  std::vector<fs::path> d = dirs_;
  if (const char* env = std::getenv("GRANFLOW_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) d.emplace_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  if (auto b = builtin_plugin_dir(); !b.empty()) d.push_back(b);
  return d;
}

void PluginLoader::add_scene_dir(const fs::path& dir, const std::string& requester) {
  if (!allow_scene_plugins_ && !inside_any(dir, trusted_dirs()))
    throw PluginError("'" + requester + "' asks to load plugins from the folder '" + resolved(dir).string() +
                      "' (`plugins: paths:`), which is not a trusted plugin folder (trusted: " +
                      dirs_text(trusted_dirs()) + ")" + how_to_allow("this scene's plugins"));
  scene_dirs_.push_back(dir);
}

const PluginRecord& PluginLoader::load_scene_file(const fs::path& file, const std::string& requester) {
  if (!allow_scene_plugins_ && !inside_any(file, trusted_dirs()))
    throw PluginError("'" + requester + "' asks to load the plugin file '" + resolved(file).string() +
                      "' (`plugins: load:`), which is not in a trusted plugin folder (trusted: " +
                      dirs_text(trusted_dirs()) + ")" + how_to_allow("this scene's plugins"));
  return load_file(file);
}

void PluginLoader::check_trusted(const fs::path& file) const {
  if (inside_any(file, trusted_dirs())) return;
  if (allow_scene_plugins_ && inside_any(file, scene_dirs_)) return;
  if (inside_any(file, scene_dirs_))  // (cannot happen: scene folders are accepted only inside trusted ones)
    throw PluginError("plugin file '" + file.string() + "' is not in a trusted plugin folder");
  throw PluginError("plugin file '" + file.string() + "' is a link to '" + resolved(file).string() +
                    "', outside the trusted plugin folders (" + dirs_text(trusted_dirs()) + "); refusing to load it" +
                    how_to_allow("that file"));
}

fs::path PluginLoader::builtin_plugin_dir() {
  // The core library lives in <prefix>/lib; plugins in <prefix>/lib/granflow/plugins.
  // The same holds in the build tree.
  boost::system::error_code ec;
  auto here = dll::this_line_location(ec);
  if (ec) return {};
  return (fs::path(here.parent_path().string()) / "granflow" / "plugins").lexically_normal();
}

std::vector<fs::path> PluginLoader::search_dirs() const {
  std::vector<fs::path> d = scene_dirs_;
  for (auto& t : trusted_dirs()) d.push_back(std::move(t));
  return d;
}

std::string PluginLoader::file_name_for(const std::string& name) { return "granflow_" + name + ".so"; }

fs::path PluginLoader::find_file(const std::string& name) const {
  for (const auto& d : search_dirs()) {
    fs::path p = d / file_name_for(name);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
  }
  return {};
}

const PluginRecord& PluginLoader::load(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos || (name_or_path.size() > 3 && name_or_path.ends_with(".so"));
  if (is_path) return load_file(name_or_path);
  fs::path f = find_file(name_or_path);
  if (f.empty()) {
    std::string hint = did_you_mean(name_or_path, available());
    throw PluginError("plugin '" + name_or_path + "' not found: no file " + file_name_for(name_or_path) + " in " +
                      dirs_text(search_dirs()) + (hint.empty() ? "" : "; " + hint) +
                      " (add a folder with GRANFLOW_PLUGIN_PATH or --plugin-path DIR)");
  }
  check_trusted(f);
  return load_file(f);
}

const PluginRecord& PluginLoader::load_file(const fs::path& file) {
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(file, ec);
  if (ec) canon = file;
  for (const auto& r : loaded_)
    if (r.path == canon) return r;
  if (!fs::exists(canon, ec)) throw PluginError("plugin file '" + file.string() + "' does not exist");
  if (!fs::is_regular_file(canon, ec)) throw PluginError("plugin file '" + file.string() + "' is not a regular file");

  auto lib = std::make_shared<dll::shared_library>();
  boost::system::error_code lec;
  // Local symbols (no RTLD_GLOBAL): plugins cannot clash with each other's
  // symbols; resolve everything now so a missing symbol fails here, clearly.
  lib->load(dll::fs::path(canon.string()), dll::load_mode::rtld_local | dll::load_mode::rtld_now, lec);
  if (lec || !lib->is_loaded()) {
    throw PluginError("'" + file.string() + "' is not a loadable shared library (" + lec.message() +
                      "); a plugin is a .so built with granflow_add_plugin()");
  }
  if (!lib->has(GRANFLOW_PLUGIN_ENTRY_SYMBOL)) {
    throw PluginError("'" + file.string() + "' is a shared library but not a granflow plugin: it exports no '" +
                      std::string(GRANFLOW_PLUGIN_ENTRY_SYMBOL) + "' (declare one with GRANFLOW_PLUGIN(...))");
  }
  using Entry = const granflow_plugin_descriptor*();
  const granflow_plugin_descriptor* d = lib->get_alias<Entry>(GRANFLOW_PLUGIN_ENTRY_SYMBOL)();
  if (!d) throw PluginError("plugin '" + file.string() + "' returned no descriptor");
  if (d->api_version != kPluginApiVersion) {
    throw PluginError("plugin '" + file.string() + "' was built against plugin API version " +
                      std::to_string(d->api_version) + ", but this granflow (" + version_string() +
                      ") provides API version " + std::to_string(kPluginApiVersion) +
                      "; rebuild the plugin against this granflow");
  }
  if (std::string why = layout_mismatch(d->layout, d->layout_count); !why.empty()) {
    throw PluginError("plugin '" + file.string() +
                      "' was compiled against another layout of granflow's shared types (" + why +
                      "); rebuild the plugin against this granflow's headers with the same build options " +
                      "(GRANFLOW_NATIVE, compiler flags)");
  }
  PluginRecord rec;
  rec.name = d->name ? d->name : "";
  rec.version = d->version ? d->version : "";
  rec.api_version = d->api_version;
  rec.path = canon;
  for (const auto& r : loaded_)
    if (r.name == rec.name)
      throw PluginError("two plugins are both named '" + rec.name + "': " + r.path.string() + " and " + canon.string());
  Registrar reg(registry_, rec.name, lib);
  try {
    d->register_components(reg);
  } catch (...) {
    registry_.remove_plugin(rec.name);  // all or nothing
    throw;
  }
  rec.components = reg.added();
  loaded_.push_back(std::move(rec));
  return loaded_.back();
}

bool PluginLoader::load_for_component(const std::string& type) {
  fs::path f = find_file(type);
  if (f.empty()) return false;
  check_trusted(f);
  load_file(f);
  return registry_.find(type) != nullptr;
}

std::vector<std::string> PluginLoader::available() const {
  std::vector<std::string> names;
  for (const auto& d : search_dirs()) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
      std::string f = it->path().filename().string();
      if (f.starts_with("granflow_") && f.ends_with(".so")) {
        std::string n = f.substr(9, f.size() - 12);
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
      }
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> PluginLoader::load_all() {
  std::vector<std::string> failures;
  for (const auto& n : available()) {
    try {
      load(n);
    } catch (const std::exception& e) {
      failures.push_back(e.what());
    }
  }
  return failures;
}

}  // namespace granflow
