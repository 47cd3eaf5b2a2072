// Checkpoints and restart of a Simulation (docs/architecture.md,
// "Checkpoints and restart"). A checkpoint is taken after every stage of a
// step has run, so it holds the state between two steps: the forces, torques
// and per-species accelerations of the last force evaluation (velocity
// Verlet's next half kick uses them), the neighbour list as built, the
// contact history, the clock and the RNG. A restart puts all of that back
// and evaluates nothing again, so the next step computes exactly what the
// uninterrupted run computed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "granflow/simulation.hpp"
#include "granflow/version.hpp"

namespace granflow {

namespace fs = std::filesystem;

namespace {

std::vector<double> flat(const Vec3* v, std::size_t n) {
  std::vector<double> out(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < 3; ++k) out[3 * i + k] = v[i][static_cast<Eigen::Index>(k)];
  return out;
}
std::vector<double> flat(const double* v, std::size_t n) { return std::vector<double>(v, v + n); }

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += i + "\n";
  return s;
}
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The resolved scene's lines without simulation.end_time, which a restart
// may change: a stopped or finished run goes on to a later end. (The
// resolved text is granflow's own block-style YAML: the key is the line
// "  end_time: ..." inside the top-level block "simulation:".)
std::vector<std::string> lines_but_end_time(const std::string& text) {
  std::vector<std::string> out;
  std::string block;
  for (const std::string& l : lines(text)) {
    if (!l.empty() && l[0] != ' ' && l[0] != '#') block = l;
    if (block == "simulation:" && l.rfind("  end_time:", 0) == 0) continue;
    out.push_back(l);
  }
  return out;
}

// A "\n"-joined list on one line, for messages.
std::string one_line(std::string s) {
  while (!s.empty() && s.back() == '\n') s.pop_back();
  for (std::size_t p; (p = s.find('\n')) != std::string::npos;) s.replace(p, 1, ", ");
  return s;
}

std::string plugin_list(const RunInfo& info) {
  std::vector<std::string> p;
  for (const auto& x : info.plugins) p.push_back(x.name + " " + x.version);
  return joined(p);
}

std::string component_prefix(std::size_t k) {
  char b[40];  // room for any size_t
  std::snprintf(b, sizeof b, "components/%03zu/", k);
  return b;
}

}  // namespace

