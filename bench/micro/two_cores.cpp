// What two threads can give on this machine, apart from granflow: the same
// work on 1 and on 2 threads, each thread on its own data, three kinds of
// loop: compute-bound (eight multiply-add chains in registers), a stream over
// 64 MB (read and write), and the same stream over 384 KB (in cache). A
// ratio near 2 says the two cores do not slow each other for that kind of
// work (docs/performance.md, "Two threads on this machine"). Last, what the
// threads of a parallel loop pay to hand data over: the round trip of a
// cache line between two threads (each waits for the other's write), which
// the loops above never do.
//   g++ -O2 -march=native -pthread bench/micro/two_cores.cpp -o /tmp/two_cores && /tmp/two_cores
//   /tmp/two_cores round-trip      (the last figure only, in about a second)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>
static double compute(long n) {
  double a0 = 1, a1 = 1.1, a2 = 1.2, a3 = 1.3, a4 = 1.4, a5 = 1.5, a6 = 1.6, a7 = 1.7;
  for (long i = 0; i < n; ++i) {
    a0 = a0 * 0.999999 + 1e-7;
    a1 = a1 * 0.999999 + 1e-7;
    a2 = a2 * 0.999999 + 1e-7;
    a3 = a3 * 0.999999 + 1e-7;
    a4 = a4 * 0.999999 + 1e-7;
    a5 = a5 * 0.999999 + 1e-7;
    a6 = a6 * 0.999999 + 1e-7;
    a7 = a7 * 0.999999 + 1e-7;
  }
  return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
}
static double stream(std::vector<double>& v, int reps) {
  double s = 0;
  for (int r = 0; r < reps; ++r)
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = v[i] * 1.0000001 + 1e-9;
      s += v[i];
    }
  return s;
}
template <class F>
double timed(int threads, F f) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> ts;
  for (int t = 0; t < threads; ++t) ts.emplace_back(f);
  for (auto& t : ts) t.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// Round trip of one cache line between two threads, in ns: thread 0 writes
// odd values, thread 1 answers with the next even one.
static double ping_pong(long rounds) {
  alignas(64) static std::atomic<long> flag{0};
  flag = 0;
  auto t0 = std::chrono::steady_clock::now();
  std::thread other([&] {
    for (long k = 0; k < rounds; ++k) {
      while (flag.load(std::memory_order_acquire) != 2 * k + 1) {}
      flag.store(2 * k + 2, std::memory_order_release);
    }
  });
  for (long k = 0; k < rounds; ++k) {
    flag.store(2 * k + 1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 2 * k + 2) {}
  }
  other.join();
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / rounds;
}
int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "round-trip") {  // only the last figure
    std::printf("cache line round trip between the two threads: %.0f ns\n", ping_pong(2000000));
    return 0;
  }
  volatile double sink = 0;
  for (int round = 0; round < 2; ++round) {
    double c1 = timed(1, [&] { sink = compute(400000000); }), c2 = timed(2, [&] { sink = compute(400000000); });
    // Each thread streams over its own vector of `size` doubles, `reps` times.
    auto streaming = [&](std::size_t size, int reps) {
      return [&sink, size, reps] {
        std::vector<double> v(size, 1.0);
        sink = stream(v, reps);
      };
    };
    double m1 = timed(1, streaming(8 << 20, 40)), m2 = timed(2, streaming(8 << 20, 40));
    double l1 = timed(1, streaming(48 << 10, 6000)), l2 = timed(2, streaming(48 << 10, 6000));
    std::printf("compute: 1 thread %.2f s, 2 threads (twice the work) %.2f s -> x%.2f\n", c1, c2, 2 * c1 / c2);
    std::printf("stream 64 MB: 1 thread %.2f s, 2 threads %.2f s -> x%.2f (%.1f GB/s on 1)\n", m1, m2, 2 * m1 / m2,
                40 * 2 * 64 * 1.048576e6 / m1 / 1e9);
    std::printf("in-cache 384 KB: 1 thread %.2f s, 2 threads %.2f s -> x%.2f\n", l1, l2, 2 * l1 / l2);
    std::printf("cache line round trip between the two threads: %.0f ns\n", ping_pong(2000000));
  }
}
