// Helpers shared by the tests: temporary folders, files, scenario builds,
// and running the granflow executable as a user would.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "granflow/plugin_loader.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"

namespace gftest {

// printf into a string: scene text with numbers written to full precision (%.17g).
inline std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
inline std::string fmt(const char* f, ...) {
  char buf[8192];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

namespace fs = std::filesystem;

inline fs::path source_dir() { return GRANFLOW_SOURCE_DIR; }
inline fs::path test_plugin_dir() { return GRANFLOW_TEST_PLUGIN_DIR; }

// A fresh folder under the system temp folder, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("granflow-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  fs::path path_;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The calls column of a timing table's row (instance, stage), or -1; with
// `type`, only a row of that component type counts.
inline long long calls_in(const std::string& table, const std::string& instance, const std::string& stage,
                          const std::string& type = {}) {
  std::istringstream in(table);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string a, t, st;
    long long n = -1;
    if (w >> a >> t >> st >> n && a == instance && st == stage && (type.empty() || t == type)) return n;
  }
  return -1;
}

// A simulation built from scenario text through the whole path a user takes
// (plugins found by name, every block validated). Test plugins are on the path.
// The cells of a CSV file, row by row (quoted cells unquoted; a quote
// inside a quoted cell is not needed by what the tests read).
inline std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
  std::ifstream f(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> cells;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.push_back(cur), cur.clear();
      else
        cur += c;
    }
    cells.push_back(cur);
    rows.push_back(cells);
  }
  return rows;
}

struct Built {
  granflow::Registry registry;
  std::unique_ptr<granflow::PluginLoader> loader;
  std::unique_ptr<granflow::Simulation> sim;
};
inline std::unique_ptr<Built> build(const std::string& yaml, const fs::path& dir = fs::temp_directory_path()) {
  auto b = std::make_unique<Built>();
  b->loader = std::make_unique<granflow::PluginLoader>(b->registry);
  b->loader->add_search_dir(test_plugin_dir());
  granflow::Scenario sc = granflow::load_scenario_text(yaml, "test.yaml", dir);
  granflow::ResolvedScenario r = granflow::resolve_scenario(sc, b->registry, *b->loader);
  b->sim = std::make_unique<granflow::Simulation>(sc, std::move(r));
  return b;
}

struct CliResult {
  int status = -1;  // exit code, or 128+signal
  std::string out, err;
};

// Runs the granflow executable with arguments (shell-quoted by the caller),
// with GRANFLOW_PLUGIN_PATH set to `plugin_path`, or unset when it is empty.
inline CliResult run_cli(const std::string& args, const fs::path& cwd = {}, const fs::path& plugin_path = {}) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out", err = tmp.path() / "err";
  std::string cmd;
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && ";
  cmd += plugin_path.empty() ? std::string("env -u GRANFLOW_PLUGIN_PATH ")
                             : "env GRANFLOW_PLUGIN_PATH='" + plugin_path.string() + "' ";
  // The user's own config file stays out of the tests; a test that wants
  // one names it in GRANFLOW_TEST_CONFIG.
  cmd += "GRANFLOW_CONFIG=\"${GRANFLOW_TEST_CONFIG:-/nonexistent/granflow-config.yaml}\" ";
  cmd += std::string("'") + GRANFLOW_EXE + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  int raw = std::system(cmd.c_str());
  CliResult r;
  if (WIFEXITED(raw))
    r.status = WEXITSTATUS(raw);
  else if (WIFSIGNALED(raw))
    r.status = 128 + WTERMSIG(raw);
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace gftest
