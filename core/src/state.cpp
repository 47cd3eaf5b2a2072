#include "granflow/state.hpp"

#include "granflow/parallel.hpp"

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
  return {{reinterpret_cast<void**>(&pos_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&vel_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&omega_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&force_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&torque_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&radius_), sizeof(double)},
          {reinterpret_cast<void**>(&m_grav_), sizeof(double)},
          {reinterpret_cast<void**>(&m_coll_), sizeof(double)},
          {reinterpret_cast<void**>(&m_gas_), sizeof(double)},
          {reinterpret_cast<void**>(&inertia_), sizeof(double)},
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
    for (auto& f : fields()) std::memset(static_cast<unsigned char*>(*f.ptr) + f.elem * n_, 0, f.elem * (n - n_));
  }
  n_ = n;
}

namespace {
// out[k] = in[order[k]] for elements of a fixed size (a typed copy, not one
// memcpy call per element: the reorder runs at every neighbour rebuild).
template <class T>
void gather(void* base, std::vector<unsigned char>& tmp, const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  tmp.resize(n * sizeof(T));
  auto* src = reinterpret_cast<T*>(tmp.data());
  auto* dst = static_cast<T*>(base);
  std::memcpy(src, dst, n * sizeof(T));
  for (std::size_t k = 0; k < n; ++k) dst[k] = src[order[k]];
}
struct Triple {  // the bytes of a Vec3
  double v[3];
};
}  // namespace

void ParticleArrays::permute(const std::vector<std::uint32_t>& order, int threads) {
  if (order.size() != n_) throw std::logic_error("permute: order has the wrong size");
  auto fs = fields();
  for (const auto& f : fs)
    if (f.elem != sizeof(Triple) && f.elem != sizeof(std::uint64_t) && f.elem != sizeof(std::int32_t))
      throw std::logic_error("permute: unexpected field size");
  // One field per block: the fields are independent.
  const int nb = n_ >= 4096 ? static_cast<int>(fs.size()) : 1;
  parallel_blocks(nb, threads, [&](int b) {
    std::vector<unsigned char> tmp;
    const std::size_t lo = nb == 1 ? 0 : static_cast<std::size_t>(b), hi = nb == 1 ? fs.size() : lo + 1;
    for (std::size_t k = lo; k < hi; ++k) {
      const auto& f = fs[k];
      if (f.elem == sizeof(Triple))
        gather<Triple>(*f.ptr, tmp, order);
      else if (f.elem == sizeof(std::uint64_t))
        gather<std::uint64_t>(*f.ptr, tmp, order);  // doubles, ids: bits
      else
        gather<std::int32_t>(*f.ptr, tmp, order);
    }
  });
}

std::vector<std::size_t> ParticleArrays::page_offsets() const {
  auto fs = const_cast<ParticleArrays*>(this)->fields();
  std::vector<std::size_t> r;
  r.reserve(fs.size());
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
  if (!gas.force.empty()) gas.force.resize(particles.size(), Vec3::Zero());
  return i;
}

