// Compressible, isothermal, volume-averaged gas on a lab-fixed staggered grid
// (SPEC §3, §5, §8; the model of Zeilstra, van der Hoef and Kuipers, PRE 77,
// 031309, 2008, after Kuipers et al., Chem. Eng. Sci. 47, 1913, 1992):
//
//   d(eps rho)/dt + div(eps rho u) = 0
//   eps rho (du/dt + u.grad u) = -eps grad p - S + eps mu (lap u + grad(div u)/3) + eps rho g
//   rho = p / c^2,  c^2 = p0 / rho0 (isothermal ideal gas; zero bulk viscosity)
//
// with S = (B u - M) / V the drag of the particles on the gas per volume
// (granflow/gas.hpp; the core's coupling loop supplies B and M per cell).
// The momentum equation is the conservative one less u times continuity.
//
// Discretisation (MAC): pressure, density and the gas mass m_c at cell
// centres, velocity components on the faces normal to them. A cell cut by a
// moving plate has the open fraction alpha_c (its share inside the box, from
// the core: update_open_fraction); its side faces are open by alpha_c, its
// z faces are open when inside the box. Continuity is in conservative form on
// the open volume:
//   alpha V eps^{n+1} p_c^{n+1} / c^2 + dt sum_f (A eps rho* u)_f^{n+1} = m_c^n
// so the plate's motion enters through alpha (the piston that squeezes the
// gas under the bed every cycle). Per face, the momentum equation with the
// drag and the pressure implicit and convection and viscosity explicit is
//   a_f u_f = b_f - eps_f (p_R - p_L) / h,    a_f = (eps rho)_f / dt + B_f / V_f
// which gives u_f as a function of the two pressures; put into continuity,
// one linear equation per cell in p (compressibility term + a Laplacian:
// the exact Schur complement, since a_f is diagonal). The upwind face
// densities rho* make it non-linear: Picard iterations, until the largest
// pressure change is below `tolerance` x p0. The first iteration of a gas
// step solves with a sparse Cholesky factorisation (Eigen SimplicialLDLT);
// the later ones, whose matrices differ from it only by the upwind
// densities, with conjugate gradients preconditioned by that factorisation
// to 1% of the tolerance (a factorisation anew if that takes more than 20
// steps). Not converging in `max_iterations` is a run error
// naming the gas step, the cell and the change. Then the face fluxes of the
// last solve update m_c (mass conserved to round-off, whatever the
// tolerance), p_c = c^2 m_c / (alpha V eps), and the face velocities.
//
// A small cut cell (open less than half) shares one pressure unknown with
// the cell of its column it merges with, and its side faces are part of
// that cell's side faces: one face between two merged pairs, of the summed
// open area, whose velocity the small cells' side faces take.
// Moving plates: a cell that leaves the box (alpha -> 0) hands its mass to
// the open cell next to it in z before the solve; a cell that comes back
// starts empty, its face to the open neighbour opens with the plate's
// velocity, and the implicit solve fills it (its pressure follows from the
// flux it needs). Closed faces carry the wall's normal velocity. Walls are
// free-slip: tangential velocity mirrored, normal velocity the wall's.
// Drag on a face: half of each neighbouring cell's B and M (see gas.hpp: the
// particles see u_c = the mean of the cell's two faces, so the exchange sums
// to the same numbers); the half on a wall's face goes to the wall.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <granflow/gas.hpp>
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

constexpr std::int32_t kNone = -1;

struct Face {
  std::int32_t L = kNone, R = kNone;                                // cells below and above along the face's normal
  std::int32_t nb[6] = {kNone, kNone, kNone, kNone, kNone, kNone};  // same-direction faces at -x, +x, -y, +y, -z, +z
  std::uint8_t d = 0;                                               // normal direction
};