CheckpointData Simulation::capture() {
  apply_pending_kick();  // the state as at the end of the step (velocities at t_{n+1})
  CheckpointData data;
  CheckpointWriter w(data);
  const RunInfo& info = settings_.run_info;
  w.put("provenance/scenario", info.scenario_text);
  w.put("provenance/scenario_file", info.scenario_file);
  w.put("provenance/granflow_version", info.version);
  w.put("provenance/build_id", info.build_id);
  w.put("provenance/plugins", plugin_list(info));
  w.put("provenance/threads", settings_.threads);
  w.put("provenance/seed", static_cast<std::int64_t>(info.seed));
  w.put("provenance/start_time", info.start_time);

  w.put("clock/step", step_);
  w.put("clock/time", time_);
  w.put("clock/time_step", settings_.time_step);
  if (wall_known_)
    w.put("clock/wall",
          wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - leg_start_).count());
  {
    std::ostringstream rng;
    rng << rng_;
    w.put("clock/rng", rng.str());
  }

  // Particles in their current array order (the neighbour list and the
  // contact history refer to positions in it).
  const auto& P = state_.particles;
  const std::size_t n = P.size();
  w.put("particles/position", flat(P.position(), n), 3);
  w.put("particles/velocity", flat(P.velocity(), n), 3);
  w.put("particles/angular_velocity", flat(P.angular_velocity(), n), 3);
  w.put("particles/force", flat(P.force(), n), 3);
  w.put("particles/torque", flat(P.torque(), n), 3);
  w.put("particles/radius", flat(P.radius(), n));
  w.put("particles/mass_gravity", flat(P.mass_gravity(), n));
  w.put("particles/mass_collision", flat(P.mass_collision(), n));
  w.put("particles/mass_gas", flat(P.mass_gas(), n));
  w.put("particles/inertia", flat(P.inertia(), n));
  w.put("particles/species", std::vector<std::int64_t>(P.species(), P.species() + n));
  w.put("particles/id", std::vector<std::int64_t>(P.id(), P.id() + n));
  w.put("particles/next_id", state_.next_id);

  std::vector<std::string> wall_names;
  std::vector<double> wp, wn, wv;
  for (const auto& wall : state_.walls) {
    wall_names.push_back(wall.name);
    for (int c = 0; c < 3; ++c)
      wp.push_back(wall.point[c]), wn.push_back(wall.normal[c]), wv.push_back(wall.velocity[c]);
  }
  w.put("walls/names", joined(wall_names));
  w.put("walls/point", wp, 3);
  w.put("walls/normal", wn, 3);
  w.put("walls/velocity", wv, 3);
  w.put("walls/history", state_.wall_history);
  w.put("walls/history_width", state_.wall_history_width);
  std::vector<std::int64_t> bits(state_.wall_contacts.size());
  if (!bits.empty())  // (no walls: both pointers may be null, which memcpy may not see)
    std::memcpy(bits.data(), state_.wall_contacts.data(), bits.size() * sizeof(std::int64_t));  // the bits, as stored
  w.put("walls/contacts", bits);

  w.put("species_acceleration", flat(state_.species_acceleration.data(), state_.species_acceleration.size()), 3);

  // The gas: the held gas force per particle (in array order) and every grid
  // field by name (the gas solver's own fields too, e.g. its gas mass).
  if (!state_.gas.force.empty()) w.put("gas/force", flat(state_.gas.force.data(), state_.gas.force.size()), 3);
  if (state_.grid) {
    const GridFields& g = *state_.grid;
    const auto names = g.names();
    w.put("grid/names", joined(names));
    for (const auto& name : names) {
      const int f = g.find(name);
      w.put("grid/fields/" + name, flat(g.data(f), g.spec().cell_count() * static_cast<std::size_t>(g.components(f))),
            static_cast<std::size_t>(g.components(f)));
    }
  }

  const NeighborList& nl = state_.neighbors;
  w.put("neighbors/first", std::vector<std::uint32_t>(nl.first(), nl.first() + nl.size()));
  w.put("neighbors/second", std::vector<std::uint32_t>(nl.second(), nl.second() + nl.size()));
  w.put("neighbors/positions_at_build", flat(nl.positions_at_build().data(), nl.positions_at_build().size()), 3);
  w.put("neighbors/half_skins", nl.half_skins());
  w.put("neighbors/skin", nl.skin());
  w.put("neighbors/skin_fraction", nl.skin_fraction());
  w.put("neighbors/builds", nl.builds());

  const ContactHistory& h = state_.contact_history;
  w.put("contact_history/width", h.width());
  w.put("contact_history/first", h.firsts());
  w.put("contact_history/second", h.seconds());
  w.put("contact_history/values", h.all_values());
  w.put("contact_history/in_contact", h.contact_flags());

  std::vector<std::string> names;
  std::vector<double> dt, dv;
  std::vector<std::int64_t> dc;
  for (const auto& s : state_.diagnostics.series()) {
    names.push_back(s.name());
    dt.push_back(s.time), dv.push_back(s.value), dc.push_back(s.count);
  }
  w.put("diagnostics/names", joined(names));
  w.put("diagnostics/time", dt);
  w.put("diagnostics/value", dv);
  w.put("diagnostics/count", dc);
  // Vector series: their latest values, concatenated, with their lengths.
  {
    std::vector<std::string> vnames;
    std::vector<double> vt, vv;
    std::vector<std::int64_t> vc, vlen;
    for (const auto& s : state_.diagnostics.vectors()) {
      vnames.push_back(s.name());
      vt.push_back(s.time), vc.push_back(s.count), vlen.push_back(static_cast<std::int64_t>(s.values.size()));
      vv.insert(vv.end(), s.values.begin(), s.values.end());
    }
    w.put("diagnostics/vector_names", joined(vnames));
    w.put("diagnostics/vector_time", vt);
    w.put("diagnostics/vector_count", vc);
    w.put("diagnostics/vector_length", vlen);
    w.put("diagnostics/vector_values", vv);
  }

  std::vector<std::string> instances;
  const auto& entries = scheduler_.entries();
  for (std::size_t k = 0; k < entries.size(); ++k) {
    instances.push_back(entries[k].instance);
    CheckpointWriter cw(data, component_prefix(k));
    cw.put("instance", entries[k].instance);
    entries[k].component->save(cw);
  }
  w.put("components/instances", joined(instances));
  return data;
}

