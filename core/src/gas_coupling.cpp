// The gas-particle coupling loop shared by every drag closure and gas solver
// (the contract and its equations are in granflow/gas.hpp; SPEC §4).
//
// Sums over particles onto the grid run in fixed chunks of particles, each
// into its own band of cells, then chunk by chunk (spread_to_cells): the same
// sums at any thread count, and each thread reads back only the particles it
// wrote (on this machine a line the other core wrote costs 0.1-0.4 us).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "granflow/errors.hpp"
#include "granflow/gas.hpp"
#include "granflow/parallel.hpp"
#include "granflow/parameters.hpp"
#include "granflow/state.hpp"

namespace granflow {

DragClosure::~DragClosure() = default;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Weights along one axis: the two centres around coordinate s (in cells,
// centres at 0.5, 1.5, ...), folded onto the edge cells beyond the grid.
inline void axis_weights(double s, int n, int& i0, int& i1, double& f) {
  const double c = s - 0.5;
  if (n <= 1 || !(c > 0)) {  // (a NaN coordinate too: no cell, rather than a cast of NaN)
    i0 = i1 = 0;
    f = 0;
    return;
  }
  if (c >= n - 1) {
    i0 = i1 = n - 1;
    f = 0;
    return;
  }
  i0 = static_cast<int>(std::floor(c));
  i1 = i0 + 1;
  f = c - i0;
}

// Spreads per-particle values onto the cells their weights reach. For each
// particle i and weight k, add(i, k, sums) adds to `sums`, the K values of
// cell weights[i].cell[k]; finish(cell, sums) then receives each cell's K
// totals, once for each chunk of particles whose weights reach it, chunk by
// chunk in particle order. A chunk (kChunk particles, a size fixed apart
// from the thread count) sums in particle order into a band of cells: the
// particles are sorted by cell, so a chunk's band is a slab of the grid. The
// chunks are handed to the threads in contiguous runs, as parallel_ranges
// hands out particles, so that a thread reads what it wrote (parallel_chunks).
template <std::size_t K, class Add, class Finish>
void spread_to_cells(const CellWeights* weights, std::size_t n, int threads, Add add, Finish finish) {
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  struct Band {
    std::uint32_t first = 0, count = 0;  // cells [first, first + count)
    std::vector<double> sums;            // K per cell
  };
  std::vector<Band> bands(chunks);
  parallel_chunks(chunks, n >= 1024 ? threads : 1, [&](std::size_t c) {
    const std::size_t lo = c * kChunk, hi = std::min(n, lo + kChunk);
    std::uint32_t first = UINT32_MAX, last = 0;
    for (std::size_t i = lo; i < hi; ++i)
      for (int k = 0; k < weights[i].n; ++k)
        first = std::min(first, weights[i].cell[k]), last = std::max(last, weights[i].cell[k]);
    Band& band = bands[c];
    if (first > last) return;  // (no weights at all)
    band.first = first;
    band.count = last - first + 1;
    band.sums.assign(std::size_t{band.count} * K, 0.0);
    double* sums = band.sums.data() - std::size_t{first} * K;  // indexed by cell
    for (std::size_t i = lo; i < hi; ++i)
      for (int k = 0; k < weights[i].n; ++k) add(i, k, sums + std::size_t{weights[i].cell[k]} * K);
  });
  for (const Band& band : bands)
    for (std::uint32_t q = 0; q < band.count; ++q) finish(band.first + q, band.sums.data() + std::size_t{q} * K);
}

template <std::size_t C>
inline void gather(const double* field, const CellWeights& w, double* out) {
  for (std::size_t c = 0; c < C; ++c) out[c] = 0;
  for (int k = 0; k < w.n; ++k)
    for (std::size_t c = 0; c < C; ++c) out[c] += w.w[k] * field[static_cast<std::size_t>(w.cell[k]) * C + c];
}
}  // namespace

GasFieldIds add_gas_fields(GridFields& g) {
  const std::size_t n = g.spec().cell_count();
  g.add(gas_field::kVoidage, 1);
  g.add(gas_field::kVelocity, 3);
  g.add(gas_field::kPressure, 1);
  g.add(gas_field::kPressureGradient, 3);
  g.add(gas_field::kDensity, 1);
  g.add(gas_field::kOpenFraction, 1);
  g.add(gas_field::kDragCoefficient, 1);
  g.add(gas_field::kMomentumSource, 3);
  g.add(gas_field::kDrag, 3);
  GasFieldIds id = find_gas_fields(g);
  std::fill_n(g.data(id.voidage), n, 1.0);
  std::fill_n(g.data(id.open_fraction), n, 1.0);
  return id;
}

GasFieldIds find_gas_fields(const GridFields& g) {
  GasFieldIds id;
  id.voidage = g.find(gas_field::kVoidage);
  id.velocity = g.find(gas_field::kVelocity);
  id.pressure = g.find(gas_field::kPressure);
  id.pressure_gradient = g.find(gas_field::kPressureGradient);
  id.density = g.find(gas_field::kDensity);
  id.open_fraction = g.find(gas_field::kOpenFraction);
  id.drag_coefficient = g.find(gas_field::kDragCoefficient);
  id.momentum_source = g.find(gas_field::kMomentumSource);
  id.drag = g.find(gas_field::kDrag);
  if ((id.voidage < 0 || id.velocity < 0 || id.pressure < 0 || id.pressure_gradient < 0 || id.density < 0 ||
       id.open_fraction < 0 || id.drag_coefficient < 0 || id.momentum_source < 0 || id.drag < 0))
    throw std::logic_error("the gas grid lacks the standard fields (call add_gas_fields when making it)");
  return id;
}

void cell_weights(const GridSpec& spec, const Vec3& x, const std::uint32_t* merge, CellWeights& out) {
  int i[2], j[2], k[2];
  double fx, fy = 0, fz;
  axis_weights((x.x() - spec.origin.x()) / spec.spacing.x(), spec.cells[0], i[0], i[1], fx);
  axis_weights((x.z() - spec.origin.z()) / spec.spacing.z(), spec.cells[2], k[0], k[1], fz);
  if (spec.dimensions == 3)
    axis_weights((x.y() - spec.origin.y()) / spec.spacing.y(), spec.cells[1], j[0], j[1], fy);
  else
    j[0] = j[1] = 0;
  const double wx[2] = {1 - fx, fx}, wy[2] = {1 - fy, fy}, wz[2] = {1 - fz, fz};
  const int ny = spec.dimensions == 3 ? 2 : 1;
  out.n = 0;
  for (int c = 0; c < 2; ++c)
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < 2; ++a) {
        auto cell = static_cast<std::uint32_t>(spec.index(i[a], j[b], k[c]));
        if (merge) cell = merge[cell];
        out.cell[out.n] = cell;
        out.w[out.n] = wx[a] * (spec.dimensions == 3 ? wy[b] : 1.0) * wz[c];
        ++out.n;
      }
}

