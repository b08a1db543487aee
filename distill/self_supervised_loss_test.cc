#include "distill/self_supervised_loss.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "distill/torch_warp.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"
#include "solver/ssim.h"

namespace fls3d {
namespace {

constexpr double kBound = 0.12;  // max_elevation_rad [rad]

// A (1, 1, H, W) double tensor from row-major values.
torch::Tensor Tensor2d(int rows, int cols, const std::vector<double>& values) {
  return torch::tensor(values, torch::kDouble).view({1, 1, rows, cols});
}

TorchWarpResult Warped(const torch::Tensor& image,
                       const torch::Tensor& inside) {
  TorchWarpResult w;
  w.image = image;
  w.inside = inside;
  return w;
}

SelfSupervisedLossOptions Options(double beta, double lambda_r,
                                  double lambda_s) {
  SelfSupervisedLossOptions o;
  o.beta = beta;
  o.lambda_r = lambda_r;
  o.lambda_s = lambda_s;
  return o;
}

TEST(SelfSupervisedLossTest, IdenticalImagesHaveNoReconstructionLoss) {
  torch::manual_seed(1);
  const torch::Tensor target = torch::rand({2, 1, 6, 5}, torch::kDouble);
  const torch::Tensor ones = torch::ones_like(target);
  for (double beta : {0.0, 0.3, 1.0}) {
    const SelfSupervisedLossTerms terms = SelfSupervisedLoss(
        target, ones, {Warped(target.clone(), ones)}, torch::zeros_like(target),
        kBound, Options(beta, 2.0, 1.0));
    EXPECT_NEAR(terms.reconstruction.item<double>(), 0.0, 1e-12) << beta;
  }
  // A different image does cost something, so the zero above can fail.
  const SelfSupervisedLossTerms other = SelfSupervisedLoss(
      target, ones, {Warped(1.0 - target, ones)}, torch::zeros_like(target),
      kBound, SelfSupervisedLossOptions());
  EXPECT_GT(other.reconstruction.item<double>(), 0.05);
}

TEST(SelfSupervisedLossTest, ConstantElevationIsSmooth) {
  torch::manual_seed(2);
  const torch::Tensor target = torch::rand({1, 1, 5, 4}, torch::kDouble);
  const torch::Tensor mask = torch::ones_like(target);
  const SelfSupervisedLossTerms flat =
      SelfSupervisedLoss(target, mask, {}, torch::full_like(target, 0.07),
                         kBound, SelfSupervisedLossOptions());
  EXPECT_EQ(flat.smoothness.item<double>(), 0.0);
  const SelfSupervisedLossTerms ramp = SelfSupervisedLoss(
      target, mask, {},
      0.01 * torch::arange(20, torch::kDouble).view({1, 1, 5, 4}), kBound,
      SelfSupervisedLossOptions());
  EXPECT_GT(ramp.smoothness.item<double>(), 0.0);
}

TEST(SelfSupervisedLossTest, L1ReconstructionByHand) {
  // 2x2 images, β = 0: the mean of |I_t - Ĩ| over (pixel, source) pairs with
  // mask * inside = 1.
  const torch::Tensor target = Tensor2d(2, 2, {0.2, 0.4, 0.6, 0.8});
  const torch::Tensor mask = Tensor2d(2, 2, {1, 1, 1, 0});
  // Source a: |diff| = 0.1, 0.3, 0.2, (0.5 masked out); pixel 1 not inside.
  const TorchWarpResult a = Warped(Tensor2d(2, 2, {0.3, 0.1, 0.4, 0.3}),
                                   Tensor2d(2, 2, {1, 0, 1, 1}));
  // Source b: |diff| = 0.05, 0.1, 0.6, 0.2; all inside.
  const TorchWarpResult b = Warped(Tensor2d(2, 2, {0.25, 0.5, 0.0, 1.0}),
                                   Tensor2d(2, 2, {1, 1, 1, 1}));
  // Seen pairs: a0 0.1, a2 0.2, b0 0.05, b1 0.1, b2 0.6 -> 1.05 / 5.
  const double expected = (0.1 + 0.2 + 0.05 + 0.1 + 0.6) / 5.0;
  const SelfSupervisedLossTerms terms =
      SelfSupervisedLoss(target, mask, {a, b}, torch::zeros_like(target),
                         kBound, Options(0.0, 2.0, 1.0));
  EXPECT_NEAR(terms.reconstruction.item<double>(), expected, 1e-12);
  // Constant elevation: the total is λr L_r.
  EXPECT_NEAR(terms.total.item<double>(), 2.0 * expected, 1e-12);
}

TEST(SelfSupervisedLossTest, SmoothnessByHand) {
  // 2x3, mask without pixel (1, 2). E = φ / (2 kBound).
  const torch::Tensor target = Tensor2d(2, 3, {0.0, 0.5, 0.5, 0.2, 0.2, 0.9});
  const torch::Tensor mask = Tensor2d(2, 3, {1, 1, 1, 1, 1, 0});
  const double a = 2.0 * kBound;
  const std::vector<double> phi = {0.00, 0.03, 0.03, -0.02, 0.01, 0.10};
  const torch::Tensor elevation = Tensor2d(2, 3, phi);
  auto term = [&](int p, int q) {
    const std::vector<double> i = {0.0, 0.5, 0.5, 0.2, 0.2, 0.9};
    return std::abs(phi[p] - phi[q]) / a * std::exp(-std::abs(i[p] - i[q]));
  };
  // Range steps (down a column): (0,3) (1,4); (2,5) leaves the mask.
  // Azimuth steps (along a row): (0,1) (1,2) (3,4); (4,5) leaves the mask.
  const double sum =
      term(0, 3) + term(1, 4) + term(0, 1) + term(1, 2) + term(3, 4);
  const double expected = sum / 5.0;  // five mask pixels
  const SelfSupervisedLossTerms terms = SelfSupervisedLoss(
      target, mask, {}, elevation, kBound, Options(0.3, 2.0, 1.5));
  EXPECT_NEAR(terms.smoothness.item<double>(), expected, 1e-12);
  EXPECT_NEAR(terms.total.item<double>(), 1.5 * expected, 1e-12);
}

TEST(SelfSupervisedLossTest, SsimTermMatchesTheSolversSsim) {
  // β = 1 and one mask pixel: L_r = (1 - SSIM) / 2 of that pixel's window.
  torch::manual_seed(3);
  const int rows = 5, cols = 6;
  const torch::Tensor target = torch::rand({1, 1, rows, cols}, torch::kDouble);
  const torch::Tensor warped = torch::rand({1, 1, rows, cols}, torch::kDouble);
  auto t = target.accessor<double, 4>();
  auto w = warped.accessor<double, 4>();
  // Reflection about the border pixel: index -1 -> 1, n -> n - 2.
  auto reflect = [](int k, int n) {
    return k < 0 ? -k : (k >= n ? 2 * (n - 1) - k : k);
  };
  for (const auto& [pi, pj] : std::vector<std::pair<int, int>>{
           {2, 3}, {1, 1}, {0, 0}, {4, 5}, {0, 3}}) {
    double x[9], y[9];
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        const int k = (di + 1) * 3 + (dj + 1);
        const int i = reflect(pi + di, rows), j = reflect(pj + dj, cols);
        x[k] = t[0][0][i][j];
        y[k] = w[0][0][i][j];
      }
    }
    const double expected = (1.0 - Ssim(x, y, 9)) / 2.0;
    torch::Tensor mask = torch::zeros_like(target);
    mask[0][0][pi][pj] = 1.0;
    const SelfSupervisedLossTerms terms = SelfSupervisedLoss(
        target, mask, {Warped(warped, torch::ones_like(target))},
        torch::zeros_like(target), kBound, Options(1.0, 1.0, 1.0));
    EXPECT_NEAR(terms.reconstruction.item<double>(), expected, 1e-12)
        << pi << "," << pj;
    EXPECT_GT(expected, 0.01);
  }
}

