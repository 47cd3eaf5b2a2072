// Ergun / Wen-Yu drag, exactly as the paper uses it (SPEC §4; Zeilstra, van
// der Hoef and Kuipers, PRE 77, 031309, 2008; Ergun, Chem. Eng. Prog. 48, 89,
// 1952; Wen and Yu, Chem. Eng. Prog. Symp. Ser. 62, 100, 1966):
//     F_d = 3 pi mu_g d F (u - v),   Re = d rho_g eps |u - v| / mu_g,
//     F = eps^-2.65 (1 + 0.15 Re^0.687)                    for eps >  switch (0.8)
//     F = (150/18) (1 - eps) / eps + 1.75 Re / (18 eps)    for eps <= switch
// The switch at eps = 0.8 is discontinuous (about 15% at low Re) and kept so,
// as in the paper. Finite everywhere a scene can reach: eps >= min_voidage
// (0.2, granflow/gas.hpp), so 1/eps <= 5; Re >= 0, and Re^0.687 is 0 at 0.
#include <cmath>

#include <granflow/drag_law.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct ErgunWenYu {
  static ParamSchema schema() {
    ParamSchema s("Ergun (dense) / Wen-Yu (dilute) drag, switched at a voidage, as in Zeilstra et al. 2008.");
    s.number("switch_voidage")
        .default_number(0.8)
        .above(0)
        .below(1)
        .describe("voidage above which Wen-Yu applies (the paper: 0.8)");
    return s;
  }
  explicit ErgunWenYu(const Parameters& p) : eps_switch(p.number("switch_voidage")) {}
  double coefficient(const DragInput& in) const {
    const double eps = in.voidage, re = in.reynolds;
    if (eps > eps_switch) return std::pow(eps, -2.65) * (1 + 0.15 * std::pow(re, 0.687));
    return (150.0 / 18.0) * (1 - eps) / eps + 1.75 * re / (18 * eps);
  }
  double eps_switch;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<DragLaw<ErgunWenYu>>(Family::drag))
