// Writes a CSV time series of whole-system diagnostics, one row per call:
//   time, particles, kinetic energy E_k = sum(1/2 m_c v^2 + 1/2 I w^2),
//   total momentum P = sum(m_c v), and each species' mean height <z>.
// Masses are the collisional (inertial) masses. Then one column per series
// that analysis components publish on the diagnostics channel, named
// <instance>.<quantity>: its latest value (nan before the first; see
// diagnostics.hpp).
//
// Checkpoints: it records how many bytes of the file were written (flushed
// and synced at the checkpoint); a restarted run cuts the file back to that
// size (dropping the rows a killed run wrote after the checkpoint) and
// appends from there, so no row is duplicated.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <granflow/plugin.hpp>

using namespace granflow;
namespace fs = std::filesystem;

namespace {

std::string csv_name(std::string n);

class ScalarSeries final : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s(
        "CSV time series of kinetic energy, momentum and mean height per species, then one column per published "
        "diagnostic, named INSTANCE.QUANTITY (its latest value; nan before the first).");
    s.string("file").default_string("series.csv").describe("file name inside the output folder");
    return s;
  }
  static StageMask stages() { return bit(Stage::output) | bit(Stage::finish); }

  ScalarSeries(const Parameters& p, const BuildContext& b) : file_(p.string("file")) {
    if (std::string why = output_name_problem(file_); !why.empty()) throw p.error("file", why);
    for (int s = 0; s < b.species.size(); ++s) names_.push_back(b.species[s].name);
  }

  void run(Stage stage, RunContext& ctx) override {
    if (stage == Stage::finish) {
      out_.close();
      return;
    }
    std::ostringstream row;
    if (!out_.is_open()) {
      path_ = ctx.settings.output_file(file_);
      if (resume_bytes_ >= 0) {  // a restarted run: continue the file where the checkpoint left it
        if (::truncate(path_.c_str(), static_cast<off_t>(resume_bytes_)) != 0)
          throw RunError("cannot cut " + path_.string() + " back to its size at the checkpoint");
        out_.open(path_, std::ios::app);
        bytes_ = resume_bytes_;
      } else {
        out_.open(path_);
      }
      if (!out_) throw RunError("cannot open " + path_.string());
      if (bytes_ == 0) {
        row << "time,particles,kinetic_energy,momentum_x,momentum_y,momentum_z";
        for (const auto& n : names_) row << ",mean_z_" << n;
        // The channel's set is fixed after setup, so the header stays right.
        for (const auto& d : ctx.state.diagnostics.series()) row << "," << csv_name(d.name());
        row << "\n";
      }
    }
    const auto& P = ctx.state.particles;
    double ek = 0;
    Vec3 mom = Vec3::Zero();
    std::vector<double> zsum(names_.size(), 0.0);
    std::vector<long long> cnt(names_.size(), 0);
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double m = P.mass_collision()[i];
      ek += 0.5 * m * P.velocity()[i].squaredNorm() + 0.5 * P.inertia()[i] * P.angular_velocity()[i].squaredNorm();
      mom += m * P.velocity()[i];
      const auto s = static_cast<std::size_t>(P.species()[i]);
      zsum[s] += P.position()[i].z();
      cnt[s] += 1;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", ctx.time);
    row << buf << "," << P.size();
    for (double v : {ek, mom.x(), mom.y(), mom.z()}) {
      std::snprintf(buf, sizeof buf, ",%.12g", v);
      row << buf;
    }
    for (std::size_t s = 0; s < names_.size(); ++s) {
      std::snprintf(buf, sizeof buf, ",%.12g", cnt[s] ? zsum[s] / static_cast<double>(cnt[s]) : 0.0);
      row << buf;
    }
    for (const auto& d : ctx.state.diagnostics.series()) {
      std::snprintf(buf, sizeof buf, ",%.12g", d.value);
      row << buf;
    }
    row << "\n";
    const std::string text = row.str();
    out_ << text;
    bytes_ += static_cast<std::int64_t>(text.size());
    if (!out_) throw RunError("write to " + path_.string() + " failed (disk full?)");
  }

  // The rows so far are on disk before the checkpoint names their size.
  void save(CheckpointWriter& w) override {
    if (out_.is_open()) {
      out_.flush();
      const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
      const bool synced = fd >= 0 && ::fsync(fd) == 0;
      if (fd >= 0) ::close(fd);
      if (!out_ || !synced) throw RunError("cannot flush " + path_.string() + " for the checkpoint (disk full?)");
    }
    w.put("bytes", out_.is_open() ? bytes_ : std::int64_t{-1});
  }
  void load(const CheckpointReader& r) override {
    const std::int64_t bytes = r.integer("bytes");
    if (bytes < 0) return;  // nothing written yet when the checkpoint was taken
    const fs::path p = r.output_dir() / file_;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec || size < static_cast<std::uintmax_t>(bytes))
      throw r.not_the_runs_file(p, ec ? "is missing"
                                      : "is shorter than at the checkpoint (" + std::to_string(size) + " < " +
                                            std::to_string(bytes) + " bytes)");
    resume_bytes_ = bytes;
  }

 private:
  std::string file_;
  std::vector<std::string> names_;
  std::ofstream out_;
  fs::path path_;
  std::int64_t bytes_ = 0, resume_bytes_ = -1;
};

// Instance names are free text: keep the header one field per column.
std::string csv_name(std::string n) {
  for (char& c : n)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';
  return n;
}

}  // namespace

GRANFLOW_PLUGIN("1.0.0", r.add<ScalarSeries>(Family::output))
