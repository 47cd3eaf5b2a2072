// Velocity Verlet (second order, time-reversible):
//     initial_integrate:  v_{n+1/2} = v_n + a_n dt/2,   x_{n+1} = x_n + v_{n+1/2} dt
//     (forces at x_{n+1})
//     integrate:          v_{n+1} = v_{n+1/2} + a_{n+1} dt/2
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate: SPEC §6); angular
// velocity the same way with T / I. Exact for constant acceleration; global error O(dt^2).
// Reference: Swope, Andersen, Berens, Wilson, J. Chem. Phys. 76, 637 (1982).
#include <cstdint>
#include <type_traits>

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
    const double h = 0.5 * ctx.dt, dt = ctx.dt;
    // One pass: the drift joins the first half kick; the second half kick
    // does not touch the positions at all.
    // Plain doubles and `omp simd`: the loop vectorises (Eigen's 3-vectors
    // would split each access into a 2-wide and a scalar one).
    auto* x = reinterpret_cast<double*>(p.x);
    auto* v = reinterpret_cast<double*>(p.v);
    auto* w = reinterpret_cast<double*>(p.w);
    const auto* f = reinterpret_cast<const double*>(p.f);
    const auto* t = reinterpret_cast<const double*>(p.t);
    const auto* acc = reinterpret_cast<const double*>(p.acc);
    const auto* fg = reinterpret_cast<const double*>(p.fg);
    const double* m = p.m;
    const double* mg = p.mg;
    const double* I = p.I;
    const std::int32_t* s = p.s;
    auto pass = [&](auto with_drift, auto with_gas) {
      parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
#pragma omp simd
        for (std::size_t i = lo; i < hi; ++i) {
          const double hm = h / m[i], hI = h / I[i];
          const double* a = acc + 3 * static_cast<std::size_t>(s[i]);
          for (std::size_t c = 0; c < 3; ++c) {
            v[3 * i + c] += f[3 * i + c] * hm + a[c] * h;
            if constexpr (decltype(with_gas)::value) v[3 * i + c] += fg[3 * i + c] * (h / mg[i]);
            w[3 * i + c] += t[3 * i + c] * hI;
            if constexpr (decltype(with_drift)::value) x[3 * i + c] += v[3 * i + c] * dt;
          }
        }
      });
    };
    // A scene without gas reads no gas force at all.
    if (stage == Stage::initial_integrate) {
      if (fg)
        pass(std::true_type{}, std::true_type{});
      else
        pass(std::true_type{}, std::false_type{});
    } else {
      if (fg)
        pass(std::false_type{}, std::true_type{});
      else
        pass(std::false_type{}, std::false_type{});
    }
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<VelocityVerlet>(Family::integrator))
