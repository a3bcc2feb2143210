#include "latdem/dem/time_function.hpp"

#include <algorithm>
#include <cmath>

namespace latdem {

double TimeFunction::value(double t) const {
  switch (kind) {
    case Kind::constant:
      return value0;
    case Kind::ramp: {
      const double v = rate * std::max(t, 0.0);
      return std::abs(v) < std::abs(end) ? v : end;
    }
    case Kind::table: {
      if (t <= times.front()) return values.front();
      if (t >= times.back()) return values.back();
      const auto hi = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      const std::size_t lo = hi - 1;
      const double w = (t - times[lo]) / (times[hi] - times[lo]);
      return values[lo] + w * (values[hi] - values[lo]);
    }
  }
  return 0.0;
}

double TimeFunction::rate_at(double t) const {
  switch (kind) {
    case Kind::constant:
      return 0.0;
    case Kind::ramp:
      return t >= 0.0 && std::abs(rate * t) < std::abs(end) ? rate : 0.0;
    case Kind::table: {
      if (t < times.front() || t >= times.back()) return 0.0;
      const auto hi = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      const std::size_t lo = hi - 1;
      return (values[hi] - values[lo]) / (times[hi] - times[lo]);
    }
  }
  return 0.0;
}

}  // namespace latdem
