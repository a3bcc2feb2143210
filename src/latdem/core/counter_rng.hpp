#pragma once
// A counter-based random generator: the k-th draw for key (seed, id) is a
// pure function of (seed, id, k), so a spring's strength does not depend on
// the order springs are visited, on the thread count, or on the platform.
// Only integer arithmetic and IEEE +, -, *, / and sqrt are used, with our own
// log and exp, so the numbers are bitwise the same on any IEEE-754 machine.
#include <cstdint>

namespace latdem {

/// SplitMix64's finaliser: a bijective mix of 64 bits (Steele, Lea & Flood 2014).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// The k-th 64-bit draw of stream (seed, id).
constexpr std::uint64_t counter_draw(std::uint64_t seed, std::uint64_t id, std::uint64_t k) {
  return mix64(mix64(seed ^ 0x9e3779b97f4a7c15ull) ^ mix64(id * 0xd1b54a32d192ed03ull + k));
}

/// A uniform number in the open interval (0, 1), from the top 53 bits.
constexpr double counter_uniform(std::uint64_t seed, std::uint64_t id, std::uint64_t k) {
  return (static_cast<double>(counter_draw(seed, id, k) >> 11) + 0.5) * 0x1.0p-53;
}

/// Natural logarithm from IEEE basic operations only (no libm), |error| < 2 ulp.
double portable_log(double x);
/// e^x from IEEE basic operations only (no libm), |error| < 5 ulp for |x| < 700
/// (< 2 ulp for |x| < 50, the range strengths use).
double portable_exp(double x);

}  // namespace latdem
