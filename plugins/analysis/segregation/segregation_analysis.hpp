// The arithmetic of the segregation analysis (segregation.cpp), on plain
// arrays, so that tests can feed it constructed beds with known answers.
// See segregation.cpp for the definitions, thresholds and sources.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace granflow::segregation {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where the heavy species is; the numbers are what the diagnostics channel carries.
enum class Position { mixed = 0, bottom = 1, middle = 2, top = 3 };
inline const char* position_name(Position p) {
  switch (p) {
    case Position::bottom:
      return "bottom";
    case Position::middle:
      return "middle";
    case Position::top:
      return "top";
    default:
      return "mixed";
  }
}

struct Options {
  int bins = 20;
  int heavy = 0;  // species index of the heavy species
  int species_count = 2;
  double edge_fraction = 0.01;  // bed bottom / top: this low / high fraction of particle bottoms / tops
  bool floor_given = false;     // bottom from a floor wall instead
  double floor = 0;             // [m]
  double area = 0;              // [m^2] horizontal cross-section, for volume fractions
  double mixed_index = 0.9;     // Lacey index at or above which the bed is "mixed"
};

struct Result {
  double bottom = kNaN, top = kNaN;                  // [m]
  std::vector<double> mean_height;                   // per species, relative to the bed, NaN when absent
  std::vector<std::vector<double>> volume_fraction;  // [species][bin]
  double thirds[3] = {kNaN, kNaN, kNaN};             // heavy share of the solids: bottom, middle, top third
  double heavy_share = kNaN;                         // heavy share of all solids (p)
  double mixing_index = kNaN;
  Position position = Position::mixed;
};

// Nearest-rank quantile q in [0, 1] of v (reordered).
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return kNaN;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

inline Result analyse(const double* z, const double* r, const std::int32_t* species, std::size_t n, const Options& o) {
  Result res;
  const auto S = static_cast<std::size_t>(o.species_count), B = static_cast<std::size_t>(o.bins);
  res.mean_height.assign(S, kNaN);
  res.volume_fraction.assign(S, std::vector<double>(B, 0.0));
  if (n == 0) return res;
  std::vector<double> edge(n);
  for (std::size_t i = 0; i < n; ++i) edge[i] = z[i] + r[i];
  res.top = quantile(edge, 1.0 - o.edge_fraction);
  if (o.floor_given) {
    res.bottom = o.floor;
  } else {
    for (std::size_t i = 0; i < n; ++i) edge[i] = z[i] - r[i];
    res.bottom = quantile(edge, o.edge_fraction);
  }
  const double height = res.top - res.bottom;
  if (!(height > 0)) return res;

  // Mean relative heights, and solids volume per species and bin (a
  // particle counts whole in the bin of its centre; outside the bed, in the
  // end bin).
  std::vector<double> sum(S, 0.0), count(S, 0.0);
  std::vector<double> vol(S * B, 0.0), bin_count(B, 0.0);
  std::vector<double> volume(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(species[i]);
    const double zeta = (z[i] - res.bottom) / height;
    sum[s] += zeta;
    count[s] += 1;
    volume[i] = 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    // (compared before the cast: the zeta of a particle at NaN, in a blown-up
    // run, counts in the lowest bin instead of being cast to an index)
    const double b = std::floor(zeta * o.bins);
    const auto k = b >= 1 ? static_cast<std::size_t>(std::min(b, static_cast<double>(B - 1))) : std::size_t{0};
    vol[s * B + k] += volume[i];
    bin_count[k] += 1;
  }
  for (std::size_t s = 0; s < S; ++s) res.mean_height[s] = count[s] > 0 ? sum[s] / count[s] : kNaN;
  const double bin_volume = o.area * height / o.bins;
  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t k = 0; k < B; ++k) res.volume_fraction[s][k] = bin_volume > 0 ? vol[s * B + k] / bin_volume : kNaN;

  // Lacey index over the height bins, the heavy species against the rest.
  const auto h = static_cast<std::size_t>(o.heavy);
  double total = 0, heavy = 0;
  std::vector<double> bin_total(B, 0.0);
  for (std::size_t k = 0; k < B; ++k) {
    for (std::size_t s = 0; s < S; ++s) bin_total[k] += vol[s * B + k];
    total += bin_total[k];
    heavy += vol[h * B + k];
  }
  const double p = heavy / total;
  res.heavy_share = p;
  double var = 0, occupied = 0;
  for (std::size_t k = 0; k < B; ++k) {
    if (bin_total[k] <= 0) continue;
    const double c = vol[h * B + k] / bin_total[k];
    var += bin_total[k] / total * (c - p) * (c - p);
    occupied += 1;
  }
  const double s0 = p * (1 - p), sr = s0 * occupied / static_cast<double>(n);
  if (s0 > 0 && s0 > sr) res.mixing_index = (s0 - var) / (s0 - sr);

  // Heavy share in the bottom, middle and top third of the solids (by
  // volume, the particles ordered by height).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return z[a] < z[b]; });
  double part_total[3] = {0, 0, 0}, part_heavy[3] = {0, 0, 0}, seen = 0;
  for (std::size_t i : order) {
    const double at = 3 * (seen + 0.5 * volume[i]) / total;  // (NaN for an infinite volume: the bottom third)
    const int third = at >= 2 ? 2 : at >= 1 ? 1 : 0;
    part_total[third] += volume[i];
    if (static_cast<std::size_t>(species[i]) == h) part_heavy[third] += volume[i];
    seen += volume[i];
  }
  for (int t = 0; t < 3; ++t) res.thirds[t] = part_total[t] > 0 ? part_heavy[t] / part_total[t] : kNaN;

  // Classification (thresholds in segregation.cpp's header).
  if (!(p > 0 && p < 1) || std::isnan(res.mixing_index) || res.mixing_index >= o.mixed_index) {
    res.position = Position::mixed;
  } else {
    const double b = res.thirds[0], m = res.thirds[1], t = res.thirds[2];
    if (m > b && m > t && b < p && t < p)
      res.position = Position::middle;
    else
      res.position = t >= b ? Position::top : Position::bottom;
  }
  return res;
}

// One analysed sample, for the final-state time.
struct Sample {
  double time;
  double index;
  Position position;
};

// The earliest sample time from which on every sample has the last sample's
// classification and an index within `band` of the last sample's index (NaN
// indices count as equal to each other); NaN for an empty history.
inline double final_state_time(const std::vector<Sample>& h, double band) {
  if (h.empty()) return kNaN;
  const Sample& last = h.back();
  auto same = [&](const Sample& s) {
    if (s.position != last.position) return false;
    if (std::isnan(s.index) || std::isnan(last.index)) return std::isnan(s.index) && std::isnan(last.index);
    return std::fabs(s.index - last.index) <= band;
  };
  std::size_t k = h.size() - 1;
  while (k > 0 && same(h[k - 1])) --k;
  return h[k].time;
}

}  // namespace granflow::segregation
