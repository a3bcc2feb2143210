// The supernodal factorisation's dense kernels (dem/supernodal_kernels.hpp)
// give the netlib reference BLAS's bits: every element's operations are the
// reference's, in its order. Checked against Debian's netlib libblas itself
// (opened by its path, whichever BLAS the system's alternatives select) on
// random operands with exact zeros (whose terms the reference skips),
// signed zeros in C, every remainder of the 8-row and 4-column tiles, and
// leading dimensions past the rows, whose padding must stay untouched.
#include "latdem/dem/supernodal_kernels.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstring>

#include <random>
#include <string>
#include <vector>
#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"

namespace {

using Dgemm = latdem::FortranDgemm;
using Dsyrk = latdem::FortranDsyrk;
using Dtrsm = latdem::FortranDtrsm;

/// Debian's netlib reference BLAS (libblas3), null where it is not installed.
void* netlib_blas() {
  static void* handle = dlopen("/usr/lib/x86_64-linux-gnu/blas/libblas.so.3", RTLD_NOW | RTLD_LOCAL);
  return handle;
}

template <typename F>
F netlib(const char* name) {
  return reinterpret_cast<F>(dlsym(netlib_blas(), name));
}

/// Debian's reference LAPACK (liblapack3), null where it is not installed.
void* reference_lapack() {
  static void* handle = dlopen("/usr/lib/x86_64-linux-gnu/lapack/liblapack.so.3", RTLD_NOW | RTLD_LOCAL);
  return handle;
}

/// Entries uniform in [-1, 1], a fifth of them exactly zero, some of those -0.
std::vector<double> operand(std::mt19937_64& rng, std::size_t size) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  std::vector<double> x(size);
  for (double& v : x) {
    const int k = kind(rng);
    v = k == 0 ? 0.0 : k == 1 ? -0.0 : value(rng);
  }
  return x;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

const int kRows[] = {1, 7, 8, 9, 17, 40};
const int kColumns[] = {1, 3, 4, 5, 11};
const int kTerms[] = {0, 1, 6, 33};
const double kAlphas[] = {1.0, -1.0, 0.37};
const double kBetas[] = {0.0, 1.0, -0.5};

class SupernodalKernels : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(latdem::supernodal_kernels_linked());
    if (netlib_blas() == nullptr) GTEST_SKIP() << "Debian's netlib libblas3 is not installed";
  }
};

TEST_F(SupernodalKernels, MatrixProductsGiveTheReferenceBitsForBOrItsTranspose) {
  const auto reference = netlib<Dgemm>("dgemm_");
  ASSERT_NE(reference, nullptr);
  std::mt19937_64 rng(2026);
  int cases = 0;
  for (const char* transb : {"T", "C", "N", "n", "t"})
    for (int m : kRows)
      for (int n : kColumns)
        for (int k : kTerms)
          for (double alpha : kAlphas)
            for (double beta : kBetas) {
              const bool t = *transb != 'N' && *transb != 'n';
              const int lda = m + 3, ldb = (t ? n : k) + 2, ldc = m + 5;
              const std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * std::max(k, 1));
              const std::vector<double> b = operand(rng, static_cast<std::size_t>(ldb) * (t ? std::max(k, 1) : n));
              std::vector<double> c = operand(rng, static_cast<std::size_t>(ldc) * n), expected = c;
              dgemm_("N", transb, &m, &n, &k, &alpha, a.data(), &lda, b.data(), &ldb, &beta, c.data(), &ldc);
              reference("N", transb, &m, &n, &k, &alpha, a.data(), &lda, b.data(), &ldb, &beta, expected.data(), &ldc,
                        1, 1);
              ASSERT_TRUE(same_bits(c, expected)) << "transb " << transb << " m " << m << " n " << n << " k " << k
                                                  << " alpha " << alpha << " beta " << beta;
              ++cases;
            }
  EXPECT_EQ(cases, 5 * 6 * 5 * 4 * 3 * 3);
}

