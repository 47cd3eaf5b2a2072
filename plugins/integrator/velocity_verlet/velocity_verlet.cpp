// Velocity Verlet (second order, time-reversible):
//     initial_integrate:  v_{n+1/2} = v_n + a_n dt/2,   x_{n+1} = x_n + v_{n+1/2} dt
//     (forces at x_{n+1})
//     integrate:          v_{n+1} = v_{n+1/2} + a_{n+1} dt/2
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate: SPEC §6); angular
// velocity the same way with T / I. Exact for constant acceleration; global error O(dt^2).
// Reference: Swope, Andersen, Berens, Wilson, J. Chem. Phys. 76, 637 (1982).
#include <cstdint>

#include <granflow/parallel.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class VelocityVerlet final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("Second-order velocity Verlet (half kick, drift, half kick)."); }
  static StageMask stages() { return bit(Stage::initial_integrate) | bit(Stage::integrate); }
  VelocityVerlet(const Parameters&, const BuildContext&) {}

  void run(Stage stage, RunContext& ctx) override {
    const IntegrationView p(ctx.state);
    const double dt = ctx.dt;
    // One pass: the drift joins the first half kick; the second half kick
    // does not touch the positions at all. A scene without gas reads no gas
    // force at all.
    const bool drift = stage == Stage::initial_integrate;
    const IntegrationArrays a = p.arrays();
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (drift && a.fg)
        half_kick<true, true>(a, dt, lo, hi);
      else if (drift)
        half_kick<true, false>(a, dt, lo, hi);
      else if (a.fg)
        half_kick<false, true>(a, dt, lo, hi);
      else
        half_kick<false, false>(a, dt, lo, hi);
    });
  }

 private:
  // On plain doubles, taken by value (IntegrationArrays says why): the loop
  // vectorises across particles. The three components are written out and
  // the species' acceleration is read by index, not through a pointer: a
  // loop over the components, or the pointer, keeps GCC 12 at -O2 from
  // vectorising.
  template <bool kDrift, bool kGas>
  static void half_kick(const IntegrationArrays a, double dt, std::size_t lo, std::size_t hi) {
    const double h = 0.5 * dt;
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      const double hm = h / a.m[i], hI = h / a.I[i];
      const std::size_t k = 3 * static_cast<std::size_t>(a.s[i]);
      a.v[3 * i] += a.f[3 * i] * hm + a.acc[k] * h;
      a.v[3 * i + 1] += a.f[3 * i + 1] * hm + a.acc[k + 1] * h;
      a.v[3 * i + 2] += a.f[3 * i + 2] * hm + a.acc[k + 2] * h;
      if constexpr (kGas) {
        const double hg = h / a.mg[i];
        a.v[3 * i] += a.fg[3 * i] * hg, a.v[3 * i + 1] += a.fg[3 * i + 1] * hg, a.v[3 * i + 2] += a.fg[3 * i + 2] * hg;
      }
      a.w[3 * i] += a.t[3 * i] * hI, a.w[3 * i + 1] += a.t[3 * i + 1] * hI, a.w[3 * i + 2] += a.t[3 * i + 2] * hI;
      if constexpr (kDrift)
        a.x[3 * i] += a.v[3 * i] * dt, a.x[3 * i + 1] += a.v[3 * i + 1] * dt, a.x[3 * i + 2] += a.v[3 * i + 2] * dt;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<VelocityVerlet>(Family::integrator))
