#pragma once
// A symmetric positive definite matrix factorised by sparse Cholesky
// (CHOLMOD: a fill-reducing order, then supernodal L L^T where it pays), and
// kept factorised through low-rank changes A +- C C^T (CHOLMOD's
// update/downdate of L D L^T), which is how sequentially linear analysis
// follows a lattice that loses one spring an event without factorising it
// again (docs/statics.md).
//
// Bits: CHOLMOD's arithmetic is its own and the BLAS's that libblas.so.3
// names. With Debian's reference BLAS (libblas3, what scripts/install-deps.sh
// installs) it is the same on every ISA and thread count; an optimised BLAS
// (OpenBLAS, BLIS) picks kernels by CPU, and its last bits may differ.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <span>

namespace latdem {

class SparseCholesky {
 public:
  /// Factorises A (square, symmetric, both triangles stored; its lower one
  /// is read). Throws std::runtime_error where A is not positive definite:
  /// a pivot not positive, or the smallest pivot below `singular_below` of
  /// the largest (a stiffness with a rigid motion left free has one of
  /// round-off's size).
  explicit SparseCholesky(const Eigen::SparseMatrix<double>& A, double singular_below = 1e-12);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  [[nodiscard]] Eigen::Index size() const;
  /// x with A x = b.
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// A + C C^T (`add`) or A - C C^T, C the n-by-k matrix (k <= 8) whose row
  /// rows[r] is C_local's row r and which is zero elsewhere. A downdate must
  /// leave A positive definite (pivot_ratio() says how near it came).
  void update(std::span<const Eigen::Index> rows, const Eigen::MatrixXd& C_local, bool add);
  /// The smallest pivot over the largest (of D in L D L^T; squared L_jj in L L^T).
  [[nodiscard]] double pivot_ratio() const;
  /// Nonzeros of L, and the flops of the factorisation CHOLMOD counted.
  [[nodiscard]] double factor_nonzeros() const;
  [[nodiscard]] double factor_flops() const;

 private:
  struct Cholmod;
  std::unique_ptr<Cholmod> c_;
};

}  // namespace latdem
