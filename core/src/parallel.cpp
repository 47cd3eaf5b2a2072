#include "granflow/parallel.hpp"

#include <array>
#include <exception>
#include <vector>

#ifdef GRANFLOW_HAVE_OPENMP
#include <omp.h>
#endif

namespace granflow {

int hardware_threads() {
#ifdef GRANFLOW_HAVE_OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context) {
  if (blocks <= 0) return;
  // One slot per block, on the stack for the usual few blocks (this runs
  // several times a step: a heap allocation fewer each time), on the heap
  // for more.
  constexpr int kOnStack = 64;
  std::array<std::exception_ptr, kOnStack> local;
  std::vector<std::exception_ptr> many(blocks > kOnStack ? static_cast<std::size_t>(blocks) : 0);
  std::exception_ptr* errors = blocks > kOnStack ? many.data() : local.data();
  auto guarded = [&](int b) {
    try {
      body(context, b);
    } catch (...) {  // an exception must not leave an OpenMP region
      errors[b] = std::current_exception();
    }
  };
#ifdef GRANFLOW_HAVE_OPENMP
  if (threads > 1 && blocks > 1) {
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int b = 0; b < blocks; ++b) guarded(b);
  } else {
    for (int b = 0; b < blocks; ++b) guarded(b);
  }
#else
  (void)threads;
  for (int b = 0; b < blocks; ++b) guarded(b);
#endif
  for (int b = 0; b < blocks; ++b)  // the first block's error, whichever thread ran it
    if (errors[b]) std::rethrow_exception(errors[b]);
}

}  // namespace granflow
