// The gas-particle contract (SPEC §3-§5): the standard grid fields a gas
// solver and the particles meet through, the interpolation weights shared by
// gathering and spreading, the drag-closure interface, and the coupling state.
//
// Who does what at a gas step (every N particle steps, N = the gas solver's
// `every`), in this order:
//   1. core, "gas coupling: voidage and drag" (gas_coupling.cpp): for every
//      particle the weights w_ic to the nearest 4 (2D) or 8 (3D) cell centres
//      (volume weighting, i.e. trilinear: SPEC §4); the voidage
//          eps_c = 1 - sum_i w_ic V_i / (alpha_c V_c)
//      (alpha_c the open fraction of a cell cut by a moving plate); at each
//      particle eps, u and rho_g gathered with the same weights,
//          Re_i = d_i rho_g eps |u - v_i| / mu_g,
//          beta_i = 3 pi mu_g d_i F(eps, Re_i)       (F from the drag closure)
//      and, spread with the same weights, the implicit drag coefficient and
//      the momentum source of the gas momentum equation
//          B_c = sum_i w_ic beta_i            [kg/s]
//          M_c = sum_i w_ic beta_i v_i        [N]
//   2. the gas solver (a `gas` component at gas_step) advances the gas with
//      the drag on the gas -S V_c = -(B_c u_c - M_c), u_c implicit, and
//      leaves u (cell centres), grad p, rho_g in the standard fields.
//   3. core, "gas coupling: particle forces": with the same weights,
//          F_i = beta_i (u(x_i) - v_i) - V_i grad p(x_i),   u(x_i) = sum_c w_ic u_c
//      held for the next N particle steps (State::gas.force); the
//      integrators divide it by the gas mass of the particle (SPEC §6).
// Because u(x_i) = sum_c w_ic u_c, sum_i beta_i (u(x_i) - v_i) =
// sum_c (B_c u_c - M_c): the drag on the particles and its opposite in the
// gas are the same numbers, over the same N dt (momentum conserved by
// construction, to round-off). A solver on a staggered grid must take u_c as
// the mean of the two face velocities around the cell and give each face half
// of each neighbouring cell's B_c and M_c; then the sum over faces is the
// same sum again.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "granflow/errors.hpp"
#include "granflow/particles.hpp"

