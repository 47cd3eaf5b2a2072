// Wall contacts: how much each wall takes part in the physics. Made to show
// whether a box's lid is out of the physics (SPEC §2: "choose the height such
// that the lid is not part of the physics"), and useful for any wall.
//
// For each wall w of the scene (or those listed in `walls`), sampled after
// the forces, at the positions and wall placements the forces saw:
//   gap_i      = (x_i - p_w) . n_w - r_i          particle surface to the wall
//   contacts   = #{ i : gap_i < 0 }               particles touching it now
//   clearance  = min_i gap_i                      closest approach (< 0: overlap)
//   contact_time = sum over samples k of contacts_k (n_{k+1} - n_k) dt
//                                                  particle-seconds in contact
// (each sample's count holds until the next; n_k its step). Exact for
// `every: 1`, an estimate otherwise; a contact of the reference bed lasts
// about pi sqrt(m / k_n) = 14 steps, so every <= 10 sees each contact.
//
// Series (INSTANCE.<wall>_QUANTITY): <wall>_contacts, <wall>_clearance [m],
// <wall>_closest [m] (the smallest clearance since the run started),
// <wall>_contact_time [s]. At the end one line on stdout per instance: for
// each wall the contact time, the most particles touching it at once, the
// closest approach over the run. Not sampled while the bed settles.
// Checkpoints: the totals and extremes so far.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <granflow/checkpoint.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class WallContacts final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Per wall: particles in contact, the closest approach of a particle surface (clearance) and the "
        "accumulated contact time in particle-seconds. Publishes INSTANCE.<wall>_contacts, "
        "<wall>_clearance [m], <wall>_closest [m] (smallest clearance so far) and <wall>_contact_time [s]; prints one "
        "summary line at the end. Shows "
        "whether a wall (the lid of a box) takes part in the physics.");
    s.list("walls", ParamType::String)
        .items(1)
        .describe(
            "the walls to watch, by name (x_lo, ..., z_hi for a box); "
            "default: all walls of the scene");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::post_force) | bit(Stage::finish); }
  static long long default_every() { return 1; }

  WallContacts(const Parameters& p, const BuildContext& b) : instance_(b.instance), params_(p) {}

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup) return declare(ctx);
    if (stage == Stage::finish) return summary(ctx);
    if (ctx.settling) return;
    sample(ctx);
  }

  void save(CheckpointWriter& w) override {
    w.put("contact_time", contact_time_);
    w.put("clearance_min", clearance_min_);
    w.put("contacts_max", peak_);
    w.put("samples", samples_);
    w.put("last_contacts", last_);
    w.put("last_step", last_step_);
  }
  // Load comes before setup: the totals are kept here and checked against
  // the walls when setup has resolved them.
  void load(const CheckpointReader& r) override {
    contact_time_ = r.numbers("contact_time");
    clearance_min_ = r.numbers("clearance_min");
    peak_ = r.integers("contacts_max");
    last_ = r.integers("last_contacts");
    // (the next sample adds one to the count, the next interval subtracts the step)
    samples_ = r.count("samples");
    last_step_ = r.count("last_step");
    loaded_ = true;
    checkpoint_ = r.file();
  }

 private:
  void declare(RunContext& ctx) {
    const auto& walls = ctx.state.walls;
    std::vector<std::string> names;
    names.reserve(walls.size());
    for (const auto& w : walls) names.push_back(w.name);
    auto list = [&] {
      std::string s;
      for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
      return s.empty() ? std::string("none") : s;
    };
    walls_.clear();
    if (params_.has("walls")) {
      for (const auto& n : params_.strings("walls")) {
        const auto it = std::find(names.begin(), names.end(), n);
        if (it == names.end())
          throw params_.error("walls", "the scene has no wall '" + n + "'; its walls are: " + list());
        walls_.push_back(static_cast<std::size_t>(it - names.begin()));
      }
    } else {
      for (std::size_t k = 0; k < walls.size(); ++k) walls_.push_back(k);
    }
    if (walls_.empty())
      throw params_.error("walls", "the scene has no walls to watch; add a boundary with walls (box, vibrating_box)");
    auto& d = ctx.state.diagnostics;
    handles_.clear();
    for (std::size_t k : walls_) {
      const std::string& n = walls[k].name;
      handles_.push_back({d.declare(instance_, n + "_contacts", "", "particles touching wall " + n),
                          d.declare(instance_, n + "_clearance", "m",
                                    "smallest gap between a particle surface and wall " + n + " (< 0: overlap)"),
                          d.declare(instance_, n + "_closest", "m",
                                    "closest approach of a particle surface to wall " + n + " since the run started"),
                          d.declare(instance_, n + "_contact_time", "s",
                                    "particle-seconds in contact with wall " + n + " since the run started")});
    }
    if (loaded_) {
      const std::size_t m = walls_.size();
      if (contact_time_.size() != m || clearance_min_.size() != m || peak_.size() != m || last_.size() != m)
        // (a refused restart: the checkpoint's values do not fit, named like its other errors)
        throw InputError(SourceLocation{checkpoint_, 0, 0},
                         "component '" + instance_ +
                             "' (wall_contacts): the checkpoint's totals per wall "
                             "(contact_time, clearance_min, contacts_max, last_contacts: " +
                             std::to_string(contact_time_.size()) + ", " + std::to_string(clearance_min_.size()) +
                             ", " + std::to_string(peak_.size()) + ", " + std::to_string(last_.size()) +
                             " values) do not fit the " + std::to_string(m) +
                             " walls it watches in this scene; keep its `walls` as they were");
      return;
    }
    contact_time_.assign(walls_.size(), 0.0);
    clearance_min_.assign(walls_.size(), HUGE_VAL);
    peak_.assign(walls_.size(), 0);
    last_.assign(walls_.size(), 0);
    samples_ = 0;
  }

  // The last sample's counts hold from its step to `step`.
  void accumulate(std::int64_t step, double dt) {
    if (samples_ == 0) return;
    for (std::size_t k = 0; k < walls_.size(); ++k)
      contact_time_[k] += static_cast<double>(last_[k]) * static_cast<double>(step - last_step_) * dt;
  }

  void sample(RunContext& ctx) {
    const State& st = ctx.state;
    const auto& P = st.particles;
    const std::size_t n = P.size();
    const Vec3* x = P.position();
    const double* r = P.radius();
    accumulate(ctx.step, ctx.dt);
    auto& d = ctx.state.diagnostics;
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall& w = st.walls[walls_[k]];
      double gap_min = HUGE_VAL;
      std::int64_t touching = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double gap = (x[i] - w.point).dot(w.normal) - r[i];
        gap_min = std::min(gap_min, gap);
        touching += gap < 0;
      }
      last_[k] = touching;
      clearance_min_[k] = std::min(clearance_min_[k], gap_min);
      peak_[k] = std::max(peak_[k], touching);
      d.publish(handles_[k].contacts, ctx.time, static_cast<double>(touching));
      d.publish(handles_[k].clearance, ctx.time, gap_min);
      d.publish(handles_[k].closest, ctx.time, clearance_min_[k]);
      d.publish(handles_[k].contact_time, ctx.time, contact_time_[k]);
    }
    ++samples_;
    last_step_ = ctx.step;
  }

  void summary(const RunContext& ctx) {
    if (samples_ == 0) return;
    accumulate(ctx.step, ctx.dt);
    last_step_ = ctx.step;
    std::string line = "wall_contacts (" + instance_ + "):";
    for (std::size_t k = 0; k < walls_.size(); ++k)
      line += std::string(k ? ";" : "") + " " + ctx.state.walls[walls_[k]].name + " contact time " +
              number_text(contact_time_[k]) + " particle-s, at most " + std::to_string(peak_[k]) +
              " touching, closest approach " + number_text(clearance_min_[k]) + " m";
    std::cout << line << " (" << samples_ << " samples)\n";
  }

  struct Handles {
    Diagnostics::Handle contacts, clearance, closest, contact_time;
  };
  std::string instance_;
  Parameters params_;
  std::vector<std::size_t> walls_;
  std::vector<Handles> handles_;
  std::vector<double> contact_time_, clearance_min_;
  std::vector<std::int64_t> peak_, last_;
  std::int64_t samples_ = 0, last_step_ = 0;
  bool loaded_ = false;
  std::string checkpoint_;  // the file loaded from, for errors
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<WallContacts>(Family::analysis))
