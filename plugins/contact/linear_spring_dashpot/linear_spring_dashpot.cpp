// Linear spring-dashpot contact with Coulomb friction (Cundall and Strack,
// Geotechnique 29, 47 (1979)), as SPEC §2 and Zeilstra et al., PRE 77,
// 031309 (2008) use it, for particle-particle and particle-wall contacts.
//
// For a contact with unit normal n (pointing to particle i), overlap
// delta = r_i + r_j - |x_i - x_j| > 0 and relative contact-point velocity
//     v = v_i - v_j - (r_i w_i + r_j w_j) x n,   v_n = (v . n) n,  v_t = v - v_n,
// the force on i (and its opposite on j) is
//     F_n = (k_n delta - eta_n v.n) n
//     F_t = -k_t xi - eta_t v_t,  |F_t| <= mu |F_n|   (Coulomb)
// where xi is the tangential spring: history that lives as long as the contact,
// is turned into the current tangent plane each step (its length kept),
// grows by v_t dt, and is truncated to xi = -(F_t + eta_t v_t) / k_t when the
// contact slides. Torques: T_i = -r_i n x F_t, T_j = -r_j n x F_t.
// The normal force is not clipped at zero, so that the restitution below is
// exact for the model (the contact ends when delta returns to 0).
//
// Damping from restitution (the usual mapping for a linear spring-dashpot):
//     eta_n = 2 sqrt(m_eff k_n)   (-ln e)  / sqrt(pi^2 + ln^2 e),   m_eff = m_i m_j / (m_i + m_j)
//     eta_t = 2 sqrt(m_t   k_t)   (-ln b0) / sqrt(pi^2 + ln^2 b0),  m_t = (2/7) m_eff
// with e the normal and b0 the tangential restitution and m_t the reduced
// tangential mass of solid spheres (rotation included). Unless a scene sets
// k_t, it is derived so that the tangential and normal contact durations match:
//     k_t = (2/7) k_n (pi^2 + ln^2 b0) / (pi^2 + ln^2 e)          (SPEC §2)
// Walls: the same with m_eff = m_i, the wall's velocity in v, r_j = 0.
//
// The normal dashpot's velocity (`dashpot`). Both integrators evaluate forces
// with the velocity half a step behind the positions (velocity Verlet's
// v_{n+1/2}; symplectic Euler's v_n, which its drift uses as a midpoint):
// the dashpot lags, and the restitution error is first order in dt
// (tests/verification/contact_order_test.cpp: e = 0.2 comes out 1.6% low at
// t_c/100, 3.2% at t_c/50). `dashpot: extrapolated` uses instead
//     v_n(t) ~ 1.5 v_n(t - dt/2) - 0.5 v_n(t - 3dt/2)
// from the contact's previous step (kept per contact; the first step of a
// contact uses v_n as it is), which makes the normal restitution second
// order (measured: the error falls 4x per halving of dt, and no longer
// depends on where in a step the contact begins). The tangential dashpot
// still sees the lagging velocity (the shared loop's spring needs v_t at the
// half step); with b0 < 1 the tangential restitution stays first order.
// Masses are the collisional masses (SPEC §6). The loop over contacts, the
// tangential history and the Coulomb truncation are granflow/contact_loop.hpp.
#include <algorithm>
#include <cmath>

#include <granflow/contact_loop.hpp>
#include <granflow/contact_table.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

// The raw parameters of one pair or wall, and the coefficients derived from them.
struct LawInput {
  double kn = 0, e = 1, b0 = 1, mu = 0;
  bool kt_given = false;
  double kt = 0;
};
struct Law {
  double kn = 0, kt = 0, cn = 0, ct = 0, mu = 0;  // eta_n = cn sqrt(m_eff), eta_t = ct sqrt(m_eff)
};

Law make_law(const LawInput& in) {
  constexpr double kPi2 = M_PI * M_PI;
  const double le = std::log(in.e), lb = std::log(in.b0);
  Law l;
  l.kn = in.kn;
  l.kt = in.kt_given ? in.kt : (2.0 / 7.0) * in.kn * (kPi2 + lb * lb) / (kPi2 + le * le);
  l.cn = 2.0 * std::sqrt(l.kn) * (-le) / std::sqrt(kPi2 + le * le);
  l.ct = 2.0 * std::sqrt(2.0 / 7.0 * l.kt) * (-lb) / std::sqrt(kPi2 + lb * lb);
  l.mu = in.mu;
  return l;
}

