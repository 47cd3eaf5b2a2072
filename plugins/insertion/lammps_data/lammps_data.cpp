// Inserts particles from a LAMMPS data file written with atom_style sphere
// (the shared reference bed, shared/bench/bed_settled.data, is one): after the
// `Atoms` line, one particle per line, `id type diameter density x y z`
// (optionally image flags), and an optional `Velocities` section
// `id vx vy vz wx wy wz`. Atom types map to species in order; the file's
// densities must match the species' (a mismatch is an error, not a guess).
// Particles are inserted in id order, so a run does not depend on the order
// of lines in the file.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <granflow/plugin.hpp>

using namespace granflow;

namespace {

class LammpsData final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s("Particles read from a LAMMPS data file (atom_style sphere).");
    s.string("file").make_required().describe("data file, relative to the scenario file that names it");
    s.list("species", ParamType::String).make_required().items(1).describe("species of atom type 1, 2, ...");
    s.vector3("velocity", "m/s")
        .default_vec3(Vec3::Zero())
        .describe("added to every particle's velocity (e.g. to start a bed at rest relative to a moving box)");
    return s;
  }
  static StageMask stages() { return bit(Stage::setup); }

  LammpsData(const Parameters& p, const BuildContext& b) {
    std::filesystem::path path = p.string("file");
    if (path.is_relative()) {
      const std::string& from = p.location("file").file;
      if (!from.empty()) path = std::filesystem::path(from).parent_path() / path;
    }
    for (const auto& name : p.strings("species")) species_.push_back(b.species.require(p, "species", name));
    offset_ = p.vec3("velocity");
    read(p, path, b.species);
  }

  // Checkpoints: a restarted run takes its particles from the checkpoint,
  // so this component records that it has inserted and does not again.
  void save(CheckpointWriter& w) override { w.put("inserted", true); }
  void load(const CheckpointReader& r) override {
    r.require_set("inserted", "every checkpoint is taken after setup inserted the particles");
    inserted_ = true;
  }

  // (the file is read when the component is built, its size bounded by the file's)
  void plan(ResourcePlan& plan, const RunSettings&) const override {
    plan.particles += static_cast<double>(atoms_.size());
  }

  void run(Stage, RunContext& ctx) override {
    if (inserted_) return;
    ctx.state.particles.reserve(ctx.state.particles.size() + atoms_.size());
    for (const auto& [id, a] : atoms_) ctx.state.add_particle(a.species, a.radius, a.x, a.v + offset_, a.w);
  }

 private:
  bool inserted_ = false;
  struct Atom {
    int species = 0;
    double radius = 0;
    Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  };

  // The shortest atom line, "1 1 1 1 0 0 0": seven fields, six blanks, a newline.
  static constexpr std::uintmax_t kMinAtomLine = 14;

  void read(const Parameters& p, const std::filesystem::path& path, const SpeciesTable& table) {
    std::ifstream in(path);
    if (!in) throw p.error("file", "cannot read '" + path.string() + "'");
    std::error_code ec;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
    if (ec) throw p.error("file", "cannot read '" + path.string() + "': " + ec.message());
    std::string line;
    long long declared = -1;
    long long lineno = 0;
    enum { header, atoms, velocities, other } section = header;
    auto fail = [&](const std::string& why) {
      throw p.error("file", path.filename().string() + " line " + std::to_string(lineno) + ": " + why);
    };
    while (std::getline(in, line)) {
      ++lineno;
      if (lineno == 1) continue;  // the first line of a data file is its title
      if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream ls(line);
      std::string first;
      if (!(ls >> first)) continue;
      if (std::isalpha(static_cast<unsigned char>(first[0]))) {
        section = first == "Atoms" ? atoms : first == "Velocities" ? velocities : other;
        continue;
      }
      if (section == header) {
        std::string word;
        ls >> word;
        if (word == "atoms") {
          long long count = 0;
          const auto [end, err] = std::from_chars(first.data(), first.data() + first.size(), count);
          if (err != std::errc{} || end != first.data() + first.size() || count < 0)
            fail("'" + first + " atoms': the atom count must be a whole number >= 0");
          // Refused before reading on: a count the file has no room for
          // (the atoms are stored one per line).
          if (static_cast<std::uintmax_t>(count) > (file_bytes + 1) / kMinAtomLine)
            fail("the header declares " + first + " atoms, but this file of " + std::to_string(file_bytes) +
                 " bytes has room for at most " + std::to_string((file_bytes + 1) / kMinAtomLine) +
                 " atom lines ('id type diameter density x y z', at least " + std::to_string(kMinAtomLine) +
                 " bytes each)");
          declared = count;
        }
        continue;
      }
      if (section == atoms) {
        long long id = 0, type = 0;
        double diameter = 0, density = 0;
        Atom a;
        std::istringstream row(line);
        if (!(row >> id >> type >> diameter >> density >> a.x.x() >> a.x.y() >> a.x.z()))
          fail("expected 'id type diameter density x y z' (atom_style sphere)");
        if (type < 1 || type > static_cast<long long>(species_.size()))
          fail("atom type " + std::to_string(type) + " has no species (the scene names " +
               std::to_string(species_.size()) + " under `species`)");
        if (!(diameter > 0)) fail("diameter must be > 0");
        a.species = species_[static_cast<std::size_t>(type - 1)];
        a.radius = diameter / 2;
        const double want = table[a.species].density;
        if (std::fabs(density - want) > 1e-6 * want)
          fail("density " + number_text(density) + " for type " + std::to_string(type) + " but species '" +
               table[a.species].name + "' has " + number_text(want) + " kg/m^3");
        if (!atoms_.emplace(id, a).second) fail("atom id " + std::to_string(id) + " appears twice");
      } else if (section == velocities) {
        long long id = 0;
        Vec3 v, w;
        std::istringstream row(line);
        if (!(row >> id >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z())) fail("expected 'id vx vy vz wx wy wz'");
        auto it = atoms_.find(id);
        if (it == atoms_.end()) fail("velocity for unknown atom id " + std::to_string(id));
        it->second.v = v;
        it->second.w = w;
      }
    }
    if (declared < 0) throw p.error("file", path.string() + ": no 'N atoms' line in the header");
    if (static_cast<long long>(atoms_.size()) != declared)
      throw p.error("file", path.string() + ": header declares " + std::to_string(declared) + " atoms, found " +
                                std::to_string(atoms_.size()));
  }

  std::vector<int> species_;
  Vec3 offset_ = Vec3::Zero();
  std::map<long long, Atom> atoms_;
};

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<LammpsData>(Family::insertion))
