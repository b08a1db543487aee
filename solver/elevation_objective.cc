#include "solver/elevation_objective.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <utility>

#include "solver/photometric_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/ssim_cost.h"

namespace fls3d {
namespace {

// Cost of a set of residual blocks at the current parameters, block by
// block (Problem::Evaluate over a subset builds a whole evaluator first,
// which costs more than the evaluation). The warp cache must be up to date.
double EvaluateCost(const ceres::Problem& problem,
                    const std::vector<ceres::ResidualBlockId>& blocks) {
  double total = 0.0;
  std::vector<double> residuals;
  for (ceres::ResidualBlockId block : blocks) {
    residuals.resize(
        problem.GetCostFunctionForResidualBlock(block)->num_residuals());
    double cost = 0.0;
    problem.EvaluateResidualBlockAssumingParametersUnchanged(
        block, /*apply_loss_function=*/true, &cost, residuals.data(), nullptr);
    total += cost;
  }
  return total;
}

}  // namespace

ElevationObjective::ElevationObjective(const ElevationSolverOptions& options,
                                       const ElevationProblemData& data,
                                       std::vector<int> unknown_index,
                                       std::vector<double> start_rad,
                                       const std::vector<Rigid3d>& motion_start)
    : options_(options),
      data_(data),
      index_(std::move(unknown_index)),
      phi_(std::move(start_rad)) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const double bound = sonar.max_elevation_rad();
  const double aperture = 2.0 * bound;
  std::vector<double>& phi = phi_;
  const std::vector<int>& index = index_;
  for (size_t s = 0; s < data.sources.size(); ++s) {
    const bool start = options.refine_motion && !motion_start.empty();
    warps_.emplace_back(
        sonar, start ? motion_start[s] : data.sources[s].source_from_target);
  }
  const int num_sources = static_cast<int>(data.sources.size());
  for (const ElevationSource& s : data.sources)
    source_images_.push_back(&s.image);
  std::vector<WarpCache::Pixel> cache_pixels(phi.size());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v >= 0) cache_pixels[v] = {i, j, &phi[v]};
    }
  }
  cache_ = std::make_unique<WarpCache>(
      &warps_, &source_images_, std::move(cache_pixels), options.num_threads);
  WarpCache& cache = *cache_;
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // Every block is built here from checked data; Ceres's per-block checks
  // (duplicate and overlapping blocks) cost setup time for nothing.
  problem_options.disable_all_safety_checks = true;
  if (options.use_warp_cache)
    problem_options.evaluation_callback = cache_.get();
  if (options.context != nullptr) problem_options.context = options.context;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  ceres::Problem& problem = *problem_;
  for (double& v : phi) {
    problem.AddParameterBlock(&v, 1);
    problem.SetParameterLowerBound(&v, 0, -bound);
    problem.SetParameterUpperBound(&v, 0, bound);
  }
  if (options.refine_motion) AddMotionBlocks(motion_start);
  // Losses approximating L1, one per weight (ScaledLoss by w / scale makes
  // the cost w |r| above the scale). Photometric weights depend on how many
  // sources see the pixel (the average over sources of Eq. 15).
  auto l1_loss = [&](double weight, double scale) {
    losses_.emplace_back(new ceres::ScaledLoss(
        new ceres::SoftLOneLoss(scale), weight / scale, ceres::TAKE_OWNERSHIP));
    return losses_.back().get();
  };
  std::vector<ceres::LossFunction*> photometric_loss(num_sources + 1, nullptr);
  for (int k = 1; k <= num_sources; ++k) {
    photometric_loss[k] = l1_loss(options.lambda_r * (1.0 - options.beta) / k,
                                  options.photometric_l1_scale);
  }
  ceres::LossFunction* smoothness_loss =
      l1_loss(options.lambda_s, options.smoothness_l1_scale);

  // Which sources see each pixel at its initial elevation.
  std::vector<std::vector<int>> seen_by(phi.size());
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v < 0) continue;
      for (int s = 0; s < num_sources; ++s) {
        if (warps_[s].Warp(i, j, phi[v]).inside) seen_by[v].push_back(s);
      }
    }
  }
  const bool ssim = options.use_ssim && options.beta > 0.0;
  const bool constant_window =
      options.use_warp_cache && options.ssim_constant_elevation_window;
  // Constant-elevation SSIM windows: their nine pixels.
  std::vector<std::array<int, 9>> windows;
  // The SSIM window centred at (i, j) when all nine pixels are solved: its
  // pixels' parameter indices and target intensities.
  auto complete_window = [&](int i, int j, std::array<int, 9>* pixel_of,
                             std::array<double, 9>* target) {
    if (i <= 0 || j <= 0 || i >= rows - 1 || j >= cols - 1) return false;
    for (int m = 0; m < 9; ++m) {
      const int r = i + m / 3 - 1, c = j + m % 3 - 1;
      (*pixel_of)[m] = index[static_cast<size_t>(r) * cols + c];
      if ((*pixel_of)[m] < 0) return false;
      (*target)[m] = data.target(r, c);
    }
    return true;
  };
  // One data block and one smoothness block per pixel (pixel_data_cost.h,
  // SmoothnessStencilCost), the L1 folded into the residuals: the fast
  // path. The per-term blocks below (one per term, source and neighbour,
  // with Ceres loss functions) remain for the plain autodiff functors and
  // the 9-parameter SSIM windows; both minimize the same cost.
  const bool per_pixel_blocks =
      options.use_warp_cache && (!ssim || constant_window);
  if (per_pixel_blocks) {
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const int v = index[static_cast<size_t>(i) * cols + j];
        if (v < 0) continue;
        const int k = static_cast<int>(seen_by[v].size());
        if (k > 0) {
          PixelDataCost::Weights weights;
          weights.photometric = options.lambda_r * (1.0 - options.beta) / k;
          weights.photometric_scale = options.photometric_l1_scale;
          std::array<int, 9> pixel_of;
          std::array<double, 9> target{};
          int window = -1;
          if (ssim && complete_window(i, j, &pixel_of, &target)) {
            window = static_cast<int>(windows.size());
            windows.push_back(pixel_of);
            weights.ssim = options.lambda_r * options.beta / k;
          }
          if (options.refine_motion) {
            std::vector<double*> blocks;
            ceres::CostFunction* cost =
                NewMotionDataCost(v, seen_by[v], data.target(i, j), window,
                                  target, weights, &blocks);
            data_blocks_.push_back(
                problem.AddResidualBlock(cost, nullptr, blocks));
          } else {
            auto* cost =
                new PixelDataCost(&cache, v, seen_by[v], data.target(i, j),
                                  window, target, weights);
            data_costs_.push_back(cost);
            data_blocks_.push_back(
                problem.AddResidualBlock(cost, nullptr, &phi[v]));
          }
        }
        if (options.lambda_s <= 0.0) continue;
        // Eq. 16 towards the next pixel in range (row) and azimuth (column).
        std::array<double, 2> edge;
        std::array<double*, 2> next;
        int num_next = 0;
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          const int ii = i + di, jj = j + dj;
          if (ii >= rows || jj >= cols) continue;
          const int u = index[static_cast<size_t>(ii) * cols + jj];
          if (u < 0) continue;
          edge[num_next] = SmoothnessCost::EdgeWeight(data.target(i, j),
                                                      data.target(ii, jj)) /
                           aperture;
          next[num_next++] = &phi[u];
        }
        if (num_next == 1) {
          smoothness_blocks_.push_back(problem.AddResidualBlock(
              SmoothnessStencilCost<1>::Create({edge[0]}, options.lambda_s,
                                               options.smoothness_l1_scale),
              nullptr, &phi[v], next[0]));
        } else if (num_next == 2) {
          smoothness_blocks_.push_back(problem.AddResidualBlock(
              SmoothnessStencilCost<2>::Create(edge, options.lambda_s,
                                               options.smoothness_l1_scale),
              nullptr, &phi[v], next[0], next[1]));
        }
      }
    }
  }
  for (int i = 0; i < rows && !per_pixel_blocks; ++i) {
    for (int j = 0; j < cols; ++j) {
      const int v = index[static_cast<size_t>(i) * cols + j];
      if (v < 0) continue;
      const int k = static_cast<int>(seen_by[v].size());
      if (options.beta < 1.0) {
        for (int s : seen_by[v]) {
          ceres::CostFunction* cost =
              options.use_warp_cache
                  ? static_cast<ceres::CostFunction*>(new CachedPhotometricCost(
                        &cache, cache.Slot(v, s), data.target(i, j)))
                  : PhotometricCost::Create(&warps_[s], &data.sources[s].image,
                                            i, j, data.target(i, j));
          photometric_blocks_.push_back(
              problem.AddResidualBlock(cost, photometric_loss[k], &phi[v]));
        }
      }
      // SSIM on the 3x3 window centred here, when all nine are solved.
      std::array<int, 9> pixel_of;
      std::array<double, 9> target;
      if (ssim && k > 0 && complete_window(i, j, &pixel_of, &target)) {
        const double weight = options.lambda_r * options.beta / k;
        std::array<int, 9> wr, wc;
        std::array<double*, 9> params;
        for (int m = 0; m < 9; ++m) {
          wr[m] = i + m / 3 - 1;
          wc[m] = j + m % 3 - 1;
          params[m] = &phi[pixel_of[m]];
        }
        for (int s : seen_by[v]) {
          std::array<int, 9> slots;
          for (int m = 0; m < 9; ++m) slots[m] = cache.Slot(pixel_of[m], s);
          ceres::CostFunction* cost =
              options.use_warp_cache
                  ? static_cast<ceres::CostFunction*>(
                        new CachedSsimCost(&cache, slots, target, weight))
                  : SsimCost::Create(&warps_[s], &data.sources[s].image, wr, wc,
                                     target, weight);
          ssim_blocks_.push_back(problem.AddResidualBlock(
              cost, nullptr, params[0], params[1], params[2], params[3],
              params[4], params[5], params[6], params[7], params[8]));
        }
      }
      // Eq. 16 towards the next pixel in range (row) and azimuth (column).
      if (options.lambda_s > 0.0) {
        for (const auto& [di, dj] : {std::pair<int, int>{1, 0}, {0, 1}}) {
          const int ii = i + di, jj = j + dj;
          if (ii >= rows || jj >= cols) continue;
          const int u = index[static_cast<size_t>(ii) * cols + jj];
          if (u < 0) continue;
          smoothness_blocks_.push_back(problem.AddResidualBlock(
              SmoothnessCost::Create(
                  SmoothnessCost::EdgeWeight(data.target(i, j),
                                             data.target(ii, jj)) /
                  aperture),
              smoothness_loss, &phi[v], &phi[u]));
        }
      }
    }
  }
  if (!windows.empty()) cache.EnableWindows(windows);
  data_blocks_.insert(data_blocks_.end(), photometric_blocks_.begin(),
                      photometric_blocks_.end());
  data_blocks_.insert(data_blocks_.end(), ssim_blocks_.begin(),
                      ssim_blocks_.end());
}

