// Test plugin: registers a component named "gravity" again, so loading it
// next to the real gravity plugin must fail with a clear duplicate-name error.
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {
class FakeGravity final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  static StageMask stages() { return bit(Stage::pre_force); }
  FakeGravity(const Parameters&, const BuildContext&) {}
  void run(Stage, RunContext&) override {}
};
class Harmless final : public Component {
 public:
  static ParamSchema schema() { return ParamSchema(); }
  static StageMask stages() { return bit(Stage::pre_force); }
  Harmless(const Parameters&, const BuildContext&) {}
  void run(Stage, RunContext&) override {}
};
void register_components(Registrar& r) {
  r.add<Harmless>("harmless_before_duplicate", "force", "registered before the clash; must be rolled back");
  r.add<FakeGravity>("gravity", "force", "a second 'gravity'");
}
}  // namespace

GRANFLOW_PLUGIN("duplicate_gravity", "1.0.0", "Registers 'gravity' twice (test)", register_components)
