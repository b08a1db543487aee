#include "solver/pixel_data_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "solver/photometric_cost.h"
#include "solver/robust_l1.h"
#include "solver/ssim_cost.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

class PixelDataCostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SonarGeometry g;
    g.num_range_bins = 64;
    g.num_beams = 32;
    sonar_ = std::make_unique<SonarModel>(g);
    Twist roll;
    roll.rotation_rad.x() = DegToRad(7.0);
    test_util::MakePlaneTriplet(*sonar_, roll, &data_, &truth_);
    for (const ElevationSource& s : data_.sources) {
      warps_.emplace_back(*sonar_, s.source_from_target);
      images_.push_back(&s.image);
    }
    for (int m = 0; m < 9; ++m) {
      rows_[m] = 30 + m / 3 - 1;
      cols_[m] = 16 + m % 3 - 1;
      target_[m] = data_.target(rows_[m], cols_[m]);
      window_[m] = m;
    }
  }

  // A cache over the window's nine pixels, all at elevation *phi, filled.
  std::unique_ptr<WarpCache> WindowAt(double* phi, int num_threads) {
    std::vector<WarpCache::Pixel> pixels;
    for (int m = 0; m < 9; ++m) pixels.push_back({rows_[m], cols_[m], phi});
    return WindowCache(std::move(pixels), num_threads);
  }
  // The window's nine elevations off the truth by step (m - centre).
  std::vector<double> ElevationsOffTruth(double step, int centre) const {
    std::vector<double> phi(9);
    for (int m = 0; m < 9; ++m) {
      phi[m] = truth_(rows_[m], cols_[m]) + step * (m - centre);
    }
    return phi;
  }
  // A cache over the window's nine pixels at elevations (*phi)[m], filled.
  std::unique_ptr<WarpCache> WindowOver(std::vector<double>* phi) {
    std::vector<WarpCache::Pixel> pixels;
    for (int m = 0; m < 9; ++m) {
      pixels.push_back({rows_[m], cols_[m], &(*phi)[m]});
    }
    return WindowCache(std::move(pixels), 1);
  }
  std::unique_ptr<WarpCache> WindowCache(std::vector<WarpCache::Pixel> pixels,
                                         int num_threads) {
    auto cache =
        std::make_unique<WarpCache>(&warps_, &images_, pixels, num_threads);
    cache->EnableWindows({window_});
    cache->Update();
    return cache;
  }
  static PixelDataCost::Weights TestWeights() {
    PixelDataCost::Weights weights;
    weights.photometric = 1.4;
    weights.photometric_scale = 0.01;
    weights.ssim = 0.6;
    return weights;
  }

  std::unique_ptr<SonarModel> sonar_;
  ElevationProblemData data_;
  Image truth_;
  std::vector<InverseWarp> warps_;
  std::vector<const Image*> images_;
  std::array<int, 9> rows_, cols_, window_;
  std::array<double, 9> target_;
};

