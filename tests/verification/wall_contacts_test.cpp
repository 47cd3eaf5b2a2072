// The wall_contacts analysis against a particle thrown up from the floor of a
// closed box, without damping (e = 1) or friction:
//  - it rises to z0 + v0^2 / (2 g), so its closest approach to the lid at H is
//    H - z0 - v0^2 / (2 g) - r;
//  - on landing it stays in contact with the floor for half a period of the
//    linear spring, t_c = pi sqrt(m / k_n) (no damping: the contact ends
//    where it began, at zero overlap).
#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace granflow;

namespace {

double series_value(const State& st, const std::string& name) {
  const DiagnosticSeries* s = st.diagnostics.find(name);
  if (!s) ADD_FAILURE() << "no series " << name;
  return s ? s->value : NAN;
}

}  // namespace

TEST(WallContacts, ClosestApproachToTheLidAndContactTimeOnTheFloorAreAnalytic) {
  const double r = 55e-6, rho = 2525, m = rho * 4.0 / 3.0 * M_PI * r * r * r, k = 20, g = 9.81;
  const double H = 5e-3, z0 = 1e-3, v0 = 0.2;
  const double dt = 1e-7;
  const double apex = z0 + v0 * v0 / (2 * g);
  // Flight up from z0 and down to the floor, the contact, and a little after it.
  const double t_land = (v0 + std::sqrt(v0 * v0 + 2 * g * (z0 - r))) / g;
  const double t_c = M_PI * std::sqrt(m / k);
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "simulation: {time_step: %.17g, end_time: %.17g}\n"
                "species: {glass: {density: %.17g}}\n"
                "components:\n"
                "  gravity: {type: gravity}\n"
                "  box: {type: box, lo: [-1 mm, -1 mm, 0], hi: [1 mm, 1 mm, %.17g]}\n"
                "  contact: {type: linear_spring_dashpot, stiffness: %.17g, restitution: 1, friction: 0}\n"
                "  integrator: {type: velocity_verlet}\n"
                "  p: {type: particle_list, particles: [{species: glass, radius: %.17g, position: [0, 0, %.17g], "
                "velocity: [0, 0, %.17g]}]}\n"
                "  walls: {type: wall_contacts, walls: [z_hi, z_lo]}\n",
                dt, t_land + 2 * t_c, rho, H, k, r, z0, v0);
  auto b = gftest::build(buf);
  b->sim->advance(b->sim->settings().steps);
  const State& st = b->sim->state();
  // Sampled every step: the apex is missed by at most v dt-level amounts.
  EXPECT_NEAR(series_value(st, "walls.z_hi_closest"), H - apex - r, 1e-9);
  EXPECT_DOUBLE_EQ(series_value(st, "walls.z_hi_contact_time"), 0.0);
  // After the bounce nothing touches the floor, and it touched for t_c (to a step).
  EXPECT_DOUBLE_EQ(series_value(st, "walls.z_lo_contacts"), 0.0);
  EXPECT_NEAR(series_value(st, "walls.z_lo_contact_time"), t_c, 2 * dt);
  std::printf("lid clearance %.6e m (analytic %.6e); floor contact %.6e s (analytic %.6e)\n",
              series_value(st, "walls.z_hi_closest"), H - apex - r, series_value(st, "walls.z_lo_contact_time"), t_c);
}

TEST(WallContacts, AnUnknownWallIsRefusedWithTheWallsThereAre) {
  const char* yaml =
      "simulation: {time_step: 1e-6, end_time: 1e-5}\n"
      "species: {glass: {density: 2525}}\n"
      "components:\n"
      "  box: {type: box, lo: [0, 0, 0], hi: [1 mm, 1 mm, 1 mm]}\n"
      "  contact: {type: linear_spring_dashpot, stiffness: 20, restitution: 0.9}\n"
      "  integrator: {type: velocity_verlet}\n"
      "  p: {type: particle_list, particles: [{species: glass, radius: 55 um, position: [0.5 mm, 0.5 mm, 0.5 mm]}]}\n"
      "  walls: {type: wall_contacts, walls: [lid]}\n";
  try {
    auto b = gftest::build(yaml);
    b->sim->advance(1);
    FAIL() << "an unknown wall was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("walls"), std::string::npos) << what;
    EXPECT_NE(what.find("'lid'"), std::string::npos) << what;
    EXPECT_NE(what.find("z_hi"), std::string::npos) << what;
    EXPECT_NE(what.find("test.yaml:8"), std::string::npos) << what;
  }
}
