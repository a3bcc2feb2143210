#include "latdem/dem/supernodal_kernels.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"

namespace latdem {

bool supernodal_kernels_linked() {
  return true;
}

namespace {
std::atomic<std::uint64_t> kernel_calls{0}, kernel_forwards{0};
}  // namespace

KernelCalls supernodal_kernel_calls() {
  return {kernel_calls.load(std::memory_order_relaxed), kernel_forwards.load(std::memory_order_relaxed)};
}

namespace {

using simd::v8;
using Index = std::ptrdiff_t;

bool is(const char* flag, char upper) {
  return *flag == upper || *flag == upper - 'A' + 'a';
}

/// The next definition of a BLAS routine after this program's: the
/// system's libblas (Fortran's hidden string lengths passed as 1).
template <typename Function>
Function next_definition(const char* name) {
  void* symbol = dlsym(RTLD_NEXT, name);
  if (symbol == nullptr) {
    // A program that calls the kernels itself, with no library that loads the BLAS.
    if (void* blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_LOCAL); blas != nullptr) symbol = dlsym(blas, name);
  }
  if (symbol == nullptr) {
    std::fprintf(stderr, "latdem: no BLAS routine %s after latdem's kernels (libblas not loaded)\n", name);
    std::abort();
  }
  return reinterpret_cast<Function>(symbol);
}

/// The operand whose entry b(j, l) scales column l of A into column j of C:
/// at b[j * column + l * term]; whether the reference skips the terms of a
/// zero b(j, l) (dsyrk does; the dgemm of the reference Debian ships,
/// 3.11, does not, so that an Inf or NaN in A propagates: the tests tell).
struct Scales {
  const double* b;
  Index column, term;
  bool skips_zeros;
  [[nodiscard]] double at(Index j, Index l) const { return b[j * column + l * term]; }
};

/// The scales of a block of W <= 4 columns, term by term: alpha b(j + q, l)
/// at [4 l + q] (the reference's TEMP), and whether term l has a scale to
/// skip (a zero b where the reference skips those).
struct BlockScales {
  const double* scaled;
  const unsigned char* skips;
};

/// C(i, j) += (alpha b(j, l)) A(i, l) for l = 0 .. k-1 in order (the terms
/// of a zero b(j, l) skipped where the reference skips them): the
/// reference's operations on one element. Rows [i, i + 8 R) of columns
/// [j, j + W) in registers.
template <int R, int W>
[[gnu::always_inline]] inline void add_products_tile(double* c, Index ldc, const double* a, Index lda, BlockScales s,
                                                     Index k) {
  v8 acc[W][R];
  for (int q = 0; q < W; ++q)
    for (int r = 0; r < R; ++r) acc[q][r] = simd::load(c + q * ldc + 8 * r);
  for (Index l = 0; l < k; ++l) {
    v8 x[R];
    for (int r = 0; r < R; ++r) x[r] = simd::load(a + l * lda + 8 * r);
    const double* t = s.scaled + 4 * l;
    if (s.skips[l] == 0) {
      for (int q = 0; q < W; ++q)
        for (int r = 0; r < R; ++r) acc[q][r] += simd::splat(t[q]) * x[r];
    } else {
      for (int q = 0; q < W; ++q)
        if ((s.skips[l] >> q & 1) == 0)
          for (int r = 0; r < R; ++r) acc[q][r] += simd::splat(t[q]) * x[r];
    }
  }
  for (int q = 0; q < W; ++q)
    for (int r = 0; r < R; ++r) simd::store(c + q * ldc + 8 * r, acc[q][r]);
}

/// The same for one element of column q of the block.
[[gnu::always_inline]] inline void add_products_element(double* c, const double* a, Index lda, BlockScales s, int q,
                                                        Index k) {
  double sum = *c;
  for (Index l = 0; l < k; ++l)
    if ((s.skips[l] >> q & 1) == 0) sum += s.scaled[4 * l + q] * a[l * lda];
  *c = sum;
}

/// The block's scales into `scaled` and `skips` (reused: no allocation once they have grown).
BlockScales block_scales(std::vector<double>& scaled, std::vector<unsigned char>& skips, Scales s, Index j, int w,
                         Index k, double alpha) {
  scaled.resize(4 * static_cast<std::size_t>(k));
  skips.resize(static_cast<std::size_t>(k));
  for (Index l = 0; l < k; ++l) {
    unsigned char skip = 0;
    for (int q = 0; q < 4; ++q) {
      const double b = q < w ? s.at(j + q, l) : 0.0;
      scaled[static_cast<std::size_t>(4 * l + q)] = alpha * b;
      if (q < w && s.skips_zeros && b == 0.0) skip = static_cast<unsigned char>(skip | 1u << q);
    }
    skips[static_cast<std::size_t>(l)] = skip;
  }
  return {scaled.data(), skips.data()};
}

/// Rows [row_begin, row_end) of columns [j, j + w), w <= 4, of C: A's rows
/// from row_begin, C's too (c and a point at row 0 of column j and of A).
LATDEM_VECTOR_VERSIONS void add_products_rows(double* c, Index ldc, const double* a, Index lda, BlockScales s, int w,
                                              Index row_begin, Index row_end, Index k) {
  Index i = row_begin;
  if (w == 4)
    for (; i + 16 <= row_end; i += 16) add_products_tile<2, 4>(c + i, ldc, a + i, lda, s, k);
  for (; i + 8 <= row_end; i += 8) {
    double* ci = c + i;
    const double* ai = a + i;
    switch (w) {
      case 4:
        add_products_tile<1, 4>(ci, ldc, ai, lda, s, k);
        break;
      case 3:
        add_products_tile<1, 3>(ci, ldc, ai, lda, s, k);
        break;
      case 2:
        add_products_tile<1, 2>(ci, ldc, ai, lda, s, k);
        break;
      default:
        add_products_tile<1, 1>(ci, ldc, ai, lda, s, k);
        break;
    }
  }
  for (int q = 0; q < w; ++q)
    for (Index r = i; r < row_end; ++r) add_products_element(c + q * ldc + r, a + r, lda, s, q, k);
}

/// The block's own triangle, for dsyrk: rows [j + q, j + w) of column q.
void add_products_triangle(double* c, Index ldc, const double* a, Index lda, BlockScales s, Index j, int w, Index k) {
  for (int q = 0; q < w; ++q)
    for (Index r = j + q; r < j + w; ++r) add_products_element(c + q * ldc + r, a + r, lda, s, q, k);
}

/// Columns [j, j + w) of C += alpha (the b of Scales) A, rows [row_begin,
/// row_end), and for dsyrk first the block's own triangle.
void add_products(double* c, Index ldc, const double* a, Index lda, Scales s, Index j, int w, Index row_begin,
                  Index row_end, Index k, double alpha, bool triangle) {
  thread_local std::vector<double> scaled;
  thread_local std::vector<unsigned char> skips;
  const BlockScales block = block_scales(scaled, skips, s, j, w, k, alpha);
  if (triangle) add_products_triangle(c, ldc, a, lda, block, j, w, k);
  add_products_rows(c, ldc, a, lda, block, w, row_begin, row_end, k);
}

/// C(rows, j) = 0 (beta 0) or beta C(rows, j) (beta not 1), as the reference does first.
void scale_column(double* c, Index row_begin, Index row_end, double beta) {
  if (beta == 0.0) {
    std::fill(c + row_begin, c + row_end, 0.0);
  } else if (beta != 1.0) {
    for (Index r = row_begin; r < row_end; ++r) c[r] = beta * c[r];
  }
}

/// B(i, j) for rows [i, i + 8) of a right, lower, transposed, non-unit
/// solve with alpha 1: B(i, j) -= A(j, k) B(i, k) for k < j in order (the
/// terms of a zero A(j, k) skipped), then B(i, j) = (1 / A(j, j)) B(i, j).
LATDEM_VECTOR_VERSIONS void solve_rows(double* b, Index ldb, const double* a, Index lda, Index n) {
  for (Index j = 0; j < n; j += 4) {
    const int w = static_cast<int>(std::min<Index>(4, n - j));
    v8 acc[4];
    for (int q = 0; q < w; ++q) acc[q] = simd::load(b + (j + q) * ldb);
    for (Index k = 0; k < j; ++k) {
      const v8 x = simd::load(b + k * ldb);
      for (int q = 0; q < w; ++q) {
        const double t = a[(j + q) + k * lda];
        if (t != 0.0) acc[q] -= simd::splat(t) * x;
      }
    }
    for (int q = 0; q < w; ++q) {
      for (int p = 0; p < q; ++p) {
        const double t = a[(j + q) + (j + p) * lda];
        if (t != 0.0) acc[q] -= simd::splat(t) * acc[p];
      }
      acc[q] = simd::splat(1.0 / a[(j + q) + (j + q) * lda]) * acc[q];
      simd::store(b + (j + q) * ldb, acc[q]);
    }
  }
}

/// The same for one row.
void solve_row(double* b, Index ldb, const double* a, Index lda, Index n) {
  for (Index j = 0; j < n; ++j) {
    double x = b[j * ldb];
    for (Index k = 0; k < j; ++k) {
      const double t = a[j + k * lda];
      if (t != 0.0) x -= t * b[k * ldb];
    }
    b[j * ldb] = (1.0 / a[j + j * lda]) * x;
  }
}

}  // namespace

}  // namespace latdem

