#include "granflow/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "granflow/errors.hpp"

namespace granflow {

Progress::Progress(bool enabled, double /*start_time*/, double end_time, std::int64_t steps, std::FILE* out)
    : enabled_(enabled), end_time_(end_time), steps_(steps), particles_(0), out_(out) {
  if (!enabled_) return;
  terminal_ = ::isatty(::fileno(out_)) == 1;
  interval_ = terminal_ ? 0.5 : 5.0;  // a terminal line costs nothing to rewrite; a log should not fill up
  if (const char* env = std::getenv("GRANFLOW_PROGRESS_INTERVAL"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (*end != '\0' || !(v > 0) || !std::isfinite(v))
      throw InputError({}, "environment variable GRANFLOW_PROGRESS_INTERVAL = '" + std::string(env) +
                               "': expected the seconds between progress lines, a number > 0 (e.g. 5)");
    interval_ = v;
  }
  begin(0);
}

void Progress::begin(std::size_t particles, std::int64_t first_step) {
  particles_ = particles;
  first_step_ = first_step;
  start_ = std::chrono::steady_clock::now();
  next_ = start_ +
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(interval_));
}

void Progress::print(std::int64_t done, double time, std::chrono::steady_clock::time_point now) {
  next_ =
      now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(interval_));
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = steps_ > 0 ? static_cast<double>(done) / static_cast<double>(steps_) : 1.0;
  const auto run = static_cast<double>(done - first_step_);  // steps since the clock started
  const double rate = elapsed > 0 ? static_cast<double>(particles_) * run / elapsed : 0.0;
  const double left = run > 0 ? elapsed * static_cast<double>(steps_ - done) / run : NAN;
  char eta[32] = "?";
  if (std::isfinite(left)) {
    const auto s = static_cast<long long>(std::llround(left));
    std::snprintf(eta, sizeof eta, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  }
  std::fprintf(out_, "%sprogress: t = %.4g s of %.4g s (%.1f%%), %.3g particle-steps/s, %s left%s",
               terminal_ ? "\r\033[K" : "", time, end_time_, 100.0 * fraction, rate, eta, terminal_ ? "" : "\n");
  std::fflush(out_);
  printed_ = true;
}

void Progress::finish() {
  if (enabled_ && terminal_ && printed_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

}  // namespace granflow
