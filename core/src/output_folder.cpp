#include "granflow/output_folder.hpp"

#include "granflow/component.hpp"

#include <fstream>

namespace granflow {

namespace fs = std::filesystem;

std::string output_name_problem(const std::string& name) {
  if (name.empty()) return "an empty file name";
  if (name == "." || name == "..") return "'" + name + "' is a folder, not a file name";
  if (name.find('/') != std::string::npos || name.find('\0') != std::string::npos)
    return "'" + name + "' is not a plain file name inside the output folder (no folders)";
  if (name == OutputFolder::kMarker) return "'" + name + "' is the run marker granflow keeps itself";
  return {};
}

std::string scene_output_problem(const fs::path& output, const fs::path& scene_file) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec).lexically_normal();
  const fs::path out = (output.is_absolute() ? output : cwd / output).lexically_normal();
  const fs::path scene_dir = fs::absolute(scene_file, ec).parent_path().lexically_normal();
  auto inside = [&](const fs::path& dir) {
    const fs::path rel = out.lexically_relative(dir);
    return !rel.empty() && *rel.begin() != ".." && rel != ".";
  };
  if (inside(cwd) || inside(scene_dir)) return {};
  return "the output folder '" + out.string() + "' is outside both the working directory (" + cwd.string() +
         ") and the scene's folder (" + scene_dir.string() +
         "); a scene writes only below one of them. To write there, pass --output DIR on the command line";
}

void OutputFolder::read_marker() {
  recorded_.clear();
  std::ifstream in(dir_ / kMarker);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#' && output_name_problem(line).empty()) recorded_.insert(line);
}

void OutputFolder::check_new_run() const {
  std::error_code ec;
  if (!fs::exists(dir_, ec)) return;
  if (!fs::is_directory(dir_, ec))
    throw InputError(where_, "output '" + dir_.string() + "' exists and is not a folder", "", "output");
  if (fs::is_empty(dir_, ec)) return;
  if (!overwrite_)
    throw InputError(where_,
                     "output folder '" + dir_.string() +
                         "' already holds files (an earlier run?); nothing was written. Choose another "
                         "`simulation: output:`, pass --output DIR, or allow it with --overwrite",
                     "", "output");
  if (!fs::is_regular_file(fs::symlink_status(dir_ / kMarker, ec)))
    throw InputError(where_,
                     "output folder '" + dir_.string() + "' holds files but no " + kMarker +
                         " marker, so no granflow run wrote them; overwrite replaces only an earlier run's files. "
                         "Nothing was written: choose another folder (or empty this one yourself)",
                     "", "output");
}

void OutputFolder::prepare_new_run() {
  check_new_run();
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw InputError(where_, "cannot create output folder '" + dir_.string() + "': " + ec.message(), "", "output");
  read_marker();
  // An earlier run's files go (only regular files it recorded: never a link,
  // never a file it did not write), so that none of them is mistaken for this run's.
  // What cannot go (not a regular file) stays recorded: a writer then fails
  // on it with its own message, and it is still never a link followed.
  std::set<std::string> left;
  for (const auto& name : recorded_) {
    const fs::path p = dir_ / name;
    if (fs::is_regular_file(fs::symlink_status(p, ec))) fs::remove(p, ec);
    if (fs::exists(fs::symlink_status(p, ec))) left.insert(name);
  }
  recorded_ = left;
  std::ofstream m(dir_ / kMarker, std::ios::trunc);
  m << "# granflow run folder: the files below were written by granflow; `overwrite` replaces only these\n";
  for (const auto& name : recorded_) m << name << "\n";
  if (!m) throw RunError("cannot write " + (dir_ / kMarker).string());
}

void OutputFolder::continue_run() {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(dir_ / kMarker, ec)))
    throw InputError(where_, "the folder '" + dir_.string() + "' has no " + kMarker +
                                 " marker, so it is not a granflow run folder; a restart continues only the files "
                                 "of the run that wrote the checkpoint (give its folder with --output DIR)");
  read_marker();
}

fs::path OutputFolder::claim(const std::string& name) {
  if (std::string why = output_name_problem(name); !why.empty())
    throw InputError(where_, "cannot write into the output folder: " + why);
  fs::path p = dir_ / name;
  std::error_code ec;
  const auto st = fs::symlink_status(p, ec);
  if (recorded_.count(name) && !fs::is_symlink(st)) return p;
  if (fs::exists(st) || fs::is_symlink(st))
    throw RunError("refusing to write '" + p.string() + "': the file exists and no granflow run wrote it (" +
                   (fs::is_symlink(st) ? "it is a link" : "it is not in the folder's " + std::string(kMarker)) +
                   "); move it away or choose another output folder");
  std::ofstream m(dir_ / kMarker, std::ios::app);
  m << name << "\n";
  m.close();
  if (!m) throw RunError("cannot record '" + name + "' in " + (dir_ / kMarker).string());
  recorded_.insert(name);
  return p;
}

fs::path RunSettings::output_file(const std::string& name) const {
  if (output) return output->claim(name);
  if (std::string why = output_name_problem(name); !why.empty()) throw InputError({}, "cannot write: " + why);
  return output_dir / name;
}

}  // namespace granflow
