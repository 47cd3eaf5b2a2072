// granflow study: a sweep over numerical settings, each point's cost and its
// error against the grid's most accurate point (issue 15).
//
// The runs are the sweep's (granflow sweep, same options and folder layout,
// resumable). The most accurate setting is the first value of every --vary:
// the user lists each axis from most to least accurate, so point 0 is the
// reference. Per point, from its series.csv against the reference's (the
// point's series interpolated linearly onto the reference's times, over the
// times both cover, rows with a value that is not a number skipped):
//   max_overlap      the largest overlap the watchdog saw (fraction of a radius)
//   energy_rms       RMS of (E_k - E_k,ref) over the mean E_k,ref
//   mixing_rms       RMS difference of the mixing index (the first
//                    <component>.mixing_index column)
//   height_rms_<s>   RMS difference of species s's mean height in the bed
//                    (the same component's mean_height_<s>, a fraction of the bed)
//   same_outcome     the final classification equals the reference's
//   probe_e          the normal restitution of a probe collision: a head-on
//                    pair of the scene's first species (the first radius its
//                    insertion names, else 55 um) at 0.1 m/s, with the
//                    point's contact law, integrator and time step, in a
//                    large box without gravity, the mean over 16 places in a
//                    step where the contact begins; probe_e_error against the
//                    contact block's `restitution` where it has one, else
//                    against point 0's probe
// and its cost (wall time, particle-steps/s) from the sweep. A point is on
// the Pareto front when no other point is both cheaper and closer (wall
// time against mixing_rms). Writes DIR/study.csv, DIR/study.md and
// DIR/study.svg (error against cost, the front joined); tools/render.py
// study DIR draws the same as a PNG.
#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "granflow/errors.hpp"
#include "granflow/plugin_loader.hpp"
#include "granflow/registry.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"
#include "sweep.hpp"

