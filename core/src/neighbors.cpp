#include "granflow/neighbors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "granflow/parallel.hpp"

namespace granflow {

void NeighborList::request(double skin) {
  if (!(skin > 0)) throw std::logic_error("neighbour skin must be > 0");
  skin_ = std::max(skin_, skin);
}

void NeighborList::request_relative(double fraction) {
  if (!(fraction > 0)) throw std::logic_error("neighbour skin fraction must be > 0");
  fraction_ = std::max(fraction_, fraction);
}

void NeighborList::allow_growth(double factor) {
  if (!(factor >= 1)) throw std::logic_error("neighbour skin growth must be >= 1");
  growth_ = std::max(growth_, factor);
}

// The linked-cell grid over the particles' bounding box: cells at least as
// wide as the largest cut-off 2 r_max + skin, so the 27 surrounding cells hold
// every candidate; widened if particles are spread so thinly that the cell
// count would exceed a few per particle. Cells are numbered with the axis of
// most cells outermost and the one of fewest innermost (ties: x before y
// before z), so that neighbouring cells, and the particles sorted by cell,
// lie as close in memory as the box allows: a bed long in x had its rows in
// z a whole x-y layer apart (a few MB at a million particles, past the
// caches), now a y-z slab.
struct NeighborList::Grid {
  Vec3 lo;
  double cell = 1;
  std::array<std::int64_t, 3> dims{1, 1, 1};
  std::array<std::int64_t, 3> stride{1, 1, 1};  // index = sum of c_d stride_d

  // A grid kept by its box and cell (the check's copy of the build's).
  Grid(const Vec3& box_lo, double width, const std::array<std::int64_t, 3>& counts)
      : lo(box_lo), cell(width), dims(counts) {
    set_strides();
  }
  Grid(const ParticleArrays& p, double skin) : Grid(p.position(), p.radius(), p.size(), skin) {}
  Grid(const Vec3* x, const double* radius, std::size_t n, double skin) {
    lo = n ? x[0] : Vec3::Zero();
    Vec3 hi = lo;
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
      rmax = std::max(rmax, radius[i]);
    }
    cell = 2 * rmax + std::max(skin, 0.0);
    if (!(cell > 0) || !std::isfinite(cell)) cell = 1;
    // A position that is not finite (a blown-up run), or positions further
    // apart than a double holds, make that axis one cell wide: all pairs
    // along it are candidates, and no extent of inf or NaN is cast to a count.
    Vec3 extent = hi - lo;
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(extent[d])) extent[d] = 0;
    auto count = [&](double c) {
      double total = 1;
      for (int d = 0; d < 3; ++d) total *= std::floor(extent[d] / c) + 1;
      return total;
    };
    while (count(cell) > 4.0 * static_cast<double>(n) + 64) cell *= 1.26;
    for (int d = 0; d < 3; ++d)
      dims[static_cast<std::size_t>(d)] = static_cast<std::int64_t>(std::floor(extent[d] / cell)) + 1;
    set_strides();
  }
  // The numbering from dims alone (a grid rebuilt from its dims numbers its
  // cells the same way).
  void set_strides() {
    std::array<std::size_t, 3> axis{0, 1, 2};  // innermost first
    std::stable_sort(axis.begin(), axis.end(), [&](std::size_t a, std::size_t b) { return dims[a] < dims[b]; });
    std::int64_t s = 1;
    for (std::size_t a : axis) {
      stride[a] = s;
      s *= dims[a];
    }
  }
  std::int64_t count() const { return dims[0] * dims[1] * dims[2]; }
  // The cell's coordinate along axis d.
  std::int64_t coord_of_cell(std::int64_t c, std::size_t d) const { return (c / stride[d]) % dims[d]; }
  // The 13 neighbour offsets whose cells have a higher index than the cell's
  // own (for a neighbour inside the grid, o . stride is the index
  // difference), in ascending order of that difference.
  std::vector<std::array<std::int64_t, 3>> forward_offsets() const {
    auto delta = [&](const std::array<std::int64_t, 3>& o) {
      return o[0] * stride[0] + o[1] * stride[1] + o[2] * stride[2];
    };
    std::vector<std::array<std::int64_t, 3>> forward;
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          if (delta({dx, dy, dz}) > 0) forward.push_back({dx, dy, dz});
    std::sort(forward.begin(), forward.end(), [&](const auto& a, const auto& b) { return delta(a) < delta(b); });
    return forward;
  }
  std::int64_t coord(const Vec3& x, int d) const {
    // Clamped as a double first: a position far outside or not finite casts to no integer.
    const double s = (x[d] - lo[d]) / cell;
    const std::int64_t top = dims[static_cast<std::size_t>(d)] - 1;
    if (!(s > 0)) return 0;
    if (s >= static_cast<double>(top)) return top;
    return static_cast<std::int64_t>(s);
  }
  std::int64_t index(std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    return cx * stride[0] + cy * stride[1] + cz * stride[2];
  }
  // Calls f(cell) for every cell that holds points within R of y along each
  // axis (the box around the ball; clamped to the grid, like coord).
  template <class F>
  void for_cells_near(const Vec3& y, double R, F&& f) const {
    std::array<std::int64_t, 3> c0{}, c1{};
    for (int d = 0; d < 3; ++d) {
      Vec3 below = y, above = y;
      below[d] -= R, above[d] += R;
      c0[static_cast<std::size_t>(d)] = coord(below, d);
      c1[static_cast<std::size_t>(d)] = coord(above, d);
    }
    for (std::int64_t cz = c0[2]; cz <= c1[2]; ++cz)
      for (std::int64_t cy = c0[1]; cy <= c1[1]; ++cy)
        for (std::int64_t cx = c0[0]; cx <= c1[0]; ++cx) f(static_cast<std::size_t>(index(cx, cy, cz)));
  }
  std::uint32_t cell_of(const Vec3& x) const {
    return static_cast<std::uint32_t>(index(coord(x, 0), coord(x, 1), coord(x, 2)));
  }
  std::vector<std::uint32_t> cells(const ParticleArrays& p, int threads) const {
    return cells(p.position(), p.size(), threads);
  }
  std::vector<std::uint32_t> cells(const Vec3* x, std::size_t n, int threads) const {
    std::vector<std::uint32_t> c(n);
    parallel_ranges(n, threads, [&](std::size_t a, std::size_t b) {
      for (std::size_t i = a; i < b; ++i) c[i] = cell_of(x[i]);
    });
    return c;
  }
};