void merge_cut_cells(const GridSpec& spec, const double* open, double min_open, std::vector<std::uint32_t>& merge) {
  const int nx = spec.cells[0], ny = spec.cells[1], nz = spec.cells[2];
  merge.resize(spec.cell_count());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k) {
        const std::size_t c = spec.index(i, j, k);
        merge[c] = static_cast<std::uint32_t>(c);
        if (open[c] >= min_open) continue;
        for (int d = 1; d < nz; ++d) {  // nearest open cell of the column, upwards first
          if (k + d < nz && open[spec.index(i, j, k + d)] >= min_open) {
            merge[c] = static_cast<std::uint32_t>(spec.index(i, j, k + d));
            break;
          }
          if (k - d >= 0 && open[spec.index(i, j, k - d)] >= min_open) {
            merge[c] = static_cast<std::uint32_t>(spec.index(i, j, k - d));
            break;
          }
        }
      }
}

void add_gas_boundary(State& st, const Parameters& p, GasBoundary::Kind kind, double value,
                      const std::string& instance) {
  const std::string& wall = p.string("wall");
  bool found = false;
  for (const auto& w : st.walls) found = found || w.name == wall;
  if (!found)
    throw p.error("wall", "the scene has no wall " + wall + " (set up before this component): list a box or " +
                              "vibrating_box component before it");
  for (const auto& b : st.gas.boundaries)
    if (b.wall == wall)
      throw p.error("wall", "wall " + wall + " already has a gas boundary, from component '" + b.instance + "'");
  st.gas.boundaries.push_back({wall, kind, value, instance, p.block_location()});
}

