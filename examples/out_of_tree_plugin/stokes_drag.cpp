// Stokes drag in a uniform, steady gas (an example plugin built out of tree).
//
// Equation: F_d = 3 pi mu_g d (u - v), the creeping-flow drag on a sphere of
// diameter d = 2 r moving at v through gas of viscosity mu_g flowing at u
// (Stokes 1851; valid for Re = rho_g d |u - v| / mu_g << 1).
// A particle falling from rest under gravity approaches the terminal velocity
//     v_t = m g / (3 pi mu_g d)
// exponentially with relaxation time tau = m / (3 pi mu_g d).
#include <cmath>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class StokesDrag final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Stokes drag from a uniform gas at rest or in uniform flow.");
    s.number("viscosity", "Pa s").default_number(1.8e-5).above(0).describe("gas dynamic viscosity mu_g");
    s.vector3("gas_velocity", "m/s").default_vec3(Vec3::Zero()).describe("uniform gas velocity u");
    return s;
  }
  static StageMask stages() { return bit(Stage::force); }

  StokesDrag(const Parameters& p, const BuildContext&) : mu_(p.number("viscosity")), u_(p.vec3("gas_velocity")) {}

  void run(Stage, RunContext& ctx) override {
    auto& P = ctx.state.particles;
    Vec3* f = P.force();
    const Vec3* v = P.velocity();
    const double* r = P.radius();
    for (std::size_t i = 0; i < P.size(); ++i) f[i] += 3.0 * M_PI * mu_ * (2.0 * r[i]) * (u_ - v[i]);
  }

 private:
  double mu_;
  Vec3 u_;
};

void register_components(Registrar& r) {
  r.add<StokesDrag>("stokes_drag", "drag", "Stokes drag F = 3 pi mu d (u - v) in a uniform gas");
}

}  // namespace

GRANFLOW_PLUGIN("stokes_drag", "0.1.0", "Stokes drag example (out of tree)", register_components)