// With the nine elevations equal, the block's residuals are the robust L1 of
// PhotometricCost's and SsimCost's, and the SSIM derivative is the sum of
// the 9-parameter cost's partials (the window shares the centre's φ).
TEST_F(PixelDataCostTest, EqualsTheTermFunctorsAtEqualElevations) {
  double phi = truth_(30, 16) + 0.003;
  const std::unique_ptr<WarpCache> window = WindowAt(&phi, 2);
  const WarpCache& cache = *window;
  const PixelDataCost::Weights weights = TestWeights();
  const PixelDataCost cost(&cache, 4, {0, 1}, target_[4], 0, target_, weights);
  ASSERT_EQ(cost.num_residuals(), 4);
  double r[4], j[4];
  double* jacobians[] = {j};
  const double* one[] = {&phi};
  ASSERT_TRUE(cost.Evaluate(one, r, jacobians));
  for (int s = 0; s < 2; ++s) {
    std::unique_ptr<ceres::CostFunction> photometric(PhotometricCost::Create(
        &warps_[s], images_[s], rows_[4], cols_[4], target_[4]));
    double e, de;
    double* jp[] = {&de};
    ASSERT_TRUE(photometric->Evaluate(one, &e, jp));
    using Jet = ceres::Jet<double, 1>;
    const Jet f = RobustL1Residual(Jet(e, 0) * 1.0, 1.4, 0.01);
    EXPECT_NEAR(r[2 * s], f.a, 1e-12);
    EXPECT_NEAR(j[2 * s], f.v[0] * de, 1e-7 * std::abs(f.v[0] * de) + 1e-9);

    std::unique_ptr<ceres::CostFunction> ssim(
        SsimCost::Create(&warps_[s], images_[s], rows_, cols_, target_, 0.6));
    const double* nine[9];
    double js[9];
    double* jn[9];
    for (int m = 0; m < 9; ++m) nine[m] = &phi, jn[m] = &js[m];
    double rs;
    ASSERT_TRUE(ssim->Evaluate(nine, &rs, jn));
    EXPECT_NEAR(r[2 * s + 1], rs, 1e-12);
    double sum = 0.0;
    for (int m = 0; m < 9; ++m) sum += js[m];
    EXPECT_NEAR(j[2 * s + 1], sum, 1e-8);
    EXPECT_NE(j[2 * s + 1], 0.0);
  }
  // The term costs split the block's cost, without SSIM's constant ε²/2.
  double photometric, ssim_cost;
  cost.TermCosts(&photometric, &ssim_cost);
  const double eps2 = SsimCost::kEpsilon * SsimCost::kEpsilon;
  EXPECT_NEAR(photometric, 0.5 * (r[0] * r[0] + r[2] * r[2]), 1e-15);
  EXPECT_NEAR(ssim_cost, 0.5 * (r[1] * r[1] + r[3] * r[3]) - eps2, 1e-15);
}

// The Jacobian against central differences of the whole pipeline (warp,
// cache, window expansion, robust L1, SSIM), with unequal window
// elevations; a source that does not see the pixel contributes zeros.
TEST_F(PixelDataCostTest, JacobianMatchesCentralDifferences) {
  std::vector<double> phi = ElevationsOffTruth(0.002, 4);
  const std::unique_ptr<WarpCache> window = WindowOver(&phi);
  WarpCache& cache = *window;
  PixelDataCost::Weights weights;
  weights.photometric = 0.7;
  weights.ssim = 0.3;
  const PixelDataCost cost(&cache, 4, {1}, target_[4], 0, target_, weights);
  auto evaluate = [&](double* r, double* j) {
    cache.Update();
    double* jacobians[] = {j};
    const double* one[] = {&phi[4]};
    return cost.Evaluate(one, r, j == nullptr ? nullptr : jacobians);
  };
  double r[4], j[4];
  ASSERT_TRUE(evaluate(r, j));
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_EQ(j[0], 0.0);
  EXPECT_EQ(j[1], 0.0);
  const double h = 1e-6, centre = phi[4];
  double rp[4], rm[4];
  phi[4] = centre + h;
  ASSERT_TRUE(evaluate(rp, nullptr));
  phi[4] = centre - h;
  ASSERT_TRUE(evaluate(rm, nullptr));
  phi[4] = centre;
  for (int k = 2; k < 4; ++k) {
    const double numeric = (rp[k] - rm[k]) / (2 * h);
    EXPECT_NEAR(j[k], numeric, 1e-4 * std::abs(numeric) + 1e-6) << k;
    EXPECT_NE(j[k], 0.0) << k;
  }
}

// Ceres asks for residuals alone at each step's candidate, and the block
// computes them in doubles there: the same residuals as with the Jacobian
// (to rounding: a Jet divides by multiplying with the reciprocal, which
// SSIM's differences of moments amplify to ~1e-13), in both
// layouts, with and without SSIM, away from the optimum.
TEST_F(PixelDataCostTest, ResidualsAloneEqualThoseWithTheJacobian) {
  std::vector<double> phi = ElevationsOffTruth(0.004, 3);
  const std::unique_ptr<WarpCache> window = WindowOver(&phi);
  const WarpCache& cache = *window;
  for (const bool reweighted : {false, true}) {
    for (const double ssim : {0.0, 0.6}) {
      PixelDataCost::Weights weights = TestWeights();
      weights.reweighted = reweighted;
      weights.ssim = ssim;
      const PixelDataCost cost(&cache, 4, {0, 1}, target_[4], 0, target_,
                               weights);
      const int n = cost.num_residuals();
      std::vector<double> with(n), alone(n), jacobian(n);
      double* jacobians[] = {jacobian.data()};
      const double* one[] = {&phi[4]};
      ASSERT_TRUE(cost.Evaluate(one, with.data(), jacobians));
      ASSERT_TRUE(cost.Evaluate(one, alone.data(), nullptr));
      int nonzero = 0;
      for (int k = 0; k < n; ++k) {
        EXPECT_NEAR(alone[k], with[k], 1e-12 * std::abs(with[k]))
            << "reweighted " << reweighted << " ssim " << ssim << " row " << k;
        nonzero += with[k] != 0.0;
      }
      EXPECT_GE(nonzero, ssim > 0.0 ? 3 : 2);
    }
  }
}