// Gain per source and band of target rows, a = Σ I_t / Σ Ĩ_s over the band's
// solved pixels at the current elevations, bias 0. The sonar's brightness
// change between views is multiplicative (ensonified area, incidence), and a
// ratio of sums is not biased by misalignment, unlike a least-squares slope
// (regression dilution: it shrinks the gain when Ĩ is misregistered).
// Refreshes the cache at the current elevations first.
void ElevationObjective::FitCompensation() {
  WarpCache* cache = cache_.get();
  const int bands = options_.compensation_bands;
  const int rows = data_.sonar->rows();
  cache->Update();
  const int num_sources = static_cast<int>(data_.sources.size());
  std::vector<double> sx(bands * num_sources, 0.0), sy(sx), n(sx);
  for (int v = 0; v < cache->num_pixels(); ++v) {
    const WarpCache::Pixel& pixel = cache->pixel(v);
    const int band = std::min(bands - 1, pixel.row * bands / rows);
    const double y = data_.target(pixel.row, pixel.col);
    for (int s = 0; s < num_sources; ++s) {
      const int k = band * num_sources + s;
      sx[k] += cache->raw_intensity(cache->Slot(v, s));
      sy[k] += y;
      n[k] += 1.0;
    }
  }
  std::vector<double> gain(bands * num_sources, 1.0), bias(gain.size(), 0.0);
  for (size_t k = 0; k < gain.size(); ++k) {
    // Bands with few pixels or no signal keep the identity.
    if (n[k] >= 20 && sx[k] > 1e-6 * n[k]) gain[k] = sy[k] / sx[k];
  }
  cache->SetCompensation(bands, rows, gain, bias);
}

void ElevationObjective::TermCosts(double* photometric, double* ssim,
                                   double* smoothness) {
  cache_->Update();
  *photometric = EvaluateCost(*problem_, photometric_blocks_);
  // Remove the constant ε²/2 each SSIM block adds (ssim_cost.h).
  *ssim = EvaluateCost(*problem_, ssim_blocks_) -
          0.5 * SsimCost::kEpsilon * SsimCost::kEpsilon * ssim_blocks_.size();
  for (const PixelDataCost* cost : data_costs_) {
    double p, s;
    cost->TermCosts(&p, &s);
    *photometric += p;
    *ssim += s;
  }
  for (const MotionDataCost* cost : motion_costs_) {
    double p, s;
    cost->TermCosts(&p, &s);
    *photometric += p;
    *ssim += s;
  }
  *smoothness = EvaluateCost(*problem_, smoothness_blocks_);
}

}  // namespace fls3d
