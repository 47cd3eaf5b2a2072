// Test plugin: a linear spring tying every particle to an anchor point,
//     F_i = -k (x_i - x_anchor),
// a harmonic oscillator with angular frequency w = sqrt(k / m_coll) and exact
// solution x(t) = x_anchor + (x0 - x_anchor) cos(w t) + v0 / w sin(w t).
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class HarmonicSpring final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Linear spring to an anchor (test force).");
    s.number("stiffness", "N/m").make_required().above(0).describe("spring constant k");
    s.vector3("anchor", "m").default_vec3(Vec3::Zero()).describe("rest position");
    return s;
  }
  static StageMask stages() { return bit(Stage::force); }
  HarmonicSpring(const Parameters& p, const BuildContext&) : k_(p.number("stiffness")), anchor_(p.vec3("anchor")) {}

  void run(Stage, RunContext& ctx) override {
    auto& P = ctx.state.particles;
    for (std::size_t i = 0; i < P.size(); ++i) P.force()[i] += -k_ * (P.position()[i] - anchor_);
  }

 private:
  double k_;
  Vec3 anchor_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<HarmonicSpring>(Family::force))