TEST(SelfSupervisedLossTest, NoSeenPixelGivesZeroNotNan) {
  torch::manual_seed(4);
  const torch::Tensor target = torch::rand({2, 1, 4, 4});
  const torch::Tensor elevation =
      (0.05 * torch::randn({2, 1, 4, 4})).requires_grad_(true);
  const torch::Tensor warped = target * (1.0 + elevation);
  const SelfSupervisedLossTerms terms =
      SelfSupervisedLoss(target, torch::ones_like(target),
                         {Warped(warped, torch::zeros_like(target)),
                          Warped(warped, torch::zeros_like(target))},
                         elevation, kBound, SelfSupervisedLossOptions());
  EXPECT_EQ(terms.reconstruction.item<double>(), 0.0);
  EXPECT_TRUE(std::isfinite(terms.total.item<double>()));
  terms.total.backward();
  EXPECT_TRUE(torch::isfinite(elevation.grad()).all().item<bool>());
  // An empty mask too: both terms 0.
  const SelfSupervisedLossTerms empty =
      SelfSupervisedLoss(target, torch::zeros_like(target),
                         {Warped(warped, torch::ones_like(target))}, elevation,
                         kBound, SelfSupervisedLossOptions());
  EXPECT_EQ(empty.reconstruction.item<double>(), 0.0);
  EXPECT_EQ(empty.smoothness.item<double>(), 0.0);
}

