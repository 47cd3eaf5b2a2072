// Neighbour search: linked cells build a Verlet list of candidate pairs with a
// skin, rebuilt when any particle has moved more than half the skin since the
// last build. With the cut-off r_i + r_j + skin per pair the rule is exact for
// polydisperse radii: a pair missing from the list was at least r_i + r_j +
// skin apart, and neither particle has moved skin/2 since, so they do not touch.
//
// The list is a half list (each pair once, i < j in array order), grouped by
// i in ascending order, built in a fixed order (deterministic). The core keeps
// the contact history aligned with it: slot k of the history belongs to pair k.
#pragma once
#include <cstdint>
#include <vector>

#include "granflow/particles.hpp"

namespace granflow {

class NeighborList {
 public:
  // Enables the list with a skin; a larger request wins (several contact laws).
  void request(double skin);
  // Enables the list with a skin of `fraction` times the largest particle
  // diameter, fixed at the first build (when the particles exist).
  void request_relative(double fraction);
  bool enabled() const { return skin_ > 0 || fraction_ > 0; }
  double skin() const { return skin_; }

  // True when some particle has moved more than skin/2 since the last build
  // (or the particle count changed, or there has been no build).
  bool needs_rebuild(const ParticleArrays& p) const;
  // A stable order of the particles by cell (z, then y, then x), for
  // reordering them so that neighbours are close in memory.
  std::vector<std::uint32_t> spatial_order(const ParticleArrays& p) const;
  // Builds the candidate list with linked cells.
  void build(const ParticleArrays& p);

  std::size_t size() const { return first_.size(); }
  const std::uint32_t* first() const { return first_.data(); }
  const std::uint32_t* second() const { return second_.data(); }
  std::int64_t builds() const { return builds_; }

 private:
  double skin_ = 0, fraction_ = 0;
  std::vector<std::uint32_t> first_, second_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint32_t> cell_start_, cell_items_;
  std::int64_t builds_ = 0;
};

}  // namespace granflow
