// Warp consistency on simulated pairs: warping the source into the target
// with the TRUE elevation (solver/inverse_warp.h, the paper's Algorithm 1)
// must explain the target better than φ = 0 or -φ for the effective motions
// ωx and tz, and hardly differently for the degenerate tx, ty, ωz (the
// paper's Section III, seen in rendered data).
//
// Two errors are measured over the pixels that every hypothesis keeps in the
// source fan. The plain L1 |I_t - Ĩ_t| (the paper's L1 term), and a locally
// gain-normalized L1 |I_t / m_t - Ĩ_t / m̃_t| with m the mean over a 15 x 5
// pixel window. The second is needed for tz: Lambertian backscatter depends
// on the viewpoint, and a 10 cm heave of a sonar 1 m above the seabed changes
// the grazing angle and with it the brightness by ~17% (smoothly), which
// dominates the plain L1 even at the true elevation. Brightness constancy
// holds only up to such a smooth gain; texture alignment is what φ decides.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "datasets/motion_sampler.h"
#include "datasets/mount.h"
#include "datasets/scene.h"
#include "datasets/sonar_renderer.h"
#include "datasets/terrain.h"
#include "solver/inverse_warp.h"

namespace fls3d {
namespace {

struct Errors {
  double truth = 0.0, zero = 0.0, negated = 0.0;        // plain L1
  double truth_n = 0.0, zero_n = 0.0, negated_n = 0.0;  // gain-normalized
  int pixels = 0;
};

// I / (local mean of I over the `valid` pixels of a 15 x 5 window).
Image LocallyNormalized(const Image& image, const Mask& valid) {
  Image out(image.rows(), image.cols(), 0.0f);
  for (int i = 0; i < image.rows(); ++i) {
    for (int j = 0; j < image.cols(); ++j) {
      double sum = 0.0;
      int n = 0;
      for (int di = -7; di <= 7; ++di) {
        for (int dj = -2; dj <= 2; ++dj) {
          const int r = i + di, c = j + dj;
          if (r < 0 || c < 0 || r >= image.rows() || c >= image.cols())
            continue;
          if (!valid[static_cast<size_t>(r) * image.cols() + c]) continue;
          sum += image(r, c);
          ++n;
        }
      }
      if (n > 0 && sum > 0.0)
        out(i, j) = static_cast<float>(image(i, j) * n / sum);
    }
  }
  return out;
}

class WarpConsistencyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    TerrainOptions terrain;
    terrain.extent_m = 9.0;
    terrain.cell_m = 0.01;
    terrain.relief_m = 0.05;
    AlbedoOptions albedo;
    albedo.grain_size_m = 0.03;
    scene_ =
        new Scene(GenerateTerrain(terrain, 301), AlbedoTexture(albedo, 301));
    geometry_.num_range_bins = 256;
    geometry_.num_beams = 64;
    mount_ = FitMount(geometry_);
    target_pose_ =
        MountedPose(mount_, 3.0, 4.5, 0.0, scene_->terrain().Height(5.5, 4.5));
    target_ = new RenderedFrame;
    RenderSonarFrame(*scene_, SonarModel(geometry_), target_pose_, Options(),
                     target_);
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete target_;
  }
  static RendererOptions Options() {
    RendererOptions options;
    options.elevation_rays = 384;
    options.azimuth_subsamples = 2;
    return options;
  }

