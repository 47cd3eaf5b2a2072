// The contact loop every contact law shares: geometry of each touching pair
// (and particle-wall contact), the tangential spring history with Coulomb
// truncation, and the accumulation of forces and torques. A law supplies only
// its coefficients per contact, through an inline call (no virtual call per
// pair): the loop is instantiated inside each law's plugin.
//
// For a contact with unit normal n (pointing to particle i), overlap delta and
//     v = v_i - v_j - (r_i w_i + r_j w_j) x n,   v_n = v . n,   v_t = v - v_n n,
// the law returns the normal force magnitude fn (along n, on i), the tangential
// stiffness k_t, tangential damping eta_t and friction mu; then
//     xi <- rotate(xi) + v_t dt,   F_t = -k_t xi - eta_t v_t,
//     |F_t| > mu |fn|  =>  F_t <- mu |fn| F_t / |F_t|,  xi <- -(F_t + eta_t v_t) / k_t,
// where rotate() turns the spring into the current tangent plane keeping its
// length; F_i += fn n + F_t, F_j -= the same, T_i -= r_i n x F_t, T_j -= r_j n x F_t.
// Walls: v_j = wall velocity, r_j = 0, m_eff = m_i, R_eff = r_i.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "granflow/errors.hpp"
#include "granflow/parallel.hpp"
#include "granflow/state.hpp"

namespace granflow {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "the contact loop reads Vec3 arrays as packed doubles");

// What a law sees of a contact (the direction and the tangential motion are
// the loop's business: a law gives magnitudes and coefficients).
struct ContactKinematics {
  double delta;  // overlap > 0
  double vn;     // normal relative velocity (negative while approaching)
  double m_eff;  // collisional effective mass
  double r_eff;  // r_i r_j / (r_i + r_j), or r_i at a wall
};

struct ContactCoefficients {
  double fn;     // normal force magnitude on i along n
  double kt;     // tangential stiffness (> 0 when mu > 0)
  double eta_t;  // tangential damping
  double mu;     // Coulomb friction
};

// What the shared loop keeps per contact: the tangential spring xi, in the
// first kSpringWidth values of each history row. A law may keep values of
// its own per contact after the spring (its memory, below). The pair
// history may be wider still (ContactHistory::set_width before setup): the
// loop leaves the rest of each row to whoever widened it.
inline constexpr int kSpringWidth = 3;

// A law's own values per contact (a largest overlap, a rolling spring):
// a law that declares
//     static constexpr int kMemory = N;   // 1 <= N <= kMaxContactMemory
// is called with a third argument, ContactMemory<N>& memory, that it reads
// and writes. The values are 0 when a contact begins, kept while it lasts
// (over neighbour-list rebuilds, particle reorders and checkpoints, for
// particle pairs and particle-wall contacts alike) and dropped when it ends.
inline constexpr int kMaxContactMemory = 4;
template <int N>
struct ContactMemory {
  double value[static_cast<std::size_t>(N)];
};
// The N a law declares, 0 for a law without memory.
template <class Law>
constexpr int memory_of() {
  if constexpr (requires { Law::kMemory; }) {
    static_assert(Law::kMemory >= 1 && Law::kMemory <= kMaxContactMemory,
                  "a contact law keeps 1 to kMaxContactMemory values of its own per contact");
    return Law::kMemory;
  } else {
    return 0;
  }
}

// What a law provides (curiously recurring template in ContactLaw,
// granflow/contact_table.hpp: resolved at compile time, no virtual call per pair):
//     static ContactCoefficients coefficients(const Coef&, const ContactKinematics&)
// computing fn, k_t, eta_t and mu from one contact's kinematics and the
// coefficients of its species pair or wall (Coef, from the law's table);
// with kMemory = N, coefficients(const Coef&, const ContactKinematics&, ContactMemory<N>&).
// The loops that call it, over batches of contacts in SIMD, are
// granflow/contact_drivers.hpp; a law author does not need to read them.

// Enables the neighbour list and the per-contact history (at least
// `width` values: the tangential spring and the law's memory) at setup,
// with the law's `skin` parameter or, when the scene leaves it out, 0.2 of
// the largest particle diameter, its `skin_growth` for fast particles and
// its `max_out_of_skin` when the scene gives it (granflow/neighbors.hpp).
inline constexpr double kDefaultSkinGrowth = 4;
inline void request_neighbors(State& st, const Parameters& p, int width = kSpringWidth) {
  if (p.has("skin"))
    st.neighbors.request(p.number("skin"));
  else
    st.neighbors.request_relative(0.2);
  st.neighbors.allow_growth(p.has("skin_growth") ? p.number("skin_growth") : kDefaultSkinGrowth);
  // (not given: no request, so the list's default, which follows the particle count)
  if (p.given("max_out_of_skin"))
    st.neighbors.limit_out_of_skin(static_cast<std::size_t>(p.integer("max_out_of_skin")));
  if (st.contact_history.width() < width) st.contact_history.set_width(width);
}

// The lightest collisional mass and the smallest radius of each species
// present (infinity where a species has no particle), for step limits.
struct SpeciesExtremes {
  std::vector<double> lightest, smallest;
};
inline SpeciesExtremes species_extremes(const State& st) {
  const auto n = static_cast<std::size_t>(st.species.size());
  SpeciesExtremes e{std::vector<double>(n, INFINITY), std::vector<double>(n, INFINITY)};
  const auto& P = st.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto s = static_cast<std::size_t>(P.species()[i]);
    e.lightest[s] = std::min(e.lightest[s], P.mass_collision()[i]);
    e.smallest[s] = std::min(e.smallest[s], P.radius()[i]);
  }
  return e;
}

}  // namespace granflow

#include "granflow/contact_drivers.hpp"