namespace granflow {

class GridFields;
class Parameters;
struct GridSpec;
struct State;

// Names of the standard fields, all cell-centred on the lab-fixed grid.
namespace gas_field {
inline constexpr const char* kVoidage = "voidage";                     // eps [-]
inline constexpr const char* kVelocity = "gas_velocity";               // u [m/s], 3 components
inline constexpr const char* kPressure = "pressure";                   // p [Pa]
inline constexpr const char* kPressureGradient = "pressure_gradient";  // grad p [Pa/m], 3
inline constexpr const char* kDensity = "gas_density";                 // rho_g [kg/m^3]
inline constexpr const char* kOpenFraction = "open_fraction";          // alpha [-]: share of the cell inside the box
inline constexpr const char* kDragCoefficient = "drag_coefficient";    // B_c [kg/s]
inline constexpr const char* kMomentumSource = "drag_source";          // M_c [N], 3
inline constexpr const char* kDrag = "drag";  // drag on the particles, per cell [N], 3 (pictures)
}  // namespace gas_field

// Indices of the standard fields in a GridFields.
struct GasFieldIds {
  int voidage = -1, velocity = -1, pressure = -1, pressure_gradient = -1, density = -1, open_fraction = -1,
      drag_coefficient = -1, momentum_source = -1, drag = -1;
};
// Adds the standard fields (a gas solver calls it when it makes the grid):
// voidage 1, open fraction 1, everything else 0.
GasFieldIds add_gas_fields(GridFields& grid);
// Finds them; a grid without them is a programming error (std::logic_error).
GasFieldIds find_gas_fields(const GridFields& grid);

// Interpolation weights of one particle: up to 8 cells and their weights,
// which sum to 1. The same weights gather gas values to the particle and
// spread particle quantities to the grid.
struct CellWeights {
  std::uint32_t cell[8];
  double w[8];
  int n = 0;
};
// Volume (trilinear, "cloud in cell") weights to the nearest 4 cell centres
// in x and z (2D grid) or 8 (3D). A centre beyond the grid's edge folds onto
// the edge cell. `merge[c]` (when given) sends cell c's weight to another
// cell: a cell cut by a moving plate to less than half its volume, or one
// wholly outside the box, to the open cell next to it (see merge_cut_cells).
void cell_weights(const GridSpec& spec, const Vec3& x, const std::uint32_t* merge, CellWeights& out);
// Per cell, the cell its particle quantities go to: itself when its open
// fraction is at least `min_open`, else the nearest cell of its column (same
// x and y, along z) that is; a column without one keeps its own cells.
void merge_cut_cells(const GridSpec& spec, const double* open_fraction, double min_open,
                     std::vector<std::uint32_t>& merge);

// What a drag closure sees for one particle (SPEC §4).
struct DragInput {
  double voidage;    // eps at the particle, within [GasCoupling::min_voidage, 1]
  double reynolds;   // Re = d rho_g eps |u - v| / mu_g
  double diameter;   // d [m]
  double viscosity;  // mu_g [Pa s]
};

// A drag closure supplies only its dimensionless coefficient F: the drag on
// a particle is F_d = 3 pi mu_g d F (u - v), u - v the interstitial slip
// velocity (SPEC §4's form; Stokes is F = 1). The core's coupling loop does
// the rest. One virtual call per batch of particles, not per particle; write
// a closure with granflow/drag_law.hpp.
class DragClosure {
 public:
  virtual ~DragClosure();
  virtual void coefficients(const DragInput* in, double* F, std::size_t n) const = 0;
};

// A gas boundary condition on one of the box's plates (z_lo, z_hi), which a
// boundary component (prescribed_pressure, prescribed_inflow) registers at
// setup; the particles still see a solid wall there.
struct GasBoundary {
  enum class Kind { pressure, inflow };
  std::string wall;  // "z_lo" or "z_hi"
  Kind kind = Kind::pressure;
  double value = 0;         // the pressure [Pa], or the superficial velocity into the box [m/s]
  std::string instance;     // the component, for errors
  SourceLocation location;  // its block in the scene
};

// What a boundary component does at setup: adds its boundary on the plate
// named by its string parameter `wall`; an input error at that parameter
// when the scene has no such wall (yet: the box comes first) or the plate
// already has a gas boundary.
void add_gas_boundary(State& state, const Parameters& p, GasBoundary::Kind kind, double value,
                      const std::string& instance);

// The coupling state, in State::gas. A gas solver sets `active`, the
// viscosity and the grid (with add_gas_fields) at setup; a drag closure
// registers itself at setup. Nothing here is used by a scene without gas.
struct GasCoupling {
  bool active = false;
  double viscosity = 0;  // mu_g [Pa s]
  // The voidage closures see (and the gas solver uses) is at least this: a
  // cell a few particles wide can sample a packing denser than any real one,
  // where Ergun's (1 - eps) / eps has no meaning (SPEC §8).
  double min_voidage = 0.2;
  // Cut cells below this open fraction lend their particles to a neighbour.
  double min_open_fraction = 0.5;
  const DragClosure* closure = nullptr;
  std::string closure_instance;         // for errors: two closures in one scene
  std::vector<GasBoundary> boundaries;  // porous plates; none: a closed box
  // Per particle: the gas force (drag + pressure gradient) of the last gas
  // step, held between gas steps; empty without gas. Follows reorders.
  std::vector<Vec3> force;
  // Scratch of the coupling loop (recomputed every gas step).
  std::vector<CellWeights> weights;
  std::vector<double> beta;
  std::vector<std::uint32_t> merge;
  std::vector<DragInput> inputs;
  std::vector<double> corrections;
  std::vector<Vec3> drag;
};

// The open fraction of every cell: the share of its volume inside all of the
// state's walls (axis-aligned planes; a wall with another normal is a run
// error), 1 without walls. couple_particles_to_gas calls it first, so a gas
// solver reads the open fraction at the time of its step.
void update_open_fraction(State& state);

// The two halves of the coupling (steps 1 and 3 above); the core calls them
// around the gas_step stage when a gas component is due.
// The per-particle parts run on `threads` threads (granflow/parallel.hpp);
// the sums onto the grid in chunks of particles of a fixed size, each in
// particle order, then chunk by chunk, so a run gives the same numbers for
// any thread count.
void couple_particles_to_gas(State& state, int threads = 1);
void apply_gas_forces(State& state, int threads = 1);

}  // namespace granflow
