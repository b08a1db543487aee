#include "solver/selected_inversion.h"

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace fls3d {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

// JᵀJ of an elevation-like problem on a rows x cols grid: a data residual
// per pixel (weight in [0.1, 1]) and a smoothness residual to the right and
// lower neighbours (and the two diagonals with `eight_neighbours`).
SparseMatrix GridNormalMatrix(int rows, int cols, bool eight_neighbours,
                              std::mt19937* rng) {
  std::uniform_real_distribution<double> data_weight(0.1, 1.0);
  std::uniform_real_distribution<double> smooth_weight(0.2, 2.0);
  std::vector<Triplet> j;
  int residual = 0;
  auto index = [cols](int r, int c) { return r * cols + c; };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      j.emplace_back(residual++, index(r, c), data_weight(*rng));
      std::vector<std::pair<int, int>> steps = {{0, 1}, {1, 0}};
      if (eight_neighbours) steps.insert(steps.end(), {{1, 1}, {1, -1}});
      for (const auto& [dr, dc] : steps) {
        const int r2 = r + dr, c2 = c + dc;
        if (r2 >= rows || c2 < 0 || c2 >= cols) continue;
        const double w = smooth_weight(*rng);
        j.emplace_back(residual, index(r, c), w);
        j.emplace_back(residual++, index(r2, c2), -w);
      }
    }
  }
  SparseMatrix jac(residual, rows * cols);
  jac.setFromTriplets(j.begin(), j.end());
  return SparseMatrix(jac.transpose() * jac);
}

// A symmetric matrix with a random pattern (about `per_row` off-diagonal
// entries per row), made positive definite by diagonal dominance plus a
// random positive margin.
SparseMatrix RandomSpdMatrix(int n, int per_row, std::mt19937* rng) {
  std::uniform_int_distribution<int> any(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_real_distribution<double> margin(0.05, 1.0);
  std::vector<Triplet> t;
  Eigen::VectorXd row_sum = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    for (int e = 0; e < per_row && n > 1; ++e) {
      const int k = any(*rng);
      if (k == i) continue;
      const double v = value(*rng);
      t.emplace_back(i, k, v);
      t.emplace_back(k, i, v);
      row_sum(i) += std::abs(v);
      row_sum(k) += std::abs(v);
    }
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, row_sum(i) + margin(*rng));
  SparseMatrix h(n, n);
  h.setFromTriplets(t.begin(), t.end());  // sums duplicates, stays symmetric
  return h;
}

// Largest |ours - dense| / |dense| over the diagonal.
double MaxRelativeError(const SparseMatrix& h, const Eigen::VectorXd& ours) {
  const Eigen::MatrixXd dense = Eigen::MatrixXd(h).inverse();
  double worst = 0.0;
  for (int i = 0; i < h.rows(); ++i) {
    worst = std::max(worst, std::abs(ours(i) - dense(i, i)) / dense(i, i));
  }
  return worst;
}

void ExpectMatchesDenseInverse(const SparseMatrix& h, const std::string& what) {
  for (bool amd : {true, false}) {
    SelectedInversionOptions options;
    options.use_amd_ordering = amd;
    SelectedInversionResult result;
    ASSERT_TRUE(InverseDiagonal(h, options, &result))
        << what << ": " << result.message;
    ASSERT_EQ(result.diagonal.size(), h.rows()) << what;
    EXPECT_LT(MaxRelativeError(h, result.diagonal), 1e-10)
        << what << (amd ? " (AMD)" : " (natural order)");
    EXPECT_GE(result.factor_nonzeros, h.rows()) << what;
    EXPECT_GT(result.min_pivot, 0.0) << what;
  }
}

TEST(SelectedInversionTest, MatchesDenseInverseOnGridStencils) {
  std::mt19937 rng(3);
  const std::vector<std::pair<int, int>> grids = {{1, 1}, {1, 2},   {2, 1},
                                                  {1, 9}, {3, 3},   {4, 7},
                                                  {9, 5}, {16, 12}, {20, 20}};
  for (const auto& [rows, cols] : grids) {
    for (bool eight : {false, true}) {
      ExpectMatchesDenseInverse(GridNormalMatrix(rows, cols, eight, &rng),
                                std::to_string(rows) + "x" +
                                    std::to_string(cols) +
                                    (eight ? " 8-neighbour" : " 4-neighbour"));
    }
  }
}

