// The gas and its coupling against independent values: terminal velocities
// from the closures' published formulas (root finding here, not our code),
// the isothermal sound speed, the gas column in a shaken closed box, mass
// conservation over hundreds of cycles, the exchange identity of the
// coupling, 2D against 3D, and restarts.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "granflow/gas.hpp"
#include "test_support.hpp"

namespace {

using granflow::Vec3;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMu = 1.8e-5, kRhoGas = 1.2, kG = 9.81;

// The closures' formulas, written again from their papers (SPEC §4; Beetstra
// et al. 2007; Di Felice 1994): F with F_d = 3 pi mu d F (u - v).
double ergun_wen_yu(double eps, double re) {
  if (eps > 0.8) return std::pow(eps, -2.65) * (1 + 0.15 * std::pow(re, 0.687));
  return 150.0 / 18.0 * (1 - eps) / eps + 1.75 * re / (18 * eps);
}
double beetstra(double eps, double re) {
  const double phi = 1 - eps;
  const double f0 = 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi));
  const double f1 = re > 0 ? 0.413 * re / (24 * eps * eps) * (1 / eps + 3 * phi * eps + 8.4 * std::pow(re, -0.343)) /
                                 (1 + std::pow(10.0, 3 * phi) * std::pow(re, -(1 + 4 * phi) / 2))
                           : 0.0;
  return eps * (f0 + f1);
}
double stokes(double, double) { return 1.0; }

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Terminal speed v where the drag balances the net weight, by bisection.
double terminal(const std::function<double(double)>& drag, double weight) {
  double lo = 0, hi = 100;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (drag(mid) < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Fall {
  std::string closure, species;
  double density, density_gas, density_gravity, density_collision;
  double start_speed, end_time, box_height;
};

// One particle falling through still air (one-way coupling: the gas does
// not feel it, so it stays at rest). Returns its final speed.
double fall_speed(const Fall& f) {
  const std::string yaml =
      "simulation: {time_step: 1e-5 s, end_time: " + std::to_string(f.end_time) +
      " s}\n"
      "species:\n"
      "  " +
      f.species + ": {density: " + std::to_string(f.density) +
      " kg/m^3, density_gas: " + std::to_string(f.density_gas) +
      " kg/m^3, density_gravity: " + std::to_string(f.density_gravity) +
      " kg/m^3, density_collision: " + std::to_string(f.density_collision) +
      " kg/m^3}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: box, hi: [4 mm, 0.65 mm, " +
      std::to_string(f.box_height) +
      " m]}\n"
      "  gas: {type: compressible_gas, every: 12, lo: [0, 0, 0], hi: [4 mm, 0.65 mm, " +
      std::to_string(f.box_height) + " m], cells: [1, 1, " + std::to_string(static_cast<int>(f.box_height / 0.01)) +
      "], two_way: false}\n"
      "  drag: {type: " +
      f.closure +
      "}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  particle:\n"
      "    type: particle_list\n"
      "    particles: [{species: " +
      f.species + ", radius: 55 um, position: [2 mm, 0.325 mm, " + std::to_string(f.box_height - 0.005) +
      " m], velocity: [0, 0, " + std::to_string(-f.start_speed) + "]}]\n";
  auto b = gftest::build(yaml);
  b->sim->advance(b->sim->settings().steps);
  return -b->sim->state().particles.velocity()[0].z();
}

double reference_speed(const Fall& f, const std::function<double(double, double)>& F) {
  const double r = 55e-6, d = 2 * r, V = 4.0 / 3.0 * kPi * r * r * r;
  // Steady state of a = F_gas / m_gas + (m_grav / m_coll) g: the gas force
  // (drag up, buoyancy rho_g V g up) carries m_gas (rho_grav / rho_coll) g.
  const double weight = f.density_gas * V * (f.density_gravity / f.density_collision) * kG - kRhoGas * V * kG;
  return terminal(
      [&](double v) {
        // One particle in cells of 4 x 0.65 x 10 mm: between its two cells
        // it sees 1 - eps from V/Vc to V/(2 Vc) (3e-5 to 1.3e-5): 0.75 V/Vc
        // is within 0.1% of F either way even for Beetstra's sqrt(1 - eps).
        const double eps = 1 - 0.75 * V / (4e-3 * 0.65e-3 * 1e-2);
        const double re = d * kRhoGas * eps * v / kMu;
        return 3 * kPi * kMu * d * F(eps, re) * v;
      },
      weight);
}

void expect_terminal(const Fall& f, const std::function<double(double, double)>& F, double tol = 0.01) {
  const double got = fall_speed(f), want = reference_speed(f, F);
  EXPECT_NEAR(got / want, 1.0, tol) << f.closure << " " << f.species << ": " << got << " m/s against " << want
                                    << " m/s";
  std::printf("%s, %s (rho_gas %g, rho_grav %g, rho_coll %g): %.5f m/s, reference %.5f m/s, %+.2e\n", f.closure.c_str(),
              f.species.c_str(), f.density_gas, f.density_gravity, f.density_collision, got, want, got / want - 1);
}

const Fall kGlass{"ergun_wen_yu", "glass", 2525, 2525, 2525, 2525, 0.5, 0.3, 0.2};
const Fall kBronze{"ergun_wen_yu", "bronze", 8900, 8900, 8900, 8900, 1.6, 0.7, 1.3};

}  // namespace

TEST(GasDrag, GlassAndBronzeSettleAtTheErgunWenYuTerminalVelocity) {
  expect_terminal(kGlass, ergun_wen_yu);
  expect_terminal(kBronze, ergun_wen_yu);
  // SPEC §8: about 0.64 m/s for glass, 1.75 m/s for bronze.
  EXPECT_NEAR(reference_speed(kGlass, ergun_wen_yu), 0.64, 0.02);
  EXPECT_NEAR(reference_speed(kBronze, ergun_wen_yu), 1.75, 0.05);
}

TEST(GasDrag, EveryClosureGivesItsOwnTerminalVelocity) {
  Fall f = kGlass;
  f.closure = "stokes";
  f.start_speed = 0.85;
  f.end_time = 0.5;
  f.box_height = 0.5;
  expect_terminal(f, stokes);
  f = kGlass;
  f.closure = "beetstra";
  expect_terminal(f, beetstra);
  f = kBronze;
  f.closure = "beetstra";
  expect_terminal(f, beetstra);
  f = kGlass;
  f.closure = "di_felice";
  expect_terminal(f, [](double eps, double re) {
    // F_d = 1/2 C_d rho (pi d^2/4) eps^2 |u-v| (u-v) eps^-chi, as F: C_d Re eps^(1-chi) / 24
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
    return cd * re * std::pow(eps, 1 - chi) / 24;
  });
}

// SPEC §6 mass splitting: the gas force accelerates the gas mass, gravity
// the gravitational mass (on the collisional one): each variant moves the
// terminal velocity its own way, which a wrong mass would not.
TEST(GasDrag, ThreeMassesEachEnterTheTerminalVelocity) {
  Fall f = kGlass;
  f.density_gas = 5050;  // twice the mass for the gas force: twice the drag at rest
  f.start_speed = 1.0;
  f.end_time = 0.6;
  f.box_height = 0.8;
  expect_terminal(f, ergun_wen_yu);
  f = kGlass;
  f.density_gravity = 5050;
  f.start_speed = 1.0;
  f.end_time = 0.6;
  f.box_height = 0.8;
  expect_terminal(f, ergun_wen_yu);
  f = kGlass;
  f.density_collision = 5050;  // half the acceleration of gravity, and the gas force on 2525
  f.start_speed = 0.35;
  expect_terminal(f, ergun_wen_yu);
}

namespace {

std::string closed_box_gas(double frequency, double gamma, const std::string& cells, double end_time, int dims = 2) {
  // A box 8.25 x 0.65 x 10 mm shaken at (f, Gamma), gas only; the grid covers
  // the travel (A = Gamma g / (2 pi f)^2: 0.90 mm at 55 Hz / 11).
  return "simulation: {time_step: 2.0833333333333333e-6 s, end_time: " + std::to_string(end_time) +
         " s}\n"
         "species: {glass: {density: 2525 kg/m^3}}\n"
         "components:\n"
         "  box: {type: vibrating_box, hi: [8.25 mm, 0.65 mm, 10 mm], frequency: " +
         std::to_string(frequency) + " Hz, gamma: " + std::to_string(gamma) +
         "}\n"
         "  gas: {type: compressible_gas, every: 12, dimensions: " +
         std::to_string(dims) + ", lo: [0, 0, -1.32 mm], hi: [8.25 mm, 0.65 mm, 11.22 mm], cells: " + cells + "}\n";
}

double diag(const gftest::Built& b, const std::string& name) {
  const auto* s = b.sim->state().diagnostics.find(name);
  EXPECT_NE(s, nullptr) << name;
  return s ? s->value : NAN;
}

}  // namespace

// SPEC §5: the box moves through the fixed grid, cells leave and come back;
// the gas mass stays what it was, to round-off.
TEST(GasSolver, MassInAClosedShakenBoxIsConservedOverHundredsOfCycles) {
  for (const auto& [f, gamma, cycles] : {std::tuple{55.0, 11.0, 200}, std::tuple{130.0, 10.0, 200}}) {
    auto b = gftest::build(closed_box_gas(f, gamma, "[3, 1, 38]", cycles / f));
    b->sim->advance(12);
    const double m0 = diag(*b, "gas.gas_mass");
    b->sim->advance(b->sim->settings().steps - 12);
    const double m1 = diag(*b, "gas.gas_mass");
    EXPECT_NEAR(m1 / m0 - 1, 0.0, 1e-12) << f << " Hz: " << m0 << " -> " << m1;
    std::printf("%g Hz, Gamma %g, %d cycles: gas mass %.15g -> %.15g kg (%+.1e)\n", f, gamma, cycles, m0, m1,
                m1 / m0 - 1);
  }
}

// The gas in a closed box moves with it: the pressure difference between
// floor and lid is rho a (H - dz) (cell centres), a the box's acceleration.
TEST(GasSolver, GasColumnInAShakenClosedBoxFollowsItsAcceleration) {
  auto b = gftest::build(closed_box_gas(55, 11, "[3, 1, 38]", 0.1));
  const double w = 2 * kPi * 55, A = 11 * 9.81 / (w * w), dz = 12.54e-3 / 38;
  double worst = 0;
  b->sim->advance(std::int64_t{12} * 200);  // past the start-up
  for (int k = 0; k < 400; ++k) {
    b->sim->advance(12);
    const double t = b->sim->time();
    const double a = -A * w * w * std::sin(w * t);
    const double want = kRhoGas * a * (10e-3 - dz);
    const double got = diag(*b, "gas.floor_pressure") - diag(*b, "gas.lid_pressure");
    worst = std::max(worst, std::fabs(got - want));
  }
  // rho A w^2 H is 1.3 Pa; the cut cells' centres move by up to a cell.
  EXPECT_LT(worst, 0.1) << "floor - lid pressure off by up to " << worst << " Pa";
  std::printf("floor - lid pressure within %.3f Pa of rho a (H - dz) (amplitude %.3f Pa)\n", worst,
              kRhoGas * A * w * w * (10e-3 - dz));
}

// A pressure pulse in a long tube travels at the isothermal sound speed
// c = sqrt(p0 / rho0) = 288.7 m/s (SPEC §8).
TEST(GasSolver, PressurePulseTravelsAtTheIsothermalSoundSpeed) {
  const int n = 800;
  const double L = 0.2, dx = L / n, c = std::sqrt(1e5 / kRhoGas);
  const double dt_gas = 0.25 * dx / c;  // a fine step: acoustic CFL 0.25
  const std::string yaml =
      "simulation: {time_step: " + sci(dt_gas) +
      " s, end_time: 1 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  box: {type: box, hi: [0.2 m, 1 mm, 1 mm]}\n"
      "  gas: {type: compressible_gas, every: 1, lo: [0, 0, 0], hi: [0.2 m, 1 mm, 1 mm], cells: [" +
      std::to_string(n) + ", 1, 1], convection: false}\n";
  auto b = gftest::build(yaml);
  b->sim->advance(1);  // (the first gas step sets up the gas mass; then the pulse is put in)
  auto& g = *b->sim->state().grid;
  const auto id = granflow::find_gas_fields(g);
  const int mass = g.find("gas_mass");
  const double x0 = 0.05, width = 2e-3, amp = 10;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) * dx;
    g.data(id.pressure)[i] = 1e5 + amp * std::exp(-(x - x0) * (x - x0) / (2 * width * width));
    g.data(id.density)[i] = g.data(id.pressure)[i] / (c * c);
    g.data(mass)[i] = g.data(id.density)[i] * g.spec().cell_volume();
  }
  const int steps = static_cast<int>(std::lround(0.08 / c / dt_gas));  // 8 cm of travel
  b->sim->advance(steps);
  // The right-going pulse: the peak in x > x0 + 4 cm, refined by a parabola.
  const double* p = g.data(id.pressure);
  int best = 0;
  for (int i = 0; i < n; ++i)
    if ((i + 0.5) * dx > x0 + 0.04 && p[i] > p[best]) best = i;
  if ((best + 0.5) * dx <= x0 + 0.04) best = n / 2;
  const double ym = p[best - 1], y0 = p[best], yp = p[best + 1];
  const double xpeak = (best + 0.5 + 0.5 * (ym - yp) / (ym - 2 * y0 + yp)) * dx;
  const double speed = (xpeak - x0) / (steps * dt_gas);
  EXPECT_NEAR(speed / c, 1.0, 0.02) << speed << " m/s against " << c;
  EXPECT_GT(y0 - 1e5, 0.2 * amp) << "the pulse should still stand out (half of it goes each way)";
  std::printf("pulse speed %.2f m/s, isothermal sound speed %.2f m/s (%+.2e); peak %.2f Pa over p0\n", speed, c,
              speed / c - 1, y0 - 1e5);
}

