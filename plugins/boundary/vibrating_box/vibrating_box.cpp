// A closed box of six plane walls moved as a whole along z:
//     z(t) = A sin(2 pi f t + phi),   v(t) = 2 pi f A cos(2 pi f t + phi)
// (SPEC §5). Given either the amplitude A or the dimensionless peak
// acceleration Gamma = A (2 pi f)^2 / g (SPEC §1). The walls' velocity enters
// the contact forces (normal on the top and bottom, tangential on the sides).
// The walls are placed at the time the forces are evaluated, and their
// velocity taken at the time of the particle velocities (see component.hpp).
// Checkpoints: nothing of its own to save. Its phase is a function of the
// time, which the core restores, and the walls it placed are in the state.
#include <cmath>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class VibratingBox final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("A box of six plane walls shaken vertically, z = A sin(2 pi f t + phase).");
    s.vector3("lo", "m").default_vec3(Vec3::Zero()).describe("lower corner at rest (z = 0 of the motion)");
    s.vector3("hi", "m").make_required().describe("upper corner at rest");
    s.number("frequency", "Hz").make_required().above(0).describe("shaking frequency f");
    s.number("amplitude", "m").at_least(0).describe("amplitude A (give this or gamma)");
    s.number("gamma").at_least(0).describe(
        "peak acceleration over g, Gamma = A (2 pi f)^2 / g (give this or amplitude)");
    s.number("g", "m/s^2").default_number(9.81).above(0).describe("g used to turn gamma into an amplitude");
    s.number("phase", "rad").default_number(0).describe("phase phi of the motion at t = 0");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::pre_force); }

  VibratingBox(const Parameters& p, const BuildContext&)
      : lo_(p.vec3("lo")), hi_(p.vec3("hi")), omega_(2 * M_PI * p.number("frequency")), phase_(p.number("phase")) {
    if ((hi_.array() <= lo_.array()).any()) throw p.error("hi", "must exceed lo in x, y and z");
    if (p.has("amplitude") == p.has("gamma"))
      throw p.error(p.has("amplitude") ? "gamma" : "amplitude", "give exactly one of `amplitude` and `gamma`");
    amplitude_ = p.has("amplitude") ? p.number("amplitude") : p.number("gamma") * p.number("g") / (omega_ * omega_);
  }

  double amplitude() const { return amplitude_; }

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup) {
      if (!ctx.state.walls.empty()) throw RunError("vibrating_box: the scene already has walls; use one box component");
      ctx.state.walls = box_walls(lo_, hi_);
      base_.clear();
      for (auto& w : ctx.state.walls) {
        base_.push_back(w.point);
        w.travel = Vec3(0, 0, amplitude_);
      }
    }
    // Position at the time of the particles' positions, velocity at the time
    // of their velocities (they differ by dt/2 under velocity Verlet).
    const Vec3 offset(0, 0, amplitude_ * std::sin(omega_ * ctx.time + phase_));
    // While the bed settles before the run the box stands still at its start.
    const Vec3 velocity(0, 0, ctx.settling ? 0.0 : amplitude_ * omega_ * std::cos(omega_ * ctx.velocity_time + phase_));
    for (std::size_t k = 0; k < base_.size(); ++k) {
      ctx.state.walls[k].point = base_[k] + offset;
      ctx.state.walls[k].velocity = velocity;
    }
  }

 private:
  Vec3 lo_, hi_;
  double omega_, phase_, amplitude_ = 0;
  std::vector<Vec3> base_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<VibratingBox>(Family::boundary))
