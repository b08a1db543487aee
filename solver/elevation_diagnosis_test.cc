#include "solver/elevation_diagnosis.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "solver/ceres_options.h"
#include "solver/elevation_objective.h"
#include "solver/elevation_solver.h"
#include "solver/photometric_fit.h"
#include "solver/residual_noise.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

// A 24x12 plane seen with an 8° roll, Gaussian noise 0.02 (seed `seed`).
void NoisyRollScene(const SonarModel& sonar, int seed,
                    ElevationProblemData* data, Image* truth) {
  Twist roll;
  roll.rotation_rad.x() = DegToRad(8.0);
  test_util::MakePlaneTriplet(sonar, roll, data, truth);
  test_util::AddGaussianNoise(0.02, seed, data);
}

// The objective's data rows at its elevations, as Problem::Evaluate gives
// them (the columns: the elevations in order).
bool EvaluateDataRows(ElevationObjective* objective,
                      std::vector<double>* residuals,
                      ceres::CRSMatrix* jacobian) {
  objective->cache().Update();
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.residual_blocks = objective->data_blocks();
  for (double& v : objective->phi()) evaluate.parameter_blocks.push_back(&v);
  double cost;
  return objective->problem().Evaluate(evaluate, &cost, residuals, nullptr,
                                       jacobian);
}

// A per-pixel Gaussian prior residual weight φ, so that a problem with it
// has JᵀJ = JᵀJ_objective + weight² on that pixel's diagonal.
struct PriorCost {
  explicit PriorCost(double weight) : weight(weight) {}
  template <typename T>
  bool operator()(const T* phi, T* residual) const {
    residual[0] = T(weight) * phi[0];
    return true;
  }
  double weight;
};

// The posterior σ by selected inversion is the Laplace approximation the
// header states: ceres::Covariance of the smoothness terms plus the
// measured noise's information (and the regularization) as per-pixel
// priors, times the temperature T, inflated by F(N) for the pooled pixels,
// no larger than the pixel's own data give, bounded by the aperture.
TEST(ElevationDiagnosisTest, PosteriorSigmaIsTheStatedLaplaceApproximation) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 3, &data, &truth);
  DiagnosisOptions options;
  options.scale_discrepancy = false;  // its own test below
  ElevationSolverOptions solver_options;
  ElevationDiagnosis diagnosis;
  std::string error;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, data, truth,
                                &diagnosis, &error))
      << error;
  ASSERT_GT(diagnosis.num_solved_pixels, 100);

  UnknownIndex index;
  std::vector<double> phi;
  test_util::UnknownsAtTruth(data, truth, &index, &phi);
  // The per-pixel priors added below (the problem does not own costs;
  // declared first, they outlive it).
  std::vector<std::unique_ptr<ceres::CostFunction>> priors;
  ElevationObjective objective(solver_options, data, index, phi);
  // The diagnosis linearizes the solver's objective, photometric model
  // included (its gain fields fitted at the point).
  std::vector<GainField> gain_fields;
  FitGainFields(solver_options.gain_field, data, objective.warps(),
                &objective.cache(), &gain_fields);
  objective.cache().Update();
  ResidualNoise noise;
  MeasureResidualNoise(data, index, phi, objective.cache(), &noise);
  ASSERT_EQ(noise.scale.size(), 2u);
  EXPECT_EQ(diagnosis.noise_scale, noise.scale);
  for (ceres::ResidualBlockId block : objective.data_blocks()) {
    objective.problem().RemoveResidualBlock(block);
  }
  // The information of observable pixels only (the verdict's test).
  std::vector<double> information(phi.size(), 0.0);
  double informed_total = 0.0;
  for (size_t p = 0; p < truth.size(); ++p) {
    const int v = index[p];
    if (v < 0) continue;
    if (diagnosis.sigma_data_rad.data()[p] < diagnosis.sigma_threshold_rad) {
      information[v] = noise.information[v];
    }
    informed_total += information[v];
  }
  const double min_information =
      1.0 / (diagnosis.sigma_threshold_rad * diagnosis.sigma_threshold_rad);
  const double fallback =
      std::max(informed_total / phi.size(), min_information);
  const double t = diagnosis.posterior_temperature;
  ASSERT_GT(t, 0.0);
  // The smoothness's Laplace-matched precision: λ_s a / (2 T²) times its
  // rows' JᵀJ at Δφ = 0; the covariance is taken there.
  const double c = solver_options.lambda_s *
                   solver_options.smoothness_l1_scale / (2.0 * t * t);
  const double bound = sonar.max_elevation_rad();
  const double regularization = 1e-6 * 12.0 / (4.0 * bound * bound);
  for (size_t v = 0; v < phi.size(); ++v) {
    priors.emplace_back(new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(
        new PriorCost(std::sqrt((information[v] + regularization) / c))));
    objective.problem().AddResidualBlock(priors.back().get(), nullptr,
                                         &objective.phi()[v]);
  }
  for (double& v : objective.phi()) v = 0.0;
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (const double& v : objective.phi()) blocks.emplace_back(&v, &v);
  ASSERT_TRUE(covariance.Compute(blocks, &objective.problem()));
  int checked = 0, informed = 0;
  for (size_t p = 0; p < truth.size(); ++p) {
    const int v = index[p];
    if (v < 0) continue;
    double covariance_pp;
    ASSERT_TRUE(covariance.GetCovarianceBlock(
        &objective.phi()[v], &objective.phi()[v], &covariance_pp));
    const double pooled = covariance_pp / c, own = information[v];
    double variance =
        PoolingInflation(noise, 1.0 / ((own > 0.0 ? own : fallback) * pooled)) *
        pooled;
    if (own > 0.0) variance = std::min(variance, 1.0 / own), ++informed;
    const double expected =
        std::sqrt(BoundedMeanSquare(phi[v], variance, -bound, bound));
    EXPECT_NEAR(diagnosis.sigma_rad.data()[p], expected, 1e-4 * expected) << p;
    ++checked;
  }
  EXPECT_EQ(checked, diagnosis.num_solved_pixels);
  // Both kinds of pixel were checked (24x12 with this noise: 33 of 288
  // observable).
  EXPECT_GT(informed, 10);
  EXPECT_LT(informed, checked);
}

