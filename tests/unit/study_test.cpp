// `granflow study`: a sweep of numerical settings, each point's error
// against point 0 (every --vary at its first value). Checked: the kinetic
// energy's error of an undamped oscillator falls as dt^2 (symplectic
// Euler's phase error); the
// mixing-index error is the RMS difference of the two runs' series, taken
// here directly from their files; point 0 compares as zero and is on the
// Pareto front; the markdown table and the SVG are written.
#include <cmath>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "test_support.hpp"

using gftest::run_cli;
using gftest::TempDir;
namespace fs = std::filesystem;

namespace {

// A glass particle resting on the floor's spring (k_n = 20 N/m, no
// damping), released 1 nm compressed, 0.14 nm beyond its equilibrium
// m g / k_n: it oscillates without leaving the floor (period 2 pi
// sqrt(m / k_n) = 5.9e-5 s), 34 periods. Sampled at one interval of time,
// so every step samples the same instants.
const char* kOscillator =
    "simulation: {time_step: 1e-7 s, end_time: 0.002 s}\n"
    "species: {glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  gravity: {type: gravity}\n"
    "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, 1 mm]}\n"
    "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0, 0, 54.999 um]}]}\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 1}\n"
    "  integrator: {type: symplectic_euler}\n"
    "  series: {type: scalar_series, interval: 3.2e-6 s}\n";

// A small bed, shaken and classified (200 particles, 4,000 steps).
const char* kShaken =
    "simulation: {time_step: 1e-6 s, end_time: 0.004 s}\n"
    "species: {bronze: {density: 8900 kg/m^3}, glass: {density: 2525 kg/m^3}}\n"
    "components:\n"
    "  gravity: {type: gravity}\n"
    "  box: {type: vibrating_box, hi: [1 mm, 0.65 mm, 6 mm], frequency: 55 Hz, gamma: 4}\n"
    "  bed:\n    type: random_mixed\n    region_min: [0, 0, 0]\n    region_max: [1 mm, 0.65 mm, 4 mm]\n"
    "    groups: [{species: bronze, count: 50, radius: 55 um}, {species: glass, count: 150, radius: 55 um}]\n"
    "  contact: {type: linear_spring_dashpot, stiffness: 20 N/m, restitution: 0.9, friction: 0.1}\n"
    "  integrator: {type: symplectic_euler}\n"
    "  watchdog: {type: watchdog}\n"
    "  series: {type: scalar_series, every: 100}\n"
    "  segregation: {type: segregation, every: 100, bins: 5}\n";

using Table = std::vector<std::map<std::string, std::string>>;
Table read_table(const fs::path& file) {
  const auto rows = gftest::csv_rows(file);
  Table t;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c) m[rows[0][c]] = rows[r][c];
    t.push_back(m);
  }
  return t;
}

std::vector<double> column(const fs::path& series, const std::string& name) {
  const Table t = read_table(series);
  std::vector<double> v;
  for (const auto& row : t) v.push_back(std::stod(row.at(name)));
  return v;
}

}  // namespace

// Symplectic Euler on an undamped spring: the phase error, and with it the
// kinetic energy's difference from a much finer step, grows as dt^2
// (measured: 3.25e-3 at 2e-7 s, 1.32e-2 at 4e-7 s, x4.05).
TEST(Study, TheEnergyErrorOfAnOscillatorFallsAsTheStepSquared) {
  TempDir d;
  std::ofstream(d.path() / "osc.yaml") << kOscillator;
  auto r = run_cli("study osc.yaml --output st --jobs 2 --vary simulation.time_step=0.25e-7,1e-7,2e-7,4e-7", d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const Table t = read_table(d.path() / "st/study.csv");
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].at("status"), "done");
  EXPECT_EQ(std::stod(t[0].at("energy_rms")), 0);
  const double e1 = std::stod(t[1].at("energy_rms")), e2 = std::stod(t[2].at("energy_rms")),
               e4 = std::stod(t[3].at("energy_rms"));
  EXPECT_GT(e1, 1e-5);
  EXPECT_GT(e2 / e1, 3.5);  // (the reference's own error, 1/16 of 1e-7 s's, is in e1)
  EXPECT_LT(e2 / e1, 5.0);
  EXPECT_GT(e4 / e2, 3.5);
  EXPECT_LT(e4 / e2, 4.5);
  EXPECT_GT(std::stod(t[1].at("wall_s")), 0);
  EXPECT_EQ(t[1].at("mixing_rms"), "");  // no classifier in the scene: nothing to compare
  EXPECT_TRUE(fs::exists(d.path() / "st/study.md"));
}