void Simulation::write_checkpoint(const fs::path& file) { write_checkpoint_file(file.string(), capture()); }

void Simulation::checkpoint_if_due(bool at_end) {
  const auto& cfg = settings_.checkpoint;
  if (!cfg.enabled() || last_checkpoint_step_ == step_) return;
  bool due = at_end ? cfg.at_end : cfg.every > 0 && step_ % cfg.every == 0;
  const auto now = std::chrono::steady_clock::now();
  if (!at_end && cfg.wall_interval > 0 &&
      std::chrono::duration<double>(now - last_checkpoint_wall_).count() >= cfg.wall_interval)
    due = true;
  if (!due) return;
  scheduler_.run_core("checkpoint", Stage::output, [&] {
    char name[48];
    std::snprintf(name, sizeof name, "checkpoint_%010lld.h5", static_cast<long long>(step_));
    settings_.output_file(std::string(name) + ".tmp");  // (written first, then renamed)
    const fs::path file = settings_.output_file(name);
    write_checkpoint(file);
    last_checkpoint_step_ = step_;
    last_checkpoint_wall_ = std::chrono::steady_clock::now();
    checkpoints_.erase(std::remove_if(checkpoints_.begin(), checkpoints_.end(),
                                      [&](const fs::path& p) { return p.filename() == file.filename(); }),
                       checkpoints_.end());
    checkpoints_.push_back(file);
    // Only once the new one is on disk: the oldest beyond `keep` go.
    while (checkpoints_.size() > static_cast<std::size_t>(cfg.keep)) {
      std::error_code ec;
      fs::remove(checkpoints_.front(), ec);
      checkpoints_.erase(checkpoints_.begin());
    }
  });
}

