#include "solver/warp_cache.h"

#include <gtest/gtest.h>

#include <memory>

#include "solver/photometric_cost.h"
#include "solver/ssim_cost.h"
#include "test_support/cost_test_util.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

// The cached costs are twins of the autodiff functors: same residuals, same
// Jacobians, at arbitrary elevations.
TEST(WarpCacheTest, CachedCostsEqualTheAutodiffFunctors) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(7.0);
  test_util::MakePlaneTriplet(sonar, roll, &data, &truth);
  std::vector<InverseWarp> warps;
  std::vector<const Image*> images;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
    images.push_back(&s.image);
  }
  // A 3x3 window of pixels with elevations off the truth.
  std::vector<double> phi(9);
  std::vector<WarpCache::Pixel> pixels;
  std::array<int, 9> rows, cols;
  std::array<double, 9> target;
  for (int m = 0; m < 9; ++m) {
    rows[m] = 30 + m / 3 - 1;
    cols[m] = 16 + m % 3 - 1;
    phi[m] = truth(rows[m], cols[m]) + 0.004 * (m - 3);
    target[m] = data.target(rows[m], cols[m]);
    pixels.push_back({rows[m], cols[m], &phi[m]});
  }
  WarpCache cache(&warps, &images, pixels, 2);
  cache.Update();
  const double* params[9];
  for (int m = 0; m < 9; ++m) params[m] = &phi[m];
  for (int s = 0; s < 2; ++s) {
    for (int m = 0; m < 9; ++m) {
      std::unique_ptr<ceres::CostFunction> reference(PhotometricCost::Create(
          &warps[s], images[s], rows[m], cols[m], target[m]));
      const CachedPhotometricCost cached(&cache, cache.Slot(m, s), target[m]);
      double r_ref, r_cached, j_ref, j_cached;
      double* jr[] = {&j_ref};
      double* jc[] = {&j_cached};
      ASSERT_TRUE(reference->Evaluate(&params[m], &r_ref, jr));
      ASSERT_TRUE(cached.Evaluate(&params[m], &r_cached, jc));
      EXPECT_NEAR(r_cached, r_ref, 1e-12);
      EXPECT_NEAR(j_cached, j_ref, 1e-9);
    }
    std::array<int, 9> slots;
    for (int m = 0; m < 9; ++m) slots[m] = cache.Slot(m, s);
    std::unique_ptr<ceres::CostFunction> reference(
        SsimCost::Create(&warps[s], images[s], rows, cols, target, 0.6));
    const CachedSsimCost cached(&cache, slots, target, 0.6);
    double r_ref, r_cached, j_ref[9], j_cached[9];
    double* jr[9];
    double* jc[9];
    for (int m = 0; m < 9; ++m) jr[m] = &j_ref[m], jc[m] = &j_cached[m];
    ASSERT_TRUE(reference->Evaluate(params, &r_ref, jr));
    ASSERT_TRUE(cached.Evaluate(params, &r_cached, jc));
    EXPECT_NEAR(r_cached, r_ref, 1e-12);
    for (int m = 0; m < 9; ++m) EXPECT_NEAR(j_cached[m], j_ref[m], 1e-8) << m;
  }
}

// With unequal elevations, each window sample is the first-order expansion
// of its pixel's warp at the centre's elevation: within second order of the
// true warp at φ_c.
TEST(WarpCacheTest, WindowSamplesApproximateTheWarpAtTheCentreElevation) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(7.0);
  test_util::MakePlaneTriplet(sonar, roll, &data, &truth);
  std::vector<InverseWarp> warps = {
      InverseWarp(sonar, data.sources[0].source_from_target)};
  std::vector<const Image*> images = {&data.sources[0].image};
  std::vector<double> phi(9);
  std::vector<WarpCache::Pixel> pixels;
  std::array<int, 9> window;
  for (int m = 0; m < 9; ++m) {
    const int row = 30 + m / 3 - 1, col = 16 + m % 3 - 1;
    phi[m] = truth(30, 16) + 4e-4 * (m % 3 - 1);  // a small step per beam
    pixels.push_back({row, col, &phi[m]});
    window[m] = m;
  }
  WarpCache cache(&warps, &images, pixels, 1);
  cache.EnableWindows({window});
  cache.Update();
  for (int m = 0; m < 9; ++m) {
    double exact;
    warps[0].WarpAndSample(*images[0], pixels[m].row, pixels[m].col, phi[4],
                           &exact);
    const double approx = cache.window_intensity(cache.WindowSlot(0, 0, m));
    EXPECT_NEAR(approx, exact, 2e-4) << m;
    if (m % 3 == 1) {
      EXPECT_NEAR(approx, exact, 1e-12) << m;  // the centre's own φ
    } else {
      EXPECT_NE(approx, exact) << m;  // an expansion, not the warp itself
    }
  }
}

