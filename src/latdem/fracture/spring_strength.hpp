#pragma once
// Tensile strengths sigma_0,ij of the connection elements (docs/model.md section 5)
// and the capacity R_ij = sigma_0,ij A_eff a spring breaks at (Eqs. 25-27).
#include <cstdint>
#include <vector>

namespace latdem {

enum class StrengthDistribution {
  homogeneous,  ///< every spring sigma_0
  gaussian,     ///< mean sigma_0, standard deviation sd, kept within [(1-alpha), (1+alpha)] sigma_0
  weibull,      ///< shape m, scale sigma_0: P(sigma < x) = 1 - exp(-(x/sigma_0)^m); mean sigma_0 Gamma(1 + 1/m)
};

struct StrengthSpec {
  StrengthDistribution distribution = StrengthDistribution::homogeneous;
  double mean = 0.0;                ///< sigma_0, Pa (Weibull: the scale)
  double standard_deviation = 0.0;  ///< Pa, Gaussian only
  double alpha = 0.0;               ///< truncation half-width / sigma_0, Gaussian only, in [0, 1)
  double weibull_modulus = 0.0;     ///< m > 0, Weibull only
  std::uint64_t seed = 0;
};

/// The strength of spring `id`: a pure function of (spec, id), Pa.
double spring_strength(const StrengthSpec& spec, std::uint64_t id);
std::vector<double> spring_strengths(const StrengthSpec& spec, std::size_t count);

/// Effective cross-section of a connection element, A_eff = (sqrt(3)/3) L s (Eq. 27), m^2.
double effective_area(double spacing, double thickness);

}  // namespace latdem