void update_open_fraction(State& st) {
  GridFields& g = *st.grid;
  const GridSpec& spec = g.spec();
  double* alpha = g.data(find_gas_fields(g).open_fraction);
  Vec3 lo = Vec3::Constant(-1e300), hi = Vec3::Constant(1e300);
  for (const Wall& w : st.walls) {
    int axis = -1;
    for (int d = 0; d < 3; ++d)
      if (std::fabs(std::fabs(w.normal[d]) - 1) < 1e-12) axis = d;
    if (axis < 0)
      throw RunError("wall " + w.name +
                     " is not normal to x, y or z: the gas grid's cut cells need axis-aligned walls");
    if (w.normal[axis] > 0)
      lo[axis] = std::max(lo[axis], w.point[axis]);
    else
      hi[axis] = std::min(hi[axis], w.point[axis]);
  }
  std::vector<double> f[3];
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    f[du].resize(static_cast<std::size_t>(spec.cells[du]));
    for (int i = 0; i < spec.cells[du]; ++i) {
      const double a = spec.origin[d] + i * spec.spacing[d], b = a + spec.spacing[d];
      f[du][static_cast<std::size_t>(i)] =
          std::clamp((std::min(b, hi[d]) - std::max(a, lo[d])) / spec.spacing[d], 0.0, 1.0);
    }
  }
  for (int k = 0; k < spec.cells[2]; ++k)
    for (int j = 0; j < spec.cells[1]; ++j)
      for (int i = 0; i < spec.cells[0]; ++i)
        alpha[spec.index(i, j, k)] =
            f[0][static_cast<std::size_t>(i)] * f[1][static_cast<std::size_t>(j)] * f[2][static_cast<std::size_t>(k)];
}

