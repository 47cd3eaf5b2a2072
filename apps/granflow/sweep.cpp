// granflow sweep: one scene over the grid of every --vary's values, several
// runs at once, resumable, the runs' results in one CSV and, when the runs
// shake a vibrating box and classify segregation, a phase diagram.
//
// Each point of the grid is `granflow run SCENE --set KEY=VALUE ...` in a
// process of its own (a run that fails or is killed takes no other with
// it), in DIR/<point>/, its output in DIR/logs/<point>.log. Every point is
// validated before the first run starts, so a bad value fails in seconds,
// not hours in. A finished run (its timing.txt holds the performance line)
// is not run again; an unfinished one continues from its latest checkpoint
// (--restart) or, without one, starts over. DIR/sweep.yaml records the scene
// and the grid: a sweep resumes only into a folder of the same sweep.
//
// --keep KEEP: each finished point's small result files (kKeptFiles and its
// log; no snapshots or checkpoints) are copied to KEEP/<point>/, with
// sweep.csv and the phase diagram, so that they can be committed; a sweep
// that finds a point finished in KEEP and not in DIR copies it back and does
// not run it. That is how a sweep longer than a machine's life goes on from
// a clone: the runs of one sitting are kept, the next sitting runs the rest.
// A kept point counts only when its resolved scene is the point's, line for
// line (else the sweep refuses, naming the line).
#include "sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "granflow/plugin_loader.hpp"
#include "granflow/scenario.hpp"
#include "granflow/simulation.hpp"
#include "cli_numbers.hpp"

extern char** environ;

namespace granflow {

namespace fs = std::filesystem;

namespace {
std::string trimmed(const std::string& v) {
  const auto b = v.find_first_not_of(' '), e = v.find_last_not_of(' ');
  return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
}
}  // namespace

std::vector<std::string> split_sweep_values(const std::string& values) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : values) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (auto& v : out) v = trimmed(v);
  return out;
}

namespace {

// One --vary: a key and its values, or several keys that move together
// (--vary 'components.contact.stiffness,simulation.time_step=20:2.08e-6,200:6.58e-7'),
// each value then holding one part per key, split at ':'.
struct Axis {
  std::string key;                              // as given: components.box.frequency, or KEY1,KEY2
  std::vector<std::string> keys;                // the key, or each linked key
  std::vector<std::string> values;              // as given
  std::vector<std::vector<std::string>> parts;  // per value, one part per key
};

struct Point {
  std::string name;                      // 03_frequency=75Hz_gamma=9
  std::vector<std::string> assignments;  // KEY=VALUE, one per axis
  std::vector<std::string> values;
  double frequency = NAN, gamma = NAN;  // of the scene's vibrating box, when it has one
  double memory = 0;                    // the run's planned memory [bytes]
  std::string scene_text;               // the resolved scene (scenario.resolved.yaml's, without its # lines)
  // results
  std::string status = "pending";  // pending, done, failed (exit code)
  std::string outcome, final_state_time, mixing_index, wall, rate;
};

// A name a folder can have: letters, digits and . _ - = + kept, the rest dropped.
std::string folder_part(const std::string& s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '=' || c == '+')
      out += c;
    else if (c == ',' || c == '/')
      out += '_';
  return out;
}

std::string last_part(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// key = value lines of a file (segregation.txt).
std::map<std::string, std::string> key_values(const fs::path& file) {
  std::map<std::string, std::string> kv;
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line)) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos && line[0] != '#') kv[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return kv;
}

// The wall time and the rate over every segment of a run (a run the sweep
// continued from a checkpoint has several), from its log: each segment's
// `performance:` line (particles x steps in seconds of step loop) and the
// sweep's own line after it ends. A continued run's last segment prints
// what all its legs cost (`run wall time:`, from the checkpoints' clocks);
// that figure wins, since a segment that died with its machine logged no
// end line ("unknown" reads as 0: the segments' sum then).
constexpr const char* kSegmentEnd = "== sweep: the run's process ended after ";
constexpr const char* kRunWall = "run wall time: ";