// σ_data is the cost's own curvature: sqrt(s² / Σ J²) with J and the
// residuals as Problem::Evaluate gives them (the robust loss applied by
// Ceres's corrector), s² over the observed rows; the diagnosis evaluates
// the blocks itself, in both layouts (per-term blocks carry Ceres losses).
TEST(ElevationDiagnosisTest, DataSigmaIsTheCostsOwnCurvature) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 5, &data, &truth);
  for (int per_term = 0; per_term < 2; ++per_term) {
    ElevationSolverOptions solver_options;
    solver_options.use_warp_cache = per_term == 0;
    solver_options.photometric_model = false;
    // The expected curvature below is the exact form's, as the diagnosis
    // builds it (the reweighted form is for the solver's steps).
    solver_options.reweighted_steps = false;
    DiagnosisOptions options;
    options.posterior = false;
    ElevationDiagnosis diagnosis;
    std::string error;
    ASSERT_TRUE(DiagnoseElevation(options, solver_options, data, truth,
                                  &diagnosis, &error))
        << error;
    UnknownIndex index;
    std::vector<double> phi;
    test_util::UnknownsAtTruth(data, truth, &index, &phi);
    ElevationObjective objective(solver_options, data, index, phi);
    std::vector<double> residuals;
    ceres::CRSMatrix jacobian;
    ASSERT_TRUE(EvaluateDataRows(&objective, &residuals, &jacobian));
    const std::vector<uint8_t>& observed = objective.data_row_observed();
    std::vector<double> information(phi.size(), 0.0);
    double sum_squares = 0.0;
    int m = 0;
    for (size_t row = 0; row < observed.size(); ++row) {
      for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
        information[jacobian.cols[k]] +=
            jacobian.values[k] * jacobian.values[k];
      }
      if (observed[row]) sum_squares += residuals[row] * residuals[row], ++m;
    }
    const double s2 = sum_squares / (m - static_cast<int>(phi.size()));
    EXPECT_NEAR(diagnosis.residual_variance, s2, 1e-9 * s2) << per_term;
    int checked = 0;
    for (size_t p = 0; p < truth.size(); ++p) {
      const int v = index[p];
      if (v < 0 || !(information[v] > 0.0)) continue;
      const double expected = std::sqrt(s2 / information[v]);
      EXPECT_NEAR(diagnosis.sigma_data_rad.data()[p], expected, 1e-5 * expected)
          << per_term << " " << p;
      ++checked;
    }
    EXPECT_GT(checked, 100) << per_term;
  }
}

