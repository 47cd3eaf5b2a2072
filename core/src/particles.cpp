// The particle arrays: one staggered pool of per-particle fields (granflow/particles.hpp).
#include "granflow/state.hpp"

#include "granflow/parallel.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace granflow {

ParticleArrays::ParticleArrays() = default;
ParticleArrays::~ParticleArrays() { std::free(pool_); }

std::vector<ParticleArrays::Field> ParticleArrays::fields() {
  return {{reinterpret_cast<void**>(&pos_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&vel_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&omega_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&force_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&torque_), sizeof(Vec3)},
          {reinterpret_cast<void**>(&radius_), sizeof(double)},
          {reinterpret_cast<void**>(&m_grav_), sizeof(double)},
          {reinterpret_cast<void**>(&m_coll_), sizeof(double)},
          {reinterpret_cast<void**>(&m_gas_), sizeof(double)},
          {reinterpret_cast<void**>(&inertia_), sizeof(double)},
          {reinterpret_cast<void**>(&species_), sizeof(std::int32_t)},
          {reinterpret_cast<void**>(&id_), sizeof(std::int64_t)}};
}

namespace {
constexpr std::size_t kLine = 64, kPage = 4096;
std::size_t round_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }
}  // namespace

void ParticleArrays::reallocate(std::size_t cap) {
  auto fs = fields();
  // Each array starts on a cache line, then is shifted so that array k begins
  // k cache lines further into the page than a page-aligned start would be.
  std::vector<std::size_t> offsets;
  std::size_t off = 0;
  for (std::size_t k = 0; k < fs.size(); ++k) {
    std::size_t want = (k * kLine * 5) % kPage;  // 5 lines apart: distinct L1 sets for 12 streams
    std::size_t cur = off % kPage;
    off += (want + kPage - cur) % kPage;
    offsets.push_back(off);
    off += round_up(fs[k].elem * std::max<std::size_t>(cap, 1), kLine);
  }
  auto* fresh = static_cast<unsigned char*>(std::aligned_alloc(kPage, round_up(off, kPage)));
  if (!fresh) throw std::bad_alloc();
  std::memset(fresh, 0, round_up(off, kPage));
  for (std::size_t k = 0; k < fs.size(); ++k) {
    void* dst = fresh + offsets[k];
    if (*fs[k].ptr && n_) std::memcpy(dst, *fs[k].ptr, fs[k].elem * n_);
    *fs[k].ptr = dst;
  }
  std::free(pool_);
  pool_ = fresh;
  capacity_ = cap;
}

void ParticleArrays::reserve(std::size_t n) {
  if (n > capacity_ || !pool_) reallocate(std::max(n, capacity_));
}

void ParticleArrays::resize(std::size_t n) {
  if (n > capacity_ || !pool_) reallocate(std::max(n, capacity_ + capacity_ / 2));
  if (n > n_) {
    for (auto& f : fields()) std::memset(static_cast<unsigned char*>(*f.ptr) + f.elem * n_, 0, f.elem * (n - n_));
  }
  n_ = n;
}

namespace {
// out[k] = in[order[k]] for elements of a fixed size (a typed copy, not one
// memcpy call per element: the reorder runs at every neighbour rebuild).
template <class T>
void gather(void* base, std::vector<unsigned char>& tmp, const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  tmp.resize(n * sizeof(T));
  auto* src = reinterpret_cast<T*>(tmp.data());
  auto* dst = static_cast<T*>(base);
  std::memcpy(src, dst, n * sizeof(T));
  for (std::size_t k = 0; k < n; ++k) dst[k] = src[order[k]];
}
struct Triple {  // the bytes of a Vec3
  double v[3];
};
}  // namespace

void ParticleArrays::permute(const std::vector<std::uint32_t>& order, int threads) {
  if (order.size() != n_) throw std::logic_error("permute: order has the wrong size");
  auto fs = fields();
  for (const auto& f : fs)
    if (f.elem != sizeof(Triple) && f.elem != sizeof(std::uint64_t) && f.elem != sizeof(std::int32_t))
      throw std::logic_error("permute: unexpected field size");
  // One field per block: the fields are independent.
  const int nb = n_ >= 4096 ? static_cast<int>(fs.size()) : 1;
  parallel_blocks(nb, threads, [&](int b) {
    std::vector<unsigned char> tmp;
    const std::size_t lo = nb == 1 ? 0 : static_cast<std::size_t>(b), hi = nb == 1 ? fs.size() : lo + 1;
    for (std::size_t k = lo; k < hi; ++k) {
      const auto& f = fs[k];
      if (f.elem == sizeof(Triple))
        gather<Triple>(*f.ptr, tmp, order);
      else if (f.elem == sizeof(std::uint64_t))
        gather<std::uint64_t>(*f.ptr, tmp, order);  // doubles, ids: bits
      else
        gather<std::int32_t>(*f.ptr, tmp, order);
    }
  });
}

std::vector<std::size_t> ParticleArrays::page_offsets() const {
  auto fs = const_cast<ParticleArrays*>(this)->fields();
  std::vector<std::size_t> r;
  r.reserve(fs.size());
  for (auto& f : fs) r.push_back(reinterpret_cast<std::uintptr_t>(*f.ptr) % kPage);
  return r;
}

}  // namespace granflow
