#include "solver/photometric_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/elevation_objective.h"
#include "solver/elevation_solver.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

using test_util::Roll;
using test_util::SmallSonar;

// The truth explains a noise-free plane triplet; the same truth against
// sources of another scene (the images do not belong together) is flagged.
TEST(PhotometricFitTest, TruthFitsAndForeignSourcesDoNot) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  const PhotometricFitOptions options;
  const GainFieldOptions gains;
  const PhotometricFit good =
      AssessPhotometricFit(options, &gains, data, truth);
  EXPECT_GT(good.num_pixels, 1000);
  EXPECT_FALSE(good.poor) << good.scale_ratio << " " << good.flat_share;
  EXPECT_LT(good.flat_share, 0.3);

  // Sources mirrored in azimuth: same statistics, wrong geometry.
  for (ElevationSource& s : data.sources) {
    Image mirrored = s.image;
    for (int i = 0; i < mirrored.rows(); ++i) {
      for (int j = 0; j < mirrored.cols(); ++j) {
        mirrored(i, j) = s.image(i, mirrored.cols() - 1 - j);
      }
    }
    s.image = mirrored;
  }
  const PhotometricFit bad = AssessPhotometricFit(options, &gains, data, truth);
  EXPECT_TRUE(bad.poor) << bad.scale_ratio << " " << bad.flat_share;
  EXPECT_GT(bad.residual_scale, 2.0 * good.residual_scale);
}

// With the compensation on, the gain fields multiply the compensated
// intensities, so they are fitted to those: sources 25% brighter everywhere
// end up matching the target once (a ratio ~1), not corrected twice (~0.8).
TEST(PhotometricFitTest, GainFieldsOnTopOfTheCompensationCorrectOnce) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  for (ElevationSource& s : data.sources) {
    for (size_t p = 0; p < s.image.size(); ++p) s.image.data()[p] *= 1.25f;
  }
  ElevationSolverOptions options;
  options.photometric_compensation = true;
  UnknownIndex index;
  std::vector<double> phi;
  test_util::UnknownsAtTruth(data, truth, &index, &phi);
  ElevationObjective objective(options, data, index, phi);
  objective.FitCompensation();
  std::vector<GainField> fields;
  FitGainFields(options.gain_field, data, objective.warps(), &objective.cache(),
                &fields);
  WarpCache& cache = objective.cache();
  cache.Update();
  std::vector<double> ratio;
  for (int v = 0; v < cache.num_pixels(); ++v) {
    const WarpCache::Pixel& p = cache.pixel(v);
    const double y = data.target(p.row, p.col);
    for (int s = 0; s < cache.num_sources(); ++s) {
      if (y > 0.05 && cache.raw_intensity(cache.Slot(v, s)) > 0.05) {
        ratio.push_back(cache.intensity(cache.Slot(v, s)) / y);
      }
    }
  }
  ASSERT_GT(ratio.size(), 1000u);
  std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2,
                   ratio.end());
  EXPECT_NEAR(ratio[ratio.size() / 2], 1.0, 0.03);
}

TEST(PhotometricFitTest, VerdictNeverEffectiveWhenPoor) {
  PhotometricFit fit;
  fit.poor = true;
  EXPECT_EQ(VerdictWithFit(FrameVerdict::kEffective, fit),
            FrameVerdict::kUnexplained);
  EXPECT_EQ(VerdictWithFit(FrameVerdict::kWeak, fit),
            FrameVerdict::kUnexplained);
  EXPECT_EQ(VerdictWithFit(FrameVerdict::kDegenerate, fit),
            FrameVerdict::kDegenerate);
  fit.poor = false;
  EXPECT_EQ(VerdictWithFit(FrameVerdict::kEffective, fit),
            FrameVerdict::kEffective);
}

TEST(PhotometricFitTest, CheckNamesTheField) {
  PhotometricFitOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.max_flat_share = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("max_flat_share"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
