#include "granflow/user_config.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cstdlib>

#include "granflow/yaml_tree.hpp"

namespace granflow {

namespace fs = std::filesystem;

fs::path user_config_file() {
  if (const char* f = std::getenv("GRANFLOW_CONFIG"); f && *f) return f;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return fs::path(x) / "granflow" / "config.yaml";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".config" / "granflow" / "config.yaml";
  return {};
}

const ParamSchema& user_config_schema() {
  static const ParamSchema s = [] {
    ParamSchema p("The user's settings (not a scene's): trusted plugin folders and resource limits.");
    p.list("plugin_paths", ParamType::String)
        .describe("trusted plugin folders, relative to this file; `~/` is the home folder");
    p.number("memory_limit")
        .default_number(0)
        .at_least(0)
        .describe("bytes of memory a scene may plan to use (0: the machine's physical memory)");
    p.number("disk_reserve")
        .default_number(0)
        .at_least(0)
        .describe("bytes a run must leave free on the disk of its output folder");
    return p;
  }();
  return s;
}

UserConfig load_user_config() {
  UserConfig c;
  const fs::path f = user_config_file();
  std::error_code ec;
  if (f.empty() || !fs::exists(f, ec)) return c;
  c.file = f;
  YNode root = parse_yaml_file(f);
  Parameters p = validate_parameters(user_config_schema(), root, {"the user config file " + f.string(), ""});
  if (p.has("plugin_paths")) {
    for (const auto& s : p.strings("plugin_paths")) {
      fs::path d = s;
      if (s.starts_with("~/"))
        if (const char* h = std::getenv("HOME")) d = fs::path(h) / s.substr(2);
      if (d.is_relative()) d = f.parent_path() / d;
      c.plugin_paths.push_back(d.lexically_normal());
    }
  }
  c.memory_limit = p.number("memory_limit");
  c.disk_reserve = p.number("disk_reserve");
  return c;
}

double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

double free_disk_bytes(const fs::path& dir) {
  std::error_code ec;
  fs::path d = fs::absolute(dir, ec);
  while (!d.empty() && !fs::exists(d, ec)) {
    if (d == d.parent_path()) break;
    d = d.parent_path();
  }
  struct statvfs v {};
  if (::statvfs(d.c_str(), &v) != 0) return 0;
  return static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
}

}  // namespace granflow
