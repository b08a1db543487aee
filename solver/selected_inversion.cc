#include "solver/selected_inversion.h"

#include <glog/logging.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;
using Clock = std::chrono::steady_clock;

double SecondsSince(const Clock::time_point& start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename Ordering>
using Ldlt =
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering>;

bool Fails(SelectedInversionResult* result, const std::string& message) {
  result->success = false;
  result->message = message;
  result->diagonal.resize(0);
  return false;
}

// The Takahashi sweep on the factor P H Pᵀ = L D Lᵀ (see the header): fills
// `z_diag` with diag((P H Pᵀ)⁻¹). `l` is the strict lower triangle of L in
// compressed column form with ascending row indices in each column (how
// SimplicialLDLT stores it), `d` the pivots.
void TakahashiDiagonal(const Eigen::SparseMatrix<double>& l,
                       const Eigen::VectorXd& d, Eigen::VectorXd* z_diag) {
  const int n = static_cast<int>(l.cols());
  const int* lp = l.outerIndexPtr();
  const int* li = l.innerIndexPtr();
  const double* lx = l.valuePtr();
  // Z on the pattern of L: z_lower[p] is Z(li[p], column of p).
  std::vector<double> z_lower(static_cast<size_t>(l.nonZeros()), 0.0);
  z_diag->resize(n);
  std::vector<double> acc;

  for (int j = n - 1; j >= 0; --j) {
    const int begin = lp[j];
    const int count = lp[j + 1] - begin;
    acc.assign(count, 0.0);
    // acc[a] accumulates Σ_{k∈S_j} Z(i_a, k) L(k, j). Each stored Z(i, k)
    // with i > k, both in S_j, serves twice by symmetry: Z(i, k) L(k, j) for
    // row i and Z(k, i) L(i, j) for row k. The rows of S_j below k are a
    // subset of S_k (the fill theorem), so one merge pass along column k,
    // stopping at S_j's last row, finds them all.
    for (int b = 0; b < count; ++b) {
      const int k = li[begin + b];
      const double l_kj = lx[begin + b];
      double acc_k = (*z_diag)(k)*l_kj;
      int p = lp[k];
      const int p_end = lp[k + 1];
      for (int a = b + 1; a < count; ++a) {
        const int i = li[begin + a];
        while (p < p_end && li[p] < i) ++p;
        CHECK(p < p_end && li[p] == i) << "row " << i << " of column " << j
                                       << " of L is missing from column " << k;
        acc[a] += z_lower[p] * l_kj;
        acc_k += z_lower[p] * lx[begin + a];
        ++p;
      }
      acc[b] += acc_k;
    }
    double z_jj = 1.0 / d(j);
    for (int a = 0; a < count; ++a) {
      z_lower[begin + a] = -acc[a];
      z_jj += lx[begin + a] * acc[a];
    }
    (*z_diag)(j) = z_jj;
  }
}

template <typename Ordering>
bool FactorizeAndInvert(const Eigen::SparseMatrix<double>& h,
                        const SelectedInversionOptions& options,
                        SelectedInversionResult* result) {
  const int n = static_cast<int>(h.rows());
  const Clock::time_point start = Clock::now();
  Ldlt<Ordering> ldlt(h);
  result->factorization_seconds = SecondsSince(start);
  if (ldlt.info() != Eigen::Success && ldlt.info() != Eigen::NumericalIssue) {
    return Fails(result, "the sparse LDLT factorization of H failed");
  }
  // Row of H for a position of the permuted order (identity when natural).
  const auto& p_inv = ldlt.permutationPinv();
  auto row_of = [&](int j) {
    return p_inv.size() == 0 ? j : static_cast<int>(p_inv.indices()(j));
  };
  const Eigen::VectorXd d = ldlt.vectorD();
  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();
  result->factor_nonzeros = static_cast<int64_t>(l.nonZeros()) + n;
  // SimplicialLDLT stops only at an exact zero pivot (later pivots are then
  // unset) and accepts negative ones (it is an indefinite LDLT), so positive
  // definiteness is ours to check: every pivot finite and above the floor.
  int computed = n;
  if (ldlt.info() == Eigen::NumericalIssue) {
    computed = 0;
    while (computed < n && d(computed) != 0.0) ++computed;
    computed = std::min(computed + 1, n);
  }
  result->min_pivot = d.head(computed).minCoeff();
  result->max_pivot = d.head(computed).maxCoeff();
  // For SPD H, 0 < d_j ≤ H_jj (the pivot is H_jj less a positive Schur
  // complement term), so d_j / H_jj is the share of the pivot's own scale
  // that survived elimination; scaling H's rows and columns leaves it alone.
  const Eigen::VectorXd h_diagonal = h.diagonal();
  for (int j = 0; j < computed; ++j) {
    const double h_jj = h_diagonal(row_of(j));
    if (!std::isfinite(d(j)) || !(d(j) > 0.0) ||
        d(j) <= options.relative_pivot_tolerance * h_jj) {
      return Fails(result, "H is not positive definite: pivot " +
                               std::to_string(j) + " (row " +
                               std::to_string(row_of(j)) + " of H) is " +
                               Num(d(j)) + ", not above " +
                               Num(options.relative_pivot_tolerance) +
                               " x its diagonal entry " + Num(h_jj));
    }
  }
  if (computed < n) {
    return Fails(result, "the sparse LDLT factorization of H stopped early");
  }

  const Clock::time_point sweep = Clock::now();
  Eigen::VectorXd z_diag;
  TakahashiDiagonal(l, d, &z_diag);
  result->diagonal.resize(n);
  for (int j = 0; j < n; ++j) result->diagonal(row_of(j)) = z_diag(j);
  result->inversion_seconds = SecondsSince(sweep);
  result->success = true;
  result->message.clear();
  return true;
}

}  // namespace

bool SelectedInversionOptions::Check(std::string* error) const {
  if (!(relative_pivot_tolerance >= 0.0 && relative_pivot_tolerance < 1.0)) {
    return Fail(error,
                "relative_pivot_tolerance = " + Num(relative_pivot_tolerance) +
                    " must be in [0, 1)");
  }
  return true;
}

bool InverseDiagonal(const Eigen::SparseMatrix<double>& h,
                     const SelectedInversionOptions& options,
                     SelectedInversionResult* result) {
  CHECK(result != nullptr);
  std::string error;
  CHECK(options.Check(&error)) << error;
  *result = SelectedInversionResult();
  if (h.rows() != h.cols()) {
    return Fails(result, "H is " + std::to_string(h.rows()) + " x " +
                             std::to_string(h.cols()) + ", not square");
  }
  for (int col = 0; col < h.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(h, col); it; ++it) {
      if (!std::isfinite(it.value())) {
        return Fails(result, "H(" + std::to_string(it.row()) + ", " +
                                 std::to_string(it.col()) +
                                 ") = " + Num(it.value()) + " is not finite");
      }
    }
  }
  if (h.rows() == 0) {
    result->success = true;
    return true;
  }
  if (options.use_amd_ordering) {
    return FactorizeAndInvert<Eigen::AMDOrdering<int>>(h, options, result);
  }
  return FactorizeAndInvert<Eigen::NaturalOrdering<int>>(h, options, result);
}

}  // namespace fls3d
