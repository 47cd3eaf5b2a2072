// Di Felice, Int. J. Multiphase Flow 20, 153 (1994): the drag on an isolated
// sphere at the superficial slip, corrected by a voidage power:
//     F_d = 1/2 C_d rho_g (pi d^2 / 4) eps^2 |u - v| (u - v) eps^-chi
//     C_d = (0.63 + 4.8 / sqrt(Re))^2                   (Dallavalle 1948)
//     chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)
// with Re = d rho_g eps |u - v| / mu_g. In granflow's form F_d = 3 pi mu_g d F (u - v):
//     F = C_d Re eps^(1 - chi) / 24,   C_d Re = (0.63 sqrt(Re) + 4.8)^2,
// which is finite at Re = 0 (F = 0.96 eps^-2.7 there: chi -> 3.7); Re below
// 1e-300 is taken as 1e-300 inside log10 only. eps >= min_voidage (0.2).
#include <algorithm>
#include <cmath>

#include <granflow/drag_law.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct DiFelice {
  static ParamSchema schema() {
    return ParamSchema("Di Felice (1994) drag: Dallavalle's C_d and a Re-dependent voidage power.");
  }
  explicit DiFelice(const Parameters&) {}
  double coefficient(const DragInput& in) const {
    const double eps = in.voidage, re = in.reynolds;
    const double lg = std::log10(std::max(re, 1e-300));
    const double chi = 3.7 - 0.65 * std::exp(-(1.5 - lg) * (1.5 - lg) / 2);
    const double cd_re = (0.63 * std::sqrt(re) + 4.8) * (0.63 * std::sqrt(re) + 4.8);
    return cd_re * std::pow(eps, 1 - chi) / 24;
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<DragLaw<DiFelice>>(Family::drag))
