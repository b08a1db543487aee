#include "io/pictures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fls3d {
namespace {

TEST(PicturesTest, FanViewPlacesBeamsByAzimuth) {
  SonarGeometry g;
  g.num_range_bins = 40;
  g.num_beams = 20;
  const SonarModel sonar(g);
  // Left half of the beams dark, right half bright.
  Image polar(40, 20, 0.0f);
  for (int i = 0; i < 40; ++i) {
    for (int j = 10; j < 20; ++j) polar(i, j) = 1.0f;
  }
  const Image fan = FanView(sonar, polar, 200);
  ASSERT_EQ(fan.cols(), 200);
  ASSERT_GT(fan.rows(), 10);
  // Near the top centre row: positive azimuth (y > 0) is to the right.
  const int v = 2;
  EXPECT_NEAR(fan(v, 60), 0.0f, 1e-6);
  EXPECT_NEAR(fan(v, 140), 1.0f, 1e-6);
  // Corners outside the fan are NaN.
  EXPECT_TRUE(std::isnan(fan(fan.rows() - 1, 0)));
}

TEST(PicturesTest, PicturesHaveConsistentSizes) {
  Image values(30, 10, 0.5f);
  values(0, 0) = std::nanf("");
  const Picture grey = GreyPicture(values);
  EXPECT_EQ(grey.rows, 30);
  EXPECT_EQ(grey.bgr.size(), 30u * 10u * 3u);
  EXPECT_EQ(grey.bgr[3], 128);  // 0.5 -> 128
  const Picture colour = ColourPicture(values, 0.0, 1.0, "rad");
  EXPECT_GE(colour.cols, 10 + 16);
  EXPECT_EQ(colour.bgr.size(),
            static_cast<size_t>(colour.rows) * colour.cols * 3);
  const Picture both = Montage({grey, colour}, {"a", "b"});
  EXPECT_GT(both.cols, grey.cols + colour.cols);
  const Picture plot = LinePlot(
      "t", "x", "y", {{"s", {0, 1, 2}, {0, 1, 4}, false}}, {{"rho", 0.5}});
  EXPECT_EQ(plot.bgr.size(), static_cast<size_t>(plot.rows) * plot.cols * 3);
}

TEST(PicturesTest, WritePictureRejectsInconsistentPictures) {
  Picture broken;
  broken.rows = 2;
  broken.cols = 2;
  std::string error;
  EXPECT_FALSE(
      WritePicture(::testing::TempDir() + "/broken.png", broken, &error));
  EXPECT_NE(error.find("broken.png"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
