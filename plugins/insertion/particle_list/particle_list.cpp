// Inserts particles given one by one in the scenario (position, velocity,
// radius, species): for verification scenes and small hand-made setups.
// Masses follow from the species' densities: m = rho (4/3) pi r^3.
#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class ParticleList final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema item("One particle.");
    item.string("species").make_required().describe("species name");
    item.number("radius", "m").make_required().above(0).describe("radius");
    item.vector3("position", "m").make_required().describe("centre position");
    item.vector3("velocity", "m/s").default_vec3(Vec3::Zero()).describe("initial velocity");
    item.vector3("angular_velocity", "rad/s").default_vec3(Vec3::Zero()).describe("initial angular velocity");
    ParamSchema s("Particles listed explicitly.");
    s.list_of_blocks("particles", item).make_required().items(1).describe("the particles to insert");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }

  ParticleList(const Parameters& p, const BuildContext& b) {
    for (const auto& item : p.blocks("particles")) {
      items_.push_back({b.species.require(item, "species"), item.number("radius"), item.vec3("position"),
                        item.vec3("velocity"), item.vec3("angular_velocity")});
    }
  }

  // Checkpoints: a restarted run takes its particles from the checkpoint,
  // so this component records that it has inserted and does not again.
  void save(CheckpointWriter& w) override { w.put("inserted", true); }
  void load(const CheckpointReader& r) override {
    r.require_set("inserted", "every checkpoint is taken after setup inserted the particles");
    inserted_ = true;
  }
  void plan(ResourcePlan& plan, const RunSettings&) const override {
    plan.particles += static_cast<double>(items_.size());
  }

  void run(Stage, RunContext& ctx) override {
    if (inserted_) return;
    ctx.state.particles.reserve(ctx.state.particles.size() + items_.size());
    for (const auto& it : items_) ctx.state.add_particle(it.species, it.radius, it.x, it.v, it.w);
  }

 private:
  bool inserted_ = false;
  struct Item {
    int species;
    double radius;
    Vec3 x, v, w;
  };
  std::vector<Item> items_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<ParticleList>(Family::insertion))