// A frame the model does not explain keeps no information: σ is the
// bounds' prior everywhere (aperture / √12 at the centre, more towards a
// bound), NaN where not solved, whatever the data said.
TEST(ElevationDiagnosisTest, DiscardDataInformationLeavesTheBoundsPrior) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 3, &data, &truth);
  Image elevation = truth;
  elevation.data()[0] = std::numeric_limits<float>::quiet_NaN();
  ElevationDiagnosis diagnosis;
  std::string error;
  // The Laplace σ alone: at the truth of this 24x12 frame the scales'
  // discrepancy is the coarse re-solve's own error, near the bounds' size.
  DiagnosisOptions options;
  options.scale_discrepancy = false;
  ASSERT_TRUE(DiagnoseElevation(options, ElevationSolverOptions(), data,
                                elevation, &diagnosis, &error))
      << error;
  const double bound = sonar.max_elevation_rad();
  const double centre = 2.0 * bound / std::sqrt(12.0);
  ASSERT_LT(diagnosis.median_sigma_rad, 0.75 * centre);  // the data told
  DiscardDataInformation(elevation, bound, &diagnosis);
  int checked = 0;
  for (size_t p = 0; p < elevation.size(); ++p) {
    const double s = diagnosis.sigma_rad.data()[p];
    if (!std::isfinite(elevation.data()[p]) || !data.mask[p]) {
      EXPECT_TRUE(std::isnan(s)) << p;
      continue;
    }
    const double phi = elevation.data()[p];
    const double a = phi + bound, b = bound - phi;
    EXPECT_NEAR(s, std::sqrt((a * a * a + b * b * b) / (6.0 * bound)), 1e-6);
    EXPECT_GE(s, centre * (1.0 - 1e-6));
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_GE(diagnosis.median_sigma_rad, centre * (1.0 - 1e-6));
}

// The photometric fit's rule: a good fit changes nothing; a poor one makes
// an informative frame 'unexplained' with the bounds' prior as σ, and
// leaves a degenerate frame's verdict alone.
TEST(ElevationDiagnosisTest, ApplyPhotometricFitOnlyActsOnAPoorFit) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 3, &data, &truth);
  ElevationDiagnosis diagnosis;
  std::string error;
  ASSERT_TRUE(DiagnoseElevation(DiagnosisOptions(), ElevationSolverOptions(),
                                data, truth, &diagnosis, &error))
      << error;
  ASSERT_NE(diagnosis.verdict, FrameVerdict::kDegenerate);
  const double bound = sonar.max_elevation_rad();
  const double centre = 2.0 * bound / std::sqrt(12.0);
  PhotometricFit fit;
  fit.poor = false;
  ElevationDiagnosis kept = diagnosis;
  ApplyPhotometricFit(fit, truth, bound, &kept);
  EXPECT_EQ(kept.verdict, diagnosis.verdict);
  EXPECT_EQ(kept.median_sigma_rad, diagnosis.median_sigma_rad);
  fit.poor = true;
  ElevationDiagnosis unexplained = diagnosis;
  ApplyPhotometricFit(fit, truth, bound, &unexplained);
  EXPECT_EQ(unexplained.verdict, FrameVerdict::kUnexplained);
  EXPECT_GE(unexplained.median_sigma_rad, centre * (1.0 - 1e-6));
  ElevationDiagnosis degenerate = diagnosis;
  degenerate.verdict = FrameVerdict::kDegenerate;
  ApplyPhotometricFit(fit, truth, bound, &degenerate);
  EXPECT_EQ(degenerate.verdict, FrameVerdict::kDegenerate);
  EXPECT_EQ(degenerate.median_sigma_rad, diagnosis.median_sigma_rad);
}

