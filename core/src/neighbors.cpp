#include "granflow/neighbors.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace granflow {

void NeighborList::request(double skin) {
  if (!(skin > 0)) throw std::logic_error("neighbour skin must be > 0");
  skin_ = std::max(skin_, skin);
}

void NeighborList::request_relative(double fraction) {
  if (!(fraction > 0)) throw std::logic_error("neighbour skin fraction must be > 0");
  fraction_ = std::max(fraction_, fraction);
}

bool NeighborList::needs_rebuild(const ParticleArrays& p) const {
  if (x_at_build_.size() != p.size() || builds_ == 0) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const Vec3* x = p.position();
  for (std::size_t i = 0; i < p.size(); ++i)
    if ((x[i] - x_at_build_[i]).squaredNorm() > limit2) return true;
  return false;
}

namespace {

// The linked-cell grid over the particles' bounding box: cells at least as
// wide as the largest cut-off 2 r_max + skin, so the 27 surrounding cells hold
// every candidate; widened if particles are spread so thinly that the cell
// count would exceed a few per particle. Cells are numbered z, then y, then x.
struct CellGrid {
  Vec3 lo;
  double cell = 1;
  std::array<std::int64_t, 3> dims{1, 1, 1};

  CellGrid(const ParticleArrays& p, double skin) {
    const std::size_t n = p.size();
    const Vec3* x = p.position();
    lo = x[0];
    Vec3 hi = x[0];
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
      rmax = std::max(rmax, p.radius()[i]);
    }
    cell = 2 * rmax + std::max(skin, 0.0);
    if (!(cell > 0)) cell = 1;
    const Vec3 extent = hi - lo;
    auto count = [&](double c) {
      double total = 1;
      for (int d = 0; d < 3; ++d) total *= std::floor(extent[d] / c) + 1;
      return total;
    };
    while (count(cell) > 4.0 * static_cast<double>(n) + 64) cell *= 1.26;
    for (int d = 0; d < 3; ++d)
      dims[static_cast<std::size_t>(d)] = static_cast<std::int64_t>(std::floor(extent[d] / cell)) + 1;
  }
  std::int64_t count() const { return dims[0] * dims[1] * dims[2]; }
  std::int64_t coord(const Vec3& x, int d) const {
    auto c = static_cast<std::int64_t>((x[d] - lo[d]) / cell);
    return std::clamp<std::int64_t>(c, 0, dims[static_cast<std::size_t>(d)] - 1);
  }
  std::int64_t index(std::int64_t cx, std::int64_t cy, std::int64_t cz) const { return (cz * dims[1] + cy) * dims[0] + cx; }
  std::uint32_t cell_of(const Vec3& x) const {
    return static_cast<std::uint32_t>(index(coord(x, 0), coord(x, 1), coord(x, 2)));
  }
};

}  // namespace

std::vector<std::uint32_t> NeighborList::spatial_order(const ParticleArrays& p) const {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> order(n);
  if (n == 0) return order;
  const CellGrid grid(p, skin_);
  const Vec3* x = p.position();
  std::vector<std::uint32_t> key(n), start(static_cast<std::size_t>(grid.count()) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    key[i] = grid.cell_of(x[i]);
    ++start[key[i] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  for (std::size_t i = 0; i < n; ++i) order[start[key[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

void NeighborList::build(const ParticleArrays& p) {
  const std::size_t n = p.size();
  const Vec3* x = p.position();
  const double* r = p.radius();
  if (fraction_ > 0 && builds_ == 0) {
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, r[i]);
    if (rmax > 0) skin_ = std::max(skin_, fraction_ * 2 * rmax);
  }
  if (!(skin_ > 0)) {  // relative skin and no particles yet: nothing to list, size it later
    first_.clear();
    second_.clear();
    return;
  }
  first_.clear();
  second_.clear();
  x_at_build_.assign(x, x + n);
  ++builds_;
  if (n < 2) return;

  const CellGrid grid(p, skin_);
  const auto& dims = grid.dims;
  const std::int64_t ncell = grid.count();

  // Counting sort of particles into cells.
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  std::vector<std::uint32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = grid.cell_of(x[i]);
    cell_of[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::int64_t c = 0; c < ncell; ++c) cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t cx = grid.coord(x[i], 0), cy = grid.coord(x[i], 1), cz = grid.coord(x[i], 2);
    found.clear();
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      const std::int64_t z = cz + dz;
      if (z < 0 || z >= dims[2]) continue;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t y = cy + dy;
        if (y < 0 || y >= dims[1]) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t xx = cx + dx;
          if (xx < 0 || xx >= dims[0]) continue;
          const auto c = static_cast<std::size_t>(grid.index(xx, y, z));
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const std::uint32_t j = cell_items_[k];
            if (j <= i) continue;
            const double cut = r[i] + r[j] + skin_;
            if ((x[i] - x[j]).squaredNorm() < cut * cut) found.push_back(j);
          }
        }
      }
    }
    std::sort(found.begin(), found.end());  // fixed order within i
    for (std::uint32_t j : found) {
      first_.push_back(static_cast<std::uint32_t>(i));
      second_.push_back(j);
    }
  }
}

}  // namespace granflow
