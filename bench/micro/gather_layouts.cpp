// Micro-benchmark of the pair gather of the contact loop alone
// (granflow/contact_drivers.hpp, apply_pair_contacts), three ways over one
// synthetic pair list roughly shaped like the reference bed's (30,000 particles, about
// 120,000 candidate pairs, partners 1-20 and 1-300 places further in index, 57% touching):
//   scalar: the loop as the core has it, per-field arrays of 3-vectors;
//   simd:   the same loop with `#pragma omp simd`, which GCC 12 turns into
//           AVX-512 gathers once every pointer is __restrict;
//   packed: a 64-byte record per particle (x, r, v, m) and a 32-byte one
//           (w and the species), a packed layout like the hand kernel's.
// It answers one question for docs/performance.md: would a vectorised gather
// or a packed record make the gather itself cheaper on this machine?
//   g++ -std=c++20 -O2 -march=native -fopenmp-simd -fno-math-errno -fno-trapping-math
//       bench/micro/gather_layouts.cpp -o /tmp/gather_layouts && /tmp/gather_layouts
// (one line; an argument sets the particle count, 30,000 by default, with
// 4.3 candidate pairs a particle). Each round prints ns per touching pair for
// each way; compare within a round, the machine's speed drifts between rounds.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstddef>
#include <cstdio>
#include <vector>
#include <random>
#include <chrono>
struct alignas(64) Batch {
  double dx[64], dy[64], dz[64], vx[64], vy[64], vz[64], wx[64], wy[64], wz[64], ri[64], rj[64], mi[64], mj[64], h0[64],
      h1[64], h2[64];
  int coef[64];
};
#define BODY                                         \
  const std::uint32_t k = inner[q];                  \
  const std::uint32_t i = a[k], j = b[k];            \
  const double ri = r[i], rj = r[j];                 \
  B.dx[q] = xd[3 * i] - xd[3 * j];                   \
  B.dy[q] = xd[3 * i + 1] - xd[3 * j + 1];           \
  B.dz[q] = xd[3 * i + 2] - xd[3 * j + 2];           \
  B.vx[q] = vd[3 * i] - vd[3 * j];                   \
  B.vy[q] = vd[3 * i + 1] - vd[3 * j + 1];           \
  B.vz[q] = vd[3 * i + 2] - vd[3 * j + 2];           \
  B.wx[q] = ri * wd[3 * i] + rj * wd[3 * j];         \
  B.wy[q] = ri * wd[3 * i + 1] + rj * wd[3 * j + 1]; \
  B.wz[q] = ri * wd[3 * i + 2] + rj * wd[3 * j + 2]; \
  B.ri[q] = ri;                                      \
  B.rj[q] = rj;                                      \
  B.mi[q] = m[i];                                    \
  B.mj[q] = m[j];                                    \
  B.h0[q] = hist[3 * k];                             \
  B.h1[q] = hist[3 * k + 1];                         \
  B.h2[q] = hist[3 * k + 2];                         \
  B.coef[q] = pidx[s[i] * ns + s[j]];
#define ARGS                                                                                               \
  Batch &__restrict B, const std::uint32_t *__restrict inner, const std::uint32_t *__restrict a,           \
      const std::uint32_t *__restrict b, const double *__restrict xd, const double *__restrict vd,         \
      const double *__restrict wd, const double *__restrict r, const double *__restrict m,                 \
      const std::int32_t *__restrict s, const int *__restrict pidx, int ns, const double *__restrict hist, \
      std::size_t nq
