// Threads (granflow/parallel.hpp): the contact loop's blocks own particle
// ranges and defer forces on particles of later blocks, so a run is
// identical run to run for a given thread count, and differs from one
// thread only by the order of summation (round-off, amplified by collisions).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <thread>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/parallel.hpp"
#include "test_support.hpp"

using namespace granflow;

namespace {

// A dense, agitated lattice (4,200 particles, every neighbour within 2 um of
// contact, random velocities of 0.3 m/s) in a vibrating box with walls,
// friction and tangential damping: many contacts, sliding, wall contacts and
// pairs across block boundaries from the first steps.
std::string agitated_bed(int threads, int steps = 1000) {
  return R"(
simulation: {time_step: 2e-6 s, end_time: )" +
         std::to_string(steps * 2e-6) + R"( s, seed: 5, threads: )" + std::to_string(threads) + R"(}
species:
  glass: {density: 2525 kg/m^3}
components:
  fill:
    type: lattice
    species: glass
    count: 4200
    radius: 55 um
    region_min: [0.06 mm, 0.06 mm, 0.06 mm]
    region_max: [1.94 mm, 0.59 mm, 6.4 mm]
    velocity_spread: 0.3 m/s
  gravity: {type: gravity}
  box: {type: vibrating_box, hi: [2 mm, 0.65 mm, 10 mm], frequency: 55 Hz, gamma: 11}
  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, tangential_restitution: 0.33, friction: 0.3, skin: 20 um}
  integrator: {type: velocity_verlet}
)";
}

struct Outcome {
  std::vector<Vec3> x, v, w;  // by particle id
  std::size_t crossing = 0;   // touching or not: pairs whose second particle is in a later block
  std::size_t blocks_with_pairs = 0;
};

Outcome run(int threads, int steps = 1000) {
  auto b = gftest::build(agitated_bed(threads, steps));
  b->sim->advance(b->sim->settings().steps);
  const State& st = b->sim->state();
  const auto& P = st.particles;
  Outcome o;
  o.x.resize(P.size());
  o.v.resize(P.size());
  o.w.resize(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto id = static_cast<std::size_t>(P.id()[i]);
    o.x[id] = P.position()[i];
    o.v[id] = P.velocity()[i];
    o.w[id] = P.angular_velocity()[i];
  }
  for (const auto& blk : st.neighbors.blocks()) {
    if (blk.pair_end > blk.pair_begin) ++o.blocks_with_pairs;
    for (std::size_t k = blk.pair_begin; k < blk.pair_end; ++k)
      o.crossing += st.neighbors.second()[k] >= blk.particle_end;
  }
  return o;
}

}  // namespace

TEST(Parallel, ResultsAreIdenticalRunToRunForAGivenThreadCount) {
  const Outcome a = run(2), b = run(2);
  EXPECT_EQ(a.blocks_with_pairs, 2u);
  EXPECT_GT(a.crossing, 0u);  // the deferred forces were exercised
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << "particle " << i;  // bit for bit
    ASSERT_EQ(a.v[i], b.v[i]) << "particle " << i;
    ASSERT_EQ(a.w[i], b.w[i]) << "particle " << i;
  }
}

// One thread against two and three: the same physics up to round-off. The
// difference (a different order of summation for some particles) grows
// exponentially in this chaotic system, as it must: measured here, the
// largest velocity difference is 1e-18 m/s after 5 steps, 8e-17 after 20,
// 3e-13 after 100 and 4e-12 after 300 (positions 5e-18 m and 2e-16 m), and
// after 1,000 steps stick-slip flips reach 2e-3 m/s. So compare at 100 steps.
TEST(Parallel, ThreadCountsAgreeUpToRoundOff) {
  const int steps = 100;
  const Outcome one = run(1, steps);
  for (int threads : {2, 3}) {
    const Outcome many = run(threads, steps);
    EXPECT_EQ(many.blocks_with_pairs, static_cast<std::size_t>(threads));
    double dx = 0, dv = 0;
    for (std::size_t i = 0; i < one.x.size(); ++i) {
      dx = std::max(dx, (one.x[i] - many.x[i]).norm());
      dv = std::max(dv, (one.v[i] - many.v[i]).norm());
    }
    EXPECT_LT(dx, 1e-15) << threads << " threads";  // m; particles move ~60 um in 100 steps
    EXPECT_LT(dv, 1e-10) << threads << " threads";  // m/s; speeds ~0.3 m/s
    RecordProperty("max_position_difference_" + std::to_string(threads), std::to_string(dx));
  }
}

