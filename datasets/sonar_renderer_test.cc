#include "datasets/sonar_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "datasets/mount.h"
#include "datasets/scene.h"
#include "datasets/terrain.h"

namespace fls3d {
namespace {

SonarGeometry SmallSonar() {
  SonarGeometry g;  // ARIS-like ranges and apertures, fewer pixels
  g.num_range_bins = 256;
  g.num_beams = 32;
  return g;
}

Scene FlatScene(double extent_m = 8.0, double reflectivity = 0.5) {
  TerrainOptions terrain;
  terrain.noise = "flat";
  terrain.extent_m = extent_m;
  terrain.cell_m = 0.02;
  AlbedoOptions albedo;
  albedo.mean = reflectivity;
  albedo.patch_amplitude = 0.0;
  albedo.grain_amplitude = 0.0;
  return Scene(GenerateTerrain(terrain, 1), AlbedoTexture(albedo, 1));
}

RendererOptions FastOptions() {
  RendererOptions options;
  options.elevation_rays = 256;
  options.azimuth_subsamples = 2;
  return options;
}

TEST(SonarRendererTest, FlatSeabedMatchesClosedFormElevation) {
  const SonarGeometry geometry = SmallSonar();
  const SonarModel sonar(geometry);
  const Mount mount = FitMount(geometry, 0.9);
  const Scene scene = FlatScene();
  RenderedFrame frame;
  RenderSonarFrame(scene, sonar, MountedPose(mount, 2.0, 4.0, 0.0, 0.0),
                   FastOptions(), &frame);
  // Over a flat seabed every pixel sees one elevation. In the boresight plane
  // it is the closed form asin(h/r) - tilt (φ positive down here);
  // off axis the pitched sonar sees it at the exact form of mount.h.
  int checked = 0;
  double max_error_deg = 0.0;
  for (int i = 0; i < sonar.rows(); ++i) {
    const double r = sonar.RangeOfRow(static_cast<double>(i));
    const double boresight =
        std::asin(mount.height_m / r) - DegToRad(mount.tilt_deg);
    EXPECT_NEAR(FlatSeabedElevation(mount, r, 0.0), boresight, 1e-12);
    for (int j = sonar.cols() / 2 - 1; j <= sonar.cols() / 2; ++j) {
      // The two centre beams are 0.47° off axis: the closed form holds to
      // within 0.01°.
      EXPECT_NEAR(RadToDeg(frame.elevation_rad(i, j)), RadToDeg(boresight),
                  0.01)
          << "row " << i;
    }
    for (int j = 0; j < sonar.cols(); ++j) {
      const double expected =
          FlatSeabedElevation(mount, r, sonar.beam_azimuths_rad()[j]);
      ASSERT_TRUE(std::isfinite(frame.elevation_rad(i, j))) << i << "," << j;
      ASSERT_GT(frame.intensity(i, j), 0.0f) << i << "," << j;
      // Off axis, the near seabed lies at the aperture edge, where a bin is
      // only partly ensonified: compare pixels 0.2° inside the aperture.
      if (std::abs(expected) > sonar.max_elevation_rad() - DegToRad(0.2))
        continue;
      ++checked;
      max_error_deg =
          std::max(max_error_deg,
                   std::abs(RadToDeg(frame.elevation_rad(i, j) - expected)));
      // One surface: the spread is the sub-bin extent, far below a degree.
      EXPECT_LT(RadToDeg(frame.elevation_spread_rad(i, j)), 0.05);
    }
  }
  EXPECT_GT(checked, 0.95 * sonar.rows() * sonar.cols());
  EXPECT_LT(max_error_deg, 0.02);
}

TEST(SonarRendererTest, FlatSeabedHasNoStripesAndPhysicalFalloff) {
  const SonarGeometry geometry = SmallSonar();
  const SonarModel sonar(geometry);
  const Mount mount = FitMount(geometry, 0.9);
  RenderedFrame frame;
  RendererOptions options = FastOptions();
  options.absorption_db_per_m = 0.0;
  RenderSonarFrame(FlatScene(), sonar, MountedPose(mount, 2.0, 4.0, 0.0, 0.0),
                   options, &frame);
  const int j = sonar.cols() / 2;
  // Closed form (header): I = gain μ cos α (dΩ/dr)/Δθ r^(tvg-2) with, on a
  // flat seabed at grazing angle g (sin g = h / r), cos α = sin g and
  // dΩ/(dr dθ) = cos φ |dφ/dr| = cos φ h / (r² cos g).
  for (int i = 2; i < sonar.rows() - 2; ++i) {
    const double r = sonar.RangeOfRow(static_cast<double>(i));
    const double sin_g = mount.height_m / r;
    const double cos_g = std::sqrt(1.0 - sin_g * sin_g);
    const double phi = FlatSeabedElevation(mount, r);
    const double expected = options.gain * 0.5 * sin_g * std::cos(phi) *
                            mount.height_m / (r * r * cos_g);
    EXPECT_NEAR(frame.intensity(i, j), expected, 0.01 * expected)
        << "row " << i;
    // No stripes: neighbouring bins differ only by the smooth falloff.
    EXPECT_NEAR(frame.intensity(i, j), frame.intensity(i + 1, j),
                0.02 * frame.intensity(i, j))
        << "row " << i;
  }
  // Brighter near range than far range: physics, not a per-frame normalization.
  EXPECT_GT(frame.intensity(2, j), 3.0 * frame.intensity(sonar.rows() - 3, j));
}

// The vertical beam pattern weights each bin by exp(-φ²/(2σ²)) of its
// elevation: on a flat seabed, bin by bin, against the uniform pattern.
TEST(SonarRendererTest, VerticalBeamPatternDimsByElevation) {
  const SonarGeometry geometry = SmallSonar();
  const SonarModel sonar(geometry);
  const Mount mount = FitMount(geometry, 0.9);
  const Rigid3d pose = MountedPose(mount, 2.0, 4.0, 0.0, 0.0);
  RendererOptions options = FastOptions();
  RenderedFrame uniform, patterned;
  RenderSonarFrame(FlatScene(), sonar, pose, options, &uniform);
  options.vertical_beam_sigma_deg = 3.0;
  RenderSonarFrame(FlatScene(), sonar, pose, options, &patterned);
  const int j = sonar.cols() / 2;
  int checked = 0;
  for (int i = 2; i < sonar.rows() - 2; ++i) {
    if (!(uniform.intensity(i, j) > 0.01)) continue;
    const double u = uniform.elevation_rad(i, j) / DegToRad(3.0);
    EXPECT_NEAR(patterned.intensity(i, j) / uniform.intensity(i, j),
                std::exp(-0.5 * u * u), 0.03)
        << "row " << i;
    ++checked;
  }
  EXPECT_GT(checked, sonar.rows() / 2);
}

TEST(SonarRendererTest, BoxCastsShadowOfPredictedLength) {
  SonarGeometry geometry = SmallSonar();
  geometry.num_range_bins = 512;  // 3 mm bins, as the ARIS
  const SonarModel sonar(geometry);
  const Mount mount = FitMount(geometry, 0.9);
  Scene scene = FlatScene();
  // A box 1 m wide across the centre beams, 0.3 m deep, 0.15 m high, whose
  // near face is 2.2 m ahead of the sonar (horizontally).
  const double x_sonar = 2.0, y_sonar = 4.0;
  const double near_x = 2.2, depth = 0.3, height = 0.15;
  scene.AddObjectOnSeabed(SceneObject::Kind::kBox, x_sonar + near_x + depth / 2,
                          y_sonar, Eigen::Vector3d(depth, 1.0, height), 0.0,
                          0.8);
  RenderedFrame frame;
  const RendererOptions options;  // the defaults: 512 elevation rays
  RenderSonarFrame(scene, sonar, MountedPose(mount, x_sonar, y_sonar, 0.0, 0.0),
                   options, &frame);
  // Along the boresight: the last echo from the box is its far top edge, at
  // range sqrt(x_far² + (h - b)²); the ground is hidden up to the grazing ray
  // over that edge, x_end = x_far h / (h - b), i.e. range sqrt(x_end² + h²).
  const double h = mount.height_m;
  const double x_far = near_x + depth;
  const double r_start = std::hypot(x_far, h - height);
  const double r_end = std::hypot(x_far * h / (h - height), h);
  for (int j = sonar.cols() / 2 - 1; j <= sonar.cols() / 2; ++j) {
    int first = -1, last = -1;
    for (int i = 0; i < sonar.rows(); ++i) {
      if (frame.intensity(i, j) == 0.0f) {
        if (first < 0) first = i;
        last = i;
      } else if (first >= 0) {
        break;  // the first zero run only
      }
    }
    ASSERT_GE(first, 0) << "no shadow in beam " << j;
    // Every pixel of the run is a real shadow (no energy, no ground truth).
    for (int i = first; i <= last; ++i) {
      EXPECT_TRUE(std::isnan(frame.elevation_rad(i, j)));
    }
    const double measured_start =
        sonar.geometry().range_min_m + first * sonar.range_resolution_m();
    const double measured_end =
        sonar.geometry().range_min_m + (last + 1) * sonar.range_resolution_m();
    // The shadow edge on the ground is resolved to one elevation-ray step,
    // which there moves the range by r dφ / tan(g) (g = grazing angle), plus
    // one range bin of quantization.
    const double d_phi =
        2.0 * sonar.max_elevation_rad() / options.elevation_rays;
    const double grazing_end = std::asin(h / r_end);
    const double tolerance =
        r_end * d_phi / std::tan(grazing_end) + sonar.range_resolution_m();
    EXPECT_NEAR(measured_start, r_start, 2.0 * sonar.range_resolution_m());
    EXPECT_NEAR(measured_end, r_end, tolerance);
    EXPECT_NEAR(measured_end - measured_start, r_end - r_start, tolerance);
    EXPECT_GT(r_end - r_start, 0.4);  // a long shadow, ~150 bins
  }
}

TEST(SonarRendererTest, OutputDoesNotDependOnThreadCount) {
  const SonarGeometry geometry = SmallSonar();
  const SonarModel sonar(geometry);
  TerrainOptions terrain;
  terrain.extent_m = 8.0;
  terrain.cell_m = 0.02;
  terrain.relief_m = 0.08;
  Scene scene(GenerateTerrain(terrain, 7, 1),
              AlbedoTexture(AlbedoOptions(), 7));
  scene.AddObjectOnSeabed(SceneObject::Kind::kRock, 4.5, 4.2,
                          Eigen::Vector3d(0.2, 0.15, 0.12), 0.3, 0.9);
  EXPECT_EQ(GenerateTerrain(terrain, 7, 1).max_height_m(),
            GenerateTerrain(terrain, 7, 2).max_height_m());
  const Rigid3d pose = MountedPose(FitMount(geometry), 2.0, 4.0, 0.1, 0.0);
  RenderedFrame one, two;
  RendererOptions options = FastOptions();
  options.num_threads = 1;
  RenderSonarFrame(scene, sonar, pose, options, &one);
  options.num_threads = 2;
  RenderSonarFrame(scene, sonar, pose, options, &two);
  ASSERT_EQ(one.intensity.values(), two.intensity.values());
  for (size_t k = 0; k < one.elevation_rad.size(); ++k) {
    const float a = one.elevation_rad.data()[k],
                b = two.elevation_rad.data()[k];
    ASSERT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << k;
  }
}

TEST(SonarRendererTest, OptionsCheckNamesTheField) {
  RendererOptions options;
  options.elevation_rays = 1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("elevation_rays"), std::string::npos) << error;
  options = RendererOptions();
  options.min_graze_deg = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("min_graze_deg"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