// A problem uniform in y gives the same answer on the 2D grid and on a 3D
// grid with two cells in y.
TEST(GasSolver, TwoDAndThreeDAgreeOnAProblemUniformInY) {
  auto b2 = gftest::build(closed_box_gas(55, 11, "[3, 1, 38]", 0.02, 2));
  auto b3 = gftest::build(closed_box_gas(55, 11, "[3, 2, 38]", 0.02, 3));
  b2->sim->advance(b2->sim->settings().steps);
  b3->sim->advance(b3->sim->settings().steps);
  const auto& g2 = *b2->sim->state().grid;
  const auto& g3 = *b3->sim->state().grid;
  const auto i2 = granflow::find_gas_fields(g2), i3 = granflow::find_gas_fields(g3);
  double worst = 0;
  for (int k = 0; k < 38; ++k)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j) {
        const double p2 = g2.data(i2.pressure)[g2.spec().index(i, 0, k)];
        const double p3 = g3.data(i3.pressure)[g3.spec().index(i, j, k)];
        worst = std::max(worst, std::fabs(p2 - p3));
        EXPECT_NEAR(g2.data(i2.velocity)[3 * g2.spec().index(i, 0, k) + 2],
                    g3.data(i3.velocity)[3 * g3.spec().index(i, j, k) + 2], 1e-9);
      }
  EXPECT_LT(worst, 1e-6) << "Pa";
  EXPECT_NEAR(diag(*b2, "gas.floor_pressure"), diag(*b3, "gas.floor_pressure"), 1e-6);
}

