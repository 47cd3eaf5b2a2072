// A closed, still, axis-aligned box: six plane walls x_lo, x_hi, y_lo, y_hi,
// z_lo, z_hi with inward normals. Contact laws give them their parameters by
// name (e.g. friction off on the two large faces).
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class Box final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("A still box of six plane walls.");
    s.vector3("lo", "m").default_vec3(Vec3::Zero()).describe("lower corner");
    s.vector3("hi", "m").make_required().describe("upper corner");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }
  Box(const Parameters& p, const BuildContext&) : lo_(p.vec3("lo")), hi_(p.vec3("hi")) {
    if ((hi_.array() <= lo_.array()).any()) throw p.error("hi", "must exceed lo in x, y and z");
  }
  void run(Stage, RunContext& ctx) override {
    if (!ctx.state.walls.empty()) throw RunError("box: the scene already has walls; use one box component");
    ctx.state.walls = box_walls(lo_, hi_);
  }

 private:
  Vec3 lo_, hi_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Box>(Family::boundary))