void read_log(const fs::path& log, Point& p) {
  std::ifstream f(log);
  std::string line;
  double particle_steps = 0, loop = 0, wall = 0, run_wall = 0;
  while (std::getline(f, line)) {
    if (line.starts_with(kRunWall)) run_wall = std::strtod(line.c_str() + std::strlen(kRunWall), nullptr);
    if (line.starts_with("performance: ")) {
      // (the loop time from the rate, which is computed from it unrounded)
      double n = 0, steps = 0, secs = 0, rate = 0;
      if (std::sscanf(line.c_str(), "performance: %lf particles x %lf steps in %lf s (step loop) = %lf", &n, &steps,
                      &secs, &rate) == 4 &&
          rate > 0)
        particle_steps += n * steps, loop += n * steps / rate;
    } else if (line.starts_with(kSegmentEnd)) {
      wall += std::strtod(line.c_str() + std::strlen(kSegmentEnd), nullptr);
    }
  }
  if (run_wall > 0) wall = run_wall;
  p.wall = wall > 0 ? number(wall) : "";
  p.rate = loop > 0 ? number(particle_steps / loop) : "";
}

// From a finished run's folder: the outcome, its time and index
// (segregation.txt, when the scene classifies). False when the run has not
// finished (its timing.txt, written last, has no performance line).
bool read_results(const fs::path& dir, Point& p) {
  std::ifstream t(dir / "timing.txt");
  std::string line;
  bool finished = false;
  while (std::getline(t, line)) finished = finished || line.starts_with("performance:");
  if (!finished) return false;
  const auto kv = key_values(dir / "segregation.txt");
  auto get = [&](const char* k) {
    auto it = kv.find(k);
    return it == kv.end() ? std::string() : it->second;
  };
  p.outcome = get("outcome");
  p.final_state_time = get("final_state_time");
  p.mixing_index = get("mixing_index");
  return true;
}

// SIGTERM, SIGINT or SIGHUP while the runs go on: the sweep stops its runs
// (the same signal to each), waits for them and exits, so that no run goes
// on writing into the folder unwatched (a later sweep would start a second
// one there). The stop signals and SIGCHLD are blocked while the sweep
// runs and taken with sigwaitinfo, so one that comes at any moment, even
// just before the sweep starts to wait, is pending and not lost (a handler
// and a blocking waitpid left a window where it was noticed only when a run
// ended, hours later). The runs start with the mask the sweep had. A stop
// signal the sweep was started ignoring (SIGHUP under nohup, SIGINT in a
// background job) stays ignored, by the sweep and so by its runs.
class SweepSignals {
 public:
  static constexpr int kStop[] = {SIGTERM, SIGINT, SIGHUP};
  SweepSignals() {
    sigemptyset(&stop_);
    for (int sig : kStop) {
      struct sigaction now {};
      if (sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
      sigaddset(&stop_, sig);
    }
    wake_ = stop_;
    sigaddset(&wake_, SIGCHLD);
    sigprocmask(SIG_BLOCK, &wake_, &before_);
  }
  ~SweepSignals() {
    // (a stop signal still pending would end the process once unblocked)
    const timespec now{0, 0};
    while (sigtimedwait(&stop_, nullptr, &now) > 0) {}
    sigprocmask(SIG_SETMASK, &before_, nullptr);
  }
  SweepSignals(const SweepSignals&) = delete;
  SweepSignals& operator=(const SweepSignals&) = delete;
  const sigset_t& before() const { return before_; }
  // A stop signal already pending (taken), or 0.
  int stop_pending() const {
    const timespec now{0, 0};
    const int sig = sigtimedwait(&stop_, nullptr, &now);
    return sig > 0 ? sig : 0;
  }
  // Waits for a run to end (0) or a stop signal (the signal).
  int wait() const {
    for (;;) {
      const int sig = sigwaitinfo(&wake_, nullptr);
      if (sig == SIGCHLD) return 0;
      if (sig > 0) return sig;
      if (errno != EINTR) throw RunError(std::string("waiting for the sweep's runs: ") + std::strerror(errno));
    }
  }

 private:
  sigset_t stop_{}, wake_{}, before_{};
};

// The files of a finished point that --keep copies: what sweep.csv, the
// phase diagram and tools/render.py's curves are made from.
const char* const kKeptFiles[] = {"scenario.resolved.yaml", "timing.txt", "segregation.txt", "series.csv"};

// A text without its lines that start with '#' (the provenance header of
// scenario.resolved.yaml and the notes a restart appends).
std::vector<std::string> without_comments(std::istream& in) {
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (l.empty() || l[0] != '#') out.push_back(l);
  return out;
}

// Copies a file through FILE.tmp and a rename, so that an interrupted copy
// never leaves a half file under the final name.
void copy_whole(const fs::path& from, const fs::path& to) {
  const fs::path tmp = to.string() + ".tmp";
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, to);
}