void State::reorder(const std::vector<std::uint32_t>& order, int threads) {
  const std::size_t n = particles.size();
  std::vector<std::uint32_t> old_to_new(n);
  for (std::size_t k = 0; k < n; ++k) old_to_new[order[k]] = static_cast<std::uint32_t>(k);
  particles.permute(order, threads);
  const std::size_t row = walls.size() * static_cast<std::size_t>(wall_history_width);
  const bool rows = row > 0 && wall_history.size() == n * row;
  if (wall_contacts.size() == n) {
    std::vector<std::uint64_t> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = wall_contacts[order[k]];
    if (rows) {
      // Only particles touching a wall have history: lift their rows out,
      // zero them, put them back at the new places (no second full-size
      // array: it was 4 MB of the reference bed's peak memory).
      std::vector<double> moved;
      std::vector<std::uint32_t> to;
      for (std::size_t k = 0; k < n; ++k)
        if (m[k]) {
          const double* src = wall_history.data() + order[k] * row;
          moved.insert(moved.end(), src, src + row);
          to.push_back(static_cast<std::uint32_t>(k));
        }
      for (std::size_t i = 0; i < n; ++i)
        if (wall_contacts[i]) std::fill_n(wall_history.data() + i * row, row, 0.0);
      for (std::size_t q = 0; q < to.size(); ++q)
        std::copy_n(moved.data() + q * row, row, wall_history.data() + to[q] * row);
    }
    wall_contacts.swap(m);
  } else if (rows) {  // no contact bits: move every row
    spare_wall_history_.resize(wall_history.size());
    for (std::size_t k = 0; k < n; ++k)
      std::copy_n(wall_history.data() + order[k] * row, row, spare_wall_history_.data() + k * row);
    wall_history.swap(spare_wall_history_);
  }
  contact_history.renumber(old_to_new);
  if (gas.force.size() == n) {  // the held gas forces follow their particles
    std::vector<Vec3> g(n);
    for (std::size_t k = 0; k < n; ++k) g[k] = gas.force[order[k]];
    gas.force.swap(g);
  }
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
    a.rest = lo;
    b.rest = hi;
    w.push_back(a);
    w.push_back(b);
  }
  return w;
}

// ---- contact history -----------------------------------------------------------

void ContactHistory::set_width(int w) {
  if (w < 0) throw std::logic_error("history width must be >= 0");
  width_ = w;
  values_.assign(first_.size() * static_cast<std::size_t>(w), 0.0);
  in_contact_.assign(first_.size(), 0);
}

void ContactHistory::renumber(const std::vector<std::uint32_t>& old_to_new) {
  for (std::size_t k = 0; k < first_.size(); ++k) {
    first_[k] = old_to_new[first_[k]];
    second_[k] = old_to_new[second_[k]];
  }
}

