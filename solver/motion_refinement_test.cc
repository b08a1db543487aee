// The motion refinement (elevation_solver.h, refine_motion): gradients of
// the new blocks against central differences on the SE(3) manifold, and
// solves whose perturbed source motions are pulled back towards the truth.
#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "solver/elevation_objective.h"
#include "solver/elevation_solver.h"
#include "solver/motion_block.h"
#include "solver/motion_posterior.h"
#include "solver/motion_prior_weight.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

using test_util::Roll;
using test_util::SmallSonar;

ceres::NumericDiffOptions SmallSteps() {
  // Within one bilinear cell (cost_test_util.h).
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-6;
  options.max_num_ridders_extrapolations = 4;
  return options;
}

TEST(MotionBlockTest, RoundTripsAndDifference) {
  const Rigid3d motion = RigidFromRotationVector(
      Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(0.3, -0.1, 0.02));
  const MotionBlock block = BlockFromRigid(motion);
  const Rigid3d back = RigidFromBlock(block.data());
  EXPECT_LT(back.rotation.angularDistance(motion.rotation), 1e-12);
  EXPECT_LT((back.translation - motion.translation).norm(), 1e-12);
  const Eigen::Vector3d omega(0.01, -0.02, 0.003);
  const Rigid3d moved(
      RigidFromRotationVector(omega, Eigen::Vector3d::Zero()).rotation *
          motion.rotation,
      motion.translation + Eigen::Vector3d(1e-3, 0, -2e-3));
  const MotionVector xi = MotionDifference(moved, motion);
  EXPECT_LT((xi.head<3>() - omega).norm(), 1e-12);
  EXPECT_LT((xi.tail<3>() - Eigen::Vector3d(1e-3, 0, -2e-3)).norm(), 1e-12);
}

TEST(MotionBlockTest, PriorGradientsMatchOnTheManifold) {
  const Rigid3d navigation = RigidFromRotationVector(
      Eigen::Vector3d(0.1, -0.05, 0.02), Eigen::Vector3d(0.2, 0.0, -0.01));
  MotionVector sigma;
  sigma << 0.005, 0.005, 0.004, 0.005, 0.004, 0.006;
  std::unique_ptr<ceres::CostFunction> cost(
      MotionPriorCost::Create(navigation, sigma));
  const Rigid3d at(
      RigidFromRotationVector(Eigen::Vector3d(0.004, 0.003, -0.006),
                              Eigen::Vector3d::Zero())
              .rotation *
          navigation.rotation,
      navigation.translation + Eigen::Vector3d(0.002, -0.003, 0.001));
  const MotionBlock block = BlockFromRigid(at);
  const SE3Manifold manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&manifold};
  const ceres::GradientChecker checker(cost.get(), &manifolds,
                                       ceres::NumericDiffOptions());
  const double* parameters[] = {block.data()};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
  // The residual is ξ / σ.
  const MotionVector xi = MotionDifference(at, navigation);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(results.residuals[k], xi[k] / sigma[k], 1e-9);
  }
}

