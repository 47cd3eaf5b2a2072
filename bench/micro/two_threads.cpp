// Micro-benchmark: what a second thread adds on this machine, by the kind of
// work, through the core's own thread team (granflow/parallel.hpp). Each
// test gives every thread the same work, so on two separate cores the time
// per call stays what one thread takes; where the two threads share a
// core's resources it doubles. For docs/performance.md: what a parallel call
// costs, and whether the step's memory passes could scale:
//   fork-join   an empty body: the cost of one parallel call (libgomp's);
//   spin pair   the same through a minimal team of two (one atomic to start
//               the worker, one to say it is done, both spinning): the
//               floor a thread team of our own could reach here;
//   loads       a sum over an array of its own per thread (eight independent
//               AVX-512 accumulators: bound by the loads), at 16 KB (L1),
//               512 KB (L2) and 2 MB (L3) per thread;
//   latency     one chain of dependent multiply-adds per thread (bound by the
//               latency, as the contact law's gathers and divisions are).
// Built by hand (one line; AVX-512 needed):
//   g++ -std=c++20 -O2 -march=native -I core/include bench/micro/two_threads.cpp
//       -L build/lib -lgranflow_core -Wl,-rpath,$PWD/build/lib -pthread -o /tmp/two_threads && /tmp/two_threads
// Run it on an otherwise idle machine; it prints two rounds.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

#include <immintrin.h>

#include "granflow/parallel.hpp"

namespace {

volatile double g_sink = 0;

template <class F>
double us_per_call(int threads, int calls, F&& body) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < calls; ++k) granflow::parallel_blocks(threads, threads, body);
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / calls;
}

// (intrinsics: GCC 12 kept an array of vector accumulators in memory, which
// made the loop bound by store forwarding instead of loads)
double sum_loads(const double* p, std::size_t n, int repeats) {
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0, s4 = s0, s5 = s0, s6 = s0, s7 = s0;
  for (int r = 0; r < repeats; ++r)
    for (std::size_t i = 0; i + 64 <= n; i += 64) {
      s0 = _mm512_add_pd(s0, _mm512_loadu_pd(p + i));
      s1 = _mm512_add_pd(s1, _mm512_loadu_pd(p + i + 8));
      s2 = _mm512_add_pd(s2, _mm512_loadu_pd(p + i + 16));
      s3 = _mm512_add_pd(s3, _mm512_loadu_pd(p + i + 24));
      s4 = _mm512_add_pd(s4, _mm512_loadu_pd(p + i + 32));
      s5 = _mm512_add_pd(s5, _mm512_loadu_pd(p + i + 40));
      s6 = _mm512_add_pd(s6, _mm512_loadu_pd(p + i + 48));
      s7 = _mm512_add_pd(s7, _mm512_loadu_pd(p + i + 56));
    }
  const __m512d t = _mm512_add_pd(_mm512_add_pd(_mm512_add_pd(s0, s1), _mm512_add_pd(s2, s3)),
                                  _mm512_add_pd(_mm512_add_pd(s4, s5), _mm512_add_pd(s6, s7)));
  return _mm512_reduce_add_pd(t);
}

// A worker that runs when `start` moves on and stores the same value in
// `done`: one fork-join is a line from the main thread and a line back.
double spin_pair_us(int calls) {
  alignas(64) std::atomic<long> start{0};
  alignas(64) std::atomic<long> done{0};
  std::thread worker([&] {
    for (long seen = 0;;) {
      long g;
      while ((g = start.load(std::memory_order_acquire)) == seen) __builtin_ia32_pause();
      if (g < 0) return;
      seen = g;
      g_sink = g_sink + 1;
      done.store(g, std::memory_order_release);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 1; k <= calls; ++k) {
    start.store(k, std::memory_order_release);
    g_sink = g_sink + 2;
    while (done.load(std::memory_order_acquire) != k) __builtin_ia32_pause();
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / calls;
  start.store(-1, std::memory_order_release);
  worker.join();
  return us;
}

}  // namespace

int main() {
  for (int round = 1; round <= 2; ++round) {
    std::printf("round %d          1 thread   2 threads (us per call; each thread the same work)\n", round);
    auto row = [](const char* what, double one, double two) {
      std::printf("%-16s %9.2f %11.2f   x%.2f\n", what, one, two, two / one);
    };
    auto empty = [](int b) { g_sink = g_sink + b; };
    std::printf("%-16s %9.2f %11.2f\n", "fork-join", us_per_call(1, 20000, empty), us_per_call(2, 20000, empty));
    std::printf("%-16s %9s %11.2f\n", "spin pair", "", spin_pair_us(200000));
    for (std::size_t kb : {16, 512, 2048}) {
      // (aligned to lines: a 64-byte load across two lines costs two, and
      // std::vector's 16-byte alignment made one thread's array twice as slow)
      const std::size_t n = kb * 128;
      std::unique_ptr<double, decltype(&std::free)> a[2] = {
          {static_cast<double*>(std::aligned_alloc(64, n * sizeof(double))), &std::free},
          {static_cast<double*>(std::aligned_alloc(64, n * sizeof(double))), &std::free}};
      for (auto& p : a) std::fill_n(p.get(), n, 1.0);
      const int repeats = static_cast<int>(65536 / kb);  // 64 MB read per thread and call
      auto loads = [&](int b) { g_sink = g_sink + sum_loads(a[b].get(), n, repeats); };
      char name[32];
      std::snprintf(name, sizeof name, "loads, %zu KB", kb);
      row(name, us_per_call(1, 50, loads), us_per_call(2, 50, loads));
    }
    auto latency = [](int b) {
      double x = 1.0 + 1e-9 * b;
      for (int i = 0; i < 4000000; ++i) x = x * 0.999999999 + 1e-9;
      g_sink = g_sink + x;
    };
    row("latency", us_per_call(1, 20, latency), us_per_call(2, 20, latency));
  }
}
