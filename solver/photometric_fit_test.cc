#include "solver/photometric_fit.h"

#include <gtest/gtest.h>

#include <cmath>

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
