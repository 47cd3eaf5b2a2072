// The simulation state: particle arrays (structure of arrays), the species
// table, per-contact history storage, and grid fields on a lab-fixed grid.
// Components get typed pointers to whole arrays; nothing is looked up by name
// inside a loop.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "granflow/diagnostics.hpp"
#include "granflow/gas.hpp"
#include "granflow/neighbors.hpp"
#include "granflow/parameters.hpp"
#include "granflow/particles.hpp"

namespace granflow {

// One species (SPEC §6: each species has three masses per volume: the one
// gravity acts on, the one collisions see, and the one gas forces accelerate).
struct Species {
  std::string name;
  double density = 0;            // nominal material density [kg/m^3]
  double density_gravity = 0;    // gravitational mass per volume
  double density_collision = 0;  // collisional (inertial) mass per volume
  double density_gas = 0;        // mass the gas forces accelerate, per volume
};

class SpeciesTable {
 public:
  int add(Species s);  // returns its index; duplicate names are a logic error
  int size() const { return static_cast<int>(species_.size()); }
  const Species& operator[](int i) const { return species_[static_cast<std::size_t>(i)]; }
  // -1 when unknown.
  int find(const std::string& name) const;
  std::vector<std::string> names() const;
  // The index of the species named by string parameter `param` of `p`, or an
  // InputError at that parameter naming the valid species.
  int require(const Parameters& p, const std::string& param) const;
  // The same for a name taken from parameter `param` (e.g. one item of a list).
  int require(const Parameters& p, const std::string& param, const std::string& name) const;

 private:
  std::vector<Species> species_;
};

// Per-contact history (e.g. the tangential spring of Cundall-Strack): a fixed
// number of doubles per pair of the neighbour list, slot k for pair k, and a
// flag per pair set while the pair is in contact (so that a contact loop reads
// the history of touching pairs only). Each slot remembers its pair, so that
// when the particles are renumbered or the list is rebuilt, carry() moves
// every contact's values to its new slot (in linear time, no sort) and drops
// the contacts that ended.
class ContactHistory {
 public:
  void set_width(int values_per_contact);
  int width() const { return width_; }
  std::size_t size() const { return first_.size(); }
  double* values(std::size_t slot) { return values_.data() + slot * static_cast<std::size_t>(width_); }
  double* data() { return values_.data(); }
  std::uint8_t* in_contact() { return in_contact_.data(); }
  std::uint32_t first(std::size_t slot) const { return first_[slot]; }
  std::uint32_t second(std::size_t slot) const { return second_[slot]; }

  // The pair list is now (a[k], b[k]), k < n, in the current particle
  // numbering, with `particles` particles: slots whose pair held history (a
  // non-zero value or the contact flag) keep it; returns how many did.
  std::size_t carry(const std::uint32_t* a, const std::uint32_t* b, std::size_t n, std::size_t particles,
                    int threads = 1);
  // The particles were reordered: particle p is now old_to_new[p].
  void renumber(const std::vector<std::uint32_t>& old_to_new, int threads = 1);

  // Checkpoints: the slots' pairs, values and flags, and their restore.
  const std::vector<std::uint32_t>& firsts() const { return first_; }
  const std::vector<std::uint32_t>& seconds() const { return second_; }
  const std::vector<double>& all_values() const { return values_; }
  const std::vector<std::uint8_t>& contact_flags() const { return in_contact_; }
  void restore(int width, std::vector<std::uint32_t> first, std::vector<std::uint32_t> second,
               std::vector<double> values, std::vector<std::uint8_t> in_contact);

 private:
  bool held(std::size_t slot) const;
  std::size_t adopt(const std::uint32_t* a, const std::uint32_t* b, std::size_t n,
                    const std::vector<std::size_t>& kept_in, int threads);

  int width_ = 0;
  std::vector<std::uint32_t> first_, second_;
  std::vector<double> values_;
  std::vector<std::uint8_t> in_contact_;
  std::vector<std::uint32_t> bucket_start_, bucket_items_, live_, row_start_;  // scratch of carry()
  std::vector<double> spare_values_;
  std::vector<std::uint8_t> spare_flags_;
};

// A lab-fixed structured grid beside the particles (the gas grid of SPEC §5).
struct GridSpec {
  Vec3 origin = Vec3::Zero();
  Vec3 spacing = Vec3::Ones();
  std::array<int, 3> cells{1, 1, 1};
  int dimensions = 3;  // 2: an (x, z) grid, one cell in y
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(cells[2]);
  }
  // Cell (i, j, k) is entry i + nx (j + ny k): x fastest.
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(cells[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
  }
  Vec3 centre(int i, int j, int k) const {
    return origin + Vec3((i + 0.5) * spacing.x(), (j + 0.5) * spacing.y(), (k + 0.5) * spacing.z());
  }
  double cell_volume() const { return spacing.x() * spacing.y() * spacing.z(); }
  Vec3 extent() const { return Vec3(cells[0] * spacing.x(), cells[1] * spacing.y(), cells[2] * spacing.z()); }
};

class GridFields {
 public:
  explicit GridFields(const GridSpec& spec) : spec_(spec) {}
  const GridSpec& spec() const { return spec_; }
  // Adds (or returns the existing) field with `components` values per cell.
  int add(const std::string& name, int components = 1);
  int find(const std::string& name) const;  // -1 when absent
  // Cell (i, j, k) of a field with c components is data[(i + nx (j + ny k)) c + component]:
  // x fastest, as a C array [nz][ny][nx][c] (what the HDF5 writer stores).
  double* data(int field) { return fields_[static_cast<std::size_t>(field)].data.data(); }
  const double* data(int field) const { return fields_[static_cast<std::size_t>(field)].data.data(); }
  int components(int field) const { return fields_[static_cast<std::size_t>(field)].components; }
  std::vector<std::string> names() const;

