// ExactSum: the sum of doubles as real numbers, rounded once to the nearest
// double, whatever the order and grouping of the terms. MPFR's mpfr_sum
// (correctly rounded) is the reference.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "latdem/core/exact_sum.hpp"

namespace {

using latdem::exactly_rounded_sum;
using latdem::ExactSum;

double mpfr_reference(const std::vector<double>& terms) {
  std::vector<mpfr_t> values(terms.size());
  std::vector<mpfr_ptr> pointers;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    mpfr_init2(values[k], 53);
    mpfr_set_d(values[k], terms[k], MPFR_RNDN);  // exact: 53 bits
    pointers.push_back(values[k]);
  }
  mpfr_t total;
  mpfr_init2(total, 53);
  mpfr_sum(total, pointers.data(), pointers.size(), MPFR_RNDN);
  const double r = mpfr_get_d(total, MPFR_RNDN);
  mpfr_clear(total);
  for (auto& v : values) mpfr_clear(v);
  return r;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

/// Terms of every sign and of exponents over the whole range, subnormals
/// included, with cancellations that a running sum gets wrong.
std::vector<double> wide_terms(std::uint32_t seed, std::size_t n, int min_exp, int max_exp) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(min_exp, max_exp);
  std::vector<double> t;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = std::ldexp(mantissa(rng), exponent(rng)) * ((rng() & 1) != 0 ? -1.0 : 1.0);
    t.push_back(x);
    if (k % 7 == 0) t.push_back(-x);  // exact cancellation
  }
  return t;
}

TEST(ExactSum, IsTheCorrectlyRoundedSumOfTermsOfEveryMagnitude) {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    for (const auto& [lo, hi] :
         {std::pair{-1074, 1020}, std::pair{-60, 60}, std::pair{-1074, -1000}, std::pair{-5, 5}}) {
      const auto t = wide_terms(seed, 200, lo, hi);
      EXPECT_EQ(bits(exactly_rounded_sum(t.begin(), t.end())), bits(mpfr_reference(t)))
          << "seed " << seed << ", exponents " << lo << " to " << hi;
    }
  }
}

TEST(ExactSum, DoesNotDependOnTheOrderOrTheGroupingOfItsTerms) {
  // What the ranks of an MPI run do: each sums its own share, and the
  // shares are added; the shares' sizes and the order vary with the ranks.
  std::mt19937_64 rng(7);
  auto t = wide_terms(3, 500, -40, 40);
  const double whole = exactly_rounded_sum(t.begin(), t.end());
  for (int trial = 0; trial < 50; ++trial) {
    std::shuffle(t.begin(), t.end(), rng);
    const std::size_t shares = 1 + rng() % 9;
    std::vector<ExactSum> part(shares);
    for (std::size_t k = 0; k < t.size(); ++k) part[rng() % shares].add(t[k]);
    ExactSum total;
    for (const auto& p : part) total.add(p);
    EXPECT_EQ(bits(total.rounded()), bits(whole)) << "trial " << trial;
    // Through the plain words, as the MPI reduction passes them.
    ExactSum again = ExactSum::of_words(part[0].words());
    for (std::size_t s = 1; s < shares; ++s) again.add(ExactSum::of_words(part[s].words()));
    EXPECT_EQ(bits(again.rounded()), bits(whole));
  }
}

TEST(ExactSum, KeepsWhatARunningSumLoses) {
  // 1e100 + 1 - 1e100 is 0 to a running sum and 1 exactly.
  const std::vector<double> t = {1e100, 1.0, -1e100};
  EXPECT_EQ(exactly_rounded_sum(t.begin(), t.end()), 1.0);
  // Ties go to even: 1 + 2^-53 is halfway between 1 and its successor.
  const std::vector<double> tie = {1.0, 0x1p-53};
  EXPECT_EQ(exactly_rounded_sum(tie.begin(), tie.end()), 1.0);
  // ... and a term far below breaks the tie upward.
  const std::vector<double> above = {1.0, 0x1p-53, 0x1p-1074};
  EXPECT_EQ(exactly_rounded_sum(above.begin(), above.end()), std::nextafter(1.0, 2.0));
  const std::vector<double> below = {1.0, 0x1p-53, -0x1p-1074};
  EXPECT_EQ(exactly_rounded_sum(below.begin(), below.end()), 1.0);
}

TEST(ExactSum, GivesSubnormalsAndTheLargestDoublesExactly) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<double> sub = {3 * tiny, 5 * tiny, -tiny};
  EXPECT_EQ(exactly_rounded_sum(sub.begin(), sub.end()), 7 * tiny);
  const std::vector<double> smallest_normal = {0x1p-1023, 0x1p-1023};
  EXPECT_EQ(exactly_rounded_sum(smallest_normal.begin(), smallest_normal.end()), 0x1p-1022);
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> cancel = {big, big, -big};
  EXPECT_EQ(exactly_rounded_sum(cancel.begin(), cancel.end()), big);  // no overflow on the way
  const std::vector<double> over = {big, big};
  EXPECT_EQ(exactly_rounded_sum(over.begin(), over.end()), std::numeric_limits<double>::infinity());
  const std::vector<double> none;
  EXPECT_EQ(bits(exactly_rounded_sum(none.begin(), none.end())), bits(0.0));
  const std::vector<double> zeros = {2.5, -2.5};
  EXPECT_EQ(bits(exactly_rounded_sum(zeros.begin(), zeros.end())), bits(0.0));
}

TEST(ExactSum, NonFiniteTermsGiveWhatIeeeAdditionGives) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> up = {1.0, inf, -3.0};
  EXPECT_EQ(exactly_rounded_sum(up.begin(), up.end()), inf);
  const std::vector<double> both = {inf, 1.0, -inf};
  EXPECT_TRUE(std::isnan(exactly_rounded_sum(both.begin(), both.end())));
  const std::vector<double> nan = {1.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(std::isnan(exactly_rounded_sum(nan.begin(), nan.end())));
}

TEST(ExactSum, AddsMillionsOfTermsExactly) {
  // 3e6 equal terms with all 53 bits set: their digits carry into the
  // next ones many times over; the reference is the product n x, rounded
  // once.
  ExactSum s;
  const double x = 0x1.fffffffffffffp-20;
  const unsigned long n = 3'000'000;
  for (unsigned long k = 0; k < n; ++k) s.add(x);
  mpfr_t product;
  mpfr_init2(product, 53);
  mpfr_set_d(product, x, MPFR_RNDN);
  mpfr_mul_ui(product, product, n, MPFR_RNDN);
  EXPECT_EQ(bits(s.rounded()), bits(mpfr_get_d(product, MPFR_RNDN)));
  mpfr_clear(product);
}

}  // namespace