// A data block whose Evaluate first writes its parameters into the
// objective's blocks and refreshes the cache, so that central differences
// see the warp move (the cached costs read the cache, not the parameters).
class RefreshingCost : public ceres::CostFunction {
 public:
  RefreshingCost(const ceres::CostFunction* inner, std::vector<double*> targets,
                 WarpCache* cache)
      : inner_(inner), targets_(std::move(targets)), cache_(cache) {
    set_num_residuals(inner->num_residuals());
    *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (size_t b = 0; b < targets_.size(); ++b) {
      std::copy(parameters[b], parameters[b] + parameter_block_sizes()[b],
                targets_[b]);
    }
    cache_->Update();
    return inner_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  const ceres::CostFunction* inner_;
  std::vector<double*> targets_;
  WarpCache* cache_;
};

// Cost ½‖r‖² and gradient Jᵀr (in φ and the ambient motion coordinates) of
// a residual block at the problem's current values.
double BlockCostAndGradient(const ceres::Problem& problem,
                            ceres::ResidualBlockId id,
                            std::vector<double>* gradient) {
  const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
  std::vector<double*> blocks;
  problem.GetParameterBlocksForResidualBlock(id, &blocks);
  const int n = cost->num_residuals();
  std::vector<double> r(n);
  std::vector<std::vector<double>> j;
  std::vector<double*> jacobians;
  for (int size : cost->parameter_block_sizes()) {
    j.emplace_back(static_cast<size_t>(n) * size);
    jacobians.push_back(j.back().data());
  }
  EXPECT_TRUE(cost->Evaluate(blocks.data(), r.data(), jacobians.data()));
  gradient->clear();
  for (size_t b = 0; b < j.size(); ++b) {
    const int size = cost->parameter_block_sizes()[b];
    for (int c = 0; c < size; ++c) {
      double sum = 0.0;
      for (int row = 0; row < n; ++row) sum += r[row] * j[b][row * size + c];
      gradient->push_back(sum);
    }
  }
  double half_squares = 0.0;
  for (double v : r) half_squares += 0.5 * v * v;
  return half_squares;
}

void CheckMotionDataGradients(bool reweighted_steps) {
  SonarGeometry geometry = SmallSonar();
  geometry.num_range_bins = 64;
  geometry.num_beams = 16;
  const SonarModel sonar(geometry);
  ElevationProblemData data;
  Image truth;
  Twist twist = Roll(6.0);
  twist.translation_m = Eigen::Vector3d(0.02, 0.03, 0.01);
  test_util::MakePlaneTriplet(sonar, twist, &data, &truth);
  ElevationSolverOptions options;
  options.refine_motion = true;
  options.reweighted_steps = reweighted_steps;
  options.num_threads = 1;
  UnknownIndex index(data.target.rows(), data.target.cols());
  std::vector<double> phi;
  for (size_t p = 0; p < index.size(); ++p) {
    if (!data.mask[p]) continue;
    index.Add(p);
    // Equal elevations: the windows' expansion is exact.
    phi.push_back(0.03);
  }
  ElevationObjective objective(options, data, index, phi);
  // Move the motions off the prior's centre.
  for (MotionBlock& block : objective.motion_blocks()) {
    block[4] += 0.002;
    block[0] += 0.001;
    const double n = Eigen::Map<Eigen::Vector4d>(block.data()).norm();
    for (int k = 0; k < 4; ++k) block[k] /= n;
  }
  objective.cache().Update();
  const SE3Manifold manifold;
  int checked = 0, with_ssim = 0;
  for (size_t b = 0; b < objective.data_blocks().size(); b += 211) {
    const ceres::ResidualBlockId id = objective.data_blocks()[b];
    ceres::Problem& problem = objective.problem();
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    if (blocks.size() < 3) continue;  // seen by both sources
    // The reweighted rows' derivative is a model, not f₁'s (robust_l1.h):
    // they must give the exact block's cost and gradient, and linearized
    // exactly its derivatives, which the checker probes.
    std::vector<double> gradient_steps, gradient_exact;
    const double cost_steps =
        BlockCostAndGradient(problem, id, &gradient_steps);
    objective.LinearizeExactly(true);
    const double cost_exact =
        BlockCostAndGradient(problem, id, &gradient_exact);
    EXPECT_NEAR(cost_steps, cost_exact, 1e-12 * (1.0 + cost_exact));
    for (size_t k = 0; k < gradient_exact.size(); ++k) {
      EXPECT_NEAR(gradient_steps[k], gradient_exact[k],
                  1e-9 * (1.0 + std::abs(gradient_exact[k])))
          << "block " << b << ", coordinate " << k;
    }
    const RefreshingCost cost(problem.GetCostFunctionForResidualBlock(id),
                              blocks, &objective.cache());
    std::vector<const ceres::Manifold*> manifolds(blocks.size(), &manifold);
    manifolds[0] = nullptr;
    const ceres::GradientChecker checker(&cost, &manifolds, SmallSteps());
    // Copies: the checker's probes write through the cost into the blocks.
    std::vector<std::vector<double>> values;
    std::vector<const double*> parameters;
    for (size_t k = 0; k < blocks.size(); ++k) {
      values.emplace_back(blocks[k], blocks[k] + (k == 0 ? 1 : 7));
    }
    for (const auto& v : values) parameters.push_back(v.data());
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters.data(), 2e-4, &results))
        << "block " << b << ": " << results.error_log;
    objective.LinearizeExactly(false);
    ++checked;
    if (results.residuals[1] != 0.0) ++with_ssim;
  }
  EXPECT_GE(checked, 5);
  EXPECT_GE(with_ssim, 3);
}

