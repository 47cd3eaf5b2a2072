// Symplectic (semi-implicit) Euler, the first-order scheme of the paper
// (Zeilstra et al., PRE 77, 031309; see SPEC §2):
//     v_{n+1} = v_n + a(x_n) dt,      x_{n+1} = x_n + v_{n+1} dt
//     w_{n+1} = w_n + T_n / I dt
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate, SPEC §6; the
// per-species terms, e.g. gravity).
// Global error O(dt) in position; energy error bounded for oscillators.
#include <cstdint>

#include <granflow/parallel.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class SymplecticEuler final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("First-order symplectic Euler (kick, then drift)."); }
  static StageMask stages() { return bit(Stage::integrate); }
  SymplecticEuler(const Parameters&, const BuildContext&) {}

  void run(Stage, RunContext& ctx) override {
    const IntegrationView p(ctx.state);
    const double dt = ctx.dt;
    const IntegrationArrays a = p.arrays();
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (a.fg)
        step<true>(a, dt, lo, hi);
      else
        step<false>(a, dt, lo, hi);
    });
  }

 private:
  // On plain doubles, taken by value (IntegrationArrays says why): the loop
  // vectorises across particles. The same operations in the same order as
  // a = F/m + a_s (+ Fgas/m_gas), v += a dt, x += v dt, w += T (dt/I).
  template <bool kGas>
  static void step(const IntegrationArrays a, double dt, std::size_t lo, std::size_t hi) {
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      // (the components written out, and the species' acceleration read by
      // index: a loop over the components, or a pointer to the species'
      // row, keeps GCC 12 at -O2 from vectorising the particle loop)
      const std::size_t k = 3 * static_cast<std::size_t>(a.s[i]);
      const double dt_I = dt / a.I[i];
      double ax = a.f[3 * i] / a.m[i] + a.acc[k], ay = a.f[3 * i + 1] / a.m[i] + a.acc[k + 1],
             az = a.f[3 * i + 2] / a.m[i] + a.acc[k + 2];
      if constexpr (kGas) ax += a.fg[3 * i] / a.mg[i], ay += a.fg[3 * i + 1] / a.mg[i], az += a.fg[3 * i + 2] / a.mg[i];
      a.v[3 * i] += ax * dt, a.v[3 * i + 1] += ay * dt, a.v[3 * i + 2] += az * dt;
      a.x[3 * i] += a.v[3 * i] * dt, a.x[3 * i + 1] += a.v[3 * i + 1] * dt, a.x[3 * i + 2] += a.v[3 * i + 2] * dt;
      a.w[3 * i] += a.t[3 * i] * dt_I, a.w[3 * i + 1] += a.t[3 * i + 1] * dt_I, a.w[3 * i + 2] += a.t[3 * i + 2] * dt_I;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<SymplecticEuler>(Family::integrator))
