// Neighbour search: linked cells build a Verlet list of candidate pairs with a
// skin. Each particle has a half-skin h_i (skin/2 unless it moves fast, see
// below); the cut-off is r_i + r_j + h_i + h_j per pair, so a pair missing
// from the list was at least that far apart. The list is rebuilt before any
// particle's displacement since the build, measured from zero or from the
// slow particles' common centre, exceeds its h_i (needs_rebuild): then
// |x_ij| >= r_i + r_j + h_i + h_j - |dx_i - u| - |dx_j - u| > r_i + r_j, and
// no missing pair can touch. Exact for polydisperse radii. When only a few
// particles left their skins (one the floor kicked, a rattler under the
// bed), the list is kept as long as none of them touches a particle it is
// not listed with: checked at every step against the build's cells.
//
// Adaptive skins: with growth g > 1 and a lifetime T, a particle whose speed
// relative to the mean velocity is w_i gets h_i = min(w_i T, g skin/2) when
// w_i T is at least twice skin/2 (the particles of a dilute granular gas
// above a dense bed, which would use up a fixed skin in a few steps), skin/2
// otherwise. Such "fast" particles search a wider neighbourhood of cells
// at the build; the dense bed keeps its narrow skin and few candidates.
//
// The list is a half list (each pair once, i < j in array order), grouped by
// i in ascending order and j ascending within i, built in a fixed order
// (deterministic). The core keeps the contact history aligned with it: slot k
// of the history belongs to pair k.
//
// Threads: the list is cut into blocks (one per thread) at particle
// boundaries. Block b owns the particles [particle_begin, particle_end) and the
// pairs whose first particle it owns; a pair whose second particle lies beyond
// particle_end crosses into a later block (few, when particles are sorted by
// cell). A contact loop adds forces to the particles its block owns and
// defers the rest: no atomics, and a fixed order of summation.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "granflow/particles.hpp"

namespace granflow {

class NeighborList {
 public:
  struct Block {
    std::size_t pair_begin = 0, pair_end = 0;
    std::uint32_t particle_begin = 0, particle_end = 0;
  };

  // Enables the list with a skin; a larger request wins (several contact laws).
  void request(double skin);
  // Enables the list with a skin of `fraction` times the largest particle
  // diameter, fixed at the first build (when the particles exist).
  void request_relative(double fraction);
  bool enabled() const { return skin_ > 0 || fraction_ > 0; }
  double skin() const { return skin_; }
  // Adaptive skins (above): a fast particle's half-skin may grow to `factor`
  // times skin/2 (a larger request wins; 1, the default, keeps every skin
  // fixed), sized to last `seconds` at its speed (0: fixed skins).
  void allow_growth(double factor);
  double growth() const { return growth_; }
  void set_lifetime(double seconds) { lifetime_ = seconds; }
  double lifetime() const { return lifetime_; }
  // Each particle's half-skin at the last build, and how many were fast.
  const std::vector<double>& half_skins() const { return half_skin_; }
  std::size_t fast_particles() const { return fast_list_.size(); }
  // The number of blocks (= threads) the list is cut into at each build.
  void set_blocks(int blocks) { blocks_wanted_ = blocks < 1 ? 1 : blocks; }
  int blocks_wanted() const { return blocks_wanted_; }