TEST(MotionDataCostTest, GradientsInElevationAndMotionMatch) {
  CheckMotionDataGradients(/*reweighted_steps=*/false);
}

TEST(MotionDataCostTest, ReweightedRowsKeepTheGradientAndLinearizeExactly) {
  CheckMotionDataGradients(/*reweighted_steps=*/true);
}

// Solves a ±6° roll triplet whose source motions carry per-axis errors.
struct PerturbedSolve {
  double mae_rad = 0.0;
  double before_error[6] = {};  // |ξ(given, truth)| averaged over sources
  double after_error[6] = {};   // |ξ(refined, truth)|
  // The self-check: the solve's, and recomputed at the solution with the
  // given and with the refined motions.
  double fit_scale = 0.0, fit_scale_given = 0.0, fit_scale_refined = 0.0;
};

PerturbedSolve SolvePerturbed(const MotionVector& error, bool refine,
                              double prior_scale = 1.0) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(6.0), &data, &truth);
  std::vector<Rigid3d> exact;
  for (size_t s = 0; s < data.sources.size(); ++s) {
    Rigid3d& m = data.sources[s].source_from_target;
    exact.push_back(m);
    // Errors orthogonal to the roll triplet's gauge: errors in ω_z
    // proportional to the sources' rolls (-1, 0.8) are absorbed by an
    // elevation offset (δtanφ = δω_z / ω_x, a pitch of the target frame),
    // which only the prior decides.
    const double sign = s == 0 ? 1.0 : 1.25;
    m = Rigid3d(
        RigidFromRotationVector(sign * error.head<3>(), Eigen::Vector3d::Zero())
                .rotation *
            m.rotation,
        m.translation + sign * error.tail<3>());
  }
  ElevationSolverOptions options;
  options.refine_motion = refine;
  options.motion_prior_rotation_rad *= prior_scale;
  options.motion_prior_translation_m *= prior_scale;
  ElevationSolution solution;
  SolveSummary summary;
  std::string why;
  EXPECT_TRUE(SolveElevation(options, data, &solution, &summary, &why)) << why;
  PerturbedSolve out;
  int count = 0;
  out.mae_rad = test_util::Mae(solution.elevation_rad, truth, &count);
  out.fit_scale = summary.fit.residual_scale;
  out.fit_scale_given =
      AssessSolutionFit(options, data, solution.elevation_rad).residual_scale;
  if (refine) {
    ElevationProblemData refined = data;
    for (size_t s = 0; s < data.sources.size(); ++s) {
      refined.sources[s].source_from_target = solution.source_from_target[s];
    }
    out.fit_scale_refined =
        AssessSolutionFit(options, refined, solution.elevation_rad)
            .residual_scale;
  }
  for (size_t s = 0; s < exact.size(); ++s) {
    const MotionVector before =
        MotionDifference(data.sources[s].source_from_target, exact[s]);
    const MotionVector after =
        MotionDifference(refine ? solution.source_from_target[s]
                                : data.sources[s].source_from_target,
                         exact[s]);
    for (int k = 0; k < 6; ++k) {
      out.before_error[k] += std::abs(before[k]) / exact.size();
      out.after_error[k] += std::abs(after[k]) / exact.size();
    }
  }
  return out;
}

