#include "latdem/dem/sparse_cholesky.hpp"

#include <cholmod.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace latdem {

struct SparseCholesky::Cholmod {
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  std::vector<int> position;  ///< position[i]: where row i of A is in P A P^T

  Cholmod() {
    cholmod_start(&common);
    common.print = 0;  // its errors come back as exceptions, not lines on stderr
  }
  ~Cholmod() {
    if (L != nullptr) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
};

namespace {

/// A's compressed columns as CHOLMOD reads them, without a copy: its lower triangle.
cholmod_sparse lower_triangle_view(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<std::size_t>(A.rows());
  s.ncol = static_cast<std::size_t>(A.cols());
  s.nzmax = static_cast<std::size_t>(A.nonZeros());
  s.p = const_cast<int*>(A.outerIndexPtr());
  s.i = const_cast<int*>(A.innerIndexPtr());
  s.x = const_cast<double*>(A.valuePtr());
  s.stype = -1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

}  // namespace

SparseCholesky::SparseCholesky(const Eigen::SparseMatrix<double>& A, double singular_below)
    : c_(std::make_unique<Cholmod>()) {
  if (A.rows() != A.cols()) throw std::invalid_argument("SparseCholesky: the matrix is not square");
  Eigen::SparseMatrix<double> compressed;
  const Eigen::SparseMatrix<double>* a = &A;
  if (!A.isCompressed()) {
    compressed = A;
    compressed.makeCompressed();
    a = &compressed;
  }
  cholmod_sparse view = lower_triangle_view(*a);
  cholmod_common& cm = c_->common;
  // CHOLMOD's default choice: AMD, and nested dissection (METIS) where
  // AMD's fill is large, as on a 2D lattice past 1e4 particles; supernodal
  // where the flops per entry of L pay for dense kernels.
  c_->L = cholmod_analyze(&view, &cm);
  if (c_->L == nullptr) throw std::runtime_error("SparseCholesky: CHOLMOD's analysis failed (out of memory?)");
  cholmod_factorize(&view, c_->L, &cm);
  if (cm.status == CHOLMOD_NOT_POSDEF || c_->L->minor < c_->L->n)
    throw std::runtime_error("SparseCholesky: the matrix is not positive definite");
  if (cm.status < CHOLMOD_OK)
    throw std::runtime_error("SparseCholesky: CHOLMOD's factorisation failed (out of memory?)");
  if (pivot_ratio() < singular_below)
    throw std::runtime_error("SparseCholesky: the matrix is singular to working precision");
  const int* perm = static_cast<const int*>(c_->L->Perm);
  c_->position.resize(c_->L->n);
  for (std::size_t k = 0; k < c_->L->n; ++k) c_->position[static_cast<std::size_t>(perm[k])] = static_cast<int>(k);
}

SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

Eigen::Index SparseCholesky::size() const {
  return static_cast<Eigen::Index>(c_->L->n);
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  if (b.size() != size()) throw std::invalid_argument("SparseCholesky::solve: b has the wrong size");
  cholmod_dense B{};
  B.nrow = B.nzmax = B.d = static_cast<std::size_t>(b.size());
  B.ncol = 1;
  B.x = const_cast<double*>(b.data());
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, c_->L, &B, &c_->common);
  if (X == nullptr) throw std::runtime_error("SparseCholesky::solve: CHOLMOD's solve failed (out of memory?)");
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), b.size());
  cholmod_free_dense(&X, &c_->common);
  return x;
}

void SparseCholesky::update(std::span<const Eigen::Index> rows, const Eigen::MatrixXd& C_local, bool add) {
  if (static_cast<Eigen::Index>(rows.size()) != C_local.rows())
    throw std::invalid_argument("SparseCholesky::update: one row index a row of C");
  const auto k = static_cast<std::size_t>(C_local.cols());
  if (k == 0) return;
  cholmod_common& cm = c_->common;
  // C's rows go where P puts them: CHOLMOD changes L D L^T = P A P^T.
  std::vector<std::pair<int, Eigen::Index>> order;
  for (std::size_t r = 0; r < rows.size(); ++r)
    order.emplace_back(c_->position[static_cast<std::size_t>(rows[r])], static_cast<Eigen::Index>(r));
  std::sort(order.begin(), order.end());
  cholmod_sparse* C = cholmod_allocate_sparse(c_->L->n, k, rows.size() * k, 1, 1, 0, CHOLMOD_REAL, &cm);
  if (C == nullptr) throw std::runtime_error("SparseCholesky::update: out of memory");
  auto* p = static_cast<int*>(C->p);
  auto* i = static_cast<int*>(C->i);
  auto* x = static_cast<double*>(C->x);
  int nz = 0;
  for (std::size_t j = 0; j < k; ++j) {
    p[j] = nz;
    for (const auto& [row, r] : order) {
      i[nz] = row;
      x[nz] = C_local(r, static_cast<Eigen::Index>(j));
      ++nz;
    }
  }
  p[k] = nz;
  const int ok = cholmod_updown(add ? 1 : 0, C, c_->L, &cm);
  cholmod_free_sparse(&C, &cm);
  if (ok == 0 || cm.status < CHOLMOD_OK) throw std::runtime_error("SparseCholesky::update: CHOLMOD's update failed");
}

double SparseCholesky::pivot_ratio() const {
  return cholmod_rcond(c_->L, &c_->common);
}
double SparseCholesky::factor_nonzeros() const {
  return c_->common.lnz;
}
double SparseCholesky::factor_flops() const {
  return c_->common.fl;
}

}  // namespace latdem
