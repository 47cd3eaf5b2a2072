// Velocity Verlet (second order, time-reversible):
//     initial_integrate:  v_{n+1/2} = v_n + a_n dt/2,   x_{n+1} = x_n + v_{n+1/2} dt
//     (forces at x_{n+1})
//     integrate:          v_{n+1} = v_{n+1/2} + a_{n+1} dt/2
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate: SPEC §6); angular
// velocity the same way with T / I. Exact for constant acceleration; global error O(dt^2).
// Reference: Swope, Andersen, Berens, Wilson, J. Chem. Phys. 76, 637 (1982).
//
// fused_integrate (granflow/stages.hpp): where the core lets the second half
// kick of step n wait, it comes with the first half kick and drift of step
// n+1 in one pass (both kicks use a_{n+1}: nothing changes the forces in
// between), one read of the particles instead of two; the pass then zeroes
// the forces and torques it read, for the next force evaluation, in place of
// the core's clearing pass. Both paths are one
// loop (pass()), so that the compiler contracts its multiply-adds alike and
// the fused pass gives the two passes' bits (tested).
#include <algorithm>
#include <cstdint>

#include <granflow/parallel.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class VelocityVerlet final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("Second-order velocity Verlet (half kick, drift, half kick)."); }
  static StageMask stages() {
    return bit(Stage::initial_integrate) | bit(Stage::integrate) | bit(Stage::fused_integrate);
  }
  VelocityVerlet(const Parameters&, const BuildContext&) {}

  void run(Stage stage, RunContext& ctx) override {
    const IntegrationView p(ctx.state);
    const double dt = ctx.dt;
    // One pass: the drift joins the first half kick; the second half kick
    // does not touch the positions at all. A scene without gas reads no gas
    // force at all.
    const bool drift = stage != Stage::integrate, both = stage == Stage::fused_integrate;
    const IntegrationArrays a = p.arrays();
    // (fused_integrate zeroes the forces and torques it reads: stages.hpp)
    double* const f = both ? reinterpret_cast<double*>(ctx.state.particles.force()) : nullptr;
    double* const t = both ? reinterpret_cast<double*>(ctx.state.particles.torque()) : nullptr;
    parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
      if (both && a.fg)
        pass<2, true>(a, dt, lo, hi, f, t);
      else if (both)
        pass<2, false>(a, dt, lo, hi, f, t);
      else if (drift && a.fg)
        pass<1, true>(a, dt, lo, hi);
      else if (drift)
        pass<1, false>(a, dt, lo, hi);
      else if (a.fg)
        pass<0, true>(a, dt, lo, hi);
      else
        pass<0, false>(a, dt, lo, hi);
    });
  }

 private:
  // On plain doubles, taken by value (IntegrationArrays says why): the loop
  // vectorises across particles. The three components are written out and
  // the species' acceleration is read by index, not through a pointer: a
  // loop over the components, or the pointer, keeps GCC 12 at -O2 from
  // vectorising.
  // A pass over [lo, hi) with kKicks half kicks a particle (0: the second half kick alone at
  // `integrate`, as 1 without the drift; 1: a half kick and the drift; 2: two
  // half kicks and the drift, fused_integrate). The particle's inputs are read
  // into locals first (no store can then make the compiler read them again),
  // each kick's increments are computed once and added kick by kick, in the
  // order a single kick adds them: so the fused pass gives the two passes'
  // bits (GCC contracts f hm + acc h and v + fg hg alike in both).
  template <int kKicks, bool kGas>
  static void pass(const IntegrationArrays a, double dt, std::size_t lo, std::size_t hi, double* f_zero = nullptr,
                   double* t_zero = nullptr) {
    const double h = 0.5 * dt;
    constexpr int kKickCount = std::max(kKicks, 1);
#pragma omp simd
    for (std::size_t i = lo; i < hi; ++i) {
      const double hm = h / a.m[i], hI = h / a.I[i];
      const std::size_t k = 3 * static_cast<std::size_t>(a.s[i]);
      const double dvx = a.f[3 * i] * hm + a.acc[k] * h, dvy = a.f[3 * i + 1] * hm + a.acc[k + 1] * h,
                   dvz = a.f[3 * i + 2] * hm + a.acc[k + 2] * h;
      const double tx = a.t[3 * i], ty = a.t[3 * i + 1], tz = a.t[3 * i + 2];
      double vx = a.v[3 * i], vy = a.v[3 * i + 1], vz = a.v[3 * i + 2];
      double wx = a.w[3 * i], wy = a.w[3 * i + 1], wz = a.w[3 * i + 2];
      for (int kick = 0; kick < kKickCount; ++kick) {
        vx += dvx, vy += dvy, vz += dvz;
        if constexpr (kGas) {
          const double hg = h / a.mg[i];
          vx += a.fg[3 * i] * hg, vy += a.fg[3 * i + 1] * hg, vz += a.fg[3 * i + 2] * hg;
        }
        wx += tx * hI, wy += ty * hI, wz += tz * hI;
      }
      if constexpr (kKicks == 2) {
        f_zero[3 * i] = 0, f_zero[3 * i + 1] = 0, f_zero[3 * i + 2] = 0;
        t_zero[3 * i] = 0, t_zero[3 * i + 1] = 0, t_zero[3 * i + 2] = 0;
      }
      a.v[3 * i] = vx, a.v[3 * i + 1] = vy, a.v[3 * i + 2] = vz;
      a.w[3 * i] = wx, a.w[3 * i + 1] = wy, a.w[3 * i + 2] = wz;
      if constexpr (kKicks > 0) a.x[3 * i] += vx * dt, a.x[3 * i + 1] += vy * dt, a.x[3 * i + 2] += vz * dt;
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<VelocityVerlet>(Family::integrator))