namespace {
// A bed of 55 um glass and bronze in a shaken box with gas (the grid from
// 1 mm below the floor to gas_top), set up, then given random gas and particle
// velocities: the coupling's identities must hold for any of them.
std::unique_ptr<gftest::Built> coupling_bed(const std::string& width, const std::string& height,
                                            const std::string& gas_top, const std::string& bed_top, int cells_x,
                                            int cells_z, int glass, int bronze, std::uint64_t seed) {
  const std::string yaml =
      "simulation: {time_step: 2e-6 s, end_time: 1 s}\n"
      "species: {glass: {density: 2525 kg/m^3}, bronze: {density: 8900 kg/m^3}}\n"
      "components:\n"
      "  box: {type: vibrating_box, hi: [" +
      width + ", 0.65 mm, " + height +
      "], frequency: 55 Hz, gamma: 11, phase: 0.7}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, -1 mm], hi: [" +
      width + ", 0.65 mm, " + gas_top + "], cells: [" + std::to_string(cells_x) + ", 1, " + std::to_string(cells_z) +
      "]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  bed: {type: random_mixed, region_min: [0, 0, 0.6 mm], region_max: [" +
      width + ", 0.65 mm, " + bed_top +
      "], groups: "
      "[{species: glass, count: " +
      std::to_string(glass) + ", radius: 55 um}, {species: bronze, count: " + std::to_string(bronze) +
      ", radius: 55 um}]}\n"
      "  integrator: {type: symplectic_euler}\n";
  auto b = gftest::build(yaml);
  b->sim->setup_only();
  auto& st = b->sim->state();
  auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  const std::size_t cells = g.spec().cell_count();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (std::size_t c = 0; c < 3 * cells; ++c) g.data(id.velocity)[c] = U(rng);
  for (std::size_t c = 0; c < 3 * cells; ++c) g.data(id.pressure_gradient)[c] = 0;
  auto* v = st.particles.velocity();
  for (std::size_t i = 0; i < st.particles.size(); ++i) v[i] = Vec3(U(rng), U(rng), U(rng));
  return b;
}
}  // namespace

// The coupling's exchange identity (granflow/gas.hpp): the drag on the
// particles equals sum_c (B_c u_c - M_c), for any gas velocity field, and the
// voidage adds up to the particles' volume.
TEST(GasCoupling, DragOnParticlesAndOnGasAreTheSameNumbers) {
  auto b = coupling_bed("2 mm", "4 mm", "5 mm", "3 mm", 6, 18, 300, 100, 7);
  auto& st = b->sim->state();
  auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  const auto& spec = g.spec();
  granflow::couple_particles_to_gas(st);
  granflow::apply_gas_forces(st);
  Vec3 on_particles = Vec3::Zero(), on_gas = Vec3::Zero();
  for (const auto& f : st.gas.force) on_particles += f;
  double solid = 0, solid_grid = 0;
  for (std::size_t i = 0; i < st.particles.size(); ++i)
    solid += 4.0 / 3.0 * kPi * std::pow(st.particles.radius()[i], 3);
  for (std::size_t c = 0; c < spec.cell_count(); ++c) {
    for (std::size_t d = 0; d < 3; ++d)
      on_gas[static_cast<Eigen::Index>(d)] +=
          g.data(id.drag_coefficient)[c] * g.data(id.velocity)[3 * c + d] - g.data(id.momentum_source)[3 * c + d];
    if (st.gas.merge[c] == c) {
      double open = 0;
      for (std::size_t q = 0; q < spec.cell_count(); ++q)
        if (st.gas.merge[q] == c) open += g.data(id.open_fraction)[q] * spec.cell_volume();
      solid_grid += (1 - g.data(id.voidage)[c]) * open;
    }
  }
  EXPECT_GT(on_particles.norm(), 0);
  EXPECT_LT((on_particles - on_gas).norm(), 1e-12 * on_particles.norm())
      << on_particles.transpose() << " vs " << on_gas.transpose();
  EXPECT_NEAR(solid_grid / solid, 1.0, 1e-12);
  // The weights reproduce a linear field inside the grid.
  const Vec3 x(0.7e-3, 0.2e-3, 1.3e-3);
  granflow::CellWeights w;
  granflow::cell_weights(spec, x, nullptr, w);
  double sum = 0, zi = 0;
  for (int k = 0; k < w.n; ++k)
    sum += w.w[k], zi += w.w[k] * spec.centre(static_cast<int>(w.cell[k] % 6), 0, static_cast<int>(w.cell[k] / 6)).z();
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(zi, x.z(), 1e-15);
}

