// A plant and a discrete controller, each at its own rate, with traces.
//
// Every controller period the controller reads the plant's measurements and returns the
// plant's input, which is held (zero-order hold, as an ECU's outputs are) while the plant
// advances in steps of its own; every `record_every` plant steps a probe writes one row of the
// trace. The trace is sized before the run, so the loop itself does not allocate.
//
//   plant:       plant.measurements() -> M,  plant.advance(const U&, double dt)
//   controller:  controller(const M&, double t) -> U
//   probe:       probe(double t, const Plant&, const U&, std::span<double> row)   (row excludes t)
//
// Design time (simulation): failure is a value (spool/expected.hpp).
#pragma once

#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool::sim {

/// Recorded signals: a time column "t" and one column per probe signal, row after row.
struct Trace {
  std::vector<std::string> names;  ///< "t" first
  std::vector<double> values;      ///< row-major, names.size() per row

  [[nodiscard]] std::size_t columns() const noexcept { return names.size(); }
  [[nodiscard]] std::size_t rows() const noexcept { return names.empty() ? 0 : values.size() / names.size(); }
  [[nodiscard]] double at(std::size_t row, std::size_t column) const noexcept { return values[row * names.size() + column]; }
  /// The column called `name`; empty if there is none.
  [[nodiscard]] std::vector<double> column(const std::string& name) const {
    std::vector<double> c;
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == name) {
        c.reserve(rows());
        for (std::size_t i = 0; i < rows(); ++i) c.push_back(at(i, j));
      }
    return c;
  }
  /// Writes the trace as CSV with a header line; the number of rows written.
  [[nodiscard]] Expected<std::size_t> write_csv(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return make_error(Errc::io_error, "Trace::write_csv: cannot open " + path + " for writing");
    for (std::size_t j = 0; j < names.size(); ++j) std::fprintf(f, "%s%s", j ? "," : "", names[j].c_str());
    std::fprintf(f, "\n");
    for (std::size_t i = 0; i < rows(); ++i) {
      for (std::size_t j = 0; j < names.size(); ++j) std::fprintf(f, "%s%.9g", j ? "," : "", at(i, j));
      std::fprintf(f, "\n");
    }
    const bool ok = std::fclose(f) == 0;
    if (!ok) return make_error(Errc::io_error, "Trace::write_csv: writing " + path + " failed");
    return rows();
  }
};

struct ClosedLoopOptions {
  units::Time<double> controller_period = units::ms(1.0);
  units::Time<double> plant_step = units::ms(1.0);  ///< a whole fraction of the controller period
  long record_every = 1;                            ///< plant steps per trace row; 0 records nothing
};

/// Runs plant and controller for `duration` from the plant's present state; the trace of the
/// probe's `signals` (names, without "t").
template <class Plant, class Controller, class Probe>
[[nodiscard]] Expected<Trace> run_closed_loop(Plant& plant, Controller& controller, units::Time<double> duration,
                                              const ClosedLoopOptions& o, const std::vector<std::string>& signals,
                                              Probe probe) {
  const std::string fn = "run_closed_loop: ";
  const double ts = o.controller_period.value(), h = o.plant_step.value(), T = duration.value();
  if (!(ts > 0) || !(h > 0) || !std::isfinite(ts + h))
    return make_error(Errc::invalid_argument, fn + "the controller period and the plant step must be positive");
  const long steps = std::lround(ts / h);
  if (steps < 1 || std::abs(static_cast<double>(steps) * h - ts) > 1e-9 * ts)
    return make_error(Errc::invalid_argument, fn + "the controller period must be a whole number of plant steps");
  if (!(T >= 0) || !std::isfinite(T)) return make_error(Errc::invalid_argument, fn + "the duration must be finite and not negative");
  if (o.record_every < 0) return make_error(Errc::invalid_argument, fn + "record_every must not be negative");
  const long samples = std::lround(T / ts);

  Trace tr;
  tr.names.reserve(signals.size() + 1);
  tr.names.push_back("t");
  tr.names.insert(tr.names.end(), signals.begin(), signals.end());
  const std::size_t width = tr.names.size();
  if (o.record_every > 0) tr.values.reserve(static_cast<std::size_t>(samples * steps / o.record_every + 1) * width);
  std::vector<double> row(width - 1);

  const double t0 = plant.time();
  long plant_steps = 0;
  auto record = [&](double t, const auto& u) {
    probe(t, static_cast<const Plant&>(plant), u, std::span<double>(row));
    tr.values.push_back(t);
    tr.values.insert(tr.values.end(), row.begin(), row.end());
  };
  for (long k = 0; k < samples; ++k) {
    const double t = t0 + static_cast<double>(k) * ts;
    const auto u = controller(plant.measurements(), t);
    if (k == 0 && o.record_every > 0) record(t, u);
    for (long j = 0; j < steps; ++j) {
      plant.advance(u, h);
      ++plant_steps;
      if (o.record_every > 0 && plant_steps % o.record_every == 0) record(t + static_cast<double>(j + 1) * h, u);
    }
  }
  return tr;
}

}  // namespace spool::sim
