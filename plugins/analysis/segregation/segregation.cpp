// Segregation analysis: where each species sits in the bed, how mixed the bed
// is, and where the heavy species ends up (SPEC §7: the outcome of a run,
// from the particles' heights).
//
// Bed bottom and top (m). top = the (1 - q) quantile of the particle tops
// z_i + r_i, q = edge_fraction (default 0.01: the few particles thrown above
// the bed do not count). bottom = the q quantile of the particle bottoms
// z_i - r_i (default, `bed_bottom: particles`), or the floor wall (`floor`:
// the highest wall facing up, +z). Particles is the default because a bed
// shaken at Gamma > 1 leaves the floor every cycle: heights relative to the
// floor would mix the flight with the bed's structure.
//
// Mean height of species s, relative to the bed: the number mean of
// zeta_i = (z_i - bottom) / (top - bottom) over its particles (0 = bottom,
// 1 = top; a fully mixed bed gives about 0.5 for every species).
//
// Profiles: `bins` equal height bins from bottom to top; a particle counts
// whole in the bin of its centre (a bin should be a particle diameter or
// more), particles outside [bottom, top] in the end bin. Volume fraction of
// species s in bin k: phi_s,k = V_s,k / (A dh), V_s,k the particles' volume,
// dh = (top - bottom) / bins, A the horizontal cross-section: from the side
// walls (x and y, both pairs) when there are, else the particles' extent in
// x and y. sum_s phi_s,k is the solids fraction of the bin.
//
// Mixing index: Lacey's, over the height bins, the heavy species against
// all others (P. M. C. Lacey, "Developments in the theory of particle
// mixing", J. Appl. Chem. 4, 257 (1954); the common choice in DEM studies of
// vibrated-bed segregation):
//     M = (sigma_0^2 - sigma^2) / (sigma_0^2 - sigma_R^2)
//     sigma^2   = sum_k w_k (c_k - p)^2,  c_k = heavy share of the solids
//                 volume in bin k, w_k = that bin's share of all solids, p =
//                 the heavy share of all solids;
//     sigma_0^2 = p (1 - p)           (fully segregated);
//     sigma_R^2 = p (1 - p) K / N     (random mixture: N particles in K
//                 occupied bins, N / K per sample).
// M = 1: random mixture, 0: fully segregated (noise may take it slightly
// past either end). Undefined (NaN) when only one of the two is present.
//
// Classification of the heavy species (the densest by `density`, or
// `heavy_species`). The particles ordered by height are cut into three
// layers of equal solids volume; b, m, t = the heavy share of the solids in
// the bottom, middle and top layer:
//     mixed   if M >= mixed_index (default 0.9; a heavy share rising
//             linearly from 0 at the bottom to 2p at the top gives M = 0.89
//             for p = 0.25, so 0.9 still counts that as segregated);
//     middle  (sandwich: light species above and below) if m > b, m > t,
//             and both b < p and t < p;
//     top     otherwise if t >= b;  bottom otherwise.
// Published as heavy_position: 0 mixed, 1 bottom, 2 middle, 3 top.
//
// Final state time: the earliest analysed time from which on every sample
// had the latest classification and an index within `band` (default 0.1) of
// the latest index. Published at each call (the time since when the current
// state has held); at the end of the run it is the time the final state was
// reached.
//
// Series (INSTANCE.QUANTITY): bed_bottom, bed_top [m], mean_height_<species>,
// mixing_index, heavy_position, final_state_time [s]; vector series
// volume_fraction_<species> (`bins` entries, coordinates: relative bin
// centres). At the end of the run one line on stdout (also with --quiet: it
// is the run's result, like `performance:`) and segregation.txt in the
// output folder (key = value lines, read by tools/render.py).
//
// Rates: post_step at `every` / `interval` (default every 1000 steps, the
// hdf5 writer's default), and once at t0 in the output stage (list it before
// the writers so that their t0 row has it).
#include <fstream>
#include <iostream>

#include <granflow/checkpoint.hpp>
#include <granflow/plugin.hpp>

#include "segregation_analysis.hpp"

using namespace granflow;
namespace seg = granflow::segregation;