// The sums onto the grid run in chunks of particles of a fixed size
// (granflow/gas.hpp): with more particles than a few chunks, one thread and
// two give the same doubles, and both agree with the plain sum in particle
// order to round-off.
TEST(GasCoupling, SumsOntoTheGridAreTheSameForAnyThreadCount) {
  auto b = coupling_bed("8 mm", "16 mm", "17 mm", "14 mm", 24, 54, 9000, 3000, 11);
  auto& st = b->sim->state();
  auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  const std::size_t cells = g.spec().cell_count(), n = st.particles.size();
  ASSERT_GT(n, 2 * 4096u);
  auto sums = [&](int threads) {
    granflow::couple_particles_to_gas(st, threads);
    granflow::apply_gas_forces(st, threads);
    std::vector<double> all;
    for (int f : {id.voidage, id.drag_coefficient, id.momentum_source, id.drag}) {
      const std::size_t width = f == id.voidage || f == id.drag_coefficient ? 1 : 3;
      all.insert(all.end(), g.data(f), g.data(f) + width * cells);
    }
    return all;
  };
  const std::vector<double> one = sums(1), two = sums(2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) ASSERT_EQ(one[k], two[k]) << "value " << k;
  // The plain sums in particle order (the drag coefficient: sum_i w_ik beta_i).
  std::vector<double> B(cells, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < st.gas.weights[i].n; ++k)
      B[st.gas.weights[i].cell[k]] += st.gas.weights[i].w[k] * st.gas.beta[i];
  double largest = 0;
  for (std::size_t c = 0; c < cells; ++c) largest = std::max(largest, B[c]);
  ASSERT_GT(largest, 0);
  for (std::size_t c = 0; c < cells; ++c) EXPECT_NEAR(g.data(id.drag_coefficient)[c], B[c], 1e-13 * largest) << c;
}

// A gas run restarted from a checkpoint ends bit for bit like one straight through.
TEST(GasSolver, RestartFromACheckpointIsBitIdentical) {
  const std::string yaml =
      "simulation: {time_step: 2.0833333333333333e-6 s, end_time: 0.004 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: vibrating_box, hi: [2 mm, 0.65 mm, 4 mm], frequency: 55 Hz, gamma: 11}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, -1 mm], hi: [2 mm, 0.65 mm, 5 mm], cells: [6, 1, 18]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  bed: {type: random_mixed, region_min: [0, 0, 0], region_max: [2 mm, 0.65 mm, 3 mm], groups: "
      "[{species: glass, count: 200, radius: 55 um}]}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9}\n"
      "  integrator: {type: velocity_verlet}\n";
  gftest::TempDir dir;
  auto a = gftest::build(yaml);
  a->sim->advance(1000);
  const auto file = dir.path() / "c.h5";
  a->sim->write_checkpoint(file);
  a->sim->advance(920);
  auto r = gftest::build(yaml);
  r->sim->restore(file);
  r->sim->advance(920);
  const auto& sa = a->sim->state();
  const auto& sr = r->sim->state();
  ASSERT_EQ(sa.particles.size(), sr.particles.size());
  for (std::size_t i = 0; i < sa.particles.size(); ++i) {
    ASSERT_EQ(sa.particles.position()[i], sr.particles.position()[i]) << i;
    ASSERT_EQ(sa.gas.force[i], sr.gas.force[i]) << i;
  }
  for (const auto& name : sa.grid->names()) {
    const int fa = sa.grid->find(name), fr = sr.grid->find(name);
    const std::size_t n = sa.grid->spec().cell_count() * static_cast<std::size_t>(sa.grid->components(fa));
    for (std::size_t c = 0; c < n; ++c) ASSERT_EQ(sa.grid->data(fa)[c], sr.grid->data(fr)[c]) << name << " " << c;
  }
  EXPECT_GT(std::fabs(sa.gas.force[0].z()), 0);
}

namespace {

// A frozen simple-cubic packing of touching glass spheres (d = 110 um, 3 per
// 0.33 mm cell in each direction: eps = 1 - pi/6 in every cell) filling the
// lowest 3.3 mm of a 2.64 x 0.66 x 6.6 mm box, gas between two prescribed
// pressures (no gravity).
std::string packed_bed(double dp, const std::string& floor_extra = "") {
  std::string yaml =
      "simulation: {time_step: 2.5e-6 s, end_time: 0.02 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  box: {type: box, hi: [2.64 mm, 0.66 mm, 6.6 mm]}\n"
      "  gas: {type: compressible_gas, every: 10, lo: [0, 0, 0], hi: [2.64 mm, 0.66 mm, 6.6 mm], cells: [8, 1, 20]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  bottom: {type: prescribed_pressure, wall: z_lo, pressure: " +
      sci(1e5 + dp) +
      " Pa}\n"
      "  top: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}\n" +
      floor_extra +
      "  freeze: {type: frozen_particles}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  bed:\n"
      "    type: particle_list\n"
      "    particles:\n";
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 24; ++i)
        yaml += "      - {species: glass, radius: 55 um, position: [" + sci((i + 0.5) * 0.11e-3) + ", " +
                sci((j + 0.5) * 0.11e-3) + ", " + sci((k + 0.5) * 0.11e-3) + "]}\n";
  return yaml;
}

}  // namespace

// SPEC §8: in a fixed packed bed at steady state eps grad p = -S, so the
// pressure drop per length is the classical Ergun expression in the
// superficial velocity U = eps u (the drag per bed volume is eps times it).
TEST(GasBoundaries, PackedBedBetweenTwoPressuresGivesTheErgunPressureDrop) {
  auto b = gftest::build(packed_bed(200));
  b->sim->advance(10);
  const double m0 = diag(*b, "gas.gas_mass"), in0 = diag(*b, "gas.mass_through_plates");
  b->sim->advance(b->sim->settings().steps - 10);
  const auto& st = b->sim->state();
  const auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  const auto& spec = g.spec();
  // Inside the bed, away from its ends (cells 2..7 of 0..9), column 3.
  const double eps = g.data(id.voidage)[spec.index(3, 0, 5)];
  EXPECT_NEAR(eps, 1 - kPi / 6, 1e-9);
  const double uz = g.data(id.velocity)[3 * spec.index(3, 0, 5) + 2];
  const double U = eps * uz, d = 110e-6, rho = g.data(id.density)[spec.index(3, 0, 5)];
  const double dpdz =
      (g.data(id.pressure)[spec.index(3, 0, 7)] - g.data(id.pressure)[spec.index(3, 0, 2)]) / (5 * 0.33e-3);
  const double ergun = 150 * kMu * (1 - eps) * (1 - eps) * U / (eps * eps * eps * d * d) +
                       1.75 * rho * (1 - eps) * U * U / (eps * eps * eps * d);
  EXPECT_GT(U, 0.01);
  EXPECT_NEAR(-dpdz / ergun, 1.0, 0.03) << "U = " << U << " m/s";
  // Mass: the gas in the box changed by what came through the plates.
  const double m1 = diag(*b, "gas.gas_mass"), in1 = diag(*b, "gas.mass_through_plates");
  EXPECT_NEAR(((m1 - m0) - (in1 - in0)) / m0, 0.0, 1e-13);
  std::printf("packed bed, eps %.4f: U = %.5f m/s, -dp/dz = %.1f Pa/m, Ergun %.1f Pa/m (%+.2e)\n", eps, U, -dpdz, ergun,
              -dpdz / ergun - 1);
}

