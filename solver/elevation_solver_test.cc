#include "solver/elevation_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support/test_scene.h"

namespace fls3d {
namespace {

using test_util::Mae;
using test_util::Roll;
using test_util::SmallSonar;

TEST(ElevationSolverTest, RecoversAPlaneFromARollTriplet) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  ASSERT_TRUE(SolveElevation(ElevationSolverOptions(), data, &solution,
                             &summary, &error))
      << error;
  EXPECT_TRUE(summary.usable);
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  int count = 0;
  const double mae = Mae(solution.elevation_rad, truth, &count);
  EXPECT_GT(count, 0.9 * solution.num_mask_pixels);
  // Measured 0.0028 rad (128x32, ±8° roll, noise-free plane): a tenth of a
  // degree on 0.94° beams.
  EXPECT_LT(mae, 0.004) << summary.BriefReport();
  // Bounds hold.
  for (float v : solution.elevation_rad.values()) {
    if (std::isfinite(v)) {
      ASSERT_LE(std::abs(v), sonar.max_elevation_rad() + 1e-7);
    }
  }
}

TEST(ElevationSolverTest, EachStageImprovesOnTheOneBefore) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  auto solve = [&](bool sweep, bool refine) {
    ElevationSolverOptions options;
    options.use_ssim = false;  // the L1 + smoothness problem, 8x faster
    options.use_sweep = sweep;
    options.use_refinement = refine;
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    EXPECT_TRUE(SolveElevation(options, data, &solution, &summary, &error));
    int count;
    return Mae(solution.elevation_rad, truth, &count);
  };
  const double flat = solve(false, false);  // φ = 0 everywhere
  const double swept = solve(true, false);
  const double refined = solve(true, true);
  EXPECT_LT(swept, 0.5 * flat);
  EXPECT_LT(refined, swept);
}

TEST(ElevationSolverTest, NonOverlappingSourcesFailWithAClearMessage) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  // Turn both sources 90° away: nothing of the target is in their fans.
  for (ElevationSource& s : data.sources) {
    s.source_from_target = RigidFromRotationVector(
        Eigen::Vector3d(0, 0, DegToRad(90.0)), Eigen::Vector3d::Zero());
  }
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  EXPECT_FALSE(SolveElevation(ElevationSolverOptions(), data, &solution,
                              &summary, &error));
  EXPECT_NE(error.find("do not overlap"), std::string::npos) << error;
}

TEST(ElevationSolverTest, BadOptionsAndDataNameTheField) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  ElevationSolverOptions options;
  options.beta = 1.5;
  EXPECT_FALSE(SolveElevation(options, data, &solution, &summary, &error));
  EXPECT_NE(error.find("beta"), std::string::npos) << error;
  options = ElevationSolverOptions();
  options.sweep.num_hypotheses = 1;
  EXPECT_FALSE(SolveElevation(options, data, &solution, &summary, &error));
  EXPECT_NE(error.find("sweep.num_hypotheses"), std::string::npos) << error;
  for (int rounds : {0, 9}) {
    options = ElevationSolverOptions();
    options.finer_level_rounds = rounds;
    EXPECT_FALSE(SolveElevation(options, data, &solution, &summary, &error));
    EXPECT_NE(error.find("finer_level_rounds = " + std::to_string(rounds)),
              std::string::npos)
        << error;
  }
  options = ElevationSolverOptions();
  EXPECT_FALSE(
      LinearSolverFromString("dense_qr", &options.linear_solver, &error));
  EXPECT_NE(error.find("linear_solver"), std::string::npos) << error;
  EXPECT_NE(error.find("'dense_qr'"), std::string::npos) << error;
  options.linear_solver = static_cast<LinearSolver>(7);
  EXPECT_FALSE(SolveElevation(options, data, &solution, &summary, &error));
  EXPECT_NE(error.find("linear_solver"), std::string::npos) << error;
  data.sources[1].image = Image(3, 3);
  EXPECT_FALSE(SolveElevation(ElevationSolverOptions(), data, &solution,
                              &summary, &error));
  EXPECT_NE(error.find("source 1"), std::string::npos) << error;
}