// Copies a finished point's kept files and its log between a sweep folder
// and a --keep folder (either way).
void copy_point(const fs::path& from, const fs::path& to, const std::string& name) {
  fs::create_directories(to / name);
  fs::create_directories(to / "logs");
  for (const char* f : kKeptFiles)
    if (fs::exists(from / name / f)) copy_whole(from / name / f, to / name / f);
  const fs::path log = fs::path("logs") / (name + ".log");
  if (fs::exists(from / log)) copy_whole(from / log, to / log);
}

// Whether the point in KEEP/<name> was run from this point's scene: throws,
// naming the first line that differs, when it was not.
void check_kept_scene(const fs::path& keep, const Point& p) {
  const fs::path file = keep / p.name / "scenario.resolved.yaml";
  std::ifstream f(file);
  if (!f)
    throw InputError({}, file.string() + " is missing: the kept point " + p.name +
                             " cannot be checked against its scene; remove " + (keep / p.name).string() +
                             " to run it again");
  std::istringstream now_text(p.scene_text);
  const auto was = without_comments(f), now = without_comments(now_text);
  if (was == now) return;
  std::size_t i = 0;
  while (i < was.size() && i < now.size() && was[i] == now[i]) ++i;
  throw InputError({}, "the kept point " + (keep / p.name).string() + " was run from another scene: line " +
                           std::to_string(i + 1) + " (without # lines) of its scenario.resolved.yaml is " +
                           (i < was.size() ? "'" + was[i] + "'" : "missing") + ", this point's is " +
                           (i < now.size() ? "'" + now[i] + "'" : "missing") +
                           "; give another --keep folder, or remove that point's folder to run it again");
}

// The latest checkpoint of a run folder ("" when none).
fs::path latest_checkpoint(const fs::path& dir) {
  fs::path best;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.starts_with("checkpoint_") && n.ends_with(".h5") && (best.empty() || n > best.filename().string()))
      best = e.path();
  }
  return best;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_csv(const fs::path& file, const std::vector<Axis>& axes, const std::vector<Point>& points) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << "point";
    for (const auto& a : axes)
      for (const auto& k : a.keys) f << "," << csv_field(k);
    f << ",status,outcome,final_state_time_s,mixing_index,wall_s,particle_steps_per_s,frequency_Hz,gamma,folder\n";
    for (const auto& p : points) {
      f << csv_field(p.name);
      for (const auto& v : p.values) f << "," << csv_field(v);
      f << "," << csv_field(p.status) << "," << p.outcome << "," << p.final_state_time << "," << p.mixing_index << ","
        << p.wall << "," << p.rate << "," << number(p.frequency) << "," << number(p.gamma) << "," << csv_field(p.name)
        << "\n";
    }
    if (!f) throw RunError("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

// Ticks at 1, 2 or 5 times a power of ten, about five over [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double span = hi - lo, raw = span / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(v);
  return t;
}