void Simulation::restore(const fs::path& file) {
  if (set_up_) throw std::logic_error("restore: the simulation has already been set up");
  const std::string fname = file.string();
  const CheckpointData data = read_checkpoint_file(fname);
  const CheckpointReader core(data, "", fname, "");
  const SourceLocation where{fname, 0, 0};
  const RunInfo& info = settings_.run_info;

  // Refused before anything is touched: another build, thread count or scene.
  if (core.text("provenance/granflow_version") != info.version || core.text("provenance/build_id") != info.build_id)
    throw InputError(where, "the checkpoint was written by granflow " + core.text("provenance/granflow_version") +
                                " (build " + core.text("provenance/build_id") + "), this is granflow " + info.version +
                                " (build " + info.build_id +
                                "): a restart is bit-identical only with the same build; restart with that build, or "
                                "start the run again");
  if (core.integer("provenance/threads") != settings_.threads)
    throw InputError(where, "the checkpoint was written by a run on " +
                                std::to_string(core.integer("provenance/threads")) + " thread(s), this run would use " +
                                std::to_string(settings_.threads) +
                                " (the order of summation differs between counts); restart with --threads " +
                                std::to_string(core.integer("provenance/threads")));
  {
    const std::string& saved = core.text("provenance/scenario");
    const auto a = lines_but_end_time(saved), b = lines_but_end_time(info.scenario_text);
    if (a != b) {
      std::size_t i = 0;
      while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
      const std::string was = i < a.size() ? "'" + a[i] + "'" : "nothing (its scene ends there)";
      const std::string now = i < b.size() ? "'" + b[i] + "'" : "nothing (it ends there)";
      throw InputError(where, "the checkpoint was written for another scene (" + core.text("provenance/scenario_file") +
                                  "): line " + std::to_string(i + 1) +
                                  " of the resolved scene (as in scenario.resolved.yaml) differs: the checkpoint has " +
                                  was + ", " + info.scenario_file + " has " + now +
                                  "; restart with the scene that wrote it, unchanged (and the same --set values; "
                                  "only simulation.end_time may differ)");
    }
    extended_from_ = saved == info.scenario_text ? "" : saved;
  }
  if (core.text("provenance/plugins") != plugin_list(info))
    throw InputError(where, "the checkpoint was written with other plugins or plugin versions (" +
                                one_line(core.text("provenance/plugins")) + ") than this run loads (" +
                                one_line(plugin_list(info)) + "); restart with the plugins that wrote it");
  const auto& entries = scheduler_.entries();
  {
    std::vector<std::string> inst;
    inst.reserve(entries.size());
    for (const auto& e : entries) inst.push_back(e.instance);
    if (core.text("components/instances") != joined(inst))
      throw InputError(where, "the checkpoint's components (" + one_line(core.text("components/instances")) +
                                  ") are not this scene's (" + one_line(joined(inst)) + ")");
  }

  // The output folder: the checkpoint's own unless --output names another;
  // it holds the run's files, which the writers continue.
  if (options_.output_override.empty()) settings_.output_dir = file.parent_path().empty() ? "." : file.parent_path();
  {
    std::error_code ec;
    if (!fs::is_directory(settings_.output_dir, ec))
      throw InputError(where, "the output folder '" + settings_.output_dir.string() +
                                  "' to continue in does not exist; give the run's folder with --output DIR");
    settings_.output = std::make_shared<OutputFolder>(settings_.output_dir, true, where);
    // A run continues only a run's own folder (tests restoring by hand need none).
    if (continuing_run_)
      settings_.output->continue_run();
    else
      settings_.output->read_marker();
  }
  settings_.run_info.start_time = core.text("provenance/start_time");  // the run's, as its files record

  // Components first (an insertion component learns it must not insert
  // again; writers reopen their files where the checkpoint left them), then
  // setup (walls, neighbour requests, diagnostics declarations), then the
  // core's state over whatever setup made.
  for (std::size_t k = 0; k < entries.size(); ++k) {
    CheckpointReader r(data, component_prefix(k), fname,
                       "component '" + entries[k].instance + "' (" + entries[k].type + ")", settings_.output_dir);
    entries[k].component->load(r);
  }
  {
    RunContext ctx = context();
    scheduler_.run_stage(Stage::setup, ctx, 0);
    state_.diagnostics.close_declarations();
  }
  if (state_.particles.size() != 0)
    throw RunError(
        "restart: a component added particles at setup although the state comes from the checkpoint; an "
        "insertion component must record that it has inserted (Component::save/load)");

  step_ = core.integer("clock/step");
  time_ = core.number("clock/time");
  if (core.number("clock/time_step") != settings_.time_step || step_ < 0 || step_ > settings_.steps)
    throw core.error("the checkpoint's clock (step " + std::to_string(step_) + ") does not fit this scene's " +
                     std::to_string(settings_.steps) + " steps");
  {
    std::istringstream in(core.text("clock/rng"));
    in >> rng_;
    if (!in) throw core.error("the random generator's state does not read back");
  }
  // (absent in checkpoints from before the run's wall time was recorded)
  wall_known_ = core.has("clock/wall");
  wall_before_ = wall_known_ ? core.number("clock/wall") : 0.0;
  if (!(wall_before_ >= 0) || !std::isfinite(wall_before_))
    throw core.error("clock/wall, the wall seconds of the run's earlier legs, must be a finite number >= 0");

  auto& P = state_.particles;
  const auto& id = core.integers("particles/id");
  const std::size_t n = id.size();
  auto vec3s = [&](const char* key, Vec3* out) {
    const auto& v = core.numbers(key);
    if (v.size() != 3 * n) throw core.error(std::string("'") + key + "' has the wrong length");
    if (n) std::memcpy(static_cast<void*>(out), v.data(), v.size() * sizeof(double));
  };
  auto doubles = [&](const char* key, double* out) {
    const auto& v = core.numbers(key);
    if (v.size() != n) throw core.error(std::string("'") + key + "' has the wrong length");
    std::copy(v.begin(), v.end(), out);
  };
  P.resize(n);
  vec3s("particles/position", P.position());
  vec3s("particles/velocity", P.velocity());
  vec3s("particles/angular_velocity", P.angular_velocity());
  vec3s("particles/force", P.force());
  vec3s("particles/torque", P.torque());
  doubles("particles/radius", P.radius());
  doubles("particles/mass_gravity", P.mass_gravity());
  doubles("particles/mass_collision", P.mass_collision());
  doubles("particles/mass_gas", P.mass_gas());
  doubles("particles/inertia", P.inertia());
  // What the steps divide by and cast to cells must be numbers a run makes.
  for (std::size_t i = 0; i < n; ++i) {
    const auto size = [](double v) { return v >= 0 && std::isfinite(v); };
    if (!P.position()[i].allFinite() || !P.velocity()[i].allFinite() || !P.angular_velocity()[i].allFinite() ||
        !P.force()[i].allFinite() || !P.torque()[i].allFinite())
      throw core.error("particle " + std::to_string(i) + "'s position, velocities, force or torque are not finite");
    if (!(P.radius()[i] > 0) || !size(P.radius()[i]) || !size(P.mass_gravity()[i]) || !size(P.mass_collision()[i]) ||
        !size(P.mass_gas()[i]) || !size(P.inertia()[i]))
      throw core.error("particle " + std::to_string(i) + "'s radius, masses or inertia are not sizes (finite, >= 0)");
  }
  {
    const auto& s = core.integers("particles/species");
    if (s.size() != n) throw core.error("'particles/species' has the wrong length");
    for (std::size_t i = 0; i < n; ++i) {
      if (s[i] < 0 || s[i] >= state_.species.size()) throw core.error("a particle's species is not in this scene");
      P.species()[i] = static_cast<std::int32_t>(s[i]);
    }
    std::copy(id.begin(), id.end(), P.id());
  }
  state_.next_id = core.count("particles/next_id");

  {
    const auto names = lines(core.text("walls/names"));
    const auto &wp = core.numbers("walls/point"), &wn = core.numbers("walls/normal"),
               &wv = core.numbers("walls/velocity");
    if (wp.size() != 3 * names.size() || wn.size() != wp.size() || wv.size() != wp.size())
      throw core.error("the walls' arrays have the wrong length");
    // The boundaries made the walls at setup and move them by index.
    {
      std::vector<std::string> made;
      for (const auto& wall : state_.walls) made.push_back(wall.name);
      if (names != made)
        throw core.error("the checkpoint's walls (" + one_line(core.text("walls/names")) + ") are not this scene's (" +
                         one_line(joined(made)) + ")");
    }
    std::vector<Wall> set_up = std::move(state_.walls);  // (their rest places and travel, from setup)
    state_.walls.assign(names.size(), Wall{});
    for (std::size_t k = 0; k < names.size(); ++k) {
      Wall& wall = state_.walls[k];
      if (k < set_up.size() && set_up[k].name == names[k]) wall.rest = set_up[k].rest, wall.travel = set_up[k].travel;
      wall.name = names[k];
      wall.point = Vec3(wp[3 * k], wp[3 * k + 1], wp[3 * k + 2]);
      wall.normal = Vec3(wn[3 * k], wn[3 * k + 1], wn[3 * k + 2]);
      wall.velocity = Vec3(wv[3 * k], wv[3 * k + 1], wv[3 * k + 2]);
    }
    state_.wall_history = core.numbers("walls/history");
    // (State::reorder moves the rows by this width; the wall contact loop
    // starts a history of its own width only when the two disagree)
    const std::int64_t width = core.integer("walls/history_width");
    if (width < 0 || width > 64 ||
        (!state_.wall_history.empty() &&
         state_.wall_history.size() != n * names.size() * static_cast<std::size_t>(width)))
      throw core.error("the wall history (" + std::to_string(state_.wall_history.size()) + " values, " +
                       std::to_string(width) + " per particle and wall) does not fit " + std::to_string(n) +
                       " particles and " + std::to_string(names.size()) + " walls");
    state_.wall_history_width = static_cast<int>(width);
    const auto& bits = core.integers("walls/contacts");
    // (a bit per wall a particle touches: the contact loops index the history by it)
    const std::uint64_t all = names.size() >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << names.size()) - 1;
    for (const std::int64_t b : bits)
      if ((static_cast<std::uint64_t>(b) & ~all) != 0)
        throw core.error("a particle's wall contacts name walls this scene does not have");
    // (none, before a wall contact loop ran, or one per particle: the loop
    // would otherwise start the missing ones afresh, silently)
    if (!bits.empty() && bits.size() != n)
      throw core.error("the wall contact bits (" + std::to_string(bits.size()) + " values) do not fit " +
                       std::to_string(n) + " particles");
    state_.wall_contacts.resize(bits.size());
    if (!bits.empty())  // (found by tests/fuzz/checkpoint_dataset_fuzzer: an empty array, null pointers)
      std::memcpy(state_.wall_contacts.data(), bits.data(), bits.size() * sizeof(std::int64_t));
  }
  {
    const auto& a = core.numbers("species_acceleration");
    if (a.size() != 3 * state_.species_acceleration.size())
      throw core.error("'species_acceleration' has the wrong length");
    for (std::size_t s = 0; s < state_.species_acceleration.size(); ++s)
      state_.species_acceleration[s] = Vec3(a[3 * s], a[3 * s + 1], a[3 * s + 2]);
  }
  if (core.has("gas/force")) {
    state_.gas.force.resize(n);
    vec3s("gas/force", state_.gas.force.data());
  } else {
    state_.gas.force.clear();
  }
  if (state_.grid.has_value() != core.has("grid/names"))
    throw core.error(state_.grid ? "this scene has a gas grid and the checkpoint none"
                                 : "the checkpoint has a gas grid and this scene none");
  if (state_.grid) {
    GridFields& g = *state_.grid;
    if (lines(core.text("grid/names")) != g.names())
      throw core.error("the checkpoint's grid fields (" + core.text("grid/names") + ") are not this scene's");
    for (const auto& name : g.names()) {
      const int f = g.find(name);
      const auto& v = core.numbers("grid/fields/" + name);
      if (v.size() != g.spec().cell_count() * static_cast<std::size_t>(g.components(f)))
        throw core.error("grid field '" + name + "' has the wrong length");
      std::copy(v.begin(), v.end(), g.data(f));
    }
  }
  {
    const auto& xb = core.numbers("neighbors/positions_at_build");
    // (none before the first build, or one per particle: the list would
    // otherwise be rebuilt at the next step, silently)
    if (!xb.empty() && xb.size() != 3 * n)
      throw core.error("the neighbour list's build positions (" + std::to_string(xb.size()) + " values) do not fit " +
                       std::to_string(n) + " particles");
    std::vector<Vec3> x(xb.size() / 3);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = Vec3(xb[3 * i], xb[3 * i + 1], xb[3 * i + 2]);
    auto first = core.indices("neighbors/first"), second = core.indices("neighbors/second");
    if (first.size() != second.size()) throw core.error("the neighbour list's pair arrays differ in length");
    for (std::size_t k = 0; k < first.size(); ++k)
      if (first[k] >= n || k >= second.size() || second[k] >= n) throw core.error("a neighbour pair names no particle");
    // Absent in checkpoints from before adaptive skins: every particle had skin/2.
    std::vector<double> half_skins;
    if (core.has("neighbors/half_skins")) {
      half_skins = core.numbers("neighbors/half_skins");
      if (half_skins.size() != x.size())
        throw core.error("the neighbour list's half-skins and positions differ in length");
      // Between skin/2 and the largest growth (16, contact_table.hpp) times skin/2.
      const double skin = core.number("neighbors/skin");
      for (double h : half_skins)
        if (!(h >= 0.5 * skin && h <= 8 * skin))
          throw core.error("a neighbour half-skin lies outside [skin/2, 8 skin] (skin " + number_text(skin) + " m)");
    }
    state_.neighbors.restore(core.number("neighbors/skin"), core.number("neighbors/skin_fraction"),
                             core.count("neighbors/builds"), std::move(first), std::move(second), std::move(x),
                             std::move(half_skins), n);
  }
  {
    auto first = core.indices("contact_history/first"), second = core.indices("contact_history/second");
    auto values = core.numbers("contact_history/values");
    auto flags = core.bytes("contact_history/in_contact");
    const auto width = core.integer("contact_history/width");
    if (second.size() != first.size() || flags.size() != first.size() ||
        values.size() != first.size() * static_cast<std::size_t>(std::max<std::int64_t>(width, 0)) || width < 0)
      throw core.error("the contact history's arrays have inconsistent lengths");
    // The contact laws write the width they set up; the carry indexes by particle.
    if (width != state_.contact_history.width())
      throw core.error("the contact history holds " + std::to_string(width) +
                       " values per contact, this scene's "
                       "contact laws " +
                       std::to_string(state_.contact_history.width()));
    for (std::size_t k = 0; k < first.size(); ++k)
      if (first[k] >= n || second[k] >= n) throw core.error("a contact history pair names no particle");
    state_.contact_history.restore(static_cast<int>(width), std::move(first), std::move(second), std::move(values),
                                   std::move(flags));
  }
  {
    const auto names = lines(core.text("diagnostics/names"));
    const auto &t = core.numbers("diagnostics/time"), &v = core.numbers("diagnostics/value");
    const auto& c = core.integers("diagnostics/count");
    auto& d = state_.diagnostics;
    if (names.size() != d.size() || t.size() != d.size() || v.size() != d.size() || c.size() != d.size())
      throw core.error("the checkpoint's diagnostics are not the ones this scene publishes");
    // (a count is how often the series was published: one more must fit)
    const auto counted = [](std::int64_t count) { return count >= 0 && count < (std::int64_t{1} << 62); };
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (d.series()[k].name() != names[k]) throw core.error("diagnostic '" + names[k] + "' is not this scene's");
      if (!counted(c[k])) throw core.error("diagnostic '" + names[k] + "' has a count of " + std::to_string(c[k]));
      d.restore(k, t[k], v[k], c[k]);
    }
    const auto vnames = lines(core.text("diagnostics/vector_names"));
    const auto &vt = core.numbers("diagnostics/vector_time"), &vv = core.numbers("diagnostics/vector_values");
    const auto &vc = core.integers("diagnostics/vector_count"), &vlen = core.integers("diagnostics/vector_length");
    const std::size_t nv = d.vectors().size();
    if (vnames.size() != nv || vt.size() != nv || vc.size() != nv || vlen.size() != nv)
      throw core.error("the checkpoint's vector diagnostics are not the ones this scene publishes");
    std::size_t at = 0;
    for (std::size_t k = 0; k < nv; ++k) {
      const auto& s = d.vectors()[k];
      const auto len = static_cast<std::size_t>(vlen[k]);
      if (s.name() != vnames[k] || len != s.values.size() || at + len > vv.size())
        throw core.error("vector diagnostic '" + vnames[k] + "' is not this scene's (name or length)");
      if (!counted(vc[k]))
        throw core.error("vector diagnostic '" + vnames[k] + "' has a count of " + std::to_string(vc[k]));
      d.restore_vector(k, vt[k],
                       std::vector<double>(vv.begin() + static_cast<std::ptrdiff_t>(at),
                                           vv.begin() + static_cast<std::ptrdiff_t>(at + len)),
                       vc[k]);
      at += len;
    }
  }
  last_checkpoint_step_ = step_;
  // Later checkpoints take turns with the run's earlier ones in its folder
  // (those up to the restart; a killed run's later ones are rewritten, to
  // the same bits, as the run reaches them).
  {
    std::error_code ec;
    std::vector<std::pair<long long, fs::path>> earlier;
    for (const auto& e : fs::directory_iterator(settings_.output_dir, ec)) {
      const std::string name = e.path().filename().string();
      long long s = -1;
      char tail = 0;
      if (name.size() == 24 && std::sscanf(name.c_str(), "checkpoint_%10lld.h%c", &s, &tail) == 2 && tail == '5' &&
          s <= step_ && settings_.output->owns(name))  // (only the run's own: `keep` removes them)
        earlier.emplace_back(s, e.path());
    }
    std::sort(earlier.begin(), earlier.end());
    for (const auto& [s, p] : earlier) checkpoints_.push_back(settings_.output_dir / p.filename());
  }
  set_up_ = true;
  if (!options_.quiet)
    std::cout << "restarted from " << fname << " at step " << step_ << " (t = " << number_text(time_) << " s)\n";
  // A new end_time: the run's folder records it where its scene is.
  if (continuing_run_ && !extended_from_.empty()) {
    const std::string now = "end_time: " + number_text(settings_.end_time) + " s";
    std::ofstream f(settings_.output_file("scenario.resolved.yaml"), std::ios::app);
    f << "# restarted from " << file.filename().string() << " at t = " << number_text(time_) << " s with simulation."
      << now << " (the scene above has another)\n";
    if (!f) throw RunError("cannot write " + (settings_.output_dir / "scenario.resolved.yaml").string());
    if (!options_.quiet) std::cout << "the run goes on to " << now << "\n";
  }
}

}  // namespace granflow
