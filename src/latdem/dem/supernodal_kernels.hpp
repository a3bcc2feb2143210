#pragma once
// The dense kernels of CHOLMOD's supernodal Cholesky factorisation
// (sparse_cholesky.hpp), in the place of the reference BLAS's: dgemm,
// dsyrk and dtrsm, the three LAPACK's dpotrf and CHOLMOD's supernodes spend
// the static solve's time in (docs/statics.md, "At scale"), and dpotrf,
// dtrsv and dgemv.
//
// Why latdem has its own: the engine gives the same bits on every ISA and
// thread count, which the netlib reference BLAS does (one multiply and one
// add a term, in a fixed order) and the optimised ones (OpenBLAS, BLIS,
// ATLAS) do not: they fuse multiply-adds where the CPU has them and split
// sums over threads. The reference runs at about 2.8 GFLOP/s here: a column
// at a time, out of cache. These kernels perform, for every element, the
// reference's own operations in its own order (C(i,j) += (alpha B(j,l))
// A(i,l) for l = 1, 2, ..., skipping the terms of a zero B(j,l) where it
// does), so their results are the reference's bits, and they only change
// the order in which elements are worked on: 8 or 16 rows a tile, 4
// columns at a time in registers, each column block's alpha B(j,l) found
// once (tests/unit/dem/test_supernodal_kernels.cpp compares
// them bit for bit with Debian's netlib libblas on random, zero-laden and
// signed-zero operands).
//
// They are the BLAS symbols dgemm_, dsyrk_ and dtrsm_ themselves, defined
// in the program, so that CHOLMOD and the reference LAPACK's dpotrf (which
// call the BLAS by those names) take them before the shared libblas's. The
// cases they do not speed up (the transposed A of dgemm, upper or
// transposed dsyrk, the other dtrsm sides, a unit diagonal, an alpha other
// than 1 in dtrsm) go to the next definition, the system's BLAS.
//
// So do LAPACK's dpotrf (each supernode's diagonal block) and the one
// right-hand side solve's dtrsv and dgemv: the reference LAPACK 3.11's and
// BLAS's operations in their order (dpotrf's blocks of 64 and its recursive
// DPOTRF2 calling the kernels above), so that the static solve's bits do
// not depend on which BLAS and LAPACK the system selects (an optimised
// dpotrf blocks and sums its own way). Their other cases (upper, unit
// diagonal, strided vectors) go to the system's too; CHOLMOD calls none.

#include <cstddef>
#include <cstdint>

namespace latdem {

/// Makes sure the linker keeps the kernels in a program that uses the
/// static solver (the BLAS names are referenced by shared libraries only,
/// which do not pull members out of a static library). Returns true.
bool supernodal_kernels_linked();

/// How many times the program's dgemm_ ... dgemv_ were called, and how many
/// of those calls went on to the system's BLAS or LAPACK (a case they do not
/// take): the static solve's bits are latdem's alone while the second stays 0.
struct KernelCalls {
  std::uint64_t calls = 0, forwarded = 0;
};
KernelCalls supernodal_kernel_calls();

/// The routines as Fortran defines them, with the hidden lengths of their
/// character arguments last: how another BLAS's definition is called.
using FortranDgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*,
                              const double*, const int*, const double*, const int*, const double*, double*, const int*,
                              std::size_t, std::size_t);
using FortranDsyrk = void (*)(const char*, const char*, const int*, const int*, const double*, const double*,
                              const int*, const double*, double*, const int*, std::size_t, std::size_t);
using FortranDtrsm = void (*)(const char*, const char*, const char*, const char*, const int*, const int*, const double*,
                              const double*, const int*, double*, const int*, std::size_t, std::size_t, std::size_t,
                              std::size_t);
using FortranDpotrf = void (*)(const char*, const int*, double*, const int*, int*, std::size_t);
using FortranDtrsv = void (*)(const char*, const char*, const char*, const int*, const double*, const int*, double*,
                              const int*, std::size_t, std::size_t, std::size_t);
using FortranDgemv = void (*)(const char*, const int*, const int*, const double*, const double*, const int*,
                              const double*, const int*, const double*, double*, const int*, std::size_t);

}  // namespace latdem

extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a, const int* lda,
            double* x, const int* incx);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a, const int* lda,
            const double* x, const int* incx, const double* beta, double* y, const int* incy);
}
