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
// Masses are the collisional masses (SPEC §6).
#include <algorithm>
#include <cmath>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

struct Law {
  double kn = 0, kt = 0, cn = 0, ct = 0, mu = 0;  // eta_n = cn sqrt(m_eff), eta_t = ct sqrt(m_eff)
};

struct LawInput {
  double kn, e, b0, mu;
  bool kt_given;
  double kt;
};

Law make_law(const LawInput& in) {
  constexpr double pi2 = M_PI * M_PI;
  const double le = std::log(in.e), lb = std::log(in.b0);
  Law l;
  l.kn = in.kn;
  l.kt = in.kt_given ? in.kt : (2.0 / 7.0) * in.kn * (pi2 + lb * lb) / (pi2 + le * le);
  l.cn = 2.0 * std::sqrt(l.kn) * (-le) / std::sqrt(pi2 + le * le);
  l.ct = 2.0 * std::sqrt(2.0 / 7.0 * l.kt) * (-lb) / std::sqrt(pi2 + lb * lb);
  l.mu = in.mu;
  return l;
}

ParamSchema overrides(const std::string& what) {
  ParamSchema s("Parameters that differ for " + what + "; unset ones are the law's own.");
  s.number("stiffness", "N/m").above(0).describe("normal stiffness k_n");
  s.number("tangential_stiffness", "N/m").above(0).describe("tangential stiffness k_t (default: derived from k_n, e, b0)");
  s.number("restitution").above(0).at_most(1).describe("normal restitution e");
  s.number("tangential_restitution").above(0).at_most(1).describe("tangential restitution b0");
  s.number("friction").at_least(0).describe("Coulomb friction coefficient mu (0: no tangential force)");
  return s;
}