TEST(WarpCacheTest, CompensationMapsIntensityAndDerivativeAffinely) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Twist(), &data, &truth);
  std::vector<InverseWarp> warps = {
      InverseWarp(sonar, data.sources[0].source_from_target)};
  std::vector<const Image*> images = {&data.sources[0].image};
  double phi = truth(40, 10);
  WarpCache cache(&warps, &images, {{40, 10, &phi}}, 1);
  cache.Update();
  const double raw = cache.intensity(0), raw_d = cache.derivative(0);
  // Two bands over 64 rows: row 40 is in band 1.
  cache.SetCompensation(2, 64, {1.0, 1.5}, {0.0, -0.1});
  EXPECT_NEAR(cache.raw_intensity(0), raw, 1e-15);
  EXPECT_NEAR(cache.intensity(0), 1.5 * raw - 0.1, 1e-12);
  EXPECT_NEAR(cache.derivative(0), 1.5 * raw_d, 1e-12);
}

// The beam pattern's ratio b(φ_t) / b(φ_s) enters the cached intensity, and
// its derivative in φ (through φ_t and the warped φ_s) the cached
// derivative: the photometric residual's Jacobian matches central
// differences of the residual re-evaluated through the cache.
class CacheUpdatingCost : public ceres::SizedCostFunction<1, 1> {
 public:
  CacheUpdatingCost(WarpCache* cache, double* phi, int slot, double target)
      : cache_(cache), phi_(phi), slot_(slot), target_(target) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    *phi_ = parameters[0][0];
    cache_->Update();
    const CachedPhotometricCost cost(cache_, slot_, target_);
    return cost.Evaluate(parameters, residuals, jacobians);
  }

 private:
  WarpCache* cache_;
  double* phi_;
  int slot_;
  double target_;
};

TEST(WarpCacheTest, BeamPatternScalesIntensityAndItsDerivativeIsExact) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  Twist heave;
  heave.translation_m.z() = 0.1;
  test_util::MakePlaneTriplet(sonar, heave, &data, &truth);
  std::vector<InverseWarp> warps;
  std::vector<const Image*> images;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
    images.push_back(&s.image);
  }
  double phi = truth(40, 10) + 0.003;
  WarpCache cache(&warps, &images, {{40, 10, &phi}}, 1);
  cache.Update();
  const double raw = cache.intensity(1);
  BeamPattern beam;
  beam.half_aperture_rad = sonar.max_elevation_rad();
  beam.c1 = 0.3;
  beam.c2 = -2.0;
  cache.SetPhotometricModel({1.0, 1.2}, beam);
  cache.Update();
  const double phi_s = warps[1].Warp(40, 10, phi).elevation_rad;
  EXPECT_GT(std::abs(phi_s - phi), 1e-4);  // the heave changes elevation
  EXPECT_NEAR(cache.raw_intensity(1), raw, 1e-15);
  EXPECT_NEAR(cache.intensity(1), 1.2 * beam.Ratio(phi, phi_s) * raw, 1e-12);
  for (int s = 0; s < 2; ++s) {
    const CacheUpdatingCost cost(&cache, &phi, cache.Slot(0, s),
                                 data.target(40, 10));
    EXPECT_TRUE(test_util::GradientsMatch(cost, {phi}, 1e-6)) << s;
  }
}

}  // namespace
}  // namespace fls3d