namespace {

// 1000 free glass spheres settled in a 0.66 x 0.66 mm column (two 0.33 mm
// gas cells across, 20 up), gas in through the floor at U and out through
// the lid at 1 bar. Returns the time-averaged pressure drop over the bed
// (plate to freeboard, the gas's own hydrostatic head taken off), the bed's
// weight less buoyancy per area, and the mean voidage inside the bed.
struct Fluidised {
  double dp, weight;
  std::vector<double> eps;  // per layer of cells, mean over columns and samples
};
Fluidised fluidise(double U, double end_time) {
  const std::string yaml =
      "simulation: {time_step: 2.0833333333333333e-6 s, end_time: " + sci(end_time) +
      " s, seed: 3,\n"
      "             settle: {max_time: 1 s, speed: 1 cm/s}}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: box, hi: [0.66 mm, 0.66 mm, 6.6 mm]}\n"
      "  bed: {type: random_mixed, attempts: 20000, region_min: [0, 0, 0], region_max: [0.66 mm, 0.66 mm, 6.6 mm],\n"
      "        groups: [{species: glass, count: 1000, radius: 55 um}]}\n"
      // Frictionless: with friction a column six particles wide hangs on its walls (Janssen) and
      // carries part of its weight there.
      "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0}\n"
      "  gas: {type: compressible_gas, every: 12, lo: [0, 0, 0], hi: [0.66 mm, 0.66 mm, 6.6 mm], cells: [2, 1, 20]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  inflow: {type: prescribed_inflow, wall: z_lo, superficial_velocity: " +
      sci(U) +
      " m/s}\n"
      "  outflow: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}\n"
      "  integrator: {type: symplectic_euler}\n";
  auto b = gftest::build(yaml);
  const std::int64_t steps = b->sim->settings().steps;
  b->sim->advance(steps / 2);  // start-up; then every gas step of the second half
  const auto& st = b->sim->state();
  const auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  const auto& spec = g.spec();
  const double dz = spec.spacing.z();
  double dp = 0;
  std::vector<double> eps(20, 0.0);
  int samples = 0;
  for (std::int64_t n = steps / 2; n + 12 <= steps; n += 12) {
    b->sim->advance(12);
    for (int i = 0; i < 2; ++i) {
      const double p0 = g.data(id.pressure)[spec.index(i, 0, 0)], p1 = g.data(id.pressure)[spec.index(i, 0, 1)];
      const double plate = p0 + 0.5 * (p0 - p1);
      const double top = g.data(id.pressure)[spec.index(i, 0, 18)];
      dp += 0.5 * (plate - top - kRhoGas * kG * 18.5 * dz);
      for (int k = 0; k < 20; ++k) eps[static_cast<std::size_t>(k)] += 0.5 * g.data(id.voidage)[spec.index(i, 0, k)];
    }
    ++samples;
  }
  double weight = 0;
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    const double r = st.particles.radius()[i];
    weight += (st.particles.mass_gravity()[i] - kRhoGas * 4.0 / 3.0 * kPi * r * r * r) * kG;
  }
  for (auto& e : eps) e /= samples;
  return {dp / samples, weight / (0.66e-3 * 0.66e-3), eps};
}

}  // namespace

// A bed fluidised by an inflow: the pressure drop grows with U as the fixed
// bed's (Ergun) until it carries the bed's weight, at the closure's minimum
// fluidisation velocity; above it the pressure drop is the weight per area.
TEST(GasBoundaries, BedFluidisedByAnInflowStartsAtTheMinimumFluidisationVelocity) {
  const Fluidised a = fluidise(0.004, 0.02), c = fluidise(0.008, 0.02), f = fluidise(0.03, 0.2);
  // The closure's U_mf for this bed: the pressure drop of the fixed bed,
  // layer by layer with the voidage the gas sees (cells 0.33 mm high, from
  // the plate to the freeboard cell), -dp/dz = (1 - eps) 18 mu F(eps, Re) U / (d^2 eps^2)
  // (S / eps with S = n F_d, u = U / eps, Re = d rho_g U / mu), equals the weight per area.
  const double d = 110e-6;
  auto ergun_dp = [&](double U) {
    double sum = 0;
    for (int k = 0; k < 18; ++k) {
      const double e = 0.5 * (a.eps[static_cast<std::size_t>(k)] + c.eps[static_cast<std::size_t>(k)]);
      sum += 0.33e-3 * (1 - e) * 18 * kMu * ergun_wen_yu(e, d * kRhoGas * U / kMu) * U / (d * d * e * e);
    }
    return sum;
  };
  const double eps = 0.5 * (a.eps[2] + c.eps[2]);
  const double umf = terminal(ergun_dp, a.weight);
  // The onset measured: the fixed bed's line through the two points below U_mf, where it reaches the weight.
  const double slope = (c.dp - a.dp) / (0.008 - 0.004);
  const double onset = 0.008 + (c.weight - c.dp) / slope;
  std::printf(
      "fixed bed: eps %.4f; dp %.2f Pa at 4 mm/s, %.2f Pa at 8 mm/s; weight %.2f Pa; onset %.5f m/s, "
      "closure's U_mf %.5f m/s (%+.2e); at 30 mm/s dp %.2f Pa (%+.2e of the weight)\n",
      eps, a.dp, c.dp, a.weight, onset, umf, onset / umf - 1, f.dp, f.dp / f.weight - 1);
  EXPECT_LT(a.dp, 0.9 * a.weight);
  EXPECT_LT(c.dp, 0.9 * c.weight);
  EXPECT_NEAR(onset / umf, 1.0, 0.10);
  EXPECT_NEAR(f.dp / f.weight, 1.0, 0.03);
}

