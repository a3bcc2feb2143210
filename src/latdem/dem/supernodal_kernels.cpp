#include "latdem/dem/supernodal_kernels.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"

namespace latdem {

bool supernodal_kernels_linked() {
  return true;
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
/// zero b(j, l) (dsyrk does; dgemm no longer does since LAPACK 3.10, so
/// that an Inf or NaN in A propagates).
struct Scales {
  const double* b;
  Index column, term;
  bool skips_zeros;
  [[nodiscard]] double at(Index j, Index l) const { return b[j * column + l * term]; }
};

/// C(i, j) += (alpha b(j, l)) A(i, l) for l = 0 .. k-1 in order (the terms
/// of a zero b(j, l) skipped where the reference skips them): the
/// reference's operations on one element.
/// Rows [i, i + 8) of columns [j, j + W) in registers.
template <int W>
[[gnu::always_inline]] inline void add_products_tile(double* c, Index ldc, const double* a, Index lda, Scales s,
                                                     Index j, Index k, double alpha) {
  v8 acc[W];
  for (int q = 0; q < W; ++q) acc[q] = simd::load(c + q * ldc);
  for (Index l = 0; l < k; ++l) {
    const v8 x = simd::load(a + l * lda);
    double t[W];
    bool all = true;
    for (int q = 0; q < W; ++q) {
      t[q] = s.at(j + q, l);
      all = all && (t[q] != 0.0 || !s.skips_zeros);
    }
    if (all) {
      for (int q = 0; q < W; ++q) acc[q] += simd::splat(alpha * t[q]) * x;
    } else {
      for (int q = 0; q < W; ++q)
        if (t[q] != 0.0) acc[q] += simd::splat(alpha * t[q]) * x;
    }
  }
  for (int q = 0; q < W; ++q) simd::store(c + q * ldc, acc[q]);
}

/// The same for one element.
[[gnu::always_inline]] inline void add_products_element(double* c, const double* a, Index lda, Scales s, Index j,
                                                        Index k, double alpha) {
  double sum = *c;
  for (Index l = 0; l < k; ++l) {
    const double t = s.at(j, l);
    if (t != 0.0 || !s.skips_zeros) sum += (alpha * t) * a[l * lda];
  }
  *c = sum;
}

/// Rows [row_begin, row_end) of columns [j, j + w), w <= 4, of C: A's rows
/// from row_begin, C's too (c and a point at row 0 of column j and of A).
LATDEM_VECTOR_VERSIONS void add_products(double* c, Index ldc, const double* a, Index lda, Scales s, Index j, int w,
                                         Index row_begin, Index row_end, Index k, double alpha) {
  Index i = row_begin;
  for (; i + 8 <= row_end; i += 8) {
    double* ci = c + i;
    const double* ai = a + i;
    switch (w) {
      case 4:
        add_products_tile<4>(ci, ldc, ai, lda, s, j, k, alpha);
        break;
      case 3:
        add_products_tile<3>(ci, ldc, ai, lda, s, j, k, alpha);
        break;
      case 2:
        add_products_tile<2>(ci, ldc, ai, lda, s, j, k, alpha);
        break;
      default:
        add_products_tile<1>(ci, ldc, ai, lda, s, j, k, alpha);
        break;
    }
  }
  for (int q = 0; q < w; ++q)
    for (Index r = i; r < row_end; ++r) add_products_element(c + q * ldc + r, a + r, lda, s, j + q, k, alpha);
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
  const bool b_transposed = latdem::is(transb, 'T') || latdem::is(transb, 'C');
  const bool fast = latdem::is(transa, 'N') && (b_transposed || latdem::is(transb, 'N')) && *m >= 0 && *n >= 0 &&
                    *k >= 0 && *lda >= std::max(1, *m) && *ldb >= std::max(1, b_transposed ? *n : *k) &&
                    *ldc >= std::max(1, *m) && *alpha != 0.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDgemm>("dgemm_");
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
    latdem::add_products(c + j * ldc_, ldc_, a, lda_, s, j, w, 0, *m, *k, *alpha);
  }
}

extern "C" void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* beta, double* c, const int* ldc) {
  const bool fast = latdem::is(uplo, 'L') && latdem::is(trans, 'N') && *n >= 0 && *k >= 0 && *lda >= std::max(1, *n) &&
                    *ldc >= std::max(1, *n) && *alpha != 0.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDsyrk>("dsyrk_");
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
    for (int q = 0; q < w; ++q)
      for (Index r = j + q; r < j + w; ++r)
        latdem::add_products_element(c + (j + q) * ldc_ + r, a + r, lda_, s, j + q, *k, *alpha);
    latdem::add_products(c + j * ldc_, ldc_, a, lda_, s, j, w, j + w, size, *k, *alpha);
  }
}

extern "C" void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
                       const int* n, const double* alpha, const double* a, const int* lda, double* b, const int* ldb) {
  const bool fast = latdem::is(side, 'R') && latdem::is(uplo, 'L') &&
                    (latdem::is(transa, 'T') || latdem::is(transa, 'C')) && latdem::is(diag, 'N') && *m >= 0 &&
                    *n >= 0 && *lda >= std::max(1, *n) && *ldb >= std::max(1, *m) && *alpha == 1.0;
  if (!fast) {
    static const auto next = latdem::next_definition<latdem::FortranDtrsm>("dtrsm_");
    next(side, uplo, transa, diag, m, n, alpha, a, lda, b, ldb, 1, 1, 1, 1);
    return;
  }
  if (*m == 0 || *n == 0) return;
  const Index ldb_ = *ldb, lda_ = *lda, rows = *m;
  Index i = 0;
  for (; i + 8 <= rows; i += 8) latdem::solve_rows(b + i, ldb_, a, lda_, *n);
  for (; i < rows; ++i) latdem::solve_row(b + i, ldb_, a, lda_, *n);
}
