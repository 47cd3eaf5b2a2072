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

#include "granflow/state.hpp"

namespace granflow {

struct ContactKinematics {
  Vec3 n;
  double delta;   // overlap > 0
  double vn;      // normal relative velocity (negative while approaching)
  Vec3 vt;        // tangential relative velocity of the contact points
  double m_eff;   // collisional effective mass
  double r_eff;   // r_i r_j / (r_i + r_j), or r_i at a wall
};

struct ContactCoefficients {
  double fn;     // normal force magnitude on i along n
  double kt;     // tangential stiffness (> 0 when mu > 0)
  double eta_t;  // tangential damping
  double mu;     // Coulomb friction
};

// Enables the neighbour list and the per-contact history (3 values: the
// tangential spring) at setup, with the law's `skin` parameter or, when the
// scene leaves it out, 0.2 of the largest particle diameter.
inline void request_neighbors(State& st, const Parameters& p) {
  if (p.has("skin")) st.neighbors.request(p.number("skin"));
  else st.neighbors.request_relative(0.2);
  if (st.contact_history.width() < 3) st.contact_history.set_width(3);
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

// Updates the spring history h[0..2] and returns F_t.
inline Vec3 tangential_force(const ContactCoefficients& c, const Vec3& n, const Vec3& vt, double dt, double* h) {
  if (c.mu == 0) {
    h[0] = h[1] = h[2] = 0;
    return Vec3::Zero();
  }
  Vec3 xi(h[0], h[1], h[2]);
  const double len = xi.norm();
  xi -= xi.dot(n) * n;
  const double len2 = xi.norm();
  if (len2 > 0) xi *= len / len2;
  xi += vt * dt;
  Vec3 ft = -c.kt * xi - c.eta_t * vt;
  const double limit = c.mu * std::fabs(c.fn);
  const double f = ft.norm();
  if (f > limit) {
    ft *= limit / f;
    xi = -(ft + c.eta_t * vt) / c.kt;
  }
  h[0] = xi.x();
  h[1] = xi.y();
  h[2] = xi.z();
  return ft;
}

// Law: ContactCoefficients pair(int species_i, int species_j, const ContactKinematics&) const
template <class Law>
void apply_pair_contacts(State& st, double dt, const Law& law) {
  auto& P = st.particles;
  const Vec3* x = P.position();
  const Vec3* v = P.velocity();
  const Vec3* w = P.angular_velocity();
  Vec3* F = P.force();
  Vec3* T = P.torque();
  const double* r = P.radius();
  const double* m = P.mass_collision();
  const std::int32_t* s = P.species();
  const std::uint32_t* a = st.neighbors.first();
  const std::uint32_t* b = st.neighbors.second();
  double* hist = st.contact_history.data();
  const std::size_t np = st.neighbors.size();
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = a[k], j = b[k];
    double* h = hist + 3 * k;
    const Vec3 d = x[i] - x[j];
    const double dist2 = d.squaredNorm(), rs = r[i] + r[j];
    if (dist2 >= rs * rs) {  // not touching: the contact, if any, has ended
      if (h[0] != 0 || h[1] != 0 || h[2] != 0) h[0] = h[1] = h[2] = 0;  // store only when needed
      continue;
    }
    const double dist = std::sqrt(dist2);
    ContactKinematics c;
    c.n = d / dist;
    c.delta = rs - dist;
    const Vec3 vr = v[i] - v[j] - (r[i] * w[i] + r[j] * w[j]).cross(c.n);
    c.vn = vr.dot(c.n);
    c.vt = vr - c.vn * c.n;
    c.m_eff = m[i] * m[j] / (m[i] + m[j]);
    c.r_eff = r[i] * r[j] / rs;
    const ContactCoefficients cc = law.pair(s[i], s[j], c);
    const Vec3 ft = tangential_force(cc, c.n, c.vt, dt, h);
    const Vec3 f = cc.fn * c.n + ft;
    F[i] += f;
    F[j] -= f;
    const Vec3 nxft = c.n.cross(ft);
    T[i] -= r[i] * nxft;
    T[j] -= r[j] * nxft;
  }
}

// Law: ContactCoefficients wall(std::size_t wall, int species_i, const ContactKinematics&) const
template <class Law>
void apply_wall_contacts(State& st, double dt, const Law& law) {
  auto& P = st.particles;
  const std::size_t nw = st.walls.size(), n = P.size();
  if (nw == 0) return;
  if (nw > 64) throw RunError("at most 64 walls are supported, the scene has " + std::to_string(nw));
  if (st.wall_history_width != 3 || st.wall_history.size() != n * nw * 3) {
    st.wall_history_width = 3;
    st.wall_history.resize(n * nw * 3, 0.0);  // particles are only appended: old slots keep their place
    st.wall_contacts.resize(n, 0);
  }
  std::uint64_t* touching = st.wall_contacts.data();
  const Vec3* x = P.position();
  const Vec3* v = P.velocity();
  const Vec3* w = P.angular_velocity();
  Vec3* F = P.force();
  Vec3* T = P.torque();
  const double* r = P.radius();
  const double* m = P.mass_collision();
  const std::int32_t* s = P.species();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < nw; ++k) {
      const Wall& wall = st.walls[k];
      const double delta = r[i] - (x[i] - wall.point).dot(wall.normal);
      const std::uint64_t bit = std::uint64_t{1} << k;
      double* h = st.wall_history.data() + (i * nw + k) * 3;
      if (delta <= 0) {
        if (touching[i] & bit) {  // the contact ended: drop its history
          h[0] = h[1] = h[2] = 0;
          touching[i] &= ~bit;
        }
        continue;
      }
      touching[i] |= bit;
      ContactKinematics c;
      c.n = wall.normal;
      c.delta = delta;
      const Vec3 vr = v[i] - wall.velocity - r[i] * w[i].cross(c.n);
      c.vn = vr.dot(c.n);
      c.vt = vr - c.vn * c.n;
      c.m_eff = m[i];
      c.r_eff = r[i];
      const ContactCoefficients cc = law.wall(k, s[i], c);
      const Vec3 ft = tangential_force(cc, c.n, c.vt, dt, h);
      F[i] += cc.fn * c.n + ft;
      T[i] -= r[i] * c.n.cross(ft);
    }
  }
}

}  // namespace granflow