using latdem::Index;

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
                       const double* beta, double* c, const int* ldc) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  const bool b_transposed = latdem::is(transb, 'T') || latdem::is(transb, 'C');
  const bool fast = latdem::is(transa, 'N') && (b_transposed || latdem::is(transb, 'N')) && *m >= 0 && *n >= 0 &&
                    *k >= 0 && *lda >= std::max(1, *m) && *ldb >= std::max(1, b_transposed ? *n : *k) &&
                    *ldc >= std::max(1, *m) && *alpha != 0.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDgemm>("dgemm_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, 1, 1);
    return;
  }
  if (*m == 0 || *n == 0 || (*k == 0 && *beta == 1.0)) return;
  const Index ldc_ = *ldc, lda_ = *lda, ldb_ = *ldb;
  // b(j, l): B(j, l) transposed, B(l, j) not.
  const latdem::Scales s = b_transposed ? latdem::Scales{b, 1, ldb_, false} : latdem::Scales{b, ldb_, 1, false};
  for (Index j = 0; j < *n; j += 4) {
    const int w = static_cast<int>(std::min<Index>(4, *n - j));
    for (int q = 0; q < w; ++q) latdem::scale_column(c + (j + q) * ldc_, 0, *m, *beta);
    latdem::add_products(c + j * ldc_, ldc_, a, lda_, s, j, w, 0, *m, *k, *alpha, false);
  }
}