TEST_F(SupernodalKernels, SymmetricRankKUpdatesGiveTheReferenceBitsOnTheLowerTriangleAndLeaveTheRest) {
  const auto reference = netlib<Dsyrk>("dsyrk_");
  ASSERT_NE(reference, nullptr);
  std::mt19937_64 rng(7);
  for (int n : {1, 3, 4, 5, 8, 9, 12, 13, 31, 40})
    for (int k : kTerms)
      for (double alpha : kAlphas)
        for (double beta : kBetas) {
          const int lda = n + 1, ldc = n + 4;
          const std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * std::max(k, 1));
          std::vector<double> c = operand(rng, static_cast<std::size_t>(ldc) * n), expected = c;
          dsyrk_("L", "N", &n, &k, &alpha, a.data(), &lda, &beta, c.data(), &ldc);
          reference("L", "N", &n, &k, &alpha, a.data(), &lda, &beta, expected.data(), &ldc, 1, 1);
          ASSERT_TRUE(same_bits(c, expected)) << "n " << n << " k " << k << " alpha " << alpha << " beta " << beta;
        }
}

TEST_F(SupernodalKernels, TriangularSolvesGiveTheReferenceBits) {
  const auto reference = netlib<Dtrsm>("dtrsm_");
  ASSERT_NE(reference, nullptr);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> diagonal(0.5, 2.0);
  for (const char* transa : {"T", "C"})
    for (int m : kRows)
      for (int n : {1, 2, 3, 4, 5, 8, 9, 14, 29}) {
        const int lda = n + 2, ldb = m + 3;
        // A lower triangle with zeros in it and a diagonal away from zero;
        // its upper part is garbage the solve must not read.
        std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * n);
        for (int j = 0; j < n; ++j) a[static_cast<std::size_t>(j + j * lda)] = diagonal(rng);
        std::vector<double> b = operand(rng, static_cast<std::size_t>(ldb) * n), expected = b;
        const double one = 1.0;
        dtrsm_("R", "L", transa, "N", &m, &n, &one, a.data(), &lda, b.data(), &ldb);
        reference("R", "L", transa, "N", &m, &n, &one, a.data(), &lda, expected.data(), &ldb, 1, 1, 1, 1);
        ASSERT_TRUE(same_bits(b, expected)) << "transa " << transa << " m " << m << " n " << n;
      }
}

TEST_F(SupernodalKernels, TheCasesTheyDoNotSpeedUpGoToTheSystemsBlas) {
  // A transposed A in dgemm, an upper dsyrk and a dtrsm with alpha 2: the
  // next definition's results, which for the netlib library are its own.
  std::mt19937_64 rng(3);
  const int m = 9, n = 6, k = 5, ld = 12;
  const double alpha = 0.5, beta = 1.0, two = 2.0;
  const std::vector<double> a = operand(rng, ld * ld), b = operand(rng, ld * ld);
  std::vector<double> c = operand(rng, ld * n), expected = c;
  dgemm_("T", "N", &m, &n, &k, &alpha, a.data(), &ld, b.data(), &ld, &beta, c.data(), &ld);
  netlib<Dgemm>("dgemm_")("T", "N", &m, &n, &k, &alpha, a.data(), &ld, b.data(), &ld, &beta, expected.data(), &ld, 1,
                          1);
  EXPECT_TRUE(same_bits(c, expected));
  c = expected = operand(rng, ld * n);
  dsyrk_("U", "N", &n, &k, &alpha, a.data(), &ld, &beta, c.data(), &ld);
  netlib<Dsyrk>("dsyrk_")("U", "N", &n, &k, &alpha, a.data(), &ld, &beta, expected.data(), &ld, 1, 1);
  EXPECT_TRUE(same_bits(c, expected));
  std::vector<double> lower = operand(rng, ld * n);
  for (int j = 0; j < n; ++j) lower[static_cast<std::size_t>(j + j * ld)] = 1.5;
  c = expected = operand(rng, ld * n);
  dtrsm_("R", "L", "T", "N", &m, &n, &two, lower.data(), &ld, c.data(), &ld);
  netlib<Dtrsm>("dtrsm_")("R", "L", "T", "N", &m, &n, &two, lower.data(), &ld, expected.data(), &ld, 1, 1, 1, 1);
  EXPECT_TRUE(same_bits(c, expected));
}