  // True when a pair missing from the list may touch: the displacements
  // since the last build no longer fit in each particle's half-skin around
  // zero or around their common centre, and more than a few particles left
  // theirs or one of those touches a particle it is not listed with (or the
  // particle count changed, or there has been no build).
  bool needs_rebuild(const ParticleArrays& p) const;
  // How many particles may be out of their skins while the list is kept
  // (each checked at every step); 0: rebuild as soon as one is out. The
  // smallest request wins (several contact laws).
  // With no request, kDefaultMaxOutOfSkin, or an eighth of the particles
  // when that is fewer: in a scene of a few dozen particles, checking most
  // of them against each other at every step cost more than the builds it
  // saved (a 64-particle box: 1.8x slower with 64 than with 8 or fewer,
  // docs/performance.md), while no scene of 512 or more changes.
  static constexpr std::size_t kDefaultMaxOutOfSkin = 64;
  void limit_out_of_skin(std::size_t count) { max_out_ = std::min(max_out_, count); }
  std::size_t max_out_of_skin(std::size_t particles) const {
    return max_out_ == kNoRequest ? std::min(kDefaultMaxOutOfSkin, particles / 8) : max_out_;
  }
  // Steps at which some particles were out of their skins and the list was
  // kept because none of them touched an unlisted particle.
  std::int64_t kept_by_check() const { return kept_; }
  // A stable order of the particles by cell (cells numbered with the axis of
  // most cells outermost, of fewest innermost: neighbors.cpp, Grid), for
  // reordering them so that neighbours are close in memory.
  std::vector<std::uint32_t> spatial_order(const ParticleArrays& p) const;
  // Builds the candidate list with linked cells.
  void build(const ParticleArrays& p);
  // Sorts the particles by cell first: calls permute(order) (which must
  // reorder the particles: entry k becomes old entry order[k]), then builds,
  // reusing the cell of each particle.
  void sort_and_build(ParticleArrays& p, const std::function<void(const std::vector<std::uint32_t>&)>& permute);

  std::size_t size() const { return first_.size(); }
  const std::uint32_t* first() const { return first_.data(); }
  const std::uint32_t* second() const { return second_.data(); }
  const std::vector<Block>& blocks() const { return blocks_; }
  std::int64_t builds() const { return builds_; }

 public:
  // Checkpoints: the pairs and everything that decides when the next rebuild
  // comes (the positions and half-skins at the last build, the skin, the
  // build count), and their restore, which also cuts the blocks again for
  // `particles` particles. No half-skins (a checkpoint from before adaptive
  // skins): skin/2 for every particle, as they were built.
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  double skin_fraction() const { return fraction_; }
  void restore(double skin, double fraction, std::int64_t builds, std::vector<std::uint32_t> first,
               std::vector<std::uint32_t> second, std::vector<Vec3> positions_at_build, std::vector<double> half_skins,
               std::size_t particles);

 private:
  struct Grid;
  bool prepare(const ParticleArrays& p);
  void build_with_cells(const ParticleArrays& p, const Grid& grid, const std::vector<std::uint32_t>& cell_of);
  void assign_half_skins(const ParticleArrays& p);
  void add_fast_pairs(const ParticleArrays& p, const Grid& grid, bool sorted);
  void cut_blocks(std::size_t n);
  bool unlisted_contact(const ParticleArrays& p, const Vec3& u) const;
  bool listed(std::uint32_t i, std::uint32_t j) const;

  double skin_ = 0, fraction_ = 0, growth_ = 1, lifetime_ = 0;
  std::vector<double> half_skin_;
  std::vector<std::uint8_t> fast_;
  std::vector<std::uint32_t> fast_list_;
  int blocks_wanted_ = 1;
  std::vector<std::uint32_t> first_, second_;
  std::vector<Block> blocks_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::vector<std::vector<std::uint32_t>> local_first_, local_second_;  // per thread, reused
  std::int64_t builds_ = 0;
  // The positions at the last build sorted into cells, made the first time a
  // particle is out of its skin (after a build or a restore): where the
  // check of those particles looks for the others near them.
  struct BuildCells {
    bool ready = false;
    Vec3 lo = Vec3::Zero();
    double cell = 1, reach = 0;  // reach: the largest r_j + h_j
    std::array<std::int64_t, 3> dims{1, 1, 1};
    std::vector<std::uint32_t> start, items, out;
    std::vector<std::vector<std::uint32_t>> out_blocks;  // the scan for those out, a block per thread
  };
  // (not the default itself: a request above it must count)
  static constexpr std::size_t kNoRequest = SIZE_MAX;
  std::size_t max_out_ = kNoRequest;
  mutable BuildCells check_;
  mutable std::int64_t kept_ = 0;
};

}  // namespace granflow