// An exception in a block must not leave the OpenMP region: every block
// still runs, and the caller gets the error of the first block that threw,
// whichever thread ran it, with a few blocks (their error slots on the
// stack) and with many (on the heap).
TEST(Parallel, TheFirstBlocksErrorReachesTheCallerAfterEveryBlockRan) {
  for (const int blocks : {8, 200}) {
    for (const int threads : {1, 2}) {
      std::vector<int> ran(static_cast<std::size_t>(blocks), 0);
      const int first = blocks == 8 ? 3 : 70, second = blocks == 8 ? 5 : 150;
      std::string what;
      try {
        parallel_blocks(blocks, threads, [&](int b) {
          ran[static_cast<std::size_t>(b)] = 1;
          if (b == second || b == first) throw std::runtime_error("block " + std::to_string(b));
        });
      } catch (const std::runtime_error& e) {
        what = e.what();
      }
      EXPECT_EQ(what, "block " + std::to_string(first)) << blocks << " blocks, " << threads << " threads";
      EXPECT_EQ(std::count(ran.begin(), ran.end(), 1), blocks);
    }
  }
}

// The core's thread team (parallel.cpp) runs every block exactly once,
// whatever the thread count from call to call (the team grows to the
// largest; a call on fewer threads leaves the others idle), with more
// threads than blocks, from inside a block (run there by the caller), and
// from two threads at once (the one that finds the team taken runs its
// blocks itself).
TEST(Parallel, TheTeamRunsEveryBlockOnceHoweverItIsCalled) {
  std::vector<std::atomic<int>> count(16);
  auto check_once = [&](int blocks, int threads) {
    for (auto& c : count) c.store(0);
    parallel_blocks(blocks, threads, [&](int b) { count[static_cast<std::size_t>(b)].fetch_add(1); });
    for (int b = 0; b < 16; ++b)
      ASSERT_EQ(count[static_cast<std::size_t>(b)].load(), b < blocks ? 1 : 0)
          << blocks << " blocks on " << threads << " threads, block " << b;
  };
  for (int round = 0; round < 50; ++round)
    for (const int threads : {2, 4, 3, 2})
      for (const int blocks : {1, 2, 3, 5, 9, 16}) check_once(blocks, threads);
  // nested: each outer block's inner call runs all its blocks
  std::vector<std::atomic<int>> inner(12);
  parallel_blocks(4, 2, [&](int b) {
    parallel_blocks(
        3, 2, [&](int c) { inner[(3 * static_cast<std::size_t>(b)) + static_cast<std::size_t>(c)].fetch_add(1); });
  });
  for (auto& c : inner) EXPECT_EQ(c.load(), 1);
  // two callers at once
  std::vector<long> mine(8, 0), theirs(8, 0);
  std::thread other([&] {
    for (int k = 0; k < 2000; ++k) parallel_blocks(8, 2, [&](int b) { ++theirs[static_cast<std::size_t>(b)]; });
  });
  for (int k = 0; k < 2000; ++k) parallel_blocks(8, 2, [&](int b) { ++mine[static_cast<std::size_t>(b)]; });
  other.join();
  EXPECT_EQ(std::count(mine.begin(), mine.end(), 2000), 8);
  EXPECT_EQ(std::count(theirs.begin(), theirs.end(), 2000), 8);
}

