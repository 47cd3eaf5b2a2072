// Watchdog: stops a run that has gone wrong, naming the step, the particles
// and the likely cause, instead of letting it write garbage for hours.
// Checked every `every` steps (default 100):
//  - a non-finite position or velocity (NaN or infinity);
//  - an overlap above max_overlap_fraction of the smaller radius of a pair
//    (or of the radius at a wall): soft spheres are only meaningful for
//    overlaps well below the radius;
//  - kinetic energy growing more than energy_growth times from one check to
//    the next while above the scale (1/2) M v_scale^2 (M the total collisional
//    mass): energy appearing without a source, the signature of a time step
//    too large for the contact stiffness.
// It publishes what it measures on the diagnostics channel (writers record
// it): <instance>.kinetic_energy (translational, J) and
// <instance>.max_overlap (largest overlap over the smaller radius, pairs and
// walls).
#include <cmath>
#include <sstream>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class Watchdog final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Stops the run on NaN, excessive overlap, or kinetic energy growing without a source. Publishes "
        "INSTANCE.kinetic_energy [J] and INSTANCE.max_overlap (over the smaller radius) as diagnostics.");
    s.number("max_overlap_fraction")
        .default_number(0.25)
        .above(0)
        .at_most(1)
        .describe("largest overlap allowed, as a fraction of the smaller radius");
    s.number("energy_growth")
        .default_number(100)
        .above(1)
        .describe("largest growth factor of the kinetic energy between two checks");
    s.number("velocity_scale", "m/s")
        .default_number(1)
        .above(0)
        .describe("energy growth is ignored below (1/2) M v_scale^2");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::post_step); }
  static long long default_every() { return 100; }

  Watchdog(const Parameters& p, const BuildContext& b)
      : instance_(b.instance),
        overlap_(p.number("max_overlap_fraction")),
        growth_(p.number("energy_growth")),
        vscale_(p.number("velocity_scale")) {}

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup) {
      auto& d = ctx.state.diagnostics;
      ek_series_ = d.declare(instance_, "kinetic_energy", "J", "translational kinetic energy sum(1/2 m_c v^2)");
      overlap_series_ =
          d.declare(instance_, "max_overlap", "", "largest overlap over the smaller radius (particle pairs and walls)");
      return;
    }
    const State& st = ctx.state;
    const auto& P = st.particles;
    const std::size_t n = P.size();
    const Vec3* x = P.position();
    const Vec3* v = P.velocity();
    const double* r = P.radius();
    const double* m = P.mass_collision();
    const std::int64_t* id = P.id();
    auto stop = [&](const std::string& what, const std::string& cause) {
      std::ostringstream s;
      s << "watchdog stopped the run at step " << ctx.step << " (t = " << number_text(ctx.time) << " s): " << what
        << ". Likely cause: " << cause;
      // With gas the gas forces move the particles too, and a gas solver
      // near its limits shows the same symptoms as a contact problem.
      if (ctx.state.gas.active)
        s << "; or, with the gas, the gas forces (the gas solver's courant diagnostic in the series says how close "
             "its step was to its limit; try a lower `every`)";
      throw RunError(s.str());
    };
    double ek = 0, mass = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!x[i].allFinite() || !v[i].allFinite())
        stop("particle " + std::to_string(id[i]) + " has a non-finite position or velocity",
             "the time step is too large for the contact stiffness, or particles were inserted overlapping");
      ek += 0.5 * m[i] * v[i].squaredNorm();
      mass += m[i];
    }
    // Overlaps: candidate pairs and walls.
    const std::uint32_t* a = st.neighbors.first();
    const std::uint32_t* b = st.neighbors.second();
    double worst = 0;
    for (std::size_t k = 0; k < st.neighbors.size(); ++k) {
      const std::uint32_t i = a[k], j = b[k];
      const double delta = r[i] + r[j] - (x[i] - x[j]).norm();
      worst = std::max(worst, delta / std::min(r[i], r[j]));
      if (delta > overlap_ * std::min(r[i], r[j]))
        stop("particles " + std::to_string(id[i]) + " and " + std::to_string(id[j]) + " overlap by " +
                 number_text(delta / std::min(r[i], r[j])) + " of the smaller radius (limit " + number_text(overlap_) +
                 ")",
             "the contact stiffness is too low for the impact speeds or loads, or the time step too large");
    }
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& w : st.walls) {
        const double delta = r[i] - (x[i] - w.point).dot(w.normal);
        worst = std::max(worst, delta / r[i]);
        if (delta > overlap_ * r[i])
          stop("particle " + std::to_string(id[i]) + " overlaps wall " + w.name + " by " + number_text(delta / r[i]) +
                   " of its radius (limit " + number_text(overlap_) + ")",
               "the contact stiffness is too low for the impact speeds or loads, or the time step too large");
      }
    const double floor = 0.5 * mass * vscale_ * vscale_;
    if (last_ek_ > 0 && ek > growth_ * last_ek_ && ek > floor)
      stop("the kinetic energy grew " + number_text(ek / last_ek_) + " times since the last check, to " +
               number_text(ek) + " J",
           "energy appearing without a source: a time step too large for the contact stiffness");
    last_ek_ = ek;
    ctx.state.diagnostics.publish(ek_series_, ctx.time, ek);
    ctx.state.diagnostics.publish(overlap_series_, ctx.time, worst);
  }

  // Checkpoints: the energy of the last check, the baseline of the growth test.
  void save(CheckpointWriter& w) override { w.put("last_kinetic_energy", last_ek_); }
  void load(const CheckpointReader& r) override { last_ek_ = r.number("last_kinetic_energy"); }

 private:
  std::string instance_;
  Diagnostics::Handle ek_series_ = 0, overlap_series_ = 0;
  double overlap_, growth_, vscale_;
  double last_ek_ = 0;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Watchdog>(Family::analysis))
