// The SIMD drivers of the shared contact loop (granflow/contact_loop.hpp
// says what they compute and what a law provides): the tangential force of
// one contact without branches, the per-block scratch, the batch
// computation, and the two loops over particle pairs and particle-wall
// contacts. Included by contact_loop.hpp; a law author reads that one.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#include "granflow/contact_loop.hpp"
#include "granflow/errors.hpp"
#include "granflow/parallel.hpp"
#include "granflow/state.hpp"

namespace granflow {

// The tangential force of one contact, in plain components so that a loop
// over a batch of contacts vectorises: updates the spring (h0, h1, h2) and
// returns F_t in (fx, fy, fz). Written without branches (selects instead):
// about half of the contacts of a shaken bed slide, so a branch on sliding
// would be mispredicted at random.
//   rotate: xi <- (xi - (xi.n) n) |xi| / |xi - (xi.n) n|
//   xi <- xi + v_t dt;  F_t = -k_t xi - eta_t v_t
//   |F_t| > mu |F_n|:  F_t <- mu |F_n| F_t / |F_t|,  xi <- -(F_t + eta_t v_t) / k_t
//   mu = 0: no force and no spring.
[[gnu::always_inline]] inline void tangential_force(const ContactCoefficients& c, double nx, double ny, double nz,
                                                    double vtx, double vty, double vtz, double dt, double& h0,
                                                    double& h1, double& h2, double& fx, double& fy, double& fz) {
  const double len2 = h0 * h0 + h1 * h1 + h2 * h2;
  const double xn = h0 * nx + h1 * ny + h2 * nz;
  double x0 = h0 - xn * nx, x1 = h1 - xn * ny, x2 = h2 - xn * nz;
  const double rot2 = x0 * x0 + x1 * x1 + x2 * x2;
  // (every quotient is computed, then selected: a conditional division would
  // be a branch and stop the loop from vectorising)
  const double ratio = std::sqrt(len2 / std::max(rot2, 1e-300));
  const double keep_len = rot2 > 0 ? ratio : 0.0;
  x0 = x0 * keep_len + vtx * dt;
  x1 = x1 * keep_len + vty * dt;
  x2 = x2 * keep_len + vtz * dt;
  const double d0 = c.eta_t * vtx, d1 = c.eta_t * vty, d2 = c.eta_t * vtz;
  fx = -c.kt * x0 - d0;
  fy = -c.kt * x1 - d1;
  fz = -c.kt * x2 - d2;
  const double limit = c.mu * std::fabs(c.fn), f2 = fx * fx + fy * fy + fz * fz;
  const bool slide = f2 > limit * limit;
  const double capped = limit / std::sqrt(std::max(f2, 1e-300));
  const double scale = slide ? capped : 1.0;
  fx *= scale;
  fy *= scale;
  fz *= scale;
  const double inv = 1.0 / std::max(c.kt, 1e-300);
  const double inv_kt = c.kt > 0 ? inv : 0.0;
  const double keep = c.mu > 0 ? 1.0 : 0.0;
  h0 = keep * (slide ? -(fx + d0) * inv_kt : x0);
  h1 = keep * (slide ? -(fy + d1) * inv_kt : x1);
  h2 = keep * (slide ? -(fz + d2) * inv_kt : x2);
}

// Per-block buffers of a contact loop, kept between steps (no allocation in
// the step loop) and aligned apart so two threads never share a cache line.
struct ContactScratch {
  static constexpr std::size_t kBatch = 64;
  struct Deferred {
    std::uint32_t j;
    double f[3], nxft[3];
  };
  // One batch of touching pairs in structure-of-arrays form: gathered, then
  // computed in a loop without gathers or branches (SIMD), then scattered.
  struct alignas(64) Batch {
    double dx[kBatch], dy[kBatch], dz[kBatch];              // x_i - x_j
    double vx[kBatch], vy[kBatch], vz[kBatch];              // v_i - v_j
    double wx[kBatch], wy[kBatch], wz[kBatch];              // r_i w_i + r_j w_j
    double ri[kBatch], rj[kBatch], mi[kBatch], mj[kBatch];  // radii and collisional masses of i and j
    double wall_overlap[kBatch];                            // walls: r_i - (x_i - p) . n
    double h0[kBatch], h1[kBatch], h2[kBatch];              // tangential spring, updated in place
    double memory[kMaxContactMemory][kBatch];               // the law's own values (memory_of<Law>()), in place
    double fx[kBatch], fy[kBatch], fz[kBatch];              // force on i
    double tx[kBatch], ty[kBatch], tz[kBatch];              // n x F_t
    int coef[kBatch];                                       // index into the law's coefficient table
  };
  // A block's batch in whole pages of its own, not inside the blocks' array:
  // there, on 2 threads, block 1's law pass ran 10-13% slower than block 0's
  // for the same work, and the slowness moved with the buffer when the
  // blocks swapped buffers (docs/performance.md, step 13); not seen on 1
  // thread. Allocated with its block, so no allocation in the step loop.
  struct alignas(4096) PageBatch {
    Batch b;
  };
  struct alignas(64) Block {
    std::vector<std::uint32_t> inner;  // the touching pairs
    std::vector<Deferred> deferred;
    std::unique_ptr<PageBatch> batch = std::make_unique<PageBatch>();
  };
  struct alignas(64) WallBlock {
    std::vector<std::uint64_t> now;       // per particle of the block: a bit per wall touched
    std::vector<std::uint64_t> touching;  // particle index * 64 + wall
    std::unique_ptr<PageBatch> batch = std::make_unique<PageBatch>();
  };
  std::vector<Block> blocks;
  std::vector<WallBlock> wall_blocks;
};

// The per-contact computation of a batch: contact geometry, the law's
// coefficients (Law::coefficients(coef, kinematics[, memory]), inlined), the tangential
// spring, and the force and n x F_t of each contact. For particle pairs
// (dx, dy, dz) is x_i - x_j; for walls (kWall) it is the wall's unit normal,
// wall_overlap holds the overlap, the wall's mass is infinite and its radius zero.
template <class Law, bool kWall, class Coef>
[[gnu::always_inline]] inline void contact_batch(ContactScratch::Batch& B, const Coef* coef, std::size_t count,
                                                 double dt) {
  const int* ci = B.coef;
  constexpr int kM = memory_of<Law>();
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    double nx, ny, nz;
    ContactKinematics c;
    if constexpr (kWall) {
      nx = B.dx[q], ny = B.dy[q], nz = B.dz[q];
      c.delta = B.wall_overlap[q];
      c.m_eff = B.mi[q];
      c.r_eff = B.ri[q];
    } else {
      const double dist = std::sqrt(B.dx[q] * B.dx[q] + B.dy[q] * B.dy[q] + B.dz[q] * B.dz[q]);
      const double inv = 1.0 / dist;
      nx = B.dx[q] * inv, ny = B.dy[q] * inv, nz = B.dz[q] * inv;
      c.delta = B.ri[q] + B.rj[q] - dist;
      c.m_eff = B.mi[q] * B.mj[q] / (B.mi[q] + B.mj[q]);
      c.r_eff = B.ri[q] * B.rj[q] / (B.ri[q] + B.rj[q]);
    }
    // v = v_i - v_j - (r_i w_i + r_j w_j) x n
    const double ux = B.vx[q] - (B.wy[q] * nz - B.wz[q] * ny);
    const double uy = B.vy[q] - (B.wz[q] * nx - B.wx[q] * nz);
    const double uz = B.vz[q] - (B.wx[q] * ny - B.wy[q] * nx);
    c.vn = ux * nx + uy * ny + uz * nz;
    ContactCoefficients cc;
    if constexpr (kM == 0) {
      cc = Law::coefficients(coef[ci[q]], c);  // a gather from the law's small table
    } else {
      ContactMemory<kM> mem;
      for (int k = 0; k < kM; ++k) mem.value[k] = B.memory[k][q];
      cc = Law::coefficients(coef[ci[q]], c, mem);
      for (int k = 0; k < kM; ++k) B.memory[k][q] = mem.value[k];
    }
    double fx, fy, fz;
    tangential_force(cc, nx, ny, nz, ux - c.vn * nx, uy - c.vn * ny, uz - c.vn * nz, dt, B.h0[q], B.h1[q], B.h2[q], fx,
                     fy, fz);
    B.tx[q] = ny * fz - nz * fy;
    B.ty[q] = nz * fx - nx * fz;
    B.tz[q] = nx * fy - ny * fx;
    B.fx[q] = cc.fn * nx + fx;
    B.fy[q] = cc.fn * ny + fy;
    B.fz[q] = cc.fn * nz + fz;
  }
}