// Where the fit is poor the discrepancy is skipped, and σ after the fit's
// rule is what the full options give: the bounds' prior either way.
TEST(ElevationDiagnosisTest, OptionsForAPoorFitSkipOnlyWhatTheFitDiscards) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 3, &data, &truth);
  const DiagnosisOptions options;
  ASSERT_TRUE(options.scale_discrepancy);  // the default
  PhotometricFit fit;
  fit.poor = false;
  EXPECT_TRUE(OptionsForFit(options, fit).scale_discrepancy);
  fit.poor = true;
  const DiagnosisOptions for_fit = OptionsForFit(options, fit);
  EXPECT_FALSE(for_fit.scale_discrepancy);
  ElevationDiagnosis full, skipped;
  std::string error;
  ASSERT_TRUE(DiagnoseElevation(options, ElevationSolverOptions(), data, truth,
                                &full, &error))
      << error;
  ASSERT_TRUE(DiagnoseElevation(for_fit, ElevationSolverOptions(), data, truth,
                                &skipped, &error))
      << error;
  ASSERT_FALSE(full.degenerate);
  EXPECT_FALSE(full.scale_discrepancy_rad.empty());
  EXPECT_TRUE(skipped.scale_discrepancy_rad.empty());
  const double bound = sonar.max_elevation_rad();
  ApplyPhotometricFit(fit, truth, bound, &full);
  ApplyPhotometricFit(fit, truth, bound, &skipped);
  EXPECT_EQ(skipped.verdict, FrameVerdict::kUnexplained);
  ASSERT_EQ(skipped.sigma_rad.size(), full.sigma_rad.size());
  for (size_t p = 0; p < full.sigma_rad.size(); ++p) {
    const float a = full.sigma_rad.data()[p], b = skipped.sigma_rad.data()[p];
    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << p;
  }
}

// The bounds as a uniform prior: a narrow posterior keeps its variance, a
// flat one becomes the uniform's mean square about the estimate.
TEST(ElevationDiagnosisTest, BoundedMeanSquareLimits) {
  EXPECT_NEAR(BoundedMeanSquare(0.0, 1e-6, -0.1, 0.1), 1e-6, 1e-12);
  // Centre: the uniform's variance w² / 12; at a bound: w² / 3.
  EXPECT_NEAR(BoundedMeanSquare(0.0, 1e6, -0.1, 0.1), 0.04 / 12.0, 1e-9);
  EXPECT_NEAR(BoundedMeanSquare(0.1, 1e6, -0.1, 0.1), 0.04 / 3.0, 1e-9);
  // Just below the switch to the closed uniform form (σ = 20 widths):
  // continuous.
  EXPECT_NEAR(BoundedMeanSquare(0.05, 15.9, -0.1, 0.1),
              BoundedMeanSquare(0.05, 1e6, -0.1, 0.1), 1e-3 * 0.04 / 3.0);
  // At a bound with a moderate σ: half a Gaussian, E[x²] = v.
  EXPECT_NEAR(BoundedMeanSquare(-0.1, 1e-4, -0.1, 0.1), 1e-4, 1e-7);
  // Grows with the variance.
  EXPECT_LT(BoundedMeanSquare(0.0, 1e-3, -0.1, 0.1),
            BoundedMeanSquare(0.0, 1e-2, -0.1, 0.1));
}

// σ against the actual error of a solve on noisy images: calibrated where
// the roll reveals elevation, and large where a sway cannot (the old σ
// claimed a pooled certainty there and covered a fifth of the errors).
TEST(ElevationDiagnosisTest, PosteriorSigmaPredictsTheSolveError) {
  const SonarModel sonar(test_util::SonarOfSize(96, 48));
  Twist roll, sway;
  roll.rotation_rad.x() = DegToRad(8.0);
  sway.translation_m.y() = 0.1;
  for (const Twist& twist : {roll, sway}) {
    ElevationProblemData data;
    Image truth;
    test_util::MakePlaneTriplet(sonar, twist, &data, &truth);
    test_util::AddGaussianNoise(0.03, 11, &data);
    ElevationSolverOptions solver_options;
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    ASSERT_TRUE(
        SolveElevation(solver_options, data, &solution, &summary, &error))
        << error;
    ElevationDiagnosis diagnosis;
    ASSERT_TRUE(DiagnoseElevation(DiagnosisOptions(), solver_options, data,
                                  solution.elevation_rad, &diagnosis, &error))
        << error;
    int n = 0, within_2 = 0;
    double z2 = 0.0;
    for (size_t p = 0; p < truth.size(); ++p) {
      const double e = solution.elevation_rad.data()[p] - truth.data()[p];
      const double s = diagnosis.sigma_rad.data()[p];
      if (!std::isfinite(e) || !std::isfinite(s)) continue;
      ++n, within_2 += std::abs(e) <= 2.0 * s, z2 += e * e / (s * s);
    }
    ASSERT_GT(n, 1000);
    const double rms_z = std::sqrt(z2 / n);
    const double share = static_cast<double>(within_2) / n;
    if (&twist == &roll) {
      EXPECT_GT(share, 0.8);
      EXPECT_LT(share, 0.995);
      EXPECT_GT(rms_z, 0.5);
      EXPECT_LT(rms_z, 2.0);
    } else {
      EXPECT_GT(share, 0.85);
      EXPECT_GT(diagnosis.median_sigma_rad, 0.2 * diagnosis.rank_threshold_rad);
    }
  }
}

