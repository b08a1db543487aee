#include "distill/torch_warp.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "distill/triplet_tensors.h"
#include "solver/inverse_warp.h"

namespace fls3d {
namespace {

// 24 range bins x 16 beams over 2-3.536 m, 30° x 14°; `uniform` = false puts
// the beams on a non-uniform table (denser at the centre, as ARIS tables).
SonarGeometry SmallSonar(bool uniform) {
  SonarGeometry g;
  g.num_range_bins = 24;
  g.num_beams = 16;
  if (!uniform) {
    // θ_j = 14° (2v - 1), v = u + 0.1 sin(2πu), u = j / 15: strictly
    // increasing (dv/du >= 1 - 0.2π > 0), spacing from 0.7° to 2.9°.
    for (int j = 0; j < g.num_beams; ++j) {
      const double u = j / (g.num_beams - 1.0);
      const double v = u + 0.1 * std::sin(2.0 * kPi * u);
      g.beam_angles_deg.push_back(14.0 * (2.0 * v - 1.0));
    }
  }
  return g;
}

// A smooth texture in [0.1, 0.9] varying along both axes.
Image Texture(const SonarModel& sonar, double phase) {
  Image image(sonar.rows(), sonar.cols());
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      image(i, j) = static_cast<float>(
          0.5 + 0.3 * std::sin(0.45 * i + phase) * std::cos(0.6 * j - phase) +
          0.1 * std::sin(0.13 * i * j));
    }
  }
  return image;
}

// Uniform elevations in ±0.95 of the aperture bound [rad].
Image RandomElevation(const SonarModel& sonar, unsigned seed) {
  std::mt19937 rng(seed);
  const double bound = 0.95 * sonar.max_elevation_rad();
  std::uniform_real_distribution<double> phi(-bound, bound);
  Image e(sonar.rows(), sonar.cols());
  for (size_t p = 0; p < e.size(); ++p) e.data()[p] = phi(rng);
  return e;
}

// (N, 1, H, W) tensor of N images.
torch::Tensor Stack(const std::vector<Image>& images, torch::Dtype dtype) {
  std::vector<torch::Tensor> planes;
  for (const Image& im : images) {
    planes.push_back(ImageTensor(im));
  }
  return torch::stack(planes).to(dtype);
}

// The two motions of the batch: a roll about x of a few degrees with a
// translation [m], and a smaller one with a yaw.
std::vector<Rigid3d> Motions() {
  return {RigidFromRotationVector(Eigen::Vector3d(DegToRad(4.0), 0.0, 0.0),
                                  Eigen::Vector3d(0.04, -0.03, 0.06)),
          RigidFromRotationVector(
              Eigen::Vector3d(DegToRad(-3.0), DegToRad(0.5), DegToRad(1.5)),
              Eigen::Vector3d(-0.05, 0.02, -0.04))};
}

// Distance of a solver coordinate to the edges of the `inside` test, in the
// test's own units (pixels, rad): where it is tiny, float rounding may flip
// the flag.
double DistanceToInsideEdge(const SonarModel& sonar,
                            const WarpedPixel<double>& w) {
  return std::min(
      {std::abs(w.row + 0.5), std::abs(w.row - (sonar.rows() - 0.5)),
       std::abs(w.col + 0.5), std::abs(w.col - (sonar.cols() - 0.5)),
       std::abs(std::abs(w.elevation_rad) - sonar.max_elevation_rad())});
}

struct Discrepancy {
  double coordinate = 0.0;  // max |row|, |col| difference [px]
  double elevation = 0.0;   // max elevation difference [rad]
  double intensity = 0.0;   // max warped intensity difference
  int inside_flips = 0;     // pixels whose inside flag differs
  int inside = 0;           // pixels inside per the solver
  int beyond_table = 0;     // pixels whose source column extrapolates the
                            // beam table (col < 0 or col > W - 1)
};

