#include "granflow/scheduler.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace granflow {

void Scheduler::add(Entry e) {
  TimingRow row;
  row.instance = e.instance;
  row.type = e.type;
  // Component rows come first, in the order added; core rows are appended.
  std::size_t first_core = entries_.size();
  timing_.insert(timing_.begin() + static_cast<std::ptrdiff_t>(first_core), row);
  entries_.push_back(std::move(e));
}

std::size_t Scheduler::core_row(const std::string& what) {
  for (std::size_t i = entries_.size(); i < timing_.size(); ++i)
    if (timing_[i].instance == what) return i;
  TimingRow row;
  row.instance = what;
  row.type = "(core)";
  timing_.push_back(row);
  return timing_.size() - 1;
}

void Scheduler::account(std::size_t row, Stage s, std::chrono::steady_clock::duration d) {
  auto k = static_cast<std::size_t>(s);
  TimingRow& r = timing_[row];
  (settling_ ? r.settle_seconds : r.seconds)[k] += std::chrono::duration<double>(d).count();
  (settling_ ? r.settle_calls : r.calls)[k] += 1;
}

bool Scheduler::due(Stage s, std::int64_t step_index) const {
  const std::int64_t counter = after_clock(s) ? step_index + 1 : step_index;
  for (const Entry& e : entries_)
    if ((e.stages & bit(s)) && counter % e.every == 0) return true;
  return false;
}

void Scheduler::run_stage(Stage s, RunContext& ctx, std::int64_t step_index) {
  const bool once = s == Stage::setup || s == Stage::finish;
  const std::int64_t counter = after_clock(s) ? step_index + 1 : step_index;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (!(e.stages & bit(s))) continue;
    if (!once && counter % e.every != 0) continue;
    auto t0 = std::chrono::steady_clock::now();
    e.component->run(s, ctx);
    account(i, s, std::chrono::steady_clock::now() - t0);
  }
}

void Scheduler::write_timing_table(std::ostream& out, double wall) const {
  char buf[256];
  auto header = [&] {
    std::snprintf(buf, sizeof buf, "%-22s %-20s %-18s %10s %12s %12s %7s\n", "component", "type", "stage", "calls",
                  "total [s]", "per call[us]", "% wall");
    out << buf;
  };
  // One table of rows; returns the sum per stage.
  auto rows = [&](bool settle) {
    std::array<double, kStageCount> per_stage{};
    for (const auto& r : timing_) {
      const auto& seconds = settle ? r.settle_seconds : r.seconds;
      const auto& calls = settle ? r.settle_calls : r.calls;
      for (Stage st : kAllStages) {
        auto k = static_cast<std::size_t>(st);
        if (calls[k] == 0) continue;
        per_stage[k] += seconds[k];
        std::snprintf(buf, sizeof buf, "%-22s %-20s %-18s %10lld %12.6f %12.3f %7.2f\n", r.instance.c_str(),
                      r.type.c_str(), stage_name(st), static_cast<long long>(calls[k]), seconds[k],
                      1e6 * seconds[k] / static_cast<double>(calls[k]), wall > 0 ? 100.0 * seconds[k] / wall : 0.0);
        out << buf;
      }
    }
    return per_stage;
  };
  header();
  const auto per_stage = rows(false);
  double run_total = 0, settle_total = 0;
  for (double x : per_stage) run_total += x;
  for (const auto& r : timing_)
    for (double x : r.settle_seconds) settle_total += x;
  if (settle_total > 0) {
    out << "\nwhile the bed settled, before the run (not in the rows above):\n";
    header();
    rows(true);
  }
  out << "\nper stage (the run):\n";
  for (Stage st : kAllStages) {
    auto k = static_cast<std::size_t>(st);
    if (per_stage[k] == 0) continue;
    std::snprintf(buf, sizeof buf, "  %-18s %12.6f s %7.2f %%\n", stage_name(st), per_stage[k],
                  wall > 0 ? 100.0 * per_stage[k] / wall : 0.0);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-18s %12.6f s (components and core work in the run)\n", "timed", run_total);
  out << buf;
  if (settle_total > 0) {
    std::snprintf(buf, sizeof buf, "  %-18s %12.6f s %7.2f %% (components and core work while the bed settled)\n",
                  "settling", settle_total, wall > 0 ? 100.0 * settle_total / wall : 0.0);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "  %-18s %12.6f s (whole run%s)\n", "wall", wall,
                settle_total > 0 ? ", settling included" : "");
  out << buf;
}

}  // namespace granflow
