// Particle arrays (structure of arrays) carved from one pool.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace granflow {

using Vec3 = Eigen::Vector3d;

// Particle arrays, one contiguous array per field, all carved from one pool.
// Array starts are staggered by different multiples of 64 bytes modulo the
// 4 KiB page so the streams of a particle loop do not all map to the same L1
// cache sets (see shared/bench/README.md, point 1).
class ParticleArrays {
 public:
  ParticleArrays();
  ~ParticleArrays();
  ParticleArrays(const ParticleArrays&) = delete;
  ParticleArrays& operator=(const ParticleArrays&) = delete;

  std::size_t size() const { return n_; }
  std::size_t capacity() const { return capacity_; }
  void reserve(std::size_t n);
  void resize(std::size_t n);  // new entries are zeroed
  // Reorders every field: entry k becomes old entry order[k] (a permutation).
  void permute(const std::vector<std::uint32_t>& order, int threads = 1);

  // Typed whole-array access.
  Vec3* position() { return pos_; }
  Vec3* velocity() { return vel_; }
  Vec3* angular_velocity() { return omega_; }
  Vec3* force() { return force_; }
  Vec3* torque() { return torque_; }
  double* radius() { return radius_; }
  std::int32_t* species() { return species_; }
  std::int64_t* id() { return id_; }
  double* mass_gravity() { return m_grav_; }
  double* mass_collision() { return m_coll_; }
  double* mass_gas() { return m_gas_; }
  double* inertia() { return inertia_; }  // moment of inertia, from the collisional mass
  const Vec3* position() const { return pos_; }
  const Vec3* velocity() const { return vel_; }
  const Vec3* angular_velocity() const { return omega_; }
  const Vec3* force() const { return force_; }
  const Vec3* torque() const { return torque_; }
  const double* radius() const { return radius_; }
  const std::int32_t* species() const { return species_; }
  const std::int64_t* id() const { return id_; }
  const double* mass_gravity() const { return m_grav_; }
  const double* mass_collision() const { return m_coll_; }
  const double* mass_gas() const { return m_gas_; }
  const double* inertia() const { return inertia_; }

  // Byte offset of each array's start within a 4 KiB page (for the layout test).
  std::vector<std::size_t> page_offsets() const;

 private:
  struct Field {
    void** ptr;
    std::size_t elem;
  };
  std::vector<Field> fields();
  void reallocate(std::size_t capacity);

  std::size_t n_ = 0, capacity_ = 0;
  unsigned char* pool_ = nullptr;
  Vec3 *pos_ = nullptr, *vel_ = nullptr, *omega_ = nullptr, *force_ = nullptr, *torque_ = nullptr;
  double *radius_ = nullptr, *m_grav_ = nullptr, *m_coll_ = nullptr, *m_gas_ = nullptr, *inertia_ = nullptr;
  std::int32_t* species_ = nullptr;
  std::int64_t* id_ = nullptr;
};

}  // namespace granflow