// A roll reveals elevation; a sway (t_y) does not (Eq. 11): the data give
// no information and the verdict says so, at the truth and anywhere else.
TEST(ElevationDiagnosisTest, RollIsObservableSwayIsDegenerate) {
  const SonarModel sonar(test_util::SonarOfSize(64, 32));
  ElevationProblemData roll_data, sway_data;
  Image truth;
  Twist roll, sway;
  roll.rotation_rad.x() = DegToRad(8.0);
  sway.translation_m.y() = 0.1;
  test_util::MakePlaneTriplet(sonar, roll, &roll_data, &truth);
  test_util::MakePlaneTriplet(sonar, sway, &sway_data, &truth);
  const DiagnosisOptions options;
  ElevationSolverOptions solver_options;
  ElevationDiagnosis roll_diagnosis, sway_diagnosis;
  std::string error;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, roll_data, truth,
                                &roll_diagnosis, &error))
      << error;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, sway_data, truth,
                                &sway_diagnosis, &error))
      << error;
  EXPECT_FALSE(roll_diagnosis.degenerate);
  EXPECT_STREQ(ToString(roll_diagnosis.verdict), "effective");
  EXPECT_GT(roll_diagnosis.observable_fraction, 0.3);
  EXPECT_GT(roll_diagnosis.effective_rank,
            10 * sway_diagnosis.effective_rank + 100);
  EXPECT_TRUE(sway_diagnosis.degenerate);
  EXPECT_STREQ(ToString(sway_diagnosis.verdict), "degenerate");
  EXPECT_LT(sway_diagnosis.observable_fraction, 0.01);
  EXPECT_GT(sway_diagnosis.median_sigma_data_rad,
            30.0 * roll_diagnosis.median_sigma_data_rad);
  // σ_data is NaN outside the solved pixels and positive inside.
  for (size_t p = 0; p < truth.size(); ++p) {
    const float s = roll_diagnosis.sigma_data_rad.data()[p];
    if (roll_data.mask[p]) {
      EXPECT_GT(s, 0.0f);
    } else {
      EXPECT_TRUE(std::isnan(s));
    }
  }
}

// The scales' discrepancy adds d² to the Laplace approximation's variance:
// σ² = σ_Laplace² + d² where the bounds are far, never less than without
// it; d is the solution minus the coarse level's optimum near it, finite
// on the solved pixels, and not computed on a degenerate frame.
TEST(ElevationDiagnosisTest, ScaleDiscrepancyAddsTheScalesModelError) {
  const SonarModel sonar(test_util::SonarOfSize(48, 24));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 5, &data, &truth);
  ElevationSolverOptions solver_options;
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  ASSERT_TRUE(SolveElevation(solver_options, data, &solution, &summary, &error))
      << error;
  DiagnosisOptions options, without = options;
  options.scale_discrepancy = true;
  without.scale_discrepancy = false;
  ElevationDiagnosis with_d, without_d;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, data,
                                solution.elevation_rad, &with_d, &error))
      << error;
  ASSERT_TRUE(DiagnoseElevation(without, solver_options, data,
                                solution.elevation_rad, &without_d, &error))
      << error;
  ASSERT_FALSE(with_d.degenerate);
  EXPECT_TRUE(without_d.scale_discrepancy_rad.empty());
  ASSERT_EQ(with_d.scale_discrepancy_rad.size(), truth.size());
  const double bound = sonar.max_elevation_rad();
  int checked = 0, nonzero = 0;
  for (size_t p = 0; p < truth.size(); ++p) {
    const double phi = solution.elevation_rad.data()[p];
    const double d = with_d.scale_discrepancy_rad.data()[p];
    if (!std::isfinite(phi)) {
      EXPECT_TRUE(std::isnan(d)) << p;
      continue;
    }
    ASSERT_TRUE(std::isfinite(d)) << p;
    nonzero += d != 0.0;
    const double s = with_d.sigma_rad.data()[p];
    const double s0 = without_d.sigma_rad.data()[p];
    EXPECT_GE(s, s0 * (1.0 - 1e-6)) << p;
    // The Laplace variance v behind s0 (BoundedMeanSquare increases with
    // it; bisection in log v), then the bounded mean square of v + d².
    double lo = 1e-12, hi = 1e3;
    for (int k = 0; k < 200; ++k) {
      const double mid = std::sqrt(lo * hi);
      (BoundedMeanSquare(phi, mid, -bound, bound) < s0 * s0 ? lo : hi) = mid;
    }
    const double expected =
        std::sqrt(BoundedMeanSquare(phi, lo + d * d, -bound, bound));
    EXPECT_NEAR(s, expected, 1e-3 * expected) << p;
    ++checked;
  }
  EXPECT_EQ(checked, with_d.num_solved_pixels);
  EXPECT_GT(nonzero, checked / 2);

  // A sway: degenerate, σ the bounds' prior, no discrepancy computed.
  Twist sway;
  sway.translation_m.y() = 0.1;
  ElevationProblemData sway_data;
  test_util::MakePlaneTriplet(sonar, sway, &sway_data, &truth);
  ElevationDiagnosis sway_diagnosis;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, sway_data, truth,
                                &sway_diagnosis, &error))
      << error;
  EXPECT_TRUE(sway_diagnosis.degenerate);
  EXPECT_TRUE(sway_diagnosis.scale_discrepancy_rad.empty());
}

