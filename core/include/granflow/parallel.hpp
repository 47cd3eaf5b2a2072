// Threads for the particle loops (a thread team of the core's own, in
// core/src/parallel.cpp, so a plugin needs no threading flags; OpenMP, where
// built in, only gives the default thread count). Work is cut into contiguous
// blocks that are fixed by the thread count alone, and every block is summed
// in a fixed order, so a run gives identical results run to run for a given
// thread count.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace granflow {

// The number of threads OpenMP would use here (1 without OpenMP).
int hardware_threads();

// A call's place in the source, for the opt-in timing of the calls below.
// The wrappers take it as a default argument (`site = {}`), and the
// constructor's own defaults are the builtins that give the place of the
// call the default was used in: the wrapper's caller. (Not
// std::source_location: clang 14, which the checks and the fuzz build use,
// has none with libstdc++; and GCC 12 gives a builtin nested in a default
// argument's braces the default's own place, not the caller's.)
struct CallSite {
  CallSite(const char* file_ = __builtin_FILE(), int line_ = __builtin_LINE(),
           const char* function_ = __builtin_FUNCTION())
      : file(file_), line(line_), function(function_) {}
  const char* file;
  int line;  // 0: not known
  const char* function;
};

// Runs body(block) for block = 0 .. blocks-1 on up to `threads` threads
// (block b on thread b % threads). An exception thrown by a block is
// rethrown here after all blocks have finished (the first one in block order).
void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context, const CallSite& site);
void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context);  // (site unknown)

template <class F>
void parallel_blocks(int blocks, int threads, F&& f, const CallSite& site = {}) {
  using Fn = std::remove_reference_t<F>;
  parallel_for_blocks(
      blocks, threads, [](void* c, int b) { (*static_cast<Fn*>(c))(b); },
      const_cast<void*>(static_cast<const void*>(&f)), site);
}

// Opt-in timing of every parallel call by its call site (the environment
// variable GRANFLOW_PROFILE_PARALLEL=1 makes `granflow run` turn it on and
// write the table into timing.txt): how long each call took as its caller
// saw it, the caller's own blocks, and the slowest other thread's blocks,
// summed over the calls. Off, a call pays one relaxed load and two untaken
// branches a block and two a call.
struct ParallelCallTiming {
  std::string site;  // file:line (function) of the call
  long long calls = 0;
  double call_s = 0, caller_s = 0, others_s = 0;
};
void set_parallel_profiling(bool on);
void reset_parallel_call_timings();
std::vector<ParallelCallTiming> parallel_call_timings();  // the most time first

// Block b of `blocks` contiguous, near-equal parts of [0, n).
inline std::pair<std::size_t, std::size_t> block_range(std::size_t n, int blocks, int b) {
  const auto nb = static_cast<std::size_t>(blocks), ib = static_cast<std::size_t>(b);
  return {n * ib / nb, n * (ib + 1) / nb};
}

// body(begin, end) over `threads` contiguous ranges of [0, n).
template <class F>
void parallel_ranges(std::size_t n, int threads, F&& f, const CallSite& site = {}) {
  if (threads <= 1 || n < 1024) {  // small loops: a thread team costs more than it saves
    f(std::size_t{0}, n);
    return;
  }
  parallel_blocks(
      threads, threads,
      [&](int b) {
        const auto [lo, hi] = block_range(n, threads, b);
        f(lo, hi);
      },
      site);
}

// out[k] = in[k] for k in [0, n), over `threads` ranges (a rebuild's copies).
template <class T>
void parallel_copy(const T* in, std::size_t n, T* out, int threads, const CallSite& site = {}) {
  parallel_ranges(
      n, threads, [&](std::size_t lo, std::size_t hi) { std::copy(in + lo, in + hi, out + lo); }, site);
}

// out[k] = in[order[k]] for k in [0, n), over `threads` ranges (a rebuild's
// reorders: order is a permutation, so every range writes its own places).
template <class T, class Index>
void parallel_gather(const T* in, const Index* order, std::size_t n, T* out, int threads, const CallSite& site = {}) {
  parallel_ranges(
      n, threads,
      [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k < hi; ++k) out[k] = in[order[k]];
      },
      site);
}

// body(c) for c = 0 .. chunks-1, chunks of a size fixed apart from the
// thread count (so that per-chunk sums are the same at any count), handed to
// the threads in contiguous runs, as parallel_ranges hands out particles: a
// thread reads what its own particle passes wrote (handed out in turn, half
// of them would come from the other core's cache).
template <class F>
void parallel_chunks(std::size_t chunks, int threads, F&& f, const CallSite& site = {}) {
  const int teams = chunks > 1 ? std::min(threads, static_cast<int>(chunks)) : 1;
  parallel_blocks(
      teams, teams,
      [&](int t) {
        const auto [c0, c1] = block_range(chunks, teams, t);
        for (std::size_t c = c0; c < c1; ++c) f(c);
      },
      site);
}

}  // namespace granflow