// Every parameter a scene, a species pair or a wall may set, declared once.
const LawParameters<LawInput>& parameters() {
  static const auto declared = [] {
    LawParameters<LawInput> d("Linear spring-dashpot contacts with tangential spring history and Coulomb sliding.");
    d.number("stiffness", &LawInput::kn, "N/m").make_required().above(0).describe("normal stiffness k_n");
    d.number("tangential_stiffness", &LawInput::kt, "N/m")
        .above(0)
        .describe("tangential stiffness k_t (default: (2/7) k_n (pi^2 + ln^2 b0) / (pi^2 + ln^2 e))");
    d.number("restitution", &LawInput::e).make_required().above(0).at_most(1).describe("normal restitution e");
    d.number("tangential_restitution", &LawInput::b0)
        .default_number(1)
        .above(0)
        .at_most(1)
        .describe("tangential restitution b0 (1: no tangential damping)");
    d.number("friction", &LawInput::mu)
        .default_number(0)
        .at_least(0)
        .describe("Coulomb friction coefficient mu (0: no tangential force)");
    return d;
  }();
  return declared;
}

// `base` with the values `p` sets; k_t is re-derived when k_n, e or b0 change
// and k_t is not given in the same block.
LawInput read(const Parameters& p, const LawInput& base) {
  LawInput in = parameters().read(p, base);
  if (p.has("tangential_stiffness"))
    in.kt_given = true;
  else if (p.has("stiffness") || p.has("restitution") || p.has("tangential_restitution"))
    in.kt_given = false;
  return in;
}

// The normal force with the dashpot on the extrapolated velocity; memory:
// the previous step's v_n and a flag that there was one.
struct ExtrapolatedDashpot {
  static constexpr int kMemory = 2;
  static ContactCoefficients coefficients(const Law& l, const ContactKinematics& c, ContactMemory<2>& m) {
    const double sm = std::sqrt(c.m_eff);
    const double vn = m.value[1] > 0 ? 1.5 * c.vn - 0.5 * m.value[0] : c.vn;
    m.value[0] = c.vn;
    m.value[1] = 1;
    return {l.kn * c.delta - l.cn * sm * vn, l.kt, l.ct * sm, l.mu};
  }
};

class LinearSpringDashpot final : public ContactLaw<LinearSpringDashpot, LawInput, Law> {
 public:
  static ParamSchema schema() {
    ParamSchema s = parameters().component_schema();
    s.enumeration("dashpot", {"half_step", "extrapolated"})
        .default_string("half_step")
        .describe(
            "the normal dashpot's velocity: half_step (the integrator's, half a step behind; first order in dt, as "
            "the peer codes) or extrapolated from the contact's last two steps (second order; 2 more values per "
            "contact)");
    return s;
  }

  LinearSpringDashpot(const Parameters& p, const BuildContext& b)
      : ContactLaw(p, b.species, read, make_law), extrapolated_(p.string("dashpot") == "extrapolated") {}

  void run(Stage stage, RunContext& ctx) override {
    if (extrapolated_)
      run_with<ExtrapolatedDashpot>(stage, ctx);
    else
      run_with<LinearSpringDashpot>(stage, ctx);
  }

  // Shortest contact time over species pairs and walls with the lightest
  // particles: t_n = pi sqrt(m / (k_n - eta_n^2 / 4m)) = sqrt(m / k_n) sqrt(pi^2 + ln^2 e),
  // and the tangential t_t = pi sqrt(m_t / (k_t - eta_t^2 / 4 m_t)), m_t = (2/7) m.
  std::optional<StepLimit> step_limit(const State& st) const override {
    return shortest_contact(
        st,
        [](const Law& l, double m) {
          const double tn = M_PI * std::sqrt(m / (l.kn - l.cn * l.cn / 4));
          const double mt = 2.0 / 7.0 * m, eta_t = l.ct * std::sqrt(m);
          const double kt_eff = l.kt - eta_t * eta_t / (4 * mt);
          const double tt = (l.mu > 0 && kt_eff > 0) ? M_PI * std::sqrt(mt / kt_eff) : INFINITY;
          return std::min(tn, tt);
        },
        [](const Law& l, double m) {
          return "m_eff = " + number_text(m) + " kg, k_n = " + number_text(l.kn) + " N/m, k_t = " + number_text(l.kt) +
                 " N/m";
        },
        {"stiffness", "tangential_stiffness", "restitution"});
  }

  // The force law per contact (called by the shared loop).
  static ContactCoefficients coefficients(const Law& l, const ContactKinematics& c) {
    const double sm = std::sqrt(c.m_eff);
    return {l.kn * c.delta - l.cn * sm * c.vn, l.kt, l.ct * sm, l.mu};
  }

 private:
  bool extrapolated_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<LinearSpringDashpot>(Family::contact))
