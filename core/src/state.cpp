#include "granflow/state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace granflow {

int SpeciesTable::add(Species s) {
  if (find(s.name) >= 0) throw std::logic_error("species '" + s.name + "' added twice");
  species_.push_back(std::move(s));
  return size() - 1;
}
int SpeciesTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < species_.size(); ++i)
    if (species_[i].name == name) return static_cast<int>(i);
  return -1;
}
std::vector<std::string> SpeciesTable::names() const {
  std::vector<std::string> n;
  for (const auto& s : species_) n.push_back(s.name);
  return n;
}

int SpeciesTable::require(const Parameters& p, const std::string& param) const {
  return require(p, param, p.string(param));
}

int SpeciesTable::require(const Parameters& p, const std::string& param, const std::string& name) const {
  const int s = find(name);
  if (s >= 0) return s;
  std::string hint = did_you_mean(name, names());
  throw p.error(param, "unknown species '" + name + "'" + (hint.empty() ? "" : "; " + hint) + " (species: " +
                           (species_.empty() ? std::string("none defined under `species:`") : join(names())) + ")");
}

// ---- particle arrays ---------------------------------------------------------

ParticleArrays::ParticleArrays() = default;
ParticleArrays::~ParticleArrays() { std::free(pool_); }

std::vector<ParticleArrays::Field> ParticleArrays::fields() {
  return {{reinterpret_cast<void**>(&pos_), sizeof(Vec3)},     {reinterpret_cast<void**>(&vel_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&omega_), sizeof(Vec3)},   {reinterpret_cast<void**>(&force_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&torque_), sizeof(Vec3)},  {reinterpret_cast<void**>(&radius_), sizeof(double)},
          {reinterpret_cast<void**>(&m_grav_), sizeof(double)}, {reinterpret_cast<void**>(&m_coll_), sizeof(double)},
          {reinterpret_cast<void**>(&m_gas_), sizeof(double)},  {reinterpret_cast<void**>(&inertia_), sizeof(double)},
          {reinterpret_cast<void**>(&species_), sizeof(std::int32_t)},
          {reinterpret_cast<void**>(&id_), sizeof(std::int64_t)}};
}

namespace {
constexpr std::size_t kLine = 64, kPage = 4096;
std::size_t round_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }
}  // namespace

void ParticleArrays::reallocate(std::size_t cap) {
  auto fs = fields();
  // Each array starts on a cache line, then is shifted so that array k begins
  // k cache lines further into the page than a page-aligned start would be.
  std::vector<std::size_t> offsets;
  std::size_t off = 0;
  for (std::size_t k = 0; k < fs.size(); ++k) {
    std::size_t want = (k * kLine * 5) % kPage;  // 5 lines apart: distinct L1 sets for 12 streams
    std::size_t cur = off % kPage;
    off += (want + kPage - cur) % kPage;
    offsets.push_back(off);
    off += round_up(fs[k].elem * std::max<std::size_t>(cap, 1), kLine);
  }
  auto* fresh = static_cast<unsigned char*>(std::aligned_alloc(kPage, round_up(off, kPage)));
  if (!fresh) throw std::bad_alloc();
  std::memset(fresh, 0, round_up(off, kPage));
  for (std::size_t k = 0; k < fs.size(); ++k) {
    void* dst = fresh + offsets[k];
    if (*fs[k].ptr && n_) std::memcpy(dst, *fs[k].ptr, fs[k].elem * n_);
    *fs[k].ptr = dst;
  }
  std::free(pool_);
  pool_ = fresh;
  capacity_ = cap;
}

void ParticleArrays::reserve(std::size_t n) {
  if (n > capacity_ || !pool_) reallocate(std::max(n, capacity_));
}

void ParticleArrays::resize(std::size_t n) {
  if (n > capacity_ || !pool_) reallocate(std::max(n, capacity_ + capacity_ / 2));
  if (n > n_) {
    for (auto& f : fields())
      std::memset(static_cast<unsigned char*>(*f.ptr) + f.elem * n_, 0, f.elem * (n - n_));
  }
  n_ = n;
}

void ParticleArrays::permute(const std::vector<std::uint32_t>& order) {
  if (order.size() != n_) throw std::logic_error("permute: order has the wrong size");
  std::vector<unsigned char> tmp;
  for (auto& f : fields()) {
    auto* base = static_cast<unsigned char*>(*f.ptr);
    tmp.assign(base, base + f.elem * n_);
    for (std::size_t k = 0; k < n_; ++k) std::memcpy(base + k * f.elem, tmp.data() + order[k] * f.elem, f.elem);
  }
}

std::vector<std::size_t> ParticleArrays::page_offsets() const {
  auto fs = const_cast<ParticleArrays*>(this)->fields();
  std::vector<std::size_t> r;
  for (auto& f : fs) r.push_back(reinterpret_cast<std::uintptr_t>(*f.ptr) % kPage);
  return r;
}

// ---- state -------------------------------------------------------------------