// The per-pixel blocks (robust L1 folded into the residuals) and the
// per-term blocks (Ceres loss functions) are two forms of one cost: equal at
// the same start, and both refine to the truth.
TEST(ElevationSolverTest, PerPixelAndPerTermBlocksHaveTheSameCost) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  SolveSummary summaries[2];
  for (int per_term = 0; per_term < 2; ++per_term) {
    ElevationSolverOptions options;
    options.use_ssim = false;  // the 9-parameter windows differ by design
    options.pyramid_levels = 1;
    options.use_warp_cache = per_term == 0;
    options.photometric_model = false;  // needs the cache
    ElevationSolution solution;
    std::string error;
    ASSERT_TRUE(
        SolveElevation(options, data, &solution, &summaries[per_term], &error));
    int count;
    EXPECT_LT(Mae(solution.elevation_rad, truth, &count), 0.004) << per_term;
  }
  EXPECT_NEAR(summaries[0].initial_cost, summaries[1].initial_cost,
              1e-9 * summaries[1].initial_cost);
  // Three blocks per pixel (the data and two edges) instead of four (a
  // photometric block per source and two edges; no SSIM here).
  EXPECT_LT(summaries[0].num_residual_blocks,
            0.8 * summaries[1].num_residual_blocks);
  EXPECT_NEAR(summaries[0].smoothness_cost + summaries[0].photometric_cost,
              summaries[0].final_cost, 1e-9 * summaries[0].final_cost);
}

TEST(ElevationSolverTest, EveryLinearSolverReachesTheSameSolution) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  for (const char* linear_solver :
       {"cgnr", "eigen_sparse_normal_cholesky", "sparse_normal_cholesky"}) {
    ElevationSolverOptions options;
    std::string error;
    ASSERT_TRUE(
        LinearSolverFromString(linear_solver, &options.linear_solver, &error))
        << error;
    EXPECT_STREQ(ToString(options.linear_solver), linear_solver);
    options.use_ssim = false;
    ElevationSolution solution;
    SolveSummary summary;
    ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &error));
    int count;
    EXPECT_LT(Mae(solution.elevation_rad, truth, &count), 0.004)
        << linear_solver;
  }
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// Sources 25% brighter than the target (as after a heave): the affine
// compensation recovers the accuracy that brightness constancy gave.
TEST(ElevationSolverTest, CompensationUndoesABrightnessChange) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  for (ElevationSource& s : data.sources) {
    for (size_t p = 0; p < s.image.size(); ++p) {
      s.image.data()[p] = 1.25f * s.image.data()[p];
    }
  }
  auto solve = [&](bool compensation) {
    ElevationSolverOptions options;
    options.use_ssim = false;
    options.photometric_compensation = compensation;
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    EXPECT_TRUE(SolveElevation(options, data, &solution, &summary, &error))
        << error;
    int count;
    return Mae(solution.elevation_rad, truth, &count);
  };
  const double plain = solve(false);
  const double compensated = solve(true);
  EXPECT_LT(compensated, 0.7 * plain) << plain << " " << compensated;
  // Measured 0.0051 (0.0029 without the brightness change): the sweep that
  // starts the refinement is not yet brightness-invariant.
  EXPECT_LT(compensated, 0.006) << plain;
}

// A smooth brightness change of one source (a gain ramp in range and
// azimuth, as a beam pattern seen from another elevation gives): the
// default photometric model removes most of the error it causes, and costs
// nothing where brightness is constant.
TEST(ElevationSolverTest, PhotometricModelUndoesASmoothBrightnessChange) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  const ElevationProblemData constant = data;
  Image& image = data.sources[0].image;
  for (int i = 0; i < image.rows(); ++i) {
    for (int j = 0; j < image.cols(); ++j) {
      const double gain = 1.3 - 0.4 * i / image.rows() + 0.1 * j / image.cols();
      image(i, j) = static_cast<float>(std::min(1.0, gain * image(i, j)));
    }
  }
  auto solve = [&](const ElevationProblemData& d, bool model,
                   PhotometricFit* fit) {
    ElevationSolverOptions options = PreviousSolverDefaults();
    options.photometric_model = model;
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    EXPECT_TRUE(SolveElevation(options, d, &solution, &summary, &error))
        << error;
    if (fit != nullptr) *fit = summary.fit;
    int count;
    return Mae(solution.elevation_rad, truth, &count);
  };
  PhotometricFit fit;
  const double plain = solve(data, false, nullptr);
  const double modelled = solve(data, true, &fit);
  // Measured 0.0026 vs 0.0028 (SSIM and the robust L1 already absorb much
  // of a ramp on one source); deterministic data, no random seed.
  EXPECT_LT(modelled, plain) << plain << " " << modelled;
  EXPECT_LT(modelled, 0.0035) << plain;
  EXPECT_FALSE(fit.poor) << fit.scale_ratio << " " << fit.flat_share;
  const double constant_plain = solve(constant, false, nullptr);
  const double constant_modelled = solve(constant, true, nullptr);
  EXPECT_LT(constant_modelled, 1.1 * constant_plain + 2e-4)
      << constant_plain << " " << constant_modelled;
}