// Two passes per block of the neighbour list (see neighbors.hpp):
//  1. over all candidate pairs, scalar and without branches: which touch.
//     Their indices are compacted into one list; a contact that ended has its
//     history dropped (a rare, well-predicted branch).
//  2. the contact law over the touching pairs only, a batch at a time
//     (contact_batch). Forces on a pair's second particle when it lies in a
//     later block are deferred and added after all blocks, in block order: no
//     atomics, and the same sums run to run.
// Table: const Coef* pair_table() const;  int pair_index(int species_i, int species_j) const;
// Law:   static ContactCoefficients coefficients(const Coef&, const ContactKinematics&[, ContactMemory<N>&])
template <class Law, class Table>
void apply_pair_contacts(State& st, double dt, const Table& table, ContactScratch& scratch) {
  constexpr int kM = memory_of<Law>();
  const auto* coef = table.pair_table();
  auto& P = st.particles;
  const Vec3* x = P.position();
  const Vec3* v = P.velocity();
  const Vec3* w = P.angular_velocity();
  Vec3* F = P.force();
  Vec3* T = P.torque();
  const double* r = P.radius();
  const double* m = P.mass_collision();
  const std::int32_t* s = P.species();
  const std::uint32_t* a = st.neighbors.first();
  const std::uint32_t* b = st.neighbors.second();
  double* hist = st.contact_history.data();
  std::uint8_t* touching = st.contact_history.in_contact();
  const auto& blocks = st.neighbors.blocks();
  const auto stride = static_cast<std::size_t>(st.contact_history.width());  // (at least kSpringWidth + kM)
  if (stride < std::size_t{kSpringWidth + kM})
    throw RunError("the contact history holds " + std::to_string(stride) +
                   " values per contact; the contact law needs " + std::to_string(kSpringWidth + kM) +
                   " (request_neighbors at setup)");
  const int nb = static_cast<int>(blocks.size());
  scratch.blocks.resize(blocks.size());
  if (st.neighbors.size() == 0) return;

  parallel_blocks(nb, st.neighbors.blocks_wanted(), [&](int ib) {
    const auto& blk = blocks[static_cast<std::size_t>(ib)];
    auto& sc = scratch.blocks[static_cast<std::size_t>(ib)];
    const std::size_t count = blk.pair_end - blk.pair_begin;
    sc.inner.resize(count + 1);
    std::uint32_t* inner = sc.inner.data();
    // 1. Which pairs touch now, compacted into one list (branch-free); a
    // contact that ended has its history dropped (rare, well predicted).
    // Scalar on purpose: vectorised, it needs gathers of the two particles'
    // positions and radii, slower than scalar loads on the AMD EPYC we
    // measure on; fused with the compaction it saves a pass over the
    // candidates too (x1.05-1.08, docs/performance.md).
    const auto* xd = reinterpret_cast<const double*>(x);  // Vec3 is three packed doubles
    const double* rd = r;
    const std::uint32_t* A = a + blk.pair_begin;
    const std::uint32_t* Bj = b + blk.pair_begin;
    std::uint8_t* now = touching + blk.pair_begin;
    const std::size_t k0 = blk.pair_begin;
    std::size_t ni = 0;
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t i = A[q], j = Bj[q];
      const double dx = xd[3 * i] - xd[3 * j], dy = xd[3 * i + 1] - xd[3 * j + 1], dz = xd[3 * i + 2] - xd[3 * j + 2];
      const double rs = rd[i] + rd[j];
      const std::uint8_t touch = dx * dx + dy * dy + dz * dz < rs * rs;
      inner[ni] = static_cast<std::uint32_t>(k0 + q);
      ni += touch;
      if (now[q] & !touch) {
        double* h = hist + stride * (k0 + q);
        h[0] = h[1] = h[2] = 0;
        for (int k = 0; k < kM; ++k) h[kSpringWidth + k] = 0;
      }
      now[q] = touch;
    }
    sc.deferred.clear();
    ContactScratch::Batch& B = sc.batch->b;
    const std::uint32_t owned_end = blk.particle_end;
    const auto* vd = reinterpret_cast<const double*>(v);
    const auto* wd = reinterpret_cast<const double*>(w);
    auto* Fd = reinterpret_cast<double*>(F);
    auto* Td = reinterpret_cast<double*>(T);
    for (std::size_t start = 0; start < ni; start += ContactScratch::kBatch) {
      const std::size_t nq = std::min(ContactScratch::kBatch, ni - start);
      // (plain doubles, not Eigen's 2+1-wide Vec3 operations: fewer split
      // loads and stores in these gather and scatter loops)
      for (std::size_t q = 0; q < nq; ++q) {  // gather
        const std::uint32_t k = inner[start + q];
        const std::size_t i = a[k], j = b[k];
        const double *xi = xd + 3 * i, *xj = xd + 3 * j, *vi = vd + 3 * i, *vj = vd + 3 * j;
        const double *wi = wd + 3 * i, *wj = wd + 3 * j;
        const double ri = r[i], rj = r[j];
        B.dx[q] = xi[0] - xj[0], B.dy[q] = xi[1] - xj[1], B.dz[q] = xi[2] - xj[2];
        B.vx[q] = vi[0] - vj[0], B.vy[q] = vi[1] - vj[1], B.vz[q] = vi[2] - vj[2];
        B.wx[q] = ri * wi[0] + rj * wj[0], B.wy[q] = ri * wi[1] + rj * wj[1], B.wz[q] = ri * wi[2] + rj * wj[2];
        B.ri[q] = ri, B.rj[q] = rj, B.mi[q] = m[i], B.mj[q] = m[j];
        const double* h = hist + stride * std::size_t{k};
        B.h0[q] = h[0], B.h1[q] = h[1], B.h2[q] = h[2];
        for (int c = 0; c < kM; ++c) B.memory[c][q] = h[kSpringWidth + c];
        B.coef[q] = table.pair_index(s[i], s[j]);
      }
      contact_batch<Law, false>(B, coef, nq, dt);
      for (std::size_t q = 0; q < nq; ++q) {  // scatter
        const std::uint32_t k = inner[start + q];
        const std::uint32_t i = a[k], j = b[k];
        double* h = hist + stride * std::size_t{k};
        h[0] = B.h0[q], h[1] = B.h1[q], h[2] = B.h2[q];
        for (int c = 0; c < kM; ++c) h[kSpringWidth + c] = B.memory[c][q];
        const double fx = B.fx[q], fy = B.fy[q], fz = B.fz[q], tx = B.tx[q], ty = B.ty[q], tz = B.tz[q];
        double *Fi = Fd + 3 * std::size_t{i}, *Ti = Td + 3 * std::size_t{i};
        const double ri = r[i];
        Fi[0] += fx, Fi[1] += fy, Fi[2] += fz;
        Ti[0] -= ri * tx, Ti[1] -= ri * ty, Ti[2] -= ri * tz;
        if (j < owned_end) {  // (almost always: particles are sorted by cell)
          double *Fj = Fd + 3 * std::size_t{j}, *Tj = Td + 3 * std::size_t{j};
          const double rj = r[j];
          Fj[0] -= fx, Fj[1] -= fy, Fj[2] -= fz;
          Tj[0] -= rj * tx, Tj[1] -= rj * ty, Tj[2] -= rj * tz;
        } else {
          sc.deferred.push_back({j, {fx, fy, fz}, {tx, ty, tz}});
        }
      }
    }
  });
  for (const auto& sc : scratch.blocks)
    for (const auto& d : sc.deferred) {
      F[d.j] -= Vec3(d.f[0], d.f[1], d.f[2]);
      T[d.j] -= r[d.j] * Vec3(d.nxft[0], d.nxft[1], d.nxft[2]);
    }
}

