#include "granflow/diagnostics.hpp"

#include <algorithm>
#include <stdexcept>

#include "granflow/units.hpp"

namespace granflow {

namespace {
bool plain_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}
}  // namespace

void Diagnostics::check_new(const std::string& source, const std::string& quantity, const std::string& unit) const {
  const std::string name = source + "." + quantity;
  if (closed_)
    throw std::logic_error("diagnostic '" + name +
                           "' declared after setup: writers have fixed their columns; declare it at setup");
  // Plain names: they become CSV column names and HDF5 dataset names.
  if (!plain_name(quantity))
    throw std::logic_error("diagnostic quantity '" + quantity + "' of '" + source +
                           "': use letters, digits and '_' only");
  try {
    parse_unit(unit);
  } catch (const std::invalid_argument& e) {
    throw std::logic_error("diagnostic '" + name + "': bad unit '" + unit + "': " + e.what());
  }
  if (find(name)) throw std::logic_error("diagnostic '" + name + "' declared twice");
  for (const auto& v : vectors_)
    if (v.name() == name) throw std::logic_error("diagnostic '" + name + "' declared twice");
}

Diagnostics::Handle Diagnostics::declare(const std::string& source, const std::string& quantity,
                                         const std::string& unit, const std::string& doc) {
  check_new(source, quantity, unit);
  DiagnosticSeries s;
  s.source = source;
  s.quantity = quantity;
  s.unit = unit;
  s.doc = doc;
  series_.push_back(std::move(s));
  return series_.size() - 1;
}

Diagnostics::Handle Diagnostics::declare_vector(const std::string& source, const std::string& quantity,
                                                const std::string& unit, std::size_t length, const std::string& doc,
                                                std::vector<double> coordinates) {
  check_new(source, quantity, unit);
  const std::string name = source + "." + quantity;
  if (length == 0) throw std::logic_error("vector diagnostic '" + name + "' needs at least one entry");
  if (!coordinates.empty() && coordinates.size() != length)
    throw std::logic_error("vector diagnostic '" + name + "': " + std::to_string(coordinates.size()) +
                           " coordinates for " + std::to_string(length) + " entries");
  DiagnosticVector v;
  v.source = source;
  v.quantity = quantity;
  v.unit = unit;
  v.doc = doc;
  v.coordinates = std::move(coordinates);
  v.values.assign(length, std::numeric_limits<double>::quiet_NaN());
  vectors_.push_back(std::move(v));
  return vectors_.size() - 1;
}

void Diagnostics::publish_vector(Handle h, double time, const std::vector<double>& values) {
  if (h >= vectors_.size())
    throw std::logic_error("publish_vector: no vector diagnostic with handle " + std::to_string(h));
  auto& v = vectors_[h];
  if (values.size() != v.values.size())
    throw std::logic_error("publish_vector: '" + v.name() + "' has " + std::to_string(v.values.size()) +
                           " entries, got " + std::to_string(values.size()));
  v.time = time;
  std::copy(values.begin(), values.end(), v.values.begin());
  v.count += 1;
}

void Diagnostics::publish(Handle h, double time, double value) {
  if (h >= series_.size()) throw std::logic_error("publish: no diagnostic with handle " + std::to_string(h));
  auto& s = series_[h];
  s.time = time;
  s.value = value;
  s.count += 1;
}

const DiagnosticSeries* Diagnostics::find(const std::string& name) const {
  for (const auto& s : series_)
    if (s.name() == name) return &s;
  return nullptr;
}

void Diagnostics::restore_vector(Handle h, double time, const std::vector<double>& values, std::int64_t count) {
  publish_vector(h, time, values);  // (its checks: the handle and the length)
  vectors_[h].count = count;
}

}  // namespace granflow