TEST(ElevationSolverTest, PyramidStartsFromTheCoarseSolution) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  ElevationSolverOptions options;
  options.pyramid_levels = 2;
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &error))
      << error;
  EXPECT_GT(summary.pyramid_seconds, 0.0);
  int count;
  EXPECT_LT(Mae(solution.elevation_rad, truth, &count), 0.004);
  EXPECT_GT(count, 0.9 * solution.num_mask_pixels);
}

// The finer level's refits share its iterations: more rounds than
// iterations end early, one round is the single refinement, and each
// reaches the plane.
TEST(ElevationSolverTest, FinerLevelRoundsShareTheLevelsIterations) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  for (int rounds : {1, 2, 8}) {
    ElevationSolverOptions options;
    options.pyramid_levels = 2;
    options.max_iterations = rounds == 8 ? 5 : 20;
    options.finer_level_rounds = rounds;
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &error))
        << error;
    int count;
    EXPECT_LT(Mae(solution.elevation_rad, truth, &count), 0.004) << rounds;
    // Ceres counts each round's start as an iteration.
    EXPECT_LE(summary.iterations,
              options.max_iterations + std::min(rounds, options.max_iterations))
        << rounds;
  }
}

TEST(ElevationSolverTest, PhotometricModelNeedsTheWarpCache) {
  ElevationSolverOptions options;
  options.use_warp_cache = false;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("photometric_model"), std::string::npos);
  options.photometric_model = false;
  EXPECT_TRUE(options.Check(&error)) << error;
  options.photometric_model = true;
  options.use_warp_cache = true;
  options.gain_field.range_nodes = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("gain_field.range_nodes"), std::string::npos);
}

TEST(ElevationSolverTest, CompensationNeedsTheWarpCache) {
  ElevationSolverOptions options;
  options.photometric_compensation = true;
  options.use_warp_cache = false;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("use_warp_cache"), std::string::npos);
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// A checkerboard mask has no complete 2x2 block, so the halved problem's
// mask is empty and the coarse level fails: the solve goes on from the
// sweep, and says so.
TEST(ElevationSolverTest, AFailedCoarseLevelIsRecorded) {
  const SonarModel sonar(test_util::SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, test_util::Roll(8.0), &data, &truth);
  const int cols = data.target.cols();
  for (size_t p = 0; p < data.mask.size(); ++p) {
    data.mask[p] = (p / cols + p % cols) % 2 == 0;
  }
  ElevationSolverOptions options;
  options.pyramid_levels = 2;
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &error))
      << error;
  ASSERT_EQ(summary.failed_pyramid_levels.size(), 1u);
  const std::string& failure = summary.failed_pyramid_levels[0];
  EXPECT_EQ(failure.rfind(std::to_string(data.target.rows() / 2) + "x" +
                              std::to_string(cols / 2) + ": ",
                          0),
            0u)
      << failure;
  EXPECT_NE(failure.find("mask"), std::string::npos) << failure;
  EXPECT_GT(solution.num_solved_pixels, 0);
  // Without a pyramid nothing fails.
  options.pyramid_levels = 1;
  ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &error));
  EXPECT_TRUE(summary.failed_pyramid_levels.empty());
}

TEST(ElevationSolverTest, LinearSolverNamesRoundTrip) {
  for (LinearSolver solver :
       {LinearSolver::kEigenSparseNormalCholesky,
        LinearSolver::kSparseNormalCholesky, LinearSolver::kCgnr}) {
    LinearSolver parsed = LinearSolver::kCgnr;
    std::string error;
    ASSERT_TRUE(LinearSolverFromString(ToString(solver), &parsed, &error));
    EXPECT_EQ(parsed, solver);
  }
  std::string error;
  LinearSolver parsed;
  EXPECT_FALSE(LinearSolverFromString("CGNR", &parsed, &error));
  EXPECT_NE(error.find("'CGNR'"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
