// The per-contact history and its carry over neighbour-list rebuilds and reorders (granflow/state.hpp).
#include "granflow/state.hpp"

#include "granflow/parallel.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace granflow {

void ContactHistory::set_width(int w) {
  if (w < 0) throw std::logic_error("history width must be >= 0");
  width_ = w;
  values_.assign(first_.size() * static_cast<std::size_t>(w), 0.0);
  in_contact_.assign(first_.size(), 0);
}

void ContactHistory::renumber(const std::vector<std::uint32_t>& old_to_new, int threads) {
  parallel_ranges(first_.size(), threads, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t k = lo; k < hi; ++k) {
      first_[k] = old_to_new[first_[k]];
      second_[k] = old_to_new[second_[k]];
    }
  });
}

std::size_t ContactHistory::carry(const std::uint32_t* a, const std::uint32_t* b, std::size_t n, std::size_t particles,
                                  int threads) {
  const auto w = static_cast<std::size_t>(width_);
  // The usual case: the new list grouped by its first particle, the second
  // ascending within (the neighbour list's order). Then each held contact
  // finds its new slot by a binary search in its first particle's row: no
  // buckets, and the held slots (not all new pairs) are visited, in parallel
  // (each new slot is written by at most one old one).
  // (Every pass over the new slots is in blocks of slots: with these passes
  // serial, the carry was a fifth of a shaken bed's rebuild time on 2
  // threads, docs/performance.md.)
  const int nbn = n >= 16384 ? threads : 1;
  std::vector<std::uint8_t> ordered(static_cast<std::size_t>(nbn), 0);
  parallel_blocks(nbn, threads, [&](int blk) {
    const auto [k0, k1] = block_range(n, nbn, blk);
    bool g = true;
    for (std::size_t k = std::max<std::size_t>(k0, 1); k < k1 && g; ++k)
      g = a[k - 1] < a[k] || (a[k - 1] == a[k] && b[k - 1] < b[k]);
    for (std::size_t k = k0; k < k1 && g; ++k) g = a[k] < b[k] && a[k] < particles;
    ordered[static_cast<std::size_t>(blk)] = g;
  });
  const bool grouped = std::all_of(ordered.begin(), ordered.end(), [](std::uint8_t g) { return g != 0; });
  if (grouped) {
    // row_start_[p]: the first slot whose a >= p (the slots are grouped by
    // a, ascending). Slot k sets the rows from the one after its
    // predecessor's to its own, so each row is set once.
    row_start_.resize(particles + 1);
    std::vector<double>& values = spare_values_;
    std::vector<std::uint8_t>& flags = spare_flags_;
    values.resize(n * w);
    flags.resize(n);
    parallel_blocks(nbn, threads, [&](int blk) {
      const auto [k0, k1] = block_range(n, nbn, blk);
      for (std::size_t k = k0; k < k1; ++k) {
        const std::size_t from = k == 0 ? 0 : a[k - 1] + std::size_t{1};
        for (std::size_t q = from; q <= a[k]; ++q) row_start_[q] = static_cast<std::uint32_t>(k);
      }
      if (k1 == n)
        for (std::size_t q = n == 0 ? 0 : a[n - 1] + std::size_t{1}; q <= particles; ++q)
          row_start_[q] = static_cast<std::uint32_t>(n);
      std::fill(values.begin() + static_cast<std::ptrdiff_t>(k0 * w),
                values.begin() + static_cast<std::ptrdiff_t>(k1 * w), 0.0);
      std::fill(flags.begin() + static_cast<std::ptrdiff_t>(k0), flags.begin() + static_cast<std::ptrdiff_t>(k1),
                std::uint8_t{0});
    });
    const std::size_t old_n = first_.size();
    const int nb = old_n >= 16384 ? threads : 1;
    std::vector<std::size_t> kept_in(static_cast<std::size_t>(nb), 0);
    parallel_blocks(nb, threads, [&](int blk) {
      const auto [k0, k1] = block_range(old_n, nb, blk);
      std::size_t kept = 0;
      for (std::size_t k = k0; k < k1; ++k) {
        if (!held(k)) continue;
        const std::uint32_t lo = std::min(first_[k], second_[k]), hi = std::max(first_[k], second_[k]);
        if (lo >= particles) continue;
        const std::uint32_t* row = b + row_start_[lo];
        const std::uint32_t* end = b + row_start_[lo + 1];
        const std::uint32_t* it = std::lower_bound(row, end, hi);
        if (it == end || *it != hi) continue;  // the pair is no longer a candidate
        const auto slot = static_cast<std::size_t>(it - b);
        std::copy_n(values_.data() + k * w, w, values.data() + slot * w);
        flags[slot] = in_contact_[k];
        ++kept;
      }
      kept_in[static_cast<std::size_t>(blk)] = kept;
    });
    return adopt(a, b, n, kept_in, threads);
  }
  // Any order: bucket the held slots by their smaller particle.
  std::vector<std::uint32_t>& live = live_;
  live.clear();
  std::size_t buckets = particles;
  for (std::size_t k = 0; k < first_.size(); ++k)
    if (held(k)) {
      live.push_back(static_cast<std::uint32_t>(k));
      buckets = std::max<std::size_t>(buckets, std::min(first_[k], second_[k]) + 1u);
    }
  bucket_start_.assign(buckets + 1, 0);
  for (std::uint32_t k : live) ++bucket_start_[std::min(first_[k], second_[k]) + 1];
  for (std::size_t p = 1; p < bucket_start_.size(); ++p) bucket_start_[p] += bucket_start_[p - 1];
  bucket_items_.resize(live.size());
  {
    std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
    for (std::uint32_t k : live) bucket_items_[fill[std::min(first_[k], second_[k])]++] = k;
  }
  // (fresh buffers reuse the capacity of the last rebuild's: no page faults)
  std::vector<double>& values = spare_values_;
  std::vector<std::uint8_t>& flags = spare_flags_;
  values.resize(n * w);
  flags.resize(n);
  const int nb = n >= 16384 ? threads : 1;
  std::vector<std::size_t> kept_in(static_cast<std::size_t>(nb), 0);
  parallel_blocks(nb, threads, [&](int blk) {
    const auto [k0, k1] = block_range(n, nb, blk);
    std::size_t kept = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      double* to = values.data() + k * w;
      std::fill_n(to, w, 0.0);
      flags[k] = 0;
      const std::uint32_t lo = std::min(a[k], b[k]), hi = std::max(a[k], b[k]);
      if (lo + 1u >= bucket_start_.size()) continue;
      for (std::uint32_t q = bucket_start_[lo]; q < bucket_start_[lo + 1]; ++q) {
        const std::uint32_t old = bucket_items_[q];
        if (std::max(first_[old], second_[old]) != hi) continue;
        std::copy_n(values_.data() + old * w, w, to);
        flags[k] = in_contact_[old];
        ++kept;
        break;
      }
    }
    kept_in[static_cast<std::size_t>(blk)] = kept;
  });
  return adopt(a, b, n, kept_in, threads);
}