// The scales' discrepancy's coarse step is Ceres's: one Levenberg-Marquardt
// iteration of the same objective (the solver's, reweighted steps and all)
// from the same start off the optimum.
TEST(ElevationDiagnosisTest, GaussNewtonStepIsCeresFirstIteration) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  NoisyRollScene(sonar, 3, &data, &truth);
  const double bound = sonar.max_elevation_rad();
  UnknownIndex index(truth.rows(), truth.cols());
  std::vector<double> start;
  for (size_t p = 0; p < truth.size(); ++p) {
    if (!data.mask[p] || !std::isfinite(truth.data()[p])) continue;
    index.Add(p);
    start.push_back(truth.data()[p] + 0.02 * std::sin(0.3 * p));
  }
  const ElevationSolverOptions options;
  ASSERT_TRUE(options.reweighted_steps);
  ElevationObjective by_ceres(options, data, index, start);
  ElevationObjective by_step(options, data, index, start, {},
                             ElevationObjective::Holding::kTermsOnly);
  ceres::Solver::Options ceres_options = CeresSolverOptions(options);
  ceres_options.max_num_iterations = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(ceres_options, &by_ceres.problem(), &summary);
  // Iteration 0 (the start) and the one step, taken.
  ASSERT_EQ(summary.iterations.size(), 2u) << summary.FullReport();
  ASSERT_EQ(summary.num_unsuccessful_steps, 0) << summary.FullReport();
  ASSERT_TRUE(GaussNewtonStep(bound, &by_step));
  double moved = 0.0;
  for (size_t v = 0; v < start.size(); ++v) {
    EXPECT_NEAR(by_step.phi()[v], by_ceres.phi()[v], 1e-7) << v;
    moved = std::max(moved, std::abs(by_step.phi()[v] - start[v]));
  }
  EXPECT_GT(moved, 1e-3);  // a step, not the start
}

TEST(ElevationDiagnosisTest, BadInputNamesTheField) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Twist(), &data, &truth);
  ElevationDiagnosis diagnosis;
  std::string error;
  DiagnosisOptions options;
  options.observable_sigma_fraction = 0.0;
  EXPECT_FALSE(DiagnoseElevation(options, ElevationSolverOptions(), data, truth,
                                 &diagnosis, &error));
  EXPECT_NE(error.find("observable_sigma_fraction"), std::string::npos);
  options = DiagnosisOptions();
  options.effective_from = 0.01;  // below degenerate_below
  EXPECT_FALSE(DiagnoseElevation(options, ElevationSolverOptions(), data, truth,
                                 &diagnosis, &error));
  EXPECT_NE(error.find("effective_from"), std::string::npos);
  options = DiagnosisOptions();
  options.scale_discrepancy_iterations = -1;
  EXPECT_FALSE(DiagnoseElevation(options, ElevationSolverOptions(), data, truth,
                                 &diagnosis, &error));
  EXPECT_NE(error.find("scale_discrepancy_iterations"), std::string::npos);
  EXPECT_FALSE(DiagnoseElevation(DiagnosisOptions(), ElevationSolverOptions(),
                                 data, Image(3, 3, 0.0f), &diagnosis, &error));
  EXPECT_NE(error.find("3x3"), std::string::npos) << error;
  EXPECT_FALSE(DiagnoseElevation(DiagnosisOptions(), ElevationSolverOptions(),
                                 data, Image(24, 12, std::nanf("")), &diagnosis,
                                 &error));
  EXPECT_NE(error.find("finite elevation"), std::string::npos) << error;
}