// Particle-wall contacts, in the same two passes: per particle, which walls
// it touches (a bit per wall; a contact that ended has its history dropped),
// then the touching ones a batch at a time. Each block owns a range of
// particles, so forces need no deferral.
// Table: const Coef* wall_table() const (entry k for wall k);  Law as above.
template <class Law, class Table>
void apply_wall_contacts(State& st, double dt, const Table& table, ContactScratch& scratch) {
  auto& P = st.particles;
  const std::size_t nw = st.walls.size(), n = P.size();
  if (nw == 0 || n == 0) return;
  if (nw > 64) throw RunError("at most 64 walls are supported, the scene has " + std::to_string(nw));
  // Wall history rows follow the particles' array order (State::reorder
  // moves them): the spring, then the law's memory.
  constexpr int kM = memory_of<Law>();
  constexpr std::size_t kW = kSpringWidth + kM;
  if (st.wall_history_width != int{kW} || st.wall_history.size() != n * nw * kW) {
    if (st.wall_history_width != int{kW}) st.wall_history.clear();
    st.wall_history_width = int{kW};
    st.wall_history.resize(n * nw * kW, 0.0);  // particles are only appended: old rows keep their place
  }
  if (st.wall_contacts.size() != n) st.wall_contacts.resize(n, 0);
  std::uint64_t* touching = st.wall_contacts.data();
  const Vec3* x = P.position();
  const Vec3* v = P.velocity();
  const Vec3* w = P.angular_velocity();
  Vec3* F = P.force();
  Vec3* T = P.torque();
  const double* r = P.radius();
  const double* m = P.mass_collision();
  double* hist = st.wall_history.data();
  const Wall* walls = st.walls.data();
  const auto* coef = table.wall_table();
  const int threads = st.neighbors.blocks_wanted(), nb = n >= 4096 ? threads : 1;
  scratch.wall_blocks.resize(static_cast<std::size_t>(nb));
  auto history = [&](std::size_t i, std::size_t k) { return hist + (i * nw + k) * kW; };

  parallel_blocks(nb, threads, [&](int ib) {
    auto& sc = scratch.wall_blocks[static_cast<std::size_t>(ib)];
    const auto [lo, hi] = block_range(n, nb, ib);
    // 1a. A bit per wall touched, a wall at a time over tiles of the block's
    // particles (vectorised; locals, not captures, inside the loops). A
    // wall is skipped for a tile whose bounding box lies further from it
    // than the tile's largest radius: particles sorted by cell make a tile
    // a small region, so most tiles are near one or two of a box's six
    // walls, and the scan was instruction bound (6 walls x every particle
    // at every step: 60% of the walls' time in a shaken bed). The skip is
    // conservative (a margin of a millionth of the tile's size for
    // rounding; a box that is not finite skips nothing), so the bits are
    // the same as the full scan's.
    constexpr std::size_t kTile = 64;
    const std::size_t count = hi - lo;
    sc.now.assign(count, 0);
    std::uint64_t* now = sc.now.data();
    const double* xd = reinterpret_cast<const double*>(x) + 3 * lo;
    const double* rd = r + lo;
    for (std::size_t t0 = 0; t0 < count; t0 += kTile) {
      const std::size_t t1 = std::min(count, t0 + kTile);
      double l0 = INFINITY, l1 = INFINITY, l2 = INFINITY, u0 = -INFINITY, u1 = -INFINITY, u2 = -INFINITY, rmax = 0;
      // (a < b ? a : b, the machine's min: std::min's NaN order costs two
      // compares and a blend. A NaN coordinate is left out of the box; its
      // particle touches no wall in the scan either.)
#pragma omp simd reduction(min : l0, l1, l2) reduction(max : u0, u1, u2, rmax)
      for (std::size_t q = t0; q < t1; ++q) {
        const double a = xd[3 * q], b = xd[3 * q + 1], c = xd[3 * q + 2];
        l0 = a < l0 ? a : l0, l1 = b < l1 ? b : l1, l2 = c < l2 ? c : l2;
        u0 = a > u0 ? a : u0, u1 = b > u1 ? b : u1, u2 = c > u2 ? c : u2;
        rmax = rd[q] > rmax ? rd[q] : rmax;
      }
      const double c0 = 0.5 * (l0 + u0), c1 = 0.5 * (l1 + u1), c2 = 0.5 * (l2 + u2);
      const double e0 = 0.5 * (u0 - l0), e1 = 0.5 * (u1 - l1), e2 = 0.5 * (u2 - l2);
      const double margin = rmax + 1e-6 * (rmax + e0 + e1 + e2 + std::abs(c0) + std::abs(c1) + std::abs(c2));
      for (std::size_t k = 0; k < nw; ++k) {
        const double px = walls[k].point.x(), py = walls[k].point.y(), pz = walls[k].point.z();
        const double nx = walls[k].normal.x(), ny = walls[k].normal.y(), nz = walls[k].normal.z();
        const double nearest = (c0 - px) * nx + (c1 - py) * ny + (c2 - pz) * nz -
                               (e0 * std::abs(nx) + e1 * std::abs(ny) + e2 * std::abs(nz));
        if (nearest > margin) continue;  // (false when not finite: the tile is scanned)
#pragma omp simd
        for (std::size_t q = t0; q < t1; ++q) {
          const double d = (xd[3 * q] - px) * nx + (xd[3 * q + 1] - py) * ny + (xd[3 * q + 2] - pz) * nz;
          now[q] |= std::uint64_t{rd[q] > d} << k;
        }
      }
    }
    // 1b. Contacts that ended drop their history; the touching ones are listed.
    sc.touching.clear();
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t i = lo + q;
      std::uint64_t bits = now[q];
      if (std::uint64_t ended = touching[i] & ~bits) {  // rare
        for (; ended; ended &= ended - 1) {
          double* h = history(i, static_cast<std::size_t>(__builtin_ctzll(ended)));
          std::fill_n(h, kW, 0.0);
        }
      }
      touching[i] = bits;
      for (; bits; bits &= bits - 1)
        sc.touching.push_back((std::uint64_t{i} << 6) | static_cast<std::uint64_t>(__builtin_ctzll(bits)));
    }
    ContactScratch::Batch& B = sc.batch->b;
    const std::size_t total = sc.touching.size();
    for (std::size_t start = 0; start < total; start += ContactScratch::kBatch) {
      const std::size_t nq = std::min(ContactScratch::kBatch, total - start);
      for (std::size_t q = 0; q < nq; ++q) {  // gather
        const std::uint64_t e = sc.touching[start + q];
        const std::size_t i = e >> 6, k = e & 63;
        const Wall& wall = walls[k];
        const Vec3 vr = v[i] - wall.velocity, ws = r[i] * w[i];
        B.dx[q] = wall.normal.x(), B.dy[q] = wall.normal.y(), B.dz[q] = wall.normal.z();
        B.vx[q] = vr.x(), B.vy[q] = vr.y(), B.vz[q] = vr.z();
        B.wx[q] = ws.x(), B.wy[q] = ws.y(), B.wz[q] = ws.z();
        B.ri[q] = r[i], B.wall_overlap[q] = r[i] - (x[i] - wall.point).dot(wall.normal), B.mi[q] = m[i];
        const double* h = history(i, k);
        B.h0[q] = h[0], B.h1[q] = h[1], B.h2[q] = h[2];
        for (int c = 0; c < kM; ++c) B.memory[c][q] = h[kSpringWidth + c];
        B.coef[q] = static_cast<int>(k);
      }
      contact_batch<Law, true>(B, coef, nq, dt);
      for (std::size_t q = 0; q < nq; ++q) {  // scatter
        const std::uint64_t e = sc.touching[start + q];
        const std::size_t i = e >> 6, k = e & 63;
        double* h = history(i, k);
        h[0] = B.h0[q], h[1] = B.h1[q], h[2] = B.h2[q];
        for (int c = 0; c < kM; ++c) h[kSpringWidth + c] = B.memory[c][q];
        F[i] += Vec3(B.fx[q], B.fy[q], B.fz[q]);
        T[i] -= r[i] * Vec3(B.tx[q], B.ty[q], B.tz[q]);
      }
    }
  });
}

}  // namespace granflow