// A slot holds a contact when its flag is set or its history is not zero.
bool ContactHistory::held(std::size_t k) const {
  if (in_contact_[k]) return true;
  const auto w = static_cast<std::size_t>(width_);
  for (std::size_t c = 0; c < w; ++c)
    if (values_[k * w + c] != 0) return true;
  return false;
}

// The new list and the values carry() put in the spare buffers become current.
std::size_t ContactHistory::adopt(const std::uint32_t* a, const std::uint32_t* b, std::size_t n,
                                  const std::vector<std::size_t>& kept_in, int threads) {
  first_.resize(n);
  second_.resize(n);
  parallel_copy(a, n, first_.data(), threads);
  parallel_copy(b, n, second_.data(), threads);
  values_.swap(spare_values_);
  in_contact_.swap(spare_flags_);
  std::size_t kept = 0;
  for (std::size_t c : kept_in) kept += c;
  return kept;
}

void ContactHistory::restore(int width, std::vector<std::uint32_t> first, std::vector<std::uint32_t> second,
                             std::vector<double> values, std::vector<std::uint8_t> in_contact) {
  const std::size_t n = first.size();
  if (width < 0 || second.size() != n || in_contact.size() != n || values.size() != n * static_cast<std::size_t>(width))
    throw std::logic_error("contact history restore: inconsistent array lengths");
  width_ = width;
  first_ = std::move(first);
  second_ = std::move(second);
  values_ = std::move(values);
  in_contact_ = std::move(in_contact);
}

}  // namespace granflow