TEST(MotionRefinementTest, FixesTheComponentsTheImagesSee) {
  // 0.3° about z and 5 mm along x and y: shifts of ~1.3 beams and ~1.7
  // range bins, which the photometric term sees directly.
  MotionVector error;
  error << 0.0, 0.0, DegToRad(0.3), 0.005, 0.005, 0.0;
  const PerturbedSolve exact = SolvePerturbed(MotionVector::Zero(), false);
  const PerturbedSolve noisy = SolvePerturbed(error, false);
  const PerturbedSolve refined = SolvePerturbed(error, true);
  // Measured (128x32 plane): ω_z 0.0059 -> 0.0005 rad, t_x 5.6 -> 0.24 mm,
  // t_y 5.6 -> 1.3 mm; MAE 0.0033 exact, 0.019 noisy, 0.0053 refined.
  // t_y's azimuth shift t_y / r is partly absorbed by an elevation offset
  // that grows with range, which the smoothness resists but does not forbid.
  EXPECT_LT(refined.after_error[2], refined.before_error[2] / 5.0);
  EXPECT_LT(refined.after_error[3], refined.before_error[3] / 5.0);
  EXPECT_LT(refined.after_error[4], refined.before_error[4] / 3.0);
  EXPECT_GT(noisy.mae_rad, 4.0 * exact.mae_rad);
  EXPECT_LT(refined.mae_rad, 2.0 * exact.mae_rad)
      << "exact " << exact.mae_rad << " noisy " << noisy.mae_rad;
  // The self-check judges the map with the motions it was solved with: the
  // refined ones, which explain the images better than the navigation's.
  EXPECT_EQ(refined.fit_scale, refined.fit_scale_refined);
  EXPECT_LT(refined.fit_scale, refined.fit_scale_given);
}

TEST(MotionRefinementTest, ExactPosesAndATightPriorChangeNothing) {
  const PerturbedSolve plain = SolvePerturbed(MotionVector::Zero(), false);
  const PerturbedSolve tight = SolvePerturbed(MotionVector::Zero(), true, 1e-3);
  EXPECT_NEAR(tight.mae_rad, plain.mae_rad, 0.05 * plain.mae_rad);
}

// The roll plane's objective at the true elevations, with its navigation
// (the sources' given motions, where the blocks start and the prior is
// centred) off the truth by `error`, the same for each source.
struct PlaneAtTruth {
  ElevationProblemData data;
  Image truth;
  std::vector<Rigid3d> exact;
  std::unique_ptr<ElevationObjective> objective;
};

void MakePlaneAtTruth(const ElevationSolverOptions& options,
                      const MotionVector& error, PlaneAtTruth* plane) {
  static const SonarModel sonar(SmallSonar());
  test_util::MakePlaneTriplet(sonar, Roll(6.0), &plane->data, &plane->truth);
  for (ElevationSource& s : plane->data.sources) {
    plane->exact.push_back(s.source_from_target);
    s.source_from_target = Rigid3d(
        RigidFromRotationVector(error.head<3>(), Eigen::Vector3d::Zero())
                .rotation *
            s.source_from_target.rotation,
        s.source_from_target.translation + error.tail<3>());
  }
  UnknownIndex index(plane->data.target.rows(), plane->data.target.cols());
  std::vector<double> phi;
  for (size_t p = 0; p < index.size(); ++p) {
    if (!plane->data.mask[p] || !std::isfinite(plane->truth.data()[p])) {
      continue;
    }
    index.Add(p);
    phi.push_back(plane->truth.data()[p]);
  }
  plane->objective = std::make_unique<ElevationObjective>(
      options, plane->data, std::move(index), std::move(phi));
}