// Warps a batch of two sources with the torch warp in `dtype` and compares
// every pixel with InverseWarp::Warp / WarpAndSample.
Discrepancy CompareWithSolver(bool uniform, torch::Dtype dtype) {
  const SonarModel sonar(SmallSonar(uniform));
  const std::vector<Rigid3d> motions = Motions();
  const std::vector<Image> sources = {Texture(sonar, 0.0), Texture(sonar, 1.3)};
  const std::vector<Image> elevations = {RandomElevation(sonar, 7),
                                         RandomElevation(sonar, 8)};
  torch::Tensor rotation, translation;
  if (dtype == torch::kDouble) {
    // MotionTensors rounds to float; a double warp gets the exact motion.
    rotation = torch::empty({2, 3, 3}, torch::kDouble);
    translation = torch::empty({2, 3}, torch::kDouble);
    for (int n = 0; n < 2; ++n) {
      const Eigen::Matrix3d r = motions[n].rotation.toRotationMatrix();
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) rotation[n][a][b] = r(a, b);
        translation[n][a] = motions[n].translation(a);
      }
    }
  } else {
    MotionTensors(motions, &rotation, &translation);
  }
  const TorchSonarWarp warp(sonar);
  const torch::Tensor elevation = Stack(elevations, dtype);
  const torch::Tensor source = Stack(sources, dtype);
  const TorchWarpCoordinates coords =
      warp.Project(elevation, rotation, translation);
  const TorchWarpResult result =
      warp.Warp(elevation, source, rotation, translation);
  const torch::Tensor image = result.image.to(torch::kDouble);
  const torch::Tensor inside = result.inside.to(torch::kDouble);
  const torch::Tensor row = coords.row.to(torch::kDouble);
  const torch::Tensor col = coords.col.to(torch::kDouble);
  const torch::Tensor phi_s = coords.elevation_rad.to(torch::kDouble);
  auto image_a = image.accessor<double, 4>();
  auto inside_a = inside.accessor<double, 4>();
  auto row_a = row.accessor<double, 4>();
  auto col_a = col.accessor<double, 4>();
  auto phi_a = phi_s.accessor<double, 4>();
  Discrepancy d;
  for (int n = 0; n < 2; ++n) {
    const InverseWarp solver(sonar, motions[n]);
    for (int i = 0; i < sonar.rows(); ++i) {
      for (int j = 0; j < sonar.cols(); ++j) {
        double intensity = 0.0;
        WarpedPixel<double> w;
        const bool in = solver.WarpAndSample(
            sources[n], i, j, static_cast<double>(elevations[n](i, j)),
            &intensity, &w);
        d.coordinate =
            std::max({d.coordinate, std::abs(row_a[n][0][i][j] - w.row),
                      std::abs(col_a[n][0][i][j] - w.col)});
        d.elevation = std::max(d.elevation,
                               std::abs(phi_a[n][0][i][j] - w.elevation_rad));
        d.intensity =
            std::max(d.intensity, std::abs(image_a[n][0][i][j] - intensity));
        d.inside += in ? 1 : 0;
        d.beyond_table += (w.col < 0.0 || w.col > sonar.cols() - 1.0) ? 1 : 0;
        if ((inside_a[n][0][i][j] == 1.0) != in) {
          ++d.inside_flips;
          EXPECT_LT(DistanceToInsideEdge(sonar, w), 1e-4)
              << "inside differs far from an edge at " << n << "," << i << ","
              << j;
        }
        EXPECT_TRUE(inside_a[n][0][i][j] == 0.0 || inside_a[n][0][i][j] == 1.0);
      }
    }
  }
  return d;
}

// The float warp against the solver's, on the uniform or the table sonar.
void ExpectFloatWarpMatchesSolver(bool uniform) {
  const Discrepancy d = CompareWithSolver(uniform, torch::kFloat);
  std::cout << (uniform ? "uniform" : "table")
            << " float: max |Δrow|,|Δcol| = " << d.coordinate
            << " px, max |Δφ_s| = " << d.elevation
            << " rad, max |ΔI| = " << d.intensity
            << ", inside flips = " << d.inside_flips << " of " << d.inside
            << " inside, " << d.beyond_table << " beyond the beam table\n";
  EXPECT_LT(d.coordinate, 1e-4);
  EXPECT_LT(d.elevation, 1e-6);
  EXPECT_LT(d.intensity, 1e-4);
  // The motions leave some pixels and keep most: the flag is exercised.
  EXPECT_GT(d.inside, 2 * 24 * 16 / 2);
  EXPECT_LT(d.inside, 2 * 24 * 16);
  EXPECT_GT(d.beyond_table, 0);
}