TEST(Study, TheMixingErrorIsTheRmsDifferenceOfTheSeries) {
  TempDir d;
  std::ofstream(d.path() / "shaken.yaml") << kShaken;
  auto r = run_cli("study shaken.yaml --output st --jobs 2 --vary components.contact.restitution=0.9,0.5", d.path());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const Table t = read_table(d.path() / "st/study.csv");
  ASSERT_EQ(t.size(), 2u);
  // The same step, so the two series have the same times: no interpolation.
  const auto a = column(d.path() / "st" / t[0].at("point") / "series.csv", "segregation.mixing_index");
  const auto b = column(d.path() / "st" / t[1].at("point") / "series.csv", "segregation.mixing_index");
  ASSERT_EQ(a.size(), b.size());
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::isfinite(a[k]) && std::isfinite(b[k])) sum += (a[k] - b[k]) * (a[k] - b[k]), ++n;
  ASSERT_GT(n, 10u);
  const double expected = std::sqrt(sum / static_cast<double>(n));
  EXPECT_GT(expected, 1e-4);  // e = 0.5 does change the bed
  EXPECT_NEAR(std::stod(t[1].at("mixing_rms")), expected, 1e-3 * expected);
  EXPECT_EQ(std::stod(t[0].at("mixing_rms")), 0);
  EXPECT_EQ(t[0].at("pareto"), "yes");
  EXPECT_EQ(t[0].at("same_outcome"), "yes");
  EXPECT_FALSE(t[1].at("height_rms_bronze").empty());
  EXPECT_GT(std::stod(t[1].at("max_overlap")), 0);
  EXPECT_TRUE(fs::exists(d.path() / "st/study.svg"));
  // The probe collision: a head-on glass pair with each point's law at
  // t_c/21 (t_c = 2.08e-5 s): within the first-order error docs/accuracy.md
  // measured at t_c/25 (worst 1.6e-2 at e = 0.6), and its error is
  // against the law's own restitution.
  const double p0 = std::stod(t[0].at("probe_e")), p1 = std::stod(t[1].at("probe_e"));
  EXPECT_NEAR(p0, 0.9, 0.01);
  EXPECT_NEAR(p1, 0.5, 0.03);
  EXPECT_NEAR(std::stod(t[1].at("probe_e_error")), p1 - 0.5, 1e-3);
  // Run again: nothing is rerun, the same table comes out.
  auto again =
      run_cli("study shaken.yaml --output st --jobs 2 --vary components.contact.restitution=0.9,0.5", d.path());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("2 already done"), std::string::npos) << again.out;
  EXPECT_EQ(read_table(d.path() / "st/study.csv")[1].at("mixing_rms"), t[1].at("mixing_rms"));
}

// A scene without a series has nothing to compare: the study says what it
// needs instead of failing on a missing file.
TEST(Study, ASceneWithoutASeriesIsToldWhatItNeeds) {
  TempDir d;
  std::string scene = kOscillator;
  scene.erase(scene.find("  series:"));
  std::ofstream(d.path() / "osc.yaml") << scene;
  auto r = run_cli("study osc.yaml --output st --jobs 2 --vary simulation.time_step=1e-7,2e-7", d.path());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("wrote no series.csv: a study compares time series, so the scene needs a scalar_series"),
            std::string::npos)
      << r.out << r.err;
}
