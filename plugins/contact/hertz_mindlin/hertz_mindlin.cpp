// Hertz normal and Mindlin (no-slip) tangential contact with Coulomb friction
// and the damping of Tsuji et al. (Powder Technol. 71, 239, 1992) in the form
// of Di Renzo and Di Maio (Chem. Eng. Sci. 59, 525, 2004), as LIGGGHTS'
// hertz/mindlin uses it. Same interface as linear_spring_dashpot, so a scene
// swaps the law by changing its `type` and giving the material instead of springs.
//
// For two spheres of the same material (Young's modulus E, Poisson ratio nu):
//     E* = E / (2 (1 - nu^2)),   G* = E / (4 (2 - nu)(1 + nu)),
//     R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j)
// and for a particle on a wall of the same material R* = r_i, m* = m_i.
//     S_n = 2 E* sqrt(R* delta),   S_t = 8 G* sqrt(R* delta)
//     F_n = (4/3) E* sqrt(R*) delta^(3/2) - gamma_n v_n,   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)
//     k_t = S_t,                                           eta_t   = -2 sqrt(5/6) beta sqrt(S_t m*)
//     beta = ln e / sqrt(ln^2 e + pi^2)
// with the tangential spring history and Coulomb truncation of
// granflow/contact_loop.hpp. The elastic (e = 1) contact lasts
//     t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
// for an impact at normal speed v (Johnson, Contact Mechanics, 1985, §11.4).
#include <cmath>

#include <granflow/contact_loop.hpp>
#include <granflow/contact_table.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct MaterialInput {
  double E = 0, nu = 0, e = 1, mu = 0;
};
struct Material {
  double e_star = 0, g_star = 0, beta = 0, mu = 0;
  double E = 0, nu = 0;  // as given, for the time-step guard
};

Material make_material(const MaterialInput& in) {
  const double le = std::log(in.e);
  return {in.E / (2 * (1 - in.nu * in.nu)),
          in.E / (4 * (2 - in.nu) * (1 + in.nu)),
          le / std::sqrt(le * le + M_PI * M_PI),
          in.mu,
          in.E,
          in.nu};
}

// Every parameter a scene, a species pair or a wall may set, declared once.
const LawParameters<MaterialInput>& parameters() {
  static const auto declared = [] {
    LawParameters<MaterialInput> d(
        "Hertz-Mindlin contacts (Tsuji damping) with tangential history and Coulomb sliding.");
    d.number("young_modulus", &MaterialInput::E, "Pa").make_required().above(0).describe("Young's modulus E");
    d.number("poisson_ratio", &MaterialInput::nu).make_required().at_least(0).below(0.5).describe("Poisson ratio nu");
    d.number("restitution", &MaterialInput::e)
        .make_required()
        .above(0)
        .at_most(1)
        .describe("normal restitution e (sets the damping)");
    d.number("friction", &MaterialInput::mu).default_number(0).at_least(0).describe("Coulomb friction coefficient mu");
    return d;
  }();
  return declared;
}

MaterialInput read(const Parameters& p, const MaterialInput& base) { return parameters().read(p, base); }

class HertzMindlin final : public ContactLaw<HertzMindlin, MaterialInput, Material> {
 public:
  static ParamSchema schema() { return parameters().component_schema(); }

  HertzMindlin(const Parameters& p, const BuildContext& b) : ContactLaw(p, b.species, read, make_material) {}

  // Hertz contact time depends on the impact speed; the guard uses the
  // Rayleigh time of the smallest particle, the usual bound for Hertz DEM:
  //     t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766),  G = E / (2 (1 + nu))
  // (Li, Xu and Thornton, Powder Technol. 160, 219, 2005).
  std::optional<StepLimit> step_limit(const State& st) const override {
    const auto ex = species_extremes(st);
    std::optional<StepLimit> best;
    for (int a = 0; a < static_cast<int>(table_.species_count()); ++a) {
      const double r = ex.smallest[static_cast<std::size_t>(a)];
      if (!std::isfinite(r)) continue;
      const Material& m = table_.pair(a, a);
      const double rho = st.species[a].density_collision, G = m.E / (2 * (1 + m.nu));
      const double t = M_PI * r * std::sqrt(rho / G) / (0.1631 * m.nu + 0.8766);
      if (!best || t < best->contact_time)
        best =
            StepLimit{t,
                      "the Rayleigh time of the smallest " + st.species[a].name + " particle (r = " + number_text(r) +
                          " m, E = " + number_text(m.E) + " Pa, nu = " + number_text(m.nu) + ")",
                      ""};
    }
    if (best) best->set_by = values_and_places({"young_modulus", "poisson_ratio"});
    return best;
  }

  // The force law per contact (called by the shared loop).
  static ContactCoefficients coefficients(const Material& m, const ContactKinematics& c) {
    constexpr double k56 = 1.8257418583505538;  // 2 sqrt(5/6)
    const double root = std::sqrt(c.r_eff * c.delta);
    const double sn = 2 * m.e_star * root, st = 8 * m.g_star * root;
    const double fn = (4.0 / 3.0) * m.e_star * root * c.delta + k56 * m.beta * std::sqrt(sn * c.m_eff) * c.vn;
    return {fn, st, -k56 * m.beta * std::sqrt(st * c.m_eff), m.mu};
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<HertzMindlin>(Family::contact))