namespace {

std::string plain(const std::string& s) {
  std::string o;
  for (char c : s)
    o += ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') ? c : '_';
  return o.empty() ? "_" : o;
}

std::string fixed(double v, int digits = 3) {
  if (std::isnan(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

class Segregation final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "Per-species mean height relative to the bed, vertical volume-fraction profiles, the Lacey mixing "
        "index and where the heavy species ends up (top, middle, bottom, mixed), with the time the final "
        "state was reached. Publishes INSTANCE.bed_bottom, bed_top [m], mean_height_<species>, "
        "mixing_index, heavy_position (0 mixed, 1 bottom, 2 middle, 3 top), final_state_time [s], and the "
        "vector series volume_fraction_<species>; prints one summary line at the end of the run and "
        "writes segregation.txt. Definitions and thresholds: plugins/analysis/segregation/segregation.cpp.");
    s.string("heavy_species").describe("the species whose position is classified (default: the densest by `density`)");
    s.integer("bins").default_integer(20).at_least(1).at_most(100000).describe(
        "height bins of the profiles and the mixing index (a bin should hold a particle diameter or more)");
    s.enumeration("bed_bottom", {"particles", "floor"})
        .default_string("particles")
        .describe(
            "bed bottom: the edge_fraction quantile of the particle bottoms, or the floor wall (the highest wall "
            "facing +z)");
    s.number("edge_fraction")
        .default_number(0.01)
        .at_least(0)
        .below(0.25)
        .describe(
            "bed top = the (1 - edge_fraction) quantile of the particle tops, bottom the edge_fraction quantile of the "
            "bottoms");
    s.number("mixed_index")
        .default_number(0.9)
        .above(0)
        .at_most(1)
        .describe("a bed whose Lacey index is at least this is classified mixed");
    s.number("band").default_number(0.1).above(0).describe(
        "the final state is reached when the classification stays and the index stays within this of its final value");
    return s;
  }
  static StageMask stages() {
    return bit(Stage::setup) | bit(Stage::post_step) | bit(Stage::output) | bit(Stage::finish);
  }
  static long long default_every() { return 1000; }

  Segregation(const Parameters& p, const BuildContext& b) : instance_(b.instance), params_(p) {
    const SpeciesTable& sp = b.species;
    if (sp.size() < 2)
      throw InputError(p.block_location(),
                       p.context().what +
                           ": the segregation analysis needs at least two species "
                           "(a heavy one and the rest); the scene has " +
                           std::to_string(sp.size()),
                       p.context().component);
    if (p.has("heavy_species")) {
      heavy_ = sp.require(p, "heavy_species");
    } else {
      heavy_ = 0;
      for (int s = 1; s < sp.size(); ++s)
        if (sp[s].density > sp[heavy_].density) heavy_ = s;
      for (int s = 0; s < sp.size(); ++s)
        if (s != heavy_ && sp[s].density == sp[heavy_].density)
          throw p.error("heavy_species",
                        "species '" + sp[s].name + "' and '" + sp[heavy_].name +
                            "' are equally dense: name the heavy one (heavy_species: " + sp[heavy_].name + ")");
    }
    opt_.heavy = heavy_;
    opt_.species_count = sp.size();
    opt_.bins = static_cast<int>(p.integer("bins"));
    opt_.edge_fraction = p.number("edge_fraction");
    opt_.mixed_index = p.number("mixed_index");
    opt_.floor_given = p.string("bed_bottom") == "floor";
    band_ = p.number("band");
    names_ = sp.names();
    for (std::size_t s = 0; s < names_.size(); ++s) {
      std::string q = plain(names_[s]);
      for (std::size_t t = 0; t < s; ++t)
        if (quantity_names_[t] == q) q += "_" + std::to_string(s);  // two names that differ only in odd characters
      quantity_names_.push_back(q);
    }
  }

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::setup) return declare(ctx);
    if (stage == Stage::finish) return finish(ctx);
    if (ctx.settling || last_step_ == ctx.step) return;   // (post_step and output both due at a step)
    if (stage == Stage::output && ctx.step != 0) return;  // output only fills the t0 row
    sample(ctx);
  }

  // A restart continues the final-state detection and the summary where the
  // run stopped: the history of samples and the last result.
  void save(CheckpointWriter& w) override {
    std::vector<double> t, m;
    std::vector<std::int64_t> pos;
    for (const auto& h : history_) {
      t.push_back(h.time);
      m.push_back(h.index);
      pos.push_back(static_cast<std::int64_t>(h.position));
    }
    w.put("history_time", t);
    w.put("history_index", m);
    w.put("history_position", pos);
    w.put("last_step", last_step_);
    w.put("last_position", static_cast<std::int64_t>(last_.position));
    w.put("last_mixing_index", last_.mixing_index);
    w.put("last_mean_height", last_.mean_height);
  }
  void load(const CheckpointReader& r) override {
    const auto& t = r.numbers("history_time");
    const auto& m = r.numbers("history_index");
    const auto& pos = r.integers("history_position");
    if (m.size() != t.size() || pos.size() != t.size())
      throw r.error("the segregation history's arrays differ in length");
    auto position = [&](std::int64_t v) {
      if (v < 0 || v > static_cast<std::int64_t>(seg::Position::top))
        throw r.error("a segregation position of " + std::to_string(v) + " (0 mixed, 1 bottom, 2 middle, 3 top)");
      return static_cast<seg::Position>(v);
    };
    history_.clear();
    for (std::size_t k = 0; k < t.size(); ++k) history_.push_back({t[k], m[k], position(pos[k])});
    last_step_ = r.count("last_step", -1);
    last_.position = position(r.integer("last_position"));
    last_.mixing_index = r.number("last_mixing_index");
    last_.mean_height = r.numbers("last_mean_height");
  }

 private:
  void declare(RunContext& ctx) {
    auto& d = ctx.state.diagnostics;
    bottom_h_ = d.declare(instance_, "bed_bottom", "m", "bed bottom (quantile of particle bottoms, or the floor)");
    top_h_ = d.declare(instance_, "bed_top", "m", "bed top (high quantile of particle tops)");
    std::vector<double> centres;
    centres.reserve(static_cast<std::size_t>(opt_.bins));
    for (int k = 0; k < opt_.bins; ++k) centres.push_back((k + 0.5) / opt_.bins);
    for (std::size_t s = 0; s < names_.size(); ++s)
      height_h_.push_back(d.declare(instance_, "mean_height_" + quantity_names_[s], "",
                                    "mean height of " + names_[s] + " relative to the bed (0 bottom, 1 top)"));
    index_h_ = d.declare(instance_, "mixing_index", "",
                         "Lacey index over height bins, " + names_[static_cast<std::size_t>(heavy_)] +
                             " against the rest (1 mixed, 0 segregated)");
    position_h_ = d.declare(
        instance_, "heavy_position", "",
        "where " + names_[static_cast<std::size_t>(heavy_)] + " is: 0 mixed, 1 bottom, 2 middle (sandwich), 3 top");
    since_h_ = d.declare(instance_, "final_state_time", "s", "time since when the current state has held");
    for (std::size_t s = 0; s < names_.size(); ++s)
      profile_h_.push_back(d.declare_vector(
          instance_, "volume_fraction_" + quantity_names_[s], "", static_cast<std::size_t>(opt_.bins),
          "volume fraction of " + names_[s] + " per height bin of the bed (coordinates: relative bin centres)",
          centres));
  }

  // The horizontal cross-section: the side walls when both pairs exist, else the particles' extent.
  double cross_section(const State& st) const {
    double lo[2] = {-HUGE_VAL, -HUGE_VAL}, hi[2] = {HUGE_VAL, HUGE_VAL};
    bool have_lo[2] = {false, false}, have_hi[2] = {false, false};
    for (const auto& w : st.walls)
      for (int a = 0; a < 2; ++a) {
        if (w.normal[a] > 0.999) lo[a] = std::max(lo[a], w.point[a]), have_lo[a] = true;
        if (w.normal[a] < -0.999) hi[a] = std::min(hi[a], w.point[a]), have_hi[a] = true;
      }
    const auto& P = st.particles;
    for (int a = 0; a < 2; ++a) {
      if (have_lo[a] && have_hi[a]) continue;
      double mn = HUGE_VAL, mx = -HUGE_VAL;
      for (std::size_t i = 0; i < P.size(); ++i) {
        mn = std::min(mn, P.position()[i][a] - P.radius()[i]);
        mx = std::max(mx, P.position()[i][a] + P.radius()[i]);
      }
      lo[a] = mn, hi[a] = mx;
    }
    return std::max(0.0, hi[0] - lo[0]) * std::max(0.0, hi[1] - lo[1]);
  }

  void sample(RunContext& ctx) {
    const State& st = ctx.state;
    const auto& P = st.particles;
    const std::size_t n = P.size();
    if (opt_.floor_given) {
      bool found = false;
      for (const auto& w : st.walls)
        if (w.normal.z() > 0.999) opt_.floor = found ? std::max(opt_.floor, w.point.z()) : w.point.z(), found = true;
      if (!found)
        throw params_.error("bed_bottom",
                            "`floor` needs a wall facing up (+z), and the scene has none; "
                            "add a box, or use `bed_bottom: particles`");
    }
    opt_.area = cross_section(st);
    z_.resize(n);
    for (std::size_t i = 0; i < n; ++i) z_[i] = P.position()[i].z();
    const seg::Result r = seg::analyse(z_.data(), P.radius(), P.species(), n, opt_);
    history_.push_back({ctx.time, r.mixing_index, r.position});
    last_ = r;
    last_step_ = ctx.step;
    auto& d = ctx.state.diagnostics;
    d.publish(bottom_h_, ctx.time, r.bottom);
    d.publish(top_h_, ctx.time, r.top);
    for (std::size_t s = 0; s < names_.size(); ++s) {
      d.publish(height_h_[s], ctx.time, r.mean_height[s]);
      d.publish_vector(profile_h_[s], ctx.time, r.volume_fraction[s]);
    }
    d.publish(index_h_, ctx.time, r.mixing_index);
    d.publish(position_h_, ctx.time, static_cast<double>(r.position));
    d.publish(since_h_, ctx.time, seg::final_state_time(history_, band_));
  }

  void finish(RunContext& ctx) {
    if (last_step_ != ctx.step && ctx.state.particles.size() > 0) sample(ctx);  // the end state, if not sampled
    if (history_.empty()) return;
    const double since = seg::final_state_time(history_, band_);
    const std::string heavy = names_[static_cast<std::size_t>(heavy_)];
    std::string line =
        "segregation (" + instance_ + "): " + heavy + " " +
        (last_.position == seg::Position::mixed    ? std::string("mixed")
         : last_.position == seg::Position::middle ? std::string("in the middle (sandwich)")
                                                   : std::string("at the ") + seg::position_name(last_.position)) +
        ", Lacey index " + fixed(last_.mixing_index) + " (1 mixed, 0 segregated); mean heights";
    for (std::size_t s = 0; s < names_.size(); ++s)
      line += (s ? ", " : " ") + names_[s] + " " + fixed(last_.mean_height[s]);
    line += " of the bed; final state since t = " + number_text(since) + " s (to t = " + number_text(ctx.time) + " s)";
    std::cout << line << "\n";
    const auto dir = ctx.settings.output_dir;
    std::error_code ec;
    if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return;
    std::ofstream f(ctx.settings.output_file("segregation.txt"));
    f << "# " << line << "\n";
    f << "instance = " << instance_ << "\nheavy_species = " << heavy
      << "\noutcome = " << seg::position_name(last_.position) << "\nmixing_index = " << number_text(last_.mixing_index)
      << "\nfinal_state_time = " << number_text(since) << "\nend_time = " << number_text(ctx.time) << "\n";
    for (std::size_t s = 0; s < names_.size(); ++s)
      f << "mean_height_" << quantity_names_[s] << " = " << number_text(last_.mean_height[s]) << "\n";
    if (!f)
      throw RunError("component '" + instance_ + "' (segregation): cannot write " + (dir / "segregation.txt").string());
  }

  std::string instance_;
  Parameters params_;
  seg::Options opt_;
  int heavy_ = 0;
  double band_ = 0.1;
  std::vector<std::string> names_, quantity_names_;
  Diagnostics::Handle bottom_h_ = 0, top_h_ = 0, index_h_ = 0, position_h_ = 0, since_h_ = 0;
  std::vector<Diagnostics::Handle> height_h_, profile_h_;
  std::vector<double> z_;
  std::vector<seg::Sample> history_;
  seg::Result last_;
  std::int64_t last_step_ = -1;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<Segregation>(Family::analysis))
