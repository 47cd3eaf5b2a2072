// The diagnostics channel (analysis components publish, writers read) and
// the provenance a run carries for its outputs.
#include <cmath>
#include <regex>

#include <gtest/gtest.h>

#include "granflow/diagnostics.hpp"
#include "granflow/version.hpp"
#include "test_support.hpp"

using namespace granflow;

TEST(Diagnostics, SeriesKeepDeclarationOrderAndTheirLatestValue) {
  Diagnostics d;
  auto a = d.declare("seg", "mixing_index", "", "Lacey index");
  auto b = d.declare("bed", "height", "m");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.series()[0].name(), "seg.mixing_index");
  EXPECT_EQ(d.series()[1].name(), "bed.height");
  EXPECT_TRUE(std::isnan(d.series()[0].value)) << "no value before the first publish";
  d.publish(a, 0.5, 0.25);
  d.publish(a, 1.0, 0.75);
  d.publish(b, 1.0, 6.5e-3);
  EXPECT_EQ(d.find("seg.mixing_index")->value, 0.75);
  EXPECT_EQ(d.find("seg.mixing_index")->time, 1.0);
  EXPECT_EQ(d.find("seg.mixing_index")->count, 2);
  EXPECT_EQ(d.find("bed.height")->unit, "m");
  EXPECT_EQ(d.find("nothing"), nullptr);
}

TEST(Diagnostics, ProgrammingErrorsAreCaughtAtDeclaration) {
  Diagnostics d;
  d.declare("seg", "m", "");
  EXPECT_THROW(d.declare("seg", "m", ""), std::logic_error);          // twice
  EXPECT_THROW(d.declare("seg", "bad name", ""), std::logic_error);   // not a plain name
  EXPECT_THROW(d.declare("seg", "x", "furlongs"), std::logic_error);  // not a unit
  EXPECT_THROW(d.publish(7, 0, 0), std::logic_error);
  d.declare("seg2", "m", "kg/m^3");  // same quantity, other publisher: fine
  d.close_declarations();
  try {
    d.declare("late", "x", "");
    FAIL() << "a declaration after setup must be refused";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("declare it at setup"), std::string::npos) << e.what();
  }
}

TEST(Diagnostics, VectorSeriesHaveAFixedLengthAndShareTheNames) {
  Diagnostics d;
  d.declare("seg", "mixing_index", "");
  auto v = d.declare_vector("seg", "profile_bronze", "", 3, "volume fraction per bin", {1.0 / 6, 0.5, 5.0 / 6});
  ASSERT_EQ(d.vectors().size(), 1u);
  EXPECT_EQ(d.size(), 1u) << "vectors are not scalar series (the CSV writer sees scalars only)";
  EXPECT_EQ(d.vectors()[0].name(), "seg.profile_bronze");
  EXPECT_EQ(d.vectors()[0].values.size(), 3u);
  EXPECT_TRUE(std::isnan(d.vectors()[0].values[1]));
  d.publish_vector(v, 0.5, {0.1, 0.2, 0.3});
  EXPECT_EQ(d.vectors()[0].values, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(d.vectors()[0].count, 1);
  EXPECT_THROW(d.publish_vector(v, 0.5, {0.1}), std::logic_error);                 // wrong length
  EXPECT_THROW(d.declare_vector("seg", "mixing_index", "", 2), std::logic_error);  // name of a scalar
  EXPECT_THROW(d.declare("seg", "profile_bronze", ""), std::logic_error);          // name of a vector
  EXPECT_THROW(d.declare_vector("seg", "empty", "", 0), std::logic_error);
  EXPECT_THROW(d.declare_vector("seg", "c", "", 2, "", {1.0}), std::logic_error);  // coordinates
}

// The watchdog publishes its kinetic energy; scalar_series writes it as a
// column without knowing the watchdog: the channel is what joins them.
TEST(Diagnostics, PublishedSeriesLandInTheCsvSeries) {
  gftest::TempDir d;
  auto b = gftest::build("simulation: {time_step: 1e-3 s, end_time: 0.01 s, output: '" + (d.path() / "out").string() +
                         "'}\n"
                         "species: {glass: {density: 2525 kg/m^3}}\n"
                         "components:\n"
                         "  p: {type: particle_list, particles: [{species: glass, radius: 1 mm, position: [0, 0, 0], "
                         "velocity: [2 m/s, 0, 0]}]}\n"
                         "  integrator: {type: velocity_verlet}\n"
                         "  dog: {type: watchdog, every: 5}\n"
                         "  series: {type: scalar_series, every: 5}\n");
  b->sim->run();
  const std::string csv = gftest::read_file(d.path() / "out/series.csv");
  std::istringstream lines(csv);
  std::string header, row0, row1;
  std::getline(lines, header);
  std::getline(lines, row0);
  std::getline(lines, row1);
  EXPECT_NE(header.find(",dog.kinetic_energy,dog.max_overlap"), std::string::npos) << header;
  // At t0 the watchdog has not run yet (it checks after steps): nan.
  EXPECT_NE(row0.find(",nan,nan"), std::string::npos) << row0;
  const double m = 2525 * 4.0 / 3.0 * M_PI * 1e-9, ek = 0.5 * m * 4.0;
  char want[64];
  std::snprintf(want, sizeof want, ",%.12g,0", ek);
  EXPECT_NE(row1.find(want), std::string::npos) << row1 << "\nwant " << want;
}

TEST(Provenance, TheRunKnowsItsSceneSeedPluginsBuildAndStart) {
  gftest::TempDir d;
  auto b = gftest::build("simulation: {time_step: 1e-3 s, end_time: 0.002 s, seed: 77, output: '" +
                         (d.path() / "out").string() +
                         "'}\n"
                         "species: {glass: {density: 2525 kg/m^3}}\n"
                         "components:\n  g: {type: gravity}\n  integrator: {type: symplectic_euler}\n");
  const RunInfo& info = b->sim->settings().run_info;
  EXPECT_EQ(info.seed, 77u);
  EXPECT_EQ(info.build_id, build_id());
  EXPECT_EQ(info.version, version_string());
  EXPECT_NE(info.scenario_text.find("symplectic_euler"), std::string::npos);
  EXPECT_TRUE(info.start_time.empty()) << "set when the run starts";
  ASSERT_EQ(info.plugins.size(), 2u);
  EXPECT_EQ(info.plugins[0].name, "gravity");
  EXPECT_EQ(info.plugins[0].version, "1.0.0");
  EXPECT_EQ(info.plugins[1].name, "symplectic_euler");
  b->sim->run();
  EXPECT_TRUE(std::regex_match(info.start_time, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << info.start_time;
  const std::string saved = gftest::read_file(d.path() / "out/scenario.resolved.yaml");
  EXPECT_NE(saved.find("seed 77, started " + info.start_time), std::string::npos) << saved;
  EXPECT_NE(saved.find("# plugins: gravity 1.0.0; symplectic_euler 1.0.0;"), std::string::npos) << saved;
}

TEST(Provenance, Iso8601Utc) {
  EXPECT_EQ(iso8601_utc(std::chrono::system_clock::time_point{} + std::chrono::seconds(86400 + 3661)),
            "1970-01-02T01:01:01Z");
}
