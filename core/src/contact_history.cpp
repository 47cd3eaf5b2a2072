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

void ContactHistory::renumber(const std::vector<std::uint32_t>& old_to_new) {
  for (std::size_t k = 0; k < first_.size(); ++k) {
    first_[k] = old_to_new[first_[k]];
    second_[k] = old_to_new[second_[k]];
  }
}

std::size_t ContactHistory::carry(const std::uint32_t* a, const std::uint32_t* b, std::size_t n, std::size_t particles,
                                  int threads) {
  const auto w = static_cast<std::size_t>(width_);
  // The usual case: the new list grouped by its first particle, the second
  // ascending within (the neighbour list's order). Then each held contact
  // finds its new slot by a binary search in its first particle's row: no
  // buckets, and the held slots (not all new pairs) are visited, in parallel
  // (each new slot is written by at most one old one).
  bool grouped = true;
  for (std::size_t k = 1; k < n && grouped; ++k) grouped = a[k - 1] < a[k] || (a[k - 1] == a[k] && b[k - 1] < b[k]);
  for (std::size_t k = 0; k < n && grouped; ++k) grouped = a[k] < b[k] && a[k] < particles;
  if (grouped) {
    row_start_.assign(particles + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++row_start_[a[k] + 1];
    for (std::size_t p = 1; p < row_start_.size(); ++p) row_start_[p] += row_start_[p - 1];
    std::vector<double>& values = spare_values_;
    std::vector<std::uint8_t>& flags = spare_flags_;
    values.assign(n * w, 0.0);
    flags.assign(n, 0);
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
    return adopt(a, b, n, kept_in);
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
  return adopt(a, b, n, kept_in);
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
                                  const std::vector<std::size_t>& kept_in) {
  first_.assign(a, a + n);
  second_.assign(b, b + n);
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