TEST(SelectedInversionTest, MatchesDenseInverseOnRandomPatterns) {
  std::mt19937 rng(11);
  for (int n : {1, 2, 5, 17, 60, 150, 400}) {
    for (int per_row : {1, 3, 8}) {
      ExpectMatchesDenseInverse(RandomSpdMatrix(n, per_row, &rng),
                                "random n = " + std::to_string(n) +
                                    ", per_row = " + std::to_string(per_row));
    }
  }
}

TEST(SelectedInversionTest, AmdOrderingReducesFillAndIsANonTrivialPermutation) {
  std::mt19937 rng(5);
  const SparseMatrix h = GridNormalMatrix(24, 24, true, &rng);
  SelectedInversionOptions amd, natural;
  natural.use_amd_ordering = false;
  SelectedInversionResult with_amd, without;
  ASSERT_TRUE(InverseDiagonal(h, amd, &with_amd));
  ASSERT_TRUE(InverseDiagonal(h, natural, &without));
  EXPECT_LT(with_amd.factor_nonzeros, without.factor_nonzeros);
  EXPECT_LT((with_amd.diagonal - without.diagonal).cwiseAbs().maxCoeff() /
                without.diagonal.maxCoeff(),
            1e-11);
}

TEST(SelectedInversionTest, ReadsOnlyTheLowerTriangle) {
  std::mt19937 rng(7);
  const SparseMatrix h = GridNormalMatrix(6, 5, true, &rng);
  const SparseMatrix lower = h.triangularView<Eigen::Lower>();
  SelectedInversionResult full, low;
  ASSERT_TRUE(InverseDiagonal(h, SelectedInversionOptions(), &full));
  ASSERT_TRUE(InverseDiagonal(lower, SelectedInversionOptions(), &low));
  EXPECT_EQ(full.diagonal, low.diagonal);
}

// Pixels with very different information (a strong data term here, almost
// none there) scale H's rows and columns by orders of magnitude; the pivot
// check is relative to each pivot's own diagonal entry, so that is fine.
TEST(SelectedInversionTest, AcceptsBadlyScaledPositiveDefiniteMatrices) {
  std::mt19937 rng(13);
  const SparseMatrix h = GridNormalMatrix(8, 6, true, &rng);
  Eigen::VectorXd scale(h.rows());
  for (int i = 0; i < h.rows(); ++i) scale(i) = std::pow(10.0, (i % 17) - 8);
  const SparseMatrix scaled = scale.asDiagonal() * h * scale.asDiagonal();
  SelectedInversionResult result;
  ASSERT_TRUE(InverseDiagonal(scaled, SelectedInversionOptions(), &result))
      << result.message;
  // (S H S)⁻¹ = S⁻¹ H⁻¹ S⁻¹.
  const Eigen::MatrixXd inverse = Eigen::MatrixXd(h).inverse();
  for (int i = 0; i < h.rows(); ++i) {
    const double expected = inverse(i, i) / (scale(i) * scale(i));
    EXPECT_NEAR(result.diagonal(i), expected, 1e-10 * expected) << i;
  }
}

TEST(SelectedInversionTest, RejectsMatricesThatAreNotPositiveDefinite) {
  std::mt19937 rng(9);
  SparseMatrix h = GridNormalMatrix(5, 5, false, &rng);
  SelectedInversionResult result;

  SparseMatrix indefinite = h;
  indefinite.coeffRef(12, 12) = -1.0;
  EXPECT_FALSE(
      InverseDiagonal(indefinite, SelectedInversionOptions(), &result));
  EXPECT_NE(result.message.find("not positive definite"), std::string::npos)
      << result.message;
  EXPECT_EQ(result.diagonal.size(), 0);

  // A Laplacian without the data term is singular (constant null space):
  // its last pivot is round-off, caught by the relative floor.
  std::vector<Triplet> t;
  for (int i = 0; i + 1 < 6; ++i) {
    t.emplace_back(i, i, 1.0);
    t.emplace_back(i + 1, i + 1, 1.0);
    t.emplace_back(i + 1, i, -1.0);
    t.emplace_back(i, i + 1, -1.0);
  }
  SparseMatrix laplacian(6, 6);
  laplacian.setFromTriplets(t.begin(), t.end());
  EXPECT_FALSE(InverseDiagonal(laplacian, SelectedInversionOptions(), &result));
  EXPECT_NE(result.message.find("not positive definite"), std::string::npos);

  // An exact zero pivot (an empty row and column).
  SparseMatrix empty_row = h;
  empty_row.prune(
      [](int row, int col, double) { return row != 3 && col != 3; });
  EXPECT_FALSE(InverseDiagonal(empty_row, SelectedInversionOptions(), &result));
  EXPECT_NE(result.message.find("row 3 of H"), std::string::npos)
      << result.message;

  SparseMatrix with_nan = h;
  with_nan.coeffRef(4, 4) = std::nan("");
  EXPECT_FALSE(InverseDiagonal(with_nan, SelectedInversionOptions(), &result));
  EXPECT_NE(result.message.find("H(4, 4)"), std::string::npos)
      << result.message;

  EXPECT_FALSE(
      InverseDiagonal(SparseMatrix(3, 4), SelectedInversionOptions(), &result));
  EXPECT_NE(result.message.find("not square"), std::string::npos);
}

