// Neighbour search: linked cells build a Verlet list of candidate pairs with a
// skin. The cut-off is r_i + r_j + skin per pair, so a pair missing from the
// list was at least r_i + r_j + skin apart; the list is rebuilt before any
// two particles' displacements since the build can differ by more than the
// skin (every displacement within skin/2 of zero, or of their common centre:
// needs_rebuild), so no missing pair can touch. Exact for polydisperse radii.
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
  // The number of blocks (= threads) the list is cut into at each build.
  void set_blocks(int blocks) { blocks_wanted_ = blocks < 1 ? 1 : blocks; }
  int blocks_wanted() const { return blocks_wanted_; }

  // True when the displacements since the last build no longer fit in a
  // ball of radius skin/2 around zero or around their common centre (or the
  // particle count changed, or there has been no build).
  bool needs_rebuild(const ParticleArrays& p) const;
  // A stable order of the particles by cell (z, then y, then x), for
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
  // comes (the positions at the last build, the skin, the build count), and
  // their restore, which also cuts the blocks again for `particles` particles.
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  double skin_fraction() const { return fraction_; }
  void restore(double skin, double fraction, std::int64_t builds, std::vector<std::uint32_t> first,
               std::vector<std::uint32_t> second, std::vector<Vec3> positions_at_build, std::size_t particles);

 private:
  struct Grid;
  bool prepare(const ParticleArrays& p);
  void build_with_cells(const ParticleArrays& p, const Grid& grid, const std::vector<std::uint32_t>& cell_of);
  void cut_blocks(std::size_t n);

  double skin_ = 0, fraction_ = 0;
  int blocks_wanted_ = 1;
  std::vector<std::uint32_t> first_, second_;
  std::vector<Block> blocks_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::vector<std::vector<std::uint32_t>> local_first_, local_second_;  // per thread, reused
  std::int64_t builds_ = 0;
};

}  // namespace granflow
