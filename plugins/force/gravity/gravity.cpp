// Gravity: a uniform body force on every particle.
//
// Equation: the weight of the gravitational mass, F = m_grav g, acting on the
// mass collisions see, so the acceleration term is
//     a_s = f_s (m_grav / m_coll) g = f_s (rho_grav,s / rho_coll,s) g
// per species s (SPEC §6, mass splitting: Zeilstra et al., PRE 77, 031309),
// with an optional extra factor f_s per species (default 1; f = 0 switches
// gravity off for that species). Declared as a per-species term that the
// integrator adds in its own pass (no pass over the particles here). At
// setup it records g in the state: the gas feels gravity too (SPEC §3).
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class Gravity final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Uniform gravity, a per-species acceleration term: (m_grav / m_coll) g, so that split masses weigh right.");
    s.vector3("g", "m/s^2").default_vec3({0, 0, -9.81}).describe("gravitational acceleration vector");
    ParamSchema f("Extra factor for one species.");
    f.string("species").make_required().describe("species name");
    f.number("factor").make_required().at_least(0).describe("multiplies g for this species");
    s.list_of_blocks("species_factors", f).describe("per-species factors (unlisted species: 1)");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::pre_force); }

  Gravity(const Parameters& p, const BuildContext& b) : g_(p.vec3("g")) {
    const Vec3 g = g_;
    std::vector<double> factor(static_cast<std::size_t>(b.species.size()), 1.0);
    if (p.has("species_factors")) {
      for (const auto& item : p.blocks("species_factors")) {
        const int s = b.species.require(item, "species");
        factor[static_cast<std::size_t>(s)] = item.number("factor");
      }
    }
    for (int s = 0; s < b.species.size(); ++s) {
      const Species& sp = b.species[s];
      accel_.push_back(factor[static_cast<std::size_t>(s)] * (sp.density_gravity / sp.density_collision) * g);
    }
  }

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup) {
      ctx.state.gravity = g_;
      return;
    }
    for (std::size_t s = 0; s < accel_.size(); ++s) ctx.state.species_acceleration[s] += accel_[s];
  }

 private:
  Vec3 g_;
  std::vector<Vec3> accel_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Gravity>(Family::force))
