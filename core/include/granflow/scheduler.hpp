// The scheduler: calls components at their stages and rates, in a fixed
// order (stage order, then scenario order within a stage), and times every
// call so a run ends with a table of where the time went.
#pragma once
#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

#include "granflow/component.hpp"
#include "granflow/registry.hpp"

namespace granflow {

class Scheduler {
 public:
  struct Entry {
    std::string instance;
    std::string type;
    ComponentPtr component;
    StageMask stages = 0;
    long long every = 1;
  };

  void add(Entry e);
  const std::vector<Entry>& entries() const { return entries_; }

  // True when some component of stage `s` is due at `step_index`.
  bool due(Stage s, std::int64_t step_index) const;
  // Runs one stage for all components due at `step_index` (see stages.hpp).
  void run_stage(Stage s, RunContext& ctx, std::int64_t step_index);
  // Times work the core itself does (clearing forces) under its own row.
  template <class F>
  void run_core(const std::string& what, Stage s, F&& f) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    account(core_row(what), s, std::chrono::steady_clock::now() - t0);
  }

  // Time spent while the bed settles before the run is kept apart from the
  // run's own (its steps are not the run's steps).
  struct TimingRow {
    std::string instance, type;
    std::array<double, kStageCount> seconds{};
    std::array<std::int64_t, kStageCount> calls{};
    std::array<double, kStageCount> settle_seconds{};
    std::array<std::int64_t, kStageCount> settle_calls{};
  };
  void set_settling(bool on) { settling_ = on; }
  const std::vector<TimingRow>& timing() const { return timing_; }
  // The per-component, per-stage table; `wall` is the whole run's wall time.
  void write_timing_table(std::ostream& out, double wall_seconds) const;

 private:
  std::size_t core_row(const std::string& what);
  void account(std::size_t row, Stage s, std::chrono::steady_clock::duration d);
  std::vector<Entry> entries_;
  std::vector<TimingRow> timing_;  // entries first, then core rows
  bool settling_ = false;
};

}  // namespace granflow
