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
  // Every pass below is split over the particles (or slots): a rebuild runs
  // this, and with them serial it was a tenth of a shaken bed's rebuild time
  // on 2 threads (docs/performance.md). Each writes disjoint places: the same
  // result at every thread count.
  const std::size_t n = particles.size();
  std::vector<std::uint32_t> old_to_new(n);
  parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) old_to_new[order[k]] = static_cast<std::uint32_t>(k);
  });
  particles.permute(order, threads);
  const std::size_t row = walls.size() * static_cast<std::size_t>(wall_history_width);
  const bool rows = row > 0 && wall_history.size() == n * row;
  const int nb = n >= 1024 ? std::max(threads, 1) : 1;
  if (wall_contacts.size() == n) {
    std::vector<std::uint64_t> m(n);
    // The new bits, and how many particles touching a wall each block holds.
    std::vector<std::size_t> at(static_cast<std::size_t>(nb) + 1, 0);
    parallel_blocks(nb, threads, [&](int b) {
      const auto [lo, hi] = block_range(n, nb, b);
      std::size_t c = 0;
      for (std::size_t k = lo; k < hi; ++k) c += (m[k] = wall_contacts[order[k]]) != 0;
      at[static_cast<std::size_t>(b) + 1] = c;
    });
    if (rows) {
      // Only particles touching a wall have history: lift their rows out (in
      // their new order), zero them, put them back at the new places (no
      // second full-size array: it was 4 MB of the reference bed's peak
      // memory).
      for (std::size_t b = 0; b < static_cast<std::size_t>(nb); ++b) at[b + 1] += at[b];
      std::vector<double>& moved = spare_wall_history_;
      moved.resize(at.back() * row);
      auto each_touching = [&](int b, auto&& f) {  // f(new index, its place in `moved`)
        const auto [lo, hi] = block_range(n, nb, b);
        std::size_t q = at[static_cast<std::size_t>(b)];
        for (std::size_t k = lo; k < hi; ++k)
          if (m[k]) f(k, q++);
      };
      parallel_blocks(nb, threads, [&](int b) {
        each_touching(b, [&](std::size_t k, std::size_t q) {
          std::copy_n(wall_history.data() + order[k] * row, row, moved.data() + q * row);
        });
      });
      parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i)
          if (wall_contacts[i]) std::fill_n(wall_history.data() + i * row, row, 0.0);
      });
      parallel_blocks(nb, threads, [&](int b) {
        each_touching(b, [&](std::size_t k, std::size_t q) {
          std::copy_n(moved.data() + q * row, row, wall_history.data() + k * row);
        });
      });
    }
    wall_contacts.swap(m);
  } else if (rows) {  // no contact bits: move every row
    spare_wall_history_.resize(wall_history.size());
    parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t k = lo; k < hi; ++k)
        std::copy_n(wall_history.data() + order[k] * row, row, spare_wall_history_.data() + k * row);
    });
    wall_history.swap(spare_wall_history_);
  }
  contact_history.renumber(old_to_new, threads);
  if (gas.force.size() == n) {  // the held gas forces follow their particles
    std::vector<Vec3> g(n);
    parallel_gather(gas.force.data(), order.data(), n, g.data(), threads);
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

}  // namespace granflow
