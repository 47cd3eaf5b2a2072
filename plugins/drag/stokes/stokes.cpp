// Stokes drag on an isolated sphere (Stokes 1851), valid for Re << 1:
//     F_d = 3 pi mu_g d (u - v),   i.e. F = 1
// with no voidage dependence (a reference, not a model of a dense bed).
#include <granflow/drag_law.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct Stokes {
  static ParamSchema schema() { return ParamSchema("Stokes drag F_d = 3 pi mu d (u - v), for Re << 1."); }
  explicit Stokes(const Parameters&) {}
  double coefficient(const DragInput&) const { return 1.0; }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<DragLaw<Stokes>>(Family::drag))
