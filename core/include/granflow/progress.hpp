// The progress line of a long run, on stderr: simulated time, percent done,
// particle-steps per second and the time left, e.g.
//   progress: t = 0.512 s of 5 s (10.2%), 1.43e+06 particle-steps/s, 0:07:31 left
// On a terminal the line is rewritten in place (\r) twice a second; otherwise
// (a log file, a pipe) a plain line is printed every interval (5 s, or
// GRANFLOW_PROGRESS_INTERVAL seconds). Nothing is printed before the first
// interval has passed, so short runs stay silent; --quiet turns it off.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>

namespace granflow {

class Progress {
 public:
  // Reads GRANFLOW_PROGRESS_INTERVAL (seconds > 0); a bad value is an InputError.
  Progress(bool enabled, double start_time, double end_time, std::int64_t steps, std::FILE* out = stderr);
  // Starts the clock (the step loop's): rate and time left are measured from
  // here and from `first_step` (the checkpoint's step in a restarted run).
  void begin(std::size_t particles, std::int64_t first_step = 0);
  // After each step: prints when the interval has passed. Cheap otherwise.
  void update(std::int64_t steps_done, double time) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    print(steps_done, time, now);
  }
  // Ends a rewritten line with a newline so that what follows starts clean.
  void finish();
  double interval() const { return interval_; }
  bool terminal() const { return terminal_; }

 private:
  void print(std::int64_t steps_done, double time, std::chrono::steady_clock::time_point now);
  bool enabled_, terminal_ = false, printed_ = false;
  double end_time_, interval_ = 5;
  std::int64_t steps_, first_step_ = 0;
  std::size_t particles_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, next_;
};

}  // namespace granflow
