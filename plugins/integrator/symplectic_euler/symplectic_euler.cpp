// Symplectic (semi-implicit) Euler, the first-order scheme of the paper
// (Zeilstra et al., PRE 77, 031309; see SPEC §2):
//     v_{n+1} = v_n + a(x_n) dt,      x_{n+1} = x_n + v_{n+1} dt
//     w_{n+1} = w_n + T_n / I dt
// with a_i = F_i / m_coll,i + a_species(i) (the per-species terms, e.g. gravity).
// Global error O(dt) in position; energy error bounded for oscillators.
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class SymplecticEuler final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("First-order symplectic Euler (kick, then drift)."); }
  static StageMask stages() { return bit(Stage::integrate); }
  SymplecticEuler(const Parameters&, const BuildContext&) {}

  void run(Stage, RunContext& ctx) override {
    auto& P = ctx.state.particles;
    const Vec3* acc = ctx.state.species_acceleration.data();
    const double dt = ctx.dt;
    Vec3* x = P.position();
    Vec3* v = P.velocity();
    Vec3* w = P.angular_velocity();
    const Vec3* f = P.force();
    const Vec3* t = P.torque();
    const double* m = P.mass_collision();
    const double* I = P.inertia();
    const std::int32_t* s = P.species();
    const std::size_t n = P.size();
    for (std::size_t i = 0; i < n; ++i) {
      v[i] += (f[i] / m[i] + acc[s[i]]) * dt;
      x[i] += v[i] * dt;
      w[i] += t[i] * (dt / I[i]);
    }
  }
};

void register_components(Registrar& r) {
  r.add<SymplecticEuler>("symplectic_euler", "integrator", "First-order symplectic Euler, as in the paper");
}

}  // namespace

GRANFLOW_PLUGIN("symplectic_euler", "1.0.0", "Symplectic Euler integrator", register_components)
