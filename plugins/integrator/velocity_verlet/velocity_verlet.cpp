// Velocity Verlet (second order, time-reversible):
//     initial_integrate:  v_{n+1/2} = v_n + a_n dt/2,   x_{n+1} = x_n + v_{n+1/2} dt
//     (forces at x_{n+1})
//     integrate:          v_{n+1} = v_{n+1/2} + a_{n+1} dt/2
// with a_i = F_i / m_coll,i + a_species(i); angular velocity the same way with
// T / I. Exact for constant acceleration; global error O(dt^2).
// Reference: Swope, Andersen, Berens, Wilson, J. Chem. Phys. 76, 637 (1982).
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class VelocityVerlet final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("Second-order velocity Verlet (half kick, drift, half kick)."); }
  static StageMask stages() { return bit(Stage::initial_integrate) | bit(Stage::integrate); }
  VelocityVerlet(const Parameters&, const BuildContext&) {}

  void run(Stage stage, RunContext& ctx) override {
    auto& P = ctx.state.particles;
    const Vec3* acc = ctx.state.species_acceleration.data();
    const double h = 0.5 * ctx.dt;
    Vec3* x = P.position();
    Vec3* v = P.velocity();
    Vec3* w = P.angular_velocity();
    const Vec3* f = P.force();
    const Vec3* t = P.torque();
    const double* m = P.mass_collision();
    const double* I = P.inertia();
    const std::int32_t* s = P.species();
    const std::size_t n = P.size();
    if (stage == Stage::initial_integrate) {
      const double dt = ctx.dt;
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += (f[i] / m[i] + acc[s[i]]) * h;
        x[i] += v[i] * dt;
        w[i] += t[i] * (h / I[i]);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += (f[i] / m[i] + acc[s[i]]) * h;
        w[i] += t[i] * (h / I[i]);
      }
    }
  }
};

void register_components(Registrar& r) {
  r.add<VelocityVerlet>("velocity_verlet", "integrator", "Second-order velocity Verlet");
}

}  // namespace

GRANFLOW_PLUGIN("velocity_verlet", "1.0.0", "Velocity Verlet integrator", register_components)