namespace {
// Particles grouped by cell, a stable counting sort: the particles of cell c
// are items[start[c]] .. items[start[c + 1] - 1], in ascending order.
void group_by_cell(const std::vector<std::uint32_t>& cell, std::int64_t ncell, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& items) {
  start.assign(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::uint32_t c : cell) ++start[c + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  items.resize(cell.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < cell.size(); ++i) items[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
}
}  // namespace

// The list stays complete while, for one vector u, every particle's
// displacement since the build lies within its half-skin h_i of u: a pair
// missing from it was r_i + r_j + h_i + h_j apart, and
// |dx_i - dx_j| <= |dx_i - u| + |dx_j - u| <= h_i + h_j. Two u are tried:
// u = 0 (each particle moved less than h_i: the classic rule) and u = the
// centre of the box around the slow particles' dx_i (those at skin/2; all of
// them with fixed skins). The second keeps the list while the bed moves as a
// whole (with the vibrating floor, falling after a throw), where the classic
// rule rebuilds every ~10 steps for motion that changes no distance
// (measured on the reference bed: at the classic rule's rebuilds the dx_i
// lay within 0.22 to 0.5 skin of the centre); the fast particles, whose
// h_i is sized to their speed relative to the mean, do not pull the centre
// off the bed. When neither holds, unlisted_contact checks the few
// particles out of their skins around the slow particles' mean displacement.
// Min, max and the maxima are exact in any order, and the mean is summed
// in chunks of a fixed size, so the decision is the same at every thread
// count.
namespace {
// The rebuild check's passes over a range of particles, on plain arrays of
// 3n doubles (dx_i = x_i - x0_i). Free functions with restrict pointers:
// inside the check's lambdas GCC 12 vectorised them with gathers of the
// three coordinates, slower than the scalar loop on AMD EPYC.
struct Extent {
  double excess = -INFINITY;  // the largest |dx_i|^2 - h_i^2: > 0 where a particle used up its skin
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};  // slow dx_i
  double slow = 0;                                                                           // their count
};
// Maxima, minima and a count of ones: exact in any order, so `omp simd` may
// reorder them. Written as value selects, the machine's min and max (std::min
// and std::max, which pick by reference, vectorised as two compares and a
// blend each); the same picks, NaN included: max(m, e) = m < e ? e : m.
Extent displacement_extent(const double* __restrict x, const double* __restrict x0, const double* __restrict h,
                           double h0, std::size_t lo, std::size_t hi) {
  double m = -INFINITY, l0 = INFINITY, l1 = INFINITY, l2 = INFINITY, u0 = -INFINITY, u1 = -INFINITY, u2 = -INFINITY;
  double count = 0;
#pragma omp simd reduction(max : m, u0, u1, u2) reduction(min : l0, l1, l2) reduction(+ : count)
  for (std::size_t i = lo; i < hi; ++i) {
    const double d0 = x[3 * i] - x0[3 * i], d1 = x[3 * i + 1] - x0[3 * i + 1], d2 = x[3 * i + 2] - x0[3 * i + 2];
    const double e = d0 * d0 + d1 * d1 + d2 * d2 - h[i] * h[i];
    m = m < e ? e : m;
    const bool slow = h[i] <= h0;
    const double a0 = slow ? d0 : INFINITY, a1 = slow ? d1 : INFINITY, a2 = slow ? d2 : INFINITY;
    const double b0 = slow ? d0 : -INFINITY, b1 = slow ? d1 : -INFINITY, b2 = slow ? d2 : -INFINITY;
    l0 = a0 < l0 ? a0 : l0, l1 = a1 < l1 ? a1 : l1, l2 = a2 < l2 ? a2 : l2;
    u0 = u0 < b0 ? b0 : u0, u1 = u1 < b1 ? b1 : u1, u2 = u2 < b2 ? b2 : u2;
    count += slow ? 1.0 : 0.0;
  }
  return {m, {l0, l1, l2}, {u0, u1, u2}, count};
}
// The largest |dx_i - c|^2 - h_i^2.
double excess_around(const double* __restrict x, const double* __restrict x0, const double* __restrict h,
                     const double c[3], std::size_t lo, std::size_t hi) {
  const double c0 = c[0], c1 = c[1], c2 = c[2];
  double m = -INFINITY;
#pragma omp simd reduction(max : m)
  for (std::size_t i = lo; i < hi; ++i) {
    const double d0 = x[3 * i] - x0[3 * i] - c0, d1 = x[3 * i + 1] - x0[3 * i + 1] - c1,
                 d2 = x[3 * i + 2] - x0[3 * i + 2] - c2;
    const double e = d0 * d0 + d1 * d1 + d2 * d2 - h[i] * h[i];
    m = m < e ? e : m;
  }
  return m;
}
// Whether any particle of [lo, hi) may be out of its half-skin around u,
// |dx_i - u| > h_i, or is not finite: a test with a margin of a billionth of
// h_i^2, far above rounding, so that a range it clears holds none that the
// exact test (unlisted_contact) would call out, whatever the compiler
// contracted into multiply-adds in either loop.
bool any_possibly_out(const double* __restrict x, const double* __restrict x0, const double* __restrict h,
                      const double u[3], std::size_t lo, std::size_t hi) {
  const double u0 = u[0], u1 = u[1], u2 = u[2];
  double any = 0;
#pragma omp simd reduction(max : any)
  for (std::size_t i = lo; i < hi; ++i) {
    const double d0 = x[3 * i] - x0[3 * i] - u0, d1 = x[3 * i + 1] - x0[3 * i + 1] - u1,
                 d2 = x[3 * i + 2] - x0[3 * i + 2] - u2;
    const double e = d0 * d0 + d1 * d1 + d2 * d2 <= h[i] * h[i] * (1 - 1e-9) ? 0.0 : 1.0;  // NaN: 1
    any = any < e ? e : any;
  }
  return any > 0;
}
// The sum of the slow dx_i, in order (not reordered: it is not exact).
std::array<double, 3> slow_displacement_sum(const double* x, const double* x0, const double* h, double h0,
                                            std::size_t lo, std::size_t hi) {
  double s0 = 0, s1 = 0, s2 = 0;
  for (std::size_t i = lo; i < hi; ++i) {
    const bool slow = h[i] <= h0;
    s0 += slow ? x[3 * i] - x0[3 * i] : 0, s1 += slow ? x[3 * i + 1] - x0[3 * i + 1] : 0,
        s2 += slow ? x[3 * i + 2] - x0[3 * i + 2] : 0;
  }
  return {s0, s1, s2};
}
}  // namespace

bool NeighborList::needs_rebuild(const ParticleArrays& p) const {
  const std::size_t n = p.size();
  if (x_at_build_.size() != n || half_skin_.size() != n || builds_ == 0) return true;
  if (n == 0) return false;
  const auto* x = reinterpret_cast<const double*>(p.position());  // (Vec3 is three packed doubles)
  const auto* x0 = reinterpret_cast<const double*>(x_at_build_.data());
  const double* h = half_skin_.data();
  const double h0 = 0.5 * skin_;
  const int threads = blocks_wanted_;
  // Chunks of a fixed size, so that the one inexact sum (pass 3) is the
  // same at every thread count.
  constexpr std::size_t kChunk = 4096;
  const std::size_t nc = (n + kChunk - 1) / kChunk;
  auto chunk = [&](std::size_t b) {
    const std::size_t lo = b * kChunk;
    return std::pair{lo, std::min(n, lo + kChunk)};
  };
  // Pass 1: the largest excess over the half-skins, and the box around the
  // slow particles' dx_i.
  std::vector<Extent> part(nc);
  parallel_chunks(nc, threads, [&](std::size_t b) {
    const auto [lo, hi] = chunk(b);
    part[b] = displacement_extent(x, x0, h, h0, lo, hi);
  });
  Extent all;
  for (const Extent& q : part) {
    all.excess = std::max(all.excess, q.excess);
    for (int d = 0; d < 3; ++d) all.lo[d] = std::min(all.lo[d], q.lo[d]), all.hi[d] = std::max(all.hi[d], q.hi[d]);
    all.slow += q.slow;
  }
  if (!(all.excess > 0)) return false;  // every particle within its half-skin of where it was built
  const double c[3] = {0.5 * (all.lo[0] + all.hi[0]), 0.5 * (all.lo[1] + all.hi[1]), 0.5 * (all.lo[2] + all.hi[2])};
  // A slow particle flew off to infinity: rebuild. No slow particle at all
  // (a granular gas): check those out of their skins around zero.
  if (!std::isfinite(c[0] + c[1] + c[2])) return all.slow > 0 || unlisted_contact(p, Vec3::Zero());
  // Pass 2: every particle within its half-skin of u = the box's centre?
  const int nb = n >= 4096 ? threads : 1;
  std::vector<double> far(static_cast<std::size_t>(nb), 0);
  parallel_blocks(nb, threads, [&](int b) {
    const auto [lo, hi] = block_range(n, nb, b);
    far[static_cast<std::size_t>(b)] = excess_around(x, x0, h, c, lo, hi);
  });
  if (!(*std::max_element(far.begin(), far.end()) > 0)) return false;
  // Pass 3: the slow particles' mean displacement, summed in order within
  // each chunk, then chunk by chunk.
  std::vector<std::array<double, 3>> sums(nc);
  parallel_chunks(nc, threads, [&](std::size_t b) {
    const auto [lo, hi] = chunk(b);
    sums[b] = slow_displacement_sum(x, x0, h, h0, lo, hi);
  });
  double sum[3] = {0, 0, 0};
  for (const auto& q : sums)
    for (std::size_t d = 0; d < 3; ++d) sum[d] += q[d];
  const Vec3 mean = Vec3(sum[0], sum[1], sum[2]) / all.slow;
  return unlisted_contact(p, mean);
}

// The displacements fit no ball, but often only a few particles left theirs
// (one the vibrating floor kicked, a rattler in the gap under the bed) while
// the bed around them did not. With u the slow particles' mean displacement,
// call a particle "out" when |dx_i - u| > h_i. A missing pair of two that
// are not out cannot touch (the bound above), so the list is kept when each
// particle that is out (at most max_out_of_skin of them) touches no particle
// it is not listed with: the others near it are found among the build
// positions (a particle j that is not out and touches i has
// |x0_j - (x_i - u)| < r_i + r_j + h_j), those out among themselves. This is
// checked at every step while any are out, so a new contact is listed before
// its first force. Serial, and exhaustive: the same answer at every thread
// count, and after a restore (which builds the cells again).
bool NeighborList::unlisted_contact(const ParticleArrays& p, const Vec3& u) const {
  const std::size_t n = p.size();
  const Vec3* x = p.position();
  const Vec3* x0 = x_at_build_.data();
  const double* h = half_skin_.data();
  const double* r = p.radius();
  const std::size_t max_out = max_out_of_skin(n);
  if (!u.allFinite() || max_out == 0) return true;
  // The particles out, in ascending order: scanned in a block per thread
  // (each keeps at most max_out + 1, enough to tell too many), joined in
  // block order; the same list and answer as one scan in order.
  const int nb = n >= 4096 ? blocks_wanted_ : 1;
  check_.out_blocks.resize(static_cast<std::size_t>(nb));
  // Most chunks of 256 hold none: a vectorised test clears them, and only
  // the others are scanned with the exact test.
  const auto* xd = reinterpret_cast<const double*>(x);
  const auto* x0d = reinterpret_cast<const double*>(x0);
  const double ud[3] = {u[0], u[1], u[2]};
  parallel_blocks(nb, blocks_wanted_, [&](int b) {
    std::vector<std::uint32_t>& found = check_.out_blocks[static_cast<std::size_t>(b)];
    found.clear();
    const auto [lo, hi] = block_range(n, nb, b);
    constexpr std::size_t kChunk = 256;
    for (std::size_t c0 = lo; c0 < hi && found.size() <= max_out; c0 += kChunk) {
      const std::size_t c1 = std::min(hi, c0 + kChunk);
      if (!any_possibly_out(xd, x0d, h, ud, c0, c1)) continue;
      for (std::size_t i = c0; i < c1 && found.size() <= max_out; ++i) {
        const double d0 = x[i][0] - x0[i][0] - u[0], d1 = x[i][1] - x0[i][1] - u[1], d2 = x[i][2] - x0[i][2] - u[2];
        if (!(d0 * d0 + d1 * d1 + d2 * d2 <= h[i] * h[i]))
          found.push_back(static_cast<std::uint32_t>(i));  // out (or not finite)
      }
    }
  });
  std::vector<std::uint32_t>& out = check_.out;
  out.clear();
  for (const auto& found : check_.out_blocks)
    for (std::uint32_t i : found) {
      if (out.size() == max_out) return true;
      out.push_back(i);
    }
  if (!check_.ready) {  // the build positions in cells, as the build had them
    const Grid grid(x0, r, n, skin_);
    check_.lo = grid.lo, check_.cell = grid.cell, check_.dims = grid.dims;
    group_by_cell(grid.cells(x0, n, 1), grid.count(), check_.start, check_.items);
    check_.reach = 0;
    for (std::size_t j = 0; j < n; ++j) check_.reach = std::max(check_.reach, r[j] + h[j]);
    check_.ready = true;
  }
  const Grid grid(check_.lo, check_.cell, check_.dims);
  // Touching as the contact loop decides it (|x_ij|^2 < (r_i + r_j)^2), with
  // a margin of a millionth for rounding.
  auto touches_unlisted = [&](std::uint32_t i, std::uint32_t j) {
    const double d0 = x[i][0] - x[j][0], d1 = x[i][1] - x[j][1], d2 = x[i][2] - x[j][2];
    const double rs = (r[i] + r[j]) * (1 + 1e-6);
    if (d0 * d0 + d1 * d1 + d2 * d2 >= rs * rs) return false;
    return !listed(std::min(i, j), std::max(i, j));
  };
  for (std::size_t a = 0; a < out.size(); ++a) {
    const std::uint32_t i = out[a];
    for (std::size_t b = a + 1; b < out.size(); ++b)
      if (touches_unlisted(i, out[b])) return true;
    // Near it, where the others were built.
    bool found = false;
    grid.for_cells_near(x[i] - u, (r[i] + check_.reach) * (1 + 1e-6), [&](std::size_t q) {
      for (std::uint32_t e = check_.start[q]; e < check_.start[q + 1] && !found; ++e) {
        const std::uint32_t j = check_.items[e];
        found = j != i && touches_unlisted(i, j);
      }
    });
    if (found) return true;
  }
  ++kept_;
  return false;
}

// Whether (i, j), i < j, is in the list: the pairs are grouped by i in
// ascending order.
bool NeighborList::listed(std::uint32_t i, std::uint32_t j) const {
  auto k = std::lower_bound(first_.begin(), first_.end(), i);
  for (; k != first_.end() && *k == i; ++k)
    if (second_[static_cast<std::size_t>(k - first_.begin())] == j) return true;
  return false;
}

namespace {
// A stable counting sort of particles by cell: order[k] is the k-th particle.
std::vector<std::uint32_t> order_by_cell(const std::vector<std::uint32_t>& cell, std::int64_t ncell) {
  std::vector<std::uint32_t> start, order;
  group_by_cell(cell, ncell, start, order);
  return order;
}
}  // namespace

std::vector<std::uint32_t> NeighborList::spatial_order(const ParticleArrays& p) const {
  if (p.size() == 0) return {};
  const Grid grid(p, skin_);
  return order_by_cell(grid.cells(p, blocks_wanted_), grid.count());
}

bool NeighborList::prepare(const ParticleArrays& p) {
  const std::size_t n = p.size();
  if (fraction_ > 0 && builds_ == 0) {
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, p.radius()[i]);
    if (rmax > 0) skin_ = std::max(skin_, fraction_ * 2 * rmax);
  }
  first_.clear();
  second_.clear();
  check_.ready = false;
  if (!(skin_ > 0)) {  // relative skin and no particles yet: nothing to list, size it later
    cut_blocks(n);
    return false;
  }
  ++builds_;
  if (n < 2) {
    x_at_build_.assign(p.position(), p.position() + n);
    half_skin_.assign(n, 0.5 * skin_);
    fast_list_.clear();
    cut_blocks(n);
    return false;
  }
  return true;
}

