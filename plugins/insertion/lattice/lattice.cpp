// Inserts `count` particles of one species on a simple cubic lattice filling
// a box region, with a mean velocity plus a seeded uniform random spread in
// each component. The lattice spacing is the largest that fits the count; the
// insertion refuses a count whose spacing would be below one diameter
// (particles would overlap).
#include <cmath>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class Lattice final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Particles on a cubic lattice in a box region, with seeded random velocities.");
    s.string("species").make_required().describe("species name");
    s.integer("count").make_required().at_least(1).at_most(1e8).describe("number of particles");
    s.number("radius", "m").make_required().above(0).describe("particle radius");
    s.vector3("region_min", "m").make_required().describe("lower corner of the region (particle centres stay inside)");
    s.vector3("region_max", "m").make_required().describe("upper corner of the region");
    s.vector3("velocity", "m/s").default_vec3(Vec3::Zero()).describe("mean initial velocity");
    s.number("velocity_spread", "m/s")
        .default_number(0)
        .at_least(0)
        .describe("half-width of the uniform random velocity added to each component");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }

  Lattice(const Parameters& p, const BuildContext& b)
      : species_(b.species.require(p, "species")),
        count_(p.integer("count")),
        radius_(p.number("radius")),
        lo_(p.vec3("region_min")),
        hi_(p.vec3("region_max")),
        v_(p.vec3("velocity")),
        spread_(p.number("velocity_spread")) {
    const Vec3 size = hi_ - lo_;
    if ((size.array() <= 0).any()) throw p.error("region_max", "must exceed region_min in x, y and z");
    // Largest spacing a such that floor(Lx/a+1) floor(Ly/a+1) floor(Lz/a+1) >= count.
    double a = std::cbrt(size.prod() / static_cast<double>(count_));
    for (int iter = 0; iter < 200 && cells(a) < count_; ++iter) a *= 0.99;
    if (cells(a) < count_ || a < 2 * radius_)
      throw p.error("count", std::to_string(count_) + " particles of radius " + number_text(radius_) +
                                 " m do not fit in the region without overlapping (lattice spacing would be " +
                                 number_text(a) + " m, needs >= " + number_text(2 * radius_) + " m)");
    spacing_ = a;
  }

  // Checkpoints: a restarted run takes its particles from the checkpoint,
  // so this component records that it has inserted and does not again.
  void save(CheckpointWriter& w) override { w.put("inserted", true); }
  void load(const CheckpointReader& r) override {
    r.require_set("inserted", "every checkpoint is taken after setup inserted the particles");
    inserted_ = true;
  }
  void plan(ResourcePlan& plan, const RunSettings&) const override { plan.particles += static_cast<double>(count_); }

  void run(Stage, RunContext& ctx) override {
    if (inserted_) return;
    std::uniform_real_distribution<double> u(-spread_, spread_);
    const Vec3 size = hi_ - lo_;
    const long long nx = static_cast<long long>(std::floor(size.x() / spacing_)) + 1;
    const long long ny = static_cast<long long>(std::floor(size.y() / spacing_)) + 1;
    ctx.state.particles.reserve(ctx.state.particles.size() + static_cast<std::size_t>(count_));
    for (long long k = 0; k < count_; ++k) {
      const long long ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
      Vec3 x = lo_ + spacing_ * Vec3(static_cast<double>(ix), static_cast<double>(iy), static_cast<double>(iz));
      Vec3 v = v_ + Vec3(u(ctx.rng), u(ctx.rng), u(ctx.rng));
      ctx.state.add_particle(species_, radius_, x, v);
    }
  }

 private:
  bool inserted_ = false;
  long long cells(double a) const {
    const Vec3 size = hi_ - lo_;
    long long n = 1;
    for (int d = 0; d < 3; ++d) n *= static_cast<long long>(std::floor(size[d] / a)) + 1;
    return n;
  }
  int species_;
  long long count_;
  double radius_;
  Vec3 lo_, hi_, v_;
  double spread_, spacing_ = 0;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Lattice>(Family::insertion))