__attribute__((noinline)) void gather_simd(ARGS) {
#pragma omp simd
  for (std::size_t q = 0; q < nq; ++q) {
    BODY
  }
}
__attribute__((noinline, optimize("no-tree-vectorize"))) void gather_scalar(ARGS) {
  for (std::size_t q = 0; q < nq; ++q) {
    BODY
  }
}
struct alignas(64) Rec {
  double x[3];
  double r;
  double v[3];
  double m;
};
struct alignas(32) Spin {
  double w[3];
  std::int64_t s;
};
__attribute__((noinline, optimize("no-tree-vectorize"))) void gather_packed(
    Batch& __restrict B, const std::uint32_t* __restrict inner, const std::uint32_t* __restrict a,
    const std::uint32_t* __restrict b, const Rec* __restrict P, const Spin* __restrict S, const int* __restrict pidx,
    int ns, const double* __restrict hist, std::size_t nq) {
  for (std::size_t q = 0; q < nq; ++q) {
    const std::uint32_t k = inner[q];
    const std::uint32_t i = a[k], j = b[k];
    const Rec& pi = P[i];
    const Rec& pj = P[j];
    const Spin& si = S[i];
    const Spin& sj = S[j];
    const double ri = pi.r, rj = pj.r;
    B.dx[q] = pi.x[0] - pj.x[0];
    B.dy[q] = pi.x[1] - pj.x[1];
    B.dz[q] = pi.x[2] - pj.x[2];
    B.vx[q] = pi.v[0] - pj.v[0];
    B.vy[q] = pi.v[1] - pj.v[1];
    B.vz[q] = pi.v[2] - pj.v[2];
    B.wx[q] = ri * si.w[0] + rj * sj.w[0];
    B.wy[q] = ri * si.w[1] + rj * sj.w[1];
    B.wz[q] = ri * si.w[2] + rj * sj.w[2];
    B.ri[q] = ri;
    B.rj[q] = rj;
    B.mi[q] = pi.m;
    B.mj[q] = pj.m;
    B.h0[q] = hist[3 * k];
    B.h1[q] = hist[3 * k + 1];
    B.h2[q] = hist[3 * k + 2];
    B.coef[q] = pidx[si.s * ns + sj.s];
  }
}
double sink(const Batch& B, size_t nq) {
  double t = 0;
  for (size_t q = 0; q < nq; ++q) t += B.dx[q] + B.wz[q] + B.h2[q] + B.coef[q];
  return t;
}
int main(int argc, char** argv) {
  const size_t n = argc > 1 ? atol(argv[1]) : 30000, np = n * 43 / 10;
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(3 * n), v(3 * n), w(3 * n), r(n), m(n);
  std::vector<int32_t> s(n);
  for (size_t i = 0; i < 3 * n; ++i) {
    x[i] = u(g);
    v[i] = u(g);
    w[i] = u(g);
  }
  for (size_t i = 0; i < n; ++i) {
    r[i] = u(g);
    m[i] = u(g);
    s[i] = i % 4 == 0;
  }
  std::vector<uint32_t> a, b;
  for (uint32_t i = 0; i < n && a.size() < np; ++i) {
    for (int c = 0; c < 4; ++c) {
      uint32_t j = i + 1 + (uint32_t)(u(g) * (c < 2 ? 20 : 300));
      if (j < n) {
        a.push_back(i);
        b.push_back(j);
      }
    }
  }
  std::vector<uint32_t> inner;
  for (uint32_t k = 0; k < a.size(); ++k)
    if (u(g) < 0.57) inner.push_back(k);
  std::vector<double> hist(3 * a.size(), 0.5);
  int pidx[4] = {0, 1, 1, 2};
  std::vector<Rec> P(n);
  std::vector<Spin> S(n);
  for (size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      P[i].x[d] = x[3 * i + d];
      P[i].v[d] = v[3 * i + d];
      S[i].w[d] = w[3 * i + d];
    }
    P[i].r = r[i];
    P[i].m = m[i];
    S[i].s = s[i];
  }
  Batch B;
  const int iters = n > 100000 ? 10 : 200;
  double t = 0;
  for (int rep = 0; rep < 3; ++rep)
    for (int mode = 0; mode < 3; ++mode) {
      auto t0 = std::chrono::steady_clock::now();
      for (int it = 0; it < iters; ++it)
        for (size_t st = 0; st < inner.size(); st += 64) {
          size_t nq = std::min<size_t>(64, inner.size() - st);
          if (mode == 2)
            gather_packed(B, inner.data() + st, a.data(), b.data(), P.data(), S.data(), pidx, 2, hist.data(), nq);
          else if (mode)
            gather_simd(B, inner.data() + st, a.data(), b.data(), x.data(), v.data(), w.data(), r.data(), m.data(),
                        s.data(), pidx, 2, hist.data(), nq);
          else
            gather_scalar(B, inner.data() + st, a.data(), b.data(), x.data(), v.data(), w.data(), r.data(), m.data(),
                          s.data(), pidx, 2, hist.data(), nq);
          t += sink(B, 1);
        }
      double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      printf("%s: %.2f ns per contact\n",
             mode == 2 ? "packed"
             : mode    ? "simd"
                       : "scalar",
             dt / iters / inner.size() * 1e9);
    }
  printf("%g\n", t);
}