TEST(MotionAlignmentTest, MovesOnlyTheMotionsTowardsTheData) {
  ElevationSolverOptions options;
  options.refine_motion = true;
  options.photometric_model = false;
  options.num_threads = 1;
  // All 10 steps: the solver's default tolerance (1e-3, set for its
  // reweighted elevation steps) ends this motion-only alignment early,
  // just short of the 3x cut of t_y.
  options.function_tolerance = 1e-4;
  MotionVector error;
  error << 0.0, 0.0, DegToRad(0.3), 0.005, 0.005, 0.0;
  PlaneAtTruth plane;
  MakePlaneAtTruth(options, error, &plane);
  const std::vector<double> phi = plane.objective->phi();
  AlignMotions(options, 10, plane.objective.get());
  EXPECT_EQ(plane.objective->phi(), phi);  // the elevation held
  for (size_t s = 0; s < plane.exact.size(); ++s) {
    const MotionVector after = MotionDifference(
        RigidFromBlock(plane.objective->motion_blocks()[s].data()),
        plane.exact[s]);
    // With the elevation known even ω_z is seen (no gauge), against a
    // prior that holds the navigation.
    EXPECT_LT(std::abs(after[2]), error[2] / 3.0) << "source " << s;
    EXPECT_LT(std::abs(after[3]), error[3] / 3.0) << "source " << s;
    EXPECT_LT(std::abs(after[4]), error[4] / 3.0) << "source " << s;
  }
  // Afterwards the level refines the elevation again.
  EXPECT_FALSE(plane.objective->problem().IsParameterBlockConstant(
      &plane.objective->phi()[0]));
}

TEST(MotionPosteriorTest, ThePriorsWidthSetsTheElevationErrorItImplies) {
  // The roll triplet's gauge (an ω_z error proportional to the rolls, an
  // elevation offset) is carried by the prior alone, so the elevation error
  // the motions' posterior implies scales with the prior's σ.
  double implied[2], of_wz[2];
  for (int tight = 0; tight < 2; ++tight) {
    ElevationSolverOptions options;
    options.refine_motion = true;
    options.photometric_model = false;
    options.num_threads = 1;
    if (tight) {
      options.motion_prior_rotation_rad *= 0.1;
      options.motion_prior_translation_m *= 0.1;
    }
    PlaneAtTruth plane;
    MakePlaneAtTruth(options, MotionVector::Zero(), &plane);
    MotionPosterior posterior;
    std::string error;
    ASSERT_TRUE(
        MotionPosteriorOf(plane.objective.get(), 1.0, &posterior, &error))
        << error;
    const ElevationErrorFromMotion& e = posterior.elevation_error;
    ASSERT_EQ(e.sigma_rad.size(), plane.objective->phi().size());
    implied[tight] = e.mean_abs_error_rad;
    of_wz[tight] = e.mean_abs_error_of_component_rad[2];
  }
  EXPECT_GT(implied[1], 0.0);
  EXPECT_GT(implied[0], implied[1]);
  // ω_z's share is mostly the gauge's, which the prior alone sets: 10x.
  EXPECT_GT(of_wz[0], 5.0 * of_wz[1]);
}

TEST(MotionRefinementTest, CoarsestLevelOnlyStillCorrects) {
  MotionVector error;
  error << 0.0, 0.0, 0.0, 0.005, 0.0, 0.0;
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(6.0), &data, &truth);
  std::vector<Rigid3d> exact;
  for (ElevationSource& s : data.sources) {
    exact.push_back(s.source_from_target);
    s.source_from_target.translation += error.tail<3>();
  }
  ElevationSolverOptions options;
  options.refine_motion = true;
  options.motion_coarsest_level_only = true;
  ElevationSolution solution;
  SolveSummary summary;
  std::string why;
  ASSERT_TRUE(SolveElevation(options, data, &solution, &summary, &why)) << why;
  ASSERT_EQ(solution.motion_posterior.size(), exact.size());
  for (size_t s = 0; s < exact.size(); ++s) {
    const MotionVector after =
        MotionDifference(solution.source_from_target[s], exact[s]);
    EXPECT_LT(std::abs(after[3]), error[3] / 3.0) << "source " << s;
    // The held motions still get their posterior.
    EXPECT_GT(solution.motion_posterior[s].posterior_sigma[3], 0.0);
  }
}

TEST(MotionRefinementTest, OptionsNameTheBadField) {
  ElevationSolverOptions options;
  options.refine_motion = true;
  options.photometric_model = false;  // its own need of the cache comes first
  options.use_warp_cache = false;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("refine_motion"), std::string::npos) << error;
  options = ElevationSolverOptions();
  options.motion_prior_translation_m = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("motion_prior_translation_m"), std::string::npos);
  options = ElevationSolverOptions();
  options.motion_alignment_iterations = -1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("motion_alignment_iterations"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