TEST_F(SupernodalKernels, CholeskyOfADiagonalBlockGivesTheReferenceLapacksBitsAndStopsWhereItDoes) {
  // Below, at and above the reference's block of 64 (recursive DPOTRF2
  // alone, then the blocked loop); SPD matrices B B^T + n I from
  // zero-laden B, and one that is not positive definite at column 70.
  if (reference_lapack() == nullptr) GTEST_SKIP() << "Debian's reference liblapack3 is not installed";
  const auto reference = reinterpret_cast<latdem::FortranDpotrf>(dlsym(reference_lapack(), "dpotrf_"));
  ASSERT_NE(reference, nullptr);
  std::mt19937_64 rng(5);
  for (int n : {1, 2, 3, 7, 8, 31, 63, 64, 65, 100, 129, 200}) {
    for (const bool definite : {true, false}) {
      if (!definite && n < 100) continue;
      const int lda = n + 3;
      const std::vector<double> b = operand(rng, static_cast<std::size_t>(n) * n);
      std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * n);  // the upper part: garbage, kept
      for (int j = 0; j < n; ++j)
        for (int i = j; i < n; ++i) {
          double sum = i == j ? static_cast<double>(n) : 0.0;
          for (int l = 0; l < n; ++l)
            sum += b[static_cast<std::size_t>(i + l * n)] * b[static_cast<std::size_t>(j + l * n)];
          a[static_cast<std::size_t>(i + j * lda)] = sum;
        }
      if (!definite) a[static_cast<std::size_t>(70 + 70 * lda)] = -1.0;
      std::vector<double> expected = a;
      int info = -7, expected_info = -7;
      dpotrf_("L", &n, a.data(), &lda, &info);
      reference("L", &n, expected.data(), &lda, &expected_info, 1);
      EXPECT_EQ(info, expected_info) << "n " << n;
      EXPECT_EQ(info, definite ? 0 : 71) << "n " << n;
      ASSERT_TRUE(same_bits(a, expected)) << "n " << n << (definite ? "" : ", not definite");
    }
  }
}