void NeighborList::build(const ParticleArrays& p) {
  if (!prepare(p)) return;
  const Grid grid(p, skin_);
  build_with_cells(p, grid, grid.cells(p, blocks_wanted_));
}

void NeighborList::sort_and_build(ParticleArrays& p,
                                  const std::function<void(const std::vector<std::uint32_t>&)>& permute) {
  if (!prepare(p)) return;
  const Grid grid(p, skin_);  // the same box before and after the permutation
  const std::vector<std::uint32_t> cell = grid.cells(p, blocks_wanted_);
  const std::vector<std::uint32_t> order = order_by_cell(cell, grid.count());
  permute(order);
  std::vector<std::uint32_t> sorted(cell.size());
  parallel_gather(cell.data(), order.data(), order.size(), sorted.data(), blocks_wanted_);
  build_with_cells(p, grid, sorted);
}

// Every pair once: each particle looks at the particles after it in its own
// cell and at all particles of the 13 "forward" cells (higher cell index).
// When the particles are sorted by cell (the usual case) the pair (a, b) found
// has a < b, comes out grouped by a with b ascending, and the threads' parts
// join in order; otherwise the pairs are sorted at the end.
void NeighborList::build_with_cells(const ParticleArrays& p, const Grid& grid,
                                    const std::vector<std::uint32_t>& cell_of) {
  const std::size_t n = p.size();
  const Vec3* x = p.position();
  const double* r = p.radius();
  const double skin = skin_;
  x_at_build_.resize(n);
  parallel_copy(x, n, x_at_build_.data(), blocks_wanted_);
  assign_half_skins(p);
  const std::uint8_t* fast = fast_.data();
  const bool sorted = std::is_sorted(cell_of.begin(), cell_of.end());

  const std::int64_t ncell = grid.count();
  group_by_cell(cell_of, ncell, cell_start_, cell_items_);

  // Forward neighbour cells in ascending index order.
  const std::vector<std::array<std::int64_t, 3>> forward = grid.forward_offsets();

  const int threads = blocks_wanted_, nb = n >= 4096 ? threads : 1;
  local_first_.resize(static_cast<std::size_t>(nb));
  local_second_.resize(static_cast<std::size_t>(nb));
  const auto& dims = grid.dims;
  parallel_blocks(nb, threads, [&](int b) {
    auto& lf = local_first_[static_cast<std::size_t>(b)];
    auto& ls = local_second_[static_cast<std::size_t>(b)];
    std::size_t found = 0;  // entries of lf/ls in use (they only grow: no reallocation per particle)
    const std::uint32_t* items = cell_items_.data();
    const std::uint32_t* start = cell_start_.data();
    const auto [lo, hi] = block_range(n, nb, b);  // item positions (cell order)
    // The forward cells' items of the current cell, as ranges of item
    // positions in ascending order, a range joined to the one before it
    // where it starts at that one's end: with the innermost axis numbered
    // fastest, a row of three neighbour cells is one range, so a particle
    // searches about five ranges instead of up to fourteen (each a short
    // loop whose exit is mispredicted). The same candidates in the same
    // order, so the same list. Computed once per cell, not per particle.
    std::array<std::pair<std::uint32_t, std::uint32_t>, 14> ranges;
    std::array<std::pair<std::uint32_t, std::uint32_t>, 13> cell_ranges;
    std::size_t n_cell_ranges = 0, cell_candidates = 0;
    std::uint32_t ranges_cell = UINT32_MAX;
    auto join = [](auto& list, std::size_t& count, std::uint32_t begin, std::uint32_t end) {
      if (count > 0 && list[count - 1].second == begin)
        list[count - 1].second = end;
      else
        list[count++] = {begin, end};
    };
    for (std::size_t a = lo; a < hi; ++a) {
      const std::uint32_t i = items[a];
      if (fast[i]) continue;  // add_fast_pairs finds its pairs
      const Vec3 xi = x[i];
      const double ri = r[i] + skin;
      const std::uint32_t c = cell_of[i];
      if (c != ranges_cell) {
        ranges_cell = c;
        n_cell_ranges = cell_candidates = 0;
        const std::int64_t cx = grid.coord_of_cell(c, 0), cy = grid.coord_of_cell(c, 1), cz = grid.coord_of_cell(c, 2);
        for (const auto& o : forward) {
          const std::int64_t X = cx + o[0], Y = cy + o[1], Z = cz + o[2];
          if (X < 0 || X >= dims[0] || Y < 0 || Y >= dims[1] || Z < 0 || Z >= dims[2]) continue;
          const auto q = static_cast<std::size_t>(grid.index(X, Y, Z));
          if (start[q + 1] > start[q]) join(cell_ranges, n_cell_ranges, start[q], start[q + 1]);
          cell_candidates += start[q + 1] - start[q];
        }
      }
      // The item ranges to search: the rest of i's own cell, then the forward cells.
      std::size_t nr = 0;
      ranges[nr++] = {static_cast<std::uint32_t>(a) + 1, start[c + 1]};
      for (std::size_t k = 0; k < n_cell_ranges; ++k) join(ranges, nr, cell_ranges[k].first, cell_ranges[k].second);
      const std::size_t candidates = start[c + 1] - (a + 1) + cell_candidates;
      if (ls.size() < found + candidates) ls.resize((found + candidates) * 5 / 4 + 1024);
      std::uint32_t* out = ls.data();
      const std::size_t first_found = found;
      // Branch-free: every candidate is written, the count advances only for
      // those within the cut-off (a branch here would be mispredicted often).
      for (std::size_t k = 0; k < nr; ++k)
        for (std::uint32_t e = ranges[k].first; e < ranges[k].second; ++e) {
          const std::uint32_t j = sorted ? e : items[e];
          const double cut = ri + r[j];
          out[found] = j;
          found += static_cast<std::size_t>(((xi - x[j]).squaredNorm() < cut * cut) & (fast[j] == 0));
        }
      if (lf.size() < found) lf.resize(ls.size());
      for (std::size_t k = first_found; k < found; ++k) {  // (i, j) with i < j
        lf[k] = std::min(i, out[k]);
        out[k] = std::max(i, out[k]);
      }
    }
    lf.resize(found);
    ls.resize(found);
  });
  // The blocks' pairs joined in block order, each block copying its own.
  std::vector<std::size_t> at(local_first_.size() + 1, 0);
  for (std::size_t b = 0; b < local_first_.size(); ++b) at[b + 1] = at[b] + local_first_[b].size();
  first_.resize(at.back());
  second_.resize(at.back());
  parallel_blocks(nb, threads, [&](int b) {
    const auto ib = static_cast<std::size_t>(b);
    std::copy(local_first_[ib].begin(), local_first_[ib].end(), first_.begin() + static_cast<std::ptrdiff_t>(at[ib]));
    std::copy(local_second_[ib].begin(), local_second_[ib].end(),
              second_.begin() + static_cast<std::ptrdiff_t>(at[ib]));
  });
  add_fast_pairs(p, grid, sorted);
  const std::size_t total = first_.size();
  if (!sorted) {  // particles not in cell order: put the pairs in (i, j) order
    std::vector<std::uint64_t> key(total);
    for (std::size_t k = 0; k < total; ++k) key[k] = (std::uint64_t{first_[k]} << 32) | second_[k];
    std::sort(key.begin(), key.end());
    for (std::size_t k = 0; k < total; ++k) {
      first_[k] = static_cast<std::uint32_t>(key[k] >> 32);
      second_[k] = static_cast<std::uint32_t>(key[k] & 0xffffffffu);
    }
  }
  cut_blocks(n);
}