  // δ: the source's pose in the target frame (motion_sampler.h).
  static Errors Measure(const Eigen::Vector3d& rotation_deg,
                        const Eigen::Vector3d& translation_m) {
    const SonarModel sonar(geometry_);
    const Rigid3d delta =
        RigidFromRotationVector(rotation_deg * (kPi / 180.0), translation_m);
    RenderedFrame source;
    RenderSonarFrame(*scene_, sonar, target_pose_ * delta, Options(), &source);
    const InverseWarp warp(
        sonar, SourceFromTarget(target_pose_ * delta, target_pose_));
    Image zero(sonar.rows(), sonar.cols(), 0.0f),
        negated = target_->elevation_rad;
    for (size_t k = 0; k < negated.size(); ++k) negated.data()[k] *= -1.0f;
    Image s_truth, s_zero, s_negated;
    Mask v_truth, v_zero, v_negated;
    WarpImage(warp, source.intensity, target_->elevation_rad, &s_truth,
              &v_truth);
    WarpImage(warp, source.intensity, zero, &s_zero, &v_zero);
    WarpImage(warp, source.intensity, negated, &s_negated, &v_negated);
    // Signal pixels with truth that all three hypotheses keep in the fan.
    Mask common(zero.rows(), zero.cols());
    for (size_t k = 0; k < zero.size(); ++k) {
      common[k] = target_->intensity.data()[k] > 0.01f && v_truth[k] &&
                  v_zero[k] && v_negated[k];
    }
    const Image n_target = LocallyNormalized(target_->intensity, common);
    const Image n_truth = LocallyNormalized(s_truth, common);
    const Image n_zero = LocallyNormalized(s_zero, common);
    const Image n_negated = LocallyNormalized(s_negated, common);
    Errors e;
    for (size_t k = 0; k < zero.size(); ++k) {
      if (!common[k]) continue;
      const double t = target_->intensity.data()[k], tn = n_target.data()[k];
      e.truth += std::abs(t - s_truth.data()[k]);
      e.zero += std::abs(t - s_zero.data()[k]);
      e.negated += std::abs(t - s_negated.data()[k]);
      e.truth_n += std::abs(tn - n_truth.data()[k]);
      e.zero_n += std::abs(tn - n_zero.data()[k]);
      e.negated_n += std::abs(tn - n_negated.data()[k]);
      ++e.pixels;
    }
    for (double* v :
         {&e.truth, &e.zero, &e.negated, &e.truth_n, &e.zero_n, &e.negated_n}) {
      *v /= std::max(e.pixels, 1);
    }
    std::cout << "  over " << e.pixels << " pixels: L1 true " << e.truth
              << ", phi=0 " << e.zero << ", -phi " << e.negated
              << "; gain-normalized L1 true " << e.truth_n << ", phi=0 "
              << e.zero_n << ", -phi " << e.negated_n << "\n";
    return e;
  }

  // The true elevation explains the target best, by a clear margin once the
  // smooth view-dependent gain is discounted.
  static void ExpectEffective(const Errors& e) {
    ASSERT_GT(e.pixels, 5000);
    EXPECT_LT(e.truth, e.zero);
    EXPECT_LT(e.truth, e.negated);
    EXPECT_LT(e.truth_n, 0.7 * e.zero_n);
    EXPECT_LT(e.truth_n, 0.7 * e.negated_n);
  }
  // Elevation hardly matters: within 3% for either error.
  static void ExpectDegenerate(const Errors& e) {
    ASSERT_GT(e.pixels, 5000);
    EXPECT_NEAR(e.zero, e.truth, 0.03 * e.truth);
    EXPECT_NEAR(e.negated, e.truth, 0.03 * e.truth);
    EXPECT_NEAR(e.zero_n, e.truth_n, 0.03 * e.truth_n);
    EXPECT_NEAR(e.negated_n, e.truth_n, 0.03 * e.truth_n);
  }

  static Scene* scene_;
  static SonarGeometry geometry_;
  static Mount mount_;
  static Rigid3d target_pose_;
  static RenderedFrame* target_;
};

Scene* WarpConsistencyTest::scene_ = nullptr;
SonarGeometry WarpConsistencyTest::geometry_;
Mount WarpConsistencyTest::mount_;
Rigid3d WarpConsistencyTest::target_pose_;
RenderedFrame* WarpConsistencyTest::target_ = nullptr;

TEST_F(WarpConsistencyTest, RollWx) {
  ExpectEffective(Measure(Eigen::Vector3d(7.0, 0, 0), Eigen::Vector3d::Zero()));
}
TEST_F(WarpConsistencyTest, HeaveTz) {
  ExpectEffective(
      Measure(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.10)));
}
TEST_F(WarpConsistencyTest, SurgeTxIsDegenerate) {
  ExpectDegenerate(
      Measure(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.10, 0, 0)));
}
TEST_F(WarpConsistencyTest, SwayTyIsDegenerate) {
  ExpectDegenerate(
      Measure(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0.10, 0)));
}
TEST_F(WarpConsistencyTest, YawWzIsDegenerate) {
  ExpectDegenerate(
      Measure(Eigen::Vector3d(0, 0, 7.0), Eigen::Vector3d::Zero()));
}

}  // namespace
}  // namespace fls3d