// The rebuild's copies and reorders: every place written once, from the
// right source, whatever the thread count (below and above the size at
// which parallel_ranges starts handing out ranges).
TEST(Parallel, GatherAndCopyWriteEveryPlaceFromItsSource) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{7}, std::size_t{1023}, std::size_t{5000}}) {
    std::vector<double> in(n);
    std::vector<std::uint32_t> order(n);
    // a permutation that is not its own inverse (a gather written as a
    // scatter would fail): k -> (k stride + 3) mod n, stride coprime to n
    std::size_t stride = 7;
    while (n > 0 && std::gcd(stride, n) != 1) stride += 2;
    for (std::size_t k = 0; k < n; ++k) {
      in[k] = 0.5 + static_cast<double>(k);
      order[k] = static_cast<std::uint32_t>((k * stride + 3) % n);
    }
    for (const int threads : {1, 2, 3}) {
      std::vector<double> gathered(n, -1), copied(n, -1);
      parallel_gather(in.data(), order.data(), n, gathered.data(), threads);
      parallel_copy(in.data(), n, copied.data(), threads);
      for (std::size_t k = 0; k < n; ++k) {
        ASSERT_EQ(gathered[k], in[order[k]]) << n << " elements, " << threads << " threads, place " << k;
        ASSERT_EQ(copied[k], in[k]) << n << " elements, " << threads << " threads, place " << k;
      }
    }
  }
}

// A child of fork() has none of the team's workers: its calls run all their
// blocks themselves instead of waiting for workers that are not there.
TEST(Parallel, AForkedChildRunsItsCallsItself) {
  std::vector<int> warm(4, 0);
  parallel_blocks(4, 2, [&](int b) { warm[static_cast<std::size_t>(b)] = 1; });  // (the team exists before the fork)
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::vector<int> ran(6, 0);
    parallel_blocks(6, 2, [&](int b) { ran[static_cast<std::size_t>(b)] = 1; });
    _exit(std::count(ran.begin(), ran.end(), 1) == 6 ? 0 : 1);
  }
  int status = 0;
  pid_t done = 0;
  for (int k = 0; k < 1000 && done == 0; ++k) {  // up to 10 s
    done = waitpid(child, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (done == 0) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
    FAIL() << "the forked child's parallel call did not finish in 10 s";
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(std::count(warm.begin(), warm.end(), 1), 4);
}

// The opt-in timing of parallel calls: each call counted at its own call
// site, the caller's blocks (block 0, 2 ms of spinning) and the other
// thread's (block 1, 6 ms) each summed where they ran; a call the team does
// not take (one thread) is all the caller's. Lower bounds only (a block
// spins until its time has passed, so a busy machine only lengthens them);
// swapped sums would give the other thread 20 ms where it must have 60.
TEST(Parallel, ProfilingSumsEachCallSitesBlocksOnTheThreadThatRanThem) {
  auto spin = [](double s) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < s) {}
  };
  reset_parallel_call_timings();
  set_parallel_profiling(true);
  for (int k = 0; k < 10; ++k) parallel_blocks(2, 2, [&](int b) { spin(b == 0 ? 0.002 : 0.006); });
  const int two_line = __LINE__ - 1;
  for (int k = 0; k < 3; ++k) parallel_blocks(2, 1, [&](int b) { spin(b == 0 ? 0.002 : 0.006); });
  const int one_line = __LINE__ - 1;
  set_parallel_profiling(false);
  parallel_blocks(2, 2, [&](int) {});  // not timed
  const auto timings = parallel_call_timings();
  reset_parallel_call_timings();
  ASSERT_EQ(timings.size(), 2u);
  auto at = [&](int line) {
    const std::string key = "parallel_test.cpp:" + std::to_string(line) + " (";
    const auto it = std::find_if(timings.begin(), timings.end(),
                                 [&](const ParallelCallTiming& t) { return t.site.find(key) != std::string::npos; });
    return it == timings.end() ? ParallelCallTiming{} : *it;
  };
  const auto two = at(two_line), one = at(one_line);
  EXPECT_GE(timings[0].call_s, timings[1].call_s);  // the most time first
  EXPECT_EQ(two.calls, 10);
  EXPECT_GE(two.caller_s, 10 * 0.002);
  EXPECT_GE(two.others_s, 10 * 0.006);
  EXPECT_GE(two.call_s, two.others_s);
  EXPECT_EQ(one.calls, 3);
  EXPECT_GE(one.caller_s, 3 * 0.008);
  EXPECT_EQ(one.others_s, 0.0);
  EXPECT_GE(one.call_s, one.caller_s);
}
