// Beetstra, van der Hoef and Kuipers, AIChE J. 53, 489 (2007), the
// monodisperse form of their lattice-Boltzmann fit, with phi = 1 - eps:
//     F_B = 10 phi / eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//         + 0.413 Re / (24 eps^2) (1/eps + 3 phi eps + 8.4 Re^-0.343)
//                                 / (1 + 10^(3 phi) Re^(-(1 + 4 phi) / 2))
// normalised by Stokes drag at the superficial slip eps (u - v), Re = d rho_g
// eps |u - v| / mu_g. In granflow's form F_d = 3 pi mu_g d F (u - v):
//     F = eps F_B.
// Smooth in eps and Re. Finite: eps >= min_voidage (0.2); the Re term is
// written as Re^(0.657 + (1 + 4 phi)/2) / (Re^((1 + 4 phi)/2) + 10^(3 phi))
// times the other factors, which is 0 at Re = 0 (no Re^-0.343 overflow).
// At eps = 1 and Re -> 0 it is Stokes (F = 1).
#include <cmath>

#include <granflow/drag_law.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct Beetstra {
  static ParamSchema schema() {
    return ParamSchema("Beetstra, van der Hoef and Kuipers (2007) drag from lattice-Boltzmann simulations.");
  }
  explicit Beetstra(const Parameters&) {}
  double coefficient(const DragInput& in) const {
    const double eps = in.voidage, phi = 1 - eps, re = in.reynolds;
    const double f0 = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi));
    double f1 = 0;
    if (re > 0) {
      // 0.413 Re/(24 eps^2) (1/eps + 3 phi eps) / (1 + 10^(3 phi) Re^-a)
      // + 0.413/(24 eps^2) 8.4 Re^0.657 / (1 + 10^(3 phi) Re^-a), a = (1 + 4 phi)/2,
      // each multiplied above and below by Re^a.
      const double a = (1 + 4 * phi) / 2, ra = std::pow(re, a), den = ra + std::pow(10.0, 3 * phi);
      f1 = 0.413 / (24 * eps * eps) * ((1 / eps + 3 * phi * eps) * re * ra + 8.4 * std::pow(re, 0.657) * ra) / den;
    }
    return eps * (f0 + f1);
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<DragLaw<Beetstra>>(Family::drag))
