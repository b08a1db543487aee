#include "solver/elevation_objective.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support/test_scene.h"

namespace fls3d {
namespace {

// A noisy 20x10 plane seen with a 6° roll, every mask pixel with a finite
// truth an unknown, started off the truth.
struct Scene {
  Scene() : sonar(test_util::SonarOfSize(20, 10)) {
    test_util::MakePlaneTriplet(sonar, test_util::Roll(6.0), &data, &truth);
    test_util::AddGaussianNoise(0.02, 5, &data);
    test_util::UnknownsAtTruth(data, truth, &index, &start);
    for (size_t v = 0; v < start.size(); ++v)
      start[v] += 0.01 * std::cos(0.7 * v);
  }
  SonarModel sonar;
  ElevationProblemData data;
  Image truth;
  UnknownIndex index;
  std::vector<double> start;
};

// A term's residuals and Jacobian columns at the objective's elevations.
std::vector<double> Evaluate(const ElevationObjective::Term& term) {
  const int m = term.cost->num_residuals();
  std::vector<double> values(static_cast<size_t>(m) *
                             (1 + term.num_parameters));
  std::vector<double*> jacobians(term.num_parameters);
  for (int i = 0; i < term.num_parameters; ++i) {
    jacobians[i] = values.data() + static_cast<size_t>(m) * (1 + i);
  }
  EXPECT_TRUE(
      term.cost->Evaluate(term.parameters, values.data(), jacobians.data()));
  return values;
}

// An objective without a Ceres problem holds the problem's blocks as
// terms: the same count and order, residuals, Jacobians and losses, each
// on the same unknowns of its own elevations.
void ExpectSameTerms(const ElevationSolverOptions& options) {
  Scene scene;
  ElevationObjective with_problem(options, scene.data, scene.index,
                                  scene.start);
  ElevationObjective terms_only(options, scene.data, scene.index, scene.start,
                                {}, ElevationObjective::Holding::kTermsOnly);
  ASSERT_EQ(with_problem.holding(), ElevationObjective::Holding::kCeresProblem);
  ASSERT_EQ(terms_only.holding(), ElevationObjective::Holding::kTermsOnly);
  with_problem.cache().Update();
  terms_only.cache().Update();
  const ceres::Problem& problem = with_problem.problem();
  ASSERT_FALSE(with_problem.data_blocks().empty());
  ASSERT_FALSE(with_problem.smoothness_blocks().empty());
  ASSERT_EQ(terms_only.num_data_terms(),
            static_cast<int>(with_problem.data_blocks().size()));
  ASSERT_EQ(terms_only.num_smoothness_terms(),
            static_cast<int>(with_problem.smoothness_blocks().size()));
  EXPECT_TRUE(terms_only.data_blocks().empty());
  EXPECT_TRUE(terms_only.smoothness_blocks().empty());
  EXPECT_EQ(terms_only.data_row_observed(), with_problem.data_row_observed());
  auto check = [&](const ElevationObjective::Term& term,
                   ceres::ResidualBlockId block) {
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(block, &blocks);
    ASSERT_EQ(term.num_parameters, static_cast<int>(blocks.size()));
    for (int i = 0; i < term.num_parameters; ++i) {
      EXPECT_EQ(term.parameters[i] - terms_only.phi().data(),
                blocks[i] - with_problem.phi().data());
    }
    const ElevationObjective::Term as_built = {
        problem.GetCostFunctionForResidualBlock(block),
        problem.GetLossFunctionForResidualBlock(block), blocks.data(),
        static_cast<int>(blocks.size())};
    ASSERT_EQ(term.loss == nullptr, as_built.loss == nullptr);
    if (term.loss != nullptr) {
      double rho[3], rho_built[3];
      term.loss->Evaluate(0.3, rho);
      as_built.loss->Evaluate(0.3, rho_built);
      EXPECT_EQ(std::vector<double>(rho, rho + 3),
                std::vector<double>(rho_built, rho_built + 3));
    }
    EXPECT_EQ(Evaluate(term), Evaluate(as_built));
  };
  for (int t = 0; t < terms_only.num_data_terms(); ++t) {
    check(terms_only.data_term(t), with_problem.data_blocks()[t]);
  }
  for (int t = 0; t < terms_only.num_smoothness_terms(); ++t) {
    check(terms_only.smoothness_term(t), with_problem.smoothness_blocks()[t]);
  }
}

TEST(ElevationObjectiveTest, TermsOnlyHoldsTheProblemsPerPixelBlocks) {
  ElevationSolverOptions options;
  ExpectSameTerms(options);
  options.reweighted_steps = false;
  ExpectSameTerms(options);
}

TEST(ElevationObjectiveTest, TermsOnlyHoldsTheProblemsPerTermBlocks) {
  ElevationSolverOptions options;
  options.ssim_constant_elevation_window = false;  // 9-parameter SSIM blocks
  ExpectSameTerms(options);
  options.use_warp_cache = false;  // the plain autodiff functors
  ExpectSameTerms(options);
}

TEST(ElevationObjectiveDeathTest, TermsOnlyHasNoProblem) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Scene scene;
  ElevationObjective terms_only(ElevationSolverOptions(), scene.data,
                                scene.index, scene.start, {},
                                ElevationObjective::Holding::kTermsOnly);
  EXPECT_DEATH(terms_only.problem(), "has no problem");
}

}  // namespace
}  // namespace fls3d