// The whole pipeline on a tiny sonar in double: warp two sources with the
// torch warp, take the loss, and compare autograd's gradient with central
// differences of the loss.
TEST(SelfSupervisedLossTest, TotalGradientMatchesCentralDifferences) {
  SonarGeometry g;
  g.num_range_bins = 8;
  g.num_beams = 6;
  const SonarModel sonar(g);
  const TorchSonarWarp warp(sonar);
  torch::manual_seed(5);
  const int64_t h = g.num_range_bins, w = g.num_beams;
  // Smooth images so that the warp's samples vary smoothly.
  const torch::Tensor ii =
      torch::arange(h, torch::kDouble).view({1, 1, h, 1}).expand({2, 1, h, w});
  const torch::Tensor jj =
      torch::arange(w, torch::kDouble).view({1, 1, 1, w}).expand({2, 1, h, w});
  const torch::Tensor source =
      0.5 + 0.3 * torch::sin(0.9 * ii + 0.2) * torch::cos(0.8 * jj - 0.4);
  const torch::Tensor target =
      0.5 + 0.25 * torch::sin(0.7 * ii) * torch::cos(0.9 * jj + 0.3);
  torch::Tensor mask = torch::ones({1, 1, h, w}, torch::kDouble);
  mask[0][0][0][0] = 0.0;
  mask = mask.expand({2, 1, h, w}).contiguous();
  torch::Tensor rotation, translation;
  MotionTensors({RigidFromRotationVector(Eigen::Vector3d(DegToRad(3.0), 0, 0),
                                         Eigen::Vector3d(0.02, 0.0, 0.03)),
                 RigidFromRotationVector(Eigen::Vector3d(DegToRad(-2.0), 0, 0),
                                         Eigen::Vector3d(-0.01, 0.01, -0.02))},
                &rotation, &translation);
  const double bound = sonar.max_elevation_rad();
  const torch::Tensor phi0 =
      (0.6 * bound) * (2.0 * torch::rand({2, 1, h, w}, torch::kDouble) - 1.0);
  const SelfSupervisedLossOptions options;
  auto loss = [&](const torch::Tensor& phi) {
    const std::vector<TorchWarpResult> warped = {
        warp.Warp(phi, source, rotation, translation),
        warp.Warp(phi, source.flip({3}), rotation.flip({0}),
                  translation.flip({0}))};
    return SelfSupervisedLoss(target, mask, warped, phi, bound, options).total;
  };
  const torch::Tensor phi = phi0.clone().requires_grad_(true);
  const torch::Tensor total = loss(phi);
  ASSERT_TRUE(std::isfinite(total.item<double>()));
  total.backward();
  const torch::Tensor grad = phi.grad();
  ASSERT_TRUE(torch::isfinite(grad).all().item<bool>());
  EXPECT_GT(grad.abs().max().item<double>(), 1e-3);
  const double step = 1e-6;  // [rad]
  torch::NoGradGuard no_grad;
  double max_error = 0.0;
  auto flat = phi0.view({-1});
  for (int64_t k = 0; k < flat.numel(); ++k) {
    torch::Tensor plus = phi0.clone(), minus = phi0.clone();
    plus.view({-1})[k] += step;
    minus.view({-1})[k] -= step;
    const double fd =
        (loss(plus).item<double>() - loss(minus).item<double>()) / (2 * step);
    const double ad = grad.view({-1})[k].item<double>();
    max_error = std::max(max_error, std::abs(fd - ad));
    EXPECT_NEAR(ad, fd, 1e-6 * (1.0 + std::abs(fd))) << k;
  }
  std::cout << "max |autograd - central difference| = " << max_error << "\n";
}

TEST(SelfSupervisedLossTest, CheckNamesTheBadField) {
  std::string error;
  EXPECT_TRUE(SelfSupervisedLossOptions().Check(&error)) << error;
  EXPECT_TRUE(Options(0.0, 0.0, 0.0).Check(&error)) << error;
  EXPECT_TRUE(Options(1.0, 2.0, 1.0).Check(&error)) << error;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    SelfSupervisedLossOptions options;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {Options(1.5, 2.0, 1.0), "beta = 1.5 is outside [0, 1]"},
           {Options(-0.1, 2.0, 1.0), "beta = -0.1 is outside [0, 1]"},
           {Options(nan, 2.0, 1.0), "beta = nan is outside [0, 1]"},
           {Options(0.3, -1.0, 1.0), "lambda_r = -1 must be finite and >= 0"},
           {Options(0.3, inf, 1.0), "lambda_r = inf must be finite and >= 0"},
           {Options(0.3, 2.0, -0.5), "lambda_s = -0.5 must be finite and >= 0"},
           {Options(0.3, 2.0, nan),
            "lambda_s = nan must be finite and >= 0"}}) {
    error.clear();
    EXPECT_FALSE(c.options.Check(&error)) << c.message;
    EXPECT_EQ(error, c.message);
  }
  // The loss refuses bad options instead of computing with them.
  const torch::Tensor x = torch::zeros({1, 1, 3, 3});
  EXPECT_THROW(SelfSupervisedLoss(x, x, {}, x, kBound, Options(1.5, 2.0, 1.0)),
               c10::Error);
}

}  // namespace
}  // namespace fls3d