namespace granflow {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> read_csv_file(const fs::path& file) {
  std::ifstream f(file);
  if (!f) throw RunError("cannot read " + file.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> row;
    std::string cell;
    bool quoted = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const char c = line[k];
      if (quoted) {
        if (c == '"' && k + 1 < line.size() && line[k + 1] == '"')
          cell += '"', ++k;
        else if (c == '"')
          quoted = false;
        else
          cell += c;
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        row.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    row.push_back(cell);
    rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

struct Series {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
};

double to_number(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : NAN;
  } catch (const std::exception&) {
    return NAN;
  }
}

Series read_series(const fs::path& file) {
  const auto rows = read_csv_file(file);
  Series s;
  if (rows.empty()) throw RunError(file.string() + " is empty");
  s.names = rows[0];
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::vector<double> v;
    v.reserve(rows[r].size());
    for (const auto& c : rows[r]) v.push_back(to_number(c));
    s.rows.push_back(std::move(v));
  }
  return s;
}

// (time, value) of one column, rows where either is not a number skipped.
std::vector<std::pair<double, double>> samples(const Series& s, int col) {
  std::vector<std::pair<double, double>> out;
  const int tcol = s.column("time");
  if (col < 0 || tcol < 0) return out;
  for (const auto& r : s.rows) {
    if (static_cast<int>(r.size()) <= std::max(col, tcol)) continue;
    const double t = r[static_cast<std::size_t>(tcol)], v = r[static_cast<std::size_t>(col)];
    if (std::isfinite(t) && std::isfinite(v)) out.emplace_back(t, v);
  }
  return out;
}

double interpolate(const std::vector<std::pair<double, double>>& s, double t) {
  auto it =
      std::lower_bound(s.begin(), s.end(), t, [](const std::pair<double, double>& a, double b) { return a.first < b; });
  if (it == s.end()) return NAN;
  if (it->first == t || it == s.begin()) return it->first == t ? it->second : NAN;
  const auto& [t1, v1] = *it;
  const auto& [t0, v0] = *(it - 1);
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

// RMS of (point - reference) / scale over the reference's times that the
// point covers; NaN when they share none.
double rms_difference(const std::vector<std::pair<double, double>>& ref,
                      const std::vector<std::pair<double, double>>& pt, double scale) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [t, v] : ref) {
    const double p = interpolate(pt, t);
    if (!std::isfinite(p)) continue;
    sum += (p - v) * (p - v);
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) / scale : NAN;
}

std::string text(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

struct Row {
  std::vector<std::string> values;  // one per axis
  std::string name, status, outcome, folder;
  double wall = NAN, rate = NAN, max_overlap = NAN, energy_rms = NAN, mixing_rms = NAN, probe_e = NAN,
         probe_error = NAN, probe_nominal = NAN;
  std::map<std::string, double> height_rms;
  bool same_outcome = false, pareto = false;
};

// The component whose mixing index the study compares: the first column
// named <component>.mixing_index.
std::string classifier(const Series& s) {
  const std::string suffix = ".mixing_index";
  for (const auto& n : s.names)
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      return n.substr(0, n.size() - suffix.size());
  return "";
}

// The first `radius` under a node (depth first), as written ("55 um").
const YNode* first_radius(const YNode& n) {
  if (n.is_map()) {
    for (const auto& e : n.entries) {
      if (e.key == "radius" && e.node.is_scalar()) return &e.node;
      if (const YNode* r = first_radius(e.node)) return r;
    }
  } else if (n.is_sequence()) {
    for (const auto& i : n.items)
      if (const YNode* r = first_radius(i)) return r;
  }
  return nullptr;
}

YNode scalar_node(const std::string& v) {
  YNode n;
  n.kind = YNode::Kind::Scalar;
  n.scalar = v;
  return n;
}

struct Probe {
  double e = NAN, nominal = NAN;
};

// A head-on pair with the point's contact law and integrator at its time
// step, from the run's scenario.resolved.yaml; run until the pair has met
// and parted (at most 10^6 steps); e is the mean over start phases.
Probe probe_collision(const fs::path& resolved_file, const SweepContext& context) {
  Probe out;
  const Scenario run = load_scenario(resolved_file);
  Registry reg;
  PluginLoader loader(reg);
  for (const auto& d : context.plugin_paths) loader.add_search_dir(d);
  for (const auto& d : context.config.plugin_paths) loader.add_search_dir(d);
  const ResolvedScenario rr = resolve_scenario(run, reg, loader);
  const YNode* comps = run.root.find("components");
  const YNode* species = run.root.find("species");
  const YNode* sim = run.root.find("simulation");
  if (!comps || !species || !sim || !species->is_map() || species->entries.empty()) return out;
  std::string contact, integrator, radius = "55 um";
  for (const auto& c : rr.components) {
    if (!c.enabled || !c.info) continue;
    if (c.info->family == Family::contact && contact.empty()) contact = c.instance;
    if (c.info->family == Family::integrator && integrator.empty()) integrator = c.instance;
    if (c.info->family == Family::insertion && radius == "55 um")
      if (const YNode* n = comps->find(c.instance))
        if (const YNode* r = first_radius(*n)) radius = r->scalar;
  }
  if (contact.empty() || integrator.empty()) return out;
  const YNode* law = comps->find(contact);
  if (const YNode* e = law->find("restitution"); e && e->is_scalar()) out.nominal = std::stod(e->scalar);
  const std::string sp = species->entries.front().key;
  const double dt = rr.settings.time_step;
  // The scene's own blocks copied in: the species, the law (its pair and
  // wall lists included: the box gives the walls their names) and the
  // integrator; the pair closing at 0.1 m/s.
  YNode root;
  root.kind = YNode::Kind::Map;
  YNode simulation;
  simulation.kind = YNode::Kind::Map;
  simulation.entries.push_back({"time_step", {}, *sim->find("time_step")});
  simulation.entries.push_back({"end_time", {}, scalar_node("1")});
  simulation.entries.push_back({"allow_large_time_step", {}, scalar_node("true")});
  root.entries.push_back({"simulation", {}, simulation});
  root.entries.push_back({"species", {}, *species});
  YNode components;
  components.kind = YNode::Kind::Map;
  components.entries.push_back(
      {"box", {}, parse_yaml_text("{type: box, lo: [-5 mm, -5 mm, -5 mm], hi: [5 mm, 5 mm, 5 mm]}", "probe")});
  components.entries.push_back({contact, {}, *law});
  components.entries.push_back({integrator, {}, *comps->find(integrator)});
  components.entries.push_back(
      {"probe",
       {},
       parse_yaml_text("{type: particle_list, particles: [{species: " + sp + ", radius: " + radius + ", position: [-" +
                           radius + ", 0, 0], velocity: [0.05, 0, 0]}, {species: " + sp + ", radius: " + radius +
                           ", position: [" + radius + ", 0, 0], velocity: [-0.05, 0, 0]}]}",
                       "probe")});
  root.entries.push_back({"components", {}, components});
  Scenario probe = load_scenario_text(to_yaml(root), "probe.yaml", resolved_file.parent_path());
  Registry reg2;
  PluginLoader loader2(reg2);
  for (const auto& d : context.plugin_paths) loader2.add_search_dir(d);
  for (const auto& d : context.config.plugin_paths) loader2.add_search_dir(d);
  const ResolvedScenario pr = resolve_scenario(probe, reg2, loader2);
  // Where in a step the contact begins moves e a lot (by up to 0.006 at
  // e = 0.97 and t_c/10, docs/accuracy.md): the mean over 16 start phases,
  // the pair 2 + (k + 1/2)/16 steps apart (the positions above touch exactly).
  constexpr int kPhases = 16;
  double sum = 0;
  for (int phase = 0; phase < kPhases; ++phase) {
    Simulation simu(probe, pr);
    simu.setup_only();
    auto& P = simu.state().particles;
    const double gap = 0.1 * dt * (2 + (phase + 0.5) / kPhases);
    P.position()[0].x() -= 0.5 * gap;
    P.position()[1].x() += 0.5 * gap;
    const double touch = P.radius()[0] + P.radius()[1];
    bool met = false, parted = false;
    for (int k = 0; k < 1000000 && !parted; ++k) {
      simu.advance(1);
      const double d = P.position()[1].x() - P.position()[0].x();
      met = met || d < touch;
      if (met && d > touch) {
        sum += -(P.velocity()[0].x() - P.velocity()[1].x()) / 0.1;
        parted = true;
      }
    }
    if (!parted) return out;
  }
  out.e = sum / kPhases;
  return out;
}

void write_svg(const fs::path& file, const std::string& title, const std::vector<Row>& rows) {
  std::vector<const Row*> pts;
  for (const auto& r : rows)
    if (std::isfinite(r.wall) && std::isfinite(r.mixing_rms) && r.wall > 0) pts.push_back(&r);
  const double W = 640, H = 440, L = 80, R = 20, T = 40, B = 60;
  std::ofstream f(file);
  f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "'>\n"
    << "<rect width='100%' height='100%' fill='white'/>\n"
    << "<text x='" << W / 2 << "' y='22' text-anchor='middle' font-family='sans-serif' font-size='14'>" << title
    << "</text>\n";
  if (pts.empty()) {
    f << "<text x='" << W / 2 << "' y='" << H / 2
      << "' text-anchor='middle' font-family='sans-serif'>no finished point with a mixing index</text>\n</svg>\n";
    return;
  }
  // Error on a log axis: the reference's 0 is drawn at the bottom edge.
  double c0 = INFINITY, c1 = 0, e0 = INFINITY, e1 = 0;
  for (const Row* p : pts) {
    c0 = std::min(c0, p->wall), c1 = std::max(c1, p->wall);
    if (p->mixing_rms > 0) e0 = std::min(e0, p->mixing_rms), e1 = std::max(e1, p->mixing_rms);
  }
  if (!(e1 > 0)) e0 = 1e-3, e1 = 1e-2;
  const double lc0 = std::log10(c0) - 0.1, lc1 = std::log10(c1) + 0.1;
  const double le0 = std::log10(e0) - 0.3, le1 = std::log10(e1) + 0.2;
  auto X = [&](double c) { return L + (std::log10(c) - lc0) / (lc1 - lc0) * (W - L - R); };
  auto Y = [&](double e) {
    const double le = e > 0 ? std::log10(e) : le0;
    return H - B - (le - le0) / (le1 - le0) * (H - T - B);
  };
  f << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='black'/>\n"
    << "<text x='" << (L + W - R) / 2 << "' y='" << H - 15
    << "' text-anchor='middle' font-family='sans-serif' font-size='12'>wall time [s] (log)</text>\n"
    << "<text x='18' y='" << (T + H - B) / 2 << "' transform='rotate(-90 18," << (T + H - B) / 2
    << ")' text-anchor='middle' font-family='sans-serif' font-size='12'>RMS difference of the mixing index from point "
       "0 (log; 0 at the bottom)</text>\n";
  std::vector<const Row*> front;
  for (const Row* p : pts)
    if (p->pareto) front.push_back(p);
  std::sort(front.begin(), front.end(), [](const Row* a, const Row* b) { return a->wall < b->wall; });
  f << "<polyline fill='none' stroke='#d62728' stroke-width='1.5' points='";
  for (const Row* p : front) f << X(p->wall) << "," << Y(p->mixing_rms) << " ";
  f << "'/>\n";
  for (const Row* p : pts) {
    f << "<circle cx='" << X(p->wall) << "' cy='" << Y(p->mixing_rms) << "' r='5' fill='"
      << (p->pareto ? "#d62728" : "#7f7f7f") << "'/>\n"
      << "<text x='" << X(p->wall) + 7 << "' y='" << Y(p->mixing_rms) - 6
      << "' font-family='sans-serif' font-size='10'>" << p->name.substr(0, p->name.find('_')) << "</text>\n";
  }
  f << "</svg>\n";
}

}  // namespace

int cmd_study(const std::vector<std::string>& args, const SweepContext& context) {
  // The runs: a sweep, in runs/study-<scene> unless --output says otherwise.
  std::vector<std::string> sweep_args = args;
  fs::path out, scene;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--output" && i + 1 < args.size()) out = args[i + 1];
    if (args[i] == "--vary" || args[i] == "--output" || args[i] == "--jobs" || args[i] == "--threads" ||
        args[i] == "--keep") {
      ++i;
      continue;
    }
    if (!args[i].empty() && args[i][0] != '-' && scene.empty()) scene = args[i];
  }
  if (out.empty() && !scene.empty()) {
    out = fs::path("runs") / ("study-" + scene.stem().string());
    sweep_args.insert(sweep_args.end(), {"--output", out.string()});
  }
  const int rc = cmd_sweep(sweep_args, context);
  if (rc >= 128) return rc;  // stopped by a signal: nothing to study yet

