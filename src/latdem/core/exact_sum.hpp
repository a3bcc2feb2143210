#pragma once
// An exactly rounded sum of doubles: the sum of the terms as real numbers,
// rounded once to the nearest double (ties to even), whatever their order
// and however they were grouped. It is what lets a global sum over MPI
// ranks be one MPI_Allreduce (log P messages) and still give the same bits
// on any rank count: each rank adds its own terms, the accumulators are
// added exactly, and the total is rounded once.
//
// The accumulator is a long fixed-point number (Kulisch's exact
// accumulator): every finite double is an integer multiple of 2^-1074 below
// 2^1024, so it is held as 32-bit digits from 2^-1074 up, each digit in a
// signed 64-bit word so that 2^30 terms can be added before a carry pass.
// A term costs a few integer operations, so latdem adds partial sums to it
// (one per band of a fixed partition of the lattice: the bands that rank
// windows are made of), not every term.
//
// Non-finite terms: the sum is +inf, -inf or NaN as IEEE addition would give
// (inf + -inf is NaN).
#include <array>
#include <cstdint>

namespace latdem {

class ExactSum {
 public:
  /// 32-bit digits: 2^-1074 to 2^1024 is 2098 bits (66 digits), and the
  /// carries of up to 2^64 terms need two more.
  static constexpr int kDigits = 68;

  void add(double x);
  /// This plus `other`, exactly.
  void add(const ExactSum& other);
  /// The sum rounded to the nearest double (ties to even); +0.0 for no terms
  /// or terms that cancel exactly.
  [[nodiscard]] double rounded() const;

  /// The state as plain words, for a reduction over processes
  /// (MPI_Allreduce with a user operation that calls add).
  struct Words {
    std::array<std::int64_t, kDigits> digit{};
    std::int64_t terms_since_carry = 0;
    double non_finite = 0.0;  ///< the IEEE sum of the non-finite terms
    std::int64_t has_non_finite = 0;
  };
  [[nodiscard]] const Words& words() const { return w_; }
  static ExactSum of_words(const Words& w) {
    ExactSum s;
    s.w_ = w;
    return s;
  }

 private:
  /// Every digit into [0, 2^32) but the top one, which takes the sign.
  void carry();
  Words w_;
};

/// The exactly rounded sum of terms [begin, end).
template <class It>
double exactly_rounded_sum(It begin, It end) {
  ExactSum s;
  for (; begin != end; ++begin) s.add(*begin);
  return s.rounded();
}

}  // namespace latdem
