// Test plugin: registers a component named "gravity" again, so loading it
// next to the real gravity plugin must fail with a clear duplicate-name error.
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {
class FakeGravity final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("A test component (tests/unit/plugin_test.cpp)."); }
  static StageMask stages() { return bit(Stage::pre_force); }
  FakeGravity(const Parameters&, const BuildContext&) {}
  void run(Stage, RunContext&) override {}
};
class Harmless final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema("A test component (tests/unit/plugin_test.cpp)."); }
  static StageMask stages() { return bit(Stage::pre_force); }
  Harmless(const Parameters&, const BuildContext&) {}
  void run(Stage, RunContext&) override {}
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Harmless>("harmless_before_duplicate", Family::force);
                r.add<FakeGravity>("gravity", Family::force))
