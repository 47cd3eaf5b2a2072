#include "granflow/parallel.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <pthread.h>
#include <thread>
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

namespace {

// The core's own thread team for parallel_for_blocks. A parallel call through
// libgomp cost about 3 us here, against 0.55 us for two threads that spin on
// one atomic each way (bench/micro/two_threads.cpp), and a step makes several
// (docs/performance.md). Workers spin for a while after a call, then sleep
// on the generation counter until the next. Block b runs on thread
// b % threads (the caller is thread 0), as before; which thread runs a block
// changes no result anyway. One call at a time: a call from another thread
// while the team is busy, or from inside a block, runs its blocks itself.
class Team {
 public:
  static Team& instance() {
    static Team team;
    return team;
  }
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  // Runs fn(context, b) for every block on `threads` threads; false (nothing
  // run) when the team is taken.
  bool run(int blocks, int threads, void (*fn)(void*, int), void* context) {
    if (in_call_ || forked_.load(std::memory_order_relaxed)) return false;
    std::unique_lock<std::mutex> lock(use_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    if (static_cast<int>(workers_.size()) < threads - 1) {
      // (a thread that cannot be made throws std::system_error to the caller,
      // which stops the run with its message; the workers made so far stay)
      while (static_cast<int>(workers_.size()) < threads - 1) {
        const auto index = static_cast<int>(workers_.size()) + 1;
        const std::uint64_t now = generation_.load(std::memory_order_relaxed);
        workers_.emplace_back([this, index, now] { work(index, now); });
      }
      // More threads than cores: a spinning thread would take the core from
      // the one it waits for, so every wait yields or sleeps at once. (Asked
      // only when the team grows: glibc reads a file under /sys for it.)
      const unsigned cores = std::thread::hardware_concurrency();
      crowded_.store(cores != 0 && workers_.size() + 1 > cores, std::memory_order_relaxed);
    }
    in_call_ = true;
    blocks_ = blocks;
    threads_ = threads;
    fn_ = fn;
    context_ = context;
    pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_seq_cst);  // (publishes the job above)
    if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
    for (int b = 0; b < blocks; b += threads) fn(context, b);
    const bool crowded = crowded_.load(std::memory_order_relaxed);
    for (int spins = 0; pending_.load(std::memory_order_acquire) != 0; ++spins)
      if (!crowded && spins < 100000)
        pause();
      else
        std::this_thread::yield();  // (a worker descheduled)
    in_call_ = false;
    return true;
  }

 private:
  // A child of fork() has none of the workers: it runs every call itself.
  Team() {
    pthread_atfork(nullptr, nullptr, [] { forked_.store(true, std::memory_order_relaxed); });
  }
  ~Team() {
    if (forked_.load(std::memory_order_relaxed)) {
      for (auto& w : workers_) w.detach();  // (not there to join)
      return;
    }
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_seq_cst);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
  }

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  // Worker `index` (1 ..): waits for the generation to move on from `seen`,
  // runs its blocks of that call (every worker answers every call, so the
  // next call cannot start while one still reads this one's job), and again.
  void work(int index, std::uint64_t seen) {
    for (;;) {
      std::uint64_t now = generation_.load(std::memory_order_acquire);
      const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      const bool crowded = crowded_.load(std::memory_order_relaxed);
      for (int spins = 0; now == seen; ++spins) {
        pause();
        if (crowded || (spins % 256 == 255 && std::chrono::steady_clock::now() > spin_until)) {
          sleepers_.fetch_add(1, std::memory_order_seq_cst);
          generation_.wait(seen, std::memory_order_seq_cst);  // (returns at once if it moved on meanwhile)
          sleepers_.fetch_sub(1, std::memory_order_seq_cst);
        }
        now = generation_.load(std::memory_order_acquire);
      }
      seen = now;
      if (stop_.load(std::memory_order_relaxed)) return;
      in_call_ = true;       // (a parallel call from inside a block runs its blocks itself)
      if (index < threads_)  // (a call on fewer threads than the team has: the others only answer)
        for (int b = index; b < blocks_; b += threads_) fn_(context_, b);
      in_call_ = false;
      pending_.fetch_sub(1, std::memory_order_release);
    }
  }

  std::mutex use_;
  std::vector<std::thread> workers_;
  // the call's job, written before the generation moves on
  int blocks_ = 0, threads_ = 1;
  void (*fn_)(void*, int) = nullptr;
  void* context_ = nullptr;
  alignas(64) std::atomic<std::uint64_t> generation_{0};
  alignas(64) std::atomic<int> pending_{0};  // workers yet to finish the call
  alignas(64) std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> crowded_{false};  // more threads than cores
  static thread_local bool in_call_;
  static std::atomic<bool> forked_;
};