TEST(TorchWarpTest, MatchesSolverWarpWithUniformBeams) {
  ExpectFloatWarpMatchesSolver(/*uniform=*/true);
}

TEST(TorchWarpTest, MatchesSolverWarpWithNonUniformBeamTable) {
  ExpectFloatWarpMatchesSolver(/*uniform=*/false);
}

TEST(TorchWarpTest, DoubleWarpMatchesSolverToRounding) {
  // The float results above differ from the solver by float rounding only: in
  // double the coordinates agree to ~1e-14 px. The intensities agree to the
  // solver's own float rounding: SampleBilinear takes the differences of
  // neighbouring pixels in float (image(r, c1) - image(r, c0)), ~1e-8 here.
  for (bool uniform : {true, false}) {
    const Discrepancy d = CompareWithSolver(uniform, torch::kDouble);
    std::cout << (uniform ? "uniform" : "table")
              << " double: max |Δrow|,|Δcol| = " << d.coordinate
              << " px, max |ΔI| = " << d.intensity << "\n";
    EXPECT_LT(d.coordinate, 1e-9) << uniform;
    EXPECT_LT(d.intensity, 1e-7) << uniform;
    EXPECT_EQ(d.inside_flips, 0) << uniform;
  }
}

// d(warped intensity)/dφ by autograd against ceres::Jet through the solver's
// WarpAndSample, at inside pixels whose source coordinates are off the
// bilinear patches' seams and off the clamped border.
void CheckGradientAgainstJet(bool uniform) {
  const SonarModel sonar(SmallSonar(uniform));
  const std::vector<Rigid3d> motions = Motions();
  const std::vector<Image> sources = {Texture(sonar, 0.4), Texture(sonar, 2.0)};
  const std::vector<Image> elevations = {RandomElevation(sonar, 11),
                                         RandomElevation(sonar, 12)};
  torch::Tensor rotation, translation;
  MotionTensors(motions, &rotation, &translation);
  const TorchSonarWarp warp(sonar);
  const torch::Tensor elevation =
      Stack(elevations, torch::kFloat).requires_grad_(true);
  const TorchWarpResult result = warp.Warp(
      elevation, Stack(sources, torch::kFloat), rotation, translation);
  // Each warped pixel depends on its own elevation only, so the gradient of
  // the sum is the per-pixel derivative.
  result.image.sum().backward();
  const torch::Tensor grad = elevation.grad().to(torch::kDouble);
  auto grad_a = grad.accessor<double, 4>();
  using Jet = ceres::Jet<double, 1>;
  int checked = 0;
  double max_error = 0.0;
  for (int n = 0; n < 2; ++n) {
    const InverseWarp solver(sonar, motions[n]);
    for (int i = 0; i < sonar.rows(); ++i) {
      for (int j = 0; j < sonar.cols(); ++j) {
        Jet intensity;
        WarpedPixel<Jet> w;
        if (!solver.WarpAndSample(
                sources[n], i, j,
                Jet(static_cast<double>(elevations[n](i, j)), 0), &intensity,
                &w)) {
          continue;
        }
        const double r = w.row.a, c = w.col.a;
        auto off_seam = [](double x, int last) {
          const double f = x - std::floor(x);
          return x > 0.01 && x < last - 0.01 && f > 0.01 && f < 0.99;
        };
        if (!off_seam(r, sonar.rows() - 1) || !off_seam(c, sonar.cols() - 1)) {
          continue;
        }
        const double expected = intensity.v[0];
        const double error = std::abs(grad_a[n][0][i][j] - expected);
        max_error = std::max(max_error, error / (1.0 + std::abs(expected)));
        EXPECT_NEAR(grad_a[n][0][i][j], expected,
                    1e-4 * (1.0 + std::abs(expected)))
            << n << "," << i << "," << j;
        ++checked;
      }
    }
  }
  std::cout << (uniform ? "uniform" : "table")
            << ": max |dI/dφ torch - jet| / (1 + |jet|) = " << max_error
            << " over " << checked << " pixels\n";
  EXPECT_GT(checked, 200);
}

