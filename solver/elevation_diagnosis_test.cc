#include "solver/elevation_diagnosis.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>

#include "solver/elevation_objective.h"
#include "solver/photometric_fit.h"
#include "solver/test_scene.h"

namespace fls3d {
namespace {

SonarGeometry Geometry(int rows, int cols) {
  SonarGeometry g;
  g.num_range_bins = rows;
  g.num_beams = cols;
  return g;
}

// The diagnosis's regularization as a residual: sqrt(1e-6 12 s²) /
// aperture φ, so that a problem with it has JᵀJ = JᵀJ_objective +
// 1e-6 12 s² / aperture².
struct PriorCost {
  explicit PriorCost(double weight) : weight(weight) {}
  template <typename T>
  bool operator()(const T* phi, T* residual) const {
    residual[0] = T(weight) * phi[0];
    return true;
  }
  double weight;
};

// The posterior σ by selected inversion equals ceres::Covariance's of the
// same problem (the objective plus the prior residuals) times s².
TEST(ElevationDiagnosisTest, PosteriorSigmaEqualsCeresCovariance) {
  const SonarModel sonar(Geometry(24, 12));
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(8.0);
  testing::MakePlaneTriplet(sonar, roll, &data, &truth);
  DiagnosisOptions options;
  ElevationSolverOptions solver_options;
  ElevationDiagnosis diagnosis;
  std::string error;
  ASSERT_TRUE(DiagnoseElevation(options, solver_options, data, truth,
                                &diagnosis, &error))
      << error;
  ASSERT_GT(diagnosis.num_solved_pixels, 100);

  std::vector<int> index(truth.size(), -1);
  std::vector<double> phi;
  for (size_t p = 0; p < truth.size(); ++p) {
    if (!data.mask[p] || !std::isfinite(truth.data()[p])) continue;
    index[p] = static_cast<int>(phi.size());
    phi.push_back(truth.data()[p]);
  }
  ElevationObjective objective(solver_options, data, index, phi);
  // The diagnosis linearizes the solver's objective, photometric model
  // included (its gain fields fitted at the point).
  std::vector<GainField> gain_fields;
  FitGainFields(solver_options.gain_field, data, objective.warps(),
                &objective.cache(), &gain_fields);
  objective.cache().Update();
  const double s2 = diagnosis.residual_variance * diagnosis.variance_inflation;
  const double aperture = 2.0 * sonar.max_elevation_rad();
  for (double& v : objective.phi()) {
    objective.problem().AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorCost, 1, 1>(
            new PriorCost(std::sqrt(1e-6 * 12.0 * s2) / aperture)),
        nullptr, &v);
  }
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (const double& v : objective.phi()) blocks.emplace_back(&v, &v);
  ASSERT_TRUE(covariance.Compute(blocks, &objective.problem()));
  int checked = 0;
  for (size_t p = 0; p < truth.size(); ++p) {
    if (index[p] < 0) continue;
    double c;
    const double* v = &objective.phi()[index[p]];
    ASSERT_TRUE(covariance.GetCovarianceBlock(v, v, &c));
    const double expected =
        std::min(std::sqrt(s2 * c), diagnosis.rank_threshold_rad);
    EXPECT_NEAR(diagnosis.sigma_rad.data()[p], expected, 1e-5 * expected) << p;
    ++checked;
  }
  EXPECT_EQ(checked, diagnosis.num_solved_pixels);
  // The bounds cap σ at aperture / √12; the data shrink it.
  EXPECT_LT(diagnosis.median_sigma_rad, 0.5 * diagnosis.rank_threshold_rad);
}

// A roll reveals elevation; a sway (t_y) does not (Eq. 11): the data give
// no information and the verdict says so, at the truth and anywhere else.
TEST(ElevationDiagnosisTest, RollIsObservableSwayIsDegenerate) {
  const SonarModel sonar(Geometry(64, 32));
  ElevationProblemData roll_data, sway_data;
  Image truth;
  Twist roll, sway;
  roll.rotation_rad.x() = DegToRad(8.0);
  sway.translation_m.y() = 0.1;
  testing::MakePlaneTriplet(sonar, roll, &roll_data, &truth);
  testing::MakePlaneTriplet(sonar, sway, &sway_data, &truth);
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
  EXPECT_EQ(roll_diagnosis.verdict, "effective");
  EXPECT_GT(roll_diagnosis.observable_fraction, 0.3);
  EXPECT_GT(roll_diagnosis.effective_rank,
            10 * sway_diagnosis.effective_rank + 100);
  EXPECT_TRUE(sway_diagnosis.degenerate);
  EXPECT_EQ(sway_diagnosis.verdict, "degenerate");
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

TEST(ElevationDiagnosisTest, BadInputNamesTheField) {
  const SonarModel sonar(Geometry(24, 12));
  ElevationProblemData data;
  Image truth;
  testing::MakePlaneTriplet(sonar, Twist(), &data, &truth);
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
  EXPECT_EQ(DiagnosisVerdict(options, 0.0), "degenerate");
  EXPECT_EQ(DiagnosisVerdict(options, 0.099), "degenerate");
  EXPECT_EQ(DiagnosisVerdict(options, 0.1), "weak");
  EXPECT_EQ(DiagnosisVerdict(options, 0.399), "weak");
  EXPECT_EQ(DiagnosisVerdict(options, 0.4), "effective");
}

}  // namespace
}  // namespace fls3d