// A uniform dilute suspension moving through still gas: the slip w = v - u
// decays as exp(-lambda t) with lambda = K (1 / (eps rho_g) + 1 / ((1 - eps) rho_p)),
// K = n 3 pi mu d (Stokes closure: beta does not depend on the slip), both
// plates porous at the same pressure so the gas can follow.
TEST(GasCoupling, UniformSuspensionRelaxesToTheGasVelocityAtTheAnalyticRate) {
  std::string yaml =
      "simulation: {time_step: 2.0833333333333333e-6 s, end_time: 0.009 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  box: {type: box, hi: [1.32 mm, 0.66 mm, 3.3 mm]}\n"
      "  gas: {type: compressible_gas, every: 12, lo: [0, 0, 0], hi: [1.32 mm, 0.66 mm, 3.3 mm], cells: [4, 1, 10],\n"
      "        convection: false}\n"
      "  drag: {type: stokes}\n"
      "  bottom: {type: prescribed_pressure, wall: z_lo, pressure: 1e5 Pa}\n"
      "  top: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  cloud:\n"
      "    type: particle_list\n"
      "    particles:\n";
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 4; ++i)
      yaml += "      - {species: glass, radius: 55 um, position: [" + sci((i + 0.5) * 0.33e-3) + ", 0.33 mm, " +
              sci((k + 0.5) * 0.33e-3) + "], velocity: [0, 0, 0.1]}\n";
  auto b = gftest::build(yaml);
  const double r = 55e-6, Vp = 4.0 / 3.0 * kPi * r * r * r, Vc = 0.33e-3 * 0.66e-3 * 0.33e-3;
  const double eps = 1 - Vp / Vc, n = 1 / Vc;
  const double K = n * 3 * kPi * kMu * 2 * r;
  const double lambda = K * (1 / (eps * kRhoGas) + 1 / ((1 - eps) * 2525));
  const auto& st = b->sim->state();
  b->sim->advance(b->sim->settings().steps);
  const auto& g = *st.grid;
  const auto id = granflow::find_gas_fields(g);
  double u = 0, v = 0;
  for (std::size_t c = 0; c < 40; ++c) u += g.data(id.velocity)[3 * c + 2] / 40;
  for (std::size_t i = 0; i < st.particles.size(); ++i) v += st.particles.velocity()[i].z() / 40;
  const double t = b->sim->time(), want = 0.1 * std::exp(-lambda * t);
  // The momentum of the two together is what the particles started with.
  const double p0 = 40 * Vp * 2525 * 0.1, p1 = 40 * Vp * 2525 * v + eps * kRhoGas * 40 * Vc * u;
  std::printf("slip %.6f m/s after %.4f s (lambda %.1f 1/s): analytic %.6f (%+.2e); momentum %+.2e\n", v - u, t, lambda,
              want, (v - u) / want - 1, p1 / p0 - 1);
  EXPECT_NEAR((v - u) / want, 1.0, 0.02);
  EXPECT_NEAR(p1 / p0, 1.0, 0.01);
}

// A cell smaller than a particle: the run goes on with a warning that says
// why the averaging is then wrong.
TEST(GasSolver, CellsSmallerThanAParticleAreWarnedAbout) {
  gftest::TempDir d;
  d.write(
      "scene.yaml",
      "simulation: {time_step: 5e-6 s, end_time: 1.2e-4 s, output: out}\n"  // (gas step within the viscous limit)
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: box, hi: [0.8 mm, 0.65 mm, 1 mm]}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [0.8 mm, 0.65 mm, 1 mm], cells: [10, 1, 10]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.4 mm, 0.3 mm, 0.5 mm]}]}\n");
  const auto r = gftest::run_cli("run scene.yaml", d.path());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(
      r.err.find("granflow: warning: gas solver 'gas': the cell size 8e-05 m is smaller than the largest particle "
                 "diameter 0.00011 m; the volume averaging is then wrong"),
      std::string::npos)
      << r.err;
}

