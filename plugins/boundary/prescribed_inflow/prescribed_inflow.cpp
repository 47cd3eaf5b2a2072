// A gas inflow through a porous box plate (a fluidised bed's distributor):
// gas enters through the floor (z_lo) or lid (z_hi) at a prescribed
// superficial velocity U relative to the plate,
//     mass flow into the box = rho_cell U A,
// with rho_cell the density of the open cell at the plate at the start of the
// gas step (isothermal gas entering at the pressure it meets), while the
// particles still see a solid wall. Pair it with a prescribed_pressure on the
// other plate, where the gas leaves.
#include <granflow/gas.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class PrescribedInflow final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Gas inflow at a prescribed superficial velocity through a porous box plate (particles still see a wall).");
    s.enumeration("wall", {"z_lo", "z_hi"}).make_required().describe("the plate: z_lo (floor) or z_hi (lid)");
    s.number("superficial_velocity", "m/s")
        .make_required()
        .at_least(0)
        .describe("volume flow per plate area into the box, U");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }
  PrescribedInflow(const Parameters& p, const BuildContext& b) : params_(p), instance_(b.instance) {}

  void run(Stage, RunContext& ctx) override {
    add_gas_boundary(ctx.state, params_, GasBoundary::Kind::inflow, params_.number("superficial_velocity"), instance_);
  }

 private:
  Parameters params_;
  std::string instance_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<PrescribedInflow>(Family::boundary))
