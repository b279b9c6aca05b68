#include "walkrun/core/sparse_solve.h"

#include <klu.h>
#include <umfpack.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "walkrun/core/check.h"

namespace walkrun {

const char* to_string(SparseSolver s) { return s == SparseSolver::klu ? "klu" : "umfpack"; }

namespace {

using Csc = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

SparseSolution solve_klu(const Csc& a, const Eigen::MatrixXd& b) {
  const int n = static_cast<int>(a.rows());
  klu_common common;
  klu_defaults(&common);
  // The const_casts: KLU's C interface takes non-const pointers but does not modify Ap, Ai, Ax.
  int* ap = const_cast<int*>(a.outerIndexPtr());
  int* ai = const_cast<int*>(a.innerIndexPtr());
  double* ax = const_cast<double*>(a.valuePtr());
  klu_symbolic* symbolic = klu_analyze(n, ap, ai, &common);
  if (symbolic == nullptr) throw std::runtime_error("klu_analyze failed with status " + std::to_string(common.status));
  klu_numeric* numeric = klu_factor(ap, ai, ax, symbolic, &common);
  if (numeric == nullptr || common.status != KLU_OK) {
    if (numeric != nullptr) klu_free_numeric(&numeric, &common);
    klu_free_symbolic(&symbolic, &common);
    throw std::runtime_error("klu_factor: singular global system (status " + std::to_string(common.status) + ")");
  }
  SparseSolution out;
  out.solver = SparseSolver::klu;
  out.matrix_nonzeros = a.nonZeros();
  out.factor_nonzeros = numeric->lnz + numeric->unz + numeric->nzoff;
  klu_rcond(symbolic, numeric, &common);
  out.rcond = common.rcond;
  klu_condest(ap, ax, symbolic, numeric, &common);
  out.condest = common.condest;
  out.x = b;
  int ok = klu_solve(symbolic, numeric, n, static_cast<int>(b.cols()), out.x.data(), &common);
  // One step of iterative refinement, x ← x + A⁻¹(b − Ax), with the same factors (UMFPACK does this
  // itself, UMFPACK_IRSTEP): it brings the componentwise backward error to O(ε) (Skeel 1980), so the plan's
  // waypoints satisfy their closed-form relations to rounding rather than to cond(A)·ε.
  if (ok == 1) {
    Eigen::MatrixXd r = b - a * out.x;
    ok = klu_solve(symbolic, numeric, n, static_cast<int>(b.cols()), r.data(), &common);
    out.x += r;
  }
  klu_free_numeric(&numeric, &common);
  klu_free_symbolic(&symbolic, &common);
  if (ok != 1) throw std::runtime_error("klu_solve failed with status " + std::to_string(common.status));
  return out;
}

SparseSolution solve_umfpack(const Csc& a, const Eigen::MatrixXd& b) {
  const int n = static_cast<int>(a.rows());
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_di_defaults(control);
  void* symbolic = nullptr;
  void* numeric = nullptr;
  int status = umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), &symbolic, control, info);
  if (status != UMFPACK_OK) throw std::runtime_error("umfpack_di_symbolic failed with status " + std::to_string(status));
  status = umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic, &numeric, control, info);
  umfpack_di_free_symbolic(&symbolic);
  if (status != UMFPACK_OK) {
    if (numeric != nullptr) umfpack_di_free_numeric(&numeric);
    throw std::runtime_error("umfpack_di_numeric: singular global system (status " + std::to_string(status) + ")");
  }
  SparseSolution out;
  out.solver = SparseSolver::umfpack;
  out.matrix_nonzeros = a.nonZeros();
  out.factor_nonzeros = static_cast<Eigen::Index>(info[UMFPACK_LNZ] + info[UMFPACK_UNZ]);
  out.rcond = info[UMFPACK_RCOND];
  out.x.resize(b.rows(), b.cols());
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    status = umfpack_di_solve(UMFPACK_A, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), out.x.col(c).data(),
                              b.col(c).data(), numeric, control, info);
    if (status != UMFPACK_OK) {
      umfpack_di_free_numeric(&numeric);
      throw std::runtime_error("umfpack_di_solve failed with status " + std::to_string(status));
    }
  }
  umfpack_di_free_numeric(&numeric);
  return out;
}

}  // namespace

SparseSolution solve_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& b, SparseSolver solver) {
  if (a.rows() != a.cols() || a.rows() == 0)
    throw std::invalid_argument("solve_sparse: expected a non-empty square matrix, got " + std::to_string(a.rows()) +
                                "×" + std::to_string(a.cols()));
  if (b.rows() != a.rows())
    throw std::invalid_argument("solve_sparse: expected " + std::to_string(a.rows()) + " right-hand-side rows, got " +
                                std::to_string(b.rows()));
  Csc csc = a;
  csc.makeCompressed();
  SparseSolution out = solver == SparseSolver::klu ? solve_klu(csc, b) : solve_umfpack(csc, b);
  WALKRUN_CHECK(out.x.allFinite(), "the sparse solution must be finite");
  return out;
}

}  // namespace walkrun