extern "C" void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* beta, double* c, const int* ldc) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  const bool fast = latdem::is(uplo, 'L') && latdem::is(trans, 'N') && *n >= 0 && *k >= 0 && *lda >= std::max(1, *n) &&
                    *ldc >= std::max(1, *n) && *alpha != 0.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDsyrk>("dsyrk_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(uplo, trans, n, k, alpha, a, lda, beta, c, ldc, 1, 1);
    return;
  }
  if (*n == 0 || (*k == 0 && *beta == 1.0)) return;
  const Index ldc_ = *ldc, lda_ = *lda, size = *n;
  // C's lower triangle from A A^T: b(j, l) = A(j, l).
  const latdem::Scales s{a, 1, lda_, true};
  for (Index j = 0; j < size; j += 4) {
    const int w = static_cast<int>(std::min<Index>(4, size - j));
    for (int q = 0; q < w; ++q) latdem::scale_column(c + (j + q) * ldc_, j + q, size, *beta);
    // The block's own triangle element by element, the rows below in tiles.
    latdem::add_products(c + j * ldc_, ldc_, a, lda_, s, j, w, j + w, size, *k, *alpha, true);
  }
}

extern "C" void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
                       const int* n, const double* alpha, const double* a, const int* lda, double* b, const int* ldb) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  const bool fast = latdem::is(side, 'R') && latdem::is(uplo, 'L') &&
                    (latdem::is(transa, 'T') || latdem::is(transa, 'C')) && latdem::is(diag, 'N') && *m >= 0 &&
                    *n >= 0 && *lda >= std::max(1, *n) && *ldb >= std::max(1, *m) && *alpha == 1.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDtrsm>("dtrsm_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(side, uplo, transa, diag, m, n, alpha, a, lda, b, ldb, 1, 1, 1, 1);
    return;
  }
  if (*m == 0 || *n == 0) return;
  const Index ldb_ = *ldb, lda_ = *lda, rows = *m;
  Index i = 0;
  for (; i + 8 <= rows; i += 8) latdem::solve_rows(b + i, ldb_, a, lda_, *n);
  for (; i < rows; ++i) latdem::solve_row(b + i, ldb_, a, lda_, *n);
}