TEST(TorchWarpTest, ElevationGradientMatchesJetWithUniformBeams) {
  CheckGradientAgainstJet(/*uniform=*/true);
}

TEST(TorchWarpTest, ElevationGradientMatchesJetWithNonUniformBeamTable) {
  CheckGradientAgainstJet(/*uniform=*/false);
}

TEST(TorchWarpTest, IdentityMotionReturnsTheSource) {
  const SonarModel sonar(SmallSonar(/*uniform=*/false));
  const TorchSonarWarp warp(sonar);
  const torch::Tensor source =
      Stack({Texture(sonar, 0.0), Texture(sonar, 0.9)}, torch::kFloat);
  torch::Tensor rotation, translation;
  MotionTensors({Rigid3d(), Rigid3d()}, &rotation, &translation);
  // Elevation 0, and any elevation: without motion a point stays on its
  // pixel's arc.
  for (const torch::Tensor& elevation :
       {torch::zeros_like(source),
        Stack({RandomElevation(sonar, 3), RandomElevation(sonar, 4)},
              torch::kFloat)}) {
    const TorchWarpResult result =
        warp.Warp(elevation, source, rotation, translation);
    EXPECT_LT((result.image - source).abs().max().item<double>(), 1e-5);
    EXPECT_EQ(result.inside.min().item<double>(), 1.0);
    EXPECT_FALSE(result.inside.requires_grad());
  }
}

TEST(TorchWarpTest, InsideFlagsPointsOutsideTheFan) {
  const SonarModel sonar(SmallSonar(/*uniform=*/true));
  const TorchSonarWarp warp(sonar);
  // A 40° yaw turns every beam out of the 30° fan.
  torch::Tensor rotation, translation;
  MotionTensors({RigidFromRotationVector(Eigen::Vector3d(0, 0, DegToRad(40.0)),
                                         Eigen::Vector3d::Zero())},
                &rotation, &translation);
  const torch::Tensor elevation = torch::zeros({1, 1, 24, 16});
  const TorchWarpResult result =
      warp.Warp(elevation, torch::ones({1, 1, 24, 16}), rotation, translation);
  EXPECT_EQ(result.inside.max().item<double>(), 0.0);
}

TEST(TorchWarpTest, MotionTensorsHoldTheRotationMatrixAndTranslation) {
  const std::vector<Rigid3d> motions = Motions();
  torch::Tensor rotation, translation;
  MotionTensors(motions, &rotation, &translation);
  ASSERT_EQ(rotation.sizes(), (std::vector<int64_t>{2, 3, 3}));
  ASSERT_EQ(translation.sizes(), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(rotation.scalar_type(), torch::kFloat);
  for (int n = 0; n < 2; ++n) {
    const Eigen::Matrix3d r = motions[n].rotation.toRotationMatrix();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(rotation[n][a][b].item<double>(), r(a, b), 1e-7);
      }
      EXPECT_NEAR(translation[n][a].item<double>(), motions[n].translation(a),
                  1e-7);
    }
  }
}

TEST(TorchWarpTest, RejectsTensorsOfTheWrongShape) {
  const SonarModel sonar(SmallSonar(/*uniform=*/true));
  const TorchSonarWarp warp(sonar);
  torch::Tensor rotation, translation;
  MotionTensors({Rigid3d()}, &rotation, &translation);
  const torch::Tensor good = torch::zeros({1, 1, 24, 16});
  EXPECT_THROW(
      warp.Warp(torch::zeros({1, 1, 16, 24}), good, rotation, translation),
      c10::Error);
  EXPECT_THROW(
      warp.Warp(good, torch::zeros({2, 1, 24, 16}), rotation, translation),
      c10::Error);
  EXPECT_THROW(warp.Warp(good, good, rotation.view({1, 9}), translation),
               c10::Error);
  EXPECT_NO_THROW(warp.Warp(good, good, rotation, translation));
}

}  // namespace
}  // namespace fls3d
