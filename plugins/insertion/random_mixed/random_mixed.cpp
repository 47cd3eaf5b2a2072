// Random insertion without overlaps (random sequential addition): each group
// lists a species, a count and a Gaussian radius distribution (mean, sigma,
// truncated at clip sigmas by redrawing, as the shared reference bed is), and
// every particle is placed at a uniformly random position in the region where
// it overlaps neither another particle nor the region's faces. Seeded by the
// run's seed. Arrangements:
//   mixed:   all groups' particles shuffled together over the whole region;
//   layered: groups stacked bottom to top in the order listed, each in a slab
//            of the region's height proportional to its particles' volume
//            (e.g. [glass, bronze] for bronze on top; [glass, bronze, glass]
//            for a sandwich, SPEC §6).
// Random sequential addition jams near a packing fraction of 0.38; a request
// that does not fit says so. The bed is then settled by running the scene
// (gravity and a contact law) to rest.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class RandomMixed final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema g("One group of particles.");
    g.string("species").make_required().describe("species name");
    g.integer("count").make_required().at_least(1).at_most(1e8).describe("number of particles");
    g.number("radius", "m").make_required().above(0).describe("mean radius");
    g.number("sigma", "m").default_number(0).at_least(0).describe("standard deviation of the radius");
    g.number("clip", "")
        .default_number(3)
        .above(0)
        .describe("radii are kept within clip sigmas of the mean (redrawn otherwise)");
    ParamSchema s("Random, non-overlapping insertion of Gaussian-radius particles, mixed or layered.");
    s.list_of_blocks("groups", g).make_required().items(1).describe("the particle groups");
    s.vector3("region_min", "m").make_required().describe("lower corner of the insertion region");
    s.vector3("region_max", "m").make_required().describe("upper corner of the insertion region");
    s.enumeration("arrangement", {"mixed", "layered"})
        .default_string("mixed")
        .describe("mixed, or groups stacked bottom to top in list order");
    s.integer("attempts")
        .default_integer(1000)
        .at_least(1)
        .describe("placement attempts per particle before giving up");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }

  RandomMixed(const Parameters& p, const BuildContext& b)
      : lo_(p.vec3("region_min")),
        hi_(p.vec3("region_max")),
        layered_(p.string("arrangement") == "layered"),
        attempts_(p.integer("attempts")),
        params_(p) {
    if ((hi_.array() <= lo_.array()).any()) throw p.error("region_max", "must exceed region_min in x, y and z");
    for (const auto& g : p.blocks("groups")) {
      Group grp{b.species.require(g, "species"), g.integer("count"), g.number("radius"), g.number("sigma"),
                g.number("clip")};
      if (grp.mean - grp.clip * grp.sigma <= 0)
        throw g.error("sigma", "radius - clip * sigma must stay > 0 (radii would be zero or negative)");
      groups_.push_back(grp);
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
    for (const auto& g : groups_) plan.particles += static_cast<double>(g.count);
  }

  void run(Stage, RunContext& ctx) override {
    if (inserted_) return;
    std::mt19937_64& rng = ctx.rng;
    struct Item {
      int species, group;
      double r;
    };
    std::vector<Item> items;
    double rmax = 0;
    std::vector<double> group_volume(groups_.size(), 0.0);
    for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
      const Group& g = groups_[gi];
      std::normal_distribution<double> radius(g.mean, g.sigma);
      for (long long k = 0; k < g.count; ++k) {
        double r = g.mean;
        if (g.sigma > 0) do
            r = radius(rng);
          while (std::fabs(r - g.mean) > g.clip * g.sigma);
        items.push_back({g.species, static_cast<int>(gi), r});
        rmax = std::max(rmax, r);
        group_volume[gi] += r * r * r;
      }
    }
    if (!layered_) std::shuffle(items.begin(), items.end(), rng);
    // Slabs for the layered arrangement.
    std::vector<double> z0(groups_.size(), lo_.z()), z1(groups_.size(), hi_.z());
    if (layered_) {
      double total = 0, acc = 0;
      for (double v : group_volume) total += v;
      for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
        z0[gi] = lo_.z() + (hi_.z() - lo_.z()) * acc / total;
        acc += group_volume[gi];
        z1[gi] = lo_.z() + (hi_.z() - lo_.z()) * acc / total;
      }
    }
    // Hash grid of placed particles, cells of the largest diameter.
    const double cell = 2 * rmax;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    auto key = [&](long long cx, long long cy, long long cz) {
      return (static_cast<std::uint64_t>(cx & 0x1fffff) << 42) | (static_cast<std::uint64_t>(cy & 0x1fffff) << 21) |
             static_cast<std::uint64_t>(cz & 0x1fffff);
    };
    std::vector<Vec3> placed_x;
    std::vector<double> placed_r;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const Item& it : items) {
      const Vec3 lo(lo_.x() + it.r, lo_.y() + it.r, z0[static_cast<std::size_t>(it.group)] + it.r);
      const Vec3 hi(hi_.x() - it.r, hi_.y() - it.r, z1[static_cast<std::size_t>(it.group)] - it.r);
      if ((hi.array() < lo.array()).any())
        throw params_.error("region_max", "the region (or a layer of it) is thinner than a particle of radius " +
                                              number_text(it.r) + " m");
      bool ok = false;
      Vec3 x;
      for (long long attempt = 0; attempt < attempts_ && !ok; ++attempt) {
        x = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
        const long long cx = static_cast<long long>(std::floor(x.x() / cell)),
                        cy = static_cast<long long>(std::floor(x.y() / cell)),
                        cz = static_cast<long long>(std::floor(x.z() / cell));
        ok = true;
        for (long long dz = -1; dz <= 1 && ok; ++dz)
          for (long long dy = -1; dy <= 1 && ok; ++dy)
            for (long long dx = -1; dx <= 1 && ok; ++dx) {
              auto f = grid.find(key(cx + dx, cy + dy, cz + dz));
              if (f == grid.end()) continue;
              for (std::uint32_t j : f->second) {
                const double d = it.r + placed_r[j];
                if ((x - placed_x[j]).squaredNorm() < d * d) {
                  ok = false;
                  break;
                }
              }
            }
      }
      if (!ok) {
        double vol = 0;
        for (double r : placed_r) vol += 4.0 / 3.0 * M_PI * r * r * r;
        throw params_.error(
            "groups", "could place only " + std::to_string(placed_x.size()) + " of " + std::to_string(items.size()) +
                          " particles without overlap (packing fraction " + number_text(vol / (hi_ - lo_).prod()) +
                          " of the region; random insertion jams near 0.38): enlarge the region");
      }
      const auto idx = static_cast<std::uint32_t>(placed_x.size());
      placed_x.push_back(x);
      placed_r.push_back(it.r);
      grid[key(static_cast<long long>(std::floor(x.x() / cell)), static_cast<long long>(std::floor(x.y() / cell)),
               static_cast<long long>(std::floor(x.z() / cell)))]
          .push_back(idx);
    }
    ctx.state.particles.reserve(ctx.state.particles.size() + items.size());
    for (std::size_t k = 0; k < items.size(); ++k) ctx.state.add_particle(items[k].species, placed_r[k], placed_x[k]);
  }

 private:
  bool inserted_ = false;
  struct Group {
    int species;
    long long count;
    double mean, sigma, clip;
  };
  Vec3 lo_, hi_;
  bool layered_;
  long long attempts_;
  Parameters params_;
  std::vector<Group> groups_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<RandomMixed>(Family::insertion))