// A pressure iteration that does not converge stops the run with an error
// that names the gas step, the time, the cell and the change (never a
// silently unconverged gas).
TEST(GasSolver, PressureThatDoesNotConvergeIsARunErrorNamingStepCellAndChange) {
  gftest::TempDir d;
  d.write("scene.yaml",
          "simulation: {time_step: 2.0833333333333333e-6 s, end_time: 0.001 s, output: out}\n"
          "species: {glass: {density: 2525 kg/m^3}}\n"
          "components:\n"
          "  box: {type: vibrating_box, hi: [8.25 mm, 0.65 mm, 10 mm], frequency: 55 Hz, gamma: 11}\n"
          "  gas: {type: compressible_gas, lo: [0, 0, -1.32 mm], hi: [8.25 mm, 0.65 mm, 11.22 mm], cells: [3, 1, 38],\n"
          "        max_iterations: 1}\n");
  const auto r = gftest::run_cli("run --quiet scene.yaml", d.path());
  EXPECT_EQ(r.status, 3) << r.err;
  // (substrings, not <regex>: GCC 12 warns falsely inside <regex> in the sanitizer build)
  for (const char* part :
       {"gas solver 'gas': the pressure did not converge at gas step 1 (t = 2.5e-05 s) after 1 iterations: "
        "the largest change ",
        " Pa is in cell (", ", 0, ",
        "), above tolerance x p0 = 1e-05 Pa; raise max_iterations or the tolerance, or lower the gas step"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// The gas solver's explicit parts have limits of their own, beyond the
// particle step (issue 15 item 4): the viscosity's diffusion limit
// dt_gas <= 1 / (2 (4/3) mu/rho sum 1/h^2), known before the run (refused at
// validation), and convection's Courant number |u| dt_gas / h <= 1, which
// depends on the flow (checked after each gas step). On
// air_55Hz_G11_small, every = 480 (Courant about 1.5) ran away to 419 m/s
// in 0.2 s and every = 1200 to 7,000 m/s, stopped only by the watchdog's
// overlap check, which blamed the contacts.
TEST(GasSolver, AGasStepBeyondTheExplicitLimitsIsCaughtWithTheReason) {
  auto scene = [](int every, double inflow) {
    return "simulation: {time_step: 2.08e-6 s, end_time: 0.02 s}\n"
           "species: {glass: {density: 2525 kg/m^3}}\n"
           "components:\n"
           "  gravity: {type: gravity}\n"
           "  box: {type: box, hi: [0.66 mm, 0.66 mm, 6.6 mm]}\n"
           "  gas: {type: compressible_gas, every: " +
           std::to_string(every) +
           ", lo: [0, 0, 0], hi: [0.66 mm, 0.66 mm, 6.6 mm], cells: [2, 1, 20]}\n"
           "  inflow: {type: prescribed_inflow, wall: z_lo, superficial_velocity: " +
           sci(inflow) +
           " m/s}\n"
           "  outflow: {type: prescribed_pressure, wall: z_hi, pressure: 1e5 Pa}\n"
           "  integrator: {type: symplectic_euler}\n";
  };
  // Viscous limit for cells of 0.33 mm: 1 / (2 x 2e-5 x 2 / 0.33e-3^2) = 1.36e-3 s = 654 steps.
  try {
    gftest::build(scene(700, 0.1));
    ADD_FAILURE() << "a gas step beyond the viscous limit was accepted";
  } catch (const granflow::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("exceeds the limit of the explicit viscosity, 0.0013612"), std::string::npos) << m;
    EXPECT_NE(m.find("Use every: 654 or fewer"), std::string::npos) << m;
  }
  // 3 m/s through 0.33 mm cells: Courant 0.23 at every = 12, 1.9 at every = 100.
  auto ok = gftest::build(scene(12, 3));
  ok->sim->advance(600);
  std::string error;
  try {
    auto b = gftest::build(scene(100, 3));
    b->sim->advance(600);
  } catch (const granflow::RunError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("the Courant number reached 1.8"), std::string::npos) << error;
  EXPECT_NE(error.find("at gas step 1 "), std::string::npos) << error;
  EXPECT_NE(error.find("the explicit convection is unstable above 1"), std::string::npos) << error;
  EXPECT_NE(error.find("at most 52 particle steps"), std::string::npos) << error;
}

// Every closure over the whole range of voidage a scene can reach, from
// min_voidage (0.2, below random close packing at 0.36) to 1, and over
// Reynolds numbers from 0 to 1000 (2 mm particles reach a few hundred):
// finite, non-negative, and continuous (where neighbouring voidages 1e-4
// apart differ by 1% or more, the interval is bisected down to 1e-10: a
// jump stays, a steep but continuous stretch such as Beetstra's sqrt(1 -
// eps) near eps = 1 does not), except Ergun / Wen-Yu's stated switch at 0.8,
// whose jump is measured and compared with the two formulas of the paper
// (issue 15 item 4).
TEST(GasDrag, EveryClosureIsFiniteAndContinuousOverTheWholeVoidageRange) {
  const char* closures[] = {"ergun_wen_yu", "di_felice", "beetstra", "stokes"};
  for (const char* closure : closures) {
    auto b = gftest::build(std::string("simulation: {time_step: 2.08e-6 s, end_time: 1e-4 s}\n"
                                       "species: {glass: {density: 2525 kg/m^3}}\n"
                                       "components:\n"
                                       "  box: {type: box, hi: [0.66 mm, 0.66 mm, 6.6 mm]}\n"
                                       "  gas: {type: compressible_gas, lo: [0, 0, 0], hi: [0.66 mm, 0.66 mm, 6.6 "
                                       "mm], cells: [2, 1, 20]}\n"
                                       "  drag: {type: ") +
                           closure + "}\n  integrator: {type: symplectic_euler}\n");
    b->sim->setup_only();
    const granflow::GasCoupling& gas = b->sim->state().gas;
    ASSERT_NE(gas.closure, nullptr) << closure;
    for (double re : {0.0, 1e-3, 1.0, 10.0, 100.0, 1000.0}) {
      std::vector<granflow::DragInput> in;
      for (double eps = gas.min_voidage; eps <= 1 + 1e-12; eps += 1e-4)
        in.push_back({std::min(eps, 1.0), re, 110e-6, kMu});
      std::vector<double> F(in.size());
      gas.closure->coefficients(in.data(), F.data(), in.size());
      int jumps = 0;
      for (std::size_t k = 0; k < F.size(); ++k) {
        ASSERT_TRUE(std::isfinite(F[k]) && F[k] >= 0) << closure << " eps " << in[k].voidage << " Re " << re;
        if (k == 0) continue;
        auto at = [&](double eps) {
          granflow::DragInput one{eps, re, 110e-6, kMu};
          double f = 0;
          gas.closure->coefficients(&one, &f, 1);
          return f;
        };
        auto change = [](double x, double y) { return std::fabs(x - y) / std::max(x, y); };
        if (change(F[k], F[k - 1]) < 0.01) continue;
        double lo = in[k - 1].voidage, hi = in[k].voidage;
        while (hi - lo > 1e-10) {  // follow the half with the larger change
          const double mid = 0.5 * (lo + hi);
          if (change(at(lo), at(mid)) >= change(at(mid), at(hi)))
            hi = mid;
          else
            lo = mid;
        }
        if (change(at(lo), at(hi)) < 1e-3) continue;  // steep, but continuous
        ++jumps;
        // Only the switch of Ergun / Wen-Yu, where the step crosses 0.8.
        ASSERT_STREQ(closure, "ergun_wen_yu") << "eps " << in[k].voidage << " Re " << re;
        ASSERT_LE(in[k - 1].voidage, 0.8);
        ASSERT_GT(in[k].voidage, 0.8);
        const double ergun = 150.0 / 18.0 * 0.2 / 0.8 + 1.75 * re / (18 * 0.8);
        const double wen_yu = std::pow(0.8, -2.65) * (1 + 0.15 * std::pow(re, 0.687));
        EXPECT_NEAR(F[k - 1], ergun, 1e-3 * ergun) << "Re " << re;  // at eps = 0.8 (to the 1e-4 grid)
        EXPECT_NEAR(F[k], wen_yu, 3e-3 * wen_yu) << "Re " << re;    // just above
        if (re == 0) {
          EXPECT_NEAR(F[k] / F[k - 1] - 1, wen_yu / ergun - 1, 3e-3);  // -13%: the "about 15%" stated
        }
      }
      EXPECT_EQ(jumps, std::string(closure) == "ergun_wen_yu" ? 1 : 0) << closure << " Re " << re;
    }
  }
}

namespace {
// n glass spheres on a cubic lattice of the given pitch, nx by ny a layer,
// the first centre at (x0, y0, z0): particle_list entries.
std::string glass_lattice(int n, int nx, int ny, const char* radius, double x0, double y0, double z0, double pitch) {
  std::string particles;
  for (int k = 0; k < n; ++k) {
    const int ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
    particles += std::string("      - {species: glass, radius: ") + radius + ", position: [" + sci(x0 + pitch * ix) +
                 ", " + sci(y0 + pitch * iy) + ", " + sci(z0 + pitch * iz) + "]}\n";
  }
  return particles;
}
}  // namespace

// The gas at 100 bar (SPEC §6: the segregation stronger than at 1 bar), in a
// box shaken at 55 Hz, Gamma 11, with a small bed: the gas is 100 times
// denser, so its viscous limit 100 times longer and its drag far larger; the
// run must stay bounded (issue 15 item 4): gas speeds below 2 m/s (the box
// moves at 0.31 m/s at most), particles below 1 m/s, finite pressures
// within a few percent of 100 bar, the gas mass kept (measured at 0.04 s:
// gas 0.12 m/s with the box at 0.10 m/s, particles 0.031 m/s, pressures
// within 4 Pa of 1e7 Pa, the mass to round-off).
TEST(GasSolver, HundredBarInAShakenBoxStaysBounded) {
  const std::string particles = glass_lattice(48, 4, 4, "55 um", 0.12e-3, 0.12e-3, 0.0556e-3, 0.111e-3);
  auto b = gftest::build(
      "simulation: {time_step: 2.08e-6 s, end_time: 1 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: vibrating_box, hi: [0.66 mm, 0.66 mm, 6.6 mm], frequency: 55 Hz, gamma: 11}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, -1.32 mm], hi: [0.66 mm, 0.66 mm, 7.92 mm], cells: [2, 1, 28],\n"
      "        pressure: 1e7 Pa, density: 120 kg/m^3}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.97, friction: 0.1}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  p:\n    type: particle_list\n    particles:\n" +
      particles);
  b->sim->setup_only();
  const auto& st = b->sim->state();
  const auto id = granflow::find_gas_fields(*st.grid);
  auto gas_mass = [&] {
    const auto& g = *st.grid;
    const double* rho = g.data(id.density);
    const double* eps = g.data(id.voidage);
    const double* alpha = g.data(id.open_fraction);
    double m = 0;
    for (std::size_t c = 0; c < g.spec().cell_count(); ++c) m += alpha[c] * eps[c] * rho[c] * g.spec().cell_volume();
    return m;
  };
  b->sim->advance(12);
  const double m0 = gas_mass();
  b->sim->advance(19200);  // 0.04 s: two cycles
  const auto& g = *st.grid;
  double umax = 0, pmin = INFINITY, pmax = 0;
  for (std::size_t c = 0; c < g.spec().cell_count(); ++c) {
    if (g.data(id.open_fraction)[c] <= 0) continue;
    for (int d = 0; d < 3; ++d)
      umax = std::max(umax, std::fabs(g.data(id.velocity)[3 * c + static_cast<std::size_t>(d)]));
    pmin = std::min(pmin, g.data(id.pressure)[c]);
    pmax = std::max(pmax, g.data(id.pressure)[c]);
  }
  double vmax = 0;
  for (std::size_t i = 0; i < st.particles.size(); ++i) vmax = std::max(vmax, st.particles.velocity()[i].norm());
  EXPECT_LT(umax, 2.0);
  EXPECT_LT(vmax, 1.0);
  EXPECT_GT(vmax, 0.01);
  EXPECT_GT(pmin, 0.97e7);
  EXPECT_LT(pmax, 1.03e7);
  EXPECT_NEAR(gas_mass() / m0, 1.0, 1e-3);
}

// Particles of 2 mm (scenarios/paper/large_2mm_55Hz_G11.yaml's scaling:
// k_n by (2 mm / 110 um)^3 = 6,011, so the contact time and the step stay),
// in air, shaken at 55 Hz, Gamma 11: a slip of 0.3 m/s is Re = 40 here
// against 2 at 110 um, the closures' inertial terms in play. Two cycles,
// bounded (issue 15 item 4; measured: gas 0.20 m/s, particles 0.21 m/s,
// the highest centre 21 mm up).
TEST(GasSolver, TwoMillimetreParticlesInAShakenBoxStayBounded) {
  const std::string particles = glass_lattice(48, 4, 4, "1 mm", 2.2e-3, 2.2e-3, 1.01e-3, 2.02e-3);
  auto b = gftest::build(
      "simulation: {time_step: 2.08e-6 s, end_time: 1 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: vibrating_box, hi: [12 mm, 12 mm, 60 mm], frequency: 55 Hz, gamma: 11}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, -3 mm], hi: [12 mm, 12 mm, 63 mm], cells: [2, 1, 22]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 120210 N/m, restitution: 0.97, friction: 0.1}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  p:\n    type: particle_list\n    particles:\n" +
      particles);
  b->sim->advance(19200);  // 0.04 s: two cycles
  const auto& st = b->sim->state();
  const auto id = granflow::find_gas_fields(*st.grid);
  const auto& g = *st.grid;
  double umax = 0;
  for (std::size_t c = 0; c < g.spec().cell_count(); ++c)
    for (int d = 0; d < 3; ++d)
      umax = std::max(umax, std::fabs(g.data(id.velocity)[3 * c + static_cast<std::size_t>(d)]));
  double vmax = 0, zmax = 0;
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    vmax = std::max(vmax, st.particles.velocity()[i].norm());
    zmax = std::max(zmax, st.particles.position()[i].z());
  }
  std::printf("2 mm: gas %.3g m/s, particles %.3g m/s, highest centre %.3g mm\n", umax, vmax, 1e3 * zmax);
  EXPECT_TRUE(std::isfinite(umax) && std::isfinite(vmax));
  EXPECT_LT(umax, 2.0);
  EXPECT_LT(vmax, 1.5);
  EXPECT_GT(vmax, 0.05);  // the box did throw them
  EXPECT_LT(zmax, 60e-3);
}

// A bed over half the floor of a shaken box: the floor's cut cells are, for
// a moment each cycle, slivers a few um high (open 3e-4 at the least here),
// and the pressure under the bed differs from the pressure beside it. A
// sliver is merged with the cell above it for the pressure; its side faces
// used to be solved on their own, with next to no drag (no particle centre
// in a sliver), and the gas in them ran to 14 m/s in the reference bed
// (stopped by the Courant check). Folded into the merged cells' side faces,
// the slivers' gas moves with its neighbours. Measured in this scene: the
// fastest gas in a cell open less than 5%, 0.39 m/s folded, 1.40 m/s as
// before (the box's peak speed 0.31 m/s); anywhere, 1.74 m/s either way.
TEST(GasSolver, SliversUnderAHalfCoveredFloorStayCalm) {
  const std::string particles = glass_lattice(360, 6, 5, "55 um", 0.0556e-3, 0.0556e-3, 0.0556e-3, 0.111e-3);
  auto b = gftest::build(
      "simulation: {time_step: 2.08e-6 s, end_time: 1 s}\n"
      "species: {glass: {density: 2525 kg/m^3}}\n"
      "components:\n"
      "  gravity: {type: gravity}\n"
      "  box: {type: vibrating_box, hi: [1.32 mm, 0.66 mm, 6.6 mm], frequency: 55 Hz, gamma: 11}\n"
      "  gas: {type: compressible_gas, lo: [0, 0, -1.32 mm], hi: [1.32 mm, 0.66 mm, 7.92 mm], cells: [4, 1, 28]}\n"
      "  drag: {type: ergun_wen_yu}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.97, friction: 0.1}\n"
      "  integrator: {type: symplectic_euler}\n"
      "  p:\n    type: particle_list\n    particles:\n" +
      particles);
  b->sim->setup_only();
  const auto& st = b->sim->state();
  const auto id = granflow::find_gas_fields(*st.grid);
  double umax = 0, usliver = 0, smallest_open = 1;
  for (int s = 0; s < 1600; ++s) {  // 0.04 s, two cycles, every gas step
    b->sim->advance(12);
    const auto& g = *st.grid;
    for (std::size_t c = 0; c < g.spec().cell_count(); ++c) {
      const double a = g.data(id.open_fraction)[c];
      if (a <= 0) continue;
      smallest_open = std::min(smallest_open, a);
      for (int d = 0; d < 3; ++d) {
        const double u = std::fabs(g.data(id.velocity)[3 * c + static_cast<std::size_t>(d)]);
        umax = std::max(umax, u);
        if (a < 0.05) usliver = std::max(usliver, u);
      }
    }
  }
  EXPECT_LT(smallest_open, 0.01);  // the slivers were there
  EXPECT_LT(usliver, 0.8) << "fastest gas in a cell open less than 5%";
  EXPECT_LT(umax, 3.0) << "fastest gas in an open cell";
}
