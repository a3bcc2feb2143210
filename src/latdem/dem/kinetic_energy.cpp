#include "latdem/dem/kinetic_energy.hpp"

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"

namespace latdem {

namespace {

// Lanes rather than one running sum: one sum's additions wait for each
// other (4 cycles each), the lanes' do not.
LATDEM_VECTOR_VERSIONS double twice_kinetic(const double* __restrict mass, const double* __restrict v,
                                            const double* __restrict free, std::size_t begin, std::size_t end) {
  using simd::v8;
  v8 lanes = simd::splat(0.0);
  std::size_t k = begin;
  for (; k + 4 <= end; k += 4) {
    const v8 vk = simd::load(v + 2 * k);
    lanes += simd::pairs(simd::load4(mass + k)) * (simd::load(free + 2 * k) * vk * vk);
  }
  double twice = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  for (; k < end; ++k)
    twice += mass[k] * (free[2 * k] * v[2 * k] * v[2 * k] + free[2 * k + 1] * v[2 * k + 1] * v[2 * k + 1]);
  return twice;
}

}  // namespace

double twice_kinetic_energy(std::span<const double> mass, std::span<const Vec2> v, std::span<const Vec2> free,
                            std::size_t begin, std::size_t end) {
  return twice_kinetic(mass.data(), &v.data()->x, &free.data()->x, begin, end);
}

}  // namespace latdem