thread_local bool Team::in_call_ = false;
std::atomic<bool> Team::forked_{false};

}  // namespace

namespace {

std::atomic<bool> profiling{false};

struct SiteTotals {
  const char* file;
  int line;
  const char* function;
  ParallelCallTiming t;
};
std::mutex totals_mutex;
std::vector<SiteTotals> totals;  // a few dozen call sites: a linear search

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void set_parallel_profiling(bool on) { profiling.store(on, std::memory_order_relaxed); }

void reset_parallel_call_timings() {
  const std::lock_guard<std::mutex> lock(totals_mutex);
  totals.clear();
}

std::vector<ParallelCallTiming> parallel_call_timings() {
  std::vector<ParallelCallTiming> out;
  {
    const std::lock_guard<std::mutex> lock(totals_mutex);
    for (const auto& s : totals) {
      out.push_back(s.t);
      if (s.line == 0) {
        out.back().site = "(site not known: a call through parallel_for_blocks without one)";
        continue;
      }
      const char* slash = std::strrchr(s.file, '/');
      out.back().site =
          std::string(slash != nullptr ? slash + 1 : s.file) + ":" + std::to_string(s.line) + " (" + s.function + ")";
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.call_s > b.call_s; });
  return out;
}

void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context) {
  parallel_for_blocks(blocks, threads, body, context, CallSite("", 0, ""));
}

void parallel_for_blocks(int blocks, int threads, void (*body)(void*, int), void* context, const CallSite& site) {
  if (blocks <= 0) return;
  // One slot per block, on the stack for the usual few blocks (this runs
  // several times a step: a heap allocation fewer each time), on the heap
  // for more.
  constexpr int kOnStack = 64;
  std::array<std::exception_ptr, kOnStack> local;
  std::vector<std::exception_ptr> many(blocks > kOnStack ? static_cast<std::size_t>(blocks) : 0);
  std::exception_ptr* errors = blocks > kOnStack ? many.data() : local.data();
  // Timed (opt-in): each block's seconds, in the same kind of slots.
  const bool timed = profiling.load(std::memory_order_relaxed);
  std::array<double, kOnStack> local_s;  // (every block writes its own slot before it is read)
  std::vector<double> many_s(timed && blocks > kOnStack ? static_cast<std::size_t>(blocks) : 0);
  double* block_s = !timed ? nullptr : blocks > kOnStack ? many_s.data() : local_s.data();
  struct Call {
    void (*body)(void*, int);
    void* context;
    std::exception_ptr* errors;
    double* block_s;
  } call{body, context, errors, block_s};
  auto guarded = [](void* c, int b) {
    auto& k = *static_cast<Call*>(c);
    const auto t0 = k.block_s != nullptr ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    try {
      k.body(k.context, b);
    } catch (...) {  // an exception must not leave a worker thread
      k.errors[b] = std::current_exception();
    }
    if (k.block_s != nullptr) k.block_s[b] = seconds_since(t0);
  };
  const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  threads = std::min(threads, blocks);
  const bool on_team = threads > 1 && Team::instance().run(blocks, threads, guarded, &call);
  if (!on_team)
    for (int b = 0; b < blocks; ++b) guarded(&call, b);
  if (timed) {
    const double whole = seconds_since(t0);
    // Block b ran on thread b % threads (the caller is thread 0), or all on
    // the caller where the team did not take the call.
    const int team = on_team ? threads : 1;
    std::vector<double> sum(static_cast<std::size_t>(team), 0.0);  // (opt-in: an allocation is no matter)
    for (int b = 0; b < blocks; ++b) sum[static_cast<std::size_t>(b % team)] += block_s[b];
    const double others = team > 1 ? *std::max_element(sum.begin() + 1, sum.end()) : 0.0;
    const std::lock_guard<std::mutex> lock(totals_mutex);
    auto it = std::find_if(totals.begin(), totals.end(), [&](const SiteTotals& s) {
      return s.line == site.line && std::strcmp(s.file, site.file) == 0;
    });
    if (it == totals.end()) it = totals.insert(totals.end(), SiteTotals{site.file, site.line, site.function, {}});
    ++it->t.calls;
    it->t.call_s += whole;
    it->t.caller_s += sum[0];
    it->t.others_s += others;
  }
  for (int b = 0; b < blocks; ++b)  // the first block's error, whichever thread ran it
    if (errors[b]) std::rethrow_exception(errors[b]);
}

}  // namespace granflow