// The reweighted block (the solver's steps): one more residual, and the same
// cost ½‖r‖² and gradient Jᵀr as the exact block, at points with small and
// large photometric errors.
TEST_F(PixelDataCostTest, ReweightedBlockHasTheSameCostAndGradient) {
  for (const double offset : {0.0005, 0.003, 0.02}) {
    double phi = truth_(30, 16) + offset;
    const std::unique_ptr<WarpCache> window = WindowAt(&phi, 1);
    const WarpCache& cache = *window;
    PixelDataCost::Weights weights = TestWeights();
    const PixelDataCost exact(&cache, 4, {0, 1}, target_[4], 0, target_,
                              weights);
    weights.reweighted = true;
    const PixelDataCost split(&cache, 4, {0, 1}, target_[4], 0, target_,
                              weights);
    ASSERT_EQ(split.num_residuals(), exact.num_residuals() + 1);
    const double* one[] = {&phi};
    auto cost_and_gradient = [&](const PixelDataCost& c, double* cost,
                                 double* gradient) {
      std::vector<double> r(c.num_residuals()), j(c.num_residuals());
      double* jacobians[] = {j.data()};
      ASSERT_TRUE(c.Evaluate(one, r.data(), jacobians));
      *cost = *gradient = 0.0;
      for (size_t k = 0; k < r.size(); ++k) {
        *cost += 0.5 * r[k] * r[k];
        *gradient += r[k] * j[k];
      }
    };
    double cost_exact, gradient_exact, cost_split, gradient_split;
    cost_and_gradient(exact, &cost_exact, &gradient_exact);
    cost_and_gradient(split, &cost_split, &gradient_split);
    EXPECT_NEAR(cost_split, cost_exact, 1e-12 * (1.0 + cost_exact));
    EXPECT_NEAR(gradient_split, gradient_exact,
                1e-9 * (1.0 + std::abs(gradient_exact)))
        << offset;
    double photometric_exact, ssim_exact, photometric_split, ssim_split;
    exact.TermCosts(&photometric_exact, &ssim_exact);
    split.TermCosts(&photometric_split, &ssim_split);
    EXPECT_NEAR(photometric_split, photometric_exact, 1e-12);
    EXPECT_DOUBLE_EQ(ssim_split, ssim_exact);

    // Linearized exactly, the reweighted layout holds the exact block's rows
    // and derivatives, and a zero constant row.
    bool linearize_exact = true;
    weights.linearize_exact = &linearize_exact;
    const PixelDataCost switched(&cache, 4, {0, 1}, target_[4], 0, target_,
                                 weights);
    std::vector<double> re(exact.num_residuals()), je(re.size());
    std::vector<double> rs(switched.num_residuals()), js(rs.size());
    double* jacobian_exact[] = {je.data()};
    double* jacobian_switched[] = {js.data()};
    ASSERT_TRUE(exact.Evaluate(one, re.data(), jacobian_exact));
    ASSERT_TRUE(switched.Evaluate(one, rs.data(), jacobian_switched));
    for (size_t k = 0; k < re.size(); ++k) {
      EXPECT_DOUBLE_EQ(rs[k], re[k]) << k;
      EXPECT_DOUBLE_EQ(js[k], je[k]) << k;
    }
    EXPECT_EQ(rs.back(), 0.0);
    EXPECT_EQ(js.back(), 0.0);
  }
}

}  // namespace
}  // namespace fls3d
