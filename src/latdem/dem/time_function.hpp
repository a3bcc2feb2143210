#pragma once
// Prescribed functions of time: a wall's displacement component (m) or a
// load's multiplier (dimensionless).
#include <vector>

namespace latdem {

struct TimeFunction {
  enum class Kind {
    constant,  ///< value(t) = value0 ("fixed" for a wall: 0)
    ramp,      ///< value(t) = rate * t until it reaches `end`, then held
    table,     ///< piecewise linear through (times, values), held beyond both ends
  };
  Kind kind = Kind::constant;
  double value0 = 0.0;
  double rate = 0.0;  ///< per second
  double end = 0.0;
  std::vector<double> times;  ///< strictly increasing, s
  std::vector<double> values;

  static TimeFunction constant(double value) { return {Kind::constant, value, 0.0, 0.0, {}, {}}; }
  /// Constant rate from 0 at t = 0 up to `end` (same sign as rate), then held.
  static TimeFunction ramp(double rate, double end) { return {Kind::ramp, 0.0, rate, end, {}, {}}; }
  static TimeFunction table(std::vector<double> times, std::vector<double> values) {
    return {Kind::table, 0.0, 0.0, 0.0, std::move(times), std::move(values)};
  }

  [[nodiscard]] double value(double t) const;
  /// d value / dt; at a kink, the rate of the interval that starts there.
  [[nodiscard]] double rate_at(double t) const;
};

}  // namespace latdem