void couple_particles_to_gas(State& st, int threads) {
  update_open_fraction(st);
  GridFields& g = *st.grid;
  const GridSpec& spec = g.spec();
  const GasFieldIds id = find_gas_fields(g);
  GasCoupling& gc = st.gas;
  const std::size_t n = st.particles.size(), cells = spec.cell_count();
  const Vec3* x = st.particles.position();
  const Vec3* v = st.particles.velocity();
  const double* r = st.particles.radius();
  const double* alpha = g.data(id.open_fraction);

  merge_cut_cells(spec, alpha, gc.min_open_fraction, gc.merge);
  gc.weights.resize(n);
  parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) cell_weights(spec, x[i], gc.merge.data(), gc.weights[i]);
  });

  // Voidage: particle volume per open volume of the (merged) cell.
  double* eps = g.data(id.voidage);
  std::vector<double> open_volume(cells, 0.0);
  std::fill_n(eps, cells, 0.0);  // (solid volume first)
  for (std::size_t c = 0; c < cells; ++c) open_volume[gc.merge[c]] += alpha[c] * spec.cell_volume();
  spread_to_cells<1>(
      gc.weights.data(), n, threads,
      [&](std::size_t i, int k, double* sum) { *sum += gc.weights[i].w[k] * (4.0 / 3.0 * kPi * r[i] * r[i] * r[i]); },
      [&](std::uint32_t c, const double* sum) { eps[c] += *sum; });
  for (std::size_t c = 0; c < cells; ++c)
    if (gc.merge[c] == c)
      eps[c] = open_volume[c] > 0 ? std::clamp(1.0 - eps[c] / open_volume[c], gc.min_voidage, 1.0) : 1.0;
  for (std::size_t c = 0; c < cells; ++c)
    if (gc.merge[c] != c) eps[c] = eps[gc.merge[c]];

  // The closure's coefficient at each particle.
  const double* u = g.data(id.velocity);
  const double* rho = g.data(id.density);
  const double mu = gc.viscosity;
  gc.beta.resize(n);
  if (!gc.closure) std::fill(gc.beta.begin(), gc.beta.end(), 0.0);
  if (gc.closure) {
    gc.inputs.resize(n);
    gc.corrections.resize(n);
    parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) {
        const CellWeights& w = gc.weights[i];
        double e, rg, ug[3];
        gather<1>(eps, w, &e);
        gather<1>(rho, w, &rg);
        gather<3>(u, w, ug);
        const double slip =
            std::sqrt((ug[0] - v[i].x()) * (ug[0] - v[i].x()) + (ug[1] - v[i].y()) * (ug[1] - v[i].y()) +
                      (ug[2] - v[i].z()) * (ug[2] - v[i].z()));
        const double d = 2 * r[i], ec = std::clamp(e, gc.min_voidage, 1.0);
        gc.inputs[i] = DragInput{ec, d * rg * ec * slip / mu, d, mu};
      }
      gc.closure->coefficients(gc.inputs.data() + lo, gc.corrections.data() + lo, hi - lo);
      for (std::size_t i = lo; i < hi; ++i) {
        const double F = gc.corrections[i];
        if (!std::isfinite(F) || F < 0)  // (the first such particle of the range; the first range's is reported)
          throw RunError("drag closure '" + gc.closure_instance + "' gave F = " + std::to_string(F) + " at voidage " +
                         std::to_string(gc.inputs[i].voidage) + ", Re " + std::to_string(gc.inputs[i].reynolds) +
                         " (particle id " + std::to_string(st.particles.id()[i]) +
                         "); a closure must be finite and non-negative");
        gc.beta[i] = 3 * kPi * mu * (2 * r[i]) * F;
      }
    });
  }

  // Implicit coefficient and source of the gas momentum equation.
  double* B = g.data(id.drag_coefficient);
  double* M = g.data(id.momentum_source);
  std::fill_n(B, cells, 0.0);
  std::fill_n(M, 3 * cells, 0.0);
  spread_to_cells<4>(
      gc.weights.data(), n, threads,
      [&](std::size_t i, int k, double* sum) {
        const double b = gc.weights[i].w[k] * gc.beta[i];
        sum[0] += b, sum[1] += b * v[i].x(), sum[2] += b * v[i].y(), sum[3] += b * v[i].z();
      },
      [&](std::uint32_t c, const double* sum) {
        B[c] += sum[0], M[3 * std::size_t{c}] += sum[1], M[3 * std::size_t{c} + 1] += sum[2],
            M[3 * std::size_t{c} + 2] += sum[3];
      });
}

void apply_gas_forces(State& st, int threads) {
  GridFields& g = *st.grid;
  const GasFieldIds id = find_gas_fields(g);
  GasCoupling& gc = st.gas;
  const std::size_t n = st.particles.size(), cells = g.spec().cell_count();
  if (gc.weights.size() != n || gc.beta.size() != n)
    throw std::logic_error("apply_gas_forces before couple_particles_to_gas");
  const Vec3* v = st.particles.velocity();
  const double* r = st.particles.radius();
  const double* u = g.data(id.velocity);
  const double* gradp = g.data(id.pressure_gradient);
  double* drag = g.data(id.drag);
  std::fill_n(drag, 3 * cells, 0.0);
  gc.force.resize(n);
  gc.drag.resize(n);
  parallel_ranges(n, threads, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t i = lo; i < hi; ++i) {
      const CellWeights& w = gc.weights[i];
      double ug[3], gp[3];
      gather<3>(u, w, ug);
      gather<3>(gradp, w, gp);
      const double vol = 4.0 / 3.0 * kPi * r[i] * r[i] * r[i];
      gc.drag[i] = gc.beta[i] * (Vec3(ug[0], ug[1], ug[2]) - v[i]);
      gc.force[i] = gc.drag[i] - vol * Vec3(gp[0], gp[1], gp[2]);
    }
  });
  spread_to_cells<3>(
      gc.weights.data(), n, threads,
      [&](std::size_t i, int k, double* sum) {
        for (int c = 0; c < 3; ++c) sum[c] += gc.weights[i].w[k] * gc.drag[i][c];
      },
      [&](std::uint32_t c, const double* sum) {
        for (std::size_t d = 0; d < 3; ++d) drag[3 * std::size_t{c} + d] += sum[d];
      });
}

}  // namespace granflow