// The factorisation's diagonal blocks (LAPACK's dpotrf, which CHOLMOD calls
// on each supernode) and the solve's kernels for one right-hand side
// (dtrsv, dgemv), as the reference LAPACK 3.11 and BLAS compute them, so
// that the static solve's bits are the reference's whichever BLAS and
// LAPACK the system selects (OpenBLAS's dpotrf has its own blocking and
// kernels). The same operations in the same order as the Fortran: the
// comments name its loops.

namespace latdem {
namespace {

/// The reference ilaenv's block size for DPOTRF.
constexpr int kPotrfBlock = 64;

/// DPOTRF2 for the lower triangle: recursive, halves n each time.
void lower_cholesky_recursive(int n, double* a, int lda, int* info) {
  *info = 0;
  if (n == 0) return;
  if (n == 1) {
    // A(1,1).LE.ZERO .OR. DISNAN(A(1,1)): not positive definite.
    if (a[0] <= 0.0 || a[0] != a[0]) {
      *info = 1;
      return;
    }
    a[0] = std::sqrt(a[0]);
    return;
  }
  const int n1 = n / 2, n2 = n - n1;
  const double one = 1.0, minus_one = -1.0;
  lower_cholesky_recursive(n1, a, lda, info);
  if (*info != 0) return;
  double* a21 = a + n1;
  double* a22 = a + n1 + static_cast<Index>(n1) * lda;
  dtrsm_("R", "L", "T", "N", &n2, &n1, &one, a, &lda, a21, &lda);
  dsyrk_("L", "N", &n2, &n1, &minus_one, a21, &lda, &one, a22, &lda);
  lower_cholesky_recursive(n2, a22, lda, info);
  if (*info != 0) *info += n1;
}

}  // namespace
}  // namespace latdem

extern "C" void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  if (!latdem::is(uplo, 'L') || *n < 0 || *lda < std::max(1, *n)) {
    static const auto next = latdem::next_definition<latdem::FortranDpotrf>("dpotrf_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(uplo, n, a, lda, info, 1);
    return;
  }
  *info = 0;
  const int size = *n, ld = *lda;
  if (size == 0) return;
  if (latdem::kPotrfBlock >= size) {
    latdem::lower_cholesky_recursive(size, a, ld, info);
    return;
  }
  const double one = 1.0, minus_one = -1.0;
  const auto at = [&](int i, int j) { return a + i + static_cast<Index>(j) * ld; };
  // DO 20 J = 1, N, NB (from 0 here).
  for (int j = 0; j < size; j += latdem::kPotrfBlock) {
    const int jb = std::min(latdem::kPotrfBlock, size - j);
    dsyrk_("L", "N", &jb, &j, &minus_one, at(j, 0), &ld, &one, at(j, j), &ld);
    latdem::lower_cholesky_recursive(jb, at(j, j), ld, info);
    if (*info != 0) {
      *info += j;
      return;
    }
    if (j + jb < size) {
      const int below = size - j - jb;
      dgemm_("N", "T", &below, &jb, &j, &minus_one, at(j + jb, 0), &ld, at(j, 0), &ld, &one, at(j + jb, j), &ld);
      dtrsm_("R", "L", "T", "N", &below, &jb, &one, at(j, j), &ld, at(j + jb, j), &ld);
    }
  }
}