std::string xml_text(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

// Gamma against frequency, a marker per outcome (SVG: no plotting library).
void write_phase_diagram(const fs::path& file, const std::string& title, const std::vector<Point>& points) {
  double f0 = INFINITY, f1 = -INFINITY, g0 = INFINITY, g1 = -INFINITY;
  for (const auto& p : points) f0 = std::min(f0, p.frequency), f1 = std::max(f1, p.frequency);
  for (const auto& p : points) g0 = std::min(g0, p.gamma), g1 = std::max(g1, p.gamma);
  auto widen = [](double& lo, double& hi) {
    const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(1.0, 0.2 * std::fabs(lo));
    lo -= pad, hi += pad;
  };
  widen(f0, f1), widen(g0, g1);
  const double W = 700, H = 440, L = 70, R = 170, T = 40, B = 60;
  auto X = [&](double f) { return L + (f - f0) / (f1 - f0) * (W - L - R); };
  auto Y = [&](double g) { return H - B - (g - g0) / (g1 - g0) * (H - T - B); };
  struct Style {
    const char* outcome;
    const char* label;
    const char* colour;
  };
  const Style styles[] = {{"top", "heavy on top", "#c0392b"},
                          {"middle", "sandwich (heavy in the middle)", "#e67e22"},
                          {"bottom", "heavy at the bottom", "#2471a3"},
                          {"mixed", "mixed", "#7f8c8d"},
                          {"", "no outcome (failed or unfinished)", "#000000"}};
  auto marker = [&](std::ostream& o, const std::string& outcome, double x, double y) {
    const Style* s = &styles[4];
    for (const auto& st : styles)
      if (outcome == st.outcome) s = &st;
    const std::string c = s->colour;
    if (outcome == "top")
      o << "<polygon points='" << x << "," << y - 7 << " " << x - 6 << "," << y + 5 << " " << x + 6 << "," << y + 5
        << "' fill='" << c << "'/>\n";
    else if (outcome == "bottom")
      o << "<polygon points='" << x << "," << y + 7 << " " << x - 6 << "," << y - 5 << " " << x + 6 << "," << y - 5
        << "' fill='" << c << "'/>\n";
    else if (outcome == "middle")
      o << "<polygon points='" << x << "," << y - 7 << " " << x + 7 << "," << y << " " << x << "," << y + 7 << " "
        << x - 7 << "," << y << "' fill='" << c << "'/>\n";
    else if (outcome == "mixed")
      o << "<circle cx='" << x << "' cy='" << y << "' r='6' fill='none' stroke='" << c << "' stroke-width='2'/>\n";
    else
      o << "<path d='M" << x - 5 << "," << y - 5 << " L" << x + 5 << "," << y + 5 << " M" << x - 5 << "," << y + 5
        << " L" << x + 5 << "," << y - 5 << "' stroke='" << c << "' stroke-width='2'/>\n";
  };
  std::ofstream o(file);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << L << "' y='22' font-size='14'>" << xml_text(title) << "</text>\n";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='black'/>\n";
  for (double f : ticks(f0, f1))
    o << "<line x1='" << X(f) << "' y1='" << H - B << "' x2='" << X(f) << "' y2='" << H - B + 5
      << "' stroke='black'/><text x='" << X(f) << "' y='" << H - B + 18 << "' text-anchor='middle'>" << number(f)
      << "</text>\n";
  for (double g : ticks(g0, g1))
    o << "<line x1='" << L - 5 << "' y1='" << Y(g) << "' x2='" << L << "' y2='" << Y(g) << "' stroke='black'/><text x='"
      << L - 8 << "' y='" << Y(g) + 4 << "' text-anchor='end'>" << number(g) << "</text>\n";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 18 << "' text-anchor='middle'>frequency f [Hz]</text>\n";
  o << "<text transform='translate(20," << (T + H - B) / 2
    << ") rotate(-90)' text-anchor='middle'>Gamma = A (2 pi f)^2 / g</text>\n";
  for (const auto& p : points) marker(o, p.status == "done" ? p.outcome : "", X(p.frequency), Y(p.gamma));
  double ly = T + 10;
  for (const auto& s : styles) {
    marker(o, s.outcome, W - R + 18, ly);
    o << "<text x='" << W - R + 30 << "' y='" << ly + 4 << "' font-size='10'>" << s.label << "</text>\n";
    ly += 22;
  }
  o << "</svg>\n";
  if (!o) throw RunError("cannot write " + file.string());
}

// The shaking of a resolved scene: its vibrating_box's f and Gamma.
void shaking(const ResolvedScenario& r, Point& p) {
  for (const auto& c : r.components) {
    if (!c.enabled || c.info == nullptr || c.info->name != "vibrating_box") continue;
    p.frequency = c.params.number("frequency");
    const double w = 2 * M_PI * p.frequency, g = c.params.number("g");
    p.gamma = c.params.has("gamma") ? c.params.number("gamma") : c.params.number("amplitude") * w * w / g;
  }
}

// The record of a sweep in its folder, to refuse resuming another sweep there.
std::string sweep_record(const fs::path& scene, const std::vector<Axis>& axes) {
  std::ostringstream s;
  s << "# granflow sweep: the scene and the grid this folder holds (resuming needs the same)\n";
  s << "scene: " << csv_field(fs::absolute(scene).lexically_normal().string()) << "\nvary:\n";
  for (const auto& a : axes) {
    s << "  - key: " << a.key << "\n    values:\n";
    for (const auto& v : a.values) s << "      - \"" << v << "\"\n";
  }
  return s.str();
}

int hardware_cores() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

std::vector<std::string> split_at(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s)
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  for (auto& v : out) v = trimmed(v);
  return out;
}

