// The order of accuracy of a damped contact (issue 15 item 3): a head-on
// glass pair under linear_spring_dashpot, its restitution measured after the
// contact against the model's exact e, for both integrators over a range of
// time steps, the contact's start placed at several phases within a step.
// Reference: the model's continuous-time solution (a damped half oscillation,
// e exact by construction of eta_n; SPEC §2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

using gftest::fmt;

constexpr double kR = 55e-6, kRho = 2525, kKn = 20, kV = 0.05;  // each particle at 0.05 m/s
const double kM = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

double contact_time(double e) {
  const double le = std::log(e);
  return std::sqrt(0.5 * kM / kKn) * std::sqrt(M_PI * M_PI + le * le);
}

// e measured for a pair whose gap closes `steps_to_touch` steps after t = 0.
double measured_e(const char* integrator, const char* dashpot, double e, double dt, double steps_to_touch) {
  const double gap = 2 * kV * dt * steps_to_touch, x = kR + 0.5 * gap;
  const double end = steps_to_touch * dt + 1.6 * contact_time(e) + 4 * dt;
  auto b = gftest::build(
      fmt("simulation: {time_step: %.17g, end_time: %.17g}\n"
          "species: {glass: {density: 2525}}\n"
          "components:\n"
          "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: %.17g, friction: 0, dashpot: %s}\n"
          "  integrator: {type: %s}\n"
          "  p:\n    type: particle_list\n    particles:\n"
          "      - {species: glass, radius: 55 um, position: [%.17g, 0, 0], velocity: [%.17g, 0, 0]}\n"
          "      - {species: glass, radius: 55 um, position: [%.17g, 0, 0], velocity: [%.17g, 0, 0]}\n",
          dt, end, e, dashpot, integrator, -x, kV, x, -kV));
  b->sim->advance(b->sim->settings().steps);
  const Vec3* v = b->sim->state().particles.velocity();
  return -(v[0].x() - v[1].x()) / (2 * kV);
}

struct Error {
  double mean = 0, worst = 0;
};
Error restitution_error(const char* integrator, const char* dashpot, double e, double steps_per_contact) {
  const double dt = contact_time(e) / steps_per_contact;
  Error err;
  constexpr int kPhases = 32;
  for (int k = 0; k < kPhases; ++k) {
    const double d = measured_e(integrator, dashpot, e, dt, 2 + (k + 0.5) / kPhases) - e;
    err.mean += d / kPhases;
    err.worst = std::max(err.worst, std::fabs(d));
  }
  return err;
}

}  // namespace

// The order from the error between t_c/n and t_c/(4 n): of the mean over
// the start phases, or of the worst phase.
double order(const char* integrator, const char* dashpot, double e, double n, bool worst) {
  const Error a = restitution_error(integrator, dashpot, e, n), b = restitution_error(integrator, dashpot, e, 4 * n);
  return std::log2(worst ? a.worst / b.worst : std::fabs(a.mean / b.mean)) / 2;
}

// Prints the table of docs/accuracy.md (restitution error against dt).
TEST(ContactOrder, RestitutionErrorAgainstTheStep) {
  const std::vector<double> per_contact = {10, 25, 50, 100, 200, 400, 800};
  for (const char* dashpot : {"half_step", "extrapolated"})
    for (double e : {0.2, 0.6, 0.97}) {
      std::printf("dashpot %s, e = %.2f (t_c = %.4g s)\n", dashpot, e, contact_time(e));
      for (double n : per_contact) {
        const Error se = restitution_error("symplectic_euler", dashpot, e, n);
        const Error vv = restitution_error("velocity_verlet", dashpot, e, n);
        std::printf("  t_c/dt %4.0f  error of e: mean %+.3e (%+.2e of e), worst of 32 phases %.3e\n", n, se.mean,
                    se.mean / e, se.worst);
        // For forces of position and velocity the two integrators are one
        // scheme: velocity Verlet's v_{n+1/2} is symplectic Euler's v_{n+1}.
        EXPECT_NEAR(vv.mean, se.mean, 1e-12);
        EXPECT_NEAR(vv.worst, se.worst, 1e-12);
      }
    }
}

// The half-step dashpot's error is first order in its worst start phase
// for every e (the dashpot still acts in the last step of a contact, which
// samples an overlap anywhere from 0 to v dt: a jump of about gamma dt / m
// in e between neighbouring phases, 6e-3 at e = 0.97 and t_c/10), and in
// its mean over the phases where the damping is strong; at e = 0.97 the
// phases' errors nearly cancel (mean 3.7e-6 at t_c/100, order 0.8).
TEST(ContactOrder, TheHalfStepDashpotIsFirstOrderForBothIntegrators) {
  for (const char* integrator : {"symplectic_euler", "velocity_verlet"})
    for (double e : {0.2, 0.6, 0.97}) {
      const double p = order(integrator, "half_step", e, 100, true);
      EXPECT_GT(p, 0.85) << integrator << " e = " << e << " (worst phase)";
      EXPECT_LT(p, 1.2) << integrator << " e = " << e << " (worst phase)";
      if (e > 0.9) continue;
      const double q = order(integrator, "half_step", e, 100, false);
      EXPECT_GT(q, 0.85) << integrator << " e = " << e << " (mean)";
      EXPECT_LT(q, 1.2) << integrator << " e = " << e << " (mean)";
    }
  // What a user meets at the reference step's resolution: e = 0.2 at
  // t_c/10 is off by more than 10% (mean over start phases), and e = 0.97
  // by up to 0.5% for an unlucky phase.
  EXPECT_LT(restitution_error("symplectic_euler", "half_step", 0.2, 10).mean, -0.1 * 0.2);
  EXPECT_GT(restitution_error("symplectic_euler", "half_step", 0.97, 10).worst, 0.005 * 0.97);
}

// Second order, in the mean and the worst phase, from t_c/200 to t_c/800
// (at e = 0.2 coarser steps are not yet in the asymptotic range: its worst
// phase is still 6.4e-3 at t_c/100, then 2.1e-5 at t_c/200).
TEST(ContactOrder, TheExtrapolatedDashpotIsSecondOrder) {
  for (const char* integrator : {"symplectic_euler", "velocity_verlet"})
    for (double e : {0.2, 0.6, 0.97})
      for (bool worst : {false, true}) {
        const double p = order(integrator, "extrapolated", e, 200, worst);
        EXPECT_GT(p, 1.85) << integrator << " e = " << e << (worst ? " (worst phase)" : " (mean)");
        EXPECT_LT(p, 2.15) << integrator << " e = " << e << (worst ? " (worst phase)" : " (mean)");
      }
  // Where the damping is strong it pays in the worst phase: e = 0.6 from
  // t_c/50 (7.2e-4 against 7.9e-3), e = 0.2 from t_c/200 (2.1e-5 against
  // 3.6e-3; at t_c/50 1.3e-2 against 1.4e-2). At e = 0.97 the half-step
  // dashpot's mean is already small (docs/accuracy.md).
  EXPECT_LT(restitution_error("symplectic_euler", "extrapolated", 0.6, 50).worst,
            0.2 * restitution_error("symplectic_euler", "half_step", 0.6, 50).worst);
  EXPECT_LT(restitution_error("symplectic_euler", "extrapolated", 0.2, 200).worst,
            0.2 * restitution_error("symplectic_euler", "half_step", 0.2, 200).worst);
}
