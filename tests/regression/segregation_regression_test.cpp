// The fast regression of the segregation mechanism (issue 14 item 6): the
// small bed of scenarios/paper/*_small.yaml (3,000 bronze and glass
// spheres in a box a tenth of the reference width, settled, then shaken at
// 55 Hz, Gamma = 11) for 0.4 s, in air and in vacuum. The reference is the
// paper's outcome (Zeilstra et al., PRE 77, 031309, 2008; SPEC §1): with
// the gas the bronze rises, in vacuum the bed stays mixed. A change that
// breaks the gas-particle coupling, the drag or the pressure under the bed
// fails the first; one that makes the shaking alone segregate fails the
// second.
//
// Measured on the landed code (docs/validation.md, "The fast regression"):
// in air, the Lacey index falls from 1.00 to 0.72-0.80 between 0.3 and
// 0.4 s with the bronze classified on top from about 0.17 s; in vacuum it
// stays 0.977-0.995 over the same time (0.943 at least over 1.5 s). The
// bounds below leave a wide margin for round-off, which changes the
// trajectories (not the outcome) between builds and thread counts. What
// this narrow box does not reproduce: the reference bed's picture (in the
// narrow box a second bronze layer gathers on the floor).
//
// About a minute (vacuum) and two (air) on one core; label "regression",
// left out of the sanitizer build.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  std::map<std::string, std::string> summary;     // segregation.txt
  double index = NAN, bronze = NAN, glass = NAN;  // averaged over t in [0.3, 0.4] s
};

Outcome run(const std::string& scene, const fs::path& dir) {
  const fs::path file = gftest::source_dir() / "scenarios/paper" / scene;
  auto r = gftest::run_cli("run '" + file.string() + "' --set simulation.end_time=0.4 --threads 1 --quiet --output out",
                           dir);
  EXPECT_EQ(r.status, 0) << r.err;
  Outcome o;
  std::ifstream s(dir / "out/segregation.txt");
  for (std::string line; std::getline(s, line);) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) o.summary[line.substr(0, eq)] = line.substr(eq + 3);
  }
  std::ifstream csv(dir / "out/series.csv");
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  auto column = [&](const std::string& n) {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == n) return k;
    ADD_FAILURE() << "no column " << n;
    return std::size_t{0};
  };
  const std::size_t ct = column("time"), ci = column("segregation.mixing_index"),
                    cb = column("segregation.mean_height_bronze"), cg = column("segregation.mean_height_glass");
  double si = 0, sb = 0, sg = 0;
  int n = 0;
  for (std::string line; std::getline(csv, line);) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    if (cells.size() <= std::max({ct, ci, cb, cg}) || std::stod(cells[ct]) < 0.3) continue;
    si += std::stod(cells[ci]), sb += std::stod(cells[cb]), sg += std::stod(cells[cg]), ++n;
  }
  EXPECT_GT(n, 50);  // (a sample every 0.001 s)
  o.index = si / n, o.bronze = sb / n, o.glass = sg / n;
  return o;
}

}  // namespace

TEST(SegregationRegression, InAirTheBronzeRises) {
  gftest::TempDir d;
  Outcome o = run("air_55Hz_G11_small.yaml", d.path());
  EXPECT_EQ(o.summary["outcome"], "top") << "index " << o.index;
  EXPECT_LT(o.index, 0.88);              // measured 0.76
  EXPECT_GT(o.bronze - o.glass, 0.015);  // measured 0.046 (of the bed height)
}

TEST(SegregationRegression, InVacuumTheBedStaysMixed) {
  gftest::TempDir d;
  Outcome o = run("vacuum_55Hz_G11_small.yaml", d.path());
  EXPECT_EQ(o.summary["outcome"], "mixed") << "index " << o.index;
  EXPECT_GT(o.index, 0.94);                        // measured 0.981
  EXPECT_LT(std::fabs(o.bronze - o.glass), 0.03);  // measured -0.009
}