// KEY=V1,V2,... or KEY1,KEY2=A1:B1,A2:B2,... (linked keys: the k-th value of
// each moves together, e.g. a stiffness and the time step scaled to it).
Axis parse_axis(const std::string& key, const std::string& values, const std::vector<Axis>& before) {
  Axis ax{key, split_at(key, ','), split_sweep_values(values), {}};
  for (const auto& k : ax.keys)
    if (k.empty()) throw InputError({}, "--vary '" + key + "' has an empty key (linked keys: KEY1,KEY2=A1:B1,A2:B2)");
  for (const auto& x : ax.values) {
    if (x.empty()) throw InputError({}, "--vary " + key + " has an empty value in '" + values + "'");
    auto parts = ax.keys.size() == 1 ? std::vector<std::string>{x} : split_at(x, ':');
    if (parts.size() != ax.keys.size())
      throw InputError({}, "--vary " + key + ": the value '" + x + "' has " + std::to_string(parts.size()) +
                               " part(s) for " + std::to_string(ax.keys.size()) +
                               " linked keys; give each value as A:B (one part per key, separated by ':')");
    for (const auto& part : parts)
      if (part.empty()) throw InputError({}, "--vary " + key + " has an empty part in the value '" + x + "'");
    ax.parts.push_back(std::move(parts));
  }
  for (const auto& k : ax.keys) {
    if (std::count(ax.keys.begin(), ax.keys.end(), k) > 1) throw InputError({}, "--vary " + k + " is given twice");
    for (const auto& other : before)
      if (std::find(other.keys.begin(), other.keys.end(), k) != other.keys.end())
        throw InputError({}, "--vary " + k + " is given twice");
  }
  return ax;
}

long parse_count(const std::string& option, const std::string& v, long lo, long hi) {
  const auto n = whole_number(v, lo, hi);
  if (!n)
    throw InputError({}, option + " needs a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                             ", got '" + v + "'");
  return *n;
}

}  // namespace