class CompressibleGas final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Compressible isothermal volume-averaged gas on a lab-fixed staggered grid, pressure and drag implicit.");
    s.vector3("lo", "m").make_required().describe("lower corner of the grid (x and y on the box's side walls)");
    s.vector3("hi", "m").make_required().describe(
        "upper corner of the grid (covering the box over its whole travel in z)");
    s.list("cells", ParamType::Integer).make_required().items(3, 3).describe("cells in x, y, z (y: 1 for a 2D grid)");
    s.integer("dimensions")
        .default_integer(2)
        .at_least(2)
        .at_most(3)
        .describe("2: an (x, z) grid, one cell across the box's depth (pseudo-2D box); 3: a 3D grid");
    s.number("viscosity", "Pa s").default_number(1.8e-5).above(0).describe("gas dynamic viscosity mu_g");
    s.number("pressure", "Pa").default_number(1e5).above(0).describe("initial pressure p0 at the grid's bottom");
    s.number("density", "kg/m^3")
        .default_number(1.2)
        .above(0)
        .describe("gas density at p0 (isothermal: c^2 = p0 / rho0)");
    s.number("tolerance")
        .default_number(1e-10)
        .above(0)
        .below(1e-2)
        .describe("Picard iterations stop when the largest pressure change is below tolerance x p0");
    s.integer("max_iterations").default_integer(50).at_least(1).describe("Picard iterations per gas step at most");
    s.boolean("convection").default_bool(true).describe("the u.grad u term (explicit, first-order upwind)");
    s.boolean("two_way").default_bool(true).describe(
        "the particles' drag acts on the gas (false: one-way, the gas ignores the particles' drag; a still gas "
        "for closure tests, or a dilute flow the particles cannot disturb)");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup) | bit(Stage::gas_step); }
  static long long default_every() { return 12; }  // the reference: gas step 2.5e-5 s = 12 particle steps

  CompressibleGas(const Parameters& p, const BuildContext& b)
      : instance_(b.instance),
        params_(p),
        mu_(p.number("viscosity")),
        p0_(p.number("pressure")),
        c2_(p.number("pressure") / p.number("density")),
        tol_(p.number("tolerance")),
        max_iter_(static_cast<int>(p.integer("max_iterations"))),
        convection_(p.flag("convection")),
        two_way_(p.flag("two_way")),
        dt_(static_cast<double>(b.every) * b.settings.time_step) {
    const Vec3 lo = p.vec3("lo"), hi = p.vec3("hi");
    if ((hi.array() <= lo.array()).any()) throw p.error("hi", "must exceed lo in x, y and z");
    const auto& n = p.integers("cells");
    for (int d = 0; d < 3; ++d)
      if (n[static_cast<std::size_t>(d)] < 1 || n[static_cast<std::size_t>(d)] > 100000)
        throw p.error("cells", "each count must be within [1, 100000]");
    spec_.dimensions = static_cast<int>(p.integer("dimensions"));
    if (spec_.dimensions == 2 && n[1] != 1)
      throw p.error("cells", "a 2D grid has one cell in y, not " + std::to_string(n[1]) + ": use cells: [" +
                                 std::to_string(n[0]) + ", 1, " + std::to_string(n[2]) + "], or dimensions: 3");
    if (static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]) > 5e7)
      throw p.error("cells", "more than 5e7 cells");
    spec_.origin = lo;
    for (int d = 0; d < 3; ++d)
      spec_.cells[static_cast<std::size_t>(d)] = static_cast<int>(n[static_cast<std::size_t>(d)]);
    spec_.spacing =
        (hi - lo).cwiseQuotient(Vec3(static_cast<double>(n[0]), static_cast<double>(n[1]), static_cast<double>(n[2])));
    lo_ = lo;
    hi_ = hi;
    check_explicit_limit(p, b);
    build_faces();
  }

  // Viscosity is explicit: the gas step must stay within its diffusion
  // limit, dt <= 1 / (2 nu sum_d 1/h_d^2) with nu = (4/3) mu / rho0 (the
  // normal stress's grad(div u)/3 adds a third to the normal components'
  // diffusion), over the grid's directions (x and z in 2D). Beyond it the gas
  // velocity grows without bound within a few gas steps (measured on
  // air_55Hz_G11_small: every = 1200, 2.3x the limit, reached 7,000 m/s by
  // 0.04 s, and only the watchdog's overlap check stopped it, blaming the
  // contacts). Refused here with the cause, before anything runs.
  void check_explicit_limit(const Parameters& p, const BuildContext& b) const {
    const double nu = 4.0 / 3.0 * mu_ / p.number("density");
    double inv = 0;
    for (int d = 0; d < 3; ++d)
      if (d != 1 || spec_.dimensions == 3) inv += 1 / (spec_.spacing[d] * spec_.spacing[d]);
    const double limit = 1 / (2 * nu * inv);
    if (!(dt_ > limit)) return;
    const auto most = static_cast<long long>(std::floor(limit / b.settings.time_step));
    const std::string why =
        "the gas step " + number_text(dt_) + " s (" + std::to_string(b.every) + " particle steps of " +
        number_text(b.settings.time_step) + " s) exceeds the limit of the explicit viscosity, " + number_text(limit) +
        " s = 1 / (2 nu sum 1/h^2) with nu = (4/3) viscosity / density = " + number_text(nu) + " m^2/s and cells of " +
        number_text(spec_.spacing[0]) + " x " + number_text(spec_.spacing[2]) +
        " m; beyond it the gas velocity grows without bound. Use every: " +
        (most >= 1 ? std::to_string(most) + " or fewer" : std::string("1 with a smaller time_step")) +
        ", or coarser cells";
    // (`every` and `interval` are keys of every component, held by the core:
    // the place given is the component's block)
    throw InputError(p.block_location(), "component '" + instance_ + "' (compressible_gas): " + why, instance_);
  }

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup)
      setup(ctx);
    else
      step(ctx);
  }

  void save(CheckpointWriter& w) override {
    w.put("face_velocity", u_);
    w.put("mass_initialised", mass_initialised_);
    w.put("gas_steps", steps_);
    w.put("plate_velocity", outward_);
    w.put("mass_through_plates", mass_through_plates_);
  }
  void load(const CheckpointReader& r) override {
    u_ = r.numbers("face_velocity");
    if (u_.size() != faces_.size()) throw r.error("the gas solver's arrays do not fit this grid");
    mass_initialised_ = r.flag("mass_initialised");
    steps_ = r.count("gas_steps");
    outward_ = r.numbers("plate_velocity");
    // (none before the first gas step, or two per column; plates() would
    // otherwise start them from rest, silently)
    if (!outward_.empty() && outward_.size() != 2 * columns())
      throw r.error("the gas velocities through the plates (" + std::to_string(outward_.size()) +
                    " values) do not fit this grid's " + std::to_string(columns()) + " columns (two each)");
    mass_through_plates_ = r.number("mass_through_plates");
  }

  // Memory: per cell the fields, faces and the pressure matrix with its
  // factor (measured on the 25 x 1 x 128 reference grid: about 0.5 MB of
  // fields; a 3D factor fills in far more, counted generously here); per
  // particle the coupling's weights, closure inputs and held forces
  // (docs/performance.md, "The gas": about 220 bytes).
  void plan(ResourcePlan& plan, const RunSettings&) const override {
    const double n = static_cast<double>(cells());
    const double per_cell = spec_.cells[1] == 1 ? 2000.0 : 20000.0;
    plan.grid_cells += n;
    plan.add_memory(n * per_cell + plan.particles * 250.0, "gas '" + instance_ + "': " + number_text(n) + " cells x " +
                                                               number_text(per_cell) + " bytes + " +
                                                               number_text(plan.particles) + " particles x 250 bytes");
  }

 private:
  std::size_t cells() const { return spec_.cell_count(); }
  // Columns of cells along z (x by y): a porous plate has one face per column.
  std::size_t columns() const {
    return static_cast<std::size_t>(spec_.cells[0]) * static_cast<std::size_t>(spec_.cells[1]);
  }

  // Faces of direction d: cell counts with one more along d; face (i, j, k)
  // lies between cell (i, j, k) - e_d and cell (i, j, k).
  void build_faces() {
    const int nx = spec_.cells[0], ny = spec_.cells[1], nz = spec_.cells[2];
    for (int d = 0; d < 3; ++d) {
      if (d == 1 && spec_.dimensions == 2) {
        face_start_[1] = static_cast<std::int32_t>(faces_.size());
        face_dims_[1] = {0, 0, 0};
        continue;
      }
      std::array<int, 3> m{nx, ny, nz};
      m[static_cast<std::size_t>(d)] += 1;
      face_dims_[static_cast<std::size_t>(d)] = m;
      face_start_[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(faces_.size());
      for (int k = 0; k < m[2]; ++k)
        for (int j = 0; j < m[1]; ++j)
          for (int i = 0; i < m[0]; ++i) {
            Face f;
            f.d = static_cast<std::uint8_t>(d);
            int c[3] = {i, j, k};
            const int hi = c[d];
            if (hi < spec_.cells[static_cast<std::size_t>(d)])
              f.R = static_cast<std::int32_t>(spec_.index(c[0], c[1], c[2]));
            c[d] = hi - 1;
            if (hi - 1 >= 0) f.L = static_cast<std::int32_t>(spec_.index(c[0], c[1], c[2]));
            faces_.push_back(f);
          }
    }
    for (int d = 0; d < 3; ++d) {
      if (d == 1 && spec_.dimensions == 2) continue;
      const auto m = face_dims_[static_cast<std::size_t>(d)];
      for (int k = 0; k < m[2]; ++k)
        for (int j = 0; j < m[1]; ++j)
          for (int i = 0; i < m[0]; ++i) {
            Face& f = faces_[static_cast<std::size_t>(face_index(d, i, j, k))];
            const int c[3] = {i, j, k};
            for (int e = 0; e < 3; ++e)
              for (int s = 0; s < 2; ++s) {
                int q[3] = {c[0], c[1], c[2]};
                q[e] += s ? 1 : -1;
                if (q[e] < 0 || q[e] >= m[static_cast<std::size_t>(e)]) continue;
                f.nb[2 * e + s] = face_index(d, q[0], q[1], q[2]);
              }
          }
    }
    u_.assign(faces_.size(), 0.0);
  }
  std::int32_t face_index(int d, int i, int j, int k) const {
    const auto& m = face_dims_[static_cast<std::size_t>(d)];
    return face_start_[static_cast<std::size_t>(d)] + i + m[0] * (j + m[1] * k);
  }
  // The face of direction d on side s (0 low, 1 high) of cell (i, j, k).
  std::int32_t cell_face(int d, int s, int i, int j, int k) const {
    int c[3] = {i, j, k};
    c[d] += s;
    return face_index(d, c[0], c[1], c[2]);
  }

  const Wall* wall(const State& st, const char* name) const {
    for (const auto& w : st.walls)
      if (w.name == name) return &w;
    return nullptr;
  }

  void setup(RunContext& ctx) {
    State& st = ctx.state;
    if (st.grid) throw RunError("gas solver '" + instance_ + "': the scene already has a gas grid; use one gas solver");
    const char* names[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
    const Wall* w[6];
    for (int k = 0; k < 6; ++k) {
      w[k] = wall(st, names[k]);
      if (!w[k])
        throw InputError(
            params_.block_location(),
            "component '" + instance_ +
                "' (compressible_gas): the gas solver needs a box (walls x_lo ... z_hi) set up before it: list a " +
                "box or vibrating_box component before it in `components:`",
            instance_);
    }
    // The grid must cover the box: side walls on the grid's sides, the
    // plates inside it over their whole travel.
    for (int d = 0; d < 2; ++d) {
      const std::size_t side = 2 * static_cast<std::size_t>(d);
      const double lo = w[side]->rest[d], hi = w[side + 1]->rest[d], h = spec_.spacing[d];
      if (std::fabs(lo - lo_[d]) > 1e-6 * h || std::fabs(hi - hi_[d]) > 1e-6 * h)
        throw params_.error(std::fabs(lo - lo_[d]) > 1e-6 * h ? "lo" : "hi",
                            std::string("the grid's ") + "xy"[d] + " range [" + number_text(lo_[d]) + ", " +
                                number_text(hi_[d]) + "] m is not the box's [" + number_text(lo) + ", " +
                                number_text(hi) + "] m: the grid must cover the box, its sides on the side walls");
    }
    const double zmin = w[4]->rest.z() - w[4]->travel.z(), zmax = w[5]->rest.z() + w[5]->travel.z();
    if (zmin < lo_.z() - 1e-12 || zmax > hi_.z() + 1e-12)
      throw params_.error(zmin < lo_.z() - 1e-12 ? "lo" : "hi",
                          "the grid's z range [" + number_text(lo_.z()) + ", " + number_text(hi_.z()) +
                              "] m does not cover the box over its travel, [" + number_text(zmin) + ", " +
                              number_text(zmax) + "] m: lower lo.z / raise hi.z to cover it");
    st.grid.emplace(spec_);
    ids_ = add_gas_fields(*st.grid);
    mass_field_ = st.grid->add("gas_mass", 1);
    st.gas.active = true;
    st.gas.viscosity = mu_;
    update_open_fraction(st);
    face_geometry(st, st.grid->data(ids_.open_fraction));
    hydrostatic(st, Vec3::Zero());  // (with gravity at the first gas step: every setup has run then)
    cell_outputs(st);
    auto& dg = st.diagnostics;
    d_mass_ = dg.declare(instance_, "gas_mass", "kg", "gas mass in the box, sum of alpha V eps rho");
    d_iter_ = dg.declare(instance_, "iterations", "", "Picard iterations of the last gas step");
    d_floor_p_ =
        dg.declare(instance_, "floor_pressure", "Pa", "mean pressure of the open cells the floor cuts or touches");
    d_lid_p_ = dg.declare(instance_, "lid_pressure", "Pa", "mean pressure of the open cells under the lid");
    for (int d = 0; d < 3; ++d)
      d_mom_[d] = dg.declare(instance_, std::string("momentum_") + "xyz"[d], "kg m/s",
                             "gas momentum, sum of alpha V eps rho u_c");
    d_speed_ = dg.declare(instance_, "max_speed", "m/s", "largest gas speed on a face");
    d_courant_ = dg.declare(instance_, "courant", "", "largest |u| dt / h over the faces (stable below 1)");
    d_through_ = dg.declare(instance_, "mass_through_plates", "kg",
                            "gas mass that entered through porous plates since the start (out: negative)");
  }

  // A cell smaller than a particle: the averaging is then wrong (SPEC §8: a few diameters).
  void warn_small_cells(const State& st, bool quiet) const {
    const auto& P = st.particles;
    double dmax = 0;
    for (std::size_t i = 0; i < P.size(); ++i) dmax = std::max(dmax, 2 * P.radius()[i]);
    const double hmin =
        spec_.dimensions == 3 ? spec_.spacing.minCoeff() : std::min(spec_.spacing.x(), spec_.spacing.z());
    if (dmax > hmin && !quiet)
      std::cerr << "granflow: warning: gas solver '" << instance_ << "': the cell size " << number_text(hmin)
                << " m is smaller than the largest particle diameter " << number_text(dmax)
                << " m; the volume averaging is then wrong (cells of 3-5 diameters are usual)\n";
  }

  // Gas at rest in hydrostatic balance: p = p0 exp(g . (x - lo) / c^2).
  void hydrostatic(State& st, const Vec3& gravity) {
    GridFields& g = *st.grid;
    for (int k = 0; k < spec_.cells[2]; ++k)
      for (int j = 0; j < spec_.cells[1]; ++j)
        for (int i = 0; i < spec_.cells[0]; ++i) {
          const std::size_t c = spec_.index(i, j, k);
          const double p = p0_ * std::exp(gravity.dot(spec_.centre(i, j, k) - lo_) / c2_);
          g.data(ids_.pressure)[c] = p;
          g.data(ids_.density)[c] = p / c2_;
        }
  }

  // Sums over the grid for the diagnostics channel.
  void publish(State& st, double time) {
    const GridFields& g = *st.grid;
    const double* alpha = g.data(ids_.open_fraction);
    const double* eps = g.data(ids_.voidage);
    const double* rho = g.data(ids_.density);
    const double* p = g.data(ids_.pressure);
    const double* uc = g.data(ids_.velocity);
    const double* m = g.data(mass_field_);
    const double V = spec_.cell_volume();
    double mass = 0, mom[3] = {0, 0, 0}, pf = 0, pl = 0, speed = 0;
    int nf = 0, nl = 0;
    const std::size_t layer = static_cast<std::size_t>(spec_.cells[0]) * static_cast<std::size_t>(spec_.cells[1]);
    for (std::size_t c = 0; c < cells(); ++c) {
      if (alpha[c] <= 0) continue;
      mass += m[c];
      for (int d = 0; d < 3; ++d) mom[d] += alpha[c] * V * eps[c] * rho[c] * uc[3 * c + static_cast<std::size_t>(d)];
      const bool below_closed = c < layer || alpha[c - layer] <= 0;
      const bool above_closed = c + layer >= cells() || alpha[c + layer] <= 0;
      if (below_closed) pf += p[c], ++nf;
      if (above_closed) pl += p[c], ++nl;
    }
    for (std::size_t f = 0; f < faces_.size(); ++f) speed = std::max(speed, std::fabs(u_[f]));
    auto& dg = st.diagnostics;
    dg.publish(d_mass_, time, mass);
    dg.publish(d_iter_, time, last_iterations_);
    dg.publish(d_floor_p_, time, nf ? pf / nf : 0.0);
    dg.publish(d_lid_p_, time, nl ? pl / nl : 0.0);
    for (int d = 0; d < 3; ++d) dg.publish(d_mom_[d], time, mom[d]);
    dg.publish(d_speed_, time, speed);
    dg.publish(d_courant_, time, courant_);
    dg.publish(d_through_, time, mass_through_plates_);
  }

  // Cell-centred velocity (mean of the two faces) and pressure gradient.
  void cell_outputs(State& st) {
    GridFields& g = *st.grid;
    const double* p = g.data(ids_.pressure);
    const double* alpha = g.data(ids_.open_fraction);
    double* uc = g.data(ids_.velocity);
    double* gp = g.data(ids_.pressure_gradient);
    const int nx = spec_.cells[0], ny = spec_.cells[1], nz = spec_.cells[2];
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = spec_.index(i, j, k);
          for (int d = 0; d < 3; ++d) {
            uc[3 * c + static_cast<std::size_t>(d)] = 0;
            gp[3 * c + static_cast<std::size_t>(d)] = 0;
            if (d == 1 && spec_.dimensions == 2) continue;
            const auto f0 = static_cast<std::size_t>(cell_face(d, 0, i, j, k)),
                       f1 = static_cast<std::size_t>(cell_face(d, 1, i, j, k));
            uc[3 * c + static_cast<std::size_t>(d)] = 0.5 * (u_[f0] + u_[f1]);
            if (alpha[c] <= 0) continue;
            // Central difference over the open neighbours; one-sided at a wall.
            const std::int32_t lo = faces_[f0].L, hi = faces_[f1].R;
            const bool has_lo = lo != kNone && alpha[static_cast<std::size_t>(lo)] > 0 && face_open_[f0] > 0;
            const bool has_hi = hi != kNone && alpha[static_cast<std::size_t>(hi)] > 0 && face_open_[f1] > 0;
            const double h = spec_.spacing[d];
            double grad = 0;
            if (has_lo && has_hi)
              grad = (p[static_cast<std::size_t>(hi)] - p[static_cast<std::size_t>(lo)]) / (2 * h);
            else if (has_hi)
              grad = (p[static_cast<std::size_t>(hi)] - p[c]) / h;
            else if (has_lo)
              grad = (p[c] - p[static_cast<std::size_t>(lo)]) / h;
            gp[3 * c + static_cast<std::size_t>(d)] = grad;
          }
        }
  }

  // Open area fraction of every face, and the normal velocity of the closed ones.
  void face_geometry(const State& st, const double* alpha) {
    face_open_.assign(faces_.size(), 0.0);
    wall_u_.assign(faces_.size(), 0.0);
    const Wall* floor = wall(st, "z_lo");
    const Wall* lid = wall(st, "z_hi");
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Face& F = faces_[f];
      if (F.L == kNone || F.R == kNone) continue;  // the grid's edge: a side wall
      const double aL = alpha[static_cast<std::size_t>(F.L)], aR = alpha[static_cast<std::size_t>(F.R)];
      if (F.d != 2) {
        face_open_[f] = std::min(aL, aR);  // the same z range on both sides
      } else {
        // (the layer of the cell above the face: a whole-number division of its index)
        const std::size_t layer = static_cast<std::size_t>(F.R) /
                                  (static_cast<std::size_t>(spec_.cells[0]) * static_cast<std::size_t>(spec_.cells[1]));
        const double z = spec_.origin.z() + spec_.spacing.z() * static_cast<double>(layer);
        if (z > floor->point.z() && z < lid->point.z())
          face_open_[f] = 1;
        else
          wall_u_[f] = z <= floor->point.z() ? floor->velocity.z() : lid->velocity.z();
      }
    }
  }

  void step(RunContext& ctx) {
    State& st = ctx.state;
    GridFields& g = *st.grid;
    const Vec3 grav = st.gravity;
    const std::size_t nc = cells();
    const double V = spec_.cell_volume();
    const double* alpha = g.data(ids_.open_fraction);  // at this step's time (the core's coupling set it)
    const double* eps = g.data(ids_.voidage);
    const double* B = g.data(ids_.drag_coefficient);
    const double* M = g.data(ids_.momentum_source);
    double* p = g.data(ids_.pressure);
    double* rho = g.data(ids_.density);
    double* m = g.data(mass_field_);
    if (!mass_initialised_) {  // the gas at rest, hydrostatic, in the voidage of the starting bed
      warn_small_cells(st, ctx.quiet);
      hydrostatic(st, grav);
      for (std::size_t c = 0; c < nc; ++c) m[c] = alpha[c] * V * eps[c] * rho[c];
      mass_initialised_ = true;
    }
    // Cells that left the box hand their mass to the cell their particles
    // go to (the coupling's merge map: the nearest cell of the column at
    // least half open, with which any small cut cell between them is merged).
    const std::size_t layer = static_cast<std::size_t>(spec_.cells[0]) * static_cast<std::size_t>(spec_.cells[1]);
    for (std::size_t c = 0; c < nc; ++c) {
      if (!(alpha[c] <= 0 && m[c] != 0)) continue;
      const std::size_t to = st.gas.merge[c];
      if (to == c) throw RunError("gas solver '" + instance_ + "': a column of the grid has no cell half open left");
      m[to] += m[c];
      m[c] = 0;
    }
    // Small cut cells join the open cell next to them (the coupling's merge
    // map): one pressure, one density, no momentum equation on the face
    // between them (a face that opened part way through a step would
    // otherwise need a pressure impulse to start its gas moving).
    unknown_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) unknown_[c] = alpha[c] > 0 ? st.gas.merge[c] : static_cast<std::uint32_t>(c);
    face_geometry(st, alpha);
    fold_side_faces();
    plates(st, alpha, eps, rho, B, M, grav);

    // Momentum: a_f u_f = b_f - eps_f (p_R - p_L) / h on every open face between two unknowns.
    const std::size_t nf = faces_.size();
    a_.assign(nf, 1.0);
    b_.assign(nf, 0.0);
    epsf_.assign(nf, 0.0);
    const double h[3] = {spec_.spacing.x(), spec_.spacing.y(), spec_.spacing.z()};
    div_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) div_[c] = divergence(c);
    for (std::size_t f = 0; f < nf; ++f) {
      const Face& F = faces_[f];
      if (!solved(f)) continue;
      const auto L = static_cast<std::size_t>(F.L), R = static_cast<std::size_t>(F.R);
      const double ef = 0.5 * (eps[L] + eps[R]);
      const double er = 0.5 * (eps[L] * rho[L] + eps[R] * rho[R]);
      const double Vf = 0.5 * (alpha[L] + alpha[R]) * V;
      const double Bf = two_way_ ? 0.5 * (B[L] + B[R]) : 0.0;
      const double Mf = two_way_ ? 0.5 * (M[3 * L + F.d] + M[3 * R + F.d]) : 0.0;
      double rhs = er * u_[f] / dt_ + Mf / Vf + er * grav[F.d] + ef * mu_ * (laplacian(f) + grad_div(f) / 3.0);
      if (convection_) rhs -= er * advection(f);
      a_[f] = er / dt_ + Bf / Vf;
      b_[f] = rhs;
      epsf_[f] = ef;
    }

    // Pressure: Picard iterations on the upwind face densities.
    const double area[3] = {h[1] * h[2], h[0] * h[2], h[0] * h[1]};
    std::vector<double> pn(nc), rhof(nf, 0.0), K(nf, 0.0), G(nf, 0.0), volume(nc, 0.0), mass(nc, 0.0);
    for (std::size_t c = 0; c < nc; ++c) pn[c] = p[unknown_[c]];
    for (std::size_t c = 0; c < nc; ++c) {
      if (alpha[c] <= 0) continue;
      volume[unknown_[c]] += alpha[c] * eps[c];  // (in cell volumes)
      mass[unknown_[c]] += m[c];
    }
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(nc)), x(static_cast<Eigen::Index>(nc));
    const double scale = c2_ / V;                              // rows in pressure units
    if (unknown_ != last_unknown_ || !analysed_) pattern(nc);  // another sparsity pattern: slots and ordering anew
    double* val = matrix_.valuePtr();
    int iter = 0;
    double change = 0;
    std::size_t worst = 0;
    for (;; ++iter) {
      std::fill(val, val + matrix_.nonZeros(), 0.0);
      for (std::size_t c = 0; c < nc; ++c) {
        const bool row = volume[c] > 0;  // an unknown of the system; the others keep their value
        val[diag_slot_[c]] += row ? volume[c] : 1.0;
        rhs[static_cast<Eigen::Index>(c)] = row ? mass[c] * scale : pn[c];
      }
      for (std::size_t f = 0; f < nf; ++f) {
        const Face& F = faces_[f];
        if (F.L == kNone || F.R == kNone) continue;
        const std::uint32_t uL = unknown_[static_cast<std::size_t>(F.L)], uR = unknown_[static_cast<std::size_t>(F.R)];
        if (uL == uR) continue;
        double k = 0, gf = 0;
        if (solved(f)) {
          // Upwind density from the velocity this iterate gives (the old one first).
          const double uf = iter == 0 ? u_[f] : (b_[f] - epsf_[f] * (pn[uR] - pn[uL]) / h[F.d]) / a_[f];
          rhof[f] = (uf >= 0 ? pn[uL] : pn[uR]) / c2_;
          const double A = open_area_[f] * area[F.d];
          k = dt_ * A * rhof[f] * epsf_[f] * epsf_[f] / (a_[f] * h[F.d]);
          gf = dt_ * A * rhof[f] * epsf_[f] * b_[f] / a_[f];
        }
        K[f] = k;
        G[f] = gf;
        const auto& slot = face_slot_[f];
        val[slot[0]] += k * scale;
        val[slot[1]] += k * scale;
        val[slot[2]] -= k * scale;
        val[slot[3]] -= k * scale;
        rhs[uL] -= gf * scale;
        rhs[uR] += gf * scale;
      }
      // Porous plates: a face from the plate to the unknown next to it.
      for (Plate& b : plates_) {
        const auto U = static_cast<Eigen::Index>(b.unknown);
        if (b.kind == GasBoundary::Kind::inflow) {
          rhs[U] += b.inflow_mass * scale;
          continue;
        }
        // a q = b - eps (p_b - p_U) / h: q the outward gas velocity; out of the box when q > w_plate,out.
        const double pU = pn[b.unknown];
        const double q = iter == 0 ? b.outward_before : b.b / b.a - b.eps * (b.pressure - pU) / (b.a * b.h);
        b.rho = (q - b.plate_w >= 0 ? pU : b.pressure) / c2_;
        b.K = dt_ * b.area * b.rho * b.eps * b.eps / (b.a * b.h);
        b.G = dt_ * b.area * b.rho * b.eps * (b.b / b.a - b.plate_w);
        // mass out = G + K (p_U - p_b)
        val[diag_slot_[b.unknown]] += b.K * scale;
        rhs[U] += (b.K * b.pressure - b.G) * scale;
      }
      // The first iteration factorises; a later one differs from it only by
      // the upwind face densities, so conjugate gradients preconditioned by
      // that factorisation, from the last iterate, take a step or two.
      if (iter == 0 || !refine(rhs, x)) {
        solver_.factorize(matrix_);
        if (solver_.info() != Eigen::Success)
          throw RunError("gas solver '" + instance_ + "': the pressure matrix could not be factorised at gas step " +
                         std::to_string(steps_ + 1) + " (t = " + number_text(ctx.time) + " s)");
        x = solver_.solve(rhs);
      }
      change = 0;
      for (std::size_t c = 0; c < nc; ++c) {
        const double next = x[static_cast<Eigen::Index>(unknown_[c])];
        const double dp = std::fabs(next - pn[c]);
        if (!(dp <= change)) change = dp, worst = c;  // (NaN counts as the worst)
        pn[c] = next;
      }
      if (!std::isfinite(change)) break;
      if (change < tol_ * p0_ && iter > 0) break;
      if (iter + 1 >= max_iter_) break;
    }
    if (!(change < tol_ * p0_)) {
      throw RunError("gas solver '" + instance_ + "': the pressure did not converge at gas step " +
                     std::to_string(steps_ + 1) + " (t = " + number_text(ctx.time) + " s) after " +
                     std::to_string(iter + 1) + " iterations: the largest change " + number_text(change) +
                     " Pa is in cell (" + std::to_string(worst % static_cast<std::size_t>(spec_.cells[0])) + ", " +
                     std::to_string((worst / static_cast<std::size_t>(spec_.cells[0])) %
                                    static_cast<std::size_t>(spec_.cells[1])) +
                     ", " + std::to_string(worst / layer) + "), above tolerance x p0 = " + number_text(tol_ * p0_) +
                     " Pa; raise max_iterations or the tolerance, or lower the gas step");
    }
    // Fluxes of the last solve: mass (conservative, per unknown), then
    // velocities; each cell of a merged pair gets the pair's density.
    for (std::size_t f = 0; f < nf; ++f) {
      const Face& F = faces_[f];
      if (!solved(f)) continue;
      const std::uint32_t uL = unknown_[static_cast<std::size_t>(F.L)], uR = unknown_[static_cast<std::size_t>(F.R)];
      const double flux = G[f] - K[f] * (pn[uR] - pn[uL]);
      mass[uL] -= flux;
      mass[uR] += flux;
      u_[f] = (b_[f] - epsf_[f] * (pn[uR] - pn[uL]) / h[F.d]) / a_[f];
    }
    for (std::size_t f = 0; f < nf; ++f)
      if (fold_[f] != kNone) u_[f] = u_[static_cast<std::size_t>(fold_[f])];
    double through_plates = 0;  // mass into the box this step
    for (Plate& b : plates_) {
      double into;
      if (b.kind == GasBoundary::Kind::inflow) {
        into = b.inflow_mass;
        b.outward_before = b.plate_w - b.superficial / b.eps;
      } else {
        const double pU = pn[b.unknown];
        into = -(b.G + b.K * (pU - b.pressure));
        b.outward_before = b.b / b.a - b.eps * (b.pressure - pU) / (b.a * b.h);
      }
      mass[b.unknown] += into;
      through_plates += into;
      // The gas velocity at the plate (for the particles: the closed face next to the open cell).
      wall_u_[b.face] = b.sign * b.outward_before;
      outward_[b.slot] = b.outward_before;
    }
    mass_through_plates_ += through_plates;
    for (std::size_t c = 0; c < nc; ++c) {
      const std::uint32_t U = unknown_[c];
      if (alpha[c] <= 0) {
        m[c] = 0;
        rho[c] = pn[c] / c2_;
        p[c] = pn[c];
        continue;
      }
      if (!(mass[U] > 0))
        throw RunError("gas solver '" + instance_ + "': negative gas mass " + number_text(mass[U]) + " kg in cell " +
                       std::to_string(U) + " at gas step " + std::to_string(steps_ + 1) + "; lower the gas step");
      rho[c] = mass[U] / (volume[U] * V);
      m[c] = rho[c] * alpha[c] * eps[c] * V;
      p[c] = rho[c] * c2_;
    }
    merged_face_velocities(st);
    ++steps_;
    last_iterations_ = iter + 1;
    check_courant(ctx);
    cell_outputs(st);
    publish(st, ctx.time);
  }

  // Convection is explicit first-order upwind: stable while the Courant
  // number |u| dt / h stays below 1 on every face. Unlike the viscous limit
  // it depends on the flow, so it is checked after every gas step; above 1
  // the run stops naming the face, the speed and the gas step that would do.
  void check_courant(const RunContext& ctx) {
    if (!convection_) return;
    double worst = 0;
    std::size_t at = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const double c = std::fabs(u_[f]) * dt_ / spec_.spacing[faces_[f].d];
      if (c > worst) worst = c, at = f;
    }
    courant_ = worst;
    if (!(worst > 1)) return;
    const double speed = std::fabs(u_[at]), h = spec_.spacing[faces_[at].d];
    const auto most = static_cast<long long>(std::floor(h / speed / ctx.settings.time_step));
    const char* axis[3] = {"x", "y", "z"};
    // Where: the face's two cells, their open fraction and voidage (a small
    // cut cell or a packed one is the usual suspect).
    const GridFields& g = *ctx.state.grid;
    const double* alpha = g.data(ids_.open_fraction);
    const double* eps = g.data(ids_.voidage);
    const std::size_t nx = static_cast<std::size_t>(spec_.cells[0]), ny = static_cast<std::size_t>(spec_.cells[1]);
    auto cell_text = [&](std::int32_t c) {
      if (c == kNone) return std::string("the wall");
      const auto u = static_cast<std::size_t>(c);
      return "cell (" + std::to_string(u % nx) + ", " + std::to_string((u / nx) % ny) + ", " +
             std::to_string(u / (nx * ny)) + ") open " + number_text(alpha[u]) + ", voidage " + number_text(eps[u]);
    };
    const std::string where = " between " + cell_text(faces_[at].L) + " and " + cell_text(faces_[at].R);
    throw RunError("gas solver '" + instance_ + "': the Courant number reached " + number_text(worst) +
                   " at gas step " + std::to_string(steps_) + " (t = " + number_text(ctx.time) + " s): gas speed " +
                   number_text(speed) + " m/s across a face normal to " + axis[faces_[at].d] + where +
                   ", with cells of " + number_text(h) + " m and a gas step of " + number_text(dt_) +
                   " s; the explicit convection is unstable above 1. Lower the gas step (the component's `every`, "
                   "at most " +
                   std::to_string(std::max<long long>(most, 1)) +
                   " particle steps at this speed; less if the flow gets faster), or use coarser cells");
  }

  // One column's porous plate: the face from the plate to the open cell.
  struct Plate {
    GasBoundary::Kind kind = GasBoundary::Kind::pressure;
    std::uint32_t unknown = 0;  // the pressure unknown next to the plate
    std::size_t face = 0;       // the closed z face just beyond the open cell
    std::size_t slot = 0;       // index into outward_ (column, plate)
    double sign = 1;            // +1: outward is +z (lid), -1: outward is -z (floor)
    double pressure = 0, superficial = 0, inflow_mass = 0;
    double area = 0, h = 0, eps = 1, a = 1, b = 0, plate_w = 0;
    double outward_before = 0, rho = 0, K = 0, G = 0;
  };

  // The porous plates of this step: per column, the open cell at the plate,
  // the distance from the plate to the middle of its open extent, and the
  // momentum coefficients of the face through the plate (drag per volume of
  // that cell, implicit; gravity; the plate-relative velocity of last step).
  void plates(const State& st, const double* alpha, const double* eps, const double* rho, const double* B,
              const double* M, const Vec3& grav) {
    plates_.clear();
    const int nx = spec_.cells[0], ny = spec_.cells[1], nz = spec_.cells[2];
    const std::size_t per_plate = columns();
    if (outward_.size() != 2 * per_plate) outward_.assign(2 * per_plate, 0.0);
    for (const GasBoundary& gb : st.gas.boundaries) {
      const bool lid = gb.wall == "z_hi";
      const Wall* plate = wall(st, gb.wall.c_str());
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          int k = lid ? nz - 1 : 0;
          while (k >= 0 && k < nz && alpha[spec_.index(i, j, k)] <= 0) k += lid ? -1 : 1;
          if (k < 0 || k >= nz) continue;
          Plate b;
          b.kind = gb.kind;
          const std::size_t c = spec_.index(i, j, k);
          b.unknown = unknown_[c];
          b.face = static_cast<std::size_t>(face_index(2, i, j, lid ? k + 1 : k));
          b.slot = (lid ? per_plate : 0) + static_cast<std::size_t>(i + nx * j);
          b.sign = lid ? 1 : -1;
          b.area = spec_.spacing.x() * spec_.spacing.y();
          const std::size_t U = b.unknown;
          const int kU = static_cast<int>(U / per_plate);
          const double z_plate = plate->point.z();
          const double far = spec_.origin.z() + (lid ? kU : kU + 1) * spec_.spacing.z();  // the union's far side
          b.h = std::max(0.5 * std::fabs(far - z_plate), 1e-3 * spec_.spacing.z());
          b.eps = eps[U];
          const double er = eps[U] * rho[U], Vu = alpha[U] * spec_.cell_volume();
          b.a = er / dt_ + (two_way_ ? B[U] / Vu : 0.0);
          // q: the gas's absolute velocity through the plate, outward; the
          // mass leaving is rho* eps (q - w_plate,out) A dt.
          b.plate_w = b.sign * plate->velocity.z();
          b.outward_before = outward_[b.slot];
          // The stencils of the faces next to the plate see the gas going through it, not the plate.
          wall_u_[b.face] = b.sign * b.outward_before;
          const double drag_src = two_way_ ? b.sign * M[3 * U + 2] / Vu : 0.0;
          b.b = er * b.outward_before / dt_ + drag_src + er * b.sign * grav.z();
          b.pressure = gb.value;
          if (gb.kind == GasBoundary::Kind::inflow) {
            b.superficial = gb.value;
            b.inflow_mass = dt_ * b.area * rho[U] * gb.value;
          }
          plates_.push_back(b);
        }
    }
  }

  // The pressure matrix's pattern for this grouping of cells into unknowns:
  // every diagonal, and both off-diagonals of every face between two
  // unknowns (open or not, so that a face opening or closing keeps the
  // pattern); the value slots each term adds to; the fill-reducing ordering.
  void pattern(std::size_t nc) {
    triplets_.clear();
    for (std::size_t c = 0; c < nc; ++c) triplets_.emplace_back(static_cast<int>(c), static_cast<int>(c), 1.0);
    for (const Face& F : faces_) {
      if (F.L == kNone || F.R == kNone) continue;
      const auto uL = static_cast<int>(unknown_[static_cast<std::size_t>(F.L)]),
                 uR = static_cast<int>(unknown_[static_cast<std::size_t>(F.R)]);
      if (uL == uR) continue;
      triplets_.emplace_back(uL, uR, 1.0);
      triplets_.emplace_back(uR, uL, 1.0);
    }
    matrix_.resize(static_cast<Eigen::Index>(nc), static_cast<Eigen::Index>(nc));
    matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
    matrix_.makeCompressed();
    const double* base = matrix_.valuePtr();
    auto slot = [&](std::uint32_t r, std::uint32_t c) {
      return static_cast<std::size_t>(&matrix_.coeffRef(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) -
                                      base);
    };
    diag_slot_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c)
      diag_slot_[c] = slot(static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(c));
    face_slot_.assign(faces_.size(), {0, 0, 0, 0});
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Face& F = faces_[f];
      if (F.L == kNone || F.R == kNone) continue;
      const std::uint32_t uL = unknown_[static_cast<std::size_t>(F.L)], uR = unknown_[static_cast<std::size_t>(F.R)];
      if (uL == uR) continue;
      face_slot_[f] = {slot(uL, uL), slot(uR, uR), slot(uL, uR), slot(uR, uL)};
    }
    solver_.analyzePattern(matrix_);
    analysed_ = true;
    last_unknown_ = unknown_;
  }

  // Conjugate gradients on matrix_ x = rhs from x, preconditioned by the
  // last factorisation (of a matrix close to this one: the same step's first
  // Picard iteration). Stops when the preconditioned residual, which is about
  // the error left, is below 1% of the Picard tolerance (the error of the
  // direct solve itself is of that order); false after kMaxSteps without
  // getting there (x is then to be solved anew).
  // (The sums are plain loops: Eigen's vectorised reductions trip GCC 12's
  // -Wmaybe-uninitialized inside its AVX-512 headers, an error in CI.)
  bool refine(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) {
    constexpr int kMaxSteps = 20;
    const double target = 0.01 * tol_ * p0_;
    const auto n = static_cast<std::size_t>(rhs.size());
    auto dot = [n](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
      double s = 0;
      for (std::size_t i = 0; i < n; ++i) s += a.data()[i] * b.data()[i];
      return s;
    };
    auto largest = [n](const Eigen::VectorXd& a) {
      double m = 0;
      for (std::size_t i = 0; i < n; ++i) m = std::max(m, std::fabs(a.data()[i]));
      return m;
    };
    Eigen::VectorXd r = rhs - matrix_ * x;
    Eigen::VectorXd z = solver_.solve(r);
    Eigen::VectorXd d = z, q;
    double rz = dot(r, z);
    for (int k = 0; k < kMaxSteps; ++k) {
      if (!std::isfinite(rz)) return false;
      if (largest(z) <= target) return true;
      q = matrix_ * d;
      const double dq = dot(d, q);
      if (!(dq > 0)) return false;  // (not positive definite: leave it to the factorisation)
      const double step = rz / dq;
      x += step * d;
      r -= step * q;
      z = solver_.solve(r);
      const double rz_next = dot(r, z);
      d = z + (rz_next / rz) * d;
      rz = rz_next;
    }
    return largest(z) <= target;
  }

  // A face with a momentum equation: open, between two unknowns, and not
  // folded into another.
  bool solved(std::size_t f) const {
    const Face& F = faces_[f];
    return face_open_[f] > 0 && fold_[f] == kNone &&
           unknown_[static_cast<std::size_t>(F.L)] != unknown_[static_cast<std::size_t>(F.R)];
  }

  // A small cut cell is one pressure unknown with the cell it merges with,
  // so its side face is part of that cell's side face: the face between two
  // merged pairs side by side is one face, of their summed open area, and
  // the small cells' own side face takes its velocity after the solve.
  // Solved on its own, a small cell's side face has next to no drag (the
  // particle centres sit above the sliver) while the pressure difference of
  // the two columns drives it; in the reference bed (a sliver 1.2 um high,
  // open 0.0036) its gas reached 14 m/s and stopped the run on the Courant
  // check. Mass is still exact: only solved faces carry a flux.
  void fold_side_faces() {
    fold_.assign(faces_.size(), kNone);
    open_area_ = face_open_;
    const std::size_t nx = static_cast<std::size_t>(spec_.cells[0]), ny = static_cast<std::size_t>(spec_.cells[1]);
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const Face& F = faces_[f];
      if (F.d == 2 || F.L == kNone || F.R == kNone || face_open_[f] <= 0) continue;
      const auto L = static_cast<std::size_t>(F.L), R = static_cast<std::size_t>(F.R);
      const std::uint32_t tL = unknown_[L], tR = unknown_[R];
      if ((tL == L && tR == R) || tL == tR) continue;  // neither merged, or one unknown (not solved)
      const int i = static_cast<int>(tL % nx), j = static_cast<int>((tL / nx) % ny),
                k = static_cast<int>(tL / (nx * ny));
      const std::int32_t g = cell_face(F.d, 1, i, j, k);
      if (g == kNone || g == static_cast<std::int32_t>(f)) continue;
      const Face& G = faces_[static_cast<std::size_t>(g)];
      if (G.L != static_cast<std::int32_t>(tL) || G.R != static_cast<std::int32_t>(tR)) continue;  // not side by side
      fold_[f] = g;
      open_area_[static_cast<std::size_t>(g)] += face_open_[f];
    }
  }

  // The z face inside a merged pair: linear between the plate's velocity and
  // the far face of the open cell (the gas between them moves as one).
  void merged_face_velocities(const State& st) {
    const Wall* floor = wall(st, "z_lo");
    const Wall* lid = wall(st, "z_hi");
    const int nx = spec_.cells[0], ny = spec_.cells[1], nz = spec_.cells[2];
    for (int k = 1; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const auto f = static_cast<std::size_t>(face_index(2, i, j, k));
          if (face_open_[f] <= 0 || solved(f)) continue;
          const double z = spec_.origin.z() + k * spec_.spacing.z();
          const bool above_floor = std::fabs(z - floor->point.z()) < std::fabs(lid->point.z() - z);
          const Wall* plate = above_floor ? floor : lid;
          // The far face: the upper face of the cell above (floor side) or the lower face of the cell below (lid side).
          const int kf = above_floor ? std::min(k + 1, nz) : std::max(k - 1, 0);
          const auto far = static_cast<std::size_t>(face_index(2, i, j, kf));
          const double zf = spec_.origin.z() + kf * spec_.spacing.z(), zp = plate->point.z();
          // The gas velocity at the plate: the closed face beyond the small cell (the plate's, or a porous plate's
          // flow).
          const int kb = above_floor ? k - 1 : k + 1;
          const auto beyond = static_cast<std::size_t>(face_index(2, i, j, std::clamp(kb, 0, nz)));
          const double w = face_open_[beyond] <= 0 ? wall_u_[beyond] : plate->velocity.z();
          u_[f] = std::fabs(zf - zp) > 0 ? w + (u_[far] - w) * (z - zp) / (zf - zp) : w;
        }
    for (std::size_t f = 0; f < faces_.size();
         ++f)  // side faces inside a pair (none with z-only cuts) and closed faces
      if (face_open_[f] <= 0) u_[f] = wall_u_[f];
  }

  // Explicit terms at face f: free-slip walls mirror the tangential
  // velocity; a closed face along the normal carries the wall's velocity.
  double neighbour(std::size_t f, int e, int s) const {
    const std::int32_t q = faces_[f].nb[2 * e + s];
    if (q == kNone) return u_[f];
    const auto qi = static_cast<std::size_t>(q);
    if (face_open_[qi] > 0 || e == faces_[f].d) return face_open_[qi] > 0 ? u_[qi] : wall_u_[qi];
    return u_[f];
  }
  double laplacian(std::size_t f) const {
    double l = 0;
    for (int e = 0; e < 3; ++e) {
      if (e == 1 && spec_.dimensions == 2) continue;
      const double h = spec_.spacing[e];
      l += (neighbour(f, e, 0) - 2 * u_[f] + neighbour(f, e, 1)) / (h * h);
    }
    return l;
  }
  // div u of an open cell from its faces' velocities.
  double divergence(std::size_t c) const {
    const std::size_t nx = static_cast<std::size_t>(spec_.cells[0]), ny = static_cast<std::size_t>(spec_.cells[1]);
    const int i = static_cast<int>(c % nx), j = static_cast<int>((c / nx) % ny), k = static_cast<int>(c / (nx * ny));
    double dv = 0;
    for (int d = 0; d < 3; ++d) {
      if (d == 1 && spec_.dimensions == 2) continue;
      dv += (u_[static_cast<std::size_t>(cell_face(d, 1, i, j, k))] -
             u_[static_cast<std::size_t>(cell_face(d, 0, i, j, k))]) /
            spec_.spacing[d];
    }
    return dv;
  }
  // d(div u)/dx_d at face f, from the cells' divergences of this step (div_).
  double grad_div(std::size_t f) const {
    const Face& F = faces_[f];
    return (div_[static_cast<std::size_t>(F.R)] - div_[static_cast<std::size_t>(F.L)]) / spec_.spacing[F.d];
  }
  // u . grad u_d at face f, first-order upwind; the other components are the
  // mean of the four faces around it.
  double advection(std::size_t f) const {
    const Face& F = faces_[f];
    const std::size_t nx = static_cast<std::size_t>(spec_.cells[0]), ny = static_cast<std::size_t>(spec_.cells[1]);
    double a = 0;
    for (int e = 0; e < 3; ++e) {
      if (e == 1 && spec_.dimensions == 2) continue;
      double ue = u_[f];
      if (e != F.d) {
        ue = 0;
        for (const std::int32_t cell : {F.L, F.R}) {
          const auto c = static_cast<std::size_t>(cell);
          const int i = static_cast<int>(c % nx), j = static_cast<int>((c / nx) % ny),
                    k = static_cast<int>(c / (nx * ny));
          ue += 0.25 * (u_[static_cast<std::size_t>(cell_face(e, 0, i, j, k))] +
                        u_[static_cast<std::size_t>(cell_face(e, 1, i, j, k))]);
        }
      }
      const double h = spec_.spacing[e];
      a += ue >= 0 ? ue * (u_[f] - neighbour(f, e, 0)) / h : ue * (neighbour(f, e, 1) - u_[f]) / h;
    }
    return a;
  }

  std::string instance_;
  Parameters params_;  // for errors found at setup, which point at the scene's lines
  GridSpec spec_;
  Vec3 lo_, hi_;
  double mu_, p0_, c2_, tol_;
  int max_iter_;
  bool convection_, two_way_;
  double dt_;
  GasFieldIds ids_;
  int mass_field_ = -1;
  std::vector<Face> faces_;
  std::array<std::int32_t, 3> face_start_{};
  std::array<std::array<int, 3>, 3> face_dims_{};
  std::vector<double> div_;  // div u per cell, from the faces' velocities at the start of the step
  std::vector<double> u_, face_open_, wall_u_, a_, b_, epsf_;
  std::vector<double> open_area_;   // per face, its open fraction plus those folded into it
  std::vector<std::int32_t> fold_;  // per face, the face it is folded into (kNone: itself)
  std::vector<Eigen::Triplet<double>> triplets_;
  std::vector<std::size_t> diag_slot_;
  std::vector<std::array<std::size_t, 4>> face_slot_;
  std::vector<std::uint32_t> unknown_, last_unknown_;
  std::vector<Plate> plates_;
  std::vector<double> outward_;     // per column and plate: the gas velocity through it, outward
  double mass_through_plates_ = 0;  // per cell, the pressure unknown it belongs to
  Eigen::SparseMatrix<double> matrix_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  bool analysed_ = false, mass_initialised_ = false;
  std::int64_t steps_ = 0;
  int last_iterations_ = 0;
  double courant_ = 0;
  Diagnostics::Handle d_courant_ = 0;
  Diagnostics::Handle d_mass_ = 0, d_iter_ = 0, d_floor_p_ = 0, d_lid_p_ = 0, d_mom_[3] = {0, 0, 0}, d_speed_ = 0,
                      d_through_ = 0;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<CompressibleGas>(Family::gas))
