// Holds the particles of some species where they are (a fixed packed bed for
// the Ergun test, a pinned sphere): at post_force, after every force, their
// forces, torques, gas forces and their species' acceleration terms are set
// to zero, and they start at rest, so the integrator leaves them in place
// (a = 0, v = 0) while the gas still feels their drag. At post_step, after
// the gas step set the gas forces for the next interval, theirs are zeroed
// again (velocity Verlet's first half kick would use them).
// Equation: x_i(t) = x_i(0), v_i = w_i = 0 for i in the frozen species.
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class FrozenParticles final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Freezes the particles of the given species in place (they still exert drag on the gas).");
    s.list("species", ParamType::String).items(1).describe("the species to freeze (default: every species)");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::post_force) | bit(Stage::post_step); }

  FrozenParticles(const Parameters& p, const BuildContext& b)
      : frozen_(static_cast<std::size_t>(b.species.size()), !p.has("species")) {
    if (p.has("species"))
      for (const auto& name : p.strings("species"))
        frozen_[static_cast<std::size_t>(b.species.require(p, "species", name))] = true;
  }

  void run(Stage stage, RunContext& ctx) override {
    auto& P = ctx.state.particles;
    const std::int32_t* s = P.species();
    Vec3* f = P.force();
    Vec3* t = P.torque();
    std::vector<Vec3>& fg = ctx.state.gas.force;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!frozen_[static_cast<std::size_t>(s[i])]) continue;
      if (stage == Stage::setup) {
        P.velocity()[i] = Vec3::Zero();
        P.angular_velocity()[i] = Vec3::Zero();
      }
      f[i] = t[i] = Vec3::Zero();
      if (fg.size() == P.size()) fg[i] = Vec3::Zero();
    }
    if (stage == Stage::post_force)
      for (std::size_t k = 0; k < frozen_.size(); ++k)
        if (frozen_[k]) ctx.state.species_acceleration[k] = Vec3::Zero();
  }

 private:
  std::vector<bool> frozen_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<FrozenParticles>(Family::force))