// The half-skins of the particles in their order at this build (the header
// says how they are sized). The mean velocity is summed in particle order,
// so the skins are the same run to run.
void NeighborList::assign_half_skins(const ParticleArrays& p) {
  const std::size_t n = p.size();
  const double h0 = 0.5 * skin_, hmax = growth_ * h0;
  half_skin_.assign(n, h0);
  fast_.assign(n, 0);
  fast_list_.clear();
  if (!(growth_ > 1) || !(lifetime_ > 0) || n == 0) return;
  const Vec3* v = p.velocity();
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += v[i];
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double want = (v[i] - mean).norm() * lifetime_;
    if (!(want >= 2 * h0)) continue;  // slow (or not finite): the narrow skin lasts long enough
    half_skin_[i] = std::min(want, hmax);
    fast_[i] = 1;
    fast_list_.push_back(static_cast<std::uint32_t>(i));
  }
}

// The pairs of the fast particles: each searches every cell within its
// widest cut-off r_i + h_i + max_j (r_j + h_j), taking the slow particles and
// the fast ones after it (each pair once). The pairs are sorted and merged
// into the list, which keeps its (i, j) order (or, when the particles are
// not in cell order, appended: build_with_cells then sorts the whole list).
void NeighborList::add_fast_pairs(const ParticleArrays& p, const Grid& grid, bool sorted) {
  if (fast_list_.empty()) return;
  const std::size_t n = p.size();
  const Vec3* x = p.position();
  const double* r = p.radius();
  const double* h = half_skin_.data();
  const std::uint8_t* fast = fast_.data();
  double reach = 0;
  for (std::size_t j = 0; j < n; ++j) reach = std::max(reach, r[j] + h[j]);
  const std::size_t nf = fast_list_.size();
  const int threads = blocks_wanted_, nb = nf >= 256 ? threads : 1;
  std::vector<std::vector<std::uint64_t>> found(static_cast<std::size_t>(nb));
  parallel_blocks(nb, threads, [&](int b) {
    auto& out = found[static_cast<std::size_t>(b)];
    const auto [lo, hi] = block_range(nf, nb, b);
    for (std::size_t f = lo; f < hi; ++f) {
      const std::uint32_t i = fast_list_[f];
      const double ri = r[i] + h[i];
      grid.for_cells_near(x[i], ri + reach, [&](std::size_t q) {
        for (std::uint32_t e = cell_start_[q]; e < cell_start_[q + 1]; ++e) {
          const std::uint32_t j = sorted ? e : cell_items_[e];
          if (j == i || (fast[j] && j < i)) continue;
          const double cut = ri + r[j] + h[j];
          if ((x[i] - x[j]).squaredNorm() < cut * cut)
            out.push_back((std::uint64_t{std::min(i, j)} << 32) | std::max(i, j));
        }
      });
    }
  });
  std::vector<std::uint64_t> extra;
  for (const auto& part : found) extra.insert(extra.end(), part.begin(), part.end());
  if (!sorted) {  // the list is not in order yet: build_with_cells sorts it all next
    for (const std::uint64_t key : extra) {
      first_.push_back(static_cast<std::uint32_t>(key >> 32));
      second_.push_back(static_cast<std::uint32_t>(key & 0xffffffffu));
    }
    return;
  }
  std::sort(extra.begin(), extra.end());
  // Merged from the back into the grown arrays: both sequences are in (i, j) order.
  std::size_t a = first_.size(), e = extra.size(), w = a + e;
  first_.resize(w);
  second_.resize(w);
  while (e > 0) {
    const std::uint64_t key = extra[e - 1];
    const bool take_extra = a == 0 || key > ((std::uint64_t{first_[a - 1]} << 32) | second_[a - 1]);
    --w;
    if (take_extra) {
      first_[w] = static_cast<std::uint32_t>(key >> 32);
      second_[w] = static_cast<std::uint32_t>(key & 0xffffffffu);
      --e;
    } else {
      first_[w] = first_[a - 1];
      second_[w] = second_[a - 1];
      --a;
    }
  }
}

