// Stokes drag on an isolated sphere, as a drag closure.
// Equation: F_d = 3 pi mu_g d (u - v)   (Stokes 1851; valid for Re << 1),
// i.e. the coefficient F = 1 in granflow's form F_d = 3 pi mu_g d F (u - v).
#include <granflow/drag_law.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct StokesDrag {
  // Every parameter declared once: type, unit, default or required, range, doc.
  static ParamSchema schema() {
    ParamSchema s("Stokes drag F_d = 3 pi mu d (u - v), for Re << 1.");
    s.number("factor").default_number(1.0).above(0).describe("multiplies the Stokes drag (1: Stokes)");
    return s;
  }
  // Values arrive validated and in SI; read them once, here.
  explicit StokesDrag(const Parameters& p) : factor(p.number("factor")) {}
  // The closure's only job: F at one particle (voidage, Re, diameter, viscosity).
  double coefficient(const DragInput&) const { return factor; }
  double factor;
};

}  // namespace

GRANFLOW_PLUGIN("0.2.0", r.add<DragLaw<StokesDrag>>(Family::drag))