std::size_t ContactHistory::carry(const std::uint32_t* a, const std::uint32_t* b, std::size_t n, std::size_t particles,
                                  int threads) {
  const auto w = static_cast<std::size_t>(width_);
  // The usual case: the new list grouped by its first particle, the second
  // ascending within (the neighbour list's order). Then each held contact
  // finds its new slot by a binary search in its first particle's row: no
  // buckets, and the held slots (not all new pairs) are visited, in parallel
  // (each new slot is written by at most one old one).
  bool grouped = true;
  for (std::size_t k = 1; k < n && grouped; ++k) grouped = a[k - 1] < a[k] || (a[k - 1] == a[k] && b[k - 1] < b[k]);
  for (std::size_t k = 0; k < n && grouped; ++k) grouped = a[k] < b[k] && a[k] < particles;
  if (grouped) {
    row_start_.assign(particles + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++row_start_[a[k] + 1];
    for (std::size_t p = 1; p < row_start_.size(); ++p) row_start_[p] += row_start_[p - 1];
    std::vector<double>& values = spare_values_;
    std::vector<std::uint8_t>& flags = spare_flags_;
    values.assign(n * w, 0.0);
    flags.assign(n, 0);
    const std::size_t old_n = first_.size();
    const int nb = old_n >= 16384 ? threads : 1;
    std::vector<std::size_t> kept_in(static_cast<std::size_t>(nb), 0);
    parallel_blocks(nb, threads, [&](int blk) {
      const auto [k0, k1] = block_range(old_n, nb, blk);
      std::size_t kept = 0;
      for (std::size_t k = k0; k < k1; ++k) {
        if (!held(k)) continue;
        const std::uint32_t lo = std::min(first_[k], second_[k]), hi = std::max(first_[k], second_[k]);
        if (lo >= particles) continue;
        const std::uint32_t* row = b + row_start_[lo];
        const std::uint32_t* end = b + row_start_[lo + 1];
        const std::uint32_t* it = std::lower_bound(row, end, hi);
        if (it == end || *it != hi) continue;  // the pair is no longer a candidate
        const auto slot = static_cast<std::size_t>(it - b);
        std::copy_n(values_.data() + k * w, w, values.data() + slot * w);
        flags[slot] = in_contact_[k];
        ++kept;
      }
      kept_in[static_cast<std::size_t>(blk)] = kept;
    });
    return adopt(a, b, n, kept_in);
  }
  // Any order: bucket the held slots by their smaller particle.
  std::vector<std::uint32_t>& live = live_;
  live.clear();
  std::size_t buckets = particles;
  for (std::size_t k = 0; k < first_.size(); ++k)
    if (held(k)) {
      live.push_back(static_cast<std::uint32_t>(k));
      buckets = std::max<std::size_t>(buckets, std::min(first_[k], second_[k]) + 1u);
    }
  bucket_start_.assign(buckets + 1, 0);
  for (std::uint32_t k : live) ++bucket_start_[std::min(first_[k], second_[k]) + 1];
  for (std::size_t p = 1; p < bucket_start_.size(); ++p) bucket_start_[p] += bucket_start_[p - 1];
  bucket_items_.resize(live.size());
  {
    std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
    for (std::uint32_t k : live) bucket_items_[fill[std::min(first_[k], second_[k])]++] = k;
  }
  // (fresh buffers reuse the capacity of the last rebuild's: no page faults)
  std::vector<double>& values = spare_values_;
  std::vector<std::uint8_t>& flags = spare_flags_;
  values.resize(n * w);
  flags.resize(n);
  const int nb = n >= 16384 ? threads : 1;
  std::vector<std::size_t> kept_in(static_cast<std::size_t>(nb), 0);
  parallel_blocks(nb, threads, [&](int blk) {
    const auto [k0, k1] = block_range(n, nb, blk);
    std::size_t kept = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      double* to = values.data() + k * w;
      std::fill_n(to, w, 0.0);
      flags[k] = 0;
      const std::uint32_t lo = std::min(a[k], b[k]), hi = std::max(a[k], b[k]);
      if (lo + 1u >= bucket_start_.size()) continue;
      for (std::uint32_t q = bucket_start_[lo]; q < bucket_start_[lo + 1]; ++q) {
        const std::uint32_t old = bucket_items_[q];
        if (std::max(first_[old], second_[old]) != hi) continue;
        std::copy_n(values_.data() + old * w, w, to);
        flags[k] = in_contact_[old];
        ++kept;
        break;
      }
    }
    kept_in[static_cast<std::size_t>(blk)] = kept;
  });
  return adopt(a, b, n, kept_in);
}

// A slot holds a contact when its flag is set or its history is not zero.
bool ContactHistory::held(std::size_t k) const {
  if (in_contact_[k]) return true;
  const auto w = static_cast<std::size_t>(width_);
  for (std::size_t c = 0; c < w; ++c)
    if (values_[k * w + c] != 0) return true;
  return false;
}

// The new list and the values carry() put in the spare buffers become current.
std::size_t ContactHistory::adopt(const std::uint32_t* a, const std::uint32_t* b, std::size_t n,
                                  const std::vector<std::size_t>& kept_in) {
  first_.assign(a, a + n);
  second_.assign(b, b + n);
  values_.swap(spare_values_);
  in_contact_.swap(spare_flags_);
  std::size_t kept = 0;
  for (std::size_t c : kept_in) kept += c;
  return kept;
}

void ContactHistory::restore(int width, std::vector<std::uint32_t> first, std::vector<std::uint32_t> second,
                             std::vector<double> values, std::vector<std::uint8_t> in_contact) {
  const std::size_t n = first.size();
  if (width < 0 || second.size() != n || in_contact.size() != n || values.size() != n * static_cast<std::size_t>(width))
    throw std::logic_error("contact history restore: inconsistent array lengths");
  width_ = width;
  first_ = std::move(first);
  second_ = std::move(second);
  values_ = std::move(values);
  in_contact_ = std::move(in_contact);
}

// ---- grid --------------------------------------------------------------------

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
