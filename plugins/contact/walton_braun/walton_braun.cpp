// Walton-Braun contacts: a linear hysteretic normal force that loses energy
// through plastic deformation rather than a dashpot (Walton and Braun,
// J. Rheol. 30, 949 (1986); compared with other laws by Thornton, Cummins
// and Cleary, Powder Technol. 233, 30 (2013)), with the tangential spring and Coulomb
// sliding of the shared loop. The law keeps one value of its own per contact,
// the largest overlap reached, delta_max (granflow/contact_loop.hpp, kMemory).
//
// Loading stiffness k_1, unloading stiffness k_2 = k_1 / e^2:
//     delta_max <- max(delta_max, delta)
//     delta_0 = delta_max (1 - k_1 / k_2)                  (the permanent dent)
//     F_n = max(0, k_2 (delta - delta_0))
// which is k_1 delta on first loading (delta = delta_max) and follows the
// steeper k_2 line on unloading and on reloading below delta_max. A head-on
// impact leaves at e = sqrt(k_1 / k_2) times its approach speed, at any speed;
// the force lasts (pi/2) (sqrt(m*/k_1) + sqrt(m*/k_2)).
// Tangential: F_t = -k_t xi with |F_t| <= mu F_n, no tangential damping;
// k_t = (2/7) k_1 unless given (the tangential and normal periods of solid
// spheres match on the loading line).
// Walls: the same with m* = m_i, the wall's velocity in v.
#include <algorithm>
#include <cmath>

#include <granflow/contact_loop.hpp>
#include <granflow/contact_table.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct WaltonBraunInput {
  double k1 = 0, e = 1, kt = 0, mu = 0;
};
struct Coefficients {
  double k1 = 0, k2 = 0, kt = 0, mu = 0;
};

Coefficients make_coefficients(const WaltonBraunInput& in) {
  return {in.k1, in.k1 / (in.e * in.e), in.kt > 0 ? in.kt : 2.0 / 7.0 * in.k1, in.mu};
}

// Every parameter a scene, a species pair or a wall may set, declared once.
const LawParameters<WaltonBraunInput>& parameters() {
  static const auto declared = [] {
    LawParameters<WaltonBraunInput> d(
        "Walton-Braun contacts: linear hysteretic (plastic) normal force, tangential spring and Coulomb sliding.");
    d.number("loading_stiffness", &WaltonBraunInput::k1, "N/m")
        .make_required()
        .above(0)
        .describe("loading stiffness k_1");
    d.number("restitution", &WaltonBraunInput::e)
        .make_required()
        .above(0)
        .at_most(1)
        .describe("normal restitution e (the unloading stiffness is k_1 / e^2)");
    d.number("tangential_stiffness", &WaltonBraunInput::kt, "N/m")
        .above(0)
        .describe("tangential stiffness k_t (default: (2/7) k_1)");
    d.number("friction", &WaltonBraunInput::mu)
        .default_number(0)
        .at_least(0)
        .describe("Coulomb friction coefficient mu");
    return d;
  }();
  return declared;
}

WaltonBraunInput read(const Parameters& p, const WaltonBraunInput& base) { return parameters().read(p, base); }

class WaltonBraun final : public ContactLaw<WaltonBraun, WaltonBraunInput, Coefficients> {
 public:
  static constexpr int kMemory = 1;  // delta_max
  static ParamSchema schema() { return parameters().component_schema(); }

  WaltonBraun(const Parameters& p, const BuildContext& b) : ContactLaw(p, b.species, read, make_coefficients) {}

  // The shortest half-period, pi sqrt(m / k_2) on the unloading line (or
  // pi sqrt((2/7) m / k_t) when friction is on), of the lightest particles
  // of each species pair and on each wall.
  std::optional<StepLimit> step_limit(const State& st) const override {
    return shortest_contact(
        st,
        [](const Coefficients& c, double m) {
          const double tn = M_PI * std::sqrt(m / c.k2);
          return c.mu > 0 ? std::min(tn, M_PI * std::sqrt(2.0 / 7.0 * m / c.kt)) : tn;
        },
        [](const Coefficients& c, double m) {
          return "m* = " + number_text(m) + " kg, k_2 = " + number_text(c.k2) + " N/m, k_t = " + number_text(c.kt) +
                 " N/m";
        },
        {"loading_stiffness", "restitution", "tangential_stiffness"});
  }

  // The force law per contact (called by the shared loop).
  static ContactCoefficients coefficients(const Coefficients& c, const ContactKinematics& k, ContactMemory<1>& memory) {
    const double largest = std::max(memory.value[0], k.delta);
    memory.value[0] = largest;
    const double dent = largest * (1 - c.k1 / c.k2);
    return {std::max(0.0, c.k2 * (k.delta - dent)), c.kt, 0.0, c.mu};
  }
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<WaltonBraun>(Family::contact))
