// Symplectic (semi-implicit) Euler, the first-order scheme of the paper
// (Zeilstra et al., PRE 77, 031309; see SPEC §2):
//     v_{n+1} = v_n + a(x_n) dt,      x_{n+1} = x_n + v_{n+1} dt
//     w_{n+1} = w_n + T_n / I dt
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate, SPEC §6; the
// per-species terms, e.g. gravity).
// Global error O(dt) in position; energy error bounded for oscillators.
//
// fused_integrate (granflow/stages.hpp): where the core lets step n's pass
// wait for the start of step n+1 (nothing looks at the particles in
// between), the same pass then also zeroes the forces and torques it read,
// in place of the core's clearing pass, which would read them again. Both
// are one loop (step()), the particle's inputs read into locals first, so
// the compiler contracts the multiply-adds alike and the two give the same
// bits (tested: restart_test.cpp).
#include <cstdint>

#include <granflow/parallel.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class SymplecticEuler final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("First-order symplectic Euler (kick, then drift)."); }
  static StageMask stages() { return bit(Stage::integrate) | bit(Stage::fused_integrate); }
  SymplecticEuler(const Parameters&, const BuildContext&) {}

  void run(Stage stage, RunContext& ctx) override {
    const IntegrationView p(ctx.state);
    const double dt = ctx.dt;
    const IntegrationArrays a = p.arrays();
    // (fused_integrate zeroes the forces and torques it reads: stages.hpp)
    const bool zero = stage == Stage::fused_integrate;
    double* const f = zero ? reinterpret_cast<double*>(ctx.state.particles.force()) : nullptr;
    double* const t = zero ? reinterpret_cast<double*>(ctx.state.particles.torque()) : nullptr;
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (zero && a.fg)
        step<true, true>(a, dt, lo, hi, f, t);
      else if (zero)
        step<false, true>(a, dt, lo, hi, f, t);
      else if (a.fg)
        step<true, false>(a, dt, lo, hi);
      else
        step<false, false>(a, dt, lo, hi);
    });
  }

 private:
  // On plain doubles, taken by value (IntegrationArrays says why): the loop
  // vectorises across particles. The same operations in the same order as
  // a = F/m + a_s (+ Fgas/m_gas), v += a dt, x += v dt, w += T (dt/I).
  template <bool kGas, bool kZero>
  static void step(const IntegrationArrays a, double dt, std::size_t lo, std::size_t hi, double* f_zero = nullptr,
                   double* t_zero = nullptr) {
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
      const double tx = a.t[3 * i], ty = a.t[3 * i + 1], tz = a.t[3 * i + 2];
      const double vx = a.v[3 * i] + ax * dt, vy = a.v[3 * i + 1] + ay * dt, vz = a.v[3 * i + 2] + az * dt;
      const double x0 = a.x[3 * i] + vx * dt, x1 = a.x[3 * i + 1] + vy * dt, x2 = a.x[3 * i + 2] + vz * dt;
      const double wx = a.w[3 * i] + tx * dt_I, wy = a.w[3 * i + 1] + ty * dt_I, wz = a.w[3 * i + 2] + tz * dt_I;
      if constexpr (kZero) {
        f_zero[3 * i] = 0, f_zero[3 * i + 1] = 0, f_zero[3 * i + 2] = 0;
        t_zero[3 * i] = 0, t_zero[3 * i + 1] = 0, t_zero[3 * i + 2] = 0;
      }
      a.v[3 * i] = vx, a.v[3 * i + 1] = vy, a.v[3 * i + 2] = vz;
      a.x[3 * i] = x0, a.x[3 * i + 1] = x1, a.x[3 * i + 2] = x2;
      a.w[3 * i] = wx, a.w[3 * i + 1] = wy, a.w[3 * i + 2] = wz;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<SymplecticEuler>(Family::integrator))
