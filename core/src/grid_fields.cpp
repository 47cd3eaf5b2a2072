// The gas fields on the grid (GridFields, granflow/gas.hpp).
#include "granflow/state.hpp"

#include <stdexcept>

namespace granflow {

int GridFields::add(const std::string& name, int components) {
  if (int f = find(name); f >= 0) {
    if (fields_[static_cast<std::size_t>(f)].components != components)
      throw std::logic_error("grid field '" + name + "' exists with another component count");
    return f;
  }
  fields_.push_back(
      {name, components, std::vector<double>(spec_.cell_count() * static_cast<std::size_t>(components), 0.0)});
  return static_cast<int>(fields_.size()) - 1;
}
int GridFields::find(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}
std::vector<std::string> GridFields::names() const {
  std::vector<std::string> n;
  for (const auto& f : fields_) n.push_back(f.name);
  return n;
}

}  // namespace granflow
