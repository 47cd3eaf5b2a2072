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
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (p.fg)
        step<true>(p, dt, lo, hi);
      else
        step<false>(p, dt, lo, hi);
    });
  }

 private:
  // Plain doubles through restrict pointers held in locals, and `omp simd`:
  // the loop vectorises across particles. Through the view's Vec3s it did
  // not (each access split into a 2-wide and a scalar one, and any store
  // could alias the view, so its pointers were reloaded per particle). The
  // same operations in the same order as a = F/m + a_s (+ Fgas/m_gas),
  // v += a dt, x += v dt, w += T (dt/I).
  template <bool kGas>
  static void step(const IntegrationView& p, double dt, std::size_t lo, std::size_t hi) {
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
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      // (the components written out, and the species' acceleration read by
      // index: a loop over the components, or a pointer to the species'
      // row, keeps GCC 12 at -O2 from vectorising the particle loop)
      const std::size_t k = 3 * static_cast<std::size_t>(s[i]);
      const double dt_I = dt / I[i];
      double ax = f[3 * i] / m[i] + acc[k], ay = f[3 * i + 1] / m[i] + acc[k + 1],
             az = f[3 * i + 2] / m[i] + acc[k + 2];
      if constexpr (kGas) ax += fg[3 * i] / mg[i], ay += fg[3 * i + 1] / mg[i], az += fg[3 * i + 2] / mg[i];
      v[3 * i] += ax * dt, v[3 * i + 1] += ay * dt, v[3 * i + 2] += az * dt;
      x[3 * i] += v[3 * i] * dt, x[3 * i + 1] += v[3 * i + 1] * dt, x[3 * i + 2] += v[3 * i + 2] * dt;
      w[3 * i] += t[3 * i] * dt_I, w[3 * i + 1] += t[3 * i + 1] * dt_I, w[3 * i + 2] += t[3 * i + 2] * dt_I;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<SymplecticEuler>(Family::integrator))
