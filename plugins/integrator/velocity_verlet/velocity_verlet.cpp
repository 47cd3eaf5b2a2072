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
    const bool drift = stage == Stage::initial_integrate, gas = p.fg != nullptr;
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (drift && gas)
        half_kick<true, true>(p, dt, lo, hi);
      else if (drift)
        half_kick<true, false>(p, dt, lo, hi);
      else if (gas)
        half_kick<false, true>(p, dt, lo, hi);
      else
        half_kick<false, false>(p, dt, lo, hi);
    });
  }

 private:
  // Plain doubles through restrict pointers held in locals, and `omp simd`:
  // the loop vectorises across particles (Eigen's 3-vectors would split each
  // access into a 2-wide and a scalar one, and a store through the view
  // could alias it). The three components are written out and the species'
  // acceleration is read by index, not through a pointer: a loop over the
  // components, or the pointer, keeps GCC 12 at -O2 from vectorising.
  template <bool kDrift, bool kGas>
  static void half_kick(const IntegrationView& p, double dt, std::size_t lo, std::size_t hi) {
    double* __restrict x = reinterpret_cast<double*>(p.x);
    double* __restrict v = reinterpret_cast<double*>(p.v);
    double* __restrict w = reinterpret_cast<double*>(p.w);
    const double* __restrict f = reinterpret_cast<const double*>(p.f);
    const double* __restrict t = reinterpret_cast<const double*>(p.t);
    const double* __restrict acc = reinterpret_cast<const double*>(p.acc);
    const double* __restrict fg = reinterpret_cast<const double*>(p.fg);
    const double* __restrict m = p.m;
    const double* __restrict mg = p.mg;
    const double* __restrict I = p.I;
    const std::int32_t* __restrict s = p.s;
    const double h = 0.5 * dt;
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      const double hm = h / m[i], hI = h / I[i];
      const std::size_t k = 3 * static_cast<std::size_t>(s[i]);
      v[3 * i] += f[3 * i] * hm + acc[k] * h;
      v[3 * i + 1] += f[3 * i + 1] * hm + acc[k + 1] * h;
      v[3 * i + 2] += f[3 * i + 2] * hm + acc[k + 2] * h;
      if constexpr (kGas) {
        const double hg = h / mg[i];
        v[3 * i] += fg[3 * i] * hg, v[3 * i + 1] += fg[3 * i + 1] * hg, v[3 * i + 2] += fg[3 * i + 2] * hg;
      }
      w[3 * i] += t[3 * i] * hI, w[3 * i + 1] += t[3 * i + 1] * hI, w[3 * i + 2] += t[3 * i + 2] * hI;
      if constexpr (kDrift)
        x[3 * i] += v[3 * i] * dt, x[3 * i + 1] += v[3 * i + 1] * dt, x[3 * i + 2] += v[3 * i + 2] * dt;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<VelocityVerlet>(Family::integrator))
