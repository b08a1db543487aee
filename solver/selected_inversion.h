// Selected inversion: the diagonal of H⁻¹ for a sparse symmetric positive
// definite H (the Gauss-Newton JᵀJ of an elevation problem), i.e. the
// posterior marginal variances, without ever forming the dense inverse.
//
// Method. A fill-reducing ordering P (AMD) and a sparse LDLᵀ factorization
//     P H Pᵀ = L D Lᵀ   (L unit lower triangular, D diagonal)
// are computed with Eigen's SimplicialLDLT. Z = (P H Pᵀ)⁻¹ = L⁻ᵀ D⁻¹ L⁻¹
// then satisfies Z = D⁻¹ L⁻¹ + (I − Lᵀ) Z, which read column by column from
// the last to the first gives the Takahashi recurrences (Takahashi, Fagan
// and Chen 1973; Erisman and Tinney 1975): with S_j the row pattern of the
// strict lower column j of L,
//     Z_ij = −Σ_{k∈S_j} Z_ik L_kj            for i ∈ S_j,
//     Z_jj = 1/d_j − Σ_{k∈S_j} L_kj Z_kj.
// Every Z_ik they read has i, k ∈ S_j, and such (i, k) lie in the pattern of
// L (the fill theorem: the column pattern of a factor is closed under the
// elimination tree), so Z is only ever needed, and stored, on L's pattern.
// The cost is Σ_j Σ_{k∈S_j} |S_k|, of the order of the factorization itself.
//
// Only Eigen is used (solver/ depends on Eigen and Ceres only): its
// simplicial factor is fast enough at our sizes that CHOLMOD's supernodal
// one is not needed (figures in docs/solver_defaults.md, "Selected
// inversion").
#ifndef FLS3D_SOLVER_SELECTED_INVERSION_H_
#define FLS3D_SOLVER_SELECTED_INVERSION_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <string>

namespace fls3d {

struct SelectedInversionOptions {
  // Fill-reducing ordering: true = approximate minimum degree (AMD), false =
  // the natural order (kept for tests and for measuring AMD's value).
  bool use_amd_ordering = true;
  // A pivot d_j ≤ 0, non-finite, or ≤ relative_pivot_tolerance × H_jj (its
  // diagonal entry before elimination; 0 < d_j ≤ H_jj when H is SPD) is
  // rejected: H is then not numerically positive definite, and with fewer
  // than ~4 significant digits left in d_j the variance would be noise.
  // In [0, 1). The test is invariant to scaling H's rows and columns.
  double relative_pivot_tolerance = 1e-12;

  // False, with a message naming the field, when a field is out of range.
  bool Check(std::string* error) const;
};

struct SelectedInversionResult {
  // True when H was factorized with all pivots accepted; otherwise `message`
  // says why (not square, non-finite entry, non-positive or tiny pivot with
  // its index in H's ordering) and `diagonal` is empty.
  bool success = false;
  std::string message;
  // diag(H⁻¹), in H's own (unpermuted) ordering; size n on success.
  Eigen::VectorXd diagonal;
  // Nonzeros of the factor: strict lower L plus the n entries of D.
  int64_t factor_nonzeros = 0;
  // The smallest and largest pivot d_j.
  double min_pivot = 0.0;
  double max_pivot = 0.0;
  double factorization_seconds = 0.0;  // ordering + symbolic + numeric
  double inversion_seconds = 0.0;      // the Takahashi sweep
};

// The diagonal of H⁻¹ for a symmetric positive definite H. Only the lower
// triangle of H is read (Eigen's convention: storing both triangles or only
// the lower one gives the same result). Returns result->success; on failure
// the message is a one-line, user-facing reason. Options must pass Check()
// (CHECK-fails otherwise).
bool InverseDiagonal(const Eigen::SparseMatrix<double>& h,
                     const SelectedInversionOptions& options,
                     SelectedInversionResult* result);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SELECTED_INVERSION_H_