TEST(SelectedInversionTest, OptionsCheckNamesTheField) {
  SelectedInversionOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.relative_pivot_tolerance = 1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("relative_pivot_tolerance"), std::string::npos);
  options.relative_pivot_tolerance = std::nan("");
  EXPECT_FALSE(options.Check(&error));
}

// r = w (x - b): a pixel's data residual.
struct DataResidual {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    // Mildly nonlinear so that J depends on where it is evaluated.
    r[0] = T(weight) * (x[0] + T(0.2) * x[0] * x[0] - T(target));
    return true;
  }
  double weight, target;
};

// r = w (x_a - x_b): smoothness between neighbours.
struct SmoothResidual {
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = T(weight) * (a[0] - b[0]);
    return true;
  }
  double weight;
};

// The diagonal of (JᵀJ)⁻¹ is what ceres::Covariance computes for the 1-D
// parameter blocks of a least-squares problem.
TEST(SelectedInversionTest, MatchesCeresCovarianceOnAGridProblem) {
  constexpr int kRows = 12, kCols = 8, kN = kRows * kCols;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> weight(0.3, 1.5);
  std::uniform_real_distribution<double> value(-0.5, 0.5);
  std::vector<double> x(kN);
  for (double& v : x) v = value(rng);
  ceres::Problem problem;
  for (int i = 0; i < kN; ++i) problem.AddParameterBlock(&x[i], 1);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      const int i = r * kCols + c;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<DataResidual, 1, 1>(
              new DataResidual{weight(rng), value(rng)}),
          nullptr, &x[i]);
      if (c + 1 < kCols) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<SmoothResidual, 1, 1, 1>(
                new SmoothResidual{weight(rng)}),
            nullptr, &x[i], &x[i + 1]);
      }
      if (r + 1 < kRows) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<SmoothResidual, 1, 1, 1>(
                new SmoothResidual{weight(rng)}),
            nullptr, &x[i], &x[i + kCols]);
      }
    }
  }

  ceres::CRSMatrix crs;
  double cost = 0.0;
  ASSERT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost,
                               nullptr, nullptr, &crs));
  ASSERT_EQ(crs.num_cols, kN);
  std::vector<Triplet> t;
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int p = crs.rows[row]; p < crs.rows[row + 1]; ++p) {
      t.emplace_back(row, crs.cols[p], crs.values[p]);
    }
  }
  SparseMatrix jacobian(crs.num_rows, crs.num_cols);
  jacobian.setFromTriplets(t.begin(), t.end());
  const SparseMatrix h = SparseMatrix(jacobian.transpose() * jacobian);
  SelectedInversionResult ours;
  ASSERT_TRUE(InverseDiagonal(h, SelectedInversionOptions(), &ours))
      << ours.message;

  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < kN; ++i) blocks.emplace_back(&x[i], &x[i]);
  for (auto algorithm : {ceres::SPARSE_QR, ceres::DENSE_SVD}) {
    ceres::Covariance::Options options;
    options.algorithm_type = algorithm;
    ceres::Covariance covariance(options);
    ASSERT_TRUE(covariance.Compute(blocks, &problem))
        << ceres::CovarianceAlgorithmTypeToString(algorithm);
    for (int i = 0; i < kN; ++i) {
      double variance = 0.0;
      ASSERT_TRUE(covariance.GetCovarianceBlock(&x[i], &x[i], &variance));
      EXPECT_NEAR(ours.diagonal(i), variance, 1e-10 * variance)
          << "parameter " << i << ", "
          << ceres::CovarianceAlgorithmTypeToString(algorithm);
    }
  }
}

}  // namespace
}  // namespace fls3d
