// Contact parameters per species pair and per wall, as every contact law
// takes them: the law's own values, overridden for listed species pairs
//     pairs: [{species: [bronze, glass], restitution: 0.4}, ...]
// and for listed walls
//     walls: [{walls: [y_lo, y_hi], friction: 0}, ...]
// `Input` is the law's raw parameter set; read(block, base) returns `base`
// with the block's given values applied; make(input) turns it into the
// coefficients the force loop uses.
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include <functional>
#include <string>
#include <vector>

#include "granflow/component.hpp"
#include "granflow/contact_loop.hpp"
#include "granflow/parameters.hpp"
#include "granflow/state.hpp"

namespace granflow {

// A contact law's parameters, declared once: each number a scene may set,
// with the member of the law's `Input` it fills, its unit, range, default
// and description. From this one declaration come the law's schema, the
// per-pair and per-wall overrides (the same parameters, all optional: unset
// ones are the law's own; overrides()) and the reading of any of those
// blocks into an Input (read()).
//     static const LawParameters<MaterialInput>& parameters() {
//       static const auto p = [] {
//         LawParameters<MaterialInput> d("Hertz-Mindlin contacts ...");
//         d.number("young_modulus", &MaterialInput::E, "Pa").make_required().above(0).describe("Young's modulus E");
//         ...
//         return d;
//       }();
//       return p;
//     }
template <class Input>
class LawParameters {
 public:
  explicit LawParameters(std::string doc) : schema_(std::move(doc)) {}

  ParamSpec& number(std::string name, double Input::*member, std::string unit = "") {
    members_.push_back({name, member});
    return schema_.number(std::move(name), std::move(unit));
  }

  // The law's own parameters.
  const ParamSchema& schema() const { return schema_; }
  // The component's schema: the law's parameters, the neighbour-list skin
  // every law takes (request_neighbors), then the `pairs` and `walls` lists
  // of overrides.
  ParamSchema component_schema() const;
  // What a `pairs` or `walls` entry may set: every parameter declared here.
  ParamSchema overrides() const {
    std::vector<std::string> names;
    for (const auto& m : members_) names.push_back(m.name);
    return schema_.optional_subset(names);
  }
  // `base` with the values `block` sets (or defaults, for the law's own block).
  Input read(const Parameters& block, Input base) const {
    for (const auto& m : members_)
      if (block.has(m.name)) base.*m.member = block.number(m.name);
    return base;
  }

 private:
  struct Member {
    std::string name;
    double Input::*member;
  };
  ParamSchema schema_;
  std::vector<Member> members_;
};

// Adds the `pairs` and `walls` lists to a law's schema; `overrides` declares
// the parameters a pair or wall may set (all optional).
inline void add_pair_and_wall_lists(ParamSchema& schema, const ParamSchema& overrides) {
  ParamSchema pair = overrides;
  pair.set_doc("Parameters that differ for one species pair; unset ones are the law's own.");
  pair.list("species", ParamType::String).make_required().items(2, 2).describe("the two species, e.g. [bronze, glass]");
  schema.list_of_blocks("pairs", pair).describe("per species pair parameters");
  ParamSchema wall = overrides;
  wall.set_doc("Parameters that differ for some walls; unset ones are the law's own.");
  wall.list("walls", ParamType::String).make_required().items(1).describe("wall names, e.g. [y_lo, y_hi]");
  schema.list_of_blocks("walls", wall).describe("per wall parameters (walls not listed use the law's own)");
}

template <class Input>
ParamSchema LawParameters<Input>::component_schema() const {
  ParamSchema s = schema_;
  s.number("skin", "m").above(0).describe("neighbour-list skin (default: 0.2 of the largest particle diameter)");
  s.number("skin_growth")
      .default_number(kDefaultSkinGrowth)
      .at_least(1)
      .at_most(16)
      .describe(
          "the most a fast particle's skin grows, as a multiple of skin (1: every skin fixed; docs/performance.md)");
  s.integer("max_out_of_skin")
      .at_least(0)
      .at_most(100000)
      .describe(
          "how many particles may be out of their skins while the neighbour list is kept, each checked for a "
          "contact it is not listed with at every step (0: rebuild as soon as one is out, the classic rule; "
          "default: 64, or an eighth of the particles when that is fewer)");
  add_pair_and_wall_lists(s, overrides());
  return s;
}

template <class Input, class Coef>
class ContactTable {
 public:
  using Read = std::function<Input(const Parameters&, const Input&)>;
  using Make = std::function<Coef(const Input&)>;

  ContactTable(const Parameters& p, const SpeciesTable& species, Input base, Read read, Make make)
      : params_(p),
        base_(std::move(base)),
        read_(std::move(read)),
        make_(std::move(make)),
        ns_(static_cast<std::size_t>(species.size())) {
    pair_.assign(ns_ * ns_, make_(base_));
    if (!p.has("pairs")) return;
    for (const auto& item : p.blocks("pairs")) {
      const auto& names = item.strings("species");
      const auto a = static_cast<std::size_t>(species.require(item, "species", names[0]));
      const auto b = static_cast<std::size_t>(species.require(item, "species", names[1]));
      const Coef c = make_(read_(item, base_));
      pair_[a * ns_ + b] = c;
      pair_[b * ns_ + a] = c;
    }
  }

  const Input& base() const { return base_; }
  const Coef& pair(int si, int sj) const {
    return pair_[static_cast<std::size_t>(si) * ns_ + static_cast<std::size_t>(sj)];
  }
  // The pair table as the contact loop reads it: entry pair_index(si, sj).
  const Coef* pair_table() const { return pair_.data(); }
  int pair_index(int si, int sj) const { return si * static_cast<int>(ns_) + sj; }
  const Coef& wall(std::size_t k) const { return wall_[k]; }
  const Coef* wall_table() const { return wall_.data(); }
  std::size_t species_count() const { return ns_; }