std::size_t State::add_particle(int s, double radius, const Vec3& x, const Vec3& v, const Vec3& w) {
  if (s < 0 || s >= species.size()) throw std::logic_error("add_particle: species index out of range");
  const std::size_t i = particles.size();
  particles.resize(i + 1);
  const double volume = 4.0 / 3.0 * M_PI * radius * radius * radius;
  const Species& sp = species[s];
  particles.position()[i] = x;
  particles.velocity()[i] = v;
  particles.angular_velocity()[i] = w;
  particles.radius()[i] = radius;
  particles.species()[i] = s;
  particles.id()[i] = next_id++;
  particles.mass_gravity()[i] = sp.density_gravity * volume;
  particles.mass_collision()[i] = sp.density_collision * volume;
  particles.mass_gas()[i] = sp.density_gas * volume;
  // Solid sphere: I = 2/5 m r^2, with the mass collisions see.
  particles.inertia()[i] = 0.4 * particles.mass_collision()[i] * radius * radius;
  return i;
}

void State::reorder(const std::vector<std::uint32_t>& order) {
  const std::size_t n = particles.size();
  std::vector<std::uint32_t> old_to_new(n);
  for (std::size_t k = 0; k < n; ++k) old_to_new[order[k]] = static_cast<std::uint32_t>(k);
  particles.permute(order);
  if (!walls.empty() && wall_history.size() == n * walls.size() * static_cast<std::size_t>(wall_history_width)) {
    const std::size_t row = walls.size() * static_cast<std::size_t>(wall_history_width);
    std::vector<double> h(wall_history.size());
    for (std::size_t k = 0; k < n; ++k)
      std::copy_n(wall_history.begin() + static_cast<std::ptrdiff_t>(order[k] * row), row, h.begin() + static_cast<std::ptrdiff_t>(k * row));
    wall_history.swap(h);
  }
  if (wall_contacts.size() == n) {
    std::vector<std::uint64_t> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = wall_contacts[order[k]];
    wall_contacts.swap(m);
  }
  contact_history.renumber(old_to_new);
}

std::vector<Wall> box_walls(const Vec3& lo, const Vec3& hi) {
  std::vector<Wall> w;
  const char* axis = "xyz";
  for (int d = 0; d < 3; ++d) {
    Wall a, b;
    a.name = std::string(1, axis[d]) + "_lo";
    b.name = std::string(1, axis[d]) + "_hi";
    a.point = lo;
    b.point = hi;
    a.normal = Vec3::Unit(d);
    b.normal = -Vec3::Unit(d);
    w.push_back(a);
    w.push_back(b);
  }
  return w;
}

// ---- contact history -----------------------------------------------------------

ContactHistory::Key ContactHistory::make_key(std::int64_t a, std::int64_t b) {
  // Smaller id in the high half: a list ordered by (i, j), i < j, with ids in
  // index order gives ascending keys, which remap() merges in linear time.
  auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | (hi & 0xffffffffu);
}

void ContactHistory::set_width(int w) {
  if (w < 0) throw std::logic_error("history width must be >= 0");
  width_ = w;
  values_.assign(keys_.size() * static_cast<std::size_t>(w), 0.0);
}

void ContactHistory::renumber(const std::vector<std::uint32_t>& old_to_new) {
  const std::size_t w = static_cast<std::size_t>(width_);
  std::vector<Key> keys(keys_.size());
  for (std::size_t k = 0; k < keys_.size(); ++k)
    keys[k] = make_key(old_to_new[keys_[k] >> 32], old_to_new[keys_[k] & 0xffffffffu]);
  std::vector<std::size_t> idx(keys.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<double> values(values_.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    keys_[k] = keys[idx[k]];
    std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(idx[k] * w), w, values.begin() + static_cast<std::ptrdiff_t>(k * w));
  }
  values_.swap(values);
}

std::size_t ContactHistory::remap(const std::vector<Key>& new_keys) {
  const std::size_t w = static_cast<std::size_t>(width_);
  std::vector<double> fresh(new_keys.size() * w, 0.0);
  std::size_t kept = 0;
  auto copy = [&](std::size_t from, std::size_t to) {
    std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(from * w), w, fresh.begin() + static_cast<std::ptrdiff_t>(to * w));
    ++kept;
  };
  if (std::is_sorted(keys_.begin(), keys_.end()) && std::is_sorted(new_keys.begin(), new_keys.end())) {
    // The usual case: both lists ascending, one merge pass.
    std::size_t a = 0;
    for (std::size_t b = 0; b < new_keys.size(); ++b) {
      while (a < keys_.size() && keys_[a] < new_keys[b]) ++a;
      if (a < keys_.size() && keys_[a] == new_keys[b]) copy(a, b);
    }
  } else {
    std::unordered_map<Key, std::size_t> old_slot;
    old_slot.reserve(keys_.size());
    for (std::size_t i = 0; i < keys_.size(); ++i) old_slot.emplace(keys_[i], i);
    for (std::size_t i = 0; i < new_keys.size(); ++i)
      if (auto it = old_slot.find(new_keys[i]); it != old_slot.end()) copy(it->second, i);
  }
  keys_ = new_keys;
  values_.swap(fresh);
  return kept;
}

// ---- grid --------------------------------------------------------------------

int GridFields::add(const std::string& name, int components) {
  if (int f = find(name); f >= 0) {
    if (fields_[static_cast<std::size_t>(f)].components != components)
      throw std::logic_error("grid field '" + name + "' exists with another component count");
    return f;
  }
  fields_.push_back({name, components, std::vector<double>(spec_.cell_count() * static_cast<std::size_t>(components), 0.0)});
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