  const auto table = read_csv_file(out / "sweep.csv");
  if (table.size() < 2) throw RunError((out / "sweep.csv").string() + " holds no point");
  const auto& head = table[0];
  auto col = [&](const std::string& n) {
    const auto it = std::find(head.begin(), head.end(), n);
    if (it == head.end()) throw RunError((out / "sweep.csv").string() + " has no column " + n);
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t c_status = col("status"), c_outcome = col("outcome"), c_wall = col("wall_s"),
                    c_rate = col("particle_steps_per_s"), c_folder = col("folder");
  const std::vector<std::string> axes(head.begin() + 1, head.begin() + static_cast<std::ptrdiff_t>(c_status));
  std::vector<Row> rows;
  for (std::size_t r = 1; r < table.size(); ++r) {
    const auto& t = table[r];
    if (t.size() != head.size()) continue;
    Row row;
    row.name = t[0];
    row.values.assign(t.begin() + 1, t.begin() + static_cast<std::ptrdiff_t>(c_status));
    row.status = t[c_status], row.outcome = t[c_outcome], row.folder = t[c_folder];
    row.wall = to_number(t[c_wall]), row.rate = to_number(t[c_rate]);
    rows.push_back(std::move(row));
  }

  // The reference: point 0, every axis at its first (most accurate) value.
  const Row& ref = rows.front();
  if (ref.status != "done")
    throw RunError("the study's reference, point " + ref.name +
                   " (every --vary at its first value), did not finish; nothing to compare with");
  if (!fs::exists(out / ref.folder / "series.csv"))
    throw RunError("the study's reference, point " + ref.name +
                   ", wrote no series.csv: a study compares time "
                   "series, so the scene needs a scalar_series component (and a watchdog and a segregation "
                   "analysis for the overlap and mixing errors)");
  const Series rs = read_series(out / ref.folder / "series.csv");
  const std::string who = classifier(rs);
  std::vector<std::string> species;
  for (const auto& n : rs.names)
    if (!who.empty() && n.rfind(who + ".mean_height_", 0) == 0) species.push_back(n.substr(who.size() + 13));
  const auto ref_energy = samples(rs, rs.column("kinetic_energy"));
  double mean_energy = 0;
  for (const auto& s : ref_energy) mean_energy += s.second / static_cast<double>(ref_energy.size());

  for (auto& row : rows) {
    if (row.status != "done") continue;
    if (!fs::exists(out / row.folder / "series.csv")) {
      std::cout << "study: " << row.name << " wrote no series.csv; its errors are left empty\n";
      continue;
    }
    const Series s = read_series(out / row.folder / "series.csv");
    const auto overlap = samples(s, s.column("watchdog.max_overlap"));
    for (const auto& o : overlap)
      row.max_overlap = std::isfinite(row.max_overlap) ? std::max(row.max_overlap, o.second) : o.second;
    if (mean_energy > 0)
      row.energy_rms = rms_difference(ref_energy, samples(s, s.column("kinetic_energy")), mean_energy);
    if (!who.empty()) {
      row.mixing_rms =
          rms_difference(samples(rs, rs.column(who + ".mixing_index")), samples(s, s.column(who + ".mixing_index")), 1);
      for (const auto& sp : species) {
        const std::string n = who + ".mean_height_" + sp;
        row.height_rms[sp] = rms_difference(samples(rs, rs.column(n)), samples(s, s.column(n)), 1);
      }
    }
    row.same_outcome = !ref.outcome.empty() && row.outcome == ref.outcome;
  }
  for (auto& row : rows) {
    if (row.status != "done" || !fs::exists(out / row.folder / "scenario.resolved.yaml")) continue;
    try {
      const Probe pr = probe_collision(out / row.folder / "scenario.resolved.yaml", context);
      row.probe_e = pr.e, row.probe_nominal = pr.nominal;
    } catch (const std::exception& e) {
      std::cout << "study: no probe collision for " << row.name << ": " << e.what() << "\n";
    }
  }
  for (auto& row : rows)
    row.probe_error = std::isfinite(row.probe_nominal) ? row.probe_e - row.probe_nominal : row.probe_e - ref.probe_e;
  for (auto& a : rows) {
    if (a.status != "done" || !std::isfinite(a.wall) || !std::isfinite(a.mixing_rms)) continue;
    a.pareto = std::none_of(rows.begin(), rows.end(), [&](const Row& b) {
      return &b != &a && b.status == "done" && b.wall <= a.wall && b.mixing_rms <= a.mixing_rms &&
             (b.wall < a.wall || b.mixing_rms < a.mixing_rms);
    });
  }

  {
    std::ofstream f(out / "study.csv");
    f << "point";
    for (const auto& a : axes) f << "," << a;
    f << ",status,wall_s,particle_steps_per_s,max_overlap,energy_rms,mixing_rms";
    for (const auto& sp : species) f << ",height_rms_" << sp;
    f << ",probe_e,probe_e_error,outcome,same_outcome,pareto\n";
    for (const auto& r : rows) {
      f << r.name;
      for (const auto& v : r.values) f << ",\"" << v << "\"";
      f << "," << r.status << "," << text(r.wall) << "," << text(r.rate) << "," << text(r.max_overlap) << ","
        << text(r.energy_rms) << "," << text(r.mixing_rms);
      for (const auto& sp : species) f << "," << text(r.height_rms.count(sp) ? r.height_rms.at(sp) : NAN);
      f << "," << text(r.probe_e) << "," << text(r.probe_error);
      f << "," << r.outcome << "," << (r.status == "done" ? (r.same_outcome ? "yes" : "no") : "") << ","
        << (r.pareto ? "yes" : "no") << "\n";
    }
  }
  {
    std::ofstream f(out / "study.md");
    f << "Study of " << scene.string() << " (" << rows.size()
      << " points; errors against point 0, every axis at its first value; "
         "mixing_rms and height_rms: RMS differences over time; energy_rms: of the kinetic energy, over its mean)\n\n|";
    for (const auto& a : axes) f << " " << a << " |";
    f << " wall [s] | particle-steps/s | max overlap | energy_rms | mixing_rms |";
    for (const auto& sp : species) f << " height_rms " << sp << " |";
    f << " probe e | probe e error | outcome | same | Pareto |\n|";
    for (std::size_t k = 0; k < axes.size() + 10 + species.size(); ++k) f << "---|";
    f << "\n";
    for (const auto& r : rows) {
      f << "|";
      for (const auto& v : r.values) f << " " << v << " |";
      f << " " << text(r.wall) << " | " << text(r.rate) << " | " << text(r.max_overlap) << " | " << text(r.energy_rms)
        << " | " << text(r.mixing_rms) << " |";
      for (const auto& sp : species) f << " " << text(r.height_rms.count(sp) ? r.height_rms.at(sp) : NAN) << " |";
      f << " " << text(r.probe_e) << " | " << text(r.probe_error) << " |";
      f << " " << (r.status == "done" ? r.outcome : r.status) << " | "
        << (r.status == "done" ? (r.same_outcome ? "yes" : "no") : "") << " | " << (r.pareto ? "yes" : "") << " |\n";
    }
  }
  write_svg(out / "study.svg", "error against cost: " + scene.filename().string(), rows);
  std::cout << "study: " << (out / "study.csv").string() << ", " << (out / "study.md").string() << ", "
            << (out / "study.svg").string() << " (a PNG: python3 tools/render.py study " << out.string() << ")\n";
  return rc;
}

}  // namespace granflow