// Blocks of about equal pair counts, cut where the first particle changes.
void NeighborList::cut_blocks(std::size_t n) {
  const auto nb = static_cast<std::size_t>(blocks_wanted_);
  const std::size_t np = first_.size();
  blocks_.assign(nb, Block{});
  std::size_t prev_pair = 0;
  std::uint32_t prev_particle = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    std::size_t k = b == 0 ? 0 : std::max(prev_pair, np * b / nb);
    while (k > 0 && k < np && first_[k] == first_[k - 1]) ++k;
    std::uint32_t pb = b == 0 ? 0 : (k < np ? first_[k] : static_cast<std::uint32_t>(n));
    pb = std::max(pb, prev_particle);
    blocks_[b].pair_begin = k;
    blocks_[b].particle_begin = pb;
    if (b > 0) {
      blocks_[b - 1].pair_end = k;
      blocks_[b - 1].particle_end = pb;
    }
    prev_pair = k;
    prev_particle = pb;
  }
  blocks_[nb - 1].pair_end = np;
  blocks_[nb - 1].particle_end = static_cast<std::uint32_t>(n);
}

void NeighborList::restore(double skin, double fraction, std::int64_t builds, std::vector<std::uint32_t> first,
                           std::vector<std::uint32_t> second, std::vector<Vec3> positions_at_build,
                           std::vector<double> half_skins, std::size_t particles) {
  if (first.size() != second.size()) throw std::logic_error("neighbour restore: pair arrays of different lengths");
  skin_ = skin;
  fraction_ = fraction;
  builds_ = builds;
  first_ = std::move(first);
  second_ = std::move(second);
  x_at_build_ = std::move(positions_at_build);
  check_.ready = false;
  if (half_skins.empty()) half_skins.assign(x_at_build_.size(), 0.5 * skin_);
  half_skin_ = std::move(half_skins);
  fast_.assign(half_skin_.size(), 0);
  fast_list_.clear();
  for (std::size_t i = 0; i < half_skin_.size(); ++i)
    if (half_skin_[i] > 0.5 * skin_) fast_[i] = 1, fast_list_.push_back(static_cast<std::uint32_t>(i));
  cut_blocks(particles);  // the blocks follow from the pairs and the thread count, as after a build
}

}  // namespace granflow
