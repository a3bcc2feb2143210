#include "latdem/fracture/spring_strength.hpp"

#include <cmath>

#include "latdem/core/counter_rng.hpp"

namespace latdem {
namespace {

/// A standard normal draw by Marsaglia's polar method on the counter stream;
/// `k` advances past every pair it uses, so rejections stay deterministic.
double standard_normal(std::uint64_t seed, std::uint64_t id, std::uint64_t& k) {
  for (;;) {
    const double a = 2.0 * counter_uniform(seed, id, k++) - 1.0;
    const double b = 2.0 * counter_uniform(seed, id, k++) - 1.0;
    const double r2 = a * a + b * b;
    if (r2 > 0.0 && r2 < 1.0) return a * std::sqrt(-2.0 * portable_log(r2) / r2);
  }
}

}  // namespace

double spring_strength(const StrengthSpec& s, std::uint64_t id) {
  switch (s.distribution) {
    case StrengthDistribution::homogeneous:
      return s.mean;
    case StrengthDistribution::gaussian: {
      // Truncation by rejection: redraw until inside the band.
      const double lo = (1.0 - s.alpha) * s.mean, hi = (1.0 + s.alpha) * s.mean;
      // A band narrower than 1e-4 deviations is the mean: rejection would take forever.
      if (hi - lo < 1e-4 * s.standard_deviation) return s.mean;
      std::uint64_t k = 0;
      for (int attempt = 0; attempt < 100000; ++attempt) {
        const double x = s.mean + s.standard_deviation * standard_normal(s.seed, id, k);
        if (x >= lo && x <= hi) return x;
      }
      return s.mean;  // unreachable for any band of at least 1e-4 standard deviations
    }
    case StrengthDistribution::weibull: {
      // Inverse CDF: sigma_0 (-ln(1 - U))^(1/m).
      const double u = counter_uniform(s.seed, id, 0);
      return s.mean * portable_exp(portable_log(-portable_log(1.0 - u)) / s.weibull_modulus);
    }
  }
  return s.mean;
}

std::vector<double> spring_strengths(const StrengthSpec& spec, std::size_t count) {
  std::vector<double> out(count);
  for (std::size_t e = 0; e < count; ++e) out[e] = spring_strength(spec, e);
  return out;
}

double effective_area(double spacing, double thickness) { return std::sqrt(3.0) / 3.0 * spacing * thickness; }

}  // namespace latdem
