#include "latdem/dem/sparse_cholesky.hpp"

#include <cholmod.h>
#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "latdem/dem/supernodal_kernels.hpp"

namespace latdem {

struct SparseCholesky::Cholmod {
  cholmod_common common{};
  cholmod_factor* L = nullptr;
  std::vector<int> position;         ///< position[i]: where row i of A is in P A P^T
  cholmod_dense* forward = nullptr;  ///< y = L^-1 P b, kept through the updates
  cholmod_dense* delta = nullptr;    ///< the change of P b an update takes in (zero between them)

  Cholmod() {
    cholmod_start(&common);
    common.print = 0;  // its errors come back as exceptions, not lines on stderr
  }
  ~Cholmod() {
    if (forward != nullptr) cholmod_free_dense(&forward, &common);
    if (delta != nullptr) cholmod_free_dense(&delta, &common);
    if (L != nullptr) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
};

namespace {

/// CHOLMOD's supernodal factorisation opens a team of threads for its
/// scatter loops supernode by supernode (num_threads(4) in the library, not
/// latdem's --threads): each loop is too short to pay for the wake-up, and a
/// 1e6-particle solve made 3.8e5 futex waits for nothing. While one of
/// these lives, CHOLMOD's parallel regions on this thread run on it alone
/// (max-active-levels 0). Its loops write disjoint entries: the bits do not
/// depend on it.
class SerialOpenMp {
 public:
  SerialOpenMp() : levels_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMp() { omp_set_max_active_levels(levels_); }
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int levels_;
};

/// Rows from which CHOLMOD's analysis goes straight to METIS's nested
/// dissection. Below, it tries AMD first and METIS only where AMD's fill is
/// large, keeping the better. On 2D lattices METIS's order won every time it
/// was tried, from 3e5 particles up, by more as they grow (at 1e6 particles:
/// 1.66e8 nonzeros of L and 1.0e11 flops, against AMD's 2.27e8 and 2.6e11),
/// and AMD's try costs 1.6 s there for nothing. The same order, so the
/// same bits, wherever METIS would have won.
constexpr std::size_t kMetisAloneFromRows = 1'000'000;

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

/// b as CHOLMOD's one-column dense matrix, without a copy.
cholmod_dense column_view(const Eigen::VectorXd& b) {
  cholmod_dense B{};
  B.nrow = B.nzmax = B.d = static_cast<std::size_t>(b.size());
  B.ncol = 1;
  B.x = const_cast<double*>(b.data());
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  return B;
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
  // The factorisation's dense kernels are latdem's: the reference BLAS's bits, faster.
  if (!supernodal_kernels_linked()) throw std::logic_error("SparseCholesky: the supernodal kernels are missing");
  // CHOLMOD's default choice: AMD, and nested dissection (METIS) where
  // AMD's fill is large, as on a 2D lattice past 1e4 particles; supernodal
  // where the flops per entry of L pay for dense kernels.
  if (view.nrow >= kMetisAloneFromRows) {
    cm.nmethods = 1;
    cm.method[0].ordering = CHOLMOD_METIS;
  }
  const SerialOpenMp serial;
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
  cholmod_dense B = column_view(b);
  const SerialOpenMp serial;
  cholmod_dense* X = cholmod_solve(CHOLMOD_A, c_->L, &B, &c_->common);
  if (X == nullptr) throw std::runtime_error("SparseCholesky::solve: CHOLMOD's solve failed (out of memory?)");
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(X->x), b.size());
  cholmod_free_dense(&X, &c_->common);
  return x;
}

void SparseCholesky::update(std::span<const Eigen::Index> rows, const Eigen::MatrixXd& C_local, bool add,
                            std::span<const double> delta_b) {
  if (static_cast<Eigen::Index>(rows.size()) != C_local.rows() || (!delta_b.empty() && delta_b.size() != rows.size()))
    throw std::invalid_argument("SparseCholesky::update: one row index a row of C (and of delta_b)");
  const auto k = static_cast<std::size_t>(C_local.cols());
  const bool changes_b = std::any_of(delta_b.begin(), delta_b.end(), [](double d) { return d != 0.0; });
  if (changes_b && c_->forward == nullptr)
    throw std::logic_error("SparseCholesky::update: a change of b without a kept solution");
  if (changes_b && k == 0) throw std::logic_error("SparseCholesky::update: a change of b needs an update to carry it");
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
  const SerialOpenMp serial;
  int ok = 0;
  if (c_->forward != nullptr) {
    auto* d = static_cast<double*>(c_->delta->x);
    for (std::size_t r = 0; r < delta_b.size(); ++r) d[c_->position[static_cast<std::size_t>(rows[r])]] = delta_b[r];
    ok = cholmod_updown_solve(add ? 1 : 0, C, c_->L, c_->forward, c_->delta, &cm);  // zeroes delta again
  } else {
    ok = cholmod_updown(add ? 1 : 0, C, c_->L, &cm);
  }
  cholmod_free_sparse(&C, &cm);
  if (ok == 0 || cm.status < CHOLMOD_OK) throw std::runtime_error("SparseCholesky::update: CHOLMOD's update failed");
}

void SparseCholesky::keep_solution_of(const Eigen::VectorXd& b) {
  if (b.size() != size()) throw std::invalid_argument("SparseCholesky::keep_solution_of: b has the wrong size");
  const SerialOpenMp serial;
  cholmod_common& cm = c_->common;
  // The form CHOLMOD updates: simplicial L D L^T, L unit lower triangular.
  if (c_->L->is_super || c_->L->is_ll)
    if (cholmod_change_factor(CHOLMOD_REAL, 0, 0, 0, 0, c_->L, &cm) == 0)
      throw std::runtime_error("SparseCholesky: CHOLMOD could not change the factor (out of memory?)");
  cholmod_dense B = column_view(b);
  cholmod_dense* Pb = cholmod_solve(CHOLMOD_P, c_->L, &B, &cm);
  cholmod_dense* y = Pb == nullptr ? nullptr : cholmod_solve(CHOLMOD_L, c_->L, Pb, &cm);
  if (Pb != nullptr) cholmod_free_dense(&Pb, &cm);
  if (y == nullptr) throw std::runtime_error("SparseCholesky: CHOLMOD's solve failed (out of memory?)");
  if (c_->forward != nullptr) cholmod_free_dense(&c_->forward, &cm);
  c_->forward = y;
  if (c_->delta == nullptr) c_->delta = cholmod_zeros(c_->L->n, 1, CHOLMOD_REAL, &cm);
  if (c_->delta == nullptr) throw std::runtime_error("SparseCholesky: out of memory");
}

bool SparseCholesky::keeps_solution() const {
  return c_->forward != nullptr;
}

Eigen::VectorXd SparseCholesky::solve_kept() const {
  if (c_->forward == nullptr) throw std::logic_error("SparseCholesky::solve_kept: no kept solution");
  const SerialOpenMp serial;
  cholmod_common& cm = c_->common;
  cholmod_dense* z = cholmod_solve(CHOLMOD_DLt, c_->L, c_->forward, &cm);
  cholmod_dense* x = z == nullptr ? nullptr : cholmod_solve(CHOLMOD_Pt, c_->L, z, &cm);
  if (z != nullptr) cholmod_free_dense(&z, &cm);
  if (x == nullptr) throw std::runtime_error("SparseCholesky::solve_kept: CHOLMOD's solve failed (out of memory?)");
  Eigen::VectorXd out = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), size());
  cholmod_free_dense(&x, &cm);
  return out;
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
