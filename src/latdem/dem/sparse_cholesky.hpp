#pragma once
// A symmetric positive definite matrix factorised by sparse Cholesky
// (CHOLMOD: a fill-reducing order, then supernodal L L^T where it pays), and
// kept factorised through low-rank changes A +- C C^T (CHOLMOD's
// update/downdate of L D L^T), which is how sequentially linear analysis
// follows a lattice that loses one spring an event without factorising it
// again (docs/statics.md).
//
// Bits: CHOLMOD's arithmetic is its own C and its BLAS and LAPACK calls
// latdem's (supernodal_kernels.hpp: the reference's operations in the
// reference's order), so the same on every ISA, thread count and system
// BLAS.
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
  /// leave A positive definite (pivot_ratio() says how near it came). With
  /// a kept solution (below), `delta_b` (one value a row, or empty: none) is
  /// the change of its b at those rows, which the update takes in; k must
  /// then be > 0 where delta_b is not zero.
  void update(std::span<const Eigen::Index> rows, const Eigen::MatrixXd& C_local, bool add,
              std::span<const double> delta_b = {});
  /// Keeps the forward half of the solve of A x = b, y = L^-1 P b, up to date
  /// through every update (CHOLMOD's update with its solution), so that
  /// solve_kept() is the backward half alone: half a solve's work. Turns the
  /// factor into a simplicial L D L^T, as an update would.
  void keep_solution_of(const Eigen::VectorXd& b);
  [[nodiscard]] bool keeps_solution() const;
  /// x with A x = b + the delta_b of the updates since keep_solution_of(b).
  [[nodiscard]] Eigen::VectorXd solve_kept() const;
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