TEST(ElevationDiagnosisTest, VerdictThresholds) {
  DiagnosisOptions options;
  options.degenerate_below = 0.1;
  options.effective_from = 0.4;
  EXPECT_STREQ(ToString(DiagnosisVerdict(options, 0.0)), "degenerate");
  EXPECT_STREQ(ToString(DiagnosisVerdict(options, 0.099)), "degenerate");
  EXPECT_STREQ(ToString(DiagnosisVerdict(options, 0.1)), "weak");
  EXPECT_STREQ(ToString(DiagnosisVerdict(options, 0.399)), "weak");
  EXPECT_STREQ(ToString(DiagnosisVerdict(options, 0.4)), "effective");
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// The objective marks its padding rows (a source that does not see the
// pixel, a pixel without a complete window): they are exactly zero, and the
// per-pixel blocks observe as many rows as the per-term blocks hold.
TEST(ElevationObjectiveTest, SaysWhichDataRowsAreObserved) {
  const SonarModel sonar(test_util::SonarOfSize(24, 12));
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(8.0);
  roll.translation_m.x() = 0.05;  // some pixels leave a source's fan
  test_util::MakePlaneTriplet(sonar, roll, &data, &truth);
  UnknownIndex index;
  std::vector<double> phi;
  test_util::UnknownsAtTruth(data, truth, &index, &phi);
  int observed_rows[2] = {0, 0};
  size_t exact_rows = 0;
  for (int per_term = 0; per_term < 2; ++per_term) {
    ElevationSolverOptions options;
    options.use_ssim = per_term == 0;  // per-pixel: the SSIM rows too
    options.use_warp_cache = per_term == 0;
    options.photometric_model = false;
    options.reweighted_steps = false;  // the diagnosis's form
    ElevationObjective objective(options, data, index, phi);
    std::vector<double> residuals;
    ceres::CRSMatrix jacobian;
    ASSERT_TRUE(EvaluateDataRows(&objective, &residuals, &jacobian));
    const std::vector<uint8_t>& observed = objective.data_row_observed();
    ASSERT_EQ(observed.size(), residuals.size());
    int padding = 0;
    for (size_t row = 0; row < observed.size(); ++row) {
      if (observed[row]) {
        ++observed_rows[per_term];
        continue;
      }
      ++padding;
      EXPECT_EQ(residuals[row], 0.0) << row;
      for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
        EXPECT_EQ(jacobian.values[k], 0.0) << row;
      }
    }
    if (per_term == 0) {
      EXPECT_GT(padding, 0);
      exact_rows = observed.size();
    } else {
      EXPECT_EQ(padding, 0);
    }
  }
  // The solver's reweighted form adds one unobserved row per data block,
  // the constant parts, without derivative.
  ElevationSolverOptions options;
  options.photometric_model = false;
  ElevationObjective objective(options, data, index, phi);
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  ASSERT_TRUE(EvaluateDataRows(&objective, &residuals, &jacobian));
  const std::vector<uint8_t>& observed = objective.data_row_observed();
  ASSERT_EQ(observed.size(), residuals.size());
  EXPECT_EQ(observed.size(), exact_rows + objective.data_blocks().size());
  int constant_rows = 0;
  for (size_t row = 0; row < observed.size(); ++row) {
    if (observed[row] || residuals[row] == 0.0) continue;
    ++constant_rows;
    for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
      EXPECT_EQ(jacobian.values[k], 0.0) << row;
    }
  }
  EXPECT_GT(constant_rows, 0);
  // Per pixel: a photometric and an SSIM row per seen source (fewer SSIM
  // rows: border pixels have no window); per term: one photometric row.
  EXPECT_GT(observed_rows[0], observed_rows[1]);
  EXPECT_LT(observed_rows[0], 2 * observed_rows[1]);
}

}  // namespace
}  // namespace fls3d