class LinearSpringDashpot final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Linear spring-dashpot contacts with tangential spring history and Coulomb sliding.");
    s.number("stiffness", "N/m").make_required().above(0).describe("normal stiffness k_n");
    s.number("tangential_stiffness", "N/m").above(0).describe("tangential stiffness k_t (default: (2/7) k_n (pi^2 + ln^2 b0) / (pi^2 + ln^2 e))");
    s.number("restitution").make_required().above(0).at_most(1).describe("normal restitution e");
    s.number("tangential_restitution").default_number(1).above(0).at_most(1).describe("tangential restitution b0 (1: no tangential damping)");
    s.number("friction").default_number(0).at_least(0).describe("Coulomb friction coefficient mu");
    s.number("skin", "m").above(0).describe("neighbour-list skin (default: 0.2 of the largest particle diameter)");
    ParamSchema pair = overrides("one species pair");
    pair.list("species", ParamType::String).make_required().items(2, 2).describe("the two species, e.g. [bronze, glass]");
    s.list_of_blocks("pairs", pair).describe("per species pair parameters");
    ParamSchema wall = overrides("some walls");
    wall.list("walls", ParamType::String).make_required().items(1).describe("wall names, e.g. [y_lo, y_hi]");
    s.list_of_blocks("walls", wall).describe("per wall parameters (walls not listed use the law's own)");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::force); }

  LinearSpringDashpot(const Parameters& p, const BuildContext& b) : params_(p) {
    base_ = read(p, LawInput{0, 0, 0, 0, false, 0});
    const int ns = b.species.size();
    ns_ = static_cast<std::size_t>(ns);
    pair_.assign(ns_ * ns_, make_law(base_));
    if (p.has("pairs")) {
      for (const auto& item : p.blocks("pairs")) {
        const auto& names = item.strings("species");
        const int s[2] = {b.species.require(item, "species", names[0]), b.species.require(item, "species", names[1])};
        const Law l = make_law(read(item, base_));
        pair_[static_cast<std::size_t>(s[0]) * ns_ + static_cast<std::size_t>(s[1])] = l;
        pair_[static_cast<std::size_t>(s[1]) * ns_ + static_cast<std::size_t>(s[0])] = l;
      }
    }
  }

  void run(Stage stage, RunContext& ctx) override {
    State& st = ctx.state;
    if (stage == Stage::setup) {
      double skin = 0;
      if (params_.has("skin")) {
        skin = params_.number("skin");
      } else {
        for (std::size_t i = 0; i < st.particles.size(); ++i) skin = std::max(skin, 0.4 * st.particles.radius()[i]);
        if (skin == 0) skin = 1e-6;
      }
      st.neighbors.request(skin);
      st.contact_history.set_width(3);
      return;
    }
    if (wall_law_.size() != st.walls.size()) resolve_walls(st);
    pairs(ctx);
    walls(ctx);
  }

 private:
  static LawInput read(const Parameters& p, const LawInput& base) {
    LawInput in = base;
    if (p.has("stiffness")) in.kn = p.number("stiffness");
    if (p.has("restitution")) in.e = p.number("restitution");
    if (p.has("tangential_restitution")) in.b0 = p.number("tangential_restitution");
    if (p.has("friction")) in.mu = p.number("friction");
    if (p.has("tangential_stiffness")) {
      in.kt_given = true;
      in.kt = p.number("tangential_stiffness");
    } else if (p.has("stiffness") || p.has("restitution") || p.has("tangential_restitution")) {
      in.kt_given = false;  // re-derive from this block's values
    }
    return in;
  }

  void resolve_walls(const State& st) {
    wall_law_.assign(st.walls.size(), make_law(base_));
    std::vector<std::string> names;
    for (const auto& w : st.walls) names.push_back(w.name);
    if (!params_.has("walls")) return;
    for (const auto& item : params_.blocks("walls")) {
      const Law l = make_law(read(item, base_));
      for (const auto& n : item.strings("walls")) {
        auto it = std::find(names.begin(), names.end(), n);
        if (it == names.end()) {
          std::string hint = did_you_mean(n, names);
          throw item.error("walls", "no wall named '" + n + "'" + (hint.empty() ? "" : "; " + hint) + " (walls: " +
                                        (names.empty() ? std::string("none; add a box component") : join(names)) + ")");
        }
        wall_law_[static_cast<std::size_t>(it - names.begin())] = l;
      }
    }
  }

  // Tangential part shared by pairs and walls: updates the spring xi and
  // returns the tangential force.
  static Vec3 tangential(const Law& l, double eta_t, double fn, const Vec3& n, const Vec3& vt, double dt, double* h) {
    Vec3 xi(h[0], h[1], h[2]);
    if (l.mu == 0) {
      h[0] = h[1] = h[2] = 0;
      return Vec3::Zero();
    }
    // Turn the spring into the current tangent plane, keeping its length.
    const double len = xi.norm();
    xi -= xi.dot(n) * n;
    const double len2 = xi.norm();
    if (len2 > 0) xi *= len / len2;
    xi += vt * dt;
    Vec3 ft = -l.kt * xi - eta_t * vt;
    const double limit = l.mu * std::fabs(fn);
    const double f = ft.norm();
    if (f > limit) {
      ft *= limit / f;
      xi = -(ft + eta_t * vt) / l.kt;
    }
    h[0] = xi.x();
    h[1] = xi.y();
    h[2] = xi.z();
    return ft;
  }

  void pairs(RunContext& ctx) {
    State& st = ctx.state;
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
    const double dt = ctx.dt;
    const std::size_t np = st.neighbors.size();
    for (std::size_t k = 0; k < np; ++k) {
      const std::uint32_t i = a[k], j = b[k];
      double* h = hist + 3 * k;
      const Vec3 d = x[i] - x[j];
      const double dist2 = d.squaredNorm(), rs = r[i] + r[j];
      if (dist2 >= rs * rs) {  // not touching: the contact, if any, has ended
        h[0] = h[1] = h[2] = 0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const Vec3 n = d / dist;
      const double delta = rs - dist;
      const Law& l = pair_[static_cast<std::size_t>(s[i]) * ns_ + static_cast<std::size_t>(s[j])];
      const double sm = std::sqrt(m[i] * m[j] / (m[i] + m[j]));
      const Vec3 vr = v[i] - v[j] - (r[i] * w[i] + r[j] * w[j]).cross(n);
      const double vn = vr.dot(n);
      const Vec3 vt = vr - vn * n;
      const double fn = l.kn * delta - l.cn * sm * vn;
      const Vec3 ft = tangential(l, l.ct * sm, fn, n, vt, dt, h);
      const Vec3 f = fn * n + ft;
      F[i] += f;
      F[j] -= f;
      const Vec3 nxft = n.cross(ft);
      T[i] -= r[i] * nxft;
      T[j] -= r[j] * nxft;
    }
  }

  void walls(RunContext& ctx) {
    State& st = ctx.state;
    auto& P = st.particles;
    const std::size_t nw = st.walls.size(), n = P.size();
    if (nw == 0) return;
    if (st.wall_history_width != 3 || st.wall_history.size() != n * nw * 3) {
      st.wall_history_width = 3;
      st.wall_history.resize(n * nw * 3, 0.0);  // particles are only appended: old slots keep their place
    }
    const Vec3* x = P.position();
    const Vec3* v = P.velocity();
    const Vec3* w = P.angular_velocity();
    Vec3* F = P.force();
    Vec3* T = P.torque();
    const double* r = P.radius();
    const double* m = P.mass_collision();
    const double dt = ctx.dt;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < nw; ++k) {
        const Wall& wall = st.walls[k];
        double* h = st.wall_history.data() + (i * nw + k) * 3;
        const double gap = (x[i] - wall.point).dot(wall.normal);
        const double delta = r[i] - gap;
        if (delta <= 0) {
          h[0] = h[1] = h[2] = 0;
          continue;
        }
        const Law& l = wall_law_[k];
        const Vec3& nn = wall.normal;
        const double sm = std::sqrt(m[i]);
        const Vec3 vr = v[i] - wall.velocity - r[i] * w[i].cross(nn);
        const double vn = vr.dot(nn);
        const Vec3 vt = vr - vn * nn;
        const double fn = l.kn * delta - l.cn * sm * vn;
        const Vec3 ft = tangential(l, l.ct * sm, fn, nn, vt, dt, h);
        F[i] += fn * nn + ft;
        T[i] -= r[i] * nn.cross(ft);
      }
    }
  }

  Parameters params_;
  LawInput base_{};
  std::size_t ns_ = 0;
  std::vector<Law> pair_;
  std::vector<Law> wall_law_;
};

void register_components(Registrar& r) {
  r.add<LinearSpringDashpot>("linear_spring_dashpot", "contact",
                             "Linear spring-dashpot (Cundall-Strack) with tangential history and Coulomb friction");
}

}  // namespace

GRANFLOW_PLUGIN("linear_spring_dashpot", "1.0.0", "Linear spring-dashpot contact law", register_components)