int cmd_sweep(const std::vector<std::string>& args, const SweepContext& context) {
  fs::path scene, out, keep;
  std::vector<Axis> axes;
  int jobs = 0, threads = 0;
  bool allow_scene_plugins = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto next = [&](const char* what) -> const std::string& {
      if (i + 1 >= args.size()) throw InputError({}, a + " needs " + what);
      return args[++i];
    };
    if (a == "--vary") {
      const std::string& v = next("KEY=V1,V2,...");
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
        throw InputError({}, "--vary '" + v + "' is not KEY=V1,V2,... (e.g. --vary components.box.frequency=25,50,75)");
      axes.push_back(parse_axis(v.substr(0, eq), v.substr(eq + 1), axes));
    } else if (a == "--output") {
      out = next("a folder");
    } else if (a == "--keep") {
      keep = next("a folder");
    } else if (a == "--jobs") {
      jobs = static_cast<int>(parse_count(a, next("a count"), 1, 1024));
    } else if (a == "--threads") {
      threads = static_cast<int>(parse_count(a, next("a count per run"), 1, 1024));
    } else if (a == "--allow-scene-plugins") {
      allow_scene_plugins = true;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError(
          {}, "unknown sweep option '" + a + "' (--vary, --output, --keep, --jobs, --threads, --allow-scene-plugins)");
    } else if (scene.empty()) {
      scene = a;
    } else {
      throw InputError({}, "only one scenario file, got '" + scene.string() + "' and '" + a + "'");
    }
  }
  if (scene.empty()) throw InputError({}, "sweep needs a scenario FILE");
  if (axes.empty()) throw InputError({}, "sweep needs at least one --vary KEY=V1,V2,...");
  if (out.empty()) out = fs::path("runs") / ("sweep-" + scene.stem().string());

  // The grid, first axis slowest.
  std::vector<Point> points;
  std::size_t total = 1;
  for (const auto& ax : axes) total *= ax.values.size();
  if (total > 10000) throw InputError({}, "the grid has " + std::to_string(total) + " points; at most 10000");
  const int width = static_cast<int>(std::to_string(total - 1).size());
  for (std::size_t k = 0; k < total; ++k) {
    Point p;
    char index[16];
    std::snprintf(index, sizeof index, "%0*zu", width, k);
    p.name = index;
    std::size_t rest = k, stride = total;
    for (const auto& ax : axes) {
      stride /= ax.values.size();
      const auto& parts = ax.parts[rest / stride];
      rest %= stride;
      for (std::size_t j = 0; j < ax.keys.size(); ++j) {
        p.values.push_back(parts[j]);
        p.assignments.push_back(ax.keys[j] + "=" + parts[j]);
        p.name += "_" + folder_part(last_part(ax.keys[j]) + "=" + parts[j]);
      }
    }
    points.push_back(std::move(p));
  }

  // Every point validated before anything runs (and its shaking learnt):
  // the scene read once, each point a copy with its values set.
  const Scenario base = load_scenario(scene);
  for (auto& p : points) {
    Registry reg;
    PluginLoader loader(reg);
    for (const auto& d : context.plugin_paths) loader.add_search_dir(d);
    for (const auto& d : context.config.plugin_paths) loader.add_search_dir(d);
    loader.allow_scene_plugins(allow_scene_plugins);
    Scenario sc = base;
    for (const auto& a : p.assignments) set_scenario_value(sc, a, "--vary " + a.substr(0, a.find('=')));
    try {
      ResolvedScenario r = resolve_scenario(sc, reg, loader);
      RunOptions opt;
      opt.memory_limit = context.config.memory_limit;
      opt.disk_reserve = context.config.disk_reserve;
      opt.output_override = out / p.name;
      Simulation sim(sc, r, opt);
      shaking(r, p);
      p.memory = sim.plan().memory_bytes;
      p.scene_text = sim.settings().run_info.scenario_text;
    } catch (const InputError& e) {
      std::string where;
      for (const auto& s : p.assignments) where += (where.empty() ? "" : ", ") + s;
      throw InputError({}, std::string(e.what()) + " (in the sweep's point " + where + ")");
    }
  }

  // Points finished in KEEP: each checked against its point's scene before
  // anything is written.
  std::vector<bool> kept(points.size(), false);
  for (std::size_t k = 0; k < points.size() && !keep.empty(); ++k) {
    Point probe = points[k];
    if (!fs::exists(keep / points[k].name) || !read_results(keep / points[k].name, probe)) continue;
    check_kept_scene(keep, points[k]);
    Point here = points[k];
    if (fs::exists(out / points[k].name) && !read_results(out / points[k].name, here))
      throw InputError({}, (keep / points[k].name).string() + " holds a finished run of the point " + points[k].name +
                               ", and " + (out / points[k].name).string() +
                               " an unfinished one; remove the one that should not count");
    kept[k] = true;
  }

  // The folder: new, or this same sweep's to resume.
  const std::string record = sweep_record(scene, axes);
  fs::create_directories(out / "logs");
  const fs::path record_file = out / "sweep.yaml";
  if (fs::exists(record_file)) {
    std::ifstream f(record_file);
    std::stringstream held;
    held << f.rdbuf();
    if (held.str() != record)
      throw InputError({}, (out / "sweep.yaml").string() +
                               " records another sweep (another scene or grid); give another --output, or the same "
                               "scene and --vary values to resume it");
  } else {
    std::ofstream f(record_file);
    f << record;
  }

  const int cores = hardware_cores();
  if (jobs == 0) jobs = static_cast<int>(std::min<std::size_t>(points.size(), static_cast<std::size_t>(cores)));
  if (threads == 0) threads = std::max(1, cores / jobs);
  // Runs at once must fit in memory together: fewer jobs when the largest
  // `jobs` plans would not.
  const double limit = context.config.memory_limit > 0 ? context.config.memory_limit : machine_memory_bytes();
  std::vector<double> plans;
  plans.reserve(points.size());
  for (const auto& p : points) plans.push_back(p.memory);
  std::sort(plans.rbegin(), plans.rend());
  while (jobs > 1 && limit > 0) {
    double sum = 0;
    for (int k = 0; k < jobs && k < static_cast<int>(plans.size()); ++k) sum += plans[static_cast<std::size_t>(k)];
    if (sum <= limit) break;
    --jobs;
    std::cout << "sweep: " << jobs + 1 << " runs at once would plan " << number(sum / 1e9) << " GB (limit "
              << number(limit / 1e9) << " GB): " << jobs << " at once\n";
  }

  // Kept points copied in where DIR lacks them (their scenes were checked
  // above; an unfinished run in DIR beside one was refused).
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!kept[k] || fs::exists(out / points[k].name)) continue;
    copy_point(keep, out, points[k].name);
    std::cout << "sweep: " << points[k].name << " finished in " << keep.string() << ", copied from there\n";
  }

  const fs::path self = fs::read_symlink("/proc/self/exe");
  std::size_t already = 0;
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < points.size(); ++k) {
    read_log(out / "logs" / (points[k].name + ".log"), points[k]);
    if (fs::exists(out / points[k].name) && read_results(out / points[k].name, points[k])) {
      points[k].status = "done";
      ++already;
      if (!keep.empty() && !kept[k]) copy_point(out, keep, points[k].name);  // finished here, not yet kept
    } else {
      pending.push_back(k);
    }
  }
  std::cout << "sweep: " << points.size() << " runs of " << scene.string() << " in " << out.string() << " (" << already
            << " already done), " << jobs << " at once, " << threads << " thread" << (threads > 1 ? "s" : "")
            << " each\n"
            << std::flush;
  write_csv(out / "sweep.csv", axes, points);

  struct Running {
    std::size_t point;
    std::chrono::steady_clock::time_point start;
  };
  std::map<pid_t, Running> running;
  const SweepSignals signals;  // (from here to the end: the stop signals wait their turn)
  // The table in DIR and, with --keep, in KEEP (made here when no point has
  // finished yet: a sweep stopped or failed before one did still keeps it).
  auto save_csv = [&]() {
    write_csv(out / "sweep.csv", axes, points);
    if (keep.empty()) return;
    fs::create_directories(keep);
    copy_whole(out / "sweep.csv", keep / "sweep.csv");
  };
  auto keep_point = [&](const Point& p) {
    if (!keep.empty()) copy_point(out, keep, p.name);
  };
  std::size_t next = 0, finished = already;
  bool any_failed = false;
  auto start_one = [&](std::size_t k) {
    Point& p = points[k];
    const fs::path dir = out / p.name;
    std::vector<std::string> argv = {self.string(), "run", scene.string()};
    for (const auto& s : p.assignments) argv.insert(argv.end(), {"--set", s});
    argv.insert(argv.end(), {"--output", dir.string(), "--threads", std::to_string(threads), "--quiet"});
    for (const auto& d : context.plugin_paths) argv.insert(argv.end(), {"--plugin-path", d.string()});
    if (allow_scene_plugins) argv.emplace_back("--allow-scene-plugins");
    std::string how = "new";
    if (fs::exists(dir)) {
      const fs::path ck = latest_checkpoint(dir);
      if (!ck.empty())
        argv.insert(argv.end(), {"--restart", ck.string()}), how = "continued from " + ck.filename().string();
      else
        argv.emplace_back("--overwrite"), how = "started over (no checkpoint)";
    }
    const fs::path log = out / "logs" / (p.name + ".log");
    {
      std::ofstream l(log, std::ios::app);
      l << "== sweep: " << how << ":";
      for (const auto& s : argv) l << " " << s;
      l << "\n";
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawnattr_t attr;  // (the run gets the signal mask the sweep had, not its blocked one)
    posix_spawnattr_init(&attr);
    posix_spawnattr_setsigmask(&attr, &signals.before());
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    std::vector<char*> cargv;
    cargv.reserve(argv.size() + 1);
    for (auto& s : argv) cargv.push_back(s.data());
    cargv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, self.c_str(), &fa, &attr, cargv.data(), environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw RunError("cannot start " + self.string() + ": " + std::strerror(rc));
    running[pid] = {k, std::chrono::steady_clock::now()};
    std::cout << "sweep: started " << p.name << " (" << how << ")\n" << std::flush;
  };
  auto stop_runs = [&](int sig) {
    for (const auto& [pid, r] : running) ::kill(pid, sig);
    std::size_t stopped = 0;
    for (const auto& [pid, r] : running) {
      int ws = 0;
      while (::waitpid(pid, &ws, 0) < 0 && errno == EINTR) {}
      Point& p = points[r.point];
      if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0 && read_results(out / p.name, p)) {  // it had just finished
        p.status = "done";
        keep_point(p);
        continue;
      }
      p.status = "stopped (signal " + std::to_string(sig) + ")";
      ++stopped;
      std::ofstream(out / "logs" / (p.name + ".log"), std::ios::app)
          << "== sweep: stopped by signal " << sig << "; the run continues from its last checkpoint when the sweep "
          << "is run again\n";
    }
    save_csv();
    std::cout << "sweep: stopped by signal " << sig << "; " << stopped
              << " run(s) stopped; run the sweep again to continue\n"
              << std::flush;
    return 128 + sig;
  };
  while (next < pending.size() || !running.empty()) {
    if (const int sig = signals.stop_pending()) return stop_runs(sig);
    while (next < pending.size() && static_cast<int>(running.size()) < jobs) {
      start_one(pending[next++]);
      if (const int sig = signals.stop_pending()) return stop_runs(sig);
    }
    // A run that ended (SIGCHLD is not queued: one may stand for several, so
    // each pass reaps one and looks again), else wait.
    int wstatus = 0;
    const pid_t pid = ::waitpid(-1, &wstatus, WNOHANG);
    if (pid < 0) throw RunError(std::string("waiting for the sweep's runs: ") + std::strerror(errno));
    if (pid == 0) {
      if (const int sig = signals.wait()) return stop_runs(sig);
      continue;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Point& p = points[it->second.point];
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    running.erase(it);
    ++finished;
    const fs::path log = out / "logs" / (p.name + ".log");
    {
      std::ofstream l(log, std::ios::app);
      l << kSegmentEnd << number(secs) << " s\n";
    }
    read_log(log, p);
    const bool ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0 && read_results(out / p.name, p);
    std::cout << "sweep: [" << finished << "/" << points.size() << "] " << p.name << ": ";
    if (ok) {
      p.status = "done";
      keep_point(p);
      std::cout << (p.outcome.empty() ? std::string("finished") : p.outcome);
      if (!p.final_state_time.empty()) std::cout << " since t = " << p.final_state_time << " s";
      if (!p.mixing_index.empty()) std::cout << ", mixing index " << p.mixing_index;
      std::cout << ", " << p.wall << " s wall";
      if (!p.rate.empty()) std::cout << ", " << p.rate << " particle-steps/s";
    } else {
      any_failed = true;
      p.status = WIFEXITED(wstatus) ? "failed (exit " + std::to_string(WEXITSTATUS(wstatus)) + ")"
                                    : "failed (signal " + std::to_string(WTERMSIG(wstatus)) + ")";
      std::cout << p.status << "; see " << (out / "logs" / (p.name + ".log")).string();
    }
    std::cout << "\n" << std::flush;
    save_csv();
  }
  save_csv();  // (also when every point was done before)

  std::cout << "sweep: results in " << (out / "sweep.csv").string() << "\n";
  const bool shaken = std::all_of(points.begin(), points.end(),
                                  [](const Point& p) { return std::isfinite(p.frequency) && std::isfinite(p.gamma); });
  const bool classified = std::any_of(points.begin(), points.end(), [](const Point& p) { return !p.outcome.empty(); });
  if (shaken && classified) {
    write_phase_diagram(out / "phase_diagram.svg", "where the heavy species ends up: " + scene.filename().string(),
                        points);
    std::cout << "sweep: phase diagram in " << (out / "phase_diagram.svg").string() << "\n";
    if (!keep.empty()) copy_whole(out / "phase_diagram.svg", keep / "phase_diagram.svg");
  }
  // A stop signal that came after the last run had ended, while the files
  // above were written (the loop no longer looks): said, not drained
  // unseen; what was written is whole.
  if (const int sig = signals.stop_pending()) {
    std::cout << "sweep: stopped by signal " << sig << " after its last run had ended; sweep.csv"
              << (shaken && classified ? " and the phase diagram are" : " is") << " complete\n"
              << std::flush;
    return 128 + sig;
  }
  return any_failed ? 3 : 0;
}

}  // namespace granflow