extern "C" void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
                       const int* lda, double* x, const int* incx) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  const bool transposed = latdem::is(trans, 'T') || latdem::is(trans, 'C');
  if (!latdem::is(uplo, 'L') || !(transposed || latdem::is(trans, 'N')) || !latdem::is(diag, 'N') || *n < 0 ||
      *lda < std::max(1, *n) || *incx != 1) {
    static const auto next = latdem::next_definition<latdem::FortranDtrsv>("dtrsv_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(uplo, trans, diag, n, a, lda, x, incx, 1, 1, 1);
    return;
  }
  const Index size = *n, ld = *lda;
  if (!transposed) {
    // DO 60 J = 1,N: X(J) = X(J)/A(J,J), then X(I) = X(I) - TEMP*A(I,J) below it.
    for (Index j = 0; j < size; ++j) {
      if (x[j] == 0.0) continue;
      x[j] = x[j] / a[j + j * ld];
      const double temp = x[j];
      const double* column = a + j * ld;
      for (Index i = j + 1; i < size; ++i) x[i] = x[i] - temp * column[i];
    }
  } else {
    // DO 140 J = N,1,-1: TEMP = X(J) - A(I,J)*X(I) for I = N .. J+1, then / A(J,J).
    for (Index j = size - 1; j >= 0; --j) {
      double temp = x[j];
      const double* column = a + j * ld;
      for (Index i = size - 1; i > j; --i) temp = temp - column[i] * x[i];
      x[j] = temp / column[j];
    }
  }
}

extern "C" void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
                       const int* lda, const double* x, const int* incx, const double* beta, double* y,
                       const int* incy) {
  latdem::kernel_calls.fetch_add(1, std::memory_order_relaxed);
  const bool transposed = latdem::is(trans, 'T') || latdem::is(trans, 'C');
  if (!(transposed || latdem::is(trans, 'N')) || *m < 0 || *n < 0 || *lda < std::max(1, *m) || *incx != 1 ||
      *incy != 1) {
    static const auto next = latdem::next_definition<latdem::FortranDgemv>("dgemv_");
    latdem::kernel_forwards.fetch_add(1, std::memory_order_relaxed);
    next(trans, m, n, alpha, a, lda, x, incx, beta, y, incy, 1);
    return;
  }
  const Index rows = *m, columns = *n, ld = *lda;
  if (rows == 0 || columns == 0 || (*alpha == 0.0 && *beta == 1.0)) return;
  const Index length_y = transposed ? columns : rows;
  // y := beta*y first.
  if (*beta != 1.0) {
    for (Index i = 0; i < length_y; ++i) y[i] = *beta == 0.0 ? 0.0 : *beta * y[i];
  }
  if (*alpha == 0.0) return;
  if (!transposed) {
    // DO 60 J = 1,N, every term (the reference Debian ships, 3.11, skips
    // none for a zero X(J), as its dgemm: the tests tell).
    for (Index j = 0; j < columns; ++j) {
      const double temp = *alpha * x[j];
      const double* column = a + j * ld;
      for (Index i = 0; i < rows; ++i) y[i] = y[i] + temp * column[i];
    }
  } else {
    // DO 100 J = 1,N: TEMP = sum of A(I,J)*X(I) from I = 1, then Y(J) + ALPHA*TEMP.
    for (Index j = 0; j < columns; ++j) {
      double temp = 0.0;
      const double* column = a + j * ld;
      for (Index i = 0; i < rows; ++i) temp = temp + column[i] * x[i];
      y[j] = y[j] + *alpha * temp;
    }
  }
}
