// A drag closure as a component, written as its coefficient only:
//
//   struct Stokes {
//     static ParamSchema schema() { return ParamSchema("Stokes drag, F = 1."); }
//     explicit Stokes(const Parameters&) {}
//     double coefficient(const DragInput&) const { return 1.0; }
//   };
//   void register_components(Registrar& r) { r.add<DragLaw<Stokes>>("stokes", "drag", "..."); }
//
// `coefficient` returns F with F_d = 3 pi mu_g d F (u - v) (granflow/gas.hpp);
// it is inlined into the loop over a batch of particles. The core's coupling
// loop interpolates, applies the force and spreads coefficient and source
// (granflow/gas.hpp), so a closure is its formula and its parameters.
// F must be finite and non-negative for every voidage in
// [GasCoupling::min_voidage, 1] and every Re >= 0 (Re = 0 included).
#pragma once
#include <string>

#include "granflow/component.hpp"
#include "granflow/errors.hpp"
#include "granflow/gas.hpp"

namespace granflow {

template <class Law>
class DragLaw final : public Component, public DragClosure {
 public:
  static ParamSchema schema() { return Law::schema(); }
  static StageMask stages() { return bit(Stage::setup); }
  DragLaw(const Parameters& p, const BuildContext& b) : law_(p), instance_(b.instance) {}

  void run(Stage, RunContext& ctx) override {
    GasCoupling& gas = ctx.state.gas;
    if (gas.closure != nullptr && gas.closure != this)
      throw RunError("drag closures '" + gas.closure_instance + "' and '" + instance_ +
                     "' are both in the scene; a scene has one drag closure (remove one, or set enabled: false)");
    gas.closure = this;
    gas.closure_instance = instance_;
  }

  void coefficients(const DragInput* in, double* F, std::size_t n) const override {
    for (std::size_t i = 0; i < n; ++i) F[i] = law_.coefficient(in[i]);
  }

  const Law& law() const { return law_; }

 private:
  Law law_;
  std::string instance_;
};

}  // namespace granflow