TEST_F(SupernodalKernels, TheSolvesTriangularAndMatrixVectorKernelsGiveTheReferenceBits) {
  const auto trsv = netlib<latdem::FortranDtrsv>("dtrsv_");
  const auto gemv = netlib<latdem::FortranDgemv>("dgemv_");
  ASSERT_NE(trsv, nullptr);
  ASSERT_NE(gemv, nullptr);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> diagonal(0.5, 2.0);
  for (const char* trans : {"N", "T", "C"})
    for (int n : {1, 2, 5, 8, 17, 40}) {
      const int lda = n + 2;
      std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * n);
      for (int j = 0; j < n; ++j) a[static_cast<std::size_t>(j + j * lda)] = diagonal(rng);
      std::vector<double> x = operand(rng, static_cast<std::size_t>(n)), expected = x;
      const int one = 1;
      dtrsv_("L", trans, "N", &n, a.data(), &lda, x.data(), &one);
      trsv("L", trans, "N", &n, a.data(), &lda, expected.data(), &one, 1, 1, 1);
      ASSERT_TRUE(same_bits(x, expected)) << "dtrsv " << trans << " n " << n;
    }
  int cases = 0;
  for (const char* trans : {"N", "T", "C"})
    for (int m : kRows)
      for (int n : kColumns)
        for (double alpha : {1.0, -1.0, 0.37, 0.0})
          for (double beta : kBetas) {
            const bool t = *trans != 'N';
            const int lda = m + 3, one = 1;
            const std::vector<double> a = operand(rng, static_cast<std::size_t>(lda) * n);
            const std::vector<double> x = operand(rng, static_cast<std::size_t>(t ? m : n));
            std::vector<double> y = operand(rng, static_cast<std::size_t>(t ? n : m)), expected = y;
            dgemv_(trans, &m, &n, &alpha, a.data(), &lda, x.data(), &one, &beta, y.data(), &one);
            gemv(trans, &m, &n, &alpha, a.data(), &lda, x.data(), &one, &beta, expected.data(), &one, 1);
            ASSERT_TRUE(same_bits(y, expected))
                << "dgemv " << trans << " m " << m << " n " << n << " alpha " << alpha << " beta " << beta;
            ++cases;
          }
  EXPECT_EQ(cases, 3 * 6 * 5 * 4 * 3);
  // What they do not take (an upper triangle, a unit diagonal, strided
  // vectors) goes to the system's BLAS and LAPACK: their results.
  const int n = 9, lda = 11, two = 2;
  std::vector<double> a = operand(rng, lda * n);
  for (int j = 0; j < n; ++j) a[static_cast<std::size_t>(j + j * lda)] = 1.5;
  std::vector<double> x = operand(rng, 2 * n), expected = x;
  dtrsv_("U", "N", "N", &n, a.data(), &lda, x.data(), &two);
  trsv("U", "N", "N", &n, a.data(), &lda, expected.data(), &two, 1, 1, 1);
  EXPECT_TRUE(same_bits(x, expected));
  x = expected = operand(rng, n);
  const int one = 1;
  dtrsv_("L", "N", "U", &n, a.data(), &lda, x.data(), &one);
  trsv("L", "N", "U", &n, a.data(), &lda, expected.data(), &one, 1, 1, 1);
  EXPECT_TRUE(same_bits(x, expected));
  const double alpha = 0.5, beta = 1.0;
  std::vector<double> y = operand(rng, 2 * n), y_expected = y;
  x = operand(rng, 2 * n);
  dgemv_("N", &n, &n, &alpha, a.data(), &lda, x.data(), &two, &beta, y.data(), &two);
  gemv("N", &n, &n, &alpha, a.data(), &lda, x.data(), &two, &beta, y_expected.data(), &two, 1);
  EXPECT_TRUE(same_bits(y, y_expected));
}

TEST_F(SupernodalKernels, AStaticSolveCallsThemAndNothingOfTheSystemsBlasOrLapack) {
  // A random plate of 7e3 particles, held at its foot and pulled at its
  // top: CHOLMOD factorises it supernodally (dpotrf on every supernode) and
  // solves it with dtrsv and dgemv; every call is latdem's own.
  const latdem::Triangulation t = latdem::build_random_lattice({0.3, 0.08, 0.002, 3});
  const latdem::LatticeModel model = latdem::build_lattice_model(
      t, latdem::test::paper_material(0.3),
      {latdem::SpringModel::triangle_springs, latdem::Kinematics::small, latdem::BoundaryTreatment::consistent});
  std::vector<latdem::PrescribedComponent> held;
  for (latdem::NodeId n = 0; n < t.node_count(); ++n) {
    const double y = t.position[n].y;
    if (y < 1e-3) held.push_back({n, 0, 0.0}), held.push_back({n, 1, 0.0});
    if (y > 0.079) held.push_back({n, 1, 1e-5});
  }
  const latdem::KernelCalls before = latdem::supernodal_kernel_calls();
  const std::vector<latdem::Vec2> u = latdem::solve_linear_static(model, held, {});
  const latdem::KernelCalls after = latdem::supernodal_kernel_calls();
  EXPECT_GT(after.calls - before.calls, 100u);
  EXPECT_EQ(after.forwarded, before.forwarded);
  double top = 0.0;
  for (const latdem::Vec2& x : u) top = std::max(top, x.y);
  EXPECT_NEAR(top, 1e-5, 1e-12);  // the pull, the largest displacement
}

}  // namespace
