#include "solver/bilinear_sampler.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace fls3d {
namespace {

Image Ramp() {
  Image image(4, 5);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 5; ++j) image(i, j) = 0.1f * i + 0.01f * j * j;
  }
  return image;
}

TEST(BilinearSamplerTest, ExactAtPixelCentres) {
  const Image image = Ramp();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_FLOAT_EQ(SampleBilinear(image, double(i), double(j)), image(i, j));
    }
  }
}

TEST(BilinearSamplerTest, InterpolatesLinearlyBetweenCentres) {
  const Image image = Ramp();
  const double v = SampleBilinear(image, 1.25, 2.5);
  const double top = image(1, 2) + 0.5 * (image(1, 3) - image(1, 2));
  const double bottom = image(2, 2) + 0.5 * (image(2, 3) - image(2, 2));
  EXPECT_NEAR(v, top + 0.25 * (bottom - top), 1e-7);
}

TEST(BilinearSamplerTest, ClampsToTheBorder) {
  const Image image = Ramp();
  EXPECT_FLOAT_EQ(SampleBilinear(image, -0.5, -0.5), image(0, 0));
  EXPECT_FLOAT_EQ(SampleBilinear(image, 3.5, 4.5), image(3, 4));
  EXPECT_FLOAT_EQ(SampleBilinear(image, 3.0, 4.0), image(3, 4));
}

TEST(BilinearSamplerTest, JetDerivativesMatchFiniteDifferences) {
  const Image image = Ramp();
  using Jet = ceres::Jet<double, 2>;
  const double row = 1.3, col = 2.7, h = 1e-6;
  const Jet v = SampleBilinear(image, Jet(row, 0), Jet(col, 1));
  const double d_row = (SampleBilinear(image, row + h, col) -
                        SampleBilinear(image, row - h, col)) /
                       (2 * h);
  const double d_col = (SampleBilinear(image, row, col + h) -
                        SampleBilinear(image, row, col - h)) /
                       (2 * h);
  EXPECT_NEAR(v.a, SampleBilinear(image, row, col), 1e-15);
  EXPECT_NEAR(v.v[0], d_row, 1e-6);
  EXPECT_NEAR(v.v[1], d_col, 1e-6);
}

}  // namespace
}  // namespace fls3d
