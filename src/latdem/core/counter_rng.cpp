#include "latdem/core/counter_rng.hpp"

#include <limits>

namespace latdem {

double portable_log(double x) {
  if (!(x > 0.0)) return x == 0.0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)), by exact scalings by 2.
  int e = 0;
  double m = x;
  while (m >= 1.4142135623730951) {
    m *= 0.5;
    ++e;
  }
  while (m < 0.7071067811865476) {
    m *= 2.0;
    --e;
  }
  // log m = 2 atanh(t), t = (m - 1)/(m + 1), |t| < 0.172: the series
  // 2 (t + t^3/3 + t^5/5 + ...) reaches 1e-17 by t^23.
  const double t = (m - 1.0) / (m + 1.0);
  const double t2 = t * t;
  double sum = 0.0;
  for (int k = 23; k >= 1; k -= 2) sum = sum * t2 + 1.0 / k;
  // ln 2 split in two so e * ln2_hi is exact.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (2.0 * t * sum + e * ln2_lo);
}

double portable_exp(double x) {
  if (x > 709.0) return std::numeric_limits<double>::infinity();
  if (x < -745.0) return 0.0;
  // x = k ln2 + r with |r| <= ln2/2, then e^r by its Taylor series (r^18/18! < 1e-17).
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double kd = x * 1.4426950408889634 + (x >= 0 ? 0.5 : -0.5);
  const int k = static_cast<int>(kd);
  const double r = (x - k * ln2_hi) - k * ln2_lo;
  double term = 1.0, sum = 1.0;
  for (int n = 1; n <= 18; ++n) {
    term *= r / n;
    sum += term;
  }
  // sum * 2^k by exact doublings or halvings.
  double scale = 1.0;
  const double step = k >= 0 ? 2.0 : 0.5;
  for (int n = 0; n < (k >= 0 ? k : -k); ++n) scale *= step;
  return sum * scale;
}

}  // namespace latdem