 private:
  struct Field {
    std::string name;
    int components;
    std::vector<double> data;
  };
  GridSpec spec_;
  std::vector<Field> fields_;
};

// A plane wall: particles touch it from the side its normal points to.
struct Wall {
  std::string name;  // e.g. "z_lo"; contact laws take per-wall parameters by name
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();   // unit, pointing into the domain
  Vec3 velocity = Vec3::Zero();  // enters the contact force
  // Where the wall stands at rest and how far it can move from there either
  // way (a vibrating box: (0, 0, A)), for components that must cover its
  // whole travel (a gas grid); set by the boundary component at setup.
  Vec3 rest = Vec3::Zero();
  Vec3 travel = Vec3::Zero();
};

// The six faces of an axis-aligned box [lo, hi], named x_lo, x_hi, y_lo, ...
std::vector<Wall> box_walls(const Vec3& lo, const Vec3& hi);

struct State {
  SpeciesTable species;
  ParticleArrays particles;
  // Candidate pairs for contacts (enabled by a contact law) and the walls.
  NeighborList neighbors;
  std::vector<Wall> walls;
  // Per particle and wall, `wall_history_width` doubles: [i][wall][k] in
  // array order (read in order by the wall loop), and per particle a bit per
  // wall in contact, so that the history of the many particle-wall pairs not
  // in contact is never read (4 MB a step for the reference bed); a reorder
  // moves only the rows of particles in contact.
  std::vector<double> wall_history;
  std::vector<std::uint64_t> wall_contacts;
  int wall_history_width = 0;
  // Per-species acceleration terms (gravity, frame accelerations): zeroed by
  // the core at the start of pre_force, added to by force modifiers, applied
  // by the integrator in its own pass (no extra pass over the particles).
  std::vector<Vec3> species_acceleration;
  ContactHistory contact_history;
  std::optional<GridFields> grid;
  // The gas coupling (granflow/gas.hpp): unused without a gas solver.
  GasCoupling gas;
  // The scene's gravitational acceleration, set by a gravity component at
  // setup (the gas feels it too); zero without one.
  Vec3 gravity = Vec3::Zero();
  std::int64_t next_id = 0;
  // Scalar time series published by analysis components for the writers.
  Diagnostics diagnostics;

  // Reorders the particles (entry k becomes old entry order[k]) and everything
  // indexed by particle position: wall history rows and contact bits, and the
  // contact history's pairs.
  void reorder(const std::vector<std::uint32_t>& order, int threads = 1);

  // Appends one particle; masses from the species' densities and the radius.
  std::size_t add_particle(int species, double radius, const Vec3& position, const Vec3& velocity = Vec3::Zero(),
                           const Vec3& angular_velocity = Vec3::Zero());

 private:
  std::vector<double> spare_wall_history_;  // reorder's scratch for the rows it moves (kept: no allocation)
};

// The same arrays as plain doubles (three per particle for the vectors), for
// an integrator's particle loop to take by value: GCC 12 vectorises an `omp
// simd` loop over such a struct's pointers, not over Vec3s (each access split
// into a 2-wide and a scalar one) nor through a lambda's captures (which a
// store might alias, so they are reloaded per particle).
struct IntegrationArrays {
  double *x, *v, *w;
  const double *f, *t, *acc, *fg;  // acc: three per species; fg: null without gas
  const double *m, *mg, *I;
  const std::int32_t* s;
};

// The arrays an integrator pass reads and writes, fetched once per call:
// acceleration of particle i is
//     f[i] / m[i] + fg[i] / mg[i] + acc[s[i]]
// (contact and other forces on the collisional mass, the gas force on the gas
// mass, SPEC §6; the per-species terms such as gravity). fg is null in a
// scene without gas: the pass then reads nothing more than before.
struct IntegrationView {
  explicit IntegrationView(State& st)
      : n(st.particles.size()),
        x(st.particles.position()),
        v(st.particles.velocity()),
        w(st.particles.angular_velocity()),
        f(st.particles.force()),
        t(st.particles.torque()),
        m(st.particles.mass_collision()),
        I(st.particles.inertia()),
        s(st.particles.species()),
        acc(st.species_acceleration.data()),
        fg(st.gas.force.size() == st.particles.size() && n > 0 ? st.gas.force.data() : nullptr),
        mg(st.particles.mass_gas()) {}
  IntegrationArrays arrays() const {
    static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as packed doubles");
    auto out = [](Vec3* p) { return reinterpret_cast<double*>(p); };
    auto in = [](const Vec3* p) { return reinterpret_cast<const double*>(p); };
    return {out(x), out(v), out(w), in(f), in(t), in(acc), in(fg), m, mg, I, s};
  }
  Vec3 acceleration(std::size_t i) const {
    Vec3 a = f[i] / m[i] + acc[s[i]];
    if (fg) a += fg[i] / mg[i];
    return a;
  }
  std::size_t n;
  Vec3 *x, *v, *w;
  const Vec3 *f, *t;
  const double *m, *I;
  const std::int32_t* s;
  const Vec3* acc;
  const Vec3* fg;
  const double* mg;
};

}  // namespace granflow
