// SparseCholesky (dem/sparse_cholesky.hpp): CHOLMOD's factorisation solves a
// positive definite system to round-off, refuses a singular one, and a
// low-rank update or downdate of the factor gives what factorising the
// changed matrix afresh gives.
#include "latdem/dem/sparse_cholesky.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using latdem::SparseCholesky;

namespace {

/// The 5-point Laplacian of an n x n grid, plus `shift` on the diagonal:
/// positive definite for shift > 0, singular (constants) for shift = 0.
Eigen::SparseMatrix<double> grid_laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  const auto at = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int k = at(i, j);
      t.emplace_back(k, k, shift);
      const int neighbours[2][2] = {{i + 1, j}, {i, j + 1}};
      for (const auto& [a, b] : neighbours) {
        if (a >= n || b >= n) continue;
        const int l = at(a, b);
        t.emplace_back(k, k, 1.0);
        t.emplace_back(l, l, 1.0);
        t.emplace_back(k, l, -1.0);
        t.emplace_back(l, k, -1.0);
      }
    }
  Eigen::SparseMatrix<double> A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

Eigen::VectorXd some_vector(Eigen::Index size) {
  Eigen::VectorXd b(size);
  for (Eigen::Index k = 0; k < size; ++k) b[k] = std::sin(0.37 * static_cast<double>(k)) + 0.1;
  return b;
}

}  // namespace

TEST(SparseCholesky, SolvesAPositiveDefiniteSystemToRoundOff) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(60, 1e-3);  // 3600 unknowns: supernodal
  const Eigen::VectorXd b = some_vector(A.rows());
  const SparseCholesky factor(A);
  const Eigen::VectorXd x = factor.solve(b);
  // Backward stable: the residual is round-off times |A| |x|.
  EXPECT_LT((A * x - b).cwiseAbs().maxCoeff(), 1e-12 * 4.0 * x.cwiseAbs().maxCoeff());
  EXPECT_GT(factor.factor_nonzeros(),
            static_cast<double>(A.nonZeros() / 2));  // fill: L holds more than A's lower triangle
}

TEST(SparseCholesky, RefusesASingularMatrix) {
  // The pure Laplacian has the constants in its null space: its last pivot is round-off.
  EXPECT_THROW(SparseCholesky(grid_laplacian(30, 0.0)), std::runtime_error);
  // Told to accept any positive pivot, the shifted one is accepted however small the shift.
  EXPECT_NO_THROW(SparseCholesky(grid_laplacian(30, 1e-14), 0.0));
}

TEST(SparseCholesky, AnUpdateAndDowndateGiveTheFactorOfTheChangedMatrix) {
  // Take a "spring" out of the grid (the edge between two unknowns: A - c c^T,
  // c = e_k - e_l) and put a stiffer one in elsewhere (A + 4 d d^T), as a
  // break and a change of the triangle couplings do: the updated factor
  // solves as the changed matrix's own factor does.
  Eigen::SparseMatrix<double> A = grid_laplacian(40, 1e-2);
  SparseCholesky updated(A);
  const Eigen::Index k = 41 * 10, l = k + 1, p = 40 * 25 + 7, q = p + 40;
  const std::vector<Eigen::Index> rows_down = {k, l}, rows_up = {q, p};  // any order of rows
  Eigen::MatrixXd down(2, 1), up(2, 1);
  down << 1.0, -1.0;
  up << -2.0, 2.0;
  updated.update(rows_up, up, true);
  updated.update(rows_down, down, false);
  A.coeffRef(k, k) -= 1.0, A.coeffRef(l, l) -= 1.0, A.coeffRef(k, l) += 1.0, A.coeffRef(l, k) += 1.0;
  A.coeffRef(p, p) += 4.0, A.coeffRef(q, q) += 4.0, A.coeffRef(p, q) -= 4.0, A.coeffRef(q, p) -= 4.0;
  const SparseCholesky fresh(A);
  const Eigen::VectorXd b = some_vector(A.rows());
  const Eigen::VectorXd x_updated = updated.solve(b), x_fresh = fresh.solve(b);
  EXPECT_LT((x_updated - x_fresh).cwiseAbs().maxCoeff(), 1e-11 * x_fresh.cwiseAbs().maxCoeff());
  EXPECT_LT((A * x_updated - b).cwiseAbs().maxCoeff(), 1e-11 * x_fresh.cwiseAbs().maxCoeff());
  // And it is not the old matrix's solution: the change is felt.
  EXPECT_GT((x_updated - SparseCholesky(grid_laplacian(40, 1e-2)).solve(b)).cwiseAbs().maxCoeff(),
            1e-3 * x_fresh.cwiseAbs().maxCoeff());
}

TEST(SparseCholesky, AKeptSolutionFollowsTheUpdatesAndTheChangeOfB) {
  // The forward half y = L^-1 P b kept through an update and a downdate
  // (with b changed at the rows they touch, as a spring at a wall changes
  // K_fp u_p): the backward half alone then solves the changed system.
  Eigen::SparseMatrix<double> A = grid_laplacian(40, 1e-2);
  SparseCholesky kept(A);
  Eigen::VectorXd b = some_vector(A.rows());
  kept.keep_solution_of(b);
  EXPECT_LT((kept.solve_kept() - kept.solve(b)).cwiseAbs().maxCoeff(), 1e-13 * kept.solve(b).cwiseAbs().maxCoeff());
  const Eigen::Index k = 41 * 10, l = k + 1, p = 40 * 25 + 7, q = p + 40;
  const std::vector<Eigen::Index> rows_up = {q, p}, rows_down = {k, l};
  Eigen::MatrixXd up(2, 1), down(2, 1);
  up << -2.0, 2.0;
  down << 1.0, -1.0;
  const std::vector<double> delta_b = {0.5, -0.25};  // at rows k, l
  kept.update(rows_up, up, true);
  kept.update(rows_down, down, false, delta_b);
  A.coeffRef(k, k) -= 1.0, A.coeffRef(l, l) -= 1.0, A.coeffRef(k, l) += 1.0, A.coeffRef(l, k) += 1.0;
  A.coeffRef(p, p) += 4.0, A.coeffRef(q, q) += 4.0, A.coeffRef(p, q) -= 4.0, A.coeffRef(q, p) -= 4.0;
  b[k] += 0.5, b[l] -= 0.25;
  const Eigen::VectorXd x_fresh = SparseCholesky(A).solve(b), x_kept = kept.solve_kept();
  EXPECT_LT((x_kept - x_fresh).cwiseAbs().maxCoeff(), 1e-11 * x_fresh.cwiseAbs().maxCoeff());
  EXPECT_LT((kept.solve(b) - x_fresh).cwiseAbs().maxCoeff(), 1e-11 * x_fresh.cwiseAbs().maxCoeff());
  // A change of b with no kept solution, or with nothing to carry it, is a mistake.
  SparseCholesky plain(A);
  EXPECT_THROW(plain.update(rows_down, down, false, delta_b), std::logic_error);
  EXPECT_THROW(kept.update(rows_down, Eigen::MatrixXd(2, 0), false, delta_b), std::logic_error);
}
