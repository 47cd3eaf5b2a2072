// Symplectic (semi-implicit) Euler, the first-order scheme of the paper
// (Zeilstra et al., PRE 77, 031309; see SPEC §2):
//     v_{n+1} = v_n + a(x_n) dt,      x_{n+1} = x_n + v_{n+1} dt
//     w_{n+1} = w_n + T_n / I dt
// with a_i = F_i / m_coll,i + Fgas_i / m_gas,i + a_species(i) (the gas force,
// when there is gas, on the mass gas forces accelerate, SPEC §6; the
// per-species terms, e.g. gravity).
// Global error O(dt) in position; energy error bounded for oscillators.
#include <type_traits>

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
    auto pass = [&](auto with_gas) {
      parallel_ranges(p.n, ctx.settings.threads, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) {
          Vec3 a = p.f[i] / p.m[i] + p.acc[p.s[i]];
          if constexpr (decltype(with_gas)::value) a += p.fg[i] / p.mg[i];
          p.v[i] += a * dt;
          p.x[i] += p.v[i] * dt;
          p.w[i] += p.t[i] * (dt / p.I[i]);
        }
      });
    };
    if (p.fg)
      pass(std::true_type{});
    else
      pass(std::false_type{});
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<SymplecticEuler>(Family::integrator))
