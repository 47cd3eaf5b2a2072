// The shared contact loop (granflow/contact_loop.hpp) beyond what one law's
// tests show.
#include <filesystem>

#include <gtest/gtest.h>

#include "granflow/contact_loop.hpp"
#include "test_support.hpp"

using namespace granflow;

// A pair history wider than the spring the shared loop keeps (a law or a
// component that stores more per contact calls ContactHistory::set_width
// first, issue 13): the loop keeps its spring in the first kSpringWidth
// values of each row, so every force is the same double as with the
// spring alone, and the extra value is left as it was set.
TEST(ContactLoop, AWiderPairHistoryLeavesEveryForceAsItWas) {
  // (the golden case of several sticking and sliding contacts, with a skin
  // so thin that the list is rebuilt, and the history renumbered, often)
  std::string scene = gftest::read_file(std::filesystem::path(GRANFLOW_SOURCE_DIR) /
                                        "plugins/contact/linear_spring_dashpot/golden/cluster.yaml");
  const std::string at = "    friction: 0.3\n";
  ASSERT_NE(scene.find(at), std::string::npos);
  // A 20 nm skin, rebuilt as soon as a particle is out of it (max_out_of_skin
  // 0): many rebuilds in mid-contact.
  scene.replace(scene.find(at), at.size(), at + "    skin: 20 nm\n    max_out_of_skin: 0\n");
  const std::filesystem::path dir =
      std::filesystem::path(GRANFLOW_SOURCE_DIR) / "plugins/contact/linear_spring_dashpot/golden";
  auto plain = gftest::build(scene, dir);
  auto wide = gftest::build(scene, dir);
  wide->sim->state().contact_history.set_width(kSpringWidth + 1);
  auto& a = plain->sim->state();
  auto& b = wide->sim->state();
  ASSERT_EQ(b.contact_history.width(), kSpringWidth + 1);
  int stepped_in_contact = 0;
  for (int step = 0; step < 3000; ++step) {
    plain->sim->advance(1);
    wide->sim->advance(1);
    ASSERT_EQ(a.particles.size(), b.particles.size());
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
      ASSERT_EQ(a.particles.force()[i], b.particles.force()[i]) << "particle " << i << ", step " << step;
      ASSERT_EQ(a.particles.torque()[i], b.particles.torque()[i]) << "particle " << i << ", step " << step;
    }
    const std::uint8_t* touching = b.contact_history.in_contact();
    bool any = false;
    for (std::size_t k = 0; k < b.contact_history.size(); ++k) {
      any = any || touching[k];
      ASSERT_EQ(b.contact_history.data()[k * (kSpringWidth + 1) + kSpringWidth], 0.0) << "step " << step;
    }
    stepped_in_contact += any;
  }
  EXPECT_GT(stepped_in_contact, 500);    // (pairs were in contact, carrying a spring)
  EXPECT_GT(a.neighbors.builds(), 100);  // (and their history was carried over rebuilds)
}
