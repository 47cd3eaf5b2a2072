// A porous plate for the gas (SPEC §5): the gas flows through the box's
// floor (z_lo) or lid (z_hi) towards a fixed pressure p_b beyond it,
//     flux through the plate = rho* eps (u - w_plate) A,  u from the face's
//     momentum balance with the pressure drop (p_cell - p_b) over the distance
//     from the plate to the cell centre (docs/gas.md, "Porous plates"),
// while the particles still see a solid wall. Both plates porous: no
// pressure can build up under the bed (the paper's no-segregation case).
#include <granflow/gas.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class PrescribedPressure final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("A porous box plate for the gas at a prescribed pressure beyond it (particles still see a wall).");
    s.enumeration("wall", {"z_lo", "z_hi"}).make_required().describe("the plate: z_lo (floor) or z_hi (lid)");
    s.number("pressure", "Pa").default_number(1e5).above(0).describe("the gas pressure beyond the plate");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }
  PrescribedPressure(const Parameters& p, const BuildContext& b) : params_(p), instance_(b.instance) {}

  void run(Stage, RunContext& ctx) override {
    add_gas_boundary(ctx.state, params_, GasBoundary::Kind::pressure, params_.number("pressure"), instance_);
  }

 private:
  Parameters params_;
  std::string instance_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<PrescribedPressure>(Family::boundary))