  // Once the walls exist (a boundary component made them at setup).
  bool walls_resolved(const std::vector<Wall>& walls) const { return wall_.size() == walls.size(); }
  void resolve_walls(const std::vector<Wall>& walls) {
    wall_.assign(walls.size(), make_(base_));
    std::vector<std::string> names;
    names.reserve(walls.size());
    for (const auto& w : walls) names.push_back(w.name);
    if (!params_.has("walls")) return;
    for (const auto& item : params_.blocks("walls")) {
      const Coef c = make_(read_(item, base_));
      for (const auto& n : item.strings("walls")) {
        auto it = std::find(names.begin(), names.end(), n);
        if (it == names.end()) {
          std::string hint = did_you_mean(n, names);
          throw item.error("walls", "no wall named '" + n + "'" + (hint.empty() ? "" : "; " + hint) + " (walls: " +
                                        (names.empty() ? std::string("none; add a box component") : join(names)) + ")");
        }
        wall_[static_cast<std::size_t>(it - names.begin())] = c;
      }
    }
  }

 private:
  Parameters params_;
  Input base_;
  Read read_;
  Make make_;
  std::size_t ns_;
  std::vector<Coef> pair_, wall_;
};

// The component every contact law is: it enables the neighbour list at setup,
// learns the walls at its first force call, and runs the shared contact loop
// with the coefficients of `Law`, which provides
//     static ContactCoefficients coefficients(const Coef&, const ContactKinematics&)
// or, for a law with memory (granflow/contact_loop.hpp), the same with a
// third argument ContactMemory<Law::kMemory>& (curiously recurring template:
// resolved at compile time, no virtual call per pair).
template <class Law, class Input, class Coef>
class ContactLaw : public Component {
 public:
  ContactLaw(const Parameters& p, const SpeciesTable& species, typename ContactTable<Input, Coef>::Read read,
             typename ContactTable<Input, Coef>::Make make)
      : params_(p), table_(p, species, read(p, Input{}), read, make) {}

  static StageMask stages() { return bit(Stage::setup) | bit(Stage::force); }

  void run(Stage stage, RunContext& ctx) override { run_with<Law>(stage, ctx); }

  // The setup and the loops with the coefficients of `Kernel` (Law itself,
  // or, for a law that chooses a variant by a parameter, another class with
  // the same static coefficients() on this law's table and its own kMemory).
  template <class Kernel>
  void run_with(Stage stage, RunContext& ctx) {
    State& st = ctx.state;
    if (stage == Stage::setup) {
      request_neighbors(st, params_, kSpringWidth + memory_of<Kernel>());
      return;
    }
    if (!table_.walls_resolved(st.walls)) table_.resolve_walls(st.walls);
    apply_pair_contacts<Kernel>(st, ctx.dt, table_, scratch_);
    apply_wall_contacts<Kernel>(st, ctx.dt, table_, scratch_);
  }

  // For step_limit: the shortest contact time(coef, m*) over the species
  // pairs (m* of their lightest particles) and the walls (m* = the lightest
  // particle's mass), with what sets it: "<who> (<describe(coef, m*)>)".
  // `set_by`: the law's parameters that set the time, named with their
  // values and places in the guard's message (and said to be possibly
  // overridden per pair or wall when the scene has such lists).
  template <class Time, class Describe>
  std::optional<StepLimit> shortest_contact(const State& st, Time time, Describe describe,
                                            const std::vector<std::string>& set_by = {}) const {
    const auto ex = species_extremes(st);
    std::optional<StepLimit> best;
    auto consider = [&](const Coef& c, double m, const std::string& who) {
      if (!std::isfinite(m)) return;
      const double t = time(c, m);
      if (!best || t < best->contact_time) best = StepLimit{t, who + " (" + describe(c, m) + ")", ""};
    };
    const auto ns = static_cast<int>(table_.species_count());
    for (int a = 0; a < ns; ++a)
      for (int b = a; b < ns; ++b) {
        const double ma = ex.lightest[static_cast<std::size_t>(a)], mb = ex.lightest[static_cast<std::size_t>(b)];
        consider(table_.pair(a, b), ma * mb / (ma + mb),
                 "the lightest " + st.species[a].name + "-" + st.species[b].name + " pair");
      }
    const double m_any = ex.lightest.empty() ? INFINITY : *std::min_element(ex.lightest.begin(), ex.lightest.end());
    if (table_.walls_resolved(st.walls))
      for (std::size_t k = 0; k < st.walls.size(); ++k)
        consider(table_.wall(k), m_any, "the lightest particle on wall " + st.walls[k].name);
    if (best) best->set_by = values_and_places(set_by);
    return best;
  }

  // "stiffness = 2e+04 (scene.yaml:7:30), restitution = ... (...)" for the
  // named parameters the scene gave, plus the override lists it has.
  std::string values_and_places(const std::vector<std::string>& names) const {
    std::string out;
    for (const auto& n : names) {
      if (!params_.given(n)) continue;
      const SourceLocation at = params_.location(n);
      out += (out.empty() ? "" : ", ") + n + " = " + number_text(params_.number(n)) + " (SI)" +
             (at.known() ? " at " + at.str() : std::string());
    }
    for (const char* list : {"pairs", "walls"})
      if (params_.given(list)) out += (out.empty() ? std::string() : ", ") + "or a value in `" + list + "`";
    return out;
  }

 protected:
  Parameters params_;
  ContactTable<Input, Coef> table_;
  ContactScratch scratch_;
};

}  // namespace granflow
