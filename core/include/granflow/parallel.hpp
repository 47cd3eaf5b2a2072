// Threads for the particle loops (OpenMP underneath, hidden in the core so a
// plugin needs no OpenMP flags). Work is cut into contiguous blocks that are
// fixed by the thread count alone, and every block is summed in a fixed order,
// so a run gives identical results run to run for a given thread count.
// Without OpenMP (e.g. the clang fuzz build) the blocks run one after another.
#pragma once
#include <cstddef>
#include <utility>

namespace granflow {

// The number of threads OpenMP would use here (1 without OpenMP).
int hardware_threads();

// Runs body(block) for block = 0 .. blocks-1 on up to `threads` threads
// (block b on thread b % threads). An exception thrown by a block is
// rethrown here after all blocks have finished (the first one in block order).
void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context);

template <class F>
void parallel_blocks(int blocks, int threads, F&& f) {
  using Fn = std::remove_reference_t<F>;
  parallel_for_blocks(
      blocks, threads, [](void* c, int b) { (*static_cast<Fn*>(c))(b); },
      const_cast<void*>(static_cast<const void*>(&f)));
}

// Block b of `blocks` contiguous, near-equal parts of [0, n).
inline std::pair<std::size_t, std::size_t> block_range(std::size_t n, int blocks, int b) {
  const auto nb = static_cast<std::size_t>(blocks), ib = static_cast<std::size_t>(b);
  return {n * ib / nb, n * (ib + 1) / nb};
}

// body(begin, end) over `threads` contiguous ranges of [0, n).
template <class F>
void parallel_ranges(std::size_t n, int threads, F&& f) {
  if (threads <= 1 || n < 1024) {  // small loops: a thread team costs more than it saves
    f(std::size_t{0}, n);
    return;
  }
  parallel_blocks(threads, threads, [&](int b) {
    const auto [lo, hi] = block_range(n, threads, b);
    f(lo, hi);
  });
}

}  // namespace granflow
