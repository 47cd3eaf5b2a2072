// The diagnostics channel: analysis components publish named scalar time
// series (a mixing index, a bed height, a kinetic energy) and output
// components write them, neither knowing about the other. A segregation
// analysis's mixing index lands in the CSV series and in the HDF5 file alike.
//
//   publisher, at setup:        h_ = ctx.state.diagnostics.declare(b.instance, "mixing_index", "", "Lacey index");
//   publisher, when it is due:  ctx.state.diagnostics.publish(h_, ctx.time, m);
//   writer, at each call:       for (const auto& s : ctx.state.diagnostics.series()) ... s.name(), s.value
//
// A series is its latest value: a writer samples it at its own rate (the
// value it writes is the latest published at or before that time; NaN before
// the first). So run an analysis at the writer's rate, or at a divisor of it,
// for fresh values. Series are kept in declaration order (scenario order of
// the publishers), so columns are the same from run to run.
//
// Declare at setup (or earlier): writers fix their columns at their first
// output call, which comes after setup; a declaration after that is a
// programming error.
//
// Vector series: a fixed-length array per sample (a concentration profile
// over height bins), declared with its length and, optionally, the
// coordinate of each entry (bin centres). They follow the same rules; the
// hdf5 writer stores each as a 2-D extendible dataset [row][entry]; the
// scalar_series CSV leaves them out (a CSV row holds scalars).
//
//   h_ = ctx.state.diagnostics.declare_vector(b.instance, "profile_bronze", "", 20, "volume fraction per bin",
//   centres); ctx.state.diagnostics.publish_vector(h_, ctx.time, values);   // values.size() == 20
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace granflow {

struct DiagnosticSeries {
  std::string source;                                       // instance name of the publishing component
  std::string quantity;                                     // [A-Za-z0-9_]+, e.g. "mixing_index"
  std::string unit;                                         // SI unit expression ("J", "m", "" = dimensionless)
  std::string doc;                                          // one line for people reading the file
  double time = std::numeric_limits<double>::quiet_NaN();   // time of the latest value
  double value = std::numeric_limits<double>::quiet_NaN();  // NaN until the first publish
  std::int64_t count = 0;                                   // values published so far
  // "<source>.<quantity>": unique, because instance names are.
  std::string name() const { return source + "." + quantity; }
};

struct DiagnosticVector {
  std::string source, quantity, unit, doc;
  std::vector<double> coordinates;  // one per entry (e.g. bin centres), or empty
  double time = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values;  // fixed length; NaN until the first publish
  std::int64_t count = 0;
  std::string name() const { return source + "." + quantity; }
};

class Diagnostics {
 public:
  using Handle = std::size_t;

  // Adds a series. Throws std::logic_error (a programming error, not an input
  // error) for a bad quantity name or unit, a name declared twice, or a
  // declaration after close_declarations().
  Handle declare(const std::string& source, const std::string& quantity, const std::string& unit,
                 const std::string& doc = {});
  void publish(Handle h, double time, double value);

  // A vector series of `length` entries (>= 1). Same rules as declare(); the
  // names of scalar and vector series share one namespace. `coordinates`, if
  // given, has `length` entries.
  Handle declare_vector(const std::string& source, const std::string& quantity, const std::string& unit,
                        std::size_t length, const std::string& doc = {}, std::vector<double> coordinates = {});
  // Throws std::logic_error when values.size() differs from the declared length.
  void publish_vector(Handle h, double time, const std::vector<double>& values);
  const std::vector<DiagnosticVector>& vectors() const { return vectors_; }

  const std::vector<DiagnosticSeries>& series() const { return series_; }
  std::size_t size() const { return series_.size(); }
  const DiagnosticSeries* find(const std::string& name) const;  // by "<source>.<quantity>"

  // Called by the core after setup: the set of series is fixed from here on.
  void close_declarations() { closed_ = true; }
  bool declarations_closed() const { return closed_; }
  // A restarted run puts back the latest value of each series (checkpoints).
  void restore(Handle h, double time, double value, std::int64_t count) {
    auto& s = series_.at(h);
    s.time = time;
    s.value = value;
    s.count = count;
  }
  // The same for a vector series; throws std::logic_error as publish_vector does.
  void restore_vector(Handle h, double time, const std::vector<double>& values, std::int64_t count);

 private:
  void check_new(const std::string& source, const std::string& quantity, const std::string& unit) const;
  std::vector<DiagnosticSeries> series_;
  std::vector<DiagnosticVector> vectors_;
  bool closed_ = false;
};

}  // namespace granflow
